"""A rack's tooth phase against a pinion that is NOT the train's first gear
(gearlang/cad/layout/phases.py `rack_phase`; the flat outline of
gearlang/cad/export/sections.py). In tests/test_cad_flat_outlines.py the pinion is the first
gear, its phase 0, so a rack phased as if the mate's phase were always 0 passes there.

Here `drive` (13 teeth) is first, at phase 0, and the pinion (16 teeth) sits on the line of
centres gamma = 0 at 30 mm: a tooth of one in a space of the other (u_a + u_b = 1/2) puts the
pinion's tooth 0 at gamma + pi - (1/2 - 0) 2 pi / 16 = 7.5 pitches: its teeth are half a pitch
off those of a pinion at phase 0. On the rack's contact line (the pinion's -y direction,
3 pi/2 = 12 pitches, whole) a pinion at phase 0 has a tooth; this one a space. The rack must
follow: its outline touches the pinion's mid-plane outline near the pitch point within 1 um,
overlapping by no more, at three input angles; moved 0.02 mm it overlaps (the check can fail).
No build123d: the flat export alone."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("ezdxf")

from gearlang.cad.layout.build import prepare  # noqa: E402
from gearlang.frontend import compile_text  # noqa: E402
from test_cad_flat_outlines import MICRON, _samples, _section, _signed_gap  # noqa: E402

SRC = """
train chain {
    module 2mm
    face_width 12mm
    ground frame
    gear drive (teeth = 13)
    gear pinion (teeth = 16)
    rack bar (teeth = 10)
    revolute drive, pinion -> frame
    prismatic bar -> frame
    mesh drive -- pinion
    mesh pinion -- bar
    analyze { input drive output bar }
}
"""


@pytest.fixture(scope="module")
def chain():
    model = compile_text(SRC, "t.gear").model
    return prepare(model, model.trains[0])


def test_the_pinion_is_half_a_pitch_off_phase_zero(chain) -> None:
    phase = chain.bodies["pinion"].phase["pinion"]
    pitches = phase * 16 / (2 * math.pi)
    assert pitches % 1.0 == pytest.approx(0.5, abs=1e-9)


def test_the_rack_meets_a_pinion_that_is_not_first_tooth_in_space(chain) -> None:
    r = 16 * 2.0 / 2
    x_p, y_p, _ = chain.pose(0.0)["pinion"]
    contact = np.array([x_p, y_p - r])
    for theta in (0.0, 0.15, -0.3):
        rack = np.array([p.start for p in _section(chain, "bar", theta).loops[0].pieces])
        pinion = _samples(_section(chain, "pinion", theta).loops[0], 24)
        gap = _signed_gap(pinion, rack, contact)
        assert -MICRON < gap < MICRON, (theta, gap)
    rack = np.array([p.start for p in _section(chain, "bar", 0.15).loops[0].pieces]) + [0.02, 0.0]
    pinion = _samples(_section(chain, "pinion", 0.15).loops[0], 24)
    assert _signed_gap(pinion, rack, contact) < -5 * MICRON


def test_a_rack_of_fewer_than_three_teeth_is_drawn_with_three() -> None:
    """rack_phase's floor: a meshed rack of 1 tooth (its `teeth` only count its length) is
    built with 3, so its flat outline has 3 tips: 4 corners a tooth plus the bar's 4 = 16 lines
    (tests/test_cad_flat_outlines.py counts 4 z + 4 for z = 10)."""
    model = compile_text(SRC.replace("rack bar (teeth = 10)", "rack bar (teeth = 1)"), "t.gear").model
    layout = prepare(model, model.trains[0])
    (loop,) = _section(layout, "bar", 0.0).loops
    assert len(loop.pieces) == 4 * 3 + 4
