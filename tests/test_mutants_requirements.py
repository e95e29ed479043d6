"""Tests that kill surviving mutants of analysis/requirements.py (docs/reliability.md,
mutation testing), against tolerances worked by hand."""

from __future__ import annotations

import sympy

from gearlang.analysis.api import analyze


def test_a_relative_tolerance_is_a_share_of_the_required_value() -> None:
    """docs/language.md's `require ratio(a -> b) == -0.5 +- 0.2%` on a (20) -- b (40): g =
    -20/40 = -1/2, and 0.2 % of |-1/2| is 1/1000, so the detail states the absolute bound
    and the spec's own 0.2 %."""
    result = analyze("""
train t {
    module 2mm
    ground frame
    gear a (teeth = 20); gear b (teeth = 40)
    revolute a, b -> frame
    mesh a -- b
    require ratio(a -> b) == -0.5 +- 0.2%
}
""")
    (requirement,) = result.trains[0].requirements
    assert requirement.satisfied is True
    assert requirement.measured == sympy.Rational(-1, 2)
    assert requirement.tolerance == sympy.Rational(1, 1000)
    assert requirement.detail.endswith("+- 1/1000 (0.2%)"), requirement.detail
