"""gearlang/analysis/kinematics/angles.py on its own: the angle symbols, the integral of
Eq. 1.14 (v_X(v) = integral_0^v w_X/w_in dv) for a constant rate, an elementary one and
one left unevaluated, and the composition of the stages' angles from the input's (Eq.
1.15-1.16), including the angles the input cannot fix. Expected values by hand (an
antiderivative) or by a numeric quadrature (mpmath) written here."""

from __future__ import annotations

import mpmath
import sympy

from gearlang.analysis.kinematics.angles import INPUT_ANGLE, angle_symbol, at_input_angle, integral

v = INPUT_ANGLE


def test_angle_symbols_are_relative_to_a_moving_carrier_only() -> None:
    assert angle_symbol("b", None, "frame").name == "v_b"
    assert angle_symbol("b", "frame", "frame").name == "v_b"
    assert angle_symbol("planet", "arm", "frame").name == "v_planet_rel_arm"


def test_a_constant_rate_integrates_exactly() -> None:
    assert integral(sympy.Rational(-1, 2)) == -v / 2


def test_an_elementary_rate_has_its_antiderivative() -> None:
    # integral_0^v (1/2 + cos s / 5) ds = v/2 + sin(v)/5
    found = integral(sympy.Rational(1, 2) + sympy.cos(v) / 5)
    assert sympy.simplify(found - (v / 2 + sympy.sin(v) / 5)) == 0


def test_a_long_rate_is_left_as_an_exact_integral() -> None:
    # over 80 operations sympy is not asked: the Integral stays, and equals the quadrature
    rate = sum(sympy.cos(k * v) / (k + 2) ** 2 for k in range(1, 25)) + 2
    assert sympy.count_ops(rate) >= 80
    found = integral(rate)
    assert isinstance(found, sympy.Integral)
    f = sympy.lambdify(v, rate, "mpmath")
    expected = mpmath.quad(f, [0, 1.3])
    value = float(found.subs(v, sympy.Float(1.3)).evalf(20))
    assert abs(value - float(expected)) <= 1e-12 * abs(float(expected))


def test_stage_angles_compose_from_the_input() -> None:
    # b turns at -1/2 of the input about the ground: v_b = -v/2, so g(v_b) = 2 + cos(v_b)
    # becomes 2 + cos(v/2); c is not fixed by the input (None): its angle keeps its symbol
    v_b, v_c = sympy.Symbol("v_b", real=True), sympy.Symbol("v_c", real=True)
    angles = {v_b: ("b", "frame"), v_c: ("c", "frame")}
    rates = {"b": sympy.Rational(-1, 2), "c": None}
    found = at_input_angle(2 + sympy.cos(v_b) + v_c, angles, "frame", "a", rates.get)
    assert sympy.simplify(found - (2 + sympy.cos(v / 2) + v_c)) == 0


def test_an_angle_that_depends_on_itself_is_left_alone() -> None:
    # w_b / w_in written in b's own angle: no order to compose it in, so v_b stays
    v_b = sympy.Symbol("v_b", real=True)
    angles = {v_b: ("b", "frame")}
    found = at_input_angle(sympy.cos(v_b), angles, "frame", "a", lambda body: 1 + v_b / 10)
    assert found == sympy.cos(v_b)


def test_an_angle_on_a_moving_carrier_is_the_difference_of_the_two() -> None:
    # b turns at 1/2 and its carrier `arm` at 1/3 of the input about the ground: b's angle
    # relative to the arm is v/2 - v/3 = v/6 (seed §1.15: g is read at the driver's angle
    # relative to the mesh's carrier), so g = 2 + cos(v_b_rel_arm) becomes 2 + cos(v/6)
    v_b = angle_symbol("b", "arm", "frame")
    angles = {v_b: ("b", "arm")}
    rates = {"b": sympy.Rational(1, 2), "arm": sympy.Rational(1, 3)}
    found = at_input_angle(2 + sympy.cos(v_b), angles, "frame", "a", rates.get)
    assert sympy.simplify(found - (2 + sympy.cos(v / 6))) == 0
