"""What stops a CAD build before any B-rep is made, as located diagnostics.

All cheap, in this order: the analysis' geometry errors (a jammed or interfering pair is
not built); the CAD room's own prechecks on the exact tooth points: profiles and meshes
(gearlang.cad.checks.precheck), noncircular outlines (here), the deformed harmonic mesh
(checks.harmonic); the bevel placements (checks.bevel); rack bars too short for their
pinions, or posed off them (checks.racks); bodies that share a face plane
without meshing (checks.clearance); and the budget (`cad_faces`, `cad_seconds` of
gearlang.limits). A build that starts is then expected to give valid solids and clean
meshes; `--check` confirms it with OCCT (checks.meshes). No OCP import here.
"""

from __future__ import annotations

import math
import time
from typing import Callable

from gearlang.cad.checks.bevel import bevel_diagnostics
from gearlang.cad.checks.clearance import clearance_diagnostics
from gearlang.cad.checks.harmonic import wave_diagnostics
from gearlang.cad.checks.precheck import POSES, mesh_overlaps, profile_problems
from gearlang.cad.checks.racks import moving_rack_diagnostics, pose_diagnostics, reach_diagnostics
from gearlang.cad.layout.placement import Layout
from gearlang.cad.profiles.noncircular import crossing, dense_outline
from gearlang.diagnostics import Diagnostic, Label, error
from gearlang.limits import current
from gearlang.model import Mesh, Model, Train

# analysis codes whose error means the solids would interpenetrate, cannot be placed, or
# do not keep a tooth pair in contact (contact ratio below 1: the flanks part at times)
ANALYSIS_REFUSALS = frozenset({
    "center-distance-too-small", "center-distance-too-large", "center-distance-inconsistent",
    "internal-interference", "planet-clearance", "planet-spacing", "coaxial",
    "fergusson-assembly", "harmonic-teeth", "contact-ratio-too-low", "no-zero-backlash-distance",
    # helical or herringbone teeth of the wrong hand (or angle) cross each other along the
    # face: a transverse precheck at one section cannot see it, so the analysis' verdict stops it
    "helix-hand", "helix-angle-mismatch", "herringbone-single-helix",
})


def _mesh(layout: Layout, a: str, b: str) -> Mesh | None:
    return next((m for m in layout.train.meshes if {m.a, m.b} == {a, b}), None)


def layout_diagnostics(layout: Layout, at: float = 0.0) -> list[Diagnostic]:
    """Every reason not to build `layout` posed at input angle `at` (rad), before any
    geometry: errors refuse the build."""
    out: list[Diagnostic] = []
    analysis = layout.analysis
    if analysis is not None:
        out.extend(d for d in getattr(analysis, "diagnostics", ())
                   if d.code in ANALYSIS_REFUSALS and d.severity.value == "error")
    shapes, problems = profile_problems({n: s for n, s in layout.specs.items()
                                         if n not in layout.noncircular})
    out.extend(noncircular_profile_diagnostics(layout))
    for name, why in problems.items():
        gear = layout.train.gears[name]
        out.append(error("cad-bad-profile", f"the teeth of `{name}` cannot be built: {why}",
                         gear.attribute_spans.get("profile_shift", gear.span),
                         label="this tooth profile",
                         help="reduce the profile shift, use more teeth or a smaller pressure "
                              "angle, or a tooth system with a smaller root fillet"))
    flexible = {(m.a, m.b) for m in layout.train.meshes if m.carrier is not None}
    out.extend(wave_diagnostics(layout, shapes, flexible))
    refused_spans = {d.span for d in out}
    worst: dict[tuple[str, str], list] = {}
    for overlap in mesh_overlaps(layout, shapes, skip=flexible):
        if overlap.interferes:
            worst.setdefault((overlap.a, overlap.b), []).append(overlap)
    gears = layout.train.gears
    for (a, b), found in worst.items():
        mesh = _mesh(layout, a, b)
        span = mesh.span if mesh else layout.train.span
        if span in refused_spans:
            continue   # the analysis already said why this pair jams
        deepest = max(found, key=lambda o: o.depth)
        where = ", ".join(f"`{o.instance_a}` -- `{o.instance_b}`" for o in found)
        out.append(error(
            "cad-mesh-interference",
            f"the teeth of `{a}` and `{b}` would interpenetrate by {deepest.depth * 1000:.3g} um",
            span, label="these teeth overlap when posed in mesh",
            labels=tuple(Label(gears[n].span, f"`{n}`") for n in (a, b) if n in gears),
            notes=(f"deepest at input angle {math.degrees(deepest.angle):.4g} deg, checked at "
                   f"{POSES} angles across one input pitch on the exact tooth outlines",
                   f"in {where}"),
            help="`gearlang analyze` shows the pair's backlash and interference checks; change "
                 "the profile shifts, the centre distance or the tooth counts"))
    out.extend(bevel_diagnostics(layout))
    # a bar carried round cannot be judged; one too short, or posed off its pinions
    out.extend(moving_rack_diagnostics(layout) or reach_diagnostics(layout) or pose_diagnostics(layout, at))
    out.extend(clearance_diagnostics(layout))
    out.extend(budget_diagnostics(layout))
    return out


def noncircular_profile_diagnostics(layout: Layout) -> list[Diagnostic]:
    """`cad-bad-profile` for a noncircular outline that crosses itself (an undercut or a
    folded flank) or whose teeth come to a point, found on the exact outline."""
    out: list[Diagnostic] = []
    for name, gear in getattr(layout, "noncircular", {}).items():
        model_gear = layout.train.gears[name]
        try:
            polygon = dense_outline(gear)
            where = crossing(polygon, 3 * len(polygon) // gear.pair.teeth_of(gear.role))
            why = None if where is None else (f"its outline crosses itself near ({polygon[where][0]:.4g}, "
                                              f"{polygon[where][1]:.4g}) mm (undercut or a folded flank)")
        except (ValueError, ArithmeticError, RuntimeError) as exc:
            why = str(exc)
        if why is not None:
            out.append(error("cad-bad-profile", f"the teeth of `{name}` cannot be built: {why}",
                             model_gear.span, label="this noncircular gear",
                             help="a larger module's teeth need flatter pitch curves: use a smaller "
                                  "module or reduce the amplitude of g(v)"))
    return out


def face_estimate(layout: Layout) -> int:
    """B-rep faces the build will make: per gear instance z (flank, fillet, root and tip
    pieces of a space) plus caps, doubled for a herringbone; a few per carrier and shaft."""
    total = 0
    for placement in layout.bodies.values():
        total += 6
        for gear in placement.gears:
            spec = layout.specs.get(gear)
            if spec is None:
                continue
            faces = spec.teeth * 6 + 4
            total += 2 * faces if spec.herringbone else faces
    return total


def budget_diagnostics(layout: Layout) -> list[Diagnostic]:
    limit = current().cad_faces
    faces = face_estimate(layout)
    if faces <= limit:
        return []
    return [error("cad-too-large", f"`{layout.train.name}` would need about {faces:,} faces, "
                  f"more than the limit of {limit:,}", layout.train.span,
                  label="this train", help=f"raise the limit with `--limit cad_faces={faces}` "
                                           f"(builds and files grow with it)")]


class CadTooSlow(Exception):
    """The build went past `cad_seconds`; raised between bodies and between mesh checks."""


def deadline(progress: Callable[[str], None]) -> Callable[[str], None]:
    """A progress callback that also stops the build once `cad_seconds` have passed."""
    limit = current().cad_seconds
    started = time.monotonic()

    def step(message: str) -> None:
        progress(message)
        if time.monotonic() - started > limit:
            raise CadTooSlow(message)
    return step


def too_slow(layout: Layout, where: str) -> Diagnostic:
    limit = current().cad_seconds
    return error("cad-too-slow", f"the CAD build of `{layout.train.name}` took longer than "
                 f"{limit:g} s and was stopped (at {where})", layout.train.span,
                 label="this train", help="raise the limit with `--limit cad_seconds=...`, "
                                          "or build fewer or coarser parts")


def analysis_errors(model: Model, train: Train) -> list[Diagnostic]:
    """The errors `gearlang check` finds in the train's analysis (a pointed tooth, a pair
    that jams, planets that collide): what would not build or mesh is refused before any
    geometry. A failed `require` is a design goal missed, not a part that cannot be made:
    it does not stop the build."""
    from gearlang.analysis.api import analyze_model
    found = analyze_model(model, [train], report=False).diagnostics
    return [d for d in found if d.severity.value == "error" and not d.code.startswith("requirement-")]
