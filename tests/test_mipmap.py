"""Tests for cgtutor.math.mipmap (docs/conventions.md §6; OpenGL 4.6 §8.14.1 and §8.14.3).

Every expected value is worked by hand in a comment, quoted from docs/conventions.md, or computed
independently (fractions, or a plain-Python loop written here).
"""

from __future__ import annotations

import doctest
import math
import random
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from cgtutor.errors import DomainError
from cgtutor.math import mipmap
from cgtutor.math.mipmap import (
    DEFAULT_MAX_LOD,
    DEFAULT_MIN_LOD,
    MipFilter,
    MipSelection,
    NonPowerOfTwo,
    Rounding,
    box_reduce,
    integral_levels,
    level_count,
    level_sizes,
    lod,
    make_integral_channel,
    mesa_u8_pyramid,
    pyramid,
    pyramid_float,
    scale_factor,
    scale_factor_st,
    select_mip,
    texture_lod,
)

#: texture_lod against the independent math.log2: one log2 of a correctly rounded ρ, a few ulps.
LOG2_REL = 1e-15
#: texture_lod against lod(scale_factor(...)), two paths to one λ over every derivative
#: hypothesis draws (5e-324 to 1.8e308): λ is clamped to [min_lod, max_lod], and 1e-12 absolute
#: is far below any level decision.
LAMBDA_ABS = 1e-12

# The slides' 4×4 red channel (docs/conventions.md §6), rows top to bottom.
SLIDES_RED = [
    [159, 160, 133, 133],
    [157, 156, 133, 133],
    [110, 113, 8, 107],
    [116, 113, 208, 109],
]


def as_ints(level: tuple[tuple[Fraction, ...], ...]) -> list[list[int]]:
    """Integer view of an exact level; fails loudly if any entry is fractional."""
    assert all(v.denominator == 1 for row in level for v in row)
    return [[int(v) for v in row] for row in level]


# --- the slides' example -------------------------------------------------------------------


def test_slides_exact_pyramid() -> None:
    levels = pyramid(SLIDES_RED)
    assert len(levels) == 3
    assert as_ints(levels[0]) == SLIDES_RED
    # Level 1, by hand:
    #   (159 + 160 + 157 + 156) / 4 = 632 / 4 = 158
    #   (133 + 133 + 133 + 133) / 4 = 532 / 4 = 133
    #   (110 + 113 + 116 + 113) / 4 = 452 / 4 = 113
    #   (8 + 107 + 208 + 109) / 4   = 432 / 4 = 108
    assert as_ints(levels[1]) == [[158, 133], [113, 108]]
    # Level 2: (158 + 133 + 113 + 108) / 4 = 512 / 4 = 128.
    assert levels[2] == ((Fraction(128),),)
    assert all(isinstance(v, Fraction) for lv in levels for row in lv for v in row)


def test_slides_float_pyramid_matches_hand_values() -> None:
    levels = pyramid_float(SLIDES_RED)
    assert levels[1].tolist() == [[158.0, 133.0], [113.0, 108.0]]  # as worked above
    assert levels[2].tolist() == [[128.0]]
    assert all(lv.dtype == np.float64 for lv in levels)


def test_slides_mesa_u8_model() -> None:
    # docs/conventions.md §6, blend(a, b) = (128a + 128b + 128) >> 8 = ⌊(a + b + 1) / 2⌋:
    #   block 1: rows 159,160 -> 160 and 157,156 -> 157; then 160,157 -> 159
    #   block 2: 133 everywhere -> 133
    #   block 3: 110,113 -> 112 and 116,113 -> 115; then 112,115 -> 114
    #   block 4: 8,107 -> 58 and 208,109 -> 159; then 58,159 -> 109
    #   level 2: 159,133 -> 146 and 114,109 -> 112; then 146,112 -> 129
    levels = mesa_u8_pyramid(np.array(SLIDES_RED, dtype=np.uint8))
    assert [lv.dtype for lv in levels] == [np.uint8] * 3
    assert levels[0].tolist() == SLIDES_RED
    assert levels[1].tolist() == [[159, 133], [114, 109]]
    assert levels[2].tolist() == [[129]]


def test_slides_levels_are_integral() -> None:
    # Level 1 and level 2 above are integers.
    assert integral_levels(SLIDES_RED)


# --- sizes and level counts ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("width", "height", "expected"),
    [
        (1, None, 1),  # 1 = 2^0: k + 1 = 1
        (2, None, 2),
        (4, None, 3),  # the slides: 4 = 2^2, 3 levels
        (256, None, 9),  # 2^8 -> 9
        (8, 2, 4),  # 8×2, 4×1, 2×1, 1×1
        (1, 16, 5),  # 1×16, 1×8, 1×4, 1×2, 1×1
    ],
)
def test_level_count_powers_of_two(width: int, height: int | None, expected: int) -> None:
    assert level_count(width, height) == expected


def test_level_count_floor_rule() -> None:
    # 5×3 -> 2×1 -> 1×1 (⌊5/2⌋ = 2, ⌊3/2⌋ = 1; then ⌊2/2⌋ = 1, max(1, 0) = 1)
    assert level_count(5, 3, npot=NonPowerOfTwo.FLOOR) == 3
    # 6 -> 3 -> 1
    assert level_count(6, npot="floor") == 3
    # 7 -> 3 -> 1
    assert level_count(7, npot="floor") == 3


def test_level_sizes() -> None:
    assert level_sizes(5, 3, npot="floor") == [(5, 3), (2, 1), (1, 1)]
    assert level_sizes(8, 2) == [(8, 2), (4, 1), (2, 1), (1, 1)]
    assert level_sizes(4) == [(4, 4), (2, 2), (1, 1)]


def test_npot_error_names_the_size() -> None:
    with pytest.raises(DomainError, match=r"5×3 is not a power of two") as info:
        level_count(5, 3)
    assert "width 5 and height 3" in str(info.value)
    with pytest.raises(DomainError, match=r"6×8 .*\(width 6 is not"):
        level_count(6, 8)
    channel = [[1, 2, 3]] * 2  # 3 wide, 2 tall
    for call in (
        lambda: pyramid(channel),
        lambda: pyramid_float(channel),
        lambda: mesa_u8_pyramid(channel),
        lambda: box_reduce(channel),
        lambda: integral_levels(channel),
    ):
        with pytest.raises(DomainError, match=r"3×2 is not a power of two"):
            call()


@pytest.mark.parametrize("bad", [0, -4, 2.0, True, "4"])
def test_bad_sizes(bad: object) -> None:
    with pytest.raises(DomainError):
        level_count(bad)  # type: ignore[arg-type]


def test_npot_floor_values_by_hand() -> None:
    # 3 wide, 5 tall. Level 1 is 1×2: the 2×2 blocks at (0,0) and (2,0); column 2 and row 4
    # are left over and ignored.
    channel = [[1, 2, 3], [4, 5, 6], [7, 8, 9], [1, 1, 1], [2, 2, 2]]
    levels = pyramid(channel, npot="floor")
    # (1 + 2 + 4 + 5) / 4 = 12 / 4 = 3;  (7 + 8 + 1 + 1) / 4 = 17/4
    assert levels[1] == ((Fraction(3),), (Fraction(17, 4),))
    # 1×2 -> 1×1: width stays 1, average of two: (3 + 17/4) / 2 = (29/4) / 2 = 29/8
    assert levels[2] == ((Fraction(29, 8),),)
    floats = pyramid_float(channel, npot="floor")
    assert [f.tolist() for f in floats[1:]] == [[[3.0], [4.25]], [[3.625]]]


def test_npot_floor_5x3_sizes_through_pyramid() -> None:
    channel = np.arange(15).reshape(3, 5)  # 5 wide, 3 tall
    shapes = [np.array(lv, dtype=object).shape for lv in pyramid(channel, npot="floor")]
    assert shapes == [(3, 5), (1, 2), (1, 1)]  # (rows, columns): 5×3 -> 2×1 -> 1×1
    assert [lv.shape for lv in pyramid_float(channel, npot="floor")] == shapes


# --- rounding policies ---------------------------------------------------------------------


def test_rounding_one_step_by_hand() -> None:
    # (1 + 2 + 2 + 2) / 4 = 7/4 = 1.75: half-up -> 2, floor -> 1
    c = [[1, 2], [2, 2]]
    assert box_reduce(c) == ((Fraction(7, 4),),)
    assert box_reduce(c, rounding=Rounding.HALF_UP) == ((Fraction(2),),)
    assert box_reduce(c, rounding="floor") == ((Fraction(1),),)
    # (0 + 1 + 1 + 0) / 4 = 1/2 exactly: half-up -> ⌊1/2 + 1/2⌋ = 1, floor -> 0
    c = [[0, 1], [1, 0]]
    assert box_reduce(c, rounding="half-up") == ((Fraction(1),),)
    assert box_reduce(c, rounding="floor") == ((Fraction(0),),)
    # (−1 + 0 + 0 − 1) / 4 = −1/2: half-up goes towards +∞ -> ⌊0⌋ = 0, floor -> −1
    c = [[-1, 0], [0, -1]]
    assert box_reduce(c, rounding="half-up") == ((Fraction(0),),)
    assert box_reduce(c, rounding="floor") == ((Fraction(-1),),)


def test_rounding_is_applied_before_the_next_level() -> None:
    channel = [
        [1, 2, 1, 2],
        [1, 2, 1, 2],
        [1, 1, 1, 1],
        [1, 1, 1, 1],
    ]
    # Exact: level 1 = (1+2+1+2)/4 = 3/2, 3/2 / (1+1+1+1)/4 = 1, 1;
    #        level 2 = (3/2 + 3/2 + 1 + 1) / 4 = 5 / 4.
    exact = pyramid(channel)
    assert exact[1] == ((Fraction(3, 2), Fraction(3, 2)), (Fraction(1), Fraction(1)))
    assert exact[2] == ((Fraction(5, 4),),)
    # Half-up: level 1 = 2, 2 / 1, 1; level 2 = (2 + 2 + 1 + 1) / 4 = 3/2 -> 2.
    # (Rounding only the exact 5/4 at the end would give 1: the policy is per level.)
    half = pyramid(channel, rounding="half-up")
    assert as_ints(half[1]) == [[2, 2], [1, 1]]
    assert as_ints(half[2]) == [[2]]
    # Floor: level 1 = 1, 1 / 1, 1; level 2 = 1.
    floor = pyramid(channel, rounding=Rounding.FLOOR)
    assert as_ints(floor[1]) == [[1, 1], [1, 1]]
    assert as_ints(floor[2]) == [[1]]


def test_level_zero_is_never_rounded() -> None:
    channel = [[Fraction(1, 2), Fraction(3, 2)], [Fraction(1, 2), Fraction(1, 2)]]
    levels = pyramid(channel, rounding="floor")
    assert levels[0] == tuple(tuple(row) for row in channel)
    # (1/2 + 3/2 + 1/2 + 1/2) / 4 = 3 / 4 -> floor 0
    assert levels[1] == ((Fraction(0),),)


def test_bad_rounding_name() -> None:
    with pytest.raises(DomainError, match=r"rounding policy must be one of"):
        pyramid(SLIDES_RED, rounding="nearest")


# --- exact inputs and rectangles -----------------------------------------------------------


def test_exact_input_types() -> None:
    from decimal import Decimal

    # 0.1 is taken exactly as the binary float it is; Decimal('0.1') as 1/10.
    lv = box_reduce([[Decimal("0.1"), 0], [0, 0]])
    assert lv == ((Fraction(1, 40),),)  # (1/10) / 4
    lv = box_reduce([[0.5, 0.25], [Fraction(1, 4), np.int64(1)]])
    assert lv == ((Fraction(1, 2),),)  # (1/2 + 1/4 + 1/4 + 1) / 4 = 2 / 4


def test_rectangular_and_one_wide() -> None:
    # 4 wide, 2 tall -> 2×1 -> 1×1
    c = [[1, 3, 5, 7], [1, 3, 5, 9]]
    levels = pyramid(c)
    # (1 + 3 + 1 + 3) / 4 = 2;  (5 + 7 + 5 + 9) / 4 = 26/4 = 13/2
    assert levels[1] == ((Fraction(2), Fraction(13, 2)),)
    # height is 1 now: (2 + 13/2) / 2 = 17/4
    assert levels[2] == ((Fraction(17, 4),),)
    # A column, 1 wide and 4 tall: (1 + 2)/2 = 3/2, (4 + 7)/2 = 11/2; then (3/2 + 11/2)/2 = 7/2
    col = [[1], [2], [4], [7]]
    assert pyramid(col)[1:] == [((Fraction(3, 2),), (Fraction(11, 2),)), ((Fraction(7, 2),),)]
    assert [lv.tolist() for lv in pyramid_float(col)[1:]] == [[[1.5], [5.5]], [[3.5]]]
    assert [lv.tolist() for lv in pyramid_float(c)[1:]] == [[[2.0, 6.5]], [[4.25]]]


@pytest.mark.parametrize(
    "bad",
    [
        [],
        [[]],
        [[1, 2], [3]],
        [[1, "x"], [3, 4]],
        [[1, float("nan")], [3, 4]],
        [[1, True], [3, 4]],
        "abcd",
        np.zeros((2, 2, 2)),
    ],
)
def test_bad_exact_channels(bad: object) -> None:
    with pytest.raises(DomainError):
        pyramid(bad)


def test_one_by_one_has_no_next_level() -> None:
    with pytest.raises(DomainError, match=r"1×1 level is the last"):
        box_reduce([[5]])
    assert pyramid([[5]]) == [((Fraction(5),),)]


# --- max_level: only what is asked is computed ---------------------------------------------


def test_max_level_skips_exact_levels(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[int] = []
    real = mipmap.box_reduce

    def counting(level: object, **kw: object) -> object:
        calls.append(1)
        return real(level, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(mipmap, "box_reduce", counting)
    levels = mipmap.pyramid(np.ones((8, 8), dtype=int), max_level=1)
    assert len(levels) == 2 and len(calls) == 1
    calls.clear()
    assert len(mipmap.pyramid(np.ones((8, 8), dtype=int), max_level=0)) == 1
    assert calls == []


def test_max_level_skips_float_levels(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[tuple[int, ...]] = []
    real = mipmap._reduce_float

    def counting(a: np.ndarray) -> np.ndarray:
        calls.append(a.shape)
        return real(a)

    monkeypatch.setattr(mipmap, "_reduce_float", counting)
    levels = mipmap.pyramid_float(np.ones((2, 64, 64)), max_level=2)
    assert [lv.shape for lv in levels] == [(2, 64, 64), (2, 32, 32), (2, 16, 16)]
    assert calls == [(2, 64, 64), (2, 32, 32)]


@pytest.mark.parametrize("bad", [-1, 3, 1.0])
def test_max_level_out_of_range(bad: Any) -> None:
    # the slides' texture has levels 0, 1, 2
    for fn in (pyramid, pyramid_float, mesa_u8_pyramid):
        with pytest.raises(DomainError):
            fn(SLIDES_RED, max_level=bad)


def test_mesa_max_level() -> None:
    levels = mesa_u8_pyramid(SLIDES_RED, max_level=1)
    assert [lv.tolist() for lv in levels] == [SLIDES_RED, [[159, 133], [114, 109]]]


# --- the fast path against the exact one ---------------------------------------------------


@st.composite
def u8_textures(draw: st.DrawFn, max_k: int = 5) -> np.ndarray:
    kx = draw(st.integers(0, max_k))
    ky = draw(st.integers(0, max_k))
    return draw(hnp.arrays(np.int64, (2**ky, 2**kx), elements=st.integers(0, 255)))


@settings(deadline=None, max_examples=60)
@given(u8_textures())
def test_float_pyramid_equals_exact_pyramid(tex: np.ndarray) -> None:
    exact = pyramid(tex)
    fast = pyramid_float(tex)
    assert len(fast) == len(exact)
    for f, e in zip(fast, exact):
        # A sum of four dyadic 8-bit-derived values, divided by 4, is exact in float64.
        assert f.tolist() == [[float(v) for v in row] for row in e]


def mesa_reference(tex: list[list[int]]) -> list[list[list[int]]]:
    """Plain-Python loop version of docs/conventions.md §6's Mesa model (independent of the
    module)."""

    def blend(a: int, b: int) -> int:
        return (128 * a + 128 * b + 128) >> 8

    levels = [tex]
    while len(levels[-1]) > 1 or len(levels[-1][0]) > 1:
        c = levels[-1]
        h, w = len(c), len(c[0])
        nxt = []
        for i in range(max(1, h // 2)):
            row = []
            for j in range(max(1, w // 2)):
                rows = [2 * i, 2 * i + 1] if h > 1 else [i]
                cols = [2 * j, 2 * j + 1] if w > 1 else [j]
                horiz = [blend(c[r][cols[0]], c[r][cols[-1]]) if w > 1 else c[r][j] for r in rows]
                row.append(blend(horiz[0], horiz[1]) if h > 1 else horiz[0])
            nxt.append(row)
        levels.append(nxt)
    return levels


@settings(deadline=None, max_examples=60)
@given(u8_textures())
def test_mesa_matches_loop_reference(tex: np.ndarray) -> None:
    got = [lv.tolist() for lv in mesa_u8_pyramid(tex.astype(np.uint8))]
    assert got == mesa_reference(tex.tolist())


def test_batch_axis_float_and_mesa() -> None:
    rng = np.random.default_rng(12345)
    batch = rng.integers(0, 256, size=(3, 2, 8, 4))
    fast = pyramid_float(batch)
    mesa = mesa_u8_pyramid(batch)
    assert [lv.shape for lv in fast] == [(3, 2, 8, 4), (3, 2, 4, 2), (3, 2, 2, 1), (3, 2, 1, 1)]
    for idx in np.ndindex(3, 2):
        single = pyramid(batch[idx])
        for d, lv in enumerate(single):
            assert fast[d][idx].tolist() == [[float(v) for v in row] for row in lv]
        assert [m[idx].tolist() for m in mesa] == mesa_reference(batch[idx].tolist())


def test_float_pyramid_rejects_bad_input() -> None:
    with pytest.raises(DomainError, match=r"NaN or infinite"):
        pyramid_float([[1.0, np.inf], [0.0, 0.0]])
    with pytest.raises(DomainError, match=r"shape \(\.\.\., height, width\)"):
        pyramid_float([1.0, 2.0])
    with pytest.raises(DomainError, match=r"real numbers"):
        pyramid_float([["a", "b"], ["c", "d"]])


@pytest.mark.parametrize("bad", [[[256, 0], [0, 0]], [[-1, 0], [0, 0]], [[0.5, 0], [0, 0]]])
def test_mesa_rejects_non_u8(bad: list[list[float]]) -> None:
    with pytest.raises(DomainError, match=r"whole numbers from 0 to 255"):
        mesa_u8_pyramid(bad)


# --- integral channels for exercise generators ---------------------------------------------


def test_integral_levels_by_hand() -> None:
    assert integral_levels([[1, 3], [2, 2]])  # (1+3+2+2)/4 = 8/4 = 2
    assert not integral_levels([[1, 2], [2, 2]])  # 7/4
    assert not integral_levels([[Fraction(1, 2), 1], [1, Fraction(3, 2)]])  # level 0 fractional
    # level 1 integral (2, 2, 2, 3), level 2 = 9/4 not
    assert not integral_levels([[2, 2, 2, 2], [2, 2, 2, 2], [2, 2, 3, 3], [2, 2, 3, 3]])


@pytest.mark.parametrize(
    ("n", "low", "high"), [(1, 0, 255), (2, 0, 255), (8, 0, 255), (16, 0, 255), (8, 10, 12)]
)
def test_make_integral_channel_many_seeds(n: int, low: int, high: int) -> None:
    channels = set()
    for seed in range(40):
        ch = make_integral_channel(random.Random(seed), n, low, high)
        assert len(ch) == n and all(len(row) == n for row in ch)
        assert all(type(v) is int and low <= v <= high for row in ch for v in row)
        assert integral_levels(ch)
        channels.add(ch)
    # 40 seeds draw the top value alone from ≥ 3 values: they cannot all coincide.
    assert len(channels) > 1


def test_make_integral_channel_edge_ranges() -> None:
    assert make_integral_channel(random.Random(1), 4, 7, 7) == ((7,) * 4,) * 4
    ch = make_integral_channel(random.Random(2), 32, 250, 255)
    assert integral_levels(ch) and min(map(min, ch)) >= 250 and max(map(max, ch)) <= 255


def test_make_integral_channel_is_deterministic_and_uses_only_rng() -> None:
    random.seed(99)
    np.random.seed(99)
    a = make_integral_channel(random.Random(2024), 8)
    b = make_integral_channel(random.Random(2024), 8)
    assert a == b
    # The global generators were not advanced: their next draws are those right after seeding.
    py_next, np_next = random.random(), np.random.random()
    random.seed(99)
    np.random.seed(99)
    assert (py_next, np_next) == (random.random(), np.random.random())


def test_make_integral_channel_errors() -> None:
    with pytest.raises(DomainError, match=r"not a power of two"):
        make_integral_channel(random.Random(0), 6)
    with pytest.raises(DomainError, match=r"low = 5 is greater than high = 4"):
        make_integral_channel(random.Random(0), 4, 5, 4)
    with pytest.raises(TypeError, match=r"random.Random"):
        make_integral_channel(np.random.default_rng(0), 4)  # type: ignore[arg-type]


# --- level of detail -----------------------------------------------------------------------


def test_scale_factor_by_hand() -> None:
    # x: √(3² + 4²) = √25 = 5;  y: √(0² + 2²) = 2;  ρ = max(5, 2) = 5
    assert scale_factor(3.0, 4.0, 0.0, 2.0) == 5.0
    # x: √(1 + 0) = 1;  y: √(6² + 8²) = 10
    assert scale_factor(1, 0, 6, 8) == 10.0
    assert scale_factor(0, 0, 0, 0) == 0.0
    out = scale_factor(np.array([3.0, 0.0]), 4.0, 0.0, np.array([2.0, 7.0]))
    assert isinstance(out, np.ndarray) and out.tolist() == [5.0, 7.0]


def test_scale_factor_st_by_hand() -> None:
    # 256×128 texture; one pixel step in x moves s by 1/32 -> u by 256/32 = 8 texels;
    # a step in y moves t by 1/64 -> v by 128/64 = 2 texels. ρ = max(8, 2) = 8, λ = log2 8 = 3.
    rho = scale_factor_st(1 / 32, 0.0, 0.0, 1 / 64, 256, 128)
    assert rho == 8.0
    assert lod(rho) == 3.0
    # diagonal: du/dx = 64·(3/64) = 3, dv/dx = 64·(4/64) = 4 -> 5
    assert scale_factor_st(3 / 64, 4 / 64, 0, 0, 64, 64) == 5.0


def test_lod_by_hand() -> None:
    assert lod(1.0) == 0.0  # log2 1 = 0: one texel per pixel
    assert lod(8.0) == 3.0
    assert lod(0.25) == -2.0  # magnification
    assert lod(8.0, bias=0.5) == 3.5
    assert lod(8.0, max_lod=2.0) == 2.0
    assert lod(8.0, min_lod=4.0, max_lod=5.0) == 4.0
    # λ = log2 5 for the ρ = 5 example; compare with the independent math.log2
    assert texture_lod(3.0, 4.0, 0.0, 2.0) == pytest.approx(math.log2(5), rel=LOG2_REL, abs=0)
    assert np.asarray(lod(np.array([1.0, 2.0, 4.0]))).tolist() == [0.0, 1.0, 2.0]


def test_lod_rho_zero_is_magnification_not_nan() -> None:
    lam = lod(0.0)
    assert lam == DEFAULT_MIN_LOD  # log2 0 = −∞, clamped to GL's initial min LOD −1000
    assert select_mip(lam, 3, "linear") == MipSelection(0, 0, 0.0, True)
    assert texture_lod(0, 0, 0, 0) == DEFAULT_MIN_LOD
    assert lod(0.0, bias=5.0, min_lod=-3.0) == -3.0
    assert lod(np.inf) == DEFAULT_MAX_LOD


@pytest.mark.parametrize(
    "call",
    [
        lambda: lod(-1.0),
        lambda: lod(float("nan")),
        lambda: lod(1.0, bias=float("nan")),
        lambda: lod(1.0, min_lod=2.0, max_lod=1.0),
        lambda: lod(1.0, min_lod=-math.inf),
        lambda: scale_factor(float("nan"), 0, 0, 0),
        lambda: scale_factor(math.inf, 0, 0, 0),
        lambda: scale_factor(1.5e308, 1.5e308, 0, 0),  # ρ = √2·1.5e308 ≈ 2.1e308 overflows
        lambda: scale_factor_st(1e307, 0, 0, 0, 4096, 4096),
        lambda: texture_lod(0, 0, math.inf, 0),
    ],
)
def test_lod_domain_errors(call: object) -> None:
    with pytest.raises(DomainError):
        call()  # type: ignore[operator]


derivative = st.one_of(
    st.just(0.0),
    st.just(-0.0),
    st.sampled_from([5e-324, 1e-300, 1e300, 1.7976931348623157e308, -1e308]),
    st.floats(allow_nan=False, allow_infinity=False),
)


@settings(deadline=None, max_examples=200)
@given(derivative, derivative, derivative, derivative, st.integers(1, 12))
def test_no_nan_ever(a: float, b: float, c: float, d: float, k: int) -> None:
    lam = texture_lod(a, b, c, d)
    assert math.isfinite(lam) and DEFAULT_MIN_LOD <= lam <= DEFAULT_MAX_LOD
    try:
        rho = scale_factor(a, b, c, d)
    except DomainError:
        # only when ρ itself exceeds float64 (max ≈ 1.798e308): the largest component must
        # then be above 1.798e308 / √2 ≈ 1.27e308
        assert max(map(abs, (a, b, c, d))) > 1.2e308
    else:
        assert math.isfinite(rho) and rho >= 0
        lam2 = lod(rho)
        assert math.isfinite(lam2)
        if rho > 0 and rho != math.inf:
            assert lam == pytest.approx(lam2, abs=LAMBDA_ABS)
    for mode in MipFilter:
        sel = select_mip(lam, k, mode)
        assert 0 <= sel.level0 <= sel.level1 <= k - 1
        assert 0.0 <= sel.weight < 1.0 and not math.isnan(sel.weight)


# --- level selection -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("lam", "count", "expected"),
    [
        # GL 4.6 §8.14.3, *_MIPMAP_NEAREST: d = 0 for λ ≤ ½, else ⌈λ + ½⌉ − 1, at most q
        (0.25, 3, 0),
        (0.5, 3, 0),  # boundary: λ ≤ ½ -> base level
        (0.5000001, 3, 1),  # ⌈1.0000001⌉ − 1 = 1
        (1.0, 3, 1),  # ⌈1.5⌉ − 1 = 1
        (1.5, 3, 1),  # ⌈2.0⌉ − 1 = 1 (halves round down)
        (1.5000001, 3, 2),  # ⌈2.0000001⌉ − 1 = 2
        (2.5, 3, 2),  # q = 2; λ = q + ½ -> ⌈3⌉ − 1 = 2
        (2.6, 3, 2),  # beyond q + ½ -> q
        (40.0, 3, 2),
        (math.inf, 3, 2),
        (1.2, 1, 0),  # a single level: always level 0
    ],
)
def test_select_mip_nearest(lam: float, count: int, expected: int) -> None:
    assert select_mip(lam, count, MipFilter.NEAREST) == MipSelection(expected, expected, 0.0, False)


@pytest.mark.parametrize(
    ("lam", "count", "expected"),
    [
        # GL 4.6 §8.14.3, *_MIPMAP_LINEAR: ⌊λ⌋ and ⌊λ⌋ + 1, weight frac(λ); both q when λ ≥ q
        (0.5, 3, (0, 1, 0.5)),
        (1.5, 3, (1, 2, 0.5)),
        (1.25, 4, (1, 2, 0.25)),
        (1.0, 3, (1, 2, 0.0)),
        (2.0, 3, (2, 2, 0.0)),  # λ = q
        (2.75, 3, (2, 2, 0.0)),  # beyond the last level: clamped
        (math.inf, 3, (2, 2, 0.0)),
        (0.75, 1, (0, 0, 0.0)),
    ],
)
def test_select_mip_linear(lam: float, count: int, expected: tuple[int, int, float]) -> None:
    assert select_mip(lam, count, "linear") == MipSelection(*expected, False)


@pytest.mark.parametrize("lam", [0.0, -0.5, -1000.0, -math.inf])
def test_select_mip_magnified(lam: float) -> None:
    for mode in MipFilter:
        assert select_mip(lam, 5, mode) == MipSelection(0, 0, 0.0, True)


def test_select_mip_errors() -> None:
    with pytest.raises(DomainError, match=r"NaN"):
        select_mip(float("nan"), 3, "linear")
    with pytest.raises(DomainError, match=r"level count"):
        select_mip(1.0, 0, "linear")
    with pytest.raises(DomainError, match=r"mip filter must be one of"):
        select_mip(1.0, 3, "cubic")


def test_lod_to_selection_end_to_end() -> None:
    # 256×256 texture (9 levels); a pixel step covers 1/32 of s -> 8 texels; λ = 3;
    # with bias −0.5, λ = 2.5: NEAREST picks ⌈3⌉ − 1 = 2, LINEAR blends 2 and 3 half-half.
    lam = lod(scale_factor_st(1 / 32, 0, 0, 1 / 32, 256, 256), bias=-0.5)
    assert lam == 2.5
    count = level_count(256)
    assert select_mip(lam, count, "nearest") == MipSelection(2, 2, 0.0, False)
    assert select_mip(lam, count, "linear") == MipSelection(2, 3, 0.5, False)


# --- the docstring examples ----------------------------------------------------------------


def test_docstring_examples() -> None:
    result = doctest.testmod(mipmap, optionflags=doctest.ELLIPSIS)
    assert result.attempted >= 15
    assert result.failed == 0
