"""File scopes of gearlang/semantics/scope.py: names reached through an import alias (a
series as a search domain, a component, a misspelt value with the aliased suggestions), a
tooth-system name of three parts, a list-valued param as a domain, and a tooth system's
misspelt or negative field. Each domain against the series as written in stdlib; each
error at its token."""

from __future__ import annotations

import pytest
import sympy

from gearlang.frontend import compile_text

MM = sympy.Rational(1, 1000)
ONE_GEAR = "train t {{ module m\n    ground frame\n    gear a (teeth = 20)\n    revolute a -> frame }}\n"


def errors(text: str) -> list[tuple[str, int, int, str]]:
    found = [d for d in compile_text(text).diagnostics if d.severity.value == "error"]
    return [(d.code, d.span.line, d.span.column, d.span.text) for d in found]


@pytest.mark.parametrize("head, first_three, count", [
    # stdlib/series/iso54.gear: iso54_first = [1mm, 1.25mm, 1.5mm, ...], 18 modules
    ("import std.series.iso54 as s\nparam m in s.iso54_first\n", (1, sympy.Rational(5, 4), sympy.Rational(3, 2)), 18),
    ("param sizes = [1mm, 2mm]\nparam m in sizes\n", (1, 2), 2),
])
def test_a_list_reached_by_name_is_a_domain(head: str, first_three: tuple, count: int) -> None:
    compilation = compile_text(head + ONE_GEAR.format())
    assert not compilation.diagnostics.has_errors
    train = compilation.model.trains[0]
    domain = train.params["m"].domain
    assert (domain.kind, domain.unit, len(domain.items)) == ("items", "length", count)
    assert domain.items[:len(first_three)] == tuple(x * MM for x in first_three)


def test_a_misspelt_aliased_value_suggests_the_aliased_names() -> None:
    text = "import std.series.iso54 as s\nparam y = s.iso54_frist\ntrain t { ground frame }\n"
    (d,) = [d for d in compile_text(text).diagnostics if d.severity.value == "error"]
    assert (d.code, d.span.line, d.span.column) == ("unknown-name", 2, 11)
    assert d.help == "did you mean `s.iso54_first` or `s.iso54`?"


def test_a_component_is_reached_through_its_alias() -> None:
    # std.planetary.simple_planetary: sun, planet (x 3) and ring gears, named by the instance
    text = ("import std.planetary.simple_planetary as pl\ntrain t { module 1mm\n    ground frame\n"
            "    set front = pl.simple_planetary(sun = 30, ring = 72) }\n")
    compilation = compile_text(text)
    assert not compilation.diagnostics.has_errors
    gears = compilation.model.trains[0].gears
    assert sorted(gears) == ["front.planet", "front.ring", "front.sun"]
    assert gears["front.planet"].teeth == (72 - 30) // 2


def test_a_tooth_system_name_of_three_parts_is_unknown() -> None:
    text = ("import std.tooth_systems.iso53 as ts\ntrain t { tooth_system ts.iso53.x\n"
            "    ground frame\n    gear a (teeth = 20)\n    revolute a -> frame }\n")
    assert errors(text) == [("unknown-tooth-system", 2, 24, "ts.iso53.x")]


@pytest.mark.parametrize("fields, expected, help_line", [
    ("    addendum 1\n    dedendm 1.25\n", ("unknown-attribute", 3, 5, "dedendm"),
     "did you mean `dedendum` or `addendum`?"),
    ("    addendum -1\n", ("negative-value", 2, 14, "-1"), "write e.g. `addendum 1`"),
])
def test_a_bad_tooth_system_field_is_located(fields: str, expected: tuple, help_line: str) -> None:
    text = "tooth_system ts {\n" + fields + "}\ntrain t { ground frame }\n"
    found = [d for d in compile_text(text).diagnostics if d.severity.value == "error"]
    assert [(d.code, d.span.line, d.span.column, d.span.text) for d in found] == [expected]
    assert found[0].help == help_line
