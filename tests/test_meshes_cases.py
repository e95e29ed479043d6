"""Mesh, loss, transmission and analyze-block cases of gearlang/semantics/mechanism/
meshes.py: negative backlash as an attribute and as a setting (each help in its own form),
a bevel's default shaft angle (90 deg), a meshing gear named as its own wave generator,
friction settings that are negative or not a number, a transmission g(v) with a unit, a
member listed twice, a power at zero speed, a drive on an unknown member. Each error at
its token; the shaft angle against pi/2."""

from __future__ import annotations

import pytest
import sympy

from gearlang.frontend import compile_text

SPEC = """train t {
    module 2mm
    SETTING
    ground frame
    carrier wg
    gear a (teeth = 20)
    gear b (teeth = 40)
    revolute a, b, wg -> frame
    mesh a -- b MESH
    analyze { input a  output b ANALYZE }
}
"""


def text_of(setting: str = "", mesh: str = "", analyze: str = "") -> str:
    return SPEC.replace("SETTING", setting).replace("MESH", mesh).replace("ANALYZE", analyze)


def errors(text: str):
    return [d for d in compile_text(text).diagnostics if d.severity.value == "error"]


@pytest.mark.parametrize("where, code, token, help_line", [
    (dict(mesh="(backlash = -0.1mm)"), "value-out-of-range", "-0.1mm", "write e.g. `backlash = 0.05mm`"),
    (dict(setting="backlash -0.1mm"), "value-out-of-range", "-0.1mm", "write e.g. `backlash 0.05mm`"),
    (dict(mesh="(wave_generator = a)"), "wrong-kind", "a)", "name the third member, the wave generator "
                                                            "that carries the mesh"),
    (dict(setting="friction -0.1"), "negative-friction", "-0.1", "write the mean coefficient mu, e.g. `friction 0.05`"),
    (dict(setting="friction 2mm"), "unit-mismatch", "2mm", "write it like `friction 0.05`"),
    (dict(mesh="g(v) = 2mm"), "unit-mismatch", "2mm", "write it like `g(v) = 1 + 0.3*cos(v)`"),
    # a bare number gets its own value back with the unit (the help said `... = 0.1mm`)
    (dict(mesh="(center_distance = 61)"), "unit-mismatch", "61", "write it like `center_distance = 61mm`"),
    (dict(mesh="(backlash = 0.25)"), "unit-mismatch", "0.25", "write it like `backlash = 0.25mm`"),
    (dict(mesh="(center_distance = 3*20)"), "unit-mismatch", "3*20", "write it like `center_distance = 0.1mm`"),
    (dict(analyze="drive nosuch = 100rpm"), "unknown-name", "nosuch", None),
])
def test_a_bad_mesh_or_block_item_is_one_located_error(where: dict, code: str, token: str,
                                                       help_line: str | None) -> None:
    text = text_of(**where)
    (d,) = errors(text)
    line = next(i for i, l in enumerate(text.splitlines(), 1)
                if any(v and v.split()[0] in l for v in where.values()) and token in l)
    column = text.splitlines()[line - 1].rindex(token) + 1
    assert (d.code, d.span.line, d.span.column) == (code, line, column)
    if help_line is not None:
        assert d.help == help_line


def test_a_power_at_zero_speed_is_a_division_by_zero() -> None:
    # T = P / w has no value at w = 0: the error spans the whole drive line
    (d,) = errors(text_of(analyze="drive a = 0rpm, 5kW"))
    assert (d.code, d.span.line, d.span.text) == ("division-by-zero", 10, "drive a = 0rpm, 5kW")


def test_a_member_listed_twice_is_reported_at_the_repeat() -> None:
    text = text_of(analyze="\n        inputs a, a")
    found = [(d.code, d.span.line, d.span.column) for d in errors(text)]
    assert ("duplicate-member", 11, 19) in found     # the second `a` of `inputs a, a`


def test_a_bevel_mesh_defaults_to_square_axes() -> None:
    compilation = compile_text(text_of(mesh="(kind = bevel)"))
    assert not compilation.diagnostics.has_errors
    assert compilation.model.trains[0].meshes[0].shaft_angle == sympy.pi / 2


@pytest.mark.parametrize("values,second", [("100rpm, 200rpm", "200rpm"), ("5N*m, 7N*m", "7N*m"),
                                           ("1kW, 2kW", "2kW")])
def test_a_second_speed_in_a_drive_is_an_error(values: str, second: str) -> None:
    """It was dropped with the whole drive and no diagnostic: the report then had no torques."""
    found = errors(text_of(analyze=f"drive a = {values}"))
    assert [(d.code, d.span.line, d.span.text) for d in found] == [("drive-value-twice", 10, second)]


def test_a_mesh_names_a_body_with_one_gear_or_the_ground() -> None:
    """`mesh hub -- b` with `body hub { gear g (teeth = 20) }`: the body's only gear meshes;
    `mesh frame -- b`: the ground has no teeth, a mesh-not-gear error at `frame` (line 7,
    column 10)."""
    base = ("train t {\n    module 2mm\n    ground frame\n    body hub { gear g (teeth = 20) }\n"
            "    gear b (teeth = 40)\n    revolute hub, b -> frame\n    MESH\n}\n")
    through_body = compile_text(base.replace("MESH", "mesh hub -- b"), "m.gear")
    assert through_body.model is not None and not through_body.diagnostics.has_errors
    assert [(m.a, m.b) for m in through_body.model.trains[0].meshes] == [("g", "b")]
    ground = compile_text(base.replace("MESH", "mesh frame -- b"), "m.gear")
    assert [(d.code, d.message, d.span.line, d.span.column) for d in ground.diagnostics] == [
        ("mesh-not-gear", "`frame` has no teeth, so it cannot mesh", 7, 10)]


PLANETARY = """
train t {
    module 2mm
    ground frame
    gear sun (teeth = 30)
    carrier arm
    gear planet (teeth = 21) x 3
    ring annulus (teeth = 72)
    JOINTS
    mesh sun -- planet
    mesh planet -- annulus
}
"""


@pytest.mark.parametrize("joints, help_line", [
    # the planet has no joint: name it, and both places it may turn (the help said `revolute a, b -> frame`)
    ("revolute sun, arm, annulus -> frame",
     "give `planet` a joint: `revolute planet -> frame` on a fixed axis, or `revolute planet -> arm` "
     "for a planet of `arm`"),
    # `ground` is the keyword; this train's ground is `frame` (the help said `carrier ground`)
    ("revolute sun, arm, annulus -> ground\n    revolute planet -> arm",
     "this train's ground is named `frame` (`ground frame`): write `frame`"),
])
def test_a_missing_or_misnamed_joint_gets_a_help_with_the_trains_own_names(joints: str, help_line: str) -> None:
    text = PLANETARY.replace("JOINTS", joints)
    assert errors(text)[0].help == help_line
    fixed = text.replace("revolute sun, arm, annulus -> frame", "revolute sun, arm, annulus -> frame\n    "
                         "revolute planet -> arm").replace("-> ground", "-> frame")
    assert not errors(fixed)


@pytest.mark.parametrize("angle", ["0deg", "180deg", "-90deg", "200deg"])
def test_a_shaft_angle_outside_0_to_180_degrees_is_out_of_range(angle: str) -> None:
    # was an internal error at 0 and 180 deg (r / sin(delta) with delta = 0), silent at -90
    (d,) = errors(text_of(mesh=f"(kind = bevel, shaft_angle = {angle})"))
    assert (d.code, d.span.text) == ("value-out-of-range", angle)
    assert "`shaft_angle = 90deg`" in d.help


def test_a_shaft_angle_on_parallel_axes_is_said_to_be_unused() -> None:
    compilation = compile_text(text_of(mesh="(shaft_angle = 90deg)"))
    assert not compilation.diagnostics.has_errors
    (d,) = [d for d in compilation.diagnostics if d.code == "shaft-angle-ignored"]
    assert d.message == "a `shaft_angle` on an external mesh is not used: its axes are parallel"
    assert compilation.model.trains[0].meshes[0].shaft_angle is None
    # with the kind it asks for, the angle is the bevel's and nothing is said
    bevel = compile_text(text_of(mesh="(kind = bevel, shaft_angle = 60deg)"))
    assert "shaft-angle-ignored" not in [d.code for d in bevel.diagnostics]
    assert bevel.model.trains[0].meshes[0].shaft_angle == sympy.pi / 3
