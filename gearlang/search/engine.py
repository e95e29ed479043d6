"""Evaluate many: one chunk of the space through the kernels, cheapest atom first, then
every survivor decided exactly; the chunks merged, ranked and their best re-verified.

`evaluate_chunk` is the unit of work a Dask worker runs: it needs only the Problem (sent
once) and two integers. Floats only prune (each float test is widened by SLACK, so a
candidate on a boundary survives to the exact test); the exact test (Fractions, or sympy
for pi and roots) decides what is a solution, and the full analysis of each kept
candidate decides what is reported.
"""

from __future__ import annotations

import os
import time
import uuid
from dataclasses import field
from fractions import Fraction
from typing import Any, Callable

import numpy as np
import sympy

from gearlang.analysis.constraints.assembly import decide
from gearlang.records import dataclass
from gearlang.search.bounds import Bound, find_bounds, interval
from gearlang.search.compile import Atom, Problem
from gearlang.search.space import CHUNK
from gearlang.search.integers import Test, whole_test, whole_value
from gearlang.search.kernels import (SLACK, UNRANKED, as_fraction, evaluate_gcd, exact_kernel, fit,
                                     margin_sign_kernel, numpy_kernel, numpy_pair_kernel, ranked)

SMALL_FRONT = 2000
"""Solutions of one chunk up to which a multi-objective chunk drops the hopelessly
dominated ones (dominated by `keep` others) before sending them back."""


@dataclass(frozen=True)
class Candidate:
    """A solution: its index in the space, its values, its objectives (exact) and sort key."""

    index: int
    values: tuple[Fraction, ...]
    objectives: tuple[Any, ...]
    key: tuple[Fraction, ...]


@dataclass
class ChunkResult:
    start: int
    stop: int
    pruned: int = 0            # rejected by a float kernel
    rejected: int = 0          # passed the kernels, failed the exact test
    found: int = 0             # exact solutions in the chunk
    solutions: list[Candidate] = field(default_factory=list)
    cpu: float = 0.0           # CPU seconds of the chunk's sweep and exact tests
    process: int = 0           # the process that ran it (a Dask worker's pid)

    @property
    def evaluated(self) -> int:
        return self.stop - self.start


class Kernels:
    """The Problem's atoms and objectives as numpy and exact functions (built per process).
    Each atom's numpy kernel takes only the axes it reads (`reads`), and runs at the level
    of its deepest axis (`level`), so it prunes before the later axes are expanded."""

    def __init__(self, problem: Problem):
        symbols = problem.symbols
        position = {s: i for i, s in enumerate(symbols)}
        self.value: list[Any] = []
        self.cost: dict[int, int] = {}
        self.exact: list[Any] = []
        self.reads: list[list[int]] = []
        self.level: list[int] = []
        for atom in problem.atoms:
            if atom.kind == "boolean":
                self.value.append(None)
                self.exact.append(None)
                self.reads.append([])
                self.level.append(len(symbols))
                continue
            used = set(atom.expr.free_symbols) | (set(atom.scale.free_symbols) if atom.kind == "margin" else set())
            reads = sorted(position[u] for u in used if u in position)
            own = [symbols[i] for i in reads]
            self.reads.append(reads)
            self.level.append(reads[-1] if reads else 0)
            if atom.kind == "margin" and not atom.whole:   # the margin and its scale at once
                self.value.append(numpy_pair_kernel(atom.expr, atom.scale, own))
            else:
                self.value.append(numpy_kernel(atom.expr, own))
            self.cost[len(self.value) - 1] = atom.cost + 1
            self.exact.append(margin_sign_kernel(atom.expr, symbols) if atom.kind == "margin"
                              else exact_kernel(atom.expr, symbols))
        self.whole: list[Test | None] = [whole_test(atom, symbols) for atom in problem.atoms]
        self.objectives = [None if o.expr is None else exact_kernel(o.expr, symbols)
                           for o in problem.objectives]
        self.whole_objectives = [None if o.expr is None else whole_value(o.expr, symbols)
                                 for o in problem.objectives]
        found = find_bounds(problem.atoms, self.level, problem.space)
        self.bounds: dict[int, list[Bound]] = {}
        for bound in found:
            self.bounds.setdefault(bound.level, []).append(bound)
        self.decided = {b.atom for b in found if b.decides}


_KERNELS: dict[str, Kernels] = {}


def kernels(problem: Problem) -> Kernels:
    token = getattr(problem, "token", None)
    if token is None:
        token = problem.token = uuid.uuid4().hex  # type: ignore[attr-defined]
    if token not in _KERNELS:
        if len(_KERNELS) > 8:
            _KERNELS.clear()
        _KERNELS[token] = Kernels(problem)
    return _KERNELS[token]


def _passes(atom: Atom, exact: Callable[..., Any] | None, values: tuple[Fraction, ...],
            symbols: list[sympy.Symbol]) -> bool:
    """The exact test of one atom on one candidate."""
    if atom.kind == "boolean":
        subs = {s: sympy.Rational(v.numerator, v.denominator) for s, v in zip(symbols, values)}
        return decide(evaluate_gcd(atom.expr.xreplace(subs))) is True
    assert exact is not None
    if atom.kind == "margin":
        s = exact(*values)
        return s is not None and (s > 0 if atom.strict else s >= 0)
    value = exact(*values)
    if value is None:
        return False
    if isinstance(value, Fraction):
        return value.denominator == 1
    return bool(value.is_Integer)


def decide_exactly(problem: Problem, values: tuple[Fraction, ...]) -> bool:
    """Whether a candidate meets every atom, exactly (no kernel involved)."""
    k = kernels(problem)
    return all(_passes(a, e, values, problem.symbols) for a, e in zip(problem.atoms, k.exact))


def _candidate(problem: Problem, k: Kernels, index: int, values: tuple[Fraction, ...],
               whole: tuple[int, ...] | None = None) -> Candidate:
    objectives = tuple(None if f is None else (f(*values) if w is None or whole is None else w(whole))
                       for f, w in zip(k.objectives, k.whole_objectives))
    # an objective the kernel could not evaluate here (1/0) or whose value is not a real
    # number ranks the design last; one with no closed form (no kernel) is measured later
    key = tuple(Fraction(0) if f is None else UNRANKED if v is None or not ranked(v) else
                (as_fraction(v) if o.sense == "minimize" else -as_fraction(v))
                for v, f, o in zip(objectives, k.objectives, problem.objectives))
    return Candidate(index, values, objectives, key)


def _prune(atom: Atom, value: Any, columns: list[np.ndarray], alive: int) -> np.ndarray | None:
    """The float test of one atom over the alive candidates (True: keep for the exact test);
    None when every one passes."""
    if atom.kind == "integer":
        v = fit(value(*columns), (alive,))
        ok = np.isfinite(v) & (np.abs(v - np.rint(v)) <= SLACK * (1 + np.abs(v)))
    elif atom.whole:   # computed exactly in float64: the test itself, no slack
        v = fit(value(*columns), (alive,))
        ok = v > 0 if atom.strict else v >= 0
    else:
        v, s = value(*columns)
        ok = v >= -SLACK * (1 + np.abs(s))   # NaN (a zero divisor) compares False: pruned
    return None if ok.all() else np.flatnonzero(ok)


def _expand(axis: Any, bounds: list[Bound], digits: list[np.ndarray | None], floats: list[np.ndarray],
            alive: int) -> tuple[list[np.ndarray | None], list[np.ndarray], int]:
    """Each alive candidate times the new axis' values: all of them, or only the interval
    its bounds leave (bounds.py), as a hand-written loop's range() would."""
    size = axis.size
    if not bounds or alive == 0:
        own = np.tile(np.arange(size, dtype=np.int64), alive)
        digits = [None if d is None else np.repeat(d, size) for d in digits]
        floats = [np.repeat(f, size) for f in floats]
        alive *= size
    else:
        first, last = interval(bounds, floats, alive, int(axis.domain.low), size)
        np.maximum(first, 0, out=first)
        np.minimum(last, size - 1, out=last)
        counts = np.maximum(last - first + 1, 0)
        total = int(counts.sum())
        parent = np.repeat(np.arange(alive, dtype=np.int64), counts)
        starts = np.cumsum(counts) - counts
        own = np.arange(total, dtype=np.int64) - np.repeat(starts - first, counts)
        digits = [None if d is None else d.take(parent) for d in digits]
        floats = [f.take(parent) for f in floats]
        alive = total
    digits.append(None if axis.exact is None else own)
    floats.append(axis.floats(own))
    return digits, floats, alive


SAMPLE = 256
"""Rows of a level on which its atoms are tried first, to order them (when it has more
than ORDER_FROM rows): the order changes only the time, never the survivors."""
ORDER_FROM = 8 * SAMPLE


def _most_selective_first(problem: Problem, k: Kernels, due: list[int], floats: list[np.ndarray],
                          alive: int) -> list[int]:
    """The level's atoms, least cost per rejected candidate first (cost / (1 - pass rate),
    the pass rate measured on an evenly strided sample of the rows): a redundant atom
    (which passes everything) goes last, a tolerance that passes one in a thousand first."""
    if len(due) < 2 or alive < ORDER_FROM:
        return due
    rows = np.arange(0, alive, alive // SAMPLE)
    sample = [f[rows] for f in floats]
    key = {}
    for i in due:
        ok = _prune(problem.atoms[i], k.value[i], [sample[r] for r in k.reads[i]], rows.size)
        rate = 1.0 if ok is None else ok.size / rows.size
        key[i] = k.cost[i] / max(1.0 - rate, 1.0 / rows.size)
    return sorted(due, key=lambda i: (key[i], i))


def sweep(problem: Problem, start: int, stop: int) -> np.ndarray:
    """The indices in [start, stop) that pass every float kernel (see _sweep); float
    errors (a zero divisor, an overflow) only make a NaN or an inf, which prunes."""
    with np.errstate(all="ignore"):
        return _sweep(problem, start, stop)


def _sweep(problem: Problem, start: int, stop: int) -> np.ndarray:
    """The indices in [start, stop) (whole units) that pass every float kernel: the first
    `split` axes as a block, then one axis at a time (over the interval its bounds leave),
    each atom at its deepest axis. A range axis is carried as its float values only (its
    digit is value - low), a list axis as its digits beside them."""
    k = kernels(problem)
    space = problem.space
    axes, split = space.axes, space.split
    unit = space.unit
    units = np.arange(start // unit, -(-stop // unit), dtype=np.int64)
    digits: list[np.ndarray | None] = []
    floats: list[np.ndarray] = []
    for a in reversed(axes[:split]):
        units, digit = np.divmod(units, a.size)
        digits.append(None if a.exact is None else digit)
        floats.append(a.floats(digit))
    digits.reverse()
    floats.reverse()
    alive = len(floats[0]) if floats else 1
    order = sorted(range(len(problem.atoms)), key=lambda i: k.level[i])
    cursor = 0
    for level in range(max(split, 1) - 1, len(axes)):
        bounded = level >= split
        if bounded:
            digits, floats, alive = _expand(axes[level], k.bounds.get(level, []), digits, floats, alive)
        due = []
        while cursor < len(order) and k.level[order[cursor]] <= level:
            i = order[cursor]
            cursor += 1
            if k.value[i] is not None and not (bounded and k.level[i] == level and i in k.decided):
                due.append(i)
        for i in _most_selective_first(problem, k, due, floats, alive):
            if alive == 0:
                break
            ok = _prune(problem.atoms[i], k.value[i], [floats[r] for r in k.reads[i]], alive)
            if ok is not None:
                digits = [None if d is None else d.take(ok) for d in digits]
                floats = [f.take(ok) for f in floats]
                alive = ok.size
    if not axes:
        return np.zeros(0, dtype=np.int64)
    index = np.zeros(alive, dtype=np.int64)
    for a, d, f, stride in zip(axes, digits, floats, space.strides()):
        index += (d if d is not None else np.rint(f).astype(np.int64) - int(a.low)) * stride
    return np.sort(index)


def evaluate_chunk(problem: Problem, start: int, stop: int, keep_all: bool = False) -> ChunkResult:
    """Prune [start, stop) with the kernels (cheapest atom first), decide the rest exactly."""
    cpu = time.process_time()
    k = kernels(problem)
    result = ChunkResult(start, stop, process=os.getpid())
    step = max(1, CHUNK // problem.space.unit) * problem.space.unit   # bounded memory
    parts = [sweep(problem, s, min(s + step, stop)) for s in range(start, stop, step)]
    index = parts[0] if len(parts) == 1 else np.concatenate(parts)
    result.pruned = (stop - start) - int(index.size)
    symbols = problem.symbols
    tests = list(zip(problem.atoms, k.exact, k.whole))
    for i in index.tolist():
        values = problem.space.values(int(i))
        if all(v.denominator == 1 for v in values):
            whole = tuple(v.numerator for v in values)
            passed = all(_passes(a, e, values, symbols) if w is None else w(whole) for a, e, w in tests)
        else:
            whole = None
            passed = all(_passes(a, e, values, symbols) for a, e, _ in tests)
        if passed:
            result.solutions.append(_candidate(problem, k, int(i), values, whole))
        else:
            result.rejected += 1
    result.found = len(result.solutions)
    result.cpu = time.process_time() - cpu
    if not keep_all and any(o.expr is None for o in problem.objectives):
        keep_all = True  # objectives measured per candidate later: the chunk cannot rank
    if not keep_all:
        result.solutions = trim(result.solutions, problem.keep, len(problem.objectives))
    return result


def dominates(a: Candidate, b: Candidate) -> bool:
    return all(x <= y for x, y in zip(a.key, b.key)) and a.key != b.key


def trim(solutions: list[Candidate], keep: int, objectives: int) -> list[Candidate]:
    """What of a chunk's solutions can still be among the `keep` best overall."""
    if objectives <= 1:
        return sorted(solutions, key=lambda c: (c.key, c.index))[:keep]
    if len(solutions) > SMALL_FRONT:
        return solutions
    return [c for c in solutions if sum(dominates(o, c) for o in solutions) < keep]


def rank(solutions: list[Candidate], objectives: int, limit: int | None = None) -> list[tuple[int, Candidate]]:
    """(front, candidate) best first: by the objective (one), Pareto fronts (several; within a
    front by the objectives in order), else by the index; ties by the index."""
    if objectives <= 1:
        return [(1, c) for c in sorted(solutions, key=lambda c: (c.key, c.index))]
    remaining = sorted(solutions, key=lambda c: (c.key, c.index))
    out: list[tuple[int, Candidate]] = []
    front = 1
    while remaining and (limit is None or len(out) < limit):
        layer = [c for c in remaining if not any(dominates(o, c) for o in remaining)]
        out.extend((front, c) for c in layer)
        chosen = {c.index for c in layer}
        remaining = [c for c in remaining if c.index not in chosen]
        front += 1
    return out
