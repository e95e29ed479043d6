"""The help of a failed speed-ratio requirement, naming the likely slip: a speed ratio
g = w_out / w_in compared with a reduction i = w_in / w_out (Eq. 1.1: g = 1/i), or the
sign of the output's direction (an external mesh reverses it, an internal one keeps it)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import sympy

from gearlang.model import Measure

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr

RATIOS = ("ratio", "g")
REDUCTIONS = ("reduction", "i")
GENERIC = "change the spec, or the bound if it was wrong"
Holds = Callable[[Expr, str, Expr, "Expr | None"], "bool | None"]


def failed_help(text: str, left: object, measured: Expr, required: Expr, op: str,
                tolerance: Expr | None, holds: Holds) -> str:
    """`reduction(a -> b) == 2` for `ratio(a -> b) == 2` when 1/g would pass, the other sign
    when -g (or -1/g) would pass; otherwise the generic help."""
    if not isinstance(left, Measure) or left.function not in RATIOS + REDUCTIONS \
            or not (measured.is_number and required.is_number) or measured == 0:
        return GENERIC
    call = text[:text.index("(")] if "(" in text else ""
    if call != left.function:
        return GENERIC
    if holds(1 / measured, op, required, tolerance):
        other = "reduction" if left.function in RATIOS else "ratio"
        meaning = ("the speed ratio w_out / w_in; the bound fits the reduction w_in / w_out"
                   if left.function in RATIOS else
                   "the reduction w_in / w_out; the bound fits the speed ratio w_out / w_in")
        return (f"`{left.function}` is {meaning} ({sympy.sstr(1 / measured)} here): "
                f"write `{other}{text[len(call):]}`")
    if holds(-1 / measured, op, required, tolerance):
        other = "reduction" if left.function in RATIOS else "ratio"
        return (f"the bound fits the {other} ({sympy.sstr(1 / measured)} here) with the other sign: "
                f"`{left.function}` is w_out / w_in for a ratio and w_in / w_out for a reduction, "
                "and each external mesh reverses the direction (Eq. 1.1)")
    if holds(-measured, op, required, tolerance):
        return (f"only the sign differs: the output turns the other way ({sympy.sstr(measured)}; "
                "each external mesh reverses the direction, an internal one keeps it, Eq. 1.1)")
    return GENERIC
