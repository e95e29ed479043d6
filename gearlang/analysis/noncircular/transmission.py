"""Noncircular pairs: the transmission function g (Eq. 1.1), its derivatives and the
time-based motion of Table 1.1, the rational-integral condition and v_o = integral g dv
(seed §1.15), Eq. 1.34's Fourier form.

Sign convention (stated once, printed in the report): the spec's g(v) is the *kinematic
velocity* |dv_o/dv_i| as the seed plots it (Fig. 1.30), positive for external and internal
pairs alike; the signed ratio of Eq. 1.1 and Eq. 1.5 is g_s = -g for an external mesh and
g_s = +g for an internal one. A g that is already negative on an external mesh is taken as
signed. `v_o(v) = f` (form "f") gives g = f'(v).

Centrodes and their checks are in `centrodes.py`, the chain rule through a compound
train (Eq. 1.14-1.16) in `compound.py` (and, for the kinematics' ratios, in
kinematics/angles.py).
"""

from __future__ import annotations

import functools
from dataclasses import field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import mpmath
import sympy

if TYPE_CHECKING:   # numpy is imported where it is used: it is off the check path
    import numpy

from gearlang.analysis.noncircular.centrodes import numpy_function
from gearlang.diagnostics import Diagnostic, Severity, error, warning
from gearlang.model import Mesh, MeshKind, Train
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
V = sympy.Symbol("v", real=True)
INTEGRATE_SECONDS = 5.0
ANTIDERIVATIVE_SECONDS = 2.0
QUAD_DIGITS = 30
RATIONAL_TOLERANCE = 1e-20   # |I/2pi - p/q| accepted as rational by the numeric route
MAX_DENOMINATOR = 1000
DERIVATIVE_NAMES = ("acceleration", "jerk", "snap", "crackle")


@dataclass(frozen=True, slots=True)
class IntegralCheck:
    """integral_0^2pi g dv = 2 pi p/q (seed §1.15): exact by sympy, else mpmath.quad."""

    ratio: Expr | None       # p/q exactly, or an exact irrational, or None when unknown
    value: float             # the integral itself (radians)
    method: str              # "exact" or "numeric"
    rational: bool | None    # None: not decided (numeric and no small p/q within tolerance)
    tolerance: float | None  # the numeric route's acceptance bound on |I/2pi - p/q|

    def to_json(self) -> dict[str, Any]:
        exact = sympy.sstr(self.ratio) if (self.ratio is not None and self.rational) else None
        known = self.value == self.value  # NaN when params without values keep it symbolic
        # `exact` and `float` are both the integral over 2 pi (p/q); the integral itself
        # is `integral_float`
        return {"exact": exact, "float": self.value / float(2 * mpmath.pi) if known else None,
                "integral_float": self.value if known else None,
                "method": self.method, "rational": self.rational,
                "status": "rational" if self.rational else ("irrational" if self.rational is False
                                                             else "unknown"),
                "tolerance": self.tolerance}


@dataclass
class NoncircularResult:
    """One noncircular mesh: g, its derivatives, the integral condition, centrodes."""

    mesh: Mesh
    a: str
    b: str
    kind: MeshKind
    g: Expr                                  # kinematic velocity in V (positive convention)
    signed_g: Expr                           # Eq. 1.1 sign: negative for external
    f: Expr | None                           # v_o = f(v) (signed), when integrable in closed form
    derivatives: list[Expr] = field(default_factory=list)   # g', g'', g''', g''''
    integral: IntegralCheck | None = None
    time_forms: dict[str, Expr] = field(default_factory=dict)
    center_distance: Expr | None = None
    centrodes: Any = None                    # noncircular_centrodes.Centrodes
    teeth: Any = None                        # noncircular.teeth.PitchTeeth: lengths, teeth, tilt
    compound: list[Any] = field(default_factory=list)  # CompoundTransmission through this mesh
    drive: dict[str, Any] = field(default_factory=dict)  # Table 1.1 at the drive's w_i, peaks
    notes: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.mesh.name

    @property
    def signed_derivatives(self) -> list[Expr]:
        """g_s', g_s'', ... with Eq. 1.1's sign (the negatives of `derivatives` for an
        external pair)."""
        sign = 1 if self.signed_g == self.g else -1
        return [sign * d for d in self.derivatives]

    def rows(self) -> list[tuple[str, str, Expr | None, float | None, str]]:
        """(symbol, description, exact or None, float, unit) for the report."""
        out: list[tuple[str, str, Expr | None, float | None, str]] = [
            ("g(v)", "kinematic velocity |dv_o/dv_i| (Eq. 1.1)", self.g, None, ""),
        ]
        if self.f is not None:
            out.append(("v_o(v)", "output angle (signed) f(v) = integral g_s dv", self.f, None, "rad"))
        for name, expr, primes in zip(DERIVATIVE_NAMES, self.derivatives, ("'", "''", "'''", "''''")):
            out.append((f"g{primes}(v)", f"kinematic {name}", expr, None, ""))
        if self.integral is not None:
            out.append(("I/2pi", "integral_0^2pi g dv / 2pi (must be rational, seed §1.15)",
                        self.integral.ratio if self.integral.rational else None,
                        self.integral.value / float(2 * mpmath.pi)
                        if self.integral.value == self.integral.value else None, ""))
        if self.center_distance is not None:
            out.append(("E", "centre distance", self.center_distance * 1000,
                        float(self.center_distance * 1000), "mm"))
        if self.centrodes is not None:
            out.extend(self.centrodes.rows())
        if self.teeth is not None:
            out.extend(self.teeth.rows())
        return out

    def to_json(self) -> dict[str, Any]:
        """The contract's `noncircular` block plus derivatives, time forms and centrodes."""
        out: dict[str, Any] = {
            "a": self.a, "b": self.b, "kind": self.kind.value,
            "g": sympy.sstr(self.g), "signed_g": sympy.sstr(self.signed_g),
            "f": sympy.sstr(self.f) if self.f is not None else None,
            "derivatives": {name: sympy.sstr(d) for name, d in zip(DERIVATIVE_NAMES, self.derivatives)},
            "integral_over_2pi": self.integral.to_json() if self.integral else None,
            "time_based": {k: sympy.sstr(v) for k, v in self.time_forms.items()},
            "center_distance": float(self.center_distance * 1000) if self.center_distance is not None else None,
            "notes": list(self.notes),
        }
        if self.centrodes is not None:
            out["centrodes"] = self.centrodes.to_json()
        out["pitch_curves"] = self.teeth.to_json() if self.teeth is not None else None
        out["compound"] = [c.to_json() for c in self.compound]
        if self.drive:
            out["drive"] = {k: (sympy.sstr(v) if isinstance(v, sympy.Basic) else v) for k, v in self.drive.items()}
        return out


# ------------------------------------------------------------------ the transmission

def transmission_g(mesh: Mesh) -> Expr:
    """g(v) in the module's V symbol: form "g" as given, form "f" differentiated (g = f')."""
    t = mesh.transmission
    assert t is not None, mesh.name   # asked only of a mesh with a transmission function
    expr = t.expr.subs(t.variable, V)
    return sympy.diff(expr, V) if t.form == "f" else expr


def signed(g: Expr, kind: MeshKind) -> Expr:
    """Eq. 1.1 sign from the mesh kind; an already-negative g on an external mesh is kept."""
    if kind is MeshKind.INTERNAL:
        return g
    sample = _float_at(g, 0.1234)
    return g if sample is not None and sample < 0 else -g


def _float_at(expr: Expr, value: float) -> float | None:
    try:
        return float(sympy.N(expr.subs(V, value), 20))
    except (TypeError, ValueError):
        return None


def derivatives(g: Expr, order: int = 4) -> list[Expr]:
    """g', g'', g''', g'''' (kinematic acceleration, jerk, snap, crackle; Table 1.1)."""
    out, current = [], g
    for _ in range(order):
        current = sympy.diff(current, V)
        rational = any(p.exp.is_negative for p in current.atoms(sympy.Pow))
        out.append(sympy.simplify(current) if rational and sympy.count_ops(current) < 80 else current)
    return out


@functools.lru_cache(maxsize=8)
def _time_based_forms(order: int) -> tuple[tuple[str, Expr], ...]:
    return tuple(_derive_time_based_forms(order).items())


def time_based_forms(order: int = 4) -> dict[str, Expr]:
    """Table 1.1 in generic symbols (derived once per order; see `_derive_time_based_forms`)."""
    return dict(_time_based_forms(order))


def _derive_time_based_forms(order: int = 4) -> dict[str, Expr]:
    """Table 1.1 derived afresh: d^k/dt^k of w_o = g(v_i(t)) w_i(t), in the symbols
    g, g1..g4 (derivatives of g in v), w_i, alpha_i, alpha_i_dot, alpha_i_ddot.

    The seed's snap row prints g'(alpha^2 + w alpha_dot); the derivation gives
    3 g' alpha^2 + 4 g' w alpha_dot (and its crackle row repeats g''' for g''''); use these."""
    t = sympy.Symbol("t")
    vi = sympy.Function("v_i")(t)
    gf = sympy.Function("g")
    expr = gf(vi) * sympy.diff(vi, t)
    names = ("velocity", "acceleration", "jerk", "snap", "crackle")
    rates = [sympy.Symbol("w_i"), sympy.Symbol("alpha_i"), sympy.Symbol("alpha_i_dot"),
             sympy.Symbol("alpha_i_ddot"), sympy.Symbol("alpha_i_dddot")]
    gs = [sympy.Symbol("g")] + [sympy.Symbol(f"g{k}") for k in range(1, 6)]
    out: dict[str, Expr] = {}
    for k in range(order + 1):
        current = _replace_g_derivatives(expr, gf, vi, gs)
        for level in range(5, 0, -1):
            current = current.subs(sympy.Derivative(vi, (t, level)), rates[level - 1])
        out[names[k]] = sympy.expand(current)
        expr = sympy.diff(expr, t)
    return out


def _replace_g_derivatives(expr: Expr, gf, vi, gs) -> Expr:
    replacements = {}
    for node in expr.atoms(sympy.Derivative, sympy.Subs):
        if isinstance(node, sympy.Derivative) and node.expr.func == gf:
            replacements[node] = gs[sum(c for _, c in node.variable_count)]
        elif isinstance(node, sympy.Subs) and isinstance(node.expr, sympy.Derivative) \
                and node.expr.expr.func == gf:
            replacements[node] = gs[sum(c for _, c in node.expr.variable_count)]
    expr = expr.xreplace(replacements)
    return expr.xreplace({gf(vi): gs[0]})


def time_based(g: Expr, w_i: Expr, alpha_i: Expr = sympy.Integer(0), order: int = 2) -> dict[str, Expr]:
    """The output's speed, acceleration, ... as functions of v for a given w_i and alpha_i
    (higher input rates zero): Table 1.1 with g and its derivatives substituted."""
    forms = time_based_forms(order)
    ders = [g] + derivatives(g, order)
    subs = {sympy.Symbol("g"): ders[0], sympy.Symbol("w_i"): w_i, sympy.Symbol("alpha_i"): alpha_i,
            sympy.Symbol("alpha_i_dot"): 0, sympy.Symbol("alpha_i_ddot"): 0, sympy.Symbol("alpha_i_dddot"): 0}
    for k in range(1, order + 1):
        subs[sympy.Symbol(f"g{k}")] = ders[k]
    return {name: sympy.simplify(expr.subs(subs)) for name, expr in forms.items()}


# ------------------------------------------------------------------ the integral condition

def _integrate_worker(g: Expr, upper: Expr, out: Any) -> None:  # pragma: no cover - in a child
    try:
        out.put(sympy.integrate(g, (V, 0, upper)))
    except Exception:  # noqa: BLE001 - any sympy failure means "no closed form"
        out.put(None)


def integrate_exact(g: Expr, seconds: float = INTEGRATE_SECONDS, upper: Expr = 2 * sympy.pi) -> Expr | None:
    """sympy.integrate from 0 to `upper` (one turn by default), in a child process killed
    after `seconds`: sympy can search for an antiderivative for minutes. multiprocessing is
    imported here: only a noncircular pair needs it, and it costs every `check` 5-10 ms."""
    import multiprocessing
    import queue as queue_mod

    try:
        ctx = multiprocessing.get_context("fork")
    except ValueError:  # pragma: no cover - no fork (Windows): integrate in-process
        try:
            return sympy.integrate(g, (V, 0, upper))
        except Exception:  # noqa: BLE001
            return None
    if multiprocessing.current_process().daemon:
        return None  # a daemon (a pool worker) may not fork: the numeric route decides
    out = ctx.Queue()
    child = ctx.Process(target=_integrate_worker, args=(g, upper, out), daemon=True)
    child.start()
    try:
        result = out.get(timeout=seconds)
    except queue_mod.Empty:
        result = None
    finally:  # also when the symbolic budget interrupts the wait (deadline.py)
        child.join(0.1)
        if child.is_alive():
            child.kill()
            child.join()
    if result is None or result.has(sympy.Integral):
        return None
    return result


def integral_check(g: Expr, seconds: float = INTEGRATE_SECONDS) -> IntegralCheck:
    """Decide whether integral_0^2pi g dv = 2 pi p/q: exactly where sympy can, else by
    mpmath.quad at 30 digits, accepting p/q (q <= 1000) within 1e-20."""
    exact = integrate_exact(g, seconds)
    if exact is not None:
        ratio = sympy.nsimplify(sympy.simplify(exact / (2 * sympy.pi)), rational=False) \
            if exact.has(sympy.Float) else sympy.simplify(exact / (2 * sympy.pi))
        value = float(sympy.N(exact, 20))
        if ratio.is_Rational:
            return IntegralCheck(ratio, value, "exact", True, None)
        if ratio.is_number and ratio.is_rational is False:
            return IntegralCheck(ratio, value, "exact", False, None)
        if ratio.is_number:
            return _numeric(g, value_hint=value)
    return _numeric(g)


def _numeric(g: Expr, value_hint: float | None = None) -> IntegralCheck:
    fn = sympy.lambdify(V, g, modules="mpmath")
    with mpmath.workdps(QUAD_DIGITS):
        value = mpmath.quad(fn, mpmath.linspace(0, 2 * mpmath.pi, 9))
        ratio = value / (2 * mpmath.pi)
        frac = Fraction(str(mpmath.nstr(ratio, QUAD_DIGITS))).limit_denominator(MAX_DENOMINATOR)
        close = abs(ratio - mpmath.mpf(frac.numerator) / frac.denominator) < RATIONAL_TOLERANCE
    flt = float(value)
    if close:
        return IntegralCheck(sympy.Rational(frac.numerator, frac.denominator), flt, "numeric", True,
                             RATIONAL_TOLERANCE)
    return IntegralCheck(None, flt, "numeric", None, RATIONAL_TOLERANCE)


# ------------------------------------------------------------------ entry point

def _minimum(g: sympy.Expr) -> float | None:
    """The least value of g over one turn, sampled (None when it cannot be evaluated)."""
    import numpy

    try:
        fn = numpy_function(g)
        samples = numpy.broadcast_to(numpy.asarray(fn(numpy.linspace(0.0, 2 * numpy.pi, 721)),
                                                   dtype=float), (721,))
    except (TypeError, ValueError, KeyError, ZeroDivisionError, OverflowError):
        return None
    finite = samples[numpy.isfinite(samples)]
    return float(finite.min()) if finite.size else None


def analyze_noncircular(train: Train, analysis: Any) -> tuple[list[NoncircularResult], list[Diagnostic]]:
    """Every mesh with a transmission function: g and derivatives, the integral condition,
    the centrodes at the centre distance, and the compound G(v) when an analyze block asks."""
    from gearlang.analysis.noncircular.centrodes import centrodes_of, check_centrodes
    from gearlang.analysis.noncircular.teeth import pitch_teeth
    from gearlang.analysis.geometry.pairs import bind_params, given_center_distance

    train = bind_params(train)
    results: list[NoncircularResult] = []
    diagnostics: list[Diagnostic] = []
    for mesh in train.meshes:
        if mesh.transmission is None:
            continue
        g = transmission_g(mesh)
        sg = signed(g, mesh.kind)
        if sg is g and mesh.kind is not MeshKind.INTERNAL:   # written signed (negative): g is |g|
            g = -g
        result = NoncircularResult(mesh, mesh.a, mesh.b, mesh.kind, g, sg, None)
        result.derivatives = derivatives(g)
        result.time_forms = time_based_forms(4)
        if mesh.transmission.form == "f":
            expr = mesh.transmission.expr.subs(mesh.transmission.variable, V)
            result.f = (expr - expr.subs(V, 0)) * (1 if sg == g else -1)
        else:
            antiderivative = integrate_exact(sg, ANTIDERIVATIVE_SECONDS, V) if sympy.count_ops(g) < 40 else None
            if antiderivative is not None:
                result.f = sympy.simplify(antiderivative) if sympy.count_ops(antiderivative) < 60 \
                    else antiderivative
        free = sorted(str(x) for x in g.free_symbols - {V})
        if free:
            # params without values: derivatives stay symbolic; the integral only if exact
            result.notes.append(f"g depends on {', '.join(free)} (no value): integral and centrodes "
                                "need numbers")
            exact = integrate_exact(g)
            if exact is not None:
                ratio = sympy.simplify(exact / (2 * sympy.pi))
                result.integral = IntegralCheck(ratio, float("nan"), "exact",
                                                True if ratio.is_rational else None, None)
            result.center_distance = given_center_distance(train, mesh)
            results.append(result)
            continue
        result.integral = integral_check(g)
        diagnostics.extend(_integral_diagnostics(result) or _teeth_agree(train, result))
        if not _periodic(g):
            diagnostics.append(warning(
                "transmission-not-periodic",
                f"g(v) of `{mesh.name}` does not repeat after one turn of the input",
                mesh.transmission.span, label="g(v + 2 pi) != g(v)",
                help="use a g built from cos(k v) and sin(k v) with whole k (Eq. 1.34)"))
        _drive(train, analysis, result)
        result.center_distance = given_center_distance(train, mesh)
        try:
            result.centrodes = centrodes_of(result)
        except (KeyError, ZeroDivisionError, ValueError, TypeError, OverflowError):
            # the pitch radii E g/(1 + g) have no finite samples: g is -1 (or 1 inside a
            # ring) somewhere, so the centrode runs off through an axis
            low = _minimum(g)
            diagnostics.append(error(
                "centrode-crosses-axis",
                f"the centrodes of `{mesh.name}` have no finite pitch radius",
                mesh.transmission.span,
                label=f"g(v) reaches {low:.4g}" if low is not None else "g(v) is singular",
                notes=("the pitch point u_pi = E g_s/(g_s - 1) (Eq. 1.5) runs off to infinity",),
                help="keep g(v) positive everywhere"))
            results.append(result)
            continue
        found = check_centrodes(result, {n: g.kind for n, g in train.gears.items()})
        if not any(d.severity is Severity.ERROR for d in found):
            result.teeth, fit = pitch_teeth(train, result)
            found += fit
        diagnostics.extend(found)
        results.append(result)
    if results:
        from gearlang.analysis.noncircular.compound import compound_notes
        compound_notes(train, results)
    return results, diagnostics


def _drive(train: Train, analysis: Any, result: NoncircularResult) -> None:
    """Table 1.1 at the input's drive speed (alpha_i = 0): the output's speed and
    acceleration over v, and their peaks over one turn."""
    import numpy
    body = train.body_of(result.a)
    w_i = None
    for motion in getattr(analysis, "motions", None) or []:
        if motion.body == body and motion.speed is not None:
            w_i = motion.speed
    if w_i is None:
        for block in train.analyses:
            for drive in block.drives:
                if drive.speed is not None and train.body_of(drive.body) == body:
                    w_i = drive.speed
    if w_i is None or not getattr(w_i, "is_number", False):
        return
    forms = time_based(result.signed_g, w_i, sympy.Integer(0), order=2)
    samples = numpy.linspace(0.0, 2 * numpy.pi, 721)
    peaks = {}
    for name, expr in forms.items():
        values = numpy_function(expr)(samples)
        values = numpy.broadcast_to(numpy.asarray(values, dtype=float), samples.shape)
        peaks[f"max_abs_{name}"] = float(numpy.abs(values).max())
    result.drive = {"w_i": float(w_i), "alpha_i": 0.0, **forms, **peaks}


def _periodic(g: Expr) -> bool:
    difference = g.subs(V, V + 2 * sympy.pi) - g
    try:
        if sympy.simplify(difference) == 0:
            return True
    except Exception:  # noqa: BLE001
        pass
    samples = [_float_at(difference, x) for x in (0.3, 1.1, 2.9, 4.4)]
    return all(s is not None and abs(s) < 1e-12 for s in samples)


def _integral_diagnostics(result: NoncircularResult) -> list[Diagnostic]:
    check = result.integral
    assert check is not None and result.mesh.transmission is not None   # both set by the caller
    span = result.mesh.transmission.span
    if check.rational is False:
        return [error("transmission-integral-irrational",
                      f"one turn of the input turns the output of `{result.name}` by an irrational "
                      f"number of turns ({check.value / float(2 * mpmath.pi):.6g})",
                      span, label="integral_0^2pi g dv is not 2 pi p/q",
                      notes=(f"integral / 2 pi = {sympy.sstr(check.ratio)} exactly",),
                      help="scale g so that its mean over a turn is a ratio of whole numbers p/q")]
    if check.rational is None:
        return [warning("transmission-integral-unknown",
                        f"could not show that the integral of g(v) of `{result.name}` over a turn is "
                        f"2 pi p/q",
                        span, label=f"integral / 2 pi = {check.value / float(2 * mpmath.pi):.12g}",
                        notes=(f"no p/q with q <= {MAX_DENOMINATOR} within {RATIONAL_TOLERANCE:g}",),
                        help="make the mean of g over a turn a simple fraction")]
    return []


def _teeth_agree(train: Train, result: NoncircularResult) -> list[Diagnostic]:
    """Teeth on both gears fix the turns of the output per turn of the input at z_a/z_b (the
    pitch curves' lengths, one circular pitch a tooth); g's mean over a turn must be that."""
    za, zb = (train.gears[n].teeth for n in (result.a, result.b))
    check = result.integral
    assert check is not None and result.mesh.transmission is not None   # both set by the caller
    if za is None or zb is None or not (za.is_Integer and zb.is_Integer) or not check.rational:
        return []
    assert check.ratio is not None   # a rational integral has its p/q
    want = sympy.Rational(za, zb)
    if abs(check.ratio) == want:
        return []
    return [error("transmission-teeth-mismatch",
                  f"g(v) of `{result.name}` turns `{result.b}` {sympy.sstr(abs(check.ratio))} times a turn of "
                  f"`{result.a}`, but their teeth ({za} and {zb}) make it {sympy.sstr(want)}",
                  result.mesh.transmission.span, label=f"mean of g over a turn: {sympy.sstr(abs(check.ratio))}",
                  notes=("a noncircular pair's pitch curves carry the teeth at one circular pitch, so one "
                         "turn of the input turns the output z_a/z_b times (seed §1.15)",),
                  help=f"scale g so that its mean over a turn is {sympy.sstr(want)}, or drop `teeth` from "
                       "both gears (a noncircular gear may omit them)")]
