"""Tests that kill surviving mutants of analysis/kinematics (docs/reliability.md, mutation
testing), each against a value worked by hand from the textbook's equations."""

from __future__ import annotations

import sympy

from gearlang.analysis.api import analyze
from gearlang.analysis.result import speed_symbol

R = sympy.Rational
MM = R(1, 1000)


def test_pitch_point_velocity_off_the_x_axis() -> None:
    """tests/test_instant_centers.py's OFF_AXIS train: b (40 teeth, module 2) at (60, 0) mm
    meshes c (30) at (60, 70) mm, so the pitch point is (60, 40) mm and the mesh normal of
    Eq. 1.20-1.22 is (-1, 0) (the line of centres b -> c turned by 90 deg). By hand,
    v = w x (P - centre): from b, w_b (-40, 0) mm, 40 mm w_b along the normal; from c,
    w_c (30, 0) mm, -30 mm w_c; |P| = sqrt(60^2 + 40^2) = 20 sqrt(13) mm."""
    result = analyze("""
train t {
    module 2mm
    ground frame
    gear a (teeth = 20); gear b (teeth = 40); gear c (teeth = 30)
    revolute a -> frame
    revolute b -> frame at 60mm
    revolute c -> frame at (60mm, 70mm)
    mesh a -- b
    mesh b -- c
    analyze { input a  output c }
}
""")
    point = next(p for p in result.train().pitch_points if p.mesh == "b--c")
    assert point.point == (60 * MM, 40 * MM)
    assert sympy.expand(point.velocity - 40 * MM * speed_symbol("b")) == 0
    assert sympy.expand(point.velocity_b + 30 * MM * speed_symbol("c")) == 0
    assert sympy.simplify(point.radius - 20 * sympy.sqrt(13) * MM) == 0


def test_each_states_torques_sum_to_zero_and_say_so() -> None:
    """A state of a box whose housing takes no reaction (a brake is one of the members): the
    input, output and brake torques sum to zero (Eq. 1.25), so the state's relation is that
    sum. Kills statics.state_torques #30 (the relation dropped)."""
    import sympy as sp

    from gearlang.analysis.api import analyze
    from gearlang.analysis.kinematics.statics import torque_symbol

    root = __import__("pathlib").Path(__file__).resolve().parent.parent
    result = analyze((root / "examples" / "simpson_3speed.gear").read_text(), "simpson_3speed.gear")
    stated = [tr for tr in result.trains[0].torque_relations if tr.state is not None]
    assert len(stated) >= 3                      # first, second, third (and reverse)
    for tr in stated:
        values = {m: t for m, t in tr.torques.items()}
        assert sp.cancel(sp.Add(*values.values())) == 0, tr.state   # Eq. 1.25, from the torques themselves
        assert tr.sum_zero and tr.relation == sp.Add(*[torque_symbol(m) for m in values]), tr.state
