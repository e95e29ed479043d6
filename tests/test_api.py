"""The analysis API from `.gear` text and files through gearlang.frontend."""

from __future__ import annotations

from pathlib import Path

import pytest
import sympy

import gearlang
import numeric
from gearlang.analysis.api import analyze
from gearlang.analysis.result import KinematicsError

ROOT = Path(__file__).resolve().parent.parent
R = sympy.Rational

PLANETARY = """
param Ns = 30 "sun teeth"
param Np = 21 "planet teeth"
train egt {
    module 2mm
    ground frame
    gear sun (teeth = Ns)
    carrier arm
    gear planet (teeth = Np) x 3
    ring annulus (teeth = Ns + 2*Np)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    analyze { input sun  output arm  held annulus  drive sun = 3000rpm, 40N*m }
}
"""


def test_analyze_text_gives_symbolic_and_exact_ratios():
    result = analyze(PLANETARY)
    assert not result.has_errors
    ta = result.train("egt")
    [ratio] = ta.ratios
    ns, np_ = sympy.Symbol("Ns", positive=True), sympy.Symbol("Np", positive=True)
    assert sympy.simplify(ratio.g_symbolic - ns / (2 * ns + 2 * np_)) == 0
    assert ratio.g == R(5, 17) and ratio.i == R(17, 5)
    assert float(ratio.g) == pytest.approx(numeric.ratio(result.model.trains[0], "sun", "arm",
                                                         held=["annulus"]))
    assert result.ratio("annulus", "arm", held=["sun"]).g == R(12, 17)
    assert ta.mobility.effective == 2 and ta.mobility.redundant_constraints == 2


def test_drive_conditions_reach_every_body():
    ta = analyze(PLANETARY).train()
    motion = {m.body: m for m in ta.motions}
    assert motion["sun"].speed == 100 * sympy.pi          # 3000 rpm
    assert motion["arm"].speed == 100 * sympy.pi * R(5, 17)
    assert motion["arm"].torque == -40 * R(17, 5)
    assert sympy.simplify(sum(m.power for m in ta.motions)) == 0


def test_compile_errors_return_diagnostics_and_no_trains():
    result = analyze("train t { ground frame\n gear a (teeth = 20)\n mesh a -- nowhere }")
    assert result.has_errors and result.trains == []
    assert result.diagnostics


def test_seed_planetary_file_and_facade():
    path = ROOT / "examples" / "seed" / "planetary.gear"
    result = gearlang.analyze(str(path))
    ta = result.train()
    assert ta.speed_relation is not None and len(ta.speed_table) == 3
    ws, wa, wr = (sympy.Symbol(f"w_{n}") for n in ("sun", "arm", "annulus"))
    assert sympy.simplify(ta.speed_relation.subs({ws: 12, wa: 0, wr: -5}).subs(
        {p.symbol: p.value for p in result.model.trains[0].params.values() if p.value is not None})) == 0
    with pytest.raises(KinematicsError):
        ta.ratio("sun", "annulus")                        # two freedoms, nothing held


def test_other_rooms_fill_their_slots():
    ta = analyze(PLANETARY).train()
    for slot in ("constraints", "circulating_power", "requirements", "pairs", "noncircular"):
        assert isinstance(getattr(ta, slot), list)
    assert ta.pairs       # pairs.analyze_pairs has landed


def test_simpson_example_states():
    result = analyze(str(ROOT / "examples" / "simpson_3speed.gear"))
    states = {s.name: s.ratio.g for s in result.train().states}
    assert states == {"first": R(12, 29), "second": R(12, 17), "third": 1, "reverse": R(-5, 12)}


def test_compound_idler_file_product_form():
    """Seed Fig. 1.35 as a file: G = -(20*18*30)/(60*30*54) = -1/9, `s3` the idler."""
    result = analyze(str(ROOT / "examples" / "seed" / "compound_idler.gear"))
    [ratio] = result.train().ratios
    assert ratio.g == R(-1, 9) and ratio.i == -9
    assert ratio.product.idlers == ("s3",)
    assert ratio.product.driver_teeth == (20, 18, 30) and ratio.product.driven_teeth == (60, 30, 54)
    assert float(ratio.g) == pytest.approx(numeric.ratio(result.model.trains[0], "s1", "s4"))


def test_harmonic_file_relative_to_the_wave_generator():
    result = analyze(str(ROOT / "examples" / "seed" / "harmonic.gear"))
    ta = result.train()
    assert [r.g for r in ta.ratios] == [R(-1, 100), R(1, 101)]
    assert ta.relations[0].carrier == "wg" and ta.relations[0].kind == "willis"
    train = result.model.trains[0]
    assert float(ta.ratios[0].g) == pytest.approx(numeric.ratio(train, "wg", "flex", held=["spline"]))


def _codes(text: str) -> dict[str, str]:
    return {d.code: d.severity.value for d in analyze(text).diagnostics}


def test_kinematics_diagnostics_from_text():
    body = PLANETARY.split("analyze")[0]
    over = body + "    analyze { inputs sun, arm, annulus  output planet }\n}\n"
    assert _codes(over).get("over-constrained") == "error"
    under = body + "    analyze { input sun  output annulus }\n}\n"
    assert _codes(under).get("under-constrained") == "error"
    drive = body + ("    analyze { input sun  output arm  held annulus  drive sun = 1000rpm"
                    "  drive arm = 500rpm }\n}\n")
    assert _codes(drive).get("drive-mismatch") == "error"
    assert _codes(PLANETARY).get("redundant-constraints") == "note"


def test_drive_lines_work_in_every_block():
    """Issue 11 (2): each block is its own question, its drives too. By Willis with the
    annulus held (Eq. 1.23c, 30 w_s + 72 w_r = 102 w_a): block 1 drives the sun at 1000 rpm,
    so the arm turns at 1000 * 30/102 rpm; block 2 drives the arm at 500 rpm, so the sun
    turns at 500 * 102/30 rpm. Nothing is ignored, and each motion names its block."""
    body = PLANETARY.split("analyze")[0]
    two = body + ("    analyze { input sun  output arm  held annulus  drive sun = 1000rpm }\n"
                  "    analyze { input arm  output sun  held annulus  drive arm = 500rpm }\n}\n")
    result = analyze(two)
    assert "drives-ignored" not in _codes(two) and not result.has_errors
    rpm = sympy.Rational(1) * 2 * sympy.pi / 60
    by_block = {(m.block, m.body): m.speed for m in result.train().motions}
    assert sympy.simplify(by_block[1, "arm"] - 1000 * rpm * sympy.Rational(30, 102)) == 0
    assert sympy.simplify(by_block[2, "sun"] - 500 * rpm * sympy.Rational(102, 30)) == 0
    assert by_block[1, "annulus"] == 0 == by_block[2, "annulus"]


def test_one_name_or_path_given_alone_is_one_not_its_letters() -> None:
    """`held="annulus"` was read letter by letter ("unknown body `a`"), and so was
    `include_paths="/tmp"` (silently); a review found both (H34)."""
    import gearlang

    planetary = str(Path(__file__).resolve().parent.parent / "examples" / "seed" / "planetary.gear")
    result = gearlang.analyze(planetary, include_paths="/tmp")
    assert result.ratio("sun", "arm", held="annulus").g == sympy.Rational(5, 17)   # Willis: 30/(30+72)
    assert result.ratio("sun", "arm", held=["annulus"]).g == sympy.Rational(5, 17)


def test_the_python_errors_say_where_and_how_many() -> None:
    import gearlang

    text = "train t {\n ground f\n gear a (teeth = x)\n gear b (teeth = y)\n mesh a -- c\n}\n"
    with pytest.raises(gearlang.GearlangError) as raised:
        gearlang.load(text)
    assert str(raised.value).startswith("<string>:") and "(and 2 more: see .diagnostics)" in str(raised.value)
    with pytest.raises(KeyError, match="the file has 3 errors"):
        gearlang.analyze(text).ratio("a", "b")


def test_a_gearlang_error_survives_pickling_as_a_worker_process_sends_it() -> None:
    """multiprocessing pickles a worker's exception; rebuilt from its message alone it read
    the message's letters as diagnostics, and Pool.map hung."""
    import copy
    import pickle
    with pytest.raises(gearlang.GearlangError) as caught:
        gearlang.load("train t {\n    mesh a -- b\n}\n")
    back = pickle.loads(pickle.dumps(caught.value))
    assert type(back) is gearlang.GearlangError
    assert back.diagnostics == caught.value.diagnostics and str(back) == str(caught.value)
    assert copy.copy(caught.value).diagnostics == caught.value.diagnostics


def test_solve_and_torques_take_one_name_as_one_name() -> None:
    # seed planetary, ring held: w_arm = Ns w_sun / (Ns + Nr), Nr = Ns + 2 Np (Eq. 1.23b)
    train = gearlang.analyze(str(ROOT / "examples" / "seed" / "planetary.gear")).train()
    one, listed = train.solve(held="annulus"), train.solve(held=["annulus"])
    assert one == listed
    named = {str(s): s for s in one["arm"].free_symbols}
    ns, np_, w = named["Ns"], named["Np"], named["w_sun"]
    assert sympy.simplify(one["arm"] - ns * w / (2 * ns + 2 * np_)) == 0
    assert train.torques(held="annulus") == train.torques(held=["annulus"])


def test_a_byte_order_mark_in_text_is_read_as_in_a_file() -> None:
    spec = ("train t { ground f  gear a (teeth = 20)  gear b (teeth = 40)  revolute a, b -> f  "
            "mesh a -- b  analyze { input a  output b } }")
    assert gearlang.analyze("\ufeff" + spec).ratio("a", "b").g == sympy.Rational(-1, 2)


def test_a_one_line_statement_is_text_and_a_gear_name_a_path() -> None:
    assert gearlang.load("param x = 3").trains == ()   # compiled as text: no train, no error
    with pytest.raises(gearlang.GearlangError, match="no-such.gear"):
        gearlang.load("no-such.gear")


def test_the_api_reads_gearlang_path_as_the_command_does(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    library, project = tmp_path / "lib", tmp_path / "project"
    (library / "parts").mkdir(parents=True)
    project.mkdir()
    (library / "parts" / "counts.gear").write_text('param Nz = 24 "teeth"\n', encoding="utf-8")
    spec = project / "uses.gear"
    spec.write_text("import parts.counts\n", encoding="utf-8")
    monkeypatch.setenv("GEARLANG_PATH", str(library))
    assert gearlang.compile(str(spec)).ok
    monkeypatch.delenv("GEARLANG_PATH")
    assert not gearlang.compile(str(spec)).ok


def test_to_json_is_the_command_s_json_and_train_chooses_one(capsys: pytest.CaptureFixture[str]) -> None:
    import json
    from gearlang.cli import main
    spec = str(ROOT / "examples" / "worm_reducer.gear")
    assert main(["analyze", spec, "--format", "json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    made = json.loads(json.dumps(gearlang.to_json(gearlang.analyze(spec), printed["file"])))
    assert made == printed
    assert [t.name for t in gearlang.analyze(spec, train="hoist").trains] == ["hoist"]
    assert "to_json" in dir(gearlang) and "Session" in dir(gearlang)
