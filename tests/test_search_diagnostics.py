"""Bad input to `gearlang search` / `gearlang states` ends in a located diagnostic with a
stable code and a help line (exit 1), never a hang or a traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gearlang.cli import main
from gearlang.frontend import compile_text

PLANETARY = """
param Ns {domain} "sun teeth"
param Np = 24
train egt {{
    ground frame
    gear sun (teeth = Ns)
    carrier arm
    gear planet (teeth = Np) x 3
    ring annulus (teeth = Ns + 2*Np)
    revolute sun, arm, annulus -> frame
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    {extra}
}}
"""


def _codes(text: str) -> list[str]:
    return [d.code for d in compile_text(text).diagnostics if d.severity.value == "error"]


@pytest.mark.parametrize("domain,code", [
    ("in 40..12", "empty-domain"), ("in []", "empty-domain"), ("in 1.5..3", "bad-domain"),
    ("in 2mm", "bad-domain"), ("in [1, 2mm]", "bad-domain")])
def test_bad_domains(domain: str, code: str) -> None:
    compilation = compile_text(PLANETARY.format(domain=domain, extra=""))
    found = [d for d in compilation.diagnostics if d.code == code]
    assert found and found[0].span is not None and found[0].help


@pytest.mark.parametrize("objective,message", [
    ("minimize [1, 2]", "a list"), ("minimize sun", "`sun` is a"),
    ("minimize planets_evenly_spaced", "is a check"), ("minimize 3 + 4", "constant")])
def test_objective_must_be_a_number(objective: str, message: str) -> None:
    text = PLANETARY.format(domain="in 12..40", extra=f"search {{ {objective} }}")
    diagnostics = [d for d in compile_text(text).diagnostics if d.code == "objective-not-a-number"]
    assert diagnostics and message in diagnostics[0].message and diagnostics[0].span is not None


def test_keep_and_blocks() -> None:
    def spec(extra: str) -> str:
        return PLANETARY.format(domain="in 12..40", extra=extra)
    assert "bad-value" in _codes(spec("search { keep 0 }"))
    assert "duplicate-search" in _codes(spec("search { keep 2 }\n search { keep 3 }"))


def test_search_in_component() -> None:
    text = """
component c(a) {
    port g
    ground frame
    param x in 1..3
    gear g (teeth = a)
    revolute g -> frame
}
train t { ground frame; set s = c(a = 20) }
"""
    assert "search-in-component" in _codes(text)


def _search(tmp_path: Path, text: str, capsys, *extra: str) -> tuple[int, str]:
    spec = tmp_path / "spec.gear"
    spec.write_text(text)
    code = main(["search", str(spec), "--color", "never", *extra])
    return code, capsys.readouterr().err


def test_too_large_says_how_many_and_which_limit(tmp_path: Path, capsys) -> None:
    text = PLANETARY.format(domain="in 1..20000", extra="").replace("param Np = 24", "param Np in 1..20000")
    code, err = _search(tmp_path, text, capsys)
    assert code == 1 and "error[search-too-large]" in err
    assert "400,000,000 candidates" in err and "--limit search_candidates=400000000" in err
    code, err = _search(tmp_path, text, capsys, "--limit", "search_candidates=1000")
    assert code == 1 and "--limit search_candidates=400000000" in err and "spec.gear:2:" in err


def test_nothing_to_search_and_free_params(tmp_path: Path, capsys) -> None:
    code, err = _search(tmp_path, PLANETARY.format(domain="= 30", extra="search { keep 2 }"), capsys)
    assert code == 1 and "error[nothing-to-search]" in err and "param Ns in 12..60" in err
    text = PLANETARY.format(domain="in 12..40", extra="").replace("param Np = 24", "param Np")
    code, err = _search(tmp_path, text, capsys)
    assert code == 1 and "error[param-without-domain]" in err and "spec.gear:3:" in err


def test_usage_errors_exit_2(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "spec.gear"
    spec.write_text(PLANETARY.format(domain="in 12..40", extra=""))
    assert main(["search", str(spec), "-o", "out.txt"]) == 2
    with pytest.raises(SystemExit) as exc:
        main(["search", str(spec), "--workers", "2", "--scheduler", "tcp://x:1"])
    assert exc.value.code == 2


def test_no_design_found_is_not_an_error(tmp_path: Path, capsys) -> None:
    text = PLANETARY.format(domain="in 12..14", extra="require ratio(sun -> arm, held = [annulus]) == 1/2")
    spec = tmp_path / "spec.gear"
    spec.write_text(text)
    assert main(["search", str(spec), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["candidates"] == [] and data["space"]["solutions"] == 0


def test_states_needs_shift_elements(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "spec.gear"
    spec.write_text(PLANETARY.format(domain="= 30", extra=""))
    assert main(["states", str(spec), "--color", "never"]) == 1
    err = capsys.readouterr().err
    assert "error[no-shift-elements]" in err
    # the help's statements name the train's own bodies: pasted in, they compile (a review
    # found `brake B1 : sun` offered to a train without a sun)
    import re

    from gearlang.frontend import compile_text
    suggested = re.findall(r"`((?:brake|clutch) [^`]+)`", err.split("help:")[1])
    assert suggested
    text = spec.read_text()
    pasted = text[:text.rindex("}")] + "\n".join(f"    {s}" for s in suggested) + "\n}\n"
    assert not [d.code for d in compile_text(pasted, "s.gear").diagnostics if d.severity.value == "error"]


def test_dump_shows_domains_relative_tolerances_and_the_search(capsys) -> None:
    example = Path(__file__).resolve().parent.parent / "examples" / "planetary_search.gear"
    assert main(["dump", str(example)]) == 0
    out = capsys.readouterr().out
    assert "param Ns value=- in=12..60" in out and "param n value=- in=(3, 4, 5)" in out
    assert "== 1/7 +- 3/200 relative" in out and "search minimize=teeth(annulus) keep=5" in out


def test_an_unreachable_scheduler_is_a_diagnostic(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "spec.gear"
    spec.write_text(PLANETARY.format(domain="in 12..14", extra=""))
    assert main(["search", str(spec), "--scheduler", "tcp://127.0.0.1:1", "--color", "never"]) == 2   # where to run: a misuse
    err = capsys.readouterr().err
    assert "error[scheduler-unreachable]" in err and "--workers N" in err


SERIES = """param m {domain} "module"
param Ns in 12..40
train t {{
    ground frame
    gear a (teeth = Ns, module = m)
    gear b (teeth = 40, module = m)
    revolute a, b -> frame
    mesh a -- b
    search {{ minimize center_distance(a -- b) }}
}}
"""


@pytest.mark.parametrize("domain,fix", [
    ("in iso54_first", "add `import std.series.iso54` at the top of the file"),
    ("in my_modules", "declare it: `series my_modules = [1mm, 1.5mm, 2mm]`")])
def test_a_domain_naming_no_series_says_where_one_comes_from_and_nothing_more(domain: str, fix: str) -> None:
    """One diagnostic at the name (not "no parameter named", not a unit mismatch at every
    use of the parameter), whose help says which import declares it when the stdlib does."""
    text = SERIES.format(domain=domain)
    errors = [d for d in compile_text(text).diagnostics if d.severity.value == "error"]
    assert [d.code for d in errors] == ["unknown-name"]
    assert errors[0].message == f"no series named `{domain.split()[1]}`"
    assert (errors[0].span.line, errors[0].span.column) == (1, 12)
    assert errors[0].help.startswith(fix)
    fixed = "import std.series.iso54\n" + text if "iso54" in domain else \
        "series my_modules = [1mm, 1.5mm, 2mm]\n" + text
    assert _codes(fixed) == []


def test_a_domain_list_holding_a_free_param_is_bad_domain() -> None:
    """`param n in [3, k]` with `k` a param without a value: a searched list must hold
    numbers (docs/language.md, search domains), and `k` is a symbol, so the error is at
    `k` (line 2, column 16), not a domain of the symbol."""
    text = ('param k "free"\nparam n in [3, k]\ntrain t {\n    module 2mm\n    ground frame\n'
            '    gear a (teeth = n)\n    gear b (teeth = 40)\n    revolute a, b -> frame\n'
            '    mesh a -- b\n}\n')
    found = [d for d in compile_text(text, "d.gear").diagnostics if d.code == "bad-domain"]
    assert [(d.message, d.span.line, d.span.column, d.span.text) for d in found] == [
        ("the values of `n` must be numbers of one kind", 2, 16, "k")]


PAIR_SEARCH = """param N in 20..24
train t {{
    module 1mm
    ground frame
    gear a (teeth = 20)
    gear b (teeth = N)
    revolute a, b -> frame
    mesh a -- b
    {analyze}
    search {{ minimize speed(b) }}
}}
"""


def test_an_objective_no_design_can_measure_is_an_error_not_a_crash(tmp_path: Path, capsys) -> None:
    # no `drive`: speed(b) has no value in any design (it was an internal error, exit 3)
    code, err = _search(tmp_path, PAIR_SEARCH.format(analyze=""), capsys)
    assert code == 1 and "error[objective-unavailable]" in err and "internal-error" not in err
    assert "`analyze { input a  output b  drive a = 1500rpm, 20N*m }`" in err
    # with that block: w_b = -w_a 20/N, so the least speed (most negative) is N = 20, -1500 rpm
    spec = tmp_path / "driven.gear"
    spec.write_text(PAIR_SEARCH.format(analyze="analyze { input a  output b  drive a = 1500rpm, 20N*m }"))
    code = main(["search", str(spec), "--format", "json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["candidates"][0]["params"]["N"] == 20


def test_write_onto_a_file_and_a_limit_without_value_are_usage_errors(tmp_path: Path, capsys) -> None:
    spec = tmp_path / "spec.gear"
    spec.write_text(PLANETARY.format(domain="in 12..40", extra=""))
    (tmp_path / "afile").write_text("")
    assert main(["search", str(spec), "--write", str(tmp_path / "afile")]) == 2   # was exit 3 after the sweep
    assert "--write takes a folder" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["check", "--limit", "teeth", str(spec)])
    assert exc.value.code == 2 and "--limit teeth needs a value: --limit teeth=" in capsys.readouterr().err


def test_a_domain_of_angles_is_searched_and_written_exactly(tmp_path: Path, capsys) -> None:
    # it was an internal error (sympy.Float of 29*pi/360). By hand, 20/40 at module 2: at
    # 14.5 deg the 20-tooth pinion is undercut (z_min 30.8), its involute starts 1.16 mm past
    # T on the line of action (tests/test_undercut_form.py's simulated generation), and the
    # wheel's tip, reaching 6.24 mm, stops there: eps = (5.436 + 5.008 - 1.162) / 6.083 =
    # 1.526, below 20 deg's uncut (4.596 + 5.059) / 5.904 = 1.635, so 20 deg ranks first.
    spec = tmp_path / "pair.gear"
    spec.write_text("param alpha in [14.5deg, 20deg]\ntrain pair {\n    module 2mm\n    pressure_angle alpha\n"
                    "    ground frame\n    gear a (teeth = 20)\n    gear b (teeth = 40)\n"
                    "    revolute a, b -> frame\n    mesh a -- b\n    search { maximize contact_ratio(a -- b) }\n}\n")
    assert main(["search", str(spec), "--format", "json", "--write", str(tmp_path / "out")]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["params"][0]["unit"] == "deg"
    assert [round(c["params"]["alpha"], 9) for c in data["candidates"]] == [20.0, 14.5]
    written = sorted((tmp_path / "out").glob("*.gear"))
    assert "param alpha = 20deg" in written[0].read_text()
    assert main(["check", str(written[0])]) == 0


def test_a_searched_drive_speed_is_swept(tmp_path: Path, capsys) -> None:
    # w_b = -w/2 (20 drives 40) >= -1200 rpm holds for w <= 2400 rpm: 1000 and 2000 rpm
    # (it was nothing-to-search, "every value here is fixed", with `w` in a domain)
    spec = tmp_path / "pair.gear"
    spec.write_text("param w in [1000rpm, 2000rpm, 3000rpm]\ntrain pair {\n    module 2mm\n    ground frame\n"
                    "    gear a (teeth = 20)\n    gear b (teeth = 40)\n    revolute a, b -> frame\n    mesh a -- b\n"
                    "    analyze { input a  output b  drive a = w }\n    require speed(b) >= -1200rpm\n"
                    "    search { keep 3 }\n}\n")
    assert main(["search", str(spec), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["params"][0]["unit"] == "rpm"
    assert sorted(round(c["params"]["w"], 9) for c in data["candidates"]) == [1000.0, 2000.0]


def test_a_designs_ratios_name_each_state_once(tmp_path: Path, capsys) -> None:
    # low: ring braked, g = S/(S + 72) = 24/96 = 1/4 at S = 24; high: locked up, g = 1
    spec = tmp_path / "box.gear"
    spec.write_text("import std.planetary.simple_planetary\nparam S in 20..24\ntrain two_speed {\n"
                    "    module 2mm\n    ground case\n    shaft  input, output\n"
                    "    set ps = simple_planetary(sun = S, ring = 72, planets = 3)\n    revolute input -> case\n"
                    "    join input, ps.sun\n    join output, ps.carrier\n    brake  low_brake : ps.ring\n"
                    "    clutch lock_up   : ps.ring -- ps.sun\n    states { low : low_brake   high : lock_up }\n"
                    "    analyze { input input  output output  states all }\n    search { keep 2 }\n}\n")
    assert main(["search", str(spec), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    best = next(c for c in data["candidates"] if c["params"]["S"] == 24)
    assert [(r["state"], r["g"]) for r in best["ratios"]] == [("low", "1/4"), ("high", "1")]
