"""Profile shift on a coaxial planet set whose tooth sums do not close (seed §1.17, Eq. 1.27).

Real planetary sets often break N_r = N_s + 2 N_p by a tooth and make it up with profile
shift. The shift sum that runs a mesh without backlash at a centre distance E follows
from the working pressure angle (ISO 21771; KHK's form for internal pairs, z2 - z1 and
x2 - x1):

    cos a_w = a cos a_t / E,    x1 +/- x2 = (z1 +/- z2) (inv a_w - inv a_t) / (2 tan a_n)

Both a and E carry the module, so the ratio a/E and with it the shift sum are known from
the tooth counts alone: a spec without a tooth size still learns what would close it.
The formulas only; assembly.py applies them to a planet's meshes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy

from gearlang.analysis.geometry.involute import NoZeroBacklash, inv, is_num, working_pressure_angle

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


def transverse_angle(alpha_n: Expr, helix: Expr) -> Expr:
    """tan a_t = tan a_n / cos(beta)."""
    return sympy.atan(sympy.tan(alpha_n) / sympy.cos(helix)) if helix != 0 else alpha_n


def required_shift(ratio: Expr, z_sum: Expr, alpha_n: Expr, alpha_t: Expr) -> float | None:
    """The shift sum (x1 + x2, or x2 - x1 for a ring) that runs a mesh of reference centre
    distance a at E = a / ratio without backlash; None when free parameters leave it open
    or no working pressure angle reaches it."""
    if not is_num(ratio, z_sum, alpha_n, alpha_t):
        return None
    cosine = ratio * sympy.cos(alpha_t)
    if not 0 < float(cosine) <= 1:
        return None
    alpha_w = sympy.acos(cosine)
    return float(z_sum * (inv(alpha_w) - inv(alpha_t)) / (2 * sympy.tan(alpha_n)))


def operating_distance(reference: Expr, x_sum: Expr, z_sum: Expr, alpha_n: Expr,
                       alpha_t: Expr) -> float | None:
    """The zero-backlash centre distance a cos a_t / cos a_w of a shifted mesh, in the units
    of `reference` (module units when the spec gives no module)."""
    if not is_num(reference, x_sum, z_sum, alpha_n, alpha_t):
        return None
    try:
        alpha_w = working_pressure_angle(alpha_t, alpha_n, x_sum, z_sum)
    except NoZeroBacklash:
        return None
    return float(reference * sympy.cos(alpha_t) / sympy.cos(alpha_w))
