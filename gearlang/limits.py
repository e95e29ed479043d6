"""Resource limits: every size a hostile or mistaken spec could blow up, in one place.

The defaults are in `Limits`; `using(Limits(...))` overrides them for a block of code
(the CLI's `--limit NAME=VALUE` does this), read back with `current()`. docs/limits.md
lists each limit with the diagnostic it produces.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
from contextvars import ContextVar
from typing import Any, Iterator

from gearlang.records import dataclass


@dataclass(frozen=True, slots=True)
class Limits:
    source_chars: int = 1_000_000     # characters of one file (file-too-large)
    files: int = 500                  # files one compilation loads (too-many-files)
    import_depth: int = 64            # length of one import chain (import-chain-too-long)
    bodies: int = 20_000              # bodies of one train (too-many-bodies)
    teeth: int = 10_000               # teeth of one gear (too-many-teeth)
    planets: int = 64                 # copies of one `x n` array (too-many-planets)
    instance_depth: int = 16          # nesting of component instances (component-recursion)
    expression_depth: int = 64        # nesting of one expression (expression-too-deep)
    exponent: int = 1000              # |n| of a^n with a numeric base (number-too-large)
    symbolic_exponent: int = 12       # |n| of a^n when a holds a parameter or v (expression-too-complex)
    literal_exponent: int = 30        # |e| of a literal like 1e-3 (number-too-large)
    digits: int = 30                  # digits of any number, literal or computed (number-too-large)
    errors: int = 200                 # errors listed before the rest are only counted
    meshes: int = 20_000              # meshes of one train, components expanded (too-many-meshes)
    symbolic_seconds: float = 20.0    # CPU for one train's symbolic closure before a numeric fallback
    cad_faces: int = 200_000          # B-rep faces one CAD build may make (cad-too-large)
    cad_seconds: float = 600.0        # wall time of one CAD build and check (cad-too-slow)
    search_candidates: int = 100_000_000  # candidates of one `gearlang search` (search-too-large)


MAX_SECONDS = 1e9
"""The largest time limit `--limit NAME_seconds=` takes (31 years): a deadline past it
overflows the clock (inf, nan and 1e400 are refused too)."""


_current: ContextVar[Limits] = ContextVar("gearlang_limits", default=Limits())


def current() -> Limits:
    """The limits in force here."""
    return _current.get()


@contextlib.contextmanager
def using(limits: Limits) -> Iterator[Limits]:
    """Run a block under other limits: `with using(Limits(teeth=50_000)): ...`."""
    token = _current.set(limits)
    try:
        yield limits
    finally:
        _current.reset(token)


def with_overrides(overrides: list[str], base: Limits | None = None) -> Limits:
    """Limits from `NAME=VALUE` strings (the CLI's --limit); ValueError says what is wrong."""
    limits = base or current()
    fields = {f.name: f.type for f in dataclasses.fields(Limits)}
    changes: dict[str, Any] = {}   # each an int or a float, as its field (Any: replace() checks per name)
    for item in overrides:
        name, sep, raw = item.partition("=")
        name = name.strip().replace("-", "_")
        if name not in fields:
            raise ValueError(f"unknown limit {name!r}; limits: {', '.join(fields)}")
        if not sep:
            default = getattr(limits, name)
            raise ValueError(f"--limit {name} needs a value: --limit {name}={default * 2:g} (now {default:g})")
        try:
            value: int | float = float(raw) if fields[name] == "float" else int(raw)
        except ValueError:
            raise ValueError(f"--limit {name} needs a number, not {raw!r}") from None
        if fields[name] == "float" and not (math.isfinite(value) and 0 < value <= MAX_SECONDS):
            raise ValueError(f"--limit {name} needs a finite number of seconds, 0 < {name} <= "
                             f"{MAX_SECONDS:g} (a year is 3.2e+07), not {raw!r}; e.g. "
                             f"--limit {name}={getattr(limits, name) * 2:g}")
        if value <= 0:
            raise ValueError(f"--limit {name} must be positive")
        changes[name] = value
    return dataclasses.replace(limits, **changes)
