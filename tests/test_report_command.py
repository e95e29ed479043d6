"""`gearlang analyze`: exit status, formats, -o, --train, and never a traceback."""

from __future__ import annotations

import json

import pytest

from gearlang.analysis.result import AnalysisResult
from gearlang.cli import main
from gearlang.diagnostics import error, warning
from gearlang.commands import analyze as command
from report_golden import planetary


@pytest.fixture
def spec(tmp_path):
    path = tmp_path / "planetary.gear"
    path.write_text("// stands in for a spec; the analysis is replaced in these tests\n")
    return path


@pytest.fixture
def fixture_analysis(monkeypatch):
    monkeypatch.setattr(command, "analyze_path", lambda path, include, train=None: planetary())


def run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(["analyze", *argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return status, out, err


@pytest.mark.parametrize("fmt,needle", [("text", "3/10"), ("md", r"\frac{3}{10}"),
                                        ("latex", r"\frac{3}{10}"), ("html", "<mfrac>"),
                                        ("json", '"exact": "3/10"')])
def test_each_format_exits_0(capsys, spec, fixture_analysis, fmt, needle):
    status, out, err = run(capsys, str(spec), "--format", fmt, "--color", "never")
    assert status == 0 and needle in out and err == ""


def test_output_file(capsys, spec, fixture_analysis, tmp_path):
    target = tmp_path / "r.html"
    status, out, _ = run(capsys, str(spec), "--format", "html", "-o", str(target))
    assert status == 0 and out == ""
    assert target.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")


def test_unwritable_output_is_a_diagnostic(capsys, spec, fixture_analysis, tmp_path):
    status, _, err = run(capsys, str(spec), "-o", str(tmp_path / "no" / "such" / "dir.txt"))
    assert status == 2 and "error[cannot-write-report]" in err   # an unusable -o: a misuse


def test_missing_file(capsys, tmp_path):
    status, out, _ = run(capsys, str(tmp_path / "nope.gear"), "--format", "json")
    data = json.loads(out)
    assert status == 1 and data["trains"] == []
    assert [d["code"] for d in data["diagnostics"]] == ["file-not-found"]
    status, out, err = run(capsys, str(tmp_path / "nope.gear"))
    assert status == 1 and out == "" and "error[file-not-found]" in err


def test_unknown_train_suggests_a_name(capsys, spec, fixture_analysis):
    status, _, err = run(capsys, str(spec), "--train", "eg")
    assert status == 2 and "error[unknown-train]" in err   # a misuse of the command: exit 2 and "`egt`" in err
    status, out, _ = run(capsys, str(spec), "--train", "egt")
    assert status == 0 and "Train `egt`" in out


def test_compile_errors_exit_1_and_json_still_prints(capsys, spec, monkeypatch):
    bad = error("unknown-body", "no body `sun2`", None, help="did you mean `sun`?")
    monkeypatch.setattr(command, "analyze_path",
                        lambda path, include, train=None: AnalysisResult(None, [], [bad]))
    status, out, _ = run(capsys, str(spec), "--format", "json")
    assert status == 1
    assert json.loads(out)["diagnostics"][0]["code"] == "unknown-body"
    status, out, err = run(capsys, str(spec))
    assert status == 1 and out == "" and "error[unknown-body]" in err


def test_warnings_allow_exit_0(capsys, spec, monkeypatch):
    result = planetary()
    result.diagnostics.append(warning("planet-spacing", "planets cannot be evenly spaced", None))
    monkeypatch.setattr(command, "analyze_path", lambda path, include, train=None: result)
    status, out, err = run(capsys, str(spec), "--format", "json")
    assert status == 0 and json.loads(out)["diagnostics"][0]["severity"] == "warning"
    status, out, err = run(capsys, str(spec))
    assert status == 0 and "warning[planet-spacing]" in err and "3/10" in out


def test_a_bug_of_ours_is_an_internal_error_not_a_traceback(capsys, spec, monkeypatch):
    def boom(path, include, train=None):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(command, "analyze_path", boom)
    monkeypatch.delenv("GEARLANG_DEBUG", raising=False)
    status, _, err = run(capsys, str(spec))
    assert status == 3 and "error[internal-error]" in err and "ZeroDivisionError" in err
    status, out, _ = run(capsys, str(spec), "--format", "json")
    assert status == 3 and json.loads(out)["diagnostics"][0]["code"] == "internal-error"


def test_colour_on_request(capsys, spec, fixture_analysis):
    status, out, _ = run(capsys, str(spec), "--color", "always")
    assert status == 0 and "\x1b[" in out


def test_a_file_without_trains_says_so(capsys, spec, monkeypatch):
    monkeypatch.setattr(command, "analyze_path", lambda path, include, train=None: AnalysisResult(None, [], []))
    status, out, _ = run(capsys, str(spec))
    assert status == 0 and "declares no `train`" in " ".join(out.split())
    status, out, _ = run(capsys, str(spec), "--format", "json")
    assert status == 0 and json.loads(out)["trains"] == []


# ---------------------------------------------------------------- issue 11 (9): trains apart

TWO_TRAINS = """
train good {
    module 2mm
    ground frame
    gear a (teeth = 20); gear b (teeth = 40)
    revolute a, b -> frame
    mesh a -- b
    analyze { input a  output b }
}
train bad {
    module 2mm
    ground frame
    gear a (teeth = 20); gear b (teeth = 30); gear c (teeth = 40 BAD)
    revolute a, b, c -> frame
    mesh a -- b
    mesh b -- c
    mesh c -- a
    analyze { input a  output b }
}
"""
# `bad` fails in the analysis (a triangle of fixed-axis gears locks, over-constrained) or,
# with `modul = 2mm` on `c`, in the front end (unknown-attribute); `good` is one pair,
# g = -20/40 = -1/2 by Eq. 1.1.
BAD_KINDS = {"analysis": "", "front end": ", modul = 2mm"}


@pytest.fixture(params=sorted(BAD_KINDS))
def two_trains(request, tmp_path):
    path = tmp_path / "two.gear"
    path.write_text(TWO_TRAINS.replace(" BAD", BAD_KINDS[request.param]))
    return path


def test_train_option_isolates_the_train(capsys, two_trains):
    status, out, err = run(capsys, str(two_trains), "--train", "good", "--color", "never")
    assert status == 0 and err == ""
    assert "Train `good`" in out and "-1/2" in out and "`bad`" not in out
    status, out, _ = run(capsys, str(two_trains), "--train", "good", "--format", "json")
    data = json.loads(out)
    assert status == 0 and data["diagnostics"] == []
    assert [t["name"] for t in data["trains"]] == ["good"]
    assert data["trains"][0]["ratios"][0]["g"]["exact"] == "-1/2"


def test_train_option_on_the_failing_train_reports_its_errors(capsys, two_trains):
    status, out, err = run(capsys, str(two_trains), "--train", "bad", "--color", "never")
    assert status == 1 and out == "" and "error[" in err


def test_without_train_option_the_clean_trains_still_report(capsys, two_trains):
    status, out, err = run(capsys, str(two_trains), "--color", "never")
    assert status == 1 and "error[" in err
    assert "Train `good`" in out and "-1/2" in out and "Train `bad`" not in out
    status, out, _ = run(capsys, str(two_trains), "--format", "json")
    data = json.loads(out)
    assert status == 1 and "good" in [t["name"] for t in data["trains"]]
    assert any(d["severity"] == "error" for d in data["diagnostics"])
