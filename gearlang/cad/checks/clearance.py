"""Bodies that do not mesh must not touch: a check on tip circles before any geometry.

The mesh checks (precheck, meshes) look only at gears in mesh. Two gears that share a face
plane but no mesh (a Ravigneaux set's two suns, a double planet's outer planet beside the
sun) would be built through each other, so their tip discs are compared here: two external
gears clash when their axes are closer than the sum of their tip radii, a gear inside a ring
when it reaches past the ring's tip circle. Planets ride coaxially with the central gears,
so the test at rest holds at every pose for them. A worm lies on its crossed axis: its tip
cylinder (radius r_a1, length L, at the height of its wheel's mid face) is compared with
the discs of the other gears (`worm_clearances`), and a worm wheel's disc is its blank's
rim r_e2. Two worms, or a worm and a ring, are not compared with each other. A rack is its
bar's rectangle (the basic-rack outline's extent, turned and placed as laid out), slid
along its length over the racks' travel (gearlang.cad.checks.racks: every input angle at
which each pinion's path of contact stays on its bar): compared with every other rack's
(separating axes) and with the tip discs of the external gears it does not mesh, where the
two come nearest (`rack_clearances`; a planet's disc round its orbit, `orbit_deepest`).
No OCP import here.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from gearlang.cad.checks.racks import moving_rack_diagnostics, rack_clearances
from gearlang.diagnostics import Diagnostic, Label, error

if TYPE_CHECKING:
    from gearlang.cad.layout.placement import Layout

TOLERANCE = 1e-6   # mm

def _instances(layout: Layout) -> list[tuple[str, str, float, float, float, float]]:
    """(instance, gear, x, y, z0, z1) of every plain circular gear (bevel, rack, noncircular
    and strain-wave gears are placed and checked by their own rules)."""
    out = []
    skip = set(layout.noncircular) | set(getattr(layout, "waves", {})) | set(layout.worms)
    for strain in getattr(layout, "waves", {}).values():
        skip.add(strain.spline)
    for p in layout.bodies.values():
        if p.orient is not None:
            continue
        for g in p.gears:
            gear = layout.train.gears[g]
            if g in skip or gear.kind.value == "rack" or g in layout.cones:
                continue
            z0 = p.z.get(g, 0.0)
            out.append((p.name, g, p.x, p.y, z0, z0 + layout.specs[g].face_width))
    return out


def _outer(layout: Layout, gear: str) -> float:
    """The radius a gear's disc reaches: its tip circle, a worm wheel's blank rim r_e2."""
    for pair in layout.worms.values():
        if pair.wheel == gear:
            return pair.outer_radius
    return layout.specs[gear].tip_radius


def worm_depth(origin: tuple[float, float, float], n: tuple[float, float, float],
               d: tuple[float, float, float], radius: float, length: float,
               centre: tuple[float, float], z0: float, z1: float, disc: float) -> float:
    """How far (mm) a worm's tip cylinder (axis through `origin` along the horizontal d,
    radius r, length L) reaches into the upright disc of radius R about `centre` between
    heights z0 and z1. At height z the cylinder's section is the rectangle L by 2 w(z),
    w = sqrt(r^2 - (z - z_o)^2), widest at z* (z_o clamped to [z0, z1]); the disc and the
    rectangle overlap by R - (the distance from the centre to that rectangle)."""
    dz = min(max(origin[2], z0), z1) - origin[2]
    if abs(dz) >= radius:
        return -1.0
    half = math.sqrt(radius ** 2 - dz ** 2)
    u = (centre[0] - origin[0]) * d[0] + (centre[1] - origin[1]) * d[1]
    v = (centre[0] - origin[0]) * n[0] + (centre[1] - origin[1]) * n[1]
    return disc - math.hypot(max(abs(u) - length / 2, 0.0), max(abs(v) - half, 0.0))


def worm_clearances(layout: Layout, meshing: set) -> dict[frozenset, tuple[str, str, float]]:
    """(worm instance, gear instance, depth) for each worm and external gear of another
    body, in no mesh with it, that its tip cylinder reaches into (`worm_depth`)."""
    from gearlang.cad.layout.worm import worm_axis
    found: dict[frozenset, tuple[str, str, float]] = {}
    items = _instances(layout)
    for p in layout.bodies.values():
        for w in (g for g in p.gears if g in layout.worms):
            wheel = layout.worms[w].wheel
            mate = next(q.name for q in layout.bodies.values() if wheel in q.gears)
            origin, n, d, _ = worm_axis(layout, p.name, mate)
            spec = layout.specs[w]
            for pb, b, xb, yb, zb0, zb1 in items:
                if frozenset((w, b)) in meshing or layout.specs[b].internal:
                    continue
                if layout.train.gears[w].body == layout.train.gears[b].body:
                    continue
                depth = worm_depth(origin, n, d, spec.tip_radius, spec.face_width, (xb, yb),
                                   zb0, zb1, _outer(layout, b))
                key = frozenset((w, b))
                if depth > TOLERANCE and (key not in found or depth > found[key][2]):
                    found[key] = (p.name, pb, depth)
    return found


def clearance_diagnostics(layout: Layout) -> list[Diagnostic]:
    """`cad-body-interference` for each pair of gears of different bodies, in no mesh with
    each other, whose faces overlap axially and whose tip discs overlap (a worm: its tip
    cylinder, `worm_clearances`)."""
    meshing = {frozenset((m.a, m.b)) for m in layout.train.meshes}
    items = _instances(layout)
    found: dict[frozenset, tuple[str, str, float]] = worm_clearances(layout, meshing)
    others = [item for item in items if not layout.specs[item[1]].internal]
    outer = {item[1]: _outer(layout, item[1]) for item in others}
    # a bar carried round is refused (checks.racks.moving_rack_diagnostics), not judged here
    racks = {} if moving_rack_diagnostics(layout) else rack_clearances(layout, meshing, others, outer)
    found.update({key: value[:3] for key, value in racks.items()})
    for i, (pa, a, xa, ya, za0, za1) in enumerate(items):
        for pb, b, xb, yb, zb0, zb1 in items[i + 1:]:
            if pa == pb or a == b or frozenset((a, b)) in meshing:
                continue
            if layout.train.gears[a].body == layout.train.gears[b].body:
                continue
            if min(za1, zb1) - max(za0, zb0) <= TOLERANCE:
                continue   # on different face planes
            sa, sb = layout.specs[a], layout.specs[b]
            d = math.hypot(xa - xb, ya - yb)
            if sa.internal and sb.internal:
                continue
            if sa.internal or sb.internal:
                ring, pinion = (a, b) if sa.internal else (b, a)
                depth = d + _outer(layout, pinion) - layout.specs[ring].tip_radius
            else:
                depth = _outer(layout, a) + _outer(layout, b) - d
            if depth > TOLERANCE:
                key = frozenset((a, b))
                if key not in found or depth > found[key][2]:
                    found[key] = (pa, pb, depth)
    out = []
    gears = layout.train.gears
    for key, (pa, pb, depth) in found.items():
        a, b = sorted(key)
        where = ("the worm's tip cylinder reaches into the other's tip circle" if key & set(layout.worms)
                 else "share a face plane, and their bodies overlap" if key in racks
                 else "share a face plane, and their tips overlap")
        theta = racks[key][3] if key in racks else 0.0
        out.append(error(
            "cad-body-interference",
            f"`{a}` and `{b}` do not mesh but {where} by {depth:.4g} mm (`{pa}`, `{pb}`)", gears[a].span,
            labels=(Label(gears[b].span, f"`{b}` declared here"),),
            notes=(_travel_note(layout, theta),) if key in racks and abs(theta) > 1e-9 else (),
            help=_rack_help(layout, key, (meshing, others, outer)) if key in racks else
            "the CAD layout puts gears in mesh on one face plane; change the tooth counts "
            "so the tip circles clear, or give one gear its own body on a separate plane"))
    return out


def _rack_help(layout: Layout, key: frozenset, compared: tuple) -> str:
    """The cure for a rack in the way: the most teeth, fewer than its own, whose bar clears
    over its travel (`teeth_that_clear`, re-checked); else leave its `at` out, and the
    layout gives it a slot of its own at its pinion (gearlang.cad.layout.axes.rack_slots)."""
    from gearlang.cad.checks.racks import teeth_that_clear
    from gearlang.model import GearKind, JointKind
    train = layout.train
    for rack in sorted(g for g in key if train.gears[g].kind is GearKind.RACK):
        teeth = teeth_that_clear(layout, rack, *compared)
        if teeth is not None:
            other = next(iter(key - {rack}), rack)
            return (f"give `{rack}` {teeth} teeth: a bar that short still carries its pinions, and over "
                    f"its travel, which shortens with it, clears `{other}`: "
                    f"`rack {rack.split('.')[-1]} (teeth = {teeth})`")
    stated = [j for j in train.joints if j.kind is JointKind.PRISMATIC and j.position is not None
              and any(train.gears[g].body == j.body for g in key)]
    if stated:
        j = stated[-1]
        return (f"write `prismatic {j.body} -> {j.base}` without `at`: the layout then gives each "
                f"rack of a pinion a side of its own (below, above, then further face planes)")
    return "give the rack a place clear of the other body (`at` on its prismatic joint), or a pinion of its own"


def _travel_note(layout: Layout, theta: float) -> str:
    """Where along the racks' travel two bodies come nearest (the layout is built at 0)."""
    from gearlang.cad.checks.racks import travel
    lo, hi = travel(layout)
    return (f"deepest at input angle {math.degrees(theta):.4g} deg, within the racks' travel "
            f"of {math.degrees(lo):.4g} to {math.degrees(hi):.4g} deg (every pinion on its bar's teeth)")
