"""Tooth phases of identical planets: when can a copy of a planet cluster go in at 2*pi/n?

Each mesh between gear a (N_a teeth) and gear b conserves a tooth phase measured from
the line the carrier turns with (turns, mod 1): external N_a u_a + N_b u_b, internal
N_int u_int - N_ext u_ext, where u is a body's angle relative to the carrier's angle.
Moving the carrier by `turn` (1/n for n evenly spaced copies) with the central gears
still shifts each central gear's u by -turn; every planet body may take a new phase y.
So the copy assembles iff C y = b (mod Z^m) has a real solution y, with C the planet
coefficients (one row per mesh) and b = (central coefficient) * turn. That holds iff
lambda . b is an integer for every integer lambda with lambda C = 0 (the left kernel).

For one planet between sun and ring this is (N_s + N_r)/n integer (Eq. 1.27-1.28; the
seed's second form 2(N_s + N_p)/n is the same only when the ring is coaxial,
N_r = N_s + 2 N_p); for a
stepped planet (N_s N_p2 + N_r N_p1)/(n gcd(N_p1, N_p2)); for a double planet
(N_r - N_s)/n; two rings on one planet gear add (N_r2 - N_r1)/n (Fergusson's paradox), a
sun and the ring on one step (N_s + N_r)/n. With numeric planets the check takes the integer
kernel's basis; the generic form the pairs of meshes of a planet body (`_pairwise_kernel`).
"""

from __future__ import annotations

from functools import reduce
from typing import TYPE_CHECKING, Callable, Sequence

import sympy

from gearlang.model import MeshKind, Train
from gearlang.analysis.constraints.planet_sets import Cluster
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
GCD = sympy.Function("gcd")
"""An unevaluated gcd for symbolic tooth counts (sympy.gcd of two symbols is 1)."""


@dataclass(frozen=True, slots=True)
class PhaseRow:
    """One mesh's phase congruence: sum(planet[i] * y_i) = central * turn (mod 1)."""

    planet: tuple[Expr, ...]
    central: Expr
    mesh: str


def phase_rows(train: Train, cluster: Cluster, teeth: Callable[[str], Expr],
               meshes: Sequence[str] | None = None) -> list[PhaseRow]:
    """The congruences of a cluster's meshes (all of them, or those named in `meshes`)."""
    groups = {b: i for i, b in enumerate(cluster.bodies)}
    rows: list[PhaseRow] = []
    all_meshes = [cm.mesh for cm in cluster.central] + list(cluster.inner)
    bevels: dict[str, int] = {}
    for mesh in all_meshes:
        if meshes is not None and mesh.name not in meshes:
            continue
        coeff = [sympy.Integer(0)] * len(cluster.bodies)
        central = sympy.Integer(0)
        internal = mesh.kind is MeshKind.INTERNAL
        planet_gear = next((g for g in (mesh.a, mesh.b)
                            if _body_index(train, cluster, train.gears[g].body, groups) is not None), None)
        if mesh.kind is MeshKind.BEVEL and planet_gear is not None:
            # a bevel pinion's second side gear faces the first across it: that mesh keeps
            # the sense of an internal one (as the kinematics writes it)
            bevels[planet_gear] = bevels.get(planet_gear, 0) + 1
            internal = bevels[planet_gear] > 1
        for gear_name in (mesh.a, mesh.b):
            gear = train.gears[gear_name]
            n = teeth(gear_name)
            is_ring = gear.kind.value == "internal" or (mesh.kind is MeshKind.BEVEL and gear_name != planet_gear)
            sign = -1 if internal and not is_ring else 1
            index = _body_index(train, cluster, gear.body, groups)
            if index is None:
                central += sign * n
            else:
                coeff[index] += sign * n
        rows.append(PhaseRow(tuple(coeff), central, mesh.name))
    return rows


def _body_index(train: Train, cluster: Cluster, body: str, groups: dict[str, int]) -> int | None:
    if body in groups:
        return groups[body]
    for join in train.joins:  # a planet body may be a join group's other member
        if body in join.bodies:
            for other in join.bodies:
                if other in groups:
                    return groups[other]
    return None


def integer_left_kernel(rows: Sequence[Sequence[int]]) -> list[tuple[int, ...]]:
    """A basis of {lambda in Z^m : lambda A = 0} for an integer m x p matrix A.

    Integer row reduction (Euclid on each column) with the row operations recorded in a
    unimodular U; the rows of U that end on a zero row of U A span the kernel lattice.
    """
    m = len(rows)
    p = len(rows[0]) if m else 0
    work = [list(map(int, r)) + [int(i == j) for j in range(m)] for i, r in enumerate(rows)]
    pivot = 0
    for col in range(p):
        while True:
            live = [i for i in range(pivot, m) if work[i][col] != 0]
            if not live:
                break
            smallest = min(live, key=lambda i: abs(work[i][col]))
            work[pivot], work[smallest] = work[smallest], work[pivot]
            clean = True
            for i in range(pivot + 1, m):
                if work[i][col]:
                    q = work[i][col] // work[pivot][col]
                    work[i] = [x - q * y for x, y in zip(work[i], work[pivot])]
                    clean = clean and work[i][col] == 0
            if clean:
                break
        if pivot < m and work[pivot][col] != 0:
            pivot += 1
    return [tuple(work[i][p:]) for i in range(pivot, m)]


def _symbolic_left_kernel(rows: Sequence[Sequence[Expr]]) -> list[tuple[Expr, ...]]:
    """Left kernel over the rationals in the tooth symbols, cleared to polynomial entries."""
    matrix = sympy.Matrix([list(r) for r in rows])
    out = []
    for vector in matrix.T.nullspace():
        entries = [sympy.cancel(e) for e in vector]
        denominators = [sympy.fraction(e)[1] for e in entries]
        scale = reduce(sympy.lcm, denominators, sympy.Integer(1))
        entries = [sympy.expand(sympy.cancel(e * scale)) for e in entries]
        common = reduce(sympy.gcd, entries, sympy.Integer(0))
        if common != 0:
            entries = [sympy.cancel(e / common) for e in entries]
        varying = [e for e in entries if not e.is_number]
        if len(varying) >= 2:  # their gcd is unknown until the teeth are numbers
            entries = [e / GCD(*sorted(map(_unsigned, varying), key=sympy.default_sort_key))
                       for e in entries]
        out.append(tuple(entries))
    return out


def _unsigned(value: Expr) -> Expr:
    return -value if value.could_extract_minus_sign() else value


def _pairwise_kernel(rows: Sequence[Sequence[Expr]]) -> list[tuple[Expr, ...]]:
    """Meshes on one planet body alone (coefficients in one column): each on the same planet
    gear as an earlier one (c_s = +/-c_r) gives e_s -/+ e_r; the first of each planet gear
    pairs with every other first, (c_r e_s - c_s e_r)/gcd(c_r, c_s). Over Z these span the
    whole kernel of the column (the rational nullspace's basis spans less: beside a 12/16
    step (N_s27 + N_r)/n was missing)."""
    out: list[tuple[Expr, ...]] = []
    firsts: dict[int, list[int]] = {}

    def vector(pairs: dict[int, Expr]) -> tuple[Expr, ...]:
        return tuple(pairs.get(k, sympy.Integer(0)) for k in range(len(rows)))

    for s, row in enumerate(rows):
        used = [k for k, c in enumerate(row) if c != 0]
        if len(used) != 1:
            continue
        column, cs = used[0], row[used[0]]
        same = next((r for r in firsts.get(column, []) if sympy.cancel(rows[r][column] ** 2 - cs ** 2) == 0), None)
        if same is not None:
            sign = 1 if sympy.cancel(rows[same][column] - cs) == 0 else -1
            out.append(vector({same: sympy.Integer(-sign), s: sympy.Integer(1)}))
            continue
        for r in firsts.get(column, []):
            cr = rows[r][column]
            g = sympy.gcd(cr, cs) if cr.is_Integer and cs.is_Integer else \
                GCD(*sorted((_unsigned(cr), _unsigned(cs)), key=sympy.default_sort_key))
            out.append(vector({r: sympy.cancel(-cs / g), s: sympy.cancel(cr / g)}))
        firsts.setdefault(column, []).append(s)
    return out


def spacing_terms(rows: Sequence[PhaseRow], turn: Expr) -> list[Expr]:
    """Quantities that must all be integers for a copy `turn` (of a revolution) away: over
    the integer kernel's basis for numeric planets, else over the pairs of meshes of one
    planet body (their whole kernel) and the rational nullspace (Eq. 1.27-1.28)."""
    if not rows:
        return []
    numeric = all(c.is_Integer for r in rows for c in r.planet)
    if numeric:
        kernel: list[tuple[Expr, ...]] = [tuple(sympy.Integer(x) for x in v)
                                          for v in integer_left_kernel([[int(c) for c in r.planet] for r in rows])]
    else:
        planets = [r.planet for r in rows]
        alone = all(sum(1 for c in p if c != 0) <= 1 for p in planets)   # no planet--planet mesh
        kernel = _pairwise_kernel(planets) + ([] if alone else _symbolic_left_kernel(planets))
    terms: list[Expr] = []
    for vector in kernel:
        value = _unsigned(sympy.factor_terms(sympy.cancel(sum(l * r.central for l, r in zip(vector, rows)) * turn)))
        if value != 0 and value not in terms:
            terms.append(value)
    return terms


def evaluated(term: Expr, values: dict) -> Expr:
    """A generic term with the spec's values: the unevaluated gcd worked out once its
    arguments are numbers."""
    value = term.xreplace(values)
    return value.replace(lambda e: getattr(e, "func", None) == GCD,
                         lambda e: reduce(sympy.gcd, e.args) if all(a.is_Integer for a in e.args) else e)
