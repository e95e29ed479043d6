"""Front end: exact units, symbolic parameters, components, imports, positions."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import sympy

from gearlang.frontend import compile_file, compile_text, load
from gearlang.model import BodyKind, GearKind, MeshKind
from gearlang.source import SourceFile
from gearlang.syntax import ast
from gearlang.syntax.parser import parse

ROOT = Path(__file__).resolve().parent.parent

PLANETARY = """
param Ns = 30 "sun teeth"
param Np "planet teeth"
train egt {
    module 2mm
    face_width 0.75in
    ground frame
    gear sun (teeth = Ns)
    carrier arm
    gear planet (teeth = Np, profile_shift = 0.25) x 3
    ring annulus (teeth = Ns + 2*Np, module = 2mm)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    analyze { inputs sun, arm  output annulus  drive sun = 1500rpm, 10lbf*in }
}
"""


def codes(compilation) -> list[str]:
    return [d.code for d in compilation.diagnostics]


def test_units_are_exact_si() -> None:
    train = load(PLANETARY).train()
    sun = train.gears["sun"]
    assert sun.module == sympy.Rational(1, 500)                       # 2 mm in metres
    assert sun.face_width == sympy.Rational(3, 4) * sympy.Rational(127, 5000)  # 0.75 in, exactly
    assert sun.pressure_angle == sympy.pi / 9                         # ISO 53 default, 20 deg
    assert train.gears["planet"].profile_shift == sympy.Rational(1, 4)
    drive = train.analyses[0].drives[0]
    assert drive.speed == 50 * sympy.pi                               # 1500 rpm = 50 pi rad/s
    # 10 lbf*in = 10 * 0.45359237 kg * 9.80665 m/s^2 * 0.0254 m, by hand
    assert drive.torque == sympy.Rational(10) * sympy.Rational(45359237, 10**8) \
        * sympy.Rational(980665, 10**5) * sympy.Rational(254, 10**4)


def test_parameters_stay_symbols_with_values_beside_them() -> None:
    train = load(PLANETARY).train()
    Ns, Np = sympy.Symbol("Ns", positive=True), sympy.Symbol("Np", positive=True)
    assert train.gears["annulus"].teeth == Ns + 2 * Np
    assert train.bindings() == {Ns: 30}
    assert train.bind(train.gears["annulus"].teeth) == 30 + 2 * Np
    assert train.bodies["planet"].count == 3
    assert train.meshes[1].kind is MeshKind.INTERNAL
    assert train.gears["annulus"].kind is GearKind.INTERNAL


def test_components_qualify_names_and_inherit_settings() -> None:
    text = """
import std.planetary.simple_planetary
train t {
    module 1.5mm
    ground case
    set front = simple_planetary(sun = 30, ring = 72, planets = 3)
    shaft out
    join front.carrier, out
}
"""
    train = load(text).train()
    assert train.ground == "case"
    assert train.gears["front.planet"].teeth == 21                     # (72 - 30) / 2
    assert train.gears["front.sun"].module == sympy.Rational(3, 2000)  # from the train's setting
    assert train.bodies["front.carrier"].kind is BodyKind.CARRIER
    assert any(j.base == "case" for j in train.joints)                 # the component's ground is the train's
    assert train.joins[0].bodies == ("front.carrier", "out")


def test_diametral_pitch_is_the_inverse_module() -> None:
    train = load("train t { ground f\n gear a (teeth = 20, diametral_pitch = 10/in) }").train()
    assert train.gears["a"].module == sympy.Rational(127, 50000)       # 1/(10 per inch) = 2.54 mm
    assert train.gears["a"].pitch_spec == "diametral_pitch"
    bare = load("train t { diametral_pitch 8\n ground f\n gear a (teeth = 20) }").train()
    assert bare.gears["a"].module == sympy.Rational(127, 5000) / 8     # a bare number is per inch


def test_decimals_are_exact_rationals() -> None:
    train = load("param g0 = 0.3\ntrain t { ground f\n gear a (teeth = 10, profile_shift = -0.125) }").train()
    assert train.params["g0"].value == sympy.Rational(3, 10)
    assert train.gears["a"].profile_shift == sympy.Rational(-1, 8)


def test_noncircular_transmission_is_a_sympy_expression() -> None:
    text = """
train pair {
    ground frame
    gear a (noncircular)
    gear b (noncircular)
    revolute a -> frame
    revolute b -> frame at 60mm
    mesh a -- b  g(v) = 1 + 0.3*cos(v)
}
"""
    train = load(text).train()
    mesh = train.meshes[0]
    v = mesh.transmission.variable
    assert mesh.transmission.form == "g"
    assert sympy.simplify(mesh.transmission.expr - (1 + sympy.Rational(3, 10) * sympy.cos(v))) == 0
    assert train.joints[1].position == (sympy.Rational(3, 50), 0)
    assert train.gears["a"].noncircular and train.gears["a"].teeth is None


def test_states_and_shift_elements_resolve() -> None:
    train = load(ROOT.joinpath("examples", "simpson_3speed.gear").read_text(),
                 include_paths=[]).train()
    assert [s.name for s in train.states] == ["first", "second", "third", "reverse"]
    assert train.shift_elements["B1"].b == train.ground


def test_positions_point_at_the_source() -> None:
    text = "train t {\n    ground frame\n    gear sun (teeth = 24)\n    mesh sun -- planet\n}\n"
    tree = parse(SourceFile.from_text(text, "p.gear"))
    train = tree.decls[0]
    assert isinstance(train, ast.TrainDecl)
    gear = train.body[1]
    assert isinstance(gear, ast.GearDecl)
    assert (gear.name.span.line, gear.name.span.column) == (3, 10)
    assert gear.name.span.text == "sun"
    assert gear.attrs[0].value.span.text == "24"
    mesh = train.body[2]
    assert (mesh.span.line, mesh.span.column, mesh.span.end_column) == (4, 5, 23)
    assert mesh.b.span.text == "planet"


@pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
def test_every_line_ending_ends_a_comment_and_a_line(newline: str) -> None:
    """Classic Mac OS line ends (a lone CR) once made a `//` comment run to the end of the
    file, so `check` passed a file it had not read."""
    text = newline.join(["// pair", "train t {", "    ground f", "    gear a (teeth = 20)",
                         "    mesh a -- nowhere", "}", ""])
    compilation = compile_text(text, "cr.gear")
    (found,) = [d for d in compilation.diagnostics if d.code == "unknown-name"]
    assert (found.span.line, found.span.column) == (5, 15)
    assert found.span.text == "nowhere"

def test_every_name_span_covers_its_text() -> None:
    for path in sorted((ROOT / "examples").rglob("*.gear")) + sorted((ROOT / "stdlib").rglob("*.gear")):
        source = SourceFile.read(path)
        tree = parse(source)
        stack: list[object] = [tree]
        while stack:
            node = stack.pop()
            if isinstance(node, ast.Name):
                assert node.span.text == node.text, (path, node)
            if isinstance(node, tuple):
                stack.extend(node)
            elif hasattr(node, "__dataclass_fields__"):
                stack.extend(getattr(node, f) for f in node.__dataclass_fields__)


def test_imports_resolve_locally_then_gearlang_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "teeth.gear").write_text("param Nz = 17\n")
    lib = tmp_path / "lib"
    lib.mkdir()
    (lib / "shared.gear").write_text("param Nq = 40\n")
    main = tmp_path / "main.gear"
    main.write_text("import parts.teeth\nimport shared\ntrain t { ground f\n gear a (teeth = Nz)\n"
                    " gear b (teeth = Nq)\n revolute a, b -> f\n mesh a -- b }\n")
    assert "import-not-found" in codes(compile_file(main))
    compilation = compile_file(main, include_paths=[lib])
    assert compilation.ok, [d.message for d in compilation.diagnostics]


def test_import_through_a_link_out_of_the_root_is_refused(tmp_path: Path) -> None:
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "secret.gear").write_text("param s = 1\n")
    project = tmp_path / "project"
    project.mkdir()
    os.symlink(outside / "secret.gear", project / "secret.gear")
    (project / "main.gear").write_text("import secret\n")
    assert codes(compile_file(project / "main.gear")) == ["import-escapes-root"]


def test_import_alias_keeps_names_apart() -> None:
    text = "import std.tooth_systems.iso53 as iso\ntrain t { tooth_system iso.iso53\n ground f\n gear a (teeth = 20) }"
    assert load(text).train().gears["a"].tooth_system.name == "iso53"


def test_duplicate_import_of_one_file_is_harmless() -> None:
    text = "import std.tooth_systems.iso53\nimport std.tooth_systems.iso53\ntrain t { ground f }"
    compilation = compile_text(text)
    assert compilation.ok, codes(compilation)


def test_ports_re_export_inner_members() -> None:
    text = """
component stage(a, b) {
    port input = pinion, out
    ground frame
    gear pinion (teeth = a)
    gear out (teeth = b)
    revolute pinion, out -> frame
    mesh pinion -- out
}
component two_stage(n) {
    port input = s1.input, output = s2.out
    set s1 = stage(a = n, b = 3 * n)
    set s2 = stage(a = n, b = 4 * n)
    join s1.out, s2.input
}
train t {
    module 1mm
    ground frame
    set box = two_stage(n = 12)
    shaft motor
    join motor, box.input
    analyze { input motor  output box.output }
}
"""
    train = load(text).train()
    assert train.joins[0].bodies == ("box.s1.out", "box.s2.pinion")
    assert train.joins[1].bodies == ("motor", "box.s1.pinion")
    assert train.analyses[0].outputs == ("box.s2.out",)


def test_stepped_planets_repeat_the_whole_body() -> None:
    text = ("train t { module 1mm\n ground f\n carrier arm\n"
            " body planet { gear p1 (teeth = 36); gear p2 (teeth = 20) } x 3\n"
            " revolute planet -> arm\n revolute arm -> f }")
    train = load(text).train()
    assert train.bodies["planet"].count == 3 and train.bodies["planet"].gears == ("p1", "p2")


def test_a_long_import_chain_is_refused_at_the_import(tmp_path: Path) -> None:
    for i in range(100):
        (tmp_path / f"f{i}.gear").write_text(f"import f{i + 1}\n")
    (tmp_path / "f100.gear").write_text("")
    (tmp_path / "main.gear").write_text("import f0\ntrain t { ground f }\n")
    found = compile_file(tmp_path / "main.gear").diagnostics.items
    assert [d.code for d in found] == ["import-chain-too-long"]
    assert found[0].span is not None and found[0].span.line == 1


def test_expansion_past_the_body_limit_stops_at_once() -> None:
    carriers = ", ".join(f"b{i}" for i in range(1000))
    text = (f"component c() {{ ground g\n carrier {carriers} }}\ntrain t {{ ground f\n"
            + "".join(f" set s{i} = c()\n" for i in range(100)) + "}")
    assert [d.code for d in compile_text(text).diagnostics] == ["too-many-bodies"]


def test_a_unit_mismatch_names_both_kinds() -> None:
    """2 mm / 3 N*m is no quantity gearlang knows (a length over a torque; a length over a
    time is a rack's linear speed): the error names both."""
    (found,) = compile_text("param x = 2mm / 3N*m\n", "e.gear").diagnostics
    assert (found.code, found.message) == ("unit-mismatch", "cannot divide a length by a torque")


@pytest.mark.parametrize("written, help_text", [("module 2mn", "`mm`"), ("module 2MM", "did you mean `mm`"),
                                                ("gear a (teeth = 2O)", "write `20`")])
def test_letters_right_after_a_number_are_an_unknown_unit(written: str, help_text: str) -> None:
    """They were `unit-needs-no-space`, whose help (drop the space) had nothing to drop."""
    compilation = compile_text(f"train t {{\n    {written}\n    ground f\n}}\n", "u.gear")
    (found,) = compilation.diagnostics
    assert found.code == "unknown-unit" and help_text in found.help
    assert found.span.text == written.split("2")[-1].rstrip(")")


def test_a_byte_order_mark_is_not_text(tmp_path: Path) -> None:
    """Notepad writes one; it was an invisible `unexpected-character` at 1:1."""
    path = tmp_path / "bom.gear"
    path.write_bytes(b"\xef\xbb\xbftrain t {\n    ground f\n    gear a (teeth = 20)\n    gear b (teeth = 40)\n"
                     b"    revolute a, b -> f\n    mesh a -- b\n}\n")
    assert not compile_file(str(path)).diagnostics.has_errors


def test_an_invisible_character_is_named() -> None:
    (found,) = compile_text("\u00a0train t { ground f }\n", "n.gear").diagnostics
    assert found.code == "unexpected-character" and "U+00A0 (no-break space)" in found.message


@pytest.mark.parametrize("where", ["top", "train"])
def test_a_list_param_is_a_series_at_the_top_and_inside_a_train(where: str) -> None:
    """`param S = [0.1mm, 0.2mm]` is a named list wherever it is declared: used as a length it
    is the same unit-mismatch at 4:12 both ways (inside a train it was an internal error)."""
    top = "param S = [0.1mm, 0.2mm]\n" if where == "top" else "\n"
    local = "    param S = [0.1mm, 0.2mm]\n" if where == "train" else "\n"
    text = (top + "train t {\n" + local + "    module S\n    ground frame\n    gear a (teeth = 20)\n"
            "    gear b (teeth = 40)\n    revolute a, b -> frame\n    mesh a -- b\n}\n")
    result = compile_text(text, "series.gear")
    found = [(d.code, d.span.line, d.span.column) for d in result.diagnostics]
    assert found == [("unit-mismatch", 4, 12)]
