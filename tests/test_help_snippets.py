"""Every code snippet a help line suggests is valid gearlang where the error was made.

The failing snippets of the suite (tests/ui/*.gear, the ```gear-error blocks of
docs/language.md, the ```gear blocks of docs/errors/*.md, the parser's known slips, and a
few here) are checked the way `gearlang check` checks them; each backticked suggestion in
a help line that is a statement (it starts with a statement keyword) must parse as a
statement: at the top level of a file, in a train, or, where the error is inside a gear's
or mesh's parentheses, as an attribute. A suggestion that starts with an `analyze` key
must parse inside an `analyze { }` block.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from lark import UnexpectedInput

from gearlang.analysis.api import analyze
from gearlang.diagnostics import Diagnostic, GearlangError
from gearlang.syntax import ast
from gearlang.syntax.parser import _KNOWN_BAD, parse, parser

ROOT = Path(__file__).resolve().parent.parent

TOP_KEYWORDS = {"import", "param", "series", "tooth_system", "component", "train"}
STATEMENT_KEYWORDS = TOP_KEYWORDS | {
    "module", "diametral_pitch", "pressure_angle", "face_width", "helix", "hand",
    "profile_shift", "backlash", "ground", "gear", "ring", "rack", "worm", "carrier", "shaft", "body",
    "revolute", "prismatic", "join", "mesh", "clutch", "brake", "states", "set", "port",
    "analyze", "require"}
ANALYZE_KEYS = {"input", "inputs", "output", "outputs", "held", "hold", "drive", "table",
                "tables", "state"}

# slips whose help lines once suggested code that does not parse (issue 11, item 14)
EXTRA = {
    "setting_without_unit": "train t {\n    module 2\n    ground frame\n"
                            "    gear a (teeth = 20); gear b (teeth = 40)\n"
                            "    revolute a, b -> frame\n    mesh a -- b\n}\n",
    "backlash_setting": "train t {\n    module 2mm\n    backlash 5\n    ground frame\n"
                        "    gear a (teeth = 20); gear b (teeth = 40)\n"
                        "    revolute a, b -> frame\n    mesh a -- b\n}\n",
    "hand_setting": "train t {\n    module 2mm\n    helix 20deg\n    hand sideways\n"
                    "    ground frame\n    gear a (teeth = 20); gear b (teeth = 40)\n"
                    "    revolute a, b -> frame\n    mesh a -- b\n}\n",
    "pitch_setting": "train t {\n    diametral_pitch 2mm\n    ground frame\n"
                     "    gear a (teeth = 20); gear b (teeth = 40)\n"
                     "    revolute a, b -> frame\n    mesh a -- b\n}\n",
    "missing_ground": "train t {\n    module 2mm\n    gear a (teeth = 20); gear b (teeth = 40)\n"
                      "    revolute a, b -> frame\n    mesh a -- b\n}\n",
    "series_not_imported": "param m in iso54_first\ntrain t {\n    ground frame\n"
                           "    gear a (teeth = 20, module = m)\n    revolute a -> frame\n}\n",
    "series_unknown": "param m in my_modules\ntrain t {\n    ground frame\n"
                      "    gear a (teeth = 20, module = m)\n    revolute a -> frame\n}\n",
}


def _fenced(path: Path, info: str) -> list[tuple[str, str]]:
    out, body, start = [], [], None
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if start is None and line.strip() == f"```{info}":
            start, body = number, []
        elif start is not None and line.strip() == "```":
            out.append((f"{path.name}:{start}", "\n".join(body) + "\n"))
            start = None
        elif start is not None:
            body.append(line)
    return out


def _cases() -> list[tuple[str, str, str | None]]:
    """(id, text, path or None) of every failing snippet."""
    cases: list[tuple[str, str, str | None]] = []
    for case in sorted((ROOT / "tests" / "ui").glob("*.gear")):
        cases.append((f"ui/{case.stem}", case.read_text(encoding="utf-8"), str(case)))
    cases += [(i, t, None) for i, t in _fenced(ROOT / "docs" / "language.md", "gear-error")]
    for room in sorted((ROOT / "docs" / "errors").glob("*.md")):
        cases += [(i, t, None) for i, t in _fenced(room, "gear") if "train" in t]
    for code, _, _, examples in _KNOWN_BAD:
        cases += [(f"known-bad/{code}/{n}", t, None) for n, t in enumerate(examples)]
    cases += [(f"extra/{k}", t, None) for k, t in EXTRA.items()]
    return cases


CASES = _cases()


def _diagnostics(text: str, path: str | None) -> list[Diagnostic]:
    """What `gearlang check` reports: the front end's diagnostics, then the analysis'."""
    try:
        result = analyze(path if path else text)
    except GearlangError as exc:
        return list(exc.diagnostics)
    return list(result.diagnostics)


def _parses(text: str) -> bool:
    try:
        parser().parse(text)
    except UnexpectedInput:
        return False
    return True


def _in_attributes(diagnostic: Diagnostic) -> bool:
    """Whether the diagnostic's place lies inside a gear's or mesh's attribute list."""
    span = diagnostic.span
    if span is None:
        return False
    try:
        tree = parse(span.source)
    except GearlangError:
        return False
    stack: list[object] = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Attr) and node.span.start <= span.start and span.end <= node.span.end:
            return True
        if isinstance(node, tuple):
            stack.extend(node)
        elif hasattr(node, "__dataclass_fields__") and not isinstance(node, (ast.Name, ast.Ref)):
            stack.extend(getattr(node, f) for f in node.__dataclass_fields__ if f != "span")
    return False


def suggestion_problem(snippet: str, in_attributes: bool) -> str | None:
    """Why a suggested snippet is not valid where it is suggested (None when it is)."""
    words = re.findall(r"[A-Za-z_]\w*", snippet)
    if not words or "..." in snippet:
        return None
    first = snippet.split()[0] if snippet.split() else ""
    if first in ANALYZE_KEYS and snippet.strip() != first:
        return None if _parses(f"train t {{ analyze {{ {snippet} }} }}") else "not an analyze item"
    if first not in STATEMENT_KEYWORDS or snippet.strip() == first or first in ANALYZE_KEYS:
        return None
    if _parses(snippet) or _parses(f"train t {{\n{snippet}\n}}"):
        return None
    if in_attributes and (_parses(f"train t {{ gear g ({snippet}) }}")
                          or _parses(f"train t {{ mesh a -- b ({snippet}) }}")):
        return None
    return "not a statement" + (" or an attribute" if in_attributes else "")


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_help_suggestions_parse_in_context(case: tuple[str, str, str | None]) -> None:
    _, text, path = case
    bad = []
    for diagnostic in _diagnostics(text, path):
        if not diagnostic.help:
            continue
        for before, snippet in re.findall(r"(\w*\s*)`([^`]+)`", diagnostic.help):
            # "the attribute `x = y`" says the snippet goes in an attribute list
            attribute = before.strip() == "attribute" or _in_attributes(diagnostic)
            problem = suggestion_problem(snippet, attribute)
            if problem:
                bad.append(f"{diagnostic.code}: `{snippet}` is {problem} (help: {diagnostic.help})")
    assert not bad, "\n".join(bad)


def test_the_checker_catches_what_it_should() -> None:
    """The checker itself: an attribute offered as a statement, and garbage, are caught."""
    assert suggestion_problem("module = 2mm", in_attributes=False)
    assert suggestion_problem("module = 2mm", in_attributes=True) is None
    assert suggestion_problem("module 2mm", in_attributes=False) is None
    assert suggestion_problem("revolute a b", in_attributes=False)
    assert suggestion_problem("held ring", in_attributes=False) is None
    assert suggestion_problem("input -> a", in_attributes=False)
    assert suggestion_problem("ground frame", in_attributes=False) is None


def test_missing_ground_suggests_a_ground() -> None:
    """A joint to an undeclared body in a train without `ground` suggests `ground NAME`,
    not a gear of that name (issue 11, item 14)."""
    diagnostics = _diagnostics(EXTRA["missing_ground"], None)
    unknown = [d for d in diagnostics if d.code == "unknown-name"]
    assert unknown and "`ground frame`" in (unknown[0].help or ""), [d.help for d in diagnostics]
    assert "gear frame" not in (unknown[0].help or "")
