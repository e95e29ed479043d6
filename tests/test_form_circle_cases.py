"""Form circle and tooth faults at their edges (gearlang/analysis/geometry/involute.py
`form_radius`, `_undercut_form`, `tip_fault`), against figures derived by hand.

- An internal gear's form circle is its base circle (the module's convention, docstring of
  `form_radius`), however few teeth it has: the external undercut construction, which a
  14-tooth external gear needs, must not be applied to a 14-tooth ring.
- A root circle of exactly no radius is a tooth fault (the spaces meet at the axis), one a
  hair above it is not.
"""

from __future__ import annotations

import math

import pytest
import sympy

from gearlang.analysis.geometry.involute import ToothGeometry, tip_fault
from test_undercut_form import Generation, _tooth

DEG = sympy.pi / 180


@pytest.mark.parametrize("z", [12, 14, 16])
def test_a_ring_with_few_teeth_starts_its_involute_at_the_base_circle(z: int) -> None:
    """The same numbers as an external gear of z teeth (which is undercut: z < 17.10, its
    involute starts at the simulated r_F > r_b), flagged internal: r_F = r_b = z cos 20deg / 2
    (m = 1), l_F = 0."""
    external, ring = _tooth(z, 20, 0), _tooth(z, 20, 0, internal=True)
    r_b = z * math.cos(math.radians(20)) / 2
    assert float(external.form_radius()) == pytest.approx(Generation(z, 20, 0).form_radius(), rel=1e-7)
    assert float(external.form_radius()) > r_b * (1 + 1e-6)     # the case is a real undercut one
    assert float(ring.form_radius()) == pytest.approx(r_b, rel=1e-15)
    assert ring.form_radius_value() == pytest.approx(r_b, rel=1e-15)
    assert float(ring.form_length()) == 0


def _deep(z: int, dedendum) -> ToothGeometry:
    """30 deg, h_a* = 1, no fillet, m = 2 mm, x = 0: r_f = m (z/2 - h_f*)."""
    m = sympy.Rational(2, 1000)
    return ToothGeometry(sympy.Integer(z), m, m, 30 * DEG, 30 * DEG, sympy.Integer(0), sympy.Integer(0),
                         sympy.Integer(1), sympy.sympify(dedendum), sympy.Integer(0), False)


def test_a_root_circle_of_exactly_no_radius_is_a_tooth_fault() -> None:
    """6 teeth, h_f* = 3: r_f = 2 (3 - 3) = 0 mm, the tooth spaces meet at the axis: a fault
    naming d_f = 0. At h_f* = 2.99, r_f = 0.02 mm; tip r_a = 8 mm outside r_b = 6 cos 30deg
    = 5.196 mm and (x = 0, z = 6 at 30 deg) not pointed: no fault."""
    zero = _deep(6, 3)
    assert zero.root_radius == 0
    assert tip_fault(zero) == "its root circle has no radius (d_f = 0 mm)"
    above = _deep(6, sympy.Rational(299, 100))
    assert float(above.root_radius) == pytest.approx(0.02e-3, rel=1e-12)
    assert tip_fault(above) is None
