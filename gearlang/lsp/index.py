"""What a name means where it is written: the declarations the syntax trees hold, by scope.

A name in a train or a component resolves in that block first (its bodies, gears, shift
elements, states, instances, params and ports), then among the file's own top-level
declarations, then those of the files it imports (`import x as y`: behind `y.`), then in
any file loaded. A dotted name walks on: `front.sun` finds the instance `front`, then
`sun` in the component it instantiates. Go to definition, hover and completion all
resolve through here, so they agree.
"""

from __future__ import annotations

import re
from typing import Iterator, Union

from gearlang.records import dataclass
from gearlang.semantics.imports import LoadedFile
from gearlang.source import Span
from gearlang.syntax import ast

Block = Union[ast.TrainDecl, ast.ComponentDecl]
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*")


@dataclass(frozen=True)
class Definition:
    """One declared name: what kind of thing it is, where its name is written, the node."""

    name: str
    kind: str
    span: Span
    node: object
    file: LoadedFile


def _gear_kind(decl: ast.GearDecl) -> str:
    return decl.kind.text


def block_definitions(block: Block, file: LoadedFile, values: bool = False) -> dict[str, Definition]:
    """The names a train or component declares, in the order written. A component's
    param may share its name with a member (`simpson(sun)` and `gear sun`): in a value
    (`teeth = sun`) the name is the param, elsewhere (`mesh sun -- planet`, `gs.sun`) the
    member; `values` says which this lookup is."""
    out: dict[str, Definition] = {}
    params: dict[str, Definition] = {}

    def add(name: ast.Name, kind: str, node: object) -> None:
        (params if kind == "param" else out).setdefault(
            name.text, Definition(name.text, kind, name.span, node, file))

    if isinstance(block, ast.ComponentDecl):
        for param in block.params:
            add(param.name, "param", param)
    for stmt in block.body:
        if isinstance(stmt, ast.ParamDecl):
            add(stmt.name, "param", stmt)
        elif isinstance(stmt, ast.GroundDecl):
            add(stmt.name, "ground", stmt)
        elif isinstance(stmt, ast.GearDecl):
            add(stmt.name, _gear_kind(stmt), stmt)
        elif isinstance(stmt, ast.BodiesDecl):
            for body in stmt.bodies:
                add(body.name, stmt.kind, body)
        elif isinstance(stmt, ast.BodyDecl):
            add(stmt.name, "body", stmt)
            for gear in stmt.gears:
                add(gear.name, _gear_kind(gear), gear)
        elif isinstance(stmt, ast.ClutchStmt):
            add(stmt.name, "clutch", stmt)
        elif isinstance(stmt, ast.BrakeStmt):
            add(stmt.name, "brake", stmt)
        elif isinstance(stmt, ast.StatesBlock):
            for entry in stmt.entries:
                add(entry.name, "state", entry)
        elif isinstance(stmt, ast.SetStmt):
            add(stmt.name, "instance", stmt)
        elif isinstance(stmt, ast.PortStmt):
            for item in stmt.items:
                if item.target is not None:
                    add(item.name, "port", item)
    first, then = (params, out) if values else (out, params)
    return {**then, **first}


_TOP_KINDS = {ast.ParamDecl: "param", ast.SeriesDecl: "series", ast.ToothSystemDecl: "tooth_system",
              ast.ComponentDecl: "component", ast.TrainDecl: "train"}


def file_definitions(file: LoadedFile) -> dict[str, Definition]:
    """A file's top-level names: params, series, tooth systems, components, trains."""
    out: dict[str, Definition] = {}
    for decl in file.tree.decls:
        kind = _TOP_KINDS.get(type(decl))
        if kind is not None:
            name = decl.name  # type: ignore[union-attr]
            out.setdefault(name.text, Definition(name.text, kind, name.span, decl, file))
    return out


def enclosing(file: LoadedFile, at: int) -> Block | None:
    """The train or component whose braces hold offset `at`."""
    for decl in file.tree.decls:
        if isinstance(decl, (ast.TrainDecl, ast.ComponentDecl)) and decl.span.start <= at < decl.span.end:
            return decl
    return None


def is_value(text: str, start: int) -> bool:
    """Whether the name starting at `start` stands in a value (after `=`, an operator or
    an opening parenthesis) rather than naming a member (after `--`, `->`, a keyword)."""
    before = text[:start].rstrip(" \t")
    if before.endswith(("--", "->")):
        return False
    return before.endswith(("=", "+", "-", "*", "/", "^", "("))


def word_at(text: str, at: int) -> tuple[list[str], int, int] | None:
    """The dotted name under offset `at`: its parts, the index of the part under the
    cursor, and the name's start offset; None off any name."""
    start = at
    while start > 0 and (text[start - 1].isalnum() or text[start - 1] in "_."):
        start -= 1
    for match in _WORD.finditer(text, start, min(len(text), at + 200)):
        if match.start() > at:
            break
        if match.start() <= at <= match.end():
            parts = match.group().split(".")
            upto = text[match.start():at].count(".")
            return parts, min(upto, len(parts) - 1), match.start()
    return None


def _start(text: str, at: int) -> int:
    """The start of the dotted name around `at`."""
    while at > 0 and (text[at - 1].isalnum() or text[at - 1] in "_."):
        at -= 1
    return at


@dataclass
class Resolver:
    """Resolves names for one document: its loaded file and every file loaded with it."""

    root: LoadedFile
    files: list[LoadedFile]

    def scopes(self, at: int) -> Iterator[dict[str, Definition]]:
        """The scopes a bare name at `at` is looked up in, innermost first."""
        block = enclosing(self.root, at)
        return self._scopes(block, is_value(self.root.source.text, _start(self.root.source.text, at)))

    def scopes_of(self, name: str | None) -> Iterator[dict[str, Definition]]:
        """The scopes of a name written in the train or component called `name`."""
        blocks = [d for d in self.root.tree.decls
                  if isinstance(d, (ast.TrainDecl, ast.ComponentDecl)) and d.name.text == name]
        return self._scopes(blocks[0] if blocks else None)

    def _scopes(self, block: Block | None, values: bool = False) -> Iterator[dict[str, Definition]]:
        if block is not None:
            yield block_definitions(block, self.root, values)
        yield file_definitions(self.root)
        for decl, target in self.root.imports:
            if decl.alias is None:
                yield file_definitions(target)
        for file in self.files:
            yield file_definitions(file)

    def alias(self, name: str) -> LoadedFile | None:
        """The file imported as `name` (`import std.x as name`)."""
        for decl, target in self.root.imports:
            if decl.alias is not None and decl.alias.text == name:
                return target
        return None

    def lookup(self, parts: list[str], at: int) -> Definition | LoadedFile | None:
        """The declaration the dotted name `parts` (written at `at`) names."""
        found: Definition | LoadedFile | None = None
        for scope in self.scopes(at):
            if parts[0] in scope:
                found = scope[parts[0]]
                break
        else:
            found = self.alias(parts[0])
        for part in parts[1:]:
            if found is None:
                return None
            found = self.member(found, part)
        return found

    def member(self, outer: Definition | LoadedFile, name: str) -> Definition | None:
        """`outer.name`: a name in an aliased file, or in an instance's component."""
        if isinstance(outer, LoadedFile):
            return file_definitions(outer).get(name)
        if outer.kind == "instance":
            component = self.component(outer.node.component)  # type: ignore[attr-defined]
            if component is not None:
                return block_definitions(component.node, component.file).get(name)  # type: ignore[arg-type]
        return None

    def component(self, ref: ast.Ref) -> Definition | None:
        """The component declaration a `set x = ref(...)` instantiates."""
        found = self.lookup([p.text for p in ref.parts], ref.span.start)
        return found if isinstance(found, Definition) and found.kind == "component" else None

    def import_at(self, at: int) -> LoadedFile | None:
        """The file an `import` statement under offset `at` loads."""
        for decl, target in self.root.imports:
            if decl.span.start <= at <= decl.span.end:
                return target
        return None
