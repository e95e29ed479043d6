"""CAD assembly: placement, phasing, interference and clearance, pose, diagnostics and
export (the generated script: tests/test_cad_codegen.py)."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("build123d")

from gearlang.cad.checks.meshes import check_pair, expected_distance  # noqa: E402
from gearlang.cad.layout.placement import mesh_instances  # noqa: E402
from gearlang.cad.arguments import parse_angle  # noqa: E402
from gearlang.cad.layout.build import prepare  # noqa: E402
from gearlang.cad.layout.phases import assembly_condition  # noqa: E402
from gearlang.cad.layout.mapping import cad_diagnostics  # noqa: E402
from gearlang.frontend import compile_text, load  # noqa: E402

pytestmark = pytest.mark.cad
ROOT = Path(__file__).resolve().parent.parent
PLANETARY = ROOT / "examples" / "seed" / "planetary.gear"
REDUCER = ROOT / "examples" / "reducer.gear"

SPUR_PAIR = """
train pair {
    module 1mm
    face_width 6mm
    ground frame
    gear pinion (teeth = 14, profile_shift = 0.3)
    gear wheel  (teeth = 33, profile_shift = 0.1)
    revolute pinion -> frame
    revolute wheel -> frame
    mesh pinion -- wheel
    analyze { input pinion output wheel }
}
"""


def _layout(source):
    model = load(source) if isinstance(source, Path) else load(source)
    return prepare(model, model.train())


@pytest.fixture(scope="module")
def planetary():
    return _layout(PLANETARY)


def test_planets_on_their_spacing_angles_at_the_centre_distance(planetary):
    """Three planets at 2 pi k / 3, at a = m (N_s + N_p) / 2 = 2 (30 + 21) / 2 = 51 mm."""
    planets = sorted((p for p in planetary.bodies.values() if p.body == "planet"), key=lambda p: p.name)
    assert len(planets) == 3
    for k, p in enumerate(planets):
        assert math.hypot(p.x, p.y) == pytest.approx(51.0, abs=1e-9)
        assert math.atan2(p.y, p.x) % (2 * math.pi) == pytest.approx(2 * math.pi * k / 3, abs=1e-9)
    # Eq. 1.28: (30 + 72)/3 = 34 is an integer, so every copy fits the ring
    assert all(abs(err) < 1e-9 for _, err in assembly_condition(planetary))


def test_pose_turns_bodies_by_their_ratios(planetary):
    """Ring held, sun in: the arm turns at N_s / (N_s + N_r) = 30/102 of the sun (by hand)."""
    theta = math.radians(15)
    pose = planetary.pose(theta)
    assert pose["sun"][2] == pytest.approx(theta)
    assert pose["arm"][2] == pytest.approx(theta * 30 / 102)
    assert pose["annulus"][2] == pytest.approx(0.0)
    # planet axes ride round with the arm
    x, y, _ = pose["planet[1]"]
    assert math.atan2(y, x) == pytest.approx(theta * 30 / 102)
    assert parse_angle("15deg") == pytest.approx(theta)
    assert parse_angle("0.2rad") == pytest.approx(0.2)
    assert parse_angle("fifteen") is None


def planetary_meshes_touch(layout, steps: range) -> None:
    """Zero backlash: overlap below 1e-6 of the smaller solid and the flanks touching, at
    input angles k/3 of one sun pitch (k in `steps`), for sun--planet and planet--ring."""
    pitch = 2 * math.pi / 30
    for pair in layout.pairs:
        ia, ib = mesh_instances(layout, pair)[0]
        for k in steps:
            report = check_pair(layout, pair, ia, ib, pitch * k / 3)
            assert report.figures.relative_overlap < 1e-6
            assert report.figures.min_distance < 1e-3
            assert report.ok


@pytest.mark.slow
def test_planetary_meshes_touch_without_interference(planetary):
    """At one input angle a third of a sun pitch in (off the rest pose); all three angles:
    benchmarks/sweeps/test_cad_sweeps.py."""
    planetary_meshes_touch(planetary, range(1, 2))


def test_a_mis_phased_planet_is_caught(planetary):
    """Negative control: turn planet[1] by a tenth of a pitch and the check must fail."""
    pair = next(p for p in planetary.pairs if "sun" in (p.a, p.b))
    planet = planetary.bodies["planet[1]"]
    saved = planet.phase["planet"]
    planet.phase["planet"] = saved + 0.1 * 2 * math.pi / 21
    try:
        report = check_pair(planetary, pair, "sun", "planet[1]", 0.0)
    finally:
        planet.phase["planet"] = saved
    assert report.figures.relative_overlap > 1e-4
    assert not report.ok


def test_profile_shifted_pair_at_the_operating_centre_distance():
    """x1 + x2 = 0.4 moves the centre distance out (inv(alpha_w) = inv(alpha) + 2 tan(alpha)
    (x1 + x2)/(z1 + z2), solved here by bisection) and the teeth still touch."""
    layout = _layout(SPUR_PAIR)
    inv = lambda a: math.tan(a) - a  # noqa: E731
    alpha = math.radians(20)
    target = inv(alpha) + 2 * math.tan(alpha) * 0.4 / 47
    lo, hi = 0.1, 0.9
    for _ in range(100):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if inv(mid) < target else (lo, mid)
    a_w = 47 * 1.0 / 2 * math.cos(alpha) / math.cos(lo)
    pair = layout.pairs[0]
    assert pair.center_distance == pytest.approx(a_w, abs=1e-9)
    for k in range(3):
        report = check_pair(layout, pair, "pinion", "wheel", 2 * math.pi / 14 * k / 3)
        assert report.ok, report


def test_backlash_gives_half_the_normal_backlash_each_side():
    """`backlash 0.1mm` (circumferential on the pitch circle), centred: each flank pair is
    0.1 cos(20 deg) / 2 = 0.046985 mm apart (hand figure), to 1 um."""
    layout = _layout(REDUCER)
    pair = layout.pairs[0]
    assert expected_distance(layout, pair) == pytest.approx(0.1 * math.cos(math.radians(20)) / 2, abs=1e-12)
    ia, ib = mesh_instances(layout, pair)[0]
    report = check_pair(layout, pair, ia, ib, 0.0)
    assert report.figures.relative_overlap == 0.0
    assert report.figures.min_distance == pytest.approx(0.046985, abs=1e-3)
    assert abs(report.figures.min_distance - 0.1 * math.cos(math.radians(20)) / 2) < 1e-6


def test_reducer_axes_follow_the_joints():
    layout = _layout(REDUCER)
    where = {name: (round(p.x, 9), round(p.y, 9)) for name, p in layout.bodies.items()}
    assert where == {"input": (0.0, 0.0), "intermediate": (48.0, 0.0), "output": (108.0, 0.0)}


@pytest.mark.slow
def test_helical_pair_on_a_slab_touches_without_interference():
    source = """
    train h {
        module 1mm
        face_width 8mm
        helix 20deg
        ground frame
        gear a (teeth = 13, hand = right)
        gear b (teeth = 19, hand = left)
        revolute a -> frame
        revolute b -> frame
        mesh a -- b
        analyze { input a output b }
    }
    """
    layout = _layout(source)
    report = check_pair(layout, layout.pairs[0], "a", "b", 0.1)
    assert report.figures.relative_overlap < 1e-6
    assert report.figures.min_distance < 1e-3


# ------------------------------------------------------------------ diagnostics

BAD = {
    "cad-no-module": """train t { ground f
        gear a (teeth = 20)
        gear b (teeth = 30)
        revolute a, b -> f at 25mm
        mesh a -- b }""",
    "cad-symbolic-teeth": """param N "teeth"
        train t { module 1mm ground f
        gear a (teeth = N)
        gear b (teeth = 30)
        revolute a -> f
        revolute b -> f
        mesh a -- b }""",
    "cad-unsupported-mesh": """train t { module 1mm ground f
        gear a (teeth = 20)
        gear b (teeth = 30)
        revolute a -> f
        revolute b -> f
        mesh a -- b (kind = crossed, shaft_angle = 90deg) }""",
}


@pytest.mark.parametrize("code", sorted(BAD))
def test_user_errors_are_diagnostics_with_spans(code):
    compilation = compile_text(BAD[code], "bad.gear")
    assert compilation.model is not None, [d.message for d in compilation.diagnostics]
    found = [d for d in cad_diagnostics(compilation.model.train()) if d.code == code]
    assert found, [d.code for d in cad_diagnostics(compilation.model.train())]
    assert found[0].span is not None and found[0].span.line >= 1


def test_cli_reports_cad_errors_without_traceback(tmp_path):
    path = tmp_path / "bad.gear"
    path.write_text(BAD["cad-symbolic-teeth"])
    result = subprocess.run([sys.executable, "-m", "gearlang.cli", "cad", str(path), "-o",
                             str(tmp_path / "out.step")], capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 1
    assert "cad-symbolic-teeth" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "out.step").exists()


# ------------------------------------------------------------------ export

def test_step_is_a_named_coloured_assembly(tmp_path, capsys):
    """`gearlang cad -o x.step`, run in this process (what the file holds is this test's
    point; the real process's exit codes are test_cli_reports_cad_errors_without_traceback's)."""
    from gearlang.cli import main

    out = tmp_path / "planetary.step"
    assert main(["cad", str(PLANETARY), "-o", str(out), "--at", "10deg"]) == 0, capsys.readouterr().err
    text = out.read_text(errors="replace")
    for name in ("sun", "planet[1]", "planet[3]", "annulus", "arm"):
        assert f"'{name}'" in text
    assert "COLOUR_RGB" in text


def test_no_build123d_outside_the_cad_room():
    code = ("import sys, gearlang, gearlang.frontend, gearlang.analysis.api, gearlang.cad, "
            "gearlang.cli; assert 'build123d' not in sys.modules and 'OCP' not in sys.modules")
    assert subprocess.run([sys.executable, "-c", code], cwd=ROOT).returncode == 0
    for path in (ROOT / "gearlang").rglob("*.py"):
        if "cad" in path.relative_to(ROOT / "gearlang").parts:
            continue
        assert not re.search(r"^\s*(from|import) (build123d|OCP)", path.read_text(), re.M), path


RACK_PAIR = """
train rp {
    module 2mm
    face_width 10mm
    ground frame
    gear pinion (teeth = 18)
    rack bar (teeth = 12)
    revolute pinion -> frame
    prismatic bar -> frame
    mesh pinion -- bar
    analyze { input pinion output bar }
}
"""


def test_rack_pair_rolls_without_interference():
    """The rack's pitch line is tangent to the pinion's pitch circle (r = 18 mm) and it
    moves r per radian of the pinion (by hand: v = w r)."""
    layout = _layout(RACK_PAIR)
    bar = layout.bodies["bar"]
    assert (bar.x, bar.y) == pytest.approx((0.0, -18.0))
    assert bar.ratio == pytest.approx(0.018)        # m per rad
    for k in range(3):
        report = check_pair(layout, layout.pairs[0], "pinion", "bar", 2 * math.pi / 18 * k / 3)
        assert report.ok, report


def test_build_api_returns_a_labelled_compound():
    import gearlang.cad
    assembly = gearlang.cad.build(RACK_PAIR, show=False)
    assert sorted(child.label for child in assembly.children) == ["bar", "pinion"]
    assert all(child.is_valid for child in assembly.children)


BEVEL_PAIR = """
train t {
    module 2mm
    face_width 8mm
    ground frame
    gear a (teeth = 20)
    gear b (teeth = 30)
    revolute a -> frame
    revolute b -> frame
    mesh a -- b (kind = bevel, shaft_angle = 90deg)
    analyze { input a output b }
}
"""


@pytest.mark.slow
def test_straight_bevel_pair_meshes():
    """Tredgold bevels at 90 deg: pitch cones tan(delta_a) = 20/30 (by hand), apexes met,
    teeth touching without interference (one pose; `gearlang cad --check` runs three)."""
    from gearlang.cad.checks.verify import check_solid
    from gearlang.cad.solids.assembly import build_parts
    layout = _layout(BEVEL_PAIR)
    assert layout.cones["a"] == pytest.approx(math.atan(20 / 30))
    assert layout.cones["a"] + layout.cones["b"] == pytest.approx(math.pi / 2)
    for part in build_parts(layout):
        assert check_solid(part.shape).ok
    report = check_pair(layout, layout.pairs[0], "a", "b", 0.1)
    assert report.figures.relative_overlap < 1e-6
    assert report.figures.min_distance < 1e-3


HELICAL_RACK_PAIR = RACK_PAIR.replace("gear pinion (teeth = 18)", "gear pinion (teeth = 18, helix = 30deg, hand = right)") \
                             .replace("rack bar (teeth = 12)", "rack bar (teeth = 12, helix = 30deg, hand = right)")


def test_helical_rack_slides_on_the_transverse_pitch_radius():
    """A helical pinion's pitch circle has r = m_n z/(2 cos beta) = 2 * 18/(2 cos 30deg) =
    20.785 mm (by hand): the rack's pitch line is tangent to it, and it moves r per radian,
    in the analysis' ratio and in the CAD room's own fallback solve alike."""
    from gearlang.cad.layout.speeds import willis_ratios

    r = 18.0 / math.cos(math.radians(30))            # mm
    layout = _layout(HELICAL_RACK_PAIR)
    bar = layout.bodies["bar"]
    assert (bar.x, bar.y) == pytest.approx((0.0, -r))
    assert bar.ratio == pytest.approx(r / 1000)      # m per rad
    x0 = layout.pose(0.0)["bar"][0]
    assert layout.pose(0.5)["bar"][0] - x0 == pytest.approx(0.5 * r)
    fallback = willis_ratios(load(HELICAL_RACK_PAIR).train())
    assert fallback["pinion"] == pytest.approx(1.0)
    assert fallback["bar"] == pytest.approx(r / 1000)
