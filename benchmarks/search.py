"""Design search, measured: gearlang search against the loops users write by hand.

One run does three problems:

- a split-ring compound planetary (sun, a stepped planet, a fixed and an output ring, 3
  planets evenly spaced) for 1:100 +- 0.5 % with every count <= 150: candidates/s of the
  sweep in-process, against a plain Python loop with fractions.Fraction and a plain float
  loop (the same conditions: ratio, Eq. 1.28 spacing, the stepped-planet phase condition,
  tip clearance), identical solution sets required; then on a LocalCluster of 1 and of 2
  worker processes;
- a clock motion work (12:1 in two stages, reverted, counts 6..150), exact ratio;
- an eight-speed ladder of four simple planetary sets on a fixed topology (three
  range-change sets, sun braked or locked, then a fixed 3.4:1 set), eight state ratios
  within 1 % each.

    PYTHONPATH=. python benchmarks/search.py [--no-cluster] [--scaling-only] [--repeat N]

Figures: the sweep (compiled kernels over every candidate, exact test of the survivors)
apart from the one-off compile (the symbolic analysis) and the full analysis of the kept
designs. `uptime` is printed first: the machine is shared.
"""

from __future__ import annotations

import argparse
import gc
import math
import os
import statistics
import subprocess
import time
from fractions import Fraction as F

from gearlang.frontend import compile_text
from gearlang.limits import Limits, using
from gearlang.search.compile import compile_problem
from gearlang.search.engine import kernels
from gearlang.search.run import search

SPLIT = """
param Ns in 12..150 "sun teeth"
param Np1 in 12..150 "planet step on the sun and the fixed ring"
param Np2 in 12..150 "planet step on the output ring"
train split_ring {
    ground frame
    gear sun (teeth = Ns)
    carrier arm
    body planet { gear p1 (teeth = Np1); gear p2 (teeth = Np2) } x 3
    ring fixed_ring (teeth = Ns + 2*Np1)
    ring output_ring (teeth = Ns + Np1 + Np2)
    revolute sun, arm, fixed_ring, output_ring -> frame
    revolute planet -> arm
    mesh sun -- p1
    mesh p1 -- fixed_ring
    mesh p2 -- output_ring
    require teeth(fixed_ring) <= 150
    require teeth(output_ring) <= 150
    require ratio(sun -> output_ring, held = [fixed_ring]) == 1/100 +- 0.5%
    search { minimize teeth(output_ring); keep 3 }
}
"""

CLOCK = """
param N1 in 6..150 "cannon pinion"
param N2 in 6..150 "minute wheel"
param N3 in 6..150 "minute pinion"
train motion_work {
    ground plate
    body minute_arbor { gear cannon_pinion (teeth = N1) }
    body minute_wheel { gear wheel (teeth = N2); gear pinion (teeth = N3) }
    body hour_pipe    { gear hour_wheel (teeth = N1 + N2 - N3) }
    revolute minute_arbor, minute_wheel, hour_pipe -> plate
    mesh cannon_pinion -- wheel
    mesh pinion -- hour_wheel
    require ratio(minute_arbor -> hour_pipe) == 1/12
    require teeth(hour_wheel) >= 6
    require teeth(hour_wheel) <= 150
    search { minimize teeth(wheel) + teeth(hour_wheel); keep 3 }
}
"""

# truth: A (14, 76), B (26, 76), C (56, 76), sun held: i = 1 + Ns/Nr; D 30/72 ring held: 3.4
LADDER_SETS = {"A": (14, 76), "B": (26, 76), "C": (56, 76)}
STATES = {f"g{k + 1}": tuple("B" if (k >> bit) & 1 == 0 else "L" for bit in (2, 1, 0)) for k in range(8)}


def ladder_ratio(sets: dict[str, tuple[int, int]], state: tuple[str, ...]) -> F:
    g = F(30, 102)
    for (ns, nr), element in zip(sets.values(), state):
        if element == "B":
            g *= F(nr, nr + ns)        # sun held, ring in, carrier out: g = N_r / (N_s + N_r)
    return g


def ladder_text() -> str:
    targets = {name: ladder_ratio(LADDER_SETS, s) for name, s in STATES.items()}
    lines = ["import std.planetary.simple_planetary",
             'param NsA in 10..19 "A sun"', 'param NrA in 70..79 "A ring"',
             'param NsB in 20..29 "B sun"', 'param NrB in 70..79 "B ring"',
             'param NsC in 50..59 "C sun"', 'param NrC in 70..79 "C ring"',
             "train ladder {", "    ground case", "    shaft input, output",
             "    set A = simple_planetary(sun = NsA, ring = NrA)",
             "    set B = simple_planetary(sun = NsB, ring = NrB)",
             "    set C = simple_planetary(sun = NsC, ring = NrC)",
             "    set D = simple_planetary(sun = 30, ring = 72)",
             "    revolute input, output -> case",
             "    join input, A.ring", "    join A.carrier, B.ring", "    join B.carrier, C.ring",
             "    join C.carrier, D.sun", "    join D.ring, case", "    join D.carrier, output"]
    for s in "ABC":
        lines += [f"    brake B{s} : {s}.sun", f"    clutch L{s} : {s}.sun -- {s}.carrier"]
    lines.append("    states {")
    for name, state in STATES.items():
        lines.append(f"        {name} : " + ", ".join(f"{e}{s}" for e, s in zip(state, "ABC")))
    lines.append("    }")
    lines.append("    analyze { input input  output output  states " + ", ".join(STATES) + " }")
    for name, target in targets.items():
        lines.append(f"    require ratio(input -> output, state = {name}) == {float(target):.4f} +- 1%")
    lines += ["    search { minimize NsA + NsB + NsC; keep 2 }", "}"]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- the loops users write

def split_fraction() -> set[tuple[int, int, int]]:
    found = set()
    target, tol = F(1, 100), F(1, 100) * F(5, 1000)
    for ns in range(12, 151):
        for p1 in range(12, 151):
            r1 = ns + 2 * p1
            if r1 > 150 or (ns + r1) % 3:
                continue
            for p2 in range(12, 151):
                r2 = ns + p1 + p2
                if r2 > 150:
                    continue
                g = (1 - F(r1 * p2, p1 * r2)) / (1 + F(r1, ns))
                if abs(g - target) > tol:
                    continue
                if (r2 * p1 + ns * p2) % (3 * math.gcd(p1, p2)):
                    continue
                if (ns + p1) * math.sin(math.pi / 3) <= max(p1, p2) + 2:
                    continue
                found.add((ns, p1, p2))
    return found


def split_float() -> set[tuple[int, int, int]]:
    found = set()
    for ns in range(12, 151):
        for p1 in range(12, 151):
            r1 = ns + 2 * p1
            if r1 > 150 or (ns + r1) % 3:
                continue
            for p2 in range(12, 151):
                r2 = ns + p1 + p2
                if r2 > 150:
                    continue
                g = (1 - r1 * p2 / (p1 * r2)) / (1 + r1 / ns)
                if abs(g - 0.01) > 0.01 * 0.005 + 1e-12:
                    continue
                if (r2 * p1 + ns * p2) % (3 * math.gcd(p1, p2)):
                    continue
                if (ns + p1) * math.sin(math.pi / 3) <= max(p1, p2) + 2:
                    continue
                found.add((ns, p1, p2))
    return found


def clock_fraction() -> set[tuple[int, int, int]]:
    found = set()
    for n1 in range(6, 151):
        for n2 in range(6, 151):
            for n3 in range(6, 151):
                n4 = n1 + n2 - n3
                if 6 <= n4 <= 150 and F(n1 * n3, n2 * n4) == F(1, 12):
                    found.add((n1, n2, n3))
    return found


def ladder_fraction(text_targets: dict[str, F]) -> set[tuple[int, ...]]:
    found = set()
    for nsa in range(10, 20):
        for nra in range(70, 80):
            if (nra - nsa) % 2 or (nsa + nra) % 3:
                continue
            for nsb in range(20, 30):
                for nrb in range(70, 80):
                    if (nrb - nsb) % 2 or (nsb + nrb) % 3:
                        continue
                    for nsc in range(50, 60):
                        for nrc in range(70, 80):
                            if (nrc - nsc) % 2 or (nsc + nrc) % 3:
                                continue
                            sets = {"A": (nsa, nra), "B": (nsb, nrb), "C": (nsc, nrc)}
                            if all(abs(ladder_ratio(sets, s) - text_targets[n]) <= text_targets[n] / 100
                                   for n, s in STATES.items()):
                                found.add((nsa, nra, nsb, nrb, nsc, nrc))
    return found


# ---------------------------------------------------------------- runs

CPU: dict[str, float] = {}


def timed(function, *args):
    """(value, wall seconds); the CPU seconds of the call go to CPU[function name]."""
    start, cpu = time.perf_counter(), time.process_time()
    value = function(*args)
    CPU[function.__name__] = time.process_time() - cpu
    return value, time.perf_counter() - start


def compiled(text: str):
    train = compile_text(text).model.trains[0]
    problem, compile_s = timed(compile_problem, train)
    _, kernel_s = timed(kernels, problem)     # lambdify once (a worker does this on its first chunk)
    return train, problem, compile_s + kernel_s


def gearlang_run(text: str, prepared=None, repeat: int = 1, keep_all: bool = True, **kwargs):
    """The search `repeat` times (the same compiled problem): the median sweep wall and CPU
    seconds (the machine is shared), the last run's result."""
    train, problem, compile_s = prepared or compiled(text)
    walls, cpus = [], []
    keep = problem.keep
    for run in range(repeat):
        problem.keep = keep if run == repeat - 1 else 0   # the full analysis once, in the last run
        gc.collect()
        start, cpu = time.perf_counter(), time.process_time()
        sweep: list[float] = []

        def progress(done, total, best, problem):
            if done == total:
                sweep.append(time.perf_counter() - start)
                cpus.append(time.process_time() - cpu)
        result = search(train, problem, keep_all=keep_all, progress=progress, **kwargs)
        walls.append(sweep[0] if sweep else result.seconds)
    problem.keep = keep
    CPU["sweep"] = statistics.median(cpus)
    return result, problem, compile_s, statistics.median(walls), result.seconds - walls[-1]


def best_of(repeat: int, function, *args):
    """(value, median wall seconds); the median CPU seconds go to CPU[function name]."""
    walls, cpus = [], []
    for _ in range(repeat):
        gc.collect()
        value, wall = timed(function, *args)
        walls.append(wall)
        cpus.append(CPU[function.__name__])
    CPU[function.__name__] = statistics.median(cpus)
    return value, statistics.median(walls)


def values(result) -> set[tuple[int, ...]]:
    return {tuple(int(v) for v in c.values) for c in result.solutions}


def paired(prepared, rounds: int) -> list[float]:
    """Float loop CPU / sweep CPU, one ratio per round, the two run back to back in each
    round (so a change of load or clock falls on both): the sweep is search() with no full
    analysis (keep 0), as the float loop has none."""
    train, problem, _ = prepared
    keep, problem.keep = problem.keep, 0
    ratios = []
    for _ in range(rounds):
        gc.collect()
        cpu = time.process_time()
        search(train, problem, keep_all=True)
        sweep = time.process_time() - cpu
        cpu = time.process_time()
        split_float()
        ratios.append((time.process_time() - cpu) / sweep)
    problem.keep = keep
    return sorted(ratios)


def report(name: str, result, compile_s: float, sweep_s: float, verify_s: float) -> None:
    print(f"{name}: {result.size:,} candidates, {result.found} solutions; compile {compile_s:.2f} s, "
          f"sweep {sweep_s:.2f} s ({result.size / sweep_s:,.0f} candidates/s), verify "
          f"{len(result.designs)} designs {verify_s:.2f} s")


def scaling(repeat: int = 3, counts: int = 1000) -> None:
    """The split ring with every count <= `counts` in-process, then on LocalClusters of 1 and 2 workers:
    sweep wall (best of `repeat`), and the CPU seconds each worker spent in the chunks
    (measured inside each task), whose split gives the speedup a core per worker would."""
    from distributed import Client

    from gearlang.search.run import local_cluster

    sweeps, busiest = {}, {}
    big = SPLIT.replace("150", str(counts))   # 9.7e8 candidates for 1000: about a second of CPU
    with using(Limits(search_candidates=max(Limits().search_candidates, (counts - 11) ** 3))):
        prepared = compiled(big)
    prepared[1].keep = 1                # one full analysis per run: the sweep is measured here
    # timed as `gearlang search` runs (each chunk returns only what can still be among the
    # kept designs); the whole solution sets are compared in one more run of each, untimed
    local, _, _, local_s, _ = gearlang_run(big, prepared, repeat=repeat, keep_all=False)
    every = values(gearlang_run(big, prepared)[0])
    print(f"split ring, counts <= {counts}: {local.size:,} candidates, {len(every)} solutions; "
          f"in-process sweep {local_s:.3f} s ({local.size / local_s:,.0f} candidates/s, "
          f"CPU {CPU['sweep']:.3f} s)")
    for workers in (1, 2):
        cluster = local_cluster(workers)     # gearlang search --workers N makes the same
        client = Client(cluster)
        same = values(gearlang_run(big, prepared, client=client)[0]) == every   # also the warm-up
        runs = [gearlang_run(big, prepared, client=client, keep_all=False) for _ in range(repeat)]
        r = runs[-1][0]
        sweep_s = sweeps[workers] = min(run[3] for run in runs)
        split = [min(run[0].cpu.get(p, 0.0) for run in runs) for p in sorted(r.cpu)]
        busiest[workers] = max(split)
        print(f"  LocalCluster {workers} worker(s): chunk CPU seconds per worker (best of {repeat}): "
              f"{', '.join(f'{c:.3f}' for c in split)}; tasks {len(prepared[1].space.chunks(workers))}")
        print(f"  LocalCluster {workers} worker(s): sweep {sweep_s:.3f} s (best of {repeat}) "
              f"({r.size / sweep_s:,.0f} candidates/s); same designs: "
              f"{[d.params for d in r.designs] == [d.params for d in local.designs]}, "
              f"same solutions: {same}")
        client.close()
        cluster.close()
    print(f"  1 -> 2 workers: {sweeps[1] / sweeps[2]:.2f}x in wall time, "
          f"{busiest[1] / busiest[2]:.2f}x by the busiest worker's chunk CPU")
    print("uptime:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--no-cluster", action="store_true")
    parser.add_argument("--skip-ladder-loop", action="store_true")
    parser.add_argument("--scaling-only", action="store_true", help="only the 1 -> 2 worker runs")
    parser.add_argument("--counts", type=int, default=1000,
                        help="the largest tooth count of the split ring run on 1 and 2 Dask workers")
    parser.add_argument("--pairs", type=int, default=41,
                        help="rounds of the split ring's sweep and float loop back to back")
    parser.add_argument("--repeat", type=int, default=5,
                        help="runs of each sweep and float loop (a third as many of the Fraction loops); "
                             "the median is reported")
    args = parser.parse_args()
    print("uptime:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    print("cores:", os.cpu_count())

    if args.scaling_only:
        return scaling(args.repeat, args.counts)
    prepared = compiled(SPLIT)
    result, problem, c_s, s_s, v_s = gearlang_run(SPLIT, prepared, repeat=args.repeat)
    report("split ring, gearlang in-process", result, c_s, s_s, v_s)
    frac, frac_s = best_of(max(1, args.repeat // 3), split_fraction)
    flo, flo_s = best_of(args.repeat, split_float)
    n = result.size
    print(f"  Fraction loop {frac_s:.2f} s ({n / frac_s:,.0f} candidates/s); float loop {flo_s:.2f} s "
          f"({n / flo_s:,.0f} candidates/s)")
    print(f"  gearlang sweep vs Fraction loop {frac_s / s_s:.1f}x, vs float loop {flo_s / s_s:.1f}x; "
          f"identical sets: {values(result) == frac == flo} ({len(frac)} solutions)")
    print(f"  CPU seconds: sweep {CPU['sweep']:.3f}, Fraction loop {CPU['split_fraction']:.3f}, float loop "
          f"{CPU['split_float']:.3f}: {CPU['split_fraction'] / CPU['sweep']:.1f}x and "
          f"{CPU['split_float'] / CPU['sweep']:.1f}x")
    ratios = paired(prepared, args.pairs)
    print(f"  float loop / sweep by CPU, {len(ratios)} rounds back to back: median "
          f"{statistics.median(ratios):.1f}x (quartiles {ratios[len(ratios) // 4]:.1f}x, "
          f"{ratios[3 * len(ratios) // 4]:.1f}x; min {ratios[0]:.1f}x)")
    print("  best:", [d.params for d in result.designs][:3])
    if not args.no_cluster:
        scaling(args.repeat, args.counts)

    result, problem, c_s, s_s, v_s = gearlang_run(CLOCK, repeat=args.repeat)
    report("clock motion work", result, c_s, s_s, v_s)
    frac, frac_s = timed(clock_fraction)
    print(f"  Fraction loop {frac_s:.2f} s ({result.size / frac_s:,.0f} candidates/s); "
          f"{frac_s / s_s:.1f}x; identical sets: {values(result) == frac} ({len(frac)} solutions); "
          f"CPU {CPU['sweep']:.3f} s vs {CPU['clock_fraction']:.3f} s")
    print("  best:", [d.params for d in result.designs][:3])

    text = ladder_text()
    result, problem, c_s, s_s, v_s = gearlang_run(text, repeat=args.repeat)
    report("eight-speed ladder (4 sets)", result, c_s, s_s, v_s)
    targets = {n: F(f"{float(ladder_ratio(LADDER_SETS, s)):.4f}") for n, s in STATES.items()}
    if not args.skip_ladder_loop:
        frac, frac_s = best_of(max(1, args.repeat // 3), ladder_fraction, targets)
        print(f"  Fraction loop {frac_s:.2f} s ({result.size / frac_s:,.0f} candidates/s); "
              f"{frac_s / s_s:.1f}x; identical sets: {values(result) == frac} ({len(frac)} solutions); "
              f"CPU {CPU['sweep']:.3f} s vs {CPU['ladder_fraction']:.3f} s")
    print("  best:", [d.params for d in result.designs][:2])


if __name__ == "__main__":
    main()
