"""An analysis-only install (issue 16, item 8): without the `cad` extra (build123d, OCP) or
the `plot` extra (matplotlib), `cad`, `codegen` and `plot` end in `missing-extra` with the
pip command (exit 2, never an internal error), and check/analyze work as before. The
missing packages are simulated by a finder on sys.meta_path that refuses them, in a
subprocess so this process's imports are untouched (one for every command of this module)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PLANETARY = ROOT / "examples" / "seed" / "planetary.gear"

REFUSE = """
import contextlib, io, json, os, sys, traceback
tried = set()
class Refuse:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {blocked!r}:
            tried.add(name)
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
        return None
sys.meta_path.insert(0, Refuse())
from gearlang.cli import main
for cwd, argv in {runs!r}:   # the first run's TRIED counts the import of gearlang.cli too
    os.chdir(cwd)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main(argv)
        except SystemExit as exc:
            status = exc.code
        except BaseException:
            status = "raised"
            traceback.print_exc()
    print(json.dumps([status, out.getvalue(), err.getvalue() + f"TRIED {{sorted(tried)}}"]))
    tried.clear()
"""
BLOCKED = {"build123d", "OCP", "matplotlib"}
MISSING = [
    (["cad", str(PLANETARY)], "cad"),
    (["cad", str(PLANETARY), "-o", "out.step", "--format", "json"], "cad"),
    (["codegen", str(PLANETARY), "-o", "out.py"], "cad"),
    (["plot", str(PLANETARY), "-o", "plots"], "plot"),
]
WORKING = [["check", str(PLANETARY)], ["analyze", str(PLANETARY), "--format", "md", "-o", "r.md"],
           ["states", str(ROOT / "examples" / "simpson_3speed.gear")],
           ["analyze", str(PLANETARY), "--format", "html", "-o", "r.html"]]


@dataclass
class Run:
    cwd: Path
    status: object
    stdout: str
    stderr: str


def _without(blocked: set[str], runs: list[tuple[Path, list[str]]]) -> list[Run]:
    """Each of `runs` (a folder and the argv of `gearlang.cli.main`) in turn, in one fresh
    interpreter that refuses to import `blocked`: the exit status, stdout, and stderr ending
    in `TRIED [...]`, the blocked modules that run tried to import. One process for all
    (each is a start of python, sympy and gearlang saved); the analysis-only runs come
    first, so what they try is tried in a process no CAD command has touched."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NO_COLOR": "1"}
    env.pop("GEARLANG_DEBUG", None)
    code = REFUSE.format(blocked=sorted(blocked), runs=[(str(cwd), argv) for cwd, argv in runs])
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert len(lines) == len(runs), done.stdout + done.stderr
    return [Run(cwd, *json.loads(line)) for (cwd, _), line in zip(runs, lines)]


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Run]:
    """Every run of this module, by its argv joined with spaces, each in its own empty folder."""
    argvs = WORKING + [argv for argv, _ in MISSING]
    folders = [tmp_path_factory.mktemp("extras") for _ in argvs]
    return {" ".join(argv): run for argv, run in zip(argvs, _without(BLOCKED, list(zip(folders, argvs))))}


@pytest.mark.parametrize("argv, extra", MISSING)
def test_a_missing_extra_is_a_diagnostic_with_the_pip_command(argv: list[str], extra: str,
                                                              runs: dict[str, Run]) -> None:
    done = runs[" ".join(argv)]
    out = done.stdout + done.stderr
    assert done.status == 2, out
    assert "missing-extra" in out and f"pip install 'gearlang-compiler[{extra}]'" in out, out
    assert "internal-error" not in out and "Traceback" not in out, out
    assert list(done.cwd.iterdir()) == []          # nothing written


def test_analysis_needs_neither_extra(runs: dict[str, Run]) -> None:
    for argv in WORKING[:3]:
        done = runs[" ".join(argv)]
        assert done.status == 0, done.stderr
        assert "TRIED []" in done.stderr, done.stderr   # never even tried
    # the HTML report draws its diagrams with matplotlib when it is there; without it the
    # page is whole and says what it left out
    done = runs[" ".join(WORKING[3])]
    assert done.status == 0, done.stderr
    assert "TRIED ['matplotlib']" in done.stderr, done.stderr
    page = (done.cwd / "r.html").read_text(encoding="utf-8")
    assert "diagrams not drawn: matplotlib is not installed" in page and page.rstrip().endswith("</html>")
