"""Branch coverage of gearlang/ (issue 13, item 3) with coverage.py, over the non-CAD tests.

    python benchmarks/coverage.py                        # measure, then the room table
    python benchmarks/coverage.py --report               # the table of the stored data
    python benchmarks/coverage.py --tests tests/test_states.py tests/test_units.py
    python benchmarks/coverage.py --append --tests tests/test_hostile.py -- -k "not cad"

The run is `coverage run -m pytest -p no:xdist` over every test file but the CAD ones
(tests/test_cad*.py, tests/test_worm*cad*.py, which need build123d and take most of the
suite's time) and tests/test_packaging.py (it builds a wheel). The CLI tests run gearlang in
child processes: COVERAGE_PROCESS_START makes each child measure itself (coverage's own
.pth file starts it; it is installed with coverage), and COVERAGE_FILE, an absolute path,
makes the children's data land beside the parent's whatever their working folder; the
parts are combined at the end. Settings are pyproject.toml's [tool.coverage.*]. The table
gives, per room, statements and branch arcs apart (the issue's figure is the branch
column) and coverage.py's combined percentage; `--out FILE` keeps the per-file report.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / ".coverage"
CONFIG = ROOT / "pyproject.toml"
ROOMS = ("gearlang/analysis", "gearlang/semantics")   # the two the issue sets a goal for


def non_cad_tests() -> list[str]:
    """Every test file but the CAD ones and the wheel build, relative to the root."""
    found = sorted((ROOT / "tests").rglob("test_*.py"))
    keep = [p for p in found
            if not p.name.startswith("test_cad")
            and not (p.name.startswith("test_worm") and "cad" in p.name)
            and p.name != "test_packaging.py"]
    return [str(p.relative_to(ROOT)) for p in keep]


def measure(tests: list[str], extra: list[str], append: bool = False) -> int:
    """Erase the old data (unless `append`), run pytest under coverage (children too), and
    combine the parts (into the old data with `append`)."""
    env = {**os.environ, "COVERAGE_PROCESS_START": str(CONFIG), "COVERAGE_FILE": str(DATA)}
    env["PYTHONPATH"] = str(ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    cov = [sys.executable, "-m", "coverage"]
    if not append:
        subprocess.run([*cov, "erase", f"--rcfile={CONFIG}"], cwd=ROOT, env=env, check=True)
    run = subprocess.run([*cov, "run", f"--rcfile={CONFIG}", "-p", "-m", "pytest", "-q",
                          "-p", "no:xdist", "-p", "no:cacheprovider", *extra, *tests],
                         cwd=ROOT, env=env)
    subprocess.run([*cov, "combine", f"--rcfile={CONFIG}", "-q", *(["--append"] if append else [])],
                   cwd=ROOT, env=env, check=True)
    return run.returncode


def room_of(path: str, depth: int) -> str:
    """The folder of a measured file, `depth` levels below gearlang/ (modules at the top
    level of gearlang/ count as the room `gearlang`)."""
    parts = Path(path).parts
    return "/".join(parts[:1 + depth]) if len(parts) > 1 + depth else "/".join(parts[:-1])


def table(report: dict) -> str:
    """Per room: statements, branch arcs, and coverage.py's figure (both together)."""
    sums: dict[str, list[int]] = defaultdict(lambda: [0, 0, 0, 0])
    for path, entry in report["files"].items():
        rel = os.path.relpath(path, ROOT) if os.path.isabs(path) else path
        if not rel.startswith("gearlang/"):   # a child that imported another installed copy
            continue
        s = entry["summary"]
        numbers = (s["covered_lines"], s["num_statements"], s["covered_branches"], s["num_branches"])
        rooms = {"gearlang", room_of(rel, 1)}
        if rel.startswith("gearlang/analysis/"):
            rooms.add(room_of(rel, 2))
        for room in rooms:
            for i, n in enumerate(numbers):
                sums[room][i] += n

    def pct(a: int, b: int) -> str:
        return f"{100 * a / b:.1f} %" if b else "-"

    lines = ["| room | statements | branches | coverage.py (both) |", "|---|---|---|---|"]
    order = sorted(sums, key=lambda r: (r != "gearlang", r not in ROOMS, r))
    for room in order:
        ls, ns, lb, nb = sums[room]
        bold = "**" if room in ROOMS or room == "gearlang" else ""
        lines.append(f"| {room} | {ls} / {ns} ({pct(ls, ns)}) | {lb} / {nb} ({pct(lb, nb)}) "
                     f"| {bold}{pct(ls + lb, ns + nb)}{bold} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--report", action="store_true", help="no run: report the stored data")
    parser.add_argument("--tests", nargs="+", help="test files (default: every non-CAD one)")
    parser.add_argument("--append", action="store_true",
                        help="add this run's data to the stored data instead of starting afresh")
    parser.add_argument("--out", type=Path, help="write the per-file report of analysis/ and "
                                                  "semantics/ (missing branches listed) here")
    parser.add_argument("pytest_args", nargs="*", help="after --: more pytest arguments")
    args = parser.parse_args(argv)
    status = 0
    if not args.report:
        status = measure(args.tests or non_cad_tests(), args.pytest_args, args.append)
        print(f"pytest exit status {status}")
    env = {**os.environ, "COVERAGE_FILE": str(DATA)}
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "coverage.json"
        subprocess.run([sys.executable, "-m", "coverage", "json", f"--rcfile={CONFIG}", "-q",
                        "-o", str(out)], cwd=ROOT, env=env, check=True)
        print(table(json.loads(out.read_text())))
    if args.out:
        include = ",".join(f"{room}/*" for room in ROOMS)
        text = subprocess.run([sys.executable, "-m", "coverage", "report", f"--rcfile={CONFIG}",
                               f"--include={include}", "--skip-covered", "-m"], cwd=ROOT, env=env,
                              capture_output=True, text=True, check=True).stdout
        args.out.write_text(text)
    return status


if __name__ == "__main__":
    sys.exit(main())
