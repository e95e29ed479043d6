"""The sweep's shortcuts against brute force with exact sympy arithmetic, written here: the
interval a linear margin, an equation or a tolerance leaves the innermost count (bounds.py)
loses no candidate that meets the condition exactly (and a linear margin's interval is
exactly its solutions); the integer tests (integers.py) say what the Fraction and sympy
tests say, zero divisors included; splitting `- Max(...)` keeps the condition."""

from __future__ import annotations

import itertools
import math
from decimal import Decimal, localcontext
from fractions import Fraction as F
from typing import Callable

import numpy as np
import pytest
import sympy

from gearlang.model import Domain
from gearlang.search.bounds import find_bounds, interval
from gearlang.search.compile import Atom, split_extremes
from gearlang.search.engine import _passes
from gearlang.search.integers import whole_test
from gearlang.search.kernels import exact_kernel, margin_sign_kernel
from gearlang.search.space import Axis, Space

X, Y, Z = sympy.symbols("X Y Z", positive=True)
GCD = sympy.Function("gcd")
R = sympy.Rational


def _space(high_x: int, high_y: int, high_z: int) -> Space:
    return Space(tuple(Axis(str(s), s, Domain("range", 1, high, (), "count", None), None)
                       for s, high in ((X, high_x), (Y, high_y), (Z, high_z))))


def _sign(value: F) -> int:
    return (value > 0) - (value < 0)


def _margin(value: F | None, strict: bool) -> bool:
    return value is not None and (value > 0 if strict else value >= 0)


def _quotient(top: int, bottom: int) -> F | None:
    return None if bottom == 0 else F(top, bottom)


def _ratio(x: int, y: int, z: int) -> F | None:
    """The split ring's ratio written out: N_s (N_p1 - N_p2) / (2 N_p1 (N_s + N_p1 + N_p2))."""
    return _quotient(x * (y - z), 2 * y * (x + y + z))


def _sqrt_margin(a: F, q: int, b: F) -> F:
    """a sqrt(q) + b to 60 digits (decimal): for a sign away from zero (the cases here)."""
    with localcontext() as context:
        context.prec = 60
        return F(Decimal(a.numerator) / Decimal(a.denominator) * Decimal(q).sqrt()
                 + Decimal(b.numerator) / Decimal(b.denominator))


def _intervals(atom: Atom, space: Space) -> dict[tuple[int, int], range]:
    """The z interval bounds.py leaves for every (x, y)."""
    bounds = find_bounds([atom], [2], space)
    assert bounds, "the atom gives no bound"
    xs, ys = np.meshgrid(np.arange(1, space.axes[0].size + 1), np.arange(1, space.axes[1].size + 1),
                         indexing="ij")
    columns = [xs.ravel().astype(float), ys.ravel().astype(float)]
    with np.errstate(all="ignore"):
        first, last = interval(bounds, columns, xs.size, 1, space.axes[2].size)
    first, last = np.maximum(first, 0), np.minimum(last, space.axes[2].size - 1)
    return {(int(x), int(y)): range(f + 1, l + 2)
            for x, y, f, l in zip(columns[0], columns[1], first.tolist(), last.tolist())}


LINEAR = [(60 - X - 2 * Y - Z, False, lambda x, y, z: 60 - x - 2 * y - z >= 0),
          (60 - X - 2 * Y - Z, True, lambda x, y, z: 60 - x - 2 * y - z > 0),
          (3 * Z - X - Y - 7, False, lambda x, y, z: 3 * z >= x + y + 7),
          (2 * Z - X * Y, True, lambda x, y, z: 2 * z > x * y)]


@pytest.mark.parametrize("number", range(len(LINEAR)))
def test_a_linear_margin_bounds_the_count_exactly(number: int) -> None:
    expr, strict, holds = LINEAR[number]
    space = _space(12, 12, 40)
    atom = Atom("margin", expr, strict=strict, whole=True)
    for (x, y), zs in _intervals(atom, space).items():
        assert {z for z in range(1, 41) if holds(x, y, z)} == set(zs)


def test_an_equation_leaves_its_one_root() -> None:
    """The motion work's 12:1 (Eq. 1.18): N1 N3 / (N2 (N1 + N2 - N3)) == 1/12."""
    space = _space(30, 40, 30)
    atom = Atom("margin", -sympy.Abs(X * Z / (Y * (X + Y - Z)) - R(1, 12)), sympy.Integer(1))
    found = 0
    for (x, y), zs in _intervals(atom, space).items():
        solutions = {z for z in range(1, 31) if _quotient(x * z, y * (x + y - z)) == F(1, 12)}
        assert solutions <= set(zs) and len(zs) <= 1
        found += len(solutions)
    assert found > 0


@pytest.mark.parametrize("target, tol", [(F(1, 100), F(1, 20000)), (F(-1, 30), F(1, 300)), (F(1, 5), F(0))])
def test_a_tolerance_band_keeps_every_solution(target: F, tol: F) -> None:
    """The split ring's ratio within tol of a target."""
    space = _space(16, 16, 30)
    t, w = R(target.numerator, target.denominator), R(tol.numerator, tol.denominator)
    e = X * (Y - Z) / (2 * Y * (X + Y + Z)) - t
    atom = Atom("margin", w - sympy.Abs(e), sympy.Abs(e + t) + abs(t))
    kept = found = 0
    for (x, y), zs in _intervals(atom, space).items():
        solutions = {z for z in range(1, 31) if _ratio(x, y, z) is not None and abs(_ratio(x, y, z) - target) <= tol}
        assert solutions <= set(zs)
        kept += len(zs)
        found += len(solutions)
    assert found > 0 and kept < 16 * 16 * 30 // 5   # the band does narrow the loop


ATOMS: list[tuple[Atom, Callable[[int, int, int], bool]]] = [
    (Atom("integer", 2 * (X + Y) / 3), lambda x, y, z: 2 * (x + y) % 3 == 0),
    (Atom("integer", (X * Y - X * Z + Y * Z) / (3 * GCD(-Z, X))),
     lambda x, y, z: (x * y - x * z + y * z) % (3 * math.gcd(z, x)) == 0),
    (Atom("integer", (X - Z) / (Y - 4)), lambda x, y, z: y != 4 and (x - z) % (y - 4) == 0),
    (Atom("margin", sympy.sqrt(3) * (X + Y) / 2 - Z - 2), lambda x, y, z: 3 * (x + y) ** 2 >= 4 * (z + 2) ** 2),
    (Atom("margin", sympy.sqrt(3) * (X + Y) / 2 - Z - 2, strict=True),
     lambda x, y, z: 3 * (x + y) ** 2 > 4 * (z + 2) ** 2),
    (Atom("margin", sympy.sqrt(2) * (Z - X) - R(3, 2) * Y + 1),
     lambda x, y, z: _sqrt_margin(F(z - x), 2, F(-3 * y, 2) + 1) >= 0),
    (Atom("margin", R(1, 20) - sympy.Abs(X * (Y - Z) / (2 * Y * (X + Y - Z)) - R(1, 30))),
     lambda x, y, z: _margin(None if x + y == z else F(1, 20) - abs(F(x * (y - z), 2 * y * (x + y - z)) - F(1, 30)),
                             False)),
    (Atom("margin", (X - Y) / (Z - 5), strict=True), lambda x, y, z: _margin(_quotient(x - y, z - 5), True)),
    (Atom("margin", (X - Y) / (Z - 5) + R(1, 3)),
     lambda x, y, z: _margin(None if z == 5 else F(x - y, z - 5) + F(1, 3), False)),
]


@pytest.mark.parametrize("number", range(len(ATOMS)))
def test_integer_tests_say_what_the_exact_tests_say(number: int) -> None:
    (atom, holds), symbols = ATOMS[number], [X, Y, Z]
    test = whole_test(atom, symbols)
    assert test is not None
    exact = margin_sign_kernel(atom.expr, symbols) if atom.kind == "margin" else exact_kernel(atom.expr, symbols)
    outcomes = set()
    for values in itertools.product(range(1, 11), range(1, 9), range(1, 11)):
        expected = holds(*values)
        assert test(values) is expected, values
        assert _passes(atom, exact, tuple(F(v) for v in values), symbols) is expected, values
        outcomes.add(expected)
    assert outcomes == {True, False}


def test_minus_max_splits_into_the_same_condition() -> None:
    """Tip clearance of three planets: sqrt(3) (N_s + N_p1)/2 - 2 max(N_p1/2 + 1, N_p2/2 + 1),
    i.e. 3 (N_s + N_p1)^2 >= 4 (max(N_p1, N_p2) + 2)^2."""
    atom = Atom("margin", sympy.sqrt(3) * (X + Y) / 2 - 2 * sympy.Max(Y / 2 + 1, Z / 2 + 1),
                sympy.Abs(sympy.Max(Y / 2 + 1, Z / 2 + 1)))
    parts = split_extremes(atom)
    assert len(parts) == 2 and not any(p.expr.has(sympy.Max) or p.scale.has(sympy.Max) for p in parts)
    assert Z not in parts[0].expr.free_symbols | parts[0].scale.free_symbols   # prunes a level earlier
    tests = [whole_test(p, [X, Y, Z]) for p in parts]
    for values in itertools.product(range(1, 25), range(1, 25), range(1, 25)):
        x, y, z = values
        assert all(t(values) for t in tests) is (3 * (x + y) ** 2 >= 4 * (max(y, z) + 2) ** 2)
