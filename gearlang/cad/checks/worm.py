"""`gearlang cad --check` of a worm pair: the whole worm against the wheel's teeth
within two pitches of the worm, posed at input angles across one axial pitch of the worm.

Expected flank distance: the mesh's backlash j_t is taken off the wheel's teeth alone (a
tooth thickness allowance on its reference circle, gearlang.cad.layout.build), and the
thread is centred in the space; each flank pair is then apart by j_t cos(alpha_n)
cos(gamma) / 2 along the common normal (the normal section of the wheel's helix gamma,
cos(alpha_t) cos(beta_b) = cos(alpha_n) cos(beta)); 0 when the pair has no backlash.
"""

from __future__ import annotations

import math

from gearlang.cad.checks.verify import check_mesh
from gearlang.cad.layout.placement import Layout, PairFigures
from gearlang.cad.layout.worm import worm_axis
from gearlang.cad.solids.occ import placed
from gearlang.cad.solids.worm import wheel_solid, worm_placed, worm_solid

WINDOW = 2   # wheel pitches either side of the worm: every tooth that can touch the thread


def worm_expected_distance(layout: Layout, pair: PairFigures) -> float:
    """j_t cos(alpha_n) cos(gamma) / 2 (mm): see the module docstring."""
    if pair.backlash <= 1e-9:
        return 0.0
    worm = pair.a if pair.a in layout.worms else pair.b
    spec = layout.specs[layout.worms[worm].wheel]
    return pair.backlash * math.cos(spec.pressure_angle) * math.cos(spec.helix) / 2


def check_worm_pair(layout: Layout, pair: PairFigures, ia: str, ib: str, angle: float, cache: dict):
    """The worm pair of instances `ia`, `ib` at input angle `angle`: a meshes.PairReport."""
    from gearlang.cad.checks.meshes import PairReport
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
    teeth = wheel_solid(sg, toward - turn, WINDOW)
    x, y, _ = pose[ig]
    teeth = placed(teeth, x, y, pg.z[wheel], turn)
    return PairReport(ia, ib, angle, check_mesh(thread, teeth), worm_expected_distance(layout, pair))
