"""gearlang.atomic: a write either replaces the target whole or leaves it as it was."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from gearlang import atomic
from gearlang.cli import main

SEED = Path(__file__).resolve().parent.parent / "examples" / "seed" / "planetary.gear"


def _left_over(folder: Path, keep: set[str]) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name not in keep)


def test_write_text_writes_and_leaves_no_temporary(tmp_path: Path) -> None:
    target = tmp_path / "report.md"
    atomic.write_text(target, "ratio 5/17\n")
    assert target.read_text(encoding="utf-8") == "ratio 5/17\n"
    assert _left_over(tmp_path, {"report.md"}) == []


def test_a_new_file_gets_the_umask_mode_and_an_old_one_keeps_its_own(tmp_path: Path) -> None:
    umask = os.umask(0o022)
    try:
        fresh = tmp_path / "fresh.txt"
        atomic.write_text(fresh, "x")
        assert stat.S_IMODE(fresh.stat().st_mode) == 0o644     # not mkstemp's 0o600
        old = tmp_path / "old.txt"
        old.write_text("old", encoding="utf-8")
        old.chmod(0o640)
        atomic.write_text(old, "new")
        assert stat.S_IMODE(old.stat().st_mode) == 0o640
        assert old.read_text(encoding="utf-8") == "new"
    finally:
        os.umask(umask)


@pytest.mark.parametrize("failure", [RuntimeError("writer failed"), KeyboardInterrupt()])
def test_a_failed_or_interrupted_write_keeps_the_old_file(tmp_path: Path, failure: BaseException) -> None:
    target = tmp_path / "out.step"
    target.write_text("the old STEP file", encoding="utf-8")

    def half_then_fail(path: Path) -> None:
        path.write_text("ISO-10303-21; half of it", encoding="utf-8")
        raise failure

    with pytest.raises(type(failure)):
        atomic.write_with(target, half_then_fail)
    assert target.read_text(encoding="utf-8") == "the old STEP file"
    assert _left_over(tmp_path, {"out.step"}) == []


def test_the_temporary_file_sits_beside_the_target_with_its_suffix(tmp_path: Path) -> None:
    seen: list[Path] = []
    atomic.write_with(tmp_path / "a.svg", lambda p: (seen.append(p), p.write_text("<svg/>")))
    assert seen[0].parent == tmp_path and seen[0].suffix == ".svg"     # writers pick formats by suffix
    assert (tmp_path / "a.svg").read_text() == "<svg/>"


def test_analyze_that_fails_to_render_keeps_the_old_report(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    """An internal failure while rendering: exit 3, and the report from before is untouched."""
    from gearlang.report import assemble

    out = tmp_path / "r.md"
    out.write_text("previous report", encoding="utf-8")

    def broken(fmt: str):  # noqa: ANN202 - stands in for assemble.renderer
        def render(_document: object) -> str:
            raise RuntimeError("renderer broke")
        return render

    monkeypatch.setattr("gearlang.commands.analyze.renderer", broken)
    assert main(["analyze", str(SEED), "--format", "md", "-o", str(out)]) == 3
    assert out.read_text(encoding="utf-8") == "previous report"
    assert _left_over(tmp_path, {"r.md"}) == []
    assert "internal-error" in capsys.readouterr().err
    assert assemble.renderer("md") is not None   # the real one is unharmed


def test_analyze_writes_the_report_whole(tmp_path: Path) -> None:
    out = tmp_path / "r.md"
    assert main(["analyze", str(SEED), "--format", "md", "-o", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    assert text.startswith("#") and "5/17" in text      # the ring-held ratio N_s/(N_s + N_r) = 30/102
    assert _left_over(tmp_path, {"r.md"}) == []


def test_search_results_and_designs_are_written_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """`search -o` and `--write DIR` go through gearlang.atomic: a write that fails half way
    (the disk fills after some bytes) leaves the results from before as they were."""
    spec = Path(__file__).resolve().parent.parent / "examples" / "planetary_search.gear"
    out = tmp_path / "results.json"
    out.write_text("previous results", encoding="utf-8")
    real = Path.write_bytes

    def full_disk(self: Path, data: bytes) -> int:
        real(self, bytes(data)[:10])
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Path, "write_bytes", full_disk)
    assert main(["search", str(spec), "--keep", "1", "-o", str(out)]) == 2     # cannot-write-report
    assert out.read_text(encoding="utf-8") == "previous results"
    assert _left_over(tmp_path, {"results.json"}) == []
    monkeypatch.setattr(Path, "write_bytes", real)
    designs = tmp_path / "designs"
    assert main(["search", str(spec), "--keep", "1", "-o", str(out), "--write", str(designs)]) == 0
    assert '"Ns": 12' in out.read_text(encoding="utf-8")       # the best: 12/30/3, ring 72 (docs/language.md)
    written = sorted(p.name for p in designs.iterdir())
    assert written and all(n.endswith(".gear") and not n.startswith(".") for n in written)
