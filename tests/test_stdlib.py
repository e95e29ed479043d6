"""The standard library: every file has the house-style header, the header agrees with the
declarations (parsed with lark directly), the tooth-system and module numbers match their
standards, and every file compiles with the front end."""

from __future__ import annotations

import math
import re
from fractions import Fraction
from pathlib import Path

import lark
import pytest
import sympy

from tests.gear_files import ROOT, STDLIB, errors_of, frontend, gear_files, ids, parse, render

FILES = gear_files(STDLIB)
COMPONENT_FILES = [p for p in FILES if "component " in p.read_text()]
HEADER_KEYS = ("ports:", "params:", "checks:", "example:")


def _header(path: Path) -> list[str]:
    lines = []
    for line in path.read_text().splitlines():
        if not line.startswith("//"):
            break
        lines.append(line[2:].strip())
    return lines


def _declarations(tree: lark.Tree, rule: str) -> list[lark.Tree]:
    return list(tree.find_data(rule))


def _component(path: Path) -> tuple[str, lark.Tree, str]:
    text = path.read_text()
    comps = _declarations(parse(text), "component_decl")
    assert len(comps) == 1, f"{path.name}: one component per stdlib file"
    return str(comps[0].children[0]), comps[0], text


def _split_top(text: str) -> list[str]:
    """Split on commas that are not inside parentheses."""
    items, depth, current = [], 0, ""
    for ch in text:
        depth += ch == "("
        depth -= ch == ")"
        if ch == "," and depth == 0:
            items.append(current.strip())
            current = ""
        else:
            current += ch
    if current.strip():
        items.append(current.strip())
    return items


def _declared_params(comp: lark.Tree, text: str) -> dict[str, str | None]:
    params: dict[str, str | None] = {}
    for p in comp.find_data("comp_param"):
        name = str(p.children[0])
        default = None
        for child in p.children[1:]:
            if isinstance(child, lark.Tree) or (isinstance(child, lark.Token) and child.type != "STRING"):
                start, end = child.meta.start_pos, child.meta.end_pos  # type: ignore[union-attr]
                default = re.sub(r"\s+", " ", text[start:end]).strip()
        params[name] = default
    return params


def _listed_params(line: str) -> dict[str, str | None]:
    listed: dict[str, str | None] = {}
    for item in _split_top(line.split(";")[0]):
        match = re.fullmatch(r"(\w+)(?:\s*=\s*([^()]+?))?\s*(?:\([^)]*\))?", item)
        assert match, f"cannot read header param `{item}`"
        listed[match.group(1)] = match.group(2).strip() if match.group(2) else None
    return listed


@pytest.mark.parametrize("path", FILES, ids=ids(FILES))
def test_every_stdlib_file_parses_and_opens_with_its_name(path: Path) -> None:
    tree = parse(path.read_text())
    header = _header(path)
    assert header, f"{path.name} has no header comment"
    assert re.match(rf"{re.escape(path.stem)}: \S", header[0]), \
        f"{path.name}: the first line must read `// {path.stem}: <synopsis>`"
    names = [str(d.children[0]) for rule in ("component_decl", "tooth_system_decl", "series_decl")
             for d in _declarations(tree, rule)]
    assert names, f"{path.name} declares nothing"
    if not path.parent.name == "series":
        assert names == [path.stem], "a stdlib file declares the one thing it is named after"


@pytest.mark.parametrize("path", COMPONENT_FILES, ids=ids(COMPONENT_FILES))
def test_component_header_lists_ports_params_checks_example(path: Path) -> None:
    header = _header(path)
    keys = [line.split()[0] for line in header[1:5]]
    assert tuple(keys) == HEADER_KEYS, f"{path.name}: lines 2-5 must be {HEADER_KEYS}"
    name, comp, text = _component(path)

    listed_ports = [p.strip() for p in header[1].removeprefix("ports:").split(",")]
    declared_ports = [str(item.children[0]) for s in comp.find_data("port_stmt") for item in s.children]
    assert listed_ports == declared_ports

    listed = _listed_params(header[2].removeprefix("params:").strip())
    assert listed == _declared_params(comp, text)

    example = header[4].removeprefix("example:").strip()
    match = re.fullmatch(rf"set (\w+) = {name}\((.*)\)", example)
    assert match, f"{path.name}: the example must instantiate `{name}`"
    given = {a.split("=")[0].strip() for a in _split_top(match.group(2))}
    required = {k for k, v in listed.items() if v is None}
    assert required <= given <= set(listed), "the example gives every required parameter"


def _component_example_source(path: Path) -> str:
    header = _header(path)
    dotted = ".".join(path.relative_to(STDLIB).with_suffix("").parts)
    example = header[4].removeprefix("example:").strip()
    return (f"import std.tooth_systems.iso53\nimport std.{dotted}\n"
            f"train t {{\n  tooth_system iso53\n  module 2mm\n  ground frame\n  {example}\n}}\n")


@pytest.mark.parametrize("path", COMPONENT_FILES, ids=ids(COMPONENT_FILES))
def test_component_example_parses(path: Path) -> None:
    parse(_component_example_source(path))


# ---------------------------------------------------------------- numbers against their sources

def _tooth_system(path: Path) -> dict[str, str]:
    ts = next(parse(path.read_text()).find_data("tooth_system_decl"))
    text = path.read_text()
    fields = {}
    for f in ts.find_data("ts_field"):
        value = f.children[1]
        fields[str(f.children[0])] = text[value.meta.start_pos:value.meta.end_pos] \
            if isinstance(value, lark.Tree) else str(value)
    return fields


# (pressure angle deg, addendum, dedendum, root fillet): ISO 53:1998 type A; AGMA 201.02
# full depth 20deg and 14.5deg; AGMA 20deg stub (Shigley Table 13-1 for a and b).
STANDARD_RACKS = {
    "iso53": ("20deg", "1", "1.25", "0.38"),
    "agma_full_depth_20": ("20deg", "1", "1.25", "0.3"),
    "agma_full_depth_14_5": ("14.5deg", "1", "1.157", "0.209"),
    "stub_20": ("20deg", "0.8", "1", "0.304"),
}


@pytest.mark.parametrize("name", sorted(STANDARD_RACKS))
def test_tooth_systems_carry_the_standard_numbers(name: str) -> None:
    fields = _tooth_system(STDLIB / "tooth_systems" / f"{name}.gear")
    assert set(fields) == {"pressure_angle", "addendum", "dedendum", "root_fillet"}
    assert (fields["pressure_angle"], fields["addendum"], fields["dedendum"],
            fields["root_fillet"]) == STANDARD_RACKS[name]


@pytest.mark.parametrize("name", ["iso53", "agma_full_depth_14_5", "stub_20"])
def test_fillets_are_the_largest_the_clearance_allows(name: str) -> None:
    """ISO 53 5.9: a rack whose flank runs straight to the fillet carries at most
    rho = c / (1 - sin alpha); these three systems use that full fillet (to 3 decimals)."""
    angle, addendum, dedendum, fillet = STANDARD_RACKS[name]
    alpha = math.radians(float(angle.removesuffix("deg")))
    clearance = float(dedendum) - float(addendum)
    assert float(fillet) == pytest.approx(clearance / (1 - math.sin(alpha)), abs=6e-4)


def _series(name: str) -> list[Fraction]:
    text = (STDLIB / "series" / "iso54.gear").read_text()
    for s in parse(text).find_data("series_decl"):
        if str(s.children[0]) == name:
            items = next(s.find_data("list"))
            out = []
            for q in items.children:
                token = q.children[0] if isinstance(q, lark.Tree) else q
                assert str(token).endswith("mm")
                out.append(Fraction(str(token).removesuffix("mm")))
            return out
    raise KeyError(name)


def test_iso54_series() -> None:
    first, second, both = _series("iso54_first"), _series("iso54_second"), _series("iso54")
    # ISO 54:1996 Table 1, 1 to 50 mm; series II without 6.5 (the standard says avoid it).
    assert first == [Fraction(x) for x in "1 1.25 1.5 2 2.5 3 4 5 6 8 10 12 16 20 25 32 40 50".split()]
    assert second == [Fraction(x) for x in
                      "1.125 1.375 1.75 2.25 2.75 3.5 4.5 5.5 7 9 11 14 18 22 28 36 45".split()]
    assert both == sorted(first + second)
    assert not set(first) & set(second)
    assert all(a < b for a, b in zip(both, both[1:]))


# ---------------------------------------------------------------- with the front end

@pytest.mark.parametrize("path", FILES, ids=ids(FILES))
def test_every_stdlib_file_compiles(path: Path) -> None:
    fe = frontend()
    compilation = fe.compile_file(path)
    assert not errors_of(compilation), render(compilation.diagnostics)


@pytest.mark.parametrize("path", COMPONENT_FILES, ids=ids(COMPONENT_FILES))
def test_component_example_compiles_and_exposes_its_ports(path: Path) -> None:
    fe = frontend()
    compilation = fe.compile_text(_component_example_source(path), str(ROOT / "example.gear"))
    assert not errors_of(compilation), render(compilation.diagnostics)
    train = compilation.model.trains[0]
    instance = re.match(r"set (\w+)", _header(path)[4].removeprefix("example:").strip()).group(1)
    for port in [p.strip() for p in _header(path)[1].removeprefix("ports:").split(",")]:
        assert f"{instance}.{port}" in train.bodies or f"{instance}.{port}" in train.gears


def test_a_train_tooth_system_reaches_the_gears_of_its_components() -> None:
    fe = frontend()
    text = ("import std.tooth_systems.stub_20\nimport std.planetary.simple_planetary\n"
            "train t {\n  tooth_system stub_20\n  module 2mm\n  ground frame\n"
            "  set front = simple_planetary(sun = 30, ring = 72)\n}\n")
    compilation = fe.compile_text(text, str(ROOT / "example.gear"))
    assert not errors_of(compilation), render(compilation.diagnostics)
    gear = compilation.model.trains[0].gears["front.sun"]
    assert gear.tooth_system.name == "stub_20"


# ---------------------------------------------------------------- the components move as their headers say

# (component example call, input, output, held, g by hand). Willis relative to the carrier
# (Eq. 1.20-1.23c): a simple set N_s (w_s - w_c) = -N_r (w_r - w_c); two external meshes
# (double planet) flip the sign; a compound planet multiplies N_s/N_p1 by N_p2/N_r; the bevel
# side gears turn equally and oppositely relative to the case.
COMPONENT_MOTIONS = [
    ("simple_planetary(sun = 30, ring = 72)", "sun", "carrier", ["ring"], sympy.Rational(30, 102)),
    ("simple_planetary(sun = 30, ring = 72)", "sun", "ring", ["carrier"], sympy.Rational(-30, 72)),
    ("simple_planetary(sun = 30, ring = 72)", "ring", "carrier", ["sun"], sympy.Rational(72, 102)),
    ("double_planet(sun = 30, ring = 84, inner = 18, outer = 21)", "sun", "ring", ["carrier"],
     sympy.Rational(30, 84)),
    ("double_planet(sun = 30, ring = 84, inner = 18, outer = 21)", "sun", "carrier", ["ring"],
     sympy.Rational(-30, 54)),
    ("stepped_planet(sun = 24, p1 = 36, p2 = 20, ring = 80)", "sun", "carrier", ["ring"],
     sympy.Rational(1, 7)),
    ("ravigneaux(small_sun = 24, large_sun = 30, short = 18, long = 21)", "small_sun", "ring",
     ["carrier"], sympy.Rational(24, 72)),
    ("ravigneaux(small_sun = 24, large_sun = 30, short = 18, long = 21)", "large_sun", "ring",
     ["carrier"], sympy.Rational(-30, 72)),
    ("simpson(sun = 30, front_ring = 72, rear_ring = 72)", "sun", "front_carrier",
     ["front_ring", "rear_carrier"], sympy.Rational(30, 102)),
    ("bevel_differential(side = 16, pinion = 10)", "left", "right", ["carrier"], sympy.Integer(-1)),
    ("bevel_differential(side = 16, pinion = 10)", "left", "carrier", ["right"], sympy.Rational(1, 2)),
    ("harmonic_drive(flex = 200, spline = 202)", "wave_generator", "flexspline", ["circular_spline"],
     sympy.Rational(-1, 100)),
    ("harmonic_drive(flex = 200, spline = 202)", "wave_generator", "circular_spline", ["flexspline"],
     sympy.Rational(1, 101)),
]
_STDLIB_OF = {p.stem: ".".join(p.relative_to(STDLIB).with_suffix("").parts) for p in COMPONENT_FILES}


@pytest.mark.parametrize("call,input,output,held,g", COMPONENT_MOTIONS,
                         ids=[f"{c.split('(')[0]}:{i}->{o}" for c, i, o, _, _ in COMPONENT_MOTIONS])
def test_component_ratios_match_the_hand_derivation(call: str, input: str, output: str,
                                                     held: list[str], g: sympy.Expr) -> None:
    fe = frontend()
    api = pytest.importorskip("gearlang.analysis.api")
    name = call.split("(")[0]
    text = (f"import std.{_STDLIB_OF[name]}\ntrain t {{\n  module 2mm\n  ground frame\n"
            f"  set c = {call}\n}}\n")
    compilation = fe.compile_text(text, str(ROOT / "example.gear"))
    assert not errors_of(compilation), render(compilation.diagnostics)
    result = api.analyze_model(compilation.model)
    ratio = result.ratio(f"c.{input}", f"c.{output}", held=[f"c.{h}" for h in held])
    assert sympy.simplify(ratio.g - g) == 0


def test_an_analysis_error_inside_a_component_points_at_the_set_line_too() -> None:
    """Five planets of 30 teeth around a sun of 20 (ring 80, module 2): on a 50 mm radius the
    neighbours stand 2 * 50 sin(36 deg) = 58.78 mm apart, under the 64 mm tip diameter (by
    hand); the error sits in the stdlib file, and now also labels the user's `set` line."""
    from gearlang.analysis.api import analyze

    text = ("import std.planetary.simple_planetary\ntrain t {\n    module 2mm\n    ground case\n"
            "    set ps = simple_planetary(sun = 20, ring = 80, planets = 5)\n}\n")
    (d,) = [d for d in analyze(text).diagnostics if d.code == "planet-clearance"]
    assert "simple_planetary.gear" in str(d.span.file)
    (call,) = [label for label in d.labels if label.message == "in the component instance made here"]
    assert call.span.line == 5 and call.span.text.startswith("set ps = simple_planetary")


def test_a_help_inside_a_stdlib_component_says_where_to_change_it(tmp_path) -> None:
    """A 12-tooth sun (z_min 17.1 at 20 deg, by hand) warns `undercut` inside the stdlib's
    simple_planetary, whose help names its text: a note says the user changes the `set`
    line's arguments or a copy of the component. The same component copied into the user's
    folder is theirs to edit: no such note."""
    from gearlang.analysis.api import STDLIB_NOTE, analyze

    spec = ("import std.tooth_systems.iso53\nimport {lib}\n\ntrain t {{\n    tooth_system iso53\n"
            "    module 2mm\n    ground frame\n    set front = simple_planetary(sun = 12, ring = 48, planets = 3)\n"
            "    analyze {{ input front.sun  output front.carrier  held front.ring }}\n}}\n")
    main = tmp_path / "main.gear"
    main.write_text(spec.format(lib="std.planetary.simple_planetary"))
    (undercut,) = [d for d in analyze(str(main)).diagnostics if d.code == "undercut"]
    assert STDLIB_NOTE in undercut.notes and "18 teeth" in (undercut.help or "")
    (tmp_path / "simple_planetary.gear").write_text((STDLIB / "planetary" / "simple_planetary.gear").read_text())
    main.write_text(spec.format(lib="simple_planetary"))
    (undercut,) = [d for d in analyze(str(main)).diagnostics if d.code == "undercut"]
    assert STDLIB_NOTE not in undercut.notes
