"""gearlang/lsp/positions.py without a server: columns in each position encoding a client
may agree on, and carrying a cursor back to the last text that parsed."""

from __future__ import annotations

import pytest
from lsprotocol import types

from gearlang.lsp import positions
from gearlang.lsp.positions import edit_start, offset, position, unchanged_offset, use_encoding
from gearlang.source import SourceFile

LINE = "    /* \U0001F389\U0001F389 µ */ mesh sun -- planet\n"
"""Two emoji (4 UTF-8 bytes, 2 UTF-16 units, 1 code point each) and a µ (2 bytes, 1 unit)."""


@pytest.fixture
def encoding():
    yield use_encoding
    use_encoding("utf-16")


@pytest.mark.parametrize("name, column", [("utf-16", 4 + 3 + 2 * 2 + 2 + 4), ("utf-8", 4 + 3 + 2 * 4 + 3 + 4),
                                          ("utf-32", 4 + 3 + 2 + 2 + 4)])
def test_the_column_of_mesh_counts_the_agreed_units(encoding, name: str, column: int) -> None:
    """Counted by hand: 4 spaces, `/* `, the emoji, ` µ` (space and mu), ` */ `."""
    encoding(name)
    source = SourceFile.from_text(LINE)
    at = LINE.index("mesh")
    assert position(source, at) == types.Position(0, column)
    assert offset(source, types.Position(0, column)) == at


def test_an_unknown_encoding_counts_utf16(encoding) -> None:
    encoding("ucs-2")
    assert positions._units("\U0001F389") == 2


def test_a_cursor_is_carried_back_across_one_edit() -> None:
    old = "param a = 1\ntrain t { ground f }\n"
    new = "param broken = 1 +\n" + old
    assert edit_start(old, new) == 6          # both start with `param `
    at = new.index("ground")
    assert unchanged_offset(old, new, at) == old.index("ground")
    assert unchanged_offset(old, new, 2) == 2  # before the edit
    assert unchanged_offset(old, new, new.index("broken")) is None   # inside it
    grown = old + "train u {\n    brake B : gs.\n"
    assert unchanged_offset(old, grown, len(grown) - 1) is None   # at `gs.`, in the new text
    assert edit_start(old, grown) == len(old)
    assert unchanged_offset(old, old, 5) == 5


@pytest.mark.parametrize("name, units", [("utf-16", 1), ("utf-8", 3), ("utf-32", 1)])
def test_a_byte_order_mark_is_a_character_to_the_client(encoding, name: str, units: int) -> None:
    """An editor's buffer that opens with a BOM holds it as a character (1 UTF-16 unit,
    3 UTF-8 bytes, 1 code point) while gearlang's column leaves it out: `zz` is at column
    15 of line 1 (after `param a = 3 + `, 14 characters), and at 14 + the BOM's units of
    the client's line 0."""
    encoding(name)
    source = SourceFile.from_text("\ufeffparam a = 3 + zz\n")
    at = source.text.index("zz")
    assert source.line_col(at) == (1, 15)
    assert position(source, at) == types.Position(0, units + 14)
    assert offset(source, types.Position(0, units + 14)) == at
