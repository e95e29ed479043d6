"""rustc-style rendering of diagnostics: header, `-->` location, source lines, carets."""

from __future__ import annotations

from typing import Iterable

from gearlang.diagnostics import Diagnostic, Label, Severity
from gearlang.source import Span

_COLOURS = {
    Severity.ERROR: "\x1b[1;31m",
    Severity.WARNING: "\x1b[1;33m",
    Severity.NOTE: "\x1b[1;36m",
}
_BLUE = "\x1b[1;34m"
_BOLD = "\x1b[1m"
_RESET = "\x1b[0m"


def render(diagnostic: Diagnostic, colour: bool = False) -> str:
    """One diagnostic as text; `colour` adds ANSI escapes (only for a terminal)."""

    def paint(text: str, style: str) -> str:
        return f"{style}{text}{_RESET}" if colour else text

    sev = diagnostic.severity
    head = paint(f"{sev.value}[{diagnostic.code}]", _COLOURS[sev])
    lines = [f"{head}{paint(': ' + diagnostic.message, _BOLD)}"]
    marks: list[tuple[Span, str, bool]] = []
    if diagnostic.span is not None:
        marks.append((diagnostic.span, diagnostic.label, True))
    marks.extend((l.span, l.message, False) for l in diagnostic.labels)
    same_file = [m for m in marks if diagnostic.span is None or m[0].file == diagnostic.span.file]
    other_file = [m for m in marks if m not in same_file]
    width = max([len(str(m[0].end_line)) for m in marks] + [1])
    pad = " " * width
    if diagnostic.span is not None:
        lines.append(f"{pad}{paint('-->', _BLUE)} {diagnostic.span}")
        lines.extend(_snippet(same_file, width, paint))
    for span, message, primary in other_file:
        lines.append(f"{pad}{paint('::', _BLUE)} {span}")
        lines.extend(_snippet([(span, message, primary)], width, paint))
    bar = paint("=", _BLUE)
    for text in diagnostic.notes:
        lines.append(f"{pad} {bar} note: {text}")
    if diagnostic.help:
        lines.append(f"{pad} {bar} help: {diagnostic.help}")
    return "\n".join(lines)


def _snippet(marks: list[tuple[Span, str, bool]], width: int, paint) -> list[str]:
    if not marks:
        return []
    gutter = paint(" " * width + " |", _BLUE)
    out = [gutter]
    by_line: dict[int, list[tuple[Span, str, bool]]] = {}
    for mark in marks:
        by_line.setdefault(mark[0].line, []).append(mark)
    previous = None
    for line_no in sorted(by_line):
        if previous is not None and line_no > previous + 1:
            out.append(paint("...", _BLUE))
        source = by_line[line_no][0][0].source
        text = source.line_text(line_no).replace("\t", " ")
        out.append(paint(f"{line_no:>{width}} |", _BLUE) + (" " + text if text else ""))
        for span, message, primary in sorted(by_line[line_no], key=lambda m: (not m[2], m[0].column)):
            start = span.column
            if span.end_line == span.line:
                length = max(1, span.end_column - span.column)
            else:
                length = max(1, len(text) - start + 1)
            char = "^" if primary else "-"
            style = _COLOURS[Severity.ERROR] if primary else _BLUE
            underline = " " * (start - 1) + paint(char * length, style)
            out.append(gutter + " " + underline + (f" {paint(message, style)}" if message else ""))
        previous = line_no
    out.append(gutter)
    return out


def render_all(diagnostics: Iterable[Diagnostic], colour: bool = False) -> str:
    """All diagnostics, then a summary line like rustc's."""
    items = list(diagnostics)
    blocks = [render(d, colour) for d in items]
    errors = sum(1 for d in items if d.severity is Severity.ERROR)
    warnings = sum(1 for d in items if d.severity is Severity.WARNING)
    summary = []
    if errors:
        summary.append(f"{errors} error{'s' if errors != 1 else ''}")
    if warnings:
        summary.append(f"{warnings} warning{'s' if warnings != 1 else ''}")
    if summary:
        blocks.append("gearlang: " + ", ".join(summary))
    return "\n\n".join(blocks) + ("\n" if blocks else "")


def labels(*pairs: tuple[Span | None, str]) -> tuple[Label, ...]:
    """Labels from (span, message) pairs, skipping missing spans."""
    return tuple(Label(span, message) for span, message in pairs if span is not None)
