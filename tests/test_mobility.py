"""Mobility: Grübler's count (Eq. 1.2, 1.19) and the rank count, against numpy's SVD."""

from __future__ import annotations

import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

import modelkit
import numeric
from gearlang.analysis.kinematics.graph import build_graph
from gearlang.analysis.kinematics.closure import Closure
from gearlang.analysis.kinematics.mobility import grubler, mobility


def _mobility(kit: modelkit.TrainKit):
    graph = build_graph(kit.build())
    return mobility(graph, Closure(graph))


def test_three_link_pair_has_mobility_one():
    kit = modelkit.TrainKit()
    kit.gear("g2", 20).gear("g3", 40).revolute("g2", "g3").mesh("g2", "g3")
    mob, diags = _mobility(kit)
    # n = 3, k = 3 (two revolutes, one mesh), sum f = 1 + 1 + 2: M = 3(3 - 3 - 1) + 4 = 1
    assert (mob.grubler, mob.effective, mob.redundant_constraints) == (1, 1, 0)
    assert not diags


def test_planetary_eq_1_19():
    mob, _ = _mobility(modelkit.planetary())
    # M = 3(5 - 6 - 1) + (1 + 1 + 1 + 1 + 2 + 2) = 2 (Eq. 1.19)
    assert (mob.links, mob.pairs, mob.freedoms) == (5, 6, 8)
    assert mob.grubler == 2 and mob.effective == 2


def test_identical_planets_are_redundant_not_errors():
    for k in (2, 3, 4, 5):
        mob, diags = _mobility(modelkit.planetary(planets=k))
        assert mob.grubler == 3 - k
        assert mob.effective == 2
        assert mob.redundant_constraints == k - 1
        assert [d.code for d in diags] == ["redundant-constraints"]
        assert diags[0].severity.value == "note"


def test_symbolic_planet_count_analyses_one_representative():
    kit = modelkit.TrainKit()
    n = kit.param("n")
    kit2 = modelkit.planetary(planets=n)
    kit2.params.update(kit.params)
    graph = build_graph(kit2.build())
    assert graph.copies["planet"] == ["planet"]
    m, *_ = grubler(graph)
    assert sympy.simplify(m - (3 - n)) == 0
    mob, diags = mobility(graph, Closure(graph))
    assert mob.effective == 2
    assert "symbolic-planet-count" in [d.code for d in diags]


def test_planet_spinning_unmeshed_is_an_idle_freedom():
    kit = modelkit.planetary()
    kit.gear("loose", 17).revolute("loose", base="arm")
    mob, diags = _mobility(kit)
    assert mob.effective == 3 and mob.idle == 1
    assert "under-constrained" in [d.code for d in diags]


def test_locked_triangle_is_over_constrained():
    kit = modelkit.TrainKit()
    kit.gear("a", 20).gear("b", 30).gear("c", 40).revolute("a", "b", "c")
    kit.mesh("a", "b").mesh("b", "c").mesh("c", "a")
    mob, diags = _mobility(kit)
    assert mob.effective == 0
    error = next(d for d in diags if d.code == "over-constrained")
    assert error.severity.value == "error" and error.labels


@st.composite
def random_planetaries(draw):
    """1-3 coaxial planetary sets, random teeth and planets, random joins and holds."""
    kit = modelkit.TrainKit("random")
    sets = draw(st.integers(1, 3))
    members = []
    for i in range(sets):
        ns, np_ = draw(st.integers(12, 40)), draw(st.integers(12, 30))
        kit.gear(f"s{i}", ns).carrier(f"a{i}").gear(f"p{i}", np_, count=draw(st.integers(1, 3)))
        kit.ring(f"r{i}", ns + 2 * np_).revolute(f"s{i}", f"a{i}", f"r{i}")
        kit.revolute(f"p{i}", base=f"a{i}").mesh(f"s{i}", f"p{i}").mesh(f"p{i}", f"r{i}")
        members += [f"s{i}", f"a{i}", f"r{i}"]
    for _ in range(draw(st.integers(0, sets))):
        x, y = draw(st.sampled_from(members)), draw(st.sampled_from(members))
        if x[1:] != y[1:]:
            kit.join(x, y)
    held = draw(st.lists(st.sampled_from(members), max_size=2, unique=True))
    return kit, held


@settings(max_examples=40, deadline=None)
@given(random_planetaries())
def test_rank_mobility_equals_numeric_null_space(case):
    kit, held = case
    train = kit.build()
    graph = build_graph(train)
    sol = Closure(graph).eliminate(held=held)
    assert sol.mobility == numeric.mobility(train, held=held)


def test_locked_part_of_a_train_is_over_constrained():
    """A locked triangle beside a free pair: the train moves, the triangle cannot."""
    kit = modelkit.TrainKit()
    kit.gear("a", 20).gear("b", 30).gear("c", 40).gear("d", 20).gear("e", 25)
    kit.revolute("a", "b", "c", "d", "e")
    kit.mesh("a", "b").mesh("b", "c").mesh("c", "a").mesh("d", "e")
    mob, diags = _mobility(kit)
    assert mob.effective == 1
    error = next(d for d in diags if d.code == "over-constrained")
    assert "`a`" in error.message and "`d`" not in error.message


def test_a_gear_that_happens_to_stand_still_is_not_locked():
    """Issue 11 (1): `a` is fixed, the arm drives `b` and `c` round it. Willis relative to the
    arm, N_a (w_a - w_arm) = -N_b (w_b - w_arm) and N_b (w_b - w_arm) = -N_c (w_c - w_arm),
    give w_c = w_arm (1 - N_a/N_c) = 0 for N_a = N_c = 20: `c` stands still although it
    turns relative to its carrier. Mobility 1 (numpy's rank agrees), no `over-constrained`."""
    kit = modelkit.TrainKit()
    kit.carrier("arm").gear("a", 20).gear("b", 20).gear("c", 20)
    kit.revolute("arm", "a").join("a", "frame").revolute("b", "c", base="arm")
    kit.mesh("a", "b").mesh("b", "c")
    mob, diags = _mobility(kit)
    assert mob.effective == 1 == numeric.mobility(kit.build())
    assert "over-constrained" not in [d.code for d in diags]


def test_a_gear_locked_on_its_carrier_is_over_constrained():
    """The same carrier with a third gear meshing both `b` and `c` on the arm: the triangle
    b, c, d locks on the arm (relative speeds zero), while the arm still turns: rank, not
    a zero absolute speed, says so."""
    kit = modelkit.TrainKit()
    kit.carrier("arm").gear("a", 20).gear("b", 20).gear("c", 30).gear("d", 40)
    kit.revolute("arm", "a").join("a", "frame").revolute("b", "c", "d", base="arm")
    kit.mesh("b", "c").mesh("c", "d").mesh("d", "b")
    mob, diags = _mobility(kit)
    assert mob.effective == 1 == numeric.mobility(kit.build())
    error = next(d for d in diags if d.code == "over-constrained")
    assert "`b`" in error.message


def test_symbolic_planet_count_is_counted_in_links_pairs_and_freedoms():
    """Issue 11 (23): with n planets, Eq. 1.2 counts frame, sun, arm, annulus and n planets
    (n + 4 links); 3 revolutes on the frame, n on the arm and 2n meshes (3n + 3 pairs);
    freedoms 3 + n + 2*2n = 5n + 3; so M = 3(n + 4 - 3n - 3 - 1) + 5n + 3 = 3 - n. The
    counts were 0 while the count was symbolic."""
    from gearlang.report.json_out import train_json
    from gearlang.analysis.api import analyze_train

    kit = modelkit.planetary(planets=sympy.Symbol("n", positive=True))
    n = kit.param("n")
    graph = build_graph(kit.build())
    mob, _ = mobility(graph, Closure(graph))
    assert (sympy.expand(mob.links - (n + 4)), sympy.expand(mob.pairs - (3 * n + 3)),
            sympy.expand(mob.freedoms - (5 * n + 3))) == (0, 0, 0)
    assert sympy.expand(3 * (mob.links - mob.pairs - 1) + mob.freedoms - mob.grubler) == 0
    ta = analyze_train(kit.build())
    counted = train_json(ta)["mobility"]
    assert (counted["links"], counted["pairs"], counted["freedoms"]) == ("n + 4", "3*n + 3", "5*n + 3")
    from gearlang.report.sections.train import mobility_section
    from gearlang.report.render.text import render_text
    from gearlang.report.derivation import Derivation

    document = Derivation("t")
    document.add(mobility_section(ta))
    text = " ".join(render_text(document).split())
    assert "3((n + 4) - (3*n + 3) - 1) + (5*n + 3) = 3 - n" in text



def test_a_join_of_k_members_is_k_minus_1_pairs():
    """Shaft `s` on the frame with gears `g1`, `g2` joined to it (one join of 3 members:
    k - 1 = 2 pairs), `g3` and `g4` on the frame meshing them. By hand: n = 6, k = 3
    revolutes + 2 + 2 meshes = 7, F = 3 + 2 * 2 = 7, M = 3(6 - 7 - 1) + 7 = 1 (Eq. 1.2),
    and one free speed truly (w_3 = -N1/N3 w_s, w_4 = -N2/N4 w_s): nothing redundant."""
    kit = modelkit.TrainKit()
    kit.shaft("s").gear("g1", 20).gear("g2", 30).gear("g3", 40).gear("g4", 45)
    kit.revolute("s", "g3", "g4").join("s", "g1", "g2").mesh("g1", "g3").mesh("g2", "g4")
    mob, diags = _mobility(kit)
    assert (mob.links, mob.pairs, mob.freedoms) == (6, 7, 7)
    assert (mob.grubler, mob.effective, mob.redundant_constraints) == (1, 1, 0)
    assert mob.effective == numeric.mobility(kit.build())


def test_simpson_counts_its_three_member_join_as_two_pairs():
    """modelkit.simpson by hand: links n = 14 (case, input, output, sun, two carriers, two
    rings, 3 + 3 planets); revolutes 13 (input, output, sun, both carriers, both rings on the
    case; 6 planets on their carriers); meshes 12; `join front_carrier, rear_ring, output`:
    2 pairs. k = 13 + 2 + 12 = 27, F = 13 + 2 * 12 = 37, M = 3(14 - 27 - 1) + 37 = -5.
    Nothing engaged: sun, output (= front carrier = rear ring), rear carrier and front ring
    under two Willis equations leave 2 free speeds, the unconnected input 1: 3, so 8
    redundant (the join counted as 3 pairs would give -8 and 11)."""
    mob, _ = _mobility(modelkit.simpson())
    assert (mob.links, mob.pairs, mob.freedoms) == (14, 27, 37)
    assert (mob.grubler, mob.effective, mob.redundant_constraints) == (-5, 3, 8)


def test_a_train_with_nothing_free_to_move_says_so_not_that_meshes_lock() -> None:
    """No mesh at all: the message blamed "its meshes". One member joined to the ground, or
    none: Grübler gives 3(n - 1) - 2 j1 = 0 for n = 1 (Eq. 1.2), nothing moves."""
    from gearlang.analysis.api import analyze
    for body, name in (("", "NAME"), ("    gear a (teeth = 20)\n    join a, frame\n", "a")):
        result = analyze(f"train t {{\n    ground frame\n{body}}}\n")
        (d,) = [d for d in result.diagnostics if d.code == "over-constrained"]
        assert d.message == "train `t` cannot move: no member turns or slides relative to `frame`"
        assert d.help.endswith(f"`revolute {name} -> frame`")
