"""Hover: what a name is, in the gear engineer's terms.

A gear: its kind, teeth, module, face width and body; a body: its kind and gears; for
either, its speed ratio to the train's input (Eq. 1.1, w_body / w_input) in each state
the train declares, or under each `analyze` block with one input, and its speed in the
train's free speeds (Eq. 1.23c for a two-degree-of-freedom set). A param: its value.
Values are exact, with every bound param substituted (the model's `bindings`).
"""

from __future__ import annotations

from typing import Any

import sympy

from gearlang.analysis.result import AnalysisResult, KinematicsError, TrainAnalysis
from gearlang.exact import as_expr
from gearlang.lsp.index import Definition
from gearlang.model import Model, Train
from gearlang.units import to_mm

_BODY_KINDS = {"gear", "ring", "rack", "carrier", "shaft", "body", "ground"}


def _value(expr: Any, train: Train | None) -> str:
    """An expression as a reader wants it: exact, params substituted, with the symbolic
    form beside it when they differ."""
    if expr is None:
        return "not given"
    exact = as_expr(expr)
    bound = as_expr(exact.subs(train.bindings())) if train is not None else exact
    return f"{bound} (= {exact})" if bound != exact else str(bound)


def _length(expr: Any, train: Train | None) -> str:
    if expr is None:
        return "not given"
    bound = as_expr(expr).subs(train.bindings()) if train is not None else as_expr(expr)
    mm = to_mm(as_expr(bound))
    return f"{mm} mm" + (f" ({sympy.N(mm, 6)} mm)" if not mm.is_Integer and mm.is_number else "")


def _train(model: Model | None, name: str | None) -> Train | None:
    if model is None:
        return None
    for train in model.trains:
        if train.name == name:
            return train
    return None


def _analysed(result: AnalysisResult | None, name: str | None) -> TrainAnalysis | None:
    for ta in result.trains if result is not None else ():
        if ta.name == name:
            return ta
    return None


def describe(definition: Definition, qualified: str, train_name: str | None, model: Model | None,
             result: AnalysisResult | None) -> str:
    """The hover text (Markdown) of the declaration `definition`, called `qualified` in
    the model of the train `train_name` (a component's members: `front.sun`)."""
    train = _train(model, train_name)
    head = f"**{definition.kind}** `{qualified}`"
    lines: list[str] = []
    if definition.kind == "param":
        param = None
        for candidate in ([train] if train else []) + list(model.trains if model else ()):
            param = candidate.params.get(qualified) or candidate.params.get(definition.name)
            if param is not None:
                train = candidate
                break
        if param is not None:
            lines.append(f"value: {_value(param.value, train)}")
            if param.description:
                lines.append(param.description)
        else:
            node: Any = definition.node
            default = getattr(node, "value", None) or getattr(node, "default", None)
            if default is not None:
                lines.append(f"written: `{default.span.text}`")
        description = getattr(definition.node, "description", None)
        if description and not lines[1:]:
            lines.append(description.strip('"'))
    elif definition.kind in _BODY_KINDS and train is not None:
        lines.extend(_body_lines(qualified, train, _analysed(result, train.name)))
    elif definition.kind in ("clutch", "brake") and train is not None:
        element = train.shift_elements.get(qualified)
        if element is not None:
            lines.append(f"{element.kind.value}: `{element.a}` to `{element.b}`")
            engaged = [s.name for s in train.states if qualified in s.engaged]
            lines.append("engaged in: " + (", ".join(engaged) if engaged else "no state"))
    elif definition.kind == "state" and train is not None:
        ta = _analysed(result, train.name)
        for verdict in ta.states if ta else ():
            if verdict.name == qualified and verdict.ratio is not None:
                lines.append(f"ratio {verdict.input} -> {verdict.output}: g = {verdict.ratio.g}"
                             + (f", i = {verdict.ratio.i}" if verdict.ratio.i is not None else ""))
    return "\n\n".join([head, *lines])


def _body_lines(name: str, train: Train, ta: TrainAnalysis | None) -> list[str]:
    lines: list[str] = []
    gear = train.gears.get(name)
    body_name = gear.body if gear is not None else name
    if gear is not None:
        lines.append(f"{gear.kind.value} gear on body `{gear.body}`: teeth {_value(gear.teeth, train)}, "
                     f"module {_length(gear.module, train)}, face width {_length(gear.face_width, train)}")
    body = train.bodies.get(body_name)
    if body is not None and gear is None:
        gears = ", ".join(f"`{g}` ({_value(train.gears[g].teeth, train)} teeth)"
                          for g in body.gears if g in train.gears)
        lines.append(f"{body.kind.value}" + (f" carrying {gears}" if gears else ""))
    if body is not None and as_expr(body.count) != 1:
        lines.append(f"copies: {_value(body.count, train)}")
    if ta is not None and body_name != train.ground:
        lines.extend(speed_lines(body_name, ta))
    return lines


def speed_lines(body: str, ta: TrainAnalysis) -> list[str]:
    """The body's speed ratio to the input in each state (or analyze block with one
    input), and its speed in the free speeds."""
    engine = ta.solver
    lines: list[str] = []
    asked: list[tuple[str | None, str, tuple[str, ...]]] = [
        (s.name, s.input, s.held) for s in ta.states if s.input is not None]
    if not asked:
        asked = [(None, block.inputs[0], block.held) for block in ta.train.analyses
                 if len(block.inputs) == 1]
    for state, input_, held in dict.fromkeys(asked):
        where = f" in `{state}`" if state else (" with " + ", ".join(held) + " held" if held else "")
        if engine is None or body == input_:
            continue
        try:
            ratio = engine.ratio(input_, body, tuple(held), state=state)
        except KinematicsError as exc:
            lines.append(f"w_{body} / w_{input_}{where}: not determined ({exc})")
            continue
        lines.append(f"w_{body} / w_{input_}{where}: {ratio.g}" + (
            f" ≈ {sympy.N(ratio.g, 6)}" if not ratio.g.is_Integer and ratio.g.is_number else ""))
    expanded = ta.graph.expand(body) if ta.graph is not None else [body]
    speed = ta.speeds.get(expanded[0] if expanded else body)
    if speed is not None:
        value = sympy.factor_terms(as_expr(speed).subs(ta.train.bindings()))
        lines.append(f"speed: w_{body} = {value}  (free speeds: "
                     + ", ".join(f"w_{b}" for b in ta.independent) + ")")
    return lines
