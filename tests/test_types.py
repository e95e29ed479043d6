"""The type hints are true (pyproject.toml's [tool.mypy]) in the rooms kept clean: mypy on
exactly those files, every error listed when one appears. Other rooms are followed where
imported, silently: their errors are theirs to fix. Skips without mypy (`.[test]` has it)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

CLEAN = (
    "gearlang/exact.py", "gearlang/units.py",
    "gearlang/syntax", "gearlang/model", "gearlang/semantics",
    "gearlang/analysis", "gearlang/session", "gearlang/report",
)
"""The rooms mypy passes; add one here when it is made clean."""


@pytest.mark.slow
@pytest.mark.xdist_group("test_types")   # one mypy run, 15-35 s of one core
def test_the_clean_rooms_have_no_type_errors(tmp_path: Path) -> None:
    pytest.importorskip("mypy")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    run = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml"),
         "--follow-imports", "silent", "--warn-unused-ignores",
         "--cache-dir", str(tmp_path / "cache"), *CLEAN],
        capture_output=True, text=True, cwd=ROOT, env=env, timeout=300)
    errors = [line for line in run.stdout.splitlines() if ": error:" in line]
    assert run.returncode == 0 and not errors, "\n".join(errors) or run.stdout + run.stderr
