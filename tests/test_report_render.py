"""The renderers: every format well formed, and showing the numbers of the analysis.

The fixture is the hand-derived planetary of tests/report_golden.py (N_s = 24, N_r = 56,
annulus held: g = N_s/(N_s + N_r) = 3/10 by hand), so a renderer that drops, rounds or
re-derives a number is caught without trusting the kinematics code.
"""

from __future__ import annotations

import re
from pathlib import Path
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

import pytest
import sympy

from gearlang.report.assemble import derivations
from gearlang.report.derivation import Derivation, Section
from gearlang.report.render.html import render_html
from gearlang.report.render.latex import escape, render_latex
from gearlang.report.render.md import render_md
from gearlang.report.render.text import render_rich, render_text
from report_golden import check_golden, planetary

MML = "{http://www.w3.org/1998/Math/MathML}"


@pytest.fixture(scope="module")
def result():
    return planetary()


@pytest.fixture(scope="module")
def derivation(result) -> Derivation:
    return derivations(result, "planetary.gear")[0]


def test_every_section_with_data_is_present_and_in_order(derivation):
    keys = [s.key for s in derivation.sections]
    assert keys == ["conventions", "graph", "mobility", "closure", "solution", "ratios",
                    "speed-table", "torques", "pitch-points", "instant-centers", "states",
                    "drives", "datasheet", "notes"]


def test_absent_data_gives_no_section(result):
    ta = result.trains[0]
    bare = type(ta)(ta.train, ta.bodies, None, ta.mobility, ta.relations, ta.independent,
                    ta.speeds)
    keys = [s.key for s in derivations(type(result)(None, [bare], []), "f.gear")[0].sections]
    assert "ratios" not in keys and "torques" not in keys and "pairs" not in keys
    assert "speed-table" not in keys and "drives" not in keys


def test_sign_convention_is_stated_once(derivation):
    text = render_text(derivation)
    assert text.count("g = w_out/w_in (Eq. 1.1), negative for a reversal") == 1


def test_text_shows_the_hand_derived_ratio(derivation, result):
    text = render_text(derivation)
    r = result.trains[0].ratios[0]
    assert r.g == sympy.Rational(24, 24 + 56)        # by hand, N_s/(N_s + N_r)
    assert re.search(r"\|\s*3/10\s*\|\s*0\.3\s*\|", text)
    assert re.search(r"\|\s*10/3\s*\|\s*3\.33333\s*\|", text)
    flat = " ".join(text.split())
    assert "= 3(5 - 6 - 1) + 8 = 2." in flat         # Grübler with the numbers substituted
    assert "(Eq. 1.23c)" in text and "(Eq. 1.2)" in text


def test_text_drives_are_in_rpm(derivation):
    text = render_text(derivation)
    # sun 50*pi rad/s = 1500 rpm; arm 3/10 of it = 450 rpm; planet -1125 rpm (by hand:
    # w_p = w_a - (N_s/N_p)(w_s - w_a) = 450 - 1.5*1050)
    for body, rpm in (("sun", "1500"), ("arm", "450"), ("planet", "-1125")):
        assert re.search(rf"`{body}`\s*\|\s*{rpm}\s*\|", text)


def test_rich_output_has_the_same_numbers(derivation):
    coloured = render_rich(derivation)
    plain = re.sub(r"\x1b\[[0-9;]*m", "", coloured)
    assert "\x1b[" in coloured
    assert "3/10" in plain and "3.33333" in plain and "1500" in plain


def _check_latex_balanced(source: str) -> None:
    stack = []
    for match in re.finditer(r"\\(begin|end)\{([^}]*)\}", source):
        if match.group(1) == "begin":
            stack.append(match.group(2))
        else:
            assert stack and stack.pop() == match.group(2), f"unbalanced \\end{{{match.group(2)}}}"
    assert not stack, f"unclosed environments {stack}"
    depth = 0
    for char in re.sub(r"\\[{}\\]", "", source):
        depth += {"{": 1, "}": -1}.get(char, 0)
        assert depth >= 0, "a } closes nothing"
    assert depth == 0, "unclosed {"
    dollars = re.sub(r"\\\$", "", source).count("$")
    assert dollars % 2 == 0, "unbalanced inline math"


def test_latex_is_a_complete_balanced_document(derivation):
    source = render_latex(derivation)
    assert source.startswith(r"\documentclass")
    assert r"\usepackage{amsmath}" in source and source.rstrip().endswith(r"\end{document}")
    _check_latex_balanced(source)
    assert r"\frac{3}{10}" in source and r"\frac{10}{3}" in source
    assert r"\omega_{\mathrm{annulus}}" in source
    assert "\\tag*{Eq. 1.23c}" in source


def test_latex_escapes_user_text():
    assert escape("50% & `a_b` {x} ω") == r"50\% \& \texttt{a\_\allowbreak{}b} \{x\} $\omega$"
    d = Derivation("t `a_b` # $")
    d.add(Section("s_1 & 2").prose("~ ^ \\ <>"))
    _check_latex_balanced(render_latex(d))


def test_latex_compiles_when_pdflatex_is_installed(derivation, tmp_path):
    import subprocess

    from report_checks import pdflatex

    if pdflatex() is None:
        pytest.skip("pdflatex is not installed (the source is checked for balance instead)")
    (tmp_path / "r.tex").write_text(render_latex(derivation), encoding="utf-8")
    run = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "r.tex"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout[-2000:]


class _Balance(HTMLParser):
    VOID = {"meta", "br", "hr", "img", "input", "link"}

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str] = []
        self.tags: set[str] = set()

    def handle_starttag(self, tag, attrs):
        self.tags.add(tag)
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.tags.add(tag)

    def handle_endtag(self, tag):
        assert self.stack and self.stack.pop() == tag, f"</{tag}> closes the wrong element"


def test_html_is_well_formed_and_self_contained(derivation):
    page = render_html(derivation)
    root = ET.fromstring(page)            # well-formed XML, DOCTYPE and all
    assert root.tag == "html"
    parser = _Balance()
    parser.feed(page)
    parser.close()
    assert not parser.stack
    assert not parser.tags & {"script", "link", "img", "iframe"}
    assert not re.search(r"src\s*=", page)
    links = re.findall(r'href="([^"]*)"', page)
    assert links and all(link.startswith("#") for link in links)       # in-page only
    assert {link[1:] for link in links} <= set(re.findall(r'id="([^"]*)"', page))
    assert "http" not in page.replace('xmlns="http://www.w3.org/1998/Math/MathML"', "")
    maths = root.findall(f".//{MML}math")
    assert len(maths) > 10


def test_html_math_carries_the_numbers(derivation):
    root = ET.fromstring(render_html(derivation))
    fractions = {tuple(n.text for n in frac) for frac in root.iter(f"{MML}mfrac")}
    assert ("3", "10") in fractions and ("10", "3") in fractions
    subscripts = {sub[1].text for sub in root.iter(f"{MML}msub") if sub[0].text == "ω"}
    assert {"sun", "arm", "planet", "annulus"} <= subscripts


def test_markdown_tables_are_rectangular_and_math_is_latex(derivation):
    md = render_md(derivation)
    lines = md.splitlines()
    for index, line in enumerate(lines):
        if line.startswith("|---"):
            width = lines[index - 1].count(" | ")
            row = index + 1
            while row < len(lines) and lines[row].startswith("| "):
                assert lines[row].replace(r"\|", "").count(" | ") == width, lines[row]
                row += 1
    assert r"$\frac{3}{10}$" in md and "| 0.3 |" in md
    assert md.count("$") % 2 == 0


@pytest.mark.parametrize("fmt,render", [("txt", render_text), ("md", render_md),
                                        ("tex", render_latex), ("html", render_html)])
def test_golden_planetary_fixture(derivation, fmt, render, request):
    text = render(derivation)
    if fmt == "html":   # the diagrams' SVG is matplotlib's drawing, which changes with its
        # version: the golden keeps the page and each figure's caption, tests/test_diagrams.py
        # checks the numbers the figures are drawn from
        text = re.sub(r"<svg\b.*?</svg>", "<svg/>", text, flags=re.S)
    check_golden(f"planetary_fixture.{fmt}", text, request.config)


def test_report_facade_gives_every_format(result):
    from gearlang.report import FORMATS, report

    for fmt in FORMATS:
        assert "3/10" in report(result, fmt, "planetary.gear").replace(r"\frac{3}{10}", "3/10") \
            or "<mfrac><mn>3</mn><mn>10</mn></mfrac>" in report(result, fmt)
    with pytest.raises(ValueError):
        report(result, "pdf")


def test_a_markdown_title_escapes_the_file_name() -> None:
    """Markdown passes raw HTML through: a spec saved as `we&ird <n>.gear` would lose `<n>`
    in a rendered title; outside its code spans the title is escaped, inside them kept."""
    from gearlang.report.render.md import _plain

    assert _plain("Train `a<b>` (we&ird <n>.gear)") == "Train `a<b>` (we&amp;ird &lt;n&gt;.gear)"



ROOT = Path(__file__).resolve().parent.parent
_RULE = re.compile(r"(?<!\\)\|")
"""A column rule of the text report: a `|` not escaped as `\\|`."""


def _text_tables(text: str) -> list[list[list[str]]]:
    """Each table of a text report as its lines' cells (the header first), split at the
    unescaped rules and unescaped; the rule under the header left out."""
    tables: list[list[list[str]]] = []
    inside = False
    for line in text.splitlines():
        if not line.startswith("  |"):
            inside = False
            continue
        if not inside:
            tables.append([])
            inside = True
        if line.startswith("  |-"):
            continue
        cells = _RULE.split(line)
        assert cells[0] == "  " and cells[-1] == "", line
        tables[-1].append([c.strip().replace(r"\|", "|") for c in cells[1:-1]])
    return tables


def test_a_bar_in_a_text_table_cell_keeps_the_columns() -> None:
    """A description with `|` (and one long enough to wrap, a `|` at the wrap) stays in its
    column: every line splits into the header's three columns, and the cells read back."""
    long = "x" * 54 + " |y| " + "z" * 20   # 79 characters; 58 to the `|y|`: wraps after the x's (CELL_WIDTH 56)
    section = Section("Pairs").table(("symbol", "description", "value"),
                                     [("a_w", "centre distance | working", 1), ("e", long, 2)])
    [rows] = _text_tables(render_text(Derivation("t", [section])))
    assert all(len(r) == 3 for r in rows), rows
    assert rows[0] == ["symbol", "description", "value"]
    assert rows[1] == ["a_w", "centre distance | working", "1"]
    assert rows[2:] == [["e", "x" * 54, "2"], ["", "|y| " + "z" * 20, ""]]


def test_a_bar_in_a_file_name_keeps_the_notes_table(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """End to end: the seed planetary saved as `a|b.gear` warns (tip-interference); its
    notes table names the file in the `at` column, and every table keeps its columns."""
    import gearlang
    from gearlang.report import report

    monkeypatch.chdir(tmp_path)
    spec = Path("a|b.gear")
    spec.write_text((ROOT / "examples" / "seed" / "planetary.gear").read_text(encoding="utf-8"),
                    encoding="utf-8")
    tables = _text_tables(report(gearlang.analyze(spec), "text", str(spec)))
    for rows in tables:
        assert all(len(r) == len(rows[0]) for r in rows), rows
    [notes] = [t for t in tables if t[0] == ["severity", "code", "message", "at"]]
    named = [r for r in notes[1:] if r[0]]   # a wrapped message continues on rows of its own
    assert named and all("a|b.gear:" in r[3] for r in named), notes
