"""Shared pytest setup: the `--bless` option regenerates golden files on purpose."""

from __future__ import annotations

import importlib
import os
from types import ModuleType
from typing import Iterator

import pytest
from hypothesis import HealthCheck, settings

# The suite is a gate, so its property tests are derandomized: the same cases every run,
# on every machine, and a failure reproduces with the same command.  Exploration is a
# separate act: HYPOTHESIS_PROFILE=explore (fresh random cases each run) or
# benchmarks/fuzz.py --seed S for the long runs.  Nothing hypothesis times may fail a test:
# no deadline (wall time per example) and no too_slow health check (wall time to draw).
UNTIMED = dict(deadline=None, print_blob=True, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("gate", derandomize=True, **UNTIMED)
settings.register_profile("explore", derandomize=False, **UNTIMED)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "gate"))


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--bless", action="store_true", default=False,
                     help="rewrite golden files (tests/ui/*.stderr, tests/reports/*) from the "
                          "current output; review the diff before committing")


@pytest.fixture
def bless(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--bless"))


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Under `-n N --dist loadgroup` (README's test command), keep the tests that share a
    module-scoped fixture on one worker, so that fixture (a CAD build, a driver process, a
    symbolic analysis) is made once and not once per worker. Tests without one spread freely."""
    for item in items:
        info = getattr(item, "_fixtureinfo", None)
        if info is None:
            continue
        shared = any(defs[-1].scope == "module" for defs in info.name2fixturedefs.values() if defs)
        if shared and not any(item.iter_markers("xdist_group")):
            item.add_marker(pytest.mark.xdist_group(item.module.__name__ if item.module else item.nodeid))
    items.sort(key=_start_early)


LONGEST_FIRST = (
    "tests/fuzz/test_fuzz_oracle.py",   # 475 + 25 trains in 13 chunks of 2-8 s, 55 s of one core
    "tests/test_cad_codegen.py",        # one xdist group (its driver fixture): about 60 s
    "tests/test_packaging.py", "tests/fuzz/test_fuzz_mutations.py", "tests/test_cad_noncircular.py",
    "tests/test_determinism.py", "tests/test_notebook.py", "tests/test_cad_refusals.py",
    "tests/test_cad_assembly.py", "tests/test_cad_bevel.py", "tests/fuzz/test_fuzz_generated.py",
    "tests/test_cad_examples.py", "tests/test_invariants.py",
)
"""Tests and modules of 10 s or more (measured in CI, pytest --durations), handed to the
xdist workers first: a long one that starts last holds the whole run up while the other
core idles (longest-first scheduling). Only the order changes, never what runs."""


NEED_TOOLS = ("tests/test_report_layout.py", "tests/test_report_render.py::test_latex_compiles")
"""Tests that run Chromium or pdflatex, which .ci/run installs in the background while the
suite starts: handed out last, so they wait for that install (tests/report_checks.py) only
if it is still going when everything else has run."""


def _start_early(item: pytest.Item) -> int:
    nodeid = item.nodeid
    if nodeid.startswith(NEED_TOOLS):
        return len(LONGEST_FIRST) + 1
    return next((rank for rank, prefix in enumerate(LONGEST_FIRST) if nodeid.startswith(prefix)),
                len(LONGEST_FIRST))


INTEGRAL_GUARD_SECONDS = 60.0
"""How long the suite lets sympy.integrate run in its child process (wall time)."""


def _noncircular_module() -> ModuleType | None:
    """The module holding integrate_exact (gearlang/analysis/noncircular.py, or its
    transmission.py once the analysis is split into subpackages)."""
    for name in ("gearlang.analysis.noncircular.transmission", "gearlang.analysis.noncircular"):
        try:
            module = importlib.import_module(name)
        except ImportError:
            continue
        if hasattr(module, "integrate_exact"):
            return module
    return None


@pytest.fixture(autouse=True)
def _integrals_wait_for_sympy(request: pytest.FixtureRequest,
                              monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """The noncircular analysis gives sympy.integrate 5 s (the integral over a turn) and 2 s
    (the antiderivative v_o) of wall time in a child process, then goes on without it: on a
    loaded machine an integral of a second of CPU then comes out `numeric` instead of `exact`
    and v_o goes missing, and an assertion or a golden report with it. Outside the fuzz and
    hostile tests (which exercise the production budgets and assert no exactness) the suite
    waits up to INTEGRAL_GUARD_SECONDS, a guard: what sympy finds is then the same on any
    machine. The explicit `seconds=` of tests/test_noncircular.py are kept."""
    path = str(request.node.path)
    module = None if ("/tests/fuzz/" in path or path.endswith("test_hostile.py")) else _noncircular_module()
    if module is not None:
        exact, check = module.integrate_exact, module.integral_check
        monkeypatch.setattr(module, "ANTIDERIVATIVE_SECONDS", INTEGRAL_GUARD_SECONDS)
        monkeypatch.setattr(exact, "__defaults__", (INTEGRAL_GUARD_SECONDS,) + exact.__defaults__[1:])
        monkeypatch.setattr(check, "__defaults__", (INTEGRAL_GUARD_SECONDS,))
    yield
