"""Whole-number answers are never asked to decimal places (issue 21, "Statements that give
the key's answer"): texel indices, cube faces, mip levels, counts.

Which components are whole numbers is read from the answer's spec
(:meth:`cgtutor.kinds.base.Expected.is_whole`: an integer key, a multiple choice, a component
format ``whole``, ``index`` or a kind's words), and held to what the keys are: a component
that is a whole number in every variant is marked so. No statement's answer format, no
feedback on a wrong whole number and no learning platform's answer format asks such a
component to decimal places; the other components keep their precision.
"""

from __future__ import annotations

import random
import re
from fractions import Fraction

import pytest

from cgtutor.kinds import get_kind, kind_names
from cgtutor.kinds.base import Expected
from cgtutor.outputs.lms import lms_answer_format

SEEDS = range(30)
DECIMALS = re.compile(r"Nachkommastelle|decimal place")
WHOLE_WORDS = {"de": "ganze Zahl", "en": "whole number"}


def numeric_whole(exp: Expected, i: int) -> bool:
    """A whole number written as a number (not a word such as a cube face)."""
    fmts = exp.formats or ()
    fmt = fmts[i] if i < len(fmts) else "number"
    return exp.is_whole(i) and (fmt in ("whole", "index") or (exp.integer and fmt == "number"))


def variants(name: str):
    kind = get_kind(name)
    for seed in SEEDS:
        yield seed, kind.generate(random.Random(seed))


@pytest.mark.parametrize("name", kind_names())
def test_the_spec_marks_every_always_whole_component(name):
    """A component with a decimal precision whose key is a whole number in every variant of
    the same shape (the same labels) is a level, an index or a count: the spec marks it."""
    kind = get_kind(name)
    seen: dict[tuple[str, ...], list[Expected]] = {}
    for _, p in variants(name):
        exp = kind.expected(p)
        seen.setdefault(exp.labels, []).append(exp)
    for labels, exps in seen.items():
        if len(exps) < 5 or exps[0].tolerance.describe("en") == "exactly":
            continue
        for i, label in enumerate(labels):
            always = all(Fraction(e.values[i]).denominator == 1 for e in exps)
            if always:
                assert all(e.is_whole(i) for e in exps), (name, label)


@pytest.mark.parametrize("name", kind_names())
def test_statements_ask_whole_numbers_as_whole_numbers(name):
    kind = get_kind(name)
    for seed, p in variants(name):
        exp = kind.expected(p)
        n = len(exp.values)
        whole = [exp.is_whole(i) for i in range(n)]
        for lang in ("de", "en"):
            fmt = kind.statement(p, lang).answer_format
            if all(whole):
                assert not DECIMALS.search(fmt), (name, seed, lang, fmt)
            elif any(numeric_whole(exp, i) for i in range(n)):
                # mixed: the precision is said, and which values are whole numbers
                assert DECIMALS.search(fmt) or "exakt" in fmt or "exact" in fmt, (name, seed, fmt)
                assert WHOLE_WORDS[lang] in fmt, (name, seed, lang, fmt)


@pytest.mark.parametrize("name", kind_names())
def test_feedback_on_a_wrong_whole_number_names_no_decimal_places(name):
    """An answer with one whole-number component off by one (the rest the key's) is told
    what is wrong without "to 2 decimal places"."""
    kind = get_kind(name)
    tried = 0
    for seed, p in variants(name):
        exp = kind.expected(p)
        idx = [i for i in range(len(exp.values)) if numeric_whole(exp, i)]
        if not idx or exp.choices is not None:
            continue
        values = list(exp.values)
        values[idx[-1]] = Fraction(values[idx[-1]]) + 2
        for lang in ("de", "en"):
            res = kind.check(p, exp.text_for(values, lang), lang)
            if res.correct:
                continue
            tried += 1
            assert not DECIMALS.search(res.feedback), (name, seed, lang, res.feedback)
    asked = [
        i for _, p in variants(name) for i in range(len(kind.expected(p).values))
        if kind.expected(p).choices is None and numeric_whole(kind.expected(p), i)
    ]  # fmt: skip
    if asked:
        assert tried, name


@pytest.mark.parametrize("name", kind_names())
def test_steps_feedback_on_whole_numbers(name):
    """The tutor's steps: a wrong level or index is not asked to decimal places either."""
    kind = get_kind(name)
    for seed, p in list(variants(name))[:8]:
        for st in kind.steps(p):
            exp = st.expected
            idx = [i for i in range(len(exp.values)) if numeric_whole(exp, i)]
            if not idx or exp.choices is not None:
                continue
            values = list(st.key)
            values[idx[0]] = Fraction(values[idx[0]]) + 3
            for lang in ("de", "en"):
                res = kind.check_step(p, st.name, exp.text_for(values, lang), lang)
                assert not DECIMALS.search(res.feedback), (name, seed, st.name, res.feedback)


@pytest.mark.parametrize("name", kind_names())
def test_learning_platform_format_asks_whole_numbers_as_whole(name):
    kind = get_kind(name)
    for seed, p in list(variants(name))[:10]:
        exp = kind.expected(p)
        if exp.choices is not None:
            continue
        n = len(exp.values)
        for lang in ("de", "en"):
            text = lms_answer_format(exp, lang, kind.statement(p, lang).answer_format)
            if all(exp.is_whole(i) for i in range(n)):
                assert not DECIMALS.search(text), (name, seed, text)
            elif any(numeric_whole(exp, i) for i in range(n)):
                assert WHOLE_WORDS[lang] in text, (name, seed, text)


def test_lod_levels_by_hand():
    """lod: ρ = 5.12, λ = log₂ 5.12 ≈ 2.36, d = 2, d₁ = 2, d₂ = 3: the levels are written and
    asked as whole numbers, ρ, λ and w to 2 places (1024 texels on 200 pixels)."""
    kind = get_kind("lod")
    p = kind.validate({"texture": [1024, 1024], "quad": [200, 200]})
    exp = kind.expected(p)
    assert [exp.is_whole(i) for i in range(6)] == [False, False, True, True, True, False]
    assert exp.canonical("en").split(", ")[2:5] == ["2", "2", "3"]
    fmt = kind.statement(p, "en").answer_format
    assert "to 2 decimal places" in fmt and "the levels d, d₁, d₂ as whole numbers" in fmt
    res = kind.check(p, "5.12, 2.36, 3, 2, 3, 0.36", "en")
    assert "decimal place" not in res.feedback and "whole number" in res.feedback
    lms = lms_answer_format(exp, "de")
    assert "auf 2 Nachkommastellen" in lms
    assert "d (MIPMAP_NEAREST), d1 (MIPMAP_LINEAR), d2 (MIPMAP_LINEAR) als ganze Zahlen" in lms
    assert "d (MIPMAP_NEAREST) as a whole number" in lms_answer_format(
        exp.__class__(
            values=exp.values[2:4],
            labels=exp.labels[2:4],
            tolerance=exp.tolerance,
            formats=("whole", "number"),
        ),  # fmt: skip
        "en",
    )


def test_no_plural_after_one():
    """Plurals such as "(1 steps)": a count of one takes the singular."""
    from cgtutor.kinds.base import counted

    assert counted(1, "Zeile", "Zeilen") == "1 Zeile"
    assert counted(2, "row", "rows") == "2 rows"
    tm = get_kind("texture-mapping")
    p = tm.validate({"texture": [["red", "green"]], "uv": [[0, 0], [1, 0], [1, 1], [0, 1]],
                     "wrap": "GL_REPEAT", "question": "draw", "size": [1, 1]})  # fmt: skip
    for lang in ("de", "en"):
        st = tm.statement(p, lang)
        both = st.text + " " + st.answer_format
        assert not re.search(r"\b1 (Zeilen|Spalten|Farbnamen|rows|columns|colour names)\b", both)
    wrap = get_kind("wrap")
    p = wrap.validate({"width": 1, "coords": [0.5]})
    assert "1 texel wide" in wrap.statement(p, "en").text
