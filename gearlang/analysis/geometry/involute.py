"""Involute geometry of one gear and one pair: the pure formulas behind `pairs.py`.

Exact in, exact out where the answer is algebraic (pitch and base radii, reference centre
distance); transcendental results (operating pressure angle of a profile-shifted pair, the
involute function's inverse) are solved numerically with mpmath at 40 digits and returned
as sympy Floats. Lengths are metres, angles radians.

Conventions (ISO 21771 / KHK, stated once):
- `module` is the NORMAL module m_n; transverse m_t = m_n / cos(beta).
- internal gears: teeth and profile shift are positive numbers; the pair's working
  relation uses (z2 - z1) and (x2 - x1) (KHK's form of ISO 21771 with signed z2).
- tip radius of an external gear r + m_n (h_a* + x - k), of an internal one
  r - m_n (h_a* - x) (KHK); k is the tip shortening that keeps the basic rack's
  clearance when a shifted pair runs at a_w < a + (x1 + x2) m_n.
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING, Any, Callable

import mpmath
import sympy

from gearlang.analysis.geometry.undercut import fillet_crossing
from gearlang.exact import to_float, to_mpf
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
_DPS = 40


def inv(alpha: Expr) -> Expr:
    """The involute function inv(a) = tan a - a (polar angle of the involute at pressure angle a)."""
    return sympy.tan(alpha) - alpha


def is_num(*values: object) -> bool:
    """Whether every value is a concrete number (no free parameters)."""
    return all(isinstance(v, (int, float)) or (isinstance(v, sympy.Basic) and _is_number(v))
               for v in values)


@functools.lru_cache(maxsize=8192)
def _is_number(value: sympy.Basic) -> bool:
    """`is_number` walks the whole expression; the pair geometry asks it of the same radii
    and angles in every figure and check, and again in each re-analysis of a session."""
    return bool(value.is_number)


def num(value: Expr) -> float:
    """A float for display and comparisons (40-digit evaluation first); an expression met
    again (the same radius in the next check, a twin set's) is evaluated once."""
    if isinstance(value, (int, float)):
        return float(value)
    return _num(value)


@functools.lru_cache(maxsize=4096)
def _num(value: Expr) -> float:
    return to_float(value)


def root(value: Expr) -> float:
    """The float of sqrt(value) for a positive number, from its 40-digit evaluation (sympy's
    sqrt of a sum of trig terms first asks its assumptions for the sum's sign: slow)."""
    with mpmath.workdps(_DPS):
        return float(mpmath.sqrt(mp(value)))


@functools.lru_cache(maxsize=4096, typed=True)
def mp(value: Expr) -> mpmath.mpf:
    return to_mpf(value, _DPS)


@functools.lru_cache(maxsize=1024, typed=True)
def solve_inv(target: Expr) -> Expr:
    """The angle a in (0, pi/2) with inv(a) = target, to 40 digits (Newton from Cheng's start)."""
    with mpmath.workdps(_DPS):
        c = mp(target)
        if c <= 0:
            raise ValueError("inv(a) must be positive")
        start = mpmath.cbrt(3 * c) if c < mpmath.mpf("0.5") else mpmath.atan(c)
        root = mpmath.findroot(lambda a: mpmath.tan(a) - a - c, start)
        return sympy.Float(mpmath.nstr(root, _DPS), _DPS)


def transverse_pressure_angle(alpha_n: Expr, beta: Expr) -> Expr:
    """tan a_t = tan a_n / cos(beta) (ISO 21771); a_n itself for spur teeth."""
    if beta == 0:
        return alpha_n
    return sympy.atan(sympy.tan(alpha_n) / sympy.cos(beta))


def _per_tooth(figure: Callable[[Any], Expr]) -> Callable[[Any], Expr]:
    """Remember a figure of a ToothGeometry by the tooth's content, each field with its type
    (2 and 2.0 stay apart): the same gear comes back in every pair it meshes in, in a twin
    set and in each re-analysis of a session, and its sqrt and trig forms cost sympy's
    assumptions each time."""
    remembered: dict[tuple, Expr] = {}

    @functools.wraps(figure)
    def cached(tooth: Any) -> Expr:
        key = tuple((type(v), v) for v in (getattr(tooth, f) for f in tooth.__slots__))
        found = remembered.get(key)
        if found is None:
            if len(remembered) >= 4096:
                remembered.clear()
            found = remembered[key] = figure(tooth)
        return found

    return cached


@dataclass(frozen=True, slots=True)
class ToothGeometry:
    """One gear's circles; `internal` flips which side of the pitch circle the teeth are."""

    teeth: Expr
    module_n: Expr
    module_t: Expr
    alpha_n: Expr
    alpha_t: Expr
    beta: Expr
    x: Expr
    addendum_coeff: Expr
    dedendum_coeff: Expr
    fillet_coeff: Expr
    internal: bool
    tip_shortening: Expr = sympy.Integer(0)

    @property
    def pitch_radius(self) -> Expr:
        """Reference radius r = z m_t / 2 (seed: P_d = N/2u, P_d = 1/m)."""
        return self.teeth * self.module_t / 2

    @property
    def base_radius(self) -> Expr:
        """r_b = r cos a_t: the involute's evolute."""
        return self.pitch_radius * sympy.cos(self.alpha_t)

    @property
    def addendum(self) -> Expr:
        """h_a = m_n (h_a* + x - k) outward (external) or m_n (h_a* - x) inward (internal)."""
        if self.internal:
            return self.module_n * (self.addendum_coeff - self.x)
        return self.module_n * (self.addendum_coeff + self.x - self.tip_shortening)

    @property
    def dedendum(self) -> Expr:
        """h_f = m_n (h_f* - x) (external) or m_n (h_f* + x) (internal)."""
        if self.internal:
            return self.module_n * (self.dedendum_coeff + self.x)
        return self.module_n * (self.dedendum_coeff - self.x)

    @property
    def tip_radius(self) -> Expr:
        return self.pitch_radius - self.addendum if self.internal else self.pitch_radius + self.addendum

    @property
    def root_radius(self) -> Expr:
        return self.pitch_radius + self.dedendum if self.internal else self.pitch_radius - self.dedendum

    @property
    def clearance(self) -> Expr:
        """c = (h_f* - h_a*) m_n: the basic rack's tip-to-root gap."""
        return (self.dedendum_coeff - self.addendum_coeff) * self.module_n

    @property
    def flank_end_coeff(self) -> Expr:
        """h_FfP* = h_fP* - rho_fP* (1 - sin a_n): where the generating rack's straight flank
        ends, above its reference line, in modules (DIN 3960); 1.25 - 0.38 (1 - sin 20deg) =
        0.99997 for ISO 53, the full-depth addendum of Shigley's Eq. 13-11 up to 3e-5."""
        return self.dedendum_coeff - self.fillet_coeff * (1 - sympy.sin(self.alpha_n))

    @_per_tooth
    def undercut_depth(self) -> Expr:
        """How far the end of the generating rack's straight flank passes the interference
        point, in metres: m_n (h_FfP* - x) - r sin^2 a_t (<= 0: no undercut).

        That point sits (h_FfP* - x) m_n from the reference line; the flank stays clear of
        the tangent point T when that is at most r sin^2(a_t) (DIN 3960's undercut limit;
        Shigley Eq. 13-11 with the cutter's own flank height)."""
        return self.module_n * (self.flank_end_coeff - self.x) - self.pitch_radius * sympy.sin(self.alpha_t) ** 2

    @_per_tooth
    def minimum_teeth_exact(self) -> Expr:
        """z_min = 2 (h_FfP* - x) cos(beta) / sin^2 a_t: fewest teeth free of undercut
        (17.097 for ISO 53 at 20 deg, 30.8 with its fillet at 14.5 deg)."""
        return 2 * (self.flank_end_coeff - self.x) * sympy.cos(self.beta) / sympy.sin(self.alpha_t) ** 2

    @_per_tooth
    def form_radius(self) -> Expr:
        """Where the generated involute begins (DIN 3960's form circle r_F): the rack
        cutter's straight flank ends at h_FfP = (h_fP* - rho_fP* (1 - sin a_n)) m_n above
        the reference line, r_F = sqrt(r_b^2 + l^2) with l its point on the line of action;
        undercut (l < 0), where the rack's tip fillet sweeps back across the involute
        (`undercut.fillet_crossing`, a 40-digit Float); r_b for an internal gear."""
        along = self._form_along()
        if along is not None:
            return sympy.sqrt(self.base_radius ** 2 + along ** 2)
        crossing = self._undercut_form()
        return self.base_radius if crossing is None else crossing

    def form_radius_value(self) -> float:
        """form_radius as a float for the checks, from its two legs r_b and l: sympy's sqrt
        of their squares first asks its assumptions (a tenth of a pair's geometry)."""
        along = self._form_along()
        if along is not None:
            return math.hypot(num(self.base_radius), num(along))
        crossing = self._undercut_form()
        return num(self.base_radius if crossing is None else crossing)

    def _form_along(self) -> Expr | None:
        """The flank end's point on the line of action from the base circle's tangent point,
        l = r sin a_t - (h_FfP - x m_n) / sin a_t; None when the involute does not start
        there (internal; undercut, l <= 0). A symbolic l is kept: undecided, its closed form."""
        if self.internal:
            return None
        h_flank = self.flank_end_coeff * self.module_n
        along = self.pitch_radius * sympy.sin(self.alpha_t) - (h_flank - self.x * self.module_n) / sympy.sin(self.alpha_t)
        if is_num(along) and num(along) <= 0:
            return None
        return along

    @_per_tooth
    def _undercut_form(self) -> Expr | None:
        """The undercut gear's form radius, where the envelope of the rack's tip fillet
        crosses the involute (gearlang/analysis/geometry/undercut.py), as a 40-digit Float;
        None (r_b, the involute's lowest point, as before) where the flank end just reaches
        T (l = 0) or a figure is not a number."""
        fields = (self.teeth, self.module_n, self.module_t, self.alpha_n, self.alpha_t, self.beta,
                  self.x, self.dedendum_coeff, self.fillet_coeff)
        if self.internal or not is_num(*fields):
            return None
        with mpmath.workdps(_DPS):
            r, m_n = mp(self.pitch_radius), mp(self.module_n)
            eta_end = -(mp(self.flank_end_coeff) - mp(self.x)) * m_n
            found = fillet_crossing(r, mp(self.base_radius), mp(self.alpha_n), mp(self.alpha_t),
                                    mp(self.beta), eta_end, mp(self.fillet_coeff) * m_n)
            return None if found is None else sympy.Float(mpmath.nstr(found, _DPS), _DPS)

    @_per_tooth
    def form_length(self) -> Expr:
        """sqrt(r_F^2 - r_b^2): the form circle's point on the line of action, measured from
        the base circle's tangent point (where a mating tip's contact must stop). With
        r_F^2 = r_b^2 + l^2 and l a positive number that is l itself, as sympy's sqrt finds
        after asking its assumptions whether l > 0 (a 40-digit evaluation; here known)."""
        along = self._form_along()
        if along is not None and is_num(along):
            return along
        return sympy.sqrt(self.form_radius() ** 2 - self.base_radius ** 2)


@functools.lru_cache(maxsize=1024, typed=True)
def minimum_teeth(z_min_exact: Expr) -> int:
    """The smallest whole tooth count free of undercut, z >= z_min compared exactly: 18 at
    20 deg with ISO 53's rack (z_min = 17.10), 31 at 14.5 deg (30.8), 12 at 25 deg (11.5).

    Handbooks quote 17 at 20 deg (KHK, AGMA); that accepts the 0.006 m_n undercut
    (`ToothGeometry.undercut_depth`), which gearlang reports instead of hiding."""
    with mpmath.workdps(_DPS):
        bound = mp(z_min_exact)
        whole = int(mpmath.ceil(bound))
        if abs(bound - (whole - 1)) < mpmath.mpf(10) ** (10 - _DPS):
            whole -= 1   # z_min a whole number up to rounding: that many teeth just do
    return max(1, whole)


class NoZeroBacklash(ValueError):
    """The shift sum is so negative that inv a_wt <= 0: no centre distance makes the pair
    mesh without backlash (external teeth too thin to touch; internal ones jam everywhere).
    `least` is the smallest shift sum that has one: -(z1 +/- z2) inv a_t / (2 tan a_n)."""

    def __init__(self, least: float):
        super().__init__(f"no zero-backlash centre distance: the shift sum must exceed {least:.4f}")
        self.least = least


def tip_fault(tooth: ToothGeometry) -> str | None:
    """Why an external gear's tooth cannot be drawn as its tips say: the tip circle inside the
    base circle (no involute), or teeth pointed below the tip circle, where the transverse
    tip thickness s_at = d_a (s_t/d + inv a_t - inv a_at) <= 0, s_t = m_t (pi/2 + 2 x tan a_n),
    cos a_at = r_b / r_a (ISO 21771); or a root circle of no radius (the tooth spaces meet
    at the axis: a deep dedendum on few teeth). None when the tooth is sound or not numeric."""
    if tooth.internal or not is_num(tooth.tip_radius, tooth.base_radius, tooth.x, tooth.alpha_t):
        return None
    if is_num(tooth.root_radius) and num(tooth.root_radius) <= 0:
        return f"its root circle has no radius (d_f = {num(2 * tooth.root_radius) * 1000:.4g} mm)"
    r_a, r_b = num(tooth.tip_radius), num(tooth.base_radius)
    if r_a <= r_b:
        return f"its tip circle (r_a = {r_a * 1000:.4g} mm) lies inside its base circle (r_b = {r_b * 1000:.4g} mm)"
    s_at = tip_thickness(tooth)
    if s_at <= 0:
        return f"its teeth come to a point below the tip circle (tip thickness {s_at * 1000:.4g} mm)"
    return None


THIN_TIPS = 0.2
"""Of the normal module: a tip land thinner than this chips and, hardened, goes brittle
through (handbooks ask 0.2-0.4 m_n); `thin-tips` warns below it."""


def tip_thickness(tooth: ToothGeometry) -> float:
    """s_at = d_a (s_t/d + inv a_t - inv a_at), s_t = m_t (pi/2 + 2 x tan a_n), cos a_at =
    r_b / r_a (ISO 21771), in metres, of an external gear whose tip lies outside its base."""
    r_a, r_b = num(tooth.tip_radius), num(tooth.base_radius)
    s_t = num(tooth.module_t) * (math.pi / 2 + 2 * num(tooth.x) * math.tan(num(tooth.alpha_n)))
    a_at = math.acos(r_b / r_a)
    return 2 * r_a * (s_t / (2 * num(tooth.pitch_radius)) + num(inv(tooth.alpha_t)) - (math.tan(a_at) - a_at))


def tip_land_normal(tooth: ToothGeometry) -> float:
    """s_an = s_at cos b_a, tan b_a = tan b r_a / r: the tip land in the normal section, the
    one the 0.2-0.4 m_n guidance means (a helical tooth's transverse land is wider by
    1/cos b_a); in metres."""
    r_a, r = num(tooth.tip_radius), num(tooth.pitch_radius)
    return tip_thickness(tooth) * math.cos(math.atan(math.tan(num(tooth.beta)) * r_a / r))


@functools.lru_cache(maxsize=1024, typed=True)
def working_pressure_angle(alpha_t: Expr, alpha_n: Expr, x_sum: Expr, z_sum: Expr) -> Expr:
    """inv a_wt = inv a_t + 2 tan a_n (x1 + x2)/(z1 + z2) (ISO 21771; internal: x2 - x1,
    z2 - z1). Exact a_t when the shift sum is zero, else a 40-digit Float."""
    if x_sum == 0:
        return alpha_t
    target = inv(alpha_t) + 2 * sympy.tan(alpha_n) * x_sum / z_sum
    if is_num(target) and num(target) <= 0:
        raise NoZeroBacklash(num(-z_sum * inv(alpha_t) / (2 * sympy.tan(alpha_n))))
    return solve_inv(target)


@functools.lru_cache(maxsize=1024, typed=True)
def operating_angle_at(center: Expr, reference_center: Expr, alpha_t: Expr) -> Expr:
    """a' with a' cos a' = a cos a_t = r_b1 +/- r_b2: the pressure angle at any centre distance."""
    if is_num(center) and num(center) <= 0:   # the two axes coincide (or a negative distance)
        raise ValueError("centre distance below the base-circle sum")
    ratio = reference_center * sympy.cos(alpha_t) / center
    if is_num(ratio) and not (0 < num(ratio) <= 1):
        raise ValueError("centre distance below the base-circle sum")
    return sympy.acos(ratio)


def backlash_from_center_change(zero_backlash_center: Expr, alpha_w: Expr, center: Expr,
                                reference_center: Expr, alpha_t: Expr,
                                internal: bool = False) -> tuple[Expr, Expr, Expr]:
    """Circumferential backlash at the operating pitch circle when a pair designed for
    zero backlash at a_w runs at a' (Eq. 1.13 read through the involute):

        j_t = +/- 2 a' (inv a' - inv a_w),   j_bt = j_t cos a' (along the line of action),

    and its first-order form j_t ~ +/- 2 (a' - a_w) tan a_w. The sign is + for an external
    pair (pulling the axes apart opens backlash) and - for an internal one (moving the
    pinion away from the ring's axis drives its teeth deeper into the ring's spaces, which
    narrow outward): from j = e_w2 - s_w1 on the operating circles,
    j_t = 2 a' (inv a_w - inv a'). Returns (j_t, j_bt, first_order)."""
    sign = -1 if internal else 1
    alpha_new = operating_angle_at(center, reference_center, alpha_t)
    j_t = sign * 2 * center * (inv(alpha_new) - inv(alpha_w))
    return j_t, j_t * sympy.cos(alpha_new), sign * 2 * (center - zero_backlash_center) * sympy.tan(alpha_w)


def center_for_backlash(backlash: Expr, zero_backlash_center: Expr, alpha_w: Expr,
                        reference_center: Expr, alpha_t: Expr, internal: bool = False) -> Expr | None:
    """The centre distance E with +/- 2 E (inv a' - inv a_w) = j_t, a' = acos(a cos a_t / E):
    Eq. 1.13's backlash, produced by pulling the axes apart (external) or closer (internal;
    see `backlash_from_center_change`). Newton from the first-order guess
    a_w +/- j / (2 tan a_w); None where no real centre distance opens it (a ring pulled in
    past a cos a_t = E, where the involutes end: a' would be complex)."""
    sign = -1 if internal else 1
    with mpmath.workdps(_DPS):
        base = mp(reference_center * sympy.cos(alpha_t))
        inv_w = mp(inv(alpha_w))
        j = mp(backlash)

        def gap(e):
            a = mpmath.acos(base / e)
            return sign * 2 * e * (mpmath.tan(a) - a - inv_w) - j

        start = mp(zero_backlash_center) + sign * j / (2 * mpmath.tan(mp(alpha_w)))
        try:
            root = mpmath.findroot(gap, start)
        except (ValueError, ZeroDivisionError):   # no convergence: no such centre distance
            return None
        if isinstance(root, mpmath.mpc) or root < base:
            return None
        return sympy.Float(mpmath.nstr(root, _DPS), _DPS)


@functools.lru_cache(maxsize=1024, typed=True)
def path_of_contact(kind: str, tip1: Expr, base1: Expr, tip2: Expr | None, base2: Expr | None,
                    center: Expr, alpha_w: Expr, rack_addendum: Expr | None = None,
                    pitch1: Expr | None = None) -> tuple[Expr, Expr]:
    """(approach-side length from gear 1's tip, from gear 2's tip) along the line of action,
    each measured from the pitch point. Their sum is the path of contact g_a.

    external: sqrt(r_a1^2 - r_b1^2) - r_w1 sin a_w and sqrt(r_a2^2 - r_b2^2) - r_w2 sin a_w
    internal: gear 2 is the ring: r_w2 sin a_w - sqrt(r_a2^2 - r_b2^2)
    rack:     h_a,rack / sin a_w for the rack side (its addendum line above the pinion's
              rolling line)."""
    sin_w = sympy.sin(alpha_w)
    if kind == "rack":
        part1 = sympy.sqrt(tip1 ** 2 - base1 ** 2) - pitch1 * sin_w
        return part1, rack_addendum / sin_w
    assert tip2 is not None and base2 is not None   # a second gear's circles: not a rack
    r_w1 = base1 / sympy.cos(alpha_w)
    part1 = sympy.sqrt(tip1 ** 2 - base1 ** 2) - r_w1 * sin_w
    if kind == "internal":
        r_w2 = base2 / sympy.cos(alpha_w)
        return part1, r_w2 * sin_w - sympy.sqrt(tip2 ** 2 - base2 ** 2)
    r_w2 = base2 / sympy.cos(alpha_w)
    return part1, sympy.sqrt(tip2 ** 2 - base2 ** 2) - r_w2 * sin_w


def base_pitch(module_t: Expr, alpha_t: Expr) -> Expr:
    """p_bt = pi m_t cos a_t = 2 pi r_b / z (transverse base pitch)."""
    return sympy.pi * module_t * sympy.cos(alpha_t)
