"""`gearlang fmt [--check] FILE...`: rewrite specs in the canonical layout (gearlang.syntax.format).

Without `--check` each file that changes is rewritten atomically (a temporary file in the
same folder, then a rename), so an interrupted run never leaves half a spec; `-` reads
standard input and writes the result to standard output. With `--check` nothing is
written: the files that would change are listed and the exit status is 1.
A file with a syntax error is left alone and reported (exit 1).
"""

from __future__ import annotations

import argparse
import errno
import stat
import sys
from pathlib import Path

from gearlang import atomic
from gearlang.commands.common import EXIT_ERRORS, EXIT_OK, spec_files, stdin_source, usage, use_colour
from gearlang.diagnostics import Diagnostic, GearlangError, error


def _read(name: str) -> tuple[str | None, Diagnostic | None]:
    """The file's text exactly (a byte-order mark kept: the layout keeps it too), or the
    diagnostic the front end gives a file it cannot read; `-` is standard input."""
    if name == "-":
        return stdin_source()
    path = Path(name)
    if not path.exists():
        return None, error("file-not-found", f"cannot find `{name}`", None, help="check the path")
    try:
        raw = path.read_bytes()
        if b"\x00" in raw:
            raise UnicodeError("binary file (contains NUL bytes)")
        return raw.decode("utf-8"), None
    except PermissionError:
        return None, error("unreadable-file", f"cannot read `{name}`: permission denied", None,
                           help="check the file's permissions")
    except UnicodeError:
        return None, error("unreadable-file", f"`{name}` is not UTF-8 text", None,
                           help="gearlang reads UTF-8 text files")
    except OSError as exc:
        return None, error("unreadable-file", f"cannot read `{name}`: {exc.strerror or exc}", None,
                           help="check the path")


def write_atomically(path: Path, text: str) -> None:
    """Replace `path` by `text` whole or not at all (gearlang.atomic: a symbolic link keeps
    pointing at its rewritten target, the file keeps its mode). A file without its owner's
    write bit is refused (PermissionError), as it would be for a user other than root: the
    rename could otherwise replace a file its owner marked read-only."""
    if not path.resolve().stat().st_mode & stat.S_IWUSR:
        raise PermissionError(errno.EACCES, "the file is read-only", str(path))
    atomic.write_text(path, text)


def run(args: argparse.Namespace) -> int:
    """The `fmt` command; returns the exit status."""
    from gearlang.diagnostics.render import render_all
    from gearlang.syntax.format import format_source

    colour = use_colour(getattr(args, "color", "auto") or "auto")
    check = bool(getattr(args, "check", False))
    status = EXIT_OK
    files, empty, unread = spec_files(list(args.files))
    if empty:   # as `check` says it
        return usage("fmt", f"no .gear file in {', '.join(empty)}")
    if unread:   # a subfolder the scan could not see: an error, never a silent pass
        sys.stderr.write(render_all([d for _, d in unread], colour))
        status = EXIT_ERRORS
    for name in files:
        text, problem = _read(name)
        if problem is not None or text is None:
            sys.stderr.write(render_all([problem] if problem else [], colour))
            status = EXIT_ERRORS
            continue
        display = "<stdin>" if name == "-" else name
        try:
            formatted = format_source(text, display)
        except GearlangError as exc:
            sys.stderr.write(render_all(list(exc.diagnostics), colour))
            status = EXIT_ERRORS
            continue
        changed = formatted != text
        if check:
            if changed:
                print(f"would reformat {display}")
                status = EXIT_ERRORS
        elif name == "-":
            sys.stdout.write(formatted)
        elif changed:
            try:
                write_atomically(Path(name), formatted)
            except OSError as exc:
                sys.stderr.write(render_all([error(
                    "cannot-write-file", f"cannot rewrite `{name}`: {exc.strerror or exc}", None,
                    help="make the file and its folder writable, or run `gearlang fmt --check`")],
                    colour))
                status = EXIT_ERRORS
                continue
            sys.stderr.write(f"reformatted {name}\n")
    return status
