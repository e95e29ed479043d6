"""The readable script of a train: parameters, then plain build123d functions.

Written for every train `gearlang cad` builds. The parameter block holds every gear's
tooth data and the exact profile numbers gearlang derives (base radius, the involute's
polar angle and roll angles, the root fillet's points; a bevel gear's cone, a
flexspline's wave, a noncircular gear's pitch curve and outline, a worm wheel's throat),
and every body instance's axis, ratio, phases and cylinders (a worm's crossed frame);
gearlang.cad.codegen.script (and kinds, noncircular, worm) hold the functions that build
from them.
"""

from __future__ import annotations

import math

import numpy as np

from gearlang.cad.codegen.noncircular import noncircular_comment, noncircular_entry, turns_with
from gearlang.cad.codegen.script import script_text
from gearlang.cad.codegen.worm import (is_worm_gear, raised_wheel, wheel_fields, wheel_pair, worm_body_fields,
                                       worm_comment, worm_helix)
from gearlang.cad.layout.phases import rack_phase
from gearlang.cad.layout.placement import Layout, Placement
from gearlang.cad.profiles.involute import half_profile
from gearlang.cad.profiles.wave import Wave
from gearlang.cad.solids.assembly import body_colours, carrier_size, gear_height, hub_size, shaft_size
from gearlang.cad.solids.bevel_case import case_size
from gearlang.cad.solids.flexspline import SHAFT
from gearlang.cad.solids.cylindrical import levels, rim_radius
from gearlang.cad.spec import MM, GearSpec
from gearlang.model import BodyKind, GearKind

FLANK_POINTS = 40   # a cubic spline through 40 Chebyshev points keeps within 1e-7 mm of the involute


def kinds(layout: Layout) -> set[str]:
    """The kinds of solid `layout` holds (gearlang.cad.codegen.script.KINDS): which
    functions its script needs."""
    train, out = layout.train, set()
    for name, spec in layout.specs.items():
        if train.gears[name].kind is GearKind.RACK:
            out.add("rack")
        elif name in layout.cones:
            out |= {"bevel", "involute"}
        elif name in layout.noncircular:
            out.add("noncircular")
        else:
            out.add("involute")
            if spec.helix:
                out.add("helical")
            if is_worm_gear(layout, name):
                out.add("worm")
    if layout.waves:
        out.add("wave")
    for p in layout.bodies.values():
        if p.kind is BodyKind.CARRIER and case_size(layout, p) is not None:
            out.add("case")
        elif p.kind is BodyKind.CARRIER and carrier_size(layout, p) is not None:
            out.add("carrier")
    return out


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


def _nested(key: str, fields: list[str]) -> list[str]:
    """`key=dict(fields),` inside an entry, wrapped one level deeper."""
    return _wrapped(f"        {key}=dict(", fields, indent=12)


def _pair(point: np.ndarray) -> str:
    """One (x, y) row of a piece's points."""
    x, y = point
    return f"({_number(x)}, {_number(y)})"


def _gear_lines(name: str, spec: GearSpec, layout: Layout) -> list[str]:
    """The GEARS entry of one gear: tooth data, then its profile (mm, rad); a bevel
    gear's is its virtual spur gear's (z / cos delta teeth), a flexspline's carries its
    wave, a worm wheel's is its raised one's and carries its throat."""
    if wheel_pair(layout, name) is not None:
        spec = raised_wheel(layout, name)
    delta = layout.cones.get(name)
    virtual = spec if delta is None else spec.with_(teeth=spec.teeth / math.cos(delta))
    profile = half_profile(virtual)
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
              f"pitch_radius={_number(spec.pitch_radius)}", f"base_radius={_number(virtual.base_radius)}",
              f"tip_radius={_number(profile.tip_radius)}", f"root_radius={_number(virtual.root_radius)}"]
    if delta is not None:
        fields.insert(-4, f"cone={_number(math.degrees(delta))}")
    if spec.internal:
        fields.append(f"rim_radius={_number(rim_radius(spec))}")
    fields += [f"flank_angle={_number(profile.flank_base_angle)}", f"sense={profile.flank_sense}",
               f"roll=({_number(roll[0])}, {_number(roll[1])})", f"flank_points={FLANK_POINTS}"]
    if spec.helix:
        helix = worm_helix(spec) if name in layout.worms else levels(spec)
        turns = [f"({_number(z)}, {_number(math.degrees(a))})" for z, a in helix]
        if name in layout.worms:   # a level a quarter turn: wrapped as fields
            fields += [f"helix=({turns[0]}"] + turns[1:-1] + [f"{turns[-1]})"]
        else:
            fields.append(f"helix=({', '.join(turns)})")
    if wheel_pair(layout, name) is not None:
        fields += wheel_fields(layout, name)
    lines = _wrapped(f"    {name!r}: dict(", fields)
    lines[-1] = lines[-1].removesuffix("),") + ","
    if name in layout.waves:
        lines += _nested("wave", _wave_fields(layout.waves[name].wave))
    lines.append("        fillet=[")
    lines += [f"            {row}," for row in rows]
    return lines + ["        ]),"]


WAVE_SERIES = 256   # samples of t(theta) - theta over its period for the sine series


def _wave_fields(wave: Wave) -> list[str]:
    """A flexspline's wave: its round bore, the plug's semi-axes, its shaft bore and the
    sine series of t(theta) - theta (profiles.wave's Newton tables, sampled)."""
    theta = np.pi * np.arange(WAVE_SERIES) / WAVE_SERIES
    values = wave.parameter(theta) - theta
    sines = -2 * np.fft.rfft(values).imag / WAVE_SERIES
    count = 1 + max((k for k in range(1, len(sines)) if abs(sines[k]) > 1e-15), default=1)
    series = sines[1:count]
    between = theta + np.pi / (2 * WAVE_SERIES)   # off the samples: the series holds there too
    error = np.sin(2 * np.outer(between, np.arange(1, count))) @ series - (wave.parameter(between) - between)
    assert np.abs(error).max() < 1e-12, np.abs(error).max()
    a, b = wave.axes
    terms = [_number(c) for c in series]
    terms[0], terms[-1] = "series=(" + terms[0], terms[-1] + ",)"
    return [f"bore={_number(wave.bore)}", f"axes=({_number(a)}, {_number(b)})", f"shaft={_number(SHAFT * b)}"] + terms


def _rack_lines(name: str, spec: GearSpec, layout: Layout) -> list[str]:
    """The GEARS entry of a rack: the basic rack's tooth data and where its teeth
    start, phased against its mate (gearlang.cad.layout.phases.rack_phase)."""
    x0, count, shear = rack_phase(spec, layout, name)
    fields = [f"module={_number(spec.module)}", f"pressure_angle={_number(math.degrees(spec.pressure_angle))}",
              f"addendum={_number(spec.addendum)}", f"dedendum={_number(spec.dedendum)}",
              f"allowance={_number(spec.thickness_allowance)}", f"face_width={_number(spec.face_width)}",
              f"rack=({_number(x0)}, {count})"]
    if spec.helix:
        fields.insert(2, f"helix={_number(math.degrees(spec.helix))}")
    if shear:
        fields.append(f"shear={_number(shear)}")
    return _wrapped(f"    {name!r}: dict(", fields)


def _cylinder(values: tuple[float, float, float]) -> str:
    return "(" + ", ".join(_number(v) for v in values) + ")"


def _body_lines(layout: Layout, p: Placement, colour: tuple[float, float, float] | None) -> list[str] | None:
    """The BODIES entry of one body instance, None when nothing is built or posed."""
    fields = [f"axis=({_number(p.x)}, {_number(p.y)})", f"ratio={_number(p.ratio)}"]
    if p.kind is BodyKind.RACK:   # a rack slides by ratio (m per rad of the input) along its slide
        fields[1] = f"slide={_number(p.ratio * MM * math.pi / 180)}"
        if p.slide or p.rack_turn:   # a rack above its pinion: slide direction, bar turn (deg)
            fields.append(f"along={_number(math.degrees(p.slide))}")
            fields.append(f"bar_turn={_number(math.degrees(p.rack_turn))}")
    if colour is not None:
        fields.insert(0, "colour=(" + ", ".join(_number(c) for c in colour) + ")")
    if p.carrier is not None:
        fields.append(f"orbit=({p.carrier!r}, {_number(p.orbit_radius)}, {_number(math.degrees(p.orbit_angle))})")
    fields += [f"turns_with={gear!r}" for gear in turns_with(layout, p)]
    fields += worm_body_fields(layout, p)
    wave = _wave_body(layout, p)
    if wave is not None:
        return _wrapped(f"    {p.name!r}: dict(", fields + wave)
    if p.gears:
        rack = {g for g in p.gears if layout.train.gears[g].kind is GearKind.RACK}   # phased in GEARS
        gears = ", ".join(f"{g!r}: ({_number(gear_height(layout, p, g))}, "
                          f"{_number(0.0 if g in rack else math.degrees(p.phase[g]))})" for g in p.gears)
        fields.append(f"gears={{{gears}}}")
        if p.orient is not None:
            o = p.orient
            fields.append(f"orient=({_number(o.apex)}, {_number(math.degrees(o.tilt))}, "
                          f"{_number(math.degrees(o.azimuth))})")
        if len(p.gears) > 1:
            fields.append(f"hub={_cylinder(hub_size(layout, p))}")
    elif p.kind is BodyKind.CARRIER and (case := case_size(layout, p)) is not None:
        azimuths = ", ".join(_number(math.degrees(a)) for a in case.azimuths)
        lines = _wrapped(f"    {p.name!r}: dict(", fields)
        lines[-1] = lines[-1].removesuffix("),") + ","
        return lines + _nested("case", [
            f"apex={_number(case.apex)}", f"hub=({_number(case.hub_radius)}, {_number(case.hub_half)})",
            f"pin={_number(case.pin)}", f"toe={_number(case.toe)}", f"heel={_number(case.heel)}",
            f"tip={_number(case.tip)}", f"ring_gap={_number(case.ring_gap)}",
            f"ring_width={_number(case.ring_width)}", f"clearance={_number(case.clearance)}",
            f"tilt={_number(math.degrees(case.tilt))}", f"azimuths=({azimuths},)"]) + ["        ),"]
    elif p.kind is BodyKind.CARRIER and (size := carrier_size(layout, p)) is not None:
        pins = ", ".join(f"({_number(r)}, {_number(math.degrees(a))})" for r, a in zip(size.orbit, size.pin_angles))
        fields += [f"plate={_cylinder(size.plate)}", f"pin={_cylinder(size.pin)}", f"pins=[{pins}]"]
    elif p.kind is BodyKind.SHAFT:
        fields.append(f"shaft={_cylinder(shaft_size(layout, p))}")
    elif colour is not None:
        return None
    return _wrapped(f"    {p.name!r}: dict(", fields)


def _wave_body(layout: Layout, p: Placement) -> list[str] | None:
    """A flexspline's gears and wave generator, or a wave generator's plug (its flexspline
    and face height), as gearlang.cad.solids.assembly's wave_body builds them; None for
    any other body."""
    for strain in layout.waves.values():
        flex = next(q for q in layout.bodies.values() if strain.flex in q.gears)
        if p is flex and len(p.gears) == 1:
            g = strain.flex
            return [f"gears={{{g!r}: ({_number(p.z[g])}, {_number(math.degrees(p.phase[g]))})}}",
                    f"generator={strain.generator!r}"]
        if p.name == strain.generator and len(p.gears) <= 1:
            return [f"plug=({strain.flex!r}, {_number(flex.z[strain.flex])})"]
    return None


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
            "# (pitch p = pi m, k from -count // 2), phased against its mate; pitch line on y = 0;",
            "# a helical rack's helix beta (deg) and shear: its top face's shift along x (mm)."]
    if layout.cones:
        lines[-1:-1] = [
            "# A straight bevel gear: cone, its pitch cone angle delta (deg); r its heel's reference",
            "# radius; the profile numbers are its virtual spur gear's (z / cos delta teeth, Tredgold)."]
    if layout.waves:
        lines[-1:-1] = [
            "# A flexspline's wave (mm): its round bore r_bore, the plug's semi-axes (a, b) (the",
            "# ellipse of perimeter 2 pi r_bore, a = r_bore + w0), the plug's shaft bore radius, and",
            "# series: c_k of t(theta) = theta + sum c_k sin(2 k theta), the ellipse parameter under",
            "# material angle theta (the neutral line keeps its length; seed 1.17.4)."]
    lines[-1:-1] = noncircular_comment(layout) + worm_comment(layout)
    for name in train.gears:
        if name in layout.specs:
            if train.gears[name].kind is GearKind.RACK:
                lines += _rack_lines(name, layout.specs[name], layout)
            elif name in layout.noncircular:
                lines += noncircular_entry(layout, name)
            else:
                lines += _gear_lines(name, layout.specs[name], layout)
    lines += ["}", "", "# Meshes: operating centre distance a_w (mm), as laid out.", "MESHES = {"]
    lines += [f"    ({pair.a!r}, {pair.b!r}): {_number(pair.center_distance)},"
              for pair in layout.pairs]
    lines += ["}", "",
              "# Bodies, in build order: axis (x, y) mm at input angle 0; ratio: turn per turn of",
              "# the input; orbit: a planet's (carrier, radius mm, angle deg at input angle 0); gears:",
              "# {gear: (bottom face z mm, phase deg)}; hub, shaft, carrier plate and pin: cylinders",
              "# (radius, z0, height) mm on the axis; pins: (orbit radius mm, angle deg) of each pin.",
              "# A rack slides slide mm per input degree along x (along: deg), its bar turned bar_turn deg.",
              "# orient: a bevel mate's (apex height mm, tilt deg, azimuth deg): turned by -tilt about",
              "# the y axis through the apex, then by azimuth (plus its case's turn) about the axle; its",
              "# gears' z is the heel's, upright, before that turn; a pinion's ratio is its spin relative",
              "# to its case. case: a differential case's sizes (mm, deg; differential_case).",
              "# generator: a flexspline's wave generator (the flexspline is built in its frame); plug:",
              "# a wave generator's flexspline and face height. turns_with: a noncircular gear whose",
              "# pitch curve sets the body's turn.",
              "# A body without a colour is not built (a carrier without planets): its planets ride on it.",
              "BODIES = {"]
    if layout.worms:
        lines[-2:-2] = ["# worm: a worm's frame, its middle (origin), x_dir towards the wheel and z_dir along",
                        "# its axis, and its length (mm); it spins about z_dir by its ratio."]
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
    return script_text(layout.train.name, parameters(layout, angle), kinds(layout))


__all__ = ["kinds", "parameters", "readable_script"]
