"""Pair geometry against published worked examples and independent calculations.

References (printed numbers are quoted in each test):
- KHK / SDP-SI "Elements of Metric Gear Technology", Table 4-? profile-shifted spur pair
  (reproduced at bolsover.com "Profile Shifted External Spur Gears"): m 3, 20 deg, z 12/24,
  x 0.6/0.36 -> inv a_w 0.034317, a_w 26.0888 deg, y 0.83333, a_x 56.500, d_w 37.667/75.333,
  d_a 44.840/79.400, d_f 32.100/66.660, contact ratio 1.202.
- A profile-shift spreadsheet (scribd "Centre distance of profile shifted gear calc"):
  internal z 17/96, m 14, x 0.2/0.5 -> a_w 21.1251 deg, 557.0887 mm;
  external z 30/78, m 16, x 0/0.05 -> a_w 20.1446 deg, 864.7972 mm.
- ISO 21771:2007 worked helical pair (scribd "Gear generating profile shift calculations"):
  z 31/30, m_n 3.5, a_n 20 deg, reference centre 114.3447 mm (=> beta = 21 deg),
  a_t 21.29906 deg, x1 + x2 = 0.651877131252 -> a_w 116.5 mm, a_wt 23.8707609654 deg.
- Minimum teeth free of undercut, full depth: 2k/sin^2(phi) (Shigley Eq. 13-11 for a rack):
  17.10 at 20 deg, 31.9 at 14.5 deg, 11.2 at 25 deg; compared exactly, so 18, 32 and 12
  teeth (KHK and AGMA quote 17 at 20 deg, accepting a 0.006 m undercut).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from gearlang.analysis.geometry.pairs import analyze_pairs, pitch_radii_from_ratio, signed_spiral
from gearlang.analysis.geometry.involute import ToothGeometry, minimum_teeth
from gearlang.model import GearKind, Hand, MeshKind
from test_pairs_kit import DEG, MM, gear, mesh, tooth_system, train

R = sympy.Rational


def pair_of(g1, g2, **kw):
    kind = kw.pop("kind", MeshKind.EXTERNAL)
    pairs, diags = analyze_pairs(train([g1, g2], [mesh(g1.name, g2.name, kind=kind, **kw)]), None)
    return pairs[0], diags


def codes(diags):
    return [d.code for d in diags]


def test_khk_profile_shifted_spur_pair():
    # forward from the shifts (KHK's own table: inv a_w 0.034316, a_w 26.0886 deg, a_x 56.4999)
    g1, g2 = gear("p", 12, module=3 * MM, x=R(6, 10)), gear("w", 24, module=3 * MM, x=R(36, 100))
    forward, _ = pair_of(g1, g2)
    assert math.degrees(forward.value("operating_pressure_angle")) == pytest.approx(26.0886, abs=5e-5)
    assert forward.value("center_distance") * 1000 == pytest.approx(56.4999, abs=5e-5)
    # bolsover.com designs from the working centre distance 56.500 (x1 + x2 = 0.960 rounded):
    # a_w 26.0888 deg, tips 44.840 / 79.400, contact ratio 1.202
    p, diags = pair_of(g1, g2, center_distance=R(565, 10) * MM)
    assert math.degrees(p.value("operating_pressure_angle")) == pytest.approx(26.0888, abs=5e-5)
    assert p.value("center_distance") * 1000 == pytest.approx(56.500, abs=5e-4)
    assert 2 * p.value("operating_pitch_radius_a") * 1000 == pytest.approx(37.667, abs=5e-4)
    assert 2 * p.value("operating_pitch_radius_b") * 1000 == pytest.approx(75.333, abs=5e-4)
    assert 2 * p.value("tip_radius_a") * 1000 == pytest.approx(44.840, abs=5e-3)
    assert 2 * p.value("tip_radius_b") * 1000 == pytest.approx(79.400, abs=5e-3)
    assert 2 * p.exact("root_radius_a") * 1000 == R(321, 10)      # 32.100
    assert 2 * p.exact("root_radius_b") * 1000 == R(6666, 100)    # 66.660
    assert p.contact_ratio == pytest.approx(1.202, abs=5e-4)
    assert "undercut" not in codes(diags)


def test_spreadsheet_internal_and_external_working_pressure_angles():
    p, _ = pair_of(gear("p", 17, module=14 * MM, x=R(2, 10)),
                   gear("r", 96, module=14 * MM, x=R(5, 10), kind=GearKind.INTERNAL), kind=MeshKind.INTERNAL)
    assert math.degrees(p.value("operating_pressure_angle")) == pytest.approx(21.1251, abs=1e-4)
    assert p.value("center_distance") * 1000 == pytest.approx(557.0887, abs=1e-4)
    q, _ = pair_of(gear("p", 30, module=16 * MM), gear("w", 78, module=16 * MM, x=R(5, 100)))
    assert math.degrees(q.value("operating_pressure_angle")) == pytest.approx(20.1446, abs=1e-4)
    assert q.value("center_distance") * 1000 == pytest.approx(864.7972, abs=1e-4)


def test_iso21771_helical_working_centre_distance():
    mn = R(35, 10) * MM
    g1 = gear("p", 31, module=mn, helix=21 * DEG, hand=Hand.RIGHT, x=R(291, 1000))
    g2 = gear("w", 30, module=mn, helix=21 * DEG, hand=Hand.LEFT, x=R("0.360877131252"))
    p, diags = pair_of(g1, g2)
    assert p.value("reference_center_distance") * 1000 == pytest.approx(114.3447280708, abs=1e-8)
    assert math.degrees(p.value("pressure_angle_transverse")) == pytest.approx(21.2990642859, abs=1e-9)
    assert p.value("center_distance") * 1000 == pytest.approx(116.5, abs=1e-8)
    assert math.degrees(p.value("operating_pressure_angle")) == pytest.approx(23.8707609654, abs=1e-9)
    assert "helix-hand" not in codes(diags)


def _numpy_contact_ratio(z1, z2, m, alpha, ha1=1.0, ha2=1.0, internal=False):
    """Contact ratio by plane geometry: place the gears, intersect the line of action
    with both tip circles numerically, divide by the base pitch (unshifted pairs)."""
    r1, r2 = z1 * m / 2, z2 * m / 2
    e = (r2 - r1) if internal else (r1 + r2)
    o1 = numpy.array([0.0, 0.0])
    o2 = numpy.array([-e, 0.0]) if internal else numpy.array([e, 0.0])
    p = numpy.array([r1, 0.0])
    u = numpy.array([math.sin(alpha), math.cos(alpha)])
    ra1 = r1 + ha1 * m
    ra2 = (r2 - ha2 * m) if internal else (r2 + ha2 * m)

    def hits(centre, radius):
        # |p + t u - c|^2 = R^2
        d = p - centre
        b, c = 2 * d.dot(u), d.dot(d) - radius ** 2
        disc = math.sqrt(b * b - 4 * c)
        return sorted([(-b - disc) / 2, (-b + disc) / 2])

    t1 = [t for t in hits(o1, ra1) if t > 0][0]                 # pinion tip, recess side
    t2s = hits(o2, ra2)
    t2 = max(t for t in t2s if t < 0) if not internal else max(t for t in t2s if t < 0)
    return (t1 - t2) / (math.pi * m * math.cos(alpha))


@pytest.mark.parametrize("z1, z2", [(19, 42), (20, 45), (24, 60), (30, 30)])
def test_contact_ratio_matches_plane_geometry(z1, z2):
    p, _ = pair_of(gear("p", z1, module=6 * MM), gear("w", z2, module=6 * MM))
    assert p.contact_ratio == pytest.approx(_numpy_contact_ratio(z1, z2, 6e-3, math.radians(20)), rel=1e-12)


def test_internal_contact_ratio_matches_plane_geometry():
    p, diags = pair_of(gear("p", 24, module=2 * MM), gear("r", 80, module=2 * MM, kind=GearKind.INTERNAL),
                       kind=MeshKind.INTERNAL)
    nominal = _numpy_contact_ratio(24, 80, 2e-3, math.radians(20), internal=True)
    assert p.value("contact_ratio_nominal") == pytest.approx(nominal, rel=1e-12)
    # the ring's tip reaches 3.28 m along the line of action from the pitch point, deeper than
    # a rack's tip line (h_a/sin a = 2.92 m) that ends the planet's generated involute: contact
    # stops at the planet's form circle, and the fillet contact is reported
    m, a = 2e-3, math.radians(20)
    approach = 2.924 * m  # r_w1 sin a - sqrt(r_F^2 - r_b^2) = h_F0 / sin a for x = 0, h_F0 = 1.0 m
    recess = math.sqrt(26e-3 ** 2 - (24e-3 * math.cos(a)) ** 2) - 24e-3 * math.sin(a)
    assert p.contact_ratio == pytest.approx((recess + (1.25 - 0.38 * (1 - math.sin(a))) * m / math.sin(a))
                                            / (math.pi * m * math.cos(a)), rel=1e-9)
    assert approach == pytest.approx(1.0 * m / math.sin(a), rel=1e-3)
    assert "tip-interference" in codes(diags)


def test_rack_contact_ratio_by_hand():
    # pinion 20 teeth m 2, rack addendum 1 m: g = sqrt(ra^2 - rb^2) - r sin a + m / sin a
    p, _ = pair_of(gear("p", 20), gear("k", None if False else 1, kind=GearKind.RACK), kind=MeshKind.RACK)
    m, a = 2e-3, math.radians(20)
    r, ra, rb = 20e-3, 22e-3, 20e-3 * math.cos(a)
    hand = (math.sqrt(ra ** 2 - rb ** 2) - r * math.sin(a) + m / math.sin(a)) / (math.pi * m * math.cos(a))
    assert p.contact_ratio == pytest.approx(hand, rel=1e-12)


@pytest.mark.parametrize("degrees, expected", [(20, 18), (R(29, 2), 31), (25, 12)])
def test_minimum_teeth_full_depth(degrees, expected):
    # DIN 3960's limit, compared exactly (issue 11.13): the rack's straight flank ends at
    # h = h_fP* - rho_fP* (1 - sin a) = 1.25 - 0.38 (1 - sin a) modules, and z_min = 2 h /
    # sin^2(a): 17.097 at 20 deg -> 18 (the handbooks' 17 accepts a slight undercut), 30.8 at
    # 14.5 deg with this rack's fillet -> 31 (Shigley's 2/sin^2 = 31.9 ignores the fillet, a
    # review found: H35), 11.5 at 25 deg -> 12.
    a = degrees * DEG
    h = 1.25 - 0.38 * (1 - math.sin(float(a)))
    assert math.ceil(2 * h / math.sin(float(a)) ** 2) == expected        # by hand
    t = ToothGeometry(sympy.Integer(expected), MM, MM, a, a, sympy.Integer(0), sympy.Integer(0),
                      sympy.Integer(1), R(5, 4), R(38, 100), False)
    assert minimum_teeth(t.minimum_teeth_exact()) == expected
    system = tooth_system(pressure_angle=a)
    _, ok = pair_of(gear("p", expected, pressure_angle=a, system=system),
                    gear("w", 100, pressure_angle=a, system=system))
    _, bad = pair_of(gear("p", expected - 1, pressure_angle=a, system=system),
                     gear("w", 100, pressure_angle=a, system=system))
    assert "undercut" not in codes(ok)
    assert "undercut" in codes(bad)


def test_profile_shift_removes_undercut():
    # z_min = 2 (1 - x)/sin^2(20 deg): x = 0.3 -> 11.97, so 12 teeth are free of undercut
    _, diags = pair_of(gear("p", 12, x=R(3, 10)), gear("w", 60))
    assert "undercut" not in codes(diags)
    _, diags = pair_of(gear("p", 12), gear("w", 60))
    undercut = [d for d in diags if d.code == "undercut"]
    # x = 1 - 12 sin^2(20 deg)/2 = 0.29813 cures it: the help rounds up, so that it does
    assert undercut and "profile_shift = 0.299" in undercut[0].help
    _, diags = pair_of(gear("p", 12, x=R(299, 1000)), gear("w", 60))
    assert "undercut" not in codes(diags)
    _, diags = pair_of(gear("p", 12, x=R(298, 1000)), gear("w", 60))
    assert "undercut" in codes(diags)


def test_seventeen_teeth_at_twenty_degrees_are_undercut():
    # issue 11.13: z_min = 2(h - x)/sin^2(20 deg) = 17.097 at x = 0, h = 1.25 - 0.38 (1 -
    # sin 20deg), so 17 teeth are (just) undercut: the end of the rack's straight flank
    # passes the interference point by m (h - 17 sin^2(20 deg)/2) = 2 mm * 0.00565 = 0.0113 mm
    _, diags = pair_of(gear("p", 17), gear("w", 60))
    (undercut,) = [d for d in diags if d.code == "undercut"]
    assert "fewer than 18 teeth" in undercut.label
    depth = 2 * (1.25 - 0.38 * (1 - math.sin(math.radians(20))) - 17 * math.sin(math.radians(20)) ** 2 / 2)
    assert f"{depth:.3g} mm" in " ".join(undercut.notes)
    _, diags = pair_of(gear("p", 18), gear("w", 60))
    assert "undercut" not in codes(diags)


def test_bevel_undercut_counts_virtual_teeth():
    # issue 11.8: 16/10 at 90 deg: tan d1 = 16/10, z_v = 16/cos(57.99 deg) = 30.19 (no
    # undercut), 10/cos(32.01 deg) = 11.79 < 17.10 (undercut), by Tredgold's back cone
    p, diags = pair_of(gear("side", 16), gear("pinion", 10), kind=MeshKind.BEVEL,
                       shaft_angle=90 * DEG)
    d1 = math.atan(16 / 10)
    assert p.value("virtual_teeth_a") == pytest.approx(16 / math.cos(d1), rel=1e-12)
    assert 16 / math.cos(d1) == pytest.approx(30.19, abs=5e-3)
    undercut = [d for d in diags if d.code == "undercut"]
    assert [d.message.split("`")[1] for d in undercut] == ["pinion"]
    assert "11.79 virtual teeth" in undercut[0].message
    # 16 against 16 at 90 deg have z_v = 16 sqrt(2) = 22.6: no undercut, though 16 teeth
    # on a spur pair are
    _, diags = pair_of(gear("a", 16), gear("b", 16), kind=MeshKind.BEVEL, shaft_angle=90 * DEG)
    assert "undercut" not in codes(diags)



def test_bevel_contact_ratio_on_tredgolds_back_cone():
    """20/40 at 90 deg: tan d1 = 20/40, d2 = 90 deg - d1; the back-cone spur pair has
    z_v = z / cos(delta) teeth (Tredgold), and its contact ratio, written here for a
    standard 20 deg full-depth pair of module 1, is 1.712 (z * cos(delta) would give 1.528)."""
    p, _ = pair_of(gear("pinion", 20), gear("wheel", 40), kind=MeshKind.BEVEL, shaft_angle=90 * DEG)
    d1 = math.atan(20 / 40)
    zv1, zv2 = 20 / math.cos(d1), 40 / math.cos(math.pi / 2 - d1)
    a = 20 * DEG
    r1, r2 = zv1 / 2, zv2 / 2
    approach = math.sqrt((r1 + 1) ** 2 - (r1 * math.cos(a)) ** 2)
    recess = math.sqrt((r2 + 1) ** 2 - (r2 * math.cos(a)) ** 2)
    expected = (approach + recess - (r1 + r2) * math.sin(a)) / (math.pi * math.cos(a))
    assert expected == pytest.approx(1.712, abs=5e-4)
    assert float(p.value("contact_ratio_transverse")) == pytest.approx(expected, rel=1e-9)


HELICAL = """
import std.tooth_systems.iso53
train helical_pair {
    tooth_system iso53
    module 2mm
    pressure_angle 20deg
    helix 20deg
    face_width 20mm
    ground frame
    gear pinion (teeth = 20, hand = right)
    gear wheel  (teeth = 40, hand = left)
    revolute pinion -> frame
    revolute wheel  -> frame
    mesh pinion -- wheel
}
"""


def test_helical_example_against_its_hand_derivation():
    from gearlang.frontend import compile_text
    model = compile_text(HELICAL, "helical.gear").model
    pairs, diags = analyze_pairs(model.trains[0], None)
    p = pairs[0]
    # by hand (the library room's examples/seed/helical.gear header): m_t 2.1284, a_t 21.173 deg, E 63.851, dv 0.3420 rad,
    # p_a 18.371, m_a 1.089, m_t 1.504, total 2.593 (F sin(psi)/(pi m_n) by hand)
    assert p.value("module_transverse") * 1000 == pytest.approx(2.1284, abs=1e-4)
    assert math.degrees(p.value("pressure_angle_transverse")) == pytest.approx(21.173, abs=1e-3)
    assert p.value("center_distance") * 1000 == pytest.approx(63.851, abs=1e-3)
    assert p.value("angular_offset") == pytest.approx(0.3420, abs=1e-4)
    assert p.value("axial_pitch") * 1000 == pytest.approx(18.371, abs=1e-3)
    assert p.value("contact_ratio_axial") == pytest.approx(20 * math.sin(math.radians(20)) / (2 * math.pi), rel=1e-12)
    assert p.value("contact_ratio_transverse") == pytest.approx(1.504, abs=1e-3)
    assert p.contact_ratio == pytest.approx(2.593, abs=1e-3)
    assert not [d for d in diags if d.severity.value == "error"]


def test_helix_hands():
    kw = dict(helix=20 * DEG, face_width=20 * MM)
    _, same = pair_of(gear("p", 20, hand=Hand.RIGHT, **kw), gear("w", 40, hand=Hand.RIGHT, **kw))
    _, opposite = pair_of(gear("p", 20, hand=Hand.RIGHT, **kw), gear("w", 40, hand=Hand.LEFT, **kw))
    _, internal = pair_of(gear("p", 20, hand=Hand.RIGHT, **kw),
                          gear("r", 80, hand=Hand.RIGHT, kind=GearKind.INTERNAL, **kw), kind=MeshKind.INTERNAL)
    _, herring = pair_of(gear("p", 20, hand=Hand.RIGHT, herringbone=True, **kw),
                         gear("w", 40, hand=Hand.RIGHT, herringbone=True, **kw))
    _, bones = pair_of(gear("p", 20, hand=Hand.RIGHT, herringbone=True, **kw),
                       gear("w", 40, hand=Hand.LEFT, herringbone=True, **kw))
    assert "helix-hand" in codes(same)
    assert "helix-hand" not in codes(opposite)
    assert "helix-hand" not in codes(internal)
    # issue 11.6: two herringbones with the same hand have their V's pointing the same way
    # (they interfere: `cad --check` measured 3.5 mm^3 at every pose); this used to pass
    assert "helix-hand" in codes(herring) and "helix-hand" not in codes(bones)
    _, mismatch = pair_of(gear("p", 20, hand=Hand.RIGHT, **kw),
                          gear("w", 40, hand=Hand.LEFT, helix=15 * DEG, face_width=20 * MM))
    assert "helix-angle-mismatch" in codes(mismatch)


def test_crossed_helical_shaft_angle_is_the_spiral_sum():
    # seed §1.10.2: shaft angle psi_i + psi_o; two right-hand 45 deg gears cross at 90 deg
    g1 = gear("p", 20, helix=45 * DEG, hand=Hand.RIGHT)
    g2 = gear("w", 20, helix=45 * DEG, hand=Hand.RIGHT)
    p, diags = pair_of(g1, g2, kind=MeshKind.CROSSED, shaft_angle=90 * DEG)
    assert p.exact("shaft_angle") == sympy.pi / 2
    assert p.value("center_distance") == pytest.approx(2 * 20 * 2e-3 / (2 * math.cos(math.pi / 4)), rel=1e-12)
    assert "shaft-angle-mismatch" not in codes(diags)
    _, bad = pair_of(g1, g2, kind=MeshKind.CROSSED, shaft_angle=60 * DEG)
    assert "shaft-angle-mismatch" in codes(bad)


def test_bevel_pitch_cones():
    p, _ = pair_of(gear("p", 20), gear("w", 40), kind=MeshKind.BEVEL, shaft_angle=90 * DEG)
    assert p.value("pitch_cone_angle_a") == pytest.approx(math.atan(20 / 40), rel=1e-12)
    assert p.value("pitch_cone_angle_b") == pytest.approx(math.atan(40 / 20), rel=1e-12)
    assert p.value("cone_distance") == pytest.approx(math.hypot(20e-3, 40e-3), rel=1e-12)
    assert 1.0 < p.contact_ratio < 2.5
    # the JSON (docs/json.md, `pairs`) in degrees and mm: tan d1 = 20/40, tan d2 = 40/20
    j = p.to_json()
    assert j["pitch_cone_angle"] == {"a": pytest.approx(math.degrees(math.atan(0.5)), rel=1e-12),
                                     "b": pytest.approx(math.degrees(math.atan(2.0)), rel=1e-12)}
    assert j["cone_distance"] == pytest.approx(math.hypot(20, 40), rel=1e-12)


def test_bevel_cone_past_90_degrees():
    """Shaft angle 120 deg, 40 against 16 teeth: the cones meet along one line, so
    r1 sin(S - d1) = r2 sin(d1) with d1 past 90 deg (an internal bevel gear). Solved here
    by bisection; the old atan form gave a negative cone angle and a complex contact ratio."""
    p, _ = pair_of(gear("a", 40), gear("b", 16), kind=MeshKind.BEVEL, shaft_angle=120 * DEG)
    s, lo, hi = math.radians(120), math.radians(90), math.radians(120)
    for _ in range(200):
        mid = (lo + hi) / 2
        if 40 * math.sin(s - mid) - 16 * math.sin(mid) > 0:
            lo = mid
        else:
            hi = mid
    assert p.value("pitch_cone_angle_a") == pytest.approx(lo, rel=1e-12)
    assert math.degrees(lo) == pytest.approx(96.5868, abs=1e-4)
    assert p.value("pitch_cone_angle_b") == pytest.approx(s - lo, rel=1e-12)
    assert p.value("contact_ratio_total") is None
    assert any("contact ratio not computed" in n and "`a`" in n for n in p.notes)


def test_diametral_pitch_shown_in_inverse_inches():
    module = sympy.Rational(127, 5000) / 10          # P_d = 10/in
    p, _ = pair_of(gear("p", 20, module=module, pitch_spec="diametral_pitch"),
                   gear("w", 40, module=module, pitch_spec="diametral_pitch"))
    row = [r for r in p.rows() if r[0] == "P_d"][0]
    assert row[2] == 10 and row[4] == "1/in"
    assert p.to_json()["diametral_pitch"] == pytest.approx(10.0)
    assert p.value("circular_pitch") == pytest.approx(math.pi * 0.0254 / 10, rel=1e-12)  # p_t = pi/P_d


def test_backlash_from_a_centre_distance_change():
    # zero backlash at a = 60 mm (z 20/40, m 2); run at 60.1 mm
    p, diags = pair_of(gear("p", 20), gear("w", 40), center_distance=R(601, 10) * MM)
    a, a2, alpha = 60e-3, 60.1e-3, math.radians(20)
    aw = math.acos(a * math.cos(alpha) / a2)
    inv = lambda x: math.tan(x) - x  # noqa: E731
    # independent: tooth thicknesses on the new operating pitch circles (Dudley):
    # s_w = d_w (s/d + inv a - inv a_w), s = pi m / 2; backlash = p_w - s_w1 - s_w2
    dw1, dw2 = 2 * a2 * 20 / 60, 2 * a2 * 40 / 60
    s = math.pi * 2e-3 / 2
    sw1 = dw1 * (s / 40e-3 + inv(alpha) - inv(aw))
    sw2 = dw2 * (s / 80e-3 + inv(alpha) - inv(aw))
    backlash = math.pi * dw1 / 20 - sw1 - sw2
    assert p.value("backlash_circumferential") == pytest.approx(backlash, rel=1e-9)
    assert p.value("backlash_first_order") == pytest.approx(2 * 0.1e-3 * math.tan(alpha), rel=1e-12)
    assert p.value("backlash_circumferential") == pytest.approx(2 * 0.1e-3 * math.tan(alpha), rel=2e-2)
    _, tight = pair_of(gear("p", 20), gear("w", 40), center_distance=R(599, 10) * MM)
    assert "center-distance-too-small" in codes(tight)


def test_euler_savary_relative_curvature():
    p, _ = pair_of(gear("p", 20), gear("w", 40))
    # Eq. 1.7b with R_i = 20 mm, R_o = 40 mm, phi = 20 deg, in 1/mm
    assert p.to_json()["relative_curvature"] == pytest.approx((1 / 20 + 1 / 40) / math.sin(math.radians(20)))


def test_contact_ratio_and_face_width_checks():
    _, low = pair_of(gear("p", 20), gear("w", 40), center_distance=R(615, 10) * MM)
    assert "contact-ratio-too-low" in codes(low) or "contact-ratio-low" in codes(low)
    _, wide = pair_of(gear("p", 20, face_width=40 * MM), gear("w", 40, face_width=20 * MM))
    msgs = [d.message for d in wide if d.code == "face-width-range"]
    assert len(msgs) == 1 and "`p`" in msgs[0]          # 9 m = 18 mm <= b <= 28 mm = 14 m


def test_internal_interference_limits():
    _, two = pair_of(gear("p", 30), gear("r", 32, kind=GearKind.INTERNAL), kind=MeshKind.INTERNAL)
    assert "internal-interference" in codes(two)
    _, wide = pair_of(gear("p", 24), gear("r", 80, kind=GearKind.INTERNAL), kind=MeshKind.INTERNAL)
    assert "internal-interference" not in codes(wide)
    assert "involute-interference" not in codes(wide)
    _, hub = pair_of(gear("p", 18, module=MM), gear("r", 54, module=MM, kind=GearKind.INTERNAL),
                     kind=MeshKind.INTERNAL)
    # KHK: z1/z2 >= 1 - tan(a_a2)/tan(a_w); 18/54 = 0.333 < 1 - 0.2232/0.3640 = 0.387
    assert "involute-interference" in codes(hub) and "internal-interference" not in codes(hub)



@pytest.mark.parametrize("z1, z2, x_ring", [(23, 39, 0), (15, 31, 0), (30, 34, 0), (20, 38, R(-2, 10))])
def test_internal_interference_help_names_the_fewest_ring_teeth_that_clear(z1, z2, x_ring):
    """G6 of the oracle run: the help said "at least 10-12" where a 23-tooth pinion needs 17
    (the scan over z1 15..70 at module 2 found 17-19). The count it now gives must clear and
    one tooth fewer must not, with the same shift."""
    def interferes(teeth):
        ring = gear("r", teeth, kind=GearKind.INTERNAL, x=x_ring)
        _, diags = pair_of(gear("p", z1), ring, kind=MeshKind.INTERNAL)
        return [d for d in diags if d.code == "internal-interference"]
    found = interferes(z2)
    assert found
    need = int(re.search(r"give `r` at least (\d+) teeth \((\d+) more", found[0].help).group(1))
    assert need > z2 and need - z1 == int(re.search(r"\((\d+) more", found[0].help).group(1))
    assert not interferes(need)
    assert interferes(need - 1) or need - 1 == z2



def test_a_six_tooth_difference_fouls_both_ways():
    """30 teeth in 36: inside KHK's internal-gear limits at 20 deg full depth, the tips foul
    as the pinion leaves the mesh (trochoid) and it cannot be slid in radially (trimming);
    30 in 50 clears both (and the help's scan says 47 is the least)."""
    _, tight = pair_of(gear("p", 30), gear("r", 36, kind=GearKind.INTERNAL), kind=MeshKind.INTERNAL)
    (d,) = [d for d in tight if d.code == "internal-interference"]
    assert [n.split(":")[0] for n in d.notes] == ["trochoid interference", "trimming interference"]
    _, wide = pair_of(gear("p", 30), gear("r", 50, kind=GearKind.INTERNAL), kind=MeshKind.INTERNAL)
    assert "internal-interference" not in codes(wide)


@pytest.mark.parametrize("z1, z2", [(50, 51), (40, 42), (33, 35)])
def test_a_ring_one_or_two_teeth_larger_is_interference(z1, z2):
    """They passed with a warning only: at module 2 and no shift a = (z2 - z1) mm, r_a1 =
    z1 + 2 mm, r_a2 = z2 - 2 mm, so r_a1 - a = z1 + 2 - (z2 - z1) >= r_a2 for z2 - z1 <= 2:
    the pinion's tips reach the ring's tips opposite the mesh, where KHK's trochoid and
    trimming conditions have no solution."""
    _, diags = pair_of(gear("p", z1), gear("r", z2, kind=GearKind.INTERNAL), kind=MeshKind.INTERNAL)
    (d,) = [d for d in diags if d.code == "internal-interference"]
    assert d.severity.value == "error" and "opposite the mesh" in d.notes[0]


def test_pitch_line_speed_from_a_drive():
    from gearlang.model import Analysis, Drive
    from test_pairs_kit import SPAN
    drive = Drive("p", 3000 * sympy.pi / 30, None, SPAN)
    block = Analysis(("p",), ("w",), (), (drive,), (), (), SPAN)
    t = train([gear("p", 20), gear("w", 40)], [mesh("p", "w")], analyses=(block,))
    pairs, diags = analyze_pairs(t, None)
    assert pairs[0].value("pitch_line_speed") == pytest.approx(3000 * math.pi / 30 * 0.020, rel=1e-12)
    assert "pitch-line-speed" in codes(diags)


FERGUSSON = """
import std.tooth_systems.iso53
train fergusson {
    tooth_system iso53
    module 1mm
    ground frame
    gear sun (teeth = 18)
    carrier arm
    gear planet (teeth = 27) x 3
    ring ring1 (teeth = 72)
    ring ring2 (teeth = 75)
    revolute sun, arm, ring1, ring2 -> frame
    revolute planet -> arm
    mesh sun -- planet (center_distance = 23.25mm)
    mesh planet -- ring1
    mesh planet -- ring2
}
"""


def _fergusson(text):
    from gearlang.frontend import compile_text
    compilation = compile_text(text, "fergusson.gear")
    assert compilation.model is not None, [d.message for d in compilation.diagnostics]
    return analyze_pairs(compilation.model.trains[0], None)


def test_fergusson_unshifted_reports_the_reconciling_shift():
    # seed Fig. 1.40 with N_s 18, N_p 27, N_r1 72, N_r2 75, m 1: the arm puts the planet at
    # 23.25 mm; by hand (examples/seed/fergusson.gear header, 2026 version):
    # x_s + x_p = x_r1 - x_p = 0.835, x_r2 - x_p = -0.649
    pairs, diags = _fergusson(FERGUSSON)
    by = {p.name: p for p in pairs}
    assert by["planet--ring1"].data["json_shared_axes"]["required_shift_sum"] == pytest.approx(0.835, abs=5e-4)
    assert by["planet--ring2"].data["json_shared_axes"]["required_shift_sum"] == pytest.approx(-0.649, abs=5e-4)
    found = {(d.code, d.severity.value) for d in diags}
    assert ("center-distance-inconsistent", "error") in found      # ring 2 needs 24 mm: jams
    assert ("center-distance-inconsistent", "warning") in found    # ring 1 at 22.5 mm: loose


def test_fergusson_with_the_reconciling_shifts():
    text = FERGUSSON.replace("gear sun (teeth = 18)", "gear sun (teeth = 18, profile_shift = 0.835)")
    text = text.replace("ring ring1 (teeth = 72)", "ring ring1 (teeth = 72, profile_shift = 0.835)")
    text = text.replace("ring ring2 (teeth = 75)", "ring ring2 (teeth = 75, profile_shift = -0.6493)")
    pairs, diags = _fergusson(text)
    assert not [d for d in diags if d.code.startswith("center-distance")]
    by = {p.name: p for p in pairs}
    # header: working pressure angle 24.58 deg (sun-planet, planet-ring1), 14.07 deg (planet-ring2)
    for name, degrees in (("sun--planet", 24.58), ("planet--ring1", 24.58), ("planet--ring2", 14.07)):
        assert math.degrees(by[name].value("operating_pressure_angle")) == pytest.approx(degrees, abs=5e-3)
        assert by[name].value("center_distance") == pytest.approx(23.25e-3, abs=1e-7)


def test_json_block_shape():
    p, _ = pair_of(gear("p", 20, face_width=20 * MM), gear("w", 40, face_width=20 * MM))
    j = p.to_json()
    for key in ("a", "b", "kind", "center_distance", "pitch_radius", "contact_ratio"):
        assert key in j
    assert j["center_distance"] == pytest.approx(60.0)
    assert j["pitch_radius"] == {"a": pytest.approx(20.0), "b": pytest.approx(40.0)}
    assert set(j["contact_ratio"]) == {"transverse", "axial", "total"}
    assert all(len(row) == 5 for row in p.rows())


def test_symbolic_teeth_give_symbolic_radii():
    n = sympy.Symbol("N", positive=True)
    p, diags = pair_of(gear("p", n), gear("w", 2 * n))
    assert sympy.simplify(p.exact("center_distance") - 3 * n * MM) == 0
    assert p.contact_ratio is None and diags == []


# ---------------------------------------------------------------- properties

@settings(max_examples=25, deadline=None)
@given(z1=st.integers(18, 60), z2=st.integers(18, 120), x1=st.integers(-3, 6), x2=st.integers(-3, 6),
       module=st.sampled_from([1, 2, R(5, 2), 4]))
def test_pitch_radii_sum_to_centre_distance(z1, z2, x1, x2, module):
    p, _ = pair_of(gear("p", z1, module=module * MM, x=R(x1, 10)),
                   gear("w", z2, module=module * MM, x=R(x2, 10)))
    e = p.value("center_distance")
    assert p.value("operating_pitch_radius_a") + p.value("operating_pitch_radius_b") == pytest.approx(e, rel=1e-12)
    assert p.value("operating_pitch_radius_a") / p.value("operating_pitch_radius_b") == pytest.approx(z1 / z2)


@settings(max_examples=30, deadline=None)
@given(g=st.fractions(min_value=-5, max_value=5).filter(lambda f: f != 1 and f != 0),
       e=st.integers(1, 500))
def test_eq_1_5_pitch_point(g, e):
    ui, uo = pitch_radii_from_ratio(sympy.Integer(e), sympy.Rational(g.numerator, g.denominator))
    assert ui + uo == e                                   # E = u_pi + u_po, signed
    assert ui / uo == -sympy.Rational(g.numerator, g.denominator)  # g = -u_pi/u_po (Eq. 1.5)


@settings(max_examples=15, deadline=None)
@given(z1=st.integers(20, 40), z2=st.integers(20, 80), lo=st.integers(80, 95), step=st.integers(1, 15))
def test_contact_ratio_grows_with_addendum(z1, z2, lo, step):
    ratios = []
    for h in (R(lo, 100), R(lo + step, 100)):
        system = tooth_system(addendum=h, dedendum=h + R(1, 4))
        p, _ = pair_of(gear("p", z1, system=system), gear("w", z2, system=system))
        ratios.append(p.value("contact_ratio_transverse"))
    assert ratios[1] > ratios[0]


@given(beta=st.integers(1, 45))
def test_opposite_hands_cancel(beta):
    g1 = gear("p", 20, helix=beta * DEG, hand=Hand.RIGHT)
    g2 = gear("w", 40, helix=beta * DEG, hand=Hand.LEFT)
    assert signed_spiral(g1) + signed_spiral(g2) == 0


def _internal_backlash_by_thickness(z1, x1, z2, x2, m, center):
    """Independent: e_w2 - s_w1 on the operating pitch circles of an internal pair, from the
    reference tooth thickness s = m (pi/2 + 2 x tan a) and space width e = m (pi/2 + 2 x tan a)
    carried to radius r_w by s_w = 2 r_w (s/(2r) + inv a - inv a_w)."""
    alpha = math.radians(20)
    inv = lambda x: math.tan(x) - x  # noqa: E731
    r1, r2 = z1 * m / 2, z2 * m / 2
    aw = math.acos((r2 - r1) * math.cos(alpha) / center)
    rw1, rw2 = r1 * math.cos(alpha) / math.cos(aw), r2 * math.cos(alpha) / math.cos(aw)
    s1 = m * (math.pi / 2 + 2 * x1 * math.tan(alpha))
    e2 = m * (math.pi / 2 + 2 * x2 * math.tan(alpha))
    return (2 * rw2 * (e2 / (2 * r2) + inv(alpha) - inv(aw))
            - 2 * rw1 * (s1 / (2 * r1) + inv(alpha) - inv(aw)))


@pytest.mark.parametrize("x2, center_mm, jams", [
    (R(0), R(4005, 100), True),          # axes apart: the pinion goes deeper, the teeth jam
    (R(0), R(3995, 100), False),         # axes closer: backlash opens
    (R(3, 10), R(4045, 100), False),     # shifted ring (a_w = 40.53 mm), a little closer than a_w
    (R(3, 10), R(407, 10), True),
])
def test_internal_backlash_sign(x2, center_mm, jams):
    # an internal pair loses backlash as its axes move apart (the opposite of an external one)
    p, diags = pair_of(gear("p", 20, module=2 * MM), gear("r", 60, module=2 * MM, x=x2, kind=GearKind.INTERNAL),
                       kind=MeshKind.INTERNAL, center_distance=center_mm * MM)
    expected = _internal_backlash_by_thickness(20, 0.0, 60, float(x2), 2e-3, float(center_mm) * 1e-3)
    assert p.value("backlash_circumferential") == pytest.approx(expected, rel=1e-9, abs=1e-15)
    assert ("center-distance-too-large" in codes(diags)) is jams
    assert "center-distance-too-small" not in codes(diags)


def test_a_shift_sum_with_no_zero_backlash_distance_is_an_error():
    # inv a_w = inv 25deg + 2 tan 25deg (x2 - x1)/14 <= 0 for x2 - x1 = -0.46: the bound is
    # -(z2 - z1) inv(a) / (2 tan a) = -0.44998 (by hand: 14 * 0.0299753 / 0.9326153)
    p, diags = pair_of(gear("p", 24, x=R(12, 100), pressure_angle=25 * DEG),
                       gear("r", 38, x=R(-34, 100), kind=GearKind.INTERNAL, pressure_angle=25 * DEG),
                       kind=MeshKind.INTERNAL)
    found = [d for d in diags if d.code == "no-zero-backlash-distance"]
    assert found and found[0].severity.value == "error"
    assert "-0.4500" in found[0].help
    ok, diags = pair_of(gear("p", 24, x=R(12, 100), pressure_angle=25 * DEG),
                        gear("r", 38, x=R(-32, 100), kind=GearKind.INTERNAL, pressure_angle=25 * DEG),
                        kind=MeshKind.INTERNAL)
    assert "no-zero-backlash-distance" not in codes(diags) and ok.value("center_distance") is not None


def test_specified_backlash_gives_an_internal_centre_distance():
    # j = 0.05 mm wanted in a ring: the axes move closer than a_w (first order a_w - j/(2 tan a_w))
    p, _ = pair_of(gear("p", 20), gear("r", 60, kind=GearKind.INTERNAL), kind=MeshKind.INTERNAL,
                   backlash=R(5, 100) * MM)
    e = p.value("center_distance_for_backlash")
    assert e == pytest.approx(40e-3 - 0.05e-3 / (2 * math.tan(math.radians(20))), rel=1e-4)
    assert e < 40e-3
    expected = _internal_backlash_by_thickness(20, 0.0, 60, 0.0, 2e-3, e)
    assert expected == pytest.approx(0.05e-3, rel=1e-9)


def test_specified_backlash_gives_a_centre_distance():
    # j = 0.1 mm wanted: the centre distance it needs, checked by running the pair there
    p, _ = pair_of(gear("p", 20), gear("w", 40), backlash=R(1, 10) * MM)
    e = p.value("center_distance_for_backlash")
    assert e == pytest.approx(60e-3 + 0.1e-3 / (2 * math.tan(math.radians(20))), rel=1e-4)  # first order
    q, _ = pair_of(gear("p", 20), gear("w", 40), center_distance=sympy.nsimplify(e))
    assert q.value("backlash_circumferential") == pytest.approx(0.1e-3, rel=1e-9)


def test_ips_rows_in_inches():
    module = sympy.Rational(127, 5000) / 10          # P_d = 10/in: 20 and 40 teeth, E = 3 in
    p, _ = pair_of(gear("p", 20, module=module, pitch_spec="diametral_pitch"),
                   gear("w", 40, module=module, pitch_spec="diametral_pitch"))
    rows = {r[0]: r for r in p.rows()}
    assert rows["E"][2] == 3 and rows["E"][4] == "in"
    assert p.to_json()["center_distance"] == pytest.approx(76.2)    # JSON stays in mm


MIXED = """
train t {
    module 2mm
    face_width 20mm
    ground frame
    gear b1 (teeth = 18)
    gear b2 (teeth = 36)
    gear pin (teeth = 24)
    rack r (teeth = 30)
    gear h1 (teeth = 20, helix = 30deg, hand = right, herringbone)
    gear h2 (teeth = 60, helix = 30deg, hand = left, herringbone)
    gear c1 (teeth = 20, helix = 45deg, hand = right)
    gear c2 (teeth = 30, helix = 45deg, hand = right)
    revolute b1, b2, pin, h1, h2, c1, c2 -> frame
    prismatic r -> frame
    mesh b1 -- b2 (kind = bevel, shaft_angle = 90deg)
    mesh pin -- r
    mesh h1 -- h2
    mesh c1 -- c2 (kind = crossed, shaft_angle = 90deg)
}
"""


def test_every_mesh_kind_from_gear_text():
    from gearlang.frontend import compile_text
    compilation = compile_text(MIXED, "mixed.gear")
    assert not compilation.diagnostics.has_errors
    pairs, diags = analyze_pairs(compilation.model.trains[0], None)
    by = {p.name: p for p in pairs}
    assert by["b1--b2"].kind is MeshKind.BEVEL and by["b1--b2"].contact_ratio > 1
    # rack by hand: (sqrt(26^2 - (24 cos 20)^2) - 24 sin 20 + 2/sin 20) / (2 pi cos 20) mm
    a = math.radians(20)
    hand = (math.sqrt(26 ** 2 - (24 * math.cos(a)) ** 2) - 24 * math.sin(a) + 2 / math.sin(a)) \
        / (2 * math.pi * math.cos(a))
    assert by["pin--r"].contact_ratio == pytest.approx(hand, rel=1e-12)
    # herringbone: each helix overlaps over half the face, F/2 sin(beta) / (pi m_n)
    assert by["h1--h2"].value("contact_ratio_axial") == pytest.approx(
        10e-3 * math.sin(math.radians(30)) / (math.pi * 2e-3), rel=1e-12)
    assert by["c1--c2"].value("center_distance") == pytest.approx(
        (20 + 30) * 2e-3 / (2 * math.cos(math.pi / 4)), rel=1e-12)
    assert not [d for d in diags if d.severity.value == "error"]


def test_module_from_centre_distance_and_teeth():
    # Eq. 1.5 with g = -20/40 and E = 60 mm: u_p = 20 mm, so m = 2 u_p / z = 2 mm
    g1 = gear("p", 20, module=None)
    g2 = gear("w", 40, module=None)
    p, _ = pair_of(g1, g2, center_distance=60 * MM)
    assert p.exact("module_normal") == 2 * MM
    assert p.exact("pitch_radius_a") == 20 * MM


PLANETARY = """
train egt {
    module 2mm
    ground frame
    gear sun (teeth = 24)
    carrier arm
    gear planet (teeth = 16) x 3
    ring annulus (teeth = 56)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    analyze { input sun  output arm  held annulus  drive sun = 3000rpm }
}
"""


def test_pitch_line_speed_relative_to_the_carrier():
    from gearlang.analysis.api import analyze
    result = analyze(PLANETARY)
    ta = result.train("egt")
    sun_planet = [p for p in ta.pairs if p.name == "sun--planet"][0]
    w_sun = 3000 * math.pi / 30
    w_arm = w_sun * 24 / (24 + 56)                       # ring held (Eq. 1.23c)
    assert sun_planet.value("pitch_line_speed") == pytest.approx((w_sun - w_arm) * 0.024, rel=1e-12)


def _ring_tip_below_form(z_ring: int) -> float:
    """How far (mm, radially) a full-depth ring's tip meets a 21-tooth planet below the
    planet's generated involute start, ISO 53 at m = 2 mm, by hand: the rack's straight
    flank ends h_F0 = (1.25 - 0.38 (1 - sin a)) m above the reference line, so the involute
    starts r sin a - h_F0 / sin a from T1; the ring's tip circle r2 - m meets the line of
    action r2 sin a - sqrt((r2 - m)^2 - r_b2^2) before the pitch point."""
    a, m = math.radians(20), 2.0
    rb1 = 21 * math.cos(a)
    form = math.hypot(rb1, 21 * math.sin(a) - (1.25 - 0.38 * (1 - math.sin(a))) * m / math.sin(a))
    r2 = z_ring * m / 2
    approach = r2 * math.sin(a) - math.sqrt((r2 - m) ** 2 - (r2 * math.cos(a)) ** 2)
    return form - math.hypot(rb1, 21 * math.sin(a) - approach)


@pytest.mark.parametrize("z_ring, warns", [(72, True), (500, True), (2000, False)])
def test_tip_interference_has_a_stated_tolerance(z_ring, warns):
    # issue 11.13: compare the start of active profile with the form circle to within
    # checks.FORM_TOLERANCE = 0.001 m_n (docs/limits.md), not to 1e-9 m: a tip that meets
    # the planet 1.5 um under its involute start (2000-tooth ring) is no interference; the
    # seed's 72-tooth ring meets it 38 um under (0.82 mm along the line of action): it is
    from gearlang.analysis.geometry.checks import FORM_TOLERANCE
    below = _ring_tip_below_form(z_ring)
    assert (below > FORM_TOLERANCE * 2) is warns                       # the hand figure
    _, diags = pair_of(gear("planet", 21), gear("ring", z_ring, kind=GearKind.INTERNAL),
                       kind=MeshKind.INTERNAL)
    found = [d for d in diags if d.code == "tip-interference"]
    assert bool(found) is warns
    if found:
        assert f"{below:.3g} mm below it" in " ".join(found[0].notes)


HERRINGBONE = """
train hb {
    module 1mm
    face_width 8mm
    helix 25deg
    ground frame
    gear hb1 (teeth = 18, herringbone)
    gear hb2 (teeth = 36, herringbone)
    revolute hb1, hb2 -> frame
    mesh hb1 -- hb2
}
"""


def test_herringbone_hands_are_inferred_opposite():
    # issue 11.6: the issue's pair, no hands written: the model gives them opposite hands
    # (psi_o = -psi_i on parallel axes, seed §1.10.2), which is what the CAD builds from
    from gearlang.frontend import compile_text
    compilation = compile_text(HERRINGBONE, "hb.gear")
    assert not compilation.diagnostics.has_errors
    train = compilation.model.trains[0]
    assert (train.gears["hb1"].hand, train.gears["hb2"].hand) == (Hand.RIGHT, Hand.LEFT)
    assert signed_spiral(train.gears["hb1"]) == -signed_spiral(train.gears["hb2"])
    _, diags = analyze_pairs(train, None)
    assert "helix-hand" not in codes(diags)


def test_inferred_hands_follow_the_given_ones_through_a_train():
    # a given left hand on the middle gear: its external mates are right; a ring meshing
    # a right-handed planet is right too (same hand inside a ring); spur gears stay None
    from gearlang.frontend import compile_text
    text = """
train t {
    module 1mm
    helix 20deg
    ground frame
    gear a (teeth = 20)
    gear b (teeth = 30, hand = left)
    gear c (teeth = 25)
    ring r (teeth = 80)
    gear s (teeth = 20, helix = 0deg)
    gear s2 (teeth = 40, helix = 0deg)
    revolute a, b, c, r, s, s2 -> frame
    mesh a -- b
    mesh b -- c
    mesh c -- r
    mesh s -- s2
}
"""
    compilation = compile_text(text, "t.gear")
    gears = compilation.model.trains[0].gears
    assert [gears[n].hand for n in "abc"] == [Hand.RIGHT, Hand.LEFT, Hand.RIGHT]
    assert gears["r"].hand is Hand.RIGHT
    assert gears["s"].hand is None and gears["s2"].hand is None


def test_herringbone_with_the_same_hands_gets_a_fix_that_compiles():
    from gearlang.frontend import compile_text
    text = HERRINGBONE.replace("herringbone)", "herringbone, hand = right)")
    _, diags = analyze_pairs(compile_text(text, "hb.gear").model.trains[0], None)
    (hand,) = [d for d in diags if d.code == "helix-hand"]
    assert "herringbone" in hand.help and "V's point the same way" in " ".join(hand.notes)
    fix = hand.help.split("give `hb2` the attribute `")[1].rstrip("`")
    assert fix == "hand = left"
    fixed = compile_text(text.replace("gear hb2 (teeth = 36, herringbone, hand = right)",
                                      f"gear hb2 (teeth = 36, herringbone, {fix})"), "hb.gear")
    assert not compilation_errors(fixed)
    assert "helix-hand" not in codes(analyze_pairs(fixed.model.trains[0], None)[1])


@pytest.mark.parametrize("mate", ["gear hb2 (teeth = 36)", "gear hb2 (teeth = 36, helix = 0deg)"],
                         ids=["single-helix", "spur"])
def test_herringbone_meshing_a_single_helix_is_refused_with_a_fix_that_compiles(mate):
    # A herringbone's halves have opposite hands (seed §1.10.2): a single-helix or spur
    # mate matches one half at most. The fix the help gives (the flag on the mate) compiles
    # and leaves a sound herringbone pair (hands inferred opposite).
    from gearlang.frontend import compile_text
    text = HERRINGBONE.replace("gear hb2 (teeth = 36, herringbone)", mate)
    _, diags = analyze_pairs(compile_text(text, "hb.gear").model.trains[0], None)
    (bone,) = [d for d in diags if d.code == "herringbone-single-helix"]
    assert bone.severity.value == "error" and "`hb1`" in bone.message and "`hb2`" in bone.message
    assert bone.help.startswith("add the flag `herringbone` to `hb2`")
    assert not {"helix-hand", "helix-angle-mismatch"} & set(codes(diags))
    fixed = compile_text(HERRINGBONE, "hb.gear")
    assert not compilation_errors(fixed)
    assert not {"herringbone-single-helix", "helix-hand"} & set(codes(analyze_pairs(fixed.model.trains[0], None)[1]))


def test_a_herringbone_flag_without_a_helix_is_straight_teeth_and_meshes_a_spur():
    # docs/language.md's body-kinds example: `herringbone` on a planet with no helix angle
    # has straight teeth, which mesh the spur sun and ring.
    from gearlang.frontend import compile_text
    text = HERRINGBONE.replace("    helix 25deg\n", "").replace("gear hb2 (teeth = 36, herringbone)",
                                                                 "gear hb2 (teeth = 36)")
    _, diags = analyze_pairs(compile_text(text, "hb.gear").model.trains[0], None)
    assert "herringbone-single-helix" not in codes(diags)


def compilation_errors(compilation):
    return [d for d in compilation.diagnostics if d.severity.value == "error"]


NON_PARALLEL = """
import std.differential.bevel_differential
train fixed_bevel {
    module 2mm
    ground frame
    gear p (teeth = 15); gear w (teeth = 45)
    revolute p, w -> frame
    mesh p -- w (kind = bevel, shaft_angle = 90deg)
    analyze { input p  output w }
}
train skew {
    module 2mm
    ground frame
    gear a (teeth = 10, helix = 45deg, hand = right); gear b (teeth = 30, helix = 45deg, hand = right)
    revolute a, b -> frame
    mesh a -- b (kind = crossed, shaft_angle = 90deg)
    analyze { input a  output b }
}
train axle {
    module 3mm
    ground frame
    set diff = bevel_differential(side = 16, pinion = 10)
    analyze { input diff.left  output diff.right  held diff.carrier }
}
"""


def test_non_parallel_axes_state_the_sign_convention_their_g_follows():
    # issue 11.24: the report says how speeds on non-parallel axes are signed, and the
    # ratios follow it: g = -N_a/N_b for a fixed bevel pair (-15/45) and a crossed pair
    # (-10/30), by hand; an open differential with the case held: left -> right g = -1
    from gearlang.analysis.api import analyze
    from gearlang.report import report

    result = analyze(NON_PARALLEL)
    g = {ta.name: ta.ratios[0].g for ta in result.trains}
    assert g == {"fixed_bevel": R(-15, 45), "skew": R(-10, 30), "axle": -1}
    text = report(result, "text")
    sections = {name: " ".join(text.split(f"`{name}`: Closure equations")[1]
                               .split("Solution")[0].split()) for name in g}
    assert "pointing away from the apex" in sections["fixed_bevel"]
    assert "g = -N_a/N_b" in sections["fixed_bevel"]
    assert "Crossed-helical pair" in sections["skew"] and "g = -N_a/N_b" in sections["skew"]
    assert "w_left + w_right = 2 w_carrier" in sections["axle"]
    assert "Bevel" not in sections["skew"] and "Crossed" not in sections["axle"]
    doc = (Path(__file__).resolve().parent.parent / "docs" / "language.md").read_text()
    assert "**Signs on non-parallel axes.**" in doc


JAMMED_BY_THE_AXES = """train reducer {
    module 1.5mm
    face_width 10mm
    ground housing
    body s1 { gear g1 (teeth = 20) }
    body s2 { gear g2 (teeth = 48) }
    revolute s1 -> housing
    revolute s2 -> housing at 48mm
    mesh g1 -- g2
    analyze { input s1 output s2 }
}
"""


def test_axes_set_far_inside_the_reference_distance_jam_and_say_by_how_much():
    """Axes 48 mm apart for 20 and 48 teeth of 1.5 mm (a = 51 mm, no shift): the pair jams.
    It used to be shortened by k = (a - E)/m = 2 modules, the tips fell inside the base
    circles and the geometry was dropped with a note. Expected from Eq. 1.13 by hand:
    a' = acos(a cos 20deg / E), j_t = 2 E (inv a' - inv 20deg) = -1.4251 mm."""
    from gearlang.frontend import compile_text
    model = compile_text(JAMMED_BY_THE_AXES, "jam.gear").model
    pairs, diags = analyze_pairs(model.trains[0], None)
    jam = [d for d in diags if d.code == "center-distance-too-small"]
    assert len(jam) == 1 and jam[0].span.line == 9
    inv = lambda x: math.tan(x) - x
    alpha, e = math.radians(20), 48.0
    alpha_op = math.acos(51.0 * math.cos(alpha) / e)
    expected = -2 * e * (inv(alpha_op) - inv(alpha))
    assert "is set 3 mm closer than zero backlash allows" in jam[0].message   # 51 - 48 mm
    assert f"the backlash would be j_t = -{expected:.4g} mm" in jam[0].notes[0]
    assert "`at` positions" in jam[0].help   # the axes set it, not a `center_distance`
    assert not any("not computed" in n for p in pairs for n in p.notes)


PAIR_AT = """train t {{
    module 2mm
    ground frame
    gear a (teeth = 20)
    gear b (teeth = 40)
    revolute a -> frame{a_at}
    revolute b -> frame{b_at}
    mesh a -- b{attrs}
}}
"""


@pytest.mark.parametrize("a_at, b_at, attrs, where", [
    (" at (0mm, 0mm)", " at (0mm, 0mm)", "", "put both axes on one point"),   # was an internal error
    # (`a` without `at` beside `b at (0mm, 0mm)` is placed by its mesh: tests/test_main_axis.py)
    (" at 60mm", " at 60mm", "", "put both axes on one point"),
    ("", " at 50mm", "", "put the axes 50 mm apart"),
    ("", "", " (center_distance = 50mm)", None),
])
def test_axes_too_close_say_how_far_apart_they_must_go(a_at: str, b_at: str, attrs: str, where: str | None) -> None:
    # by hand: a_w = m (z1 + z2)/2 = 2 (20 + 40)/2 = 60 mm, unshifted
    from gearlang.analysis.api import analyze

    result = analyze(PAIR_AT.format(a_at=a_at, b_at=b_at, attrs=attrs))
    codes = [d.code for d in result.diagnostics]
    assert "internal-error" not in codes and "center-distance-too-small" in codes
    (d,) = [d for d in result.diagnostics if d.code == "center-distance-too-small"]
    if where is None:
        assert d.help == "increase `center_distance` to 60mm (zero backlash), or reduce the profile shift"
    else:
        assert d.help == f"the joints' `at` positions {where}: place them 60 mm apart (zero backlash), " \
                         "or reduce the profile shift"
    fixed = PAIR_AT.format(a_at="", b_at=" at 60mm", attrs="")
    assert "center-distance-too-small" not in [d.code for d in analyze(fixed).diagnostics]


SHIFTED = """train t {{
    module 2mm
    ground frame
    gear a (teeth = 20, profile_shift = {xa})
    gear b (teeth = 40, profile_shift = {xb})
    revolute a -> frame
    revolute b -> frame at {e}mm
    mesh a -- b
}}
"""


def _tip_thickness_mm(z: int, x: float, m: float = 2.0, alpha_deg: float = 20.0) -> float:
    """s_at = d_a (s/d + inv a - inv a_a), s = m (pi/2 + 2 x tan a): worked here, spur, h_a* = 1."""
    a = math.radians(alpha_deg)
    r, r_a = z * m / 2, z * m / 2 + m * (1 + x)
    a_a = math.acos(r * math.cos(a) / r_a)
    s = m * (math.pi / 2 + 2 * x * math.tan(a))
    return 2 * r_a * (s / (2 * r) + (math.tan(a) - a) - (math.tan(a_a) - a_a))


def test_teeth_pointed_or_without_involute_are_an_error_not_a_crash() -> None:
    from gearlang.analysis.api import analyze

    # x = +3 on 20 teeth: pointed (s_at < 0 by hand); x = -3 on 40: r_a = 36 mm < r_b = 37.59 mm
    assert _tip_thickness_mm(20, 3) < 0 and 40 + 2 * (1 - 3) < 40 * math.cos(math.radians(20))
    result = analyze(SHIFTED.format(xa=3, xb=-3, e=60))
    faults = {d.message.split("`")[1]: d for d in result.diagnostics if d.code == "tooth-tip-fault"}
    assert "internal-error" not in [d.code for d in result.diagnostics] and set(faults) == {"a", "b"}
    assert f"tip thickness {_tip_thickness_mm(20, 3):.3g}" in faults["a"].message
    assert "lies inside its base circle" in faults["b"].message
    # a sound shift has a positive tip thickness and no fault
    assert _tip_thickness_mm(20, 0.5) > 0
    assert "tooth-tip-fault" not in [d.code for d in analyze(SHIFTED.format(xa=0.5, xb=0, e=61)).diagnostics]


def _needed_shift_sum(e: float) -> float:
    """x1 + x2 = (z1 + z2)(inv a_w - inv a)/(2 tan a), cos a_w = a cos a / E (20/40, m = 2)."""
    a = math.radians(20)
    a_w = math.acos(60 * math.cos(a) / e)
    return 60 * ((math.tan(a_w) - a_w) - (math.tan(a) - a)) / (2 * math.tan(a))


def test_the_help_offers_a_shift_sum_only_where_one_can_work() -> None:
    from gearlang.analysis.api import analyze

    near = [d for d in analyze(SHIFTED.format(xa=0, xb=0, e=62)).diagnostics if d.code == "contact-ratio-too-low"]
    assert near and near[0].help.startswith(f"shift the profiles so that x1 + x2 = {_needed_shift_sum(62):.4f}")
    # 10 mm (5 modules) apart needs x1 + x2 = 7.13: no gear takes that, nor does repeating it help
    assert _needed_shift_sum(70) > 7
    for xa, xb in ((0, 0), (3.5669, 3.5669)):
        far = [d for d in analyze(SHIFTED.format(xa=xa, xb=xb, e=70)).diagnostics
               if d.code == "contact-ratio-too-low"]
        assert far and far[0].help.startswith(
            f"no profile shift makes this pair work 70 mm apart (x1 + x2 = {_needed_shift_sum(70):.4g} would "
            "be needed): bring the axes near 60 mm"), far[0].help
    # all of it on one gear: its tips are shortened past the base circle, and that is said
    shortened = analyze(SHIFTED.format(xa=0, xb=7.1338, e=70)).diagnostics
    assert "internal-error" not in [d.code for d in shortened]
    (a_fault,) = [d for d in shortened if d.code == "tooth-tip-fault" and "`a`" in d.message]
    assert "tips shortened by k" in a_fault.message and a_fault.help.startswith("bring the axes near 60 mm")


def test_a_stated_centre_distance_must_agree_with_the_axes_positions() -> None:
    """`at 60.5mm` and `center_distance = 61mm` on one mesh: the pair was figured at 61 mm
    while the instant centres and CAD put the axes 60.5 mm apart, with no word."""
    from gearlang.analysis.api import analyze_compilation
    from gearlang.frontend import compile_text

    def codes(at: str, stated: str) -> list[str]:
        text = (f"train t {{\n    module 2mm\n    ground frame\n    gear a (teeth = 20)\n"
                f"    gear b (teeth = 40)\n    revolute a -> frame\n    revolute b -> frame at {at}\n"
                f"    mesh a -- b (center_distance = {stated})\n}}\n")
        return [d.code for d in analyze_compilation(compile_text(text, "t.gear")).diagnostics]
    assert "center-distance-inconsistent" in codes("60.5mm", "61mm")
    assert "center-distance-inconsistent" not in codes("61mm", "61mm")
    assert "center-distance-inconsistent" not in codes("(36.6mm, 48.8mm)", "61mm")   # 3-4-5: 61 mm


def test_bevel_tip_and_root_radii_stand_on_the_back_cone() -> None:
    """ISO 23509 / Shigley: at the heel r_a = r + h_a cos(delta), r_f = r - h_f cos(delta);
    16/48 teeth, m = 3 mm, 90 deg: tan d1 = 16/48, r = 24 and 72 mm, h_a = 3, h_f = 3.75 mm.
    The spur formula r + h_a gave 27 and 75 mm (found by a review, H35)."""
    import math

    from gearlang.analysis.api import analyze_compilation
    from gearlang.frontend import compile_text

    text = ("train bev {\n    module 3mm\n    face_width 20mm\n    ground frame\n    gear p (teeth = 16)\n"
            "    gear w (teeth = 48)\n    revolute p, w -> frame\n"
            "    mesh p -- w (kind = bevel, shaft_angle = 90deg)\n}\n")
    (pair,) = analyze_compilation(compile_text(text, "bev.gear")).trains[0].pairs
    d1 = math.atan2(16, 48)
    d2 = math.pi / 2 - d1
    for side, r, delta in (("a", 24.0, d1), ("b", 72.0, d2)):
        assert math.isclose(pair.value(f"tip_radius_{side}") * 1000, r + 3 * math.cos(delta), rel_tol=1e-12)
        assert math.isclose(pair.value(f"root_radius_{side}") * 1000, r - 3.75 * math.cos(delta), rel_tol=1e-12)


def test_a_helix_on_a_bevel_is_named_and_its_figures_are_the_straight_bevels() -> None:
    """A review found m_t and the cone distance taking the helix while the contact ratio
    was the straight bevel's, with no word: the pair is now the straight bevel's throughout."""
    from gearlang.analysis.api import analyze_compilation
    from gearlang.frontend import compile_text

    def analysed(p: str):
        text = (f"train bev {{\n    module 3mm\n    face_width 20mm\n    ground frame\n    gear p ({p})\n"
                "    gear w (teeth = 48)\n    revolute p, w -> frame\n"
                "    mesh p -- w (kind = bevel, shaft_angle = 90deg)\n}\n")
        return analyze_compilation(compile_text(text, "bev.gear"))
    straight, spiral = analysed("teeth = 16"), analysed("teeth = 16, helix = 30deg, hand = right")
    assert "spiral-bevel-not-modelled" in [d.code for d in spiral.diagnostics]
    assert "spiral-bevel-not-modelled" not in [d.code for d in straight.diagnostics]
    (a,), (b,) = straight.trains[0].pairs, spiral.trains[0].pairs
    for key in ("cone_distance", "module_transverse", "contact_ratio_total", "tip_radius_a"):
        assert b.value(key) == a.value(key), key
    assert math.isclose(a.value("cone_distance") * 1000, 24 / math.sin(math.atan2(16, 48)), rel_tol=1e-12)


def _one_pair(text: str):
    from gearlang.analysis.api import analyze_compilation
    from gearlang.frontend import compile_text

    result = analyze_compilation(compile_text(text, "t.gear"))
    return result.trains[0].pairs[0], [d.code for d in result.diagnostics]


def test_a_rack_at_a_stated_distance_opens_backlash_and_shortens_the_path() -> None:
    """Pinion 18 teeth, m = 2 mm, rack line 18.2 mm from its axis (0.2 mm beyond r): by
    hand j_t = 2 * 0.2 tan 20deg, and the rack's working addendum 2 - 0.2 mm, so the path
    of contact loses 0.2 / sin 20deg. The distance used to be ignored (18 mm, no backlash)."""
    rack = ("train t {{\n    module 2mm\n    ground frame\n    gear p (teeth = 18)\n    rack t (teeth = 40)\n"
            "    revolute p -> frame\n    prismatic t -> frame\n    mesh p -- t{}\n}}\n")
    base, _ = _one_pair(rack.format(""))
    moved, codes = _one_pair(rack.format(" (center_distance = 18.2mm)"))
    alpha = math.radians(20)
    assert math.isclose(moved.value("center_distance"), 0.0182, rel_tol=1e-12)
    assert math.isclose(moved.value("backlash_circumferential"), 2 * 0.0002 * math.tan(alpha), rel_tol=1e-12)
    assert base.value("backlash_circumferential") is None
    assert math.isclose(base.value("path_of_contact") - moved.value("path_of_contact"),
                        0.0002 / math.sin(alpha), rel_tol=1e-9)
    _, jam = _one_pair(rack.format(" (center_distance = 17.9mm)"))
    assert "center-distance-too-small" in jam and "center-distance-too-small" not in codes


def test_a_backlash_beside_a_wider_centre_distance_is_named_with_the_sum() -> None:
    """20/40 teeth, m = 2 mm: a stated backlash thins the teeth (as cad builds them), and at
    60.2 mm the centre distance opens 2 E (inv a' - inv 20deg) = 0.1479 mm more (by hand):
    0.2479 mm in all, not the 0.1 mm asked for. At the zero-backlash 60 mm the teeth's 0.1 mm
    is all there is: nothing to say (it used to warn there, and on examples/reducer.gear)."""
    pair = ("train t {{\n    module 2mm\n    ground frame\n    gear a (teeth = 20)\n    gear b (teeth = 40)\n"
            "    revolute a, b -> frame\n    mesh a -- b (backlash = {}, center_distance = {})\n}}\n")
    found, codes = _one_pair(pair.format("0.1mm", "60.2mm"))
    assert "backlash-not-met" in codes
    inv = lambda x: math.tan(x) - x
    a_prime = math.acos(60 * math.cos(math.radians(20)) / 60.2)
    opened = 2 * 60.2 * (inv(a_prime) - inv(math.radians(20)))
    assert math.isclose(found.value("backlash_circumferential") * 1000, opened, rel_tol=1e-9)
    from gearlang.analysis.api import analyze
    result = analyze(pair.format("0.1mm", "60.2mm"))
    (d,) = [d for d in result.diagnostics if d.code == "backlash-not-met"]
    assert f"has {0.1 + opened:.4g} mm of backlash, not the 0.1 mm" in d.message
    assert "a_w = 60 mm" in d.help
    _, codes = _one_pair(pair.format("0.1mm", "60mm"))
    assert "backlash-not-met" not in codes


def test_a_deep_rack_with_a_small_fillet_undercuts_sooner() -> None:
    """The docs' fine_pitch_plastic rack (h_fP* = 1.35, rho_fP* = 0.25): its straight flank
    ends 1.35 - 0.25 (1 - sin 20deg) = 1.1855 modules out, so z_min = 2 * 1.1855 / sin^2
    20deg = 20.27 (DIN 3960, by hand) and 20 teeth undercut; the addendum-based 17.10 let
    them pass (a review, H35)."""
    h = 1.35 - 0.25 * (1 - math.sin(math.radians(20)))
    z_min = 2 * h / math.sin(math.radians(20)) ** 2
    assert 20 < z_min < 21
    text = ("tooth_system plastic {{\n    pressure_angle 20deg\n    addendum 1\n    dedendum 1.35\n"
            "    root_fillet 0.25\n}}\ntrain t {{\n    tooth_system plastic\n    module 1mm\n    ground frame\n"
            "    gear a (teeth = {z})\n    gear b (teeth = 60)\n    revolute a, b -> frame\n    mesh a -- b\n}}\n")
    from gearlang.analysis.api import analyze_compilation
    from gearlang.frontend import compile_text

    def undercut(z: int) -> list:
        return [d for d in analyze_compilation(compile_text(text.format(z=z), "p.gear")).diagnostics
                if d.code == "undercut"]
    (found,) = undercut(20)
    assert f"{z_min:.6g}" in found.notes[0]
    depth = 1.0 * (h - 20 * math.sin(math.radians(20)) ** 2 / 2)
    assert f"by {depth:.3g} mm" in found.notes[0]
    assert undercut(21) == []


def test_nearly_pointed_teeth_warn() -> None:
    """10 teeth with x = 0.9 against 30, m = 2 mm: the tips (shortened to r_a as the pair
    gives them) are s_at = d_a (s/d + inv 20deg - inv a_a) = 0.0025 mm thick by hand (ISO
    21771), a thousandth of the module; only s_at <= 0 was refused (a review, H35)."""
    from gearlang.analysis.api import analyze_compilation
    from gearlang.frontend import compile_text

    text = ("train t {{\n    module 2mm\n    ground frame\n    gear a (teeth = 10, profile_shift = {x})\n"
            "    gear b (teeth = 30)\n    revolute a, b -> frame\n    mesh a -- b\n}}\n")
    result = analyze_compilation(compile_text(text.format(x=0.9), "t.gear"))
    (pair,) = result.trains[0].pairs
    inv = lambda v: math.tan(v) - v
    alpha, m, r = math.radians(20), 2.0, 10.0
    r_a, r_b = pair.value("tip_radius_a") * 1000, r * math.cos(alpha)
    s = m * (math.pi / 2 + 2 * 0.9 * math.tan(alpha))
    s_at = 2 * r_a * (s / (2 * r) + inv(alpha) - inv(math.acos(r_b / r_a)))
    assert 0 < s_at < 0.2 * m
    (thin,) = [d for d in result.diagnostics if d.code == "thin-tips"]
    assert f"{s_at:.3g} mm" in thin.message
    calm = analyze_compilation(compile_text(text.format(x=0.5), "t.gear"))
    assert "thin-tips" not in [d.code for d in calm.diagnostics]


@pytest.mark.parametrize("backlash, refused", [("7mm", True), ("3.2mm", True), ("0.1mm", False)])
def test_a_backlash_as_thick_as_the_teeth_is_refused(backlash: str, refused: bool) -> None:
    """Module 2, 20 and 40 teeth: s_t = pi m/2 = 3.1416 mm on the pitch circle (by hand), so a
    backlash of 7 or 3.2 mm leaves no tooth (it passed, with a centre distance of 66.6 mm to
    open it); 0.1 mm is a usual one."""
    from gearlang.analysis.api import analyze

    text = (f"train t {{\n    module 2mm\n    backlash {backlash}\n    ground frame\n    gear a (teeth = 20)\n"
            "    gear b (teeth = 40)\n    revolute a, b -> frame\n    mesh a -- b\n}\n")
    codes = [d.code for d in analyze(text).diagnostics]
    assert ("backlash-too-large" in codes) is refused


def test_the_stated_backlash_is_in_the_json() -> None:
    """`backlash 0.1mm` thins the teeth; the JSON's backlash held only what a centre distance
    opens (all null at the zero-backlash distance)."""
    from gearlang.analysis.api import analyze

    text = ("train t {\n    module 2mm\n    backlash 0.1mm\n    ground frame\n    gear a (teeth = 20)\n"
            "    gear b (teeth = 40)\n    revolute a, b -> frame\n    mesh a -- b\n}\n")
    (pair,) = analyze(text).train().pairs
    assert pair.to_json()["backlash"]["stated"] == pytest.approx(0.1, rel=1e-12)


def test_a_centre_distance_for_backlash_is_real_or_none() -> None:
    """E_j solves +/- 2 E (inv a' - inv a_w) = j with cos a' = a cos a_t / E (Eq. 1.13),
    checked here in floats: an external 20/40 pair at module 2 (a = 60 mm) opened by
    0.1 mm, and a 20/60 ring pulled in by 0.1 mm. A ring asked for more backlash than
    pulling it in can open (E would drop below a cos a_t, where a' turns complex) has none,
    and the harmonic example asked for 0.2 mm analyses without a failure of gearlang."""
    import math

    from gearlang.analysis.api import analyze
    from gearlang.analysis.geometry import involute as inv_

    alpha = math.radians(20)

    def inv(x: float) -> float:
        return math.tan(x) - x

    for internal, a in ((False, 0.060), (True, 0.040)):
        e = inv_.center_for_backlash(sympy.Rational(1, 10000), sympy.Rational(a), sympy.pi / 9,
                                     sympy.Rational(a), sympy.pi / 9, internal)
        e = float(e)
        a_op = math.acos(a * math.cos(alpha) / e)
        opened = 2 * e * (inv(a_op) - inv(alpha)) * (-1 if internal else 1)
        assert math.isclose(opened, 1e-4, rel_tol=1e-9) and (e < a if internal else e > a)
    assert inv_.center_for_backlash(sympy.Rational(5, 1000), sympy.Rational(4, 100), sympy.pi / 9,
                                    sympy.Rational(4, 100), sympy.pi / 9, True) is None
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    text = (root / "examples" / "seed" / "harmonic.gear").read_text().replace("backlash = 0.005mm", "backlash = 0.2mm")
    result = analyze(text)
    assert not [d for d in result.diagnostics if d.code == "internal-error"]


def test_thin_tips_are_judged_on_the_normal_tip_land() -> None:
    """z = 14, x = 1.08, m_n = 2, beta = 30 deg: by hand (ISO 21771, floats here) the
    transverse tip land s_at is 0.226 m_n, above the 0.2 m_n guidance, but the land in the
    normal section, s_an = s_at cos b_a with tan b_a = tan b r_a / r, is 0.183 m_n: the
    helical pinion warns. The same teeth as a spur gear (s_an = s_at) do not."""
    from gearlang.analysis.api import analyze

    m, z, x, a_n, beta = 2.0, 14, 1.08, math.radians(20), math.radians(30)
    a_t = math.atan(math.tan(a_n) / math.cos(beta))
    r = m * z / (2 * math.cos(beta))
    r_a, r_b = r + (1 + x) * m, r * math.cos(a_t)
    s_t = m / math.cos(beta) * (math.pi / 2 + 2 * x * math.tan(a_n))
    a_at = math.acos(r_b / r_a)

    def inv(a: float) -> float:
        return math.tan(a) - a

    s_at = 2 * r_a * (s_t / (2 * r) + inv(a_t) - inv(a_at))
    s_an = s_at * math.cos(math.atan(math.tan(beta) * r_a / r))
    assert s_at / m > 0.2 > s_an / m
    spec = ("train t {\n    module 2mm\n    pressure_angle 20deg\n    helix 30deg\n    face_width 20mm\n"
            "    ground frame\n    gear p (teeth = 14, profile_shift = 1.08, hand = right)\n"
            "    gear w (teeth = 60, profile_shift = -1.08, hand = left)\n    revolute p, w -> frame\n"
            "    mesh p -- w\n}\n")
    (thin,) = [d for d in analyze(spec).diagnostics if d.code == "thin-tips"]
    assert f"{s_an * 1000:.3g} mm" in thin.message


def test_the_shift_sum_shortcut_at_the_reference_distance_is_acos_exactly():
    """reverted._at_reference skips sympy.acos where cos a_w' is cos(a_t) itself: there
    acos(cos(r pi)) is r pi (the principal value on [0, pi]), so inv a_w' - inv a_t is 0."""
    import sympy

    from gearlang.analysis.geometry.reverted import _at_reference

    taken = 0
    for q in range(2, 40):
        for p in range(1, q):
            alpha = sympy.Rational(p, q) * sympy.pi
            cosine = sympy.cos(alpha)
            if _at_reference(cosine, alpha):
                taken += 1
                assert 0 < alpha < sympy.pi / 2 and sympy.acos(cosine) == alpha
    assert taken > 200 and _at_reference(sympy.cos(sympy.pi / 9), sympy.pi / 9)   # 20 deg; special angles evaluate (cos(pi/3) = 1/2)
    assert not _at_reference(sympy.cos(sympy.Rational(1, 9) * sympy.pi) / 2, sympy.pi / 9)
    assert not _at_reference(sympy.cos(sympy.pi / 9), sympy.pi / 10)
