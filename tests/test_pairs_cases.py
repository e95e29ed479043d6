"""gearlang/analysis/geometry/pairs.py on a mesh written ring first (`mesh annulus --
pinion`): the pinion still comes first in the pair, the ratio is the internal pair's
z1/z2 (Eq. 1.17, same sense) and the centre distance m (z2 - z1)/2, by hand."""

from __future__ import annotations

import sympy

from gearlang.analysis.api import analyze

SPEC = """
train t {
    ground frame
    module 2mm
    gear p (teeth = 20)
    ring r (teeth = 60)
    revolute p -> frame at 40mm
    revolute r -> frame
    mesh r -- p
}
"""


def test_a_ring_written_first_is_still_the_second_gear() -> None:
    result = analyze(SPEC)
    assert not result.has_errors, [d.code for d in result.diagnostics]
    (pair,) = result.trains[0].pairs
    assert (pair.data["gear1"], pair.data["gear2"]) == ("p", "r")
    assert pair.data["ratio"] == sympy.Rational(20, 60)            # internal: same sense
    assert pair.center_distance == sympy.Rational(2, 1000) * (60 - 20) / 2   # 40 mm
