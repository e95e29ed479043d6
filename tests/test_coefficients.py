"""The elimination's coefficient arena (kinematics/coefficients.py) and the uncancelled speeds.

Checked against hand derivations in exact fractions, never against what the code printed:
the stacked planetary's speeds set by set, products and sums built two ways, and the rows
written without sympy (Linears) against mesh_row's sympy rows for every example file.
"""

from __future__ import annotations

import random
from fractions import Fraction
from pathlib import Path

import pytest
import sympy

from gearlang.analysis.kinematics import closure as closure_module
from gearlang.analysis.kinematics.closure import Closure
from gearlang.analysis.kinematics.coefficients import SMALL, Arena, Coef, linear
from gearlang.analysis.kinematics.graph import build_graph
from gearlang.analysis.result import speed_symbol
from gearlang.frontend import compile_file
from tests.test_kinematics import stacked

ROOT = Path(__file__).resolve().parent.parent
x, y, z, v = sympy.symbols("x y z v", positive=True)


def hand_speeds(n: int, teeth: dict[str, int]) -> dict[str, Fraction]:
    """Rings held, w_s1 = 1: N_s (w_s - w_a) = -N_p (w_p - w_a), N_p (w_p - w_a) = -N_r w_a
    (Eq. 1.20-1.23) give w_a = w_s N_s/(N_s + N_r), w_p = w_a - N_s (w_s - w_a)/N_p; the
    carrier drives the next sun. The planet has (N_r - N_s)/2 teeth (stacked())."""
    out: dict[str, Fraction] = {}
    w_s = Fraction(1)
    for i in range(1, n + 1):
        ns, nr = teeth[f"Ns{i}"], teeth[f"Nr{i}"]
        w_a = w_s * Fraction(ns, ns + nr)
        out.update({f"s{i}": w_s, f"r{i}": Fraction(0), f"a{i}": w_a,
                    f"p{i}": w_a - ns * (w_s - w_a) / Fraction(nr - ns, 2)})
        w_s = w_a
    return out


def test_uncancelled_speeds_of_stacked_sets_match_a_hand_solve():
    """Every body of 20 symbolic sets, uncancelled, at random teeth, against hand_speeds."""
    n = 20
    kit = stacked(n)
    closure = Closure(build_graph(kit.build()))
    sol = closure.eliminate(held=tuple(f"r{i}" for i in range(1, n + 1)), inputs=("s1",))
    rng = random.Random(7)
    teeth = {}
    for i in range(1, n + 1):
        teeth[f"Ns{i}"] = rng.randrange(12, 40)
        teeth[f"Nr{i}"] = teeth[f"Ns{i}"] + 2 * rng.randrange(12, 40)
    values = {kit.params[k].symbol: sympy.Integer(t) for k, t in teeth.items()}
    values[speed_symbol("s1")] = sympy.Integer(1)
    hand = hand_speeds(n, teeth)
    for body, expected in hand.items():
        got = sol.speed(body, cancelled=False).xreplace(values)
        assert got == sympy.Rational(expected.numerator, expected.denominator), body
    # the last carrier: one flat product w_s1 * prod N_s/(N_s + N_r), nothing expanded
    last = sol.speed(f"a{n}", cancelled=False)
    assert last.is_Mul and len(last.args) == 2 * n + 1


def test_cancelled_and_uncancelled_speeds_agree():
    """The report's cancelled forms are the same functions as the uncancelled ones."""
    kit = stacked(3)
    closure = Closure(build_graph(kit.build()))
    sol = closure.eliminate(held=("r1", "r2", "r3"), inputs=("s1",))
    for body in closure.graph.bodies:
        assert sympy.cancel(sol.speed(body) - sol.speed(body, cancelled=False)) == 0


def test_products_share_their_inner_product_instead_of_copying_it():
    """A chain of 400 products: each node holds only its new factors (at most two small
    products of leaves opened), not its inner product's table, and the last one resolves
    to the flat product built by hand."""
    arena = Arena()
    ns = sympy.symbols("n1:401", positive=True)
    ms = sympy.symbols("m1:401", positive=True)
    k = 1
    for a, b in zip(ns, ms):
        k = arena.mul(k, arena.mul(a, arena.inverse(linear([(1, a), (1, b)]))))
    assert isinstance(k, Coef)
    node, depth = k, 0
    while isinstance(node, Coef):
        assert len(node.factors) <= 2 * SMALL
        node = next((f for f, _ in node.factors if isinstance(f, Coef)), None)
        depth += 1
    assert depth >= 400 // SMALL
    expected = sympy.Mul(*[a / (a + b) for a, b in zip(ns, ms)])
    assert arena.resolve(k) == expected


def test_sums_vanish_by_probe_and_by_simplify():
    """x y/z - (x/z) y is zero whichever way it was built; x exp(v) has no rational probe,
    so its difference with itself is decided by simplify; a nonzero sum stays."""
    arena = Arena()
    a = arena.mul(arena.mul(x, y), arena.inverse(z))
    b = arena.scale(-1, arena.mul(arena.mul(x, arena.inverse(z)), y))
    assert arena.add([a, b]) == 0
    assert arena.same(a, arena.mul(y, arena.mul(x, arena.inverse(z))))
    assert not arena.same(a, arena.mul(x, arena.inverse(z)))
    e = arena.mul(sympy.exp(v), x)
    assert arena.value(e) is None
    assert arena.add([e, arena.scale(-1, arena.mul(x, sympy.exp(v)))]) == 0
    s = arena.add([a, Fraction(1, 3)])
    assert arena.resolve(s) - (x * y / z + sympy.Rational(1, 3)) == 0


def test_coefficients_stay_exact_rationals():
    """Numbers stay Fractions (an int to a negative power would give a float)."""
    arena = Arena()
    k = arena.inverse(arena.scale(-2, arena.mul(x, y)))
    assert arena.resolve(k) == -1 / (2 * x * y)
    assert arena.resolve(arena.mul(k, arena.inverse(k))) == 1
    chained = arena.mul(arena.inverse(arena.mul(k, z)), arena.scale(3, x))
    assert arena.resolve(chained) == -6 * x ** 2 * y / z
    assert arena.resolve(arena.scale(Fraction(2, 3), x), times=y) == sympy.Rational(2, 3) * x * y


@pytest.mark.parametrize("name", ["seed/planetary.gear", "seed/fergusson.gear", "seed/helical.gear",
                                  "simpson_3speed.gear", "zf_8hp.gear", "bicycle_hub.gear"])
def test_rows_without_sympy_equal_mesh_rows(name, monkeypatch):
    """Closure.rows, written as Linears of the tooth counts, are mesh_row's sympy rows
    exactly (same expressions, so the reports print the same relations)."""
    model = compile_file(ROOT / "examples" / name).model
    for train in model.trains:
        graph = build_graph(train)
        fast = Closure(graph)
        with monkeypatch.context() as patch:
            patch.setattr(closure_module, "linear_row", lambda *args: None)
            plain = Closure(graph)
        assert fast.rows == plain.rows
        assert [{k: sympy.srepr(c) for k, c in row.items()} for row in fast.rows] == \
            [{k: sympy.srepr(c) for k, c in row.items()} for row in plain.rows]
        assert [r.expr for r in fast.relations] == [r.expr for r in plain.relations]
