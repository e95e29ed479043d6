"""Issue 6 item 6: an invalid CAD parameter set is refused with a located diagnostic before
any geometry; a refused one really would have been bad (checked with OCCT), and an
accepted one builds clean (sampled here; benchmarks/cad_robustness.py runs the sweep)."""

from __future__ import annotations

import math
import re
import random
import sys
from pathlib import Path

import pytest

pytest.importorskip("OCP")

from gearlang import cli  # noqa: E402
from gearlang.cad.checks import precheck  # noqa: E402
from gearlang.cad.layout.build import prepare  # noqa: E402
from gearlang.cad.checks.refusals import face_estimate, layout_diagnostics  # noqa: E402
from gearlang.cad.spec import GearSpec  # noqa: E402
from gearlang.frontend import compile_text  # noqa: E402
from gearlang.limits import Limits, using  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
import cad_robustness  # noqa: E402

RING_PAIR = """train t {{
    module 2mm
    face_width 6mm
    ground frame
    gear p (teeth = 20)
    ring r (teeth = 60)
    revolute p, r -> frame
    mesh p -- r (center_distance = {centre})
}}
"""


def _layout(text: str):
    compilation = compile_text(text, "t.gear")
    assert not compilation.diagnostics.has_errors, [d.code for d in compilation.diagnostics]
    model = compilation.model
    return prepare(model, model.trains[0])


def _codes(diagnostics) -> set[str]:
    return {d.code for d in diagnostics if d.severity.value == "error"}


@pytest.mark.parametrize("kwargs", [
    dict(teeth=3, profile_shift=-1.0, pressure_angle=math.radians(20)),
    dict(teeth=6, profile_shift=-1.0, pressure_angle=math.radians(25)),
    dict(teeth=3, profile_shift=2.0, pressure_angle=math.radians(14.5)),
])
def test_a_refused_profile_would_have_built_a_bad_solid(kwargs):
    spec = GearSpec(module=1.0, face_width=2.0, **kwargs)
    with pytest.raises(precheck.ProfileProblem):
        precheck.space_shape(spec)
    kind, detail = cad_robustness.run_gear(dict(module=1.0, face_width=2.0, **kwargs))
    assert kind == "refused", detail        # built anyway, OCCT does not call it valid


def test_an_internal_jam_is_refused_by_the_analysis_and_by_the_precheck():
    # zero backlash at 40 mm; 40.05 mm drives the pinion 0.05 mm deeper into the ring
    layout = _layout(RING_PAIR.format(centre="40.05mm"))
    assert "center-distance-too-large" in _codes(layout_diagnostics(layout))
    layout.analysis = None                  # the CAD room's own check, on the tooth points
    found = [d for d in layout_diagnostics(layout) if d.code == "cad-mesh-interference"]
    assert found and found[0].span is not None
    overlaps = precheck.mesh_overlaps(layout, precheck.profile_problems(layout.specs)[0])
    # independent: an internal pair at E' has j_t = 2 E' (inv a_w - inv a') on the operating
    # pitch circle (-36.6 um here, shared by two flanks); the precheck measures the overlap
    # circumferentially where it is deepest, towards the tips, which scales it by
    # cos(a_w)/cos(a_rho) <= cos(20.2 deg)/cos(31.3 deg) = 1.10 at the pinion's tip
    inv = lambda a: math.tan(a) - a  # noqa: E731
    alpha, e = math.radians(20), 40.05
    alpha_op = math.acos(40 * math.cos(alpha) / e)
    half_jam = -2 * e * (inv(alpha) - inv(alpha_op)) / 2
    assert half_jam == pytest.approx(0.0183, rel=1e-2)
    assert 1.0 <= overlaps[0].depth / half_jam <= 1.10
    # and OCCT agrees that the solids interpenetrate there
    from gearlang.cad.checks.meshes import check_pair
    report = check_pair(layout, layout.pairs[0], "p", "r", overlaps[0].angle)
    assert report.figures.relative_overlap > 1e-6


def test_backlash_passes_both_checks():
    layout = _layout(RING_PAIR.format(centre="39.98mm"))
    assert not _codes(layout_diagnostics(layout))
    overlaps = precheck.mesh_overlaps(layout, precheck.profile_problems(layout.specs)[0])
    assert not any(o.interferes for o in overlaps)


def test_the_cli_refuses_before_building(tmp_path, monkeypatch, capsys):
    import gearlang.cad.solids.assembly as assembly
    built = []
    monkeypatch.setattr(assembly, "build_parts", lambda *a, **k: built.append(1) or [])
    spec = tmp_path / "jam.gear"
    spec.write_text(RING_PAIR.format(centre="40.05mm"), encoding="utf-8")
    assert cli.main(["cad", str(spec), "--check"]) == 1
    assert not built
    err = capsys.readouterr().err
    assert "error[center-distance-too-large]" in err and "jam.gear:8:5" in err
    assert cli.main(["codegen", str(spec), "-o", str(tmp_path / "m.py")]) == 1
    assert not (tmp_path / "m.py").exists()


def test_the_face_budget_is_checked_before_building(tmp_path, capsys):
    text = RING_PAIR.format(centre="39.98mm")
    layout = _layout(text)
    faces = face_estimate(layout)
    assert 6 * (20 + 60) < faces < 10 * (20 + 60)
    with using(Limits(cad_faces=100)):
        assert "cad-too-large" in _codes(layout_diagnostics(layout))
    spec = tmp_path / "t.gear"
    spec.write_text(text, encoding="utf-8")
    assert cli.main(["cad", str(spec), "--limit", "cad_faces=100"]) == 1
    assert "error[cad-too-large]" in capsys.readouterr().err


class _HourPerReading:
    """A stand-in for the `time` module of gearlang.cad.checks.refusals: each monotonic() reading
    is an hour after the last, so the budget runs out at the first step on any machine."""

    def __init__(self) -> None:
        self.readings = 0

    def monotonic(self) -> float:
        self.readings += 1
        return 3600.0 * self.readings


def test_the_time_budget_stops_the_build(tmp_path, capsys, monkeypatch):
    """cad_seconds is compared with the build's clock between steps (the clock faked, so the
    outcome does not depend on how fast the build is)."""
    from gearlang.cad.checks import refusals

    clock = _HourPerReading()
    monkeypatch.setattr(refusals, "time", clock)
    spec = tmp_path / "t.gear"
    spec.write_text(RING_PAIR.format(centre="39.98mm"), encoding="utf-8")
    assert cli.main(["cad", str(spec), "--limit", "cad_seconds=60"]) == 1
    assert clock.readings == 2   # the start, then the first step, where it stopped
    err = capsys.readouterr().err
    assert "error[cad-too-slow]" in err and "--limit cad_seconds" in err


def test_a_strain_wave_mesh_is_built_deformed_and_checked():
    """The harmonic example: the flexspline deformed on its wave generator meshes the
    circular spline without overlap, within the expected distance (OCCT booleans at one
    wave-generator angle: `gearlang cad --check` runs three, benchmarks/sweeps/
    test_cad_sweeps.py), so no cad-flexible-mesh warning (tests/test_cad_harmonic.py has the
    ISO 53 drive that warns)."""
    from gearlang.cad.checks.meshes import wave_reports

    root = Path(__file__).resolve().parent.parent
    model = compile_text((root / "examples" / "seed" / "harmonic.gear").read_text(encoding="utf-8"),
                         str(root / "examples" / "seed" / "harmonic.gear")).model
    layout = prepare(model, model.trains[0])
    assert "cad-flexible-mesh" not in _codes(layout_diagnostics(layout))
    (pair,) = [p for p in layout.pairs if {p.a, p.b} == {"flex", "spline"}]
    (report,) = wave_reports(layout, pair, steps=1)
    assert report.ok, report


def test_sampled_pairs_are_refused_or_build_clean():
    """The benchmark's random pairs, through the whole pipeline, until one was refused and
    one was built and checked with OCCT (none may fail; two of each:
    benchmarks/sweeps/test_cad_sweeps.py)."""
    rng = random.Random(7)
    kinds: list[str] = []
    while ("built" not in kinds or "refused" not in kinds) and len(kinds) < 16:
        kind, detail = cad_robustness.run_pair(cad_robustness.pair_case(rng))
        assert kind != "FAIL", detail
        kinds.append(kind)
    assert "built" in kinds and "refused" in kinds, kinds


DOC = Path(__file__).resolve().parent.parent / "docs" / "errors" / "cad.md"
SECTIONS = re.findall(r"^## `([a-z0-9-]+)`\n\n(?:(?!^## ).)*?```gear\n(.*?)```", DOC.read_text(encoding="utf-8"),
                      re.S | re.M)


POSES = {"cad-pose-outside-travel": 100.0}   # the `--at` (deg) a section's text runs with


@pytest.mark.parametrize("code, snippet", SECTIONS, ids=[s[0] for s in SECTIONS])
def test_every_cad_doc_snippet_raises_its_code(code, snippet):
    """Each section of docs/errors/cad.md: its snippet, refused before geometry, has its code
    (cad-too-large under the lowered limit its text names, cad-pose-outside-travel at its
    `--at`)."""
    from gearlang.cad.layout.mapping import cad_diagnostics
    compilation = compile_text(snippet, "t.gear")
    assert not compilation.diagnostics.has_errors
    train = compilation.model.trains[0]
    found = {d.code for d in cad_diagnostics(train)}
    if not any(d.severity.value == "error" for d in cad_diagnostics(train)):
        with using(Limits(cad_faces=100)):
            found |= {d.code for d in layout_diagnostics(prepare(compilation.model, train),
                                                         math.radians(POSES.get(code, 0.0)))}
    assert code in found, found


def test_a_file_without_a_train_is_a_usage_error(capsys):
    iso53 = Path(__file__).resolve().parent.parent / "stdlib" / "tooth_systems" / "iso53.gear"
    assert cli.main(["cad", str(iso53)]) == 2
    assert "declares no `train`" in capsys.readouterr().err


def test_codegen_poses_the_script_like_cad_at(tmp_path):
    spec = tmp_path / "t.gear"
    spec.write_text(RING_PAIR.format(centre="39.98mm"), encoding="utf-8")
    script = tmp_path / "m.py"
    assert cli.main(["codegen", str(spec), "-o", str(script), "--at", "15deg"]) == 0
    assert "ANGLE = 15.0   # input angle (deg)" in script.read_text(encoding="utf-8")   # readable script
    assert cli.main(["codegen", str(spec), "-o", str(script), "--at", "sideways"]) == 2


def test_json_output_carries_the_refusal(tmp_path, capsys):
    """`gearlang cad --format json`: scripts get the refusal as located JSON on stdout, and
    a built train's summary lists its warnings."""
    import json
    spec = tmp_path / "jam.gear"
    spec.write_text(RING_PAIR.format(centre="40.05mm"), encoding="utf-8")
    assert cli.main(["cad", str(spec), "--format", "json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["ok"] is False
    found = [d for d in out["diagnostics"] if d["code"] == "center-distance-too-large"]
    assert found and (found[0]["line"], found[0]["column"]) == (8, 5)
    spec.write_text(RING_PAIR.format(centre="39.98mm"), encoding="utf-8")
    assert cli.main(["cad", str(spec), "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["bodies"] == ["p", "r"] and isinstance(summary["diagnostics"], list)
    # the layout's notes, as the text summary prints them: the ring's tips raised above the
    # report's r_a = m (z/2 - 1) = 58 mm to clear the pinion's fillet (session 16, H63)
    (note,) = summary["notes"]
    assert note.startswith("ring `r`: tip circle at r = ") and "above the report's r_a = 58 mm" in note


HERRINGBONE = """train hb {{
    module 1mm
    ground frame
    gear hb1 (teeth = 18, helix = 25deg, herringbone{h1}, face_width = 8mm)
    gear hb2 (teeth = 36, helix = 25deg, herringbone{h2}, face_width = 8mm)
    revolute hb1, hb2 -> frame
    mesh hb1 -- hb2
    analyze {{ input hb1  output hb2 }}
}}
"""


def test_herringbones_of_one_hand_are_refused_before_any_geometry(tmp_path, capsys, monkeypatch):
    """Two right-handed herringbones on parallel axes cross along the face (3.5 mm^3 of
    overlap at every pose, measured by --check): `cad` refuses them, located, and builds
    nothing; with no hand written the hands are inferred opposite and the build goes on."""
    built = []
    monkeypatch.setattr("gearlang.cad.solids.assembly.build_parts",
                        lambda *args, **kw: built.append(1) or [])
    spec = tmp_path / "hb.gear"
    spec.write_text(HERRINGBONE.format(h1=", hand = right", h2=", hand = right"), encoding="utf-8")
    assert cli.main(["cad", str(spec), "-o", str(tmp_path / "hb.step")]) == 1
    err = capsys.readouterr().err
    assert "error[helix-hand]" in err and "hb.gear:" in err
    assert not built and not (tmp_path / "hb.step").exists()
    layout = _layout(HERRINGBONE.format(h1="", h2=""))
    assert "helix-hand" not in _codes(layout_diagnostics(layout))


def test_a_herringbone_meshing_a_single_helix_is_refused(tmp_path, capsys, monkeypatch):
    """A herringbone's second half has the other hand, so a single-helix mate crosses it
    along half the face: the analysis' `herringbone-single-helix` stops `cad` too."""
    built = []
    monkeypatch.setattr("gearlang.cad.solids.assembly.build_parts",
                        lambda *args, **kw: built.append(1) or [])
    spec = tmp_path / "hb.gear"
    spec.write_text(HERRINGBONE.format(h1="", h2="").replace(
        "helix = 25deg, herringbone, face_width = 8mm)\n    revolute",
        "helix = 25deg, face_width = 8mm)\n    revolute"), encoding="utf-8")
    assert spec.read_text().count("herringbone") == 1
    assert cli.main(["cad", str(spec), "-o", str(tmp_path / "hb.step")]) == 1
    err = capsys.readouterr().err
    assert "error[herringbone-single-helix]" in err and "hb.gear:" in err
    assert not built and not (tmp_path / "hb.step").exists()


POINTED = """train pt {
    module 2mm
    face_width 10mm
    ground frame
    gear a (teeth = 10, profile_shift = 1.0)
    gear b (teeth = 30)
    revolute a, b -> frame
    mesh a -- b
}
"""


def test_a_pair_the_analysis_refuses_is_not_built(tmp_path, monkeypatch, capsys):
    """10 teeth at x = 1.0 with 30 at x = 0, module 2, by hand (ISO 21771): the shift sum
    sets inv(alpha_w) = 2 (x1 + x2) tan(alpha)/(z1 + z2) + inv(alpha), the working distance
    a_w = a cos(alpha)/cos(alpha_w) from a = 40 mm, the tips shortened by k = x1 + x2 -
    (a_w - a)/m; the pinion's tip r_a = m (z/2 + 1 + x - k), and its tooth thickness there
    s_a = d_a (pi/(2z) + 2x tan(alpha)/z + inv(alpha) - inv(alpha_a)) is negative: a pointed
    tooth, which `check` refuses (tooth-tip-fault). cad built and wrote it, exit 0."""
    alpha, m, z1, z2, x1 = math.radians(20), 2.0, 10, 30, 1.0
    inv = lambda t: math.tan(t) - t   # noqa: E731
    target = 2 * x1 * math.tan(alpha) / (z1 + z2) + inv(alpha)
    lo, hi = alpha, math.radians(45)
    for _ in range(80):   # inv is increasing: bisection for alpha_w
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if inv(mid) < target else (lo, mid)
    a = m * (z1 + z2) / 2
    a_w = a * math.cos(alpha) / math.cos(lo)
    k = x1 - (a_w - a) / m
    r_a = m * (z1 / 2 + 1 + x1 - k)
    alpha_a = math.acos(m * z1 / 2 * math.cos(alpha) / r_a)
    s_a = 2 * r_a * (math.pi / (2 * z1) + 2 * x1 * math.tan(alpha) / z1 + inv(alpha) - inv(alpha_a))
    assert 0.1 < k < 0.15 and s_a < 0   # k = 0.126, s_a = -0.13 mm: as the analysis says
    import gearlang.cad.solids.assembly as assembly
    built = []
    monkeypatch.setattr(assembly, "build_parts", lambda *a, **k: built.append(1) or [])
    spec = tmp_path / "pt.gear"
    spec.write_text(POINTED, encoding="utf-8")
    assert cli.main(["cad", str(spec), "-o", str(tmp_path / "pt.step")]) == 1
    assert not built and not (tmp_path / "pt.step").exists()
    assert "error[tooth-tip-fault]" in capsys.readouterr().err
    assert cli.main(["codegen", str(spec), "-o", str(tmp_path / "pt.py")]) == 1
    assert not (tmp_path / "pt.py").exists()


def test_a_ring_whose_tips_the_cad_raises_says_so() -> None:
    """The seed planetary's ring tips reach into the planets' fillets (the analysis warns
    tip-interference); the CAD room raises them clear, and the layout names the new radius
    beside the report's r_a = m (z/2 - 1) = 1 mm x (72 - 2) = 70 mm."""
    from gearlang.frontend import compile_file
    model = compile_file(Path(__file__).resolve().parents[1] / "examples" / "seed" / "planetary.gear").model
    layout = prepare(model, model.trains[0])
    (note,) = [n for n in layout.notes if n.startswith("ring `annulus`")]
    raised = layout.specs["annulus"].tip_radius_min
    assert 70 < raised < 70.5
    assert f"r = {raised:.4g} mm" in note and "r_a = 70 mm" in note and "`planet`" in note


def test_keep_goes_with_check_and_a_build_without_o_says_nothing_was_written(tmp_path, capsys):
    """`--keep` only means something with `--check` (misuse: exit 2, before build123d loads);
    `cad FILE` alone builds the solids and says that it wrote none."""
    spec = tmp_path / "t.gear"
    spec.write_text(RING_PAIR.format(centre="39.98mm"), encoding="utf-8")
    assert cli.main(["cad", str(spec), "--keep", "-o", str(tmp_path / "t.step")]) == 2
    assert "goes with --check" in capsys.readouterr().err and not (tmp_path / "t.step").exists()
    assert cli.main(["cad", str(spec)]) == 0
    out = capsys.readouterr().out
    assert "2 bodies built" in out and "nothing written: -o out.step" in out


def test_several_outputs_come_from_one_build(tmp_path, capsys, monkeypatch):
    """`-o a.stl -o b.step`: both written, each byte for byte what a run with that -o alone
    writes (session 16, H63: the first -o had been dropped without a word); one -o twice
    is misuse (exit 2, nothing written)."""
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    spec = tmp_path / "t.gear"
    spec.write_text(RING_PAIR.format(centre="39.98mm"), encoding="utf-8")
    both = [tmp_path / "both.stl", tmp_path / "both.step"]
    assert cli.main(["cad", str(spec), "-o", str(both[0]), "-o", str(both[1])]) == 0
    out = capsys.readouterr().out
    assert f"wrote {both[0]} (stl)" in out and f"wrote {both[1]} (step)" in out
    for path in both:
        alone = tmp_path / f"alone{path.suffix}"
        assert cli.main(["cad", str(spec), "-o", str(alone)]) == 0
        assert alone.read_bytes() == path.read_bytes()
    capsys.readouterr()
    twice = tmp_path / "twice.stl"
    assert cli.main(["cad", str(spec), "-o", str(twice), "-o", str(twice)]) == 2
    assert "given twice" in capsys.readouterr().err and not twice.exists()
