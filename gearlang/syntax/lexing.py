"""One scanner for every parser state: lark's contextual lexer without a regular expression
compiled per state.

lark gives each LALR state a lexer of the terminals that state accepts and compiles, the
first time the state lexes, the union of their patterns and the union of the keywords its
NAME can turn into: about 270 compilations in a cold `check` of a 70-line spec, each
process. Every state's terminals are sorted by the same key as the root lexer's (all the
terminals), and a union of patterns matches its first alternative that matches; so where
the root's scanner finds a terminal the state scans too, the state's own scanner would find
that terminal with the same text. Only otherwise (a terminal the state does not scan, or
no match: a syntax error) is the state's own scanner compiled and asked, as lark does.
"""

from __future__ import annotations

from typing import Any, Callable

from lark.lexer import BasicLexer, ContextualLexer, PatternRE, PatternStr, Token

__all__ = ["share_scanners"]


class _Keywords:
    """A NAME that is one of a state's keywords becomes that keyword (lark's UnlessCallback,
    for literal keywords: a dict lookup instead of a compiled union)."""

    def __init__(self, types: dict[str, str]) -> None:
        self.types = types

    def __call__(self, token: Token) -> Token:
        kind = self.types.get(token.value)
        if kind is not None:
            token.type = kind
        return token


def _scanned(lexer: BasicLexer) -> tuple[list[Any], dict[str, Callable[[Token], Token]]] | None:
    """The terminals `lexer`'s scanner would hold and its keyword callbacks, as lark's
    `_create_unless` makes them, without compiling anything; None when a keyword has flags
    (a case-insensitive one is not a plain lookup)."""
    strings = [t for t in lexer.terminals if isinstance(t.pattern, PatternStr)]
    embedded: set[str] = set()
    callbacks: dict[str, Callable[[Token], Token]] = {}   # lark's BasicLexer.callback
    for retok in (t for t in lexer.terminals if isinstance(t.pattern, PatternRE)):
        types: dict[str, str] = {}
        regexp = retok.pattern.to_regexp()
        for strtok in strings:
            if strtok.priority != retok.priority:
                continue
            value = strtok.pattern.value
            found = lexer.re.match(regexp, value, lexer.g_regex_flags)
            if found is None or found.group(0) != value:
                continue
            if strtok.pattern.flags:
                return None
            types.setdefault(value, strtok.name)
            if set(strtok.pattern.flags) <= set(retok.pattern.flags):
                embedded.add(strtok.name)
        if types:
            callbacks[retok.name] = _Keywords(types)
    return [t for t in lexer.terminals if t.name not in embedded], callbacks


def _shared_match(root: BasicLexer, lexer: BasicLexer, scanned: frozenset[str]
                  ) -> Callable[[Any, int], Any]:
    own = BasicLexer.match.__get__(lexer)

    def match(text: Any, pos: int) -> Any:
        found = root.match(text, pos)
        if found is not None and found[1] in scanned:
            return found
        return own(text, pos)   # compiles this state's own scanner on first use, as lark does

    return match


def share_scanners(parser: Any) -> int:
    """Make the states of `parser`'s contextual lexer (a lark.Lark) answer from the root
    lexer's scanner where that gives their own answer (the module docstring); the number
    of states' lexers that now share it. 0, and lark left as it is, when the lexer is not
    lark's contextual one or its lexers are not as this module knows them."""
    lexer = getattr(getattr(parser, "parser", None), "lexer", None)
    lexer = getattr(lexer, "lexer", lexer)   # under the PostLexConnector of the post-lexer
    if not isinstance(lexer, ContextualLexer):
        return 0
    root = lexer.root_lexer
    needed = ("terminals", "user_callbacks", "_scanner", "re", "g_regex_flags")
    unique = {id(each): each for each in lexer.lexers.values()}.values()
    lexers = [each for each in unique if isinstance(each, BasicLexer)]
    if not isinstance(root, BasicLexer) or len(lexers) < len(unique) or not all(
            all(hasattr(each, n) for n in needed) for each in [root, *lexers]):
        return 0
    if root.user_callbacks or root._scanner is not None:
        return 0
    own_root = _scanned(root)
    if own_root is None:
        return 0
    root_names = {t.name for t in own_root[0]}
    shared = 0
    for each in lexers:
        if each._scanner is not None or each.user_callbacks:
            continue
        scanned = _scanned(each)
        if scanned is None:
            continue
        names = frozenset(t.name for t in scanned[0])
        if not names <= root_names:
            continue
        each.callback = scanned[1]
        each.match = _shared_match(root, each, names)   # type: ignore[method-assign]
        shared += 1
    return shared
