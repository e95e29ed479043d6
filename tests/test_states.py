"""Named states of a transmission: the Simpson three-speed (modelkit) and its diagnostics."""

from __future__ import annotations

import pytest
import sympy

import modelkit
import numeric
from gearlang.analysis.api import analyze_train
from gearlang.model import Analysis, State
from gearlang.source import builtin_span

R = sympy.Rational

# By hand, each set obeys N_s w_s + N_r w_r = (N_s + N_r) w_c, i.e. 30 s + 72 r = 102 c,
# with the output o = front carrier = rear ring:
#   first  (C1: front ring = in, B2: rear carrier = 0): rear 30 s + 72 o = 0 -> s = -12/5 o;
#          front 30 s + 72 in = 102 o -> 72 in = 174 o -> o/in = 12/29
#   second (C1, B1: s = 0): 72 in = 102 o -> 12/17
#   third  (C1, C2: s = front ring = in): the front set turns as one -> 1
#   reverse (C2: s = in, B2): 30 in + 72 o = 0 -> -5/12
SIMPSON = {"first": R(12, 29), "second": R(12, 17), "third": R(1), "reverse": R(-5, 12)}


@pytest.fixture(scope="module")
def simpson():
    kit = modelkit.simpson()
    return kit.build(), analyze_train(kit.build())


def test_simpson_states(simpson):
    train, ta = simpson
    results = {s.name: s for s in ta.states}
    assert set(results) == set(SIMPSON)
    for name, g in SIMPSON.items():
        state = results[name]
        assert state.mobility == 1
        assert state.ratio.g == g and state.ratio.i == 1 / g
        engaged = next(s.engaged for s in train.states if s.name == name)
        assert float(g) == pytest.approx(numeric.ratio(train, "input", "output", engaged=engaged))
    assert not [d for d in ta.diagnostics if d.code.startswith("state-")]


def test_ratio_api_with_state(simpson):
    _, ta = simpson
    assert ta.ratio("input", "output", state="second").g == R(12, 17)


def test_state_that_locks_and_state_that_leaves_freedom():
    kit = modelkit.simpson()
    kit.states.append(State("locked", ("C1", "C2", "B1"), builtin_span()))
    kit.states.append(State("neutral", ("C1",), builtin_span()))
    ta = analyze_train(kit.build())
    codes = {d.code for d in ta.diagnostics}
    assert {"state-locks-train", "state-leaves-freedom"} <= codes
    by_name = {s.name: s for s in ta.states}
    assert by_name["locked"].mobility == 0 and by_name["locked"].ratio is None
    assert by_name["neutral"].mobility == 2 and by_name["neutral"].ratio is None


def test_state_torques_follow_the_ratio(simpson):
    """Per state: T_out = -T_in / g (power balance) and the brake takes -(T_in + T_out)."""
    _, ta = simpson
    t_in = sympy.Symbol("T_input")
    by_state = {tr.state: tr for tr in ta.torque_relations}
    assert set(by_state) == set(SIMPSON)
    for name, g in SIMPSON.items():
        torques = by_state[name].torques
        assert torques["output"] == -t_in / g
        assert sympy.simplify(sum(torques.values())) == 0 and by_state[name].sum_zero


def test_solve_with_engaged_elements(simpson):
    """First gear by hand: the sun turns at -12/5 of the output (rear set, carrier braked)."""
    _, ta = simpson
    w = ta.solve(engaged=("C1", "B2"), inputs=("input",))
    w_in = sympy.Symbol("w_input")
    assert w["output"] == R(12, 29) * w_in
    assert w["sun"] == R(-12, 5) * R(12, 29) * w_in
    assert w["rear_carrier"] == 0 and w["front_ring"] == w_in


# ---------------------------------------------------------------- issue 11: each block its own question

from gearlang.analysis.api import analyze  # noqa: E402

SINGLE = """
train t {{ ground case; shaft input
  gear sun (teeth = 30); carrier arm; gear planet (teeth = 21); ring annulus (teeth = 72)
  revolute input, sun, arm, annulus -> case; revolute planet -> arm
  mesh sun -- planet; mesh planet -- annulus
  clutch C1 : input -- sun; brake B2 : arm
  states {{ reverse : C1, B2 }}
  {blocks} }}
"""


def _states(result):
    return [(s.name, s.block, s.input, s.output, s.ratio.g if s.ratio else None)
            for s in result.train().states]


def test_the_first_blocks_held_members_stay_in_their_block():
    """Issue 11 (2): block 1 holds the annulus, block 2 asks about `reverse`. By Willis
    relative to the arm (30 (w_s - w_a) = -72 (w_r - w_a)): in `reverse` C1 makes the sun
    the input and B2 holds the arm, so w_r = -30/72 w_in = -5/12 w_in. With the annulus
    also held (the old leak) nothing could turn."""
    result = analyze(SINGLE.format(blocks="analyze { input sun  output arm  held annulus }\n"
                                          "  analyze { input input  output annulus  state reverse }"))
    assert not result.has_errors, [d.message for d in result.diagnostics]
    assert _states(result) == [("reverse", 2, "input", "annulus", R(-5, 12))]
    assert {(r.block, r.state, r.g) for r in result.train().ratios} == {
        (1, None, R(5, 17)), (2, "reverse", R(-5, 12))}
    (state,) = result.train().states
    assert state.mobility == 1 and state.held == ()
    engaged = next(s.engaged for s in result.model.trains[0].states if s.name == "reverse")
    assert float(R(-5, 12)) == pytest.approx(
        numeric.ratio(result.model.trains[0], "input", "annulus", engaged=engaged))


def test_a_state_locking_the_blocks_input_is_an_error_of_that_block_only():
    """The same state asked with the arm held by the block: B2 brakes the arm already and
    holding the annulus too leaves the sun (the input through C1) nothing to turn."""
    result = analyze(SINGLE.format(blocks="analyze { input input  output annulus  state reverse }\n"
                                          "  analyze { input input  output arm  held annulus  "
                                          "state reverse }"))
    locks = [d for d in result.diagnostics if d.code == "state-locks-train"]
    assert len(locks) == 1 and locks[0].severity.value == "error"
    assert [(s.block, s.ratio is None, s.verdict) for s in result.train().states] == \
        [(1, False, "ratio"), (2, True, "locks")]
    from gearlang.report.sections.tables import states_section
    from gearlang.report.derivation import Derivation
    from gearlang.report.render.text import render_text

    document = Derivation("t")
    document.add(states_section(result.train()))
    text = " ".join(render_text(document).split())
    assert "State `reverse` (block 2) locks the train (mobility 0): no ratio." in text
    assert "`input` -> `annulus` (block 1)" in text and "`annulus` held (block 2)" in text


BYPASS = """
train t {
    ground case
    shaft input, output
    gear sun (teeth = 30); carrier arm; gear planet (teeth = 21); ring annulus (teeth = 72)
    revolute input, output, sun, arm, annulus -> case
    revolute planet -> arm
    join input, arm
    mesh sun -- planet
    mesh planet -- annulus
    clutch bypass : arm -- output
    states { direct : bypass }
    analyze { input input  output output  state direct }
}
"""


def test_a_state_with_a_determined_output_has_its_ratio():
    """Issue 11 (3): `bypass` couples the arm (joined to the input) to the output, so
    w_out = w_in (g = 1) although the sun and annulus are still free together (the state
    leaves 2 freedoms). The verdict follows the output, not the train's mobility."""
    result = analyze(BYPASS)
    assert "state-leaves-freedom" not in [d.code for d in result.diagnostics]
    (state,) = result.train().states
    assert state.mobility == 2 == numeric.mobility(result.model.trains[0], engaged=("bypass",))
    assert state.ratio is not None and state.ratio.g == 1 and state.ratio.i == 1


def test_a_state_that_leaves_the_output_free_warns_and_has_no_ratio():
    """Without the join the arm turns apart from the input: the output (coupled to the arm)
    does not follow the input alone."""
    result = analyze(BYPASS.replace("join input, arm", ""))
    (warning,) = [d for d in result.diagnostics if d.code == "state-leaves-freedom"]
    assert warning.severity.value == "warning" and "`output`" in warning.message
    assert result.train().states[0].ratio is None and not result.train().ratios
    assert result.train().states[0].verdict == "free"


TWO_SPEED = """
import std.planetary.simple_planetary
train two_speed {{
    module 2mm
    ground case
    shaft  input, output
    set ps = simple_planetary(sun = 30, ring = 72, planets = 3)
    revolute input -> case
    join input, ps.sun
    join output, ps.carrier
    brake  low_brake : ps.ring
    clutch lock_up   : ps.ring -- ps.sun
    states {{ low : low_brake   high : lock_up }}
    analyze {{ input input  output output {line} }}
}}
"""


@pytest.mark.parametrize("line", ["", "states all"])
def test_a_block_without_states_or_with_states_all_asks_every_state(line):
    """Issue 11 (19): ring held, g = 30/(30 + 72) = 5/17; ring locked to the sun, g = 1."""
    result = analyze(TWO_SPEED.format(line=line))
    assert not result.has_errors
    assert result.model.trains[0].analyses[0].states == ("low", "high")
    assert {r.state: r.g for r in result.train().ratios} == {"low": R(5, 17), "high": 1}
    assert [(s.name, s.block) for s in result.train().states] == [("low", 1), ("high", 1)]


def test_states_all_and_a_named_state_together_is_flagged():
    result = analyze(TWO_SPEED.format(line="states all  state low"))
    assert "duplicate-member" in [d.code for d in result.diagnostics]


def test_a_state_named_all_is_still_a_name_elsewhere():
    """`all` is a keyword only right after `states` in an analyze block: a state may be
    called `all`, and `state all` names it."""
    text = TWO_SPEED.format(line="state all").replace("low : low_brake", "all : low_brake")
    result = analyze(text)
    assert result.model.trains[0].analyses[0].states == ("all",)
    assert [r.g for r in result.train().ratios] == [R(5, 17)]


def test_a_state_that_fixes_the_input_while_the_train_still_turns_locks_it():
    """`hold` engages C1 only (input = sun) and the block holds the sun: the input cannot
    turn although the arm and annulus still can together (1 freedom: 30 w_s + 72 w_r =
    102 w_a with w_s = 0)."""
    result = analyze(SINGLE.format(blocks="analyze { input input  output annulus  held sun  "
                                          "state hold }").replace(
        "reverse : C1, B2", "reverse : C1, B2   hold : C1"))
    (lock,) = [d for d in result.diagnostics if d.code == "state-locks-train"]
    assert "`input`" in lock.message
    (state,) = result.train().states[:1]
    assert (state.name, state.mobility, state.verdict, state.ratio) == ("hold", 1, "locks", None)


NEUTRAL_DRIVEN = """import std.planetary.simple_planetary
train two_speed {{
    module 2mm
    ground case
    shaft  input, output
    set ps = simple_planetary(sun = 30, ring = 72, planets = 3)
    revolute input -> case
    join input, ps.sun
    join output, ps.carrier
    brake  low_brake : ps.ring
    clutch lock_up   : ps.ring -- ps.sun
    states {{ {states} }}
    analyze {{ input input  output output  states all  drive input = 1500rpm, 10N*m }}
}}
"""


def test_a_driven_block_skips_the_neutral_and_names_a_failing_state() -> None:
    """`states all` with a drive: the neutral leaves the output free by design, so it gets no
    drive and no error (it was drive-mismatch naming no state). By hand (Willis, ring held):
    low g = 30/102 = 5/17, 1500 rpm in -> 441.18 rpm out, torque -10 * 17/5 = -34 N*m; high
    (locked up) g = 1."""
    from gearlang.analysis.api import analyze

    result = analyze(NEUTRAL_DRIVEN.format(states="neutral :   low : low_brake   high : lock_up"))
    assert not result.has_errors, [d.message for d in result.diagnostics if d.severity.value == "error"]
    out = {m.state: m for m in result.trains[0].motions if m.body == "output"}
    assert set(out) == {"low", "high"}
    assert out["low"].speed == 1500 * sympy.pi / 30 * sympy.Rational(5, 17) and out["low"].torque == -34
    assert out["high"].speed == 1500 * sympy.pi / 30
    # a state that locks the train: its drive error says which state
    locked = analyze(NEUTRAL_DRIVEN.format(states="low : low_brake   both : low_brake, lock_up"))
    (d,) = [d for d in locked.diagnostics if d.code == "drive-mismatch"]
    assert d.message.startswith("in state `both`, the drive speeds do not fit the train")


BOXES = """import std.planetary.simple_planetary

component box(s = 30, r = 72) {{
    port input, output, low, high, B
    ground case
    shaft input, output
    set ps = simple_planetary(sun = s, ring = r)
    revolute input, output -> case
    join input, ps.sun
    join output, ps.carrier
    brake  B : ps.ring
    clutch C : ps.ring -- ps.sun
    states {{ low : B  high : C }}
}}

train t {{
    module 2mm
    ground frame
    set g1 = box()
    set g2 = box(24, 72)
    join g1.output, g2.input
    clutch X : g1.input -- g2.output
    states {{ both_low : g1.B, g2.B }}
    analyze {{ input g1.input  output g2.output  states both_low }}
    require ratio(g1.input -> g2.output, state = both_low) == 5/68
}}
"""


def test_a_trains_states_engage_an_instances_shift_elements():
    """`states {{ both_low : g1.B, g2.B }}` (it was state-needs-colon at the `.`). By hand
    (Willis, ring held): g1 low 30/102 = 5/17, g2 low 24/96 = 1/4, in series 5/68."""
    result = analyze(BOXES.format())
    assert not result.has_errors, [d.message for d in result.diagnostics if d.severity.value == "error"]
    (state,) = [s for s in result.train().states if s.name == "both_low"]
    assert state.engaged == ("g1.B", "g2.B") and state.ratio.g == sympy.Rational(5, 68)
    assert [r.satisfied for r in result.train().requirements][-1] is True


def test_a_locking_state_seen_by_two_blocks_is_one_error() -> None:
    # the brake B holds c, which meshes a, clutched to the input by K: with K, L and B
    # engaged nothing can turn; both blocks ask in that state (the first lists no states and
    # holds nothing: every state), and it is one finding
    spec = """
train t {
    ground frame
    shaft  input, output
    gear a (teeth = 20)
    gear b (teeth = 40)
    gear c (teeth = 30)
    revolute a, b, c, input, output -> frame
    mesh a -- b
    mesh a -- c
    clutch K : input -- a
    clutch L : output -- b
    brake  B : c
    states { drive : K, L   locked : K, L, B }
    analyze { input a  outputs b, c }
    analyze { input input  output output  states drive, locked }
}
"""
    locks = [d for d in analyze(spec).diagnostics if d.code == "state-locks-train"]
    assert len(locks) == 1 and "`locked`" in locks[0].message


SIMPSON_BY_BODIES = """
train simpson_own {
    module 1mm
    face_width 10mm
    ground case
    shaft input, output
    gear    sun (teeth = 30)
    carrier fc
    gear    fp  (teeth = 24) x 3
    ring    fr  (teeth = 78)
    carrier rc
    gear    rp  (teeth = 18) x 3
    ring    rr  (teeth = 66)
    revolute input, sun, fc, fr, rc, rr -> case
    revolute fp -> fc
    revolute rp -> rc
    mesh sun -- fp
    mesh fp -- fr
    mesh sun -- rp
    mesh rp -- rr
    join fc, rr, output
    clutch C1 : input -- fr
    clutch C2 : input -- sun
    brake  B1 : sun
    brake  B2 : rc
    brake  B3 : fr
    analyze { input input  output output }
}
"""


def test_states_lists_a_combination_whose_one_freedom_holds_the_input() -> None:
    """By hand, speeds (input, sun, out, fr, rc), out = fc = rr: Willis for each set
    30 (sun - out) + 78 (fr - out) = 0 and 30 (sun - rc) + 66 (out - rc) = 0, one row per
    element engaged (C1 input = fr, C2 input = sun, B1 sun = 0, B2 rc = 0, B3 fr = 0); the
    combinations whose rows leave a one-dimensional solution are those listed, and where the
    solution holds the input (C1 + B3, C2 + B1) there is no ratio: they were left out."""
    from itertools import combinations
    from gearlang.frontend import compile_text
    from gearlang.search.shift import shift_combinations
    rows = {"C1": [1, 0, 0, -1, 0], "C2": [1, -1, 0, 0, 0], "B1": [0, 1, 0, 0, 0],
            "B2": [0, 0, 0, 0, 1], "B3": [0, 0, 0, 1, 0]}
    willis = [[0, 30, -108, 78, 0], [0, 30, 66, 0, -96]]
    expected = {}
    for size in range(6):
        for engaged in combinations(rows, size):
            matrix = sympy.Matrix(willis + [rows[e] for e in engaged])
            space = matrix.nullspace()
            if len(space) == 1:
                expected[frozenset(engaged)] = space[0][0] == 0   # the input held
    found = shift_combinations(compile_text(SIMPSON_BY_BODIES).model.trains[0])
    assert {frozenset(c.engaged): c.note == "the input is held" for c in found.rows} == expected
    assert sum(expected.values()) == 2 and len(expected) == 11


HELD_LOCKS = """
train box {
    module 2mm
    ground case
    shaft input
    gear sun (teeth = 30)
    carrier arm
    gear planet (teeth = 21) x 3
    ring annulus (teeth = 72)
    revolute input, sun, arm, annulus -> case
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    clutch C1 : input -- sun
    brake B1 : annulus
    states { low : C1, B1 }
    analyze { input input  output arm  states low }
    analyze { input input  output sun  held arm  states low }
}
"""


def test_a_state_locked_by_the_blocks_held_member_says_so() -> None:
    """By hand: with C1 (input = sun) and B1 (annulus still) one freedom is left, the
    sun driving the arm at 30/102; holding the arm as well leaves none. The first block
    gets its ratio; the second's lock is blamed on its `held arm`, not on the state, and
    its help asks for what the first block does."""
    result = analyze(HELD_LOCKS)
    (lock,) = [d for d in result.diagnostics if d.code == "state-locks-train"]
    assert "with `arm` held" in lock.message
    assert any("leaves 1 freedom" in note for note in lock.notes)
    assert "held arm" in (lock.help or "") and "holds nothing" in (lock.help or "")
    (ratio,) = [r for r in result.trains[0].ratios if r.output == "arm"]
    assert ratio.g == sympy.Rational(30, 102)


SPLIT = """
train box {
    module 2mm
    ground case
    gear sun (teeth = 30)
    carrier arm
    gear planet (teeth = 21) x 3
    ring annulus (teeth = 72)
    revolute sun, arm, annulus -> case
    revolute planet -> arm
    mesh sun -- planet
    mesh planet -- annulus
    clutch C1 : sun -- arm
    brake B1 : annulus
    states { split :   locked : C1   braked : B1 }
    analyze { inputs sun, annulus  output arm  states STATES  drive sun = 100rpm  drive annulus = 10rpm }
}
"""


def test_a_block_of_two_inputs_is_judged_in_each_of_its_states() -> None:
    """Two inputs need two freedoms: `split` (nothing engaged) leaves them, and the arm
    turns at (N_s w_s + N_r w_r)/(N_s + N_r) = (30*100 + 72*10)/102 = 620/17 rpm (Eq. 1.23c
    by hand); `locked` and `braked` leave one, so they cannot take both inputs. No state
    reads as one that no block asks about."""
    from gearlang.report import report

    result = analyze(SPLIT.replace("STATES", "split"))
    assert not [d for d in result.diagnostics if d.severity.value == "error"]
    (split,) = [s for s in result.trains[0].states if s.block == 1]
    assert (split.inputs, split.verdict, split.mobility, split.ratio) == (("sun", "annulus"), "inputs", 2, None)
    (arm,) = [m for m in result.trains[0].motions if m.body == "arm"]
    assert arm.speed * 30 / sympy.pi == sympy.Rational(620, 17)
    text = report(result, "md", "split.gear")
    assert "`sun` + `annulus` -> `arm`" in text and "follows `sun`, `annulus` together" in text
    assert "State `split`: no `analyze` block" not in text
    locked = analyze(SPLIT.replace("STATES", "all"))
    errors = sorted(d.message for d in locked.diagnostics if d.code == "over-constrained")
    assert errors == [f"state `{s}` leaves 1 freedom, but the block drives 2 inputs (`sun`, `annulus`)"
                      for s in ("braked", "locked")]
