"""Speed ratios of every body to the input, for posing the assembly at an input angle.

From the kinematics (`TrainAnalysis.solve`) when it is given; with one input chosen from
the first `analyze` block (its `held` members held, and any further freedom held too).
A small numeric Willis solve (Eq. 1.20-1.23) stands in when no analysis is available.
No OCP import here.
"""

from __future__ import annotations

import numpy as np
import sympy

from gearlang.analysis.kinematics.closure import pitch_radius
from gearlang.analysis.result import KinematicsError
from gearlang.model import BodyKind, GearKind, MeshKind, Train
from gearlang.exact import as_expr


def choose_input(train: Train) -> tuple[str | None, tuple[str, ...]]:
    """The input body and the held bodies used to pose the assembly."""
    for block in train.analyses:
        if block.inputs:
            return block.inputs[0], tuple(block.held)
    movers = [b.name for b in train.bodies.values() if b.kind is not BodyKind.GROUND]
    return (movers[0] if movers else None), ()


def pose_state(train: Train, name: str | None = None) -> str | None:
    """The state a multi-speed train is posed in: `name`, else the first state of the first
    analyze block that lists states, else the train's first state; None without states."""
    if name is not None or not train.states:
        return name
    for block in train.analyses:
        if block.states:
            return block.states[0]
    return train.states[0].name


def ratios_from_analysis(train: Train, analysis: object, state: str | None = None) -> dict[str, float] | None:
    """Body instance -> speed / input speed, from the kinematics, with `state`'s shift
    elements engaged; None if it cannot say."""
    inp, held = choose_input(train)
    if inp is None or analysis is None:
        return None
    engaged = next((s.engaged for s in train.states if s.name == state), ())
    extra: list[str] = []
    others = [b for b in getattr(analysis, "bodies", ()) if b not in (inp, train.ground)]
    for _ in range(len(others) + 1):
        try:
            speeds = analysis.solve(held=tuple(held) + tuple(extra), engaged=engaged,  # type: ignore[attr-defined]
                                    inputs=(inp,))
            break
        except KinematicsError:   # under-constrained: hold one more member and try again
            candidates = [b for b in others if b not in extra and b not in held]
            if not candidates:
                return None
            extra.append(candidates[-1])
    else:
        return None
    from gearlang.analysis.result import speed_symbol
    w = speed_symbol(inp)   # `w_diff__carrier` for a component's `diff.carrier`
    out: dict[str, float] = {}
    for body, expr in speeds.items():
        value = analysis.exact(expr) if hasattr(analysis, "exact") else expr
        value = as_expr(value)
        symbols = [s for s in value.free_symbols if str(s).startswith("w_")]
        value = value.subs({s: (1 if s.name == w.name else 0) for s in symbols})
        try:
            out[body] = float(value)
        except TypeError:
            return None
    return out


def willis_ratios(train: Train) -> dict[str, float]:
    """Fallback: solve one pitch-point relation per mesh relative to its carrier,
    z_a (w_a - w_c) = -/+ z_b (w_b - w_c), with the ground and held bodies still; a rack
    slides v = r (w_pinion - w_c) (m per rad), r the pinion's transverse pitch radius."""
    inp, held = choose_input(train)
    bodies = [b for b in train.bodies if b != train.ground]
    index = {b: i for i, b in enumerate(bodies)}
    base = {j.body: j.base for j in train.joints}
    rows, rhs = [], []
    for mesh in train.meshes:
        ga, gb = train.gears[mesh.a], train.gears[mesh.b]
        ba, bb = ga.body, gb.body
        carrier = base.get(ba) if base.get(ba) != train.ground else base.get(bb)
        row = np.zeros(len(bodies))
        if mesh.kind is MeshKind.RACK:
            pinion, rack = (gb, ga) if ga.kind is GearKind.RACK else (ga, gb)
            r = float(train.bind(pitch_radius(pinion)))
            row[index[rack.body]] += 1.0
            row[index[pinion.body]] -= r
            carrier = base.get(pinion.body)
            if carrier and carrier != train.ground and carrier in index:
                row[index[carrier]] += r
            rows.append(row)
            rhs.append(0.0)
            continue
        assert ga.teeth is not None and gb.teeth is not None  # only noncircular gears lack teeth (noncircular_ratios)
        za, zb = float(train.bind(ga.teeth)), float(train.bind(gb.teeth))
        sign = 1.0 if mesh.kind is MeshKind.INTERNAL else -1.0
        row[index[ba]] += za
        row[index[bb]] -= sign * zb
        if carrier and carrier != train.ground and carrier in index:
            row[index[carrier]] += -za + sign * zb
        rows.append(row)
        rhs.append(0.0)
    for b in held:
        row = np.zeros(len(bodies)); row[index[b]] = 1.0; rows.append(row); rhs.append(0.0)
    if inp is not None:
        row = np.zeros(len(bodies)); row[index[inp]] = 1.0; rows.append(row); rhs.append(1.0)
    solution = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)[0] if rows else np.zeros(len(bodies))
    return {b: float(solution[index[b]]) for b in bodies}
