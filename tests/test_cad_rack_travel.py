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
