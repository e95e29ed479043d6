"""The contextual lexer's shared scanner (gearlang.syntax.lexing): the parser states answer
from the root lexer's scanner, and every parse, token and syntax error is exactly lark's own.

Compared with a second parser loaded from the same tables and left as lark makes it, on
every example and stdlib file and on seeded random edits of them (characters deleted,
doubled or replaced, so that most of them fail somewhere in the middle), token by token
with positions, and error by error with the parser state and the expected terminals.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from lark import Token, UnexpectedInput

from gearlang._paths import grammar_file
from gearlang.syntax import lexing
from gearlang.syntax import parser as gp

ROOT = Path(__file__).resolve().parent.parent
GRAMMAR = grammar_file().read_text(encoding="utf-8")
SAMPLES = sorted((ROOT / "examples").rglob("*.gear")) + sorted((ROOT / "stdlib").rglob("*.gear"))


@pytest.fixture(scope="module")
def parsers(tmp_path_factory: pytest.TempPathFactory) -> tuple[object, object]:
    """(lark's own, the shared one): two parsers loaded from the same saved tables."""
    folder = tmp_path_factory.mktemp("tables")
    gp.build_parser(GRAMMAR, folder)
    plain, shared = gp.build_parser(GRAMMAR, folder), gp.build_parser(GRAMMAR, folder)
    assert lexing.share_scanners(shared) > 50
    return plain, shared


def _outcome(parser, text: str) -> tuple:
    """Every token of the parse with its type and place, or the syntax error in full."""
    try:
        tree = parser.parse(text)
    except UnexpectedInput as exc:
        token = getattr(exc, "token", None)
        state = getattr(exc, "state", None)
        return ("error", type(exc).__name__, getattr(exc, "pos_in_stream", None),
                None if token is None else (token.type, str(token), token.start_pos),
                sorted(getattr(exc, "accepts", None) or ()), sorted(getattr(exc, "expected", None) or ()),
                sorted(getattr(exc, "allowed", None) or ()),
                None if state is None else state.position)
    return ("tree", tree, [(t.type, str(t), t.start_pos, t.end_pos, t.line, t.column)
                           for t in tree.scan_values(lambda v: isinstance(v, Token))])


def _edits(text: str, rng: random.Random, count: int) -> list[str]:
    out = []
    for _ in range(count):
        at = rng.randrange(len(text))
        kind = rng.choice(("delete", "double", "replace"))
        if kind == "delete":
            out.append(text[:at] + text[at + 1:])
        elif kind == "double":
            out.append(text[:at + 1] + text[at:])
        else:
            out.append(text[:at] + rng.choice("(){}=,:;-+*/<>.0123456789 \n\"xyz_@#") + text[at + 1:])
    return out


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.name)
def test_every_sample_lexes_as_lark_does(path: Path, parsers: tuple[object, object]) -> None:
    plain, shared = parsers
    text = path.read_text(encoding="utf-8")
    assert _outcome(shared, text) == _outcome(plain, text)


def test_random_edits_parse_and_fail_as_lark_does(parsers: tuple[object, object]) -> None:
    plain, shared = parsers
    rng = random.Random(12)
    texts = [(ROOT / "examples" / "seed" / "planetary.gear").read_text(encoding="utf-8"),
             (ROOT / "examples" / "simpson_3speed.gear").read_text(encoding="utf-8")]
    failed = 0
    for text in texts:
        for edited in _edits(text, rng, 20) + [bad for *_, examples in gp._KNOWN_BAD for bad in examples]:
            expected = _outcome(plain, edited)
            assert _outcome(shared, edited) == expected, edited
            failed += expected[0] == "error"
    assert failed > 30   # the edits do reach the error paths


def test_a_parse_compiles_few_scanners(tmp_path: Path) -> None:
    """lark compiles one scanner per parser state it lexes in; shared, the states answer
    from the root's, and only a state whose own answer differs compiles one."""
    gp.build_parser(GRAMMAR, tmp_path)
    plain, shared = gp.build_parser(GRAMMAR, tmp_path), gp.build_parser(GRAMMAR, tmp_path)
    lexing.share_scanners(shared)
    text = (ROOT / "examples" / "zf_8hp.gear").read_text(encoding="utf-8")

    def compiled(parser) -> int:
        contextual = parser.parser.lexer.lexer
        return sum(1 for each in {id(x): x for x in contextual.lexers.values()}.values()
                   if each._scanner is not None)

    plain.parse(text)
    shared.parse(text)
    assert compiled(plain) > 30
    assert compiled(shared) <= 3
