"""Each `analyze` block as its own question: its ratios, its states' verdicts, its torques
and its drives, all with the block's own input, output and held members.

A state's verdict comes from the block's output (Eq. 1.1 with the state's elements
engaged): the state locks when the input cannot turn, it leaves freedom when the output's
speed does not follow from the input alone, and otherwise it has a ratio, however many
other members stay free. States no block asks about are judged on the train's default
`input`/`output` shafts when it has them, else on their mobility alone.
"""

from __future__ import annotations

import dataclasses
from collections import Counter

from gearlang import diagnostics as dg
from gearlang.analysis.kinematics.states import Engine
from gearlang.analysis.kinematics.statics import motions, state_torques, torque_relations
from gearlang.analysis.result import (BodyMotion, KinematicsError, Ratio, StateResult,
                                      TorqueRelation)
from gearlang.model import Analysis, State, Train


def _asked(ratio: Ratio, block: Analysis, index: int) -> Ratio:
    """The ratio with the names the block wrote and the block's index."""
    written = (block.written(ratio.input), block.written(ratio.output),
               tuple(block.written(h) for h in ratio.held))
    return dataclasses.replace(ratio, written=written, block=index, span=block.span)


def block_ratios(engine: Engine, block: Analysis, index: int, mobility: int
                 ) -> tuple[list[Ratio], list[StateResult], list[dg.Diagnostic]]:
    """The block's ratios (one per output, per state when it asks about states), the
    verdict of each state it asks about, and their diagnostics."""
    train = engine.train
    ratios: list[Ratio] = []
    verdicts: list[StateResult] = []
    diagnostics: list[dg.Diagnostic] = []
    if len(block.inputs) > 1 and block.outputs and train.states_of(block):
        for name in train.states_of(block):
            state = next((st for st in train.states if st.name == name), None)
            verdict, diags = _inputs_verdict(engine, state, block, index) if state else (None, [])
            verdicts.extend([verdict] if verdict else [])
            diagnostics.extend(diags)
        return ratios, verdicts, diagnostics
    if len(block.inputs) != 1:
        if len(block.inputs) > 1 and block.outputs and mobility < len(block.inputs) \
                and not block.held:
            diagnostics.append(dg.error(
                "over-constrained",
                f"{len(block.inputs)} inputs given but train `{train.name}` has mobility "
                f"{mobility}", block.span, help="drive fewer members: one input per freedom"))
        return ratios, verdicts, diagnostics
    states = train.states_of(block)
    for name in states:
        state = next((st for st in train.states if st.name == name), None)
        if state is None:
            continue  # an unknown state: the front end reports it
        verdict, found, diags = state_verdict(engine, state, block.inputs[0], block.outputs,
                                              block.held, index)
        if verdict is not None:
            verdicts.append(verdict)
        ratios.extend(_asked(r, block, index) for r in found)
        diagnostics.extend(diags)
    if states:
        return ratios, verdicts, diagnostics
    for output in block.outputs:
        try:
            ratios.append(_asked(engine.ratio(block.inputs[0], output, held=block.held),
                                 block, index))
        except KinematicsError as exc:
            diagnostics.append(dg.error(exc.code or "under-constrained", str(exc), block.span,
                                        help="hold another member (`held ...`) or give "
                                             "one input per freedom"))
    return ratios, verdicts, diagnostics


def _mobility(engine: Engine, state: State, held: tuple[str, ...]) -> int | None:
    """The freedoms a state leaves the main members (None for an unknown shift element)."""
    try:
        sol = engine.exact_closure.eliminate(held=held, engaged=state.engaged)
    except KinematicsError:
        return None  # an unknown shift element: the front end reports it
    main = set(engine.graph.ground_jointed())
    return sum(1 for s in sol.free if any(s in sol.forms[b] for b in main))


def _engages(engine: Engine, state: State) -> dict:
    """The label and element labels of a state's diagnostics."""
    elements = engine.train.shift_elements
    return {"label": f"engages {', '.join(f'`{e}`' for e in state.engaged) or 'nothing'}",
            "labels": [dg.Label(elements[e].span, f"`{e}` engaged")
                       for e in state.engaged if e in elements]}


def _inputs_verdict(engine: Engine, state: State, block: Analysis, index: int
                    ) -> tuple[StateResult | None, list[dg.Diagnostic]]:
    """A state asked about by a block of k inputs: it must leave k freedoms (the output then
    follows the inputs together, as in a power-split box); fewer cannot take every input
    (`over-constrained`), more leave the output free (`state-leaves-freedom`)."""
    mobility = _mobility(engine, state, block.held)
    if mobility is None:
        return None, []
    k, output = len(block.inputs), block.outputs[0]
    verdict = "inputs" if mobility == k else "locks" if mobility < k else "free"
    result = StateResult(state.name, state.engaged, mobility, None, state.span, None, output,
                         block.held, index, verdict, tuple(block.inputs))
    where, given = _engages(engine, state), ", ".join(f"`{i}`" for i in block.inputs)
    freedoms = f"{mobility} freedom{'s' if mobility != 1 else ''}"
    if verdict == "locks":
        return result, [dg.error(
            "over-constrained", f"state `{state.name}` leaves {freedoms}, but the block drives "
            f"{k} inputs ({given})", state.span,
            help=f"drive {mobility or 'no'} input{'s' if mobility != 1 else ''} in this state, or engage fewer elements",
            **where)]
    if verdict == "free":
        return result, [dg.warning(
            "state-leaves-freedom", f"state `{state.name}` leaves {freedoms}: the {k} inputs "
            f"({given}) do not fix `{output}`", state.span,
            help="engage another clutch or brake, or drive another input", label=where["label"])]
    return result, []


def state_verdict(engine: Engine, state: State, input: str | None, outputs: tuple[str, ...],
                  held: tuple[str, ...] = (), index: int | None = None
                  ) -> tuple[StateResult | None, list[Ratio], list[dg.Diagnostic]]:
    """A state's mobility and, when an input and outputs are known, whether each output's
    speed follows from the input in that state (its ratio), else why not."""
    mobility = _mobility(engine, state, held)
    if mobility is None:
        return None, [], []
    where = _engages(engine, state)
    locks_help = "engage fewer elements: a state must leave the train exactly one freedom"
    free_help = "engage another clutch or brake so that one input drives the output"
    if mobility == 0:
        loose = _mobility(engine, state, ()) if held else 0
        if loose:   # the block's held members take the last freedom, not the state
            names = ", ".join(held)
            locks_help = (f"hold fewer members in this block (`held {names}`), or ask about "
                          f"state `{state.name}` in a block that holds nothing")
            where = dict(where, notes=(f"without the block's held {names}, state `{state.name}` leaves "
                                       f"{loose} freedom{'s' if loose != 1 else ''}",))
        return (StateResult(state.name, state.engaged, 0, None, state.span, input,
                            outputs[0] if outputs else None, held, index, "locks"), [],
                [dg.error("state-locks-train",
                          f"state `{state.name}` locks the train"
                          + (f" with `{', '.join(held)}` held" if loose else "") + ": nothing can turn",
                          state.span, help=locks_help, **where)])
    if not state.engaged and mobility > 1:  # a neutral (`neutral :`): the output is free by design
        return (StateResult(state.name, state.engaged, mobility, None, state.span, input,
                            outputs[0] if outputs else None, held, index), [], [])
    if input is None or not outputs:
        judged: list[dg.Diagnostic] = []
        if mobility > 1:
            judged.append(dg.warning(
                "state-leaves-freedom",
                f"state `{state.name}` leaves {mobility} freedoms: one input does not fix the train",
                state.span, help=free_help, label=where["label"]))
        return StateResult(state.name, state.engaged, mobility, None, state.span), [], judged
    ratios: list[Ratio] = []
    diags: list[dg.Diagnostic] = []
    verdict = "ratio"
    for output in outputs:
        try:
            ratios.append(engine.ratio(input, output, held=held, state=state.name,
                                       span=state.span))
        except KinematicsError as exc:
            if exc.code == "over-constrained":
                diags.append(dg.error(
                    "state-locks-train", f"state `{state.name}` locks `{input}`: {exc}",
                    state.span, help=f"the train keeps one freedom here, but not `{input}`'s: release "
                                     f"what holds `{input}` (a brake on it, or a clutch to a held member)",
                    **where))
                verdict = "locks"
                break
            diags.append(dg.warning(
                "state-leaves-freedom",
                f"state `{state.name}` leaves {mobility} freedom{'s' if mobility != 1 else ''}: "
                f"`{output}` does not follow `{input}`", state.span,
                help=free_help, label=where["label"]))
            if output == outputs[0]:
                verdict = "free"
    first = next((r for r in ratios if r.output == outputs[0]), None)
    return (StateResult(state.name, state.engaged, mobility, first, state.span, input,
                        outputs[0], held, index, verdict), ratios, diags)


def default_verdicts(engine: Engine, asked: set[str]
                     ) -> tuple[list[StateResult], list[dg.Diagnostic]]:
    """States no block asks about, on the train's `input`/`output` shafts when it has them."""
    train = engine.train
    names = set(train.bodies)
    input = "input" if "input" in names else None
    outputs = ("output",) if "output" in names and input else ()
    results: list[StateResult] = []
    diagnostics: list[dg.Diagnostic] = []
    for state in train.states:
        if state.name in asked:
            continue
        verdict, _, diags = state_verdict(engine, state, input, outputs)
        if verdict is not None:
            results.append(verdict)
        diagnostics.extend(diags)
    return results, diagnostics


def train_torques(engine: Engine, mobility: int, verdicts: list[StateResult]
                  ) -> list[TorqueRelation]:
    """Torque relations by virtual work (Eq. 1.24-1.26): one per block that asks with nothing
    engaged, one per state with a ratio; the main members' when no block asks. Identical
    relations asked by several blocks are listed once, naming every block."""
    train = engine.train
    found: list[tuple[TorqueRelation, int | None]] = []
    for index, block in enumerate(train.analyses, 1):
        if train.states_of(block):
            continue
        found.extend((tr, index) for tr in torque_relations(engine.symbolic, block, mobility))
    if not train.analyses and not train.states:
        found.extend((tr, None) for tr in torque_relations(engine.symbolic, None, mobility))
    for verdict in verdicts:
        ratio = verdict.ratio
        if ratio is None or verdict.input is None or verdict.output is None:
            continue
        tr = state_torques(engine.symbolic, verdict.name, verdict.engaged, verdict.input,
                           verdict.output, verdict.held)
        if tr is not None:
            found.append((tr, verdict.block))
    merged: dict[tuple, TorqueRelation] = {}
    asked = Counter((tr.state, tr.reference) for tr, _ in found)
    for tr, asker in found:   # printed only where two could be the same (printing is slow)
        key = (tr.state, tr.reference) + ((frozenset((k, str(v)) for k, v in tr.torques.items()),)
                                          if asked[tr.state, tr.reference] > 1 else ())
        blocks: tuple[int, ...] = () if asker is None else (asker,)
        old = merged.get(key)
        if old is None:
            merged[key] = dataclasses.replace(tr, blocks=blocks)
        elif asker is not None and asker not in old.blocks:
            merged[key] = dataclasses.replace(old, blocks=old.blocks + blocks)
    return list(merged.values())


def block_drives(engine: Engine, block: Analysis, index: int
                 ) -> tuple[list[BodyMotion], list[dg.Diagnostic]]:
    """The block's `drive` lines carried to every body, in each state it asks about."""
    out: list[BodyMotion] = []
    diagnostics: list[dg.Diagnostic] = []
    train: Train = engine.train
    known = {st.name for st in train.states}
    cases: list[str | None] = [n for n in train.states_of(block) if n in known]
    for name in cases or [None]:
        engaged = engine.state_engaged(name)
        moving, diags = motions(engine.symbolic, engine.exact_closure, block, engaged)
        out.extend(dataclasses.replace(m, block=index, state=name) for m in moving)
        if name is not None and not engaged and not moving:
            continue   # a neutral (`neutral :`) leaves the output free by design: no drive there
        diagnostics.extend(dataclasses.replace(d, message=f"in state `{name}`, {d.message}") if name else d
                           for d in diags)
    return out, diagnostics
