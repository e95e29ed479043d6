"""Inline .gear trains shared by the CAD tests (no example has them)."""

HELICAL_RACK = """
train helical_rack {
    module 2mm
    face_width 12mm
    helix 15deg
    ground frame
    gear pinion (teeth = 17, hand = right)
    rack bar (teeth = 10)
    revolute pinion -> frame
    prismatic bar -> frame
    mesh pinion -- bar
    analyze { input pinion output bar }
}
"""
