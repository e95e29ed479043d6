"""Helix hands the spec leaves out, taken from the meshes (seed §1.10.2).

Two helical or herringbone gears on parallel axes mesh only with psi_o = -psi_i: opposite
hands across an external mesh, the same hand across an internal one. A gear whose hand is
given by neither its own `hand` nor the train's `hand` setting takes the hand its meshes
need, walking out from the gears whose hands are given (or, where none is, from the first
gear declared, which is right-handed). A herringbone's hand is that of the half at the
front face; the other half is its mirror. Where the given hands themselves disagree the
analysis reports `helix-hand`; nothing is overwritten here.
"""

from __future__ import annotations

from collections import deque
from dataclasses import replace

from gearlang import model as m

_RULE = {m.MeshKind.EXTERNAL: True, m.MeshKind.INTERNAL: False}
"""Mesh kind -> whether the two gears take opposite hands."""


def _other(hand: m.Hand, opposite: bool) -> m.Hand:
    if not opposite:
        return hand
    return m.Hand.LEFT if hand is m.Hand.RIGHT else m.Hand.RIGHT


def infer_hands(gears: dict[str, m.Gear], meshes: tuple[m.Mesh, ...] | list[m.Mesh]) -> dict[str, m.Gear]:
    """`gears` with every missing hand of a helical or herringbone gear on a parallel-axis
    mesh filled in (the dict is returned unchanged when nothing is missing)."""
    links: dict[str, list[tuple[str, bool]]] = {}
    for mesh in meshes:
        opposite = _RULE.get(mesh.kind)
        a, b = gears.get(mesh.a), gears.get(mesh.b)
        if opposite is None or a is None or b is None or mesh.transmission is not None:
            continue
        if a.helix_angle == 0 or b.helix_angle == 0:
            continue
        links.setdefault(a.name, []).append((b.name, opposite))
        links.setdefault(b.name, []).append((a.name, opposite))
    if not any(gears[name].hand is None for name in links):
        return gears
    hands: dict[str, m.Hand] = {name: hand for name in links if (hand := gears[name].hand) is not None}
    given = [name for name in gears if name in hands]
    unset = [name for name in gears if name in links and name not in hands]
    for start in given + unset:
        if start not in hands:
            hands[start] = m.Hand.RIGHT   # a component with no hand given: the first gear's
        todo = deque([start])
        while todo:
            here = todo.popleft()
            for there, opposite in links[here]:
                if there not in hands:
                    hands[there] = _other(hands[here], opposite)
                    todo.append(there)
    out = dict(gears)
    for name, gear in gears.items():
        if gear.hand is None and name in hands:
            out[name] = replace(gear, hand=hands[name])
    return out
