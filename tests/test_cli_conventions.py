"""The command line's conventions (issue 16, item 7): `-` is standard input for every
command that reads a spec, `-o -` standard output, the format from the `-o` suffix,
several files and folders for check and analyze, -V, did-you-mean, the colour variables,
and every misuse a usage error (exit 2) that never reaches an internal error."""

from __future__ import annotations

import io
import json
import os
from pathlib import Path

import pytest

from gearlang.cli import main
from gearlang.commands import common

ROOT = Path(__file__).resolve().parent.parent
PLANETARY = ROOT / "examples" / "seed" / "planetary.gear"
BAD_TEXT = (ROOT / "tests" / "ui" / "mesh_module_mismatch.gear").read_text(encoding="utf-8")
SYNTAX_TEXT = (ROOT / "tests" / "ui" / "syntax_error.gear").read_text(encoding="utf-8")
PAIR = ("train pair {\n    module 2mm\n    ground frame\n    gear a (teeth = 20)\n"
        "    gear b (teeth = 40)\n    revolute a, b -> frame\n    mesh a -- b\n"
        "    analyze { input a  output b }\n}\n")


def _stdin(monkeypatch: pytest.MonkeyPatch, text: str) -> None:
    monkeypatch.setattr("sys.stdin", io.StringIO(text))
    monkeypatch.setattr(common, "_stdin_text", None)


def _run(argv: list[str]) -> int:
    """main(argv), argparse's own exits folded into the status."""
    try:
        return main(argv)
    except SystemExit as stop:
        return int(stop.code or 0)


# ------------------------------------------------------------------ `-` is standard input

@pytest.mark.parametrize("argv", [["check", "-"], ["analyze", "-"], ["dump", "-"], ["states", "-"],
                                  ["search", "-"], ["plot", "-"], ["cad", "-"],
                                  ["codegen", "-", "-o", "out.py"]])
def test_every_command_reads_stdin_and_names_it(argv: list[str], monkeypatch: pytest.MonkeyPatch,
                                                tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    _stdin(monkeypatch, BAD_TEXT)
    assert _run(argv + ["--color", "never"]) == 1
    err = capsys.readouterr().err
    assert "error[mesh-module-mismatch]" in err and "<stdin>:8:5" in err   # the planet's mesh line
    assert not (tmp_path / "-").exists() and not (tmp_path / "out.py").exists()


def test_fmt_reads_stdin_and_names_it(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    _stdin(monkeypatch, SYNTAX_TEXT)
    assert _run(["fmt", "-", "--color", "never"]) == 1
    assert "<stdin>:" in capsys.readouterr().err


def test_analyze_of_stdin_is_the_same_report(monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    _stdin(monkeypatch, PLANETARY.read_text(encoding="utf-8"))
    assert _run(["analyze", "-", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["file"] == "<stdin>"
    ratios = [r for t in data["trains"] for r in t["ratios"]]
    # held annulus: g = N_s / (N_s + N_r) = 30 / (30 + 72) = 5/17 (Willis, by hand)
    assert any(r["g"]["exact"] == "5/17" for r in ratios), ratios


# ------------------------------------------------------------------ -o - and the format from -o

def test_analyze_dash_o_dash_is_stdout(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    assert _run(["analyze", str(PLANETARY), "-o", "-", "--format", "md"]) == 0
    assert capsys.readouterr().out.startswith("#")
    assert not (tmp_path / "-").exists()


@pytest.mark.parametrize("suffix, opening", [(".html", "<!DOCTYPE html>"), (".md", "#"),
                                             (".tex", "\\documentclass"), (".json", "{"),
                                             (".txt", "")])
def test_analyze_format_from_the_suffix(suffix: str, opening: str, tmp_path: Path) -> None:
    out = tmp_path / f"r{suffix}"
    assert _run(["analyze", str(PLANETARY), "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    assert text.startswith(opening)
    if suffix == ".json":
        assert json.loads(text)["trains"]
    if suffix == ".txt":
        assert not text.startswith(("<", "#", "\\", "{"))


def test_explicit_format_wins_and_a_conflict_is_a_usage_error(tmp_path: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    odd = tmp_path / "report.out"
    assert _run(["analyze", str(PLANETARY), "-o", str(odd), "--format", "md"]) == 0
    assert odd.read_text(encoding="utf-8").startswith("#")
    assert _run(["analyze", str(PLANETARY), "-o", str(tmp_path / "r.html"), "--format", "md"]) == 2
    assert "--format is md" in capsys.readouterr().err
    assert _run(["analyze", str(PLANETARY), "-o", str(tmp_path / "r.out")]) == 2
    assert "pass --format" in capsys.readouterr().err
    assert not (tmp_path / "r.html").exists() and not (tmp_path / "r.out").exists()


def test_plot_to_one_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR, encoding="utf-8")
    png = tmp_path / "x.png"
    assert _run(["plot", str(spec), "-o", str(png)]) == 0
    assert png.is_file() and png.read_bytes().startswith(b"\x89PNG")
    pdf = tmp_path / "y.pdf"
    assert _run(["plot", str(spec), "-o", str(pdf)]) == 0
    assert pdf.read_bytes().startswith(b"%PDF")
    assert _run(["plot", str(spec), "-o", str(tmp_path / "z.svg"), "--format", "png"]) == 2
    assert not (tmp_path / "z.svg").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pair.gear", "x.png", "y.pdf"]  # no scratch left


# ------------------------------------------------------------------ several files, folders

def test_check_takes_folders_and_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "specs"
    (folder / "sub").mkdir(parents=True)
    (folder / "b.gear").write_text(BAD_TEXT, encoding="utf-8")
    (folder / "sub" / "a.gear").write_text(PAIR, encoding="utf-8")
    assert _run(["check", str(folder), str(PLANETARY), "--format", "json"]) == 1   # the worst
    files = [f["file"] for f in json.loads(capsys.readouterr().out)["files"]]
    assert files == [str(folder / "b.gear"), str(folder / "sub" / "a.gear"), str(PLANETARY)]
    (tmp_path / "empty").mkdir()
    assert _run(["check", str(tmp_path / "empty")]) == 2


def test_analyze_several_files_heads_each_report_with_its_path(tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    pair = tmp_path / "pair.gear"
    pair.write_text(PAIR, encoding="utf-8")
    bad = tmp_path / "bad.gear"
    bad.write_text(BAD_TEXT, encoding="utf-8")
    assert _run(["analyze", str(pair), str(PLANETARY), "--format", "md", "--color", "never"]) == 0
    out = capsys.readouterr().out   # reports name files relative to the working folder
    assert out.index(os.path.relpath(pair)) < out.index(os.path.relpath(PLANETARY))
    assert _run(["analyze", str(pair), str(bad), "--color", "never"]) == 1
    captured = capsys.readouterr()
    assert os.path.relpath(pair) in captured.out and "error[mesh-module-mismatch]" in captured.err
    assert _run(["analyze", str(tmp_path), "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert [f["file"] for f in data["files"]] == [os.path.relpath(bad), os.path.relpath(pair)]
    html = tmp_path / "both.html"
    assert _run(["analyze", str(pair), str(PLANETARY), "-o", str(html)]) == 0
    text = html.read_text(encoding="utf-8")
    assert text.count("<!DOCTYPE html>") == 1 and os.path.relpath(pair) in text and os.path.relpath(PLANETARY) in text
    alone = 0   # the diagrams of both files are kept in the one document
    for one in (pair, PLANETARY):
        assert _run(["analyze", str(one), "-o", str(tmp_path / "one.html")]) == 0
        alone += (tmp_path / "one.html").read_text(encoding="utf-8").count("<svg")
    assert alone > 0 and text.count("<svg") == alone


# ------------------------------------------------------------------ -V, did-you-mean, colour

def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    from gearlang import __version__

    assert _run(["-V"]) == 0
    assert capsys.readouterr().out.strip() == f"gearlang {__version__}"


@pytest.mark.parametrize("argv, hint", [(["chek", "x.gear"], "`check`"),
                                        (["analyze", "x.gear", "--formt", "json"], "`--format`"),
                                        (["analyze", "x.gear", "--format", "jsn"], "`json`"),
                                        (["cad", "x.gear", "--chek"], "`--check`"),
                                        (["--verison"], "`--version`")])
def test_did_you_mean(argv: list[str], hint: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert _run(argv) == 2
    assert f"did you mean {hint}?" in capsys.readouterr().err


@pytest.mark.parametrize("env, choice, coloured", [
    ({"FORCE_COLOR": "1"}, "auto", True),
    ({"FORCE_COLOR": "1", "NO_COLOR": "1"}, "auto", False),
    ({"FORCE_COLOR": "1", "TERM": "dumb"}, "auto", False),
    ({"NO_COLOR": "1"}, "always", True),                 # the flag beats the environment
    ({"FORCE_COLOR": "1"}, "never", False),
    ({"FORCE_COLOR": ""}, "auto", False),                # empty: unset, as rich reads it
])
def test_colour_variables(env: dict[str, str], choice: str, coloured: bool,
                          monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    for name in ("FORCE_COLOR", "NO_COLOR", "TERM"):
        monkeypatch.delenv(name, raising=False)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    _stdin(monkeypatch, BAD_TEXT)
    assert _run(["check", "-", "--color", choice]) == 1
    assert ("\x1b[" in capsys.readouterr().err) is coloured


# ------------------------------------------------------------------ every misuse exits 2

def _misuses(spec: str, empty: str) -> list[list[str]]:
    commands = ("check", "fmt", "dump", "analyze", "plot", "cad", "codegen", "search", "states")
    out: list[list[str]] = [[], ["chek", spec], ["--frobnicate"]]
    for command in commands:
        out += [[command], [command, spec, "--frobnicate"], [command, spec, "--color", "purple"]]
    out += [
        ["check", empty], ["check", spec, "--deny", "errors"], ["check", spec, "--limit", "toeth=5"],
        ["analyze", empty], ["analyze", spec, "--format", "pdf"], ["analyze", spec, "-o", "r.xyz"],
        ["analyze", spec, "-o", "r.html", "--format", "md"],
        ["plot", spec, "-o", "-"], ["plot", spec, "-o", "x.png", "--format", "svg"],
        ["plot", spec, "--train", "nope"], ["plot", spec, "--format", "gif"],
        ["cad", spec, "-o", "-"], ["cad", spec, "--at", "sideways"], ["cad", spec, "-o", "x.doc"],
        ["cad", spec, "--train", "nope"], ["cad", spec, "--state", "nope"],
        ["codegen", spec], ["codegen", spec, "-o", "x.py", "--at", "sideways"],
        ["codegen", spec, "-o", "x.py", "--train", "nope"],
        ["search", spec, "-o", "-"], ["search", spec, "-o", "r.txt"], ["search", spec, "--keep", "0"],
        ["search", spec, "--workers", "two"], ["search", spec, "--workers", "2", "--scheduler", "x"],
        ["search", spec, "--deny", "undercutt"], ["search", spec, "--deny", "errors"],
        ["states", spec, "--format", "csv"], ["states", spec, "--train", "nope"],
        ["analyze", spec, "--train", "nope"], ["analyze", spec, "--train", "nope", "--format", "json"],
        ["search", spec, "--train", "nope"], ["dump", spec, "--format", "json"],
        ["fmt", spec, "--format", "json"],
    ]
    return out


def test_every_misuse_is_a_usage_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR, encoding="utf-8")
    (tmp_path / "empty").mkdir()
    for argv in _misuses(str(spec), str(tmp_path / "empty")):
        status = _run(argv)
        out, err = capsys.readouterr()
        assert status == 2, (argv, status, err)
        assert "internal-error" not in err and "Traceback" not in err, (argv, err)
        assert '"internal-error"' not in out, (argv, out)
        assert "error" in err or "unknown-train" in out or argv == [], (argv, err)   # JSON: on stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty", "pair.gear"]   # nothing written


def test_a_misuse_in_a_real_process_prints_no_traceback(tmp_path: Path) -> None:
    import subprocess
    import sys

    for argv in (["analyze", "-o", "r.html", "--format", "md", str(PLANETARY)], ["plot", "x", "-o", "-"]):
        done = subprocess.run([sys.executable, "-m", "gearlang", *argv], capture_output=True, text=True,
                              cwd=tmp_path, timeout=300)
        assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr


# ------------------------------------------------------------------ cad progress, codegen -o DIR

@pytest.mark.cad
def test_cad_progress_counts_every_unit_and_the_summary_the_true_total(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    from gearlang.commands import cad

    seen: list[tuple[str, int, int]] = []

    class Recording(cad.Progress):
        def _show(self, message: str | None = None) -> None:
            seen.append((message or "", self.done, self.total))

    monkeypatch.setattr(cad, "Progress", Recording)
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR, encoding="utf-8")
    out = tmp_path / "pair.step"
    assert _run(["cad", str(spec), "-o", str(out), "--check", "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    first = next(entry for entry in seen if entry[0])
    assert first == ("compiling", 0, 4 + 1)                          # shown before the slow imports
    # 4 stages + 2 gear solids + 2 solids checked + 1 mesh x 3 angles + the write
    assert seen[-1][1:] == (4 + 2 + 2 + 3 + 1, 4 + 2 + 2 + 3 + 1)
    assert all(done <= total for _, done, total in seen)
    assert [t for _, _, t in seen] == sorted(t for _, _, t in seen)    # the total never shrinks
    stages = summary["stage_seconds"]
    assert set(stages) >= {"loading build123d", "compiling and laying out", "building", "checking", "writing"}
    # each figure is rounded to the millisecond: the stages' sum may pass the total by half a
    # millisecond a figure (it did, 8.758 against 8.757 on a fresh clone)
    assert summary["total_seconds"] >= sum(stages.values()) - 0.0005 * (len(stages) + 1)
    assert summary["total_seconds"] >= summary["build_seconds"]


@pytest.mark.cad
def test_codegen_into_a_folder_and_to_stdout(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR, encoding="utf-8")
    folder = tmp_path / "scripts"
    folder.mkdir()
    assert _run(["codegen", str(spec), "-o", str(folder)]) == 0
    script = (folder / "pair.py").read_text(encoding="utf-8")
    compile(script, "pair.py", "exec")
    capsys.readouterr()
    assert _run(["codegen", str(spec), "-o", "-"]) == 0
    assert capsys.readouterr().out == script
    assert _run(["codegen", str(spec), "-o", str(tmp_path / "missing" / "x.py")]) == 2   # an unusable -o: a misuse
    assert "error[cannot-write-file]" in capsys.readouterr().err


@pytest.mark.cad
def test_cad_progress_starts_before_the_slow_imports(tmp_path: Path) -> None:
    import os
    import subprocess
    import sys

    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR, encoding="utf-8")
    # the process stops at the first progress step (exit 3): what it shows, and which slow
    # modules were loaded by then, is all this test reads; the build after it is the other
    # cad tests' (tests/test_cad_assembly.py runs the command whole)
    code = ("import os, sys\nfrom gearlang.commands import cad\n"
            "class Seen(cad.Progress):\n"
            "    def __call__(self, message, advance=1):\n"
            "        print([(message, 'sympy' in sys.modules, 'build123d' in sys.modules)], flush=True)\n"
            "        os._exit(3)\n"
            "cad.Progress = Seen\nfrom gearlang.cli import main\n"
            f"status = main(['cad', {str(spec)!r}, '--format', 'json'])\nsys.exit(status)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                          cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode == 3, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "[('compiling', False, False)]"


@pytest.mark.cad
def test_cad_of_a_spec_with_errors_reports_them_without_loading_build123d(tmp_path: Path) -> None:
    """The spec is compiled first: its errors come before build123d's seconds of import."""
    import os
    import subprocess
    import sys

    spec = tmp_path / "bad.gear"
    spec.write_text(PAIR.replace("teeth = 20", "teeth = 20.5"), encoding="utf-8")
    code = ("import sys\nfrom gearlang.cli import main\nstatus = main(['cad', 'bad.gear'])\n"
            "print('build123d' in sys.modules, 'OCP' in sys.modules)\nsys.exit(status)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                          cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode == 1, done.stderr
    assert "error[teeth-not-integer]" in done.stderr and "Traceback" not in done.stderr
    assert done.stdout.strip() == "False False"


@pytest.mark.parametrize("command", ["dump", "states", "plot", "search"])
def test_a_folder_given_to_a_one_file_command_is_a_misuse(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    """It was `import-not-a-file` (exit 1), whose help spoke of an import nobody wrote."""
    folder = str(PLANETARY.parent)
    assert main([command, folder]) == 2
    err = capsys.readouterr().err
    assert f"`gearlang {command}` takes one .gear file" in err and "Traceback" not in err


def test_states_of_a_file_without_a_train_is_a_misuse(capsys: pytest.CaptureFixture[str]) -> None:
    """It printed nothing and exited 0 (a review, H34), where analyze and cad explain."""
    iso53 = ROOT / "stdlib" / "tooth_systems" / "iso53.gear"
    assert main(["states", str(iso53)]) == 2
    assert "declares no `train`" in capsys.readouterr().err


@pytest.mark.parametrize("command, spec", [("analyze", "examples/reducer.gear"),
                                           ("states", "examples/simpson_3speed.gear"),
                                           ("search", "examples/planetary_search.gear")])
def test_json_names_an_absolute_spec_relative_to_the_working_folder(
        command: str, spec: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    # docs/json.md: `file` is relative to the working folder, so a report handed on does not
    # carry the machine's folders; search and states printed the absolute path as given
    monkeypatch.chdir(tmp_path)
    given = ROOT / spec
    assert given.is_absolute()
    _run([command, str(given), "--format", "json"])
    data = json.loads(capsys.readouterr().out)
    assert data["file"] == os.path.relpath(given, tmp_path)
    assert not os.path.isabs(data["file"])
