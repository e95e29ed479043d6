"""gearlang/analysis/api.py's `analyze(..., train=NAME)`: one train of a file is analysed
with that train's diagnostics only, so an error in another train neither shows nor stops
it; the ratio is -20/40 by hand (Eq. 1.1, an external pair)."""

from __future__ import annotations

import sympy

from gearlang.analysis.api import analyze

SPEC = """
train good {
    module 2mm
    ground frame
    gear a (teeth = 20)
    gear b (teeth = 40)
    revolute a, b -> frame
    mesh a -- b
    analyze { input a  output b }
}
train bad {
    ground frame
    gear c (teeth = 0mm)
    revolute c -> frame
}
"""


def test_one_train_is_analysed_with_its_own_diagnostics() -> None:
    good = analyze(SPEC, train="good")
    assert not good.has_errors and [t.name for t in good.trains] == ["good"]
    assert good.ratio("a", "b").g == sympy.Rational(-1, 2)
    bad = analyze(SPEC, train="bad")
    assert bad.trains == []
    assert [(d.code, d.span.line) for d in bad.diagnostics if d.severity.value == "error"] == \
        [("unit-mismatch", 13)]
