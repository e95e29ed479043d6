"""Drawing the transmission diagrams with matplotlib (handed in by the caller, Agg): the
numbers come from `levers`, `ladders` and `train_graph`; this module only lays them out.
`plot_diagrams` writes files for `gearlang plot --kind`; `report_figures` gives the HTML
report its inline SVGs (deterministic: no date, fixed ids, text kept as text)."""

from __future__ import annotations

import io
import re
from pathlib import Path
from typing import Any

import numpy

from gearlang.analysis.result import TrainAnalysis
from gearlang.report.diagrams.ladders import RatioLadder, SpeedLadder, ratio_ladder, speed_ladder
from gearlang.report.diagrams import KINDS
from gearlang.report.diagrams.levers import Lever, levers
from gearlang.report.diagrams.members import state_speeds
from gearlang.report.diagrams.train_graph import train_graph

COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
           "tab:pink", "tab:olive", "tab:cyan", "tab:gray")


def _num(x: Any) -> str:
    """An exact value as a reader wants it: `12/29 = 0.4138`, `1`, with a true minus."""
    import sympy

    x = sympy.nsimplify(x)
    text = str(x) if x.is_Integer else f"{x} = {float(x):.4g}"
    return text.replace("-", "\u2212")


def lever_figure(plt: Any, train: str, lever: Lever) -> Any:
    """A vertical lever, node spacings from the tooth counts; each state's node speeds
    (w / w_input, horizontal) joined by a line: straight, through the held node."""
    top = max(lever.positions.values()) or 1
    y = {m.name: float(lever.positions[m.name]) / float(top) for m in lever.nodes}
    fig, ax = plt.subplots(figsize=(7.5 if lever.states else 5.0, 1.6 + 1.1 * len(lever.nodes)))
    speeds = [float(v) for s in lever.states for v in s.relative.values()] + [0.0, 1.0] \
        if lever.states else [-0.3, 0.3]
    lo, hi = min(speeds), max(speeds)
    pad = 0.08 * (hi - lo or 1)
    ax.plot([0, 0], [0, 1], color="0.25", linewidth=5, solid_capstyle="round", zorder=1)
    label_y = [y[m.name] for m in lever.nodes]   # highest first; kept 0.07 apart
    for k in range(1, len(label_y)):
        label_y[k] = min(label_y[k], label_y[k - 1] - 0.07)
    label_y[-1] = max(label_y[-1], -0.02)
    for k in range(len(label_y) - 2, -1, -1):
        label_y[k] = max(label_y[k], label_y[k + 1] + 0.07)
    for m, ly in zip(lever.nodes, label_y):
        ax.plot([0], [y[m.name]], marker="o", color="black", markersize=8, zorder=3)
        ax.annotate(m.label, (lo - pad, ly), xytext=(-8, 0), textcoords="offset points",
                    ha="right", va="center", fontsize=9, annotation_clip=False)
        if abs(ly - y[m.name]) > 1e-9:   # a leader from the moved label to its node
            ax.plot([lo - pad, 0], [ly, y[m.name]], color="0.6", linewidth=0.6,
                    clip_on=False, zorder=1)
    for upper, lower in zip(lever.nodes, lever.nodes[1:]):
        gap = lever.positions[upper.name] - lever.positions[lower.name]
        ax.annotate(str(gap), (0, (y[upper.name] + y[lower.name]) / 2), xytext=(6, 0),
                    textcoords="offset points", fontsize=8, color="0.3", va="center")
    for k, state in enumerate(lever.states):
        colour = COLOURS[k % len(COLOURS)]
        xs = [float(state.relative[m.name]) for m in lever.nodes]
        ys = [y[m.name] for m in lever.nodes]
        ax.plot(xs, ys, color=colour, linewidth=1.4, marker="o", markersize=4, zorder=2,
                label=f"{state.state} ({', '.join(state.engaged)})")
        for m in lever.nodes:
            ax.plot([0, float(state.relative[m.name])], [y[m.name]] * 2, color=colour,
                    linewidth=0.6, linestyle=":", zorder=1)
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_ylim(-0.08, 1.08)
    ax.set_yticks([])
    if lever.states:
        ax.axvline(1.0, color="0.7", linewidth=0.8, linestyle="--")
    if lever.states:
        ax.set_xlabel("speed relative to the input, w / w_input")
    else:
        ax.set_xticks([])
        ax.set_xlabel("no state with a known input: the lever alone")
    ax.grid(True, axis="x", alpha=0.3)
    teeth = ", ".join(f"{g} {n}" for g, n in lever.teeth)
    ax.set_title(f"train `{train}`: lever of the {lever.title.replace('`', '')}\n"
                 f"teeth: {teeth}; node spacings (right of the lever) in proportion",
                 fontsize=9)
    if lever.states:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, title="state",
                  title_fontsize=8)
    return fig


def speed_ladder_figure(plt: Any, train: str, ladder: SpeedLadder) -> Any:
    """One column per state, one line per main member: w_member / w_input."""
    names = [s.state for s in ladder.states]
    fig, ax = plt.subplots(figsize=(max(6.0, 1.3 * len(names) + 4), 4.8))
    xs = list(range(len(names)))
    drawn = [m for m in ladder.members if m.name != ladder.states[0].input]   # the input is 1
    for k, m in enumerate(drawn):
        dx = 0.04 * (k - (len(drawn) - 1) / 2)   # members at one speed stay visible side by side
        points = [(x + dx, float(s.relative[m.name])) for x, s in zip(xs, ladder.states)
                  if m.name in s.relative]
        if not points:
            continue
        ax.plot([p[0] for p in points], [p[1] for p in points], marker="os^vD<>ph*"[k % 10],
                color=COLOURS[k % len(COLOURS)], linewidth=0.9, linestyle=":", markersize=7,
                label=m.label)
    ax.axhline(0.0, color="0.3", linewidth=0.8)
    ax.axhline(1.0, color="0.6", linewidth=0.8, linestyle="--")
    ax.set_xticks(xs, [f"{s.state}\n({', '.join(s.engaged)})" for s in ladder.states],
                  fontsize=8)
    ax.set_xlim(-0.4, len(names) - 0.6)
    ax.set_ylabel("w_member / w_input")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, title="member",
              title_fontsize=8)
    ax.set_title(f"train `{train}`: speed ladder, every main member in every state "
                 f"(input `{ladder.states[0].input}` = 1)", fontsize=9)
    return fig


def ratio_ladder_figure(plt: Any, train: str, ladder: RatioLadder) -> Any:
    """Bars of i = w_in / w_out per state, forward gears from the highest, the steps
    between them marked, the spread in the title."""
    rungs = list(ladder.forward) + list(ladder.reverse)
    fig, ax = plt.subplots(figsize=(7.5, 1.4 + 0.6 * len(rungs)))
    ys = list(range(len(rungs)))[::-1]
    for y, r in zip(ys, rungs):
        colour = "tab:blue" if r.i > 0 else "tab:red"
        ax.barh(y, float(r.i), color=colour, height=0.55)
        ax.annotate(f"i = {_num(r.i)}", (float(r.i), y), xytext=(4 if r.i > 0 else -4, 0),
                    textcoords="offset points", ha="left" if r.i > 0 else "right",
                    va="center", fontsize=8)
    for k, step in enumerate(ladder.steps):
        mid = (ys[k] + ys[k + 1]) / 2
        ax.annotate(f"step {_num(step)}", (0, mid), xytext=(-6, 0), textcoords="offset points",
                    ha="right", va="center", fontsize=7, color="0.35")
    ax.set_yticks(ys, [r.state for r in rungs])
    ax.axvline(0, color="0.3", linewidth=0.8)
    values = [float(r.i) for r in rungs] + [0.0]
    span = max(values) - min(values)
    ax.set_xlim(min(values) - 0.45 * span, max(values) + 0.45 * span)
    ax.set_xlabel(f"ratio i = w_{ladder.input} / w_{ladder.output}")
    ax.grid(True, axis="x", alpha=0.3)
    spread = f"spread {_num(ladder.spread)}" if ladder.spread is not None else "one forward gear"
    ax.set_title(f"train `{train}`: ratio ladder, {spread}", fontsize=9)
    return fig


EDGE_STYLE = {"revolute": ("0.55", "-"), "prismatic": ("0.55", "--"), "mesh": ("tab:blue", "-"),
              "join": ("black", "-"), "clutch": ("tab:green", "--"), "brake": ("tab:red", "--")}


def train_graph_figure(plt: Any, train: Any) -> Any:
    """The bodies and their pairs: joints grey, meshes blue, joins black, clutches green,
    brakes red (dashed: shift elements, engaged by state)."""
    graph = train_graph(train)
    pos = graph.positions
    fig, ax = plt.subplots(figsize=(9, 7))
    shown: set[str] = set()
    repeats: dict[frozenset[str], int] = {}
    for e in graph.edges:
        colour, style = EDGE_STYLE.get(e.kind, ("0.5", "-"))
        (xa, ya), (xb, yb) = pos[e.a], pos[e.b]
        k = repeats[frozenset((e.a, e.b))] = repeats.get(frozenset((e.a, e.b)), -1) + 1
        bend = 0.25 * ((k + 1) // 2) * (1 if k % 2 else -1)   # 0, +, -, ++, ...
        t = numpy.linspace(0.0, 1.0, 21)   # a second edge of one pair bows aside
        xs = xa + (xb - xa) * t - bend * (yb - ya) * 4 * t * (1 - t)
        ys = ya + (yb - ya) * t + bend * (xb - xa) * 4 * t * (1 - t)
        ax.plot(xs, ys, color=colour, linestyle=style,
                linewidth=2.2 if e.kind in ("mesh", "join") else 1.3, zorder=1,
                label=e.kind if e.kind not in shown else None)
        shown.add(e.kind)
        if e.kind in ("clutch", "brake", "mesh"):
            text = e.label.split(" (")[0] if e.kind != "mesh" else e.label.split(" (")[1][:-1]
            ax.annotate(text, (xs[10], ys[10]), fontsize=7, color=colour,
                        ha="center", va="center", zorder=2,
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                              "alpha": 0.8})
    for name, label in graph.nodes.items():
        x, y = pos[name]
        ax.annotate(label, (x, y), ha="center", va="center", fontsize=8, zorder=3,
                    bbox={"boxstyle": "round,pad=0.3", "fc": "#f4f4ee", "ec": "0.3"})
    node_xs = [p[0] for p in pos.values()]
    node_ys = [p[1] for p in pos.values()]
    ax.set_xlim(min(node_xs) - 0.3, max(node_xs) + 0.3)
    ax.set_ylim(min(node_ys) - 0.2, max(node_ys) + 0.2)
    ax.set_axis_off()
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, title="edges",
              title_fontsize=8)
    ax.set_title(f"train `{train.name}`: bodies and their joints, meshes, joins and shift "
                 "elements", fontsize=9)
    return fig


CAPTIONS = {"lever": "Lever diagram (Benford and Leising, SAE 810102) of the {}: node "
                      "spacings from the tooth counts; each state's speeds on one line.",
            "speed-ladder": "Speed ladder: each main member's speed over the input's, in every "
                            "state.",
            "ratio-ladder": "Ratio ladder: each state's ratio, the steps between successive "
                            "forward gears and the spread.",
            "graph": "The train's graph: bodies, joints, meshes, joins and shift elements."}


def figures(plt: Any, ta: TrainAnalysis, kinds: tuple[str, ...]) -> list[tuple[str, str, Any]]:
    """(file kind, caption, figure) of each diagram of the train that applies, in `kinds`
    order; the states are solved once for the levers and the ladder together."""
    out: list[tuple[str, str, Any]] = []
    states = state_speeds(ta) if {"lever", "ladder"} & set(kinds) else []
    for kind in kinds:
        if kind == "lever":
            for n, lever in enumerate(levers(ta, states), 1):
                out.append((f"lever-{n}", CAPTIONS["lever"].format(lever.title),
                            lever_figure(plt, ta.name, lever)))
        elif kind == "ladder" and (ladder := speed_ladder(ta, states)) is not None:
            out.append(("speed-ladder", CAPTIONS["speed-ladder"],
                        speed_ladder_figure(plt, ta.name, ladder)))
        elif kind == "ratios" and (rl := ratio_ladder(ta)) is not None:
            out.append(("ratio-ladder", CAPTIONS["ratio-ladder"],
                        ratio_ladder_figure(plt, ta.name, rl)))
        elif kind == "graph":
            out.append(("graph", CAPTIONS["graph"], train_graph_figure(plt, ta.train)))
    return out


def plot_diagrams(plt: Any, ta: TrainAnalysis, folder: Path, formats: tuple[str, ...],
                  kinds: tuple[str, ...]) -> list[Path]:
    """Write `<train>-<kind>.svg|png` for each diagram; returns the files written."""
    from gearlang.report.plot import _safe, _save

    written: list[Path] = []
    for kind, _, fig in figures(plt, ta, kinds):
        written += _save(fig, folder, f"{_safe(ta.name)}-{kind}", formats)
        plt.close(fig)
    return written


def svg_text(fig: Any) -> str:
    """The figure as an inline `<svg>` element (no XML prolog), deterministic."""
    import matplotlib

    buffer = io.StringIO()
    with matplotlib.rc_context({"svg.hashsalt": "gearlang", "svg.fonttype": "none"}):
        fig.savefig(buffer, format="svg", bbox_inches="tight", metadata={"Date": None})
    text = buffer.getvalue()
    return text[text.index("<svg"):]


def report_figures(ta: TrainAnalysis) -> list[tuple[str, str]]:
    """(caption, inline SVG) of each diagram the HTML report shows; called only when the
    HTML is rendered (the text, Markdown and LaTeX reports never import matplotlib)."""
    return [(caption, inline_svg(svg_text(fig), f"{ta.name}-{kind}"))
            for kind, caption, fig in figures(_Figures(), ta, KINDS)]


def inline_svg(svg: str, prefix: str) -> str:
    """An SVG fit to sit in an HTML page beside others: no metadata, no namespace
    declarations (the HTML parser gives <svg> its own), `href` for `xlink:href`, and every
    id prefixed so two figures never share one."""
    prefix = re.sub(r"[^A-Za-z0-9-]", "-", prefix) + "-"
    svg = re.sub(r"\s*<metadata>.*?</metadata>", "", svg, flags=re.S)
    svg = re.sub(r'\s+xmlns(:xlink)?="[^"]*"', "", svg).replace("xlink:href=", "href=")
    svg = re.sub(r'\bid="([^"]+)"', lambda m: f'id="{prefix}{m.group(1)}"', svg)
    svg = re.sub(r'href="#([^"]+)"', lambda m: f'href="#{prefix}{m.group(1)}"', svg)
    return re.sub(r"url\(#([^)]+)\)", lambda m: f"url(#{prefix}{m.group(1)})", svg).strip()


class _Figures:
    """pyplot's `subplots` and `close` without pyplot: figures on no backend, so the report
    never switches a notebook's matplotlib backend."""

    @staticmethod
    def subplots(*grid: int, figsize: tuple[float, float]) -> tuple[Any, Any]:
        from matplotlib.figure import Figure

        fig = Figure(figsize=figsize)
        return fig, fig.subplots(*grid)

    @staticmethod
    def close(fig: Any) -> None:
        pass
