"""`gearlang analyze FILE`: compile, analyse, print the derivation in the chosen format.

Exit 0 when the file compiled (warnings allowed), 1 when it has errors; in JSON mode the
JSON prints either way, with the diagnostics. The text formats print the report of every
train that analysed without errors of its own, and the diagnostics of all; with
`--train NAME` only that train is analysed, and only its diagnostics (and the file's)
are shown and decide the exit status. No traceback ever reaches the user: a failure
inside gearlang becomes an `internal-error` diagnostic asking for a bug report (exit 3,
as the CLI's own handler; GEARLANG_DEBUG=1 re-raises it).

Several files (a folder: its .gear files) give one document, each file's report headed by
its path (JSON: `{"files": [...]}`, one report object each); the exit status is the worst.
`-` reads the spec from standard input (named `<stdin>`); `-o -` writes to standard output;
`-o r.html` picks the format from the suffix unless --format says otherwise.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from gearlang.atomic import write_text
from gearlang.commands.common import (EXIT_ERRORS, EXIT_INTERNAL, EXIT_OK, EXIT_USAGE, LOADED, STDIN, compile_input,
                                      display_name, format_for, include_paths, internal_error,
                                      spec_files, usage, use_colour)
from gearlang.commands.outputs import clash, file_problem
from gearlang.analysis.result import AnalysisResult
from gearlang.diagnostics import Diagnostic, GearlangError, did_you_mean, error
from gearlang.report.assemble import merge, merge_labelled, nothing, renderer
from gearlang.report.derivation import Derivation
from gearlang.report.printing import report_path

SUFFIXES = {".txt": "text", ".md": "md", ".tex": "latex", ".html": "html", ".htm": "html",
            ".json": "json"}
"""The -o suffixes that pick the report's format when --format is absent."""
EXAMPLE_SUFFIX = {"text": ".txt", "md": ".md", "latex": ".tex", "html": ".html", "json": ".json"}


def analyze_path(path: str, include_paths: list[Path], train: str | None = None) -> AnalysisResult:
    """The analysis of one file, or of its train `train` alone
    (`gearlang.analysis.api.analyze`); tests replace it."""
    from gearlang.analysis.api import analyze_compilation

    return analyze_compilation(compile_input(path, include_paths), train)   # its files: LOADED


def _analyze(args: argparse.Namespace, name: str) -> tuple[AnalysisResult | None, list[Diagnostic]]:
    """Run the analysis; user mistakes (a missing or unreadable file too, reported by the
    front end) come back as diagnostics, never raised."""
    try:
        result = analyze_path(name, include_paths(args), getattr(args, "train", None))
    except GearlangError as exc:
        return None, list(exc.diagnostics)
    return result, list(result.diagnostics)


def _train_names(result: object) -> list[str]:
    """Every train the file declares (the compiled model's), else those analysed."""
    model = getattr(result, "model", None)
    trains = getattr(model, "trains", None) or getattr(result, "trains", [])
    return [t.name for t in trains]


def _reportable(result: AnalysisResult, train: str | None) -> AnalysisResult:
    """The trains whose report can be printed: analysed, and without errors of their own."""
    clean = [ta for ta in result.trains if (train is None or ta.name == train)
             and not any(d.severity.value == "error" for d in ta.diagnostics)]
    return AnalysisResult(result.model, clean, result.diagnostics)


def _unknown_train(result: object, name: str) -> Diagnostic:
    known = _train_names(result)
    return error("unknown-train", f"no train `{name}` in this file", None,
                 notes=(f"trains: {', '.join(known) or 'none'}",),
                 help=did_you_mean(name, known) or "pass one of the file's train names to --train")


def _write(text: str, output: str | None) -> Diagnostic | None:
    if output is None or output == STDIN:
        sys.stdout.write(text)
        return None
    try:
        write_text(output, text)
    except OSError as exc:
        return error("cannot-write-report", f"cannot write the report to `{output}`: "
                     f"{exc.strerror or exc}", None,
                     help="choose a writable path for -o, or leave it out to print")
    return None


class Answer:
    """One file's analysis as the command prints it: diagnostics, the report (a document
    for the text formats, a dict for JSON) and the exit status."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.diagnostics: list[Diagnostic] = []
        self.document: Derivation | None = None
        self.data: dict | None = None
        self.status = EXIT_OK


def analyze_one(args: argparse.Namespace, name: str, fmt: str) -> Answer:
    """Analyse the file `name` (`-`: standard input) and build its report in `fmt`."""
    shown = report_path(display_name(name))   # reports name files relative to the working folder
    answer = Answer(shown)
    train = getattr(args, "train", None)
    result = None
    extra: list[Diagnostic] = []
    diagnostics: list[Diagnostic] = []
    try:
        result, diagnostics = _analyze(args, name)
        if result is not None and train is not None and train not in _train_names(result):
            extra.append(_unknown_train(result, train))
        has_errors = any(d.severity.value == "error" for d in diagnostics + extra)
        if fmt == "json":
            from gearlang.report.json_out import report_json

            answer.data = report_json(result, shown,
                                      diagnostics + extra if result is None else extra, train=train)
        elif fmt == "datasheet" and result is not None and not (train is not None and extra):
            from gearlang.report.sections.datasheet import datasheet_document

            reportable = _reportable(result, train)
            answer.document = (datasheet_document(reportable, shown, train)
                               if reportable.trains or not has_errors else None)
        elif result is not None and not (train is not None and extra):
            from gearlang.report.assemble import derivations

            parts = derivations(_reportable(result, train), shown, train)
            if not parts and not has_errors:
                parts = [nothing(shown)]
            answer.document = merge(parts, f"gearlang analysis of {shown}") if parts else None
    except Exception as exc:  # noqa: BLE001 - a bug of ours must not show a traceback
        if os.environ.get("GEARLANG_DEBUG"):
            raise
        extra.append(internal_error(exc, "analysing"))
        diagnostics = list(getattr(result, "diagnostics", []) or [])
        has_errors = True
        answer.document = None
        if fmt == "json":
            from gearlang._version import __version__

            answer.data = {"gearlang": __version__, "json_version": 1, "file": shown,
                           "diagnostics": [d.to_json() for d in diagnostics + extra], "trains": []}
    answer.diagnostics = diagnostics + extra
    if any(d.code == "internal-error" for d in extra):
        answer.status = EXIT_INTERNAL
    elif any(d.code == "unknown-train" for d in extra):
        answer.status = EXIT_USAGE  # --train names no train: a misuse of the command
    elif has_errors:
        answer.status = EXIT_ERRORS
    return answer


def merge_files(answers: list[Answer]) -> Derivation | None:
    """Several files' reports as one document, each section headed by its file's path."""
    documents = [(a.name, a.document) for a in answers if a.document is not None]
    if len(documents) <= 1:
        return documents[0][1] if documents else None
    return merge_labelled([(name, f"file{i + 1}", d) for i, (name, d) in enumerate(documents)],
                          f"gearlang analysis of {len(documents)} files")


def _render(answers: list[Answer], fmt: str, to_terminal: bool) -> str | None:
    """The report text of every answer: JSON, one document (HTML, LaTeX), or each file's
    report in turn (text, Markdown), each headed by its path."""
    if fmt == "json":
        data = [a.data for a in answers if a.data is not None]
        if len(answers) == 1:
            return json.dumps(data[0], indent=2, ensure_ascii=False) + "\n" if data else None
        from gearlang._version import __version__
        from gearlang.report.json_out import JSON_VERSION

        return json.dumps({"gearlang": __version__, "json_version": JSON_VERSION, "files": data}, indent=2, ensure_ascii=False) + "\n"
    if fmt in ("html", "latex"):
        document = merge_files(answers)
        return None if document is None else renderer(fmt)(document)
    texts = []
    for answer in answers:
        if answer.document is None:
            continue
        if fmt == "text" and to_terminal:
            from gearlang.report.render.text import render_rich

            texts.append(render_rich(answer.document))
        else:
            texts.append(renderer(fmt)(answer.document))
    return "\n".join(texts) if texts else None


def run(args: argparse.Namespace) -> int:
    """The `analyze` command; returns the exit status (the worst of the files')."""
    from gearlang.diagnostics.render import render_all

    output = getattr(args, "output", None)
    colour = getattr(args, "color", "auto") or "auto"
    fmt, problem = format_for("analyze", output, getattr(args, "format", None), SUFFIXES, "text")
    if fmt is None:
        return usage("analyze", str(problem))
    names = list(getattr(args, "files", None) or [args.file])
    files, empty, unread = spec_files(names)
    if empty:
        return usage("analyze", f"no .gear file in {', '.join(empty)}")
    example = "report" + EXAMPLE_SUFFIX.get(fmt, ".txt")
    if output not in (None, STDIN):   # before the analysis: a typo in -o costs a second
        refused = file_problem(output, "cannot-write-report", "the report", example) or \
            clash(output, files, example)
        if refused is not None:
            sys.stderr.write(render_all([refused], use_colour(colour)))
            return EXIT_USAGE
    answers = [analyze_one(args, name, fmt) for name in files]
    if output not in (None, STDIN):   # an imported file is no place for the report either
        refused = clash(output, LOADED, example)
        if refused is not None:
            sys.stderr.write(render_all([refused], use_colour(colour)))
            return EXIT_USAGE
    shown = [d for a in answers for d in a.diagnostics] if fmt != "json" else []
    if shown or unread:   # a subfolder the scan could not see: an error, said even in JSON mode
        sys.stderr.write(render_all(shown + [d for _, d in unread], use_colour(colour)))
    to_terminal = output in (None, STDIN) and use_colour(colour, sys.stdout)
    status = max([a.status for a in answers] + [EXIT_ERRORS if unread else EXIT_OK])
    try:
        text = _render(answers, fmt, to_terminal)
    except Exception as exc:  # noqa: BLE001 - a bug of ours must not show a traceback
        if os.environ.get("GEARLANG_DEBUG"):
            raise
        sys.stderr.write(render_all([internal_error(exc, "rendering")], use_colour(colour)))
        return EXIT_INTERNAL
    if text is not None:
        failed = _write(text, output)
        if failed is not None:
            sys.stderr.write(render_all([failed], use_colour(colour)))
            return max(status, EXIT_USAGE)
    return status
