"""GearSpec: one gear's tooth data as plain numbers, the input of every CAD builder.

The CAD room works in millimetres and radians (the unit of build123d and of STEP files);
the mapping from the model (SI metres) happens once, in `gearlang.cad.layout.mapping`.
This module imports nothing from gearlang.
"""

from __future__ import annotations

import math
from dataclasses import replace

from gearlang.records import dataclass


MM = 1000.0   # millimetres per metre: the model is in SI metres, every GearSpec in mm


@dataclass(frozen=True)
class GearSpec:
    """A cylindrical gear cut by a basic rack (external) or a pinion-type cutter (internal).

    `module` is the normal module (mm); `pressure_angle` and `helix` are normal-section
    angles in radians (helix > 0 right hand, < 0 left hand). `thickness_allowance` is the
    arc (mm) taken off the tooth thickness on the reference circle: backlash as a tooth
    thickness allowance (an internal gear's space is widened by it instead).
    """

    module: float
    teeth: int
    pressure_angle: float = math.radians(20.0)
    profile_shift: float = 0.0
    addendum: float = 1.0        # h_a* (units of the normal module)
    dedendum: float = 1.25       # h_f*
    root_fillet: float = 0.38    # rho_f* of the basic rack's tip
    helix: float = 0.0           # beta at the reference circle, signed by hand
    face_width: float = 10.0     # mm
    thickness_allowance: float = 0.0
    internal: bool = False
    herringbone: bool = False
    cutter_teeth: int | None = None   # internal gears: teeth of the pinion-type cutter
    rim: float = 3.0             # internal gears: rim thickness beyond the root, in modules
    bore: float = 0.0            # external gears: bore diameter (mm), 0 for none
    tip_radius_min: float = 0.0  # internal gears: raise the tip circle at least to this (mm)
    tip_shortening: float = 0.0  # external gears: k of the pair (modules), ISO 21771 / KHK

    # ----------------------------------------------------------- transverse data
    @property
    def transverse_module(self) -> float:
        """m_t = m_n / cos(beta)."""
        return self.module / math.cos(self.helix)

    @property
    def transverse_pressure_angle(self) -> float:
        """tan(alpha_t) = tan(alpha_n) / cos(beta)."""
        return math.atan(math.tan(self.pressure_angle) / math.cos(self.helix))

    @property
    def pitch_radius(self) -> float:
        """Reference radius r = z m_t / 2."""
        return self.teeth * self.transverse_module / 2.0

    @property
    def base_radius(self) -> float:
        return self.pitch_radius * math.cos(self.transverse_pressure_angle)

    @property
    def tip_radius(self) -> float:
        """External: r + (h_a* + x - k) m, k the tip shortening that keeps the basic rack's
        clearance when shifted gears run closer than a + (x1 + x2) m; internal:
        r - (h_a* - x) m, kept above the base circle."""
        m = self.module
        if self.internal:
            return max(self.pitch_radius - (self.addendum - self.profile_shift) * m,
                       self.base_radius * 1.0005, self.tip_radius_min)
        return self.pitch_radius + (self.addendum + self.profile_shift - self.tip_shortening) * m

    @property
    def root_radius(self) -> float:
        m = self.module
        if self.internal:
            return self.pitch_radius + (self.dedendum + self.profile_shift) * m
        return self.pitch_radius + (self.profile_shift - self.dedendum) * m

    @property
    def twist(self) -> float:
        """Rotation of the transverse section over the face width, Eq. 1.9:
        dv = face_width * tan(beta) / r_p (positive = counter-clockwise going up +z)."""
        return self.face_width * math.tan(self.helix) / self.pitch_radius

    def with_(self, **changes: object) -> "GearSpec":
        return replace(self, **changes)  # type: ignore[arg-type]


def involute(angle: float) -> float:
    """inv(a) = tan(a) - a."""
    return math.tan(angle) - angle


def inverse_involute(value: float) -> float:
    """The angle a in (0, pi/2) with tan a - a = value > 0, by bisection (always converges)."""
    lo, hi = 0.0, math.pi / 2
    for _ in range(80):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if math.tan(mid) - mid < value else (lo, mid)
    return (lo + hi) / 2
