"""Random well-formed trains with a known description: fixed-axis chains and planetary sets.

Each family is a function `rnd -> Case` (tests/fuzz/trains.py) so that hypothesis
(`st.randoms`) and benchmarks/fuzz.py (`random.Random(seed)`) draw the same trains.
The geometry is kept inside what gearlang must accept, from the textbook conditions, not
from gearlang: coaxial planets (N_r = N_s + 2 N_p; stepped N_s + N_p1 = N_r - N_p2; the
centre triangle of double and Ravigneaux planets), even spacing (Eq. 1.27-1.28:
(N_s + N_r)/n, stepped (N_s N_p2 + N_r N_p1)/(n gcd(N_p1, N_p2)), double (N_r - N_s)/n,
Ravigneaux (N_ls + N_r)/n and (N_ss + N_ls)/n), neighbouring tips apart
(2 a sin(pi/n) > 2 r_a), a ring at least 19 teeth more than its pinion (KHK's internal-gear
limits at 20 deg full depth: the ring's tip circle outside its base circle from 34 teeth, and
no trimming for pinions of 15-70 teeth from 17-19 more; G6 of the oracle run drew 16 more, a
23-tooth pinion in a 39-tooth ring, which jams), parallel helical pairs
with one helix angle and opposite hands (the same hand inside a ring, seed 1.10.2).
"""

from __future__ import annotations

import math
import random
from fractions import Fraction
from typing import Callable

from tests.fuzz import oracle
from tests.fuzz.trains import EXTERNAL, INTERNAL, Block, Builder, Case, Teeth, frac_text, simple_planetary

MODULES = (Fraction(1), Fraction(3, 2), Fraction(2), Fraction(5, 2), Fraction(3))
SEPARATORS = ("\n    ", "\n    ", "; ", " ")


def new_builder(rnd: random.Random, name: str, ground: str = "frame",
                module: Fraction | None = None) -> Builder:
    """A builder with a random module and pressure angle (the ISO 53 tooth system)."""
    b = Builder(name, ground, module if module is not None else rnd.choice(MODULES))
    b.writing = rnd.choices(("literal", "param", "symbol"), (78, 8, 14))[0]
    if rnd.random() < 0.3:
        b.alpha = Fraction(25)
        b.line("pressure_angle 25deg")
    if rnd.random() < 0.2:
        b.line("face_width 16mm")
    return b


def style(rnd: random.Random, b: Builder, free: bool = True) -> str:
    """How one tooth count is written, by the train's writing: literals; valued params (half
    of the counts); free params (most counts where `free` allows, literals elsewhere).
    Params are the costly case for gearlang (its symbolic closure), hence the shares."""
    r = rnd.random()
    if b.writing == "symbol":
        return "symbol" if free and r < 0.7 else "literal"
    return "param" if b.writing == "param" and r < 0.5 else "literal"


def requirements(b: Builder, queries: list[oracle.Query] | None = None) -> list[str]:
    """`require` lines the oracle knows to hold: the mobility and the asked ratios."""
    lines = [f"require mobility == {oracle.Config(b.desc).mobility}"]
    if b.desc.free:
        return lines
    # a pinion driving a rack: g = v/w is a length (m per rad), the other way a length's
    # inverse (docs/language.md, the rack's sense); between two racks or two gears a number
    racks = {name for mesh in b.desc.meshes if mesh.kind == "rack"
             for name in (mesh.b, b.desc.gears[mesh.b].body)}
    for q in queries if queries is not None else b.desc.queries[:3]:
        g = oracle.query(b.desc, q)
        if isinstance(g, Fraction):
            held = f", held = [{', '.join(q.held)}]" if q.held else ""
            state = f", state = {q.state}" if q.state else ""
            value = frac_text(g)
            if (q.input in racks) != (q.output in racks):
                value = f"({value}) * 1m" if q.output in racks else f"({value}) / 1m"
            lines.append(f"require ratio({q.input} -> {q.output}{held}{state}) == {value}")
    return lines


def drive(rnd: random.Random, body: str) -> tuple[str, Fraction, Fraction] | None:
    if rnd.random() < 0.4:
        return body, Fraction(rnd.randint(1, 300)), Fraction(rnd.randint(1, 80))
    return None


# ---------------------------------------------------------------- fixed-axis chains

def chain(rnd: random.Random) -> Case:
    """Bodies on fixed axes, each mesh external, internal (a ring on the frame), crossed
    helical or bevel; compound bodies and idlers; a rack at either end; helix and shifts."""
    b = new_builder(rnd, "chain")
    stages = rnd.randint(1, 5)
    helical = rnd.random() < 0.25
    shifted = not helical and rnd.random() < 0.3
    kinds = [rnd.choice(("external", "external", "external", "internal", "crossed", "bevel"))
             for _ in range(stages)]
    plan: list[list[list]] = []            # per body: [gear name, teeth, keyword]
    for i in range(stages + 1):
        k_in, k_out = (kinds[i - 1] if i else None), (kinds[i] if i < stages else None)
        if k_in == k_out == "external" and rnd.random() < 0.4:
            plan.append([[f"g{i}", rnd.randint(15, 70), "gear"]])         # an idler
            b.desc.tags.add("idler")
            continue
        plan.append([[f"g{i}{end}", rnd.randint(15, 70) if k != "bevel" else rnd.randint(14, 50), "gear"]
                     for end, k in (("i", k_in), ("o", k_out)) if k is not None])
    for i, kind in enumerate(kinds):       # a ring on one side of each internal mesh
        if kind == "internal":
            ring, pinion = (plan[i + 1][0], plan[i][-1]) if rnd.random() < 0.5 else (plan[i][-1], plan[i + 1][0])
            ring[2], ring[1] = "ring", pinion[1] + rnd.randint(19, 60)
    rack = rnd.choice(("start", "end")) if not helical and rnd.random() < 0.25 else None
    if rack == "start":
        plan[0].insert(0, ["g0r", rnd.randint(15, 50), "gear"])
    elif rack == "end":
        plan[-1].append([f"g{stages}r", rnd.randint(15, 50), "gear"])
    attrs: dict[str, list[str]] = {}
    hands: dict[str, str] = {}
    special: set[str] = set()              # gears of bevel and crossed meshes
    for i, kind in enumerate(kinds):
        a, g = plan[i][-1][0], plan[i + 1][0][0]
        if kind in ("bevel", "crossed"):
            special.update((a, g))
            for x in (a, g):
                attrs.setdefault(x, []).append("helix = 45deg, hand = right" if kind == "crossed"
                                               else "helix = 0deg" if helical else "")
        elif helical:
            hands.setdefault(a, rnd.choice(("left", "right")))
            hands[g] = hands[a] if kind == "internal" else {"left": "right", "right": "left"}[hands[a]]
    for gear, hand in hands.items():
        attrs.setdefault(gear, []).append(f"hand = {hand}")
    if helical:
        b.line("helix 15deg")
        b.desc.tags.add("helix")
    if shifted:
        for i, kind in enumerate(kinds):
            a, g = plan[i][-1], plan[i + 1][0]
            if kind == "external" and a[1] >= 20 and g[1] >= 20 and rnd.random() < 0.6 \
                    and not attrs.get(a[0]) and not attrs.get(g[0]):
                x = rnd.choice((-2, -1, 1, 2, 3, 4))
                attrs[a[0]] = [f"profile_shift = {x / 10:g}"]
                attrs[g[0]] = [f"profile_shift = {-x / 10:g}"] if rnd.random() < 0.5 else ["profile_shift = 0"]
                b.desc.tags.add("shift")
    bodies: list[str] = []
    for i, gears in enumerate(plan):
        declared = []
        for gname, teeth, keyword in gears:
            declared.append((gname, b.teeth(f"N{gname}", teeth, style(rnd, b, gname not in special)), keyword,
                             ", ".join(x for x in attrs.get(gname, []) if x)))
        if len(declared) > 1 or rnd.random() < 0.5:
            bodies.append(b.compound(f"s{i}", declared))
        else:
            gname, teeth, keyword, extra = declared[0]
            bodies.append(b.gear(gname, teeth, keyword, attrs=extra))
    b.revolute(bodies, b.desc.ground)
    for i, kind in enumerate(kinds):
        a, g = plan[i][-1][0], plan[i + 1][0][0]
        shaft = rnd.choice((90, 90, 90, 60, 75, 120))
        extra = {"bevel": f"kind = bevel, shaft_angle = {shaft}deg",
                 "crossed": "kind = crossed, shaft_angle = 90deg"}.get(kind, "")
        b.mesh(a, g, kind, b.desc.ground, INTERNAL if kind == "internal" else EXTERNAL, extra)
        if kind == "bevel":
            b.desc.bevels.append((f"{a}--{g}", shaft))
    if rack:
        pinion = plan[0][0][0] if rack == "start" else plan[-1][-1][0]
        bar = b.gear("bar", b.teeth("Nbar", rnd.randint(40, 120)), "rack")
        b.prismatic(bar, b.desc.ground)
        b.mesh(pinion, bar, "rack", b.desc.ground)
        bodies.insert(0, bar) if rack == "start" else bodies.append(bar)
    first, last = bodies[0], bodies[-1]
    if rnd.random() < 0.3 and rack != "start":      # an input shaft joined to the first body
        b.shaft("input")
        b.revolute(["input"], b.desc.ground)
        b.join("input", first)
        first = "input"
    b.query(first, last)
    b.query(last, first)
    if len(bodies) > 2:
        b.query(first, bodies[len(bodies) // 2])
        if rnd.random() < 0.3:
            b.query(first, last, held=(bodies[1],))           # the input cannot turn
    b.analyze(Block((first,), (last,), drive=drive(rnd, first) if rack != "start" else None),
              rnd.choice(("", "speed, torque")))
    if rnd.random() < 0.15 and len(bodies) > 2:
        b.analyze(Block((first, bodies[1]), (last,)))          # two inputs, one freedom
    return b.build("chain", rnd.choice(SEPARATORS), requirements(b))


# ---------------------------------------------------------------- planetary sets

def _spaced(rnd: random.Random, ok: Callable[[int], bool], clear: Callable[[int], bool]) -> int:
    """A planet count that both spaces evenly and keeps neighbouring tips apart (or 1);
    mostly two or three (every copy is a body more for every solve)."""
    counts = [n for n in (2, 3, 4, 5) if ok(n) and clear(n)]
    if not counts or rnd.random() < 0.15:
        return 1
    small = [n for n in counts if n <= 3]
    return rnd.choice(small if small and rnd.random() < 0.8 else counts)


def _clears(a: float, tip: float) -> Callable[[int], bool]:
    """2 a sin(pi/n) > 2 r_a (+ a little air), in modules."""
    return lambda n: 2 * a * math.sin(math.pi / n) > 2 * tip + 1


def _pair_clears(a1: float, a2: float, a12: float, tip1: float, tip2: float) -> Callable[[int], bool]:
    """Two meshing planets at radii a1, a2 (a12 apart, so the angle between them follows
    from the triangle) repeated n times: every gear of a copy clears every gear of the
    others by its tip circles (in modules)."""
    theta = math.acos(max(-1.0, min(1.0, (a1 ** 2 + a2 ** 2 - a12 ** 2) / (2 * a1 * a2))))

    def ok(n: int) -> bool:
        gears = [(a1, 0.0, tip1), (a2, theta, tip2)]
        for k in range(1, n):
            turn = 2 * math.pi * k / n
            for r, phi, tip in gears:
                for r2, phi2, tip2_ in gears:
                    gap = math.sqrt(r * r + r2 * r2 - 2 * r * r2 * math.cos(phi + turn - phi2))
                    if gap <= tip + tip2_ + 0.5:
                        return False
        return True
    return ok


def planetary(rnd: random.Random) -> Case:
    """One planet set: simple, stepped, double or Ravigneaux (inline or the stdlib component),
    with every choice of input, output and held member among its main members."""
    kind = rnd.choice(("simple", "simple", "stepped", "double", "ravigneaux"))
    b = new_builder(rnd, "epicyclic")
    component = rnd.random() < 0.35
    symbolic = kind == "simple" and not component and b.writing == "symbol"
    main = {"simple": _simple, "stepped": _stepped, "double": _double, "ravigneaux": _ravigneaux}[kind](
        rnd, b, component, symbolic)
    b.desc.tags.add(kind if kind != "simple" else "planetary")
    mob = oracle.Config(b.desc).mobility
    others = [m for m in main]
    for _ in range(rnd.randint(2, 4)):
        inp, out = rnd.sample(others, 2)
        rest = [m for m in others if m not in (inp, out)]
        held = tuple(rnd.sample(rest, min(len(rest), mob - 1)))
        b.query(inp, out, held)
    inp, out = rnd.sample(others, 2)
    b.query(inp, out)                                     # under-constrained (2 dof)
    b.query(inp, out, (inp,))                             # over-constrained (input held)
    q = b.desc.queries[0]
    b.analyze(Block((q.input,), (q.output,), q.held, drive=drive(rnd, q.input)),
              rnd.choice(("", "speed, torque, power")))
    if rnd.random() < 0.4:
        b.analyze(Block(tuple(main[:2]), (main[2],)), "speed, torque")
    return b.build("planetary", rnd.choice(SEPARATORS), requirements(b))


def _planet_attrs(rnd: random.Random, b: Builder) -> tuple[str, str, str]:
    """Sun, planet and ring attributes: helix hands (opposite outside, same inside) or a
    shift that keeps both centre distances at the reference (x_s = -x_p, x_r = x_p)."""
    r = rnd.random()
    if r < 0.2:
        b.desc.tags.add("helix")
        return "helix = 20deg, hand = left", "helix = 20deg, hand = right", "helix = 20deg, hand = right"
    if r < 0.35:
        b.desc.tags.add("shift")
        x = rnd.choice(("0.1", "0.2", "0.3"))
        return f"profile_shift = -{x}", f"profile_shift = {x}", f"profile_shift = {x}"
    return "", "", ""


def _simple(rnd: random.Random, b: Builder, component: bool, symbolic: bool) -> list[str]:
    while True:
        ns, np_ = rnd.randint(14, 60), rnd.randint(16, 50)
        nr = ns + 2 * np_
        n = _spaced(rnd, lambda k: (ns + nr) % k == 0, _clears((ns + np_) / 2, np_ / 2 + 1))
        if nr - np_ >= 16:
            break
    if component:
        p = simple_planetary(b, "ps", ns, nr, n)
        return [p["sun"], p["carrier"], p["ring"]]
    sa, pa, ra = _planet_attrs(rnd, b) if not symbolic else ("", "", "")
    tns = b.teeth("Ns", ns, style(rnd, b, symbolic))
    tnp = b.teeth("Np", np_, style(rnd, b, symbolic))
    ring_text = f"{tns.text} + 2*{tnp.text}" if rnd.random() < 0.6 else str(nr)
    tnr = Teeth(nr, ring_text, tns.free + tnp.free)
    b.gear("sun", tns, attrs=sa)
    b.carrier("arm")
    one_by_one = n > 1 and rnd.random() < 0.2      # planets declared apart: parallel load paths
    planets = [f"planet{k}" for k in range(1, n + 1)] if one_by_one else ["planet"]
    for planet in planets:
        b.gear(planet, tnp, count=1 if one_by_one else n, attrs=pa)
    b.gear("annulus", tnr, "ring", attrs=ra)
    b.revolute(["sun", "arm", "annulus"], b.desc.ground)
    b.revolute(planets, "arm")
    for planet in planets:
        b.mesh("sun", planet, "external", "arm", EXTERNAL)
        b.mesh(planet, "annulus", "internal", "arm", INTERNAL)
    if one_by_one:
        b.desc.tags.add("planets-apart")
    if not symbolic and n > 1 and rnd.random() < 0.5:
        b.line("require planets_evenly_spaced")
    return ["sun", "arm", "annulus"]


def _stepped(rnd: random.Random, b: Builder, component: bool, symbolic: bool) -> list[str]:
    while True:
        ns, p1, p2 = rnd.randint(14, 50), rnd.randint(16, 50), rnd.randint(14, 45)
        nr = ns + p1 + p2
        if nr - p2 >= 16:
            break
    n = _spaced(rnd, lambda k: (ns * p2 + nr * p1) % (k * math.gcd(p1, p2)) == 0,
                _clears((ns + p1) / 2, max(p1, p2) / 2 + 1))
    if component:
        b.use("std.planetary.stepped_planet")
        b.line(f"set sp = stepped_planet(sun = {ns}, p1 = {p1}, p2 = {p2}, ring = {nr}, planets = {n})")
        names = {k: f"sp.{k}" for k in ("sun", "carrier", "planet", "p1", "p2", "ring")}
    else:
        names = {"sun": "sun", "carrier": "arm", "planet": "planet", "p1": "p1", "p2": "p2", "ring": "annulus"}
        b.gear("sun", b.teeth("Ns", ns, style(rnd, b, False)))
        b.carrier("arm")
        b.compound("planet", [("p1", b.teeth("Np1", p1, style(rnd, b, False)), "gear", ""),
                              ("p2", b.teeth("Np2", p2, style(rnd, b, False)), "gear", "")], n)
        b.gear("annulus", Teeth(nr, str(nr)), "ring")
        b.revolute(["sun", "arm", "annulus"], b.desc.ground)
        b.revolute(["planet"], "arm")
        b.mesh("sun", "p1", "external", "arm", EXTERNAL)
        b.mesh("p2", "annulus", "internal", "arm", INTERNAL)
        return ["sun", "arm", "annulus"]
    from tests.fuzz.trains import BodyD, GearD, MeshD
    d, g = b.desc, b.desc.ground
    for key, kind in (("sun", "gear"), ("carrier", "carrier"), ("ring", "ring")):
        d.bodies[names[key]] = BodyD(names[key], kind, [names[key]] if key != "carrier" else [], 1, g)
    d.bodies[names["planet"]] = BodyD(names["planet"], "compound", [names["p1"], names["p2"]], n,
                                      names["carrier"])
    for key, teeth, kind, body in (("sun", ns, "external", "sun"), ("p1", p1, "external", "planet"),
                                   ("p2", p2, "external", "planet"), ("ring", nr, "internal", "ring")):
        d.gears[names[key]] = GearD(names[key], names[body], teeth, kind, b.module, b.alpha, b.addendum)
    b.add_mesh(MeshD(names["sun"], names["p1"], "external", names["carrier"], EXTERNAL))
    b.add_mesh(MeshD(names["p2"], names["ring"], "internal", names["carrier"], INTERNAL))
    d.tags.update({"component", "compound"})
    return [names["sun"], names["carrier"], names["ring"]]


def _double(rnd: random.Random, b: Builder, component: bool, symbolic: bool) -> list[str]:
    """sun - inner - outer - ring: two external meshes and an internal one (Eq. 1.23 sign +)."""
    while True:
        ns, ni, no = rnd.randint(14, 50), rnd.randint(14, 30), rnd.randint(14, 30)
        nr = rnd.randint(ns + 2 * ni + 6, ns + 2 * ni + 2 * no)
        a1, a2, a3 = (ns + ni) / 2, (ni + no) / 2, (nr - no) / 2
        if (a1 + a2 > a3 + 1 and a2 + a3 > a1 + 1 and a1 + a3 > a2 + 1 and nr > ns + 2 * no + 6
                and nr - no >= 16):
            break
    n = _spaced(rnd, lambda k: (nr - ns) % k == 0, _pair_clears(a1, a3, a2, ni / 2 + 1, no / 2 + 1))
    if component:
        b.use("std.planetary.double_planet")
        b.line(f"set dp = double_planet(sun = {ns}, ring = {nr}, inner = {ni}, outer = {no}, pairs = {n})")
        from tests.fuzz.trains import MeshD, _component_bodies
        s, c, i, o, r = "dp.sun", "dp.carrier", "dp.inner", "dp.outer", "dp.ring"
        _component_bodies(b, [(s, "gear", ns, "external", 1, b.desc.ground),
                              (c, "carrier", 0, "", 1, b.desc.ground),
                              (i, "gear", ni, "external", n, c), (o, "gear", no, "external", n, c),
                              (r, "ring", nr, "internal", 1, b.desc.ground)])
        for x, y, kind in ((s, i, "external"), (i, o, "external"), (o, r, "internal")):
            b.add_mesh(MeshD(x, y, kind, c, INTERNAL if kind == "internal" else EXTERNAL))
        b.desc.tags.add("double")
        return [s, c, r]
    b.gear("sun", b.teeth("Ns", ns, style(rnd, b, False)))
    b.carrier("arm")
    b.gear("inner", b.teeth("Ni", ni, style(rnd, b, False)), count=n)
    b.gear("outer", b.teeth("No", no, style(rnd, b, False)), count=n)
    b.gear("annulus", b.teeth("Nr", nr, style(rnd, b, False)), "ring")
    b.revolute(["sun", "arm", "annulus"], b.desc.ground)
    b.revolute(["inner", "outer"], "arm")
    b.mesh("sun", "inner", "external", "arm", EXTERNAL)
    b.mesh("inner", "outer", "external", "arm", EXTERNAL)
    b.mesh("outer", "annulus", "internal", "arm", INTERNAL)
    return ["sun", "arm", "annulus"]


def _ravigneaux(rnd: random.Random, b: Builder, component: bool, symbolic: bool) -> list[str]:
    """Two suns sharing a carrier and a long planet (small sun - short - long - ring,
    large sun - long): four main members, two freedoms."""
    while True:
        nss, nls, nsh, nl = (rnd.randint(14, 40), rnd.randint(16, 44), rnd.randint(14, 26),
                             rnd.randint(16, 30))
        nr = nls + 2 * nl
        a_s, a_l, a_sl = (nss + nsh) / 2, (nls + nl) / 2, (nsh + nl) / 2
        if a_s + a_l > a_sl + 1 and a_sl + a_s > a_l + 1 and a_sl + a_l > a_s + 1 and nss < nls + 6:
            break
    n = _spaced(rnd, lambda k: (nls + nr) % k == 0 and (nss + nls) % k == 0,
                _pair_clears(a_s, a_l, a_sl, nsh / 2 + 1, nl / 2 + 1))
    if component:
        return _ravigneaux_component(b, nss, nls, nsh, nl, n)
    b.gear("small_sun", b.teeth("Nss", nss, style(rnd, b, False)))
    b.gear("large_sun", b.teeth("Nls", nls, style(rnd, b, False)))
    b.carrier("arm")
    b.gear("short", b.teeth("Nsh", nsh, style(rnd, b, False)), count=n)
    b.gear("long", b.teeth("Nl", nl, style(rnd, b, False)), count=n)
    b.gear("annulus", Teeth(nr, str(nr)), "ring")
    b.revolute(["small_sun", "large_sun", "arm", "annulus"], b.desc.ground)
    b.revolute(["short", "long"], "arm")
    b.mesh("small_sun", "short", "external", "arm", EXTERNAL)
    b.mesh("short", "long", "external", "arm", EXTERNAL)
    b.mesh("large_sun", "long", "external", "arm", EXTERNAL)
    b.mesh("long", "annulus", "internal", "arm", INTERNAL)
    return ["small_sun", "large_sun", "arm", "annulus"]


def _ravigneaux_component(b: Builder, nss: int, nls: int, nsh: int, nl: int, n: int) -> list[str]:
    """`set rv = ravigneaux(...)`, described from the component's documented structure."""
    from tests.fuzz.trains import MeshD, _component_bodies
    b.use("std.planetary.ravigneaux")
    b.line(f"set rv = ravigneaux(small_sun = {nss}, large_sun = {nls}, short = {nsh}, "
           f"long = {nl}, planets = {n})")
    ss, ls, c, sh, lo, r = "rv.small_sun", "rv.large_sun", "rv.carrier", "rv.short", "rv.long", "rv.ring"
    g = b.desc.ground
    _component_bodies(b, [(ss, "gear", nss, "external", 1, g), (ls, "gear", nls, "external", 1, g),
                          (c, "carrier", 0, "", 1, g), (sh, "gear", nsh, "external", n, c),
                          (lo, "gear", nl, "external", n, c), (r, "ring", nls + 2 * nl, "internal", 1, g)])
    for x, y, kind in ((ss, sh, "external"), (sh, lo, "external"), (ls, lo, "external"),
                       (lo, r, "internal")):
        b.add_mesh(MeshD(x, y, kind, c, INTERNAL if kind == "internal" else EXTERNAL))
    b.desc.tags.add("ravigneaux")
    return [ss, ls, c, r]
