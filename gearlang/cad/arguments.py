"""What the CAD command lines accept beyond paths: `--at` input angles (`15deg`, `0.3rad`).

`gearlang cad`, `gearlang codegen` and the script codegen writes parse them alike
(codegen pastes `parse_angle`); no gearlang import here.
"""

from __future__ import annotations

import math
import re


def parse_angle(text: str) -> float | None:
    """`15deg`, `15`, `0.3rad`, `-2.5 deg` -> radians; None when not an angle, or not a
    finite one within a million turns (1e400deg is inf: no pose, and no script's ANGLE)."""
    match = re.fullmatch(r"\s*([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)\s*(deg|rad|°)?\s*", text)
    if not match:
        return None
    value = float(match.group(1))
    radians = value if match.group(2) == "rad" else math.radians(value)
    return radians if math.isfinite(radians) and abs(radians) <= 2e6 * math.pi else None
