"""Planets meshing planets (stdlib double_planet and ravigneaux): both planet sets ride the
carrier, at orbit radii and a triangle angle worked by hand, and the exact-outline precheck
finds every mesh clean (before gearlang.cad.planet_layout the second planet stood on a fixed
axis off the carrier and the precheck found its teeth in the ring's)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from gearlang.cad.assembly import carrier_size
from gearlang.cad.command import prepare
from gearlang.cad.refusals import layout_diagnostics
from gearlang.frontend import compile_text

ROOT = Path(__file__).resolve().parent.parent


def _layout(component: str, example: str):
    source = (f"import std.tooth_systems.iso53\nimport std.planetary.{component}\ntrain t {{\n"
              f"  tooth_system iso53\n  module 2mm\n  ground frame\n  {example}\n}}\n")
    compilation = compile_text(source, str(ROOT / "examples" / "t.gear"))
    assert compilation.model is not None, [d.message for d in compilation.diagnostics]
    model = compilation.model
    return prepare(model, model.trains[0])


# (component, example, {planet body: (orbit radius, partner, centre distance)}) by hand:
# module 2 mm, standard centre distances m (z1 + z2)/2, ring m (z_r - z_p)/2
CASES = [
    ("double_planet", "set drive = double_planet(sun = 30, ring = 84, inner = 18, outer = 21, pairs = 3)",
     "drive", {"inner": 48.0, "outer": 63.0}, ("inner", "outer", 39.0)),
    ("ravigneaux", "set gs = ravigneaux(small_sun = 24, large_sun = 30, short = 18, long = 21, planets = 3)",
     "gs", {"short": 42.0, "long": 51.0}, ("short", "long", 39.0)),
]


@pytest.mark.parametrize("component, example, prefix, radii, mate", CASES, ids=[c[0] for c in CASES])
def test_planet_sets_on_their_carrier(component, example, prefix, radii, mate) -> None:
    layout = _layout(component, example)
    planets = {name: [p for p in layout.bodies.values() if p.body == f"{prefix}.{name}"] for name in radii}
    for name, radius in radii.items():
        assert len(planets[name]) == 3
        for p in planets[name]:
            carrier = layout.bodies[p.carrier]
            assert math.hypot(p.x - carrier.x, p.y - carrier.y) == pytest.approx(radius, abs=1e-9)
    first, second, distance = mate
    r1, r2 = radii[first], radii[second]
    delta = math.acos((r1 ** 2 + r2 ** 2 - distance ** 2) / (2 * r1 * r2))   # law of cosines
    for k in range(3):
        p, q = planets[first][k], planets[second][k]
        assert math.hypot(p.x - q.x, p.y - q.y) == pytest.approx(distance, abs=1e-9)
        assert (q.orbit_angle - p.orbit_angle) == pytest.approx(delta, abs=1e-12)
    # posed, the second set still rides the carrier at its radius and its partner's distance
    posed = layout.pose(0.41)
    for k in range(3):
        (xp, yp, _), (xq, yq, _) = posed[planets[first][k].name], posed[planets[second][k].name]
        assert math.hypot(xp - xq, yp - yq) == pytest.approx(distance, abs=1e-9)
    errors = [d for d in layout_diagnostics(layout) if d.severity.value == "error"]
    assert not errors, [(d.code, d.message) for d in errors]
    carrier = next(p for p in layout.bodies.values() if p.kind.value == "carrier")
    size = carrier_size(layout, carrier)
    assert sorted(size.orbit) == sorted([radii[n] for n in radii for _ in range(3)])
