"""`gearlang plot`: files named <train>-<pair>-<kind>, readable images, usage errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from gearlang.cli import main

NONCIRCULAR = """
train elliptic_pair {
    ground frame
    gear a (noncircular)
    gear b (noncircular)
    revolute a -> frame
    revolute b -> frame at 60mm
    mesh a -- b  g(v) = 1 + 3/10*cos(v)
}
"""

SPUR = """
train spur {
    module 2mm
    ground frame
    gear p (teeth = 20)
    ring r (teeth = 60)
    gear w (teeth = 40)
    revolute p, w, r -> frame
    mesh p -- w
}
"""


def _write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_noncircular_plots(tmp_path, capsys):
    spec = _write(tmp_path, "nc.gear", NONCIRCULAR)
    out = tmp_path / "plots"
    assert main(["plot", spec, "-o", str(out), "--format", "both"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == ["elliptic_pair-a--b-centrodes.png", "elliptic_pair-a--b-centrodes.svg",
                     "elliptic_pair-a--b-transmission.png", "elliptic_pair-a--b-transmission.svg"]
    assert (out / "elliptic_pair-a--b-transmission.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = (out / "elliptic_pair-a--b-transmission.svg").read_text()
    assert "input angle v_i (deg)" in svg and "elliptic_pair" in svg
    printed = capsys.readouterr().out.split()
    assert len(printed) == 4


def test_line_of_action_plot(tmp_path):
    spec = _write(tmp_path, "spur.gear", SPUR)
    assert main(["plot", spec, "-o", str(tmp_path), "--format", "svg", "--train", "spur"]) == 0
    svg = (tmp_path / "spur-p--w-line-of-action.svg").read_text()
    assert "approach" in svg and "recess" in svg and "x (mm)" in svg


def test_unknown_train_is_a_usage_error(tmp_path, capsys):
    spec = _write(tmp_path, "spur.gear", SPUR)
    assert main(["plot", spec, "-o", str(tmp_path), "--train", "nope"]) == 2
    assert "error[unknown-train]: no train `nope`" in capsys.readouterr().err


def test_errors_in_the_file_exit_1(tmp_path, capsys):
    spec = _write(tmp_path, "bad.gear", "train t { gear }")
    assert main(["plot", spec, "-o", str(tmp_path)]) == 1
    assert "error" in capsys.readouterr().err


SPATIAL = """
train diff {
    module 3mm
    face_width 12mm
    ground frame
    gear pinion (teeth = 16)
    gear crown (teeth = 40)
    revolute pinion, crown -> frame
    mesh pinion -- crown (kind = bevel, shaft_angle = 90deg)
}
train skew {
    module 2mm
    ground frame
    gear a (teeth = 20, helix = 45deg, hand = right)
    gear b (teeth = 30, helix = 45deg, hand = right)
    revolute a, b -> frame
    mesh a -- b (kind = crossed)
}
"""


def test_bevel_and_crossed_pairs_plot_their_equivalent_spur_pair(tmp_path):
    spec = _write(tmp_path, "spatial.gear", SPATIAL)
    assert main(["plot", spec, "-o", str(tmp_path), "--format", "svg"]) == 0
    bevel = (tmp_path / "diff-pinion--crown-line-of-action.svg").read_text()
    assert "Tredgold back-cone spur pair" in bevel and "approach" in bevel
    crossed = (tmp_path / "skew-a--b-line-of-action.svg").read_text()
    assert "normal-section estimate" in crossed and "recess" in crossed


def test_line_of_action_plot_shows_the_reports_approach(tmp_path):
    # issue 11.12: the seed planetary's planet-annulus approach is cut where the planet's
    # involute starts. By hand (ISO 53, m = 2, z = 21): the rack's straight flank ends
    # h_F0 = (1.25 - 0.38 (1 - sin 20 deg)) m above the reference line, so the involute
    # starts h_F0 / sin(20 deg) from the pitch point: 5.847 mm, where the ring's tips would
    # reach r_r sin a - sqrt(r_a^2 - r_b^2) = 6.670 mm (the plot used to label that)
    import math
    import re
    from gearlang.analysis.api import analyze

    a, m = math.radians(20), 2.0
    approach = (1.25 - 0.38 * (1 - math.sin(a))) * m / math.sin(a)
    reach = 72 * math.sin(a) - math.sqrt(70 ** 2 - (72 * math.cos(a)) ** 2)
    assert round(approach, 3) == 5.847 and round(reach, 2) == 6.67
    root = Path(__file__).resolve().parent.parent
    spec = str(root / "examples" / "seed" / "planetary.gear")
    assert main(["plot", spec, "-o", str(tmp_path), "--format", "svg"]) == 0
    svg = (tmp_path / "egt-planet--annulus-line-of-action.svg").read_text()
    labels = re.findall(r"approach \(([0-9.]+) mm\)", svg)
    assert labels and all(float(x) == float(f"{approach:.3g}") for x in labels)
    assert f"tip reach past the involute ({reach - approach:.3g} mm)" in svg
    pair = next(p for p in analyze(spec).trains[0].pairs if p.name == "planet--annulus")
    assert pair.value("approach_length") * 1000 == pytest.approx(approach, rel=1e-9)


def test_an_output_whose_suffix_is_no_figure_format_is_a_misuse(tmp_path, capsys) -> None:
    """`-o plots/x.jpg` made a folder named x.jpg and wrote the figures in it."""
    target = tmp_path / "plots" / "x.jpg"
    planetary = Path(__file__).resolve().parent.parent / "examples" / "seed" / "planetary.gear"
    assert main(["plot", str(planetary), "-o", str(target)]) == 2
    assert "cannot tell the format from `.jpg`" in capsys.readouterr().err
    assert not (tmp_path / "plots").exists()


PAIR = """train t {{
    module 2mm
    ground frame
    {kind_a} a (noncircular)
    {kind_b} b (noncircular)
    revolute a -> frame
    revolute b -> frame at {at}
    mesh a -- b g(v) = {g}
}}
"""


@pytest.mark.parametrize("kind_a,kind_b,at,g0,g", [
    ("gear", "gear", 60, 1.3, "1 + 3/10*cos(v)"),      # external
    ("gear", "ring", 20, 0.6, "1/2 + 1/10*cos(v)"),    # the ring driven: the pitch point beyond the pinion
    ("ring", "gear", 20, 2.1, "2 + 1/10*cos(v)"),      # the ring driving: beyond the output pinion
])
def test_the_two_centrodes_touch_at_the_pitch_point(kind_a, kind_b, at, g0, g) -> None:
    """At v = 0 each curve, drawn about its own axis (the input's at 0, the output's at E as
    placed), passes through the pitch point, by hand at x = E g / (g - 1) for an internal pair
    and E g / (1 + g) for an external one (Eq. 1.5a). The ring's curve was drawn about -E."""
    from gearlang.analysis.api import analyze
    (found,) = analyze(PAIR.format(kind_a=kind_a, kind_b=kind_b, at=f"{at}mm", g=g)).trains[0].noncircular
    c = found.centrodes
    xi, yi = c.points_in()
    xo, yo = c.points_out()
    e = at / 1000
    pitch = e * g0 / (g0 - 1) if c.internal else e * g0 / (1 + g0)
    assert xi[0] == pytest.approx(pitch, rel=1e-9) and e + xo[0] == pytest.approx(pitch, rel=1e-9)
    assert abs(yi[0]) < 1e-12 * e and abs(yo[0]) < 1e-12 * e


def test_a_pair_the_analysis_refuses_is_plotted_with_its_error_and_exit_1(tmp_path, capsys) -> None:
    spec = _write(tmp_path, "neg.gear", PAIR.format(kind_a="gear", kind_b="gear", at="60mm", g="1/2 + cos(v)"))
    assert main(["plot", spec, "-o", str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert "error[centrode-crosses-axis]" in err
    assert any((tmp_path / "out").glob("*centrodes*"))
