"""Straight bevel gears by Tredgold's approximation (seed §1.13, Fig. 1.29).

The heel tooth is the tooth of the virtual spur gear on the back cone: z_v = z / cos(delta)
teeth of the same module, pitch radius r_v = r / cos(delta). Developing the back cone,
a virtual point (rho_v, theta_v) sits on the back cone at radius rho_v cos(delta), height
rho_v sin(delta) - r tan(delta) (heel pitch circle in z = 0, pitch apex at z = H =
r / tan(delta)), turned theta_v / cos(delta) about the axis. Every tooth surface of a
straight bevel gear is a cone through the pitch apex, so the heel section is projected
centrally from the apex onto the plane z = 0, and the toe section is the heel section
scaled about the apex by (A - F)/A (A = r / sin(delta) the cone distance, F the face
width along the cone); a ruled loft between the two gives conical flanks.
"""

from __future__ import annotations

import math

import numpy as np
from OCP.BRepOffsetAPI import BRepOffsetAPI_ThruSections
from OCP.gp import gp_Pnt, gp_Trsf
from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
from OCP.TopoDS import TopoDS, TopoDS_Edge, TopoDS_Shape

from gearlang.cad.profiles.outline import space_segments
from gearlang.cad.profiles.involute import HalfProfile, Piece, half_profile
from gearlang.cad.spec import GearSpec


def pitch_cone_angle(z: int, z_mate: int, shaft_angle: float) -> float:
    """tan(delta_1) = sin(Sigma) / (z_2 / z_1 + cos(Sigma))."""
    return math.atan2(math.sin(shaft_angle), z_mate / z + math.cos(shaft_angle))


def _to_heel_plane(points: np.ndarray, r: float, delta: float) -> np.ndarray:
    rho = np.hypot(points[:, 0], points[:, 1])
    theta = np.arctan2(points[:, 1], points[:, 0]) / math.cos(delta)
    radius = rho * math.cos(delta)
    height = rho * math.sin(delta) - r * math.tan(delta)
    apex = r / math.tan(delta)
    scale = apex / (apex - height)
    return np.stack([radius * scale * np.cos(theta), radius * scale * np.sin(theta)], axis=-1)


def heel_profile(spec: GearSpec, delta: float) -> HalfProfile:
    """The virtual gear's half tooth space, carried to the heel plane."""
    virtual = spec.with_(teeth=spec.teeth / math.cos(delta))  # z_v need not be whole
    profile = half_profile(virtual)
    r = spec.pitch_radius
    pieces = tuple(Piece(p.kind, p.params, _to_heel_plane(p.points, r, delta)) for p in profile.pieces)
    end = pieces[-1].points[-1]
    return HalfProfile(pieces, float(np.hypot(*end)), profile.undercut, profile.base_radius,
                       profile.flank_base_angle, profile.flank_sense, profile.flank_roll)


def bevel_solid(spec: GearSpec, delta: float) -> TopoDS_Shape:
    """A straight bevel gear: axis +z, heel in z = 0, apex at z = r / tan(delta)."""
    from gearlang.cad.profiles.outline import rotate_segment
    from gearlang.cad.solids.occ import arc_edge, wire_of
    from gearlang.cad.solids.cylindrical import segment_edge
    z = spec.teeth
    pitch = 2 * math.pi / z
    base = space_segments(heel_profile(spec, delta))
    start, end = base[0][1].poles[0], base[-1][1].poles[-1]
    a_start, a_end = math.atan2(start[1], start[0]), math.atan2(end[1], end[0])
    radius = float(np.hypot(*end))
    edges: list[TopoDS_Edge] = []
    for k in range(z):
        angle = pitch / 2 + k * pitch
        edges.extend(segment_edge(rotate_segment(seg, angle)) for seg in base)
        edges.append(arc_edge(radius, a_end + angle, a_start + angle + pitch))
    heel = wire_of(edges)
    r = spec.pitch_radius
    cone = r / math.sin(delta)
    apex = gp_Pnt(0, 0, r / math.tan(delta))
    trsf = gp_Trsf()
    trsf.SetScale(apex, (cone - spec.face_width) / cone)
    toe = TopoDS.Wire(BRepBuilderAPI_Transform(heel, trsf, True).Shape())
    loft = BRepOffsetAPI_ThruSections(True, True, 1e-6)
    loft.AddWire(heel)
    loft.AddWire(toe)
    loft.CheckCompatibility(False)
    loft.Build()
    return loft.Shape()
