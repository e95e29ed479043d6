"""Thin OCP helpers: B-spline edges, wires, faces, prisms and helicoidal sweeps; placing,
tilting and fusing solids.

Written on OCP directly (build123d's kernel) to keep the per-tooth cost to a couple of
edge constructions. A helicoidal sweep is built face by face (`helicoidal_solid`): the
sweep of a B-spline is exactly a B-spline surface once the turn is
(`gearlang.cad.profiles.bspline.swept_poles`), so OCCT's pipe shell, which approximated
every face and took >90 % of a helical gear's time, is not needed. `placed` and `tilted`
move a solid without copying its geometry (instances share it); `fused` joins solids
serially, so deterministically.
"""

from __future__ import annotations

import math

import numpy as np
from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse
from OCP.BRepBuilderAPI import (BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeFace,
                                BRepBuilderAPI_MakeWire, BRepBuilderAPI_Transform)
from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder, BRepPrimAPI_MakePrism
from OCP.BRep import BRep_Builder
from OCP.collections import Array1_double, Array1_gp_Pnt, Array1_gp_Pnt2d, Array1_int, Array2_gp_Pnt
from OCP.GC import GC_MakeArcOfCircle
from OCP.Geom import (Geom_BSplineCurve, Geom_BSplineSurface, Geom_Circle, Geom_CylindricalSurface,
                      Geom_Line, Geom_Plane)
from OCP.Geom2d import Geom2d_BSplineCurve, Geom2d_Line
from OCP.gp import gp_Ax1, gp_Ax2, gp_Ax3, gp_Circ, gp_Dir, gp_Dir2d, gp_Pnt, gp_Pnt2d, gp_Trsf, gp_Vec
from OCP.TopAbs import TopAbs_FORWARD, TopAbs_REVERSED
from OCP.TopoDS import (TopoDS, TopoDS_Edge, TopoDS_Face, TopoDS_Shape, TopoDS_Shell, TopoDS_Solid,
                        TopoDS_Vertex, TopoDS_Wire)

from gearlang.cad.profiles.bspline import BSpline, helix_fit, rotation, swept_poles


def bspline_curve(curve: BSpline, z: float = 0.0) -> Geom_BSplineCurve:
    """A Geom_BSplineCurve from a planar (x, y) or spatial B-spline."""
    n = len(curve.poles)
    poles = Array1_gp_Pnt(1, n)
    flat = curve.poles.shape[1] == 2
    for i, p in enumerate(curve.poles):
        poles.SetValue(i + 1, gp_Pnt(float(p[0]), float(p[1]), z if flat else float(p[2])))
    knots, mults = _knots(curve.knots)
    return Geom_BSplineCurve(poles, knots, mults, curve.degree)


def _knots(values: np.ndarray) -> tuple[Array1_double, Array1_int]:
    """OCCT's distinct knots and multiplicities from a full knot vector."""
    unique, counts = np.unique(values, return_counts=True)
    knots, mults = Array1_double(1, len(unique)), Array1_int(1, len(unique))
    for i, (v, c) in enumerate(zip(unique, counts)):
        knots.SetValue(i + 1, float(v))
        mults.SetValue(i + 1, int(c))
    return knots, mults


def bspline_edge(curve: BSpline, z: float = 0.0) -> TopoDS_Edge:
    return BRepBuilderAPI_MakeEdge(bspline_curve(curve, z)).Edge()


def arc_edge(radius: float, a0: float, a1: float, z: float = 0.0) -> TopoDS_Edge:
    """A counter-clockwise circular arc about the z axis from angle a0 to a1."""
    circle = gp_Circ(gp_Ax2(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), radius)
    p0 = gp_Pnt(radius * math.cos(a0), radius * math.sin(a0), z)
    p1 = gp_Pnt(radius * math.cos(a1), radius * math.sin(a1), z)
    arc = GC_MakeArcOfCircle(circle, p0, p1, True).Value()
    return BRepBuilderAPI_MakeEdge(arc).Edge()


def circle_wire(radius: float, z: float = 0.0, reverse: bool = False) -> TopoDS_Wire:
    circle = gp_Circ(gp_Ax2(gp_Pnt(0, 0, z), gp_Dir(0, 0, -1 if reverse else 1)), radius)
    return BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(circle).Edge()).Wire()


def wire_of(edges: list[TopoDS_Edge]) -> TopoDS_Wire:
    maker = BRepBuilderAPI_MakeWire()
    for edge in edges:
        maker.Add(edge)
    return maker.Wire()


def face_of(outer: TopoDS_Wire, holes: list[TopoDS_Wire] = (), z: float = 0.0) -> TopoDS_Face:  # type: ignore[assignment]
    """A planar face at height z (the plane given, not searched for: that search costs
    more than the rest of a spur gear). The outer wire runs counter-clockwise and holes
    clockwise, so the face is taken as given (no inside classification)."""
    from OCP.gp import gp_Pln
    maker = BRepBuilderAPI_MakeFace(gp_Pln(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), outer, False)
    for hole in holes:
        maker.Add(hole)
    return maker.Face()


def rotate_z(shape: TopoDS_Shape, angle: float, copy: bool = True) -> TopoDS_Shape:
    trsf = gp_Trsf()
    trsf.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), angle)
    return BRepBuilderAPI_Transform(shape, trsf, copy).Shape()


def prism(face: TopoDS_Shape, height: float, z0: float = 0.0, shear: float = 0.0) -> TopoDS_Shape:
    """Extrude along +z (optionally sheared along x, for helical racks)."""
    return BRepPrimAPI_MakePrism(face, gp_Vec(shear, 0, height)).Shape()


def faces_of(shape: TopoDS_Shape) -> list[TopoDS_Face]:
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    out = []
    explorer = TopExp_Explorer(shape, TopAbs_FACE)
    while explorer.More():
        out.append(TopoDS.Face(explorer.Current()))
        explorer.Next()
    return out


def is_plane_at(face: TopoDS_Face, z: float) -> bool:
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.GeomAbs import GeomAbs_Plane
    surface = BRepAdaptor_Surface(face)
    return surface.GetType() == GeomAbs_Plane and abs(surface.Plane().Location().Z() - z) < 1e-9


def as_face(shape: TopoDS_Shape) -> TopoDS_Face:
    return TopoDS.Face(shape)


def points_array(points: np.ndarray) -> list[gp_Pnt]:
    return [gp_Pnt(float(x), float(y), float(z)) for x, y, z in points]


# ---------------------------------------------------------------- helicoidal sweeps
_TOL = 1e-7                                     # edge and vertex tolerance (OCCT confusion)
_Z = gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1))  # the gear axis


def bspline_surface(curve: BSpline, turn: BSpline) -> Geom_BSplineSurface:
    """The helicoidal sweep of a planar B-spline `curve` by `turn` (`helix_fit`): the
    B-spline surface with poles Q_ij (`swept_poles`), u the curve's parameter, v = z."""
    poles = swept_poles(curve.poles, turn)
    array = Array2_gp_Pnt(1, poles.shape[0], 1, poles.shape[1])
    for i, row in enumerate(poles.tolist()):
        for j, (x, y, z) in enumerate(row):
            array.SetValue(i + 1, j + 1, gp_Pnt(x, y, z))
    (uk, um), (vk, vm) = _knots(curve.knots), _knots(turn.knots)
    return Geom_BSplineSurface(array, uk, vk, um, vm, curve.degree, turn.degree)


def _line2d(u: float, v: float, du: float, dv: float) -> Geom2d_Line:
    return Geom2d_Line(gp_Pnt2d(u, v), gp_Dir2d(du, dv))


def _segment2d(p0: tuple[float, float], p1: tuple[float, float], t0: float, t1: float) -> Geom2d_BSplineCurve:
    """The straight pcurve from p0 to p1 with parameter t0...t1 (a helix on a cylinder)."""
    poles, knots, mults = Array1_gp_Pnt2d(1, 2), Array1_double(1, 2), Array1_int(1, 2)
    for i, (p, t) in enumerate(((p0, t0), (p1, t1))):
        poles.SetValue(i + 1, gp_Pnt2d(*p))
        knots.SetValue(i + 1, t)
        mults.SetValue(i + 1, 2)
    return Geom2d_BSplineCurve(poles, knots, mults, 1)


class _Sweep:
    """Faces, edges and vertices of a helicoidal sweep, made with BRep_Builder so that
    neighbouring faces share their edges (no sewing): every lateral face is bounded by
    two section edges and two vertical (helix) edges, its pcurves straight lines."""

    def __init__(self, levels: list[tuple[float, float]], tolerance: float):
        self.b = BRep_Builder()
        self.levels = levels
        self.turns = [helix_fit(z0, z1, a0, a1, tolerance)
                      for (z0, a0), (z1, a1) in zip(levels[:-1], levels[1:])]
        self.faces: list[TopoDS_Face] = []

    def vertex(self, x: float, y: float, z: float) -> TopoDS_Vertex:
        v = TopoDS_Vertex()
        self.b.MakeVertex(v, gp_Pnt(x, y, z), _TOL)
        return v

    def edge(self, curve, v0: TopoDS_Vertex, v1: TopoDS_Vertex, t0: float, t1: float) -> TopoDS_Edge:
        e = TopoDS_Edge()
        self.b.MakeEdge(e, curve, _TOL)
        self.b.Add(e, v0.Oriented(TopAbs_FORWARD))
        self.b.Add(e, v1.Oriented(TopAbs_REVERSED))
        self.b.Range(e, t0, t1)
        return e

    def face(self, surface, sides: list[tuple[TopoDS_Edge, object, bool]], reverse: bool,
             seam: tuple[TopoDS_Edge, object, object] | None = None) -> None:
        """A face on `surface` bounded by (edge, pcurve, forward) sides, in order."""
        f = TopoDS_Face()
        self.b.MakeFace(f, surface, _TOL)
        wire = TopoDS_Wire()
        self.b.MakeWire(wire)
        for e, pcurve, forward in sides:
            if pcurve is not None:
                self.b.UpdateEdge(e, pcurve, f, _TOL)
            self.b.Add(wire, e if forward else e.Reversed())
        if seam is not None:
            self.b.UpdateEdge(seam[0], seam[1], seam[2], f, _TOL)
        wire.Closed(True)
        self.b.Add(f, wire)
        self.faces.append(TopoDS.Face(f.Reversed()) if reverse else f)

    def cap(self, level: int, loops: list[TopoDS_Wire]) -> None:
        """The planar end face at `level` (normal -z at the bottom, +z at the top)."""
        z = self.levels[level][0]
        f = TopoDS_Face()
        self.b.MakeFace(f, Geom_Plane(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), _TOL)
        for wire in loops:
            self.b.Add(f, wire)
        self.faces.append(TopoDS.Face(f.Reversed()) if level == 0 else f)

    def solid(self) -> TopoDS_Solid:
        shell, solid = TopoDS_Shell(), TopoDS_Solid()
        self.b.MakeShell(shell)
        for f in self.faces:
            self.b.Add(shell, f)
        shell.Closed(True)
        self.b.MakeSolid(solid)
        self.b.Add(solid, shell)
        return solid

    def wire(self, edges: list[TopoDS_Edge], reverse: bool) -> TopoDS_Wire:
        wire = TopoDS_Wire()
        self.b.MakeWire(wire)
        for e in edges:
            self.b.Add(wire, e)
        wire.Closed(True)
        return TopoDS.Wire(wire.Reversed()) if reverse else wire


def _start(segment) -> np.ndarray:
    if segment[0] == "spline":
        return segment[1].poles[0]
    _, r, a0, _ = segment
    return np.array([r * math.cos(a0), r * math.sin(a0)])


def _outline(sweep: _Sweep, pitch: list, count: int, hole: bool) -> list[list[TopoDS_Edge]]:
    """Lateral faces of the closed loop `pitch` repeated `count` times, the material on its
    left (on its right if `hole`: outside a ring's teeth). Returns the section edges at
    every level, oriented along the loop."""
    joints = [_start(seg) for seg in pitch]
    verts, sections = [], []
    for z, a in sweep.levels:
        verts.append([[sweep.vertex(q[0], q[1], z)
                       for q in (rotation(a + k * 2 * math.pi / count) @ p for p in joints)]
                      for k in range(count)])
        sections.append(_section(sweep, pitch, count, verts[-1], z, a))
    for layer in range(len(sweep.turns)):
        _layer(sweep, pitch, count, joints, verts[layer:layer + 2], sections[layer:layer + 2], layer, hole)
    return sections


def _section(sweep: _Sweep, pitch: list, count: int, verts: list, z: float, a: float) -> list[TopoDS_Edge]:
    """The edges of the outline turned by `a` at height z: one pitch of curves made here,
    the others turned copies (Geom Rotated); arcs of one radius share one circle."""
    step = 2 * math.pi / count
    circles: dict[float, Geom_Circle] = {}
    base = [bspline_curve(seg[1].transformed(rotation(a)), z) if seg[0] == "spline"
            else circles.setdefault(seg[1], Geom_Circle(_axes(z), seg[1])) for seg in pitch]
    edges = []
    for k in range(count):
        for j, seg in enumerate(pitch):
            v0, v1 = verts[k][j], _next(verts, k, j, len(pitch), count)
            if seg[0] == "spline":
                curve = base[j] if k == 0 else base[j].Rotated(_Z, k * step)
                edges.append(sweep.edge(curve, v0, v1, seg[1].knots[0], seg[1].knots[-1]))
            elif seg[2] <= seg[3]:
                edges.append(sweep.edge(base[j], v0, v1, seg[2] + a + k * step, seg[3] + a + k * step))
            else:   # clockwise: the circle's own sense is the other way round
                e = sweep.edge(base[j], v1, v0, seg[3] + a + k * step, seg[2] + a + k * step)
                edges.append(TopoDS.Edge(e.Reversed()))
    return edges


def _layer(sweep: _Sweep, pitch: list, count: int, joints: list, verts: list, sections: list,
           layer: int, hole: bool) -> None:
    """The faces between two levels: B-spline helicoids on spline pieces (one pitch made,
    the others turned copies), cylinders on arcs, bounded by the vertical helix edges
    through the joints and the two sections' edges."""
    step, n = 2 * math.pi / count, len(pitch)
    turn = sweep.turns[layer]
    (z0, a0), (z1, a1) = sweep.levels[layer], sweep.levels[layer + 1]
    helices = [bspline_curve(BSpline(turn.degree, turn.knots, swept_poles(np.array([p]), turn)[0]))
               for p in joints]
    verticals = [[sweep.edge(h if k == 0 else h.Rotated(_Z, k * step), verts[0][k][j], verts[1][k][j], z0, z1)
                  for j, h in enumerate(helices)] for k in range(count)]
    cylinders: dict[float, Geom_CylindricalSurface] = {}
    surfaces = [bspline_surface(seg[1], turn) if seg[0] == "spline"
                else cylinders.setdefault(seg[1], Geom_CylindricalSurface(_frame(), seg[1]))
                for seg in pitch]
    bottom, top = _line2d(0, z0, 1, 0), _line2d(0, z1, 1, 0)
    for k in range(count):
        for j, seg in enumerate(pitch):
            low, high = sections[0][k * n + j], sections[1][k * n + j]
            left = verticals[k][j]
            right = verticals[k][j + 1] if j + 1 < n else verticals[(k + 1) % count][0]
            if seg[0] == "spline":
                u0, u1 = seg[1].knots[0], seg[1].knots[-1]
                surface = surfaces[j] if k == 0 else surfaces[j].Rotated(_Z, k * step)
                sides = [(low, bottom, True), (right, _line2d(u1, 0, 0, 1), True),
                         (high, top, False), (left, _line2d(u0, 0, 0, 1), False)]
                sweep.face(surface, sides, hole)
                continue
            f0, f1 = seg[2] + k * step, seg[3] + k * step   # on the cylinder: (angle, z)
            pl = _segment2d((f0 + a0, z0), (f0 + a1, z1), z0, z1)
            pr = _segment2d((f1 + a0, z0), (f1 + a1, z1), z0, z1)
            if f0 <= f1:
                sides = [(low, bottom, True), (right, pr, True), (high, top, False), (left, pl, False)]
            else:   # the face's wire runs with the angle: against a clockwise loop
                sides = [(low, bottom, False), (left, pl, True), (high, top, True), (right, pr, False)]
            sweep.face(surfaces[j], sides, hole == (f0 <= f1))


def _circle(sweep: _Sweep, radius: float, hole: bool) -> list[TopoDS_Edge]:
    """A full cylinder of `radius` over every layer (a rim or a bore: turning leaves it
    unchanged), its seam at angle 0; returns its circle edge at every level."""
    verts = [sweep.vertex(radius, 0.0, z) for z, _ in sweep.levels]
    circles = [sweep.edge(Geom_Circle(_axes(z), radius), v, v, 0.0, 2 * math.pi)
               for (z, _), v in zip(sweep.levels, verts)]
    for layer in range(len(sweep.levels) - 1):
        z0, z1 = sweep.levels[layer][0], sweep.levels[layer + 1][0]
        line = Geom_Line(gp_Pnt(radius, 0, 0), gp_Dir(0, 0, 1))
        seam = sweep.edge(line, verts[layer], verts[layer + 1], z0, z1)
        sweep.face(Geom_CylindricalSurface(_frame(), radius),
                   [(circles[layer], _line2d(0, z0, 1, 0), True), (seam, None, True),
                    (circles[layer + 1], _line2d(0, z1, 1, 0), False), (seam, None, False)], hole,
                   seam=(seam, _line2d(2 * math.pi, 0, 0, 1), _line2d(0, 0, 0, 1)))
    return circles


def helicoidal_solid(pitch: list, count: int, levels: list[tuple[float, float]], hole: bool = False,
                     circles: list[tuple[float, bool]] = (), tolerance: float = 1e-10) -> TopoDS_Solid:  # type: ignore[assignment]
    """The solid swept by a closed transverse outline turning about +z, built face by face.

    The outline is `pitch` (the segments ("spline", BSpline) or ("arc", r, a0, a1) of one
    period, in order along the loop; an arc with a1 < a0 runs clockwise) repeated `count`
    times at 2 pi / count, the material on its left (on its right if `hole`: outside a
    ring's teeth); `circles` are full circles (radius, is_hole), a rim or a bore. At each level (z, a) the section is the outline turned by a; between
    levels it turns linearly with z (Eq. 1.9), within `tolerance` of the radius swept.
    Spline pieces sweep into B-spline helicoids (`bspline_surface`), arcs into cylinders."""
    sweep = _Sweep(levels, tolerance)
    teeth = _outline(sweep, pitch, count, hole)
    rings = [(_circle(sweep, r, inner), inner) for r, inner in circles]
    for level in (0, len(levels) - 1):
        # every loop runs with the material on its left: the cap's outer wire and holes alike
        loops = [sweep.wire(teeth[level], hole)] + [sweep.wire([c[level]], inner) for c, inner in rings]
        sweep.cap(level, loops)
    return sweep.solid()


def _axes(z: float) -> gp_Ax2:
    return gp_Ax2(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0))


def _frame() -> gp_Ax3:
    return gp_Ax3(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0))


def _next(verts: list, k: int, j: int, n: int, count: int) -> TopoDS_Vertex:
    return verts[k][j + 1] if j + 1 < n else verts[(k + 1) % count][0]


# ------------------------------------------------------------------ placing and joining solids

def placed(shape: TopoDS_Shape, x: float, y: float, z: float, angle: float) -> TopoDS_Shape:
    """Rotate about the local z axis, then move to (x, y, z) (shares the geometry)."""
    rotation = gp_Trsf()
    rotation.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), angle)
    move = gp_Trsf()
    move.SetTranslation(gp_Vec(x, y, z))
    from OCP.TopLoc import TopLoc_Location
    return shape.Moved(TopLoc_Location(move.Multiplied(rotation)))


def tilted(shape: TopoDS_Shape, x: float, y: float, apex: float, sigma: float,
           azimuth: float = 0.0) -> TopoDS_Shape:
    """Turn a placed bevel gear by -Sigma about the y axis through the common apex, then by
    `azimuth` about the axle (x, y) (a differential's pinion at its place on the case)."""
    from OCP.TopLoc import TopLoc_Location
    trsf = gp_Trsf()
    trsf.SetRotation(gp_Ax1(gp_Pnt(x, y, apex), gp_Dir(0, 1, 0)), -sigma)
    if azimuth:
        turn = gp_Trsf()
        turn.SetRotation(gp_Ax1(gp_Pnt(x, y, 0), gp_Dir(0, 0, 1)), azimuth)
        trsf = turn.Multiplied(trsf)
    return shape.Moved(TopLoc_Location(trsf))


def cylinder(radius: float, z0: float, height: float) -> TopoDS_Shape:
    return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, z0), gp_Dir(0, 0, 1)), radius, height).Shape()


def fused(shapes: list[TopoDS_Shape]) -> TopoDS_Shape:
    """The union of `shapes`, fused one at a time in order (serially: deterministic)."""
    result = shapes[0]
    for shape in shapes[1:]:
        fuse = BRepAlgoAPI_Fuse(result, shape)
        fuse.SetRunParallel(False)
        fuse.Build()
        result = fuse.Shape()
    return result
