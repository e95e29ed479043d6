"""Lever diagrams (Benford and Leising, "The lever analogy", SAE 810102): each planetary
set, and each group of sets linked into two degrees of freedom, as one straight lever.

A 2-dof group's member speeds span a plane that holds the rigid rotation (1, 1, ..., 1),
so every solution is w_n = a + b x_n for fixed node positions x_n: the speeds of the nodes
lie on a straight line. The positions are read off any non-rigid solution: hold one node
and turn the others. For a simple set (Willis, Eq. 1.23c: N_s (w_s - w_c) = -N_r (w_r - w_c))
that gives sun-carrier : carrier-ring = N_r : N_s, the lever of SAE 810102. Positions are
scaled to the smallest whole numbers, the lowest node at 0.
"""

from __future__ import annotations

from math import gcd, lcm

import sympy

from gearlang.analysis.result import TrainAnalysis, speed_symbol
from gearlang.records import dataclass
from gearlang.report.diagrams.members import (Member, StateSpeeds, free_speeds, main_members,
                                              planet_carriers, state_speeds)


@dataclass(frozen=True, slots=True)
class Lever:
    """One lever: its nodes (main members) at exact positions along it."""

    title: str
    """`planetary set on gs.front_carrier`, `2-dof group gs.sun, ...`."""
    kind: str
    """"set" (one carrier and the members meshing its planets) or "group" (sets linked)."""
    nodes: tuple[Member, ...]
    """The members, ordered by position, highest first."""
    positions: dict[str, sympy.Integer]
    """member name -> position along the lever (whole numbers, lowest 0)."""
    teeth: tuple[tuple[str, sympy.Expr], ...] = ()
    """(gear, teeth) of the set's central gears, for the caption."""
    states: tuple[StateSpeeds, ...] = ()
    """The states whose node speeds are all known: drawn as lines across the lever."""


def _coefficients(forms: list[sympy.Expr], speeds: set[sympy.Symbol]) -> sympy.Matrix | None:
    symbols = sorted(set().union(*(f.free_symbols for f in forms)), key=str)
    if not symbols or any(s not in speeds for s in symbols):
        return None   # a free param (a search template): no numeric lever
    matrix, rest = sympy.linear_eq_to_matrix(forms, symbols)
    if any(r != 0 for r in rest) or any(not e.is_Rational for e in matrix):
        return None   # symbolic teeth, or not linear: no numeric lever
    return matrix


def lever_positions(forms: dict[str, sympy.Expr],
                    speeds: set[sympy.Symbol]) -> dict[str, sympy.Integer] | None:
    """Node positions of members whose speeds (linear forms in the free `speeds` symbols)
    span two degrees of freedom with the rigid rotation among them; None otherwise."""
    names = list(forms)
    matrix = _coefficients([forms[n] for n in names], speeds)
    if matrix is None or matrix.rank() != 2:
        return None
    ones = sympy.ones(len(names), 1)
    if matrix.row_join(ones).rank() != 2:
        return None   # a fixed-axis link: no rigid rotation, not a lever
    basis = matrix.columnspace()
    v = next(b for b in basis if sympy.Matrix.hstack(b, ones).rank() == 2)
    values = [v[i] - v[0] for i in range(len(names))]   # hold the first node
    scale = lcm(*(int(sympy.fraction(x)[1]) for x in values))
    whole = [int(x * scale) for x in values]
    low = min(whole)
    whole = [w - low for w in whole]
    divisor = gcd(*whole) or 1
    return {n: sympy.Integer(w // divisor) for n, w in zip(names, whole)}


def _central_gears(ta: TrainAnalysis, planets: tuple[str, ...]) -> list[str]:
    """The gears of main members meshing one of the planets (suns, rings), in mesh order."""
    train = ta.train
    out: list[str] = []
    for mesh in train.meshes:
        for mine, other in ((mesh.a, mesh.b), (mesh.b, mesh.a)):
            if train.body_of(other) in planets and train.body_of(mine) not in planets \
                    and mine not in out:
                out.append(mine)
    return out


def _set_members(ta: TrainAnalysis, members: list[Member], carrier: str,
                 gears: list[str]) -> list[Member]:
    """The carrier's member and every main member meshing one of its planets."""
    touching = {carrier} | {ta.train.body_of(g) for g in gears}
    chosen = [m for m in members if any(b in touching for b in m.bodies)]
    return chosen if any(carrier in m.bodies for m in chosen) else []


def _teeth(ta: TrainAnalysis, gears: list[str]) -> tuple[tuple[str, sympy.Expr], ...]:
    teeth = ((g, ta.train.gears[g].teeth) for g in gears)
    return tuple((g, ta.exact(n)) for g, n in teeth if n is not None)


def _top(ta: TrainAnalysis, gears: list[str], nodes: list[Member]) -> str:
    """The node carrying the external central gear of fewest teeth (a sun): drawn on top."""
    from gearlang.model import GearKind

    suns = [(ta.exact(ta.train.gears[g].teeth), g) for g in gears
            if ta.train.gears[g].kind is GearKind.EXTERNAL and ta.train.gears[g].teeth is not None]
    suns = [(n, g) for n, g in suns if n.is_Rational]
    if not suns:
        return nodes[0].name
    body = ta.train.body_of(min(suns, key=lambda s: s[0])[1])
    return next(m.name for m in nodes if body in m.bodies)


def _lever(ta: TrainAnalysis, title: str, kind: str, nodes: list[Member], gears: list[str],
           forms: dict[str, sympy.Expr], states: list[StateSpeeds]) -> Lever | None:
    positions = lever_positions({m.name: forms[m.name] for m in nodes},
                                {speed_symbol(b) for b in ta.bodies})
    if positions is None:
        return None
    first = _top(ta, gears, nodes)
    if positions[first] * 2 < max(positions.values()):
        top = max(positions.values())
        positions = {n: top - x for n, x in positions.items()}
    ordered = sorted(nodes, key=lambda m: -positions[m.name])
    known = tuple(s for s in states if all(m.name in s.relative for m in nodes))
    return Lever(title, kind, tuple(ordered), positions, _teeth(ta, gears), known)


def levers(ta: TrainAnalysis, states: list[StateSpeeds] | None = None) -> list[Lever]:
    """Each planetary set's lever, then each 2-dof group of linked sets' combined lever
    (`states`: the state speeds when already solved)."""
    members = main_members(ta)
    forms = free_speeds(ta, members)
    members = [m for m in members if m.name in forms]
    states = state_speeds(ta, members) if states is None else states
    sets: list[list[Member]] = []
    central: list[list[str]] = []
    out: list[Lever] = []
    for carrier, planets in planet_carriers(ta).items():
        gears = _central_gears(ta, planets)
        nodes = _set_members(ta, members, carrier, gears)
        if len(nodes) < 3:
            continue
        sets.append(nodes)
        central.append(gears)
        lever = _lever(ta, f"planetary set on `{carrier}`", "set", nodes, gears, forms, states)
        if lever is not None:
            out.append(lever)
    for group in _linked(sets):
        if len(group) < 2:
            continue
        nodes = [m for m in members if any(m in s for s in group)]
        gears = list(dict.fromkeys(g for s in group for g in central[sets.index(s)]))
        names = ", ".join(f"`{m.name}`" for m in nodes)
        lever = _lever(ta, f"2-dof group of {len(group)} sets: {names}", "group", nodes, gears,
                       forms, states)
        if lever is not None:
            out.append(lever)
    return out


def _linked(sets: list[list[Member]]) -> list[list[list[Member]]]:
    """The sets grouped by shared members (connected components)."""
    groups: list[list[list[Member]]] = []
    for s in sets:
        touching = [g for g in groups if any(m in other for other in g for m in s)]
        merged = [s] + [x for g in touching for x in g]
        groups = [g for g in groups if g not in touching] + [merged]
    return [sorted(g, key=sets.index) for g in groups]


def straight_line_residual(lever: Lever, state: StateSpeeds) -> sympy.Expr:
    """The largest |w_n - (a + b x_n)| of a state's node speeds about the line through the
    two extreme nodes: 0 exactly when the speeds lie on one straight line."""
    top, bottom = lever.nodes[0].name, lever.nodes[-1].name
    x0, x1 = lever.positions[bottom], lever.positions[top]
    w0, w1 = state.relative[bottom], state.relative[top]
    return max(abs(state.relative[m.name] - (w0 + (w1 - w0) * (lever.positions[m.name] - x0)
                                              / (x1 - x0))) for m in lever.nodes)
