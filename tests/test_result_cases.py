"""The result objects of gearlang/analysis/result.py as a library user meets them: each
ratio's setting, repr and summary, the lookup of a train by name, and the result of a
spec with errors. The ratios are the examples' own hand derivations: the planetary's
g = N_s/(N_s + N_r) = 30/102 = 5/17 with the ring held (examples/seed/planetary.gear), the
Simpson box's 12/29, 12/17, 1 and -5/12 (examples/simpson_3speed.gear, lines 8-12)."""

from __future__ import annotations

from pathlib import Path

import pytest
import sympy

from gearlang.analysis.api import analyze

ROOT = Path(__file__).resolve().parent.parent
R = sympy.Rational


@pytest.fixture(scope="module")
def planetary():
    return analyze(ROOT / "examples" / "seed" / "planetary.gear")


def test_the_planetary_reads_as_its_derivation(planetary) -> None:
    train = planetary.train()
    (ratio,) = train.all_ratios()
    assert (ratio.g, ratio.i) == (R(5, 17), R(17, 5))
    assert ratio.setting == "sun -> arm, held annulus"
    assert repr(ratio) == "<Ratio sun -> arm, held annulus: g = 5/17, i = 17/5>"
    assert train.summary() == "egt: mobility 2, 1 ratio"
    assert repr(planetary) == "<AnalysisResult planetary.gear: 1 train; egt: mobility 2, 1 ratio>"
    assert planetary.train("egt") is train
    assert planetary.ratio("sun", "arm", held=["annulus"]).g == R(5, 17)


def test_an_unknown_train_is_a_key_error(planetary) -> None:
    with pytest.raises(KeyError, match="nope"):
        planetary.train("nope")


def test_a_result_with_errors_has_no_trains() -> None:
    result = analyze("train t { ground frame\n gear a (teeth = 0mm) }\n")
    assert result.trains == [] and result.has_errors
    assert repr(result) == "<AnalysisResult <string>: 1 error>"
    with pytest.raises(KeyError, match="no trains were analysed"):
        result.train()


def test_each_state_names_its_setting() -> None:
    train = analyze(ROOT / "examples" / "simpson_3speed.gear").train()
    assert {r.setting: r.g for r in train.all_ratios()} == {
        "input -> output in first": R(12, 29), "input -> output in second": R(12, 17),
        "input -> output in third": 1, "input -> output in reverse": R(-5, 12)}
