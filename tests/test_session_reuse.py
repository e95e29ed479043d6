"""The session's content cache: an edit that changes no model content costs no analysis.

Every answer is compared with a cold `gearlang.analyze` of the final text, in every report
format and diagnostic by diagnostic (spans included): moving a cached analysis onto the new
spans must give exactly what analysing the new text gives. The cache is tested by counting
calls of the analysis (never by timing).
"""

from __future__ import annotations

from pathlib import Path

import pytest

import gearlang
import gearlang.session
from gearlang.analysis import api
from gearlang import Session
from gearlang.report import report
from gearlang.session.reuse import Unmappable, offset_map, shape
from gearlang.source import SourceFile

ROOT = Path(__file__).resolve().parent.parent
FORMATS = ("json", "text")


def _counted(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Count the session's calls of the analysis proper."""
    calls: list[int] = []
    real = gearlang.session.analyze_model

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(gearlang.session, "analyze_model", counting)
    return calls


def _same_as_cold(result: gearlang.AnalysisResult, path: Path) -> None:
    cold = gearlang.analyze(str(path))
    assert [d.to_json() for d in result.diagnostics] == [d.to_json() for d in cold.diagnostics]
    for fmt in FORMATS:
        assert report(result, fmt, file=str(path)) == report(cold, fmt, file=str(path)), fmt


def _comment_edits(text: str) -> str:
    """Comments typed at the ends of code lines, a block comment and blank lines before
    the train, a letter typed into every existing comment, tabs for some indents."""
    out = []
    for i, line in enumerate(text.split("\n")):
        if line.startswith("train"):
            out.append("/* a block\n   comment */\n")
        if "//" in line:
            line = line.replace("//", "//x", 1)
        elif line.strip() and i % 2:
            line += "   // typed"
        out.append(line.replace("    ", "\t", 1) if i % 3 == 0 else line)
    return "\n".join(out)


@pytest.mark.parametrize("name", ["reducer.gear", "worm_reducer.gear"])
def test_comment_and_whitespace_edits_reuse_the_analysis(
        name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    calls = _counted(monkeypatch)
    path = tmp_path / name
    text = (ROOT / "examples" / name).read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    session = Session(include_paths=[ROOT / "examples"])
    session.analyze(path)
    session.update(path, text.replace("\n", "  // one\n", 1))      # an unsaved buffer
    session.analyze(path)
    session.update(path, None)
    path.write_text(_comment_edits(text), encoding="utf-8")          # then saved, edited more
    result = session.analyze(path)
    assert len(calls) == 1, "a comment or whitespace edit analysed the file again"
    _same_as_cold(result, path)


def _stages_counted(monkeypatch: pytest.MonkeyPatch) -> dict[str, int]:
    """Count the runs of the kinematics and of each room's check."""
    runs: dict[str, int] = {}

    def counting(name: str, function):
        def run(*args, **kwargs):
            runs[name] = runs.get(name, 0) + 1
            return function(*args, **kwargs)
        return run

    monkeypatch.setattr(gearlang.session, "analyze_train",
                        counting("kinematics", gearlang.session.analyze_train))
    monkeypatch.setattr(api, "HOOKS", tuple((counting(slot, f), slot) for f, slot in api.HOOKS))
    return runs


@pytest.mark.parametrize("edit, again", [
    # the face width: read by the pair geometry and what follows it, not the kinematics
    (("face_width   10mm", "face_width   12mm"),
     {"kinematics": 1, "constraints": 1, "circulating_power": 1, "pairs": 2, "noncircular": 2,
      "efficiency": 2, "requirements": 2}),
    # a tooth count: everything again
    (("teeth = 64", "teeth = 65"),
     {"kinematics": 2, "constraints": 2, "circulating_power": 2, "pairs": 2, "noncircular": 2,
      "efficiency": 2, "requirements": 2}),
])
def test_a_value_edit_runs_only_what_reads_that_value(
        edit: tuple[str, str], again: dict[str, int], tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    runs = _stages_counted(monkeypatch)
    path = tmp_path / "reducer.gear"
    text = (ROOT / "examples" / "reducer.gear").read_text(encoding="utf-8")
    assert edit[0] in text
    path.write_text(text, encoding="utf-8")
    session = Session()
    session.analyze(path)
    path.write_text(text.replace(*edit).replace("\n", "\n// moved down a line\n", 1), encoding="utf-8")
    result = session.analyze(path)
    assert runs == again
    _same_as_cold(result, path)


def test_offsets_move_with_comments_and_whitespace() -> None:
    old = 'param a = 1 "x // y"  // note\ntrain t {}'
    new = '/* c */ param  a = 1 "x // y"\n\n\ttrain t {}  // more'
    move = offset_map(old, new)
    for token in ("param", "a", "1", '"x // y"', "train", "{", "}"):
        start = old.index(token) if token != "a" else old.index(" a ") + 1
        end = start + len(token)
        assert new[move(start, False):move(end, True)] == token


@pytest.mark.parametrize("new", [
    'param a = 1 "x // z"  // note\ntrain t {}',      # inside a string: not a comment
    'param a = 2 "x // y"  // note\ntrain t {}',      # a value
    'param a = 1 "x // y"  /* note\ntrain t {}',      # the train commented out
])
def test_offsets_do_not_move_past_a_real_edit(new: str) -> None:
    with pytest.raises(Unmappable):
        offset_map('param a = 1 "x // y"  // note\ntrain t {}', new)


def test_the_content_key_leaves_out_spans_only() -> None:
    text = (ROOT / "examples" / "reducer.gear").read_text(encoding="utf-8")
    base = gearlang.compile(text).model
    commented = gearlang.compile(_comment_edits(text)).model
    shifted = gearlang.compile(text.replace("profile_shift = 0.1)", "profile_shift = 0.2)", 1)).model
    assert base != commented                      # the spans moved
    assert shape(base) == shape(commented)
    assert shape(base) != shape(shifted)


def test_a_sequence_of_edits_ends_as_a_cold_analysis_of_the_last_text(tmp_path: Path) -> None:
    """Value, comment and whitespace edits in turn, some back to texts seen before."""
    path = tmp_path / "worm_reducer.gear"
    text = (ROOT / "examples" / "worm_reducer.gear").read_text(encoding="utf-8")
    assert "face_width = 30mm" in text and "teeth = 50" in text
    session = Session()
    edits = [text.replace("face_width = 30mm", "face_width = 32mm"),
             text.replace("face_width = 30mm", "face_width = 32mm").replace("\n", "\n\n", 3),
             text.replace("teeth = 50", "teeth = 51"),
             _comment_edits(text.replace("teeth = 50", "teeth = 51")),
             text]
    for edited in edits:
        session.update(path, edited)
        result = session.analyze(path)
    session.update(path, None)
    path.write_text(edits[-1], encoding="utf-8")
    _same_as_cold(result, path)


def test_the_pair_geometry_counts_an_expressions_operations_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """quantities.add decides exact-or-float by sympy.count_ops; the same radius met again
    (a twin set, a re-analysis) is not counted again, and the count is sympy's."""
    import sympy

    from gearlang.analysis.geometry import quantities

    calls: list[object] = []
    real = sympy.count_ops
    monkeypatch.setattr(sympy, "count_ops", lambda value: calls.append(value) or real(value))
    quantities._operations.cache_clear()
    radius = sympy.sqrt(3) * sympy.Rational(7, 2) + sympy.cos(sympy.pi / 9)
    assert quantities._operations(radius) == real(radius) == quantities._operations(radius + 0)
    assert calls == [radius]


def test_a_part_that_cannot_be_copied_is_analysed_again_not_an_error() -> None:
    """transplant meets an object it cannot rebuild (a lock): Unmappable, so the session
    analyses again (never a traceback, never the old object passed off as new)."""
    import threading

    from gearlang.session.reuse import transplant

    class Holder:
        def __init__(self) -> None:
            self.lock = threading.Lock()

    with pytest.raises(Unmappable):
        transplant([Holder()], None, None, {}, {})


def test_model_parts_pair_by_name_not_by_place() -> None:
    """Two gears whose attribute spans differ in which attributes were written: each span
    is paired with the same attribute's span in the new model, never with its neighbour's."""
    from gearlang.session.reuse import _pair

    old_text = "face_width 10mm teeth 20"
    new_text = "teeth 20 module 2mm"
    old_source, new_source = (SourceFile.from_text(t, "f.gear") for t in (old_text, new_text))
    old = {"face_width": old_source.span(0, 15), "teeth": old_source.span(16, 24)}
    new = {"teeth": new_source.span(0, 8), "module": new_source.span(9, 19)}
    spans: dict = {}
    _pair(old, new, {}, spans)
    assert {k: v.text for k, v in spans.items()} == {("f.gear", 16, 24): "teeth 20"}
