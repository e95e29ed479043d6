"""The readable script's noncircular gears: the parameter entries and the functions.

A noncircular gear's GEARS entry holds its pitch curve (g(v) as the cosine and sine
coefficients of its trigonometric interpolant, seed Eq. 1.1 and 1.34, which pose the
body) and its outline: the exact points gearlang computes where the basic rack rolling on
the pitch curve cuts it (gearlang.cad.profiles.noncircular: flank, fillet, root, fillet,
flank, tip land per tooth), piece by piece, counter-clockwise; the script splines through
them and extrudes.
"""

from __future__ import annotations

import numpy as np

from gearlang.cad.layout.noncircular import driver
from gearlang.cad.layout.placement import Layout, Placement
from gearlang.cad.profiles.noncircular import fourier_series, outline_pieces

NONCIRCULAR_FUNCTIONS = '''

# ------------------------------------------------------------------------ noncircular gears
def chebyshev(n: int) -> list[float]:
    """n Chebyshev-Lobatto nodes of [0, 1], the ends included."""
    return [(1 - math.cos(math.pi * i / (n - 1))) / 2 for i in range(n)]


def noncircular_gear(gear: dict) -> Solid:
    """A noncircular gear: its outline (the points the basic rack rolling on the pitch
    curve cuts, gearlang's, counter-clockwise) splined piece by piece, each piece from
    where the one before ends and through its points at Chebyshev nodes of its own
    parameter (the rack's height on a flank, its tip's normal angle on a fillet, the arc
    length on root and tip), extruded over the face width."""
    pieces, edges = gear["outline"], []
    for i, piece in enumerate(pieces):
        points = [pieces[i - 1][-1]] + piece
        edges.append(Edge.make_spline(points, parameters=chebyshev(len(points))))
    return Solid.extrude(Face(Wire(edges)), (0, 0, gear["face_width"]))


def output_angle(curve: dict, v: float) -> float:
    """v_o(v), the integral of g from 0 to v (Eq. 1.1), for g(v) = a_0 + sum a_k cos kv +
    b_k sin kv (v in rad)."""
    a0, *terms = curve["g"]
    return a0 * v + sum((a * math.sin(k * v) - b * (math.cos(k * v) - 1)) / k
                        for k, (a, b) in enumerate(terms, start=1))


def noncircular_turn(gear: dict, angle: float) -> float:
    """The turn (deg) of noncircular gear `gear` at input angle `angle` (deg): gear a of the
    pair turns by v, gear b by -v_o(v); when b is the input, v solves v_o(v) = -angle
    (Newton: v_o grows, its slope g > 0)."""
    curve = gear["pitch_curve"]
    v = math.radians(angle)
    if curve["driver"] == "b":
        w, v = -v, -v / curve["turns"]
        for _ in range(60):
            g = curve["g"][0] + sum(a * math.cos(k * v) + b * math.sin(k * v)
                                    for k, (a, b) in enumerate(curve["g"][1:], start=1))
            step = (output_angle(curve, v) - w) / g
            v -= step
            if abs(step) < 1e-15 * max(1.0, abs(v)):
                break
    return math.degrees(v if curve["role"] == "a" else -output_angle(curve, v))
'''


def _number(value: float) -> str:
    """As gearlang.cad.codegen.readable writes numbers: 12 significant digits."""
    return repr(float(f"{float(value):.12g}"))


def noncircular_comment(layout: Layout) -> list[str]:
    """The GEARS comment on noncircular entries (none without noncircular gears)."""
    if not layout.noncircular:
        return []
    return ["# A noncircular gear: pitch_curve, its pair's g(v) = g[0] + sum g[k] . (cos kv, sin kv)",
            "# (Eq. 1.1), role 'a' (turns by the input angle v) or 'b' (by -v_o(v)), driver: which",
            "# of the two is the train's input, turns: output turns per input turn; outline: the",
            "# exact points (mm) where the basic rack rolling on the pitch curve cuts the gear, one",
            "# list per piece (flank, fillet, root, fillet, flank, tip land per tooth),",
            "# counter-clockwise, each piece starting where the one before ends."]


def noncircular_entry(layout: Layout, name: str) -> list[str]:
    """The GEARS entry of noncircular gear `name`."""
    gear = layout.noncircular[name]
    pair = gear.pair
    _, c, _ = fourier_series(pair.g)
    terms = ", ".join(f"({_number(z.real)}, {_number(-z.imag)})" for z in c[1:])
    lines = [f"    {name!r}: dict(",
             f"        face_width={_number(pair.face_width)}, module={_number(pair.module)}, "
             f"teeth={pair.teeth_of(gear.role)},",
             f"        pitch_curve=dict(role={gear.role!r}, driver={driver(layout, name)!r}, "
             f"turns={pair.turns}, centre_distance={_number(pair.center_distance)},",
             f"                         g=({_number(c[0].real)}, {terms})),",
             "        outline=["]
    pieces = [piece.points for piece in outline_pieces(gear)]
    if gear.role == "a":   # a's pieces run clockwise in s: turned round
        pieces = [points[::-1] for points in reversed(pieces)]
    for points in pieces:
        pairs = [f"({_number(x)}, {_number(y)})" for x, y in np.asarray(points)[1:]]
        rows = [", ".join(pairs[i:i + 3]) for i in range(0, len(pairs), 3)]
        lines.append("            [" + (",\n             ".join(rows)) + "],")
    return lines + ["        ]),"]


def turns_with(layout: Layout, p: Placement) -> list[str]:
    """The noncircular gear whose pitch curve sets body `p`'s turn (none, or one)."""
    return [g for g in p.gears if g in layout.noncircular][:1]


__all__ = ["NONCIRCULAR_FUNCTIONS", "noncircular_comment", "noncircular_entry", "turns_with"]
