"""B-spline interpolation of profile pieces, their refit with few poles, helix fits.

Each piece is interpolated at Chebyshev nodes of its own parameter (roll angle for the
involute) by a degree-7 not-a-knot spline: the involute of module 1, 20 teeth deviates by
about 1e-11 mm. `fewest_nodes` refits a curve at the fewest Chebyshev nodes that keep it
within a tolerance (poles are what a STEP file and a swept surface pay for), `helix_fit`
approximates (cos a(z), sin a(z), z) for helicoidal sweeps, and pieces can be joined into
one clamped B-spline with knots of multiplicity `degree` at the joins. Pure numpy/scipy.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Callable

import numpy as np
from scipy.interpolate import make_interp_spline

from gearlang.cad.profiles.involute import chebyshev_nodes
from gearlang.records import dataclass

DEGREE = 7


@dataclass(frozen=True)
class BSpline:
    """A clamped B-spline: `knots` are the full (repeated) knot vector."""

    degree: int
    knots: np.ndarray   # (n + degree + 1,)
    poles: np.ndarray   # (n, dim)

    def unique_knots(self) -> tuple[np.ndarray, np.ndarray]:
        values, counts = np.unique(self.knots, return_counts=True)
        return values, counts

    def transformed(self, matrix: np.ndarray) -> "BSpline":
        return BSpline(self.degree, self.knots, self.poles @ matrix.T)

    def evaluate(self, u: np.ndarray) -> np.ndarray:
        from scipy.interpolate import BSpline as _SciPy
        return _SciPy(self.knots, self.poles, self.degree)(u)


def rotation(angle: float) -> np.ndarray:
    """The 2 x 2 matrix turning the plane by `angle` counter-clockwise."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def interpolate(params: np.ndarray, points: np.ndarray, length: float | None = None,
                degree: int = DEGREE) -> BSpline:
    """Interpolate points at their (monotone) parameters, rescaled linearly to [0, length]."""
    p = np.asarray(params, dtype=float)
    u = (p - p[0]) / (p[-1] - p[0])
    if length is None:
        length = float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    u = u * max(length, 1e-9)
    k = min(degree, len(u) - 1)
    spline = make_interp_spline(u, points, k=k)
    return BSpline(k, np.asarray(spline.t), np.asarray(spline.c))


def elevate(curve: BSpline, degree: int) -> BSpline:
    """Raise the degree (only used when a piece had too few points for `degree`)."""
    if curve.degree == degree:
        return curve
    # resample and reinterpolate at the higher degree: exact for polynomial pieces
    u0, u1 = curve.knots[0], curve.knots[-1]
    n = len(curve.poles) + (degree - curve.degree) * 4
    u = np.linspace(u0, u1, max(n, degree + 1))
    return interpolate(u, curve.evaluate(u), u1 - u0, degree)


def reversed_curve(curve: BSpline) -> BSpline:
    """The same curve traversed backwards, on the same parameter interval."""
    a, b = curve.knots[0], curve.knots[-1]
    return BSpline(curve.degree, (a + b - curve.knots)[::-1], curve.poles[::-1].copy())


def concatenate(curves: list[BSpline]) -> BSpline:
    """Join clamped B-splines end to start into one (knot multiplicity = degree at joins)."""
    degree = max(c.degree for c in curves)
    curves = [elevate(c, degree) for c in curves]
    knots: list[float] = []
    poles: list[np.ndarray] = []
    offset = 0.0
    for index, c in enumerate(curves):
        k = c.knots - c.knots[0] + offset
        if index == 0:
            knots.extend(k[:-1])
            poles.append(c.poles)
        else:
            knots.extend(k[degree + 1 : -1])
            # shared end pole: average the two ends so the join is exact
            joint = 0.5 * (poles[-1][-1] + c.poles[0])
            poles[-1] = poles[-1].copy()
            poles[-1][-1] = joint
            poles.append(c.poles[1:])
        offset = k[-1]
    knots.append(offset)
    return BSpline(degree, np.asarray(knots), np.vstack(poles))


_GAUSS = np.polynomial.legendre.leggauss(5)


def arc_length_inverse(curve: BSpline, steps: int = 128) -> tuple[Callable[[np.ndarray], np.ndarray], float]:
    """The map from fractions of `curve`'s arc length to its parameter, and that length.

    Arc length by 5-point Gauss-Legendre on `steps` equal parameter steps; the inverse is
    the degree-7 spline through that table (smooth to ~1e-13 of the range: what matters is
    that the map is smooth, so the curve composed with it stays easy to fit; fits are
    checked through the same map)."""
    from scipy.interpolate import BSpline as _SciPy
    derivative = _SciPy(curve.knots, curve.poles, curve.degree).derivative()
    x, w = _GAUSS
    grid = np.linspace(curve.knots[0], curve.knots[-1], steps + 1)
    half = 0.5 * (grid[1] - grid[0])
    u = (0.5 * (grid[:-1] + grid[1:]))[:, None] + half * x[None, :]
    speed = np.linalg.norm(derivative(u.ravel()), axis=-1).reshape(u.shape)
    length = np.concatenate([[0.0], np.cumsum(half * (speed @ w))])
    total = float(length[-1])
    return make_interp_spline(length / total, grid, k=DEGREE), total


@lru_cache(maxsize=None)
def _chebyshev_fit(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """For n Chebyshev-Lobatto nodes of [0, 1]: the nodes, the interpolating spline's knots
    and its poles-from-values matrix (interpolation is linear in the values), and check
    points (four in every gap between nodes) with the basis matrix there."""
    from scipy.interpolate import BSpline as _SciPy
    nodes = chebyshev_nodes(0.0, 1.0, n)
    spline = make_interp_spline(nodes, np.eye(n), k=min(DEGREE, n - 1))
    check = (nodes[:-1, None] + np.diff(nodes)[:, None] * np.array([0.2, 0.4, 0.6, 0.8])).ravel()
    basis = _SciPy(spline.t, np.eye(n), spline.k)(check)
    return nodes, np.asarray(spline.t), np.asarray(spline.c), check, basis


def fewest_nodes(evaluate: Callable[[np.ndarray], np.ndarray], a: float, b: float,
                 tolerance: float, most: int, length: float) -> BSpline | None:
    """The interpolant of `evaluate` at the fewest Chebyshev-Lobatto nodes of [a, b] (from
    `DEGREE` + 1, one Bezier span, up to `most`; found by bisection, the error falling
    with the count) whose distance from it, checked at four points in every gap between
    nodes, is within `tolerance`, parametrised on [0, length]; None if none is. The ends
    are nodes, so the fit keeps the exact end points (joins stay closed)."""
    def fit(n: int) -> BSpline | None:
        nodes, knots, solve, check, basis = _chebyshev_fit(n)
        poles = solve @ evaluate(a + (b - a) * nodes)
        error = np.linalg.norm(basis @ poles - evaluate(a + (b - a) * check), axis=-1)
        return BSpline(min(DEGREE, n - 1), knots * length, poles) if error.max() <= tolerance else None

    lo, hi = DEGREE + 1, most
    best = fit(hi) if hi >= lo else None
    if best is None:
        return None
    while lo < hi:
        mid = (lo + hi) // 2
        curve = fit(mid)
        if curve is None:
            lo = mid + 1
        else:
            best, hi = curve, mid
    return best


def helix_fit(z0: float, z1: float, a0: float, a1: float, tolerance: float) -> BSpline:
    """(cos a, sin a, z) for z in [z0, z1], a turning linearly from a0 to a1: the turn of a
    helicoidal sweep (Eq. 1.9), within `tolerance` (relative to the radius swept).

    The curve is parametrised by z itself, so a swept surface's v is its height."""
    def turn(z: np.ndarray) -> np.ndarray:
        a = a0 + (a1 - a0) * (z - z0) / (z1 - z0)
        return np.stack([np.cos(a), np.sin(a), z], axis=-1)

    for n in range(4, 200):   # cubic upward; more spans (degree 7) for large turns
        nodes = chebyshev_nodes(z0, z1, n)
        fit = interpolate(nodes, turn(nodes), z1 - z0)
        fit = BSpline(fit.degree, fit.knots + z0, fit.poles)
        check = (nodes[:-1, None] + np.diff(nodes)[:, None] * np.array([0.25, 0.5, 0.75])).ravel()
        if np.linalg.norm(fit.evaluate(check) - turn(check), axis=-1).max() <= tolerance:
            return fit
    raise ValueError("helix fit did not converge")


def swept_poles(poles: np.ndarray, turn: BSpline) -> np.ndarray:
    """Poles (n, m, 3) of the surface S(u, z) = Rz(a(z)) C(u) + z e_z: the rotation is linear
    in C's poles P_i, so S = sum N_i(u) M_j(z) Q_ij with Q_ij = (x_i c_j - y_i s_j,
    x_i s_j + y_i c_j, z_j) for the turn's poles (c_j, s_j, z_j)."""
    x, y = poles[:, 0, None], poles[:, 1, None]
    c, s, z = (turn.poles[None, :, k] for k in range(3))
    return np.stack([x * c - y * s, x * s + y * c, np.broadcast_to(z, (len(poles), z.shape[1]))], axis=-1)
