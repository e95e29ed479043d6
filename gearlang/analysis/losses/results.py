"""What the losses room hands on: each mesh's loss and each setting's efficiency, with
`to_json()` for the `efficiency` block of the JSON contract (docs/json.md)."""

from __future__ import annotations

from dataclasses import field

from typing import TYPE_CHECKING

import sympy
from gearlang.exact import as_expr
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


def _fmt(x: Expr | None) -> object:
    if x is None:
        return None
    x = as_expr(x)
    exact = None if x.has(sympy.Float) else str(x)
    return {"exact": exact, "float": float(x) if x.is_number else None}


@dataclass(frozen=True)
class MeshLoss:
    """One mesh's rolling power and loss in a setting (totals over identical planets)."""

    mesh: str
    carrier: str
    efficiency: Expr
    source: str
    """"given", "friction" (1 - mu H_V) or "ideal"."""
    driver: str | None
    """The gear whose rolling power goes into the mesh (carrier frame); None when idle."""
    rolling_power: Expr
    """The driver's power into the mesh relative to the carrier (W, >= 0)."""
    loss: Expr
    """rolling_power (1 - eta): heat at the contact (W)."""
    torque_a: Expr
    torque_b: Expr
    """Torques the mesh puts on gear a's and gear b's bodies (N*m)."""

    def to_json(self) -> dict[str, object]:
        return {"mesh": self.mesh, "carrier": self.carrier, "efficiency": _fmt(self.efficiency),
                "source": self.source, "driver": self.driver,
                "rolling_power": _fmt(self.rolling_power), "loss": _fmt(self.loss),
                "torque_a": _fmt(self.torque_a), "torque_b": _fmt(self.torque_b)}


@dataclass(frozen=True)
class Efficiency:
    """One setting's power flow with losses: input -> output with members held (a block, a
    state of it, or one of a 2-dof block's six modes)."""

    train: str
    block: int
    """The 1-based `analyze` block it answers."""
    input: str
    output: str
    held: tuple[str, ...]
    state: str | None
    mode: bool
    """One of the six modes a 2-dof block's three members give (Table 1.3 with losses)."""
    per_unit: bool
    """No `drive` on the input: 1 rad/s and 1 N*m, so powers are per unit input power."""
    input_speed: Expr
    input_torque: Expr
    input_power: Expr
    output_speed: Expr | None
    ideal_output_torque: Expr | None
    """-T_in/g (Eq. 1.30 with its sign), the lossless load."""
    output_torque: Expr | None
    """The load with losses (None when self-locking)."""
    output_power: Expr | None
    efficiency: Expr | None
    """P_out/P_in; None when self-locking."""
    heat: Expr | None
    """P_in - P_out: the sum of the mesh losses (W)."""
    meshes: tuple[MeshLoss, ...] = ()
    self_locking: bool = False
    notes: tuple[str, ...] = field(default=())

    @property
    def g(self) -> Expr | None:
        return None if self.output_speed is None else sympy.cancel(self.output_speed / self.input_speed)

    def to_json(self) -> dict[str, object]:
        return {"train": self.train, "block": self.block, "input": self.input,
                "output": self.output, "held": list(self.held), "state": self.state,
                "mode": self.mode, "per_unit": self.per_unit,
                "input_speed": _fmt(self.input_speed), "input_torque": _fmt(self.input_torque),
                "input_power": _fmt(self.input_power), "output_speed": _fmt(self.output_speed),
                "ideal_output_torque": _fmt(self.ideal_output_torque),
                "output_torque": _fmt(self.output_torque), "output_power": _fmt(self.output_power),
                "efficiency": _fmt(self.efficiency), "heat": _fmt(self.heat),
                "self_locking": self.self_locking,
                "meshes": [m.to_json() for m in self.meshes], "notes": list(self.notes)}
