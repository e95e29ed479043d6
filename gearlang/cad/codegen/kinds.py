"""The build123d functions of the readable script for bevel gears, differential cases and
strain wave drives, as text (`gearlang.cad.codegen.script` puts them in when a train has
that kind; the noncircular ones are `gearlang.cad.codegen.noncircular`'s, the worm
drives' `gearlang.cad.codegen.worm`'s).

Bevel gears: Tredgold's approximation (seed §1.13), the virtual spur gear's tooth space
carried onto the heel plane, a ruled loft to its copy scaled about the apex (every flank
of a straight bevel gear is a cone through the apex). Strain wave: the plug's ellipse and
the map of Eq. 1.33's drive (seed 1.17.4) carrying every point of the round flexspline
onto it, written as its formula; the ellipse parameter under each material angle is a
sine series gearlang solved.
"""

from __future__ import annotations

from gearlang.cad.codegen.noncircular import NONCIRCULAR_FUNCTIONS
from gearlang.cad.codegen.worm import WORM_FUNCTIONS

BEVEL = '''

# ------------------------------------------------------------------------ bevel gears
def heel_point(gear: dict, point: tuple[float, float]) -> tuple[float, float]:
    """Tredgold (seed §1.13): a point (rho, theta) of the virtual spur gear (z / cos delta
    teeth) developed on the back cone sits at radius rho cos delta, height rho sin delta -
    r tan delta, turned theta / cos delta; projected from the pitch apex (z = r / tan delta)
    onto the heel plane z = 0."""
    delta, r = math.radians(gear["cone"]), gear["pitch_radius"]
    rho, theta = math.hypot(*point), math.atan2(point[1], point[0]) / math.cos(delta)
    apex = r / math.tan(delta)
    radius = rho * math.cos(delta) * apex / (apex - (rho * math.sin(delta) - r * math.tan(delta)))
    return radius * math.cos(theta), radius * math.sin(theta)


def bevel_gear(gear: dict) -> Solid:
    """A straight bevel gear, heel in z = 0, apex above it: the heel outline (the virtual
    gear's tooth space carried to the heel plane) and its copy scaled about the apex by
    (A - F) / A (cone distance A = r / sin delta, face width F), joined by a ruled loft."""
    heel = outline(gear, [[heel_point(gear, p) for p in piece] for piece in half_space(gear)])
    delta, r = math.radians(gear["cone"]), gear["pitch_radius"]
    apex, cone = r / math.tan(delta), r / math.sin(delta)
    k = (cone - gear["face_width"]) / cone
    return Solid.make_loft([heel, heel.scale(k, about=(0, 0, apex))], ruled=True)


def about_apex(solid: Solid, x: float, y: float, apex: float, tilt: float, azimuth: float) -> Solid:
    """`solid` turned by -tilt about the y axis through the apex (x, y, apex), then by
    azimuth about the axle through (x, y) (degrees): a bevel mate on its cone axis."""
    solid = Pos(x, y, apex) * Rot(0, -tilt, 0) * Pos(-x, -y, -apex) * solid
    return Pos(x, y, 0) * Rot(0, 0, azimuth) * Pos(-x, -y, 0) * solid
'''

CASE = '''

# ------------------------------------------------------------------------ differential case
def differential_case(case: dict) -> Solid:
    """A differential case on the axle (z): a hub at the apex, one cross pin per pinion
    from the axle to its toe face and one from its heel face out to a ring round the
    pinions (each pin short of the solid pinion by the clearance), on the pinion axes."""
    apex, tilt, pin, gap = case["apex"], math.radians(case["tilt"]), case["pin"], case["clearance"]
    radius, half_hub = case["hub"]
    solid = cylinder(radius, apex - half_hub, 2 * half_hub)
    ring = math.hypot((case["heel"] + case["ring_gap"]) * math.sin(tilt), case["tip"] + case["ring_gap"])
    outer = ring / math.sin(tilt) + case["ring_width"] / 2   # the pins end inside the ring
    for azimuth in case["azimuths"]:   # pins laid on the axle below the apex, turned onto the pinion axis
        inner = cylinder(pin, apex - case["toe"] + gap, case["toe"] - gap)
        outside = cylinder(pin, apex - outer, outer - case["heel"] - gap)
        for piece in (inner, outside):
            solid = solid.fuse(about_apex(piece, 0, 0, apex, case["tilt"], azimuth))
    centre, half = apex - outer * math.cos(tilt), 1.5 * pin
    tube = cylinder(ring + case["ring_width"], centre - half, 2 * half) - cylinder(ring, centre - half, 2 * half)
    return solid.fuse(tube)
'''

WAVE = '''

# ------------------------------------------------------------------------ strain wave drive
def wave_parameter(wave: dict, theta: float) -> float:
    """The plug ellipse's parameter t under material angle theta (rad): the flexspline's
    neutral line keeps its length, s_N(t) = r_n theta (seed 1.17.4); t - theta as the sine
    series gearlang solved (period pi)."""
    return theta + sum(c * math.sin(2 * k * theta) for k, c in enumerate(wave["series"], start=1))


def deformed(wave: dict, point: tuple[float, float]) -> tuple[float, float]:
    """Where the plug puts a point (rho, theta) of the round flexspline: on the ellipse
    E(t) = (a cos t, b sin t), t = wave_parameter(theta), out along its normal by
    rho - r_bore (plane sections stay plane and normal to the neutral line)."""
    a, b = wave["axes"]
    t = wave_parameter(wave, math.atan2(point[1], point[0]))
    nx, ny = b * math.cos(t), a * math.sin(t)
    h = (math.hypot(*point) - wave["bore"]) / math.hypot(nx, ny)
    return a * math.cos(t) + h * nx, b * math.sin(t) + h * ny


def flexspline(gear: dict, relative: float) -> Solid:
    """The flexspline deformed on its plug, in the wave generator's frame (major axis on
    +x), its tooth 0 at `relative` deg from the major axis: every edge of the round outline
    mapped point by point at WAVE_POINTS Chebyshev nodes and splined, the bore on the
    plug's ellipse, extruded over the face width."""
    wave, n, edges = gear["wave"], WAVE_POINTS, []
    for edge in outline_edges(gear):
        edge = edge.rotate(Axis.Z, relative)
        points = [edge @ ((1 - math.cos(math.pi * i / (n - 1))) / 2) for i in range(n)]
        edges.append(Edge.make_spline([deformed(wave, (p.X, p.Y)) for p in points]))
    plug = Wire([Edge.make_ellipse(*wave["axes"])])
    return Solid.extrude(Face(Wire(edges), [plug]), (0, 0, gear["face_width"]))


WAVE_POINTS = 16   # points a deformed edge is splined through


def wave_generator(gear: dict) -> Solid:
    """The wave generator's plug under flexspline `gear`: its ellipse less a round shaft
    bore, over the flexspline's face width (wave generator frame)."""
    wave = gear["wave"]
    face = Face(Wire([Edge.make_ellipse(*wave["axes"])]), [Wire([Edge.make_circle(wave["shaft"])])])
    return Solid.extrude(face, (0, 0, gear["face_width"]))
'''

KIND_FUNCTIONS = {"bevel": BEVEL, "case": CASE, "wave": WAVE, "noncircular": NONCIRCULAR_FUNCTIONS,
                  "worm": WORM_FUNCTIONS}

__all__ = ["KIND_FUNCTIONS"]
