"""The Willis rows of a train's meshes, one per mesh in its carrier's frame (Eq. 1.20-1.23),
with held members welded to the ground and engaged clutches' members to each other.

Identical planets (`x n`) stay one body, so a mesh's tooth load is the total over its
copies (as in analysis/power.py). Circular parallel-axis meshes (external and internal) and
worm meshes (the worm's starts as its tooth count, the hand's sign) take part; the others
are listed in `skipped`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Iterable

import sympy

from gearlang.analysis.constraints.planet_sets import JoinGroups
from gearlang.analysis.geometry.worm import worm_ratio
from gearlang.analysis.power import axis_bases, carrier_name, willis_carrier
from gearlang.model import GearKind, MeshKind, ShiftKind, Train
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


@dataclass(frozen=True)
class MeshRow:
    """One mesh: N_a (w_a - w_c) + s N_b (w_b - w_c) = 0, s = +1 external, -1 internal."""

    name: str
    gear_a: str
    gear_b: str
    a: str
    """The body (join group) of gear a."""
    b: str
    carrier: str
    teeth_a: Expr
    teeth_b: Expr
    """s N_b: negative for an internal mesh."""
    shown: str = ""
    """The spec's name for the carrier (`c1`, not the clutch-merged group `ss`; power.carrier_name)."""


class Network:
    """The meshes of one setting of a train: members held, clutches engaged."""

    def __init__(self, train: Train, held: Iterable[str] = (), engaged: Iterable[str] = ()):
        bound = train.bound()
        groups = JoinGroups(train)
        held = list(held)
        for name in engaged:
            element = train.shift_elements.get(name)
            if element is None:
                continue
            if element.kind is ShiftKind.CLUTCH:
                groups.union(element.a, element.b)
            else:
                held.append(element.a)
        for name in held:
            groups.union(train.body_of(name) if name in train.gears else name, train.ground)
        self.groups = groups
        self.ground = groups.find(train.ground)
        self.base = axis_bases(train, groups)   # a member joined to the ground is held
        self.meshes: list[MeshRow] = []
        self.skipped: list[str] = []
        self.uncarried: list[str] = []
        for mesh in bound.meshes:
            ga, gb = bound.gears.get(mesh.a), bound.gears.get(mesh.b)
            if ga is None or gb is None or mesh.kind not in (MeshKind.EXTERNAL, MeshKind.INTERNAL, MeshKind.WORM) \
                    or mesh.transmission is not None or ga.teeth is None or gb.teeth is None:
                self.skipped.append(mesh.name)
                continue
            sign = -1 if mesh.kind is MeshKind.INTERNAL else 1
            if mesh.kind is MeshKind.WORM:
                worm = ga if ga.kind is GearKind.WORM else gb
                if worm.hand is None:
                    self.skipped.append(mesh.name)
                    continue
                wheel = gb if worm is ga else ga
                assert worm.teeth is not None and wheel.teeth is not None   # ga's and gb's, above
                # z1 w_worm + s z2 w_wheel = 0 with w_wheel / w_worm = +-z1/z2 (the hand's sign)
                sign = sympy.cancel(-(worm.teeth / wheel.teeth) / worm_ratio(worm.hand, worm.teeth, wheel.teeth))
            a, b = groups.find(ga.body), groups.find(gb.body)
            carrier = groups.find(mesh.carrier) if mesh.carrier else willis_carrier(self.base, a, b)
            if carrier is None:   # its kind is in the flow, but no body holds both axes
                self.skipped.append(mesh.name)
                self.uncarried.append(mesh.name)
                continue
            self.meshes.append(MeshRow(mesh.name, mesh.a, mesh.b, a, b, carrier, ga.teeth, sign * gb.teeth,
                                       carrier_name(train, groups, mesh, carrier)))
        self.variables = sorted({body for row in self.meshes for body in (row.a, row.b, row.carrier)
                                 if body != self.ground})

    def find(self, name: str, train: Train) -> str:
        """The join group a body or gear name moves with."""
        return self.groups.find(train.body_of(name) if name in train.gears else name)

    def rows(self, factors: dict[str, tuple[Expr, Expr]] | None = None) -> list[dict[str, Expr]]:
        """The coefficient rows J' of T = J'^T lambda, the ground's column dropped: with
        `factors[mesh] = (f_a, f_b)` the tooth load reaches gear a's side times f_a and b's
        times f_b (1 on the side that drives in the carrier's frame, eta on the driven side),
        and the carrier takes the balance -(N_a f_a + s N_b f_b) (the mesh's torques cancel)."""
        out = []
        for row in self.meshes:
            f_a, f_b = (factors or {}).get(row.name, (sympy.Integer(1), sympy.Integer(1)))
            full: dict[str, Expr] = {}
            for body, coefficient in ((row.a, row.teeth_a * f_a), (row.b, row.teeth_b * f_b),
                                      (row.carrier, -(row.teeth_a * f_a + row.teeth_b * f_b))):
                full[body] = full.get(body, 0) + coefficient
            out.append({k: v for k, v in full.items() if k != self.ground})
        return out

    def speed(self, speeds: dict[str, Expr], body: str) -> Expr:
        return sympy.Integer(0) if body == self.ground else speeds.get(body, sympy.Integer(0))
