"""Worm drives against hand calculations written here (issue 15, item 4).

The worked example is the usual textbook one (e.g. Roloff/Matek, Maschinenelemente, worm
gear example; Niemann-Winter vol. III): z1 = 2 starts, q = 10, z2 = 40, m_x = 4 mm ->
d1 = 40 mm, d2 = 160 mm, a = m_x (q + z2) / 2 = 100 mm, tan(gamma) = z1 / q = 0.2,
gamma = 11.3099 deg. The efficiencies are recomputed here with `math` from the formulas
eta = tan(gamma) / tan(gamma + rho'), eta' = tan(gamma - rho') / tan(gamma),
rho' = atan(mu / cos(alpha_n)).
"""

from __future__ import annotations

import math

import numpy
import pytest

from gearlang.analysis.api import analyze

WORM = """train reducer {{
    module 4mm
    ground frame
    worm w ({worm})
    gear wheel ({wheel})
    revolute w, wheel -> frame
    mesh {mesh} ({attrs})
}}
"""


def run(worm: str = "starts = 2, diameter_factor = 10, hand = right", wheel: str = "teeth = 40",
        mesh: str = "w -- wheel", attrs: str = "kind = worm, friction = 0.05"):
    return analyze(WORM.format(worm=worm, wheel=wheel, mesh=mesh, attrs=attrs))


def codes(result) -> set[str]:
    return {d.code for d in result.diagnostics}


def the_pair(result):
    assert not result.has_errors, [str(d) for d in result.diagnostics]
    (pair,) = result.train().pairs
    return pair


def test_published_example_center_distance_and_lead_angle() -> None:
    pair = the_pair(run())
    assert pair.value("center_distance") == pytest.approx(0.100, rel=1e-12)
    assert pair.exact("center_distance") == pytest.approx(0.100)      # exact: m_x (q + z2)/2
    assert math.degrees(pair.value("lead_angle")) == pytest.approx(11.3099, abs=5e-5)
    assert pair.value("pitch_radius_a") == pytest.approx(0.020)      # d1 = q m_x = 40 mm
    assert pair.value("pitch_radius_b") == pytest.approx(0.080)      # d2 = z2 m_x = 160 mm
    assert pair.value("lead") == pytest.approx(2 * math.pi * 0.004)  # p_z = z1 pi m_x
    assert pair.value("module_normal") == pytest.approx(0.004 * math.cos(math.atan(0.2)))
    assert pair.to_json()["worm"]["center_distance"] == pytest.approx(100.0)


def test_efficiency_from_the_formula() -> None:
    mu, alpha_n = 0.05, math.radians(20)
    gamma = math.atan(2 / 10)
    rho = math.atan(mu / math.cos(alpha_n))
    pair = the_pair(run())
    assert pair.value("friction_angle") == pytest.approx(rho, rel=1e-12)
    assert pair.value("efficiency_worm_driving") == pytest.approx(
        math.tan(gamma) / math.tan(gamma + rho), rel=1e-12)
    assert pair.value("efficiency_wheel_driving") == pytest.approx(
        math.tan(gamma - rho) / math.tan(gamma), rel=1e-12)
    assert 0.78 < pair.value("efficiency_worm_driving") < 0.79   # 0.7815 by hand
    assert pair.to_json()["worm"]["self_locking"] is False
    assert "worm-self-locking" not in codes(run())


def test_self_locking_single_start() -> None:
    """z1 = 1, q = 20: gamma = atan(1/20) = 2.862 deg < rho' = atan(0.08/cos 20) = 4.866 deg."""
    gamma, rho = math.atan(1 / 20), math.atan(0.08 / math.cos(math.radians(20)))
    assert gamma < rho
    result = run(worm="starts = 1, diameter_factor = 20, hand = right", attrs="friction = 0.08")
    pair = the_pair(result)
    assert "worm-self-locking" in codes(result)
    assert pair.value("efficiency_wheel_driving") == 0
    assert pair.value("efficiency_worm_driving") == pytest.approx(
        math.tan(gamma) / math.tan(gamma + rho), rel=1e-12)
    assert pair.to_json()["worm"]["self_locking"] is True


def _wheel_speed_by_vectors(right_hand: bool) -> float:
    """w_wheel / w_worm from the velocities at the contact, in the documented frame: worm
    axis u1 = z, the wheel's centre at +x (distance a), wheel axis u2 with u1 x u2 = +x.
    A thread point at angle t of the worm's helix is (r cos t, r sin t, p t) (p > 0 right
    hand); turning the worm by phi moves the thread crossing the contact (t = 0) to
    z = -p phi: the wheel's teeth there are pushed at -p w1 along z."""
    z1, z2, m = 2, 40, 0.004
    p = (1 if right_hand else -1) * z1 * m / 2        # lead / (2 pi)
    r2 = z2 * m / 2
    u1 = numpy.array([0.0, 0.0, 1.0])
    u2 = numpy.array([0.0, -1.0, 0.0])
    assert numpy.allclose(numpy.cross(u1, u2), [1, 0, 0])
    thread_velocity = -p * 1.0 * u1                     # at w1 = 1 rad/s
    contact_from_wheel = numpy.array([-r2, 0.0, 0.0])
    wheel_velocity_per_w2 = numpy.cross(u2, contact_from_wheel)
    return float(thread_velocity @ wheel_velocity_per_w2 / (wheel_velocity_per_w2 @ wheel_velocity_per_w2))


@pytest.mark.parametrize("hand", ["right", "left"])
@pytest.mark.parametrize("mesh", ["w -- wheel", "wheel -- w"])
def test_ratio_sign_follows_the_hand(hand: str, mesh: str) -> None:
    result = run(worm=f"starts = 2, diameter_factor = 10, hand = {hand}", mesh=mesh)
    assert not result.has_errors
    expected = _wheel_speed_by_vectors(hand == "right")
    assert expected == pytest.approx((1 if hand == "right" else -1) / 20)
    assert float(result.ratio("w", "wheel").g) == pytest.approx(expected, rel=1e-12)
    assert float(result.ratio("wheel", "w").g) == pytest.approx(1 / expected, rel=1e-12)


def test_lead_angle_instead_of_diameter_factor() -> None:
    pair = the_pair(run(worm=f"starts = 2, lead_angle = {math.degrees(math.atan(0.2))!r}deg, hand = right"))
    assert pair.value("diameter_factor") == pytest.approx(10, rel=1e-9)
    assert pair.value("center_distance") == pytest.approx(0.100, rel=1e-9)


def test_wheel_profile_shift_moves_the_centre() -> None:
    pair = the_pair(run(wheel="teeth = 40, profile_shift = 0.5"))
    assert pair.value("center_distance") == pytest.approx(0.004 * (10 + 40 + 1) / 2)   # 102 mm
    assert pair.value("tip_radius_b") == pytest.approx(0.080 + 0.004 * 1.5)


def test_closure_uses_the_starts() -> None:
    result = run()
    (relation,) = [r for r in result.train().relations if r.kind == "worm"]
    assert "2*w_w" in str(relation.expr) and "40*w_wheel" in str(relation.expr)


@pytest.mark.parametrize("worm, wheel, mesh, attrs, code", [
    ("diameter_factor = 10, hand = right", "teeth = 40", "w -- wheel", "kind = worm", "missing-starts"),
    ("starts = 2, diameter_factor = 10", "teeth = 40", "w -- wheel", "kind = worm", "missing-worm-hand"),
    ("starts = 2, hand = right", "teeth = 40", "w -- wheel", "kind = worm", "missing-worm-size"),
    ("starts = 2, diameter_factor = 10, lead_angle = 11deg, hand = right", "teeth = 40", "w -- wheel",
     "kind = worm", "conflicting-worm-size"),
    ("starts = 2, teeth = 2, diameter_factor = 10, hand = right", "teeth = 40", "w -- wheel", "kind = worm",
     "unknown-attribute"),
    ("starts = 2, diameter_factor = 10, hand = right", "teeth = 40", "w -- wheel", "kind = crossed",
     "worm-needs-wheel"),
    ("starts = 2, diameter_factor = 10, hand = right", "teeth = 40, hand = left", "w -- wheel",
     "kind = worm", "worm-hand-mismatch"),
    ("starts = 2, diameter_factor = 10, hand = right", "teeth = 40, helix = 20deg, hand = right",
     "w -- wheel", "kind = worm", "worm-helix-mismatch"),
    ("starts = 2, diameter_factor = 10, hand = right", "teeth = 40", "w -- wheel",
     "kind = worm, friction = 2", "value-out-of-range"),
    ("starts = 2, diameter_factor = 10, hand = right", "teeth = 40", "w -- wheel",
     "kind = worm, center_distance = 90mm", "worm-center-distance-mismatch"),
    ("starts = 2, diameter_factor = 10, hand = right", "teeth = 40", "w -- wheel",
     "kind = worm, shaft_angle = 80deg", "worm-shaft-angle"),
])
def test_wrong_uses(worm: str, wheel: str, mesh: str, attrs: str, code: str) -> None:
    result = run(worm=worm, wheel=wheel, mesh=mesh, attrs=attrs)
    assert code in codes(result)
    found = next(d for d in result.diagnostics if d.code == code)
    assert found.span is not None and found.help


def test_worm_with_a_ring_and_kind_worm_without_a_worm() -> None:
    text = """train t {
    module 2mm
    ground frame
    worm w (starts = 1, diameter_factor = 12, hand = left)
    ring r (teeth = 60)
    gear a (teeth = 20)
    gear b (teeth = 30)
    revolute w, r, a, b -> frame
    mesh w -- r
    mesh a -- b (kind = worm)
    mesh a -- w (friction = 0.05)
}
"""
    result = analyze(text)
    found = [d.code for d in result.diagnostics]
    assert "worm-needs-wheel" in found and "worm-mesh-needs-worm" in found
    # `friction` on a spur mesh is its loss coefficient now (the losses room), not an error
    text = text.replace("    mesh w -- r\n", "").replace("    mesh a -- b (kind = worm)\n", "    mesh a -- b (friction = 0.05)\n")
    assert "friction-needs-worm" not in codes(analyze(text))


def test_wheel_helix_equal_to_the_lead_angle_is_accepted() -> None:
    gamma = math.degrees(math.atan(0.2))
    result = run(wheel=f"teeth = 40, helix = {gamma!r}deg, hand = right")
    assert not ({"worm-helix-mismatch", "worm-hand-mismatch"} & codes(result))


def test_report_and_json_carry_the_worm() -> None:
    from gearlang.report.assemble import derivations, renderer
    result = run()
    text = "".join(renderer(fmt)(d) for fmt in ("text", "md", "latex", "html")
                   for d in derivations(result, "reducer.gear"))
    assert "lead angle" in text and "Worm pair: each axis" in text
    assert "efficiency, worm driving" in text


def test_cad_builds_worm_meshes() -> None:
    """`gearlang cad` and `codegen` build worm pairs (tests/test_worm_cad.py, test_cad_codegen.py)."""
    from gearlang.cad.layout.mapping import cad_diagnostics
    result = run()
    assert cad_diagnostics(result.model.trains[0]) == []


def test_cad_refuses_a_shifted_worm_wheel() -> None:
    """The CAD room builds unshifted wheels only: a located cad-unsupported-mesh on the shift."""
    from gearlang.cad.layout.mapping import cad_diagnostics
    result = run(wheel="teeth = 40, profile_shift = 0.5")
    found = cad_diagnostics(result.model.trains[0])
    assert [d.code for d in found] == ["cad-unsupported-mesh"]
    assert "x = 0.5" in found[0].message and found[0].span is not None


def test_centre_distance_help_names_the_shift_that_fits() -> None:
    """x2 = (a' - a) / m_x = (90 - 100) / 4 = -2.5; with it the pair meshes at 90 mm."""
    result = run(attrs="kind = worm, center_distance = 90mm")
    found = next(d for d in result.diagnostics if d.code == "worm-center-distance-mismatch")
    assert "`profile_shift = -2.5`" in found.help
    fixed = run(wheel="teeth = 40, profile_shift = -2.5", attrs="kind = worm, center_distance = 90mm")
    assert "worm-center-distance-mismatch" not in codes(fixed)
    assert the_pair(fixed).value("center_distance") == pytest.approx(0.090)


def test_a_worm_mesh_takes_no_transmission_function() -> None:
    result = analyze(WORM.format(worm="starts = 2, diameter_factor = 10, hand = right", wheel="teeth = 40",
                                 mesh="w -- wheel", attrs="kind = worm").replace(
        "(kind = worm)", "(kind = worm) g(v) = 1/20"))
    assert "worm-transmission" in codes(result)


def test_shaft_angle_of_90_degrees_is_accepted() -> None:
    assert "worm-shaft-angle" not in codes(run(attrs="kind = worm, shaft_angle = 90deg"))


def test_the_mechanism_table_names_the_worm_and_its_starts() -> None:
    """The worm's body was listed as a `gear` with `2` teeth: its teeth are its starts z1."""
    from gearlang.report.assemble import derivations, merge, renderer
    document = merge(derivations(run(), "t.gear"), "t")
    text = renderer("text")(document)
    rows: dict[str, list[str]] = {}   # the body table comes before the mesh table
    for line in text.splitlines():
        if line.strip().startswith("| `"):
            rows.setdefault(line.split("|")[1].strip(), [c.strip() for c in line.split("|")[2:5]])
    assert rows["`w`"] == ["worm", "2 starts", "1"]
    assert rows["`wheel`"] == ["gear", "40", "1"]


def test_a_worm_with_no_core_is_refused_and_the_suggested_lead_angle_has_one() -> None:
    """4 starts at a 60 deg lead angle, m = 2 mm: q = 4 / tan 60deg = 2.309, so by hand
    r_f = q m / 2 - 1.25 m = -0.19 mm, which was accepted (found by a review, H35)."""
    from gearlang.analysis.api import analyze_compilation
    from gearlang.frontend import compile_text

    def run(lead: str):
        text = ("train t {\n    module 2mm\n    ground frame\n"
                f"    worm w (starts = 4, lead_angle = {lead}, hand = left)\n"
                "    gear g (teeth = 30, hand = left)\n    revolute w, g -> frame\n    mesh w -- g\n}\n")
        return analyze_compilation(compile_text(text, "w.gear"))
    thin = run("60deg")
    (found,) = [d for d in thin.diagnostics if d.code == "worm-too-thin"]
    q = 4 / math.tan(math.radians(60))
    assert f"{q * 2 / 2 - 2.5:.4g} mm" in found.message
    suggested = found.help.split("`lead_angle = ")[1].split("`")[0]
    assert 4 / math.tan(math.radians(float(suggested.removesuffix("deg")))) >= 6
    assert "worm-too-thin" not in [d.code for d in run(suggested).diagnostics]
