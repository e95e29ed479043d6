"""Help lines whose example gives a parameter a value name the spec's own parameter (a help
review of session 15: `param Ns = 24` under a spec whose parameter is `Zp` declares a new
parameter nothing uses, and the error stays)."""

from __future__ import annotations

import pytest

from gearlang.analysis.api import analyze
from gearlang.frontend import compile_text

SPEC = """param Zp "pinion teeth"
train t {
    module 2mm
    ground frame
    carrier arm
    gear sun (teeth = 30)
    gear planet (teeth = Zp) x 3
    ring annulus (teeth = 30 + 2*Zp)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet (efficiency = 0.98)
    mesh planet -- annulus
    analyze { input sun output arm held annulus }
}
"""


def test_no_efficiency_names_the_free_tooth_count() -> None:
    (found,) = [d for d in analyze(SPEC).diagnostics if d.code == "no-efficiency"]
    assert "`param Zp = 30`" in (found.help or "")


def test_cad_symbolic_teeth_names_the_free_tooth_count() -> None:
    from gearlang.cad.layout.mapping import cad_diagnostics

    train = compile_text(SPEC, "t.gear").model.trains[0]
    helps = {d.help for d in cad_diagnostics(train) if d.code == "cad-symbolic-teeth"}
    assert helps == {"give the parameter a value, e.g. `param Zp = 24`"}
    fixed = SPEC.replace('param Zp "pinion teeth"', "param Zp = 24")
    assert not [d for d in cad_diagnostics(compile_text(fixed, "t.gear").model.trains[0])
                if d.code == "cad-symbolic-teeth"]
