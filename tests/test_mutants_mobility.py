"""Tests that kill mutmut's survivors in analysis/kinematics/mobility.py (docs/reliability.md,
mutation testing): Grübler's count of joins (a join of j members is j - 1 pairs of f = 0,
Eq. 1.2), counted here by hand for two- and three-member joins."""

from __future__ import annotations

from gearlang.analysis.kinematics.closure import Closure
from gearlang.analysis.kinematics.graph import build_graph
from gearlang.analysis.kinematics.mobility import grubler, mobility
from gearlang.frontend import compile_text


def _graph(body: str):
    compilation = compile_text("train t {\n    module 1mm\n    ground frame\n" + body + "\n}\n", "<mob>")
    assert compilation.model is not None, [d.message for d in compilation.diagnostics]
    return build_graph(compilation.model.trains[0])


def test_compound_join_counts_one_pair() -> None:
    """a (20) -- b (40), c (15) joined to b, c -- d (45); revolutes a, b, d. By hand:
    n = 5 links, k = 3 revolutes + 2 meshes + 1 join pair = 6, sum f = 3 + 2*2 + 0 = 7,
    M = 3 (5 - 6 - 1) + 7 = 1, the true mobility, nothing redundant."""
    graph = _graph("""    gear a (teeth = 20); gear b (teeth = 40); gear c (teeth = 15); gear d (teeth = 45)
    revolute a, b, d -> frame
    join b, c
    mesh a -- b
    mesh c -- d""")
    assert grubler(graph) == (1, 5, 6, 7)
    mob, _ = mobility(graph, Closure(graph))
    assert (mob.effective, mob.redundant_constraints) == (1, 0)


def test_three_member_join_counts_two_pairs() -> None:
    """A triple cluster b + c + e on one revolute, meshing a, d and f. By hand: n = 7, k = 4
    revolutes + 3 meshes + 2 join pairs = 9, sum f = 4 + 6 = 10, M = 3 (7 - 9 - 1) + 10 = 1."""
    graph = _graph("""    gear a (teeth = 20); gear b (teeth = 40); gear c (teeth = 15); gear d (teeth = 45)
    gear e (teeth = 18); gear f (teeth = 36)
    revolute a, b, d, f -> frame
    join b, c, e
    mesh a -- b
    mesh c -- d
    mesh e -- f""")
    assert grubler(graph) == (1, 7, 9, 10)
    mob, _ = mobility(graph, Closure(graph))
    assert (mob.effective, mob.redundant_constraints) == (1, 0)


def test_joins_after_the_joints_add_to_the_count() -> None:
    """Two separate compound joins beside four revolutes: the join pairs add to the revolute
    count (k = 4 + 2 + 3 meshes = 9, not reset and not subtracted); n = 7, sum f = 4 + 6 = 10,
    M = 3 (7 - 9 - 1) + 10 = 1."""
    graph = _graph("""    gear a (teeth = 20); gear b (teeth = 40); gear c (teeth = 15); gear d (teeth = 45)
    gear e (teeth = 18); gear f (teeth = 36)
    revolute a, b, d, f -> frame
    join b, c
    join d, e
    mesh a -- b
    mesh c -- d
    mesh e -- f""")
    assert grubler(graph) == (1, 7, 9, 10)


def test_a_gear_meshing_a_welded_gear_is_locked_after_it() -> None:
    """s is joined to the frame (fixed by the spec, not locked), t meshes it: by hand
    N_t w_t = -N_s w_s = 0 in every motion, so t cannot turn, while the a -- b pair keeps
    the train's mobility 1. The welded s, met first, must not end the search for locks."""
    graph = _graph("""    gear s (teeth = 30); gear t (teeth = 20); gear a (teeth = 20); gear b (teeth = 40)
    revolute s, t, a, b -> frame
    join s, frame
    mesh s -- t
    mesh a -- b""")
    mob, diags = mobility(graph, Closure(graph))
    assert mob.effective == 1
    locked = [d for d in diags if d.code == "over-constrained"]
    assert len(locked) == 1 and "`t`" in locked[0].message and "`s`" not in locked[0].message


def test_identical_planets_are_named_in_the_redundancy_note() -> None:
    """Three planets (30/21/72): by hand n = 7, k = 3 + 3 revolutes + 6 meshes = 12,
    sum f = 6 + 12 = 18, M = 3 (7 - 12 - 1) + 18 = 0, true mobility 2: 2 redundant, the
    2 extra planets. The note says so in its message, its notes and the Mobility notes."""
    import modelkit

    graph = build_graph(modelkit.planetary(planets=3).build())
    mob, diags = mobility(graph, Closure(graph))
    assert (mob.grubler, mob.effective, mob.redundant_constraints) == (0, 2, 2)
    note = next(d for d in diags if d.code == "redundant-constraints")
    assert note.message == ("train `egt` has 2 redundant constraint(s): Grübler's count "
                            "(Eq. 1.2) gives 0, its true mobility is 2")
    share = "the 3 identical `planet` share the load, 2 of them redundant"
    assert note.notes == (share,)
    assert note.span is not None
    assert mob.notes == ("Grübler's count (Eq. 1.2) gives 0, the velocity constraints leave 2: "
                         "2 constraint(s) are redundant; " + share,)


def test_symbolic_count_note_and_lock_labels_carry_text_and_place() -> None:
    """A symbolic planet count is noted with its text at the planet; a locked triangle's
    error labels its meshes (each with a span and the words of the lock)."""
    import modelkit

    graph = build_graph(modelkit.planetary(planets=sympy_symbol("K")).build())
    _, diags = mobility(graph, Closure(graph))
    note = next(d for d in diags if d.code == "symbolic-planet-count")
    assert note.message == ("`planet` has a symbolic count `K`: one representative is analysed; "
                            "identical planets add only redundant constraints")
    assert note.span is not None
    graph = _graph("""    gear a (teeth = 20); gear b (teeth = 30); gear c (teeth = 40)
    revolute a, b, c -> frame
    mesh a -- b
    mesh b -- c
    mesh c -- a""")
    mob, diags = mobility(graph, Closure(graph))
    assert mob.effective == 0
    error = next(d for d in diags if d.code == "over-constrained")
    assert error.message == "train `t` cannot move: its meshes lock every member"
    assert error.labels and all(label.span is not None and label.message ==
                                "this mesh closes a circuit that locks" for label in error.labels)


def sympy_symbol(name: str):
    import sympy

    return sympy.Symbol(name, positive=True, integer=True)
