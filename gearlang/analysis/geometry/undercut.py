"""Where the involute of an undercut external gear begins: the generated root fillet crosses it.

A basic rack whose straight flank ends beyond the interference point T (DIN 3960's undercut,
`ToothGeometry.undercut_depth` > 0) writes the whole involute down to the base circle, and
then its tip fillet, sweeping past, cuts the lower part away again. The usable involute
starts where the gear's root fillet crosses it (the form circle d_Ff of DIN 3960 / ISO
21771 is the start of the usable involute; with undercut it lies above the base circle).

The fillet is the envelope of the rack's tip-fillet arc. It is modelled, not replaced by
the trochoid of the flank's end point: that point's trajectory lies inside the swept cutter,
so it crosses the involute lower (3.8e-4 of the radius at z = 8, 1.3e-4 at z = 10 on ISO
53's rack; tests/test_undercut_form.py shows both against a simulated generation).

Method (the equation of meshing: a cutter point generates the gear where its normal passes
through the instantaneous centre, the pitch point on the rolling line; Litvin & Fuentes,
Gear Geometry and Applied Theory, 2nd ed. 2004, planar gearing and the involute spur gear's
undercutting; the root fillet as the envelope of the tool's tip radius, whose centre's
trochoid ISO 6336-3 writes with its auxiliary values E, G, H, theta). Transverse section, rack frame: rolling line
eta = 0 (the reference line sits x m_n above it), the flank xi = eta tan a_t through the
origin, the cutter on its -xi side. The normal-section tip circle of radius rho_fP m_n is
tangent to the flank at its end E (eta_E = -(h_FfP* - x) m_n) and to the tip line; in the
transverse section it is an ellipse with semi-axes rho/cos(beta) along the pitch line and
rho radially. Its point of parameter t, normal n = (cos t cos beta, sin t), generates with
the rack moved by s = P_eta n_xi / n_eta - P_xi, the gear turned by phi = s / r, at

    X = P_eta n_xi / n_eta,  Y = r + P_eta,  R = hypot(X, Y),  theta = atan2(Y, X) + phi,

and the gear's flank written by the straight rack flank is the involute
theta_inv(R) = pi/2 - (inv acos(r_b / R) - inv a_t). The crossing solves
theta(t) = theta_inv(R(t)) for t between where R(t) = r_b and the flank end t = -a_n
(a bracket with a sign change: inside the involute below, on the involute's mirror branch
at E). rho_fP = 0 is the same formula: the point trochoid of the sharp tip corner.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mpmath

if TYPE_CHECKING:   # an import, not a variable: a type to mypy though mpmath is untyped
    from mpmath import mpf as Mpf
else:
    Mpf = mpmath.mpf


def fillet_crossing(r: Mpf, r_b: Mpf, alpha_n: Mpf, alpha_t: Mpf, beta: Mpf, eta_end: Mpf,
                    rho: Mpf) -> Mpf | None:
    """The radius where the rack's tip-fillet envelope crosses the involute (see the module
    docstring), at the caller's mpmath precision; None when the flank end does not pass T
    (no crossing above the base circle: the involute starts at the flank end's point)."""
    cos_b = mpmath.cos(beta)
    c_xi = (eta_end * mpmath.tan(alpha_n) - rho * mpmath.cos(alpha_n)) / cos_b
    c_eta = eta_end + rho * mpmath.sin(alpha_n)
    inv_t = mpmath.tan(alpha_t) - alpha_t

    def point(t: Mpf) -> tuple[Mpf, Mpf]:
        """(R, theta - theta_inv(R)) of the gear point the fillet's point t generates."""
        p_xi = c_xi + rho * mpmath.cos(t) / cos_b
        p_eta = c_eta + rho * mpmath.sin(t)
        n_xi, n_eta = mpmath.cos(t) * cos_b, mpmath.sin(t)
        x = p_eta * n_xi / n_eta
        y = r + p_eta
        radius = mpmath.hypot(x, y)
        phi = (x - p_xi) / r
        if radius <= r_b:
            return radius, mpmath.mpf(0)
        a = mpmath.acos(r_b / radius)
        involute = mpmath.pi / 2 - (mpmath.tan(a) - a - inv_t)
        return radius, mpmath.atan2(y, x) + phi - involute

    t_end = -alpha_n
    if point(t_end)[0] <= r_b:
        return None
    t_tip = -mpmath.pi / 2   # the tip line's tangent point: generates the root circle, < r_b
    if point(t_tip)[0] >= r_b:
        return None   # a root circle at or above the base circle (or of no radius): no bracket
    # where the generated fillet rises through the base circle (R(t) increases towards E)
    t_base = mpmath.findroot(lambda t: point(t)[0] - r_b, (t_tip, t_end), solver="anderson")
    lo = t_base + (t_end - t_base) * mpmath.mpf(10) ** (-mpmath.mp.dps // 2)
    if point(lo)[1] >= 0 or point(t_end)[1] <= 0:
        return None
    t_cross = mpmath.findroot(lambda t: point(t)[1], (lo, t_end), solver="anderson")
    return point(t_cross)[0]
