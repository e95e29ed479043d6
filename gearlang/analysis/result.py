"""Result dataclasses of the analysis: what the report, the constraints and the JSON read.

Conventions (printed in every report): g = w_out / w_in (Eq. 1.1), negative for a
reversal; i = w_in / w_out. Speeds are rad/s, torques N*m, powers W, positions metres.
Speed symbols are `w_<body>`, torque symbols `T_<body>` (see `speed_symbol`): dots of
qualified names become `__`, an expanded planet `planet[2]` becomes `planet_2`.
Everything is exact sympy; "symbolic" values keep the train's params as symbols,
"exact" values have every bound param substituted.
"""

from __future__ import annotations

from dataclasses import field
from typing import TYPE_CHECKING, Any, Iterable, Mapping

import sympy

from gearlang.diagnostics import Diagnostic
from gearlang.display import Displayable
from gearlang.records import dataclass
from gearlang.source import Span
from gearlang.exact import as_expr

if TYPE_CHECKING:  # pragma: no cover - typing only
    from gearlang.model import Model, Train

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


def symbol_name(body: str) -> str:
    """A body's name as a sympy-readable identifier: `front.sun` -> `front__sun`,
    `planet[2]` -> `planet_2`."""
    return body.replace(".", "__").replace("[", "_").replace("]", "")


def speed_symbol(body: str) -> sympy.Symbol:
    """The angular speed (rad/s; a rack's linear speed, m/s) of a body: `w_<body>`."""
    return sympy.Symbol(f"w_{symbol_name(body)}")


def torque_symbol(body: str) -> sympy.Symbol:
    """The external torque (N*m; a rack's force, N) acting on a body: `T_<body>`."""
    return sympy.Symbol(f"T_{symbol_name(body)}")


@dataclass(frozen=True, slots=True)
class Mobility:
    """Grübler's count (Eq. 1.2) beside the true mobility from the rank of the velocity
    constraints."""

    grubler: int | Expr
    """M = 3(n - k - 1) + sum f_j over the expanded graph (Eq. 1.2); may be negative."""
    effective: int
    """The true mobility: unknown speeds minus the rank of the velocity constraints."""
    redundant_constraints: int
    """effective - grubler when positive (e.g. k - 1 redundant planets), else 0."""
    idle: int
    """Freedoms left with every ground-jointed member held (a planet spinning on its pin
    unmeshed); these are part of `effective`."""
    links: int | Expr
    """n in Eq. 1.2: bodies of the expanded graph, ground included (in the planet count
    when it is a free param)."""
    pairs: int | Expr
    """k in Eq. 1.2: joints, meshes and joins (a join of m bodies counts m - 1 pairs)."""
    freedoms: int | Expr
    """sum f_j in Eq. 1.2 (revolute/prismatic 1, mesh 2, join 0)."""
    notes: tuple[str, ...] = ()
    """Plain-language remarks (redundant planets, symbolic count analysed once, ...)."""


@dataclass(frozen=True, slots=True)
class Relation:
    """One velocity constraint, written `expr == 0` in the `w_<body>` symbols."""

    expr: Expr
    """The left side; the relation is expr == 0 (params symbolic)."""
    kind: str
    """"willis" (mesh relative to a moving carrier, Eq. 1.20-1.23), "fixed-axis"
    (carrier = ground, Eq. 1.1/1.17), "rack", "bevel", "worm" (z1 = the starts), "join", "clutch", "brake", "held"."""
    bodies: tuple[str, ...]
    """The bodies whose speeds appear (gear bodies first, then the carrier)."""
    carrier: str | None
    """The transfer body the mesh is written relative to (None for joins and brakes)."""
    source: str
    """What the relation comes from: a mesh name `a--b`, a join, a shift element name."""
    equation: str
    """The seed equation it implements, e.g. "Eq. 1.20-1.22"."""
    span: Span | None
    """Where the constraint was declared."""


@dataclass(frozen=True, slots=True)
class Stage:
    """One mesh of a fixed-axis path (Eq. 1.17): driver -> driven with g = -/+ N_a / N_b."""

    driver: str
    """The driving gear's name."""
    driven: str
    """The driven gear's name."""
    g: Expr
    """w_driven / w_driver, signed (params symbolic)."""
    span: Span | None
    """The mesh's span."""


@dataclass(frozen=True, slots=True)
class CompoundForm:
    """The product form of a fixed-axis train (Eq. 1.17-1.18)."""

    stages: tuple[Stage, ...]
    """The meshes from input to output, in order."""
    idlers: tuple[str, ...]
    """Bodies whose single gear both drives and is driven: their teeth cancel, each
    one flips the sign only."""
    driver_teeth: tuple[Expr, ...]
    """Teeth of each driving gear (numerator of Eq. 1.18)."""
    driven_teeth: tuple[Expr, ...]
    """Teeth of each driven gear (denominator of Eq. 1.18)."""
    sign: int
    """(-1)^(number of external meshes)."""
    g: Expr
    """The product sign * prod(driver) / prod(driven) (params symbolic)."""


@dataclass(frozen=True, slots=True)
class Ratio(Displayable):
    """The net ratio between an input and an output with some members held."""

    input: str
    """The driving body."""
    output: str
    """The driven body."""
    held: tuple[str, ...]
    """Members held still (besides ground)."""
    state: str | None
    """The named state whose shift elements were engaged, if any."""
    engaged: tuple[str, ...]
    """The shift elements engaged (the state's, or given directly)."""
    g_symbolic: Expr
    """w_out / w_in with params as symbols (Eq. 1.1)."""
    i_symbolic: Expr | None
    """w_in / w_out with params as symbols; None when g = 0."""
    g: Expr
    """w_out / w_in with every bound param substituted: exact (Rational if all bound)."""
    i: Expr | None
    """w_in / w_out, exact; None when g = 0 (the output stands still)."""
    product: CompoundForm | None = None
    """The product form of Eq. 1.18 when the path is fixed-axis."""
    span: Span | None = None
    """The analyze block, state or requirement that asked for it."""
    written: tuple[str, str, tuple[str, ...]] | None = None
    """(input, output, held) as the analyze block wrote them (a gear's name where `input`
    and `output` give its body); None when not asked for by a block."""
    block: int | None = None
    """The 1-based index of the `analyze` block that asked for it, if one did."""

    @property
    def setting(self) -> str:
        """`sun -> arm, held annulus` or `input -> output in first`: what the ratio is of."""
        out = f"{self.input} -> {self.output}"
        if self.held:
            out += f", held {', '.join(self.held)}"
        if self.state:
            out += f" in {self.state}"
        elif self.engaged:
            out += f", engaged {', '.join(self.engaged)}"
        return out

    def __repr__(self) -> str:
        return f"<Ratio {self.setting}: g = {self.g}, i = {self.i}>"


@dataclass(frozen=True, slots=True)
class SpeedTableRow:
    """One row of the 2-dof speed table (Table 1.3): an output's speed from two inputs."""

    inputs: tuple[str, str]
    """The two bodies whose speeds are given."""
    output: str
    """The body whose speed is found."""
    expr: Expr
    """w_output in the two inputs' `w_` symbols (params symbolic)."""
    exact: Expr
    """The same with bound params substituted."""


@dataclass(frozen=True, slots=True)
class TorqueRelation:
    """Static torques of the loaded members from virtual work (Eq. 1.24-1.26)."""

    members: tuple[str, ...]
    """The members carrying external torques (inputs, outputs, held members, ground)."""
    reference: str
    """The member whose torque the others are expressed in (usually the first input)."""
    torques: Mapping[str, Expr]
    """T_member in terms of T_reference (params symbolic); ground's reaction included."""
    relation: Expr | None
    """A relation of the `T_` symbols equal to 0: for a 2-dof set of sun, arm and ring the
    force-eliminated form of Eq. 1.25b; otherwise sum T (when `sum_zero`), or None."""
    sum_zero: bool
    """True when the members' torques sum to zero exactly with no reaction left for the
    ground (a coaxial train, Eq. 1.26); False when the ground takes a reaction (fixed axes)."""
    state: str | None = None
    """The named state these torques hold in (its brakes carry reactions), or None."""
    blocks: tuple[int, ...] = ()
    """The 1-based indices of the `analyze` blocks whose question gives these torques
    (empty: the train's main members, asked by no block)."""
    one_torque: bool = True
    """Whether the ground's reaction is one torque about one direction: False where a bevel,
    worm or crossed mesh turns an axis, or a rack (a force) is among the members; then the
    members' torques are about different axes and are not summed."""


@dataclass(frozen=True, slots=True)
class StateResult:
    """A named state of a transmission: its mobility and ratio."""

    name: str
    """The state's name."""
    engaged: tuple[str, ...]
    """Shift elements engaged in this state."""
    mobility: int
    """The true mobility with those elements engaged (1 for a usable state)."""
    ratio: Ratio | None
    """input -> output ratio in this state; None when the state locks the input or leaves
    the output undetermined."""
    span: Span | None
    """The state's declaration."""
    input: str | None = None
    """The input the verdict and ratio are about (the block's), None when no block asks."""
    output: str | None = None
    """The output they are about (the block's first output)."""
    held: tuple[str, ...] = ()
    """The block's held members, held in this state too."""
    block: int | None = None
    """The 1-based index of the `analyze` block that asked about this state, or None."""
    verdict: str = ""
    """"ratio" (the output follows the input), "locks" (the input, or everything, cannot
    turn), "free" (the output does not follow the input alone), "inputs" (a block of several
    inputs, as many as the state's freedoms: the output follows them together), or "" when
    no input and output were known (judged on the mobility alone)."""
    inputs: tuple[str, ...] = ()
    """A block of several inputs: all of them (`input` is None then)."""


@dataclass(frozen=True, slots=True)
class BodyMotion:
    """A body's speed, torque and power under the `drive` conditions."""

    body: str
    """The body (expanded planets appear as `planet[1]` ...)."""
    speed: Expr | None
    """rad/s (m/s for a rack), exact; None if the drives do not fix it."""
    torque: Expr | None
    """External torque on the body, N*m (N for a rack); 0 for internal members."""
    power: Expr | None
    """torque * speed, W (positive: power flows into the train)."""
    block: int | None = None
    """The 1-based index of the `analyze` block whose `drive` lines these are."""
    state: str | None = None
    """The state the block's drives were taken in (its elements engaged), or None."""


@dataclass(frozen=True, slots=True)
class InstantCenter:
    """The instant centre of two bodies of a parallel-axis train (seed §1.8)."""

    bodies: tuple[str, str]
    """The pair (order as in the graph)."""
    kind: str
    """"primary" (a joint or a mesh's pitch point) or "secondary" (Aronhold-Kennedy)."""
    relative_to: str
    """The body whose frame the position is measured in (the ground, for a train with
    fixed axes; the carrier for a planet's pair)."""
    position: Expr | None
    """Coordinate along the line of centres from the main axis (metres, or in units of the
    module / tooth counts when no module is known), when every axis lies on it (the x
    axis); None at infinity (relative g = 1) or when the axes are not collinear."""
    source: str
    """"revolute", "mesh", "kennedy"."""
    equation: str
    """E.g. "Eq. 1.4-1.5" for pitch points."""
    unit: str = "m"
    """"m" when every gear has a module; "module" when positions are in module units."""
    point: tuple[Expr, Expr] | None = None
    """(x, y) in the ground's frame, in the same unit; None at infinity."""


@dataclass(frozen=True, slots=True)
class PitchPointVelocity:
    """The pitch point of a mesh and its velocity, the route of Eq. 1.20-1.22."""

    mesh: str
    """The mesh `a--b`."""
    radius: Expr
    """The pitch point's distance from the main axis (pitch radii, Eq. 1.5)."""
    velocity: Expr
    """Tangential velocity of the pitch point from body a's side (in `w_` symbols)."""
    velocity_b: Expr
    """The same point's velocity from body b's side; equal to `velocity` by closure."""
    equation: str
    """"Eq. 1.20a", "Eq. 1.22", ..."""
    unit: str = "m"
    """"m", or "module" when `radius` is in module units (a gear without a module)."""
    point: tuple[Expr, Expr] | None = None
    """The pitch point (x, y) in the ground's frame when the axes are not on one line."""


@dataclass(repr=False)
class TrainAnalysis(Displayable):
    """Everything the analysis knows about one train. Other rooms fill the list slots.
    In a notebook it shows the train's report (gearlang.display)."""

    train: "Train"
    """The model train analysed."""
    bodies: tuple[str, ...]
    """Bodies of the expanded graph (planets `planet[1]`..`planet[k]`), ground first."""
    graph: Any
    """The `MechanismGraph` (gearlang.analysis.kinematics.graph) the results come from."""
    mobility: Mobility
    """Grübler and the true mobility (Eq. 1.2)."""
    relations: list[Relation]
    """The velocity constraints, one per mesh/join (Willis, Eq. 1.20-1.23)."""
    independent: tuple[str, ...]
    """Bodies whose speeds were chosen as free unknowns in `speeds`."""
    speeds: dict[str, Expr]
    """Every body's speed in the `independent` `w_` symbols, only ground held."""
    ratios: list[Ratio] = field(default_factory=list)
    """Ratios asked for by `analyze` blocks (each input to each output)."""
    speed_relation: Expr | None = None
    """For a 2-dof train: the linear relation of its main members' speeds (Eq. 1.23c)."""
    speed_table: list[SpeedTableRow] = field(default_factory=list)
    """For a 2-dof train: every choice of two inputs and one output (Table 1.3)."""
    torque_relations: list[TorqueRelation] = field(default_factory=list)
    """Static torques from power balance (Eq. 1.24-1.26)."""
    states: list[StateResult] = field(default_factory=list)
    """Each named state's mobility and ratio, once per `analyze` block that asks about it
    (with that block's input, output and held members), else once with no block."""
    motions: list[BodyMotion] = field(default_factory=list)
    """Drive conditions propagated to every body (speed, torque, power), for each block
    with `drive` lines (and each of its states)."""
    instant_centers: list[InstantCenter] = field(default_factory=list)
    """Every pair's instant centre (parallel-axis trains, seed §1.8)."""
    pitch_points: list[PitchPointVelocity] = field(default_factory=list)
    """Pitch-point velocities, the route of Eq. 1.20-1.22."""
    notes: list[str] = field(default_factory=list)
    """Plain-language remarks for the report."""
    diagnostics: list[Diagnostic] = field(default_factory=list)
    """Findings of the kinematics room for this train."""
    constraints: list[Any] = field(default_factory=list)
    """Filled by gearlang.analysis.constraints.conditions.check_train."""
    circulating_power: list[Any] = field(default_factory=list)
    """Filled by gearlang.analysis.power.circulating_power."""
    requirements: list[Any] = field(default_factory=list)
    """Filled by gearlang.analysis.requirements.evaluate."""
    pairs: list[Any] = field(default_factory=list)
    """Filled by gearlang.analysis.geometry.pairs.analyze_pairs."""
    noncircular: list[Any] = field(default_factory=list)
    """Filled by gearlang.analysis.noncircular.transmission.analyze_noncircular."""
    efficiency: list[Any] = field(default_factory=list)
    """Filled by gearlang.analysis.losses.train.analyze_losses (mesh losses, seed §1.8)."""
    solver: Any = field(default=None, repr=False)
    """The `Closure` engine (gearlang.analysis.kinematics.closure) behind `solve` and `torques`."""

    @property
    def name(self) -> str:
        return self.train.name

    def all_ratios(self) -> list[Ratio]:
        """The ratios the analyze blocks asked for, then each state's not among them."""
        out = {r.setting: r for r in self.ratios}
        for state in self.states:
            if state.ratio is not None:
                out.setdefault(state.ratio.setting, state.ratio)
        return list(out.values())

    def summary(self) -> str:
        """`egt: mobility 2, 1 ratio`: the train in a few words (the results' repr)."""
        count = len(self.all_ratios())
        return f"{self.name}: mobility {self.mobility.effective}, {count} ratio{'s' if count != 1 else ''}"

    def __repr__(self) -> str:
        return f"<TrainAnalysis {self.summary()}, {len(self.bodies)} bodies>"

    @property
    def bound(self) -> dict[sympy.Symbol, Expr]:
        """Substitutions of every param with a value (symbol -> value)."""
        return {p.symbol: p.value for p in self.train.params.values() if p.value is not None}

    def exact(self, expr: Expr) -> Expr:
        """`expr` with the bound params substituted, simplified to a canonical form."""
        return sympy.cancel(as_expr(expr).subs(self.bound))

    def solve(self, held: Iterable[str] | str = (), engaged: Iterable[str] | str = (),
              inputs: Iterable[str] | str | None = None) -> dict[str, Expr]:
        """Speeds of every body as exact expressions in the free input speeds `w_<input>`.

        `held`: bodies held still (besides ground); `engaged`: shift element names engaged;
        `inputs`: bodies to use as the free speeds (default: chosen along the graph). Raises
        `KinematicsError` when the inputs do not match the mobility of that configuration.
        Params stay symbolic; apply `exact()` for bound values.
        """
        return self.solver.solve(held=_names(held), engaged=_names(engaged),
                                 inputs=None if inputs is None else _names(inputs))

    def torques(self, loads: Mapping[str, Expr] | None = None, held: Iterable[str] | str = (),
                engaged: Iterable[str] | str = (), members: Iterable[str] | str | None = None
                ) -> dict[str, Expr]:
        """External torques on the loaded members by virtual work (Eq. 1.24-1.26).

        `members`: the bodies carrying external torques (default: every ground-jointed
        body but the ground); held members and braked members become reaction members
        (they are released for the virtual motions). `loads`: torques known on some members
        (default: T_<first member> as a symbol). Returns T for every member and, under the
        ground's name, the ground's reaction -(sum of the others), in the loads' terms.
        """
        return self.solver.torques(loads=dict(loads or {}), held=_names(held),
                                   engaged=_names(engaged),
                                   members=None if members is None else _names(members))

    def ratio(self, input: str, output: str, held: Iterable[str] = (),
              state: str | None = None, engaged: Iterable[str] = ()) -> Ratio:
        """g = w_out/w_in and i = w_in/w_out with `held` members still (and a state's
        shift elements engaged). Raises `KinematicsError` if not 1-dof in that setting.
        One name may stand for a list of one: `held="annulus"`."""
        return self.solver.ratio(input, output, held=_names(held), state=state, engaged=_names(engaged))


@dataclass(repr=False)
class AnalysisResult(Displayable):
    """The analysis of a compiled file: one TrainAnalysis per train, and all diagnostics.
    In a notebook it shows the whole report (gearlang.display)."""

    model: "Model | None"
    """The compiled model (None when the compile failed)."""
    trains: list[TrainAnalysis]
    """In source order; empty when the compile had errors."""
    diagnostics: list[Diagnostic]
    """Compile diagnostics followed by every analysis room's findings."""

    def train(self, name: str | None = None) -> TrainAnalysis:
        """The named train's analysis (the first one by default)."""
        if name is None:
            if not self.trains:
                errors = [d for d in self.diagnostics if d.severity.value == "error"]
                raise KeyError(f"no trains were analysed: the file has {len(errors)} error"
                               f"{'s' if len(errors) != 1 else ''} (see .diagnostics), the first: "
                               f"{errors[0].located()}" if errors else "no trains were analysed: the file declares none")
            return self.trains[0]
        for train in self.trains:
            if train.name == name:
                return train
        raise KeyError(name)

    def ratio(self, input: str, output: str, held: Iterable[str] = (),
              state: str | None = None, train: str | None = None, engaged: Iterable[str] = ()) -> Ratio:
        """The ratio in the named (default: first) train; see `TrainAnalysis.ratio`."""
        return self.train(train).ratio(input, output, held=held, state=state, engaged=engaged)

    @property
    def has_errors(self) -> bool:
        return any(d.severity.value == "error" for d in self.diagnostics)

    def __repr__(self) -> str:
        path = self.model.path if self.model is not None else next(
            (d.span.file for d in self.diagnostics if d.span is not None), "<string>")
        name = path.replace("\\", "/").rsplit("/", 1)[-1] or path
        errors = sum(1 for d in self.diagnostics if d.severity.value == "error")
        if errors:
            return f"<AnalysisResult {name}: {errors} error{'s' if errors != 1 else ''}>"
        count = f"{len(self.trains)} train{'s' if len(self.trains) != 1 else ''}"
        return f"<AnalysisResult {name}: {'; '.join([count] + [t.summary() for t in self.trains])}>"


def _names(names: Iterable[str] | str) -> tuple[str, ...]:
    """A list of member names; a bare string is one name, not its letters."""
    return (names,) if isinstance(names, str) else tuple(names)


class KinematicsError(ValueError):
    """A question the mechanism cannot answer (wrong number of inputs, unknown body).

    `code` is the diagnostic code the analysis reports it under: "over-constrained" (an
    input is held or fixed by the others), "under-constrained" (the inputs leave freedom),
    or "" for a name the train does not have (the caller's slip; the front end checks specs)."""

    def __init__(self, message: str, diagnostic: Diagnostic | None = None, code: str = ""):
        super().__init__(message)
        self.diagnostic = diagnostic
        self.code = code
