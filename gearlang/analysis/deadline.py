"""One train's symbolic analysis within `Limits.symbolic_seconds` of CPU, else numbers.

Sympy can spend minutes on one train: 10 stacked planetary sets with symbolic teeth take
25 s, 20 sets more than 15 minutes. api.analyze_train runs the analysis in parts (the
speeds, the ratios, the torque relations, ...) through `TrainBudget.run`: symbolically
while the budget lasts; once it has run out, that part and every later one again with
each parameter's value substituted (exact fractions where the values are rational) under
a second budget (as large, and at least NUMERIC_SECONDS), and one `symbolic-timeout` note
names them. A part that runs out of the second budget too is left empty, with an
`analysis-timeout` error.

How the budget is enforced, and why this way:

- cooperative checks (`check()`) in the closure's elimination loop and between parts:
  cheap and land at clean points, but one long sympy call between two checks (a `cancel`
  of a ten-stage product, the `solve` for the torques: 15 s each) runs to its end;
- so a hard backstop too: a CPU-time interval timer (ITIMER_VIRTUAL, SIGVTALRM) whose
  handler raises `SymbolicTimeout` inside that call. CPython runs a signal handler between
  bytecodes, never inside C code, so the exception lands in sympy's pure-Python code as a
  KeyboardInterrupt would: sympy 1.14 has no bare `except` and its caches (lru_cache) and
  assumption facts store finished values only, so nothing half-built is kept. A long C
  call (a huge integer product) finishes first. SIGVTALRM rather than SIGALRM: CPU time,
  not the wall clock of a busy machine, and not the timers of the test and fuzz deadlines
  (ITIMER_REAL, ITIMER_PROF). Only in the main thread on Unix, and only when no one else
  holds the timer (nor inside another budget); elsewhere the cooperative checks alone;
- not a child process: the analysis hands back live objects (the closure behind
  TrainAnalysis.solve) that a child would have to pickle back, a fork per train costs
  more than most analyses, and pool workers cannot fork (see noncircular.integrate_exact).

A part's result is kept only if the budget had not run out when it returned, so an
interrupt lost somewhere cannot leak a half-finished value.

Where a budget reads its time is `clock` (a `Clock`): `CPU_CLOCK`, time.process_time, in
production. Tests put a `CheckClock` in its place (`using_clock`), whose time is the number
of cooperative checks passed, so whether a lowered limit trips depends on the work done and
not on how fast or how loaded the machine is; the backstop's handler asks the same clock.
"""

from __future__ import annotations

import signal
import threading
import time
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import field
from typing import Any, Callable, Iterator, Protocol, TypeVar

import sympy

from gearlang import diagnostics as dg
from gearlang.records import dataclass
from gearlang.source import Span

T = TypeVar("T")
NUMERIC_SECONDS = 10.0
"""The least CPU the numeric route gets (the symbolic limit again when that is more):
numbers are quick, but a limit lowered to 0.05 s must still leave room for them."""
TICK = 0.05
"""Seconds of CPU between repeated interrupts once the budget has run out (one raised
inside a finaliser, where Python only prints it, is not raised there but at a later tick)."""


class SymbolicTimeout(BaseException):
    """The budget ran out. A BaseException, so that `except Exception` does not swallow it."""


class Clock(Protocol):
    """Where budgets read their time (seconds); `step` is called at every cooperative check."""

    def now(self) -> float: ...

    def step(self) -> None: ...


class CPUClock:
    """The production clock: this process's CPU time; checks do not move it."""

    def now(self) -> float:
        return time.process_time()

    def step(self) -> None:
        pass


class CheckClock:
    """A clock for tests: `seconds_per_check` passes at each cooperative `check()` and at no
    other time, so a budget runs out at the same check on every machine, loaded or not."""

    def __init__(self, seconds_per_check: float = 1.0):
        self.seconds_per_check = seconds_per_check
        self.checks = 0

    def now(self) -> float:
        return self.checks * self.seconds_per_check

    def step(self) -> None:
        self.checks += 1


CPU_CLOCK = CPUClock()
clock: Clock = CPU_CLOCK
"""The clock new budgets read (module-wide, so a thread's analysis sees it too)."""


@contextmanager
def using_clock(replacement: Clock) -> Iterator[Clock]:
    """Make budgets made inside the block read `replacement` (tests: a `CheckClock`)."""
    global clock
    saved, clock = clock, replacement
    try:
        yield replacement
    finally:
        clock = saved


class Budget:
    """An allowance of `seconds` on `clock` (CPU time in production) from when it is made."""

    def __init__(self, seconds: float):
        self.seconds = seconds
        self.clock = clock
        self.end = self.clock.now() + seconds

    def remaining(self) -> float:
        return self.end - self.clock.now()

    def expired(self) -> bool:
        return self.clock.now() >= self.end


_current: ContextVar[Budget | None] = ContextVar("gearlang_symbolic_budget", default=None)
_armed: Budget | None = None   # the budget the signal handler enforces (None: it never raises)
_saved: Any = None             # the SIGVTALRM handler in place before ours


def check() -> None:
    """The cooperative check: raise SymbolicTimeout once the budget in force has run out."""
    budget = _current.get()
    if budget is not None:
        budget.clock.step()
        if budget.expired():
            raise SymbolicTimeout


def _on_tick(signum: int, frame: Any) -> None:
    budget = _armed
    if budget is None or not budget.expired():
        return
    while frame is not None:   # inside a finaliser an exception is only printed: wait
        if frame.f_code.co_name == "__del__":
            return
        frame = frame.f_back
    raise SymbolicTimeout


def _install(budget: Budget) -> None:
    """Arm the backstop for `budget` when this thread may and the timer is free."""
    global _armed, _saved
    if not hasattr(signal, "setitimer") or threading.current_thread() is not threading.main_thread():
        return
    if signal.getsignal(signal.SIGVTALRM) not in (signal.SIG_DFL, signal.SIG_IGN) \
            or signal.getitimer(signal.ITIMER_VIRTUAL) != (0.0, 0.0):
        return   # someone else's timer, or an outer budget's (which keeps it)
    _saved = signal.signal(signal.SIGVTALRM, _on_tick)
    _armed = budget
    signal.setitimer(signal.ITIMER_VIRTUAL, max(budget.remaining(), 1e-3), TICK)


def _uninstall() -> None:
    signal.setitimer(signal.ITIMER_VIRTUAL, 0)
    signal.signal(signal.SIGVTALRM, _saved if _saved is not None else signal.SIG_DFL)


def bounded(fn: Callable[[], T], budget: Budget) -> T:
    """`fn()` with `budget` in force (cooperative checks and, where it can, the backstop)."""
    global _armed
    token = _current.set(budget)
    try:
        _install(budget)
        return fn()
    finally:
        if _armed is budget:   # no call before this store: the handler cannot raise after it
            _armed = None
            _uninstall()
        _current.reset(token)


def finish(value: T) -> T:
    """A numeric route's number: exact when rational, else a 30-digit decimal (when real)."""
    if isinstance(value, sympy.Expr) and value.is_number and not value.is_Rational:
        decimal = value.evalf(30)
        return decimal if decimal.is_Float else value
    return value


@dataclass
class TrainBudget:
    """The symbolic budget of one train's analysis, then a numeric one; what fell back."""

    seconds: float
    on_fall_back: Callable[[], None] = lambda: None
    """Called once when the symbolic budget runs out (the engine switches to numbers)."""
    symbolic: Budget = field(init=False)
    numeric: Budget | None = None
    fell_back: list[str] = field(default_factory=list)
    gave_up: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.symbolic = Budget(self.seconds)

    def run(self, part: str, fn: Callable[[], T], numeric: Callable[[], T] | None = None,
            default: Any = None) -> T:
        """`fn()` within the symbolic budget; once that is spent, `numeric()` (default: `fn`
        again, now answering in numbers) within the numeric one; `default` past both."""
        if self.numeric is None:
            if not self.symbolic.expired():
                try:
                    result = bounded(fn, self.symbolic)
                    if not self.symbolic.expired():
                        return result
                except SymbolicTimeout:
                    pass
            self.numeric = Budget(max(self.seconds, NUMERIC_SECONDS))
            self.on_fall_back()
        self.fell_back.append(part)
        if not self.numeric.expired():
            try:
                result = bounded(numeric or fn, self.numeric)
                if not self.numeric.expired():
                    return result
            except SymbolicTimeout:
                pass
        self.gave_up.append(part)
        return default

    def diagnostics(self, train: str, span: Span | None) -> list[dg.Diagnostic]:
        """The `symbolic-timeout` note (and `analysis-timeout` error) for what happened."""
        out: list[dg.Diagnostic] = []
        raise_to = f"`--limit symbolic_seconds={max(4 * self.seconds, 1):g}` (docs/limits.md)"
        gave_up = list(dict.fromkeys(self.gave_up))
        done = [p for p in dict.fromkeys(self.fell_back) if p not in gave_up]
        if done:
            out.append(dg.note(
                "symbolic-timeout",
                f"the symbolic analysis of train `{train}` ran out of its {self.seconds:g} s of CPU "
                f"in {self.fell_back[0]}: numbers in place of expressions from there on", span,
                notes=("computed with every parameter's value substituted (exact fractions "
                       "where the values are rational): " + ", ".join(done),),
                help=f"to keep the parameters symbolic, raise the limit: {raise_to}"))
        if gave_up:
            out.append(dg.error(
                "analysis-timeout",
                f"the analysis of train `{train}` ran out of time even with the parameters' values "
                f"substituted: no result for {', '.join(gave_up)}", span,
                notes=(f"{self.seconds:g} s of CPU symbolically, then "
                       f"{max(self.seconds, NUMERIC_SECONDS):g} s with numbers",),
                help=f"give every parameter a value, split the train, or raise the limit: {raise_to}"))
        return out
