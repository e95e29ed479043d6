"""The type hints are true (pyproject.toml's [tool.mypy]) in the whole package: mypy on
every module of `gearlang`, every error listed when one appears, and every `type: ignore`
still needed. Skips without mypy (`.[test]` has it)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

CLEAN = ("gearlang",)
"""What mypy passes: the whole package (every room since type-check-3)."""


@pytest.mark.slow
@pytest.mark.xdist_group("test_types")   # one mypy run of the package, 20-45 s of one core
def test_the_package_has_no_type_errors(tmp_path: Path) -> None:
    pytest.importorskip("mypy")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    run = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml"),
         "--follow-imports", "silent", "--warn-unused-ignores",
         "--cache-dir", str(tmp_path / "cache"), *CLEAN],
        capture_output=True, text=True, cwd=ROOT, env=env, timeout=300)
    errors = [line for line in run.stdout.splitlines() if ": error:" in line]
    assert run.returncode == 0 and not errors, "\n".join(errors) or run.stdout + run.stderr
