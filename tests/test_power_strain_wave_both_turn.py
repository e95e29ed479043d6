"""The ground-frame power of a strain wave mesh whose two gears BOTH turn (power.py
`_absolute`): what the flexspline gives the mesh and what the circular spline takes from it
differ by the wave generator's work, and neither is zero, so the "larger of the two" rule is
exercised (tests/test_power.py's harmonic case always has one of them held, at 0).

The train: the seed's strain wave mesh flex -- spline (wave generator wg) with the flexspline
and the circular spline tied by a countershaft on fixed axes: f2 (30) -- c1 (30) on cs,
c2 (20) -- s2 (40). By hand, with N_f = 200, N_c = 202:

  countershaft:  w_cs = -w_f 30/30 = -w_f,  w_s = -w_cs 20/40 = w_f / 2
  Willis row (internal, about wg):  R = N_f w_f - N_c w_s - (N_f - N_c) w_wg = 0
                 200 w_f - 101 w_f = -2 w_wg  ->  w_f = -2/99 w_wg
  loads (T = J^T lambda, mesh torque on X = -lambda dR/dw_X), T_wg = 1 at w_wg = 1:
                 on wg: lambda (N_f - N_c) = -2 lambda = -1  ->  lambda = 1/2
                 on flex: -lambda N_f = -100,  on spline: +lambda N_c = 101
  flex gives the mesh  -T_f w_f = -(-100)(-2/99) = -200/99
  spline takes from it  T_s w_s = 101 (-1/99)   = -101/99

Both axes are fixed and the carrier turns: the larger, -200/99 (written flex -- spline), the
same power the other way round written spline -- flex: +200/99. P_max / P_in = 200/99.

With N_f a free param the same algebra gives w_f = (N_f - 202)/(N_f - 101),
lambda = 1/(202 - N_f), given = -N_f/(N_f - 101), taken = -101/(N_f - 101): which is larger
depends on N_f, so the figure is gear a's (the mesh line's first gear, power.py), and it
agrees with the bound figure at N_f = 200.
"""

from __future__ import annotations

import pytest
import sympy

from gearlang.analysis.api import analyze

SPEC = """PARAM
train hw {
    module 1mm
    ground frame
    carrier wg
    body fb { gear flex (teeth = NF); gear f2 (teeth = 30) }
    body sb { ring spline (teeth = 202); gear s2 (teeth = 40) }
    body cs { gear c1 (teeth = 30); gear c2 (teeth = 20) }
    revolute wg, fb, sb, cs -> frame
    mesh MESH (wave_generator = wg)
    mesh f2 -- c1
    mesh c2 -- s2
    analyze { input wg  output fb }
}
"""


def _flow(tmp_path, written: str, teeth: str = "200", param: str = ""):
    spec = tmp_path / "hw.gear"
    spec.write_text(SPEC.replace("PARAM", param).replace("NF", teeth).replace("MESH", written),
                    encoding="utf-8")
    result = analyze(spec)
    assert "internal-error" not in {d.code for d in result.diagnostics}
    (flow,) = result.train().circulating_power
    return flow, {m.mesh: m for m in flow.meshes}


@pytest.mark.parametrize("written, sign", [("flex -- spline", -1), ("spline -- flex", 1)])
def test_both_splines_turning_the_mesh_counts_the_larger_power(tmp_path, written: str, sign: int) -> None:
    flow, meshes = _flow(tmp_path, written)
    assert flow.g == sympy.Rational(-2, 99) and flow.input_power == 1
    strain = meshes[written.replace(" ", "")]
    a, b = written.split(" -- ")
    torques = {"flex": -100, "spline": 101}
    assert (strain.torque_a, strain.torque_b) == (torques[a], torques[b])
    assert strain.absolute_power == sign * sympy.Rational(200, 99)
    assert flow.circulating_ratio == sympy.Rational(200, 99)


def test_free_flexspline_teeth_give_gear_as_figure_and_agree_when_bound(tmp_path) -> None:
    nf = sympy.Symbol("Nf")
    flow, meshes = _flow(tmp_path, "flex -- spline", teeth="Nf", param='param Nf "flex teeth"')
    figure = meshes["flex--spline"].absolute_power
    assert sympy.simplify(figure.subs({s: nf for s in figure.free_symbols}) - (-nf / (nf - 101))) == 0
    assert figure.subs({s: 200 for s in figure.free_symbols}) == sympy.Rational(-200, 99)
