"""The mechanism as a graph: bodies are nodes; joints, joins and meshes are edges.

This is the graph of the Buchsbaum-Freudenstein method: the turning pairs (revolute
and prismatic joints) form a tree; each mesh closes one fundamental circuit, and
the body on that circuit that holds both gear axes is the mesh's carrier (its
transfer vertex), the frame the mesh's Willis equation is written in (Eq. 1.20-1.23).
Arrays of identical planets (`Body.count` = k) expand here into `planet[1]`..`planet[k]`.

The graph is kept as plain dicts and lists (`nodes`, `edges`); `graph` and `tree()` give
networkx views on demand, so the analysis (and `gearlang check`) does not import networkx.
"""

from __future__ import annotations

from dataclasses import field
from typing import TYPE_CHECKING, Any

from gearlang import diagnostics as dg
from gearlang.model import Gear, Joint, Mesh, MeshKind, Train
from gearlang.records import dataclass
from gearlang.source import Span
from gearlang.exact import as_expr

if TYPE_CHECKING:
    import networkx as nx


@dataclass(frozen=True, slots=True)
class MeshEdge:
    """One expanded mesh: gear `gear_a` on body `a` meshing `gear_b` on body `b`."""

    mesh: Mesh
    a: str
    b: str
    gear_a: Gear
    gear_b: Gear
    carrier: str | None          # None: no carrier found (a `mesh-without-carrier`)

    @property
    def kind(self) -> MeshKind:
        return self.mesh.kind

    @property
    def name(self) -> str:
        return f"{self.a}--{self.b}" if (self.a, self.b) != (self.mesh.a, self.mesh.b) else self.mesh.name

    @property
    def span(self) -> Span:
        return self.mesh.span


@dataclass
class MechanismGraph:
    """The expanded mechanism: nodes, turning-pair tree, meshes with their carriers."""

    train: Train
    nodes: dict[str, dict[str, Any]]       # expanded body -> kind, span, origin, gears
    edges: list[tuple[str, str, dict[str, Any]]]   # joints, joins and meshes, in that order
    bodies: list[str]                      # expanded, ground first, declaration order
    origin: dict[str, str]                 # expanded body -> model body
    copies: dict[str, list[str]]           # model body -> its expanded bodies
    parent: dict[str, tuple[str, Joint]]   # body -> (base, joint): the turning-pair tree
    joins: list[tuple[tuple[str, ...], Span]]
    meshes: list[MeshEdge]
    symbolic_counts: list[str] = field(default_factory=list)
    diagnostics: list[dg.Diagnostic] = field(default_factory=list)

    @property
    def ground(self) -> str:
        return self.train.ground

    @property
    def graph(self) -> nx.MultiGraph:
        """The whole graph as a networkx MultiGraph (built on each call, for inspection)."""
        import networkx as nx

        graph = nx.MultiGraph()
        graph.add_nodes_from(self.nodes.items())
        graph.add_edges_from(self.edges)
        return graph

    def tree(self) -> nx.DiGraph:
        """The turning-pair tree, edges base -> body."""
        import networkx as nx

        tree = nx.DiGraph()
        tree.add_nodes_from(self.bodies)
        for body, (base, joint) in self.parent.items():
            tree.add_edge(base, body, joint=joint)
        return tree

    def depth(self, body: str) -> int:
        """Joints between the body and ground along the tree (-1 when not connected)."""
        seen, depth = {body}, 0
        while body != self.ground:
            if body not in self.parent:
                return -1
            body = self.parent[body][0]
            if body in seen:
                return -1
            seen.add(body)
            depth += 1
        return depth

    def ancestors(self, body: str) -> list[str]:
        """The body's bases up the tree, nearest first."""
        out: list[str] = []
        while body in self.parent:
            body = self.parent[body][0]
            if body in out:
                break
            out.append(body)
        return out

    def ground_jointed(self) -> list[str]:
        """Main members: bodies jointed straight to the ground."""
        return [b for b in self.bodies if b in self.parent and self.parent[b][0] == self.ground]

    def expand(self, name: str) -> list[str]:
        """The expanded bodies a model body or gear name stands for."""
        try:
            body = self.train.body_of(name)
        except KeyError:
            return [name] if name in self.origin else []
        return list(self.copies.get(body, []))


def _count(train: Train, name: str, bound: dict) -> tuple[int, bool]:
    """How many copies a body expands into, and whether its count was symbolic (`bound`:
    the params' values, gathered once per graph rather than once per body)."""
    count = as_expr(train.bodies[name].count)
    value = count.subs(bound) if bound and not count.is_Integer else count
    if value.is_Integer and int(value) >= 1:
        return int(value), False
    return 1, True


def build_graph(train: Train) -> MechanismGraph:
    """Expand arrays, lay out the turning-pair tree, find each mesh's carrier."""
    copies: dict[str, list[str]] = {}
    origin: dict[str, str] = {}
    bodies: list[str] = []
    symbolic: list[str] = []
    names = [train.ground] + [b for b in train.bodies if b != train.ground]
    bound = {p.symbol: p.value for p in train.params.values() if p.value is not None}
    for name in names:
        k, is_symbolic = _count(train, name, bound)
        if is_symbolic:
            symbolic.append(name)
        expanded = [name] if k == 1 else [f"{name}[{j}]" for j in range(1, k + 1)]
        copies[name] = expanded
        for e in expanded:
            origin[e] = name
            bodies.append(e)

    nodes: dict[str, dict[str, Any]] = {}
    edges: list[tuple[str, str, dict[str, Any]]] = []
    for e in bodies:
        model_body = train.bodies[origin[e]]
        nodes[e] = dict(kind=model_body.kind, span=model_body.span, origin=origin[e],
                        gears=model_body.gears)

    def paired(a: str, b: str) -> list[tuple[str, str]]:
        ea, eb = copies.get(a, []), copies.get(b, [])
        if len(ea) == len(eb):
            return list(zip(ea, eb))
        if len(ea) == 1:
            return [(ea[0], x) for x in eb]
        if len(eb) == 1:
            return [(x, eb[0]) for x in ea]
        return list(zip(ea, eb))  # unequal arrays: pair as far as they go

    parent: dict[str, tuple[str, Joint]] = {}
    diags: list[dg.Diagnostic] = []
    for joint in train.joints:
        if joint.body not in copies or joint.base not in copies:
            continue
        for body, base in paired(joint.body, joint.base):
            edges.append((body, base, dict(kind=joint.kind.value, span=joint.span, joint=joint)))
            parent.setdefault(body, (base, joint))

    joins: list[tuple[tuple[str, ...], Span]] = []
    for join in train.joins:
        members = [train.body_of(b) if (b in train.bodies or b in train.gears) else b for b in join.bodies]
        members = [b for b in members if b in copies]
        if not members:
            continue
        width = max(len(copies[b]) for b in members)
        for j in range(width):
            group = tuple(copies[b][min(j, len(copies[b]) - 1)] for b in members)
            joins.append((group, join.span))
            for x, y in zip(group, group[1:]):
                edges.append((x, y, dict(kind="join", span=join.span, join=join)))

    mg = MechanismGraph(train, nodes, edges, bodies, origin, copies, parent, joins, [], symbolic, diags)
    diags.extend(_joined_apart(mg))
    for mesh in train.meshes:
        if mesh.a not in train.gears or mesh.b not in train.gears:
            continue  # the front end reports unknown gears
        gear_a, gear_b = train.gears[mesh.a], train.gears[mesh.b]
        for a, b in paired(gear_a.body, gear_b.body):
            carrier = mesh.carrier if mesh.carrier else find_carrier(mg, a, b)
            if mesh.carrier and mesh.carrier in copies:
                carrier = copies[mesh.carrier][0]
            edge = MeshEdge(mesh, a, b, gear_a, gear_b, carrier)
            mg.meshes.append(edge)
            edges.append((a, b, dict(kind="mesh", span=mesh.span, mesh=mesh, carrier=carrier)))
            if carrier is None:
                diags.append(_without_carrier(mg, edge))
    return mg


def _jointed(mg: MechanismGraph, body: str) -> str:
    """The body whose joint stands for `body`: itself, or a joined partner with a joint."""
    if body in mg.parent or body == mg.ground:
        return body
    for group, _ in mg.joins:
        if body in group:
            for other in group:
                if other in mg.parent or other == mg.ground:
                    return other
    return body


def find_carrier(mg: MechanismGraph, a: str, b: str) -> str | None:
    """The transfer vertex of the circuit closed by the mesh a--b.

    Both axes jointed to the same base: that base. Otherwise the base of the deeper
    gear, provided the other gear's base lies on its way to ground (its axis then is
    fixed in that carrier, as a sun's is in the arm of a coaxial planetary).
    """
    ja, jb = _jointed(mg, a), _jointed(mg, b)
    # a gear joined to the ground alone (`join ring, frame`) has its axis fixed in the ground,
    # as if it turned on it held: the ground stands for its joint
    if (ja not in mg.parent and ja != mg.ground) or (jb not in mg.parent and jb != mg.ground):
        return None
    if ja == jb == mg.ground:
        return mg.ground
    base_a = mg.parent[ja][0] if ja in mg.parent else mg.ground
    base_b = mg.parent[jb][0] if jb in mg.parent else mg.ground
    if base_a == base_b or any(base_a in group and base_b in group for group, _ in mg.joins):
        return base_a   # one base, or two joined into one body (two carriers of one cage)
    if ja == base_b:       # b is pinned on a itself
        return ja
    if jb == base_a:
        return jb
    da, db = mg.depth(ja), mg.depth(jb)
    if da < 0 or db < 0:
        return None
    deep, shallow, shallow_base = (ja, jb, base_b) if da > db else (jb, ja, base_a)
    # deep is not the ground (depth 0 is the ground's alone, and both axes in it returned
    # above), so the first check put it in mg.parent
    carrier = mg.parent[deep][0]
    if shallow_base in mg.ancestors(carrier) or shallow_base == carrier:
        if not _apart(mg, shallow, carrier):
            return carrier
        # the other gear's axis stands apart from the carrier's (a layshaft beside the
        # output shaft): `deep` is no planet but a loose gear on its shaft's own axis, so
        # its axis is fixed wherever the shaft's is
        if place(mg, deep) is None or same_place(place(mg, deep), (0, 0)):
            return find_carrier(mg, carrier, shallow)
    return None


def place(mg: MechanismGraph, body: str) -> tuple | None:
    """Where `body`'s axis is in its base's frame: its `at`; the main axis (the origin) on
    the ground without one; None (the geometry decides) on a moving base without one."""
    base, joint = mg.parent[body]
    if joint.position is not None:
        return tuple(mg.train.bind(x) for x in joint.position)
    return (0, 0) if base == mg.ground else None


def same_place(p: tuple | None, q: tuple | None) -> bool | None:
    """Whether two places are one: None where either is not known or not decided."""
    if p is None or q is None:
        return None
    differences = [as_expr(x) - as_expr(y) for x, y in zip(p, q)]
    if any(d.is_zero is False for d in differences):
        return False
    return True if all(d.is_zero for d in differences) else None


def _apart(mg: MechanismGraph, shallow: str, carrier: str) -> bool:
    """The shallow gear's axis is known not to be the carrier's (both on one base at two
    stated places), so it is not fixed in the carrier: no sun of that carrier."""
    if carrier not in mg.parent or shallow not in mg.parent or mg.parent[carrier][0] != mg.parent[shallow][0]:
        return False
    return same_place(place(mg, shallow), place(mg, carrier)) is False


def _joined_apart(mg: MechanismGraph) -> list[dg.Diagnostic]:
    """`join-across-axes`: two joined bodies that turn on one base about two stated axes make
    one body on two bearings apart, which cannot turn (the rank counts speeds alone, so it
    read the train as mobile)."""
    out: list[dg.Diagnostic] = []
    for group, span in mg.joins:
        turning = [b for b in group if b in mg.parent and mg.parent[b][1].kind.value == "revolute"]
        for i, x in enumerate(turning):
            y = next((y for y in turning[i + 1:] if mg.parent[y][0] == mg.parent[x][0]
                      and same_place(place(mg, x), place(mg, y)) is False), None)
            if y is None:
                continue
            base = mg.parent[x][0]
            out.append(dg.error(
                "join-across-axes", f"`{x}` and `{y}` are joined, but turn on `{base}` about two axes: "
                "one body on two bearings apart cannot turn", span, label="joined here",
                labels=(dg.Label(mg.parent[x][1].span, f"`{x}` turns here"),
                        dg.Label(mg.parent[y][1].span, f"`{y}` turns about another axis")),
                help=f"join bodies that share one axis, or remove `join {x}, {y}`"))
            break
    return out


def _without_carrier(mg: MechanismGraph, edge: MeshEdge) -> dg.Diagnostic:
    labels = []
    for body in (edge.a, edge.b):
        span = mg.nodes[body]["span"]
        where = mg.parent.get(_jointed(mg, body))
        text = f"`{body}` turns on `{where[0]}`" if where else f"`{body}` has no joint"
        labels.append(dg.Label(span, text))
    return dg.error(
        "mesh-without-carrier",
        f"`{edge.gear_a.name}` and `{edge.gear_b.name}` mesh but no body holds both of their axes",
        edge.span, label="no carrier for this mesh", labels=labels,
        help="joint both gears to one body (`revolute a, b -> frame`), or pin one gear on the "
             "carrier the other turns about; name it with `mesh a -- b (wave_generator = c)`")
