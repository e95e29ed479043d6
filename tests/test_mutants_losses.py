"""Tests that kill surviving mutants of analysis/losses (docs/reliability.md, mutation
testing), against the power balance worked by hand (seed §1.8: P = T w, the losses heat)."""

from __future__ import annotations

import sympy

from gearlang.analysis.api import analyze

R = sympy.Rational


def test_the_json_powers_of_a_driven_pair_balance() -> None:
    """a (20) drives b (40) through one mesh of efficiency 0.98, a at 3000 rpm with 10 N*m.
    By hand: w_a = 3000 * 2 pi / 60 = 100 pi rad/s, P_in = T w = 1000 pi W, P_out = 0.98
    P_in = 980 pi W, heat 20 pi W, w_b = -w_a/2 = -50 pi rad/s; the efficiency block's JSON
    gives each of them (docs/json.md, `efficiency`)."""
    result = analyze("""
train t {
    module 2mm
    ground frame
    gear a (teeth = 20); gear b (teeth = 40)
    revolute a, b -> frame
    mesh a -- b (efficiency = 0.98)
    analyze { input a  output b  drive a = 3000rpm, 10N*m }
}
""")
    assert not result.has_errors, [d.message for d in result.diagnostics]
    (efficiency,) = result.trains[0].efficiency
    data = efficiency.to_json()
    pi = sympy.pi
    expected = {"input_speed": 100 * pi, "input_torque": 10, "input_power": 1000 * pi,
                "output_speed": -50 * pi, "output_power": 980 * pi, "heat": 20 * pi,
                "efficiency": R(98, 100)}
    for key, value in expected.items():
        assert data[key]["float"] is not None, key
        assert abs(data[key]["float"] - float(value)) <= 1e-12 * abs(float(value)), key
        assert sympy.simplify(sympy.sympify(data[key]["exact"]) - value) == 0, key
    # docs/json.md: a mesh's efficiency `source` is "given", "friction" or "ideal"
    (mesh,) = data["meshes"]
    assert (mesh["mesh"], mesh["source"], mesh["driver"]) == ("a--b", "given", "a")
    # the torques the mesh puts on each body: T_a = -P_in/w_a = -10 N*m (it takes the
    # input's power), T_b = P_out/w_b = 980 pi/(-50 pi) = -98/5 N*m (it gives b the rest)
    for key, value in (("torque_a", -10), ("torque_b", R(-98, 5)), ("loss", 20 * pi),
                       ("rolling_power", 1000 * pi)):
        assert sympy.simplify(sympy.sympify(mesh[key]["exact"]) - value) == 0, key


def test_no_friction_is_an_efficiency_of_exactly_one() -> None:
    """`friction = 0`: eta = 1 - mu H_V = 1 whatever H_V is (ISO/TR 14179-2), so no heat,
    and b takes the whole 1000 pi W at -50 pi rad/s: T_b = -20 N*m."""
    result = analyze("""
train t {
    module 2mm
    ground frame
    gear a (teeth = 20); gear b (teeth = 40)
    revolute a, b -> frame
    mesh a -- b (friction = 0)
    analyze { input a  output b  drive a = 3000rpm, 10N*m }
}
""")
    assert not result.has_errors, [d.message for d in result.diagnostics]
    (efficiency,) = result.trains[0].efficiency
    assert efficiency.efficiency == 1
    (mesh,) = efficiency.to_json()["meshes"]
    assert (mesh["source"], mesh["efficiency"]["exact"], mesh["loss"]["exact"]) == ("friction", "1", "0")
    assert mesh["torque_b"]["exact"] == "-20"


def test_a_worm_drives_its_wheel_at_z1_over_z2_with_the_worm_efficiency() -> None:
    """tests/test_worm.py's reducer (z1 = 2, q = 10, z2 = 40, friction 0.05, right hand),
    the worm at 1500 rpm with 2 N*m. By hand: w_w = 50 pi rad/s, w_wheel = 50 pi * 2/40 =
    5 pi/2 rad/s; ideally T_out = -2 * 40/2 = -40 N*m; with eta = tan(gamma)/tan(gamma + rho'),
    tan(gamma) = 1/5, rho' = atan(0.05/cos 20deg) (the worm's own efficiency), -40 eta N*m."""
    import math

    result = analyze("""train reducer {
    module 4mm
    ground frame
    worm w (starts = 2, diameter_factor = 10, hand = right)
    gear wheel (teeth = 40)
    revolute w, wheel -> frame
    mesh w -- wheel (kind = worm, friction = 0.05)
    analyze { input w  output wheel  drive w = 1500rpm, 2N*m }
}
""")
    assert not result.has_errors, [d.message for d in result.diagnostics]
    (efficiency,) = result.trains[0].efficiency
    data = efficiency.to_json()
    gamma, rho = math.atan(1 / 5), math.atan(0.05 / math.cos(math.radians(20)))
    eta = math.tan(gamma) / math.tan(gamma + rho)
    assert sympy.sympify(data["output_speed"]["exact"]) == 5 * sympy.pi / 2
    assert sympy.sympify(data["ideal_output_torque"]["exact"]) == -40
    assert abs(data["output_torque"]["float"] + 40 * eta) <= 1e-12 * 40 * eta
    assert abs(data["efficiency"]["float"] - eta) <= 1e-12 * eta


def test_the_efficiency_json_has_the_fields_docs_json_lists() -> None:
    """The efficiency objects' keys are exactly the ones docs/json.md lists for them, and
    name the block they answer (train `t`, its first block, a -> b)."""
    import re
    from pathlib import Path

    docs = (Path(__file__).resolve().parents[1] / "docs" / "json.md").read_text(encoding="utf-8")
    row = next(line for line in docs.splitlines() if line.startswith("| `efficiency` |"))
    listed = re.search(r"`\{([^}]*)\}`", row).group(1)   # the first `{...}` is the object's own
    result = analyze("""
train t {
    module 2mm
    ground frame
    gear a (teeth = 20); gear b (teeth = 40)
    revolute a, b -> frame
    mesh a -- b (efficiency = 0.98)
    analyze { input a  output b }
}
""")
    (efficiency,) = result.trains[0].efficiency
    data = efficiency.to_json()
    assert sorted(data) == sorted(k.strip() for k in listed.split(","))
    assert (data["train"], data["block"], data["input"], data["output"], data["per_unit"]) == ("t", 1, "a", "b", True)
