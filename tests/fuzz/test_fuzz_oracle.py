"""Differential fuzzing against an independent oracle (issue 13, item 1).

Random well-formed trains (tests/fuzz/train_gen.py, train_sets.py: external, internal,
rack, bevel, crossed-helical and harmonic meshes, compound bodies and idlers, stepped,
double and Ravigneaux planets, shared suns, multi-set transmissions with clutches, brakes
and states, profile shift and helix, free tooth-count params) are analysed by gearlang and
every answer is compared exactly with tests/fuzz/oracle.py, which knows only each train's
own description (Willis per mesh, Eq. 1.17-1.23; Grübler, Eq. 1.2; torque balance,
Eq. 1.24-1.32; Tredgold's bevel contact ratio). A disagreement, a wrong
over-/under-constrained verdict, an unexpected error or a crash fails the test. Train i
is `any_case(random.Random(i))`, as in `benchmarks/fuzz.py --oracle` (which runs 10,000):
seeds 0-474 and 1,000,000-1,000,024 in the gate, the same every run, in parametrised chunks
that the xdist workers share; HYPOTHESIS_PROFILE=explore starts at a fresh seed and
GEARLANG_FUZZ_EXAMPLES=N scales both tests.
"""

from __future__ import annotations

import os
import random
from fractions import Fraction

import pytest
import sympy

from tests.fuzz import oracle, oracle_loads
from tests.fuzz.harness import examples
from tests.fuzz.oracle_check import Verdict, check
from tests.fuzz.train_sets import any_case
from tests.fuzz.trains import EXTERNAL, INTERNAL, Block, Builder, Case, simple_planetary, simpson


TRAINS, FULL_TRAINS = examples(475), examples(25)
"""How many trains each differential test checks: 475 + 25, at least 500 (issue 13)."""
CHUNKS, FULL_CHUNKS = 10, 3
"""Each test's trains in as many parametrised chunks, so the xdist workers share them."""
REPORT_EVERY = 5
"""One kinematics train in REPORT_EVERY is analysed whole (the torque relations and the
instant centres too, which no comparison reads: that they do not crash); the others lean."""
FIRST = 0 if os.environ.get("HYPOTHESIS_PROFILE", "gate") != "explore" else random.SystemRandom().randrange(10**9)
"""The first train's seed: 0 in the gate (the same trains every run), fresh under
HYPOTHESIS_PROFILE=explore. Train `i` is `any_case(random.Random(FIRST + i))`, as in
benchmarks/fuzz.py --oracle, so a failing seed S reruns there with `--seed S --cases 1`."""
FULL_FIRST = FIRST + 1_000_000
"""The full analysis's trains: seeds of their own, not the kinematics test's."""


def explain(case: Case, verdict: Verdict) -> str:
    return (f"{verdict.kind} ({case.family}: {', '.join(sorted(case.tags))})\n"
            + "\n".join(verdict.problems[:12]) + f"\n--- spec ---\n{case.text}")


def _agree(seeds: range, full: bool) -> None:
    """Check the trains of `seeds`; fail with every one that disagreed, not the first only."""
    failed = []
    for seed in seeds:
        case = any_case(random.Random(seed))
        verdict = check(case, full=full, lean=not full and seed % REPORT_EVERY != 0)
        if not verdict.ok:
            failed.append(f"seed {seed}: {explain(case, verdict)}")
    assert len(seeds) > 0
    assert not failed, f"{len(failed)} of {len(seeds)} trains:\n" + "\n\n".join(failed)


def seeds(chunk: int, full: bool = False) -> range:
    """The seeds of one chunk: every CHUNKS-th train, so each chunk draws every family."""
    first, count, step = (FULL_FIRST, FULL_TRAINS, FULL_CHUNKS) if full else (FIRST, TRAINS, CHUNKS)
    return range(first + chunk, first + count, step)


@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_kinematics_agree_with_the_oracle(chunk: int) -> None:
    """Mobility, Grübler, every ratio and verdict, speeds, states, speed tables, drives."""
    _agree(seeds(chunk), full=False)


@pytest.mark.parametrize("chunk", range(FULL_CHUNKS))
def test_full_analysis_agrees_with_the_oracle(chunk: int) -> None:
    """Besides the kinematics: requirements, signed mesh powers, bevel contact ratios."""
    _agree(seeds(chunk, full=True), full=True)


def test_the_chunks_check_every_train_once() -> None:
    """The chunks partition the seeds: 475 + 25 trains in the gate, none twice, none left out."""
    for first, count, chunks, full in ((FIRST, TRAINS, CHUNKS, False), (FULL_FIRST, FULL_TRAINS, FULL_CHUNKS, True)):
        drawn = sorted(s for c in range(chunks) for s in seeds(c, full))
        assert drawn == list(range(first, first + count))
    if "GEARLANG_FUZZ_EXAMPLES" not in os.environ:
        assert (TRAINS, FULL_TRAINS) == (475, 25)


# ---------------------------------------------------------------- fixed cases
# Small trains that exercise each part of the comparison on every run, whatever the draws.

def _planetary(drive: bool = True) -> Case:
    """Seed Fig. 1.38 numbers: N_s = 30, N_r = 72, ring held: g = 30/102 = 5/17 (Eq. 1.23c)."""
    b = Builder("egt", "frame", Fraction(2))
    b.gear("sun", b.teeth("Ns", 30))
    b.carrier("arm")
    b.gear("planet", b.teeth("Np", 21), count=3)
    b.gear("annulus", b.teeth("Nr", 72), "ring")
    b.revolute(["sun", "arm", "annulus"], "frame")
    b.revolute(["planet"], "arm")
    b.mesh("sun", "planet", "external", "arm", EXTERNAL)
    b.mesh("planet", "annulus", "internal", "arm", INTERNAL)
    b.query("sun", "arm", ("annulus",))
    b.query("annulus", "arm", ("sun",))
    b.query("sun", "annulus", ("arm",))
    b.analyze(Block(("sun",), ("arm",), ("annulus",),
                    drive=("sun", Fraction(10), Fraction(2)) if drive else None), "speed, torque, power")
    return b.build("fixed")


def _simpson() -> Case:
    """examples/simpson_3speed.gear: a three-member join (Grübler -3, 6 redundant) and states
    first 12/29, second 12/17, third 1, reverse -5/12."""
    b = Builder("three_speed", "case", Fraction(2))
    b.shaft("input")
    b.shaft("output")
    sun, fc, fr, rc, rr = simpson(b, "gs", 30, 72, 72, 3)
    b.revolute(["input"], "case")
    b.join(fc, rr, "output")
    b.clutch("C1", "input", fr)
    b.clutch("C2", "input", sun)
    b.brake("B1", sun)
    b.brake("B2", rc)
    states = {"first": ("C1", "B2"), "second": ("C1", "B1"), "third": ("C1", "C2"), "reverse": ("C2", "B2")}
    b.states(states)
    b.analyze(Block(("input",), ("output",), states=tuple(states)))
    for s in states:
        b.query("input", "output", state=s)
    return b.build("fixed")


def _bevel() -> Case:
    """A 20/40 straight bevel pair at 90 deg, m = 2 mm: Tredgold's contact ratio 1.712."""
    b = Builder("bevel", "frame", Fraction(2))
    b.gear("pinion", b.teeth("Z1", 20))
    b.gear("wheel", b.teeth("Z2", 40))
    b.revolute(["pinion", "wheel"], "frame")
    b.mesh("pinion", "wheel", "bevel", "frame", EXTERNAL, "kind = bevel, shaft_angle = 90deg")
    b.desc.bevels.append(("pinion--wheel", 90))
    b.query("pinion", "wheel")
    b.analyze(Block(("pinion",), ("wheel",)))
    return b.build("fixed")


def test_oracle_against_the_textbook() -> None:
    """The oracle alone (no gearlang) reproduces the seed's hand results."""
    planetary = _planetary().desc
    assert oracle.query(planetary, oracle.Query("sun", "arm", ("annulus",))) == Fraction(5, 17)
    assert oracle.config(planetary).mobility == 2        # Eq. 1.23c: two free speeds
    assert oracle.grubler(planetary)[0] == 0              # Eq. 1.2: 3 (7 - 12 - 1) + 18, 2 redundant
    flow = oracle_loads.power_flow(planetary, planetary.blocks[0], None)
    assert flow is not None and flow.g == Fraction(5, 17) and flow.output_torque == Fraction(-34, 5)
    assert flow.meshes is not None and flow.meshes["sun--planet"].absolute == 20   # all of P_in
    desc = _simpson().desc
    assert oracle.grubler(desc)[0] == -3 and oracle.config(desc).mobility == 3
    got = {s: oracle.query(desc, oracle.Query("input", "output", (), s)) for s in desc.states}
    assert got == {"first": Fraction(12, 29), "second": Fraction(12, 17), "third": 1,
                   "reverse": Fraction(-5, 12)}
    assert oracle.bevel_contact_ratio(20, 40, 90, 0.002, 20) == pytest.approx(1.7122, abs=1e-4)
    assert oracle.bevel_contact_ratio(16, 10, 90, 0.002, 20) == pytest.approx(1.5352, abs=1e-4)


@pytest.mark.parametrize("case, full", [(_planetary, False), (_planetary, True), (_simpson, False),
                                        (_simpson, True), (_bevel, True)],
                         ids=["planetary", "planetary-full", "simpson", "simpson-full", "bevel-full"])
def test_fixed_cases_agree(case, full: bool) -> None:
    """The Willis signs, the three-member join, the mesh powers and the bevel contact ratio
    are compared on every run, not only when a draw happens to meet them."""
    c = case()
    verdict = check(c, full=full)
    assert verdict.kind == "agreed", explain(c, verdict)


# ---------------------------------------------------------------- open gearlang bugs

def test_g1_ravigneaux_with_short_planet_as_large_as_the_large_sun() -> None:
    """G1 (fixed): eliminating a free speed cancelled a coefficient of another body's form
    and left a stale `uses` entry, so a later elimination raised KeyError."""
    b = Builder("rv", "frame", Fraction(1))
    from tests.fuzz.train_gen import _ravigneaux_component
    _ravigneaux_component(b, 24, 18, 18, 21, 1)
    b.query("rv.small_sun", "rv.carrier", ("rv.ring",))
    b.analyze(Block(("rv.small_sun",), ("rv.carrier",), ("rv.ring",)))
    case = b.build("fixed")
    assert oracle.query(case.desc, case.desc.queries[0]) == Fraction(-2, 3)    # (w_ss - w_c) = (N_r/N_ss)(w_r - w_c)
    verdict = check(case)
    assert verdict.kind == "agreed", explain(case, verdict)


def test_g2_power_flow_of_a_locked_state() -> None:
    """G2 (fixed): with the input clutched to the output the balance dropped T_in (the
    output's unknown torque replaced it): T_out was 0, not -T_in/g."""
    b = Builder("two_speed", "case", Fraction(2))
    b.shaft("input")
    b.shaft("output")
    p = simple_planetary(b, "ps", 30, 72, 3)
    b.revolute(["input", "output"], "case")
    b.join("input", p["sun"])
    b.join("output", p["carrier"])
    b.brake("B", p["ring"])
    b.clutch("L", "input", "output")
    b.states({"low": ("B",), "direct": ("L",)})
    b.analyze(Block(("input",), ("output",), states=("low", "direct")))
    case = b.build("fixed")
    verdict = check(case, full=True)
    assert verdict.kind == "agreed", explain(case, verdict)


def test_g3_helical_rack_speed() -> None:
    """G3 (fixed): the rack relation used the normal module, v = m_n z w/2."""
    import gearlang

    result = gearlang.analyze("""train r {
        module 1mm
        ground bed
        gear pinion (teeth = 18, helix = 30deg, hand = right)
        rack bar (teeth = 120, helix = 30deg, hand = right)
        revolute pinion -> bed
        prismatic bar -> bed
        mesh pinion -- bar
        analyze { input pinion  output bar }
    }""")
    g = result.ratio("pinion", "bar").g
    expected = sympy.Rational(18, 2000) / sympy.cos(sympy.pi / 6)     # r = m_n z / (2 cos beta)
    pitch = next(p for p in result.train().pairs).value("pitch_radius_a")
    assert pitch == pytest.approx(float(expected), rel=1e-12)          # the pair geometry has it
    assert sympy.simplify(g - expected) == 0, f"v/w = {g}, expected {expected}"



def _g4_case(style: str) -> Case:
    """Driving `a` (5 N*m) moves only the unloaded idler `b`; `c` follows the held `h`. By
    virtual work the free speed w_b gives T_a * (-N_b/N_a) = 0 with nothing to balance it:
    no equilibrium, so `drive-mismatch` (Eq. 1.24-1.26). `style`: N_a = 25 as a literal or
    as a free param."""
    b = Builder("t", "frame", Fraction(1))
    b.gear("b", b.teeth("Nb", 20))
    b.gear("a", b.teeth("Na", 25, style))
    b.gear("c", b.teeth("Nc", 30))
    b.gear("h", b.teeth("Nh", 40))
    b.revolute(["b", "a", "c", "h"], "frame")
    b.mesh("b", "a", "external", "frame", EXTERNAL)
    b.mesh("c", "h", "external", "frame", EXTERNAL)
    b.analyze(Block(("a",), ("c",), ("h",), drive=("a", Fraction(10), Fraction(5))))
    return b.build("fixed")


def _errors(case: Case) -> set[str]:
    from gearlang.analysis.api import analyze_model
    from gearlang.frontend import compile_text

    compilation = compile_text(case.text, "<g4>")
    assert compilation.model is not None
    result = analyze_model(compilation.model)
    return {d.code for d in [*compilation.diagnostics, *result.diagnostics] if d.severity.value == "error"}


def test_g4_numeric_twin_is_diagnosed() -> None:
    """The oracle finds no torque balance; gearlang says `drive-mismatch` with N_a = 25."""
    case = _g4_case("literal")
    assert oracle.torque_balance(case.desc, case.desc.blocks[0]) is None
    assert oracle.expected_errors(case.desc) == {"drive-mismatch"}
    assert _errors(case) == {"drive-mismatch"}
    assert check(case).kind == "agreed"


def test_g4_free_teeth_drive_torque_without_balance() -> None:
    """G4 (fixed; found by the 10k oracle run of 20 December 2026, seed 100758, a strain-wave
    train): with N_a a free param the same train passed clean and reported 50 W into `a`,
    none out; sympy.solve had dropped T_a*(-20/N_a) = 0, which holds no unknown torque."""
    case = _g4_case("symbol")
    assert _errors(case) == {"drive-mismatch"}
    assert check(case).kind == "agreed"


def test_g6_chain_rings_clear_their_pinions() -> None:
    """G6 (the generator's; found by the 10k oracle run of 21 December 2026, seed 107990): a
    chain drew a 23-tooth pinion in a 39-tooth ring, 16 more, which trims (gearlang's
    `internal-interference` was right). Chains now draw rings 19-60 teeth more than their
    pinion; the seed's train agrees in the full analysis (where the run met it: every tenth
    seed is analysed in full), and no chain of 300 seeds draws fewer."""
    case = any_case(random.Random(107990))
    verdict = check(case, full=True)
    assert "internal" in case.tags and verdict.kind == "agreed", explain(case, verdict)
    from tests.fuzz.train_gen import chain
    for seed in range(300):
        desc = chain(random.Random(seed)).desc
        for m in desc.meshes:
            a, b = desc.gears[m.a], desc.gears[m.b]
            if m.kind == "internal" and m.carrier == desc.ground:
                ring, pinion = (a, b) if a.kind == "internal" else (b, a)
                assert ring.teeth - pinion.teeth >= 19, (seed, m.name)
