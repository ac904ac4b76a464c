"""Tests of the exercise kind ``mipmap`` (docs/conventions.md §6; the slides' 4×4 red channel)."""

from __future__ import annotations

import json
import os
from fractions import Fraction

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict, distinct_misconceptions
from cgtutor.kinds.texturing.mipmap import KIND
from cgtutor.math import mipmap as mm
from cgtutor.sheets.sheet import generate

#: The generator's shares over these seeds (the full depth: 1,000; the quick depth: 250, the
#: same bounds).
GEN_SEEDS = range(1000 if os.environ.get("CGTUTOR_TEST_DEPTH") == "full" else 250)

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
    # C[i,j]: i the column, j the row, j = 0 the bottom row (the one row convention), written
    # row by row, the top row first: 158 = C1[0,1], 133 = C1[1,1] (column 1 of the top row),
    # 113 = C1[0,0], 108 = C1[1,0]
    assert exp.labels == ("C1[0,1]", "C1[1,1]", "C1[0,0]", "C1[1,0]", "C2[0,0]")
    assert exp.parts == ((0, 1, 2, 3), (4,))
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
    # four values are level 1 without level 2: named (missing-last-level), not wrong-count
    assert KIND.check(slides, "158 133 113 108", "en").code == "missing-last-level"
    assert KIND.check(slides, "158 133 113", "en").code == "wrong-count"
    assert KIND.check(slides, "158 133 ) 113", "en").verdict is Verdict.UNPARSEABLE


def test_missing_last_level(slides):
    """The 1×1 level left out: 4 of the 5 values given, all right: 4/5 of the credit (the
    all-zero answer gets none of the five right, so all five count)."""
    for lang in ("de", "en"):
        res = KIND.check(slides, "158 133 / 113 108", lang)
        assert res.code == "missing-last-level" and res.verdict is Verdict.PARTIAL
        assert res.score == pytest.approx(4 / 5)
        assert res.components == (True, True, True, True, False)
        assert res.basis == ("correct", "correct", "correct", "correct", "wrong")
        assert res.feedback == KIND.message("missing-last-level", lang)
        assert "128" not in res.feedback
    # one given value wrong as well: 3/5, and the feedback names it
    res = KIND.check(slides, "158 133 / 113 100", "en")
    assert res.code == "missing-last-level" and res.score == pytest.approx(3 / 5)
    assert "Not right: C1[1,0]" in res.feedback  # the bottom row's second texel (j = 0)
    # a single asked level cannot be "all levels but the last"
    only1 = KIND.validate({"channel": SLIDES, "levels": [1]})
    assert KIND.check(only1, "158 133", "en").code == "wrong-count"
    # 8×8, levels 2 and 3: level 2 has 2×2 values, level 3 one; four values are level 2
    big = KIND.validate({"channel": [[v for v in row for _ in (0, 1)] for row in SLIDES
                                     for _ in (0, 1)], "levels": [2, 3]})  # fmt: skip
    assert KIND.expected(big).values == SLIDES_KEY  # each texel doubled: the same averages
    assert KIND.check(big, "158 133 113 108", "en").code == "missing-last-level"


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
    # 128.1 is the key to one place where two are asked: imprecise (no credit by default)
    res = KIND.check(p, "158.25 133.25 113 108 128.1", "en")
    assert res.verdict is Verdict.IMPRECISE and res.score == 0
    assert KIND.check(p, "158.25 133.25 113 108 128.5", "en").verdict is Verdict.PARTIAL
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
    # the top-left texel of each block picked, not averaged: C0[0,3] = 159, C0[2,3] = 133,
    # C0[0,1] = 110, C0[2,1] = 8 (j = 0 the bottom row); level 2: the top-left of the
    # top-left, 159
    assert codes["top-left-texel"] == (159, 133, 110, 8, 159)
    # the exact levels are integers, so rounding them changes nothing: not listed
    assert "rounded-levels" not in codes
    assert distinct_misconceptions(
        KIND.expected(slides), KIND.misconceptions(slides), KIND.null_answers(slides)
    )


@pytest.mark.parametrize(
    ("code", "score"),
    [
        # every level changed: nothing
        ("gpu-8bit-rounding", 0.0),
        ("sum-not-average", 0.0),
        ("top-left-texel", 0.0),
        # level 1 only (level 2 = 128 stays): 1 of 5
        ("transposed", 0.2),
        # level 2 only (158 instead of 128): 4 of 5
        ("from-level-0", 0.8),
    ],
)
def test_each_mistake_costs_the_levels_it_changes(slides, code, score):
    exp = KIND.expected(slides)
    (mis,) = [m for m in KIND.misconceptions(slides) if m.code == code]
    res = KIND.check(slides, exp.text_for(mis.values, "en"), "en")
    assert res.code == code and res.score == pytest.approx(score)
    changed = {k for k, (a, b) in enumerate(zip(mis.values, exp.values)) if a != b}
    levels = [set(p) for p in exp.parts]
    for k, b in enumerate(res.basis):
        part = next(p for p in levels if k in p)
        assert (b == "mistake") == bool(part & changed), (code, k, b)


def test_follow_through_from_the_students_own_level():
    # exact: C1[1,0] = 107 instead of 108; level 2 from the student's own level 1:
    # (158 + 133 + 113 + 107)/4 = 511/4 = 127.75 — credited: 4 of 5
    p = KIND.validate({"channel": SLIDES})
    res = KIND.check(p, "158 133 / 113 107 / 127.75", "en")
    assert res.basis == ("correct", "correct", "correct", "wrong", "follow-through")
    assert res.score == pytest.approx(4 / 5)
    assert "credited: C2[0,0]" in res.feedback
    # 128 is the key's value (right, not follow-through); 127 is neither (no rounding asked)
    assert KIND.check(p, "158 133 / 113 107 / 128", "en").basis[4] == "correct"
    assert KIND.check(p, "158 133 / 113 107 / 127", "en").basis[4] == "wrong"
    # under the rounding rule: half-up key 158 133 / 113 108 / 128 (FRACTIONAL, below);
    # 159 134 / 113 108: (159 + 134 + 113 + 108)/4 = 514/4 = 128.5 → half-up 129: credited
    h = KIND.validate({"channel": FRACTIONAL, "rounding": "half-up"})
    res = KIND.check(h, "159 134 / 113 108 / 129", "en")
    assert res.basis == ("wrong", "wrong", "correct", "correct", "follow-through")
    assert res.score == pytest.approx(3 / 5)
    # floor: 128.5 → 128, so 129 does not follow
    f = KIND.validate({"channel": FRACTIONAL, "rounding": "floor"})
    assert KIND.check(f, "159 134 / 113 108 / 129", "en").basis[4] == "wrong"


def test_top_left_texel_and_other_rounding():
    res = KIND.check(KIND.validate({"channel": SLIDES}), "159 133 / 110 8 / 159", "de")
    assert res.code == "top-left-texel" and res.score == 0
    # FRACTIONAL under floor: 633/4 = 158.25 → 158, 533/4 → 133, 113, 108; level 2
    # (158 + 133 + 113 + 108)/4 = 128. Half-up gives the same level 1 (.25 rounds down) —
    # change one texel so that a block averages to x.75:
    #   (159 + 161 + 157 + 158)/4 = 635/4 = 158.75: floor 158, half-up 159
    ch = [row[:] for row in FRACTIONAL]
    ch[1][1] = 158
    f = KIND.validate({"channel": ch, "rounding": "floor"})
    assert KIND.expected(f).values == (158, 133, 113, 108, 128)
    # half-up instead: 159 133 / 113 108, (159 + 133 + 113 + 108)/4 = 513/4 = 128.25 → 128
    assert _codes(f)["other-rounding"] == (159, 133, 113, 108, 128)
    assert KIND.check(f, "159 133 / 113 108 / 128", "en").code == "other-rounding"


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


def test_transposed_message_follows_the_slides_index():
    de, en = KIND.messages["transposed"]
    assert "i die Spalte" in de and "j die Zeile" in de
    assert "i is the column" in en and "j the row" in en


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
    assert "2 ≤ n ≤ 256" in _field({"channel": [[7]]}).detail
    assert "2 ≤ n ≤ 256" in _field({"channel": [[0] * 512] * 512}).detail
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
    # the index convention of the slides is stated, and the answer's order
    assert "column i and row j" in en.text and "row j = 0 lies at the bottom" in en.text
    assert fig.data["origin"] == "bottom-left"  # its rows labelled 3, 2, 1, 0
    assert "Spalte i und Zeile j" in de.text and "oberste Zeile zuerst" in de.answer_format


def test_explain_slides(slides):
    sol = KIND.explain(slides, "en")
    first = sol.steps[0]
    # the slides' formula C1[i,j] = ¼ (C0[2i,2j] + C0[2i+1,2j] + C0[2i,2j+1] + C0[2i+1,2j+1]),
    # i the column, j = 0 the bottom row: the top-left texel of level 1 is C1[0,1], from rows
    # j = 2 (157 156, the second row written) and j = 3 (159 160, the top row)
    assert first.formula == "C1[0,1] = ¼ (C0[0,2] + C0[1,2] + C0[0,3] + C0[1,3])"
    assert first.substitution == "¼ (157 + 156 + 159 + 160) = 632/4"
    assert first.exact == "158"
    # C1[1,1]: column 1 of the top row, the top-right block (all 133)
    assert sol.steps[1].formula == "C1[1,1] = ¼ (C0[2,2] + C0[3,2] + C0[2,3] + C0[3,3])"
    assert sol.steps[1].substitution == "¼ (133 + 133 + 133 + 133) = 532/4"
    # C1[0,0]: the bottom-left block, rows j = 0 (116 113) and j = 1 (110 113)
    assert sol.steps[2].formula == "C1[0,0] = ¼ (C0[0,0] + C0[1,0] + C0[0,1] + C0[1,1])"
    assert sol.steps[2].substitution == "¼ (116 + 113 + 110 + 113) = 452/4"
    level2 = sol.steps[4]
    # C2[0,0] = ¼ (C1[0,0] + C1[1,0] + C1[0,1] + C1[1,1]): the bottom row of level 1 first
    assert level2.substitution == "¼ (113 + 108 + 158 + 133) = 512/4" and level2.exact == "128"
    assert sol.answer_exact == "158 133; 113 108; 128"
    # said once: in the convention step's note (not again among the conventions, issue 21)
    said = [*sol.conventions, *(s.note for s in sol.steps)]
    assert [c for c in said if "159 133; 114 109; 129" in c and "box filter is recommended" in c]
    assert len([c for c in said if "box filter is recommended" in c]) == 1
    assert KIND.check(slides, sol.answer_decimal, "en").verdict is Verdict.CORRECT
    de = KIND.explain(slides, "de")
    assert de.steps[0].title == "Stufe 1, Texel [0,1]"  # the top-left texel: j = 1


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
            [197, 187, 242, 117],
            [177, 53, 149, 96],
            [36, 128, 193, 25],
            [69, 175, 63, 204],
        ],
        "levels": [1, 2],
        "rounding": "floor",
    },
    1: {
        "channel": [[9, 66, 0, 21], [60, 25, 59, 224], [0, 86, 2, 201], [131, 11, 4, 205]],
        "levels": [1, 2],
        "rounding": "exact",
    },
    2: {
        "channel": [
            [44, 42, 23, 156],
            [22, 32, 120, 189],
            [162, 188, 41, 54],
            [210, 248, 19, 50],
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
    # rounded down ("floor"), level by level:
    # (197+187+177+53)/4 = 614/4 = 153.5 → 153   (242+117+149+96)/4 = 604/4 = 151
    # (36+128+69+175)/4 = 408/4 = 102            (193+25+63+204)/4 = 485/4 = 121.25 → 121
    # (153+151+102+121)/4 = 527/4 = 131.75 → 131
    assert KIND.expected(GOLDEN[0]).values == (153, 151, 102, 121, 131)
    assert "Round every level down" in KIND.statement(GOLDEN[0], "en").text
    # not rounded: 307/2 151 / 102 485/4, and (614/4 + 604/4 + 408/4 + 485/4)/4 = 2111/16
    assert _codes(GOLDEN[0])["levels-not-rounded"] == (
        Fraction(307, 2),
        151,
        102,
        Fraction(485, 4),
        Fraction(2111, 16),
    )


def test_generated_variants_round_sometimes_and_tell_mistakes_apart():
    rounded = 0
    for seed in GEN_SEEDS:
        p = generate("mipmap", seed).params
        exp = KIND.expected(p)
        assert exp.integer and len(exp.values) == 5
        wrong = KIND.misconceptions(p)
        nulls = KIND.null_answers(p)
        assert distinct_misconceptions(exp, wrong, nulls), seed
        codes = {m.code for m in wrong}
        assert {"from-level-0", "sum-not-average", "transposed", "top-left-texel"} <= codes
        for mis in wrong:
            assert KIND.check(p, exp.text_for(mis.values, "en"), "en").code == mis.code
        if p["rounding"] == "exact":
            assert "gpu-8bit-rounding" in codes
            assert mm.integral_levels(p["channel"])
        else:
            rounded += 1
            # averages that are not whole numbers, and the rule stated
            assert "levels-not-rounded" in codes
            exact = mm.pyramid(p["channel"])
            d = p["levels"][0]
            assert sum(v.denominator != 1 for row in exact[d] for v in row) >= 1, seed
            text = KIND.statement(p, "en").text
            assert "Round every level" in text, seed
        assert KIND.check(p, exp.text_for([0] * len(exp.values), "en"), "en").score == 0
    assert 0.25 < rounded / len(GEN_SEEDS) < 0.42
