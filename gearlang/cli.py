"""The `gearlang` command line: parses the arguments and dispatches to gearlang.commands.

Exit status: 0 compiled (warnings allowed), 1 the input has errors, 2 usage error,
3 gearlang itself failed (a bug: an `internal-error` diagnostic, never a raw traceback).
Only `cad` and `codegen` import build123d (the `cad` extra), only `plot` matplotlib (the
`plot` extra); every other command stays light.
"""

from __future__ import annotations

import argparse
import difflib
import gc
import os
import sys
from pathlib import Path
from typing import NoReturn, Sequence

from gearlang._version import __version__
from gearlang.commands.common import EXIT_INTERNAL, EXIT_OK, EXIT_USAGE, use_colour

_DESCRIPTION = """\
gearlang compiles `.gear` gear-train specs: it checks them like a compiler,
derives exact kinematics (ratios, speed and torque tables, mobility) with every
step shown, sizes each gear pair, and builds true involute solids.

examples:
  gearlang check examples/seed/planetary.gear        # diagnostics only (--deny warnings for CI)
  gearlang check examples/ - < train.gear            # folders, and `-` for standard input
  gearlang fmt --check examples/                     # files not in the canonical layout
  gearlang analyze examples/seed/planetary.gear      # the derivation report
  gearlang analyze train.gear --format json          # for scripts (docs/json.md)
  gearlang analyze a.gear b.gear -o report.html      # the format from the suffix
  gearlang plot examples/seed/noncircular.gear -o plots/
  gearlang cad examples/reducer.gear -o reducer.step --check
  gearlang codegen examples/reducer.gear -o reducer_model.py
  gearlang search examples/planetary_search.gear     # designs for `param Ns in 12..60`
  gearlang states examples/simpson_3speed.gear       # every shift combination's ratio

Imports resolve in the importing file's folder, then each -I folder, then each folder
of GEARLANG_PATH; `import std.x` in stdlib/. Exit status: 0 ok, 1 errors in the input, 2 usage,
3 a bug in gearlang (reported as internal-error; GEARLANG_DEBUG=1 shows the traceback).
"""


class _Parser(argparse.ArgumentParser):
    """argparse with exit status 2 for every misuse and a did-you-mean (difflib) for a
    mistyped subcommand, choice or option (argparse's own suggest_on_error is 3.14+)."""

    commands: dict[str, argparse.ArgumentParser] = {}

    def error(self, message: str) -> NoReturn:  # usage errors exit 2, as argparse does
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"gearlang: error: {message}\n")

    def _check_value(self, action: argparse.Action, value: object) -> None:
        choices = action.choices
        if choices is not None and value not in choices:
            names = [str(c) for c in choices]
            what = "command" if isinstance(action, argparse._SubParsersAction) else \
                f"value for {'/'.join(action.option_strings) or action.dest}"
            self.error(f"unknown {what} {value!r} (choose from {', '.join(names)})"
                       + _did_you_mean(str(value), names))

    def parse_args(self, args: Sequence[str] | None = None,  # type: ignore[override]
                   namespace: argparse.Namespace | None = None) -> argparse.Namespace:
        parsed, extras = self.parse_known_args(args, namespace)
        if extras:
            command = self.commands.get(getattr(parsed, "command", None) or "", self)
            options = [o for a in command._actions for o in a.option_strings]
            hints = [_did_you_mean(e.split("=")[0], options) for e in extras if e.startswith("-")]
            command.error(f"unrecognized arguments: {' '.join(extras)}"
                       + next((h for h in hints if h), ""))
        return parsed


def _did_you_mean(word: str, names: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, names, n=1, cutoff=0.6)
    return f"; did you mean `{close[0]}`?" if close else ""


def _add_common(p: argparse.ArgumentParser, formats: Sequence[str], inferred: str = "") -> None:
    """The options every command shares; `inferred`: the -o suffixes that pick the format
    (then --format defaults to None, and the command resolves it)."""
    p.add_argument("--format", choices=formats, default=None if inferred else formats[0],
                   help=f"output format (default {formats[0]}" + (f"; else from -o's suffix: {inferred}"
                                                                   if inferred else "") + ")")
    p.add_argument("-I", "--include-path", action="append", default=[], metavar="DIR",
                   help="another folder to resolve imports in (repeatable; also GEARLANG_PATH)")
    p.add_argument("--color", choices=("auto", "always", "never"), default="auto",
                   help="colour diagnostics (default: only on a terminal)")
    p.add_argument("--limit", action="append", default=[], metavar="NAME=VALUE",
                   help="raise or lower a resource limit, e.g. --limit teeth=20000 "
                        "(repeatable; names and defaults in docs/limits.md)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="gearlang", description=_DESCRIPTION,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-V", "--version", action="version", version=f"gearlang {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser("check", help="check files as `analyze` does; print the diagnostics",
                       description="Check each FILE: syntax, names, units, imports, tooth "
                                   "data, then every check the analysis runs (kinematics, "
                                   "assembly conditions, pair geometry, requirements), without "
                                   "a report. Exit 0 when every file is clean (warnings "
                                   "allowed), 1 when any has errors.")
    p.add_argument("files", nargs="+", metavar="FILE",
                   help="spec files or folders (every .gear file under them); `-` reads standard input")
    _add_common(p, ("text", "json"))
    p.add_argument("--deny", action="append", choices=("warnings",), default=[],
                   help="`--deny warnings`: exit 1 on any warning too (for CI)")

    p = sub.add_parser("fmt", help="rewrite files in the canonical layout, comments kept",
                       description="Rewrite each FILE (a folder: every .gear file in it) in "
                                   "the canonical layout of docs/language.md; `-` formats "
                                   "standard input to standard output.")
    p.add_argument("files", nargs="+", metavar="FILE", help="spec files or folders; `-` for stdin")
    p.add_argument("--check", action="store_true",
                   help="write nothing; list the files that would change and exit 1 if any")
    p.add_argument("--color", choices=("auto", "always", "never"), default="auto",
                   help="colour diagnostics (default: only on a terminal)")

    p = sub.add_parser("dump", help="print the elaborated mechanism model (stable text)")
    p.add_argument("file", metavar="FILE", help="the spec; `-` reads standard input")
    _add_common(p, ("text",))

    p = sub.add_parser("analyze", help="derive the kinematics and print the report",
                       description="Mobility, closure equations, ratios, speed/torque tables, "
                                   "constraints and pair geometry, with each step shown. Several "
                                   "files (or folders) give one report, each file's headed by its "
                                   "path; the exit status is the worst of them.")
    p.add_argument("files", nargs="+", metavar="FILE",
                   help="spec files or folders (every .gear file under them); `-` reads standard input")
    _add_common(p, ("text", "md", "latex", "html", "json", "datasheet"), ".txt .md .tex .html .json")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="write the report here (its suffix picks the format); `-` is stdout")
    p.add_argument("--train", metavar="NAME", help="only this train of the file")

    p = sub.add_parser("plot", help="plot transmission functions, centrodes, lines of action",
                       description="Write each figure to -o: a folder (default: here), or a "
                                   "file whose suffix (.svg, .png, .pdf) picks the format; "
                                   "several figures to one file name are written beside it "
                                   "as NAME-<figure>.SUFFIX.")
    p.add_argument("file", metavar="FILE", help="the spec; `-` reads standard input")
    _add_common(p, ("svg", "png", "pdf", "both"), ".svg .png .pdf")
    p.add_argument("-o", "--output", metavar="OUT", default=None,
                   help="a folder for the plots, or one file: x.svg, x.png or x.pdf")
    p.add_argument("--train", metavar="NAME", help="only this train of the file")
    p.add_argument("--kind", action="append", choices=("pairs", "lever", "ladder", "ratios", "graph", "all"),
                   help="figures to draw (repeatable): pairs (default), lever, ladder, ratios, graph, all")

    p = sub.add_parser("cad", help="build the solids; export STEP, STL, glTF, DXF or SVG",
                       description="True involute solids, placed and phased in mesh. The "
                                   "output's suffix picks the format (.step, .stl, .gltf/.glb; .dxf/.svg: the gears' "
                                   "mid-plane outlines); "
                                   "`-o -` is refused (the formats are files; name one).")
    p.add_argument("file", metavar="FILE", help="the spec; `-` reads standard input")
    _add_common(p, ("text", "json"))
    p.add_argument("-o", "--output", metavar="OUT", action="append",
                   help="out.step, out.stl, out.gltf, out.dxf or out.svg; repeat it for several "
                        "formats from one build (-o box.step -o box.stl)")
    p.add_argument("--at", metavar="ANGLE", default="0deg",
                   help="pose the train at this input angle, e.g. 15deg")
    p.add_argument("--check", action="store_true",
                   help="verify validity and interference of every mesh and print figures; "
                        "when it fails, -o is not written")
    p.add_argument("--keep", action="store_true",
                   help="with --check: write -o even when the check fails")
    p.add_argument("--train", metavar="NAME", help="the train to build (default: the file's first)")
    p.add_argument("--state", metavar="NAME",
                   help="pose a multi-speed train in this state (default: its first)")

    p = sub.add_parser("codegen", help="write a standalone build123d script of the model")
    p.add_argument("file", metavar="FILE", help="the spec; `-` reads standard input")
    _add_common(p, ("text",))
    p.add_argument("-o", "--output", metavar="OUT", required=True,
                   help="the script to write; a folder: FOLDER/<train>.py; `-`: stdout")
    p.add_argument("--at", metavar="ANGLE", default="0deg",
                   help="the script's ANGLE: pose the train at this input angle, e.g. 15deg")
    p.add_argument("--train", metavar="NAME", help="the train to write (default: the file's first)")
    p.add_argument("--state", metavar="NAME",
                   help="pose a multi-speed train in this state (default: its first)")

    from gearlang.commands import search as search_command, states as states_command
    search_command.add_arguments(sub, _add_common)
    states_command.add_arguments(sub, _add_common)
    from gearlang.commands import lsp as lsp_command
    lsp_command.add_arguments(sub, _add_common)
    parser.commands = dict(sub.choices)
    return parser


YOUNG_GENERATION = 10_000
"""Allocations between the garbage collector's young-generation passes in a `gearlang`
process (Python's default is 700): importing sympy alone makes some 10^6 objects that
every older pass walks again. With it, and no final collection, a cold `check` or
`analyze` spends about a fifth less time (benchmarks/README.md, latency)."""


def run() -> int:
    """The `gearlang` command as a process (the console script, `python -m gearlang`): main()
    with the collector tuned for a short run and no collection at exit (gc.freeze: the
    objects left are the interpreter's to drop). Library and in-process callers keep
    Python's own settings: they call main()."""
    gc.set_threshold(YOUNG_GENERATION, 10, 10)
    try:
        return main()
    finally:
        gc.freeze()


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    from gearlang.commands import common
    from gearlang.limits import using, with_overrides

    common.LOADED.clear()
    _tolerant_output()
    try:
        limits = with_overrides(getattr(args, "limit", []))
    except ValueError as exc:
        parser.error(str(exc))
    with using(limits):
        return _dispatch(parser, args)


def _tolerant_output() -> None:
    """A character that standard output's or error's encoding cannot show (an ASCII locale,
    PYTHONIOENCODING=ascii) is written as a backslash escape (`Gr\\xfcbler`), never a crash;
    files written with -o are UTF-8 whatever the locale."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.reconfigure(errors="backslashreplace")   # type: ignore[union-attr]
        except (AttributeError, ValueError, OSError):   # None (closed), or not a text wrapper
            pass


def _stdin_problem(args: argparse.Namespace) -> int | None:
    """`-` when standard input is closed: exit 2 with `stdin-closed` (the language server,
    whose client is then gone, exits at once); None when there is no such problem."""
    from gearlang.commands.common import STDIN, stdin_closed, stdin_closed_error

    if not stdin_closed():
        return None
    if args.command == "lsp":
        sys.stderr.write("gearlang lsp: standard input is closed: no client to serve\n")
        return EXIT_OK
    named = [getattr(args, "file", None)] + list(getattr(args, "files", None) or [])
    if STDIN not in named:
        return None
    from gearlang.diagnostics.render import render_all

    sys.stderr.write(render_all([stdin_closed_error(args.command)], use_colour(getattr(args, "color", "auto"))))
    return EXIT_USAGE


def _dispatch(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    closed = _stdin_problem(args)
    if closed is not None:
        return closed
    one = getattr(args, "file", None)
    if isinstance(one, str) and one != "-" and Path(one).is_dir():   # a command of one file
        from gearlang.commands.common import usage
        return usage(args.command, f"{one} is a folder; `gearlang {args.command}` takes one .gear file "
                                   f"(`gearlang check {one}` checks every file in it)")
    try:
        if args.command == "check":
            from gearlang.commands.check import run_check
            return run_check(args)
        if args.command == "fmt":
            from gearlang.commands.fmt import run as run_fmt
            return run_fmt(args)
        if args.command == "dump":
            from gearlang.commands.check import run_dump
            return run_dump(args)
        if args.command == "analyze":
            from gearlang.commands.analyze import run as run_analyze
            return run_analyze(args)
        if args.command == "plot":
            from gearlang.commands.plot import run as run_plot
            return run_plot(args)
        if args.command in ("search", "states"):
            from gearlang.commands import search as search_command, states as states_command
            return (search_command if args.command == "search" else states_command).run(args)
        if args.command == "lsp":
            from gearlang.commands import lsp as lsp_command
            return lsp_command.run(args)
        if args.command == "cad":
            from gearlang.commands.cad import run_cad
            return run_cad(args)
        if args.command == "codegen":
            from gearlang.commands.cad import run_codegen
            return run_codegen(args)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return EXIT_OK
    except Exception as exc:  # a bug in gearlang: say so plainly, never a raw traceback
        if os.environ.get("GEARLANG_DEBUG"):
            raise
        from gearlang.commands.common import internal_error
        from gearlang.diagnostics.render import render_all

        sys.stderr.write(render_all([internal_error(exc)], use_colour(getattr(args, "color", "auto"))))
        return EXIT_INTERNAL
    parser.error(f"unknown command {args.command!r}")
    return EXIT_USAGE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
