"""The whole report: every section of a train in reading order, trains merged into one
document, and the renderer of each format (what `gearlang analyze` prints)."""

from __future__ import annotations

from typing import Callable

from gearlang.analysis.result import AnalysisResult, TrainAnalysis
from gearlang.report.sections import checks as build_checks, datasheet as build_datasheet, losses as build_losses, tables as build_tables
from gearlang.report.sections.train import (CONVENTION, closure_section, graph_section, mobility_section,
                                   ratios_section, solution_section, symbol_names)
from gearlang.report.derivation import Derivation, Section
from gearlang.report.printing import one_printer, report_path


def report_figures(ta: TrainAnalysis) -> list[tuple[str, str]]:
    """The train's diagrams (caption, inline SVG); matplotlib is imported only here, and
    without it (an install without the `plot` extra) the page says so instead."""
    try:
        import matplotlib  # noqa: F401
    except ModuleNotFoundError as exc:
        if exc.name != "matplotlib":
            raise
        return [("diagrams not drawn: matplotlib is not installed "
                 "(pip install 'gearlang-compiler[plot]')", "")]
    from gearlang.report.diagrams.figures import report_figures as draw

    return draw(ta)


def renderer(fmt: str) -> Callable[[Derivation], str]:
    """The render function of a format name."""
    from gearlang.report.render import html as render_html, latex as render_latex, md as render_md, text as render_text

    render = {"text": render_text.render_text, "md": render_md.render_md,
              "latex": render_latex.render_latex, "html": render_html.render_html,
              "datasheet": render_text.render_text}[fmt]

    def rendered(document: Derivation) -> str:
        with one_printer():
            return render(document)
    return rendered


def merge(derivations: list[Derivation], title: str) -> Derivation:
    """Several trains' derivations as one document, each section titled with its train."""
    if len(derivations) == 1:
        return derivations[0]
    names = [d.title.split("`")[1] if d.title.count("`") >= 2 else d.title for d in derivations]
    return merge_labelled([(f"`{n}`", n, d) for n, d in zip(names, derivations)], title)


def merge_labelled(parts: list[tuple[str, str, Derivation]], title: str) -> Derivation:
    """One document of (heading label, section-key prefix, derivation) parts: the
    conventions stated once, every other section headed by its part's label, the symbols
    and figures of all parts kept."""
    out = Derivation(title)
    for index, (label, prefix, d) in enumerate(parts):
        out.symbols.update(d.symbols)
        out.figures.extend(d.figures)
        for section in d.sections:
            if section.key == "conventions":
                if index == 0:  # stated once, for the whole document
                    out.sections.append(section)
                continue
            out.sections.append(Section(f"{label}: {section.title}", section.steps,
                                        key=f"{prefix}-{section.key}"))
    return out


def nothing(file: str) -> Derivation:
    """The report of a file without trains: says so instead of printing nothing."""
    file = report_path(file)
    d = Derivation(f"gearlang analysis of {file}")
    d.add(Section("Trains", key="trains").prose(
        f"`{file}` declares no `train`; there is nothing to analyse (its declarations may "
        "be meant for importing)."))
    return d


def derivation_for(ta: TrainAnalysis, title: str) -> Derivation:
    """The whole report of one train, sections in reading order."""
    d = Derivation(title, symbols=symbol_names(ta))
    d.add(Section("Conventions", [], key="conventions").prose(CONVENTION))
    for make in (graph_section, mobility_section, closure_section, solution_section,
                 ratios_section, build_tables.speed_table_section,
                 build_tables.torque_section, build_tables.pitch_point_section,
                 build_tables.instant_center_section, build_tables.states_section,
                 build_tables.drives_section, build_checks.constraints_section,
                 build_checks.requirements_section, build_checks.power_section,
                 build_losses.efficiency_section,
                 build_checks.pairs_section, build_datasheet.datasheet_section,
                 build_checks.noncircular_section,
                 build_checks.notes_section):
        d.add(make(ta))
    d.figures.append(lambda: report_figures(ta))   # drawn by the HTML renderer only
    return d


def derivations(result: AnalysisResult, file: str, train: str | None = None) -> list[Derivation]:
    """One derivation per train of the file (or only `train`)."""
    out = []
    with one_printer():
        for ta in result.trains:
            if train is not None and ta.name != train:
                continue
            out.append(derivation_for(ta, f"Train `{ta.name}` ({report_path(file)})"))
    return out
