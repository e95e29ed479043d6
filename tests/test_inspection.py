"""Data sheets: tooth thickness, span W_k over k teeth, dimension over balls M_d
(gearlang.analysis.geometry.inspection), each against a calculation written here: KHK's
form of the k rule, and the involute built point by point with the span and the pins found
by numerical geometry (scipy), not by the closed forms under test."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import sympy
from scipy.optimize import brentq, minimize_scalar

from gearlang.analysis.geometry import inspection
from gearlang.analysis.geometry.involute import ToothGeometry, transverse_pressure_angle

ALPHA = math.radians(20)


def tooth(z: int, m: object, x: object = 0, beta_deg: object = 0, internal: bool = False) -> ToothGeometry:
    beta = sympy.nsimplify(beta_deg) * sympy.pi / 180
    m, x = sympy.nsimplify(m), sympy.nsimplify(x)
    alpha_n = sympy.pi / 9
    return ToothGeometry(sympy.Integer(z), m, m / sympy.cos(beta), alpha_n,
                         transverse_pressure_angle(alpha_n, beta), beta, x, sympy.Integer(1),
                         sympy.Rational(5, 4), sympy.Rational(38, 100), internal)


def inv(a: float) -> float:
    return math.tan(a) - a


def khk_k(z: int, x: float, beta: float) -> int:
    """KHK (Gear Technical Reference, "span measurement of helical gears"): k = round(z K(f,
    beta) + 0.5), K = 1/pi [(1 + sin^2 b/(cos^2 b + tan^2 a_n)) sqrt((cos^2 b + tan^2 a_n)
    (sec b + 2 f)^2 - 1) - inv a_t - 2 f tan a_n], f = x/z."""
    f = x / z
    c2, t2 = math.cos(beta) ** 2, math.tan(ALPHA) ** 2
    alpha_t = math.atan(math.tan(ALPHA) / math.cos(beta))
    big = ((1 + math.sin(beta) ** 2 / (c2 + t2)) * math.sqrt((c2 + t2) * (1 / math.cos(beta) + 2 * f) ** 2 - 1)
           - inv(alpha_t) - 2 * f * math.tan(ALPHA)) / math.pi
    return round(z * big + 0.5)


def test_khk_worked_example_span_of_a_shifted_spur_gear() -> None:
    """KHK, Gear Technical Reference, the worked span example of a shifted spur gear:
    m = 3, alpha = 20 deg, z = 24, x = +0.4 gives k_th = 3.78787, k = 4, W = 32.8266 mm
    to the digits printed. (The source could not be opened where this test was written: the
    figures are quoted from the table as remembered, and KHK's own K(f) form below gives
    the same k_th to every printed digit.)"""
    f = 0.4 / 24
    c2, t2 = 1.0, math.tan(ALPHA) ** 2
    k_th = 24 * ((1 + 0 / (c2 + t2)) * math.sqrt((c2 + t2) * (1 + 2 * f) ** 2 - 1)
                 - inv(ALPHA) - 2 * f * math.tan(ALPHA)) / math.pi + 0.5
    assert round(k_th, 5) == 3.78787
    t = tooth(24, 3 * sympy.Rational(1, 1000), sympy.Rational(2, 5))
    assert inspection.span_teeth(t) == 4
    assert round(float(inspection.span_measurement(t, 4)) * 1000, 4) == 32.8266


@pytest.mark.parametrize("z", [12, 17, 24, 31, 48, 75, 120])
@pytest.mark.parametrize("x", [-0.3, 0.0, 0.4])
@pytest.mark.parametrize("beta", [0, 15, 30])
def test_span_teeth_follow_khk_rule(z: int, x: float, beta: int) -> None:
    assert inspection.span_teeth(tooth(z, 2, x, beta)) == khk_k(z, x, math.radians(beta))


@pytest.mark.parametrize("z", list(range(8, 201, 7)) + [18, 19, 27, 28, 36, 37])
def test_span_teeth_of_a_plain_spur_gear(z: int) -> None:
    """x = 0, spur, 20 deg: k = round(z alpha / 180 deg + 1/2) (ISO 21771, DIN 3960), an
    exact half rounded down as the usual tables have it (z = 10..18: k = 2, 19..27: 3,
    28..36: 4, 37..45: 5), i.e. k = ceil(z / 9)."""
    assert inspection.span_teeth(tooth(z, 1)) == -(-z // 9)


def _flank(r_b: float, centre: float, half_base: float, side: int, t: np.ndarray) -> np.ndarray:
    """Points of the involute flank of a tooth centred at `centre` whose half angle at the
    base circle is `half_base`, side +1 (counter-clockwise flank) or -1, at roll angles t."""
    start = centre + side * half_base
    phi = start - side * (t - np.arctan(t))       # the flank closes in on the centre outward
    rho = r_b * np.sqrt(1 + t * t)
    return np.stack([rho * np.cos(phi), rho * np.sin(phi)], axis=-1)


def _spur_parts(z: int, m: float, x: float):
    r = z * m / 2
    r_b = r * math.cos(ALPHA)
    s = m * (math.pi / 2 + 2 * x * math.tan(ALPHA))
    half_base = s / (2 * r) + inv(ALPHA)             # half the tooth's angle on the base circle
    t_tip = math.sqrt(((r + m * (1 + x)) / r_b) ** 2 - 1)
    return r, r_b, half_base, t_tip


@pytest.mark.parametrize("z,m,x", [(24, 3, 0.4), (17, 2, 0.25), (40, 1, 0), (101, 1.5, -0.2)])
def test_span_is_the_width_across_k_teeth_flanks(z: int, m: float, x: float) -> None:
    """The outer flanks of k teeth (built point by point), projected on the direction
    perpendicular to their centre line: max - min is W_k, the same at any small turn."""
    t = tooth(z, m, x)
    k = inspection.span_teeth(t)
    exact = inspection.span_measurement(t, k)
    assert not exact.has(sympy.Float)                         # a closed form, exact
    r, r_b, half_base, t_tip = _spur_parts(z, m, x)
    pitch = 2 * math.pi / z
    roll = np.linspace(0, t_tip, 200001)
    left = _flank(r_b, (k - 1) / 2 * pitch, half_base, +1, roll)    # tooth k-1's outer flank
    right = _flank(r_b, -(k - 1) / 2 * pitch, half_base, -1, roll)  # tooth 0's
    for turn in (0.0, 0.01, -0.02):
        normal = np.array([-math.sin(turn), math.cos(turn)])
        width = (left @ normal).max() - (right @ normal).min()
        assert width == pytest.approx(float(exact), rel=1e-9)


def _centre_radius(z: int, m: float, x: float, ball: float, internal: bool) -> float:
    """Where a pin of diameter `ball` sits in a space: its centre on the space's centre line
    (angle 0) at the radius where its distance to a flank (the involute built here, the
    nearest point found numerically) is ball/2. External: the flank of the tooth centred at
    pitch/2; ring: its space is shaped like an external tooth of thickness e = s (KHK),
    centred at 0, the pin inside it."""
    r, r_b, half_base, _ = _spur_parts(z, m, x)
    centre, side = (0.0, +1) if internal else (math.pi / z, -1)

    def gap(rho: float) -> float:
        p = np.array([rho, 0.0])
        f = lambda u: float(np.linalg.norm(_flank(r_b, centre, half_base, side, np.array([u]))[0] - p))  # noqa: E731
        return minimize_scalar(f, bounds=(0.0, 1.2), method="bounded",
                               options={"xatol": 1e-14}).fun - ball / 2

    # a ring's pin lies inside its contact circle r + x m (the space narrows outward)
    return brentq(gap, r_b * 1.0001, r + x * m if internal else 1.2 * r, xtol=1e-13)


@pytest.mark.parametrize("z,m,x,internal", [(20, 1, 0, False), (21, 1, 0.2, False), (24, 3, 0.4, False),
                                            (60, 1.5, 0, True), (45, 2, 0.2, True)])
def test_dimension_over_pins_from_the_geometry(z: int, m: float, x: float, internal: bool) -> None:
    t = tooth(z, m, x, internal=internal)
    ball = float(inspection.ideal_ball(t))
    expected = float(inspection.dimension_over_balls(t, sympy.Float(ball, 30)))
    rho = _centre_radius(z, m, x, ball, internal)
    across = 2 * rho if z % 2 == 0 else 2 * rho * math.cos(math.pi / (2 * z))
    measured = across - ball if internal else across + ball
    assert measured == pytest.approx(expected, rel=1e-9)


HELICAL = "examples/seed/helical.gear"


def test_analyze_prints_datasheets_and_json(capsys: pytest.CaptureFixture) -> None:
    """`analyze --format datasheet` quotes each gear's W_k and M_d in mm (the seed's helical
    pair: m_n 2 mm, 20 deg, beta 20 deg, 20 and 40 teeth); the JSON `datasheet` the same."""
    from pathlib import Path

    from gearlang.cli import main
    path = str(Path(__file__).resolve().parent.parent / HELICAL)
    assert main(["analyze", path, "--format", "datasheet"]) == 0
    text = capsys.readouterr().out
    pinion, wheel = tooth(20, sympy.Rational(1, 500), 0, 20), tooth(40, sympy.Rational(1, 500), 0, 20)
    for t in (pinion, wheel):
        k = inspection.span_teeth(t)
        span_mm = float(inspection.span_measurement(t, k)) * 1000
        assert f"| W_k     | {span_mm:.4f}" in text
        assert f"| k       | {k} " in text
    assert "| hand of helix" in text and "right" in text and "left" in text
    assert main(["analyze", path, "--format", "json"]) == 0
    sheets = json.loads(capsys.readouterr().out)["trains"][0]["datasheet"]
    assert [s["gear"] for s in sheets] == ["pinion", "wheel"]
    t = pinion
    ball = inspection.ideal_ball(t)
    assert sheets[0]["span"] == pytest.approx(float(inspection.span_measurement(t, sheets[0]["span_teeth"])) * 1000, rel=1e-12)
    assert sheets[0]["over_balls"] == pytest.approx(float(inspection.dimension_over_balls(t, sympy.N(ball, 40))) * 1000, rel=1e-12)
    assert sheets[0]["hand"] == "right" and sheets[1]["hand"] == "left"
    assert sheets[0]["tip_diameter"] == pytest.approx(2 * 20 * 2 / math.cos(math.radians(20)) / 2 + 4, rel=1e-12)


@pytest.mark.parametrize("z,x,beta,internal", [(8, -1.2, 0, False), (10, -1.0, 0, False),
                                               (20, 1.5, 0, True), (12, 2.5, 0, True),
                                               (400, 0, 0, False), (7, 30, 0, False),
                                               (7, -3, 0, False), (200, 0, 60, False)])
def test_odd_gears_give_a_sheet_without_balls_rather_than_fail(z: int, x: float, beta: int,
                                                               internal: bool) -> None:
    """Where no ball touches both involutes the sheet leaves D_M and M_d out (None); where
    one does, M_d is real and beyond the ball. A span is given only over at most half the
    teeth and when it is positive (x = -3 on 7 teeth leaves no teeth; 60 deg of helix on
    200 teeth asks for k = 131, W_k wider than the gear)."""
    t = tooth(z, 1, x, beta, internal=internal)
    sheet = inspection.datasheet("g", t, None)
    assert sheet is not None and sheet.teeth == z
    assert (sheet.span is None) == (sheet.span_teeth is None)
    if sheet.span is not None:
        assert 2 * sheet.span_teeth <= z and float(sheet.span) > 0
    if (z, x) in ((7, 30), (7, -3)) or beta == 60:
        assert sheet.span is None
    d_y = float(2 * t.pitch_radius + 2 * t.x * t.module_n)
    if d_y <= float(2 * t.base_radius):
        assert sheet.ball is None and sheet.over_balls is None
    if sheet.ball is not None:
        assert 0 < float(sheet.ball) < float(sheet.over_balls)


def test_datasheet_format_on_errors_and_without_trains(tmp_path, capsys: pytest.CaptureFixture) -> None:
    """A file with errors prints its diagnostics and no empty data sheet (exit 1); a file
    without trains says so (exit 0); a train without cylindrical gears says so."""
    from gearlang.cli import main
    bad = tmp_path / "bad.gear"
    bad.write_text("train t { ground f\n gear a (teeth = 20, module = 2mm)\n revolute a -> f\n"
                   " gear b (teeth = q) }\n")
    assert main(["analyze", str(bad), "--format", "datasheet"]) == 1
    captured = capsys.readouterr()
    assert captured.out == "" and "unknown-name" in captured.err
    none = tmp_path / "none.gear"
    none.write_text("param q = 2\n")
    assert main(["analyze", str(none), "--format", "datasheet"]) == 0
    assert "declares no `train`" in " ".join(capsys.readouterr().out.split())   # wrapped lines
    shaft = tmp_path / "shaft.gear"
    shaft.write_text("train t { ground f\n shaft s\n revolute s -> f }\n")
    assert main(["analyze", str(shaft), "--format", "datasheet"]) == 0
    assert "has no gear a data sheet is made for" in " ".join(capsys.readouterr().out.split())
    worm = Path(__file__).resolve().parent.parent / "examples" / "worm_reducer.gear"
    assert main(["analyze", str(worm), "--format", "datasheet"]) == 0   # it has a module, but no sheet
    assert "not for racks, bevel or noncircular gears, worms or worm wheels" in " ".join(capsys.readouterr().out.split())
    free = tmp_path / "free.gear"
    free.write_text("param N in 18..30 \"teeth\"\ntrain t {\n module 2mm\n ground f\n gear a (teeth = N)\n"
                    " gear b (teeth = 40)\n revolute a, b -> f\n mesh a -- b\n}\n")
    assert main(["analyze", str(free), "--format", "datasheet"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "No sheet for `a`:" in out and "free param" in out


def test_worms_and_worm_wheels_have_no_data_sheet() -> None:
    """The worm reducer's sheet read m_x = 4 mm as the normal module (d = 40.79 mm where
    d = q m_x = 40 mm, by hand) and the wheel's as a spur gear; neither is measured that way,
    so neither gets a sheet (the worm pair's table has their geometry)."""
    from gearlang.analysis.api import analyze

    root = Path(__file__).resolve().parent.parent
    result = analyze(root / "examples" / "worm_reducer.gear")
    worm_gears = {g for t in result.model.trains for m in t.meshes if m.kind.value == "worm" for g in (m.a, m.b)}
    assert worm_gears
    from gearlang.analysis.geometry.inspection import train_datasheets

    sheets = {s.gear for t in result.trains for s in train_datasheets(t.train, t.pairs, t.exact)}
    assert not worm_gears & sheets


@pytest.mark.parametrize("attrs, why", [
    # s_n = m (pi/2 + 2 x tan 20 deg) = 2 (1.5708 - 2.1838) = -1.226 mm for x = -3 (by hand)
    ("teeth = 20, profile_shift = -3", "no thickness on the reference circle (s_n = -1.226 mm)"),
    # d_f = m (z - 2.5) = 2 (1 - 2.5) = -3 mm for one tooth
    ("teeth = 1", "root circle has no radius (d_f = -3 mm)"),
])
def test_a_gear_in_no_mesh_with_impossible_teeth_is_refused_and_has_no_sheet(attrs: str, why: str) -> None:
    """Its data sheet printed s_n < 0 or d_f < 0 with only `unconnected-body` said."""
    from gearlang.analysis.api import analyze
    from gearlang.analysis.geometry.inspection import train_datasheets

    text = f"train t {{\n    module 2mm\n    ground frame\n    gear a ({attrs})\n    revolute a -> frame\n}}\n"
    result = analyze(text)
    (d,) = [d for d in result.diagnostics if d.code == "tooth-tip-fault"]
    assert why in d.message
    t = result.train()
    assert train_datasheets(t.train, t.pairs, t.exact) == []


def test_an_inch_sheet_quotes_the_diametral_pitch() -> None:
    """`diametral_pitch 10/in`: an inch drawing's data block gives the normal diametral
    pitch P_n = 10 per inch, not a module of 0.1 in; by hand d = z / P = 20/10 = 2 in and
    d_a = (z + 2) / P = 2.2 in."""
    from gearlang.analysis.api import analyze
    from gearlang.report.sections.datasheet import rows, sheets

    spec = ("train dp {\n    diametral_pitch 10/in\n    face_width 1in\n    ground frame\n"
            "    gear pinion (teeth = 20)\n    gear wheel (teeth = 40)\n    revolute pinion, wheel -> frame\n"
            "    mesh pinion -- wheel\n}\n")
    (ta,) = analyze(spec).trains
    table = {symbol: (value, unit) for _, symbol, value, unit in rows(sheets(ta)[0])}
    assert "m_n" not in table and table["P_n"][1] == "1/in"
    assert math.isclose(table["P_n"][0], 10, rel_tol=1e-12)
    assert math.isclose(table["d"][0], 2, rel_tol=1e-12) and math.isclose(table["d_a"][0], 2.2, rel_tol=1e-12)
