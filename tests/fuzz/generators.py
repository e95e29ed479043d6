"""Hypothesis strategies for well-formed `.gear` specs, built from grammar/gearlang.lark.

Three families of train, each drawn with the expected exact ratio worked out here
independently of gearlang (a product of pair ratios, or the Willis relation):
  * compound fixed-axis trains: bodies on fixed axes carrying one or two gears, each
    mesh external, so g = prod(-N_driver / N_driven) (Eq. 1.17-1.18);
  * simple planetaries with `x n` planets, ring held: g = N_s / (N_s + N_r)
    (Eq. 1.23c with w_r = 0), N_r = N_s + 2 N_p, (N_s + N_r) divisible by n (Eq. 1.28);
  * multi-set trains: one to three planetary sets (inline or the stdlib component),
    shafts, clutches, brakes and states (no expected ratio: states may leave freedom).
Teeth are numbers or symbolic parameters (`param N "..."`, a positive Symbol).
Each strategy returns a `Spec`: the text, when known the expected ratio, and the error codes
a correct analysis reports (none for the first two families, whose `require` lines hold;
for multi-set trains the oracle's verdict on each state, tests/fuzz/oracle.py), so that an
analysis error on a generated-valid train is a failure, not a pass.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Callable

from hypothesis import strategies as st
from hypothesis.extra.lark import from_lark
from lark import Lark

from gearlang.syntax.parser import build_parser, grammar_file

from tests.fuzz import oracle
from tests.fuzz.trains import EXTERNAL, INTERNAL, Block, BodyD, GearD, MeshD, TrainD

MODULES = ("0.5mm", "1mm", "1.25mm", "1.5mm", "2mm", "2.5mm", "3mm", "4mm")
PRESSURE_ANGLES = ("20deg", "14.5deg", "25deg")
FACE_WIDTHS = ("8mm", "10mm", "16mm", "20mm")
TOOTH_SYSTEMS = (("std.tooth_systems.iso53", "iso53"), ("std.tooth_systems.agma_full_depth_20",
                 "agma_full_depth_20"), ("std.tooth_systems.stub_20", "stub_20"))


@dataclass(frozen=True)
class Spec:
    """A generated spec; `ratio` is the exact input->output ratio when the train has one."""

    text: str
    ratio: Fraction | None = None
    family: str = ""
    errors: frozenset[str] | None = frozenset()
    """The analysis error codes of a correct analysis (None: unknown, not checked)."""


def _fraction_text(value: Fraction) -> str:
    sign = "-" if value < 0 else ""
    value = abs(value)
    return f"{sign}{value.numerator}" if value.denominator == 1 else \
        f"{sign}{value.numerator}/{value.denominator}"


@st.composite
def settings_block(draw: st.DrawFn) -> tuple[list[str], list[str]]:
    """(imports, setting lines) of one train: module, pressure angle, face width, tooth system."""
    imports: list[str] = []
    lines = [f"module {draw(st.sampled_from(MODULES))}"]
    if draw(st.booleans()):
        lines.append(f"pressure_angle {draw(st.sampled_from(PRESSURE_ANGLES))}")
    if draw(st.booleans()):
        lines.append(f"face_width {draw(st.sampled_from(FACE_WIDTHS))}")
    if draw(st.booleans()):
        path, name = draw(st.sampled_from(TOOTH_SYSTEMS))
        imports.append(f"import {path}")
        lines.append(f"tooth_system {name}")
    if draw(st.booleans()):
        lines.append("backlash 0.05mm")
    return imports, lines


def _separator(draw: st.DrawFn) -> str:
    """Statements may be split by newlines or `;` (both optional)."""
    return draw(st.sampled_from(("\n    ", "\n    ", "; ", " ")))


@st.composite
def teeth_value(draw: st.DrawFn, name: str, params: list[str], low: int = 12,
                high: int = 120, symbolic: bool = True) -> tuple[str, int | None]:
    """A tooth count as the spec writes it: a literal, a valued param, or a symbolic param."""
    n = draw(st.integers(low, high))
    style = draw(st.sampled_from(("literal", "literal", "literal", "param", "symbol") if symbolic
                                   else ("literal", "param")))
    if style == "literal":
        return str(n), n
    if style == "param":
        params.append(f'param {name} = {n} "{name} teeth"')
        return name, n
    params.append(f'param {name} "{name} teeth, free"')
    return name, None


@st.composite
def compound_train(draw: st.DrawFn) -> Spec:
    """Bodies s0..sk on fixed axes, chained by external meshes (optionally compound bodies)."""
    count = draw(st.integers(2, 6))
    imports, lines = draw(settings_block())
    params: list[str] = []
    decls: list[str] = []
    meshes: list[str] = []
    ratio: Fraction | None = Fraction(1)
    gears_of: list[list[tuple[str, int | None]]] = []
    for i in range(count):
        two = 0 < i < count - 1 and draw(st.booleans())
        gears = []
        for j in range(2 if two else 1):
            teeth, n = draw(teeth_value(f"N{i}_{j}", params))
            gears.append((f"g{i}_{j}", teeth, n))
        gears_of.append([(g, n) for g, _, n in gears])
        inner = "; ".join(f"gear {g} (teeth = {t})" for g, t, _ in gears)
        if len(gears) == 1 and draw(st.booleans()):
            decls.append(f"gear s{i} (teeth = {gears[0][1]})")     # a gear on its own body
            gears_of[-1] = [(f"s{i}", gears[0][2])]
        else:
            decls.append(f"body s{i} {{ {inner} }}")
    for i in range(count - 1):
        driver, n_driver = gears_of[i][-1]
        driven, n_driven = gears_of[i + 1][0]
        meshes.append(f"mesh {driver} -- {driven}")
        if ratio is not None and n_driver is not None and n_driven is not None:
            ratio *= Fraction(-n_driver, n_driven)
        else:
            ratio = None
    sep = _separator(draw)
    bodies = ", ".join(f"s{i}" for i in range(count))
    stmts = lines + ["ground frame"] + decls + [f"revolute {bodies} -> frame"] + meshes
    drive = ""
    if draw(st.booleans()):
        drive = f" drive s0 = {draw(st.integers(1, 6000))}rpm, {draw(st.integers(1, 500))}N*m" \
                " tables speed, torque"
    stmts.append(f"analyze {{ input s0  output s{count - 1}{drive} }}")
    stmts.append("require mobility == 1")
    if ratio is not None:
        stmts.append(f"require ratio(s0 -> s{count - 1}) == {_fraction_text(ratio)}")
    text = "\n".join(imports + params) + f"\n\ntrain chain {{\n    {sep.join(stmts)}\n}}\n"
    return Spec(text, ratio, "compound")


@st.composite
def planetary_teeth(draw: st.DrawFn) -> tuple[int, int, int, int]:
    """(N_s, N_p, N_r, n): coaxial (N_r = N_s + 2 N_p) and evenly spaced ((N_s + N_r) % n == 0)."""
    n = draw(st.integers(1, 6))
    ns = draw(st.integers(12, 60))
    np_ = draw(st.integers(12, 60))
    # neighbouring planets' tips apart: 2 a sin(pi/n) > 2 r_a, a = m (N_s + N_p)/2, r_a = m (N_p/2 + 1)
    while n > 1 and (ns + np_) * math.sin(math.pi / n) <= np_ + 3:
        n -= 1
    nr = ns + 2 * np_
    while (ns + nr) % n:
        ns += 1                      # 2 N_s + 2 N_p divisible by n: one step of N_s at most n
        nr = ns + 2 * np_
    return ns, np_, nr, n


@st.composite
def planetary_train(draw: st.DrawFn) -> Spec:
    """A simple planetary, ring held, sun in, arm out: g = N_s / (N_s + N_r)."""
    ns, np_, nr, n = draw(planetary_teeth())
    imports, lines = draw(settings_block())
    params: list[str] = []
    symbolic = draw(st.booleans())
    if symbolic:
        params.append('param Ns "sun teeth, free"')
        params.append('param Np "planet teeth, free"')
        sun, planet, ring = "Ns", "Np", "Ns + 2*Np"
    elif draw(st.booleans()):
        params += [f'param Ns = {ns} "sun teeth"', f'param Np = {np_} "planet teeth"']
        sun, planet, ring = "Ns", "Np", draw(st.sampled_from(("Ns + 2*Np", str(nr))))
    else:
        sun, planet, ring = str(ns), str(np_), str(nr)
    count = draw(st.sampled_from((str(n), "n")))
    if count == "n":
        params.append(f'param n = {n} "planets"')
    stmts = lines + ["ground frame", f"gear sun (teeth = {sun})", "carrier arm",
                     f"gear planet (teeth = {planet}) x {count}", f"ring annulus (teeth = {ring})",
                     "revolute sun, arm, annulus -> frame", "revolute planet -> arm",
                     "mesh sun -- planet", "mesh planet -- annulus",
                     "analyze { input sun  output arm  held annulus }"]
    ratio = None if symbolic else Fraction(ns, ns + nr)
    if ratio is not None:
        stmts.append(f"require ratio(sun -> arm, held = [annulus]) == {_fraction_text(ratio)}")
        stmts.append("require planets_evenly_spaced")
    sep = _separator(draw)
    text = "\n".join(imports + params) + f"\n\ntrain epicyclic {{\n    {sep.join(stmts)}\n}}\n"
    return Spec(text, ratio, "planetary")


@st.composite
def multiset_train(draw: st.DrawFn) -> Spec:
    """One to three planetary sets, shafts, clutches, brakes and states."""
    sets = draw(st.integers(1, 3))
    imports, lines = draw(settings_block())
    use_component = draw(st.booleans())
    stmts = lines + ["ground case", "shaft input, output", "revolute input, output -> case"]
    members: list[str] = ["input", "output"]
    desc = TrainD("gearbox", "case")                 # what the oracle reads
    desc.bodies["case"] = BodyD("case", "ground")
    for shaft in ("input", "output"):
        desc.bodies[shaft] = BodyD(shaft, "shaft", base="case")
    for k in range(sets):
        ns, np_, nr, n = draw(planetary_teeth())
        names = (f"p{k}.sun", f"p{k}.carrier", f"p{k}.planet", f"p{k}.ring") if use_component \
            else (f"sun{k}", f"arm{k}", f"planet{k}", f"ring{k}")
        _describe_set(desc, names, (ns, np_, nr), n)
        if use_component:
            stmts.append(f"set p{k} = simple_planetary(sun = {ns}, ring = {nr}, planets = {n})")
            members += [f"p{k}.sun", f"p{k}.carrier", f"p{k}.ring"]
        else:
            stmts += [f"gear sun{k} (teeth = {ns})", f"carrier arm{k}",
                      f"gear planet{k} (teeth = {np_}) x {n}", f"ring ring{k} (teeth = {nr})",
                      f"revolute sun{k}, arm{k}, ring{k} -> case", f"revolute planet{k} -> arm{k}",
                      f"mesh sun{k} -- planet{k}", f"mesh planet{k} -- ring{k}"]
            members += [f"sun{k}", f"arm{k}", f"ring{k}"]
    if use_component:
        imports.append("import std.planetary.simple_planetary")
    # rigid connections: the input drives the first set's sun, the output is the last carrier
    first, last = members[2], members[-2]
    stmts.append(f"join input, {first}")
    stmts.append(f"join output, {last}")
    desc.joins += [("input", first), ("output", last)]
    elements: list[str] = []
    for e in range(draw(st.integers(1, 4))):
        a = draw(st.sampled_from(members[2:]))
        if draw(st.booleans()):
            b = draw(st.sampled_from([m for m in members if m != a]))
            stmts.append(f"clutch C{e} : {a} -- {b}")
            desc.clutches[f"C{e}"] = (a, b)
        else:
            stmts.append(f"brake B{e} : {a}")
            desc.brakes[f"B{e}"] = a
        elements.append(f"C{e}" if stmts[-1].startswith("clutch") else f"B{e}")
    states = []
    for s in range(draw(st.integers(0, 3))):
        engaged = draw(st.lists(st.sampled_from(elements), min_size=1, max_size=2, unique=True))
        states.append(f"s{s} : {', '.join(engaged)}")
        desc.states[f"s{s}"] = tuple(engaged)
    if states:
        stmts.append("states { " + "  ".join(states) + " }")
    stmts.append("analyze { input input  output output }")
    desc.blocks.append(Block(("input",), ("output",)))
    sep = _separator(draw)
    text = "\n".join(imports) + f"\n\ntrain gearbox {{\n    {sep.join(stmts)}\n}}\n"
    return Spec(text, None, "multiset", frozenset(oracle.expected_errors(desc)))


def _describe_set(desc: TrainD, names: tuple[str, str, str, str], teeth: tuple[int, int, int],
                  n: int) -> None:
    """A simple planetary's bodies and meshes in the oracle's terms (sun and planet external,
    planet and ring internal, both relative to the carrier)."""
    sun, arm, planet, ring = names
    for name, kind, count, base in ((sun, "gear", 1, "case"), (arm, "carrier", 1, "case"),
                                    (planet, "gear", n, arm), (ring, "ring", 1, "case")):
        desc.bodies[name] = BodyD(name, kind, [] if kind == "carrier" else [name], count, base)
    for name, t, kind in zip((sun, planet, ring), teeth, ("external", "external", "internal")):
        desc.gears[name] = GearD(name, name, t, kind, Fraction(1, 1000))
    desc.meshes += [MeshD(sun, planet, "external", arm, EXTERNAL), MeshD(planet, ring, "internal", arm, INTERNAL)]


def any_train() -> st.SearchStrategy[Spec]:
    return st.one_of(compound_train(), planetary_train(), multiset_train())


FAMILIES: dict[str, Callable[[], st.SearchStrategy[Spec]]] = {
    "compound": compound_train, "planetary": planetary_train, "multiset": multiset_train,
}


@functools.cache
def grammar_parser() -> Lark:
    """The parser built from grammar/gearlang.lark, not loaded from the cache (hypothesis
    reads the grammar's rules, which saved tables drop); built once for every test module."""
    return build_parser(grammar_file().read_text(encoding="utf-8"), None)


def grammar_sentences() -> st.SearchStrategy[str]:
    """Random sentences of the grammar itself (hypothesis.extra.lark)."""
    return from_lark(grammar_parser(), start="start")
