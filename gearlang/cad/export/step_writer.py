"""Our own STEP AP214 writer: the B-rep walked once and written as ISO 10303-21 text.

OCCT's STEPCAFControl writer costs about 3 us per entity (benchmarks/README.md "cad"),
more than the gear takes to build. Here each solid is walked once (TopExp maps of its
vertices, edges and faces) and every entity is a Python string; geometric entities are
shared by their text (a pole, a B-spline written once for the bottom edge and the
extrusion it sweeps). The file carries what `formats.write_step` always wrote: one named
product per distinct solid, placed by an ITEM_DEFINED_TRANSFORMATION, one colour per
body. Geometry outside what is written here (see `Unsupported`) raises before a byte is
written, and the caller falls back to OCCT's writer: never a wrong file.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

from OCP.BRep import BRep_Tool
from OCP.collections import IndexedMap_TopoDS_Shape_TopTools_ShapeMapHasher as ShapeMap
from OCP.Geom import (Geom_BSplineCurve, Geom_BSplineSurface, Geom_Circle, Geom_CylindricalSurface, Geom_Ellipse,
                      Geom_Line, Geom_Plane, Geom_SurfaceOfLinearExtrusion)
from OCP.TopAbs import (TopAbs_COMPOUND, TopAbs_EDGE, TopAbs_FACE, TopAbs_FORWARD, TopAbs_REVERSED,
                        TopAbs_SHELL, TopAbs_SOLID, TopAbs_VERTEX, TopAbs_WIRE)
from OCP.TopExp import TopExp, TopExp_Explorer
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS, TopoDS_Iterator, TopoDS_Shape


class Unsupported(Exception):
    """Geometry or topology this writer does not write (the caller uses OCCT's)."""


_STEP_REAL = "%#.12G"   # 12 significant digits, as OCCT writes; '#' keeps the point "10." needs


def _step_real(x: float) -> str:
    """A STEP REAL (ISO 10303-21, 6.3.3: a decimal point always, an upper-case E)."""
    s = _STEP_REAL % x
    if "N" in s:   # INF, NAN
        raise Unsupported(f"non-finite number {s}")
    return s


def _step_reals(values) -> str:
    values = tuple(values)
    s = ",".join([_STEP_REAL] * len(values)) % values
    if "N" in s:
        raise Unsupported(f"non-finite number in {s}")
    return "(" + s + ")"


_STEP_POINT = "CARTESIAN_POINT('',(" + ",".join([_STEP_REAL] * 3) + "))"


def _step_refs(ids: list[int]) -> str:
    return "#" + ",#".join(map(str, ids))


class _StepEntities:
    """The DATA section: numbered entity texts; geometry shared by identical text."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.shared: dict[str, int] = {}
        self.points: dict[tuple[float, float, float], int] = {}
        self.knot_texts: dict[tuple[tuple[int, ...], tuple[float, ...]], tuple[str, str]] = {}

    def add(self, text: str) -> int:
        self.lines.append(text)
        return len(self.lines)

    def geom(self, text: str) -> int:
        n = self.shared.get(text)
        if n is None:
            self.lines.append(text)
            n = self.shared[text] = len(self.lines)
        return n

    # -- geometry ------------------------------------------------------------------
    def point(self, xyz: tuple[float, float, float]) -> int:
        return self.pole_ids((xyz,))[0]

    def pole_ids(self, poles) -> list[int]:
        """The CARTESIAN_POINTs at `poles`, (x, y, z) tuples, each written once (shared
        by exact coordinates). The hot loop, kept flat; `finite` checks them all once."""
        points, lines = self.points, self.lines
        ids = []
        for xyz in poles:
            n = points.get(xyz)
            if n is None:
                lines.append(_STEP_POINT % xyz)
                n = points[xyz] = len(lines)
            ids.append(n)
        return ids

    def finite(self) -> None:
        """Refuse the file if a coordinate is INF or NAN (any of them makes the sum so)."""
        if not math.isfinite(sum(map(sum, self.points))):
            raise Unsupported("non-finite coordinate")

    def direction(self, xyz) -> int:
        return self.geom("DIRECTION(''," + _step_reals(xyz) + ")")

    def vector(self, xyz) -> int:
        return self.geom(f"VECTOR('',#{self.direction(xyz)},1.)")

    def axis(self, origin, z, x) -> int:
        return self.geom(f"AXIS2_PLACEMENT_3D('',#{self.point(origin)},#{self.direction(z)},"
                         f"#{self.direction(x)})")

    def ax3(self, ax3) -> tuple[int, bool]:
        """An Ax3 as AXIS2_PLACEMENT_3D, which is always right-handed: a left-handed one
        becomes z = X x Y (the same X), and True says so. A plane keeps its normal
        (Du x Dv = X x Y); a cylinder's normal, outward in STEP, was inward, so its
        face's sense flips (the point set is the same: P'(u, v) = P(-u, -v))."""
        x = ax3.XDirection()
        if ax3.Direct():
            return self.axis(ax3.Location().Coord(), ax3.Direction().Coord(), x.Coord()), False
        return self.axis(ax3.Location().Coord(), x.Crossed(ax3.YDirection()).Coord(), x.Coord()), True

    def knots(self, mults: tuple[int, ...], knots: tuple[float, ...]) -> tuple[str, str]:
        """'(m1,..)' and '(k1,..)', formatted once per distinct knot vector (a gear's
        rotated copies of a curve share theirs)."""
        key = (mults, knots)
        text = self.knot_texts.get(key)
        if text is None:
            text = self.knot_texts[key] = ("(" + ",".join(map(str, mults)) + ")", _step_reals(knots))
        return text

    def curve(self, c) -> int:
        if isinstance(c, Geom_BSplineCurve):
            if c.IsRational() or c.IsPeriodic():
                raise Unsupported("rational or periodic B-spline curve")
            poles, n = c.Poles(), c.NbKnots() + 1
            ids = _step_refs(self.pole_ids([poles.Value(i).Coord() for i in range(1, c.NbPoles() + 1)]))
            mults, knots = self.knots(tuple([c.Multiplicity(i) for i in range(1, n)]),
                                      tuple([c.Knot(i) for i in range(1, n)]))
            return self.geom(f"B_SPLINE_CURVE_WITH_KNOTS('',{c.Degree()},({ids}),.UNSPECIFIED.,.F.,.F.,"
                             f"{mults},{knots},.UNSPECIFIED.)")
        if isinstance(c, Geom_Line):
            pos = c.Position()
            point = self.point(pos.Location().Coord())
            return self.geom(f"LINE('',#{point},#{self.vector(pos.Direction().Coord())})")
        if isinstance(c, Geom_Circle):
            ax = c.Position()
            a = self.axis(ax.Location().Coord(), ax.Direction().Coord(), ax.XDirection().Coord())
            return self.geom(f"CIRCLE('',#{a},{_step_real(c.Radius())})")
        if isinstance(c, Geom_Ellipse):   # P(u) = O + a cos u X + b sin u Y, as STEP's
            ax = c.Position()
            a = self.axis(ax.Location().Coord(), ax.Direction().Coord(), ax.XDirection().Coord())
            return self.geom(f"ELLIPSE('',#{a},{_step_real(c.MajorRadius())},{_step_real(c.MinorRadius())})")
        raise Unsupported(f"curve {type(c).__name__}")

    def surface(self, s) -> tuple[int, bool]:
        """The surface entity and whether its normal is opposite to OCCT's (see ax3)."""
        if isinstance(s, Geom_Plane):
            return self.geom(f"PLANE('',#{self.ax3(s.Position())[0]})"), False
        if isinstance(s, Geom_CylindricalSurface):
            axis, flipped = self.ax3(s.Position())
            return self.geom(f"CYLINDRICAL_SURFACE('',#{axis},{_step_real(s.Radius())})"), flipped
        if isinstance(s, Geom_SurfaceOfLinearExtrusion):
            basis = self.curve(s.BasisCurve())
            return self.geom(f"SURFACE_OF_LINEAR_EXTRUSION('',#{basis},"
                             f"#{self.vector(s.Direction().Coord())})"), False
        if isinstance(s, Geom_BSplineSurface):
            if s.IsURational() or s.IsVRational() or s.IsUPeriodic() or s.IsVPeriodic():
                raise Unsupported("rational or periodic B-spline surface")
            poles, nu, nv = s.Poles(), s.NbUPoles(), s.NbVPoles()
            ids = self.pole_ids([poles.Value(i, j).Coord() for i in range(1, nu + 1) for j in range(1, nv + 1)])
            rows = ["(" + _step_refs(ids[k:k + nv]) + ")" for k in range(0, nu * nv, nv)]
            nu, nv = s.NbUKnots() + 1, s.NbVKnots() + 1
            um, uk = self.knots(tuple([s.UMultiplicity(i) for i in range(1, nu)]),
                                tuple([s.UKnot(i) for i in range(1, nu)]))
            vm, vk = self.knots(tuple([s.VMultiplicity(i) for i in range(1, nv)]),
                                tuple([s.VKnot(i) for i in range(1, nv)]))
            return self.geom(f"B_SPLINE_SURFACE_WITH_KNOTS('',{s.UDegree()},{s.VDegree()},({','.join(rows)}),"
                             f".UNSPECIFIED.,.F.,.F.,.F.,{um},{vm},{uk},{vk},.UNSPECIFIED.)"), False
        raise Unsupported(f"surface {type(s).__name__}")

    # -- topology --------------------------------------------------------------------
    def solid(self, solid: TopoDS_Shape) -> int:
        """MANIFOLD_SOLID_BREP of a solid with one closed shell, in the solid's frame."""
        shells = TopoDS_Iterator(solid)
        shell = shells.Value()
        shells.Next()
        if shell.ShapeType() != TopAbs_SHELL or shells.More():
            raise Unsupported("solid without exactly one shell (voids)")
        vertices, edges = ShapeMap(), ShapeMap()
        TopExp.MapShapes_s(solid, TopAbs_VERTEX, vertices)
        TopExp.MapShapes_s(solid, TopAbs_EDGE, edges)
        vertex_ids = [0] + [self.add(f"VERTEX_POINT('',#{self.point(BRep_Tool.Pnt_s(TopoDS.Vertex(vertices.FindKey(i))).Coord())})")
                            for i in range(1, vertices.Extent() + 1)]
        edge_ids, edge_ends = [0], [(0, 0)]
        for i in range(1, edges.Extent() + 1):
            edge = TopoDS.Edge(edges.FindKey(i).Oriented(TopAbs_FORWARD))
            curve = BRep_Tool.Curve_s(edge, 0.0, 0.0)
            if curve is None:   # a degenerated edge has none
                raise Unsupported("edge without a 3D curve")
            ends = (vertex_ids[vertices.FindIndex(TopExp.FirstVertex_s(edge))],
                    vertex_ids[vertices.FindIndex(TopExp.LastVertex_s(edge))])
            edge_ends.append(ends)
            edge_ids.append(self.add(f"EDGE_CURVE('',#{ends[0]},#{ends[1]},#{self.curve(curve)},.T.)"))
        faces = []
        explorer = TopExp_Explorer(shell, TopAbs_FACE)
        while explorer.More():
            face = TopoDS.Face(explorer.Current())
            explorer.Next()
            if face.Orientation() not in (TopAbs_FORWARD, TopAbs_REVERSED):
                raise Unsupported("internal or external face")
            # the loops of the face as built, which run about OCCT's surface normal; a
            # reversed face's normal is the opposite, so its bounds are used reversed
            # (FACE_BOUND .F., ISO 10303-42), as OCCT's writer does
            forward = TopoDS.Face(face.Oriented(TopAbs_FORWARD))
            bound = ".T." if face.Orientation() == TopAbs_FORWARD else ".F."
            bounds = []
            wires = TopoDS_Iterator(forward)
            while wires.More():
                wire = wires.Value()
                wires.Next()
                if wire.ShapeType() != TopAbs_WIRE:
                    raise Unsupported("face with a non-wire subshape")
                uses = []   # (start vertex, end vertex, edge index, forward)
                it = TopoDS_Iterator(wire)
                while it.More():
                    e = it.Value()
                    it.Next()
                    orientation, k = e.Orientation(), edges.FindIndex(e)
                    if orientation == TopAbs_FORWARD:
                        uses.append((*edge_ends[k], k, True))
                    elif orientation == TopAbs_REVERSED:
                        uses.append((*edge_ends[k][::-1], k, False))
                    else:
                        raise Unsupported("internal or external edge")
                oriented = [self.add(f"ORIENTED_EDGE('',*,*,#{edge_ids[k]},{'.T.' if forward else '.F.'})")
                            for _, _, k, forward in _chained(uses)]
                loop = self.add("EDGE_LOOP('',(" + ",".join(f"#{k}" for k in oriented) + "))")
                bounds.append(self.add(f"FACE_BOUND('',#{loop},{bound})"))
            surface, flipped = self.surface(BRep_Tool.Surface_s(forward))
            sense = ".T." if (face.Orientation() == TopAbs_FORWARD) != flipped else ".F."
            faces.append(self.add("ADVANCED_FACE('',(" + ",".join(f"#{b}" for b in bounds)
                                  + f"),#{surface},{sense})"))
        closed = self.add("CLOSED_SHELL('',(" + ",".join(f"#{f}" for f in faces) + "))")
        return self.add(f"MANIFOLD_SOLID_BREP('',#{closed})")


def _chained(uses: list[tuple]) -> list[tuple]:
    """The edge uses of a wire in loop order (ISO 10303-42 EDGE_LOOP: each ends where the
    next starts, the last where the first starts). OCCT keeps a wire's edges in any
    order (a prism's side face: bottom, top, then the two sides); BRepTools_WireExplorer
    would order them at an OCP call per edge, this at a dict lookup."""
    n = len(uses)
    if all(uses[i][1] == uses[(i + 1) % n][0] for i in range(n)):
        return uses
    starting: dict[int, list[tuple]] = {}
    for use in uses[1:]:
        starting.setdefault(use[0], []).append(use)
    loop = [uses[0]]
    while len(loop) < n:
        following = starting.get(loop[-1][1])
        if not following:
            raise Unsupported("a wire that is not one closed loop")
        loop.append(following.pop())
    if loop[-1][1] != loop[0][0]:
        raise Unsupported("a wire that is not one closed loop")
    return loop


def _part_solids(shape: TopoDS_Shape) -> list[TopoDS_Shape]:
    """The solids of a part (a solid, or a compound of solids only)."""
    if shape.ShapeType() == TopAbs_SOLID:
        return [shape]
    if shape.ShapeType() != TopAbs_COMPOUND:
        raise Unsupported(f"part of type {shape.ShapeType().name}")
    out, it = [], TopoDS_Iterator(shape)
    while it.More():
        out += _part_solids(it.Value())
        it.Next()
    if not out:
        raise Unsupported("empty compound")
    return out


def _step_string(s: str) -> str:
    """A STEP string: quotes doubled; non-ASCII refused (it would need \\X2\\ escapes)."""
    if not s.isascii() or "\\" in s:
        raise Unsupported(f"name {s!r} outside plain ASCII")
    return s.replace("'", "''")


_STEP_CONTEXT = ("( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{u})) "
            "GLOBAL_UNIT_ASSIGNED_CONTEXT((#{l},#{a},#{s})) "
            "REPRESENTATION_CONTEXT('Context #1','3D Context with UNIT and UNCERTAINTY') )")


def _step_style(out: _StepEntities, colour: tuple[float, float, float]) -> tuple[int, int, int]:
    """A surface and curve colour as OCCT writes it: the PRESENTATION_STYLE_ASSIGNMENT and
    its two styles (an instance's override reuses them)."""
    rgb = out.geom(f"COLOUR_RGB('',{','.join(_step_real(c) for c in colour)})")
    fill = out.add(f"FILL_AREA_STYLE_COLOUR('',#{rgb})")
    fill = out.add(f"FILL_AREA_STYLE('',(#{fill}))")
    fill = out.add(f"SURFACE_STYLE_FILL_AREA(#{fill})")
    side = out.add(f"SURFACE_SIDE_STYLE('',(#{fill}))")
    usage = out.add(f"SURFACE_STYLE_USAGE(.BOTH.,#{side})")
    font = out.add("DRAUGHTING_PRE_DEFINED_CURVE_FONT('continuous')")
    curve = out.add(f"CURVE_STYLE('',#{font},POSITIVE_LENGTH_MEASURE(0.1),#{rgb})")
    return out.add(f"PRESENTATION_STYLE_ASSIGNMENT((#{usage},#{curve}))"), usage, curve


def _placement(trsf) -> tuple[tuple, tuple, tuple]:
    """Origin, z and x axis of a rigid placement: the translation and the rotation's
    third and first columns (R e_z, R e_x)."""
    if abs(trsf.ScaleFactor() - 1.0) > 1e-12 or trsf.IsNegative():
        raise Unsupported("scaled or mirrored placement")
    m = trsf.HVectorialPart()
    return (trsf.TranslationPart().Coord(), (m.Value(1, 3), m.Value(2, 3), m.Value(3, 3)),
            (m.Value(1, 1), m.Value(2, 1), m.Value(3, 1)))


def step_text(parts, name: str) -> str:
    """The whole file for `parts` (objects with .name, .shape, .color) as assembly `name`.
    Parts that share a solid (TShape, as planets do) and a colour share one product,
    named after their body (planet[1..3]: `planet`) or, of several bodies, the first;
    each part is one placed instance of its product under the part's name."""
    out = _StepEntities()
    app = out.add("APPLICATION_CONTEXT('core data for automotive mechanical design processes')")
    out.add(f"APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#{app})")
    length = out.add("( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )")
    angle = out.add("( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )")
    solid_angle = out.add("( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )")
    uncertainty = out.add(f"UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#{length},"
                          "'distance_accuracy_value','confusion accuracy')")
    context = out.add(_STEP_CONTEXT.format(u=uncertainty, l=length, a=angle, s=solid_angle))
    origin = out.axis((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))

    def product(label: str) -> tuple[int, int]:
        label = _step_string(label)
        pc = out.add(f"PRODUCT_CONTEXT('',#{app},'mechanical')")
        prod = out.add(f"PRODUCT('{label}','{label}','',(#{pc}))")
        out.add(f"PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#{prod}))")
        pdf = out.add(f"PRODUCT_DEFINITION_FORMATION('','',#{prod})")
        pdc = out.add(f"PRODUCT_DEFINITION_CONTEXT('part definition',#{app},'design')")
        pd = out.add(f"PRODUCT_DEFINITION('design','',#{pdf},#{pdc})")
        return pd, out.add(f"PRODUCT_DEFINITION_SHAPE('','',#{pd})")

    root_pd, root_pds = product(name)
    root_rep = out.add("")   # the assembly's SHAPE_REPRESENTATION, filled in with its placements
    products: list[dict] = []   # one per distinct (solid, colour)
    placements = []
    users = [[q for q in parts if tuple(q.color) == tuple(p.color) and q.shape.IsPartner(p.shape)]
             for p in parts]
    for k, (part, sharing) in enumerate(zip(parts, users), 1):
        colour = tuple(part.color)
        found = next((p for p in products if p["colour"] == colour and p["shape"].IsPartner(part.shape)), None)
        if found is None:
            breps = [out.solid(s) for s in _part_solids(part.shape.Located(TopLoc_Location()))]
            bodies = {getattr(q, "body", q.name) for q in sharing}
            pd, pds = product(part.name if len(sharing) == 1 or len(bodies) > 1 else bodies.pop())
            rep = out.add("ADVANCED_BREP_SHAPE_REPRESENTATION('',(" + ",".join(
                f"#{b}" for b in [origin, *breps]) + f"),#{context})")
            out.add(f"SHAPE_DEFINITION_REPRESENTATION(#{pds},#{rep})")
            style, usage, curve = _step_style(out, colour)
            styled = [(b, out.add(f"STYLED_ITEM('color',(#{style}),#{b})")) for b in breps]
            found = dict(shape=part.shape, colour=colour, pd=pd, rep=rep, styled=styled,
                         styles=(usage, curve), items=[s for _, s in styled])
            products.append(found)
        place = out.axis(*_placement(part.shape.Location().Transformation()))
        placements.append(place)
        nauo = out.add(f"NEXT_ASSEMBLY_USAGE_OCCURRENCE('{k}','{_step_string(part.name)}','',"
                       f"#{root_pd},#{found['pd']},$)")
        pds = out.add(f"PRODUCT_DEFINITION_SHAPE('Placement','Placement of an item',#{nauo})")
        idt = out.add(f"ITEM_DEFINED_TRANSFORMATION('','',#{origin},#{place})")
        relation = out.add(f"( REPRESENTATION_RELATIONSHIP('','',#{found['rep']},#{root_rep}) "
                           f"REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#{idt}) "
                           "SHAPE_REPRESENTATION_RELATIONSHIP() )")
        out.add(f"CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#{relation},#{pds})")
        # the instance's own colour, as XCAF keeps it on the component: an override in the
        # context of the placement's representation
        here = out.add(f"SHAPE_REPRESENTATION('',(#{place}),#{context})")
        out.add(f"SHAPE_DEFINITION_REPRESENTATION(#{pds},#{here})")
        usage, curve = found["styles"]
        by_context = out.add(f"PRESENTATION_STYLE_BY_CONTEXT((#{usage},#{curve}),#{here})")
        found["items"] += [out.add(f"OVER_RIDING_STYLED_ITEM('overriding color',(#{by_context}),#{b},#{s})")
                           for b, s in found["styled"]]
    for p in products:
        out.add("MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION('',("
                + ",".join(f"#{i}" for i in p["items"]) + f"),#{context})")
    out.lines[root_rep - 1] = ("SHAPE_REPRESENTATION('',(" + ",".join(f"#{k}" for k in [origin, *placements])
                               + f"),#{context})")
    out.add(f"SHAPE_DEFINITION_REPRESENTATION(#{root_pds},#{root_rep})")
    out.finite()
    body = "".join(map("#%d=%s;\n".__mod__, enumerate(out.lines, 1)))
    stamp = time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(source_date_epoch()))
    label = _step_string(name)
    return ("ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('gearlang model'),'2;1');\n"
            f"FILE_NAME('{label}','{stamp}',(''),(''),'gearlang STEP writer','gearlang','');\n"
            "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n"
            + body + "ENDSEC;\nEND-ISO-10303-21;\n")


def write_own_step(parts, name: str, path: str | Path) -> None:
    """Write the file, or raise `Unsupported` having written nothing."""
    text = step_text(parts, name)
    Path(path).write_text(text, encoding="ascii")


def source_date_epoch() -> int | None:
    """SOURCE_DATE_EPOCH (reproducible-builds.org): the time stamp of every file written, so
    two builds of one spec are byte-identical; None (now) when unset. A value that is not
    a whole number of seconds raises ValueError (the command reports it as a usage error)."""
    value = os.environ.get("SOURCE_DATE_EPOCH")
    if value is None or value == "":
        return None
    if not value.strip().isdigit():
        raise ValueError(f"SOURCE_DATE_EPOCH must be a whole number of seconds since 1970, not {value!r}")
    return int(value)
