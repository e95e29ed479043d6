"""The derivation as Markdown: pipe tables, relations as `$...$` LaTeX (sympy.latex)."""

from __future__ import annotations

import re

import sympy

from gearlang.report.derivation import Cell, Derivation, Prose, Relation, Table
from gearlang.report.names import Name, name_latex
from gearlang.report.printing import (as_expr, SymbolNames, float_text, latex_math, prose_minus,
                                      where)


def _cell(cell: Cell, symbols: SymbolNames) -> str:
    if cell is None:
        return "–"
    if isinstance(cell, Name):
        return f"${name_latex(cell)}$"
    if isinstance(cell, bool):
        return "yes" if cell else "no"
    if isinstance(cell, float):
        return prose_minus(float_text(cell))
    if isinstance(cell, (sympy.Basic, int)):
        return f"${latex_math(as_expr(cell), symbols)}$".replace("|", r"\vert ")
    return prose(str(cell))


_SPECIAL = re.compile(r"([*<|$\\])")


def prose(text: str) -> str:
    """Prose for Markdown: `code` kept, `*`, `<`, `|` and `$` outside it escaped so that
    products like 2*Np*3 stay literal instead of turning into emphasis or math."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for part in parts:
        if part.startswith("`") and part.endswith("`") and len(part) >= 2:
            out.append(part)
        else:
            out.append(_SPECIAL.sub(r"\\\1", prose_minus(part)))
    return "".join(out)


def _where(step: Relation) -> str:
    return ", ".join(f"`{w}`" for w in where(step.spans))


def _plain(title: str) -> str:
    """A title's text outside its code spans with `&`, `<`, `>` escaped: a file named
    `we&ird <n>.gear` must not read as an HTML tag (Markdown passes raw HTML through)."""
    parts = title.split("`")
    return "`".join(p if i % 2 else p.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
                    for i, p in enumerate(parts))


def render_md(derivation: Derivation) -> str:
    """GitHub-flavoured Markdown with `$...$` math."""
    symbols = derivation.symbols
    out = [f"# {_plain(derivation.title)}", ""]
    for number, section in enumerate(derivation.sections, 1):
        out += [f"## {number}. {section.title}", ""]
        for step in section.steps:
            if isinstance(step, Prose):
                out.append(prose(step.text))
            elif isinstance(step, Relation):
                lead = f"{prose(step.label)}: " if step.label else ""
                tags = "; ".join(t for t in (step.equation, _where(step)) if t)
                out.append(f"- {lead}${latex_math(step.eq, symbols)}$"
                           + (f" — ({tags})" if tags else ""))
            elif isinstance(step, Table):
                if step.caption:
                    out += [f"*{step.caption}*", ""]
                out.append("| " + " | ".join(h.replace("|", r"\|") for h in step.header) + " |")
                out.append("|" + "|".join("---" for _ in step.header) + "|")
                out.extend("| " + " | ".join(_cell(c, symbols) for c in row) + " |"
                           for row in step.rows)
            out.append("")
    return "\n".join(out).rstrip() + "\n"
