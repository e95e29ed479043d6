"""The fuzzing invariant: every input ends clean or with located diagnostics, and ends.

One case = one text compiled with `gearlang.frontend.compile_text` (and, when it
compiled clean and the caller asks, `gearlang.analysis.api.analyze_model`), under a
per-case deadline (`signal.setitimer` on CPU time, and 4x that on the wall clock for a
blocked read; the main thread only). The outcome is one of
clean, diagnosed, crash (any exception but a GearlangError, rendering included), hang (the deadline
fired), bad-diagnostic (an error without a span inside its file, or a code that
is not kebab-case) or wrong (a generated-valid train, whose correct error codes the caller
gives as `expected`, was refused or analysed to other errors: a requirement that holds
reported failed, a usable state reported locked). Shared by tests/fuzz/ and benchmarks/fuzz.py.

Two deadlines: the test suite runs every case under `GUARD_SECONDS` (60 s of CPU), a hang
guard that no correct case comes near on any machine, so a green or red run never depends
on the machine's speed or load; benchmarks/fuzz.py measures issue 6's per-case budget,
`CASE_SECONDS` (5 s of CPU), and reports what goes past it as a hang
(`GEARLANG_CASE_SECONDS=5 python -m pytest tests/fuzz tests/test_hostile.py` does the same
for the suite's cases).
"""

from __future__ import annotations

import json
import os
import re
import signal
import traceback
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from hypothesis import HealthCheck, settings

from gearlang.diagnostics import Diagnostic, GearlangError, Severity
from gearlang.diagnostics.render import render_all
from gearlang.frontend import Compilation, compile_text

CASE_SECONDS = 5.0            # the per-case budget of issue 6 (benchmarks/fuzz.py measures it)
GUARD_SECONDS = float(os.environ.get("GEARLANG_CASE_SECONDS") or 60.0)
"""The suite's hang guard (CPU s): a bound, never a measurement of speed. Set
GEARLANG_CASE_SECONDS=5 to hold the suite's own cases to issue 6's budget, as a measurement."""
CODE_RE = re.compile(r"^[a-z][a-z0-9]*(-[a-z0-9]+)*$")
OUTCOMES = ("clean", "diagnosed", "crash", "hang", "bad-diagnostic", "wrong")


class CaseTimeout(BaseException):
    """Raised by the alarm; a BaseException so `except Exception` in gearlang cannot eat it."""


@dataclass
class Deadline:
    """Set once the alarm fired (even if the exception was swallowed, e.g. in a gc callback)."""

    fired: bool = False


@contextmanager
def deadline(seconds: float = GUARD_SECONDS, *, cpu: bool = True,
             wall_factor: float = 4.0) -> Iterator[Deadline]:
    """Interrupt the block after `seconds` of this process's CPU time (a busy machine does
    not make a case look hung) or `wall_factor` x `seconds` of wall time (a blocked read),
    with CaseTimeout; `cpu=False` makes it `seconds` of wall time only.

    The alarms repeat every 0.2 s past the deadline: an exception raised where Python
    ignores it (a gc callback, a __del__) is raised again at the next tick.
    """
    state = Deadline()

    def _fire(signum: int, frame: object) -> None:
        state.fired = True
        what = "CPU" if signum == signal.SIGPROF else "wall-clock"
        raise CaseTimeout(f"over {seconds if what == 'CPU' or not cpu else seconds * wall_factor:g}"
                          f" s of {what} time")

    wall = seconds * wall_factor if cpu else seconds
    previous = {sig: signal.signal(sig, _fire) for sig in (signal.SIGALRM, signal.SIGPROF)}
    signal.setitimer(signal.ITIMER_REAL, wall, 0.2)
    if cpu:
        signal.setitimer(signal.ITIMER_PROF, seconds, 0.2)
    try:
        yield state
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.setitimer(signal.ITIMER_PROF, 0)
        for sig, handler in previous.items():
            signal.signal(sig, handler)


@dataclass
class Outcome:
    """What one case came to; `detail` holds the traceback tail or the bad diagnostic."""

    kind: str
    stage: str = "frontend"
    detail: str = ""
    codes: tuple[str, ...] = ()
    errors: tuple[str, ...] = ()
    """The codes of the error-severity diagnostics among `codes`."""

    @property
    def ok(self) -> bool:
        return self.kind in ("clean", "diagnosed")


def diagnostic_problem(d: Diagnostic) -> str | None:
    """Why `d` breaks the contract (None when it keeps it): code shape, span inside its file."""
    if not CODE_RE.match(d.code):
        return f"code {d.code!r} is not kebab-case"
    if d.severity is not Severity.ERROR:
        return None
    span = d.span
    if span is None:
        return f"error `{d.code}` has no span: {d.message}"
    source = span.source
    if not (0 <= span.start <= span.end <= len(source.text)):
        return f"error `{d.code}` span {span.start}..{span.end} outside a {len(source.text)}-char file"
    if not 1 <= span.line <= source.line_count:
        return f"error `{d.code}` line {span.line} outside 1..{source.line_count}"
    if not 1 <= span.column <= len(source.line_text(span.line)) + 2:  # +1 end, +1 a dropped \r
        return f"error `{d.code}` column {span.column} outside line {span.line}"
    return None


def _tail(exc: BaseException, lines: int = 8) -> str:
    text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    return "\n".join(text.rstrip().splitlines()[-lines:])


def check_compilation(compilation: Compilation) -> Outcome:
    """Classify a finished compilation (the diagnostics contract and `ok` consistency);
    the diagnostics must also render (plain and coloured) and serialise to JSON, and a
    clean model must dump (`gearlang dump`)."""
    codes = tuple(d.code for d in compilation.diagnostics)
    if len(compilation.diagnostics):
        for colour in (False, True):
            render_all(compilation.diagnostics, colour)
        json.dumps([d.to_json() for d in compilation.diagnostics])
    for d in compilation.diagnostics:
        problem = diagnostic_problem(d)
        if problem:
            return Outcome("bad-diagnostic", detail=problem, codes=codes)
    if compilation.diagnostics.has_errors:
        return Outcome("diagnosed", codes=codes, errors=tuple(
            d.code for d in compilation.diagnostics if d.severity is Severity.ERROR))
    if compilation.model is None:
        return Outcome("bad-diagnostic", detail="no model and no error", codes=codes)
    compilation.model.dump()     # `gearlang dump` prints every clean model
    return Outcome("clean", codes=codes)


def analysis_available() -> bool:
    try:
        from gearlang.analysis import api
    except ImportError:
        return False
    return hasattr(api, "analyze_model")


def run_case(text: str, *, folder: Path | None = None, analyze: bool = False,
             seconds: float = GUARD_SECONDS, path: str = "<fuzz>",
             expected: frozenset[str] | None = None) -> Outcome:
    """Compile `text` (and analyse it when clean and asked) under one deadline.

    `expected`: the text is a generated-valid train and these are the analysis error codes
    a correct analysis reports (usually none); any refusal by the front end, or other
    analysis errors, is then `wrong` instead of `diagnosed`."""
    stage = ["frontend"]
    try:
        with deadline(seconds) as timer:
            outcome = _run(text, folder, analyze, path, stage)
            if expected is not None:
                outcome = _judge(outcome, expected, analyze)
        if timer.fired:   # the alarm's exception was swallowed somewhere: still over time
            return Outcome("hang", stage[0], f"over the {seconds:g} s deadline (alarm swallowed)")
        return outcome
    except CaseTimeout as exc:
        return Outcome("hang", stage[0], f"{exc}; interrupted in:\n{_tail(exc)}")


def _run(text: str, folder: Path | None, analyze: bool, path: str, stage: list[str]) -> Outcome:
    """One case; `stage[0]` says which stage is running (for a hang's report)."""
    try:
        compilation = compile_text(text, path, folder=folder)
        outcome = check_compilation(compilation)
        if not (analyze and outcome.kind == "clean" and analysis_available()):
            return outcome
        from gearlang.analysis.api import analyze_model

        stage[0] = "analysis"
        assert compilation.model is not None
        result = analyze_model(compilation.model)
        for d in result.diagnostics:
            problem = diagnostic_problem(d)
            if problem:
                return Outcome("bad-diagnostic", "analysis", problem, outcome.codes)
        codes = outcome.codes + tuple(d.code for d in result.diagnostics)
        errors = tuple(d.code for d in result.diagnostics if d.severity is Severity.ERROR)
        return Outcome("diagnosed" if errors else "clean", "analysis", codes=codes, errors=errors)
    except GearlangError as exc:   # allowed: a user error raised instead of collected
        codes = tuple(d.code for d in exc.diagnostics)
        return Outcome("diagnosed", stage[0], codes=codes, errors=codes or ("gearlang-error",))
    except RecursionError as exc:
        return Outcome("crash", stage[0], _tail(exc, 3))
    except Exception as exc:  # noqa: BLE001 - any other exception is the finding
        return Outcome("crash", stage[0], _tail(exc))


def _judge(outcome: Outcome, expected: frozenset[str], analyzed: bool) -> Outcome:
    """A generated-valid train: errors other than the expected ones are a wrong answer."""
    if outcome.kind not in ("clean", "diagnosed"):
        return outcome
    errors = set(outcome.errors)
    want = set(expected) if analyzed and outcome.stage == "analysis" else set()
    if errors != want:
        return Outcome("wrong", outcome.stage, f"error codes {sorted(errors)} on a generated-valid "
                       f"train, expected {sorted(want)}", outcome.codes, outcome.errors)
    return outcome


def assert_ok(outcome: Outcome, text: str) -> None:
    """Fail a test with the input and the traceback tail when the contract broke."""
    if not outcome.ok:
        shown = text if len(text) < 2000 else text[:2000] + f"... ({len(text)} chars)"
        raise AssertionError(f"{outcome.kind} in {outcome.stage}:\n{outcome.detail}\n"
                             f"--- input ---\n{shown}")


# ---------------------------------------------------------------- hypothesis profiles
# CI: a bounded run (a few hundred cases per test, well under a minute in total), the same
# cases every run unless HYPOTHESIS_PROFILE=explore (tests/conftest.py);
# GEARLANG_FUZZ_EXAMPLES=N scales every fuzz test to N cases (benchmarks/fuzz.py for 100k).
# No hypothesis deadline (it measures wall time, so a loaded machine would fail a case):
# hangs are the harness's guard's to find, and its CASE_SECONDS budget benchmarks/fuzz.py's.
settings.register_profile(
    "gearlang-fuzz", deadline=None,
    derandomize=os.environ.get("HYPOTHESIS_PROFILE", "gate") != "explore", print_blob=True,
    suppress_health_check=(HealthCheck.too_slow, HealthCheck.data_too_large,
                           HealthCheck.filter_too_much))


def examples(ci: int) -> int:
    """The number of cases a fuzz test runs: `ci` unless GEARLANG_FUZZ_EXAMPLES says."""
    value = os.environ.get("GEARLANG_FUZZ_EXAMPLES")
    return int(value) if value else ci


def fuzz_settings(ci: int) -> settings:
    return settings(settings.get_profile("gearlang-fuzz"), max_examples=examples(ci))
