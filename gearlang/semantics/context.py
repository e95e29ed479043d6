"""Member tables: what names a train or component instance declares, and lookups.

Two namespaces per scope, as in the language reference: values (parameters, used in
expressions) and members (bodies, gears, shift elements, component instances, used
in joints, meshes and analysis blocks). Instances expose only their ports.
"""

from __future__ import annotations

from dataclasses import field

from gearlang.diagnostics import Diagnostics, Label, did_you_mean, error
from gearlang.records import dataclass
from gearlang.semantics.expressions import Value
from gearlang.semantics.mechanism.gears import Settings
from gearlang.semantics.scope import FileScope
from gearlang.source import Span
from gearlang.syntax import ast


@dataclass
class Member:
    """A declared member: `kind` is ground, body, gear, shift, state or instance."""

    kind: str
    qualified: str          # the model's name: `front.sun`
    span: Span
    body: str | None = None             # for a gear: its body's qualified name
    body_kind: str | None = None        # gear/ring/rack/carrier/shaft/compound/ground
    instance: "Context | None" = None   # for an instance


@dataclass
class Context:
    """One train, or one component instance inside it."""

    prefix: str                       # "" for the train, "front." for an instance
    file_scope: FileScope
    settings: Settings
    diagnostics: Diagnostics
    locals: dict[str, Value] = field(default_factory=dict)   # component params, local params
    members: dict[str, Member] = field(default_factory=dict)
    states: dict[str, Member] = field(default_factory=dict)   # their own namespace: a state
                                                              # may be named like its element
    ports: dict[str, Span] | None = None                       # None: a train (everything visible)
    aliases: dict[str, ast.Ref] = field(default_factory=dict)  # `port input = stage1.sun`
    label: str = ""                                            # "train `egt`" / "`front`"
    origin: tuple[Span, ...] = ()                              # the `set` statements, outermost first

    def qualify(self, name: str) -> str:
        return self.prefix + name

    # ------------------------------------------------------------ values
    def lookup_value(self, ref: ast.Ref) -> Value | None:
        if len(ref.parts) == 1 and ref.parts[0].text in self.locals:
            return self.locals[ref.parts[0].text]
        return self.file_scope.lookup_value(ref)

    def value_names(self) -> list[str]:
        return list(self.locals) + self.file_scope.value_names()

    # ------------------------------------------------------------ members
    def declare(self, name: ast.Name, member: Member) -> bool:
        if name.text in self.members:
            first = self.members[name.text]
            self.diagnostics.add(error(
                "duplicate-name", f"`{name.text}` is declared twice", name.span,
                label="declared again here", labels=(Label(first.span, "first declared here"),),
                help="give each body, gear and shift element its own name"))
            return False
        self.members[name.text] = member
        return True

    def declare_state(self, name: ast.Name, member: Member) -> bool:
        if name.text in self.states:
            first = self.states[name.text]
            self.diagnostics.add(error(
                "duplicate-name", f"state `{name.text}` is declared twice", name.span,
                label="declared again here", labels=(Label(first.span, "first declared here"),),
                help="give each state its own name"))
            return False
        self.states[name.text] = member
        return True

    @staticmethod
    def _lookup(ctx: "Context", name: str, want: tuple[str, ...], last: bool) -> Member | None:
        """A name in the members, or (the last part only) in the states: states have a
        namespace of their own, so `states { CS_fixed : CS_fixed }` names both."""
        member = ctx.members.get(name)
        state = ctx.states.get(name) if last else None
        if state is not None and "state" in want and (member is None or member.kind not in want):
            return state
        return member if member is not None else state

    def resolve(self, ref: ast.Ref, want: tuple[str, ...] = ("ground", "body", "gear"),
                hint: str | None = None) -> Member | None:
        """Resolve `a` or `inst.port` (or deeper) to a member; diagnose when it fails
        (`hint`: the help line when no declared name is close)."""
        ctx: Context = self
        for index, part in enumerate(ref.parts):
            last = index == len(ref.parts) - 1
            member = self._lookup(ctx, part.text, want, last)
            if member is None and part.text in ctx.aliases and ctx is not self:
                member = ctx.resolve(ctx.aliases[part.text],
                                     ("ground", "body", "gear", "shift", "state", "instance"))
                if member is None:
                    return None
            if member is None:
                self._unknown(ctx, part, ref, want, hint)
                return None
            if ctx is not self and ctx.ports is not None and part.text not in ctx.ports:
                self.diagnostics.add(error(
                    "private-member", f"`{part.text}` is not a port of {ctx.label}", part.span,
                    label="not a port",
                    help=("ports: " + ", ".join(f"`{p}`" for p in ctx.ports)) if ctx.ports
                    else "this component declares no ports (`port a, b`)"))
                return None
            if last:
                if member.kind not in want:
                    self._wrong_kind(part, member, want)
                    return None
                return member
            if member.kind != "instance" or member.instance is None:
                self.diagnostics.add(error(
                    "not-an-instance", f"`{part.text}` is a {member.kind}, it has no members",
                    part.span, help=f"write `{part.text}` alone"))
                return None
            ctx = member.instance
        return None

    def has_ground(self) -> bool:
        return any(m.kind == "ground" for m in self.members.values())

    def _unknown(self, ctx: "Context", part: ast.Name, ref: ast.Ref, want: tuple[str, ...],
                 hint: str | None = None) -> None:
        pool = {**ctx.members, **ctx.states} if "state" in want else ctx.members
        candidates = [n for n, m in pool.items() if m.kind in want or m.kind == "instance"]
        if ctx is not self and ctx.ports is not None:
            candidates = [n for n in candidates if n in ctx.ports]
        where = f" in {ctx.label}" if ctx is not self else ""
        what = {"shift": "shift element", "state": "state"}.get(want[0], "body or gear") \
            if len(want) == 1 else "body or gear"
        code = "unknown-shift-element" if want == ("shift",) else (
            "unknown-state" if want == ("state",) else "unknown-name")
        grounds = [n for n, member in ctx.members.items() if member.kind == "ground"]
        if part.text == "ground" and grounds and "ground" in want:   # the keyword, not its name
            hint = f"this train's ground is named `{grounds[0]}` (`ground {grounds[0]}`): write `{grounds[0]}`"
        inside = ctx is not self   # a member of an instance: its ports are what may be named
        prefix = ".".join(p.text for p in ref.parts[:next(i for i, p in enumerate(ref.parts) if p is part)])
        ports = (f"{ctx.label} has the ports " + ", ".join(f"`{prefix}.{n}`" for n in candidates)
                 if inside and candidates else None)
        self.diagnostics.add(error(
            code, f"no {what} named `{part.text}`{where}", part.span, label="not declared",
            help=did_you_mean(part.text, candidates) or hint or ports
            or (f"declare it, e.g. `gear {part.text} (teeth = 20)`" if code == "unknown-name" and not inside
                else "declare it first")))

    def _wrong_kind(self, part: ast.Name, member: Member, want: tuple[str, ...]) -> None:
        wanted = " or ".join({"ground": "the ground", "body": "a body", "gear": "a gear",
                              "shift": "a shift element", "state": "a state",
                              "instance": "a component instance"}[w] for w in want)
        self.diagnostics.add(error(
            "wrong-kind", f"`{part.text}` is {_article(member)}, but {wanted} is needed here",
            part.span, labels=(Label(member.span, "declared here"),),
            help=f"name {wanted} here"))


def _article(member: Member) -> str:
    kind = member.body_kind or member.kind
    if member.kind == "instance":
        return "a component instance"
    if member.kind == "shift":
        return "a shift element"
    if member.kind == "ground":
        return "the ground"
    return ("an " if kind[0] in "aeiou" else "a ") + kind
