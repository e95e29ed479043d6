"""H64: the racks' travel in the CAD room. A pose outside it is refused
(`cad-pose-outside-travel`), a planet's tip disc is judged round its orbit against a bar
over the whole travel, and a bar that slides into a gear is told the tooth count whose
travel clears it (`cad-body-interference`).

Oracles by hand, m = 2 mm, alpha = 20 deg, no shift: p = pi m; a 20-tooth pinion's path of
contact on its rack reaches e = h_a / tan(alpha) = 5.4950 mm either side of its axis' foot
(its own tip, g_f cos(alpha) = 4.32 mm, reaches less); a bar of n teeth below a phase-0
pinion ends on whole pitches, a p and (a + n) p, centred on the span its pinions need (the
lower a on a tie; tests/test_cad_rack_reach.py). A bar below the pinion's pitch circle
slides at +w r = 20 mm per radian of the pinion (v = w r along +x), its band y from -20 -
h_f - 3 m = -28.5 to -20 + h_a = -18 mm.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearlang.frontend import compile_text, load

M = 2.0
P = math.pi * M
E = M / math.tan(math.radians(20))      # 5.4950 mm
RATE = 20.0                             # mm/rad: w r, r = 20 mm
BAND = (-20 - 1.25 * M - 3 * M, -20 + M)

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
    from gearlang.cad.layout.build import prepare
    model = load(text)
    return prepare(model, model.train())


def _bar(n: int, span: tuple[float, float] = (-E, E)) -> tuple[float, float]:
    middle = (span[0] + span[1]) / 2
    a = min(range(-200, 200), key=lambda a: (abs((a + n / 2) * P - middle), a))
    return a * P, (a + n) * P


def _travel(n: int) -> tuple[float, float]:
    """The input angles (rad) over which an n-tooth bar below p keeps p's path (-+e) on its
    teeth: slid by s = 20 theta, lo + s <= -e and hi + s >= e."""
    lo, hi = _bar(n)
    return (E - hi) / RATE, (-E - lo) / RATE


def _pose_errors(text: str, degrees: float) -> list:
    from gearlang.cad.checks.refusals import layout_diagnostics
    return [d for d in layout_diagnostics(_layout(text), math.radians(degrees)) if d.severity.value == "error"]


def test_a_pose_outside_the_travel_is_refused(tmp_path, capsys, monkeypatch):
    """10 teeth, -5 p .. 5 p: the travel is -+(5 p - e)/20 = -+1.2960 rad, -+74.26 deg. At
    100 deg the bar has slid 20 * 1.7453 = +34.91 mm, its low end at -5 p + 34.91 = 3.49 mm,
    past p's path (-5.495): refused on `mesh p -- r` (line 12). The fewest teeth whose bar
    (centred at rest as laid out) still holds -+e slid +34.91 mm: its low end a p <= -e -
    34.91 = -40.40 mm, a <= -7, and the middle nearest 0: 13 teeth (-7 p .. 6 p, the tie's
    lower), not 12 (-6 p .. 6 p) nor 11. The old code built the pose (exit 0)."""
    lo, hi = _travel(10)
    assert (math.degrees(lo), math.degrees(hi)) == pytest.approx((-74.258, 74.258), abs=1e-3)
    text = SLIDE.replace("TEETH", "10").replace("AT", "32mm, 24mm")
    assert _pose_errors(text, 74) == [] and _pose_errors(text, -74) == []
    slid = RATE * math.radians(100)
    assert _bar(10)[0] + slid > -E
    need = next(n for n in range(10, 60) if _bar(n)[0] + slid <= -E and _bar(n)[1] + slid >= E)
    assert need == 13 and _bar(13) == pytest.approx((-7 * P, 6 * P))
    [found] = _pose_errors(text, 100)
    assert found.code == "cad-pose-outside-travel"
    assert (found.span.line, found.span.column) == (12, 5)
    assert "-74.26 to 74.26 deg" in found.notes[0]
    assert "`--at 74deg`" in found.help and f"`rack r (teeth = {need})`" in found.help
    fixed = text.replace("rack r (teeth = 10)", found.help.split("`")[3])
    assert not compile_text(fixed, "t.gear").diagnostics.has_errors      # the help is gearlang
    assert _pose_errors(fixed, 100) == []                                # and it holds the pose
    assert math.degrees(_travel(13)[1]) >= 100
    [low] = _pose_errors(text, -80)                                      # past the other end
    assert low.code == "cad-pose-outside-travel" and "`--at -74deg`" in low.help
    # the command line: located, exit 1, no traceback
    from gearlang.cli import main
    monkeypatch.setenv("NO_COLOR", "1")
    spec = tmp_path / "slide.gear"
    spec.write_text(text, encoding="utf-8")
    assert main(["codegen", str(spec), "--at", "100deg", "-o", str(tmp_path / "m.py")]) == 1
    err = capsys.readouterr().err
    assert "error[cad-pose-outside-travel]" in err and "slide.gear:12:5" in err
    assert "Traceback" not in err and not (tmp_path / "m.py").exists()


PLANET = """train t {
    module 2mm
    face_width 10mm
    ground frame
    carrier arm
    gear s1 (teeth = 20)
    gear s2 (teeth = 18)
    body planet {
        gear p1 (teeth = 10)
        gear p2 (teeth = 12)
    }
    rack r (teeth = 10)
    revolute s1, s2, arm -> frame
    revolute planet -> arm
    prismatic r -> frame
    mesh s1 -- p1
    mesh p2 -- s2
    mesh s1 -- r
    analyze { input s1  held s2  output arm }
}
"""


def test_a_planets_disc_is_judged_round_its_orbit():
    """A bar below sun s1 (20 teeth, as p above), planet p1 (10 teeth, r_a = 12 mm) on arm at
    a = 30 mm, the arm driven by s1 against the held s2 through p2 (12) on 18: relative to the
    arm s2 turns (20/10)(12/18) = 4/3 of s1, so -w_c = 4/3 (w_s1 - w_c), w_c = 4 w_s1. At rest
    p1 sits at (30, 0): its disc stops at y = -12, 6 mm above the bar (band -28.5 .. -18), and
    the old check, the disc held there while the bar slid, passed it. Round its orbit, at 4
    theta, the planet's centre enters the bar (y = 30 sin(4 theta) in the band while x lies
    on the slid bar): depth r_a = 12 mm. By numpy over the travel (-+74.26 deg), the disc's
    reach into the bar's rectangle, slid 20 theta, its ends -5 p .. 5 p."""
    from gearlang.cad.checks.clearance import clearance_diagnostics
    layout = _layout(PLANET)
    assert layout.bodies["arm"].ratio == pytest.approx(4.0)
    assert (layout.bodies["planet"].x, layout.bodies["planet"].y) == pytest.approx((30.0, 0.0))
    lo, hi = _travel(10)
    theta = np.linspace(lo, hi, 200001)
    cx, cy = 30 * np.cos(4 * theta), 30 * np.sin(4 * theta)
    x0, x1 = _bar(10)[0] + RATE * theta, _bar(10)[1] + RATE * theta
    gap = np.hypot(np.maximum(np.maximum(x0 - cx, cx - x1), 0), np.maximum(np.maximum(BAND[0] - cy, cy - BAND[1]), 0))
    depth = 12 - gap
    assert 12 - math.hypot(0, 0 - BAND[1]) < 0          # at rest: clear
    assert depth.max() == pytest.approx(12.0, abs=1e-9)
    found = [d for d in clearance_diagnostics(layout) if "`p1`" in d.message]
    assert [d.code for d in found] == ["cad-body-interference"]
    assert float(found[0].message.split("by ")[1].split(" mm")[0]) == pytest.approx(depth.max(), abs=1e-3)
    at = math.radians(float(found[0].notes[0].split("input angle ")[1].split(" deg")[0]))
    k = int(np.argmin(abs(theta - at)))
    assert depth[k] == pytest.approx(12.0, abs=0.05)     # the note's angle is where it is deepest


def _slid_reach(n: int, centre: tuple[float, float], radius: float) -> float:
    """By numpy: the deepest a disc about a fixed `centre` reaches into the n-tooth bar below
    p (its band, its ends slid 20 theta) over that bar's own travel."""
    theta = np.linspace(*_travel(n), 200001)
    x0, x1 = _bar(n)[0] + RATE * theta, _bar(n)[1] + RATE * theta
    gap = np.hypot(np.maximum(np.maximum(x0 - centre[0], centre[0] - x1), 0),
                   max(BAND[0] - centre[1], centre[1] - BAND[1], 0))
    return float((radius - gap).max())


def test_a_bar_that_slides_into_a_gear_is_told_the_teeth_that_clear_it():
    """9 teeth below p and idler i (r_a = 22) at (40, 0) (tests/test_cad_rack_reach.py: 4 mm
    deep at the end of the travel). Whatever its teeth, a bar centred on p's path (-+e) that
    keeps the path on its teeth slides its far end out to L - e (L = n p its length); the
    idler's disc meets the bar's top y = -18 for x > 40 - sqrt(22^2 - 18^2) = 27.35 mm, so the
    bar clears while n p - e <= 27.35: n <= (27.35 + 5.495) / p = 5.23, 5 teeth (the most
    below 9; 3 to 5 all carry p). numpy over each bar's own travel agrees: 5 clears, 6 does
    not. The old help named no tooth count."""
    from gearlang.cad.checks.clearance import clearance_diagnostics
    edge = 40 - math.sqrt(22 ** 2 - 18 ** 2)
    teeth = math.floor((edge + E) / P)
    assert teeth == 5
    assert _slid_reach(5, (40, 0), 22) < 0 < _slid_reach(6, (40, 0), 22)
    assert all(_slid_reach(n, (40, 0), 22) > 0 for n in range(6, 10))
    text = SLIDE.replace("TEETH", "9").replace("AT", "40mm, 0mm")
    [found] = clearance_diagnostics(_layout(text))
    assert found.code == "cad-body-interference"
    assert f"`rack r (teeth = {teeth})`" in found.help
    fixed = text.replace("rack r (teeth = 9)", found.help.split("`")[-2])
    assert not compile_text(fixed, "t.gear").diagnostics.has_errors
    assert clearance_diagnostics(_layout(fixed)) == []                   # re-checked


def test_a_planet_round_its_orbit_is_told_the_teeth_that_clear_it():
    """The planet case above: 3 teeth (-2 p .. p, the tie's lower) keep s1's path on the bar
    for theta in [(e - p) / 20, (2 p - e) / 20] = [-2.26, 20.26] deg, so p1 goes round from
    -9.0 to 81.0 deg of its orbit: its centre's y = 30 sin(4 theta) >= -4.70 and its disc
    stops 16.7 mm down, above the bar's top (-18). numpy over the orbit agrees; 4 teeth
    (-2 p .. 2 p) keep it to -+20.26 deg, the planet going to -81.0 deg, 29.6 mm down: its
    disc reaches into the bar."""
    from gearlang.cad.checks.clearance import clearance_diagnostics

    def reach(n: int) -> float:
        theta = np.linspace(*_travel(n), 200001)
        cx, cy = 30 * np.cos(4 * theta), 30 * np.sin(4 * theta)
        x0, x1 = _bar(n)[0] + RATE * theta, _bar(n)[1] + RATE * theta
        gap = np.hypot(np.maximum(np.maximum(x0 - cx, cx - x1), 0),
                       np.maximum(np.maximum(BAND[0] - cy, cy - BAND[1]), 0))
        return float((12 - gap).max())
    assert _bar(3) == pytest.approx((-2 * P, P)) and _bar(4) == pytest.approx((-2 * P, 2 * P))
    assert math.degrees(_travel(3)[0]) == pytest.approx(-2.26, abs=0.01)
    assert math.degrees(_travel(4)[0]) == pytest.approx(-20.26, abs=0.01)
    assert reach(3) < 0 < reach(4)
    [found] = [d for d in clearance_diagnostics(_layout(PLANET)) if "`p1`" in d.message]
    assert "`rack r (teeth = 3)`" in found.help
    fixed = PLANET.replace("rack r (teeth = 10)", "rack r (teeth = 3)")
    assert [d for d in clearance_diagnostics(_layout(fixed)) if "`p1`" in d.message] == []


RIDING = """train t {
    module 2mm
    face_width 10mm
    ground frame
    carrier arm
    gear s (teeth = 20)
    gear p (teeth = 20)
    ring q (teeth = 60)
    rack r (teeth = 10)
    revolute s, arm, q -> frame
    revolute p -> arm
    prismatic r -> arm
    mesh s -- p
    mesh p -- q
    mesh p -- r
    analyze { input s  HELD }
}
"""


def test_a_rack_on_a_planet_is_refused_plainly():
    """A rack meshing planet p (on arm, which turns at 20/80 = 1/4 of s with q held): the
    layout slides the bar along a fixed line of the ground while p goes round, so neither
    its reach nor its clearance could be judged; refused as `cad-unsupported-mesh` on `mesh
    p -- r` (line 15), no other rack finding beside it (the old code built on, reporting a
    clash of the bar with s at 87 deg of a travel computed as if p stood still). With the arm
    held, p's axis stands: no refusal of the mesh."""
    from gearlang.cad.checks.refusals import layout_diagnostics
    layout = _layout(RIDING.replace("HELD", "held q"))
    assert layout.bodies["arm"].ratio == pytest.approx(20 / 80)
    found = [d for d in layout_diagnostics(layout) if d.severity.value == "error"]
    assert [d.code for d in found] == ["cad-unsupported-mesh"]
    assert found[0].span.line == 15 and "`p` goes round `arm`" in found[0].message
    assert "`prismatic r -> frame`" in found[0].help
    still = _layout(RIDING.replace("HELD", "held arm"))
    assert "cad-unsupported-mesh" not in {d.code for d in layout_diagnostics(still)}
