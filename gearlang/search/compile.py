"""Compile once: the train closed symbolically with its searched parameters as symbols.

The analysis runs one time on the train as written (each `param X in ...` a free symbol):
its ratios, centre distances and teeth become closed forms in those symbols, and its
assembly conditions (coaxial, planet spacing Eq. 1.27-1.28, the two-ring condition,
clearance, harmonic teeth Eq. 1.33) exact sympy conditions. Each becomes a list of atoms,
`margin >= 0` (or `> 0`) or `value is an integer`, that kernels.py turns into numpy and
exact functions. Nothing of the kinematics is written again here: every closed form is
the analysis' own.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import field
from typing import TYPE_CHECKING, Any

import sympy

from gearlang.analysis import requirements as req
from gearlang.analysis.api import analyze_train, run_hooks
from gearlang.analysis.constraints.assembly import MODULE
from gearlang.diagnostics import Diagnostic, Label, error
from gearlang.exact import as_expr
from gearlang.limits import current
from gearlang.model import Measure, Requirement, Train
from gearlang.records import dataclass
from gearlang.search.kernels import is_rational
from gearlang.search.space import Space, axis

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


@dataclass(frozen=True)
class Atom:
    """One test on a candidate: `margin >= 0` (`> 0` when strict), or `value` is an integer,
    or a "boolean" condition no kernel can prune (sympy decides it on the survivors).
    `whole`: an integer polynomial of whole-valued axes, small enough that float64 computes
    it exactly, so its float test needs no slack."""

    kind: str                 # "margin", "integer" or "boolean"
    expr: Any                 # the margin, the value, or the sympy condition
    scale: Expr = sympy.Integer(1)
    strict: bool = False
    source: str = ""          # what it checks, for the report: "planet-spacing", "require ..."
    whole: bool = False

    @property
    def cost(self) -> int:
        return sympy.count_ops(self.expr) if isinstance(self.expr, sympy.Basic) else 10**6


@dataclass(frozen=True)
class Objective:
    """One objective's closed form (`None` when only a per-candidate analysis gives it)."""

    text: str
    sense: str
    expr: Expr | None
    measures: tuple[tuple[sympy.Symbol, Measure], ...]
    unit: str


@dataclass
class Problem:
    """Everything a worker needs: the space, the atoms and the objectives (all picklable)."""

    train: str
    space: Space
    atoms: list[Atom]
    objectives: list[Objective]
    keep: int
    open_requirements: list[str] = field(default_factory=list)
    unused: list[str] = field(default_factory=list)
    """Parameters given a domain that nothing in the train reads: not searched (a note)."""

    @property
    def symbols(self) -> list[sympy.Symbol]:
        return [a.symbol for a in self.space.axes]


class SearchError(Exception):
    """The search cannot start: the diagnostics say why."""

    def __init__(self, diagnostics: list[Diagnostic]):
        super().__init__("; ".join(d.message for d in diagnostics))
        self.diagnostics = diagnostics


def used_symbols(train: Train) -> set[sympy.Symbol]:
    """The parameter symbols the train's bodies, meshes, drives, requirements and objectives read."""
    found: set[sympy.Symbol] = set()

    def add(value: Any) -> None:
        if isinstance(value, sympy.Basic):
            found.update(train.bind(value).free_symbols)
        elif isinstance(value, Measure):
            for _, option in value.options:
                add(option)
        elif isinstance(value, tuple):
            for item in value:
                add(item)
    for gear in train.gears.values():
        for value in (gear.teeth, gear.module, gear.pressure_angle, gear.helix_angle,
                      gear.face_width, gear.profile_shift):
            add(value)
    for body in train.bodies.values():
        add(body.count)
    for joint in train.joints:
        add(joint.position)
    for mesh in train.meshes:
        add((mesh.backlash, mesh.center_distance, mesh.shaft_angle))
        if mesh.transmission is not None:
            add(mesh.transmission.expr)
    for requirement in train.requirements:
        add((requirement.left, requirement.right, requirement.tolerance))
    for block in train.analyses:   # a searched drive speed or torque (`drive a = w`)
        for drive in block.drives:
            add((drive.speed, drive.torque))
    if train.search is not None:
        for objective in train.search.objectives:
            add(objective.expr)
    return found


def compile_problem(train: Train, keep: int | None = None) -> Problem:
    """Analyse the train once, symbolically, and build its search problem."""
    used = used_symbols(train)
    searched = [p for p in train.params.values() if p.domain is not None and p.symbol in used]
    free = [p for p in train.params.values() if p.value is None and p.domain is None and p.symbol in used]
    if free:
        raise SearchError([error(
            "param-without-domain", f"`{p.name}` has no value and no domain to search", p.span,
            label="free, but not searched",
            help=f"give it values to try: `param {p.name} in 12..60`, or a value: `param {p.name} = 24`")
            for p in free])
    if not searched:
        span = train.search.span if train.search is not None else train.span
        raise SearchError([error(
            "nothing-to-search", f"train `{train.name}` has no parameter to search", span,
            label="every value here is fixed",
            help="give a parameter the train uses a domain: `param Ns in 12..60 \"sun teeth\"`")])
    space = Space(tuple(axis(p) for p in searched))
    limit = current().search_candidates
    if space.size > limit:
        sizes = " x ".join(f"{a.size} ({a.name})" for a in space.axes)
        raise SearchError([error(
            "search-too-large", f"the search has {space.size:,} candidates, over the limit of {limit:,}",
            space.axes[0].domain.span, label=f"{space.axes[0].size} values here",
            labels=tuple(Label(a.domain.span, f"{a.size} values") for a in space.axes[1:]),
            notes=(f"candidates: {sizes} = {space.size:,}",),
            help=f"narrow the domains, tie counts together (`ring r (teeth = Ns + 2*Np)`), or raise "
                 f"the limit: `--limit search_candidates={space.size}`")])
    analysis = analyze_train(train)
    run_hooks(train, analysis)
    atoms: list[Atom] = []
    atoms += _teeth_atoms(train, set(space_symbols(space)))
    for result in analysis.constraints:
        if result.code == "coaxial" and "Fergusson" in result.detail:
            continue  # a warning only: a profile shift closes the two-ring centre distances
        exact = result.exact
        if isinstance(exact, sympy.Basic) and exact.has(MODULE):
            exact = exact.xreplace({MODULE: sympy.Integer(1)})  # module units: it factors out
        if result.code == "planet-clearance":
            exact = _one_planet_clears(exact, space)
        atoms += condition_atoms(exact, result.code)
    open_requirements: list[str] = []
    for requirement in train.requirements:
        if requirement.kind != "compare":
            continue  # named checks: the constraint atoms above, and the final analysis
        made = _requirement_atoms(requirement, train, analysis)
        if made is None:
            open_requirements.append(req.requirement_text(requirement))
        else:
            atoms += made
    symbols = set(space_symbols(space))
    atoms = [a if not (isinstance(a.expr, sympy.Basic) and a.expr.free_symbols - symbols)
             else Atom("boolean", sympy.true, source=a.source) for a in atoms]
    atoms = [part for a in atoms for part in split_extremes(a)]
    atoms = [a for a in atoms if not always_holds(a, space)]
    atoms = [dataclasses.replace(a, whole=True) if a.kind == "margin" and exact_in_floats(a.expr, space)
             else a for a in atoms]
    atoms.sort(key=lambda a: (a.kind == "boolean", a.cost))
    objectives = [_objective(o, train, analysis) for o in (train.search.objectives if train.search else ())]
    keep = keep or (train.search.keep if train.search and train.search.keep else 20)
    unused = [p.name for p in train.params.values() if p.domain is not None and p.symbol not in used]
    return Problem(train.name, space, atoms, objectives, keep, open_requirements, unused)


def _one_planet_clears(condition: Any, space: Space) -> Any:
    """The tip clearance 2 a sin(pi/n) > 2 r_a (Eq. 1.27) holds for n >= 2 planets; one
    planet has no neighbour (the analysis does not ask it then). Where a searched count
    may be 1, the condition is `n = 1 or clearance`, which sympy decides on the survivors;
    elsewhere it stays a margin the kernels prune with."""
    if not isinstance(condition, sympy.Basic):
        return condition
    values = {a.symbol: ([a.value(i) for i in range(a.size)] if a.exact is None else list(a.exact))
              for a in space.axes}
    for sine in condition.atoms(sympy.sin):
        count = sympy.pi / sine.args[0]
        if count in values and any(v == 1 for v in values[count]):
            return sympy.Or(sympy.Eq(count, 1), condition)
    return condition


def split_extremes(atom: Atom) -> list[Atom]:
    """`r - k Max(u, v) >= 0` (k > 0) as `r - k u >= 0` and `r - k v >= 0`, and `r + k Min(u, v)`
    alike: the same test, in atoms without Max (the tip clearance `2 a sin(pi/n) - 2
    Max(r_a1, r_a2)`): a part that reads fewer parameters prunes at an earlier level, and
    every part is a plain margin for the kernels."""
    if atom.kind != "margin" or not isinstance(atom.expr, sympy.Add):
        return [atom]
    for term in atom.expr.args:
        coefficient, rest = term.as_coeff_Mul()
        if not coefficient.is_number or coefficient == 0:
            continue
        if (isinstance(rest, sympy.Max) and coefficient < 0) or (isinstance(rest, sympy.Min) and coefficient > 0):
            others = atom.expr - term
            return [part for u in rest.args
                    for part in split_extremes(dataclasses.replace(
                        atom, expr=others + coefficient * u, scale=atom.scale.xreplace({rest: u})))]
    return [atom]


def always_holds(atom: Atom, space: Space) -> bool:
    """Whether an atom holds on the whole box of the domains, decided exactly: an integer
    polynomial of whole-valued axes, or a linear margin whose least corner passes."""
    if atom.kind == "boolean" or not isinstance(atom.expr, sympy.Basic):
        return atom.kind == "boolean" and atom.expr is sympy.true
    bounds = {}
    for a in space.axes:
        values = [a.value(0), a.value(a.size - 1)] if a.exact is None else list(a.exact)
        bounds[a.symbol] = (min(values), max(values), all(v.denominator == 1 for v in values))
    symbols = [s for s in atom.expr.free_symbols if s in bounds]
    if len(symbols) != len(atom.expr.free_symbols):
        return False
    try:
        poly = sympy.Poly(atom.expr, *symbols) if symbols else None
    except sympy.PolynomialError:
        return False
    if poly is None:
        value = atom.expr
        if atom.kind == "integer":
            return bool(value.is_Integer)
        return bool(value > 0) if atom.strict else bool(value >= 0)
    if not all(c.is_Rational for c in poly.coeffs()):
        return False
    if atom.kind == "integer":
        return all(c.is_Integer for c in poly.coeffs()) and all(bounds[s][2] for s in symbols)
    if poly.total_degree() > 1:
        return False
    least = sympy.Rational(0)
    for monomial, coefficient in poly.terms():
        if not any(monomial):
            least += coefficient
            continue
        low, high, _ = bounds[symbols[monomial.index(1)]]
        least += min(coefficient * sympy.Rational(low.numerator, low.denominator),
                     coefficient * sympy.Rational(high.numerator, high.denominator))
    return bool(least > 0) if atom.strict else bool(least >= 0)


def exact_in_floats(expr: Any, space: Space) -> bool:
    """An integer polynomial of whole-valued axes whose terms stay below 2^50 on the box:
    float64 evaluates it exactly."""
    if not isinstance(expr, sympy.Basic):
        return False
    biggest = {}
    for a in space.axes:
        values = [a.value(0), a.value(a.size - 1)] if a.exact is None else list(a.exact)
        if not all(v.denominator == 1 for v in values):
            continue
        biggest[a.symbol] = max(abs(v) for v in values)
    symbols = list(expr.free_symbols)
    if not symbols or any(s not in biggest for s in symbols):
        return False
    try:
        poly = sympy.Poly(expr, *symbols)
    except sympy.PolynomialError:
        return False
    if not all(c.is_Integer for c in poly.coeffs()):
        return False
    total = sum(abs(int(c)) * math.prod(int(biggest[s]) ** e for s, e in zip(symbols, m))
                for m, c in poly.terms())
    return total < 2 ** 50


def space_symbols(space: Space) -> list[sympy.Symbol]:
    return [a.symbol for a in space.axes]


def _teeth_atoms(train: Train, symbols: set[sympy.Symbol]) -> list[Atom]:
    """Whole, positive tooth counts within the limit; whole planet counts within theirs."""
    atoms: list[Atom] = []
    for gear in train.gears.values():
        teeth = train.bind(gear.teeth)
        if teeth is None or not (teeth.free_symbols & symbols):
            continue
        label = f"teeth of `{gear.name}`"
        atoms += [Atom("integer", teeth, source=label),
                  Atom("margin", teeth - 1, abs(teeth) + 1, source=label),
                  Atom("margin", current().teeth - teeth, abs(teeth) + 1, source=label)]
    for body in train.bodies.values():
        count = train.bind(body.count)
        if count is None or not (count.free_symbols & symbols):
            continue
        label = f"copies of `{body.name}`"
        atoms += [Atom("integer", count, source=label),
                  Atom("margin", count - 1, abs(count) + 1, source=label),
                  Atom("margin", current().planets - count, abs(count) + 1, source=label)]
    return atoms


def condition_atoms(condition: Any, source: str) -> list[Atom]:
    """A constraint room condition (Eq, Contains(_, Integers), inequalities, And) as atoms."""
    if condition in (sympy.true, True):
        return []
    if condition in (sympy.false, False):
        return [Atom("margin", sympy.Integer(-1), strict=True, source=source)]
    if isinstance(condition, sympy.And):
        return [a for part in condition.args for a in condition_atoms(part, source)]
    if isinstance(condition, sympy.Contains) and condition.args[1] == sympy.Integers:
        return [Atom("integer", condition.args[0], source=source)]
    if isinstance(condition, sympy.core.relational.Relational):
        lhs, rhs = condition.lhs, condition.rhs
        scale = sympy.Abs(lhs) + sympy.Abs(rhs)
        op = condition.rel_op
        if op == "==":
            return [Atom("margin", -sympy.Abs(lhs - rhs), scale, source=source)]
        if op == "!=":
            return [Atom("margin", sympy.Abs(lhs - rhs), scale, True, source)]
        margin = lhs - rhs if op in (">", ">=") else rhs - lhs
        return [Atom("margin", margin, scale, op in (">", "<"), source)]
    return [Atom("boolean", condition, source=source)]


def _measure(side: Any, train: Train, analysis: Any) -> Expr:
    """A requirement side or an objective measure as the analysis' closed form."""
    if isinstance(side, Measure):
        reader = req.READERS[side.function]
        return as_expr(train.bind(as_expr(reader(side, train, analysis))))
    return as_expr(train.bind(as_expr(side)))


def _requirement_atoms(requirement: Requirement, train: Train, analysis: Any) -> list[Atom] | None:
    """`left OP right (+- tol)` as margins, with `_holds`' tolerance rules; None without a
    closed form (then only the final analysis decides it)."""
    try:
        left = _measure(requirement.left, train, analysis)
        right = _measure(requirement.right, train, analysis)
    except req.Unavailable:
        return None
    tol = sympy.Integer(0) if requirement.tolerance is None else train.bind(requirement.tolerance)
    if requirement.relative:
        tol = tol * sympy.Abs(right)
    diff = left - right
    scale = sympy.Abs(left) + sympy.Abs(right)
    op = requirement.op or "=="
    margins = {"==": (tol - sympy.Abs(diff), False), "!=": (sympy.Abs(diff) - tol, True),
               "<": (tol - diff, True), "<=": (tol - diff, False),
               ">": (diff + tol, True), ">=": (diff + tol, False)}
    margin, strict = margins[op]
    return [Atom("margin", margin, scale, strict, "require " + req.requirement_text(requirement))]


def _objective(objective: Any, train: Train, analysis: Any) -> Objective:
    try:
        values = {symbol: _measure(measure, train, analysis) for symbol, measure in objective.measures}
    except req.Unavailable:
        return Objective(objective.text, objective.sense, None, objective.measures, objective.unit)
    expr = train.bind(objective.expr.xreplace(values))
    return Objective(objective.text, objective.sense, expr, objective.measures, objective.unit)


__all__ = ["Atom", "Objective", "Problem", "SearchError", "compile_problem", "is_rational"]
