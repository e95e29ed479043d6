"""Planets on their carrier: the axes of every copy of a planet body, at 2 pi k / n
round the carrier, and of planets that mesh planets (double-planet sets, Ravigneaux).

A planet meshing a central gear (a sun or the ring) rides a carrier coaxial with that
gear, at the pair's centre distance; its n copies stand at 2 pi k / n. A planet meshing a
planet of the same carrier: its orbit radius is its centre distance to a central gear it
also meshes (Eq. 1.27's coaxial condition makes every such distance agree), and its orbit
angle is the first planet's plus the angle delta that closes the triangle carrier axis /
planet / planet:

    a^2 = r_1^2 + r_2^2 - 2 r_1 r_2 cos(delta)

With no central mate the second planet sits straight outboard of the first. Which pair
places which body is decided in gearlang.cad.layout.axes. No OCP import here.
"""

from __future__ import annotations

import math

from gearlang.cad.layout.placement import Layout, PairFigures, Placement, carrier_bodies, copies


def place_planets(layout: Layout, pa: Placement, pb: Placement, carrier_body: str,
                  distance: float) -> None:
    """Every copy of planet body `pb` on carrier `carrier_body`, meshing central gear
    `pa` at `distance`: the carrier coaxial with `pa`, copy k at 2 pi k / n."""
    carrier = copies(layout, carrier_body)[0]
    if not carrier.placed:
        carrier.x, carrier.y, carrier.placed = pa.x, pa.y, True
    planets = copies(layout, pb.body)
    n = len(planets)
    for k, q in enumerate(planets):
        q.carrier = carrier.name
        q.orbit_radius = distance
        q.orbit_angle = 2 * math.pi * k / n
        q.x = carrier.x + distance * math.cos(q.orbit_angle)
        q.y = carrier.y + distance * math.sin(q.orbit_angle)
        q.placed = True


def place_central(layout: Layout, pa: Placement, pb: Placement) -> None:
    """A central gear `pb` meshing planet `pa`: coaxial with the planet's carrier."""
    assert pa.carrier is not None  # axes._place_mate calls this only for a planet on its carrier
    carrier = layout.bodies[pa.carrier]
    pb.x, pb.y, pb.placed = carrier.x, carrier.y, True


def orbit_radius(layout: Layout, body: str, carrier_body: str) -> float | None:
    """The centre distance from `body`'s gears to a central gear (one not on the carrier)."""
    train = layout.train
    gears = {g for g, gear in train.gears.items() if gear.body == body}
    for pair in layout.pairs:
        for mine, other in ((pair.a, pair.b), (pair.b, pair.a)):
            if mine in gears and other not in gears:
                base = next((j.base for j in train.joints if j.body == train.gears[other].body), None)
                if base != carrier_body and train.gears[other].body not in carrier_bodies(train):
                    return pair.center_distance
    return None


def place_planet_mate(layout: Layout, pa: Placement, pb: Placement, pair: PairFigures) -> None:
    """Put every copy of planet body `pb` on `pa`'s carrier, at the triangle angle from the
    copy of `pa` with the same index (copies spread at 2 pi k / n round the carrier)."""
    copies_a, copies_b = copies(layout, pa.body), copies(layout, pb.body)
    assert pa.carrier is not None  # axes._place_mate calls this only for a planet on its carrier
    carrier = layout.bodies[pa.carrier]
    r1, a = pa.orbit_radius, pair.center_distance
    r2 = orbit_radius(layout, pb.body, carrier.body)
    if r2 is None:
        r2, delta = r1 + a, 0.0
    else:
        cos_delta = (r1 * r1 + r2 * r2 - a * a) / (2 * r1 * r2)
        if abs(cos_delta) > 1 + 1e-12:   # the analysis' `coaxial` error refuses the build
            layout.notes.append(f"the planets of `{pair.a} -- {pair.b}` cannot reach each other "
                                f"(orbit radii {r1:.4g} and {r2:.4g} mm, centre distance {a:.4g} mm)")
        delta = math.acos(max(-1.0, min(1.0, cos_delta)))
    start = pa.orbit_angle - 2 * math.pi * copies_a.index(pa) / len(copies_a)
    for k, q in enumerate(copies_b):
        q.carrier = carrier.name
        q.orbit_radius = r2
        q.orbit_angle = start + 2 * math.pi * k / len(copies_b) + delta
        q.x = carrier.x + r2 * math.cos(q.orbit_angle)
        q.y = carrier.y + r2 * math.sin(q.orbit_angle)
        q.placed = True

