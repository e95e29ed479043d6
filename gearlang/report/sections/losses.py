"""The report's efficiency section: each block's settings with the torques with losses
(Table 1.3's torques, each member held in turn for a 2-dof block), and each setting's
mesh losses in the carrier frame (seed §1.8, §1.17; analysis/losses)."""

from __future__ import annotations

from typing import Any

import sympy

from gearlang.analysis.result import TrainAnalysis
from gearlang.report.sections.train import asked, code
from gearlang.report.derivation import Cell, Section
from gearlang.report.printing import numeric, plain_text
from gearlang.exact import as_expr


def value(x: Any) -> Cell:
    """An exact rational stays exact; anything else (pi from rpm, a friction's eta) its float."""
    if x is None:
        return "-"
    x = as_expr(x)
    if x.is_Rational:
        return x
    number = numeric(x)
    return number if number is not None else x


def _setting(result: Any) -> str:
    held = ", ".join(code(h) for h in result.held)
    return f"{code(result.input)} -> {code(result.output)}" + (f", {held} held" if held else "") \
        + (f", state {code(result.state)}" if result.state else "")


def efficiency_section(ta: TrainAnalysis) -> Section:
    """Efficiency, output torque and heat of every setting, then each one's mesh losses."""
    section = Section("Efficiency", key="efficiency")
    shown = [r for r in ta.efficiency if asked(ta, "efficiency", (r.block,))]
    if not shown:
        return section
    section.prose("Mesh losses by power flow in each mesh's carrier frame (seed §1.8, §1.17): "
                  "the gear whose rolling power (torque times speed relative to the carrier) "
                  "goes into a mesh drives it, the driven gear gets eta times the ideal tooth "
                  "load, and the difference is heat. eta = P_out/P_in; the ideal output torque "
                  "is -T_in/g (Eq. 1.30). Without a `drive` of both speed and torque the "
                  "input turns at 1 rad/s under 1 N*m, so torques are per N*m of input "
                  "torque and powers per unit input power.")
    for block in dict.fromkeys(r.block for r in shown):
        results = [r for r in shown if r.block == block]
        rows = [(_setting(r), value(r.g), value(r.ideal_output_torque),
                 "self-locking" if r.self_locking else value(r.output_torque),
                 "self-locking" if r.self_locking else value(r.efficiency), value(r.heat))
                for r in results]
        unit = _unit(results, "W", "per unit")
        torque = _unit(results, "N*m", "per N*m in")
        caption = (f"Torques with losses, each member held in turn (cf. Table 1.3), block {block}"
                   if any(r.mode for r in results) else f"Efficiency of block {block}")
        section.table(("setting", "g", f"T_out ideal ({torque})", f"T_out with losses ({torque})",
                       "eta", f"heat ({unit})"), rows, caption)
        for r in results:
            power = "per unit input power" if r.per_unit else f"P_in = {_float(r.input_power)} W"
            mesh_rows = [(code(m.mesh), code(m.carrier), value(m.efficiency), m.source,
                          code(m.driver) if m.driver else "idle", value(m.rolling_power),
                          value(m.loss)) for m in r.meshes]
            watts = "per unit" if r.per_unit else "W"
            if mesh_rows:
                section.table(("mesh", "carrier", "eta", "from", "drives (carrier frame)",
                               f"rolling power ({watts})", f"loss ({watts})"), mesh_rows,
                              f"Mesh losses, {_setting(r).replace('`', '')} ({power})")
            for text in r.notes:
                section.prose(text)
    return section


def _unit(results: list, unit: str, per_unit: str) -> str:
    """A column's unit: `unit` with a full drive, `per_unit` without one, both when mixed."""
    if all(r.per_unit for r in results):
        return per_unit
    return unit if not any(r.per_unit for r in results) else f"{unit}; {per_unit} without a drive"


def _float(x: Any) -> str:
    number = numeric(x)
    return plain_text(x) if number is None else f"{number:.6g}"
