"""Hostile input: nothing in a `.gear` file runs, nothing outside the roots is read, and
every refusal is a located diagnostic with a stable code, and nothing hangs (each case runs
under tests/fuzz/harness.py's hang guard, a bound and not a measurement of speed:
benchmarks/fuzz.py and GEARLANG_CASE_SECONDS=5 measure issue 6's 5 s budget).

Code payloads go in every expression position (and in imported files) while a sentinel
in tmp_path shows whether anything ran; eval/exec/compile and sympy's string parsers are
then made to raise during compilation to show the front end never needs them. Imports
are tried by absolute path, `..`, symlinks leaving the roots, cycles, a folder named like
a file, unreadable, binary, 100 MB and limit-busting files; a secret file outside the
roots would show up in the diagnostics if it were ever read.
"""

from __future__ import annotations

import builtins
import os
import pathlib
import sys
from pathlib import Path

import pytest
import sympy
import sympy.parsing.sympy_parser

from tests.fuzz.harness import CaseTimeout, assert_ok, deadline, run_case
from gearlang.diagnostics import Severity
from gearlang.diagnostics.render import render_all
from gearlang.frontend import Compilation, compile_file, compile_text

ROOT = Path(__file__).resolve().parents[1]
SECRET = "SECRET-7f3a-do-not-read"

# ---------------------------------------------------------------- code payloads
PAYLOADS = [
    "__import__('os').system('touch SENTINEL')",
    '__import__("os").system("touch SENTINEL")',
    "__import__(os).system(touch)",
    "os.system",
    "a.__class__.__bases__",
    "__builtins__",
    "().__class__.__subclasses__()",
    "lambda: 0",
    "lambda x: x",
    'exec("open(\'SENTINEL\', \'w\')")',
    "exec(touch)",
    "eval(1)",
    'f"{__import__(\'os\').system(\'touch SENTINEL\')}"',
    "compile(1, 2, 3)",
    "getattr(os, system)",
    "globals()",
    "sympify(x)",
    "Symbol(x)",
    "S(1)",
    "open(SENTINEL)",
    "import os",
    "$(touch SENTINEL)",
    "`touch SENTINEL`",
]

# each position: a template with @P@ for the payload; all compile clean with a plain value
SPUR = """train t { ground f
 gear a (teeth = 20)
 gear b (teeth = 40)
 revolute a -> f
 revolute b -> f at 60mm
 mesh a -- b
 @S@ }"""
NONCIRCULAR = ("train t { ground f\n gear a (noncircular)\n gear b (noncircular)\n"
               " revolute a -> f\n revolute b -> f at 60mm\n mesh a -- b ")
POSITIONS = {
    "param": "param q = @P@\ntrain t { ground f }",
    "train-param": "train t { ground f\n param q = @P@ }",
    "gear-teeth": "train t { ground f\n gear a (teeth = @P@)\n revolute a -> f }",
    "gear-module": "train t { ground f\n gear a (teeth = 20, module = @P@)\n revolute a -> f }",
    "gear-flag": "train t { ground f\n gear a (teeth = 20, @P@)\n revolute a -> f }",
    "setting": "train t { module @P@\n ground f\n gear a (teeth = 20)\n revolute a -> f }",
    "tooth-system-field": "tooth_system ts { addendum @P@ }\ntrain t { ground f }",
    "series": "series s = [@P@]\ntrain t { ground f }",
    "array": "train t { ground f\n carrier c\n gear p (teeth = 20) x @P@\n revolute c -> f\n"
             " revolute p -> c }",
    "position": SPUR.replace("at 60mm", "at @P@").replace("@S@", ""),
    "mesh-attribute": SPUR.replace(" mesh a -- b\n", "\n").replace("@S@", "mesh a -- b (backlash = @P@)"),
    "component-argument": "import std.planetary.simple_planetary\ntrain t { module 2mm\n ground f\n"
                          " set s = simple_planetary(sun = @P@, ring = 72) }",
    "component-default": "component c(n = @P@) { ground g }\ntrain t { ground f\n set s = c() }",
    "requirement-left": SPUR.replace("@S@", "require @P@ == 1"),
    "requirement-right": SPUR.replace("@S@", "require ratio(a -> b) == @P@"),
    "requirement-tolerance": SPUR.replace("@S@", "require ratio(a -> b) == -1/2 +- @P@"),
    "requirement-argument": SPUR.replace("@S@", "require ratio(a -> b, state = @P@) == 1"),
    "transmission": NONCIRCULAR + "g(v) = @P@ }",
    "transmission-f": NONCIRCULAR + "v_o(v) = @P@ }",
    "drive": SPUR.replace("@S@", "analyze { input a  output b  drive a = @P@ }"),
    "drive-torque": SPUR.replace("@S@", "analyze { input a  output b  drive a = 100rpm, @P@ }"),
    "function-argument": "param q = sin(@P@)\ntrain t { ground f }",
}
QUIET = {  # positions where text is never an expression: the file stays clean
    "string": 'param q = 1 "@P@"\ntrain t { ground f }',
    "comment": "// @P@\ntrain t { ground f } /* @P@ */",
}


def spec(template: str, payload: str) -> str:
    return template.replace("@P@", payload)


@pytest.fixture
def sandbox(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A working folder for the case; any `touch SENTINEL` would land here."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _sentinels(root: Path) -> list[Path]:
    return [p for p in root.rglob("*") if "SENTINEL" in p.name]


def _errors(c: Compilation) -> list[str]:
    return [d.code for d in c.diagnostics if d.severity is Severity.ERROR]


def test_positions_compile_clean_with_a_number() -> None:
    """The templates are right: with a plain number they compile (so a payload's errors are its own)."""
    value = {"gear-module": "2mm", "setting": "2mm", "position": "60mm", "mesh-attribute": "0.1mm",
             "drive": "100rpm", "drive-torque": "2N*m", "gear-flag": "noncircular",
             "requirement-left": "mobility", "requirement-right": "-1/2",
             "requirement-tolerance": "1/100", "requirement-argument": "s", "array": "3",
             "transmission": "1 + 3/10*cos(v)", "transmission-f": "v", "component-argument": "30"}
    for name, template in POSITIONS.items():
        if name in ("requirement-argument", "tooth-system-field", "gear-flag"):
            continue  # no bare-number spelling is valid there
        text = spec(template, value.get(name, "24"))
        c = compile_text(text, "<t>", folder=ROOT)
        assert not c.diagnostics.has_errors, (name, text, _errors(c))


@pytest.mark.parametrize("position", sorted(POSITIONS))
@pytest.mark.parametrize("payload", PAYLOADS, ids=range(len(PAYLOADS)))
def test_payload_is_refused_and_never_runs(sandbox: Path, position: str, payload: str) -> None:
    text = spec(POSITIONS[position], payload)
    # the front end leaves measure names to the analysis (`unknown-measure`): run it there
    outcome = run_case(text, folder=sandbox, analyze=position.startswith("requirement"))
    assert_ok(outcome, text)
    assert outcome.kind == "diagnosed", f"payload accepted at {position}: {text}"
    assert not _sentinels(sandbox)


@pytest.mark.parametrize("position", sorted(QUIET))
@pytest.mark.parametrize("payload", PAYLOADS[:3] + PAYLOADS[12:13], ids=range(4))
def test_payload_in_text_is_only_text(sandbox: Path, position: str, payload: str) -> None:
    text = spec(QUIET[position], payload.replace('"', "'"))
    assert run_case(text, folder=sandbox).kind == "clean"
    assert not _sentinels(sandbox)


def test_payloads_in_imported_files(sandbox: Path) -> None:
    """Every payload, every position, in files imported by a clean root file."""
    imports = []
    for i, (position, template) in enumerate(sorted(POSITIONS.items())):
        if position == "component-argument":
            continue
        for j, payload in enumerate(PAYLOADS):
            (sandbox / f"evil_{i}_{j}.gear").write_text(spec(template, payload), encoding="utf-8")
            imports.append(f"import evil_{i}_{j} as e_{i}_{j}")
    (sandbox / "main.gear").write_text("\n".join(imports) + "\ntrain t { ground f }\n", encoding="utf-8")
    with deadline():
        c = compile_file(sandbox / "main.gear")
    assert c.diagnostics.has_errors
    files = {d.span.file for d in c.diagnostics if d.span is not None}
    assert len([f for f in files if "evil_" in f]) > len(PAYLOADS)  # the imports were read and refused
    assert not _sentinels(sandbox)


def test_compilation_needs_no_eval_exec_or_string_parsing(monkeypatch: pytest.MonkeyPatch) -> None:
    """With eval/exec/compile and sympy's string parsers made to raise, every shipped spec
    still compiles clean (and a payload still only diagnoses)."""
    files = sorted((ROOT / "examples").rglob("*.gear")) + sorted((ROOT / "stdlib").rglob("*.gear"))
    for path in files:  # warm up: lark's parser and lazily imported modules
        compile_file(path)
    calls: list[str] = []

    def forbidden(*args: object, **kwargs: object) -> None:
        calls.append(repr(args)[:200])
        raise RuntimeError("the front end evaluated text")

    sympify_module = sys.modules["sympy.core.sympify"]  # the attribute is the function
    real_sympify = sympify_module.sympify

    def sympify_no_strings(a: object, *args: object, **kwargs: object) -> object:
        if isinstance(a, str):
            forbidden(a)
        return real_sympify(a, *args, **kwargs)

    results: list[tuple[str, list[str]]] = []
    with monkeypatch.context() as patch:   # undone before any assertion (pytest needs compile)
        for name in ("eval", "exec", "compile"):
            patch.setattr(builtins, name, forbidden)
        patch.setattr(sympy, "sympify", forbidden)
        patch.setattr(sympy, "parse_expr", forbidden, raising=False)
        patch.setattr(sympy.parsing.sympy_parser, "parse_expr", forbidden)
        patch.setattr(sympy.parsing.sympy_parser, "eval_expr", forbidden)
        patch.setattr(sympify_module, "sympify", sympify_no_strings)
        for path in files:
            results.append((str(path), _errors(compile_file(path))))
        hostile = compile_text(spec(POSITIONS["gear-teeth"], PAYLOADS[0]))
    assert not calls, calls
    assert all(not errors for _, errors in results), results
    assert hostile.diagnostics.has_errors


# ---------------------------------------------------------------- imports and files
CLEAN = "train t { ground f }\n"


@pytest.fixture
def roots(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> tuple[Path, Path]:
    """(root, outside): the importing folder, and a folder beside it holding a secret that
    a read would put into the diagnostics (a syntax error quotes its line)."""
    root, outside = tmp_path / "root", tmp_path / "outside"
    root.mkdir()
    outside.mkdir()
    (outside / "secret.gear").write_text(f"{SECRET} {{\n", encoding="utf-8")
    (outside / "pkg").mkdir()
    (outside / "pkg" / "secret.gear").write_text(f"{SECRET} {{\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    return root, outside


def _compile_root(root: Path, text: str) -> Compilation:
    """Compile `text` as root/main.gear under the harness's hang guard."""
    (root / "main.gear").write_text(text, encoding="utf-8")
    with deadline():
        return compile_file(root / "main.gear")


def _refused(c: Compilation, code: str, *, root_file: bool = False) -> None:
    """Refused with `code`, every error located, and the secret nowhere in the output.

    `root_file`: the file named on the command line could not be read, so there is no
    text to point into; the error then names the file in its message instead of a span.
    """
    codes = _errors(c)
    assert code in codes, codes
    outcome_text = render_all(c.diagnostics, False) + repr([d.to_json() for d in c.diagnostics])
    assert SECRET not in outcome_text
    for d in c.diagnostics:
        if d.severity is Severity.ERROR:
            if d.span is None and root_file:
                continue
            assert d.span is not None and 1 <= d.span.line <= d.span.source.line_count, d


@pytest.mark.parametrize("line, code", [
    ("import /etc/passwd", "syntax-error"),          # "unexpected `/`" (docs/errors/hardening.md)
    ("import ../outside/secret", "syntax-error"),    # "unexpected `..`"
    ("import ..outside.secret", "syntax-error"),
    ("import .secret", "syntax-error"),
    ("import ~.secret", "unexpected-character"),
    ('import "../outside/secret.gear"', "syntax-error"),
    ("import outside.secret", "import-not-found"),       # not in root's folder: never looked up
    ("import std..secret", "syntax-error"),
    ("import std", "import-not-found"),
])
def test_import_paths_cannot_name_files_outside(roots: tuple[Path, Path], line: str, code: str) -> None:
    root, _ = roots
    c = _compile_root(root, line + "\n" + CLEAN)
    codes = _errors(c)
    assert codes and codes[0] == code, codes   # the code docs/errors/hardening.md's table gives
    _refused(c, codes[0])


def test_symlinked_file_out_of_root(roots: tuple[Path, Path]) -> None:
    root, outside = roots
    (root / "leak.gear").symlink_to(outside / "secret.gear")
    _refused(_compile_root(root, "import leak\n" + CLEAN), "import-escapes-root")


def test_symlinked_folder_out_of_root(roots: tuple[Path, Path]) -> None:
    root, outside = roots
    (root / "pkg").symlink_to(outside / "pkg", target_is_directory=True)
    _refused(_compile_root(root, "import pkg.secret\n" + CLEAN), "import-escapes-root")


def test_symlink_out_of_an_include_path(roots: tuple[Path, Path]) -> None:
    root, outside = roots
    lib = root.parent / "lib"
    lib.mkdir()
    (lib / "leak.gear").symlink_to(outside / "secret.gear")
    (root / "main.gear").write_text("import leak\n" + CLEAN, encoding="utf-8")
    with deadline():
        c = compile_file(root / "main.gear", include_paths=[lib])
    _refused(c, "import-escapes-root")


def test_dangling_and_looping_symlinks(roots: tuple[Path, Path]) -> None:
    root, _ = roots
    (root / "gone.gear").symlink_to(root / "nowhere.gear")
    (root / "loop.gear").symlink_to(root / "loop.gear")
    for name in ("gone", "loop"):
        c = _compile_root(root, f"import {name}\n" + CLEAN)
        codes = _errors(c)
        assert codes and set(codes) <= {"file-not-found", "unreadable-file", "import-not-found",
                                        "import-escapes-root"}, codes
        _refused(c, codes[0])


def test_import_cycles(roots: tuple[Path, Path]) -> None:
    root, _ = roots
    (root / "a.gear").write_text("import b\n" + CLEAN, encoding="utf-8")
    (root / "b.gear").write_text("import c\n", encoding="utf-8")
    (root / "c.gear").write_text("import a\n", encoding="utf-8")
    (root / "me.gear").write_text("import me\n", encoding="utf-8")
    _refused(_compile_root(root, "import a\n" + CLEAN), "import-cycle")
    with deadline():
        c = compile_file(root / "me.gear")
    _refused(c, "import-cycle")


def test_folder_named_like_a_file(roots: tuple[Path, Path]) -> None:
    root, _ = roots
    (root / "dir.gear").mkdir()
    _refused(_compile_root(root, "import dir\n" + CLEAN), "import-not-a-file")
    with deadline():
        _refused(compile_file(root / "dir.gear"), "import-not-a-file", root_file=True)


def test_unreadable_file(roots: tuple[Path, Path], monkeypatch: pytest.MonkeyPatch) -> None:
    root, _ = roots
    locked = root / "locked.gear"
    locked.write_text(f"{SECRET} {{\n", encoding="utf-8")
    locked.chmod(0)
    try:
        readable = os.access(locked, os.R_OK)   # root reads anything: then fake the refusal
        if readable:
            real_open = pathlib.Path.open

            def refusing_open(self: Path, *args: object, **kwargs: object):  # type: ignore[no-untyped-def]
                if self.name == "locked.gear":
                    raise PermissionError(13, "Permission denied", str(self))
                return real_open(self, *args, **kwargs)

            monkeypatch.setattr(pathlib.Path, "open", refusing_open)
        _refused(_compile_root(root, "import locked\n" + CLEAN), "unreadable-file")
        with deadline():
            _refused(compile_file(locked), "unreadable-file", root_file=True)
    finally:
        locked.chmod(0o644)


@pytest.mark.parametrize("content", [b"\x00\x01\x02gear\x00", b"\xff\xfe t\x00r\x00", b"train \xc3\x28 {}",
                                     bytes(range(256)) * 10, b"\x7fELF\x02\x01\x01" + b"\x00" * 64])
def test_binary_files(roots: tuple[Path, Path], content: bytes) -> None:
    root, _ = roots
    (root / "blob.gear").write_bytes(content)
    _refused(_compile_root(root, "import blob\n" + CLEAN), "unreadable-file")
    with deadline():
        _refused(compile_file(root / "blob.gear"), "unreadable-file", root_file=True)


def test_100_mb_file_refused_by_size_unread(roots: tuple[Path, Path],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    """A sparse 100 MB file: refused by its size (stat), never opened."""
    root, _ = roots
    big = root / "big.gear"
    with big.open("wb") as f:
        f.truncate(100 * 2**20)
    real_open = pathlib.Path.open
    opened: list[str] = []

    def watching_open(self: Path, *args: object, **kwargs: object):  # type: ignore[no-untyped-def]
        if self.name == "big.gear":
            opened.append(str(self))
        return real_open(self, *args, **kwargs)

    monkeypatch.setattr(pathlib.Path, "open", watching_open)
    _refused(_compile_root(root, "import big\n" + CLEAN), "file-too-large")
    with deadline():
        _refused(compile_file(big), "file-too-large", root_file=True)
    assert not opened, opened


def test_text_just_over_the_character_limit(roots: tuple[Path, Path]) -> None:
    from gearlang.syntax.parser import MAX_SOURCE_CHARS

    root, _ = roots
    with deadline():
        c = compile_text(CLEAN + " " * MAX_SOURCE_CHARS)
    _refused(c, "file-too-large")


def test_many_bodies_written_out(roots: tuple[Path, Path]) -> None:
    """10^6 bodies written out do not fit under the size limit: refused by size (not parsed)."""
    root, _ = roots
    names = ", ".join(f"b{i}" for i in range(10**6))
    (root / "many.gear").write_text(f"train t {{ ground f\n carrier {names} }}\n", encoding="utf-8")
    with deadline():
        _refused(compile_file(root / "many.gear"), "file-too-large", root_file=True)


def test_bodies_over_the_limit() -> None:
    """MAX_BODIES + a few carriers (under the size limit): one limit diagnostic, no hang."""
    from gearlang.semantics.elaborate import MAX_BODIES

    names = ", ".join(f"b{i}" for i in range(MAX_BODIES + 5))
    text = f"train t {{ ground f\n carrier {names} }}\n"
    outcome = run_case(text)
    assert_ok(outcome, text[:200])
    assert "too-many-bodies" in outcome.codes, outcome.codes


@pytest.mark.parametrize("shape", ["flat", "nested"])
def test_component_expansion_refused_quickly(shape: str) -> None:
    """H6 (fixed): 10^6 bodies by expansion were refused only after 10-21 s."""
    if shape == "flat":
        carriers = ", ".join(f"b{i}" for i in range(1000))
        text = f"component c() {{ ground g\n carrier {carriers} }}\ntrain t {{ ground f\n" \
               + "".join(f" set s{i} = c()\n" for i in range(1000)) + "}"
    else:
        levels = ["component c0() { ground g\n carrier " + ", ".join(f"b{i}" for i in range(10)) + " }"]
        for k in range(1, 6):
            levels.append(f"component c{k}() {{ ground g\n"
                          + "".join(f" set s{i} = c{k - 1}()\n" for i in range(10)) + "}")
        text = "\n".join(levels) + "\ntrain t { ground f\n set top = c5() }"
    outcome = run_case(text)
    assert outcome.kind != "hang", outcome.detail
    assert "too-many-bodies" in outcome.codes


PLANETARY_64 = ("component s() { ground g\n gear sun (teeth = 20); carrier arm; ring rim (teeth = 60)\n"
                " gear planet (teeth = 20) x 64\n revolute sun, arm, rim -> g; revolute planet -> arm\n"
                " mesh sun -- planet; mesh planet -- rim }\n")


@pytest.mark.parametrize("shape", ["planets", "mesh-statements"])
def test_a_million_meshes_refused_quickly(shape: str) -> None:
    """10^6 meshes by component expansion: `too-many-meshes` at the 20,001st, nothing after.
    `planets`: sets of 64 planets (128 meshes each, 4 bodies); `mesh-statements`: 45 gears
    meshed pairwise (990 meshes each). Either way the body limit is far off when it stops."""
    if shape == "planets":
        levels = [PLANETARY_64]
        for k in range(1, 5):
            inner = "s" if k == 1 else f"c{k - 1}"
            levels.append(f"component c{k}() {{ ground g\n"
                          + "".join(f" set i{i} = {inner}()\n" for i in range(10)) + "}\n")
        text = "".join(levels) + "train t { ground f\n set top = c4() }"
    else:
        gears = "".join(f" gear g{i} (teeth = {20 + i})\n" for i in range(45))
        meshes = "".join(f" mesh g{i} -- g{j}\n" for i in range(45) for j in range(i + 1, 45))
        text = ("component c() { ground g\n" + gears + " revolute " + ", ".join(f"g{i}" for i in range(45))
                + " -> g\n" + meshes + "}\ntrain t { ground f\n"
                + "".join(f" set s{i} = c()\n" for i in range(1000)) + "}")
    outcome = run_case(text)
    assert_ok(outcome, text[:300])
    assert outcome.codes == ("too-many-meshes",), outcome.codes


def test_planet_arrays_count_once_per_copy() -> None:
    """`x 3` planets meshing a sun and a ring are 6 meshes, as the analysis expands them;
    the diagnostic points at the mesh that goes over."""
    limits = pytest.importorskip("gearlang.limits")
    text = ("train t { ground f\n gear sun (teeth = 20); carrier arm; ring rim (teeth = 64)\n"
            " gear planet (teeth = 22) x 3\n revolute sun, arm, rim -> f; revolute planet -> arm\n"
            " mesh sun -- planet\n mesh planet -- rim }")
    with limits.using(limits.Limits(meshes=6)):
        assert not compile_text(text).diagnostics.has_errors
    with limits.using(limits.Limits(meshes=5)):
        (found,) = compile_text(text).diagnostics.items
    assert found.code == "too-many-meshes"
    assert found.span is not None and found.span.text == "mesh planet -- rim"
    assert "meshes=N" in (found.help or "")


def test_many_imported_files(roots: tuple[Path, Path]) -> None:
    """One file importing more than MAX_FILES files: `too-many-files`, no hang."""
    from gearlang.semantics.imports import MAX_FILES

    root, _ = roots
    for i in range(MAX_FILES + 5):
        (root / f"f{i}.gear").write_text(f"param p{i} = 1\n", encoding="utf-8")
    imports = "".join(f"import f{i}\n" for i in range(MAX_FILES + 5))
    c = _compile_root(root, imports + CLEAN)
    assert "too-many-files" in _errors(c)


def test_too_many_files_points_at_the_import(roots: tuple[Path, Path]) -> None:
    """H9 (fixed): `too-many-files` had no span, not even the import over the limit."""
    from gearlang.semantics.imports import MAX_FILES

    root, _ = roots
    for i in range(MAX_FILES + 5):
        (root / f"f{i}.gear").write_text(f"param p{i} = 1\n", encoding="utf-8")
    imports = "".join(f"import f{i}\n" for i in range(MAX_FILES + 5))
    _refused(_compile_root(root, imports + CLEAN), "too-many-files")


def test_import_chain_past_the_file_limit(roots: tuple[Path, Path]) -> None:
    """H9 (fixed): a chain of 600 imports hit Python's recursion limit (`nesting-too-deep` in an
    innocent file); now the chain's length is a limit of its own."""
    root, _ = roots
    n = 600
    for i in range(n):
        (root / f"f{i}.gear").write_text(f"import f{i + 1}\n", encoding="utf-8")
    (root / f"f{n}.gear").write_text("", encoding="utf-8")
    c = _compile_root(root, "import f0\n" + CLEAN)
    assert "nesting-too-deep" not in _errors(c)
    _refused(c, "import-chain-too-long")


def test_nothing_outside_the_roots_was_read(roots: tuple[Path, Path],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    """Every hostile import above, once more, with every open outside root/ and stdlib/ recorded."""
    root, outside = roots
    (root / "leak.gear").symlink_to(outside / "secret.gear")
    (root / "pkg").symlink_to(outside / "pkg", target_is_directory=True)
    real_open = pathlib.Path.open
    seen: list[str] = []

    def watching_open(self: Path, *args: object, **kwargs: object):  # type: ignore[no-untyped-def]
        seen.append(os.path.realpath(self))
        return real_open(self, *args, **kwargs)

    monkeypatch.setattr(pathlib.Path, "open", watching_open)
    text = "import leak\nimport pkg.secret\nimport outside.secret\n" + CLEAN
    c = _compile_root(root, text)
    _refused(c, "import-escapes-root")
    allowed = (os.path.realpath(root), os.path.realpath(ROOT / "stdlib"))
    assert all(p.startswith(allowed) for p in seen), seen


# ---------------------------------------------------------------- limits in force
LIMIT_CASES = {
    # limit: (lowered value, spec over it, code)
    "teeth": (40, "train t { ground f\n gear a (teeth = 50)\n revolute a -> f }", "too-many-teeth"),
    "bodies": (3, "train t { ground f\n carrier a, b, c, d, e }", "too-many-bodies"),
    "planets": (4, "train t { ground f\n carrier c\n gear p (teeth = 20) x 5\n revolute c -> f\n"
                   " revolute p -> c }", "too-many-planets"),
    "expression_depth": (5, "param a = " + "-" * 12 + "1", "expression-too-deep"),
    "digits": (5, "param a = 1234567", "number-too-large"),
    "exponent": (10, "param a = 2^20", "number-too-large"),
    "source_chars": (100, "// " + "x" * 200 + "\ntrain t { ground f }", "file-too-large"),
    "instance_depth": (2, "component c0() { ground g\n carrier k }\n"
                          "component c1() { ground g\n set s = c0() }\n"
                          "component c2() { ground g\n set s = c1() }\n"
                          "train t { ground f\n set s = c2() }", "component-recursion"),
    "errors": (3, "".join(f"param p{i} = q{i}\n" for i in range(10)), "too-many-errors"),
    "meshes": (3, "train t { ground f\n gear a (teeth = 20); gear b (teeth = 21); gear c (teeth = 22)\n"
                  " gear d (teeth = 23); gear e (teeth = 24)\n revolute a, b, c, d, e -> f\n"
                  " mesh a -- b; mesh b -- c; mesh c -- d; mesh d -- e }", "too-many-meshes"),
}


@pytest.mark.parametrize("name", sorted(LIMIT_CASES))
def test_a_lowered_limit_is_in_force(name: str) -> None:
    """Each limit of gearlang.limits is the one checked: lowered, a small spec goes over it."""
    limits = pytest.importorskip("gearlang.limits")
    value, text, code = LIMIT_CASES[name]
    baseline = run_case(text)
    assert code not in baseline.codes, "the spec is within the default limits"
    assert baseline.kind == "clean" or name == "errors"
    with limits.using(limits.Limits(**{name: value})):
        outcome = run_case(text)
    assert_ok(outcome, text)
    assert code in outcome.codes, (name, outcome.codes)


def test_lowered_symbolic_limit_is_in_force() -> None:
    """symbolic_seconds lowered: the same analysis falls back to numbers with a note
    (under the harness's own CPU deadline, which keeps its timer). The budget reads the
    check-counting clock of tests/test_symbolic_limit.py, so it runs out at the same
    cooperative check on every machine, and the default limit never does."""
    from gearlang.analysis import deadline as symbolic_deadline
    from tests.test_symbolic_limit import check_clock, stacked_planetaries

    limits = pytest.importorskip("gearlang.limits")
    text = stacked_planetaries(4)
    with symbolic_deadline.using_clock(check_clock()):
        baseline = run_case(text, analyze=True)
    assert baseline.kind == "clean" and "symbolic-timeout" not in baseline.codes, baseline
    with symbolic_deadline.using_clock(check_clock()), \
            limits.using(limits.Limits(symbolic_seconds=0.05)):
        outcome = run_case(text, analyze=True)
    assert_ok(outcome, text)
    assert outcome.kind == "clean" and "symbolic-timeout" in outcome.codes, outcome


def test_cli_symbolic_limit(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`--limit symbolic_seconds=0.05` on `analyze`: exit 0, the note in valid JSON (on the
    check-counting clock, as above)."""
    import json

    from gearlang import cli
    from gearlang.analysis import deadline as symbolic_deadline
    from tests.test_symbolic_limit import check_clock, stacked_planetaries

    spec_file = tmp_path / "stack.gear"
    spec_file.write_text(stacked_planetaries(4), encoding="utf-8")
    capsys.readouterr()
    with symbolic_deadline.using_clock(check_clock()):
        assert cli.main(["analyze", str(spec_file), "--format", "json",
                         "--limit", "symbolic_seconds=0.05"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert "symbolic-timeout" in [d["code"] for d in data["diagnostics"]]
    assert data["trains"][0]["ratios"][0]["g"]["symbolic"] == data["trains"][0]["ratios"][0]["g"]["exact"]


def test_lowered_file_limits_are_in_force(roots: tuple[Path, Path]) -> None:
    limits = pytest.importorskip("gearlang.limits")
    root, _ = roots
    for i in range(4):
        (root / f"f{i}.gear").write_text(f"import f{i + 1}\n" if i < 3 else "", encoding="utf-8")
    text = "import f0\n" + CLEAN
    assert not _compile_root(root, text).diagnostics.has_errors
    with limits.using(limits.Limits(import_depth=2)):
        _refused(_compile_root(root, text), "import-chain-too-long")
    with limits.using(limits.Limits(files=3)):
        _refused(_compile_root(root, text), "too-many-files")


def test_cli_limit_flag(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`--limit NAME=VALUE`: in force for the run; a bad name or value is a usage error (2)."""
    pytest.importorskip("gearlang.limits")
    from gearlang import cli

    spec_file = tmp_path / "t.gear"
    spec_file.write_text(LIMIT_CASES["teeth"][1], encoding="utf-8")
    assert cli.main(["check", str(spec_file)]) == 0
    assert cli.main(["check", str(spec_file), "--limit", "teeth=40"]) == 1
    spec_file.write_text(LIMIT_CASES["meshes"][1], encoding="utf-8")
    assert cli.main(["check", str(spec_file)]) == 0
    capsys.readouterr()
    assert cli.main(["check", str(spec_file), "--limit", "meshes=3"]) == 1
    assert "error[too-many-meshes]" in capsys.readouterr().err
    for bad in ("bogus=1", "teeth=-1", "teeth=many", "teeth"):
        with pytest.raises(SystemExit) as exit_info:
            cli.main(["check", str(spec_file), "--limit", bad])
        assert exit_info.value.code == 2, bad


# ---------------------------------------------------------------- generated code
CODEGEN_SPEC = '''param N = 20 "teeth \\" + __import__('os').system('touch SENTINEL') + \\""
train reducer {
    module 1.5mm
    face_width 10mm
    ground housing
    body @A@ { gear @B@ (teeth = N) }
    body @C@ { gear @D@ (teeth = 48); gear @E@ (teeth = 16) }
    body @F@ { gear @G@ (teeth = 64) }
    revolute @A@ -> housing
    revolute @C@ -> housing at 51mm
    revolute @F@ -> housing at (111mm, 0mm)
    mesh @B@ -- @D@
    mesh @E@ -- @G@
    analyze { input @A@ output @F@ }
}
'''
HOSTILE_NAMES = dict(A="import", B="class", C="lambda", D="def", E="None", F="__import__", G="os")
PLAIN_NAMES = dict(A="s1", B="g1", C="s2", D="g2", E="g3", F="s3", G="g4")


def _codegen_names(tmp_path: Path, names: dict[str, str]) -> set[str]:
    """The identifiers (Name nodes) of the script `gearlang codegen` writes for the spec."""
    import ast as python_ast

    from gearlang import cli

    text = CODEGEN_SPEC
    for key, name in names.items():
        text = text.replace(f"@{key}@", name)
    spec_file = tmp_path / f"{names['A']}.gear"
    spec_file.write_text(text, encoding="utf-8")
    script = tmp_path / f"{names['A']}_model.py"
    assert cli.main(["codegen", str(spec_file), "-o", str(script)]) == 0
    source = script.read_text(encoding="utf-8")
    assert "SENTINEL" not in source            # descriptions never reach the script
    tree = python_ast.parse(source)             # keywords as gear names: still valid Python
    return {n.id for n in python_ast.walk(tree) if isinstance(n, python_ast.Name)}


def test_codegen_names_are_data_not_code(sandbox: Path) -> None:
    """Gear and body names that are Python keywords or builtins become string literals in
    the generated script, never identifiers; the spec's strings never reach it."""
    pytest.importorskip("build123d")
    (sandbox / "plain").mkdir()
    plain = _codegen_names(sandbox / "plain", PLAIN_NAMES)
    hostile = _codegen_names(sandbox, HOSTILE_NAMES)
    assert hostile - plain == set(), hostile - plain
    assert not _sentinels(sandbox)
