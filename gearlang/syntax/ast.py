"""The abstract syntax tree: frozen dataclasses, each with the span it was parsed from.

Built from the lark tree by `gearlang.syntax.build`; read by `gearlang.semantics`.
Expressions stay syntax here; semantics turns them into sympy objects node by node.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Union

from gearlang.records import dataclass
from gearlang.source import Span


@dataclass(frozen=True, slots=True)
class Name:
    """An identifier where it was written."""

    text: str
    span: Span


@dataclass(frozen=True, slots=True)
class Ref:
    """`front.sun`: a possibly qualified reference to a declared member."""

    parts: tuple[Name, ...]
    span: Span

    @property
    def dotted(self) -> str:
        return ".".join(p.text for p in self.parts)


# ---------------------------------------------------------------- expressions

@dataclass(frozen=True, slots=True)
class Number:
    """A bare number: a count or a ratio, kept exact (`0.3` is 3/10)."""

    value: Fraction
    span: Span


@dataclass(frozen=True, slots=True)
class Quantity:
    """A number with its unit suffix: `2mm`, `20deg`, `1500rpm`, `10/in`."""

    value: Fraction
    unit: str
    span: Span


@dataclass(frozen=True, slots=True)
class NameExpr:
    """A parameter (or constant such as `pi`) used in an expression."""

    ref: Ref
    span: Span


@dataclass(frozen=True, slots=True)
class ArgExpr:
    expr: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class ArgNamed:
    name: Name
    expr: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class ArgPath:
    """`input -> output` inside a measure such as `ratio(...)`."""

    a: Ref
    b: Ref
    span: Span


@dataclass(frozen=True, slots=True)
class ArgMesh:
    """`sun -- planet` inside a measure such as `contact_ratio(...)`."""

    a: Ref
    b: Ref
    span: Span


CallArg = Union[ArgExpr, ArgNamed, ArgPath, ArgMesh]


@dataclass(frozen=True, slots=True)
class Call:
    """`cos(v)`, `sqrt(2)`, or in a `require` a measure like `ratio(a -> b)`."""

    func: Name
    args: tuple[CallArg, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class Binary:
    op: str  # + - * / ^
    left: "Expr"
    right: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class Unary:
    op: str  # - +
    operand: "Expr"
    span: Span


@dataclass(frozen=True, slots=True)
class ListExpr:
    items: tuple["Expr", ...]
    span: Span


Expr = Union[Number, Quantity, NameExpr, Call, Binary, Unary, ListExpr]


# ---------------------------------------------------------------- statements

@dataclass(frozen=True, slots=True)
class Attr:
    """`teeth = 24` (value) or `noncircular` (a flag: value None)."""

    name: Name
    value: Expr | None
    span: Span


@dataclass(frozen=True, slots=True)
class Setting:
    """`module 2mm`: a train-wide (or component-wide) default for its gears."""

    key: Name
    value: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class Domain:
    """`12..60` (low and high, both included), or `[3, 4, 5]` / a series' name (items)."""

    low: Expr | None
    high: Expr | None
    items: Expr | None
    span: Span


@dataclass(frozen=True, slots=True)
class ParamDecl:
    name: Name
    value: Expr | None
    description: str | None
    span: Span
    domain: Domain | None = None   # `param Ns in 12..60`: searched by `gearlang search`


@dataclass(frozen=True, slots=True)
class GroundDecl:
    name: Name
    span: Span


@dataclass(frozen=True, slots=True)
class GearDecl:
    """`gear sun (teeth = 24)`, `ring annulus (...)`, `rack r (...)`, `... x n`."""

    kind: Name  # gear | ring | rack
    name: Name
    attrs: tuple[Attr, ...]
    count: Expr | None
    span: Span


@dataclass(frozen=True, slots=True)
class SimpleBody:
    """One name of `carrier arm` or `shaft input, output`."""

    name: Name
    attrs: tuple[Attr, ...]


@dataclass(frozen=True, slots=True)
class BodiesDecl:
    kind: str  # carrier | shaft
    bodies: tuple[SimpleBody, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class BodyDecl:
    """`body s2 { gear g3 (...); gear g4 (...) }`: one rigid body, several gears."""

    name: Name
    attrs: tuple[Attr, ...]
    gears: tuple[GearDecl, ...]
    count: Expr | None  # `body planet { ... } x 3`: identical stepped planets
    span: Span


@dataclass(frozen=True, slots=True)
class JointStmt:
    kind: Name  # revolute | prismatic
    members: tuple[Ref, ...]
    base: Ref
    position: tuple[Expr, ...] | None  # (distance,) or (x, y)
    span: Span


@dataclass(frozen=True, slots=True)
class JoinStmt:
    members: tuple[Ref, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class TransmissionDecl:
    """`g(v) = 1 + 3/10*cos(v)` or `v_o(v) = ...` after a mesh."""

    func: Name
    variable: Name
    expr: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class MeshStmt:
    a: Ref
    b: Ref
    attrs: tuple[Attr, ...]
    transmission: TransmissionDecl | None
    span: Span


@dataclass(frozen=True, slots=True)
class ClutchStmt:
    name: Name
    a: Ref
    b: Ref
    span: Span


@dataclass(frozen=True, slots=True)
class BrakeStmt:
    name: Name
    a: Ref
    span: Span


@dataclass(frozen=True, slots=True)
class StateEntry:
    name: Name
    elements: tuple[Ref, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class StatesBlock:
    entries: tuple[StateEntry, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class SetArg:
    name: Name | None  # None: positional
    value: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class SetStmt:
    """`set front = simple_planetary(sun = 30, ring = 72)`: a component instance."""

    name: Name
    component: Ref
    args: tuple[SetArg, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class PortItem:
    """`sun` (a member exposed under its own name) or `input = stage1.sun` (re-exported)."""

    name: Name
    target: Ref | None


@dataclass(frozen=True, slots=True)
class PortStmt:
    items: tuple[PortItem, ...]
    span: Span

    @property
    def names(self) -> tuple[Name, ...]:
        return tuple(item.name for item in self.items)


@dataclass(frozen=True, slots=True)
class AnalyzeRefs:
    key: Name  # input(s) | output(s) | held | hold | table(s) | state(s)
    refs: tuple[Ref, ...]
    span: Span
    every: bool = False  # `states all`: every state of the train (refs empty)


@dataclass(frozen=True, slots=True)
class AnalyzeDrive:
    ref: Ref
    values: tuple[Expr, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class AnalyzeBlock:
    items: tuple[AnalyzeRefs | AnalyzeDrive, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class RequireStmt:
    """`require left OP right +- tol`, or `require check_name` (op None)."""

    left: Expr
    op: str | None
    right: Expr | None
    tolerance: Expr | None
    span: Span
    relative: bool = False   # `+- 0.5%`: the tolerance is a percentage of the right side


@dataclass(frozen=True, slots=True)
class SearchItem:
    """`minimize EXPR`, `maximize EXPR` or `keep N` in a `search { ... }` block."""

    key: Name
    value: Expr
    span: Span


@dataclass(frozen=True, slots=True)
class SearchBlock:
    items: tuple[SearchItem, ...]
    span: Span


Stmt = Union[Setting, ParamDecl, GroundDecl, GearDecl, BodiesDecl, BodyDecl, JointStmt,
             JoinStmt, MeshStmt, ClutchStmt, BrakeStmt, StatesBlock, SetStmt, PortStmt,
             AnalyzeBlock, RequireStmt, SearchBlock]


# ---------------------------------------------------------------- declarations

@dataclass(frozen=True, slots=True)
class ImportDecl:
    path: tuple[Name, ...]
    alias: Name | None
    span: Span

    @property
    def dotted(self) -> str:
        return ".".join(p.text for p in self.path)


@dataclass(frozen=True, slots=True)
class SeriesDecl:
    name: Name
    items: ListExpr
    description: str | None
    span: Span


@dataclass(frozen=True, slots=True)
class ToothSystemDecl:
    name: Name
    fields: tuple[tuple[Name, Expr], ...]
    span: Span


@dataclass(frozen=True, slots=True)
class CompParam:
    name: Name
    default: Expr | None
    description: str | None
    span: Span


@dataclass(frozen=True, slots=True)
class ComponentDecl:
    name: Name
    params: tuple[CompParam, ...]
    body: tuple[Stmt, ...]
    span: Span


@dataclass(frozen=True, slots=True)
class TrainDecl:
    name: Name
    body: tuple[Stmt, ...]
    span: Span


Decl = Union[ImportDecl, ParamDecl, SeriesDecl, ToothSystemDecl, ComponentDecl, TrainDecl]


@dataclass(frozen=True, slots=True)
class File:
    decls: tuple[Decl, ...]
    span: Span
