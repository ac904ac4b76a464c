"""Tests for cgtutor.math.texture (docs/conventions.md §4 and §5).

Expected values are worked by hand in the comments, computed exactly with fractions, or quoted
from docs/conventions.md (the "Mesa" values).
"""

from __future__ import annotations

import doctest
import math
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import cgtutor.math.texture as texture
from cgtutor.errors import AnswerFormatError, DegenerateTriangleError, DomainError
from cgtutor.math.texture import (
    BORDER,
    DEGENERATE_RELATIVE_AREA,
    Filter,
    TexcoordResult,
    Wrap,
    as_fraction,
    barycentric,
    barycentric_cramer,
    barycentric_exact,
    interpolate,
    linear_texels,
    linear_texels_exact,
    linear_texels_index_space,
    nearest_texel,
    nearest_texel_exact,
    nearest_texel_index_space,
    nearest_texel_index_space_exact,
    sample,
    texcoord_at,
    wrap_coord,
    wrap_coord_exact,
    wrap_index,
    wrap_index_exact,
)

U = 2.0**-53  # unit roundoff of float64
#: Barycentric coordinates of small hand-worked cases against their exact values: the edge
#: form rounds a few times (1e-15 ≈ 9 U); the Gram/Cramer form loses more (error ~ ε/θ², see
#: test_barycentric_float_vs_exact_slivers): 1e-14. Used as relative and absolute tolerance.
EDGE_FORM_TOL = 1e-15
CRAMER_TOL = 1e-14
#: A LINEAR weight α = u − ⌊u⌋ with u = s·w − ½ against its decimal value: s·w and the
#: subtraction round at the size of u (0.7 here): 1e-15. The index-space form subtracts from a
#: larger u (4.7), so its rounding is about ten times that: 1e-14.
WEIGHT_ABS = 1e-15
INDEX_WEIGHT_ABS = 1e-14
PROPERTY = settings(deadline=None, max_examples=150)
ALL_WRAPS = list(Wrap)
MIRRORED = (Wrap.MIRRORED_REPEAT, Wrap.MIRROR_CLAMP_TO_EDGE)


def test_docstring_examples_run() -> None:
    result = doctest.testmod(texture, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 20
    assert result.failed == 0


# ------------------------------------------------------------------------------------------
# Parsing names and numbers
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("GL_REPEAT", Wrap.REPEAT),
        ("repeat", Wrap.REPEAT),
        ("mirrored_repeat", Wrap.MIRRORED_REPEAT),
        ("Mirrored Repeat", Wrap.MIRRORED_REPEAT),
        ("mirror", Wrap.MIRRORED_REPEAT),
        ("clamp", Wrap.CLAMP_TO_EDGE),
        ("clamp-to-edge", Wrap.CLAMP_TO_EDGE),
        ("GL_CLAMP_TO_BORDER", Wrap.CLAMP_TO_BORDER),
        ("border", Wrap.CLAMP_TO_BORDER),
        ("mirror_clamp_to_edge", Wrap.MIRROR_CLAMP_TO_EDGE),
        ("mirror_once", Wrap.MIRROR_CLAMP_TO_EDGE),
        ("VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT", Wrap.MIRRORED_REPEAT),
        (Wrap.REPEAT, Wrap.REPEAT),
    ],
)
def test_wrap_parse(text: str, expected: Wrap) -> None:
    assert Wrap.parse(text) is expected


def test_wrap_values_are_gl_names() -> None:
    assert [m.value for m in Wrap] == [
        "GL_REPEAT",
        "GL_MIRRORED_REPEAT",
        "GL_CLAMP_TO_EDGE",
        "GL_CLAMP_TO_BORDER",
        "GL_MIRROR_CLAMP_TO_EDGE",
    ]
    assert [f.value for f in Filter] == ["GL_NEAREST", "GL_LINEAR"]


@pytest.mark.parametrize("text", ["GL_CLAMP", "wobble", "", "repeat twice"])
def test_wrap_parse_rejects(text: str) -> None:
    with pytest.raises(AnswerFormatError):
        Wrap.parse(text)


def test_filter_parse() -> None:
    assert Filter.parse("nearest") is Filter.NEAREST
    assert Filter.parse("GL_LINEAR") is Filter.LINEAR
    assert Filter.parse("bilinear") is Filter.LINEAR
    with pytest.raises(AnswerFormatError):
        Filter.parse("trilinear")


def test_as_fraction_exact_inputs() -> None:
    assert as_fraction("0.29") == Fraction(29, 100)
    assert as_fraction(" -1/3 ") == Fraction(-1, 3)
    assert as_fraction("1e-3") == Fraction(1, 1000)
    assert as_fraction(Decimal("2.25")) == Fraction(9, 4)
    assert as_fraction(7) == 7
    assert as_fraction(np.int64(-3)) == -3
    # Floats are taken at their exact binary value: 0.5 is exact, 0.1 is not 1/10.
    assert as_fraction(0.5) == Fraction(1, 2)
    assert as_fraction(0.1) == Fraction(3602879701896397, 2**55)


@pytest.mark.parametrize("text", ["__import__('os')", "1/0", "abc", "1+2", "nan"])
def test_as_fraction_rejects_text(text: str) -> None:
    with pytest.raises(AnswerFormatError):
        as_fraction(text)


@pytest.mark.parametrize("value", [math.nan, math.inf, Decimal("NaN"), True, None, [1]])
def test_as_fraction_rejects_values(value: object) -> None:
    with pytest.raises(DomainError):
        as_fraction(value)  # type: ignore[arg-type]


# ------------------------------------------------------------------------------------------
# Barycentric coordinates, hand-worked (docs/conventions.md §4)
# ------------------------------------------------------------------------------------------

# a=(0,0), b=(4,0), c=(0,4), x=(1,1): A = 4·4 − 0·0 = 16;
# λ_a = A(x,b,c) = (4−1)(4−1) − (0−1)(0−1) = 9 − 1 = 8 → 8/16 = 1/2,
# λ_b = A(a,x,c) = 1·4 − 1·0 = 4 → 1/4, λ_c = A(a,b,x) = 4·1 − 0·1 = 4 → 1/4.
RIGHT = ((0, 0), (4, 0), (0, 4))
# a=(1,1), b=(5,2), c=(2,6), x=(3,3): A = (4)(5) − (1)(1) = 19;
# λ_b = (x−a)×(c−a) = (2,2)×(1,5) = 10 − 2 = 8; λ_c = (b−a)×(x−a) = (4,1)×(2,2) = 8 − 2 = 6;
# λ_a = (c−b)×(x−b) = (−3,4)×(−2,1) = −3 + 8 = 5  → (5, 8, 6)/19.
SKEW = ((1, 1), (5, 2), (2, 6))


@pytest.mark.parametrize(
    ("tri", "x", "expected"),
    [
        (RIGHT, (1, 1), (Fraction(1, 2), Fraction(1, 4), Fraction(1, 4))),
        (SKEW, (3, 3), (Fraction(5, 19), Fraction(8, 19), Fraction(6, 19))),
        (RIGHT, (0, 0), (1, 0, 0)),
        (RIGHT, (4, 0), (0, 1, 0)),
        # midpoint of bc: (2, 2) → λ = (0, 1/2, 1/2)
        (RIGHT, (2, 2), (0, Fraction(1, 2), Fraction(1, 2))),
        # outside: x=(5,5): λ_a = (−4,4)×(1,5) = −20 − 4 = −24 → −3/2; λ_b = (5,5)×(0,4) = 20
        # → 5/4; λ_c = (4,0)×(5,5) = 20 → 5/4 (sum 1)
        (RIGHT, (5, 5), (Fraction(-3, 2), Fraction(5, 4), Fraction(5, 4))),
    ],
)
def test_barycentric_hand_values(tri, x, expected) -> None:
    a, b, c = tri
    assert barycentric_exact(a, b, c, x) == tuple(Fraction(v) for v in expected)
    want = [float(v) for v in expected]
    np.testing.assert_allclose(
        barycentric(a, b, c, x), want, rtol=EDGE_FORM_TOL, atol=EDGE_FORM_TOL
    )
    np.testing.assert_allclose(
        barycentric_cramer(a, b, c, x), want, rtol=CRAMER_TOL, atol=CRAMER_TOL
    )


def test_barycentric_exact_accepts_strings_decimals_fractions() -> None:
    # Right triangle scaled by 1/3 (decimal-free), x = (1/3)(1, 1) → same weights as RIGHT.
    lam = barycentric_exact(("0", "0"), ("4/3", 0), (0, Fraction(4, 3)), ("1/3", Decimal("1") / 3))
    # Decimal(1)/3 is 0.3333…(28 digits), not 1/3: λ_b, λ_c are computed exactly from it.
    y = Fraction(Decimal(1) / 3)
    assert lam == (1 - Fraction(1, 4) - y * Fraction(3, 4), Fraction(1, 4), y * Fraction(3, 4))
    assert sum(lam) == 1


def test_barycentric_broadcasts_over_points() -> None:
    xs = np.array([[[1, 1], [2, 2]], [[0, 0], [5, 5]]], dtype=float)
    lam = barycentric(*RIGHT, xs)
    assert lam.shape == (2, 2, 3)
    np.testing.assert_allclose(lam[1, 1], [-1.5, 1.25, 1.25])
    np.testing.assert_allclose(lam[0, 1], [0.0, 0.5, 0.5])


@pytest.mark.parametrize(
    "tri",
    [((0, 0), (1, 1), (2, 2)), ((1, 2), (1, 2), (3, 4)), ((5, 5), (5, 5), (5, 5))],
)
def test_degenerate_triangles_raise(tri) -> None:
    for fn in (barycentric, barycentric_cramer, barycentric_exact):
        with pytest.raises(DegenerateTriangleError):
            fn(*tri, (0, 1))


def test_near_degenerate_float_policy() -> None:
    # c = (3, 3 + 4e-16) rounds to (3, 3 + 2**-51): the exact area is 2**-51, far below the
    # rounding error of the float edge function (≈ 6·2**-53 relative terms) → float raises,
    # the exact path still answers (on the float's exact binary values).
    tri = ((0.0, 0.0), (1.0, 1.0), (3.0, 3.0 + 4e-16))
    with pytest.raises(DegenerateTriangleError):
        barycentric(*tri, (1.0, 2.0))
    lam = barycentric_exact(*tri, (1.0, 2.0))
    assert sum(lam) == 1
    # A sliver with an angle of 1e-9 rad is not degenerate for the edge form.
    th = 1e-9
    lam_f = barycentric((0, 0), (1, 0), (math.cos(th), math.sin(th)), (0.5, 1e-10))
    assert np.all(np.isfinite(lam_f))


@pytest.mark.parametrize("bad", [(math.nan, 0.0), (math.inf, 1.0)])
def test_barycentric_non_finite_raises(bad) -> None:
    with pytest.raises(DomainError):
        barycentric((0, 0), (1, 0), (0, 1), bad)
    with pytest.raises(DomainError):
        barycentric_cramer(bad, (1, 0), (0, 1), (0, 0))


def test_barycentric_huge_and_tiny_coordinates_no_overflow() -> None:
    # Scaling by 1e200 or 1e-200 leaves λ unchanged (it is scale-invariant): (1/2, 1/4, 1/4).
    for k in (1e200, 1e-200):
        tri = [(k * p[0], k * p[1]) for p in RIGHT]
        np.testing.assert_allclose(barycentric(*tri, (k, k)), [0.5, 0.25, 0.25], rtol=EDGE_FORM_TOL)
        np.testing.assert_allclose(
            barycentric_cramer(*tri, (k, k)), [0.5, 0.25, 0.25], rtol=CRAMER_TOL
        )


def test_barycentric_subnormal_leg_is_not_degenerate() -> None:
    # Right triangle with legs 6.5e-313 (subnormal) and 1e-12: the unscaled area product
    # 6.5e-325 would underflow to 0; after exact power-of-two scaling x = a gives (1, 0, 0).
    a, b, c = (6.5425723238e-313, 0.0), (0.0, 0.0), (0.0, 1e-12)
    np.testing.assert_array_equal(barycentric(a, b, c, a), [1.0, 0.0, 0.0])
    assert barycentric_exact(a, b, c, a) == (1, 0, 0)


def test_cramer_loses_accuracy_on_sliver() -> None:
    # θ = 1e-6: edge-function error ~ ε/θ, Gram/Cramer ~ ε/θ² (docs/conventions.md §4).
    th = 1e-6
    a, b, c = (0.0, 0.0), (1.0, 0.0), (math.cos(th), math.sin(th))
    x = ((a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3)
    exact = np.array([float(v) for v in barycentric_exact(a, b, c, x)])
    err_edge = np.max(np.abs(barycentric(a, b, c, x) - exact))
    err_cramer = np.max(np.abs(barycentric_cramer(a, b, c, x) - exact))
    assert err_edge < 4 * 2**-52 / th
    assert err_cramer > 1000 * err_edge


# ------------------------------------------------------------------------------------------
# texcoord_at and interpolate
# ------------------------------------------------------------------------------------------


def test_texcoord_at_exact_and_float() -> None:
    uvs = ((0, 0), (1, 0), (0, 1))
    r = texcoord_at(*RIGHT, *uvs, (1, 1))
    # uv = 1/2·(0,0) + 1/4·(1,0) + 1/4·(0,1) = (1/4, 1/4)
    assert r == TexcoordResult(
        weights=(Fraction(1, 2), Fraction(1, 4), Fraction(1, 4)),
        uv=(Fraction(1, 4), Fraction(1, 4)),
        inside=True,
        on_edge=False,
    )
    rf = texcoord_at(*RIGHT, *uvs, (1, 1), exact=False)
    assert rf.weights == (0.5, 0.25, 0.25) and rf.uv == (0.25, 0.25)
    assert rf.inside and not rf.on_edge
    assert all(isinstance(v, float) for v in rf.weights + rf.uv)


def test_texcoord_at_outside_and_edge() -> None:
    uvs = (("0", "0"), ("1", "0"), ("0", "1"))
    out = texcoord_at(*RIGHT, *uvs, (5, 5))
    # weights (−3/2, 5/4, 5/4) → uv = (5/4, 5/4): extrapolated beyond [0, 1]
    assert not out.inside and not out.on_edge
    assert out.uv == (Fraction(5, 4), Fraction(5, 4))
    edge = texcoord_at(*RIGHT, *uvs, ("2", "2"))
    assert edge.inside and edge.on_edge and edge.uv == (Fraction(1, 2), Fraction(1, 2))
    corner = texcoord_at(*RIGHT, *uvs, (0, 4))
    assert corner.on_edge and corner.uv == (0, 1)
    # The decimal "0.1" is exact on this path: x = (0.1, 0.1) → λ_b = λ_c = 0.1/4 = 1/40.
    r = texcoord_at(*RIGHT, *uvs, ("0.1", "0.1"))
    assert r.uv == (Fraction(1, 40), Fraction(1, 40))


def test_texcoord_at_degenerate() -> None:
    with pytest.raises(DegenerateTriangleError):
        texcoord_at((0, 0), (1, 1), (2, 2), (0, 0), (1, 0), (0, 1), (0, 1))
    with pytest.raises(DegenerateTriangleError):
        texcoord_at((0, 0), (1, 1), (2, 2), (0, 0), (1, 0), (0, 1), (0, 1), exact=False)


def test_interpolate_shapes() -> None:
    w = np.array([[0.5, 0.25, 0.25], [1.0, 0.0, 0.0]])
    uvs = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    np.testing.assert_array_equal(interpolate(w, uvs), [[0.25, 0.25], [0.0, 0.0]])
    # Scalar attribute per vertex: 0.5·2 + 0.25·4 + 0.25·8 = 1 + 1 + 2 = 4
    np.testing.assert_array_equal(interpolate(w, [2.0, 4.0, 8.0]), [4.0, 2.0])
    # Per-point attributes (..., 3, k) broadcast with the weights.
    per_point = np.stack([uvs, uvs + 1.0])
    np.testing.assert_array_equal(interpolate(w, per_point), [[0.25, 0.25], [1.0, 1.0]])
    with pytest.raises(DomainError):
        interpolate([0.5, 0.5], uvs)
    with pytest.raises(DomainError):
        interpolate(w, [[0, 0], [1, 1]])


# ------------------------------------------------------------------------------------------
# Wrap modes and NEAREST texel selection (docs/conventions.md §5)
# ------------------------------------------------------------------------------------------

MESA_S = ("1.3", "-0.2", "2.9", "-1.1")
MESA_NEAREST_W4 = {
    Wrap.REPEAT: (1, 3, 3, 3),
    Wrap.MIRRORED_REPEAT: (2, 0, 3, 3),
    Wrap.CLAMP_TO_EDGE: (3, 0, 3, 0),
    Wrap.CLAMP_TO_BORDER: (BORDER, BORDER, BORDER, BORDER),
}


@pytest.mark.parametrize("mode", list(MESA_NEAREST_W4))
def test_mesa_nearest_values(mode: Wrap) -> None:
    expected = MESA_NEAREST_W4[mode]  # quoted from docs/conventions.md §5 (Mesa llvmpipe)
    floats = [float(s) for s in MESA_S]
    assert nearest_texel(floats, 4, mode).tolist() == list(expected)
    assert [nearest_texel_exact(s, 4, mode) for s in MESA_S] == list(expected)
    assert [nearest_texel_exact(s, 4, mode.value) for s in MESA_S] == list(expected)


def test_mirror_clamp_to_edge_hand_values() -> None:
    # |1.3| → 1 → ⌊4⌋ clamped to 3; |−0.2|·4 = 0.8 → 0; |2.9| → 1 → 3; |−1.1| → 1 → 3
    assert [nearest_texel_exact(s, 4, Wrap.MIRROR_CLAMP_TO_EDGE) for s in MESA_S] == [3, 0, 3, 3]
    # |−0.3|·4 = 1.2 → 1; |0.6|·4 = 2.4 → 2
    assert nearest_texel([-0.3, 0.6], 4, "mirror_clamp").tolist() == [1, 2]


@pytest.mark.parametrize("w", [1, 2, 4, 7])
def test_s_equal_one(w: int) -> None:
    # REPEAT: ⌊1·w⌋ = w, w mod w = 0. CLAMP_TO_EDGE: w clamped to w − 1.
    # MIRRORED_REPEAT: f = 1 odd, s' = 1 − 0 = 1 → ⌊w⌋ clamped to w − 1. BORDER: i = w → border.
    assert int(nearest_texel(1.0, w, Wrap.REPEAT)) == 0
    assert int(nearest_texel(1.0, w, Wrap.CLAMP_TO_EDGE)) == w - 1
    assert int(nearest_texel(1.0, w, Wrap.MIRRORED_REPEAT)) == w - 1
    assert int(nearest_texel(1.0, w, Wrap.CLAMP_TO_BORDER)) == BORDER
    assert nearest_texel_exact(1, w, Wrap.REPEAT) == 0
    assert nearest_texel_exact(1, w, Wrap.CLAMP_TO_EDGE) == w - 1


@pytest.mark.parametrize("w", [1, 3, 4])
def test_mirrored_repeat_at_even_and_odd_integers(w: int) -> None:
    # s = ±2: f = ±2 even, s' = 0 → texel 0. s = ±1, ±3: f odd, s' = 1 → texel w − 1.
    assert nearest_texel([2.0, -2.0, 4.0], w, Wrap.MIRRORED_REPEAT).tolist() == [0, 0, 0]
    assert nearest_texel([1.0, -1.0, 3.0, -3.0], w, Wrap.MIRRORED_REPEAT).tolist() == [w - 1] * 4
    assert [nearest_texel_exact(s, w, Wrap.MIRRORED_REPEAT) for s in (2, -2)] == [0, 0]
    assert wrap_coord_exact(2, Wrap.MIRRORED_REPEAT, w) == 0
    assert wrap_coord_exact(-2, Wrap.MIRRORED_REPEAT, w) == 0
    assert wrap_coord_exact(-1, Wrap.MIRRORED_REPEAT, w) == 1


def test_width_one() -> None:
    s = [0.0, 0.5, 0.99, 1.0, -0.5, 3.7]
    for mode in (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE, Wrap.MIRROR_CLAMP_TO_EDGE):
        assert nearest_texel(s, 1, mode).tolist() == [0] * 6
    # Border: only ⌊s⌋ = 0, i.e. s in [0, 1), selects the texel.
    assert nearest_texel(s, 1, Wrap.CLAMP_TO_BORDER).tolist() == [0, 0, 0, BORDER, BORDER, BORDER]
    # LINEAR with w = 1: both indices wrap to 0 (border mode: u = s − ½ pairs with border).
    i0, i1, _ = linear_texels([0.25, 0.75, -3.2], 1, Wrap.REPEAT)
    assert i0.tolist() == [0, 0, 0] and i1.tolist() == [0, 0, 0]


def test_negative_coordinates() -> None:
    # REPEAT, w = 4: s = −0.1 → ⌊−0.4⌋ = −1 → 3; s = −1.0 → −4 → 0; s = −2.6 → ⌊−10.4⌋ = −11 → 1
    assert nearest_texel([-0.1, -1.0, -2.6], 4, Wrap.REPEAT).tolist() == [3, 0, 1]
    assert [nearest_texel_exact(s, 4, "repeat") for s in ("-0.1", "-1", "-2.6")] == [3, 0, 1]
    # s = −0.2, w = 5: the decimal gives s·w = −1 exactly → texel 4; the float32 value of −0.2
    # is −0.20000000298…, so exactly s·w is just below −1 → texel 3 (docs/conventions.md §5).
    assert nearest_texel_exact("-0.2", 5, Wrap.REPEAT) == 4
    assert nearest_texel_exact(np.float32(-0.2), 5, Wrap.REPEAT) == 3
    # float64: −0.2·5 rounds to −1.0 exactly → 4 (lucky), although the exact product of the
    # float64 value −0.2000000000000000111… is below −1 → 3.
    assert int(nearest_texel(-0.2, 5, Wrap.REPEAT)) == 4
    assert nearest_texel_exact(-0.2, 5, Wrap.REPEAT) == 3


def test_mirrored_boundary_coordinate_vs_index_space() -> None:
    # docs/conventions.md §5: w = 2, s = −0.5. Coordinate space: f = −1 odd, s' = 1 − (−0.5 + 1) =
    # 0.5
    # → ⌊1⌋ = 1. Index space: ⌊−1⌋ = −1, (−1 mod 4) − 2 = 1, mirror(1) = 1, (2 − 1) − 1 = 0.
    assert int(nearest_texel(-0.5, 2, Wrap.MIRRORED_REPEAT)) == 1
    assert int(nearest_texel_index_space(-0.5, 2, Wrap.MIRRORED_REPEAT)) == 0
    assert nearest_texel_exact("-0.5", 2, Wrap.MIRRORED_REPEAT) == 1
    assert nearest_texel_index_space_exact("-1/2", 2, Wrap.MIRRORED_REPEAT) == 0
    # Mirror clamp to edge, same point: |−0.5|·2 = 1 → 1; index: mirror(−1) = 0 → 0.
    assert nearest_texel_exact("-0.5", 2, Wrap.MIRROR_CLAMP_TO_EDGE) == 1
    assert nearest_texel_index_space_exact("-0.5", 2, Wrap.MIRROR_CLAMP_TO_EDGE) == 0


def test_decimal_029_times_100() -> None:
    # docs/conventions.md §5: exactly 0.29·100 = 29 → texel 29.
    assert nearest_texel_exact("0.29", 100, Wrap.REPEAT) == 29
    assert nearest_texel_exact(Decimal("0.29"), 100, Wrap.REPEAT) == 29
    assert nearest_texel_exact(Fraction(29, 100), 100, Wrap.CLAMP_TO_EDGE) == 29
    # Known float hazard: 0.29 * 100 = 28.999999999999996 in float64 → texel 28. The float's
    # exact binary value 0.28999999999999998002… also gives 28 on the exact path.
    assert 0.29 * 100 == 28.999999999999996
    assert int(nearest_texel(0.29, 100, Wrap.REPEAT)) == 28
    assert nearest_texel_exact(0.29, 100, Wrap.REPEAT) == 28


def test_wrap_coord_table() -> None:
    w = 4  # clamp range [1/8, 7/8]
    assert wrap_coord_exact("1.3", Wrap.REPEAT, w) == Fraction(3, 10)
    assert wrap_coord_exact("-0.2", Wrap.REPEAT, w) == Fraction(4, 5)  # −0.2 − (−1)
    assert wrap_coord_exact("1.3", Wrap.MIRRORED_REPEAT, w) == Fraction(7, 10)  # 1 − 0.3
    assert wrap_coord_exact("2.9", Wrap.MIRRORED_REPEAT, w) == Fraction(9, 10)  # f = 2 even
    assert wrap_coord_exact("-0.2", Wrap.MIRRORED_REPEAT, w) == Fraction(1, 5)  # 1 − 0.8
    assert wrap_coord_exact("1.3", Wrap.CLAMP_TO_EDGE, w) == Fraction(7, 8)
    assert wrap_coord_exact("-0.2", Wrap.CLAMP_TO_EDGE, w) == Fraction(1, 8)
    assert wrap_coord_exact("0.5", Wrap.CLAMP_TO_EDGE, w) == Fraction(1, 2)
    assert wrap_coord_exact("-7.5", Wrap.CLAMP_TO_BORDER, w) == Fraction(-15, 2)
    assert wrap_coord_exact("-0.3", Wrap.MIRROR_CLAMP_TO_EDGE, w) == Fraction(3, 10)
    assert wrap_coord_exact("-1.5", Wrap.MIRROR_CLAMP_TO_EDGE, w) == Fraction(7, 8)
    assert wrap_coord_exact("0.01", Wrap.MIRROR_CLAMP_TO_EDGE, w) == Fraction(1, 8)
    np.testing.assert_allclose(
        wrap_coord([1.3, -0.2, 2.9, -1.1], Wrap.MIRRORED_REPEAT, w), [0.7, 0.2, 0.9, 0.9]
    )
    np.testing.assert_array_equal(wrap_coord([1.3, -0.2], Wrap.CLAMP_TO_EDGE, w), [0.875, 0.125])
    np.testing.assert_array_equal(wrap_coord([-7.5, 3.0], Wrap.CLAMP_TO_BORDER, w), [-7.5, 3.0])


def test_wrap_coord_repeat_stays_below_one() -> None:
    # −1e-20 − ⌊−1e-20⌋ = 1 − 1e-20 rounds to 1.0; the result must stay in [0, 1).
    r = float(wrap_coord(-1e-20, Wrap.REPEAT, 4))
    assert r < 1.0 and r == np.nextafter(1.0, 0.0)
    assert int(nearest_texel(-1e-20, 4, Wrap.REPEAT)) == 3  # ⌊−4e-20⌋ = −1 → 3
    assert nearest_texel_exact(-1e-20, 4, Wrap.REPEAT) == 3


def test_wrap_index_vulkan_values() -> None:
    idx = [-9, -5, -1, 0, 3, 4, 5, 8, 11]
    # repeat, w = 4: Python's floored mod
    assert wrap_index(idx, 4, Wrap.REPEAT).tolist() == [3, 3, 3, 0, 3, 0, 1, 0, 3]
    # mirrored: (3) − mirror((i mod 8) − 4): i=−9: 7−4=3 → 0; i=−5: 3−4=−1 → mirror 0 → 3;
    # i=−1: 7−4=3 → 0; i=0: −4 → 3 → 0; i=3: −1 → 0 → 3; i=4: 0 → 3; i=5: 1 → 2;
    # i=8: −4 → 3 → 0; i=11: 3−4=−1 → 0 → 3
    assert wrap_index(idx, 4, Wrap.MIRRORED_REPEAT).tolist() == [0, 3, 0, 0, 3, 3, 2, 0, 3]
    assert wrap_index(idx, 4, Wrap.CLAMP_TO_EDGE).tolist() == [0, 0, 0, 0, 3, 3, 3, 3, 3]
    B = BORDER
    assert wrap_index(idx, 4, Wrap.CLAMP_TO_BORDER).tolist() == [B, B, B, 0, 3, B, B, B, B]
    # mirror clamp: mirror(−9) = 8 → 3; mirror(−5) = 4 → 3; mirror(−1) = 0
    assert wrap_index(idx, 4, Wrap.MIRROR_CLAMP_TO_EDGE).tolist() == [3, 3, 0, 0, 3, 3, 3, 3, 3]
    for mode in ALL_WRAPS:
        assert [wrap_index_exact(i, 4, mode) for i in idx] == wrap_index(idx, 4, mode).tolist()
    with pytest.raises(DomainError):
        wrap_index([0.5], 4, Wrap.REPEAT)
    with pytest.raises(DomainError):
        wrap_index_exact("1/2", 4, Wrap.REPEAT)


@pytest.mark.parametrize("w", [0, -1, 2.0, True])
def test_bad_size(w) -> None:
    with pytest.raises(DomainError):
        nearest_texel(0.5, w, Wrap.REPEAT)
    with pytest.raises(DomainError):
        nearest_texel_exact("0.5", w, Wrap.REPEAT)


def test_non_finite_coordinates_raise() -> None:
    with pytest.raises(DomainError):
        nearest_texel([0.5, math.nan], 4, Wrap.REPEAT)
    with pytest.raises(DomainError):
        linear_texels(math.inf, 4, Wrap.CLAMP_TO_EDGE)
    with pytest.raises(DomainError):
        wrap_coord(-math.inf, Wrap.MIRRORED_REPEAT, 4)
    with pytest.raises(DomainError):
        nearest_texel(1e308, 4, Wrap.REPEAT)  # s·w overflows


# ------------------------------------------------------------------------------------------
# LINEAR (docs/conventions.md §5: u = s·w − ½)
# ------------------------------------------------------------------------------------------


def test_linear_texels_by_hand() -> None:
    # s = 0.3, w = 4: u = 1.2 − 0.5 = 0.7 → i0 = 0, i1 = 1, α = 0.7
    assert linear_texels_exact("0.3", 4, Wrap.REPEAT) == (0, 1, Fraction(7, 10))
    i0, i1, a = linear_texels(0.3, 4, Wrap.REPEAT)
    assert (int(i0), int(i1)) == (0, 1) and float(a) == pytest.approx(0.7, abs=WEIGHT_ABS)
    # s = 0.05, w = 4: u = 0.2 − 0.5 = −0.3 → i0 = −1, i1 = 0, α = −0.3 − (−1) = 0.7
    assert linear_texels_exact("0.05", 4, Wrap.REPEAT) == (3, 0, Fraction(7, 10))
    assert linear_texels_exact("0.05", 4, Wrap.CLAMP_TO_EDGE) == (0, 0, Fraction(7, 10))
    assert linear_texels_exact("0.05", 4, Wrap.CLAMP_TO_BORDER) == (BORDER, 0, Fraction(7, 10))
    # s = 1.3, w = 4, mirrored: s' = 0.7, u = 2.8 − 0.5 = 2.3 → (2, 3, 0.3)
    assert linear_texels_exact("1.3", 4, Wrap.MIRRORED_REPEAT) == (2, 3, Fraction(3, 10))
    # index-space form: u = 5.2 − 0.5 = 4.7 → i0 = 4 → 3, i1 = 5 → 2, α = 0.7: the same blend
    # 0.7·τ2 + 0.3·τ3.
    j0, j1, b = linear_texels_index_space(1.3, 4, Wrap.MIRRORED_REPEAT)
    assert (int(j0), int(j1)) == (3, 2) and float(b) == pytest.approx(0.7, abs=INDEX_WEIGHT_ABS)
    # s = 0.99, w = 4, clamp: u = 3.96 − 0.5 = 3.46 → i0 = 3, i1 = 4 → 3, α = 0.46
    assert linear_texels_exact("0.99", 4, Wrap.CLAMP_TO_EDGE) == (3, 3, Fraction(46, 100))
    # mirror clamp, s = −0.05 → s' = 0.05 → u = −0.3 → i0 = −1 → 0, i1 = 0, α = 0.7
    assert linear_texels_exact("-0.05", 4, Wrap.MIRROR_CLAMP_TO_EDGE) == (0, 0, Fraction(7, 10))


def test_linear_alpha_rounding_to_one_rolls_over() -> None:
    # s just below 1/8, w = 4: u = −2**-54 exactly; u − ⌊u⌋ = 1 − 2**-54 rounds to 1.0.
    s = float(np.nextafter(0.125, 0.0))
    i0, i1, a = linear_texels(s, 4, Wrap.REPEAT)
    assert (int(i0), int(i1), float(a)) == (0, 1, 0.0)
    # exact: (3, 0, 1 − 2**-54): weight ≈ 1 on texel 0, consistent with the float result.
    assert linear_texels_exact(s, 4, Wrap.REPEAT) == (3, 0, 1 - Fraction(1, 2**54))


# ------------------------------------------------------------------------------------------
# sample()
# ------------------------------------------------------------------------------------------

TEX = np.array([[0.0, 10.0, 20.0, 30.0], [40.0, 50.0, 60.0, 70.0]])  # H = 2, W = 4


def test_sample_nearest_rows_and_columns() -> None:
    # s = 0.6 → column ⌊2.4⌋ = 2; t = 0.7 → row ⌊1.4⌋ = 1 → 60. t = 0.2 → row 0 → 20.
    out = sample(TEX, [0.6, 0.6], [0.7, 0.2], wrap_s=Wrap.REPEAT)
    np.testing.assert_array_equal(out, [60.0, 20.0])
    # s = 1.3 → column 1 (Mesa REPEAT value); t = −0.2 with clamp → row 0 → 10.
    out = sample(TEX, 1.3, -0.2, wrap_s="repeat", wrap_t="clamp")
    assert float(out) == 10.0


def test_sample_linear_by_hand() -> None:
    # s = 0.25: u = 1 − 0.5 = 0.5 → cols 0, 1 with α = 0.5; t = 0.5: v = 1 − 0.5 = 0.5 → rows
    # 0, 1 with β = 0.5 → (0 + 10 + 40 + 50)/4 = 25.
    assert float(sample(TEX, 0.25, 0.5, wrap_s="clamp", filter=Filter.LINEAR)) == 25.0
    # s = 0.3: u = 0.7 → cols 0, 1, α = 0.7; t = 0.25: v = 0 → rows 0, 1, β = 0
    # → 0.3·0 + 0.7·10 = 7.
    assert float(sample(TEX, 0.3, 0.25, wrap_s="clamp", filter="linear")) == pytest.approx(7.0)
    # REPEAT across the seam: s = 0.0: u = −0.5 → cols 3, 0 with α = 0.5; t = 0.25 → row 0
    # → (30 + 0)/2 = 15.
    assert float(sample(TEX, 0.0, 0.25, wrap_s="repeat", filter="linear")) == 15.0


def test_sample_border_colour() -> None:
    rgb = np.zeros((2, 2, 3))
    rgb[..., 0] = 1.0  # red texture
    border = (0.0, 0.5, 1.0, 1.0)  # RGBA; an RGB texture uses the first three
    out = sample(rgb, [-0.25, 0.25], 0.25, wrap_s=Wrap.CLAMP_TO_BORDER, border=border)
    np.testing.assert_array_equal(out, [[0.0, 0.5, 1.0], [1.0, 0.0, 0.0]])
    # LINEAR next to the border: s = 0.1, w = 2: u = 0.2 − 0.5 = −0.3 → i0 = −1 (border),
    # i1 = 0, α = 0.7; t = 0.25: v = 0 → β = 0 → 0.3·border + 0.7·red.
    out = sample(rgb, 0.1, 0.25, wrap_s="border", filter="linear", border=border)
    np.testing.assert_allclose(out, [0.7, 0.15, 0.3])
    # A one-channel texture uses the first border component; a scalar border fills all.
    assert float(sample(TEX, -0.5, 0.25, wrap_s="border", border=(9, 8, 7, 6))) == 9.0
    assert float(sample(TEX, 0.1, 1.5, wrap_s="repeat", wrap_t="border", border=5)) == 5.0
    with pytest.raises(DomainError):
        sample(np.zeros((2, 2, 5)), 0.5, 0.5, wrap_s="border", border=(0, 0, 0, 0))


def test_sample_shapes_and_errors() -> None:
    s = np.linspace(-1, 2, 12).reshape(3, 4)
    assert sample(TEX, s, 0.3, wrap_s="mirror").shape == (3, 4)
    assert sample(np.zeros((2, 4, 3)), s, s, wrap_s="mirror", filter="linear").shape == (3, 4, 3)
    with pytest.raises(DomainError):
        sample(np.zeros(4), 0.5, 0.5, wrap_s="repeat")
    with pytest.raises(DomainError):
        sample([[math.nan]], 0.5, 0.5, wrap_s="repeat")
    with pytest.raises(AnswerFormatError):
        sample(TEX, 0.5, 0.5, wrap_s="repeat", filter="cubic")


# ------------------------------------------------------------------------------------------
# Properties: float against exact
# ------------------------------------------------------------------------------------------


def _cross_exact(p, q):
    t1, t2 = p[0] * q[1], p[1] * q[0]
    return t1 - t2, abs(t1) + abs(t2)


def _bary_error_bounds(a, b, c, x):
    """Exact λ and a forward error bound (as Fractions) for the float edge-function form.

    With differences d = q − p rounded (rel. u), products (rel. u) and the subtraction
    (rel. u), |E − E*| ≤ 4u·M with M = |p_x q_y| + |p_y q_x|; then
    |λ − λ*| ≤ (|ΔE| + |λ*|·|ΔA|)/|A*|·(1 + 1/7) + u|λ*|, as |A*| > 28u·M_A when the float
    path accepts the triangle. We allow a factor 8u instead of ≈ 4.6u, and 2u|λ*|.
    Underflow: the implementation first scales all differences by 2**-e (m = f·2**e the
    largest edge component, f in [1/2, 1)); there, rounding a scaled component into the
    subnormal range and each underflowing product cost at most η = 2**-1074 per operation,
    i.e. ≤ 4η(2 + R)·4**e per edge function (R ≥ 1 bounds the scaled |x − v|), giving
    4η(2 + R)·4**e·(1 + |λ*|)/|A*| + η.
    Returns (None, M_A, A) for an exactly degenerate triangle.
    """
    A_, B_, C_, X_ = ([Fraction(v) for v in p] for p in (a, b, c, x))

    def sub(p, q):
        return (p[0] - q[0], p[1] - q[1])

    A, M_A = _cross_exact(sub(B_, A_), sub(C_, A_))
    if A == 0:
        return None, M_A, A
    E = [
        _cross_exact(sub(C_, B_), sub(X_, B_)),
        _cross_exact(sub(X_, A_), sub(C_, A_)),
        _cross_exact(sub(B_, A_), sub(X_, A_)),
    ]
    u, eta = Fraction(1, 2**53), Fraction(1, 2**1074)
    m_ext = max(abs(v) for d in (sub(B_, A_), sub(C_, A_), sub(C_, B_)) for v in d)
    _, e_ext = math.frexp(float(m_ext)) if m_ext else (0.0, 0)
    R = max([Fraction(1)] + [abs(v) / Fraction(2) ** e_ext for v in sub(X_, A_) + sub(X_, B_)])
    out = []
    for e, m in E:
        lk = e / A
        relative = 8 * u * (m + abs(lk) * M_A) / abs(A) + 2 * u * abs(lk)
        underflow = 4 * eta * (2 + R) * Fraction(4) ** e_ext * (1 + abs(lk)) / abs(A) + eta
        out.append((lk, relative + underflow))
    return out, M_A, A


finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


@st.composite
def triangles_and_points(draw, sliver: bool):
    scale = draw(st.sampled_from([1e-12, 1.0, 1e12]))
    ox, oy = draw(finite) * scale, draw(finite) * scale
    if sliver:
        phi = draw(st.floats(0, 2 * math.pi))
        theta = 10.0 ** draw(st.floats(-9, -1))
        L1 = scale * 10.0 ** draw(st.floats(-1, 2))
        L2 = scale * 10.0 ** draw(st.floats(-1, 2))
        pts = [
            (ox, oy),
            (ox + L1 * math.cos(phi), oy + L1 * math.sin(phi)),
            (ox + L2 * math.cos(phi + theta), oy + L2 * math.sin(phi + theta)),
        ]
        pts = draw(st.permutations(pts))  # the small angle may sit at any corner
    else:
        pts = [(ox + draw(finite) * scale, oy + draw(finite) * scale) for _ in range(3)]
    a, b, c = pts
    p, q = draw(st.floats(-0.5, 1.5)), draw(st.floats(-0.5, 1.5))
    x = (
        a[0] + p * (b[0] - a[0]) + q * (c[0] - a[0]),
        a[1] + p * (b[1] - a[1]) + q * (c[1] - a[1]),
    )
    return a, b, c, x


def _check_float_against_exact(a, b, c, x) -> None:
    bounds, M_A, A = _bary_error_bounds(a, b, c, x)
    try:
        lam_f = barycentric(a, b, c, x)
    except DegenerateTriangleError:
        # Allowed only if the exact area is within the documented threshold plus rounding.
        assert abs(A) <= Fraction(DEGENERATE_RELATIVE_AREA + 8 * U) * M_A
        return
    assert bounds is not None, "an exactly degenerate triangle must raise"
    assert np.all(np.isfinite(lam_f))
    got = [Fraction(float(v)) for v in lam_f]
    for g, (lk, tol) in zip(got, bounds):
        assert abs(g - lk) <= tol
    # The float weights sum to 1 within the summed bounds (the exact ones sum to exactly 1).
    assert abs(sum(got) - 1) <= sum(tol for _, tol in bounds)
    assert sum(barycentric_exact(a, b, c, x)) == 1


@PROPERTY
@given(triangles_and_points(sliver=False))
def test_barycentric_float_vs_exact_random(data) -> None:
    _check_float_against_exact(*data)


@PROPERTY
@given(triangles_and_points(sliver=True))
def test_barycentric_float_vs_exact_slivers(data) -> None:
    _check_float_against_exact(*data)


@PROPERTY
@given(triangles_and_points(sliver=False), st.integers(1, 6))
def test_barycentric_vectorised_equals_scalar(data, n) -> None:
    a, b, c, x = data
    _, M_A, A = _bary_error_bounds(a, b, c, x)
    assume(abs(A) > 1e-3 * M_A)  # well away from the degenerate threshold
    xs = np.array([x] * n) + np.arange(n)[:, None] * 0.125 * (np.array(b) - np.array(a))
    batch = barycentric(a, b, c, xs)
    for k in range(n):
        np.testing.assert_array_equal(batch[k], barycentric(a, b, c, xs[k]))


coords = st.floats(-8, 8, allow_nan=False, allow_infinity=False)


@PROPERTY
@given(st.lists(coords, min_size=1, max_size=8), st.integers(1, 64), st.sampled_from(ALL_WRAPS))
def test_float_nearest_equals_exact_away_from_boundaries(ss, w, mode) -> None:
    for s in ss:
        v = Fraction(s) * w
        dist = abs(v - round(v))
        assume(dist > Fraction(1, 10**9) * max(1, abs(v)))
    got = nearest_texel(ss, w, mode).tolist()
    assert got == [nearest_texel_exact(s, w, mode) for s in ss]  # float == exact, elementwise
    assert got == [int(nearest_texel(s, w, mode)) for s in ss]  # vectorised == scalar
    got_i = nearest_texel_index_space(ss, w, mode).tolist()
    assert got_i == [nearest_texel_index_space_exact(s, w, mode) for s in ss]


@PROPERTY
@given(coords, st.integers(1, 64), st.sampled_from(ALL_WRAPS))
def test_float_linear_equals_exact_away_from_boundaries(s, w, mode) -> None:
    v = Fraction(s) * w - Fraction(1, 2)
    assume(abs(v - round(v)) > Fraction(1, 10**9) * max(1, abs(v)))
    i0, i1, a = linear_texels(s, w, mode)
    e0, e1, ea = linear_texels_exact(s, w, mode)
    assert (int(i0), int(i1)) == (e0, e1)
    assert abs(float(a) - float(ea)) <= 64 * U * max(1.0, abs(float(v)))
    assert 0.0 <= float(a) < 1.0


@PROPERTY
@given(coords, st.integers(1, 32), st.sampled_from(ALL_WRAPS))
def test_wrap_coord_float_vs_exact(s, w, mode) -> None:
    got = float(wrap_coord(s, mode, w))
    want = wrap_coord_exact(s, mode, w)
    # REPEAT of a negative s rounds once (s + n); MIRRORED_REPEAT is exact; clamps are exact up
    # to the rounding of 1/(2w).
    assert abs(got - float(want)) <= 2 * U * max(1.0, abs(s))
    if mode is Wrap.REPEAT:
        assert 0.0 <= got < 1.0
    if mode is Wrap.MIRRORED_REPEAT:
        assert got == float(want)


@st.composite
def exact_coord_and_size(draw):
    w = draw(st.integers(1, 16))
    s = draw(
        st.one_of(
            st.fractions(min_value=-5, max_value=5, max_denominator=97),
            st.integers(-6 * w, 6 * w).map(lambda n: Fraction(n, w)),  # texel boundaries
        )
    )
    return s, w


@PROPERTY
@given(exact_coord_and_size(), st.sampled_from(ALL_WRAPS))
def test_index_space_and_coordinate_space_agree_except_mirrored_boundaries(sw, mode) -> None:
    s, w = sw
    coord = nearest_texel_exact(s, w, mode)
    index = nearest_texel_index_space_exact(s, w, mode)
    n = s * w
    on_boundary = n.denominator == 1
    if mode is Wrap.MIRRORED_REPEAT:
        # Boundary n in an odd band (n mod 2w > w): coordinate rule 2w − m, index rule
        # 2w − 1 − m (m = n mod 2w); elsewhere both give the same texel.
        expected_diff = 1 if on_boundary and int(n) % (2 * w) > w else 0
    elif mode is Wrap.MIRROR_CLAMP_TO_EDGE:
        # Boundary −w < n < 0: |n| versus mirror(n) = −1 − n.
        expected_diff = 1 if on_boundary and -w < n < 0 else 0
    else:
        expected_diff = 0
    assert coord - index == expected_diff
    assert 0 <= coord < w or (mode is Wrap.CLAMP_TO_BORDER and coord == BORDER)


@PROPERTY
@given(exact_coord_and_size(), st.sampled_from(ALL_WRAPS))
def test_linear_coordinate_and_index_space_blend_the_same(sw, mode) -> None:
    s, w = sw
    i0, i1, a = linear_texels_exact(s, w, mode)
    # Index-space form computed here from the formulas: u = s·w − ½, wrap ⌊u⌋ and ⌊u⌋ + 1.
    u = s * w - Fraction(1, 2)
    f = math.floor(u)
    j0, j1, b = wrap_index_exact(f, w, mode), wrap_index_exact(f + 1, w, mode), u - f
    blend_coord: dict[int, Fraction] = {}
    blend_index: dict[int, Fraction] = {}
    for d, (k0, k1, al) in ((blend_coord, (i0, i1, a)), (blend_index, (j0, j1, b))):
        for k, wt in ((k0, 1 - al), (k1, al)):
            if wt:
                d[k] = d.get(k, Fraction(0)) + wt
    assert blend_coord == blend_index
    if mode not in MIRRORED:
        assert (i0, i1, a) == (j0, j1, b)


@PROPERTY
@given(st.lists(st.integers(-10**6, 10**6), min_size=1, max_size=10), st.integers(1, 50),
       st.sampled_from(ALL_WRAPS))  # fmt: skip
def test_wrap_index_vectorised_equals_exact(idx, w, mode) -> None:
    assert wrap_index(np.array(idx, dtype=np.int64), w, mode).tolist() == [
        wrap_index_exact(i, w, mode) for i in idx
    ]


@PROPERTY
@given(
    st.lists(st.tuples(coords, coords), min_size=1, max_size=6),
    st.sampled_from(ALL_WRAPS),
    st.sampled_from(ALL_WRAPS),
    st.sampled_from(list(Filter)),
)
def test_sample_vectorised_equals_scalar(st_pairs, ws, wt, flt) -> None:
    rng = np.random.default_rng(0)
    tex = rng.random((3, 5, 2))
    s = np.array([p[0] for p in st_pairs])
    t = np.array([p[1] for p in st_pairs])
    batch = sample(tex, s, t, wrap_s=ws, wrap_t=wt, filter=flt, border=(0.25, 0.75))
    for k in range(len(st_pairs)):
        one = sample(tex, s[k], t[k], wrap_s=ws, wrap_t=wt, filter=flt, border=(0.25, 0.75))
        np.testing.assert_array_equal(batch[k], one)
    assert np.all(np.isfinite(batch))
    # Filtered values are convex combinations of texels and the border colour.
    assert np.all(batch >= 0.0) and np.all(batch <= 1.0)
