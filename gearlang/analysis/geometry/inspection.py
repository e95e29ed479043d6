"""Inspection dimensions of one cylindrical involute gear: its data sheet for a drawing.

Tooth thickness at the reference circle, the span measurement W_k over k teeth and the
dimension over two balls (pins) M_d, after ISO 21771 / DIN 3960 (KHK's "Gear technical
reference" writes the same formulas). Closed forms stay exact sympy expressions: d, d_b,
s_n, s_t and W_k; k is the standard rule's whole number. The dimension over balls needs
the inverse of the involute function: it is solved numerically (`solve_inv`, mpmath at 40
digits, well inside 1e-12) and returned as a sympy Float.

Conventions (those of `involute.py`): `module` is the normal module m_n, helix angles at
the reference circle, internal gears have positive tooth counts and a shift x that widens
their spaces (KHK: e = m_t (pi/2 + 2 x tan a_n)). Lengths are metres, angles radians.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING, Any, Callable

import mpmath
import sympy

from gearlang.analysis.geometry.involute import ToothGeometry, inv, is_num, mp, solve_inv
from gearlang.exact import WORKING_BITS, to_float, walked
from gearlang.records import dataclass

if TYPE_CHECKING:  # pragma: no cover
    from gearlang.model import Train

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


def base_helix_angle(alpha_n: Expr, beta: Expr) -> Expr:
    """sin b_b = sin b cos a_n (ISO 21771): the helix angle on the base cylinder."""
    if beta == 0:
        return sympy.Integer(0)
    return sympy.asin(sympy.sin(beta) * sympy.cos(alpha_n))


def tooth_thickness_normal(module_n: Expr, alpha_n: Expr, x: Expr, internal: bool = False) -> Expr:
    """s_n = m_n (pi/2 + 2 x tan a_n) on the reference circle (external); a ring's tooth is
    what its space leaves of the pitch: s_n = m_n (pi/2 - 2 x tan a_n)."""
    sign = -1 if internal else 1
    return module_n * (sympy.pi / 2 + sign * 2 * x * sympy.tan(alpha_n))


def span_teeth(t: ToothGeometry) -> int:
    """k, the teeth a span measurement straddles so that the anvils touch the flanks near
    the circle d + 2 x m_n (DIN 3960, ISO 21771; KHK's z K(f, b) + 0.5):

        k = round( z/pi (tan a_x / cos^2 b_b - 2 x tan a_n / z - inv a_t) + 1/2 ),
        cos a_x = d_b / (d + 2 x m_n);

    for a spur gear without shift this is round(z a / pi + 1/2) (a in radians). At least 1."""
    beta_b = base_helix_angle(t.alpha_n, t.beta)
    d, d_b = 2 * t.pitch_radius, 2 * t.base_radius
    with mpmath.workdps(40):
        cos_ax = mp(d_b / (d + 2 * t.x * t.module_n))
        if cos_ax >= 1:
            return 1
        tan_ax = mpmath.sqrt(1 / cos_ax ** 2 - 1)
        z = mp(t.teeth)
        value = (z / mpmath.pi * (tan_ax / mp(sympy.cos(beta_b)) ** 2
                                  - 2 * mp(t.x * sympy.tan(t.alpha_n)) / z - mp(inv(t.alpha_t)))
                 + mpmath.mpf(1) / 2)
        # nearest whole number; an exact half (x = 0, z a multiple of 9 at 20 deg) goes down,
        # as the standard tables do (z = 28..36: k = 4)
        whole = int(mpmath.ceil(value - mpmath.mpf(1) / 2 - mpmath.mpf(10) ** -30))
        return max(1, whole)


def span_measurement(t: ToothGeometry, k: int) -> Expr:
    """W_k = m_n cos a_n ((k - 1/2) pi + z inv a_t) + 2 x m_n sin a_n (ISO 21771), in the
    normal section: the distance of two parallel planes touching opposite flanks k teeth
    apart; exact. Valid while the face width exceeds W_k sin b_b."""
    m, a = t.module_n, t.alpha_n
    return (m * sympy.cos(a) * ((k - sympy.Rational(1, 2)) * sympy.pi + t.teeth * inv(t.alpha_t))
            + 2 * t.x * m * sympy.sin(a))


def _space_half_angle_at_base(t: ToothGeometry) -> Expr:
    """eta_b: half the space's angle at the base circle (external), or for a ring the half
    angle of its space at the base circle read the other way, e/d + inv a_t."""
    s_t = tooth_thickness_normal(t.module_n, t.alpha_n, t.x) / sympy.cos(t.beta)
    if t.internal:
        e_t = s_t   # a ring's space is the external tooth of the same shift
        return e_t / (2 * t.pitch_radius) + inv(t.alpha_t)
    return sympy.pi / t.teeth - s_t / (2 * t.pitch_radius) - inv(t.alpha_t)


def ideal_ball(t: ToothGeometry) -> Expr:
    """The ball (pin) diameter D_M that touches the flanks on the circle d + 2 x m_n
    (KHK, DIN 3960 with the base-helix factor): with cos a_y = d_b/(d + 2 x m_n),
    external: a_M = tan a_y + eta_b, D_M = d_b cos b_b (tan a_M - tan a_y);
    internal: a_M = tan a_y - (e/d + inv a_t), D_M = d_b cos b_b (tan a_y - tan a_M)."""
    d_y = 2 * t.pitch_radius + 2 * t.x * t.module_n
    d_b = 2 * t.base_radius
    cos_bb = sympy.cos(base_helix_angle(t.alpha_n, t.beta))
    tan_y = sympy.sqrt((d_y / d_b) ** 2 - 1)
    eta = _space_half_angle_at_base(t)
    if t.internal:
        return d_b * cos_bb * (tan_y - sympy.tan(tan_y - eta))
    return d_b * cos_bb * (sympy.tan(tan_y + eta) - tan_y)


def ball_centre_pressure_angle(t: ToothGeometry, ball: Expr) -> Expr:
    """a_M, the transverse pressure angle at the ball's centre (ISO 21771, KHK):
    external inv a_M = D_M / (m_n z cos a_n) - eta_b, internal inv a_M = e/d + inv a_t -
    D_M / (m_n z cos a_n); solved for a_M numerically (mpmath, 40 digits)."""
    term = ball / (t.module_n * t.teeth * sympy.cos(t.alpha_n))
    eta = _space_half_angle_at_base(t)
    target = eta - term if t.internal else term - eta
    return solve_inv(sympy.N(target, 45))


def dimension_over_balls(t: ToothGeometry, ball: Expr) -> Expr:
    """M_d over two balls of diameter D_M in opposite spaces (a Float): d_M = d_b / cos a_M
    is the circle of their centres; M_d = d_M + D_M for an even tooth count, d_M cos(pi/2z)
    + D_M for an odd one (external); a ring's is measured between them: d_M - D_M,
    d_M cos(pi/2z) - D_M."""
    alpha_m = ball_centre_pressure_angle(t, ball)
    d_m = 2 * t.base_radius / sympy.cos(alpha_m)
    z = int(t.teeth)
    across = d_m if z % 2 == 0 else d_m * sympy.cos(sympy.pi / (2 * z))
    sign = -1 if t.internal else 1
    return sympy.N(across + sign * ball, 40)


@dataclass(frozen=True, slots=True)
class DataSheet:
    """What a drawing's gear data table quotes for one gear (SI: metres, radians)."""

    gear: str
    internal: bool
    teeth: int
    module_n: Expr
    alpha_n: Expr
    beta: Expr
    hand: str | None
    x: Expr
    reference_diameter: Expr
    tip_diameter: Expr
    root_diameter: Expr
    base_diameter: Expr
    base_helix: Expr
    lead: Expr | None
    thickness_normal: Expr
    thickness_transverse: Expr
    span_teeth: int | None
    span: Expr | None
    ball: Expr | None         # None where no ball touches both involutes (`_balls`)
    over_balls: Expr | None
    unit: str   # "mm" or "in": the spec's length unit for display


def datasheet(name: str, t: ToothGeometry, hand: str | None, unit: str = "mm",
              tip_radius: Expr | None = None) -> DataSheet | None:
    """The data sheet of a gear with numeric teeth, module and shift; None otherwise.
    `tip_radius` overrides the tooth system's (a pair's tip shortening k). No span (k and
    W_k None) for a ring (no anvils fit between its teeth), nor where the rule's k exceeds
    z/2 or W_k comes out <= 0 (a shift the teeth cannot take)."""
    if not is_num(t.teeth, t.module_n, t.x, t.alpha_n, t.beta) or t.teeth != int(t.teeth):
        return None
    k, span, ball, over = _measurements(t)
    s_n = tooth_thickness_normal(t.module_n, t.alpha_n, t.x, t.internal)
    d = 2 * t.pitch_radius
    lead = None if t.beta == 0 else sympy.pi * d / sympy.tan(t.beta)
    return DataSheet(name, t.internal, int(t.teeth), t.module_n, t.alpha_n, t.beta, hand, t.x,
                     d, 2 * (tip_radius if tip_radius is not None else t.tip_radius),
                     2 * t.root_radius, 2 * t.base_radius, base_helix_angle(t.alpha_n, t.beta),
                     lead, s_n, s_n / sympy.cos(t.beta), k, span, ball, over, unit)


@lru_cache(maxsize=512)
def _measurements(t: ToothGeometry) -> tuple[int | None, Expr | None, Expr | None, Expr | None]:
    """(k, W_k, D_M, M_d) of one tooth geometry, kept: a report and its JSON ask for the
    same gears, and a train's copies share one geometry (0.1 s of mpmath for a helix)."""
    k = None if t.internal else span_teeth(t)
    span = None if k is None else span_measurement(t, k)
    if k is not None and (2 * k > int(t.teeth) or to_float(span) <= 0):
        k, span = None, None   # anvils past the far side, or teeth too thin to exist: no span
    return (k, span) + _balls(t)


def _balls(t: ToothGeometry) -> tuple[Expr | None, Expr | None]:
    """(D_M, M_d), or (None, None) where no ball touches both flanks on their involutes:
    the circle d + 2 x m_n inside the base circle (a strongly negative shift) or the ball's
    centre below it (a ring of few teeth and a large shift). `_balls_mp` evaluates the
    formulas below in mpmath, as sympy.N would (building them in sympy took 5 ms a gear);
    `_balls_exact` is the reference, and what a tooth with inputs it cannot walk takes."""
    found = _balls_mp(t)
    return _balls_exact(t) if found is None else found


def _balls_exact(t: ToothGeometry) -> tuple[Expr | None, Expr | None]:
    """`_balls` from the exact expressions (ideal_ball, dimension_over_balls) and sympy.N."""
    d_y = 2 * t.pitch_radius + 2 * t.x * t.module_n
    if float(sympy.N(d_y / (2 * t.base_radius), 30)) <= 1:
        return None, None
    ball = sympy.N(ideal_ball(t), 40)
    if not ball.is_real or ball <= 0:
        return None, None
    try:
        return ball, dimension_over_balls(t, ball)
    except ValueError:   # inv a_M <= 0: the ball's centre would sit inside the base circle
        return None, None


def _balls_mp(t: ToothGeometry) -> tuple[Expr | None, Expr | None] | None:
    """`_balls_exact`'s figures from the same formulas, evaluated at 60 digits from the
    exact inputs and rounded where it rounds (D_M and M_d to 40 digits, inv a_M to 45);
    None where an input needs sympy to evaluate it (exact.walked)."""
    inputs = [walked(v) for v in (t.pitch_radius, t.base_radius, t.module_n, t.x, t.alpha_n,
                                  t.alpha_t, t.beta, t.teeth)]
    values = [v for v in inputs if v is not None]
    if len(values) < len(inputs):
        return None
    r, r_b, m, x, a_n, a_t, beta, z = values
    with mpmath.workprec(WORKING_BITS):
        d_y, d_b = 2 * r + 2 * x * m, 2 * r_b
        if float(d_y / d_b) <= 1:
            return None, None
        cos_bb = mpmath.mpf(1) if t.beta == 0 else mpmath.cos(mpmath.asin(mpmath.sin(beta) * mpmath.cos(a_n)))
        tan_y = mpmath.sqrt((d_y / d_b) ** 2 - 1)
        s_t = m * (mpmath.pi / 2 + 2 * x * mpmath.tan(a_n)) / mpmath.cos(beta)
        inv_t = mpmath.tan(a_t) - a_t
        eta = s_t / (2 * r) + inv_t if t.internal else mpmath.pi / z - s_t / (2 * r) - inv_t
        if t.internal:
            ball = d_b * cos_bb * (tan_y - mpmath.tan(tan_y - eta))
        else:
            ball = d_b * cos_bb * (mpmath.tan(tan_y + eta) - tan_y)
        ball_40 = sympy.Float(ball, 40)
        if ball_40 <= 0:
            return None, None
        d_m_ball = mpmath.mpf(ball_40._mpf_)
        term = d_m_ball / (m * z * mpmath.cos(a_n))
        target = eta - term if t.internal else term - eta
        try:
            alpha_m = solve_inv(sympy.Float(target, 45))
        except ValueError:   # inv a_M <= 0: the ball's centre would sit inside the base circle
            return None, None
        d_m = 2 * r_b / mpmath.cos(mpmath.mpf(alpha_m._mpf_))
        teeth = int(t.teeth)
        across = d_m if teeth % 2 == 0 else d_m * mpmath.cos(mpmath.pi / (2 * teeth))
        over = across - d_m_ball if t.internal else across + d_m_ball
        return ball_40, sympy.Float(over, 40)


def train_datasheets(train: "Train", pairs: list, exact: Callable[[Expr], Expr]) -> list[DataSheet]:
    """The data sheet of every cylindrical involute gear of `train` with a module and numeric
    teeth, in declaration order; a gear that meshes takes its pair's tooth geometry (and so
    its tip shortening), one that does not the tooth system's. Racks, noncircular, bevel
    gears have none, nor worms and their wheels: a worm's module is axial (m_n = m_x cos
    gamma) and a throated wheel is not measured over spans or balls; the worm pair table
    gives their geometry."""
    from gearlang.analysis.geometry.tooth import tooth_of
    from gearlang.model import GearKind, Hand

    from gearlang.model import MeshKind

    bevel = {g for m in train.meshes if m.kind in (MeshKind.BEVEL, MeshKind.WORM) for g in (m.a, m.b)}
    meshed: dict[str, ToothGeometry] = {}
    for pair in pairs:
        if getattr(pair, "kind", None) is not MeshKind.BEVEL:
            for name, tooth in getattr(pair, "tooth", {}).items():
                meshed.setdefault(name, tooth)
    out: list[DataSheet] = []
    done: dict[Expr, Expr] = {}

    def bound(value: Expr) -> Expr:
        """`exact(value)`, once for each value (the gears of a train share their module,
        angles and tooth system); a number is its own."""
        if value.is_Number:
            return value
        found = done.get(value)
        if found is None:
            found = done[value] = exact(value)
        return found

    for name, gear in train.gears.items():
        if (gear.kind in (GearKind.RACK, GearKind.WORM) or gear.noncircular or gear.module is None
                or gear.teeth is None or name in bevel):
            continue
        if name not in meshed and lone_fault(gear) is not None:
            continue   # no sheet for teeth that cannot exist: `tooth-tip-fault` says why
        t = meshed.get(name) or tooth_of(gear, gear.module, gear.kind is GearKind.INTERNAL)
        t = ToothGeometry(*(bound(v) if isinstance(v, sympy.Basic) else v
                            for v in (t.teeth, t.module_n, t.module_t, t.alpha_n, t.alpha_t, t.beta,
                                      t.x, t.addendum_coeff, t.dedendum_coeff, t.fillet_coeff,
                                      t.internal, t.tip_shortening)))
        hand = None if not gear.helix_angle else ("left" if gear.hand is Hand.LEFT else "right")
        sheet = datasheet(name, t, hand, "in" if gear.pitch_spec == "diametral_pitch" else "mm")
        if sheet is not None:
            out.append(sheet)
    return out


def lone_fault(gear: Any) -> str | None:
    """Why a cylindrical gear in no mesh cannot have the teeth its shift gives (its pairs'
    `tooth-tip-fault` checks the others): the tip circle inside the base circle or pointed
    teeth (involute.tip_fault), no thickness on the reference circle, or a root circle of
    no radius. None when sound, not numeric, or not a cylindrical involute gear."""
    from gearlang.analysis.geometry.involute import is_num, num, tip_fault
    from gearlang.analysis.geometry.tooth import tooth_of
    from gearlang.model import GearKind

    if gear.kind in (GearKind.RACK, GearKind.WORM) or gear.noncircular or gear.module is None \
            or not is_num(gear.teeth, gear.module, gear.profile_shift):
        return None
    t = tooth_of(gear, gear.module, gear.kind is GearKind.INTERNAL)
    s_n = tooth_thickness_normal(t.module_n, t.alpha_n, t.x, t.internal)
    if num(s_n) <= 0:
        return f"its teeth have no thickness on the reference circle (s_n = {num(s_n) * 1000:.4g} mm)"
    if not t.internal and num(t.root_radius) <= 0:
        return f"its root circle has no radius (d_f = {num(2 * t.root_radius) * 1000:.4g} mm)"
    return tip_fault(t)


def lone_tooth_faults(train: "Train") -> list:
    """`tooth-tip-fault` for the gears that mesh nothing (a pair checks its own gears)."""
    from gearlang.diagnostics import error

    meshed = {g for m in train.meshes for g in (m.a, m.b)}
    out = []
    for name, gear in train.gears.items():
        why = None if name in meshed else lone_fault(gear)
        if why is not None:
            span = gear.attribute_spans.get("profile_shift") or gear.attribute_spans.get("teeth") or gear.span
            out.append(error("tooth-tip-fault", f"`{name}` cannot have the teeth it is given: {why}",
                             span, label=f"`{name}`", help=f"bring the profile shift of `{name}` nearer 0, or "
                                                           "use more teeth"))
    return out
