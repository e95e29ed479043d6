"""Fuzz: random sentences of grammar/gearlang.lark itself (hypothesis.extra.lark).

The sentences follow the grammar's rules but not its whitespace (tokens may run together,
comments and odd unicode appear between them), so they reach every statement form the
grammar has, including those no generator in generators.py writes.
"""

from __future__ import annotations

from hypothesis import given

from tests.fuzz.generators import grammar_sentences
from tests.fuzz.harness import assert_ok, fuzz_settings, run_case


@fuzz_settings(ci=60)    # about 0.1 s per case: hypothesis.extra.lark draws slowly
@given(grammar_sentences())
def test_grammar_sentences(text: str) -> None:
    assert_ok(run_case(text), text)
