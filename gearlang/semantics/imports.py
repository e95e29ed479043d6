"""Import resolution: the importing file's folder, then `stdlib/`, then configured paths.

Each file is loaded once (keyed by its real path); cycles are reported with the chain;
a file reached through a symlink that leaves its root is refused. Import paths are
dotted names (the grammar admits no `/`, `..` or absolute paths).
"""

from __future__ import annotations

from gearlang.limits import Limits, current
import os
from dataclasses import field
from pathlib import Path

from gearlang._paths import stdlib_dir
from gearlang.diagnostics import Diagnostics, GearlangError, did_you_mean, error
from gearlang.records import dataclass
from gearlang.source import SourceFile
from gearlang.syntax import ast
from gearlang.syntax.parser import parse


MAX_FILES = Limits().files  # the default; current().files is in force


def display_path(path: Path) -> str:
    """A path as diagnostics show it: relative to the working folder when inside it."""
    try:
        relative = os.path.relpath(path)
    except ValueError:
        return str(path)
    return str(path) if relative.startswith("..") else relative


@dataclass
class LoadedFile:
    """One parsed file and the files its imports name (in order)."""

    source: SourceFile
    tree: ast.File
    folder: Path | None                       # None for text given as a string
    imports: list[tuple[ast.ImportDecl, "LoadedFile"]] = field(default_factory=list)


@dataclass
class Loader:
    """Loads a root file and, transitively, everything it imports."""

    diagnostics: Diagnostics
    include_paths: tuple[Path, ...] = ()
    _by_real: dict[str, LoadedFile] = field(default_factory=dict)
    _stack: list[str] = field(default_factory=list)

    def load_text(self, text: str, path: str = "<string>", folder: Path | None = None) -> LoadedFile | None:
        source = SourceFile.from_text(text, path)
        return self._parse_and_follow(source, folder, key=f"<text:{path}>")

    def load_path(self, path: Path | str, display: str | None = None) -> LoadedFile | None:
        p = Path(path)
        source = self._read(p, display or str(path), None)
        if source is None:
            return None
        return self._parse_and_follow(source, p.resolve().parent, key=os.path.realpath(p))

    # ------------------------------------------------------------ internals
    def _read(self, path: Path, display: str, at: ast.ImportDecl | None) -> SourceFile | None:
        span = at.span if at else None
        try:
            if path.is_dir():
                self.diagnostics.add(error(
                    "import-not-a-file", f"`{display}` is a folder, not a `.gear` file", span,
                    help="import a file; a folder's files are imported one by one"))
                return None
            size = path.stat().st_size
            if size > current().source_chars * 4:
                self.diagnostics.add(error(
                    "file-too-large", f"`{display}` is {size} bytes, over the limit", span,
                    help="split the spec into files that import each other"))
                return None
            return SourceFile.read(path, display)
        except FileNotFoundError:
            self.diagnostics.add(error("file-not-found", f"cannot find `{display}`", span,
                                       help="check the path"))
        except PermissionError:
            self.diagnostics.add(error("unreadable-file", f"cannot read `{display}`: permission denied",
                                       span, help="check the file's permissions"))
        except (UnicodeError, ValueError):
            self.diagnostics.add(error("unreadable-file", f"`{display}` is not UTF-8 text", span,
                                       help="gearlang reads UTF-8 text files"))
        except OSError as exc:
            self.diagnostics.add(error("unreadable-file", f"cannot read `{display}`: {exc.strerror}",
                                       span, help="check the path"))
        return None

    def _parse_and_follow(self, source: SourceFile, folder: Path | None, key: str,
                          at: ast.ImportDecl | None = None) -> LoadedFile | None:
        if key in self._by_real:
            return self._by_real[key]
        limits = current()
        if len(self._by_real) >= limits.files:
            self.diagnostics.add(error("too-many-files", f"more than {limits.files} files imported",
                                       at.span if at else None, help="import fewer files"))
            return None
        if len(self._stack) >= limits.import_depth:
            self.diagnostics.add(error(
                "import-chain-too-long", f"imports nest more than {limits.import_depth} files deep",
                at.span if at else None, help="import the files you need from fewer levels"))
            return None
        try:
            tree = self._parse(source)
        except GearlangError as exc:
            self.diagnostics.extend(exc.diagnostics)
            return None
        loaded = LoadedFile(source, tree, folder)
        self._by_real[key] = loaded
        self._stack.append(key)
        try:
            for decl in tree.decls:
                if isinstance(decl, ast.ImportDecl):
                    target = self._resolve(decl, loaded)
                    if target is not None:
                        loaded.imports.append((decl, target))
        finally:
            self._stack.pop()
        return loaded

    def _parse(self, source: SourceFile) -> ast.File:
        """The syntax tree of one file (gearlang.session keeps a cache of them)."""
        return parse(source)

    def _roots(self, decl: ast.ImportDecl, importer: LoadedFile) -> list[tuple[Path, list[str]]]:
        parts = [p.text for p in decl.path]
        if parts[0] == "std":
            return [(stdlib_dir(), parts[1:])]
        roots = []
        if importer.folder is not None:
            roots.append((importer.folder, parts))
        roots.extend((Path(p), parts) for p in self.include_paths)
        return roots

    def _present(self, candidate: Path) -> bool:
        """Whether an import's candidate file is there to read (a session's unsaved buffers
        count too: gearlang.session)."""
        try:
            return candidate.exists() or candidate.is_symlink()
        except OSError:  # e.g. a name longer than the file system allows
            return False

    def _resolve(self, decl: ast.ImportDecl, importer: LoadedFile) -> LoadedFile | None:
        tried = []
        for root, parts in self._roots(decl, importer):
            if not parts:
                continue
            candidate = root.joinpath(*parts[:-1], parts[-1] + ".gear")
            tried.append(display_path(candidate))
            if not self._present(candidate):
                continue
            real = os.path.realpath(candidate)
            real_root = os.path.realpath(root)
            if os.path.commonpath([real, real_root]) != real_root:
                self.diagnostics.add(error(
                    "import-escapes-root", f"`{decl.dotted}` leads outside its folder `{root}`",
                    decl.span, label="resolves through a link to a file elsewhere",
                    help="imports resolve only in the importing file's folder, stdlib/ and "
                         "GEARLANG_PATH; copy the file into one of them"))
                return None
            if real in self._stack:
                chain = self._stack[self._stack.index(real):] + [real]
                names = [self._by_real[k].source.path if k in self._by_real else k for k in chain]
                self.diagnostics.add(error(
                    "import-cycle", f"`{decl.dotted}` imports itself through a cycle", decl.span,
                    label="this import closes the cycle",
                    notes=("the chain: " + " -> ".join(names),),
                    help="move what both files need into a third file that imports neither"))
                return None
            if real in self._by_real:
                return self._by_real[real]
            source = self._read(candidate, display_path(candidate), decl)
            if source is None:
                return None
            return self._parse_and_follow(source, candidate.resolve().parent, key=real, at=decl)
        where = "stdlib/" if decl.path[0].text == "std" else "the file's folder, GEARLANG_PATH"
        close = self._suggest(decl, importer)
        self.diagnostics.add(error(
            "import-not-found", f"cannot find `{decl.dotted}`", decl.span,
            label="no such file",
            notes=tuple(f"looked for {t}" for t in tried[:4]),
            help=f"did you mean `import {close}`?" if close
            else f"imports resolve in {where}; `std.` names the standard library"))
        return None

    def _suggest(self, decl: ast.ImportDecl, importer: LoadedFile) -> str | None:
        """The nearest existing import path: each part of the dotted name matched, folder by
        folder, against what that folder holds (`std.planetary.simple_planetry` ->
        `std.planetary.simple_planetary`)."""
        prefix = ["std"] if decl.path[0].text == "std" else []
        for root, parts in self._roots(decl, importer):
            folder, fixed = root, []
            for index, part in enumerate(parts):
                last = index == len(parts) - 1
                try:
                    names = sorted(p.stem if last else p.name for p in folder.iterdir()
                                   if (p.suffix == ".gear" and p.is_file()) == last
                                   and (last or p.is_dir()))
                except OSError:
                    break
                if part not in names:
                    hint = did_you_mean(part, names)
                    if hint is None:
                        break
                    part = hint.split("`")[1]
                fixed.append(part)
                folder = folder / part
            else:
                if fixed != parts:
                    return ".".join(prefix + fixed)
        return None

