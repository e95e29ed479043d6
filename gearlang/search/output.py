"""A search's results as JSON (docs/json.md), CSV, a text table, and `.gear` files with the
searched values filled in (which `gearlang analyze` then reports like any spec)."""

from __future__ import annotations

import csv
import io
import math
from fractions import Fraction
from pathlib import Path
from typing import Any

import sympy

from gearlang._version import __version__
from gearlang.atomic import write_text
from gearlang.model import Train
from gearlang.search.compile import Problem
from gearlang.search.kernels import ranked
from gearlang.search.run import Design, SearchResult

SI_SUFFIX = {"angle": "rad", "speed": "rad/s", "torque": "N*m", "power": "W", "force": "N",
             "time": "s"}


def _number(value: Fraction) -> int | float:
    return int(value) if value.denominator == 1 else float(value)


DISPLAY = {"length": (1000, "mm"), "angle": (180 / math.pi, "deg"), "speed": (30 / math.pi, "rpm")}
"""How reports show a kind: SI value times the factor, with the unit users write."""


def _display(value: Fraction, unit: str) -> tuple[int | float, str]:
    """A searched value in the units reports use (lengths in mm, angles in deg, speeds in rpm)."""
    if unit == "length":
        return _number(value * 1000), "mm"
    if unit in DISPLAY:
        factor, suffix = DISPLAY[unit]
        return float(value) * factor, suffix
    return _number(value), "" if unit == "count" else SI_SUFFIX.get(unit, unit)


def _shown_exact(value: sympy.Expr, unit: str) -> str:
    """An objective's exact value in the units the params beside it are shown in (mm, deg,
    rpm: a CSV row has no unit column), e.g. `25` for 5 pi/36 rad."""
    if unit in ("angle", "speed") and value.is_number:
        return sympy.sstr(value * (180 if unit == "angle" else 30) / sympy.pi)
    return _exact(value, unit)["exact"]


def _exact(value: sympy.Expr, unit: str) -> dict[str, Any]:
    scale = 1000 if unit == "length" else 1
    value = value * scale
    return {"exact": sympy.sstr(value), "float": float(value) if value.is_number and value.is_real else None}


def to_json(result: SearchResult, problem: Problem, file: str, diagnostics: list | None = None,
            written: list[str] | None = None) -> dict[str, Any]:
    """The `gearlang search --format json` object."""
    units = {a.name: a.domain.unit for a in problem.space.axes}
    candidates = []
    for number, design in enumerate(result.designs):
        params = {n: _display(v, units[n])[0] for n, v in design.params.items()}
        objectives = {text: _exact(value, o.unit) for (text, _, value), o in zip(design.objectives, problem.objectives)}
        entry: dict[str, Any] = {"params": params, "objectives": objectives, "ratios": design.ratios,
                                 "front": design.front, "index": design.index,
                                 "warnings": [d.to_json() for d in design.warnings]}
        if written and number < len(written):
            entry["file"] = written[number]
        candidates.append(entry)
    return {
        "gearlang": __version__, "json_version": 1, "file": file, "train": result.train,
        "space": {"size": result.size, "evaluated": result.evaluated, "pruned": result.pruned,
                  "rejected": result.rejected, "solutions": result.found,
                  "failed_analysis": result.failed_analysis, "denied": result.denied},
        "deny": {"asked": list(result.deny.asked) if result.deny else [],
                 "dropped": result.denied, "codes": dict(result.denied_codes)},
        "params": [{"name": a.name, "size": a.size, "unit": _display(Fraction(1), a.domain.unit)[1]}
                   for a in problem.space.axes],
        "objectives": [{"text": o.text, "sense": o.sense,
                        "unit": "mm" if o.unit == "length" else ("" if o.unit == "count" else
                                                                  SI_SUFFIX.get(o.unit, o.unit))}
                       for o in problem.objectives],
        "keep": problem.keep, "interrupted": result.interrupted, "workers": result.workers,
        "seconds": round(result.seconds, 3), "notes": result.notes,
        "candidates": candidates,
        "diagnostics": [d.to_json() for d in diagnostics or []],
    }


def to_csv(result: SearchResult, problem: Problem) -> str:
    """One row per kept design: the params, the objectives, then every ratio's g."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    names = [a.name for a in problem.space.axes]
    units = {a.name: a.domain.unit for a in problem.space.axes}
    ratio_names = []
    for design in result.designs[:1]:
        ratio_names = [_ratio_name(r) for r in design.ratios]
    # an objective that reads as a param's name (`minimize Nr`) gets its sense, so that
    # every column has a name of its own
    objectives = [f"{o.sense} {o.text}" if o.text in names else o.text for o in problem.objectives]
    writer.writerow(["rank", "front"] + names + objectives + ratio_names + ["warnings"])
    for number, design in enumerate(result.designs, 1):
        row: list[Any] = [number, design.front]
        row += [_display(design.params[n], units[n])[0] for n in names]
        row += [_shown_exact(v, o.unit) for (_, _, v), o in zip(design.objectives, problem.objectives)]
        row += [r["g"] for r in design.ratios]
        row.append(" ".join(dict.fromkeys(d.code for d in design.warnings)))   # each code once
        writer.writerow(row)
    return out.getvalue()


def _ratio_name(ratio: dict[str, Any]) -> str:
    extra = f", state = {ratio['state']}" if ratio.get("state") else (
        f", held = [{', '.join(ratio['held'])}]" if ratio.get("held") else "")
    return f"ratio({ratio['input']} -> {ratio['output']}{extra})"


def text_table(result: SearchResult, problem: Problem) -> str:
    """The kept designs, best first, for the terminal."""
    lines = [f"search of train `{result.train}`: {result.size:,} candidates, {result.evaluated:,} "
             f"evaluated, {result.pruned:,} pruned by the kernels, {result.found:,} exact solutions"
             + (" (interrupted)" if result.interrupted else "")]
    if result.failed_analysis:
        one = result.failed_analysis == 1
        lines.append(f"{result.failed_analysis} of the best exact solution{'' if one else 's'} "
                     f"{'was' if one else 'were'} refused by the full analysis (pair geometry, a check "
                     "with no closed form)")
    if result.denied:
        one = result.denied == 1
        assert result.deny is not None   # only --deny drops a design the analysis passed
        lines.append(f"{result.denied} of the best exact solution{'' if one else 's'} "
                     f"{'was' if one else 'were'} dropped for a warning denied by {result.deny.flag()}: "
                     + ", ".join(f"{c} ({n})" for c, n in result.denied_codes.items()))
    if not result.designs:
        lines.append("no design verified before the interrupt" if result.stopped_verifying else
                     "no design is free of the denied warnings" if result.denied else
                     "no design meets every requirement")
        return "\n".join(lines + [f"note: {n}" for n in result.notes]) + "\n"
    names = [a.name for a in problem.space.axes]
    units = {a.name: a.domain.unit for a in problem.space.axes}
    header = ["#"] + names + [o.text for o in problem.objectives] + (["front"] if len(problem.objectives) > 1 else [])
    rows = [header]
    for number, design in enumerate(result.designs, 1):
        row = [str(number)] + [value_text(design.params[n], units[n]) for n in names]
        row += [_objective_text(v, o.unit) for (_, _, v), o in zip(design.objectives, problem.objectives)]
        if len(problem.objectives) > 1:
            row.append(str(design.front))
        rows.append(row)
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    for row in rows:
        lines.append("  ".join(cell.rjust(w) for cell, w in zip(row, widths)).rstrip())
    warned = [(number, _codes(d)) for number, d in enumerate(result.designs, 1) if d.warnings]
    if warned:
        lines.append("warnings of the full analysis (--format json gives each whole; --deny warnings "
                     "or --deny CODE drops such designs):")
        lines += [f"  #{number}: {', '.join(codes)}" for number, codes in warned]
    lines += [f"note: {n}" for n in result.notes]
    lines.append(f"{len(result.designs)} design{'' if len(result.designs) == 1 else 's'} kept, each "
                 f"re-verified by the full analysis"
                 + (f", none with a warning denied by {result.deny.flag()}" if result.deny else "") + " "
                 f"({result.seconds:.2f} s, {result.workers} worker{'s' if result.workers != 1 else ''})")
    return "\n".join(lines) + "\n"


def values_text(design: Design, problem: Problem) -> str:
    """A design's searched values as the table shows them: `Ns = 12, m = 1.5mm`."""
    units = {a.name: a.domain.unit for a in problem.space.axes}
    return ", ".join(f"{n} = {value_text(v, units[n])}" for n, v in design.params.items())


def _codes(design: Design) -> list[str]:
    """A design's warning codes, each once, in the analysis' order; `xN` when given N times."""
    counts: dict[str, int] = {}
    for d in design.warnings:
        counts[d.code] = counts.get(d.code, 0) + 1
    return [c if n == 1 else f"{c} x{n}" for c, n in counts.items()]


def value_text(value: Fraction, unit: str) -> str:
    shown, suffix = _display(value, unit)
    return f"{shown:g}{suffix}" if isinstance(shown, float) else f"{shown}{suffix}"


def _objective_text(value: sympy.Expr, unit: str) -> str:
    if not ranked(value):   # 1/0, the root of a negative: no value, ranked last
        return f"undefined ({sympy.sstr(value)})"
    if unit in ("angle", "speed") and value.is_number:
        factor, suffix = DISPLAY[unit]
        return f"{float(value) * factor:.6g}{suffix}"
    scale = 1000 if unit == "length" else 1
    value = value * scale
    suffix = "mm" if unit == "length" else "" if unit == "count" else SI_SUFFIX.get(unit, "")
    if value.is_Integer:
        return f"{value}{suffix}"
    if value.is_Rational and value.q < 1000:
        return f"{sympy.sstr(value)} (~{float(value):.6g}){suffix}"
    return f"{float(value):.6g}{suffix}" if value.is_number else sympy.sstr(value)


def literal(value: Fraction, unit: str) -> str:
    """gearlang source for a searched value: `24`, `1.25mm`, `(1/3)*1mm`."""
    if unit == "length":
        value = value * 1000
        suffix = "mm"
    else:
        suffix = "" if unit == "count" else SI_SUFFIX.get(unit, "")
    q = value.denominator
    while q % 2 == 0:
        q //= 2
    while q % 5 == 0:
        q //= 5
    if q == 1:
        text = f"{value.numerator / value.denominator:.15g}" if value.denominator != 1 else str(value.numerator)
        if "e" not in text and Fraction(text) == value:
            return f"{text}{suffix}" if not text.startswith("-") else f"({text}{suffix})"
    fraction = f"({value.numerator}/{value.denominator})"
    return f"{fraction}*1{suffix}" if suffix else fraction


def _exact_literal(problem: Problem, name: str, value: Fraction, unit: str) -> str:
    """A listed angle the sweep approximated is written as the listed value (`14.5deg`)."""
    axis = next(a for a in problem.space.axes if a.name == name)
    if unit == "angle" and axis.exact is not None and value in axis.exact:
        degrees = sympy.nsimplify(axis.domain.items[axis.exact.index(value)] * 180 / sympy.pi)
        if degrees.is_Rational:
            return literal(Fraction(int(degrees.p), int(degrees.q)), "count") + "deg"
    return literal(value, unit)


def filled_source(text: str, train: Train, problem: Problem, design: Design, rank_number: int,
                  path: str) -> tuple[str, list[str]]:
    """The spec with `param X in ...` replaced by `param X = value`; names it could not fill
    (declared in an imported file) are returned."""
    edits = []
    missing = []
    units = {a.name: a.domain.unit for a in problem.space.axes}
    for name, value in design.params.items():
        param = train.params[name]
        if param.span.file != path:
            missing.append(name)
            continue
        description = f' "{param.description}"' if param.description else ""
        edits.append((param.span.start, param.span.end,
                      f"param {name} = {_exact_literal(problem, name, value, units[name])}{description}"))
    for start, end, new in sorted(edits, reverse=True):
        text = text[:start] + new + text[end:]
    shown = ", ".join(f"{t} = {_objective_text(v, o.unit)}" for (t, _, v), o in zip(design.objectives, problem.objectives))
    header = (f"// design {rank_number} of `gearlang search` on train `{train.name}`"
              + (f" ({shown})" if shown else "") + ": the searched values filled in\n")
    return header + text, missing


def write_designs(directory: str, text: str, train: Train, problem: Problem, result: SearchResult,
                  path: str) -> tuple[list[str], list[str]]:
    """Each kept design as DIR/<train>_<rank>.gear; (paths written, params left unfilled)."""
    folder = Path(directory)
    folder.mkdir(parents=True, exist_ok=True)
    written, missing = [], []
    width = len(str(len(result.designs)))
    for number, design in enumerate(result.designs, 1):
        source, unfilled = filled_source(text, train, problem, design, number, path)
        missing += unfilled
        target = folder / f"{train.name}_{number:0{width}d}.gear"
        write_text(target, source)   # whole or not at all (gearlang.atomic)
        written.append(str(target))
    return written, sorted(set(missing))
