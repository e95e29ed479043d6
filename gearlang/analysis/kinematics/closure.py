"""Closure: one pitch-point (Willis) equation per mesh, solved by elimination along the graph.

Each mesh a--b with carrier c gives (Eq. 1.3-1.5, 1.20-1.23)

    N_a (w_a - w_c) = -N_b (w_b - w_c)     external (and crossed) meshes
    N_a (w_a - w_c) = +N_b (w_b - w_c)     internal meshes

which with c = ground is the plain fixed-axis relation w_b/w_a = -/+ N_a/N_b (Eq. 1.1).
A rack's unknown is its linear speed relative to its prismatic base:
v_rack = r_pitch (w_gear - w_c), r_pitch the pinion's transverse pitch radius
m_n N/(2 cos beta) (the rack's positive sense is the way its pitch line moves
when the pinion turns positively). Bevel meshes: on a fixed carrier each speed is taken
about its gear's axis pointing away from the cone apex, so the pair acts like an external
one; on a moving carrier (a differential) the side gears face each other across the
pinion, so the first bevel mesh of a pinion takes the external sign and each later one the
internal sign; so does a later bevel mesh on fixed axes whose gear shares an axis with an
earlier one's across the same pinion (a reverser; senses.py, which also gives a rack's
sense for pinions on either side of it). A noncircular mesh's g is written at its driving gear's angle in the
carrier, v_<body> (kinematics/angles.py), so the speeds are those of an instant. Joins and
engaged clutches equate speeds; brakes, held members and the ground are zero (merged
before elimination).

The elimination walks the equations: an equation with one unknown body is solved for it;
when none has, a main member's speed becomes a free unknown; an equation with no unknown
left is a residual, either zero (a redundant constraint: an extra planet) or a relation
among the free speeds that eliminates the latest free one. Each step touches only the
bodies that use the eliminated speed, so n stacked planetaries close in near-linear time
(benchmarks/closure.py), where one global `linsolve` does not.
"""

from __future__ import annotations

from collections import defaultdict, deque
from fractions import Fraction
from functools import cached_property
from typing import TYPE_CHECKING, Iterable, Mapping

import sympy

from gearlang.analysis.kinematics.angles import angle_symbol, stage_g
from gearlang.analysis.kinematics.coefficients import Atom, as_sympy, is_number, linear, to_atom
from gearlang.analysis.deadline import check as check_deadline
from gearlang.analysis.kinematics.graph import MechanismGraph, MeshEdge
from gearlang.analysis.kinematics.senses import facing_bevels, rack_side, tilt
from gearlang.analysis.kinematics.solutions import Form, Solution, remembered, tidy
from gearlang.analysis.result import KinematicsError, Relation, speed_symbol
from gearlang.model import GearKind, Hand, MeshKind, ShiftKind
from gearlang.exact import as_expr

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
def pitch_radius(gear) -> Expr:
    """r = m_t N / 2 (Eq. 1.5) with the transverse module m_t = m_n / cos(beta) of a helical
    gear (`module` is the normal one); in units of the module when no module is known."""
    module = gear.module if gear.module is not None else sympy.Integer(1)
    if gear.helix_angle != 0:
        module = module / sympy.cos(gear.helix_angle)
    return module * gear.teeth / 2


def mesh_row(edge: MeshEdge, ground: str, bevel_sign: int = -1, side: int = 1,
             tilted: str | None = None) -> dict[str, Expr]:
    """The coefficients of one mesh's closure equation sum(coef * w_body) = 0; `side` -1 for
    a pinion below its rack's pitch line (`rack_side`); `tilted` a bevel pinion on the
    carrier, at the shaft angle to it (senses.tilt)."""
    a, b, c = edge.a, edge.b, edge.carrier
    assert c is not None   # Closure writes no row for a mesh without a carrier
    if edge.kind is MeshKind.RACK:
        rack_first = edge.gear_a.kind is GearKind.RACK
        gear, rack, pinion = (edge.gear_b, a, b) if rack_first else (edge.gear_a, b, a)
        r = side * pitch_radius(gear)
        terms = [(rack, sympy.Integer(1)), (pinion, -r), (c, r)]
    else:
        tr = edge.mesh.transmission
        if tr is not None:  # noncircular: g_s at a's angle in the carrier (angles.py, §1.15)
            g = stage_g(tr, edge.kind, angle_symbol(a, c, ground))
            terms = [(b, sympy.Integer(1)), (a, -g), (c, g - 1)]
        else:
            na, nb = edge.gear_a.teeth, edge.gear_b.teeth
            assert na is not None and nb is not None   # Closure's _has_teeth
            s = _sign(edge, bevel_sign)
            snb = s * nb
            terms = [(a, na), (b, snb)]
            if c != ground:   # the carrier's term, written only when it is not the ground
                share = tilt(edge) if tilted else sympy.Integer(1)
                terms.append((c, -(na * (share if a == tilted else 1) + snb * (share if b == tilted else 1))))
    row: dict[str, Expr] = {}
    for body, coef in terms:
        if body == ground:
            continue
        row[body] = row[body] + coef if body in row else as_expr(coef)
    return {k: v for k, v in row.items() if v != 0}


def _sign(edge: MeshEdge, bevel_sign: int) -> int:
    """+1 when N_b enters the Willis equation as N_a does (external), -1 when opposite."""
    if edge.kind is MeshKind.INTERNAL:
        return -1
    if edge.kind is MeshKind.BEVEL:
        return -bevel_sign
    if edge.kind is MeshKind.WORM:   # g = +z1/z2 for a right hand (geometry/worm.py)
        worm = edge.gear_a if edge.gear_a.kind is GearKind.WORM else edge.gear_b
        return -1 if worm.hand is Hand.RIGHT else 1
    return 1


def linear_row(edge: MeshEdge, ground: str, bevel_sign: int = -1,
               tilted: str | None = None) -> dict[str, Atom] | None:
    """mesh_row's coefficients as atoms without sympy (Linears of the tooth counts), when
    the mesh is toothed and both counts are params or integers; None otherwise (and for a
    tilted pinion whose cos(shaft angle) is no rational)."""
    if edge.kind is MeshKind.RACK or edge.mesh.transmission is not None:
        return None
    share = tilt(edge) if tilted else sympy.Integer(1)
    if not share.is_Rational:
        return None
    na, nb = edge.gear_a.teeth, edge.gear_b.teeth
    if not all(isinstance(t, sympy.Symbol) or (isinstance(t, sympy.Basic) and t.is_Integer)
               for t in (na, nb)):
        return None
    s = _sign(edge, bevel_sign)
    terms = [(edge.a, linear([(1, na)])), (edge.b, linear([(s, nb)]))]
    assert edge.carrier is not None   # Closure writes no row for a mesh without a carrier
    if edge.carrier != ground:
        ta = Fraction(int(share.p), int(share.q)) if edge.a == tilted else 1
        tb = Fraction(int(share.p), int(share.q)) if edge.b == tilted else 1
        terms.append((edge.carrier, linear([(-ta, na), (-s * tb, nb)])))
    row: dict[str, Atom] = {}
    for body, coef in terms:
        if body != ground:
            row[body] = linear([(1, row[body]), (1, coef)]) if body in row else coef
    return {k: v for k, v in row.items() if v != 0}


def _has_teeth(edge: MeshEdge) -> bool:
    """Whether the mesh's closure can be written: tooth counts, or a transmission g(v)."""
    if edge.mesh.transmission is not None:
        return True
    if edge.kind is MeshKind.RACK:
        gear = edge.gear_b if edge.gear_a.kind is GearKind.RACK else edge.gear_a
        return gear.teeth is not None
    return edge.gear_a.teeth is not None and edge.gear_b.teeth is not None


class Closure:
    """Builds the mesh equations of a graph once and solves them for any configuration."""

    def __init__(self, graph: MechanismGraph, subs: Mapping[sympy.Symbol, Expr] | None = None):
        self.graph = graph
        self.subs = dict(subs or {})
        self.ground = graph.ground
        self._rows: list[dict[str, Expr] | None] = []
        self._atoms: list[dict[str, Atom]] = []
        """The rows as atoms for the arena (coefficients.py): rationals as Fractions,
        tooth counts as Linears; a row's sympy form is built only when asked (`rows`)."""
        self._edges: list[MeshEdge] = []
        self.angles: dict[sympy.Symbol, tuple[str, str]] = {}
        """The angle symbols of noncircular drivers -> (body, carrier) (angles.py)."""
        seen_bevel: dict[str, int] = defaultdict(int)
        facing = facing_bevels(graph)
        for edge in graph.meshes:
            if edge.carrier is None or not _has_teeth(edge):
                continue  # reported elsewhere: no carrier, or a noncircular gear without g(v)
            sign = -1
            tilted = None
            if edge.kind is MeshKind.BEVEL and edge.carrier != self.ground:
                pinion = next((x for x in (edge.a, edge.b)
                               if graph.parent.get(x, ("",))[0] == edge.carrier), edge.b)
                sign = -1 if seen_bevel[pinion] == 0 else 1
                seen_bevel[pinion] += 1
                tilted = pinion if graph.parent.get(pinion, ("",))[0] == edge.carrier else None
            elif edge in facing:
                sign = 1
            side = rack_side(graph, edge, pitch_radius) if edge.kind is MeshKind.RACK else 1
            if edge.mesh.transmission is not None:
                self.angles[angle_symbol(edge.a, edge.carrier, self.ground)] = (edge.a, edge.carrier)
            atoms = None if self.subs else linear_row(edge, self.ground, sign, tilted)
            if atoms is None:
                row = mesh_row(edge, self.ground, sign, side, tilted)
                if self.subs:
                    row = {k: as_expr(v).subs(self.subs) for k, v in row.items()}
                atoms = {k: to_atom(v) for k, v in row.items()}
                self._rows.append(row)
            else:
                self._rows.append(None)
            self._atoms.append(atoms)
            self._edges.append(edge)

    @cached_property
    def rows(self) -> list[dict[str, Expr]]:
        """Each mesh's coefficients sum(coef * w_body) = 0 as sympy (mesh_row's)."""
        return [row if row is not None else {k: as_sympy(v) for k, v in atoms.items()}
                for row, atoms in zip(self._rows, self._atoms)]

    @cached_property
    def relations(self) -> list[Relation]:
        """One Relation per row, for the report; built on first use, not by the elimination."""
        return [self._relation(edge, row) for edge, row in zip(self._edges, self.rows)]

    def _relation(self, edge: MeshEdge, row: dict[str, Expr]) -> Relation:
        expr = sympy.Add(*[coef * speed_symbol(body) for body, coef in row.items()])
        if edge.kind is MeshKind.RACK:
            kind, eq = "rack", "Eq. 1.1"
        elif edge.kind is MeshKind.BEVEL:
            kind, eq = "bevel", "Eq. 1.20-1.22"
        elif edge.kind is MeshKind.WORM:
            kind, eq = "worm", "Eq. 1.1 (z1 = the worm's starts)"
        elif edge.carrier == self.ground:
            kind, eq = "fixed-axis", "Eq. 1.1, 1.17"
        else:
            kind, eq = "willis", "Eq. 1.20-1.23"
        bodies = tuple(dict.fromkeys(b for b in (edge.a, edge.b, edge.carrier) if b))
        return Relation(expr, kind, bodies, edge.carrier, edge.name, eq, edge.span)

    # ------------------------------------------------------------ configuration
    def classes(self, held: Iterable[str] = (), engaged: Iterable[str] = ()) -> dict[str, str]:
        """Body -> representative after joins, engaged clutches/brakes and holds."""
        parent = {b: b for b in self.graph.bodies}

        def find(x: str) -> str:
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        def union(x: str, y: str) -> None:
            rx, ry = find(x), find(y)
            if rx != ry:
                if ry == self.ground:
                    rx, ry = ry, rx
                parent[ry] = rx

        for group, _ in self.graph.joins:
            for x, y in zip(group, group[1:]):
                union(x, y)
        train = self.graph.train
        for name in engaged:
            element = train.shift_elements.get(name)
            if element is None:
                raise KinematicsError(f"unknown shift element `{name}`")
            a = self._bodies(element.a)
            b = [self.ground] if element.kind is ShiftKind.BRAKE else self._bodies(element.b)
            for x, y in zip(a, b * len(a) if len(b) == 1 else b):
                union(x, y)
        for name in held:
            for x in self._bodies(name):
                union(x, self.ground)
        return {b: find(b) for b in self.graph.bodies}

    def _bodies(self, name: str) -> list[str]:
        bodies = self.graph.expand(name)
        if not bodies:
            raise KinematicsError(f"unknown body `{name}`")
        return bodies

    # ------------------------------------------------------------ elimination
    def eliminate(self, held: Iterable[str] = (), engaged: Iterable[str] = (),
                  inputs: Iterable[str] | None = None) -> Solution:
        """Solve every mesh equation for the given configuration (see the module docstring),
        once per classes and inputs (solutions.remembered: the states ask several times)."""
        cls = self.classes(held, engaged)
        asked = tuple(inputs or ())
        return remembered(self, (tuple(cls[b] for b in self.graph.bodies), asked),
                          lambda: self._eliminate(cls, asked))

    def _eliminate(self, cls: dict[str, str], inputs: tuple[str, ...]) -> tuple[Solution, int]:
        """The elimination, and how many cooperative checks it passed."""
        checks = 0
        ground = cls[self.ground]
        self._members: dict[str, list[str]] = defaultdict(list)
        for b in self.graph.bodies:
            self._members[cls[b]].append(b)
        self._main = set(self.graph.ground_jointed())
        rows: list[dict[str, Atom]] = []
        eqs_of: dict[str, list[int]] = defaultdict(list)
        for i, atoms in enumerate(self._atoms):
            merged: dict[str, Atom] = {}
            for body, coef in atoms.items():
                k = cls[body]
                if k == ground:
                    continue
                if k in merged:   # two bodies of one class in a row: add in sympy, as written
                    row = self.rows[i]
                    merged[k] = to_atom(sympy.Add(*[row[b] for b in row if cls[b] == k]))
                else:
                    merged[k] = coef
            merged = {k: v for k, v in merged.items() if not (is_number(v) and v == 0)}
            for k in merged:
                eqs_of[k].append(len(rows))
            rows.append(merged)

        value: dict[str, Form] = {ground: {}}
        uses: dict[sympy.Symbol, set[str]] = defaultdict(set)
        free: dict[sympy.Symbol, None] = {}
        free_body: dict[sympy.Symbol, str] = {}
        input_syms: list[sympy.Symbol] = []
        done = [False] * len(rows)
        work: deque[int] = deque()
        solution = Solution({}, [], free_body, input_syms)
        arena = solution.arena

        def combine(terms: list[tuple[Atom, Form]]) -> Form:
            """sum(scalar * form), each new coefficient an atom of the arena."""
            acc: dict[sympy.Symbol, list[Atom]] = {}
            for scalar, form in terms:
                if is_number(scalar) and scalar == 0:
                    continue
                for sym, c in form.items():
                    acc.setdefault(sym, []).append(arena.mul(scalar, c))
            out: Form = {}
            for sym, parts in acc.items():
                total = arena.add(parts) if len(parts) > 1 else parts[0]
                if len(parts) > 1 and is_number(total) and total == 0:
                    continue
                out[sym] = total
            return out

        def assign(k: str, form: Form) -> None:
            value[k] = form
            for s in form:
                uses[s].add(k)
            for e in eqs_of[k]:
                if not done[e]:
                    work.append(e)

        def new_free(k: str, body: str, is_input: bool) -> None:
            sym = speed_symbol(body)
            free[sym] = None
            free_body[sym] = body
            if is_input:
                input_syms.append(sym)
            assign(k, {sym: 1})

        main = self.graph.ground_jointed()
        rank = {b: i for i, b in enumerate(main)}
        for name in inputs:
            body = self._bodies(name)[0]
            k = cls[body]
            if k == ground or k in value:
                solution.dependent_inputs.append(name)
                continue
            new_free(k, body, True)

        class_rank: dict[str, int] = {}
        for b in self.graph.bodies:
            r = rank.get(b, len(rank) + 1)
            class_rank[cls[b]] = min(r, class_rank.get(cls[b], r))

        cursor = 0
        while True:
            while work:
                e = work.popleft()
                if done[e]:
                    continue
                check_deadline()
                checks += 1
                row = rows[e]
                unknown = [k for k in row if k not in value]
                if len(unknown) > 1:
                    continue
                done[e] = True
                if len(unknown) == 1:
                    x = unknown[0]
                    scale = arena.scale(-1, arena.inverse(row[x]))
                    assign(x, combine([(arena.mul(scale, c), value[k])
                                       for k, c in row.items() if k != x]))
                else:
                    self._residual(e, combine([(c, value[k]) for k, c in row.items()]), value, uses,
                                   free, input_syms, solution, combine)
            while cursor < len(rows) and done[cursor]:
                cursor += 1
            if cursor >= len(rows):
                break
            unknown = [k for k in rows[cursor] if k not in value]
            if not unknown:
                work.append(cursor)
                continue
            k = min(unknown, key=lambda k: class_rank[k])
            new_free(k, self._name_of(k, cls), False)

        for body in self.graph.bodies:
            k = cls[body]
            if k not in value:
                new_free(k, self._name_of(k, cls), False)
            solution.forms[body] = value[k]
        solution.free = list(free)
        return solution, checks

    def _name_of(self, k: str, cls: dict[str, str]) -> str:
        """The body that names a class's free speed: its first main member, else its first."""
        members = self._members[k]
        return next((b for b in members if b in self._main), members[0])

    def _residual(self, e: int, residual: Form, value: dict[str, Form],
                  uses: dict[sympy.Symbol, set[str]], free: dict[sympy.Symbol, None],
                  inputs: list[sympy.Symbol], solution: Solution, combine) -> None:
        """A closed circuit: vanishing (redundant) or a relation that removes a free speed."""
        if not residual:
            solution.redundant.append(e)
            return
        order = list(free)
        candidates = [s for s in reversed(order) if s in residual and s not in inputs]
        if not candidates:
            candidates = [s for s in reversed(order) if s in residual]
            solution.dependent_inputs.append(solution.free_body[candidates[0]])
        p = candidates[0]
        arena = solution.arena
        scale = arena.scale(-1, arena.inverse(residual[p]))
        form_p = {s: arena.mul(scale, c) for s, c in residual.items() if s != p}
        for k in list(uses[p]):
            old = value[k]
            coef = old[p]
            rest = {s: c for s, c in old.items() if s != p}
            value[k] = combine([(1, rest), (coef, form_p)])
            for s in value[k]:
                uses[s].add(k)
            for s in rest.keys() - value[k].keys():   # a coefficient cancelled: k no longer uses s
                uses[s].discard(k)
        del uses[p]
        del free[p]
        if p in inputs:
            inputs.remove(p)
        solution.eliminating.append(e)

    # ------------------------------------------------------------ answers
    def solve(self, held: tuple[str, ...] = (), engaged: tuple[str, ...] = (),
              inputs: tuple[str, ...] | None = None,
              bodies: Iterable[str] | None = None) -> dict[str, Expr]:
        """Every body's speed in the free input speeds (see TrainAnalysis.solve); only those
        of `bodies` when given (each speed is a sympy sum, cancelled)."""
        sol = self.eliminate(held, engaged, inputs)
        if inputs is not None:
            extra = [sol.free_body[s] for s in sol.free if s not in sol.inputs]
            if sol.dependent_inputs:
                raise KinematicsError(
                    ", ".join(f"`{n}`" for n in sol.dependent_inputs)
                    + " cannot be driven freely: the other inputs or the held members fix it "
                    f"(the mechanism has mobility {sol.mobility} here)")
            if extra and any(self._moves(sol, b) for b in extra):
                raise KinematicsError(
                    f"{len(inputs)} input(s) do not fix the mechanism: it has mobility {sol.mobility}"
                    " here; also give " + ", ".join(f"`{b}`" for b in extra))
        return {b: sol.speed(b) for b in (self.graph.bodies if bodies is None else bodies)}

    def _moves(self, sol: Solution, body: str) -> bool:
        """Whether a free speed is a real freedom of the train (not just an idle planet)."""
        sym = speed_symbol(body)
        main = set(self.graph.ground_jointed())
        return any(sym in sol.forms[b] for b in main)
