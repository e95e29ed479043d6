"""The warm session (gearlang.Session) beside a cold `gearlang.analyze`, in one run.

    python benchmarks/session.py [--repeat 5] [FILE ...]

For each file (default: the seed planetary and the largest automatic in examples/, the
eight-speed zf_8hp.gear when present, else simpson_3speed.gear) it times, medians of
`--repeat` runs:

- **cold process**: `python -c "import gearlang; gearlang.analyze(FILE)"`, the whole
  process (imports, parser tables, analysis), as a one-shot command pays it;
- **cold call**: `gearlang.analyze(FILE)` in this warm interpreter, no session (the
  parser is built, nothing is cached by content);
- **session, unchanged**: `Session.check` / `Session.analyze` of the same text again;
- **session, comment edit**: one character typed into the first comment line (a new text:
  the file is parsed and elaborated again; the model's content is unchanged, so the cached
  analysis is moved onto the new spans, gearlang.session.reuse);
- **session, value edit**: one digit of `face_width` changed, never back to the file's own
  (the model changes: the kinematics, constraints and circulating power come from the
  session's stage caches, which do not read face widths; the pair geometry, losses and
  requirements run again). An edit the kinematics read (a tooth count) costs a full
  analysis, as the cold call.

Each edit is a text not seen before in the run, given as an unsaved buffer
(`Session.update`), so no answer comes from a cache it should not. The machine's load
average is printed before and after: the figures mean little without it.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import gearlang  # noqa: E402
from gearlang import Session  # noqa: E402


def _defaults() -> list[Path]:
    examples = ROOT / "examples"
    large = examples / "zf_8hp.gear"
    return [examples / "seed" / "planetary.gear", large if large.exists() else examples / "simpson_3speed.gear"]


def _median(times: list[float]) -> float:
    return statistics.median(times) * 1e3


def _timed(function: Callable[[], object]) -> float:
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def _cold_process(path: Path, repeat: int) -> float:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    code = f"import gearlang; gearlang.analyze({str(path)!r})"
    return _median([_timed(lambda: subprocess.run([sys.executable, "-c", code], env=env, check=True))
                    for _ in range(repeat)])


def _comment_edit(text: str, index: int) -> str:
    """One character typed at the end of the first comment line (a new text each time)."""
    end = text.index("\n")
    return text[:end] + "abcdefghijklmnopqrstuvwxyz"[index % 26] + text[end:]


def _value_edit(text: str, index: int) -> str:
    """One digit of the first `face_width NNmm` changed (a new model each time)."""
    match = re.search(r"face_width\s+(\d+)mm", text)
    if match is None:
        raise SystemExit("no `face_width NNmm` to edit")
    digit = match.end(1) - 1
    new = str((int(text[digit]) + 1 + index % 9) % 10)   # never the file's own digit
    return text[:digit] + new + text[digit + 1:]


def measure(path: Path, repeat: int) -> dict[str, float]:
    """Every figure of one file, in milliseconds."""
    text = path.read_text(encoding="utf-8")
    out = {"cold process": _cold_process(path, repeat)}
    gearlang.analyze(str(path))   # the interpreter's own first-use costs, once
    out["cold call"] = _median([_timed(lambda: gearlang.analyze(str(path))) for _ in range(repeat)])
    session = Session()
    session.analyze(str(path))
    out["session check, unchanged"] = _median([_timed(lambda: session.check(str(path))) for _ in range(repeat)])
    out["session analyze, unchanged"] = _median([_timed(lambda: session.analyze(str(path))) for _ in range(repeat)])
    for name, edit in (("comment edit", _comment_edit), ("value edit", _value_edit)):
        checks, analyses = [], []
        for index in range(repeat):
            session.update(path, edit(text, index))
            checks.append(_timed(lambda: session.check(str(path))))
            session.update(path, edit(text, index + repeat))
            analyses.append(_timed(lambda: session.analyze(str(path))))
        out[f"session check, {name}"] = _median(checks)
        out[f"session analyze, {name}"] = _median(analyses)
    session.update(path, None)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", type=Path)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    files = args.files or _defaults()
    before = os.getloadavg()
    results = {path: measure(path, args.repeat) for path in files}
    after = os.getloadavg()
    print(f"load average before {before[0]:.2f}, after {after[0]:.2f} ({os.cpu_count()} cores); "
          f"medians of {args.repeat}, ms")
    rows = list(next(iter(results.values())))
    names = [p.name for p in files]
    print(f"| {'':<28} | " + " | ".join(f"{n:>16}" for n in names) + " |")
    print(f"|{'-' * 30}|" + "|".join("-" * 18 for _ in names) + "|")
    for row in rows:
        print(f"| {row:<28} | " + " | ".join(f"{results[p][row]:>16.1f}" for p in files) + " |")


if __name__ == "__main__":
    main()
