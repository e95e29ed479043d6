"""The layout's data: a Placement per body instance, the PairFigures of each mesh, and the
Layout that holds them and poses every body at an input angle; with the small helpers
every layout step shares (a body's base and copies, a gear's pitch fraction u, which
instances mesh, one input pitch).

Everything else in gearlang.cad.layout fills these in (build.build_layout runs the steps
in order); the solids, checks and codegen read them. No OCP import here.
"""

from __future__ import annotations

import math
from dataclasses import field
from typing import Callable

from gearlang.cad.spec import MM, GearSpec
from gearlang.model import BodyKind, MeshKind, Train
from gearlang.records import dataclass


@dataclass
class PairFigures:
    """One mesh: operating centre distance and pitch radii (mm), backlash (mm, on the
    operating pitch circle), and where they came from."""

    a: str
    b: str
    kind: MeshKind
    center_distance: float
    pitch_radius_a: float
    pitch_radius_b: float
    backlash: float
    source: str
    opened_backlash: float = 0.0  # mm on the operating pitch circle, from the centre distance
    tip_shortening: float = 0.0   # k (modules) the analysis takes off both tips (ISO 21771)


@dataclass(frozen=True)
class Orientation:
    """A bevel body turned about the apex (x, y, apex) of its axle: by -tilt about y,
    then by azimuth about the axle (rad); at input angle 0 (gearlang.cad.layout.bevel)."""

    apex: float
    tilt: float
    azimuth: float = 0.0


@dataclass
class Placement:
    """One body instance in the assembly, at input angle 0 and moving with it."""

    name: str               # body name, planets `planet[1]`..
    body: str               # the model body
    kind: BodyKind
    gears: list[str]
    x: float = 0.0          # axis position, mm
    y: float = 0.0
    phase: dict[str, float] = field(default_factory=dict)   # gear -> phi (rad)
    z: dict[str, float] = field(default_factory=dict)       # gear -> bottom face height
    carrier: str | None = None   # for planets: the carrier instance they revolve with
    orbit_angle: float = 0.0     # planets: angle of the axis about the carrier axis
    orbit_radius: float = 0.0
    ratio: float = 0.0           # speed / input speed (absolute; a bevel-placed body's
                                 # spin about its own axis, a bevel pinion's relative to its carrier)
    placed: bool = False
    orient: Orientation | None = None  # placed by a bevel mesh: turned about the common apex
    turn: Callable[[float], float] | None = None  # a turn not linear in the input angle
    rack_turn: float = 0.0  # a rack: its bar turned about z (rad), teeth along its local +y
                            # toward its pinion: 0 below the pinion, pi above it
    slide: float = 0.0      # a rack: the direction (rad from the base's +X) its speed, the
                            # analysis' v, is measured along (gearlang.cad.layout.axes.rack_slots)


@dataclass
class Layout:
    """A train laid out: GearSpecs, pair figures and a Placement per body instance."""

    train: Train
    specs: dict[str, GearSpec]
    pairs: list[PairFigures]
    bodies: dict[str, Placement]
    input: str | None
    notes: list[str] = field(default_factory=list)
    cones: dict[str, float] = field(default_factory=dict)   # bevel gear -> pitch cone angle
    analysis: object = None   # the TrainAnalysis the centre distances came from, if any
    noncircular: dict = field(default_factory=dict)   # gear -> profiles.noncircular.NoncircularGear
    waves: dict = field(default_factory=dict)   # flexspline gear -> layout.harmonic.StrainWave
    # bevel placements in order: (placed instance, its gear, new instance, its gear)
    bevel_walk: list[tuple[str, str, str, str]] = field(default_factory=list)
    worms: dict = field(default_factory=dict)   # worm gear -> layout.worm.WormPair

    def pose(self, angle: float) -> dict[str, tuple[float, float, float]]:
        """(x, y, rotation) of every body instance at input angle `angle` (rad); a rack
        slides by its ratio (mm/rad) along its `slide` direction instead of turning, its
        rotation the fixed `rack_turn` of its bar."""
        out = {}
        for p in self.bodies.values():
            x, y = self.axis_at(p, angle)
            if p.kind is BodyKind.RACK:
                travel = p.ratio * MM * angle
                out[p.name] = (x + travel * math.cos(p.slide), y + travel * math.sin(p.slide), p.rack_turn)
            else:
                out[p.name] = (x, y, p.ratio * angle if p.turn is None else p.turn(angle))
        return out


    def axis_at(self, p: Placement, angle: float) -> tuple[float, float]:
        """Where body instance `p`'s axis is at input angle `angle` (rad): a planet's carried
        round its carrier's axis by the carrier's turn, any other where it was placed."""
        if p.carrier is None:
            return p.x, p.y
        c = self.bodies[p.carrier]
        orbit = p.orbit_angle + c.ratio * angle
        return c.x + p.orbit_radius * math.cos(orbit), c.y + p.orbit_radius * math.sin(orbit)


def carrier_bodies(train: Train) -> set[str]:
    """Bodies that carry planets: declared `carrier`s, and any other body another body turns
    on (a ring whose body is also the carrier of a set, `C1 = R2`), the ground excepted."""
    out = {name for name, b in train.bodies.items() if b.kind is BodyKind.CARRIER}
    out |= {j.base for j in train.joints if j.base != train.ground and j.base in train.bodies
            and j.base != j.body}
    return out


def base_of(train: Train, body: str) -> tuple[str | None, tuple[float, float] | None]:
    """The body `body` turns on (its joint's base) and its given axis position (mm), if any."""
    for joint in train.joints:
        if joint.body == body:
            pos = None
            if joint.position is not None:
                pos = tuple(float(train.bind(v)) * MM for v in joint.position)
            return joint.base, pos  # type: ignore[return-value]
    return None, None


def copies(layout: Layout, body: str) -> list[Placement]:
    """Every instance of model body `body` (the planets `planet[1]`.. of one body)."""
    return [p for p in layout.bodies.values() if p.body == body]


def pitch_fraction(gamma: float, phi: float, teeth: int) -> float:
    """u = (gamma - phi) z / 2 pi mod 1: how many pitches direction `gamma` lies past the
    gear's tooth 0 (space 0 of an internal gear) at phase `phi` (gearlang.cad.layout.phases)."""
    return ((gamma - phi) * teeth / (2 * math.pi)) % 1.0


def bevel_instances(layout: Layout, pair: PairFigures) -> list[tuple[str, str]]:
    """Every instance pair of a bevel mesh: all copies share the apex and mesh."""
    return [(pa.name, pb.name) for pa in layout.bodies.values() if pair.a in pa.gears
            for pb in layout.bodies.values() if pair.b in pb.gears and pb.name != pa.name]


def mesh_instances(layout: Layout, pair: PairFigures) -> list[tuple[str, str]]:
    """The instance pairs of `pair` that are in mesh: axes at the centre distance (every
    pair of a bevel mesh)."""
    if pair.kind is MeshKind.BEVEL:
        return bevel_instances(layout, pair)
    out = []
    for pa in layout.bodies.values():
        if pair.a not in pa.gears:
            continue
        for pb in layout.bodies.values():
            if pair.b in pb.gears and in_mesh(pa, pb, pair):
                out.append((pa.name, pb.name))
    return out


def in_mesh(pa: Placement, pb: Placement, pair: PairFigures) -> bool:
    """Whether placed instances `pa` and `pb` are in mesh by `pair`: their axes at the
    centre distance; a pinion's axis at it from its rack's pitch line, on the side the
    bar's teeth face (its local +y), anywhere along the bar."""
    if pair.kind is MeshKind.RACK and BodyKind.RACK in (pa.kind, pb.kind):
        rack, gear = (pa, pb) if pa.kind is BodyKind.RACK else (pb, pa)
        d = -(gear.x - rack.x) * math.sin(rack.rack_turn) + (gear.y - rack.y) * math.cos(rack.rack_turn)
    else:
        d = math.hypot(pa.x - pb.x, pa.y - pb.y)
    return abs(d - pair.center_distance) < 1e-6 * max(1.0, pair.center_distance)


def input_pitch(layout: Layout) -> float:
    """One tooth pitch of the input body's first gear (2 pi / z), in input angle."""
    name = layout.input
    for p in layout.bodies.values():
        if p.name == name and p.gears:
            return 2 * math.pi / layout.specs[p.gears[0]].teeth
    z = min((s.teeth for s in layout.specs.values()), default=20)
    return 2 * math.pi / z
