"""Exact tests in Python integers: the float kernels' survivors decided without Fractions.

Tooth counts are whole, and most atoms are integer polynomials (with gcd) or quotients of
them: `value is an integer` is then `numerator % denominator == 0`, a margin's sign is
the sign of numerator times denominator, a tolerance `tol - |e|` is decided by one
cross-multiplication, and a margin with one square root (`sqrt(3)(N_s + N_p)/2 - ...`,
the planets' tip clearance for three planets) by comparing squares. Each is exact, as the
Fraction and sympy tests of kernels.py are; those remain for whatever does not fit.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, Callable, Sequence

import sympy
from sympy.printing.pycode import PythonCodePrinter

from gearlang.search.compile import Atom
from gearlang.search.kernels import exact_kernel, is_rational

Test = Callable[[tuple[int, ...]], bool]


def _is_gcd(node: sympy.Basic) -> bool:
    return isinstance(node, sympy.core.function.AppliedUndef) and node.func.__name__ == "gcd"


def _polynomial(expr: sympy.Basic) -> bool:
    """Integer coefficients, symbols, +, *, whole powers and gcd only: whole in, whole out."""
    for node in sympy.preorder_traversal(expr):
        if isinstance(node, (sympy.Symbol, sympy.Integer, sympy.Add, sympy.Mul)) or _is_gcd(node):
            continue
        if isinstance(node, sympy.Pow) and node.args[1].is_Integer and node.args[1] >= 0:
            continue
        return False
    return True


class _IntPrinter(PythonCodePrinter):
    def _print_Integer(self, expr: sympy.Integer) -> str:
        return str(int(expr))

    def _print_Function(self, expr: sympy.Basic) -> str:
        if _is_gcd(expr):
            return "gcd(" + ", ".join(self._print(a) for a in expr.args) + ")"
        return super()._print_Function(expr)


def _int_function(expr: sympy.Expr, symbols: Sequence[sympy.Symbol]) -> Callable[..., int] | None:
    if not _polynomial(expr):
        return None
    printer = _IntPrinter({"fully_qualified_modules": False})
    return sympy.lambdify(list(symbols), expr, printer=printer, modules=[{"gcd": math.gcd}])


def _quotient(expr: sympy.Expr, symbols: Sequence[sympy.Symbol]) -> tuple[Callable, Callable] | None:
    """(numerator, denominator) of a rational expression, each an integer function."""
    numerator, denominator = sympy.together(expr).as_numer_denom()
    top, bottom = _int_function(numerator, symbols), _int_function(denominator, symbols)
    return None if top is None or bottom is None else (top, bottom)


def _sign(value: int) -> int:
    return (value > 0) - (value < 0)


def _surd(expr: sympy.Expr) -> tuple[sympy.Expr, sympy.Expr, sympy.Rational] | None:
    """(a, b, q) with expr == a sqrt(q) + b, a and b rational, q a positive rational."""
    surds = {p for p in expr.atoms(sympy.Pow) if p.exp == sympy.Rational(1, 2) and p.base.is_Rational}
    if len(surds) != 1:
        return None
    surd = surds.pop()
    parts = sympy.collect(sympy.expand(expr), surd, evaluate=False)
    if set(parts) - {surd, sympy.S.One}:
        return None
    a, b = parts.get(surd, sympy.Integer(0)), parts.get(sympy.S.One, sympy.Integer(0))
    if a.has(surd) or b.has(surd) or not (is_rational(a) and is_rational(b)) or surd.base <= 0:
        return None
    return a, b, surd.base


def whole_test(atom: Atom, symbols: Sequence[sympy.Symbol]) -> Test | None:
    """The atom's exact test on whole values, in integers; None when it does not fit."""
    expr = atom.expr
    if atom.kind == "boolean" or not isinstance(expr, sympy.Basic):
        return None
    if atom.kind == "integer":
        quotient = _quotient(expr, symbols)
        if quotient is None:
            return None
        top, bottom = quotient

        def integer(values: tuple[int, ...]) -> bool:
            d = bottom(*values)
            return d != 0 and top(*values) % d == 0
        return integer
    decide = _margin_sign(expr, symbols)
    if decide is None:
        return None
    if atom.strict:
        return lambda values: decide(values) == 1
    return lambda values: decide(values) in (0, 1)


def _margin_sign(expr: sympy.Expr, symbols: Sequence[sympy.Symbol]) -> Callable[[tuple[int, ...]], int | None] | None:
    """The exact sign of a margin on whole values (None: a zero divisor, the test fails)."""
    if is_rational(expr) and not expr.has(sympy.Abs, sympy.Max, sympy.Min):
        quotient = _quotient(expr, symbols)
        if quotient is not None:
            top, bottom = quotient

            def rational(values: tuple[int, ...]) -> int | None:
                d = bottom(*values)
                return None if d == 0 else _sign(top(*values)) * _sign(d)
            return rational
    terms = sympy.Add.make_args(expr)
    absolute = [t for t in terms if isinstance(-t, sympy.Abs)]
    if len(absolute) == 1:     # tol - |e|: a requirement's tolerance
        tol = sympy.Add(*[t for t in terms if t is not absolute[0]])
        inner = (-absolute[0]).args[0]
        if not tol.has(sympy.Abs, sympy.Max, sympy.Min) and not inner.has(sympy.Abs, sympy.Max, sympy.Min):
            t, e = _quotient(tol, symbols), _quotient(inner, symbols)
            if t is not None and e is not None:
                (tn, td), (en, ed) = t, e

                def tolerance(values: tuple[int, ...]) -> int | None:
                    t_d, e_d = td(*values), ed(*values)
                    if t_d == 0 or e_d == 0:
                        return None
                    return _sign(tn(*values) * abs(e_d) - abs(en(*values)) * t_d) * _sign(t_d)
                return tolerance
    surd = _surd(expr)
    if surd is not None:
        a_expr, b_expr, q = surd
        a_int, b_int = _quotient(a_expr, symbols), _quotient(b_expr, symbols)
        if a_int is not None and b_int is not None:
            (an, ad), (bn, bd) = a_int, b_int

            def whole_root(values: tuple[int, ...]) -> int | None:
                a_d, b_d = ad(*values), bd(*values)
                if a_d == 0 or b_d == 0:
                    return None    # (an/ad) sqrt(q) + bn/bd, times ad bd:
                return surd_sign(an(*values) * b_d, bn(*values) * a_d, q) * _sign(a_d * b_d)
            return whole_root
        a_of, b_of = exact_kernel(a_expr, symbols), exact_kernel(b_expr, symbols)

        def root(values: tuple[int, ...]) -> int | None:
            a, b = a_of(*values), b_of(*values)
            if a is None or b is None:
                return None
            return surd_sign(a, b, q)
        return root
    return None


def surd_sign(a: Any, b: Any, q: sympy.Rational) -> int:
    """The sign of a sqrt(q) + b, exactly, for rational a and b and q > 0."""
    sa, sb = _sign(a), _sign(b)
    if sa == 0 or sb == 0 or sa == sb:
        return sa or sb
    square = a * a * q.p - b * b * q.q     # sign of a^2 q - b^2 (times q.q > 0)
    return sa * _sign(square)


def whole_value(expr: sympy.Expr, symbols: Sequence[sympy.Symbol]) -> Callable[[tuple[int, ...]], Any] | None:
    """An objective's exact value (a Fraction) on whole values, in integers; None when it
    does not fit (or on a zero divisor, where the Fraction kernel says None too)."""
    if not is_rational(expr) or expr.has(sympy.Abs, sympy.Max, sympy.Min):
        return None
    quotient = _quotient(expr, symbols)
    if quotient is None:
        return None
    top, bottom = quotient

    def value(values: tuple[int, ...]) -> Any:
        d = bottom(*values)
        return None if d == 0 else Fraction(top(*values), d)
    return value
