"""gearlang.Session: the warm, content-cached compiler the language server runs on.

The answers are checked against hand derivations (the seed planetary's 5/17, from its
header: ring held, sun in, arm out, g = N_s / (N_s + N_r) = 30/102), and the cache against
edits: an edit to the open file or to a file it imports, on disk or in an unsaved buffer,
must change the answer; an unchanged text must not be parsed again.
"""

from __future__ import annotations

from pathlib import Path

import sympy

import gearlang
from gearlang import Session

ROOT = Path(__file__).resolve().parent.parent
PLANETARY = ROOT / "examples" / "seed" / "planetary.gear"

LIB = 'param Ns = 30 "sun teeth"\nparam Np = 21 "planet teeth"\n'
MAIN = """import lib

train egt {
    module 2mm
    ground  frame
    gear    sun     (teeth = Ns)
    carrier arm
    gear    planet  (teeth = Np) x 3
    ring    annulus (teeth = Ns + 2*Np)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    analyze { input sun  output arm  held annulus }
}
"""


def _ratio(result: gearlang.AnalysisResult) -> sympy.Expr:
    (train,) = result.trains
    (ratio,) = train.ratios
    return ratio.g


def _hand(ns: int, np_: int) -> sympy.Rational:
    """Ring held, sun in, arm out: w_a / w_s = N_s / (N_s + N_r), N_r = N_s + 2 N_p."""
    return sympy.Rational(ns, ns + ns + 2 * np_)


def _project(tmp_path: Path) -> Path:
    (tmp_path / "lib.gear").write_text(LIB, encoding="utf-8")
    main = tmp_path / "main.gear"
    main.write_text(MAIN, encoding="utf-8")
    return main


def test_session_answers_as_the_cold_compiler_does() -> None:
    session = Session()
    cold = gearlang.analyze(str(PLANETARY))
    warm = session.analyze(str(PLANETARY))
    assert [d.code for d in warm.diagnostics] == [d.code for d in cold.diagnostics]
    held = [r for r in warm.trains[0].ratios if r.g == sympy.Rational(5, 17)]
    assert held, "ring held, sun in, arm out: 30/102 = 5/17"
    assert session.check(str(PLANETARY)) == list(gearlang.compile(str(PLANETARY)).diagnostics)


def test_unchanged_text_is_not_parsed_again() -> None:
    session = Session()
    session.check(str(PLANETARY))
    parsed = session.stats["trees"][1]
    session.check(str(PLANETARY))
    assert session.stats["trees"][1] == parsed
    assert session.stats["compilations"][0] == 1
    session.update(PLANETARY, PLANETARY.read_text(encoding="utf-8") + "// one more line\n")
    session.check(str(PLANETARY))
    assert session.stats["trees"][1] == parsed + 1, "only the edited file is parsed again"


def test_an_edit_to_the_open_buffer_changes_the_answer(tmp_path: Path) -> None:
    main = _project(tmp_path)
    session = Session()
    assert session.check(str(main)) == []
    session.update(main.as_uri(), MAIN.replace("mesh sun -- planet", "mesh sun -- plnet"))
    codes = [d.code for d in session.check(str(main))]
    assert codes and all(c != "internal-error" for c in codes)
    session.update(main.as_uri(), None)   # closed unsaved: the disk again
    assert session.check(str(main)) == []


def test_an_edit_to_an_imported_file_on_disk_changes_the_answer(tmp_path: Path) -> None:
    main = _project(tmp_path)
    session = Session()
    assert _ratio(session.analyze(str(main))) == _hand(30, 21)
    (tmp_path / "lib.gear").write_text(LIB.replace("Ns = 30", "Ns = 24"), encoding="utf-8")
    assert _ratio(session.analyze(str(main))) == _hand(24, 21)
    (tmp_path / "lib.gear").write_text(LIB.replace("param Np = 21", "param Np = "), encoding="utf-8")
    diagnostics = session.check(str(main))
    assert diagnostics and diagnostics[0].span is not None
    assert diagnostics[0].span.file.endswith("lib.gear")


def test_an_unsaved_imported_buffer_changes_the_answer(tmp_path: Path) -> None:
    main = _project(tmp_path)
    session = Session()
    assert _ratio(session.analyze(str(main))) == _hand(30, 21)
    session.update(tmp_path / "lib.gear", LIB.replace("Np = 21", "Np = 18"))
    assert _ratio(session.analyze(str(main))) == _hand(30, 18)
    session.update(tmp_path / "lib.gear", None)
    assert _ratio(session.analyze(str(main))) == _hand(30, 21)


def test_an_import_that_appears_changes_the_answer(tmp_path: Path) -> None:
    main = tmp_path / "main.gear"
    main.write_text(MAIN, encoding="utf-8")
    session = Session()
    assert "import-not-found" in [d.code for d in session.check(str(main))]
    (tmp_path / "lib.gear").write_text(LIB, encoding="utf-8")
    assert session.check(str(main)) == []


def test_results_handed_out_do_not_change_the_cache() -> None:
    session = Session()
    first = session.analyze(str(PLANETARY))
    count = len(first.diagnostics)
    first.diagnostics.clear()
    first.trains.clear()
    again = session.analyze(str(PLANETARY))
    assert len(again.diagnostics) == count and again.trains


def test_text_is_compiled_as_gearlang_compile_does() -> None:
    session = Session()
    text = "train t {\n    gear a (teeth = )\n}\n"
    assert [d.code for d in session.check(text)] == [d.code for d in gearlang.compile(text).diagnostics]


def test_an_import_that_is_only_an_unsaved_buffer_resolves(tmp_path) -> None:
    """A new file typed in the editor and not saved yet: its importer said import-not-found
    (imports were looked for on disk before the buffers were read; a review, H34)."""
    lib, main = tmp_path / "lib.gear", tmp_path / "main.gear"
    session = Session()
    session.update(str(lib), 'param Nd = 20 "driver"\nparam Nw = 40 "wheel"\n')
    session.update(str(main), "import lib\ntrain t {\n    module 2mm\n    ground frame\n    gear a (teeth = Nd)\n"
                              "    gear b (teeth = Nw)\n    revolute a, b -> frame\n    mesh a -- b\n"
                              "    require ratio(a -> b) == -1/2\n}\n")
    assert not lib.exists() and not main.exists()
    assert [d.code for d in session.analyze(str(main)).diagnostics] == []
    session.update(str(lib), None)   # closed unsaved: gone
    assert "import-not-found" in [d.code for d in session.analyze(str(main)).diagnostics]


def test_a_file_that_fails_to_parse_is_diagnosed_at_its_current_line(tmp_path: Path) -> None:
    """An edit that keeps a syntax error at the same offset but on another line (a newline
    fewer above it), in the file or in a file it imports, moves the diagnostic: the session
    says what a fresh compile says, pointing into the current text."""
    from gearlang.frontend import compile_any

    session = Session()
    spec = tmp_path / "a.gear"
    before = "train t {\n\n    gear a (teeth = , module = 1mm)\n}\n"
    after = "train t { \n    gear a (teeth = , module = 1mm)\n}\n"
    assert before.index(", module") == after.index(", module")
    spec.write_text(before)
    assert [d.span.line for d in session.check(str(spec))] == [3]
    spec.write_text(after)
    (found,) = session.check(str(spec))
    (fresh,) = compile_any(str(spec)).diagnostics
    assert (found.span.line, found.span.column) == (fresh.span.line, fresh.span.column) == (2, 21)
    assert found.span.source.text == after
    lib, main = tmp_path / "lib.gear", tmp_path / "main.gear"
    main.write_text("import lib\ntrain m { ground g }\n")
    lib.write_text('// x\n\nparam N = , "n"\n')
    assert [d.span.line for d in session.check(str(main))] == [3]
    lib.write_text('// x \nparam N = , "n"\n')
    (found,) = session.check(str(main))
    (fresh,) = compile_any(str(main)).diagnostics
    assert found.span.file.endswith("lib.gear") and found.span.line == fresh.span.line == 2


def test_an_import_help_follows_the_folder(tmp_path: Path) -> None:
    """A misspelt import's did-you-mean comes from the folder's files: one added since the
    last check is offered, as a fresh compile offers it."""
    from gearlang.frontend import compile_any

    session = Session()
    main = tmp_path / "main.gear"
    main.write_text("import gears_lib\ntrain t { ground g }\n")
    (first,) = [d for d in session.check(str(main)) if d.code == "import-not-found"]
    assert "did you mean" not in (first.help or "")
    (tmp_path / "gear_lib.gear").write_text('param N = 20 "n"\n')
    (found,) = [d for d in session.check(str(main)) if d.code == "import-not-found"]
    (fresh,) = [d for d in compile_any(str(main)).diagnostics if d.code == "import-not-found"]
    assert found.help == fresh.help and "`import gear_lib`" in (found.help or "")


def test_a_requirement_is_quoted_as_now_written() -> None:
    """A space or a comment inside a requirement changes no model, but the messages and the
    report quote the requirement's words: the session quotes the current ones."""
    from gearlang.analysis.api import analyze
    spec = ("train t {\n module 1mm\n ground f\n gear a (teeth = 20)\n gear b (teeth = 40)\n"
            " revolute a, b -> f\n mesh a -- b\n analyze { input a  output b }\n"
            " require ratio(a -> b) == 1/3\n}\n")
    session = Session()
    session.analyze(spec)
    for edited in (spec.replace("ratio(", "ratio ("), spec.replace("== 1/3", "== /* g */ 1/3")):
        result = session.analyze(edited)
        (failed,) = [d for d in result.diagnostics if d.code == "requirement-failed"]
        (fresh,) = [d for d in analyze(edited).diagnostics if d.code == "requirement-failed"]
        assert failed.message == fresh.message
        assert result.trains[0].requirements[0].text == analyze(edited).trains[0].requirements[0].text


BOM_TEXT = "param a = 3 + zz\nparam b = yy\n"
"""Two unknown names: `zz` after the 14 characters `param a = 3 + ` (line 1, column 15),
`yy` after the 10 of `param b = ` (line 2, column 11)."""


def test_a_byte_order_mark_in_a_buffer_is_no_column(tmp_path: Path) -> None:
    """The same text with a BOM, compiled from disk (utf-8-sig drops it) and given to the
    session as an unsaved buffer (the editor keeps it), is diagnosed at the same places:
    the hand-counted columns, and the same rendered lines and carets."""
    from gearlang.diagnostics.render import render_all
    from gearlang.frontend import compile_file

    path = tmp_path / "bom.gear"
    path.write_bytes(b"\xef\xbb\xbf" + BOM_TEXT.encode("utf-8"))
    on_disk = compile_file(str(path)).diagnostics
    session = Session()
    session.update(path.as_uri(), "\ufeff" + BOM_TEXT)
    in_buffer = session.compile(str(path)).diagnostics

    def places(found) -> list[tuple[str, int, int]]:
        return [(d.span.text, d.span.line, d.span.column) for d in found]

    assert places(on_disk) == [("zz", 1, 15), ("yy", 2, 11)]
    assert places(in_buffer) == places(on_disk)
    assert render_all(in_buffer, colour=False) == render_all(on_disk, colour=False)


def test_a_buffer_with_a_bom_is_not_the_same_text_with_a_blank(tmp_path: Path) -> None:
    """A BOM is kept as a blank at offset 0, so a leading space is the same text: the
    caches tell them apart (a space is a column, a BOM is not)."""
    path = tmp_path / "main.gear"
    session = Session()
    session.update(path, " " + BOM_TEXT)
    assert [d.span.column for d in session.check(str(path))] == [16, 11]
    session.update(path, "\ufeff" + BOM_TEXT)
    assert [d.span.column for d in session.check(str(path))] == [15, 11]
