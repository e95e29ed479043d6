"""Between gearlang's spans (character offsets, 1-based line and column) and LSP positions.

LSP counts columns in UTF-16 code units by default; gearlang counts characters. The two
agree on ASCII text and differ on astral characters (an emoji in a comment), so every
conversion goes through the line's text.
"""

from __future__ import annotations

import os

from lsprotocol import types

from gearlang.diagnostics import Diagnostic, Severity
from gearlang.source import SourceFile, Span

SEVERITY = {Severity.ERROR: types.DiagnosticSeverity.Error,
            Severity.WARNING: types.DiagnosticSeverity.Warning}


_COUNTERS = {"utf-16": lambda text: len(text.encode("utf-16-le", "surrogatepass")) // 2,
             "utf-8": lambda text: len(text.encode("utf-8", "surrogatepass")),
             "utf-32": len}
_encoding = ["utf-16"]
"""The position encoding the server and its client agreed on at `initialize` (one server
process serves one client): UTF-16 unless the client offered another first."""


def use_encoding(name: str | None) -> None:
    """Count columns in `name` (utf-8, utf-16 or utf-32) from now on."""
    _encoding[0] = str(name) if str(name) in _COUNTERS else "utf-16"


def _units(text: str) -> int:
    """Code units of `text` in the agreed encoding."""
    return _COUNTERS[_encoding[0]](text)


def unchanged_offset(old: str, new: str, at: int) -> int | None:
    """The offset in `old` of the character at `at` in `new`, when the edit between them
    (one run of changed text, found as their common prefix and suffix) leaves it in place;
    None inside the changed run. Hover and definition answer from the last text that
    parsed, so a cursor in the new text must be carried back to it, or not answered."""
    if old == new:
        return at
    prefix = edit_start(old, new)
    limit = min(len(old), len(new))
    suffix = 0
    while suffix < limit - prefix and old[-1 - suffix] == new[-1 - suffix]:
        suffix += 1
    if at < prefix:
        return at
    if at >= len(new) - suffix:
        return at - len(new) + len(old)
    return None


def edit_start(old: str, new: str) -> int:
    """Where the edit between `old` and `new` starts, as an offset in both."""
    prefix = 0
    limit = min(len(old), len(new))
    while prefix < limit and old[prefix] == new[prefix]:
        prefix += 1
    return prefix


def _client_line(source: SourceFile, line: int) -> str:
    """A line as the client holds it: a byte-order mark opening the text is a character
    there (gearlang's columns leave it out, SourceFile.bom), counted in its own units."""
    text = source.raw_line(line)
    return "\ufeff" + text[1:] if source.bom and line == 1 else text


def position(source: SourceFile, offset: int) -> types.Position:
    """The LSP position of a character offset."""
    line = source.line_col(offset)[0]
    within = max(0, min(offset, len(source.text))) - _line_start(source, line)
    return types.Position(line - 1, _units(_client_line(source, line)[:within]))


def offset(source: SourceFile, at: types.Position) -> int:
    """The character offset of an LSP position (clamped to the text)."""
    line = min(max(at.line + 1, 1), source.line_count)
    text = _client_line(source, line)
    units = 0
    for index, char in enumerate(text):
        if units >= at.character:
            return _line_start(source, line) + index
        units += _units(char)
    return _line_start(source, line) + len(text)


def _line_start(source: SourceFile, line: int) -> int:
    return source._line_starts[line - 1]  # noqa: SLF001 - SourceFile's own table


def span_range(span: Span) -> types.Range:
    """The LSP range of a span."""
    return types.Range(position(span.source, span.start), position(span.source, span.end))


def same_file(span: Span | None, path: str) -> bool:
    """Whether a span lies in the file at real path `path` (spans name files as shown)."""
    return span is not None and not span.file.startswith("<") and os.path.realpath(span.file) == path


def lsp_diagnostic(d: Diagnostic, path: str, uri: str, fallback: types.Range) -> types.Diagnostic:
    """One gearlang diagnostic for the document at `path`: its span's range there; a
    finding elsewhere (an imported file) or with no place at `fallback`, saying where."""
    here = same_file(d.span, path)
    message = d.message
    if d.span is not None and not here:
        message = f"{d.span.file}:{d.span.line}:{d.span.column}: {message}"
    extra = ([d.label] if d.label else []) + [f"note: {n}" for n in d.notes]
    if d.help:
        extra.append(f"help: {d.help}")
    related = [types.DiagnosticRelatedInformation(types.Location(uri, span_range(label.span)),
                                                  label.message or d.message)
               for label in d.labels if same_file(label.span, path)]
    return types.Diagnostic(
        range=span_range(d.span) if here and d.span is not None else fallback,
        message="\n".join([message, *extra]),
        severity=SEVERITY.get(d.severity, types.DiagnosticSeverity.Information),
        code=d.code, source="gearlang", related_information=related or None)
