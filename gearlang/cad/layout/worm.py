"""Worm pairs in the layout: the ZI worm and its throated wheel as GearSpecs, the worm's
frame on crossed axes, and the tooth phase that puts a thread in a wheel space.

ZI worm (DIN 3975 form I, the involute helicoid): an involute helical gear of z1 teeth
(its starts) with helix beta1 = 90 deg - gamma (tan gamma = z1 / q) and normal module
m_n = m_x cos(gamma), so that its reference radius is r1 = z1 m_n / (2 sin gamma) = q m_x
/ 2. Each flank is the involute helicoid on the base cylinder r_b1 = r1 cos(alpha_t1),
tan(alpha_t1) = tan(alpha_n) / cos(beta1): in the worm's frame, roll u >= 0 and height h,
  P(u, h) = r_b1 (cos(t) + u sin(t), sin(t) - u cos(t), 0) + (0, 0, h),
  t = theta0 + h tan(beta1) / r1 - u,
(the transverse involute turned with the lead p_z = 2 pi r1 / tan(beta1) = z1 pi m_x).
The wheel is an involute helical gear of z2 teeth with helix gamma (the worm's hand) and
the same normal module, so r2 = z2 m_x / 2 and a = r1 + r2 = m_x (q + z2) / 2. Its spec's
tips are on the throat circle r_a2 (the mid-plane tip); the blank is throated
(gearlang.cad.solids.worm): its rim is the cylinder of the outside radius r_e2 = r_a2 +
3 m_x / (z1 + 2) (d_e2 = d_a2 + 6 m_x / (z1 + 2), the usual wheel blank: + 2 m_x for one
start, + 1.5 m_x for two) cut by the throat torus round the worm's axis, of tube radius
r_t = a - r_a2 = r1 - h_a* m_x (the worm's root radius plus the clearance); its helical
teeth are raised to r_e2 and cut by that torus. Addenda and dedenda are in m_x as
the analysis has them (h_a = h_a* m_x): the GearSpecs carry them divided by cos(gamma).

Frame: the worm's solid is built on its local +z (0..L); it is placed with its middle on
the common perpendicular, local x along n (the unit vector from the worm's axis to the
wheel's, horizontal) and local z along d = z x n, so that d x z = n: the axis directions
of the analysis (docs/language.md, worm drives), in which a right-hand worm turning
+w drives the wheel at +w z1 / z2. The worm's axis is at the height of the wheel's mid
face. No OCP import here.
"""

from __future__ import annotations

import math

from gearlang.cad.spec import GearSpec
from gearlang.model import GearKind, MeshKind, Train
from gearlang.records import dataclass


@dataclass(frozen=True)
class WormPair:
    """One worm mesh as the CAD room builds it (mm, rad)."""

    worm: str
    wheel: str
    lead_angle: float          # gamma
    center_distance: float     # a = r1 + r2
    throat_radius: float       # r_t = a - r_a2: the throat torus' tube radius about the worm's axis
    outer_radius: float        # r_e2 = r_a2 + 3 m_x / (z1 + 2): the blank's outside radius


def worm_meshes(train: Train) -> list[tuple[str, str]]:
    """(worm, wheel) of every worm mesh, whichever order it was written in."""
    out = []
    for mesh in train.meshes:
        if mesh.kind is MeshKind.WORM:
            a, b = mesh.a, mesh.b
            out.append((a, b) if train.gears[a].kind is GearKind.WORM else (b, a))
    return out


def worm_spec(spec: GearSpec, diameter_factor: float) -> GearSpec:
    """The ZI worm: z1 teeth of helix 90 deg - gamma, m_n = m_x cos(gamma), with `spec`'s
    module taken as the axial module m_x and its addenda in m_x (module docstring)."""
    gamma = math.atan(spec.teeth / diameter_factor)
    c = math.cos(gamma)
    sign = -1.0 if spec.helix < 0 else 1.0
    return spec.with_(module=spec.module * c, helix=sign * (math.pi / 2 - gamma),
                      addendum=spec.addendum / c, dedendum=spec.dedendum / c,
                      root_fillet=spec.root_fillet / c, thickness_allowance=spec.thickness_allowance)


def wheel_spec(spec: GearSpec, worm: GearSpec, gamma: float, outer_radius: float) -> GearSpec:
    """The wheel: helix gamma of the worm's hand, m_n = m_x cos(gamma), tips at
    `outer_radius` (r_a2)."""
    c = math.cos(gamma)
    m_n = spec.module * c
    sign = -1.0 if worm.helix < 0 else 1.0
    pitch = spec.teeth * spec.module / 2
    return spec.with_(module=m_n, helix=sign * gamma, addendum=(outer_radius - pitch) / m_n,
                      dedendum=spec.dedendum / c, root_fillet=spec.root_fillet / c, profile_shift=0.0)


def worm_layout(train: Train, specs: dict[str, GearSpec]) -> dict[str, WormPair]:
    """Respecify every worm and worm wheel of `train` (in place) and return the pairs,
    by worm name. Only unshifted wheels reach here (gearlang.cad.layout.mapping)."""
    out: dict[str, WormPair] = {}
    for worm, wheel in worm_meshes(train):
        factor = train.gears[worm].diameter_factor
        assert factor is not None  # a worm without one is an error (missing-worm-size): no CAD
        q = float(train.bind(factor))
        given_w, given_g = specs[worm], specs[wheel]
        module_x = given_w.module
        gamma = math.atan(given_w.teeth / q)
        r1, r2 = q * module_x / 2, given_g.teeth * module_x / 2
        if train.gears[worm].face_width is None:   # b1 >= (11 + 0.06 z2) m_x (z1 <= 2)
            given_w = given_w.with_(face_width=(11 + 0.06 * given_g.teeth) * module_x)
        if train.gears[wheel].face_width is None:  # b2 = 0.75 d_a1 (z1 <= 3, Niemann)
            given_g = given_g.with_(face_width=0.75 * 2 * (r1 + given_w.addendum * module_x))
        w = worm_spec(given_w, q)
        tip2 = r2 + given_g.addendum * module_x
        g = wheel_spec(given_g.with_(module=module_x), w, gamma, tip2)
        specs[worm], specs[wheel] = w, g
        outside = tip2 + 3 * module_x / (given_w.teeth + 2)
        out[worm] = WormPair(worm, wheel, gamma, r1 + r2, r1 + r2 - tip2, outside)
    return out


def worm_frame(wx: float, wy: float, gx: float, gy: float) -> tuple[tuple[float, float, float],
                                                                    tuple[float, float, float]]:
    """(n, d): n from the worm's axis (wx, wy) to the wheel's (gx, gy), d = z x n."""
    length = math.hypot(gx - wx, gy - wy)
    n = ((gx - wx) / length, (gy - wy) / length, 0.0)
    return n, (-n[1], n[0], 0.0)


def wheel_phase(worm: GearSpec, wheel: GearSpec, phi_worm: float, toward_worm: float,
                rise: float) -> float:
    """The wheel's phase that centres a wheel space on the worm's thread at the pitch point.

    The thread crosses the worm's local +x (towards the wheel) at the height h* where
    phi_worm + h* tan(beta1) / r1 = 0 (mod 2 pi / z1); dh = h* - L/2 is that crossing's
    offset from the common perpendicular. In the pitch plane the thread's centre line
    crosses the wheel's generator through the pitch point dh tan(beta1) above the worm's
    axis; the wheel's space must be centred there: phi2 + (rise + dh tan(beta1)) tan(beta2)
    / r2 + pi / z2 = direction of the worm, with tan(beta1) tan(beta2) = 1. `rise` is the
    worm axis' height above the wheel's bottom face."""
    r1, r2 = worm.pitch_radius, wheel.pitch_radius
    k1 = math.tan(worm.helix) / r1            # the worm's turn per unit height
    pitch1 = 2 * math.pi / worm.teeth
    offset = (-phi_worm - k1 * worm.face_width / 2) % pitch1
    dh = offset / k1                           # h* - L/2, one of the crossings
    return toward_worm - math.pi / wheel.teeth - rise * math.tan(wheel.helix) / r2 - dh / r2


def worm_phase(worm: GearSpec, wheel: GearSpec, phi_wheel: float, toward_worm: float,
               rise: float) -> float:
    """The worm's phase for a wheel already phased (the inverse of `wheel_phase`)."""
    r2 = wheel.pitch_radius
    dh = r2 * (toward_worm - math.pi / wheel.teeth - rise * math.tan(wheel.helix) / r2 - phi_wheel)
    k1 = math.tan(worm.helix) / worm.pitch_radius
    return (-k1 * (worm.face_width / 2 + dh)) % (2 * math.pi / worm.teeth)


def worm_axis(layout, worm_instance: str, wheel_instance: str) -> tuple[tuple[float, float, float],
                                                                       tuple[float, float, float],
                                                                       tuple[float, float, float], float]:
    """(origin, n, d, rise) of a worm in mesh with a wheel instance: the worm's middle on
    the common perpendicular at the height of the wheel's mid face, `rise` that height
    above the wheel's bottom face."""
    pw, pg = layout.bodies[worm_instance], layout.bodies[wheel_instance]
    worm = next(g for g in pw.gears if g in layout.worms)
    wheel = layout.worms[worm].wheel
    rise = layout.specs[wheel].face_width / 2
    n, d = worm_frame(pw.x, pw.y, pg.x, pg.y)
    return (pw.x, pw.y, pg.z[wheel] + rise), n, d, rise


def worm_mate_phase(layout, pa, a: str, phi_a: float, pb, b: str) -> float:
    """The phase of gear `b` of instance `pb` in mesh with gear `a` of `pa` (one of them
    the worm) for a thread centred in a wheel space at the pitch point."""
    worm_first = a in layout.worms
    pw, pg = (pa, pb) if worm_first else (pb, pa)
    worm, wheel = (a, b) if worm_first else (b, a)
    _, n, _, rise = worm_axis(layout, pw.name, pg.name)
    toward = math.atan2(-n[1], -n[0])
    if worm_first:
        return wheel_phase(layout.specs[worm], layout.specs[wheel], phi_a, toward, rise)
    return worm_phase(layout.specs[worm], layout.specs[wheel], phi_a, toward, rise)
