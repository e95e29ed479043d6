"""Where every axis and face plane goes: given positions first, then along the meshes at
the operating centre distance (planets on their carrier: gearlang.cad.layout.planets;
bevel mates about the cone apex: gearlang.cad.layout.bevel); meshing gears share a face
plane, the gears of one body stack along its axis, and mates that would run through each
other get planes of their own.

The racks of one pinion (`rack_slots`) take slots in turn: below the pinion, above it, then
below and above again on a face plane of their own each pair further along the pinion's
axis (the pinion lengthened to span them), so no two share a side of one plane. A rack
with `at` keeps its place, on the pinion's plane and on the side the analysis reads from
the two `at`s (kinematics/senses.rack_side); the racks without `at` take the free slots in
the order of their meshes. No OCP import here.
"""

from __future__ import annotations

import math


from gearlang.analysis.geometry.axes import off_main_axis
from gearlang.cad.layout.bevel import place_bevel
from gearlang.cad.layout.placement import (Layout, PairFigures, Placement, base_of, carrier_bodies,
                                           copies)
from gearlang.cad.layout.planets import place_central, place_planet_mate, place_planets
from gearlang.model import BodyKind, MeshKind, Train
from gearlang.records import dataclass


@dataclass(frozen=True)
class RackSlot:
    """Where one rack meshes its pinion gear: face plane `plane` (0: the pinion's own, k: k
    steps of 1.2 face widths along its axis), above or below it, `stated` by an `at`."""

    pinion: str
    plane: int
    above: bool
    stated: bool

    @property
    def turn(self) -> float:
        """The bar's turn about z: teeth up (0) below the pinion, down (pi) above it."""
        return math.pi if self.above else 0.0

    @property
    def slide(self) -> float:
        """The direction the rack's speed is measured along: the base's +X with an `at`
        (language.md); without one the rack's own +x, the way a positive turn of the pinion
        drives it (v = w r, as the analysis takes a rack with no stated place)."""
        return 0.0 if self.stated else self.turn


def rack_slots(train: Train) -> dict[str, RackSlot]:
    """Each rack's slot at the pinion gear of its first rack mesh: a rack with `at` on the
    pinion's plane, above it when its pitch line lies above the pinion's stated `at`;
    the others in mesh order take slot j = 0, 1, 2, .. (plane j // 2, below for even j,
    above for odd), skipping the slots the stated racks hold."""
    pinion_of: dict[str, str] = {}
    for mesh in train.meshes:
        if mesh.kind is MeshKind.RACK:
            rack, pinion = (mesh.a, mesh.b) if train.gears[mesh.a].kind.value == "rack" else (mesh.b, mesh.a)
            pinion_of.setdefault(rack, pinion)
    out: dict[str, RackSlot] = {}
    for pinion in dict.fromkeys(pinion_of.values()):
        racks = [r for r, p in pinion_of.items() if p == pinion]
        taken: set[tuple[int, bool]] = set()
        for rack in racks:
            base, pos = base_of(train, train.gears[rack].body)
            if pos is None:
                continue
            pbase, ppos = base_of(train, train.gears[pinion].body)
            above = ppos is not None and pbase == base and pos[1] > ppos[1]
            out[rack] = RackSlot(pinion, 0, above, True)
            taken.add((0, above))
        slot = 0
        for rack in racks:
            if rack in out:
                continue
            while (slot // 2, slot % 2 == 1) in taken:
                slot += 1
            out[rack] = RackSlot(pinion, slot // 2, slot % 2 == 1, False)
            slot += 1
    return out


def _place_rack_mate(layout: Layout, pa: Placement, pb: Placement, a_dist: float) -> None:
    """A rack at its slot below or above its placed pinion, its pitch line `a_dist` from
    the pinion's axis; or a pinion `a_dist` from a placed rack's pitch line, on the side
    its teeth face (the bar's local +y)."""
    slots = rack_slots(layout.train)
    if pb.kind is BodyKind.RACK:
        slot = slots.get(pb.gears[0]) if pb.gears else None
        above = slot is not None and slot.above
        pb.x, pb.y = pa.x, pa.y + (a_dist if above else -a_dist)
    else:
        c, s = math.cos(pa.rack_turn), math.sin(pa.rack_turn)
        along = _clear_along(layout, pa, pb)
        pb.x = pa.x + along * c - a_dist * s
        pb.y = pa.y + along * s + a_dist * c
    pb.placed = True


def _clear_along(layout: Layout, rack: Placement, pinion: Placement) -> float:
    """How far along a placed rack's bar (its local +x from the bar's origin) a further
    pinion goes: 0 for its first, else past every pinion already placed on the bar's tooth
    side, its axis r_a + r_a' + m beyond theirs, so the tip circles clear by a module."""
    train, specs = layout.train, layout.specs
    rack_gear = rack.gears[0]
    ra = max(specs[g].tip_radius for g in pinion.gears)
    c, s = math.cos(rack.rack_turn), math.sin(rack.rack_turn)
    along = 0.0
    for mesh in train.meshes:
        if mesh.kind is not MeshKind.RACK or rack_gear not in (mesh.a, mesh.b):
            continue
        mate = mesh.b if mesh.a == rack_gear else mesh.a
        for q in layout.bodies.values():
            if q is pinion or not q.placed or mate not in q.gears:
                continue
            u, v = q.x - rack.x, q.y - rack.y
            if -u * s + v * c > 0:   # on the teeth's side
                along = max(along, u * c + v * s + specs[mate].tip_radius + ra + specs[rack_gear].module)
    return along


def orient_racks(layout: Layout) -> None:
    """Every rack's bar turn and slide direction from its slot (`rack_slots`)."""
    slots = rack_slots(layout.train)
    for p in layout.bodies.values():
        if p.kind is BodyKind.RACK and p.gears and p.gears[0] in slots:
            slot = slots[p.gears[0]]
            p.rack_turn, p.slide = slot.turn, slot.slide


def rack_planes(layout: Layout) -> None:
    """Racks in slots past the first plane: 1.2 pinion face widths further along the
    pinion's axis per plane (a helical rack's teeth phased for that height by
    gearlang.cad.layout.phases.rack_phase); the pinion lengthened to span every plane."""
    planes: dict[str, int] = {}
    for rack, slot in rack_slots(layout.train).items():
        planes[slot.pinion] = max(planes.get(slot.pinion, 0), slot.plane)
        if slot.plane == 0:
            continue
        step = 1.2 * layout.specs[slot.pinion].face_width
        z0 = next(p.z[slot.pinion] for p in layout.bodies.values() if slot.pinion in p.gears)
        for p in layout.bodies.values():
            if rack in p.gears:
                p.z[rack] = z0 + step * slot.plane
    for pinion, top in planes.items():
        if top > 0:
            spec = layout.specs[pinion]
            layout.specs[pinion] = spec.with_(face_width=spec.face_width * (1.2 * (top + 1) - 0.2))


def place_axes(layout: Layout) -> None:
    """Axes: given positions first; then along meshes at the operating centre distance."""
    train = layout.train
    orient_racks(layout)
    for p in layout.bodies.values():
        base, pos = base_of(train, p.body)
        if pos is not None and base == train.ground:
            p.x, p.y, p.placed = pos[0], pos[1], True
    gear_body = {g: train.gears[g].body for g in train.gears}
    roots = [p for p in layout.bodies.values() if p.placed] or list(layout.bodies.values())[:1]
    for r in roots[:1]:
        r.placed = True
    changed = True
    while changed:
        changed = False
        for pair in layout.pairs:
            for a, b in ((pair.a, pair.b), (pair.b, pair.a)):
                for pa in copies(layout, gear_body[a]):
                    if not pa.placed:
                        continue
                    for pb in copies(layout, gear_body[b]):
                        if pb.placed:
                            continue
                        _place_mate(layout, pa, pb, pair)
                        changed = True
        if not changed:
            # coaxial members with nothing to hold them apart (carriers, shafts, an idle ring)
            for p in layout.bodies.values():
                if not p.placed:
                    base, _ = base_of(train, p.body)
                    host = next((q for q in layout.bodies.values() if q.placed and base_of(train, q.body)[0] == base
                                 and q.carrier is None), None)
                    p.x, p.y = (host.x, host.y) if host else (0.0, 0.0)
                    p.placed = True
                    changed = True
                    break


def _place_mate(layout: Layout, pa: Placement, pb: Placement, pair: PairFigures) -> None:
    """Place `pb` by its mesh `pair` with placed instance `pa` (every copy of a planet body)."""
    train = layout.train
    base_b, _ = base_of(train, pb.body)
    base_a, _ = base_of(train, pa.body)
    a_dist = pair.center_distance
    carriers = carrier_bodies(train)
    if pair.kind is MeshKind.BEVEL:   # apexes meet; b turned by the shaft angle about it
        place_bevel(layout, pa, pb, pair, _shaft_angle(layout, pair))
        return
    if pb.kind is BodyKind.RACK or pa.kind is BodyKind.RACK:
        _place_rack_mate(layout, pa, pb, a_dist)
        return
    if base_b in carriers and base_b == base_a and pa.carrier is not None:
        # a planet meshing a planet of the same carrier (double planet, Ravigneaux)
        place_planet_mate(layout, pa, pb, pair)
        return
    if base_b in carriers and base_b != base_a:
        # a planet: its carrier is coaxial with the central gear; copies at 2 pi k / n
        place_planets(layout, pa, pb, base_b, a_dist)
        return
    if base_a in carriers and base_b != base_a and pa.carrier is not None:
        # from a planet back to a central gear: coaxial with the carrier
        place_central(layout, pa, pb)
        return
    # fixed axes: the main axis when the analysis puts the body there (no `at`, nothing
    # placing it elsewhere: a reverted train's output beside its input), or when it is free,
    # at the right distance; else the first free direction, +x first, then round in 30 degree steps
    reps = train.rigid_groups()
    main = base_b == train.ground and base_of(train, pb.body)[1] is None \
        and reps.get(pb.body, pb.body) not in off_main_axis(train)
    if pb.body not in carriers and abs(math.hypot(pa.x, pa.y) - a_dist) < 1e-6 * max(1.0, a_dist) \
            and (main or all(math.hypot(q.x, q.y) > 1e-6 for q in layout.bodies.values() if q.placed)):
        pb.x, pb.y, pb.placed = 0.0, 0.0, True
        return
    for step in range(12):
        gamma = step * math.pi / 6 * (1 if step % 2 == 0 else -1)
        x, y = pa.x + a_dist * math.cos(gamma), pa.y + a_dist * math.sin(gamma)
        if all(math.hypot(x - q.x, y - q.y) > 1e-6 for q in layout.bodies.values() if q.placed):
            break
    pb.x, pb.y, pb.placed = x, y, True


def _shaft_angle(layout: Layout, pair: PairFigures) -> float:
    mesh = next(m for m in layout.train.meshes if (m.a, m.b) == (pair.a, pair.b))
    if mesh.shaft_angle is None:
        return math.pi / 2
    return float(layout.train.bind(mesh.shaft_angle))


def place_faces(layout: Layout) -> None:
    """Axial positions: meshing gears share a face plane; gears of one compound body stack
    along the axis with a gap of a fifth of the face width."""
    train = layout.train
    z: dict[str, float] = {}
    order = list(train.gears)
    while len(z) < len(order):
        seed = next(g for g in order if g not in z)
        z[seed] = 0.0
        stack = [seed]
        while stack:
            g = stack.pop()
            body = train.bodies[train.gears[g].body]
            gears = list(body.gears)
            if g in gears:
                i = gears.index(g)
                for j, other in enumerate(gears):
                    if other in z:
                        continue
                    offset = 0.0
                    lo, hi = sorted((i, j))
                    for k in range(lo, hi):
                        offset += layout.specs[gears[k]].face_width * 1.2
                    z[other] = z[g] + (offset if j > i else -offset)
                    stack.append(other)
            planes: dict[object, float] = {}   # mates that would collide -> their face height
            counts: dict[bool, int] = {}
            for mesh in train.meshes:
                if g in (mesh.a, mesh.b):
                    other = mesh.b if mesh.a == g else mesh.a
                    key = _plane_key(layout, g, other, counts)
                    if key is not None and key not in planes:
                        planes[key] = z[g] + 1.2 * layout.specs[g].face_width * len(planes)
                    if other not in z:
                        z[other] = planes.get(key, z[g])
                        stack.append(other)
            if len(planes) > 1:   # one long gear spanning the planes of its mates
                spec = layout.specs[g]
                layout.specs[g] = spec.with_(face_width=spec.face_width * (1.2 * len(planes) - 0.2))
    for p in layout.bodies.values():
        for g in p.gears:
            p.z[g] = z.get(g, 0.0)


def stack_groups(layout: Layout) -> None:
    """Move each group of gears (linked by meshes and bodies) along the axis past the
    groups before it when their swept discs overlap: two planetary sets on one axis whose
    only link is a carrier body (`C1 = R2`) get planes of their own. Runs once the axes
    are placed; groups with a bevel mesh keep their heights (their apexes set them)."""
    train = layout.train
    groups: list[set[str]] = []
    for g in train.gears:
        linked = {g} | set(train.bodies[train.gears[g].body].gears)
        linked |= {m.b if m.a == g else m.a for m in train.meshes if g in (m.a, m.b)}
        touching = [grp for grp in groups if grp & linked]
        merged = set().union(linked, *touching)
        groups = [grp for grp in groups if not grp & linked] + [merged]
    order = list(train.gears)
    groups.sort(key=lambda grp: min(order.index(g) for g in grp))
    bevels = {n for m in train.meshes if m.kind is MeshKind.BEVEL for n in (m.a, m.b)}
    z = {g: p.z[g] for p in layout.bodies.values() for g in p.gears}
    placed: list[str] = []
    for grp in groups:
        new = [g for g in order if g in grp and g in z]
        if placed and not grp & bevels and any(_discs_overlap(layout, a, b) for a in new for b in placed):
            top = max(z[g] + layout.specs[g].face_width for g in placed)
            shift = top + 0.2 * max(layout.specs[g].face_width for g in new) - min(z[g] for g in new)
            for g in new:
                z[g] += shift
        placed += new
    for p in layout.bodies.values():
        for g in p.gears:
            p.z[g] = z[g]


def _discs(layout: Layout, gear: str) -> list[tuple[float, float, float]]:
    """(x, y, radius) of the discs gear `gear` sweeps: round its own axis, or round its
    carrier's for a planet (a ring's rim counted generously)."""
    spec = layout.specs[gear]
    reach = spec.root_radius * 1.25 + spec.module if spec.internal else spec.tip_radius
    out = []
    for p in copies(layout, layout.train.gears[gear].body):
        if p.carrier is not None:
            c = layout.bodies[p.carrier]
            out.append((c.x, c.y, p.orbit_radius + reach))
        else:
            out.append((p.x, p.y, reach))
    return out


def _discs_overlap(layout: Layout, a: str, b: str) -> bool:
    return any(math.hypot(xa - xb, ya - yb) < ra + rb for xa, ya, ra in _discs(layout, a)
               for xb, yb, rb in _discs(layout, b))


def _plane_key(layout: Layout, g: str, other: str, counts: dict[bool, int]) -> object:
    """Which face plane `other` takes along `g`: mates that would run through each other
    get planes of their own (Simpson's two planet sets on one sun, Fergusson's two rings on
    one planet), the rest share g's. None: g's own plane."""
    mine, theirs = _planet_carrier(layout, g), _planet_carrier(layout, other)
    if theirs is not None and theirs != mine:
        return ("carrier", theirs) if mine is None else None
    if mine is not None and theirs is None:   # a central gear, coaxial with the carrier
        internal = layout.specs[other].internal
        counts[internal] = counts.get(internal, 0) + 1
        return ("base",) if counts[internal] == 1 else ("central", internal, counts[internal])
    return None


def _planet_carrier(layout: Layout, gear: str) -> str | None:
    """The carrier body a gear's body turns on, if it is a planet (Simpson's two sets
    share one sun: each set gets its own face plane along the sun)."""
    base, _ = base_of(layout.train, layout.train.gears[gear].body)
    body = layout.train.bodies.get(base) if base is not None else None
    return base if body is not None and base in carrier_bodies(layout.train) else None
