"""A user's script, type-checked by tests/test_notebook.py with `mypy --strict`: the public
API's results must come out as gearlang's own classes, never `Any`."""

from __future__ import annotations

from typing import reveal_type

import gearlang

result = gearlang.analyze("examples/seed/planetary.gear")
reveal_type(result)
train = result.train("egt")
reveal_type(train)
ratio = result.ratio("sun", "arm", held=["annulus"])
reveal_type(ratio)
model = gearlang.load("examples/seed/planetary.gear")
reveal_type(model)
reveal_type(model.trains[0])
compilation = gearlang.compile("examples/seed/planetary.gear")
reveal_type(compilation)
reveal_type(compilation.model)
reveal_type(ratio.i)   # a sympy value (Any to mypy, sympy being untyped) or None
if ratio.i is not None:
    reveal_type(ratio.i)   # checked: an unresolvable alias made this branch unreachable to mypy


def reduction(path: str) -> str:
    """What the user writes: the reduction i of the first ratio, as text."""
    found: gearlang.AnalysisResult = gearlang.analyze(path)
    first: gearlang.Ratio = found.train().ratios[0]
    return str(first.i)
