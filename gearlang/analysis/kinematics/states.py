"""Ratios, the 2-dof speed table and the named states of a transmission (the solver;
kinematics/blocks.py asks it each `analyze` block's questions).

g = w_out / w_in (Eq. 1.1) with the chosen members held and shift elements engaged,
symbolic in the params and exact with their values; the product form of Eq. 1.17-1.18
for fixed-axis paths (idlers named); for 2-dof trains every choice of two inputs and one
output (Table 1.3) and the linear relation of the main members' speeds (Eq. 1.23c).
"""

from __future__ import annotations

from itertools import combinations
from typing import TYPE_CHECKING, Iterable, Sequence

import sympy

from gearlang.analysis.deadline import finish
from gearlang.analysis.kinematics.angles import at_input_angle
from gearlang.analysis.kinematics.graph import MechanismGraph, MeshEdge
from gearlang.analysis.kinematics.closure import Closure
from gearlang.analysis.result import (CompoundForm, KinematicsError, Ratio, SpeedTableRow, Stage,
                                      speed_symbol)
from gearlang.exact import as_expr
from gearlang.model import MeshKind, Train

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


class Engine:
    """The solver behind TrainAnalysis.solve/torques/ratio: a symbolic and an exact closure."""

    def __init__(self, graph: MechanismGraph, symbolic: Closure, exact: Closure):
        self.graph, self.symbolic, self.exact_closure = graph, symbolic, exact
        self.train: Train = graph.train
        self.numeric = False

    def numbers(self) -> None:
        """Answer with every parameter's value substituted from now on: the symbolic budget
        ran out (gearlang.analysis.deadline)."""
        self.symbolic, self.numeric = self.exact_closure, True

    # -- speeds
    def solve(self, held: tuple[str, ...] = (), engaged: tuple[str, ...] = (),
              inputs: tuple[str, ...] | None = None) -> dict[str, Expr]:
        """Speeds of every body in the free input speeds, params symbolic."""
        return self.symbolic.solve(held=held, engaged=engaged, inputs=inputs)

    def torques(self, loads: dict[str, Expr], held: tuple[str, ...] = (), engaged: tuple[str, ...] = (),
                members: tuple[str, ...] | None = None) -> dict[str, Expr]:
        """External torques by virtual work, params symbolic (statics.torques)."""
        from gearlang.analysis.kinematics.statics import torques

        return torques(self.symbolic, loads, held, engaged, members)

    def state_engaged(self, state: str | None) -> tuple[str, ...]:
        if state is None:
            return ()
        for st in self.train.states:
            if st.name == state:
                return st.engaged
        raise KinematicsError(f"unknown state `{state}`")

    def ratio(self, input: str, output: str, held: tuple[str, ...] = (), state: str | None = None,
              engaged: tuple[str, ...] = (), span=None) -> Ratio:
        """g and i between two bodies (Eq. 1.1), symbolic and exact."""
        engaged = tuple(dict.fromkeys(self.state_engaged(state) + tuple(engaged)))
        if self.numeric:
            g_sym = g_exact = finish(sympy.cancel(self._gain(self.exact_closure, input, output,
                                                             held, engaged)))
        else:
            g_sym = self._gain(self.symbolic, input, output, held, engaged)
            g_exact = sympy.cancel(self._gain(self.exact_closure, input, output, held, engaged)) \
                if self.exact_closure is not self.symbolic else None   # no params: the same
            g_sym = sympy.cancel(g_sym)
        i_sym = None if g_sym == 0 else sympy.cancel(1 / g_sym)
        if g_exact is None:
            g_exact, i_exact = g_sym, i_sym
        else:
            i_exact = None if g_exact == 0 else sympy.cancel(1 / g_exact)
        return Ratio(input, output, tuple(held), state, engaged, g_sym, i_sym, g_exact, i_exact,
                     self.compound_form(input, output, held, engaged), span)

    def _gain(self, closure: Closure, input: str, output: str, held: tuple[str, ...],
              engaged: tuple[str, ...]) -> Expr:
        sol = closure.eliminate(held=held, engaged=engaged, inputs=(input,))
        if sol.dependent_inputs:
            raise KinematicsError(f"`{input}` cannot drive the train here: it is held or locked",
                                  code="over-constrained")
        out = self.graph.expand(output)
        if not out:
            raise KinematicsError(f"unknown body `{output}`")
        form = sol.form(out[0])
        w_in = speed_symbol(self.graph.expand(input)[0])
        others = [sol.free_body[s] for s in form if s != w_in]
        if others:
            fixing = self._fixing(closure, input, output, held, engaged)
            tail = ("hold or drive " + " or ".join(f"`{b}`" for b in fixing) if fixing else
                    f"holding no other member fixes it: mesh or join `{output}` to the members `{input}` drives")
            raise KinematicsError(
                f"`{output}` does not follow from `{input}` alone: the train has mobility "
                f"{sol.mobility} here; {tail}", code="under-constrained")
        gain = form.get(w_in, sympy.Integer(0))
        if not closure.angles or not as_expr(gain).free_symbols & set(closure.angles):
            return gain
        return at_input_angle(gain, closure.angles, self.graph.ground, self.graph.expand(input)[0],
                              lambda body: _rate(sol.form(body), w_in))

    def _fixing(self, closure: Closure, input: str, output: str, held: tuple[str, ...],
                engaged: tuple[str, ...]) -> list[str]:
        """Main members (jointed to the ground), other than the input and output, whose
        holding makes the output follow the input: what the under-constrained help names."""
        cls = closure.classes(held, engaged)   # a body joined to an end is that end
        ends = {cls[b] for b in self.graph.expand(input) + self.graph.expand(output) + [self.graph.ground]}
        found: list[str] = []
        for body in self.graph.ground_jointed():
            if cls[body] in ends or len(found) == 3:
                continue
            sol = closure.eliminate(held=held + (body,), engaged=engaged, inputs=(input,))
            w_in = speed_symbol(self.graph.expand(input)[0])
            if not sol.dependent_inputs and set(sol.form(self.graph.expand(output)[0])) <= {w_in}:
                found.append(body)
        return found

    # -- Eq. 1.17-1.18
    def compound_form(self, input: str, output: str, held: Iterable[str] = (),
                      engaged: Iterable[str] = ()) -> CompoundForm | None:
        """The product of stage ratios along the mesh path, when every mesh on it is fixed-axis."""
        if tuple(engaged):
            return None
        g = self.graph
        links: list[tuple[str, str, MeshEdge | None]] = []
        for edge in g.meshes:
            if edge.carrier == g.ground and edge.kind in (MeshKind.EXTERNAL, MeshKind.INTERNAL) \
                    and edge.mesh.transmission is None and edge.gear_a.teeth is not None \
                    and edge.gear_b.teeth is not None:
                links.append((edge.a, edge.b, edge))
        for group, _ in g.joins:
            for x, y in zip(group, group[1:]):
                links.append((x, y, None))
        src, dst = g.expand(input), g.expand(output)
        if not src or not dst or not _connected(links, src[0], dst[0]):
            return None
        import networkx as nx   # only for a fixed-axis path that exists: off most check paths

        paths = nx.Graph()
        for x, y, link in links:
            paths.add_edge(x, y, edge=link)
        nodes = nx.shortest_path(paths, src[0], dst[0])
        stages: list[Stage] = []
        drivers, driven, idlers = [], [], []
        sign = 1
        for x, y in zip(nodes, nodes[1:]):
            edge = paths.edges[x, y]["edge"]
            if edge is None:
                continue
            gear_x, gear_y = (edge.gear_a, edge.gear_b) if edge.a == x else (edge.gear_b, edge.gear_a)
            s = 1 if edge.kind is MeshKind.INTERNAL else -1
            sign *= s
            stages.append(Stage(gear_x.name, gear_y.name, s * gear_x.teeth / gear_y.teeth, edge.span))
            drivers.append(gear_x.teeth)
            driven.append(gear_y.teeth)
        for s1, s2 in zip(stages, stages[1:]):
            if s1.driven == s2.driver:
                idlers.append(self.train.gears[s1.driven].body)
        if not stages:
            return None
        product = sign * sympy.Mul(*drivers) / sympy.Mul(*driven)
        return CompoundForm(tuple(stages), tuple(idlers), tuple(drivers), tuple(driven), sign, product)

    # -- Table 1.3 and Eq. 1.23c
    def main_members(self) -> list[str]:
        """Ground-jointed members with one copy (sun, arm, ring of a planetary)."""
        return [b for b in self.graph.ground_jointed() if b in self.graph.copies]

    def speed_table(self, members: list[str] | None = None) -> list[SpeedTableRow]:
        """Every choice of two inputs and one output among the main members (Table 1.3)."""
        members = (members or self.main_members())[:6]
        rows: list[SpeedTableRow] = []
        for pair in combinations(members, 2):
            try:
                outs = [out for out in members if out not in pair]   # cancelled below: only these
                sym = self.symbolic.solve(inputs=pair, bodies=outs)
                exact = self.exact_closure.solve(inputs=pair, bodies=outs)
            except KinematicsError:
                continue
            for out in members:
                if out not in pair:
                    rows.append(SpeedTableRow(pair, out, sympy.collect(sympy.cancel(sym[out]),
                                              [speed_symbol(p) for p in pair]),
                                              sympy.expand(exact[out])))
        return rows

    def speed_relation(self, members: list[str] | None = None) -> Expr | None:
        """The linear relation of three main members' speeds, cleared of fractions (Eq. 1.23c)."""
        members = (members or self.main_members())[:3]
        if len(members) < 3:
            return None
        try:
            sym = self.symbolic.solve(inputs=tuple(members[:2]))
        except KinematicsError:
            return None
        expr = sympy.together(speed_symbol(members[2]) - sym[members[2]])
        numer = sympy.numer(expr)
        symbols = [speed_symbol(m) for m in members]
        relation = sympy.collect(sympy.expand(numer), symbols, evaluate=False)
        terms = [sympy.factor(relation.get(s, 0)) * s for s in reversed(symbols)]
        return sympy.Add(*terms)


def _rate(form: dict, w_in: sympy.Symbol) -> Expr | None:
    """w_body / w_in from a body's speed form; None when other free speeds enter it."""
    return None if any(s != w_in for s in form) else form.get(w_in, sympy.Integer(0))


def _connected(links: Sequence[tuple[str, str, object]], src: str, dst: str) -> bool:
    """Whether `links` join `src` to `dst` (a search, before networkx picks the path)."""
    near: dict[str, list[str]] = {}
    for x, y, _ in links:
        near.setdefault(x, []).append(y)
        near.setdefault(y, []).append(x)
    if src not in near or dst not in near:
        return False
    seen, stack = {src}, [src]
    while stack:
        for other in near[stack.pop()]:
            if other not in seen:
                seen.add(other)
                stack.append(other)
    return dst in seen
