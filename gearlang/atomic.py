"""Writes that lose nothing: every file a command writes appears whole or not at all.

A report, a plot, a STEP file or a generated script is written to a temporary file in the
target's own folder (so the final rename stays on one file system and is atomic), flushed
to disk, then renamed over the target. An interrupted or failed run leaves the old file as
it was and no half-written one behind.

A symbolic link is written through: the file it points at is replaced (atomically, as
above) and the link stays. A target that is not a regular file (a character device such
as /dev/null, a FIFO, a terminal), or one reached through /dev or /proc (/dev/stdout,
/proc/self/fd/1), is opened and written straight into, as a shell's `>` would: renaming
a file over it would destroy the device or the FIFO and never reach its reader.

The temporary file's name is short (`.gl-XXXXXXXX` and the target's suffix), so a target
whose own name fits the file system's limit can always be written.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from pathlib import Path
from typing import Callable, Iterator

_SPECIAL = ("/dev/", "/proc/")
"""Folders whose files are devices or the kernel's views of open files, never replaced."""


def resolve(target: str | os.PathLike[str]) -> tuple[Path, bool]:
    """(the path a write of `target` lands on, whether it is written straight into):
    symbolic links followed to their end (a dangling one: the file it names), and
    `direct` for a non-regular file or one under /dev or /proc, or reached through them."""
    path = Path(os.path.abspath(target))
    for _ in range(40):   # the kernel's own limit on a chain of links
        if str(path).startswith(_SPECIAL):
            return Path(target), True
        try:
            info = os.lstat(path)
        except OSError:   # missing, under a file, a name too long: the write says
            return path, False
        if stat.S_ISLNK(info.st_mode):
            path = Path(os.path.abspath(path.parent / os.readlink(path)))
            continue
        return path, not stat.S_ISREG(info.st_mode) and not stat.S_ISDIR(info.st_mode)
    return Path(target), False   # a loop: the write fails with the system's own ELOOP


def _suffix(target: Path) -> str:
    """The target's suffix (writers such as OCCT pick the format by it), when it is short."""
    return target.suffix if 0 < len(target.suffix) <= 16 else ".tmp"


@contextlib.contextmanager
def replacing(target: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path beside `target`; renamed over it when the block ends without error.

    For writers that want a path of their own (OCCT, matplotlib): they write the temporary
    file, and only a finished one replaces the target. On any exception it is removed.
    A target written straight into (a device, a FIFO, /dev/stdout) gets the finished
    temporary file's bytes copied into it; the temporary file is then made in the system's
    temporary folder.
    """
    real, direct = resolve(target)
    folder = real.parent if not direct else None
    fd, name = tempfile.mkstemp(prefix=".gl-", suffix=_suffix(real), dir=folder)
    os.close(fd)
    temporary = Path(name)
    try:
        yield temporary
        if direct:
            _copy_into(temporary, real)
            temporary.unlink()
            return
        _flush(temporary)
        mode = _mode_of(real)
        os.replace(temporary, real)
        os.chmod(real, mode)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            temporary.unlink()
        raise


def write_text(target: str | os.PathLike[str], text: str) -> None:
    """`Path.write_text` (UTF-8), atomically."""
    write_bytes(target, text.encode("utf-8"))


def write_bytes(target: str | os.PathLike[str], data: bytes) -> None:
    """`Path.write_bytes`, atomically (straight into a device or FIFO)."""
    real, direct = resolve(target)
    if direct:
        with open(real, "wb") as out:
            out.write(data)
        return
    with replacing(real) as temporary:
        temporary.write_bytes(data)


def write_with(target: str | os.PathLike[str], writer: Callable[[Path], object]) -> None:
    """Let `writer(path)` write a temporary file, then put it in place of `target`."""
    with replacing(target) as temporary:
        writer(temporary)


def _copy_into(source: Path, target: Path) -> None:
    with open(source, "rb") as data, open(target, "wb") as out:
        while chunk := data.read(1 << 20):
            out.write(chunk)


def _flush(path: Path) -> None:
    with open(path, "rb+") as handle:
        os.fsync(handle.fileno())


def _mode_of(target: Path) -> int:
    """An existing file keeps its permissions; a new one gets the umask's usual 0o666 & ~umask
    (mkstemp would leave 0o600, which no other write of the user's would give it)."""
    try:
        return target.stat().st_mode & 0o777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask
