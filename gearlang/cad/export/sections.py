"""2D outlines for laser, waterjet or wire cutting and for drawings: each planar gear of
the layout cut at its mid-plane, placed and posed as in the assembly, as true curves.
A cylindrical gear (a helical one's transverse section at mid-face): exact arcs (root,
tip, rim, bore) and cubic Bezier pieces fitted to the profile's splines within
`TOLERANCE`. A rack: the basic-rack polygon of its solid (gearlang.cad.profiles.rack,
phased by gearlang.cad.layout.phases.rack_phase) as straight lines, moved by half its
shear at mid-face. A noncircular gear: the B-spline pieces its solid is made of
(gearlang.cad.profiles.noncircular.fitted_pieces) as cubic pieces, turned at the pose.

Cubic pieces (not the profiles' degree-7 splines) because SVG has only cubic Beziers and
most cutting software reads only cubic DXF splines. Each flank or fillet piece is split
until the cubic Hermite interpolant of the exact spline (ends and end tangents) stays within
`TOLERANCE` of it at every sample; the result is C1 along each piece. Pure numpy/scipy:
no build123d or OCP, so the flat export runs without the solids.
"""

from __future__ import annotations

import math
from dataclasses import field
from functools import lru_cache

import numpy as np

from gearlang.cad.layout.phases import rack_phase
from gearlang.cad.layout.placement import Layout
from gearlang.cad.profiles.bspline import BSpline, reversed_curve, rotation
from gearlang.cad.profiles.noncircular import NoncircularGear, fitted_pieces
from gearlang.cad.profiles.outline import outline
from gearlang.cad.profiles.rack import rack_outline
from gearlang.cad.spec import GearSpec
from gearlang.model import GearKind
from gearlang.records import dataclass

TOLERANCE = 1e-5   # mm: each cubic within 0.01 um of the profile's spline (itself ~1e-5 um off)
_SAMPLES = np.linspace(0.0, 1.0, 17)[1:-1]


@dataclass(frozen=True)
class Arc:
    """Counter-clockwise from `start` to `end` (radians) about `centre` when end > start,
    clockwise when end < start."""

    centre: tuple[float, float]
    radius: float
    start: float
    end: float

    def point(self, angle: float) -> np.ndarray:
        return np.array([self.centre[0] + self.radius * math.cos(angle),
                         self.centre[1] + self.radius * math.sin(angle)])


@dataclass(frozen=True)
class Line:
    """A straight segment from `start` to `end` (mm): a rack's flanks, lands and bar."""

    start: tuple[float, float]
    end: tuple[float, float]


@dataclass(frozen=True)
class Bezier:
    """A cubic Bezier piece: four control points (mm)."""

    points: np.ndarray   # (4, 2)


@dataclass
class Loop:
    """A closed curve: arcs, lines and Bezier pieces in order, or one full circle."""

    pieces: list = field(default_factory=list)
    circle: tuple[tuple[float, float], float] | None = None   # (centre, radius)


@dataclass
class Section:
    """One gear's mid-plane outline: its tooth loop and any rim or bore circle."""

    body: str       # the body instance (`planet[2]`)
    gear: str
    loops: list[Loop]


def cubic_pieces(curve: BSpline, transform: np.ndarray, offset: np.ndarray,
                 tolerance: float = TOLERANCE) -> list[Bezier]:
    """The spline `curve` (mapped by `transform` then `offset`) as cubic Beziers within
    `tolerance` of it, split where the cubic Hermite interpolant strays."""
    from scipy.interpolate import BSpline as _SciPy
    spline = _SciPy(curve.knots, curve.poles, curve.degree)
    slope = spline.derivative()
    a0, b0 = float(curve.knots[0]), float(curve.knots[-1])
    out: list[Bezier] = []
    stack = [(a0, b0)]
    while stack:
        a, b = stack.pop()
        h = b - a
        p0, p3 = spline(a), spline(b)
        p1 = p0 + slope(a) * h / 3
        p2 = p3 - slope(b) * h / 3
        s = _SAMPLES[:, None]
        cubic = ((1 - s) ** 3 * p0 + 3 * (1 - s) ** 2 * s * p1 + 3 * (1 - s) * s ** 2 * p2
                 + s ** 3 * p3)
        error = float(np.max(np.linalg.norm(cubic - spline(a + _SAMPLES * h), axis=1)))
        if error > tolerance and h > (b0 - a0) * 1e-6:
            stack += [((a + b) / 2, b), (a, (a + b) / 2)]   # the first half is popped first
            continue
        control = np.array([p0, p1, p2, p3]) @ transform.T + offset
        out.append(Bezier(control))
    return out


def gear_loops(spec: GearSpec, x: float, y: float, angle: float,
               tolerance: float = TOLERANCE) -> list[Loop]:
    """The outline of `spec` turned by `angle` about its axis at (x, y): the teeth loop
    (counter-clockwise) and a ring's rim or an external gear's bore circle."""
    spaces, arcs, _ = outline(spec)
    # the profile at height h is the one at 0 turned by h tan(beta) / r (Eq. 1.9): at mid-face
    # (a herringbone's apex plane too) that is half the face's twist
    turn = angle + spec.twist / 2
    matrix, offset = rotation(turn), np.array([x, y])
    teeth = Loop()
    for space, (radius, t0, t1) in zip(spaces, arcs):
        for segment in space:
            if segment[0] == "spline":
                teeth.pieces += cubic_pieces(segment[1], matrix, offset, tolerance)
            else:
                _, r, a0, a1 = segment
                teeth.pieces.append(Arc((x, y), r, a0 + turn, a1 + turn))
        teeth.pieces.append(Arc((x, y), radius, t0 + turn, t1 + turn))
    loops = [teeth]
    if spec.internal:
        # the rim of gearlang.cad.solids.cylindrical.rim_radius (kept free of OCP here)
        loops.append(Loop(circle=((x, y), spec.root_radius + spec.rim * spec.module)))
    elif spec.bore > 0:
        loops.append(Loop(circle=((x, y), spec.bore / 2)))
    return loops


def rack_loops(layout: Layout, gear: str, x: float, y: float, turn: float = 0.0) -> list[Loop]:
    """The rack `gear` with its frame's origin at (x, y), its bar turned by `turn` (the
    placement's rack_turn): the corner polygon of gearlang.cad.solids.rack (its teeth
    phased against the mate by `rack_phase`), moved along its x by half the shear
    b tan(beta): the prism's section at mid-face."""
    spec = layout.specs[gear]
    x0, count, shear = rack_phase(spec, layout, gear)
    local = np.array(rack_outline(spec, x0, count)) + [shear / 2, 0.0]
    corners = local @ rotation(turn).T + [x, y]
    ends = zip(corners, np.roll(corners, -1, axis=0))
    return [Loop([Line((float(a[0]), float(a[1])), (float(b[0]), float(b[1])))
                  for a, b in ends if np.hypot(*(b - a)) > 1e-12])]


@lru_cache(maxsize=8)
def _noncircular_cubics(gear: NoncircularGear, tolerance: float) -> tuple[Bezier, ...]:
    """The outline's cubic pieces in the gear's own frame, made once per gear: posing maps
    the control points (a Bezier is affine invariant)."""
    curves = list(fitted_pieces(gear))
    if gear.role == "a":   # a's s runs clockwise (gearlang.cad.profiles.noncircular.pitch_frame)
        curves = [reversed_curve(c) for c in reversed(curves)]
    return tuple(b for c in curves for b in cubic_pieces(c, np.eye(2), np.zeros(2), tolerance))


def noncircular_loops(gear: NoncircularGear, x: float, y: float, angle: float,
                      tolerance: float = TOLERANCE) -> list[Loop]:
    """The noncircular gear's outline turned by `angle` about its axis at (x, y): the
    pieces of gearlang.cad.solids.noncircular's face (a's reversed, so both run
    counter-clockwise) as cubic pieces."""
    matrix, offset = rotation(angle), np.array([x, y])
    return [Loop([Bezier(b.points @ matrix.T + offset) for b in _noncircular_cubics(gear, tolerance)])]


def has_outline(layout: Layout, gear: str) -> bool:
    """Whether `gear`'s mid-plane section is a planar outline: a cylindrical gear, a rack
    or a built noncircular gear (not a bevel, a worm on its crossed axis or a harmonic
    drive's flexspline)."""
    if gear not in layout.specs or gear in layout.cones or gear in layout.worms or gear in layout.waves:
        return False
    return gear in layout.noncircular or not layout.train.gears[gear].noncircular


def left_out(layout: Layout) -> list[str]:
    """The gears `layout_sections` leaves out, in layout order."""
    return [g for p in layout.bodies.values() for g in p.gears if not has_outline(layout, g)]


def layout_sections(layout: Layout, angle: float = 0.0) -> tuple[list[Section], list[str]]:
    """Every planar gear of every body instance at input angle `angle`, and the gears
    left out (`left_out`)."""
    pose = layout.pose(angle)
    sections: list[Section] = []
    for p in layout.bodies.values():
        x, y, turn = pose[p.name]
        for gear in p.gears:
            if not has_outline(layout, gear):
                continue
            if layout.train.gears[gear].kind is GearKind.RACK:   # slid, its bar's turn fixed
                loops = rack_loops(layout, gear, x, y, turn)
            elif gear in layout.noncircular:
                loops = noncircular_loops(layout.noncircular[gear], x, y, p.phase[gear] + turn)
            else:
                loops = gear_loops(layout.specs[gear], x, y, p.phase[gear] + turn)
            sections.append(Section(p.name, gear, loops))
    return sections, left_out(layout)
