"""`gearlang cad --check` on every example, with the figures the issue asks for.

    python benchmarks/cad_examples.py

For each train of examples/: build time, solids valid and closed, every meshing pair at
three input angles across one pitch (OCCT boolean overlap as a fraction of the smaller
solid, minimum distance against half the normal backlash), the planets' phase errors.
Prints one line per train and the worst figures; exits 1 if any check fails.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _trains() -> list[tuple[Path, str]]:
    """(file, train) for every train of every example (`gearlang cad` builds one a run)."""
    from gearlang.frontend import compile_file
    out = []
    for path in sorted((ROOT / "examples").rglob("*.gear")):
        model = compile_file(path).model
        out += [(path, train.name) for train in model.trains]
    return out


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.parse_args()
    failed = False
    worst_overlap = 0.0
    worst_gap = 0.0
    meshes = solids = 0
    for path, train in _trains():
        started = time.perf_counter()
        run = subprocess.run([sys.executable, "-m", "gearlang", "cad", str(path), "--check",
                              "--train", train, "--format", "json"], capture_output=True,
                             text=True, cwd=ROOT)
        took = time.perf_counter() - started
        name = f"{path.relative_to(ROOT)} {train}"
        summary = json.loads(run.stdout)
        if "check" not in summary:   # refused before any geometry: the diagnostics say why
            codes = sorted({d["code"] for d in summary["diagnostics"] if d["severity"] == "error"})
            print(f"{name}: refused {codes} ({took:.1f} s)")
            continue
        check = summary["check"]
        solids += len(check["solids"])
        meshes += len(check["meshes"])
        overlap = max((m["overlap_relative"] for m in check["meshes"]), default=0.0)
        gap = max((abs(m["min_distance_mm"] - m["expected_distance_mm"]) for m in check["meshes"]),
                  default=0.0)
        worst_overlap, worst_gap = max(worst_overlap, overlap), max(worst_gap, gap)
        failed |= not check["ok"]
        print(f"{name}: {len(check['solids'])} solids, {len(check['meshes'])} mesh checks, "
              f"worst overlap {overlap:.2e}, worst |distance - expected| {gap * 1000:.4f} um, "
              f"build {summary['build_seconds']:.2f} s, all {took:.1f} s, "
              f"{'ok' if check['ok'] else 'FAILED'}")
    print(f"{solids} solids, {meshes} mesh checks: worst overlap {worst_overlap:.2e} of the "
          f"smaller solid, worst distance error {worst_gap * 1000:.4f} um")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
