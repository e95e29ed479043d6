"""The readable script of a cylindrical train: parameters, then plain build123d functions.

Written for trains whose gears are all external or internal spur gears, external helical
gears or spur racks, on bodies, carriers and shafts (every example but the noncircular and
strain wave ones); `supported`
says whether a layout is one. The parameter block holds every gear's tooth data and
the exact profile numbers gearlang derives (base radius, the involute's polar angle and
roll angles, the root fillet's points), and every body instance's axis, ratio, phases
and cylinders; gearlang.cad.codegen.script holds the functions that build from them.
"""

from __future__ import annotations

import math

from gearlang.cad.codegen.script import FUNCTIONS, HEADER
from gearlang.cad.layout.placement import Layout, Placement
from gearlang.cad.profiles.involute import half_profile
from gearlang.cad.solids.assembly import body_colours, carrier_size, hub_size, shaft_size
from gearlang.cad.solids.bevel_case import case_size
from gearlang.cad.solids.cylindrical import levels, rim_radius
from gearlang.cad.solids.rack import rack_phase
from gearlang.cad.spec import MM, GearSpec
from gearlang.model import BodyKind, GearKind

FLANK_POINTS = 40   # a cubic spline through 40 Chebyshev points keeps within 1e-7 mm of the involute


def supported(layout: Layout) -> bool:
    """True when every solid of `layout` is a spur gear (external or internal), an external
    helical gear (not herringbone), a spur rack alone on its body, a hub, a carrier plate with pins or a shaft."""
    if layout.cones or layout.noncircular or layout.waves:
        return False
    if any(s.herringbone for s in layout.specs.values()):
        return False
    if any(len(p.gears) > 1 and any(layout.train.gears[g].kind is GearKind.RACK for g in p.gears)
           for p in layout.bodies.values()):
        return False   # a rack shares no body: body_solid would turn it on a hub
    helical = [s for s in layout.specs.values() if s.helix]
    racks = [g for g in layout.specs if layout.train.gears[g].kind is GearKind.RACK]
    if helical and (racks or any(s.internal for s in helical)):
        return False   # helical rings and (sheared) helical racks are not written readably yet
    return not any(p.kind is BodyKind.CARRIER and case_size(layout, p) is not None
                   for p in layout.bodies.values())


def _number(value: float) -> str:
    """A float to 12 significant digits (120.0, not 119.99999999999999): 1e-10 mm at
    most on a 100 mm train, four orders under what the solids are held to."""
    return repr(float(f"{float(value):.12g}"))


def _wrapped(head: str, fields: list[str], indent: int = 8, width: int = 100) -> list[str]:
    """`head` then the fields, as many to a line as fit in `width` columns."""
    lines, line = [head], " " * indent
    for field in fields:
        if len(line) + len(field) + 2 > width and line.strip():
            lines.append(line.rstrip())
            line = " " * indent
        line += field + ", "
    lines.append(line.rstrip().rstrip(",") + "),")
    return lines


def _pair(point: object) -> str:
    x, y = point  # type: ignore[misc]
    return f"({_number(x)}, {_number(y)})"


def _gear_lines(name: str, spec: GearSpec) -> list[str]:
    """The GEARS entry of one gear: tooth data, then its profile (mm, rad)."""
    profile = half_profile(spec)
    pieces = {piece.kind: piece for piece in profile.pieces}
    flank, fillet = pieces["involute"], pieces["fillet"]
    roll = (float(flank.params[0]), float(flank.params[-1]))
    points = [_pair(p) for p in fillet.points]
    rows = [", ".join(points[i:i + 2]) for i in range(0, len(points), 2)]
    fields = [f"teeth={spec.teeth}", f"module={_number(spec.module)}",
              f"pressure_angle={_number(math.degrees(spec.pressure_angle))}",
              f"profile_shift={_number(spec.profile_shift)}",
              f"addendum={_number(spec.addendum)}", f"dedendum={_number(spec.dedendum)}",
              f"root_fillet={_number(spec.root_fillet)}", f"face_width={_number(spec.face_width)}",
              f"bore={_number(spec.bore)}", f"internal={spec.internal}",
              f"pitch_radius={_number(spec.pitch_radius)}", f"base_radius={_number(spec.base_radius)}",
              f"tip_radius={_number(profile.tip_radius)}", f"root_radius={_number(spec.root_radius)}"]
    if spec.internal:
        fields.append(f"rim_radius={_number(rim_radius(spec))}")
    fields += [f"flank_angle={_number(profile.flank_base_angle)}", f"sense={profile.flank_sense}",
               f"roll=({_number(roll[0])}, {_number(roll[1])})", f"flank_points={FLANK_POINTS}"]
    if spec.helix:
        turns = ", ".join(f"({_number(z)}, {_number(math.degrees(a))})" for z, a in levels(spec))
        fields.append(f"helix=({turns})")
    lines = _wrapped(f"    {name!r}: dict(", fields)
    lines[-1] = lines[-1].removesuffix("),") + ","
    lines.append("        fillet=[")
    lines += [f"            {row}," for row in rows]
    return lines + ["        ]),"]


def _rack_lines(name: str, spec: GearSpec, layout: Layout) -> list[str]:
    """The GEARS entry of a (spur) rack: the basic rack's tooth data and where its teeth
    start, phased against its mate (gearlang.cad.solids.rack.rack_phase)."""
    x0, count, _ = rack_phase(spec, layout, name)
    fields = [f"module={_number(spec.module)}", f"pressure_angle={_number(math.degrees(spec.pressure_angle))}",
              f"addendum={_number(spec.addendum)}", f"dedendum={_number(spec.dedendum)}",
              f"allowance={_number(spec.thickness_allowance)}", f"face_width={_number(spec.face_width)}",
              f"rack=({_number(x0)}, {count})"]
    return _wrapped(f"    {name!r}: dict(", fields)


def _cylinder(values: tuple[float, float, float]) -> str:
    return "(" + ", ".join(_number(v) for v in values) + ")"


def _body_lines(layout: Layout, p: Placement, colour: tuple[float, float, float] | None) -> list[str] | None:
    """The BODIES entry of one body instance, None when nothing is built or posed."""
    fields = [f"axis=({_number(p.x)}, {_number(p.y)})", f"ratio={_number(p.ratio)}"]
    if p.kind is BodyKind.RACK:   # a rack slides along x by ratio (m per rad of the input)
        fields[1] = f"slide={_number(p.ratio * MM * math.pi / 180)}"
    if colour is not None:
        fields.insert(0, "colour=(" + ", ".join(_number(c) for c in colour) + ")")
    if p.carrier is not None:
        fields.append(f"orbit=({p.carrier!r}, {_number(p.orbit_radius)}, {_number(math.degrees(p.orbit_angle))})")
    if p.gears:
        rack = {g for g in p.gears if layout.train.gears[g].kind is GearKind.RACK}   # phased in GEARS
        gears = ", ".join(f"{g!r}: ({_number(p.z[g])}, {_number(0.0 if g in rack else math.degrees(p.phase[g]))})"
                          for g in p.gears)
        fields.append(f"gears={{{gears}}}")
        if len(p.gears) > 1:
            fields.append(f"hub={_cylinder(hub_size(layout, p))}")
    elif p.kind is BodyKind.CARRIER and (size := carrier_size(layout, p)) is not None:
        pins = ", ".join(f"({_number(r)}, {_number(math.degrees(a))})" for r, a in zip(size.orbit, size.pin_angles))
        fields += [f"plate={_cylinder(size.plate)}", f"pin={_cylinder(size.pin)}", f"pins=[{pins}]"]
    elif p.kind is BodyKind.SHAFT:
        fields.append(f"shaft={_cylinder(shaft_size(layout, p))}")
    elif colour is not None:
        return None
    return _wrapped(f"    {p.name!r}: dict(", fields)


def parameters(layout: Layout, angle: float = 0.0) -> str:
    """The parameter block: every number the functions read; names only as string data."""
    train = layout.train
    lines = [f"TRAIN = {train.name!r}",
             f"ANGLE = {_number(math.degrees(angle))}   # input angle (deg): the input "
             f"{layout.input!r} turns by it, every other body by its ratio", "",
             "# Gears (spur). Tooth data: teeth z, module m (mm), pressure angle alpha (deg), profile",
             "# shift x, addendum h_a*, dedendum h_f* and root fillet rho_f* (in modules), face width",
             "# and bore (mm). Then the profile gearlang derives from them (mm, rad): reference radius",
             "# r = z m / 2, base radius r_b = r cos alpha, tip and root radii, an",
             "# internal gear's rim; the flank, the involute at radius r_b sqrt(1 + t^2) and polar",
             "# angle flank_angle + sense (t - atan t), from roll angle t = roll[0] (root end) to",
             "# roll[1] (tip end), drawn through flank_points points; fillet: the root fillet's",
             "# points from the root circle to the flank (the tooth space centred on +x).",
             "GEARS = {"]
    if any(spec.helix for spec in layout.specs.values()):
        lines[-1:-1] = [
            "# A helical gear's module and pressure angle are normal; its profile is the transverse",
            "# section (r = z m / (2 cos beta), alpha the transverse angle). helix: the (z mm, turn",
            "# deg) of its bottom and top sections, turn = z tan(beta) / r (Eq. 1.9): the flanks are",
            "# helicoids, lofted through the section turned every HELIX_STEP degrees."]
    if any(train.gears[g].kind is GearKind.RACK for g in layout.specs):
        lines[-1:-1] = [
            "# A rack: module, pressure angle, addendum and dedendum as above, allowance: the tooth",
            "# thickness allowance (mm); rack: (x0 mm, count), its count teeth centred at x0 + k p",
            "# (pitch p = pi m, k from -count // 2), phased against its mate; pitch line on y = 0."]
    for name in train.gears:
        if name in layout.specs:
            if train.gears[name].kind is GearKind.RACK:
                lines += _rack_lines(name, layout.specs[name], layout)
            else:
                lines += _gear_lines(name, layout.specs[name])
    lines += ["}", "", "# Meshes: operating centre distance a_w (mm), as laid out.", "MESHES = {"]
    lines += [f"    ({pair.a!r}, {pair.b!r}): {_number(pair.center_distance)},"
              for pair in layout.pairs]
    lines += ["}", "",
              "# Bodies, in build order: axis (x, y) mm at input angle 0; ratio: turn per turn of",
              "# the input; orbit: a planet's (carrier, radius mm, angle deg at input angle 0); gears:",
              "# {gear: (bottom face z mm, phase deg)}; hub, shaft, carrier plate and pin: cylinders",
              "# (radius, z0, height) mm on the axis; pins: (orbit radius mm, angle deg) of each pin.",
              "# A rack's body slides along x by slide mm per degree of the input instead of turning.",
              "# A body without a colour is not built (a carrier without planets): its planets ride on it.",
              "BODIES = {"]
    colours = body_colours(layout)
    orbited = {p.carrier for p in layout.bodies.values() if p.carrier is not None}
    for p in layout.bodies.values():
        body = _body_lines(layout, p, colours[p.name])
        if body is None and p.name in orbited:
            body = _body_lines(layout, p, None)
        lines += body or []
    return "\n".join(lines + ["}"]).replace("{\n}", "{}")


def readable_script(layout: Layout, angle: float = 0.0) -> str:
    """The whole script for `layout` posed at input angle `angle` (rad)."""
    return (HEADER.format(train=layout.train.name) + parameters(layout, angle)
            + "\n" + FUNCTIONS)


__all__ = ["parameters", "readable_script", "supported"]
