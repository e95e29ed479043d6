"""Report sections built from tables: the 2-dof speed table (Table 1.3), torque relations
(Eq. 1.24-1.26), the pitch-point route (Eq. 1.20-1.22), instant centres, states, drives."""

from __future__ import annotations

import sympy

from gearlang.analysis.result import (InstantCenter, StateResult, TrainAnalysis, speed_symbol,
                                      torque_symbol)
from gearlang.exact import vanishes
from gearlang.model import BodyKind, JointKind, ShiftKind, Train
from gearlang.report.sections.train import asked, base_body, code, eq, names
from gearlang.report.derivation import Section
from gearlang.report.printing import as_expr, numeric, plain_text, rounded
from gearlang.units import to_mm, to_rpm


def speed_table_section(ta: TrainAnalysis) -> Section:
    """Every choice of two given speeds and the third member's speed (Table 1.3)."""
    section = Section("Speed table", key="speed-table")
    if not ta.speed_table or not asked(ta, "speed"):
        return section
    section.prose("A 2-dof train: give any two speeds and the third follows from the "
                  "speed relation (Eq. 1.23c).")
    same = all(vanishes(r.exact - r.expr) for r in ta.speed_table)
    rows = [(f"{code(r.inputs[0])}, {code(r.inputs[1])}", code(r.output), r.expr)
            + (() if same else (r.exact,)) for r in ta.speed_table]
    header = ("given", "find", "speed") if same else \
        ("given", "find", "speed (symbolic)", "speed (exact)")
    section.table(header, rows, "Speed relations (cf. Table 1.3)")
    return section


def torque_section(ta: TrainAnalysis) -> Section:
    """Torques of the loaded members from power balance, and Sum T = 0 (Eq. 1.24-1.26)."""
    section = Section("Torques", key="torques")
    shown = [tr for tr in ta.torque_relations
             if asked(ta, "torque", tuple(getattr(tr, "blocks", ())))]
    if not shown:
        return section
    section.prose("Without losses the power into the train is zero for every motion, "
                  "Sum T_j w_j = 0 (virtual work); for a coaxial train the rigid motion "
                  "w_j = w of every member gives Sum T = 0 (Eq. 1.24-1.26).")
    many = len(shown) > 1
    for index, tr in enumerate(shown, 1):
        state, held = getattr(tr, "state", None), getattr(tr, "held", ()) or ()
        where = "".join([f", state {code(state)}" if state else "",
                         f", {names(held)} held" if held else ""])
        if many and not where:
            where = f" (case {index} of {len(shown)})"
        section.prose(f"Loaded members {names(tr.members)}{where}, in terms of "
                      f"{code('T_' + tr.reference)}:")
        for member, expr in tr.torques.items():
            if expr == torque_symbol(member):
                continue
            section.relation(eq(torque_symbol(member), expr), "Eq. 1.26")
        total = sympy.Add(*[torque_symbol(m) for m in tr.torques])
        if tr.relation is not None and not _proportional(tr.relation, total):
            section.relation(eq(tr.relation, 0), "Eq. 1.25b",
                             "the torque relation of the main members")
        summed = sympy.Add(*tr.torques.values())
        checked = sympy.S.Zero if vanishes(summed) else sympy.simplify(summed)
        if not tr.one_torque:
            section.prose("The members' torques are about axes that are not all parallel, or "
                          "a rack's force is among them: they do not add up, so the ground's "
                          "reaction is not given as one torque.")
        elif checked == 0:
            section.relation(eq(total, 0), "Eq. 1.25",
                             "Sum T = 0, verified exactly by adding the torques above")
        else:
            section.relation(eq(torque_symbol(ta.train.ground), -checked), "Eq. 1.25",
                             _reaction(ta.train))
        if tr.sum_zero is False and checked == 0:
            section.prose("(The analysis flagged Sum T = 0 as not verified.)")
    return section


def _reaction(train: Train) -> str:
    """Why the loaded members' torques leave the ground a reaction (Eq. 1.25): a mesh of two
    gears turning on the ground (their axes apart), or a member joined to the ground."""
    groups = train.rigid_groups()
    ground = groups.get(train.ground, train.ground)
    group = {b: groups.get(b, b) for b in train.bodies}
    on_ground = {group.get(j.body, j.body) for j in train.joints if j.kind is JointKind.REVOLUTE
                 and group.get(j.base, j.base) == ground and group.get(j.body, j.body) != ground}
    apart = any(m.carrier is None and m.a in train.gears and m.b in train.gears
                and {group[train.body_of(m.a)], group[train.body_of(m.b)]} <= on_ground
                for m in train.meshes)
    geared = {g.body for g in train.gears.values()}
    joined = [b for b in train.bodies if b != train.ground and b in geared and group[b] == ground]
    held = (f"{names(joined)} {'is' if len(joined) == 1 else 'are'} joined to {code(train.ground)}"
            if joined else "")
    if apart and joined:
        why = f" (the axes are not all coaxial, and {held})"
    elif apart:
        why = " (the axes are not all coaxial)"
    elif joined:   # coaxial: the reaction reaches the ground through the joined member
        return (f"the members' torques do not cancel: {held}, which takes the reaction through "
                f"{'it' if len(joined) == 1 else 'them'}, so that Sum T = 0")
    else:
        why = ""
    return f"the members' torques do not cancel{why}: {code(train.ground)} takes the reaction, so that Sum T = 0"


def _proportional(a: sympy.Expr, b: sympy.Expr) -> bool:
    """Whether a = k b with k free of torques (then the relation is Sum T = 0 again)."""
    if b == 0:
        return a == 0
    k = sympy.cancel(a / b)
    return not any(s.name.startswith("T_") for s in k.free_symbols)


def pitch_point_section(ta: TrainAnalysis) -> Section:
    """The pitch-point velocity route (Eq. 1.20-1.22), beside the Willis route."""
    section = Section("Pitch-point velocities", key="pitch-points")
    if not ta.pitch_points:
        return section
    section.prose("The same closure by instant centres: a mesh's pitch point has one "
                  "velocity whether it is seen from gear a or from gear b (Eq. 1.20-1.22); "
                  "equating the two gives each Willis relation of the closure section.")
    v = sympy.Symbol("V")
    for p in ta.pitch_points:
        unit = "mm" if getattr(p, "unit", "m") == "m" else "module units"
        point = getattr(p, "point", None)
        length = (lambda x: _mm(ta, x)) if unit == "mm" else (lambda x: plain_text(ta.exact(x)))
        where = (f"at {length(p.radius)} {unit} from the main axis" if point is None else
                 f"at ({length(point[0])}, {length(point[1])}) {unit}, normal to its line "
                 "of centres")
        section.relation(eq(v, rounded(p.velocity)), p.equation,
                         f"pitch point of {code(p.mesh)} {where}, from gear a")
        section.relation(eq(v, rounded(p.velocity_b)), p.equation, "the same point from gear b")
        section.relation(eq(rounded(p.velocity - p.velocity_b), 0), p.equation, "closure")
    return section


def instant_center_section(ta: TrainAnalysis) -> Section:
    """Primary and secondary (Aronhold-Kennedy) instant centres."""
    section = Section("Instant centres", key="instant-centers")
    if not ta.instant_centers:
        return section
    rows = [(f"{code(c.bodies[0])}, {code(c.bodies[1])}", c.kind, code(c.relative_to),
             _position(ta, c), c.source, c.equation)
            for c in ta.instant_centers]
    along = all(c.position is not None or getattr(c, "point", None) is None
                for c in ta.instant_centers)
    unit = "mm" if all(c.unit == "m" for c in ta.instant_centers) else "module"
    what = "position" if along else "point (x, y)"
    if not along:
        section.prose("The axes are not on one line: each centre is a point (x, y) in the "
                      f"frame of {code(ta.train.ground)}, each secondary one on the lines "
                      "of the two pairs of primary centres it comes from (Eq. 1.3).")
    section.table(("bodies", "kind", "in the frame of", f"{what} ({unit})", "from",
                   "equation"), rows)
    return section


def _mm(ta: TrainAnalysis, metres: sympy.Expr) -> str:
    """A length for prose: `Ns = 30 mm` style, bound params substituted (6 digits where a
    shifted pair's a_w, a Float, places it)."""
    if as_expr(metres).has(sympy.Float):
        return plain_text(rounded(sympy.expand(ta.exact(metres) * 1000)))
    symbolic, bound = to_mm(metres), to_mm(ta.exact(metres))
    if vanishes(symbolic - bound):
        return plain_text(bound)
    return f"{plain_text(symbolic)} = {plain_text(bound)}"


def _position(ta: TrainAnalysis, centre: InstantCenter) -> object:
    """An instant centre's coordinate (or point) in mm, or in module units, with the params
    bound ("at infinity" when it has none)."""
    def length(value: sympy.Expr) -> sympy.Expr:
        value = ta.exact(value)
        if value.has(sympy.Float):   # a shifted pair's a_w (Eq. 1.5 with E = a_w): 6 digits
            return rounded(sympy.expand(value * 1000 if centre.unit == "m" else value))
        return sympy.factor(sympy.cancel(to_mm(value) if centre.unit == "m" else value))

    point = getattr(centre, "point", None)
    if centre.position is not None:
        return length(centre.position)
    if point is None:
        return "at infinity"
    return f"({plain_text(length(point[0]))}, {plain_text(length(point[1]))})"


def states_section(ta: TrainAnalysis) -> Section:
    """Each state: the engaged shift elements, the mobility left, the ratio."""
    section = Section("States", key="states")
    if not ta.states:
        return section
    rows = []
    for st in ta.states:
        r = st.ratio
        rows.append((code(st.name), names(st.engaged), st.mobility, _question(ta, st),
                     r.g if r else None, numeric(r.g) if r else None,
                     r.i if r and r.i is not None else None,
                     numeric(r.i) if r and r.i is not None else None))
    section.table(("state", "engaged", "mobility", "path", "g", "g (float)", "i", "i (float)"),
                  rows)
    elements = ta.train.shift_elements
    seen: set[str] = set()
    for st in ta.states:
        if st.name in seen:   # asked by several blocks: its elements are stated once
            continue
        seen.add(st.name)
        for name in st.engaged:
            element = elements.get(name)
            if element is None:
                continue
            brake = element.kind is ShiftKind.BRAKE or element.b == ta.train.ground
            other = sympy.Integer(0) if brake else speed_symbol(_body(ta, element.b))
            section.relation(eq(speed_symbol(_body(ta, element.a)), other), None,
                             f"state {code(st.name)}: {element.kind.value} {code(name)} engaged",
                             [element.span])
    for st in ta.states:
        if st.ratio is not None:
            continue
        where = f"State {code(st.name)}{_block(ta, st.block)}"
        if st.inputs:
            section.prose(f"{where}: " + {
                "inputs": f"{code(st.output)} follows {names(st.inputs)} together (mobility "
                          f"{st.mobility}, one input per freedom): no single ratio; `drive` "
                          f"lines on the inputs give every speed.",
                "locks": f"mobility {st.mobility}, fewer freedoms than the inputs "
                         f"{names(st.inputs)}: no ratio.",
                "free": f"mobility {st.mobility}: the inputs {names(st.inputs)} do not fix "
                        f"{code(st.output)}: no ratio."}[st.verdict])
        elif st.mobility < 1:
            section.prose(f"{where} locks the train (mobility {st.mobility}): no ratio.")
        elif getattr(st, "verdict", "") == "locks":
            section.prose(f"{where} leaves {code(st.input)} nothing to turn: no ratio.")
        elif st.input is not None:
            section.prose(f"{where}: {code(st.output)} does not follow {code(st.input)} alone "
                          f"(mobility {st.mobility}): no ratio.")
        elif st.mobility > 1:
            section.prose(f"{where} leaves the train free (mobility {st.mobility}): no ratio.")
        else:
            section.prose(f"{where}: no `analyze` block asks for its ratio.")
    return section


def _block(ta: TrainAnalysis, index: int | None) -> str:
    """` (block 2)` when the train has several `analyze` blocks, else nothing."""
    return f" (block {index})" if index is not None and len(ta.train.analyses) > 1 else ""


def _question(ta: TrainAnalysis, st: StateResult) -> str:
    """The path a state's ratio is about: input -> output, held members, asking block."""
    if st.input is None and st.ratio is None and not st.inputs:
        return "-"
    r = st.ratio
    input, output = (r.input, r.output) if r else (st.input, st.output)
    held = f", {names(st.held)} held" if st.held else ""
    given = " + ".join(code(i) for i in st.inputs) if st.inputs else code(input)
    return f"{given} -> {code(output)}{held}{_block(ta, st.block)}"


def _body(ta: TrainAnalysis, name: str) -> str:
    """The body a member name stands for (a gear's name gives its body)."""
    try:
        return ta.train.body_of(name)
    except KeyError:
        return name


def _shown(value: sympy.Expr | None) -> object:
    """An exact value as a cell: a rational of few digits stays exact (5/17, -136), anything
    else a float; a pound-force's exact factor in lbf*ft or hp makes rationals of 30 digits
    (3389544870828501/250000000000000 N*m) that only a float makes readable."""
    if value is None:
        return None
    value = sympy.nsimplify(value) if isinstance(value, sympy.Float) else as_expr(value)
    if value.is_Rational and abs(value.q) < 10 ** 6:
        return value
    number = numeric(value)
    return number if number is not None else value


def drives_section(ta: TrainAnalysis) -> Section:
    """Speed (rpm), torque (N*m) and power (W) of every body under the drives."""
    section = Section("Drives", key="drives")
    if not ta.motions:
        return section
    section.prose("The `drive` conditions propagated to every body; positive power flows "
                  "into the train at that member." + (
                      " These are the lossless (ideal) figures, as `require torque(B)` and "
                      "`power(B)` read them; the Efficiency section gives the loads with the "
                      "mesh losses." if ta.efficiency else ""))
    racks = {name for name, body in ta.train.bodies.items() if body.kind is BodyKind.RACK}
    cases: dict[tuple, list] = {}
    for m in ta.motions:
        cases.setdefault((getattr(m, "block", None), getattr(m, "state", None)), []).append(m)
    for (index, state), moving in cases.items():
        columns = [(name, head) for name, head in
                   (("speed", "speed (rpm)"), ("torque", "torque (N*m)"), ("power", "power (W)"))
                   if asked(ta, name, None if index is None else (index,))]
        rows = []
        for m in moving:
            rack = base_body(m.body) in racks
            speed = None if m.speed is None else (m.speed if rack else to_rpm(m.speed))
            cells = {"speed": _shown(speed), "torque": _shown(m.torque), "power": _shown(m.power)}
            rows.append((code(m.body) + (" (rack: m/s, N)" if rack else ""),
                         *(cells[name] for name, _ in columns)))
        if columns:
            section.table(("body", *(head for _, head in columns)), rows,
                          _drives_caption(ta, index, state) if len(cases) > 1 else None)
    if len(section.steps) == 1:   # no block asked for a column: only the prose is left
        section.steps.clear()
    return section


def _drives_caption(ta: TrainAnalysis, index: int | None, state: str | None) -> str:
    """Which block (and state) a drive table belongs to."""
    block = ta.train.analyses[index - 1] if index and index <= len(ta.train.analyses) else None
    where = f"block {index}" if index else "drives"
    if block is not None:
        where += ": " + ", ".join(f"{code(d.body)} driven" for d in block.drives)
    return where + (f", state {code(state)}" if state else "")


__all__ = ["speed_table_section", "torque_section", "pitch_point_section",
           "instant_center_section", "states_section", "drives_section", "speed_symbol"]
