"""Tests of the exercise kind ``bilinear`` (docs/conventions.md §5, §7; OpenGL 4.6 §8.14.2).

Every expected value below is worked by hand with fractions in the comments; τ[i, j] is the
texel in column i and row j, ``texture[j][i]``, row 0 at t = 0.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict
from cgtutor.kinds.texturing.bilinear import KIND
from cgtutor.math.texture import sample
from cgtutor.sheets.sheet import generate

F = Fraction
GEN_SEEDS = range(300)

# τ[0,0] = 10, τ[1,0] = 200, τ[0,1] = 90, τ[1,1] = 40.
TEX = [[10, 200], [90, 40]]
# GL_REPEAT at (1.05, −0.3):
#   u = 1.05·2 − ½ = 1.6: ⌊u⌋ = 1 → i0 = 1, i1 = 2 mod 2 = 0, α = 0.6
#   v = −0.3·2 − ½ = −1.1: ⌊v⌋ = −2 → j0 = −2 mod 2 = 0, j1 = −1 mod 2 = 1, β = 0.9
#   τ = 0.4·0.1·τ[1,0] + 0.6·0.1·τ[0,0] + 0.4·0.9·τ[1,1] + 0.6·0.9·τ[0,1]
#     = 0.04·200 + 0.06·10 + 0.36·40 + 0.54·90 = 8 + 0.6 + 14.4 + 48.6 = 71.6
REPEAT = {"texture": TEX, "s": "1.05", "t": "-0.3", "wrap": "GL_REPEAT"}
REPEAT_KEY = (1, 0, 0, 1, F(3, 5), F(9, 10), F(358, 5))
# GL_CLAMP_TO_BORDER (border 100) at (0.1, 0.5):
#   u = 0.2 − ½ = −0.3: ⌊u⌋ = −1 → i0 = border, i1 = 0, α = 0.7
#   v = 1 − ½ = 0.5: j0 = 0, j1 = 1, β = 0.5
#   τ = 0.3·0.5·100 + 0.7·0.5·10 + 0.3·0.5·100 + 0.7·0.5·90 = 15 + 3.5 + 15 + 31.5 = 65
BORDER = {"texture": TEX, "s": "0.1", "t": "0.5", "wrap": "GL_CLAMP_TO_BORDER", "border": 100}
BORDER_KEY = (-1, 0, 0, 1, F(7, 10), F(1, 2), F(65))


def _key(params):
    return KIND.expected(KIND.validate(params)).values


def _mistakes(params):
    p = KIND.validate(params)
    return {m.code: m.values for m in KIND.misconceptions(p)}


def test_repeat_by_hand():
    assert _key(REPEAT) == REPEAT_KEY
    exp = KIND.expected(KIND.validate(REPEAT))
    assert exp.canonical("de") == "1 0; 0 1; 0,60 0,90; 71,60"
    assert exp.canonical("en") == "1 0; 0 1; 0.60 0.90; 71.60"
    for text, lang in (("1 0; 0 1; 0,6 0,9; 71,6", "de"), ("1, 0, 0, 1, 3/5, 0.9, 71.6", "en")):
        assert KIND.check(REPEAT, text, lang).verdict is Verdict.CORRECT, text


def test_repeat_mistakes_by_hand():
    m = _mistakes(REPEAT)
    # no −½: u = 2.1 → i0 = 0, i1 = 1, α = 0.1; v = −0.6 → ⌊v⌋ = −1: j0 = 1, j1 = 0, β = 0.4;
    #   0.9·0.6·τ[0,1] + 0.1·0.6·τ[1,1] + 0.9·0.4·τ[0,0] + 0.1·0.4·τ[1,0]
    #   = 48.6 + 2.4 + 3.6 + 8 = 62.6
    assert m["corner-weights"] == (0, 1, 1, 0, F(1, 10), F(2, 5), F(313, 5))
    # α = 0.9, β = 0.6: 0.04·200 + 0.36·10 + 0.06·40 + 0.54·90 = 8 + 3.6 + 2.4 + 48.6 = 62.6
    assert m["weights-swapped"] == (1, 0, 0, 1, F(9, 10), F(3, 5), F(313, 5))
    # 1 − α on i1, 1 − β on j1: 0.54·200 + 0.36·10 + 0.06·40 + 0.04·90 = 117.6
    assert m["weights-reversed"] == (*REPEAT_KEY[:6], F(588, 5))
    # GL_NEAREST: ⌊1.05·2⌋ = 2 mod 2 = 0, ⌊−0.6⌋ = −1 mod 2 = 1 → τ[0,1] = 90
    assert m["nearest-not-linear"] == (*REPEAT_KEY[:6], F(90))
    # s' = 0.05, t' = 0.7 first: u = −0.4 → both clamped to 0, α = 0.6; v = 0.9 → j 0, 1,
    #   β = 0.9: 0.1·τ[0,0] + 0.9·τ[0,1] = 1 + 81 = 82
    assert m["wrap-coordinate"] == (0, 0, 0, 1, F(3, 5), F(9, 10), F(82))
    res = KIND.check(REPEAT, "0 0; 0 1; 0.6 0.9; 82", "en")
    assert res.code == "wrap-coordinate" and res.verdict is not Verdict.CORRECT


def test_border_by_hand():
    assert _key(BORDER) == BORDER_KEY
    exp = KIND.expected(KIND.validate(BORDER))
    assert exp.canonical("de") == "Rand 0; 0 1; 0,70 0,50; 65,00"
    for text, lang in (
        ("border 0; 0 1; 0.7 0.5; 65", "en"),
        ("-1 0; 0 1; 0,7 0,5; 65", "de"),
        ("Rand 0; 0 1; 0,7 0,5; 65", "de"),
        ("b,0,0,1,0.7,0.5,65", "en"),
    ):
        assert KIND.check(BORDER, text, lang).verdict is Verdict.CORRECT, text
    # as CLAMP_TO_EDGE: i0 = 0: column 0 only, 0.5·10 + 0.5·90 = 50
    m = _mistakes(BORDER)
    assert m["border-as-edge"] == (0, 0, 0, 1, F(7, 10), F(1, 2), F(50))
    res = KIND.check(BORDER, "0 0; 0 1; 0,7 0,5; 50", "de")
    assert res.code == "border-as-edge"
    assert "Randfarbe" in res.feedback


def test_mirrored_and_edge_by_hand():
    # MIRRORED_REPEAT on the 4×1 texture 5 15 25 35:
    p = {"texture": [[5, 15, 25, 35]], "s": "0.05", "t": "0.5", "wrap": "GL_MIRRORED_REPEAT"}
    # s = 0.05 (even band): u = 0.2 − ½ = −0.3 → i0 = mirror(−1) = 0, i1 = 0, α = 0.7;
    # h = 1: v = 0, j0 = j1 = 0, β = 0 → τ = 5. REPEAT would pair 3 and 0: 0.3·35 + 0.7·5 = 14.
    assert _key(p) == (0, 0, 0, 0, F(7, 10), F(0), F(5))
    assert _mistakes(p)["repeat-for-mirrored"] == (3, 0, 0, 0, F(7, 10), F(0), F(14))
    # CLAMP_TO_EDGE, s = 1.3, w = 2: u = 2.1 → i0 = clamp(2) = 1, i1 = 1, α = 0.1; t = 0.75,
    # h = 2: v = 1 → j0 = 1, j1 = clamp(2) = 1, β = 0 → τ[1,1] = 40
    e = {"texture": TEX, "s": "1.3", "t": "0.75", "wrap": "GL_CLAMP_TO_EDGE"}
    assert _key(e) == (1, 1, 1, 1, F(1, 10), F(0), F(40))


def test_values_agree_with_the_float_sampler_on_generated_exercises():
    # An independent implementation: cgtutor.math.texture.sample (float64, coordinate-space
    # mirrored rule) gives the same value.
    for seed in GEN_SEEDS:
        p = generate("bilinear", seed).params
        tex = [[float(v) for v in row] for row in p["texture"]]
        b = float(p.get("border", 0))
        want = float(sample(tex, float(F(p["s"])), float(F(p["t"])), wrap_s=p["wrap"],
                            filter="linear", border=b))  # fmt: skip
        assert abs(float(KIND.expected(p).values[6]) - want) <= 1e-9, seed


def test_generated_variants_teach_the_wrap():
    for seed in GEN_SEEDS:
        p = generate("bilinear", seed).params
        w, h = len(p["texture"][0]), len(p["texture"])
        s, t = F(p["s"]), F(p["t"])
        assert s < 0 or s > 1 or t < 0 or t > 1, seed
        u, v = s * w - F(1, 2), t * h - F(1, 2)
        assert math.floor(u) % w == w - 1 or math.floor(v) % h == h - 1, seed
        if p["wrap"] == "GL_MIRRORED_REPEAT":
            assert math.floor(s) % 2 == 0 and math.floor(t) % 2 == 0, seed
        key = KIND.expected(p).values
        assert (Fraction(key[6]) * 100).denominator == 1, (
            seed
        )  # weights in tenths: τ exact to 2 places
        assert key[4] not in (0, F(1, 2)) and key[5] not in (0, F(1, 2)), seed


def test_golden_seed_1_by_hand():
    p = generate("bilinear", 1).params
    assert p == {"texture": [[180, 250], [172, 52]], "s": "0.35", "t": "-1.05",
                 "wrap": "GL_MIRRORED_REPEAT"}  # fmt: skip
    # u = 0.7 − ½ = 0.2: i0 = 0, i1 = 1, α = 0.2; v = −2.1 − ½ = −2.6: ⌊v⌋ = −3 mirrors to 1
    # ((−3 mod 4) − 2 = −1, mirror −1 → 0, 1 − 0 = 1), −2 mirrors to 1, β = 0.4;
    # row 1 only: 0.8·172 + 0.2·52 = 137.6 + 10.4 = 148
    assert KIND.expected(p).values == (0, 1, 1, 1, F(1, 5), F(2, 5), F(148))


def test_validation_names_the_field():
    cases: list[tuple[dict[str, Any], str]] = [
        ({**REPEAT, "texture": [[10, 10**7]]}, "texture[0][1]"),
        ({**REPEAT, "texture": [[1, 2], [3]]}, "texture"),
        ({**REPEAT, "texture": [[1] * 17]}, "texture"),
        ({**REPEAT, "wrap": "GL_CLAMP"}, "wrap"),
        ({**REPEAT, "wrap": "GL_MIRROR_CLAMP_TO_EDGE"}, "wrap"),
        ({k: v for k, v in REPEAT.items() if k != "s"}, "s"),
        ({**REPEAT, "t": "abc"}, "t"),
        ({**REPEAT, "s": 1000}, "s"),
        ({**BORDER, "border": 10**7}, "border"),
        ({**REPEAT, "colour": 1}, "colour"),
    ]
    for params, field in cases:
        with pytest.raises(SheetError) as err:
            KIND.validate(params, exercise="ex1")
        assert err.value.field == field, (params, err.value)


def test_validate_normal_form():
    v = KIND.validate({"texture": TEX, "s": 1.05, "t": "-3/10", "wrap": "repeat"})
    assert v == {"texture": TEX, "s": "1.05", "t": "-0.3", "wrap": "GL_REPEAT"}
    assert KIND.validate({**BORDER, "border": 100})["border"] == 100
    assert KIND.validate({k: v for k, v in BORDER.items() if k != "border"})["border"] == 0


def test_statement_and_solution_both_languages():
    for lang, word in (("de", "Texel"), ("en", "texel")):
        st = KIND.statement(REPEAT, lang)
        assert word in st.text and "GL_REPEAT" in st.text and st.figures
        assert ("1,05" if lang == "de" else "1.05") in st.text
        sol = KIND.explain(REPEAT, lang)
        assert KIND.check(REPEAT, sol.answer_decimal, lang).verdict is Verdict.CORRECT
        assert "358/5" in sol.answer_exact
    sol = KIND.explain(BORDER, "de")
    assert "Rand" in sol.answer_exact


def test_steps_follow_through_by_hand():
    # the student's own u = 1.4 (wrong): ⌊u⌋ = 1 → i0 = 1, i1 = 0 (as the key), α = 0.4
    res = KIND.check_step(REPEAT, "ab", "0.4 0.9", "en", given={"uv": [F(7, 5), F(-11, 10)]})
    assert res.verdict is Verdict.CORRECT and "follow" in res.feedback.lower()
    # τ from the student's weights α = 0.5, β = 0.9 and the right indices:
    #   0.5·0.1·200 + 0.5·0.1·10 + 0.5·0.9·40 + 0.5·0.9·90 = 10 + 0.5 + 18 + 40.5 = 69
    given = {"ij": [F(1), F(0), F(0), F(1)], "ab": [F(1, 2), F(9, 10)]}
    assert KIND.check_step(REPEAT, "tau", "69", "en", given=given).verdict is Verdict.CORRECT
    res = KIND.check_step(REPEAT, "ab", "0.9 0.6", "en")
    assert res.code == "weights-swapped"
    assert KIND.check_step(REPEAT, "tau", "90", "en").code == "nearest-not-linear"
    res = KIND.check_step(BORDER, "ij", "0 0 0 1", "en")
    assert res.code == "border-as-edge"


def test_whole_answer_value_follows_own_weights():
    # a slip: α = 0.55 instead of 0.6 (8 % off), τ computed from it by hand:
    # 0.45·0.1·200 + 0.55·0.1·10 + 0.45·0.9·40 + 0.55·0.9·90 = 70.3: τ earns follow-through
    res = KIND.check(REPEAT, "1 0; 0 1; 0.55 0.9; 70.3", "en")
    assert res.verdict is Verdict.PARTIAL
    assert res.basis[6] == "follow-through"
    # α = 0.5 (the midpoint guessed, 17 % off, no named mistake): τ = 69 from it is no
    # evidence (issue 21: follow-through only from a slip of the method)
    res = KIND.check(REPEAT, "1 0; 0 1; 0.5 0.9; 69", "en")
    assert res.basis[6] == "wrong"


def test_sixteen_texels_a_side_float_values_and_any_border():
    """Issue 25: a 16×1 float texture τ[i] = i/4 − 1, s = 0.99, t = 0.5, GL_CLAMP_TO_BORDER
    with border −3: u = 15.84 − ½ = 15.34 (i0 = 15, i1 = 16 → border, α = 0.34);
    v = 0.5 − ½ = 0 (j0 = 0, j1 = 1 → border, β = 0): τ = 0.66·(15/4 − 1) + 0.34·(−3)."""
    tex = [[str(F(i, 4) - 1) for i in range(16)]]
    p = KIND.validate({"texture": tex, "s": "0.99", "t": "0.5", "wrap": "GL_CLAMP_TO_BORDER",
                       "border": "-3"})  # fmt: skip
    v = KIND.expected(p).values
    assert v[-1] == F(66, 100) * (F(15, 4) - 1) + F(34, 100) * -3
    assert "values" in KIND.statement(p, "en").text
