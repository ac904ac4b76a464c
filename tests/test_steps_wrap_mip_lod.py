"""The tutor steps of wrap, mipmap and lod (Kind.steps, check_step), and mip-map sheets up to
256×256. Values are computed here independently: by hand, or exactly with fractions."""

from __future__ import annotations

import io
import math
from fractions import Fraction

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict
from cgtutor.kinds.texturing.lod import KIND as LOD
from cgtutor.kinds.texturing.mipmap import KIND as MIP
from cgtutor.kinds.texturing.wrap import KIND as WRAP

F = Fraction

# --------------------------------------------------------------------------------------------
# mipmap: the slides' 4×4 red channel
# --------------------------------------------------------------------------------------------

SLIDES = [
    [159, 160, 133, 133],
    [157, 156, 133, 133],
    [110, 113, 8, 107],
    [116, 113, 208, 109],
]


def _box(grid):
    """2×2 box averages, written out independently of the kind (rows top first)."""
    m = len(grid) // 2
    return [
        [
            F(grid[2 * r][2 * c] + grid[2 * r][2 * c + 1] + grid[2 * r + 1][2 * c]
              + grid[2 * r + 1][2 * c + 1], 4)
            for c in range(m)
        ]
        for r in range(m)
    ]  # fmt: skip


def _mip_params():
    return MIP.validate({"channel": SLIDES})


def test_mipmap_steps_slides():
    p = _mip_params()
    steps = MIP.steps(p)
    assert [s.name for s in steps] == ["L1", "L2", "answer"]
    level1 = _box(SLIDES)
    # (159+160+157+156)/4 = 158, (133·4)/4 = 133, (110+113+116+113)/4 = 113, (8+107+208+109)/4 = 108
    assert level1 == [[158, 133], [113, 108]]
    level2 = _box(level1)
    assert level2 == [[128]]  # (158 + 133 + 113 + 108) / 4 = 512 / 4
    assert list(steps[0].key) == [158, 133, 113, 108]
    assert list(steps[1].key) == [128]
    assert list(steps[2].key) == [158, 133, 113, 108, 128]
    assert MIP.check_step(p, "L1", "158 133 / 113 108", "en").correct
    assert MIP.check_step(p, "L2", "128", "de").correct


def test_mipmap_step_mistakes_at_level_1():
    p = _mip_params()
    # the four texels added, not averaged: 632 532 452 432
    res = MIP.check_step(p, "L1", "632 532; 452 432", "en")
    assert res.code == "sum-not-average" and res.score == 0
    # the top-left texel of each block: 159 133 / 110 8
    res = MIP.check_step(p, "L1", "159 133; 110 8", "en")
    assert res.code == "top-left-texel"
    res = MIP.check_step(p, "L1", "158 113; 133 108", "en")
    assert res.code == "transposed"


def test_mipmap_follow_through_from_own_level_1():
    p = _mip_params()
    own = {"L1": [F(158), F(133), F(113), F(112)]}  # a wrong last texel
    assert MIP.check_step(p, "L1", "158 133 113 112", "en", given={}).verdict is Verdict.PARTIAL
    # (158 + 133 + 113 + 112) / 4 = 516 / 4 = 129, from the student's own level 1
    res = MIP.check_step(p, "L2", "129", "en", given=own)
    assert res.correct and res.basis == ("follow-through",)
    assert not MIP.check_step(p, "L2", "129", "en").correct  # without it: wrong
    # the level-2 step names a mistake made there, from the student's own level 1:
    # sum 158 + 133 + 113 + 112 = 516
    res = MIP.check_step(p, "L2", "516", "en", given=own)
    assert res.code == "sum-not-average"


def test_mipmap_missing_last_level_at_final_step():
    p = _mip_params()
    res = MIP.check_step(p, "answer", "158 133; 113 108", "en")
    assert res.code == "missing-last-level" and not res.correct
    assert MIP.check_step(p, "answer", "158 133; 113 108; 128", "en").correct


def test_mipmap_steps_round_by_the_exercise_rule():
    # 159 161 … : level 1 exact is 633/4 = 158.25 and 533/4 = 133.25; half-up 158, 133
    ch = [row[:] for row in SLIDES]
    ch[0][1] = 161
    ch[1][3] = 134
    p = MIP.validate({"channel": ch, "rounding": "half-up"})
    st = MIP.steps(p)[0]
    assert list(st.key) == [158, 133, 113, 108]
    res = MIP.check_step(p, "L1", "158.25 133.25 113 108", "en")
    assert res.code == "levels-not-rounded"


# --------------------------------------------------------------------------------------------
# mipmap: large textures (n up to 256)
# --------------------------------------------------------------------------------------------

N = 256


def _big():
    return [[(7 * r + 13 * c) % 256 for c in range(N)] for r in range(N)]


def test_mipmap_256_defaults_to_the_smallest_levels():
    ch = _big()
    p = MIP.validate({"channel": ch})
    assert p["levels"] == [4, 5, 6, 7, 8]
    exp = MIP.expected(p)
    assert len(exp.values) == 16**2 + 8**2 + 4**2 + 2**2 + 1
    # level 4 texel [0,0]: the average of the top-left 16×16 block of level 0 (box
    # averages of box averages are block averages); level 8: the average of all texels
    block = sum(ch[r][c] for r in range(16) for c in range(16))
    assert exp.values[0] == F(block, 256)
    total = sum(map(sum, ch))
    assert exp.values[-1] == F(total, N * N)
    # level 5 texel [1,0] (column 1, row 0): columns 32 … 63 of rows 0 … 31
    blk = sum(ch[r][c] for r in range(32) for c in range(32, 64))
    assert exp.values[256 + 1] == F(blk, 32 * 32)
    text = exp.canonical("de")
    assert MIP.check(p, text, "de").correct


def test_mipmap_256_limits_the_answer():
    ch = _big()
    with pytest.raises(SheetError) as err:
        MIP.validate({"channel": ch, "levels": [1]})
    assert err.value.field == "levels" and "16,384" in err.value.detail
    p = MIP.validate({"channel": ch, "levels": [7, 8]})
    assert len(MIP.expected(p).values) == 5
    with pytest.raises(SheetError) as err:
        MIP.validate({"channel": [[0] * 512] * 512})
    assert err.value.field == "channel"


def test_mipmap_256_picture_folds_and_fits_80_columns():
    from rich.console import Console

    from cgtutor.cli.render import figure

    p = MIP.validate({"channel": _big()})
    for lang, word in (("de", "oberen linken 16×16"), ("en", "top-left 16×16")):
        st = MIP.statement(p, lang)
        fig = st.figures[0]
        cells = fig.data["cells"]
        assert len(cells) == 17 and all(len(row) == 17 for row in cells)
        assert cells[0][:3] == [0, 13, 26] and cells[1][0] == 7
        assert cells[0][16] == "…" and cells[16] == ["…"] * 17
        assert word in fig.caption
        con = Console(file=io.StringIO(), width=80, record=True)
        figure(con, fig)
        lines = con.export_text().splitlines()
        assert all(len(line) <= 80 for line in lines)
        assert len(st.answer_format) < 600
    # a 16×16 texture is shown whole
    small = MIP.validate({"channel": [[v % 256 for v in range(16)]] * 16})
    assert len(MIP.statement(small, "en").figures[0].data["cells"]) == 16


def test_mipmap_256_explain_and_steps_stay_small():
    p = MIP.validate({"channel": _big(), "levels": [8]})
    sol = MIP.explain(p, "en")
    # levels 1 … 4 (128 … 16 per side): first texel and a summary each; 5 … 8 texel by texel
    assert len(sol.steps) == 4 * 2 + (64 + 16 + 4 + 1) + 1
    assert all("nan" not in s.substitution for s in sol.steps)
    steps = MIP.steps(p)
    assert [s.name for s in steps] == ["L4", "L5", "L6", "L7", "L8", "answer"]
    assert all(len(s.key) <= 256 for s in steps)


# --------------------------------------------------------------------------------------------
# lod
# --------------------------------------------------------------------------------------------


def _lod():
    # ∂u/∂x = 256·2/96 = 16/3, ∂v/∂y = 256·1/64 = 4: ρ = 16/3 ≈ 5.33, λ = log₂(16/3) ≈ 2.415,
    # d = ⌈2.915⌉ − 1 = 2, d₁ = 2, d₂ = 3, w ≈ 0.415
    return LOD.validate({"texture": [256, 256], "quad": [96, 64], "repeat": [2, 1]})


def test_lod_steps_keys():
    p = _lod()
    steps = LOD.steps(p)
    assert [s.name for s in steps] == ["rho", "lam", "d", "d12", "w", "answer"]
    assert steps[0].key == (F(16, 3),)
    assert abs(steps[1].key[0] - math.log2(16 / 3)) < 1e-12
    assert steps[2].key == (2,) and steps[3].key == (2, 3)
    assert abs(steps[4].key[0] - (math.log2(16 / 3) - 2)) < 1e-12
    assert LOD.check_step(p, "rho", "16/3", "en").correct
    assert LOD.check_step(p, "lam", "2,42", "de").correct


def test_lod_step_mistakes():
    p = _lod()
    # repeat ignored: max(256/96, 256/64) = 4
    assert LOD.check_step(p, "rho", "4.00", "en").code == "repeat-ignored"
    assert LOD.check_step(p, "rho", "0.19", "en").code == "rho-inverted"  # 3/16 = 0.1875
    assert LOD.check_step(p, "lam", "5.33", "en").code == "lambda-not-log"
    # w reversed: 1 − 0.415 = 0.585
    assert LOD.check_step(p, "w", "0.58", "en").code == "weight-reversed"


def test_lod_follow_through():
    p = _lod()
    # the repeat-ignored ρ = 4 at the first step, then λ = log₂ 4 = 2 from it
    res = LOD.check_step(p, "lam", "2.00", "en", given={"rho": [F(4)]})
    assert res.correct and res.basis == ("follow-through",)
    assert not LOD.check_step(p, "lam", "2.00", "en").correct
    # λ = 2.6 (wrong, a slip: 7.7 % off log₂(16/3) = 2.415, within 10 %, issue 21):
    # d = ⌈3.1⌉ − 1 = 3; w = 2.6 − 2 = 0.60
    res = LOD.check_step(p, "d", "3", "en", given={"rho": [F(16, 3)], "lam": [F(26, 10)]})
    assert res.correct and res.basis == ("follow-through",)
    res = LOD.check_step(p, "w", "0.60", "en", given={"lam": [F(26, 10)], "d12": [F(2), F(3)]})
    assert res.correct and res.basis == ("follow-through",)
    # λ = 2.7 is 11.8 % off 2.415 and no named mistake: no evidence, so d = 3 and w = 0.70
    # from it are measured against the key (d = 2, w = 0.42): 0 (credited before issue 21)
    weak = {"rho": [F(16, 3)], "lam": [F(27, 10)]}
    assert LOD.check_step(p, "d", "3", "en", given=weak).score == 0.0
    res = LOD.check_step(p, "w", "0.70", "en", given={"lam": [F(27, 10)], "d12": [F(2), F(3)]})
    assert res.score == 0.0


def test_lod_level_one_is_a_level_not_a_degenerate_value():
    # d = 1 where the key is 2 (a level off by one) is wrong, but not "a 1 that changes
    # nothing": a mip level is a whole number, and 1 is a level like any other
    res = LOD.check_step(_lod(), "d", "1", "en")
    assert not res.correct and res.code != "degenerate"
    assert "identity" not in res.feedback and "whole number" in res.feedback
    assert LOD.check_step(_lod(), "d", "2", "en").correct


# --------------------------------------------------------------------------------------------
# wrap: docs/conventions.md §5's table (w = 4, s = 1.3, −0.2, 2.9, −1.1)
# --------------------------------------------------------------------------------------------


def _wrap():
    return WRAP.validate({"width": 4, "coords": ["1.3", "-0.2", "2.9", "-1.1"]})


def test_wrap_steps_keys():
    p = _wrap()
    names = [s.name for s in WRAP.steps(p)]
    assert names == [
        "repeat_s", "repeat_i", "mirrored_repeat_s", "mirrored_repeat_i",
        "clamp_to_edge_s", "clamp_to_edge_i", "clamp_to_border_i", "answer",
    ]  # fmt: skip
    by = {s.name: s for s in WRAP.steps(p)}
    # REPEAT: s − ⌊s⌋ = 0.3, 0.8, 0.9, 0.9; ⌊s'·4⌋ = 1, 3, 3, 3
    assert by["repeat_s"].key == (F(3, 10), F(8, 10), F(9, 10), F(9, 10))
    assert by["repeat_i"].key == (1, 3, 3, 3)
    # MIRRORED_REPEAT: ⌊1.3⌋ = 1 odd → 0.7; ⌊−0.2⌋ = −1 odd → 0.2; 2.9 → 0.9; −1.1 → 0.9
    assert by["mirrored_repeat_s"].key == (F(7, 10), F(2, 10), F(9, 10), F(9, 10))
    assert by["mirrored_repeat_i"].key == (2, 0, 3, 3)
    # CLAMP_TO_EDGE: clamp(s, 1/8, 7/8)
    assert by["clamp_to_edge_s"].key == (F(7, 8), F(1, 8), F(7, 8), F(1, 8))
    assert by["clamp_to_edge_i"].key == (3, 0, 3, 0)
    assert by["clamp_to_border_i"].key == (-1, -1, -1, -1)
    assert WRAP.check_step(p, "repeat_s", "0,3; 0,8; 0,9; 0,9", "de").correct
    assert WRAP.check_step(p, "clamp_to_border_i", "Rand Rand Rand Rand", "de").correct
    assert WRAP.check_step(p, "answer", "1 3 3 3; 2 0 3 3; 3 0 3 3; b b b b", "en").verdict in (
        Verdict.PARTIAL,
        Verdict.INCORRECT,
    )
    assert WRAP.check_step(p, "answer", "1 3 3 3; 2 0 3 3; 3 0 3 0; b b b b", "en").correct


def test_wrap_step_mistakes():
    p = _wrap()
    # negative s: the digits after the point, 0.2 and 0.1
    assert WRAP.check_step(p, "repeat_s", "0.3 0.2 0.9 0.1", "en").code == "negative-mod"
    assert WRAP.check_step(p, "mirrored_repeat_s", "0.3 0.8 0.9 0.9", "en").code == (
        "repeat-for-mirrored"
    )
    assert WRAP.check_step(p, "clamp_to_border_i", "3 0 3 0", "en").code == (
        "clamp-to-border-as-edge"
    )
    # ⌈s'·4⌉ under REPEAT: ⌈1.2⌉ = 2, ⌈3.2⌉ = 4 → 0, ⌈3.6⌉ = 4 → 0
    assert WRAP.check_step(p, "repeat_i", "2 0 0 0", "en").code == "ceil-not-floor"


def test_wrap_follow_through():
    p = _wrap()
    own = {"repeat_s": [F(3, 10), F(2, 10), F(9, 10), F(1, 10)]}  # the negative-mod s'
    # ⌊0.3·4⌋ = 1, ⌊0.8⌋ = 0, ⌊3.6⌋ = 3, ⌊0.4⌋ = 0: computed right from the wrong s'
    res = WRAP.check_step(p, "repeat_i", "1 0 3 0", "en", given=own)
    assert res.correct and "follow-through" in res.basis
    assert not WRAP.check_step(p, "repeat_i", "1 0 3 0", "en").correct
