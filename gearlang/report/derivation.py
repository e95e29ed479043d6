"""The derivation: an ordered list of sections of steps, printed by every renderer.

A step is prose, a sympy relation with the seed's equation number ("Eq. 1.23c") and the
spans it came from, or a table whose cells are sympy objects or text. The builders
(`gearlang.report.sections.train`) turn an `AnalysisResult` into a `Derivation`; the renderers
(text, Markdown, LaTeX, HTML) only lay it out, so every format shows the same numbers.
"""

from __future__ import annotations

from dataclasses import field
from typing import Callable, Iterator, Sequence, Union

import sympy

from gearlang.records import dataclass
from gearlang.report.names import Name
from gearlang.source import Span

Cell = Union[str, Name, sympy.Basic, int, float, None]
"""A table cell: text (identifiers in backticks), a quantity's symbol (`Name`), a sympy
object, a number, or empty."""


@dataclass(frozen=True, slots=True)
class Prose:
    """A sentence or two of explanation; identifiers go in backticks."""

    text: str


@dataclass(frozen=True, slots=True)
class Relation:
    """A displayed relation: a sympy `Eq` (or an expression, meaning expr = 0 unless
    `lhs` names it), with the equation it implements and where it came from."""

    math: sympy.Basic
    equation: str | None = None
    """The seed's equation number, e.g. "Eq. 1.23c"."""
    label: str | None = None
    """A short lead-in naming the relation, e.g. "mesh `sun--planet`"."""
    spans: tuple[Span, ...] = ()
    """The declarations the relation was written from."""

    @property
    def eq(self) -> sympy.Basic:
        """The relation as an `Eq`: a bare expression is read as expr = 0."""
        if isinstance(self.math, (sympy.Equality, sympy.core.relational.Relational)):
            return self.math
        return sympy.Eq(self.math, 0, evaluate=False)


@dataclass(frozen=True, slots=True)
class Table:
    """A table: a header row and rows of cells; `caption` may cite a table of the seed."""

    header: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...]
    caption: str | None = None

    def __post_init__(self) -> None:
        for row in self.rows:
            if len(row) != len(self.header):
                raise ValueError(f"table row has {len(row)} cells, header has {len(self.header)}")


Step = Union[Prose, Relation, Table]


@dataclass(slots=True)
class Section:
    """One titled part of the report (the graph, mobility, closure, ...)."""

    title: str
    steps: list[Step] = field(default_factory=list)
    key: str = ""
    """A stable identifier for the section ("mobility"), used as an HTML/LaTeX anchor."""

    def prose(self, text: str) -> "Section":
        self.steps.append(Prose(text))
        return self

    def relation(self, math: sympy.Basic, equation: str | None = None, label: str | None = None,
                 spans: Sequence[Span | None] = ()) -> "Section":
        kept = tuple(s for s in spans if s is not None and s.file != "<builtin>")
        self.steps.append(Relation(math, equation, label, kept))
        return self

    def table(self, header: Sequence[str], rows: Sequence[Sequence[Cell]],
              caption: str | None = None) -> "Section":
        self.steps.append(Table(tuple(header), tuple(tuple(r) for r in rows), caption))
        return self

    def __bool__(self) -> bool:
        return bool(self.steps)


@dataclass(slots=True)
class Derivation:
    """A whole report: a title, the conventions line, and the sections in reading order."""

    title: str
    sections: list[Section] = field(default_factory=list)
    symbols: dict[sympy.Symbol, tuple[str, str]] = field(default_factory=dict)
    """Display names of speed/torque symbols: `w_sun` -> ("omega", "sun") for the math
    printers (the text and JSON forms keep the `w_sun` spelling)."""
    figures: list[Callable[[], list[tuple[str, str]]]] = field(default_factory=list)
    """Per train, a function giving its diagrams as (caption, inline SVG), called by the
    HTML renderer only (gearlang.report.diagrams)."""

    def add(self, section: Section) -> None:
        """Append a section; empty ones are dropped (absent data is never faked)."""
        if section.steps:
            self.sections.append(section)

    def __iter__(self) -> Iterator[Section]:
        return iter(self.sections)

    def section(self, key: str) -> Section:
        for section in self.sections:
            if section.key == key:
                return section
        raise KeyError(key)

    def relations(self) -> Iterator[Relation]:
        for section in self.sections:
            for step in section.steps:
                if isinstance(step, Relation):
                    yield step
