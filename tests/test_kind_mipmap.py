"""Tests of the exercise kind ``mipmap`` (docs/conventions.md §6; the slides' 4×4 red channel)."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict, distinct_misconceptions
from cgtutor.kinds.mipmap import KIND
from cgtutor.sheets.sheet import generate

SLIDES = [
    [159, 160, 133, 133],
    [157, 156, 133, 133],
    [110, 113, 8, 107],
    [116, 113, 208, 109],
]
# Level 1 by hand (each 2×2 block / 4):
#   (159 + 160 + 157 + 156) / 4 = 632 / 4 = 158    (133 + 133 + 133 + 133) / 4 = 532 / 4 = 133
#   (110 + 113 + 116 + 113) / 4 = 452 / 4 = 113    (8 + 107 + 208 + 109) / 4   = 432 / 4 = 108
# Level 2: (158 + 133 + 113 + 108) / 4 = 512 / 4 = 128
SLIDES_KEY = (158, 133, 113, 108, 128)

# One texel changed in each of the two top blocks, so that the exact levels are fractions:
#   (159 + 161 + 157 + 156) / 4 = 633/4 = 158.25     (133 + 133 + 133 + 134) / 4 = 533/4 = 133.25
#   lower blocks as on the slides: 113, 108
#   level 2: (633/4 + 533/4 + 113 + 108) / 4 = (1166/4 + 884/4) / 4 = 2050/16 = 1025/8 = 128.125
FRACTIONAL = [
    [159, 161, 133, 133],
    [157, 156, 133, 134],
    [110, 113, 8, 107],
    [116, 113, 208, 109],
]
FRACTIONAL_KEY = (Fraction(633, 4), Fraction(533, 4), 113, 108, Fraction(1025, 8))


@pytest.fixture
def slides() -> dict:
    return KIND.validate({"channel": SLIDES})


def _codes(params: dict) -> dict[str, tuple]:
    return {m.code: m.values for m in KIND.misconceptions(params)}


# -- the answer key ----------------------------------------------------------------------------


def test_slides_key(slides):
    exp = KIND.expected(slides)
    assert exp.values == SLIDES_KEY
    assert exp.rows == (2, 2, 1)
    assert exp.integer
    assert exp.tolerance.describe("en") == "exactly"
    assert exp.labels == ("C1[0,0]", "C1[0,1]", "C1[1,0]", "C1[1,1]", "C2[0,0]")
    assert exp.canonical("en") == "158 133; 113 108; 128"


def test_defaults_are_written_out(slides):
    assert slides == {"channel": SLIDES, "levels": [1, 2], "rounding": "exact"}
    assert KIND.validate(slides) == slides
    assert KIND.validate(json.loads(json.dumps(slides))) == slides


@pytest.mark.parametrize(
    "text",
    [
        "158 133 / 113 108 / 128",
        "158 133 113 108 128",
        "158 133\n113 108\n128",
        "158 133; 113 108; 128",
        "158, 133, 113, 108, 128",
        "[158 133; 113 108] 128",
        "158 133 / 113 108\n128",
    ],
)
def test_answer_forms_accepted(slides, text):
    res = KIND.check(slides, text, "en")
    assert res.verdict is Verdict.CORRECT, res


def test_wrong_answers(slides):
    res = KIND.check(slides, "158 133 / 113 108 / 127", "en")
    assert res.verdict is Verdict.PARTIAL and res.score == pytest.approx(0.8)
    assert "C2[0,0]" in res.feedback
    assert KIND.check(slides, "158 133 113 108", "en").code == "wrong-count"
    assert KIND.check(slides, "158 133 ) 113", "en").verdict is Verdict.UNPARSEABLE


def test_subset_of_levels():
    only1 = KIND.validate({"channel": SLIDES, "levels": [1]})
    exp = KIND.expected(only1)
    assert exp.values == SLIDES_KEY[:4] and exp.rows == (2, 2)
    # level 1 from level 0's top-left 2×2 blocks *is* level 1: the mistake is not listed
    assert "from-level-0" not in _codes(only1)
    only2 = KIND.validate({"channel": SLIDES, "levels": [2]})
    assert KIND.expected(only2).values == (128,)
    assert KIND.expected(only2).rows is None
    assert KIND.check(only2, "128", "de").verdict is Verdict.CORRECT
    # levels are sorted
    assert KIND.validate({"channel": SLIDES, "levels": [2, 1]})["levels"] == [1, 2]


def test_fractional_levels_exact_or_two_places():
    p = KIND.validate({"channel": FRACTIONAL})
    exp = KIND.expected(p)
    assert exp.values == FRACTIONAL_KEY
    assert not exp.integer
    for text in (
        "633/4 533/4 / 113 108 / 1025/8",
        "158.25 133.25; 113 108; 128.13",
        "158,25 133,25; 113 108; 128,125",
        "158.25 133.25 113 108 128.12",  # |128.12 − 128.125| = 0.005: still 2-place rounding
    ):
        assert KIND.check(p, text, "en").verdict is Verdict.CORRECT, text
    assert KIND.check(p, "158.25 133.25 113 108 128.1", "en").verdict is Verdict.PARTIAL
    # each level rounded half-up before the next: 158 133 113 108, (158+133+113+108)/4 = 128
    assert _codes(p)["rounded-levels"] == (158, 133, 113, 108, 128)
    assert KIND.check(p, "158 133; 113 108; 128", "en").code == "rounded-levels"


def test_rounding_policies():
    # half-up: 158.25 → 158, 133.25 → 133; level 2 = 512/4 = 128
    half = KIND.validate({"channel": FRACTIONAL, "rounding": "half-up"})
    assert KIND.expected(half).values == (158, 133, 113, 108, 128)
    assert KIND.expected(half).integer
    assert KIND.check(half, "158.25 133.25 113 108 128.125", "en").code == "levels-not-rounded"
    # 2×2: (1 + 2 + 2 + 2) / 4 = 7/4: half-up ⌊7/4 + 1/2⌋ = 2, floor ⌊7/4⌋ = 1
    tiny = [[1, 2], [2, 2]]
    assert KIND.expected(KIND.validate({"channel": tiny, "rounding": "half-up"})).values == (2,)
    assert KIND.expected(KIND.validate({"channel": tiny, "rounding": "floor"})).values == (1,)
    assert KIND.expected(KIND.validate({"channel": tiny})).values == (Fraction(7, 4),)


def test_tolerance_field():
    p = KIND.validate({"channel": FRACTIONAL, "tolerance": {"places": 1}})
    assert p["tolerance"] == {"places": 1}
    assert KIND.check(p, "158.3 133.3 113 108 128.1", "en").verdict is Verdict.CORRECT
    q = KIND.validate({"channel": SLIDES, "tolerance": {"absolute": 0.5}})
    assert q["tolerance"] == {"absolute": "0.5"}
    assert KIND.validate(q) == q
    assert KIND.check(q, "158.5 133 113 108 128", "en").verdict is Verdict.CORRECT


# -- misconceptions ---------------------------------------------------------------------------


def test_slides_misconceptions(slides):
    codes = _codes(slides)
    # docs/conventions.md §6: Mesa's 8-bit glGenerateMipmap gave 159 133 / 114 109 and 129
    assert codes["gpu-8bit-rounding"] == (159, 133, 114, 109, 129)
    # level 2 from level 0's top-left 2×2 only: (159 + 160 + 157 + 156) / 4 = 158
    assert codes["from-level-0"] == (158, 133, 113, 108, 158)
    # sums without /4: 632 532 452 432; level 2 = 632 + 532 + 452 + 432 = 2048
    assert codes["sum-not-average"] == (632, 532, 452, 432, 2048)
    # level 1 written column by column: 158 113 / 133 108
    assert codes["transposed"] == (158, 113, 133, 108, 128)
    # the exact levels are integers, so rounding them changes nothing: not listed
    assert "rounded-levels" not in codes
    assert distinct_misconceptions(KIND.expected(slides), KIND.misconceptions(slides))


@pytest.mark.parametrize(
    ("text", "code"),
    [
        ("159 133 / 114 109 / 129", "gpu-8bit-rounding"),
        ("158 133 / 113 108 / 158", "from-level-0"),
        ("632 532 / 452 432 / 2048", "sum-not-average"),
        ("158 113 / 133 108 / 128", "transposed"),
    ],
)
def test_misconceptions_detected(slides, text, code):
    for lang in ("de", "en"):
        res = KIND.check(slides, text, lang)
        assert res.code == code
        assert res.verdict is not Verdict.CORRECT
        assert res.feedback == KIND.message(code, lang)


def test_messages_do_not_give_numbers_away():
    allowed = ("2×2", "8-Bit", "8-bit", "Stufe 0", "level 0")
    for msg in (m for pair in KIND.messages.values() for m in pair):
        for word in allowed:
            msg = msg.replace(word, "")
        assert not any(ch.isdigit() for ch in msg), msg


# -- validation -------------------------------------------------------------------------------


def _field(params: dict) -> SheetError:
    with pytest.raises(SheetError) as info:
        KIND.validate(params, exercise="mm")
    return info.value


def test_validate_errors():
    err = _field({"channel": [[1, 2, 3]] * 3})
    assert err.field == "channel" and "3×3" in err.detail and "power of two" in str(err)
    err = _field({"channel": [[1, 2, 3, 4], [1, 2, 3], [1, 2, 3, 4], [1, 2, 3, 4]]})
    assert err.field == "channel" and "row 1 has 3" in err.detail
    err = _field({"channel": [[1, 2]] * 4})
    assert err.field == "channel" and "square" in err.detail
    assert _field({"channel": [[1, 256], [3, 4]]}).field == "channel[0][1]"
    assert _field({"channel": [[1, 2], [-1, 4]]}).field == "channel[1][0]"
    assert _field({"channel": [[1, 2.5], [3, 4]]}).field == "channel[0][1]"
    assert _field({"channel": [[1, True], [3, 4]]}).field == "channel[0][1]"
    assert "2 ≤ n ≤ 16" in _field({"channel": [[7]]}).detail
    assert "2 ≤ n ≤ 16" in _field({"channel": [[0] * 32] * 32}).detail
    assert _field({"channel": "159 160"}).field == "channel"
    assert _field({"levels": [1]}).field == "channel"
    assert _field({"channel": SLIDES, "colour": "red"}).field == "colour"
    assert _field({"channel": SLIDES, "levels": [3]}).field == "levels[0]"
    assert _field({"channel": SLIDES, "levels": [0]}).field == "levels[0]"
    assert _field({"channel": SLIDES, "levels": [1, 1]}).field == "levels"
    assert _field({"channel": SLIDES, "levels": []}).field == "levels"
    assert _field({"channel": SLIDES, "rounding": "nearest"}).field == "rounding"
    assert _field({"channel": SLIDES, "tolerance": {"digits": 2}}).field == "tolerance.digits"
    assert _field({"channel": SLIDES, "tolerance": {"places": -1}}).field == "tolerance.places"
    assert _field({"channel": SLIDES, "tolerance": 2}).field == "tolerance"


# -- texts ------------------------------------------------------------------------------------


def test_statements(slides):
    de = KIND.statement(slides, "de")
    en = KIND.statement(slides, "en")
    assert de.text.startswith("Berechnen Sie alle Mip-Map-Stufen des folgenden Rotkanals")
    assert en.text.startswith("Compute all mip-map levels of the following red channel of a 4×4")
    assert "exakt" in de.answer_format and "exactly" in en.answer_format
    (fig,) = de.figures
    assert fig.type == "grid" and fig.data["cells"] == SLIDES
    # the shape example must not be the answer
    assert "158" not in de.answer_format and "128" not in en.answer_format
    some = KIND.statement(KIND.validate({"channel": SLIDES, "levels": [2]}), "de")
    assert "Stufe 2" in some.text
    rounded = KIND.statement(KIND.validate({"channel": SLIDES, "rounding": "floor"}), "en")
    assert "Round every level down" in rounded.text


def test_explain_slides(slides):
    sol = KIND.explain(slides, "en")
    first = sol.steps[0]
    assert first.formula == "C1[0,0] = ¼ (C0[0,0] + C0[0,1] + C0[1,0] + C0[1,1])"
    assert first.substitution == "¼ (159 + 160 + 157 + 156) = 632/4"
    assert first.exact == "158"
    level2 = sol.steps[4]
    assert level2.substitution == "¼ (158 + 133 + 113 + 108) = 512/4" and level2.exact == "128"
    assert sol.answer_exact == "158 133; 113 108; 128"
    assert any(
        "159 133; 114 109; 129" in c and "box filter is recommended" in c for c in sol.conventions
    )
    assert KIND.check(slides, sol.answer_decimal, "en").verdict is Verdict.CORRECT
    de = KIND.explain(slides, "de")
    assert de.steps[0].title == "Stufe 1, Texel [0,0]"


def test_explain_fractional():
    p = KIND.validate({"channel": FRACTIONAL})
    sol = KIND.explain(p, "de")
    assert sol.steps[0].exact == "633/4" and sol.steps[0].decimal == "158,25"
    assert sol.steps[4].exact == "1025/8" and sol.steps[4].decimal == "128,125"
    assert sol.answer_exact == "633/4 533/4; 113 108; 1025/8"
    for text in (sol.answer_exact, sol.answer_decimal):
        assert KIND.check(p, text, "de").verdict is Verdict.CORRECT, text
    half = KIND.explain(KIND.validate({"channel": FRACTIONAL, "rounding": "half-up"}), "en")
    assert half.steps[0].note == "rounded (x.5 up): 158"


# -- generated variants -----------------------------------------------------------------------

GOLDEN = {
    0: {
        "channel": [
            [208, 238, 220, 51],
            [23, 231, 65, 172],
            [230, 239, 245, 246],
            [225, 82, 247, 238],
        ],
        "levels": [1, 2],
        "rounding": "exact",
    },
    1: {
        "channel": [[5, 69, 2, 39], [48, 2, 10, 29], [127, 188, 133, 63], [52, 173, 149, 63]],
        "levels": [1, 2],
        "rounding": "exact",
    },
    2: {
        "channel": [
            [241, 144, 14, 13],
            [126, 185, 17, 8],
            [46, 248, 255, 244],
            [70, 248, 112, 253],
        ],
        "levels": [1, 2],
        "rounding": "exact",
    },
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    params = generate("mipmap", seed).params
    assert params == GOLDEN[seed]


def test_golden_seed_0_key():
    # (208+238+23+231)/4 = 700/4 = 175   (220+51+65+172)/4 = 508/4 = 127
    # (230+239+225+82)/4 = 776/4 = 194   (245+246+247+238)/4 = 976/4 = 244
    # (175+127+194+244)/4 = 740/4 = 185
    assert KIND.expected(GOLDEN[0]).values == (175, 127, 194, 244, 185)


def test_generated_variants_are_integral_and_distinct():
    sizes = set()
    for seed in range(60):
        p = generate("mipmap", seed).params
        n = len(p["channel"])
        sizes.add(n)
        exp = KIND.expected(p)
        assert exp.integer and len(exp.values) == 5
        wrong = KIND.misconceptions(p)
        assert {m.code for m in wrong} >= {
            "gpu-8bit-rounding",
            "from-level-0",
            "sum-not-average",
            "transposed",
        }
        assert distinct_misconceptions(exp, wrong)
    assert 4 in sizes
