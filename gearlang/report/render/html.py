"""The derivation as one self-contained HTML page: inline CSS, presentation MathML,
no scripts, no network, no external assets. The markup is also well-formed XML."""

from __future__ import annotations

import html
import re

import sympy

from gearlang.report.derivation import Cell, Derivation, Prose, Relation, Table
from gearlang.report.names import Name, name_html
from gearlang.report.printing import (as_expr, SymbolNames, float_text, mathml_math,
                                      mathml_pieces, prose_minus, text_math, where)

STYLE = """
body { font-family: Georgia, 'Times New Roman', serif; max-width: 60rem; margin: 2rem auto;
       padding: 0 1rem; line-height: 1.45; color: #222; }
h1 { font-size: 1.6rem; border-bottom: 2px solid #444; padding-bottom: .3rem; }
h2 { font-size: 1.25rem; margin-top: 2rem; border-bottom: 1px solid #bbb; }
code { font-family: Menlo, Consolas, monospace; font-size: .9em; background: #f3f3f3;
       padding: 0 .2em; }
.relation { display: flex; flex-wrap: wrap; align-items: baseline; column-gap: 1.5rem;
            row-gap: .2rem; margin: .4rem 0 .4rem 1.5rem; }
.relation .label { color: #555; flex: 0 1 18rem; }
.relation > math { flex: 0 0 auto; margin: .25rem 0; }
.flow { display: flex; flex-wrap: wrap; align-items: baseline; column-gap: .3em; min-width: 0; }
.relation > .flow { flex: 1 1 24rem; margin: .25rem 0; }
td math { font-size: 1.1em; }
.relation .tag { color: #2a6; font-size: .9em; margin-left: auto; }
table { border-collapse: collapse; margin: .6rem 0 .6rem 1.5rem; }
.symbol sub { font-style: normal; }
th, td { border: 1px solid #bbb; padding: .2rem .6rem; text-align: left; }
th { background: #eee; }
nav .toc { columns: 2; font-size: .95em; margin: 0 0 1rem 0; }
nav a { color: #235; text-decoration: none; }
figure.diagram { margin: 1rem 0 1rem 1.5rem; }
figure.diagram svg { max-width: 100%; height: auto; }
figcaption { font-style: italic; color: #444; }
caption { caption-side: top; text-align: left; font-style: italic; padding-bottom: .2rem; }
"""


def inline(text: str) -> str:
    """Escaped prose with `identifiers` as <code>."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for part in parts:
        if part.startswith("`") and part.endswith("`") and len(part) >= 2:
            out.append(f"<code>{html.escape(part[1:-1])}</code>")
        else:
            out.append(html.escape(prose_minus(part)).replace("-&gt;", "&#x2192;"))
    return "".join(out)


LONG_MATH = 48
"""A relation or cell longer than this (in sympy's text form) is laid out as a `flow` of
pieces that wraps between terms; a shorter one stays a single `<math>`."""


def math_html(expr: sympy.Basic, symbols: SymbolNames, display: bool) -> str:
    """One `<math>`, or for a long expression a wrapping `<span class="flow">` of pieces
    (no equation may be cut or scroll out of sight: MathML Core does not break lines)."""
    expr = as_expr(expr)
    if len(text_math(expr)) <= LONG_MATH:
        return mathml_math(expr, symbols, display)
    return '<span class="flow">' + "".join(mathml_pieces(expr, symbols)) + "</span>"


def _cell(cell: Cell, symbols: SymbolNames) -> str:
    if cell is None:
        return "&#x2013;"
    if isinstance(cell, Name):
        return name_html(cell)
    if isinstance(cell, bool):
        return "yes" if cell else "no"
    if isinstance(cell, float):
        return html.escape(prose_minus(float_text(cell)))
    if isinstance(cell, (sympy.Basic, int)):
        return math_html(cell, symbols, display=False)
    return inline(str(cell))


def _where(step: Relation) -> str:
    return ", ".join(where(step.spans))


def _anchor(key: str, number: int) -> str:
    return re.sub(r"[^A-Za-z0-9-]", "-", key) if key else f"section-{number}"


def render_html(derivation: Derivation) -> str:
    """The page, as a string (UTF-8)."""
    symbols = derivation.symbols
    title = html.escape(derivation.title.replace("`", ""))
    out = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8"/>',
           f"<title>{title}</title>", f"<style>{STYLE}</style>", "</head>", "<body>",
           f"<h1>{inline(derivation.title)}</h1>"]
    if len(derivation.sections) > 3:
        out.append('<nav><ol class="toc">' + "".join(
            f'<li><a href="#{_anchor(sec.key, n)}">{inline(sec.title)}</a></li>'
            for n, sec in enumerate(derivation.sections, 1)) + "</ol></nav>")
    for number, section in enumerate(derivation.sections, 1):
        out.append(f'<section id="{_anchor(section.key, number)}">')
        out.append(f"<h2>{number}. {inline(section.title)}</h2>")
        for step in section.steps:
            if isinstance(step, Prose):
                out.append(f"<p>{inline(step.text)}</p>")
            elif isinstance(step, Relation):
                label = f'<span class="label">{inline(step.label)}</span>' if step.label else ""
                tags = "; ".join(t for t in (step.equation, _where(step)) if t)
                tag = f'<span class="tag">({html.escape(tags)})</span>' if tags else ""
                out.append(f'<div class="relation">{label}{math_html(step.eq, symbols, True)}'
                           f"{tag}</div>")
            elif isinstance(step, Table):
                out.append("<table>")
                if step.caption:
                    out.append(f"<caption>{inline(step.caption)}</caption>")
                out.append("<tr>" + "".join(f"<th>{inline(h)}</th>" for h in step.header)
                           + "</tr>")
                out.extend("<tr>" + "".join(f"<td>{_cell(c, symbols)}</td>" for c in row)
                           + "</tr>" for row in step.rows)
                out.append("</table>")
        out.append("</section>")
    out += _figures(derivation, len(derivation.sections) + 1)
    out += ["</body>", "</html>"]
    return "\n".join(out) + "\n"


def _figures(derivation: Derivation, number: int) -> list[str]:
    """The diagrams section: each figure's inline SVG and caption (gearlang.report.diagrams)."""
    drawn = [figure for make in derivation.figures for figure in make()]
    if not drawn:
        return []
    return (['<section id="diagrams">', f"<h2>{number}. Diagrams</h2>"]
            + [f'<figure class="diagram">{svg}<figcaption>{inline(caption)}</figcaption></figure>'
               for caption, svg in drawn] + ["</section>"])
