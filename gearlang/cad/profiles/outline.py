"""The whole transverse outline of a gear as one wire: B-splines and an exact root arc per
tooth space, an exact arc per tip land; no booleans. Each space is one space rotated by
the pitch angle 2 pi / z (its poles rotated).

Every spline piece is refit at the fewest Chebyshev nodes that keep it within
`FIT_TOLERANCE` of its chord from the profile's own interpolant (the flank in roll angle,
the fillet by arc length, along which it is far smoother than in the tool angle): poles
are what every edge, swept surface and STEP entity pays for.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from gearlang.cad.profiles.bspline import (BSpline, arc_length_inverse, concatenate, fewest_nodes,
                                  interpolate, reversed_curve, rotation)
from gearlang.cad.profiles.involute import HalfProfile, half_profile, mirror
from gearlang.cad.spec import GearSpec


Segment = tuple  # ("spline", BSpline) or ("arc", radius, a0, a1): counter-clockwise

FIT_TOLERANCE = 1e-8   # refit pieces within this fraction of their chord (2e-8 m on a flank)


class Sampled(Protocol):
    """What `fitted` reads of a piece: an involute `Piece` or a noncircular `OutlinePiece`."""

    @property
    def kind(self) -> str: ...
    @property
    def params(self) -> np.ndarray: ...
    @property
    def points(self) -> np.ndarray: ...


def fitted(piece: Sampled) -> BSpline:
    """The piece as a B-spline with few poles: the interpolant of its exact points, refit
    (flank by roll angle, fillet by arc length) at the fewest nodes within tolerance."""
    from scipy.interpolate import BSpline as _SciPy
    reference = interpolate(piece.params, piece.points)
    curve = _SciPy(reference.knots, reference.poles, reference.degree)
    tolerance = FIT_TOLERANCE * float(np.linalg.norm(piece.points[-1] - piece.points[0]))
    most = len(piece.params) - 1
    length = float(reference.knots[-1])
    if piece.kind == "fillet":
        parameter, total = arc_length_inverse(reference)
        fit = fewest_nodes(lambda s: curve(parameter(s)), 0.0, 1.0, tolerance, most, total)
    else:
        fit = fewest_nodes(lambda t: curve(t * length), 0.0, 1.0, tolerance, most, length)
    return reference if fit is None else fit


def space_segments(profile: HalfProfile) -> list[Segment]:
    """One tooth space, counter-clockwise, as smooth pieces: flank, fillet, the root arc
    (one exact arc across the centre line), fillet, flank (space centred on +x). Each
    piece is its own edge: OCCT's mass properties integrate a spline with C0 joins
    inexactly, and one edge per smooth piece keeps volumes exact."""
    out: list[Segment] = []
    halves = [fitted(p) for p in profile.pieces if p.kind != "root"]
    for curve in reversed(halves):
        out.append(("spline", reversed_curve(curve)))
    root = next((p for p in profile.pieces if p.kind == "root"), None)
    if root is not None:
        radius = float(np.hypot(*root.points[-1]))
        angle = abs(float(math.atan2(root.points[-1][1], root.points[-1][0])))
        out.append(("arc", radius, -angle, angle))
    for curve in halves:
        out.append(("spline", mirror_curve(curve, False)))
    return out


def space_curve(profile: HalfProfile) -> BSpline:
    """The whole space as one spline (C0 joins): for plotting and point checks."""
    halves = [interpolate(p.params, p.points) for p in profile.pieces]
    lower = [reversed_curve(mirror_curve(c, True)) for c in reversed(halves)]
    upper = [mirror_curve(c, False) for c in halves]
    return concatenate(lower + upper)


def mirror_curve(curve: BSpline, flip: bool) -> BSpline:
    """Identity for the half at negative angles, the reflected half otherwise."""
    if flip:
        return curve
    return BSpline(curve.degree, curve.knots, mirror(curve.poles))


def rotate_segment(segment: Segment, angle: float) -> Segment:
    if segment[0] == "spline":
        return ("spline", segment[1].transformed(rotation(angle)))
    _, radius, a0, a1 = segment
    return ("arc", radius, a0 + angle, a1 + angle)


def outline(spec: GearSpec) -> tuple[list[list[Segment]], list[tuple[float, float, float]], HalfProfile]:
    """The outline of `spec`: for each of the z spaces its segments, and z tip arcs
    (radius, a0, a1), in counter-clockwise order (space k, then tip arc k).

    Space k is centred at angle (k + 1/2) 2 pi/z for external gears (tooth k centred at
    k 2 pi / z) and at k 2 pi / z for internal gears (ring tooth k at (k + 1/2) 2 pi / z).
    """
    profile = half_profile(spec)
    z = spec.teeth
    pitch = 2 * math.pi / z
    base = space_segments(profile)
    start = base[0][1].poles[0]
    end = base[-1][1].poles[-1]
    a_start = math.atan2(start[1], start[0])
    a_end = math.atan2(end[1], end[0])
    offset = pitch / 2 if not spec.internal else 0.0
    spaces: list[list[Segment]] = []
    arcs: list[tuple[float, float, float]] = []
    radius = float(np.hypot(*end))
    for k in range(z):
        angle = offset + k * pitch
        spaces.append([rotate_segment(seg, angle) for seg in base])
        arcs.append((radius, a_end + angle, a_start + angle + pitch))
    return spaces, arcs, profile
