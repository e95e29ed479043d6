"""The Derivation machinery: steps, sections, and the printers' symbol names."""

from __future__ import annotations

import pytest
import sympy
from hypothesis import given, strategies as st

from gearlang.report.assemble import merge
from gearlang.report.derivation import Derivation, Prose, Relation, Section, Table
from gearlang.report.printing import latex_math, mathml_math, numeric, text_math
from gearlang.source import SourceFile, builtin_span

W_SUN = sympy.Symbol("w_sun")


def test_a_bare_expression_is_read_as_equal_to_zero():
    rel = Relation(2 * W_SUN - 1, "Eq. 1.1")
    assert rel.eq == sympy.Eq(2 * W_SUN - 1, 0)
    assert text_math(rel.eq) == "2*w_sun - 1 = 0"


def test_empty_sections_are_dropped_and_keys_found():
    d = Derivation("t")
    d.add(Section("nothing", key="empty"))
    d.add(Section("mobility", key="mobility").prose("M = 1"))
    assert [s.key for s in d] == ["mobility"]
    assert d.section("mobility").steps == [Prose("M = 1")]
    with pytest.raises(KeyError):
        d.section("empty")


def test_a_table_row_must_match_its_header():
    with pytest.raises(ValueError):
        Table(("a", "b"), (("x",),))


def test_builtin_spans_are_not_cited_but_file_spans_are():
    source = SourceFile.from_text("mesh sun -- planet\n", "egt.gear")
    section = Section("closure").relation(W_SUN, spans=[builtin_span(), source.span(0, 4), None])
    (rel,) = section.steps
    assert [str(s) for s in rel.spans] == ["egt.gear:1:1"]


def test_symbol_names_in_latex_and_mathml():
    names = {sympy.Symbol("w_front__ring_gear"): ("omega", "front.ring_gear")}
    expr = sympy.Eq(sympy.Symbol("w_front__ring_gear"), 0)
    assert r"\omega_{\mathrm{front.ring\_gear}}" in latex_math(expr, names)
    mml = mathml_math(expr, names)
    assert "<mi>front.ring_gear</mi>" in mml and "&#969;" in mml


def test_merge_titles_each_section_with_its_train():
    a, b = Derivation("Train `a` (f)"), Derivation("Train `b` (f)")
    a.add(Section("Mobility", key="mobility").prose("1"))
    b.add(Section("Mobility", key="mobility").prose("2"))
    merged = merge([a, b], "f")
    assert [s.title for s in merged] == ["`a`: Mobility", "`b`: Mobility"]
    assert len({s.key for s in merged}) == 2
    assert merge([a], "f") is a


@given(st.integers(-10**6, 10**6), st.integers(1, 10**6))
def test_numeric_is_the_float_of_the_exact_value(p, q):
    assert numeric(sympy.Rational(p, q)) == p / q


def test_numeric_is_none_for_free_or_complex_values():
    assert numeric(sympy.Symbol("Ns") / 3) is None
    assert numeric(sympy.I) is None
    assert numeric(sympy.pi) == pytest.approx(3.141592653589793, abs=0)


def test_willis_form_is_the_same_relation_factored_by_carrier():
    from gearlang.analysis.result import Relation as Closure
    from gearlang.report.sections.train import willis_form

    ns, nr = sympy.symbols("Ns Nr", positive=True)
    ws, wr, wa = sympy.symbols("w_sun w_annulus w_arm")
    expanded = sympy.expand(ns * (ws - wa) - nr * (wr - wa))
    rel = Closure(expanded, "willis", ("sun", "annulus", "arm"), "arm", "sun--annulus",
                  "Eq. 1.22", None)
    form = willis_form(rel)
    assert sympy.expand(form - expanded) == 0
    assert text_math(form) in ("Ns*(-w_arm + w_sun) - Nr*(w_annulus - w_arm)",
                               "-Nr*(w_annulus - w_arm) + Ns*(-w_arm + w_sun)")
    fixed = Closure(20 * ws + 60 * wr, "fixed-axis", ("sun", "annulus"), "frame", "m", "", None)
    assert willis_form(fixed) == fixed.expr
