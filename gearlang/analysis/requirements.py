"""`require` statements: measure, compare, report (the spec's own acceptance tests).

A comparison reads a measure from the analysis (measures.py: g, i, mobility, contact ratio,
centre distance, speed, torque, power) or a plain expression, and compares it exactly with the
bound: `==`/`!=` within `+- tol` (`+- tol%` is tol/100 of |bound|), `<`/`<=` allowing `tol`
above, `>`/`>=` `tol` below. A named check reads the constraint room's results or the pair
geometry (`no_undercut`). Failures are `requirement-failed` errors (requirement_hints.py
names a ratio/reduction or sign slip); what cannot be decided (free params) is a
`requirement-undecided` warning; a missing analysis is `requirement-unavailable`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import field
from typing import TYPE_CHECKING, Any

import sympy

from gearlang.analysis.measures import READERS, Unavailable, read_constraints, read_pairs
from gearlang.analysis.requirement_hints import failed_help, undecided_help
from gearlang.diagnostics import Diagnostic, Label, did_you_mean, error, warning
from gearlang.model import CHECK_NAMES, MEASURE_NAMES, Measure, Requirement, Train
from gearlang.records import dataclass
from gearlang.source import Span
from gearlang.exact import as_expr

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr

CHECKS: dict[str, tuple[str, ...]] = {
    "planets_evenly_spaced": ("planet-spacing", "fergusson-assembly"),
    "planet_spacing": ("planet-spacing", "fergusson-assembly"),
    "coaxial": ("coaxial",),
    "planet_clearance": ("planet-clearance",),
    "fergusson_assembly": ("fergusson-assembly",),
    "harmonic_teeth": ("harmonic-teeth",),
    "assembles": ("coaxial", "planet-spacing", "fergusson-assembly", "planet-clearance", "harmonic-teeth"),
    "no_undercut": (),
}
MEASURES = MEASURE_NAMES
assert set(CHECKS) == set(CHECK_NAMES), "the model's vocabulary and the checks' meanings differ"


@dataclass(frozen=True)
class RequirementResult:
    """One `require` statement and how it fared."""

    text: str
    """The statement as written (without `require`)."""
    kind: str
    """"compare" or "check"."""
    measured: Any
    """The measured value (an exact sympy number or expression; a bool for checks)."""
    bound: Any
    """The right side (exact), None for checks."""
    op: str | None
    tolerance: Expr | None
    satisfied: bool | None
    """None when free params leave it open."""
    detail: str = ""
    span: Span | None = field(default=None, compare=False)
    unit: str = ""
    """The measure's SI unit ("m", "rad/s", "N*m", "W"; "" for a number): lengths are shown
    in mm (JSON too), speeds in rpm in the text reports."""
    instance: str = ""
    """The component instance a requirement written in a component is about (`front`)."""

    def to_json(self) -> dict[str, object]:
        scale = {"m": sympy.Integer(1000), "1/m": sympy.Rational(1, 1000)}.get(self.unit, 1)

        def fmt(x: Any) -> object:
            if x is None or isinstance(x, bool):
                return x
            x = as_expr(x) * scale
            return {"exact": str(x), "float": float(x) if x.is_number and x.is_real else None}
        data = {"requirement": self.text, "kind": self.kind, "measured": fmt(self.measured),
                "bound": fmt(self.bound), "op": self.op, "tolerance": fmt(self.tolerance),
                "satisfied": self.satisfied, "detail": self.detail}
        if self.unit:
            data["unit"] = {"m": "mm", "1/m": "/mm"}.get(self.unit, self.unit)
        if self.instance:
            data["instance"] = self.instance
        return data

    def shown(self, value: Any) -> Any:
        """`value` as the text reports show it: exact, in mm or rpm, with its unit."""
        if not self.unit or value is None or isinstance(value, bool):
            return value
        factor, unit = SHOWN[self.unit]
        x = as_expr(value) * factor
        # a rational of many digits (a pound-force's exact factor) reads as a float
        readable = x.is_Rational and abs(x.q) < 10 ** 6
        return f"{sympy.sstr(x) if readable else f'{float(x):.6g}' if x.is_number else sympy.sstr(x)} {unit}"


SHOWN: dict[str, tuple[Expr, str]] = {"m": (sympy.Integer(1000), "mm"), "rad/s": (30 / sympy.pi, "rpm"),
                                      "N*m": (sympy.Integer(1), "N*m"), "W": (sympy.Integer(1), "W"),
                                      "m/s": (sympy.Integer(1), "m/s"), "N": (sympy.Integer(1), "N"),
                                      "1/m": (sympy.Rational(1, 1000), "/mm")}
"""SI unit of a measure -> (factor, unit) the text reports show it in."""
UNIT_OF_MEASURE = {"center_distance": "m", "speed": "rad/s", "torque": "N*m", "power": "W"}


def _slides(train: Any, name: str) -> bool:
    """Whether member `name` is a rack's body (it slides: m/s, N)."""
    body = train.bodies.get(train.body_of(name)) if name in train.bodies or name in train.gears else None
    return body is not None and any(train.gears[g].kind.value == "rack" for g in body.gears)


def _unit(train: Any, measure: Measure) -> str:
    """The measure's SI unit; a rack's speed is m/s and its load N (it slides). A pinion
    and rack's ratio g = v/w is a length (m per rad) when the output slides, 1/m when the
    input does, and i = 1/g the other way round; any other ratio is a number ("")."""
    if measure.function in ("ratio", "g", "reduction", "i"):
        slides = [_slides(train, a) for a in measure.args[:2]]
        if len(slides) < 2 or slides[0] == slides[1]:
            return ""
        return "m" if slides[1] == (measure.function in ("ratio", "g")) else "1/m"
    unit = UNIT_OF_MEASURE[measure.function]
    name = measure.args[0] if measure.args else ""
    return {"rad/s": "m/s", "N*m": "N"}.get(unit, unit) if _slides(train, name) else unit


# ---------------------------------------------------------------- evaluation

def requirement_text(requirement: Requirement) -> str:
    """The requirement as reports and messages quote it: its own words, spaced once."""
    text = requirement.span.text.strip() if requirement.span is not None else ""
    if text.startswith("require"):
        text = text[len("require"):].strip()
    if text:   # one space between words: `gearlang fmt`'s alignment is layout, not the text shown
        return " ".join(text.split())
    if requirement.kind == "check":
        return f"{requirement.check}" + (f"({', '.join(requirement.check_args)})" if requirement.check_args else "")
    return f"{_side_text(requirement.left)} {requirement.op} {_side_text(requirement.right)}"


def _side_text(side: Any) -> str:
    if isinstance(side, Measure):
        return f"{side.function}({', '.join(side.args)})" if side.args else side.function
    return sympy.sstr(side)


def _value(side: Any, train: Train, analysis: Any) -> Expr:
    """A side of a comparison, exact, with the train's bound params substituted."""
    if isinstance(side, Measure):
        reader = READERS.get(side.function)
        if reader is None:
            raise KeyError(side.function)
        value = reader(side, train, analysis)
    else:
        value = side
    return as_expr(train.bind(as_expr(value)))


def _sign(value: Expr, scale: Expr) -> int | None:
    """The sign of a number from a 30-digit value when it is clearly away from zero
    (relative to `scale`); None for a near-tie or a symbolic value."""
    if not value.is_number:
        return None
    approx = value.evalf(30)
    if not approx.is_real:
        return None
    size = max(sympy.Float(1), abs(as_expr(scale).evalf(30))) if scale.is_number else sympy.Float(1)
    if abs(approx) > size * sympy.Float("1e-20"):
        return 1 if approx > 0 else -1
    return None


def _holds(left: Expr, op: str, right: Expr, tolerance: Expr | None) -> bool | None:
    """The comparison, exact: a clear 30-digit sign decides, exact algebra settles near-ties
    (sqrt, pi, ...), free symbols leave it None."""
    tol = sympy.Integer(0) if tolerance is None else as_expr(tolerance)
    diff = as_expr(left - right)
    tests: dict[str, Expr] = {"==": tol - sympy.Abs(diff), "!=": sympy.Abs(diff) - tol,
                              "<": tol - diff, "<=": tol - diff, ">": diff + tol, ">=": diff + tol}
    if op not in tests:
        return None
    scale = sympy.Abs(left) + sympy.Abs(right) if (left.is_number and right.is_number) else sympy.Integer(1)
    strict = op in ("!=", "<", ">")
    if op == "==" and tolerance is None:
        if _sign(diff, scale) is not None:
            return False
        zero = sympy.simplify(diff).is_zero if diff.count_ops() <= 200 else diff.is_zero
        return None if zero is None else bool(zero)
    margin = tests[op]
    sign = _sign(margin, scale)
    if sign is not None:
        return sign > 0
    if margin.count_ops() <= 200:
        margin = sympy.simplify(margin)
    decided = margin.is_positive if strict else margin.is_nonnegative
    return None if decided is None else bool(decided)


def _number(value: Expr) -> str:
    """Exact when short (a ratio), a float when the exact form is a long surd."""
    if value.is_Rational:
        text = sympy.sstr(value)
        return text if value.is_Integer else f"{text} (~{float(value):.6g})"
    if value.is_number:
        try:
            return f"{float(value):.6g}"
        except TypeError:
            return sympy.sstr(value)
    return sympy.sstr(value)


def _compare(requirement: Requirement, train: Train, analysis: Any) -> tuple[RequirementResult | None, list[Diagnostic]]:
    text = requirement_text(requirement)
    try:
        left = _value(requirement.left, train, analysis)
        right = _value(requirement.right, train, analysis)
    except KeyError as exc:
        name = str(exc.args[0])
        side = requirement.left if isinstance(requirement.left, Measure) and requirement.left.function == name \
            else requirement.right
        span = side.span if isinstance(side, Measure) else requirement.span
        return None, [error("unknown-measure", f"there is no measure `{name}`", span,
                            label="not a measure", help=did_you_mean(name, MEASURES)
                            or "measures: " + ", ".join(MEASURES))]
    except Unavailable as exc:
        make = error if exc.severity == "error" else warning
        result = RequirementResult(text, "compare", None, None, requirement.op, requirement.tolerance,
                                   None, str(exc), requirement.span)
        return result, [make("requirement-unavailable", f"cannot evaluate `{text}`: {exc}",
                             requirement.span, help=exc.help or "see the analysis notes for what is missing")]
    op = requirement.op or "=="
    tolerance = None if requirement.tolerance is None else train.bind(requirement.tolerance)
    share = tolerance
    if tolerance is not None and getattr(requirement, "relative", False):
        tolerance = as_expr(tolerance * sympy.Abs(right))   # `+- 0.5%`: of the required value
    satisfied = _holds(left, op, right, tolerance)
    bound = f"{op} {_number(right)}" + (f" +- {sympy.sstr(tolerance)}" if tolerance is not None else "")
    if share is not None and getattr(requirement, "relative", False):   # share: the tolerance as given
        bound += f" ({float(share * 100):g}%)"
    detail = f"measured {_number(left)}, required {bound}"
    unit = next((u for side in (requirement.left, requirement.right)
                 if isinstance(side, Measure) and side.function in (*UNIT_OF_MEASURE, "ratio", "g", "reduction", "i")
                 for u in [_unit(train, side)] if u), "")
    if unit and left.is_number and right.is_number:   # in mm or rpm, as the spec writes them
        factor, shown = SHOWN[unit]
        detail = (f"measured {float(left * factor):.6g} {shown}, required {op} {float(right * factor):.6g} {shown}"
                  + (f" +- {float(tolerance * factor):.6g} {shown}" if tolerance is not None else ""))
    result = RequirementResult(text, "compare", left, right, op, tolerance, satisfied, detail,
                               requirement.span, unit)
    if satisfied is False:
        hint = failed_help(text, requirement.left, left, right, op, tolerance, _holds)
        return result, [error("requirement-failed", f"requirement `{text}` does not hold",
                              requirement.span, label=f"measured {result.shown(left) if unit else _number(left)}",
                              notes=(detail,), help=hint)]
    if satisfied is None:
        free = sorted(str(s) for s in (as_expr(left) - as_expr(right)).free_symbols)
        return result, [warning("requirement-undecided",
                                f"requirement `{text}` cannot be decided"
                                + (f": it depends on {', '.join(f'`{f}`' for f in free)}" if free else ""),
                                requirement.span, notes=(detail,),
                                help=undecided_help(train, left, right, op, tolerance, _holds) if free
                                else "the comparison is too close to call exactly; loosen it with `+- tol`")]
    return result, []


def _teeth_span(train: Train, gear: str) -> Span:
    """Where the gear's teeth are written (its declaration without `teeth =`)."""
    declared = train.gears[gear]
    return declared.attribute_spans.get("teeth", declared.span)


def _first_per_span(labels: list[Label]) -> tuple[Label, ...]:
    """One label a place: a gear in two failed conditions is labelled once, where first met."""
    kept: dict[Span | None, Label] = {}
    for label in labels:
        kept.setdefault(label.span, label)
    return tuple(kept.values())


def _undercut(train: Train, analysis: Any, names: tuple[str, ...]) -> tuple[bool | None, str, list[Label]]:
    pairs = read_pairs(train, analysis)
    if not pairs:
        raise Unavailable("no pair geometry (gears need a module and tooth counts)")
    worst: list[str] = []
    undecided = False
    for pair in pairs:
        checked = (getattr(pair, "data", None) or {}).get("undercut_depth") or {}
        for gear, tooth in getattr(pair, "tooth", {}).items():
            if names and gear not in names:
                continue
            depth = checked.get(gear)   # the `undercut` check's own figure (a bevel's z_v)
            if depth is None:
                depth = getattr(tooth, "undercut_depth", None)
            if callable(depth):
                depth = depth()
            if depth is None:
                continue
            positive = as_expr(depth).is_positive
            if positive:
                worst.append(gear)
            elif positive is None:
                undecided = True
    named = [Label(_teeth_span(train, g), f"`{g}` is undercut")
             for g in dict.fromkeys(worst) if g in train.gears]
    if worst:
        return False, "undercut: " + ", ".join(f"`{g}`" for g in dict.fromkeys(worst)), named
    return (None if undecided else True), "no gear is undercut", named


def _check(requirement: Requirement, train: Train, analysis: Any) -> tuple[RequirementResult | None, list[Diagnostic]]:
    name = requirement.check or ""
    text = requirement_text(requirement)
    if name not in CHECKS:
        return None, [error("unknown-check", f"there is no check `{name}`", requirement.span,
                            label="not a known check",
                            help=did_you_mean(name, CHECKS) or "checks: " + ", ".join(CHECKS))]
    names = requirement.check_args
    named: list[Label]
    if name == "no_undercut":
        try:
            satisfied, detail, named = _undercut(train, analysis, names)
        except Unavailable as exc:
            return (RequirementResult(text, "check", None, None, None, None, None, str(exc), requirement.span),
                    [warning("requirement-unavailable", f"cannot evaluate `{text}`: {exc}", requirement.span,
                             help="give the gears a module (or diametral pitch) and a tooth system")])
    else:
        codes = CHECKS[name]
        scope = requirement.scope  # a check written in a component is about its instance
        found = [r for r in read_constraints(train, analysis) if r.code in codes
                 and (not names or set(names) & set(r.gears))
                 and (not scope or any(g.startswith(scope) for g in r.gears))]
        failed = [r for r in found if r.satisfied is False]
        open_ = [r for r in found if r.satisfied is None]
        satisfied = False if failed else (None if open_ else True)
        if not found:
            detail = "nothing to check: no " + " / ".join(codes) + " condition applies to this train"
        else:
            detail = "; ".join(f"{r.code}: {r.detail}" for r in (failed or open_ or found))
        # every place each failed condition points at, named where it is a gear's teeth
        named = [Label(s, f"`{g}`" if g in train.gears and s == _teeth_span(train, g) else "involved here")
                 for r in failed for g, s in zip(r.gears, r.spans)]
    result = RequirementResult(text, "check", satisfied, None, None, None, satisfied, detail,
                               requirement.span)
    if satisfied is False:
        return result, [error("requirement-failed", f"requirement `{text}` does not hold", requirement.span,
                              label="this check fails",
                              labels=_first_per_span(named),
                              notes=(detail,), help="see the diagnostics above for the fix")]
    if satisfied is None:
        return result, [warning("requirement-undecided", f"requirement `{text}` cannot be decided",
                                requirement.span, notes=(detail,),
                                help="give the parameters values, or a module and tooth system, "
                                     "so the condition can be decided")]
    return result, []


def _in_instance(requirement: Requirement, result: RequirementResult | None,
                 diagnostics: list[Diagnostic]) -> tuple[RequirementResult | None, list[Diagnostic]]:
    """A requirement written in a component names its instance (`bad`) and points at the
    `set` line that made it, as the front end's diagnostics inside components do."""
    instance = requirement.scope.rstrip(".")
    if not instance:
        return result, diagnostics
    if result is not None:
        result = dataclasses.replace(result, instance=instance,
                                     detail=f"in `{instance}`: {result.detail}")
    labels = tuple(Label(span, "in the component instance made here") for span in requirement.origin)
    out = []
    for d in diagnostics:
        message = d.message.replace(" does not hold", f" of `{instance}` does not hold", 1) \
            if " does not hold" in d.message else f"{d.message} (in `{instance}`)"
        out.append(dataclasses.replace(d, message=message, labels=d.labels + labels))
    return result, out


def evaluate(train: Train, analysis: Any = None) -> tuple[list[RequirementResult], list[Diagnostic]]:
    """Every `require` of the train, in source order."""
    results: list[RequirementResult] = []
    diagnostics: list[Diagnostic] = []
    for requirement in train.requirements:
        if requirement.kind == "check":
            result, diags = _check(requirement, train, analysis)
        else:
            result, diags = _compare(requirement, train, analysis)
        result, diags = _in_instance(requirement, result, diags)
        if result is not None:
            results.append(result)
        diagnostics.extend(diags)
    return results, diagnostics
