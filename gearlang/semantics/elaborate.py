"""Elaboration: a train's statements (and the components it instantiates) -> model.Train.

Each scope is read in passes, so order inside braces does not matter: parameters,
then settings, then declarations (bodies, gears, shift elements, states, component
instances), then the statements that refer to them (joints, meshes, states,
analysis blocks, requirements).
"""

from __future__ import annotations

import dataclasses

import sympy

from gearlang import model as m
from gearlang.limits import Limits, current
from gearlang.diagnostics import Diagnostics, InstanceDiagnostics, Label, did_you_mean, error
from gearlang.semantics.components import bind_arguments, declare_ports
from gearlang.semantics.context import Context, Member
from gearlang.semantics.mechanism.drafts import Accumulator, BodyDraft, GearDraft
from gearlang.semantics.expressions import Evaluator, Value, expect_kind, poison
from gearlang.semantics.mechanism.gears import GearBuilder, Setting, Settings
from gearlang.semantics.mechanism.hands import infer_hands
from gearlang.semantics.mechanism.meshes import build_analysis, build_mesh
from gearlang.semantics.requirements import RequirementBuilder
from gearlang.semantics.domains import build_domain
from gearlang.semantics.search import build_search
from gearlang.semantics.order import dependencies, evaluation_order
from gearlang.semantics.scope import FileScope, default_tooth_system, param_cycle
from gearlang.source import Span
from gearlang.syntax import ast

MAX_BODIES = Limits().bodies  # the default; current().bodies is in force


class TrainElaborator:
    """Elaborates one train of a file."""

    def __init__(self, diagnostics: Diagnostics):
        self.diagnostics = diagnostics
        self._instances: list[str] = []

    def train(self, decl: ast.TrainDecl, scope: FileScope) -> m.Train:
        grounds = [s for s in decl.body if isinstance(s, ast.GroundDecl)]
        ground = grounds[0].name.text if grounds else "ground"
        if not grounds:  # the language: a train has exactly one ground
            self.diagnostics.add(error(
                "missing-ground", f"train `{decl.name.text}` has no ground", decl.name.span,
                label="no `ground` line in this train",
                help="name the body everything else is referred to (frame, housing, case): "
                     "`ground frame`"))
        acc = Accumulator(ground)
        acc.bodies[ground] = BodyDraft(m.BodyKind.GROUND, grounds[0].name.span if grounds else decl.name.span)
        acc.params.update(scope.params)
        ctx = Context("", scope, Settings(), self.diagnostics, label=f"train `{decl.name.text}`")
        self._scope(ctx, decl.body, acc)
        gears = infer_hands(self._build_gears(acc), acc.meshes)   # seed §1.10.2 (hands.py)
        bodies = {name: m.Body(name, d.kind, tuple(d.gears), d.count, d.span, d.count_span)
                  for name, d in acc.bodies.items()}
        every = tuple(st.name for st in acc.states)
        analyses = tuple(dataclasses.replace(a, states=every) if a.every_state else a
                         for a in acc.analyses)
        return m.Train(name=decl.name.text, ground=ground, bodies=bodies, gears=gears,
                       joints=tuple(acc.joints), joins=tuple(acc.joins), meshes=tuple(acc.meshes),
                       shift_elements=dict(acc.shift), states=tuple(acc.states),
                       analyses=analyses, requirements=tuple(acc.requirements),
                       params=acc.params, span=decl.name.span, origins=acc.origins,
                       search=acc.search)

    # ------------------------------------------------------------ one scope
    def _scope(self, ctx: Context, stmts: tuple, acc: Accumulator) -> None:
        saved = self.diagnostics
        self.diagnostics = ctx.diagnostics
        try:
            self._scope_body(ctx, stmts, acc)
        finally:
            self.diagnostics = saved

    def _scope_body(self, ctx: Context, stmts: tuple, acc: Accumulator) -> None:
        evaluate = Evaluator(ctx.lookup_value, self.diagnostics, ctx.value_names)
        params: dict[str, ast.ParamDecl] = {}
        for s in stmts:
            if isinstance(s, ast.ParamDecl):
                if s.name.text in params:
                    self.diagnostics.add(error("duplicate-name", f"`{s.name.text}` is declared twice",
                                               s.name.span, help="rename one of them"))
                    continue
                params[s.name.text] = s
        order, cycles = evaluation_order(dependencies((n, d.value or d.domain)
                                                      for n, d in params.items()))
        for cycle in cycles:
            self.diagnostics.add(param_cycle(cycle, params[cycle[0]].name))
            for name in cycle:
                ctx.locals[name] = poison(params[name].name.span)
        for name in order:
            self._local_param(ctx, params[name], evaluate, acc)
        for s in stmts:
            if isinstance(s, ast.Setting):
                if s.key.text in ctx.settings.own:
                    self.diagnostics.add(error(
                        "duplicate-setting", f"`{s.key.text}` is set twice", s.key.span,
                        labels=(Label(ctx.settings.own[s.key.text].span, "first set here"),),
                        help="keep one; give single gears their own value in their attributes"))
                    continue
                other = {"module": "diametral_pitch", "diametral_pitch": "module"}.get(s.key.text)
                if other in ctx.settings.own:   # which would the gears take? (as in a gear's attributes)
                    self.diagnostics.add(error(
                        "conflicting-tooth-size", "both `module` and `diametral_pitch` are given",
                        s.key.span, labels=(Label(ctx.settings.own[other].span, f"{other} given here"),),
                        help="give one of them: the module in mm, or the diametral pitch in 1/in"))
                    continue
                ctx.settings.own[s.key.text] = Setting(
                    s.value, s.value.span, evaluate, ctx.file_scope.lookup_tooth_system,
                    ctx.file_scope.tooth_system_names)
        grounds_seen: list[ast.GroundDecl] = []
        for s in stmts:
            if isinstance(s, ast.GroundDecl):
                if grounds_seen:
                    self.diagnostics.add(error(
                        "duplicate-ground", "a train has one ground", s.span,
                        labels=(Label(grounds_seen[0].span, "the ground is declared here"),),
                        help=f"use `{grounds_seen[0].name.text}` for every part fixed to the frame"))
                    continue
                grounds_seen.append(s)
                ctx.declare(s.name, Member("ground", acc.ground, s.name.span, body=acc.ground,
                                           body_kind="ground"))
            elif isinstance(s, ast.GearDecl):
                self._gear_body(ctx, s, evaluate, acc)
            elif isinstance(s, ast.BodiesDecl):
                for b in s.bodies:
                    self._no_attributes(b.attrs, f"a {s.kind}")
                    self._body(ctx, b.name, m.BodyKind(s.kind), acc)
            elif isinstance(s, ast.BodyDecl):
                self._no_attributes(s.attrs, "a body (its gears take them)")
                body = self._body(ctx, s.name, m.BodyKind.COMPOUND, acc)
                if body is not None and s.count is not None:
                    acc.bodies[body].count = self._count(s.count, evaluate)
                    acc.bodies[body].count_span = s.count.span
                for g in s.gears:
                    if g.count is not None:
                        self.diagnostics.add(error(
                            "array-in-body", "gears on one body turn together; `x n` belongs on the body",
                            g.count.span, help="repeat the whole body: `body planet { ... } x 3`"))
                    if body is not None:
                        self._gear(ctx, g, body, acc)
            elif isinstance(s, (ast.ClutchStmt, ast.BrakeStmt)):
                ctx.declare(s.name, Member("shift", ctx.qualify(s.name.text), s.name.span))
            elif isinstance(s, ast.StatesBlock):
                for entry in s.entries:
                    ctx.declare_state(entry.name, Member("state", ctx.qualify(entry.name.text),
                                                         entry.name.span))
            elif isinstance(s, ast.SetStmt):
                self._instance(ctx, s, evaluate, acc)
        for s in stmts:
            if acc.over_limit:
                return  # a size limit was reported: the rest would only cascade
            handler = getattr(self, "_s_" + type(s).__name__, None)
            if handler is not None:
                handler(ctx, s, evaluate, acc)

    def _local_param(self, ctx: Context, s: ast.ParamDecl, evaluate: Evaluator, acc: Accumulator) -> None:
        if ctx.prefix:  # inside a component: a plain local value
            ctx.locals[s.name.text] = evaluate(s.value) if s.value is not None else poison(s.span)
            if s.domain is not None:
                self.diagnostics.add(error(
                    "search-in-component", "a component's local `param` cannot be searched",
                    s.domain.span, help="make it a parameter of the component and search the train's own: "
                    f"`param {s.name.text} in {s.domain.span.text.strip()}` in the train, passed in the `set` as "
                    f"`{s.name.text} = {s.name.text}`"))
            elif s.value is None:
                self.diagnostics.add(error("missing-value", "a component's local `param` needs a value",
                                           s.name.span, help="make it a component parameter instead"))
            return
        symbol = sympy.Symbol(s.name.text, positive=True)
        if s.domain is not None:  # `param Ns in 12..60`: free, searched by `gearlang search`
            domain = build_domain(s, evaluate, self.diagnostics)
            acc.params[s.name.text] = m.Param(s.name.text, symbol, None, s.description or "",
                                              s.span, domain)
            ctx.locals[s.name.text] = Value(symbol, domain.unit, s.name.span) if domain else poison(s.name.span)
            return
        value = evaluate(s.value) if s.value is not None else None
        if value is not None and value.kind == "list":   # a local series, as at the top level
            ctx.locals[s.name.text] = value
            return
        acc.params[s.name.text] = m.Param(s.name.text, symbol, value.expr if value and value.ok else None,
                                          s.description or "", s.span)
        ctx.locals[s.name.text] = Value(symbol, value.kind if value and value.ok else "count", s.name.span)

    # ------------------------------------------------------------ declarations
    def _no_attributes(self, attrs: tuple[ast.Attr, ...], what: str) -> None:
        """Bodies without teeth take no attributes yet; say so rather than ignore them."""
        for attr in attrs:
            self.diagnostics.add(error(
                "unknown-attribute", f"{what} takes no attribute `{attr.name.text}`", attr.name.span,
                label="ignored otherwise",
                help="tooth data belongs on a gear: `gear g (teeth = 20, module = 2mm)`"))

    def _too_many(self, span: Span, acc: Accumulator) -> bool:
        """True (after one diagnostic) once the train holds the limit of bodies."""
        if acc.over_limit:
            return True
        if len(acc.bodies) < current().bodies:
            return False
        acc.over_limit = True
        self.diagnostics.add(error("too-many-bodies", f"more than {current().bodies} bodies", span,
                                   help="split the train, or raise the limit (docs/limits.md)"))
        return True

    def _too_many_meshes(self, mesh: m.Mesh, acc: Accumulator) -> bool:
        """True (after one diagnostic, at this mesh) once the train's meshes pass the limit;
        a mesh with an `x n` array counts n times, as the analysis expands it."""
        copies = _copies(acc, acc.body_of_gear(mesh.a), acc.body_of_gear(mesh.b))
        acc.mesh_count += copies
        if acc.mesh_count <= current().meshes:
            return False
        acc.over_limit = True
        self.diagnostics.add(error(
            "too-many-meshes", f"more than {current().meshes} meshes", mesh.span,
            label=f"{copies} meshes, one per `x n` copy" if copies > 1 else "",
            help="split the train, or raise the limit: `--limit meshes=N` (docs/limits.md)"))
        return True

    def _body(self, ctx: Context, name: ast.Name, kind: m.BodyKind, acc: Accumulator) -> str | None:
        if self._too_many(name.span, acc):
            return None
        qualified = ctx.qualify(name.text)
        if not ctx.declare(name, Member("body", qualified, name.span, body=qualified, body_kind=kind.value)):
            return None
        acc.bodies[qualified] = BodyDraft(kind, name.span)
        if ctx.origin:
            acc.origins[qualified] = ctx.origin
        return qualified

    def _gear_body(self, ctx: Context, s: ast.GearDecl, evaluate: Evaluator, acc: Accumulator) -> None:
        kind = {"gear": m.BodyKind.GEAR, "ring": m.BodyKind.RING, "rack": m.BodyKind.RACK,
                "worm": m.BodyKind.GEAR}[s.kind.text]
        qualified = ctx.qualify(s.name.text)
        if s.name.text in ctx.members:
            ctx.declare(s.name, Member("gear", qualified, s.name.span))
            return
        if self._too_many(s.name.span, acc):
            return
        ctx.members[s.name.text] = Member("gear", qualified, s.name.span, body=qualified,
                                          body_kind=s.kind.text)
        acc.bodies[qualified] = BodyDraft(kind, s.name.span)
        if ctx.origin:
            acc.origins[qualified] = ctx.origin
        if s.count is not None:
            acc.bodies[qualified].count = self._count(s.count, evaluate)
            acc.bodies[qualified].count_span = s.count.span
        acc.bodies[qualified].gears.append(qualified)
        acc.add_gear(GearDraft(s, qualified, qualified, ctx))

    def _gear(self, ctx: Context, s: ast.GearDecl, body: str, acc: Accumulator) -> None:
        qualified = ctx.qualify(s.name.text)
        if ctx.declare(s.name, Member("gear", qualified, s.name.span, body=body, body_kind=s.kind.text)):
            acc.bodies[body].gears.append(qualified)
            acc.add_gear(GearDraft(s, qualified, body, ctx))

    def _count(self, node: ast.Expr, evaluate: Evaluator) -> sympy.Expr:
        value = evaluate(node)
        if not value.ok:
            return sympy.Integer(1)
        if value.kind != "count":
            expect_kind(value, ("count",), "an array count", self.diagnostics, "x 3")
            return sympy.Integer(1)
        return value.expr

    def _instance(self, ctx: Context, s: ast.SetStmt, evaluate: Evaluator, acc: Accumulator) -> None:
        if acc.over_limit:
            return
        found = ctx.file_scope.lookup_component(s.component)
        if found is None:
            scope = ctx.file_scope
            aliased = [f"{alias}.{name}" for alias, space in scope.namespaces.items() for name in space.components]
            wanted = s.component.parts[-1].text
            exact = [q for q in aliased if q.rpartition(".")[2] == wanted]   # `import p as st`: `st.x`
            self.diagnostics.add(error(
                "unknown-component", f"no component named `{s.component.dotted}`", s.component.span,
                help=(f"it is imported as `{exact[0]}`: write `{s.span.text.strip().replace(s.component.dotted, exact[0], 1)}`"
                      if exact
                      else did_you_mean(s.component.dotted, list(scope.components) + aliased))
                or "import one, e.g. `import std.planetary.simple_planetary`"))
            return
        decl, comp_scope = found
        if len(self._instances) >= current().instance_depth or decl.name.text in self._instances:
            self.diagnostics.add(error(
                "component-recursion", f"component `{decl.name.text}` instantiates itself",
                s.span, notes=("the chain: " + " -> ".join(self._instances + [decl.name.text]),),
                help="a component cannot contain itself"))
            return
        origin = ctx.origin + (s.span,)
        child = Context(ctx.prefix + s.name.text + ".", comp_scope, Settings(parent=ctx.settings),
                        InstanceDiagnostics(self.diagnostics, origin),  # type: ignore[arg-type]
                        ports={}, label=f"`{ctx.prefix}{s.name.text}`", origin=origin)
        bind_arguments(self.diagnostics, child, decl, s, evaluate)
        if not ctx.declare(s.name, Member("instance", ctx.qualify(s.name.text), s.name.span, instance=child)):
            return
        declare_ports(self.diagnostics, child, decl)
        self._instances.append(decl.name.text)
        try:
            self._scope(child, decl.body, acc)
        finally:
            self._instances.pop()

    # ------------------------------------------------------------ statements that refer
    def _s_PortStmt(self, ctx: Context, s: ast.PortStmt, evaluate, acc) -> None:
        if ctx.ports is None:
            self.diagnostics.add(error("port-outside-component", "`port` belongs in a component",
                                       s.span, help="remove it; every member of a train is visible"))
            return
        for item in s.items:
            n = item.name
            if item.target is not None:
                if n.text in ctx.members:
                    self.diagnostics.add(error(
                        "duplicate-name", f"port `{n.text}` is also a member of the component", n.span,
                        help="give the re-exported port its own name"))
                else:
                    ctx.resolve(item.target, ("ground", "body", "gear", "shift", "state", "instance"))
                continue
            if n.text not in ctx.members and n.text not in ctx.states:
                self.diagnostics.add(error(
                    "unknown-name", f"port `{n.text}` names no member of the component", n.span,
                    help=did_you_mean(n.text, ctx.members) or "declare the member, then list it"))

    def _s_JointStmt(self, ctx: Context, s: ast.JointStmt, evaluate: Evaluator, acc: Accumulator) -> None:
        base_name = s.base.parts[-1].text
        base = ctx.resolve(s.base, ("ground", "body", "gear"), hint=(
            f"declare it as the body everything turns on: `ground {base_name}`"
            if not ctx.has_ground() else f"declare it, e.g. `carrier {base_name}`"))
        position = self._position(s.position, evaluate)
        kind = m.JointKind(s.kind.text)
        for ref in s.members:
            member = ctx.resolve(ref, ("body", "gear", "ground"))
            if member is None or base is None:
                continue
            if member.kind == "ground":
                self.diagnostics.add(error("joint-on-ground", "the ground is fixed; it turns on nothing",
                                           ref.span, help="joint the moving members to the ground instead"))
                continue
            if member.body == base.body:
                self.diagnostics.add(error("joint-to-itself", f"`{ref.dotted}` cannot turn on itself",
                                           ref.span, help="name the body it turns on after `->`"))
                continue
            acc.joints.append(m.Joint(kind, member.body, base.body, position, ref.span))  # type: ignore[arg-type]

    def _position(self, nodes: tuple | None, evaluate: Evaluator) -> tuple | None:
        if nodes is None:
            return None
        values = [evaluate(n) for n in nodes]
        if not all(expect_kind(v, ("length",), "a joint position", self.diagnostics, "at 60mm")
                   for v in values):
            return None
        if len(values) == 1:
            return (values[0].expr, sympy.Integer(0))
        return (values[0].expr, values[1].expr)

    def _s_JoinStmt(self, ctx: Context, s: ast.JoinStmt, evaluate, acc: Accumulator) -> None:
        bodies: list[str] = []
        for ref in s.members:
            member = ctx.resolve(ref, ("body", "gear", "ground"))
            if member is None:
                return
            if member.body in bodies:
                self.diagnostics.add(error("duplicate-member", f"`{ref.dotted}` is joined twice",
                                           ref.span, help="name each member once"))
                return
            bodies.append(member.body)  # type: ignore[arg-type]
        acc.joins.append(m.Join(tuple(bodies), s.span))

    def _s_MeshStmt(self, ctx: Context, s: ast.MeshStmt, evaluate: Evaluator, acc: Accumulator) -> None:

        mesh = build_mesh(self, ctx, s, evaluate, acc)
        if mesh is not None and not self._too_many_meshes(mesh, acc):
            acc.meshes.append(mesh)
            if mesh.transmission is not None:
                acc.noncircular.update((mesh.a, mesh.b))

    def _s_ClutchStmt(self, ctx: Context, s: ast.ClutchStmt, evaluate, acc: Accumulator) -> None:
        a = ctx.resolve(s.a, ("body", "gear", "ground"))
        b = ctx.resolve(s.b, ("body", "gear", "ground"))
        if a is None or b is None:
            return
        if a.body == b.body:
            self.diagnostics.add(error("clutch-to-itself", f"clutch `{s.name.text}` joins a member to itself",
                                       s.span, help="a clutch connects two different members"))
            return
        acc.shift[ctx.qualify(s.name.text)] = m.ShiftElement(
            ctx.qualify(s.name.text), m.ShiftKind.CLUTCH, a.body, b.body, s.name.span)  # type: ignore[arg-type]

    def _s_BrakeStmt(self, ctx: Context, s: ast.BrakeStmt, evaluate, acc: Accumulator) -> None:
        a = ctx.resolve(s.a, ("body", "gear", "ground"))
        if a is None:
            return
        if a.kind == "ground":
            self.diagnostics.add(error("brake-on-ground", "a brake holds a member to the ground; "
                                       "the ground is already still", s.a.span, help="brake a moving member"))
            return
        acc.shift[ctx.qualify(s.name.text)] = m.ShiftElement(
            ctx.qualify(s.name.text), m.ShiftKind.BRAKE, a.body, acc.ground, s.name.span)  # type: ignore[arg-type]

    def _s_StatesBlock(self, ctx: Context, s: ast.StatesBlock, evaluate, acc: Accumulator) -> None:
        for entry in s.entries:
            engaged: list[str] = []
            for element in entry.elements:
                member = ctx.resolve(element, ("shift",))   # `B`, or an instance's `g1.B`
                if member is not None:
                    if member.qualified in engaged:
                        self.diagnostics.add(error("duplicate-member", f"`{element.dotted}` is listed twice",
                                                   element.span, help="list each shift element once"))
                        continue
                    engaged.append(member.qualified)
            acc.states.append(m.State(ctx.qualify(entry.name.text), tuple(engaged), entry.name.span))

    def _s_AnalyzeBlock(self, ctx: Context, s: ast.AnalyzeBlock, evaluate: Evaluator, acc: Accumulator) -> None:

        analysis = build_analysis(self, ctx, s, evaluate)
        if analysis is not None:
            acc.analyses.append(analysis)

    def _s_SearchBlock(self, ctx: Context, s: ast.SearchBlock, evaluate: Evaluator, acc: Accumulator) -> None:
        if ctx.prefix:
            self.diagnostics.add(error("search-in-component", "a `search` block belongs in a train",
                                       s.span, help="move the `search { ... }` block into the train"))
            return
        if acc.search is not None:
            self.diagnostics.add(error("duplicate-search", "a train has one `search` block", s.span,
                                       labels=(Label(acc.search.span, "the first one"),),
                                       help="merge the objectives into one `search { ... }` block"))
            return
        acc.search = build_search(s, ctx, evaluate, self.diagnostics)

    def _s_RequireStmt(self, ctx: Context, s: ast.RequireStmt, evaluate: Evaluator, acc: Accumulator) -> None:
        requirement = RequirementBuilder(self.diagnostics, ctx, evaluate).build(s)
        if requirement is not None:
            acc.requirements.append(requirement)

    # ------------------------------------------------------------ gears last
    def _build_gears(self, acc: Accumulator) -> dict[str, m.Gear]:
        gears: dict[str, m.Gear] = {}
        default = default_tooth_system()
        for draft in acc.gears:
            ctx = draft.ctx
            builder = GearBuilder(
                ctx.diagnostics, Evaluator(ctx.lookup_value, ctx.diagnostics, ctx.value_names),
                ctx.settings, ctx.file_scope.lookup_tooth_system,
                ctx.file_scope.tooth_system_names, default)
            gears[draft.qualified] = builder.build(draft.decl, draft.qualified, draft.body,
                                                   draft.qualified in acc.noncircular)
        return gears


def _copies(acc: Accumulator, a: str | None, b: str | None) -> int:
    """How many meshes one mesh statement stands for once `x n` arrays are expanded: the
    pairing of gearlang.analysis.kinematics.graph (equal arrays pair off, a single body meets each copy).
    A count that is not a whole number within the planet limit counts once: its own
    diagnostic (`bad-count`, `too-many-planets`) follows."""
    ka, kb = _count_of(acc, a), _count_of(acc, b)
    if ka == kb or kb == 1:
        return ka
    return kb if ka == 1 else min(ka, kb)


def _count_of(acc: Accumulator, body: str | None) -> int:
    count = acc.bodies[body].count if body in acc.bodies else sympy.Integer(1)
    if not count.is_Integer and count.free_symbols:
        count = count.xreplace({p.symbol: p.value for p in acc.params.values()
                                if p.value is not None and p.symbol in count.free_symbols})
    copies = int(count) if count.is_Integer else 1
    return copies if 1 <= copies <= current().planets else 1
