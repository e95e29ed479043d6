"""gearlang/exact.py: `as_expr` never parses text; `to_float` gives exactly the double that
sympy's own 40-digit evaluation gives (the oracle here), only faster."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import pytest
import sympy
from hypothesis import given, strategies as st

from gearlang.exact import as_expr, to_float, to_mpf

PI = sympy.pi


def test_as_expr_refuses_text() -> None:
    with pytest.raises(TypeError):
        as_expr("1/0")
    assert as_expr(Fraction(3, 4)) == sympy.Rational(3, 4)


def _oracle(value: sympy.Basic) -> float:
    return float(sympy.N(value, 40))


GEAR_FORMS = [
    sympy.Rational(20, 1000) * sympy.cos(PI / 9),
    500 * (-3 * sympy.sin(PI / 9) / 50 + sympy.sqrt(sympy.Rational(121, 250000) - sympy.cos(PI / 9) ** 2 / 2500)
           + sympy.sqrt(sympy.Rational(441, 250000) - sympy.cos(PI / 9) ** 2 / 625)) / (PI * sympy.cos(PI / 9)),
    sympy.atan(sympy.tan(PI / 9) / sympy.cos(PI / 12)),
    sympy.acos(sympy.Rational(19, 20)) * 180 / PI,
    sympy.Float("0.0184809652245205644732090016860545867486", 40) * sympy.cos(5 * PI / 36),
    sympy.Integer(10) ** 400 / sympy.Integer(10) ** 399,
    sympy.exp(sympy.Rational(1, 2)) - sympy.sqrt(3) / 7,
    sympy.Abs(-sympy.sin(PI / 7)) ** sympy.Rational(3, 2),
]


@pytest.mark.parametrize("value", GEAR_FORMS, ids=range(len(GEAR_FORMS)))
def test_gear_forms_round_as_sympy_does(value: sympy.Basic) -> None:
    assert to_float(value) == _oracle(value)


def test_a_sum_that_cancels_is_left_to_sympy() -> None:
    """sin^2 + cos^2 - 1 is zero: at 60 digits it would be noise of 1e-60; sympy's own
    answer (its adaptive evaluation) is what comes back, whatever it is."""
    zero = sympy.sin(PI / 9) ** 2 + sympy.cos(PI / 9) ** 2 - 1
    assert to_float(zero) == _oracle(zero)
    assert abs(to_float(zero)) < 1e-100


def test_a_negative_root_is_complex_as_in_sympy() -> None:
    with pytest.raises(TypeError):
        to_float(sympy.sqrt(sympy.cos(PI / 9) - 1))
    with pytest.raises(TypeError):
        float(sympy.N(sympy.sqrt(sympy.cos(PI / 9) - 1), 40))


def test_plain_numbers_and_digits() -> None:
    assert to_float(0.25) == 0.25 and to_float(3) == 3.0
    assert mpmath.nstr(to_mpf(PI / 9, 40), 35) == str(sympy.N(PI / 9, 35))


angles = st.fractions(min_value=Fraction(1, 90), max_value=Fraction(89, 180), max_denominator=360)
lengths = st.fractions(min_value=Fraction(1, 1000), max_value=Fraction(10), max_denominator=1000)


@given(angles, lengths, lengths)
def test_involute_figures_round_as_sympy_does(a: Fraction, r: Fraction, h: Fraction) -> None:
    """Base radius, tip length on the line of action and the involute function, at random
    angles (fractions of pi) and lengths: the same double as sympy's 40 digits."""
    alpha = sympy.Rational(a.numerator, a.denominator) * PI
    radius, height = sympy.Rational(r.numerator, r.denominator), sympy.Rational(h.numerator, h.denominator)
    base = radius * sympy.cos(alpha)
    for value in (base, sympy.sqrt((radius + height) ** 2 - base ** 2) - radius * sympy.sin(alpha),
                  sympy.tan(alpha) - alpha, (radius + height) / base):
        assert to_float(value) == _oracle(value)
