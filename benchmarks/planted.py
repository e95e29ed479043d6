"""Planted bugs: does the suite catch a known wrong answer? (issue 13, "Done when").

For each planted bug the tool copies the project (gearlang/, tests/, examples/, ... without
.git) to a temp folder, applies the bug as exact text substitutions (regexes that must each
match exactly once, else the tool stops: the bug list has to stay in step with the code), runs that bug's short list of tests there with
`pytest -p no:xdist -x -q`, and prints a table: bug, tests run, the test that caught it
(the first failure) or SURVIVED. The worktree itself is never written.

    python benchmarks/planted.py                  # every bug
    python benchmarks/planted.py --only power-sign bevel-virtual
    python benchmarks/planted.py --baseline       # also run each list on the unplanted copy
    python benchmarks/planted.py --only bevel-virtual --tests tests/test_pairs.py::test_x
    python benchmarks/planted.py --root /work/main  # the same bugs against another checkout
Exit status: 0 when every bug is caught (and every baseline passes), 1 otherwise.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COPIED = ("gearlang", "grammar", "stdlib", "examples", "tests", "docs", "benchmarks", "pyproject.toml",
          "README.md")


@dataclass(frozen=True)
class Bug:
    """One planted bug: where, the regex and its replacement, and the tests that must catch it."""

    name: str
    what: str
    path: str            # file relative to the project root
    edits: tuple[tuple[str, str], ...]   # (regex, replacement) pairs, each matching once
    tests: tuple[str, ...]
    variants: tuple[tuple[tuple[str, str], ...], ...] = ()   # other spellings of the code


FLANK_TESTS = ("tests/test_cad_outlines.py::test_flank_is_the_involute_of_its_own_pressure_angle",
               "tests/test_cad.py::test_deviation_across_pressure_angles")

BUGS: tuple[Bug, ...] = (
    Bug("willis-internal",
        "Willis: the carrier coefficient of an internal mesh given the external sign "
        "(-(N_a - N_b) written -(N_a + N_b))",
        "gearlang/analysis/kinematics/closure.py",
        # the carrier's coefficient -(na + s * nb), s = -1 for an internal mesh: use +1 there
        ((r"(row\[c\]\s*\+=\s*-\(\s*na\s*\+\s*)s(\s*\*\s*nb\s*\))",
          r"\1(1 if edge.kind is MeshKind.INTERNAL else s)\2"),),
        ("tests/test_kinematics.py",),
        # main after the `closure` merge: terms (c, -(na + snb)) and linear_row's (-s, nb)
        (((r"(terms\.append\(\(c,\s*-\(\s*na\s*\+\s*)snb(\s*\)\)\))",
           r"\1(nb if edge.kind is MeshKind.INTERNAL else snb)\2"),
          (r"(linear\(\[\(-1,\s*na\),\s*\()-s(,\s*nb\)\]\))",
           r"\1-(1 if edge.kind is MeshKind.INTERNAL else s)\2")),)),
    Bug("grubler-joins",
        "Grübler: a join of k members counted k joints instead of k - 1",
        "gearlang/analysis/kinematics/mobility.py",
        ((r"(k\s*\+=\s*len\(group\))\s*-\s*1\b", r"\1"),),
        ("tests/test_mobility.py",)),
    Bug("bevel-virtual",
        "bevel virtual teeth z / cos(delta) written z * cos(delta)",
        "gearlang/analysis/geometry/spatial.py",
        ((r"z1\s*/\s*sympy\.cos\(delta1\),\s*z2\s*/\s*sympy\.cos\(delta2\)",
          "z1 * sympy.cos(delta1), z2 * sympy.cos(delta2)"),),
        ("tests/test_pairs.py",)),
    Bug("power-sign",
        "the sign of the absolute mesh power flipped",
        "gearlang/analysis/power.py",
        ((r"(absolute\s*=\s*sympy\.cancel\()-(torque_a\s*\*\s*system\.speed\(speeds,\s*a\)\))",
          r"\1\2"),
         (r"(absolute\s*=\s*sympy\.cancel\()(torque_b\s*\*\s*system\.speed\(speeds,\s*b\)\))",
          r"\1-\2")),
        ("tests/test_power.py",)),
    Bug("flank-20deg",
        "the flank involute hard-coded to 20 deg (pressure angle and base circle)",
        "gearlang/cad/profiles/involute.py",
        ((r"(    alpha = )spec\.transverse_pressure_angle\n(    r, rb = spec\.pitch_radius, )spec\.base_radius\n",
          r"\1math.radians(20.0)\n\2spec.pitch_radius * math.cos(alpha)\n"),),
        FLANK_TESTS),
    Bug("flank-20deg-angle",
        "the flank's pressure angle hard-coded to 20 deg (thickness and involute offset), the base "
        "circle kept",
        "gearlang/cad/profiles/involute.py",
        ((r"(    alpha = )spec\.transverse_pressure_angle\n(    r, rb = spec\.pitch_radius, spec\.base_radius\n)",
          r"\1math.radians(20.0)\n\2"),),
        FLANK_TESTS),
)


def plant(root: Path, bug: Bug) -> None:
    """Apply `bug` to the copy at `root`; stop loudly when the target text has moved."""
    path = root / bug.path
    original = path.read_text(encoding="utf-8")
    misses = []
    for edits in (bug.edits, *bug.variants):   # the first spelling whose every edit matches once
        text = original
        for pattern, replacement in edits:
            text, n = re.subn(pattern, replacement, text, flags=re.MULTILINE)
            if n != 1:
                misses.append(f"{n} matches of {pattern!r}")
                break
        else:
            path.write_text(text, encoding="utf-8")
            return
    raise SystemExit(f"planted.py: bug `{bug.name}` in {bug.path}: {'; '.join(misses)} "
                     "(expected 1 each): update BUGS to the current code")


def copy_project(source: Path, dest: Path) -> None:
    """Copy what the tests read (package, grammar, stdlib, examples, tests, docs) to `dest`."""
    ignore = shutil.ignore_patterns("__pycache__", ".pytest_cache", "*.pyc", ".mypy_cache")
    for name in COPIED:
        src = source / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=ignore)
        elif src.exists():
            shutil.copy2(src, dest / name)


def run_tests(root: Path, tests: tuple[str, ...], python: str) -> tuple[str | None, str]:
    """Run `tests` in the copy; (first failing test or None, pytest's last lines)."""
    env = dict(os.environ, PYTHONPATH=str(root), PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.run([python, "-m", "pytest", "-p", "no:xdist", "-p", "no:cacheprovider",
                           "-x", "-q", *tests], cwd=root, env=env, capture_output=True, text=True)
    out = proc.stdout + proc.stderr
    failed = re.findall(r"^(?:FAILED|ERROR) (\S+)", out, flags=re.MULTILINE)
    tail = "\n".join(out.strip().splitlines()[-3:])
    if proc.returncode == 0:
        return None, tail
    # only a failing test counts: a copy that does not import, a test id that is gone or a
    # pytest usage error means BUGS is out of step with the code, not that a bug was caught
    if proc.returncode != 1 or not failed or "ERROR collecting" in out:
        raise SystemExit(f"planted.py: pytest exited {proc.returncode} without a failing test "
                         f"(collection or usage error):\n{out[-2000:]}")
    return failed[0], tail


def main(argv: list[str] | None = None) -> int:
    """Plant each chosen bug in its own copy, run its tests, print the table (markdown)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", metavar="BUG", help="run only these bugs (by name)")
    parser.add_argument("--baseline", action="store_true",
                        help="first run each bug's tests on the unplanted copy (they must pass)")
    parser.add_argument("--python", default=sys.executable, help="the interpreter to run pytest with")
    parser.add_argument("--list", action="store_true", help="list the bugs and their substitutions")
    parser.add_argument("--root", type=Path, default=ROOT,
                        help="the checkout to copy (default: this one), e.g. main before a branch")
    parser.add_argument("--tests", nargs="+", metavar="TEST",
                        help="run these tests instead of each bug's own list (does one new test kill it?)")
    args = parser.parse_args(argv)
    bugs = [b for b in BUGS if not args.only or b.name in args.only]
    if args.only and len(bugs) != len(args.only):
        parser.error(f"unknown bug; known: {', '.join(b.name for b in BUGS)}")
    if args.tests:
        bugs = [replace(b, tests=tuple(args.tests)) for b in bugs]
    if args.list:
        for b in bugs:
            print(f"{b.name}: {b.what}\n  {b.path}:")
            for k, edits in enumerate((b.edits, *b.variants)):
                for pattern, replacement in edits:
                    print(f"    {'or ' if k else ''}{pattern!r} -> {replacement!r}")
            print(f"  tests: {' '.join(b.tests)}")
        return 0
    rows = [("bug", "tests run", "result", "seconds")]
    ok = True
    for bug in bugs:
        with tempfile.TemporaryDirectory(prefix=f"planted-{bug.name}-") as tmp:
            root = Path(tmp)
            copy_project(args.root, root)
            if args.baseline:
                failed, tail = run_tests(root, bug.tests, args.python)
                if failed is not None:
                    print(f"baseline of `{bug.name}` fails ({failed}):\n{tail}", file=sys.stderr)
                    ok = False
                    rows.append((bug.name, " ".join(bug.tests), f"BASELINE FAILS: {failed}", "-"))
                    continue
            plant(root, bug)
            start = time.perf_counter()
            failed, _ = run_tests(root, bug.tests, args.python)
            seconds = f"{time.perf_counter() - start:.0f}"
        ok &= failed is not None
        rows.append((bug.name, " ".join(bug.tests), f"caught by {failed}" if failed else "SURVIVED", seconds))
        print(f"{bug.name}: {rows[-1][2]}", file=sys.stderr, flush=True)
    widths = [max(len(r[i]) for r in rows) for i in range(4)]
    rows.insert(1, tuple("-" * w for w in widths))
    for r in rows:
        print("| " + " | ".join(c.ljust(w) for c, w in zip(r, widths)) + " |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
