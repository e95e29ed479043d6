"""The CAD clearance check sees a worm on its crossed axis (issue 15 item 5): its tip
cylinder (radius r_a1, length L, at its wheel's mid-face height), not an upright disc of
radius r_a1 on its face plane. Depths worked by hand."""

from __future__ import annotations

import functools
import math

import pytest

from gearlang.cad.checks.clearance import clearance_diagnostics, worm_depth
from gearlang.cad.layout.build import build_layout
from gearlang.cad.layout.worm import worm_axis
from gearlang.frontend import compile_text

TOWER = """
train tower {
    module 1mm
    ground frame
    worm w (starts = 1, diameter_factor = 8, hand = right, face_width = 30mm)
    body shaft2 { gear wheel (teeth = 14, face_width = 5mm); gear p (teeth = 10, face_width = 5mm) }
    gear g (teeth = 30, face_width = 5mm)
    revolute w, shaft2, g -> frame
    mesh w -- wheel
    mesh p -- g
    analyze { input w  output g }
}
"""
"""A worm (r_a1 = 5 mm, L = 30 mm) and a gear g (r_a = 16 mm) it does not mesh with."""


@pytest.mark.parametrize("centre, z0, z1, depth", [
    ((0.0, 14.0), 8.0, 12.0, 1.0),      # beyond the end: 5 - (14 - 10)
    ((0.0, 14.0), 13.0, 20.0, 1.0),     # above the axis: the section narrows, not shortens
    ((7.0, 0.0), 8.0, 12.0, 3.0),       # beside it: 5 - (7 - 5)
    ((7.0, 0.0), 13.0, 20.0, 2.0),      # beside it, 3 mm up: half width sqrt(25 - 9) = 4
    ((8.0, 13.0), 8.0, 12.0, 5 - math.hypot(3, 3)),   # off a corner
])
def test_worm_depth_by_hand(centre, z0, z1, depth) -> None:
    """A worm of r = 5 mm, L = 20 mm on the y axis at z = 10; a disc of R = 5 mm."""
    got = worm_depth((0.0, 0.0, 10.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 5.0, 20.0, centre, z0, z1, 5.0)
    assert got == pytest.approx(depth, rel=1e-12)


def test_worm_depth_clear_above() -> None:
    assert worm_depth((0.0, 0.0, 10.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), 5.0, 20.0, (0.0, 0.0), 15.5, 20.0, 5.0) < 0


@functools.cache
def _tower():
    """The tower's train, compiled once (each test lays it out afresh and moves g)."""
    compilation = compile_text(TOWER, "tower.gear")
    assert not compilation.diagnostics.has_errors
    return compilation.model.train("tower")


def _layout_with_g_at(u: float, v: float, dz: float):
    """The tower laid out, g's axis moved to u along the worm's axis and v across it from
    the worm's middle, its mid face dz above the worm's axis."""
    layout = build_layout(_tower())
    origin, n, d, _ = worm_axis(layout, "w", "shaft2")
    g = layout.bodies["g"]
    g.x = origin[0] + u * d[0] + v * n[0]
    g.y = origin[1] + u * d[1] + v * n[1]
    g.z["g"] = origin[2] + dz - 2.5
    return layout


def test_a_gear_past_the_worms_end_is_reported() -> None:
    """30 mm along the axis: 16 - (30 - 15) = 1 mm deep (the disc model, r_a1 + r_a = 21
    mm < 30 mm, missed it)."""
    found = clearance_diagnostics(_layout_with_g_at(30.0, 0.0, 0.0))
    assert [d.code for d in found] == ["cad-body-interference"]
    assert "by 1 mm" in found[0].message and "worm's tip cylinder" in found[0].message


def test_a_gear_above_the_worm_is_clear() -> None:
    """18 mm beside the axis on the far side from the wheel: 16 - (18 - 5) = 3 mm deep at
    the worm's height, clear with its face 6 mm above the axis (> r_a1)."""
    found = clearance_diagnostics(_layout_with_g_at(0.0, -18.0, 0.0))
    assert [d.code for d in found] == ["cad-body-interference"] and "by 3 mm" in found[0].message
    assert clearance_diagnostics(_layout_with_g_at(0.0, -18.0, 8.5)) == []
