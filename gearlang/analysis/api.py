"""The analysis entry points: compile (gearlang.frontend), then analyse every train.

`analyze(path_or_text)` -> AnalysisResult; `analyze_model(model)` for a Model built
elsewhere. Per train: the graph and its carriers, mobility (Eq. 1.2 and the rank),
closure (Willis, Eq. 1.20-1.23), ratios, the 2-dof speed table (Table 1.3) and speed
relation (Eq. 1.23c), torques (Eq. 1.24-1.26), states, drives, instant centres (§1.8);
then the other rooms' checks (constraints, circulating power, requirements, pairs,
noncircular), each `(train, analysis) -> (list, list[Diagnostic])`.
"""

from __future__ import annotations

import dataclasses
import re
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Iterable

import sympy

from gearlang import diagnostics as dg
from gearlang.analysis import power, requirements
from gearlang.analysis.constraints import conditions as constraints
from gearlang.analysis.deadline import TrainBudget, finish
from gearlang.analysis.geometry import pairs
from gearlang.analysis.losses.train import analyze_losses
from gearlang.analysis.kinematics.closure import Closure
from gearlang.analysis.kinematics.graph import MechanismGraph, build_graph
from gearlang.analysis.kinematics.instant_centers import instant_centers
from gearlang.analysis.kinematics.mobility import mobility
from gearlang.analysis.kinematics.blocks import (block_drives, block_ratios, default_verdicts,
                                                 train_torques)
from gearlang.analysis.kinematics.states import Engine
from gearlang.analysis.noncircular import transmission as noncircular
from gearlang.analysis.result import AnalysisResult, KinematicsError, Ratio, TrainAnalysis
from gearlang.exact import as_expr
from gearlang.limits import current
from gearlang.model import Analysis, Model, Train

if TYPE_CHECKING:
    from gearlang.frontend import Compilation

# The other rooms' checks, in order (requirements last: they read the others' results),
# each (train, analysis) -> (items, diagnostics), and the TrainAnalysis slot they fill.
HOOKS: tuple[tuple[Callable, str], ...] = (
    (constraints.check_train, "constraints"),
    (power.circulating_power, "circulating_power"),
    (pairs.analyze_pairs, "pairs"),
    (noncircular.analyze_noncircular, "noncircular"),
    (analyze_losses, "efficiency"),
    (requirements.evaluate, "requirements"),
)
HOOK_PARTS = {"constraints": "the constraints", "circulating_power": "the circulating power",
              "pairs": "the pair geometry", "noncircular": "the noncircular pairs",
              "efficiency": "the efficiency",
              "requirements": "the requirements"}


def analyze(path_or_text: str | Path, include_paths: Iterable[str | Path] = (),
            train: str | None = None) -> AnalysisResult:
    """Compile and analyse every train that compiled cleanly: errors of one train do not
    stop another (errors outside any train, such as an import, stop them all).

    `train`: analyse only that train, and keep only its diagnostics and the file's (the
    other trains' errors are not its own); an unknown name analyses nothing."""
    from gearlang.frontend import compile_any

    return analyze_compilation(compile_any(path_or_text, include_paths=include_paths), train)


def analyze_compilation(compilation: Compilation, train: str | None = None) -> AnalysisResult:
    """`analyze` of a file already compiled (the CLI's standard input, say); `train` as there."""
    model = compilation.model
    if model is None:
        return AnalysisResult(None, [], list(compilation.diagnostics))
    if train is None:
        diagnostics = list(compilation.diagnostics)
        chosen = [t for t in model.trains if compilation.train_ok(t.name)]
    else:
        diagnostics = compilation.diagnostics_for(train)
        chosen = [t for t in model.trains if t.name == train and compilation.train_ok(t.name)]
    result = analyze_model(model, chosen)
    result.diagnostics = diagnostics + result.diagnostics
    return result


def analyze_model(model: Model, trains_: Iterable[Train] | None = None,
                  kinematics: Callable[[Train, TrainBudget], TrainAnalysis] | None = None,
                  hook: Callable[[str, Callable, Train, TrainAnalysis], tuple] | None = None,
                  report: bool = True) -> AnalysisResult:
    """Analyse every train of a compiled model (or only `trains_`): kinematics first, then
    the other rooms, each train within its symbolic budget (Limits.symbolic_seconds,
    gearlang.analysis.deadline). `kinematics`: what gives a train's kinematics in place of
    `analyze_train` (gearlang.session's, from its cache when the train's kinematic content
    is unchanged); `hook(slot, check, train, analysis)`: what runs one room's check while
    the budget is symbolic (the session's, from its cache by what that check reads).
    `report=False` (`gearlang check`, which prints diagnostics only) leaves out what only
    the report shows (analyze_train's `report`); every diagnostic is the same."""
    own = partial(analyze_train, report=report)
    trains: list[TrainAnalysis] = []
    diagnostics: list[dg.Diagnostic] = []
    for train in model.trains if trains_ is None else trains_:
        budget = TrainBudget(current().symbolic_seconds)
        try:
            analysis = (kinematics or own)(train, budget)
        except _OutOfTime:   # not even its mobility: the train has no results to show
            diagnostics.extend(budget.diagnostics(train.name, train.span))
            continue
        run_hooks(train, analysis, budget, hook)
        analysis.diagnostics.extend(budget.diagnostics(train.name, train.span))
        analysis.diagnostics[:] = at_the_call(train, analysis.diagnostics)
        trains.append(analysis)
        diagnostics.extend(analysis.diagnostics)
    return AnalysisResult(model, trains, diagnostics)


def at_the_call(train: Train, diagnostics: list[dg.Diagnostic]) -> list[dg.Diagnostic]:
    """Each diagnostic an analysis room placed inside a component's file, with a label at
    every `set` line its instance was made through (the front end's InstanceDiagnostics does
    the same for its own): the member it names (`x.planet`), else the one instance made from
    that file. The user's own file then always holds a place to look at."""
    out = []
    for d in diagnostics:
        origin = _origin(train, d) if d.span is not None and d.span.file != train.span.file else ()
        extra = tuple(dg.Label(span, "in the component instance made here") for span in origin
                      if not any(label.span == span for label in d.labels))
        notes = (STDLIB_NOTE,) if origin and d.help and _in_stdlib(d.span.file) else ()  # type: ignore[union-attr]
        out.append(dataclasses.replace(d, labels=d.labels + extra, notes=d.notes + notes) if extra or notes else d)
    return out


STDLIB_NOTE = ("the component is the standard library's: what the help names is its text, so change "
               "the arguments of your `set` line, or copy the component's file into your folder, "
               "import it from there and edit it")
"""Said of a diagnostic with a help inside a stdlib component (its file is not the user's)."""


def _in_stdlib(file: str) -> bool:
    from gearlang._paths import stdlib_dir

    try:
        return Path(file).resolve().is_relative_to(stdlib_dir().resolve())
    except OSError:
        return False


def _origin(train: Train, d: dg.Diagnostic) -> tuple:
    assert d.span is not None   # at_the_call asks only of a located diagnostic
    for name in re.findall(r"`([A-Za-z_][\w.]*)", d.message):
        body = name if name in train.bodies else (train.gears[name].body if name in train.gears else None)
        if body is not None and train.origins.get(body):
            return train.origins[body]
    chains = {train.origins[b] for b, body in train.bodies.items()
              if train.origins.get(b) and body.span.file == d.span.file}
    return chains.pop() if len(chains) == 1 else ()

def run_hooks(train: Train, analysis: TrainAnalysis, budget: TrainBudget | None = None,
              hook: Callable[[str, Callable, Train, TrainAnalysis], tuple] | None = None) -> None:
    """Run the other rooms' checks on one analysed train, filling their slots; once the
    symbolic budget is spent, on the train with its parameters' values substituted.
    `hook`: runs a check in place of calling it (analyze_model)."""
    budget = budget or TrainBudget(current().symbolic_seconds)
    call = hook or (lambda slot, function, train_, analysis_: function(train_, analysis_))
    bound: list[Train] = []

    def numeric(function: Callable) -> tuple[list, list[dg.Diagnostic]]:
        bound[:] = bound or [train.bound()]
        return function(bound[0], analysis)

    for function, slot in HOOKS:
        items, diags = budget.run(HOOK_PARTS[slot],
                                  partial(call, slot, function, train, analysis),
                                  numeric=partial(numeric, function), default=([], []))
        getattr(analysis, slot).extend(items)
        analysis.diagnostics.extend(diags)


class _OutOfTime(Exception):
    """The mobility could not be found even with numbers: the train has no analysis."""


def analyze_train(train: Train, budget: TrainBudget | None = None, report: bool = True) -> TrainAnalysis:
    """The kinematics of one train: graph, mobility, closure, ratios, tables, statics.

    Each part runs under `budget` (a new one of Limits.symbolic_seconds by default, whose
    note is then added here): symbolic while it lasts, then with numbers (deadline.py).
    `report=False`: without the parts no diagnostic and no other room reads (the speed
    table and relation, the torque relations, the instant centres), for `gearlang check`."""
    own = budget is None
    budget = budget or TrainBudget(current().symbolic_seconds)
    built = budget.run("the equations", lambda: _equations(train))
    found = built and budget.run("the mobility", lambda: mobility(built[0], built[2]))
    if not found:
        if own:
            raise KinematicsError("; ".join(d.message for d in budget.diagnostics(train.name, train.span)),
                                  code="analysis-timeout")
        raise _OutOfTime
    graph, symbolic, exact = built
    mob, diags = found
    engine = Engine(graph, symbolic, exact)
    if budget.numeric is not None:
        engine.numbers()
    budget.on_fall_back = engine.numbers
    independent, speeds = budget.run("the speeds", lambda: _speeds(engine), default=((), {}))
    ta = TrainAnalysis(
        train=train, bodies=tuple(graph.bodies), graph=graph, mobility=mob,
        relations=list(symbolic.relations), independent=independent, speeds=speeds,
        solver=engine)
    ta.diagnostics.extend(graph.diagnostics)
    ta.diagnostics.extend(diags)
    ta.notes.extend(mob.notes)
    asked: set[str] = set()
    for index, block in enumerate(train.analyses, 1):   # each block its own question
        ratios, verdicts, ratio_diags = budget.run(
            "the ratios", partial(block_ratios, engine, block, index, mob.effective),
            default=([], [], []))
        ta.ratios.extend(ratios)
        ta.states.extend(verdicts)
        asked.update(v.name for v in verdicts)
        ta.diagnostics.extend(ratio_diags)
    if train.states:
        others, state_diags = budget.run("the states", lambda: default_verdicts(engine, asked),
                                         default=([], []))
        ta.states.extend(others)
        ta.diagnostics.extend(state_diags)
    if report and mob.effective == 2:
        ta.speed_table = budget.run("the speed table", engine.speed_table, default=[])
        ta.speed_relation = budget.run("the speed relation", engine.speed_relation)
    if report:
        ta.torque_relations = budget.run(
            "the torque relations", lambda: train_torques(engine, mob.effective, ta.states), default=[])
    for index, block in enumerate(train.analyses, 1):
        if block.drives:
            moving, drive_diags = budget.run(
                "the drives", partial(block_drives, engine, block, index), default=([], []))
            ta.motions.extend(moving)
            ta.diagnostics.extend(drive_diags)
    if report and ta.speeds:
        ta.instant_centers, ta.pitch_points, notes = budget.run(
            "the instant centres", lambda: _instant_centres(engine, train.analyses, ta),
            default=([], [], []))
        ta.notes.extend(notes)
    if budget.fell_back:
        ta.notes.append(f"the symbolic analysis ran out of its {budget.seconds:g} s of CPU: "
                        + ", ".join(dict.fromkeys(budget.fell_back))
                        + " are numeric, with every parameter's value substituted")
    if own:
        ta.diagnostics.extend(budget.diagnostics(train.name, train.span))
    ta.diagnostics[:] = _once(ta.diagnostics)
    return ta


def _once(diagnostics: list[dg.Diagnostic]) -> list[dg.Diagnostic]:
    """Each finding once: a state that locks the train is found by every block that asks
    in it, and is one error."""
    out: list[dg.Diagnostic] = []
    for d in diagnostics:
        if d not in out:
            out.append(d)
    return out


def _equations(train: Train) -> tuple[MechanismGraph, Closure, Closure]:
    """The expanded graph and its mesh equations, symbolic and with the parameters' values."""
    graph = build_graph(train)
    bound = train.bindings()
    symbolic = Closure(graph)
    return graph, symbolic, Closure(graph, bound) if bound else symbolic


def _speeds(engine: Engine) -> tuple[tuple[str, ...], dict[str, sympy.Expr]]:
    """The free speeds chosen along the graph, and every body's speed in them."""
    base = engine.symbolic.eliminate()
    if not engine.numeric:
        return tuple(base.free_body[s] for s in base.free), {b: base.speed(b) for b in engine.graph.bodies}
    speeds = {b: sympy.Add(*[finish(c) * w for w, c in base.form(b).items()]) for b in engine.graph.bodies}
    return tuple(base.free_body[s] for s in base.free), speeds


def _instant_centres(engine: Engine, blocks: tuple[Analysis, ...],
                     ta: TrainAnalysis) -> tuple[list, list, list[str]]:
    """Instant centres and pitch-point velocities, for trains small enough to list them.

    The centres depend on which members are held, not on the drives (the speeds cancel
    from every position), so they are listed once: for the first block whose inputs the
    train can be solved in (docs/language.md, Analyze); a note says so when other blocks
    hold other members."""
    ic_speeds, index = _ic_speeds(engine, blocks, ta)
    free = set().union(*(as_expr(w).free_symbols for w in ic_speeds.values()))
    if len([s for s in free if s.name.startswith("w_")]) <= 2 and len(ta.graph.bodies) <= 16:
        centres, pitch_points = instant_centers(ta.graph, ic_speeds)
        notes = []
        if index is not None and centres:
            held = set(blocks[index - 1].held)
            others = [str(i) for i, b in enumerate(blocks, 1) if set(b.held) != held]
            if others:
                notes.append(f"the instant centres are those of `analyze` block {index} (held: "
                             + (", ".join(f"`{h}`" for h in sorted(held)) or "only the ground")
                             + f"); block(s) {', '.join(others)} hold other members, and their "
                             "centres are not listed")
        return centres, pitch_points, notes
    return [], [], ["instant centres are listed for trains of up to 16 bodies and 2 free speeds"]


def _ic_speeds(engine: Engine, blocks: tuple[Analysis, ...],
               ta: TrainAnalysis) -> tuple[dict[str, sympy.Expr], int | None]:
    """Speeds for the instant centres: in the first block whose held members and inputs
    the train can be solved in (and its 1-based index), else the train's free speeds."""
    for index, block in enumerate(blocks, 1):
        if block.inputs:
            try:
                return engine.solve(held=block.held, inputs=block.inputs), index
            except KinematicsError:
                continue
    return ta.speeds, None
