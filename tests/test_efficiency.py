"""Mesh losses and efficiency (analysis/losses) against closed forms derived here.

Each closed form comes from the Willis relation in the carrier's frame and the direction
of the rolling power there (seed §1.8, §1.17): in that frame a planetary is a fixed-axis
train whose basic efficiency eta0 is the product of its meshes' efficiencies, the gear
that puts rolling power in drives, the driven side gets eta0 of it, and the external
torques still sum to zero (the losses are heat, not torque).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gearlang.analysis.api import analyze
from gearlang.analysis.losses.factors import tooth_loss_factor

ROOT = Path(__file__).resolve().parent.parent
R = sympy.Rational


def planetary(eta_sp: str, eta_pr: str, block: str, ns: int = 30, np_: int = 21) -> str:
    return f"""
train egt {{
    module 2mm
    ground frame
    gear sun (teeth = {ns})
    carrier arm
    gear planet (teeth = {np_}) x 3
    ring annulus (teeth = {ns + 2 * np_})
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet (efficiency = {eta_sp})
    mesh planet -- annulus (efficiency = {eta_pr})
    {block}
}}
"""


def results(text: str):
    result = analyze(text)
    assert not result.has_errors, [d.message for d in result.diagnostics]
    return result, result.trains[0].efficiency


def six_modes(eta0: sympy.Expr, k: sympy.Expr) -> dict[tuple[str, str, str], sympy.Expr]:
    """(held, input, output) -> eta, with k = N_r/N_s and T_s + T_r + T_c = 0.

    In the arm's frame w_s' = w_s - w_c = -k (w_r - w_c) = -k w_r'. Where the sun drives
    there (T_s w_s' > 0) the ring gets eta0 of its power: T_r w_r' = -eta0 T_s w_s', so
    T_r = eta0 k T_s; where the ring drives, T_s w_s' = -eta0 T_r w_r': T_r = k T_s/eta0.
    - ring held, sun -> arm: w_s = (1 + k) w_c, the sun drives (w_s' = k w_c), T_c =
      -T_s (1 + eta0 k): eta = (1 + eta0 k)/(1 + k)  (the issue's closed form);
    - ring held, arm -> sun: the sun is the load, so T_s w_s' < 0 and the ring drives:
      T_c = -T_s (1 + k/eta0), eta = (1 + k)/(1 + k/eta0) = eta0 (1 + k)/(eta0 + k);
    - sun held, ring -> arm: w_r = w_c (1 + k)/k, the ring drives: T_s = eta0 T_r/k,
      T_c = -T_r (1 + eta0/k), eta = (k + eta0)/(1 + k);
    - sun held, arm -> ring: the ring is the load, the sun drives (it is held, but its
      rolling power relative to the arm is T_s w_s' with w_s' = -w_c): T_s = T_r/(eta0 k),
      eta = eta0 (1 + k)/(1 + eta0 k);
    - arm held, sun -> ring or ring -> sun: a fixed-axis train, eta = eta0.
    """
    return {("annulus", "sun", "arm"): (1 + eta0 * k) / (1 + k),
            ("annulus", "arm", "sun"): eta0 * (1 + k) / (eta0 + k),
            ("sun", "annulus", "arm"): (k + eta0) / (1 + k),
            ("sun", "arm", "annulus"): eta0 * (1 + k) / (1 + eta0 * k),
            ("arm", "sun", "annulus"): eta0,
            ("arm", "annulus", "sun"): eta0}


def test_simple_planetary_in_each_of_its_six_modes() -> None:
    _, found = results(planetary("0.98", "0.99", "analyze { inputs sun, arm\n outputs annulus }"))
    expected = six_modes(R(98, 100) * R(99, 100), R(72, 30))
    got = {(e.held[0], e.input, e.output): e.efficiency for e in found}
    assert set(got) == set(expected)
    for mode, eta in expected.items():
        assert got[mode] == sympy.nsimplify(eta), mode      # exact rationals
    assert all(e.mode and e.per_unit for e in found)


def test_ring_held_sun_driving_output_torque_and_heat_with_a_drive() -> None:
    block = "analyze { input sun\n output arm\n held annulus\n drive sun = 3000rpm, 40N*m }"
    _, (e,) = results(planetary("0.98", "0.99", block))
    eta0, k = R(98, 100) * R(99, 100), R(72, 30)
    assert e.efficiency == (1 + eta0 * k) / (1 + k)
    # T_c = -T_s (1 + eta0 k): the arm's load with losses, against -136 N*m ideal
    assert e.output_torque == -40 * (1 + eta0 * k)
    assert e.ideal_output_torque == -40 * (1 + k)
    power_in = 40 * 3000 * 2 * sympy.pi / 60
    assert sympy.simplify(e.heat - power_in * (1 - (1 + eta0 * k) / (1 + k))) == 0
    assert sympy.simplify(sum(m.loss for m in e.meshes) - e.heat) == 0


def test_fixed_axis_compound_train_is_the_product_of_its_meshes() -> None:
    text = """
train box {
    module 2mm
    ground frame
    gear a (teeth = 17)
    body s1 { gear b (teeth = 51)
              gear b2 (teeth = 19) }
    body s2 { gear c (teeth = 57)
              gear c2 (teeth = 23) }
    gear d (teeth = 69)
    revolute a, s1, s2, d -> frame
    mesh a -- b (efficiency = 0.99)
    mesh b2 -- c (efficiency = 0.985)
    mesh c2 -- d (efficiency = 0.97)
    analyze { input a
              output d
              drive a = 1500rpm, 10N*m }
}
"""
    _, (e,) = results(text)
    eta = R(99, 100) * R(985, 1000) * R(97, 100)
    assert e.efficiency == eta
    g = R(-17, 51) * R(-19, 57) * R(-23, 69)
    assert e.output_torque == -10 / g * eta
    assert [m.driver for m in e.meshes] == ["a", "b2", "c2"]


def _fergusson(etas: tuple[str, str, str], block: str | None = None) -> str:
    text = (ROOT / "examples" / "seed" / "fergusson.gear").read_text(encoding="utf-8")
    for mesh, eta in zip(("sun -- planet", "planet -- ring1", "planet -- ring2"), etas):
        text, count = re.subn(rf"mesh {mesh}\s+\(center_distance",
                              f"mesh {mesh} (efficiency = {eta}, center_distance", text)
        assert count == 1, mesh
    if block is not None:
        start = text.index("    analyze {")
        end = text.index("}", start) + 1
        text = text[:start] + block + text[end:]
    return text


def test_fergusson_efficiency_collapses_with_its_circulating_power() -> None:
    """Sun in, ring 1 held, ring 2 out (Fig. 1.40, Eq. 1.29-1.32). In the arm's frame the
    sun and ring 2 put rolling power in and ring 1 takes it out through the planet:
    -T_1 w_1'/eta_1 = eta_s T_s w_s' + eta_2 T_2 w_2', with w_s' = -(N_r1/N_s) w_1',
    w_2' = (N_r1/N_r2) w_1' and T_1 = -T_s - T_2, so
    T_2 = -T_s (1 + eta_1 eta_s N_r1/N_s)/(1 - eta_1 eta_2 N_r1/N_r2) and
    eta = G (1 + eta_1 eta_s N_r1/N_s)/(1 - eta_1 eta_2 N_r1/N_r2), G = 1/125. The
    denominator is small because the rolling power is 24.8 times the input (Eq. 1.32's
    circulation): 98% meshes give eta = 0.4965, not 0.94."""
    _, (e,) = results(_fergusson(("0.98", "0.98", "0.98")))
    eta = R(98, 100)
    expected = R(1, 125) * (1 + eta * eta * 4) / (1 - eta * eta * R(72, 75))
    assert e.efficiency == expected
    assert float(expected) == pytest.approx(0.49646, rel=1e-4)
    assert e.efficiency < eta ** 3 / 1.8
    drivers = {m.mesh: m.driver for m in e.meshes}
    assert drivers == {"sun--planet": "sun", "planet--ring1": "planet", "planet--ring2": "ring2"}


def test_fergusson_driven_backwards_locks_below_its_threshold() -> None:
    """Ring 2 in, sun out (ring 1 held): in the arm's frame ring 1 now drives the planet,
    which drives the sun and ring 2: eta_1 T_1 = T_s k_s/eta_s - T_2 k_2/eta_2 with
    k_s = N_r1/N_s = 4, k_2 = N_r1/N_r2 = 24/25, so
    eta = 125 (eta_1 - k_2/eta_2)/(eta_1 + k_s/eta_s): positive only while
    eta_1 eta_2 > 24/25; at 97% per mesh the box is self-locking."""
    block = "    analyze {\n        input ring2\n        output sun\n        held ring1\n    }"
    _, (e,) = results(_fergusson(("0.98", "0.98", "0.98"), block))
    eta = R(98, 100)
    assert e.efficiency == 125 * (eta - R(24, 25) / eta) / (eta + 4 / eta)
    result, (locked,) = results(_fergusson(("0.97", "0.97", "0.97"), block))
    assert locked.self_locking and locked.efficiency is None
    assert [d.code for d in result.diagnostics if d.code == "self-locking"] == ["self-locking"]
    (warned,) = [d for d in result.diagnostics if d.code == "self-locking"]
    assert warned.message == ("`ring2` cannot drive `sun` with `ring1` held: the mesh losses "
                              "lock the train")


def test_friction_gives_eta_from_the_tooth_loss_factor() -> None:
    """eta = 1 - mu H_V, H_V = pi (1/z1 + 1/z2)/cos(beta_b) (1 - eps_a + eps_1^2 + eps_2^2),
    evaluated here from the pair's own path of contact (ISO/TR 14179-2)."""
    text = planetary("0.98", "0.99", "analyze { input sun\n output arm\n held annulus }")
    text = text.replace("mesh sun -- planet (efficiency = 0.98)", "mesh sun -- planet (friction = 0.05)")
    result, (e,) = results(text)
    pair = next(p for p in result.trains[0].pairs if p.mesh.name == "sun--planet")
    g1, g2 = pair.contact_lengths()
    pb, eps = pair.value("base_pitch"), pair.value("contact_ratio_transverse")
    assert eps == pytest.approx((g1 + g2) / pb)
    h_v = sympy.pi.evalf() * (R(1, 30) + R(1, 21)) * (1 - eps + (g1 / pb) ** 2 + (g2 / pb) ** 2)
    assert tooth_loss_factor(pair) == pytest.approx(float(h_v), rel=1e-12)
    assert pair.value("mesh_efficiency") == pytest.approx(1 - 0.05 * float(h_v), rel=1e-12)
    eta_sp = 1 - 0.05 * float(h_v)
    assert float(e.efficiency) == pytest.approx(float(six_modes(eta_sp * 0.99, R(72, 30))[
        ("annulus", "sun", "arm")]), rel=1e-12)
    # spur 30/21, standard: H_V about 0.15 (Niemann's range 0.1-0.2), so eta about 0.992
    assert 0.1 < float(h_v) < 0.2


def test_train_friction_setting_is_every_mesh_default() -> None:
    text = planetary("0.98", "0.99", "analyze { input sun\n output arm\n held annulus }")
    text = text.replace(" (efficiency = 0.98)", "").replace(" (efficiency = 0.99)", "")
    text = text.replace("module 2mm", "module 2mm\n    friction 0.06")
    result, (e,) = results(text)
    assert [m.source for m in e.meshes] == ["friction", "friction"]
    assert all(p.value("friction") == pytest.approx(0.06) for p in result.trains[0].pairs)


def test_no_losses_no_efficiency() -> None:
    result = analyze(ROOT / "examples" / "seed" / "planetary.gear")
    assert result.trains[0].efficiency == []


# ---------------------------------------------------------------- power balance

@st.composite
def lossy_train(draw: st.DrawFn) -> str:
    """A compound fixed-axis chain or a planetary in a random mode, random rational etas."""
    eta = lambda: draw(st.sampled_from(["0.9", "0.95", "0.97", "0.98", "0.99", "0.995", "1"]))
    if draw(st.booleans()):
        stages = draw(st.integers(1, 4))
        teeth = [draw(st.integers(12, 80)) for _ in range(2 * stages)]
        lines = ["gear g0 (teeth = %d)" % teeth[0]]
        bodies = ["g0"]
        for i in range(1, stages):
            lines.append(f"body s{i} {{ gear d{i} (teeth = {teeth[2 * i - 1]})\n"
                         f" gear p{i} (teeth = {teeth[2 * i]}) }}")
            bodies.append(f"s{i}")
        lines.append(f"gear out (teeth = {teeth[-1]})")
        bodies.append("out")
        drivers = ["g0"] + [f"p{i}" for i in range(1, stages)]
        driven = [f"d{i}" for i in range(1, stages)] + ["out"]
        meshes = [f"mesh {a} -- {b} (efficiency = {eta()})" for a, b in zip(drivers, driven)]
        ends = ("g0", "out") if draw(st.booleans()) else ("out", "g0")
        return ("train t {\n module 2mm\n ground frame\n" + "\n".join(lines)
                + f"\n revolute {', '.join(bodies)} -> frame\n" + "\n".join(meshes)
                + f"\n analyze {{ input {ends[0]}\n output {ends[1]} }}\n}}\n")
    ns, np_ = draw(st.integers(12, 40)), draw(st.integers(12, 40))
    held, a, b = draw(st.permutations(["sun", "arm", "annulus"]))
    return planetary(eta(), eta(), f"analyze {{ input {a}\n output {b}\n held {held} }}", ns, np_) \
        .replace(" x 3", "")


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(lossy_train())
def test_power_balance_on_random_trains(text: str) -> None:
    """P_in - P_out = sum of mesh losses, and each mesh's loss is what its two gears' torques
    lose relative to its carrier, with the speeds from the kinematics engine."""
    result, found = results(text)
    ta = result.trains[0]
    for e in found:
        assert not e.self_locking
        speeds = ta.solve(held=e.held, inputs=[e.input])
        w = {b: ta.exact(v).subs({s: 1 for s in ta.exact(v).free_symbols}) for b, v in speeds.items()}
        w_out = w[e.output]
        power_out = -e.output_torque * w_out
        losses = sum(m.loss for m in e.meshes)
        assert abs(float(e.input_power - power_out - losses)) <= 1e-12 * float(e.input_power)
        assert 0 < float(e.efficiency) <= 1
        for m in e.meshes:
            mesh = next(x for x in ta.train.meshes if x.name == m.mesh)
            body_a, body_b = ta.train.body_of(mesh.a), ta.train.body_of(mesh.b)
            w_c = w.get(m.carrier, 0) if m.carrier != ta.train.ground else 0
            w_a = 0 if body_a in e.held else w[body_a]
            w_b = 0 if body_b in e.held else w[body_b]
            # the mesh's torques on a and b, relative to the carrier, give back -loss
            relative = m.torque_a * (w_a - w_c) + m.torque_b * (w_b - w_c)
            assert abs(float(relative + m.loss)) <= 1e-12 * float(e.input_power)


def test_the_example_gives_the_six_closed_forms_and_its_drive() -> None:
    result, found = results(ROOT / "examples" / "planetary_efficiency.gear")
    expected = six_modes(R(98, 100) * R(99, 100), R(72, 30))
    modes = {(e.held[0], e.input, e.output): e.efficiency for e in found if e.mode}
    assert modes == {k: sympy.nsimplify(v) for k, v in expected.items()}
    (driven,) = [e for e in found if not e.mode]
    assert driven.output_torque == -40 * (1 + R(9702, 10000) * R(72, 30))
    assert float(driven.heat) == pytest.approx(264.337, rel=1e-5)


def _report(text: str, fmt: str = "text") -> str:
    from gearlang.report.assemble import derivations, renderer

    result = analyze(text)
    return "\n".join(renderer(fmt)(d) for d in derivations(result, "t.gear"))


@pytest.mark.parametrize("fmt", ["text", "md", "html", "latex"])
def test_tables_efficiency_selects_the_section(fmt: str) -> None:
    asked = planetary("0.98", "0.99", "analyze { input sun\n output arm\n held annulus\n tables efficiency }")
    other = asked.replace("tables efficiency", "tables speed")
    assert "Efficiency of block 1" in _report(asked, fmt)
    assert "Efficiency of block 1" not in _report(other, fmt)


def test_json_carries_the_efficiency() -> None:
    import json

    from gearlang.report.json_out import report_json

    result = analyze(planetary("0.98", "0.99", "analyze { input sun\n output arm\n held annulus }"))
    data = json.loads(json.dumps(report_json(result, "t.gear")))
    (item,) = data["trains"][0]["efficiency"]
    eta0, k = R(9702, 10000), R(72, 30)
    assert sympy.Rational(item["efficiency"]["exact"]) == (1 + eta0 * k) / (1 + k)
    assert item["self_locking"] is False and item["per_unit"] is True
    assert [m["driver"] for m in item["meshes"]] == ["sun", "planet"]


def test_simpson_states_with_a_train_friction() -> None:
    """examples/simpson_3speed.gear with `friction 0.05` reaching the component's meshes:
    third (both clutches, the set turns as one) rolls nothing, eta = 1; second (sun held,
    front ring in, front carrier out) is the front set alone, eta = (k + eta0)/(1 + k);
    reverse (rear carrier held, sun in, rear ring out) is a fixed-axis set, eta = eta0;
    eta0 the product of the two loaded meshes' 1 - mu H_V, k = 72/30."""
    text = (ROOT / "examples" / "simpson_3speed.gear").read_text(encoding="utf-8")
    text = text.replace("face_width   18mm", "face_width   18mm\n    friction     0.05")
    result, found = results(text)
    by_state = {e.state: e for e in found}
    assert set(by_state) == {"first", "second", "third", "reverse"}
    assert by_state["third"].efficiency == 1 and all(m.driver is None for m in by_state["third"].meshes)
    k = 72 / 30
    for state, form in (("second", lambda e0: (k + e0) / (1 + k)), ("reverse", lambda e0: e0)):
        e = by_state[state]
        loaded = [m for m in e.meshes if m.driver is not None]
        assert len(loaded) == 2 and all(m.source == "friction" for m in loaded)
        eta0 = float(loaded[0].efficiency) * float(loaded[1].efficiency)
        assert float(e.efficiency) == pytest.approx(form(eta0), rel=1e-12), state
    first = by_state["first"]
    assert 0 < float(first.efficiency) < 1
    assert float(first.heat) == pytest.approx(float(sum(m.loss for m in first.meshes)), rel=1e-12)


def _two_set_box(teeth: tuple[int, int, int, int], etas: tuple[str, str, str, str]) -> str:
    """Two simple planetaries in series: input on sun0, arm0 on sun1, arm1 the output;
    brakes on the rings, a clutch locking each set (ring to arm)."""
    s0, p0, s1, p1 = teeth
    return f"""
train box {{
    module 2mm
    ground case
    shaft input, middle, output
    revolute input, middle, output -> case
    gear sun0 (teeth = {s0})
    carrier arm0
    gear planet0 (teeth = {p0})
    ring ring0 (teeth = {s0 + 2 * p0})
    gear sun1 (teeth = {s1})
    carrier arm1
    gear planet1 (teeth = {p1})
    ring ring1 (teeth = {s1 + 2 * p1})
    revolute sun0, arm0, ring0, sun1, arm1, ring1 -> case
    revolute planet0 -> arm0
    revolute planet1 -> arm1
    mesh sun0 -- planet0 (efficiency = {etas[0]})
    mesh planet0 -- ring0 (efficiency = {etas[1]})
    mesh sun1 -- planet1 (efficiency = {etas[2]})
    mesh planet1 -- ring1 (efficiency = {etas[3]})
    join input, sun0
    join middle, arm0, sun1
    join output, arm1
    brake B0 : ring0
    brake B1 : ring1
    clutch L0 : ring0 -- arm0
    clutch L1 : ring1 -- arm1
    states {{ low : B0, B1  mid : L0, B1  top : L0, L1 }}
    analyze {{ input input  output output }}
}}
"""


ETAS = st.sampled_from(["0.9", "0.95", "0.97", "0.98", "0.99", "0.995", "1"])


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.tuples(*[st.integers(12, 60)] * 4), st.tuples(ETAS, ETAS, ETAS, ETAS))
def test_two_set_box_states_multiply_their_sets(teeth: tuple[int, ...], etas: tuple[str, ...]) -> None:
    """Each set with its ring held, sun in, arm out has eta = (1 + eta0 k)/(1 + k) (the
    first mode above); in series the sets' efficiencies multiply (the middle shaft takes
    the first set's output power whole), a locked set (ring clutched to arm) turns as one
    and loses nothing: low = f0 f1, mid = f1, top = 1. And P_in - P_out = sum of losses."""
    text = _two_set_box(teeth, etas)  # type: ignore[arg-type]
    result = analyze(text)
    assert not result.has_errors, [d.message for d in result.diagnostics if d.severity.value == "error"]
    ta = result.trains[0]
    eta = [sympy.Rational(e) for e in etas]
    s0, p0, s1, p1 = teeth
    f = [(1 + e0 * k) / (1 + k) for e0, k in ((eta[0] * eta[1], R(s0 + 2 * p0, s0)),
                                               (eta[2] * eta[3], R(s1 + 2 * p1, s1)))]
    got = {e.state: e for e in ta.efficiency}
    assert got["low"].efficiency == f[0] * f[1]
    assert got["mid"].efficiency == f[1]
    assert got["top"].efficiency == 1
    for e in got.values():
        ratio = ta.ratio(e.input, e.output, state=e.state)
        power_out = -e.output_torque * ratio.g * e.input_speed
        assert e.input_power - power_out == sum(m.loss for m in e.meshes)   # exact


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_power_balance_on_random_multi_set_boxes(data: st.DataObject) -> None:
    """tests/fuzz's multi-set trains (planetary sets, shafts, clutches, brakes, states) with
    a train `friction 0.05`: in every state P_in - P_out = sum of the mesh losses, with
    w_out from the kinematics engine's own ratio, and 0 < eta <= 1 unless self-locking."""
    from tests.fuzz.generators import multiset_train

    spec = data.draw(multiset_train())
    text = re.sub(r"(train \w+ \{)", r"\1\n    friction 0.05;", spec.text, count=1)
    result = analyze(text)
    if result.has_errors or not result.trains:
        return
    ta = result.trains[0]
    with_ratio = {st_.name for st_ in ta.states if st_.ratio is not None and st_.ratio.g != 0}
    assert with_ratio <= {e.state for e in ta.efficiency} | {None}
    for e in ta.efficiency:
        if e.self_locking:
            assert e.efficiency is None
            continue
        ratio = ta.ratio(e.input, e.output, held=e.held, state=e.state)
        w_out = ratio.g * e.input_speed
        power_out = -e.output_torque * w_out
        losses = sum(m.loss for m in e.meshes)
        assert abs(float(e.input_power - power_out - losses)) <= 1e-12 * float(e.input_power)
        assert 0 < float(e.efficiency) <= 1 + 1e-15
        assert all(float(m.loss) >= 0 for m in e.meshes)


def test_attribute_and_setting_diagnostics() -> None:
    base = planetary("0.98", "0.99", "analyze { input sun\n output arm\n held annulus }")
    cases = {
        base.replace("module 2mm", "module 2mm\n    friction -0.01"): None,   # only a default
        base.replace("(efficiency = 0.98)", "(efficiency = 0)"): "efficiency-out-of-range",
        base.replace("(efficiency = 0.98)", "(efficiency = 1.01)"): "efficiency-out-of-range",
        base.replace("(efficiency = 0.98)", "(friction = -1)"): "negative-friction",
        base.replace("(efficiency = 0.98)", "(efficiency = 0.98, friction = 0.1)"): "efficiency-and-friction",
        base.replace("(efficiency = 0.98)", "(efficiency = 2mm)"): "unit-mismatch",
    }
    for text, code in cases.items():
        codes = [d.code for d in analyze(text).diagnostics if d.severity.value == "error"]
        assert codes == ([code] if code else []), (code, codes)
    # a negative train default is an error where a mesh takes it
    text = base.replace(" (efficiency = 0.99)", "").replace("module 2mm", "module 2mm\n    friction -0.01")
    assert [d.code for d in analyze(text).diagnostics if d.severity.value == "error"] == ["negative-friction"]


def test_pair_json_carries_the_tooth_loss_factor() -> None:
    from gearlang.report.json_out import report_json

    text = planetary("0.98", "0.99", "analyze { input sun\n output arm\n held annulus }")
    result = analyze(text.replace("(efficiency = 0.98)", "(friction = 0.05)"))
    pairs = {p["a"] + "--" + p["b"]: p for p in report_json(result, "t.gear")["trains"][0]["pairs"]}
    block = pairs["sun--planet"]["efficiency"]
    assert block["friction"] == 0.05 and block["efficiency"] == pytest.approx(1 - 0.05 * block["loss_factor"])
    assert "efficiency" not in pairs["planet--annulus"]


def test_free_params_give_a_note_not_a_crash() -> None:
    """A drive or teeth without values cannot give the power flow's directions."""
    text = """
param w "input speed"
param N "teeth"
train t {
    module 2mm
    ground frame
    gear a (teeth = 20)
    gear b (teeth = 40)
    gear c (teeth = N)
    revolute a, b, c -> frame
    mesh a -- b (efficiency = 0.98)
    mesh b -- c
    analyze { input a
              output b
              drive a = w*1rpm, 10N*m }
}
"""
    result = analyze(text.replace("    mesh b -- c\n", "").replace("    gear c (teeth = N)\n", "")
                     .replace("a, b, c ->", "a, b ->"))
    notes = [d.message for d in result.diagnostics if d.code == "no-efficiency"]
    assert notes == ["no efficiency for `a` -> `b`: the drive's speed and torque need values"]
    result = analyze(text.replace("drive a = w*1rpm, 10N*m ", ""))
    notes = [d.message for d in result.diagnostics if d.code == "no-efficiency"]
    assert notes == ["no efficiency for `a` -> `b`: the tooth counts need values"]


def test_a_block_asking_for_efficiency_without_loss_data_is_told() -> None:
    """`tables efficiency` with no `efficiency` or `friction` anywhere: eta = 1 everywhere and no
    table, which a note now says (the section vanished silently); without the ask, nothing."""
    from gearlang.analysis.api import analyze

    text = ("train t {\n    module 2mm\n    ground frame\n    gear a (teeth = 20)\n    gear b (teeth = 40)\n"
            "    revolute a, b -> frame\n    mesh a -- b\n    analyze { input a  output b  tables efficiency }\n}\n")
    (d,) = [d for d in analyze(text).diagnostics if d.code == "no-loss-data"]
    assert d.severity.value == "note" and "`mesh a -- b (efficiency = 0.98)`" in d.help
    assert "no-loss-data" not in [x.code for x in analyze(text.replace("  tables efficiency", "")).diagnostics]
    lossy = analyze(text.replace("mesh a -- b\n", "mesh a -- b (efficiency = 0.98)\n"))
    assert "no-loss-data" not in [x.code for x in lossy.diagnostics] and lossy.trains[0].efficiency
