"""Build docs/errors.md: the front end's codes from the golden UI cases (tests/ui), then
each analysis room's hand-written sections (docs/errors/*.md).

Run `python docs/make_errors.py` after adding a UI case or a room section;
tests/test_error_docs.py checks the file is current and covers every code.
"""

from __future__ import annotations

import re
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent

INTRO = """# Diagnostic codes

Every error, warning and note gearlang prints has a stable kebab-case code, the place
(`file:line:col`) with the source line underlined, and a `help:` line with the fix. Scripts
read the same fields from `--format json` (`docs/json.md`). Codes never change meaning;
new ones are added.

Exit status: 0 when a file compiled (warnings allowed), 1 when it has errors (a spec named
that is missing or unreadable too), 2 for a misuse of the command itself (bad options or
option values, an output path that cannot be written, a closed standard input), 3 for a
bug in gearlang (`internal-error`). `gearlang check` reports every diagnostic `gearlang analyze`
would; `gearlang check --deny warnings` exits 1 on warnings too (for CI), and
`gearlang search --deny warnings` drops the designs whose full analysis warns
(`designs-denied` when none is left).

- [Front end](#front-end): syntax, names, units, imports, components, tooth data
""".rstrip()


LONGEST = 600
"""A UI case longer than this is shown cut, and said to be; the rest are shown whole."""


def front_end_sections() -> list[tuple[str, str]]:
    """(code, markdown) for each code's first UI case: the whole case and its golden
    output (a case over LONGEST characters: its start, marked as cut, outside a gear block)."""
    out: dict[str, str] = {}
    for case in sorted((ROOT / "tests" / "ui").glob("*.gear")):
        golden = case.with_suffix(".stderr")
        if not golden.exists():
            continue
        rendered = golden.read_text(encoding="utf-8")
        match = re.match(r"(error|warning|note)\[([a-z0-9-]+)\]: (.*)", rendered)
        if not match or match.group(2) in out:
            continue
        code, message = match.group(2), match.group(3)
        snippet = case.read_text(encoding="utf-8").rstrip()
        relative = case.relative_to(ROOT).as_posix()
        if len(snippet) > LONGEST:   # said to be cut, in a block that is not gear code
            shown = (f"The case, `{relative}`, is {len(snippet)} characters long; it begins:\n\n"
                     f"```text\n{snippet[:200]} [... cut]\n```")
            rendered = "\n".join(line if len(line) <= 160 else line[:160] + " [... cut]"
                                  for line in rendered.splitlines()) + "\n"
        else:
            shown = f"```gear\n{snippet}\n```"
        out[code] = (f"### `{code}`\n\n{match.group(1)}: {message}\n\n"
                     f"{shown}\n\n```text\n{rendered.rstrip()}\n```\n")
    return sorted(out.items())


HAND_WRITTEN = {
    "file-not-found": ("error: the file named on the command line (or by `load`) does not exist.",
                       "gearlang check no_such.gear", "check the path"),
    "unreadable-file": ("error: the file cannot be read: permissions, or not UTF-8 text (a binary file).",
                        "gearlang check picture.png", "gearlang reads UTF-8 text files"),
    "file-too-large": ("error: the file is larger than the source limit (docs/limits.md).",
                       "gearlang check huge.gear", "split the spec into files that import each other"),
    "too-many-files": ("error: one compilation imported more files than the limit (docs/limits.md).",
                       "", "import fewer files"),
    "import-escapes-root": ("error: an import resolved through a symbolic link to a file outside the "
                            "folder it was found in; imports stay inside the importing file's folder, "
                            "stdlib/ and GEARLANG_PATH.", "import secret   // secret.gear -> /etc/...",
                            "copy the file into one of the roots"),
    "import-chain-too-long": ("error: imports nest deeper than the limit (docs/limits.md), "
                              "each file importing the next.", "", "import what you need from fewer levels"),
    "too-many-errors": ("note: after 200 errors the rest are counted, not listed.", "",
                        "fix the errors shown first; many often share one cause"),
    "internal-error": ("error: gearlang itself failed (a bug, exit status 3); the message names the "
                       "place. Set GEARLANG_DEBUG=1 for the traceback.", "", "report it with the file"),
    "too-many-bodies": ("error: a train declares more bodies than the limit (docs/limits.md).", "",
                        "split the train, or raise the limit"),
    "nesting-too-deep": ("error: the parser or tree builder ran out of nesting depth.", "", "simplify the expression"),
    "unconnected-body": (
        "warning: a body is jointed (`revolute c -> frame`) but nothing else reaches it: no "
        "mesh, join, clutch or brake, and nothing turns on it. A gear never meshed adds a "
        "freedom that drives nothing; a carrier that carries nothing most often means its "
        "planets were jointed to the ground by mistake, and the warning then points at that "
        "joint. (A gear idling on a carrier is the kinematics' `under-constrained`.)",
        "train t {\n    module 2mm\n    ground frame\n    gear sun (teeth = 30)\n"
        "    carrier arm\n    gear planet (teeth = 21) x 3\n    ring annulus (teeth = 72)\n"
        "    revolute sun, arm, annulus -> frame\n    revolute planet -> frame      "
        "// warning[unconnected-body]: carrier `arm` carries nothing\n"
        "    mesh sun -- planet\n    mesh planet -- annulus\n}",
        "joint the planets to their carrier (`revolute planet -> arm`), mesh or join the "
        "body, or remove it"),
    "shaft-angle-ignored": (
        "warning: a mesh of parallel axes (external, internal or rack: the kind given or inferred "
        "from the gears) has a `shaft_angle`; it is not used. Intersecting axes are `kind = bevel`, "
        "skew axes `kind = crossed`.",
        "    mesh p -- w (shaft_angle = 90deg)      // warning[shaft-angle-ignored]",
        "write `kind = bevel` (or `kind = crossed`) beside the `shaft_angle`, or drop the angle"),
    "unknown-name": None, "unknown-shift-element": None, "unknown-state": None,
}


def anchor(heading: str) -> str:
    """The id GitHub (and most Markdown renderers) give a heading: lower case, punctuation
    dropped, spaces as hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")


def build() -> str:
    parts = [INTRO]
    rooms = sorted(p for p in (DOCS / "errors").glob("*.md"))
    for room in rooms:
        heading = room.read_text(encoding="utf-8").splitlines()[0].lstrip("# ").strip()
        title = heading.replace("Diagnostics of ", "")
        parts[0] += f"\n- [{title[:1].upper() + title[1:]}](#{anchor(heading)})"
    parts.append("\n## Front end\n\nEach section is a golden test case: the snippet is "
                 "`tests/ui/<case>.gear`, the output is exactly what `gearlang check` prints.\n")
    sections = front_end_sections()
    seen = {code for code, _ in sections}
    parts.extend(text for _, text in sections)
    for code, info in sorted(HAND_WRITTEN.items()):
        if info is None or code in seen:
            continue
        meaning, snippet, fix = info
        body = f"### `{code}`\n\n{meaning}\n\n"
        if snippet:
            body += f"```text\n{snippet}\n```\n\n"
        parts.append(body + f"help: {fix}\n")
    for room in rooms:
        text = room.read_text(encoding="utf-8").strip()
        text = re.sub(r"^# ", "## ", text, count=1, flags=re.M)
        text = text.replace("](../errors.md#", "](#")   # a room's link to errors.md, merged into it
        parts.append(f'\n<a id="{room.stem}"></a>\n\n' + text + "\n")
    return "\n".join(parts).rstrip() + "\n"


if __name__ == "__main__":
    (DOCS / "errors.md").write_text(build(), encoding="utf-8")
    print("wrote docs/errors.md")
