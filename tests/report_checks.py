"""Helpers of the rendered-report tests (and benchmarks/reports.py): measure every equation
of an HTML report in real headless Chromium, and run pdflatex on a LaTeX report.

Chromium lays the page out at a desktop width; an injected script records, for each
`<math>`, its rendered width, its scrollWidth against its clientWidth, and whether an
ancestor that does not let overflow show (overflow auto/hidden/scroll) cuts it off or
scrolls it; then `--dump-dom` hands the record back.
"""

from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess
import time
from pathlib import Path

PROBE = r"""
window.addEventListener('load', () => {
  const maths = [];
  document.querySelectorAll('math').forEach((m) => {
    const r = m.getBoundingClientRect();
    let cut = '';
    for (let a = m.parentElement; a; a = a.parentElement) {
      const style = getComputedStyle(a);
      if (style.overflowX !== 'visible' || style.overflowY !== 'visible') {
        const box = a.getBoundingClientRect();
        if (r.right > box.right + 0.5 || r.left < box.left - 0.5 ||
            a.scrollWidth > a.clientWidth + 1) {
          cut = a.tagName + ' overflow ' + style.overflowX;
          break;
        }
      }
    }
    maths.push({width: r.width, height: r.height, scroll: m.scrollWidth, client: m.clientWidth,
                cut: cut, text: m.textContent.slice(0, 80)});
  });
  const pre = document.createElement('pre');
  pre.id = 'gearlang-probe';
  pre.textContent = JSON.stringify({page: document.documentElement.scrollWidth,
                                    view: document.documentElement.clientWidth, maths: maths});
  document.body.appendChild(pre);
});
"""

WIDTH = 1280
"""The window width the page is laid out at (a desktop browser)."""


TOOLS_PENDING = "GEARLANG_TOOLS_PENDING"
"""Set by .ci/run to a file that appears once its background install of Chromium and TeX has
ended: the tests start without waiting for it, and the few that need the tools (scheduled
last, tests/conftest.py) wait here instead."""


def _await_tools(patience: float = 1200.0) -> None:
    done = os.environ.get(TOOLS_PENDING)
    if not done:
        return
    waited = 0.0
    while not Path(done).exists() and waited < patience:   # an install, not a result, is waited on
        time.sleep(1.0)
        waited += 1.0


def chromium() -> str | None:
    """The Chromium (or Chrome) executable, or None."""
    _await_tools()
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        found = shutil.which(name)
        if found:
            return found
    return None


def measure(page: str, folder: Path, width: int = WIDTH) -> dict:
    """Lay `page` out in headless Chromium and return the probe's record."""
    path = folder / "probe.html"
    path.write_text(page.replace("</body>", f"<script>{PROBE}</script></body>"), encoding="utf-8")
    run = subprocess.run([chromium() or "chromium", "--headless", "--no-sandbox", "--disable-gpu",
                          f"--window-size={width},900", "--dump-dom", path.as_uri()],
                         capture_output=True, text=True, timeout=120)
    found = re.search(r'<pre id="gearlang-probe">(.*?)</pre>', run.stdout, re.S)
    assert found, f"chromium gave no probe record (exit {run.returncode}): {run.stderr[-2000:]}"
    return json.loads(html.unescape(found.group(1)))


def problems(record: dict) -> list[str]:
    """Every equation that is invisible, wider than its box, or cut off by an ancestor,
    and a page wider than the window."""
    out = []
    for m in record["maths"]:
        if m["width"] <= 0 or m["height"] <= 0:
            out.append(f"zero-size equation: {m['text']!r}")
        elif m["scroll"] > m["client"] + 1:
            out.append(f"equation {m['scroll']} px wide in a {m['client']} px box: {m['text']!r}")
        elif m["cut"]:
            out.append(f"equation cut off by {m['cut']}: {m['text']!r}")
    if record["page"] > record["view"] + 1:
        out.append(f"page {record['page']} px wide in a {record['view']} px window")
    return out


def pdflatex() -> str | None:
    _await_tools()
    return shutil.which("pdflatex")


def overfull(source: str, folder: Path) -> tuple[int, list[str], str]:
    """Run pdflatex on `source` in `folder`: (exit status, Overfull \\hbox lines, log tail)."""
    (folder / "report.tex").write_text(source, encoding="utf-8")
    run = subprocess.run([pdflatex() or "pdflatex", "-interaction=nonstopmode", "-halt-on-error",
                          "report.tex"], cwd=folder, capture_output=True, text=True, timeout=300)
    log = (folder / "report.log").read_text(encoding="utf-8", errors="replace") \
        if (folder / "report.log").exists() else run.stdout
    boxes = [line for line in log.splitlines() if line.startswith("Overfull \\hbox")]
    return run.returncode, boxes, log[-3000:]
