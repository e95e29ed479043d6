"""Bevel differentials in the CAD assembly (gearlang.cad.layout.bevel): the stdlib
`bevel_differential` builds with its pinions on radial axes round the case, spinning so
that the pitch cones roll (checked on the posed solids' own transformations, by finite
differences, not by the layout's formula), phased into both side gears, and meshing
without interference; a single 90 deg pair keeps its place.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest

pytest.importorskip("build123d")

from OCP.gp import gp_Dir, gp_Pnt  # noqa: E402

from gearlang.cad.solids.assembly import SolidCache, build_parts  # noqa: E402
from gearlang.cad.checks.meshes import check_pair  # noqa: E402
from gearlang.cad.layout.build import prepare  # noqa: E402
from gearlang.cad.layout.build import build_layout  # noqa: E402
from gearlang.cad.layout.phases import assembly_condition  # noqa: E402
from gearlang.cad.layout.mapping import cad_diagnostics  # noqa: E402
from gearlang.cad.checks.refusals import layout_diagnostics  # noqa: E402
from gearlang.cad.checks.verify import check_solid  # noqa: E402
from gearlang.frontend import compile_text  # noqa: E402

pytestmark = pytest.mark.cad
ROOT = Path(__file__).resolve().parent.parent

DIFFERENTIAL = """import std.tooth_systems.iso53
import std.differential.bevel_differential
train t {{
  tooth_system iso53
  module 2mm
  ground frame
  set diff = bevel_differential(side = {side}, pinion = {pinion}, pinions = {n})
  {analyze}
}}
"""


def _model(side: int = 16, pinion: int = 10, n: int = 2, analyze: str = ""):
    text = DIFFERENTIAL.format(side=side, pinion=pinion, n=n, analyze=analyze)
    compilation = compile_text(text, str(ROOT / "examples" / "case.gear"))
    assert not compilation.diagnostics.has_errors, [d.code for d in compilation.diagnostics]
    return compilation.model


def _layout(**kwargs):
    model = _model(**kwargs)
    train = model.trains[0]
    assert not [d.code for d in cad_diagnostics(train) if d.severity.value == "error"]
    return prepare(model, train)


@pytest.fixture(scope="module")
def held_right():
    """The case driven, the right side gear held (a wheel on ice, the other on the road)."""
    layout = _layout(analyze="analyze { input diff.carrier held diff.right }")
    assert not [d.code for d in layout_diagnostics(layout) if d.severity.value == "error"]
    return layout


def _apply(trsf, point):
    p = gp_Pnt(*point).Transformed(trsf)
    return (p.X(), p.Y(), p.Z())


def _axis(trsf):
    d = gp_Dir(0, 0, 1).Transformed(trsf)
    return (d.X(), d.Y(), d.Z())


def _transforms(layout, angle, cache):
    return {p.name: p.shape.Location().Transformation() for p in build_parts(layout, angle, cache)}


def test_orientations_by_hand(held_right):
    """Side gears on the axle facing each other, pinion axes radial at 0 and 180 deg, all
    cones through one apex: tan(delta_side) = 16/10 at 90 deg, so the apex is
    r / tan(delta) = 16 / 1.6 = 10 mm above the left heel and the pinion heel 16 mm out."""
    t = _transforms(held_right, 0.0, SolidCache())
    assert _axis(t["diff.left"]) == pytest.approx((0, 0, 1), abs=1e-12)
    assert _axis(t["diff.right"]) == pytest.approx((0, 0, -1), abs=1e-12)
    assert _axis(t["diff.pinion[1]"]) == pytest.approx((-1, 0, 0), abs=1e-12)   # heel out at +x
    assert _axis(t["diff.pinion[2]"]) == pytest.approx((1, 0, 0), abs=1e-12)
    for name, height in (("diff.left", 10.0), ("diff.right", 10.0), ("diff.pinion[1]", 16.0)):
        assert _apply(t[name], (0, 0, height)) == pytest.approx((0, 0, 10.0), abs=1e-9)
    assert _apply(t["diff.pinion[1]"], (0, 0, 0)) == pytest.approx((16.0, 0, 10.0), abs=1e-9)


def _slip(layout, angle: float, a: str, b: str, delta_a: float, eps: float = 1e-6):
    """Relative velocity of the two bodies' material points at two points of their common
    pitch line (heel and a point towards the toe), over the speed there: by finite
    differences of the posed solids' transformations at `angle` and `angle + eps`."""
    cache = SolidCache()
    now, later = _transforms(layout, angle, cache), _transforms(layout, angle + eps, cache)
    apex = (0.0, 0.0, 10.0)
    cone_a = [-c for c in _axis(now[a])]          # from the apex towards a's heel
    cone_b = [-c for c in _axis(now[b])]
    along = sum(x * y for x, y in zip(cone_a, cone_b))
    w = [y - along * x for x, y in zip(cone_a, cone_b)]
    norm = math.sqrt(sum(c * c for c in w))
    element = [math.cos(delta_a) * x + math.sin(delta_a) * y / norm for x, y in zip(cone_a, w)]
    cone = math.hypot(16.0, 10.0)
    worst, speed = 0.0, 0.0
    for distance in (cone, 0.7 * cone):
        point = tuple(o + distance * e for o, e in zip(apex, element))
        moved = []
        for body in (a, b):
            local = _apply(now[body].Inverted(), point)
            moved.append(_apply(later[body], local))
        worst = max(worst, math.dist(*moved) / eps)
        speed = max(speed, math.dist(moved[0], point) / eps)
    return worst, speed


def test_pinions_roll_on_both_side_gears(held_right):
    """Pure rolling at the pitch cones for every pinion and both side gears, with the case
    turning (so the pinion axes move); the pitch points move at several mm/rad, the slip is
    only the finite difference's O(eps)."""
    d_side = math.atan2(16, 10)       # tan(delta) = z_side / z_pinion at 90 deg, by hand
    d_pinion = math.pi / 2 - d_side
    for angle in (0.0, 0.3):
        for k in (1, 2):
            slip, speed = _slip(held_right, angle, "diff.left", f"diff.pinion[{k}]", d_side)
            assert speed > 5.0 and slip < 1e-4 * speed, (angle, k, slip, speed)
            slip, speed = _slip(held_right, angle, f"diff.pinion[{k}]", "diff.right", d_pinion)
            assert slip < 1e-4 * max(speed, 1.0), (angle, k, slip, speed)


def test_a_wrong_spin_slips(held_right):
    """Negative control: the pinion spinning the other way slides at the pitch point."""
    layout = copy.deepcopy(held_right)
    layout.bodies["diff.pinion[1]"].ratio *= -1
    slip, speed = _slip(layout, 0.2, "diff.left", "diff.pinion[1]", math.atan2(16, 10))
    assert slip > 0.5 * speed


def test_willis_by_hand(held_right):
    """Right held, case at 1: w_left = 2 (w_l + w_r = 2 w_c), the pinion spins
    -(w_l - w_c) z_s / z_p = -1.6 relative to the case; checked on the solids' turn."""
    cache = SolidCache()
    eps = 1e-6
    now, later = _transforms(held_right, 0.1, cache), _transforms(held_right, 0.1 + eps, cache)
    x = (1.0, 0.0, 5.0)
    for name, w in (("diff.left", 2.0), ("diff.right", 0.0), ("diff.carrier", 1.0)):
        moved = _apply(later[name], _apply(now[name].Inverted(), x))
        # a point at radius 1 mm from the axle moves w mm per radian, tangentially
        assert (moved[1] - x[1]) / eps == pytest.approx(w, abs=1e-5), name


def test_three_pinions_are_spaced_and_phased():
    """3 pinions on 18-tooth side gears: 2 * 18 / 3 = 12 whole, so every pinion sits in the
    spaces of both side gears (phase error 0); axes at 0, 120, 240 deg."""
    layout = _layout(side=18, pinion=12, n=3)
    assert not [d.code for d in layout_diagnostics(layout) if d.severity.value == "error"]
    t = _transforms(layout, 0.0, SolidCache())
    for k in range(3):
        a = 2 * math.pi * k / 3
        assert _axis(t[f"diff.pinion[{k + 1}]"]) == pytest.approx((-math.cos(a), -math.sin(a), 0), abs=1e-12)
    errors = dict(assembly_condition(layout))
    assert len(errors) == 6 and max(map(abs, errors.values())) < 1e-9


def test_unspaced_pinions_show_their_phase_error():
    """3 pinions on 16-tooth side gears: 32 / 3 is not whole, so pinion k misses the second
    side gear by the fractional part of 32 k / 3 pitches (1/3 for k = 1, 2), by hand."""
    model = _model(side=16, pinion=10, n=3)
    layout = build_layout(model.trains[0])          # no analysis: it refuses the spacing
    errors = dict(assembly_condition(layout))
    right = [abs(errors[f"diff.pinion[{k}] -- diff.right"]) for k in (1, 2, 3)]
    assert right == pytest.approx([0.0, 1 / 3, 1 / 3], abs=1e-9)


def test_differential_builds_and_meshes_clean(held_right):
    """Every solid valid; the pinion phased only by the spacing condition meshes a side gear
    without interference, touching; a pinion turned half a pitch (negative control)
    interferes. (The case's clearance and the second side gear at another angle:
    benchmarks/sweeps/test_cad_sweeps.py; `gearlang cad --check` runs every pinion at three.)"""
    parts = {p.name: p for p in build_parts(held_right, 0.0)}
    assert sorted(parts) == ["diff.carrier", "diff.left", "diff.pinion[1]", "diff.pinion[2]", "diff.right"]
    for part in parts.values():
        assert check_solid(part.shape).ok, part.name
    pairs = {(p.a, p.b): p for p in held_right.pairs}
    pair = pairs[("diff.pinion", "diff.right")]
    report = check_pair(held_right, pair, "diff.pinion[2]", "diff.right", 0.2)
    assert report.ok, report
    wrong = copy.deepcopy(held_right)
    wrong.bodies["diff.pinion[2]"].phase["diff.pinion"] += math.pi / 10   # half of 36 deg
    report = check_pair(wrong, pair, "diff.pinion[2]", "diff.right", 0.2)
    assert report.figures.relative_overlap > 1e-3


def test_refusals_left():
    """Unequal side gears would need two pitch cones on one pinion: refused, located."""
    text = """train t {
        module 2mm
        face_width 5mm
        ground frame
        carrier case
        gear left (teeth = 16)
        gear right (teeth = 20)
        gear pinion (teeth = 10) x 2
        revolute case, left, right -> frame
        revolute pinion -> case
        mesh left -- pinion (kind = bevel, shaft_angle = 90deg)
        mesh pinion -- right (kind = bevel, shaft_angle = 90deg)
    }"""
    compilation = compile_text(text, "t.gear")
    found = [d for d in cad_diagnostics(compilation.model.trains[0]) if d.code == "cad-unsupported-mesh"]
    assert found and found[0].span.line == 12 and "two pitch cones" in found[0].message


def test_crowded_pinions_are_refused():
    """4 pinions of 16 teeth on 16-tooth side gears: pitch cones of 45 deg, tip cones of
    45 + atan(2 / 22.6) = 50.1 deg, so neighbours 90 deg apart overlap by 10.1 deg (by hand)."""
    layout = _layout(side=16, pinion=16, n=4)
    found = [d for d in layout_diagnostics(layout) if d.code == "planet-clearance"]
    assert found and "10.1 deg" in found[0].message
    assert not [d for d in layout_diagnostics(_layout(n=4)) if d.code == "planet-clearance"]


def test_the_flat_heel_s_radius_is_told_beside_the_back_cone_tip() -> None:
    """17 and 31 teeth, module 3, shafts at 70 deg, by hand: tan(delta_1) = sin 70 /
    (31/17 + cos 70); the tip on the back cone r_a = r + m cos(delta) (the report's), at a
    height m sin(delta) above the heel's pitch circle; projected from the apex H = r/tan(delta)
    onto the flat heel it lands at r_a H / (H - m sin(delta)): 28.84 mm against 28.25 mm."""
    from gearlang.frontend import compile_text
    model = compile_text("""train bv {
    module 3mm
    face_width 12mm
    ground frame
    gear a (teeth = 17)
    gear b (teeth = 31)
    revolute a, b -> frame
    mesh a -- b (kind = bevel, shaft_angle = 70deg)
}
""").model
    notes = [n for n in prepare(model, model.trains[0]).notes if n.startswith("bevel `a`")]
    delta = math.atan2(math.sin(math.radians(70)), 31 / 17 + math.cos(math.radians(70)))
    r, m = 25.5, 3.0
    back = r + m * math.cos(delta)
    apex = r / math.tan(delta)
    flat = back * apex / (apex - m * math.sin(delta))
    assert round(back, 4) == 28.2521 and round(flat, 2) == 28.84
    assert notes == [f"bevel `a`: its heel is cut flat, so the blank's largest radius is {flat:.4g} mm; "
                     f"the report's r_a = {back:.6g} mm is the tip on the back cone"]
