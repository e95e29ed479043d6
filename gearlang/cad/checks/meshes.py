"""`gearlang cad --check` of the meshes: every meshing pair free of interference and
touching (zero backlash) or apart by half the normal backlash (centred backlash), at
several input angles across one tooth pitch (a noncircular pair: across a whole turn; a
harmonic drive: across the period of its deformed mesh). The solids' own check is
`checks.verify.check_solid`.

Backlash measure: the mesh's `backlash` j_t is circumferential on the operating pitch
circle; with the pair centred in it, each flank pair is apart by j_t cos(alpha_wt)
cos(beta_b) / 2 along the common normal, which is what the minimum distance measures.
Interference figures come from tooth sectors around the contact (six pitches of each
gear), which hold every tooth that can be in mesh; helical pairs on an axial slab. The
harmonic drive's flexspline is posed against the circular spline on sectors around the
major axis and in the transition zones beside it (the two lobes are alike when both
tooth counts are even).
"""

from __future__ import annotations

import math

from gearlang.cad.checks.verify import MeshCheck, check_mesh
from gearlang.cad.layout.harmonic import wave_period, wave_pose
from gearlang.cad.layout.placement import Layout, PairFigures, input_pitch, mesh_instances
from gearlang.cad.solids.assembly import SolidCache, gear_instance
from gearlang.cad.solids.cylindrical import sector_solid
from gearlang.cad.solids.flexspline import flexspline_sector
from gearlang.cad.solids.noncircular import noncircular_sector
from gearlang.cad.solids.occ import placed
from gearlang.cad.solids.rack import rack_solid
from gearlang.model import GearKind, MeshKind
from gearlang.records import dataclass

OVERLAP_LIMIT = 1e-6      # of the smaller solid's volume
TOUCH_LIMIT = 1e-3        # mm
BACKLASH_LIMIT = 1e-3     # mm (1 um)


@dataclass(frozen=True)
class PairReport:
    a: str
    b: str
    angle: float              # input angle, rad
    figures: MeshCheck
    expected_distance: float  # mm: 0 at zero backlash, else half the normal backlash

    @property
    def ok(self) -> bool:
        f = self.figures
        if not 0.0 <= f.relative_overlap < OVERLAP_LIMIT:  # negative: a boolean on a bad solid
            return False
        if self.expected_distance == 0.0:
            return f.min_distance < TOUCH_LIMIT
        return abs(f.min_distance - self.expected_distance) < BACKLASH_LIMIT


def expected_distance(layout: Layout, pair: PairFigures) -> float:
    """Half the normal backlash: j_t cos(alpha_wt) cos(beta_b) / 2 (mm), j_t the tooth
    thinning the spec asked for plus what the centre distance opens (Eq. 1.13)."""
    backlash = pair.backlash + pair.opened_backlash
    if backlash <= 1e-9:
        return 0.0
    rack_first = layout.train.gears[pair.a].kind is GearKind.RACK   # `mesh bar -- pinion`
    spec = layout.specs[pair.b if rack_first else pair.a]
    rb = spec.base_radius
    alpha_w = math.acos(min(1.0, rb / pair.pitch_radius_a))
    beta_b = math.atan(math.tan(abs(spec.helix)) * math.cos(spec.transverse_pressure_angle))
    return backlash * math.cos(alpha_w) * math.cos(beta_b) / 2


def _slab(spec):
    """A helical gear is checked on a slab of a fifth of its face (at least one module):
    every transverse section of the pair is the section at z = 0 turned by the twist, so
    a slab checked at angles across one pitch covers the whole face; it keeps the OCCT
    boolean on swept surfaces to seconds."""
    if spec.helix == 0.0:
        return spec
    slab = min(spec.face_width, max(spec.face_width / 5, spec.module))
    return spec.with_(face_width=slab, herringbone=False)


def check_pair(layout: Layout, pair: PairFigures, ia: str, ib: str, angle: float) -> PairReport:
    pose = layout.pose(angle)
    (xa, ya, ta), (xb, yb, tb) = pose[ia], pose[ib]
    sa, sb = layout.specs[pair.a], layout.specs[pair.b]
    pa, pb = layout.bodies[ia], layout.bodies[ib]
    if pair.a in layout.noncircular:   # the teeth near the contact, posed
        v = ta   # gear a's turn is the pair's v, whichever gear the input angle turns
        solid_a, solid_b = (placed(noncircular_sector(layout.noncircular[g], v), x, y, p.z[g], p.phase[g] + t)
                            for g, p, (x, y, t) in ((pair.a, pa, pose[ia]), (pair.b, pb, pose[ib])))
        return PairReport(ia, ib, angle, check_mesh(solid_a, solid_b), 0.0)
    if pair.kind is MeshKind.BEVEL:
        cache = SolidCache()
        solid_a = gear_instance(layout, pa, pair.a, xa, ya, ta, cache, angle)
        solid_b = gear_instance(layout, pb, pair.b, xb, yb, tb, cache, angle)
        return PairReport(ia, ib, angle, check_mesh(solid_a, solid_b), 0.0)
    kinds = (layout.train.gears[pair.a].kind, layout.train.gears[pair.b].kind)
    if GearKind.RACK in kinds:
        return _check_rack(layout, pair, ia, ib, angle, kinds[0] is GearKind.RACK)
    phi_a = pa.phase[pair.a] + ta
    phi_b = pb.phase[pair.b] + tb
    if sa.internal:
        gamma = math.atan2(yb - ya, xb - xa)
        ca, cb = gamma - phi_a, gamma - phi_b
    elif sb.internal:
        gamma = math.atan2(ya - yb, xa - xb)
        ca, cb = gamma - phi_a, gamma - phi_b
    else:
        gamma = math.atan2(yb - ya, xb - xa)
        ca, cb = gamma - phi_a, gamma + math.pi - phi_b
    sa, sb = _slab(sa), _slab(sb)
    solid_a = placed(sector_solid(sa, ca), xa, ya, pa.z[pair.a], phi_a)
    solid_b = placed(sector_solid(sb, cb), xb, yb, pb.z[pair.b], phi_b)
    return PairReport(ia, ib, angle, check_mesh(solid_a, solid_b), expected_distance(layout, pair))


def _check_rack(layout: Layout, pair: PairFigures, ia: str, ib: str, angle: float,
                rack_first: bool) -> PairReport:
    """A gear sector facing the rack (the gear's direction rack_turn - pi/2: its -y side
    for a rack below it) against the whole rack bar, turned as placed. On a rack's own
    face plane (a pinion's third and later racks): a helical gear's slab there, turned by
    the twist dz tan(beta) / r it has at that height."""
    pose = layout.pose(angle)
    gear_name, rack_name = (pair.b, pair.a) if rack_first else (pair.a, pair.b)
    gi, ri = (ib, ia) if rack_first else (ia, ib)
    pg, pr = layout.bodies[gi], layout.bodies[ri]
    (xg, yg, tg), (xr, yr, turn) = pose[gi], pose[ri]
    phi = pg.phase[gear_name] + tg
    full = layout.specs[gear_name]
    spec = _slab(full)
    z = pg.z[gear_name]
    if spec.face_width < full.face_width:   # a helical slab at the rack's height
        dz = pr.z[rack_name] - z
        phi += dz * math.tan(full.helix) / full.pitch_radius
        z = pr.z[rack_name]
    rack_spec = layout.specs[rack_name].with_(face_width=spec.face_width)
    gear = placed(sector_solid(spec, turn - math.pi / 2 - phi), xg, yg, z, phi)
    rack = placed(rack_solid(rack_spec, layout, rack_name), xr, yr, pr.z[rack_name], turn)
    figures = check_mesh(gear, rack)
    return PairReport(ia, ib, angle, figures, expected_distance(layout, pair))


NONCIRCULAR_POSES = 6


def noncircular_angles(layout: Layout, pair: PairFigures) -> list[float]:
    """A noncircular pair's geometry changes along the turn: poses spread over one whole
    input turn, each at a different fraction of a tooth pitch (k/n turn + k/n pitch)."""
    pitch = 2 * math.pi / layout.specs[pair.a].teeth
    n = NONCIRCULAR_POSES
    return [2 * math.pi * k / n + pitch * k / n for k in range(n)]


def check_meshes(layout: Layout, steps: int = 3, progress=None) -> list[PairReport]:
    """Every gear pair in mesh at `steps` input angles across one pitch of the input."""
    reports: list[PairReport] = []
    pitch = input_pitch(layout)
    flexible = {(m.a, m.b) for m in layout.train.meshes if m.carrier is not None}
    for pair in layout.pairs:
        if (pair.a, pair.b) in flexible:   # a strain-wave mesh: the deformed flexspline
            reports.extend(wave_reports(layout, pair, steps, progress))
            continue
        angles = [pitch * k / steps for k in range(steps)]
        if pair.kind is MeshKind.WORM:   # crossed axes: gearlang.cad.checks.worm
            from gearlang.cad.checks.worm import check_worm_pair
            cache: dict = {}
            for ia, ib in mesh_instances(layout, pair):
                for angle in angles:
                    reports.append(PairReport(ia, ib, angle, *check_worm_pair(layout, pair, ia, ib, angle, cache)))
                    if progress:
                        progress(f"{ia} -- {ib}")
            continue
        if pair.a in layout.noncircular:
            angles = noncircular_angles(layout, pair)
        for ia, ib in mesh_instances(layout, pair):
            for angle in angles:
                reports.append(check_pair(layout, pair, ia, ib, angle))
                if progress:
                    progress(f"{ia} -- {ib}")
    return reports


# ------------------------------------------------------------------ the harmonic drive

WINDOW = 6                                        # pitches either side of a sector's centre
SECTORS = (0.0, math.radians(75), -math.radians(75))  # from the major axis: mesh, transition


class WaveReport(PairReport):
    """A harmonic mesh at one pose: no overlap in any sector, and the teeth come at least as
    close as the rigid pair's half normal backlash (they engage); `expected_distance` is
    that figure."""

    @property
    def ok(self) -> bool:
        f = self.figures
        return 0.0 <= f.relative_overlap < OVERLAP_LIMIT and f.min_distance <= self.expected_distance + 1e-3


def wave_reports(layout: Layout, pair: PairFigures, steps: int = 3, progress=None) -> list[WaveReport]:
    """The flexspline against the circular spline at `steps` input angles across the
    period after which the mesh repeats, on sectors of WINDOW pitches either side of the
    major axis and of the transition zone 75deg either side of it (where full-height teeth
    collide): overlaps summed, the least distance kept."""
    strain = layout.waves.get(pair.a) or layout.waves.get(pair.b)
    if strain is None:
        return []
    period = wave_period(layout, strain) or 2 * math.pi / layout.specs[strain.flex].teeth
    pf = next(q for q in layout.bodies.values() if strain.flex in q.gears)
    pc = next(q for q in layout.bodies.values() if strain.spline in q.gears)
    out = []
    for k in range(steps):
        angle = period * k / steps
        pose = layout.pose(angle)
        psi, relative = wave_pose(layout, strain, pose)
        turn_c = pc.phase[strain.spline] + pose[pc.name][2]
        found = []
        for centre in SECTORS:
            flex = placed(flexspline_sector(layout.specs[strain.flex], strain.wave, relative, centre, WINDOW),
                          pf.x, pf.y, pf.z[strain.flex], psi)
            spline = placed(sector_solid(layout.specs[strain.spline], psi + centre - turn_c, WINDOW),
                            pc.x, pc.y, pc.z[strain.spline], turn_c)
            found.append(check_mesh(flex, spline))
        overlap = sum(f.overlap_volume for f in found)
        figures = MeshCheck(overlap, max(f.relative_overlap for f in found), min(f.min_distance for f in found))
        out.append(WaveReport(pf.name, pc.name, angle, figures, expected_distance(layout, pair)))
        if progress:
            progress(f"{pf.name} -- {pc.name}")
    return out

