"""Constraint results and the conditions on centre distances (seed §1.17, Eq. 1.27, 1.33).

`ConstraintResult` and the shared helpers (deciding a sympy condition, centre distances,
lengths for detail lines) live here with the coaxial and harmonic-drive conditions;
planet_spacing.py and planet_clearance.py hold the others. `constraints.check_train` runs
them over a train and turns violations into diagnostics.
"""

from __future__ import annotations

from dataclasses import field
from typing import TYPE_CHECKING, Any, Iterable, Sequence

import sympy

from gearlang.analysis.constraints import shift
from gearlang.analysis.constraints.planet_sets import CentralMesh, Cluster
from gearlang.analysis.result import symbol_name
from gearlang.model import Gear, GearKind, Mesh, Train
from gearlang.records import dataclass
from gearlang.source import Span
from gearlang.exact import as_expr

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
MODULE = sympy.Symbol("m", positive=True)
"""The module where the spec gives none (it cancels from every tooth-count condition)."""
COUNT = sympy.Symbol("n", positive=True, integer=True)
WAVE_LOBES = 2
"""An elliptical wave generator pushes the flexspline into the spline at two places."""


@dataclass(frozen=True)
class ConstraintResult:
    """One assembly condition of a train and whether the spec meets it."""

    code: str
    """Stable kebab-case code, shared with the diagnostic when violated."""
    relation: Any
    """The condition in the generic symbols `N_<gear>`, `n`, `m` (a sympy relational)."""
    exact: Any
    """The same condition with the spec's values (free params stay symbols)."""
    satisfied: bool | None
    """None when free parameters leave it undecided."""
    detail: str
    """One plain-language line: what was checked, with the numbers."""
    gears: tuple[str, ...]
    """The gears (and planet bodies) involved."""
    spans: tuple[Span, ...] = field(default=(), compare=False)
    """Where those are declared."""
    equation: str = ""
    """The seed equation it implements."""
    length: bool = False
    """The relation compares lengths (metres; millimetres in JSON)."""
    hint: str = field(default="", compare=False)
    """The fix, when the condition knows it better than its code's generic help line."""

    def to_json(self) -> dict[str, object]:
        relation, exact = self.relation, self.exact
        if self.length:
            relation, exact = _inlength_text(relation), _inlength_text(exact)
        data: dict[str, object] = {
            "code": self.code, "relation": str(relation), "exact": str(exact),
            "satisfied": self.satisfied, "detail": self.detail,
            "gears": list(dict.fromkeys(self.gears)), "equation": self.equation}
        if self.length:
            data["unit"] = "module" if self.exact.has(MODULE) else "mm"
        return data

    def row(self) -> tuple[str, str, str, str]:
        """(code, relation, status, detail) for a report table."""
        status = {True: "ok", False: "VIOLATED", None: "undecided"}[self.satisfied]
        return self.code, sympy.sstr(self.exact), status, self.detail


def _inlength_text(condition: Any) -> Any:
    """A length condition with both sides in millimetres (module units stay as they are)."""
    if isinstance(condition, sympy.Basic) and condition.has(MODULE):
        return condition
    if isinstance(condition, sympy.And):
        return sympy.And(*[_inlength_text(a) for a in condition.args], evaluate=False)
    if isinstance(condition, sympy.core.relational.Relational):
        def mm(x: Expr) -> Expr:
            return sympy.factor_terms(sympy.expand(x * 1000))
        return type(condition)(mm(condition.lhs), mm(condition.rhs), evaluate=False)
    return condition


def rows(results: Iterable[ConstraintResult]) -> list[tuple[str, str, str, str]]:
    """A report table: a header row and one row per condition."""
    return [("code", "condition", "status", "detail")] + [r.row() for r in results]


# ---------------------------------------------------------------- helpers

class Context:
    """The train and its bound twin, with generic symbols for each gear."""

    def __init__(self, train: Train, analysis: Any = None):
        self.train = train
        self.bound = train.bound()
        self._analysis = analysis
        self._pairs: dict[str, Any] | None = None

    def operating(self, mesh: Mesh) -> Expr | None:
        """The zero-backlash centre distance of a profile-shifted mesh, from the pair
        geometry (the analysis' pairs, or computed here when that room runs later)."""
        if self._pairs is None:
            pairs = list(getattr(self._analysis, "pairs", None) or [])
            if not pairs:
                from gearlang.analysis.geometry.pairs import analyze_pairs
                pairs, _ = analyze_pairs(self.train, self._analysis)   # its diagnostics say what is wrong
            self._pairs = {getattr(p, "name", ""): p for p in pairs}
        pair = self._pairs.get(mesh.name)
        value = None if pair is None else getattr(pair, "data", {}).get("zero_backlash")
        return value if isinstance(value, sympy.Basic) and value.is_number else None

    def gear(self, name: str) -> Gear:
        return self.bound.gears[name]

    def teeth(self, name: str) -> Expr:
        teeth = self.gear(name).teeth
        return sympy.nan if teeth is None else teeth

    @staticmethod
    def symbol(name: str) -> sympy.Symbol:
        return sympy.Symbol(f"N_{symbol_name(name)}", positive=True)

    def tooth_span(self, name: str) -> Span:
        gear = self.train.gears[name]
        return gear.attribute_spans.get("teeth", gear.span)

    def count_span(self, body: str) -> Span:
        for gear in self.train.gears.values():
            if gear.body == body and "count" in gear.attribute_spans:
                return gear.attribute_spans["count"]
        return self.train.bodies[body].span

    def module(self, name: str) -> Expr:
        module = self.gear(name).module
        return MODULE if module is None else module

    def transverse(self, name: str) -> Expr:
        """Transverse module m_n / cos(helix): pitch radius = m_t N / 2."""
        return self.module(name) / sympy.cos(self.gear(name).helix_angle)

    def transverse_ratio(self, name: str, other: str) -> Expr:
        """m_t(name) / m_t(other): exactly 1 for one module and one helix (either hand), which
        sympy does not see where cos(helix) is nested radicals (33 deg: 1/(500 c) / (1/500)/c)."""
        helix, helix_other = self.gear(name).helix_angle, self.gear(other).helix_angle
        if self.module(name) == self.module(other) and helix in (helix_other, -helix_other):
            return sympy.Integer(1)
        return self.transverse(name) / self.transverse(other)


def decide(condition: Any) -> bool | None:
    """True/False for a decided sympy condition, None when it depends on free symbols."""
    if condition in (sympy.true, True):
        return True
    if condition in (sympy.false, False):
        return False
    if isinstance(condition, sympy.And):
        parts = [decide(a) for a in condition.args]
        return False if False in parts else (None if None in parts else True)
    if isinstance(condition, sympy.Contains):
        value = sympy.nsimplify(condition.args[0])
        return value.is_integer if value.is_Rational else (False if value.is_number else None)
    if isinstance(condition, sympy.core.relational.Relational):
        op = condition.rel_op
        diff = as_expr(condition.lhs - condition.rhs)
        if diff.has(MODULE):  # module units: the (positive) module factors out
            per_module = sympy.expand(diff / MODULE)
            if per_module.is_number:
                diff = per_module
        if diff.is_number:  # decide by a 30-digit value; only a near-tie needs exact algebra
            value = diff.evalf(30)
            if value.is_real and abs(value) > sympy.Float("1e-20"):
                sign = 1 if value > 0 else -1
                return {"==": False, "!=": True, ">": sign > 0, ">=": sign > 0,
                        "<": sign < 0, "<=": sign < 0}[op]
        diff = sympy.expand(diff)
        if diff == 0:
            return op in ("==", ">=", "<=")
        if diff.is_polynomial():
            # an expanded nonzero polynomial in free params: zero for some values, perhaps;
            # its sign is asked of sympy only while the degree is small (roots are costly)
            if op in ("==", "!=") or sympy.Poly(diff).total_degree() > 2:
                return None
        elif diff.count_ops() > 40:
            return None
        elif diff.is_rational_function():   # one fraction: its sign is its factors' signs
            diff = sympy.factor_terms(sympy.cancel(diff))
        else:   # sin(pi/n) of a symbolic planet count: common factors out, no search
            diff = sympy.factor_terms(diff)
        tests = {"==": diff.is_zero, "!=": None if diff.is_zero is None else not diff.is_zero,
                 ">": diff.is_positive, ">=": diff.is_nonnegative,
                 "<": diff.is_negative, "<=": diff.is_nonpositive}
        return tests[op]
    return None


def integral(term: Expr) -> Any:
    return sympy.Contains(term, sympy.Integers, evaluate=False)


def conjunction(parts: Sequence[Any]) -> Any:
    return parts[0] if len(parts) == 1 else sympy.And(*parts, evaluate=False)


def number_text(value: Expr) -> str:
    return sympy.sstr(value) if value.is_Rational else f"{float(value):.4g}"


def length_text(value: Expr) -> str:
    """A length (metres, or module units with `m`) for a detail line, in mm."""
    value = as_expr(value)
    if value.has(MODULE):
        coefficient = sympy.simplify(value / MODULE)
        return f"{number_text(coefficient)} m" if coefficient.is_number else sympy.sstr(value)
    return f"{float(value) * 1000:g} mm" if value.is_number else sympy.sstr(value)


def center(ctx: Context, mesh: Mesh, generic: bool, per: str | None = None) -> Expr:
    """Centre distance of a mesh: given, or from pitch radii m_t N / 2 (Eq. 1.27). With
    `per` (a gear), 2 a / m_t(per), each pitch radius in per's transverse module first: a
    helix common to the set then cancels exactly (`transverse_ratio`)."""
    if mesh.center_distance is not None:
        distance: Expr = ctx.bound.bind(mesh.center_distance)   # given, so not None
        return distance if per is None else 2 * distance / ctx.transverse(per)
    ga, gb = ctx.gear(mesh.a), ctx.gear(mesh.b)
    na = ctx.symbol(mesh.a) if generic else ctx.teeth(mesh.a)
    nb = ctx.symbol(mesh.b) if generic else ctx.teeth(mesh.b)
    if per is None:
        radius_a, radius_b = ctx.transverse(mesh.a) * na / 2, ctx.transverse(mesh.b) * nb / 2
    else:
        radius_a, radius_b = ctx.transverse_ratio(mesh.a, per) * na, ctx.transverse_ratio(mesh.b, per) * nb
    if GearKind.INTERNAL in (ga.kind, gb.kind):
        return abs(radius_a - radius_b) if not generic else (
            radius_b - radius_a if gb.kind is GearKind.INTERNAL else radius_a - radius_b)
    return radius_a + radius_b


# ---------------------------------------------------------------- coaxial

COAXIAL_TOLERANCE = 1e-4
"""Of the module: two profile-shifted meshes whose zero-backlash centre distances differ by
less put one planet axis in one place (a shift written to 4 decimals, as the help gives it,
is off by about 1e-5 m_n; the jam check itself allows 1e-3 m_n of backlash)."""


def coaxial(ctx: Context, cluster: Cluster) -> list[ConstraintResult]:
    out: list[ConstraintResult] = []
    if not cluster.parallel:  # bevel planets: the cone geometry is the pair room's
        return out
    radius: dict[str, tuple[CentralMesh, Expr, Expr]] = {}
    for body in cluster.bodies:
        meshes = [cm for cm in cluster.central if ctx.gear(cm.planet_gear).body == body]
        meshes.sort(key=lambda cm: cm.internal)  # the sun mesh first
        if not meshes:
            continue
        first = meshes[0]
        a0, g0 = center(ctx, first.mesh, False), center(ctx, first.mesh, True)
        radius[body] = (first, a0, g0)
        for cm in meshes[1:]:
            out.append(_equal_centres(ctx, cluster, first, cm, a0, g0, meshes))
    for mesh in cluster.inner:
        pa, pb = ctx.gear(mesh.a).body, ctx.gear(mesh.b).body
        if pa in radius and pb in radius:
            out.append(_triangle(ctx, mesh, radius[pa], radius[pb]))
    return out


def _equal_centres(ctx: Context, cluster: Cluster, first: CentralMesh, cm: CentralMesh,
                   a0: Expr, g0: Expr, siblings: Sequence[CentralMesh]) -> ConstraintResult:
    """Two central gears put one planet axis at the same radius (Eq. 1.27 form)."""
    gears = (first.central_gear, first.planet_gear, cm.planet_gear, cm.central_gear)
    spans = tuple(ctx.tooth_span(g) for g in gears)
    explicit = first.mesh.center_distance is not None or cm.mesh.center_distance is not None
    shifted = any(ctx.gear(g).profile_shift != 0 for g in gears)
    fergusson = any(s.internal == cm.internal and s.planet_gear == cm.planet_gear
                    and s is not cm and s.central_gear != cm.central_gear for s in siblings)
    central = cm.central_gear
    if explicit:
        relation = sympy.Eq(center(ctx, cm.mesh, True), g0, evaluate=False)
        exact = sympy.Eq(center(ctx, cm.mesh, False), a0, evaluate=False)
        detail = (f"`{cm.mesh.name}` at {length_text(exact.lhs)} and `{first.mesh.name}` at "
                  f"{length_text(exact.rhs)} from the main axis")
    else:
        sign = 1 if cm.internal else -1
        planet = cm.planet_gear
        per = central
        expected_g = sympy.expand(center(ctx, first.mesh, True, per)) + sign * ctx.symbol(planet)
        expected = sympy.expand(center(ctx, first.mesh, False, per)) + sign * ctx.teeth(planet)
        relation = sympy.Eq(ctx.symbol(central), expected_g, evaluate=False)
        exact = sympy.Eq(ctx.teeth(central), expected, evaluate=False)
        detail = (f"`{central}` needs {sympy.sstr(expected)} teeth to put `{planet}` at the "
                  f"centre distance of `{first.mesh.name}` ({length_text(a0)}); it has "
                  f"{sympy.sstr(ctx.teeth(central))}")
    satisfied = decide(exact)
    standing = [_standing(ctx, x.mesh) for x in (cm, first)] if explicit else [None, None]
    if any(v is not None for v in standing):   # a shifted mesh beside a stated one: its a_w
        lhs, rhs = (v if v is not None else side for v, side in zip(standing, (exact.lhs, exact.rhs)))
        if as_expr(lhs).is_number and as_expr(rhs).is_number:
            exact = sympy.Eq(sympy.N(lhs, 12), sympy.N(rhs, 12), evaluate=False)
            module = next((mod for g in gears if (mod := ctx.gear(g).module) is not None), 1)
            satisfied = bool(abs(float(lhs) - float(rhs)) <= COAXIAL_TOLERANCE * float(module))
            detail = (f"`{cm.mesh.name}` at {length_text(exact.lhs)} and `{first.mesh.name}` at "
                      f"{length_text(exact.rhs)} from the main axis (a profile-shifted mesh without a "
                      "stated distance at its zero-backlash one)")
    ring = None if explicit or satisfied is not False else _declared_gear(ctx, first, cm)
    if ring is not None:
        return ring
    sized = any(ctx.gear(g).module is not None for g in gears)
    hint = ""
    if shifted and not explicit:
        aw0, awj = (ctx.operating(first.mesh), ctx.operating(cm.mesh)) if sized else \
            (_operating_in_modules(ctx, first), _operating_in_modules(ctx, cm))
        unit = (lambda v: f"{float(v) * 1000:.6g} mm") if sized else (lambda v: f"{float(v):.6g} m")
        if aw0 is not None and awj is not None:
            exact = sympy.Eq(sympy.N(awj, 12), sympy.N(aw0, 12), evaluate=False)
            module = next((mod for g in gears if (mod := ctx.gear(g).module) is not None), 1) if sized else 1
            satisfied = bool(abs(float(awj) - float(aw0)) <= COAXIAL_TOLERANCE * float(module))
            detail = (f"profile shifted: `{cm.mesh.name}` runs at {unit(awj)} and "
                      f"`{first.mesh.name}` at {unit(aw0)} without backlash")
        else:
            satisfied = None
            detail += ("; profile shift moves the operating centre distance: the pair geometry "
                       "checks it (`center-distance-inconsistent`)")
    elif satisfied is False and not explicit:
        needed = _required_shift(ctx, cm, a0)
        closes = "" if needed is None else f"{_shift_name(cm)} = {needed:.4f}"
        if fergusson:
            detail += (f"; `{central}` meshes the same planet as another ring (Fergusson's paradox, "
                       "seed Fig. 1.40) and needs a profile shift to run at that centre distance")
        if closes:
            detail += f"; the profile shift {closes} closes it (ISO 21771)"
        if not sized:  # no tooth size, no geometry: a profile-shifted set, perhaps
            satisfied = None
            hint = (f"without a tooth size this may be a profile-shifted set: give `{cm.mesh.name}` "
                    f"the shift {closes}" if closes else _fergusson_hint(ctx, cm, first, a0, siblings)
                    if fergusson else
                    f"no profile shift closes it: `{central}` teeth must be {sympy.sstr(expected)}")
        elif closes:
            hint = closes
        elif fergusson:
            hint = _fergusson_hint(ctx, cm, first, a0, siblings)
    return ConstraintResult("coaxial", relation, exact, satisfied, detail, gears, spans,
                            "Eq. 1.27", length=explicit or (sized and isinstance(exact.lhs, sympy.Float)),
                            hint=hint)


def _standing(ctx: Context, mesh: Mesh) -> Expr | None:
    """Where a profile-shifted mesh that states no centre distance puts the planet axis: its
    zero-backlash distance (None: stated, unshifted, or not figured)."""
    if mesh.center_distance is not None or all(ctx.gear(g).profile_shift == 0 for g in (mesh.a, mesh.b)):
        return None
    return ctx.operating(mesh)


def _fergusson_hint(ctx: Context, cm: CentralMesh, first: CentralMesh, a0: Expr,
                    siblings: Sequence[CentralMesh]) -> str:
    """No shift brings a Fergusson ring to the first mesh's distance, and the other ring's
    count would make the rings one: one `center_distance` for all the planet's meshes,
    midway between their own (each mesh's shift then reaches it), is what to state."""
    own = [as_expr(center(ctx, s.mesh, False)) for s in siblings]
    lead = (f"no profile shift brings `{cm.mesh.name}` to the {length_text(a0)} of `{first.mesh.name}`, "
            f"and `{cm.central_gear}`'s teeth differ from the other ring's on purpose (Fergusson's paradox)")
    sized = not any(v.has(MODULE) for v in own)
    values = [float(v if sized else v.subs(MODULE, 1)) for v in own if v.is_number or v.has(MODULE)]
    if len(values) != len(own):
        return lead + ": state one `center_distance` on each of the planet's meshes and shift the profiles to it"
    middle = (min(values) + max(values)) / 2
    spread = f"midway between their own {length_text(own[values.index(min(values))])} " \
             f"and {length_text(own[values.index(max(values))])}"
    if not sized:
        return (lead + f": give the train a `module`, then state one `center_distance` on each of the planet's "
                f"meshes, {middle:.6g} modules ({spread}), and shift the profiles to it")
    return (lead + f": state `center_distance = {middle * 1000:.6g}mm` on each of the planet's meshes "
            f"({spread}) and shift the profiles to it, as each mesh's help then says")


def _shift_name(cm: CentralMesh) -> str:
    """`x_annulus - x_planet` (a ring's mesh) or `x_sun + x_planet` (a sun's)."""
    return f"x_{cm.central_gear} {'-' if cm.internal else '+'} x_{cm.planet_gear}"


def _mesh_angles(ctx: Context, cm: CentralMesh) -> tuple[Expr, Expr, Expr]:
    """(z sum, a_n, a_t) of a central mesh: z_c - z_p for a ring, z_c + z_p for a sun."""
    zc, zp = ctx.teeth(cm.central_gear), ctx.teeth(cm.planet_gear)
    planet = ctx.gear(cm.planet_gear)
    alpha_t = shift.transverse_angle(planet.pressure_angle, planet.helix_angle)
    return (zc - zp if cm.internal else zc + zp), planet.pressure_angle, alpha_t


def _required_shift(ctx: Context, cm: CentralMesh, distance: Expr) -> float | None:
    """The shift sum that brings `cm` to the first mesh's centre distance (shift.py)."""
    z_sum, alpha_n, alpha_t = _mesh_angles(ctx, cm)
    ratio = sympy.cancel(center(ctx, cm.mesh, False) / distance)
    return shift.required_shift(ratio, z_sum, alpha_n, alpha_t)


def _operating_in_modules(ctx: Context, cm: CentralMesh) -> float | None:
    """A shifted mesh's zero-backlash centre distance in module units (no module given)."""
    z_sum, alpha_n, alpha_t = _mesh_angles(ctx, cm)
    xc, xp = ctx.gear(cm.central_gear).profile_shift, ctx.gear(cm.planet_gear).profile_shift
    reference = center(ctx, cm.mesh, False).subs(MODULE, 1)
    return shift.operating_distance(reference, xc - xp if cm.internal else xc + xp, z_sum,
                                    alpha_n, alpha_t)


def _declared_gear(ctx: Context, first: CentralMesh, cm: CentralMesh) -> ConstraintResult | None:
    """Two external central gears on one planet gear that close the coaxial condition
    only if the larger is internal (N_r = N_s + 2 N_p, Eq. 1.27): a ring written `gear`."""
    if first.internal or cm.internal or first.planet_gear != cm.planet_gear:
        return None
    planet = cm.planet_gear
    for ring, sun in ((cm, first), (first, cm)):
        central = ring.central_gear
        if ctx.gear(central).kind is not GearKind.EXTERNAL:
            continue
        as_ring = ctx.transverse(central) * (ctx.teeth(central) - ctx.teeth(planet)) / 2
        if decide(sympy.Eq(as_ring, center(ctx, sun.mesh, False), evaluate=False)) is not True:
            continue
        gears = (sun.central_gear, planet, planet, central)
        relation = sympy.Eq(ctx.symbol(central), ctx.symbol(sun.central_gear) + 2 * ctx.symbol(planet),
                            evaluate=False)
        exact = sympy.Eq(ctx.teeth(central), ctx.teeth(sun.central_gear) + 2 * ctx.teeth(planet),
                         evaluate=False)
        teeth = sympy.sstr(ctx.teeth(central))
        detail = (f"`{central}` is declared `gear` (external teeth), so it cannot be coaxial with "
                  f"`{sun.central_gear}`; as an internal gear it would be: {teeth} = "
                  f"{sympy.sstr(ctx.teeth(sun.central_gear))} + 2*{sympy.sstr(ctx.teeth(planet))}")
        hint = (f"an internal gear is a `ring`: declare it `ring {central.split('.')[-1]} "
                f"(teeth = {teeth})`")
        return ConstraintResult("coaxial", relation, sympy.false, False, detail, gears,
                                tuple(ctx.tooth_span(g) for g in gears), "Eq. 1.27", hint=hint)
    return None


def _triangle(ctx: Context, mesh: Mesh, pa: tuple[CentralMesh, Expr, Expr],
              pb: tuple[CentralMesh, Expr, Expr]) -> ConstraintResult:
    """Meshing planets of one cluster: their radii and centre distance close a triangle."""
    (cma, ra, ga), (cmb, rb, gb) = pa, pb
    d, dg = center(ctx, mesh, False), center(ctx, mesh, True)

    def tri(x: Expr, y: Expr, z: Expr) -> Any:
        return sympy.And(sympy.Le(x, y + z, evaluate=False), sympy.Le(y, x + z, evaluate=False),
                         sympy.Le(z, x + y, evaluate=False), evaluate=False)

    relation, exact = tri(ga, gb, dg), tri(ra, rb, d)
    body_a, body_b = ctx.gear(mesh.a).body, ctx.gear(mesh.b).body
    detail = (f"`{body_a}` at {length_text(ra)}, `{body_b}` at {length_text(rb)} from the main axis and "
              f"{length_text(d)} apart must close a triangle (radially stacked when equal)")
    gears = (cma.central_gear, mesh.a, mesh.b, cmb.central_gear)
    return ConstraintResult("coaxial", relation, exact, decide(exact), detail, gears,
                            tuple(ctx.tooth_span(g) for g in gears), "Eq. 1.27", length=True)


# ---------------------------------------------------------------- harmonic drive

def harmonic(ctx: Context, mesh: Mesh) -> ConstraintResult:
    """Eq. 1.33: N_c - N_f a positive multiple of the lobes; g = -(N_c - N_f)/N_f, spline held."""
    flex, spline = (mesh.a, mesh.b) if ctx.gear(mesh.a).kind is GearKind.EXTERNAL else (mesh.b, mesh.a)
    nf, nc = ctx.teeth(flex), ctx.teeth(spline)
    sf, sc = ctx.symbol(flex), ctx.symbol(spline)
    relation = sympy.And(sympy.StrictGreaterThan(sc - sf, 0, evaluate=False),
                         integral((sc - sf) / WAVE_LOBES), evaluate=False)
    exact = sympy.And(sympy.StrictGreaterThan(nc - nf, 0, evaluate=False),
                      integral((nc - nf) / WAVE_LOBES), evaluate=False)
    g = sympy.cancel(-(nc - nf) / nf)
    more = sympy.sstr(nc - nf) + (" tooth" if nc - nf in (1, -1) else " teeth")
    detail = (f"`{spline}` has {more} more than `{flex}`; a {WAVE_LOBES}-lobe "
              f"wave generator needs a positive multiple of {WAVE_LOBES}. With `{spline}` held, "
              f"w_{flex}/w_{mesh.carrier} = -(N_c - N_f)/N_f = {sympy.sstr(g)}")
    return ConstraintResult("harmonic-teeth", relation, exact, decide(exact), detail,
                            (flex, spline, mesh.carrier or ""), (ctx.tooth_span(spline), ctx.tooth_span(flex)),
                            "Eq. 1.33")
