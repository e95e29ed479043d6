"""A pinion on a rack has its teeth checked as on a wheel (pairs.py `_rack`): pointed teeth
are a `tooth-tip-fault`, a tip land under 0.2 m_n is `thin-tips`. Until session 15 the rack
branch never asked, and an 8-tooth pinion at x = +1.5 read a contact ratio on its rack.

By hand (ISO 21771), m 2 mm, 20 deg, 8 teeth: r = 8 mm, r_b = r cos 20 = 7.518 mm; a rack
needs no tip shortening, so r_a = r + m (1 + x); s_t = m (pi/2 + 2 x tan 20); cos a_at =
r_b / r_a; s_at = 2 r_a (s_t / 2r + inv 20 - inv a_at) (a spur gear: s_an = s_at).
"""

from __future__ import annotations

import math

import pytest

from gearlang.analysis.api import analyze

SPEC = """train t {
    module 2mm
    face_width 20mm
    ground frame
    gear a (teeth = 8, profile_shift = X)
    KIND b (teeth = 40)
    revolute a -> frame
    JOINT b -> frame
    mesh a -- b
}
"""


def _inv(a: float) -> float:
    return math.tan(a) - a


def tip_land_mm(x: float, z: int = 8, m: float = 2.0) -> float:
    """s_at of an unshortened spur pinion, in mm, by the formula above."""
    a = math.radians(20)
    r = m * z / 2
    r_a, r_b = r + m * (1 + x), r * math.cos(a)
    s_t = m * (math.pi / 2 + 2 * x * math.tan(a))
    return 2 * r_a * (s_t / (2 * r) + _inv(a) - _inv(math.acos(r_b / r_a)))


def _diagnostics(tmp_path, x: float, kind: str = "rack", joint: str = "prismatic"):
    spec = tmp_path / f"{kind}.gear"
    spec.write_text(SPEC.replace("KIND", kind).replace("JOINT", joint).replace("X", str(x)), encoding="utf-8")
    return analyze(spec).diagnostics


def test_a_pointed_pinion_is_a_tooth_fault_on_a_wheel_and_on_a_rack(tmp_path) -> None:
    assert tip_land_mm(1.5) < 0
    assert "tooth-tip-fault" in {d.code for d in _diagnostics(tmp_path, 1.5, "gear", "revolute")}
    on_rack = _diagnostics(tmp_path, 1.5)
    (fault,) = [d for d in on_rack if d.code == "tooth-tip-fault"]
    shown = float(fault.message.split("tip thickness ")[1].split(" mm")[0])
    assert shown == pytest.approx(tip_land_mm(1.5), rel=1e-3)
    assert not {"contact-ratio-low", "contact-ratio-too-low"} & {d.code for d in on_rack}


@pytest.mark.parametrize("x", [0.4, 0.5])
def test_a_nearly_pointed_pinion_on_a_rack_gets_thin_tips(tmp_path, x: float) -> None:
    land = tip_land_mm(x)
    assert 0 < land < 0.2 * 2.0
    (thin,) = [d for d in _diagnostics(tmp_path, x) if d.code == "thin-tips"]
    assert f"tip land {land:.3g} mm" in thin.message


def test_a_sound_pinion_on_a_rack_has_neither(tmp_path) -> None:
    assert tip_land_mm(0.3) > 0.2 * 2.0
    codes = {d.code for d in _diagnostics(tmp_path, 0.3)}
    assert not {"tooth-tip-fault", "thin-tips"} & codes


HELICAL = """train t {
    module 2mm
    face_width 20mm
    ground frame
    gear a (teeth = 20, helix = 20deg, hand = right)
    rack b (teeth = 40RACK)
    revolute a -> frame
    prismatic b -> frame
    mesh a -- b
}
"""


@pytest.mark.parametrize("rack, refused", [
    ("", "helix-angle-mismatch"),                       # a spur rack under a helical pinion
    (", helix = 15deg, hand = left", "helix-angle-mismatch"),
    (", helix = 20deg, hand = right", "helix-hand"),    # both right-handed
    (", helix = 20deg, hand = left", None),
    (", helix = 20deg", None),                          # no hand written: built to match
])
def test_a_helical_rack_takes_its_pinions_helix_and_the_other_hand(tmp_path, rack: str, refused) -> None:
    """The rack's pitch along its length is pi m_n / cos(beta_rack); the pinion's transverse
    pitch pi m_n / cos(20 deg): at 0 and 15 deg they differ by 6.4 % and 2.7 %, and the teeth
    cannot stay in mesh (gearlang cad --check saw the overlap). Hands pair as gear makers'
    catalogues pair them: a right-hand pinion on a left-hand rack."""
    pinion_pitch = math.pi * 2 / math.cos(math.radians(20))
    for beta in (0, 15):
        assert abs(math.pi * 2 / math.cos(math.radians(beta)) / pinion_pitch - 1) > 0.02
    spec = tmp_path / "helical.gear"
    spec.write_text(HELICAL.replace("RACK", rack), encoding="utf-8")
    codes = [d.code for d in analyze(spec).diagnostics if d.severity.value == "error"]
    assert codes == ([] if refused is None else [refused])
