"""Power through each mesh and circulating power (seed §1.17.3, Eq. 1.29-1.32).

The meshes' tooth loads are the Lagrange multipliers of the velocity constraints: with one
Willis row R_m(w) = N_a (w_a - w_c) -/+ N_b (w_b - w_c) = 0 per mesh (Eq. 1.20-1.23), the
external torques balance as T = J^T lambda (virtual work, Eq. 1.24-1.26), and mesh m acts
on body X with the torque -lambda_m dR_m/dw_X. Its power is that torque times the body's
speed: absolute (ground frame) on a gear whose axis is fixed, and relative to the carrier
(the rolling power that sets the mesh losses) on either gear. Identical planets stay one
body here, so each figure is the total over the `x n` copies.

Two figures of gearlang's own measure how much power circulates, for any train: the
largest |mesh power| in the ground frame over the input power (P_max/P_in), and the
largest rolling power over it (P_roll/P_in, what the mesh losses act on). The seed's
Eq. 1.32 P_c is another quantity, defined in the setting of Fig. 1.40 (one sun and one
arm, two rings on one planet cluster, ring 1 held, the sun driving ring 2): the power
through the second EGT's sun over the input power. It is reported beside them in that
setting only. Its printed form squares the bracket by a slip: with T_o = -T_i/G (Eq.
1.30, sign restored) and T_s2 = T_o/(1 + 2 N_p2/N_s) (Eq. 1.31), P_c = T_s2 w_s/(T_i w_i)
= [(1 + N_p2/N_s)/(1 + N_p1/N_s) - 1]^-1 = (N_s + N_p1)/(N_p2 - N_p1); with the coaxial
planets N_p = (N_r - N_s)/2 of each ring, (N_s + N_r1)/(N_r2 - N_r1).
"""

from __future__ import annotations

from dataclasses import field, replace
from fractions import Fraction
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Sequence

import sympy

from gearlang.analysis.constraints.planet_sets import JoinGroups
from gearlang.analysis.kinematics.statics import echelon, rational, rational_rows
from gearlang.diagnostics import Diagnostic, note
from gearlang.model import Analysis, JointKind, Mesh, MeshKind, ShiftKind, Train
from gearlang.model.bindings import value_example
from gearlang.exact import as_expr
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
SYMBOLIC_LIMIT = 6
FREE_TEETH = "meshes with free tooth counts"
"""Meshes with free tooth counts beyond which the symbolic solve swells (then: skipped)."""


# ---------------------------------------------------------------- plain maths

def mesh_speeds(rows: Sequence[Mapping[str, Expr]], variables: Sequence[str],
                driver: str, speed: Expr) -> dict[str, Expr] | None:
    """Speeds satisfying every row with `driver` at `speed`; None unless exactly 1 dof."""
    exact = rational_rows([[row.get(v, 0) for v in variables] for row in rows] + [[speed]])
    if exact is not None:   # rational rows: the same nullspace in Fractions (its scale cancels)
        matrix, speed_q = exact[:-1], exact[-1][0]
        pivots = echelon(matrix, len(variables))
        if len(variables) - len(pivots) != 1:
            return None
        free = next(i for i in range(len(variables)) if i not in pivots)
        vector = [Fraction(0)] * len(variables)
        vector[free] = Fraction(1)
        for row, column in zip(matrix, pivots):
            vector[column] = -row[free]
        k = variables.index(driver)
        if vector[k] == 0:
            return None
        return {v: rational(vector[i] / vector[k] * speed_q) for i, v in enumerate(variables)}
    matrix = sympy.Matrix([[row.get(v, 0) for v in variables] for row in rows]) if rows else \
        sympy.zeros(0, len(variables))
    basis = matrix.nullspace() if rows else [sympy.eye(len(variables))[:, i] for i in range(len(variables))]
    if len(basis) != 1:
        return None
    vector = basis[0]
    k = variables.index(driver)
    if vector[k] == 0:
        return None
    return {v: sympy.cancel(vector[i] * speed / vector[k]) for i, v in enumerate(variables)}


def mesh_loads(rows: Sequence[Mapping[str, Expr]], variables: Sequence[str],
               external: Mapping[str, Expr], unknown: Sequence[str]
               ) -> tuple[list[Expr], dict[str, Expr], bool] | None:
    """Multipliers lambda, the unknown external torques from T = J^T lambda, and whether
    the split was statically indeterminate (parallel paths, e.g. planets declared one by
    one): then the least-norm loads are taken, which share equally between identical paths.

    `external` gives known torques (others zero); `unknown` names bodies whose torque is a
    reaction or an output load. A body in both (the input clutched to the output, a direct
    gear) carries the sum: its known torque plus the unknown one.
    """
    if len(set(unknown)) == len(unknown) and (rows or unknown):
        exact = rational_rows([[row.get(v, 0) for row in rows] + [-int(v == u) for u in unknown]
                               + [external.get(v, 0)] for v in variables])
        if exact is not None:   # rational: the unique solution in Fractions, else sympy's
            size = len(rows) + len(unknown)
            pivots = echelon(exact, size + 1)
            if size in pivots:
                return None   # inconsistent, as linsolve finds
            if len(pivots) == size:
                values = [rational(row[size]) for row in exact[:size]]
                return values[:len(rows)], dict(zip(unknown, values[len(rows):])), False
    lambdas = sympy.symbols(f"lambda0:{len(rows)}")
    reactions = {v: sympy.Symbol(f"T_{i}") for i, v in enumerate(unknown)}
    equations = []
    for v in variables:
        load = reactions.get(v, 0) + external.get(v, 0)
        equations.append(sympy.Add(*[lam * row.get(v, 0) for lam, row in zip(lambdas, rows)]) - load)
    unknowns = list(lambdas) + list(reactions.values())
    solutions = sympy.linsolve(equations, unknowns)
    if not solutions:
        return None
    (solution,) = list(solutions)
    params = sorted((s for s in sympy.Tuple(*solution).free_symbols if s in unknowns), key=str)
    base = [as_expr(x).subs({p: 0 for p in params}) for x in solution]
    if params:  # least-norm tooth loads: identical paths share equally
        directions = sympy.Matrix([[sympy.diff(x, p) for p in params] for x in solution[:len(rows)]])
        lam0 = sympy.Matrix(base[:len(rows)])
        shift = (directions.T * directions).solve(-directions.T * lam0)
        lam = lam0 + directions * shift
        base = list(lam) + base[len(rows):]
    values = [sympy.cancel(x) for x in base]
    return values[:len(rows)], {v: values[len(rows) + i] for i, v in enumerate(unknown)}, bool(params)


# ---------------------------------------------------------------- results

@dataclass(frozen=True)
class MeshPower:
    """One mesh's load and power (totals over identical planets)."""

    mesh: str
    carrier: str
    torque_a: Expr
    """Torque the mesh puts on gear a's body (N*m)."""
    torque_b: Expr
    relative_speed: Expr
    """w_a - w_carrier (rad/s)."""
    rolling_power: Expr
    """Power a hands to b in the carrier's frame (W): sets the mesh loss."""
    absolute_power: Expr | None
    """Power a hands to b in the ground frame (W), where a gear's axis is fixed (`_absolute`)."""

    def to_json(self) -> dict[str, object]:
        def fmt(x: Expr | None) -> object:
            return None if x is None else {"exact": str(x), "float": float(x) if x.is_number else None}
        return {"mesh": self.mesh, "carrier": self.carrier, "torque_a": fmt(self.torque_a),
                "torque_b": fmt(self.torque_b), "relative_speed": fmt(self.relative_speed),
                "rolling_power": fmt(self.rolling_power), "absolute_power": fmt(self.absolute_power)}


@dataclass(frozen=True)
class PowerFlow:
    """Mesh powers of one input/output configuration of a train (Eq. 1.29-1.32)."""

    train: str
    input: str
    output: str
    held: tuple[str, ...]
    g: Expr
    """w_out / w_in (Eq. 1.1; Eq. 1.29's G for a Fergusson train)."""
    input_speed: Expr
    input_torque: Expr
    output_torque: Expr
    """External torque on the output: -T_in / g (Eq. 1.30 with its sign)."""
    input_power: Expr
    meshes: tuple[MeshPower, ...]
    circulating_ratio: Expr
    """P_max/P_in: max |absolute mesh power| / |input power| (gearlang's measure)."""
    rolling_ratio: Expr
    """P_roll/P_in: max |rolling power| / |input power|: the share the mesh losses act on."""
    notes: tuple[str, ...] = field(default=())
    fergusson_pc: Expr | None = None
    """Eq. 1.32's P_c = (N_s + N_p1)/(N_p2 - N_p1) in the seed's setting (Fig. 1.40), else None."""
    fergusson_teeth: tuple[str, str, str] | None = None
    """(sun, ring 1 held, ring 2 driven): the gears Eq. 1.32 was evaluated with."""
    block: int = 0
    """The `analyze` block (1-based) this flow answers; 0 when not from a block."""
    state: str | None = None
    """The state of the block engaged, if any."""

    @property
    def worst_ratio(self) -> Expr:
        """max(P_max/P_in, P_roll/P_in): what the `circulating-power` note reports and the
        `circulating_power` measure reads (the most power one mesh carries, either frame)."""
        return sympy.Max(self.circulating_ratio, self.rolling_ratio)

    def to_json(self) -> dict[str, object]:
        def fmt(x: Expr) -> object:
            return {"exact": str(x), "float": float(x) if x.is_number else None}
        return {"train": self.train, "block": self.block, "state": self.state,
                "input": self.input, "output": self.output,
                "held": list(self.held), "g": fmt(self.g), "input_power": fmt(self.input_power),
                "output_torque": fmt(self.output_torque), "meshes": [m.to_json() for m in self.meshes],
                "circulating_ratio": fmt(self.circulating_ratio),
                "rolling_ratio": fmt(self.rolling_ratio),
                "fergusson_P_c": None if self.fergusson_pc is None else fmt(self.fergusson_pc),
                "notes": list(self.notes)}

    def rows(self) -> list[tuple[str, str, str, str]]:
        """(mesh, carrier, rolling power, absolute power) for a report table."""
        def s(x: Expr | None) -> str:
            return "-" if x is None else sympy.sstr(x)
        return [("mesh", "carrier", "rolling power", "absolute power")] + [
            (m.mesh, m.carrier, s(m.rolling_power), s(m.absolute_power)) for m in self.meshes]


# ---------------------------------------------------------------- model -> rows

def axis_bases(train: Train, groups: JoinGroups) -> dict[str, str]:
    """Each join group's base, the group its revolute turns on (Eq. 1.20-1.23's carrier
    frames). The ground's is itself: a member joined to the ground alone (`join r1, case`,
    no `revolute`) has its axis fixed there, as a held one does (kinematics' find_carrier)."""
    ground = groups.find(train.ground)
    base: dict[str, str] = {ground: ground}
    for joint in train.joints:
        if joint.kind is JointKind.REVOLUTE:
            base.setdefault(groups.find(joint.body), groups.find(joint.base))
    return base


def willis_carrier(base: Mapping[str, str], a: str, b: str) -> str | None:
    """The body both axes are fixed in: a common base, or the planet's own carrier."""
    ba, bb = base.get(a), base.get(b)
    if ba is not None and ba == bb:
        return ba
    if bb is not None and base.get(bb) == ba:
        return bb
    if ba is not None and base.get(ba) == bb:
        return ba
    return None


def carrier_name(train: Train, groups: JoinGroups, mesh: Mesh, carrier: str) -> str:
    """The spec's name for a mesh's carrier group: the body a gear of the mesh turns on (the
    planet's `c1`, not `ss` that a clutch merged it with); a held carrier keeps its name."""
    if mesh.carrier:
        return mesh.carrier
    own = {groups.find(train.body_of(g)) for g in (mesh.a, mesh.b)}
    bases = [j.base for j in train.joints if j.kind is JointKind.REVOLUTE
             and groups.find(j.body) in own and groups.find(j.base) == carrier]
    named = [b for b in bases if b != train.ground] or bases
    if named:
        return named[0]
    return train.ground if carrier == groups.find(train.ground) else carrier


class _System:
    """Willis rows of the unexpanded train, with held members and clutches merged."""

    def __init__(self, train: Train, held: Iterable[str], engaged: Iterable[str], bound: Train | None = None):
        bound = train.bound() if bound is None else bound
        groups = JoinGroups(train)
        for name in engaged:
            element = train.shift_elements.get(name)
            if element is not None:
                groups.union(element.a, element.b)
        for name in held:
            groups.union(train.body_of(name) if name in train.gears else name, train.ground)
        self.ground = groups.find(train.ground)
        self.groups = groups
        self.base = axis_bases(train, groups)
        self.rows: list[dict[str, Expr]] = []
        self.full: list[dict[str, Expr]] = []  # the same rows with the ground's coefficient kept
        self.meshes: list[tuple[str, str, str, str, str]] = []  # (mesh, body a, body b, carrier, its name)
        self.skipped: list[str] = []
        for mesh in bound.meshes:
            ga, gb = bound.gears.get(mesh.a), bound.gears.get(mesh.b)
            if ga is None or gb is None or mesh.kind not in (MeshKind.EXTERNAL, MeshKind.INTERNAL) \
                    or mesh.transmission is not None or ga.teeth is None or gb.teeth is None:
                self.skipped.append(mesh.name)
                continue
            a, b = groups.find(ga.body), groups.find(gb.body)
            carrier = groups.find(mesh.carrier) if mesh.carrier else willis_carrier(self.base, a, b)
            if carrier is None:
                self.skipped.append(mesh.name)
                continue
            sign = -1 if mesh.kind is MeshKind.INTERNAL else 1
            full: dict[str, Expr] = {}
            for body, coefficient in ((a, ga.teeth), (b, sign * gb.teeth),
                                      (carrier, -(ga.teeth + sign * gb.teeth))):
                full[body] = full.get(body, 0) + coefficient
            self.full.append(full)
            self.rows.append({k: v for k, v in full.items() if k != self.ground})
            self.meshes.append((mesh.name, a, b, carrier, carrier_name(train, groups, mesh, carrier)))
        self.variables = sorted({v for row in self.rows for v in row})

    def fixed_axis(self, body: str) -> bool:
        return self.base.get(body) == self.ground

    def speed(self, speeds: Mapping[str, Expr], body: str) -> Expr:
        return sympy.Integer(0) if body == self.ground else speeds.get(body, sympy.Integer(0))


def _flow(train: Train, analysis: Analysis, state: str | None,
          bound: Train | None = None) -> tuple[PowerFlow | None, str | None]:
    if len(analysis.inputs) != 1 or len(analysis.outputs) != 1:
        return None, "needs one input and one output"
    engaged: tuple[str, ...] = ()
    if state is not None:
        engaged = next((s.engaged for s in train.states if s.name == state), ())
    brakes = [train.shift_elements[e].a for e in engaged
              if e in train.shift_elements and train.shift_elements[e].kind is ShiftKind.BRAKE]
    clutches = [e for e in engaged if e in train.shift_elements
                and train.shift_elements[e].kind is ShiftKind.CLUTCH]
    held = tuple(analysis.held) + tuple(brakes)
    system = _System(train, held, clutches, bound)
    free = [as_expr(c) for row in system.rows for c in row.values() if not as_expr(c).is_number]
    if free and any(not c.is_polynomial() or sympy.Poly(c).total_degree() > 1 for c in free):
        return None, f"{FREE_TEETH} not linear in the params would swell the exact solve"
    if free and len(system.rows) > SYMBOLIC_LIMIT:
        return None, f"{len(system.rows)} {FREE_TEETH} are too many to solve symbolically"
    find = system.groups.find
    source, sink = find(analysis.inputs[0]), find(analysis.outputs[0])
    if source not in system.variables or sink not in system.variables:
        return None, "the input or output is not geared to the meshes"
    drive = next((d for d in analysis.drives if d.body == analysis.inputs[0]), None)
    speed = train.bind(drive.speed) if drive is not None and drive.speed is not None else sympy.Integer(1)
    torque = train.bind(drive.torque) if drive is not None and drive.torque is not None else sympy.Integer(1)
    speeds = mesh_speeds(system.rows, system.variables, source, speed)
    if speeds is None:
        return None, "the train is not 1-dof with those members held"
    reactions = [sink] + [v for v in system.variables if v in {find(h) for h in held}]
    loads = mesh_loads(system.rows, system.variables, {source: torque}, reactions)
    if loads is None:
        return None, "the torques cannot balance"
    lambdas, found, indeterminate = loads
    meshes = []
    for (name, a, b, carrier, shown), row, lam in zip(system.meshes, system.full, lambdas):
        torque_a, torque_b = sympy.cancel(-lam * row.get(a, 0)), sympy.cancel(-lam * row.get(b, 0))
        if a == b:
            torque_a = torque_b = sympy.Integer(0)
        wc = system.speed(speeds, carrier)
        relative = sympy.cancel(system.speed(speeds, a) - wc)
        rolling = sympy.cancel(-torque_a * relative)
        given = sympy.cancel(-torque_a * system.speed(speeds, a)) \
            if system.fixed_axis(a) or a == system.ground else None
        taken = sympy.cancel(torque_b * system.speed(speeds, b)) \
            if system.fixed_axis(b) or b == system.ground else None
        absolute = _absolute(given, taken)
        meshes.append(MeshPower(name, shown, torque_a, torque_b, relative, rolling, absolute))
    power_in = sympy.cancel(speed * torque)
    g = sympy.cancel(speeds[sink] / speed)

    def ratio(values: list[Expr]) -> Expr:
        if not values or power_in == 0:
            return sympy.Integer(0)
        if power_in.is_Rational and all(v.is_Rational for v in values):   # what simplify gives
            return max(abs(v) for v in values) / abs(power_in)
        return sympy.simplify(sympy.Max(*[sympy.Abs(v) for v in values]) / sympy.Abs(power_in))

    notes = tuple(f"mesh `{m}` is not part of the power analysis" for m in system.skipped)
    if indeterminate:
        notes += ("parallel paths make the mesh loads statically indeterminate: the "
                  "least-norm split is shown (identical paths share equally)",)
    setting = _fergusson_setting(train, analysis.inputs[0], analysis.outputs[0], held)
    pc = None
    if setting is not None:
        sun, ring1, ring2 = (train.bind(train.gears[g].teeth) for g in setting)
        assert sun is not None and ring1 is not None and ring2 is not None   # find_clusters: toothed gears only
        pc = sympy.cancel((sun + ring1) / (ring2 - ring1)) if ring2 != ring1 else None
    return PowerFlow(train.name, analysis.inputs[0], analysis.outputs[0], held, g, speed, torque,
                     found[sink], power_in, tuple(meshes),
                     ratio([m.absolute_power for m in meshes if m.absolute_power is not None]),
                     ratio([m.rolling_power for m in meshes]), notes, pc,
                     setting if pc is not None else None), None


def _absolute(given: Expr | None, taken: Expr | None) -> Expr | None:
    """The mesh's power in the ground frame: what a fixed-axis gear a gives it, or what a
    fixed-axis gear b takes from it. With both axes fixed the two differ only while the
    Willis carrier turns (a strain wave's wave generator does work on the mesh): then the
    larger, so the figure does not depend on which gear the `mesh` line names first."""
    if given is None or taken is None:
        return given if taken is None else taken
    if given == taken or taken == 0:
        return given
    if given == 0:
        return taken
    if given.is_number and taken.is_number:
        return given if bool(abs(given) >= abs(taken)) else taken
    return given   # symbolic teeth: a's, as the `mesh` line orders them (docs/json.md)


def _fergusson_setting(train: Train, source: str, sink: str,
                       held: Sequence[str]) -> tuple[str, str, str] | None:
    """(sun, held ring, driven ring) when the flow is seed Fig. 1.40's: on one carrier, one
    sun (the input) and two rings (one held, one the output), every planet gear that meshes
    a ring also meshing the sun (one planet on both rings, or one planet per ring); stepped
    planets are another train."""
    from gearlang.analysis.constraints.planet_sets import find_clusters

    find = JoinGroups(train).find

    def group(name: str) -> str:
        return find(train.body_of(name) if name in train.gears else name)

    held_groups = {group(h) for h in held}
    by_carrier: dict[str, list] = {}
    for cluster in find_clusters(train):
        by_carrier.setdefault(cluster.carrier, []).append(cluster)
    for carrier, clusters in by_carrier.items():
        central = [cm for cluster in clusters for cm in cluster.central]
        if any(len(cluster.bodies) != 1 or cluster.inner for cluster in clusters) \
                or group(carrier) in held_groups | {group(source), group(sink)}:
            continue
        suns = list(dict.fromkeys(cm.central_gear for cm in central if not cm.internal))
        rings = list(dict.fromkeys(cm.central_gear for cm in central if cm.internal))
        on_sun = {cm.planet_gear for cm in central if not cm.internal}
        if len(suns) != 1 or len(rings) != 2 or group(suns[0]) != group(source) \
                or any(cm.planet_gear not in on_sun for cm in central if cm.internal):
            continue
        driven = [r for r in rings if group(r) == group(sink)]
        fixed = [r for r in rings if group(r) in held_groups]
        if driven and fixed and driven != fixed:
            return suns[0], fixed[0], driven[0]
    return None


def _shares_a_moving_carrier(train: Train, bound: Train) -> bool:
    system = _System(train, (), (), bound)
    return any(carrier != system.ground for _, _, _, carrier, _ in system.meshes)


def circulating_power(train: Train, analysis: Any = None) -> tuple[list[PowerFlow], list[Diagnostic]]:
    """Mesh powers for each `analyze` block of a train with a moving carrier (Eq. 1.29-1.32).

    `analysis` (the kinematics TrainAnalysis) is accepted for the api's sake; the mesh loads
    need the unexpanded Willis rows, which are built here from the model. A train with free
    tooth counts and more than SYMBOLIC_LIMIT meshes, or teeth not linear in the params, is
    skipped (the exact solve swells);
    bound teeth are solved exactly at any size.
    """
    bound = train.bound()   # one substitution for every block and state
    if not _shares_a_moving_carrier(train, bound):
        return [], []
    flows: list[PowerFlow] = []
    diagnostics: list[Diagnostic] = []
    for index, block in enumerate(train.analyses, 1):
        states: Sequence[str | None] = train.states_of(block) or [None]
        for state in states:
            flow, why = _flow(train, block, state, bound)
            flow = replace(flow, block=index, state=state) if flow is not None else None
            if flow is None:
                # said, not silently left out: free teeth always, the rest when `tables` asks
                if why is not None and (FREE_TEETH in why or "power" in block.tables):
                    diagnostics.append(_no_mesh_powers(block, why, value_example(train)))
                continue
            flows.append(flow)
            worst = _worst(flow)
            if worst is not None:
                diagnostics.append(worst_note(flow, worst, block))
    return flows, diagnostics


def _no_mesh_powers(block: Analysis, why: str, example: str = "`param NAME = 30`") -> Diagnostic:
    """Why a block's mesh powers (Eq. 1.29-1.32) are not given, with what would give them."""
    first = (", ".join(f"`{b}`" for b in block.inputs) + " -> " + ", ".join(f"`{b}`" for b in block.outputs)
             if block.inputs and block.outputs else "this block")
    if FREE_TEETH in why:
        help_line = f"give the tooth-count params values, e.g. {example}"
    elif why.startswith("needs one input"):
        help_line = (f"ask for the power flow in a block of one input and one output, e.g. "
                     f"`output {block.outputs[0]}`" if block.outputs else "name one input and one output")
    elif "not geared" in why:
        help_line = ("the flow follows spur, helical and internal meshes only: choose an input and "
                     "an output that carry such meshes")
    elif "1-dof" in why:
        help_line = "hold members until one freedom is left, or give one input per freedom"
    else:
        help_line = "check the held members: the output's reaction must balance the input torque"
    return note("no-mesh-powers", f"no mesh powers for {first}: {why}", block.span, help=help_line)


def _worst(flow: PowerFlow) -> tuple[MeshPower, str, Expr] | None:
    """The mesh with the most power, when it exceeds the input power."""
    best: tuple[MeshPower, str, Expr] | None = None
    for mesh in flow.meshes:
        for kind, value in (("absolute", mesh.absolute_power), ("rolling", mesh.rolling_power)):
            if value is None or flow.input_power == 0:
                continue
            share = value / flow.input_power
            share = abs(share) if share.is_Rational else sympy.Abs(share)   # abs: the same, sooner
            if share.is_number and share > 1 and (best is None or share > best[2]):
                best = (mesh, kind, share)
    return best


def worst_note(flow: PowerFlow, worst: tuple[MeshPower, str, Expr], block: Analysis) -> Diagnostic:
    mesh, kind, share = worst
    frame = "in the ground frame" if kind == "absolute" else f"relative to `{mesh.carrier}`"
    return note("circulating-power",
                f"`{mesh.mesh}` carries {float(share):.4g} times the input power {frame}",
                block.span, label="power circulates inside the train",
                notes=(f"P_max/P_in = {float(flow.circulating_ratio):.4g} (ground frame), "
                       f"P_roll/P_in = {float(flow.rolling_ratio):.4g} (rolling, seed §1.17.3)",),
                help="mesh losses scale with the rolling power: expect a lower efficiency than "
                     "the input power suggests")
