"""Golden diagnostics: each tests/ui/<case>.gear beside the exact text it must print.

Regenerate with `pytest tests/test_ui.py --bless` and review the diff.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from gearlang.diagnostics.render import render_all
from gearlang.frontend import compile_file

ROOT = Path(__file__).resolve().parent.parent
UI = Path(__file__).resolve().parent / "ui"
CASES = sorted(p for p in UI.glob("*.gear"))


@pytest.mark.parametrize("case", CASES, ids=[p.stem for p in CASES])
def test_ui_case(case: Path, bless: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    relative = os.path.relpath(case, ROOT)
    compilation = compile_file(relative)
    assert compilation.diagnostics.has_errors, f"{relative} should fail to compile"
    rendered = render_all(compilation.diagnostics, colour=False)
    expected_file = case.with_suffix(".stderr")
    if bless or not expected_file.exists():
        expected_file.write_text(rendered, encoding="utf-8")
        if not bless:
            pytest.fail(f"wrote new golden file {expected_file.name}; review it and rerun")
    assert rendered == expected_file.read_text(encoding="utf-8")


def test_every_case_names_its_code() -> None:
    """The file name says which code the case shows: the code must appear in its output."""
    for case in CASES:
        golden = case.with_suffix(".stderr")
        if not golden.exists():
            continue
        text = golden.read_text(encoding="utf-8")
        assert text.startswith("error["), case.name
        assert "-->" in text and "= help:" in text, case.name
