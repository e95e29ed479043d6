"""Mutation testing on a seeded, stratified sample of mutants (issue 13, item 2).

    python benchmarks/mutation.py --room analysis --sample 200 --seed 1          # run a sample
    python benchmarks/mutation.py --room semantics --sample 60 --seed 1
    python benchmarks/mutation.py --room profiles --sample 40 --seed 1          # build123d needed
    python benchmarks/mutation.py --room analysis --module kinematics.mobility --sample 0  # all
    python benchmarks/mutation.py --room analysis --list                        # counts per file
    python benchmarks/mutation.py --room analysis --sample 200 --seed 1 --report  # stored results
    python benchmarks/mutation.py --only gearlang.analysis.power.x_mesh_powers__mutmut_3

The mutants are mutmut 3's own (its libcst operators, `mutmut.mutation.file_mutation.
create_mutations`, named as mutmut names them: `<module>.x_<function>__mutmut_<n>`), but
only the sampled ones are written: mutmut itself writes every mutant of a room (hours on
two shared cores) and learns test coverage from a run of the whole selection. The sample:
each file of the room gets a share of `--sample` in proportion to its mutant count (at
least one, largest remainders), drawn with one `random.Random(seed)` over the files in
sorted order. Each mutant is the file rewritten with that one change in a scratch copy of
the checkout (mutants/sample/), run against the test files TESTS maps its module to, with
`-x -p no:xdist` (and `-k "not cad"` outside profiles), in a child forked from a process
that has sympy, lark, numpy and pytest loaded, killed after `--factor` times the unmutated
run of the same tests plus 20 s (a timeout counts as killed). Run the script under
`nice -n 10`. Results go to mutants/sample-results.json, keyed by the module's source
hash and the tests, so a rerun only runs what changed.
"""

from __future__ import annotations

import argparse
import compileall
import difflib
import functools
import hashlib
import importlib
import importlib.metadata
import json
import math
import os
import py_compile
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRATCH = ROOT / "mutants" / "sample"
RESULTS = ROOT / "mutants" / "sample-results.json"
LISTS = ROOT / "mutants" / "enumeration.json"
ROOMS = {"analysis": "gearlang/analysis", "semantics": "gearlang/semantics",
         "profiles": "gearlang/cad/profiles"}

# Module (dotted, below gearlang.; the longest matching prefix wins) -> the test files that
# check it, fastest killers first.
TESTS: dict[str, list[str]] = {
    "analysis": ["tests/test_kinematics.py", "tests/test_api.py"],
    "analysis.api": ["tests/test_api_cases.py", "tests/test_api.py", "tests/test_kinematics.py",
                     "tests/test_symbolic_limit.py::test_a_lowered_limit_gives_the_note"],
    "analysis.constraints": ["tests/test_mutants_constraints.py", "tests/test_constraints.py"],
    "analysis.constraints.assembly": ["tests/test_mutants_constraints.py", "tests/test_assembly_cases.py",
                                      "tests/test_constraints.py"],
    "analysis.constraints.shift": ["tests/test_coverage_shift.py", "tests/test_constraints.py"],
    "analysis.deadline": ["tests/test_symbolic_limit.py"],
    "analysis.geometry": ["tests/test_mutants_geometry.py", "tests/test_pairs_cases.py", "tests/test_pairs.py"],
    "analysis.geometry.inspection": ["tests/test_inspection.py"],
    "analysis.geometry.involute": ["tests/test_pairs.py", "tests/test_inspection.py"],
    "analysis.geometry.reverted": ["tests/test_mutants_geometry.py", "tests/test_pairs.py",
                                   "tests/test_constraints.py"],
    "analysis.geometry.worm": ["tests/test_mutants_geometry.py", "tests/test_worm.py"],
    "analysis.kinematics": ["tests/test_mutants_kinematics.py", "tests/test_kinematics.py", "tests/test_states.py"],
    "analysis.kinematics.states": [   # noncircular chains are the only callers of _rate
        "tests/test_mutants_kinematics.py", "tests/test_kinematics.py", "tests/test_states.py",
        "tests/test_noncircular.py::test_noncircular_chain_takes_each_g_at_its_own_driver_angle"],
    "analysis.kinematics.angles": ["tests/test_angles_cases.py", "tests/test_noncircular.py"],
    "analysis.kinematics.closure": ["tests/test_mutants_kinematics.py", "tests/test_kinematics.py",
                                    "tests/test_coefficients.py"],
    "analysis.kinematics.coefficients": ["tests/test_coefficients.py", "tests/test_kinematics.py"],
    "analysis.kinematics.graph": ["tests/test_mutants_kinematics.py", "tests/test_graph_cases.py",
                                  "tests/test_graph.py", "tests/test_kinematics.py", "tests/test_mobility.py"],
    "analysis.kinematics.instant_centers": ["tests/test_mutants_kinematics.py",
                                            "tests/test_instant_centers.py"],
    "analysis.kinematics.mobility": ["tests/test_mutants_mobility.py", "tests/test_mobility.py"],
    "analysis.kinematics.statics": ["tests/test_statics.py"],
    "analysis.losses": ["tests/test_mutants_losses.py", "tests/test_losses_cases.py", "tests/test_efficiency.py"],
    "analysis.noncircular": ["tests/test_noncircular.py"],
    "analysis.noncircular.compound": ["tests/test_compound_cases.py", "tests/test_noncircular.py"],
    "analysis.power": ["tests/test_power.py"],
    "analysis.measures": ["tests/test_requirements_cases.py", "tests/test_requirements.py"],
    "analysis.requirement_hints": ["tests/test_requirements_cases.py"],
    "analysis.requirements": ["tests/test_mutants_requirements.py", "tests/test_requirements_cases.py",
                              "tests/test_requirements.py"],
    "analysis.result": ["tests/test_result_cases.py", "tests/test_api.py", "tests/test_kinematics.py",
                        "tests/test_notebook.py::test_concise_reprs"],
    "semantics": ["tests/test_frontend.py", "tests/test_language_items.py", "tests/test_ui.py"],
    "semantics.checks": ["tests/test_language_items.py", "tests/test_frontend.py", "tests/test_ui.py"],
    "semantics.domains": ["tests/test_frontend.py", "tests/test_search_diagnostics.py", "tests/test_ui.py"],
    "semantics.expressions": ["tests/test_frontend.py", "tests/fuzz/test_fuzz_expressions.py", "tests/test_ui.py"],
    "semantics.mechanism": ["tests/test_gears_cases.py", "tests/test_meshes_cases.py",
                            "tests/test_frontend.py", "tests/test_language_items.py", "tests/test_ui.py"],
    "semantics.mechanism.worms": ["tests/test_worm.py", "tests/test_frontend.py", "tests/test_ui.py"],
    "semantics.requirements": ["tests/test_requirements_cases.py", "tests/test_requirements.py",
                               "tests/test_frontend.py", "tests/test_ui.py"],
    "semantics.scope": ["tests/test_scope_cases.py", "tests/test_frontend.py",
                        "tests/test_language_items.py", "tests/test_ui.py"],
    "semantics.search": ["tests/test_search_cases.py", "tests/test_search_diagnostics.py",
                         "tests/test_frontend.py", "tests/test_ui.py"],
    "cad.profiles": ["tests/test_cad.py", "tests/test_cad_outlines.py"],
    "cad.profiles.noncircular": ["tests/test_cad_noncircular.py"],
    "cad.profiles.rack": ["tests/test_cad_noncircular.py"],
    "cad.profiles.wave": ["tests/test_cad_harmonic.py"],
}

# Survivors judged equivalent (no test can tell them from the code), with the reason.
EQUIVALENT: dict[str, str] = {
    "gearlang.analysis.geometry.internal.x_fouling__mutmut_6":
        "`>` for `>=` against r_a2 (1 - 1e-12): equality r_a1 - a = r_a2 already lies past the "
        "shrunk bound, so only r_a1 - a = r_a2 (1 - 1e-12) exactly tells them apart",
    "gearlang.analysis.constraints.conditions.x_check_train__mutmut_3":
        "Context(train, None): without the kinematics' pairs Context.operating runs "
        "analyze_pairs itself, whose zero-backlash distances do not read the analysis",
    "gearlang.analysis.constraints.phasing.x_phase_rows__mutmut_69":
        "_body_index(train, None, ...): _body_index never reads its `cluster` argument",
    "gearlang.analysis.constraints.phasing.x_integer_left_kernel__mutmut_5":
        "p = 1 for 0 when there are no rows: with m = 0 no row is read and the basis "
        "range(pivot, m) is empty whatever p is",
    "gearlang.analysis.constraints.planet_sets.x_find_clusters__mutmut_28":
        "`or` -> `and` in the guard on a mesh's gears: both ends of every mesh are gears "
        "of the train (the front end resolves them), so the guard is never true either way",
    "gearlang.analysis.kinematics.graph.x_find_carrier__mutmut_43":
        "`da >= db` for `da > db`: with equal depths both bases are at one depth, so neither is "
        "the other's ancestor (equal bases returned above) and both choices return None",
    "gearlang.analysis.losses.train.x__skipped__mutmut_22":
        "the help's example param `Ns` written `ns`: an arbitrary example name, valid gearlang "
        "either way, that names no param of the user's file",
    "gearlang.analysis.losses.factors.x_mesh_efficiencies__mutmut_139":
        "MeshEfficiency(..., loss_factor=None): nothing reads the field (the pair's H_V row and "
        "its JSON take the local `factor`), and mesh_efficiencies is the losses room's own",
    "gearlang.semantics.mechanism.meshes.x__gear_of__mutmut_23":
        "`body.gears if body or True`: the accumulator holds every body and the ground, so a "
        "member of kind body or ground always finds its body (`mesh frame -- b` is tested)",
    "gearlang.semantics.order.x_names_used__mutmut_25":
        "the walk also enters each node's `span`: a Span holds positions, never a NameExpr, "
        "so the names found are the same",
    "gearlang.cad.profiles.rack.x_rack_outline__mutmut_63":
        "`points[2:1] = []` for `points[1:1] = []`: both assign nothing to an empty slice "
        "(the line is a no-op either way)",
}

PYTEST_ARGS = ["-x", "-q", "-p", "no:xdist", "-p", "no:cacheprovider", "-W", "ignore",
               "--no-header", "-rfE"]
PRELOAD = ["numpy", "sympy", "mpmath", "lark", "networkx", "hypothesis", "pytest", "_pytest"]
DETECTED = {"killed", "timeout"}


@dataclass(frozen=True)
class Mutant:
    """One mutant: mutmut's name for it, its file and line, and its place in the file's list."""
    name: str
    path: str
    line: int
    index: int


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The 95 % Wilson score interval of a proportion k/n (better than k/n +- 1.96 s near 1)."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def module_of(path: str) -> str:
    """gearlang/analysis/kinematics/closure.py -> analysis.kinematics.closure."""
    return path.removeprefix("gearlang/").removesuffix(".py").replace("/", ".")


def tests_for(path: str) -> list[str]:
    """The test files of a module: its own entry in TESTS, else its nearest folder's."""
    parts = module_of(path).split(".")
    for n in range(len(parts), 0, -1):
        if ".".join(parts[:n]) in TESTS:
            return TESTS[".".join(parts[:n])]
    raise KeyError(path)


@functools.lru_cache(maxsize=None)
def enumerate_file(path: str):  # type: ignore[no-untyped-def]
    """mutmut's mutations of one file, in its order: (module, [(mutant, original, mutated)])."""
    from libcst.metadata import PositionProvider
    from mutmut.mutation.file_mutation import create_mutations
    from mutmut.mutation.trampoline_templates import mangle_function_name

    import libcst as cst

    source = (ROOT / path).read_text(encoding="utf-8")
    module, mutations, _, _ = create_mutations(path, source)
    wrapper = cst.MetadataWrapper(module, unsafe_skip_copy=True)
    positions = wrapper.resolve(PositionProvider)
    owners: dict[int, str] = {}
    for statement in module.body:
        if isinstance(statement, cst.FunctionDef):
            owners[id(statement)] = mangle_function_name(name=statement.name.value, class_name=None)
        elif isinstance(statement, cst.ClassDef) and isinstance(statement.body, cst.IndentedBlock):
            for method in statement.body.body:
                if isinstance(method, cst.FunctionDef):
                    owners[id(method)] = mangle_function_name(name=method.name.value,
                                                              class_name=statement.name.value)
    count: dict[str, int] = {}
    found = []
    prefix = "gearlang." + module_of(path)
    for mutation in mutations:
        owner = mutation.contained_by_top_level_function
        if owner is None or id(owner) not in owners:
            continue   # mutmut only mutates inside top-level functions and methods
        key = owners[id(owner)]
        count[key] = count.get(key, 0) + 1
        where = positions.get(mutation.original_node)
        mutant = Mutant(f"{prefix}.{key}__mutmut_{count[key]}", path,
                        where.start.line if where else 0, len(found))
        found.append((mutant, mutation.original_node, mutation.mutated_node))
    return module, found


def mutants_of(path: str, cache: dict[str, dict]) -> list[Mutant]:
    """The file's mutants (names and lines), from mutants/enumeration.json while its source
    is unchanged: listing a room takes libcst a couple of minutes."""
    key = fingerprint(path)
    if cache.get(path, {}).get("fingerprint") != key:
        cache[path] = {"fingerprint": key,
                       "mutants": [[m.name, m.line] for m, _, _ in enumerate_file(path)[1]]}
    return [Mutant(name, path, line, i) for i, (name, line) in enumerate(cache[path]["mutants"])]


def mutated_source(path: str, index: int) -> str:
    """The file's text with its index-th mutation applied (and only that one)."""
    from mutmut.mutation.file_mutation import deep_replace

    module, found = enumerate_file(path)
    _, original, mutated = found[index]
    return deep_replace(module, original, mutated).code  # type: ignore[union-attr]


def room_files(room: str, module: str | None) -> list[str]:
    """The room's files (gearlang/analysis/**.py), or the one `module` of it."""
    files = sorted(str(p.relative_to(ROOT)) for p in (ROOT / ROOMS[room]).rglob("*.py"))
    if module:
        files = [f for f in files if f == f"{ROOMS[room]}/{module.replace('.', '/')}.py"]
    return files


def stratified(by_file: dict[str, list[Mutant]], size: int, seed: int) -> list[Mutant]:
    """A share of `size` per file, in proportion to its mutants, at least one each."""
    files = [f for f in sorted(by_file) if by_file[f]]
    total = sum(len(by_file[f]) for f in files)
    if size <= 0 or size >= total:
        return [m for f in files for m in by_file[f]]
    quota = {f: 1 for f in files}
    spare = max(size - len(files), 0)
    exact = {f: spare * len(by_file[f]) / total for f in files}
    for f in files:
        quota[f] += int(exact[f])
    left = size - sum(quota.values())
    for f in sorted(files, key=lambda f: (-(exact[f] - int(exact[f])), f))[:max(left, 0)]:
        quota[f] += 1
    rng = random.Random(seed)
    picked: list[Mutant] = []
    for f in files:
        picked.extend(sorted(rng.sample(by_file[f], min(quota[f], len(by_file[f]))),
                             key=lambda m: m.index))
    return picked


def prepare_scratch() -> None:
    """Copy the checkout's files (tracked and new, as they are now) to mutants/sample/ and
    compile gearlang/ to hash-checked bytecode, so a mutated file is always recompiled."""
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT,
                            check=True, capture_output=True).stdout.decode().split("\0")
    if SCRATCH.exists():
        shutil.rmtree(SCRATCH)
    for name in filter(None, listed):
        source = ROOT / name
        if name.startswith("mutants/") or not source.is_file():
            continue
        target = SCRATCH / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(source, target)
    compileall.compile_dir(str(SCRATCH / "gearlang"), quiet=1,
                           invalidation_mode=py_compile.PycInvalidationMode.CHECKED_HASH)


def run_tests(tests: list[str], extra: list[str], timeout: float, log: Path) -> tuple[str, float, str]:
    """Run pytest on `tests` in a forked child in mutants/sample/: (status, seconds, killer)."""
    start = time.monotonic()
    pid = os.fork()
    if pid == 0:   # the child: a fresh gearlang from the scratch copy, the libraries already loaded
        code = 3
        try:
            os.setpgid(0, 0)
            fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            os.chdir(SCRATCH)
            sys.path[:] = [str(SCRATCH), str(SCRATCH / "tests")] + [
                p for p in sys.path if p and Path(p).resolve() not in (ROOT, ROOT / "benchmarks")]
            os.environ["PYTHONPATH"] = str(SCRATCH)
            os.environ.setdefault("GEARLANG_FUZZ_EXAMPLES", "60")   # per fuzz test in a selection
            import pytest
            code = int(pytest.main([*PYTEST_ARGS, *extra, *tests]))
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)
    status = ""
    while True:
        done, wait_status = os.waitpid(pid, os.WNOHANG)
        if done:
            code = os.waitstatus_to_exitcode(wait_status)
            status = {0: "survived", 1: "killed", 2: "killed", 5: "no tests"}.get(code, f"error {code}")
            break
        if time.monotonic() - start > timeout:
            try:
                os.killpg(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            os.waitpid(pid, 0)
            status = "timeout"
            break
        time.sleep(0.05)
    text = log.read_text(encoding="utf-8", errors="replace") if log.exists() else ""
    killer = next((line.split(" - ")[0].removeprefix("FAILED ").strip()
                   for line in text.splitlines() if line.startswith(("FAILED ", "ERROR "))), "")
    return status, time.monotonic() - start, killer


def load_results() -> dict[str, dict]:
    return json.loads(RESULTS.read_text(encoding="utf-8")) if RESULTS.exists() else {}


def save_results(results: dict[str, dict]) -> None:
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(results, indent=1, sort_keys=True, ensure_ascii=False),
                       encoding="utf-8")


def fingerprint(*paths: str) -> str:
    """The files' sources: a stored mutant's name holds for its module's source (a test
    added later cannot revive a killed mutant; `--survivors` reruns the others), a
    baseline for its test files'."""
    digest = hashlib.sha256()
    for path in paths:
        digest.update(path.encode() + (ROOT / path.split("::")[0]).read_bytes())
    return digest.hexdigest()[:16]


def diff(path: str, index: int) -> str:
    before = (ROOT / path).read_text(encoding="utf-8").splitlines()
    after = mutated_source(path, index).splitlines()
    lines = difflib.unified_diff(before, after, path, path, n=0, lineterm="")
    return "\n".join(line for line in lines if not line.startswith(("---", "+++")))


def run(picked: list[Mutant], room: str, factor: float, results: dict[str, dict],
        again: str) -> None:
    """Baseline each test selection on the unmutated copy, then run every picked mutant not
    run yet on this source (`again`: "survived" reruns the survivors, "all" every one)."""
    extra = [] if room == "profiles" else ["-k", "not cad"]
    prepare_scratch()
    plugins = [e.module for e in importlib.metadata.entry_points(group="pytest11")]
    for name in PRELOAD + plugins + (["build123d"] if room == "profiles" else []):
        importlib.import_module(name)   # loaded once here, not in every child
    logs = ROOT / "mutants" / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    baseline: dict[str, dict] = results.setdefault("__baselines__", {})
    def stale(m: Mutant) -> bool:
        r = results.get(m.name, {})
        return (r.get("fingerprint") != fingerprint(m.path) or again == "all"
                or (again == "survived" and r["status"] == "survived"))

    todo = [m for m in picked if stale(m)]
    random.Random(-len(todo)).shuffle(todo)   # any prefix of a stopped run is a random draw
    for m in todo:
        tests = tests_for(m.path)
        key, sources = " ".join(tests), fingerprint(*tests)
        if baseline.get(key, {}).get("fingerprint") != sources:
            status, seconds, killer = run_tests(tests, extra, 3600, logs / "baseline.log")
            print(f"baseline {key}: {status} in {seconds:.1f} s", flush=True)
            if status != "survived":
                raise SystemExit(f"the unmutated code fails {killer or tests} ({status}): "
                                 f"see {logs / 'baseline.log'}")
            baseline[key] = {"seconds": round(seconds, 1), "fingerprint": sources}
        target = SCRATCH / m.path
        original = target.read_bytes()
        target.write_text(mutated_source(m.path, m.index), encoding="utf-8")
        try:
            status, seconds, killer = run_tests(tests, extra, factor * baseline[key]["seconds"] + 20,
                                                logs / f"{m.name}.log")
        finally:
            target.write_bytes(original)
        results[m.name] = {"status": status, "seconds": round(seconds, 1), "killer": killer,
                           "fingerprint": fingerprint(m.path), "path": m.path,
                           "line": m.line, "tests": tests}
        save_results(results)
        print(f"{status:9} {seconds:6.1f} s  {m.name}  (line {m.line}) {killer}", flush=True)


def score_line(label: str, rows: list[dict]) -> str:
    ran = [r for r in rows if r["status"] in DETECTED | {"survived"}]
    killed = sum(r["status"] in DETECTED for r in ran)
    equivalent = sum(r["status"] == "survived" and r["name"] in EQUIVALENT for r in ran)
    low, high = wilson(killed, len(ran))
    n_eq = len(ran) - equivalent
    low_eq, high_eq = wilson(killed, n_eq)
    raw = f"{killed}/{len(ran)} = {100 * killed / max(len(ran), 1):.1f} % ({100 * low:.1f} ... {100 * high:.1f})"
    eq = f"{killed}/{n_eq} = {100 * killed / max(n_eq, 1):.1f} % ({100 * low_eq:.1f} ... {100 * high_eq:.1f})"
    return f"| {label} | {len(rows)} | {killed} | {len(ran) - killed - equivalent} | {equivalent} | {raw} | {eq} |"


def report(picked: list[Mutant], results: dict[str, dict], room: str, seed: int) -> int:
    """Print the score per file and for the room (markdown rows), then each survivor's diff."""
    rows = []
    for m in picked:
        r = dict(results.get(m.name, {"status": "not run"}), name=m.name, path=m.path)
        if r.get("fingerprint") != fingerprint(m.path):
            r["status"] = "not run"
        rows.append(r)
    print(f"\n{len(picked)} mutants of {ROOMS[room]} (seed {seed}); killed includes timeouts; "
          "score raw, then with the equivalent mutants left out (95 % Wilson interval)\n")
    print("| file | mutants | killed | alive | equivalent | raw score | non-equivalent score |")
    print("|---|---|---|---|---|---|---|")
    for path in sorted({r["path"] for r in rows}):
        print(score_line(path.removeprefix("gearlang/"), [r for r in rows if r["path"] == path]))
    print(score_line(f"**{ROOMS[room].removeprefix('gearlang/')}**", rows))
    missing = [r["name"] for r in rows if r["status"] not in DETECTED | {"survived"}]
    if missing:
        print(f"\nnot run or errored ({len(missing)}): " + ", ".join(
            f"{r['name']} [{r['status']}]" for r in rows if r["name"] in missing))
    for m, r in zip(picked, rows):
        if r["status"] == "survived":
            why = EQUIVALENT.get(m.name)
            print(f"\n{m.name} (line {m.line}){' EQUIVALENT: ' + why if why else ''}")
            print(diff(m.path, m.index))
    return 0 if not missing else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--room", choices=sorted(ROOMS), default="analysis")
    parser.add_argument("--module", help="only this module of the room (dotted, e.g. kinematics.closure)")
    parser.add_argument("--sample", type=int, default=200, help="mutants drawn (0: every one)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--factor", type=float, default=3.0,
                        help="timeout: this many times the unmutated run, plus 20 s")
    parser.add_argument("--list", action="store_true", help="only count the mutants per file")
    parser.add_argument("--report", action="store_true", help="only print the stored results")
    parser.add_argument("--survivors", action="store_true", help="rerun the sample's survivors")
    parser.add_argument("--only", nargs="+", metavar="NAME", help="run these mutants (any room)")
    args = parser.parse_args(argv)
    os.chdir(ROOT)
    cache = json.loads(LISTS.read_text(encoding="utf-8")) if LISTS.exists() else {}
    if args.only:   # the files named by the mutants: <module>.x_<function>__mutmut_<n>
        paths = sorted({re.split(r"\.x[_ǁ]", n)[0].replace(".", "/") + ".py" for n in args.only})
        rooms = {r for r in ROOMS if all(p.startswith(ROOMS[r] + "/") for p in paths)}
        if len(rooms) != 1 or not all((ROOT / p).is_file() for p in paths):
            parser.error("--only takes mutant names of one room")
        args.room = rooms.pop()
        by_file = {p: mutants_of(p, cache) for p in paths}
        picked = [m for ms in by_file.values() for m in ms if m.name in set(args.only)]
    else:
        by_file = {f: mutants_of(f, cache) for f in room_files(args.room, args.module)}
        picked = stratified(by_file, args.sample, args.seed)
    LISTS.parent.mkdir(parents=True, exist_ok=True)
    LISTS.write_text(json.dumps(cache, ensure_ascii=False), encoding="utf-8")
    if args.list:
        for f, ms in sorted(by_file.items()):
            print(f"{len(ms):6} {f}")
        print(f"{sum(map(len, by_file.values())):6} in all")
        return 0
    results = load_results()
    if not args.report:
        again = "all" if args.only else "survived" if args.survivors else ""
        run(picked, args.room, args.factor, results, again)
    return report(picked, results, args.room, args.seed)


if __name__ == "__main__":
    sys.exit(main())
