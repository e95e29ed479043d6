"""Tooth phases: every gear's tooth 0 (space 0 of an internal gear) turned so that each
mesh has a tooth in a space, by walking the meshes from the first gear; and the assembly
condition that copies of a planet then meet the ring in phase.

Phase of a gear: the angle `phi` of its tooth 0 (external) or space 0 (internal). Along
the line of centres (direction gamma from A to B) gear A sits u_A = (gamma - phi_A) z_A /
2 pi pitches from a tooth centre (`placement.pitch_fraction`); an external pair needs
u_A + u_B = 1/2 (a tooth in a space, backlash centred), an internal pair u_pinion =
u_ring, a rack u_gear - u_rack = 1/2 (`rack_phase`). Each relation
is kept by rolling, so posing at input angle theta only turns every body by its speed
ratio times theta (and carries planet axes round with their carrier). Copies of a planet
at 2 pi k / n keep the sun relation by their own phase; the ring relation then holds
exactly when (N_s + N_r)/n is an integer (Eq. 1.27-1.28), which `assembly_condition`
reports. Bevel mates are phased on their pitch line (gearlang.cad.layout.bevel). No OCP
import here.
"""

from __future__ import annotations

import math

from gearlang.cad.layout.bevel import contact_angles, phase_errors
from gearlang.cad.layout.placement import Layout, PairFigures, Placement, base_of, in_mesh, pitch_fraction
from gearlang.cad.layout.worm import worm_mate_phase
from gearlang.cad.spec import GearSpec
from gearlang.model import GearKind, MeshKind


def place_phases(layout: Layout) -> None:
    """Tooth phases by walking the meshes from the first gear (see the module docstring)."""
    train, specs = layout.train, layout.specs
    known: dict[str, float] = {}   # instance:gear -> phi
    instances = {g: [p for p in layout.bodies.values() if g in p.gears] for g in train.gears}
    todo = [(p.name, g) for g in train.gears for p in instances[g]]
    if not todo:
        return
    known[f"{todo[0][0]}:{todo[0][1]}"] = 0.0
    progress = True
    while progress:
        progress = False
        for pair in layout.pairs:
            for a, b in ((pair.a, pair.b), (pair.b, pair.a)):
                for pa in instances[a]:
                    ka = f"{pa.name}:{a}"
                    if ka not in known:
                        continue
                    for pb in instances[b]:
                        kb = f"{pb.name}:{b}"
                        if kb in known or not _adjacent(pa, pb, pair):
                            continue
                        known[kb] = _mate_phase(layout, pa, a, known[ka], pb, b, pair)
                        progress = True
        if not progress:
            missing = [(p, g) for p, g in todo if f"{p}:{g}" not in known]
            if missing:
                known[f"{missing[0][0]}:{missing[0][1]}"] = 0.0
                progress = True
        # gears of one body turn together: relate siblings only through meshes (each has
        # its own phase), which the loop above already does
    for p in layout.bodies.values():   # a rack's teeth come from `rack_phase`, its phase 0
        for g in p.gears:
            rack = train.gears[g].kind is GearKind.RACK
            p.phase[g] = 0.0 if rack else known.get(f"{p.name}:{g}", 0.0)
    del specs


def _adjacent(pa: Placement, pb: Placement, pair: PairFigures) -> bool:
    if pair.kind is MeshKind.BEVEL:
        return True   # every instance pair of a bevel mesh shares the apex
    return in_mesh(pa, pb, pair)


def _mate_phase(layout: Layout, pa: Placement, a: str, phi_a: float, pb: Placement, b: str,
                pair: PairFigures) -> float:
    sa, sb = layout.specs[a], layout.specs[b]
    gamma = math.atan2(pb.y - pa.y, pb.x - pa.x)
    ga, gb = layout.train.gears[a], layout.train.gears[b]
    if gb.kind is GearKind.RACK:   # the rack's 'phase': x0 of its teeth (`rack_phase`)
        return rack_offset(layout, pb, b, pa, a, phi_a)
    if ga.kind is GearKind.RACK:   # a pinion with a rack tooth in its space
        return pinion_phase(layout, pa, a, phi_a, pb, b)
    if pair.kind is MeshKind.WORM:   # crossed axes: gearlang.cad.layout.worm
        return worm_mate_phase(layout, pa, a, phi_a, pb, b)
    if pair.kind is MeshKind.BEVEL:
        # contact on the pitch line in the plane of both axes (local angles g_a, g_b); a
        # tooth of one in a space of the other (u_a + u_b = 1/2)
        g_a, g_b = contact_angles(pa, pb)
        u = pitch_fraction(g_a, phi_a, sa.teeth)
        return g_b - (0.5 - u) * 2 * math.pi / sb.teeth
    if sb.internal:        # a pinion inside ring b; contact on the ray from b's centre to a
        gamma_r = math.atan2(pa.y - pb.y, pa.x - pb.x)
        u = pitch_fraction(gamma_r, phi_a, sa.teeth)
        return gamma_r - u * 2 * math.pi / sb.teeth
    if sa.internal:        # ring a, pinion b
        gamma_r = math.atan2(pb.y - pa.y, pb.x - pa.x)
        u = pitch_fraction(gamma_r, phi_a, sa.teeth)
        return gamma_r - u * 2 * math.pi / sb.teeth
    u = pitch_fraction(gamma, phi_a, sa.teeth)
    return gamma + math.pi - (0.5 - u) * 2 * math.pi / sb.teeth


def assembly_condition(layout: Layout) -> list[tuple[str, float]]:
    """For every internal mesh: the phase error (in pitches) of each pinion instance (the
    planet copies, a flexspline) against the ring on their line of centres, 0 when Eq. 1.28
    holds; then every bevel pinion on a carrier
    against both side gears (gearlang.cad.layout.bevel.phase_errors)."""
    out = []
    for pair in layout.pairs:
        if pair.kind is not MeshKind.INTERNAL:
            continue
        ring, pinion = (pair.a, pair.b) if layout.specs[pair.a].internal else (pair.b, pair.a)
        rings = [p for p in layout.bodies.values() if ring in p.gears]
        for pr in rings:
            for pp in (p for p in layout.bodies.values() if pinion in p.gears):
                gamma = math.atan2(pp.y - pr.y, pp.x - pr.x)
                up = pitch_fraction(gamma, pp.phase[pinion], layout.specs[pinion].teeth)
                ur = pitch_fraction(gamma, pr.phase[ring], layout.specs[ring].teeth)
                err = (up - ur + 0.5) % 1.0 - 0.5
                out.append((pp.name, err))
    return out + phase_errors(layout)


def rack_phase(spec: GearSpec, layout: object, name: str, count: int | None = None) -> tuple[float, int, float]:
    """(x0, teeth, shear) of a rack (gearlang.cad.profiles.rack's frame): x0 with
    u_gear - u_rack = 1/2 on the contact line (the gear's direction rack_turn - pi/2, its
    -y for a rack below it), moved along x by dz tan(beta) for a bar dz above the gear's
    bottom face (a rack on a plane of its own); the teeth, at least 3 (`count` instead of
    its own); the shear over the face, b tan(beta) of the mate (the solid and the flat
    export both use it). A rack without `at` (the layout's to place) is moved by whole
    pitches so that its bar, whose ends hold at every height of its face, is centred on
    the span its pinions' paths of contact need (`contact_span`): to the nearest pitch,
    ties to the lower x, so the fewest teeth that can carry that span do."""
    train = layout.train  # type: ignore[attr-defined]
    n = max(spec.teeth if count is None else count, 3)
    for mesh in train.meshes:
        if name in (mesh.a, mesh.b):
            mate = mesh.b if mesh.a == name else mesh.a
            break
    else:
        return 0.0, n, 0.0
    ms = layout.specs[mate]  # type: ignore[attr-defined]
    pg = next(p for p in layout.bodies.values() if mate in p.gears)  # type: ignore[attr-defined]
    pr = next(p for p in layout.bodies.values() if name in p.gears)  # type: ignore[attr-defined]
    x0 = rack_offset(layout, pr, name, pg, mate, pg.phase[mate])  # type: ignore[arg-type]
    shear = spec.face_width * math.tan(ms.helix)
    span = contact_span(layout, pr, name)  # type: ignore[arg-type]
    if span is not None and base_of(train, pr.body)[1] is None:
        pitch = math.pi * spec.transverse_module
        # the held ends of n teeth from x0: x0 - (n // 2 + 1/2) p + max(shear, 0) and
        # x0 + (n - 1 - n // 2 + 1/2) p + min(shear, 0); their middle:
        middle = x0 + (n - 1 - 2 * (n // 2)) * pitch / 2 + shear / 2
        x0 += math.ceil(((span[0] + span[1]) / 2 - middle) / pitch - 0.5 - 1e-9) * pitch
    return x0, n, shear


def contact_reach(layout: Layout, pair: PairFigures, pinion: str, rack: str) -> float:
    """e (mm): how far along the bar, either side of the pitch point, the pinion's path of
    contact on the rack reaches: to the pinion's tip circle, g_f = sqrt(r_a^2 - r_b^2) -
    r sin(a_t), and to the rack's tip line, g_a = (r - a + h_a) / sin(a_t) (a: axis to
    pitch line), e = max(g_f, g_a) cos(a_t) (gearlang.cad.checks.racks)."""
    sp, sr = layout.specs[pinion], layout.specs[rack]
    alpha = sp.transverse_pressure_angle
    r, rb = sp.pitch_radius, sp.base_radius
    g_f = math.sqrt(max(sp.tip_radius ** 2 - rb ** 2, 0.0)) - r * math.sin(alpha)
    g_a = (r - pair.center_distance + sr.addendum * sr.module) / math.sin(alpha)
    return max(g_f, g_a, 0.0) * math.cos(alpha)


def rack_contacts(layout: Layout, pr: Placement, rack: str) -> list[tuple[Placement, str, float, float]]:
    """(pinion instance, pinion, f, e) for every pinion in mesh with rack instance `pr`:
    f the foot of its axis on the bar's local x, e its `contact_reach`."""
    out = []
    c, s = math.cos(pr.rack_turn), math.sin(pr.rack_turn)
    for pair in layout.pairs:
        if pair.kind is not MeshKind.RACK or rack not in (pair.a, pair.b):
            continue
        pinion = pair.b if pair.a == rack else pair.a
        e = contact_reach(layout, pair, pinion, rack)
        for pg in layout.bodies.values():
            if pinion in pg.gears and in_mesh(pr, pg, pair):
                out.append((pg, pinion, (pg.x - pr.x) * c + (pg.y - pr.y) * s, e))
    return out


def contact_span(layout: Layout, pr: Placement, rack: str) -> tuple[float, float] | None:
    """(lo, hi) on the bar's local x that the paths of contact of all its pinions span at
    input angle 0 (min f - e, max f + e), or None for a rack in mesh with none."""
    found = rack_contacts(layout, pr, rack)
    if not found:
        return None
    return min(f - e for _, _, f, e in found), max(f + e for _, _, f, e in found)


def _foot(layout: Layout, pr: Placement, rack: str, pg: Placement, gear: str) -> tuple[float, float]:
    """(pitch, foot) of a rack and one pinion: the rack's transverse pitch, and the foot of
    the pinion's axis on the bar's local x (moved by dz tan(beta) for a bar dz above it)."""
    turn, ms = pr.rack_turn, layout.specs[gear]
    foot = (pg.x - pr.x) * math.cos(turn) + (pg.y - pr.y) * math.sin(turn)
    foot += (pr.z.get(rack, 0.0) - pg.z.get(gear, 0.0)) * math.tan(ms.helix)
    return math.pi * layout.specs[rack].transverse_module, foot


def rack_offset(layout: Layout, pr: Placement, rack: str, pg: Placement, gear: str, phi: float) -> float:
    """x0 in [-p, 0) of a rack's teeth meshing pinion `gear` at phase phi: u_gear - u_rack
    = 1/2 on the contact line (the pinion's direction rack_turn - pi/2)."""
    pitch, foot = _foot(layout, pr, rack, pg, gear)
    u_gear = ((pr.rack_turn - math.pi / 2 - phi) * layout.specs[gear].teeth / (2 * math.pi)) % 1.0
    return -pitch * ((u_gear - 0.5 - foot / pitch) % 1.0)


def pinion_phase(layout: Layout, pr: Placement, rack: str, x0: float, pg: Placement, gear: str) -> float:
    """The phase of a pinion on a rack whose teeth sit at x0 + k p: the inverse of
    `rack_offset`, u_gear = 1/2 + (foot - x0) / p, so a rack tooth lies in the pinion's
    space on its contact line wherever along the bar the pinion is (a rack's second mate)."""
    pitch, foot = _foot(layout, pr, rack, pg, gear)
    u_gear = (0.5 + (foot - x0) / pitch) % 1.0
    return pr.rack_turn - math.pi / 2 - u_gear * 2 * math.pi / layout.specs[gear].teeth
