"""`gearlang cad --check` of a worm pair: the whole worm against the throated wheel's
teeth near it (`window`), posed at input angles across one axial pitch of the worm.

Expected flank distance: the mesh's backlash j_t is taken off the wheel's teeth alone (a
tooth thickness allowance on its reference circle, gearlang.cad.layout.build), and the
thread is centred in the space; each flank pair is then apart by j_t cos(alpha_n)
cos(gamma) / 2 along the common normal (the normal section of the wheel's helix gamma,
cos(alpha_t) cos(beta_b) = cos(alpha_n) cos(beta)); 0 when the pair has no backlash.
"""

from __future__ import annotations

import math

from gearlang.cad.checks.verify import MeshCheck, check_mesh
from gearlang.cad.layout.placement import Layout, PairFigures
from gearlang.cad.layout.worm import worm_axis
from gearlang.cad.solids.occ import placed
from gearlang.cad.solids.worm import helical_wheel, worm_placed, worm_solid
from gearlang.cad.spec import GearSpec


def window(worm: GearSpec, wheel: GearSpec, center_distance: float, outer_radius: float) -> int:
    """Wheel pitches either side of the worm that hold every tooth that can touch the
    thread: the blank's rim circle r_e2 is inside the worm's tip cylinder within
    y = sqrt(r_e2^2 - (a - r_a1)^2) of the common perpendicular, asin(y / r_e2) of turn."""
    reach = math.sqrt(max(0.0, outer_radius ** 2 - (center_distance - worm.tip_radius) ** 2))
    turn = math.asin(min(1.0, reach / outer_radius))
    return min(wheel.teeth // 2, math.ceil(turn * wheel.teeth / (2 * math.pi)) + 1)


def worm_expected_distance(layout: Layout, pair: PairFigures) -> float:
    """j_t cos(alpha_n) cos(gamma) / 2 (mm): see the module docstring."""
    if pair.backlash <= 1e-9:
        return 0.0
    worm = pair.a if pair.a in layout.worms else pair.b
    spec = layout.specs[layout.worms[worm].wheel]
    return pair.backlash * math.cos(spec.pressure_angle) * math.cos(spec.helix) / 2


def check_worm_pair(layout: Layout, pair: PairFigures, ia: str, ib: str, angle: float,
                    cache: dict) -> tuple[MeshCheck, float]:
    """The worm pair of instances `ia`, `ib` at input angle `angle`: its figures and the
    expected flank distance (mm); `cache` keeps the worm solid between poses."""
    worm_first = pair.a in layout.worms
    iw, ig = (ia, ib) if worm_first else (ib, ia)
    worm = pair.a if worm_first else pair.b
    worm_pair = layout.worms[worm]
    wheel = worm_pair.wheel
    pose = layout.pose(angle)
    pw, pg = layout.bodies[iw], layout.bodies[ig]
    origin, n, d, _ = worm_axis(layout, iw, ig)
    sw, sg = layout.specs[worm], layout.specs[wheel]
    if ("worm", sw) not in cache:
        cache[("worm", sw)] = worm_solid(sw)
    thread = worm_placed(cache[("worm", sw)], sw, origin, n, d, pw.phase[worm] + pose[iw][2])
    turn = pg.phase[wheel] + pose[ig][2]
    toward = math.atan2(-n[1], -n[0])
    reach = window(sw, sg, worm_pair.center_distance, worm_pair.outer_radius)
    teeth = helical_wheel(worm_pair, sg, toward - turn, reach)
    x, y, _ = pose[ig]
    teeth = placed(teeth, x, y, pg.z[wheel], turn)
    return check_mesh(thread, teeth), worm_expected_distance(layout, pair)
