"""The assembly: one solid per body instance, placed on its axis, phased, posed.

Solids are built once per distinct GearSpec (identical planets share one) and placed by
a transformation; a compound body fuses its gears and a hub into one solid; carriers are
a plate with planet pins (a differential case with cross pins for bevel pinions,
gearlang.cad.solids.bevel_case); shafts a cylinder on their axis; racks a basic-rack bar.
A bevel-placed gear is turned about the cone apex by its orientation (`tilted`); a harmonic
drive's flexspline is built deformed where its wave generator stands (`wave_body`).
"""

from __future__ import annotations

import math
from dataclasses import field
from typing import Callable, Hashable, NamedTuple

from OCP.TopoDS import TopoDS_Shape

from gearlang.cad.layout.bevel import orientation_at
from gearlang.cad.layout.harmonic import StrainWave, wave_pose
from gearlang.cad.layout.placement import Layout, Placement
from gearlang.cad.solids.bevel_case import bevel_case_shape, case_size
from gearlang.cad.solids.cylindrical import gear_solid
from gearlang.cad.solids.flexspline import flexspline_solid, wave_generator_solid
from gearlang.cad.solids.noncircular import noncircular_solid
from gearlang.cad.solids.occ import cylinder, fused, placed, tilted
from gearlang.cad.solids.rack import rack_solid
from gearlang.cad.spec import GearSpec
from gearlang.model import BodyKind, GearKind
from gearlang.records import dataclass

PALETTE = [(0.85, 0.33, 0.10), (0.00, 0.45, 0.74), (0.93, 0.69, 0.13), (0.49, 0.18, 0.56),
           (0.47, 0.67, 0.19), (0.30, 0.75, 0.93), (0.64, 0.08, 0.18), (0.5, 0.5, 0.5)]


@dataclass
class Part:
    name: str
    body: str
    kind: BodyKind
    shape: TopoDS_Shape
    color: tuple[float, float, float]
    gears: list[str] = field(default_factory=list)


class SolidCache:
    """One built solid per distinct spec; `progress` is told each new build."""

    def __init__(self, progress: Callable[[str], None] | None = None):
        self.solids: dict[Hashable, TopoDS_Shape] = {}   # a GearSpec, or a tuple tagged with the kind
        self.progress = progress

    def gear(self, spec: GearSpec, label: str) -> TopoDS_Shape:
        if spec not in self.solids:
            self.solids[spec] = gear_solid(spec)
            if self.progress:
                self.progress(label)
        return self.solids[spec]


def build_parts(layout: Layout, angle: float = 0.0, cache: SolidCache | None = None) -> list[Part]:
    """Every body instance as a located solid at input angle `angle` (rad)."""
    cache = cache or SolidCache()
    pose = layout.pose(angle)
    parts: list[Part] = []
    colours = body_colours(layout)
    for p in layout.bodies.values():
        x, y, turn = pose[p.name]
        if layout.waves:   # a harmonic drive's flexspline and wave generator
            if is_wave_body(layout, p):
                parts.append(Part(p.name, p.body, p.kind, wave_body(layout, p, pose, cache),
                                  colours[p.name], list(p.gears)))
                continue
        shape = _body_shape(layout, p, x, y, turn, cache, angle)
        if shape is not None:
            parts.append(Part(p.name, p.body, p.kind, shape, colours[p.name], list(p.gears)))
    return parts


def _strain_of(layout: Layout, p: Placement) -> StrainWave | None:
    """The harmonic mesh body `p` is the flexspline or the wave generator of, if any."""
    for strain in layout.waves.values():
        if strain.flex in p.gears or strain.generator == p.name:
            return strain
    return None


def is_wave_body(layout: Layout, p: Placement) -> bool:
    return bool(layout.waves) and _strain_of(layout, p) is not None and len(p.gears) <= 1


def wave_body(layout: Layout, p: Placement, pose: dict, cache: SolidCache) -> TopoDS_Shape:
    """The flexspline deformed at `pose`, or the wave generator's plug, placed."""
    strain = _strain_of(layout, p)
    assert strain is not None  # build_parts calls this only when is_wave_body(layout, p)
    x, y, turn = pose[p.name]
    spec = layout.specs[strain.flex]
    flex = next(q for q in layout.bodies.values() if strain.flex in q.gears)
    z = flex.z[strain.flex]
    if p.name == strain.generator:
        key: Hashable = ("plug", strain.wave, spec.face_width)
        if key not in cache.solids:
            cache.solids[key] = wave_generator_solid(strain.wave, spec.face_width)
        return placed(cache.solids[key], x, y, z, turn)
    psi, relative = wave_pose(layout, strain, pose)
    key = ("flexspline", spec, strain.wave, relative)
    if key not in cache.solids:
        cache.solids[key] = flexspline_solid(spec, strain.wave, relative)
        if cache.progress:
            cache.progress(strain.flex)
    return placed(cache.solids[key], x, y, z, psi)


def body_colours(layout: Layout) -> dict[str, tuple[float, float, float]]:
    """Each instance's colour: one palette entry per model body, in layout order."""
    by_body: dict[str, tuple[float, float, float]] = {}
    return {p.name: by_body.setdefault(p.body, PALETTE[len(by_body) % len(PALETTE)])
            for p in layout.bodies.values()}


def gear_instance(layout: Layout, p: Placement, gear: str, x: float, y: float, turn: float,
                  cache: SolidCache, angle: float = 0.0) -> TopoDS_Shape:
    """One gear of body `p` posed at (x, y, turn); a bevel-placed one turned about the
    apex as its orientation at input angle `angle` says (gearlang.cad.layout.bevel)."""
    spec = layout.specs[gear]
    if gear in layout.cones:
        from gearlang.cad.solids.bevel import bevel_solid
        delta = layout.cones[gear]
        key = spec.with_(rim=-delta)  # a distinct cache key per cone angle
        if key not in cache.solids:
            cache.solids[key] = bevel_solid(spec, delta)
        shape = cache.solids[key]
        shape = placed(shape, x, y, gear_height(layout, p, gear), p.phase[gear] + turn)
        o = orientation_at(layout, p, angle)
        return shape if o is None else tilted(shape, x, y, o.apex, o.tilt, o.azimuth)
    if gear in layout.worms or any(w.wheel == gear for w in layout.worms.values()):
        return worm_instance(layout, p, gear, x, y, turn, cache)
    if gear in layout.noncircular:
        key = layout.noncircular[gear]
        if key not in cache.solids:
            cache.solids[key] = noncircular_solid(key)
        return placed(cache.solids[key], x, y, p.z[gear], p.phase[gear] + turn)
    if layout.train.gears[gear].kind is GearKind.RACK:
        return placed(rack_solid(spec, layout, gear), x, y, p.z[gear], turn)   # the bar's rack_turn
    return placed(cache.gear(spec, gear), x, y, p.z[gear], p.phase[gear] + turn)


def worm_instance(layout: Layout, p: Placement, gear: str, x: float, y: float, turn: float,
                  cache: SolidCache) -> TopoDS_Shape:
    """A worm on its crossed axis beside the wheel it meshes, or a worm wheel (helical
    teeth on a throated blank), posed (gearlang.cad.solids.worm, gearlang.cad.layout.worm)."""
    from gearlang.cad.layout.worm import worm_axis
    from gearlang.cad.solids.worm import helical_wheel, worm_placed, worm_solid
    spec = layout.specs[gear]
    if gear in layout.worms:
        key = ("worm", spec)
        if key not in cache.solids:
            cache.solids[key] = worm_solid(spec)
        wheel = layout.worms[gear].wheel
        mate = next(q.name for q in layout.bodies.values() if wheel in q.gears)
        origin, n, d, _ = worm_axis(layout, p.name, mate)
        return worm_placed(cache.solids[key], spec, origin, n, d, p.phase[gear] + turn)
    key = ("worm wheel", spec)
    if key not in cache.solids:
        cache.solids[key] = helical_wheel(next(w for w in layout.worms.values() if w.wheel == gear), spec)
    return placed(cache.solids[key], x, y, p.z[gear], p.phase[gear] + turn)


def gear_height(layout: Layout, p: Placement, gear: str) -> float:
    """Height of the gear's bottom face on its axis; a tilted bevel gear's is set by the
    common apex (its own apex r / tan(delta) above it) before the tilt."""
    if p.orient is not None and gear in layout.cones:
        return p.orient.apex - layout.specs[gear].pitch_radius / math.tan(layout.cones[gear])
    return p.z[gear]


def _body_shape(layout: Layout, p: Placement, x: float, y: float, turn: float,
                cache: SolidCache, angle: float = 0.0) -> TopoDS_Shape | None:
    if p.gears:
        shapes = [gear_instance(layout, p, g, x, y, turn, cache, angle) for g in p.gears]
        if len(shapes) == 1:
            return shapes[0]
        return _compound_body(layout, p, shapes, x, y)
    if p.kind is BodyKind.CARRIER:
        return _carrier(layout, p, x, y, turn)
    if p.kind is BodyKind.SHAFT:
        return _shaft(layout, p, x, y)
    return None


class Cylinder(NamedTuple):
    """A cylinder on the local z axis (mm): a hub, a shaft, a carrier plate or pin."""

    radius: float
    z0: float
    height: float


class CarrierSize(NamedTuple):
    """A carrier in its own frame (mm, rad): a plate under the planets and one pin per
    planet at its orbit radius (two radii for double planets), at the planets' angles at
    input angle 0."""

    plate: Cylinder
    pin: Cylinder
    orbit: tuple[float, ...]
    pin_angles: tuple[float, ...]


def hub_size(layout: Layout, p: Placement) -> Cylinder:
    """A compound body's hub: inside the smallest root circle, spanning all its faces."""
    specs = [layout.specs[g] for g in p.gears]
    low = min(p.z[g] for g in p.gears)
    high = max(p.z[g] + s.face_width for g, s in zip(p.gears, specs))
    return Cylinder(0.7 * min(s.root_radius for s in specs if not s.internal), low, high - low)


def carrier_size(layout: Layout, p: Placement) -> CarrierSize | None:
    """The plate and pins of carrier `p`, sized by its first planet (the pins by the
    smallest root); None without planets."""
    planets = [q for q in layout.bodies.values() if q.carrier == p.name and q.orient is None]
    if not planets:
        return None
    gear = planets[0].gears[0]
    spec = layout.specs[gear]
    z_face = planets[0].z[gear]
    thickness = max(0.3 * spec.face_width, 2 * spec.module)
    gap = 0.1 * spec.face_width
    pin = 0.35 * min(layout.specs[q.gears[0]].root_radius for q in planets)
    orbits = tuple(q.orbit_radius for q in planets)
    angles = tuple(q.orbit_angle for q in planets)
    radius = max(orbits) + 1.2 * pin
    lowest = min((z for q in layout.bodies.values() for z in q.z.values()), default=z_face)
    if z_face > lowest + 1e-9:   # gears on a plane below (Simpson's front set): plate above
        top = z_face + spec.face_width
        return CarrierSize(Cylinder(radius, top + gap, thickness),
                           Cylinder(pin, top, gap + thickness / 2), orbits, angles)
    return CarrierSize(Cylinder(radius, z_face - gap - thickness, thickness),
                       Cylinder(pin, z_face - gap - thickness / 2, gap + thickness / 2),
                       orbits, angles)


def shaft_size(layout: Layout, p: Placement | None = None) -> Cylinder:
    """A shaft: 3 modules of the finest gear in radius, under the gear faces; shafts on one
    axis (a gearbox's input and output) stacked one below the other."""
    specs = list(layout.specs.values())
    module = min(s.module for s in specs) if specs else 1.0
    length = max((s.face_width for s in specs), default=10.0) * 2
    shafts = [q for q in layout.bodies.values() if q.kind is BodyKind.SHAFT]
    below = 0 if p is None else sum(1 for q in shafts[:shafts.index(p)] if math.hypot(q.x - p.x, q.y - p.y) < 1e-9)
    plates = [size.plate for q in layout.bodies.values() if q.kind is BodyKind.CARRIER
              for size in [carrier_size(layout, q)] if size is not None]
    top = min([-0.1 * length] + [plate[1] - 0.05 * length for plate in plates])   # under the plates
    return Cylinder(3 * module, top - length - length * 1.1 * below, length)


def carrier_shape(plate: Cylinder, pin: Cylinder, orbit: tuple[float, ...],
                  pin_angles: tuple[float, ...]) -> TopoDS_Shape:
    """The plate with its pins fused on, in the carrier's own frame (pin k at radius
    orbit[k], angle pin_angles[k])."""
    pins = [placed(cylinder(*pin), r * math.cos(a), r * math.sin(a), 0.0, 0.0)
            for r, a in zip(orbit, pin_angles)]
    return fused([cylinder(*plate)] + pins)


def _compound_body(layout: Layout, p: Placement, shapes: list[TopoDS_Shape], x: float,
                   y: float) -> TopoDS_Shape:
    """Several gears on one body: joined by a hub inside the smallest root circle."""
    return fused([placed(cylinder(*hub_size(layout, p)), x, y, 0.0, 0.0)] + shapes)


def _carrier(layout: Layout, p: Placement, x: float, y: float, turn: float) -> TopoDS_Shape | None:
    """A plate under the planets with one pin per planet, turned with the carrier; a
    differential case when the planets are bevel pinions."""
    case = case_size(layout, p)
    if case is not None:
        return placed(bevel_case_shape(case), x, y, 0.0, turn)
    size = carrier_size(layout, p)
    return None if size is None else placed(carrier_shape(*size), x, y, 0.0, turn)


def _shaft(layout: Layout, p: Placement, x: float, y: float) -> TopoDS_Shape:
    """A shaft: a cylinder on its axis under the gear faces."""
    return placed(cylinder(*shaft_size(layout, p)), x, y, 0.0, 0.0)
