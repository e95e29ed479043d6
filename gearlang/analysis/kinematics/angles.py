"""Angles of the bodies behind noncircular meshes: g of each stage at its own driver's angle.

A noncircular mesh's g(v) is a function of the angle of its driving gear `a` relative to
the mesh's carrier (seed §1.15). The closure writes it in that body's angle symbol
`v_<body>` (`v_<body>_rel_<carrier>` on a moving carrier), so every speed is the
instantaneous relation of the angles. A ratio asked from an input is then a function of
the input's angle v alone: each driver's angle is composed from the stages before it,
v_X(v) = integral_0^v (w_X / w_in) dv (Eq. 1.14), and the net ratio is the chain rule of
Eq. 1.15-1.16, G(v) = g_n(v_(n-1)(v)) ... g_1(v). Every angle is zero in the reference
position (v = 0), where the spec's g(v) starts.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable, Mapping

import sympy

from gearlang.analysis.noncircular.transmission import V, integrate_exact, signed
from gearlang.analysis.result import symbol_name
from gearlang.model import MeshKind, Transmission

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
INPUT_ANGLE = V
"""The input's angle v (the seed's v_i), the variable of every noncircular ratio G(v)."""
INTEGRATE_SECONDS = 2.0


def angle_symbol(body: str, carrier: str | None, ground: str) -> sympy.Symbol:
    """The angle of `body` relative to `carrier` (rad, zero in the reference position)."""
    if carrier is None or carrier == ground:
        return sympy.Symbol(f"v_{symbol_name(body)}", real=True)
    return sympy.Symbol(f"v_{symbol_name(body)}_rel_{symbol_name(carrier)}", real=True)


def stage_g(transmission: Transmission, kind: MeshKind, angle: sympy.Symbol) -> Expr:
    """The stage's signed g (Eq. 1.1: negative on an external mesh) at its driver's `angle`;
    the same sign rule as the noncircular pair's own analysis (a g the spec already wrote
    negative on an external mesh is taken as signed)."""
    expr = transmission.expr.subs(transmission.variable, V)
    g = sympy.diff(expr, V) if transmission.form == "f" else expr
    return signed(g, kind).subs(V, angle)


def at_input_angle(expr: Expr, angles: Mapping[sympy.Symbol, tuple[str, str]], ground: str,
                   input_body: str, coefficient: Callable[[str], Expr | None]) -> Expr:
    """`expr` (a ratio in the bodies' angle symbols) as a function of the input's angle v.

    `angles` maps each angle symbol to (body, carrier); `coefficient(body)` is
    w_body / w_in for the configuration solved, or None where the input alone does not
    fix it. An angle that cannot be composed from the input (a noncircular stage driven
    backwards would need the inverse of its f) keeps its symbol."""
    absolute: dict[str, Expr | None] = {ground: sympy.Integer(0), input_body: INPUT_ANGLE}
    busy: set[str] = set()

    def angle_of(body: str) -> Expr | None:
        """v_body(v) = integral_0^v w_body/w_in dv, after the angles it depends on."""
        if body in absolute:
            return absolute[body]
        if body in busy:
            return None
        busy.add(body)
        ratio = coefficient(body)
        found = None if ratio is None else resolve(ratio)
        absolute[body] = None if found is None or found.free_symbols & set(angles) \
            else integral(found)
        busy.discard(body)
        return absolute[body]

    def resolve(e: Expr) -> Expr | None:
        subs: dict[sympy.Symbol, Expr] = {}
        for symbol in e.free_symbols & set(angles):
            body, carrier = angles[symbol]
            a, c = angle_of(body), angle_of(carrier)
            if a is None or c is None:
                return None
            subs[symbol] = a - c
        return e.xreplace(subs) if subs else e

    partial: dict[sympy.Symbol, Expr] = {}
    for symbol in expr.free_symbols & set(angles):
        body, carrier = angles[symbol]
        a, c = angle_of(body), angle_of(carrier)
        if a is not None and c is not None:
            partial[symbol] = a - c
    return expr.xreplace(partial) if partial else expr


def integral(rate: Expr) -> Expr:
    """integral_0^v rate dv: a constant rate exactly, else sympy's antiderivative when it
    comes within INTEGRATE_SECONDS, else the integral left unevaluated (still exact)."""
    v = INPUT_ANGLE
    if v not in rate.free_symbols:
        return rate * v
    found = integrate_exact(rate, INTEGRATE_SECONDS, v) if sympy.count_ops(rate) < 80 else None
    if found is not None:
        return sympy.simplify(found) if sympy.count_ops(found) < 60 else found
    s = sympy.Dummy("s", real=True)
    return sympy.Integral(rate.xreplace({v: s}), (s, 0, v))
