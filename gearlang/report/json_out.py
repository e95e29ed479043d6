"""The machine-readable report (OUTPUT-CONTRACT.md; documented in docs/json.md).

Built straight from the `AnalysisResult`, not from the derivation text. Symbolic values
are sympy `str()` strings, exact values `str()` of the bound form, floats only here.
Lengths are millimetres and angles degrees, whatever the spec used.
"""

from __future__ import annotations

from contextvars import ContextVar
from typing import Any, Iterable

import sympy

from gearlang._version import __version__
from gearlang.analysis.result import AnalysisResult, Ratio, TrainAnalysis, torque_symbol
from gearlang.diagnostics import Diagnostic
from gearlang.report.printing import as_expr, numeric, one_printer, plain_text, rounded
from gearlang.report.sections.datasheet import datasheet_json
from gearlang.units import to_deg, to_mm, to_rpm

JSON_VERSION = 1
"""Bumped only when a field is renamed or removed (adding fields keeps it)."""

LENGTH_FIELDS = ("center_distance", "pitch_radius", "base_radius", "tip_radius", "root_radius",
                 "backlash", "face_width", "module", "radius", "position")
ANGLE_FIELDS = ("pressure_angle", "helix_angle", "shaft_angle", "operating_pressure_angle")


_PRINTED: ContextVar[dict[int, tuple[Any, str]] | None] = ContextVar("_PRINTED", default=None)
"""While `report_json` runs: the sstr of each expression object printed, by identity (sympy
hands back the same object for a twin set's radii). Kept for that one report only."""


def text(expr: Any) -> str:
    """`sympy.sstr(expr)`, by the report's printer (printing.one_printer)."""
    return plain_text(expr)


def sstr(expr: Any) -> str | None:
    if expr is None:
        return None
    printed = _PRINTED.get()
    if printed is None:
        return plain_text(as_expr(expr))
    hit = printed.get(id(expr))
    if hit is None or hit[0] is not expr:
        hit = printed[id(expr)] = (expr, plain_text(as_expr(expr)))
    return hit[1]


def value(symbolic: Any, exact: Any) -> dict[str, Any]:
    """{"symbolic", "exact", "float"}: exact is a string like "3/10", float null if the
    value still holds free params."""
    return {"symbolic": sstr(symbolic), "exact": sstr(exact),
            "float": None if exact is None else numeric(exact)}


def diagnostic_json(d: Diagnostic) -> dict[str, Any]:
    return d.to_json()


def ratio_json(r: Ratio, ta: TrainAnalysis | None = None) -> dict[str, Any]:
    p = r.product
    product = None if p is None else {
        "stages": [{"driver": st.driver, "driven": st.driven, "g": text(st.g)}
                   for st in p.stages],
        "driver_teeth": [text(t) for t in p.driver_teeth],
        "driven_teeth": [text(t) for t in p.driven_teeth],
        "idlers": list(p.idlers), "sign": int(p.sign)}
    written = None if r.written is None else {
        "input": r.written[0], "output": r.written[1], "held": list(r.written[2])}
    return {"input": r.input, "output": r.output, "held": list(r.held), "state": r.state,
            "engaged": list(r.engaged),
            "g": value(r.g_symbolic, r.g), "i": value(r.i_symbolic, r.i), "product": product,
            "as_written": written, "block": r.block}


def state_json(s: Any) -> dict[str, Any]:
    """A state's verdict for one block's question (its input, output and held members)."""
    return {"name": s.name, "engaged": list(s.engaged), "mobility": s.mobility,
            "block": s.block, "input": s.input, "output": s.output, "held": list(s.held),
            **({"inputs": list(s.inputs)} if s.inputs else {}),
            "g": value(s.ratio.g_symbolic, s.ratio.g) if s.ratio else None,
            "i": value(s.ratio.i_symbolic, s.ratio.i) if s.ratio else None}


def _teeth(ta: TrainAnalysis, gear_name: str) -> Any:
    """A gear's tooth count with the params bound: an int, or a string if still free."""
    gear = ta.train.gears.get(gear_name)
    if gear is None or gear.teeth is None:
        return None
    return _number(ta.exact(gear.teeth))


def _symbolic(ta: TrainAnalysis, gear_name: str) -> str | None:
    gear = ta.train.gears.get(gear_name)
    if gear is None or gear.teeth is None:
        return None
    return text(gear.teeth)


def _number(expr: Any) -> Any:
    """An exact integer as a JSON int, another exact number as a float, a symbol as str."""
    if expr is None:
        return None
    expr = as_expr(expr)
    if expr.is_Integer:
        return int(expr)
    if expr.free_symbols:
        return text(expr)
    return numeric(expr)


def _axis(ta: TrainAnalysis, body: str) -> str | None:
    """The body whose frame the axis is fixed in (`frame`, or a carrier for planets)."""
    for joint in ta.train.joints:
        if joint.body == body:
            return joint.base
    return None


def bodies_json(ta: TrainAnalysis) -> list[dict[str, Any]]:
    out = []
    for body in ta.train.bodies.values():
        teeth = _teeth(ta, body.gears[0]) if len(body.gears) == 1 else None
        out.append({"name": body.name, "kind": body.kind.value, "teeth": teeth,
                    "axis": _axis(ta, body.name), "count": _number(ta.exact(body.count)),
                    "gears": [{"name": g, "teeth": _teeth(ta, g),
                               "teeth_symbolic": _symbolic(ta, g)} for g in body.gears]})
    return out


def torque_relations(ta: TrainAnalysis) -> list[str]:
    """Each torque relation as an expression equal to 0 (Eq. 1.24-1.26)."""
    out: list[str] = []
    for tr in ta.torque_relations:
        if tr.relation is not None:
            out.append(text(tr.relation))
        for member, expr in tr.torques.items():
            if member == tr.reference:
                continue
            out.append(text(torque_symbol(member) - expr))
    return list(dict.fromkeys(out))


def _convert(name: str, val: Any) -> Any:
    """A field of another room's result in JSON units (mm, deg)."""
    if isinstance(val, dict):
        return {k: _convert(name, v) for k, v in val.items()}
    if isinstance(val, (list, tuple)):
        return [_convert(name, v) for v in val]
    if hasattr(val, "value") and not isinstance(val, sympy.Basic):
        return val.value
    if isinstance(val, sympy.Basic):
        if name in LENGTH_FIELDS:
            val = to_mm(val)
        elif name in ANGLE_FIELDS:
            val = to_deg(val)
        number = numeric(val)
        return number if number is not None else text(val)
    if isinstance(val, (str, int, float, bool)) or val is None:
        return val
    return str(val)


def _rows(item: Any) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    if not hasattr(item, "rows"):
        return rows
    for row in item.rows():
        symbol, description, exact, approx, unit = (list(row) + [None] * 5)[:5]
        rows.append({"symbol": str(symbol), "description": str(description),
                     "exact": sstr(exact) if isinstance(exact, sympy.Basic) else exact,
                     "float": float(approx) if isinstance(approx, (int, float)) else
                     (numeric(exact) if isinstance(exact, sympy.Basic) else None),
                     "unit": unit or ""})
    return rows


def _object_json(item: Any, fields: Iterable[str]) -> dict[str, Any]:
    """Another room's result: its `to_json()` if it has one, else the named fields."""
    if hasattr(item, "to_json"):
        data = dict(item.to_json())
    else:
        data = {}
        for name in fields:
            if hasattr(item, name):
                data[name] = _convert(name, getattr(item, name))
    if "rows" not in data and hasattr(item, "rows"):
        data["rows"] = _rows(item)
    return data


def constraint_json(c: Any) -> dict[str, Any]:
    data = _object_json(c, ("code", "relation", "satisfied", "equation", "message", "bodies"))
    if "relation" in data and not isinstance(data["relation"], (str, type(None))):
        data["relation"] = str(data["relation"])
    relation = getattr(c, "relation", None)
    printed = isinstance(data.get("relation"), str) and getattr(c, "length", None) is False
    if "relation" in data and isinstance(relation, sympy.Basic) and not printed:
        data["relation"] = text(relation)   # a length condition's to_json gives it in mm
    return data


PAIR_FIELDS = ("a", "b", "kind", "center_distance", "pitch_radius", "contact_ratio", "module",
               "pressure_angle", "helix_angle", "backlash", "shaft_angle")
NONCIRCULAR_FIELDS = ("a", "b", "g", "integral_over_2pi", "period")


def noncircular_json(item: Any) -> dict[str, Any]:
    data = _object_json(item, NONCIRCULAR_FIELDS)
    if isinstance(getattr(item, "g", None), sympy.Basic):
        data["g"] = text(item.g)
    return data


REQUIREMENT_FIELDS = ("code", "text", "value", "target", "satisfied", "message")
POWER_FIELDS = ("loop", "power", "ratio", "efficiency", "message")


def _si(expr: Any) -> float | None:
    return None if expr is None else numeric(expr)


def drive_json(m: Any, racks: frozenset[str] = frozenset()) -> dict[str, Any]:
    """A body under the drives: speed in rpm and rad/s, torque N*m, power W (floats); a
    rack's speed in m/s and its load in N (`linear`), with no rpm."""
    linear = m.body in racks
    return {"body": m.body, "speed_rpm": None if m.speed is None or linear else numeric(to_rpm(m.speed)),
            "speed": _si(m.speed), "torque": _si(m.torque), "power": _si(m.power), "linear": linear,
            "block": getattr(m, "block", None), "state": getattr(m, "state", None)}


def _racks(train: Any) -> frozenset[str]:
    return frozenset(n for n, b in train.bodies.items() if any(train.gears[g].kind.value == "rack" for g in b.gears))


def instant_center_json(c: Any) -> dict[str, Any]:
    in_metres = c.unit == "m"
    done: dict[int, str] = {}

    def shown(length: Any) -> str:
        """The length as printed; once per object (the position is the point's first)."""
        if id(length) not in done:
            done[id(length)] = _shown(length)
        return done[id(length)]

    def _shown(length: Any) -> str:
        if isinstance(length, sympy.Basic) and length.has(sympy.Float):   # a shifted pair's a_w
            return text(rounded(sympy.expand(length * 1000 if in_metres else length), 15))
        return text(sympy.cancel(to_mm(length)) if in_metres else length)

    pos, point = c.position, getattr(c, "point", None)
    if point is None and pos is not None:   # a result built without the point
        point = (pos, 0)
    return {"bodies": list(c.bodies), "kind": c.kind, "relative_to": c.relative_to,
            "position": None if pos is None else shown(pos),
            "point": None if point is None else [shown(point[0]), shown(point[1])],
            "unit": "mm" if in_metres else "module",
            "source": c.source, "equation": c.equation}


def train_json(ta: TrainAnalysis) -> dict[str, Any]:
    mob = ta.mobility
    return {
        "name": ta.name,
        "mobility": {"grubler": _number(mob.grubler), "effective": mob.effective,
                     "redundant_constraints": mob.redundant_constraints, "idle": mob.idle,
                     "links": _number(mob.links), "pairs": _number(mob.pairs),
                     "freedoms": _number(mob.freedoms)},
        "bodies": bodies_json(ta),
        "speed_relations": [text(r.expr) for r in ta.relations],
        "speed_relation": sstr(ta.speed_relation),
        "torque_relations": torque_relations(ta),
        "ratios": [ratio_json(r) for r in ta.ratios],
        "states": [state_json(s) for s in ta.states],
        "constraints": [constraint_json(c) for c in ta.constraints],
        "instant_centers": [instant_center_json(c) for c in ta.instant_centers],
        "pairs": [_object_json(p, PAIR_FIELDS) for p in ta.pairs],
        "noncircular": [noncircular_json(n) for n in ta.noncircular],
        "speed_table": [{"inputs": list(r.inputs), "output": r.output,
                         "symbolic": text(r.expr), "exact": text(r.exact)}
                        for r in ta.speed_table],
        "drives": [drive_json(m, _racks(ta.train)) for m in ta.motions],
        "requirements": [_object_json(r, REQUIREMENT_FIELDS) for r in ta.requirements],
        "circulating_power": [_object_json(c, POWER_FIELDS) for c in ta.circulating_power],
        "datasheet": datasheet_json(ta),
        "efficiency": [e.to_json() for e in ta.efficiency],
    }


def report_json(result: AnalysisResult | None, file: str,
                diagnostics: Iterable[Diagnostic] = (), train: str | None = None) -> dict[str, Any]:
    """The whole JSON object of `gearlang analyze --format json`."""
    diags = list(result.diagnostics) if result is not None else []
    seen = {id(d) for d in diags}
    diags += [d for d in diagnostics if id(d) not in seen]
    trains = [] if result is None else [t for t in result.trains
                                        if train is None or t.name == train]
    token = _PRINTED.set({})
    try:
        with one_printer():
            return {"gearlang": __version__, "json_version": JSON_VERSION, "file": file,
                    "diagnostics": [diagnostic_json(d) for d in diags],
                    "trains": [train_json(t) for t in trains]}
    finally:
        _PRINTED.reset(token)
