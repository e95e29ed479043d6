"""File scopes: what a file declares at top level, plus what its imports bring in.

Parameters become positive sympy Symbols (their values kept beside them), series
become lists, tooth systems `model.ToothSystem`s; components stay AST until a `set`
instantiates them in their own file's scope.
"""

from __future__ import annotations

from dataclasses import field

import sympy

from gearlang.diagnostics import Diagnostic, Diagnostics, Label, did_you_mean, error
from gearlang.model import Param, ToothSystem
from gearlang.records import dataclass
from gearlang.semantics.expressions import Evaluator, Value, expect_kind, poison
from gearlang.semantics.imports import LoadedFile
from gearlang.semantics.order import dependencies, evaluation_order
from gearlang.semantics.domains import build_domain
from gearlang.source import Span, builtin_span
from gearlang.syntax import ast


def default_tooth_system() -> ToothSystem:
    """ISO 53 profile A, used where a spec names no tooth system."""
    return ToothSystem("iso53", sympy.pi / 9, sympy.Integer(1), sympy.Rational(5, 4),
                       sympy.Rational(19, 50), builtin_span())


@dataclass
class FileScope:
    """The names visible at the top level of one file."""

    loaded: LoadedFile
    params: dict[str, Param] = field(default_factory=dict)
    values: dict[str, Value] = field(default_factory=dict)
    tooth_systems: dict[str, ToothSystem] = field(default_factory=dict)
    components: dict[str, tuple[ast.ComponentDecl, "FileScope"]] = field(default_factory=dict)
    namespaces: dict[str, "FileScope"] = field(default_factory=dict)
    declared_at: dict[str, Span] = field(default_factory=dict)
    trains: list[ast.TrainDecl] = field(default_factory=list)

    def lookup_value(self, ref: ast.Ref) -> Value | None:
        if len(ref.parts) == 1:
            return self.values.get(ref.parts[0].text)
        if len(ref.parts) == 2 and ref.parts[0].text in self.namespaces:
            return self.namespaces[ref.parts[0].text].values.get(ref.parts[1].text)
        return None

    def lookup_tooth_system(self, ref: ast.Ref) -> ToothSystem | None:
        if len(ref.parts) == 1:
            return self.tooth_systems.get(ref.parts[0].text)
        if len(ref.parts) == 2 and ref.parts[0].text in self.namespaces:
            return self.namespaces[ref.parts[0].text].tooth_systems.get(ref.parts[1].text)
        return None

    def tooth_system_names(self) -> list[str]:
        """Every tooth system this file can name: its own, then `alias.name` of its aliases."""
        return list(self.tooth_systems) + [f"{alias}.{name}" for alias, space in self.namespaces.items()
                                           for name in space.tooth_systems]

    def lookup_component(self, ref: ast.Ref) -> tuple[ast.ComponentDecl, "FileScope"] | None:
        if len(ref.parts) == 1:
            return self.components.get(ref.parts[0].text)
        if len(ref.parts) == 2 and ref.parts[0].text in self.namespaces:
            return self.namespaces[ref.parts[0].text].components.get(ref.parts[1].text)
        return None

    def value_names(self) -> list[str]:
        names = list(self.values)
        for alias, scope in self.namespaces.items():
            names.extend(f"{alias}.{n}" for n in scope.values)
        return names


def param_cycle(cycle: list[str], name: ast.Name) -> Diagnostic:
    return error(
        "param-cycle", f"`{name.text}` is defined in terms of itself", name.span,
        notes=("the chain: " + " -> ".join(f"`{n}`" for n in cycle),),
        help="give one of these parameters a value that does not name the others")


class ScopeBuilder:
    """Builds each file's scope once, imports first."""

    def __init__(self, diagnostics: Diagnostics):
        self.diagnostics = diagnostics
        self._done: dict[int, FileScope] = {}

    def build(self, loaded: LoadedFile) -> FileScope:
        key = id(loaded)
        if key in self._done:
            return self._done[key]
        scope = FileScope(loaded)
        self._done[key] = scope
        decl: ast.Decl   # each import's, then each declaration of the file in turn
        for decl, target in loaded.imports:
            imported = self.build(target)
            if decl.alias is not None:
                self._declare(scope, decl.alias.text, decl.alias.span)
                scope.namespaces[decl.alias.text] = imported
                continue
            for name, param in imported.params.items():
                if scope.params.get(name) is param:
                    continue
                if self._declare(scope, name, decl.span, imported=True):
                    scope.params[name] = param
                    scope.values[name] = imported.values[name]
            for name, value in imported.values.items():
                if name in imported.params or scope.values.get(name) is value:
                    continue
                if self._declare(scope, name, decl.span, imported=True):
                    scope.values[name] = value
            for name, system in imported.tooth_systems.items():
                if scope.tooth_systems.get(name) is system:
                    continue
                if self._declare(scope, name, decl.span, imported=True):
                    scope.tooth_systems[name] = system
            for name, component in imported.components.items():
                if scope.components.get(name) is component:
                    continue
                if self._declare(scope, name, decl.span, imported=True):
                    scope.components[name] = component
        values: dict[str, ast.ParamDecl | ast.SeriesDecl] = {}
        for decl in loaded.tree.decls:
            if isinstance(decl, (ast.ParamDecl, ast.SeriesDecl)):
                if self._declare(scope, decl.name.text, decl.name.span):
                    values[decl.name.text] = decl
        evaluate = Evaluator(scope.lookup_value, self.diagnostics, scope.value_names)
        order, cycles = evaluation_order(dependencies(
            (n, (d.value or d.domain) if isinstance(d, ast.ParamDecl) else d.items)
            for n, d in values.items()))
        for cycle in cycles:
            first = values[cycle[0]]
            self.diagnostics.add(param_cycle(cycle, first.name))
            for name in cycle:
                scope.values[name] = poison(values[name].name.span)
        for name in order:
            decl = values[name]
            if isinstance(decl, ast.ParamDecl):
                self._param(scope, decl, evaluate)
            else:
                scope.values[name] = evaluate(decl.items)
        for decl in loaded.tree.decls:
            if isinstance(decl, (ast.ParamDecl, ast.SeriesDecl)):
                continue
            if isinstance(decl, ast.ToothSystemDecl):
                if self._declare(scope, decl.name.text, decl.name.span):
                    scope.tooth_systems[decl.name.text] = self._tooth_system(decl, evaluate)
            elif isinstance(decl, ast.ComponentDecl):
                if self._declare(scope, decl.name.text, decl.name.span):
                    scope.components[decl.name.text] = (decl, scope)
            elif isinstance(decl, ast.TrainDecl):
                if self._declare(scope, decl.name.text, decl.name.span):
                    scope.trains.append(decl)
        return scope

    def _declare(self, scope: FileScope, name: str, span: Span, imported: bool = False) -> bool:
        if name in scope.declared_at:
            first = scope.declared_at[name]
            if imported and first == span:
                return False
            self.diagnostics.add(error(
                "duplicate-name", f"`{name}` is declared twice", span,
                label="declared again here" if not imported else "imported again here",
                labels=(Label(first, "first declared here"),),
                help="rename one of them, or import with `as` to keep the names apart"))
            return False
        scope.declared_at[name] = span
        return True

    def _param(self, scope: FileScope, decl: ast.ParamDecl, evaluate: Evaluator) -> None:
        name = decl.name.text
        symbol = sympy.Symbol(name, positive=True)
        if decl.domain is not None:  # `param Ns in 12..60`: free, searched by `gearlang search`
            domain = build_domain(decl, evaluate, self.diagnostics)
            scope.params[name] = Param(name, symbol, None, decl.description or "", decl.span, domain)
            # a domain already diagnosed: its kind is unknown, so uses of it say nothing more
            scope.values[name] = Value(symbol, domain.unit, decl.name.span) if domain else poison(decl.name.span)
            return
        if decl.value is None:
            scope.params[name] = Param(name, symbol, None, decl.description or "", decl.span)
            scope.values[name] = Value(symbol, "count", decl.name.span)
            return
        value = evaluate(decl.value)
        if value.kind == "list":
            scope.values[name] = value
            return
        scope.params[name] = Param(name, symbol, value.expr if value.ok else None,
                                   decl.description or "", decl.span)
        scope.values[name] = Value(symbol, value.kind, decl.name.span) if value.ok else value

    def _tooth_system(self, decl: ast.ToothSystemDecl, evaluate: Evaluator) -> ToothSystem:
        base = default_tooth_system()
        fields = {"pressure_angle": base.pressure_angle, "addendum": base.addendum,
                  "dedendum": base.dedendum, "root_fillet": base.root_fillet}
        kinds = {"pressure_angle": ("angle",), "addendum": ("count",), "dedendum": ("count",),
                 "root_fillet": ("count",)}
        examples = {"pressure_angle": "pressure_angle 20deg", "addendum": "addendum 1",
                    "dedendum": "dedendum 1.25", "root_fillet": "root_fillet 0.38"}
        for field_name, expr in decl.fields:
            key = field_name.text
            if key not in fields:
                self.diagnostics.add(error(
                    "unknown-attribute", f"tooth systems have no field `{key}`", field_name.span,
                    help=did_you_mean(key, fields) or "fields: " + ", ".join(fields)))
                continue
            value = evaluate(expr)
            if expect_kind(value, kinds[key], f"`{key}`", self.diagnostics, examples[key]):
                if value.scalar.is_number and value.scalar < 0:
                    self.diagnostics.add(error("negative-value", f"`{key}` must not be negative",
                                               value.span, help=f"write e.g. `{examples[key]}`"))
                    continue
                fields[key] = value.scalar
        return ToothSystem(decl.name.text, fields["pressure_angle"], fields["addendum"],
                           fields["dedendum"], fields["root_fillet"], decl.name.span)
