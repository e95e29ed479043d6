"""The first sections of one analysed train's derivation: the graph, mobility, closure,
solution, ratios; the tables and checks come from `build_tables` and `build_checks`,
the whole document from `assemble`.

Each builder reads a `TrainAnalysis` and returns a `Section`; a section whose data are
absent comes back empty and `Derivation.add` drops it (nothing is faked).
"""

from __future__ import annotations

import re

import sympy

from gearlang.analysis.result import (Ratio, Relation, TrainAnalysis, speed_symbol, symbol_name,
                                      torque_symbol)
from gearlang.exact import vanishes
from gearlang.model import GearKind
from gearlang.report.derivation import Section
from gearlang.report.printing import as_expr, numeric, plain_text

CONVENTION = ("Sign convention: g = w_out/w_in (Eq. 1.1), negative for a reversal; "
              "i = w_in/w_out printed beside it. Speeds `w_<body>` are rad/s, torques "
              "`T_<body>` N*m; `exact` values have every bound param substituted.")

G, I, M = sympy.symbols("g i M")


def eq(lhs: object, rhs: object) -> sympy.Basic:
    """An unevaluated equation: `w_sun = w_sun` stays an equation, not `True`."""
    return sympy.Eq(as_expr(lhs), as_expr(rhs), evaluate=False)


def code(name: object) -> str:
    """An identifier for prose and table cells."""
    return f"`{name}`"


def names(items: object) -> str:
    seq = list(items)  # type: ignore[call-overload]
    return ", ".join(code(x) for x in seq) if seq else "none"


def asked(ta: TrainAnalysis, table: str, blocks: tuple[int, ...] | None = None) -> bool:
    """Whether the report prints `table` ("speed", "torque", "power"): for a result of some
    `analyze` blocks, when one of them asks for it; for the train as a whole, when any block
    does or it has none (a block without `tables` asks for every table)."""
    analyses = ta.train.analyses
    if blocks:
        return any(analyses[b - 1].asks(table) for b in blocks if 0 < b <= len(analyses))
    return not analyses or any(block.asks(table) for block in analyses)


def teeth_text(ta: TrainAnalysis, body: str) -> str:
    """`sun: 24` for each gear carried by a model body."""
    model_body = ta.train.bodies.get(base_body(body))
    if model_body is None:
        return "-"
    parts = []
    for gear_name in model_body.gears:
        gear = ta.train.gears.get(gear_name)
        teeth = "-" if gear is None or gear.teeth is None else _teeth(ta, gear.teeth)
        if gear is not None and gear.kind is GearKind.WORM and teeth != "-":
            teeth += " starts"   # a worm's `teeth` are its threads z1 (Eq. 1.1)
        parts.append(f"{gear_name}: {teeth}" if gear_name != model_body.name or
                     len(model_body.gears) > 1 else teeth)
    return ", ".join(parts) if parts else "-"


def _teeth(ta: TrainAnalysis, teeth: sympy.Expr) -> str:
    """`24`, or `Ns = 24` when the count is a bound param, or `Ns` when free."""
    bound = ta.exact(teeth)
    if bound == teeth:
        return plain_text(teeth)
    return f"{plain_text(teeth)} = {plain_text(bound)}"


def base_body(body: str) -> str:
    """`planet[2]` -> `planet` (the model body an expanded planet stands for)."""
    return body.split("[", 1)[0]


def symbol_names(ta: TrainAnalysis) -> dict[sympy.Symbol, tuple[str, str]]:
    """Display names for the speed and torque symbols of every body and the tooth count
    of every gear: `N_gs__front_ring` reads N with subscript gs.front_ring (sympy alone
    would make `front` a superscript)."""
    out: dict[sympy.Symbol, tuple[str, str]] = {}
    for body in ta.bodies:
        out[speed_symbol(body)] = ("omega", body)
        out[torque_symbol(body)] = ("T", body)
    for gear in ta.train.gears:   # the constraints' generic tooth counts N_<gear> (Eq. 1.27)
        out[sympy.Symbol(f"N_{symbol_name(gear)}")] = ("N", gear)
    return out


def graph_section(ta: TrainAnalysis) -> Section:
    """Bodies with kind and teeth, joints, meshes with the carrier each is written from."""
    train = ta.train
    section = Section("The mechanism graph", key="graph")
    arrays = [b.name for b in train.bodies.values() if b.count != 1]
    section.prose(f"Train {code(train.name)}: {len(train.bodies)} bodies, ground "
                  f"{code(train.ground)}"
                  + (f"; the identical planets of {names(arrays)} are expanded into separate "
                     "links for the counts below." if arrays else "."))
    joint_of = {j.body: j for j in train.joints}
    rows = []
    for body in sorted(train.bodies.values(), key=lambda b: (b.name != train.ground, b.name)):
        joint = joint_of.get(body.name)
        mount = f"{joint.kind.value} -> {code(joint.base)}" if joint else "-"
        worm = any(g in train.gears and train.gears[g].kind is GearKind.WORM for g in body.gears)
        rows.append((code(body.name), "worm" if worm else body.kind.value, teeth_text(ta, body.name),
                     body.count, mount))
    section.table(("body", "kind", "teeth", "count", "joint"), rows)
    carriers = {re.sub(r"\[\d+\]", "", r.source): r.carrier for r in ta.relations}
    for m in train.meshes:  # relations name the bodies; meshes name the gears
        bodies = f"{train.body_of(m.a)}--{train.body_of(m.b)}" if m.a in train.gears and \
            m.b in train.gears else m.name
        carriers.setdefault(m.name, carriers.get(bodies))
    mesh_rows = [(code(m.a), code(m.b), m.kind.value,
                  code(carriers.get(m.name) or m.carrier) if (carriers.get(m.name) or m.carrier)
                  else "-") for m in train.meshes]
    if mesh_rows:
        section.table(("gear a", "gear b", "mesh", "written relative to"), mesh_rows)
    if train.joins:
        section.table(("joined members",), [(names(j.bodies),) for j in train.joins])
    if train.shift_elements:
        section.table(("shift element", "kind", "member a", "member b"),
                      [(code(s.name), s.kind.value, code(s.a), code(s.b))
                       for s in train.shift_elements.values()])
    return section


def mobility_section(ta: TrainAnalysis) -> Section:
    """Grübler's count (Eq. 1.2) with the numbers substituted, beside the rank result."""
    mob = ta.mobility
    n, k, f = sympy.symbols("n k F")
    section = Section("Mobility", key="mobility")
    section.relation(eq(M, 3 * (n - k - 1) + f), "Eq. 1.2",
                     "Grübler's criterion, F the sum of the pair freedoms f_j "
                     "(revolute and prismatic 1, mesh 2, join 0)")
    counted = _counted(ta)
    if counted:
        section.prose(counted)
    n_, k_, f_ = (_term(x) for x in (mob.links, mob.pairs, mob.freedoms))
    section.prose(f"With n = {plain_text(mob.links)} links (ground included), k = "
                  f"{plain_text(mob.pairs)} pairs and F = {plain_text(mob.freedoms)}: "
                  f"M = 3(n - k - 1) + F = 3({n_} - {k_} - 1) + {f_} "
                  f"= {plain_text(mob.grubler)}.")
    section.prose(f"The rank of the velocity constraints leaves {mob.effective} free "
                  f"speed{'s' if mob.effective != 1 else ''}: the true mobility is "
                  f"{mob.effective}.")
    if mob.redundant_constraints and not mob.notes:
        section.prose(f"Grübler undercounts by {mob.redundant_constraints}: that many "
                      "constraints repeat others (identical planets sharing the load add "
                      "meshes that say nothing new about the speeds).")
    if mob.idle:
        section.prose(f"{mob.idle} of those freedoms are idle: a member can spin with every "
                      "ground-jointed member held, moving no output.")
    section.table(("n", "k", "F", "M (Grübler)", "M (rank)", "redundant", "idle"),
                  [(mob.links, mob.pairs, mob.freedoms, mob.grubler, mob.effective,
                    mob.redundant_constraints, mob.idle)])
    for note in mob.notes:
        section.prose(note)
    return section


def _term(value: object) -> str:
    """A count inside Eq. 1.2 with the numbers substituted: `(3*n + 3)` when it is a sum."""
    text = plain_text(value)
    return f"({text})" if isinstance(value, sympy.Add) else text


def _counted(ta: TrainAnalysis) -> str:
    """What Eq. 1.2 counted, read off the expanded graph (when the analysis kept it)."""
    graph = ta.graph
    bodies = getattr(graph, "bodies", None)
    parent = getattr(graph, "parent", None)
    meshes = getattr(graph, "meshes", None)
    if bodies is None or parent is None or meshes is None:
        return ""
    kinds: dict[str, int] = {}
    for _, joint in parent.values():
        kinds[joint.kind.value] = kinds.get(joint.kind.value, 0) + 1
    lower = ", ".join(f"{n} {kind}" for kind, n in sorted(kinds.items())) or "none"
    joins = sum(len(group) - 1 for group, _ in getattr(graph, "joins", []))
    text = (f"Counted over the expanded graph: links {names(bodies)}; lower pairs "
            f"(f = 1 each): {lower}; meshes (higher pairs, f = 2 each): {len(meshes)}")
    if joins:
        text += f"; joins (f = 0): {joins} pair{'s' if joins != 1 else ''}"
    return text + "."


def closure_section(ta: TrainAnalysis) -> Section:
    """One closure equation per mesh, relative to its carrier (Eq. 1.20-1.23)."""
    section = Section("Closure equations", key="closure")
    if not ta.relations:
        return section
    section.prose("Seen from its carrier c, each mesh is a fixed-axis pair: "
                  "N_a (w_a - w_c) = -N_b (w_b - w_c) for an external mesh and "
                  "+N_b (w_b - w_c) for an internal one; with c the ground this is "
                  "Eq. 1.1/1.17. Each relation below is written as expression = 0.")
    copies = [rel for rel in ta.relations if _later_copy(rel.source)]
    for rel in ta.relations:
        if _later_copy(rel.source):
            continue
        where = f" relative to {code(rel.carrier)}" if rel.carrier else ""
        section.relation(eq(willis_form(rel), 0), rel.equation,
                         f"{rel.kind} {code(rel.source)}{where}", [rel.span])
    for text in axis_conventions(ta):
        section.prose(text)
    if getattr(ta.solver, "symbolic", None) is not None and ta.solver.symbolic.angles:
        section.prose("A noncircular mesh's g is taken at its driving gear's angle v_<body> "
                      "(relative to its carrier; zero in the reference position), so these "
                      "are the speeds at an instant (seed §1.15).")
    if copies:
        section.prose(f"The other identical planets give the same relations in their own "
                      f"speeds ({names(sorted({r.source for r in copies}))}); they repeat "
                      "the constraint and change no speed of a main member.")
    return section


def axis_conventions(ta: TrainAnalysis) -> list[str]:
    """How the speeds of gears on non-parallel axes are signed, so that the signs of g can
    be read (docs/language.md, "Signs on non-parallel axes"); one line per kind present."""
    kinds = {(m.kind.value, m.carrier is None and _fixed(ta, m)) for m in ta.train.meshes}
    out = []
    if ("bevel", True) in kinds:
        out.append("Bevel pair on fixed axes: each gear's speed is taken about its own axis "
                   "pointing away from the apex, where the axes meet. Seen so, the pair turns "
                   "like an external one: g = -N_a/N_b.")
    if ("bevel", False) in kinds:
        out.append("Bevel gears on a moving carrier (a differential): the side gears' speeds "
                   "are taken about their common axis in one direction, the carrier's too, and "
                   "each pinion's about its own axis pointing away from the apex. The bevel "
                   "mesh written first for a pinion takes the external sign and each later one "
                   "the internal sign (those side gears face the first across the pinion), so "
                   "N_left (w_left - w_carrier) = -N_right (w_right - w_carrier): equal side "
                   "gears give w_left + w_right = 2 w_carrier, and g = -1 with the carrier held.")
    if any(kind == "crossed" for kind, _ in kinds):
        out.append("Crossed-helical pair: each gear's speed is taken about its axis in the "
                   "direction that makes the pair turn like an external one, g = -N_a/N_b; "
                   "about the other direction of one axis the sign flips (|g| = N_a/N_b "
                   "either way).")
    if any(kind == "worm" for kind, _ in kinds):
        out.append("Worm pair: each axis is taken in the direction that makes worm axis x "
                   "wheel axis point from the worm's axis to the wheel's; the worm's starts "
                   "z1 stand for its teeth, and a right-hand worm drives its wheel with "
                   "g = +z1/z2, a left-hand one with g = -z1/z2.")
    return out


def _fixed(ta: TrainAnalysis, mesh) -> bool:
    """Whether both gears of a mesh turn on joints to the ground (a fixed-axis pair)."""
    bases = {j.body: j.base for j in ta.train.joints}
    try:
        a, b = ta.train.body_of(mesh.a), ta.train.body_of(mesh.b)
    except KeyError:
        return True
    return bases.get(a) == bases.get(b) == ta.train.ground


def willis_form(rel: Relation) -> sympy.Expr:
    """A mesh relation relative to a moving carrier c in the form
    N_a (w_a - w_c) +/- N_b (w_b - w_c) (Eq. 1.20-1.23), when its coefficients allow it;
    otherwise the relation as the analysis wrote it."""
    if rel.carrier is None or rel.kind != "willis":
        return rel.expr
    wc = speed_symbol(rel.carrier)
    others = [speed_symbol(b) for b in rel.bodies if b != rel.carrier]
    expr = sympy.expand(rel.expr)
    coeffs = [expr.coeff(w) for w in others]
    if any(c.has(*others, wc) for c in coeffs):
        return rel.expr
    terms = []
    for c, w in zip(coeffs, others):
        if c == 0:
            continue
        if c.could_extract_minus_sign() and not c.is_Number:
            terms.append(sympy.Mul(sympy.Integer(-1), -c, sympy.Add(w, -wc), evaluate=False))
        else:
            terms.append(sympy.Mul(c, sympy.Add(w, -wc), evaluate=False))
    form = sympy.Add(*terms, evaluate=False) if len(terms) > 1 else (terms[0] if terms else expr)
    if sympy.expand(form - rel.expr) != 0:
        return rel.expr
    return form


def _later_copy(name: str) -> bool:
    """`planet[2]`, `sun--planet[3]`: an expanded planet other than the first."""
    return any(int(k) > 1 for k in re.findall(r"\[(\d+)\]", name))


def solution_section(ta: TrainAnalysis) -> Section:
    """Every speed in the free speeds (elimination along the graph), and Eq. 1.23c."""
    section = Section("Solution", key="solution")
    if not ta.speeds:
        return section
    free = ", ".join(f"w_{b}" for b in ta.independent) or "none"
    section.prose(f"With only {code(ta.train.ground)} held the free speeds are {free}; "
                  "eliminating along the graph gives every body's speed:")
    for body in ta.bodies:
        expr = ta.speeds.get(body)
        if expr is None or expr == speed_symbol(body) or _later_copy(body):
            continue
        exact = ta.exact(expr)
        section.relation(eq(speed_symbol(body), expr))
        if not vanishes(exact - expr):
            section.relation(eq(speed_symbol(body), exact), label="with the params bound")
    if ta.speed_relation is not None:
        section.relation(eq(ta.speed_relation, 0), "Eq. 1.23c",
                         "the speed relation of the main members")
        exact = ta.exact(ta.speed_relation)
        if not vanishes(exact - ta.speed_relation):
            section.relation(eq(exact, 0), "Eq. 1.23c", "with the params bound")
    return section


def ratio_title(r: Ratio) -> str:
    held = f", {names(r.held)} held" if r.held else ""
    state = f", state {code(r.state)}" if r.state else ""
    engaged = f", {names(r.engaged)} engaged" if r.engaged and not r.state else ""
    return f"{code(r.input)} -> {code(r.output)}{held}{state}{engaged}"


def ratio_rows(r: Ratio) -> list[tuple]:
    """(ratio, quantity, symbolic, exact, float) for g and i."""
    title = ratio_title(r)
    return [(title, "g = w_out/w_in", r.g_symbolic, r.g, numeric(r.g)),
            (title, "i = w_in/w_out", r.i_symbolic, r.i, numeric(r.i) if r.i is not None else None)]


def via_speed_relation(ta: TrainAnalysis, r: Ratio) -> sympy.Expr | None:
    """Eq. 1.23c with the held members' speeds set to 0, when that alone gives the ratio
    (a 2-dof train, one member held): the step between the relation and g."""
    rel = ta.speed_relation
    if rel is None or not r.held or r.state or r.engaged:
        return None
    w_in, w_out = speed_symbol(r.input), speed_symbol(r.output)
    held = {speed_symbol(h): 0 for h in r.held}
    reduced = sympy.expand(rel.subs(held))
    if reduced.free_symbols & {speed_symbol(b) for b in ta.bodies} != {w_in, w_out}:
        return None
    slope = reduced.coeff(w_out)        # the relation is linear in the speeds: slope w_out + rest
    rest = sympy.expand(reduced - slope * w_out)
    if slope.has(w_out) or rest.has(w_out) or vanishes(slope) \
            or not vanishes(-rest / slope / w_in - r.g_symbolic):
        return None  # not the analysis's own route: show only its result
    return sympy.collect(reduced, [w_in, w_out], sympy.factor)


def product_text(ta: TrainAnalysis, r: Ratio) -> str:
    """The product form of a fixed-axis path, numbers substituted (Eq. 1.17-1.18)."""
    p = r.product
    assert p is not None
    def prod(items: tuple) -> str:
        return " * ".join(plain_text(ta.exact(t)) for t in items) or "1"
    stages = ", ".join(f"{code(st.driver)} drives {code(st.driven)}" for st in p.stages)
    many = len(p.idlers) > 1
    idlers = (f"; the idler{'s' if many else ''} {names(p.idlers)} only "
              f"flip{'' if many else 's'} the sign") if p.idlers else ""
    sign = "-" if p.sign < 0 else "+"
    return (f"As a product over the {len(p.stages)} stage(s) ({stages}){idlers}: "
            f"g = {sign}({prod(p.driver_teeth)}) / ({prod(p.driven_teeth)}) "
            f"= {plain_text(ta.exact(p.g))} (Eq. 1.17-1.18: drivers over driven, one sign "
            "change per external mesh).")


def _noncircular_chain(ta: TrainAnalysis, r: Ratio) -> bool:
    """Whether g is a function of the input's angle through more than one mesh (Eq. 1.16)."""
    depends = any(s.name == "v" for s in as_expr(r.g_symbolic).free_symbols)
    return depends and len(ta.relations) > 1


def _body_angles(ta: TrainAnalysis, r: Ratio) -> list[str]:
    """The drivers' angle symbols v_<body> still in a ratio (angles.py could not compose them)."""
    angles = getattr(getattr(ta.solver, "symbolic", None), "angles", None) or {}
    return sorted(s.name for s in as_expr(r.g_symbolic).free_symbols if s in angles)


def ratios_section(ta: TrainAnalysis) -> Section:
    """g and i of each asked-for ratio: symbolic relation, exact value, float (Eq. 1.1)."""
    section = Section("Ratios", key="ratios")
    if not ta.ratios:
        return section
    section.prose("Each ratio as a symbolic relation in the params, then its exact value and "
                  "float, g and i side by side (signs as in the conventions).")
    for r in ta.ratios:
        via = via_speed_relation(ta, r)
        if via is not None:
            section.relation(eq(via, 0), "Eq. 1.23c", f"{ratio_title(r)}: the speed relation "
                             f"with {names(r.held)} at rest")
        chain = _noncircular_chain(ta, r)
        section.relation(eq(G, r.g_symbolic), "Eq. 1.14-1.16" if chain else "Eq. 1.1",
                         "so g = w_out/w_in" if via is not None else ratio_title(r), [r.span])
        if chain:
            section.prose("G(v) in the input's angle v: each stage's g at its own driver's "
                          "angle, composed from the stages before it, v_X(v) = integral_0^v "
                          "w_X/w_in dv (Eq. 1.14), times the stages' ratios by the chain rule "
                          "(Eq. 1.15-1.16).")
        left = _body_angles(ta, r)
        if left:
            section.prose(f"g is given in the angles {', '.join(left)}: they do not follow "
                          "from the input's angle without the inverse of a noncircular stage's "
                          "f (a stage driven backwards).")
        if r.product is not None:
            section.prose(product_text(ta, r))
    rows = [row for r in ta.ratios for row in ratio_rows(r)]
    section.table(("ratio", "quantity", "symbolic", "exact", "float"), rows)
    return section
