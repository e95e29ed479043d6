"""Harmonic drives in the layout: the flexspline on its wave generator (seed 1.17.4).

A `mesh flex -- spline (wave_generator = wg)` is laid out as the machine is: flexspline,
circular spline and wave generator on one axis (the rigid layout had put the spline at a
centre distance m (N_c - N_f)/2), the wave generator an elliptical plug deforming the
flexspline (`gearlang.cad.profiles.wave`). Sizes: a wall of WALL modules under the
flexspline's roots, its neutral line in the middle, and the classical amplitude
w0 = m (N_c - N_f)/2 on the major axis, so the flexspline's pitch curve reaches the
spline's pitch circle there.

Phasing: with the major axis at world angle psi, the flexspline's tooth fraction there
equals the spline's space fraction (a tooth in a space), u_f(psi) = u_c(psi). Willis
relative to the wave generator, N_f (w_f - w_wg) = N_c (w_c - w_wg) (Eq. 1.33), keeps it
at every pose. The numpy check of the deformed mesh: gearlang.cad.checks.harmonic.
No OCP import here.
"""

from __future__ import annotations

import math

from gearlang.cad.profiles.wave import Wave
from gearlang.model import MeshKind
from gearlang.records import dataclass

WALL = 2.5          # modules of smooth wall between the flexspline's root circle and its bore


@dataclass(frozen=True)
class StrainWave:
    """One harmonic mesh as built: gear names, the wave generator's body instance, the map."""

    flex: str
    spline: str
    generator: str
    wave: Wave


def wave_for(spec, other) -> Wave:
    """The wave of flexspline `spec` meshing `other`: w0 = m (N_c - N_f) / 2, a wall of
    WALL modules under the roots, the neutral line in its middle."""
    m = spec.module
    bore = spec.root_radius - WALL * m
    return Wave(bore, bore + WALL * m / 2, m * (other.teeth - spec.teeth) / 2)


def strain_waves(layout) -> None:
    """Lay out every wave-generator mesh as a harmonic drive (called at the end of
    `build_layout`): coaxial, no ring tip relief, spline phased against the flexspline."""
    for mesh in layout.train.meshes:
        if mesh.carrier is None or mesh.kind is not MeshKind.INTERNAL:
            continue
        flex, spline = (mesh.a, mesh.b) if not layout.specs[mesh.a].internal else (mesh.b, mesh.a)
        sf, sc = layout.specs[flex], layout.specs[spline]
        layout.specs[spline] = sc.with_(tip_radius_min=0.0)   # a rigid pair's relief: not here
        pf = next(p for p in layout.bodies.values() if flex in p.gears)
        pc = next(p for p in layout.bodies.values() if spline in p.gears)
        wg = next((p for p in layout.bodies.values() if p.body == mesh.carrier), None)
        if wg is None:
            continue
        pc.x, pc.y = pf.x, pf.y
        wg.x, wg.y = pf.x, pf.y
        for pair in layout.pairs:
            if {pair.a, pair.b} == {flex, spline}:
                pair.center_distance = 0.0
        u = ((0.0 - pf.phase[flex]) * sf.teeth / (2 * math.pi)) % 1.0
        pc.phase[spline] = 0.0 - u * 2 * math.pi / sc.teeth
        layout.waves[flex] = StrainWave(flex, spline, wg.name, wave_for(sf, sc))


def wave_pose(layout, strain: StrainWave, pose: dict) -> tuple[float, float]:
    """(psi, relative): the wave generator's turn, and the flexspline material's angle
    (its tooth 0) from the major axis, at `pose` (`Layout.pose`)."""
    psi = pose[strain.generator][2]
    pf = next(p for p in layout.bodies.values() if strain.flex in p.gears)
    return psi, pf.phase[strain.flex] + pose[pf.name][2] - psi


def wave_period(layout, strain: StrainWave) -> float | None:
    """Input angle over which the flexspline moves one pitch relative to the wave generator
    (the mesh then repeats, turned): 2 pi / (N_f |g_f - g_wg|)."""
    pf = next(p for p in layout.bodies.values() if strain.flex in p.gears)
    rate = abs(pf.ratio - layout.bodies[strain.generator].ratio)
    return 2 * math.pi / (layout.specs[strain.flex].teeth * rate) if rate > 1e-12 else None
