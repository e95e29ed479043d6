"""`gearlang codegen`: a standalone build123d script that rebuilds what `gearlang cad` builds.

A train of spur gears (external and internal), external helical gears and spur racks on
bodies, carriers and shafts gets the readable script (`readable`: parameters, then one plain
build123d function per kind of solid, the involute written as its equation); any other
train (helical racks and rings, bevel, noncircular, herringbone gears, a strain wave drive) still gets the script
that carries gearlang's own CAD code (`pasted`), until those kinds have readable functions.
"""

from __future__ import annotations

from gearlang.cad.codegen.pasted import pasted_script
from gearlang.cad.codegen.readable import readable_script, supported
from gearlang.cad.layout.placement import Layout


def write_script(layout: Layout, angle: float = 0.0) -> str:
    """The script's text for `layout`, posed by default at input angle `angle` (rad)."""
    if supported(layout):
        return readable_script(layout, angle)
    return pasted_script(layout, angle)


__all__ = ["write_script"]
