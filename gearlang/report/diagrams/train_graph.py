"""The train's graph as drawn: bodies as nodes; joints, meshes, joins and shift elements
(clutches between two members, brakes to the ground) as edges; laid out by networkx."""

from __future__ import annotations


import networkx as nx

from gearlang.model import Train
from gearlang.records import dataclass


LAYOUT_NODES = 80
"""Bodies up to which the graph is laid out by Kamada-Kawai (then a seeded spring layout)."""


@dataclass(frozen=True, slots=True)
class GraphEdge:
    """One edge: its two bodies, its kind and a label (a mesh `a--b`, a clutch's name)."""

    a: str
    b: str
    kind: str
    """"revolute", "prismatic", "mesh", "join", "clutch" or "brake"."""
    label: str


@dataclass(frozen=True, slots=True)
class TrainGraph:
    """Nodes (model bodies, `x3` for a planet count), edges, and 2-D positions."""

    nodes: dict[str, str]
    """body -> label (the body's name and kind, `x k` for k planets)."""
    edges: tuple[GraphEdge, ...]
    positions: dict[str, tuple[float, float]]


def train_graph(train: Train) -> TrainGraph:
    """Every body and every pair of the model train, laid out deterministically
    (Kamada-Kawai; a seeded spring layout for a train of more than LAYOUT_NODES bodies)."""
    nodes: dict[str, str] = {}
    for name, body in train.bodies.items():
        count = train.bind(body.count)
        extra = f" x{count}" if count is not None and count != 1 else ""
        nodes[name] = f"{name}{extra}\n({body.kind.value})"
    edges: list[GraphEdge] = []
    for j in train.joints:
        edges.append(GraphEdge(j.body, j.base, j.kind.value, j.kind.value))
    for m in train.meshes:
        edges.append(GraphEdge(train.body_of(m.a), train.body_of(m.b), "mesh",
                               f"{m.a}--{m.b} ({m.kind.value})"))
    for join in train.joins:
        for a, b in zip(join.bodies, join.bodies[1:]):
            edges.append(GraphEdge(a, b, "join", "join"))
    for s in train.shift_elements.values():
        edges.append(GraphEdge(s.a, s.b, s.kind.value, s.name))
    graph = nx.Graph()
    graph.add_nodes_from(nodes)
    graph.add_edges_from((e.a, e.b) for e in edges)
    if graph.number_of_nodes() == 1:
        positions = {n: (0.0, 0.0) for n in nodes}
    else:   # Kamada-Kawai reads best; past LAYOUT_NODES its cost grows too fast
        layout = (nx.kamada_kawai_layout(graph) if graph.number_of_nodes() <= LAYOUT_NODES
                  else nx.spring_layout(graph, seed=0))
        positions = {n: (float(p[0]), float(p[1])) for n, p in layout.items()}
    return TrainGraph(nodes, tuple(edges), positions)
