"""`gearlang codegen`: a standalone build123d script that rebuilds what `gearlang cad` builds.

Every train `gearlang cad` builds gets the readable script (`readable`: parameters, then
one plain build123d function per kind of solid, the involute written as its equation; the
functions are `script`'s, `kinds`', `noncircular`'s and `worm`'s).
"""

from __future__ import annotations

from gearlang.cad.codegen.readable import readable_script
from gearlang.cad.layout.placement import Layout


def write_script(layout: Layout, angle: float = 0.0) -> str:
    """The script's text for `layout`, posed by default at input angle `angle` (rad)."""
    return readable_script(layout, angle)


__all__ = ["write_script"]
