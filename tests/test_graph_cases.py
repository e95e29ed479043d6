"""Carrier cases of gearlang/analysis/kinematics/graph.py that tests/test_graph.py leaves
out: gears held by joins to the ground, a gear pinned on the gear it meshes with (either
order), unequal planet arrays, and axes that reach no ground (a floating carrier, a
bearing loop). The carrier is the transfer vertex (seed §1.4): the body in which both
axes of the mesh are fixed; each expected one is read off the joints by hand."""

from __future__ import annotations

import pytest

from gearlang.analysis.kinematics.graph import build_graph
from gearlang.frontend import compile_text


def spec(body: str) -> str:
    return "train t {\n    module 1mm\n    ground frame\n" + body + "\n}\n"


def carriers(body: str) -> dict[str, str | None]:
    compilation = compile_text(spec(body))
    assert not compilation.diagnostics.has_errors, [d.code for d in compilation.diagnostics]
    graph = build_graph(compilation.model.trains[0])
    assert graph.diagnostics == []
    return {edge.name: edge.carrier for edge in graph.meshes}


@pytest.mark.parametrize("body, expected", [
    # both gears welded to the ground: both axes are fixed in it
    ("    gear a (teeth = 20)\n    gear b (teeth = 30)\n    join a, frame\n    join b, frame\n"
     "    mesh a -- b", {"a--b": "frame"}),
    # b turns on a: b's axis is fixed in a, and a's own axis is trivially fixed in a
    ("    gear a (teeth = 20)\n    gear b (teeth = 30)\n    revolute a -> frame\n"
     "    revolute b -> a\n    mesh a -- b", {"a--b": "a"}),
    ("    gear a (teeth = 20)\n    gear b (teeth = 30)\n    revolute a -> frame\n"
     "    revolute b -> a\n    mesh b -- a", {"b--a": "a"}),
    # 3 copies of a and 2 of b on one carrier: paired as far as the shorter array goes
    ("    gear a (teeth = 20) x 3\n    gear b (teeth = 30) x 2\n    carrier c\n"
     "    revolute c -> frame\n    revolute a, b -> c\n    mesh a -- b",
     {"a[1]--b[1]": "c", "a[2]--b[2]": "c"}),
])
def test_the_carrier_is_the_body_holding_both_axes(body: str, expected: dict[str, str]) -> None:
    assert carriers(body) == expected


@pytest.mark.parametrize("joints, label", [
    ("    revolute a -> frame\n    revolute b -> c", "`b` turns on `c`"),                 # c floats
    ("    revolute a -> frame\n    revolute b -> c\n    revolute c -> b", "`b` turns on `c`"),  # a loop
])
def test_an_axis_that_reaches_no_ground_has_no_carrier(joints: str, label: str) -> None:
    # b's axis is fixed in c, but c never reaches the ground a turns in: no body holds both
    body = "    gear a (teeth = 20)\n    gear b (teeth = 30)\n    carrier c\n" + joints + "\n    mesh a -- b"
    text = spec(body)
    compilation = compile_text(text)
    errors = [d for d in compilation.diagnostics if d.severity.value == "error"]
    mesh_line = text.splitlines().index("    mesh a -- b") + 1
    assert [(d.code, d.span.line, d.span.column) for d in errors] == [("mesh-without-carrier", mesh_line, 5)]
    # the graph room, given the model anyway (a library user's analyze_model), agrees: no
    # carrier, and it says where b turns
    graph = build_graph(compilation.model.trains[0])
    assert [edge.carrier for edge in graph.meshes] == [None]
    (found,) = graph.diagnostics
    assert (found.code, found.span.line, found.span.column) == ("mesh-without-carrier", mesh_line, 5)
    assert [l.message for l in found.labels] == ["`a` turns on `frame`", label]
