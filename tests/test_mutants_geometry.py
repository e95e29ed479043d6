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
