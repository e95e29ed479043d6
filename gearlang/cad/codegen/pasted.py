"""The older `gearlang codegen` script, still written for the trains the readable one does
not cover yet (helical, rack, bevel, noncircular, strain wave: gearlang.cad.codegen).

The script opens with the parameters (one GearSpec's fields per gear, one record per body
instance: its axis, speed ratio, gears with face heights and phases, and the few numbers
of a hub, carrier or shaft), then the functions that pose and build the bodies from them,
then the CAD room's own geometry code pasted in, read from the module files by their
dotted names in `_MODULES` (spec, profiles.*, solids.occ, cylindrical, bevel, rack,
noncircular, flexspline, bevel_case, export.*, arguments) and `_OBJECTS` (Part and
carrier_shape of solids.assembly, volume of checks.verify, the atomic writer of
gearlang.atomic): they import only numpy, scipy, OCP, build123d and each other. Sizes and the placing code are assembly's own; the
pose and what each body is made of are restated in the script (layout and assembly import
gearlang, so they cannot be pasted), and tests/test_cad_codegen.py holds the script to
`build_parts` body for body, at rest and posed.
"""

from __future__ import annotations

import ast
import importlib.util
import re
from pathlib import Path

from gearlang.cad.layout.noncircular import driver
from gearlang.cad.layout.placement import Layout, Placement
from gearlang.cad.solids.assembly import body_colours, carrier_size, gear_height, hub_size, shaft_size
from gearlang.cad.solids.bevel_case import case_size
from gearlang.cad.solids.rack import rack_phase
from gearlang.cad.spec import MM
from gearlang.model import BodyKind, GearKind

# whole modules, in dependency order, then single objects of modules that import gearlang
_MODULES = ["spec", "profiles.bspline", "profiles.involute", "solids.occ", "profiles.outline",
            "solids.cylindrical", "solids.bevel", "profiles.rack", "solids.rack",
            "profiles.noncircular", "solids.noncircular", "export.step_writer", "export.formats",
            "profiles.wave", "solids.flexspline", "solids.bevel_case", "arguments"]
_OBJECTS = [("solids.assembly", ["Part", "carrier_shape"]), ("checks.verify", ["volume"]),
            ("gearlang.atomic", ["replacing", "write_with", "_flush", "_mode_of"])]

_BUILD = '''

# --------------------------------------------------------------------------- build
_SOLIDS = {}   # (GearSpec, cone angle) -> solid in its own frame; planets share one


def pose(name: str, angle: float) -> tuple[float, float, float]:
    """(x, y, turn) of body `name` at input angle `angle` (rad): it turns by its ratio
    times the angle, a planet's axis rides round with its carrier, a rack slides along x."""
    body = BODIES[name]
    x, y = body["axis"]
    if "orbit" in body:
        carrier, radius, start = body["orbit"]
        centre = BODIES[carrier]
        orbit = start + centre["ratio"] * angle
        x = centre["axis"][0] + radius * math.cos(orbit)
        y = centre["axis"][1] + radius * math.sin(orbit)
    if "slide" in body:
        return x + body["slide"] * angle, y, 0.0
    if "noncircular" in body:   # a noncircular gear turns by a function of the input angle
        gear = body["noncircular"]
        return x, y, turn_of(noncircular_gear(gear), angle, NONCIRCULAR[gear]["driver"])
    return x, y, body["ratio"] * angle


def noncircular_gear(gear: str):
    """The NoncircularGear of `gear`: its pair's numbers (g sampled over a turn) and role."""
    data = NONCIRCULAR[gear]
    return NoncircularGear(NoncircularPair(**data["pair"]), data["role"])


def gear_shape(gear: str):
    """The solid of `gear` in its own frame (axis z, bottom face z = 0), built once."""
    if gear in NONCIRCULAR:
        key = noncircular_gear(gear)
        if key not in _SOLIDS:
            _SOLIDS[key] = noncircular_solid(key)
        return _SOLIDS[key]
    spec = GearSpec(**GEARS[gear])
    if gear in RACKS:
        return rack_bar(spec, *RACKS[gear])
    key = (spec, CONES.get(gear))
    if key not in _SOLIDS:
        _SOLIDS[key] = bevel_solid(spec, CONES[gear]) if gear in CONES else gear_solid(spec)
    return _SOLIDS[key]


def body_shape(name: str, angle: float):
    """Body `name` posed at `angle`: its gears (joined by a hub when several), else a
    carrier plate with its planet pins, else a shaft; None when there is nothing to build."""
    body = BODIES[name]
    x, y, turn = pose(name, angle)
    if "wave" in body:   # a flexspline, deformed where the wave generator stands
        generator, bore, neutral, amplitude = body["wave"]
        psi = pose(generator, angle)[2]
        (gear, (z, phase)), = body["gears"].items()
        spec = GearSpec(**GEARS[gear])
        return placed(flexspline_solid(spec, Wave(bore, neutral, amplitude), phase + turn - psi), x, y, z, psi)
    if "plug" in body:   # a wave generator: the elliptical plug the flexspline sits on
        bore, neutral, amplitude, width, z = body["plug"]
        return placed(wave_generator_solid(Wave(bore, neutral, amplitude), width), x, y, z, turn)
    shapes = []
    for gear, (z, phase) in body.get("gears", {}).items():
        shape = placed(gear_shape(gear), x, y, z, 0.0 if gear in RACKS else phase + turn)
        if "orient" in body and gear in CONES:   # a bevel mate: turned about the common apex
            apex, tilt, azimuth = body["orient"]
            if "orbit" in body:                  # a pinion rides round with its case
                azimuth += BODIES[body["orbit"][0]]["ratio"] * angle
            shape = tilted(shape, x, y, apex, tilt, azimuth)
        shapes.append(shape)
    if "hub" in body:
        return fused([placed(cylinder(*body["hub"]), x, y, 0.0, 0.0)] + shapes)
    if shapes:
        return shapes[0]
    if "case" in body:    # a differential case: hub, cross pins, ring
        return placed(bevel_case_shape(BevelCase(*body["case"])), x, y, 0.0, turn)
    if "plate" in body:   # a carrier
        pins = body["pin"], body["pin_orbit"], body["pin_angles"]
        return placed(carrier_shape(body["plate"], *pins), x, y, 0.0, turn)
    if "shaft" in body:
        return placed(cylinder(*body["shaft"]), x, y, 0.0, 0.0)
    return None


def build_parts(angle: float = ANGLE) -> list:
    """Every body as a Part (name, body, kind, OCP shape, colour, gears) at input angle
    `angle` (rad), as `gearlang cad --at` poses them."""
    parts = []
    for name, body in BODIES.items():
        shape = body_shape(name, angle)
        if shape is not None:
            parts.append(Part(name, body["body"], body["kind"], shape, body["colour"],
                              list(body.get("gears", {}))))
    return parts


def main(argv: list) -> int:
    """Build at ANGLE (or --at), print each body's volume, write STEP/STL/glTF if asked."""
    import argparse
    parser = argparse.ArgumentParser(description=f"Rebuild the solids of train {TRAIN!r}.")
    parser.add_argument("output", nargs="?", help="out.step, out.stl, out.gltf or out.glb")
    parser.add_argument("--at", help="input angle, e.g. 15deg or 0.3rad (default: ANGLE)")
    parser.add_argument("--show", action="store_true", help="show the assembly in ocp_vscode")
    args = parser.parse_args(argv)
    angle = ANGLE if args.at is None else parse_angle(args.at)
    if angle is None:
        parser.error(f"--at wants an angle like 15deg, not {args.at!r}")
    if args.output and Path(args.output).suffix.lower() not in FORMATS:
        parser.error(f"{args.output}: use .step, .stl, .gltf or .glb")
    if args.show:
        try:
            from ocp_vscode import show
        except ImportError:
            parser.error("--show needs ocp_vscode (pip install ocp_vscode)")
    parts = build_parts(angle)
    for part in parts:
        print(f"{part.name}: volume {volume(part.shape):.6f} mm^3")
    if args.output:
        print(f"wrote {args.output} ({export(parts, TRAIN, args.output)})")
    if args.show:
        show(to_compound(parts, TRAIN))
    return 0
'''

_MAIN = '''

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
'''


def _strip(text: str) -> str:
    """Source without its gearlang imports (the pasted code defines those names)."""
    text = re.sub(r"^\s*from gearlang\.[\w.]+ import \([^)]*\)\n", "", text, flags=re.M)
    text = re.sub(r"^\s*from gearlang\.[\w.]+ import .*\n", "", text, flags=re.M)
    return text.replace("from __future__ import annotations\n", "")


def _source(module: str) -> str:
    """The text of gearlang.cad.`module` (or of a full dotted name), read from its file (not imported: export would
    pull in build123d, seconds of start-up for a command that builds nothing)."""
    spec = importlib.util.find_spec(module if module.startswith("gearlang.") else
                                    f"gearlang.cad.{module}")
    assert spec is not None and spec.origin is not None, module
    return Path(spec.origin).read_text(encoding="utf-8")


def _objects(source: str, names: list[str]) -> str:
    """The top-level definitions `names` of `source` (decorators included), in that order."""
    lines = source.splitlines(keepends=True)
    found = {}
    for node in ast.parse(source).body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and node.name in names:
            start = min([node.lineno] + [d.lineno for d in node.decorator_list])
            found[node.name] = "".join(lines[start - 1:node.end_lineno])
    return "\n\n".join(found[name] for name in names)


def _imports_for(source: str, text: str) -> list[str]:
    """The top-level imports of `source` from outside gearlang that `text` uses."""
    used = set(re.findall(r"\w+", text))
    lines = []
    for node in ast.parse(source).body:
        if isinstance(node, ast.ImportFrom) and node.module and not node.module.startswith(
                ("gearlang", "__future__")):
            names = [a.name for a in node.names if (a.asname or a.name) in used]
            if names:
                lines.append(f"from {node.module} import {', '.join(names)}")
        elif isinstance(node, ast.Import):
            lines += [f"import {a.name}" + (f" as {a.asname}" if a.asname else "")
                      for a in node.names if (a.asname or a.name) in used]
    return lines


def library_source() -> str:
    """The geometry code the script needs, gearlang imports removed."""
    chunks = []
    for name in _MODULES:
        chunks.append(f"# ---- {name} " + "-" * (70 - len(name)) + "\n" + _strip(_source(name)))
    for name, objects in _OBJECTS:
        source = _source(name)
        text = _strip(_objects(source, objects))
        imports = "\n".join(_imports_for(source, text))
        chunks.append(f"# ---- from {name} " + "-" * (65 - len(name)) + "\n" + imports + "\n\n\n" + text)
    return "\n\n".join(chunks)


def _call(name: str, fields: list[str], indent: int) -> str:
    """`name(a, b, ...)` starting at column `indent`, wrapped before column 100 with the
    continuation lines under the first field."""
    lines, line = [], " " * indent + name + "("
    fresh = True
    for k, item in enumerate(fields):
        piece = item + (", " if k < len(fields) - 1 else ")")
        if len(line) + len(piece.rstrip()) > 100 and not fresh:
            lines.append(line.rstrip())
            line = " " * (indent + len(name) + 1)
        line += piece
        fresh = False
    lines.append(line)
    return "\n".join(lines)[indent:]


def _spec_fields(spec: object) -> list[str]:
    return [f"{key}={getattr(spec, key)!r}" for key in spec.__dataclass_fields__]  # type: ignore[attr-defined]


def _floats(values: tuple[float, ...]) -> str:
    return "(" + ", ".join(repr(float(v)) for v in values) + ("," if len(values) == 1 else "") + ")"


def _body_fields(layout: Layout, p: Placement, colour: tuple[float, float, float]) -> list[str] | None:
    """The record of one body instance, as `key=value` fields; None when `gearlang cad`
    builds nothing for it (a carrier without planets, a body without gears)."""
    fields = [f"body={p.body!r}", f"kind={p.kind.value!r}", f"colour={_floats(colour)}",
              f"axis={_floats((p.x, p.y))}"]
    fields += _wave_fields(layout, p)
    if p.kind is BodyKind.RACK:
        fields.append(f"slide={p.ratio * MM!r}")
    else:
        fields.append(f"ratio={p.ratio!r}")
    if p.carrier is not None:
        fields.append(f"orbit=({p.carrier!r}, {p.orbit_radius!r}, {p.orbit_angle!r})")
    fields += [f"noncircular={g!r}" for g in p.gears if g in layout.noncircular]
    if p.gears:
        racks = {g for g in p.gears if layout.train.gears[g].kind is GearKind.RACK}
        entries = ", ".join(f"{g!r}: {_floats((gear_height(layout, p, g), 0.0 if g in racks else p.phase[g]))}"
                            for g in p.gears)
        fields.append(f"gears={{{entries}}}")
        if p.orient is not None:
            o = p.orient
            fields.append(f"orient={_floats((o.apex, o.tilt, o.azimuth))}")
        if len(p.gears) > 1:
            fields.append(f"hub={_floats(hub_size(layout, p))}")
    elif any(f.startswith("plug=") for f in fields):
        pass
    elif p.kind is BodyKind.CARRIER and case_size(layout, p) is not None:
        case = case_size(layout, p)
        fields.append(f"case={_floats(case[:-1])[:-1]}, {_floats(case.azimuths)})")
    elif p.kind is BodyKind.CARRIER:
        size = carrier_size(layout, p)
        if size is None:
            return None
        fields += [f"plate={_floats(size.plate)}", f"pin={_floats(size.pin)}",
                   f"pin_orbit={_floats(size.orbit)}", f"pin_angles={_floats(size.pin_angles)}"]
    elif p.kind is BodyKind.SHAFT:
        fields.append(f"shaft={_floats(shaft_size(layout, p))}")
    else:
        return None
    return fields


def _noncircular_lines(layout: Layout) -> list[str]:
    """NONCIRCULAR: each noncircular gear's pair as numbers (g(v) sampled at 2 pi j / n, read
    back by its trigonometric interpolant) and its role; the solids and poses follow."""
    lines = ["# noncircular gears: role 'a' (turns by v) or 'b' (turns by -v_o(v)); the input angle",
             "# is v when the driver is 'a', and b's turn when it is 'b';",
             "# pair: g(v) at v = 2 pi j / len(g), centre distance, module (mm), input teeth,",
             "# output turns per input turn, the basic rack, the face width (mm)", "NONCIRCULAR = {"]
    for gear, nc in layout.noncircular.items():
        p = nc.pair
        rows = [", ".join(repr(x) for x in p.g[i:i + 4]) for i in range(0, len(p.g), 4)]
        g = "(\n" + ",\n".join(" " * 12 + r for r in rows) + ",\n        )"
        rest = ", ".join(f"{key}={getattr(p, key)!r}" for key in p.__dataclass_fields__ if key != "g")
        lines += [f"    {gear!r}: dict(role={nc.role!r}, driver={driver(layout, gear)!r}, pair=dict(",
                  f"        g={g},",
                  f"        {rest})),"]
    return lines + ["}", ""]


def _wave_fields(layout: Layout, p: Placement) -> list[str]:
    """A harmonic drive's records: the flexspline's wave (its generator and the map's
    bore, neutral radius and amplitude), the wave generator's plug (the same, its face
    width and height)."""
    for strain in layout.waves.values():
        w = strain.wave
        numbers = f"{w.bore!r}, {w.neutral!r}, {w.amplitude!r}"
        flex = next(q for q in layout.bodies.values() if strain.flex in q.gears)
        if p is flex and len(p.gears) == 1:
            return [f"wave=({strain.generator!r}, {numbers})"]
        if p.name == strain.generator:
            width = layout.specs[strain.flex].face_width
            return [f"plug=({numbers}, {width!r}, {flex.z[strain.flex]!r})"]
    return []


def parameters(layout: Layout, angle: float = 0.0) -> str:
    """The parameter block: every number the build functions read, names as string data."""
    train = layout.train
    lines = [f"TRAIN = {train.name!r}",
             f"INPUT = {layout.input!r}   # the body that turns by the input angle",
             f"ANGLE = {float(angle)!r}   # input angle (rad); `gearlang cad --at 15deg` is ANGLE = "
             "math.radians(15)", "",
             "# one gear each: the fields of a GearSpec (module and face width in mm, angles in rad)",
             "GEARS = {"]
    lines += [f"    {g!r}: " + _call("dict", _spec_fields(layout.specs[g]), 4 + len(repr(g)) + 2) + ","
              for g in train.gears if g in layout.specs]
    lines += ["}", "", "# straight bevel gears: pitch cone angle delta (rad)", "CONES = {"]
    lines += [f"    {g!r}: {d!r}," for g, d in layout.cones.items()]
    lines += ["}", ""] + _noncircular_lines(layout)
    lines += ["# racks: centre x0 of the middle tooth (mm; it phases the rack against its",
              "# mate), teeth, shear of the top face over the bottom one (mm, for a helical mate)",
              "RACKS = {"]
    for g, gear in train.gears.items():
        if gear.kind is GearKind.RACK:
            x0, count, shear = rack_phase(layout.specs[g], layout, g)
            lines.append(f"    {g!r}: ({x0!r}, {count!r}, {shear!r}),")
    lines += ["}", "",
              "# body instances, in build order. axis: (x, y) mm at input angle 0; ratio: turn per",
              "# radian of input (a rack's slide: mm per radian along x); orbit: a planet's (carrier,",
              "# radius mm, angle rad at input angle 0); gears: {gear: (bottom face z mm, phase rad)};",
              "# orient: a bevel mate's (apex height mm, tilt, azimuth rad): turned by -tilt about the",
              "# y axis through the apex, then by azimuth (plus its case's turn) about the axle; a",
              "# pinion's ratio is its spin relative to its case; case: a differential case's",
              "# BevelCase numbers (mm, rad); hub, shaft:",
              "# (radius, z0, height) mm on the axis; a carrier's plate and pin: the same, and its pins at",
              "# pin_orbit (radius mm of each pin) at pin_angles (rad) at input angle 0; wave: a flexspline's",
              "# wave generator and (bore, neutral line radius, amplitude w0) mm of its deformation;",
              "# plug: a wave generator's (bore, neutral, w0, face width, z0) mm",
              "BODIES = {"]
    colours = body_colours(layout)
    orbited = {p.carrier for p in layout.bodies.values() if p.carrier is not None}
    for p in layout.bodies.values():
        fields = _body_fields(layout, p, colours[p.name])
        if fields is None and p.name in orbited:   # posed for its planets, never built
            fields = [f"axis={_floats((p.x, p.y))}", f"ratio={p.ratio!r}"]
        if fields is not None:
            lines.append(f"    {p.name!r}: " + _call("dict", fields, 4 + len(repr(p.name)) + 2) + ",")
    return re.sub(r"\{\n\}", "{}", "\n".join(lines + ["}"]))


def pasted_script(layout: Layout, angle: float = 0.0) -> str:
    """The script's text for `layout`, posed by default at input angle `angle` (rad)."""
    name = layout.train.name
    head = [
        f'"""Train {name!r}: every body `gearlang cad` builds, as a standalone build123d script.',
        "",
        "Written by `gearlang codegen`. It needs build123d (with OCP), numpy and scipy, and no",
        "gearlang. Run `python this_file.py [out.step|out.stl|out.gltf] [--at 15deg] [--show]`",
        "or import it and call build_parts(angle). Posed at ANGLE (below, rad) unless --at says",
        f"otherwise: the input {layout.input!r} turns by the angle, every other body by its ratio."
        if layout.input is not None else "otherwise (this train has no input: the pose never changes).",
        "Units: millimetres and radians. The parameters come first, then the functions that",
        "build the bodies from them, then the geometry code copied from gearlang.cad.",
        '"""',
        "",
        "from __future__ import annotations",
        "",
        "import math",
        "import re",
        "import sys",
        "",
        "# --------------------------------------------------------------------------- parameters",
    ]
    rule = "# " + "=" * 74
    library = [rule, "# geometry (copied from gearlang.cad; no gearlang import)", rule, ""]
    return ("\n".join(head) + "\n" + parameters(layout, angle) + "\n" + _BUILD + "\n\n"
            + "\n".join(library) + "\n" + library_source() + _MAIN)


__all__ = ["library_source", "parameters", "pasted_script"]
