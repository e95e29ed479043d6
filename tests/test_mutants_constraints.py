"""Tests that kill surviving mutants of analysis/constraints (docs/reliability.md, mutation
testing), each against a value worked by hand from the textbook's conditions (Eq. 1.27-1.28)."""

from __future__ import annotations

import re
from pathlib import Path

import sympy

from gearlang.analysis.constraints.conditions import check_train
from gearlang.frontend import compile_text


def _train(body: str):
    compilation = compile_text("train t {\n    module 2mm\n    ground frame\n" + body + "\n}\n", "t.gear")
    assert compilation.model is not None, [d.message for d in compilation.diagnostics]
    return compilation.model.trains[0]


def test_a_ring_declared_gear_names_the_coaxial_tooth_sum() -> None:
    """docs/errors/constraints.md's `wrong_kind_of_ring`: as a ring the annulus would close
    N_r = N_s + 2 N_p (Eq. 1.27), 72 = 30 + 2*21 by hand, so the detail states those
    numbers and the hint the ring declaration with 72 teeth."""
    train = _train("""    gear sun (teeth = 30)
    carrier arm
    gear planet (teeth = 21) x 3
    gear annulus (teeth = 72)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus""")
    results, diagnostics = check_train(train)
    (coaxial,) = [r for r in results if r.code == "coaxial"]
    assert coaxial.satisfied is False
    assert coaxial.detail.endswith("as an internal gear it would be: 72 = 30 + 2*21")
    assert coaxial.hint == "an internal gear is a `ring`: declare it `ring annulus (teeth = 72)`"
    assert coaxial.relation == sympy.Eq(sympy.Symbol("N_annulus", positive=True),
                                        sympy.Symbol("N_sun", positive=True)
                                        + 2 * sympy.Symbol("N_planet", positive=True))
    assert [d.code for d in diagnostics if d.code == "coaxial"] == ["coaxial"]


def test_single_planets_on_two_carriers_are_not_twins() -> None:
    """Two simple sets, each with one planet declared without `x n` on its own carrier
    (sun 20, planet 20, ring 60 and sun 21, planet 20, ring 61: N_r = N_s + 2 N_p both).
    A lone planet has no neighbour to be spaced from or to clear (Eq. 1.27-1.28 need n >= 2
    planets on one carrier), so the only conditions are the two coaxial ones."""
    train = _train("""    gear s1 (teeth = 20)
    gear p1 (teeth = 20)
    ring r1 (teeth = 60)
    carrier c1
    gear s2 (teeth = 21)
    gear p2 (teeth = 20)
    ring r2 (teeth = 61)
    carrier c2
    revolute s1, c1, r1, s2, c2, r2 -> frame
    revolute p1 -> c1
    revolute p2 -> c2
    mesh s1 -- p1
    mesh p1 -- r1
    mesh s2 -- p2
    mesh p2 -- r2""")
    results, diagnostics = check_train(train)
    assert [(r.code, r.satisfied, r.gears) for r in results] == [
        ("coaxial", True, ("s1", "p1", "p1", "r1")), ("coaxial", True, ("s2", "p2", "p2", "r2"))]
    assert diagnostics == []


THEORY = Path(__file__).resolve().parents[1] / "docs" / "theory.md"


def test_every_condition_cites_an_equation_of_the_theory() -> None:
    """Each condition of a three-planet simple set (sun 30, planet 21, ring 72) names its
    equation as the reports print it, `Eq. 1.N` or `Eq. 1.N-1.M`, and only equations that
    docs/theory.md (the textbook summary) has."""
    train = _train("""    gear sun (teeth = 30)
    carrier arm
    gear planet (teeth = 21) x 3
    ring annulus (teeth = 72)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus""")
    results, _ = check_train(train)
    known = set(re.findall(r"Eq\. (1\.\d+)", THEORY.read_text(encoding="utf-8")))
    assert {"coaxial", "planet-spacing", "planet-clearance"} <= {r.code for r in results}
    for result in results:
        cited = re.fullmatch(r"Eq\. (1\.\d+)(?:-(1\.\d+))?", result.equation)
        assert cited is not None, (result.code, result.equation)
        assert {c for c in cited.groups() if c} <= known, (result.code, result.equation)


def test_three_rings_on_one_planet_each_meet_the_first_at_every_planet() -> None:
    """One planet body of 27 teeth, 3 of them on `arm`, meshes three rings (Fergusson's
    paradox, seed Fig. 1.40, with a third ring). A planet copy k sits at 2 pi k/3; to mesh
    ring1 and ring j at once its tooth phases must repeat at every copy, so by hand
    (N_rj - N_r1)/n must be whole for every second ring: (76 - 72)/3 = 4/3 (ring2 fails)
    and (78 - 72)/3 = 2 (ring3 fits). The condition holds both rings, and its error says
    what cannot mesh."""
    train = _train("""    gear sun (teeth = 18)
    carrier arm
    gear planet (teeth = 27) x 3
    ring ring1 (teeth = 72)
    ring ring2 (teeth = 76)
    ring ring3 (teeth = 78)
    revolute sun, arm, ring1, ring2, ring3 -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- ring1
    mesh planet -- ring2
    mesh planet -- ring3""")
    results, diagnostics = check_train(train)
    (fergusson,) = [r for r in results if r.code == "fergusson-assembly"]
    assert fergusson.satisfied is False
    assert {"ring1", "ring2", "ring3"} <= set(fergusson.gears)
    whole = set(fergusson.exact.args) if isinstance(fergusson.exact, sympy.And) else {fergusson.exact}
    assert {c.args[0] for c in whole} == {sympy.Rational(4, 3), sympy.Integer(2)}
    (error,) = [d for d in diagnostics if d.code == "fergusson-assembly"]
    assert error.message == "3 identical planets cannot mesh all three rings of `arm`"
    assert error.severity.value == "error" and error.notes == (fergusson.detail,)


def test_the_clearance_condition_in_symbols_is_chord_against_tip_diameter() -> None:
    """Neighbouring planets clear when the chord between their centres beats the tip
    diameter (Eq. 1.27's companion): 2 a sin(pi/n) > 2 r_a, with a = (N_s + N_p) m/2 and
    r_a = N_p m/2 + m (ISO 53 addendum, no shift). Module 2 mm, in metres:
    lhs = (N_s + N_p) sin(pi/n)/500, rhs = N_p/500 + 1/250; at 30, 21 and n = 3 the chord
    51 sqrt(3) mm beats 46 mm."""
    from gearlang.analysis.constraints.assembly import COUNT

    train = _train("""    gear sun (teeth = 30)
    carrier arm
    gear planet (teeth = 21) x 3
    ring annulus (teeth = 72)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus""")
    results, _ = check_train(train)
    (clear,) = [r for r in results if r.code == "planet-clearance"]
    n_s, n_p = sympy.Symbol("N_sun", positive=True), sympy.Symbol("N_planet", positive=True)
    assert isinstance(clear.relation, sympy.StrictGreaterThan)
    assert sympy.simplify(clear.relation.lhs - (n_s + n_p) * sympy.sin(sympy.pi / COUNT) / 500) == 0
    assert sympy.simplify(clear.relation.rhs - (n_p / 500 + sympy.Rational(1, 250))) == 0
    assert sympy.simplify(clear.exact.lhs - 51 * sympy.sqrt(3) / 1000) == 0 and clear.satisfied is True
