"""The worm example's meshes through `--check` at three input angles across one axial
pitch of the worm, for both trains (tests/test_worm_cad.py checks a small pair at two):
no overlap and the flanks touching (the example's meshes have no backlash), and the
solids valid. A minute or more a pose on a loaded machine.

    python -m pytest benchmarks/sweeps/test_worm_sweep.py -q
"""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("OCP")

from gearlang.cad.checks.meshes import check_meshes  # noqa: E402
from gearlang.cad.checks.verify import check_solid  # noqa: E402
from gearlang.cad.layout.build import prepare  # noqa: E402
from gearlang.cad.solids.assembly import build_parts  # noqa: E402
from gearlang.frontend import compile_file  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "worm_reducer.gear"


@pytest.mark.parametrize("name", ["reducer", "hoist"])
def test_worm_example_meshes_at_three_poses(name: str) -> None:
    model = compile_file(EXAMPLE).model
    layout = prepare(model, model.train(name))
    for part in build_parts(layout, 0.3):
        assert check_solid(part.shape).ok, part.name
    reports = check_meshes(layout, 3)
    assert len(reports) == 3
    for report in reports:
        assert report.ok, (report.angle, report.figures)
