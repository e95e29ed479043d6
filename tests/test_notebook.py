"""Notebooks and type checkers see gearlang's own objects: concise reprs, the report as
HTML / Markdown / LaTeX (`_repr_*_`), a real notebook run by nbclient, and `mypy --strict`
on a user's script naming the real classes. The numbers checked are the seed planetary's
(examples/seed/planetary.gear), worked by hand: N_s = 30, N_p = 21, N_r = 72; ring held,
sun in, arm out: g = N_s / (N_s + N_r) = 30/102 = 5/17 (Eq. 1.23c with w_r = 0), i = 17/5;
mobility 2 (Eq. 1.19).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from sympy import Rational

import gearlang
from gearlang.report import report

ROOT = Path(__file__).resolve().parent.parent
PLANETARY = ROOT / "examples" / "seed" / "planetary.gear"


@pytest.fixture(scope="module")
def result() -> gearlang.AnalysisResult:
    return gearlang.analyze(str(PLANETARY))


def test_concise_reprs(result: gearlang.AnalysisResult) -> None:
    assert repr(result) == "<AnalysisResult planetary.gear: 1 train; egt: mobility 2, 1 ratio>"
    assert repr(result.train()) == "<TrainAnalysis egt: mobility 2, 1 ratio, 7 bodies>"  # 3 planets
    assert repr(result.ratio("sun", "arm", held=["annulus"])) == \
        "<Ratio sun -> arm, held annulus: g = 5/17, i = 17/5>"
    assert repr(result.model) == "<Model planetary.gear: 1 train, egt: 5 bodies, 2 meshes>"
    assert repr(gearlang.analyze("train t { mesh a b }")) == "<AnalysisResult <string>: 1 error>"


def test_a_multi_speed_train_counts_each_ratio_once() -> None:
    simpson = gearlang.analyze(str(ROOT / "examples" / "simpson_3speed.gear"))
    # first, second, third, reverse: 12/29, 12/17, 1, -5/12 (worked in the example's header)
    assert [r.g for r in simpson.train().all_ratios()] == [
        Rational(12, 29), Rational(12, 17), 1, Rational(-5, 12)]
    assert repr(simpson).endswith("three_speed: mobility 3, 4 ratios>")


def test_the_analysis_shows_its_report(result: gearlang.AnalysisResult) -> None:
    page = result._repr_html_()
    assert page is not None and page.startswith('<div class="gearlang-report">')
    assert "<math" in page and "Mobility" in page and "<body" not in page
    style = re.search(r"<style>(.*?)</style>", page, re.S)
    assert style is not None
    selectors = [s.strip() for rule in re.findall(r"([^{}]+)\{", style.group(1))
                 for s in rule.split(",")]
    assert selectors and all(s.startswith(".gearlang-report") for s in selectors), selectors
    file = str(PLANETARY)
    assert result._repr_markdown_() == report(result, "md", file)
    latex = result._repr_latex_()
    whole = report(result, "latex", file)
    assert latex is not None and r"\documentclass" not in latex and r"\section{" in latex
    assert latex.strip() in whole


def test_a_train_and_a_ratio_display_their_own(result: gearlang.AnalysisResult) -> None:
    train = result.train()
    assert "Train <code>egt</code>" in (train._repr_html_() or "")
    ratio = result.ratio("sun", "arm", held=["annulus"])
    assert ratio._repr_latex_() == \
        r"$g = \frac{\omega_\mathrm{out}}{\omega_\mathrm{in}} = \frac{5}{17},\quad i = \frac{17}{5}$"
    assert "(sun → arm, held annulus; Eq. 1.1)" in (ratio._repr_markdown_() or "")
    assert ratio._repr_html_() is None       # Markdown and LaTeX carry it


def test_the_model_lists_its_bodies(result: gearlang.AnalysisResult) -> None:
    assert result.model is not None
    table = result.model._repr_markdown_() or ""
    assert "| sun | gear | sun (Ns = 30) | 1 |" in table
    assert "| planet | gear | planet (Np = 21) | n = 3 |" in table
    assert "| annulus | ring | annulus (2*Np + Ns = 72) | 1 |" in table     # 30 + 2*21
    assert "<td>annulus (2*Np + Ns = 72)</td>" in (result.model._repr_html_() or "")
    assert r"\begin{tabular}" in (result.model._repr_latex_() or "")


def test_a_failed_analysis_shows_its_diagnostics() -> None:
    failed = gearlang.analyze("train t {\n    mesh a b\n}\n")
    assert "error[mesh-needs-dashes]" in (failed._repr_html_() or "")
    assert (failed._repr_markdown_() or "").startswith("```text\nerror[mesh-needs-dashes]")


def test_a_file_with_one_bad_train_shows_the_error_and_the_good_train() -> None:
    """As `gearlang analyze` does: the error, then the report of the train that analysed
    (20 drives 40: g = -1/2); it showed the error alone."""
    result = gearlang.analyze("train good {\n    ground f\n    gear a (teeth = 20)\n    gear b (teeth = 40)\n"
                              "    revolute a, b -> f\n    mesh a -- b\n    analyze { input a  output b }\n}\n"
                              "train bad {\n    ground f\n    gear a (teeth = 20)\n    revolute a -> f\n"
                              "    mesh a -- zz\n}\n")
    assert [t.name for t in result.trains] == ["good"] and result.has_errors
    shown = result._repr_markdown_() or ""
    assert shown.startswith("```text\nerror[unknown-name]")
    assert "# Train `good`" in shown and "= −1/2" in shown
    assert "error[unknown-name]" in (result._repr_html_() or "")


def test_import_gearlang_stays_light() -> None:
    heavy = ("sympy", "networkx", "matplotlib", "build123d", "OCP", "lark", "pygments", "numpy")
    code = ("import sys, gearlang; print(sorted({m.split('.')[0] for m in sys.modules} & "
            f"set({heavy!r})))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env=dict(os.environ, PYTHONPATH=str(ROOT)), cwd=ROOT)
    assert out.stdout.strip() == "[]"


def test_the_package_says_it_is_typed() -> None:
    assert (ROOT / "gearlang" / "py.typed").is_file()


def test_mypy_strict_sees_the_real_classes(tmp_path: Path) -> None:
    pytest.importorskip("mypy")
    script = ROOT / "tests" / "typecheck" / "user_script.py"
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    where = subprocess.run([sys.executable, "-c", "import gearlang; print(gearlang.__file__)"],
                           capture_output=True, text=True, cwd=tmp_path, env=env)
    if not where.stdout.strip().startswith(str(ROOT)):
        env["MYPYPATH"] = str(ROOT)     # the installed gearlang is another tree: check this one
    # gearlang is followed (silently: only the script's own errors count); the packages it
    # imports are not (their types are Any to mypy), nor numpy's stubs: following them all,
    # IPython, numpy, matplotlib, rich and 600 modules more, was 80 % of the run
    config = tmp_path / "mypy.ini"
    config.write_text("[mypy]\nfollow_imports = skip\n\n[mypy-gearlang.*]\nfollow_imports = silent\n\n"
                      "[mypy-numpy.*]\nfollow_imports_for_stubs = True\n", encoding="utf-8")
    run = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--config-file", str(config),
                          "--cache-dir", str(tmp_path / "cache"), str(script)],
                         capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    revealed = re.findall(r'Revealed type is "([^"]+)"', run.stdout)
    assert revealed == [
        "gearlang.analysis.result.AnalysisResult", "gearlang.analysis.result.TrainAnalysis",
        "gearlang.analysis.result.Ratio", "gearlang.model.Model", "gearlang.model.Train",
        "gearlang.frontend.Compilation", "gearlang.model.Model | None", "Any | None", "Any"], run.stdout


def test_a_notebook_displays_the_report(tmp_path: Path) -> None:
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    pytest.importorskip("ipykernel")
    notebook = nbformat.v4.new_notebook()
    notebook.cells = [
        nbformat.v4.new_code_cell(f"import gearlang\nresult = gearlang.analyze({str(PLANETARY)!r})\nresult"),
        nbformat.v4.new_code_cell('result.ratio("sun", "arm", held=["annulus"])'),
    ]
    notebook.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                       "language": "python"}
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    old = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = str(ROOT) + (os.pathsep + old if old else "")
    try:
        client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                                         resources={"metadata": {"path": str(tmp_path)}})
        client.execute()
    finally:
        if old is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = old
    shown = notebook.cells[0].outputs[0]["data"]
    assert shown["text/plain"] == "<AnalysisResult planetary.gear: 1 train; egt: mobility 2, 1 ratio>"
    assert shown["text/html"].startswith('<div class="gearlang-report">')
    assert "Mobility" in shown["text/html"] and "<math" in shown["text/html"]
    ratio = notebook.cells[1].outputs[0]["data"]
    assert r"\frac{5}{17}" in ratio["text/latex"] and r"\frac{17}{5}" in ratio["text/latex"]
