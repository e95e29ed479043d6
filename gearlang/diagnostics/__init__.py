"""Diagnostics: stable codes, spans, help lines; rendered rustc-style or as JSON.

Users' mistakes become `Diagnostic`s (collected in a `Diagnostics` bag, or raised
inside a `GearlangError`); gearlang's own bugs are `InternalError`s.
"""

from __future__ import annotations

from gearlang.limits import current
import difflib
from dataclasses import field
from enum import Enum
from typing import Iterable, Iterator

from gearlang.records import dataclass
from gearlang.source import Span


class Severity(str, Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True, slots=True)
class Label:
    """A secondary place involved in a diagnostic, with a short message."""

    span: Span
    message: str = ""


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One finding: `code` is stable kebab-case; `span` is the primary place."""

    code: str
    severity: Severity
    message: str
    span: Span | None
    label: str = ""
    labels: tuple[Label, ...] = ()
    notes: tuple[str, ...] = ()
    help: str | None = None

    def located(self) -> str:
        """`file:line:col: severity[code]: message`, one line (the Python API's messages)."""
        where = f"{self.span.file}:{self.span.line}:{self.span.column}: " if self.span else ""
        return f"{where}{self.severity.value}[{self.code}]: {self.message}"

    def to_json(self) -> dict[str, object]:
        data: dict[str, object] = {
            "code": self.code,
            "severity": self.severity.value,
            "message": self.message,
            "file": self.span.file if self.span else None,
            "line": self.span.line if self.span else None,
            "column": self.span.column if self.span else None,
            "end_line": self.span.end_line if self.span else None,
            "end_column": self.span.end_column if self.span else None,
        }
        if self.labels:
            data["labels"] = [
                {"message": l.message, "file": l.span.file, "line": l.span.line,
                 "column": l.span.column, "end_line": l.span.end_line,
                 "end_column": l.span.end_column}
                for l in self.labels
            ]
        if self.notes:
            data["notes"] = list(self.notes)
        if self.help:
            data["help"] = self.help
        return data


def error(code: str, message: str, span: Span | None, *, label: str = "",
          labels: Iterable[Label] = (), notes: Iterable[str] = (),
          help: str | None = None) -> Diagnostic:
    return Diagnostic(code, Severity.ERROR, message, span, label, tuple(labels), tuple(notes), help)


def warning(code: str, message: str, span: Span | None, *, label: str = "",
            labels: Iterable[Label] = (), notes: Iterable[str] = (),
            help: str | None = None) -> Diagnostic:
    return Diagnostic(code, Severity.WARNING, message, span, label, tuple(labels), tuple(notes), help)


def note(code: str, message: str, span: Span | None, *, label: str = "",
         labels: Iterable[Label] = (), notes: Iterable[str] = (),
         help: str | None = None) -> Diagnostic:
    return Diagnostic(code, Severity.NOTE, message, span, label, tuple(labels), tuple(notes), help)


class GearlangError(Exception):
    """The user's input cannot go on; carries the diagnostics that say why."""

    def __init__(self, diagnostics: Iterable[Diagnostic]):
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        first = self.diagnostics[0] if self.diagnostics else None
        more = len(self.diagnostics) - 1
        super().__init__(first.located() + (f" (and {more} more: see .diagnostics)" if more > 0 else "")
                         if first else "gearlang error")

    def __reduce__(self) -> tuple[type["GearlangError"], tuple[tuple[Diagnostic, ...]]]:
        """Pickled (and copied) by its diagnostics, so that a worker process's error is
        raised again whole in the parent (multiprocessing, concurrent.futures)."""
        return (type(self), (self.diagnostics,))


class InternalError(Exception):
    """A bug in gearlang, never the user's fault; reported with a request to file it."""


@dataclass
class Diagnostics:
    """An ordered bag of diagnostics; one per cause, errors counted, capped by limits.errors."""

    items: list[Diagnostic] = field(default_factory=list)
    dropped: int = 0
    _keys: dict[tuple, Diagnostic] = field(default_factory=dict, repr=False)

    def add(self, diagnostic: Diagnostic) -> Diagnostic:
        key = (diagnostic.code, diagnostic.span.file if diagnostic.span else None,
               diagnostic.span.start if diagnostic.span else None, diagnostic.message)
        if key in self._keys:
            return self._keys[key]
        if diagnostic.severity is Severity.ERROR and self.error_count >= current().errors:
            self.dropped += 1
            if self.dropped == 1:
                self.items.append(Diagnostic(
                    "too-many-errors", Severity.NOTE,
                    f"stopped listing errors after {current().errors}", diagnostic.span,
                    help="fix the errors above first; many often share one cause"))
            return diagnostic
        self._keys[key] = diagnostic
        self.items.append(diagnostic)
        if diagnostic.severity is Severity.ERROR:
            self._errors += 1
        return diagnostic

    _errors: int = field(default=0, repr=False)

    def extend(self, diagnostics: Iterable[Diagnostic]) -> None:
        for diagnostic in diagnostics:
            self.add(diagnostic)

    @property
    def saturated(self) -> bool:
        """True once the error limit is reached: callers may skip costly help text."""
        return self._errors >= current().errors

    @property
    def has_errors(self) -> bool:
        return any(d.severity is Severity.ERROR for d in self.items)

    @property
    def error_count(self) -> int:
        return self._errors

    @property
    def warning_count(self) -> int:
        return sum(1 for d in self.items if d.severity is Severity.WARNING)

    def raise_if_errors(self) -> None:
        if self.has_errors:
            raise GearlangError(self.items)

    def __iter__(self) -> Iterator[Diagnostic]:
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)


class InstanceDiagnostics:
    """A view of a bag that labels each diagnostic with the component instances it came
    through (`set front = ...`), so an error inside a stdlib component points at the call."""

    def __init__(self, bag: "Diagnostics | InstanceDiagnostics", origin: tuple[Span, ...]):
        self.bag: Diagnostics = bag.bag if isinstance(bag, InstanceDiagnostics) else bag
        self.origin = origin

    def add(self, diagnostic: Diagnostic) -> Diagnostic:
        extra = tuple(Label(span, "in the component instance made here") for span in self.origin
                      if diagnostic.span is None or span.start != diagnostic.span.start
                      or span.file != diagnostic.span.file)
        if extra:
            diagnostic = Diagnostic(diagnostic.code, diagnostic.severity, diagnostic.message,
                                    diagnostic.span, diagnostic.label, diagnostic.labels + extra,
                                    diagnostic.notes, diagnostic.help)
        return self.bag.add(diagnostic)

    def extend(self, diagnostics: Iterable[Diagnostic]) -> None:
        for diagnostic in diagnostics:
            self.add(diagnostic)

    @property
    def saturated(self) -> bool:
        return self.bag.saturated

    @property
    def has_errors(self) -> bool:
        return self.bag.has_errors


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """A help line naming the closest known names, or None when nothing is close."""
    pool = list(candidates)
    if len(pool) > 500:  # a huge scope: a suggestion would cost more than it helps
        return None
    pool = sorted(set(pool))
    close = difflib.get_close_matches(name, pool, n=2, cutoff=0.6)
    if not close:
        return None
    return "did you mean " + " or ".join(f"`{c}`" for c in close) + "?"
