"""Run a search: the chunks on this machine or a Dask cluster, the merge, the ranking, and
the full analysis of every kept candidate (the only thing that decides what is reported).

Schedulers: `workers=None` runs the chunks in this process, one after the other (a plain
loop: Ctrl-C stops between chunks); `workers=N` starts a `distributed.LocalCluster` of N
single-threaded worker processes; `scheduler="tcp://host:port"` uses an existing cluster.
Chunks are runs of whole units (space.py: CHUNK candidates in one process, a few large
tasks per Dask worker); the merge sorts by exact keys and then by index, so every
scheduler and every chunking reports the same designs.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import field
from fractions import Fraction
from typing import Any, Callable

import sympy

from gearlang.analysis import requirements as req
from gearlang.analysis.api import analyze_train, at_the_call, run_hooks
from gearlang.diagnostics import Diagnostic, Severity, error
from gearlang.exact import as_expr
from gearlang.model import Train
from gearlang.records import dataclass
from gearlang.search.compile import Problem, SearchError
from gearlang.search.deny import Deny
from gearlang.search.engine import Candidate, ChunkResult, evaluate_chunk, kernels, rank, trim

Progress = Callable[[int, int, "Candidate | None", "Problem"], None]


@dataclass
class Design:
    """A kept candidate after its full analysis."""

    params: dict[str, Fraction]
    objectives: list[tuple[str, str, sympy.Expr]]    # (text, sense, exact value)
    ratios: list[dict[str, Any]]
    front: int
    index: int
    warnings: tuple[Diagnostic, ...] = ()   # the full analysis' own, each with its place


@dataclass
class SearchResult:
    train: str
    size: int
    evaluated: int = 0
    pruned: int = 0           # by the kernels
    rejected: int = 0         # by the exact test
    found: int = 0            # exact solutions
    failed_analysis: int = 0  # exact solutions the full analysis refused (pair geometry, ...)
    designs: list[Design] = field(default_factory=list)
    solutions: list[Candidate] | None = None   # every exact solution, when asked for
    interrupted: bool = False
    stopped_verifying: bool = False   # Ctrl-C during the full analysis of the kept designs
    seconds: float = 0.0
    workers: int = 1
    notes: list[str] = field(default_factory=list)
    cpu: dict[int, float] = field(default_factory=dict)   # chunk CPU seconds by process id
    measured: int = 0         # solutions whose objectives the analysis measured (no closed form)
    deny: Deny | None = None  # `--deny warnings` / `--deny CODE`
    denied: int = 0           # solutions the full analysis passed, dropped for a denied warning
    denied_codes: dict[str, int] = field(default_factory=dict)   # code: dropped designs that have it
    best_denied: Design | None = None   # the best of them (what `designs-denied` shows)


def bind(train: Train, problem: Problem, values: tuple[Fraction, ...]) -> Train:
    """The train with each searched parameter given its value."""
    params = dict(train.params)
    for a, v in zip(problem.space.axes, values):
        # a listed value the sweep could only approximate (20deg = pi/9) is bound exactly
        exact = (a.domain.items[a.exact.index(v)] if a.exact is not None and v in a.exact
                 else sympy.Rational(v.numerator, v.denominator))
        params[a.name] = dataclasses.replace(params[a.name], value=exact, domain=None)
    return dataclasses.replace(train, params=params)


def verify(train: Train, problem: Problem, candidate: Candidate, front: int) -> Design | None:
    """The full analysis of one candidate: a Design when it has no error and meets every
    requirement, else None."""
    bound = bind(train, problem, candidate.values)
    analysis = analyze_train(bound)
    run_hooks(bound, analysis)
    if any(d.severity is Severity.ERROR for d in analysis.diagnostics):
        return None
    if any(r.satisfied is not True for r in analysis.requirements):
        return None
    warnings = tuple(at_the_call(bound, [d for d in analysis.diagnostics if d.severity is Severity.WARNING]))
    objectives = []
    for objective in bound.search.objectives if bound.search else ():
        try:
            values = {s: as_expr(req.READERS[m.function](m, bound, analysis)) for s, m in objective.measures}
        except req.Unavailable as exc:   # not a candidate's fault: no design can be measured
            raise SearchError([error(
                "objective-unavailable", f"cannot measure `{objective.text}`: {exc}", objective.span,
                help=exc.help or "search for a measure this train's analysis gives")]) from None
        objectives.append((objective.text, objective.sense,
                           as_expr(bound.bind(as_expr(objective.expr.xreplace(values))))))
    ratios = []   # a block's ratio in a state is also that state's: each once
    for ratio in [_ratio_json(r) for r in analysis.ratios] + \
            [_ratio_json(s.ratio) for s in analysis.states if s.ratio is not None]:
        if ratio not in ratios:
            ratios.append(ratio)
    return Design({a.name: v for a, v in zip(problem.space.axes, candidate.values)}, objectives,
                  ratios, front, candidate.index, warnings)


def _measured(train: Train, problem: Problem, candidate: Candidate) -> Candidate:
    """A solution whose objectives have no closed form, measured by its own analysis."""
    from gearlang.search.kernels import UNRANKED, as_fraction, ranked

    bound = bind(train, problem, candidate.values)
    analysis = analyze_train(bound)
    run_hooks(bound, analysis)
    values, key = [], []
    assert bound.search is not None
    for objective, known in zip(bound.search.objectives, candidate.objectives):
        if known is None:
            try:
                subs = {s: as_expr(req.READERS[m.function](m, bound, analysis)) for s, m in objective.measures}
                known = as_expr(bound.bind(as_expr(objective.expr.xreplace(subs))))
            except req.Unavailable:
                known = sympy.oo if objective.sense == "minimize" else -sympy.oo
        values.append(known)
        if known in (sympy.oo, -sympy.oo) or not ranked(known):   # unmeasurable or undefined: last
            key.append(UNRANKED)
            continue
        fraction = as_fraction(known)
        key.append(fraction if objective.sense == "minimize" else -fraction)
    return dataclasses.replace(candidate, objectives=tuple(values), key=tuple(key))


def _ratio_json(ratio: Any) -> dict[str, Any]:
    g = as_expr(ratio.g)
    return {"input": ratio.input, "output": ratio.output, "held": list(ratio.held),
            "state": ratio.state, "g": str(g), "float": float(g) if g.is_number else None}


def _local(problem: Problem, chunks: list[tuple[int, int]], keep_all: bool, take: Callable) -> None:
    for start, stop in chunks:
        take(evaluate_chunk(problem, start, stop, keep_all))


def _dask(problem: Problem, chunks: list[tuple[int, int]], keep_all: bool, take: Callable,
          client: Any) -> None:
    from distributed import as_completed

    shared = client.scatter(problem, broadcast=True)
    futures = [client.submit(evaluate_chunk, shared, start, stop, keep_all, pure=False)
               for start, stop in chunks]
    try:
        for future in as_completed(futures):
            take(future.result())
    except BaseException:
        client.cancel(futures)
        raise


class SchedulerUnreachable(Exception):
    """`--scheduler ADDRESS` names no Dask scheduler this machine can reach."""

    def __init__(self, address: str, cause: BaseException):
        super().__init__(f"{address}: {cause}")
        self.address, self.cause = address, cause


QUIET_WORKERS = {"distributed.worker.profile.enabled": False,
                 "distributed.admin.system-monitor.gil.enabled": False}
"""Dask's statistical profiler samples every worker thread each 10 ms and its GIL monitor
each 1 ms: both take the GIL from the sweep, which is one Python thread's work."""


def local_cluster(workers: int) -> Any:
    """A `distributed.LocalCluster` of single-threaded worker processes. Dask's nanny sets
    MALLOC_TRIM_THRESHOLD_ in its workers, which turns off glibc's adaptive mmap threshold:
    every chunk's arrays were then mapped and faulted in afresh (2.8x the CPU of the same
    chunks in-process, measured); the thresholds are set high instead."""
    import dask
    from distributed import LocalCluster

    big = str(1 << 30)
    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": big,
                          "distributed.nanny.pre-spawn-environ.MALLOC_MMAP_THRESHOLD_": big,
                          **QUIET_WORKERS}):
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                            dashboard_address=None)


def search(train: Train, problem: Problem, *, workers: int | None = None, scheduler: str | None = None,
           client: Any = None, keep_all: bool = False, progress: Progress | None = None,
           deny: Deny | None = None) -> SearchResult:
    """Every chunk, merged; the best `problem.keep` verified by the full analysis. The
    chunks keep only the candidates that can be among the best; where the full analysis
    refuses some of them (a check or requirement the kernels cannot model) or `deny`
    drops them (a warning of theirs), the sweep runs again keeping more, until `keep`
    designs pass or every solution has been analysed. The full analysis runs here, in
    this process, whatever the scheduler of the sweep."""
    started = time.perf_counter()
    result = SearchResult(problem.train, problem.space.size, deny=deny)
    objectives = len(problem.objectives)
    verdicts: dict[int, Design | None] = {}   # a candidate's full analysis, by index, across sweeps
    own = None
    try:
        if client is None and (workers or scheduler):
            from distributed import Client

            if scheduler:
                try:
                    refused(scheduler)
                    client = own = Client(scheduler, timeout="10s")
                except (OSError, TimeoutError, ValueError) as exc:
                    raise SchedulerUnreachable(scheduler, exc) from None
            else:
                client = own = Client(local_cluster(workers or 1))
        if client is not None:
            result.workers = len(client.scheduler_info().get("workers", {})) or 1
        else:
            kernels(problem)   # compiled once, before the first chunk
        asked, sweeps = problem, 0
        while True:
            sweeps += 1
            kept = _sweep(train, asked, result, keep_all, progress, client)
            failed, last = _verify_best(train, problem, kept, result, keep_all, verdicts)
            # every candidate a trim dropped had asked.keep kept ones ahead of it: none can
            # rank before the last design taken when that design is among the first asked.keep
            if keep_all or result.interrupted or len(kept) >= result.found or \
                    (len(result.designs) >= problem.keep and last <= asked.keep):
                break
            asked = dataclasses.replace(asked, keep=2 * asked.keep + failed)
        if sweeps > 1:
            why = [f"the full analysis refused {result.failed_analysis}"] if result.failed_analysis else []
            why += [f"{deny.flag()} dropped {result.denied}"] if deny is not None and result.denied else []
            result.notes.append(f"{' and '.join(why)} of the best solutions: the sweep ran {sweeps} "
                                f"times, keeping up to {asked.keep} candidates")
    finally:
        if own is not None:
            cluster = getattr(own, "cluster", None)
            own.close()
            if cluster is not None and not scheduler:
                cluster.close()
    if any(o.expr is None for o in problem.objectives):
        result.notes.append("objectives without a closed form were measured by the analysis of "
                            f"each of the {result.measured} solutions")
    if problem.unused:
        result.notes.append("not searched, as nothing in the train reads "
                            + ("them" if len(problem.unused) > 1 else "it") + ": "
                            + ", ".join(f"`{n}`" for n in problem.unused))
    if problem.open_requirements:
        result.notes.append("decided only by the full analysis of each kept design (no closed form): "
                            + "; ".join(f"`{t}`" for t in problem.open_requirements))
    result.seconds = time.perf_counter() - started
    return result


def _sweep(train: Train, problem: Problem, result: SearchResult, keep_all: bool,
           progress: Progress | None, client: Any) -> list[Candidate]:
    """One pass over the space: the candidates that can be among `problem.keep` best (every
    solution with `keep_all`), the counts in `result` (a pass's own); Ctrl-C keeps what
    was evaluated so far."""
    result.evaluated = result.pruned = result.rejected = result.found = 0
    kept: list[Candidate] = []
    best: list[Candidate | None] = [None]
    objectives = len(problem.objectives)

    def take(chunk: ChunkResult) -> None:
        result.evaluated += chunk.evaluated
        result.pruned += chunk.pruned
        result.rejected += chunk.rejected
        result.found += chunk.found
        result.cpu[chunk.process] = result.cpu.get(chunk.process, 0.0) + chunk.cpu
        kept.extend(chunk.solutions)
        if not keep_all and len(kept) > 4 * problem.keep + 1000:
            kept[:] = trim(kept, problem.keep, objectives)
        if chunk.solutions and objectives:
            top = min(chunk.solutions, key=lambda c: (c.key, c.index))
            if best[0] is None or (top.key, top.index) < (best[0].key, best[0].index):
                best[0] = top
        elif chunk.solutions and best[0] is None:
            best[0] = min(chunk.solutions, key=lambda c: c.index)
        if progress is not None:
            progress(result.evaluated, result.size, best[0], problem)

    try:
        if client is not None:
            _dask(problem, problem.space.chunks(result.workers), keep_all, take, client)
        else:
            _local(problem, problem.space.chunks(), keep_all, take)
    except KeyboardInterrupt:
        result.interrupted = True
        result.notes.append("interrupted: the designs below come from the candidates evaluated so far")
    if any(o.expr is None for o in problem.objectives):
        kept = [_measured(train, problem, c) for c in kept]
        result.measured = len(kept)
    return kept


def _verify_best(train: Train, problem: Problem, kept: list[Candidate], result: SearchResult,
                 keep_all: bool, verdicts: dict[int, Design | None]) -> tuple[int, int]:
    """The full analysis of the kept candidates, best first, until `problem.keep` pass
    (each candidate analysed once over every sweep); returns (how many it refused or
    `--deny` dropped, the 1-based place of the last one it looked at)."""
    ordered = rank(kept, len(problem.objectives))
    if keep_all:
        result.solutions = [c for _, c in ordered]
    result.designs, failed, place = [], 0, 0
    result.denied, result.denied_codes, result.best_denied = 0, {}, None
    deny = result.deny
    try:
        for place, (front, candidate) in enumerate(ordered, 1):
            if candidate.index not in verdicts:
                verdicts[candidate.index] = verify(train, problem, candidate, front)
            design = verdicts[candidate.index]
            denied = deny.denied(design.warnings) if deny is not None and design is not None else []
            if design is None:
                failed += 1
            elif denied:
                result.denied += 1
                for code in denied:
                    result.denied_codes[code] = result.denied_codes.get(code, 0) + 1
                if result.best_denied is None:
                    result.best_denied = dataclasses.replace(design, front=front)
            else:
                result.designs.append(dataclasses.replace(design, front=front))
            if len(result.designs) >= problem.keep:
                break
    except KeyboardInterrupt:   # the designs so far are verified; the rest are not known
        result.interrupted = result.stopped_verifying = True
        result.notes.append(f"interrupted while re-verifying the designs: {len(result.designs)} "
                            f"verified before Ctrl-C, the other solutions not analysed")
    result.failed_analysis = failed
    return failed + result.denied, place


def refused(scheduler: str) -> None:
    """Raise at once when nothing listens at a tcp:// address (a refused connection is
    final; Dask would retry it for its whole 10 s timeout). Other schemes and hosts
    that do not answer are left to Dask's own timeout."""
    import socket
    from urllib.parse import urlsplit

    parts = urlsplit(scheduler if "://" in scheduler else f"tcp://{scheduler}")
    if parts.scheme != "tcp" or parts.hostname is None:
        return
    try:
        port = parts.port or 8786
    except ValueError:   # a port that is not a number: Dask's own diagnosis
        return
    try:
        with socket.create_connection((parts.hostname, port), timeout=2.0):
            pass
    except ConnectionRefusedError:
        raise
    except OSError:   # unresolved or silent: Dask decides, within its timeout
        return

