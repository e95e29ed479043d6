"""Built-in verification: flank accuracy, solid validity, mesh interference and clearance.

- flank deviation: the largest distance from points of the analytic involute (sampled by
  roll angle, densely, over the kept flank) to the built B-spline edge, by
  GeomAPI_ProjectPointOnCurve;
- validity: BRepCheck_Analyzer, every shell closed (no free edges), positive volume;
- interference: the volume of the boolean common of two meshing solids, and their
  minimum distance (BRepExtrema_DistShapeShape).
"""

from __future__ import annotations

import math

import numpy as np
from OCP.BRepAlgoAPI import BRepAlgoAPI_Common
from OCP.BRepCheck import BRepCheck_Analyzer
from OCP.BRepExtrema import BRepExtrema_DistShapeShape
from OCP.BRepGProp import BRepGProp
from OCP.GeomAPI import GeomAPI_ProjectPointOnCurve
from OCP.GProp import GProp_GProps
from OCP.gp import gp_Pnt
from OCP.TopoDS import TopoDS_Shape

from gearlang.cad.profiles.outline import outline
from gearlang.cad.solids.occ import bspline_curve
from gearlang.cad.profiles.involute import involute_points, mirror
from gearlang.cad.spec import GearSpec
from gearlang.records import dataclass


def flank_deviation(spec: GearSpec, samples: int = 400) -> float:
    """Max distance (mm) from the analytic involute to the built flank edges of one space."""
    spaces, _, profile = outline(spec)
    curves = [bspline_curve(seg[1]) for seg in (spaces[0][0], spaces[0][-1])]
    t0, t1 = profile.flank_roll
    # stay a hair inside the ends, where the flank meets fillet and tip
    t = np.linspace(t0 + 1e-9, t1 - 1e-9, samples)
    lower = involute_points(profile.base_radius, profile.flank_base_angle, profile.flank_sense, t)
    points = np.vstack([lower, mirror(lower)])
    offset = math.pi / spec.teeth if not spec.internal else 0.0
    c, s = math.cos(offset), math.sin(offset)
    points = points @ np.array([[c, -s], [s, c]]).T
    worst = 0.0
    for x, y in points:
        best = math.inf
        for curve in curves:
            projector = GeomAPI_ProjectPointOnCurve(gp_Pnt(float(x), float(y), 0.0), curve)
            if projector.NbPoints():
                best = min(best, projector.LowerDistance())
        worst = max(worst, best)
    return worst


def volume(shape: TopoDS_Shape) -> float:
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props)
    return props.Mass()


@dataclass(frozen=True)
class SolidCheck:
    valid: bool
    closed: bool
    volume: float

    @property
    def ok(self) -> bool:
        return self.valid and self.closed and self.volume > 0


def check_solid(shape: TopoDS_Shape) -> SolidCheck:
    """BRepCheck validity, closed shells (no free edges) and the volume."""
    from OCP.ShapeAnalysis import ShapeAnalysis_FreeBounds
    from OCP.TopAbs import TopAbs_EDGE
    from OCP.TopExp import TopExp_Explorer
    valid = BRepCheck_Analyzer(shape).IsValid()
    free = ShapeAnalysis_FreeBounds(shape, 1e-7, False, False)
    explorer = TopExp_Explorer(free.GetClosedWires(), TopAbs_EDGE)
    closed = not explorer.More()
    explorer = TopExp_Explorer(free.GetOpenWires(), TopAbs_EDGE)
    closed = closed and not explorer.More()
    return SolidCheck(valid, closed, volume(shape))


@dataclass(frozen=True)
class MeshCheck:
    """Figures for one meshing pair at one pose."""

    overlap_volume: float      # mm^3, the boolean common
    relative_overlap: float    # overlap / the smaller solid's volume
    min_distance: float        # mm


def check_mesh(a: TopoDS_Shape, b: TopoDS_Shape) -> MeshCheck:
    """The common's volume and the least distance, worked out on the parts of `a` and `b`
    inside W, the overlap of their bounding boxes grown by a margin m: A ∩ B lies in W, and
    when the parts are at most m apart their closest points do too (a point of A within d
    of B lies in bbox(A) ∩ grow(bbox(B), d)), so both figures are those of the whole solids.
    Boundaries apart with neither solid inside the other: disjoint, no boolean needed;
    a solid volume in common: distance 0. Farther apart than m: the whole solids."""
    window, margin = _window(a, b)
    pa, pb = (a, b) if window is None else (_inside(a, window), _inside(b, window))
    smaller = min(volume(a), volume(b))
    apart = BRepExtrema_DistShapeShape(pa, pb)
    distance = apart.Value()
    if distance > DISJOINT and not apart.InnerSolution():
        if window is not None and distance > margin:
            distance = BRepExtrema_DistShapeShape(a, b).Value()
        return MeshCheck(0.0, 0.0, distance)
    common = BRepAlgoAPI_Common(pa, pb)
    common.SetRunParallel(False)
    common.Build()
    overlap = volume(common.Shape()) if common.IsDone() else float("nan")
    return MeshCheck(overlap, overlap / smaller, 0.0 if overlap > 0 else distance)


DISJOINT = 1e-6   # mm: boundaries this far apart do not touch


def _window(a: TopoDS_Shape, b: TopoDS_Shape) -> tuple[TopoDS_Shape | None, float]:
    """The box W of `check_mesh` (None when the boxes, grown by m, do not meet) and m:
    2 % of the larger box's diagonal, far above any backlash a check compares."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox

    boxes = []
    for shape in (a, b):
        box = Bnd_Box()
        BRepBndLib.Add_s(shape, box)
        lo, hi = box.CornerMin(), box.CornerMax()
        boxes.append((lo.X(), lo.Y(), lo.Z(), hi.X(), hi.Y(), hi.Z()))
    margin = 0.02 * max(math.dist(q[:3], q[3:]) for q in boxes)
    low = [max(boxes[0][i], boxes[1][i]) - margin for i in range(3)]
    high = [min(boxes[0][i + 3], boxes[1][i + 3]) + margin for i in range(3)]
    if any(h <= lo for lo, h in zip(low, high)):
        return None, margin
    return BRepPrimAPI_MakeBox(gp_Pnt(*low), gp_Pnt(*high)).Shape(), margin


def _inside(shape: TopoDS_Shape, window: TopoDS_Shape) -> TopoDS_Shape:
    """The part of `shape` in `window`; the whole shape if OCCT cannot cut it."""
    cut = BRepAlgoAPI_Common(shape, window)
    cut.SetRunParallel(False)
    cut.Build()
    return cut.Shape() if cut.IsDone() else shape
