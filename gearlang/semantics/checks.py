"""Checks that need names and units but no kinematics (issue 2, item 5).

Each finding is one diagnostic with a stable code, the smallest span, secondary
labels at the other places involved, and a help line.
"""

from __future__ import annotations

from collections.abc import Callable

import sympy

from gearlang import model as m
from gearlang.diagnostics import Diagnostics, InstanceDiagnostics, Label, error, warning
from gearlang.limits import current
from gearlang.source import Span
from gearlang.units import to_deg, to_mm


class _Labelled:
    """Adds 'in the component instance made here' labels for members of instances."""

    def __init__(self, train: m.Train, diagnostics: Diagnostics):
        self.train, self.diagnostics = train, diagnostics

    def for_body(self, body: str) -> Diagnostics | InstanceDiagnostics:
        origin = self.train.origins.get(body, ())
        return InstanceDiagnostics(self.diagnostics, origin) if origin else self.diagnostics


def check_train(train: m.Train, diagnostics: Diagnostics) -> None:
    labelled = _Labelled(train, diagnostics)
    _teeth_and_counts(train, labelled)
    _meshes(train, labelled)
    _analyses(train, diagnostics)
    _brakes(train, diagnostics)
    _joint_kinds(train, labelled)
    if not diagnostics.has_errors:  # an unresolved mesh would leave its gears unconnected
        _unconnected(train, labelled)


def _number(train: m.Train, expr: sympy.Expr | None) -> sympy.Expr | None:
    if expr is None:
        return None
    bound = train.bind(expr)
    return bound if bound is not None and bound.is_number else None


def _teeth_and_counts(train: m.Train, labelled: _Labelled) -> None:
    for gear in train.gears.values():
        diagnostics = labelled.for_body(gear.body)
        value = _number(train, gear.teeth)
        span = gear.attribute_spans.get("teeth", gear.span)
        if value is None:
            continue
        if not value.is_integer:
            diagnostics.add(error(
                "teeth-not-integer", f"gear `{gear.name}` would have {value} teeth", span,
                label=f"this comes to {value}", help="a gear has a whole number of teeth; "
                "check the parameters (a planet of a coaxial set has (ring - sun)/2 teeth)"))
        elif value <= 0:
            diagnostics.add(error(
                "teeth-not-positive", f"gear `{gear.name}` would have {value} teeth", span,
                label="must be at least 1", help="give a positive tooth count"))
        elif value > current().teeth:
            diagnostics.add(error(
                "too-many-teeth", f"gear `{gear.name}` has {value} teeth, over the limit of {current().teeth}",
                span, help="see docs/limits.md to raise the limit"))
    for body in train.bodies.values():
        diagnostics = labelled.for_body(body.name)
        value = _number(train, body.count)
        if value is not None and (not value.is_integer or value < 1):
            diagnostics.add(error(
                "bad-count", f"`{body.name}` is repeated {value} times", body.count_span or body.span,
                help="an array of planets has a whole, positive count: `x 3`"))
        elif value is not None and value > current().planets:
            diagnostics.add(error(
                "too-many-planets", f"`{body.name}` is repeated {value} times, over the limit of "
                f"{current().planets}", body.count_span or body.span,
                help="real planetary sets carry a handful of planets; see docs/limits.md "
                     "to raise the limit (--limit planets=N)"))


def _components(nodes, links: list[tuple[str, str]]) -> dict[str, str]:
    """Each body's connected component, named by one of its bodies (union-find: networkx
    is not imported on the check path for this one pass)."""
    root: dict[str, str] = {node: node for node in nodes}

    def find(x: str) -> str:
        root.setdefault(x, x)
        while root[x] != x:
            root[x] = root[root[x]]
            x = root[x]
        return x

    for a, b in links:
        root[find(a)] = find(b)
    return {node: find(node) for node in root}


def _meshes(train: m.Train, labelled: _Labelled) -> None:
    links = [(joint.body, joint.base) for joint in train.joints]
    links += [(join.bodies[0], other) for join in train.joins for other in join.bodies[1:]]
    links += [(shift.a, shift.b) for shift in train.shift_elements.values()]
    # one pass for the components, not a path search per mesh (20,000 meshes are allowed)
    component = _components(train.bodies, links)
    seen: dict[frozenset[str], m.Mesh] = {}
    for mesh in train.meshes:
        a, b = train.gears[mesh.a], train.gears[mesh.b]
        diagnostics = labelled.for_body(a.body)
        if mesh.a == mesh.b or a.body == b.body:
            diagnostics.add(error(
                "mesh-self", f"`{mesh.a}` cannot mesh with {'itself' if mesh.a == mesh.b else f'`{mesh.b}` on the same body'}",
                mesh.span, labels=(Label(a.span, "declared here"),),
                help="mesh two gears on different bodies"))
            continue
        pair = frozenset((mesh.a, mesh.b))
        if pair in seen:
            diagnostics.add(error(
                "duplicate-mesh", f"`{mesh.a}` and `{mesh.b}` are meshed twice", mesh.span,
                labels=(Label(seen[pair].span, "first meshed here"),), help="remove one of the meshes"))
            continue
        seen[pair] = mesh
        if a.kind == b.kind == m.GearKind.INTERNAL:
            diagnostics.add(error(
                "ring-ring-mesh", f"`{mesh.a}` and `{mesh.b}` are both rings; internal teeth cannot mesh",
                mesh.span, labels=(Label(a.span, "a ring"), Label(b.span, "a ring")),
                help="mesh a ring with an external gear (a planet)"))
            continue
        if a.kind == b.kind == m.GearKind.RACK:
            diagnostics.add(error(
                "rack-rack-mesh", f"`{mesh.a}` and `{mesh.b}` are both racks", mesh.span,
                help="mesh a rack with a pinion"))
            continue
        if {a.kind, b.kind} == {m.GearKind.INTERNAL, m.GearKind.RACK}:
            ring, rack = (a, b) if a.kind is m.GearKind.INTERNAL else (b, a)
            diagnostics.add(error(
                "ring-rack-mesh", f"`{ring.name}` is a ring and `{rack.name}` a rack: internal teeth "
                "cannot mesh a rack", mesh.span, labels=(Label(ring.span, "a ring"), Label(rack.span, "a rack")),
                help=f"mesh the rack with an external gear, a pinion: `gear {ring.name} (teeth = {ring.teeth})`"))
            continue
        ring, pinion = (a, b) if a.kind is m.GearKind.INTERNAL else (b, a)
        if (ring.kind is m.GearKind.INTERNAL and pinion.kind is m.GearKind.EXTERNAL and ring.teeth is not None
                and pinion.teeth is not None and (ring.teeth - pinion.teeth).is_nonpositive):
            diagnostics.add(error(
                "ring-too-small", f"ring `{ring.name}` has {ring.teeth} teeth, no more than the {pinion.teeth} "
                f"of `{pinion.name}` that meshes inside it", mesh.span,
                labels=(Label(ring.span, f"{ring.teeth} teeth"), Label(pinion.span, f"{pinion.teeth} teeth")),
                help=f"give `{ring.name}` more teeth than `{pinion.name}`, about 10 more at least (the geometry's "
                     f"internal-interference error then names the fewest): `ring {ring.name} (teeth = "
                     f"{pinion.teeth + 12})`"))
            continue
        if mesh.kind is m.MeshKind.INTERNAL and m.GearKind.INTERNAL not in (a.kind, b.kind):
            diagnostics.add(error(
                "internal-mesh-needs-ring", "an internal mesh needs a ring", mesh.span,
                help="declare one of the gears with `ring`, or drop `kind = internal`"))
        bare = next((g for g in (a, b) if g.teeth is None and g.noncircular and g.kind is not m.GearKind.WORM), None)
        # nothing relates the two speeds (unless its transmission function failed, said already)
        if mesh.transmission is None and bare is not None and not _said_at(labelled.diagnostics, mesh.span):
            diagnostics.add(error(
                "mesh-needs-transmission", f"`{mesh.a}--{mesh.b}` has no transmission function and "
                f"`{bare.name}` no teeth: nothing relates the two speeds", mesh.span,
                labels=(Label(bare.span, "a noncircular gear without teeth"),),
                help=f"write `mesh {mesh.a} -- {mesh.b} g(v) = 1 + 0.3*cos(v)` (g = dv_b/dv_a, seed "
                     "Table 1.1), or give both gears `teeth = ...`"))
            continue
        if mesh.transmission is None:
            _same(train, mesh, a, b, "module", a.module, b.module, diagnostics)
            _same(train, mesh, a, b, "pressure_angle", a.pressure_angle, b.pressure_angle, diagnostics)
        # without a `ground` line (missing-ground) elaborate puts a placeholder ground at the
        # train's name, and every mesh would follow with this error too
        if component[a.body] != component[b.body] and train.bodies[train.ground].span != train.span:
            diagnostics.add(error(
                "mesh-without-carrier", f"`{mesh.a}` and `{mesh.b}` mesh but share no carrier or ground",
                mesh.span, labels=(Label(train.bodies[a.body].span, "no joint links this body"),
                                   Label(train.bodies[b.body].span, "... to this one")),
                help=_joint_help(train, a.body, b.body)))


def _said_at(diagnostics: Diagnostics, span: Span) -> bool:
    """Whether an error already lies inside `span` (a statement's own failed part)."""
    return any(d.severity.value == "error" and d.span is not None and d.span.source is span.source
               and span.start <= d.span.start < span.end for d in diagnostics.items)


def _joint_help(train: m.Train, body_a: str, body_b: str) -> str:
    """The joint to write, with the mesh's own names: a body with no joint at all turns on
    the ground or, a planet, on a carrier; two jointed bodies share the ground."""
    jointed = {j.body for j in train.joints}
    carriers = [b.name for b in train.bodies.values() if b.kind is m.BodyKind.CARRIER]
    loose = [b for b in (body_a, body_b) if b not in jointed]
    if len(loose) == 1:
        fixed = f"give `{loose[0]}` a joint: `revolute {loose[0]} -> {train.ground}` on a fixed axis"
        return fixed + (f", or `revolute {loose[0]} -> {carriers[0]}` for a planet of `{carriers[0]}`"
                        if carriers and loose[0] not in carriers else "")
    return (f"joint both axes to a common body: `revolute {body_a}, {body_b} -> {train.ground}` "
            "(or the planet to its carrier)")


def _unconnected(train: m.Train, labelled: _Labelled) -> None:
    """A jointed body that nothing else touches (no mesh, join, clutch or brake, nothing
    turning on it) adds a freedom that drives nothing: a gear never meshed, or a carrier
    whose planets were jointed to the ground by mistake. (A gear idling on a carrier is
    the kinematics' `under-constrained` warning.)"""
    touched: set[str] = set()
    for mesh in train.meshes:
        touched.update(train.gears[g].body for g in (mesh.a, mesh.b) if g in train.gears)
        if mesh.carrier:
            touched.add(mesh.carrier)
    for join in train.joins:
        touched.update(join.bodies)
    for shift in train.shift_elements.values():
        touched.update((shift.a, shift.b))
    touched.update(joint.base for joint in train.joints)
    for joint in train.joints:
        body = train.bodies.get(joint.body)
        if body is None or body.name in touched or body.kind is m.BodyKind.GROUND:
            continue
        if joint.base != train.ground and body.gears:
            continue  # a gear idling on a carrier: the kinematics' `under-constrained` says so
        touched.add(body.name)  # one warning per body, however many joints it has
        diagnostics = labelled.for_body(body.name)
        if body.kind is m.BodyKind.CARRIER:
            _empty_carrier(train, body, joint, diagnostics)
            continue
        what = "gear" if body.gears else body.kind.value
        others = [g for g in train.gears if train.gears[g].body != body.name]
        own = body.gears[0].split(".")[-1] if body.gears else body.name.split(".")[-1]
        mate = others[0].split(".")[-1] if others else "other"
        diagnostics.add(warning(
            "unconnected-body", f"{what} `{body.name}` turns on `{joint.base}` but connects to "
            "nothing else", body.span, label="no mesh, join, clutch or brake reaches it",
            labels=(Label(joint.span, "jointed here"),),
            help=(f"mesh it, e.g. `mesh {mate} -- {own}`, join it to a member (`join {own}, {mate}`)"
                  if body.gears else f"join it to a member, e.g. `join {own}, {mate}`")
            + ", or remove it"))


def _empty_carrier(train: m.Train, carrier: m.Body, joint: m.Joint,
                   diagnostics: Diagnostics | InstanceDiagnostics) -> None:
    """A carrier nothing turns on; most often its planets were jointed to the ground, so
    point at that joint (issue 11: the analysis only sees a train that cannot move)."""
    rings = {g.body for g in train.gears.values() if g.kind is m.GearKind.INTERNAL}
    meshed_ring = {train.gears[g].body for mesh in train.meshes for g in (mesh.a, mesh.b)
                   if g in train.gears and {train.gears[mesh.a].body, train.gears[mesh.b].body} & rings
                   and train.gears[g].body not in rings}
    planets = [j for j in train.joints if j.base == train.ground and j.body in train.bodies
               and (train.bodies[j.body].count != 1 or j.body in meshed_ring)]
    name = carrier.name.split(".")[-1]
    if planets:
        planet = planets[0]
        own = planet.body.split(".")[-1]
        diagnostics.add(warning(
            "unconnected-body", f"carrier `{carrier.name}` carries nothing: `{planet.body}` turns on "
            f"`{planet.base}`", planet.span, label=f"the planet is jointed to `{planet.base}` here",
            labels=(Label(carrier.span, "nothing turns on this carrier"),),
            help=f"joint the planets to their carrier: `revolute {own} -> {name}`"))
        return
    diagnostics.add(warning(
        "unconnected-body", f"carrier `{carrier.name}` carries nothing", carrier.span,
        label="no body turns on this carrier", labels=(Label(joint.span, "jointed here"),),
        help=f"joint its planets to it, e.g. `revolute planet -> {name}`, or remove it"))


def _show(key: str, value: sympy.Expr) -> str:
    if key == "module":
        return f"{sympy.nsimplify(to_mm(value))} mm"
    return f"{sympy.nsimplify(to_deg(value))} deg"


def _literal(key: str, value: sympy.Expr) -> str:
    """The value as the user writes it: `2.5mm`, `14.5deg` (not 5/2mm, which reads 5/(2mm))."""
    number = float(to_mm(value) if key == "module" else to_deg(value))
    return f"{number:.10g}{'mm' if key == 'module' else 'deg'}"


def _same(train, mesh, a: m.Gear, b: m.Gear, key: str, va, vb,
          diagnostics: Diagnostics | InstanceDiagnostics) -> None:
    na, nb = _number(train, va), _number(train, vb)
    if na is None or nb is None or na == nb or sympy.simplify(na - nb) == 0:
        return
    code = "mesh-module-mismatch" if key == "module" else "mesh-pressure-angle-mismatch"
    words = "modules" if key == "module" else "pressure angles"
    diagnostics.add(error(
        code, f"`{mesh.a}` and `{mesh.b}` mesh but have different {words}", mesh.span,
        label="these gears cannot mesh",
        labels=tuple(Label(g.attribute_spans[key], f"`{g.name}` has {key.replace('_', ' ')} {_show(key, n)}")
                     for g, n in ((a, na), (b, nb)) if key in g.attribute_spans),
        help=f"give `{a.name}` the {key.replace('_', ' ')} of `{b.name}` with the attribute "
             f"`{key} = {_literal(key, nb)}`, or give both the same one"))


def _analyses(train: m.Train, diagnostics: Diagnostics) -> None:
    for analysis in train.analyses:
        for body in analysis.inputs + analysis.outputs:
            if body == train.ground:
                diagnostics.add(error(
                    "ground-as-input", "the ground does not move; it cannot be an input or output",
                    analysis.span, help="name a moving member; hold members with `held`"))
        rigid = _rigid_bodies(train)   # `join`ed bodies are one: compare them as one
        ends = {rigid(b): b for b in analysis.inputs}
        for body in analysis.outputs:
            if rigid(body) in ends:
                other = ends[rigid(body)]
                # one name twice is a slip; two joined names may be meant (a shaft and its gear)
                make = error if other == body else warning
                what = (f"`{body}` is both an input and an output" if other == body else
                        f"`{other}` and `{body}` are joined (one body): it is both an input and an output")
                diagnostics.add(make(
                    "same-input-output", what, analysis.span,
                    help="the ratio of a member to itself is 1; name another output"))
        moving = {rigid(b): b for b in analysis.inputs + analysis.outputs}
        for body in analysis.held:
            if rigid(body) in moving:
                other = moving[rigid(body)]
                what = (f"`{body}` is held and also an input or output" if other == body else
                        f"`{body}` is held, but it is joined to `{other}`, an input or output")
                diagnostics.add(error(
                    "held-and-driven", what, analysis.span,
                    help="a held member stands still; drive or read another member"))
        for drive in analysis.drives:
            if drive.body == train.ground:
                diagnostics.add(error("ground-as-input", "the ground cannot be driven", drive.span,
                                      help="drive a moving member"))


def _joint_kinds(train: m.Train, labelled: _Labelled) -> None:
    """A rack slides and a round gear turns: a gear on a `prismatic` joint would mesh without
    turning, a rack on a `revolute` one would swing its straight teeth off the pinion."""
    for joint in train.joints:
        body = train.bodies.get(joint.body)
        if body is None or not body.gears:
            continue
        kinds = {train.gears[g].kind for g in body.gears if g in train.gears}
        racks = kinds == {m.GearKind.RACK}
        if joint.kind is m.JointKind.PRISMATIC and not racks and m.GearKind.RACK not in kinds:
            labelled.for_body(body.name).add(error(
                "joint-kind-mismatch", f"`{body.name}` is a round gear on a `prismatic` joint: it would "
                "slide without turning, which only a rack's straight teeth can do", joint.span,
                labels=(Label(body.span, "declared as a gear here"),),
                help=f"declare it `rack {body.name} (teeth = {_teeth_text(train, body)})`, or joint it with "
                     f"`revolute {body.name} -> {joint.base}`"))
        elif joint.kind is m.JointKind.REVOLUTE and racks:
            labelled.for_body(body.name).add(error(
                "joint-kind-mismatch", f"`{body.name}` is a rack on a `revolute` joint: a rack slides "
                "along its pitch line", joint.span, labels=(Label(body.span, "declared as a rack here"),),
                help=f"joint it with `prismatic {body.name} -> {joint.base}`"))


def _teeth_text(train: m.Train, body: m.Body) -> str:
    teeth = next((train.gears[g].teeth for g in body.gears if g in train.gears), None)
    return sympy.sstr(teeth) if teeth is not None and teeth.is_number else "100"


def _brakes(train: m.Train, diagnostics: Diagnostics) -> None:
    """A brake holds a member to the housing, so the member turns about an axis fixed in it:
    one whose body (or a body joined to it) is jointed to the ground. A planet's axis orbits
    with its carrier; braking it would set its absolute spin to 0, which no gearbox can."""
    rigid = _rigid_bodies(train)
    jointed = {joint.body: joint for joint in train.joints}
    for element in train.shift_elements.values():
        if element.kind is not m.ShiftKind.BRAKE:
            continue
        group = [b for b in train.bodies if rigid(b) == rigid(element.a)] or [element.a]
        if rigid(train.ground) == rigid(element.a) or any(
                jointed[b].base == train.ground for b in group if b in jointed):
            continue
        carried = next((jointed[b] for b in group if b in jointed), None)
        if carried is None or rigid(carried.base) == rigid(train.ground):
            continue   # not jointed (unconnected-body says so), or on a bracket fixed to the ground
        prefix = element.a.rpartition(".")[0]
        fixed = sorted((b for b, j in jointed.items() if j.base == train.ground and b != train.ground),
                       key=lambda b: (b.rpartition(".")[0] != prefix, list(train.bodies).index(b)
                                      if b in train.bodies else 0))
        diagnostics.add(error(
            "brake-on-orbiting-member", f"`{element.a}` turns on `{carried.base}`, so its axis orbits: "
            "a brake can only hold a member turning about an axis fixed in the housing", element.span,
            label="brakes a planet", labels=(Label(carried.span, f"`{element.a}` turns on `{carried.base}` here"),),
            help=(f"brake a member jointed to `{train.ground}`, e.g. `brake {element.name} : {fixed[0]}`"
                  if fixed else f"brake a member jointed to `{train.ground}`")))


def _rigid_bodies(train: m.Train) -> Callable[[str], str]:
    """Each body's representative once `join` has made rigid groups of them."""
    groups = train.rigid_groups()
    return lambda body: groups.get(body, body)
