"""What every command shares: exit statuses, import folders, colour, reading a spec (a
path, a folder of them, or `-` for standard input), output formats picked by the `-o`
suffix, the optional extras (`cad`, `plot`) and the internal-error report."""

from __future__ import annotations

import argparse
import os
import sys
import traceback
from pathlib import Path
from typing import IO

from gearlang.diagnostics import Diagnostic, error

STDIN = "-"
"""The file name that stands for standard input (and, after -o, standard output)."""
STDIN_NAME = "<stdin>"
"""How diagnostics and reports name the spec read from standard input."""

EXIT_OK, EXIT_ERRORS, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3
"""0 compiled (warnings allowed), 1 errors in the input, 2 misuse of the command,
3 a bug in gearlang itself (an `internal-error` diagnostic, never the input's fault)."""


def use_colour(choice: str, stream: IO[str] | None = None) -> bool:
    """`--color always|never` first; else rich's conventions: NO_COLOR (non-empty) turns
    colour off, TERM=dumb or unknown too, FORCE_COLOR (non-empty) turns it on off a
    terminal; otherwise colour only on a terminal."""
    stream = stream or sys.stderr
    if choice == "always":
        return True
    if choice == "never" or os.environ.get("NO_COLOR"):
        return False
    if os.environ.get("TERM", "").lower() in ("dumb", "unknown"):
        return False
    if os.environ.get("FORCE_COLOR"):
        return True
    return bool(getattr(stream, "isatty", lambda: False)())


def display_name(name: str) -> str:
    """How a spec is named in diagnostics and reports: `<stdin>` for `-`."""
    return STDIN_NAME if name == STDIN else name


_stdin_text: str | None = None


def stdin_closed() -> bool:
    """Standard input is closed (`<&-`: Python then has no sys.stdin) or was closed."""
    return sys.stdin is None or bool(getattr(sys.stdin, "closed", False))


def stdin_source() -> tuple[str | None, Diagnostic | None]:
    """Standard input, read once (a command may need the spec twice, e.g. `search --write`)
    as bytes and decoded as a file is (UTF-8, a byte-order mark dropped, NUL bytes refused):
    (text, None), or (None, the `unreadable-file` diagnostic)."""
    global _stdin_text
    if _stdin_text is not None:
        return _stdin_text, None
    if stdin_closed():
        return None, stdin_closed_error()
    try:
        raw = getattr(sys.stdin, "buffer", None)
        data = raw.read() if raw is not None else sys.stdin.read()   # a StringIO in tests
        if isinstance(data, bytes):
            if b"\x00" in data:
                raise UnicodeError("binary input (contains NUL bytes)")
            data = data.decode("utf-8-sig")
    except (UnicodeError, ValueError):
        return None, error("unreadable-file", f"`{STDIN_NAME}` is not UTF-8 text", None,
                           help="gearlang reads UTF-8 text files; convert it first, e.g. "
                                "`iconv -f latin1 -t utf-8 spec.gear | gearlang check -`")
    except OSError as exc:
        return None, error("unreadable-file", f"cannot read `{STDIN_NAME}`: {exc.strerror or exc}",
                           None, help="name the spec's file in place of `-`")
    _stdin_text = data
    return data, None


def stdin_text() -> str:
    """Standard input's text, after stdin_source() read it without a problem."""
    text, problem = stdin_source()
    if text is None:
        raise UnicodeError(problem.message if problem else "standard input is unreadable")
    return text


def stdin_closed_error(command: str = "check") -> Diagnostic:
    """`-` names standard input, and it is closed: a misuse of the command (exit 2)."""
    run = {"codegen": "codegen - -o model.py", "cad": "cad - -o out.step"}.get(command, f"{command} -")
    return error("stdin-closed", "standard input is closed, so `-` names no spec", None,
                 help=f"pipe the spec in (`gearlang {run} < spec.gear`) or name its file "
                      f"in place of `-`")


LOADED: list[str] = []
"""Every file the compilations of this command read (real paths): what -o must not name."""


def _remember(loaded: object) -> None:
    seen = {id(loaded)}
    todo = [loaded]
    while todo:
        one = todo.pop()
        path = getattr(getattr(one, "source", None), "path", "")
        if path and not path.startswith("<"):
            LOADED.append(os.path.realpath(path))
        for _, target in getattr(one, "imports", ()):
            if id(target) not in seen:
                seen.add(id(target))
                todo.append(target)


def compile_input(name: str, paths: list[Path]):
    """Compile the spec `name` (a path, or `-`: standard input named `<stdin>`, whose
    imports resolve in the working folder); returns gearlang.frontend's Compilation. The
    files it read are added to LOADED."""
    from gearlang.diagnostics import Diagnostics
    from gearlang.frontend import Compilation, compile_loaded, search_paths
    from gearlang.semantics.imports import Loader

    diagnostics = Diagnostics()
    loader = Loader(diagnostics, search_paths(paths))
    if name == STDIN:
        text, problem = stdin_source()
        if text is None:
            assert problem is not None  # stdin_source: no text comes with its problem
            diagnostics.add(problem)
            return Compilation(None, diagnostics)
        loaded = loader.load_text(text, STDIN_NAME, Path.cwd())
    else:
        loaded = loader.load_path(Path(name), name)
    _remember(loaded)
    return compile_loaded(loaded, diagnostics)


def spec_files(names: list[str]) -> tuple[list[str], list[str], list[tuple[str, Diagnostic]]]:
    """The files named, a folder standing for every `.gear` file under it (sorted; a
    dangling `x.gear` link too, which then is `file-not-found`); returns (files, folders
    that hold none, (folder, its `unreadable-file` diagnostic) for each subfolder that cannot
    be read)."""
    out: list[str] = []
    empty: list[str] = []
    problems: list[tuple[str, Diagnostic]] = []
    for name in names:
        if name != STDIN and Path(name).is_dir():
            found = [str(p) for p in sorted(Path(name).rglob("*.gear"))
                     if p.is_file() or (p.is_symlink() and not p.exists())]
            unread: list[OSError] = []
            for _ in os.walk(name, onerror=unread.append):
                pass
            for exc in unread:
                problems.append((str(exc.filename), error("unreadable-file", f"cannot read the folder `{exc.filename}`: "
                                      f"{exc.strerror or exc}", None,
                                      help=f"make it readable (`chmod u+rx {exc.filename}`), or name "
                                           "the files to check one by one")))
            out.extend(found)
            if not found and not unread:
                empty.append(name)
        else:
            out.append(name)
    return out, empty, problems


def unknown_train(name: str, known: list[str]) -> Diagnostic:
    """`--train NAME` names no train of the file (a misuse: the commands exit 2)."""
    from gearlang.diagnostics import did_you_mean

    return error("unknown-train", f"no train `{name}` in this file", None,
                 notes=(f"trains: {', '.join(known) or 'none'}",),
                 help=did_you_mean(name, known) or "pass one of the file's train names to --train")


def usage(command: str, message: str) -> int:
    """A misuse of the command: one line on stderr, exit status 2."""
    sys.stderr.write(f"gearlang {command}: error: {message}\n")
    return EXIT_USAGE


def format_for(command: str, output: str | None, explicit: str | None, suffixes: dict[str, str],
               default: str) -> tuple[str | None, str | None]:
    """The output format: `--format` when given, else the one `-o`'s suffix names, else
    `default`; (format, None) or (None, the usage error) when the two disagree or the
    suffix names no format and `--format` is absent."""
    suffix = Path(output).suffix.lower() if output and output != STDIN else ""
    implied = suffixes.get(suffix)
    if explicit is not None:
        if implied is not None and implied != explicit:
            return None, (f"-o {output} asks for {implied} (its suffix) but --format is "
                          f"{explicit}; drop one, or make them agree")
        return explicit, None
    if suffix and implied is None:
        known = ", ".join(sorted(suffixes))
        return None, (f"cannot tell the format of -o {output} from its suffix ({known}); "
                      f"pass --format")
    return implied or default, None


EXTRAS = {"cad": ("build123d", "OCP"), "plot": ("matplotlib",)}
"""The optional parts of the install and the top-level modules only they bring."""


def missing_extra(extra: str, command: str) -> Diagnostic | None:
    """The `missing-extra` diagnostic when the `extra`'s libraries cannot be imported
    (an analysis-only install, or a library they need is absent), else None."""
    import importlib

    for module in EXTRAS[extra]:
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as exc:  # it, or a library it needs, is not installed
            return error("missing-extra", f"`gearlang {command}` needs the `{extra}` extra "
                         f"(`{exc.name}` is not installed)", None,
                         help=f"install it: pip install 'gearlang-compiler[{extra}]' "
                              f"(in a checkout: pip install -e '.[{extra}]')")
    return None


def include_paths(args: argparse.Namespace) -> list[Path]:
    """The folders imports resolve in after the file's own and stdlib/: -I, then GEARLANG_PATH."""
    paths = [Path(p) for p in getattr(args, "include_path", [])]
    env = os.environ.get("GEARLANG_PATH", "")
    paths.extend(Path(p) for p in env.split(os.pathsep) if p)
    return paths


def internal_error(exc: BaseException, doing: str = "") -> Diagnostic:
    """An unexpected exception as the `internal-error` diagnostic: a bug of ours, named as such."""
    where = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
    at = f" at {Path(where.filename).name}:{where.lineno}" if where else ""
    what = f"gearlang failed while {doing}" if doing else "gearlang failed"
    return error("internal-error", f"{what}: {type(exc).__name__}: {exc}{at}", None,
                 help="this is a bug in gearlang, not in your file; please report it with the "
                      "file that triggers it (set GEARLANG_DEBUG=1 for the traceback)")
