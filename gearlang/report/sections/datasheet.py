"""The gear data sheets: what a drawing's data table quotes for each gear (z, m_n or, in
inches, the normal diametral pitch P_n, a_n, b and hand, x, the circles, tooth thickness, span W_k over k teeth, dimension over balls
M_d), in the spec's units; the `datasheet` report format, and the JSON `datasheet` list.

The figures come from `gearlang.analysis.geometry.inspection` (ISO 21771 / DIN 3960)."""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING, Any, overload

import mpmath
import sympy

from gearlang.analysis.geometry.inspection import DataSheet, train_datasheets
from gearlang.analysis.result import AnalysisResult, TrainAnalysis
from gearlang.exact import WORKING_BITS, walked
from gearlang.report.derivation import Derivation, Section
from gearlang.report.names import Name

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr

_LENGTH = {"mm": sympy.Integer(1000), "in": sympy.Rational(5000, 127)}
_DEGREE = 180 / sympy.pi
_DIGITS = {"mm": 4, "in": 5, "1/in": 4}


def sheets(ta: TrainAnalysis) -> list[DataSheet]:
    """The data sheets of a train's gears (bound params substituted)."""
    return train_datasheets(ta.train, ta.pairs, ta.exact)


@lru_cache(maxsize=4096)
def _float(value: Any, scale: Any = sympy.S.One) -> float:
    """float(sympy.N(value * scale, 30)), from both walked in mpmath at 60 digits
    (exact.walked; sympy.N where the walk declines), not from a product built in sympy;
    kept, as the gears of a train share their module, angles and lead."""
    found, factor = walked(value), _factor(scale)
    if found is None or factor is None:
        return float(sympy.N(value * scale, 30))
    with mpmath.workprec(WORKING_BITS):
        return float(found * factor)


@lru_cache(maxsize=8)
def _factor(scale: Any) -> Any:
    return walked(scale)


@overload
def _length(value: None, unit: str) -> None: ...
@overload
def _length(value: Expr, unit: str) -> float: ...

def _length(value: Expr | None, unit: str) -> float | None:
    return None if value is None else _float(value, _LENGTH[unit])


def _deg(value: Any) -> float:
    return _float(value, _DEGREE)


def rows(sheet: DataSheet) -> list[tuple[str, str, Any, str]]:
    """(quantity, symbol, value, unit) in a drawing's order; floats for display."""
    u = sheet.unit
    out: list[tuple[str, str, Any, str]] = [
        ("number of teeth", "z", sheet.teeth, ""),
        # an inch drawing quotes the normal diametral pitch P_n = 1/m_n (per inch), not a module
        ("normal diametral pitch", "P_n", 1 / _length(sheet.module_n, u), "1/in") if u == "in" else
        ("normal module", "m_n", _length(sheet.module_n, u), u),
        ("normal pressure angle", "alpha_n", _deg(sheet.alpha_n), "deg"),
        ("helix angle", "beta", _deg(sheet.beta), "deg"),
        ("hand of helix", "", sheet.hand or "spur", ""),
        ("profile shift coefficient", "x", _float(sheet.x), ""),
        ("reference diameter", "d", _length(sheet.reference_diameter, u), u),
        ("tip diameter", "d_a", _length(sheet.tip_diameter, u), u),
        ("root diameter", "d_f", _length(sheet.root_diameter, u), u),
        ("base diameter", "d_b", _length(sheet.base_diameter, u), u),
    ]
    if sheet.beta != 0:
        out.append(("base helix angle", "beta_b", _deg(sheet.base_helix), "deg"))
        out.append(("lead", "p_z", _length(sheet.lead, u), u))
    out += [("normal tooth thickness (reference circle)", "s_n", _length(sheet.thickness_normal, u), u),
            ("transverse tooth thickness (reference circle)", "s_t", _length(sheet.thickness_transverse, u), u)]
    if sheet.span_teeth is not None:
        out += [("span: teeth measured over", "k", sheet.span_teeth, ""),
                ("span measurement (normal section)", "W_k", _length(sheet.span, u), u)]
    if sheet.ball is not None:
        out += [("ball (pin) diameter", "D_M", _length(sheet.ball, u), u),
                ("dimension between balls" if sheet.internal else "dimension over balls", "M_d",
                 _length(sheet.over_balls, u), u)]
    return out


def _cell(value: Any, unit: str) -> Any:
    if isinstance(value, float):
        digits = 4 if unit == "deg" else _DIGITS.get(unit, 6)
        return f"{value:.{digits}f}"
    return value


def datasheet_section(ta: TrainAnalysis) -> Section:
    """One table per gear with a module: the data a drawing quotes."""
    section = Section("Gear data sheets", key="datasheet")
    found = sheets(ta)
    if not found:
        return section
    section.prose("Nominal values at zero backlash (no tooth thickness allowance), ISO 21771 / "
                  "DIN 3960: W_k = m_n cos a_n ((k - 1/2) pi + z inv a_t) + 2 x m_n sin a_n with k "
                  "from the standard rule; M_d over two balls of the diameter D_M that touches the "
                  "flanks at d + 2 x m_n, inv a_M solved numerically (mpmath, 40 digits).")
    for sheet in found:
        body = [(q, Name(s) if s else "", _cell(v, unit), unit) for q, s, v, unit in rows(sheet)]
        section.table(("quantity", "symbol", "value", "unit"), body,
                      caption=f"`{sheet.gear}`" + (" (internal)" if sheet.internal else ""))
    left = [name for name in ta.train.gears if name not in {s.gear for s in found}]
    if left:
        section.prose(f"No sheet for {', '.join(f'`{n}`' for n in left)}: {WHICH}.")
    return section


WHICH = ("sheets are made for cylindrical involute gears with a module and numeric teeth, not "
         "for racks, bevel or noncircular gears, worms or worm wheels, nor while a tooth count "
         "or the module is a free param")
"""Which gears get a data sheet (inspection.train_datasheets), as the reports say it."""


def datasheet_json(ta: TrainAnalysis) -> list[dict[str, Any]]:
    """The JSON `datasheet` list: one object per gear, lengths in mm, angles in degrees."""
    out = []
    for sheet in sheets(ta):
        mm = lambda v: _length(v, "mm")  # noqa: E731
        out.append({
            "gear": sheet.gear, "internal": sheet.internal, "teeth": sheet.teeth,
            "module_n": mm(sheet.module_n), "pressure_angle_n": _deg(sheet.alpha_n),
            "helix_angle": _deg(sheet.beta), "hand": sheet.hand,
            "profile_shift": _float(sheet.x),
            "reference_diameter": mm(sheet.reference_diameter), "tip_diameter": mm(sheet.tip_diameter),
            "root_diameter": mm(sheet.root_diameter), "base_diameter": mm(sheet.base_diameter),
            "base_helix_angle": _deg(sheet.base_helix), "lead": mm(sheet.lead),
            "thickness_normal": mm(sheet.thickness_normal),
            "thickness_transverse": mm(sheet.thickness_transverse),
            "span_teeth": sheet.span_teeth, "span": mm(sheet.span),
            "ball_diameter": mm(sheet.ball), "over_balls": mm(sheet.over_balls),
            "unit": sheet.unit,
        })
    return out


def datasheet_document(result: AnalysisResult, file: str, train: str | None = None) -> Derivation:
    """`gearlang analyze --format datasheet`: only the data sheets, of every train (or one)."""
    document = Derivation(f"Gear data sheets of {file}")
    for ta in result.trains:
        if train is not None and ta.name != train:
            continue
        section = datasheet_section(ta)
        if not section:
            section.prose(f"train `{ta.name}` has no gear a data sheet is made for: {WHICH}.")
        section.title = f"`{ta.name}`: gear data sheets"
        section.key = f"{ta.name}-datasheet"
        document.add(section)
    if not document.sections:
        document.add(Section("Trains", key="trains").prose(
            f"`{file}` declares no `train`; there is no gear to give a data sheet for."))
    return document
