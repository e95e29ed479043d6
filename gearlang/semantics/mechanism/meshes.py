"""Meshes and analysis blocks: the statements that name gears, bodies and states."""

from __future__ import annotations

import sympy

from gearlang import model as m
from gearlang.diagnostics import Label, did_you_mean, error, warning
from gearlang.semantics.context import Context, Member
from gearlang.semantics.mechanism.drafts import Accumulator, Reporting
from gearlang.semantics.expressions import Evaluator, Value, expect_kind, kind_word
from gearlang.semantics.mechanism.gears import word
from gearlang.semantics.mechanism.worms import worm_mesh_kind
from gearlang.syntax import ast

MESH_ATTRIBUTES = ("kind", "backlash", "center_distance", "shaft_angle", "wave_generator",
                   "efficiency", "friction")
TABLES = ("speed", "torque", "power", "efficiency")
_GEAR_KIND_OF_DECL = {"gear": m.GearKind.EXTERNAL, "ring": m.GearKind.INTERNAL, "rack": m.GearKind.RACK,
                      "worm": m.GearKind.WORM}


def _gear_of(el: Reporting, ctx: Context, ref: ast.Ref, acc: Accumulator) -> tuple[str, m.GearKind] | None:
    member = ctx.resolve(ref, ("gear", "body", "ground"))
    if member is None:
        return None
    if member.kind == "gear":
        draft = acc.gear_drafts[member.qualified]
        return member.qualified, _GEAR_KIND_OF_DECL[draft.decl.kind.text]
    body = acc.bodies.get(member.body or "")
    gears = body.gears if body else []
    if len(gears) == 1:
        draft = acc.gear_drafts[gears[0]]
        return gears[0], _GEAR_KIND_OF_DECL[draft.decl.kind.text]
    if gears:
        el.diagnostics.add(error(
            "ambiguous-gear", f"`{ref.dotted}` carries {len(gears)} gears; name the one that meshes",
            ref.span, help="mesh one of: " + ", ".join(f"`{g.split('.')[-1]}`" for g in gears)))
    else:
        el.diagnostics.add(error(
            "mesh-not-gear", f"`{ref.dotted}` has no teeth, so it cannot mesh", ref.span,
            labels=(Label(member.span, f"declared as {member.body_kind or member.kind} here"),),
            help="mesh gears, rings and racks; a body that carries gears is written "
                 "`body hub { gear g (teeth = 20) }`"))
    return None


def build_mesh(el: Reporting, ctx: Context, s: ast.MeshStmt, evaluate: Evaluator,
               acc: Accumulator) -> m.Mesh | None:
    """`mesh a -- b (attrs) [g(v) = ...]` -> model.Mesh; the kind inferred unless given."""
    a, b = _gear_of(el, ctx, s.a, acc), _gear_of(el, ctx, s.b, acc)
    if a is None or b is None:
        return None
    attrs: dict[str, ast.Attr] = {}
    for attr in s.attrs:
        if attr.name.text not in MESH_ATTRIBUTES or attr.value is None:
            el.diagnostics.add(error(
                "unknown-attribute", f"meshes have no attribute `{attr.name.text}`", attr.name.span,
                help=did_you_mean(attr.name.text, MESH_ATTRIBUTES) or "attributes: " + ", ".join(MESH_ATTRIBUTES)))
            continue
        attrs[attr.name.text] = attr
    kinds = {a[1], b[1]}
    inferred = (m.MeshKind.RACK if m.GearKind.RACK in kinds else
                m.MeshKind.INTERNAL if m.GearKind.INTERNAL in kinds else m.MeshKind.EXTERNAL)
    kind = inferred
    given = None
    if "kind" in attrs:
        text = word(attrs["kind"].value)
        try:
            kind = given = m.MeshKind(text or "")
        except ValueError:
            el.diagnostics.add(error(
                "unknown-mesh-kind", f"`{text or attrs['kind'].value.span.text}` is not a mesh kind",  # type: ignore[union-attr]
                attrs["kind"].value.span,  # type: ignore[union-attr]
                help=did_you_mean(text or "", [k.value for k in m.MeshKind])
                or "kinds: " + ", ".join(k.value for k in m.MeshKind)))
    if given is m.MeshKind.WORM or m.GearKind.WORM in kinds:   # semantics/mechanism/worms.py
        worm = worm_mesh_kind(el.diagnostics, s, (a[1], b[1]), given,
                              attrs["kind"].value if "kind" in attrs else None)
        if worm is None:
            return None
        kind = worm

    def length(key: str) -> sympy.Expr | None:
        node = attrs[key].value if key in attrs else None
        where, written = evaluate, f"{key} = "          # an attribute ...
        if node is None and key == "backlash":
            setting = ctx.settings.get("backlash")
            if setting is not None:
                node, where, written = setting.node, setting.evaluate, f"{key} "  # ... or a setting
        if node is None:
            return None
        value = where(node)
        if not expect_kind(value, ("length",), f"`{key}`", el.diagnostics, f"{written}0.1mm"):
            return None
        if value.scalar.is_number and (value.scalar < 0 or (key == "center_distance" and value.scalar == 0)):
            el.diagnostics.add(error("value-out-of-range", f"`{key}` must be positive", value.span,
                                     help=f"write e.g. `{written}{'0.05mm' if key == 'backlash' else '60mm'}`"))
            return None
        return value.scalar

    shaft_angle = None
    if "shaft_angle" in attrs:
        value = evaluate(attrs["shaft_angle"].value)  # type: ignore[arg-type]
        if not expect_kind(value, ("angle",), "`shaft_angle`", el.diagnostics, "shaft_angle = 90deg"):
            pass
        elif value.scalar.is_number and not (0 < value.scalar < sympy.pi):
            # the angle between the two axes (seed §1.10): 0 or 180 deg is a parallel pair
            el.diagnostics.add(error(
                "value-out-of-range", "`shaft_angle` lies strictly between 0 and 180 degrees", value.span,
                label="the angle between the two gears' axes",
                help="write e.g. `shaft_angle = 90deg`; parallel axes need no `shaft_angle` (drop it "
                     "and the `kind`)"))
        elif kind in (m.MeshKind.EXTERNAL, m.MeshKind.INTERNAL, m.MeshKind.RACK):
            el.diagnostics.add(warning(
                "shaft-angle-ignored", f"a `shaft_angle` on {'an' if kind.value[0] in 'aeiou' else 'a'} "
                f"{kind.value} mesh is not used: its axes are parallel", attrs["shaft_angle"].span,
                help="for intersecting axes write `kind = bevel`, for skew axes `kind = crossed`, "
                     "beside the `shaft_angle`"))
        else:
            shaft_angle = value.scalar
    elif kind is m.MeshKind.BEVEL:
        shaft_angle = sympy.pi / 2
    carrier = None
    if "wave_generator" in attrs:
        node = attrs["wave_generator"].value
        if isinstance(node, ast.NameExpr):
            member = ctx.resolve(node.ref, ("body", "gear"))
            carrier = member.body if member else None
            if carrier is not None and carrier in {acc.body_of_gear(a[0]), acc.body_of_gear(b[0])}:
                el.diagnostics.add(error(
                    "wrong-kind", f"`{node.ref.dotted}` meshes here; it cannot be its own wave generator",
                    node.span, help="name the third member, the wave generator that carries the mesh"))
                carrier = None
        else:
            el.diagnostics.add(error("bad-value", "`wave_generator` names a body", node.span,  # type: ignore[union-attr]
                                     help="write `wave_generator = wg`"))
    transmission = _transmission(el, ctx, s.transmission) if s.transmission else None
    efficiency, friction = _losses(el, ctx, attrs, evaluate)
    return m.Mesh(a=a[0], b=b[0], kind=kind, backlash=length("backlash"),
                  center_distance=length("center_distance"), shaft_angle=shaft_angle,
                  carrier=carrier, transmission=transmission, span=s.span,
                  efficiency=efficiency, friction=friction)


def _losses(el: Reporting, ctx: Context, attrs: dict[str, ast.Attr],
            evaluate: Evaluator) -> tuple[sympy.Expr | None, sympy.Expr | None]:
    """`efficiency = 0.99` (0 < eta <= 1) or `friction = 0.05` (mu >= 0), not both; without
    either, the train's `friction` setting (the losses room turns mu into eta, seed §1.8)."""
    if "efficiency" in attrs and "friction" in attrs:
        el.diagnostics.add(error(
            "efficiency-and-friction", "a mesh takes its efficiency or its friction, not both",
            attrs["friction"].span, labels=(Label(attrs["efficiency"].span, "efficiency given here"),),
            help="keep one: `efficiency = 0.99` (given) or `friction = 0.05` (eta from the teeth)"))
        return None, None

    def number(node: ast.Expr, key: str, written: str) -> sympy.Expr | None:
        value = evaluate(node)
        if not expect_kind(value, ("count",), f"`{key}`", el.diagnostics, written):
            return None
        if value.scalar.is_number and key == "efficiency" and not 0 < value.scalar <= 1:
            el.diagnostics.add(error(
                "efficiency-out-of-range", f"a mesh efficiency lies in 0 < eta <= 1, not "
                f"{sympy.sstr(value.scalar)}", value.span,
                help="write it as a fraction, e.g. `efficiency = 0.99` (not 99)"))
            return None
        if value.scalar.is_number and key == "friction" and value.scalar >= 1:
            el.diagnostics.add(error(
                "value-out-of-range", f"a friction coefficient lies in 0 <= mu < 1, not "
                f"{float(value.scalar):g}", value.span,
                help="write the mean coefficient mu, e.g. `friction = 0.05`"))
            return None
        if value.scalar.is_number and key == "friction" and value.scalar < 0:
            el.diagnostics.add(error(
                "negative-friction", f"a friction coefficient cannot be negative: {float(value.scalar):g}",
                value.span, help="write the mean coefficient mu, e.g. `friction = 0.05`"))
            return None
        return value.scalar

    if "efficiency" in attrs:
        return number(attrs["efficiency"].value, "efficiency", "efficiency = 0.99"), None  # type: ignore[arg-type]
    if "friction" in attrs:
        return None, number(attrs["friction"].value, "friction", "friction = 0.05")  # type: ignore[arg-type]
    setting = ctx.settings.get("friction")
    if setting is None:
        return None, None
    value = setting.evaluate(setting.node)
    if not expect_kind(value, ("count",), "`friction`", el.diagnostics, "friction 0.05"):
        return None, None
    if value.scalar.is_number and value.scalar < 0:
        el.diagnostics.add(error(
            "negative-friction", f"a friction coefficient cannot be negative: {float(value.scalar):g}",
            value.span, help="write the mean coefficient mu, e.g. `friction 0.05`"))
        return None, None
    return None, value.scalar


def _transmission(el: Reporting, ctx: Context, t: ast.TransmissionDecl) -> m.Transmission | None:
    forms = {"g": "g", "v_o": "f"}
    if t.func.text not in forms:
        el.diagnostics.add(error(
            "unknown-transmission", f"`{t.func.text}` is not a transmission function", t.func.span,
            help="write `g(v) = ...` (the ratio dv_o/dv_i) or `v_o(v) = ...` (the output angle)"))
        return None
    variable = sympy.Symbol(t.variable.text, real=True)

    def lookup(ref: ast.Ref) -> Value | None:
        if len(ref.parts) == 1 and ref.parts[0].text == t.variable.text:
            return Value(variable, "angle", ref.span)
        return ctx.lookup_value(ref)

    value = Evaluator(lookup, el.diagnostics, ctx.value_names)(t.expr)
    if not value.ok:
        return None
    if value.kind not in ("count", "angle"):
        expect_kind(value, ("count",), "a transmission function", el.diagnostics, "g(v) = 1 + 0.3*cos(v)")
        return None
    return m.Transmission(forms[t.func.text], variable, value.scalar, t.span)


def build_analysis(el: Reporting, ctx: Context, s: ast.AnalyzeBlock,
                   evaluate: Evaluator) -> m.Analysis | None:
    """`analyze { inputs ...; output ...; held ...; drive ...; tables ...; state ... }`."""
    lists: dict[str, list[str]] = {"inputs": [], "outputs": [], "held": [], "tables": [], "states": []}
    key_of = {"input": "inputs", "inputs": "inputs", "output": "outputs", "outputs": "outputs",
              "held": "held", "hold": "held", "table": "tables", "tables": "tables",
              "state": "states", "states": "states"}
    drives: list[m.Drive] = []
    written: list[tuple[str, str]] = []
    every = stated = False
    for item in s.items:
        if isinstance(item, ast.AnalyzeDrive):
            drive = _drive(el, ctx, item, evaluate)
            if drive is not None:
                drives.append(drive)
            continue
        key = key_of[item.key.text]
        stated = stated or key == "states"
        every = every or item.every
        for ref in item.refs:
            if key == "tables":
                if ref.dotted not in TABLES:
                    el.diagnostics.add(error(
                        "unknown-table", f"no table named `{ref.dotted}`", ref.span,
                        help=did_you_mean(ref.dotted, TABLES) or "tables: " + ", ".join(TABLES)))
                    continue
                lists[key].append(ref.dotted)
                continue
            want = ("state",) if key == "states" else ("body", "gear", "ground")
            member = ctx.resolve(ref, want)
            if member is None:
                continue
            name = member.qualified if key == "states" else member.body
            if name in lists[key]:
                el.diagnostics.add(error("duplicate-member", f"`{ref.dotted}` is listed twice", ref.span,
                                         help="list each member once"))
                continue
            lists[key].append(name)  # type: ignore[arg-type]
            if key != "states":
                written.append((name, ref.dotted))  # type: ignore[arg-type]
    if every and lists["states"]:
        el.diagnostics.add(error(
            "duplicate-member", "`states all` already lists every state", s.span,
            help="write either `states all` or the states you want, e.g. `states first`"))
    # without a `states` line a block that holds nothing asks about every state
    every = every or not (stated or lists["held"])
    return m.Analysis(tuple(lists["inputs"]), tuple(lists["outputs"]), tuple(lists["held"]),
                      tuple(drives), tuple(lists["tables"]), tuple(lists["states"]), s.span,
                      every_state=every, as_written=tuple(written))


def _drive(el: Reporting, ctx: Context, item: ast.AnalyzeDrive, evaluate: Evaluator) -> m.Drive | None:
    member: Member | None = ctx.resolve(item.ref, ("body", "gear"))
    speed = torque = power = None
    # a rack slides: its speed is linear (m/s) and its load a force (N), the closure's units
    rack = member is not None and member.body_kind == "rack"
    speed_kind, torque_kind = ("linear_speed", "force") if rack else ("speed", "torque")
    example = f"drive {item.ref.dotted} = " + ("0.1m/s, 100N" if rack else "3000rpm, 40N*m")
    for node in item.values:
        value = evaluate(node)
        if not value.ok:
            return None
        if value.kind == speed_kind and speed is None:
            speed = value.scalar
        elif value.kind == torque_kind and torque is None:
            torque = value.scalar
        elif value.kind == "power" and power is None:
            power = value.scalar
        elif value.kind in (speed_kind, torque_kind, "power"):   # a second one: which would it be?
            el.diagnostics.add(error(
                "drive-value-twice", f"this drive gives a {value.kind.replace('_', ' ')} twice", value.span,
                label=f"a second {value.kind.replace('_', ' ')}",
                help=f"give one speed and a {'force' if rack else 'torque'} or a power: `{example}`"))
            return None
        elif value.kind in ("speed", "torque", "linear_speed", "force"):
            what = ("a rack: it slides, at a linear speed under a force" if rack
                    else "turned: at an angular speed under a torque")
            el.diagnostics.add(error(
                "unit-mismatch", f"`{item.ref.dotted}` is {what}, and this is {kind_word(value.kind)}",
                value.span, label=f"this is {kind_word(value.kind)}", help=f"write e.g. `{example}`"))
            return None
        else:
            expect_kind(value, (speed_kind, torque_kind, "power"), "a drive", el.diagnostics, example)
            return None
    if power is not None:
        if speed is None or torque is not None:
            el.diagnostics.add(error("drive-needs-speed", "a drive power needs a speed (and no torque)",
                                     item.span, help=f"write `drive {item.ref.dotted} = 3000rpm, 5kW`"))
            return None
        if speed == 0:
            el.diagnostics.add(error("division-by-zero", "a power at zero speed", item.span,
                                     help="give a non-zero speed"))
            return None
        torque = power / speed
    if member is None:
        return None
    return m.Drive(member.body, speed, torque, item.span)  # type: ignore[arg-type]
