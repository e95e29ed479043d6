"""`gearlang fmt`: the canonical layout keeps every comment and the AST, and is idempotent.

Checked on every example, stdlib file and documentation snippet, on generated specs with
comments put between random tokens, and on random sentences of the grammar; the layout
rules themselves on hand-written cases (what docs/language.md, "Layout", promises).
"""

from __future__ import annotations

import os
import re
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from gearlang.diagnostics import GearlangError
from gearlang.source import SourceFile
from gearlang.syntax.format import _leaves, _parser, format_source, strip_spans
from gearlang.syntax.parser import parse
from tests.fuzz.generators import any_train, grammar_sentences

ROOT = Path(__file__).resolve().parent.parent
_COMMENT = re.compile(r'"(?:[^"\\\n]|\\.)*"|(//[^\n]*|/\*(?:.|\n)*?\*/)')


def comments(text: str) -> list[str]:
    """Every comment of a valid spec, found independently of the formatter (strings skipped)."""
    return [m.group(1).rstrip() if m.group(1).startswith("//") else m.group(1)
            for m in _COMMENT.finditer(text) if m.group(1)]


def ast_of(text: str) -> object:
    return strip_spans(parse(SourceFile.from_text(text)))


def assert_formats_well(text: str) -> str:
    out = format_source(text)
    assert ast_of(out) == ast_of(text)
    assert comments(out) == comments(SourceFile.from_text(text.replace("\r\n", "\n")).text)   # line ends as read
    assert format_source(out) == out, "formatting twice differs from once"
    assert out == "" or out.endswith("\n") and not out.endswith("\n\n")
    assert all(line == line.rstrip() or "/*" in out for line in out.split("\n"))
    return out


def _corpus() -> list[tuple[str, str]]:
    files = sorted([*ROOT.glob("examples/**/*.gear"), *ROOT.glob("stdlib/**/*.gear")])
    out = [(str(p.relative_to(ROOT)), p.read_text(encoding="utf-8")) for p in files]
    for doc in ("docs/language.md", "README.md"):
        blocks = re.findall(r"```gear\n(.*?)```", (ROOT / doc).read_text(encoding="utf-8"), re.S)
        out += [(f"{doc}[{i}]", block) for i, block in enumerate(blocks)]
    return out


@pytest.mark.parametrize("name,text", _corpus(), ids=[n for n, _ in _corpus()])
def test_every_example_stdlib_file_and_doc_snippet(name: str, text: str) -> None:
    assert_formats_well(text)


SHIPPED = [(n, t) for n, t in _corpus() if n.endswith(".gear")]


@pytest.mark.parametrize("name,text", SHIPPED, ids=[n for n, _ in SHIPPED])
def test_every_shipped_file_is_in_the_canonical_layout(name: str, text: str) -> None:
    """`gearlang --help` offers `fmt --check examples/`: the project's own files pass it."""
    assert format_source(text) == text, f"run `gearlang fmt {name}`"


CASES = [
    ("spaces around `=`, `->`, `--`, `+`, `-`; none around `*`, `/`, `^`; `;` splits lines",
     'param a=-(1+2)*3/4^-2 "x"\n'
     'train t{gear a(teeth=20,module=2mm);gear b(teeth=40) ;mesh a--b\n'
     'revolute a,b->frame at(1mm,2mm)}',
     'param a = -(1 + 2)*3/4^-2 "x"\n\n'
     'train t {\n    gear a (teeth = 20, module = 2mm)\n    gear b (teeth = 40)\n'
     '    mesh a -- b\n    revolute a, b -> frame at (1mm, 2mm)\n}\n'),
    ("spaces that keep tokens apart: `10 / in` is not the quantity `10/in`, `- -a` not `--a`",
     "param b = - -a\nparam c = 10 / in\nparam d = 40N * m\nparam e = 10/in\n",
     "param b = - -a\nparam c = 10 / in\nparam d = 40N * m\nparam e = 10/in\n"),
    ("columns of a kind aligned, trailing comments lined up; a blank line ends a run",
     "train t {\n  module 2mm\n  face_width 20mm\n\n  ground frame\n"
     "  gear sun (teeth = 30) // two\n  carrier arm\n  ring annulus (teeth = 72)   // five\n"
     "  analyze { inputs sun, arm\n outputs annulus\n tables speed }\n}\n",
     "train t {\n    module     2mm\n    face_width 20mm\n\n    ground  frame\n"
     "    gear    sun     (teeth = 30)  // two\n    carrier arm\n"
     "    ring    annulus (teeth = 72)  // five\n"
     "    analyze {\n        inputs  sun, arm\n        outputs annulus\n        tables  speed\n"
     "    }\n}\n"),
    ("a short name beside a long call stays unpadded; similar ones align",
     "train t {\n require mobility == 1\n require ratio(input -> output, held = [ring_gear]) == 1/2\n"
     " clutch C1 : a -- b\n brake B12 : c\n}\n",
     "train t {\n    require mobility == 1\n"
     "    require ratio(input -> output, held = [ring_gear]) == 1/2\n"
     "    clutch C1  : a -- b\n    brake  B12 : c\n}\n"),
    ("a comment inside a statement breaks its list one item per line; others stay put",
     "train t {\n    gear a (teeth = 3, // three\n            module = 2mm)\n"
     "    /* own */ gear b (teeth = 4) /* trailing */ // and more\n\n\n\n    mesh a -- b\n}\n",
     "train t {\n    gear a (\n        teeth = 3,  // three\n        module = 2mm\n    )\n"
     "    /* own */\n    gear b (teeth = 4)  /* trailing */ // and more\n\n    mesh a -- b\n}\n"),
    ("a one-line block written on one line stays so; written over lines, or too long, expands",
     "train t { analyze { input a output b }\n states { a : C1; b : C2 } }\n"
     "train u { states {\n a : C1 } body minute_wheel { gear wheel (teeth = 30, profile_shift = "
     "-0.45); gear pinion (teeth = 8, profile_shift = 0.55) } }\n",
     "train t {\n    analyze { input a  output b }\n    states { a : C1; b : C2 }\n}\n\n"
     "train u {\n    states {\n        a : C1\n    }\n    body minute_wheel {\n"
     "        gear wheel  (teeth = 30, profile_shift = -0.45)\n"
     "        gear pinion (teeth = 8, profile_shift = 0.55)\n    }\n}\n"),
    ("a header longer than the width breaks its parameter list; a comment above a block stays",
     'param x = 1\n// the component\ncomponent planetary_set(sun_teeth "sun teeth", '
     'ring_teeth "ring teeth", planets = 3 "planets, evenly spaced") {\nport sun\n}\ntrain t {}\n',
     'param x = 1\n\n// the component\ncomponent planetary_set(\n    sun_teeth "sun teeth",\n'
     '    ring_teeth "ring teeth",\n    planets = 3 "planets, evenly spaced"\n) {\n    port sun\n}\n\n'
     'train t {}\n'),
    ("a state's label and its elements make one line; numbered, empty and `states all` too",
     "train t {\n states { neutral : ; 1: C1, B2\n R : C2\n first : C1\n }\n"
     " analyze { input a output b states all }\n analyze {states 1, R}\n}\n",
     "train t {\n    states {\n        neutral :\n        1       : C1, B2\n"
     "        R       : C2\n        first   : C1\n    }\n"
     "    analyze { input a  output b  states all }\n    analyze { states 1, R }\n}\n"),
    ("CRLF line ends become LF; an empty block is `{}`",
     "train t {\r\n}\r\n", "train t {}\n"),
]


@pytest.mark.parametrize("what,text,expected", CASES, ids=[c[0][:40] for c in CASES])
def test_layout_rules(what: str, text: str, expected: str) -> None:
    assert assert_formats_well(text) == expected


@st.composite
def commented_spec(draw: st.DrawFn) -> str:
    """A generated spec with comments and blank lines put between random tokens."""
    text = draw(any_train()).text
    edges = sorted({tok.end_pos for tok, _ in _leaves(_parser().parse(text))})
    picks = draw(st.lists(st.sampled_from(edges), max_size=8, unique=True))
    for at in sorted(picks, reverse=True):
        note = draw(st.sampled_from(("// c{}\n", " /* c{} */ ", "\n/* c{}\n   more */\n",
                                     "\n\n\n", "\n// c{}\n\n")))
        text = text[:at] + " " + note.format(at) + text[at:]
    return text


@settings(max_examples=int(os.environ.get("GEARLANG_FUZZ_EXAMPLES", 60)), deadline=None)
@given(commented_spec())
def test_generated_specs_with_comments(text: str) -> None:
    assert_formats_well(text)


@settings(max_examples=int(os.environ.get("GEARLANG_FUZZ_EXAMPLES", 40)), deadline=None)
@given(grammar_sentences())
def test_random_grammar_sentences(text: str) -> None:
    try:
        parse(SourceFile.from_text(text))
    except (GearlangError, RecursionError):
        return          # tokens drawn glued together: not a spec (tests/fuzz covers those)
    assert_formats_well(text)


def test_a_syntax_error_is_the_parsers_diagnostic() -> None:
    with pytest.raises(GearlangError) as caught:
        format_source("train t { mesh a b }", "bad.gear")
    assert [d.code for d in caught.value.diagnostics] == ["mesh-needs-dashes"]


# ---------------------------------------------------------------- the command

def gearlang(*args: str, cwd: Path, stdin: str = "") -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT), NO_COLOR="1")
    return subprocess.run([sys.executable, "-m", "gearlang", *args], input=stdin, text=True,
                          capture_output=True, cwd=cwd, env=env, timeout=120)


MESSY = "train t{ground f;gear a(teeth=20) // the pinion\n}\n"
TIDY = "train t {\n    ground f\n    gear   a (teeth = 20)  // the pinion\n}\n"


def test_fmt_rewrites_in_place_and_check_lists_what_would_change(tmp_path: Path) -> None:
    spec, clean = tmp_path / "a.gear", tmp_path / "b.gear"
    spec.write_text(MESSY)
    clean.write_text(TIDY)
    spec.chmod(0o640)
    checked = gearlang("fmt", "--check", ".", cwd=tmp_path)
    assert checked.returncode == 1, checked.stderr
    assert checked.stdout.splitlines() == [f"would reformat {spec.name}"]
    assert spec.read_text() == MESSY
    done = gearlang("fmt", "a.gear", "b.gear", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert spec.read_text() == TIDY and clean.read_text() == TIDY
    assert stat.S_IMODE(spec.stat().st_mode) == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gear", "b.gear"]   # no temp left
    again = gearlang("fmt", "--check", "a.gear", "b.gear", cwd=tmp_path)
    assert again.returncode == 0 and again.stdout == ""


def test_fmt_reads_standard_input(tmp_path: Path) -> None:
    done = gearlang("fmt", "-", cwd=tmp_path, stdin=MESSY)
    assert done.returncode == 0 and done.stdout == TIDY


def test_fmt_leaves_a_file_with_errors_alone(tmp_path: Path) -> None:
    (tmp_path / "bad.gear").write_text("train t {\n    mesh a b\n}\n")
    done = gearlang("fmt", "bad.gear", "missing.gear", cwd=tmp_path)
    assert done.returncode == 1
    assert "error[mesh-needs-dashes]" in done.stderr and "bad.gear:2:12" in done.stderr
    assert "error[file-not-found]" in done.stderr and "Traceback" not in done.stderr
    assert (tmp_path / "bad.gear").read_text() == "train t {\n    mesh a b\n}\n"


def test_fmt_reports_a_file_it_cannot_write(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    from gearlang import cli
    from gearlang.commands import fmt

    spec = tmp_path / "a.gear"
    spec.write_text(MESSY)

    def refuse(src: str, dst: object) -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(fmt.atomic.os, "replace", refuse)
    assert cli.main(["fmt", "--color", "never", str(spec)]) == 1
    err = capsys.readouterr().err
    assert "error[cannot-write-file]" in err and "Permission denied" in err
    assert spec.read_text() == MESSY
    assert [p.name for p in tmp_path.iterdir()] == ["a.gear"]   # the temporary file is gone


def test_fmt_leaves_a_read_only_file_and_writes_through_a_link(tmp_path: Path) -> None:
    """A file its owner made read-only is refused (root could rename over it); a link to a
    spec is followed: its target is rewritten and the link stays a link."""
    locked, target, link = tmp_path / "ro.gear", tmp_path / "t.gear", tmp_path / "link.gear"
    locked.write_text(MESSY)
    locked.chmod(0o444)
    target.write_text(MESSY)
    link.symlink_to(target.name)
    done = gearlang("fmt", "ro.gear", "link.gear", cwd=tmp_path)
    assert done.returncode == 1
    assert "cannot rewrite `ro.gear`: the file is read-only" in done.stderr
    assert locked.read_text() == MESSY and stat.S_IMODE(locked.stat().st_mode) == 0o444
    assert link.is_symlink() and target.read_text() == TIDY


def test_the_layout_example_of_the_language_reference() -> None:
    doc = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
    section = doc.split("## Layout (`gearlang fmt`)", 1)[1].split("\n## ", 1)[0]
    before, after = re.findall(r"```gear\n(.*?)```", section, re.S)[:2]
    assert format_source(before) == after


def test_deep_nesting_formats_or_is_a_diagnostic() -> None:
    deep = "param a = " + "(" * 3000 + "1" + ")" * 3000 + "\n"
    assert format_source(deep) == deep            # the parser takes it: so does the formatter
    with pytest.raises(GearlangError) as caught:
        format_source("param a = " + "-" * 1000 + "1\n")
    assert [d.code for d in caught.value.diagnostics] == ["nesting-too-deep"]


@pytest.mark.parametrize("name", ["examples/seed/three_link.gear", "examples/seed/compound_idler.gear",
                                  "examples/planetary_search.gear"])
def test_formatting_changes_no_report(name: str, tmp_path: Path) -> None:
    """The JSON report of a formatted spec is the original's: `fmt`'s alignment padding in a
    `require` or an objective once reached the reports' requirement text."""
    import json

    from gearlang.analysis.api import analyze
    from gearlang.report import report

    text = (ROOT / name).read_text(encoding="utf-8")
    formatted = format_source(text)
    before, after = (json.loads(report(analyze(t), "json", "spec.gear")) for t in (text, formatted))
    assert after == before


def test_classic_mac_line_ends_format_as_lines() -> None:
    """A lone CR is a line break (gearlang.source); the formatter read the raw text, where
    `//\\r` ran on, and crashed on `import//\\rA` (found by test_random_grammar_sentences)."""
    assert format_source("// pair\rtrain t {\r    ground f\r}\r") == "// pair\ntrain t {\n    ground f\n}\n"
    assert "A" in format_source("import//\rA")
