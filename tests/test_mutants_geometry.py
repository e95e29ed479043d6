"""Tests that kill surviving mutants of analysis/geometry (docs/reliability.md, mutation
testing), each against a value worked by hand from the textbook's equations."""

from __future__ import annotations

import sympy

from gearlang.analysis.geometry.pairs import analyze_pairs
from gearlang.frontend import compile_text


def test_a_face_width_given_by_a_param_gives_the_axial_contact_ratio() -> None:
    """`face_width = b` with `param b = 20mm` on the helical pair of tests/test_pairs.py:
    the param is bound before the geometry, so Eq. 1.11's axial contact ratio is the exact
    m_a = F sin(psi) / (pi m_n) = 0.020 sin 20deg / (pi 0.002) = 10 sin(pi/9) / pi, not a
    symbol in b."""
    text = """
import std.tooth_systems.iso53
param b = 20mm "face width"
train helical_pair {
    tooth_system iso53
    module 2mm
    pressure_angle 20deg
    helix 20deg
    ground frame
    gear pinion (teeth = 20, hand = right, face_width = b)
    gear wheel  (teeth = 40, hand = left, face_width = b)
    revolute pinion -> frame
    revolute wheel  -> frame
    mesh pinion -- wheel
}
"""
    compilation = compile_text(text, "helical.gear")
    assert compilation.model is not None, [d.message for d in compilation.diagnostics]
    (pair,), _ = analyze_pairs(compilation.model.trains[0], None)
    expected = 10 * sympy.sin(sympy.pi / 9) / sympy.pi
    assert sympy.simplify(pair.exact("contact_ratio_axial") - expected) == 0
    assert pair.exact("face_width") == sympy.Rational(20, 1000)
    # Eq. 1.8 at the pinion's tip: m_t = 2 mm / cos 20deg, r = 20 m_t / 2, r_a = r + 2 mm
    # (ISO 53 addendum m_n), tan psi_a = r_a tan psi_p / r; the row in degrees
    import math
    rows = {row[0]: row for row in pair.rows()}
    _, description, _, degrees, unit = rows["psi_a,pinion"]
    radius = 10 * 2 / math.cos(math.radians(20))
    expected = math.degrees(math.atan((radius + 2) * math.tan(math.radians(20)) / radius))
    assert (description, unit) == ("spiral angle at `pinion`'s tip radius", "deg")
    assert abs(degrees - expected) <= 1e-9 * expected


def test_the_flexspline_pair_says_the_rigid_limits_are_not_applied() -> None:
    """examples/seed/harmonic.gear: the flexspline's mesh runs deformed on the wave generator
    (seed §1.17.4), so the rigid internal-gear limits are skipped and the pair says why in
    a note, as text the report can print (every note of every pair a non-empty string)."""
    from pathlib import Path

    from gearlang.frontend import compile_file

    path = Path(__file__).resolve().parents[1] / "examples" / "seed" / "harmonic.gear"
    compilation = compile_file(path)
    assert compilation.model is not None
    pairs, _ = analyze_pairs(compilation.model.trains[0], None)
    notes = [note for pair in pairs for note in pair.notes]
    assert notes and all(isinstance(note, str) and note for note in notes)
    assert any(note.startswith("flexspline mesh (wave generator)") for note in notes)


FERGUSSON_STATED = """
import std.tooth_systems.iso53
train fergusson {
    tooth_system iso53
    module 1mm
    ground frame
    gear sun (teeth = 18)
    carrier arm
    gear planet (teeth = 27) x 3
    ring ring1 (teeth = 72)
    ring ring2 (teeth = 75)
    revolute sun, arm, ring1, ring2 -> frame
    revolute planet -> arm
    mesh sun -- planet (center_distance = 23.25mm)
    mesh planet -- ring1 (center_distance = 23.25mm)
    mesh planet -- ring2
}
"""


def test_a_stated_mesh_on_shared_axes_gives_its_shift_sum_in_the_json() -> None:
    """Fergusson's paradox (seed Fig. 1.40) with `planet--ring1` stating the arm's 23.25 mm
    too: the JSON's `shared_axes` of that mesh still gives the shift sum that reaches it
    (Eq. 1.29-1.32), worked here: internal, z2 - z1 = 72 - 27 = 45, a = 22.5 mm,
    cos a_w = a cos 20deg / 23.25 mm, x2 - x1 = 45 (inv a_w - inv 20deg) / (2 tan 20deg)."""
    import math

    compilation = compile_text(FERGUSSON_STATED, "fergusson.gear")
    assert compilation.model is not None
    pairs, _ = analyze_pairs(compilation.model.trains[0], None)
    blocks = {(j["a"], j["b"]): j for j in (pair.to_json() for pair in pairs)}   # the report's `pairs`
    shared = blocks[("planet", "ring1")]["shared_axes"]
    alpha = math.radians(20)
    working = math.acos(22.5 * math.cos(alpha) / 23.25)
    involute = lambda a: math.tan(a) - a  # noqa: E731
    expected = 45 * (involute(working) - involute(alpha)) / (2 * math.tan(alpha))
    assert abs(expected - 0.835) < 5e-4                     # the header of examples/seed/fergusson.gear
    assert shared["forced_by"] == "sun--planet" and shared["center_distance"] == 23.25
    assert abs(shared["required_shift_sum"] - expected) <= 1e-9 * abs(expected)


HERRINGBONE = """train t {
    module 2mm
    pressure_angle 20deg
    helix 20deg
    ground frame
    gear pinion (teeth = 20, hand = right, herringbone)
    gear wheel  (teeth = 40, hand = left)
    revolute pinion, wheel -> frame
    mesh pinion -- wheel
}
"""


def test_a_herringbone_against_a_single_helix_labels_both_gears_and_the_fix_works() -> None:
    """A herringbone's halves have opposite hands (seed §1.10.2), so a single-helix mate
    crosses one half: the error points at the mesh, labels the herringbone with why and the
    mate with what it is, and its help (the flag on the mate) gives a file without it."""
    from gearlang.analysis.api import analyze

    (found,) = [d for d in analyze(HERRINGBONE).diagnostics if d.code == "herringbone-single-helix"]
    assert (found.span.line, found.span.column) == (9, 5)
    assert [(l.span.line, l.message) for l in found.labels] == [
        (6, "herringbone: two halves of opposite hands"), (7, "single-helix")]
    assert found.help is not None and "add the flag `herringbone` to `wheel`" in found.help
    assert found.notes == ("a single helix matches one half of the herringbone; the other half's "
                           "teeth lean the other way and cross it",)
    fixed = analyze(HERRINGBONE.replace("hand = left)", "hand = left, herringbone)"))
    assert not fixed.has_errors, [d.code for d in fixed.diagnostics]


def test_the_worm_pair_row_of_the_axial_pressure_angle_says_its_formula() -> None:
    """The worm's row alpha_x reads `tan(a_x) = tan(a_n) / cos(gamma)` (DIN 3975) and its
    value is that: z1 = 2, q = 10 give tan(gamma) = 1/5, and a_n = 20 deg, so by hand
    a_x = atan(tan 20deg / cos(atan 1/5)) = 20.36 deg."""
    import math

    from gearlang.analysis.api import analyze

    result = analyze("""train reducer {
    module 4mm
    ground frame
    worm w (starts = 2, diameter_factor = 10, hand = right)
    gear wheel (teeth = 40)
    revolute w, wheel -> frame
    mesh w -- wheel (kind = worm, friction = 0.05)
}
""")
    (pair,) = result.train().pairs
    rows = {row[0]: row for row in pair.rows()}
    symbol, description, _, degrees, unit = rows["alpha_x"]
    assert description == "axial pressure angle tan(a_x) = tan(a_n) / cos(gamma)"
    expected = math.degrees(math.atan(math.tan(math.radians(20)) / math.cos(math.atan(1 / 5))))
    assert unit == "deg" and abs(degrees - expected) <= 1e-9 * expected
    assert abs(expected - 20.363) < 1e-3
    # the JSON in mm: m_x = 4 mm, lead p_z = z1 pi m_x = 8 pi mm (DIN 3975)
    worm = pair.to_json()["worm"]
    assert worm["axial_module"] == 4.0
    assert abs(worm["lead"] - 8 * math.pi) <= 1e-12 * 8 * math.pi


def test_every_pair_quantity_cites_an_equation_of_the_theory_or_a_standard() -> None:
    """The pair rows of an internal spur pair and of tests/test_pairs.py's helical pair
    print their source beside each value; one that cites the textbook chapter is exactly
    `Eq. 1.N` (with its a/b part) of an equation docs/theory.md summarises, and the
    operating pitch radii cite Eq. 1.5a and 1.5b (u_pi = E g/(g - 1), u_po = -E/(g - 1))."""
    import re
    from pathlib import Path

    theory = (Path(__file__).resolve().parents[1] / "docs" / "theory.md").read_text(encoding="utf-8")
    known = set(re.findall(r"1\.\d+[ab]?", theory))
    texts = ["""
import std.tooth_systems.iso53
train inner {
    tooth_system iso53
    module 2mm
    ground frame
    gear pinion (teeth = 20)
    ring annulus (teeth = 60)
    revolute pinion, annulus -> frame
    mesh pinion -- annulus
}
""", """
import std.tooth_systems.iso53
train helical_pair {
    tooth_system iso53
    module 2mm
    pressure_angle 20deg
    helix 20deg
    ground frame
    gear pinion (teeth = 20, hand = right, face_width = 20mm)
    gear wheel  (teeth = 40, hand = left, face_width = 20mm)
    revolute pinion, wheel -> frame
    mesh pinion -- wheel
}
"""]
    cited = set()
    for text in texts:
        compilation = compile_text(text, "t.gear")
        assert compilation.model is not None
        (pair,), _ = analyze_pairs(compilation.model.trains[0], None)
        for quantity in pair.quantities:
            source = quantity.equation
            if "Eq." not in source:
                continue   # a standard (DIN 3975, ISO 21771), a formula written out, or none
            found = re.fullmatch(r"Eq\. (1\.\d+[ab]?)", source)
            assert found is not None and found.group(1) in known, (quantity.key, source)
            cited.add(found.group(1))
    assert {"1.5a", "1.5b", "1.8"} <= cited


def test_an_internal_pair_too_close_in_teeth_points_at_both_tooth_counts() -> None:
    """An 18-tooth pinion in a 60-tooth ring (module 1 mm, ISO 53, 20 deg): by hand r_a2 =
    30 - 1 = 29 mm, r_b2 = 30 cos 20deg, so 1 - tan(a_a2)/tan(20deg) = 0.336 > z1/z2 = 0.3
    (KHK internal-gear limit): the ring's tips reach inside the pinion's base circle. The
    warning labels each `teeth = ...` value with its count and asks for
    ceil(60 * 0.336) = 21 pinion teeth."""
    import math

    text = """
import std.tooth_systems.iso53
train inner {
    tooth_system iso53
    module 1mm
    ground frame
    gear pinion (teeth = 18)
    ring annulus (teeth = 60)
    revolute pinion, annulus -> frame
    mesh pinion -- annulus
}
"""
    compilation = compile_text(text, "inner.gear")
    assert compilation.model is not None
    _, diagnostics = analyze_pairs(compilation.model.trains[0], None)
    (found,) = [d for d in diagnostics if d.code == "involute-interference"]
    limit = 1 - math.tan(math.acos(30 * math.cos(math.radians(20)) / 29)) / math.tan(math.radians(20))
    assert 18 / 60 < limit and math.ceil(60 * limit) == 21
    assert [(l.span.line, l.span.text, l.message) for l in found.labels] == [
        (7, "18", "18 teeth"), (8, "60", "60 teeth")]
    assert found.help is not None and found.help.startswith("give `pinion` at least 21 teeth")


def test_the_path_of_contact_parts_are_the_tip_to_pitch_point_lengths() -> None:
    """A standard 20/40 spur pair, module 2 mm, ISO 53 at 20 deg: on the line of action the
    pinion's tip is sqrt(r_a1^2 - r_b1^2) - r_1 sin 20deg from the pitch point, r_a1 = 22 mm,
    r_b1 = 20 cos 20deg mm (and the wheel's with 42 and 40 mm); their sum over the base
    pitch 2 pi cos 20deg mm is the transverse contact ratio (seed §1.11.1), about 1.64."""
    import math

    compilation = compile_text("""
import std.tooth_systems.iso53
train spur {
    tooth_system iso53
    module 2mm
    ground frame
    gear pinion (teeth = 20)
    gear wheel (teeth = 40)
    revolute pinion, wheel -> frame
    mesh pinion -- wheel
}
""", "spur.gear")
    assert compilation.model is not None
    (pair,), _ = analyze_pairs(compilation.model.trains[0], None)
    alpha = math.radians(20)
    part = lambda tip, r: (math.sqrt(tip ** 2 - (r * math.cos(alpha)) ** 2) - r * math.sin(alpha)) / 1000  # noqa: E731
    recess, approach = part(22, 20), part(42, 40)
    assert abs(pair.value("recess_length") - recess) <= 1e-12 * recess
    assert abs(pair.value("approach_length") - approach) <= 1e-12 * approach
    ratio = (recess + approach) / (2 * math.pi * math.cos(alpha) / 1000)
    assert abs(pair.value("contact_ratio_transverse") - ratio) <= 1e-12 * ratio and 1.6 < ratio < 1.7
