"""Rack pairs (gearlang/analysis/geometry/pairs.py `_rack`, `_past_the_form_circle`): figures
the other tests leave free, each against a number derived here by hand or from the simulated
generation of tests/test_undercut_form.py (which does not call gearlang).

- 14 teeth on a rack: the pinion's own tip (part1) ends short of T, the rack's tip (part2)
  passes it: only part2 decides whether contact stops at the form circle.
- A helical pinion free of undercut on its rack keeps the textbook figure: the point where
  the rack's tip meets the line of action is measured with the transverse angle.
- The relative curvature at the pitch point of a rack pair is 1 / (r sin a_t).
- A rack stated closer than r + x m reaches into the pinion: no path of contact.
- A pinion whose root circle has no radius, on a rack, is a tooth-tip-fault, not an
  internal error.
"""

from __future__ import annotations

import math

import pytest
import sympy

from gearlang.analysis.geometry.pairs import analyze_pairs
from gearlang.model import GearKind, Hand, MeshKind
from test_pairs_kit import DEG, MM, gear, mesh, train
from test_undercut_form import REL, Generation


def _on_rack(pinion, **mesh_options):
    rack = gear("k", 1, kind=GearKind.RACK, module=pinion.module, helix=pinion.helix_angle,
                hand=None if pinion.hand is None else (Hand.LEFT if pinion.hand is Hand.RIGHT else Hand.RIGHT))
    pairs, diags = analyze_pairs(train([pinion, rack], [mesh(pinion.name, "k", kind=MeshKind.RACK,
                                                               **mesh_options)]), None)
    (pair,) = pairs
    return pair, diags


def test_a_fourteen_tooth_pinion_on_a_rack_is_cut_by_the_racks_tip_not_its_own() -> None:
    """m 2 mm, 20 deg, x = 0. By hand: r = 14 mm, r_a = 16 mm, r_b = r cos a = 13.156 mm,
    r sin a = 4.788 mm (T from the pitch point). The pinion's tip reaches
    g1 = sqrt(r_a^2 - r_b^2) - r sin a = 4.318 mm < r sin a: on the rack's side of the line,
    nothing of the pinion's own tip is past T. The rack's tip line reaches m / sin a = 5.848 mm
    > r sin a: past T, where the undercut pinion has no involute, so contact stops at the
    pinion's form circle (the simulation's r_F): eps = (g1 + r sin a - l_F) / p_b, the nominal
    figure (g1 + m / sin a) / p_b."""
    m, a = 2e-3, math.radians(20)
    r, ra = 14e-3, 16e-3
    rb = r * math.cos(a)
    p_b = math.pi * m * math.cos(a)
    g1 = math.sqrt(ra ** 2 - rb ** 2) - r * math.sin(a)
    assert g1 < r * math.sin(a) < m / math.sin(a)            # the case: only the rack's tip passes T
    r_f = Generation(14, 20, 0).form_radius() * m
    l_f = math.sqrt(r_f ** 2 - rb ** 2)
    nominal = (g1 + m / math.sin(a)) / p_b
    cut = (g1 + r * math.sin(a) - l_f) / p_b
    pair, _ = _on_rack(gear("p", 14))
    assert pair.value("contact_ratio_nominal") == pytest.approx(nominal, rel=1e-12)
    assert pair.contact_ratio == pytest.approx(cut, rel=REL)
    assert pair.value("approach_length") == pytest.approx(r * math.sin(a) - l_f, rel=REL)
    assert pair.value("recess_length") == pytest.approx(g1, rel=1e-12)


def test_a_helical_pinion_free_of_undercut_on_its_rack_keeps_the_textbook_figure() -> None:
    """30 teeth, m_n 2 mm, a_n 20 deg, beta 20 deg (z_min = 16.07: no undercut). Transverse:
    m_t = m_n / cos b, tan a_t = tan a_n / cos b, r = z m_t / 2, r_a = r + m_n,
    r_b = r cos a_t; the rack's tip line (h_a* m_n above the pitch line) meets the line of
    action m_n / sin a_t from the pitch point, inside the form circle's tolerance (ISO 53:
    3e-5 m_n), so eps_a = (sqrt(r_a^2 - r_b^2) - r sin a_t + m_n / sin a_t) / (pi m_t cos a_t)."""
    m_n, a_n, b = 2e-3, math.radians(20), math.radians(20)
    m_t = m_n / math.cos(b)
    a_t = math.atan(math.tan(a_n) / math.cos(b))
    r = 30 * m_t / 2
    ra, rb = r + m_n, r * math.cos(a_t)
    hand = (math.sqrt(ra ** 2 - rb ** 2) - r * math.sin(a_t) + m_n / math.sin(a_t)) / (math.pi * m_t * math.cos(a_t))
    pair, _ = _on_rack(gear("p", 30, helix=20 * DEG, hand=Hand.RIGHT))
    assert pair.value("contact_ratio_nominal") is None
    assert pair.contact_ratio == pytest.approx(hand, rel=1e-12)


@pytest.mark.parametrize("z, helix", [(20, 0), (25, 15)])
def test_the_relative_curvature_of_a_rack_pair_is_one_over_r_sin_alpha(z: int, helix: int) -> None:
    """The rack's flank is straight (curvature 0); the pinion's involute at the pitch point has
    radius of curvature r sin a_t (the length of the tangent to the base circle), so
    dkappa = 1 / (r sin a_t), r = z m_n / (2 cos b). Figures are SI: 1/m."""
    m_n, b = 2e-3, math.radians(helix)
    a_t = math.atan(math.tan(math.radians(20)) / math.cos(b))
    r = z * m_n / math.cos(b) / 2
    pair, _ = _on_rack(gear("p", z, helix=helix * DEG, hand=Hand.RIGHT if helix else None))
    assert pair.value("relative_curvature") == pytest.approx(1 / (r * math.sin(a_t)), rel=1e-12)


def test_a_rack_set_into_the_pinion_has_no_path_of_contact() -> None:
    """20 teeth, m 2 mm: the rack's reference line belongs r + x m = 20 mm from the axis;
    stated at 19.9 mm it is 0.1 mm into the pinion, j_t = 2 (H - H_0) tan a = -0.0728 mm: the
    teeth jam (center-distance-too-small) and no contact ratio is given for a mesh that
    cannot be assembled."""
    pair, diags = _on_rack(gear("p", 20), center_distance=sympy.Rational(199, 10) * MM)
    assert pair.value("backlash_circumferential") == pytest.approx(2 * -0.1e-3 * math.tan(math.radians(20)), rel=1e-12)
    assert "center-distance-too-small" in {d.code for d in diags}
    assert pair.contact_ratio is None and pair.value("path_of_contact") is None


def test_a_pinion_whose_root_circle_has_no_radius_on_a_rack_is_a_tooth_fault(tmp_path) -> None:
    """The deep tooth system of test_undercut_form's root-circle case (30 deg, h_a* 1, h_f* 3,
    no fillet), 4 teeth at x = -1 and 2 mm: r_f = m (z/2 - h_f* + x) = -4 mm. Its mate a rack:
    the pinion is refused as on a wheel (tooth-tip-fault, d_f = -8 mm), never an internal error."""
    from gearlang.analysis.api import analyze

    spec = tmp_path / "deep.gear"
    spec.write_text("tooth_system deep {\n    pressure_angle 30deg\n    addendum 1\n    dedendum 3\n"
                    "    root_fillet 0\n}\ntrain t {\n    tooth_system deep\n    module 2mm\n"
                    "    face_width 10mm\n    ground frame\n    gear a (teeth = 4, profile_shift = -1)\n"
                    "    rack b (teeth = 10)\n    revolute a -> frame\n    prismatic b -> frame\n"
                    "    mesh a -- b\n}\n", encoding="utf-8")
    result = analyze(spec)
    codes = {d.code for d in result.diagnostics}
    assert "internal-error" not in codes and "tooth-tip-fault" in codes
    (fault,) = [d for d in result.diagnostics if d.code == "tooth-tip-fault"]
    assert "root circle has no radius (d_f = -8 mm)" in fault.message


def test_a_shifted_pinion_sits_r_plus_x_m_from_the_rack_and_the_rack_tip_is_shortened() -> None:
    """12 teeth, x = +0.5, m 2 mm, 20 deg (z_min at x = 0.5: 2 (0.99997 - 0.5) / sin^2 20 = 8.55,
    no undercut). By hand: H = r + x m = 12 + 1 = 13 mm; the pinion's tip r_a = r + (1 + x) m
    = 15 mm; the rack's tip line (h_a* - x) m = 1 mm above the pinion's rolling line (its pitch
    circle), so g_rack = 1 mm / sin a; g_pinion = sqrt(r_a^2 - r_b^2) - r sin a;
    eps = (g_pinion + g_rack) / (pi m cos a)."""
    m, a = 2e-3, math.radians(20)
    r, ra = 12e-3, 15e-3
    rb = r * math.cos(a)
    g_pinion = math.sqrt(ra ** 2 - rb ** 2) - r * math.sin(a)
    g_rack = 1e-3 / math.sin(a)
    pair, _ = _on_rack(gear("p", 12, x=sympy.Rational(1, 2)))
    assert pair.value("center_distance") == pytest.approx(13e-3, rel=1e-15)
    assert pair.value("approach_length") == pytest.approx(g_rack, rel=1e-12)
    assert pair.contact_ratio == pytest.approx((g_pinion + g_rack) / (math.pi * m * math.cos(a)), rel=1e-12)


def test_a_rack_stated_at_exactly_its_zero_backlash_distance_keeps_its_contact() -> None:
    """20 teeth, m 2 mm: stated H = r + x m = 20 mm exactly, so H - H_0 = 0: no backlash, and
    the same textbook contact ratio as with no distance stated,
    (sqrt(r_a^2 - r_b^2) - r sin a + m / sin a) / (pi m cos a)."""
    m, a = 2e-3, math.radians(20)
    r, ra = 20e-3, 22e-3
    rb = r * math.cos(a)
    hand = (math.sqrt(ra ** 2 - rb ** 2) - r * math.sin(a) + m / math.sin(a)) / (math.pi * m * math.cos(a))
    pair, diags = _on_rack(gear("p", 20), center_distance=20 * MM)
    assert pair.value("backlash_circumferential") == 0
    assert "center-distance-too-small" not in {d.code for d in diags}
    assert pair.contact_ratio == pytest.approx(hand, rel=1e-12)


def test_a_rack_held_off_an_undercut_pinion_still_stops_at_its_form_circle() -> None:
    """10 teeth, m 2 mm, 20 deg, the rack stated at H = 11 mm, 1 mm beyond r + x m = 10 mm.
    Its tip line is then m - 1 mm = 1 mm above the pitch circle: it meets the line of action
    1 mm / sin a = 2.924 mm from the pitch point, short of T (r sin a = 3.420 mm) by
    0.496 mm, but the undercut pinion's involute starts l_F = sqrt(r_F^2 - r_b^2) = 1.01 mm
    from T (r_F from the simulation): the rack's tip meets the fillet
    r_F - hypot(r_b, 0.496 mm) = 0.04 mm below the form circle, twenty times the 1e-3 m_n
    tolerance (a tolerance in metres, not modules, would hide it), so contact stops at r_F:
    eps = (g1 + r sin a - l_F) / p_b."""
    m, a = 2e-3, math.radians(20)
    r, ra = 10e-3, 12e-3
    rb = r * math.cos(a)
    p_b = math.pi * m * math.cos(a)
    g1 = math.sqrt(ra ** 2 - rb ** 2) - r * math.sin(a)
    reach = 1e-3 / math.sin(a)
    r_f = Generation(10, 20, 0).form_radius() * m
    l_f = math.sqrt(r_f ** 2 - rb ** 2)
    below = r_f - math.hypot(rb, r * math.sin(a) - reach)
    assert 0 < r * math.sin(a) - reach and 10 * 1e-3 * m < below < 1e-3   # the case
    pair, _ = _on_rack(gear("p", 10), center_distance=11 * MM)
    assert pair.value("contact_ratio_nominal") == pytest.approx((g1 + reach) / p_b, rel=1e-12)
    assert pair.contact_ratio == pytest.approx((g1 + r * math.sin(a) - l_f) / p_b, rel=REL)
