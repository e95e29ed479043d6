"""One gear's tooth data from the model, and the per-gear figures every pair adds.

Shared by pairs.py (parallel axes and racks) and spatial.py (bevel and crossed pairs), so
both put the same circles under the same names.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy

from gearlang.analysis.geometry.involute import ToothGeometry, is_num
from gearlang.analysis.geometry.quantities import PairGeometry
from gearlang.model import Gear, Hand

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


def tooth_of(gear: Gear, module_n: Expr, internal: bool) -> ToothGeometry:
    """The tooth geometry of `gear` at normal module `module_n` (transverse values for a helix)."""
    beta = gear.helix_angle or sympy.Integer(0)
    cos_beta = sympy.cos(beta)
    if beta != 0 and is_num(cos_beta) and sympy.count_ops(cos_beta) > 8:
        cos_beta = sympy.N(cos_beta, 40)  # sympy expands cos(7 pi/60) into radicals: keep a Float
    module_t = module_n / cos_beta if beta != 0 else module_n
    alpha_t = gear.pressure_angle if beta == 0 else sympy.atan(sympy.tan(gear.pressure_angle) / cos_beta)
    ts = gear.tooth_system
    return ToothGeometry(gear.teeth, module_n, module_t, gear.pressure_angle, alpha_t, beta,
                         gear.profile_shift or sympy.Integer(0), ts.addendum, ts.dedendum,
                         ts.root_fillet, internal)


def side_of(pair: PairGeometry, gear: str) -> str:
    """`a` or `b`: the side of the pair `gear` is on, as the figures' names spell it."""
    return "a" if gear == pair.a else "b"


def add_circles(pair: PairGeometry, gear: str, t: ToothGeometry, cone: Expr | None = None) -> None:
    """The reference, base, tip and root circles of `gear` and its addendum and dedendum.
    A bevel gear's (pitch cone angle `cone`) are at the heel, where the addendum and
    dedendum stand along the back cone: r_a = r + h_a cos(delta), r_f = r - h_f cos(delta)."""
    side = side_of(pair, gear)
    pair.add(f"pitch_radius_{side}", f"r_{gear}", f"reference pitch radius of `{gear}`", t.pitch_radius, "mm")
    pair.add(f"base_radius_{side}", f"r_b,{gear}", f"base radius of `{gear}`", t.base_radius, "mm")
    if cone is None:
        pair.add(f"tip_radius_{side}", f"r_a,{gear}", f"tip radius of `{gear}`", t.tip_radius, "mm")
        pair.add(f"root_radius_{side}", f"r_f,{gear}", f"root radius of `{gear}`", t.root_radius, "mm")
    else:
        pair.add(f"tip_radius_{side}", f"r_a,{gear}", f"outside radius of `{gear}` r + h_a cos(delta)",
                 t.pitch_radius + t.addendum * sympy.cos(cone), "mm")
        pair.add(f"root_radius_{side}", f"r_f,{gear}", f"root radius of `{gear}` r - h_f cos(delta)",
                 t.pitch_radius - t.dedendum * sympy.cos(cone), "mm")
    pair.add(f"addendum_{side}", f"h_a,{gear}", f"addendum of `{gear}`", t.addendum, "mm")
    pair.add(f"dedendum_{side}", f"h_f,{gear}", f"dedendum of `{gear}`", t.dedendum, "mm")


def signed_spiral(gear: Gear) -> Expr:
    """The seed's signed spiral angle: positive for a left hand (seed §1.10.2)."""
    if not gear.helix_angle:
        return sympy.Integer(0)
    return gear.helix_angle if gear.hand is Hand.LEFT else -gear.helix_angle
