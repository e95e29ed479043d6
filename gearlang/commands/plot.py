"""`gearlang plot FILE -o OUT`: compile, analyse the pairs, write the figures (SVG/PNG/PDF).
`--kind` picks them: `pairs` (lines of action, noncircular curves; the default), `lever`,
`ladder`, `ratios`, `graph` (gearlang.report.diagrams), or `all`.

`-o` is a folder (default: the working one; each figure `<train>-<pair>-<kind>.<fmt>`) or
one file whose suffix picks the format: a train with one figure writes exactly that file;
several figures go beside it as `NAME-<train>-<pair>-<kind>.SUFFIX`. `-o -` is refused
(several figures, some binary): name a file or a folder. matplotlib is the `plot` extra;
without it the command ends in `missing-extra` (exit 2).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from gearlang.commands.common import (EXIT_ERRORS, EXIT_OK, EXIT_USAGE, STDIN, compile_input,
                                      include_paths, missing_extra, unknown_train, usage, use_colour)
from gearlang.commands.outputs import clash, file_problem, folder_problem

SUFFIXES = {".svg": "svg", ".png": "png", ".pdf": "pdf"}
"""The -o suffixes that name one figure file (and its format)."""


def _target(args: argparse.Namespace) -> tuple[Path, Path | None, tuple[str, ...]] | str:
    """(folder, the one file asked for or None, formats), or the usage error."""
    output = getattr(args, "output", None)
    explicit = getattr(args, "format", None)
    if output == STDIN:
        return "-o - is refused: a train may have several figures, and PNG/PDF are binary; " \
               "name a file (x.svg) or a folder"
    suffix = Path(output).suffix.lower() if output else ""
    if output and suffix in SUFFIXES and not Path(output).is_dir():
        implied = SUFFIXES[suffix]
        if explicit is not None and explicit != implied:
            return f"-o {output} asks for {implied} (its suffix) but --format is {explicit}; " \
                   "drop one, or make them agree"
        return Path(output).parent, Path(output), (implied,)
    if output and suffix and not Path(output).is_dir():   # x.jpg: no figure format, and no folder
        return f"-o {output}: cannot tell the format from `{suffix}`: name a " \
               f"{', '.join(sorted(SUFFIXES))} file, or a folder for every figure"
    fmt = explicit or "svg"
    return Path(output or "."), None, ("svg", "png") if fmt == "both" else (fmt,)


def _place(written: list[Path], file: Path) -> list[Path]:
    """Move the figures drawn in a scratch folder to `file` (one figure) or beside it."""
    if len(written) == 1:
        os.replace(written[0], file)
        return [file]
    out = []
    for path in written:
        target = file.with_name(f"{file.stem}-{path.name}")
        os.replace(path, target)
        out.append(target)
    return out
from gearlang.report.diagrams import KINDS


def run(args: argparse.Namespace) -> int:
    """The `plot` command: compile, analyse the pairs, write the figures."""
    from gearlang.diagnostics.render import render_all

    colour = use_colour(getattr(args, "color", "auto") or "auto")
    target = _target(args)
    if isinstance(target, str):
        return usage("plot", target)
    folder, file, formats = target
    refused = (folder_problem(str(folder), "cannot-write-file", "the figures") if file is None else
               file_problem(str(file), "cannot-write-file", "the figure", f"figure{file.suffix}")
               or clash(file, [args.file], f"figure{file.suffix}"))
    if refused is not None:   # before matplotlib and the analysis
        sys.stderr.write(render_all([refused], colour))
        return EXIT_USAGE
    missing = missing_extra("plot", "plot")
    if missing is not None:
        sys.stderr.write(render_all([missing], colour))
        return EXIT_USAGE
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gearlang.report.plot import plot_train

    compilation = compile_input(args.file, include_paths(args))
    if len(compilation.diagnostics):
        sys.stderr.write(render_all(compilation.diagnostics, colour))
    if compilation.model is None or compilation.diagnostics.has_errors:
        return EXIT_ERRORS
    trains = list(compilation.model.trains)
    if getattr(args, "train", None):
        trains = [t for t in trains if t.name == args.train]
        if not trains:
            known = [t.name for t in compilation.model.trains]
            sys.stderr.write(render_all([unknown_train(args.train, known)], colour))
            return EXIT_USAGE
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        return _cannot_write(f"cannot make the folder `{folder}`: {exc.strerror or exc}", colour)
    kinds = _kinds(args)
    diagrams = tuple(k for k in KINDS if k in kinds)
    from gearlang.analysis.api import analyze_model
    analysed = analyze_model(compilation.model, trains, report=bool(diagrams))
    # what `gearlang check` refuses is said, and the exit is 1; the figures are still drawn
    # (a self-crossing centrode is easier to mend when one sees it)
    errors = [d for d in analysed.diagnostics if d.severity.value == "error"]
    if errors:
        sys.stderr.write(render_all(errors, colour))

    def draw(into: Path) -> list[Path]:
        out: list[Path] = []
        if "pairs" in kinds:
            for train in trains:
                out += plot_train(plt, train, into, formats)
        if diagrams:
            from gearlang.report.diagrams.figures import plot_diagrams

            for ta in analysed.trains:
                out += plot_diagrams(plt, ta, into, formats, diagrams)
        return out

    written: list[Path] = []
    try:
        if file is None:
            written = draw(folder)
        else:
            with tempfile.TemporaryDirectory(dir=folder, prefix=".gl-") as scratch:
                written = _place(draw(Path(scratch)), file)
    except OSError as exc:   # a figure's name over the limit, the disk full: the figures written stay
        return _cannot_write(f"cannot write the figures to `{exc.filename2 or exc.filename or file or folder}`: "
                             f"{exc.strerror or exc}", colour)
    for path in written:
        print(path)
    if not written:
        sys.stderr.write(f"gearlang: nothing to plot (no {' or '.join(sorted(kinds))} figure applies"
                         " to this file)\n" if kinds != {"pairs"} else
                         "gearlang: nothing to plot (no circular or noncircular pairs with geometry)\n")
    return EXIT_ERRORS if errors else EXIT_OK


def _cannot_write(message: str, colour: bool) -> int:
    """An output that cannot be written: the `cannot-write-file` diagnostic, exit 2."""
    from gearlang.diagnostics import error
    from gearlang.diagnostics.render import render_all

    sys.stderr.write(render_all([error("cannot-write-file", message, None,
                                       help="choose a shorter name or a writable folder for -o")], colour))
    return EXIT_USAGE


def _kinds(args: argparse.Namespace) -> set[str]:
    """The figures asked for by `--kind` (repeatable; `all`: every kind); default `pairs`."""
    asked = set(getattr(args, "kind", None) or ["pairs"])
    return {"pairs", *KINDS} if "all" in asked else asked
