"""Parsing: a lazily built, cached LALR parser and friendly syntax diagnostics.

Known-bad snippets (`_KNOWN_BAD`) are matched against the parser state of an error
by the parser state they fail in, so common slips get a specific code
and a help line instead of a list of expected tokens.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import io
import pickle
import re
import sys
import unicodedata
from functools import lru_cache
from pathlib import Path

import lark
from lark import Lark, Tree, UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken
from lark.lark import PostLex

from gearlang import atomic
from gearlang._paths import grammar_file
from gearlang.limits import Limits, current
from gearlang.diagnostics import Diagnostic, GearlangError, did_you_mean, error
from gearlang.source import SourceFile
from gearlang.syntax import ast
from gearlang.syntax.build import Builder
from gearlang.syntax.lexing import share_scanners


MAX_SOURCE_CHARS = Limits().source_chars  # the default; current().source_chars is in force



class _WholeWords(PostLex):
    """Lex NAME in every parser state, so a keyword glued to a name (`paramN`, `gearsun`)
    is one name, never the keyword plus the rest; lark still turns a NAME that *is* a
    keyword into the keyword wherever the keyword is expected."""

    always_accept = ("NAME",)

    def process(self, stream):
        return stream


_OPTIONS = dict(parser="lalr", lexer="contextual", propagate_positions=True,
                maybe_placeholders=True)


@lru_cache(maxsize=1)
def parser() -> Lark:
    """The LALR parser of grammar/gearlang.lark, built once per process; its tables come
    from the user's cache when an earlier process left them there (see `build_parser`),
    and its parser states lex with one shared scanner (gearlang.syntax.lexing)."""
    built = build_parser(grammar_file().read_text(encoding="utf-8"), cache_folder())
    share_scanners(built)
    return built


def cache_folder() -> Path | None:
    """Where the parser tables are kept: the user's cache dir (XDG_CACHE_HOME on Linux);
    None when GEARLANG_NO_CACHE is set."""
    if os.environ.get("GEARLANG_NO_CACHE"):
        return None
    import platformdirs

    return Path(platformdirs.user_cache_dir("gearlang", appauthor=False))


def cache_file(text: str, folder: Path) -> Path:
    """The tables' file for this grammar text, lark version, Python and parser options: a
    changed grammar or an upgraded lark gets a file of its own, never a stale one."""
    key = "\0".join([text, lark.__version__, sys.version.split()[0], repr(sorted(_OPTIONS.items())),
                     repr(_WholeWords.always_accept)])
    return folder / f"parser-{hashlib.sha256(key.encode()).hexdigest()[:24]}.lark"


def build_parser(text: str, folder: Path | None) -> Lark:
    """The LALR parser of `text`: loaded from `folder`'s saved tables when they are there,
    else built and saved there whole or not at all (gearlang.atomic: a private file renamed
    over the target). Building the tables is about a third of a `check`."""
    if folder is None:
        return _build(text)
    target = cache_file(text, folder)
    try:
        with target.open("rb") as f:
            return Lark.load(f)
    except FileNotFoundError:
        pass
    except (OSError, EOFError, pickle.UnpicklingError, AttributeError, KeyError, TypeError,
            ValueError):   # unreadable or damaged tables: build them again, below
        pass
    built = _build(text)
    with contextlib.suppress(OSError):   # no cache dir to write: the parser works regardless
        folder.mkdir(parents=True, exist_ok=True)
        atomic.write_with(target, lambda path: path.write_bytes(_saved(built)))
    return built


def _build(text: str) -> Lark:
    return Lark(text, postlex=_WholeWords(), **_OPTIONS)


def _saved(built: Lark) -> bytes:
    buffer = io.BytesIO()
    built.save(buffer)
    return buffer.getvalue()


# code, message, help, examples (each fails at the point the slip is made)
_KNOWN_BAD: list[tuple[str, str, str, list[str]]] = [
    ("unit-needs-no-space", "a unit must follow its number without a space",
     "write `2mm`, `20deg`, `1500rpm` (no space between the number and the unit)",
     ["train t { module 2 mm }", "train t { pressure_angle 20 deg }",
      "train t { gear a (teeth = 3, module = 2 mm) }", "param E = 60 mm",
      "train t { require center_distance(a -- b) <= 40 mm }"]),
    ("mesh-needs-dashes", "a mesh joins two gears with `--`",
     "write `mesh sun -- planet`",
     ["train t { mesh a b }", "train t { mesh a - b }", "train t { mesh a, b }",
      "train t { mesh a -> b }", "train t { mesh a }"]),
    ("joint-needs-arrow", "a joint names its members, then `->` and the body they turn on",
     "write `revolute sun, arm -> frame`",
     ["train t { revolute a }", "train t { revolute a frame }", "train t { revolute a -- frame }",
      "train t { revolute a = frame }", "train t { revolute a, b }"]),
    ("attrs-need-parentheses", "gear attributes go in parentheses after the name",
     "write `gear sun (teeth = 24, module = 2mm)`",
     ["train t { gear a teeth = 3 }", "train t { gear a { teeth = 3 } }",
      "train t { ring a teeth = 3 }", "train t { gear a teeth 3 }"]),
    ("attr-needs-equals", "an attribute is `name = value`",
     "write `teeth = 24`",
     ["train t { gear a (teeth 3) }", "train t { gear a (teeth: 3) }",
      "train t { mesh a -- b (backlash 1mm) }"]),
    ("setting-needs-no-equals", "a train-wide setting is `name value`, without `=`",
     "write `module 2mm` (a gear's own attributes take `=`: `gear sun (teeth = 24, module = 2mm)`)",
     ["train t { module = 2mm }", "train t { pressure_angle = 20deg }", "train t { tooth_system = iso53 }",
      "train t { friction = 0.05 }"]),
    ("comparison-needs-double-equals", "a requirement compares with `==`, not `=`",
     "write `require ratio(a -> b) == 3 +- 0.01`",
     ["train t { require ratio(a -> b) = 3 }", "train t { require mobility = 1 }"]),
    ("missing-closing-brace", "this block is not closed",
     "add the `}` that closes the block",
     ["train t {", "train t { gear a (teeth = 3)", "component c() {", "train t { states { a : b }",
      "train t { analyze { input a }"]),
    ("missing-closing-parenthesis", "a parenthesis is not closed",
     "add the `)`",
     ["train t { gear a (teeth = 3 }", "param a = (1 + 2", "train t { gear a (teeth = 3"]),
    ("statement-outside-train", "bodies, joints and meshes belong inside a `train` or `component`",
     "wrap them in `train NAME { ... }`",
     ["gear a (teeth = 3)", "mesh a -- b", "revolute a -> b", "ground frame", "carrier arm",
      "module 2mm", "analyze { input a }"]),
    ("missing-name", "this declaration needs a name",
     "give it a name, e.g. `train reducer { ... }` or `gear sun (teeth = 24)`",
     ["train { }", "train t { gear (teeth = 3) }", "train t { carrier }", "component (a) { }"]),
    ("state-needs-colon", "a state is `name : elements`",
     "write `first : C1, B2`",
     ["train t { states { first C1 } }", "train t { states { first = C1 } }"]),
    ("clutch-needs-colon", "a shift element is `clutch NAME : a -- b` or `brake NAME : a`",
     "write `clutch C1 : input -- ring` or `brake B1 : sun`",
     ["train t { clutch C1 a -- b }", "train t { brake B1 a }", "train t { clutch a -- b }"]),
    ("operator-needs-operand", "an operator is missing its operand",
     "complete the expression",
     ["param a = 1 +", "param a = 2 *", "param a = 2 * * 3", "param a = (1 +)"]),
]


def parse(source: SourceFile) -> ast.File:
    """Parse one file into the AST, or raise GearlangError with a syntax diagnostic."""
    limit = current().source_chars
    if len(source.text) > limit:
        raise GearlangError([error(
            "file-too-large", f"the file has {len(source.text)} characters, over the limit of "
            f"{limit}", source.span(0, 0),
            help="split the spec into files that import each other")])
    try:
        tree = parser().parse(source.text)
    except UnexpectedInput as exc:
        raise GearlangError([_syntax_diagnostic(source, exc)]) from None
    except RecursionError:
        raise GearlangError([error("nesting-too-deep", "the expressions nest too deeply to parse",
                                   source.span(0, 0), help="simplify the expression")]) from None
    assert isinstance(tree, Tree)
    try:
        return Builder(source).file(tree)
    except RecursionError:
        raise GearlangError([error("nesting-too-deep", "the expressions nest too deeply",
                                   source.span(0, 0), help="simplify the expression")]) from None


def _describe(token_type: str, value: str) -> str:
    if token_type == "$END":
        return "end of file"
    return f"`{value}`"


@lru_cache(maxsize=1)
def _example_states() -> list[tuple[str, int, frozenset[str], str | None]]:
    """(code, top parser state, accepted terminals, offending token type) of each example."""
    out = []
    for code, _, _, examples in _KNOWN_BAD:
        for text in examples:
            try:
                parser().parse(text)
            except UnexpectedInput as ut:
                state = getattr(ut, "state", None)
                if state is None:
                    continue
                token = getattr(ut, "token", None)
                out.append((code, state.position, frozenset(getattr(ut, "accepts", None) or ()),
                            token.type if token is not None else None))
    return out


def _match_known_bad(exc: UnexpectedInput) -> str | None:
    """The code of the known-bad example that fails in the same parser state.

    lark's own `match_examples` compares whole parser stacks, so an example only
    matches at the same nesting depth; the top state and the accepted terminals say
    what the parser was in the middle of, which is what the message is about.
    """
    state = getattr(exc, "state", None)
    if state is None:
        return None
    accepts = frozenset(getattr(exc, "accepts", None) or ())
    token = getattr(exc, "token", None)
    token_type = token.type if token is not None else None
    fallback = None
    for code, position, example_accepts, example_token in _example_states():
        if position == state.position and example_accepts == accepts:
            if example_token == token_type:
                return code
            fallback = fallback or code
    return fallback


def _misspelt_keyword(source: SourceFile, exc: UnexpectedInput) -> Diagnostic | None:
    """A word where only keywords may stand, close to one of them (`gaer` for `gear`,
    `improt` for `import`): say which, rather than list every keyword."""
    token = getattr(exc, "token", None)
    if not isinstance(exc, UnexpectedToken) or token is None or token.type != "NAME":
        return None
    keywords = []
    for name in getattr(exc, "accepts", None) or getattr(exc, "expected", None) or ():
        try:
            pattern = parser().get_terminal(name).pattern
        except KeyError:
            continue
        if pattern.type == "str" and pattern.value.isidentifier():
            keywords.append(pattern.value)
    hint = did_you_mean(str(token), keywords)
    if hint is None:
        return None
    span = source.span(token.start_pos or 0, token.end_pos or 0)
    return error("unknown-keyword", f"`{token}` is not a keyword", span,
                 label="a keyword is expected here", help=hint)


# the textbook's and other tools' words for what the language spells with another keyword:
# word -> (the keyword, the help; its code compiles in a train)
_SYNONYMS: dict[str, tuple[str, str]] = {
    **dict.fromkeys(("fixed", "rigid", "weld", "welded", "attach", "fix"), (
        "join", "a fixed (rigid) joint is `join`: write `join a, frame` (the members joined "
                "turn and slide as one; `join A, B, C` joins more)")),
    **dict.fromkeys(("pinion", "wheel", "spur", "helical", "cog"), (
        "gear", "a pinion or wheel is a `gear`: write `gear pinion (teeth = 20)`")),
    **dict.fromkeys(("annulus", "internal", "annular"), (
        "ring", "an internal gear is a `ring`: write `ring annulus (teeth = 72)`")),
    **dict.fromkeys(("arm", "spider", "cage", "planet_carrier"), (
        "carrier", "a planet carrier (arm) is a `carrier`: write `carrier arm`")),
    **dict.fromkeys(("hinge", "pivot", "pin", "bearing", "rotary"), (
        "revolute", "a turning joint is `revolute`: write `revolute a -> frame`")),
    **dict.fromkeys(("efficiency", "eta"), (
        "friction", "a train gives its meshes' losses by `friction` (the mean coefficient of the "
                    "teeth: `friction 0.05`); a mesh's own efficiency is its attribute: "
                    "`mesh a -- b (efficiency = 0.98)`")),
    **dict.fromkeys(("slider", "slide", "linear"), (
        "prismatic", "a sliding joint is `prismatic`: write `prismatic r -> frame`")),
}


def _synonym(source: SourceFile, exc: UnexpectedInput) -> Diagnostic | None:
    """Another tool's word where the language has its own keyword (`fixed` for `join`,
    `pinion` for `gear`): name the keyword, when it may stand there."""
    token = getattr(exc, "token", None)
    if not isinstance(exc, UnexpectedToken) or token is None or token.type != "NAME":
        return None
    keyword, help_text = _SYNONYMS.get(str(token), ("", ""))
    if not keyword or keyword.upper() not in (getattr(exc, "accepts", None) or exc.expected or ()):
        return None
    span = source.span(token.start_pos or 0, token.end_pos or 0)
    if keyword == "friction":   # not another word for it: a mesh's attribute, or the train's friction
        return error("unknown-keyword", f"`{token}` is not a train setting", span,
                     label="an attribute of a mesh", help=help_text)
    return error("unknown-keyword", f"`{token}` is not a keyword; here the language says `{keyword}`", span,
                 label=f"write `{keyword}`", help=help_text)


def _percent(source: SourceFile, exc: UnexpectedInput) -> Diagnostic | None:
    """`98%` outside a tolerance: a percentage is only a tolerance's (`+- 0.5%`); elsewhere
    the value is the fraction itself, which the help writes with the user's number."""
    token = getattr(exc, "token", None)
    if not isinstance(exc, UnexpectedToken) or token is None or token.type != "PERCENT":
        return None
    before = source.text[:token.start_pos or 0].rstrip()
    digits = before[len(before.rstrip("0123456789.")):]
    try:
        fraction = f"{float(digits) / 100:.6g}"
    except ValueError:
        fraction = "0.98"
    span = source.span(token.start_pos or 0, token.end_pos or 0)
    return error("percent-outside-tolerance", "a percentage is written only in a tolerance (`+- 0.5%`)",
                 span, label="not a unit", help=f"write the fraction: `{fraction}` (an efficiency, a ratio)")


def _unit_names() -> list[str]:
    """The units the grammar's QUANTITY terminal spells, read from its pattern."""
    pattern = parser().get_terminal("QUANTITY").pattern.value
    group = pattern.rsplit(")(?!", 1)[0].rsplit("(", 1)[1]
    return [u.replace("\\", "") for u in group.split("|")]


def _unknown_unit(source: SourceFile, exc: UnexpectedInput) -> Diagnostic | None:
    """`2mn`, `2MM`, `2O`: letters right after a number that make no unit (lexed as a
    number and a name, which the parser meets as a unit written after a space)."""
    token = getattr(exc, "token", None)
    if not isinstance(exc, UnexpectedToken) or token is None or token.type != "NAME":
        return None
    start = token.start_pos or 0
    if start == 0 or not (source.text[start - 1].isdigit() or source.text[start - 1] == "."):
        return None
    name, units = str(token), _unit_names()
    if name in ("O", "o", "l", "I"):
        before = source.text[:start]
        digits = before[len(before.rstrip("0123456789.")):]
        help_text = f"a digit typed as the letter `{name}`? write `{digits}{'0' if name in 'Oo' else '1'}`"
    else:
        off = {u: sum(a != b for a, b in zip(u, name.lower())) for u in units if len(u) == len(name)}
        one_off = sorted((u for u, n in off.items() if n <= 1), key=lambda u: off[u])
        help_text = ("did you mean " + " or ".join(f"`{u}`" for u in one_off[:2]) + "?" if one_off else
                     did_you_mean(name, units) or "units: " + ", ".join(f"`{u}`" for u in units))
    return error("unknown-unit", f"`{name}` is not a unit", source.span(start, token.end_pos or start),
                 label="written right after a number", help=help_text)


def _statement_after_mesh(source: SourceFile, exc: UnexpectedInput) -> Diagnostic | None:
    """A misspelt statement keyword on the line after a `mesh`: the parser reads the word as
    the name of the mesh's transmission function (`g(v) = ...`) and fails at what follows,
    wanting `(`; the word is the slip (`analyse {`, `gaer c (...)`, `fixed a -> frame`)."""
    if not isinstance(exc, UnexpectedToken) or set(exc.accepts or ()) != {"LPAR"} \
            or exc.token.start_pos is None:
        return None
    line = source.text[:exc.token.start_pos].rsplit("\n", 1)[-1]
    found = re.fullmatch(r"(\s*)([A-Za-z_][A-Za-z0-9_]*)\s*", line)   # one word, first on its line
    if found is None:
        return None
    word = found.group(2)
    start = exc.token.start_pos - len(line) + len(found.group(1))
    span = source.span(start, start + len(word))
    keyword, help_text = _SYNONYMS.get(str(word), ("", ""))
    if keyword:
        return error("unknown-keyword", f"`{word}` is not a keyword; here the language says `{keyword}`",
                     span, label=f"write `{keyword}`", help=help_text)
    hint = did_you_mean(str(word), list(_statement_keywords()))
    if hint is None:
        return None
    return error("unknown-keyword", f"`{word}` is not a keyword", span,
                 label="a keyword is expected here", help=hint)


@lru_cache(maxsize=1)
def _statement_keywords() -> tuple[str, ...]:
    """The keywords a train's statement may start with (those the parser accepts there)."""
    try:
        parser().parse("train t {\n    ground frame\n    12")   # a number: no statement starts so
    except UnexpectedInput as exc:
        accepts = getattr(exc, "accepts", None) or getattr(exc, "allowed", None) or ()
    else:   # pragma: no cover - the probe never parses
        accepts = ()
    out = []
    for name in accepts:
        try:
            pattern = parser().get_terminal(name).pattern
        except KeyError:
            continue
        if pattern.type == "str" and pattern.value.isidentifier():
            out.append(pattern.value)
    return tuple(sorted(out))


def _syntax_diagnostic(source: SourceFile, exc: UnexpectedInput) -> Diagnostic:
    misspelt = (_synonym(source, exc) or _percent(source, exc) or _unknown_unit(source, exc)
                or _misspelt_keyword(source, exc) or _statement_after_mesh(source, exc))
    if misspelt is not None:
        return misspelt
    code = None if isinstance(exc, UnexpectedCharacters) else _match_known_bad(exc)
    if code == "unit-needs-no-space" and not _after_bare_number(source, exc):
        code = None   # `module 2mm` then a word on the next line: not a spaced unit
    pos = getattr(exc, "pos_in_stream", None)
    if isinstance(exc, UnexpectedToken):
        token = exc.token
        start = token.start_pos if token.start_pos is not None else len(source.text)
        end = token.end_pos if token.end_pos is not None else start
        found = _describe(token.type, str(token))
    elif isinstance(exc, UnexpectedEOF):
        start = end = len(source.text)
        found = "end of file"
    else:
        start = pos if pos is not None else 0
        end = start + 1
        found = f"`{source.text[start:end]}`" if start < len(source.text) else "end of file"
    span = source.span(start, end)
    at_end = isinstance(exc, UnexpectedEOF) or (isinstance(exc, UnexpectedToken) and exc.token.type == "$END")
    if code is None and at_end:   # whatever was being written, the file ended inside a block
        code = {"{": "missing-closing-brace", "(": "missing-closing-parenthesis"}.get(_unclosed(source.text) or "")
    opened = _unclosed_literal(source.text)
    if opened is not None:
        at, what = opened
        close = "`*/`" if what == "comment" else "a `\"` on the same line"
        return error(f"unclosed-{what}", f"this {what} is never closed",
                     source.span(at, at + (2 if what == "comment" else 1)),
                     label=f"the {what} starts here", help=f"close it with {close}")
    if isinstance(exc, UnexpectedCharacters) and code is None:
        char = source.text[start:start + 1]
        shown = f"`{char}`" if char.isprintable() and not char.isspace() and char != "\ufeff" else \
            f"U+{ord(char):04X} ({unicodedata.name(char, 'unnamed').lower()}), which does not show"
        return error("unexpected-character", f"unexpected character {shown}", span,
                     label="not part of the language",
                     help="remove it; comments start with `//`, strings use double quotes")
    if code is not None:
        for known, message, help_text, _ in _KNOWN_BAD:
            if known == code:
                return error(known, message, span, label=f"found {found}", help=help_text)
    expected = sorted(getattr(exc, "accepts", None) or getattr(exc, "expected", None) or [])
    shown = ", ".join(_pretty_terminal(e) for e in expected[:8])
    more = "" if len(expected) <= 8 else f" (and {len(expected) - 8} more)"
    return error("syntax-error", f"unexpected {found}", span, label="unexpected here",
                 help=f"expected one of: {shown}{more}" if shown else None)


def _after_bare_number(source: SourceFile, exc: UnexpectedInput) -> bool:
    """Whether the offending word follows a number without a unit on its own line (`2 mm`)."""
    token = getattr(exc, "token", None)
    if token is None or token.start_pos is None:
        return False
    line = source.text[:token.start_pos].rsplit("\n", 1)[-1].rstrip(" \t")
    return line[-1:].isdigit() or line.endswith(".")


def _unclosed_literal(text: str) -> tuple[int, str] | None:
    """(offset, "comment" or "string") of a `/*` with no `*/` after it, or of a `"` with no
    closing one on its line; past `//` comments and closed literals."""
    i = 0
    while i < len(text):
        if text.startswith("//", i):
            i = text.find("\n", i)
            if i < 0:
                return None
        elif text.startswith("/*", i):
            close = text.find("*/", i + 2)
            if close < 0:
                return i, "comment"
            i = close + 1
        elif text[i] == '"':
            j = i + 1
            while j < len(text) and text[j] not in '"\n':
                j += 2 if text[j] == "\\" else 1
            if j >= len(text) or text[j] == "\n":
                return i, "string"
            i = j
        i += 1
    return None


def _unclosed(text: str) -> str | None:
    """The innermost bracket left open at the end of the text, past `//` comments and strings."""
    stack: list[str] = []
    pairs = {"}": "{", ")": "(", "]": "["}
    i = 0
    while i < len(text):
        c = text[i]
        if text.startswith("//", i):
            i = text.find("\n", i)
            if i < 0:
                break
        elif c == '"':
            close = text.find('"', i + 1)
            i = len(text) if close < 0 else close
        elif c in "{([":
            stack.append(c)
        elif c in pairs and stack and stack[-1] == pairs[c]:
            stack.pop()
        i += 1
    return stack[-1] if stack else None


def _pretty_terminal(name: str) -> str:
    try:
        pattern = parser().get_terminal(name).pattern
    except KeyError:
        return name.lower()
    if pattern.type == "str":
        return f"`{pattern.value}`"
    return {"NAME": "a name", "NUMBER": "a number", "QUANTITY": "a quantity like `2mm`",
            "STRING": "a string", "COMPARE": "a comparison"}.get(name, name.lower())
