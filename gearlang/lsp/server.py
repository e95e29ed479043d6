"""The language server: pygls over stdio, answering from one warm `gearlang.Session`.

Diagnostics come in two steps. On open and on every change the front end's diagnostics
(syntax, names, units, imports, elaboration: `Session.check`, a few tens of milliseconds
warm) are published at once; when the buffer has been still for `ANALYSIS_DELAY`
seconds, the analysis' (kinematics, constraints, pair geometry, requirements: what
`gearlang check` prints) replace them. An analysis already cached for the same content
is published at once. Hover, go to definition, completion, symbols and formatting read
the syntax trees and the model of the same session.

Analyses run on one thread of their own (`GearlangServer.analysed`), one at a time, so a
long one (seconds, for a noncircular pair) never holds up completion, hover of another
word, or the front end's answer to the next keystroke; the session's caches are locked
for it. Off the main thread the symbolic budget is kept by its cooperative checks only
(gearlang.analysis.deadline): one long sympy call there runs to its end, on that thread.
"""

from __future__ import annotations

import asyncio
import contextvars
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

from lsprotocol import types
from pygls.lsp.server import LanguageServer

from gearlang._version import __version__
from gearlang.analysis.result import AnalysisResult
from gearlang.diagnostics import Diagnostic, GearlangError, error
from gearlang.lsp import complete as completion
from gearlang.lsp.hover import describe
from gearlang.lsp.index import Definition, Resolver, enclosing, word_at
from gearlang.lsp.positions import (edit_start, lsp_diagnostic, offset, position, span_range,
                                    unchanged_offset, use_encoding)
from gearlang.lsp.symbols import document_symbols
from gearlang.semantics.imports import LoadedFile
from gearlang.session import Session, path_of
from gearlang.source import SourceFile
from gearlang.syntax import ast
from gearlang.syntax.format import format_source

ANALYSIS_DELAY = 0.3   # seconds of stillness before the (slower) analysis runs
_ORIGIN = types.Range(types.Position(0, 0), types.Position(0, 0))


def _uri(path: str) -> str:
    return Path(os.path.realpath(path)).as_uri()


class GearlangServer(LanguageServer):
    """pygls' server with a gearlang Session, the last good parse of each document and
    the analysis waiting to run for each."""

    def __init__(self, include_paths: tuple[Path, ...] = ()) -> None:
        super().__init__("gearlang", __version__,
                         text_document_sync_kind=types.TextDocumentSyncKind.Incremental)
        self.session = Session(include_paths)
        self.parsed: dict[str, list[LoadedFile]] = {}   # path -> files of its last good parse
        self.waiting: dict[str, asyncio.Task[None]] = {}
        self.opened: dict[str, str] = {}                 # path -> the client's URI of it
        self.imports: dict[str, set[str]] = {}           # path -> every file it has imported while open
        self.worker = ThreadPoolExecutor(1, thread_name_prefix="gearlang-analysis")

    # ------------------------------------------------------------ documents
    def text(self, uri: str) -> tuple[str, str, int | None]:
        """The document's real path, text and version."""
        doc = self.workspace.get_text_document(uri)
        return path_of(uri), doc.source, doc.version

    def readable(self, uri: str) -> bool:
        """Whether the document has a text: an open buffer, or a file pygls can read."""
        try:
            self.workspace.get_text_document(uri).source
        except (OSError, UnicodeError):
            return False
        return True

    def changed(self, uri: str) -> None:
        """A buffer opened or changed: publish what is known now, analyse when still; the
        same for every other open document that imports it (its answer changes too)."""
        path, text, _ = self.text(uri)
        self.session.update(uri, text)
        self.refresh(uri)
        self.opened[path] = uri
        self.refresh_importers(path)

    def refresh_importers(self, path: str) -> None:
        """Refresh the open documents that import `path`, or did while open: one whose import
        broke and was fixed again no longer lists it in its last good parse."""
        for other, seen in list(self.imports.items()):
            if other != path and other in self.opened and path in seen:
                self.refresh(self.opened[other])

    def refresh(self, uri: str) -> None:
        """Publish the document's diagnostics as they stand, and schedule its analysis."""
        path, _, version = self.text(uri)
        now = self.session.snapshot(path)
        if now.files:
            self.parsed[path] = now.files
            self.imports.setdefault(path, set()).update(os.path.realpath(f.source.path) for f in now.files[1:])
        cached = now.analysis
        self.publish(uri, cached.diagnostics if cached is not None else list(now.compilation.diagnostics))
        if cached is None:
            pending = self.waiting.pop(uri, None)
            if pending is not None:
                pending.cancel()
            self.waiting[uri] = asyncio.ensure_future(self.analyse_later(uri, version))

    async def analyse_later(self, uri: str, version: int | None) -> None:
        """Analyse the buffer once it has been still for ANALYSIS_DELAY seconds."""
        await asyncio.sleep(ANALYSIS_DELAY)
        path, _, now = self.text(uri)
        if now != version:
            return
        diagnostics = await self.off_loop(self.analysis_diagnostics, path)
        if self.text(uri)[2] != version:   # edited while it ran: the next analysis publishes
            return
        self.waiting.pop(uri, None)
        self.publish(uri, diagnostics)

    async def off_loop(self, function: Any, *args: Any) -> Any:
        """`function(*args)` on the analysis thread, the event loop free meanwhile."""
        context = contextvars.copy_context()   # the limits in force (gearlang.limits) go along
        return await asyncio.get_running_loop().run_in_executor(self.worker, context.run, function, *args)

    async def analysed(self, path: str) -> AnalysisResult:
        """The analysis of the file as it stands: from the cache, or made on the analysis
        thread (behind any analysis already running there)."""
        return await self.off_loop(self.session.analyze, path)

    def analysis_diagnostics(self, path: str) -> list[Diagnostic]:
        """`gearlang check`'s diagnostics; a failure of gearlang itself is `internal-error`."""
        try:
            return self.session.analyze(path).diagnostics
        except Exception as exc:  # noqa: BLE001 - a bug of ours: named as such, never hidden
            if os.environ.get("GEARLANG_DEBUG"):
                raise
            return list(self.session.check(path)) + [error(
                "internal-error", f"gearlang failed while analysing: {type(exc).__name__}: {exc}",
                None, help="this is a bug in gearlang, not in your file; please report it with "
                           "the file that triggers it (set GEARLANG_DEBUG=1 for the traceback)")]

    def publish(self, uri: str, diagnostics: list[Diagnostic]) -> None:
        path = path_of(uri)
        ranges = self.import_ranges(path)
        items = [lsp_diagnostic(d, path, uri, self.shown_at(d, path, ranges)) for d in diagnostics]
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri, items))

    def shown_at(self, d: Diagnostic, path: str, ranges: dict[str, types.Range]) -> types.Range:
        """Where a finding outside the document is shown: on the import that brings its
        file in (found by the import's resolution, or, for a file that no longer parses,
        by its name), else at the top of the document."""
        if d.span is None or d.span.file.startswith("<"):
            return _ORIGIN
        real = os.path.realpath(d.span.file)
        if real in ranges:
            return ranges[real]
        files = self.parsed.get(path)
        stem = Path(real).stem
        for decl in (x for x in files[0].tree.decls if isinstance(x, ast.ImportDecl)) if files else ():
            if decl.path[-1].text == stem:
                return span_range(decl.span)
        return _ORIGIN

    def import_ranges(self, path: str) -> dict[str, types.Range]:
        """For each file the document imports, directly or not, the range of the import
        that brings it in."""
        files = self.parsed.get(path)
        out: dict[str, types.Range] = {}
        if not files:
            return out
        for decl, target in files[0].imports:
            stack = [target]
            while stack:
                loaded = stack.pop()
                key = os.path.realpath(loaded.source.path)
                if key not in out:
                    out[key] = span_range(decl.span)
                    stack.extend(t for _, t in loaded.imports)
        return out

    def resolver(self, uri: str) -> Resolver | None:
        files = self.parsed.get(path_of(uri))
        return Resolver(files[0], files) if files else None


def build(include_paths: tuple[Path, ...] = ()) -> GearlangServer:
    """The server with every feature registered (`gearlang lsp` starts it on stdio)."""
    server = GearlangServer(include_paths)

    @server.feature(types.INITIALIZE)
    def initialize(ls: GearlangServer, params: types.InitializeParams) -> None:
        use_encoding(ls.workspace.position_encoding)   # pygls chose it from the client's list

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: GearlangServer, params: types.DidOpenTextDocumentParams) -> None:
        ls.changed(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(ls: GearlangServer, params: types.DidChangeTextDocumentParams) -> None:
        ls.changed(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    def did_save(ls: GearlangServer, params: types.DidSaveTextDocumentParams) -> None:
        ls.changed(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: GearlangServer, params: types.DidCloseTextDocumentParams) -> None:
        uri = params.text_document.uri
        ls.session.update(uri, None)   # the file on disk again, for whatever imports it
        ls.parsed.pop(path_of(uri), None)
        ls.opened.pop(path_of(uri), None)
        ls.imports.pop(path_of(uri), None)
        pending = ls.waiting.pop(uri, None)
        if pending is not None:
            pending.cancel()
        ls.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri, []))
        ls.refresh_importers(path_of(uri))

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    async def hover(ls: GearlangServer, params: types.HoverParams) -> types.Hover | None:
        found = _at(ls, params.text_document.uri, params.position)
        if found is None:
            return None
        resolver, at, parts, index, start = found
        target = resolver.import_at(at)
        if target is not None:
            return types.Hover(types.MarkupContent(types.MarkupKind.Markdown,
                                                   f"**import** `{target.source.path}`"))
        definition = resolver.lookup(parts[: index + 1], at)
        if not isinstance(definition, Definition):
            return None
        path = path_of(params.text_document.uri)
        block = enclosing(resolver.root, at)
        train = block.name.text if block is not None and type(block).__name__ == "TrainDecl" else None
        model = ls.session.compile(path).model
        result = await ls.analysed(path) if definition.kind != "param" else None
        text = describe(definition, ".".join(parts[: index + 1]), train, model, result)
        source = resolver.root.source
        first = start + sum(len(p) + 1 for p in parts[:index])
        word = types.Range(position(source, first), position(source, first + len(parts[index])))
        return types.Hover(types.MarkupContent(types.MarkupKind.Markdown, text), word)

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    def definition(ls: GearlangServer, params: types.DefinitionParams) -> types.Location | None:
        found = _at(ls, params.text_document.uri, params.position)
        if found is None:
            return None
        resolver, at, parts, index, _ = found
        target = resolver.import_at(at)
        if target is not None:
            return types.Location(_uri(target.source.path), _ORIGIN)
        where = resolver.lookup(parts[: index + 1], at)
        if isinstance(where, LoadedFile):
            return types.Location(_uri(where.source.path), _ORIGIN)
        if isinstance(where, Definition):
            return types.Location(_uri(where.file.source.path), span_range(where.span))
        return None

    @server.feature(types.TEXT_DOCUMENT_COMPLETION,
                    types.CompletionOptions(trigger_characters=[".", "(", " "]))
    def complete(ls: GearlangServer, params: types.CompletionParams) -> types.CompletionList:
        if not ls.readable(params.text_document.uri):
            return types.CompletionList(False, [])   # never opened and not on disk
        resolver = ls.resolver(params.text_document.uri)
        _, text, _ = ls.text(params.text_document.uri)
        source = SourceFile.from_text(text)
        at = offset(source, params.position)
        if resolver is None:   # never parsed: keywords only
            resolver = Resolver(LoadedFile(source, _EMPTY, None), [])
        parsed = resolver.root.source.text
        if parsed != source.text:   # names are looked up in the last text that parsed: at
            # the cursor's place there, or where the edit that broke the parse begins
            where = unchanged_offset(parsed, source.text, at)
            return types.CompletionList(False, completion.complete(
                resolver, source.text, at, edit_start(parsed, source.text) if where is None else where))
        return types.CompletionList(False, completion.complete(resolver, source.text, at))

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    def symbols(ls: GearlangServer, params: types.DocumentSymbolParams) -> list[types.DocumentSymbol]:
        resolver = ls.resolver(params.text_document.uri)
        return document_symbols(resolver.root) if resolver is not None else []

    @server.feature(types.TEXT_DOCUMENT_FORMATTING)
    def formatting(ls: GearlangServer, params: types.DocumentFormattingParams) -> list[types.TextEdit] | None:
        if not ls.readable(params.text_document.uri):
            return None   # never opened and not on disk
        path, text, _ = ls.text(params.text_document.uri)
        try:
            formatted = format_source(text, path)
        except GearlangError:
            return None   # a syntax error: its diagnostic is already shown
        if formatted == text:
            return []
        source = SourceFile.from_text(text)
        whole = types.Range(types.Position(0, 0), position(source, len(text)))
        return [types.TextEdit(whole, formatted)]

    return server


def _empty_tree() -> Any:
    source = SourceFile.from_text("")
    return ast.File((), source.span(0, 0))


_EMPTY = _empty_tree()


def _at(ls: GearlangServer, uri: str, at: types.Position) -> tuple[Resolver, int, list[str], int, int] | None:
    """The resolver and the dotted name under an LSP position, in the last good parse: a
    cursor in text edited since then is carried back to that text, or gets no answer."""
    resolver = ls.resolver(uri)
    if resolver is None:
        return None
    source = resolver.root.source
    _, text, _ = ls.text(uri)
    now = SourceFile.from_text(text)
    cursor = offset(now, at)
    where = unchanged_offset(source.text, now.text, cursor)
    if where is None:
        return None
    found = word_at(source.text, where)
    if found is None or found[0] != (word_at(now.text, cursor) or [None])[0]:
        return None
    parts, index, start = found
    return resolver, where, parts, index, start


def serve(include_paths: tuple[Path, ...] = ()) -> None:
    """Run the server on standard input and output until the client exits."""
    build(include_paths).start_io()


__all__ = ["ANALYSIS_DELAY", "GearlangServer", "build", "serve"]
