"""Report sections for the other rooms' findings: constraints (Eq. 1.27-1.28),
requirements, circulating power (Eq. 1.29-1.32), pair geometry and noncircular pairs.

These rooms' result types are read by attribute (`getattr`) and `rows()`, so a field
they add later shows up without a change here; a missing field is shown as "-".
"""

from __future__ import annotations

from enum import Enum
from typing import Any, Iterable

import sympy

from gearlang.analysis.result import TrainAnalysis
from gearlang.report.sections.train import code, eq
from gearlang.report.derivation import Cell, Section
from gearlang.report.names import Name
from gearlang.report.printing import as_expr, numeric, plain_text, report_path


def field(item: Any, *names: str, default: Any = None) -> Any:
    """The first of `names` that `item` has (attribute or mapping key)."""
    for name in names:
        if isinstance(item, dict) and name in item:
            return item[name]
        if hasattr(item, name):
            return getattr(item, name)
    return default


def as_cell(value: Any) -> Cell:
    """Anything a room returns, as a table cell."""
    if isinstance(value, Enum):
        return str(value.value)
    if value is None or isinstance(value, (str, int, float, bool, sympy.Basic)):
        return value
    if isinstance(value, (tuple, list)):
        return ", ".join(str(as_cell(v)) for v in value)
    return str(value)


def pair_name(item: Any) -> str:
    a, b = field(item, "a", "gear_a"), field(item, "b", "gear_b")
    if a is not None and b is not None:
        return f"{code(a)} -- {code(b)}"
    mesh = field(item, "mesh", "name")
    return code(mesh) if mesh else "pair"


def rows_of(item: Any) -> list[tuple[Cell, ...]]:
    """The (symbol, description, exact, float, unit) rows a geometry result offers."""
    rows: list[tuple[Cell, ...]] = []
    for row in item.rows():
        cells = list(row)[:5] + [None] * (5 - len(list(row)[:5]))
        symbol, description, exact, approx, unit = cells
        if approx is None and isinstance(exact, sympy.Basic):
            approx = numeric(exact)
        rows.append((Name(symbol) if isinstance(symbol, str) and symbol else as_cell(symbol),
                     as_cell(description), as_cell(exact),
                     float(approx) if isinstance(approx, (int, float)) and not
                     isinstance(approx, bool) else as_cell(approx), as_cell(unit) or ""))
    return rows


def _status(ok: Any) -> str:
    return {True: "ok", False: "VIOLATED", None: "undecided"}.get(ok, str(ok))


def constraints_section(ta: TrainAnalysis) -> Section:
    """Coaxiality, planet spacing (Eq. 1.27-1.28), assembly and clearance checks."""
    section = Section("Constraints", key="constraints")
    if not ta.constraints:
        return section
    section.prose("Assembly conditions in the generic tooth counts `N_<gear>`, then with the "
                  "spec's values; `undecided` while a free param leaves it open.")
    rows = []
    for c in ta.constraints:
        rows.append((code(field(c, "code", "name", default="?")),
                     as_cell(field(c, "relation", "expr")),
                     as_cell(field(c, "exact", default=None)),
                     _status(field(c, "satisfied", "ok")),
                     as_cell(field(c, "equation", default="")) or "",
                     as_cell(field(c, "detail", "message", default="")) or ""))
    section.table(("check", "condition", "with the values", "status", "equation", "detail"),
                  rows)
    return section


def _shown(requirement: Any, value: Any) -> Any:
    """A measured or required value in mm or rpm with its unit, where the measure has one."""
    shown = getattr(requirement, "shown", None)
    return shown(value) if callable(shown) else value


def requirements_section(ta: TrainAnalysis) -> Section:
    """Each `require`: the measured value against the bound."""
    section = Section("Requirements", key="requirements")
    if not ta.requirements:
        return section
    rows = []
    for r in ta.requirements:
        rows.append((as_cell(field(r, "text", "description", "name", default="require")),
                     as_cell(_shown(r, field(r, "value", "measured", "actual"))),
                     as_cell(_shown(r, field(r, "target", "expected", "bound"))),
                     _status(field(r, "satisfied", "ok", "passed")),
                     as_cell(field(r, "detail", default="")) or ""))
    section.table(("requirement", "measured", "required", "status", "detail"), rows)
    return section


def _power_value(value: Any) -> Cell:
    """An exact power/torque: rational stays exact, anything else its float."""
    if value is None:
        return None
    value = as_expr(value)
    if value.is_Rational:
        return value
    number = numeric(value)
    return number if number is not None else value


def power_section(ta: TrainAnalysis) -> Section:
    """Mesh loads, rolling and absolute power, circulating power ratio (Eq. 1.29-1.32)."""
    section = Section("Circulating power", key="circulating-power")
    blocks = {field(flow, "block", default=0) for flow in ta.circulating_power}
    for flow in ta.circulating_power:
        meshes = field(flow, "meshes")
        if meshes is None:
            if hasattr(flow, "rows"):
                section.table(("item",) * 1, [(str(r),) for r in flow.rows()])
            continue
        held = field(flow, "held", default=()) or ()
        state, block = field(flow, "state", default=None), field(flow, "block", default=0)
        section.prose((f"Block {block}: " if len(blocks) > 1 and block else "")
                      + f"{code(flow.input)} -> {code(flow.output)}"
                      + (f", {', '.join(code(h) for h in held)} held" if held else "")
                      + (f", state {code(state)}" if state is not None else "")
                      + f": g = {plain_text(flow.g)}, input power "
                      f"{_fmt_power(flow.input_power)} W. Each mesh's tooth load from virtual "
                      "work; rolling power is measured in the carrier's frame (it sets the "
                      "mesh loss), absolute power in the ground frame.")
        rows = [(code(m.mesh), code(m.carrier), _power_value(m.torque_a),
                 _power_value(m.rolling_power), _power_value(m.absolute_power))
                for m in meshes]
        section.table(("mesh", "carrier", "torque on gear a (N*m)", "rolling power (W)",
                       "absolute power (W)"), rows)
        section.relation(eq(sympy.Symbol("P_max/P_in"), flow.circulating_ratio), None,
                         "circulating power ratio, max |mesh power| / |input power| in the "
                         "ground frame")
        section.relation(eq(sympy.Symbol("P_roll/P_in"), flow.rolling_ratio), None,
                         "rolling power ratio, max |rolling power| / |input power|")
        pc = field(flow, "fergusson_pc")
        if pc is not None:
            sun, ring1, ring2 = flow.fergusson_teeth
            section.relation(eq(sympy.Symbol("P_c"), pc), "Eq. 1.32",
                             f"the seed's circulating power in its setting (Fig. 1.40: "
                             f"{code(sun)} drives {code(ring2)}, {code(ring1)} held), "
                             f"(N_s + N_p1)/(N_p2 - N_p1) with N_p = (N_r - N_s)/2, = "
                             f"(N_{sun} + N_{ring1})/(N_{ring2} - N_{ring1})")
        for note in field(flow, "notes", default=()) or ():
            section.prose(str(note))
    return section


def _fmt_power(value: Any) -> str:
    number = numeric(value)
    return plain_text(value) if number is None else f"{number:.6g}"


def _transmission(section: Section, item: Any) -> None:
    """g(v) of one noncircular pair, its derivatives in v (the kinematic acceleration, jerk,
    snap and crackle of Table 1.1) and v_o = integral_0^v g dv (seed §1.15). Eq. 1.14-1.16
    are the chain through several stages: the ratios section cites them."""
    g = field(item, "signed_g", "g")
    if not isinstance(g, sympy.Basic) or not g.free_symbols:
        return
    v = sympy.Symbol("v", real=True)   # the pair's input angle (noncircular.transmission.V)
    fn = sympy.Function("g")
    section.relation(eq(fn(v), g), "Eq. 1.1", f"transmission function of {pair_name(item)}, "
                     "signed (negative for an external pair)")
    # the derivatives of the g printed above: the signed ones where g is signed
    for order, d in enumerate(field(item, "signed_derivatives", "derivatives", default=()) or (), 1):
        section.relation(eq(sympy.Function("g" + "'" * order)(v), d), "Table 1.1")
    f = field(item, "f")
    if isinstance(f, sympy.Basic):
        section.relation(eq(sympy.Symbol("v_o"), f), "§1.15",
                         "output angle, the integral of g from the reference position")


def _geometry_sections(items: Iterable[Any], title: str, key: str) -> Section:
    section = Section(title, key=key)
    for item in items:
        if not hasattr(item, "rows"):
            continue
        if key == "noncircular":
            _transmission(section, item)
        kind = as_cell(field(item, "kind", default=None))
        caption = pair_name(item) + (f" ({kind})" if kind else "")
        section.table(("symbol", "quantity", "exact", "float", "unit"), rows_of(item), caption)
        for note in field(item, "notes", default=()) or ():
            section.prose(str(note))
    return section


def pairs_section(ta: TrainAnalysis) -> Section:
    """Pitch radii, centre distance, contact ratios, backlash of every meshing pair."""
    return _geometry_sections(ta.pairs, "Pair geometry", "pairs")


def noncircular_section(ta: TrainAnalysis) -> Section:
    """Transmission functions, Table 1.1's derivatives, the rational-integral condition
    (seed §1.15) and Eq. 1.34's Fourier form."""
    return _geometry_sections(ta.noncircular, "Noncircular pairs", "noncircular")


def notes_section(ta: TrainAnalysis) -> Section:
    """The analysis's remarks and this train's findings (warnings and notes)."""
    section = Section("Notes", key="notes")
    for note in ta.notes:
        if note not in ta.mobility.notes:
            section.prose(note)
    rows = [(d.severity.value, code(d.code), d.message,
             f"{report_path(d.span.file)}:{d.span.line}:{d.span.column}" if d.span else "-")
            for d in ta.diagnostics]
    if rows:
        section.table(("severity", "code", "message", "at"), rows)
    return section
