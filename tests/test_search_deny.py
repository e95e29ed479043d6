"""`gearlang search --deny warnings|CODE` against designs whose warnings are worked out here
by hand: a spur pair (module 1 mm, 20 deg, no profile shift, ISO 53 rack: h_fP* = 1.25,
rho_fP* = 0.38) whose pinion runs over 12..30 teeth and whose wheel has twice as many.

The oracle, written out from the textbook formulas (not gearlang's code):
- undercut when z < z_min = 2 h_FfP* / sin^2(a), h_FfP* = h_fP* - rho_fP* (1 - sin a) (17.097);
- involute interference when a tip reaches past the interference point: the mate's tip to
  the pitch point along the line of action, sqrt(r_a'^2 - r_b'^2) - r' sin a, exceeds r sin a;
- tip interference when the start of active profile, sqrt(r_b^2 + (a_w sin a - sqrt(r_a'^2
  - r_b'^2))^2), lies below the form circle sqrt(r_b^2 + (r sin a - h_FfP / sin a)^2)
  (a gear that is not undercut: on an undercut one the oracle does not decide it, and the
  analysis gives none there for these pairs, which the tests only see agree);
- a low contact ratio when (sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a_w sin a) /
  (pi m cos a) < 1.2.
The face width (10 m) is within 9..14 m and no speed is given: no other warning can arise.
The kept designs must be exactly the best hand-computed warning-free ones, in rank order.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from gearlang.cli import main
from gearlang.frontend import compile_text
from gearlang.search.compile import compile_problem
from gearlang.search.run import search

PAIR = """param Na in 12..{top} "pinion teeth"
param Nb in 12..60 "wheel teeth"
train pair {{
    module 1mm
    face_width 10mm
    ground frame
    gear a (teeth = Na)
    gear b (teeth = Nb)
    revolute a, b -> frame
    mesh a -- b
    analyze {{ input a  output b }}
    require ratio(a -> b) == -1/2
    search {{ minimize teeth(b); keep {keep} }}
}}
"""
SEARCH_LINE = 13   # `search { ... }` in PAIR
ROOT = Path(__file__).resolve().parent.parent

ALPHA = math.radians(20)
H_FFP = 1.25 - 0.38 * (1 - math.sin(ALPHA))   # where the rack's straight flank ends, in modules


def undercut(z: int) -> bool:
    return z < 2 * H_FFP / math.sin(ALPHA) ** 2


def warnings_by_hand(z1: int) -> list[str]:
    """The warning codes of the pair z1 / 2 z1 (module 1), in the analysis' order."""
    z2 = 2 * z1
    r1, r2 = z1 / 2, z2 / 2
    rb1, rb2 = r1 * math.cos(ALPHA), r2 * math.cos(ALPHA)
    ra1, ra2 = r1 + 1, r2 + 1
    a_w = r1 + r2
    reach1, reach2 = math.sqrt(ra1 ** 2 - rb1 ** 2), math.sqrt(ra2 ** 2 - rb2 ** 2)
    out = ["undercut"] if undercut(z1) or undercut(z2) else []
    # involute interference: the tips of b past a's interference point, or a's past b's
    if reach2 - r2 * math.sin(ALPHA) > r1 * math.sin(ALPHA) or \
            reach1 - r1 * math.sin(ALPHA) > r2 * math.sin(ALPHA):
        out.append("involute-interference")
    elif not out:
        for rb, r, reach_other in ((rb1, r1, reach2), (rb2, r2, reach1)):
            sap = math.hypot(rb, a_w * math.sin(ALPHA) - reach_other)
            form = math.hypot(rb, r * math.sin(ALPHA) - H_FFP / math.sin(ALPHA))
            if sap < form - 1e-3:
                out.append("tip-interference")
    if not out and (reach1 + reach2 - a_w * math.sin(ALPHA)) / (math.pi * math.cos(ALPHA)) < 1.2:
        out.append("contact-ratio-low")
    return out


def ranked(top: int) -> list[int]:
    """Every solution's pinion, best first: Nb = 2 Na exactly, ranked by Nb."""
    return [z for z in range(12, top + 1) if 2 * z <= 60]


def _search(top: int = 30, keep: int = 5, deny: list[str] | None = None, **kwargs):
    from gearlang.search.deny import parse

    train = compile_text(PAIR.format(top=top, keep=keep)).model.trains[0]
    denied, wrong = parse(deny)
    assert wrong is None
    return search(train, compile_problem(train), deny=denied, **kwargs)


def _pinions(result) -> list[int]:
    return [int(d.params["Na"]) for d in result.designs]


@pytest.mark.parametrize("deny, free", [
    (["undercut"], lambda z: not undercut(z)),
    (["warnings"], lambda z: not warnings_by_hand(z)),
    (["involute-interference"], lambda z: "involute-interference" not in warnings_by_hand(z)),
    (["involute-interference", "undercut", "undercut"], lambda z: not warnings_by_hand(z))])
def test_denied_designs_are_dropped_and_the_next_ones_kept(deny, free) -> None:
    assert [z for z in range(12, 31) if undercut(z)] == list(range(12, 18))   # z_min = 17.097
    assert all(warnings_by_hand(z) == [] for z in range(18, 31))
    result = _search(deny=deny)
    order = ranked(30)
    expected = [z for z in order if free(z)][:5]
    assert _pinions(result) == expected
    # dropped: every solution ranked before the last kept one that has a denied warning
    looked = order[:order.index(expected[-1]) + 1]
    dropped = [z for z in looked if not free(z)]
    assert result.denied == len(dropped)
    codes: dict[str, int] = {}
    for z in dropped:
        for code in warnings_by_hand(z):
            if "warnings" in deny or code in deny:
                codes[code] = codes.get(code, 0) + 1
    assert result.denied_codes == codes
    for design in result.designs:   # what is kept may still have a warning not denied
        assert [d.code for d in design.warnings] == warnings_by_hand(int(design.params["Na"]))


def test_without_deny_each_kept_design_shows_its_warnings(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR.format(top=30, keep=5), encoding="utf-8")
    assert main(["search", str(spec), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [c["params"]["Na"] for c in data["candidates"]] == ranked(30)[:5]
    for candidate in data["candidates"]:
        shown = candidate["warnings"]
        assert [w["code"] for w in shown] == warnings_by_hand(candidate["params"]["Na"])
        assert all(w["file"] and w["line"] and w["help"] for w in shown)
    assert data["deny"] == {"asked": [], "dropped": 0, "codes": {}} and data["space"]["denied"] == 0
    assert main(["search", str(spec), "--color", "never"]) == 0
    out = capsys.readouterr().out
    for number, z in enumerate(ranked(30)[:5], 1):
        assert f"  #{number}: {', '.join(warnings_by_hand(z))}\n" in out
    assert main(["search", str(spec), "-o", str(tmp_path / "r.csv")]) == 0
    rows = (tmp_path / "r.csv").read_text(encoding="utf-8").splitlines()
    assert rows[0].endswith(",warnings")
    assert [r.rsplit(",", 1)[1] for r in rows[1:]] == [" ".join(warnings_by_hand(z)) for z in ranked(30)[:5]]


def test_the_counts_dropped_are_said_in_text_and_json(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR.format(top=30, keep=5), encoding="utf-8")
    assert main(["search", str(spec), "--deny", "warnings", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [c["params"]["Na"] for c in data["candidates"]] == [18, 19, 20, 21, 22]
    assert all(c["warnings"] == [] for c in data["candidates"])
    by_hand = {"undercut": 6, "involute-interference": sum("involute-interference" in warnings_by_hand(z)
                                                           for z in range(12, 18))}
    assert data["deny"] == {"asked": ["warnings"], "dropped": 6, "codes": by_hand}
    assert data["space"]["denied"] == 6
    assert main(["search", str(spec), "--deny", "warnings", "--color", "never"]) == 0
    out = capsys.readouterr().out
    assert ("6 of the best exact solutions were dropped for a warning denied by --deny warnings: "
            f"undercut (6), involute-interference ({by_hand['involute-interference']})") in out
    assert "none with a warning denied by --deny warnings" in out and "#1:" not in out


def test_when_none_survive_designs_denied_says_which_warnings(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR.format(top=17, keep=5), encoding="utf-8")   # every pinion undercut
    assert main(["search", str(spec), "--deny", "warnings", "--color", "never"]) == 1
    captured = capsys.readouterr()
    assert "no design is free of the denied warnings" in captured.out
    err = captured.err
    assert "error[designs-denied]" in err and f"pair.gear:{SEARCH_LINE}:5" in err
    assert "`undercut` (6)" in err and "Traceback" not in err
    assert "help: leave out --deny warnings" in err
    assert "the best of them, Na = 12, Nb = 24, has: undercut at" in err
    assert main(["search", str(spec), "--deny", "undercut", "--format", "json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["candidates"] == [] and data["deny"]["dropped"] == 6
    found = [d for d in data["diagnostics"] if d["code"] == "designs-denied"]
    assert found and found[0]["line"] == SEARCH_LINE and found[0]["column"] == 5 and found[0]["help"]
    # some survive: fewer than keep is no error
    spec.write_text(PAIR.format(top=19, keep=5), encoding="utf-8")
    assert main(["search", str(spec), "--deny", "warnings", "--format", "json"]) == 0
    assert [c["params"]["Na"] for c in json.loads(capsys.readouterr().out)["candidates"]] == [18, 19]


def test_written_designs_pass_check_deny_warnings(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR.format(top=30, keep=3), encoding="utf-8")
    designs = tmp_path / "designs"
    assert main(["search", str(spec), "--deny", "warnings", "--write", str(designs)]) == 0
    assert sorted(p.name for p in designs.iterdir()) == ["pair_1.gear", "pair_2.gear", "pair_3.gear"]
    capsys.readouterr()
    assert main(["check", str(designs), "--deny", "warnings"]) == 0
    # and without --deny the first written design is the undercut 12-tooth one, which fails it
    assert main(["search", str(spec), "--write", str(tmp_path / "plain")]) == 0
    assert main(["check", str(tmp_path / "plain" / "pair_1.gear"), "--deny", "warnings"]) == 1


def test_a_spec_wide_warning_denied_stops_before_the_sweep(tmp_path: Path, capsys) -> None:
    text = PAIR.format(top=30, keep=5).replace("    gear b (teeth = Nb)\n",
                                               "    gear b (teeth = Nb)\n    gear c (teeth = 20)\n"
                                               "    revolute c -> frame\n")
    spec = tmp_path / "pair.gear"
    spec.write_text(text, encoding="utf-8")
    assert main(["search", str(spec), "--deny", "unconnected-body", "--color", "never"]) == 1
    captured = capsys.readouterr()
    assert "warning[unconnected-body]" in captured.err and "error[designs-denied]" in captured.err
    assert f"pair.gear:{SEARCH_LINE + 2}:5" in captured.err and captured.out == ""
    assert main(["search", str(spec), "--deny", "undercut", "--format", "json"]) == 0   # not denied
    assert [c["params"]["Na"] for c in json.loads(capsys.readouterr().out)["candidates"]] == [18, 19, 20, 21, 22]


@pytest.mark.parametrize("value, said", [
    ("undercutt", "did you mean `undercut`?"), ("internal-interference", "is an error"),
    ("redundant-constraints", "is a note"), ("cad-flexible-mesh", "not `cad-flexible-mesh`"),
    ("errors", "--deny takes `warnings` or a warning code")])
def test_a_value_deny_does_not_take_is_a_usage_error(value: str, said: str, tmp_path: Path, capsys) -> None:
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR.format(top=30, keep=5), encoding="utf-8")
    assert main(["search", str(spec), "--deny", value, "-o", str(tmp_path / "r.json")]) == 2
    err = capsys.readouterr().err
    assert said in err and err.startswith("gearlang search: error:") and "Traceback" not in err
    assert not (tmp_path / "r.json").exists()


def test_the_codes_deny_takes_are_the_analysis_warnings() -> None:
    from gearlang.search.deny import catalogue, warning_codes

    codes = set(warning_codes())
    assert {"undercut", "tip-interference", "involute-interference", "contact-ratio-low", "thin-tips",
            "face-width-range", "unconnected-body", "coaxial"} <= codes
    assert not any(c.startswith("cad-") for c in codes)
    assert "internal-interference" not in codes and catalogue()["internal-interference"] == {"error"}
    documented = re.findall(r"^#+ `([a-z0-9-]+)`\n\nwarning", (ROOT / "docs" / "errors.md").read_text(encoding="utf-8"), re.M)
    assert codes <= set(documented) | {"coaxial", "center-distance-inconsistent"}   # those two: errors first


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_deny_on_a_cluster_keeps_the_same_designs(client) -> None:
    """The sweep runs on the workers; the full analysis (and so --deny) in this process."""
    local = _search(deny=["warnings"])
    remote = _search(deny=["warnings"], client=client)
    assert _pinions(remote) == _pinions(local) == [z for z in ranked(30) if not warnings_by_hand(z)][:5]
    assert (remote.denied, remote.denied_codes) == (local.denied, local.denied_codes) and remote.workers == 2


def test_deny_with_workers_on_the_command_line(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "pair.gear"
    spec.write_text(PAIR.format(top=30, keep=5), encoding="utf-8")
    assert main(["search", str(spec), "--deny", "undercut", "--workers", "2", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [c["params"]["Na"] for c in data["candidates"]] == [z for z in ranked(30) if not undercut(z)][:5]
    assert data["workers"] == 2 and data["deny"]["codes"] == {"undercut": 6}
