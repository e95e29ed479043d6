"""Checks before any B-rep is built: every tooth profile is a simple curve that leaves
the tooth some thickness, and every meshing pair's transverse outlines, posed across one
pitch of the input, do not interpenetrate.

Pure numpy on the exact profile points the solids are interpolated from
(`gearlang.cad.profiles.involute`, `gearlang.cad.profiles.bspline`), so a spec that would
build an invalid solid or an interfering mesh is refused in milliseconds, with a reason,
instead of after seconds of OCCT. A tooth space is a function of radius: half-angle phi(r) of the space
at radius r, so "is this point inside the gear's material" is one interpolation (all
teeth alike, the angle taken modulo the pitch). A helical pair has the same transverse
relation in every section (Eq. 1.9), so the section z = 0 stands for the whole face.
No OCP import here.
"""

from __future__ import annotations

import math
from collections.abc import Set as AbstractSet

import numpy as np

from gearlang.cad.layout.placement import Layout, input_pitch, mesh_instances
from gearlang.cad.profiles.bspline import interpolate
from gearlang.cad.profiles.involute import half_profile
from gearlang.cad.spec import GearSpec
from gearlang.model import GearKind, MeshKind
from gearlang.records import dataclass

# of the module: a circumferential overlap beyond this interferes. The analysis reads a
# pair tighter than 1e-3 m_n as jammed (analysis/geometry/checks.py, JAM_TOLERANCE) and so does this check;
# below it lie the interpolation of deep undercut fillets (about 1 um at m = 3) and
# manufacturing (ISO 1328 profile tolerances are several micrometres at module 1).
DEPTH_LIMIT = 1e-3
SAMPLES = 4000         # points per piece of the half profile (sagitta well under the limit)
POSES = 16             # input angles across one input pitch
OUTLINE_STRIDE = 8     # the probing outline takes every 8th point: depth varies smoothly


@dataclass(frozen=True)
class SpaceShape:
    """One gear's tooth space as a function of radius, and one pitch of its outline."""

    teeth: int
    internal: bool
    module: float
    root: float                  # root radius (mm)
    tip: float                   # tip radius as built (mm)
    radius: np.ndarray           # increasing radii of the half profile
    half_angle: np.ndarray       # the space's half-angle at those radii (rad)
    pitch_outline: np.ndarray    # (n, 2) one pitch of the outline, space centred on +x

    @property
    def offset(self) -> float:
        """Angle of space 0's centre in the gear frame (gearlang.cad.profiles.outline.outline)."""
        return 0.0 if self.internal else math.pi / self.teeth


class ProfileProblem(ValueError):
    """A tooth profile that would not make a valid solid; the message says why."""


def space_shape(spec: GearSpec) -> SpaceShape:
    """The dense half profile of `spec` as phi(r); ProfileProblem when it is not a simple
    tooth space (folds back, or leaves no tooth between two spaces)."""
    z = spec.teeth
    try:
        profile = half_profile(spec)
    except (ValueError, ArithmeticError) as exc:
        raise ProfileProblem(f"the tooth profile cannot be generated ({exc})") from None
    pieces = [p for p in profile.pieces if p.kind != "root"]
    dense = []
    for piece in pieces:
        curve = interpolate(piece.params, piece.points)
        u = curve.knots[0] + (curve.knots[-1] - curve.knots[0]) * 0.5 * (
            1 - np.cos(np.linspace(0.0, math.pi, SAMPLES)))
        dense.append(curve.evaluate(u))
    half = np.vstack(dense)                          # from the root outward, negative angles
    if not np.all(np.isfinite(half)):
        raise ProfileProblem("the tooth profile has non-finite points")
    radius = np.hypot(half[:, 0], half[:, 1])
    angle = -np.arctan2(half[:, 1], half[:, 0])      # the space's half-angle
    step = np.diff(radius)
    if spec.internal:
        step = -step
    if np.any(step < -1e-9 * max(1.0, spec.pitch_radius)):
        r = radius[1:][step < 0][0]
        raise ProfileProblem(f"the tooth flank folds back on itself near r = {r:.4g} mm")
    root = next((p for p in profile.pieces if p.kind == "root"), None)
    root_angle = float(-np.arctan2(root.points[-1][1], root.points[-1][0])) if root is not None else 0.0
    if np.min(angle) < -1e-9 or root_angle < -1e-9:
        raise ProfileProblem("the root fillets of one space cross its centre line "
                             "(the generating tool's tip is too wide for the space)")
    widest = float(np.max(angle))
    if widest >= math.pi / z:
        r = float(radius[np.argmax(angle)])
        raise ProfileProblem(f"neighbouring tooth spaces meet near r = {r:.4g} mm: "
                             f"the teeth have no thickness left there")
    order = np.argsort(radius, kind="stable")
    return SpaceShape(z, spec.internal, spec.module, spec.root_radius if root is None else
                      float(np.hypot(*root.points[-1])), profile.tip_radius, radius[order],
                      angle[order], _pitch_outline(half[::OUTLINE_STRIDE], root_angle,
                                                   profile.tip_radius, z))


def _pitch_outline(half: np.ndarray, root_angle: float, tip: float, z: int) -> np.ndarray:
    """One pitch of the outline: root arc, both halves of the space, the tip land."""
    root_r = float(np.hypot(*half[0]))
    arc = np.linspace(-root_angle, root_angle, 50)
    upper = half * np.array([1.0, -1.0])
    end = -math.atan2(half[-1][1], half[-1][0])
    land = np.linspace(end, 2 * math.pi / z - end, 200)
    return np.vstack([root_r * np.stack([np.cos(arc), np.sin(arc)], axis=-1), half, upper,
                      tip * np.stack([np.cos(land), np.sin(land)], axis=-1)])


def depth_inside(shape: SpaceShape, points: np.ndarray) -> np.ndarray:
    """How far each point (gear frame, mm) lies inside the gear's material: the
    circumferential overlap in the tooth band, the radial one beyond it; < 0 outside."""
    rho = np.hypot(points[:, 0], points[:, 1])
    pitch = 2 * math.pi / shape.teeth
    theta = np.arctan2(points[:, 1], points[:, 0]) - shape.offset
    t = np.abs((theta + pitch / 2) % pitch - pitch / 2)   # angle from the nearest space centre
    phi = np.interp(rho, shape.radius, shape.half_angle)
    band = (t - phi) * rho
    if shape.internal:
        return np.where(rho > shape.root, rho - shape.root, np.where(rho < shape.tip, rho - shape.tip, band))
    return np.where(rho < shape.root, shape.root - rho, np.where(rho > shape.tip, shape.tip - rho, band))


def window_outline(shape: SpaceShape, toward: float, half_width: float) -> np.ndarray:
    """The outline points of the teeth within `half_width` of direction `toward` (gear frame)."""
    pitch = 2 * math.pi / shape.teeth
    count = min(shape.teeth, 2 * int(math.ceil(half_width / pitch)) + 3)
    first = round((toward - shape.offset) / pitch) - count // 2
    pieces = []
    for k in range(first, first + count):
        c, s = math.cos(shape.offset + k * pitch), math.sin(shape.offset + k * pitch)
        pieces.append(shape.pitch_outline @ np.array([[c, s], [-s, c]]))
    return np.vstack(pieces)


def lens_half_width(shape: SpaceShape, distance: float, other: SpaceShape) -> float:
    """Half the angle, seen from this gear's axis, of its tooth band within reach of the
    mate (inside an external mate's tip circle, outside a ring's); 0 when out of reach.
    The band is centred towards the mate, or away from it for a pinion in a ring."""
    widest = 0.0
    for rho in np.linspace(min(shape.root, shape.tip), max(shape.root, shape.tip), 24):
        if other.internal:   # |P - ring centre| >= ring tip, P on the side away from it
            c = (other.tip ** 2 - distance ** 2 - rho ** 2) / (2 * distance * rho)
        else:                # |P - mate centre| <= mate tip
            c = (distance ** 2 + rho ** 2 - other.tip ** 2) / (2 * distance * rho)
        if c < 1:
            widest = max(widest, math.acos(max(-1.0, c)))
    return widest


def pair_overlap(a: SpaceShape, b: SpaceShape, pose_a: tuple[float, float, float],
                 pose_b: tuple[float, float, float]) -> float:
    """The deepest point of either outline inside the other (mm), gears at (x, y, angle)."""
    worst = -math.inf
    for (p, pp), (q, qp) in (((a, pose_a), (b, pose_b)), ((b, pose_b), (a, pose_a))):
        dx, dy = qp[0] - pp[0], qp[1] - pp[1]
        distance = math.hypot(dx, dy)
        if distance < 1e-12:
            continue
        reach = lens_half_width(p, distance, q)
        if reach == 0.0:
            continue
        toward = math.atan2(dy, dx) - pp[2] + (math.pi if q.internal else 0.0)
        local = window_outline(p, toward, reach)
        c, s = math.cos(pp[2]), math.sin(pp[2])
        world = local @ np.array([[c, s], [-s, c]]) + np.array([pp[0], pp[1]])
        c, s = math.cos(qp[2]), math.sin(qp[2])
        mine = (world - np.array([qp[0], qp[1]])) @ np.array([[c, -s], [s, c]])
        worst = max(worst, float(np.max(depth_inside(q, mine))))
    return worst


# ------------------------------------------------------------------ the whole layout

@dataclass(frozen=True)
class MeshOverlap:
    """The deepest interpenetration of one meshing pair of body instances."""

    a: str            # gear names
    b: str
    instance_a: str   # body instances (planet copies are `planet[2]`)
    instance_b: str
    depth: float      # mm, circumferential in the tooth band (<= 0: no overlap found)
    angle: float      # input angle (rad) where it is deepest
    limit: float      # mm: DEPTH_LIMIT times the smaller module

    @property
    def interferes(self) -> bool:
        return self.depth > self.limit


def profile_problems(specs: dict[str, GearSpec]) -> tuple[dict[str, SpaceShape], dict[str, str]]:
    """Each gear's SpaceShape, or why its profile would not make a valid solid."""
    shapes: dict[str, SpaceShape] = {}
    problems: dict[str, str] = {}
    for name, spec in specs.items():
        if spec.root_radius <= 0.0 or (not spec.internal and spec.bore / 2 >= spec.root_radius):
            problems[name] = (f"its root circle (r = {spec.root_radius:.4g} mm) leaves no "
                              f"material{' outside the bore' if spec.bore else ''}")
            continue
        try:
            shapes[name] = space_shape(spec)
        except ProfileProblem as exc:
            problems[name] = str(exc)
    return shapes, problems


def mesh_overlaps(layout: Layout, shapes: dict[str, SpaceShape],
                  skip: AbstractSet[tuple[str, str]] = frozenset()) -> list[MeshOverlap]:
    """Every parallel-axis pair of `layout` posed at POSES input angles across one input
    pitch; a positive depth beyond DEPTH_LIMIT m is an interference."""
    out: list[MeshOverlap] = []
    pitch = input_pitch(layout)
    angles = [pitch * i / POSES for i in range(POSES)]
    poses = [layout.pose(angle) for angle in angles]
    for pair in layout.pairs:
        if pair.kind not in (MeshKind.EXTERNAL, MeshKind.INTERNAL) or (pair.a, pair.b) in skip:
            continue
        if GearKind.RACK in (layout.train.gears[pair.a].kind, layout.train.gears[pair.b].kind):
            continue
        if pair.a not in shapes or pair.b not in shapes:
            continue
        limit = DEPTH_LIMIT * min(layout.specs[pair.a].module, layout.specs[pair.b].module)
        for ia, ib in mesh_instances(layout, pair):
            pa, pb = layout.bodies[ia], layout.bodies[ib]
            worst, where = -math.inf, 0.0
            for angle, pose in zip(angles, poses):
                (xa, ya, ta), (xb, yb, tb) = pose[ia], pose[ib]
                depth = pair_overlap(shapes[pair.a], shapes[pair.b],
                                     (xa, ya, pa.phase[pair.a] + ta), (xb, yb, pb.phase[pair.b] + tb))
                if depth > worst:
                    worst, where = depth, angle
            out.append(MeshOverlap(pair.a, pair.b, ia, ib, worst, where, limit))
    return out
