"""The build123d code of the readable script `gearlang codegen` writes, as text.

The functions read the parameter block `readable.parameters` writes above them (GEARS,
BODIES, ANGLE); they are plain build123d: the involute flank from its equation, the
root fillet through the points gearlang computed, one outline per gear extruded (spur),
lofted through sections turned along the helix (helical) or, as a hole in a rim,
extruded (internal), racks as a polygon extruded, carriers,
hubs and shafts as cylinders, every body placed with Pos and Rot.
"""

from __future__ import annotations

HEADER = '''\
"""Train {train!r}: the solids `gearlang cad` builds, as a plain build123d script.

Written by `gearlang codegen`; it needs only build123d. Run it as
`python THIS_FILE [out.step|out.stl] [--at DEG]`, or import it and call build_parts(deg).
Millimetres and degrees. The parameters come first: each gear's tooth data and the
profile numbers derived from them, then each body's axis, ratio and phase. Then one
function per kind of solid. A tooth flank is the involute of the base circle, written
as its equation; the root fillet (the curve the cutting tool's rounded tip generates)
is the table of points gearlang computed for it.
"""

import math
import sys

from build123d import (Axis, Color, Compound, Edge, Face, Pos, Rot, Solid, Wire, export_step,
                       export_stl)

# ------------------------------------------------------------------------ parameters
'''

FUNCTIONS = '''

# ------------------------------------------------------------------------ tooth profile
def involute(gear: dict, t: float) -> tuple[float, float]:
    """The flank at roll angle t (rad): the involute of the base circle r_b, at radius
    r_b sqrt(1 + t^2) and polar angle flank_angle + sense (t - atan t)."""
    rb, sense = gear["base_radius"], gear["sense"]
    phi = gear["flank_angle"] + sense * t
    return (rb * (math.cos(phi) + sense * t * math.sin(phi)),
            rb * (math.sin(phi) - sense * t * math.cos(phi)))


def half_space(gear: dict) -> list[list[tuple[float, float]]]:
    """Half a tooth space, below the +x axis, from the space centre outward: the root
    fillet's points, then the flank's at Chebyshev nodes of its roll angles."""
    t0, t1 = gear["roll"]
    n = gear["flank_points"]
    flank = [involute(gear, t0 + (t1 - t0) * (1 - math.cos(math.pi * i / (n - 1))) / 2)
             for i in range(n)]
    return [gear["fillet"][:-1] + [flank[0]], flank]


def tooth_space(gear: dict) -> list[Edge]:
    """One tooth space centred on the +x axis, counter-clockwise: flank, fillet, the root
    arc across the centre line, fillet, flank (the upper half mirrors the lower)."""
    pieces = half_space(gear)
    lower = [Edge.make_spline(list(reversed(piece))) for piece in reversed(pieces)]
    upper = [Edge.make_spline([(x, -y) for x, y in piece]) for piece in pieces]
    x, y = gear["fillet"][0]
    root = math.degrees(math.atan2(-y, x))
    if root > 1e-9:   # the fillets meet the root circle short of the centre line
        lower.append(Edge.make_circle(math.hypot(x, y), start_angle=-root, end_angle=root))
    return lower + upper


def outline(gear: dict) -> Wire:
    """The whole transverse outline: the tooth space turned round by the pitch angle
    360/z, a tip land (an arc of the tip circle) between each space and the next. An
    external gear's tooth 0 is centred on +x, an internal gear's space 0."""
    space = tooth_space(gear)
    first, last = space[0] @ 0, space[-1] @ 1
    pitch = 360 / gear["teeth"]
    tip = Edge.make_circle(math.hypot(last.X, last.Y),
                           start_angle=math.degrees(math.atan2(last.Y, last.X)),
                           end_angle=math.degrees(math.atan2(first.Y, first.X)) + pitch)
    offset = 0 if gear["internal"] else pitch / 2
    return Wire([edge.rotate(Axis.Z, offset + k * pitch)
                 for k in range(gear["teeth"]) for edge in space + [tip]])


# ------------------------------------------------------------------------ solids
def section(gear: dict) -> Face:
    """The transverse section: the outline (less a bore) or, for an internal gear, a
    rim with the outline as its hole."""
    if gear["internal"]:
        return Face(Wire([Edge.make_circle(gear["rim_radius"])]), [outline(gear)])
    if gear["bore"] > 0:
        return Face(outline(gear), [Wire([Edge.make_circle(gear["bore"] / 2)])])
    return Face(outline(gear))


def spur_gear(gear: dict) -> Solid:
    """A spur gear (external or internal): the section extruded up the face width."""
    return Solid.extrude(section(gear), (0, 0, gear["face_width"]))


HELIX_STEP = 3.0   # deg of turn between lofted sections: the loft keeps within 1e-8 of the helicoid


def helical_gear(gear: dict) -> Solid:
    """A helical gear: the outline lofted from its bottom section to its top one through
    copies turned along the helix (Eq. 1.9) every HELIX_STEP degrees at most, less the bore."""
    wire = outline(gear)
    (z0, a0), (z1, a1) = gear["helix"]
    n = max(2, math.ceil(abs(a1 - a0) / HELIX_STEP))
    solid = Solid.make_loft([Pos(0, 0, z0 + (z1 - z0) * i / n) * wire.rotate(Axis.Z, a0 + (a1 - a0) * i / n)
                             for i in range(n + 1)])
    if gear["bore"] > 0:
        solid = solid - cylinder(gear["bore"] / 2, z0, z1 - z0)
    return solid


def rack_bar(gear: dict) -> Solid:
    """A basic rack, pitch line on y = 0, teeth toward +y: trapezoidal teeth (flanks at the
    pressure angle) of pitch p = pi m on a bar 3 m deep below the root line, extruded."""
    m, alpha = gear["module"], math.radians(gear["pressure_angle"])
    x0, count = gear["rack"]
    p = math.pi * m
    w = p / 4 - gear["allowance"] / 2   # half the tooth thickness on the pitch line
    ha, hf = gear["addendum"] * m, gear["dedendum"] * m
    xs = [x0 + (k - count // 2) * p for k in range(count)]
    corners = [(xs[0] - p / 2, -hf - 3 * m), (xs[-1] + p / 2, -hf - 3 * m), (xs[-1] + p / 2, -hf)]
    for xc in reversed(xs):
        corners += [(xc + w + hf * math.tan(alpha), -hf), (xc + w - ha * math.tan(alpha), ha),
                    (xc - w + ha * math.tan(alpha), ha), (xc - w - hf * math.tan(alpha), -hf)]
    corners.append((xs[0] - p / 2, -hf))
    return Solid.extrude(Face(Wire.make_polygon(corners)), (0, 0, gear["face_width"]))


def cylinder(radius: float, z0: float, height: float) -> Solid:
    """A cylinder on the z axis from z0 up: a hub, shaft, carrier plate or pin."""
    return Pos(0, 0, z0) * Solid.make_cylinder(radius, height)


def carrier(body: dict) -> Solid:
    """A planet carrier: a plate with one pin per planet fused on."""
    plate, pin = cylinder(*body["plate"]), cylinder(*body["pin"])
    for radius, angle in body["pins"]:
        plate = plate.fuse(Rot(0, 0, angle) * Pos(radius, 0, 0) * pin)
    return plate


# ------------------------------------------------------------------------ the train
_GEAR_SOLIDS: dict[str, Solid] = {}   # built once per gear; planets share theirs


def gear_solid(name: str) -> Solid:
    """The solid of gear `name` in its own frame: axis z, bottom face at z = 0."""
    if name not in _GEAR_SOLIDS:
        gear = GEARS[name]
        kind = rack_bar if "rack" in gear else helical_gear if "helix" in gear else spur_gear
        _GEAR_SOLIDS[name] = kind(gear)
    return _GEAR_SOLIDS[name]


def pose(name: str, angle: float) -> tuple[float, float, float]:
    """(x, y, turn in deg) of body `name` at input angle `angle` (deg): it turns by its
    ratio times the angle (a rack slides instead); a planet's axis rides round with its carrier."""
    body = BODIES[name]
    x, y = body["axis"]
    if "slide" in body:   # a rack
        return x + body["slide"] * angle, y, 0.0
    if "orbit" in body:
        carrier_name, radius, start = body["orbit"]
        centre = BODIES[carrier_name]
        orbit = math.radians(start + centre["ratio"] * angle)
        x = centre["axis"][0] + radius * math.cos(orbit)
        y = centre["axis"][1] + radius * math.sin(orbit)
    return x, y, body["ratio"] * angle


def body_solid(name: str, angle: float) -> Solid:
    """Body `name` placed at input angle `angle` (deg): its gears (on a hub when there
    are several), else its carrier plate and pins, else its shaft."""
    body = BODIES[name]
    x, y, turn = pose(name, angle)
    gears = [Pos(x, y, z) * Rot(0, 0, phase + turn) * gear_solid(gear)
             for gear, (z, phase) in body.get("gears", {}).items()]
    if "hub" in body:
        solid = Pos(x, y, 0) * cylinder(*body["hub"])
        for gear in gears:
            solid = solid.fuse(gear)
        return solid
    if gears:
        return gears[0]
    if "plate" in body:
        return Pos(x, y, 0) * Rot(0, 0, turn) * carrier(body)
    return Pos(x, y, 0) * cylinder(*body["shaft"])


def build_parts(angle: float = ANGLE) -> list[Solid]:
    """Every body as a solid (its label the body's name, its colour set) at input angle
    `angle` (deg), as `gearlang cad --at` poses them."""
    parts = []
    for name, body in BODIES.items():
        if "colour" in body:
            solid = body_solid(name, angle)
            solid.label, solid.color = name, Color(*body["colour"])
            parts.append(solid)
    return parts


def main(argv: list[str]) -> int:
    """Build at ANGLE (or --at DEG), print each body's volume, export if asked."""
    import argparse
    parser = argparse.ArgumentParser(description=f"Rebuild the solids of train {TRAIN!r}.")
    parser.add_argument("output", nargs="?", help="out.step or out.stl")
    parser.add_argument("--at", type=float, default=ANGLE, help="input angle in degrees")
    args = parser.parse_args(argv)
    if args.output and not args.output.lower().endswith((".step", ".stp", ".stl")):
        parser.error(f"{args.output}: use .step or .stl")
    parts = build_parts(args.at)
    for part in parts:
        print(f"{part.label}: volume {part.volume:.6f} mm^3")
    if args.output:
        assembly = Compound(children=parts, label=TRAIN)
        if args.output.lower().endswith(".stl"):
            export_stl(assembly, args.output)
        else:
            export_step(assembly, args.output)
        print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
'''
