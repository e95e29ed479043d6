"""H59: a rack's bar must carry the path of contact of every pinion on it
(`cad-rack-too-short`, gearlang/cad/checks/racks.py), and the rack clearance is judged over
the racks' travel, not at input angle 0 only (`cad-body-interference`).

Oracles by hand, m = 2 mm, alpha = 20 deg, no shift: p = pi m = 6.2832 mm; a pinion's path
of contact on the rack reaches g_a = h_a / sin(alpha) toward the rack's tip line and g_f =
sqrt(r_a^2 - r_b^2) - r sin(alpha) toward its own tip circle; along the bar e = max(g_a,
g_f) cos(alpha) = 2 / tan(20 deg) = 5.4950 mm for z = 16, 20 (g_f cos(alpha) = 4.158, 4.320
mm). A bar of n teeth under a phase-0 pinion (a tooth of it straight down) has its teeth
centred at -p/2 + k p and ends half a pitch past its end teeth, so on whole pitches: a p
and (a + n) p. H64: a bar without `at` is centred on the span its pinions' paths of
contact need, [min f - e, max f + e]: a is the integer whose middle (a + n/2) p lies
nearest that span's middle, the lower on a tie (`_bar`, by trying every a); the old
layout centred it on its first pinion (a = -(n // 2) - 1).
"""

from __future__ import annotations

import math

import pytest

from gearlang.analysis.api import analyze
from gearlang.frontend import load

M = 2.0
P = math.pi * M
ALPHA = math.radians(20)

TWO = """train t {
    module 2mm
    face_width 10mm
    ground frame
    gear p1 (teeth = 16)
    gear p2 (teeth = 20)
    rack bar (teeth = TEETH)
    revolute p1, p2 -> frame
    prismatic bar -> frame
    mesh p1 -- bar
    mesh bar -- p2
    analyze { input p1 output p2 }
}
"""

SLIDE = """train t {
    module 2mm
    face_width 10mm
    ground frame
    gear p (teeth = 20)
    gear i (teeth = 20)
    rack r (teeth = TEETH)
    revolute p -> frame at (0mm, 0mm)
    revolute i -> frame at (AT)
    prismatic r -> frame
    mesh p -- i
    mesh p -- r
    analyze { input p  output r }
}
"""


def _layout(text: str):
    pytest.importorskip("numpy")
    from gearlang.cad.layout.build import prepare
    model = load(text)
    return prepare(model, model.train())


def _errors(layout) -> list:
    from gearlang.cad.checks.refusals import layout_diagnostics
    return [d for d in layout_diagnostics(layout) if d.severity.value == "error"]


def _reach(z: int) -> float:
    r = M * z / 2
    g_f = math.sqrt((r + M) ** 2 - (r * math.cos(ALPHA)) ** 2) - r * math.sin(ALPHA)
    return max(M / math.sin(ALPHA), g_f) * math.cos(ALPHA)


def _bar(n: int, span: tuple[float, float]) -> tuple[float, float]:
    """The ends of an n-tooth bar on whole pitches, its middle nearest the span's."""
    middle = (span[0] + span[1]) / 2
    a = min(range(-200, 200), key=lambda a: (abs((a + n / 2) * P - middle), a))
    return a * P, (a + n) * P


def _carries(ends: tuple[float, float], span: tuple[float, float]) -> bool:
    return ends[0] <= span[0] + 1e-9 and ends[1] >= span[1] - 1e-9


# p1 at 0 and p2 r_a1 + r_a2 + m = 42 mm along the bar: the span their paths need
SPAN_TWO = (-_reach(16), 42 + _reach(20))


def test_the_reach_by_hand():
    from gearlang.cad.checks.racks import bar_ends, contacts
    layout = _layout(TWO.replace("TEETH", "12"))
    found = {pinion: (f, e) for _, _, _, pinion, f, e in contacts(layout)}
    assert found["p1"] == pytest.approx((0.0, _reach(16)), abs=1e-9)
    assert found["p2"] == pytest.approx((18 + 22 + M, _reach(20)), abs=1e-9)   # r_a1 + r_a2 + m
    assert _reach(20) == pytest.approx(5.4950, abs=1e-4) and _reach(16) == pytest.approx(5.4950, abs=1e-4)
    # the span -5.495 .. 47.495 (middle 21.0): 12 teeth from -3 p to 9 p (middle 3 p = 18.85;
    # 4 p = 25.13 is further); the old layout, -7 p to 5 p, missed p2
    assert _bar(12, SPAN_TWO) == pytest.approx((-3 * P, 9 * P), abs=1e-9)
    assert bar_ends(layout, "bar") == pytest.approx(_bar(12, SPAN_TWO), abs=1e-9)


def test_a_bar_short_of_the_second_pinion_is_refused():
    """H64: the bar centred on its pinions' span. A bar on whole pitches [a p, (a + n) p]
    carries -5.495 .. 47.495 mm when a <= -1 (a p <= -5.495) and a + n >= 8 (7 p = 43.98 <
    47.495 <= 8 p): n >= 9, 9 teeth from -p to 8 p; with 8 teeth no a does. Centred, 12
    teeth carry both (the old layout, centred on p1, refused them and asked for 17). 8 teeth,
    from -p to 7 p, are refused, the help asking for 9."""
    assert all(not _carries((a * P, (a + 8) * P), SPAN_TWO) for a in range(-50, 50))
    need = next(n for n in range(3, 40) if any(_carries((a * P, (a + n) * P), SPAN_TWO)
                                               for a in range(-50, 50)))
    assert need == 9 and _carries(_bar(9, SPAN_TWO), SPAN_TWO)
    assert _bar(8, SPAN_TWO) == pytest.approx((-P, 7 * P), abs=1e-9)
    layout = _layout(TWO.replace("TEETH", "8"))
    errors = _errors(layout)
    assert [d.code for d in errors] == ["cad-rack-too-short"]
    assert f"`rack bar (teeth = {need})`" in errors[0].help
    assert errors[0].span.line == 11                     # `mesh bar -- p2`
    assert "`p2`" in errors[0].message
    assert _errors(_layout(TWO.replace("TEETH", "12"))) == []
    assert _errors(_layout(TWO.replace("TEETH", str(need)))) == []
    from gearlang.frontend import compile_text
    fixed = TWO.replace("    rack bar (teeth = TEETH)", "    " + errors[0].help.split("`")[1])
    assert not compile_text(fixed, "t.gear").diagnostics.has_errors   # the help's code is gearlang


def test_the_racks_travel_by_hand():
    """A 10-tooth bar below a 20-tooth pinion, centred on its path (-+5.495 mm): -5 p to 5 p
    (the old layout: -6 p to 4 p). It slides +w r = 20 mm/rad and keeps the contact on its
    teeth for s in [5.495 - 5p, 5p - 5.495]: theta within -+1.2960 rad (74.26 deg)."""
    from gearlang.cad.checks.racks import travel
    layout = _layout(SLIDE.replace("TEETH", "10").replace("AT", "40mm, 0mm"))
    e, k = _reach(20), 20.0
    lo, hi = _bar(10, (-e, e))
    assert (lo, hi) == pytest.approx((-5 * P, 5 * P), abs=1e-9)
    assert travel(layout) == pytest.approx(((e - hi) / k, (-e - lo) / k), abs=1e-9)
    assert math.degrees(travel(layout)[1]) == pytest.approx(74.26, abs=0.01)


def test_a_gear_the_bar_slides_into_is_refused():
    """A 9-tooth bar below p, centred on p's path to the pitch (a tie: -5 p to 4 p, not
    -4 p to 5 p), and idler i (r_a = 22 mm) at (40, 0): at rest the bar (x in [-5 p, 4 p] =
    [-31.4, 25.1], y in [-28.5, -18]) clears its disc by hypot(40 - 4 p, 18) - 22 = 1.35 mm;
    slid to the end of its travel (5 p - 5.495 = +25.9 mm, 74.26 deg; x up to 51.05) it spans
    x = 40 and the disc reaches 22 - 18 = 4 mm into it. The old check (input angle 0) passed
    it. At (32, 24), as far from p, its tips stop at y = 24 - 22 = 2 mm, clear over any
    travel."""
    from gearlang.cad.checks.clearance import clearance_diagnostics
    e = _reach(20)
    assert _bar(9, (-e, e)) == pytest.approx((-5 * P, 4 * P), abs=1e-9)
    layout = _layout(SLIDE.replace("TEETH", "9").replace("AT", "40mm, 0mm"))
    assert math.hypot(40 - 4 * P, 18) - 22 == pytest.approx(1.35, abs=0.01)
    assert 4 * P + 5 * P - e > 40
    found = clearance_diagnostics(layout)
    assert [d.code for d in found] == ["cad-body-interference"]
    assert float(found[0].message.split("by ")[1].split(" mm")[0]) == pytest.approx(22 - 18, rel=1e-3)
    assert f"{math.degrees((5 * P - e) / 20):.4g} deg" == "74.26 deg"
    assert "74.26 deg" in found[0].notes[0]
    assert clearance_diagnostics(_layout(SLIDE.replace("TEETH", "9").replace("AT", "32mm, 24mm"))) == []


def test_an_unmeshed_rack_of_two_teeth():
    """H54's open mutant: rack_phase's floor for a rack in no mesh. `cad` refuses 2 teeth
    (`cad-bad-teeth`: at least 3); the layout (the Python API, past that check) draws it
    with 3 teeth from x0 = 0, unsheared, so its bar is 3 p = 18.85 mm long."""
    from gearlang.cad.checks.racks import bar_ends
    from gearlang.cad.layout.mapping import cad_diagnostics
    from gearlang.cad.layout.phases import rack_phase
    text = ("train t {\n    module 2mm\n    ground frame\n    gear p (teeth = 20)\n    gear q (teeth = 20)\n"
            "    rack r (teeth = 2)\n    revolute p, q -> frame\n    prismatic r -> frame\n"
            "    mesh p -- q\n    analyze { input p output q }\n}\n")
    layout = _layout(text)
    assert [d.code for d in cad_diagnostics(layout.train) if d.severity.value == "error"] == ["cad-bad-teeth"]
    assert rack_phase(layout.specs["r"], layout, "r") == (0.0, 3, 0.0)
    lo, hi = bar_ends(layout, "r")
    assert (lo, hi) == pytest.approx((-P - P / 2, P + P / 2), abs=1e-12)
    assert hi - lo == pytest.approx(3 * P, abs=1e-12)


ONE = """train t {
    module 2mm
    face_width 10mm
    ground frame
    gear p1 (teeth = 16PINION)
    rack bar (teeth = 12RACK)
    revolute p1 -> frame
    prismatic bar -> frame
    mesh p1 -- bar
    analyze { input p1 output bar }
}
"""


def test_a_shifted_pinions_reach_is_set_by_its_tip_circle():
    """H62's K1. z = 16, x = 0.5: r = 16, r_a = r + (1 + x) m = 19 (no tip shortening: ISO
    21771's k is for two gears set closer than a + (x1 + x2) m; a rack pair stands at r + x m
    = 17), r_b = 16 cos 20. Toward the pinion's tip g_f = sqrt(19^2 - r_b^2) - 16 sin 20,
    g_f cos 20 = 5.7738 mm; toward the rack's tip g_a = (16 - 17 + 2) / sin 20 gives only
    2.7475 mm, so the pinion's tip sets e."""
    from gearlang.cad.checks.racks import contacts
    r, x = M * 16 / 2, 0.5
    r_a, r_b = r + (1 + x) * M, r * math.cos(ALPHA)
    g_f = math.sqrt(r_a ** 2 - r_b ** 2) - r * math.sin(ALPHA)
    g_a = (r - (r + x * M) + M) / math.sin(ALPHA)
    assert (g_f * math.cos(ALPHA), g_a * math.cos(ALPHA)) == pytest.approx((5.7738, 2.7475), abs=1e-4)
    layout = _layout(ONE.replace("PINION", ", profile_shift = 0.5").replace("RACK", ""))
    [(_, _, _, pinion, f, e)] = contacts(layout)
    assert pinion == "p1" and f == pytest.approx(0.0, abs=1e-9)
    assert e == pytest.approx(g_f * math.cos(ALPHA), abs=1e-9)


@pytest.mark.parametrize("hand, mate, sign", [("right", "left", +1), ("left", "right", -1)])
def test_a_helical_bars_ends_hold_at_both_faces(hand: str, mate: str, sign: int):
    """H62's K4, K5. A right-hand pinion's teeth turn counter-clockwise going up +z
    (docs/language.md's helix sign, Eq. 1.9), so its tooth at the bottom, on the rack, moves
    +x by b tan(beta) = 10 tan 20 = 3.6397 mm over the face, and the rack's teeth with it; a
    left-hand one, -x. The bar's outline (gearlang.cad.profiles.rack) at z = 0 and moved by
    that at z = b: the ends that hold at both are the inner of each pair (the rack takes the
    other hand, checks.py's `_hands`)."""
    from gearlang.cad.checks.racks import bar_ends
    from gearlang.cad.layout.phases import rack_phase
    from gearlang.cad.profiles.rack import rack_outline
    helix = ", helix = 20deg, hand = "
    text = ONE.replace("PINION", helix + hand).replace("RACK", helix + mate)
    assert not [d for d in analyze(text).diagnostics if d.severity.value == "error"]
    layout = _layout(text)
    spec = layout.specs["bar"]
    x0, teeth, _ = rack_phase(spec, layout, "bar")
    assert teeth == 12
    xs = [x for x, _ in rack_outline(spec, x0, teeth)]
    shear = sign * 10 * math.tan(math.radians(20))
    bottom, top = (min(xs), max(xs)), (min(xs) + shear, max(xs) + shear)
    assert max(xs) - min(xs) == pytest.approx(12 * math.pi * M / math.cos(math.radians(20)), abs=1e-9)
    expected = (max(bottom[0], top[0]), min(bottom[1], top[1]))
    assert bar_ends(layout, "bar") == pytest.approx(expected, abs=1e-9)
    assert expected[1] - expected[0] == pytest.approx(max(xs) - min(xs) - 3.6397, abs=1e-4)


def test_a_pinion_off_the_bars_low_end_is_refused_with_teeth_that_reach_it():
    """H62's K9, K10. p1 at (0, 0), p2 at (-42, 4) on the bar (r 20: its axis 16 + 4 = 20
    above the pitch line): p2's contact spans -42 -+ 5.495 mm; every pinion's contact,
    -47.495 .. 5.495 (middle -21.0), is carried by [a p, (a + n) p] when a <= -8 and
    a + n >= 1: n = 9. H64: 8 teeth centred on that span run -7 p .. p (-43.98 .. 6.28 mm),
    short at the low end only (-8 p .. 0 is further off the middle and misses p1)."""
    from gearlang.cad.checks.racks import contacts
    text = TWO.replace("TEETH", "8").replace("revolute p1, p2 -> frame",
                                             "revolute p1 -> frame at (0mm, 0mm)\n"
                                             "    revolute p2 -> frame at (-42mm, 4mm)")
    layout = _layout(text)
    found = {pinion: (f, e) for _, _, _, pinion, f, e in contacts(layout)}
    assert sorted(found) == ["p1", "p2"]
    assert found["p1"] == pytest.approx((0.0, _reach(16)), abs=1e-9)
    assert found["p2"] == pytest.approx((-42.0, _reach(20)), abs=1e-9)
    span = (-42 - _reach(20), _reach(16))
    ends = _bar(8, span)
    assert ends == pytest.approx((-7 * P, P), abs=1e-9)
    assert ends[0] > span[0] and ends[1] >= span[1]     # short at its low end only
    need = next(n for n in range(3, 40) if any(_carries((a * P, (a + n) * P), span) for a in range(-50, 50)))
    assert need == 9 and _carries(_bar(need, span), span)
    errors = _errors(layout)
    assert [d.code for d in errors] == ["cad-rack-too-short"] and "`p2`" in errors[0].message
    assert f"`rack bar (teeth = {need})`" in (errors[0].help or "")
    assert _errors(_layout(text.replace("rack bar (teeth = 8)", f"rack bar (teeth = {need})"))) == []
