"""The package's import graph: no circles, no stage importing a later one, CAD kept apart.

Every `import` of `gearlang/` is read with `ast`, at module level and inside functions
alike (a function-level import is still a dependency: it only moves the cost), and
resolved to the modules of the package; only imports under `if TYPE_CHECKING:` are left
out, since they never run. Three rules, each a test:

- the graph has no cycle (a strongly connected component of more than one module, or a
  module importing itself);
- the stages flow one way: syntax -> semantics -> model -> analysis -> report / cad /
  search -> commands; a module may import its own stage and earlier ones only;
- build123d and OCP are imported only under `gearlang/cad/`, and not by anything the flat
  (DXF, SVG) export reaches.
"""

from __future__ import annotations

import ast
from functools import lru_cache
from pathlib import Path

import networkx as nx
import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "gearlang"

# The stage of each top-level room, in the order the pipeline runs. A module imports only
# from its own stage or an earlier one. Rooms at one stage (report, cad) do not import
# each other either: they are siblings fed by the analysis.
STAGES: dict[str, int] = {
    # foundations every stage uses: source text, spans, diagnostics, exact numbers, limits
    "_paths": 0, "_version": 0, "atomic": 0, "source": 0, "diagnostics": 0,   # diagnostics/render too
    "exact": 0, "limits": 0, "units": 0, "records": 0,   # records: data classes made without exec
    # notebook display protocol: the types answer from it, the facade installs the renderer
    "display": 0,
    "syntax": 1,
    "model": 2,        # the typed mechanism semantics fills in; model/dump.py its stable text
    "semantics": 3,
    "frontend": 4,     # syntax + semantics -> model, for one file or text
    "analysis": 5,
    "session": 6,      # the warm engine; session/reuse.py moves a cached analysis onto an edit
    "report": 7, "cad": 7, "search": 7,
    "lsp": 7,          # the language server: session + syntax (fmt), fed by no sibling
    "commands": 8,
    "cli": 9, "__main__": 9, "__init__": 9,
}
SIBLINGS_APART = {"report", "cad", "search", "lsp"}
CAD_ONLY = ("build123d", "OCP")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


@lru_cache(maxsize=1)
def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _resolve(name: str, modules: dict[str, Path]) -> str | None:
    """The package module that `import name` loads (a name inside a module: the module)."""
    while name:
        if name in modules:
            return name
        name = name.rpartition(".")[0]
    return None


@lru_cache(maxsize=1)
def _imports() -> dict[str, list[tuple[str, int, str]]]:
    """module -> [(imported name as written, line, package module or '' for outside)]."""
    modules = _modules()
    found: dict[str, list[tuple[str, int, str]]] = {}
    for mod, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        is_pkg = path.name == "__init__.py"
        here = mod.split(".") if is_pkg else mod.split(".")[:-1]
        rows: list[tuple[str, int, str]] = []
        for node in _executed_nodes(tree):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    rows.append((alias.name, node.lineno, _resolve(alias.name, modules) or ""))
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = here[: len(here) - node.level + 1]
                    stem = ".".join(base + ([node.module] if node.module else []))
                else:
                    stem = node.module or ""
                for alias in node.names:
                    full = f"{stem}.{alias.name}"
                    target = _resolve(full, modules) if full in modules else _resolve(stem, modules)
                    rows.append((full if full in modules else stem, node.lineno, target or ""))
        found[mod] = rows
    return found


def _executed_nodes(tree: ast.AST) -> list[ast.AST]:
    """Every node but those under `if TYPE_CHECKING:`: an import there never runs (it only
    names a type for the checker), so it is no dependency and can close no circle."""
    out: list[ast.AST] = []
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            stack.extend(node.orelse)
            continue
        out.append(node)
        stack.extend(ast.iter_child_nodes(node))
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING" or
            isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def import_graph() -> nx.DiGraph:
    graph = nx.DiGraph()
    graph.add_nodes_from(_modules())
    for mod, rows in _imports().items():
        for _name, line, target in rows:
            if target and target != mod and not _is_parent_package(target, mod):
                graph.add_edge(mod, target, line=line)
    return graph


def _is_parent_package(target: str, mod: str) -> bool:
    """`from gearlang.cad import x` inside gearlang.cad.y names a submodule, not a cycle
    through the package's `__init__`, when x is a module (then `_resolve` gives it)."""
    return mod.startswith(target + ".") and _init_is_empty(target)


@lru_cache(maxsize=None)
def _init_is_empty(pkg: str) -> bool:
    tree = ast.parse(_modules()[pkg].read_text(encoding="utf-8"))
    return not any(isinstance(n, (ast.Import, ast.ImportFrom)) for n in ast.walk(tree))


def _room(mod: str) -> str:
    parts = mod.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_every_room_has_a_stage() -> None:
    rooms = {_room(m) for m in _modules()}
    assert rooms <= STAGES.keys(), f"rooms without a stage in STAGES: {rooms - STAGES.keys()}"


def test_no_import_circles() -> None:
    graph = import_graph()
    cycles = [sorted(c) for c in nx.strongly_connected_components(graph) if len(c) > 1]
    assert not cycles, "import circles:\n" + "\n".join(" <-> ".join(c) for c in cycles)


def test_stages_flow_one_way() -> None:
    wrong = []
    for src, dst, data in import_graph().edges(data=True):
        a, b = _room(src), _room(dst)
        if dst == "gearlang" and STAGES[a] < STAGES["__init__"]:
            wrong.append(f"{src}:{data['line']} imports the package facade `gearlang`")
        elif a != b and (STAGES[b] > STAGES[a] or
                         STAGES[b] == STAGES[a] and {a, b} <= SIBLINGS_APART):
            wrong.append(f"{src}:{data['line']} ({a}, stage {STAGES[a]}) imports {dst} "
                         f"({b}, stage {STAGES[b]})")
    assert not wrong, "imports against the stage order:\n" + "\n".join(wrong)


def test_cad_libraries_only_in_cad() -> None:
    wrong = [f"{mod}:{line} imports {name}"
             for mod, rows in _imports().items() if _room(mod) != "cad"
             for name, line, _target in rows if name.split(".")[0] in CAD_ONLY]
    assert not wrong, "build123d / OCP outside gearlang/cad/:\n" + "\n".join(wrong)


FLAT_EXPORT = ("gearlang.cad.export.sections", "gearlang.cad.export.dxf_writer",
               "gearlang.cad.export.svg_writer", "gearlang.cad.layout.build")


def test_the_flat_export_reaches_no_cad_library() -> None:
    """DXF and SVG outlines (racks and noncircular gears too) come from the layout alone:
    nothing the sections, their writers or the layout import, at any depth and inside
    functions too, imports build123d or OCP."""
    graph = import_graph()
    reached = set(FLAT_EXPORT).union(*(nx.descendants(graph, m) for m in FLAT_EXPORT))
    wrong = [f"{mod}:{line} imports {name}" for mod in sorted(reached)
             for name, line, _target in _imports()[mod] if name.split(".")[0] in CAD_ONLY]
    assert not wrong, "the flat export reaches build123d / OCP:\n" + "\n".join(wrong)


ROOMS = sorted(str(p.parent.relative_to(PACKAGE)) for p in PACKAGE.rglob("__init__.py") if p.parent != PACKAGE)


@pytest.mark.parametrize("room", ROOMS)
def test_rooms_hold_at_most_a_dozen_modules(room: str) -> None:
    """Every room (folder) holds at most 12 entries: modules and the rooms inside it."""
    top = [p for p in (PACKAGE / room).iterdir()
           if p.suffix == ".py" and p.name != "__init__.py" or
           p.is_dir() and (p / "__init__.py").exists()]
    assert len(top) <= 12, f"gearlang/{room}/ has {len(top)} entries: {sorted(p.name for p in top)}"


def test_the_package_top_holds_at_most_a_dozen_modules() -> None:
    """The package's own folder: at most 12 modules beside its rooms (the rooms are the
    stages above, each checked on its own)."""
    top = [p.name for p in PACKAGE.iterdir() if p.suffix == ".py" and p.name != "__init__.py"]
    assert len(top) <= 12, f"gearlang/ has {len(top)} modules: {sorted(top)}"


def test_modules_are_short_and_say_what_they_are_for() -> None:
    long = []
    silent = []
    for mod, path in _modules().items():
        text = path.read_text(encoding="utf-8")
        if text.count("\n") > 500:
            long.append(f"{mod}: {text.count(chr(10))} lines")
        if text.strip() and not ast.get_docstring(ast.parse(text)):
            silent.append(mod)
    assert not long, "modules over 500 lines:\n" + "\n".join(long)
    assert not silent, "modules without an opening docstring:\n" + "\n".join(silent)
