"""What a topology can give: every combination of its shift elements that leaves mobility 1,
with the input -> output ratio g = w_out / w_in (Eq. 1.1) in each (`gearlang states`).

Each combination is one elimination of the analysis' own closure with those clutches and
brakes engaged (gearlang.analysis.kinematics, Eq. 1.20-1.23); the mobility is counted as
the analysis counts a state's, so a declared state and the same combination agree.
"""

from __future__ import annotations

from dataclasses import field
from itertools import combinations
from typing import Any

import sympy

from gearlang._version import __version__
from gearlang.analysis.api import analyze_train
from gearlang.analysis.result import KinematicsError
from gearlang.diagnostics import Diagnostic, error
from gearlang.exact import as_expr
from gearlang.model import Train
from gearlang.records import dataclass

MAX_ELEMENTS = 14
"""2^14 = 16,384 combinations: past that the listing would be read by no one."""


class ShiftError(Exception):
    def __init__(self, diagnostics: list[Diagnostic]):
        super().__init__("; ".join(d.message for d in diagnostics))
        self.diagnostics = diagnostics


@dataclass
class Combination:
    engaged: tuple[str, ...]
    ratio: sympy.Expr | None      # g, exact; None without an input and an output, or when
                                  # the one freedom left is not the input's (`note` says why)
    state: str | None             # the declared state that engages exactly these
    note: str | None = None       # why there is no ratio, when there is an input and output


@dataclass
class ShiftCombinations:
    train: str
    elements: tuple[str, ...]
    input: str | None
    output: str | None
    tried: int = 0
    rows: list[Combination] = field(default_factory=list)


def _input_output(train: Train) -> tuple[str | None, str | None]:
    block = train.analyses[0] if train.analyses else None
    if block and block.inputs and block.outputs:
        return block.inputs[0], block.outputs[0]
    names = set(train.bodies)
    return ("input" if "input" in names else None), ("output" if "output" in names else None)


def shift_combinations(train: Train) -> ShiftCombinations:
    """Every subset of the shift elements, smallest first, that leaves one freedom."""
    elements = tuple(train.shift_elements)
    if not elements:
        moving = [b for b in train.bodies if b != train.ground]
        brake = f"`brake B1 : {moving[0]}`" if moving else "`brake B1 : sun`"
        clutch = f", `clutch C1 : {moving[0]} -- {moving[1]}`" if len(moving) > 1 else ""
        raise ShiftError([error("no-shift-elements", f"train `{train.name}` has no clutch or brake",
                                train.span, help=f"declare shift elements with the train's bodies: {brake}{clutch}")])
    if len(elements) > MAX_ELEMENTS:
        raise ShiftError([error("too-many-shift-elements",
                                f"train `{train.name}` has {len(elements)} shift elements: "
                                f"{2 ** len(elements):,} combinations", train.span,
                                help=f"list the states you mean with `states {{ ... }}`; `gearlang states` "
                                     f"tries every combination of at most {MAX_ELEMENTS} elements")])
    analysis = analyze_train(train)
    engine = analysis.solver
    inp, out = _input_output(train)
    named = {frozenset(s.engaged): s.name for s in train.states}
    found = ShiftCombinations(train.name, elements, inp, out)
    main = set(engine.graph.ground_jointed())
    for size in range(len(elements) + 1):
        for engaged in combinations(elements, size):
            found.tried += 1
            try:
                solution = engine.exact_closure.eliminate(engaged=engaged)
            except KeyboardInterrupt:
                raise
            except KinematicsError:
                continue
            mobility = sum(1 for s in solution.free if any(s in solution.forms[b] for b in main))
            if mobility != 1:
                continue
            ratio, why = None, None
            if inp and out:
                try:
                    ratio = as_expr(engine.ratio(inp, out, engaged=engaged).g)
                except KinematicsError as exc:   # one freedom left, but not the input's
                    why = ("the input is held" if exc.code == "over-constrained"
                           else "the output does not follow the input")
            found.rows.append(Combination(engaged, ratio, named.get(frozenset(engaged)), why))
    return found


def combinations_text(found: ShiftCombinations) -> str:
    lines = [f"train `{found.train}`: {len(found.rows)} of {found.tried} combinations of "
             f"{', '.join(found.elements)} leave mobility 1"
             + (f"; g = w_{found.output} / w_{found.input}" if found.input and found.output else "")]
    rows: list[tuple[str, ...]] = [("engaged", "g", "i", "state", "note")]
    for c in found.rows:
        g = c.ratio
        rows.append((", ".join(c.engaged) or "(none)",
                     "-" if g is None else _shown(g),
                     "-" if g is None or g == 0 else _shown(1 / g), c.state or "", c.note or ""))
    columns = 5 if any(c.note for c in found.rows) else 4
    rows = [row[:columns] for row in rows]
    widths = [max(len(r[i]) for r in rows) for i in range(columns)]
    for row in rows:
        lines.append("  " + "  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip())
    return "\n".join(lines) + "\n"


def _shown(value: sympy.Expr) -> str:
    if value.is_Integer:
        return str(value)
    if value.is_number:
        return f"{sympy.sstr(value)} ({float(value):.4f})"
    return sympy.sstr(value)


def combinations_json(found: list[ShiftCombinations], file: str) -> dict[str, Any]:
    def value(g: sympy.Expr | None) -> Any:
        if g is None:
            return None
        return {"exact": sympy.sstr(g), "float": float(g) if g.is_number else None}
    return {"gearlang": __version__, "json_version": 1, "file": file, "trains": [
        {"train": f.train, "elements": list(f.elements), "input": f.input, "output": f.output,
         "tried": f.tried,
         "combinations": [{"engaged": list(c.engaged), "state": c.state, "g": value(c.ratio),
                           "i": value(None if c.ratio is None or c.ratio == 0 else 1 / c.ratio),
                           "note": c.note}
                          for c in f.rows]} for f in found]}
