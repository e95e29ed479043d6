"""`require` statements through the whole pipeline (front end, kinematics, constraints,
pair geometry); expected values derived by hand in each test."""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

import pytest
import sympy

from gearlang.analysis.api import analyze
from gearlang.analysis.requirements import RequirementResult, evaluate
from gearlang.model import Measure, Requirement
from gearlang.source import builtin_span
from tests.modelkit import planetary


def planetary_spec(requires: str, planets: int = 3, ns: str = "30", extra: str = "",
                   module: str = "module 2mm", drive: str = "") -> str:
    return f"""
import std.tooth_systems.iso53
param Ns = {ns} "sun teeth"
train egt {{
    tooth_system iso53
    {module}
    ground  frame
    gear    sun     (teeth = Ns)
    carrier arm
    gear    planet  (teeth = 21) x {planets}
    ring    annulus (teeth = Ns + 42)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    {extra}
    analyze {{ input sun  output arm  held annulus {drive} }}
    {requires}
}}
"""


def run(text: str):
    result = analyze(text)
    codes = [d.code for d in result.diagnostics]
    train = result.trains[0] if result.trains else None
    return result, train, codes


def diag(result, code):
    found = [d for d in result.diagnostics if d.code == code]
    assert found, [d.code for d in result.diagnostics]
    return found[0]


# ---------------------------------------------------------------- comparisons

def test_ratio_that_holds():
    # Ring held: g = N_s / (N_s + N_r) = 30/102 = 5/17 (Willis relative to the arm).
    result, train, codes = run(planetary_spec("require ratio(sun -> arm, held = [annulus]) == 5/17"))
    (req,) = train.requirements
    assert req.satisfied is True and req.measured == sympy.Rational(5, 17)
    assert "requirement-failed" not in codes
    assert req.to_json()["measured"] == {"exact": "5/17", "float": pytest.approx(5 / 17)}


def test_ratio_that_fails_names_the_measured_value():
    result, train, codes = run(planetary_spec("require ratio(sun -> arm, held = [annulus]) == 1/3"))
    d = diag(result, "requirement-failed")
    assert d.severity.value == "error"
    assert "5/17" in d.label and "== 1/3" in d.notes[0]
    assert d.span.text.startswith("require ratio")


@pytest.mark.parametrize("bound, ok", [("0.3 +- 0.01", True), ("0.3 +- 0.005", False)])
def test_tolerance_is_absolute(bound, ok):
    # |5/17 - 3/10| = 1/170 = 0.00588: within 0.01, outside 0.005.
    _, train, _ = run(planetary_spec(f"require ratio(sun -> arm, held = [annulus]) == {bound}"))
    assert train.requirements[0].satisfied is ok


def test_reduction_and_mobility_and_inequalities():
    # i = 17/5 = 3.4; the planetary has mobility 2 (Eq. 1.2 with one redundant-free planet set).
    _, train, codes = run(planetary_spec("require reduction(sun -> arm, held = [annulus]) > 3.39\n"
                                         "require reduction(sun -> arm, held = [annulus]) <= 3.4\n"
                                         "require mobility == 2"))
    assert [r.satisfied for r in train.requirements] == [True, True, True]


def test_center_distance_in_metres():
    # Module 2 mm: a = 2*(30 + 21)/2 = 51 mm.
    _, train, _ = run(planetary_spec("require center_distance(sun -- planet) == 51mm\n"
                                     "require contact_ratio(sun -- planet) >= 1.2"))
    assert [r.satisfied for r in train.requirements] == [True, True]
    assert train.requirements[0].measured == sympy.Rational(51, 1000)


def test_speed_from_the_drive():
    # 1000 rpm on the sun, ring held: the arm turns at 1000*5/17 = 294.1 rpm.
    _, train, _ = run(planetary_spec("require speed(arm) >= 294rpm\nrequire speed(arm) < 295rpm",
                                     drive="drive sun = 1000rpm, 10N*m"))
    assert [r.satisfied for r in train.requirements] == [True, True]
    assert train.requirements[0].measured == sympy.Rational(5, 17) * 1000 * 2 * sympy.pi / 60


TWO_BLOCKS = """
train t {
    module 2mm
    ground frame
    gear a (teeth = 20)
    gear b (teeth = 40)
    gear c (teeth = 30)
    revolute a, b, c -> frame
    mesh a -- b
    mesh b -- c
    analyze { input a  output b  drive a = 10rad/s, 1N*m }
    analyze { input c  output b  drive c = 30rad/s, 1N*m }
    REQUIRES
}
"""


def test_speed_of_several_blocks_is_each_blocks_own_question():
    # Block 1 drives a at 10 rad/s: w_b = -10*20/40 = -5. Block 2 drives c at 30 rad/s:
    # w_b = -30*30/40 = -45/2, and T_b = -T_c w_c/w_b = -30/(-45/2) = 4/3 N*m (virtual work).
    # `block = K` picks one; without it the two answers disagree: an error, not block 1's.
    _, train, codes = run(TWO_BLOCKS.replace("REQUIRES", "require speed(b, block = 1) == -5rad/s\n"
                                             "require speed(b, block = 2) == -22.5rad/s\n"
                                             "require torque(b, block = 2) == 4/3 * 1N*m"))
    assert [r.satisfied for r in train.requirements] == [True, True, True]
    assert train.requirements[1].measured == sympy.Rational(-45, 2)
    result, train, codes = run(TWO_BLOCKS.replace("REQUIRES", "require speed(b) == -5rad/s"))
    d = diag(result, "requirement-unavailable")
    assert d.severity.value == "error" and "block 1: -5, block 2: -45/2" in d.message
    assert d.help == "say which question: `speed(b, block = 2)`"
    assert train.requirements[0].satisfied is not True


def test_speed_asked_of_a_block_without_drives_is_an_error():
    result, _, _ = run(TWO_BLOCKS.replace("REQUIRES", "require speed(b, block = 3) == 1rad/s"))
    assert "no `analyze` block 3" in diag(result, "requirement-unavailable").message


def test_blocks_that_agree_need_no_block_option():
    # Both blocks drive a at 10 rad/s: w_c = -10*20/30 = -20/3 either way.
    text = TWO_BLOCKS.replace("input c  output b  drive c = 30rad/s", "input a  output c  drive a = 10rad/s")
    _, train, _ = run(text.replace("REQUIRES", "require speed(b) == -5rad/s"))
    assert train.requirements[0].satisfied is True


def test_plain_expression_requirement_of_the_harmonic_component():
    ok = """
import std.harmonic.harmonic_drive
train t {
    ground frame
    set hd = harmonic_drive(flex = 200, spline = SPLINE)
}
"""
    _, train, codes = run(ok.replace("SPLINE", "202"))
    assert [r.satisfied for r in train.requirements] == [True]
    result, train, codes = run(ok.replace("SPLINE", "203"))
    assert [r.satisfied for r in train.requirements] == [False]
    assert "requirement-failed" in codes and "harmonic-teeth" in codes


# ---------------------------------------------------------------- checks

def test_named_check_passes_and_fails():
    _, train, _ = run(planetary_spec("require planets_evenly_spaced\nrequire coaxial\nrequire planet_clearance"))
    assert [r.satisfied for r in train.requirements] == [True, True, True]
    # 4 planets: 102/4 is not an integer.
    result, train, codes = run(planetary_spec("require planets_evenly_spaced", planets=4))
    assert train.requirements[0].satisfied is False
    assert "planet-spacing" in codes and "requirement-failed" in codes
    failed = diag(result, "requirement-failed")
    assert (failed.message, failed.label) == ("requirement `planets_evenly_spaced` does not hold",
                                              "this check fails")
    # labelled, by name, where each gear of the failed condition has its teeth written
    assert [(label.span.text, label.message) for label in failed.labels] == [
        ("Ns", "`sun`"), ("21", "`planet`"), ("Ns + 42", "`annulus`")]



PLACED = """train t {
    module 2mm
    ground frame
    gear sun (teeth = 30)
    carrier arm
    gear p1 (teeth = 21)
    gear p2 (teeth = 21)
    gear p3 (teeth = 21)
    ring annulus (teeth = 72)
    revolute sun, arm, annulus -> frame
    revolute p1 -> arm at (51mm, 0mm)
    revolute p2 -> arm at (0mm, 51mm)
    revolute p3 -> arm at (-51mm, 0mm)
    mesh sun -- p1
    mesh sun -- p2
    mesh sun -- p3
    mesh p1 -- annulus
    mesh p2 -- annulus
    mesh p3 -- annulus
    analyze { input sun  output arm  held annulus }
    require planets_evenly_spaced
}
"""


def test_placed_planets_that_miss_the_teeth_are_labelled_where_they_are_placed():
    # p2 at 90 deg: 90/360 (30 + 72) = 25.5 tooth phases, not whole (Eq. 1.27-1.28); the
    # failed condition's places are the planets' declarations, not gears' teeth
    result, train, codes = run(PLACED)
    assert train.requirements[0].satisfied is False and "planet-spacing" in codes
    failed = diag(result, "requirement-failed")
    assert [(label.span.text, label.message) for label in failed.labels] == [
        ("p1", "involved here"), ("p2", "involved here"), ("p3", "involved here")]
    # the help gives the nearest good angles for p2: 25 and 26 phases of 360/102 deg
    spacing_help = diag(result, "planet-spacing").help
    places = [f"`revolute p2 -> arm at ({51 * math.cos(math.radians(k * 360 / 102)):.6f}mm, "
              f"{51 * math.sin(math.radians(k * 360 / 102)):.6f}mm)` ({k * 360 / 102:.6g} deg)" for k in (25, 26)]
    assert spacing_help == (f"move `p2` to {places[0]} or {places[1]} (whole "
                            f"multiples of 360/(30 + 72) = {360 / 102:.6g} deg from `p1`)")
    moved = PLACED.replace("at (0mm, 51mm)", "at (%.12fmm, %.12fmm)" % (
        51 * math.cos(math.radians(25 * 360 / 102)), 51 * math.sin(math.radians(25 * 360 / 102))))
    assert run(moved)[1].requirements[0].satisfied is True

def test_no_undercut():
    # ISO 53 at 20 deg: z_min = 2/sin^2(20deg) = 17.1, so a 12-tooth sun is undercut.
    _, train, _ = run(planetary_spec("require no_undercut"))
    assert train.requirements[0].satisfied is True
    result, train, codes = run(planetary_spec("require no_undercut(sun)", ns="12"))
    assert train.requirements[0].satisfied is False
    failed = diag(result, "requirement-failed")
    assert [(label.span.text, label.message) for label in failed.labels] == [("Ns", "`sun` is undercut")]


# ---------------------------------------------------------------- unknown names, missing analyses

def test_unknown_measure_suggests_the_near_name():
    result, train, codes = run(planetary_spec("require ratoi(sun -> arm) == 1"))
    d = diag(result, "unknown-measure")
    assert d.help == "did you mean `ratio`?"


def test_unknown_check_suggests_the_near_name():
    result, _, _ = run(planetary_spec("require planets_evenly_spacd"))
    assert diag(result, "unknown-check").help.startswith("did you mean `planets_evenly_spaced`")


def test_contact_ratio_without_a_module_is_unavailable():
    result, train, codes = run(planetary_spec("require contact_ratio(sun -- planet) >= 1.2", module=""))
    d = diag(result, "requirement-unavailable")
    assert d.severity.value == "warning"
    assert train.requirements[0].satisfied is None


def test_free_parameter_leaves_the_requirement_undecided():
    spec = planetary_spec("require ratio(sun -> arm, held = [annulus]) == 5/17").replace(
        'param Ns = 30 "sun teeth"', 'param Ns "sun teeth"')
    result, train, codes = run(spec)
    assert train.requirements[0].satisfied is None
    assert diag(result, "requirement-undecided").severity.value == "warning"


def test_evaluate_without_an_analysis():
    # The constraint checks need no kinematics; a ratio says which analysis is missing.
    train = planetary(30, 21, 72, 3).build()
    span = builtin_span()
    requirements = (Requirement("check", None, None, None, None, "planets_evenly_spaced", (), span),
                    Requirement("compare", Measure("ratio", ("sun", "arm"), (), span), "==",
                                sympy.Rational(5, 17), None, None, (), span))
    results, diagnostics = evaluate(dataclasses.replace(train, requirements=requirements), None)
    assert [r.satisfied for r in results] == [True, None]
    assert [d.code for d in diagnostics] == ["requirement-unavailable"]
    assert all(isinstance(r, RequirementResult) for r in results)
    assert set(results[0].to_json()) >= {"requirement", "kind", "measured", "satisfied", "detail"}


def test_ratio_of_a_two_dof_train_cannot_be_measured():
    # Nothing held: sun and arm are two of three free members of a 2-dof train.
    result, train, codes = run(planetary_spec("require ratio(sun -> arm) == 1"))
    d = diag(result, "requirement-unavailable")
    assert d.severity.value == "error"
    assert train.requirements[0].satisfied is None


def test_circulating_power_measure():
    # One-planet Fergusson, ring 1 held: the absolute mesh powers never exceed the input
    # (P_max/P_in = 1), but for the example's teeth (Ns 18, Nr1 72, Nr2 75; the derivation is
    # tests/test_power.py's) the ring-1 mesh takes T_r1 = 124 T_s against w_a = w_s/5: it
    # rolls 124/5 of the input power relative to the arm. The measure reads the larger, as the `circulating-power` note does.
    text = open(__import__("pathlib").Path(__file__).resolve().parents[1] / "examples" / "seed" /
                "fergusson.gear").read()
    text = text.replace("require planets_evenly_spaced", "require circulating_power <= 1")
    _, train, codes = run(text)
    assert [r.satisfied for r in train.requirements] == [False, True]
    assert train.requirements[0].measured == sympy.Rational(124, 5)


def test_lengths_show_in_millimetres_in_json():
    _, train, _ = run(planetary_spec("require center_distance(sun -- planet) == 51mm +- 0.01mm"))
    data = train.requirements[0].to_json()
    assert data["unit"] == "mm"
    assert data["measured"] == {"exact": "51", "float": 51.0}
    assert data["tolerance"]["float"] == pytest.approx(0.01)
    assert "51 mm" in train.requirements[0].detail


def test_huge_bound_is_decided_from_a_numeric_value():
    # Fuzz finding H16: simplifying (contact ratio surd) - 2^1000 took minutes (the front end now
    # refuses numbers over 30 digits; 2^90 keeps the point): its sign is plain from 30 digits.
    # Equal exact values still go through exact algebra.
    _, train, _ = run(planetary_spec("require contact_ratio(sun -- planet) >= 2^90\n"
                                     "require contact_ratio(sun -- planet) < 2^90\n"
                                     "require ratio(sun -> arm, held = [annulus]) == 10/34"))
    assert [r.satisfied for r in train.requirements] == [False, True, True]


def test_a_component_requirement_checks_its_own_instance():
    # Issue 11, item 4. (30 + 72)/3 = 34 is whole: three planets space evenly in `good`;
    # (30 + 72)/4 = 51/2 is not: four do not in `bad` (Eq. 1.28). Each instance's
    # `require planets_evenly_spaced` (written in the stdlib component) is about its own
    # planets: one failure, naming `bad` and pointing at its `set` line.
    text = ("import std.planetary.simple_planetary\ntrain t {\n    module 2mm\n    ground frame\n"
            "    set good = simple_planetary(30, 72, planets = 3)\n"
            "    set bad = simple_planetary(30, 72, planets = 4)\n}\n")
    result = analyze(text)
    failed = [d for d in result.diagnostics if d.code == "requirement-failed"]
    assert len(failed) == 1, [d.message for d in failed]
    assert "`bad`" in failed[0].message and "`good`" not in failed[0].message
    origins = [l.span for l in failed[0].labels if l.message == "in the component instance made here"]
    assert [s.source.line_text(s.line).strip() for s in origins] == [
        "set bad = simple_planetary(30, 72, planets = 4)"]
    by_instance = {r.instance: r.satisfied for r in result.trains[0].requirements}
    assert by_instance == {"good": True, "bad": False}
    assert Fraction(30 + 72, 3).denominator == 1 and Fraction(30 + 72, 4).denominator == 2
    assert result.trains[0].requirements[1].to_json()["instance"] == "bad"


def test_an_unavailable_contact_ratio_says_why() -> None:
    """With free tooth counts it said "module or tooth system missing" beside `module 2mm`
    (a review, H35): now it names the params."""
    from gearlang.analysis.api import analyze_compilation
    from gearlang.frontend import compile_text

    text = ('param Z1 "driver"\nparam Z2 "driven"\ntrain t {\n    module 2mm\n    ground frame\n'
            "    gear a (teeth = Z1)\n    gear b (teeth = Z2)\n    revolute a, b -> frame\n    mesh a -- b\n"
            "    require contact_ratio(a -- b) >= 1.2\n}\n")
    (found,) = [d for d in analyze_compilation(compile_text(text, "r.gear")).diagnostics
                if d.code == "requirement-unavailable"]
    assert "depend on Z1, Z2" in found.message and "module" not in found.message


RACK_RATIO = """
train drive {
    module 2mm
    face_width 20mm
    ground frame
    gear pinion (teeth = 18)
    rack bar (teeth = 10)
    revolute pinion -> frame
    prismatic bar -> frame
    mesh pinion -- bar
    analyze { input pinion output bar }
    require REQUIREMENT
}
"""


@pytest.mark.parametrize("requirement, holds", [
    ("ratio(pinion -> bar) == 18mm", True),           # g = v/w = r = m z / 2 = 18 mm (per rad)
    ("ratio(pinion -> bar) == 1.8cm +- 0.001mm", True),
    ("ratio(pinion -> bar) == 17mm", False),
    ("ratio(bar -> pinion) == 1/18mm", True),         # the rack driving: w/v = 1/r
    ("i(pinion -> bar) == 1/18mm", True),
    ("i(bar -> pinion) == 18mm", True),
])
def test_a_pinion_and_rack_ratio_is_a_length(requirement: str, holds: bool) -> None:
    """A pinion turning a rack moves it r per radian: its ratio is a length (or, the rack
    driving, a length's inverse), compared with one and shown in mm; by hand r = 18 mm.
    A bare number or the wrong kind is a unit-mismatch whose help is the right kind."""
    result = analyze(RACK_RATIO.replace("REQUIREMENT", requirement))
    (req,) = result.trains[0].requirements
    assert req.satisfied is holds, req.detail
    if not holds:
        assert "measured 18 mm, required == 17 mm" in req.detail
        assert req.to_json()["measured"]["exact"] == "18" and req.to_json()["unit"] == "mm"


@pytest.mark.parametrize("requirement, hint", [("ratio(pinion -> bar) == 18", "`18mm`"),
                                               ("i(pinion -> bar) == 18mm", "`18/mm`")])
def test_a_pinion_and_rack_ratio_against_the_wrong_kind_is_a_unit_mismatch(requirement: str, hint: str) -> None:
    from gearlang.frontend import compile_text

    compilation = compile_text(RACK_RATIO.replace("REQUIREMENT", requirement), "rack.gear")
    (mismatch,) = [d for d in compilation.diagnostics if d.code == "unit-mismatch"]
    assert hint in (mismatch.help or "")
    fixed = RACK_RATIO.replace("REQUIREMENT", requirement.split("==")[0] + "== " + hint.strip("`"))
    assert not compile_text(fixed, "rack.gear").diagnostics.has_errors


def test_a_rack_is_never_undercut() -> None:
    """Undercut is the generating rack cutting into a gear's flanks (z < z_min); a rack's
    flanks are straight and its tooth count is its length, so only the pinion can warn:
    18 teeth at 20 deg (z_min = 17.1) does not, and no rack length does."""
    for teeth in (3, 10, 50):
        result = analyze(RACK_RATIO.replace("REQUIREMENT", "ratio(pinion -> bar) == 18mm")
                         .replace("teeth = 10", f"teeth = {teeth}"))
        assert not [d for d in result.diagnostics if d.code == "undercut"], teeth


def test_a_measure_inside_arithmetic_is_named_a_measure() -> None:
    """`require teeth(b)/2 >= 30` is refused as before, but the message says `teeth` is a
    measure (not 'no function named teeth'), and the fix it suggests compiles and holds."""
    from gearlang.frontend import compile_text

    spec = ("train t {\n    module 1mm\n    ground frame\n    gear a (teeth = 20)\n    gear b (teeth = 40)\n"
            "    revolute a, b -> frame\n    mesh a -- b\n    require REQ\n}\n")
    (d,) = [d for d in compile_text(spec.replace("REQ", "teeth(b)/2 >= 20"), "t.gear").diagnostics
            if d.severity.value == "error"]
    assert d.code == "unknown-function" and "`teeth` is a measure" in d.message
    assert "`teeth(b)` alone" in (d.help or "")
    (req,) = analyze(spec.replace("REQ", "teeth(b) >= 40")).trains[0].requirements
    assert req.satisfied is True
