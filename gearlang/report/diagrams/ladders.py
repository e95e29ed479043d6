"""The speed ladder (every main member's speed over the input's, in every state) and the
ratio ladder (each state's ratio i = w_in / w_out, the steps between successive forward
gears and the spread), from the analysis' state solutions, exact.
"""

from __future__ import annotations


import sympy

from gearlang.analysis.result import TrainAnalysis
from gearlang.records import dataclass
from gearlang.report.diagrams.members import Member, StateSpeeds, main_members, state_speeds
from gearlang.exact import as_expr


@dataclass(frozen=True, slots=True)
class SpeedLadder:
    """Rows of members, columns of states: w_member / w_input (None where free)."""

    members: tuple[Member, ...]
    states: tuple[StateSpeeds, ...]

    def value(self, member: str, state: str) -> sympy.Expr | None:
        """w_member / w_input in the state, exact; None when the state leaves it free."""
        for s in self.states:
            if s.state == state:
                return s.relative.get(member)
        raise KeyError(state)


def speed_ladder(ta: TrainAnalysis, states: list[StateSpeeds] | None = None) -> SpeedLadder | None:
    """The ladder of every main member in every state with a known input; None without
    (`states`: the state speeds when already solved)."""
    members = main_members(ta)
    states = state_speeds(ta, members) if states is None else states
    if not states:
        return None
    return SpeedLadder(tuple(members), tuple(states))


@dataclass(frozen=True, slots=True)
class RatioRung:
    """One state's ratio: i = w_in / w_out (Eq. 1.1's inverse), g = w_out / w_in."""

    state: str
    i: sympy.Expr
    g: sympy.Expr


@dataclass(frozen=True, slots=True)
class RatioLadder:
    """The forward gears from the highest ratio down, the reverse ones, the steps
    i_k / i_(k+1) between successive forward gears and the spread i_max / i_min."""

    input: str
    output: str
    forward: tuple[RatioRung, ...]
    reverse: tuple[RatioRung, ...]
    steps: tuple[sympy.Expr, ...]
    spread: sympy.Expr | None
    """Highest over lowest forward ratio; None with fewer than two forward gears."""


def ratio_ladder(ta: TrainAnalysis) -> RatioLadder | None:
    """The ladder of the states' input -> output ratios (the first block's pair); None when
    fewer than two states have a numeric ratio."""
    rungs: list[RatioRung] = []
    pair: tuple[str, str] | None = None
    seen: set[str] = set()
    for state in ta.states:
        r = state.ratio
        if r is None or r.i is None or state.name in seen:
            continue
        if pair is None:
            pair = (r.input, r.output)
        if (r.input, r.output) != pair or not as_expr(r.i).is_Rational:
            continue
        seen.add(state.name)
        rungs.append(RatioRung(state.name, r.i, r.g))
    if pair is None or len(rungs) < 2:
        return None
    forward = tuple(sorted((r for r in rungs if r.i > 0), key=lambda r: -r.i))
    reverse = tuple(r for r in rungs if r.i < 0)
    steps = tuple(a.i / b.i for a, b in zip(forward, forward[1:]))
    spread = forward[0].i / forward[-1].i if len(forward) >= 2 else None
    return RatioLadder(pair[0], pair[1], forward, reverse, steps, spread)
