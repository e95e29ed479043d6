"""Cold-start latency of gearlang's commands beside the sympy import floor, in one run.

Each command is a whole new process, as a user or CI runs it: `python -c pass`, the floor
`python -c "import sympy"` (what any sympy program pays), the same import with gearlang's
collector settings (gearlang.cli.run: how much of a ratio is the collector), `gearlang
check` of the seed planetary and of the eight-speed automatic (examples/zf_8hp.gear), and `gearlang analyze
--format json` of the automatic. The commands take turns within every repeat, so load on
the machine falls on all of them alike; each is timed --repeat times and its median shown
with its ratio to the floor's median (ratios are fairer than seconds on a shared machine).
The load average is printed before and after.

One warm-up round runs first: it writes the bytecode and the parser's cached tables, as an
installed gearlang has them (PYTHONDONTWRITEBYTECODE is removed for the children).

    python benchmarks/latency.py               # 5 repeats
    python benchmarks/latency.py --repeat 9
    python benchmarks/latency.py --baseline /tmp/old   # and an older tree's gearlang, in turn

`--baseline DIR` times each gearlang command a second time from another checkout (DIR on
PYTHONPATH, run in DIR), in the same rounds, for before/after figures under one load.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PY = sys.executable

# (label, argv, target ratio to the floor or None)
COMMANDS: list[tuple[str, list[str], float | None]] = [
    ("python -c pass", [PY, "-c", "pass"], None),
    ("import sympy (floor)", [PY, "-c", "import sympy"], None),
    ("import sympy, gearlang's gc settings", [PY, "-c", "import gc; gc.set_threshold(10000, 10, 10); "
                                            "import sympy; gc.freeze()"], None),
    ("check seed/planetary", [PY, "-m", "gearlang", "check", "examples/seed/planetary.gear"], 1.15),
    ("check zf_8hp", [PY, "-m", "gearlang", "check", "examples/zf_8hp.gear"], 1.3),
    ("analyze zf_8hp --format json",
     [PY, "-m", "gearlang", "analyze", "examples/zf_8hp.gear", "--format", "json"], 2.0),
]
FLOOR = "import sympy (floor)"


def environment(root: Path = ROOT) -> dict[str, str]:
    env = {**os.environ, "PYTHONPATH": str(root)}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env.pop("GEARLANG_NO_CACHE", None)
    return env


def run_once(argv: list[str], env: dict[str, str], cwd: Path = ROOT) -> float:
    """Wall seconds of one process, from spawn to exit (its output is discarded)."""
    start = time.perf_counter()
    done = subprocess.run(argv, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    seconds = time.perf_counter() - start
    if done.returncode not in (0, 1):   # 1: the spec has errors (check says so); else a failure
        raise SystemExit(f"{' '.join(argv[1:])} exited {done.returncode}:\n{done.stderr[-2000:]}")
    return seconds


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f} {five:.2f} {fifteen:.2f} (1, 5, 15 min; {os.cpu_count()} cores)"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--baseline", type=Path, help="another checkout, timed in the same rounds")
    args = parser.parse_args(argv)
    runs = [(label, command, target, ROOT, environment()) for label, command, target in COMMANDS]
    if args.baseline is not None:
        base = args.baseline.resolve()
        runs += [(f"{label} [{base.name}]", command, target, base, environment(base))
                 for label, command, target in COMMANDS if target is not None]
    import sympy

    print(f"Python {platform.python_version()}, sympy {sympy.__version__}, {platform.machine()}")
    print(f"load before: {load()}")
    for _, command, _, cwd, env in runs:   # warm-up: bytecode and the parser's tables
        run_once(command, env, cwd)
    times: dict[str, list[float]] = {label: [] for label, *_ in runs}
    for _ in range(args.repeat):
        for label, command, _, cwd, env in runs:
            times[label].append(run_once(command, env, cwd))
    after = load()
    floor = statistics.median(times[FLOOR])
    print(f"\n| command | median s (of {args.repeat}) | min s | / floor | target |")
    print("|---|---:|---:|---:|---:|")
    for label, _, target, _, _ in runs:
        median = statistics.median(times[label])
        mark = "" if target is None else f"<= {target:g}x " + ("met" if median / floor <= target else "NOT met")
        print(f"| {label} | {median:.3f} | {min(times[label]):.3f} | {median / floor:.2f}x | {mark} |")
    print(f"\nload after: {after}")


if __name__ == "__main__":
    main()
