"""Interval bounds: atoms that give the newest parameter of a level its range outright.

A nested loop written by hand does not try every N_p2 and then test `N_s + N_p1 + N_p2 <=
150`: it runs N_p2 up to 150 - N_s - N_p1. The sweep does the same. A whole margin (an
integer polynomial that float64 computes exactly) linear in the newest parameter,
`c x + r >= 0`, bounds x by integer division; an exact equation `e == 0` whose numerator
is linear in x, `a x + b`, leaves at most x = -b/a (whole, or no x at all). Both are
computed in int64 from the outer parameters' values, so no candidate is lost: a linear
margin is decided by its bound, and an equation's own test still runs on what is left.
"""

from __future__ import annotations

from typing import Any, Callable, Sequence

import numpy as np
import sympy

from gearlang.records import dataclass
from gearlang.search.compile import Atom, exact_in_floats
from gearlang.search.kernels import fit, np_gcd
from gearlang.search.space import Space


BAND_SLACK = 1e-7
"""Relative widening of a tolerance band's float end points (and the least slope trusted):
the band only narrows the loop, its atom's own test still runs on what is left."""


@dataclass
class Bound:
    """On the axis at `level`, from the outer axes' values (`function` of the columns
    `reads`): "linear" c x + rest >= 0 (int64); "root" a x + b == 0 (int64); "band"
    |(a x + b) / (c x + d)| <= tol (float64, widened)."""

    kind: str
    atom: int
    level: int
    function: Callable[..., tuple[np.ndarray, ...]]
    reads: list[int]
    coefficient: int = 0

    @property
    def decides(self) -> bool:
        """A linear bound is its atom's test; a root or a band only narrows (a zero divisor,
        a value on the boundary, stay with the atom's own test)."""
        return self.kind == "linear"


def _whole(expr: sympy.Expr, space: Space) -> bool:
    """An integer constant, or an integer polynomial that float64 computes exactly."""
    if expr.is_number:
        return bool(expr.is_Integer) and abs(int(expr)) < 2 ** 50
    return exact_in_floats(expr, space)


def _linear(expr: sympy.Expr, x: sympy.Symbol) -> tuple[sympy.Expr, sympy.Expr] | None:
    """(a, b) with expr == a x + b, a and b free of x (a may be 0); None otherwise."""
    try:
        poly = sympy.Poly(sympy.expand(expr), x)
    except sympy.PolynomialError:
        return None
    if poly.degree() > 1 or any(c.has(x) for c in poly.all_coeffs()):
        return None
    a, b = poly.all_coeffs() if poly.degree() == 1 else (sympy.Integer(0), poly.as_expr())
    return a, b


def _tolerance(expr: sympy.Expr) -> tuple[sympy.Expr, sympy.Expr] | None:
    """(tol, e) with expr == tol - |e|: a requirement `left == right +- tol`."""
    terms = sympy.Add.make_args(expr)
    absolute = [t for t in terms if isinstance(-t, sympy.Abs)]
    if len(absolute) != 1:
        return None
    tol = sympy.Add(*[t for t in terms if t is not absolute[0]])
    return tol, (-absolute[0]).args[0]


def find_bounds(atoms: Sequence[Atom], levels: Sequence[int], space: Space) -> list[Bound]:
    """The bounds the atoms give, each on the axis of its atom's level (range axes only:
    a list axis' values need not be consecutive)."""
    axes = space.axes
    symbols = [a.symbol for a in axes]
    position = {s: i for i, s in enumerate(symbols)}

    def bound(kind: str, i: int, level: int, exprs: list[sympy.Expr], coefficient: int = 0) -> Bound:
        reads = sorted({position[s] for e in exprs for s in e.free_symbols})
        own = [symbols[r] for r in reads]
        function = sympy.lambdify(own, tuple(exprs), modules=[{"gcd": np_gcd}, "numpy"], cse=True)
        return Bound(kind, i, level, function, reads, coefficient)

    bounds: list[Bound] = []
    for i, (atom, level) in enumerate(zip(atoms, levels)):
        if atom.kind != "margin" or not isinstance(atom.expr, sympy.Basic) or not atom.expr.free_symbols:
            continue
        if axes[level].exact is not None:
            continue
        x = symbols[level]
        if atom.whole:
            found = _linear(atom.expr, x)
            if found is None or not found[0].is_Integer or found[0] == 0:
                continue
            a, b = found
            bounds.append(bound("linear", i, level, [b - 1 if atom.strict else b], int(a)))
            continue
        tolerance = _tolerance(atom.expr)
        if tolerance is None or tolerance[0].has(x) or x not in tolerance[1].free_symbols:
            continue
        tol, e = tolerance
        numerator, denominator = sympy.fraction(sympy.together(e))
        top = _linear(numerator, x)
        if top is None:
            continue
        if tol == 0 and _whole(top[0], space) and _whole(top[1], space):
            bounds.append(bound("root", i, level, list(top)))   # e == 0: its numerator is 0
            continue
        bottom = _linear(denominator, x)
        if bottom is not None:
            bounds.append(bound("band", i, level, [*top, *bottom, tol]))
    return bounds


def _columns(bound: Bound, floats: list[np.ndarray], alive: int) -> list[np.ndarray]:
    values = bound.function(*[floats[r] for r in bound.reads])   # the sweep ignores float errors
    return [fit(np.asarray(v, dtype=float), (alive,)) for v in values]


def _whole_values(value: np.ndarray) -> np.ndarray:
    return np.rint(value).astype(np.int64)


def interval(bounds: Sequence[Bound], floats: list[np.ndarray], alive: int, low: int,
             size: int) -> tuple[np.ndarray, np.ndarray]:
    """(first, last) digit of the new axis for each of the `alive` outer candidates (empty
    where first > last): linear bounds and roots exactly in int64, bands widened."""
    first = np.zeros(alive, dtype=np.int64)
    last = np.full(alive, size - 1, dtype=np.int64)
    for bound in bounds:
        values = _columns(bound, floats, alive)
        if bound.kind == "linear":
            rest, c = _whole_values(values[0]), bound.coefficient
            if c > 0:    # x >= ceil(-rest / c)
                np.maximum(first, -(rest // c) - low, out=first)
            else:        # x <= floor(rest / -c)
                np.minimum(last, rest // -c - low, out=last)
        elif bound.kind == "root":
            a, rest = _whole_values(values[0]), _whole_values(values[1])
            nonzero = a != 0
            safe = np.where(nonzero, a, 1)
            root = -rest // safe
            hit = nonzero & (rest % safe == 0)
            # a == 0: every x when rest == 0 too (the atom's own test decides), none otherwise
            anything = ~nonzero & (rest == 0)
            np.maximum(first, np.where(hit, root - low, np.where(anything, 0, size)), out=first)
            np.minimum(last, np.where(hit, root - low, np.where(anything, size - 1, -1)), out=last)
        else:
            _band(values, first, last, low)
    return first, last


def _band(values: list[np.ndarray], first: np.ndarray, last: np.ndarray, low: int) -> None:
    """|(a x + b) / (c x + d)| <= tol holds only where (num - tol den)(num + tol den) <= 0:
    between the two roots when the two lines' slopes have one sign (elsewhere, and where a
    slope is too small to trust, every x is left). Each root is widened by BAND_SLACK of
    its size and of the magnitudes it was computed from (float64 error is near 1e-16)."""
    a, b, c, d, tol = values
    ends = []
    trusted = np.isfinite(tol) & (tol >= 0)
    size = np.abs(a) + np.abs(tol * c)
    for sign in (-1, 1):
        slope, offset = a + sign * tol * c, b + sign * tol * d
        root = -offset / slope
        trusted &= (np.abs(slope) > BAND_SLACK * size) & np.isfinite(root)
        widen = BAND_SLACK * (1 + np.abs(root)) + \
            BAND_SLACK * (np.abs(b) + np.abs(tol * d) + np.abs(root) * size) / np.abs(slope)
        ends.append((root, widen, np.sign(slope)))
    (r1, w1, g1), (r2, w2, g2) = ends
    trusted &= g1 == g2
    lo = np.where(r1 < r2, r1 - w1, r2 - w2)
    hi = np.where(r1 < r2, r2 + w2, r1 + w1)
    lo = np.clip(np.where(trusted, np.ceil(lo) - low, -1), -1, 2 ** 40)
    hi = np.clip(np.where(trusted, np.floor(hi) - low, 2 ** 40), -1, 2 ** 40)
    np.maximum(first, lo.astype(np.int64), out=first)
    np.minimum(last, hi.astype(np.int64), out=last)
