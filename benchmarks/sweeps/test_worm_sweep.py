"""The worm example's meshes through `--check` at three input angles across one axial
pitch of the worm, for both trains (tests/test_worm_cad.py checks a small pair at one):
no overlap and the flanks touching (the example's meshes have no backlash), and the
solids valid; the small pair through `gearlang cad --check` (three poses, its flanks
j_t cos(alpha_n) cos(gamma) / 2 apart), the example written to STEP and by `gearlang
codegen` (8 s: the command's layout checks; the script's solids are test_cad_sweeps').
Minutes a pose on a loaded machine (the throat's boolean on every helicoidal flank).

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


def test_a_misphased_wheel_fails_the_check() -> None:
    """Negative control: the small pair of tests/test_worm_cad.py with its wheel turned a
    quarter pitch off the phase of gearlang.cad.layout.worm: the teeth overlap the thread."""
    import math
    import sys
    sys.path.insert(0, str(EXAMPLE.parents[1] / "tests"))
    from test_worm_cad import SMALL
    from gearlang.cad.checks.meshes import PairReport
    from gearlang.cad.checks.worm import check_worm_pair
    from gearlang.frontend import compile_text
    model = compile_text(SMALL, "small.gear").model
    layout = prepare(model, model.train("small"))
    layout.bodies["wheel"].phase["wheel"] += 0.25 * 2 * math.pi / 14
    angle = 2 * math.pi / 3
    report = PairReport("w", "wheel", angle, *check_worm_pair(layout, layout.pairs[0], "w", "wheel", angle, {}))
    assert report.figures.overlap_volume > 0 and not report.ok


def test_the_small_pair_passes_cad_check_and_is_written(tmp_path: Path) -> None:
    """`gearlang cad --check` on the small pair of tests/test_worm_cad.py: three poses
    across a worm pitch, each with no overlap and the flanks 0.046622 mm apart (to 1 um)."""
    import sys
    sys.path.insert(0, str(EXAMPLE.parents[1] / "tests"))
    from test_worm_cad import SMALL
    from gearlang import cli
    source = tmp_path / "small.gear"
    source.write_text(SMALL, encoding="utf-8")
    out = tmp_path / "small.step"
    assert cli.main(["cad", str(source), "--check", "-o", str(out)]) == 0
    assert out.stat().st_size > 1000


def test_cad_writes_the_worm_example_to_step(tmp_path: Path) -> None:
    from gearlang import cli
    out = tmp_path / "reducer.step"
    assert cli.main(["cad", str(EXAMPLE), "--train", "reducer", "-o", str(out)]) == 0
    assert out.stat().st_size > 1000


def test_codegen_command_writes_the_worm_example(tmp_path: Path) -> None:
    """`gearlang codegen` on examples/worm_reducer.gear, as a user runs it: exit 0, a script
    with the worm drive's functions (tests/test_worm_cad.py checks its numbers)."""
    import os
    import subprocess
    import sys
    root = EXAMPLE.parents[1]
    out = tmp_path / "worm.py"
    env = dict(os.environ, PYTHONPATH=str(root))
    done = subprocess.run([sys.executable, "-m", "gearlang", "codegen", "examples/worm_reducer.gear", "-o", str(out)],
                          capture_output=True, text=True, cwd=root, env=env)
    assert done.returncode == 0, done.stderr
    text = out.read_text(encoding="utf-8")
    assert "def worm_wheel(" in text and "def worm_placed(" in text and "Traceback" not in done.stderr
