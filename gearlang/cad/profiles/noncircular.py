"""Noncircular gear outlines: pitch curves from g(v), teeth cut by the basic rack rolling
on them (the way noncircular gears are hobbed), the outline as a polygon and as B-spline
pieces (the solid: gearlang.cad.solids.noncircular).

The pair is data (`NoncircularPair`): g(v) sampled at n equal steps of one input turn,
read back as its trigonometric interpolant (exact for the Fourier forms of Eq. 1.34),
so v_o(v) = integral g dv (Eq. 1.1) and every derivative are closed-form sums.
Input gear at the origin, output at (E, 0), external pair (seed Eq. 1.5):

  r_i = E g/(1 + g) at polar angle -v,   r_o = E/(1 + g) at polar angle pi + v_o(v)

both curves advance by ds = sqrt(r_i^2 + r_i'^2) dv (pure rolling: r_o' = -r_i',
r_o g = r_i). At arc length s the rack's pitch line is tangent to the pitch curve at P(s)
and has rolled s: rack point (xi, eta) (eta outward) sits at P(s) + (xi - s) T + eta N,
and it touches the gear where its normal passes through the pitch point (Eq. 1.3), at
s = xi - eta n_xi / n_eta. A straight rack flank gives the flank, the tip fillet circle
the root fillet (the trochoid's envelope), the tip line the root; the tips are the pitch
curve offset by the addendum (the envelope of the line eta = h_a m). Input spaces are
centred at s = k p, output teeth at s = k p (p = pi m): one rack, opposite sides, so a
tooth of one sits in a space of the other at v = 0. Pure numpy/scipy (no OCP, and
gearlang's own B-spline refit only).
"""

from __future__ import annotations

import math
from functools import cached_property, lru_cache

import numpy as np
from scipy.optimize import brentq, newton

from gearlang.cad.profiles.outline import fitted
from gearlang.records import dataclass

SPEED_SAMPLES = 2048     # samples of ds/dv over one turn for its Fourier series
NODES = {"flank": 16, "fillet": 32, "root": 10, "tip": 16}   # Chebyshev nodes per piece


@dataclass(frozen=True)
class NoncircularPair:
    """An external noncircular pair as numbers (mm, rad): g at v = 2 pi j / n, the centre
    distance, the module that makes the tooth counts whole, the input's teeth, the output's
    turns per input turn, the basic rack (h_a*, h_f*, rho_f* in modules) and the face."""

    g: tuple[float, ...]
    center_distance: float
    module: float
    teeth: int
    turns: int
    pressure_angle: float = math.radians(20.0)
    addendum: float = 1.0
    dedendum: float = 1.25
    root_fillet: float = 0.38
    face_width: float = 20.0

    @property
    def pitch(self) -> float:
        return math.pi * self.module

    def __hash__(self) -> int:
        return self._hash

    @cached_property
    def _hash(self) -> int:
        """The hash, made once: the profile's caches look a pair up thousands of times per
        gear, and hashing its samples each time cost more than the arithmetic."""
        return hash((self.g, self.center_distance, self.module, self.teeth, self.turns,
                     self.pressure_angle, self.addendum, self.dedendum, self.root_fillet, self.face_width))

    def teeth_of(self, role: str) -> int:
        return self.teeth if role == "a" else self.teeth // self.turns


@dataclass(frozen=True)
class NoncircularGear:
    """One gear of a pair: role "a" (the input, on the origin) or "b" (the output)."""

    pair: NoncircularPair
    role: str


# ------------------------------------------------------------------ g as a Fourier sum

_SERIES: dict[int, tuple[tuple[float, ...], np.ndarray, np.ndarray, np.ndarray]] = {}
"""fourier_series' results by the identity of their samples (kept alive beside them, so an
id is never reused while cached): a lookup by value would hash thousands of floats a call."""


def fourier_series(samples: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(k, c_k, c_k / (i k)) with f(v) = Re sum c_k e^{i k v}: the trigonometric interpolant
    of samples at v = 2 pi j / n (the Nyquist term dropped: the interpolant stays real and
    smooth), and its antiderivative's coefficients (0 at k = 0). Made once per samples."""
    hit = _SERIES.get(id(samples))
    if hit is not None and hit[0] is samples:
        return hit[1:]
    n = len(samples)
    c = np.fft.rfft(np.asarray(samples, dtype=float)) / n
    c[1:] *= 2.0
    if n % 2 == 0:
        c = c[:-1]
    kept = np.nonzero(np.abs(c) > 1e-15 * np.abs(c).max())[0]   # the rest adds nothing
    c = c[: kept[-1] + 1] if kept.size else c[:1]
    k = np.arange(len(c))
    periodic = np.where(k > 0, c / np.where(k > 0, 1j * k, 1.0), 0.0)
    if len(_SERIES) >= 64:
        _SERIES.pop(next(iter(_SERIES)))
    _SERIES[id(samples)] = (samples, k, c, periodic)
    return k, c, periodic


def fourier_eval(samples: tuple[float, ...], v: np.ndarray, derivative: int = 0) -> np.ndarray:
    """The interpolant (derivative >= 0) or its antiderivative from 0 (derivative = -1)."""
    k, c, periodic = fourier_series(samples)
    v = np.asarray(v, dtype=float)
    e = np.exp(1j * np.multiply.outer(v, k))
    if derivative >= 0:
        return np.real(e @ (c * (1j * k) ** derivative))
    return c[0].real * v + np.real(e @ periodic) - periodic.sum().real


def _integral_and_value(samples: tuple[float, ...], v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(antiderivative, interpolant) at v from one table of e^{ikv}: a Newton step needs both."""
    k, c, periodic = fourier_series(samples)
    e = np.exp(1j * np.multiply.outer(v, k))
    return c[0].real * v + np.real(e @ periodic) - periodic.sum().real, np.real(e @ c)


def g_of(pair: NoncircularPair, v: np.ndarray, derivative: int = 0) -> np.ndarray:
    return fourier_eval(pair.g, v, derivative)


def output_angle(pair: NoncircularPair, v: np.ndarray | float) -> np.ndarray:
    """v_o(v) = integral_0^v g (Eq. 1.1), positive: the output turns by -v_o (external)."""
    return fourier_eval(pair.g, np.asarray(v, dtype=float), -1)


def input_angle(pair: NoncircularPair, w: float) -> float:
    """The v with v_o(v) = w: v_o is increasing (g > 0), so Newton from w / k converges."""
    v = float(w) / pair.turns
    for _ in range(50):
        step = (float(output_angle(pair, v)) - float(w)) / float(g_of(pair, np.array([v]))[0])
        v -= step
        if abs(step) < 1e-15 * max(1.0, abs(v)):
            break
    return v


def turn_of(gear: NoncircularGear, angle: float, driver: str = "a") -> float:
    """The body's turn (rad) at input angle `angle`, the input being gear `driver` ("a" or
    "b") of the pair: a turns by v, b by -v_o(v) (Eq. 1.1). The pose hook of layout and codegen."""
    v = float(angle) if driver == "a" else input_angle(gear.pair, -float(angle))
    return v if gear.role == "a" else -float(output_angle(gear.pair, v))


# ------------------------------------------------------------------ the pitch curves

@lru_cache(maxsize=32)
def _speed_samples(pair: NoncircularPair) -> tuple[float, ...]:
    v = 2 * np.pi * np.arange(SPEED_SAMPLES) / SPEED_SAMPLES
    return tuple(float(x) for x in _speed(pair, v))


def _speed(pair: NoncircularPair, v: np.ndarray) -> np.ndarray:
    """ds/dv = sqrt(r_i^2 + r_i'^2), r_i = E g/(1 + g), r_i' = E g'/(1 + g)^2."""
    g, g1 = g_of(pair, v), g_of(pair, v, 1)
    e = pair.center_distance
    return np.hypot(e * g / (1 + g), e * g1 / (1 + g) ** 2)


def arc_length(pair: NoncircularPair, v: np.ndarray) -> np.ndarray:
    """s(v) = integral_0^v ds, spectrally from the speed's Fourier series."""
    return fourier_eval(_speed_samples(pair), v, -1)


@lru_cache(maxsize=64)
def perimeter(pair: NoncircularPair, role: str) -> float:
    """The pitch curve's length: one input turn (a), 1/turns of it (b)."""
    span = 2 * math.pi if role == "a" else 2 * math.pi / pair.turns
    return float(arc_length(pair, np.array([span]))[0])


@lru_cache(maxsize=32)
def _s_table(pair: NoncircularPair) -> tuple[np.ndarray, np.ndarray]:
    v = np.linspace(0.0, 2 * np.pi, 2049)
    return arc_length(pair, v), v


def v_of_s(pair: NoncircularPair, s: np.ndarray) -> np.ndarray:
    """The inverse of s(v) (periodic continuation), by Newton from a table."""
    s = np.asarray(s, dtype=float)
    length = perimeter(pair, "a")
    turns, rest = np.divmod(s, length)
    table_s, table_v = _s_table(pair)
    v = np.interp(rest, table_s, table_v)
    samples = _speed_samples(pair)
    for _ in range(8):   # on the speed's own series: the exact derivative of arc_length
        arc, speed = _integral_and_value(samples, v)
        step = (arc - rest) / speed
        v = v - step
        if np.all(np.abs(step) < 1e-14):
            break
    return v + 2 * np.pi * turns


def pitch_frame(gear: NoncircularGear, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(P, T, N) of the pitch curve in the gear's frame at input angles v: the point, the unit
    tangent along increasing s, the outward unit normal."""
    pair = gear.pair
    e = pair.center_distance
    g, g1 = g_of(pair, v), g_of(pair, v, 1)
    if gear.role == "a":
        r, dr = e * g / (1 + g), e * g1 / (1 + g) ** 2
        phi, dphi = -v, -np.ones_like(v)
    else:
        r, dr = e / (1 + g), -e * g1 / (1 + g) ** 2
        phi, dphi = np.pi + output_angle(pair, v), g
    u = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    w = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
    p = r[..., None] * u
    d = dr[..., None] * u + (r * dphi)[..., None] * w
    t = d / np.linalg.norm(d, axis=-1)[..., None]
    # a is traced clockwise (outward = left of T), b counter-clockwise (right of T)
    sign = 1.0 if gear.role == "a" else -1.0
    n = sign * np.stack([-t[..., 1], t[..., 0]], axis=-1)
    return p, t, n


def curvature(gear: NoncircularGear, v: np.ndarray) -> np.ndarray:
    """Signed curvature (1/mm) of the pitch curve, > 0 where convex (the tangent turns
    towards the axis): k = -(dT/ds) . N, by central differences in s (h = 1e-4 mm)."""
    pair = gear.pair
    s = arc_length(pair, v)
    h = 1e-4
    _, t1, _ = pitch_frame(gear, v_of_s(pair, s + h))
    _, t0, _ = pitch_frame(gear, v_of_s(pair, s - h))
    _, _, n = pitch_frame(gear, v)
    return -np.einsum("...i,...i->...", (t1 - t0) / (2 * h), n)


# ------------------------------------------------------------------ rack generation

def generate(gear: NoncircularGear, q: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Gear points cut by rack points q (rack coordinates, eta outward) with outward
    normals n: contact at s = xi - eta n_xi / n_eta, where the normal meets the pitch point."""
    s = q[:, 0] - q[:, 1] * n[:, 0] / n[:, 1]
    p, t, nn = pitch_frame(gear, v_of_s(gear.pair, s))
    return p + (q[:, 0] - s)[:, None] * t + q[:, 1, None] * nn


def offset_points(gear: NoncircularGear, s: np.ndarray, height: float) -> np.ndarray:
    """The pitch curve offset by `height` along its outward normal, at arc lengths s."""
    p, _, n = pitch_frame(gear, v_of_s(gear.pair, s))
    return p + height * n


def foot(gear: NoncircularGear, point: np.ndarray, guess: float) -> tuple[float, float]:
    """(s, height) of `point` over the pitch curve: the foot of its perpendicular."""
    def along(s: float) -> float:
        p, t, _ = pitch_frame(gear, v_of_s(gear.pair, np.array([s])))
        return float((point - p[0]) @ t[0])
    s = newton(along, guess, tol=1e-12, maxiter=50)   # secant: a handful of steps
    p, _, n = pitch_frame(gear, v_of_s(gear.pair, np.array([s])))
    return s, float((point - p[0]) @ n[0])


@dataclass(frozen=True)
class Rack:
    """The basic rack's tooth (it cuts a space) about xi = 0: half width p/4 on the pitch
    line, flanks at alpha, tip line at eta = -h_f, tip fillet circle (centre, radius)."""

    half: float
    alpha: float
    depth: float
    centre: tuple[float, float]
    radius: float


def rack_of(pair: NoncircularPair) -> Rack:
    """The rack of profiles.involute's `_rack_fillet` (the same tooth system numbers)."""
    m, alpha = pair.module, pair.pressure_angle
    half, h = pair.pitch / 4, pair.dedendum * m
    rho_max = (half - h * math.tan(alpha)) / (1 / math.cos(alpha) - math.tan(alpha))
    rho = max(min(pair.root_fillet * m, rho_max * 0.999), 1e-4 * m)
    eta_c = -h + rho
    xi_c = half + eta_c * math.tan(alpha) - rho / math.cos(alpha)
    return Rack(half, alpha, h, (xi_c, eta_c), rho)


def chebyshev(a: float, b: float, n: int) -> np.ndarray:
    return a + (b - a) * 0.5 * (1.0 - np.cos(np.pi * np.arange(n) / (n - 1)))


def _flank(rack: Rack, centre: float, side: int, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rack flank points at heights eta on side +1 (right, xi > centre) or -1, and normals."""
    xi = centre + side * (rack.half + eta * math.tan(rack.alpha))
    q = np.stack([xi, eta], axis=-1)
    n = np.tile([side * math.cos(rack.alpha), -math.sin(rack.alpha)], (len(eta), 1))
    return q, n


def _fillet(rack: Rack, centre: float, side: int, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tip-fillet points at outward normal angles psi (right side: -pi/2 .. -alpha)."""
    n = np.stack([side * np.cos(psi), np.sin(psi)], axis=-1)
    c = np.array([centre + side * rack.centre[0], rack.centre[1]])
    return c + rack.radius * n, n


@dataclass(frozen=True)
class OutlinePiece:
    """One smooth piece of the outline: exact points at its own parameter (in s order)."""

    kind: str
    params: np.ndarray
    points: np.ndarray


def tip_height(gear: NoncircularGear, rack: Rack, centre: float, side: int) -> tuple[float, np.ndarray, float]:
    """(eta, point, s) where the flank cut by the rack tooth at `centre` reaches the tip,
    the pitch curve offset by the addendum."""
    target = gear.pair.addendum * gear.pair.module
    low = rack.centre[1] - rack.radius * math.sin(rack.alpha)

    def height(eta: float) -> float:
        q, n = _flank(rack, centre, side, np.array([eta]))
        point = generate(gear, q, n)[0]
        return foot(gear, point, centre + side * rack.half)[1] - target
    if not height(low) < 0 < height(3 * target):
        raise ValueError(f"a flank near s = {centre:.4g} mm does not run from the root to the tip "
                         "(undercut or folded)")
    eta = brentq(height, low, 3 * target, xtol=1e-13)
    q, n = _flank(rack, centre, side, np.array([eta]))
    point = generate(gear, q, n)[0]
    return eta, point, foot(gear, point, centre + side * rack.half)[0]


def space_pieces(gear: NoncircularGear, centre: float) -> tuple[list[OutlinePiece], tuple, tuple]:
    """One space cut by the rack tooth at arc length `centre`, in increasing s: left flank
    (down), left fillet, root, right fillet, right flank (up); with the (point, s) of its
    two tip ends."""
    rack = rack_of(gear.pair)
    alpha = rack.alpha
    low = rack.centre[1] - rack.radius * math.sin(alpha)
    pieces: list[OutlinePiece] = []
    ends = {}
    for side in (-1, +1):
        eta_top, top, s_top = tip_height(gear, rack, centre, side)
        ends[side] = (top, s_top)
        eta = chebyshev(low, eta_top, NODES["flank"])
        flank = generate(gear, *_flank(rack, centre, side, eta))
        flank[-1] = top
        psi = chebyshev(-math.pi / 2, -alpha, NODES["fillet"])
        fillet = generate(gear, *_fillet(rack, centre, side, psi))
        fillet[-1] = flank[0]
        if side < 0:
            pieces += [OutlinePiece("flank", -eta[::-1], flank[::-1]), OutlinePiece("fillet", -psi[::-1], fillet[::-1])]
            root_start = fillet[0]
        else:
            s = chebyshev(centre - rack.centre[0], centre + rack.centre[0], NODES["root"])
            root = offset_points(gear, s, -rack.depth)
            root[0], root[-1] = root_start, fillet[0]
            pieces += [OutlinePiece("root", s, root), OutlinePiece("fillet", psi, fillet), OutlinePiece("flank", eta, flank)]
    return pieces, ends[-1], ends[+1]


@lru_cache(maxsize=16)
def outline_pieces(gear: NoncircularGear) -> list[OutlinePiece]:
    """The whole outline in increasing s: each space, then the tip land to the next.
    Spaces of a are centred at s = k p, of b at s = (k + 1/2) p."""
    pair = gear.pair
    z = pair.teeth_of(gear.role)
    p = perimeter(pair, gear.role) / z
    first = 0.0 if gear.role == "a" else p / 2
    spaces = [space_pieces(gear, first + k * p) for k in range(z)]
    out: list[OutlinePiece] = []
    addendum = pair.addendum * pair.module
    for k, (pieces, _, (top, s0)) in enumerate(spaces):
        out += pieces
        next_top, s1 = spaces[(k + 1) % z][1]
        if k == z - 1:
            s1 += z * p
        if s1 <= s0:
            raise ValueError(f"the teeth come to a point at s = {s0:.4g} mm (no tip land)")
        s = chebyshev(s0, s1, NODES["tip"])
        tip = offset_points(gear, s, addendum)
        tip[0], tip[-1] = top, next_top
        out.append(OutlinePiece("tip", s, tip))
    return out


def dense_outline(gear: NoncircularGear, per_piece: int = 60) -> np.ndarray:
    """The outline as a closed polygon, counter-clockwise in the gear's frame, from the
    pieces' own interpolants (what the solid is made of), for checks and plots."""
    from scipy.interpolate import BarycentricInterpolator
    chunks = []
    for piece in outline_pieces(gear):
        u = chebyshev(piece.params[0], piece.params[-1], per_piece)
        chunks.append(BarycentricInterpolator(piece.params, piece.points)(u)[:-1])
    polygon = np.vstack(chunks)
    return polygon[::-1] if gear.role == "a" else polygon


def crossing(polygon: np.ndarray, window: int) -> int | None:
    """Index of the first edge of a closed polygon that crosses another edge at most
    `window` edges along (an undercut fillet looping under its flank, a folded flank or
    neighbouring flanks meeting), None when it is simple there."""
    a, b = polygon, np.roll(polygon, -1, axis=0)
    n = len(polygon)

    def side(p, q, r):
        return (q[:, 0] - p[:, 0]) * (r[:, 1] - p[:, 1]) - (q[:, 1] - p[:, 1]) * (r[:, 0] - p[:, 0])
    for d in range(2, min(window, n - 2) + 1):
        c, e = np.roll(a, -d, axis=0), np.roll(b, -d, axis=0)
        hit = (side(a, b, c) * side(a, b, e) < 0) & (side(c, e, a) * side(c, e, b) < 0)
        if hit.any():
            return int(np.argmax(hit))
    return None


# ------------------------------------------------------------------ the pieces the solid is made of

@lru_cache(maxsize=16)
def fitted_pieces(gear: NoncircularGear) -> tuple:
    """The outline's pieces as B-splines with few poles (profiles.outline's refit: fillets
    by arc length, the rest by their own parameter), in increasing s."""
    return tuple(fitted(piece) for piece in outline_pieces(gear))
