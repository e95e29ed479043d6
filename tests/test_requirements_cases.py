"""`require` cases of gearlang/analysis/requirements.py that tests/test_requirements.py
leaves out: `teeth(G)`, relative tolerances, exact ties at an inequality, `speed(B)`
without drives or with a block that has none, `no_undercut` of named gears, checks that
find nothing to check, `circulating_power` of a fixed-axis train, a centre distance with
no module, a check in a component instance, and the measure `evaluate` cannot read.
Each expected value is worked out by hand in the test."""

from __future__ import annotations

import dataclasses

import pytest
import sympy

from gearlang.analysis.api import analyze
from gearlang.analysis.requirements import evaluate
from gearlang.frontend import compile_text
from gearlang.model import Measure, Requirement

R = sympy.Rational

PAIR = """
train t {{
    {module}
    ground frame
    gear a (teeth = {za})
    gear b (teeth = 40)
    revolute a -> frame
    revolute b -> frame
    mesh a -- b
    analyze {{ input a  output b {drive} }}
    {req}
}}
"""
REQUIRE_LINE = 11   # the line of `{req}` in PAIR (the text starts with a newline)


def run(req: str, module: str = "module 2mm", drive: str = "", za: int = 20):
    """The train's requirement results and its requirement diagnostics."""
    result = analyze(PAIR.format(module=module, drive=drive, req=req, za=za))
    found = [d for d in result.diagnostics if d.code.startswith("requirement")]
    return result.trains[0].requirements, found


def located(diagnostic) -> tuple[str, str, int, int]:
    return (diagnostic.code, diagnostic.severity.value, diagnostic.span.line, diagnostic.span.column)


def test_teeth_of_a_gear_is_its_count() -> None:
    (req,), found = run("require teeth(b) == 40")
    assert req.satisfied is True and req.measured == 40 and found == []


def test_teeth_of_a_body_without_gears_asks_for_a_gear() -> None:
    # the ground carries no gear: `teeth(frame)` cannot pick one
    (req,), (d,) = run("require teeth(frame) == 40")
    assert req.satisfied is None
    assert located(d) == ("requirement-unavailable", "error", REQUIRE_LINE, 5)
    assert "`frame` carries 0 gears" in d.message


@pytest.mark.parametrize("bound, tolerance, holds", [
    # g = -20/40 = -1/2 (Eq. 1.1); `+- P%` is P/100 of |right|:
    ("-0.5 +- 0.2%", R(1, 1000), True),          # 0.002 * 0.5 = 1/1000 >= |0| = 0
    ("-0.499 +- 0.1%", R(499, 1000000), False),  # |-1/2 + 499/1000| = 1/1000 > 499/10^6
    ("-0.499 +- 0.2%", R(998, 1000000), False),  # 1/1000 > 998/10^6, just outside
    ("-0.499 +- 0.3%", R(1497, 1000000), True),  # 1/1000 <= 1497/10^6
])
def test_relative_tolerance_is_a_share_of_the_required_value(bound: str, tolerance: sympy.Rational,
                                                             holds: bool) -> None:
    (req,), found = run(f"require ratio(a -> b) == {bound}")
    assert req.measured == R(-1, 2)
    assert req.tolerance == tolerance
    assert req.satisfied is holds
    share = bound.split("+- ")[1]
    assert f"({share})" in req.detail
    assert [d.code for d in found] == ([] if holds else ["requirement-failed"])


@pytest.mark.parametrize("op, holds", [("<=", True), (">=", True), ("<", False), (">", False),
                                       ("!=", False), ("==", True)])
def test_an_exact_tie_decides_each_inequality(op: str, holds: bool) -> None:
    # g is exactly -1/2: the margin is 0, which the non-strict comparisons accept and the
    # strict ones refuse, exactly (no float near-tie)
    (req,), found = run(f"require ratio(a -> b) {op} -1/2")
    assert req.satisfied is holds
    assert [d.code for d in found] == ([] if holds else ["requirement-failed"])


def test_speed_needs_a_drive() -> None:
    (req,), (d,) = run("require speed(b) == 1rpm")
    assert req.satisfied is None
    assert located(d) == ("requirement-unavailable", "warning", REQUIRE_LINE, 5)
    assert d.help is not None and "drive" in d.help


def test_speed_of_a_block_without_drives_is_an_error() -> None:
    (req,), (d,) = run("require speed(b, block = 3) == 1rpm", drive="drive a = 100rpm, 1N*m")
    assert located(d) == ("requirement-unavailable", "error", REQUIRE_LINE, 5)
    assert "no `analyze` block 3" in d.message


def test_speed_from_the_drive_is_exact() -> None:
    # w_b = -20/40 * 100 rpm = -50 rpm = -50 pi/30 rad/s = -5 pi/3
    (req,), found = run("require speed(b) == -50rpm", drive="drive a = 100rpm, 1N*m")
    assert req.measured == -5 * sympy.pi / 3 and req.satisfied is True and found == []


@pytest.mark.parametrize("names, holds", [("(a)", False), ("(b)", True), ("", False)])
def test_no_undercut_checks_the_gears_it_names(names: str, holds: bool) -> None:
    # a full-depth 20 deg pinion undercuts below z_min = 2/sin^2(20 deg) = 17.1 teeth:
    # 12 teeth do, 40 do not
    z_min = 2 / sympy.sin(sympy.pi / 9) ** 2
    assert 12 < z_min < 40
    (req,), found = run(f"require no_undercut{names}", za=12)
    assert req.satisfied is holds
    if holds:
        assert found == [] and req.detail == "no gear is undercut"
    else:
        assert [located(d) for d in found] == [("requirement-failed", "error", REQUIRE_LINE, 5)]
        assert found[0].notes == ("undercut: `a`",)


def test_a_check_with_nothing_to_check_holds_and_says_so() -> None:
    (req,), found = run("require planets_evenly_spaced")
    assert req.satisfied is True and found == []
    assert req.detail.startswith("nothing to check: no planet-spacing")


def test_circulating_power_of_a_fixed_axis_train_is_unavailable() -> None:
    (req,), (d,) = run("require circulating_power < 1")
    assert located(d) == ("requirement-unavailable", "warning", REQUIRE_LINE, 5)
    assert "no circulating power" in d.message


def test_centre_distance_without_a_module_is_unavailable() -> None:
    (req,), (d,) = run("require center_distance(a -- b) == 60mm", module="")
    assert located(d) == ("requirement-unavailable", "warning", REQUIRE_LINE, 5)
    assert d.help == "give the gears a tooth size: `module 2mm` on the train"


COMPONENT = """
import std.planetary.simple_planetary
train t {
    module 1mm
    ground frame
    set front = simple_planetary(sun = 30, ring = 72, planets = PLANETS)
}
"""


@pytest.mark.parametrize("planets, holds", [(3, True), (4, False)])
def test_a_check_in_a_component_names_its_instance(planets: int, holds: bool) -> None:
    # Eq. 1.28: (N_s + N_r)/n = 102/n must be whole: 102/3 = 34 is, 102/4 = 25.5 is not
    assert (102 % planets == 0) is holds
    result = analyze(COMPONENT.replace("PLANETS", str(planets)))
    (req,) = result.trains[0].requirements
    assert req.instance == "front" and req.detail.startswith("in `front`: ")
    assert req.satisfied is holds
    failed = [d for d in result.diagnostics if d.code == "requirement-failed"]
    if holds:
        assert failed == []
    else:
        (d,) = failed
        assert "of `front` does not hold" in d.message
        # labelled at the `set` line (line 6, column 5) that made the instance
        assert (6, 5) in [(label.span.line, label.span.column) for label in d.labels]


def test_a_measure_evaluate_cannot_read_is_unknown_measure() -> None:
    # the front end refuses unknown measures (`unknown-measure` at check time); evaluate()
    # says the same for a model built without it, and keeps no result for it
    train = compile_text(PAIR.format(module="module 2mm", drive="", req="", za=20)).model.trains[0]
    span = train.span
    bad = Requirement("compare", Measure("ratoi", ("a", "b"), (), span), "==", R(-1, 2), None,
                      None, (), span)
    results, diagnostics = evaluate(dataclasses.replace(train, requirements=(bad,)), None)
    assert results == []
    assert [(d.code, d.help) for d in diagnostics] == [("unknown-measure", "did you mean `ratio`?")]


# ---------------------------------------------------------------- the front end's side
# (gearlang/semantics/requirements.py): each bad `require` ends in one located error, at
# the token the test names (its column found in the line here, 1-based).

@pytest.mark.parametrize("req, code, token", [
    ("require ratio(a -> b) == -1/2 +- -0.01", "value-out-of-range", "-0.01"),
    ("require ratio(a -> b) == -1/2 +- 2mm%", "unit-mismatch", "2mm"),
    ("require ratio(a -> b) == -1/2 +- nope", "unknown-name", "nope"),
    ("require no_undercut(nosuch)", "unknown-name", "nosuch"),
    ("require ratio(a -> b) == [1, 2]", "unit-mismatch", "[1, 2]"),
    ("require mobilty == 1", "unknown-measure", "mobilty"),
    ("require ratio(a -> nosuch) == 1", "unknown-name", "nosuch"),
    ("require ratio(a -> b, state = 1.5) == 1", "bad-value", "1.5"),
    ("require ratio(a -> b, held = [2]) == 1", "bad-value", "2]"),
    ("require ratio(a -> b, held = [nosuch]) == 1", "unknown-name", "nosuch"),
    ("require speed(b, block = nope) == 1rpm", "unknown-name", "nope"),
    ("require teeth(nosuch) == 1", "unknown-name", "nosuch"),
    ("require teeth(1/0) == 1", "division-by-zero", "0)"),
    ("require 2", "requirement-needs-comparison", "2"),
])
def test_a_bad_requirement_is_one_located_error(req: str, code: str, token: str) -> None:
    compilation = compile_text(PAIR.format(module="module 2mm", drive="", req=req, za=20))
    errors = [d for d in compilation.diagnostics if d.severity.value == "error"]
    assert [(d.code, d.span.line, d.span.column) for d in errors] == \
        [(code, REQUIRE_LINE, 5 + req.rindex(token))]
    assert errors[0].help


def test_the_misspelt_measure_is_suggested() -> None:
    compilation = compile_text(PAIR.format(module="module 2mm", drive="", req="require mobilty == 1", za=20))
    (d,) = compilation.diagnostics
    assert d.help == "did you mean `mobility`?"


def test_a_list_option_stays_a_tuple() -> None:
    # an option's list value reaches the model as an exact sympy Tuple (block = [1, 2])
    compilation = compile_text(PAIR.format(module="module 2mm", drive="",
                                           req="require speed(b, block = [1, 2]) == 1rpm", za=20))
    (req,) = compilation.model.trains[0].requirements
    assert req.left.options == (("block", sympy.Tuple(1, 2)),)
    assert req.right == sympy.pi / 30          # 1 rpm = 2 pi / 60 rad/s


@pytest.mark.parametrize("measure,column", [("teeth(b, 2)", 22), ("center_distance(a -- b, 60)", 37),
                                            ("ratio(a -> b, 3)", 27)])
def test_a_value_given_to_a_measure_by_position_is_an_error(measure: str, column: int) -> None:
    """No measure takes a value by position; it was accepted and ignored (`teeth(b, 2)`)."""
    from gearlang.frontend import compile_text
    text = ("train t {\n    module 2mm\n    ground frame\n    gear a (teeth = 20)\n    gear b (teeth = 30)\n"
            "    revolute a, b -> frame\n    mesh a -- b\n    require " + measure + " == 30\n}\n")
    found = [d for d in compile_text(text).diagnostics if d.severity.value == "error"]
    assert [(d.code, d.span.line, d.span.column) for d in found] == [("wrong-arguments", 8, column)]


# a -- b with 20 and 40 teeth, one external mesh: g = w_b / w_a = -20/40 = -1/2 and the
# reduction i = 1/g = -2 (Eq. 1.1, worked here): the help names the slip and its fix
@pytest.mark.parametrize("req, fix, says", [
    ("require ratio(a -> b) == -2", "require reduction(a -> b) == -2", "the bound fits the reduction"),
    ("require g(a -> b) <= -1.5", "require reduction(a -> b) <= -1.5", "the bound fits the reduction"),
    ("require reduction(a -> b) == -1/2 +- 1%", "require ratio(a -> b) == -1/2 +- 1%",
     "the bound fits the speed ratio"),
    ("require ratio(a -> b) == 1/2", None, "only the sign differs"),
    ("require ratio(a -> b) == 2", None, "with the other sign"),
    ("require ratio(a -> b) == 3", None, "change the spec, or the bound if it was wrong"),
])
def test_a_failed_ratio_says_when_the_bound_fits_the_reduction_or_the_other_sign(
        req: str, fix: str | None, says: str) -> None:
    _, diagnostics = run(req)
    (d,) = [d for d in diagnostics if d.code == "requirement-failed"]
    assert says in d.help
    if fix is not None:
        assert f"write `{fix.removeprefix('require ')}`" in d.help
        _, after = run(fix)
        assert not [d for d in after if d.severity.value == "error"], after


# a bound of another kind than its measure: SI values compared, so a bare 50 against a
# centre distance was 50 m and passed for this 60 mm pair (a = m (z1 + z2)/2 = 60 mm)
@pytest.mark.parametrize("req, bound, fix", [
    ("require center_distance(a -- b) <= 50", "50", "50mm"),
    ("require center_distance(a -- b) <= 50deg", "50deg", "50mm"),
    ("require teeth(a) == 20000mm", "20000mm", "20000"),
    ("require contact_ratio(a -- b) > 1mm", "1mm", "1"),
    ("require mobility == 1rpm", "1rpm", "1"),
    ("require ratio(a -> b) == -0.5rad", "-0.5rad", "-0.5"),
    ("require speed(b) == -750", "-750", "-750rpm"),
])
def test_a_bound_of_another_kind_is_a_unit_mismatch(req: str, bound: str, fix: str) -> None:
    compilation = compile_text(PAIR.format(module="module 2mm", drive="drive a = 1500rpm", req=req, za=20))
    (d,) = [d for d in compilation.diagnostics if d.code == "unit-mismatch"]
    assert (d.span.line, d.span.text) == (REQUIRE_LINE, bound)
    assert d.help.endswith(f"`{fix}`")
    fixed = PAIR.format(module="module 2mm", drive="drive a = 1500rpm", req=req.replace(bound, fix), za=20)
    assert "unit-mismatch" not in [x.code for x in compile_text(fixed).diagnostics]


def test_the_fixed_bounds_decide_as_the_numbers_say() -> None:
    # 60 mm <= 50 mm fails, == 60 mm holds; w_b = -w_a/2 = -750 rpm holds
    (r,), _ = run("require center_distance(a -- b) <= 50mm")
    assert r.satisfied is False
    (r,), _ = run("require center_distance(a -- b) == 60mm")
    assert r.satisfied is True
    (r,), _ = run("require speed(b) == -750rpm", drive="drive a = 1500rpm")
    assert r.satisfied is True


def test_a_tolerance_of_another_kind_is_a_unit_mismatch() -> None:
    # `+- 0.1` against lengths is 0.1 m: ten centimetres of slack, not a tenth of a millimetre
    compilation = compile_text(PAIR.format(module="module 2mm", drive="",
                                           req="require center_distance(a -- b) == 60.5mm +- 0.1", za=20))
    (d,) = [d for d in compilation.diagnostics if d.code == "unit-mismatch"]
    assert d.span.text == "0.1" and "`+- 0.1mm`" in d.help
    (r,), _ = run("require center_distance(a -- b) == 60.5mm +- 0.1mm")
    assert r.satisfied is False
    (r,), _ = run("require center_distance(a -- b) == 60.05mm +- 0.1mm")
    assert r.satisfied is True


@pytest.mark.parametrize("series, tolerance", [("", "[0.1mm, 0.2mm]"),
                                               ("series slack = [0.1mm, 0.2mm]\n", "slack")])
def test_a_list_as_a_tolerance_is_a_unit_mismatch(series: str, tolerance: str) -> None:
    # a tolerance is one number; a list there (written, or a series' name) was an internal
    # error, AttributeError: 'tuple' object has no attribute 'is_number' (found by mypy)
    req = f"require center_distance(a -- b) == 60mm +- {tolerance}"
    compilation = compile_text(series + PAIR.format(module="module 2mm", drive="", req=req, za=20))
    (d,) = [d for d in compilation.diagnostics if d.code == "unit-mismatch"]
    assert d.message == "a tolerance is a single value, not a list"
    assert (d.span.line, d.span.text) == (REQUIRE_LINE + series.count("\n"), tolerance)
    assert [x.code for x in compilation.diagnostics] == ["unit-mismatch"]


@pytest.mark.parametrize("measure, message, fix", [
    ("ratio(a -> b, sate = 1)", "`ratio` has no option `sate`", "did you mean `state`?"),
    ("ratio(a -> b, block = 7)", "`ratio` has no option `block`", "its options: `held`, `hold`, `state`"),
    ("teeth(b, block = 7)", "`teeth` has no option `block`", "`teeth` takes no options"),
    ("speed(b, block = 1, held = [a])", "`speed` has no option `held`", "its options: `block`, `state`"),
    ("ratio(a -> b, held = [a], held = [b])", "`held` is given twice", "give it once"),
])
def test_a_measure_option_it_does_not_read_or_reads_twice_is_an_error(measure: str, message: str, fix: str) -> None:
    # each was dropped or decided silently: `held = [a], held = [b]` held only a and passed
    text = PAIR.format(module="module 2mm", drive="drive a = 100rpm", req=f"require {measure} == 1", za=20)
    (d,) = [d for d in compile_text(text).diagnostics if d.code == "wrong-arguments"]
    assert (d.message, d.help) == (message, fix)


def test_measured_and_required_values_are_shown_in_the_units_the_spec_writes() -> None:
    # a 20:40 pair at module 2: a = 60 mm; a at 3000 rpm drives b at -1500 rpm (Eq. 1.1).
    # The report's table showed SI (3/50, -50*pi) beside a detail in mm and plain numbers.
    from gearlang.report import report

    result = analyze(PAIR.format(module="module 2mm", drive="drive a = 3000rpm, 10N*m", za=20,
                                 req="require speed(b) == -1500rpm\n    require center_distance(a -- b) == 60mm"))
    speed, centre = result.trains[0].requirements
    assert (speed.shown(speed.measured), centre.shown(centre.measured)) == ("-1500 rpm", "60 mm")
    assert speed.detail == "measured -1500 rpm, required == -1500 rpm"
    assert speed.to_json()["unit"] == "rad/s" and centre.to_json()["unit"] == "mm"
    assert centre.to_json()["measured"]["exact"] == "60"
    md = report(result, "md", "t.gear")
    assert "| speed(b) == −1500rpm | −1500 rpm | −1500 rpm | ok |" in md


@pytest.mark.parametrize("req, flagged, message, fix", [
    # neither side a measure: the left side sets the kind, the right one is flagged
    ("require b - a == 2", "2", "the left side `b - a` is a speed, and `2` is a bare number", "2rpm"),
    ("require a == 2", "2", "the left side `a` is a speed, and `2` is a bare number", "2rpm"),
    # a measure on the left: its kind; an example is a bare number, not `1N`
    ("require mobility == 1N*m", "1N*m", "the left side `mobility` is a bare number, and `1N*m` is a torque", "1"),
])
def test_unit_mismatch_names_the_sides_as_written(req: str, flagged: str, message: str, fix: str) -> None:
    """The help's example replaces only the flagged side's unit (it used to swap the sides and
    offer `b -` or `1N`), and the fixed requirement compiles."""
    text = "param a = 200rpm\nparam b = 202rpm\n" + PAIR.format(module="module 2mm", drive="drive a = 1500rpm",
                                                                   req=req, za=20)
    (d,) = [d for d in compile_text(text).diagnostics if d.code == "unit-mismatch"]
    assert d.message == message and d.span.text == flagged
    assert d.help.endswith(f"write e.g. `{fix}`")
    fixed = text.replace(req, req[: len(req) - len(flagged)] + fix)
    assert "unit-mismatch" not in [x.code for x in compile_text(fixed).diagnostics]


def test_a_ratio_that_holds_its_own_output_is_an_error() -> None:
    """`ratio(sun -> arm, held = [arm]) == 0` passed (the held arm reads 0); an analyze block
    asking the same is held-and-driven."""
    text = ("train egt {\n    module 2mm\n    ground frame\n    gear sun (teeth = 30)\n    carrier arm\n"
            "    gear planet (teeth = 21) x 3\n    ring annulus (teeth = 72)\n    revolute sun, arm, annulus -> frame\n"
            "    revolute planet -> arm\n    mesh sun -- planet\n    mesh planet -- annulus\n"
            "    require ratio(sun -> arm, held = [arm]) == 0\n}\n")
    from gearlang.analysis.api import analyze

    (d,) = [d for d in analyze(text).diagnostics if d.code == "requirement-unavailable"]
    assert d.severity.value == "error" and "`arm` is the ratio's output and is held" in d.message
