"""CAD of worm drives (issue 15 item 5): the ZI worm thread and its throated helical wheel
are valid solids of the sizes the hand formulas give, placed on crossed axes at a = m_x (q
+ z2) / 2 and phased in mesh (no overlap, flanks apart by the backlash). Figures by hand
(DIN 3975): d_a1 = (q + 2) m_x, d_f1 = (q - 2.5) m_x, axial thread thickness s_x = pi m_x /
2 at d1 and axial pitch p_x = pi m_x, throat d_a2 = (z2 + 2) m_x, throat radius r_t = a -
d_a2 / 2, rim d_e2 = d_a2 + 6 m_x / (z1 + 2). The poses across a pitch, `gearlang cad
--check` on the small pair and the example written to STEP are
benchmarks/sweeps/test_worm_sweep.py (minutes)."""

from __future__ import annotations

import functools
import math
from pathlib import Path

import pytest

pytest.importorskip("OCP")

from OCP.BRepIntCurveSurface import BRepIntCurveSurface_Inter  # noqa: E402
from OCP.gp import gp_Dir, gp_Lin, gp_Pnt  # noqa: E402

from gearlang import cli  # noqa: E402
from gearlang.cad.checks.refusals import layout_diagnostics  # noqa: E402
from gearlang.cad.checks.verify import check_solid  # noqa: E402
from gearlang.cad.layout.build import prepare  # noqa: E402
from gearlang.cad.layout.mapping import cad_diagnostics  # noqa: E402
from gearlang.cad.checks.meshes import PairReport  # noqa: E402
from gearlang.cad.checks.worm import check_worm_pair, window  # noqa: E402
from gearlang.cad.solids.worm import helical_wheel, worm_solid  # noqa: E402
from gearlang.frontend import compile_file, compile_text  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "worm_reducer.gear"
M_X, Q, Z1, Z2 = 4.0, 10, 2, 40   # the example's reducer

SMALL = """
train small {
    module 1mm
    ground frame
    worm w (starts = 1, diameter_factor = 8, hand = right, face_width = 5mm)
    gear wheel (teeth = 14, face_width = 5mm)
    revolute w, wheel -> frame
    mesh w -- wheel (backlash = 0.1mm)
    analyze { input w  output wheel }
}
"""
"""A small pair for the in-suite mesh check: m_x = 1 mm, z1 = 1, q = 8, z2 = 14, j_t = 0.1 mm."""


@functools.cache
def _reducer_layout():
    """The example's reducer laid out once for the tests that only read it."""
    model = compile_file(EXAMPLE).model
    train = model.train("reducer")
    assert not [d for d in cad_diagnostics(train) if d.severity.value == "error"]
    layout = prepare(model, train)
    assert not [d.code for d in layout_diagnostics(layout) if d.severity.value == "error"]
    return layout


def _crossings(shape, origin, direction) -> list[float]:
    """Parameters along the line where it crosses the faces of `shape`, sorted."""
    found = BRepIntCurveSurface_Inter()
    found.Init(shape, gp_Lin(gp_Pnt(*origin), gp_Dir(*direction)), 1e-9)
    out = []
    while found.More():
        out.append(found.W())
        found.Next()
    return sorted(out)


def test_worm_thread_has_the_hand_formula_sizes() -> None:
    """Tip and root diameters, axial thread thickness and axial pitch of the ZI worm."""
    layout = _reducer_layout()
    spec = layout.specs["w"]
    solid = worm_solid(spec)
    check = check_solid(solid)
    assert check.valid and check.closed and check.volume > 0
    r1 = Q * M_X / 2
    # radial lines at mid height through the tooth centres (tooth 0 at angle 0 at z = 0,
    # turned by the twist) meet the tip, through the space centres the root
    h = spec.face_width / 2
    tooth = h * math.tan(spec.helix) / r1
    for k in range(Z1):
        for a, expected in ((tooth + 2 * math.pi * k / Z1, (Q + 2) * M_X / 2),
                            (tooth + math.pi * (2 * k + 1) / Z1, (Q - 2.5) * M_X / 2)):
            hits = _crossings(solid, (0.0, 0.0, h), (math.cos(a), math.sin(a), 0.0))
            assert max(hits) == pytest.approx(expected, rel=1e-6)
    # a line parallel to the axis on the reference cylinder: chords of s_x, spaced p_x / z1
    hits = _crossings(solid, (r1, 0.0, 0.0), (0.0, 0.0, 1.0))
    hits = [w for w in hits if 1e-6 < w < spec.face_width - 1e-6]
    first = 0 if _inside(solid, (r1, 0.0, (hits[0] + hits[1]) / 2)) else 1
    chords = [hits[i + 1] - hits[i] for i in range(first, len(hits) - 1, 2)]
    assert len(chords) >= 4   # 60 mm of worm: 4 whole threads on the line
    for chord in chords:
        assert chord == pytest.approx(math.pi * M_X / 2, rel=1e-5)
    starts = hits[first::2]
    for a, b in zip(starts, starts[1:]):
        assert b - a == pytest.approx(math.pi * M_X, rel=1e-5)   # z1 = 2 threads: p_x apart


def _inside(shape, point) -> bool:
    from OCP.BRepClass3d import BRepClass3d_SolidClassifier
    from OCP.TopAbs import TopAbs_IN
    return BRepClass3d_SolidClassifier(shape, gp_Pnt(*point), 1e-9).State() == TopAbs_IN


def test_wheel_figures_are_the_hand_formulas() -> None:
    """The wheel's spec has its helix at the lead angle and its tips on d_a2 / 2 = (z2 + 2)
    m_x / 2, the throat's tube radius is r_t = a - d_a2 / 2 and the rim d_e2 / 2 = (d_a2 +
    6 m_x / (z1 + 2)) / 2, the worm at a = m_x (q + z2) / 2 from the wheel."""
    layout = _reducer_layout()
    wheel = layout.specs["wheel"]
    assert wheel.pitch_radius == pytest.approx(Z2 * M_X / 2, rel=1e-12)
    assert math.tan(abs(wheel.helix)) == pytest.approx(Z1 / Q, rel=1e-12)   # helix = lead angle
    assert wheel.tip_radius == pytest.approx((Z2 + 2) * M_X / 2, rel=1e-12)
    pair = layout.worms["w"]
    a = M_X * (Q + Z2) / 2
    assert pair.center_distance == pytest.approx(a, rel=1e-12)
    assert pair.throat_radius == pytest.approx(a - (Z2 + 2) * M_X / 2, rel=1e-12)
    assert pair.outer_radius == pytest.approx(((Z2 + 2) * M_X + 6 * M_X / (Z1 + 2)) / 2, rel=1e-12)
    pw, pg = layout.bodies["w"], layout.bodies["wheel"]
    assert math.hypot(pw.x - pg.x, pw.y - pg.y) == pytest.approx(a, rel=1e-12)


def _small_layout():
    compilation = compile_text(SMALL, "small.gear")
    assert not compilation.diagnostics.has_errors
    return prepare(compilation.model, compilation.model.train("small"))


def _land_radius() -> float:
    """Where the small wheel's tooth narrows to the 0.05 m_n tip land every gear keeps: the
    arc 2 r (s / (2 r2) + inv(alpha_t) - inv(alpha_y)) = 0.05 m_n, s = pi m_x / 2 - j_t, m_n
    = m_x cos(gamma), tan(alpha_t) = tan(20 deg) / cos(gamma), cos(alpha_y) = r_b2 / r."""
    gamma = math.atan(1 / 8)
    alpha = math.atan(math.tan(math.radians(20)) / math.cos(gamma))
    rb, inv = 7 * math.cos(alpha), (lambda x: math.tan(x) - x)
    land = lambda r: 2 * r * ((math.pi / 2 - 0.1) / 14 + inv(alpha) - inv(math.acos(rb / r))) - 0.05 * math.cos(gamma)  # noqa: E731
    lo, hi = 7.0, 9.0
    for _ in range(100):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if land(mid) > 0 else (lo, mid)
    return lo


def test_the_wheel_is_throated_by_the_worms_root() -> None:
    """The small pair's wheel (a = 11, r_a2 = 8, r_t = 3, b2 = 5 mm): through tooth 0's
    centre (angle z tan(gamma) / r2 at height z) its tip is at a - sqrt(r_t^2 - (z -
    b2/2)^2) inside the throat, else at the rim r_e2 = 8 + 3 m_x / (z1 + 2) = 9 mm or, lower
    (8.33 mm here), where the tooth's tip land narrows to 0.05 m_n."""
    layout = _small_layout()
    wheel = layout.specs["wheel"]
    solid = helical_wheel(layout.worms["w"], wheel, 0.0, 1)
    assert check_solid(solid).ok
    top = min(9.0, _land_radius())
    assert 8.3 < top < 8.4
    for z in (0.2, 1.0, 2.5, 3.4, 4.9):
        expected = min(top, 11 - math.sqrt(9 - (z - 2.5) ** 2))
        a = z * math.tan(wheel.helix) / 7
        hits = _crossings(solid, (0.0, 0.0, z), (math.cos(a), math.sin(a), 0.0))
        assert max(hits) == pytest.approx(expected, rel=1e-7)


def test_small_worm_pair_meshes_with_its_backlash() -> None:
    """A small pair posed at a third of a worm turn (the poses across a pitch, and `gearlang
    cad --check` itself, are benchmarks/sweeps/test_worm_sweep.py's): no overlap, the least
    flank distance j_t cos(alpha_n) cos(gamma) / 2 (the backlash all on the wheel, the
    thread centred) within 1 um."""
    layout = _small_layout()
    # the rim circle (9 mm) is inside the worm's tip cylinder (5 mm, a = 11 mm) for
    # y < sqrt(9^2 - 6^2) = 6.71 mm: asin(6.71 / 9) = 0.842 rad = 1.88 pitches, so 2 + 1
    assert window(layout.specs["w"], layout.specs["wheel"], 11.0, 9.0) == 3
    gamma = math.atan(1 / 8)
    expected = 0.1 * math.cos(math.radians(20)) * math.cos(gamma) / 2
    angle = 2 * math.pi / 3
    report = PairReport("w", "wheel", angle, *check_worm_pair(layout, layout.pairs[0], "w", "wheel", angle, {}))
    assert report.expected_distance == pytest.approx(expected, rel=1e-12)
    assert report.figures.overlap_volume == 0.0
    assert report.figures.min_distance == pytest.approx(expected, abs=1e-3)
    assert report.ok


def test_codegen_writes_the_worm_example() -> None:
    """`gearlang codegen`'s script of examples/worm_reducer.gear's reducer (the command's
    exit 0: benchmarks/sweeps/test_worm_sweep.py): the ZI worm and its throated wheel as build123d functions,
    the worm's frame and the wheel's throat as the hand formulas give them: the worm (60 mm
    long, as given) centred at the wheel's mid face (b2 = 30 mm), a = m_x (q + z2) / 2 =
    100 mm from the wheel's axis along x_dir, z_dir normal to it and to the wheel's axis;
    throat tube r_t = a - (z2 + 2) m_x / 2 = 16 mm, tips on r_e2. (The script's solids
    against `gearlang cad`'s: benchmarks/sweeps/test_cad_sweeps.py.)"""
    import ast
    from gearlang.cad.codegen import write_script
    text = write_script(_reducer_layout())
    assert "import gearlang" not in text and "from gearlang" not in text
    tree = ast.parse(text)
    functions = {node.name for node in tree.body if isinstance(node, ast.FunctionDef)}
    assert {"helical_gear", "worm_wheel", "worm_placed"} <= functions

    def value(node: ast.expr) -> object:   # the parameter block: literals and dict(...) calls
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict":
            return {k.arg: value(k.value) for k in node.keywords}
        if isinstance(node, ast.Dict):
            return {ast.literal_eval(k): value(v) for k, v in zip(node.keys, node.values)}
        return ast.literal_eval(node)
    values = {node.targets[0].id: value(node.value) for node in tree.body
              if isinstance(node, ast.Assign) and node.targets[0].id in ("GEARS", "BODIES")}
    wheel_axis, frame = values["BODIES"]["wheel"]["axis"], values["BODIES"]["w"]["worm"]
    (ox, oy, oz), n, d = frame["origin"], frame["x_dir"], frame["z_dir"]
    assert oz == pytest.approx(30 / 2) and frame["length"] == pytest.approx(60)   # the example gives it
    assert math.hypot(wheel_axis[0] - ox, wheel_axis[1] - oy) == pytest.approx(M_X * (Q + Z2) / 2)
    assert (ox + 100 * n[0], oy + 100 * n[1]) == pytest.approx(tuple(wheel_axis))
    assert sum(a * b for a, b in zip(n, d)) == pytest.approx(0, abs=1e-12) and d[2] == 0 and n[2] == 0
    a, tube, height = values["GEARS"]["wheel"]["throat"]
    assert (a, tube, height) == pytest.approx((M_X * (Q + Z2) / 2, M_X * (Q + Z2) / 2 - (Z2 + 2) * M_X / 2, 15))
    wheel, r_a2 = values["GEARS"]["wheel"], (Z2 + 2) * M_X / 2
    # tips raised to the blank's r_e2 = r_a2 + 3 m_x / (z1 + 2) = 87 mm, where the tooth
    # comes to a point short of it: the tip circle is where the land narrows to 0.05 m_n
    assert wheel["pitch_radius"] + wheel["addendum"] * wheel["module"] == pytest.approx(r_a2 + 3 * M_X / (Z1 + 2))
    assert r_a2 < wheel["tip_radius"] < r_a2 + 3 * M_X / (Z1 + 2)


def test_codegen_refuses_a_shifted_worm_wheel(tmp_path, capsys) -> None:
    """What `gearlang cad` refuses codegen refuses too: a shifted wheel, a located
    cad-unsupported-mesh, exit 1, no script."""
    spec, out = tmp_path / "shifted.gear", tmp_path / "model.py"
    spec.write_text(SMALL.replace("teeth = 14,", "teeth = 14, profile_shift = 0.5,"), encoding="utf-8")
    assert cli.main(["codegen", str(spec), "-o", str(out)]) == 1 and not out.exists()
    err = capsys.readouterr().err
    assert "error[cad-unsupported-mesh]" in err and "shifted.gear:6:" in err, err
    assert "cad-worm-mesh" not in err and "Traceback" not in err


def test_the_worm_has_no_planar_outline_but_its_wheel_has() -> None:
    """DXF and SVG outlines are mid-plane sections normal to a gear's axis: the worm's axis
    lies in that plane, so it is left out; the wheel's section is its outline."""
    from gearlang.cad.export.sections import has_outline, left_out
    layout = _reducer_layout()
    assert left_out(layout) == ["w"]
    assert has_outline(layout, "wheel")
