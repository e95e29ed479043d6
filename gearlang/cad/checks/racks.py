"""Racks in the CAD checks: whether each bar's teeth reach the paths of contact of all its
pinions (`cad-rack-too-short`), and the travel that follows: the input angles over which
every rack keeps every pinion's path of contact on its teeth (`travel`), the range the
clearance check (gearlang.cad.checks.clearance) slides the bars over.

A pinion's path of contact on a rack runs from the pitch point (its axis' foot f on the
bar) along the line of action both ways, to the pinion's tip circle, g_f = sqrt(r_a^2 -
r_b^2) - r sin(a_t), and to the rack's tip line, g_a = (r - a + h_a) / sin(a_t) (a: axis to
pitch line); either flank, so along the bar it spans f -+ e, e = max(g_f, g_a) cos(a_t).
A bar of z teeth ends half a pitch past its end teeth (gearlang.cad.profiles.rack), sheared
by b tan(beta) over its face: it carries the pinion while those ends, at every height of
the face, lie past f -+ e. No OCP import here.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from gearlang.cad.spec import MM
from gearlang.diagnostics import Diagnostic, Label, error

if TYPE_CHECKING:
    from gearlang.cad.layout.placement import Layout, PairFigures, Placement


def bar_ends(layout: Layout, rack: str, count: int | None = None) -> tuple[float, float]:
    """(lo, hi): the bar's ends on its local x that hold at every height of its face (a
    sheared bar's ends move by b tan(beta) up the face); `count` teeth instead of its own."""
    from gearlang.cad.layout.phases import rack_phase
    spec = layout.specs[rack]
    x0, n, shear = rack_phase(spec, layout, rack, count)
    p = math.pi * spec.transverse_module
    first = -(n // 2)
    lo = x0 + first * p - p / 2 + max(shear, 0.0)
    hi = x0 + (first + n - 1) * p + p / 2 + min(shear, 0.0)
    return lo, hi


def contacts(layout: Layout) -> list[tuple[Placement, str, Placement, str, float, float]]:
    """(rack instance, rack, pinion instance, pinion, f, e) for every pinion in mesh with a
    rack: f the foot of its axis on the bar's local x, e how far its path reaches either
    side (gearlang.cad.layout.phases.contact_reach)."""
    from gearlang.cad.layout.phases import rack_contacts
    from gearlang.model import BodyKind
    out: list[tuple[Placement, str, Placement, str, float, float]] = []
    for pr in layout.bodies.values():
        if pr.kind is not BodyKind.RACK:
            continue
        for rack in pr.gears:
            out.extend((pr, rack, pg, pinion, f, e) for pg, pinion, f, e in rack_contacts(layout, pr, rack))
    return out


def rate(p: Placement) -> float:
    """How fast (mm per radian of input) a rack instance moves along its bar's local +x."""
    return p.ratio * MM * math.cos(p.slide - p.rack_turn)


def travel(layout: Layout) -> tuple[float, float]:
    """(lo, hi) input angles (rad) over which every rack keeps the path of contact of each
    of its pinions on its teeth: the bar moved by rate * theta must have lo_bar <= f - e and
    hi_bar >= f + e; the common range of all racks, always holding 0 (the pose the layout
    is built at; a bar that misses at 0 is `cad-rack-too-short`)."""
    low, high = -math.inf, math.inf
    for pr, rack, _, _, f, e in contacts(layout):
        k = rate(pr)
        if abs(k) < 1e-12:
            continue
        lo, hi = bar_ends(layout, rack)
        a, b = (f + e - hi) / k, (f - e - lo) / k   # the shifts s = k theta that keep it
        low, high = max(low, min(a, b)), min(high, max(a, b))
    if low > high or math.isinf(low) and math.isinf(high):
        return 0.0, 0.0
    return min(low, 0.0), max(high, 0.0)


def teeth_to_reach(layout: Layout, rack: str, need: tuple[float, float]) -> int:
    """The fewest teeth whose bar ends (phased as laid out) lie past need = (lo, hi)."""
    n = max(layout.specs[rack].teeth, 3)
    while n < 100000:
        lo, hi = bar_ends(layout, rack, n)
        if lo <= need[0] + 1e-9 and hi >= need[1] - 1e-9:
            return n
        n += 1
    return n


def reach_diagnostics(layout: Layout) -> list[Diagnostic]:
    """`cad-rack-too-short` for each pinion whose path of contact runs off its rack's bar
    at input angle 0, with the teeth that would carry every pinion of that rack."""
    from gearlang.model import MeshKind
    train = layout.train
    found = contacts(layout)
    out: list[Diagnostic] = []
    for pr, rack, pg, pinion, f, e in found:
        lo, hi = bar_ends(layout, rack)
        if lo <= f - e + 1e-9 and hi >= f + e - 1e-9:
            continue
        mine = [(ff, ee) for q, r, _, _, ff, ee in found if q is pr and r == rack]
        need = (min(ff - ee for ff, ee in mine), max(ff + ee for ff, ee in mine))
        teeth = teeth_to_reach(layout, rack, need)
        mesh = next(m for m in train.meshes if m.kind is MeshKind.RACK and {m.a, m.b} == {rack, pinion})
        gear = train.gears[rack]
        out.append(error(
            "cad-rack-too-short",
            f"the bar of `{rack}` ({layout.specs[rack].teeth} teeth, {lo:.4g} to {hi:.4g} mm along it) "
            f"does not reach the path of contact of `{pg.name}` ({f - e:.4g} to {f + e:.4g} mm)",
            mesh.span, label="this mesh would be built off the end of the bar",
            labels=(Label(gear.attribute_spans.get("teeth", gear.span), f"`{rack}`'s length"),),
            notes=(f"`{pg.name}`'s axis stands {f:.4g} mm along the bar from its origin; its path "
                   f"of contact reaches e = {e:.4g} mm either side of the pitch point",),
            help=f"give the rack {teeth} teeth, enough for every pinion on it: "
                 f"`rack {rack.split('.')[-1]} (teeth = {teeth})`"))
    return out


def moving_rack_diagnostics(layout: Layout) -> list[Diagnostic]:
    """`cad-unsupported-mesh` for a rack mesh the layout cannot pose: a pinion carried round
    a turning carrier, or a rack whose prismatic joint is on a turning body. The layout slides
    a bar along a fixed line of the ground, so such a bar would not follow its pinion, and
    neither its reach, its travel nor its clearance could be judged."""
    from gearlang.cad.layout.placement import base_of
    from gearlang.model import MeshKind
    train = layout.train
    out: list[Diagnostic] = []
    done: set[frozenset] = set()
    for pr, rack, pg, pinion, _, _ in contacts(layout):
        base = base_of(train, pr.body)[0]
        riding = next((q for q in layout.bodies.values() if q.body == base and base != train.ground), None)
        carried = layout.bodies[pg.carrier] if pg.carrier is not None else None
        moving = [q for q in (riding, carried) if q is not None and abs(q.ratio) > 1e-12]
        key = frozenset((rack, pinion))
        if not moving or key in done:
            continue
        done.add(key)
        mesh = next(m for m in train.meshes if m.kind is MeshKind.RACK and {m.a, m.b} == {rack, pinion})
        why = (f"`{pinion}` goes round `{carried.body}`" if carried in moving and carried is not None
               else f"`{rack}` slides on `{base}`, which turns")
        out.append(error(
            "cad-unsupported-mesh",
            f"the CAD commands do not build a rack mesh whose pinion or bar is carried round "
            f"(`{mesh.a} -- {mesh.b}`: {why})", mesh.span,
            labels=tuple(Label(train.gears[n].span, f"`{n}` declared here") for n in (rack, pinion)),
            notes=("the layout slides a bar along a fixed line of the ground beside a pinion on a "
                   "fixed axis; its reach, travel and clearance are judged so",),
            help=f"the analysis still covers it; the CAD commands build a rack on the ground "
                 f"(`prismatic {rack.split('.')[-1]} -> {train.ground}`) meshing a pinion on a fixed axis"))
    return out


def pose_diagnostics(layout: Layout, at: float) -> list[Diagnostic]:
    """`cad-pose-outside-travel` for each bar that the pose at input angle `at` (rad) slides
    off the path of contact of one of its pinions (`at` outside the racks' `travel`), on
    that mesh, its help a pose within the travel and the fewest teeth whose bar (laid out as
    its own is) carries every pinion of that rack at `at`."""
    from gearlang.model import MeshKind
    low, high = travel(layout)
    if low - 1e-12 <= at <= high + 1e-12:
        return []
    found = contacts(layout)
    out: list[Diagnostic] = []
    done: set[str] = set()
    for pr, rack, pg, pinion, f, e in found:
        k = rate(pr)
        lo, hi = bar_ends(layout, rack)
        s = k * at   # the bar's slide along its own x
        if pr.name in done or abs(k) < 1e-12 or lo + s <= f - e + 1e-9 and hi + s >= f + e - 1e-9:
            continue
        done.add(pr.name)
        mine = [(ff, ee) for q, r, _, _, ff, ee in found if q is pr and r == rack]
        need = (min(ff - ee for ff, ee in mine) - s, max(ff + ee for ff, ee in mine) - s)
        teeth = teeth_to_reach(layout, rack, need)
        mesh = next(m for m in layout.train.meshes if m.kind is MeshKind.RACK and {m.a, m.b} == {rack, pinion})
        gear = layout.train.gears[rack]
        lo_deg, hi_deg = math.degrees(low), math.degrees(high)
        inside = math.trunc(min(max(math.degrees(at), lo_deg), hi_deg))   # 0 is always inside
        out.append(error(
            "cad-pose-outside-travel",
            f"at input angle {math.degrees(at):.4g} deg the bar of `{rack}` has slid {s:+.4g} mm, off the "
            f"path of contact of `{pg.name}` (the bar {lo + s:.4g} to {hi + s:.4g} mm, the path "
            f"{f - e:.4g} to {f + e:.4g} mm along it)",
            mesh.span, label="this mesh would be posed off the end of the bar",
            labels=(Label(gear.attribute_spans.get("teeth", gear.span), f"`{rack}`'s length"),),
            notes=(f"the racks' travel, where every rack keeps every pinion's path of contact on its "
                   f"teeth, is {lo_deg:.4g} to {hi_deg:.4g} deg of the input",),
            help=f"pose it within the travel (`--at {inside}deg`), or give the rack {teeth} teeth, "
                 f"enough at {math.degrees(at):.4g} deg: `rack {rack.split('.')[-1]} (teeth = {teeth})`"))
    return out


Box = tuple[float, float, float, float, float, float, float, float]   # cx, cy, c, s, hx, hy, z0, z1
TOLERANCE = 1e-6   # mm


def rack_boxes(layout: Layout) -> list[tuple[str, str, Box, tuple[float, float]]]:
    """(instance, rack, box, velocity) of every rack: its outline's extent as a rectangle
    with centre (cx, cy), axes (c, s) and (-s, c), half sides hx, hy, between heights z0
    and z1, at input angle 0; and how fast it moves (mm per radian of input, base frame)."""
    from gearlang.cad.layout.phases import rack_phase
    from gearlang.cad.profiles.rack import rack_outline
    out = []
    for p in layout.bodies.values():
        for g in p.gears:
            if layout.train.gears[g].kind.value != "rack":
                continue
            spec = layout.specs[g]
            x0, count, shear = rack_phase(spec, layout, g)
            xs, ys = zip(*rack_outline(spec, x0, count))
            lx, ly = (min(xs) + max(xs) + shear) / 2, (min(ys) + max(ys)) / 2
            c, s = math.cos(p.rack_turn), math.sin(p.rack_turn)
            z0 = p.z.get(g, 0.0)
            v = p.ratio * MM
            out.append((p.name, g, (p.x + c * lx - s * ly, p.y + s * lx + c * ly, c, s,
                                    (max(xs) - min(xs) + abs(shear)) / 2, (max(ys) - min(ys)) / 2,
                                    z0, z0 + spec.face_width), (v * math.cos(p.slide), v * math.sin(p.slide))))
    return out


def box_depth(a: Box, b: Box) -> float:
    """How far two rectangles overlap: the least overlap of their projections on the four
    side directions (separating axes); <= 0 when apart."""
    depth = math.inf
    for c, s in ((a[2], a[3]), (-a[3], a[2]), (b[2], b[3]), (-b[3], b[2])):
        reach = [abs(c * q[2] + s * q[3]) * q[4] + abs(-c * q[3] + s * q[2]) * q[5] for q in (a, b)]
        gap = abs(c * (a[0] - b[0]) + s * (a[1] - b[1]))
        depth = min(depth, reach[0] + reach[1] - gap)
    return depth


def disc_depth(box: Box, x: float, y: float, radius: float) -> float:
    """How far a disc of `radius` about (x, y) reaches into the rectangle `box`."""
    u, v = x - box[0], y - box[1]
    along, across = abs(box[2] * u + box[3] * v), abs(-box[3] * u + box[2] * v)
    return radius - math.hypot(max(along - box[4], 0.0), max(across - box[5], 0.0))


def closest(span: tuple[float, float], offset: tuple[float, float], d: tuple[float, float]) -> float:
    """The input angle in `span` where a body moving by d theta (mm/rad) relative to another
    comes nearest to it, `offset` (mm) away at theta = 0: offset . d / |d|^2, clamped."""
    dd = d[0] ** 2 + d[1] ** 2
    if dd < 1e-18:
        return 0.0
    return min(max((offset[0] * d[0] + offset[1] * d[1]) / dd, span[0]), span[1])


def _moved(box: Box, d: tuple[float, float], theta: float) -> Box:
    return (box[0] + d[0] * theta, box[1] + d[1] * theta) + box[2:]


def orbit_deepest(layout: Layout, box: Box, d: tuple[float, float], span: tuple[float, float],
                  name: str, radius: float) -> tuple[float, float]:
    """(depth, input angle): how far the disc of `radius` about the axis of instance `name`,
    a planet carried round its carrier (Layout.axis_at), reaches into `box` moving by
    d theta, where it reaches deepest within `span`: sampled at least every degree of the
    orbit and every half millimetre of the bar's slide (at most 20000 steps), then refined
    by golden section between the best sample's neighbours."""
    placement = layout.bodies[name]

    def depth(theta: float) -> float:
        x, y = layout.axis_at(placement, theta)
        return disc_depth(_moved(box, d, theta), x, y, radius)
    width = span[1] - span[0]
    if width <= 1e-12:
        return depth(span[0]), span[0]
    turn = abs(layout.bodies[placement.carrier].ratio) if placement.carrier is not None else 0.0
    steps = min(20000, max(16, math.ceil(width * turn / math.radians(1.0)),
                           math.ceil(width * math.hypot(*d) / 0.5)))
    thetas = [span[0] + width * k / steps for k in range(steps + 1)]
    depths = [depth(t) for t in thetas]
    best = max(range(len(thetas)), key=depths.__getitem__)
    lo, hi = thetas[max(best - 1, 0)], thetas[min(best + 1, steps)]
    ratio = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        m1, m2 = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        if depth(m1) >= depth(m2):
            hi = m2
        else:
            lo = m1
    refined = (lo + hi) / 2
    return max((depths[best], thetas[best]), (depth(refined), refined))


def rack_clearances(layout: Layout, meshing: set, others: list[tuple[str, str, float, float, float, float]],
                    outer: dict[str, float]) -> dict[frozenset, tuple[str, str, float, float]]:
    """(instance, instance, depth, input angle) for each two racks of different bodies
    whose bars overlap on overlapping face heights, and each rack and external gear in no
    mesh with it whose tip disc (radius `outer`) reaches into its bar: each at the input
    angle of the racks' `travel` where the two come nearest (the bars slide along their
    length, the gears' discs stay; a planet's disc goes round its orbit, `orbit_deepest`),
    so the bars clear over their whole travel."""
    found: dict[frozenset, tuple[str, str, float, float]] = {}
    span = travel(layout)
    boxes = rack_boxes(layout)
    for i, (pa, a, box, va) in enumerate(boxes):
        mates = []
        for pb, b, other, vb in boxes[i + 1:]:
            d = (va[0] - vb[0], va[1] - vb[1])
            theta = closest(span, (other[0] - box[0], other[1] - box[1]), d)
            mates.append((pb, b, box_depth(_moved(box, d, theta), other), other[6:], theta))
        for pb, b, xb, yb, z0, z1 in others:
            if frozenset((a, b)) in meshing:
                continue
            if layout.bodies[pb].carrier is not None:   # a planet: round its orbit
                depth, theta = orbit_deepest(layout, box, va, span, pb, outer[b])
                mates.append((pb, b, depth, (z0, z1), theta))
                continue
            theta = closest(span, (xb - box[0], yb - box[1]), va)
            mates.append((pb, b, disc_depth(_moved(box, va, theta), xb, yb, outer[b]), (z0, z1), theta))
        for pb, b, depth, (z0, z1), theta in mates:
            if pb == pa or min(box[7], z1) - max(box[6], z0) <= TOLERANCE:
                continue
            key = frozenset((a, b))
            if depth > TOLERANCE and (key not in found or depth > found[key][2]):
                found[key] = (pa, pb, depth, theta)
    return found


def teeth_that_clear(layout: Layout, rack: str, meshing: set, others: list[tuple[str, str, float, float, float, float]],
                     outer: dict[str, float]) -> int | None:
    """The most teeth, fewer than the rack's own, whose bar (laid out as this one is, and
    its travel with it: a shorter bar slides less far) still carries every pinion of it and
    clears every body `rack_clearances` compares it with over its whole travel, each count
    re-checked so; None when no count down to the fewest that carry its pinions does. (A bar
    that carries its pinions at n teeth carries them at n + 1: the search stops there.)"""
    import dataclasses
    spec = layout.specs[rack]
    for n in range(spec.teeth - 1, 2, -1):
        trial = dataclasses.replace(layout, specs={**layout.specs, rack: spec.with_(teeth=n)})
        if reach_diagnostics(trial):
            return None
        if not any(rack in key for key in rack_clearances(trial, meshing, others, outer)):
            return n
    return None
