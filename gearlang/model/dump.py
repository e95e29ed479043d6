"""The model in stable text (`gearlang dump`, tests/dumps/): one line per body, gear, joint,
mesh, state, analysis block and requirement, every value exact.

Apart from model.py so that the model's types stay readable in one sitting; it reads the
model's objects by their fields and imports none of them (model.py imports this).
"""

from __future__ import annotations

from enum import Enum
from typing import TYPE_CHECKING, Iterable, Protocol, runtime_checkable

import sympy

if TYPE_CHECKING:  # pragma: no cover - annotations only
    from gearlang.model import Train


@runtime_checkable
class _Measure(Protocol):
    """A `require`'s measure (model.Measure): `function(args, options)`."""

    function: str
    args: tuple[str, ...]
    options: tuple[tuple[str, object], ...]


def _fmt(value: object) -> str:
    if value is None:
        return "-"
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, sympy.Basic):
        return sympy.sstr(value, order="lex")
    if isinstance(value, tuple):
        return "(" + ", ".join(_fmt(v) for v in value) + ")"
    return str(value)


def _line(head: str, pairs: Iterable[tuple[str, object]]) -> str:
    return head + " " + " ".join(f"{k}={_fmt(v)}" for k, v in pairs)


def dump_train(train: "Train") -> str:
    """A stable, line-per-object text form for golden tests (Amaranth-style IR dump)."""
    out = [f"train {train.name} ground={train.ground}"]
    for p in sorted(train.params.values(), key=lambda p: p.name):
        domain = getattr(p, "domain", None)
        if domain is None:
            out.append(_line(f"  param {p.name}", [("value", p.value)]))
        else:   # a searched parameter: `in=12..60` or `in=(3, 4, 5)`
            shown = f"{domain.low}..{domain.high}" if domain.kind == "range" else tuple(domain.items)
            out.append(_line(f"  param {p.name}", [("value", p.value), ("in", shown)]))
    for b in sorted(train.bodies.values(), key=lambda b: b.name):
        out.append(_line(f"  body {b.name}", [("kind", b.kind), ("count", b.count), ("gears", b.gears)]))
    for g in sorted(train.gears.values(), key=lambda g: g.name):
        out.append(_line(f"  gear {g.name}", [
            ("body", g.body), ("kind", g.kind), ("teeth", g.teeth), ("module", g.module),
            ("pressure_angle", g.pressure_angle), ("helix", g.helix_angle), ("hand", g.hand),
            ("herringbone", g.herringbone), ("face_width", g.face_width),
            ("profile_shift", g.profile_shift), ("tooth_system", g.tooth_system.name),
            ("noncircular", g.noncircular)]
            + ([("diameter_factor", g.diameter_factor)] if g.diameter_factor is not None else [])))
    for j in train.joints:
        out.append(_line(f"  {j.kind.value} {j.body} -> {j.base}", [("at", j.position)]))
    for join in train.joins:
        out.append(f"  join {', '.join(join.bodies)}")
    for m in train.meshes:
        pairs: list[tuple[str, object]] = [("kind", m.kind), ("backlash", m.backlash),
                                           ("center_distance", m.center_distance),
                                           ("shaft_angle", m.shaft_angle), ("carrier", m.carrier)]
        if m.transmission:
            pairs.append((m.transmission.form, m.transmission.expr))
        pairs += [(k, v) for k, v in (("efficiency", m.efficiency), ("friction", m.friction))
                  if v is not None]
        out.append(_line(f"  mesh {m.a} -- {m.b}", pairs))
    for s in sorted(train.shift_elements.values(), key=lambda s: s.name):
        out.append(f"  {s.kind.value} {s.name}: {s.a} -- {s.b}")
    for st in train.states:
        out.append(f"  state {st.name}: {', '.join(st.engaged)}")
    for a in train.analyses:
        out.append(_line("  analyze", [("inputs", a.inputs), ("outputs", a.outputs), ("held", a.held),
                                       ("tables", a.tables), ("states", a.states)]))
        for d in a.drives:
            out.append(_line(f"    drive {d.body}", [("speed", d.speed), ("torque", d.torque)]))
    for r in train.requirements:
        if r.kind == "check":
            out.append(f"  require {r.check}{_fmt(r.check_args) if r.check_args else ''}")
        else:
            out.append(f"  require {_fmt_req(r.left)} {r.op} {_fmt_req(r.right)}"
                       + (f" +- {_fmt(r.tolerance)}" if r.tolerance is not None else "")
                       + (" relative" if getattr(r, "relative", False) else ""))
    search = getattr(train, "search", None)
    if search is not None:
        out.append(_line("  search", [(o.sense, o.text) for o in search.objectives] + [("keep", search.keep)]))
    return "\n".join(out) + "\n"


def _fmt_req(side: object) -> str:
    if isinstance(side, _Measure):
        opts = "".join(f", {k}={_fmt(v)}" for k, v in side.options)
        return f"{side.function}({', '.join(side.args)}{opts})"
    return _fmt(side)
