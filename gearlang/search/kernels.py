"""Closed forms -> functions: vectorised numpy kernels for pruning, exact ones for deciding.

Every expression here was built by gearlang itself (the analysis' closed forms of the parse
tree), never read from text. `numpy_kernel` evaluates one over whole chunks of the domain
in float64; `exact_kernel` evaluates the same expression on one candidate with
`fractions.Fraction` (rational expressions) or sympy (anything with pi, sin, sqrt), so that
a float only ever *keeps* a candidate for the exact test, never decides one.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, Callable, Sequence

import numpy as np
import sympy
from sympy.core.function import AppliedUndef
from sympy.printing.pycode import PythonCodePrinter

SLACK = 1e-9
"""Relative widening of every float test: float64 error on these rational functions is
near 1e-15, so a candidate on the exact boundary is kept for the exact test, never lost."""


class _FractionPrinter(PythonCodePrinter):
    """Python source that computes with `Fraction` wherever sympy has a Rational."""

    def _print_Rational(self, expr: sympy.Rational) -> str:
        return f"Fraction({expr.p}, {expr.q})"

    def _print_Half(self, expr: sympy.Rational) -> str:
        return "Fraction(1, 2)"

    def _print_Integer(self, expr: sympy.Integer) -> str:
        return str(int(expr))

    def _print_Function(self, expr: sympy.Basic) -> str:
        if _is_gcd(expr):
            return "gcd(" + ", ".join(self._print(a) for a in expr.args) + ")"
        return super()._print_Function(expr)

    def _print_Pow(self, expr: sympy.Pow, rational: bool = False) -> str:
        base, exp = expr.args
        if exp.is_Integer:
            return f"({self._print(base)})**({int(exp)})"
        return super()._print_Pow(expr, rational)


def _is_gcd(node: sympy.Basic) -> bool:
    """The constraint room's unevaluated gcd of symbolic tooth counts (phasing.GCD)."""
    return isinstance(node, AppliedUndef) and node.func.__name__ == "gcd"


def np_gcd(*values: np.ndarray) -> np.ndarray:
    out = np.rint(values[0]).astype(np.int64)
    for v in values[1:]:
        out = np.gcd(out, np.rint(v).astype(np.int64))
    return out.astype(float)


def _fraction_gcd(*values: Fraction) -> Fraction:
    whole = [int(v) for v in values]
    if any(Fraction(w) != v for w, v in zip(whole, values)):
        raise ZeroDivisionError("gcd of a fraction")  # not a tooth count: the candidate fails
    return Fraction(math.gcd(*whole))


def evaluate_gcd(expr: sympy.Basic) -> sympy.Basic:
    """Unevaluated gcd(...) of numbers replaced by its value."""
    return expr.replace(_is_gcd, lambda node: sympy.gcd(*node.args) if all(a.is_Integer for a in node.args)
                        else node)


def is_rational(expr: sympy.Basic) -> bool:
    """A rational function of the symbols (with abs, max, min, gcd): exact in Fractions."""
    for node in sympy.preorder_traversal(expr):
        if isinstance(node, (sympy.Symbol, sympy.Rational, sympy.Add, sympy.Mul, sympy.Abs,
                             sympy.Max, sympy.Min)) or _is_gcd(node):
            continue
        if isinstance(node, sympy.Pow) and node.args[1].is_Integer:
            continue
        return False
    return True


def numpy_kernel(expr: sympy.Expr, symbols: Sequence[sympy.Symbol]) -> Callable[..., np.ndarray]:
    """expr(*arrays) in float64, over whole chunks."""
    function = sympy.lambdify(list(symbols), expr, modules=[{"gcd": np_gcd}, "numpy"], cse=True)

    def run(*arrays: np.ndarray) -> np.ndarray:
        out = np.asarray(function(*arrays), dtype=float)   # the sweep ignores float errors
        return fit(out, np.shape(arrays[0])) if arrays else out
    return run


def fit(value: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """`value` spread to `shape` (a constant part of a kernel is a scalar); as it is when it
    already has that shape (np.broadcast_to costs more than a small sweep's arithmetic)."""
    if isinstance(value, np.ndarray) and value.shape == shape:
        return value
    return np.broadcast_to(value, shape)


def numpy_pair_kernel(first: sympy.Expr, second: sympy.Expr,
                      symbols: Sequence[sympy.Symbol]) -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """(first, second)(*arrays) in float64 from one function, so that their common
    subexpressions (a margin and its scale share the ratio) are computed once."""
    function = sympy.lambdify(list(symbols), (first, second), modules=[{"gcd": np_gcd}, "numpy"], cse=True)
    shape_of = (lambda arrays: np.shape(arrays[0])) if symbols else (lambda arrays: ())

    def run(*arrays: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, b = function(*arrays)   # the sweep ignores float errors
        shape = shape_of(arrays)
        return fit(np.asarray(a, dtype=float), shape), fit(np.asarray(b, dtype=float), shape)
    return run


def exact_kernel(expr: sympy.Expr, symbols: Sequence[sympy.Symbol]) -> Callable[..., Any]:
    """expr(*values) exactly: a Fraction for rational expressions, else a sympy number."""
    if is_rational(expr):
        printer = _FractionPrinter({"fully_qualified_modules": False})
        function = sympy.lambdify(list(symbols), expr, printer=printer, modules=[
            {"Fraction": Fraction, "Abs": abs, "Max": max, "Min": min, "gcd": _fraction_gcd}])

        def run_fraction(*values: Any) -> Any:
            try:
                return Fraction(function(*[Fraction(v) for v in values]))
            except ZeroDivisionError:
                return None
        return run_fraction

    def run_sympy(*values: Any) -> Any:
        subs = {s: sympy.Rational(v.numerator, v.denominator) if isinstance(v, Fraction) else sympy.Integer(v)
                for s, v in zip(symbols, values)}
        value = evaluate_gcd(expr.xreplace(subs))
        return None if value.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo) else value
    return run_sympy


def margin_sign_kernel(expr: sympy.Expr, symbols: Sequence[sympy.Symbol]) -> Callable[..., int | None]:
    """The exact sign of a margin on one candidate. Rational margins: Fractions. Others (pi,
    sin, sqrt): a 60-digit mpmath value decides when it is clearly away from zero (as the
    requirements' own 30-digit rule does), sympy settles a near-tie."""
    exact = exact_kernel(expr, symbols)
    if is_rational(expr):
        return lambda *values: sign(exact(*values))
    import mpmath

    function = sympy.lambdify(list(symbols), expr, modules=[{"gcd": _fraction_gcd}, "mpmath"])

    def run(*values: Fraction) -> int | None:
        with mpmath.workdps(60):
            try:
                approx = function(*[mpmath.mpf(v.numerator) / v.denominator for v in values])
            except (ZeroDivisionError, ValueError, TypeError):
                approx = None
            if isinstance(approx, mpmath.mpf) and abs(approx) > mpmath.mpf(10) ** -40:
                return 1 if approx > 0 else -1
        return sign(exact(*values))
    return run


def sign(value: Any) -> int | None:
    """The exact sign of a Fraction or a sympy number; None if it cannot be decided."""
    if value is None:
        return None
    if isinstance(value, (Fraction, int)):
        return (value > 0) - (value < 0)
    value = sympy.nsimplify(value) if value.is_Float else value
    approx = value.evalf(40)
    if not approx.is_real:
        return None
    if abs(approx) > sympy.Float("1e-30"):
        return 1 if approx > 0 else -1
    zero = sympy.simplify(value).is_zero
    return 0 if zero else None


UNRANKED = Fraction(10) ** 60
"""The sort key of an objective with no real finite value (1/0, the root of a negative):
after every design that has one."""


def as_fraction(value: Any) -> Fraction:
    """An exact Fraction of an objective value; an irrational one rounded at 50 digits (a
    sort key only: the reported value is the analysis' own)."""
    if isinstance(value, Fraction):
        return value
    if isinstance(value, int):
        return Fraction(value)
    if value.is_Rational:
        return Fraction(int(value.p), int(value.q))
    return Fraction(str(sympy.Float(value.evalf(50), 50)))


def ranked(value: Any) -> bool:
    """Whether an objective value is a real, finite number that can rank a design."""
    if isinstance(value, (Fraction, int)):
        return True
    if not isinstance(value, sympy.Basic) or not value.is_number:
        return False
    if value.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
        return False
    return value.is_real is not False and value.is_finite is not False and \
        abs(sympy.im(value.evalf(30))) < 1e-25
