"""The canonical layout of a `.gear` file, as `gearlang fmt` writes it (docs/language.md,
"Layout"): every comment kept where it was, the AST unchanged, and formatting twice the
same as once.

The file is parsed with every token kept (`keep_all_tokens`); the comments are found by
re-lexing the gaps between the tokens, which hold nothing but whitespace and comments.
Blocks (`train`, `component`, `body`, `states`, `analyze`, `tooth_system` and the file)
are laid out one statement per line, statements by `gearlang.syntax.layout`.
"""

from __future__ import annotations

import bisect
import re
from functools import lru_cache

from lark import Lark, Token, Tree

from gearlang._paths import grammar_file
from gearlang.diagnostics import GearlangError, InternalError, error
from gearlang.source import SourceFile
from gearlang.syntax import layout
from gearlang.syntax.layout import Comment, Line, Piece

_GAP = re.compile(r"[ \t\f\r\n]+|//[^\n]*|/\*(?:.|\n)*?\*/")
_VALUES = {"NAME", "NUMBER", "QUANTITY", "STRING"}
_TIGHT_CALLS = {"call", "component_decl", "set_stmt", "transmission"}
_TIGHT_OPS = {"mul", "div", "pow"}
_UNARY = {"neg", "pos"}
_CONTAINERS = {"train_decl", "component_decl", "tooth_system_decl", "body_decl",
               "states_block", "analyze_block", "search_block"}
_ONE_LINE_JOIN = {"analyze_block": "  ", "search_block": "  "}   # `analyze { input a  output b }`
_MEMBERS = {"ground_decl", "gear_decl", "carrier_decl", "shaft_decl", "body_decl"}

Leaf = tuple[Token, tuple[str, ...]]   # a token and its enclosing rules, innermost first


@lru_cache(maxsize=1)
def _parser() -> Lark:
    """The grammar of record with every token kept (punctuation too), positions on."""
    from gearlang.syntax.parser import _WholeWords

    return Lark(grammar_file().read_text(encoding="utf-8"), parser="lalr", lexer="contextual",
                propagate_positions=True, maybe_placeholders=True, keep_all_tokens=True,
                postlex=_WholeWords())


def format_source(text: str, path: str = "<string>") -> str:
    """`text` in the canonical layout. Raises GearlangError on a syntax error (the parser's
    diagnostic) and InternalError if the result would not parse to the same AST."""
    from gearlang.syntax.parser import parse

    text = text.replace("\r\n", "\n")
    source = SourceFile.from_text(text, path)
    text = source.text   # a lone CR is a line break there too (the formatter reads this text)
    before = parse(source)
    try:
        out = _Formatter(text, _parser().parse(text)).file()
        same = strip_spans(before) == strip_spans(parse(SourceFile.from_text(out, path)))
    except RecursionError:
        raise GearlangError([error("nesting-too-deep", "the expressions nest too deeply to format",
                                   source.span(0, 0), help="simplify the expression")]) from None
    if not same:
        raise InternalError("the formatted text would parse differently; nothing was changed")
    return out


def strip_spans(node: object) -> object:
    """An AST as nested tuples without its spans: what formatting must keep."""
    from dataclasses import fields, is_dataclass

    if is_dataclass(node) and not isinstance(node, type):
        return (type(node).__name__,) + tuple(
            strip_spans(getattr(node, f.name)) for f in fields(node) if f.name != "span")
    if isinstance(node, tuple):
        return tuple(strip_spans(item) for item in node)
    return node


def _leaves(node: Tree | Token, parents: tuple[str, ...] = ()) -> list[Leaf]:
    """The tokens under `node` in source order, each with its enclosing rules (no
    recursion: an expression may nest as deeply as the parser allows)."""
    out: list[Leaf] = []
    stack: list[tuple[Tree | Token, tuple[str, ...]]] = [(node, parents)]
    while stack:
        current, above = stack.pop()
        if isinstance(current, Token):
            out.append((current, above))
            continue
        inner = (str(current.data),) + above
        stack.extend((child, inner) for child in reversed(current.children) if child is not None)
    return out


def _is(token: Token, *texts: str) -> bool:
    return token.type not in _VALUES and str(token) in texts


class _Formatter:
    def __init__(self, text: str, tree: Tree):
        self.text = text
        self.tree = tree
        self.comments = self._comments(_leaves(tree))
        self.starts = [c.start for c in self.comments]
        quantity = _parser().get_terminal("QUANTITY").pattern.to_regexp()
        self.quantity = re.compile(quantity)

    # ------------------------------------------------------------ comments
    def _comments(self, leaves: list[Leaf]) -> list[Comment]:
        out: list[Comment] = []
        edges = [0] + [e for tok, _ in leaves for e in (_start(tok), _end(tok))] + [len(self.text)]
        for a, b in zip(edges[0::2], edges[1::2]):
            pos, last = a, a
            for match in _GAP.finditer(self.text, a, b):
                if match.start() != pos:
                    raise InternalError(f"unexpected text between tokens at offset {pos}")
                pos = match.end()
                piece = match.group()
                if piece.startswith(("//", "/*")):
                    gap = self.text[last:match.start()]
                    own = "\n" in gap or last == 0 and a == 0
                    text = piece.rstrip() if piece.startswith("//") else piece
                    out.append(Comment(text, match.start(), match.end(), own,
                                       gap.count("\n") >= 2 and last > 0))
                    last = match.end()
            if pos != b:
                raise InternalError(f"unexpected text between tokens at offset {pos}")
        return out

    def _between(self, start: int, end: int) -> list[Comment]:
        lo = bisect.bisect_left(self.starts, start)
        hi = bisect.bisect_left(self.starts, end)
        return self.comments[lo:hi]

    # ------------------------------------------------------------ statements as pieces
    def pieces(self, leaves: list[Leaf]) -> list[Piece]:
        """The statement's tokens with the canonical spaces, bracket lists and comments."""
        out = [Piece(str(leaf[0]), index > 0 and self._space(leaves[index - 1], leaf))
               for index, leaf in enumerate(leaves)]
        for index in range(1, len(out) - 1):
            if not out[index].space and _is(leaves[index][0], "*", "/") and \
                    self._glues(out[index - 1].text, out[index].text, out[index + 1].text):
                out[index].space = out[index + 1].space = True
        _mark_lists(out)
        for index, piece in enumerate(out[:-1]):
            piece.comments = self._between(_end(leaves[index][0]), _start(leaves[index + 1][0]))
        return out

    @staticmethod
    def _space(previous: Leaf, leaf: Leaf) -> bool:
        """Whether a space separates two neighbouring tokens in the canonical layout:
        `a + b`, `2*Np`, `-x`, `ratio(a -> b)`, `gear sun (teeth = 30)`, `front.sun`."""
        (a, pa), (b, pb) = previous, leaf
        if _is(a, "(", "[", ".", "..") or _is(b, ")", "]", ",", ".", "..", "%"):
            return False    # `12..60`, `+- 0.5%` as written in docs/language.md
        if _is(b, "(") and pb[:1] and pb[0] in _TIGHT_CALLS:
            return False
        if pa[:1] and pa[0] in _UNARY and _is(a, "-", "+"):
            return _is(b, "-", "+")    # `- -x` keeps its space: `--` is the mesh dash
        if pa[:1] and pa[0] in _TIGHT_OPS and _is(a, "*", "/", "^") or \
                pb[:1] and pb[0] in _TIGHT_OPS and _is(b, "*", "/", "^"):
            return False
        return True

    def _glues(self, left: str, op: str, right: str) -> bool:
        """`10 / in` keeps its spaces: `10/in` would be one quantity, ten per inch (and
        `40N * m` one torque)."""
        match = self.quantity.match(left + op + right)
        return match is not None and match.end() > len(left)

    # ------------------------------------------------------------ blocks
    def file(self) -> str:
        items = [c for c in self.tree.children if isinstance(c, Tree)]
        lines = self.block(items, 0, len(self.text), 0, top=True)
        return "\n".join(lines).rstrip("\n") + "\n" if lines else ""

    @staticmethod
    def span(node: Tree) -> tuple[int, int]:
        leaves = _leaves(node)
        return _start(leaves[0][0]), _end(leaves[-1][0])

    def block(self, items: list[Tree], start: int, end: int, indent: int,
              top: bool = False) -> list[str]:
        """The items of one block and the comments between them, as aligned lines: a
        comment on an item's last line trails it, others stand on their own lines; blank
        lines are kept (one at most), never at the block's start."""
        entries: list[Line] = []
        spans = [self.span(item) for item in items]
        comments = [c for c in self._between(start, end)
                    if not any(s <= c.start < e for s, e in spans)]
        events: list[tuple[int, Comment | int]] = sorted(
            [(c.start, c) for c in comments] + [(s, i) for i, (s, _) in enumerate(spans)],
            key=lambda pair: pair[0])
        prev_end = start
        last_item: Line | None = None
        for _, event in events:
            if isinstance(event, Comment):
                if last_item is not None and "\n" not in self.text[prev_end:event.start]:
                    last_item.trailing = (last_item.trailing + " " if last_item.trailing
                                          else "") + event.text
                else:
                    entries.append(Line(lines=[layout.INDENT * indent + event.text],
                                        blank_before=event.blank_before and bool(entries),
                                        comment=True))
                    last_item = None
                prev_end = event.end
                continue
            item = items[event]
            line = self.item(item, indent)
            line.blank_before = bool(entries) and self.text.count("\n", prev_end, spans[event][0]) >= 2
            entries.append(line)
            last_item = line
            prev_end = spans[event][1]
        if top:
            _separate_blocks(entries)
        return layout.align(entries, indent)

    def item(self, item: Tree, indent: int) -> Line:
        """One statement (or block) laid out at `indent`; a one-line statement in cells."""
        if item.data in _CONTAINERS:
            return self.container(item, indent)
        pieces = self.pieces(_leaves(item))
        if not layout.has_inner_comments(pieces):
            text = layout.flat(pieces)
            if len(layout.INDENT * indent + text) <= layout.WIDTH:
                return Line(cells=self.cells(item, pieces), kind=self.kind(item))
        return Line(lines=layout.lay_out(pieces, indent))

    # ------------------------------------------------------------ containers
    def container(self, item: Tree, indent: int) -> Line:
        """A block: its header, then its items one indent in, then `}` (and `x n`)."""
        children = [c for c in item.children if c is not None]
        open_at = next(i for i, c in enumerate(children) if isinstance(c, Token) and _is(c, "{"))
        close_at = max(i for i, c in enumerate(children) if isinstance(c, Token) and _is(c, "}"))
        head = _child_leaves(item, children[:open_at + 1])
        foot = _child_leaves(item, children[close_at:])
        inner = [c for c in children[open_at + 1:close_at] if isinstance(c, Tree)]
        if item.data == "states_block":
            inner = _state_entries(inner)
        brace, closing = children[open_at], children[close_at]
        one_line = self._one_line(item, head, inner, foot, indent)
        if one_line is not None:
            return one_line
        lines = layout.lay_out(self.pieces(head), indent)
        body_start = _end(brace)
        first = min([self.span(t)[0] for t in inner] or [_start(closing)])
        notes = []
        for comment in self._between(_end(brace), first):
            if "\n" in self.text[body_start:comment.start]:
                break
            notes.append(comment.text)     # on the line of `{`: it stays there
            body_start = comment.end
        if notes:
            lines[-1] += "  " + " ".join(notes)
        lines += self.block(inner, body_start, _start(closing), indent + 1)
        lines += layout.lay_out(self.pieces(foot), indent)
        return Line(lines=lines, block=True)

    def _one_line(self, item: Tree, head: list[Leaf], inner: list[Tree], foot: list[Leaf],
                  indent: int) -> Line | None:
        """`analyze { input a  output b }` stays on one line when it was written on one,
        holds no comment and fits; an empty block is `{}`."""
        first, last = _start(head[0][0]), _end(foot[-1][0])
        if self._between(first, last):
            return None
        if inner and "\n" in self.text[_start(head[-1][0]):_end(foot[0][0])]:
            return None
        parts = []
        for child in inner:
            line = self.item(child, 0)
            if line.cells is None:
                return None
            parts.append(" ".join(line.cells))
        join = _ONE_LINE_JOIN.get(str(item.data), "; ")
        body = "{ " + join.join(parts) + " }" if parts else "{}"
        tail = " " + layout.flat(self.pieces(foot[1:])) if len(foot) > 1 else ""
        head_pieces = self.pieces(head[:-1])
        text = f"{layout.flat(head_pieces)} {body}{tail}"
        if len(layout.INDENT * indent + text) > layout.WIDTH:
            return None
        if item.data == "body_decl":   # aligns with the gears and shafts beside it
            rest = layout.flat(head_pieces[2:])
            return Line(cells=[head_pieces[0].text, head_pieces[1].text,
                               (rest + " " if rest else "") + body + tail], kind="member",
                        block=True)
        return Line(cells=[text], block=True)

    # ------------------------------------------------------------ columns
    @staticmethod
    def kind(item: Tree) -> str | None:
        data = str(item.data)
        if data in _MEMBERS:
            return "member"
        if data in ("analyze_refs", "analyze_drive", "analyze_all_states"):
            return "analyze"
        if data in ("clutch_stmt", "brake_stmt"):
            return "shift"
        return {"setting": "setting", "param_decl": "param", "ts_field": "field",
                "state_entry": "state", "require_stmt": "require", "joint_stmt": "joint"}.get(data)

    def cells(self, item: Tree, pieces: list[Piece]) -> list[str]:
        """The statement split into the columns its kind aligns on."""
        cuts = [0] + sorted(c for c in set(self._cuts(item, pieces)) if 0 < c < len(pieces))
        return [layout.flat(pieces[a:b]) for a, b in zip(cuts, cuts[1:] + [len(pieces)])]

    @staticmethod
    def _cuts(item: Tree, pieces: list[Piece]) -> list[int]:
        data = str(item.data)
        texts = [p.text for p in pieces]
        if data in ("gear_decl", "clutch_stmt", "brake_stmt"):
            return [1, 2] if len(pieces) > 2 else [1]
        if data in ("carrier_decl", "shaft_decl"):
            return [1, 2] if len(pieces) > 2 and texts[2] == "(" else [1]
        if data in ("ground_decl", "setting", "ts_field", "state_entry", "joint_stmt",
                    "analyze_refs", "analyze_drive", "analyze_all_states"):
            return [1]
        if data == "param_decl":
            has_string = texts[-1].startswith('"')
            if len(pieces) > 2 and texts[2] == "=" and has_string:
                return [2, len(pieces) - 1]
            return [2]
        if data == "require_stmt":
            for index, child in enumerate(item.children):
                if isinstance(child, Token) and child.type == "COMPARE":
                    return [sum(len(_leaves(c)) if isinstance(c, Tree) else 1
                                for c in item.children[:index] if c is not None)]
        return []


def _state_entries(items: list[Tree]) -> list[Tree]:
    """A states block's labels with the elements after them, one entry each: the grammar
    writes `first : C1, B2` flat (a label, then its elements), the layout keeps it a line."""
    out: list[Tree] = []
    for item in items:
        if item.data == "state_elements" and out and out[-1].data == "state_entry" \
                and len(out[-1].children) == 1:
            out[-1].children.append(item)
        elif item.data == "state_label":
            out.append(Tree("state_entry", [item]))
        else:
            out.append(item)
    return out


def _start(token: Token | Tree) -> int:
    """Where a token starts (every token of a parse has its position)."""
    return int(getattr(token, "start_pos", 0) or 0)


def _end(token: Token | Tree) -> int:
    return int(getattr(token, "end_pos", 0) or 0)


def _child_leaves(item: Tree, children: list[Tree | Token]) -> list[Leaf]:
    """The leaves of some of `item`'s children, with `item` as their enclosing rule."""
    out: list[Leaf] = []
    for child in children:
        out.extend(_leaves(child, (str(item.data),)))
    return out


def _separate_blocks(entries: list[Line]) -> None:
    """At the top level a blank line sets off every block (train, component, tooth system)
    from its neighbours; comments directly above a block stay with it."""
    for index, entry in enumerate(entries):
        if not entry.block:
            continue
        first = index
        while first > 0 and entries[first - 1].comment and not entries[first].blank_before:
            first -= 1
        if first > 0:
            entries[first].blank_before = True
        if index + 1 < len(entries):
            entries[index + 1].blank_before = True


def _mark_lists(pieces: list[Piece]) -> None:
    """Match brackets by nesting; a pair with a comma at its own level is a list the
    layout may break one item per line (a grouping `(a + b)` or `g(v)` never breaks)."""
    stack: list[tuple[Piece, list[Piece]]] = []
    count = 0
    for piece in pieces:
        piece.depth = len(stack)
        if piece.text in ("(", "["):
            stack.append((piece, []))
        elif piece.text in (")", "]") and stack:
            opening, commas = stack.pop()
            piece.depth = len(stack)
            if commas:
                opening.opens = piece.closes = count
                for comma in commas:
                    comma.separates = count
                count += 1
        elif piece.text == "," and stack:
            stack[-1][1].append(piece)
