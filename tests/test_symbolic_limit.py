"""Limits.symbolic_seconds: past the budget a train's analysis falls back to numbers, with a
`symbolic-timeout` note, and those numbers are the exact results at the parameters' values.

The spec: four planetary sets (std simple_planetary, a component expanded four times)
stacked carrier to sun, every tooth count a parameter with a value. The budgets read a
`deadline.CheckClock` (`CLOCK`): 1 ms passes at each cooperative check and at no other time,
so 0.05 s runs out at the 50th check of about 300 that the symbolic analysis makes, on
every machine however loaded, and the 20 s default (20,000 checks) never does. The
production clock (CPU time) is used only where the test is of the CPU-time backstop itself,
and there the work never ends by itself. The limited run comes first, and the exact run
after it also shows that the interrupted run left sympy's state sound.
"""

from __future__ import annotations

import json
import signal
import threading
import time
from typing import Iterator

import jsonschema
import pytest
import sympy
from sympy.core.cache import clear_cache

from gearlang.analysis import deadline
from gearlang.analysis.api import analyze_model
from gearlang.analysis.result import AnalysisResult
from gearlang.frontend import compile_text
from gearlang.limits import Limits, using
from gearlang.model import Model
from gearlang.report.json_out import report_json
from tests.test_report_json import SCHEMA

LOW = Limits(symbolic_seconds=0.05)
SECONDS_PER_CHECK = 0.001
"""The test clock's rate: LOW runs out at the 50th cooperative check."""


def check_clock() -> deadline.CheckClock:
    """A fresh clock counting the cooperative checks (see the module docstring)."""
    return deadline.CheckClock(SECONDS_PER_CHECK)


def stacked_planetaries(n: int) -> str:
    """n simple planetaries with parameter teeth, each carrier driving the next sun."""
    lines = ["import std.planetary.simple_planetary"]
    for i in range(1, n + 1):
        sun, planet = 18 + (i % 5) * 3, 15 + (i % 4) * 3
        lines += [f"param S{i} = {sun}", f"param R{i} = {sun + 2 * planet}"]
    lines += ["train stack {", "    module 2mm", "    face_width 20mm", "    ground f"]
    lines += [f"    set p{i} = simple_planetary(sun = S{i}, ring = R{i}, planets = 3)"
              for i in range(1, n + 1)]
    lines += ["    shaft input, output", "    revolute input, output -> f", "    join input, p1.sun"]
    lines += [f"    join p{i}.carrier, p{i + 1}.sun" for i in range(1, n)]
    held = ", ".join(f"p{i}.ring" for i in range(1, n + 1))
    lines += [f"    join p{n}.carrier, output", f"    analyze {{ input input output output held {held} }}",
              "}"]
    return "\n".join(lines) + "\n"


SPEC = stacked_planetaries(4)


def _model() -> Model:
    compilation = compile_text(SPEC)
    assert compilation.ok, list(compilation.diagnostics)
    assert compilation.model is not None
    return compilation.model


@pytest.fixture(scope="module")
def runs() -> tuple[AnalysisResult, AnalysisResult]:
    """(limited, exact): the limited analysis first, on a cold cache, then the exact one
    (the default limit), both on the check-counting clock."""
    clear_cache()
    with deadline.using_clock(check_clock()) as clock, using(LOW):
        limited = analyze_model(_model())
    assert clock.checks > 50   # it did run out (the 50th check raised), and went on in numbers
    with deadline.using_clock(check_clock()) as clock:
        exact = analyze_model(_model())
    assert 50 < clock.checks < Limits().symbolic_seconds / SECONDS_PER_CHECK
    return limited, exact


@pytest.fixture
def counted() -> Iterator[deadline.CheckClock]:
    """The check-counting clock in force for one test."""
    with deadline.using_clock(check_clock()) as clock:
        yield clock


def _codes(result: AnalysisResult) -> list[str]:
    return [d.code for d in result.diagnostics]


def _same(a: sympy.Expr, b: sympy.Expr) -> bool:
    return sympy.cancel(a - b) == 0


def test_a_lowered_limit_gives_the_note(runs: tuple[AnalysisResult, AnalysisResult]) -> None:
    limited, exact = runs
    assert "symbolic-timeout" not in _codes(exact)
    (note,) = [d for d in limited.diagnostics if d.code == "symbolic-timeout"]
    assert note.severity.value == "note"
    assert note.span is not None and note.span.text == "stack"
    assert note.message.startswith("the symbolic analysis of train `stack` ran out of its 0.05 s "
                                   "of CPU in the ")
    assert "the ratios" in note.notes[0] and "the torque relations" in note.notes[0]
    assert "--limit symbolic_seconds=" in (note.help or "")
    assert "analysis-timeout" not in _codes(limited)


def test_the_numbers_are_the_exact_results_at_the_values(
        runs: tuple[AnalysisResult, AnalysisResult]) -> None:
    limited, exact = runs
    fast, slow = limited.trains[0], exact.trains[0]
    values = slow.train.bindings()
    (ratio,) = fast.ratios
    (reference,) = slow.ratios
    assert ratio.g_symbolic.is_Rational and ratio.g_symbolic == ratio.g
    assert reference.g_symbolic.free_symbols   # the exact run kept the teeth symbolic
    assert ratio.g == reference.g == sympy.cancel(reference.g_symbolic.xreplace(values))
    assert ratio.i == reference.i
    assert fast.independent == slow.independent
    for body, speed in slow.speeds.items():
        assert _same(fast.speeds[body], speed.xreplace(values)), body
    assert len(fast.torque_relations) == len(slow.torque_relations) == 1
    fast_t, slow_t = fast.torque_relations[0].torques, slow.torque_relations[0].torques
    assert fast_t.keys() == slow_t.keys()
    for member, torque in slow_t.items():
        assert _same(fast_t[member], torque.xreplace(values)), member
    assert fast.mobility == slow.mobility
    assert [p.a for p in fast.pairs] == [p.a for p in slow.pairs]


def test_the_json_stays_valid(runs: tuple[AnalysisResult, AnalysisResult]) -> None:
    limited, _ = runs
    data = json.loads(json.dumps(report_json(limited, "stack.gear")))
    jsonschema.validate(data, SCHEMA)
    (g,) = [r["g"] for r in data["trains"][0]["ratios"]]
    assert g["symbolic"] == g["exact"] and g["float"] == float(sympy.Rational(g["exact"]))
    (note,) = [d for d in data["diagnostics"] if d["code"] == "symbolic-timeout"]
    assert note["severity"] == "note" and note["line"] is not None


def test_cooperative_checks_alone_off_the_main_thread(
        runs: tuple[AnalysisResult, AnalysisResult], counted: deadline.CheckClock) -> None:
    """No signal backstop outside the main thread: the checks between steps still stop it."""
    _, exact = runs
    found: list[AnalysisResult] = []

    def work() -> None:
        with using(LOW):
            found.append(analyze_model(_model()))

    thread = threading.Thread(target=work)
    thread.start()
    thread.join()
    (result,) = found
    assert "symbolic-timeout" in _codes(result)
    assert result.trains[0].ratios[0].g == exact.trains[0].ratios[0].g


@pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="no interval timers")
def test_the_backstop_interrupts_one_long_sympy_call() -> None:
    """Sympy work with no cooperative check inside, that never ends by itself: only the CPU
    timer (the production clock) can stop it, and the timer and handler are gone afterwards.
    The 60 s loop bound is a guard against a broken backstop, not a measurement."""
    x, y, z, w = sympy.symbols("x y z w")
    assert deadline.clock is deadline.CPU_CLOCK

    def endless() -> str:
        guard = time.monotonic() + 60
        while time.monotonic() < guard:
            clear_cache()
            sympy.expand((x + y + z + w + 1) ** 6)
        return "the backstop never fired"

    with pytest.raises(deadline.SymbolicTimeout):
        deadline.bounded(endless, deadline.Budget(0.05))
    assert signal.getitimer(signal.ITIMER_VIRTUAL) == (0.0, 0.0)
    assert signal.getsignal(signal.SIGVTALRM) == signal.SIG_DFL
    assert sympy.expand((x + 1) ** 3) == x**3 + 3 * x**2 + 3 * x + 1


def test_no_timer_is_left_behind(runs: tuple[AnalysisResult, AnalysisResult]) -> None:
    if hasattr(signal, "setitimer"):
        assert signal.getitimer(signal.ITIMER_VIRTUAL) == (0.0, 0.0)
        assert signal.getsignal(signal.SIGVTALRM) == signal.SIG_DFL


class ReadingClock:
    """A test clock one second further on at every reading: a budget of less than a second
    is spent before its first part starts, whatever the machine."""

    def __init__(self) -> None:
        self.readings = 0

    def now(self) -> float:
        self.readings += 1
        return float(self.readings)

    def step(self) -> None:
        pass


def test_a_numeric_route_out_of_time_is_an_error(monkeypatch: pytest.MonkeyPatch) -> None:
    """Numbers too slow (here: both budgets spent before the first part): the train is left
    out with an `analysis-timeout` error at its name, and the JSON is still valid."""
    monkeypatch.setattr(deadline, "NUMERIC_SECONDS", 0.5)
    with deadline.using_clock(ReadingClock()), using(Limits(symbolic_seconds=0.5)):
        result = analyze_model(_model())
    assert result.trains == []
    (error,) = [d for d in result.diagnostics if d.code == "analysis-timeout"]
    assert error.severity.value == "error" and error.span is not None and error.span.text == "stack"
    assert "the equations" in error.message
    jsonschema.validate(json.loads(json.dumps(report_json(result, "stack.gear"))), SCHEMA)


def test_the_default_limit_keeps_a_small_train_symbolic() -> None:
    """The default 20 s at 10 ms a check (about this machine's pace: 150 checks take 1.5 s):
    two sets stay symbolic, decided by the count and not by the machine's speed."""
    with deadline.using_clock(deadline.CheckClock(0.01)):
        result = analyze_model(compile_text(stacked_planetaries(2)).model)  # type: ignore[arg-type]
    assert "symbolic-timeout" not in _codes(result)
    assert result.trains[0].ratios[0].g_symbolic.free_symbols


def test_numeric_values_are_exact_fractions_or_decimals() -> None:
    assert deadline.finish(sympy.Rational(3, 7)) == sympy.Rational(3, 7)
    decimal = deadline.finish(sympy.sqrt(3) / 2)
    assert decimal.is_Float and abs(decimal - sympy.sqrt(3) / 2) < 1e-28
    assert deadline.finish(sympy.Symbol("w_sun")) == sympy.Symbol("w_sun")


@pytest.mark.parametrize("seconds, note", [
    (0.25, "0.25 s of CPU symbolically, then 10 s with numbers"),   # the numeric floor, 10 s
    (12.0, "12 s of CPU symbolically, then 12 s with numbers"),     # never less than the limit
])
def test_the_timeout_error_says_how_long_each_route_had(seconds: float, note: str) -> None:
    """The `analysis-timeout` error's note gives the two budgets the train had: its
    symbolic seconds, then max(those, NUMERIC_SECONDS = 10 s) with numbers (TrainBudget.run),
    and the help the limit to raise, four times the one that ran out."""
    budget = deadline.TrainBudget(seconds)
    budget.fell_back.append("the ratios")
    budget.gave_up.append("the ratios")
    (error,) = budget.diagnostics("stack", None)
    assert error.code == "analysis-timeout" and error.severity.value == "error"
    assert error.message == ("the analysis of train `stack` ran out of time even with the "
                             "parameters' values substituted: no result for the ratios")
    assert error.notes == (note,)
    assert error.help is not None and error.help.endswith(
        f"`--limit symbolic_seconds={4 * seconds:g}` (docs/limits.md)")
