"""Each analysis room's example in docs/errors/*.md still makes the diagnostic it shows.

A section's first ```gear block that is a whole file, followed by a ```text block that
opens with `severity[code]: message`, is run the way a user would run it (`check`; the
CAD codes through `codegen`, which refuses before any geometry; the search and states
codes through those commands), and the documented first line must be one the program
prints. The rooms' examples are hand-written, so a change to the analysis that moves a
figure or a message (or stops the example failing at all) shows here, not in a user's
copy-and-paste.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gearlang.cli import main

ROOT = Path(__file__).resolve().parent.parent
WHOLE_FILE = re.compile(r"^(train|param|import|component|tooth_system|series|//)\b")
FIRST_LINE = re.compile(r"^(error|warning|note)\[([a-z0-9-]+)\]: .*$", re.M)
BY_COMMAND = {"search": {"nothing-to-search", "objective-unavailable", "param-without-domain",
                         "search-too-large", "designs-denied"},
              "states": {"no-shift-elements"}}
"""Codes another command makes; the rest are `check`'s, and `cad-*` are `codegen`'s."""
OPTIONS = {"cad-too-large": ["--limit", "cad_faces=100"], "cad-pose-outside-travel": ["--at", "100deg"],
           "designs-denied": ["--deny", "warnings"]}
"""The options a section's text says its example runs with."""
NOT_RUN = {"symbolic-timeout": "its example runs out of 0.05 s of CPU: a clock, which no test reads "
                               "(tests/test_symbolic_limit.py drives the budget by a counter)",
           "drives-ignored": "documented as no longer raised"}


def _examples() -> list[tuple[str, str, str, str]]:
    """(room file, code, gear text, documented first line), one per section with an example."""
    out = []
    for room in sorted((ROOT / "docs" / "errors").glob("*.md")):
        for section in re.split(r"^## ", room.read_text(encoding="utf-8"), flags=re.M)[1:]:
            code = re.match(r"`([a-z0-9-]+)`", section)
            gear = re.search(r"^```gear\n(.*?)^```\n\s*```text\n(.*?)^```", section, re.S | re.M)
            if code is None or gear is None or not WHOLE_FILE.match(gear.group(1).lstrip()):
                continue
            shown = FIRST_LINE.search(gear.group(2))
            if shown is None or shown.group(2) != code.group(1):
                continue
            if code.group(1) not in NOT_RUN:
                out.append((room.name, code.group(1), gear.group(1), shown.group(0)))
    return out


EXAMPLES = _examples()


def test_the_rooms_have_examples_to_check() -> None:
    # every room but fmt's shows some; a parsing slip here would silently test nothing
    assert len(EXAMPLES) >= 80, len(EXAMPLES)
    assert {room for room, *_ in EXAMPLES} >= {"cad.md", "constraints.md", "geometry.md", "kinematics.md",
                                              "losses.md", "search.md", "worm.md"}


def _command(code: str, spec: Path, tmp_path: Path) -> list[str]:
    if code.startswith("cad-"):
        return ["codegen", str(spec), "-o", str(tmp_path / "model.py")] + OPTIONS.get(code, [])
    for command, codes in BY_COMMAND.items():
        if code in codes:
            return [command, str(spec)] + OPTIONS.get(code, [])
    return ["check", str(spec)] + OPTIONS.get(code, [])


@pytest.mark.parametrize("room, code, text, shown", EXAMPLES, ids=[f"{r}:{c}" for r, c, *_ in EXAMPLES])
def test_the_example_makes_the_diagnostic_it_shows(room: str, code: str, text: str, shown: str,
                                                   tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NO_COLOR", "1")
    monkeypatch.chdir(tmp_path)   # the examples' text names `t.gear`; imports are stdlib's
    spec = tmp_path / "t.gear"
    spec.write_text(text, encoding="utf-8")
    try:
        main(_command(code, spec, tmp_path))
    except SystemExit:
        pass
    captured = capsys.readouterr()
    printed = [m.group(0) for m in FIRST_LINE.finditer(captured.out + captured.err)]
    assert shown in printed, f"{room} `{code}`: shows\n  {shown}\nthe program prints\n  " + "\n  ".join(printed)
