"""`dataclass`: the standard library's data classes, without compiling their methods.

`dataclasses.dataclass` writes each class's `__init__`, `__repr__`, `__eq__` (and, when
frozen, `__setattr__`, `__delattr__`) as source text and compiles it: about 0.3 ms a class
on Python 3.11, some 0.05 s of every cold `gearlang` command over the ~190 classes of the
package (benchmarks/README.md, issue 12). Here the standard decorator still makes the
fields (`fields`, `replace`, `asdict` work as ever) and the same methods are closures over
them, built without `exec`. Their behaviour is the standard one, as tests/test_records.py
checks against `dataclasses.dataclass` class by class: argument errors, defaults and
factories, `__post_init__`, equality only between instances of one class, the hash of a
frozen class, `FrozenInstanceError`, `__match_args__`, slots, pickling and copying.
"""

from __future__ import annotations

import dataclasses
import reprlib
from operator import attrgetter
from collections.abc import Callable
from dataclasses import MISSING, FrozenInstanceError, Field
from typing import Any, TypeVar, dataclass_transform, overload

T = TypeVar("T", bound=type)

__all__ = ["dataclass"]
_standard = dataclasses.dataclass


@overload
def dataclass(cls: T, /) -> T: ...


@overload
def dataclass(*, frozen: bool = False, slots: bool = False, repr: bool = True,
              eq: bool = True) -> Callable[[T], T]: ...


@dataclass_transform(field_specifiers=(dataclasses.field, Field))
def dataclass(cls: Any = None, /, *, frozen: bool = False, slots: bool = False, repr: bool = True,
              eq: bool = True) -> Any:
    """`dataclasses.dataclass` with these options, its methods made without compiling."""
    def wrap(klass: T) -> T:
        return _make(klass, frozen=frozen, slots=slots, repr_=repr, eq=eq)
    return wrap if cls is None else wrap(cls)


def _make(cls: Any, *, frozen: bool, slots: bool, repr_: bool, eq: bool) -> Any:
    """Let the standard decorator make the fields, then add the methods it would have."""
    own = cls.__dict__
    for base in cls.__mro__[1:]:   # the standard checks of frozen against non-frozen bases
        params = base.__dict__.get("__dataclass_params__")
        if params is not None and getattr(base, "__record_frozen__", params.frozen) != frozen:
            raise TypeError("cannot inherit frozen dataclass from a non-frozen one" if frozen
                            else "cannot inherit non-frozen dataclass from a frozen one")
    explicit_hash = "__hash__" in own and own["__hash__"] is not None
    drafted: Any = _standard(init=False, repr=False, eq=False, slots=False)(cls)
    every = dataclasses.fields(drafted)
    _add(drafted, "__init__", _init(drafted, every, frozen))
    if repr_:
        _add(drafted, "__repr__", _repr(every))
    if eq:
        _add(drafted, "__eq__", _eq(every))
        if not explicit_hash:   # the standard rule: hashable when frozen, else unhashable
            drafted.__hash__ = _hash(every) if frozen else None
    drafted.__record_frozen__ = frozen
    if frozen:
        holder: list[Any] = []
        _add(drafted, "__setattr__", _frozen_setattr(holder, every))
        _add(drafted, "__delattr__", _frozen_delattr(holder, every))
    if slots:
        drafted = _slotted(drafted, every, frozen)
    if frozen:
        holder.append(drafted)
    return drafted


def _add(cls: type, name: str, method: Callable[..., Any]) -> None:
    """Set `name` unless the class defines it itself (the standard rule)."""
    if name in cls.__dict__:
        return
    method.__qualname__ = f"{cls.__qualname__}.{name}"
    setattr(cls, name, method)


def _init(cls: type, every: tuple[Field, ...], frozen: bool) -> Callable[..., None]:
    """`__init__(self, *fields)`: positional or by name, defaults and factories, then
    `__post_init__`; the standard TypeErrors for a missing, extra or repeated argument."""
    taken = [f for f in every if f.init]
    names = tuple(f.name for f in taken)
    index = {name: place for place, name in enumerate(names)}
    fallback = [(f.name, f.default, f.default_factory) for f in taken]
    later = [(f.name, f.default, f.default_factory) for f in every
             if not f.init and (f.default is not MISSING or f.default_factory is not MISSING)]
    post = hasattr(cls, "__post_init__")
    qualname = f"{cls.__qualname__}.__init__"
    least = 1 + sum(1 for f in taken if f.default is MISSING and f.default_factory is MISSING)
    takes = str(least) if least == len(names) + 1 else f"from {least} to {len(names) + 1}"
    store = object.__setattr__ if frozen else setattr

    def __init__(self: Any, *args: Any, **kwargs: Any) -> None:
        if not kwargs and len(args) == len(names):   # the common call: every field by position
            for name, value in zip(names, args):
                store(self, name, value)
        else:
            _bind(self, args, kwargs)
        for name, default, factory in later:
            store(self, name, default if factory is MISSING else factory())
        if post:
            self.__post_init__()

    def _bind(self: Any, args: tuple[Any, ...], kwargs: dict[str, Any]) -> None:
        """Python's own binding of arguments to the fields, and its errors in its order."""
        given = len(args)
        if given > len(names):
            raise TypeError(f"{qualname}() takes {takes} positional argument"
                            f"{'' if takes == '1' else 's'} but {given + 1} were given")
        for key in kwargs:
            place = index.get(key)
            if place is None:
                raise TypeError(f"{qualname}() got an unexpected keyword argument '{key}'")
            if place < given:
                raise TypeError(f"{qualname}() got multiple values for argument '{key}'")
        missing = []
        for place, (name, default, factory) in enumerate(fallback):
            if place < given:
                store(self, name, args[place])
            elif name in kwargs:
                store(self, name, kwargs[name])
            elif factory is not MISSING:
                store(self, name, factory())
            elif default is not MISSING:
                store(self, name, default)
            else:
                missing.append(f"'{name}'")
        if missing:
            raise TypeError(f"{qualname}() missing {len(missing)} required positional "
                            f"argument{'s' if len(missing) > 1 else ''}: " + _listed(missing))
    return __init__


def _listed(items: list[str]) -> str:
    """Python's own wording: 'a', 'a' and 'b', 'a', 'b', and 'c'."""
    if len(items) < 3:
        return " and ".join(items)
    return ", ".join(items[:-1]) + ", and " + items[-1]


def _repr(every: tuple[Field, ...]) -> Callable[[Any], str]:
    shown = tuple(f.name for f in every if f.repr)

    @reprlib.recursive_repr()
    def __repr__(self: Any) -> str:
        inner = ", ".join(f"{n}={getattr(self, n)!r}" for n in shown)
        return f"{type(self).__qualname__}({inner})"
    return __repr__


def _values(names: tuple[str, ...]) -> Callable[[Any], tuple[Any, ...]]:
    """The named fields' values as one tuple (what the standard methods compare and hash)."""
    if not names:
        return lambda self: ()
    if len(names) == 1:
        name = names[0]
        return lambda self: (getattr(self, name),)
    return attrgetter(*names)


def _eq(every: tuple[Field, ...]) -> Callable[[Any, Any], Any]:
    """Equal when of one class and their compared fields' tuples are equal."""
    values = _values(tuple(f.name for f in every if f.compare))

    def __eq__(self: Any, other: Any) -> Any:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return values(self) == values(other)
    return __eq__


def _hash(every: tuple[Field, ...]) -> Callable[[Any], int]:
    values = _values(tuple(f.name for f in every if (f.compare if f.hash is None else f.hash)))

    def __hash__(self: Any) -> int:
        return hash(values(self))
    return __hash__


def _frozen_setattr(holder: list[Any], every: tuple[Field, ...]) -> Callable[[Any, str, Any], None]:
    names = frozenset(f.name for f in every)

    def __setattr__(self: Any, name: str, value: Any) -> None:
        if type(self) is holder[0] or name in names:
            raise FrozenInstanceError(f"cannot assign to field {name!r}")
        super(holder[0], self).__setattr__(name, value)
    return __setattr__


def _frozen_delattr(holder: list[Any], every: tuple[Field, ...]) -> Callable[[Any, str], None]:
    names = frozenset(f.name for f in every)

    def __delattr__(self: Any, name: str) -> None:
        if type(self) is holder[0] or name in names:
            raise FrozenInstanceError(f"cannot delete field {name!r}")
        super(holder[0], self).__delattr__(name)
    return __delattr__


def _slotted(cls: Any, every: tuple[Field, ...], frozen: bool) -> Any:
    """The class again with `__slots__` for its own fields (the standard `_add_slots`)."""
    body = dict(cls.__dict__)
    inherited = {name for base in cls.__mro__[1:-1] for name in getattr(base, "__slots__", ())}
    body["__slots__"] = tuple(f.name for f in every if f.name not in inherited)
    for f in every:
        body.pop(f.name, None)   # a default held on the class would shadow the slot
    body.pop("__dict__", None)
    body.pop("__weakref__", None)
    qualname = getattr(cls, "__qualname__", None)
    made: Any = type(cls)(cls.__name__, cls.__bases__, body)
    if qualname is not None:
        made.__qualname__ = qualname
    if frozen:   # pickling and copying write the slots past the frozen __setattr__
        names = tuple(f.name for f in every)
        if "__getstate__" not in body:
            def __getstate__(self: Any) -> list[Any]:
                return [getattr(self, n) for n in names]
            made.__getstate__ = __getstate__
        if "__setstate__" not in body:
            def __setstate__(self: Any, state: list[Any]) -> None:
                for name, value in zip(names, state):
                    object.__setattr__(self, name, value)
            made.__setstate__ = __setstate__
    return made
