"""The atlas kind: atlas coordinates, the texels GL_NEAREST and GL_LINEAR read, clean mip levels.

Every expected value is worked by hand in the comments, from u' = (u₀ + u·w)/W, i = ⌊u'·W⌋,
i₀ = ⌊u'·W − ½⌋ (docs/conventions.md §5, §7) and 2^d-blocks aligned to multiples of 2^d.
"""

from __future__ import annotations

from fractions import Fraction

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.math import atlas as am

F = Fraction
K = get_kind("atlas")

#: 256×256 atlas, 32×32 sub-texture at (64, 128), (u, v) = (0.01, 0.3), padding 2:
#: u'·256 = 64 + 0.32 = 64.32, u' = 201/800; v'·256 = 128 + 9.6 = 137.6, v' = 43/80.
#: NEAREST: (64, 137). LINEAR: ⌊63.82⌋ = 63 (outside: columns 64…95), 64; ⌊137.1⌋ = 137, 138.
#: Mip: offsets 64, 128 and size 32 are multiples of 32, so the 2^d blocks for d ≤ 5 stay in the
#: sub-texture; level 6's block [64, 128) reaches past 64 + 32 + 2 = 98: D = 6 (of 9 levels).
P = {"atlas": [256, 256], "offset": [64, 128], "size": [32, 32], "uv": ["0.01", "0.3"],
     "wrap": "GL_CLAMP_TO_EDGE", "padding": 2}  # fmt: skip
KEY = (F(201, 800), F(43, 80), F(64), F(137), F(63), F(64), F(137), F(138), F(6))


def test_key() -> None:
    assert K.expected(P).values == KEY
    assert K.check(P, "201/800 43/80; 64 137; 63 64 137 138; 6", "en").correct
    assert K.check(P, "0,25125 0,5375; 64 137; 63 64 137 138; 6", "de").correct


@pytest.mark.parametrize(
    ("text", "code"),
    [
        # u' = 0.32/256 = 1/800 → i = 0, LINEAR ⌊−0.18⌋ = −1 clamped to 0, and 0;
        # v' = 9.6/256 = 3/80 → j = 9, LINEAR ⌊9.1⌋ = 9, 10
        ("1/800 3/80; 0 9; 0 0 9 10; 6", "no-offset"),
        # u'·256 = 64.01 → 64, LINEAR ⌊63.51⌋ = 63, 64; v'·256 = 128.3 → 128, 127 128
        ("64.01/256 128.3/256; 64 128; 63 64 127 128; 6", "no-scale"),
        # u' = 64 + 0.32/256 > 1: clamped to the last texel 255 (and LINEAR 255 255)
        ("64.00125 128.0375; 255 255; 255 255 255 255; 6", "offset-not-divided"),
        ("201/800 43/80; 65 138; 63 64 137 138; 6", "texel-off-by-one"),
        # without the −½: ⌊64.32⌋ = 64, 65; ⌊137.6⌋ = 137, 138
        ("201/800 43/80; 64 137; 64 65 137 138; 6", "linear-no-half"),
        # clamped into the sub-texture: 63 → 64
        ("201/800 43/80; 64 137; 64 64 137 138; 6", "linear-inside"),
        ("201/800 43/80; 64 137; 63 64 137 138; 9", "mip-all-clean"),
        # padding 2 alone: 2^d − 1 ≤ 2 for d = 0, 1: two levels
        ("201/800 43/80; 64 137; 63 64 137 138; 2", "alignment-ignored"),
    ],
)
def test_mistakes(text: str, code: str) -> None:
    res = K.check(P, text, "en")
    assert res.code == code and not res.correct, res
    assert res.feedback == K.message(code, "en")


def test_repeat_does_not_repeat_the_sub_texture() -> None:
    """128×128 atlas, 16×16 sub-texture at (32, 0), u = 1.25 under GL_REPEAT: u'·128 = 32 + 20
    = 52, texel 52, outside columns 32…47. Wrapping u in the sub-texture first (0.25) would give
    32 + 4 = 36. v = 0.5: v'·128 = 8, texel 8 (LINEAR ⌊7.5⌋ = 7, 8); u: ⌊51.5⌋ = 51, 52."""
    p = {"atlas": [128, 128], "offset": [32, 0], "size": [16, 16], "uv": ["1.25", "0.5"],
         "wrap": "GL_REPEAT"}  # fmt: skip
    assert K.expected(p).values == (F(13, 32), F(1, 16), F(52), F(8), F(51), F(52), F(7), F(8))
    res = K.check(p, "36/128 1/16; 36 8; 35 36 7 8", "en")
    assert res.code == "repeat-in-subtexture"
    sol = K.explain(p, "en")
    assert any("does not repeat" in s.note for s in sol.steps)


def test_follow_through() -> None:
    """With the student's own u' = 0.3 (wrong): u'·256 = 76.8 → i = 76, LINEAR ⌊76.3⌋ = 76, 77."""
    res = K.check(P, "0.3 43/80; 76 137; 76 77 137 138; 6", "en")
    assert res.verdict is Verdict.PARTIAL
    assert res.basis[:6] == ("wrong", "correct", "follow-through", "correct", "follow-through",
                             "follow-through")  # fmt: skip
    st = K.check_step(P, "nearest", "76 137", "en", given={"uv": [F(3, 10), F(43, 80)]})
    assert st.correct and "follow-through" in st.basis
    assert K.check_step(P, "uv", "1/800 3/80", "en").code == "no-offset"
    assert K.check_step(P, "linear", "64 64 137 138", "en").code == "linear-inside"
    assert [s.name for s in K.steps(P)] == ["uv", "nearest", "linear", "mip", "answer"]


def test_math_clean_levels_by_hand() -> None:
    # offset 66, size 32, padding 2: level 2 blocks [64, 68) … [96, 100) fit [64, 100);
    # level 3's last block [96, 104) does not: 3 levels
    assert am.clean_mip_levels((66, 66), (32, 32), (256, 256), 2) == 3
    # no padding, odd offset: level 1's block [64, 66) holds texel 64 outside [65, 97)
    assert am.clean_mip_levels((65, 64), (32, 32), (256, 256), 0) == 1
    # the whole atlas is the sub-texture: every level is clean
    assert am.clean_mip_levels((0, 0), (64, 64), (64, 64), 0) == 7


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"size": [200, 32]}, "size[0]"),  # 64 + 200 > 256
        ({"wrap": "GL_CLAMP_TO_BORDER"}, "wrap"),
        ({"wrap": "GL_WRAP_AROUND"}, "wrap"),
        ({"atlas": [250, 256], "size": [16, 16]}, "atlas"),  # padding needs powers of two
        ({"uv": ["0.5", "99"]}, "uv"),
        ({"padding": -1}, "padding"),
        ({"filter": "GL_LINEAR"}, "filter"),
        ({"offset": [64]}, "offset"),
    ],
)
def test_validation_names_the_field(change: dict, field: str) -> None:
    with pytest.raises(SheetError) as e:
        K.validate({**P, **change}, exercise="ex2")
    assert e.value.field == field


def test_statement_and_solution() -> None:
    de, en = K.statement(P, "de"), K.statement(P, "en")
    assert "Texturatlas" in de.text and "Padding" in de.text and "atlas" in en.text
    assert "i₀ i₁ j₀ j₁" in en.answer_format
    for lang in ("de", "en"):
        sol = K.explain(P, lang)
        assert K.check(P, sol.answer_decimal, lang).correct
        assert sol.answer_exact == "201/800 43/80; 64 137; 63 64 137 138; 6"
    notes = " ".join(s.note for s in K.explain(P, "en").steps)
    assert "bleed" in notes
