"""The Fraction solves that stand in for sympy's where every number is rational.

statics.echelon (Gauss-Jordan in Fractions), power.mesh_speeds and power.mesh_loads'
rational paths and statics.rational_torques each give what sympy's own route gives:
sympy's `Matrix.rref`, `nullspace` and `linsolve` are the oracle, on random systems of
small rationals (seeded), consistent, inconsistent, unique and not. Closure.eliminate's
remembered solutions give the same forms and pass the same cooperative checks.
"""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
import sympy

from gearlang.analysis import power
from gearlang.analysis.kinematics import statics
from gearlang.analysis.kinematics.statics import echelon, rational_torques

SEEDS = range(60)


def _small(rng: random.Random, zero: float = 0.4) -> sympy.Rational:
    return sympy.Integer(0) if rng.random() < zero else sympy.Rational(rng.randint(-6, 6), rng.randint(1, 4))


@pytest.mark.parametrize("seed", SEEDS)
def test_echelon_is_sympys_rref(seed: int) -> None:
    rng = random.Random(seed)
    rows, cols = rng.randint(1, 6), rng.randint(1, 7)
    entries = [[_small(rng) for _ in range(cols)] for _ in range(rows)]
    if rng.random() < 0.3 and rows > 1:   # a dependent row
        entries[-1] = [a + 2 * b for a, b in zip(entries[0], entries[1 % rows])]
    matrix = [[Fraction(int(x.p), int(x.q)) for x in row] for row in entries]
    pivots = echelon(matrix, cols)
    reduced, expected = sympy.Matrix(entries).rref()
    assert tuple(pivots) == tuple(expected)
    assert [[sympy.Rational(x.numerator, x.denominator) for x in row] for row in matrix] == reduced.tolist()


def _willis_like(rng: random.Random, variables: list[str], count: int) -> list[dict[str, sympy.Expr]]:
    return [{v: c for v in variables if (c := _small(rng, 0.5)) != 0} for _ in range(count)]


@pytest.mark.parametrize("seed", SEEDS)
def test_mesh_speeds_are_sympys_nullspace(seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    rng = random.Random(seed)
    variables = [f"b{i}" for i in range(rng.randint(2, 6))]
    rows = _willis_like(rng, variables, len(variables) - rng.choice((1, 1, 2)))
    driver, speed = rng.choice(variables), sympy.Rational(rng.randint(1, 300), rng.randint(1, 7))
    fast = power.mesh_speeds(rows, variables, driver, speed)
    matrix = sympy.Matrix([[row.get(v, 0) for v in variables] for row in rows])
    basis = matrix.nullspace()
    k = variables.index(driver)
    if len(basis) != 1 or basis[0][k] == 0:
        assert fast is None
    else:
        assert fast == {v: basis[0][i] * speed / basis[0][k] for i, v in enumerate(variables)}
    monkeypatch.setattr(power, "rational_rows", lambda rows: None)   # sympy's own route
    assert power.mesh_speeds(rows, variables, driver, speed) == fast


@pytest.mark.parametrize("seed", SEEDS)
def test_mesh_loads_are_linsolves_unique_solution(seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    rng = random.Random(seed)
    variables = [f"b{i}" for i in range(rng.randint(2, 6))]
    rows = _willis_like(rng, variables, rng.randint(1, len(variables) - 1))
    unknown = rng.sample(variables, rng.randint(1, len(variables) - len(rows)))
    external = {v: _small(rng, 0.3) for v in variables if v not in unknown}
    fast = power.mesh_loads(rows, variables, external, unknown)
    lambdas = sympy.symbols(f"l0:{len(rows)}")
    reactions = {v: sympy.Symbol(f"T{i}") for i, v in enumerate(unknown)}
    equations = [sympy.Add(*[lam * row.get(v, 0) for lam, row in zip(lambdas, rows)])
                 - reactions.get(v, 0) - external.get(v, 0) for v in variables]
    solved = sympy.linsolve(equations, [*lambdas, *reactions.values()])
    if not solved:
        assert fast is None
    elif not sympy.Tuple(*next(iter(solved))).free_symbols:   # unique: the fast path's answer
        (values,) = list(solved)
        assert fast == (list(values[:len(rows)]), dict(zip(unknown, values[len(rows):])), False)
    monkeypatch.setattr(power, "rational_rows", lambda rows: None)
    assert power.mesh_loads(rows, variables, external, unknown) == fast


@pytest.mark.parametrize("seed", SEEDS)
def test_rational_torques_are_the_virtual_work_solution(seed: int) -> None:
    """sum_m T_m dw_m/dq = 0 for each free speed q, the unknown torques solved by sympy."""
    rng = random.Random(seed)
    names = [f"m{i}" for i in range(rng.randint(2, 5))]
    free = list(sympy.symbols(f"q0:{rng.randint(1, len(names) - 1)}"))
    forms = {n: {q: c for q in free if (c := _small(rng, 0.3)) != 0} for n in names}
    bodies = {n: n for n in names}
    unknown = {n: sympy.Symbol(f"T_{n}") for n in rng.sample(names, len(free))}
    total = {n: unknown.get(n, sympy.Symbol(f"L_{n}") if rng.random() < 0.5 else _small(rng, 0.2))
             for n in names}
    fast = rational_torques(bodies, total, unknown, forms, free)
    equations = [sympy.Add(*[total[n] * forms[n].get(q, 0) for n in names]) for q in free]
    solved = sympy.solve([e for e in equations if e != 0], list(unknown.values()), dict=True)
    unique = len(solved) == 1 and set(solved[0]) == set(unknown.values()) and \
        sympy.Matrix([[forms[n].get(q, 0) for n in unknown] for q in free]).rank() == len(unknown)
    if not unique:
        assert fast is None
    else:
        assert {u: sympy.expand(fast[u]) for u in unknown.values()} == \
            {u: sympy.expand(v) for u, v in solved[0].items()}


def test_the_torque_values_keep_factors_form() -> None:
    """statics._factored leaves what sympy.factor leaves alone, and factors the rest."""
    a, b = sympy.symbols("a b")
    for value in (sympy.Rational(-3, 4), a, sympy.Rational(5, 2) * a, 2 * a + 2 * b, a * b + a):
        assert statics._factored(value) == sympy.factor(value)


def test_a_remembered_elimination_gives_the_same_forms_and_checks() -> None:
    """The second ask of one state hands out the first's solution (a copy) and passes as
    many cooperative deadline checks as the elimination did."""
    from pathlib import Path

    from gearlang.analysis import deadline
    from gearlang.analysis.kinematics.closure import Closure
    from gearlang.analysis.kinematics.graph import build_graph
    from gearlang.frontend import compile_file

    spec = Path(__file__).resolve().parent.parent / "examples" / "zf_8hp.gear"
    train = compile_file(spec).model.trains[0]
    closure = Closure(build_graph(train))
    counted: list[int] = []
    real = deadline.check

    def counting() -> None:
        counted.append(1)
        real()

    import gearlang.analysis.kinematics.closure as closure_module
    import gearlang.analysis.kinematics.solutions as solutions
    saved = closure_module.check_deadline, solutions.check_deadline
    closure_module.check_deadline = solutions.check_deadline = counting
    try:
        held = [train.ground]
        first = closure.eliminate(held=held)
        first_checks = len(counted)
        second = closure.eliminate(held=held)
        second_checks = len(counted) - first_checks
    finally:
        closure_module.check_deadline, solutions.check_deadline = saved
    bodies = list(closure.graph.bodies)
    assert second is not first and first_checks > 0
    assert {b: second.form(b) for b in bodies} == {b: first.form(b) for b in bodies}
    assert second_checks == first_checks   # a budget runs out where it did
    assert len(solutions._SOLVED[closure]) == 1   # asked twice, solved once
