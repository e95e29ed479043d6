"""Where a command writes, checked before the work: `-o` and `--write` must name a place
that can be written (a folder that exists or can be made, writable, a name the file system
takes), and never a file the command reads (its spec, or a file the spec imports).

Every refusal is a diagnostic and a misuse of the command: exit status 2. The checks run
before the long build or sweep where they can, so a typo in `-o` costs a second, not the
whole run; a write that still fails at the end (the disk filled) is reported the same way.
gearlang.atomic says how a device, a FIFO or a symbolic link is written.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Iterable

from gearlang.atomic import resolve
from gearlang.diagnostics import Diagnostic, error


def _shown(path: Path) -> str:
    """A path as messages show it: relative to the working folder when inside it."""
    relative = os.path.relpath(path)
    return str(path) if relative.startswith("..") else relative


def _name_max(folder: Path) -> int:
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        return 255


def _probe(folder: Path) -> str | None:
    """Why nothing can be created in `folder` (an existing one), or None."""
    try:
        fd, name = tempfile.mkstemp(prefix=".gl-", dir=folder)
    except OSError as exc:
        return exc.strerror or str(exc)
    os.close(fd)
    os.unlink(name)
    return None


def _existing(folder: Path) -> tuple[Path, list[str]]:
    """The nearest folder of `folder` (itself included) that exists, and the names below
    it that a write would create."""
    made: list[str] = []
    while not folder.exists() and not folder.is_symlink() and folder != folder.parent:
        made.insert(0, folder.name)
        folder = folder.parent
    return folder, made


def _folder_problem(folder: Path) -> tuple[str, str] | None:
    """(why, help) when `folder` cannot hold new files (made as needed), else None."""
    base, made = _existing(folder)
    if not base.is_dir():
        return (f"`{_shown(base)}` is a file, not a folder",
                "name a path whose folders are folders (or remove the file)")
    limit = _name_max(base)
    for name in made:
        if len(os.fsencode(name)) > limit:
            return (f"the folder name `{name[:40]}...` is {len(os.fsencode(name))} bytes, over the "
                    f"file system's limit of {limit}", "choose a shorter name")
    why = _probe(base)
    if why is not None:
        return (f"cannot create files in `{_shown(base)}`: {why}",
                f"make it writable (`chmod u+w {_shown(base)}`) or choose another folder")
    return None


def file_problem(output: str, code: str, what: str, example: str) -> Diagnostic | None:
    """Why the file `output` cannot be written (its folder missing or unwritable, a folder
    in its place, a name too long), as the diagnostic `code`; None when it can. `what`
    names the file in the message ("the report"), `example` is a file name to suggest."""
    if output.endswith(("/", os.sep)):
        return error(code, f"cannot write {what} to `{output}`: it names a folder", None,
                     help=f"-o takes a file here, e.g. -o {example}")
    real, direct = resolve(output)
    if direct:
        return None
    if real.parent.is_dir() and len(os.fsencode(real.name)) > _name_max(real.parent):
        return error(code, f"cannot write {what} to `{output}`: its name is {len(os.fsencode(real.name))} "
                     f"bytes, over the file system's limit of {_name_max(real.parent)}", None,
                     help="choose a shorter name for -o")
    if real.is_dir():
        return error(code, f"cannot write {what} to `{output}`: it is a folder", None,
                     help=f"name a file in it, e.g. -o {Path(output) / example}")
    if not real.parent.exists():
        folder = _shown(real.parent)
        return error(code, f"cannot write {what} to `{output}`: the folder `{folder}` does not "
                     "exist", None, help=f"create it first (`mkdir -p {folder}`), or choose "
                                         "another path for -o")
    problem = _folder_problem(real.parent)
    if problem is not None:
        return error(code, f"cannot write {what} to `{output}`: {problem[0]}", None, help=problem[1])
    return None


def folder_problem(folder: str, code: str, what: str, option: str = "-o") -> Diagnostic | None:
    """Why `folder` cannot hold the files (made as needed): None when it can."""
    if Path(folder).exists() and not Path(folder).is_dir():
        return error(code, f"cannot write {what} into `{folder}`: it is a file, not a folder",
                     None, help=f"{option} takes a folder here; name one that is not a file")
    problem = _folder_problem(Path(folder))
    if problem is not None:
        return error(code, f"cannot write {what} into `{folder}`: {problem[0]}", None, help=problem[1])
    return None


def clash(output: str | Path, read: Iterable[str], instead: str) -> Diagnostic | None:
    """The `output-is-input` diagnostic when `output` is (the same file as) one the command
    reads, so writing it would destroy the spec; `instead` is a path to suggest."""
    try:
        if not os.path.exists(output):
            return None
        for name in read:
            if name and os.path.exists(name) and os.path.samefile(output, name):
                return error("output-is-input", f"`{output}` would overwrite `{name}`, which this "
                             "command reads (the spec or a file it imports)", None,
                             help=f"write somewhere else, e.g. -o {instead}")
    except OSError:
        return None
    return None
