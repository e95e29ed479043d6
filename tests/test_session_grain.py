"""The warm session's finer grain (issue 12, item 2): after a value edit the analysis makes
again only what the edit changed, and every answer is a cold analysis' (compared in full).

- the stage keys: one walk of the train per set of fields a stage leaves out (the
  kinematics and the circulating power leave out the same, so they share one);
- the pair geometry remembers each tooth's figures by content (the form circle, the
  undercut, the fewest teeth, the path of contact): a face-width edit changes no tooth, so
  none of them is worked out again (counted by sympy's square roots, which each of them
  takes).
"""

from __future__ import annotations

import pytest
import sympy

import gearlang
import gearlang.session
from gearlang import Session
from gearlang.report import report

PAIR = """import std.tooth_systems.iso53

train reducer {
    tooth_system iso53
    module       2mm
    face_width   20mm
    ground   frame
    gear     pinion (teeth = 19)
    gear     wheel  (teeth = 53)
    revolute pinion, wheel -> frame
    mesh     pinion -- wheel
    analyze { input pinion  output wheel }
    require ratio(pinion -> wheel) == -19/53
}
"""


def _same_as_cold(result: gearlang.AnalysisResult, text: str) -> None:
    cold = gearlang.analyze(text)
    assert [d.to_json() for d in result.diagnostics] == [d.to_json() for d in cold.diagnostics]
    for fmt in ("json", "text"):
        assert report(result, fmt) == report(cold, fmt), fmt


def test_a_face_width_edit_walks_the_train_once_per_key_and_keeps_every_tooth(
        monkeypatch: pytest.MonkeyPatch) -> None:
    text = PAIR
    session = Session()
    session.analyze(text)
    walks: list[frozenset] = []
    roots: list[object] = []
    real_shape, real_sqrt = gearlang.session.shape, sympy.sqrt
    monkeypatch.setattr(gearlang.session, "shape",
                        lambda obj, omit=frozenset(): walks.append(omit) or real_shape(obj, omit))
    monkeypatch.setattr(sympy, "sqrt", lambda *a, **k: roots.append(a) or real_sqrt(*a, **k))
    edited = text.replace("face_width   20mm", "face_width   21mm")
    result = session.analyze(edited)
    monkeypatch.setattr(sympy, "sqrt", real_sqrt)
    # the model's content key, the kinematics' (shared with the circulating power), the constraints'
    assert walks == [frozenset(), gearlang.session.KINEMATICS_IGNORE,
                     gearlang.session.HOOK_IGNORE["constraints"]]
    assert roots == []   # no form circle, path of contact or start of active profile again
    _same_as_cold(result, edited)
