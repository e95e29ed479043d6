"""Line layout for the formatter: one statement's tokens as lines, and aligned columns.

`gearlang.syntax.format` walks the parse tree and hands each statement here as a flat list
of `Piece`s (token text, source position, the space before it, the bracket group it opens,
separates or closes) with the comments found between its tokens. `lay_out` turns that into
lines: flat when it fits and holds no comment that ends a line, otherwise with its bracket
lists one item per line. `align` pads the columns of consecutive one-line statements of a
kind (`gear    sun     (teeth = 30)`) and lines up their trailing comments.
"""

from __future__ import annotations

from dataclasses import field

from gearlang.records import dataclass


WIDTH = 100
"""The line width the layout keeps code within (trailing comments may run past it)."""
INDENT = "    "
ALIGN_SPREAD = 12
"""Neighbouring cells of a column are padded to one width only while their widths differ by
at most this many characters; a short name beside a long call stays unpadded."""


@dataclass(frozen=True, slots=True)
class Comment:
    """A `//` or `/* */` comment where it was written."""

    text: str
    start: int
    end: int
    own_line: bool
    """Nothing but whitespace precedes it on its source line."""
    blank_before: bool
    """A blank line separates it from what precedes it."""

    @property
    def ends_line(self) -> bool:
        """A `//` comment, or a block comment over several lines: code cannot follow it."""
        return self.text.startswith("//") or "\n" in self.text


@dataclass(slots=True)
class Piece:
    """One token of a statement as the layout places it."""

    text: str
    space: bool
    """A space separates it from the piece before (when both are on one line)."""
    opens: int | None = None
    """The id of the bracket list it opens (`(` or `[` of a list with commas)."""
    closes: int | None = None
    separates: int | None = None
    """The id of the bracket list whose items this comma separates."""
    depth: int = 0
    """How many brackets enclose it within its statement."""
    comments: list[Comment] = field(default_factory=list)
    """Comments between this piece and the next one of the statement."""


def flat(pieces: list[Piece]) -> str:
    """The pieces on one line (their comments left out)."""
    out = []
    for index, piece in enumerate(pieces):
        if index and piece.space:
            out.append(" ")
        out.append(piece.text)
    return "".join(out)


def has_inner_comments(pieces: list[Piece]) -> bool:
    return any(p.comments for p in pieces[:-1])


def lay_out(pieces: list[Piece], indent: int) -> list[str]:
    """The statement as lines (indentation included); flat when that fits and no comment
    inside ends a line, else with bracket lists broken, outermost first, until it fits."""
    if not has_inner_comments(pieces):
        line = INDENT * indent + flat(pieces)
        if len(line) <= WIDTH:
            return [line]
    outer = [p.opens for p in pieces if p.opens is not None and p.depth == 0]
    broken = {p.opens for p in pieces if p.opens is not None and _holds_comment(pieces, p.opens)}
    while True:
        lines = _render(pieces, indent, broken)
        rest = [g for g in outer if g not in broken]
        if all(len(text) <= WIDTH for text, commented in lines if not commented) or not rest:
            return [line for text, _ in lines for line in text.split("\n")]
        broken.add(rest[0])


def _holds_comment(pieces: list[Piece], group: int) -> bool:
    """A comment that must end a line lies between the group's brackets."""
    inside = False
    for piece in pieces:
        if piece.opens == group:
            inside = True
        elif piece.closes == group:
            return False
        if inside and any(c.ends_line or c.own_line for c in piece.comments):
            return True
    return False


def _outermost(pieces: list[Piece], broken: set[int]) -> set[int]:
    """Only broken groups not nested inside a flat group break (a flat group stays one line)."""
    keep: set[int] = set()
    stack: list[tuple[int, bool]] = []
    for piece in pieces:
        if piece.opens is not None:
            inside_flat = any(not b for _, b in stack)
            stack.append((piece.opens, piece.opens in broken and not inside_flat))
            if piece.opens in broken and not inside_flat:
                keep.add(piece.opens)
        elif piece.closes is not None and stack:
            stack.pop()
    return keep


def _render(pieces: list[Piece], indent: int, broken: set[int]) -> list[tuple[str, bool]]:
    """Lines with the `broken` bracket lists one item per line; a comment that ends a line
    continues the statement on the next, one indent further. Each line comes with whether
    it holds a comment (its width is then not the code's)."""
    broken = _outermost(pieces, broken)
    lines: list[tuple[str, bool]] = []
    pending: list[str] = []          # own-line comments waiting for the next line's indent
    cur: str | None = None
    commented = False
    level = 0                        # broken groups open
    cont = False                     # the next line continues the statement after a comment
    fresh = True                     # the next piece starts a line

    def flush() -> None:
        nonlocal cur, commented
        if cur is not None:
            lines.append((cur, commented))
        cur, commented = None, False

    for index, piece in enumerate(pieces):
        if piece.closes is not None and piece.closes in broken:
            flush()
            level -= 1
            fresh, cont = True, False
        if fresh or cur is None:
            flush()
            pad = INDENT * (indent + level + (1 if cont else 0))
            lines.extend((pad + text, True) for text in pending)
            pending.clear()
            cur = pad + piece.text
            fresh = False
        else:
            cur += (" " if piece.space else "") + piece.text
        last = index == len(pieces) - 1
        for comment in piece.comments if not last else ():
            if comment.own_line:
                flush()
                pending.append(comment.text)
                fresh, cont = True, True
            elif comment.ends_line:
                assert cur is not None
                cur += "  " + comment.text
                commented = True
                flush()
                fresh, cont = True, True
            else:
                cur = (cur or "") + " " + comment.text
                commented = True
        if piece.opens is not None and piece.opens in broken or \
                piece.separates is not None and piece.separates in broken:
            flush()
            if piece.opens is not None:
                level += 1
            fresh, cont = True, False
    flush()
    return lines


# ---------------------------------------------------------------- blocks of lines

@dataclass(slots=True)
class Line:
    """One rendered element of a block, before alignment.

    `cells` set: a one-line statement split into columns (`kind` says which statements
    align together); otherwise `lines` holds its text already laid out."""

    cells: list[str] | None = None
    kind: str | None = None
    lines: list[str] = field(default_factory=list)
    trailing: str | None = None
    """Comments after the statement on its last line, joined."""
    blank_before: bool = False
    comment: bool = False
    """An own-line comment (breaks alignment like a blank line)."""
    block: bool = False
    """A braced block (`train`, `analyze`, ...): set off by blank lines at the top level."""


def align(entries: list[Line], indent: int) -> list[str]:
    """The block's text lines: cells padded into columns within runs of consecutive
    one-line statements of one kind, trailing comments lined up two spaces after the
    longest code of each run of commented lines."""
    out: list[str] = []
    index = 0
    while index < len(entries):
        entry = entries[index]
        if entry.cells is None:
            if entry.blank_before and out:
                out.append("")
            body = list(entry.lines)
            if entry.trailing is not None:
                body[-1] += "  " + entry.trailing
            out.extend(body)
            index += 1
            continue
        end = index + 1
        while end < len(entries) and entries[end].cells is not None and not entries[end].blank_before:
            end += 1
        if entry.blank_before and out:
            out.append("")
        out.extend(_align_run(entries[index:end], indent))
        index = end
    return out


def _align_run(run: list[Line], indent: int) -> list[str]:
    codes = [list(e.cells or []) for e in run]
    columns = max(len(c) for c in codes)
    for column in range(columns - 1):
        chain: list[int] = []
        for row, entry in enumerate(run):
            cells = codes[row]
            if len(cells) <= column + 1:
                if chain and run[chain[-1]].kind != entry.kind:
                    _pad(codes, chain, column)
                    chain = []
                continue
            if chain and (run[chain[-1]].kind != entry.kind or
                          abs(len(codes[chain[-1]][column]) - len(cells[column])) > ALIGN_SPREAD):
                _pad(codes, chain, column)
                chain = []
            chain.append(row)
        _pad(codes, chain, column)
    texts = [INDENT * indent + " ".join(cells) for cells in codes]
    out = list(texts)
    row = 0
    while row < len(run):
        if run[row].trailing is None:
            row += 1
            continue
        end = row
        while end < len(run) and run[end].trailing is not None:
            end += 1
        column = max(len(texts[r]) for r in range(row, end)) + 2
        for r in range(row, end):
            out[r] = texts[r].ljust(column) + (run[r].trailing or "")
        row = end
    return [line for text in out for line in text.split("\n")]


def _pad(codes: list[list[str]], rows: list[int], column: int) -> None:
    if len(rows) < 2:
        return
    width = max(len(codes[r][column]) for r in rows)
    for r in rows:
        codes[r][column] = codes[r][column].ljust(width)
