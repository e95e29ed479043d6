"""`gearlang lsp` end to end: a real LSP client (pytest-lsp) talks to `python -m gearlang lsp`.

Each feature is checked on the seed planetary (examples/seed/planetary.gear), the Simpson
three-speed (examples/simpson_3speed.gear, a component from stdlib) and an erroneous file,
against values derived by hand in the files' headers and here (Willis, Eq. 1.20), never
against what the server printed before. The buffers edited are copies in a temporary
folder; nothing under examples/ is changed.
"""

from __future__ import annotations

import asyncio
import os
import re
import sys
from pathlib import Path

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

import gearlang
from gearlang.syntax.format import format_source, strip_spans
from gearlang.syntax.parser import parse
from gearlang.source import SourceFile

ROOT = Path(__file__).resolve().parent.parent
PLANETARY = ROOT / "examples" / "seed" / "planetary.gear"
SIMPSON = ROOT / "examples" / "simpson_3speed.gear"
ENV = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}

pytestmark = pytest.mark.asyncio(loop_scope="module")
HANG_GUARD = 120   # seconds without any notification before a wait gives up


@pytest_lsp.fixture(scope="module", config=ClientServerConfig(
    server_command=[sys.executable, "-m", "gearlang", "lsp"], server_env=ENV))
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(types.InitializeParams(
        capabilities=pytest_lsp.client_capabilities("visual-studio-code"), root_uri=ROOT.as_uri()))
    yield
    await lsp_client.shutdown_session()


async def _diagnostics(client: LanguageClient, uri: str, done) -> list[types.Diagnostic]:
    """Wait for the diagnostics of `uri` that satisfy `done` (the server publishes the
    front end's at once, the analysis' a moment later)."""
    for _ in range(50):
        found = list(client.diagnostics.get(uri, ()))
        if uri in client.diagnostics and done(found):
            return found
        try:   # a guard against a hang on a loaded machine, not a deadline on speed
            await asyncio.wait_for(client.wait_for_notification(
                types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS), HANG_GUARD)
        except asyncio.TimeoutError:
            break
    raise AssertionError(f"no diagnostics as expected for {uri}: {client.diagnostics.get(uri)}")


def _open(client: LanguageClient, path: Path, text: str | None = None) -> tuple[str, str]:
    text = path.read_text(encoding="utf-8") if text is None else text
    uri = path.resolve().as_uri()
    client.text_document_did_open(types.DidOpenTextDocumentParams(
        types.TextDocumentItem(uri=uri, language_id="gear", version=1, text=text)))
    return uri, text


def _position(text: str, needle: str, skip: int = 0, occurrence: int = 0) -> types.Position:
    """The position `skip` characters into the `occurrence`-th `needle` of `text`."""
    at = -1
    for _ in range(occurrence + 1):
        at = text.index(needle, at + 1)
    at += skip
    line = text.count("\n", 0, at)
    return types.Position(line, at - (text.rfind("\n", 0, at) + 1))


def _hover_text(hover: types.Hover | None) -> str:
    assert hover is not None
    contents = hover.contents
    return contents.value if isinstance(contents, types.MarkupContent) else str(contents)


async def test_diagnostics_of_the_seed_planetary_are_gearlang_checks(client: LanguageClient) -> None:
    uri, _ = _open(client, PLANETARY)
    expected = gearlang.analyze(str(PLANETARY)).diagnostics   # what `gearlang check` prints
    assert "tip-interference" in [d.code for d in expected]
    found = await _diagnostics(client, uri, lambda ds: len(ds) == len(expected))
    assert sorted(str(d.code) for d in found) == sorted(d.code for d in expected)
    for mine, theirs in zip(sorted(found, key=lambda d: (d.range.start.line, str(d.code))),
                            sorted(expected, key=lambda d: (d.span.line, d.code))):
        assert mine.range.start == types.Position(theirs.span.line - 1, theirs.span.column - 1)
        assert mine.source == "gearlang"


async def test_diagnostics_follow_changes_of_an_erroneous_file(client: LanguageClient,
                                                                tmp_path_factory: pytest.TempPathFactory) -> None:
    folder = tmp_path_factory.mktemp("edit")
    path = folder / "planetary.gear"
    good = PLANETARY.read_text(encoding="utf-8")
    bad = good.replace("mesh sun -- planet ", "mesh sun -- plnet ")
    path.write_text(bad, encoding="utf-8")
    uri, _ = _open(client, path)
    found = await _diagnostics(client, uri, lambda ds: any(d.severity == types.DiagnosticSeverity.Error for d in ds))
    error = next(d for d in found if d.severity == types.DiagnosticSeverity.Error)
    start = _position(bad, "plnet")
    assert error.range.start == start and error.range.end.character == start.character + len("plnet")
    assert "planet" in error.message   # the did-you-mean help

    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=2, uri=uri),
        [types.TextDocumentContentChangeWholeDocument(text=good)]))
    found = await _diagnostics(client, uri, lambda ds: not any(
        d.severity == types.DiagnosticSeverity.Error for d in ds) and any(
        d.code == "tip-interference" for d in ds))
    assert all(d.code != "internal-error" for d in found)

    broken = good.replace("param Np = 21", "param Np = ")   # a syntax error, then typed on
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=3, uri=uri),
        [types.TextDocumentContentChangeWholeDocument(text=broken)]))
    found = await _diagnostics(client, uri, lambda ds: any(
        d.severity == types.DiagnosticSeverity.Error for d in ds))
    (syntax,) = gearlang.compile(broken).diagnostics
    assert [(d.code, d.range.start) for d in found] == [
        (syntax.code, types.Position(syntax.span.line - 1, syntax.span.column - 1))]
    # completion still answers from the last tree that parsed
    items = await client.text_document_completion_async(types.CompletionParams(
        types.TextDocumentIdentifier(uri), _position(broken, "    mesh sun", skip=4)))
    assert "mesh" in [i.label for i in items.items]
    client.text_document_did_close(types.DidCloseTextDocumentParams(types.TextDocumentIdentifier(uri)))


async def test_hover_shows_teeth_module_and_ratios(client: LanguageClient) -> None:
    uri, text = _open(client, PLANETARY)
    await _diagnostics(client, uri, lambda ds: True)
    hover = _hover_text(await client.text_document_hover_async(types.HoverParams(
        types.TextDocumentIdentifier(uri), _position(text, "planet  (teeth", skip=2))))
    assert "teeth 21" in hover and "module 2 mm" in hover and "copies: 3" in hover
    # ring held, sun in: w_a = N_s/(N_s + N_r) w_s = 5/17 w_s; Willis relative to the arm:
    # w_p = w_a - (N_s/N_p)(w_s - w_a) = 5/17 - (30/21)(12/17) = -5/7 (per unit w_s)
    assert re.search(r"w_planet / w_sun with annulus held: -5/7\b", hover), hover
    param = _hover_text(await client.text_document_hover_async(types.HoverParams(
        types.TextDocumentIdentifier(uri), _position(text, "teeth = Ns", skip=9))))
    assert "value: 30" in param and "sun teeth" in param


async def test_hover_gives_each_states_ratio_through_a_component(client: LanguageClient) -> None:
    uri, text = _open(client, SIMPSON)
    await _diagnostics(client, uri, lambda ds: True)
    hover = _hover_text(await client.text_document_hover_async(types.HoverParams(
        types.TextDocumentIdentifier(uri), _position(text, "input -- gs.sun", skip=13))))
    # from the header: first, w_s = -(72/30) w_o with w_o = 12/29 w_i; second: the sun held;
    # third: the set locked; reverse: C2 couples the sun to the input
    expected = {"first": "-144/145", "second": "0", "third": "1", "reverse": "1"}
    for state, value in expected.items():
        assert re.search(rf"w_gs\.sun / w_input in `{state}`: {re.escape(value)}(\s|$)", hover), hover


async def test_go_to_definition_reaches_params_imports_and_stdlib(client: LanguageClient) -> None:
    uri, text = _open(client, SIMPSON)
    where = await client.text_document_definition_async(types.DefinitionParams(
        types.TextDocumentIdentifier(uri), _position(text, "input -- gs.sun", skip=13)))
    assert isinstance(where, types.Location)
    simpson = ROOT / "stdlib" / "planetary" / "simpson.gear"
    assert where.uri == simpson.resolve().as_uri()
    lib = simpson.read_text(encoding="utf-8")
    assert where.range.start == _declared(lib, "gear", "sun")
    component = await client.text_document_definition_async(types.DefinitionParams(
        types.TextDocumentIdentifier(uri), _position(text, "simpson(sun", skip=2)))
    assert component.uri == where.uri
    assert component.range.start == _declared(lib, "component", "simpson")
    system = await client.text_document_definition_async(types.DefinitionParams(
        types.TextDocumentIdentifier(uri), _position(text, "tooth_system iso53", skip=15)))
    assert system.uri == (ROOT / "stdlib" / "tooth_systems" / "iso53.gear").resolve().as_uri()
    imported = await client.text_document_definition_async(types.DefinitionParams(
        types.TextDocumentIdentifier(uri), _position(text, "import std.planetary.simpson", skip=12)))
    assert imported.uri == where.uri

    planetary_uri, planetary = _open(client, PLANETARY)
    param = await client.text_document_definition_async(types.DefinitionParams(
        types.TextDocumentIdentifier(planetary_uri), _position(planetary, "teeth = Ns", skip=9)))
    assert param.uri == planetary_uri
    assert param.range.start == _position(planetary, "param Ns", skip=6)


def _declared(text: str, kind: str, name: str) -> types.Position:
    """The position of `name` in its declaration `kind name` (any spacing)."""
    match = re.search(rf"\b{kind}\s+({name})\b", text)
    assert match is not None
    at = match.start(1)
    return types.Position(text.count("\n", 0, at), at - (text.rfind("\n", 0, at) + 1))


async def test_completion_offers_keywords_attributes_units_and_names(client: LanguageClient,
                                                                    tmp_path_factory: pytest.TempPathFactory) -> None:
    uri, text = _open(client, PLANETARY)
    await _diagnostics(client, uri, lambda ds: True)

    async def labels(position: types.Position) -> list[str]:
        items = await client.text_document_completion_async(types.CompletionParams(
            types.TextDocumentIdentifier(uri), position))
        return [i.label for i in items.items]

    statement = await labels(_position(text, "    mesh sun", skip=4))
    assert {"mesh", "gear", "revolute", "analyze", "require"} <= set(statement)
    assert "train" not in statement
    top = await labels(_position(text, "param Ns"))
    assert {"param", "train", "import", "component"} <= set(top)
    attributes = await labels(_position(text, "(teeth = Ns)", skip=1))
    assert {"teeth", "module", "face_width", "profile_shift"} <= set(attributes)
    names = await labels(_position(text, "mesh sun -- planet ", skip=len("mesh sun -- ")))
    assert {"sun", "planet", "annulus", "arm", "Ns"} <= set(names)
    tables = await labels(_position(text, "tables  speed", skip=len("tables  ")))
    assert set(tables) == {"speed", "torque", "power"}
    analyze = await labels(_position(text, "        held   annulus", skip=8))
    assert {"input", "output", "held", "drive", "tables"} <= set(analyze)
    units = await labels(_position(text, "module       2mm", skip=len("module       2")))
    assert {"mm", "in", "deg"} <= set(units)

    edited = text.replace("face_width   20mm", "face_width   20m")
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=2, uri=uri),
        [types.TextDocumentContentChangeWholeDocument(text=edited)]))
    units = await labels(_position(edited, "face_width   20m", skip=len("face_width   20m")))
    assert "mm" in units and "deg" not in units
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=3, uri=uri),
        [types.TextDocumentContentChangeWholeDocument(text=text)]))

    simpson_uri, simpson = _open(client, SIMPSON)
    member = await client.text_document_completion_async(types.CompletionParams(
        types.TextDocumentIdentifier(simpson_uri), _position(simpson, "gs.front_ring", skip=3)))
    assert {"sun", "front_ring", "rear_carrier"} <= {i.label for i in member.items}

    async def simpson_labels(position: types.Position) -> set[str]:
        items = await client.text_document_completion_async(types.CompletionParams(
            types.TextDocumentIdentifier(simpson_uri), position))
        return {i.label for i in items.items}
    # a one-line analyze block (the file's own style), a comment, a tooth count: a review
    # found body names after `analyze { `, members inside `// gs.`, units after `teeth = 20`
    line = "analyze { input input  output output  states first"
    assert {"input", "output", "held", "tables"} <= await simpson_labels(_position(simpson, line, skip=10))
    assert "output" in await simpson_labels(_position(simpson, line, skip=len("analyze { input input  ")))
    assert "first" in await simpson_labels(_position(simpson, line, skip=len(line) - len("first")))
    commented = simpson.replace(line, "// gs. " + line)
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=2, uri=simpson_uri),
        [types.TextDocumentContentChangeWholeDocument(text=commented)]))
    assert await simpson_labels(_position(commented, "// gs.", skip=6)) == set()


async def test_a_buffer_that_no_longer_parses_answers_for_the_word_under_the_cursor(
        client: LanguageClient, tmp_path_factory: pytest.TempPathFactory) -> None:
    """Hover, definition and completion answer from the last text that parsed: a cursor
    moved by an edit since then is carried back to the same word, and one in the new text
    is not looked up at a stale offset (a completion there raised IndexError)."""
    path = tmp_path_factory.mktemp("stale") / "planetary.gear"
    text = PLANETARY.read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    uri, _ = _open(client, path)
    await _diagnostics(client, uri, lambda ds: True)
    broken = "param broken = 1 +\n" + text
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=2, uri=uri),
        [types.TextDocumentContentChangeWholeDocument(text=broken)]))
    await _diagnostics(client, uri, lambda ds: any(d.severity == types.DiagnosticSeverity.Error for d in ds))
    on_sun = _position(broken, "gear    sun", skip=len("gear    "))
    hover = await client.text_document_hover_async(types.HoverParams(types.TextDocumentIdentifier(uri), on_sun))
    assert _hover_text(hover).startswith("**gear** `sun`")
    where = await client.text_document_definition_async(types.DefinitionParams(
        types.TextDocumentIdentifier(uri), on_sun))
    assert where.range.start.line == text[:text.index("gear    sun")].count("\n")   # the old text's line
    grown = text + "\n// a comment long enough to reach past the old text\ntrain u {\n    brake B : gs.\n"
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=3, uri=uri),
        [types.TextDocumentContentChangeWholeDocument(text=grown)]))
    items = await client.text_document_completion_async(types.CompletionParams(
        types.TextDocumentIdentifier(uri), _position(grown, "gs.", skip=3)))
    assert isinstance(items, types.CompletionList)
    client.text_document_did_close(types.DidCloseTextDocumentParams(types.TextDocumentIdentifier(uri)))


async def test_a_document_never_opened_and_not_on_disk_gets_empty_answers(client: LanguageClient,
                                                                          tmp_path_factory: pytest.TempPathFactory) -> None:
    """Completion and formatting of such a URI answered with a FileNotFoundError traceback."""
    uri = (tmp_path_factory.mktemp("gone") / "nope.gear").as_uri()
    items = await client.text_document_completion_async(types.CompletionParams(
        types.TextDocumentIdentifier(uri), types.Position(0, 0)))
    assert list(items.items) == []
    edits = await client.text_document_formatting_async(types.DocumentFormattingParams(
        types.TextDocumentIdentifier(uri), types.FormattingOptions(4, True)))
    assert edits is None


async def test_document_symbols_outline_the_file(client: LanguageClient) -> None:
    uri, _ = _open(client, PLANETARY)
    symbols = await client.text_document_document_symbol_async(types.DocumentSymbolParams(
        types.TextDocumentIdentifier(uri)))
    names = [s.name for s in symbols]
    assert names == ["std.tooth_systems.iso53", "Ns", "Np", "n", "egt"]
    (train,) = [s for s in symbols if s.name == "egt"]
    assert [c.name for c in train.children] == ["frame", "sun", "arm", "planet", "annulus"]
    assert [c.detail for c in train.children] == ["ground", "gear", "carrier", "gear", "ring"]


async def test_formatting_gives_the_canonical_layout(client: LanguageClient,
                                                     tmp_path_factory: pytest.TempPathFactory) -> None:
    folder = tmp_path_factory.mktemp("fmt")
    path = folder / "messy.gear"
    messy = "param Ns=30   // sun\ntrain t{ground frame\n gear   sun (teeth=Ns)\nrevolute sun->frame}\n"
    path.write_text(messy, encoding="utf-8")
    uri, _ = _open(client, path)
    edits = await client.text_document_formatting_async(types.DocumentFormattingParams(
        types.TextDocumentIdentifier(uri), types.FormattingOptions(tab_size=4, insert_spaces=True)))
    (edit,) = edits
    assert edit.range.start == types.Position(0, 0) and edit.range.end == types.Position(4, 0)
    formatted = edit.new_text
    assert formatted != messy and "// sun" in formatted
    assert strip_spans(parse(SourceFile.from_text(formatted))) == strip_spans(parse(SourceFile.from_text(messy)))
    assert format_source(formatted) == formatted
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=2, uri=uri),
        [types.TextDocumentContentChangeWholeDocument(text=formatted)]))
    again = await client.text_document_formatting_async(types.DocumentFormattingParams(
        types.TextDocumentIdentifier(uri), types.FormattingOptions(tab_size=4, insert_spaces=True)))
    assert again is not None and len(again) == 0, "already canonical: no edit"


async def test_an_edit_to_an_imported_buffer_reaches_the_importer(client: LanguageClient,
                                                                 tmp_path_factory: pytest.TempPathFactory) -> None:
    folder = tmp_path_factory.mktemp("imports")
    lib = folder / "teeth.gear"
    lib.write_text('param Ns = 30 "sun teeth"\nparam Np = 21 "planet teeth"\n', encoding="utf-8")
    main = folder / "main.gear"
    text = PLANETARY.read_text(encoding="utf-8").replace(
        'param Ns = 30 "sun teeth"\nparam Np = 21 "planet teeth"\n', "import teeth\n")
    assert "import teeth" in text
    main.write_text(text, encoding="utf-8")
    main_uri, _ = _open(client, main)
    await _diagnostics(client, main_uri, lambda ds: any(d.code == "tip-interference" for d in ds))
    lib_uri, lib_text = _open(client, lib)
    broken = lib_text.replace("param Np = 21", "param Np = ")
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=2, uri=lib_uri),
        [types.TextDocumentContentChangeWholeDocument(text=broken)]))
    found = await _diagnostics(client, main_uri, lambda ds: any(
        d.severity == types.DiagnosticSeverity.Error for d in ds))
    error = next(d for d in found if d.severity == types.DiagnosticSeverity.Error)
    (syntax,) = gearlang.compile(broken).diagnostics
    assert error.code == syntax.code
    assert error.range.start == _position(text, "import teeth"), "shown on the import"
    assert f"teeth.gear:{syntax.span.line}:{syntax.span.column}:" in error.message
    # an unsaved fix of the imported file with other planets: the syntax error is gone and
    # the requirement ratio(sun -> arm, held = [annulus]) == 5/17 now fails, for with
    # N_p = 18 the ring has 30 + 36 = 66 teeth and g = N_s / (N_s + N_r) = 30/96 = 5/16
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(version=3, uri=lib_uri),
        [types.TextDocumentContentChangeWholeDocument(text=lib_text.replace("Np = 21", "Np = 18"))]))
    found = await _diagnostics(client, main_uri, lambda ds: any(d.code == "requirement-failed" for d in ds))
    assert "syntax-error" not in [d.code for d in found]
    failed = next(d for d in found if d.code == "requirement-failed")
    assert "5/16" in failed.message and failed.range.start == _position(text, "require ratio")
    hover = _hover_text(await client.text_document_hover_async(types.HoverParams(
        types.TextDocumentIdentifier(main_uri), _position(text, "planet  (teeth", skip=2))))
    assert "teeth 18" in hover
    # closing the imported buffer unsaved brings back its file on disk (N_p = 21: 5/17
    # holds again): the importer must be answered again, not left with the buffer's failure
    client.text_document_did_close(types.DidCloseTextDocumentParams(types.TextDocumentIdentifier(lib_uri)))
    found = await _diagnostics(client, main_uri, lambda ds: any(d.code == "tip-interference" for d in ds)
                               and not any(d.code == "requirement-failed" for d in ds))
    assert all(d.severity != types.DiagnosticSeverity.Error for d in found)


@pytest.mark.asyncio(loop_scope="function")
async def test_without_pygls_the_command_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    import importlib.util

    from gearlang.cli import main

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pygls" else real(name, *a))
    assert main(["lsp"]) == 2
    assert "pip install 'pygls>=2'" in capsys.readouterr().err
