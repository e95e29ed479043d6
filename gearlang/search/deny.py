"""`gearlang search --deny warnings` / `--deny CODE`: the warnings that drop a design.

The full analysis of each kept candidate (run.verify) decides what is reported; with
`--deny`, a candidate whose analysis gives a denied warning (any warning for `warnings`,
else one of the codes named) is dropped like one the analysis refuses, and the search
goes on to the next candidates, so that `keep` designs are still returned where they
exist. The codes `--deny` takes are the warnings `gearlang check` can give: each code a
`warning(...)` call of gearlang's own analysis and front end makes (the sources are the
catalogue, as tests/test_error_docs.py reads them; CAD's warnings come from no analysis).
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable

from gearlang.diagnostics import Diagnostic, Severity, did_you_mean, error
from gearlang.records import dataclass

EVERY = "warnings"
"""`--deny warnings`: every warning drops a design (check's `--deny warnings`)."""


@dataclass(frozen=True)
class Deny:
    """What `--deny` asked, in the order given (each once)."""

    asked: tuple[str, ...]

    @property
    def every(self) -> bool:
        return EVERY in self.asked

    def denied(self, warnings: Iterable[Diagnostic]) -> list[str]:
        """The codes, each once in order, of the warnings this drops a design for."""
        out: list[str] = []
        for d in warnings:
            if d.severity is Severity.WARNING and (self.every or d.code in self.asked) and d.code not in out:
                out.append(d.code)
        return out

    def flag(self) -> str:
        """The options as typed: `--deny undercut --deny tip-interference`."""
        return " ".join(f"--deny {a}" for a in self.asked)


_CALL = re.compile(r'\b(warning|error|note)\(\s*"([a-z][a-z0-9]*(?:-[a-z0-9]+)*)"', re.S)


@lru_cache(maxsize=1)
def catalogue() -> dict[str, frozenset[str]]:
    """Each code of gearlang's analysis and front end with the severities it is given at
    (`coaxial` is a warning and an error), read from the package's own sources."""
    root = Path(__file__).resolve().parent.parent
    found: dict[str, set[str]] = {}
    for path in root.rglob("*.py"):
        if "cad" in path.relative_to(root).parts[:1]:
            continue
        for severity, code in _CALL.findall(path.read_text(encoding="utf-8")):
            found.setdefault(code, set()).add(severity)
    return {code: frozenset(s) for code, s in found.items()}


def warning_codes() -> list[str]:
    return sorted(c for c, s in catalogue().items() if "warning" in s)


def parse(values: list[str] | None) -> tuple[Deny | None, str | None]:
    """`--deny` as given: (the Deny, None), (None, None) when absent, or (None, the usage
    error) for a value that is neither `warnings` nor a warning code."""
    if not values:
        return None, None
    asked: list[str] = []
    for value in values:
        if value != EVERY:
            severities = catalogue().get(value, frozenset())
            if "warning" not in severities:
                return None, _unknown(value, severities)
        if value not in asked:
            asked.append(value)
    return Deny(tuple(asked)), None


def _unknown(value: str, severities: frozenset[str]) -> str:
    told = f"--deny takes `warnings` or a warning code (docs/errors.md), not `{value}`"
    if "error" in severities:
        return f"{told}: `{value}` is an error, and a design with an error is never kept"
    if "note" in severities:
        return f"{told}: `{value}` is a note, which never drops a design"
    hint = did_you_mean(value, warning_codes() + [EVERY])
    return f"{told}; {hint}" if hint else f"{told}; e.g. --deny warnings, --deny undercut"


def spec_denied(train: Any, diagnostics: Iterable[Diagnostic], deny: Deny) -> Diagnostic | None:
    """`designs-denied` before the sweep when the front end's own warnings (which every
    design of the spec shares) include one `deny` names."""
    codes = deny.denied(diagnostics)
    if not codes:
        return None
    listed = ", ".join(f"`{c}`" for c in codes)
    return error("designs-denied", f"the spec itself has a warning denied by {deny.flag()} ({listed}): "
                 "every design of this search would have it", _place(train),
                 label="nothing searched", help=f"fix the spec's {listed} shown above, or leave out "
                                               f"{deny.flag()}")


def _place(train: Any) -> Any:
    return train.search.span if train.search is not None else train.span


def none_survive(train: Any, result: Any, deny: Deny, best_values: str) -> Diagnostic:
    """`designs-denied`: every solution the full analysis passed has a denied warning;
    `best_values`: the searched values of the best of them, as the table shows them."""
    codes = ", ".join(f"`{c}` ({n})" for c, n in result.denied_codes.items())
    one = result.denied == 1
    span = _place(train)
    best = result.best_denied
    refused = result.failed_analysis
    notes = ["a design may have several of them" + (
        f"; {refused} other solution{' was' if refused == 1 else 's were'} refused by the full analysis"
        if refused else "")]
    if best is not None:
        notes.append(f"the best of them, {best_values}, has: " + "; ".join(
            f"{d.code} at {d.span.file}:{d.span.line}:{d.span.column} ({d.message})" if d.span else
            f"{d.code} ({d.message})" for d in best.warnings if deny.denied([d])))
        notes += [f"the analysis' help for its {d.code}: {d.help}" for d in best.warnings
                  if deny.denied([d]) and d.help]
    return error(
        "designs-denied",
        f"the {'one solution' if one else f'{result.denied} solutions'} that pass{'es' if one else ''} "
        f"the full analysis {'has' if one else 'all have'} a warning denied by {deny.flag()}: {codes}",
        span, label="no design of this search is left",
        notes=tuple(notes),
        help=f"leave out {deny.flag()} to see these designs with their warnings, deny fewer codes, "
             "or widen the searched domains so that some design has none")
