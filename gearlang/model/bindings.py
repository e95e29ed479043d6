"""Parameter values that name other parameters, substituted in dependency order (the
values `Train.bindings` hands out)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr

    from gearlang.model import Train


def resolve_bindings(raw: dict[sympy.Symbol, Expr]) -> dict[sympy.Symbol, Expr]:
    """Substitute values that name other parameters, dependencies first (no recursion)."""
    import graphlib

    graph = {s: {d for d in v.free_symbols if d in raw and d != s} for s, v in raw.items()}
    try:
        order = list(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError:  # the front end reports cycles; keep the values as written
        return dict(raw)
    out: dict[sympy.Symbol, Expr] = {}
    for symbol in order:
        value = raw[symbol]
        used = {d: out[d] for d in graph[symbol] if d in out}
        out[symbol] = value.xreplace(used) if used else value
    return out


def value_example(train: Train, value: int = 30) -> str:
    """`param NAME = value` for the first parameter without a value that a tooth count of
    `train` depends on: a help line's example written in the spec's own
    names (any other name would declare a parameter nothing uses)."""
    free: set[str] = set()
    for gear in train.gears.values():
        if gear.teeth is not None:
            free |= {str(s) for s in train.bind(gear.teeth).free_symbols}
    names = sorted(free) or sorted(p.name for p in train.params.values() if p.value is None)
    return f"`param {names[0]} = {value}`" if names else f"`param NAME = {value}`"
