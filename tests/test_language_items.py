"""Issue 11, the language and diagnostics items: structural mistakes (15), did-you-mean for
keywords and imports (16), numbered and empty states (18), states named like their
elements (20), and what a train may say without a `revolute` or with a compound carrier
(22). Each expected value is worked out here by hand (Willis, Eq. 1.23c), not read back
from gearlang."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest
import sympy

from gearlang.analysis.api import analyze
from gearlang.frontend import compile_text
from gearlang.source import Span

ROOT = Path(__file__).resolve().parent.parent


def codes(diagnostics) -> list[str]:
    return [d.code for d in diagnostics]


def line_of(span: Span) -> str:
    return span.source.line_text(span.line).strip()


def planetary(*, annulus: str = "ring annulus (teeth = 72)", planet_base: str = "arm",
              meshes: str = "mesh sun -- planet\n    mesh planet -- annulus", extra: str = "") -> str:
    return f"""train t {{
    module 2mm
    ground frame
    gear sun (teeth = 30)
    carrier arm
    gear planet (teeth = 21) x 3
    {annulus}
    revolute sun, arm -> frame
    revolute planet -> {planet_base}
    {extra}
    {meshes}
    analyze {{ input sun  output arm  held annulus }}
}}
"""


# ---------------------------------------------------------------- 15: structural mistakes

def test_a_train_without_ground_is_an_error() -> None:
    compilation = compile_text("train t {\n    shaft s\n}\n")
    missing = [d for d in compilation.diagnostics if d.code == "missing-ground"]
    assert missing and missing[0].severity.value == "error"
    assert (missing[0].span.line, missing[0].span.text) == (1, "t")
    assert "`ground frame`" in (missing[0].help or "")


@pytest.mark.parametrize("meshes", ["mesh sun -- planet\n    mesh planet -- annulus",
                                    "mesh planet -- annulus\n    mesh sun -- planet"])
def test_an_internal_gear_declared_gear_is_told_to_be_a_ring(meshes: str) -> None:
    # 72 = 30 + 2*21 closes the coaxial condition only for internal teeth (Eq. 1.27): an
    # external gear meshing the planet from outside sits at (72 + 21)/2 = 46.5 modules,
    # the sun mesh at (30 + 21)/2 = 25.5. Whichever mesh comes first, blame the annulus.
    text = planetary(annulus="gear annulus (teeth = 72)", meshes=meshes,
                     extra="revolute annulus -> frame")
    diagnostics = analyze(text).diagnostics
    coaxial = [d for d in diagnostics if d.code == "coaxial"]
    assert len(coaxial) == 1 and coaxial[0].severity.value == "error"
    assert coaxial[0].span.text == "annulus"
    assert "`ring annulus (teeth = 72)`" in (coaxial[0].help or "")
    assert "Fergusson" not in coaxial[0].help and "Fergusson" not in " ".join(coaxial[0].notes)


def test_a_planet_jointed_to_the_frame_is_pointed_at() -> None:
    text = planetary(planet_base="frame", extra="revolute annulus -> frame")
    found = [d for d in analyze(text).diagnostics if d.code == "unconnected-body"]
    assert len(found) == 1
    assert line_of(found[0].span) == "revolute planet -> frame"
    assert "`revolute planet -> arm`" in (found[0].help or "")
    assert any(line_of(label.span) == "carrier arm" for label in found[0].labels)


def test_a_jointed_gear_never_meshed_warns() -> None:
    text = """train t {
    module 2mm
    ground frame
    gear a (teeth = 20); gear b (teeth = 40); gear c (teeth = 30)
    revolute a, b, c -> frame
    mesh a -- b
    analyze { input a  output b }
}
"""
    found = [d for d in compile_text(text).diagnostics if d.code == "unconnected-body"]
    assert len(found) == 1 and found[0].severity.value == "warning"
    assert found[0].span.text == "c"


def test_joined_shafts_and_carriers_with_planets_are_connected() -> None:
    text = planetary(extra="revolute annulus -> frame\n    shaft input\n    revolute input -> frame\n"
                           "    join input, sun")
    assert "unconnected-body" not in codes(compile_text(text).diagnostics)


# ---------------------------------------------------------------- 16: did you mean

def test_a_misspelt_keyword_gets_the_keyword() -> None:
    diagnostics = compile_text("train t {\n    ground frame\n    gaer sun (teeth = 20)\n}\n").diagnostics
    assert codes(diagnostics) == ["unknown-keyword"]
    assert diagnostics.items[0].help == "did you mean `gear`?"
    top = compile_text("improt std.planetary.simpson\ntrain t { ground frame }\n").diagnostics
    assert top.items[0].help == "did you mean `import`?"



# another tool's word at a statement's start -> the keyword the language uses there
SYNONYM_STATEMENTS = {
    "fixed a -> frame": "join", "fixed a, frame": "join", "rigid a, frame": "join",
    "weld a, frame": "join", "pinion p (teeth = 20)": "gear", "wheel w (teeth = 40)": "gear",
    "annulus r (teeth = 72)": "ring", "internal r (teeth = 72)": "ring", "arm c": "carrier",
    "hinge a -> frame": "revolute", "pivot a -> frame": "revolute", "slider r -> frame": "prismatic",
}


@pytest.mark.parametrize("statement", sorted(SYNONYM_STATEMENTS))
def test_another_tools_word_for_a_keyword_names_the_keyword(statement: str) -> None:
    keyword = SYNONYM_STATEMENTS[statement]
    text = f"train t {{\n    ground frame\n    gear a (teeth = 20)\n    {statement}\n}}\n"
    diagnostics = compile_text(text).diagnostics
    assert codes(diagnostics) == ["unknown-keyword"]
    d = diagnostics.items[0]
    word = statement.split()[0]
    assert d.message == f"`{word}` is not a keyword; here the language says `{keyword}`"
    assert (d.span.line, d.span.column, d.span.text) == (4, 5, word)
    suggested = d.help.split("write `", 1)[1].split("`", 1)[0]
    assert suggested.split()[0] == keyword
    # the suggestion, in the statement's place, compiles past the parser
    fixed = text.replace(statement, suggested.replace("pinion", "p").replace("annulus", "r"))
    assert not [c for c in codes(compile_text(fixed).diagnostics) if c in ("syntax-error", "unknown-keyword")]


def test_the_same_words_stay_names_where_a_name_goes() -> None:
    # `pinion`, `annulus`, `arm` and `slide` are ordinary gear names: nothing changes there
    text = ("train t {\n    module 2mm\n    ground frame\n    gear pinion (teeth = 20)\n"
            "    gear wheel (teeth = 40)\n    carrier arm\n    revolute pinion, wheel, arm -> frame\n"
            "    mesh pinion -- wheel\n}\n")
    assert "unknown-keyword" not in codes(compile_text(text).diagnostics)
    # a word that is no keyword's synonym keeps the plain syntax error
    other = compile_text("train t {\n    ground frame\n    zorble a -> frame\n}\n").diagnostics
    assert codes(other) == ["syntax-error"]

def test_a_misspelt_import_gets_the_nearest_path() -> None:
    diagnostics = compile_text("import std.planetary.simple_planetry\ntrain t { ground frame }\n"
                               ).diagnostics
    assert codes(diagnostics) == ["import-not-found"]
    assert diagnostics.items[0].help == "did you mean `import std.planetary.simple_planetary`?"
    folder = compile_text("import std.planetery.simpson\ntrain t { ground frame }\n").diagnostics
    assert folder.items[0].help == "did you mean `import std.planetary.simpson`?"


# ---------------------------------------------------------------- 18, 20: states

TWO_SPEED = """import std.planetary.simple_planetary
train t {
    module 2mm
    ground case
    shaft input, output
    set ps = simple_planetary(sun = 30, ring = 72)
    revolute input, output -> case
    join input, ps.sun
    join output, ps.carrier
    brake  B : ps.ring
    clutch L : ps.ring -- ps.sun
    states {
        neutral :
        1 : B
        2 : L; R : B
    }
    analyze { input input  output output  states 1, 2 }
    require ratio(input -> output, state = 1) == 5/17
}
"""


def test_states_may_be_numbered_and_may_engage_nothing() -> None:
    # Ring held (state 1): Willis N_s (w_s - w_c) = -N_r (0 - w_c) gives w_c/w_s =
    # N_s/(N_s + N_r) = 30/102 = 5/17. Ring locked to the sun (state 2): everything turns
    # together, g = 1.
    result = analyze(TWO_SPEED)
    assert not [d for d in result.diagnostics if d.severity.value in ("error", "warning")
                and d.code != "tip-interference"], result.diagnostics
    train = result.trains[0]
    states = {s.name: s for s in train.train.states}
    assert list(states) == ["neutral", "1", "2", "R"]
    assert states["neutral"].engaged == () and states["R"].engaged == ("B",)
    ratios = {r.state: r.g for r in train.ratios}
    assert ratios == {"1": sympy.Rational(30, 102), "2": 1}
    assert Fraction(30, 30 + 72) == Fraction(5, 17)
    assert {r.text: r.satisfied for r in train.requirements} == {
        "planets_evenly_spaced": True, "ratio(input -> output, state = 1) == 5/17": True}


def test_a_state_named_like_its_element_works() -> None:
    text = """train t {
    ground frame
    shaft a, b
    revolute a, b -> frame
    clutch CS_fixed : a -- b
    states { CS_fixed : CS_fixed }
    analyze { input a  output b  state CS_fixed }
    require ratio(a -> b, state = CS_fixed) == 1
}
"""
    result = analyze(text)
    assert [d for d in result.diagnostics if d.severity.value == "error"] == []
    assert [r.g for r in result.trains[0].ratios] == [1]     # the clutch locks b to a
    assert [r.satisfied for r in result.trains[0].requirements] == [True]


def test_a_shift_element_where_a_state_is_needed_is_still_the_wrong_kind() -> None:
    text = """train t {
    ground frame
    shaft a, b
    revolute a, b -> frame
    clutch C1 : a -- b
    states { first : C1 }
    analyze { input a  output b  state C1 }
}
"""
    assert codes(compile_text(text).diagnostics) == ["wrong-kind"]


def test_a_state_list_without_its_colon_is_still_caught() -> None:
    diagnostics = compile_text("train t {\n    ground frame\n    states {\n        first C1\n    }\n}\n"
                               ).diagnostics
    assert codes(diagnostics) == ["state-needs-colon"]
    assert diagnostics.items[0].span.text == "C1"


# ---------------------------------------------------------------- 22: what a train may say

def test_a_ring_joined_to_the_frame_needs_no_revolute() -> None:
    # The ring is part of the housing: w_r = 0, so w_arm / w_sun = 30/102 = 5/17 as with
    # `held annulus` (Eq. 1.23c); the planets still must space: (30 + 72)/3 = 34.
    text = planetary(extra="join annulus, frame").replace("held annulus", "")
    result = analyze(text)
    assert "mesh-without-carrier" not in codes(result.diagnostics)
    assert [r.g for r in result.trains[0].ratios] == [sympy.Rational(5, 17)]
    spacing = [c for c in result.trains[0].constraints if c.code == "planet-spacing"]
    assert [c.satisfied for c in spacing] == [True]
    four = analyze(text.replace("x 3", "x 4"))          # 102/4 is not whole
    assert "planet-spacing" in codes(four.diagnostics)


def test_a_carrier_may_be_the_body_of_a_ring() -> None:
    # C1 = R2: the second set's ring is the first set's carrier. Second set with its
    # carrier held: w_r2 / w_s2 = -N_s2/N_r2 = -30/72 = -5/12 (Eq. 1.23c).
    text = """train t {
    module 2mm
    ground case
    gear s1 (teeth = 30); gear p1 (teeth = 21) x 3; ring r1 (teeth = 72)
    body c1r2 { ring r2 (teeth = 72) }
    gear s2 (teeth = 30); gear p2 (teeth = 21) x 3; carrier c2
    revolute s1, c1r2, r1, s2, c2 -> case
    revolute p1 -> c1r2
    revolute p2 -> c2
    mesh s1 -- p1; mesh p1 -- r1
    mesh s2 -- p2; mesh p2 -- r2
    analyze { input s1  output c1r2  held r1 }
    analyze { input s2  output c1r2  held c2 }
}
"""
    result = analyze(text)
    assert [d for d in result.diagnostics if d.severity.value == "error"] == []
    assert [r.g for r in result.trains[0].ratios] == [sympy.Rational(5, 17), sympy.Rational(-5, 12)]


def test_the_stdlib_planetary_ports_its_planet() -> None:
    # The planet's speed with the ring held: relative to the carrier it turns at
    # -N_s/N_p (w_s - w_c); with w_c = 5/17 w_s that is w_p = 5/17 - (30/21)(12/17) = -5/7.
    text = """import std.planetary.simple_planetary
train t {
    module 2mm
    ground frame
    set front = simple_planetary(sun = 30, ring = 72)
    analyze { input front.sun  output front.planet  held front.ring }
    require contact_ratio(front.sun -- front.planet) > 1
}
"""
    result = analyze(text)
    assert [d for d in result.diagnostics if d.severity.value == "error"] == []
    wc = Fraction(5, 17)
    assert [r.g for r in result.trains[0].ratios] == [sympy.Rational(wc - Fraction(30, 21) * (1 - wc))]
    assert {r.text: r.satisfied for r in result.trains[0].requirements} == {
        "planets_evenly_spaced": True, "contact_ratio(front.sun -- front.planet) > 1": True}


JOINED = """train t {{
    module 2mm
    ground frame
    gear a (teeth = 20)
    gear b (teeth = 40)
    shaft out
    revolute a, b -> frame
    join out, b
    mesh a -- b
    analyze {{ {block} }}
}}
"""


@pytest.mark.parametrize("block, code, message", [
    ("input b  output out", "same-input-output",
     "`b` and `out` are joined (one body): it is both an input and an output"),
    ("input a  output out  held b", "held-and-driven",
     "`b` is held, but it is joined to `out`, an input or output"),
    ("input a  output b  held b", "held-and-driven", "`b` is held and also an input or output"),
])
def test_joined_bodies_are_one_member_for_inputs_outputs_and_held(block: str, code: str, message: str) -> None:
    # `join out, b` makes one rigid body: out's ratio to b is 1 and holding b holds out (was g = 0)
    diagnostics = compile_text(JOINED.format(block=block)).diagnostics
    assert [(d.code, d.message) for d in diagnostics if d.code == code] == [(code, message)]
    # two joined names as input and output may be meant (g = 1, exactly): a warning only
    severity = "warning" if code == "same-input-output" else "error"
    assert [d.severity.value for d in diagnostics if d.code == code] == [severity]
    # the shaft itself as the output is fine: g = -20/40 (Eq. 1.1)
    fine = analyze(JOINED.format(block="input a  output out"))
    assert not fine.has_errors and fine.trains[0].ratios[0].g == sympy.Rational(-1, 2)


def test_a_brake_on_a_planet_is_an_error_and_its_help_fixes_it() -> None:
    # the planet's axis orbits with the arm: braking it to the frame set its spin to 0 and
    # gave g = 10/17 for a state no gearbox has. Braking the annulus instead: Willis with
    # the annulus held, g = N_s/(N_s + N_r) = 30/102 = 5/17.
    text = (ROOT / "tests" / "ui" / "brake_on_orbiting_member.gear").read_text(encoding="utf-8")
    diagnostics = compile_text(text).diagnostics
    (d,) = [d for d in diagnostics if d.code == "brake-on-orbiting-member"]
    assert d.help.endswith("e.g. `brake B : sun`")
    fixed = analyze(text.replace("brake B : planet", "brake B : annulus"))
    assert not fixed.has_errors
    assert [r.g for r in fixed.trains[0].ratios if r.state == "stop"] == [sympy.Rational(5, 17)]
    # a gear on a bracket joined to the frame turns about a fixed axis: it may be braked
    bracket = text.replace("    brake B : planet\n", "    body bracket {}\n    gear idler (teeth = 20)\n"
                           "    join bracket, frame\n    revolute idler -> bracket\n    mesh idler -- sun\n"
                           "    brake B : idler\n")
    assert "brake-on-orbiting-member" not in [d.code for d in compile_text(bracket).diagnostics]


def test_a_name_imported_under_an_alias_is_suggested_with_it(tmp_path: Path) -> None:
    from gearlang.frontend import compile_file

    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "stage.gear").write_text(
        'component spur_stage(pinion "pinion teeth", wheel "wheel teeth") {\n    port input, output\n'
        "    ground frame\n    gear input (teeth = pinion)\n    gear output (teeth = wheel)\n"
        "    revolute input, output -> frame\n    mesh input -- output\n}\n", encoding="utf-8")
    spec = tmp_path / "t.gear"
    spec.write_text("import parts.stage as st\nimport std.tooth_systems.iso53 as iso\ntrain t {\n"
                    "    tooth_system iso53\n    module 1mm\n    ground frame\n"
                    "    set s1 = spur_stage(16, 48)\n}\n", encoding="utf-8")
    found = {d.code: d.help for d in compile_file(spec).diagnostics}
    assert found["unknown-component"] == "it is imported as `st.spur_stage`: write `set s1 = st.spur_stage(16, 48)`"
    spec.write_text(spec.read_text().replace("spur_stage(", "st.spur_stage("))
    found = {d.code: d.help for d in compile_file(spec).diagnostics}   # the gears now use the system
    assert found == {"unknown-tooth-system": "it is imported as `iso.iso53`: name it so"}
    spec.write_text(spec.read_text().replace("system iso53", "system iso.iso53"))
    assert not compile_file(spec).diagnostics.has_errors


def test_an_unknown_member_of_an_instance_lists_its_ports() -> None:
    text = ("import std.differential.bevel_differential\ntrain t {\n    module 2mm\n    ground frame\n"
            "    set d = bevel_differential(side = 16, pinion = 10)\n"
            "    analyze { inputs d.case  output d.left  held d.right }\n}\n")
    (d,) = [d for d in compile_text(text).diagnostics if d.code == "unknown-name"]
    assert d.message == "no body or gear named `case` in `d`"
    assert d.help == "`d` has the ports `d.carrier`, `d.left`, `d.right`, `d.pinion`"
    fixed = compile_text(text.replace("d.case", "d.carrier"))
    assert "unknown-name" not in [x.code for x in fixed.diagnostics]


@pytest.mark.parametrize("where, fraction", [("mesh a -- b (efficiency = 98%)", "0.98"),
                                             ("mesh a -- b (friction = 5%)", "0.05")])
def test_a_percentage_outside_a_tolerance_gets_the_fraction(where: str, fraction: str) -> None:
    text = f"train t {{\n    module 2mm\n    ground frame\n    gear a (teeth = 20)\n    gear b (teeth = 40)\n" \
           f"    revolute a, b -> frame\n    {where}\n}}\n"
    (d,) = compile_text(text).diagnostics
    assert (d.code, d.span.text) == ("percent-outside-tolerance", "%")
    assert d.help == f"write the fraction: `{fraction}` (an efficiency, a ratio)"
    number = where.split("= ")[1].split("%")[0]
    assert not compile_text(text.replace(f"{number}%", fraction)).diagnostics.has_errors
    # in a tolerance a percentage is what it is
    assert not compile_text(text.replace(where, "mesh a -- b\n    require ratio(a -> b) == -1/2 +- 1%")
                            ).diagnostics.has_errors


@pytest.mark.parametrize("setting, size", [("face_width 1e-30mm", "small"), ("face_width exp(1000)*1mm", "large")])
def test_numbers_out_of_reach_say_which_way(setting: str, size: str) -> None:
    # 1e-30 mm is 1e-33 m: 34 digits of denominator, too small (it was called too large);
    # exp(1000) mm is a closed form of 435 digits, which reached the report as inf
    text = f"train t {{\n    module 2mm\n    {setting}\n    ground frame\n    gear a (teeth = 20)\n}}\n"
    (d,) = [d for d in compile_text(text).diagnostics if d.code == "number-too-large"]
    assert d.message == f"this number is too {size} to work with"
    assert not compile_text(text.replace(setting, "face_width exp(2)*1mm")).diagnostics.has_errors


def test_a_gear_that_slides_or_a_rack_that_turns_is_an_error() -> None:
    # the sliding round gear was solved as if it turned: g = -20/100 = -1/5 for a body that
    # cannot turn. As a rack it is the pinion's pitch line: v = w r = 20 m/2 per radian.
    text = (ROOT / "tests" / "ui" / "joint_kind_mismatch.gear").read_text(encoding="utf-8")
    (d,) = [d for d in compile_text(text).diagnostics if d.code == "joint-kind-mismatch"]
    assert d.help == "declare it `rack bar (teeth = 100)`, or joint it with `revolute bar -> bed`"
    assert not compile_text(text.replace("gear bar", "rack bar")).diagnostics.has_errors
    turning = text.replace("gear bar", "rack bar").replace("prismatic bar -> bed", "revolute bar -> bed")
    (r,) = [d for d in compile_text(turning).diagnostics if d.code == "joint-kind-mismatch"]
    assert r.help == "joint it with `prismatic bar -> bed`"


def test_a_module_mismatch_with_a_component_gear_suggests_its_module() -> None:
    # the component sets its own module 3mm: "set it once on the train" could not fix it
    text = ("component stage(p, w) {\n    port input, output\n    ground frame\n    module 3mm\n"
            "    gear input (teeth = p)\n    gear output (teeth = w)\n    revolute input, output -> frame\n"
            "    mesh input -- output\n}\ntrain t {\n    module 2mm\n    ground frame\n"
            "    set s = stage(20, 40)\n    gear x (teeth = 20)\n    revolute x -> frame\n    mesh x -- s.input\n}\n")
    (d,) = [d for d in compile_text(text).diagnostics if d.code == "mesh-module-mismatch"]
    assert d.help == "give `x` the module of `s.input` with the attribute `module = 3mm`, or give both the same one"
    fixed = text.replace("gear x (teeth = 20)", "gear x (teeth = 20, module = 3mm)")
    assert "mesh-module-mismatch" not in [x.code for x in compile_text(fixed).diagnostics]
