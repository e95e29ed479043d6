"""Source text and spans: every diagnostic and model object points back here."""

from __future__ import annotations

import bisect
import re
from dataclasses import field
from pathlib import Path

from gearlang.records import dataclass


_LONE_CR = re.compile(r"\r(?!\n)")


@dataclass(frozen=True, slots=True)
class SourceFile:
    """One loaded `.gear` text; `path` is as the user gave it (or `<string>`)."""

    path: str
    text: str
    _line_starts: tuple[int, ...] = field(default=(), repr=False, compare=False)
    bom: bool = False
    """The text opened with a byte-order mark: it stays as the blank at offset 0, so offsets
    are those of the text as given (an editor's buffer, the LSP), but it is no column: line
    1's columns and text are those of the same file read from disk (utf-8-sig drops it)."""

    @staticmethod
    def from_text(text: str, path: str = "<string>") -> "SourceFile":
        """A lone `\r` (classic Mac OS line ends) is a line break, as for editors and the
        LSP; it becomes `\n`, one character for one, so offsets and columns do not move.
        A byte-order mark opening the text (read by hand with encoding="utf-8", or an editor's
        buffer) is blank space, and no column (`bom`), as when gearlang reads the file itself
        (utf-8-sig)."""
        text = _LONE_CR.sub("\n", text)
        bom = text.startswith("\ufeff")
        if bom:
            text = " " + text[1:]
        starts = [0]
        for index, char in enumerate(text):
            if char == "\n":
                starts.append(index + 1)
        return SourceFile(path, text, tuple(starts), bom)

    @staticmethod
    def read(path: Path | str, display: str | None = None) -> "SourceFile":
        """Read UTF-8 text; callers turn OSError/UnicodeError into diagnostics."""
        raw = Path(path).read_bytes()
        if b"\x00" in raw:
            raise UnicodeError("binary file (contains NUL bytes)")
        return SourceFile.from_text(raw.decode("utf-8-sig"), display or str(path))   # a BOM: not text

    def line_col(self, offset: int) -> tuple[int, int]:
        """1-based line and column (in characters) of an offset."""
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self._line_starts, offset) - 1
        column = offset - self._line_starts[line] + 1
        return line + 1, column - 1 if self.bom and line == 0 and offset > 0 else column

    def line_text(self, line: int) -> str:
        """The text of a 1-based line, without its newline (nor a byte-order mark)."""
        text = self.raw_line(line)
        return text[1:] if self.bom and line == 1 else text

    def raw_line(self, line: int) -> str:
        """The text of a 1-based line as given, a byte-order mark kept as its blank."""
        if line < 1 or line > len(self._line_starts):
            return ""
        start = self._line_starts[line - 1]
        end = self.text.find("\n", start)
        return self.text[start : end if end >= 0 else len(self.text)].rstrip("\r")

    @property
    def original(self) -> str:
        """The text as given, its byte-order mark restored: what the caches key it by."""
        return "\ufeff" + self.text[1:] if self.bom else self.text

    def span(self, start: int, end: int) -> "Span":
        line, col = self.line_col(start)
        end_line, end_col = self.line_col(max(start, end))
        return Span(self, start, max(start, end), line, col, end_line, end_col)

    @property
    def line_count(self) -> int:
        return len(self._line_starts)


@dataclass(frozen=True, slots=True)
class Span:
    """A half-open character range [start, end) of one file, with 1-based line/col."""

    source: SourceFile = field(repr=False, compare=False, hash=False)
    start: int
    end: int
    line: int
    column: int
    end_line: int
    end_column: int

    @property
    def file(self) -> str:
        return self.source.path

    @property
    def text(self) -> str:
        return self.source.text[self.start : self.end]

    def to(self, other: "Span") -> "Span":
        """The span from the start of this one to the end of `other` (same file)."""
        return self.source.span(min(self.start, other.start), max(self.end, other.end))

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


def builtin_span() -> Span:
    """A span for facts that come from gearlang itself, not from a file."""
    return _BUILTIN.span(0, 0)


_BUILTIN = SourceFile.from_text("", "<builtin>")
