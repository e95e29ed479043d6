"""The derivation as a complete LaTeX document (article + amsmath), ready for pdflatex."""

from __future__ import annotations

import re

import sympy

from gearlang.report.derivation import Cell, Derivation, Prose, Relation, Table
from gearlang.report.names import Name, name_latex
from gearlang.report.printing import (as_expr, SymbolNames, float_text, latex_math, latex_pieces,
                                      latex_width, where)

_SPECIAL = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#",
            "_": r"\_", "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}",
            "^": r"\textasciicircum{}", "<": r"\textless{}", ">": r"\textgreater{}",
            "|": r"\textbar{}"}
# Characters outside T1 encoding, as math.
_UNICODE = {"ω": r"$\omega$", "Σ": r"$\Sigma$", "·": r"$\cdot$", "×": r"$\times$",
            "→": r"$\to$", "≥": r"$\geq$", "≤": r"$\leq$", "≠": r"$\neq$", "±": r"$\pm$",
            "−": "-", "–": "--", "—": "---", "°": r"$^\circ$", "π": r"$\pi$",
            "∞": r"$\infty$", "≈": r"$\approx$"}

PREAMBLE = r"""\documentclass[11pt]{article}
\usepackage[utf8]{inputenc}
\usepackage[T1]{fontenc}
\usepackage{amsmath}
\usepackage{amssymb}
\usepackage[margin=2cm]{geometry}
\usepackage{longtable}
\usepackage{graphicx}
\setlength{\parindent}{0pt}
\setlength{\emergencystretch}{3em}
\setlength{\parskip}{0.5em}
\allowdisplaybreaks
"""


_BREAK_AFTER = "._-,/["
"""Characters after which a long identifier may break (\\texttt never hyphenates)."""


def _chars(text: str) -> str:
    return "".join(_UNICODE.get(c, _SPECIAL.get(c, c))
                   + (r"\allowbreak{}" if c in _BREAK_AFTER else "") for c in text)


def escape(text: str) -> str:
    """Plain text for LaTeX: specials escaped, `code` as \\texttt, non-T1 symbols as math;
    identifiers may break after `.`, `_`, `-` so a long name does not overfill the line."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for part in parts:
        code = part.startswith("`") and part.endswith("`") and len(part) >= 2
        body = part[1:-1] if code else part
        chars = _chars(body) if code else r"$\rightarrow$".join(
            "".join(_UNICODE.get(c, _SPECIAL.get(c, c)) + (r"\allowbreak{}" if c == "_" else "")
                    for c in piece) for piece in body.split("->"))
        out.append(rf"\texttt{{{chars}}}" if code else chars)
    return "".join(out)


def _cell(cell: Cell, symbols: SymbolNames) -> str:
    if cell is None:
        return "--"
    if isinstance(cell, Name):
        return f"${name_latex(cell)}$"
    if isinstance(cell, bool):
        return "yes" if cell else "no"
    if isinstance(cell, float):
        return f"${float_text(cell)}$"
    if isinstance(cell, (sympy.Basic, int)):
        return f"${latex_math(as_expr(cell), symbols)}$"
    return escape(str(cell))


def _where(step: Relation) -> str:
    return ", ".join(where(step.spans))


LINE = 78
"""Characters (`latex_width`) of display math on one line of the page; a longer relation
is set on several lines (multline*) cut between terms, a longer term scaled to fit."""
TABLE_LINE = 92
"""Characters of \\small text across the page, shared out among a table's columns."""


def _fit(math: str) -> str:
    """Math scaled down to the line (or table column) only when it is wider."""
    return rf"\resizebox{{\ifdim\width>\linewidth\linewidth\else\width\fi}}{{!}}{{{math}}}"


def _lines(pieces: list[str]) -> list[str]:
    lines: list[str] = []
    for piece in pieces:
        if lines and latex_width(lines[-1] + piece) <= LINE:
            lines[-1] += " " + piece
        else:
            lines.append(piece)
    return lines


def _relation(step: Relation, symbols: SymbolNames) -> list[str]:
    tags = "; ".join(t for t in (step.equation, _where(step)) if t)
    body = latex_math(step.eq, symbols)
    tag = rf"\tag*{{{escape(tags)}}}" if tags else ""
    if latex_width(body) <= LINE:
        return [r"\begin{equation*}", body + tag, r"\end{equation*}"]
    lines = _lines(latex_pieces(step.eq, symbols))
    if max(latex_width(line) for line in lines) <= LINE:
        return [r"\begin{multline*}", " \\\\\n".join(lines) + tag, r"\end{multline*}"]
    tail = rf"\\ \hfill\textit{{({escape(tags)})}}" if tags else ""
    return [r"\begin{center}", _fit(rf"$\displaystyle {body}$") + tail, r"\end{center}"]


def _visible(cell: str) -> int:
    """The characters a cell sets: math by `latex_width`, text without its markup."""
    if cell.startswith("$") or cell.startswith(r"\resizebox"):
        return latex_width(cell)
    return len(re.sub(r"\\[A-Za-z]+(\{\})?|[{}]", "", cell))


def _word(cell: str) -> int:
    """The longest piece of a text cell that cannot break (math scales, so counts 6)."""
    if cell.startswith("$"):
        return 6
    pieces = re.split(r"\s+|\\allowbreak\{\}", cell)
    return max((_visible(p) for p in pieces), default=1) + 2


def _widths(natural: list[int], least: list[int]) -> list[float | None]:
    """Each column's share of the line (None: its natural width), shared out so the table
    fits: columns narrower than a fair share keep their width, the rest split what is left
    in proportion to their contents, none narrower than its longest word."""
    if sum(natural) <= TABLE_LINE:
        return [None] * len(natural)
    wide = set(range(len(natural)))
    while True:
        room = TABLE_LINE - sum(natural[i] for i in range(len(natural)) if i not in wide)
        narrow = {i for i in wide if natural[i] <= room / max(1, len(wide))}
        if not narrow:
            break
        wide -= narrow
    share: dict[int, float] = {}
    free = set(wide)
    while free:
        total = sum(natural[i] for i in free) or 1
        left = max(room - sum(share.values()), 8)
        short = {i for i in free if left * natural[i] / total < least[i]}
        if not short:
            share.update({i: left * natural[i] / total for i in free})
            break
        share.update({i: float(least[i]) for i in short})
        free -= short
    return [share[i] / TABLE_LINE if i in share else None for i in range(len(natural))]


def _table(table: Table, symbols: SymbolNames) -> list[str]:
    cells = [[_cell(c, symbols) for c in row] for row in table.rows]
    natural = [max([_visible(r[i]) for r in cells] + [len(table.header[i])]) + 1
               for i in range(len(table.header))]
    least = [max([_word(r[i]) for r in cells] + [_word(table.header[i])])
             for i in range(len(table.header))]
    widths = _widths(natural, least)
    gaps = rf"\dimexpr\linewidth-{2 * len(widths)}\tabcolsep\relax"
    cols = "".join("l" if w is None else rf"p{{{w:.3f}{gaps}}}" for w in widths)
    cells = [[_fit(c) if widths[i] is not None and c.startswith("$") else c
              for i, c in enumerate(row)] for row in cells]
    out = [r"{\small", rf"\begin{{longtable}}{{{cols}}}"]
    if table.caption:
        out.append(rf"\multicolumn{{{len(widths)}}}{{l}}{{\textit{{{escape(table.caption)}}}}} \\")
    out += [r"\hline", " & ".join(escape(h) for h in table.header) + r" \\", r"\hline",
            r"\endhead"]
    out.extend(" & ".join(row) + r" \\" for row in cells)
    out += [r"\hline", r"\end{longtable}", "}"]
    return out


def render_latex(derivation: Derivation) -> str:
    """A standalone document: \\section per part, equation* with \\tag*, tabular tables."""
    symbols = derivation.symbols
    out = [PREAMBLE, rf"\title{{{escape(derivation.title)}}}", r"\date{}",
           r"\begin{document}", r"\maketitle", ""]
    for section in derivation.sections:
        out.append(rf"\section{{{escape(section.title)}}}")
        if section.key:
            out.append(rf"\label{{sec:{re.sub(r'[^A-Za-z0-9-]', '-', section.key)}}}")
        for step in section.steps:
            if isinstance(step, Prose):
                out.append(escape(step.text))
            elif isinstance(step, Relation):
                if step.label:
                    out.append(escape(step.label) + ":")
                out += _relation(step, symbols)
            elif isinstance(step, Table):
                out += _table(step, symbols)
            out.append("")
    out.append(r"\end{document}")
    return "\n".join(out) + "\n"
