"""Bevel bodies in the layout: pitch cones, orientations about the common cone apex,
orbiting pinions, their spins (rolling at the pitch cones) and tooth phases.

All bevel gears of one cluster meet at one apex O on the axle (the axis of the first gear
placed). A body placed by a bevel mesh is first laid upright on the axle (heel below O by
its apex height H = r / tan(delta)), then turned by R_z(azimuth) R_y(-tilt) about O; the
cone axis a = -z_local (from O towards the heel) is then (sin t cos p, sin t sin p, -cos t).
A mate gets tilt t_a +/- Sigma (its cone axis Sigma from its mate's, in the same plane, on
the side away from the mate's other bevel mates): a differential's pinion is at Sigma,
its second side gear at Sigma + Sigma' = pi (on the axle, facing the first). Copies of a
body are spread at 2 pi k / n in azimuth; on a carrier they orbit with it.

Rolling (pitch points coincide, seed §1.13): relative to the carrier frame, a mate spins
w_b = -w_a z_a / z_b about its local axis (both local axes point to the apex). What the
CAD room refuses of a bevel layout: gearlang.cad.checks.bevel. No OCP import here.
"""

from __future__ import annotations

import math

from gearlang.cad.layout.placement import (Orientation, base_of, bevel_instances, carrier_bodies, copies,
                                           pitch_fraction)
from gearlang.cad.spec import GearSpec
from gearlang.model import MeshKind, Train

Vector = tuple[float, float, float]


def local_axes(o: Orientation | None) -> tuple[Vector, Vector, Vector]:
    """World directions of the local x, y, z of a body: R_z(azimuth) R_y(-tilt) e_i."""
    if o is None:
        return (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
    ct, st, cp, sp = math.cos(o.tilt), math.sin(o.tilt), math.cos(o.azimuth), math.sin(o.azimuth)
    return (ct * cp, ct * sp, st), (-sp, cp, 0.0), (-st * cp, -st * sp, ct)


def _dot(a: Vector, b: Vector) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def bevel_cones(train: Train, specs: dict[str, GearSpec]) -> dict[str, float]:
    """Pitch cone angles: tan(delta_1) = sin(Sigma) / (z_2/z_1 + cos(Sigma))."""
    out: dict[str, float] = {}
    for mesh in train.meshes:
        if mesh.kind is not MeshKind.BEVEL:
            continue
        sigma = float(train.bind(mesh.shaft_angle)) if mesh.shaft_angle is not None else math.pi / 2
        za, zb = specs[mesh.a].teeth, specs[mesh.b].teeth
        da = math.atan2(math.sin(sigma), zb / za + math.cos(sigma))
        out[mesh.a], out[mesh.b] = da, sigma - da
    return out


def heel_notes(specs: dict[str, GearSpec], cones: dict[str, float]) -> list[str]:
    """Where a bevel blank's largest radius differs from the report's r_a: the heel is the
    back-cone section projected from the apex onto a plane (gearlang.cad.solids.bevel), so
    its tip, r + h_a cos(delta) on the back cone at height h_a sin(delta), lands at that
    radius times H / (H - h_a sin(delta)), H = r / tan(delta) the apex height."""
    notes = []
    for name, delta in sorted(cones.items()):
        spec = specs[name]
        r, h = spec.pitch_radius, spec.tip_radius - spec.pitch_radius
        back = r + h * math.cos(delta)
        apex = r / math.tan(delta)
        flat = back * apex / (apex - h * math.sin(delta))
        if abs(flat - back) > 1e-3 * spec.module:
            notes.append(f"bevel `{name}`: its heel is cut flat, so the blank's largest radius is "
                         f"{flat:.4g} mm; the report's r_a = {back:.6g} mm is the tip on the back cone")
    return notes


def bevel_face_widths(train, specs: dict, cones: dict[str, float]) -> dict:
    """Bevel gears without a face width get a third of the cone distance A = r / sin(delta)
    (the usual limit F <= A/3) when the default 10 m is longer; F >= A has no toe."""
    out = {}
    for name, delta in cones.items():
        spec = specs[name]
        if train.gears[name].face_width is None:
            third = spec.pitch_radius / math.sin(delta) / 3
            if spec.face_width > third:
                out[name] = spec.with_(face_width=third)
    return out


def apex_height(layout, p, gear: str) -> float:
    """Height of the cone apex of `gear` on its body's axle."""
    if p.orient is not None:
        return p.orient.apex
    return p.z.get(gear, 0.0) + layout.specs[gear].pitch_radius / math.tan(layout.cones[gear])


def orientation_at(layout, p, angle: float) -> Orientation | None:
    """The orientation at input angle `angle`: a pinion on a carrier orbits with it."""
    o = p.orient
    if o is None or p.carrier is None:
        return o
    return Orientation(o.apex, o.tilt, o.azimuth + layout.bodies[p.carrier].ratio * angle)


def place_bevel(layout, pa, pb, pair, sigma: float) -> None:
    """Place every copy of pb's body by its bevel mesh with placed instance `pa`."""
    train = layout.train
    ga = pair.a if pair.a in pa.gears else pair.b
    gb = pair.b if ga == pair.a else pair.a
    oa = pa.orient or Orientation(apex_height(layout, pa, ga), 0.0, 0.0)
    taken = [layout.bodies[n].orient.tilt for (m, _, n, _) in layout.bevel_walk if m == pa.name]
    taken += [layout.bodies[m].orient.tilt if layout.bodies[m].orient else 0.0
              for (m, _, n, _) in layout.bevel_walk if n == pa.name]
    sense = -1.0 if any(t > oa.tilt + 1e-12 for t in taken) else 1.0
    base_a, _ = base_of(train, pa.body)
    base_b, _ = base_of(train, pb.body)
    carrier = None
    if base_b != base_a and base_b in carrier_bodies(train):
        carrier = copies(layout, base_b)[0]
        if not carrier.placed:
            carrier.x, carrier.y, carrier.placed = pa.x, pa.y, True
    mates = copies(layout, pb.body)
    for k, q in enumerate(mates):
        q.x, q.y, q.placed = pa.x, pa.y, True
        q.orient = Orientation(oa.apex, oa.tilt + sense * sigma, oa.azimuth + 2 * math.pi * k / len(mates))
        if carrier is not None:
            q.carrier, q.orbit_radius, q.orbit_angle = carrier.name, 0.0, 0.0
        layout.bevel_walk.append((pa.name, ga, q.name, gb))


def contact_angles(pa, pb) -> tuple[float, float]:
    """Local angles (before each body's spin) of the pitch line of a bevel mesh, seen from
    each gear: the mate's cone axis -z_mate, projected normal to the own axis."""
    out = []
    for p, q in ((pa, pb), (pb, pa)):
        x, y, z = local_axes(p.orient)
        qx, qy, qz = local_axes(q.orient)[2]
        a = (-qx, -qy, -qz)
        along = _dot(a, z)
        d = (a[0] - along * z[0], a[1] - along * z[1], a[2] - along * z[2])
        out.append(math.atan2(_dot(d, y), _dot(d, x)))
    return out[0], out[1]


def phase_errors(layout) -> list[tuple[str, float]]:
    """For every bevel mesh with a pinion on a carrier: the phase error (pitches) of a
    tooth of one in a space of the other, u_a + u_b = 1/2 (0 when the spacing holds)."""
    out = []
    for pair in layout.pairs:
        if pair.kind is not MeshKind.BEVEL:
            continue
        for ia, ib in bevel_instances(layout, pair):
            pa, pb = layout.bodies[ia], layout.bodies[ib]
            if pa.carrier is None and pb.carrier is None:
                continue
            ca, cb = contact_angles(pa, pb)
            ua = pitch_fraction(ca, pa.phase[pair.a], layout.specs[pair.a].teeth)
            ub = pitch_fraction(cb, pb.phase[pair.b], layout.specs[pair.b].teeth)
            out.append((f"{ia} -- {ib}", (ua + ub - 0.5 + 0.5) % 1.0 - 0.5))
    return out


def bevel_ratios(layout) -> None:
    """Spin of every body placed by a bevel mesh, along the placement walk: relative to
    the carrier frame w_b = -w_a z_a / z_b about the local axes; a pinion on a carrier
    keeps that relative spin (its axis turns with the carrier), a body on the axle adds
    the carrier's speed about its local axis, w_c (e_z . z_local)."""
    for ia, ga, ib, gb in layout.bevel_walk:
        pa, pb = layout.bodies[ia], layout.bodies[ib]
        carrier = pb.carrier or pa.carrier
        w_c = layout.bodies[carrier].ratio if carrier else 0.0
        rel_a = pa.ratio if pa.carrier else pa.ratio - w_c * local_axes(pa.orient)[2][2]
        rel_b = -rel_a * layout.specs[ga].teeth / layout.specs[gb].teeth
        pb.ratio = rel_b if pb.carrier else rel_b + w_c * local_axes(pb.orient)[2][2]
