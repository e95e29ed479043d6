"""The front end in one call: text or file -> checked `Model` plus diagnostics.

syntax (parse, AST) -> semantics (imports, scopes, elaboration, checks) -> model.
"""

from __future__ import annotations

from dataclasses import field
import os
from pathlib import Path
from typing import Iterable

from gearlang.diagnostics import Diagnostic, Diagnostics, GearlangError, Severity
from gearlang.model import Model
from gearlang.records import dataclass
from gearlang.semantics.checks import check_train
from gearlang.semantics.elaborate import TrainElaborator
from gearlang.semantics.imports import LoadedFile, Loader
from gearlang.semantics.scope import ScopeBuilder


@dataclass
class Compilation:
    """The model (None when the file could not be elaborated) and every diagnostic."""

    model: Model | None
    diagnostics: Diagnostics = field(default_factory=Diagnostics)
    by_train: dict[str, list[Diagnostic]] = field(default_factory=dict)
    """The diagnostics each train's elaboration and checks raised (its components' too);
    the others are the file's (imports, top-level params, syntax)."""

    @property
    def ok(self) -> bool:
        return self.model is not None and not self.diagnostics.has_errors

    def train_ok(self, name: str) -> bool:
        """Whether the train can be analysed: no error of its own, none of the file's."""
        own = {id(d) for ds in self.by_train.values() for d in ds}
        file_errors = any(d.severity is Severity.ERROR and id(d) not in own
                          for d in self.diagnostics)
        return self.model is not None and not file_errors and not any(
            d.severity is Severity.ERROR for d in self.by_train.get(name, ()))

    def diagnostics_for(self, name: str) -> list[Diagnostic]:
        """The file's diagnostics and the train's own, in order (not the other trains')."""
        others = {id(d) for train, ds in self.by_train.items() if train != name for d in ds}
        return [d for d in self.diagnostics if id(d) not in others]


def _elaborate(loaded: LoadedFile | None, diagnostics: Diagnostics,
               by_train: dict[str, list[Diagnostic]]) -> Model | None:
    if loaded is None:
        return None
    scope = ScopeBuilder(diagnostics).build(loaded)
    elaborator = TrainElaborator(diagnostics)
    trains = []
    for decl in scope.trains:
        before = len(diagnostics.items)
        train = elaborator.train(decl, scope)
        check_train(train, diagnostics)
        by_train.setdefault(train.name, []).extend(diagnostics.items[before:])
        trains.append(train)
    return Model(loaded.source.path, tuple(trains))


def compile_loaded(loaded: LoadedFile | None, diagnostics: Diagnostics) -> Compilation:
    """Elaborate and check files already loaded (`diagnostics` holds the loader's findings);
    gearlang.session calls it with trees from its cache."""
    by_train: dict[str, list[Diagnostic]] = {}
    return Compilation(_elaborate(loaded, diagnostics, by_train), diagnostics, by_train)


def search_paths(include_paths: Iterable[Path | str] | Path | str) -> tuple[Path, ...]:
    """The import search folders: those given (one path alone is one folder, not its
    letters), then each folder of GEARLANG_PATH, as the command line has them."""
    if isinstance(include_paths, (str, Path)):
        include_paths = (include_paths,)
    given = [Path(p) for p in include_paths]
    env = [Path(p) for p in os.environ.get("GEARLANG_PATH", "").split(os.pathsep) if p]
    return tuple(dict.fromkeys(given + env))


def compile_file(path: str | Path, *, include_paths: Iterable[Path | str] = ()) -> Compilation:
    """Compile the file at `path` (shown in diagnostics as given)."""
    diagnostics = Diagnostics()
    loader = Loader(diagnostics, search_paths(include_paths))
    return compile_loaded(loader.load_path(Path(path), str(path)), diagnostics)


def compile_text(text: str, path: str = "<string>", *, include_paths: Iterable[Path | str] = (),
                 folder: Path | None = None) -> Compilation:
    """Compile spec text; imports resolve in `folder` (if given), stdlib/ and include paths."""
    diagnostics = Diagnostics()
    loader = Loader(diagnostics, search_paths(include_paths))
    return compile_loaded(loader.load_text(text, path, folder), diagnostics)


def looks_like_text(path_or_text: str) -> bool:
    """Spec text rather than a path: it spans lines or opens a block, or it is one line
    that names no file and reads as a statement (`param x = 3`, `import std.x`); a
    one-line name of a missing `.gear` file stays a path (and is "not found")."""
    if "\n" in path_or_text or "{" in path_or_text:
        return True
    one = path_or_text.strip()
    if not one or one.endswith(".gear"):
        return False
    if " " not in one or one.split()[0] not in ("param", "import", "component", "train"):
        return False
    try:
        return not Path(one).exists()
    except (OSError, ValueError):   # a name too long for a path, or a NUL in it: text
        return True


def compile_any(path_or_text: str | Path, *, include_paths: Iterable[Path | str] = ()) -> Compilation:
    """A path (str or Path) or spec text, told apart by shape."""
    if isinstance(path_or_text, Path) or not looks_like_text(path_or_text):
        return compile_file(path_or_text, include_paths=include_paths)
    return compile_text(path_or_text, include_paths=include_paths)


def load(path_or_text: str | Path, *, include_paths: Iterable[Path | str] = ()) -> Model:
    """Compile, or raise GearlangError carrying the diagnostics."""
    compilation = compile_any(path_or_text, include_paths=include_paths)
    if not compilation.ok:
        raise GearlangError(compilation.diagnostics)
    assert compilation.model is not None
    return compilation.model
