"""The command line: exit codes, JSON diagnostics, help, and no build123d outside CAD."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from gearlang.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLANETARY = ROOT / "examples" / "seed" / "planetary.gear"
BAD = ROOT / "tests" / "ui" / "mesh_module_mismatch.gear"


def test_check_clean_file_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(PLANETARY)]) == 0
    assert "no errors" in capsys.readouterr().out


def test_check_errors_exit_1_with_rendered_diagnostic(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(BAD), "--color", "never"]) == 1
    err = capsys.readouterr().err
    assert "error[mesh-module-mismatch]" in err and "= help:" in err and "\x1b[" not in err


def test_colour_only_when_asked_or_on_a_terminal(capsys: pytest.CaptureFixture[str]) -> None:
    main(["check", str(BAD), "--color", "always"])
    assert "\x1b[" in capsys.readouterr().err
    main(["check", str(BAD)])  # captured stderr is not a terminal
    assert "\x1b[" not in capsys.readouterr().err


def test_check_json_follows_the_contract(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(BAD), "--format", "json"]) == 1
    out = json.loads(capsys.readouterr().out)
    diagnostic = out["files"][0]["diagnostics"][0]
    assert diagnostic["code"] == "mesh-module-mismatch"
    assert diagnostic["severity"] == "error"
    assert (diagnostic["line"], diagnostic["column"]) == (8, 5)
    assert {"file", "end_line", "end_column", "message", "help"} <= diagnostic.keys()


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["check"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["frobnicate", "x.gear"])
    assert exc.value.code == 2
    assert main([]) == 2


def test_missing_and_binary_files_are_diagnostics(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(tmp_path / "nope.gear")]) == 1
    assert "error[file-not-found]" in capsys.readouterr().err
    binary = tmp_path / "b.gear"
    binary.write_bytes(b"\x00\x01\x02train")
    assert main(["check", str(binary)]) == 1
    assert "error[unreadable-file]" in capsys.readouterr().err


def test_help_teaches(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for command in ("check", "analyze", "plot", "cad", "codegen"):
        assert command in out
    assert "examples:" in out and "Exit status" in out


def test_import_and_check_do_not_load_build123d() -> None:
    """check and the text reports load neither CAD nor plotting; the HTML report may draw its
    diagrams with matplotlib (the `plot` extra), never with build123d."""
    code = ("import sys, gearlang; from gearlang.cli import main; "
            f"main(['check', {str(PLANETARY)!r}]); main(['analyze', {str(PLANETARY)!r}, '--format', 'md']); "
            "bad = any(m.startswith(('build123d', 'OCP', 'matplotlib')) for m in sys.modules); "
            f"main(['analyze', {str(PLANETARY)!r}, '--format', 'html']); "
            "sys.exit(1 if bad or any(m.startswith(('build123d', 'OCP')) for m in sys.modules) else 0)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, "import gearlang / check / analyze imported build123d, OCP or matplotlib"


def test_limits_can_be_raised_from_the_command_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "big.gear"
    spec.write_text("train t {\n    ground f\n    gear a (teeth = 20000)\n    revolute a -> f\n}\n")
    assert main(["check", str(spec)]) == 1
    assert "too-many-teeth" in capsys.readouterr().err
    assert main(["check", str(spec), "--limit", "teeth=50000"]) == 0
    with pytest.raises(SystemExit) as exc:
        main(["check", str(spec), "--limit", "toeth=5"])
    assert exc.value.code == 2
    assert "unknown limit" in capsys.readouterr().err


# ---------------------------------------------------------------- check runs the analysis

def _planetary(ring: int = 72, planets: int = 3, extra: str = "", planet_base: str = "arm",
               held: str = "held annulus") -> str:
    return (f"train t {{\n    module 2mm\n    ground frame\n    gear sun (teeth = 30)\n"
            f"    carrier arm\n    gear planet (teeth = 21) x {planets}\n"
            f"    ring annulus (teeth = {ring})\n    revolute sun, arm, annulus -> frame\n"
            f"    revolute planet -> {planet_base}\n    mesh sun -- planet\n"
            f"    mesh planet -- annulus\n{extra}    analyze {{ input sun  output arm  {held} }}\n}}\n")


ANALYSIS_ONLY = {
    # 30/102 = 5/17, not 1/3
    "requirement-failed": _planetary(extra="    require ratio(sun -> arm, held = [annulus]) == 1/3\n"),
    # the planets on the frame: sun, planets and held annulus lock
    "over-constrained": _planetary(planet_base="frame"),
    # (30 + 72)/4 = 51/2
    "planet-spacing": _planetary(planets=4),
    # 30 + 2*21 = 72, not 73 (and 103/3 is not whole either)
    "coaxial": _planetary(ring=73),
    "helix-hand": ("train t {\n    module 2mm\n    helix 20deg\n    hand right\n    ground frame\n"
                   "    gear a (teeth = 20); gear b (teeth = 40)\n    revolute a, b -> frame\n"
                   "    mesh a -- b\n}\n"),
    # a brake on the sun and a clutch locking sun to arm: nothing turns
    "state-locks-train": _planetary(held="", extra="    shaft input\n    revolute input -> frame\n"
                                    "    join input, sun\n    brake B : annulus\n    brake S : sun\n"
                                    "    clutch C : sun -- arm\n    states { stuck : B, S, C }\n"),
    # b on one arm, c on another: no body holds both axes
    "mesh-without-carrier": ("train t {\n    module 2mm\n    ground frame\n    carrier arm1, arm2\n"
                             "    gear a (teeth = 20); gear b (teeth = 20); gear c (teeth = 20)\n"
                             "    revolute a, arm1, arm2 -> frame\n    revolute b -> arm1\n"
                             "    revolute c -> arm2\n    mesh a -- b\n    mesh b -- c\n}\n"),
}


def _codes_at(diagnostics: list[dict]) -> set[tuple]:
    return {(d["code"], d["severity"], d["line"], d["column"]) for d in diagnostics}


@pytest.mark.parametrize("code", sorted(ANALYSIS_ONLY))
def test_check_reports_what_analyze_reports(code: str, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    """Issue 11, item 17: `check` runs every check the analysis runs, with the same
    diagnostics (without a report)."""
    spec = tmp_path / "spec.gear"
    spec.write_text(ANALYSIS_ONLY[code])
    assert main(["check", str(spec), "--format", "json"]) == 1
    checked = json.loads(capsys.readouterr().out)["files"][0]
    assert checked["ok"] is False
    assert code in {d["code"] for d in checked["diagnostics"]}
    main(["analyze", str(spec), "--format", "json"])
    analyzed = json.loads(capsys.readouterr().out)
    assert _codes_at(checked["diagnostics"]) == _codes_at(analyzed["diagnostics"])
    assert main(["check", str(spec), "--color", "never"]) == 1
    captured = capsys.readouterr()
    assert f"[{code}]" in captured.err and "no errors" not in captured.out


def test_check_deny_warnings(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "spec.gear"   # `c` turns on the frame but meshes nothing: a warning
    spec.write_text("train t {\n    module 2mm\n    ground frame\n"
                    "    gear a (teeth = 20); gear b (teeth = 40); gear c (teeth = 30)\n"
                    "    revolute a, b, c -> frame\n    mesh a -- b\n}\n")
    assert main(["check", str(spec)]) == 0
    assert "1 warning" in capsys.readouterr().out
    assert main(["check", str(spec), "--deny", "warnings"]) == 1
    assert "warning[unconnected-body]" in capsys.readouterr().err
    assert main(["check", str(spec), "--deny", "warnings", "--format", "json"]) == 1
    assert json.loads(capsys.readouterr().out)["files"][0]["ok"] is False
    clean = ROOT / "examples" / "seed" / "helical.gear"   # no warnings at all
    assert main(["check", str(clean), "--deny", "warnings"]) == 0
    with pytest.raises(SystemExit) as exc:
        main(["check", str(spec), "--deny", "notes"])
    assert exc.value.code == 2


def test_check_reports_a_bug_of_ours_as_internal_error(monkeypatch: pytest.MonkeyPatch,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    import gearlang.analysis.api as api

    def broken(model, *args, **kwargs):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(api, "analyze_model", broken)
    monkeypatch.delenv("GEARLANG_DEBUG", raising=False)
    assert main(["check", str(PLANETARY), "--color", "never"]) == 3
    err = capsys.readouterr().err
    assert "error[internal-error]" in err and "Traceback" not in err


def test_the_command_process_tunes_the_collector_and_library_callers_keep_pythons(monkeypatch) -> None:
    """`gearlang` and `python -m gearlang` run cli.run: a larger young generation for the
    short process and no collection at exit (gc.freeze); main() itself leaves gc alone."""
    import gc
    import tomllib
    from pathlib import Path

    from gearlang import cli

    root = Path(__file__).resolve().parent.parent
    scripts = tomllib.loads((root / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts["gearlang"] == "gearlang.cli:run"
    assert "SystemExit(run())" in (root / "gearlang" / "__main__.py").read_text()
    calls: list[object] = []
    monkeypatch.setattr(gc, "set_threshold", lambda *t: calls.append(("threshold", t)))
    monkeypatch.setattr(gc, "freeze", lambda: calls.append("freeze"))
    monkeypatch.setattr(cli, "main", lambda argv=None: calls.append("main") or 1)
    assert cli.run() == 1
    assert calls == [("threshold", (cli.YOUNG_GENERATION, 10, 10)), "main", "freeze"]

    def failing(argv=None):
        raise SystemExit(2)

    calls.clear()
    monkeypatch.setattr(cli, "main", failing)
    with pytest.raises(SystemExit):
        cli.run()
    assert calls[-1] == "freeze"   # also when the arguments were refused
    monkeypatch.undo()
    before = gc.get_threshold()
    assert main(["fmt", "--check", str(root / "examples" / "reducer.gear")]) == 0
    assert gc.get_threshold() == before   # an in-process caller keeps its own settings
