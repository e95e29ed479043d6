"""The build123d code of the readable script `gearlang codegen` writes, as text.

The functions read the parameter block `readable.parameters` writes above them (GEARS,
BODIES, ANGLE); they are plain build123d: the involute flank from its equation, the
root fillet through the points gearlang computed, one outline per gear extruded (spur),
lofted through sections turned along the helix (helical, herringbone, helical rings) or,
as a hole in a rim, extruded (internal), racks as a polygon extruded (sheared for a
helical mate), carriers, hubs and shafts as cylinders, every body placed with Pos and
Rot. The functions of the other kinds (bevel, differential case, strain wave,
noncircular, worm drives) are `gearlang.cad.codegen.kinds`'; `script_text` puts together what a train needs:
a line ending in a tag `#[kind]` is kept only when the train has that kind.
"""

from __future__ import annotations

import re

from gearlang.cad.codegen.kinds import KIND_FUNCTIONS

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

from build123d import (Axis, Color, Compound, Edge, Face, Plane, Pos, Rot, Shell, Solid, Wire,
                       export_step, export_stl)

# ------------------------------------------------------------------------ parameters
'''

PROFILE = '''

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


def tooth_space(gear: dict, half: list | None = None) -> list[Edge]:
    """One tooth space centred on the +x axis, counter-clockwise: flank, fillet, the root
    arc across the centre line, fillet, flank (the upper half mirrors the lower `half`,
    half_space's unless given)."""
    pieces = half or half_space(gear)
    lower = [Edge.make_spline(list(reversed(piece))) for piece in reversed(pieces)]
    upper = [Edge.make_spline([(x, -y) for x, y in piece]) for piece in pieces]
    x, y = pieces[0][0]
    root = math.degrees(math.atan2(-y, x))
    if root > 1e-9:   # the fillets meet the root circle short of the centre line
        lower.append(Edge.make_circle(math.hypot(x, y), start_angle=-root, end_angle=root))
    return lower + upper


def outline_edges(gear: dict, half: list | None = None) -> list[Edge]:
    """The whole transverse outline, in order round it: the tooth space turned round by
    the pitch angle 360/z, a tip land (an arc of the tip circle) between each space and
    the next. An external gear's tooth 0 is centred on +x, an internal gear's space 0."""
    space = tooth_space(gear, half)
    first, last = space[0] @ 0, space[-1] @ 1
    pitch = 360 / gear["teeth"]
    tip = Edge.make_circle(math.hypot(last.X, last.Y),
                           start_angle=math.degrees(math.atan2(last.Y, last.X)),
                           end_angle=math.degrees(math.atan2(first.Y, first.X)) + pitch)
    offset = 0 if gear["internal"] else pitch / 2
    return [edge.rotate(Axis.Z, offset + k * pitch)
            for k in range(gear["teeth"]) for edge in space + [tip]]


def outline(gear: dict, half: list | None = None) -> Wire:
    """The outline as one closed wire."""
    return Wire(outline_edges(gear, half))
'''

CYLINDRICAL = '''

# ------------------------------------------------------------------------ solids
def section(gear: dict) -> Face:  #[involute]
    """The transverse section: the outline (less a bore) or, for an internal gear, a  #[involute]
    rim with the outline as its hole."""  #[involute]
    if gear["internal"]:  #[involute]
        return Face(Wire([Edge.make_circle(gear["rim_radius"])]), [outline(gear)])  #[involute]
    if gear["bore"] > 0:  #[involute]
        return Face(outline(gear), [Wire([Edge.make_circle(gear["bore"] / 2)])])  #[involute]
    return Face(outline(gear))  #[involute]
  #[involute]
  #[involute]
def spur_gear(gear: dict) -> Solid:  #[involute]
    """A spur gear (external or internal): the section extruded up the face width."""  #[involute]
    return Solid.extrude(section(gear), (0, 0, gear["face_width"]))  #[involute]
  #[involute]
  #[involute]
HELIX_STEP = 3.0   # deg of turn between lofted sections: the loft keeps within 1e-8 of the helicoid  #[helical]
  #[helical]
  #[helical]
def helical_gear(gear: dict) -> Solid:  #[helical]
    """A helical gear: the outline lofted from its bottom section to its top one through  #[helical]
    copies turned along the helix (Eq. 1.9) every HELIX_STEP degrees at most (a  #[helical]
    herringbone: up to its mid plane and back), closed by its end faces (less the bore;  #[helical]
    a helical ring's: its rim less the outline) and sewn into one solid, no boolean."""  #[helical]
    wire, sides = outline(gear), []  #[helical]
    for (z0, a0), (z1, a1) in zip(gear["helix"], gear["helix"][1:]):  #[helical]
        n = max(2, math.ceil(abs(a1 - a0) / HELIX_STEP))  #[helical]
        sides += Shell.make_loft([Pos(0, 0, z0 + (z1 - z0) * i / n) * wire.rotate(Axis.Z, a0 + (a1 - a0) * i / n)  #[helical]
                                  for i in range(n + 1)]).faces()  #[helical]
    (z0, a0), (z1, a1) = gear["helix"][0], gear["helix"][-1]  #[helical]
    ends = [Pos(0, 0, z) * wire.rotate(Axis.Z, a) for z, a in ((z0, a0), (z1, a1))]  #[helical]
    if gear["internal"]:   # a ring: the rim outside, the teeth a hole in its end faces  #[helical]
        rim = Wire([Edge.make_circle(gear["rim_radius"])])  #[helical]
        sides += Shell.extrude(Pos(0, 0, z0) * rim, (0, 0, z1 - z0)).faces()  #[helical]
        caps = [Face(Pos(0, 0, z) * rim, [end]) for z, end in zip((z0, z1), ends)]  #[helical]
    elif gear["bore"] > 0:  #[helical]
        bore = Wire([Edge.make_circle(gear["bore"] / 2)])  #[helical]
        sides += Shell.extrude(Pos(0, 0, z0) * bore, (0, 0, z1 - z0)).faces()  #[helical]
        caps = [Face(end, [Pos(0, 0, z) * bore]) for z, end in zip((z0, z1), ends)]  #[helical]
    else:  #[helical]
        caps = [Face(end) for end in ends]  #[helical]
    return Solid(Shell(sides + caps))  #[helical]
  #[helical]
  #[helical]
def rack_bar(gear: dict) -> Solid:  #[rack]
    """A basic rack, pitch line on y = 0, teeth toward +y: trapezoidal teeth (flanks at the  #[rack]
    pressure angle) of pitch p = pi m on a bar 3 m deep below the root line, extruded; a  #[rack]
    helical rack's pitch and flanks are transverse (m_t = m / cos beta, tan alpha_t =  #[rack]
    tan alpha / cos beta) and its top face is shifted along x by `shear` (the helix unrolled)."""  #[rack]
    beta = math.radians(gear.get("helix", 0.0))  #[rack]
    m, alpha = gear["module"], math.atan(math.tan(math.radians(gear["pressure_angle"])) / math.cos(beta))  #[rack]
    x0, count = gear["rack"]  #[rack]
    p = math.pi * m / math.cos(beta)  #[rack]
    w = p / 4 - gear["allowance"] / 2   # half the tooth thickness on the pitch line  #[rack]
    ha, hf = gear["addendum"] * m, gear["dedendum"] * m  #[rack]
    xs = [x0 + (k - count // 2) * p for k in range(count)]  #[rack]
    corners = [(xs[0] - p / 2, -hf - 3 * m), (xs[-1] + p / 2, -hf - 3 * m), (xs[-1] + p / 2, -hf)]  #[rack]
    for xc in reversed(xs):  #[rack]
        corners += [(xc + w + hf * math.tan(alpha), -hf), (xc + w - ha * math.tan(alpha), ha),  #[rack]
                    (xc - w + ha * math.tan(alpha), ha), (xc - w - hf * math.tan(alpha), -hf)]  #[rack]
    corners.append((xs[0] - p / 2, -hf))  #[rack]
    return Solid.extrude(Face(Wire.make_polygon(corners)), (gear.get("shear", 0.0), 0, gear["face_width"]))  #[rack]
  #[rack]
  #[rack]
def cylinder(radius: float, z0: float, height: float) -> Solid:
    """A cylinder on the z axis from z0 up: a hub, shaft, carrier plate or pin."""
    return Pos(0, 0, z0) * Solid.make_cylinder(radius, height)
  #[carrier]
  #[carrier]
def carrier(body: dict) -> Solid:  #[carrier]
    """A planet carrier: a plate with one pin per planet fused on."""  #[carrier]
    plate, pin = cylinder(*body["plate"]), cylinder(*body["pin"])  #[carrier]
    for radius, angle in body["pins"]:  #[carrier]
        plate = plate.fuse(Rot(0, 0, angle) * Pos(radius, 0, 0) * pin)  #[carrier]
    return plate  #[carrier]
'''

TRAIN = '''

# ------------------------------------------------------------------------ the train
_GEAR_SOLIDS: dict[str, Solid] = {}   # built once per gear; planets share theirs


def make_gear(gear: dict) -> Solid:
    """The solid of one GEARS entry in its own frame: axis z, bottom face at z = 0 (a bevel
    gear's heel)."""
    if "rack" in gear:  #[rack]
        return rack_bar(gear)  #[rack]
    if "cone" in gear:  #[bevel]
        return bevel_gear(gear)  #[bevel]
    if "pitch_curve" in gear:  #[noncircular]
        return noncircular_gear(gear)  #[noncircular]
    if "throat" in gear:  #[worm]
        return worm_wheel(gear)  #[worm]
    if "helix" in gear:  #[helical]
        return helical_gear(gear)  #[helical]
    return spur_gear(gear)  #[involute]


def gear_solid(name: str) -> Solid:
    """The solid of gear `name`, built once (planets share theirs)."""
    if name not in _GEAR_SOLIDS:
        _GEAR_SOLIDS[name] = make_gear(GEARS[name])
    return _GEAR_SOLIDS[name]


def pose(name: str, angle: float) -> tuple[float, float, float]:
    """(x, y, turn in deg) of body `name` at input angle `angle` (deg): it turns by its
    ratio times the angle (a rack slides instead; a noncircular gear turns as its pitch
    curve says); a planet's axis rides round with its carrier."""
    body = BODIES[name]
    x, y = body["axis"]
    if "slide" in body:   # a rack, along x or its `along` direction (deg)  #[rack]
        along = math.radians(body.get("along", 0.0))  #[rack]
        travel = body["slide"] * angle  #[rack]
        return x + travel * math.cos(along), y + travel * math.sin(along), 0.0  #[rack]
    if "orbit" in body:
        carrier_name, radius, start = body["orbit"]
        centre = BODIES[carrier_name]
        orbit = math.radians(start + centre["ratio"] * angle)
        x = centre["axis"][0] + radius * math.cos(orbit)
        y = centre["axis"][1] + radius * math.sin(orbit)
    if "turns_with" in body:  #[noncircular]
        return x, y, noncircular_turn(GEARS[body["turns_with"]], angle)  #[noncircular]
    return x, y, body["ratio"] * angle


def body_solid(name: str, angle: float) -> Solid:
    """Body `name` placed at input angle `angle` (deg): its gears (on a hub when there
    are several; a bevel mate turned about the common apex, a worm on its crossed axis),
    else its carrier plate and pins (a differential case), else its shaft; a flexspline
    deformed where its wave generator stands, a wave generator's plug."""
    body = BODIES[name]
    x, y, turn = pose(name, angle)
    if "generator" in body:   # a flexspline, in the wave generator's frame  #[wave]
        (gear, (z, phase)), = body["gears"].items()  #[wave]
        psi = pose(body["generator"], angle)[2]  #[wave]
        return Pos(x, y, z) * Rot(0, 0, psi) * flexspline(GEARS[gear], phase + turn - psi)  #[wave]
    if "plug" in body:   # a wave generator  #[wave]
        gear, z = body["plug"]  #[wave]
        return Pos(x, y, z) * Rot(0, 0, turn) * wave_generator(GEARS[gear])  #[wave]
    gears = []
    for gear, (z, phase) in body.get("gears", {}).items():
        spin = phase + turn
        if "rack" in GEARS[gear]:   # a rack never turns: it slides, its bar as placed  #[rack]
            spin = body.get("bar_turn", 0.0)  #[rack]
        solid = Pos(x, y, z) * Rot(0, 0, spin) * gear_solid(gear)
        if "worm" in body:   # on its crossed axis beside its wheel  #[worm]
            solid = worm_placed(gear_solid(gear), body["worm"], spin)  #[worm]
        if "orient" in body and "cone" in GEARS[gear]:  #[bevel]
            apex, tilt, azimuth = body["orient"]  #[bevel]
            if "orbit" in body:   # a pinion rides round with its case  #[bevel]
                azimuth += BODIES[body["orbit"][0]]["ratio"] * angle  #[bevel]
            solid = about_apex(solid, x, y, apex, tilt, azimuth)  #[bevel]
        gears.append(solid)
    if "hub" in body:
        solid = Pos(x, y, 0) * cylinder(*body["hub"])
        for gear in gears:
            solid = solid.fuse(gear)
        return solid
    if gears:
        return gears[0]
    if "case" in body:  #[case]
        return Pos(x, y, 0) * Rot(0, 0, turn) * differential_case(body["case"])  #[case]
    if "plate" in body:  #[carrier]
        return Pos(x, y, 0) * Rot(0, 0, turn) * carrier(body)  #[carrier]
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

_TAG = re.compile(r"  #\[(\w+)\]$")
KINDS = ("involute", "helical", "rack", "carrier", "bevel", "case", "wave", "noncircular", "worm")


def _select(text: str, kinds: set[str]) -> str:
    """`text` with the lines tagged by a kind the train lacks dropped, the others untagged."""
    lines = []
    for line in text.split("\n"):
        tag = _TAG.search(line)
        if tag is None:
            lines.append(line)
        elif tag.group(1) in kinds:
            lines.append(line[:tag.start()].rstrip())
    return "\n".join(lines)


def script_text(train: str, parameters: str, kinds: set[str]) -> str:
    """The whole script: header, `parameters`, then the functions of the kinds in `kinds`
    (KINDS; "involute": the involute profile and spur gears)."""
    assert kinds <= set(KINDS), kinds
    profile = PROFILE if "involute" in kinds else ""
    extra = "".join(KIND_FUNCTIONS[kind] for kind in KINDS if kind in kinds and kind in KIND_FUNCTIONS)
    return (HEADER.format(train=train) + parameters + "\n"
            + _select(profile + CYLINDRICAL + extra + TRAIN, kinds))


__all__ = ["HEADER", "KINDS", "script_text"]
