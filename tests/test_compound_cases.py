"""gearlang/analysis/noncircular/compound.py from gear text: G(v) of a path through a
circular internal stage and a noncircular stage (Eq. 1.14-1.16, by hand below), its JSON,
and a path that would need a noncircular stage driven backwards (the inverse of its f),
which gets a note instead of a G."""

from __future__ import annotations

import pytest
import sympy

from gearlang.analysis.api import analyze

V = sympy.Symbol("v", real=True)
SPEC = """
train t {
    module 1mm
    ground frame
    body s { gear c (noncircular); gear q (teeth = 20) }
    gear d (noncircular)
    ring r (teeth = 60)
    revolute s, d -> frame
    revolute r -> frame
    mesh c -- d  g(v) = 1 + 3/10*cos(v)
    mesh q -- r
    analyze { input IN  output OUT }
}
"""


def noncircular(block_in: str, block_out: str):
    (result,) = analyze(SPEC.replace("IN", block_in).replace("OUT", block_out)).trains[0].noncircular
    return result


@pytest.mark.parametrize("block_in, G, meshes", [
    # s drives d through the external noncircular mesh: g signed negative (Eq. 1.1)
    ("s", -(1 + sympy.Rational(3, 10) * sympy.cos(V)), ["c--d"]),
    # the ring r (60) drives q (20) internally, same sense: w_s = 3 w_r, so v_s = 3v and
    # G(v) = 3 * -(1 + 3/10 cos(3v)) (the chain rule of Eq. 1.15-1.16)
    ("r", -3 * (1 + sympy.Rational(3, 10) * sympy.cos(3 * V)), ["q--r", "c--d"]),
])
def test_the_compound_ratio_is_the_chain_rule(block_in: str, G: sympy.Expr, meshes: list[str]) -> None:
    (found,) = noncircular(block_in, "d").compound
    assert sympy.simplify(found.G - G) == 0
    # v_out is the integral of G from the reference position: v_out(0) = 0, v_out' = G
    assert found.v_out.subs(V, 0) == 0 and sympy.simplify(sympy.diff(found.v_out, V) - G) == 0
    data = found.to_json()
    assert (data["input"], data["output"], data["meshes"]) == (block_in, "d", meshes)
    assert (data["G"], data["v_out"]) == (sympy.sstr(found.G), sympy.sstr(found.v_out))


def test_a_noncircular_stage_driven_backwards_gets_a_note() -> None:
    found = noncircular("d", "s")
    assert found.compound == []
    assert found.notes == ["d -> s: G(v) needs the inverse of a noncircular stage"]
