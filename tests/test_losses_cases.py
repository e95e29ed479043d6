"""Cases of the losses room (gearlang/analysis/losses) that tests/test_efficiency.py leaves
out: a free param as a mesh's efficiency or friction, eta = 1 - mu H_V against H_V worked
out here from the path of contact (ISO/TR 14179-2), an input joined to its output, a drive
that puts no power in, and a lossy mesh of a kind outside the power flow (bevel)."""

from __future__ import annotations

import math

import pytest
import sympy

from gearlang.analysis.api import analyze

PAIR = """
{params}
train t {{
    module 2mm
    ground frame
    gear a (teeth = 20)
    gear b (teeth = 40)
    revolute a, b -> frame
    mesh a -- b ({attr})
    analyze {{ input a  output b {drive} }}
}}
"""
MESH_LINE = 9


def located(d) -> tuple[str, str, int, int]:
    return (d.code, d.severity.value, d.span.line, d.span.column)


@pytest.mark.parametrize("param, attr, help_line", [
    ("eta", "efficiency = eta", "give the param a value, e.g. `param eta = 0.98`"),
    ("mu", "friction = mu", "give the param a value, e.g. `param mu = 0.05` with `friction = mu`"),
])
def test_a_free_loss_param_is_a_warning_and_no_efficiency(param: str, attr: str, help_line: str) -> None:
    result = analyze(PAIR.format(params=f"param {param}", attr=attr, drive=""))
    (d,) = [d for d in result.diagnostics if d.code == "loss-needs-value"]
    assert located(d) == ("loss-needs-value", "warning", MESH_LINE, 5)
    assert d.help == help_line
    assert result.trains[0].efficiency == []


def hand_loss_factor(m: float, z1: int, z2: int, alpha: float) -> float:
    """H_V = pi (1/z1 + 1/z2)(1 - eps_a + eps_1^2 + eps_2^2) of a standard external pair
    (addendum m): eps_i is gear i's tip-to-pitch-point length on the line of action,
    sqrt(ra^2 - rb^2) - r sin(alpha), over the base pitch pi m cos(alpha)."""
    base_pitch = math.pi * m * math.cos(alpha)
    eps = []
    for z in (z1, z2):
        r = m * z / 2
        eps.append((math.sqrt((r + m) ** 2 - (r * math.cos(alpha)) ** 2) - r * math.sin(alpha)) / base_pitch)
    return math.pi * (1 / z1 + 1 / z2) * (1 - sum(eps) + eps[0] ** 2 + eps[1] ** 2)


def test_friction_gives_one_minus_mu_times_the_loss_factor() -> None:
    h_v = hand_loss_factor(2.0, 20, 40, math.radians(20))
    assert 0.1 < h_v < 0.3
    result = analyze(PAIR.format(params="", attr="friction = 0.05", drive=""))
    (setting,) = result.trains[0].efficiency
    assert float(setting.efficiency) == pytest.approx(1 - 0.05 * h_v, rel=1e-9)


JOINED = """
train t {
    module 2mm
    ground frame
    shaft s
    gear a (teeth = 20)
    gear b (teeth = 40)
    revolute s, b -> frame
    join s, a
    mesh a -- b (efficiency = 0.98)
    analyze { input a  output s }
}
"""


def test_an_input_joined_to_its_output_loses_nothing() -> None:
    # a and s are one body: 1 rad/s and 1 N*m in (per unit), -1 N*m out, eta exactly 1
    (setting,) = analyze(JOINED).trains[0].efficiency
    assert (setting.efficiency, setting.heat, setting.output_torque) == (1, 0, -1)
    assert setting.notes == ("the input turns the output directly: no mesh loses power",)


def test_a_drive_that_puts_no_power_in_has_no_efficiency() -> None:
    # T w = (-1 N*m)(100 rpm) < 0: the "input" takes power, so there is no efficiency to give
    result = analyze(PAIR.format(params="", attr="efficiency = 0.98", drive="drive a = 100rpm, -1N*m"))
    (setting,) = result.trains[0].efficiency
    assert setting.efficiency is None and setting.self_locking is False
    assert setting.input_power == -100 * sympy.pi / 30
    assert setting.notes[-1].startswith("the drive puts no power in (T w <= 0): the power flows from `b` into `a`")
    # from a's side the mesh's "loss" would be negative (0.02 x -10.47 W = -0.21 W): none is given
    assert setting.meshes == () and setting.heat is None
    assert setting.output_speed == sympy.Rational(-1, 2) * setting.input_speed   # 20 drives 40, by hand


def test_a_lossy_bevel_mesh_is_outside_the_power_flow() -> None:
    result = analyze(PAIR.format(params="", attr="kind = bevel, shaft_angle = 90deg, efficiency = 0.98",
                                 drive=""))
    assert result.trains[0].efficiency == []
    (d,) = [d for d in result.diagnostics if d.code == "no-efficiency"]
    assert (d.code, d.severity.value, d.span.line) == ("no-efficiency", "note", MESH_LINE + 1)
    assert "`a--b` has losses but its kind is not in the power flow yet" in d.message
    # the help is about the kind, not about param values (it said "give every param a value")
    assert "external, internal and worm meshes only" in d.help and "param" not in d.help


def test_a_bevel_mesh_with_friction_is_told_the_kind_is_outside_the_loss_model() -> None:
    """The pair has its geometry (a module is set): the help must not ask for one."""
    result = analyze(PAIR.format(params="", attr="kind = bevel, shaft_angle = 90deg, friction = 0.05",
                                 drive=""))
    assert result.trains[0].efficiency == []
    (d,) = [d for d in result.diagnostics if d.code == "friction-needs-geometry"]
    assert located(d)[:3] == ("friction-needs-geometry", "warning", MESH_LINE)
    assert "is a bevel mesh" in d.message and "module" not in d.help
    assert "external, internal and worm meshes only" in d.help


def test_free_tooth_counts_are_told_to_take_values() -> None:
    text = PAIR.format(params='param Nb "teeth"', attr="efficiency = 0.98", drive="").replace(
        "gear b (teeth = 40)", "gear b (teeth = Nb)")
    (d,) = [d for d in analyze(text).diagnostics if d.code == "no-efficiency"]
    assert "the tooth counts need values" in d.message
    assert d.help == "give every tooth count's param a value, e.g. `param Nb = 30`"   # the spec's own param


def test_a_pair_without_a_module_is_asked_for_one() -> None:
    """No module: no path of contact, so no H_V; the help asks for the module (or eta)."""
    text = PAIR.format(params="", attr="friction = 0.05", drive="").replace("    module 2mm\n", "")
    (d,) = [d for d in analyze(text).diagnostics if d.code == "friction-needs-geometry"]
    assert located(d)[:3] == ("friction-needs-geometry", "warning", MESH_LINE - 1)
    assert "no path of contact" in d.message and "`module 2mm`" in d.help


BEVEL_THEN_SPUR = """
train t {
    module 2mm
    ground frame
    body shaft_x { gear x (teeth = 20) }
    body shaft_y { gear y1 (teeth = 40); gear y2 (teeth = 20) }
    body shaft_z { gear z (teeth = 40) }
    revolute shaft_x, shaft_y, shaft_z -> frame
    mesh x -- y1 (kind = bevel, shaft_angle = 90deg)
    mesh y2 -- z (efficiency = 0.98)
    analyze { input shaft_x  output shaft_z }
}
"""


def test_a_lossless_bevel_stage_is_named_as_what_stops_the_efficiency() -> None:
    # the ratio is there (20/40 twice: 1/4 in size), but the power flow models no bevel
    # mesh, so it cannot carry the power from x to z; it said "the input or output is not
    # geared to the meshes", which a geared train is
    result = analyze(BEVEL_THEN_SPUR)
    (d,) = [d for d in result.diagnostics if d.code == "no-efficiency"]
    assert "the power passes `x--y1`, whose kind is not in the power flow yet" in d.message
    assert "not bevel" in (d.help or "")
    assert abs(result.trains[0].ratios[0].g_symbolic) == sympy.Rational(1, 4)


def test_a_block_asking_for_efficiency_without_a_setting_says_how_to_name_one() -> None:
    spec = PAIR.format(params="", attr="efficiency = 0.9", drive="")
    asked = spec.replace("analyze { input a  output b  }", "analyze { input a  tables efficiency }")
    assert asked != spec
    result = analyze(asked)
    (d,) = [d for d in result.diagnostics if d.code == "no-efficiency"]
    assert d.message.startswith("block 1 asks for the efficiency table, but an efficiency is of one input")
    suggested = d.help.split("`")[1]
    assert suggested == "analyze { input a  output b  tables efficiency }"
    # the help's block, pasted in, gives the efficiency: one mesh at 0.9
    fixed = analyze(spec.replace("analyze { input a  output b  }", suggested))
    assert [e.efficiency for e in fixed.trains[0].efficiency] == [sympy.Rational(9, 10)]
    assert not [d for d in fixed.diagnostics if d.code == "no-efficiency"]


CLUTCHED = """
train t {
    ground frame
    shaft  input, output
    gear a (teeth = 20)
    gear b (teeth = 40)
    revolute a, b, input, output -> frame
    mesh a -- b (efficiency = 0.98)
    clutch K : input -- a
    clutch L : output -- b
    states { neutral :   drive : K, L }
    analyze { input input  output output  states neutral, drive }
}
"""


def test_a_neutral_state_gets_no_efficiency_note_and_the_driving_state_its_one_mesh() -> None:
    result = analyze(CLUTCHED)
    assert [d.code for d in result.diagnostics if d.code == "no-efficiency"] == []
    (drive,) = result.trains[0].efficiency
    assert drive.state == "drive" and drive.efficiency == sympy.Rational(49, 50)   # the one mesh
