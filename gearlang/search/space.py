"""The search space: the searched parameters' domains as one mixed-radix index.

Candidate k (0 <= k < size) gives each parameter one value, the last parameter turning
fastest, so a chunk [start, stop) of indices is a block of the Cartesian product that any
worker can rebuild from two integers: nothing but the index range travels to a worker.
A chunk is a run of whole "units": one value of each of the first `split` parameters with
every value of the rest, so a worker can prune level by level, as nested loops do.
"""

from __future__ import annotations

from functools import cached_property
from fractions import Fraction

import numpy as np
import sympy

from gearlang.model import Domain, Param
from gearlang.records import dataclass

CHUNK = 1 << 22
"""Candidates per chunk at most: the unit of work (fixed by the space alone, so any
scheduler gives the same chunks)."""
MIN_CHUNKS = 16
"""At least this many units when the axes allow: work to share between workers."""
TASKS_PER_WORKER = 4
"""Tasks per Dask worker: a few, so that one slow worker does not hold the others up."""


@dataclass(frozen=True)
class Axis:
    """One searched parameter and its values (exact, and as floats for the kernels)."""

    name: str
    symbol: sympy.Symbol
    domain: Domain
    exact: tuple[Fraction, ...] | None    # None for a range (low + digit)

    @property
    def low(self) -> int:
        """A range's first value (an axis without `exact` is a range, whose ends are set)."""
        assert self.domain.low is not None  # semantics.domains: a "range" has both ends
        return self.domain.low

    @property
    def high(self) -> int:
        """A range's last value."""
        assert self.domain.high is not None  # semantics.domains: a "range" has both ends
        return self.domain.high

    @cached_property
    def size(self) -> int:
        if self.exact is None:
            return max(0, int(self.high) - int(self.low) + 1)
        return len(self.exact)

    def value(self, digit: int) -> Fraction:
        if self.exact is None:
            return Fraction(int(self.low) + digit)
        return self.exact[digit]

    def sympy_value(self, digit: int) -> sympy.Expr:
        value = self.value(digit)
        return sympy.Rational(value.numerator, value.denominator)

    def floats(self, digits: np.ndarray) -> np.ndarray:
        if self.exact is None:
            return (digits + int(self.low)).astype(float)
        table = np.array([float(v) for v in self.exact])
        return table[digits]


def axis(param: Param) -> Axis:
    domain = param.domain
    assert domain is not None
    exact = None
    if domain.kind == "items":
        exact = tuple(Fraction(int(sympy.fraction(v)[0]), int(sympy.fraction(v)[1]))
                      if v.is_Rational else Fraction(str(sympy.N(v, 30))) for v in domain.items)
    return Axis(param.name, param.symbol, domain, exact)


@dataclass(frozen=True)
class Space:
    """The product of the axes, indexed 0 .. size - 1."""

    axes: tuple[Axis, ...]

    @cached_property
    def size(self) -> int:
        total = 1
        for a in self.axes:
            total *= a.size
        return total

    def digits(self, index: int) -> tuple[int, ...]:
        out = []
        for size in self._sizes_last_first:
            index, digit = divmod(index, size)
            out.append(digit)
        return tuple(reversed(out))

    @cached_property
    def _sizes_last_first(self) -> tuple[int, ...]:
        return tuple(a.size for a in reversed(self.axes))

    def values(self, index: int) -> tuple[Fraction, ...]:
        return tuple(a.value(d) for a, d in zip(self.axes, self.digits(index)))

    def block(self, start: int, stop: int) -> list[np.ndarray]:
        """Each axis' float values over the indices start .. stop - 1."""
        index = np.arange(start, stop, dtype=np.int64)
        columns = []
        for a in reversed(self.axes):
            index, digit = np.divmod(index, a.size)
            columns.append(a.floats(digit))
        return list(reversed(columns))

    @cached_property
    def split(self) -> int:
        """The fewest leading axes whose every value leaves a unit of at most CHUNK, and
        at least MIN_CHUNKS units where the axes allow (work to share)."""
        rest, units = self.size, 1
        for level, a in enumerate(self.axes):
            if rest <= CHUNK and units >= MIN_CHUNKS:
                return level
            rest //= a.size
            units *= a.size
        return len(self.axes)

    @cached_property
    def unit(self) -> int:
        """Candidates in one unit: the product of the axes after `split`."""
        total = 1
        for a in self.axes[self.split:]:
            total *= a.size
        return total

    def chunks(self, workers: int = 0) -> list[tuple[int, int]]:
        """[start, stop) index ranges of whole units: in one process (`workers` 0) about
        CHUNK candidates each; for a cluster TASKS_PER_WORKER per worker, each as large as
        that makes it (a worker sweeps a task CHUNK candidates at a time), so Dask's cost
        per task stays small beside the task's work."""
        units = -(-self.size // self.unit)
        if workers:
            step = -(-units // min(units, TASKS_PER_WORKER * workers)) * self.unit
        else:
            step = max(1, CHUNK // self.unit) * self.unit
        return [(s, min(s + step, self.size)) for s in range(0, self.size, step)]

    def strides(self) -> list[int]:
        out, stride = [], 1
        for a in reversed(self.axes):
            out.append(stride)
            stride *= a.size
        return list(reversed(out))
