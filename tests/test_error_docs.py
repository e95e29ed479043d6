"""Every diagnostic code the compiler can emit is explained in docs/errors.md."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
_CALL = re.compile(r'\b(?:error|warning|note)\(\s*"([a-z][a-z0-9]*(?:-[a-z0-9]+)+|[a-z]+-?[a-z]*)"', re.S)
_KNOWN_BAD = re.compile(r'^\s*\("([a-z][a-z0-9-]+)",', re.M)


def emitted_codes() -> set[str]:
    codes: set[str] = set()
    for path in (ROOT / "gearlang").rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        codes.update(_CALL.findall(text))
        if path.name == "parser.py":
            codes.update(_KNOWN_BAD.findall(text))
    return codes


def test_every_code_is_documented() -> None:
    doc = (ROOT / "docs" / "errors.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"^#+ `([a-z0-9-]+)`", doc, re.M))
    missing = sorted(emitted_codes() - documented)
    assert not missing, f"codes without a section in docs/errors.md: {missing}"


def test_codes_are_kebab_case() -> None:
    for code in emitted_codes():
        assert re.fullmatch(r"[a-z][a-z0-9]*(-[a-z0-9]+)*", code), code


def _make_errors():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_errors", ROOT / "docs" / "make_errors.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


def test_errors_md_is_current() -> None:
    module = _make_errors()
    assert (ROOT / "docs" / "errors.md").read_text(encoding="utf-8") == module.build(), \
        "docs/errors.md is stale: run `python docs/make_errors.py`"


def _front_end_examples() -> list[tuple[str, str]]:
    """(code, gear text) of each front-end section of docs/errors.md that shows a case."""
    doc = (ROOT / "docs" / "errors.md").read_text(encoding="utf-8")
    front = doc[doc.index("\n## Front end"):doc.index("\n## ", doc.index("\n## Front end") + 1)]
    out = []
    for section in re.split(r"^### ", front, flags=re.M)[1:]:
        code = re.match(r"`([a-z0-9-]+)`", section)
        gear = re.search(r"^```gear\n(.*?)^```", section, re.S | re.M)
        if code and gear:
            out.append((code.group(1), gear.group(1)))
    return out


def test_front_end_examples_are_whole_cases_that_make_their_code() -> None:
    # A gear block shown for a front-end code is a UI case whole, not a cut-off start of
    # one, and compiling it (as tests/ui/ holds it, for its imports) makes that code.
    from gearlang.frontend import compile_text

    examples = _front_end_examples()
    assert len(examples) >= 60, len(examples)
    cases = {p.read_text(encoding="utf-8").rstrip() + "\n": p for p in (ROOT / "tests" / "ui").glob("*.gear")}
    for code, text in examples:
        assert text in cases, f"{code}: the example is not a whole tests/ui case"
        codes = {d.code for d in compile_text(text, str(cases[text]), folder=cases[text].parent).diagnostics}
        assert code in codes, (code, sorted(codes))


def test_a_case_too_long_to_show_is_said_to_be_cut() -> None:
    # With the cut-off lowered below the expression-too-deep case's length (`param a = (` 11,
    # 66 ones, 60 ` + ` within its six lines, 5 `\n    + ` between them, `)`: 293 characters),
    # its start is shown outside a gear block and marked cut, not passed off as code.
    module = _make_errors()
    module.LONGEST = 100
    section = dict(module.front_end_sections())["expression-too-deep"]
    assert "```gear" not in section
    assert "tests/ui/expression_too_deep.gear`, is 293 characters long" in section
    assert "[... cut]" in section
