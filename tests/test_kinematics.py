"""Closure (Willis equations) checked against hand derivations and tests/numeric.py."""

from __future__ import annotations

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

import modelkit
import numeric
from gearlang.analysis.api import analyze_train
from gearlang.analysis.kinematics.graph import build_graph
from gearlang.analysis.kinematics.closure import Closure
from gearlang.analysis.result import KinematicsError, speed_symbol
from gearlang.model import MeshKind

R = sympy.Rational

# The six ratios of the seed's planetary with N_s = 30, N_p = 21, N_r = 72, by hand from
# N_s (w_s - w_a) = -N_p (w_p - w_a) and N_p (w_p - w_a) = N_r (w_r - w_a):
# N_s (w_s - w_a) + N_r (w_r - w_a) = 0.
#   ring held:  w_a/w_s = N_s/(N_s+N_r) = 30/102 = 5/17
#   sun held:   w_a/w_r = N_r/(N_s+N_r) = 72/102 = 12/17
#   arm held:   w_r/w_s = -N_s/N_r = -30/72 = -5/12
SIX = [
    ("sun", "arm", "annulus", R(5, 17)), ("arm", "sun", "annulus", R(17, 5)),
    ("annulus", "arm", "sun", R(12, 17)), ("arm", "annulus", "sun", R(17, 12)),
    ("sun", "annulus", "arm", R(-5, 12)), ("annulus", "sun", "arm", R(-12, 5)),
]


@pytest.fixture(scope="module")
def planetary():
    kit = modelkit.planetary(planets=3)
    return kit.build(), analyze_train(kit.build())


@pytest.mark.parametrize("inp,out,held,g", SIX)
def test_planetary_six_ratios(planetary, inp, out, held, g):
    train, ta = planetary
    ratio = ta.ratio(inp, out, held=[held])
    assert ratio.g == g and ratio.i == 1 / g
    assert float(g) == pytest.approx(numeric.ratio(train, inp, out, held=[held]))


def test_eq_1_23c_symbolic():
    """(N_s + 2N_p) w_r - 2(N_s + N_p) w_a + N_s w_s = 0 for a coaxial ring (Eq. 1.23c)."""
    kit = modelkit.TrainKit()
    ns, np_ = kit.param("Ns"), kit.param("Np")
    kit = modelkit.planetary(ns, np_, ns + 2 * np_, planets=3)
    ta = analyze_train(kit.build())
    w = ta.solve(inputs=("sun", "arm"))
    ws, wa = speed_symbol("sun"), speed_symbol("arm")
    relation = (ns + 2 * np_) * w["annulus"] - 2 * (ns + np_) * wa + ns * ws
    assert sympy.simplify(relation) == 0
    printed = ta.speed_relation
    assert sympy.simplify(printed.subs(speed_symbol("annulus"), w["annulus"])) == 0


def test_eq_1_23c_numeric_table():
    """Every row of the 2-dof speed table (Table 1.3) agrees with the numeric solve."""
    kit = modelkit.planetary(planets=2)
    train = kit.build()
    ta = analyze_train(kit.build())
    assert len(ta.speed_table) == 3
    for row in ta.speed_table:
        a, b = row.inputs
        values = {speed_symbol(a): 3.0, speed_symbol(b): -7.0}
        expected = numeric.speeds(train, {a: 3.0, b: -7.0})[row.output]
        assert float(row.exact.subs(values)) == pytest.approx(expected)


def test_compound_eq_1_17_1_18_with_idler():
    """G = (-1)^3 N2 N4 N5 / (N3 N5 N6): the idler's teeth cancel (Eq. 1.18)."""
    kit = modelkit.TrainKit("compound")
    kit.compound("s1", g2=20).compound("s2", g3=60, g4=18).compound("s3", g5=30).compound("s4", g6=54)
    kit.revolute("s1", "s2", "s3", "s4").mesh("g2", "g3").mesh("g4", "g5").mesh("g5", "g6")
    train = kit.build()
    ta = analyze_train(kit.build())
    ratio = ta.ratio("s1", "s4")
    assert ratio.g == -R(20 * 18 * 30, 60 * 30 * 54)
    assert ratio.product.idlers == ("s3",)
    assert ratio.product.sign == -1
    assert [s.g for s in ratio.product.stages] == [R(-1, 3), R(-3, 5), R(-5, 9)]
    assert float(ratio.g) == pytest.approx(numeric.ratio(train, "s1", "s4"))


def test_three_link_pair():
    kit = modelkit.TrainKit()
    kit.gear("g2", 20).gear("g3", 40).revolute("g2", "g3").mesh("g2", "g3")
    assert analyze_train(kit.build()).ratio("g2", "g3").g == R(-1, 2)


def test_harmonic_drive_relative_to_the_wave_generator():
    """Flex 200, spline 202, spline held: w_flex/w_wg = (N_f - N_s)/N_f = -1/100."""
    kit = modelkit.TrainKit("hd")
    kit.gear("flex", 200).ring("spline", 202).carrier("wg").revolute("flex", "spline", "wg")
    kit.mesh("flex", "spline", carrier="wg")
    train = kit.build()
    ta = analyze_train(kit.build())
    assert ta.ratio("wg", "flex", held=["spline"]).g == R(-1, 100)
    assert ta.ratio("wg", "spline", held=["flex"]).g == R(1, 101)
    assert float(ta.ratio("wg", "flex", held=["spline"]).g) == pytest.approx(
        numeric.ratio(train, "wg", "flex", held=["spline"]))


def test_rack_speed_is_pitch_radius_times_pinion_speed():
    kit = modelkit.TrainKit(module=R(1, 1000))
    kit.gear("pinion", 20).rack("bar").revolute("pinion").prismatic("bar").mesh("pinion", "bar")
    ta = analyze_train(kit.build())
    assert ta.ratio("pinion", "bar").g == R(1, 1000) * 20 / 2   # v = r w, r = m N / 2


def test_symbolic_teeth_exact_with_bound_values():
    kit = modelkit.TrainKit()
    ns, nr = kit.param("Ns", 30), kit.param("Nr", 72)
    kit = modelkit.planetary(ns, 21, nr)
    kit.params.update({"Ns": modelkit.m.Param("Ns", ns, sympy.Integer(30), "", modelkit.SPAN),
                       "Nr": modelkit.m.Param("Nr", nr, sympy.Integer(72), "", modelkit.SPAN)})
    ta = analyze_train(kit.build())
    ratio = ta.ratio("sun", "arm", held=["annulus"])
    assert sympy.simplify(ratio.g_symbolic - ns / (ns + nr)) == 0
    assert ratio.g == R(5, 17)


def test_wrong_number_of_inputs_is_an_error():
    ta = analyze_train(modelkit.planetary().build())
    with pytest.raises(KinematicsError):
        ta.ratio("sun", "arm")              # 2-dof, nothing held
    with pytest.raises(KinematicsError):
        ta.solve(inputs=("sun", "arm", "annulus"))


def stacked(n: int, symbolic: bool = True, planets: int = 1) -> modelkit.TrainKit:
    """n planetary sets; each carrier drives the next sun (the benchmark's train)."""
    kit = modelkit.TrainKit("stack")
    for i in range(1, n + 1):
        ns = kit.param(f"Ns{i}", None if symbolic else 20 + i)
        nr = kit.param(f"Nr{i}", None if symbolic else 70 + 2 * i)
        kit.gear(f"s{i}", ns).carrier(f"a{i}").gear(f"p{i}", (nr - ns) / 2, count=planets)
        kit.ring(f"r{i}", nr).revolute(f"s{i}", f"a{i}", f"r{i}").revolute(f"p{i}", base=f"a{i}")
        kit.mesh(f"s{i}", f"p{i}").mesh(f"p{i}", f"r{i}")
        if i > 1:
            kit.join(f"a{i - 1}", f"s{i}")
    return kit


def test_stacked_sets_symbolic_product():
    """Rings held: each set gives w_a/w_s = N_s/(N_s + N_r); the stack multiplies them."""
    n = 6
    kit = stacked(n)
    closure = Closure(build_graph(kit.build()))
    w = closure.solve(held=tuple(f"r{i}" for i in range(1, n + 1)), inputs=("s1",))
    expected = sympy.Mul(*[kit.params[f"Ns{i}"].symbol / (kit.params[f"Ns{i}"].symbol
                                                         + kit.params[f"Nr{i}"].symbol)
                           for i in range(1, n + 1)])
    assert sympy.cancel(w[f"a{n}"] / speed_symbol("s1") - expected) == 0


def test_stacked_sets_numeric():
    kit = stacked(5, symbolic=False, planets=3)
    train = kit.build()
    held = [f"r{i}" for i in range(1, 6)]
    ta = analyze_train(kit.build())
    g = ta.ratio("s1", "a5", held=held).g
    assert float(g) == pytest.approx(numeric.ratio(train, "s1", "a5", held=held))


@st.composite
def random_compound(draw):
    """A fixed-axis chain of compound bodies, some external, some internal stages."""
    n = draw(st.integers(2, 6))
    kit = modelkit.TrainKit("chain")
    teeth = []
    for i in range(n):
        a, b = draw(st.integers(12, 90)), draw(st.integers(12, 90))
        kit.compound(f"b{i}", **{f"in{i}": a, f"out{i}": b})
        teeth.append((a, b))
        kit.revolute(f"b{i}")
    for i in range(n - 1):
        kit.mesh(f"out{i}", f"in{i + 1}")
    return kit, teeth


@settings(max_examples=25, deadline=None)
@given(random_compound())
def test_random_chain_matches_product_and_numeric(case):
    kit, teeth = case
    train = kit.build()
    ta = analyze_train(kit.build())
    n = len(teeth)
    g = ta.ratio("b0", f"b{n - 1}").g
    by_hand = sympy.Integer(-1) ** (n - 1) * sympy.Mul(*[R(teeth[i][1], teeth[i + 1][0]) for i in range(n - 1)])
    assert g == by_hand
    assert float(g) == pytest.approx(numeric.ratio(train, "b0", f"b{n - 1}"))


@settings(max_examples=30, deadline=None)
@given(st.integers(10, 120), st.integers(10, 120), st.integers(10, 120), st.integers(1, 3))
def test_idlers_flip_sign_and_keep_magnitude(a, b, idler, idlers):
    """Each idler between a and b cancels its own teeth and reverses the output (Eq. 1.18)."""
    base = modelkit.TrainKit()
    base.gear("a", a).gear("b", b).revolute("a", "b").mesh("a", "b")
    chain = modelkit.TrainKit()
    names = ["a"] + [f"i{k}" for k in range(idlers)] + ["b"]
    chain.gear("a", a).gear("b", b)
    for k in range(idlers):
        chain.gear(f"i{k}", idler + k)
    chain.revolute(*names)
    for x, y in zip(names, names[1:]):
        chain.mesh(x, y)
    g0 = analyze_train(base.build()).ratio("a", "b").g
    ratio = analyze_train(chain.build()).ratio("a", "b")
    assert ratio.g == (-1) ** idlers * g0 == (-1) ** (idlers + 1) * R(a, b)
    assert ratio.product.idlers == tuple(names[1:-1])
    assert float(ratio.g) == pytest.approx(numeric.ratio(chain.build(), "a", "b"))


def test_mesh_kinds_in_relations():
    ta = analyze_train(modelkit.planetary().build())
    kinds = {r.source: r.kind for r in ta.relations}
    assert kinds == {"sun--planet": "willis", "planet--annulus": "willis"}
    assert all(r.carrier == "arm" for r in ta.relations)
    assert MeshKind.INTERNAL  # the ring mesh kind is inferred by modelkit


def test_bevel_differential_averages_the_side_gears():
    """Relative to the case the side gears turn equal and opposite (same teeth, facing each
    other across the pinion), so w_case = (w_left + w_right)/2 whatever the pinion teeth."""
    kit = modelkit.TrainKit("diff")
    kit.carrier("case").gear("left", 18).gear("right", 18).gear("pinion", 11, count=2)
    kit.revolute("case", "left", "right").revolute("pinion", base="case")
    kit.mesh("left", "pinion", kind=MeshKind.BEVEL, shaft_angle=sympy.pi / 2)
    kit.mesh("pinion", "right", kind=MeshKind.BEVEL, shaft_angle=sympy.pi / 2)
    ta = analyze_train(kit.build())
    assert ta.mobility.effective == 2
    w = ta.solve(inputs=("left", "right"))
    assert sympy.simplify(w["case"] - (speed_symbol("left") + speed_symbol("right")) / 2) == 0
    assert ta.ratio("case", "left", held=["right"]).g == 2


def test_crossed_helical_pair_reverses_like_an_external_pair():
    kit = modelkit.TrainKit()
    kit.gear("worm_wheel", 40).gear("pinion", 16).revolute("worm_wheel", "pinion")
    kit.mesh("pinion", "worm_wheel", kind=MeshKind.CROSSED, shaft_angle=sympy.pi / 2)
    assert analyze_train(kit.build()).ratio("pinion", "worm_wheel").g == R(-16, 40)


UNDER = """train t {{
    module 2mm
    ground frame
    gear sun (teeth = 24)
    carrier arm
    gear planet (teeth = 36) x 3
    ring annulus (teeth = 96)
    shaft out
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    join out, arm
    mesh sun -- planet
    mesh planet -- annulus
    analyze {{ input sun  output {output} {held} }}
}}
"""


@pytest.mark.parametrize("output", ["arm", "out"])
def test_the_under_constrained_help_names_a_member_that_fixes_it(output: str) -> None:
    """Sun in, arm (or the shaft joined to it) out, nothing held: mobility 2 (Eq. 1.2). The
    member to hold is the annulus, never the output or a body joined to it; held, it gives
    Willis' g = N_s/(N_s + N_r) = 24/120 = 1/5."""
    from gearlang.analysis.api import analyze

    result = analyze(UNDER.format(output=output, held=""))
    (d,) = [d for d in result.diagnostics if d.code == "under-constrained"]
    assert d.message.endswith("here; hold or drive `annulus`"), d.message
    fixed = analyze(UNDER.format(output=output, held="held annulus"))
    assert not fixed.has_errors
    assert fixed.trains[0].ratios[0].g == sympy.Rational(1, 5)
