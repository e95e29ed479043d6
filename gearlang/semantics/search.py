"""The `search { ... }` block -> model.Search (the domains are domains.py's).

Objectives are expressions over the measures of
`require` (ratio, teeth, center_distance, contact_ratio, mobility, ...): each measure
becomes a placeholder symbol beside its resolved `Measure`, so `gearlang search` can read it
from the analysis. Nothing here is evaluated as text: every node maps to one sympy object.
"""

from __future__ import annotations

import sympy

from gearlang import model as m
from gearlang.diagnostics import Diagnostics, error
from gearlang.semantics.context import Context
from gearlang.semantics.domains import shown
from gearlang.semantics.expressions import MATH_FUNCTIONS, Evaluator, Value, poison
from gearlang.semantics.requirements import RequirementBuilder
from gearlang.syntax import ast

MEASURE_KINDS = {"center_distance": "length", "speed": "speed", "torque": "torque",
                 "power": "power"}
"""The kind of a measure's value; every other measure is a bare number."""


class ObjectiveEvaluator(Evaluator):
    """An Evaluator that also reads measures (`teeth(annulus)`, `ratio(a -> b)`, `mobility`),
    each as a placeholder symbol collected in `measures`."""

    def __init__(self, ctx: Context, diagnostics: Diagnostics, evaluate: Evaluator):
        super().__init__(ctx.lookup_value, diagnostics, ctx.value_names)
        self.ctx = ctx
        self.requirements = RequirementBuilder(diagnostics, ctx, evaluate)
        self.measures: list[tuple[sympy.Symbol, m.Measure]] = []

    def _placeholder(self, measure: m.Measure, span) -> Value:
        symbol = sympy.Symbol(f"_measure{len(self.measures)}", real=True)
        self.measures.append((symbol, measure))
        return Value(symbol, MEASURE_KINDS.get(measure.function, "count"), span)

    def _Call(self, node: ast.Call, depth: int) -> Value:
        name = node.func.text
        if name in MATH_FUNCTIONS:
            return super()._Call(node, depth)
        if name in m.CHECK_NAMES:
            return self._not_a_number(node.span, f"`{name}` is a check (it holds or not)",
                                      "search among the designs that pass it: `require " + name + "`")
        if name not in m.MEASURE_NAMES:
            return super()._Call(node, depth)  # unknown-function, with its suggestions
        measure = self.requirements._measure(node)
        return poison(node.span) if measure is None else self._placeholder(measure, node.span)

    def _NameExpr(self, node: ast.NameExpr, depth: int) -> Value:
        text = node.ref.dotted
        if self.lookup(node.ref) is None and text != "pi":
            if text in m.MEASURE_NAMES:
                return self._placeholder(m.Measure(text, (), (), node.span), node.span)
            if text in m.CHECK_NAMES:
                return self._not_a_number(node.span, f"`{text}` is a check (it holds or not)",
                                          f"search among the designs that pass it: `require {text}`")
            member = self.ctx.members.get(node.ref.parts[0].text)
            if len(node.ref.parts) > 1:
                # `sun.x` of a gear, or an unknown port: resolve says which (not-an-instance, ...)
                member = self.ctx.resolve(node.ref, ("ground", "body", "gear", "shift", "state", "instance"))
                if member is None:
                    return poison(node.span)
            if member is not None:
                measure = f"teeth({text})" if member.kind == "gear" else f"speed({text})" \
                    if member.kind == "body" else "mobility"
                return self._not_a_number(node.span, f"`{text}` is a {member.kind}, not a number",
                                          f"optimise a measure of it, e.g. `minimize {measure}`")
        value = super()._NameExpr(node, depth)
        if value.ok and value.kind == "list":
            return self._not_a_number(node.span, f"`{text}` is a list",
                                      "optimise one number, e.g. `minimize teeth(annulus)`")
        return value

    def _ListExpr(self, node: ast.ListExpr, depth: int) -> Value:
        return self._not_a_number(node.span, "a list is not a number",
                                  "optimise one number, e.g. `minimize teeth(annulus)`")

    def _not_a_number(self, span, message: str, help_line: str) -> Value:
        self.diagnostics.add(error("objective-not-a-number", f"an objective must be a number: {message}",
                                   span, label="not a number", help=help_line))
        return poison(span)


def build_search(block: ast.SearchBlock, ctx: Context, evaluate: Evaluator,
                 diagnostics: Diagnostics) -> m.Search | None:
    """The model's Search of one `search { ... }` block (None after a diagnostic)."""
    objectives: list[m.Objective] = []
    keep: int | None = None
    ok = True
    for item in block.items:
        if item.key.text == "keep":
            value = evaluate(item.value)
            if not value.ok:
                ok = False
                continue
            if value.kind != "count" or not (isinstance(value.expr, sympy.Basic) and value.expr.is_Integer
                                             and value.expr > 0):
                diagnostics.add(error("bad-value", "`keep` takes a positive whole number of designs",
                                      value.span, label=f"this is {shown(value)}",
                                      help="write e.g. `keep 20`"))
                ok = False
                continue
            if keep is not None:
                diagnostics.add(error("duplicate-setting", "`keep` is given twice", item.span,
                                      help="keep one `keep N` line"))
                ok = False
                continue
            keep = int(value.expr)
            continue
        reader = ObjectiveEvaluator(ctx, diagnostics, evaluate)
        value = reader(item.value)
        if not value.ok:
            ok = False
            continue
        assert isinstance(value.expr, sympy.Basic)
        if value.expr.is_number and not reader.measures and not value.expr.free_symbols:
            diagnostics.add(error(
                "objective-not-a-number", "an objective must depend on the design: this is a constant",
                item.value.span, label=f"always {sympy.sstr(value.expr)}",
                help="optimise a measure, e.g. `minimize teeth(annulus)`"))
            ok = False
            continue
        objectives.append(m.Objective(item.key.text, value.expr, tuple(reader.measures),
                                      " ".join(item.value.span.text.split()), value.kind, item.span))
    return m.Search(tuple(objectives), keep, block.span) if ok else None
