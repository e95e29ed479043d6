"""The wheel carries grammar/ and stdlib/: build it, install it into a fresh venv, and
compile a stdlib-importing example from there, away from the checkout."""

from __future__ import annotations

import os
import shutil
import site
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

pytestmark = pytest.mark.slow


def test_wheel_installs_and_compiles_a_stdlib_example(tmp_path: Path) -> None:
    wheels = tmp_path / "wheels"
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(ROOT)],
                           capture_output=True, text=True, timeout=600)
    if build.returncode != 0 and "Could not find a version" in build.stderr + build.stdout:
        pytest.skip("no package index reachable to fetch the build backend")
    assert build.returncode == 0, build.stderr
    wheel = next(wheels.glob("gearlang_compiler-*.whl"))
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        points = next(archive.read(n).decode() for n in names if n.endswith(".dist-info/entry_points.txt"))
    assert "gearlang/_data/grammar/gearlang.lark" in names
    assert "gearlang/_data/stdlib/planetary/simple_planetary.gear" in names
    assert "gearlang/py.typed" in names                      # PEP 561: type checkers read it
    assert "[pygments.lexers]" in points and "gearlang.syntax.highlight:GearlangLexer" in points

    # a venv without pip of its own (ensurepip is 8 s of CPU), the wheel installed into it
    # by this environment's pip (`pip --python`, pip >= 22.3)
    env_dir = tmp_path / "env"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    python = env_dir / ("Scripts" if os.name == "nt" else "bin") / "python"
    install = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q",
                              "--no-deps", str(wheel)], capture_output=True, text=True, timeout=600)
    assert install.returncode == 0, install.stderr
    # The dependencies come from this environment's site-packages, added as a plain path
    # (not a site dir), so this environment's editable gearlang cannot shadow the wheel.
    purelib = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                                  capture_output=True, text=True, check=True).stdout.strip())
    deps = [p for p in site.getsitepackages() + [sysconfig.get_paths()["purelib"]] if Path(p).is_dir()]
    (purelib / "zz_test_deps.pth").write_text("\n".join(dict.fromkeys(deps)) + "\n")

    work = tmp_path / "work"
    work.mkdir()
    shutil.copy(ROOT / "examples" / "simpson_3speed.gear", work / "spec.gear")
    clean = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}   # a checkout on it would shadow the wheel
    # where gearlang comes from, and the lexer pygments finds by the wheel's entry point
    probe = subprocess.run([str(python), "-c", "import gearlang; print(gearlang.__file__); "
                            "from pygments.lexers import get_lexer_by_name; "
                            "print(type(get_lexer_by_name('gear')).__name__)"],
                           capture_output=True, text=True, cwd=work, env=clean, timeout=120)
    assert probe.returncode == 0, probe.stderr
    where, lexer = probe.stdout.split()
    assert str(env_dir) in where, where
    assert lexer == "GearlangLexer"
    check = subprocess.run([str(python), "-m", "gearlang.cli", "check", "spec.gear"],
                           capture_output=True, text=True, cwd=work, timeout=300, env=clean)
    assert check.returncode == 0, check.stdout + check.stderr
    assert "no errors" in check.stdout
