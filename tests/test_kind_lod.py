"""Tests of the exercise kind ``lod`` (docs/conventions.md §6: λ = log2 ρ, ρ the larger footprint;
OpenGL 4.6 §8.14.3 for the levels). Expected values are worked by hand below, λ with sympy."""

from __future__ import annotations

import math
import os
from fractions import Fraction

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict, distinct_misconceptions
from cgtutor.kinds.texturing.lod import GEN_FRACTION_MARGIN, KIND
from cgtutor.math import mipmap as mm
from cgtutor.sheets.sheet import generate

#: The generator's shares over these seeds (the full depth: 1,000; the quick depth: 250, the
#: same bounds).
GEN_SEEDS = range(1000 if os.environ.get("CGTUTOR_TEST_DEPTH") == "full" else 250)

# 256×256 texels on 100×192 pixels, coordinates up to (2, 3):
#   ∂u/∂x = 256·2/100 = 512/100 = 128/25 = 5.12,  ∂v/∂y = 256·3/192 = 768/192 = 4
#   ρ = max(5.12, 4) = 128/25;  λ = log2(5.12) = 2.3561…  (2² = 4 ≤ 5.12 < 8 = 2³)
#   NEAREST: ⌈2.356 + ½⌉ − 1 = ⌈2.856⌉ − 1 = 2;  LINEAR: levels 2 and 3, w = 0.3561…
EXAMPLE = {"texture": [256, 256], "quad": [100, 192], "repeat": [2, 3]}

#: λ and the LINEAR weight of the key against sympy's 30-digit log2 rounded once: the key's
#: float log2 is within an ulp or two; 1e-14 is ≈ 20 ulps at λ ≈ 2.4.
LAMBDA_ABS = 1e-14
#: The key's exact ρ against mipmap.scale_factor on the float derivatives (each rounded once,
#: then a maximum): a few ulps.
RHO_REL = 1e-15
#: λ and the weight from the exact ρ against math.log2 of the float ρ: log2 turns ρ's relative
#: error δ into an absolute error δ/ln 2 of λ (a few 1e-16); 1e-12 is loose on purpose, since
#: the level decisions next to it are compared exactly.
LAMBDA_FLOAT_ABS = 1e-12


def _lam(num: int, den: int) -> float:
    return float(sympy.log(sympy.Rational(num, den), 2).evalf(30))


def test_example_by_hand():
    exp = KIND.expected(KIND.validate(EXAMPLE))
    rho, lam, d, d1, d2, w = exp.values
    assert rho == Fraction(128, 25)
    assert lam == pytest.approx(_lam(128, 25), abs=LAMBDA_ABS)
    assert (d, d1, d2) == (2, 2, 3)
    assert w == pytest.approx(_lam(128, 25) - 2, abs=LAMBDA_ABS)
    # the levels are whole numbers (never written to decimal places), ρ, λ, w to 2 places
    assert exp.canonical("de") == "5,12; 2,36; 2; 2; 3; 0,36"
    for text in ("5,12; 2,36; 2; 2; 3; 0,36", "128/25, 2.36, 2, 2, 3, 0.36"):
        lang = "de" if ";" in text else "en"
        assert KIND.check(EXAMPLE, text, lang).verdict is Verdict.CORRECT, text


@pytest.mark.parametrize(
    ("params", "key"),
    [
        # ρ = 256/64 = 4 exactly: λ = 2, NEAREST ⌈2.5⌉ − 1 = 2, LINEAR levels 2 and 3, w = 0
        ({"texture": [256, 256], "quad": [64, 64]}, (4, 2, 2, 2, 3, 0)),
        # magnification: ρ = 64/256 = 1/4, λ = −2: the base level only
        ({"texture": [64, 64], "quad": [256, 256]}, (Fraction(1, 4), -2, 0, 0, 0, 0)),
        # ρ = 16·4/1 = 64 (λ = 6) beyond the last level q = log2 16 = 4: level 4, no blend
        ({"texture": [16, 16], "quad": [1, 1], "repeat": [4, 4]}, (64, 6, 4, 4, 4, 0)),
        # ρ = 4/3, λ = 0.415 ≤ ½: NEAREST takes level 0; LINEAR blends 0 and 1 by 0.415
        ({"texture": [4, 4], "quad": [3, 3]}, (Fraction(4, 3), _lam(4, 3), 0, 0, 1, _lam(4, 3))),
        # non-square texture 512×128 on 64×64: ρ = max(8, 2) = 8, q = 9
        ({"texture": [512, 128], "quad": [64, 64]}, (8, 3, 3, 3, 4, 0)),
    ],
)
def test_boundaries_by_hand(params, key):
    exp = KIND.expected(KIND.validate(params))
    assert exp.values[0] == key[0] and exp.values[2:5] == key[2:5]
    assert exp.values[1] == pytest.approx(key[1], abs=LAMBDA_ABS)
    assert exp.values[5] == pytest.approx(key[5], abs=LAMBDA_ABS)


@settings(max_examples=300, deadline=None)
@given(
    st.sampled_from([1, 2, 4, 16, 64, 256, 1024, 8192]),
    st.sampled_from([1, 2, 8, 128, 4096]),
    st.integers(1, 8192),
    st.integers(1, 8192),
    st.fractions(min_value=Fraction(1, 64), max_value=1024, max_denominator=64),
    st.fractions(min_value=Fraction(1, 64), max_value=1024, max_denominator=64),
)
def test_levels_agree_with_select_mip_and_scale_factor(w, h, px, py, s, t):
    params = KIND.validate({"texture": [w, h], "quad": [px, py], "repeat": [str(s), str(t)]})
    rho, lam, d, d1, d2, weight = KIND.expected(params).values
    rho_f = mm.scale_factor(float(w * s / px), 0.0, 0.0, float(h * t / py))
    assert float(rho) == pytest.approx(rho_f, rel=RHO_REL)
    q = mm.level_count(w, h) - 1
    lam_f = math.log2(rho_f)
    assert lam == pytest.approx(lam_f, abs=LAMBDA_FLOAT_ABS)
    near = mm.select_mip(lam_f, q + 1, "nearest")
    lin = mm.select_mip(lam_f, q + 1, "linear")
    assert d == near.level0
    assert (d1, d2) == (lin.level0, lin.level1)
    assert weight == pytest.approx(lin.weight, abs=LAMBDA_FLOAT_ABS)


def test_misconceptions_are_the_mistakes():
    codes = {m.code: m.values for m in KIND.misconceptions(KIND.validate(EXAMPLE))}
    # pixels per texel: ρ' = 25/128, λ' = −2.356 → magnification, level 0
    assert codes["rho-inverted"][0] == Fraction(25, 128) and codes["rho-inverted"][2:5] == (0, 0, 0)
    # the texture once, not 2 × 3 times: ρ' = max(256/100, 256/192) = 2.56
    assert codes["repeat-ignored"][0] == Fraction(64, 25)
    # the smaller footprint: ρ' = 4, λ' = 2
    assert codes["min-footprint"][:2] == (4, 2)
    # the weight of the finer level: 1 − 0.356
    assert codes["weight-reversed"][5] == pytest.approx(1 - (_lam(128, 25) - 2), abs=LAMBDA_ABS)
    # λ taken as ρ itself (5.12): NEAREST ⌈5.62⌉ − 1 = 5, LINEAR levels 5 and 6, w = 0.12
    assert codes["lambda-not-log"][1:5] == (5.12, 5, 5, 6)
    # λ's fraction 0.356 < ½: truncating gives the same NEAREST level, so it is not offered
    assert "nearest-truncated" not in codes
    res = KIND.check(EXAMPLE, "2,56; 1,36; 1; 1; 2; 0,36", "de")
    assert res.code == "repeat-ignored" and res.verdict is Verdict.PARTIAL


# The answer's parts: ρ | λ | d | d1 d2 | w.
MISTAKE, FT, OK = "mistake", "follow-through", "correct"


@pytest.mark.parametrize(
    ("code", "basis", "score"),
    [
        # ρ' = 25/128: ρ and everything after it changed (λ' ≤ 0: levels 0, 0, 0, w = 0)
        ("rho-inverted", (MISTAKE,) * 6, 0),
        # ρ right; λ' = 5.12: NEAREST ⌈5.62⌉ − 1 = 5, LINEAR 5 and 6, w = 5.12 − 5 = 0.12
        ("lambda-not-log", (OK, MISTAKE, MISTAKE, MISTAKE, MISTAKE, MISTAKE), 1 / 6),
        # ρ' = 2.56, λ' = 1.356: NEAREST 1, LINEAR 1 and 2; w = 0.356 is the key's own
        ("repeat-ignored", (MISTAKE, MISTAKE, MISTAKE, MISTAKE, MISTAKE, OK), 1 / 6),
        # ρ' = 4, λ' = 2: NEAREST ⌈2.5⌉ − 1 = 2, LINEAR 2 and 3 (= the key's), w = 0
        ("min-footprint", (MISTAKE, MISTAKE, OK, OK, OK, MISTAKE), 3 / 6),
        # only w changed: 1 − 0.356 = 0.644
        ("weight-reversed", (OK, OK, OK, OK, OK, MISTAKE), 5 / 6),
    ],
)
def test_each_mistake_scores_0_on_the_parts_it_changes(code, basis, score):
    """A named mistake scores 0 on every part whose value it changes (what follows from it
    included: the mistake is the student's, not a slip); parts it leaves as the key keep
    their credit. No component of this key is one a null answer gets right."""
    p = KIND.validate(EXAMPLE)
    exp = KIND.expected(p)
    (mis,) = [m for m in KIND.misconceptions(p) if m.code == code]
    res = KIND.check(p, exp.text_for(mis.values, "en"), "en")
    assert res.code == code
    assert res.verdict is (Verdict.PARTIAL if score else Verdict.INCORRECT)
    assert res.basis == basis
    assert res.score == pytest.approx(score)
    assert res.feedback == KIND.message(code, "en")


def test_nearest_truncated_costs_the_nearest_level_only():
    # the parameters below: key 6.4; 2.68; 3; 2; 3; 0.68 — truncating changes d alone: 5/6
    params = KIND.validate({"texture": [128, 128], "quad": [80, 192], "repeat": [4, 1]})
    res = KIND.check(params, "6,4; 2,68; 2; 2; 3; 0,68", "de")
    assert res.code == "nearest-truncated"
    assert res.basis == (OK, OK, MISTAKE, OK, OK, OK) and res.score == pytest.approx(5 / 6)


# The exercise lod@5 was before the generator changed: 256×256 texels on 80×100 pixels, (3, 2).
#   ∂u/∂x = 256·3/80 = 9.6, ∂v/∂y = 256·2/100 = 5.12: ρ = 9.6 = 48/5, λ = log2 9.6 = 3.263
#   NEAREST ⌈3.763⌉ − 1 = 3; LINEAR 3 and 4, w = 0.263. Key: 9,60; 3,26; 3; 3; 4; 0,26.
OLD_LOD_5 = {"texture": [256, 256], "quad": [80, 100], "repeat": [3, 2]}


def test_follow_through_after_a_wrong_rho():
    """The issue's answer 3.2; 1.68; 2; 1; 2; 0.68 is the named mistake repeat-ignored
    (ρ = 256/80 = 3.2 leaves out the repeat; λ = log2 3.2 = 1.678 → 1.68; NEAREST ⌈2.18⌉ − 1 =
    2; LINEAR 1 and 2; w = 0.68): a named mistake scores 0 on every part it changes, here all
    six. A wrong ρ that is no named mistake, with the rest computed correctly from it, keeps
    the five later parts: 5/6."""
    p = KIND.validate(OLD_LOD_5)
    exp = KIND.expected(p)
    assert exp.values[0] == Fraction(48, 5) and exp.values[2:5] == (3, 3, 4)
    assert exp.values[1] == pytest.approx(_lam(48, 5), abs=1e-14)
    res = KIND.check(p, "3.2; 1.68; 2; 1; 2; 0.68", "de")
    assert res.code == "repeat-ignored" and res.verdict is Verdict.INCORRECT
    assert res.score == 0 and res.basis == (MISTAKE,) * 6
    # a wrong ρ that no named mistake gives and far from the key (4 for 9.6, not a slip:
    # another variant's ρ, say): nothing follows from it (issue 21), λ = 2 … earn nothing
    other = KIND.check(p, "4; 2; 2; 2; 3; 0", "de")
    assert other.code is None and other.score == 0
    assert other.basis == ("wrong",) * 6
    # a slip in ρ (9 for 9.6, 6 % off): λ = log2 9 = 3.17, NEAREST ⌈3.67⌉ − 1 = 3, LINEAR 3
    # and 4 (the key's levels too), w = 0.17: λ and w follow, the levels are right: 5/6
    other = KIND.check(p, "9; 3.17; 3; 3; 4; 0.17", "de")
    assert other.code is None and other.score == pytest.approx(5 / 6)
    assert other.basis == ("wrong", FT, "correct", "correct", "correct", FT)
    assert "Als Folgefehler berücksichtigt" in other.feedback
    # a later part that does not follow from the student's own earlier values earns nothing:
    # λ = 1.68 gives NEAREST 2, not 1 (and the key's is 3)
    res = KIND.check(p, "3.2; 1.68; 1; 1; 2; 0.68", "en")
    assert res.code is None
    assert res.basis == ("wrong", FT, "wrong", FT, FT, FT) and res.score == pytest.approx(4 / 6)


def test_follow_through_takes_the_written_precision():
    # ρ' = 25/128 = 0.1953… written as 0.20 stands for 0.195 … 0.205; λ = −2.36 (from 0.1953)
    # follows from it, λ = −2.00 does not (log2 0.205 = −2.286)
    p = KIND.validate(EXAMPLE)
    want = KIND.follow_through(p, [Fraction(1, 5), Fraction(-236, 100), 0, 0, 0, 0])
    assert want[0] is None
    assert math.log2(0.195) - 1e-12 <= want[1] <= math.log2(0.205) + 1e-12
    assert KIND.expected(p).tolerance.accepts(Fraction(-236, 100), want[1])
    want2 = KIND.follow_through(p, [Fraction(1, 5), Fraction(-2), 0, 0, 0, 0])
    assert not KIND.expected(p).tolerance.accepts(Fraction(-2), want2[1])


def test_null_answers_score_nothing():
    p = KIND.validate(EXAMPLE)
    exp = KIND.expected(p)
    nulls = {m.code: m.values for m in KIND.null_answers(p)}
    assert nulls["copied-input"] == (256, 256, 100, 192, 2, 3)
    for text in ("0 0 0 0 0 0", "256 256 100 192 2 3"):
        res = KIND.check(p, text, "en")
        assert res.score == 0 and res.code in ("all-zero", "copied-input"), text
    assert all(v != z for z in nulls.values() for v in [exp.values])


def test_worked_solution_for_small_lambda_and_magnification():
    # ρ = 4/3, λ = log2(4/3) = 0.415 ≤ ½: level 0 by the rule, not by ⌈−…⌉ arithmetic
    p = KIND.validate({"texture": [4, 4], "quad": [3, 3]})
    (near,) = [s for s in KIND.explain(p, "en").steps if "NEAREST" in s.title]
    assert near.substitution == "λ = 0.42 ≤ ½ → d = 0" and near.exact == "0"
    # ρ = 64/256 = 1/4, λ = −2: magnification, level 0 (⌈−2 + ½⌉ − 1 would be −2)
    m = KIND.validate({"texture": [64, 64], "quad": [256, 256]})
    (near,) = [s for s in KIND.explain(m, "de").steps if "NEAREST" in s.title]
    assert near.substitution == "λ = -2,00 ≤ 0: Vergrößerung, gelesen wird Stufe 0"
    assert "⌈" not in near.substitution
    # ρ = 64 beyond the last level q = 4: ⌈6 + ½⌉ − 1 = 6 > q → d = 4
    b = KIND.validate({"texture": [16, 16], "quad": [1, 1], "repeat": [4, 4]})
    (near,) = [s for s in KIND.explain(b, "en").steps if "NEAREST" in s.title]
    assert near.substitution == "⌈6.00 + ½⌉ − 1 = 6 > q → d = 4"


def test_generated_variants_magnify_repeat_and_tell_mistakes_apart():
    magnify = no_repeat = 0
    for seed in GEN_SEEDS:
        p = generate("lod", seed).params
        exp = KIND.expected(p)
        rho, lam, d, d1, d2, w = exp.values
        wrong = KIND.kept_apart(p)  # the finer mistakes may coincide with these
        nulls = KIND.null_answers(p)
        assert distinct_misconceptions(exp, wrong, nulls), seed
        codes = {m.code for m in wrong}
        assert {"rho-inverted", "lambda-not-log", "min-footprint"} <= codes, seed
        if p["repeat"] == [1, 1]:
            no_repeat += 1
            assert "repeat-ignored" not in codes
        else:
            assert "repeat-ignored" in codes
        if lam <= 0:
            magnify += 1
            # clear of λ = 0; level 0 only, no blend
            assert lam <= -GEN_FRACTION_MARGIN and (d, d1, d2, w) == (0, 0, 0, 0), seed
        else:
            frac = lam - math.floor(lam)
            assert lam > 0.6 and GEN_FRACTION_MARGIN < frac < 1 - GEN_FRACTION_MARGIN, seed
            assert abs(frac - 0.5) > GEN_FRACTION_MARGIN, seed
            assert "weight-reversed" in codes
        # no null answer gets a component of the key right, but for a level 0 (the zeros
        # of magnification, or of a blend of levels 0 and 1 for λ < 1)
        assert not any(
            v != 0 and exp.tolerance.accepts_number(z.values[i], v)
            for z in nulls
            for i, v in enumerate(exp.values)
        ), seed
        for z in nulls:
            assert KIND.check(p, exp.text_for(z.values, "en"), "en").score == 0, (seed, z)
    # two in ten magnify, two in ten more minify a single copy (some magnifying ones too)
    assert 0.12 < magnify / len(GEN_SEEDS) < 0.28
    assert 0.18 < no_repeat / len(GEN_SEEDS) < 0.35


def test_statement_says_how_magnification_is_answered():
    for lang, words in (("de", "bei Vergrößerung, λ ≤ 0, ist das Stufe 0"),
                        ("en", "under magnification, λ ≤ 0, that is level 0")):  # fmt: skip
        text = KIND.statement(KIND.validate(EXAMPLE), lang).text
        assert words in text
        assert "der größere der beiden" not in text


def test_nearest_truncated_when_the_fraction_exceeds_a_half():
    # 128·4/80 = 6.4 > 128/192: ρ = 32/5, λ = log2 6.4 = 2.678: NEAREST ⌈3.178⌉ − 1 = 3, not 2
    params = KIND.validate({"texture": [128, 128], "quad": [80, 192], "repeat": [4, 1]})
    exp = KIND.expected(params)
    assert exp.values[2] == 3
    res = KIND.check(params, "6,4; 2,68; 2; 2; 3; 0,68", "de")
    assert res.code == "nearest-truncated"


@pytest.mark.parametrize(
    ("params", "fld"),
    [
        ({"texture": [100, 100], "quad": [10, 10]}, "texture[0]"),
        ({"texture": [64, 64], "quad": [0, 10]}, "quad[0]"),
        ({"texture": [64, 64], "quad": [10, 10], "repeat": [0, 1]}, "repeat[0]"),
        ({"texture": [64, 64], "quad": [10, 10], "zoom": 2}, "zoom"),
        ({"texture": [64], "quad": [10, 10]}, "texture"),
        ({"quad": [10, 10]}, "texture"),
    ],
)
def test_validation_names_the_field(params, fld):
    with pytest.raises(SheetError) as e:
        KIND.validate(params, exercise="x")
    assert e.value.field == fld


def test_statement_and_solution_in_both_languages():
    params = KIND.validate(EXAMPLE)
    de, en = KIND.statement(params, "de"), KIND.statement(params, "en")
    assert "256 × 256 Texeln" in de.text and "100 × 192 Pixeln" in de.text and "(2; 3)" in de.text
    assert "GL_LINEAR_MIPMAP_LINEAR" in en.text and "(2, 3)" in en.text
    sol = KIND.explain(params, "en")
    assert sol.answer_exact == "128/25, log₂(128/25), 2, 2, 3, log₂(128/25) − 2"
    assert KIND.check(params, sol.answer_decimal, "en").verdict is Verdict.CORRECT
    assert any("max(128/25, 4)" in s.substitution for s in sol.steps)
