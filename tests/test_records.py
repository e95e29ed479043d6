"""gearlang.records.dataclass behaves as dataclasses.dataclass, class by class.

Each case builds the same class twice, once with the standard decorator and once with
gearlang's, and compares what a user of the class can see: construction and its errors,
defaults and factories, `__post_init__`, repr, equality, hashing, frozen assignment,
slots, `replace`, `fields`, `asdict`, `__match_args__`, pickling and copying.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import pickle
from dataclasses import FrozenInstanceError, field
from itertools import product
from typing import Any

import pytest

from gearlang import records

OPTIONS = [dict(frozen=f, slots=s, eq=e, repr=r)
           for f, s, e, r in product((False, True), (False, True), (True, False), (True, False))]


def _twins(options: dict[str, Any], body: dict[str, Any] | None = None) -> tuple[Any, Any]:
    """The class `Case(a: int, b: str = 'x', c: list = [])` (plus `body`) under each decorator."""
    made = []
    for decorate in (dataclasses.dataclass, records.dataclass):
        namespace: dict[str, Any] = {"__annotations__": {"a": "int", "b": "str", "c": "list"},
                                     "__qualname__": "Case", "__module__": __name__,
                                     "b": "x", "c": field(default_factory=list)}
        namespace.update(body or {})
        made.append(decorate(**options)(type("Case", (), namespace)))
    return made[0], made[1]


def _outcome(call: Any) -> tuple[str, Any]:
    try:
        return ("value", call())
    except Exception as exc:   # noqa: BLE001 - the exception is what is compared
        return (type(exc).__name__, str(exc))


@pytest.mark.parametrize("options", OPTIONS, ids=lambda o: ",".join(k for k, v in o.items() if v) or "plain")
def test_a_class_behaves_as_the_standard_one(options: dict[str, bool]) -> None:
    standard, ours = _twins(options)
    for args, kwargs in [((1,), {}), ((1, "y"), {}), ((1,), {"c": [2]}), ((), {"a": 3, "b": "z"}),
                         ((), {}), ((1, "y", [], 4), {}), ((1,), {"a": 2}), ((1,), {"d": 0}),
                         ((), {"b": "only"})]:
        left = _outcome(lambda: standard(*args, **kwargs))
        right = _outcome(lambda: ours(*args, **kwargs))
        assert left[0] == right[0], (args, kwargs, left, right)
        if left[0] != "value":
            assert left[1] == right[1]   # the same TypeError text
            continue
        s, o = left[1], right[1]
        assert (s.a, s.b, s.c) == (o.a, o.b, o.c)
        if options["repr"]:
            assert repr(s) == repr(o)
        else:   # object's own repr, with the address
            assert repr(o).startswith(f"<{__name__}.Case object at")
        assert (s == standard(*args, **kwargs)) == (o == ours(*args, **kwargs))
        assert (s == s) and (o == o)
        assert (s == standard(99)) == (o == ours(99))
        assert (o == standard(*args, **kwargs)) is False   # another class is never equal
        assert _outcome(lambda: hash(s))[0] == _outcome(lambda: hash(o))[0]   # lists: unhashable
        assert _outcome(lambda: setattr(s, "a", 5)) == _outcome(lambda: setattr(o, "a", 5))
        assert _outcome(lambda: delattr(s, "b")) == _outcome(lambda: delattr(o, "b"))
        stray = _outcome(lambda: setattr(s, "zz", 1))[0], _outcome(lambda: setattr(o, "zz", 1))[0]
        if options["frozen"]:   # refused by both (3.11's own frozen-slots class says TypeError)
            assert "value" not in stray and stray[1] in ("FrozenInstanceError", "AttributeError")
        else:
            assert stray[0] == stray[1]
        assert hasattr(s, "__dict__") == hasattr(o, "__dict__")
    assert getattr(standard, "__slots__", None) == getattr(ours, "__slots__", None)
    assert standard.__match_args__ == ours.__match_args__ == ("a", "b", "c")
    assert [f.name for f in dataclasses.fields(standard)] == [f.name for f in dataclasses.fields(ours)]
    first, second = ours(1), ours(1)
    assert first.c is not second.c   # the factory runs for each instance
    assert dataclasses.asdict(ours(1, "y", [2])) == dataclasses.asdict(standard(1, "y", [2]))
    changed = dataclasses.replace(ours(1), b="q")
    assert (type(changed), changed.a, changed.b) == (ours, 1, "q")


def test_the_frozen_hash_is_the_fields_tuple() -> None:
    standard, ours = _twins(dict(frozen=True, slots=True), {"c": (), "__annotations__": {
        "a": "int", "b": "str", "c": "tuple"}})
    assert hash(ours(1, "y", (2,))) == hash((1, "y", (2,))) == hash(standard(1, "y", (2,)))


def test_equality_compares_field_tuples() -> None:
    """NaN is equal to itself inside a tuple (identity first), as in the standard __eq__."""
    standard, ours = _twins({})
    nan = math.nan
    assert (standard(nan) == standard(nan)) is (ours(nan) == ours(nan)) is True
    assert (ours(nan) == ours(math.nan * 1)) is (standard(nan) == standard(math.nan * 1))


def test_field_options_and_post_init() -> None:
    calls: list[str] = []
    body = {"__annotations__": {"a": "int", "b": "str", "c": "list", "d": "int", "e": "int"},
            "d": field(default=7, init=False), "e": field(default=0, compare=False, repr=False),
            "__post_init__": lambda self: calls.append(f"post {self.a}")}
    for options in (dict(frozen=True, slots=True), {}):
        standard, ours = _twins(options, body)
        assert repr(standard(1)) == repr(ours(1)) == "Case(a=1, b='x', c=[], d=7)"
        assert ours(1, e=1) == ours(1, e=2) and standard(1, e=1) == standard(1, e=2)
        assert _outcome(lambda: ours(1, d=3)) == _outcome(lambda: standard(1, d=3))
        assert calls[-2:] == ["post 1", "post 1"]


def test_inheritance_adds_fields_and_keeps_frozen_rules() -> None:
    for decorate in (dataclasses.dataclass, records.dataclass):
        Base = decorate(frozen=True, slots=True)(type("Base", (), {"__annotations__": {"a": "int"}}))
        Child = decorate(frozen=True, slots=True)(
            type("Child", (Base,), {"__annotations__": {"b": "int"}, "b": 2}))
        assert repr(Child(1)) == "Child(a=1, b=2)" and Child(1) == Child(1, 2) != Base(1)
        with pytest.raises(TypeError, match="cannot inherit non-frozen dataclass from a frozen one"):
            decorate(type("Loose", (Base,), {"__annotations__": {"c": "int"}}))


@records.dataclass(frozen=True, slots=True)
class Frozen:
    a: int
    b: tuple = ()


@records.dataclass
class Plain:
    a: int
    b: list = field(default_factory=list)


@pytest.mark.parametrize("instance", [Frozen(1, (2, 3)), Plain(1, [2])], ids=["frozen-slots", "plain"])
def test_pickling_and_copying_round_trip(instance: Any) -> None:
    assert pickle.loads(pickle.dumps(instance)) == instance
    assert copy.copy(instance) == instance and copy.deepcopy(instance) == instance
    with pytest.raises(FrozenInstanceError) if isinstance(instance, Frozen) else _nothing():
        instance.a = 2


class _nothing:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> bool:
        return False


def test_the_package_uses_no_compiled_data_classes() -> None:
    """Every data class of gearlang is made by gearlang.records (so none compiles methods
    at import); the standard decorator is imported by records.py alone."""
    from pathlib import Path

    package = Path(records.__file__).parent
    offenders = [str(p.relative_to(package)) for p in package.rglob("*.py") if p.name != "records.py"
                 and ("from dataclasses import dataclass" in p.read_text()
                      or "dataclasses.dataclass" in p.read_text()
                      or "from dataclasses import" in p.read_text()
                      and "dataclass," in p.read_text().split("from dataclasses import", 1)[1].split("\n")[0])]
    assert offenders == []
