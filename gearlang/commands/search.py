"""`gearlang search FILE`: find the designs of a train's searched parameters.

Compile, close the train once symbolically (gearlang.search.compile), sweep the space in
chunks in-process, on a `distributed.LocalCluster` (`--workers N`) or an existing Dask
cluster (`--scheduler ADDRESS`), re-verify the kept designs with the full analysis, print
them (text or `--format json`), and optionally write them (`-o results.json|results.csv`,
`--write DIR` as filled-in `.gear` files). A progress bar on a terminal shows the
candidates done and the best so far; Ctrl-C stops the sweep and keeps what was found.
Exit 0 when the search ran (even with no design found), 1 for errors in the input, 2 for a
misuse of the command, 3 for a bug in gearlang.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gearlang.atomic import write_text

from gearlang.commands.common import (EXIT_ERRORS, EXIT_INTERNAL, EXIT_OK, EXIT_USAGE, LOADED, STDIN,
                                      compile_input, display_name, include_paths, internal_error,
                                      stdin_text, use_colour)
from gearlang.commands.outputs import clash, file_problem, folder_problem
from gearlang.diagnostics import Diagnostic, Severity, did_you_mean, error

if TYPE_CHECKING:   # a type only: the search package loads when the command runs
    from gearlang.search.deny import Deny


def add_arguments(sub: Any, add_common: Any) -> None:
    """The `search` subcommand's arguments (cli.py calls this)."""
    p = sub.add_parser("search", help="search the train's `param X in ...` for designs",
                       description="Find the values of the searched parameters (`param Ns in 12..60`) "
                                   "that meet every `require`, best first by the `search { minimize "
                                   "... }` objectives; each kept design is re-verified by the full "
                                   "analysis.")
    p.add_argument("file", metavar="FILE", help="the spec; `-` reads standard input")
    add_common(p, ("text", "json"))
    p.add_argument("--train", metavar="NAME", help="search this train (default: the first with a search)")
    p.add_argument("--keep", metavar="K", type=int, help="how many designs to keep (default: the "
                   "block's `keep`, else 20)")
    group = p.add_mutually_exclusive_group()
    group.add_argument("--workers", metavar="N", type=int,
                       help="run on a local Dask cluster of N worker processes")
    group.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on an existing Dask cluster, e.g. tcp://10.0.0.5:8786")
    p.add_argument("-o", "--output", metavar="OUT", help="also write the results: results.json or results.csv")
    p.add_argument("--write", metavar="DIR", help="write each kept design as DIR/<train>_<rank>.gear")
    p.add_argument("--progress", choices=("auto", "always", "never"), default="auto",
                   help="the progress bar (default: on a terminal)")
    p.add_argument("--deny", metavar="WARNING", action="append", default=[],
                   help="drop every design whose full analysis gives this warning and search on for "
                        "others: `warnings` for any, or a code such as `undercut`; repeatable")


def _pick_train(model: Any, name: str | None) -> tuple[Any, Diagnostic | None]:
    trains = list(model.trains)
    if name is not None:
        for train in trains:
            if train.name == name:
                return train, None
        known = [t.name for t in trains]
        return None, error("unknown-train", f"no train `{name}` in this file", None,
                           notes=(f"trains: {', '.join(known) or 'none'}",),
                           help=did_you_mean(name, known) or "pass one of the file's train names to --train")
    for train in trains:
        if train.search is not None:
            return train, None
    for train in trains:
        if any(p.domain is not None for p in train.params.values()):
            return train, None
    if not trains:
        return None, error("nothing-to-search", "the file declares no train", None,
                           help="declare a train with a searched parameter: `param Ns in 12..60`")
    return trains[0], None


class _Bar:
    """A rich progress bar on stderr: candidates done / total and the best so far."""

    def __init__(self, enabled: bool, forced: bool = False):
        self.enabled = enabled
        self.forced = forced        # `--progress always`: drawn even when stderr is no terminal
        self.progress: Any = None
        self.task: Any = None

    def __enter__(self) -> "_Bar":
        if self.enabled:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            self.progress = Progress(TextColumn("search"), BarColumn(), MofNCompleteColumn(),
                                     TimeElapsedColumn(), TextColumn("{task.fields[best]}"),
                                     console=Console(stderr=True, force_terminal=self.forced or None),
                                     transient=True)
            self.progress.__enter__()
        return self

    def __call__(self, done: int, total: int, best: Any, problem: Any) -> None:
        if self.progress is None:
            return
        if self.task is None:
            self.task = self.progress.add_task("search", total=total, best="")
        text = ""
        if best is not None:
            shown = ", ".join(f"{a.name}={float(v):g}" for a, v in zip(problem.space.axes, best.values))
            text = f"best: {shown}"
        self.progress.update(self.task, completed=done, best=text)

    def __exit__(self, *exc: Any) -> None:
        if self.progress is not None:
            self.progress.__exit__(*exc)


def run(args: argparse.Namespace) -> int:
    """The `search` command; returns the exit status."""
    from gearlang.diagnostics.render import render_all

    colour = use_colour(getattr(args, "color", "auto") or "auto")
    fmt = getattr(args, "format", "text") or "text"
    output = getattr(args, "output", None)
    if output == STDIN:
        sys.stderr.write("gearlang search: error: the results print on stdout already; leave out "
                         "-o (with --format json for JSON), or name a results.json or results.csv\n")
        return EXIT_USAGE
    if output and Path(output).suffix.lower() not in (".json", ".csv"):
        sys.stderr.write(f"gearlang search: error: -o takes results.json or results.csv, not {output!r}\n")
        return EXIT_USAGE
    if (args.keep is not None and args.keep < 1) or (args.workers is not None and args.workers < 1):
        sys.stderr.write("gearlang search: error: --keep and --workers take a positive number\n")
        return EXIT_USAGE
    from gearlang.search.deny import parse

    deny, wrong = parse(getattr(args, "deny", None))
    if wrong is not None:
        sys.stderr.write(f"gearlang search: error: {wrong}\n")
        return EXIT_USAGE
    refused = None   # before the sweep: a typo in -o or --write costs a second
    if output:
        refused = file_problem(output, "cannot-write-report", "the results", "results.json") or \
            clash(output, [args.file], "results.json")
    if refused is None and args.write:
        refused = folder_problem(args.write, "cannot-write-file", "the designs", "--write")
    if refused is not None:
        sys.stderr.write(render_all([refused], colour))
        return EXIT_USAGE
    diagnostics: list[Diagnostic] = []
    try:
        compilation = compile_input(args.file, include_paths(args))
        diagnostics = list(compilation.diagnostics)
        if compilation.model is None or compilation.diagnostics.has_errors:
            sys.stderr.write(render_all(diagnostics, colour))
            return EXIT_ERRORS
        train, problem_diag = _pick_train(compilation.model, args.train)
        if problem_diag is not None:
            sys.stderr.write(render_all(diagnostics + [problem_diag], colour))
            # no train at all is a misuse of `search`, as of `states` and `cad`
            return EXIT_USAGE if problem_diag.code in ("unknown-train", "nothing-to-search") else EXIT_ERRORS
        refused = _overwrites_input(args, output, train.name)
        if refused is not None:
            sys.stderr.write(render_all(diagnostics + [refused], colour))
            return EXIT_USAGE
        return _search(args, train, diagnostics, fmt, output, colour, deny)
    except KeyboardInterrupt:
        return 130
    except Exception as exc:  # noqa: BLE001 - a bug of ours must not show a traceback
        if os.environ.get("GEARLANG_DEBUG"):
            raise
        sys.stderr.write(render_all(diagnostics + [internal_error(exc, "searching")], colour))
        return EXIT_INTERNAL


def _search(args: argparse.Namespace, train: Any, diagnostics: list[Diagnostic], fmt: str,
            output: str | None, colour: bool, deny: "Deny | None" = None) -> int:
    from gearlang.diagnostics.render import render_all
    from gearlang.search.compile import SearchError, compile_problem
    from gearlang.search.deny import none_survive, spec_denied
    from gearlang.report.printing import report_path
    from gearlang.search.output import text_table, to_csv, to_json, values_text, write_designs
    from gearlang.search.run import SchedulerUnreachable, search

    try:
        problem = compile_problem(train, keep=args.keep)
    except SearchError as exc:
        sys.stderr.write(render_all(diagnostics + exc.diagnostics, colour))
        return EXIT_ERRORS
    shown = [d for d in diagnostics if d.severity is not Severity.NOTE]
    spec_wide = spec_denied(train, shown, deny) if deny is not None else None
    if spec_wide is not None:   # the spec's own warnings: every design would have them
        sys.stderr.write(render_all(shown + [spec_wide], colour))
        return EXIT_ERRORS
    if shown and fmt != "json":
        sys.stderr.write(render_all(shown, colour))
    choice = getattr(args, "progress", "auto")
    bar_on = choice == "always" or (choice == "auto" and sys.stderr.isatty() and fmt != "json")
    try:
        with _Bar(bar_on, forced=choice == "always") as bar:
            result = search(train, problem, workers=args.workers, scheduler=args.scheduler, progress=bar,
                            deny=deny)
    except SearchError as exc:   # found while the designs were analysed (an objective's measure)
        sys.stderr.write(render_all(diagnostics + exc.diagnostics, colour))
        return EXIT_ERRORS
    except SchedulerUnreachable as exc:
        sys.stderr.write(render_all([error(
            "scheduler-unreachable", f"cannot reach a Dask scheduler at `{exc.address}`: "
            f"{type(exc.cause).__name__}: {exc.cause}", None,
            help="start one (`dask scheduler`, then `dask worker ADDRESS` on each machine) and "
                 "pass its address, e.g. --scheduler tcp://10.0.0.5:8786; or run here with "
                 "--workers N")], colour))
        return EXIT_USAGE   # where the command is told to run, not the spec
    if result.stopped_verifying:   # Ctrl-C while the kept designs were re-verified
        shown_so_far = to_json(result, problem, report_path(display_name(str(args.file))), shown, [])
        sys.stdout.write(json.dumps(shown_so_far, indent=2, ensure_ascii=False) + "\n" if fmt == "json"
                         else text_table(result, problem))
        sys.stderr.write("gearlang search: interrupted while re-verifying the designs; "
                         + (f"-o {output} " if output else "") + ("and " if output and args.write else "")
                         + (f"--write {args.write} " if args.write else "")
                         + ("not written\n" if output or args.write else "nothing written\n"))
        return 130
    written: list[str] = []
    if args.write:
        text = stdin_text() if args.file == STDIN else Path(args.file).read_text(encoding="utf-8")
        try:
            written, missing = write_designs(args.write, text, train, problem, result,
                                             display_name(str(args.file)))
        except OSError as exc:
            sys.stderr.write(render_all([error(
                "cannot-write-file", f"cannot write the designs into `{args.write}`: "
                f"{exc.strerror or exc}", None, help="choose a writable folder for --write")], colour))
            return EXIT_USAGE
        if missing:
            result.notes.append("declared in an imported file, left as written: "
                                + ", ".join(f"`{m}`" for m in missing))
        stale = sorted(p.name for p in Path(args.write).glob(f"{train.name}_*.gear")
                       if p.stem[len(train.name) + 1:].isdigit() and str(p) not in written)
        if stale:   # an earlier run's designs: said, not deleted (they may be the user's now)
            result.notes.append(f"{args.write} also holds {len(stale)} design file(s) of an earlier "
                                f"run, not this search's: {', '.join(stale[:5])}"
                                + (", ..." if len(stale) > 5 else ""))
    status = EXIT_OK
    if deny is not None and result.denied and not result.designs and not result.interrupted:
        best = values_text(result.best_denied, problem) if result.best_denied else ""
        dropped = none_survive(train, result, deny, best)   # every solution had a denied warning
        shown = shown + [dropped]
        status = EXIT_ERRORS
        if fmt != "json":
            sys.stderr.write(render_all([dropped], colour))
    data = to_json(result, problem, report_path(display_name(str(args.file))), shown, written)
    if fmt == "json":
        sys.stdout.write(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    else:
        sys.stdout.write(text_table(result, problem))
        if written:
            sys.stdout.write(f"wrote {len(written)} designs to {args.write}\n")
    if output:
        body = to_csv(result, problem) if output.lower().endswith(".csv") else \
            json.dumps(data, indent=2, ensure_ascii=False) + "\n"
        try:
            write_text(output, body)   # whole or not at all (gearlang.atomic)
        except OSError as exc:
            sys.stderr.write(render_all([error(
                "cannot-write-report", f"cannot write the results to `{output}`: {exc.strerror or exc}",
                None, help="choose a writable path for -o")], colour))
            return EXIT_USAGE
    return status


def _overwrites_input(args: argparse.Namespace, output: str | None, train: str) -> Diagnostic | None:
    """`output-is-input` when -o, or a design `--write` would write (DIR/<train>_<n>.gear),
    is a file the compilation read."""
    refused = clash(output, LOADED, "results.json") if output else None
    if refused is None and args.write and Path(args.write).is_dir():
        for read in LOADED:
            name = Path(read).name
            if Path(read).parent.exists() and os.path.samefile(Path(read).parent, args.write) and \
                    name.startswith(f"{train}_") and name[len(train) + 1:-5].isdigit() and name.endswith(".gear"):
                return error("output-is-input", f"--write {args.write} would write over `{read}`, which "
                             "this command reads: a design is named <train>_<rank>.gear", None,
                             help=f"write the designs into another folder, e.g. --write {args.write.rstrip('/')}-designs")
    return refused
