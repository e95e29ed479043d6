"""Meshes that share one pair of axes must run at one centre distance: reverted compound
trains, and Fergusson's paradox (seed Fig. 1.40, Eq. 1.29-1.32), where one planet axis
meshes two rings whose teeth differ and profile shift makes up the difference.

The operating centre distance is forced by the first mesh of the group that states one
(`center_distance` or `at`), else by the first mesh in source order; every other mesh of
the group needs the shift sum that puts its zero-backlash distance there:

    inv a_w' = inv a_t + 2 tan a_n (x1 +/- x2)/(z1 +/- z2),  a_w' = a cos a_t / cos a_w'
    =>  x1 +/- x2 = (z1 +/- z2) (inv a_w' - inv a_t) / (2 tan a_n),  cos a_w' = a cos a_t / E.

Unshifted groups without a stated centre distance are the constraints room's tooth-count
coaxial check; this module reports only when profile shift or a stated distance is involved.
It also words the help of a pair set too close or too far apart: the shift sum that reaches
the distance, or, where none can, where to put the axes.
"""

from __future__ import annotations

import math
from typing import Iterable

import sympy

from gearlang.analysis.geometry.axes import (center_distance_from_joints, given_center_distance,
                                             shared_axis_groups)
from gearlang.analysis.geometry.involute import inv, is_num, num
from gearlang.analysis.geometry.quantities import PairGeometry
from gearlang.diagnostics import Diagnostic, Label, error, warning
from gearlang.exact import as_expr
from gearlang.model import MeshKind, Train


def required_shift_sum(pair: PairGeometry, center: sympy.Expr) -> float | None:
    """x1 + x2 (external) or x2 - x1 (internal) for zero backlash at `center`."""
    if len(pair.tooth) != 2:
        return None
    t1, t2 = (pair.tooth[pair.data["gear1"]], pair.tooth[pair.data["gear2"]])
    internal = pair.kind is MeshKind.INTERNAL
    reference = (t2.pitch_radius - t1.pitch_radius) if internal else (t1.pitch_radius + t2.pitch_radius)
    z_sum = (t2.teeth - t1.teeth) if internal else (t1.teeth + t2.teeth)
    if not is_num(reference, center, t1.alpha_t):
        return None
    cosine = reference * sympy.cos(t1.alpha_t) / center
    if not 0 < num(cosine) <= 1:
        return None
    if _at_reference(cosine, t1.alpha_t):
        return 0.0   # a_w' = a_t: inv a_w' - inv a_t is sympy's exact 0
    alpha = sympy.acos(cosine)
    return num(z_sum * (inv(alpha) - inv(t1.alpha_t)) / (2 * sympy.tan(t1.alpha_n)))


def _at_reference(cosine: sympy.Expr, alpha_t: sympy.Expr) -> bool:
    """Whether cos a_w' is cos(a_t) itself, a_t = r pi with 0 < r < 1/2: then sympy's acos
    gives a_t back (acos(cos x) = x on [0, pi]); asked first, it builds its table of
    special values (9 ms, once a process) to find that out."""
    if not (isinstance(cosine, sympy.cos) and cosine.args[0] == alpha_t):
        return False
    if not (alpha_t.is_Mul and len(alpha_t.args) == 2 and alpha_t.args[1] is sympy.pi):
        return False
    share = alpha_t.args[0]
    return bool(share.is_Rational and 0 < share < sympy.Rational(1, 2))


def check_shared_axes(train: Train, pairs: list[PairGeometry]) -> list[Diagnostic]:
    by_mesh = {p.mesh: p for p in pairs}
    out: list[Diagnostic] = []
    meshes = [p.mesh for p in pairs if p.kind in (MeshKind.EXTERNAL, MeshKind.INTERNAL) and p.tooth]
    for group in shared_axis_groups(train, meshes):
        members = [by_mesh[m] for m in group]
        shifted = any(any(t.x != 0 for t in p.tooth.values()) for p in members)
        stated = [p for p in members if given_center_distance(train, p.mesh) is not None]
        leader = stated[0] if stated else members[0]
        e = leader.center_distance
        if e is None or not is_num(e):
            continue
        for p in members:
            p.data["json_shared_axes"] = {"with": [q.name for q in members if q is not p],
                                          "forced_by": leader.name,
                                          "center_distance": num(e) * 1000}
        if not shifted and not stated:
            for p in members:
                if p is not leader:
                    p.data["json_shared_axes"]["required_shift_sum"] = required_shift_sum(p, e)
            continue
        for p in members:
            if p is leader:
                continue
            if p in stated:
                p.data["json_shared_axes"]["required_shift_sum"] = required_shift_sum(p, e)
                mine = p.center_distance
                if mine is not None and is_num(mine) and abs(num(mine) - num(e)) > 1e-9 * max(1.0, num(e)):
                    out.append(error(
                        "center-distance-inconsistent",
                        f"`{p.name}` states {num(mine) * 1000:.6g} mm between axes that `{leader.name}` "
                        f"puts {num(e) * 1000:.6g} mm apart",
                        p.mesh.span, label="shares both axes with another mesh",
                        labels=(Label(leader.mesh.span, f"E = {num(e) * 1000:.6g} mm"),),
                        help="meshes on the same two axes run at one centre distance: state it once"))
                continue  # its own backlash check (center-distance-too-small) covers the rest
            own = p.data.get("zero_backlash")
            if own is None or not is_num(own):
                continue
            need = required_shift_sum(p, e)
            p.data["json_shared_axes"]["required_shift_sum"] = need
            delta = num(own) - num(e)
            module = p.value("module_normal") or 0.0
            if abs(delta) <= 1e-3 * module:  # JAM_TOLERANCE of pairs_checks
                continue
            which = "x2 - x1" if p.kind is MeshKind.INTERNAL else "x1 + x2"
            help_line = ((on_the_unshared_gear(train, p, need) or f"give `{p.name}` a shift sum {which} = {need:.4f}")
                         if need is not None else f"change the teeth of `{p.name}`")
            labels = (Label(leader.mesh.span, f"forces E = {num(e) * 1000:.6g} mm"),)
            # an external pair jams closer than its zero-backlash distance, an internal one
            # farther (pairs_involute.backlash_from_center_change)
            jams = delta < 0 if p.kind is MeshKind.INTERNAL else delta > 0
            if jams:
                out.append(error(
                    "center-distance-inconsistent",
                    f"`{p.name}` needs {num(own) * 1000:.6g} mm between its axes for zero backlash, "
                    f"but its axes are {num(e) * 1000:.6g} mm apart: the teeth jam",
                    p.mesh.span, label="shares both axes with another mesh", labels=labels,
                    notes=("meshes on the same two axes run at one centre distance "
                           "(Fergusson's paradox, seed Fig. 1.40)",), help=help_line))
            else:
                out.append(warning(
                    "center-distance-inconsistent",
                    f"`{p.name}` runs {abs(delta) * 1000:.4g} mm "
                    f"{'closer' if p.kind is MeshKind.INTERNAL else 'wider'} than its zero-backlash "
                    f"distance: extra backlash",
                    p.mesh.span, label="shares both axes with another mesh", labels=labels,
                    help=help_line))
    return out


SHIFT_REACH = 2.0
"""The largest shift sum the help suggests (|x| beyond about 1 a gear points or undercuts)."""


def on_the_unshared_gear(train: Train | None, pair: PairGeometry, need: float) -> str | None:
    """A shift sum put on the one gear of `pair` that no other mesh on these two axes has (a
    sun's or a ring's, not the planet's, whose shift would move its other meshes' distances):
    `give `sun` `profile_shift = 0.8350``; None when neither or both are shared."""
    if train is None or len(pair.tooth) != 2:
        return None
    meshes = [m for m in train.meshes if m.kind in (MeshKind.EXTERNAL, MeshKind.INTERNAL)]
    group = next((g for g in shared_axis_groups(train, meshes) if pair.mesh in g), [])
    g1, g2 = pair.data["gear1"], pair.data["gear2"]
    others = {g: [m.name for m in group if m is not pair.mesh and g in (m.a, m.b)] for g in (g1, g2)}
    if bool(others[g1]) == bool(others[g2]):
        return None
    x1, x2 = (num(pair.tooth[g].x) if is_num(pair.tooth[g].x) else 0.0 for g in (g1, g2))
    internal = pair.kind is MeshKind.INTERNAL   # x2 - x1 (gear2 the ring), else x1 + x2
    free, shared = (g2, g1) if others[g1] else (g1, g2)
    x = (need + x1 if internal else need - x1) if free == g2 else (x2 - need if internal else need - x2)
    meshed = ", ".join(f"`{n}`" for n in others[shared])
    return (f"give `{free}` the attribute `profile_shift = {x:.4f}` ({'x2 - x1' if internal else 'x1 + x2'} = "
            f"{need:.4f}; not on `{shared}`, which also meshes {meshed} on these axes: a shift on it "
            f"would move {'that distance' if len(others[shared]) == 1 else 'those distances'})")


def shift_help(pair: PairGeometry, fallback: str, train: Train | None = None) -> str:
    """The profile-shift sum that makes the stated centre distance the zero-backlash one (on
    the gear no other mesh of these axes shares, where one is: `on_the_unshared_gear`)."""
    center = pair.center_distance
    need = required_shift_sum(pair, center) if center is not None else None
    if need is None:
        return fallback
    which = "x2 - x1" if pair.kind is MeshKind.INTERNAL else "x1 + x2"
    g1, g2 = pair.data["gear1"], pair.data["gear2"]
    x1, x2 = (num(pair.tooth[g].x) if g in pair.tooth and is_num(pair.tooth[g].x) else 0.0 for g in (g1, g2))
    have = x2 - x1 if pair.kind is MeshKind.INTERNAL else x1 + x2
    reference = pair.value("reference_center_distance")
    if reference is not None and (abs(need) > SHIFT_REACH or abs(have - need) < 1e-4):
        # the shift sum that would reach it is out of practice, or already given: move the axes
        return (f"no profile shift makes this pair work {num(center) * 1000:.6g} mm apart ({which} = "
                f"{need:.4g} would be needed): bring the axes near {reference * 1000:.6g} mm, "
                f"or {fallback.split(', or ')[0]}")
    single = on_the_unshared_gear(train, pair, need)
    if single is not None:
        return f"{single}, or {fallback.split(', or ')[0]}"
    return (f"shift the profiles so that {which} = {need:.4f} (`{g1}`, `{g2}`: `profile_shift = ...`), "
            f"or {fallback.split(', or ')[0]}")


def too_close_help(train: Train, pair: PairGeometry) -> str:
    """How far apart the axes must go: the zero-backlash a_w, from `center_distance` or
    from the joints' `at` positions (which set it when the mesh does not)."""
    need = pair.data.get("zero_backlash")
    if need is None or not is_num(need):
        return "increase `center_distance` or reduce the profile shift"
    a_w = f"{num(need) * 1000:.6g} mm"
    if pair.mesh.center_distance is not None:
        return f"increase `center_distance` to {a_w.replace(' ', '')} (zero backlash), or reduce the profile shift"
    given = given_center_distance(train, pair.mesh)
    now = num(given) * 1000 if given is not None and is_num(given) else None
    where = ("put both axes on one point" if now is not None and now <= 0 else
             f"put the axes {now:.6g} mm apart" if now is not None else "put the axes too close")
    return f"the joints' `at` positions {where}: place them {a_w} apart (zero backlash), or reduce the profile shift"


def stated_twice(train: Train, pair: PairGeometry) -> Iterable[Diagnostic]:
    """What a spec states twice must agree: a mesh's `center_distance` and its axes' `at`
    positions (the pair was figured at the first while the axes stood at the second); and
    its `backlash` and the centre distance, which alone sets the backlash (Eq. 1.13)."""
    yield from _backlash_stated(pair)
    stated, placed = pair.mesh.center_distance, center_distance_from_joints(train, pair.mesh)
    if stated is None or placed is None or not is_num(stated, placed):
        return
    same = (as_expr(placed) - stated).is_zero
    if same or (same is None and math.isclose(num(placed), num(stated), rel_tol=1e-12)):
        return
    yield error("center-distance-inconsistent",
                f"`{pair.name}` states `center_distance = {num(stated) * 1000:.6g}mm`, but the `at` "
                f"positions of its axes put them {num(placed) * 1000:.6g} mm apart",
                pair.mesh.span, label="centre distance stated here and by the axes' positions",
                help=f"keep one: drop `center_distance = {num(stated) * 1000:.6g}mm` (the axes then "
                     f"give {num(placed) * 1000:.6g} mm), or move the `at` positions "
                     f"{num(stated) * 1000:.6g} mm apart")


def _backlash_stated(pair: PairGeometry) -> Iterable[Diagnostic]:
    """A stated backlash is the teeth's: thinned by it (a tooth thickness allowance, as
    `gearlang cad` builds them) at the centre distance the pair stands at. A centre distance
    beyond the zero-backlash a_w opens j_t = 2 E (inv a' - inv a_w) more (Eq. 1.13), so the
    pair then has the sum, not the backlash asked for."""
    stated, opened = pair.mesh.backlash, pair.value("backlash_circumferential")
    thick = [num(t.module_t) * (math.pi / 2 + (-2 if t.internal else 2) * num(t.x) * math.tan(num(t.alpha_n)))
             for t in pair.tooth.values() if is_num(t.module_t, t.x, t.alpha_n)]
    if stated is not None and is_num(stated) and thick and num(stated) >= min(thick):
        m_n = pair.value("module_normal") or 1.0
        yield error("backlash-too-large",
                    f"`{pair.name}` asks for {num(stated) * 1000:.4g} mm of backlash, but its teeth are "
                    f"{min(thick) * 1000:.4g} mm thick on the pitch circle: thinned by half of it each, their "
                    "tips would come to a point",
                    pair.mesh.span, label="the backlash thins these teeth",
                    notes=("a stated backlash thins the teeth (a tooth thickness allowance, half to each "
                           "gear, as `gearlang cad` builds them); it is a small fraction of the module",),
                    help=f"give a backlash of a few hundredths of the module: 0.04-0.1 m_n is usual, "
                         f"{0.04 * m_n * 1000:.3g} to {0.1 * m_n * 1000:.3g} mm here")
        return
    if stated is None or opened is None or not is_num(stated) or opened <= 1e-9 * max(num(stated), 1e-9):
        return
    zero = pair.value("zero_backlash_center_distance")
    total = num(stated) + opened
    yield warning("backlash-not-met",
                  f"`{pair.name}` has {total * 1000:.4g} mm of backlash, not the {num(stated) * 1000:.4g} mm "
                  f"asked for: its centre distance opens {opened * 1000:.4g} mm beside the teeth's",
                  pair.mesh.span, label="backlash from the teeth and from the centre distance",
                  notes=("a stated backlash thins the teeth (a tooth thickness allowance, as `gearlang cad` "
                         "builds them); a centre distance beyond the zero-backlash one opens "
                         "j_t = 2 E (inv a' - inv a_w) more (Eq. 1.13)",),
                  help=(f"set the centre distance to a_w = {zero * 1000:.6g} mm (the teeth then give the "
                        f"backlash asked for), or drop the `backlash` (the centre distance alone "
                        f"gives {opened * 1000:.4g} mm)") if zero is not None else
                       "drop the `backlash`: the centre distance alone gives the backlash")
