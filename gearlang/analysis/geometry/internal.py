"""Internal-gear interference by the tip circles (KHK Technical Reference §4.3): trochoid
interference as the pinion leaves the mesh and trimming when it is slid in radially, and the
fewest ring teeth that clear both, for the help of `internal-interference`."""

from __future__ import annotations

import math

from gearlang.analysis.geometry import involute as inv_
from gearlang.analysis.geometry.involute import ToothGeometry, num


def fouling(z1: float, z2: float, ra1: float, ra2: float, aa1: float, aa2: float, a: float,
             aw: float) -> list[str]:
    """KHK's trochoid and trimming interference of an internal pair (KHK Technical
    Reference §4.3), by the tip circles r_a1, r_a2, their pressure angles and the centre a;
    first whether the pinion's tip circle reaches the ring's opposite the mesh (a tooth
    difference of 1 or 2), where those conditions have no solution and said nothing."""
    inv = lambda v: math.tan(v) - v  # noqa: E731
    if ra1 - a >= ra2 * (1 - 1e-12):
        # opposite the mesh the pinion's tips are r_a1 - a from the ring's axis: at or past
        # the ring's tips there, and KHK's two conditions are outside their domain
        return ["the pinion's tips reach the ring's tip circle opposite the mesh too "
                "(r_a1 - a >= r_a2): its teeth cannot pass the ring's"]
    reasons = []
    c1 = (ra2 ** 2 - ra1 ** 2 - a ** 2) / (2 * a * ra1)
    c2 = (a ** 2 + ra2 ** 2 - ra1 ** 2) / (2 * a * ra2)
    if abs(c1) <= 1 and abs(c2) <= 1:
        theta1 = math.acos(c1) + inv(aa1) - inv(aw)
        theta2 = math.acos(c2)
        if theta1 * z1 / z2 + inv(aw) - inv(aa2) < theta2 - 1e-12:
            reasons.append("trochoid interference: the planet's tips foul the ring's tips "
                           "as they leave the mesh")
    s1 = (1 - (math.cos(aa1) / math.cos(aa2)) ** 2) / (1 - (z1 / z2) ** 2)
    s2 = ((math.cos(aa2) / math.cos(aa1)) ** 2 - 1) / ((z2 / z1) ** 2 - 1)
    if 0 <= s1 <= 1 and 0 <= s2 <= 1:
        th1, th2 = math.asin(math.sqrt(s1)), math.asin(math.sqrt(s2))
        if th1 + inv(aa1) - inv(aw) < (z2 / z1) * (th2 + inv(aa2) - inv(aw)) - 1e-12:
            reasons.append("trimming interference: the planet cannot be slid in radially")
    return reasons


def more_ring_teeth(ring: str, t1: ToothGeometry, t2: ToothGeometry, ra1: float, ra2: float) -> str:
    """The help's first remedy: the fewest ring teeth that clear `fouling` with the same
    tips, shifts and pressure angle, at the zero-backlash centre (inv a_w = inv a_t + 2 tan a_n
    (x2 - x1)/(z2 - z1), ISO 21771), or the plain advice past 200 more."""
    z1, z2 = num(t1.teeth), num(t2.teeth)
    m_t, alpha_t, alpha_n = num(t1.module_t), num(t1.alpha_t), num(t1.alpha_n)
    x_diff = num(t2.x) - num(t1.x)
    aa1 = math.acos(num(t1.base_radius) / ra1)
    for extra in range(1, 201):
        zr = z2 + extra
        if x_diff == 0:
            alpha_w = alpha_t
        else:
            target = math.tan(alpha_t) - alpha_t + 2 * math.tan(alpha_n) * x_diff / (zr - z1)
            if target <= 0:
                continue
            alpha_w = num(inv_.solve_inv(target))
        center = (zr - z1) * m_t / 2 * math.cos(alpha_t) / math.cos(alpha_w)
        tip = ra2 + extra * m_t / 2
        base = zr * m_t / 2 * math.cos(alpha_t)
        if tip <= base:
            continue
        if not fouling(z1, zr, ra1, tip, aa1, math.acos(base / tip), center, alpha_w):
            return (f"give `{ring}` at least {int(zr)} teeth ({int(zr - z1)} more than the "
                    f"pinion; at its zero-backlash centre distance), ")
    return "increase the tooth difference, "

