"""A rack meshing two pinions, neither with `at` (H53's open item): the second pinion on
the first one's side of the bar, further along it, in phase with the rack, and turning as
the analysis says.

Oracles by hand: pitch radii r = m z / 2 (16 and 20 mm at m = 2, z = 16, 20), tip radii
r + m (18 and 22 mm), the second axis r_a1 + r_a2 + m = 42 mm along the bar from the
first; the bar below p1 (pitch line y = -16 mm), so p2's axis at y = -16 + 20 = 4 mm. Both
pinions touch the bar with their lowest pitch point, where a turn w moves the pitch circle
by +w r along x, so the bar's v = w1 r1 = w2 r2: w2 / w1 = +16/20 (the analysis' g = +4/5;
not a reversal, since both sit on the same side). A rack tooth in p2's space where p2
meets the bar: on p2's contact ray (straight down), the bar's tooth centre x lies half a
pitch of p2 from a tooth centre of p2, measured along its pitch circle.
"""

from __future__ import annotations

import math

import pytest

from gearlang.frontend import load

SPEC = """train t {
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
M, Z1, Z2 = 2.0, 16, 20
R1, R2 = M * Z1 / 2, M * Z2 / 2            # 16, 20 mm
RA1, RA2 = R1 + M, R2 + M                  # 18, 22 mm
PITCH = math.pi * M                        # the rack's pitch, mm


def _layout(teeth: int = 30):
    pytest.importorskip("numpy")
    from gearlang.cad.layout.build import prepare
    model = load(SPEC.replace("TEETH", str(teeth)))
    return prepare(model, model.train())


def test_second_pinion_further_along_the_same_side():
    layout = _layout()
    p1, p2, bar = (layout.bodies[n] for n in ("p1", "p2", "bar"))
    assert (bar.x - p1.x, bar.y - p1.y) == pytest.approx((0.0, -R1), abs=1e-12)
    assert (p2.x - p1.x, p2.y - p1.y) == pytest.approx((RA1 + RA2 + M, R2 - R1), abs=1e-12)
    assert math.hypot(p2.x - p1.x, p2.y - p1.y) > RA1 + RA2 + M - 1e-9   # tip circles clear
    # the old layout put p2 at x = 0, and 30 mm (the rack's own "pitch radius") above the bar


def test_second_pinion_turns_as_the_analysis_says():
    import gearlang
    assert float(gearlang.analyze(SPEC.replace("TEETH", "30")).train("t").ratios[0].g) == pytest.approx(Z1 / Z2)
    layout = _layout()
    theta = 0.3
    rest, moved = layout.pose(0.0), layout.pose(theta)
    assert moved["p2"][2] - rest["p2"][2] == pytest.approx(+(R1 / R2) * theta, rel=1e-12)
    assert moved["bar"][0] - rest["bar"][0] == pytest.approx(R1 * theta, rel=1e-12)   # v = w1 r1
    assert moved["bar"][0] - rest["bar"][0] == pytest.approx(R2 * (moved["p2"][2] - rest["p2"][2]))


def test_second_pinion_in_phase_with_the_rack():
    """p1's phase 0 puts a tooth of p1 on its ray at -pi/2 (z = 16: 4 pitches), so the bar's
    tooth centres sit half a pitch off p1's foot: x = -p/2 + k p. p2's space must face a
    bar tooth on its ray straight down: a tooth of p2 half a pitch of p2 from that ray."""
    from gearlang.cad.layout.phases import rack_phase
    layout = _layout()
    p2, bar = layout.bodies["p2"], layout.bodies["bar"]
    x0, count, _ = rack_phase(layout.specs["bar"], layout, "bar")
    assert (x0 + PITCH / 2) / PITCH == pytest.approx(round((x0 + PITCH / 2) / PITCH), abs=1e-9)
    foot = p2.x - bar.x                                   # 42 mm along the bar
    nearest = x0 + round((foot - x0) / PITCH) * PITCH     # the bar tooth nearest p2's ray
    # p2 rolls on the bar: its tooth centre `arc` clockwise of the ray meets the pitch line
    # at x = foot - arc, which must lie half a pitch from the bar tooth `nearest`
    arc = ((-math.pi / 2 - p2.phase["p2"]) % (2 * math.pi / Z2)) * R2   # from p2's tooth to the ray
    assert (foot - nearest - arc) % PITCH == pytest.approx(PITCH / 2, abs=1e-9)
    # the bar (teeth x0 + k p, k = -15 .. 14) reaches past p2's tip circle: p2's contact on it
    assert count == 30
    assert x0 + (count - 1 - count // 2) * PITCH + PITCH / 2 >= foot + RA2


def test_cad_check_passes_both_meshes(tmp_path):
    """`cad --check` on the reproduction: OCCT's mesh distances at three input angles for
    both meshes, and no body interference (the old layout: cad-body-interference)."""
    pytest.importorskip("build123d")
    from gearlang.cli import main
    spec = tmp_path / "t.gear"
    spec.write_text(SPEC.replace("TEETH", "30"))
    assert main(["cad", str(spec), "--check"]) == 0
