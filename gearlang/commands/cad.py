"""`gearlang cad` and `gearlang codegen`: compile, check for CAD errors before any
geometry, lay out, build (with a progress display on a terminal), verify, export.

The steps are gearlang.cad's (layout.build.prepare, checks.refusals, solids.assembly,
checks.meshes, export.formats, codegen); this module holds only the command lines, and
imports gearlang.cad (so build123d) only inside the commands."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from gearlang.atomic import write_text
from gearlang.cad.arguments import parse_angle
from gearlang.commands.common import (EXIT_ERRORS, EXIT_OK, EXIT_USAGE, LOADED, STDIN, compile_input,
                                      include_paths, missing_extra, unknown_train, usage, use_colour)
from gearlang.commands.outputs import clash, file_problem
from gearlang.diagnostics import Diagnostic

CAD_SUFFIXES = (".step", ".stp", ".stl", ".gltf", ".glb", ".dxf", ".svg")
"""The -o suffixes `cad` writes (gearlang.cad.export.formats.FORMATS, known here without
build123d, so a wrong one is said at once)."""

if TYPE_CHECKING:  # gearlang.model loads sympy: not before the progress display is up
    from types import TracebackType

    from rich.progress import Progress as RichProgress, TaskID

    from gearlang.cad.solids.assembly import SolidCache
    from gearlang.model import Model, Train



def _render(diagnostics: list[Diagnostic], args: argparse.Namespace) -> None:
    """Diagnostics as text on stderr, and kept on `args.shown` for `--format json`."""
    from gearlang.diagnostics.render import render_all
    args.__dict__.setdefault("shown", []).extend(diagnostics)
    if diagnostics:
        sys.stderr.write(render_all(diagnostics, use_colour(args.color)))


def _refusal(args: argparse.Namespace, status: int) -> int:
    """With `--format json`, what stopped the build as JSON on stdout; returns `status`."""
    if getattr(args, "format", "text") == "json":
        print(json.dumps({"file": args.file, "ok": False,
                          "diagnostics": [d.to_json() for d in getattr(args, "shown", [])]}, indent=2))
    return status


def _load(args: argparse.Namespace, progress: Callable[[str], None] = lambda message: None,
          ) -> tuple[Model | None, Train | None, int]:
    """Compile the file (`-`: standard input) and pick the train; diagnostics printed;
    (model, train, status)."""
    compilation = compile_input(args.file, include_paths(args))
    progress("checking for CAD")
    diagnostics = list(compilation.diagnostics)
    if compilation.model is None or compilation.diagnostics.has_errors:
        _render(diagnostics, args)
        return None, None, EXIT_ERRORS
    model = compilation.model
    if not model.trains:
        _render(diagnostics, args)
        sys.stderr.write(f"gearlang: error: {args.file} declares no `train`; there is nothing to "
                         f"build (its components are built where a train instantiates them)\n")
        return None, None, EXIT_USAGE
    if args.train is None and len(model.trains) > 1:   # one train a build: say which, and how to get the others
        others = ", ".join(f"`--train {t.name}`" for t in model.trains[1:])
        sys.stderr.write(f"gearlang: note: {args.file} has {len(model.trains)} trains; this is "
                         f"`{model.trains[0].name}`, the first ({others} for the others)\n")
    try:
        train = model.train(args.train)
    except KeyError:
        _render(diagnostics + [unknown_train(args.train, [t.name for t in model.trains])], args)
        return None, None, EXIT_USAGE
    state = getattr(args, "state", None)
    if state is not None and state not in {s.name for s in train.states}:
        _render(diagnostics, args)
        names = ", ".join(f"`{s.name}`" for s in train.states) or "none"
        sys.stderr.write(f"gearlang: error: no state `{state}` in train `{train.name}` (states: {names})\n")
        return None, None, EXIT_USAGE
    from gearlang.cad.layout.mapping import cad_diagnostics
    diagnostics += cad_diagnostics(train)   # codegen writes every train cad builds
    from gearlang.cad.checks.refusals import analysis_errors
    diagnostics += analysis_errors(model, train)
    _render(diagnostics, args)
    if any(d.severity.value == "error" for d in diagnostics):
        return None, None, EXIT_ERRORS
    return model, train, EXIT_OK


class Progress:
    """On a terminal, from the command's first second: the step, a bar of work units done
    out of the total (compile, checks, loading build123d, layout, each gear solid, each
    solid and mesh checked, the write), elapsed time and an ETA. Silent otherwise."""

    def __init__(self, enabled: bool, total: int = 0):
        self.enabled = enabled
        self._progress: RichProgress | None = None
        self._task: TaskID | None = None
        self.done = 0
        self.total = total

    def __enter__(self) -> "Progress":
        if self.enabled:
            from rich.console import Console
            from rich.progress import (BarColumn, MofNCompleteColumn, Progress as RichProgress,
                                       SpinnerColumn, TextColumn, TimeElapsedColumn,
                                       TimeRemainingColumn)
            self._progress = RichProgress(SpinnerColumn(), TextColumn("{task.description}"),
                                          BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                                          TextColumn("eta"), TimeRemainingColumn(),
                                          console=Console(stderr=True), transient=True)
            self._progress.__enter__()
            self._task = self._progress.add_task("compiling", total=self.total or None)
        return self

    def expect(self, units: int) -> None:
        """`units` more steps of work are now known to lie ahead."""
        self.total += units
        self._show()

    def __call__(self, message: str, advance: int = 1) -> None:
        """One unit done (`advance`: so many); `message` says what is being done now."""
        self.done += advance
        self.total = max(self.total, self.done)  # an estimate never claims more done than there is
        self._show(message)

    def finish(self, upto: int) -> None:
        """A stage is over: count its units as done even where they made no callback."""
        if self.done < upto:
            self("", upto - self.done)

    def _show(self, message: str | None = None) -> None:
        if self._progress is not None and self._task is not None:   # both set by __enter__
            self._progress.update(self._task, completed=self.done, total=self.total or None,
                                  description=message or None)   # None: the description stays

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 trace: TracebackType | None) -> None:
        if self._progress is not None:
            self._progress.__exit__(kind, value, trace)


STAGES = ("compiling", "checking for CAD", "loading build123d", "laying out")
"""The work before the first solid, one progress unit each."""


def _solid_units(layout) -> int:
    """Gear instances to build (each a unit), as gearlang.cad.solids.assembly walks them."""
    return sum(len(p.gears) for p in layout.bodies.values())


def _mesh_units(layout, steps: int = 3) -> int:
    """The mesh checks gearlang.cad.checks.meshes runs: each in-mesh instance pair at each
    angle (the harmonic mesh at `steps` poses)."""
    from gearlang.cad.checks.meshes import noncircular_angles
    from gearlang.cad.layout.placement import mesh_instances
    flexible = {(m.a, m.b) for m in layout.train.meshes if m.carrier is not None}
    units = 0
    for pair in layout.pairs:
        if (pair.a, pair.b) in flexible:
            units += steps
            continue
        angles = len(noncircular_angles(layout, pair)) if pair.a in layout.noncircular else steps
        units += angles * len(mesh_instances(layout, pair))
    return units


def _counting_cache(progress: Callable[[str], None]) -> SolidCache:
    """A SolidCache whose every gear instance (a cache hit too) advances the progress."""
    from gearlang.cad.solids.assembly import SolidCache

    class Counting(SolidCache):
        def gear(self, spec, label):
            shape = super().gear(spec, label)
            progress(f"built `{label}`")
            return shape
    return Counting()


def run_cad(args: argparse.Namespace) -> int:
    angle = parse_angle(args.at)
    if angle is None:
        return usage("cad", f"--at wants a finite angle like 15deg (within a million turns), "
                                f"not {args.at!r}")
    if getattr(args, "keep", False) and not args.check:
        return usage("cad", "--keep writes -o when --check fails, so it goes with --check: "
                            "gearlang cad FILE --check --keep -o out.step")
    outputs: list[str] = list(args.output or [])
    if STDIN in outputs:
        return usage("cad", "-o - is refused: STEP, STL and glTF are written as files whose "
                            "suffix picks the format; name one, e.g. -o out.step")
    twice = next((o for i, o in enumerate(outputs) if o in outputs[:i]), None)
    if twice is not None:
        return usage("cad", f"-o {twice} is given twice: name each output once")
    for output in outputs:   # before the 10 s of build123d and the build: a typo costs a second
        suffix = Path(output).suffix.lower()
        if suffix not in CAD_SUFFIXES:
            return usage("cad", f"-o {output}: its suffix picks the format; name a "
                                f"{', '.join(CAD_SUFFIXES)} file, e.g. -o out.step")
        refused = file_problem(output, "cannot-write-file", "the solids", f"out{suffix}") or \
            clash(output, [args.file], f"out{suffix}")
        if refused is not None:
            _render([refused], args)
            return _refusal(args, EXIT_USAGE)
    started = time.perf_counter()
    stages: dict[str, float] = {}
    with Progress(sys.stderr.isatty() and args.format == "text",
                  len(STAGES) + len(outputs)) as shown:
        # the spec first: its errors come in a second, not after build123d's five
        shown("compiling", 0)
        model, train, status = _load(args, shown)
        if train is None:
            return _refusal(args, status)
        assert model is not None  # _load: a train comes with its model
        refused = next((r for o in outputs if (r := clash(o, LOADED, "out.step")) is not None), None)
        if refused is not None:   # a file the spec imports
            _render([refused], args)
            return _refusal(args, EXIT_USAGE)
        compiled = time.perf_counter()
        shown("loading build123d")
        missing = missing_extra("cad", "cad")
        if missing is not None:
            _render([missing], args)
            return _refusal(args, EXIT_USAGE)
        stages["loading build123d"] = time.perf_counter() - compiled
        for output in outputs:
            problem = _output_problem(output)   # the export formats need build123d
            if problem:
                return usage("cad", problem)
        from gearlang.cad.solids.assembly import build_parts
        from gearlang.cad.checks.refusals import CadTooSlow, deadline, too_slow
        shown("laying out")
        layout = _refused_or_prepared(args, model, train)
        if layout is None:
            return _refusal(args, EXIT_ERRORS)
        shown("building solids")
        stages["compiling and laying out"] = time.perf_counter() - started - stages["loading build123d"]
        solids = _solid_units(layout)
        checks = len(layout.bodies) + _mesh_units(layout) if args.check else 0
        shown.expect(solids + checks)  # every unit is known once laid out
        progress = deadline(shown)
        building = time.perf_counter()
        try:
            parts = build_parts(layout, angle, _counting_cache(progress))
            shown.finish(len(STAGES) + solids)
            built = stages["building"] = time.perf_counter() - building
            summary: dict[str, object] = {"train": train.name, "at_deg": math.degrees(angle),
                                          "bodies": [p.name for p in parts],
                                          "build_seconds": round(built, 3)}
            ok = True
            if args.check:
                checking = time.perf_counter()
                ok = _check(layout, parts, summary, progress)
                shown.finish(len(STAGES) + solids + checks)
                stages["checking"] = time.perf_counter() - checking
        except CadTooSlow as stopped:
            _render([too_slow(layout, str(stopped))], args)
            return _refusal(args, EXIT_ERRORS)
        if outputs and (ok or getattr(args, "keep", False)):
            written = _write_outputs(outputs, parts, train.name, layout, angle, shown, args)
            if written is None:
                return _refusal(args, EXIT_USAGE)
            stages["writing"] = sum(w.pop("seconds") for w in written)
            summary.update(written[0])   # the first -o: `output`, `format` (and `left_out`)
            if len(written) > 1:
                summary["outputs"] = written
        elif outputs:
            summary["output"] = None
            sys.stderr.write(f"gearlang: {', '.join(outputs)} not written: --check failed "
                             "(add --keep to write the solids anyway)\n")
    summary["total_seconds"] = round(time.perf_counter() - started, 3)
    summary["stage_seconds"] = {k: round(v, 3) for k, v in stages.items()}
    if args.format == "json":
        summary["diagnostics"] = [d.to_json() for d in getattr(args, "shown", [])]
        summary["notes"] = list(layout.notes)   # what the text summary prints as `note:` lines
        print(json.dumps(summary, indent=2))
    else:
        _print_summary(summary, layout)
    return EXIT_OK if ok else EXIT_ERRORS


def _write_outputs(outputs: list[str], parts, name: str, layout, angle: float, shown,
                   args: argparse.Namespace) -> list[dict] | None:
    """Each -o from the one build, in order: {output, format, seconds (, left_out)}; None
    after rendering `cannot-write-file` (the files written before it stay, each whole)."""
    from gearlang.cad.export.formats import export
    written: list[dict] = []
    for output in outputs:
        shown(f"writing {output}", 0)
        start = time.perf_counter()
        try:
            fmt = export(parts, name, output, layout, angle)
        except OSError as exc:
            from gearlang.diagnostics import error
            _render([error("cannot-write-file", f"cannot write `{output}`: {exc.strerror or exc}",
                           None, help="create the folder first, or choose a writable path for -o")], args)
            return None
        entry: dict = {"output": output, "format": fmt, "seconds": time.perf_counter() - start}
        if fmt in ("dxf", "svg"):
            from gearlang.cad.export.sections import left_out
            entry["left_out"] = left_out(layout)
        written.append(entry)
        shown("written")
    return written


def _output_problem(output: str) -> str | None:
    """Why `-o output` cannot be written (a usage error), or None; needs the `cad` extra."""
    from gearlang.cad.export.formats import FORMATS
    from gearlang.cad.export.step_writer import source_date_epoch
    try:
        source_date_epoch()
    except ValueError as exc:
        return str(exc)
    if Path(output).suffix.lower() not in FORMATS:
        return f"{output}: use .step, .stl, .gltf, .glb, .dxf or .svg"
    return None


def _refused_or_prepared(args: argparse.Namespace, model: Model, train: Train):
    """The layout, or None after printing why it must not be built (gearlang.cad.checks.refusals);
    warnings are printed either way."""
    from gearlang.cad.checks.refusals import layout_diagnostics
    from gearlang.cad.layout.build import prepare
    layout = prepare(model, train, getattr(args, "state", None))
    problems = layout_diagnostics(layout, parse_angle(getattr(args, "at", "0deg")) or 0.0)
    _render(problems, args)
    if any(d.severity.value == "error" for d in problems):
        return None
    return layout


def _check(layout, parts, summary: dict, progress) -> bool:
    from gearlang.cad.checks.meshes import check_meshes
    from gearlang.cad.layout.phases import assembly_condition
    from gearlang.cad.checks.verify import check_solid
    solids = []
    ok = True
    for part in parts:
        c = check_solid(part.shape)
        progress(f"checked `{part.name}`")
        ok &= c.ok
        solids.append({"body": part.name, "valid": c.valid, "closed": c.closed,
                       "volume_mm3": round(c.volume, 6)})
    meshes = []
    for report in check_meshes(layout, 3, progress):
        ok &= report.ok
        f = report.figures
        meshes.append({"a": report.a, "b": report.b, "at_deg": round(math.degrees(report.angle), 4),
                       "overlap_mm3": f.overlap_volume, "overlap_relative": f.relative_overlap,
                       "min_distance_mm": f.min_distance,
                       "expected_distance_mm": report.expected_distance, "ok": report.ok})
    conditions = assembly_condition(layout)
    phases = [{"planet": name, "phase_error_pitches": err} for name, err in conditions]
    for _, err in conditions:
        ok &= abs(err) < 1e-6
    summary["check"] = {"ok": ok, "solids": solids, "meshes": meshes, "assembly": phases}
    return ok


def _print_summary(summary: dict, layout) -> None:
    stages = ", ".join(f"{name} {seconds:.1f} s" for name, seconds in summary["stage_seconds"].items())
    count = len(summary["bodies"])
    print(f"train `{summary['train']}` at {summary['at_deg']:g} deg: "
          f"{count} bod{'y' if count == 1 else 'ies'} built; {summary['total_seconds']:.1f} s in all ({stages})")
    for note in layout.notes:
        print(f"  note: {note}")
    check = summary.get("check")
    if check:
        for s in check["solids"]:
            print(f"  solid {s['body']:<16} valid={s['valid']} closed={s['closed']} "
                  f"volume={s['volume_mm3']:.3f} mm^3")
        for m in check["meshes"]:
            print(f"  mesh  {m['a']} -- {m['b']} at {m['at_deg']:8.4f} deg: overlap "
                  f"{m['overlap_relative']:.2e} of the smaller, min distance "
                  f"{m['min_distance_mm'] * 1000:.4f} um (expected "
                  f"{m['expected_distance_mm'] * 1000:.4f} um) {'ok' if m['ok'] else 'FAIL'}")
        for p in check["assembly"]:
            print(f"  phase {p['planet']}: tooth-in-space error {p['phase_error_pitches']:.2e} pitches")
        print("check: " + ("all passed" if check["ok"] else "FAILED"))
    if summary.get("output"):
        for entry in summary.get("outputs", [summary]):
            print(f"wrote {entry['output']} ({entry['format']})")
            for gear in entry.get("left_out", []):
                print(f"  note: `{gear}` has no planar outline (a bevel, worm or flexspline): "
                      "left out of it")
    elif "output" not in summary:   # no -o: the solids were built to see that they build
        print("nothing written: -o out.step (or .stl, .gltf, .dxf, .svg) writes the solids")


def run_codegen(args: argparse.Namespace) -> int:
    """The script of the train: to -o, to FOLDER/<train>.py when -o is a folder, or to
    stdout for `-o -` (the note then goes to stderr)."""
    from gearlang.diagnostics import error
    angle = parse_angle(args.at)
    if angle is None:
        return usage("codegen", f"--at wants a finite angle like 15deg (within a million turns), "
                                f"not {args.at!r}")
    into_folder = args.output != STDIN and (Path(args.output).is_dir() or args.output.endswith(("/", "\\")))
    if args.output != STDIN:   # before the build: a typo in -o costs a second
        refused = (file_problem(str(Path(args.output) / "model.py"), "cannot-write-file", "the script",
                                "model.py") if into_folder else   # the folder is not made
                   file_problem(args.output, "cannot-write-file", "the script", "model.py")
                   or clash(args.output, [args.file], "model.py"))
        if refused is not None:
            _render([refused], args)
            return EXIT_USAGE
    missing = missing_extra("cad", "codegen")  # the script's solids are gearlang.cad's
    if missing is not None:
        _render([missing], args)
        return EXIT_USAGE
    model, train, status = _load(args)
    if train is None:
        return status
    assert model is not None  # _load: a train comes with its model
    from gearlang.cad.codegen import write_script
    layout = _refused_or_prepared(args, model, train)
    if layout is None:
        return EXIT_ERRORS
    text = write_script(layout, angle)
    posed = f", posed at {math.degrees(angle):g} deg" if angle else ""
    if args.output == STDIN:
        sys.stdout.write(text)
        sys.stderr.write(f"a standalone build123d script of `{train.name}`{posed}\n")
        return EXIT_OK
    target = Path(args.output)
    if into_folder:
        target = target / f"{train.name}.py"
    refused = clash(target, LOADED, "model.py")
    if refused is not None:   # the spec, or a file it imports
        _render([refused], args)
        return EXIT_USAGE
    try:
        write_text(target, text)
    except OSError as exc:
        _render([error("cannot-write-file", f"cannot write the script to `{target}`: "
                       f"{exc.strerror or exc}", None,
                       help="create the folder first or choose a writable path for -o "
                            "(`-o -` prints the script)")], args)
        return EXIT_USAGE
    print(f"wrote {target}: a standalone build123d script of `{train.name}`{posed}")
    return EXIT_OK
