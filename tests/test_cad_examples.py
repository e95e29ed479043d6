"""Every example builds and exports (issue 5, "done when"): each train of examples/ passes
the CAD refusals, builds valid closed solids, and writes STEP, STL and glTF; the ones the
CAD room does not build (the worm drives) are refused with their documented code. The suite
runs a sample (SAMPLE, EXPORTED); benchmarks/sweeps/test_cad_sweeps.py runs every example.
The OCCT mesh check of every example is `python benchmarks/cad_examples.py` (minutes)."""

from __future__ import annotations

import json

from pathlib import Path

import pytest

pytest.importorskip("OCP")

from gear_files import EXAMPLES, gear_files, ids  # noqa: E402
from gearlang import cli  # noqa: E402
from gearlang.cad.solids.assembly import build_parts  # noqa: E402
from gearlang.cad.layout.build import prepare  # noqa: E402
from gearlang.cad.layout.mapping import cad_diagnostics  # noqa: E402
from gearlang.cad.checks.refusals import layout_diagnostics  # noqa: E402
from gearlang.cad.checks.verify import check_solid  # noqa: E402
from gearlang.frontend import compile_file  # noqa: E402

FILES = gear_files(EXAMPLES)
NOT_BUILT: dict[str, str] = {}   # file name -> the code that refuses it (docs/errors/cad.md);
# none now: the worm reducer builds (tests/test_worm_cad.py)
SAMPLE = ("planetary.gear", "helical.gear", "harmonic.gear", "bicycle_hub.gear")
"""The examples the suite builds (carrier and planets, helical, a deformed flexspline, a
stdlib component's sets; the noncircular example's elliptic pair is built in
tests/test_cad_noncircular.py); benchmarks/sweeps/test_cad_sweeps.py builds and exports
every example."""
SAMPLE_FILES = [path for path in FILES if path.name in SAMPLE]
EXPORTED = [EXAMPLES / "reducer.gear", EXAMPLES / "seed" / "harmonic.gear"]
"""Exported to STEP by the command in the suite: a compound train, and the strain wave drive
(its elliptic plug); tests/test_cad_step.py reads STEP files back."""


def builds_valid_solids(path: Path) -> None:
    """Every train of `path` passes the CAD refusals and builds valid closed solids (or is
    refused with its NOT_BUILT code)."""
    model = compile_file(path).model
    for train in model.trains:
        early = {d.code for d in cad_diagnostics(train) if d.severity.value == "error"}
        if path.name in NOT_BUILT:
            assert NOT_BUILT[path.name] in early
            continue
        assert not early
        layout = prepare(model, train)
        refused = [d.code for d in layout_diagnostics(layout) if d.severity.value == "error"]
        assert not refused, (train.name, refused)
        for part in build_parts(layout, 0.3):
            check = check_solid(part.shape)
            assert check.valid and check.closed and check.volume > 0, (train.name, part.name)


def exports_step(path: Path, tmp_path: Path) -> None:
    """`gearlang cad path -o x.step` succeeds and writes a file of some size."""
    if path.name in NOT_BUILT:
        return
    out = tmp_path / (path.stem + ".step")
    assert cli.main(["cad", str(path), "-o", str(out)]) == 0, path
    assert out.stat().st_size > 1000


@pytest.mark.parametrize("path", SAMPLE_FILES, ids=ids(SAMPLE_FILES))
def test_examples_build_valid_solids(path: Path) -> None:
    builds_valid_solids(path)


def test_the_sample_names_existing_examples() -> None:
    """SAMPLE is not allowed to drift: each name is an example that exists."""
    assert len(SAMPLE_FILES) == len(SAMPLE)


@pytest.mark.parametrize("path", EXPORTED, ids=ids(EXPORTED))
def test_examples_export_step(path: Path, tmp_path: Path) -> None:
    exports_step(path, tmp_path)


@pytest.mark.parametrize("suffix", [".stl", ".gltf"])
def test_meshes_export(tmp_path, suffix):
    """Tessellated formats cost seconds per body: one assembly is enough to check them."""
    out = tmp_path / ("planetary" + suffix)
    assert cli.main(["cad", str(EXAMPLES / "seed" / "planetary.gear"), "-o", str(out)]) == 0
    assert out.stat().st_size > 1000
    if suffix == ".gltf":   # its buffer: named after it, referenced so, and nothing else left
        assert sorted(p.name for p in tmp_path.iterdir()) == ["planetary.bin", "planetary.gltf"]
        uris = [b["uri"] for b in json.loads(out.read_text())["buffers"]]
        assert uris == ["planetary.bin"]
        assert cli.main(["cad", str(EXAMPLES / "seed" / "planetary.gear"), "-o", str(out)]) == 0
        assert sorted(p.name for p in tmp_path.iterdir()) == ["planetary.bin", "planetary.gltf"]


@pytest.mark.parametrize("state, ratio", [("first", 12 / 29), ("second", 12 / 17), ("third", 1.0),
                                          ("reverse", -5 / 12)])
def test_a_multi_speed_train_is_posed_in_its_state(state, ratio):
    """Simpson: the output turns by the state's ratio (seed Table: 12/29, 12/17, 1, -5/12)
    when the assembly is posed; the default is the first state."""
    model = compile_file(EXAMPLES / "simpson_3speed.gear").model
    train = model.trains[0]
    layout = prepare(model, train, state)
    assert layout.bodies["output"].ratio == pytest.approx(ratio, rel=1e-12)
    assert f"posed in state `{state}`" in " ".join(layout.notes)
    if state == "first":
        assert prepare(model, train).bodies["output"].ratio == pytest.approx(ratio, rel=1e-12)


def test_an_unknown_state_is_a_usage_error(capsys):
    assert cli.main(["cad", str(EXAMPLES / "simpson_3speed.gear"), "--state", "fourth"]) == 2
    assert "no state `fourth`" in capsys.readouterr().err
