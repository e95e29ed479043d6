"""Whole reports of real specs, through the front end and the analysis: golden files, and
the same numbers in every format as in the AnalysisResult.

The planetary's figures are checked against the hand derivation in its header
(examples/seed/planetary.gear: N_s = 30, N_r = 72; ring held, g(sun -> arm) = 30/102 = 5/17).
"""

from __future__ import annotations

import json
import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import sympy
from hypothesis import HealthCheck, given, settings, strategies as st

api = pytest.importorskip("gearlang.analysis.api", reason="the analysis has not landed yet")

from gearlang.report.assemble import derivations  # noqa: E402
from gearlang.report.assemble import merge  # noqa: E402
from gearlang.report.json_out import report_json  # noqa: E402
from gearlang.report.printing import float_text  # noqa: E402
from gearlang.report.render.html import render_html  # noqa: E402
from gearlang.report.render.latex import render_latex  # noqa: E402
from gearlang.report.render.md import render_md  # noqa: E402
from gearlang.report.render.text import render_text  # noqa: E402
from report_golden import check_golden  # noqa: E402
from test_report_json import SCHEMA  # noqa: E402
from test_report_render import _check_latex_balanced  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SEED = ROOT / "examples" / "seed"
CASES = sorted(p.stem for p in SEED.glob("*.gear"))

MINIMAL_PLANETARY = """\
// sun 20, planet 16, ring 52 (= 20 + 2*16); ring held: g(sun -> arm) = 20/72 = 5/18.
train mini {
    module 1mm
    ground frame
    gear sun (teeth = 20)
    carrier arm
    gear planet (teeth = 16)
    ring annulus (teeth = 52)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    analyze {
        input sun
        output arm
        held annulus
    }
}
"""


GOLDEN = ("planetary", "compound_idler", "harmonic", "noncircular")
"""Frozen copies of these seed examples live in tests/reports/<case>.gear, so editing an
example does not churn the golden reports (a change of the analysis still does: --bless)."""


def _analyze_relative(relative: str):
    # a relative path, so spans (and the golden files) do not depend on the checkout
    here = os.getcwd()
    os.chdir(ROOT)
    try:
        return api.analyze(relative)
    finally:
        os.chdir(here)


@pytest.fixture(scope="module")
def analysed() -> dict:
    cache: dict = {}

    def get(stem: str, folder: str = "examples/seed"):
        key = (folder, stem)
        if key not in cache:
            cache[key] = _analyze_relative(f"{folder}/{stem}.gear")
        return cache[key]

    return get


def _document(result, name: str):
    parts = derivations(result, f"examples/seed/{name}.gear")
    return merge(parts, f"gearlang analysis of examples/seed/{name}.gear")


@pytest.mark.parametrize("stem", CASES)
def test_every_seed_example_renders_in_every_format(analysed, stem):
    result = analysed(stem)
    assert not result.has_errors, [d.message for d in result.diagnostics]
    document = _document(result, stem)
    assert document.sections
    text = render_text(document)
    md = render_md(document)
    page = render_html(document)
    ET.fromstring(page)
    latex = render_latex(document)
    _check_latex_balanced(latex)
    data = json.loads(json.dumps(report_json(result, f"examples/seed/{stem}.gear")))
    import jsonschema

    jsonschema.validate(data, SCHEMA)
    # every ratio of the analysis appears, exactly and as a float, in text and JSON
    for ta, tj in zip(result.trains, data["trains"]):
        for ratio, rj in zip(ta.ratios, tj["ratios"]):
            assert rj["g"]["exact"] == sympy.sstr(ratio.g)
            if rj["g"]["float"] is not None:
                assert rj["g"]["float"] == float(ratio.g)
                assert float_text(float(ratio.g)) in text
            assert sympy.sstr(ratio.g) in text
            assert sympy.latex(ratio.g) in md and sympy.latex(ratio.g) in latex
            if ratio.g.is_Rational and not ratio.g.is_Integer:
                p, q = abs(ratio.g.p), ratio.g.q
                assert f"<mfrac><mn>{p}</mn><mn>{q}</mn></mfrac>" in page


@pytest.mark.parametrize("stem", GOLDEN)
def test_golden_reports(analysed, stem, request):
    result = analysed(stem, "tests/reports")
    assert not result.has_errors, [d.message for d in result.diagnostics]
    document = merge(derivations(result, f"tests/reports/{stem}.gear"),
                     f"gearlang analysis of tests/reports/{stem}.gear")
    check_golden(f"{stem}.txt", render_text(document), request.config)
    check_golden(f"{stem}.md", render_md(document), request.config)
    data = report_json(result, f"tests/reports/{stem}.gear")
    check_golden(f"{stem}.json", json.dumps(data, indent=2) + "\n", request.config)


def test_planetary_matches_the_hand_derivation(analysed):
    result = analysed("planetary")
    data = report_json(result, "planetary.gear")
    ratios = {(r["input"], r["output"], tuple(r["held"])): r for r in data["trains"][0]["ratios"]}
    ring_held = ratios[("sun", "arm", ("annulus",))]
    assert ring_held["g"]["exact"] == "5/17"                     # 30/(30 + 72)
    assert ring_held["i"]["exact"] == "17/5"
    document = _document(result, "planetary")
    assert [s.key for s in document.sections] == [
        "conventions", "graph", "mobility", "closure", "solution", "ratios", "speed-table",
        "torques", "pitch-points", "instant-centers", "drives", "constraints", "requirements",
        "circulating-power", "pairs", "datasheet", "notes"]
    text = render_text(document)
    assert "5/17" in text and "0.294118" in text
    # the header's drive: sun 3000 rpm, 40 N*m, ring held -> arm 3000*5/17 rpm,
    # T_ring = 40*72/30 = 96 N*m, T_arm = -(40 + 96) = -136 N*m
    drives = {d["body"]: d for d in data["trains"][0]["drives"]}
    assert drives["arm"]["speed_rpm"] == pytest.approx(3000 * 5 / 17)
    assert drives["annulus"]["torque"] == pytest.approx(96)
    assert drives["arm"]["torque"] == pytest.approx(-136)
    assert re.search(r"`arm`\s*\|\s*15000/17\s*\|\s*-136\s*\|", text)
    # Grübler over 7 links (3 planets expanded), 6 revolutes, 6 meshes: k = 12, F = 18
    assert "= 3(7 - 12 - 1) + 18 = 0." in " ".join(text.split())


def test_minimal_planetary_written_here(tmp_path):
    path = tmp_path / "mini.gear"
    path.write_text(MINIMAL_PLANETARY)
    result = api.analyze(str(path))
    assert not result.has_errors, [d.message for d in result.diagnostics]
    data = report_json(result, "mini.gear")
    (ratio,) = data["trains"][0]["ratios"]
    assert ratio["g"]["exact"] == "5/18" and ratio["g"]["float"] == 5 / 18
    md = render_md(_document(result, "mini"))
    assert r"\frac{5}{18}" in md


def test_json_carries_the_other_rooms_contract_fields_in_mm(analysed):
    data = json.loads(json.dumps(report_json(analysed("planetary"), "planetary.gear")))
    (train,) = data["trains"]
    pairs = {(p["a"], p["b"]): p for p in train["pairs"]}
    sun_planet = pairs[("sun", "planet")]
    # module 2 mm: r = m N / 2, so r_sun = 30 mm, r_planet = 21 mm, centre distance 51 mm
    assert sun_planet["center_distance"] == pytest.approx(51)
    assert sun_planet["pitch_radius"] == {"a": pytest.approx(30), "b": pytest.approx(21)}
    assert set(sun_planet["contact_ratio"]) >= {"transverse", "axial", "total"}
    assert 1 < sun_planet["contact_ratio"]["total"] < 2
    codes = {c["code"]: c for c in train["constraints"]}
    assert codes and all({"code", "relation", "satisfied"} <= set(c) for c in codes.values())
    assert codes["planet-spacing"]["satisfied"] is True       # (30 + 72)/3 = 34
    nc = json.loads(json.dumps(report_json(analysed("noncircular"), "n.gear")))["trains"][0]
    (pair,) = nc["noncircular"]
    assert {"a", "b", "g", "integral_over_2pi"} <= set(pair)
    assert pair["integral_over_2pi"]["exact"] == "1"         # g = 1 + 3/10 cos v averages 1


def _chain(teeth: list[int]) -> str:
    gears = "\n".join(f"    gear g{k} (teeth = {n})" for k, n in enumerate(teeth))
    joints = "\n".join(f"    revolute g{k} -> frame" for k in range(len(teeth)))
    meshes = "\n".join(f"    mesh g{k} -- g{k + 1}" for k in range(len(teeth) - 1))
    return (f"train chain {{\n    module 1mm\n    ground frame\n{gears}\n{joints}\n{meshes}\n"
            f"    analyze {{ input g0  output g{len(teeth) - 1} }}\n}}\n")


@settings(max_examples=12, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(st.lists(st.integers(12, 90), min_size=2, max_size=4))
def test_any_idler_chain_reports_its_ratio_in_every_format(tmp_path, teeth):
    """A chain of external gears on fixed axes: by hand g = (-1)^(meshes) N_first/N_last
    (each idler's teeth cancel, Eq. 1.17-1.18)."""
    path = tmp_path / "chain.gear"
    path.write_text(_chain(teeth))
    result = api.analyze(str(path))
    assert not result.has_errors, [d.message for d in result.diagnostics]
    g = sympy.Rational((-1) ** (len(teeth) - 1) * teeth[0], teeth[-1])
    data = json.loads(json.dumps(report_json(result, "chain.gear")))
    (ratio,) = data["trains"][0]["ratios"]
    assert ratio["g"]["exact"] == sympy.sstr(g) and ratio["g"]["float"] == float(g)
    document = _document(result, "chain")
    assert sympy.sstr(g) in render_text(document)
    assert sympy.latex(g) in render_md(document)
    ET.fromstring(render_html(document))
    _check_latex_balanced(render_latex(document))


def test_product_form_in_json_is_the_hand_product(analysed):
    data = report_json(analysed("compound_idler"), "c.gear")
    (ratio,) = data["trains"][0]["ratios"]
    product = ratio["product"]
    drivers = sympy.Mul(*[sympy.Integer(t) for t in product["driver_teeth"]])
    driven = sympy.Mul(*[sympy.Integer(t) for t in product["driven_teeth"]])
    # three external meshes: sign (-1)^3; the idler's teeth cancel: 20*18/(60*54) = 1/9
    assert product["sign"] == -1
    assert product["sign"] * drivers / driven == sympy.Rational(-1, 9) == sympy.Rational(ratio["g"]["exact"])


def test_states_of_the_simpson_gearbox_match_its_hand_ratios():
    # examples/simpson_3speed.gear, header: first 12/29, second 12/17, third 1, reverse -5/12
    result = _analyze_relative("examples/simpson_3speed.gear")
    data = json.loads(json.dumps(report_json(result, "simpson_3speed.gear")))
    states = {s["name"]: s for s in data["trains"][0]["states"]}
    expected = {"first": "12/29", "second": "12/17", "third": "1", "reverse": "-5/12"}
    assert {name: s["g"]["exact"] for name, s in states.items()} == expected
    assert all(s["mobility"] == 1 for s in states.values())
    text = " ".join(render_text(_document(result, "simpson")).split())
    assert "w_input = w_gs__front_ring" in text and "w_gs__rear_carrier = 0" in text


TABLES = """
train egt {{
    module 2mm
    ground frame
    gear sun (teeth = 30); carrier arm; gear planet (teeth = 21) x 3; ring annulus (teeth = 72)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    analyze {{ inputs sun, arm  outputs annulus  {first} }}
    analyze {{ input sun  output arm  held annulus  drive sun = 3000rpm, 40N*m  {second} }}
}}
"""


@pytest.mark.parametrize("first,second,sections,columns", [
    ("", "", {"speed-table", "torques", "drives"}, ["speed (rpm)", "torque (N*m)", "power (W)"]),
    ("tables speed", "tables speed", {"speed-table", "drives"}, ["speed (rpm)"]),
    ("tables torque", "tables torque", {"torques", "drives"}, ["torque (N*m)"]),
    ("tables speed", "tables power", {"speed-table", "drives"}, ["power (W)"]),
    ("tables speed", "tables torque, power", {"speed-table", "torques", "drives"},
     ["torque (N*m)", "power (W)"]),
])
def test_tables_choose_what_the_report_prints(first, second, sections, columns):
    """Issue 11 (11): `tables` picks the speed table (Table 1.3), the torque relations
    (Eq. 1.24-1.26) and the drive table's speed, torque and power columns; a block
    without `tables` prints all of them. The JSON keeps everything."""
    result = api.analyze(TABLES.format(first=first, second=second))
    assert not result.has_errors
    document = merge(derivations(result, "t.gear"), "t")
    keys = {s.key for s in document.sections} & {"speed-table", "torques", "drives"}
    assert keys == sections
    drives = next(s for s in document.sections if s.key == "drives")
    (table,) = [step for step in drives.steps if hasattr(step, "header")]
    assert list(table.header) == ["body", *columns]
    data = report_json(result, "t.gear")["trains"][0]
    assert data["speed_table"] and data["torque_relations"] and data["drives"]
    assert {d["body"]: d["power"] for d in data["drives"]}["sun"] == \
        pytest.approx(3000 * 2 * 3.141592653589793 / 60 * 40)
