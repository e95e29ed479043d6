"""What one train collects while its scopes are elaborated: drafts of bodies and gears,
joints, meshes, states and requirements, before they become the model's frozen types.

Apart from elaborate.py so that meshes.py can fill it without importing the elaborator.
"""

from __future__ import annotations

from dataclasses import field
from typing import Protocol

import sympy

from gearlang import model as m
from gearlang.diagnostics import Diagnostics
from gearlang.records import dataclass
from gearlang.semantics.context import Context
from gearlang.source import Span
from gearlang.syntax import ast


class Reporting(Protocol):
    """What a builder needs of the elaborator: somewhere to put its diagnostics."""

    diagnostics: Diagnostics


@dataclass
class GearDraft:
    decl: ast.GearDecl
    qualified: str
    body: str
    ctx: Context


@dataclass
class BodyDraft:
    kind: m.BodyKind
    span: Span
    gears: list[str] = field(default_factory=list)
    count: sympy.Expr = sympy.Integer(1)
    count_span: Span | None = None


@dataclass
class Accumulator:
    """Everything one train collects while its scopes are elaborated."""

    ground: str
    bodies: dict[str, BodyDraft] = field(default_factory=dict)
    gears: list[GearDraft] = field(default_factory=list)
    gear_drafts: dict[str, GearDraft] = field(default_factory=dict)  # qualified -> draft
    joints: list[m.Joint] = field(default_factory=list)
    joins: list[m.Join] = field(default_factory=list)
    meshes: list[m.Mesh] = field(default_factory=list)
    noncircular: set[str] = field(default_factory=set)
    shift: dict[str, m.ShiftElement] = field(default_factory=dict)
    states: list[m.State] = field(default_factory=list)
    analyses: list[m.Analysis] = field(default_factory=list)
    requirements: list[m.Requirement] = field(default_factory=list)
    params: dict[str, m.Param] = field(default_factory=dict)
    search: m.Search | None = None
    origins: dict[str, tuple[Span, ...]] = field(default_factory=dict)
    mesh_count: int = 0       # meshes so far, each `x n` array counted once per copy
    over_limit: bool = False  # once too-many-bodies/-meshes is reported, elaboration stops

    def add_gear(self, draft: GearDraft) -> None:
        """Keep the drafts in order and by name: a lookup per mesh must not scan them all."""
        self.gears.append(draft)
        self.gear_drafts[draft.qualified] = draft

    def body_of_gear(self, gear: str) -> str | None:
        draft = self.gear_drafts.get(gear)
        return draft.body if draft else None
