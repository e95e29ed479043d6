"""Searched parameters: `param Ns in 12..60` -> model.Domain.

`12..60` is the whole numbers from 12 to 60, both ends included; `[3, 4, 5]` and a series'
name (`iso54_first`) give the list's exact values, duplicates dropped. The parameter itself
stays a free symbol for every other room; only `gearlang search` gives it values.
"""

from __future__ import annotations

import functools

import sympy

from gearlang import model as m
from gearlang._paths import stdlib_dir
from gearlang.diagnostics import Diagnostic, Diagnostics, Label, error
from gearlang.semantics.expressions import Evaluator, Value, kind_word
from gearlang.syntax import ast


def build_domain(decl: ast.ParamDecl, evaluate: Evaluator, diagnostics: Diagnostics) -> m.Domain | None:
    """The values a searched parameter takes, or None after a diagnostic."""
    dom = decl.domain
    assert dom is not None
    name = decl.name.text
    if dom.items is None:
        assert dom.low is not None and dom.high is not None
        ends = [evaluate(dom.low), evaluate(dom.high)]
        if not all(v.ok for v in ends):
            return None
        for value in ends:
            if value.kind != "count" or not (isinstance(value.expr, sympy.Basic) and value.expr.is_Integer):
                diagnostics.add(error(
                    "bad-domain", f"the ends of `{name}`'s range must be whole numbers", value.span,
                    label=f"this is {shown(value)}",
                    help=f"write whole numbers, e.g. `param {name} in 12..60`, or list the values: "
                         f"`param {name} in [1.5mm, 2mm]`"))
                return None
        low, high = int(ends[0].expr), int(ends[1].expr)  # type: ignore[arg-type]
        if low > high:
            diagnostics.add(error(
                "empty-domain", f"`{name}` has no value to take: {low}..{high} is empty", dom.span,
                label="the low end is above the high end",
                help=f"write the low end first: `param {name} in {high}..{low}`"))
            return None
        return m.Domain("range", low, high, (), "count", dom.span)
    if isinstance(dom.items, ast.NameExpr) and evaluate.lookup(dom.items.ref) is None:
        diagnostics.add(unknown_series(dom.items, name))
        return None
    value = evaluate(dom.items)
    if not value.ok:
        return None
    if value.kind != "list":
        diagnostics.add(error(
            "bad-domain", f"`{name}` needs a range, a list or a series to search", value.span,
            label=f"this is {kind_word(value.kind)}",
            help=f"write `param {name} in 12..60`, `param {name} in [3, 4, 5]` or "
                 f"`param {name} in iso54_first`"))
        return None
    items = value.expr
    assert isinstance(items, tuple)
    if not items:
        diagnostics.add(error("empty-domain", f"`{name}` has no value to take: the list is empty",
                              dom.span, help=f"list the values, e.g. `param {name} in [3, 4, 5]`"))
        return None
    kinds = {item.kind for item in items}
    if len(kinds) > 1 or "list" in kinds or not all(
            isinstance(i.expr, sympy.Basic) and i.expr.is_number for i in items):
        odd = next(i for i in items if i.kind != items[0].kind or i.kind == "list"
                   or not (isinstance(i.expr, sympy.Basic) and i.expr.is_number))
        diagnostics.add(error(
            "bad-domain", f"the values of `{name}` must be numbers of one kind", odd.span,
            label=f"this is {kind_word(odd.kind)}", labels=(Label(items[0].span, f"{kind_word(items[0].kind)}"),),
            help=f"list numbers of one kind, e.g. `param {name} in [1.5mm, 2mm, 2.5mm]`"))
        return None
    unique = tuple(dict.fromkeys(i.expr for i in items))
    return m.Domain("items", None, None, unique, items[0].kind, dom.span)


def unknown_series(node: ast.NameExpr, name: str) -> Diagnostic:
    """A domain names no series in scope: say which stdlib file declares it, if one does."""
    series = node.ref.dotted
    source = stdlib_series().get(series)
    fix = (f"add `import {source}` at the top of the file (it declares {series})" if source else
           f"declare it: `series {series} = [1mm, 1.5mm, 2mm]`, or list the values: "
           f"`param {name} in [1mm, 1.5mm, 2mm]`")
    return error("unknown-name", f"no series named `{series}`", node.span,
                 label="not declared or imported here", help=fix)


@functools.cache
def stdlib_series() -> dict[str, str]:
    """Each series the standard library declares, with the import that brings it in
    (`iso54_first` -> `std.series.iso54`), read from stdlib/series/*.gear."""
    found: dict[str, str] = {}
    for path in sorted((stdlib_dir() / "series").glob("*.gear")):
        for line in path.read_text(encoding="utf-8").splitlines():
            words = line.split()
            if len(words) > 1 and words[0] == "series":
                found.setdefault(words[1].rstrip("=").strip(), f"std.series.{path.stem}")
    return found


def shown(value: Value) -> str:
    if value.kind == "count" and isinstance(value.expr, sympy.Basic):
        return sympy.sstr(value.expr)
    return kind_word(value.kind)
