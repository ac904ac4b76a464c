"""Tests of the exercise kind ``trilinear`` (docs/conventions.md §6, §7; OpenGL 4.6 §8.14.3).

Expected values are worked by hand with fractions in the comments. τ_d[i, j]: level d, column i,
row j (``level[j][i]``), row 0 at t = 0.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict
from cgtutor.kinds.texturing.trilinear import KIND
from cgtutor.math import filtering as flt
from cgtutor.sheets.sheet import generate

F = Fraction
GEN_SEEDS = range(300)

TEX = [[0, 4, 8, 12], [16, 20, 24, 28], [32, 36, 40, 44], [48, 52, 56, 60]]
# Box levels: level 1 = [[(0+4+16+20)/4, (8+12+24+28)/4], [(32+36+48+52)/4, (40+44+56+60)/4]]
#                     = [[10, 18], [42, 50]];  level 2 = (10 + 18 + 42 + 50)/4 = 30.
# (s, t) = (0.35, 1.15), λ = 1.3, GL_REPEAT: levels 1 and 2, f = 0.3.
# Level 1 (w = 2): u = 0.7 − ½ = 0.2 → i0 = 0, i1 = 1, α = 0.2;
#                  v = 2.3 − ½ = 1.8 → j0 = 1, j1 = 2 mod 2 = 0, β = 0.8
#   v1 := 0.8·0.2·τ1[0,1] + 0.2·0.2·τ1[1,1] + 0.8·0.8·τ1[0,0] + 0.2·0.8·τ1[1,0]
#       = 0.16·42 + 0.04·50 + 0.64·10 + 0.16·18 = 6.72 + 2 + 6.4 + 2.88 = 18
# Level 2 (1×1): 30.  v = 18 + 0.3·(30 − 18) = 21.6
EXAMPLE = {"texture": TEX, "s": "0.35", "t": "1.15", "lod": "1.3", "wrap": "GL_REPEAT"}
EXAMPLE_KEY = (1, 2, F(3, 10), F(18), F(30), F(108, 5))


def _p(**kw):
    return KIND.validate({**EXAMPLE, **kw})


def test_levels_by_hand():
    levels = flt.box_levels_exact(TEX)
    assert levels[1] == ((10, 18), (42, 50)) and levels[2] == ((30,),)


def test_example_by_hand():
    exp = KIND.expected(_p())
    assert exp.values == EXAMPLE_KEY
    assert exp.canonical("de") == "1 2 0,30; 18,00 30,00; 21,60"
    for text, lang in (("1 2 0,3; 18 30; 21,6", "de"), ("1, 2, 0.3, 18, 30, 21.6", "en")):
        assert KIND.check(EXAMPLE, text, lang).verdict is Verdict.CORRECT, text


def test_mistakes_by_hand():
    m = {x.code: x.values for x in KIND.misconceptions(_p())}
    # f on the wrong level: 30 + 0.3·(18 − 30) = 26.4
    assert m["blend-reversed"] == (*EXAMPLE_KEY[:5], F(132, 5))
    # GL_LINEAR_MIPMAP_NEAREST: ⌈1.3 + ½⌉ − 1 = 1 → level 1 alone: 18
    assert m["mipmap-nearest"] == (*EXAMPLE_KEY[:5], F(18))
    # λ rounded to 1: levels 1, 2 with f = 0 → 18
    assert m["lambda-rounded"] == (1, 2, 0, F(18), F(30), F(18))
    # level 1 with level 0's width 4: u = 1.4 − ½ = 0.9 → i 0, 1, α = 0.9; v = 4.6 − ½ = 4.1
    # → j0 = 4 mod 2 = 0, j1 = 1, β = 0.1: 0.1·0.9·10 + 0.9·0.9·18 + 0.1·0.1·42 + 0.9·0.1·50
    # = 0.9 + 14.58 + 0.42 + 4.5 = 20.4; v = 20.4 + 0.3·(30 − 20.4) = 23.28
    assert m["base-size-coords"] == (1, 2, F(3, 10), F(102, 5), F(30), F(582, 25))
    # no −½ on level 1: u = 0.7 → α = 0.7; v = 2.3 → j0 = 0, j1 = 1, β = 0.3:
    # 0.3·0.7·10 + 0.7·0.7·18 + 0.3·0.3·42 + 0.7·0.3·50 = 2.1 + 8.82 + 3.78 + 10.5 = 25.2;
    # v = 25.2 + 0.3·(30 − 25.2) = 26.64
    assert m["corner-weights"] == (1, 2, F(3, 10), F(126, 5), F(30), F(666, 25))
    res = KIND.check(EXAMPLE, "1 2 0.3; 18 30; 26.4", "en")
    assert res.code == "blend-reversed" and res.verdict is Verdict.PARTIAL


def test_beyond_the_last_level_and_magnification():
    # λ = 2.5 ≥ q = 2: only level 2 → 30 everywhere
    assert KIND.expected(_p(lod="2.5")).values == (2, 2, 0, 30, 30, 30)
    assert KIND.expected(_p(lod=2)).values == (2, 2, 0, 30, 30, 30)
    # λ = −0.5: magnification, level 0 with GL_LINEAR: u = 1.4 − ½ = 0.9 → i 0, 1, α = 0.9;
    # v = 4.6 − ½ = 4.1 → j0 = 4 mod 4 = 0, j1 = 1, β = 0.1:
    # 0.1·0.9·0 + 0.9·0.9·4 + 0.1·0.1·16 + 0.9·0.1·20 = 0 + 3.24 + 0.16 + 1.8 = 5.2
    assert KIND.expected(_p(lod="-0.5")).values == (0, 0, 0, F(26, 5), F(26, 5), F(26, 5))


def test_follow_through_in_the_whole_answer():
    # f = 0.4 (wrong), v from it: 18 + 0.4·12 = 22.8 → v earns its credit
    res = KIND.check(EXAMPLE, "1 2 0.4; 18 30; 22.8", "en")
    assert res.verdict is Verdict.PARTIAL and res.basis[5] == "follow-through"
    # levels 0, 1 (wrong): v0 on level 0 (5.2, as below), v1 on level 1 (18), and
    # v = 5.2 + 0.3·(18 − 5.2) = 5.2 + 3.84 = 9.04 earn their credit
    res = KIND.check(EXAMPLE, "0 1 0.3; 5.2 18; 9.04", "en")
    assert res.basis[3] == "follow-through" and res.basis[5] == "follow-through", res.basis


def test_steps_by_hand():
    names = [st.name for st in KIND.steps(_p())]
    assert names == ["lev", "v0", "v1", "answer"]
    assert KIND.check_step(EXAMPLE, "lev", "1 2 0.7", "en").code == "blend-reversed"
    assert KIND.check_step(EXAMPLE, "lev", "1 2 0", "en").code == "lambda-rounded"
    # v0 on the student's own level 0: 5.2 (above)
    res = KIND.check_step(EXAMPLE, "v0", "5.2", "en", given={"lev": [F(0), F(1), F(3, 10)]})
    assert res.verdict is Verdict.CORRECT and "follow" in res.feedback.lower()
    assert KIND.check_step(EXAMPLE, "v0", "20.4", "en").code == "base-size-coords"
    res = KIND.check_step(EXAMPLE, "answer", "1 2 0.3; 18 30; 21.6", "en")
    assert res.verdict is Verdict.CORRECT


def test_validation_names_the_field():
    cases: list[tuple[dict[str, Any], str]] = [
        ({**EXAMPLE, "texture": [[1, 2, 3], [4, 5, 6], [7, 8, 9]]}, "texture"),
        ({**EXAMPLE, "texture": [[1, 2], [3, 4], [5, 6], [7, 8]]}, "texture"),
        ({**EXAMPLE, "texture": [[1, 10**7], [3, 4]]}, "texture[0][1]"),
        ({**EXAMPLE, "filter": "GL_LINEAR_MIPMAP_NEAREST", "lod": "1.5"}, "lod"),
        ({**EXAMPLE, "filter": "GL_NEAREST"}, "filter"),
        ({**EXAMPLE, "wrap_t": "sideways"}, "wrap_t"),
        ({**EXAMPLE, "lod": 9}, "lod"),
        ({k: v for k, v in EXAMPLE.items() if k != "lod"}, "lod"),
        ({**EXAMPLE, "wrap": "sideways"}, "wrap"),
        ({**EXAMPLE, "rho": 2}, "rho"),
    ]
    for params, field in cases:
        with pytest.raises(SheetError) as err:
            KIND.validate(params, exercise="ex2")
        assert err.value.field == field, (params, err.value)


def test_statement_and_solution_both_languages():
    for lang in ("de", "en"):
        st = KIND.statement(EXAMPLE, lang)
        assert "ρ = 2^" in st.text and "GL_LINEAR_MIPMAP_LINEAR" in st.text and st.figures
        sol = KIND.explain(EXAMPLE, lang)
        assert KIND.check(EXAMPLE, sol.answer_decimal, lang).verdict is Verdict.CORRECT
        assert sol.answer_exact == "1 2 3/10; 18 30; 108/5"
        assert any("10 18 / 42 50" in s.exact for s in sol.steps)


def test_generated_variants():
    for seed in GEN_SEEDS:
        p = generate("trilinear", seed).params
        lam = F(p["lod"])
        assert 0 < lam < 2 and lam.denominator in (2, 5, 10) and (lam * 2).denominator != 1
        d0, d1, f, v0, v1, v = KIND.expected(p).values
        assert (d0, d1, f) == (int(lam), int(lam) + 1, lam - int(lam)), seed
        assert v == v0 + f * (v1 - v0)
        assert p["wrap"] != "GL_CLAMP_TO_BORDER"


# --- every min filter, one wrap mode per axis, float textures (issue 25) ------------------------

#: A float texture: level 1 = (0 + 4.5 + 16 + 20)/4 = 10.125, (8 + 12 + 24 + 28/3)/4 = 40/3 in
#: row 0, (32 + 36 + 48 + 52)/4 = 42, (40 + 44 + 56 + 60)/4 = 50 in row 1; level 2 = their
#: mean (10.125 + 40/3 + 42 + 50)/4 = 2771/96.
FLOAT_TEX = [[0, "4.5", 8, 12], [16, 20, 24, "28/3"], [32, 36, 40, 44], [48, 52, 56, 60]]
GENERAL = {"texture": FLOAT_TEX, "s": "0.35", "t": "0.6", "lod": "1.3",
           "wrap_s": "GL_REPEAT", "wrap_t": "GL_CLAMP_TO_BORDER", "border": "-2.5"}  # fmt: skip


def test_nearest_mipmap_linear_with_separate_wrap_modes_on_a_float_texture():
    """GL_NEAREST_MIPMAP_LINEAR at λ = 1.3: levels 1 and 2, f = 3/10; level 1 (2×2):
    i = ⌊0.7⌋ = 0, j = ⌊1.2⌋ = 1 → 42; level 2 (1×1): the one texel 2771/96;
    v = 42 + 3/10·(2771/96 − 42)."""
    p = KIND.validate({**GENERAL, "filter": "GL_NEAREST_MIPMAP_LINEAR"}, exercise="e")
    assert (p["wrap_s"], p["wrap_t"], p["filter"]) == ("GL_REPEAT", "GL_CLAMP_TO_BORDER",
                                                       "GL_NEAREST_MIPMAP_LINEAR")  # fmt: skip
    v0, v1 = F(42), F(2771, 96)
    assert KIND.expected(p).values == (1, 2, F(3, 10), v0, v1, v0 + F(3, 10) * (v1 - v0))
    text = KIND.statement(p, "en").text
    assert "GL_REPEAT (s), GL_CLAMP_TO_BORDER (t)" in text and "-2.5" in text


def test_other_mip_filters_and_the_border_under_wrap_t():
    # GL_LINEAR_MIPMAP_NEAREST, λ = 1.3: d = ⌈1.8⌉ − 1 = 1. Level 1, GL_LINEAR:
    # u = 0.35·2 − ½ = 0.2 (i0 = 0, i1 = 1, α = 0.2, REPEAT); v = 0.6·2 − ½ = 0.7 (j0 = 0,
    # j1 = 1, β = 0.7): rows 10.125 + 0.2·(40/3 − 10.125) and 42 + 0.2·8 = 43.6.
    p = KIND.validate({**GENERAL, "filter": "GL_LINEAR_MIPMAP_NEAREST"})
    r0 = F(10125, 1000) + F(1, 5) * (F(40, 3) - F(10125, 1000))
    val = r0 + F(7, 10) * (F(436, 10) - r0)
    assert KIND.expected(p).values == (1, 1, 0, val, val, val)
    # GL_NEAREST_MIPMAP_NEAREST at t = 1.15: level 1, j = ⌊2.3⌋ = 2 is outside: the border
    p = KIND.validate({**GENERAL, "t": "1.15", "filter": "GL_NEAREST_MIPMAP_NEAREST"})
    assert KIND.expected(p).values == (1, 1, 0, F(-5, 2), F(-5, 2), F(-5, 2))
    # λ ≤ 0 magnifies with GL_LINEAR whatever the min filter: level 0, u = 0.9 (i0 = 0,
    # α = 0.9), v = 1.9 (j0 = 1, β = 0.9): rows 0 + 0.9·4.5 = 4.05, 16 + 0.9·4 = 19.6 in
    # rows 0 and 1 … j0 = 1 is row 1 (16, 20), j1 = 2 is row 2 (32, 36).
    p = KIND.validate({**GENERAL, "lod": "-0.5", "filter": "GL_NEAREST_MIPMAP_NEAREST"})
    a, b = F(16) + F(9, 10) * 4, F(32) + F(9, 10) * 4
    assert KIND.expected(p).values[3] == a + F(9, 10) * (b - a)
    # the default filter keeps the old normal form
    assert "filter" not in KIND.validate({**GENERAL, "filter": "GL_LINEAR_MIPMAP_LINEAR"})
