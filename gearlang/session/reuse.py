"""Reusing an analysis across edits that change no model content (comments, whitespace).

An edit to a comment moves every span after it but changes nothing the analysis reads. The
session keys its analyses on `shape(model)` (the model's content, spans aside) and, when an
edited text elaborates to the same shape, moves the cached result onto the new model with
`transplant`: every span is carried to the same token of the new text, every model object
replaced by its counterpart in the new model. The result is then the one a cold analysis of
the new text gives; when a span cannot be carried exactly, `Unmappable` says to analyse again.
"""

from __future__ import annotations

import bisect
import copy
import dataclasses
import enum
import fractions
import functools
import re
import types
from pathlib import PurePath
from typing import Any, Callable

import sympy

from gearlang.source import SourceFile, Span

__all__ = ["Unmappable", "shape", "offset_map", "transplant"]

_ATOMS: tuple[type, ...] = (str, bytes, int, float, complex, bool, type(None), enum.Enum,
                            sympy.Basic, type, types.FunctionType, types.BuiltinFunctionType,
                            types.MethodType, types.ModuleType, PurePath, fractions.Fraction,
                            range, sympy.MatrixBase)
_FOREIGN = ("sympy", "mpmath", "numpy", "lark")   # libraries' objects carry no span of ours


class Unmappable(Exception):
    """A span or object of the cached result has no exact counterpart: analyse again."""


def _atom(obj: object) -> bool:
    return isinstance(obj, _ATOMS) or type(obj).__module__.split(".", 1)[0] in _FOREIGN


def shape(obj: object, omit: frozenset[tuple[str, str]] = frozenset()) -> object:
    """A hashable image of a model (or any part of it) without its spans: equal for two
    models exactly when they differ in spans only (fields with compare=False left out,
    as the model's own equality does; types kept, so 1, 1.0 and True differ). `omit`:
    (class name, field) pairs left out too, for a key of what one stage reads."""
    if omit:
        return _shape(obj, omit)
    return _shape(obj, frozenset())


def _shape(obj: object, omit: frozenset[tuple[str, str]]) -> object:
    if isinstance(obj, Span) or isinstance(obj, SourceFile):
        return None
    if isinstance(obj, sympy.Basic):
        return obj
    if isinstance(obj, (str, int, float, bool, type(None), enum.Enum)):
        return (type(obj), obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        name = type(obj).__name__
        return (type(obj),) + tuple(_shape(getattr(obj, f.name), omit)
                                    for f in dataclasses.fields(obj)
                                    if f.compare and (name, f.name) not in omit)
    if isinstance(obj, dict):
        return (dict,) + tuple((_shape(k, omit), _shape(v, omit)) for k, v in obj.items())
    if isinstance(obj, (list, tuple)):
        return (type(obj),) + tuple(_shape(v, omit) for v in obj)
    if isinstance(obj, (set, frozenset)):
        return (frozenset, frozenset(_shape(v, omit) for v in obj))
    raise Unmappable(f"no content key for {type(obj).__name__}")


# What the lexer skips (grammar/gearlang.lark: whitespace, COMMENT, BLOCK_COMMENT), and the
# strings (STRING), matched first so that a `//` inside one is no comment: strings are kept.
_SKIPPED = re.compile(r'"(?:[^"\\\n]|\\.)*"?|[ \t\f\r\n]+|//[^\n]*|/\*(?:.|\n)*?(?:\*/|\Z)')


def _kept(text: str) -> tuple[list[int], list[int], str]:
    """The stretches of `text` the lexer keeps: their starts, the index of each one's first
    character in the kept text, and the kept text itself (every stretch joined)."""
    starts: list[int] = []
    ranks: list[int] = []
    parts: list[str] = []
    position = rank = 0
    for match in _SKIPPED.finditer(text):
        if match.group().startswith('"'):
            continue
        if match.start() > position:
            starts.append(position)
            ranks.append(rank)
            parts.append(text[position:match.start()])
            rank += match.start() - position
        position = match.end()
    if position < len(text):
        starts.append(position)
        ranks.append(rank)
        parts.append(text[position:])
    return starts, ranks, "".join(parts)


@functools.lru_cache(maxsize=32)
def offset_map(old: str, new: str, edited: bool = False) -> Callable[[int, bool], int]:
    """old offset -> new offset, for two texts whose kept characters (`_kept`) are the same
    sequence: a start goes to the same kept character, an end to just after the same one.
    `edited`: the texts may differ in one stretch too; offsets before it stay, those after
    it move by the change of length, and one inside it is `Unmappable`."""
    old_starts, old_ranks, old_kept = _kept(old)
    new_starts, new_ranks, new_kept = _kept(new)
    if old_kept != new_kept:
        if edited:
            return _around_edit(old, new)
        raise Unmappable("the texts differ outside comments and whitespace")
    ends = [start + (old_ranks[i + 1] if i + 1 < len(old_ranks) else len(old_kept)) - old_ranks[i]
            for i, start in enumerate(old_starts)]

    def moved(offset: int) -> int:
        i = bisect.bisect_right(old_starts, offset) - 1
        if i < 0 or offset >= ends[i]:
            raise Unmappable(f"offset {offset} is not on a kept character")
        rank = old_ranks[i] + offset - old_starts[i]
        j = bisect.bisect_right(new_ranks, rank) - 1
        return new_starts[j] + rank - new_ranks[j]

    def move(offset: int, is_end: bool) -> int:
        return moved(offset - 1) + 1 if is_end else moved(offset)

    return move


def _around_edit(old: str, new: str) -> Callable[[int, bool], int]:
    """The offset map of one contiguous edit: the common head and tail stay in place."""
    limit = min(len(old), len(new))
    head = 0
    while head < limit and old[head] == new[head]:
        head += 1
    tail = 0
    while tail < limit - head and old[-1 - tail] == new[-1 - tail]:
        tail += 1
    after, delta = len(old) - tail, len(new) - len(old)

    def glued(offset: int) -> bool:   # inside a word or number: the edit may have moved it
        return 0 < offset < len(old) and _word(old[offset - 1]) and _word(old[offset])

    def move(offset: int, is_end: bool) -> int:
        if (offset < head or offset == head and not glued(offset)) if is_end else offset < head:
            return offset
        if (offset - 1 >= after) if is_end else (offset > after or offset == after and not glued(offset)):
            return offset + delta
        raise Unmappable(f"offset {offset} is inside the edit")

    return move


def _word(char: str) -> bool:
    return char.isalnum() or char in "_."


def _pair(old: object, new: object, into: dict[int, object],
          spans: dict[tuple[str, int, int], Span]) -> None:
    """Record id(old part) -> new part for every dataclass, list and dict of two models
    equal in `shape` (the fields a key left out may differ), walking them side by side,
    and each old span (file, start, end) -> the new one in the same place of the model."""
    if isinstance(old, Span):
        if isinstance(new, Span) and old.source.path == new.source.path:
            spans.setdefault((old.source.path, old.start, old.end), new)
        return
    if _atom(old) or isinstance(old, SourceFile) or type(old) is not type(new):
        return
    if dataclasses.is_dataclass(old):
        into[id(old)] = new
        for f in dataclasses.fields(old):
            _pair(getattr(old, f.name), getattr(new, f.name), into, spans)
    elif isinstance(old, dict):
        into[id(old)] = new
        for key, a in old.items():   # by key: a left-out field may add or drop one
            if key in new:           # type: ignore[operator]
                _pair(a, new[key], into, spans)   # type: ignore[index]
    elif isinstance(old, (list, tuple)):
        if isinstance(old, list):
            into[id(old)] = new
        if len(old) == len(new):    # type: ignore[arg-type]
            for a, b in zip(old, new):   # type: ignore[call-overload]
                _pair(a, b, into, spans)


class _Mover:
    """Copies a cached result onto the new model: spans moved, model parts swapped."""

    def __init__(self, counterparts: dict[int, object], spans: dict[tuple[str, int, int], Span],
                 sources: dict[str, SourceFile],
                 moves: dict[str, Callable[[int, bool], int]]) -> None:
        self.memo: dict[int, object] = dict(counterparts)
        self.keep: list[object] = []     # keeps ids in memo from being reused
        self.spans, self.sources, self.moves = spans, sources, moves

    def span(self, span: Span) -> Span:
        path = span.source.path
        move = self.moves.get(path)
        if move is None:
            return span          # a file the edit did not touch: offsets stand
        same = self.spans.get((path, span.start, span.end))
        if same is not None:     # the span of a model part: where that part is now
            return same
        source = self.sources[path]
        return source.span(move(span.start, False), move(span.end, True) if span.end > span.start
                           else move(span.start, False))

    def __call__(self, obj: Any) -> Any:
        if _atom(obj):
            return obj
        done = self.memo.get(id(obj))
        if done is not None:
            return done
        if isinstance(obj, Span):
            return self.span(obj)
        if isinstance(obj, SourceFile):
            return self.sources.get(obj.path, obj) if obj.path in self.moves else obj
        self.keep.append(obj)
        if type(obj) is tuple:
            out: Any = tuple(self(v) for v in obj)
        elif isinstance(obj, tuple) and hasattr(obj, "_fields"):   # a namedtuple
            out = type(obj)(*(self(v) for v in obj))
        elif isinstance(obj, (frozenset, set)):
            out = type(obj)(self(v) for v in obj)
        elif type(obj) is list:
            out = []
            self.memo[id(obj)] = out
            out.extend(self(v) for v in obj)
        elif type(obj) is dict:
            out = {}
            self.memo[id(obj)] = out
            for k, v in obj.items():
                out[self(k)] = self(v)
        else:
            out = self._object(obj)
        self.memo[id(obj)] = out
        return out

    def _object(self, obj: Any) -> Any:
        cls = type(obj)
        if isinstance(obj, dict):    # OrderedDict, defaultdict
            table = copy.copy(obj)
            self.memo[id(obj)] = table
            table.clear()
            table.update((self(k), self(v)) for k, v in obj.items())
            return table
        if isinstance(obj, list):    # a list subclass
            items = copy.copy(obj)
            self.memo[id(obj)] = items
            items[:] = [self(v) for v in obj]
            return items
        if isinstance(obj, tuple) or not (hasattr(obj, "__dict__") or _slots(cls)):
            raise Unmappable(f"cannot copy a {cls.__name__}")
        try:
            out = object.__new__(cls)
        except TypeError as exc:   # a type made only by its own constructor (a lock, a pattern)
            raise Unmappable(f"cannot copy a {cls.__name__}") from exc
        self.memo[id(obj)] = out
        try:
            for name in _slots(cls):
                if hasattr(obj, name):
                    object.__setattr__(out, name, self(getattr(obj, name)))
            if hasattr(obj, "__dict__"):
                for name, value in vars(obj).items():
                    object.__setattr__(out, name, self(value))
        except (AttributeError, TypeError) as exc:   # a read-only slot of a C type
            raise Unmappable(f"cannot copy a {cls.__name__}") from exc
        return out


def _slots(cls: type) -> tuple[str, ...]:
    names: list[str] = []
    for klass in cls.__mro__:
        for name in getattr(klass, "__slots__", ()):
            if name not in ("__dict__", "__weakref__") and name not in names:
                names.append(name)
    return tuple(names)


def transplant(result: Any, old_model: object, new_model: object,
               old_texts: dict[str, str], new_sources: dict[str, SourceFile],
               edited: bool = False, pairs: dict | None = None) -> Any:
    """`result` (made from `old_model`) as made from `new_model`, equal to it in `shape`:
    spans of the files whose text changed moved by `offset_map` (`edited`: one stretch of
    each may differ, for a stage whose key leaves out what changed there), model parts
    swapped for the new model's. `old_texts`/`new_sources`: each loaded file's text then
    and source now. With `old_model is new_model` and no texts, a copy that shares the
    model and every immutable part (a snapshot before later stages fill the lists in).
    `pairs`: where the walk of the two models is kept for the next transplant between them
    (a dict of the caller's, for one analysis)."""
    moves: dict[str, Callable[[int, bool], int]] = {}
    for path, text in old_texts.items():
        source = new_sources.get(path)
        if source is None:
            raise Unmappable(f"{path} is no longer loaded")
        if source.original != text:
            moves[path] = offset_map(text, source.original, edited)
    walked = None if pairs is None else pairs.get((id(old_model), id(new_model)))
    if walked is None or walked[0] is not old_model or walked[1] is not new_model:
        counterparts: dict[int, object] = {}
        spans: dict[tuple[str, int, int], Span] = {}
        walked = (old_model, new_model, counterparts, spans)   # the models held: their ids stay theirs
        _pair(old_model, new_model, walked[2], walked[3])
        if pairs is not None:
            pairs[(id(old_model), id(new_model))] = walked
    counterparts, spans = walked[2], walked[3]
    return _Mover(counterparts, spans, new_sources, moves)(result)
