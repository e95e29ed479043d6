"""Planet sets found in the model: a carrier, the planet clusters on it, the central gears.

A *planet set* is a carrier C revolute to a base B, the gear bodies revolute to C (the
planets, `x n` copies each), and the central gears (on bodies revolute to B, coaxial with
C) that mesh them. Planet bodies linked by meshes form one *cluster* (the inner and outer
planets of a double-planet train, the short and long planets of a Ravigneaux set); each
cluster is placed n times around the carrier. Join groups count as one body.

The constraint room reads these structures straight from the model, so it works with or
without the kinematics graph.
"""

from __future__ import annotations


import sympy

from gearlang.model import GearKind, JointKind, Mesh, MeshKind, Train
from gearlang.records import dataclass


@dataclass(frozen=True, slots=True)
class CentralMesh:
    """A mesh between a planet gear and a central (main-axis) gear."""

    mesh: Mesh
    planet_gear: str
    central_gear: str

    @property
    def internal(self) -> bool:
        return self.mesh.kind is MeshKind.INTERNAL


@dataclass(frozen=True, slots=True)
class Cluster:
    """Planet bodies linked by meshes on one carrier, placed `count` times around it."""

    carrier: str
    base: str
    bodies: tuple[str, ...]
    central: tuple[CentralMesh, ...]
    inner: tuple[Mesh, ...]          # planet--planet meshes inside the cluster
    counts: tuple[sympy.Expr, ...]   # Body.count of each planet body, same order as `bodies`

    @property
    def meshes(self) -> tuple[Mesh, ...]:
        return tuple(cm.mesh for cm in self.central) + self.inner

    @property
    def parallel(self) -> bool:
        """Spur/helical meshes only: the coaxial and clearance conditions apply."""
        return all(m.kind in (MeshKind.EXTERNAL, MeshKind.INTERNAL) for m in self.meshes)

    @property
    def phased(self) -> bool:
        """Every mesh keeps a tooth phase the spacing condition can use (no racks, no
        crossed helicals)."""
        return all(m.kind in (MeshKind.EXTERNAL, MeshKind.INTERNAL, MeshKind.BEVEL) for m in self.meshes)


class JoinGroups:
    """Union-find over join groups: joined bodies move as one."""

    def __init__(self, train: Train):
        self.parent = {name: name for name in train.bodies}
        for join in train.joins:
            for other in join.bodies[1:]:
                self.union(join.bodies[0], other)

    def find(self, name: str) -> str:
        self.parent.setdefault(name, name)
        while self.parent[name] != name:
            self.parent[name] = self.parent[self.parent[name]]
            name = self.parent[name]
        return name

    def union(self, a: str, b: str) -> None:
        self.parent[self.find(a)] = self.find(b)


def revolute_bases(train: Train) -> dict[str, str]:
    """Join group of each body -> join group of the body its revolute joint turns on."""
    groups = JoinGroups(train)
    bases: dict[str, str] = {}
    for joint in train.joints:
        if joint.kind is JointKind.REVOLUTE:
            bases.setdefault(groups.find(joint.body), groups.find(joint.base))
    return bases


def find_clusters(train: Train) -> list[Cluster]:
    """Every planet cluster of the train, in declaration order of the carriers."""
    groups = JoinGroups(train)
    bases = revolute_bases(train)
    gear_group = {name: groups.find(g.body) for name, g in train.gears.items()}
    clusters: list[Cluster] = []
    carriers = [c for c in dict.fromkeys(bases.values()) if c in bases]
    for carrier in carriers:
        base = bases[carrier]
        planets = [b for b in train.bodies if groups.find(b) == b and bases.get(b) == carrier
                   and any(gear_group[g] == b for g in train.gears)]
        if not planets:
            continue
        central: dict[str, list[CentralMesh]] = {p: [] for p in planets}
        inner: list[Mesh] = []
        links: dict[str, set[str]] = {p: set() for p in planets}
        for mesh in train.meshes:
            if mesh.a not in gear_group or mesh.b not in gear_group:
                continue
            ga, gb = gear_group[mesh.a], gear_group[mesh.b]
            if ga in links and gb in links:
                inner.append(mesh)
                links[ga].add(gb)
                links[gb].add(ga)
            elif ga in links and base in (bases.get(gb), gb):   # on the main axis, or fixed
                central[ga].append(CentralMesh(mesh, mesh.a, mesh.b))  # to the base (`join r, frame`)
            elif gb in links and base in (bases.get(ga), ga):
                central[gb].append(CentralMesh(mesh, mesh.b, mesh.a))
        seen: set[str] = set()
        for start in planets:
            if start in seen:
                continue
            component, todo = [], [start]
            while todo:
                body = todo.pop()
                if body in seen:
                    continue
                seen.add(body)
                component.append(body)
                todo.extend(sorted(links[body] - seen))
            component.sort(key=planets.index)
            members = set(component)
            involved = [m for m in train.meshes if gear_group.get(m.a) in members or gear_group.get(m.b) in members]
            if any(m.transmission is not None or train.gears[g].noncircular or train.gears[g].teeth is None
                   for m in involved for g in (m.a, m.b) if g in train.gears):
                continue  # noncircular planets (Eq. 1.34): the noncircular room's business
            clusters.append(Cluster(
                carrier, base, tuple(component),
                tuple(cm for b in component for cm in central[b]),
                tuple(m for m in inner if gear_group[m.a] in members),
                tuple(train.bodies[b].count for b in component)))
    return clusters


def harmonic_meshes(train: Train) -> list[Mesh]:
    """Meshes written relative to an explicit wave generator with both gears coaxial to it."""
    groups = JoinGroups(train)
    bases = revolute_bases(train)
    out = []
    for mesh in train.meshes:
        if mesh.carrier is None or mesh.a not in train.gears or mesh.b not in train.gears:
            continue
        ba = groups.find(train.gears[mesh.a].body)
        bb = groups.find(train.gears[mesh.b].body)
        wg = groups.find(mesh.carrier)
        if bases.get(ba) == bases.get(bb) == bases.get(wg) and bases.get(wg) is not None:
            kinds = {train.gears[mesh.a].kind, train.gears[mesh.b].kind}
            if kinds == {GearKind.EXTERNAL, GearKind.INTERNAL}:
                out.append(mesh)
    return out
