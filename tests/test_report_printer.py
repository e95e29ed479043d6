"""TextPrinter, the reports' plain-text printer: byte for byte sympy.sstr, its memos (a
numeric factor's value, a factor's precedence, a part printed before) never showing.

The cases are the ones where sympy's printing depends on more than the node: a sum's term
order by its factors' complex values, the Number + negative-Mul special case, a Float's
digits at the top and inside, unevaluated and noncommutative products, O() terms.
"""

from __future__ import annotations

import pytest
import sympy

from gearlang.report.printing import TextPrinter, one_printer, plain_text

x, y, n = sympy.symbols("x y n")
A, B = sympy.symbols("A B", commutative=False)
SHARED = sympy.sqrt(sympy.Rational(169, 250000) - 9 * sympy.cos(sympy.pi / 9) ** 2 / 15625)

CASES = [
    -24 * sympy.sin(sympy.pi / 9) + 1000 * SHARED,
    500 * (-9 * sympy.sin(sympy.pi / 9) / 125 + SHARED) / (sympy.pi * sympy.cos(sympy.pi / 9)),
    1 - 2 * x, 2 - sympy.sqrt(3) * x, sympy.pi - 3 * x, sympy.I * x + 2 - sympy.I,
    sympy.Float("0.123456789012345678", 30), sympy.Float("0.1", 30) * x + sympy.Float(2.5) * y,
    sympy.Mul(2, 3, x, evaluate=False), sympy.Mul(-1, x, evaluate=False),
    sympy.Add(x, x, evaluate=False), A * B + B * A + x, x + sympy.O(x ** 3),
    sympy.Gt((x / 500 + y / 500) * sympy.sin(sympy.pi / n), x / 500 + sympy.Rational(1, 250)),
    sympy.Contains((x + y) / n, sympy.Integers), sympy.And(x > 1, y < 2),
    sympy.Piecewise((x, x > 0), (-x, True)), sympy.zoo * x, -sympy.oo + x, sympy.nan,
    sympy.Matrix([[x, SHARED], [1, -x]]), (x + SHARED) ** -2, 1 / (x * y * (x + 1)),
    sympy.exp(-x) * sympy.sin(SHARED + x) - sympy.log(2) * x ** sympy.Rational(3, 2),
    sympy.sqrt(2) * sympy.sqrt(3) * x + sympy.sqrt(5) * y - sympy.E, 3, sympy.Rational(-3, 10),
]


@pytest.mark.parametrize("expr", CASES, ids=range(len(CASES)))
def test_prints_as_sympy_str(expr: object) -> None:
    assert TextPrinter().doprint(expr) == sympy.sstr(expr)


def test_one_printer_for_many_expressions_prints_each_as_sympy() -> None:
    """The memos kept across a whole report: a part printed inside one expression and then
    alone at the top, a Float inside and at the top, the same value in new objects."""
    with one_printer():
        for expr in CASES + [SHARED, CASES[6], CASES[7], 1000 * SHARED - 24 * sympy.sin(sympy.pi / 9)]:
            assert plain_text(expr) == sympy.sstr(expr)
        assert plain_text(sympy.Float("0.5", 30)) == sympy.sstr(sympy.Float("0.5", 30))
        assert plain_text(x * sympy.Float("0.5", 30)) == sympy.sstr(x * sympy.Float("0.5", 30))


@pytest.mark.parametrize("spec", ["examples/zf_8hp.gear", "examples/seed/planetary.gear",
                                  "examples/bicycle_hub.gear"])
def test_whole_reports_print_as_sympy_str(spec: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Every expression of a whole JSON report, printed with the shortcuts and without them
    (as on a sympy whose hooks differ: printing._knows_sympy), is the same text."""
    import json
    from pathlib import Path

    from gearlang.analysis.api import analyze_compilation
    from gearlang.commands.common import compile_input
    from gearlang.report import printing
    from gearlang.report.json_out import report_json

    path = str(Path(__file__).resolve().parent.parent / spec)
    result = analyze_compilation(compile_input(path, []), None)
    fast = json.dumps(report_json(result, spec))
    monkeypatch.setattr(printing, "_SHORTCUTS", False)
    plain = json.dumps(report_json(result, spec))
    assert fast == plain and '"speed_relations"' in fast
