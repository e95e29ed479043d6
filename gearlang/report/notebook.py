"""The model and the results as a notebook shows them (HTML, Markdown, LaTeX), installed
by the package facade into gearlang.display.

An analysis shows its derivation report: in HTML a fragment of the `gearlang analyze
--format html` page (its style scoped to the fragment, so the notebook keeps its own), in
Markdown the Markdown report, in LaTeX the body of the LaTeX report (what nbconvert puts
in a PDF). A ratio shows g = w_out / w_in and i = w_in / w_out (Eq. 1.1), exact; a model
its trains' bodies and meshes.
"""

from __future__ import annotations

import html
import re

import sympy

from gearlang.analysis.result import AnalysisResult, Ratio, TrainAnalysis
from gearlang.display import HTML, LATEX, MARKDOWN
from gearlang.model import Model, Train
from gearlang.report.derivation import Derivation

SCOPE = "gearlang-report"
_last: tuple[object, Derivation] | None = None   # html, md and latex of one display share it


def render(obj: object, mime: str) -> str | None:
    """`obj` in `mime` (gearlang.display's renderer); None for what it does not show."""
    if isinstance(obj, Ratio):
        return _ratio(obj, mime)
    if isinstance(obj, Model):
        return _model(obj, mime)
    if isinstance(obj, (AnalysisResult, TrainAnalysis)):
        if isinstance(obj, AnalysisResult) and (obj.model is None or not obj.trains):
            return _diagnostics(obj, mime)
        report = _report(_derivation(obj), mime)
        if isinstance(obj, AnalysisResult) and obj.has_errors and report is not None:
            # the errors first, then the trains that did analyse (as `gearlang analyze`)
            return (_diagnostics(obj, mime) or "") + report
        return report
    return None


def _derivation(obj: AnalysisResult | TrainAnalysis) -> Derivation:
    global _last
    if _last is not None and _last[0] is obj:
        return _last[1]
    from gearlang.report.assemble import derivation_for, derivations, merge, nothing

    if isinstance(obj, TrainAnalysis):
        document = derivation_for(obj, f"Train `{obj.name}` ({obj.train.span.file})")
    else:
        assert obj.model is not None
        file = obj.model.path
        document = merge(derivations(obj, file) or [nothing(file)], f"gearlang analysis of {file}")
    _last = (obj, document)
    return document


def _report(document: Derivation, mime: str) -> str | None:
    if mime == HTML:
        from gearlang.report.render.html import render_html

        return fragment(render_html(document))
    if mime == MARKDOWN:
        from gearlang.report.render.md import render_md

        return render_md(document)
    if mime == LATEX:
        from gearlang.report.render.latex import render_latex

        page = render_latex(document)
        body = page.split(r"\maketitle", 1)[-1].rsplit(r"\end{document}", 1)[0]
        return body.strip() + "\n"
    return None


def fragment(page: str) -> str:
    """A whole HTML report page as a `<div>` a notebook can hold: the page's body, its
    style scoped to the div (a page's `body { ... }` would restyle the notebook)."""
    style = re.search(r"<style>(.*?)</style>", page, re.S)
    body = re.search(r"<body>(.*)</body>", page, re.S)
    css = scoped(style.group(1) if style else "", f".{SCOPE}")
    css += f"\n.{SCOPE} {{ margin: 0; max-width: 100%; }}\n"
    return f'<div class="{SCOPE}">\n<style>{css}</style>\n{body.group(1) if body else page}</div>\n'


def scoped(css: str, scope: str) -> str:
    """Every rule of `css` limited to the elements inside `scope`; `body` is the scope."""
    def rule(match: re.Match[str]) -> str:
        selectors = []
        for selector in match.group(1).split(","):
            selector = selector.strip()
            selectors.append(scope + selector[4:] if selector.startswith("body")
                             else f"{scope} {selector}")
        return ", ".join(selectors) + " {" + match.group(2) + "}"

    return re.sub(r"([^{}]+)\{([^{}]*)\}", rule, css)


def _diagnostics(result: AnalysisResult, mime: str) -> str | None:
    from gearlang.diagnostics.render import render_all

    text = render_all(result.diagnostics, False)
    if mime == HTML:
        return f'<div class="{SCOPE}"><pre>{html.escape(text)}</pre></div>\n'
    if mime == MARKDOWN:
        return f"```text\n{text}```\n"
    if mime == LATEX:
        return "\\begin{verbatim}\n" + text + "\\end{verbatim}\n"
    return None


def _ratio(ratio: Ratio, mime: str) -> str | None:
    """g and i of Eq. 1.1, exact, with the setting they hold in."""
    g = sympy.latex(ratio.g)
    i = sympy.latex(ratio.i) if ratio.i is not None else r"\infty"
    math = rf"g = \frac{{\omega_\mathrm{{out}}}}{{\omega_\mathrm{{in}}}} = {g},\quad i = {i}"
    if mime == LATEX:
        return f"${math}$"
    if mime == MARKDOWN:
        setting = ratio.setting.replace("->", "→")
        return f"${math}$ ({setting}; Eq. 1.1)"
    return None


def _rows(train: Train) -> list[tuple[str, str, str, str]]:
    """(body, kind, gears with their teeth, count) of each body of a train."""
    out = []
    for body in train.bodies.values():
        gears = ", ".join(f"{g} ({_value(train, train.gears[g].teeth)})" for g in body.gears
                          if g in train.gears)
        out.append((body.name, body.kind.value, gears or "–", _value(train, body.count)))
    return out


def _value(train: Train, expr: object) -> str:
    if expr is None:
        return "–"
    bound = train.bind(expr)
    return str(expr) if bound == expr else f"{expr} = {bound}"


def _model(model: Model, mime: str) -> str | None:
    header = ("body", "kind", "gears (teeth)", "count")
    if mime == MARKDOWN:
        out = [f"**Model** `{model.path}`: {len(model.trains)} train(s)", ""]
        for train in model.trains:
            out += [f"Train `{train.name}`: meshes "
                    + ", ".join(f"`{m.a} -- {m.b}` ({m.kind.value})" for m in train.meshes), "",
                    "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
            out += ["| " + " | ".join(row) + " |" for row in _rows(train)]
            out.append("")
        return "\n".join(out)
    if mime == HTML:
        out = [f'<div class="{SCOPE}"><p><b>Model</b> <code>{html.escape(model.path)}</code></p>']
        for train in model.trains:
            meshes = ", ".join(f"<code>{html.escape(m.a)} -- {html.escape(m.b)}</code>"
                               f" ({m.kind.value})" for m in train.meshes)
            out.append(f"<p>Train <code>{html.escape(train.name)}</code>: meshes {meshes}</p>")
            out.append("<table><tr>" + "".join(f"<th>{h}</th>" for h in header) + "</tr>")
            out += ["<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>"
                    for row in _rows(train)]
            out.append("</table>")
        return "\n".join(out) + "</div>\n"
    if mime == LATEX:
        from gearlang.report.render.latex import escape

        out = []
        for train in model.trains:
            out += [rf"\textbf{{Train {escape(train.name)}}}\\", r"\begin{tabular}{llll}",
                    " & ".join(header) + r" \\ \hline"]
            out += [" & ".join(escape(c) for c in row) + r" \\" for row in _rows(train)]
            out.append(r"\end{tabular}")
        return "\n".join(out) + "\n"
    return None
