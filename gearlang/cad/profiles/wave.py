"""The wave generator's deformation of a flexspline (seed 1.17.4, Eq. 1.33), pure numpy.

The wave generator is an elliptical plug: semi-major axis a = r_bore + w0 and the
semi-minor b for which the ellipse's perimeter is the round bore's, 2 pi r_bore. The
flexspline's bore sits on it; every other fibre of the tooth ring is carried along the
normal of the deformed curve (plane sections stay plane and normal):

    P(rho, theta) = E(t) + (rho - r_bore) n(t),   s_N(t) = r_n theta,

with E(t) = (a cos t, b sin t), n its outward unit normal and s_N the arc length along the
neutral line N = E + (r_n - r_bore) n from the major axis. The neutral line is therefore
exactly inextensible (its points keep their arc length r_n theta), and every offset of it
- the pitch curve among them - keeps its perimeter 2 pi rho. To first order in w0/r this is
the classical field w = w0 cos 2 theta, v = -(w0/2) sin 2 theta (v' = -w); the second-order
terms make it close exactly. Angles are measured in the wave generator's frame (major axis
on +x). No OCP here (`gearlang codegen` writes the map as its formula).
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Callable

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq
from scipy.special import ellipe, ellipeinc

from gearlang.cad.profiles.bspline import DEGREE, BSpline, _chebyshev_fit, arc_length_inverse, fewest_nodes, interpolate
from gearlang.cad.profiles.involute import half_profile
from gearlang.cad.spec import GearSpec
from gearlang.records import dataclass


@lru_cache(maxsize=None)
def semi_axes(bore: float, amplitude: float) -> tuple[float, float]:
    """(a, b) of the ellipse of semi-major bore + w0 whose perimeter is 2 pi bore:
    4 b E(-(a^2 - b^2)/b^2) = 2 pi r_bore (complete elliptic integral of the second kind)."""
    a = bore + amplitude
    perimeter = lambda b: 4 * b * ellipe(-(a * a - b * b) / (b * b)) - 2 * math.pi * bore  # noqa: E731
    return a, brentq(perimeter, bore - 3 * amplitude, bore, xtol=1e-14, rtol=1e-15)


@dataclass(frozen=True)
class Wave:
    """A flexspline on its wave generator (mm): the round bore radius, the neutral line's
    radius (inside the wall under the roots) and the radial amplitude w0 on the major axis."""

    bore: float
    neutral: float
    amplitude: float

    @property
    def axes(self) -> tuple[float, float]:
        return semi_axes(self.bore, self.amplitude)

    def normal_angle(self, t: np.ndarray) -> np.ndarray:
        """Direction of the outward normal at parameter t, continuous in t (0 at t = 0)."""
        a, b = self.axes
        c, s = np.cos(t), np.sin(t)
        return t + np.arctan2((a - b) * s * c, b * c * c + a * s * s)

    def neutral_arc(self, t: np.ndarray) -> np.ndarray:
        """Arc length of the neutral line from the major axis: the ellipse's,
        b E(t | -(a^2-b^2)/b^2), plus the offset's h * (turn of the normal)."""
        a, b = self.axes
        return b * ellipeinc(t, -(a * a - b * b) / (b * b)) + (self.neutral - self.bore) * self.normal_angle(t)

    def parameter(self, theta: np.ndarray) -> np.ndarray:
        """The ellipse parameter t carrying material angle theta, s_N(t) = r_n theta: theta
        plus a periodic spline (period pi) of t - theta tabulated by Newton (`_tables`)."""
        theta = np.asarray(theta, dtype=float)
        return theta + _tables(self.bore, self.neutral, self.amplitude)[0](theta)

    def material_angle(self, t: np.ndarray) -> np.ndarray:
        """The inverse: the material angle s_N(t) / r_n at ellipse parameter t."""
        t = np.asarray(t, dtype=float)
        return t + _tables(self.bore, self.neutral, self.amplitude)[1](t)

    def frame(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points E(t) of the plug's ellipse and the unit outward normals there."""
        a, b = self.axes
        c, s = np.cos(t), np.sin(t)
        normal = np.stack([b * c, a * s], axis=-1)
        normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
        return np.stack([a * c, b * s], axis=-1), normal

    def deform(self, points: np.ndarray) -> np.ndarray:
        """Points of the round flexspline (wave generator frame) where the plug puts them."""
        points = np.asarray(points, dtype=float)
        return self.deform_polar(np.hypot(points[..., 0], points[..., 1]),
                                 np.arctan2(points[..., 1], points[..., 0]))

    def deform_polar(self, rho: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """The same for round points given by radius and material angle."""
        on, normal = self.frame(self.parameter(theta))
        return on + (np.asarray(rho) - self.bore)[..., None] * normal

    def undeform(self, points: np.ndarray) -> np.ndarray:
        """The inverse map: the round flexspline's point that lands on each point (the foot
        on the ellipse by Newton on (P - E) . E' = 0, the height along its normal)."""
        points = np.asarray(points, dtype=float)
        a, b = self.axes
        t = np.arctan2(points[:, 1] * a, points[:, 0] * b)
        for _ in range(50):
            c, s = np.cos(t), np.sin(t)
            rx, ry = points[:, 0] - a * c, points[:, 1] - b * s
            f = -rx * a * s + ry * b * c
            df = -(a * a * s * s + b * b * c * c) - rx * a * c - ry * b * s
            step = f / df
            t = t - step
            if np.max(np.abs(step), initial=0.0) < 1e-14:
                break
        on, normal = self.frame(t)
        rho = self.bore + np.einsum("ij,ij->i", points - on, normal)
        theta = self.material_angle(t)
        return rho[:, None] * np.stack([np.cos(theta), np.sin(theta)], axis=-1)


WAVE_TABLE = 2048   # nodes of the tables over the period pi (cubic error ~1e-15 rad)


@lru_cache(maxsize=64)
def _tables(bore: float, neutral: float, amplitude: float) -> tuple[CubicSpline, CubicSpline]:
    """Periodic cubic splines of t(theta) - theta and theta(t) - t (both of period pi: the
    ellipse is symmetric), t solved from s_N(t) = r_n theta by Newton to 1e-14 rad."""
    wave = Wave(bore, neutral, amplitude)
    a, b = wave.axes
    h = neutral - bore
    theta = np.linspace(0.0, math.pi, WAVE_TABLE + 1)
    t = theta.copy()
    for _ in range(60):
        c, s = np.cos(t), np.sin(t)
        speed = np.sqrt(a * a * s * s + b * b * c * c)
        step = (wave.neutral_arc(t) - neutral * theta) / (speed + h * a * b / speed ** 2)
        t = t - step
        if np.max(np.abs(step)) < 1e-15:
            break
    forward = t - theta
    forward[-1] = forward[0]
    grid = np.linspace(0.0, math.pi, WAVE_TABLE + 1)
    back = wave.neutral_arc(grid) / neutral - grid
    back[-1] = back[0]
    return (CubicSpline(theta, forward, bc_type="periodic"), CubicSpline(grid, back, bc_type="periodic"))


def turned(points: np.ndarray, angle: float) -> np.ndarray:
    """Points turned counter-clockwise by `angle` about the origin."""
    c, s = math.cos(angle), math.sin(angle)
    points = np.asarray(points)
    x, y = points[..., 0], points[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


# ------------------------------------------------------------------ the deformed outline

WAVE_TOLERANCE = 1e-6   # mm: each deformed piece's B-spline against the mapped exact points
WAVE_NODES = 60


def round_pitch(spec: GearSpec) -> list[tuple[str, Callable[[np.ndarray], np.ndarray], float]]:
    """One pitch of the round external outline as exact curves of u in [0, 1], counter-
    clockwise (space 0 centred on +x, then the tip land to space 1): (kind, curve, length).
    Flanks and fillets are profiles.involute's interpolants of the exact points (1e-11 mm); the
    root and the tip land are circles."""
    profile = half_profile(spec)
    halves = []
    for piece in profile.pieces:
        if piece.kind == "root":
            continue
        reference = interpolate(piece.params, piece.points)
        lo, hi = float(reference.knots[0]), float(reference.knots[-1])
        if piece.kind == "fillet":   # by arc length: far smoother than by the tool's angle
            inverse, total = arc_length_inverse(reference)
            halves.append((piece.kind, (lambda c, f: lambda u: c.evaluate(f(u)))(reference, inverse), total))
        else:
            halves.append((piece.kind, (lambda c, a, b: lambda u: c.evaluate(a + (b - a) * u))(reference, lo, hi),
                           hi - lo))
    out: list[tuple[str, Callable[[np.ndarray], np.ndarray], float]] = []
    for kind, curve, length in reversed(halves):
        out.append((kind, (lambda c: lambda u: c(1.0 - u))(curve), length))
    root = next((p for p in profile.pieces if p.kind == "root"), None)
    if root is not None:
        radius = float(np.hypot(*root.points[-1]))
        angle = abs(math.atan2(root.points[-1][1], root.points[-1][0]))
        out.append(("root", _arc(radius, -angle, angle), 2 * angle * radius))
    for kind, curve, length in halves:
        out.append((kind, (lambda c: lambda u: c(u) * np.array([1.0, -1.0]))(curve), length))
    end = out[-1][1](np.array([1.0]))[0]
    start = out[0][1](np.array([0.0]))[0]
    a_end, a_start = math.atan2(end[1], end[0]), math.atan2(start[1], start[0]) + 2 * math.pi / spec.teeth
    tip = float(np.hypot(*end))
    out.append(("tip", _arc(tip, a_end, a_start), tip * (a_start - a_end)))
    return out


def _arc(radius: float, a0: float, a1: float) -> Callable[[np.ndarray], np.ndarray]:
    return lambda u: radius * np.stack([np.cos(a0 + (a1 - a0) * u), np.sin(a0 + (a1 - a0) * u)], axis=-1)


def deformed_outline(spec: GearSpec, wave: Wave, relative: float,
                     tolerance: float = WAVE_TOLERANCE) -> list[BSpline]:
    """The closed outline of flexspline `spec` with its material turned by `relative` from
    the wave generator's major axis (space 0 centred at relative + pi/z), deformed by
    `wave`: every piece of every pitch mapped point by point and refit at the fewest
    Chebyshev nodes within `tolerance` (mm), its ends exact, each end the next's start."""
    pitch = round_pitch(spec)
    z = spec.teeth
    counts: dict[int, int] = {}
    curves: list[BSpline] = []
    for k in range(z):
        turn = relative + (k + 0.5) * 2 * math.pi / z
        for j, (_, curve, length) in enumerate(pitch):
            mapped = (lambda c, a: lambda u: wave.deform(turned(c(u), a)))(curve, turn)
            fit = _checked(mapped, counts[j], tolerance, length) if j in counts else None
            if fit is None:
                fit = fewest_nodes(mapped, 0.0, 1.0, tolerance, WAVE_NODES, length)
                if fit is None:
                    raise ValueError(f"a deformed flexspline piece needs more than {WAVE_NODES} nodes")
                counts[j] = len(fit.poles)
            curves.append(fit)
    for previous, spline in zip([curves[-1]] + curves[:-1], curves):
        spline.poles[0] = previous.poles[-1]   # the same end point, bit for bit
    return curves


def _checked(evaluate: Callable[[np.ndarray], np.ndarray], n: int, tolerance: float,
             length: float) -> BSpline | None:
    """The interpolant at n Chebyshev-Lobatto nodes of [0, 1], when within `tolerance` at
    four points in every gap (as `fewest_nodes` checks); None otherwise."""
    nodes, knots, solve, check, basis = _chebyshev_fit(n)
    poles = solve @ evaluate(nodes)
    error = np.linalg.norm(basis @ poles - evaluate(check), axis=-1)
    return BSpline(min(DEGREE, n - 1), knots * length, poles) if error.max() <= tolerance else None
