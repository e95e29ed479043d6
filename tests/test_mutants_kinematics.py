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


def test_a_ring_welded_to_the_ground_still_has_the_arm_as_its_meshes_carrier() -> None:
    """`join ring, frame` holds the ring without a joint of its own, so its axis is the
    ground's; written ring first (`mesh ring -- planet`), the planet's axis is fixed in the
    arm, which turns in the ground: the arm holds both axes (the transfer vertex, seed §1.4)."""
    from gearlang.analysis.kinematics.graph import build_graph
    from gearlang.frontend import compile_text

    compilation = compile_text("""train t {
    module 1mm
    ground frame
    gear sun (teeth = 24)
    carrier arm
    gear planet (teeth = 18)
    ring ring (teeth = 60)
    revolute sun, arm -> frame
    join ring, frame
    revolute planet -> arm
    mesh sun -- planet
    mesh ring -- planet
}
""", "t.gear")
    assert compilation.model is not None and not compilation.diagnostics.has_errors
    graph = build_graph(compilation.model.trains[0])
    assert {edge.name: edge.carrier for edge in graph.meshes} == {"sun--planet": "arm", "ring--planet": "arm"}
    assert graph.diagnostics == []


def test_the_speed_relation_of_three_members_leaves_out_a_speed_it_does_not_hold() -> None:
    """A planetary (sun 24, planet 18, ring 60) with an idler of 48 teeth meshing the sun on
    a fixed axis: the main members are sun, arm, idler (declaration order), and with sun and
    arm as the inputs the idler's speed is w_idler = -24/48 w_sun (Eq. 1.1), so the relation
    cleared of fractions (Eq. 1.23c) is w_sun + 2 w_idler = 0, with no arm term."""
    result = analyze("""train t {
    module 1mm
    ground frame
    gear sun (teeth = 24)
    carrier arm
    gear idler (teeth = 48)
    gear planet (teeth = 18)
    ring ring (teeth = 60)
    revolute sun, arm, idler, ring -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- ring
    mesh sun -- idler
}
""")
    relation = result.trains[0].speed_relation
    assert relation is not None
    assert sympy.expand(relation - (speed_symbol("sun") + 2 * speed_symbol("idler"))) == 0


def test_a_planet_count_given_by_a_param_expands_into_that_many_planets() -> None:
    """`x n` with `param n = 3`: the graph binds the param before it expands the array, so
    three planets mesh the sun and the ring (sun 24 + ring 60 = 84 = 28 * 3, Eq. 1.28), and
    the count is not taken for a symbolic one."""
    from gearlang.analysis.kinematics.graph import build_graph
    from gearlang.frontend import compile_text

    compilation = compile_text("""param n = 3 "planets"
train t {
    module 1mm
    ground frame
    gear sun (teeth = 24)
    carrier arm
    gear planet (teeth = 18) x n
    ring ring (teeth = 60)
    revolute sun, arm, ring -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- ring
}
""", "t.gear")
    assert compilation.model is not None and not compilation.diagnostics.has_errors
    graph = build_graph(compilation.model.trains[0])
    assert graph.copies["planet"] == ["planet[1]", "planet[2]", "planet[3]"]
    assert len(graph.meshes) == 6


def test_an_under_constrained_block_names_a_main_member_to_hold() -> None:
    """A planetary (mobility 2, Eq. 1.2) whose arm is joined to a shaft declared after it,
    driven at the sun alone: the freedom left is named by a main member, a body jointed to
    the ground (the arm; seed Table 1.3), never by the planet, which cannot be held."""
    result = analyze("""train t {
    module 1mm
    ground frame
    gear sun (teeth = 24)
    carrier arm
    gear planet (teeth = 18)
    ring ring (teeth = 60)
    shaft hub
    revolute sun, arm, ring -> frame
    revolute planet -> arm
    join arm, hub
    mesh sun -- planet
    mesh planet -- ring
    analyze { input sun  output ring }
}
""")
    (found,) = [d for d in result.diagnostics if d.code == "under-constrained"]
    assert found.message == ("`ring` does not follow from `sun` alone: the train has mobility 2 "
                             "here; hold or drive `arm`")
    assert found.span is not None and found.span.line == 14


def test_states_no_block_asks_about_are_taken_on_the_input_and_output_shafts() -> None:
    """examples/simpson_3speed.gear without its analyze block and requires: each state is
    still taken from the `input` shaft to the `output` shaft. By hand with k = N_r/N_s =
    72/30 = 12/5 and Willis' w_s = (1 + k) w_c - k w_r (Eq. 1.23) on each set (front ring
    in, front carrier = rear ring = out): first (rear carrier held) g = k/(1 + 2k) = 12/29,
    second (sun held) k/(1 + k) = 12/17, third (locked) 1, reverse (sun in, rear carrier
    held, w_s = -k w_out) -1/k = -5/12."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "examples" / "simpson_3speed.gear").read_text()
    text = re.sub(r"\n\s*require [^\n]*", "", re.sub(r"\n\s*analyze \{[^}]*\}", "", text))
    result = analyze(text, "simpson.gear")
    k = R(12, 5)
    expected = {"first": k / (1 + 2 * k), "second": k / (1 + k), "third": 1, "reverse": -1 / k}
    states = {s.name: s for s in result.trains[0].states}
    assert set(states) == set(expected)
    for name, g in expected.items():
        state = states[name]
        assert (state.input, state.output, state.mobility) == ("input", "output", 1), name
        assert state.ratio is not None and state.ratio.g == g, name
