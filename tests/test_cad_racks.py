"""Racks around one pinion in the CAD layout: each rack takes a slot of its own (below,
above, then further face planes), slides the way the pinion drives it at the analysis'
speed, and racks whose `at` puts them on one side are refused (`cad-body-interference`).

Every oracle is worked out here by hand: the pinion's pitch radius r = m z / 2, the bar's
depth from the basic rack (h_a = m, h_f = 1.25 m, 3 m of bar below the root line), the
pitch-line speed w r of a point of the pinion at the top or bottom of its pitch circle, and
the bars' bounding boxes (OCCT's, in the one build123d test).
"""

from __future__ import annotations

import math

import pytest

from gearlang.frontend import load

M, Z, FACE = 2.0, 20, 10.0
R = M * Z / 2                      # the pinion's pitch radius, mm
HA, HF, BAR = M, 1.25 * M, 3 * M   # addendum, dedendum, bar below the root line (mm)


def _spec(racks: int, ats: dict[int, float] | None = None, pinion_at: bool = False) -> str:
    """A 20-tooth pinion meshing `racks` 30-tooth racks; `ats`: rack k's stated pitch-line y (mm)."""
    ats = ats or {}
    lines = ["train t {", "    module 2mm", "    face_width 10mm", "    ground frame",
             "    gear p (teeth = 20)"]
    lines += [f"    rack r{k} (teeth = 30)" for k in range(1, racks + 1)]
    lines.append("    revolute p -> frame" + (" at (0mm, 0mm)" if pinion_at else ""))
    for k in range(1, racks + 1):
        at = f" at (0mm, {ats[k]:g}mm)" if k in ats else ""
        lines.append(f"    prismatic r{k} -> frame{at}")
    lines += [f"    mesh p -- r{k}" for k in range(1, racks + 1)]
    lines += ["    analyze { input p  output r1 }", "}", ""]
    return "\n".join(lines)


def _layout(text: str):
    pytest.importorskip("numpy")
    from gearlang.cad.layout.build import prepare
    model = load(text)
    return prepare(model, model.train())


def _bar_band(y_pitch: float, above: bool) -> tuple[float, float]:
    """The y range a bar covers, its pitch line at `y_pitch`, teeth toward the pinion."""
    if above:   # teeth down: tips at y - h_a, bar's back at y + h_f + 3 m
        return y_pitch - HA, y_pitch + HF + BAR
    return y_pitch - HF - BAR, y_pitch + HA


def test_two_racks_without_at_take_opposite_sides():
    """The first rack's pitch line is tangent to the pitch circle below the pinion, the
    second's above it: y = -r and +r, r = 2 * 20 / 2 = 20 mm; their bars' bands
    [-28.5, -18] and [18, 28.5] mm do not meet. The old layout put both at y = -r."""
    layout = _layout(_spec(2))
    p, r1, r2 = (layout.bodies[n] for n in ("p", "r1", "r2"))
    assert (r1.x - p.x, r1.y - p.y) == pytest.approx((0.0, -R), rel=1e-12, abs=1e-12)
    assert (r2.x - p.x, r2.y - p.y) == pytest.approx((0.0, R), rel=1e-12, abs=1e-12)
    low, high = _bar_band(r1.y, above=False), _bar_band(r2.y, above=True)
    assert low[1] < high[0]
    assert r2.rack_turn == pytest.approx(math.pi)   # its teeth face down, toward the pinion


def test_two_racks_move_as_the_pinion_drives_them():
    """A positive turn w of the pinion moves its pitch circle's lowest point by +w r along x
    and its highest by -w r (w z x (0, -+r)); at 0.3 rad both racks have moved 6 mm, in
    opposite directions, and the analysis' speed of each is w r = w / 50 (m), unchanged."""
    layout = _layout(_spec(2))
    angle = 0.3
    rest, moved = layout.pose(0.0), layout.pose(angle)
    dx1 = moved["r1"][0] - rest["r1"][0]
    dx2 = moved["r2"][0] - rest["r2"][0]
    assert dx1 == pytest.approx(angle * R, rel=1e-12)
    assert dx2 == pytest.approx(-angle * R, rel=1e-12)
    assert moved["r2"][1] == pytest.approx(rest["r2"][1], rel=1e-12)
    import gearlang
    result = gearlang.analyze(_spec(2))
    for rack in ("r1", "r2"):
        assert float(result.ratio("p", rack).g) == pytest.approx(R / 1000, rel=1e-12)   # m per rad
        assert layout.bodies[rack].ratio == pytest.approx(R / 1000, rel=1e-12)


def test_a_third_rack_takes_a_face_plane_of_its_own():
    """Three racks: the third below the pinion again, 1.2 face widths (12 mm) up its axis,
    the pinion lengthened to 10 (1.2 * 2 - 0.2) = 22 mm so that it spans both planes."""
    layout = _layout(_spec(3))
    r1, r3 = layout.bodies["r1"], layout.bodies["r3"]
    assert r3.y == pytest.approx(r1.y, rel=1e-12)
    assert r3.z["r3"] - r1.z["r1"] == pytest.approx(1.2 * FACE, rel=1e-12)
    assert r3.z["r3"] >= r1.z["r1"] + FACE                       # the faces do not overlap
    assert layout.specs["p"].face_width == pytest.approx(FACE * 2.2, rel=1e-12)
    top = layout.bodies["p"].z["p"] + layout.specs["p"].face_width
    assert top >= (r3.z["r3"] + FACE) * (1 - 1e-12)                # it spans the third rack


def test_a_stated_rack_keeps_its_side_and_the_other_takes_the_free_one():
    """r1 stated above the pinion (y = +20 mm): its bar turned to face down, sliding along
    +X at the analysis' -w r (the pinion's top moves -x); r2 without `at` goes below."""
    layout = _layout(_spec(2, {1: R}, pinion_at=True))
    r1, r2 = layout.bodies["r1"], layout.bodies["r2"]
    assert (r1.y, r2.y) == pytest.approx((R, -R), rel=1e-12)
    assert r1.rack_turn == pytest.approx(math.pi)
    angle = 0.2
    assert layout.pose(angle)["r1"][0] - layout.pose(0.0)["r1"][0] == pytest.approx(-angle * R, rel=1e-12)
    assert layout.pose(angle)["r2"][0] - layout.pose(0.0)["r2"][0] == pytest.approx(angle * R, rel=1e-12)


def test_racks_stated_on_one_side_are_refused():
    """Both pitch lines at y = -20 mm: the bars coincide, overlapping by their whole depth
    h_a + h_f + 3 m = 2 + 2.5 + 6 = 10.5 mm; on either side they clear."""
    from gearlang.cad.checks.clearance import clearance_diagnostics
    found = clearance_diagnostics(_layout(_spec(2, {1: -R, 2: -R}, pinion_at=True)))
    assert [d.code for d in found] == ["cad-body-interference"]
    depth = float(found[0].message.split("by ")[1].split(" mm")[0])
    assert depth == pytest.approx(HA + HF + BAR, rel=1e-3)
    assert "prismatic r2 -> frame" in found[0].help
    assert clearance_diagnostics(_layout(_spec(2, {1: -R, 2: R}, pinion_at=True))) == []


def test_a_rack_through_another_gear_is_refused():
    """An idler i (r_a = 2 (20/2 + 1) = 22 mm) meshing the pinion on the rack's side: at
    (0, -40) its tips reach y = -18 mm, through the bar (y in [-28.5, -18], spanning x = 0)
    to its back: 22 - (40 - 28.5) = 10.5 mm; at (0, 40), on the other side, it is clear."""
    from gearlang.cad.checks.clearance import clearance_diagnostics
    base = _spec(1, {1: -R}, pinion_at=True).replace(
        "    gear p (teeth = 20)\n", "    gear p (teeth = 20)\n    gear i (teeth = 20)\n")
    for centre, depth in ((40.0, None), (-40.0, 22 - (40 - 28.5))):
        text = base.replace("    mesh p -- r1\n", f"    revolute i -> frame at (0mm, {centre:g}mm)\n"
                            "    mesh p -- r1\n    mesh p -- i\n")
        found = clearance_diagnostics(_layout(text))
        if depth is None:
            assert found == []
        else:
            assert [d.code for d in found] == ["cad-body-interference"]
            assert "`i` and `r1`" in found[0].message
            assert float(found[0].message.split("by ")[1].split(" mm")[0]) == pytest.approx(depth, rel=1e-3)


def test_two_racks_solids_do_not_overlap():
    """The built bars' bounding boxes (OCCT) are apart along y and match the hand bands."""
    pytest.importorskip("build123d")
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib
    from gearlang.cad.solids.assembly import build_parts
    layout = _layout(_spec(2))
    boxes = {}
    for part in build_parts(layout):
        box = Bnd_Box()
        BRepBndLib.Add_s(part.shape, box, False)
        boxes[part.name] = (box.CornerMin().Y(), box.CornerMax().Y())
    assert boxes["r1"] == pytest.approx(_bar_band(-R, above=False), rel=1e-6)
    assert boxes["r2"] == pytest.approx(_bar_band(R, above=True), rel=1e-6)
    assert boxes["r1"][1] < boxes["r2"][0]
