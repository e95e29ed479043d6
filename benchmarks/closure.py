"""Symbolic closure of n stacked planetary sets: gearlang's elimination beside two baselines.

Each set has its own symbolic teeth (Ns<i>, Np<i>, Nr<i>), its ring held, and its carrier
joined to the next set's sun. gearlang builds the graph, writes one Willis equation per
mesh and eliminates along the graph, then rebuilds every body's speed in w_s1. The same
equations (the meshes' relations, the joins, w_ring = 0) go to
- `cramer`: plain sympy that knows the block structure: Cramer's rule on each set's two
  equations in (w_planet, w_carrier), set after set, nothing expanded; in this process;
- `linsolve`: one `sympy.linsolve` in a subprocess that is killed after --timeout seconds;
  once it times out, larger n skip it.
Each baseline gets its equations built beforehand (untimed); gearlang's time includes
building its graph and equations (the `setup` column shows that part on its own). Both
answer with exact, uncancelled products: gearlang's `Solution.speed(body, cancelled=False)`
(the report cancels only what it prints, `Solution.speed(body)`), cramer's products of
factors. One warm-up of each runs first, and sympy's cache is cleared before each timed
solve, so neither inherits the other's work. Up to 25 sets each solver runs --repeat
times, taking turns, and the medians are printed (a loaded machine's hiccups are larger
than the smallest cases).

    python benchmarks/closure.py                 # n = 1 ... 200, then 1000 for the ratio
    python benchmarks/closure.py --sizes 1 2 4 --timeout 5 --far
"""

from __future__ import annotations

import argparse
import random
import statistics
import subprocess
import sys
import time
from fractions import Fraction
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import sympy  # noqa: E402
from sympy.core.cache import clear_cache  # noqa: E402

from gearlang import model as m  # noqa: E402
from gearlang.analysis.kinematics.graph import build_graph  # noqa: E402
from gearlang.analysis.kinematics.closure import Closure  # noqa: E402
from gearlang.analysis.result import speed_symbol  # noqa: E402
from gearlang.source import builtin_span  # noqa: E402

SPAN = builtin_span()
ISO = m.ToothSystem("iso53", sympy.pi / 9, sympy.Integer(1), sympy.Rational(5, 4),
                    sympy.Rational(19, 50), SPAN)


def _gear(name: str, kind: m.GearKind, teeth: sympy.Expr) -> m.Gear:
    return m.Gear(name, name, kind, teeth, sympy.Rational(1, 500), "module", sympy.pi / 9,
                  sympy.Integer(0), None, False, None, sympy.Integer(0), ISO, False, SPAN)


def stacked(n: int) -> m.Train:
    """n planetary sets, symbolic teeth; carrier i joined to sun i+1."""
    bodies = {"frame": m.Body("frame", m.BodyKind.GROUND, (), sympy.Integer(1), SPAN)}
    gears, joints, joins, meshes, params = {}, [], [], [], {}
    for i in range(1, n + 1):
        for p in (f"Ns{i}", f"Np{i}", f"Nr{i}"):
            params[p] = m.Param(p, sympy.Symbol(p, positive=True), None, "", SPAN)
        s, a, pl, r = f"s{i}", f"a{i}", f"p{i}", f"r{i}"
        for name, kind, gk, teeth in ((s, m.BodyKind.GEAR, m.GearKind.EXTERNAL, f"Ns{i}"),
                                      (pl, m.BodyKind.GEAR, m.GearKind.EXTERNAL, f"Np{i}"),
                                      (r, m.BodyKind.RING, m.GearKind.INTERNAL, f"Nr{i}")):
            gears[name] = _gear(name, gk, params[teeth].symbol)
            bodies[name] = m.Body(name, kind, (name,), sympy.Integer(1), SPAN)
        bodies[a] = m.Body(a, m.BodyKind.CARRIER, (), sympy.Integer(1), SPAN)
        joints += [m.Joint(m.JointKind.REVOLUTE, b, "frame", None, SPAN) for b in (s, a, r)]
        joints.append(m.Joint(m.JointKind.REVOLUTE, pl, a, None, SPAN))
        meshes += [m.Mesh(s, pl, m.MeshKind.EXTERNAL, None, None, None, None, None, SPAN),
                   m.Mesh(pl, r, m.MeshKind.INTERNAL, None, None, None, None, None, SPAN)]
        if i > 1:
            joins.append(m.Join((f"a{i - 1}", s), SPAN))
    return m.Train("stack", "frame", bodies, gears, tuple(joints), tuple(joins), tuple(meshes),
                   {}, (), (), (), params, SPAN)


def held_rings(n: int) -> tuple[str, ...]:
    return tuple(f"r{i}" for i in range(1, n + 1))


def gearlang_closure(n: int, every: bool = True) -> tuple[float, float, float, dict]:
    """Seconds to build the graph, eliminate and rebuild the last carrier's speed (the
    stack's ratio); the same to every body's speed as a flat expression; the seconds of
    the first two steps (graph and equations) alone; the speeds (body -> expression)."""
    train = stacked(n)
    start = time.perf_counter()
    closure = Closure(build_graph(train))
    setup = time.perf_counter() - start
    solution = closure.eliminate(held=held_rings(n), inputs=("s1",))
    last = solution.speed(f"a{n}", cancelled=False)
    ratio_time = time.perf_counter() - start
    speeds = {f"a{n}": last}
    for body in closure.graph.bodies if every else ():
        speeds[body] = solution.speed(body, cancelled=False)
    return ratio_time, time.perf_counter() - start, setup, speeds


def linsolve_equations(n: int) -> tuple[list[sympy.Expr], list[sympy.Symbol]]:
    """The same constraints as one linear system in every speed but w_s1."""
    closure = Closure(build_graph(stacked(n)))
    equations = [r.expr for r in closure.relations]
    equations += [speed_symbol(f"a{i - 1}") - speed_symbol(f"s{i}") for i in range(2, n + 1)]
    equations += [speed_symbol(r) for r in held_rings(n)]
    unknowns = [speed_symbol(b) for b in closure.graph.bodies if b not in ("frame", "s1")]
    return equations, unknowns


def cramer_equations(n: int) -> list[tuple[sympy.Expr, sympy.Expr]]:
    """Each set's two mesh equations (sun-planet, planet-ring), in stacking order."""
    closure = Closure(build_graph(stacked(n)))
    by_set: dict[int, list[sympy.Expr]] = {i: [] for i in range(1, n + 1)}
    for relation in closure.relations:
        (i,) = {int(s.name.split("_")[1][1:]) for s in relation.expr.free_symbols
                if s.name.startswith("w_p")}
        by_set[i].append(relation.expr)
    return [tuple(by_set[i]) for i in range(1, n + 1)]


def cramer_closure(blocks: list[tuple[sympy.Expr, sympy.Expr]],
                   every: bool = True) -> tuple[float, float, dict]:
    """The block-structured baseline: set i's equations are linear in (w_p_i, w_a_i) once
    its ring is held (w_r_i = 0) and its sun turns with the carrier before it (w_s_i =
    w_a_(i-1)); Cramer's rule gives each as a factor times w_s_i, and every speed in w_s1
    is the product of the factors below it. Nothing is expanded or cancelled. Seconds to
    the last carrier's speed, then to every body's speed as a flat expression."""
    start = time.perf_counter()
    factors_a: list[sympy.Expr] = []
    factors_p: list[sympy.Expr] = []
    for i, (e1, e2) in enumerate(blocks, 1):
        wp, wa, ws = speed_symbol(f"p{i}"), speed_symbol(f"a{i}"), speed_symbol(f"s{i}")
        e1, e2 = (e.subs(speed_symbol(f"r{i}"), 0) for e in (e1, e2))
        a11, a12, c1 = e1.coeff(wp), e1.coeff(wa), e1.coeff(ws)
        a21, a22, c2 = e2.coeff(wp), e2.coeff(wa), e2.coeff(ws)
        det = a11 * a22 - a12 * a21          # a11 wp + a12 wa = -c1 ws, a21 wp + a22 wa = -c2 ws
        factors_p.append((a12 * c2 - c1 * a22) / det)
        factors_a.append((a21 * c1 - a11 * c2) / det)
    w_s1 = speed_symbol("s1")
    last = sympy.Mul(w_s1, *factors_a)
    ratio_time = time.perf_counter() - start
    speeds = {"s1": w_s1}
    for i in range(1, len(blocks) + 1 if every else 1):
        below = sympy.Mul(w_s1, *factors_a[:i - 1])
        speeds[f"s{i}"], speeds[f"r{i}"] = below, sympy.Integer(0)
        speeds[f"p{i}"], speeds[f"a{i}"] = below * factors_p[i - 1], below * factors_a[i - 1]
    speeds[f"a{len(blocks)}"] = last
    return ratio_time, time.perf_counter() - start, speeds


def _child(n: int) -> None:
    equations, unknowns = linsolve_equations(n)
    start = time.perf_counter()
    sympy.linsolve(equations, unknowns)
    print(f"{time.perf_counter() - start:.6f}")


def linsolve_time(n: int, timeout: float) -> float | None:
    """linsolve's seconds in a subprocess, or None when it was killed at the timeout."""
    try:
        out = subprocess.run([sys.executable, __file__, "--child", str(n)], capture_output=True,
                             text=True, timeout=timeout, check=True)
    except subprocess.TimeoutExpired:
        return None
    return float(out.stdout.strip().splitlines()[-1])


def teeth(n: int, seed: int) -> dict[str, int]:
    """Random tooth counts for the check (a planet's count does not enter the ratio)."""
    rng = random.Random(seed)
    return {f"{k}{i}": rng.randrange(12, 120) for i in range(1, n + 1) for k in ("Ns", "Np", "Nr")}


def by_hand(n: int, z: dict[str, int]) -> dict[str, Fraction]:
    """Every speed at w_s1 = 1, set after set in Fractions (independent of both solvers):
    ring held, N_s (w_s - w_a) = -N_p (w_p - w_a) and N_p (w_p - w_a) = N_r (0 - w_a)
    give w_a = w_s N_s/(N_s + N_r) and w_p = w_a - N_s (w_s - w_a)/N_p."""
    out: dict[str, Fraction] = {"frame": Fraction(0)}
    w_s = Fraction(1)
    for i in range(1, n + 1):
        ns, np_, nr = z[f"Ns{i}"], z[f"Np{i}"], z[f"Nr{i}"]
        w_a = w_s * Fraction(ns, ns + nr)
        out.update({f"s{i}": w_s, f"r{i}": Fraction(0), f"a{i}": w_a,
                    f"p{i}": w_a - ns * (w_s - w_a) / np_})
        w_s = w_a
    return out


def check(n: int, speeds: dict, seed: int = 1) -> bool:
    """The last carrier turns at prod N_s/(N_s + N_r) times the first sun, and every body
    returned at its speed by hand (`by_hand`), at random teeth."""
    z = teeth(n, seed)
    values = {sympy.Symbol(k, positive=True): sympy.Integer(v) for k, v in z.items()}
    values[speed_symbol("s1")] = sympy.Integer(1)
    ratio = Fraction(1)
    for i in range(1, n + 1):
        ratio *= Fraction(z[f"Ns{i}"], z[f"Ns{i}"] + z[f"Nr{i}"])
    hand = by_hand(n, z)
    if speeds[f"a{n}"].xreplace(values) != sympy.Rational(ratio.numerator, ratio.denominator):
        return False
    return all(expr.xreplace(values) == sympy.Rational(hand[b].numerator, hand[b].denominator)
               for b, expr in speeds.items())


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="*",
                        default=[1, 2, 4, 8, 12, 16, 25, 50, 100, 200])
    parser.add_argument("--timeout", type=float, default=20.0)
    parser.add_argument("--repeat", type=int, default=5,
                        help="runs of each solver up to 25 sets (medians are printed)")
    parser.add_argument("--far", type=int, nargs="*", default=[1000],
                        help="sizes past 200, for the ratio only")
    parser.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        _child(args.child)
        return
    print(f"{'n':>5} {'gearlang s':>11} {'setup s':>8} {'cramer s':>9} {'cramer/gl':>9} "
          f"{'all speeds s':>13} {'cramer all s':>13} {'cramer/gl':>9} {'linsolve s':>14} "
          f"{'linsolve/gl all':>16}  check")
    linsolve_alive = True
    gearlang_closure(1), cramer_closure(cramer_equations(1))   # warm-up: first-call costs
    for n in args.sizes:
        runs, c_runs = [], []
        for _ in range(args.repeat if n <= 25 else 1):
            clear_cache()   # each solver starts from an empty sympy cache
            runs.append(gearlang_closure(n))
            blocks = cramer_equations(n)
            clear_cache()
            c_runs.append(cramer_closure(blocks))
        seconds, every, setup = (statistics.median(r[i] for r in runs) for i in range(3))
        c_ratio, c_every = (statistics.median(r[i] for r in c_runs) for i in range(2))
        speed, c_speed = runs[-1][3], c_runs[-1][2]   # every body's speed, checked below
        lin = linsolve_time(n, args.timeout) if linsolve_alive else None
        if lin is None and linsolve_alive:
            linsolve_alive = False
            lin_text, ratio_text = f">{args.timeout:g} killed", "-"
        elif lin is None:
            lin_text, ratio_text = "skipped", "-"
        else:
            lin_text, ratio_text = f"{lin:.3f}", f"{lin / every:.1f}x"
        ok = check(n, speed) and check(n, c_speed)
        print(f"{n:>5} {seconds:>11.3f} {setup:>8.3f} {c_ratio:>9.3f} {c_ratio / seconds:>8.1f}x "
              f"{every:>13.3f} {c_every:>13.3f} {c_every / every:>8.1f}x {lin_text:>14} "
              f"{ratio_text:>16}  {'ok' if ok else 'WRONG'}", flush=True)
    for n in args.far:
        clear_cache()
        seconds, _, setup, speed = gearlang_closure(n, every=False)
        blocks = cramer_equations(n)
        clear_cache()
        c_ratio, _, c_speed = cramer_closure(blocks, every=False)
        ok = check(n, speed) and check(n, c_speed)
        print(f"{n:>5} {seconds:>11.3f} {setup:>8.3f} {c_ratio:>9.3f} {c_ratio / seconds:>8.1f}x "
              f"{'(ratio only)':>13}  {'ok' if ok else 'WRONG'}", flush=True)


if __name__ == "__main__":
    main()
