"""The typed mechanism model: what the front end hands to analysis, report and cad.

Everything is exact: tooth counts are sympy Integers (or positive Symbols for
parameters without a value), lengths are sympy numbers in metres, angles in radians,
speeds in rad/s, torques in N*m, powers in W. Names are qualified by component
instance (`front.sun`). Arrays of identical planets stay one `Body` with `count`;
the analysis graph expands them. Every object keeps the span it came from.

Parameters stay symbols: `param Ns = 24` makes every use of `Ns` the Symbol `Ns`, so
relations come out symbolically; `Train.bindings()` maps each symbol that has a value
to it (SI), and `Train.bound()` is the same train with every value substituted.
A parameter without a value stays free in both.
"""

from __future__ import annotations

from dataclasses import field
from enum import Enum

from typing import TYPE_CHECKING, Union, overload

import sympy

from gearlang.display import Displayable
from gearlang.model.bindings import resolve_bindings
from gearlang.model.dump import dump_train
from gearlang.records import dataclass
from gearlang.source import Span


class BodyKind(str, Enum):
    GROUND = "ground"
    GEAR = "gear"          # a body carrying one external gear
    RING = "ring"          # a body carrying one internal gear
    RACK = "rack"          # a body carrying one rack; slides on a prismatic joint
    CARRIER = "carrier"    # arm / planet carrier / wave generator
    SHAFT = "shaft"        # a body with no teeth of its own (input, output shafts)
    COMPOUND = "compound"  # `body name { gear ...; gear ... }`: several gears, one body


class GearKind(str, Enum):
    EXTERNAL = "external"
    INTERNAL = "internal"
    RACK = "rack"
    WORM = "worm"          # a worm: `teeth` holds its starts z1, `module` its axial module


class MeshKind(str, Enum):
    EXTERNAL = "external"  # two external gears, parallel axes: relative rotation reverses
    INTERNAL = "internal"  # external with internal, parallel axes: same sense
    RACK = "rack"          # gear with rack: rotation to translation
    BEVEL = "bevel"        # intersecting axes at `shaft_angle`
    CROSSED = "crossed"    # crossed-helical, skew axes at `shaft_angle`
    WORM = "worm"          # a worm and its wheel on crossed axes (90 deg)


class Hand(str, Enum):
    LEFT = "left"
    RIGHT = "right"


class JointKind(str, Enum):
    REVOLUTE = "revolute"    # a lower pair, one freedom (Eq. 1.2)
    PRISMATIC = "prismatic"  # a lower pair, one freedom: a rack sliding on its base


class ShiftKind(str, Enum):
    CLUTCH = "clutch"  # engaged: the two members turn together
    BRAKE = "brake"    # engaged: the member is held to ground


if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


@dataclass(frozen=True, slots=True)
class ToothSystem:
    """A basic rack: pressure angle and addendum/dedendum/fillet in units of the module."""

    name: str
    pressure_angle: Expr   # radians
    addendum: Expr         # coefficient h_a* (1 for full depth)
    dedendum: Expr         # coefficient h_f* (1.25 for ISO 53)
    root_fillet: Expr      # coefficient rho_f* (0.38 for ISO 53 type A)
    span: Span


@dataclass(frozen=True, slots=True)
class Domain:
    """What `gearlang search` tries for a parameter: `12..60` (kind "range": whole numbers
    low..high, both included) or a list / series (kind "items": exact SI values)."""

    kind: str
    low: int | None
    high: int | None
    items: tuple[Expr, ...]
    unit: str                    # the values' kind: "count", "length", ...
    span: Span


@dataclass(frozen=True, slots=True)
class Param:
    """`param n = 3 "planets"`: a value, or a positive sympy Symbol when no value is given
    (`param Ns in 12..60`: no value, a `domain` that `gearlang search` tries)."""

    name: str
    symbol: sympy.Symbol
    value: Expr | None
    description: str
    span: Span
    domain: Domain | None = None

    @property
    def expr(self) -> Expr:
        return self.value if self.value is not None else self.symbol


@dataclass(frozen=True, slots=True)
class Transmission:
    """A noncircular mesh's transmission function (seed §1.15, Table 1.1).

    `form` is "g" (g(v) = dv_o/dv_i given) or "f" (v_o = f(v) given); `variable` is
    the input angle symbol bound in `expr`.
    """

    form: str
    variable: sympy.Symbol
    expr: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class Gear:
    """A toothed feature on a body; `module` is the normal module in metres."""

    name: str
    body: str
    kind: GearKind
    teeth: Expr | None           # None only for a noncircular gear given without teeth
    module: Expr | None          # metres, normal module; None if no tooth size was given
    pitch_spec: str              # "module" or "diametral_pitch": how the user gave it
    pressure_angle: Expr         # radians, normal pressure angle
    helix_angle: Expr            # radians at the pitch circle; 0 for spur
    hand: Hand | None            # None for spur
    herringbone: bool
    face_width: Expr | None      # metres
    profile_shift: Expr          # coefficient x (dimensionless)
    tooth_system: ToothSystem
    noncircular: bool
    span: Span                   # the declaration's name
    attribute_spans: dict[str, Span] = field(default_factory=dict, compare=False, hash=False)
    diameter_factor: Expr | None = None  # worms only: q = d_1 / m_x (tan gamma = z1 / q)


@dataclass(frozen=True, slots=True)
class Body:
    """A rigid link. `count` > 1 for `x n` arrays of identical, evenly spaced planets."""

    name: str
    kind: BodyKind
    gears: tuple[str, ...]
    count: Expr
    span: Span
    count_span: Span | None = field(default=None, compare=False)  # the `x n` expression


@dataclass(frozen=True, slots=True)
class Joint:
    """`revolute body -> base` or `prismatic body -> base`; `position` is the axis in the
    base's frame (metres, x along the line of centres), None where the geometry decides."""

    kind: JointKind
    body: str
    base: str
    position: tuple[Expr, Expr] | None
    span: Span


@dataclass(frozen=True, slots=True)
class Join:
    """`join a, b, c`: members rigidly connected (a fixed joint, f = 0 in Eq. 1.2)."""

    bodies: tuple[str, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Mesh:
    """`mesh a -- b`: two gears in contact, a higher pair with two freedoms (Eq. 1.2).

    `carrier` is set when the spec names it (a harmonic drive's wave generator);
    otherwise the analysis finds the body both axes are jointed to.
    """

    a: str                       # gear name
    b: str                       # gear name
    kind: MeshKind
    backlash: Expr | None        # metres, along the pitch circle
    center_distance: Expr | None # metres, operating, when the spec fixes it
    shaft_angle: Expr | None     # radians, bevel and crossed meshes
    carrier: str | None          # explicit transfer body (wave generator)
    transmission: Transmission | None
    span: Span
    efficiency: Expr | None = None  # given mesh efficiency 0 < eta <= 1 (`efficiency = 0.99`)
    friction: Expr | None = None    # mean coefficient mu (its own, or the train's `friction`)

    @property
    def name(self) -> str:
        return f"{self.a}--{self.b}"


@dataclass(frozen=True, slots=True)
class ShiftElement:
    """A clutch (between two members) or brake (a member to ground)."""

    name: str
    kind: ShiftKind
    a: str
    b: str                       # the ground's name for a brake
    span: Span


@dataclass(frozen=True, slots=True)
class State:
    """A named gear of a transmission: the shift elements it engages."""

    name: str
    engaged: tuple[str, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Drive:
    """`drive sun = 3000rpm, 40N*m`: a known speed (rad/s) and/or torque (N*m) on a body."""

    body: str
    speed: Expr | None
    torque: Expr | None
    span: Span


@dataclass(frozen=True, slots=True)
class Analysis:
    """The `analyze { ... }` block: what to compute and report. Each block is its own
    question: its inputs, outputs, held members, states, drives and tables."""

    inputs: tuple[str, ...]      # body names (a gear's name stands for its body)
    outputs: tuple[str, ...]
    held: tuple[str, ...]
    drives: tuple[Drive, ...]
    tables: tuple[str, ...]      # subset of ("speed", "torque", "power"); empty: all of them
    states: tuple[str, ...]      # the states the block takes its ratios in (empty: none engaged)
    span: Span
    every_state: bool = False
    """`states all`, or no `states` line and nothing held: `states` then lists every state
    of the train (filled in once the train's states are known)."""
    as_written: tuple[tuple[str, str], ...] = ()
    """(body, the name the block wrote for it) for its inputs, outputs and held members."""

    def written(self, body: str) -> str:
        """The name the block used for a body (a gear's name, a port), else the body's."""
        return next((name for b, name in self.as_written if b == body), body)

    def asks(self, table: str) -> bool:
        """Whether the block's report prints `table` (every table when it names none)."""
        return not self.tables or table in self.tables


# The language's vocabulary for `require` (the front end checks names against it; the
# analysis room's gearlang.analysis.requirements gives each its meaning).
MEASURE_NAMES: tuple[str, ...] = (
    "ratio", "g", "reduction", "i", "mobility", "grubler", "contact_ratio", "center_distance",
    "speed", "torque", "power", "circulating_power", "efficiency", "teeth")
CHECK_NAMES: tuple[str, ...] = (
    "planets_evenly_spaced", "planet_spacing", "coaxial", "planet_clearance",
    "fergusson_assembly", "harmonic_teeth", "assembles", "no_undercut")


MeasureOption = Union[str, tuple[str, ...], Expr]
"""A measure's option: a state's name, the held bodies' names, or a value (`block = 1`)."""


@dataclass(frozen=True, slots=True)
class Measure:
    """A quantity named in a `require`: `ratio(a -> b, held = [c], state = s)`,
    `contact_ratio(a -- b)`, `center_distance(a -- b)`, `mobility`, `speed(b)`..."""

    function: str
    args: tuple[str, ...]        # body or gear names, in order
    options: tuple[tuple[str, MeasureOption], ...]
    span: Span

    @overload
    def option(self, name: str) -> MeasureOption | None: ...
    @overload
    def option(self, name: str, default: MeasureOption) -> MeasureOption: ...

    def option(self, name: str, default: MeasureOption | None = None) -> MeasureOption | None:
        for key, value in self.options:
            if key == name:
                return value
        return default


@dataclass(frozen=True, slots=True)
class Requirement:
    """`require left OP right (+- tolerance)` or `require check_name(args)`."""

    kind: str                    # "compare" or "check"
    left: Measure | Expr | None
    op: str | None               # "==", "!=", "<", "<=", ">", ">="
    right: Measure | Expr | None
    tolerance: Expr | None
    check: str | None            # for kind == "check": e.g. "planets_evenly_spaced"
    check_args: tuple[str, ...]
    span: Span
    # written in a component: the instance's prefix (`bad.`), and the `set` statements it
    # was made through (outermost first); a check is then about that instance only
    scope: str = ""
    origin: tuple[Span, ...] = field(default=(), compare=False)
    relative: bool = False       # `+- 0.5%`: tolerance (here 1/200) times |right|


@dataclass(frozen=True, slots=True)
class Objective:
    """`minimize EXPR` / `maximize EXPR`: exact sympy in the params and one placeholder
    symbol per measure (`measures`); `unit` is its kind ("count", "length", ...)."""

    sense: str
    expr: Expr
    measures: tuple[tuple[sympy.Symbol, Measure], ...]
    text: str
    unit: str
    span: Span


@dataclass(frozen=True, slots=True)
class Search:
    """The `search { ... }` block: what `gearlang search` optimises and how many to keep."""
    objectives: tuple[Objective, ...]
    keep: int | None
    span: Span


@dataclass(frozen=True, slots=True)
class Train:
    """One `train` after elaboration: components instantiated, names qualified."""

    name: str
    ground: str
    bodies: dict[str, Body]
    gears: dict[str, Gear]
    joints: tuple[Joint, ...]
    joins: tuple[Join, ...]
    meshes: tuple[Mesh, ...]
    shift_elements: dict[str, ShiftElement]
    states: tuple[State, ...]
    analyses: tuple[Analysis, ...]
    requirements: tuple[Requirement, ...]
    params: dict[str, Param]
    span: Span
    # body name -> the `set` statements it was instantiated through (outermost first),
    # so diagnostics about a component's member can point at the call too
    origins: dict[str, tuple[Span, ...]] = field(default_factory=dict, compare=False)
    search: Search | None = None  # the `search { ... }` block, for `gearlang search`
    _cache: dict[str, dict[sympy.Symbol, Expr]] = field(   # "bindings": bindings()
        default_factory=dict, init=False, compare=False, repr=False)

    def states_of(self, block: Analysis) -> tuple[str, ...]:
        """The states a block takes its ratios in: those it lists; every state of the train
        for `states all`, or when it lists none and holds nothing; else none engaged."""
        if block.states:
            return block.states
        if self.states and (block.every_state or not block.held):
            return tuple(st.name for st in self.states)
        return ()

    def body_of(self, name: str) -> str:
        """The body a gear or body name stands for."""
        if name in self.bodies:
            return name
        return self.gears[name].body

    def rigid_groups(self) -> dict[str, str]:
        """Each body's representative once `join` has made rigid groups of them (union-find)."""
        parent: dict[str, str] = {}

        def find(body: str) -> str:
            while parent.get(body, body) != body:
                body = parent[body]
            return body

        for join in self.joins:
            first = find(join.bodies[0])
            for other in join.bodies[1:]:
                if (root := find(other)) != first:
                    parent[root] = first
        return {b: find(b) for b in set(self.bodies) | set(parent)}

    def symbols(self) -> dict[str, sympy.Symbol]:
        """The free parameters: symbols with no value."""
        return {p.name: p.symbol for p in self.params.values() if p.value is None}

    def bindings(self) -> dict[sympy.Symbol, Expr]:
        """Each parameter symbol that has a value -> that value (fully substituted, SI)."""
        cached = self._cache.get("bindings")
        if cached is None:
            cached = resolve_bindings(
                {p.symbol: p.value for p in self.params.values() if p.value is not None})
            self._cache["bindings"] = cached
        return dict(cached)

    @overload
    def bind(self, expr: None) -> None: ...
    @overload
    def bind(self, expr: Expr) -> Expr: ...

    def bind(self, expr: Expr | None) -> Expr | None:
        """`expr` with every parameter that has a value replaced by it."""
        if expr is None or not isinstance(expr, sympy.Basic):
            return expr
        bindings = self._cache.get("bindings") or self.bindings()
        return expr.xreplace(bindings)

    def bound(self) -> "Train":
        """This train with every parameter value substituted (free symbols stay)."""
        return _bind_train(self)

    def dump(self) -> str:
        return dump_train(self)


@dataclass(frozen=True, slots=True, repr=False)
class Model(Displayable):
    """A compiled file: its trains, in source order. In a notebook it shows each train's
    bodies and meshes (gearlang.display)."""

    path: str
    trains: tuple[Train, ...]

    def __repr__(self) -> str:
        trains = "; ".join(f"{t.name}: {len(t.bodies)} bodies, {len(t.meshes)} meshes"
                           for t in self.trains)
        count = f"{len(self.trains)} train{'s' if len(self.trains) != 1 else ''}"
        return f"<Model {_file_name(self.path)}: {count}{', ' + trains if trains else ''}>"

    def train(self, name: str | None = None) -> Train:
        if name is None:
            return self.trains[0]
        for train in self.trains:
            if train.name == name:
                return train
        raise KeyError(name)

    def dump(self) -> str:
        return "\n".join(dump_train(t) for t in self.trains)


def _file_name(path: str) -> str:
    """The last part of a path as the user gave it (`<string>` stays as it is)."""
    return path.replace("\\", "/").rsplit("/", 1)[-1] or path


def _bind_train(train: Train) -> Train:
    import dataclasses

    b = train.bind

    def gear(g: Gear) -> Gear:
        return dataclasses.replace(g, teeth=b(g.teeth), module=b(g.module),
                                   pressure_angle=b(g.pressure_angle), helix_angle=b(g.helix_angle),
                                   face_width=b(g.face_width), profile_shift=b(g.profile_shift))

    def mesh(m: Mesh) -> Mesh:
        t = m.transmission
        if t is not None:
            t = dataclasses.replace(t, expr=b(t.expr))
        return dataclasses.replace(m, backlash=b(m.backlash), center_distance=b(m.center_distance),
                                   shaft_angle=b(m.shaft_angle), transmission=t)

    def joint(j: Joint) -> Joint:
        pos = None if j.position is None else (b(j.position[0]), b(j.position[1]))
        return dataclasses.replace(j, position=pos)

    def analysis(a: Analysis) -> Analysis:
        drives = tuple(dataclasses.replace(d, speed=b(d.speed), torque=b(d.torque)) for d in a.drives)
        return dataclasses.replace(a, drives=drives)

    return dataclasses.replace(
        train,
        bodies={k: dataclasses.replace(v, count=b(v.count)) for k, v in train.bodies.items()},
        gears={k: gear(v) for k, v in train.gears.items()},
        joints=tuple(joint(j) for j in train.joints),
        meshes=tuple(mesh(m) for m in train.meshes),
        analyses=tuple(analysis(a) for a in train.analyses),
    )
