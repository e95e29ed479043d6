"""Objective cases of gearlang/semantics/search.py (the `search { ... }` block) that
tests/test_search_diagnostics.py leaves out: math functions and bare measures inside an
objective (each measure one placeholder symbol), checks and unknown functions written as
objectives, members named where a number belongs, and `keep` given badly or twice. Each
objective is compared with the exact sympy expression written here, each error located at
its token."""

from __future__ import annotations

import pytest
import sympy

from gearlang.frontend import compile_text

SPEC = """
param Ns in 12..40
param Np = 24
train egt {
    module 1mm
    ground frame
    gear sun (teeth = Ns)
    carrier arm
    gear planet (teeth = Np) x 3
    ring annulus (teeth = Ns + 2*Np)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    search { ITEMS }
}
"""
LINE = 15   # the `search` line
NS = sympy.Symbol("Ns", positive=True)


def search(items: str):
    compilation = compile_text(SPEC.replace("ITEMS", items))
    assert not compilation.diagnostics.has_errors, [d.code for d in compilation.diagnostics]
    return compilation.model.trains[0].search


def test_a_math_function_of_a_measure_is_one_objective() -> None:
    found = search("minimize abs(ratio(sun -> arm, held = [annulus]) - 1/7)")
    ((symbol, measure),) = found.objectives[0].measures
    assert found.objectives[0].expr == sympy.Abs(symbol - sympy.Rational(1, 7))
    assert (measure.function, measure.args, measure.options) == ("ratio", ("sun", "arm"),
                                                                 (("held", ("annulus",)),))


def test_a_bare_measure_name_reads_the_measure() -> None:
    objective = search("minimize 1/mobility + Ns").objectives[0]
    ((symbol, measure),) = objective.measures
    assert measure.function == "mobility" and measure.args == ()
    assert objective.expr == NS + 1 / symbol and objective.unit == "count"


def test_each_objective_keeps_its_own_measures_and_unit() -> None:
    found = search("minimize teeth(annulus)\n    maximize center_distance(sun -- planet)")
    assert [(o.sense, o.unit, [m.function for _, m in o.measures]) for o in found.objectives] == \
        [("minimize", "count", ["teeth"]), ("maximize", "length", ["center_distance"])]


@pytest.mark.parametrize("items, code, token, message", [
    ("minimize no_undercut(sun)", "objective-not-a-number", "no_undercut(sun)", "is a check"),
    ("minimize foo(sun)", "unknown-function", "foo", "no function named `foo`"),
    ("minimize arm", "objective-not-a-number", "arm", "`arm` is a body, not a number"),
    # a gear has no members: it said "`sun.x` is a gear" with help `minimize teeth(sun.x)`
    ("minimize sun.x", "not-an-instance", "sun", "`sun` is a gear, it has no members"),
    ("keep nope\n    minimize Ns", "unknown-name", "nope", "no parameter named `nope`"),
    ("keep 2.5\n    minimize Ns", "bad-value", "2.5", "whole number of designs"),
    ("keep 0\n    minimize Ns", "bad-value", "0", "positive whole number of designs"),
])
def test_a_bad_item_is_one_located_error(items: str, code: str, token: str, message: str) -> None:
    text = SPEC.replace("ITEMS", items)
    errors = [d for d in compile_text(text).diagnostics if d.severity.value == "error"]
    column = text.splitlines()[LINE - 1].index(token) + 1
    assert [(d.code, d.span.line, d.span.column, d.span.text) for d in errors] == [(code, LINE, column, token)]
    assert message in errors[0].message and errors[0].help


@pytest.mark.parametrize("objective, fix", [("arm", "minimize speed(arm)"), ("sun", "minimize teeth(sun)")])
def test_the_help_of_a_member_objective_is_a_measure_that_compiles(objective: str, fix: str) -> None:
    (d,) = [d for d in compile_text(SPEC.replace("ITEMS", f"minimize {objective}")).diagnostics
            if d.severity.value == "error"]
    assert d.help == f"optimise a measure of it, e.g. `{fix}`"
    assert not [d for d in compile_text(SPEC.replace("ITEMS", fix)).diagnostics if d.severity.value == "error"]


def test_keep_twice_points_at_the_second() -> None:
    text = SPEC.replace("ITEMS", "keep 2\n    keep 3\n    minimize Ns")
    errors = [d for d in compile_text(text).diagnostics if d.severity.value == "error"]
    assert [(d.code, d.span.line, d.span.column, d.span.text) for d in errors] == \
        [("duplicate-setting", LINE + 1, 5, "keep 3")]
