"""The help of a failed speed-ratio requirement, naming the likely slip: a speed ratio
g = w_out / w_in compared with a reduction i = w_in / w_out (Eq. 1.1: g = 1/i), or the
sign of the output's direction (an external mesh reverses it, an internal one keeps it);
and of an undecided one, a value of its one free whole-number parameter (a tooth or planet
count) that meets it, solved exactly and checked, when there is one."""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import sympy

from gearlang.limits import current
from gearlang.model import Measure, Train

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr

RATIOS = ("ratio", "g")
REDUCTIONS = ("reduction", "i")
GENERIC = "change the spec, or the bound if it was wrong"
Holds = Callable[[Expr, str, Expr, "Expr | None"], "bool | None"]


def failed_help(text: str, left: object, measured: Expr, required: Expr, op: str,
                tolerance: Expr | None, holds: Holds) -> str:
    """`reduction(a -> b) == 2` for `ratio(a -> b) == 2` when 1/g would pass, the other sign
    when -g (or -1/g) would pass; otherwise the generic help."""
    if not isinstance(left, Measure) or left.function not in RATIOS + REDUCTIONS \
            or not (measured.is_number and required.is_number) or measured == 0:
        return GENERIC
    call = text[:text.index("(")] if "(" in text else ""
    if call != left.function:
        return GENERIC
    if holds(1 / measured, op, required, tolerance):
        other = "reduction" if left.function in RATIOS else "ratio"
        meaning = ("the speed ratio w_out / w_in; the bound fits the reduction w_in / w_out"
                   if left.function in RATIOS else
                   "the reduction w_in / w_out; the bound fits the speed ratio w_out / w_in")
        return (f"`{left.function}` is {meaning} ({sympy.sstr(1 / measured)} here): "
                f"write `{other}{text[len(call):]}`")
    if holds(-1 / measured, op, required, tolerance):
        other = "reduction" if left.function in RATIOS else "ratio"
        return (f"the bound fits the {other} ({sympy.sstr(1 / measured)} here) with the other sign: "
                f"`{left.function}` is w_out / w_in for a ratio and w_in / w_out for a reduction, "
                "and each external mesh reverses the direction (Eq. 1.1)")
    if holds(-measured, op, required, tolerance):
        return (f"only the sign differs: the output turns the other way ({sympy.sstr(measured)}; "
                "each external mesh reverses the direction, an internal one keeps it, Eq. 1.1)")
    return GENERIC


MAX_DEGREE = 8
"""The highest degree of numerator or denominator solved for an undecided requirement."""
REACH = 6
"""How many whole numbers either side of each place the comparison changes are tried: a
planet of (ring - sun)/2 teeth makes every other sun count invalid."""


def _whole_uses(train: Train, symbol: sympy.Symbol) -> list[tuple[Expr, int]]:
    """The tooth and planet counts `symbol` enters, each with its most (0: no limit)."""
    uses = [(train.bind(g.teeth), current().teeth) for g in train.gears.values() if g.teeth is not None]
    uses += [(train.bind(b.count), 0) for b in train.bodies.values() if b.count is not None]
    return [(expr, most) for expr, most in uses
            if isinstance(expr, sympy.Basic) and symbol in expr.free_symbols]


def _valid(value: Expr, symbol: sympy.Symbol, uses: list[tuple[Expr, int]], domain: object) -> bool:
    """Whether `symbol = value` gives every count it enters a whole number >= 1 (teeth within
    the limit) and lies in the parameter's `in low..high` range, if it has one."""
    if not value.is_Integer or value < 1:
        return False
    low, high = getattr(domain, "low", None), getattr(domain, "high", None)
    if getattr(domain, "kind", "") == "range" and ((low is not None and value < low)
                                                    or (high is not None and value > high)):
        return False
    for expr, most in uses:
        count = expr.xreplace({symbol: value})
        if not (count.is_Integer and count >= 1 and (not most or count <= most)):
            return False
    return True


def _roots(expr: Expr, symbol: sympy.Symbol) -> tuple[list[Expr], list[Expr]] | None:
    """The positive real zeros and poles of `expr` (roots of its numerator and denominator),
    exact; None when it is not a rational function of `symbol` of low degree."""
    if sympy.count_ops(expr) > 200:
        return None
    out: tuple[list[Expr], list[Expr]] = ([], [])
    for part, roots in zip(sympy.together(expr).as_numer_denom(), out):
        if part.free_symbols - {symbol} or not part.is_polynomial(symbol):
            return None
        if symbol in part.free_symbols:
            try:
                poly = sympy.Poly(part, symbol)
                if poly.degree() > MAX_DEGREE:
                    return None
                roots += [r for r in sympy.real_roots(poly) if r > 0]
            except (sympy.PolynomialError, NotImplementedError, TypeError):   # a float coefficient, ...
                return None
    return out


def _candidates(diff: Expr, tolerance: Expr | None, symbol: sympy.Symbol, domain: object) -> list[Expr] | None:
    """Whole numbers to try, nearest the target (diff = 0) first, then near the other
    places the comparison can change (diff = +-tol, a pole), then inside each stretch
    between them and at the ends; None when nothing can be solved."""
    solved = _roots(diff, symbol)
    if solved is None:
        return None
    target, edges = solved[0], solved[0] + solved[1]
    for shift in (() if tolerance is None or tolerance.free_symbols else (tolerance, -tolerance)):
        more = _roots(diff - shift, symbol)
        if more is None:
            return None
        edges += more[0] + more[1]
    edges = sorted(set(edges), key=float)
    ends = [sympy.Integer(1)] + [sympy.Integer(x) for x in (getattr(domain, "low", None),
                                                            getattr(domain, "high", None)) if x is not None]
    points = (target + edges + [(a + b) / 2 for a, b in zip(edges, edges[1:])] + ends
              + ([edges[-1] + 2 * REACH] if edges else []))
    out: list[Expr] = []
    for point in points:
        base = sympy.floor(point)
        out += sorted((sympy.Integer(base + k) for k in range(-REACH, REACH + 2)),
                      key=lambda v: abs(float(v - point)))
    return list(dict.fromkeys(out))


def undecided_help(train: Train, measured: Expr, required: Expr, op: str,
                   tolerance: Expr | None, holds: Holds) -> str:
    """The help of a requirement its free parameters leave open: with one free tooth or
    planet count, a value of it that meets the requirement (solved exactly, then checked
    by `holds`), or the honest word that a value only decides it."""
    free = set((measured - required).free_symbols)
    if tolerance is not None:
        free |= tolerance.free_symbols
    params = {p.symbol: p for p in train.params.values() if p.value is None}
    names = sorted(free, key=str)
    if len(names) != 1 or names[0] not in params:
        return "give " + ", ".join(f"`{s}`" for s in names) + " values to decide it"
    symbol = names[0]
    param = params[symbol]
    uses = _whole_uses(train, symbol)
    found = _candidates(measured - required, tolerance, symbol, param.domain) if uses else None
    if found is None:
        return f"give `{param.name}` a value to decide it"
    name = param.name
    for value in found:
        if _valid(value, symbol, uses, param.domain):
            at = {symbol: value}
            if holds(measured.xreplace(at), op, required.xreplace(at),
                     None if tolerance is None else tolerance.xreplace(at)):
                return f"give `{name}` a value to decide it: `param {name} = {value}` meets it (solved exactly)"
    if op == "==" and tolerance is None:   # only the exact roots meet it, and none is valid
        roots = (_roots(measured - required, symbol) or ([], []))[0]
        solved = ", ".join(f"{name} = {sympy.sstr(r)}" for r in sorted(set(roots), key=float)) or "none"
        return (f"a value of `{name}` only decides it: no whole value that gives valid tooth counts "
                f"meets it (solved exactly: {solved}); change the spec or the bound")
    return (f"a value of `{name}` only decides it: no whole value that gives valid tooth counts "
            "was found to meet it; change the spec or the bound")
