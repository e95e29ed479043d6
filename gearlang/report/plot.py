"""The figures of each pair (what `gearlang plot` writes).

Noncircular pairs: v_o, g and g' against v_i in three stacked axes sharing v_i in degrees
(the layout of seed Fig. 1.30), and both centrodes placed at the centre distance E.
Circular pairs: the line of action between the base circles, the tip circles cutting it
(approach and recess, the pair's own figures, as the report prints them: cut where the
mate's involute starts, the tips' further reach dotted), and the pitch point (seed Fig. 1.18). Files are named
`<train>-<pair>-<kind>.svg|png`. matplotlib (Agg) is imported by the command
(gearlang.commands.plot), which hands its pyplot in.
"""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path
from typing import Any

import numpy

from gearlang.atomic import write_with


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def file_stem(train: str, pair: str, kind: str) -> str:
    """`<train>-<pair>-<kind>`, the pair written `a--b`."""
    return f"{_safe(train)}-{_safe(pair)}-{kind}"


def _save(fig: Any, folder: Path, stem: str, formats: tuple[str, ...]) -> list[Path]:
    written = []
    for fmt in formats:
        path = folder / f"{stem}.{fmt}"
        write_with(path, partial(fig.savefig, format=fmt, dpi=150, bbox_inches="tight"))
        written.append(path)
    return written


def transmission_figure(plt: Any, train: str, result: Any) -> Any:
    """Fig. 1.30 layout: v_o, g, g' over v_i in degrees, one shared axis."""
    import sympy

    from gearlang.analysis.noncircular.centrodes import numpy_function

    c = result.centrodes
    turns = c.turns if c is not None else 1
    v = numpy.linspace(0.0, 2 * math.pi * turns, 721 * turns)
    g = numpy.broadcast_to(numpy.asarray(numpy_function(result.g)(v), dtype=float), v.shape)
    g1 = numpy.broadcast_to(numpy.asarray(numpy_function(result.derivatives[0])(v),
                                          dtype=float), v.shape)
    v_o = numpy.concatenate([[0.0], numpy.cumsum((g[1:] + g[:-1]) / 2 * numpy.diff(v))])
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7.5))
    deg = numpy.degrees(v)
    axes[0].plot(deg, numpy.degrees(v_o), color="tab:blue", label="noncircular")
    mean = result.integral.value / (2 * math.pi) if result.integral else 1.0
    axes[0].plot(deg, numpy.degrees(mean * v), color="0.6", linestyle="--", label=f"circular, g = {mean:.4g}")
    axes[0].set_ylabel("v_o (deg)")
    axes[0].set_title("output angle, kinematic velocity g and acceleration g' (seed Fig. 1.30)", fontsize=9)
    axes[0].legend(loc="upper left", fontsize=8)
    axes[1].plot(deg, g, color="tab:green")
    axes[1].axhline(mean, color="0.6", linestyle="--")
    axes[1].set_ylabel("g = dv_o/dv_i")
    axes[2].plot(deg, g1, color="tab:red")
    axes[2].axhline(0.0, color="0.6", linestyle="--")
    axes[2].set_ylabel("g' (1/rad)")
    axes[2].set_xlabel("input angle v_i (deg)")
    axes[2].set_xlim(0, 360 * turns)
    axes[2].set_xticks(numpy.arange(0, 360 * turns + 1, 90 if turns == 1 else 180))
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"train `{train}`, pair `{result.name}`: g(v) = {sympy.sstr(result.g)}", fontsize=10)
    return fig


def centrode_figure(plt: Any, train: str, result: Any) -> Any:
    """Both pitch curves at the v = 0 pose: input about the origin, output about (E, 0)."""
    c = result.centrodes
    f = 1.0 if c.unit_e else 1000.0
    unit = "E" if c.unit_e else "mm"
    e = c.center_distance * f
    xi, yi = c.points_in()
    xo, yo = c.points_out()
    ox = e   # the output's axis where the spec puts it (a ring's too: its curve reaches round)
    fig, ax = plt.subplots(figsize=(7.5, 6))
    ax.plot(numpy.append(xi, xi[0]) * f, numpy.append(yi, yi[0]) * f, color="tab:blue",
            label=f"`{result.a}` (input) centrode")
    ax.plot(ox + xo * f, yo * f, color="tab:orange", label=f"`{result.b}` (output) centrode")
    ax.plot([0, ox], [0, 0], color="0.5", linestyle=":", linewidth=1)
    ax.plot([0], [0], marker="+", color="tab:blue", markersize=12)
    ax.plot([ox], [0], marker="+", color="tab:orange", markersize=12)
    r0 = float(c.radius_in[0]) * f * (-1 if c.internal and float(c.g[0]) < 1 else 1)
    ax.plot([r0], [0], marker="o", color="black", markersize=4, label="pitch point at v = 0")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"x ({unit})")
    ax.set_ylabel(f"y ({unit})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    title = f"train `{train}`, pair `{result.name}`: centrodes at E = {e:.4g} {unit}"
    integral = getattr(result, "integral", None)
    needed = int(integral.ratio.q) if integral is not None and integral.rational and integral.ratio.is_Rational else 1
    if needed > c.turns:   # the output closes after more input turns than are drawn
        title += f"\n(the output's curve closes after {needed} input turns; {c.turns} are drawn)"
    ax.set_title(title, fontsize=10)
    return fig


def line_of_action_figure(plt: Any, train: str, pair: Any) -> Any | None:
    """Base, pitch and tip circles, the line of action, approach and recess (Fig. 1.18)."""
    from gearlang.model import MeshKind

    spatial = pair.kind in (MeshKind.BEVEL, MeshKind.CROSSED)
    if not spatial and (pair.kind not in (MeshKind.EXTERNAL, MeshKind.INTERNAL, MeshKind.RACK)
                        or not pair.tooth):
        return None
    parts, reach = pair.contact_lengths(), pair.tip_reach()   # the report's own figures
    alpha = pair.data.get("alpha_op")
    if parts is None or reach is None or alpha is None or (spatial and "equivalent" not in pair.data):
        return None
    g1, g2 = pair.data["gear1"], pair.data["gear2"]
    s1, s2 = ("a", "b") if g1 == pair.a else ("b", "a")
    mm = 1000.0
    a = float(alpha)
    u = numpy.array([math.sin(a), math.cos(a)])
    circles = _circles_of(pair, s1, s2)
    e = circles["center_distance"] * mm
    rw1 = circles["pitch"][0] * mm
    p = numpy.array([rw1, 0.0])
    part1, part2 = parts[0] * mm, parts[1] * mm
    reach1, reach2 = reach[0] * mm, reach[1] * mm
    rb1 = circles["base"][0] * mm
    t1_point = p - rw1 * math.sin(a) * u
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12, 5.5))
    theta = numpy.linspace(0, 2 * math.pi, 721)

    def circle(axis, centre, radius, **kw):
        axis.plot(centre[0] + radius * numpy.cos(theta), centre[1] + radius * numpy.sin(theta), **kw)

    o1 = numpy.array([0.0, 0.0])
    internal = pair.kind is MeshKind.INTERNAL
    o2 = numpy.array([-e if internal else e, 0.0])
    for axis in (ax, zoom):
        circle(axis, o1, rb1, color="tab:blue", linestyle="--", linewidth=1, label=f"base `{g1}`")
        circle(axis, o1, circles["tip"][0] * mm, color="tab:blue", linewidth=1.2,
               label=f"tip `{g1}`")
        circle(axis, o1, rw1, color="tab:blue", linestyle=":", linewidth=1, label=f"pitch `{g1}`")
        if pair.kind is MeshKind.RACK:
            h = pair.value("center_distance") * mm
            addendum = reach2 * math.sin(a)
            for x, style, label in ((rw1, ":", "rack pitch line"), (h, "-.", "rack reference line"),
                                    (rw1 - addendum, "-", "rack tip line")):
                axis.axvline(x, color="tab:orange", linestyle=style, linewidth=1, label=label)
            t2_point = p + 3 * part1 * u
        else:
            rb2 = circles["base"][1] * mm
            rw2 = circles["pitch"][1] * mm
            circle(axis, o2, rb2, color="tab:orange", linestyle="--", linewidth=1, label=f"base `{g2}`")
            circle(axis, o2, circles["tip"][1] * mm, color="tab:orange", linewidth=1.2,
                   label=f"tip `{g2}`")
            circle(axis, o2, rw2, color="tab:orange", linestyle=":", linewidth=1, label=f"pitch `{g2}`")
            t2_point = (p - rw2 * math.sin(a) * u) if internal else (p + rw2 * math.sin(a) * u)
        start, end = p - part2 * u, p + part1 * u
        along = [float(numpy.dot(q - p, u)) for q in (t1_point, t2_point, start, end)]
        for length, reached, side, colour in ((part2, reach2, -1, "tab:green"),
                                              (part1, reach1, 1, "tab:red")):
            if reached > length + 1e-9:   # the tip runs on past the mate's involute start
                q0, q1 = p + side * length * u, p + side * reached * u
                axis.plot([q0[0], q1[0]], [q0[1], q1[1]], color=colour, linewidth=1.5,
                          linestyle=":", label=f"tip reach past the involute ({reached - length:.3g} mm)")
        ends = numpy.array([p + min(along) * u, p + max(along) * u])
        axis.plot(ends[:, 0], ends[:, 1], color="0.4", linewidth=1, label="line of action")
        axis.plot([start[0], p[0]], [start[1], p[1]], color="tab:green", linewidth=3,
                  label=f"approach ({part2:.3g} mm)")
        axis.plot([p[0], end[0]], [p[1], end[1]], color="tab:red", linewidth=3,
                  label=f"recess ({part1:.3g} mm)")
        axis.plot([p[0]], [p[1]], marker="o", color="black", markersize=5, label="pitch point")
        axis.plot([t1_point[0]], [t1_point[1]], marker="x", color="tab:blue", label=f"T `{g1}`")
        axis.plot([t2_point[0]], [t2_point[1]], marker="x", color="tab:orange")
        axis.set_aspect("equal", adjustable="datalim")
        axis.set_xlabel("x (mm)")
        axis.set_ylabel("y (mm)")
        axis.grid(True, alpha=0.3)
    span = max(part1 + part2, circles["module"] * mm * 4)
    zoom.set_xlim(p[0] - 1.2 * span, p[0] + 1.2 * span)
    zoom.set_ylim(-1.2 * span, 1.2 * span)
    zoom.set_title("contact zone", fontsize=9)
    zoom.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize=8)
    ratio = pair.value("contact_ratio_transverse")
    if spatial:
        ax.set_title(f"equivalent spur pair: {pair.data['equivalent']['label']}", fontsize=9)
    fig.suptitle(f"train `{train}`, pair `{pair.name}`: line of action, alpha_w = {math.degrees(a):.4g} deg, "
                 f"transverse contact ratio {ratio:.4g}" if ratio else f"train `{train}`, pair `{pair.name}`", fontsize=10)
    return fig


def _circles_of(pair: Any, s1: str, s2: str) -> dict[str, Any]:
    """Radii (m) of the pair as drawn: its own circles, or for bevel and crossed meshes
    those of the equivalent spur pair (Tredgold's back cones, or the normal section)."""
    eq = pair.data.get("equivalent")
    if pair.kind.value in ("bevel", "crossed") and eq:
        return {"center_distance": eq["center_distance"], "pitch": eq["pitch_radius"],
                "base": eq["base_radius"], "tip": eq["tip_radius"], "module": eq["module"]}

    def pitch(side: str) -> float:
        return pair.value(f"operating_pitch_radius_{side}") or pair.value(f"pitch_radius_{side}")

    return {"center_distance": pair.value("center_distance") or 0.0,
            "pitch": (pitch(s1), pitch(s2) if pair.kind.value != "rack" else None),
            "base": (pair.value(f"base_radius_{s1}"), pair.value(f"base_radius_{s2}")),
            "tip": (pair.value(f"tip_radius_{s1}"), pair.value(f"tip_radius_{s2}")),
            "module": pair.value("module_normal")}


def plot_train(plt: Any, train: Any, folder: Path, formats: tuple[str, ...]) -> list[Path]:
    """Every figure of one train; returns the files written."""
    from gearlang.analysis.noncircular.transmission import analyze_noncircular
    from gearlang.analysis.geometry.pairs import analyze_pairs

    written: list[Path] = []
    results, _ = analyze_noncircular(train, None)
    for result in results:
        fig = transmission_figure(plt, train.name, result)
        written += _save(fig, folder, file_stem(train.name, result.name, "transmission"), formats)
        plt.close(fig)
        if result.centrodes is not None:
            fig = centrode_figure(plt, train.name, result)
            written += _save(fig, folder, file_stem(train.name, result.name, "centrodes"), formats)
            plt.close(fig)
    pairs, _ = analyze_pairs(train, None)
    for pair in pairs:
        fig = line_of_action_figure(plt, train.name, pair)
        if fig is not None:
            written += _save(fig, folder, file_stem(train.name, pair.name, "line-of-action"), formats)
            plt.close(fig)
    return written
