"""Differential check: gearlang's analysis of a generated train against the oracle.

`check(case)` compiles the case's text, analyses it (the kinematics with
`analyze_train`, or everything with `analyze_model` when `full`), and compares exactly,
with Fractions, every answer gearlang gives against tests/fuzz/oracle.py's answer from the
train's description: the error codes (a wrong `over-constrained` / `under-constrained`
verdict, a failed requirement, a refused train), the mobility, Grübler's count and the
redundant constraints (Eq. 1.2), every asked ratio (symbolic ones at the train's evaluation
point), the block ratios, every body's speed in gearlang's chosen free speeds, each state's
mobility and ratio, the 2-dof speed table (Table 1.3), the drive speeds and output torque,
and with `full` the signed mesh powers (Eq. 1.29-1.32) and bevel contact ratios (Tredgold).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import sympy

from tests.fuzz import oracle, oracle_loads
from tests.fuzz.harness import CASE_SECONDS, CaseTimeout, deadline
from tests.fuzz.trains import Case, TrainD

VERDICTS = ("agreed", "known", "disagreed", "crashed")
KNOWN: dict[str, str] = {}
"""Open gearlang bugs the comparison steps around (each has a strict xfail test in
tests/fuzz/test_fuzz_oracle.py): a case that meets one and disagrees in nothing else is
`known` (it passes) and says which in `known`. None is open: G1-G4 are fixed (G4, a drive
torque nothing balances on gears of symbolic teeth, is now `drive-mismatch`)."""


@dataclass
class Verdict:
    """The outcome of one case; `problems` says what disagreed (or the crash's tail);
    `known` the open bugs of KNOWN the case met."""

    kind: str
    problems: list[str] = field(default_factory=list)
    known: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.kind in ("agreed", "known")


def speed_name(body: str) -> str:
    """gearlang's documented speed symbol of a body: `w_<body>`, `.` -> `__`, `[k]` -> `_k`."""
    return "w_" + body.replace(".", "__").replace("[", "_").replace("]", "")


class _Values:
    """Turns gearlang's exact sympy answers into Fractions at the train's evaluation point."""

    def __init__(self, train: Any, desc: TrainD) -> None:
        self.subs = {p.symbol: sympy.Integer(desc.free[name]) for name, p in train.params.items()
                     if name in desc.free}
        self.subs.update({p.symbol: p.value for p in train.params.values() if p.value is not None})

    def __call__(self, expr: Any) -> Fraction:
        value = sympy.sympify(expr)
        for _ in range(3):                      # params whose values name other params
            if not value.free_symbols & set(self.subs):
                break
            value = value.xreplace(self.subs)
        value = sympy.nsimplify(value) if value.is_Float else sympy.cancel(value)
        if not value.is_Rational:
            raise ValueError(f"not a rational number: {value}")
        return Fraction(int(value.p), int(value.q))


def check(case: Case, full: bool = False, seconds: float = CASE_SECONDS * 4,
          lean: bool = False) -> Verdict:
    """Compile and analyse `case` under a deadline, then compare with the oracle.

    `lean` (kinematics only): without the parts of the analysis no comparison reads, the
    torque relations and the instant centres (`analyze_train(report=False)`, 45 % of a
    train's CPU), the speed table then asked of the solver; whether those parts crash is
    the callers' every-k-th full train's to find."""
    from gearlang.analysis.api import analyze_model, analyze_train
    from gearlang.frontend import compile_text

    desc = case.desc
    try:
        with deadline(seconds):
            compilation = compile_text(case.text, "<oracle>")
            errors = [d for d in compilation.diagnostics if d.severity.value == "error"]
            if errors or compilation.model is None:
                return Verdict("disagreed", [f"a well-formed train was refused: "
                                             f"{[(d.code, d.message) for d in errors]}"])
            train = compilation.model.trains[0]
            if full:
                result = analyze_model(compilation.model)
                ta, diagnostics = result.trains[0], result.diagnostics
            else:
                ta = analyze_train(train, report=not lean)
                if lean and ta.mobility.effective == 2 and ta.solver is not None:
                    ta.speed_table = ta.solver.speed_table()
                diagnostics = ta.diagnostics
            answers = _ask(ta, desc)
    except CaseTimeout as exc:
        return Verdict("crashed", [f"hang: {exc}"])
    except Exception as exc:  # noqa: BLE001 - gearlang raised: the finding
        return Verdict("crashed", [f"{type(exc).__name__}: {exc}"])
    known: list[str] = []
    problems = compare(ta, desc, diagnostics, answers, _Values(train, desc), full, known)
    return Verdict("disagreed" if problems else "known" if known else "agreed", problems, known)


def _ask(ta: Any, desc: TrainD) -> list[tuple[oracle.Query, object]]:
    """gearlang's answer to each of the description's ratio questions: a Ratio, or the
    KinematicsError (a ValueError with a diagnostic `code`) it raised."""
    out: list[tuple[oracle.Query, object]] = []
    for q in desc.queries:
        try:
            out.append((q, ta.ratio(q.input, q.output, held=q.held, state=q.state)))
        except ValueError as exc:
            out.append((q, exc))
    return out


def compare(ta: Any, desc: TrainD, diagnostics: list[Any], answers: list[tuple[oracle.Query, object]],
            value: _Values, full: bool, known: list[str] | None = None) -> list[str]:
    """Every disagreement between gearlang's results and the oracle, as readable lines."""
    problems: list[str] = []
    got = {d.code for d in diagnostics if d.severity.value == "error"}
    want = oracle.expected_errors(desc)
    if got != want:
        messages = [f"{d.code}: {d.message}" for d in diagnostics if d.severity.value == "error"]
        problems.append(f"errors {sorted(got)}, expected {sorted(want)}: {messages}")
    free = oracle.config(desc)
    m, n, k, f = oracle.grubler(desc)
    mob = ta.mobility
    if mob.effective != free.mobility:
        problems.append(f"mobility {mob.effective}, expected {free.mobility}")
    if (mob.grubler, mob.links, mob.pairs, mob.freedoms) != (m, n, k, f):
        problems.append(f"Grübler M, n, k, f = {mob.grubler}, {mob.links}, {mob.pairs}, {mob.freedoms}; "
                        f"expected {m}, {n}, {k}, {f} (Eq. 1.2)")
    if mob.redundant_constraints != max(0, free.mobility - m):
        problems.append(f"redundant constraints {mob.redundant_constraints}, expected "
                        f"{max(0, free.mobility - m)}")
    for q, answer in answers:
        problems += _ratio_problems(q, answer, oracle.query(desc, q), value)
    problems += _block_problems(ta, desc, free.mobility, value)
    problems += _speed_problems(ta, free, value)
    problems += _state_problems(ta, desc, value)
    problems += _table_problems(ta, desc, value)
    problems += _motion_problems(ta, desc, value)
    if full:
        problems += _power_problems(ta, desc, value, known if known is not None else [])
        problems += _bevel_problems(ta, desc)
    return problems


def _ratio_problems(q: oracle.Query, answer: object, expected: Fraction | str,
                    value: _Values) -> list[str]:
    what = f"ratio({q.input} -> {q.output}, held={list(q.held)}, state={q.state})"
    if isinstance(answer, ValueError):
        code = getattr(answer, "code", "") or "?"
        if expected != code:
            return [f"{what}: gearlang says {code} ({answer}), expected {expected}"]
        return []
    if isinstance(expected, str):
        return [f"{what} = {answer.g}, expected {expected}"]    # type: ignore[attr-defined]
    out = []
    g, g_sym = value(answer.g), value(answer.g_symbolic)       # type: ignore[attr-defined]
    if g != expected or g_sym != expected:
        out.append(f"{what} = {g} (symbolic {answer.g_symbolic} -> {g_sym}), expected {expected}")  # type: ignore[attr-defined]
    i = answer.i                                                # type: ignore[attr-defined]
    if (i is None) != (expected == 0) or (i is not None and value(i) * expected != 1):
        out.append(f"{what}: i = {i}, expected 1/{expected}")
    return out


def _block_problems(ta: Any, desc: TrainD, mobility: int, value: _Values) -> list[str]:
    expected = [(q, g) for block in desc.blocks for q, g in oracle.block_answers(desc, block, mobility)
                if isinstance(g, Fraction)]
    got = [(r.input, r.output, tuple(r.held), r.state, r.g) for r in ta.ratios]
    if len(got) != len(expected):
        return [f"{len(got)} block ratios {[(x[0], x[1], x[3]) for x in got]}, expected {len(expected)}"]
    return [f"block ratio {x[:4]} = {x[4]}, expected {q} = {g}" for x, (q, g) in zip(got, expected)
            if x[:4] != (q.input, q.output, q.held, q.state) or value(x[4]) != g]


def _linear(expr: Any, names: list[str], value: _Values) -> dict[str, Fraction] | None:
    """The coefficients of a form in the speeds of `names` (None: not such a form)."""
    expr = sympy.expand(sympy.sympify(expr))
    symbols = {s.name: s for s in expr.free_symbols if s.name.startswith("w_")}
    if set(symbols) - {speed_name(n) for n in names}:
        return None
    coefs = {n: value(expr.coeff(symbols[speed_name(n)])) if speed_name(n) in symbols else Fraction(0)
             for n in names}
    rest = expr.subs({s: 0 for s in symbols.values()})
    return {k: v for k, v in coefs.items() if v != 0} if value(rest) == 0 else None


def _speed_problems(ta: Any, free: oracle.Config, value: _Values) -> list[str]:
    independent = list(ta.independent)
    forms = free.forms(independent)
    if forms is None:
        return [f"free speeds {independent} do not parametrise the {free.mobility} motions"]
    out = []
    for body, expr in ta.speeds.items():
        if body == free.desc.ground:
            continue
        got = _linear(expr, independent, value)
        if got != forms.get(body):
            out.append(f"speed of {body} = {expr}, expected {forms.get(body)} in {independent}")
    return out


def _state_problems(ta: Any, desc: TrainD, value: _Values) -> list[str]:
    if not desc.states:
        return []
    expected = oracle.state_verdicts(desc)
    names, want = [s.name for s in ta.states], [e[0] for e in expected]
    if names != want:
        return [f"states {names}, expected {want}"]
    out = []
    for st, (name, mob, g, _) in zip(ta.states, expected):
        if st.mobility != mob:
            out.append(f"state {name}: mobility {st.mobility}, expected {mob}")
            continue
        g_got = None if st.ratio is None else value(st.ratio.g)
        if g_got != g:
            out.append(f"state {name}: ratio {g_got}, expected {g}")
    return out


def _table_problems(ta: Any, desc: TrainD, value: _Values) -> list[str]:
    out = []
    for row in ta.speed_table:
        forms = oracle.config(desc).forms(list(row.inputs))
        want = None if forms is None else forms[oracle.copies(desc, row.output)[0]]
        got = _linear(row.exact, list(row.inputs), value)
        if got != want:
            out.append(f"speed table: {row.output} from {row.inputs} = {row.exact}, expected {want}")
    return out


def _motion_problems(ta: Any, desc: TrainD, value: _Values) -> list[str]:
    block = next((b for b in desc.blocks if b.drive), None)
    if block is None or block.drive is None or not ta.motions:
        return []
    body, speed, torque = block.drive
    config = oracle.config(desc, block.held)
    forms = config.forms([oracle.copies(desc, desc.body_of(body))[0]])
    if forms is None:
        return []
    out = []
    src = oracle.copies(desc, desc.body_of(body))[0]
    for motion in ta.motions:
        if motion.body == desc.ground or motion.body not in forms:
            continue
        want = forms[motion.body].get(src, Fraction(0)) * speed
        if motion.speed is None or value(motion.speed) != want:
            out.append(f"drive: speed of {motion.body} = {motion.speed}, expected {want}")
    torques = oracle.torque_balance(desc, block)
    if isinstance(torques, dict):
        by_body = {m.body: m.torque for m in ta.motions}
        for member, want in torques.items():
            got = by_body.get(oracle.copies(desc, desc.body_of(member))[0])
            if got is None or value(got) != want:
                out.append(f"drive: torque on {member} = {got}, expected {want} (virtual work)")
    return out


SYMBOLIC_MESHES = 6
"""Meshes with free teeth that gearlang's mesh powers still solve exactly (docs/errors.md)."""


def _power_problems(ta: Any, desc: TrainD, value: _Values, known: list[str]) -> list[str]:
    moving = any(m.carrier != desc.ground for m in desc.meshes if m.kind in ("external", "internal", "harmonic"))
    expected = []
    if moving:
        for block in desc.blocks:
            if len(block.inputs) == 1 and len(block.outputs) == 1:
                for state in oracle.block_states(desc, block) or (None,):
                    flow = oracle_loads.power_flow(desc, block, state)
                    if flow is not None:
                        expected.append((block, state, flow))
    got = list(ta.circulating_power)
    rows = sum(1 for m in desc.meshes if m.kind in ("external", "internal"))
    if not got and expected and desc.free and rows > SYMBOLIC_MESHES:
        # the documented limit (docs/errors.md, no-mesh-powers): free teeth and more than six
        # meshes are not solved symbolically; each block must say so, never stay silent
        said = sum(1 for d in ta.diagnostics if d.code == "no-mesh-powers")
        return [] if said == len(expected) else [f"{said} no-mesh-powers notes, expected {len(expected)}"]
    if len(got) != len(expected):
        return [f"{len(got)} power flows, expected {len(expected)}"]
    out = []
    for flow, (block, state, want) in zip(got, expected):
        where = f"power ({block.inputs[0]} -> {block.outputs[0]}, state {state})"
        if value(flow.g) != want.g or value(flow.output_torque) != want.output_torque:
            out.append(f"{where}: g {flow.g}, T_out {flow.output_torque}; expected {want.g}, "
                       f"{want.output_torque}")
        if want.meshes is None:
            continue
        for mp in flow.meshes:
            w = want.meshes.get(mp.mesh)
            if w is None:
                out.append(f"{where}: unexpected mesh {mp.mesh}")
                continue
            pairs: list[tuple[str, Any, Fraction | None]] = [
                ("torque_a", mp.torque_a, w.torque_a), ("torque_b", mp.torque_b, w.torque_b),
                ("rolling", mp.rolling_power, w.rolling), ("absolute", mp.absolute_power, w.absolute)]
            for key, g, e in pairs:
                if (g is None) != (e is None) or (g is not None and value(g) != e):
                    out.append(f"{where}: {mp.mesh} {key} power/torque {g}, expected {e}")
        if {mp.mesh for mp in flow.meshes} != set(want.meshes):
            out.append(f"{where}: meshes {[mp.mesh for mp in flow.meshes]}, expected {sorted(want.meshes)}")
    return out


def _bevel_problems(ta: Any, desc: TrainD) -> list[str]:
    if desc.free:
        return []
    pairs = {p.name: p for p in ta.pairs}
    out = []
    for name, shaft in desc.bevels:
        a, b = name.split("--")
        ga, gb = desc.gears[a], desc.gears[b]
        want = oracle.bevel_contact_ratio(ga.teeth, gb.teeth, shaft, float(ga.module), float(ga.alpha_deg),
                                          float(ga.addendum), float(ga.shift), float(gb.shift))
        pair = pairs.get(name)
        got = None if pair is None else pair.value("contact_ratio_total")
        if want is None:
            if got is not None:
                out.append(f"bevel {name}: contact ratio {got}, expected none (a cone angle >= 90 deg)")
        elif got is None or not math.isclose(got, want, rel_tol=1e-9):
            out.append(f"bevel {name}: contact ratio {got}, expected {want:.6f} (Tredgold)")
    return out
