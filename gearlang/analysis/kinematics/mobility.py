"""Mobility: Grübler's count (Eq. 1.2) and the true mobility from the velocity constraints.

Grübler counts links and pairs: M = 3(n - k - 1) + sum f_j with revolute and prismatic
joints f = 1, meshes f = 2, joins f = 0 (Eq. 1.19 gives 2 for the planetary of Fig. 1.38).
It knows nothing of geometry, so k identical planets make it 3 - k while the train still
has two freedoms: the true mobility is the number of speeds left free once every mesh's
Willis equation is eliminated (the rank of the velocity constraints), and the difference
is the count of redundant constraints. Idle freedoms are the motions left when every
main member is held (a planet spinning on its pin with nothing to mesh).
"""

from __future__ import annotations

import sympy

from gearlang import diagnostics as dg
from gearlang.analysis.kinematics.graph import MechanismGraph
from gearlang.analysis.kinematics.closure import Closure, Solution
from gearlang.analysis.result import Mobility


def grubler(graph: MechanismGraph) -> tuple[int | sympy.Expr, int, int, int]:
    """(M, n, k, sum f) of Eq. 1.2 over the expanded graph; symbolic planet counts stay symbolic."""
    train = graph.train
    weight = {b: sympy.Integer(1) for b in graph.bodies}
    for name in graph.symbolic_counts:
        for b in graph.copies[name]:
            weight[b] = sympy.Integer(1) * train.bodies[name].count
    n = sum(weight.values())
    k = sympy.Integer(0)
    f = sympy.Integer(0)
    for body, (base, joint) in graph.parent.items():
        k += weight[body]
        f += weight[body]
    for group, _ in graph.joins:
        k += len(group) - 1
    for edge in graph.meshes:
        w = max(weight[edge.a], weight[edge.b], key=lambda x: 0 if x.is_number else 1)
        k += w
        f += 2 * w
    m = sympy.expand(3 * (n - k - 1) + f)
    as_int = lambda e: int(e) if e.is_Integer else e  # noqa: E731
    return as_int(m), as_int(n), as_int(k), as_int(f)


def locked_bodies(graph: MechanismGraph, sol: Solution) -> list[str]:
    """Meshed bodies that cannot turn on their own joint in any motion the meshes allow.

    Decided from the rank of the constraints: welding the body to its base (w_b = w_base)
    would remove no freedom, i.e. its speed relative to the base is identically zero in
    the solved forms. A zero absolute speed is not a lock: a gear on a moving carrier may
    stand still while it turns relative to the carrier. Bodies joined to their base (a
    `join` with the frame) are fixed by the spec, not locked by meshes."""
    meshed = {b for e in graph.meshes for b in (e.a, e.b)}
    groups: dict[str, set[str]] = {b: {b} for b in graph.bodies}
    for group, _ in graph.joins:
        merged = set().union(*(groups[b] for b in group))
        for b in merged:
            groups[b] = merged
    stuck = []
    for body in graph.bodies:
        if body not in meshed or body == graph.ground:
            continue
        jointed = [b for b in groups[body] if b in graph.parent]
        if not jointed or any(graph.parent[b][0] in groups[body] for b in jointed):
            continue   # no joint to turn on, or welded to its own base
        if all(_same_speed(sol, b, graph.parent[b][0]) for b in jointed):
            stuck.append(body)
    return stuck


def _same_speed(sol: Solution, x: str, y: str) -> bool:
    """Whether two bodies turn alike in every motion: their forms in the free speeds agree
    (each coefficient's difference is zero by the arena's exact probe)."""
    a, b = sol.forms[x], sol.forms[y]
    return all(sol.arena.same(a.get(s, 0), b.get(s, 0)) for s in set(a) | set(b))


def mobility(graph: MechanismGraph, closure: Closure) -> tuple[Mobility, list[dg.Diagnostic]]:
    """Grübler beside the rank count; notes for redundant planets, diagnostics for locks."""
    m, n, k, f = grubler(graph)
    sol = closure.eliminate()
    effective = sol.mobility
    held = [b for b in graph.ground_jointed()]
    idle_sol = closure.eliminate(held=held)
    idle = idle_sol.mobility
    redundant = 0
    if isinstance(m, int) and effective > m:
        redundant = effective - m
    notes: list[str] = []
    diags: list[dg.Diagnostic] = []
    train = graph.train
    arrays = [b for b in train.bodies.values() if b.name not in graph.symbolic_counts
              and len(graph.copies.get(b.name, [])) > 1]
    if redundant:
        text = (f"Grübler's count (Eq. 1.2) gives {m}, the velocity constraints leave {effective}: "
                f"{redundant} constraint(s) are redundant")
        if arrays:
            text += "; " + ", ".join(f"the {len(graph.copies[b.name])} identical `{b.name}` share "
                                     f"the load, {len(graph.copies[b.name]) - 1} of them redundant"
                                     for b in arrays)
        notes.append(text)
        message = (f"train `{train.name}` has {redundant} redundant constraint(s): Grübler's count "
                   f"(Eq. 1.2) gives {m}, its true mobility is {effective}")
        diags.append(dg.note("redundant-constraints", message, train.span,
                             notes=tuple(text.split("; ")[1:])))
    for name in graph.symbolic_counts:
        text = (f"`{name}` has a symbolic count `{train.bodies[name].count}`: one representative "
                "is analysed; identical planets add only redundant constraints")
        notes.append(text)
        diags.append(dg.note("symbolic-planet-count", text, train.bodies[name].span))
    if effective == 0 and not train.meshes:
        member = next((b for b in train.bodies if b != train.ground), "NAME")
        diags.append(dg.error(
            "over-constrained", f"train `{train.name}` cannot move: no member turns or slides "
            f"relative to `{train.ground}`", train.span,
            help=f"give a member a joint that lets it move, e.g. `revolute {member} -> {train.ground}`"))
    elif effective == 0:
        # a mesh's relation always has its span: the filter only tells mypy so
        labels = [dg.Label(span, "this mesh closes a circuit that locks")
                  for e in sol.eliminating[:3] if (span := closure.relations[e].span) is not None]
        diags.append(dg.error(
            "over-constrained", f"train `{train.name}` cannot move: its meshes lock every member",
            train.span, labels=labels,
            help="check the tooth counts of the meshes in the circuit, or remove a mesh"))
    stuck = locked_bodies(graph, sol)
    if effective > 0 and stuck:
        labels = [dg.Label(graph.nodes[b]["span"], f"`{b}` cannot turn") for b in stuck[1:4]]
        labels += [dg.Label(span, "this mesh closes a circuit that locks")
                   for e in sol.eliminating[:2] if (span := closure.relations[e].span) is not None]
        diags.append(dg.error(
            "over-constrained",
            f"{', '.join(f'`{b}`' for b in stuck[:4])} cannot move: the meshes among them lock",
            graph.nodes[stuck[0]]["span"], labels=labels,
            help="check the tooth counts of the meshes in the circuit, or remove a mesh"))
    spinning = sorted({idle_sol.free_body[s] for s in idle_sol.free
                       if graph.nodes[idle_sol.free_body[s]]["gears"]})
    if spinning:
        bodies = spinning
        labels = [dg.Label(graph.nodes[b]["span"], f"`{b}` can turn on its own") for b in bodies]
        diags.append(dg.warning(
            "under-constrained",
            f"{', '.join(f'`{b}`' for b in bodies)} can turn with every main member held",
            graph.nodes[bodies[0]]["span"], labels=labels[1:],
            help="mesh it with another gear, or join it to a member"))
    return Mobility(m, effective, redundant, idle, n, k, f, tuple(notes)), diags
