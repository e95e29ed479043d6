"""`gearlang codegen` rebuilds what `gearlang cad` builds, body for body.

For every example, every stdlib component (in an example that uses it, or else in its
documented example), and small trains of every kind the CAD commands build (herringbone,
helical ring, helical rack, bevel pair, differential, strain wave, noncircular, worm
pair: written below), the generated script runs under the venv's python and each
body must match `build_parts` (the suite runs SAMPLE, one small train of each kind;
benchmarks/sweeps/test_cad_sweeps.py runs every case): the same names in the same order,
volume to VOLUME_REL, and bounding box and centre of mass to PLACE_MM (so that a
misplaced or misphased body cannot pass on its volume), at input angle 0 and at a nonzero
angle that moves planets round, slides racks, turns bevels and bends the flexspline anew.
"""

from __future__ import annotations

import ast as python_ast
import inspect
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("build123d")

from gearlang.cad.solids.assembly import SolidCache, build_parts  # noqa: E402
from gearlang.cad.codegen import write_script  # noqa: E402
from gearlang.cad.layout.build import prepare  # noqa: E402
from gearlang.cad.layout.mapping import cad_diagnostics  # noqa: E402
from gearlang.cad.checks.refusals import layout_diagnostics  # noqa: E402
from cad_specs import HELICAL_RACK  # noqa: E402
from gearlang.frontend import compile_text  # noqa: E402

pytestmark = pytest.mark.cad
ROOT = Path(__file__).resolve().parent.parent
ANGLE = 0.37   # rad: not a multiple of any pitch, so every body has moved off its rest pose
# The readable script's solids are not gearlang's B-rep: its flank is a cubic spline through
# 40 points of the involute, gearlang's a refit degree-7 one. Measured on every spur
# example: the sections' areas (dense polygons) agree to 4e-9, OCCT's volumes to 6e-6
# (its Gauss integration of the cubic pieces), bounding boxes, which a misplaced tooth
# moves, to 1e-8 mm, the centre of mass of a compound body (hub and gears fused) to 4e-6 mm.
# The other kinds' small trains (KINDS), worst volume and worst centre or box, at 0 and
# ANGLE: herringbone 9e-8 and 1.3e-6 mm, helical ring 1.6e-7 and 3e-9 mm, helical rack
# 6e-9 and 7e-9 mm, bevel pair 4e-9 and 1e-10 mm, differential 6e-9 and 1.5e-10 mm, strain
# wave 1.5e-8 and 6e-10 mm, noncircular 5.2e-7 and 8e-8 mm (cubic splines through the
# rack-cut points against gearlang's degree-7 refit of them), worm pair 1.8e-7 and 9e-8 mm
# (the thread lofted every 3 deg against gearlang's face-by-face helicoid; the example's
# reducer 6.1e-8 and 3.9e-6 mm, its hoist 1.4e-8 and 3.5e-8 mm).
VOLUME_REL = 1e-5
PLACE_MM = 1e-5

# examples the CAD diagnostics refuse (mapping.cad_diagnostics, refusals.layout_diagnostics:
# what both `gearlang cad` and `gearlang codegen` refuse), with the reason;
# test_codegen_refuses_what_cad_refuses checks that they are refused, for that reason only
REFUSED: dict[str, str] = {}   # worm_reducer.gear is written since the wormgen branch
# stdlib components whose `// example:` train the CAD commands refuse, and why: the
# Ravigneaux set's two suns would share one face plane (the layout puts meshing gears on one
# plane; its long planet would have to span two), so clearance.py refuses it
REFUSED_COMPONENTS = {"stdlib/planetary/ravigneaux.gear": "cad-body-interference"}
EXAMPLES = [str(p.relative_to(ROOT)) for p in sorted((ROOT / "examples").rglob("*.gear"))]
STDLIB = sorted((ROOT / "stdlib").rglob("*.gear"))

# a bevel pair at 75 deg whose upright gear shares a compound body with a spur gear
BEVEL_COMPOUND = """
train bevel_compound {
    module 2mm
    face_width 8mm
    ground frame
    body drive { gear bevel_a (teeth = 18); gear spur (teeth = 24) }
    gear bevel_b (teeth = 27)
    gear idler (teeth = 20)
    revolute drive -> frame
    revolute bevel_b -> frame
    revolute idler -> frame
    mesh bevel_a -- bevel_b (kind = bevel, shaft_angle = 75deg)
    mesh spur -- idler
    analyze { input drive output bevel_b }
}
"""


# a small helical pair (16 and 17 teeth, module 1 mm, 6 mm face), a readable script
SMALL_HELICAL = """
train small_helical {
    module 1mm
    helix 20deg
    face_width 6mm
    ground frame
    gear pinion (teeth = 16, hand = right)
    gear wheel (teeth = 17, hand = left)
    revolute pinion -> frame
    revolute wheel -> frame
    mesh pinion -- wheel
    analyze { input pinion output wheel }
}
"""


# the helical rack made spur: a 17-tooth pinion driving a 10-tooth rack, a readable script
SPUR_RACK = HELICAL_RACK.replace("    helix 15deg\n", "").replace(", hand = right", "").replace(
    "helical_rack", "spur_rack")

# an 11- and 12-tooth herringbone pair: each gear two lofts sewn at the mid plane
SMALL_HERRINGBONE = """
train small_herringbone {
    module 1mm
    helix 20deg
    face_width 4mm
    ground frame
    gear pinion (teeth = 11, hand = right, herringbone)
    gear wheel (teeth = 12, hand = left, herringbone)
    revolute pinion -> frame
    revolute wheel -> frame
    mesh pinion -- wheel
    analyze { input pinion output wheel }
}
"""

# a helical pinion in a helical ring (internal helical gears have one hand)
HELICAL_RING = """
train helical_ring {
    module 1mm
    helix 15deg
    face_width 4mm
    ground frame
    gear pinion (teeth = 14, hand = right)
    ring annulus (teeth = 32, hand = right)
    revolute pinion -> frame
    revolute annulus -> frame
    mesh pinion -- annulus
    analyze { input pinion output annulus }
}
"""

# a straight bevel pair at 90 deg
SMALL_BEVEL = """
train small_bevel {
    module 1mm
    face_width 4mm
    ground frame
    gear pinion (teeth = 12)
    gear wheel (teeth = 18)
    revolute pinion -> frame
    revolute wheel -> frame
    mesh pinion -- wheel (kind = bevel, shaft_angle = 90deg)
    analyze { input pinion output wheel }
}
"""

# an open bevel differential: side gears, two pinions on a differential case
SMALL_DIFFERENTIAL = """import std.tooth_systems.iso53
import std.differential.bevel_differential
train small_differential {
  tooth_system iso53
  module 1mm
  ground frame
  set diff = bevel_differential(side = 14, pinion = 10, pinions = 2)
  analyze { input diff.carrier held diff.right }
}
"""

# a strain wave drive of 40 and 42 teeth (the example's reduced-height teeth)
SMALL_HARMONIC = """tooth_system strain_wave { pressure_angle 25deg  addendum 0.8  dedendum 1.05  root_fillet 0.38 }
train small_harmonic {
    module 0.5mm
    face_width 4mm
    tooth_system strain_wave
    ground frame
    carrier wg
    gear flex (teeth = 40)
    ring spline (teeth = 42)
    revolute wg, flex, spline -> frame
    mesh flex -- spline (wave_generator = wg, backlash = 0.005mm)
    analyze { input wg  output flex  held spline }
}
"""

# the example's elliptic pair at module 3 mm (20 teeth each), driven by b (its inverse pose)
SMALL_NONCIRCULAR = """
train small_noncircular {
    module 3mm
    face_width 6mm
    ground frame
    gear a (noncircular)
    gear b (noncircular)
    revolute a -> frame
    revolute b -> frame at 60mm
    mesh a -- b  g(v) = 1 + 3/10*cos(v)
    analyze { input b  output a }
}
"""

# tests/test_worm_cad.py's small pair with a 3-tooth wheel, the fewest teeth cad builds a gear with
SMALL_WORM = """
train small_worm {
    module 1mm
    ground frame
    worm w (starts = 1, diameter_factor = 8, hand = right, face_width = 5mm)
    gear wheel (teeth = 3, face_width = 5mm)
    revolute w, wheel -> frame
    mesh w -- wheel (backlash = 0.1mm)
    analyze { input w  output wheel }
}
"""

KINDS = {"small_herringbone": SMALL_HERRINGBONE, "helical_ring": HELICAL_RING, "small_bevel": SMALL_BEVEL,
         "small_differential": SMALL_DIFFERENTIAL, "small_harmonic": SMALL_HARMONIC,
         "small_noncircular": SMALL_NONCIRCULAR, "small_worm": SMALL_WORM}


def _component_example(path: Path) -> str:
    """A train holding the stdlib component's `// example:` line (as tests/test_stdlib.py)."""
    example = next(line for line in path.read_text().splitlines() if line.startswith("// example:"))
    dotted = ".".join(path.relative_to(ROOT / "stdlib").with_suffix("").parts)
    return (f"import std.tooth_systems.iso53\nimport std.{dotted}\ntrain t {{\n  tooth_system iso53\n"
            f"  module 2mm\n  ground frame\n  {example.removeprefix('// example:').strip()}\n}}\n")


SAMPLE = ("examples/seed/planetary.gear", "examples/seed/three_link.gear", "spur_rack", "small_helical",
          "helical_rack", "small_bevel", "small_noncircular")
"""The cases the suite rebuilds: the seed planetary (spur sun and planets, an internal
ring, a carrier with pins), the seed three-link pair, a spur rack and pinion, a helical
pair, a helical rack, a small bevel pair and a small noncircular pair. Every other case,
the small herringbone, helical ring, differential and strain wave of KINDS among them
(10-20 s each: lofts and sewing), the small worm pair (12 s: the thread's loft and the
throat's boolean), compound bodies, shafts, the eight-speed automatic and the examples'
own (the worm reducer's two trains 140 and 200 s), is rebuilt by
benchmarks/sweeps/test_cad_sweeps.py; every kind's script is still written and checked
for its functions by test_every_kind_gets_its_functions."""


def _cases(sample: bool = False) -> list:
    """Every case (pytest params: name, source), or only SAMPLE's when `sample`."""
    if sample:
        return [case for case in _cases() if case.values[0] in SAMPLE and not case.marks]
    cases = [pytest.param(path, (ROOT / path).read_text(), id=path)
             for path in EXAMPLES if path not in REFUSED]
    for path in STDLIB:
        name = str(path.relative_to(ROOT))
        dotted = ".".join(path.relative_to(ROOT / "stdlib").with_suffix("").parts)
        users = [e for e in EXAMPLES if re.search(rf"^import std\.{dotted}$", (ROOT / e).read_text(), re.M)]
        if not re.search(r"^component ", path.read_text(), re.M):
            tag, skip = "no-train-or-component", "declares no train or component: nothing to build"
        elif users:
            tag, skip = f"built-by-{'+'.join(users)}", f"an example builds it already: {', '.join(users)}"
        elif name in REFUSED_COMPONENTS:
            tag, skip = f"refused-{REFUSED_COMPONENTS[name]}", "the CAD commands refuse its example"
        else:
            cases.append(pytest.param(name, _component_example(path), id=f"{name}[its example]"))
            continue
        cases.append(pytest.param(name, "", id=f"{name}[{tag}]", marks=pytest.mark.skip(reason=skip)))
    cases += [pytest.param("small_helical", SMALL_HELICAL, id="inline-small-helical"),
              # the pinion OCCT's fixed Gauss rule misread by 0.13 % (see measure)
              pytest.param("helical_12", SMALL_HELICAL.replace("teeth = 16", "teeth = 12").replace(
                  "small_helical", "helical_12"), id="inline-12-tooth-helical"),
              pytest.param("helical_rack", HELICAL_RACK, id="inline-helical-rack"),
              pytest.param("spur_rack", SPUR_RACK, id="inline-spur-rack"),
              pytest.param("bevel_compound", BEVEL_COMPOUND, id="inline-bevel-75deg-compound")]
    cases += [pytest.param(name, source, id=f"inline-{name.replace('_', '-')}") for name, source in KINDS.items()]
    return cases


def measure(shape: object) -> dict[str, object]:
    """Volume (mm^3), centre of mass and tight bounding box (mm) of an OCP shape; pasted
    into the driver below, so both sides measure alike."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.GeomAbs import GeomAbs_BSplineSurface
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS
    props = GProp_GProps()
    # OCCT's fixed Gauss rule misreads solids bounded by B-spline surfaces: 0.13 % on
    # gearlang's own 12-tooth helical pinion, 1.8e-5 on a readable script's lofted 16-tooth
    # one, against section area x face width (exact for a twisted prism), which the adaptive
    # rule meets to 2e-8 and 7e-9. On prisms (spur gears, racks) the adaptive rule has not
    # converged at 1e-9 (5e-5 off, 1e-4 at 1e-7) and the fixed rule is right: each is used
    # where it holds, on both sides alike.
    faces, bspline = TopExp_Explorer(shape, TopAbs_FACE), False
    while faces.More() and not bspline:
        bspline = BRepAdaptor_Surface(TopoDS.Face(faces.Current())).GetType() == GeomAbs_BSplineSurface
        faces.Next()
    if bspline:
        BRepGProp.VolumeProperties_s(shape, props, 1e-9)
    else:
        BRepGProp.VolumeProperties_s(shape, props)
    centre = props.CentreOfMass()
    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape, box, False, False)
    low, high = box.CornerMin(), box.CornerMax()
    return {"volume": props.Mass(), "centre": [centre.X(), centre.Y(), centre.Z()],
            "box": [low.X(), low.Y(), low.Z(), high.X(), high.Y(), high.Z()]}


# One process runs every generated script (build123d takes seconds to import), reading
# requests from stdin as the scripts are written: build each at the angles given (rad;
# the script takes degrees) and write the measures (or the traceback) next to it,
# while the tests build the reference solids here: two cores, two builds at once. A
# request may first turn one gear of one body by some degrees in the script's BODIES
# (the negative control: the solids themselves are not rebuilt).
_DRIVER = inspect.getsource(measure) + '''
import json, math, os, runpy, sys, traceback
namespaces = {}
for line in sys.stdin:
    request = json.loads(line)
    path, out = request["path"], request.get("out", request["path"])
    try:
        if path not in namespaces:
            namespaces[path] = runpy.run_path(path, run_name="generated")
        script = namespaces[path]
        leaked = sorted(m for m in sys.modules if m.split(".")[0] == "gearlang")
        assert not leaked, f"the script imported {leaked}"
        bodies = script["BODIES"]
        if request.get("turn"):
            body, gear, degrees = request["turn"]
            right = bodies[body]["gears"][gear]
            bodies[body]["gears"][gear] = (right[0], right[1] + degrees)
        result = {}
        for a in sys.argv[1:]:
            parts = script["build_parts"](math.degrees(float(a)))   # the script takes degrees
            result[a] = [[p.label, measure(p.wrapped)] for p in parts]
        if request.get("turn"):
            bodies[body]["gears"][gear] = right
    except Exception:
        result = {"error": traceback.format_exc()}
    with open(out + ".part", "w") as handle:
        json.dump(result, handle)
    os.replace(out + ".part", out + ".json")
'''
ANGLES = ["0.0", repr(ANGLE)]


class Scripts:
    """The one process that runs generated scripts, in the order they are submitted."""

    def __init__(self, folder: Path):
        self.folder = folder
        self.process = subprocess.Popen([sys.executable, "-c", _DRIVER, *ANGLES], cwd=folder,
                                        stdin=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.layouts: dict[str, list] = {}

    def submit(self, layout: object) -> Path:
        """Write the script of `layout` and queue it; returns its path."""
        script = self.folder / f"model{len(list(self.folder.glob('model*.py')))}.py"
        script.write_text(write_script(layout), encoding="utf-8")
        self._request({"path": str(script)})
        return script

    def turned(self, script: Path, body: str, gear: str, degrees: float) -> Path:
        """Queue `script` (already run) again with gear `gear` of body `body` turned by
        `degrees` in its BODIES (its solids not rebuilt); returns where the measures go."""
        out = script.with_name(f"{script.stem}_turned{len(list(self.folder.glob('*_turned*')))}.py")
        self._request({"path": str(script), "out": str(out), "turn": [body, gear, degrees]})
        out.touch()   # counted by the next name
        return out

    def _request(self, request: dict) -> None:
        self.process.stdin.write(json.dumps(request) + "\n")
        self.process.stdin.flush()

    def add(self, name: str, source: str) -> None:
        """Every train of a case: laid out here, its script queued."""
        model = _compile(source)
        self.layouts[name] = []
        for train in model.trains:
            assert not _errors(cad_diagnostics(train)), f"{name}: {train.name} is refused; list it in REFUSED"
            layout = prepare(model, train)
            assert not _errors(layout_diagnostics(layout)), f"{name}: {train.name} is refused; list it in REFUSED"
            self.layouts[name].append((layout, self.submit(layout)))

    def result(self, script: Path) -> dict:
        """The script's measures, once the driver has written them."""
        done = Path(f"{script}.json")
        while not done.exists():
            if self.process.poll() is not None and not done.exists():
                pytest.fail(f"the driver stopped: {self.process.stderr.read()[-3000:]}")
            time.sleep(0.05)
        result = json.loads(done.read_text())
        assert "error" not in result, result.get("error")
        return result

    def close(self) -> None:
        self.process.stdin.close()
        if self.process.wait(timeout=600) != 0:
            raise RuntimeError(self.process.stderr.read()[-3000:])
        self.process.stderr.close()


@pytest.fixture(scope="module")
def scripts(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):
    """The driver, with the scripts of the cases this session runs already queued (all of
    them, unless -k picks some)."""
    chosen = {item.callspec.params["name"] for item in request.session.items
              if getattr(item, "originalname", None) == "test_script_rebuilds_every_body"}
    runner = Scripts(tmp_path_factory.mktemp("codegen"))
    try:
        for case in _cases():
            if not case.marks and case.values[0] in chosen:
                runner.add(*case.values)
        yield runner
    finally:
        runner.close()


def _errors(diagnostics: list) -> list[str]:
    """The codes of the errors among `diagnostics` (what makes `gearlang cad` refuse)."""
    return [d.code for d in diagnostics if d.severity.value == "error"]


def _compile(source: str):
    compilation = compile_text(source, str(ROOT / "examples" / "case.gear"))
    assert compilation.model is not None and not compilation.diagnostics.has_errors, \
        [d.message for d in compilation.diagnostics]
    return compilation.model


def worst_differences(ours: list, theirs: list) -> tuple[float, float]:
    """(largest relative volume difference, largest centre or box difference in mm) of two
    [name, measure] lists, after checking they name the same bodies in the same order."""
    assert [n for n, _ in theirs] == [n for n, _ in ours]
    volume = place = 0.0
    for (_, a), (_, b) in zip(ours, theirs):
        volume = max(volume, abs(a["volume"] - b["volume"]) / abs(a["volume"]))
        coordinates = zip(a["centre"] + a["box"], b["centre"] + b["box"])
        place = max([place] + [abs(x - y) for x, y in coordinates])
    return volume, place


_REFERENCES: dict[int, dict[str, list]] = {}


def reference(layout: object) -> dict[str, list]:
    """`build_parts`' measures of `layout` at ANGLES (built once per layout)."""
    if id(layout) not in _REFERENCES:
        cache = SolidCache()
        _REFERENCES[id(layout)] = {a: [[p.name, measure(p.shape)] for p in build_parts(layout, float(a), cache)]
                                   for a in ANGLES}
    return _REFERENCES[id(layout)]


@pytest.mark.slow
@pytest.mark.parametrize("name, source", _cases(sample=True))
def test_script_rebuilds_every_body(name: str, source: str, scripts: Scripts) -> None:
    """The script's bodies against build_parts', at input angle 0 and at ANGLE."""
    for layout, script in scripts.layouts[name]:
        ours, theirs = reference(layout), scripts.result(script)
        for a in ANGLES:
            volume, place = worst_differences(ours[a], theirs[a])
            assert volume <= VOLUME_REL, (layout.train.name, a, volume)
            assert place <= PLACE_MM, (layout.train.name, a, place)


def test_a_misphased_gear_is_caught(scripts: Scripts) -> None:
    """Negative control: the planetary's script with one planet turned a tenth of a pitch
    in BODIES has the same volumes and centres of mass (gears are symmetric) and is still
    caught, by the bounding box; turned a whole pitch it matches again."""
    name = "examples/seed/planetary.gear"
    if name not in scripts.layouts:
        scripts.add(name, (ROOT / name).read_text())
    (layout, script), = scripts.layouts[name]
    pitch = 360 / layout.specs["planet"].teeth
    tenth = scripts.result(scripts.turned(script, "planet[2]", "planet", pitch / 10))
    whole = scripts.result(scripts.turned(script, "planet[2]", "planet", pitch))
    volume, place = worst_differences(reference(layout)["0.0"], tenth["0.0"])
    assert volume <= VOLUME_REL and place > 100 * PLACE_MM, (volume, place)
    volume, place = worst_differences(reference(layout)["0.0"], whole["0.0"])
    assert volume <= VOLUME_REL and place <= PLACE_MM, (volume, place)


def test_every_kind_gets_its_functions() -> None:
    """Each kind's script holds the functions that kind needs and no other kind's (the
    planetary's, spur gears alone, is test_script_is_standalone_readable_and_deterministic's):
    the involute profile and spur gears wherever a gear has involute flanks, none of
    gearlang's code and no import of it."""
    needs = {"small_herringbone": {"helical_gear"}, "helical_ring": {"helical_gear"},
             "helical_rack": {"rack_bar", "helical_gear"}, "small_bevel": {"heel_point", "bevel_gear", "about_apex"},
             "small_differential": {"heel_point", "bevel_gear", "about_apex", "differential_case"},
             "small_harmonic": {"wave_parameter", "deformed", "flexspline", "wave_generator"},
             "small_noncircular": {"noncircular_gear", "output_angle", "noncircular_turn"},
             "small_worm": {"helical_gear", "worm_wheel", "worm_placed"}}
    specific = set().union(*needs.values()) | {"carrier"}
    assert "worm_wheel" in specific and set(needs) == {*KINDS, "helical_rack"}
    for name, source in {**KINDS, "helical_rack": HELICAL_RACK}.items():
        model = _compile(source)
        text = write_script(prepare(model, model.trains[0]))
        tree = python_ast.parse(text)
        functions = {node.name for node in tree.body if isinstance(node, python_ast.FunctionDef)}
        assert functions & specific == needs[name], (name, functions & specific)
        involute = name != "small_noncircular"   # every other kind draws involute flanks
        assert {"involute", "spur_gear"} <= functions if involute else not {"involute", "spur_gear"} & functions
        assert "import gearlang" not in text and "from gearlang" not in text, name


CROSSED = """train crossed { module 1mm ground f
    gear a (teeth = 20)
    gear b (teeth = 30)
    revolute a -> f
    revolute b -> f
    mesh a -- b (kind = crossed, shaft_angle = 90deg) }
"""


def test_codegen_refuses_a_mesh_cad_does_not_build(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """With every example built, a crossed-helical pair keeps the refusal path covered:
    located diagnostic, exit 1, no script written (in this process: the command line
    itself is tests/test_cli_conventions.py's)."""
    from gearlang import cli
    spec = tmp_path / "crossed.gear"
    spec.write_text(CROSSED, encoding="utf-8")
    out = tmp_path / "model.py"
    assert cli.main(["codegen", str(spec), "-o", str(out)]) == 1 and not out.exists()
    err = capsys.readouterr().err
    assert "error[cad-unsupported-mesh]" in err and "crossed.gear:6:5" in err, err
    assert "Traceback" not in err
    for path, code in sorted(REFUSED.items()):   # examples refused, if any again
        model = _compile((ROOT / path).read_text())
        assert all(set(_errors(cad_diagnostics(train, codegen=True))) == {code} for train in model.trains)
        assert cli.main(["codegen", str(ROOT / path), "-o", str(out)]) == 1 and not out.exists()
        assert code in capsys.readouterr().err


def _codegen(path: str, out: Path, seed: str) -> str:
    env = dict(os.environ, PYTHONHASHSEED=seed)
    done = subprocess.run([sys.executable, "-m", "gearlang", "codegen", path, "-o", str(out)],
                          capture_output=True, text=True, cwd=ROOT, env=env)
    assert done.returncode == 0, done.stderr
    return out.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def planetary_script(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """`gearlang codegen examples/seed/planetary.gear -o model.py`, in this process."""
    from gearlang import cli
    script = tmp_path_factory.mktemp("planetary") / "model.py"
    assert cli.main(["codegen", str(ROOT / "examples/seed/planetary.gear"), "-o", str(script)]) == 0
    return script


def test_script_is_standalone_readable_and_deterministic(planetary_script: Path, tmp_path: Path) -> None:
    """The readable script: the same bytes in another process with another hash seed; only math, sys,
    argparse and build123d imported; parameters first (each gear's tooth data and profile
    numbers, each body's axis, ratio, phases and cylinders), then one function per kind of
    solid, the involute as its equation; a few hundred lines, none of gearlang's code."""
    text = planetary_script.read_text(encoding="utf-8")
    assert text == _codegen("examples/seed/planetary.gear", tmp_path / "model.py", "2024")
    tree = python_ast.parse(text)
    imported = {alias.name.split(".")[0] for node in python_ast.walk(tree)
                if isinstance(node, python_ast.Import) for alias in node.names}
    imported |= {node.module.split(".")[0] for node in python_ast.walk(tree)
                 if isinstance(node, python_ast.ImportFrom) and node.module}
    assert imported == {"math", "sys", "argparse", "build123d"}, imported
    functions = [node.name for node in tree.body if isinstance(node, python_ast.FunctionDef)]
    assert functions == ["involute", "half_space", "tooth_space", "outline_edges", "outline", "section",
                         "spur_gear", "cylinder", "carrier", "make_gear", "gear_solid", "pose", "body_solid",
                         "build_parts", "main"]
    assert not [node for node in tree.body if isinstance(node, python_ast.ClassDef)]
    for needle in ("TRAIN = 'egt'", "ANGLE = 0.0", "'sun': dict(\n        teeth=30, module=2.0",
                   "pressure_angle=20.0", "base_radius=28.1907786236", "rim_radius=80.5",
                   "('sun', 'planet'): 51.0", "'arm': dict(\n        colour=", "plate=(", "pins=[(51.0, 0.0), (51.0, 120.0)",
                   "orbit=('arm', 51.0, 0.0)", "rb * (math.cos(phi) + sense * t * math.sin(phi))"):
        assert needle in text, needle
    assert text.index("GEARS = {") < text.index("BODIES = {") < text.index("def involute")
    assert len(text.splitlines()) < 400


@pytest.mark.parametrize("path", sorted(REFUSED_COMPONENTS))
def test_refused_component_examples_are_refused(path: str) -> None:
    model = _compile(_component_example(ROOT / path))
    for train in model.trains:
        found = set(_errors(cad_diagnostics(train))) or set(_errors(layout_diagnostics(prepare(model, train))))
        assert REFUSED_COMPONENTS[path] in found
