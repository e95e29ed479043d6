"""CAD sweeps moved out of the test suite for its time budget; each suite module keeps a
representative sample (named where it lives), these run every case:

- every codegen case rebuilt body for body (tests/test_cad_codegen.py keeps SAMPLE), and
  the seed planetary's script run as a user runs it, writing a STEP;
- every example's solids valid and every example exported to STEP by `gearlang cad`
  (tests/test_cad_examples.py keeps SAMPLE);
- the bevel differential's full mesh check (tests/test_cad_bevel.py keeps one pair and the
  negative control);
- the planetary's meshes at three input angles (tests/test_cad_assembly.py checks one);
- the harmonic example through `gearlang cad --check` (tests/test_cad_refusals.py checks one
  wave-generator angle through the API);
- the robustness benchmark's random pairs until two are refused and two built
  (tests/test_cad_refusals.py stops at one of each).

    python -m pytest benchmarks/sweeps -q -n auto --dist loadgroup
"""

from __future__ import annotations

import copy
import math
import random
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("build123d")

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

import cad_robustness  # noqa: E402
import test_cad_assembly  # noqa: E402
import test_cad_bevel  # noqa: E402
import test_cad_codegen  # noqa: E402
import test_cad_examples  # noqa: E402
from gearlang import cli  # noqa: E402
from gearlang.cad.solids.assembly import SolidCache, build_parts  # noqa: E402
from gearlang.cad.checks.meshes import check_pair  # noqa: E402
from gearlang.cad.checks.verify import check_mesh, check_solid  # noqa: E402
from test_cad_assembly import planetary  # noqa: E402,F401  (the module fixture)
from test_cad_bevel import held_right  # noqa: E402,F401  (the module fixture)
from test_cad_codegen import scripts  # noqa: E402,F401  (the module fixture: the driver)

pytestmark = pytest.mark.cad


@pytest.mark.parametrize("name, source", test_cad_codegen._cases())
def test_script_rebuilds_every_body(name: str, source: str, scripts: test_cad_codegen.Scripts) -> None:
    """Every codegen case: the script's bodies against build_parts', at 0 and at ANGLE."""
    for layout, script in scripts.layouts[name]:
        cache = SolidCache()
        ours = {a: [[p.name, test_cad_codegen.measure(p.shape)] for p in build_parts(layout, float(a), cache)]
                for a in test_cad_codegen.ANGLES}
        theirs = scripts.result(script)
        for a in test_cad_codegen.ANGLES:
            volume, place = test_cad_codegen.worst_differences(ours[a], theirs[a])
            assert volume <= test_cad_codegen.VOLUME_REL, (layout.train.name, a, volume)
            assert place <= test_cad_codegen.PLACE_MM, (layout.train.name, a, place)


def test_the_planetary_script_run_as_a_user_writes_a_step(tmp_path: Path) -> None:
    """`python planetary.py out.step --at 10` as a user runs it: it prints each body's
    volume, those of `gearlang cad --at 10deg`'s solids, and the STEP it writes reads back
    (build123d's import_step) as the same six solids."""
    from build123d import import_step
    script = tmp_path / "planetary.py"
    assert cli.main(["codegen", str(ROOT / "examples/seed/planetary.gear"), "-o", str(script)]) == 0
    run = subprocess.run([sys.executable, str(script), str(tmp_path / "out.step"), "--at", "10"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    printed = dict(re.findall(r"^(\S+): volume ([\d.]+) mm\^3$", run.stdout, re.M))
    model = test_cad_codegen._compile((ROOT / "examples/seed/planetary.gear").read_text())
    layout = test_cad_codegen.prepare(model, model.trains[0])
    ours = {p.name: test_cad_codegen.measure(p.shape)["volume"] for p in build_parts(layout, math.radians(10))}
    assert list(printed) == list(ours) == ["sun", "arm", "planet[1]", "planet[2]", "planet[3]", "annulus"]
    for name, volume in ours.items():
        assert abs(float(printed[name]) - volume) <= test_cad_codegen.VOLUME_REL * volume, name
    read = sorted(solid.volume for solid in import_step(tmp_path / "out.step").solids())
    assert len(read) == 6
    for a, b in zip(read, sorted(ours.values())):
        assert abs(a - b) <= test_cad_codegen.VOLUME_REL * b


@pytest.mark.parametrize("path", test_cad_examples.FILES, ids=test_cad_examples.ids(test_cad_examples.FILES))
def test_every_example_builds_valid_solids(path: Path) -> None:
    test_cad_examples.builds_valid_solids(path)


@pytest.mark.parametrize("path", test_cad_examples.FILES, ids=test_cad_examples.ids(test_cad_examples.FILES))
def test_every_example_exports_step(path: Path, tmp_path: Path) -> None:
    test_cad_examples.exports_step(path, tmp_path)


def test_differential_builds_and_meshes_clean(held_right) -> None:  # noqa: F811
    """Every solid valid; the pinion phased only by the spacing condition meshes both side
    gears without interference, touching, at two input angles (`gearlang cad --check` runs
    every pinion at three); the case clears the gears; a pinion turned half a pitch
    (negative control) interferes."""
    parts = {p.name: p for p in build_parts(held_right, 0.0)}
    assert sorted(parts) == ["diff.carrier", "diff.left", "diff.pinion[1]", "diff.pinion[2]", "diff.right"]
    for part in parts.values():
        assert check_solid(part.shape).ok, part.name
    case = parts["diff.carrier"].shape
    for name in ("diff.left", "diff.pinion[2]"):
        assert check_mesh(case, parts[name].shape).overlap_volume < 1e-9, name
    pairs = {(p.a, p.b): p for p in held_right.pairs}
    for (a, b), (ia, ib), angle in ((("diff.pinion", "diff.right"), ("diff.pinion[2]", "diff.right"), 0.2),
                                    (("diff.left", "diff.pinion"), ("diff.left", "diff.pinion[2]"), 0.45)):
        report = check_pair(held_right, pairs[(a, b)], ia, ib, angle)
        assert report.ok, report
    wrong = copy.deepcopy(held_right)
    wrong.bodies["diff.pinion[2]"].phase["diff.pinion"] += math.pi / 10   # half of 36 deg
    report = check_pair(wrong, pairs[("diff.pinion", "diff.right")], "diff.pinion[2]", "diff.right", 0.2)
    assert report.figures.relative_overlap > 1e-3


def test_planetary_meshes_touch_without_interference(planetary) -> None:  # noqa: F811
    """Both meshes of the seed planetary at three input angles across one sun pitch."""
    test_cad_assembly.planetary_meshes_touch(planetary, range(3))


def test_a_strain_wave_mesh_is_built_deformed_and_checked(capsys: pytest.CaptureFixture[str]) -> None:
    """The harmonic example through `gearlang cad --check`: the flexspline deformed on its
    wave generator meshes the circular spline without overlap (OCCT booleans at three
    wave-generator angles), so no cad-flexible-mesh warning."""
    assert cli.main(["cad", str(ROOT / "examples" / "seed" / "harmonic.gear"), "--check"]) == 0
    captured = capsys.readouterr()
    assert "cad-flexible-mesh" not in captured.err
    assert captured.out.count("mesh  flex -- spline") == 3 and "check: all passed" in captured.out
    assert "solid wg " in captured.out


def test_sampled_pairs_are_refused_or_build_clean() -> None:
    """The benchmark's random pairs, through the whole pipeline, until two were refused
    and two were built and checked with OCCT (none may fail)."""
    rng = random.Random(7)
    kinds: list[str] = []
    while (kinds.count("built") < 2 or kinds.count("refused") < 2) and len(kinds) < 16:
        kind, detail = cad_robustness.run_pair(cad_robustness.pair_case(rng))
        assert kind != "FAIL", detail
        kinds.append(kind)
    assert kinds.count("built") >= 2 and kinds.count("refused") >= 2, kinds
