"""The readable script's worm drives: the parameter fields and the build123d functions.

The ZI worm is an involute helical gear of z1 teeth (its starts) with helix 90 deg - gamma
(gearlang.cad.layout.worm): its GEARS entry is a helical gear's, its helix written one
level per quarter turn of the thread (as gearlang.cad.solids.worm sweeps it), so the
script's helical_gear lofts it in short pieces; its body carries the worm's frame on the
crossed axis. The wheel is a helical gear of helix gamma, its tips raised to the blank's
outside radius r_e2, cut by the throat torus (centre circle a, tube r_t = a - r_a2, at
the worm's height): its entry carries the raised profile and the throat.
"""

from __future__ import annotations

import math

from gearlang.cad.layout.placement import Layout, Placement
from gearlang.cad.layout.worm import WormPair, worm_axis
from gearlang.cad.solids.worm import LEVELS_PER_TURN
from gearlang.cad.spec import GearSpec

WORM_FUNCTIONS = '''

# ------------------------------------------------------------------------ worm drives
def worm_wheel(gear: dict) -> Solid:
    """A throated worm wheel: the helical gear of helix gamma with its tips on the blank's
    outside radius r_e2, less the throat torus round the wheel's axis whose centre circle
    (radius a, at the worm's height) is the worm's axis swept round (tube r_t = a - r_a2)."""
    a, tube, height = gear["throat"]
    torus = Solid.make_torus(a, tube, Plane.XY.offset(height))
    return helical_gear(gear) - torus


def worm_placed(solid: Solid, worm: dict, spin: float) -> Solid:
    """The worm (built on +z from 0 to its length) turned by `spin` deg about its axis,
    its middle at worm["origin"], local x along n (x_dir, towards the wheel) and local z
    along d = z x n (z_dir): the crossed axis beside its wheel."""
    frame = Plane(origin=worm["origin"], x_dir=worm["x_dir"], z_dir=worm["z_dir"])
    return frame.location * (Pos(0, 0, -worm["length"] / 2) * Rot(0, 0, spin) * solid)
'''


def _number(value: float) -> str:
    """As gearlang.cad.codegen.readable writes numbers: 12 significant digits."""
    return repr(float(f"{float(value):.12g}"))


def _triple(values: tuple[float, float, float]) -> str:
    return "(" + ", ".join(_number(v + 0.0) for v in values) + ")"   # + 0.0: no -0.0


def wheel_pair(layout: Layout, name: str) -> WormPair | None:
    """The worm pair whose wheel is `name`, None if it is no worm wheel."""
    return next((pair for pair in layout.worms.values() if pair.wheel == name), None)


def is_worm_gear(layout: Layout, name: str) -> bool:
    """Whether `name` is a worm or a worm wheel (the functions of kind "worm")."""
    return name in layout.worms or wheel_pair(layout, name) is not None


def raised_wheel(layout: Layout, name: str) -> GearSpec:
    """The wheel's spec with its tips on the blank's outside radius r_e2, as
    gearlang.cad.solids.worm.helical_wheel cuts it."""
    spec, pair = layout.specs[name], wheel_pair(layout, name)
    assert pair is not None, name
    return spec.with_(addendum=(pair.outer_radius - spec.pitch_radius) / spec.module)


def worm_helix(spec: GearSpec) -> list[tuple[float, float]]:
    """(z mm, turn rad) of the worm's thread, one level per quarter turn of its twist
    (Eq. 1.9), as gearlang.cad.solids.worm.worm_solid sweeps it."""
    n = max(1, math.ceil(abs(spec.twist) / (2 * math.pi) * LEVELS_PER_TURN))
    return [(spec.face_width * k / n, spec.twist * k / n) for k in range(n + 1)]


def wheel_fields(layout: Layout, name: str) -> list[str]:
    """The wheel entry's throat: (centre circle a, tube r_t, height of the worm's axis
    above the wheel's bottom face), mm."""
    pair, spec = wheel_pair(layout, name), layout.specs[name]
    assert pair is not None, name
    return [f"throat=({_number(pair.center_distance)}, {_number(pair.throat_radius)}, "
            f"{_number(spec.face_width / 2)})"]


def worm_body_fields(layout: Layout, p: Placement) -> list[str]:
    """A worm body's frame: its middle, n and d (gearlang.cad.layout.worm.worm_axis, at
    the wheel it meshes) and its length; none for any other body."""
    worm = next((g for g in p.gears if g in layout.worms), None)
    if worm is None:
        return []
    wheel = layout.worms[worm].wheel
    mate = next(q.name for q in layout.bodies.values() if wheel in q.gears)
    origin, n, d, _ = worm_axis(layout, p.name, mate)
    return [f"worm=dict(origin={_triple(origin)}, x_dir={_triple(n)}, z_dir={_triple(d)}, "
            f"length={_number(layout.specs[worm].face_width)})"]


def worm_comment(layout: Layout) -> list[str]:
    """The GEARS comment on worm entries (none without worm drives)."""
    if not layout.worms:
        return []
    return ["# A ZI worm: an involute helical gear of z1 teeth (its starts), helix 90 deg - gamma",
            "# (tan gamma = z1 / q), normal module m_n = m_x cos gamma; its helix levels are a",
            "# quarter turn of the thread apart. A worm wheel: helical of helix gamma, its tips on",
            "# the blank's outside radius r_e2; throat: (a, r_t, height) of the torus cut from it."]


__all__ = ["WORM_FUNCTIONS", "is_worm_gear", "raised_wheel", "wheel_fields", "wheel_pair",
           "worm_body_fields", "worm_comment", "worm_helix"]
