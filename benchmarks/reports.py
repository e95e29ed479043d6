"""Every example's report through real headless Chromium and pdflatex (the suite keeps one
small sample of these checks: tests/test_report_layout.py).

    python benchmarks/reports.py [examples/zf_8hp.gear ...]

For each example (default: every examples/**/*.gear): the HTML report laid out at
1280 px, every `<math>` measured (rendered width > 0, scrollWidth <= clientWidth, not cut
by an ancestor's overflow, page no wider than the window); the LaTeX report set by
pdflatex, counting "Overfull \\hbox". Prints one line per example with the times; exits 1
when any equation is cut or hidden or any box is overfull.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))


def main(argv: list[str]) -> int:
    from gearlang.analysis import api
    from gearlang.report.assemble import derivations, merge
    from gearlang.report.render.html import render_html
    from gearlang.report.render.latex import render_latex
    from report_checks import chromium, measure, overfull, pdflatex, problems

    os.chdir(ROOT)   # relative paths in the reports, as a user in the checkout sees them
    files = argv or sorted(str(p.relative_to(ROOT)) for p in (ROOT / "examples").glob("**/*.gear"))
    if chromium() is None or pdflatex() is None:
        print("needs chromium and pdflatex (apt-get install chromium texlive-latex-base)", file=sys.stderr)
        return 2
    failed = 0
    for file in files:
        start = time.perf_counter()
        document = merge(derivations(api.analyze(file), file), f"gearlang analysis of {file}")
        analysed = time.perf_counter()
        with tempfile.TemporaryDirectory() as folder:
            record = measure(render_html(document), Path(folder))
            cut = problems(record)
            laid_out = time.perf_counter()
            status, boxes, _ = overfull(render_latex(document), Path(folder))
            set_ = time.perf_counter()
        bad = bool(cut or boxes or status)
        failed += bad
        print(f"{file}: {len(record['maths'])} equations, {len(cut)} cut or hidden; pdflatex "
              f"exit {status}, {len(boxes)} overfull; analysis {analysed - start:.1f} s, "
              f"chromium {laid_out - analysed:.1f} s, pdflatex {set_ - laid_out:.1f} s", flush=True)
        for line in cut + boxes:
            print("    " + line)
    print(f"{len(files) - failed}/{len(files)} examples clean")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
