"""Torques with losses by power flow in each mesh's carrier frame (seed §1.8, §1.17).

In the carrier's frame a mesh is a fixed-axis pair: the gear whose rolling power
(torque times speed relative to the carrier) goes into the mesh drives, and the driven
gear gets eta times the ideal tooth load (the difference T_i w_i - T_o w_o is heat at the
contact, §1.8); the carrier takes the balance so that the mesh's torques still cancel.
Which side drives is not known before the loads are: start from the ideal loads, set the
factors from the directions they give, solve again, and repeat until the directions stop
changing. A train whose consistent directions leave no power for the output (eta <= 0),
or whose directions never settle, is self-locking from that input.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Mapping

import sympy

from gearlang.analysis.losses.network import Network
from gearlang.analysis.power import mesh_loads
from gearlang.exact import as_expr
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
ONE = sympy.Integer(1)
TOLERANCE = 1e-12
"""A rolling power below this share of the input power has no direction (an idle mesh)."""


@dataclass(frozen=True)
class Solved:
    """The loaded train in one setting: speeds, tooth loads and the output's torque."""

    speeds: dict[str, Expr]
    lambdas: tuple[Expr, ...]
    """Each mesh's tooth load on the driving side (N*m per tooth, total over its planets)."""
    rolling_speeds: tuple[Expr, ...]
    """N_a (w_a - w_carrier): lambda times it is the power a hands to b (W)."""
    directions: tuple[int, ...]
    """+1 where gear a drives in the carrier's frame, -1 where b does, 0 for an idle mesh."""
    factors: dict[str, tuple[Expr, Expr]]
    output_torque: Expr
    """The external torque on the output (a load: negative while it takes power)."""
    settled: bool
    """The directions are consistent with the loads they give."""
    iterations: int
    indeterminate: bool


def _direction(power: Expr, scale: float) -> int:
    value = float(power)
    if abs(value) <= TOLERANCE * scale:
        return 0
    return 1 if value > 0 else -1


def _factors(network: Network, directions: tuple[int, ...],
             etas: Mapping[str, tuple[Expr, Expr]]) -> dict[str, tuple[Expr, Expr]]:
    out = {}
    for row, d in zip(network.meshes, directions):
        forward, back = etas.get(row.name, (ONE, ONE))   # gear a driving, gear b driving
        out[row.name] = (ONE, forward) if d > 0 else (back, ONE) if d < 0 else (ONE, ONE)
    return out


def body_speeds(network: Network, source: str, sink: str, speed: Expr) -> dict[str, Expr] | None:
    """Every body's speed with `source` at `speed`, when the output's follows: members left
    free (an unloaded set spinning in a state, a planet idling) take speed 0, which does not
    matter, as no load reaches them (they take no torque, their meshes no tooth load)."""
    symbols = {v: sympy.Symbol(f"w{i}") for i, v in enumerate(network.variables)}
    equations = [sympy.Add(*[c * symbols[v] for v, c in row.items()]) for row in network.rows()]
    equations.append(symbols[source] - speed)
    solutions = sympy.linsolve(equations, list(symbols.values()))
    if not solutions:
        return None
    (solution,) = list(solutions)
    free = set(symbols.values())
    by_body = dict(zip(network.variables, solution))
    if by_body[sink].free_symbols & free:
        return None
    return {v: sympy.cancel(as_expr(x).subs({f: 0 for f in free})) for v, x in by_body.items()}


NOT_GEARED = "the input or output is not geared to the meshes"


def solve(network: Network, source: str, sink: str, speed: Expr, torque: Expr,
          etas: Mapping[str, tuple[Expr, Expr]]) -> Solved | str:
    """The train driven at `source` (speed, torque), loaded at `sink`; or why it cannot be
    solved (not 1-dof, not geared, torques that cannot balance)."""
    variables = network.variables
    if network.ground in (source, sink):
        return f"the {'input' if source == network.ground else 'output'} is held in this setting"
    if source not in variables or sink not in variables:
        return NOT_GEARED
    speeds = body_speeds(network, source, sink, speed)
    if speeds is None:
        return "the output does not follow from the input with those members held"  # train.NOT_FOLLOWING
    rolling = tuple(sympy.cancel(row.teeth_a * (network.speed(speeds, row.a)
                                                - network.speed(speeds, row.carrier)))
                    for row in network.meshes)
    scale = abs(float(speed * torque)) or 1.0
    directions: tuple[int, ...] = (0,) * len(network.meshes)
    seen: list[tuple[int, ...]] = []
    iterations = 0
    while True:
        iterations += 1
        factors = _factors(network, directions, etas)
        loads = mesh_loads(network.rows(factors), variables, {source: torque}, [sink])
        if loads is None:
            return "the torques cannot balance"
        lambdas, found, indeterminate = loads
        # the power the driving side hands in is lambda * rolling speed * its factor (1)
        found_directions = tuple(_direction(lam * v, scale) for lam, v in zip(lambdas, rolling))
        settled = found_directions == directions
        if settled or found_directions in seen or iterations > 2 * len(rolling) + 4:
            return Solved(speeds, tuple(lambdas), rolling, directions, factors,
                          sympy.cancel(found[sink]), settled, iterations, indeterminate)
        seen.append(directions)
        directions = found_directions
