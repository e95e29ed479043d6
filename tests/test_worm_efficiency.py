"""Worm meshes in the power flow (issue 15, items 2 and 4): a worm drive's efficiency is
tan(gamma) / tan(gamma + rho') with the worm driving and tan(gamma - rho') / tan(gamma)
with the wheel driving (rho' = atan(mu / cos(alpha_n)), tan(gamma) = z1 / q); a pair with
gamma <= rho' cannot be driven from the wheel. Expected values are computed here with
`math` from those formulas (Niemann; DIN 3975's worked example: z1 = 2, q = 10)."""

from __future__ import annotations

import math

import pytest

from gearlang.analysis.api import analyze


def worm_train(block: str, starts: int = 2, q: int = 10, hand: str = "right", mu: str = "0.05") -> str:
    return f"""
train box {{
    module 4mm
    ground frame
    worm   w     (starts = {starts}, diameter_factor = {q}, hand = {hand})
    gear   wheel (teeth = 40)
    revolute w, wheel -> frame
    mesh w -- wheel (kind = worm, friction = {mu})
    {block}
}}
"""


def efficiencies(text: str):
    result = analyze(text)
    assert not result.has_errors, [d.message for d in result.diagnostics]
    return result, result.trains[0].efficiency


def by_hand(starts: int, q: int, mu: float) -> tuple[float, float]:
    gamma = math.atan(starts / q)
    rho = math.atan(mu / math.cos(math.radians(20)))
    return math.tan(gamma) / math.tan(gamma + rho), math.tan(gamma - rho) / math.tan(gamma)


def test_worm_driving_gives_tan_gamma_over_tan_gamma_plus_rho() -> None:
    result, (e,) = efficiencies(worm_train("analyze { input w  output wheel  drive w = 1450rpm, 20N*m }"))
    eta, _ = by_hand(2, 10, 0.05)
    assert float(e.efficiency) == pytest.approx(eta, rel=1e-12)          # 0.7815
    assert float(e.output_torque) == pytest.approx(-20 * 20 * eta, rel=1e-12)   # -T_in / g eta, g = 1/20
    power_in = 20 * 1450 * 2 * math.pi / 60
    assert float(e.heat) == pytest.approx(power_in * (1 - eta), rel=1e-12)
    assert [m.driver for m in e.meshes] == ["w"]
    assert "friction-needs-geometry" not in {d.code for d in result.diagnostics}


def test_wheel_driving_gives_tan_gamma_minus_rho_over_tan_gamma() -> None:
    _, (e,) = efficiencies(worm_train("analyze { input wheel  output w }"))
    _, eta_back = by_hand(2, 10, 0.05)
    assert float(e.efficiency) == pytest.approx(eta_back, rel=1e-12)     # 0.7262, not 0.7815
    assert [m.driver for m in e.meshes] == ["wheel"]


def test_a_left_hand_worm_is_the_same_both_ways_round() -> None:
    """The hand changes the sign of g, not the efficiency."""
    _, (e,) = efficiencies(worm_train("analyze { input w  output wheel }", hand="left"))
    assert float(e.efficiency) == pytest.approx(by_hand(2, 10, 0.05)[0], rel=1e-12)


def test_a_self_locking_worm_cannot_be_driven_from_its_wheel() -> None:
    """z1 = 1, q = 20: gamma = 2.86 deg below rho' = 4.87 deg at mu = 0.08."""
    forward = worm_train("analyze { input w  output wheel }", starts=1, q=20, mu="0.08")
    _, (e,) = efficiencies(forward)
    assert float(e.efficiency) == pytest.approx(by_hand(1, 20, 0.08)[0], rel=1e-12)   # 0.368
    result = analyze(worm_train("analyze { input wheel  output w }", starts=1, q=20, mu="0.08"))
    (back,) = result.trains[0].efficiency
    assert back.self_locking and back.efficiency is None


def test_a_worm_then_a_spur_stage_multiplies_the_two() -> None:
    """The wheel and a 20-tooth pinion on one shaft, driving a 60-tooth gear at eta 0.98."""
    text = """
train box {
    module 4mm
    ground frame
    worm w (starts = 2, diameter_factor = 10, hand = right)
    body shaft { gear wheel (teeth = 40)
                 gear p (teeth = 20) }
    gear q (teeth = 60)
    revolute w, shaft, q -> frame
    mesh w -- wheel (kind = worm, friction = 0.05)
    mesh p -- q (efficiency = 0.98)
    analyze { input w  output q }
}
"""
    _, (e,) = efficiencies(text)
    assert float(e.efficiency) == pytest.approx(by_hand(2, 10, 0.05)[0] * 0.98, rel=1e-12)
    assert [m.driver for m in e.meshes] == ["w", "p"]
