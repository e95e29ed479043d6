"""The positive senses the closure takes where axes are not parallel or a body slides:
bevel gears on one axis across a pinion, a bevel pinion tilted on its carrier, and pinions
on either side of a rack.

A bevel gear on fixed axes is measured about its own axis pointing away from the apex, so
two bevel gears on one axis either side of one pinion (a reverser) would be measured in
opposite senses, and a shaft clutched to either would change sense between states. The
later of them takes the internal sign instead, as a differential's side gears do
(closure.py), so their shaft keeps one sense. Coaxial means here: one base, one place, and
clutched or joined to one body (the two gears of a bevel chain on the ground also share a
base and, without `at`, a place, yet need not share an axis).

A rack's speed is along +X of its base: v = w r for a pinion above its pitch line, -w r
below it (language.md, "Signs on non-parallel axes").
"""

from __future__ import annotations

from collections import defaultdict
from typing import TYPE_CHECKING, Callable

import sympy

from gearlang.analysis.kinematics.graph import MechanismGraph, MeshEdge, place, same_place
from gearlang.exact import as_expr
from gearlang.model import GearKind, MeshKind, ShiftKind

if TYPE_CHECKING:
    from sympy import Expr


def facing_bevels(graph: MechanismGraph) -> set[MeshEdge]:
    """Bevel meshes on the ground that take the internal sign: a gear in mesh with two or
    more bevel gears on one axis measures the later ones in the first one's sense."""
    by_gear: dict[str, list[tuple[MeshEdge, str, str]]] = defaultdict(list)
    for edge in graph.meshes:
        if edge.kind is MeshKind.BEVEL and edge.carrier == graph.ground:
            by_gear[edge.gear_a.name].append((edge, edge.gear_b.name, edge.b))
            by_gear[edge.gear_b.name].append((edge, edge.gear_a.name, edge.a))
    out: set[MeshEdge] = set()
    for meshes in by_gear.values():
        if len(meshes) < 2:
            continue
        firsts: list[str] = []
        for edge, _, body in meshes:
            if any(_coaxial(graph, body, first) for first in firsts):
                out.add(edge)
            else:
                firsts.append(body)
    return out


def _coaxial(graph: MechanismGraph, a: str, b: str) -> bool:
    """Two bodies that turn on one base at one place and are clutched or joined to one body
    (or to each other)."""
    if a == b or a not in graph.parent or b not in graph.parent or graph.parent[a][0] != graph.parent[b][0]:
        return False
    if not same_place(place(graph, a), place(graph, b)):
        return False
    train = graph.train
    links: dict[str, set[str]] = defaultdict(set)
    pairs = [(e.a, e.b) for e in train.shift_elements.values() if e.kind is ShiftKind.CLUTCH]
    pairs += [(x, y) for join in train.joins for x in join.bodies for y in join.bodies if x != y]
    for x, y in pairs:
        bx, by = train.body_of(x), train.body_of(y)
        links[bx].add(by)
        links[by].add(bx)
    ma, mb = graph.origin.get(a, a), graph.origin.get(b, b)
    return bool((links[ma] | {ma}) & (links[mb] | {mb}))


def rack_side(graph: MechanismGraph, edge: MeshEdge, radius: Callable[[object], Expr]) -> int:
    """-1 for a pinion below its rack's pitch line, else 1. The rack slides along +X of its
    base; its pitch line lies at the y of its `at`, else `radius` (the pitch radius) below
    the first of its pinions on that base with a stated place. A pinion above the line
    turning positively moves the line towards +X (v = w r), one below it towards -X."""
    rack, pinion = (edge.a, edge.b) if edge.gear_a.kind is GearKind.RACK else (edge.b, edge.a)
    if rack not in graph.parent or pinion not in graph.parent:
        return 1
    pinion_base, pinion_joint = graph.parent[pinion]
    if pinion_joint.position is None:
        return 1
    base, slide = graph.parent[rack]
    if pinion_base != base:
        return 1
    line = graph.train.bind(slide.position[1]) if slide.position is not None else None
    if line is None:
        for other in graph.meshes:
            if other.kind is MeshKind.RACK and rack in (other.a, other.b):
                first = other.b if other.a == rack else other.a
                gear = other.gear_b if other.a == rack else other.gear_a
                if first not in graph.parent:
                    continue
                first_base, first_joint = graph.parent[first]
                if first_base == base and first_joint.position is not None:
                    line = graph.train.bind(first_joint.position[1]) - radius(gear)
                    break
    assert line is not None   # the loop meets this edge, whose pinion has a place on `base`
    below = as_expr(graph.train.bind(pinion_joint.position[1]) - line)
    return -1 if below.is_negative else 1


def tilt(edge: MeshEdge) -> Expr:
    """cos of the angle between a bevel pinion's axis and its carrier's (the mesh's shaft
    angle, the other gear being coaxial with the carrier). The pinion's speed about its own
    axis is its spin on the carrier plus the carrier's share along that axis, w_c cos(Sigma):
    a differential's pinion at 90 deg turns at its spin alone, not w_c + spin (speeds about
    perpendicular axes do not add), so N_s (w_s - w_c) = -N_p (w_p - w_c cos Sigma)."""
    angle = edge.mesh.shaft_angle
    return sympy.cos(angle) if angle is not None else sympy.Integer(0)
