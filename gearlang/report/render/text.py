"""The derivation as terminal text: plain when piped, rich colour and boxes on a terminal."""

from __future__ import annotations

import io
import textwrap

from gearlang.report.derivation import Derivation, Prose, Relation, Section, Table
from gearlang.report.printing import cell_text, text_math, where

WIDTH = 92


def _where(step: Relation) -> str:
    return ", ".join(where(step.spans))


def _relation_lines(step: Relation) -> list[str]:
    lines = []
    if step.label:
        lines.append(textwrap.fill(step.label + ":", WIDTH, initial_indent="  ",
                                   subsequent_indent="  "))
    body = "      " + text_math(step.eq)
    tags = [t for t in (step.equation, _where(step)) if t]
    tag = "   (" + "; ".join(tags) + ")" if tags else ""
    if len(body) + len(tag) > WIDTH and tag:
        lines.extend([body, "      " + tag.strip()])
    else:
        lines.append(body + tag)
    return lines


CELL_WIDTH = 56
"""Cells wider than this wrap onto more lines, so tables stay near the page width."""


def _escape(text: str) -> str:
    """A cell's text with each `|` written `\\|`, as the Markdown report does: a `|` of the
    text (a description, a file name) never reads as a column rule."""
    return text.replace("|", "\\|")


def _wrap(text: str) -> list[str]:
    """A cell's lines, wrapped at CELL_WIDTH (before escaping, so no escape is split)."""
    if len(text) <= CELL_WIDTH:
        return [_escape(text)]
    lines = textwrap.wrap(text, CELL_WIDTH, break_long_words=True, break_on_hyphens=False) or [""]
    return [_escape(line) for line in lines]


def _table_lines(table: Table) -> list[str]:
    cells = [[_wrap(cell_text(c)) for c in row] for row in table.rows]
    header = [_escape(h) for h in table.header]
    widths = [max([len(h)] + [len(line) for r in cells for line in r[i]])
              for i, h in enumerate(header)]

    def line(items: list[str]) -> str:
        return "  | " + " | ".join(t.ljust(w) for t, w in zip(items, widths)) + " |"

    rule = "  |" + "|".join("-" * (w + 2) for w in widths) + "|"
    out = []
    if table.caption:
        out.append("  " + table.caption)
    out.append(line(header))
    out.append(rule)
    for row in cells:
        height = max(len(c) for c in row)
        for k in range(height):
            out.append(line([c[k] if k < len(c) else "" for c in row]))
    return out


def _section_lines(number: int, section: Section) -> list[str]:
    head = f"{number}. {section.title}"
    out = [head, "-" * len(head)]
    for step in section.steps:
        if isinstance(step, Prose):
            out.append(textwrap.fill(step.text, WIDTH))
        elif isinstance(step, Relation):
            out.extend(_relation_lines(step))
        elif isinstance(step, Table):
            out.extend(_table_lines(step))
        out.append("")
    return out


def render_text(derivation: Derivation) -> str:
    """Plain text, stable for golden files and pipes."""
    out = [derivation.title, "=" * min(len(derivation.title), WIDTH), ""]
    for number, section in enumerate(derivation.sections, 1):
        out.extend(_section_lines(number, section))
    return "\n".join(out).rstrip() + "\n"


def render_rich(derivation: Derivation, width: int | None = None) -> str:
    """The same content for a terminal: bold headings, boxed tables, coloured tags."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table as RichTable

    buffer = io.StringIO()
    console = Console(file=buffer, force_terminal=True, width=width or WIDTH + 8,
                      highlight=False, soft_wrap=False)
    console.print(f"[bold underline]{escape(derivation.title)}[/]")
    console.print()
    for number, section in enumerate(derivation.sections, 1):
        console.print(f"[bold cyan]{number}. {escape(section.title)}[/]")
        for step in section.steps:
            if isinstance(step, Prose):
                console.print(escape(step.text))
            elif isinstance(step, Relation):
                if step.label:
                    console.print(f"  [dim]{escape(step.label)}:[/]")
                tags = "; ".join(t for t in (step.equation, _where(step)) if t)
                console.print(f"      [bold]{escape(text_math(step.eq))}[/]"
                              + (f"   [green]({escape(tags)})[/]" if tags else ""))
            elif isinstance(step, Table):
                table = RichTable(title=step.caption, title_justify="left")
                for head in step.header:
                    table.add_column(escape(head))
                for row in step.rows:
                    table.add_row(*[escape(cell_text(c)) for c in row])
                console.print(table)
            console.print()
    return buffer.getvalue()
