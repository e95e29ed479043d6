"""Centrodes (pitch curves) of a noncircular pair and their checks (seed Eq. 1.4-1.5, §1.15).

The input turns about the origin, the output about (E, 0). With the signed g_s of
`noncircular.py`, Eq. 1.5 puts the pitch point at u_pi = E g_s/(g_s - 1) on the X axis:

  external (g_s = -g):  r_i = E g/(1 + g),  r_o = E/(1 + g),   r_i + r_o = E
  internal (g_s = +g):  r_i = E g/|1 - g|,  r_o = E/|1 - g|,   |r_o - r_i| = E

On the input body the pitch point sits at polar angle theta_i = -v (the body has turned by v
under a fixed line of centres), on the output at phi_o = pi - v_o,signed(v); each centrode's
curvature follows from the polar formula k = (r^2 + 2 r'^2 - r r'')/(r^2 + r'^2)^(3/2)
with d(phi_o)/dv = g. A negative k is a concave stretch; there g' is too high (seed §1.15).
"""

from __future__ import annotations

from dataclasses import field
from typing import TYPE_CHECKING, Any

import sympy

if TYPE_CHECKING:   # numpy is imported where it is used: it is off the check path
    import numpy

from gearlang.diagnostics import Diagnostic, error, warning
from gearlang.model import GearKind, MeshKind
from gearlang.records import dataclass

V = sympy.Symbol("v", real=True)


def numpy_function(expr: sympy.Expr):
    """A numpy function of v; constant parts are evaluated first (numpy cannot take sin of an
    integer above 2^64, which lambdify would pass through exactly)."""
    return sympy.lambdify(V, sympy.N(expr, 30), modules="numpy")
SAMPLES_PER_TURN = 360
FINE = 20          # integration sub-steps per sample for v_o(v)
MAX_TURNS = 6
POINTED = 0.01     # radius of curvature below this fraction of E reads as a point


@dataclass
class Centrodes:
    """Both pitch curves: symbolic radii and curvatures, and sampled points (metres)."""

    center_distance: float           # metres; 1.0 with `unit_e` when the spec gave none
    unit_e: bool
    internal: bool
    r_in: sympy.Expr
    r_out: sympy.Expr
    curvature_in: sympy.Expr
    curvature_out: sympy.Expr
    v: numpy.ndarray = field(repr=False)
    v_out: numpy.ndarray = field(repr=False)
    radius_in: numpy.ndarray = field(repr=False)
    radius_out: numpy.ndarray = field(repr=False)
    kappa_in: numpy.ndarray = field(repr=False)
    kappa_out: numpy.ndarray = field(repr=False)
    g: numpy.ndarray = field(repr=False)
    turns: int = 1
    valid: numpy.ndarray | None = field(default=None, repr=False)

    def points_in(self) -> tuple[numpy.ndarray, numpy.ndarray]:
        """The input centrode in the input body's frame (x, y)."""
        import numpy
        theta = -self.v
        sign = -1.0 if self.internal and numpy.all(self.g < 1) else 1.0
        return sign * self.radius_in * numpy.cos(theta), sign * self.radius_in * numpy.sin(theta)

    def points_out(self) -> tuple[numpy.ndarray, numpy.ndarray]:
        """The output centrode in the output body's frame (x, y): the pitch point lies
        towards the input (polar angle pi in the fixed frame) and the body has turned by the
        signed v_o (negative for external pairs), so phi_o = pi - v_o_signed."""
        import numpy
        signed = self.v_out if self.internal else -self.v_out
        # towards the input, except an internal pair's output pinion (g > 1: a ring drives),
        # whose pitch point lies beyond it, away from the input's axis
        phi = (0.0 if self.internal and numpy.all(self.g > 1) else numpy.pi) - signed
        return self.radius_out * numpy.cos(phi), self.radius_out * numpy.sin(phi)

    def rows(self) -> list[tuple[str, str, Any, float | None, str]]:
        unit = "E" if self.unit_e else "mm"
        f = 1.0 if self.unit_e else 1000.0
        one = slice(0, SAMPLES_PER_TURN)
        return [
            ("r_i(v)", "input centrode radius (Eq. 1.5a)", sympy.nsimplify(self.r_in * f), None, unit),
            ("r_o(v)", "output centrode radius (Eq. 1.5b)", sympy.nsimplify(self.r_out * f), None, unit),
            ("r_i min", "smallest input radius", None, float(self.radius_in[one].min() * f), unit),
            ("r_i max", "largest input radius", None, float(self.radius_in[one].max() * f), unit),
            ("r_o min", "smallest output radius", None, float(self.radius_out.min() * f), unit),
            ("r_o max", "largest output radius", None, float(self.radius_out.max() * f), unit),
            ("k_i min", "least curvature of the input centrode", None, float(self.kappa_in.min() / f), f"1/{unit}"),
            ("k_o min", "least curvature of the output centrode", None, float(self.kappa_out.min() / f), f"1/{unit}"),
        ]

    def to_json(self, every: int = 10) -> dict[str, Any]:
        import numpy
        f = 1.0 if self.unit_e else 1000.0
        xi, yi = self.points_in()
        xo, yo = self.points_out()
        step = slice(None, None, every)
        return {
            "unit": "E" if self.unit_e else "mm",
            "center_distance": self.center_distance * f,
            "r_in": sympy.sstr(self.r_in), "r_out": sympy.sstr(self.r_out),
            "turns": self.turns,
            "samples": [
                {"v_deg": float(numpy.degrees(a)), "v_out_deg": float(numpy.degrees(b)),
                 "r_in": float(ri * f), "r_out": float(ro * f),
                 "in": [float(x * f), float(y * f)], "out": [float(p * f), float(q * f)]}
                for a, b, ri, ro, x, y, p, q in zip(self.v[step], self.v_out[step], self.radius_in[step],
                                                     self.radius_out[step], xi[step], yi[step],
                                                     xo[step], yo[step])],
        }


def polar_curvature(r: sympy.Expr, rate: sympy.Expr) -> sympy.Expr:
    """Curvature of the polar curve r(phi) with d(phi)/dv = rate, r given in v."""
    r_phi = sympy.diff(r, V) / rate
    r_phiphi = sympy.diff(r_phi, V) / rate
    return (r ** 2 + 2 * r_phi ** 2 - r * r_phiphi) / (r ** 2 + r_phi ** 2) ** sympy.Rational(3, 2)


def centrode_radii(g: sympy.Expr, center: sympy.Expr, internal: bool, below_one: bool = True
                   ) -> tuple[sympy.Expr, sympy.Expr]:
    """(r_i, r_o) from Eq. 1.5 with the signed ratio (see the module docstring)."""
    if not internal:
        return center * g / (1 + g), center / (1 + g)
    if below_one:
        return center * g / (1 - g), center / (1 - g)
    return center * g / (g - 1), center / (g - 1)


def centrodes_of(result) -> Centrodes | None:
    """Sample both centrodes over enough input turns to close the output's (q of p/q)."""
    import numpy
    internal = result.kind is MeshKind.INTERNAL
    unit_e = result.center_distance is None
    center = 1.0 if unit_e else float(result.center_distance)
    g_fn = numpy_function(result.g)
    turns = 1
    if result.integral is not None and result.integral.rational and result.integral.ratio.is_Rational:
        turns = int(min(MAX_TURNS, max(1, result.integral.ratio.q)))
    n = SAMPLES_PER_TURN * turns
    fine = numpy.linspace(0.0, 2 * numpy.pi * turns, n * FINE + 1)
    g_fine = numpy.broadcast_to(numpy.asarray(g_fn(fine), dtype=float), fine.shape).copy()
    v = fine[::FINE][:n]
    if getattr(result, "f", None) is not None and not (result.f.free_symbols - {V}):
        # v_o(v) from the closed-form antiderivative f of the signed g (Eq. 1.15): exact
        # to rounding; f turns the output backwards on an external pair
        f_fn = numpy_function(result.f)
        f_v = numpy.broadcast_to(numpy.asarray(f_fn(v), dtype=float), v.shape)
        v_out = (f_v - float(f_fn(0.0))) * (1.0 if internal else -1.0) + 0.0   # no -0.0
    else:
        # no closed form: the cumulative trapezoid rule on the fine grid (error ~ h^2 g'')
        cumulative = numpy.concatenate([[0.0], numpy.cumsum((g_fine[1:] + g_fine[:-1]) / 2
                                                            * numpy.diff(fine))])
        v_out = cumulative[::FINE][:n]
    g = g_fine[::FINE][:n]
    below_one = bool(numpy.all(g < 1)) if internal else True
    E = sympy.Symbol("E", positive=True)
    r_in, r_out = centrode_radii(result.g, E, internal, below_one)
    k_in = polar_curvature(r_in, sympy.Integer(1))
    k_out = polar_curvature(r_out, result.g)
    subs = {E: center}
    with numpy.errstate(all="ignore"):
        radius_in = _sample(r_in.subs(subs), v)
        radius_out = _sample(r_out.subs(subs), v)
        kappa_in = _sample(k_in.subs(subs), v)
        kappa_out = _sample(k_out.subs(subs), v)
    e_value = sympy.nsimplify(result.center_distance) if not unit_e else E
    return Centrodes(center, unit_e, internal, r_in.subs(E, e_value), r_out.subs(E, e_value),
                     k_in.subs(E, e_value), k_out.subs(E, e_value), v, v_out, radius_in, radius_out,
                     kappa_in, kappa_out, g, turns)


def _sample(expr: sympy.Expr, v: numpy.ndarray) -> numpy.ndarray:
    import numpy
    fn = numpy_function(expr)
    return numpy.broadcast_to(numpy.asarray(fn(v), dtype=float), v.shape).copy()


def check_centrodes(result, gear_kinds: dict[str, GearKind] | None = None) -> list[Diagnostic]:
    """`centrode-crosses-axis` (error) where the pitch point leaves the line of centres'
    segment between the axes (external: g <= 0; internal: g crosses 0 or 1), and
    `centrode-concave` (warning) where an external gear's centrode turns concave or pointed."""
    import numpy
    c = result.centrodes
    if c is None:
        return []
    span = result.mesh.transmission.span
    out: list[Diagnostic] = []
    g = c.g
    low = _least(result.g, c.v)   # between the samples too: g may dip below 0 within a degree
    touch = 1e-9 * float(numpy.nanmax(numpy.abs(g))) if numpy.isfinite(g).any() else 0.0
    if low is not None and low[0] <= touch < float(numpy.nanmin(g)):
        g = g.copy()
        g[int(numpy.argmin(numpy.abs(c.v - low[1])))] = low[0]
    bad = ~numpy.isfinite(g) | (g <= touch)   # touching 0 is through the axis too
    if c.internal:
        bad |= (g >= 1) if numpy.mean(g < 1) >= 0.5 else (g <= 1)
    if bad.any():
        at = float(numpy.degrees(c.v[numpy.argmax(bad)]))
        where = "its own axis" if numpy.nanmin(g) <= touch else "infinity"
        out.append(error(
            "centrode-crosses-axis",
            f"the centrodes of `{result.name}` leave the line between the axes at v = {at:.4g} deg",
            span, label=f"g(v) reaches {float(numpy.nanmin(g) if numpy.nanmin(g) <= touch else numpy.nanmax(g)):.4g}",
            notes=(f"the pitch point u_pi = E g_s/(g_s - 1) (Eq. 1.5) passes {where}: a gear would have "
                   f"to cross the other's axis",),
            help="keep g(v) positive everywhere" + (" and on one side of 1" if c.internal else "")))
        return out
    winding = _winds(result)
    if winding is not None:
        out.append(winding)
        return out
    e = c.center_distance
    if e <= 0:
        out.append(error(
            "center-distance-too-small", f"the axes of `{result.name}` coincide (centre distance 0)",
            span, label="the gears would turn on one axis",
            help="give the second axis its place: `revolute b -> frame at 60mm`"))
        return out
    for label, gear, kappa, radius in (("input", result.a, c.kappa_in, c.radius_in),
                                       ("output", result.b, c.kappa_out, c.radius_out)):
        if c.internal and label == "output":
            continue  # the ring's pitch curve is concave by nature
        kinds = gear_kinds or {}
        if kinds.get(gear) is GearKind.INTERNAL:
            continue
        concave = kappa < -1e-9 / e
        pointed = numpy.abs(1 / numpy.where(kappa == 0, numpy.inf, kappa)) < POINTED * e
        if concave.any() or pointed.any():
            index = int(numpy.argmax(concave | pointed))
            at = float(numpy.degrees(c.v[index]))
            g1 = result.derivatives[0] if result.derivatives else None
            g1_at = float(sympy.N(g1.subs(V, c.v[index]))) if g1 is not None else float("nan")
            shape = "concave" if concave.any() else "pointed"
            out.append(warning(
                "centrode-concave",
                f"the {label} centrode of `{result.name}` turns {shape} near v = {at:.4g} deg",
                span, label=f"g'(v) = {g1_at:.4g} there",
                notes=(f"least curvature {float(kappa.min()) / (1 if c.unit_e else 1000):.4g} per "
                       f"{'E' if c.unit_e else 'mm'} (the table's k min); "
                       "a concave pitch curve needs a cutter smaller than its radius",),
                help="reduce the amplitude of g(v) (its kinematic acceleration g') or raise its mean"))
    return out


def _least(g: sympy.Expr, v: "numpy.ndarray") -> tuple[float, float] | None:
    """(least g, where) over a turn, sampled 64 times finer than the centrodes and refined by
    golden sections about the least sample; None where g cannot be sampled."""
    import numpy
    fn = numpy_function(g)
    grid = numpy.linspace(0.0, 2 * numpy.pi, 64 * max(len(v), 360) + 1)
    with numpy.errstate(all="ignore"):
        values = numpy.broadcast_to(numpy.asarray(fn(grid), dtype=float), grid.shape)
    if not numpy.all(numpy.isfinite(values)):
        return None
    i = int(numpy.argmin(values))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    ratio = (5 ** 0.5 - 1) / 2
    for _ in range(60):
        c, d = b - ratio * (b - a), a + ratio * (b - a)
        if float(fn(c)) < float(fn(d)):
            b = d
        else:
            a = c
    x = (a + b) / 2
    return min(float(fn(x)), float(values[i])), x


def _winds(result) -> Diagnostic | None:
    """An output that turns p/q times per input turn (the integral of g, seed §1.15) closes its
    pitch curve after q input turns, but winds p times round its axis on the way: the curve is
    one curve only if g repeats every 2 pi q/p of input (its radius at output angle phi and
    phi + 2 pi the same). `centrode-winds` where it does not."""
    import numpy
    integral = result.integral
    if integral is None or not integral.rational or not integral.ratio.is_Rational or integral.ratio.p < 2:
        return None
    p, q = int(integral.ratio.p), int(integral.ratio.q)
    fn = numpy_function(result.g)
    v = numpy.linspace(0.0, 2 * numpy.pi, 721)
    with numpy.errstate(all="ignore"):
        here = numpy.broadcast_to(numpy.asarray(fn(v), dtype=float), v.shape)
        later = numpy.broadcast_to(numpy.asarray(fn(v + 2 * numpy.pi * q / p), dtype=float), v.shape)
    gap = float(numpy.max(numpy.abs(later - here)))
    if not numpy.isfinite(gap) or gap <= 1e-9 * float(numpy.max(numpy.abs(here))):
        return None
    turns = f"{p}" if q == 1 else f"{p}/{q}"
    return error("centrode-winds",
                 f"the output of `{result.name}` turns {turns} times a turn of the input, but g(v) does not "
                 f"repeat every {'1/' + str(p) if q == 1 else f'{q}/{p}'} turn: its pitch curve winds {p} "
                 f"times round its axis and crosses itself", result.mesh.transmission.span,
                 label=f"g(v + 2 pi {q}/{p}) differs from g(v) by up to {gap:.3g}",
                 notes=("the output's radius must be the same at output angle phi and phi + 2 pi, so g "
                        f"must repeat after the input advance that turns the output once (2 pi {q}/{p})",),
                 help=(f"build g(v) from cos({p}*v) and sin({p}*v) and their multiples, e.g. "
                       f"`g(v) = {turns} + 1/10*cos({p}*v)`") if q == 1 else
                      "make the mean of g over a turn a whole number or its inverse (1, 2, 1/2, ...)")
