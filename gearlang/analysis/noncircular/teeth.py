"""Whole teeth on a noncircular pair's pitch curves, and how far the pressure angle swings
(seed §1.15, which measures a noncircular gear's pressure angle from the pitch curve's
tangent and names the other choice, from the line of centres).

Each pitch curve carries its teeth at one circular pitch p_t = pi m_n / cos(beta) along its
arc, so it needs L = z p_t with z whole: L_i over one input turn, L_o = L_i q/p over one
output turn (the curves roll on each other, so their arcs are equal; the output turns p/q
times a turn of the input). On the input body the pitch point sits at polar angle -v and
radius r_i(v) (Eq. 1.5a), so

  dL/dv = sqrt(r_i^2 + r_i'^2) = r_i / cos(mu),   tan(mu) = r_i'/r_i = g'/(g (1 -+ g)),

mu the angle between the common tangent of the curves and the normal to the line of
centres. The rack cuts at its own pressure angle alpha to the tangent (the seed's
definition); against the line of centres the pressure angle runs over alpha -+ mu.

L is the trapezoid rule over one period of a smooth periodic integrand, which converges
faster than any power of the step. `noncircular-teeth-fit` warns where a given module
(and given teeth) leave a fraction of a pitch over: the last tooth would not mesh.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from gearlang.diagnostics import Diagnostic, warning
from gearlang.model import MeshKind, Train
from gearlang.records import dataclass

if TYPE_CHECKING:
    from sympy import Expr

    from gearlang.analysis.noncircular.transmission import NoncircularResult

SAMPLES = 4096     # samples of one input turn for the arc length and the tilt
FIT = 1e-3         # a pitch curve holds whole teeth when within this fraction of a pitch
DIGITS = 6         # significant digits of a suggested module (its teeth within FIT)


@dataclass(frozen=True)
class PitchTeeth:
    """The pitch curves' lengths (metres, or centre distances when `unit_e`), the teeth of
    the given module on them, and the largest tilt mu of the common tangent (radians)."""

    length_in: float
    length_out: float
    unit_e: bool
    tilt: float
    pressure_angle: float | None
    module: float | None = None             # the given normal module m_n (metres)
    cos_beta: float = 1.0                   # m_t = m_n / cos(beta)
    teeth_in: float | None = None           # L_i / (pi m_t)
    teeth_out: float | None = None
    given: tuple[int | None, int | None] = (None, None)

    def rows(self) -> list[tuple[str, str, Any, float | None, str]]:
        f, unit = (1.0, "E") if self.unit_e else (1000.0, "mm")
        out: list[tuple[str, str, Any, float | None, str]] = [
            ("L_i", "input pitch curve length", None, self.length_in * f, unit),
            ("L_o", "output pitch curve length (= L_i q/p)", None, self.length_out * f, unit)]
        if self.module is not None and self.teeth_in is not None and self.teeth_out is not None:
            m = f"module {self.module * 1000:.6g} mm"
            out += [("z_i", f"pitches of {m} on the input curve (whole for teeth)", None, self.teeth_in, ""),
                    ("z_o", f"pitches of {m} on the output curve (whole for teeth)", None, self.teeth_out, "")]
        out.append(("mu max", "largest tilt of the common tangent from the normal to the line of centres",
                    None, math.degrees(self.tilt), "deg"))
        if self.pressure_angle is not None:
            alpha = math.degrees(self.pressure_angle)
            tilt = math.degrees(self.tilt)
            out += [("alpha' min", "pressure angle to the line of centres, alpha - mu", None, alpha - tilt, "deg"),
                    ("alpha' max", "pressure angle to the line of centres, alpha + mu", None, alpha + tilt, "deg")]
        return out

    def to_json(self) -> dict[str, Any]:
        f = 1.0 if self.unit_e else 1000.0
        return {"unit": "E" if self.unit_e else "mm", "length_in": self.length_in * f,
                "length_out": self.length_out * f,
                "module": self.module * 1000 if self.module is not None else None,
                "teeth_in": self.teeth_in, "teeth_out": self.teeth_out,
                "tilt_max_deg": math.degrees(self.tilt),
                "pressure_angle_deg": math.degrees(self.pressure_angle) if self.pressure_angle is not None else None}


def _number(train: Train, expr: Any) -> float | None:
    if expr is None:
        return None
    bound: Expr = train.bind(expr)   # not None: expr is not
    return None if bound.free_symbols else float(bound)


def pitch_teeth(train: Train, result: NoncircularResult) -> tuple[PitchTeeth | None, list[Diagnostic]]:
    """The lengths, teeth and tilt of `result`'s closed pitch curves, and whether a given
    module fits them; None where the curves do not close (other checks say why)."""
    import numpy
    from gearlang.analysis.noncircular.centrodes import numpy_function
    c, integral = result.centrodes, result.integral
    if c is None or integral is None or not integral.rational or integral.ratio is None \
            or not integral.ratio.is_Rational \
            or not result.derivatives:
        return None, []
    p, q = int(abs(integral.ratio.p)), int(integral.ratio.q)
    v = numpy.linspace(0.0, 2 * numpy.pi, SAMPLES, endpoint=False)
    with numpy.errstate(all="ignore"):
        g = numpy.broadcast_to(numpy.asarray(numpy_function(result.g)(v), dtype=float), v.shape)
        rate = numpy.broadcast_to(numpy.asarray(numpy_function(result.derivatives[0])(v), dtype=float), v.shape)
        if result.kind is MeshKind.INTERNAL:
            below = bool(numpy.all(g < 1))
            r_in = c.center_distance * g / numpy.abs(1 - g)
            tan_mu = rate / (g * (1 - g)) if below else -rate / (g * (g - 1))
        else:
            r_in = c.center_distance * g / (1 + g)
            tan_mu = rate / (g * (1 + g))
    if not (numpy.all(numpy.isfinite(r_in)) and numpy.all(numpy.isfinite(tan_mu)) and numpy.all(r_in > 0)):
        return None, []
    length_in = float(numpy.mean(r_in * numpy.sqrt(1 + tan_mu ** 2)) * 2 * numpy.pi)
    length_out = length_in * q / p
    tilt = float(numpy.max(numpy.abs(numpy.arctan(tan_mu))))
    ga, gb = train.gears[result.a], train.gears[result.b]
    alpha = _number(train, ga.pressure_angle)
    module = _number(train, ga.module if ga.module is not None else gb.module)
    beta = _number(train, ga.helix_angle) or 0.0
    if c.unit_e or module is None or module <= 0:
        return PitchTeeth(length_in, length_out, c.unit_e, tilt, alpha), []
    pitch = math.pi * module / math.cos(beta)
    z_a, z_b = (_number(train, ga.teeth), _number(train, gb.teeth))
    given = (int(z_a) if z_a is not None and z_a.is_integer() else None,
             int(z_b) if z_b is not None and z_b.is_integer() else None)
    teeth = PitchTeeth(length_in, length_out, False, tilt, alpha, module, math.cos(beta),
                       length_in / pitch, length_out / pitch, given)
    return teeth, _fit(train, result, teeth, p, q)


def _fit(train: Train, result: NoncircularResult, t: PitchTeeth, p: int, q: int) -> list[Diagnostic]:
    """`noncircular-teeth-fit` where the module leaves a fraction of a pitch on a curve: given
    teeth fix the module (their ratio p/q is `transmission-teeth-mismatch`'s), else the
    nearest whole counts with z_i = z_o p/q whole (z_o a multiple of q) do."""
    assert t.module is not None and t.teeth_in is not None and t.teeth_out is not None
    given_in, given_out = t.given
    given = f"module {t.module * 1000:.6g} mm"
    counts: tuple[float, float]
    if given_in is not None:
        fits, length, z = t.teeth_in, t.length_in, given_in
        counts = (given_in, given_out if given_out is not None else given_in * q / p)
        what = f"`{result.a}` has {given_in} teeth, but its pitch curve holds {fits:.6g} pitches of {given}"
    elif given_out is not None:
        fits, length, z = t.teeth_out, t.length_out, given_out
        counts = (given_out * p / q, given_out)
        what = f"`{result.b}` has {given_out} teeth, but its pitch curve holds {fits:.6g} pitches of {given}"
    else:
        if abs(t.teeth_out - round(t.teeth_out)) <= FIT and abs(t.teeth_in - round(t.teeth_in)) <= FIT:
            return []
        z = max(q, q * round(t.teeth_out / q))
        fits, length, counts = t.teeth_out, t.length_out, (z * p // q, z)
        what = (f"the pitch curves of `{result.name}` hold {t.teeth_in:.6g} and {t.teeth_out:.6g} pitches "
                f"of {given}, not whole teeth")
    if abs(fits - z) <= FIT:
        return []
    module = length * t.cos_beta / (math.pi * z)
    suggested = f"{module * 1000:.{DIGITS}g}"
    scale = z / fits
    a, b = (f"{n:g}" for n in counts)
    ga, gb = train.gears[result.a], train.gears[result.b]
    span = ga.attribute_spans.get("module") or gb.attribute_spans.get("module") or result.mesh.span
    return [warning(
        "noncircular-teeth-fit", what, span, label=f"{abs(fits - z):.3g} of a pitch {'over' if fits > z else 'short'}",
        notes=(f"each pitch curve carries whole teeth at one circular pitch pi m_n/cos(beta) (seed §1.15): "
               f"L_i = {t.length_in * 1000:.6g} mm, L_o = {t.length_out * 1000:.6g} mm; {a} and {b} teeth "
               f"need module {suggested} mm, or a centre distance {scale:.{DIGITS}g} times as large "
               f"({result.centrodes.center_distance * scale * 1000:.{DIGITS}g} mm) at this module",),
        help=f"set `module {suggested}mm` for {a} and {b} teeth, or scale the centre distance by "
             f"{scale:.{DIGITS}g}")]
