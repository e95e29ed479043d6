"""A compound train mixing circular and noncircular pairs: the output angle by composition
(Eq. 1.14) and the net ratio G(v) by the chain rule (Eq. 1.15-1.16); for circular pairs only
it reduces to the constant product of Eq. 1.17-1.18.

Each stage maps its driver's angle to its driven gear's angle: a circular pair by
v_out = -/+ (z_a/z_b) v_in, a noncircular pair by v_out = f(v_in) = integral_0^v g_s. A
noncircular pair driven backwards would need the inverse of f: such paths are skipped with
a note.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import sympy

from gearlang.model import MeshKind, Train
from gearlang.records import dataclass

V = sympy.Symbol("v", real=True)


@dataclass(frozen=True, slots=True)
class CompoundTransmission:
    """v_out(v) and G(v) = dv_out/dv of one input -> output path (Eq. 1.14-1.16)."""

    input: str
    output: str
    meshes: tuple[str, ...]
    v_out: sympy.Expr
    G: sympy.Expr

    def to_json(self) -> dict[str, Any]:
        return {"input": self.input, "output": self.output, "meshes": list(self.meshes),
                "v_out": sympy.sstr(self.v_out), "G": sympy.sstr(self.G)}


def _path(train: Train, start: str, goal: str) -> list[tuple[Any, bool]] | None:
    """Meshes from body `start` to body `goal` (breadth first), each with `forward`
    (True when the mesh's gear a is on the driving side)."""
    edges: dict[str, list[tuple[str, Any, bool]]] = {}
    for mesh in train.meshes:
        a, b = train.body_of(mesh.a), train.body_of(mesh.b)
        edges.setdefault(a, []).append((b, mesh, True))
        edges.setdefault(b, []).append((a, mesh, False))
    previous: dict[str, tuple[str, Any, bool] | None] = {start: None}
    todo = deque([start])
    while todo:
        here = todo.popleft()
        if here == goal:
            break
        for there, mesh, forward in edges.get(here, []):
            if there not in previous:
                previous[there] = (here, mesh, forward)
                todo.append(there)
    if goal not in previous:
        return None
    path = []
    node = goal
    while (step := previous[node]) is not None:
        here, mesh, forward = step
        path.append((mesh, forward))
        node = here
    return list(reversed(path))


def compound_transmission(train: Train, results: list, start: str, goal: str) -> CompoundTransmission | None:
    """Compose the stages from `start` to `goal`; None when a noncircular stage runs backwards
    or a circular stage has unknown teeth."""
    by_mesh = {r.mesh: r for r in results}
    path = _path(train, start, goal)
    if not path:
        return None
    angle = V
    for mesh, forward in path:
        if mesh in by_mesh:
            if not forward:
                return None
            r = by_mesh[mesh]
            if r.f is not None:
                angle = r.f.subs(V, angle)
            else:
                s = sympy.Dummy("s")
                angle = sympy.Integral(r.signed_g.subs(V, s), (s, 0, angle))
            continue
        ga, gb = train.gears[mesh.a], train.gears[mesh.b]
        if ga.teeth is None or gb.teeth is None:
            return None
        ratio = ga.teeth / gb.teeth if forward else gb.teeth / ga.teeth
        if mesh.kind is not MeshKind.INTERNAL:
            ratio = -ratio
        angle = ratio * angle
    G = sympy.diff(angle, V)
    G = sympy.simplify(G) if sympy.count_ops(G) < 200 else G
    return CompoundTransmission(start, goal, tuple(m.name for m, _ in path), angle, G)


def compound_notes(train: Train, results: list) -> None:
    """Attach G(v) of every analyze block's input -> output path that passes a noncircular mesh."""
    for block in train.analyses:
        for start in block.inputs:
            for goal in block.outputs:
                a, b = train.body_of(start), train.body_of(goal)
                path = _path(train, a, b)
                if not path or not any(m in {r.mesh for r in results} for m, _ in path):
                    continue
                found = compound_transmission(train, results, a, b)
                for r in results:
                    if any(m == r.mesh for m, _ in path):
                        if found is None:
                            r.notes.append(f"{a} -> {b}: G(v) needs the inverse of a noncircular stage")
                        else:
                            r.compound.append(found)
