"""The parser's cached LALR tables (gearlang.syntax.parser.build_parser): saved once, whole,
under a name keyed by the grammar text and lark's version; loaded without rebuilding the
grammar; the loaded parser parses exactly as a freshly built one."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import lark
import pytest

from gearlang._paths import grammar_file
from gearlang.syntax import parser as gp

ROOT = Path(__file__).resolve().parent.parent
GRAMMAR = grammar_file().read_text(encoding="utf-8")
SAMPLES = sorted((ROOT / "examples").rglob("*.gear")) + sorted((ROOT / "stdlib").rglob("*.gear"))


def test_the_tables_are_saved_once_under_a_keyed_name(tmp_path: Path) -> None:
    gp.build_parser(GRAMMAR, tmp_path)
    files = list(tmp_path.iterdir())
    assert files == [gp.cache_file(GRAMMAR, tmp_path)]   # no private file left behind
    assert files[0].stat().st_size > 1000


def test_a_cached_parser_is_loaded_without_building_the_grammar(tmp_path: Path,
                                                                monkeypatch) -> None:
    fresh = gp.build_parser(GRAMMAR, tmp_path)

    def no_build(*args, **kwargs):
        raise AssertionError("the grammar was rebuilt although its tables were cached")

    monkeypatch.setattr(lark.lark, "load_grammar", no_build)
    loaded = gp.build_parser(GRAMMAR, tmp_path)
    for path in SAMPLES:
        text = path.read_text(encoding="utf-8")
        assert loaded.parse(text) == fresh.parse(text), path.name


def test_another_grammar_or_lark_version_gets_its_own_file(tmp_path: Path, monkeypatch) -> None:
    base = gp.cache_file(GRAMMAR, tmp_path)
    assert gp.cache_file(GRAMMAR + "\n// changed\n", tmp_path) != base
    monkeypatch.setattr(lark, "__version__", "0.0.0-other")
    assert gp.cache_file(GRAMMAR, tmp_path) != base


def test_an_unwritable_cache_folder_still_parses(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    built = gp.build_parser(GRAMMAR, blocker / "cache")
    assert built.parse("train t { ground frame }")
    assert gp.build_parser(GRAMMAR, None).parse("train t { ground frame }")


def test_the_cache_lives_in_the_user_cache_dir(tmp_path: Path) -> None:
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path), "PYTHONPATH": str(ROOT)}
    env.pop("GEARLANG_NO_CACHE", None)
    code = "from gearlang.syntax.parser import parser; parser()"
    for _ in range(2):   # the second run loads what the first saved
        subprocess.run([sys.executable, "-c", code], env=env, check=True, timeout=120)
    (saved,) = (tmp_path / "gearlang").iterdir()
    assert saved == gp.cache_file(GRAMMAR, tmp_path / "gearlang")


@pytest.mark.parametrize("bad", ["train t { gear a teeth = 3 }", "train t {"])
def test_syntax_diagnostics_are_the_same_from_cached_tables(bad: str, tmp_path: Path,
                                                            monkeypatch) -> None:
    from gearlang.diagnostics import GearlangError
    from gearlang.source import SourceFile

    def codes() -> list[str]:
        gp.parser.cache_clear()
        gp._example_states.cache_clear()
        with pytest.raises(GearlangError) as caught:
            gp.parse(SourceFile.from_text(bad, "<t>"))
        return [d.code for d in caught.value.diagnostics]

    monkeypatch.setenv("GEARLANG_NO_CACHE", "1")
    built = codes()
    monkeypatch.delenv("GEARLANG_NO_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    codes()                      # saves the tables
    assert codes() == built      # loads them
    gp.parser.cache_clear()
    gp._example_states.cache_clear()


def test_tables_naming_a_module_that_is_not_there_are_built_again(tmp_path: Path) -> None:
    """A cache file whose pickle names a missing module (damaged, or left by another
    install) is rebuilt like any damaged one, never an internal error."""
    import pickle

    target = gp.cache_file(GRAMMAR, tmp_path)
    target.write_bytes(b"cgearlang_no_such_module\nMissing\n.")   # GLOBAL of a missing module, STOP
    with pytest.raises(ImportError):
        pickle.loads(target.read_bytes())
    built = gp.build_parser(GRAMMAR, tmp_path)
    assert built.parse("train t { ground frame }")
    assert isinstance(pickle.loads(target.read_bytes()), dict)   # rewritten whole
