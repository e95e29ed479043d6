"""The outcome of an elimination (Closure.eliminate), and the ones each closure remembers.

An analysis asks a closure the same question several times: a state's ratio symbolically
and exactly (one closure when the train has no params), its mobility for the verdict and
its torques, the speeds and the mobility with nothing engaged. The answer depends only on
the classes of bodies (joins, engaged elements, held members merged) and the inputs asked
for, so it is kept under that key and handed out again: a Solution is read, never written,
by its users (its arena's resolved sympy forms are memos, the same whichever asks first).
"""

from __future__ import annotations

from dataclasses import field, replace
from functools import lru_cache
from typing import TYPE_CHECKING, Callable
from weakref import WeakKeyDictionary

import sympy

from gearlang.analysis.deadline import check as check_deadline
from gearlang.analysis.kinematics.coefficients import Arena
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
Form = dict  # sympy.Symbol -> coefficient (an Atom of the arena): a linear form in the free speeds
REMEMBERED = 128
"""Solutions kept per closure, the latest used (`gearlang states` tries thousands)."""
_SOLVED: WeakKeyDictionary[object, dict[tuple, tuple[Solution, int]]] = WeakKeyDictionary()
"""Each closure's solutions with the checks their elimination passed; kept outside the
closure, which gearlang.session.reuse copies (an Arena's random generator it cannot)."""


def tidy(expr: Expr, limit: int = 12) -> Expr:
    """cancel() for an expression of a few params; long products are left as products."""
    if expr.is_Rational or len(expr.free_symbols) > limit:
        return expr
    return _cancelled(expr)


@lru_cache(maxsize=4096)
def _cancelled(expr: Expr) -> Expr:
    """sympy.cancel, remembered: an analysis asks for the same few dozen coefficients about
    four times each (speeds, torques, instant centres, the report), and cancel is pure."""
    return sympy.cancel(expr)


@dataclass
class Solution:
    """The outcome of one elimination: every body's speed as a form in the free speeds."""

    forms: dict[str, Form]                 # body -> form
    free: list[sympy.Symbol]               # free speeds left, in order
    free_body: dict[sympy.Symbol, str]     # which body each free speed belongs to
    inputs: list[sympy.Symbol]             # the free speeds the caller asked for
    dependent_inputs: list[str] = field(default_factory=list)
    redundant: list[int] = field(default_factory=list)      # rows whose residual vanished
    eliminating: list[int] = field(default_factory=list)    # rows that removed a free speed
    arena: Arena = field(default_factory=Arena)

    @property
    def mobility(self) -> int:
        return len(self.free)

    def form(self, body: str, cancelled: bool = True) -> Form:
        """The body's speed as {free speed: coefficient}, coefficients resolved as sympy and,
        unless `cancelled` is False, tidied (cancel() when they have at most 12 params)."""
        check_deadline()
        if not cancelled:
            return {s: self.arena.resolve(c) for s, c in self.forms[body].items()}
        return {s: tidy(self.arena.resolve(c)) for s, c in self.forms[body].items()}

    def speed(self, body: str, cancelled: bool = True) -> Expr:
        """The body's speed; `cancelled=False` leaves each coefficient the exact product the
        elimination built (one flat product with its free speed), for large trains."""
        if not cancelled:
            check_deadline()
            return sympy.Add(*[self.arena.resolve(c, times=s) for s, c in self.forms[body].items()])
        return sympy.Add(*[c * s for s, c in self.form(body).items()])


def remembered(closure: object, key: tuple, solve: Callable[[], tuple[Solution, int]]) -> Solution:
    """The closure's solution under `key`, solved on first use; again, a copy with its arena
    as the elimination left it (Arena.fork), which passes the cooperative checks the
    elimination passed, so that a budget runs out where it did."""
    known = _SOLVED.setdefault(closure, {})
    entry = known.pop(key, None)
    if entry is None:
        solution, checks = solve()
        if len(known) >= REMEMBERED:
            del known[next(iter(known))]   # the oldest used
        known[key] = replace(solution, arena=solution.arena.fork()), checks
        return solution
    known[key] = entry   # now the latest used
    for _ in range(entry[1]):
        check_deadline()
    return replace(entry[0], arena=entry[0].arena.fork())
