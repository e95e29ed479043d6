"""The flat outlines of a noncircular pair run counter-clockwise, both of them
(gearlang/cad/export/sections.py `_noncircular_cubics`: gear a's pitch curve runs clockwise in
its own frame, so its pieces are reversed; b's are not). The other flat-outline tests sample
the loops for distance and even-odd insideness only, which do not see the direction; cutting
software reads a closed outline's sense (kerf side, inside/outside), and the docstrings
promise counter-clockwise. Oracle: the shoelace area of the sampled loop, positive for a
counter-clockwise loop, and about the area of the pitch curve (r(v) from g = 1 + 3/10 cos v,
integrated here) since the teeth add and remove about as much as each other."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("ezdxf")

from test_cad_flat_outlines import _pitch_curve, _samples, _section, elliptic, rack_layout  # noqa: E402,F401


def _shoelace(points: np.ndarray) -> float:
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


@pytest.mark.xdist_group("test_cad_noncircular")
@pytest.mark.parametrize("role", ["a", "b"])
def test_each_noncircular_outline_runs_counter_clockwise(elliptic, role: str) -> None:
    curve, _, _ = _pitch_curve(role, 20_000)
    pitch_area = abs(_shoelace(curve))
    for angle in (0.0, 1.3):
        area = _shoelace(_samples(_section(elliptic, role, angle).loops[0], 16))
        assert area > 0
        assert area == pytest.approx(pitch_area, rel=0.05)


def test_the_rack_outline_runs_one_way_round_without_repeated_corners(rack_layout) -> None:
    (loop,) = _section(rack_layout, "bar", 0.0).loops
    corners = np.array([piece.start for piece in loop.pieces])
    assert abs(_shoelace(corners)) > 0
    assert np.min(np.linalg.norm(np.diff(np.vstack([corners, corners[:1]]), axis=0), axis=1)) > 1e-9
