"""Each mesh's efficiency: given (`efficiency = 0.99`), or eta = 1 - mu H_V from a mean
friction coefficient mu and the tooth loss factor H_V of the pair's geometry.

H_V (ISO/TR 14179-2; Niemann-Winter) is the sliding the teeth do per unit of rolling,
averaged over the path of contact: with eps_1, eps_2 the addendum contact ratios (each
gear's tip-to-pitch-point length on the line of action over the base pitch),
H_V = pi (1/z1 + 1/z2) / cos(beta_b) (1 - eps_a + eps_1^2 + eps_2^2) for an external
pair, which is Niemann's pi (u + 1)/(z1 u cos beta_b) (...) with u = z2/z1, and
pi (1/z1 - 1/z2) / cos(beta_b) (...) for an internal one (his u negative: (u - 1)/u).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Iterable

import sympy

from gearlang.analysis.geometry.quantities import PairGeometry
from gearlang.analysis.geometry.worm import (efficiency_wheel_driving, efficiency_worm_driving, friction_angle,
                                             lead_angle, worm_and_wheel)
from gearlang.diagnostics import Diagnostic, error, warning
from gearlang.model import Mesh, MeshKind, Train
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


@dataclass(frozen=True)
class MeshEfficiency:
    """Where a mesh's eta comes from: "given", "friction" (1 - mu H_V) or "ideal" (no data)."""

    mesh: str
    eta: Expr
    source: str
    friction: Expr | None = None
    loss_factor: float | None = None
    """H_V, for a mesh whose eta comes from its friction."""
    reverse: Expr | None = None
    """eta when gear b drives, where it differs (a worm: tan(gamma - rho') / tan(gamma)
    against tan(gamma) / tan(gamma + rho')); None: `eta` both ways."""

    def both_ways(self) -> tuple[Expr, Expr]:
        """(eta when gear a drives, eta when gear b drives)."""
        return self.eta, self.eta if self.reverse is None else self.reverse


def worm_efficiency(train: Train, mesh: Mesh, mu: Expr) -> MeshEfficiency | None:
    """A worm mesh's two efficiencies from its friction: tan(gamma) / tan(gamma + rho') with
    the worm driving, tan(gamma - rho') / tan(gamma) (0 when it self-locks) with the wheel
    driving, rho' = atan(mu / cos(alpha_n)); oriented to the mesh's gear a. None without
    the worm's starts and diameter factor."""
    roles = worm_and_wheel(train, mesh)
    if roles is None:
        return None
    worm, _ = roles
    if worm.teeth is None or worm.diameter_factor is None:
        return None
    gamma = lead_angle(worm.teeth, worm.diameter_factor)
    rho = friction_angle(mu, worm.pressure_angle)
    driving, driven = efficiency_worm_driving(gamma, rho), efficiency_wheel_driving(gamma, rho)
    if worm.name != mesh.a:
        driving, driven = driven, driving
    return MeshEfficiency(mesh.name, driving, "friction", mu, reverse=driven)


def tooth_loss_factor(pair: PairGeometry) -> float | None:
    """H_V of one parallel-axis pair from its path of contact; None without the geometry."""
    if pair.kind not in (MeshKind.EXTERNAL, MeshKind.INTERNAL):
        return None
    z1, z2 = (pair.tooth[g].teeth if g in pair.tooth else None
              for g in (pair.data.get("gear1"), pair.data.get("gear2")))
    lengths = pair.contact_lengths()
    base_pitch, eps_a = pair.value("base_pitch"), pair.value("contact_ratio_transverse")
    if z1 is None or z2 is None or lengths is None or not base_pitch or eps_a is None \
            or not (z1.is_number and z2.is_number):
        return None
    eps_1, eps_2 = lengths[0] / base_pitch, lengths[1] / base_pitch
    beta_b = pair.value("base_helix_angle") or 0.0
    teeth = 1 / float(z1) + (-1 if pair.kind is MeshKind.INTERNAL else 1) / float(z2)
    return math.pi * abs(teeth) / math.cos(beta_b) * (1 - eps_a + eps_1 ** 2 + eps_2 ** 2)


def has_losses(train: Train) -> bool:
    """Whether any mesh has an efficiency or a friction (its own or the train's)."""
    return any(m.efficiency is not None or m.friction is not None for m in train.meshes)


def mesh_efficiencies(train: Train, pairs: Iterable[PairGeometry]
                      ) -> tuple[dict[str, MeshEfficiency], list[Diagnostic]]:
    """eta of every mesh (ideal where nothing is given), and what kept one from being found.

    Adds H_V, mu and eta to the pair table of each mesh whose eta comes from its friction."""
    by_name = {pair.mesh.name: pair for pair in pairs}
    out: dict[str, MeshEfficiency] = {}
    diagnostics: list[Diagnostic] = []
    for mesh in train.meshes:
        given, mu = train.bind(mesh.efficiency), train.bind(mesh.friction)
        if given is not None:
            if not given.is_number:
                diagnostics.append(_not_a_number(mesh.name, "efficiency", mesh.span))
                continue
            out[mesh.name] = MeshEfficiency(mesh.name, given, "given")
            continue
        if mu is None:
            out[mesh.name] = MeshEfficiency(mesh.name, sympy.Integer(1), "ideal")
            continue
        if not mu.is_number:
            diagnostics.append(_not_a_number(mesh.name, "friction", mesh.span))
            continue
        if mesh.kind is MeshKind.WORM:
            worm = worm_efficiency(train, mesh, mu)
            if worm is not None:
                out[mesh.name] = worm
                continue
        pair = by_name.get(mesh.name)
        factor = tooth_loss_factor(pair) if pair is not None else None
        if factor is None:
            diagnostics.append(_needs_geometry(train, mesh, pair))
            continue
        eta = sympy.Integer(1) if mu == 0 else sympy.Float(1 - float(mu) * factor, 15)
        if not 0 < eta <= 1:
            diagnostics.append(error(
                "efficiency-out-of-range",
                f"friction {sympy.sstr(mu)} on `{mesh.name}` leaves eta = 1 - mu H_V = "
                f"{float(eta):.4g}, not in 0 < eta <= 1", mesh.span,
                notes=(f"H_V = {factor:.4g} (ISO/TR 14179-2)",),
                help="a mean friction coefficient of teeth is about `friction = 0.05`"))
            continue
        out[mesh.name] = MeshEfficiency(mesh.name, eta, "friction", mu, factor)
        if pair is not None:
            pair.add("tooth_loss_factor", "H_V", "tooth loss factor pi (1/z1 +/- 1/z2)/cos(beta_b) "
                     "(1 - eps_a + eps_1^2 + eps_2^2)", float(factor), "", "ISO/TR 14179-2")
            pair.add("friction", "mu", "mean coefficient of friction", mu, "")
            pair.add("mesh_efficiency", "eta", "mesh efficiency 1 - mu H_V", float(eta), "", "§1.8")
            pair.data["json_efficiency"] = {"loss_factor": float(factor), "friction": float(mu),
                                            "efficiency": float(eta)}
    return out, diagnostics


def _not_a_number(mesh: str, key: str, span) -> Diagnostic:
    return warning("loss-needs-value", f"the {key} of `{mesh}` is a free param: the efficiency needs its value",
                 span, help=f"give the param a value, e.g. `param mu = 0.05` with `{key} = mu`"
                 if key == "friction" else "give the param a value, e.g. `param eta = 0.98`")


def _needs_geometry(train: Train, mesh: Mesh, pair: PairGeometry | None) -> Diagnostic:
    """Why a friction coefficient gave no efficiency: no pair geometry (a module is missing,
    or a tooth count is a param without a value), or a kind H_V is not defined for (bevel,
    crossed, rack: the power flow leaves them out)."""
    if pair is not None and pair.kind not in (MeshKind.EXTERNAL, MeshKind.INTERNAL):
        return warning(
            "friction-needs-geometry",
            f"`{mesh.name}` is a {pair.kind.value} mesh: its friction coefficient is not turned "
            "into an efficiency", mesh.span,
            label="eta = 1 - mu H_V is for parallel-axis involute pairs (ISO/TR 14179-2)",
            help="the power flow takes external, internal and worm meshes only, so this train "
                 "has no efficiency yet; its ratios, torques and pair geometry are reported")
    gears = [train.gears[n] for n in (mesh.a, mesh.b) if n in train.gears]
    free = sorted({str(v) for g in gears if g.teeth is not None for v in train.bind(g.teeth).free_symbols})
    if free and all(g.module is not None for g in gears):   # sized, but the teeth wait for a value
        return warning(
            "friction-needs-geometry",
            f"`{mesh.name}` has a friction coefficient but no path of contact to turn it into an "
            f"efficiency: its teeth depend on {', '.join(f'`{n}`' for n in free)}", mesh.span,
            label="eta = 1 - mu H_V needs the pair's tooth counts as numbers",
            help=f"give the parameter a value, e.g. `param {free[0]} = 24`, or the mesh its "
                 "efficiency: `efficiency = 0.98`")
    return warning(
        "friction-needs-geometry",
        f"`{mesh.name}` has a friction coefficient but no path of contact to turn it "
        "into an efficiency", mesh.span,
        label="eta = 1 - mu H_V needs the pair's module, teeth and tooth system",
        help="give the gears a module (`module 2mm`), or the mesh its efficiency: "
             "`efficiency = 0.98`")
