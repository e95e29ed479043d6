"""The harmonic drive's numpy check before any geometry: the deformed flexspline posed
against the circular spline over the mesh's period (`wave_overlap`), and what stops the
build (`wave_diagnostics`: helical teeth, a shared body, too large a wave, interference).
The layout of the drive: gearlang.cad.layout.harmonic; its OCCT check under `--check`:
gearlang.cad.checks.meshes. No OCP import here.
"""

from __future__ import annotations

import math

import numpy as np

from gearlang.cad.checks.precheck import DEPTH_LIMIT, POSES, SpaceShape, depth_inside, space_shape
from gearlang.cad.layout.harmonic import StrainWave, wave_period, wave_pose
from gearlang.cad.layout.placement import input_pitch
from gearlang.cad.profiles.wave import Wave, turned
from gearlang.diagnostics import error, warning
from gearlang.records import dataclass


def _polar_pitches(shape: SpaceShape, first: float, keep: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(radius, angle) of the outline points of the pitches `keep` (indices), pitch k
    starting at angle first + k 2 pi / z."""
    outline = shape.pitch_outline
    rho = np.hypot(outline[:, 0], outline[:, 1])
    angle = np.arctan2(outline[:, 1], outline[:, 0])
    turns = first + keep * (2 * math.pi / shape.teeth)
    return np.tile(rho, len(keep)), (angle[None, :] + turns[:, None]).ravel()


def mesh_depth(flex: SpaceShape, spline: SpaceShape, wave: Wave, relative: float,
               spline_turn: float) -> tuple[float, float]:
    """The deepest point of either outline inside the other (mm; < 0: apart), and where
    (angle from the major axis, rad). Frame: the wave generator's; the flexspline's tooth
    0 at `relative`, the spline's space 0 at `spline_turn`. Flexspline points go to the
    spline's frame by the forward map; spline points back to the round flexspline by the
    inverse map (`Wave.undeform`), where `depth_inside` measures them. With both tooth
    counts even, turning everything by pi maps teeth onto teeth and the two-lobed wave onto
    itself, so only the lobe on +x is looked at."""
    pf, pc = 2 * math.pi / flex.teeth, 2 * math.pi / spline.teeth
    reach_f = flex.tip + wave.amplitude          # no deformed flexspline point lies beyond
    kf = np.arange(flex.teeth)
    centres = relative + flex.offset + kf * pf - pf / 2
    tips = wave.deform(flex.tip * np.stack([np.cos(centres), np.sin(centres)], axis=-1))
    near = np.hypot(tips[:, 0], tips[:, 1]) > spline.tip - 0.5 * flex.module
    lobe = flex.teeth % 2 == 0 and spline.teeth % 2 == 0   # then the mesh is symmetric under pi
    if lobe:
        near &= np.cos(centres) > -0.05
    worst, where = -math.inf, 0.0
    if near.any():
        points = wave.deform_polar(*_polar_pitches(flex, relative + flex.offset, kf[near]))
        depth = depth_inside(spline, turned(points, -spline_turn))
        i = int(np.argmax(depth))
        worst, where = float(depth[i]), math.atan2(points[i, 1], points[i, 0])
    kc = np.arange(spline.teeth)
    angles = spline_turn + spline.offset + kc * pc
    tips = wave.deform(flex.tip * np.stack([np.cos(angles), np.sin(angles)], axis=-1))
    near = np.hypot(tips[:, 0], tips[:, 1]) > spline.tip - 0.5 * flex.module
    if lobe:
        near &= np.cos(angles) > -0.05
    if near.any():
        rho, angle = _polar_pitches(spline, spline_turn + spline.offset, kc[near])
        points = rho[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
        points = points[np.hypot(points[:, 0], points[:, 1]) < reach_f + 1e-9]
        if len(points):
            depth = depth_inside(flex, turned(wave.undeform(points), -relative))
            i = int(np.argmax(depth))
            if depth[i] > worst:
                worst, where = float(depth[i]), math.atan2(points[i, 1], points[i, 0])
    return worst, where


@dataclass(frozen=True)
class WaveOverlap:
    depth: float      # mm, deepest over the poses (<= 0: no overlap found)
    angle: float      # input angle where it is deepest (rad)
    at: float         # there, angle from the major axis (rad)


def wave_overlap(layout, strain: StrainWave, shapes: dict | None = None, poses: int = POSES) -> WaveOverlap:
    """The harmonic mesh posed at `poses` input angles over the input turn that moves the
    flexspline one pitch against the wave (the deformation's own period)."""
    shapes = shapes or {}
    flex = shapes.get(strain.flex) or space_shape(layout.specs[strain.flex])
    spline = shapes.get(strain.spline) or space_shape(layout.specs[strain.spline])
    pc = next(p for p in layout.bodies.values() if strain.spline in p.gears)
    period = wave_period(layout, strain) or input_pitch(layout)
    best = WaveOverlap(-math.inf, 0.0, 0.0)
    for k in range(poses):
        angle = period * k / poses
        pose = layout.pose(angle)
        psi, relative = wave_pose(layout, strain, pose)
        depth, at = mesh_depth(flex, spline, strain.wave, relative,
                               pc.phase[strain.spline] + pose[pc.name][2] - psi)
        if depth > best.depth:
            best = WaveOverlap(depth, angle, at)
    return best


def wave_diagnostics(layout, shapes: dict, flexible: set) -> list:
    """`cad-flexible-mesh` for every strain-wave mesh whose deformed flexspline, posed by
    `wave_overlap`, reaches into the circular spline deeper than DEPTH_LIMIT m."""
    out = []
    for a, b in sorted(flexible):
        mesh = next(m for m in layout.train.meshes if (m.a, m.b) == (a, b))
        span = mesh.span
        strain = layout.waves.get(a) or layout.waves.get(b)
        if strain is None:
            out.append(warning("cad-flexible-mesh", f"`{a} -- {b}` is a strain-wave mesh without a wave "
                               "generator body to deform the flexspline: it is built round and not checked",
                               span, help="declare the wave generator as a carrier on the common axis"))
            continue
        refused = _unbuildable(layout, strain)
        if refused:
            out.append(error("cad-unsupported-mesh", f"the CAD commands cannot build the "
                             f"strain-wave mesh `{a} -- {b}`: {refused}", span,
                             help="build the drive with spur teeth, the flexspline on a body of "
                                  "its own, and a wave amplitude of a few percent of its bore"))
            continue
        if strain.flex not in shapes or strain.spline not in shapes:
            continue   # cad-bad-profile has said why
        found = wave_overlap(layout, strain, shapes)
        limit = DEPTH_LIMIT * layout.specs[strain.flex].module
        if found.depth <= limit:
            continue
        out.append(warning(
            "cad-flexible-mesh",
            f"the flexspline `{strain.flex}`, deformed on its wave generator, reaches "
            f"{found.depth * 1000:.3g} um into the circular spline `{strain.spline}`",
            span,
            notes=(f"w0 = {strain.wave.amplitude:.4g} mm on the major axis; deepest "
                   f"{math.degrees(found.at):.3g} deg from it, at input angle "
                   f"{math.degrees(found.angle):.4g} deg; checked at {POSES} wave-generator angles "
                   f"on the deformed outlines",),
            help=_interference_help(layout, strain)))
    return out


AMPLITUDE_LIMIT = 0.25   # w0 / bore: real drives sit near 0.01; past ~0.57 no ellipse exists


def _unbuildable(layout, strain: StrainWave) -> str | None:
    """Why the deformed flexspline cannot be built, or None: it is extruded straight, on a
    body of its own, and its elliptical plug must keep the bore's perimeter."""
    sf, sc = layout.specs[strain.flex], layout.specs[strain.spline]
    if sf.helix or sc.helix or sf.herringbone or sc.herringbone:
        return "its teeth are helical, and the deformed flexspline is built with spur teeth"
    body = next(p for p in layout.bodies.values() if strain.flex in p.gears)
    if len(body.gears) > 1:
        return f"the flexspline `{strain.flex}` shares its body with other gears"
    wave = strain.wave
    if wave.bore <= 0 or wave.amplitude > AMPLITUDE_LIMIT * wave.bore:
        return (f"the wave amplitude w0 = {wave.amplitude:.4g} mm is more than "
                f"{AMPLITUDE_LIMIT:.0%} of the flexspline's bore ({wave.bore:.4g} mm)")
    return None


def _interference_help(layout, strain: StrainWave) -> str:
    """What to change: full-height teeth first; else the tooth difference, then the teeth."""
    sf, sc = layout.specs[strain.flex], layout.specs[strain.spline]
    if sf.addendum >= 1.0:
        return ("full-height teeth run tip against tip in the transition zone: use a reduced-height "
                "tooth system (25deg, addendum 0.8, dedendum 1.05 clears it at 200/202) and a few "
                "um of backlash, as examples/seed/harmonic.gear does")
    if sc.teeth - sf.teeth != 2:
        return (f"a two-lobe wave generator wants N_c - N_f = 2 (here {sc.teeth - sf.teeth}); "
                "with another difference the flexspline's teeth do not land in the spaces")
    return ("the reduced-height teeth still interfere at these tooth counts: try more teeth, "
            "a larger pressure angle or more backlash")
