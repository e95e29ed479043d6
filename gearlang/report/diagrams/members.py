"""The main members of a train and their speeds in each state (w_member / w_input): what
the lever diagrams and the speed ladder are drawn from.

A main member is a body turning about the ground (a `revolute ... -> ground`) with the
bodies joined to it: `join gs.front_carrier, gs.rear_ring, output` is one member. Planets
(bodies on a moving carrier) are not main members.
"""

from __future__ import annotations

from typing import Any

import sympy

from gearlang.analysis.result import KinematicsError, TrainAnalysis, speed_symbol
from gearlang.records import dataclass


@dataclass(frozen=True, slots=True)
class Member:
    """One main member: the bodies that turn as one (a join), the first named first."""

    bodies: tuple[str, ...]

    @property
    def name(self) -> str:
        """The member's first body: the key of its speed."""
        return self.bodies[0]

    @property
    def label(self) -> str:
        """`gs.front_carrier = gs.rear_ring = output`: every body of the member."""
        return " = ".join(self.bodies)


def main_members(ta: TrainAnalysis) -> list[Member]:
    """Every main member of the train, in declaration order of its first body."""
    train = ta.train
    ground = train.ground
    on_ground = {j.body for j in train.joints if j.base == ground}
    classes: dict[str, list[str]] = {b: [b] for b in train.bodies if b != ground}
    for join in train.joins:   # union the joined bodies, keeping declaration order
        merged: list[str] = []
        for body in join.bodies:
            for b in classes.get(body, [body]):
                if b not in merged:
                    merged.append(b)
        for b in merged:
            classes[b] = merged
    order = [b for b in train.bodies if b != ground]
    out: list[Member] = []
    seen: set[int] = set()
    for body in order:
        group = classes[body]
        if id(group) in seen or not any(b in on_ground for b in group):
            continue
        seen.add(id(group))
        out.append(Member(tuple(b for b in order if b in group)))
    return out


def planet_carriers(ta: TrainAnalysis) -> dict[str, tuple[str, ...]]:
    """carrier -> the planets turning on it (bodies jointed to a body other than ground)."""
    out: dict[str, list[str]] = {}
    for joint in ta.train.joints:
        if joint.base != ta.train.ground:
            out.setdefault(joint.base, []).append(joint.body)
    return {c: tuple(p) for c, p in out.items()}


def _speed(ta: TrainAnalysis, speeds: dict[str, Any], body: str) -> sympy.Expr | None:
    """The speed of a model body in a solution keyed by expanded names (`planet[1]`)."""
    if body in speeds:
        return ta.exact(speeds[body])
    return None


def free_speeds(ta: TrainAnalysis, members: list[Member]) -> dict[str, sympy.Expr]:
    """Each member's speed with only the ground held, in the free `w_` symbols (exact)."""
    out = {}
    for m in members:
        value = _speed(ta, ta.speeds, m.name)
        if value is not None:
            out[m.name] = value
    return out


@dataclass(frozen=True, slots=True)
class StateSpeeds:
    """The members' speeds in one state relative to the input: w_member / w_input."""

    state: str
    input: str
    engaged: tuple[str, ...]
    held: tuple[str, ...]
    relative: dict[str, sympy.Expr]
    """member name -> w_member / w_input, exact; members the state leaves free are absent."""


def state_speeds(ta: TrainAnalysis, members: list[Member] | None = None) -> list[StateSpeeds]:
    """Each named state with a known input, solved once (the first block asking for it):
    every determined member's speed over the input's."""
    members = main_members(ta) if members is None else members
    out: list[StateSpeeds] = []
    if ta.solver is None:   # a result put together by hand: no closure to solve states with
        return out
    done: set[str] = set()
    for state in ta.states:
        if state.name in done or state.input is None:
            continue
        done.add(state.name)
        try:
            solution = ta.solve(held=state.held, engaged=state.engaged, inputs=[state.input])
        except KinematicsError:
            continue   # the state locks the input or leaves it free: no speeds to draw
        w_in = speed_symbol(state.input)
        relative: dict[str, sympy.Expr] = {}
        for m in members:
            value = _speed(ta, solution, m.name)
            if value is None:
                continue
            ratio = sympy.cancel(value / w_in)
            if not ratio.free_symbols:
                relative[m.name] = ratio
        out.append(StateSpeeds(state.name, state.input, state.engaged, state.held, relative))
    return out
