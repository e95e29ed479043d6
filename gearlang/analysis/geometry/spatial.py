"""Pairs on non-parallel axes: straight/spiral bevel (intersecting, seed §1.14.3) and
crossed-helical (skew, seed §1.10.2).

Bevel figures are at the heel (outer end, where bevel tooth data are specified); the
contact ratio is that of Tredgold's equivalent spur pair on the back cones (seed Fig. 1.29):
r_v = r / cos(delta). Crossed-helical pairs have point contact; their contact ratio here is
the normal-section estimate with virtual spur gears of z / cos^3(beta) teeth.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy

from gearlang.analysis.geometry import involute as inv_
from gearlang.analysis.geometry.involute import ToothGeometry, is_num
from gearlang.analysis.geometry.tooth import add_circles, side_of, signed_spiral
from gearlang.model import Gear, Mesh, Train

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr


def _virtual(t: ToothGeometry, teeth: Expr) -> ToothGeometry:
    from dataclasses import replace
    return replace(t, teeth=teeth, module_t=t.module_n, alpha_t=t.alpha_n, beta=sympy.Integer(0))


def _spur_contact(pair, v1: ToothGeometry, v2: ToothGeometry, label: str) -> None:
    center = v1.pitch_radius + v2.pitch_radius
    part1, part2 = inv_.path_of_contact("external", v1.tip_radius, v1.base_radius, v2.tip_radius,
                                        v2.base_radius, center, v1.alpha_t)
    p_b = inv_.base_pitch(v1.module_t, v1.alpha_t)
    pair.data["path_parts"] = (part1, part2)
    # the equivalent spur pair itself, in metres, for the line-of-action plot
    pair.data["equivalent"] = {
        "label": label, "center_distance": float(center),
        "pitch_radius": (float(v1.pitch_radius), float(v2.pitch_radius)),
        "base_radius": (float(v1.base_radius), float(v2.base_radius)),
        "tip_radius": (float(v1.tip_radius), float(v2.tip_radius)),
        "module": float(v1.module_t)}
    pair.add("path_of_contact", "g_a", f"path of contact ({label})", part1 + part2, "mm")
    pair.add("contact_ratio_transverse", "eps_a", f"contact ratio ({label})", (part1 + part2) / p_b, "")
    pair.add("contact_ratio_total", "eps_g", f"total contact ratio ({label})", (part1 + part2) / p_b, "")


def bevel(pair, train: Train, mesh: Mesh, g1: Gear, g2: Gear, t1: ToothGeometry, t2: ToothGeometry) -> None:
    """Pitch cone angles tan d1 = sin S / (z2/z1 + cos S) (in the quadrant of atan2),
    d2 = S - d1; cone distance R = r1 / sin d1; Tredgold's back-cone spur pair for the
    contact ratio while both cone angles are under 90 degrees."""
    shaft = mesh.shaft_angle if mesh.shaft_angle is not None else sympy.pi / 2
    z1, z2 = t1.teeth, t2.teeth
    # atan2: past 90 degrees (a shaft angle over 90 and z2/z1 < -cos S) the cone opens inward
    delta1 = sympy.atan2(sympy.sin(shaft), z2 / z1 + sympy.cos(shaft))
    delta2 = shaft - delta1
    pair.add("shaft_angle", "Sigma", "shaft angle", shaft, "deg")
    pair.add(f"pitch_cone_angle_{side_of(pair, g1.name)}", f"delta_{g1.name}",
             f"pitch cone angle of `{g1.name}`", delta1, "deg")
    pair.add(f"pitch_cone_angle_{side_of(pair, g2.name)}", f"delta_{g2.name}",
             f"pitch cone angle of `{g2.name}`", delta2, "deg")
    add_circles(pair, g1.name, t1, delta1)
    add_circles(pair, g2.name, t2, delta2)
    pair.add("cone_distance", "R", "outer cone distance r / sin(delta)", t1.pitch_radius / sympy.sin(delta1), "mm")
    pair.add("center_distance", "E", "centre distance (intersecting axes)", sympy.Integer(0), "mm")
    pair.add("operating_pressure_angle", "alpha_wt", "pressure angle", t1.alpha_n, "deg")
    inward = [g.name for g, d in ((g1, delta1), (g2, delta2)) if is_num(d) and d >= sympy.pi / 2]
    if inward:  # Tredgold's back cone is a plane (crown gear) or turns inside out (internal bevel)
        pair.notes.append(f"contact ratio not computed: the pitch cone angle of `{inward[0]}` is "
                          "90 degrees or more (a crown or internal bevel gear), where Tredgold's "
                          "back-cone spur pair (external, z_v = z / cos(delta)) does not apply")
    elif is_num(delta1, delta2, t1.module_n):
        zv1, zv2 = z1 / sympy.cos(delta1), z2 / sympy.cos(delta2)
        pair.data["virtual_teeth"] = {g1.name: zv1, g2.name: zv2}   # the undercut check's z
        pair.add("virtual_teeth_a" if g1.name == pair.a else "virtual_teeth_b", f"z_v,{g1.name}",
                 f"Tredgold's virtual teeth of `{g1.name}` z / cos(delta)", zv1, "")
        pair.add("virtual_teeth_b" if g1.name == pair.a else "virtual_teeth_a", f"z_v,{g2.name}",
                 f"Tredgold's virtual teeth of `{g2.name}` z / cos(delta)", zv2, "")
        pair.data["alpha_op"] = t1.alpha_n
        _spur_contact(pair, _virtual(t1, zv1), _virtual(t2, zv2), "Tredgold back-cone spur pair")
    if inward:
        return
    pair.add("relative_curvature", "dkappa", "relative curvature of the back-cone pair",
             (1 / (t1.pitch_radius / sympy.cos(delta1)) + 1 / (t2.pitch_radius / sympy.cos(delta2)))
             / sympy.sin(t1.alpha_n), "1/mm", "Eq. 1.7b")


def crossed(pair, train: Train, mesh: Mesh, g1: Gear, g2: Gear, t1: ToothGeometry, t2: ToothGeometry) -> None:
    """Each gear its own helix; E = r1 + r2 with r = z m_n / (2 cos beta); shaft angle
    psi_i + psi_o with the seed's signs (left hand positive, §1.10.2)."""
    add_circles(pair, g1.name, t1)
    add_circles(pair, g2.name, t2)
    shaft = sympy.Abs(signed_spiral(g1) + signed_spiral(g2))
    pair.add("shaft_angle", "Sigma", "shaft angle psi_i + psi_o", shaft, "deg", "§1.10.2")
    pair.data["shaft_angle"] = shaft
    pair.add("center_distance", "E", "centre distance r1 + r2", t1.pitch_radius + t2.pitch_radius, "mm")
    pair.add("operating_pressure_angle", "alpha_n", "normal pressure angle", t1.alpha_n, "deg")
    if is_num(t1.beta, t2.beta, t1.module_n):
        zn1 = t1.teeth / sympy.cos(t1.beta) ** 3
        zn2 = t2.teeth / sympy.cos(t2.beta) ** 3
        pair.data["alpha_op"] = t1.alpha_n
        _spur_contact(pair, _virtual(t1, zn1), _virtual(t2, zn2), "normal-section estimate, z/cos^3(beta)")
