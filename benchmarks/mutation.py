"""Mutation testing of a seeded random sample of mutants (issue 13, item 2), with mutmut 3.

    python benchmarks/mutation.py --room analysis --sample 200 --seed 1
    python benchmarks/mutation.py --room semantics --sample 100 --seed 1 --jobs 1
    python benchmarks/mutation.py --room profiles --module involute --sample 0   # every mutant
    python benchmarks/mutation.py --module kinematics.mobility --sample 0 \
        --tests tests/test_mobility.py tests/fuzz/test_fuzz_oracle.py             # one module
    python benchmarks/mutation.py --room analysis --list                         # counts only
    python benchmarks/mutation.py --room analysis --sample 200 --seed 1 --report  # no run

mutmut (configured in pyproject.toml, [tool.mutmut]) copies gearlang/ to mutants/, writes
every mutant of gearlang/analysis, gearlang/semantics and gearlang/cad/profiles into it,
runs the selected tests once to learn which tests reach which function (cached in
mutants/), then runs each chosen mutant against the tests that reach it, stopping at the
first failure. All mutants of analysis/ take hours on two cores, so this draws
`random.Random(seed).sample` of the sorted mutant names of one room (`--sample 0`: all)
and prints the score with a 95 % Wilson interval and the diff of every survivor.
Analysis and semantics mutants run the non-CAD test selection of pyproject.toml;
`--room profiles` swaps in the outline and inspection tests (build123d needed), `--tests`
any list. Only the room (or `--module`) is mutated: writing the ~25,000 mutants of all
three rooms takes libcst most of an hour on the loaded two cores.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

ROOMS = {"analysis": "gearlang.analysis.", "semantics": "gearlang.semantics.",
         "profiles": "gearlang.cad.profiles."}
PROFILE_TESTS = ["tests/test_cad_outlines.py", "tests/test_cad_inspection.py",
                 "tests/test_cad_noncircular.py", "tests/test_cad_harmonic.py",
                 "tests/test_cad.py", "tests/test_mutants_profiles.py"]
DETECTED = ("killed", "timeout", "caught by type check", "segfault")
FUZZ_EXAMPLES = "60"   # per fuzz test under mutation: a survivor runs every covering test


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The 95 % Wilson score interval of a proportion k/n (better than k/n +- 1.96 s near 1)."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def only_mutate(room: str, module: str | None) -> list[str]:
    """The glob of the files to mutate: a room's folder, or one module of it."""
    folder = ROOMS[room].rstrip(".").replace(".", "/")
    return [f"{folder}/{module.replace('.', '/')}.py"] if module else [f"{folder}/*"]


def generate(jobs: int) -> None:
    """Write mutants/ (mutmut only rewrites files whose source changed)."""
    from mutmut.__main__ import copy_also_copy_files, copy_src_dir, create_mutants
    from mutmut.utils.file_utils import setup_source_paths

    os.makedirs("mutants", exist_ok=True)
    copy_src_dir()
    copy_also_copy_files()
    setup_source_paths()
    create_mutants(jobs)


def results() -> dict[str, int | None]:
    """Every mutant's name and exit code (None: not run yet), from mutants/**/*.meta."""
    found: dict[str, int | None] = {}
    for meta in sorted((ROOT / "mutants" / "gearlang").rglob("*.py.meta")):
        found.update(json.loads(meta.read_text(encoding="utf-8"))["exit_code_by_key"])
    return found


def chosen(names: list[str], room: str, module: str | None, sample: int, seed: int) -> list[str]:
    prefix = ROOMS[room] + (module + "." if module else "")
    pool = sorted(n for n in names if n.startswith(prefix))
    if sample and sample < len(pool):
        return sorted(random.Random(seed).sample(pool, sample))
    return pool


def report(picked: list[str], codes: dict[str, int | None]) -> int:
    """Print the score of `picked` and the survivors' diffs; 0 when each was run."""
    from mutmut.__main__ import show
    from mutmut.stats import status_by_exit_code

    status = {n: status_by_exit_code[codes.get(n)] for n in picked}
    counts: dict[str, int] = {}
    for s in status.values():
        counts[s] = counts.get(s, 0) + 1
    ran = [n for n, s in status.items() if s not in ("not checked", "skipped")]
    killed = sum(1 for n in ran if status[n] in DETECTED)
    low, high = wilson(killed, len(ran))
    print("statuses: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    if ran:
        print(f"score: {killed}/{len(ran)} = {100 * killed / len(ran):.1f} % killed "
              f"(95 % Wilson interval {100 * low:.1f} ... {100 * high:.1f} %)")
    for n in picked:
        if status[n] in ("survived", "no tests", "suspicious"):
            show.callback(n)   # type: ignore[misc]
    return 0 if len(ran) == len(picked) else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--room", choices=sorted(ROOMS), default="analysis")
    parser.add_argument("--module", help="only this module of the room (dotted, e.g. power or kinematics.closure)")
    parser.add_argument("--sample", type=int, default=200, help="mutants drawn (0: every one)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2, help="mutants run at once")
    parser.add_argument("--list", action="store_true", help="only count the mutants per module")
    parser.add_argument("--report", action="store_true", help="only print the stored results")
    parser.add_argument("--tests", nargs="+", help="the test selection (default: pyproject's)")
    args = parser.parse_args(argv)
    os.chdir(ROOT)
    os.environ.setdefault("GEARLANG_FUZZ_EXAMPLES", FUZZ_EXAMPLES)
    from mutmut.configuration import config

    config().only_mutate = only_mutate(args.room, args.module)
    if args.room == "profiles":
        config().pytest_add_cli_args_test_selection = PROFILE_TESTS
    if args.tests:
        config().pytest_add_cli_args_test_selection = args.tests
    if not args.report:
        generate(args.jobs)
    codes = results()
    if args.list:
        per: dict[str, int] = {}
        for n in codes:
            module = n.split(".x_")[0].split(".xǁ")[0]
            per[module] = per.get(module, 0) + 1
        for module, count in sorted(per.items()):
            print(f"{count:6} {module}")
        print(f"{len(codes):6} in all")
        return 0
    picked = chosen(list(codes), args.room, args.module, args.sample, args.seed)
    print(f"{len(picked)} mutants of {ROOMS[args.room]}{args.module or ''} (seed {args.seed})", flush=True)
    if not args.report:
        from mutmut.__main__ import cli

        cli.main(args=["run", "--max-children", str(args.jobs), *picked], standalone_mode=False)
        codes = results()
    return report(picked, codes)


if __name__ == "__main__":
    sys.exit(main())
