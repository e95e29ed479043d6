"""Static torques from power balance (virtual work), Eq. 1.24-1.26.

With the loaded members free to move (held members released, so their torques become
reactions), every motion the meshes allow does no work: sum_m T_m w_m = 0 for each free
speed. A 1-dof train with input, output and a held member gives T_out = -T_in / g and the
reaction; a 2-dof planetary gives T_s : T_a : T_r fixed by the coefficients of its speed
relation (Eq. 1.23c), which is Eq. 1.25b-1.26, and sum T = 0 because turning the whole
set as one body does no work. The ground's reaction is whatever balances the rest.
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from typing import TYPE_CHECKING, Iterable, Mapping

import sympy

from gearlang import diagnostics as dg
from gearlang.analysis.kinematics.closure import Closure
from gearlang.analysis.result import (BodyMotion, KinematicsError, TorqueRelation, speed_symbol,
                                      torque_symbol)
from gearlang.model import Analysis, GearKind, MeshKind, ShiftKind
from gearlang.exact import as_expr

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


def torques(closure: Closure, loads: Mapping[str, Expr], held: Iterable[str] = (),
            engaged: Iterable[str] = (), members: Iterable[str] | None = None) -> dict[str, Expr]:
    """T of every loaded member and the ground's reaction, by virtual work (Eq. 1.24-1.26)."""
    graph = closure.graph
    train = graph.train
    engaged = tuple(engaged)
    clutches = tuple(e for e in engaged
                     if e in train.shift_elements and train.shift_elements[e].kind is ShiftKind.CLUTCH)
    braked = [train.shift_elements[e].a for e in engaged
              if e in train.shift_elements and train.shift_elements[e].kind is ShiftKind.BRAKE]
    if members is None:
        members = [b for b in graph.ground_jointed() if len(graph.copies.get(graph.origin[b], [])) == 1]
    names = list(dict.fromkeys(list(members) + list(held) + braked + list(loads)))
    bodies = {}
    for name in names:
        expanded = graph.expand(name)
        if not expanded:
            raise KinematicsError(f"unknown body `{name}`")
        if expanded[0] != graph.ground:
            bodies[name] = expanded[0]
    sol = closure.eliminate(engaged=clutches)
    unknown = {n: torque_symbol(b) for n, b in bodies.items() if n not in loads}
    given = {n: as_expr(loads[n]) for n in bodies if n in loads}
    if not given and unknown:  # default: everything in terms of the first member's torque
        first = next(iter(unknown))
        given[first] = unknown.pop(first)
    total = {n: given[n] if n in given else unknown[n] for n in bodies}   # each is one or the other
    forms = {b: tuple(sol.form(b).items()) for b in bodies.values()}
    return dict(_balance(tuple(bodies.items()), tuple(total.items()), tuple(unknown.items()),
                         tuple(forms.items()), tuple(sol.free), graph.ground,
                         one_plane(graph, bodies.values())))


@lru_cache(maxsize=256)
def _balance(bodies_: tuple[tuple[str, str], ...], total_: tuple[tuple[str, Expr], ...],
             unknown_: tuple[tuple[str, Expr], ...], forms_: tuple[tuple[str, tuple], ...],
             free: tuple[sympy.Symbol, ...], ground: str, flat: bool) -> dict[str, Expr]:
    """torques' virtual-work solve, remembered: two blocks that differ only in what they
    hold (released here) ask the same. `flat`: one_plane, so the ground's reaction is given."""
    bodies, total, unknown = dict(bodies_), dict(total_), dict(unknown_)
    forms = {b: dict(form) for b, form in forms_}
    fast = rational_torques(bodies, total, unknown, forms, list(free))
    if fast is not None:   # the same values as below, without sympy's solve and cancel
        torques_ = {n: _factored(fast[unknown[n]] if n in unknown else total[n]) for n in bodies}
        reaction = -sympy.Add(*torques_.values())
        torques_[ground] = (reaction if reaction.is_Rational else sympy.cancel(reaction)) if flat else None
        return torques_
    equations = []
    for q in free:
        eq = sympy.Add(*[total[n] * forms[b].get(q, 0) for n, b in bodies.items()])
        if eq != 0:
            equations.append(eq)
    result: dict[str, Expr] = {}
    values: dict = {}
    if unknown:
        found = linear_values(equations, list(unknown.values()))
        if found is None:
            solved = sympy.solve(equations, list(unknown.values()), dict=True)
            if not solved:
                raise KinematicsError("the given torques cannot be in equilibrium (virtual work)")
            found = solved[0]
        values = found
    # sympy.solve drops an equation free of the unknowns as true "in general" (a drive
    # torque on a gear of symbolic teeth that nothing balances): every one must vanish
    if any(sympy.cancel(eq.subs(values)) != 0 for eq in equations):
        raise KinematicsError("the given torques cannot be in equilibrium (virtual work)")
    for n in bodies:
        value = total[n].subs(values) if n in unknown else total[n]
        result[n] = sympy.factor(value) if len(value.free_symbols) <= 12 else value
    # couples about parallel axes add to the ground's; a bevel's, a worm's or a rack's
    # force do not (N*m about two axes, or N with N*m): then the ground's is not given
    result[ground] = sympy.cancel(-sympy.Add(*result.values())) if flat else None
    return result


def one_plane(graph, bodies) -> bool:
    """Whether every axis of the train is parallel and none of `bodies` is a rack: the members'
    torques are then couples about one direction, and the ground's reaction balances them."""
    if any(e.kind in (MeshKind.BEVEL, MeshKind.WORM, MeshKind.CROSSED) for e in graph.meshes):
        return False
    racks = {e.a if e.gear_a.kind is GearKind.RACK else e.b for e in graph.meshes if e.kind is MeshKind.RACK}
    return not racks & set(bodies)


def linear_values(equations: list[Expr], unknowns: list[sympy.Symbol]) -> dict[sympy.Symbol, Expr] | None:
    """The one solution of virtual-work equations whose unknown torques have rational-number
    coefficients (the known torques' terms may be symbols), by Gauss-Jordan elimination in
    Fractions: what sympy.solve finds, without its generic preprocessing and simplification.
    None (then sympy.solve) for a symbolic coefficient or a solution that is not unique."""
    index = {u: i for i, u in enumerate(unknowns)}
    rows: list[tuple[list[Fraction], Expr]] = []
    for equation in equations:
        row, rest = [Fraction(0)] * len(unknowns), []
        for term in sympy.Add.make_args(equation):
            coeff, factor = term.as_coeff_Mul()
            if factor in index and coeff.is_Rational:
                row[index[factor]] += Fraction(int(coeff.p), int(coeff.q))
            elif term.free_symbols & index.keys():
                return None
            else:
                rest.append(-term)
        rows.append((row, sympy.Add(*rest)))
    pivots: list[tuple[int, int]] = []
    for column in range(len(unknowns)):
        pick = next((r for r in range(len(pivots), len(rows)) if rows[r][0][column] != 0), None)
        if pick is None:
            return None   # this torque is not fixed by the others: sympy.solve says how
        top = len(pivots)
        rows[top], rows[pick] = rows[pick], rows[top]
        pivot_row, pivot_rhs = rows[top]
        for r in range(len(rows)):
            factor = rows[r][0][column] / pivot_row[column] if r != top else 0
            if factor:
                rows[r] = ([a - factor * b for a, b in zip(rows[r][0], pivot_row)],
                           rows[r][1] - sympy.Rational(factor.numerator, factor.denominator) * pivot_rhs)
        pivots.append((top, column))
    if any(rhs != 0 for _, rhs in rows[len(pivots):]):
        return None   # inconsistent: sympy.solve gives no solution
    return {unknowns[column]: sympy.expand(rows[r][1] / sympy.Rational(rows[r][0][column].numerator,
                                                                       rows[r][0][column].denominator))
            for r, column in pivots}


def rational_torques(bodies: Mapping[str, str], total: Mapping[str, Expr], unknown: Mapping[str, Expr],
                     forms: Mapping[str, Mapping[sympy.Symbol, Expr]], free: list[sympy.Symbol]
                     ) -> dict[Expr, Expr] | None:
    """The unknown torques when every speed coefficient is a rational number and every given
    torque a symbol or a number: the one solution torques() finds (virtual work), solved in
    Fractions. None (then torques' own way) otherwise, or when it is not unique or none."""
    unknowns = list(unknown.values())
    given = list(dict.fromkeys(t for n, t in total.items() if n not in unknown and t.is_Symbol))
    if set(given) & set(unknowns) or any(not t.is_Rational for n, t in total.items()
                                         if n not in unknown and not t.is_Symbol):
        return None
    column = {s: i for i, s in enumerate(unknowns + given)}
    size = len(unknowns)
    matrix = []
    for q in free:   # sum_m T_m dw_m/dq = 0, the given torques' terms on the right
        row = [Fraction(0)] * (len(column) + 1)
        for n, b in bodies.items():
            c = forms[b].get(q, 0)
            if c != 0:
                if not (isinstance(c, sympy.Basic) and c.is_Rational):
                    return None
                f, t = Fraction(int(c.p), int(c.q)), total[n]
                if t.is_Symbol:
                    row[column[t]] += f if n in unknown else -f
                else:
                    row[-1] -= f * Fraction(int(t.p), int(t.q))
        matrix.append(row)
    if len(echelon(matrix, size)) != size or any(x != 0 for row in matrix[size:] for x in row):
        return None
    return {u: sympy.Add(*[rational(x) * s for x, s in zip(row[size:], given + [sympy.Integer(1)])])
            for u, row in zip(unknowns, matrix)}


def _factored(value: Expr) -> Expr:
    """sympy.factor of a torque (when it has at most 12 symbols), which leaves a number, a
    symbol and a rational multiple of one as they are."""
    if value.is_Rational or value.is_Symbol or (value.is_Mul and len(value.args) == 2
                                              and value.args[0].is_Rational and value.args[1].is_Symbol):
        return value
    return sympy.factor(value) if len(value.free_symbols) <= 12 else value


def rational(q: Fraction) -> Expr:
    """A Fraction as a sympy Rational."""
    return sympy.Rational(q.numerator, q.denominator)


def rational_rows(rows: list[list[object]]) -> list[list[Fraction]] | None:
    """A matrix of ints and sympy numbers as Fractions; None unless every entry is rational."""
    out: list[list[Fraction]] = []
    for row in rows:
        out.append([])
        for x in row:
            if type(x) is int:
                out[-1].append(Fraction(x))
            elif isinstance(x, sympy.Basic) and x.is_Rational:
                out[-1].append(Fraction(int(x.p), int(x.q)))
            else:
                return None
    return out


def echelon(matrix: list[list[Fraction]], columns: int) -> list[int]:
    """Reduce `matrix` (distinct row lists) in place to reduced row echelon form in its first
    `columns` columns (Gauss-Jordan in Fractions, exact); the pivot columns, one per leading row."""
    pivots: list[int] = []
    for column in range(columns):
        top = len(pivots)
        pick = next((r for r in range(top, len(matrix)) if matrix[r][column] != 0), None)
        if pick is None:
            continue
        matrix[top], matrix[pick] = matrix[pick], matrix[top]
        lead, row = matrix[top][column], matrix[top]
        if lead != 1:
            matrix[top] = row = [x / lead if x else x for x in row]
        nonzero = [(j, x) for j, x in enumerate(row) if x]   # the rows are mostly zeros
        for r in range(len(matrix)):
            factor = matrix[r][column] if r != top else 0
            if factor:
                other = matrix[r]
                for j, x in nonzero:
                    other[j] -= factor * x
        pivots.append(column)
    return pivots


def torque_relations(closure: Closure, analysis: Analysis | None,
                     mobility: int) -> list[TorqueRelation]:
    """The torque relations the report prints: the analyze block's members, or the main ones."""
    graph = closure.graph
    main = [b for b in graph.ground_jointed() if len(graph.copies.get(graph.origin[b], [])) == 1]
    if analysis is not None and (analysis.inputs or analysis.outputs):
        members = list(dict.fromkeys(analysis.inputs + analysis.outputs + analysis.held))
        held = analysis.held
    else:
        members, held = main, ()
    members = [m for m in members if m != graph.ground and graph.expand(m)]
    if len(members) < 2:
        return []
    reference = members[0]
    try:
        result = torques(closure, {reference: torque_symbol(reference)}, held=held, members=members)
    except KinematicsError:
        return []
    ground_reaction = result.pop(graph.ground)
    sum_zero = ground_reaction == 0
    one = ground_reaction is not None
    relation = sympy.Add(*[torque_symbol(m) for m in members]) if sum_zero else None
    arms = [m for m in members if graph.train.bodies.get(m) is not None
            and graph.train.bodies[m].kind.value == "carrier"]
    if mobility == 2 and len(members) == 3 and len(arms) == 1 and sum_zero:
        relation = force_eliminated(result, arms[0]) or relation
    return [TorqueRelation(tuple(members), reference, result, relation, sum_zero, one_torque=one)]


def force_eliminated(ratios: dict[str, Expr], arm: str) -> Expr | None:
    """The Eq. 1.25b form: with T_j = t_j T_ref, the relation sum v_j T_j = 0 with
    v_sun = -t_arm t_ring, v_arm = 2 t_sun t_ring, v_ring = -t_sun t_arm, which is what
    eliminating the two tooth forces of Eq. 1.24a-c leaves (v . t = 0 since sum t = 0)."""
    return _force_eliminated(tuple(ratios.items()), arm)


@lru_cache(maxsize=64)
def _force_eliminated(items: tuple[tuple[str, Expr], ...], arm: str) -> Expr | None:
    """force_eliminated, remembered: the blocks of a planetary ask it of the same torques."""
    ratios = dict(items)
    ref = next(iter(ratios))
    t = {m: sympy.cancel(v / torque_symbol(ref)) for m, v in ratios.items()}
    if any(v.has(torque_symbol(ref)) for v in t.values()):
        return None
    x, y = [m for m in t if m != arm]
    v = {x: -t[arm] * t[y], arm: 2 * t[x] * t[y], y: -t[x] * t[arm]}
    expr = sympy.Add(*[sympy.cancel(c) * torque_symbol(m) for m, c in v.items()])
    numer = sympy.numer(sympy.together(expr))
    coeffs = [sympy.factor(numer.coeff(torque_symbol(m))) for m in v]
    common = sympy.gcd_list(coeffs)
    if common == 0:
        return None
    return sympy.Add(*[sympy.factor(sympy.cancel(c / common)) * torque_symbol(m)
                       for c, m in zip(coeffs, v)])


def state_torques(closure: Closure, state: str, engaged: tuple[str, ...], input: str,
                  output: str, held: tuple[str, ...] = ()) -> TorqueRelation | None:
    """Input, output, brake and held-member reactions in a named state, by virtual work
    (Eq. 1.24-1.26)."""
    train = closure.graph.train
    braked = [train.shift_elements[e].a for e in engaged
              if e in train.shift_elements and train.shift_elements[e].kind is ShiftKind.BRAKE]
    members = list(dict.fromkeys([input, output] + braked + list(held)))
    try:
        result = torques(closure, {input: torque_symbol(input)}, held=held, engaged=engaged,
                         members=members)
    except KinematicsError:
        return None
    ground_reaction = result.pop(closure.graph.ground)
    sum_zero = ground_reaction == 0
    relation = sympy.Add(*[torque_symbol(m) for m in result]) if sum_zero else None
    return TorqueRelation(tuple(result), input, result, relation, sum_zero, state,
                          one_torque=ground_reaction is not None)


def motions(closure: Closure, exact: Closure, analysis: Analysis, engaged: tuple[str, ...] = ()
            ) -> tuple[list[BodyMotion], list[dg.Diagnostic]]:
    """Drive conditions (`drive b = speed, torque`) carried to every body: speed, torque,
    power, with the block's members held (and a state's elements engaged)."""
    graph = closure.graph
    diags: list[dg.Diagnostic] = []
    speed_drives = {d.body: d.speed for d in analysis.drives if d.speed is not None}
    torque_drives = {d.body: d.torque for d in analysis.drives if d.torque is not None}
    inputs = tuple(speed_drives) or analysis.inputs
    try:
        speeds = exact.solve(held=analysis.held, engaged=engaged, inputs=inputs)
    except KinematicsError as exc:
        span = analysis.drives[0].span if analysis.drives else analysis.span
        diags.append(dg.error("drive-mismatch", f"the drive speeds do not fit the train: {exc}", span,
                              help="give one driven speed per freedom of the train"))
        return [], diags
    subs = {speed_symbol(graph.expand(b)[0]): v for b, v in speed_drives.items()}
    members = list(dict.fromkeys(analysis.inputs + analysis.outputs + tuple(torque_drives)))
    torque_of: dict[str, Expr] = {}
    if torque_drives:
        try:
            torque_of = torques(exact, torque_drives, held=analysis.held, engaged=engaged,
                                members=members)
        except KinematicsError as exc:
            diags.append(dg.error("drive-mismatch", f"the drive torques cannot be met: {exc}",
                                  analysis.drives[0].span,
                                  help="give the torque on one input per freedom of the train"))
    by_body = {graph.expand(n)[0]: t for n, t in torque_of.items() if graph.expand(n)}
    out: list[BodyMotion] = []
    for body in graph.bodies:
        w = sympy.cancel(speeds[body].subs(subs)) if subs else None
        if w is not None and any(s.name.startswith("w_") for s in w.free_symbols):
            w = None
        t = by_body.get(body, sympy.Integer(0) if torque_of else None)
        p = sympy.cancel(t * w) if (t is not None and w is not None) else None
        out.append(BodyMotion(body, w, t, p))
    return out, diags
