"""`gearlang check` and `gearlang dump`: is this file right? (and the elaborated model).

`check` answers with every diagnostic `analyze` would print: the front end's, then, for a
file that compiles, the analysis' own (kinematics, constraints, pairs, requirements: the
hooks of gearlang.analysis.api), without rendering a report. `--deny warnings` makes any
warning fail the check, for CI. The parts of the analysis that only the report shows (speed
table, torque relations, instant centres: no diagnostic comes from them) are not made; so a
train whose symbolic budget would run out in one of them gets that `symbolic-timeout` note
from `analyze` only (docs/limits.md).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import field
from pathlib import Path

from gearlang._version import __version__
from gearlang.commands.common import (EXIT_ERRORS, EXIT_INTERNAL, EXIT_OK, compile_input, display_name,
                                      include_paths, internal_error, spec_files, usage, use_colour)
from gearlang.diagnostics import Diagnostic, Severity
from gearlang.records import dataclass


@dataclass
class Checked:
    """One file's answer: its diagnostics, front end and analysis together."""

    name: str
    diagnostics: list[Diagnostic] = field(default_factory=list)

    def count(self, severity: Severity) -> int:
        return sum(1 for d in self.diagnostics if d.severity is severity)

    @property
    def internal(self) -> bool:
        return any(d.code == "internal-error" for d in self.diagnostics)


def check_file(name: str, paths: list[Path]) -> Checked:
    """Compile `name` (`-` is standard input) and, when it compiles, analyse it as
    `gearlang analyze` does; a failure of gearlang itself is an `internal-error`."""
    from gearlang.analysis.api import analyze_model

    checked = Checked(display_name(name))
    try:
        compilation = compile_input(name, paths)  # `-`: imports resolve in the working folder
        checked.diagnostics.extend(compilation.diagnostics)
        if compilation.model is not None and not compilation.diagnostics.has_errors:
            checked.diagnostics.extend(analyze_model(compilation.model, report=False).diagnostics)
    except Exception as exc:  # noqa: BLE001 - a bug of ours must not show a traceback
        if os.environ.get("GEARLANG_DEBUG"):
            raise
        checked.diagnostics.append(internal_error(exc, f"checking {name}"))
    return checked


def _fails(checked: Checked, deny: list[str]) -> bool:
    return checked.count(Severity.ERROR) > 0 or ("warnings" in deny and checked.count(Severity.WARNING) > 0)


def run_check(args: argparse.Namespace) -> int:
    """Check every file; exit 1 when any has errors (or warnings, with `--deny warnings`),
    3 when gearlang itself failed on one."""
    from gearlang.diagnostics.render import render_all

    deny = list(getattr(args, "deny", None) or [])
    files, empty, unread = spec_files(list(args.files))
    if empty:
        return usage("check", f"no .gear file in {', '.join(empty)}")
    results = [check_file(name, include_paths(args)) for name in files]
    for problem in unread:   # a subfolder the scan could not see: an error, never a silent pass
        results.append(Checked(problem[0], [problem[1]]))
    status = EXIT_OK
    if any(_fails(c, deny) for c in results):
        status = EXIT_ERRORS
    if any(c.internal for c in results):
        status = EXIT_INTERNAL
    if args.format == "json":
        out = {"gearlang": __version__, "files": [
            {"file": c.name, "ok": not _fails(c, deny),
             "diagnostics": [d.to_json() for d in c.diagnostics]} for c in results]}
        print(json.dumps(out, indent=2))
        return status
    colour = use_colour(args.color)
    for c in results:
        if c.diagnostics:
            sys.stderr.write(render_all(c.diagnostics, colour))
    if status == EXIT_OK:
        clean = len(results)
        warnings = sum(c.count(Severity.WARNING) for c in results)
        print(f"gearlang: {clean} file{'s' if clean != 1 else ''} checked, no errors"
              + (f" ({warnings} warning{'s' if warnings != 1 else ''})" if warnings else ""))
    elif "warnings" in deny and not any(c.count(Severity.ERROR) for c in results):
        print("gearlang: warnings denied (--deny warnings)", file=sys.stderr)
    return status


def run_dump(args: argparse.Namespace) -> int:
    """The elaborated model in stable text (what tests/dumps/ hold)."""
    from gearlang.diagnostics.render import render_all

    compilation = compile_input(args.file, include_paths(args))
    if len(compilation.diagnostics):
        sys.stderr.write(render_all(compilation.diagnostics, use_colour(args.color)))
    if compilation.model is None or compilation.diagnostics.has_errors:
        return EXIT_ERRORS
    sys.stdout.write(compilation.model.dump())
    return EXIT_OK
