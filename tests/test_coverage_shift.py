"""Branches of analysis/constraints/shift.py the suite left uncovered (docs/reliability.md,
coverage): the shift sum for a centre distance and the distance for a shift sum (Eq. 1.27,
ISO 21771), against the involute function written here and a bisection written here."""

from __future__ import annotations

import math

import pytest
import sympy

from gearlang.analysis.constraints.shift import operating_distance, required_shift, transverse_angle

ALPHA = math.radians(20)


def inv(a: float) -> float:
    return math.tan(a) - a


def inverse_inv(target: float) -> float:
    """The pressure angle whose involute is `target`, by bisection on (0, pi/2)."""
    low, high = 1e-9, math.pi / 2 - 1e-9
    for _ in range(200):
        mid = (low + high) / 2
        low, high = (mid, high) if inv(mid) < target else (low, mid)
    return (low + high) / 2


def test_required_shift_for_a_wider_centre_distance() -> None:
    """20/40 teeth, 20 deg: a = 30 m opened to E = 31 m needs cos a_w = (30/31) cos 20 deg and
    x1 + x2 = 60 (inv a_w - inv 20 deg) / (2 tan 20 deg)."""
    alpha = sympy.pi / 9
    got = required_shift(sympy.Rational(30, 31), sympy.Integer(60), alpha, alpha)
    a_w = math.acos(30 / 31 * math.cos(ALPHA))
    assert got == pytest.approx(60 * (inv(a_w) - inv(ALPHA)) / (2 * math.tan(ALPHA)), rel=1e-12)
    assert math.degrees(a_w) == pytest.approx(24.580, abs=1e-3)   # by hand: acos(0.909372)
    assert got == pytest.approx(1.1134, abs=1e-4)


def test_required_shift_open_or_unreachable() -> None:
    """Free params leave it open; a centre distance no working angle reaches (cos > 1) has none."""
    n = sympy.Symbol("N")
    alpha = sympy.pi / 9
    assert required_shift(sympy.Rational(30, 31), n, alpha, alpha) is None
    assert required_shift(sympy.Integer(2), sympy.Integer(60), alpha, alpha) is None


def test_operating_distance_for_a_shift_sum() -> None:
    """x1 + x2 = 0.5 on 20/40 teeth, 20 deg, a = 30: inv a_w = inv 20 deg + 2 tan 20 deg * 0.5/60,
    E = a cos 20 deg / cos a_w; and the round trip gives the shift sum back."""
    alpha = sympy.pi / 9
    got = operating_distance(sympy.Integer(30), sympy.Rational(1, 2), sympy.Integer(60), alpha, alpha)
    a_w = inverse_inv(inv(ALPHA) + 2 * math.tan(ALPHA) * 0.5 / 60)
    assert got == pytest.approx(30 * math.cos(ALPHA) / math.cos(a_w), rel=1e-9)
    back = required_shift(sympy.Integer(30) / sympy.Float(got, 30), sympy.Integer(60), alpha, alpha)
    assert back == pytest.approx(0.5, rel=1e-8)


def test_operating_distance_open_or_without_zero_backlash() -> None:
    """A free tooth count leaves it open; a shift sum below -(z1 + z2) inv a / (2 tan a)
    = -60 * 0.014904 / 0.727940 = -1.2285 has no zero-backlash distance (None, not a number)."""
    alpha = sympy.pi / 9
    assert operating_distance(sympy.Integer(30), sympy.Integer(0), sympy.Symbol("N"), alpha, alpha) is None
    least = -60 * inv(ALPHA) / (2 * math.tan(ALPHA))
    assert least == pytest.approx(-1.2285, abs=1e-4)
    assert operating_distance(sympy.Integer(30), sympy.Float(least - 0.01), sympy.Integer(60),
                              alpha, alpha) is None
    assert operating_distance(sympy.Integer(30), sympy.Float(least + 0.01), sympy.Integer(60),
                              alpha, alpha) is not None


def test_transverse_angle_of_a_helix() -> None:
    """tan a_t = tan a_n / cos beta: 20 deg normal at a 30 deg helix is 22.796 deg transverse."""
    got = transverse_angle(sympy.pi / 9, sympy.pi / 6)
    assert float(got) == pytest.approx(math.atan(math.tan(ALPHA) / math.cos(math.pi / 6)), rel=1e-12)
    assert math.degrees(float(got)) == pytest.approx(22.796, abs=1e-3)
    assert transverse_angle(sympy.pi / 9, sympy.Integer(0)) == sympy.pi / 9
