"""A warm compiler for editors: `Session` keeps parse trees, models and analyses by content.

The language server (gearlang.lsp) asks the same questions again and again as the user
types. A session answers from caches keyed by what the answer depends on, never by time:

- a parse tree by the hash of its file's text (and the name diagnostics show it under), so
  the stdlib and every unchanged import are parsed once;
- an elaborated `Compilation` by the fingerprint of every file loaded for it (each text's
  hash, how its imports resolved) and the loader's own findings, so an edit to any imported
  file, saved or in an unsaved buffer, changes the answer;
- an `AnalysisResult` by the same fingerprint, and the analysis proper by the model's
  content, spans aside (gearlang.session.reuse): an edit to a comment or to whitespace
  elaborates to the same content, and the analysis is moved onto the new spans, not made
  again.

Files on disk are re-read on every question (a few stat and read calls): an edit saved by
another program is seen at once. Unsaved buffers are given with `update(uri, text)`.
"""

from __future__ import annotations

import hashlib
import json
import os
import threading
from collections import OrderedDict
from dataclasses import field, replace
from pathlib import Path
from typing import Any, Callable, Generic, Hashable, Iterable, TypeVar
from urllib.parse import unquote, urlparse

from gearlang.analysis.api import analyze_model, analyze_train
from gearlang.analysis.deadline import TrainBudget
from gearlang.analysis.requirements import requirement_text
from gearlang.analysis.result import AnalysisResult, TrainAnalysis
from gearlang.diagnostics import Diagnostic, Diagnostics, GearlangError
from gearlang.frontend import Compilation, compile_loaded, looks_like_text, search_paths
from gearlang.limits import current
from gearlang.records import dataclass
from gearlang.semantics.imports import LoadedFile, Loader
from gearlang.session.reuse import Unmappable, shape, transplant
from gearlang.source import SourceFile
from gearlang.model import Train
from gearlang.syntax import ast
from gearlang.syntax.parser import parse

__all__ = ["Session", "Snapshot", "path_of"]

V = TypeVar("V")

# What a train's kinematics (analysis.api.analyze_train and gearlang.analysis.kinematics)
# never reads: the tooth form, widths, clearances, losses and requirements are the other
# rooms'. A train that differs in these only has the same kinematics.
KINEMATICS_IGNORE = frozenset({
    ("Gear", "face_width"), ("Gear", "profile_shift"), ("Gear", "pressure_angle"),
    ("Gear", "tooth_system"), ("Mesh", "backlash"), ("Mesh", "efficiency"),
    ("Mesh", "friction"), ("Train", "requirements"), ("Train", "search")})
# The rooms' checks (analysis.api.HOOKS) that read the model and the kinematics only, and
# what of the model each never reads (its key leaves that out; the kinematics follow from
# the rest, as every set here holds KINEMATICS_IGNORE's complement). The others (pairs,
# noncircular, efficiency, requirements read face widths or earlier rooms' results) run
# again on every new model.
HOOK_IGNORE: dict[str, frozenset[tuple[str, str]]] = {
    "constraints": frozenset({("Gear", "face_width"), ("Mesh", "efficiency"), ("Mesh", "friction"),
                              ("Train", "requirements"), ("Train", "search")}),
    "circulating_power": KINEMATICS_IGNORE,
}


class _Lru(Generic[V]):
    """A small least-recently-used map: editors revisit a handful of versions at most.
    Locked, as the language server analyses on a thread of its own while it answers."""

    def __init__(self, size: int) -> None:
        self.size = size
        self.items: OrderedDict[Hashable, V] = OrderedDict()
        self.hits = 0
        self.misses = 0
        self._lock = threading.Lock()

    def get(self, key: Hashable) -> V | None:
        with self._lock:
            value = self.items.get(key)
            if value is None:
                self.misses += 1
                return None
            self.hits += 1
            self.items.move_to_end(key)
            return value

    def peek(self, key: Hashable) -> V | None:
        """The value if cached, counted neither as a hit nor a miss."""
        with self._lock:
            return self.items.get(key)

    def put(self, key: Hashable, value: V) -> V:
        with self._lock:
            self.items[key] = value
            self.items.move_to_end(key)
            while len(self.items) > self.size:
                self.items.popitem(last=False)
            return value


def digest(text: str) -> bytes:
    """The content hash a cache entry is keyed by (BLAKE2b, 16 bytes)."""
    return hashlib.blake2b(text.encode("utf-8", "surrogatepass"), digest_size=16).digest()


def path_of(uri_or_path: str | Path) -> str:
    """The real path of a `file://` URI or a path: the key an unsaved buffer is kept under."""
    text = str(uri_or_path)
    if text.startswith("file:"):
        text = unquote(urlparse(text).path)
        if os.name == "nt" and text.startswith("/") and text[2:3] == ":":
            text = text[1:]
    return os.path.realpath(text)


@dataclass
class _Tree:
    """A cached parse: the tree, or the syntax diagnostics the file raised."""

    tree: ast.File | None
    diagnostics: tuple[Diagnostic, ...] = ()


@dataclass
class _Analysed:
    """An analysis proper (no front-end diagnostics) with the model and texts it came from."""

    model: object
    texts: dict[str, str]
    result: Any   # an AnalysisResult, or one train's TrainAnalysis before the other rooms


@dataclass
class Snapshot:
    """What the session knows of one file now (Session.snapshot)."""

    compilation: Compilation
    files: list[LoadedFile]
    """The file first, then everything it imports; empty when it does not parse."""
    analysis: AnalysisResult | None
    """The analysis of this very content if one was made; None otherwise."""


@dataclass
class _SessionLoader(Loader):
    """The import loader, reading unsaved buffers before the disk and trees from the cache."""

    session: "Session | None" = None
    files: list[LoadedFile] = field(default_factory=list)

    def _read(self, path: Path, display: str, at: ast.ImportDecl | None) -> SourceFile | None:
        assert self.session is not None
        text = self.session.buffers.get(os.path.realpath(path))
        if text is not None:
            return SourceFile.from_text(text, display)
        return super()._read(path, display, at)

    def _present(self, candidate: Path) -> bool:
        assert self.session is not None
        return os.path.realpath(candidate) in self.session.buffers or super()._present(candidate)

    def _parse(self, source: SourceFile) -> ast.File:
        assert self.session is not None
        return self.session.tree(source)


class Session:
    """The compiler kept warm between questions, with every answer cached by content.

    `check` gives the front end's diagnostics (syntax, imports, names, units, elaboration
    and the model's checks: what changes as one types), `analyze` the full analysis (its
    diagnostics are what `gearlang check` prints), `compile` the model itself. Each takes
    a path (str or Path) or spec text, told apart as `gearlang.compile` does."""

    def __init__(self, include_paths: Iterable[str | Path] = ()) -> None:
        """`include_paths`: the folders imports resolve in after the file's own and stdlib/."""
        self.include_paths: tuple[Path, ...] = search_paths(include_paths)
        self.buffers: dict[str, str] = {}   # unsaved editor buffers by real path, read first
        self._trees: _Lru[_Tree] = _Lru(512)
        self._compilations: _Lru[Compilation] = _Lru(16)
        self._analyses: _Lru[AnalysisResult] = _Lru(8)
        self._contents: _Lru[_Analysed] = _Lru(8)
        self._kinematics: _Lru[_Analysed] = _Lru(16)
        self._checks: _Lru[_Analysed] = _Lru(32)
        self.analyses_run = 0   # analyses made, not reused: the measure of the content cache

    # ------------------------------------------------------------ the editor's buffers
    def update(self, uri: str | Path, text: str | None) -> None:
        """Use `text` for the file at `uri` (a `file://` URI or a path) until it is updated
        again; `None` forgets the buffer (the editor closed it: the disk is read again)."""
        key = path_of(uri)
        if text is None:
            self.buffers.pop(key, None)
        else:
            self.buffers[key] = text

    # ------------------------------------------------------------ questions
    def compile(self, path_or_text: str | Path) -> Compilation:
        """The compilation (model and front-end diagnostics), from the cache when nothing
        it was built from has changed. The returned object is shared: do not mutate it."""
        return self._compile(path_or_text)[0]

    def check(self, path_or_text: str | Path) -> list[Diagnostic]:
        """The front end's diagnostics: syntax, imports, names, units, tooth data, the
        elaborated model's checks (no solving: fast enough for every keystroke)."""
        return list(self.compile(path_or_text).diagnostics)

    def analyze(self, path_or_text: str | Path) -> AnalysisResult:
        """The analysis of every train that compiled cleanly, as `gearlang.analyze` gives
        it; cached by the same fingerprint as the compilation. A fresh result object is
        returned each time (its lists copied), sharing the cached analyses of the trains."""
        compilation, key, files = self._compile(path_or_text)
        result = self._analyses.get(key)
        if result is None:
            result = self._analyses.put(key, self._analyse(compilation, files))
        return replace(result, trains=list(result.trains), diagnostics=list(result.diagnostics))

    def snapshot(self, path_or_text: str | Path) -> Snapshot:
        """The compilation, the files loaded for it and the analysis if one is cached for
        this content (never run here), from one load: what an editor needs per keystroke."""
        compilation, key, files = self._compile(path_or_text)
        result = self._analyses.peek(key)
        if result is not None:
            result = replace(result, trains=list(result.trains), diagnostics=list(result.diagnostics))
        return Snapshot(compilation, files, result)

    def files(self, path_or_text: str | Path) -> list[LoadedFile]:
        """Every file loaded for `path_or_text` (itself first, then its imports in the
        order they were reached): the language server's map for go to definition."""
        return self.snapshot(path_or_text).files

    @property
    def stats(self) -> dict[str, tuple[int, int]]:
        """(hits, misses) of each cache, for benchmarks and tests of the cache itself."""
        return {"trees": (self._trees.hits, self._trees.misses),
                "compilations": (self._compilations.hits, self._compilations.misses),
                "analyses": (self._analyses.hits, self._analyses.misses),
                "contents": (self._contents.hits, self._contents.misses),
                "kinematics": (self._kinematics.hits, self._kinematics.misses),
                "checks": (self._checks.hits, self._checks.misses)}

    # ------------------------------------------------------------ internals
    def _analyse(self, compilation: Compilation, files: list[LoadedFile]) -> AnalysisResult:
        """`gearlang.analysis.api.analyze` on a compilation already made: every train that
        compiled cleanly is analysed, the front end's diagnostics first. An analysis of the
        same content (spans aside) is moved onto this text's spans instead of made again."""
        model = compilation.model
        if model is None:
            return AnalysisResult(None, [], list(compilation.diagnostics))
        chosen = [t for t in model.trains if compilation.train_ok(t.name)]
        try:
            # the requirements' own words too: messages and reports quote them, and a space
            # or a comment inside one changes the quote but not the model's shape
            content: Hashable | None = (self.include_paths, current(), shape(model),
                                        tuple(t.name for t in chosen),
                                        tuple(requirement_text(r) for t in chosen for r in t.requirements))
        except Unmappable:   # a model part with no content key: no reuse, never a wrong one
            content = None
        sources = {f.source.path: f.source for f in files}
        cached = self._contents.get(content) if content is not None else None
        analysed = None
        if cached is not None:
            try:
                analysed = transplant(cached.result, cached.model, model, cached.texts, sources)
            except Unmappable:
                analysed = None
        if analysed is None:
            self.analyses_run += 1
            pairs: dict = {}   # the model walks of this analysis, shared by its transplants
            keys: dict = {}    # and its stage keys: the kinematics' is circulating power's too
            analysed = analyze_model(model, chosen, kinematics=self._kinematics_of(sources, pairs, keys),
                                     hook=self._checks_of(sources, pairs, keys))
            if content is not None:
                texts = {path: source.original for path, source in sources.items()}
                self._contents.put(content, _Analysed(model, texts, analysed))
        return AnalysisResult(model, list(analysed.trains),
                              list(compilation.diagnostics) + list(analysed.diagnostics))

    def tree(self, source: SourceFile) -> ast.File:
        """The parse tree of `source`, parsed once per (name, text, limits)."""
        key = (source.path, digest(source.original), current())
        cached = self._trees.get(key)
        if cached is None:
            try:
                cached = _Tree(parse(source))
            except GearlangError as exc:
                cached = _Tree(None, tuple(exc.diagnostics))
            self._trees.put(key, cached)
        if cached.tree is None:
            raise GearlangError(cached.diagnostics)
        return cached.tree

    def _kinematics_of(self, sources: dict[str, SourceFile], pairs: dict, keys: dict):
        """`analyze_train`, from the cache when a train of the same kinematic content (spans
        and KINEMATICS_IGNORE aside) was analysed: a face width or a requirement edited
        costs the other rooms' checks only. Only a wholly symbolic answer is kept."""
        texts = {path: source.original for path, source in sources.items()}

        def kinematics(train: Train, budget: TrainBudget) -> TrainAnalysis:
            content = _content(keys, train, KINEMATICS_IGNORE)
            key = None if content is None else (self.include_paths, current(), content)
            return _reused(self._kinematics, key, train, texts, sources, pairs,
                           lambda: analyze_train(train, budget),
                           lambda: budget.numeric is None and not budget.fell_back)

        return kinematics

    def _checks_of(self, sources: dict[str, SourceFile], pairs: dict, keys: dict):
        """Run a room's check (analysis.api.run_hooks), from the cache when it is in
        HOOK_IGNORE and a train equal in what it reads was checked: its (items, diagnostics)
        moved onto this train's spans."""
        texts = {path: source.original for path, source in sources.items()}

        def check(slot: str, function: Any, train: Train, analysis: TrainAnalysis) -> tuple:
            ignore = HOOK_IGNORE.get(slot)
            content = None if ignore is None else _content(keys, train, ignore)
            key = None if content is None else (slot, self.include_paths, current(), content)
            return _reused(self._checks, key, train, texts, sources, pairs,
                           lambda: function(train, analysis), lambda: True)

        return check

    def _loader(self) -> _SessionLoader:
        return _SessionLoader(Diagnostics(), self.include_paths, session=self)

    def _load(self, loader: _SessionLoader, path_or_text: str | Path) -> LoadedFile | None:
        if isinstance(path_or_text, Path) or not looks_like_text(path_or_text):
            root = loader.load_path(Path(path_or_text), str(path_or_text))
        else:
            root = loader.load_text(str(path_or_text), "<string>")
        loader.files[:] = _reached(root)
        return root

    def _compile(self, path_or_text: str | Path) -> tuple[Compilation, Hashable, list[LoadedFile]]:
        loader = self._loader()
        root = self._load(loader, path_or_text)
        key = (self.include_paths, current(), _fingerprint(loader.files),
               tuple(_finding(d) for d in loader.diagnostics))
        compilation = self._compilations.get(key)
        if compilation is None:
            compilation = self._compilations.put(key, compile_loaded(root, loader.diagnostics))
        return compilation, key, list(loader.files)


def _content(keys: dict, train: Train, omit: frozenset[tuple[str, str]]) -> Hashable | None:
    """`shape(train, omit)`, made once per analysis for each set left out (a walk of the
    whole train: the kinematics and the circulating power leave out the same); None when
    a part of the train has no content key (Unmappable: no reuse)."""
    key = (id(train), omit)
    if key not in keys:
        try:
            keys[key] = (train, shape(train, omit))   # the train held: its id stays its own
        except Unmappable:
            keys[key] = (train, None)
    return keys[key][1]


def _reached(root: LoadedFile | None) -> list[LoadedFile]:
    """The files loaded from `root`, depth first in import order, each once."""
    seen: dict[int, LoadedFile] = {}
    stack = [root] if root is not None else []
    while stack:
        loaded = stack.pop()
        if id(loaded) in seen:
            continue
        seen[id(loaded)] = loaded
        stack.extend(target for _, target in reversed(loaded.imports))
    return list(seen.values())


def _fingerprint(files: list[LoadedFile]) -> tuple:
    """What an elaboration depends on: each file's name, text and folder, and which file
    each of its imports resolved to (as an index into `files`)."""
    index = {id(f): i for i, f in enumerate(files)}
    return tuple((f.source.path, digest(f.source.original), str(f.folder),
                  tuple((decl.dotted, index[id(target)]) for decl, target in f.imports))
                 for f in files)


def _finding(d: Diagnostic) -> tuple:
    """A loader diagnostic as a key: an import that fails, or stops failing, is a change,
    and so is any change of what it shows (its line and column, help, notes, labels) or of
    the text it points into (a file that fails to parse is in no LoadedFile)."""
    return (json.dumps(d.to_json(), sort_keys=True), d.span.start if d.span else None,
            digest(d.span.source.original) if d.span else None)


def _reused(store: Any, key: Hashable | None, train: Train, texts: dict, sources: dict,
            pairs: dict, compute: Callable[[], Any], keep: Callable[[], bool]) -> Any:
    """A stage's result from `store` moved onto `train`'s spans, or `compute()`d and, when
    `keep()`, stored as a copy taken before the other rooms fill its lists in; a part that
    cannot be copied or moved (Unmappable) is computed again, never an error."""
    cached = store.get(key) if key is not None else None
    if cached is not None:
        try:
            return transplant(cached.result, cached.model, train, cached.texts,
                              sources, edited=True, pairs=pairs)
        except Unmappable:
            pass
    result = compute()
    if key is not None and keep():
        try:
            store.put(key, _Analysed(train, texts, transplant(result, train, train, {}, {})))
        except Unmappable:
            pass
    return result

