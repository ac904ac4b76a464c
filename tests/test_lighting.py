"""Tests for cgtutor.math.lighting (and its exact twins in cgtutor.math.exact).

Expected values are computed by hand (arithmetic in the comments), exactly with sympy /
fractions / decimal, or quoted from docs/conventions.md.
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext
from fractions import Fraction
from unittest import mock

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

import cgtutor.math.lighting as lighting
from cgtutor.errors import DomainError, ZeroVectorError
from cgtutor.math.exact import (
    exact_diffuse,
    exact_half_vector,
    exact_normalize,
    exact_number,
    exact_phong_terms,
    exact_reflect,
    exact_specular,
    to_float,
)
from cgtutor.math.lighting import (
    Backface,
    SpecularModel,
    ambient,
    backface_conventions_differ,
    diffuse,
    dot,
    half_vector,
    normalize,
    phong,
    phong_reference_float,
    phong_terms,
    reflect,
    specular,
)

EPS = 2.0**-52
WHITE = (1.0, 1.0, 1.0)
BLACK = (0.0, 0.0, 0.0)
SLOW = settings(deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
FAST = settings(deadline=None, max_examples=150)

# Tolerances of float64 results beyond the tight, hand-derived multiples of EPS written in place.
#: A result against its hand-worked value through a normalisation, a reflection and a power
#: (m = 10 multiplies the cosine's relative error by ten): 1e-14 ≈ 45 EPS.
BY_HAND_REL = 1e-14
#: phong_terms (vectorised) against the scalar term functions: one formula in another order.
#: Diffuse: a few roundings; specular through x^8 (eight times the cosine's error); the total
#: is a sum of those terms. The absolute part is for terms that are (nearly) 0.
TERMS_DIFFUSE_REL = 1e-13
TERMS_SPECULAR_REL = 1e-12
TERMS_SUM_REL = 1e-14
TERMS_ABS = 1e-15
#: phong against phong_reference_float (the textbook float64 order) with m = 12.
REFERENCE_REL = 1e-12
REFERENCE_ABS = 1e-14
#: Float64 against the exact (sympy) terms: the relative part of compare_with_exact's stated
#: bound, loose on purpose; its absolute parts are the tight, EPS-based ones.
EXACT_REL = 1e-12
#: An absolute floor far below every nonzero value of these scenes: a component whose exact
#: value is 0 may come out as 0 or an underflow residue instead of only bit-exact 0.
ZERO_FLOOR = 1e-300
#: |N·L| below which the facing decision may go either way: FACING_TOLERANCE (8 EPS) plus the
#: rounding of N·L itself.
FACING_BAND = 1e-14


def ulps(computed: float, exact: Decimal) -> float:
    """Distance of a float from an exact value in units of the exact value's float ulp."""
    unit = math.ulp(float(exact)) if float(exact) != 0 else math.ulp(0.0)
    return float(abs(Decimal(computed) - exact) / Decimal(unit))


def exact_unit(v: list[float]) -> list[Decimal]:
    with localcontext() as ctx:
        ctx.prec = 80
        n = sum(Decimal(x) ** 2 for x in v).sqrt()
        return [Decimal(x) / n for x in v]


# --------------------------------------------------------------------------------------------
# Reference values by hand
# --------------------------------------------------------------------------------------------


def test_componentwise_product_reference():
    # docs/conventions.md §1: (1,2,3) ⊙ (2,3,1) = (2,6,3)
    assert ambient([1, 2, 3], [2, 3, 1]).tolist() == [2.0, 6.0, 3.0]


def test_slides_diffuse_example_float_and_exact():
    # Point (2,1,0), normal (0,0,1), light (6,1,6), white light, r_d = (0.8, 0.6, 0.2):
    # light − point = (4,0,6), |.| = sqrt(16+36) = sqrt(52); N·L = 6/sqrt(52) = 3/sqrt(13).
    n_dot_l = 3 / math.sqrt(13)  # 0.83205...
    expected = [0.8 * n_dot_l, 0.6 * n_dot_l, 0.2 * n_dot_l]
    got = phong(
        [2, 1, 0], [0, 0, 1], [0, 5, 1], [[6, 1, 6]], [WHITE],
        r_a=BLACK, r_d=[0.8, 0.6, 0.2], r_s=BLACK, m=1,
    )  # fmt: skip
    np.testing.assert_allclose(got, expected, rtol=4 * EPS)
    L = normalize([4, 0, 6])
    np.testing.assert_allclose(
        diffuse([0, 0, 1], L, [0.8, 0.6, 0.2], WHITE), expected, rtol=4 * EPS
    )
    r_d = (Fraction(4, 5), Fraction(3, 5), Fraction(1, 5))
    ex = exact_diffuse((2, 1, 0), (0, 0, 1), (6, 1, 6), r_d, (1, 1, 1))
    for c, r in zip(ex, r_d, strict=True):
        assert sympy.simplify(c - exact_number(r) * 3 / sympy.sqrt(13)) == 0
    assert exact_normalize((4, 0, 6))[2] == 3 / sympy.sqrt(13)


def test_phong_specular_by_hand():
    # N = (0,0,1), L = (3,0,4)/5 = (0.6,0,0.8): R = 2·0.8·(0,0,1) − L = (−0.6, 0, 0.8).
    # Eye straight above the point, E = (0,0,1): R·E = 0.8; m = 2: 0.8² = 0.64.
    # r_s = (1, 0.5, 0.25), white: (0.64, 0.32, 0.16).
    R = reflect([0, 0, 1], [0.6, 0, 0.8])
    np.testing.assert_allclose(R, [-0.6, 0, 0.8], atol=2 * EPS)
    got = specular([0, 0, 1], [0.6, 0, 0.8], [0, 0, 1], [1, 0.5, 0.25], WHITE, 2)
    np.testing.assert_allclose(got, [0.64, 0.32, 0.16], rtol=8 * EPS)
    terms = phong_terms(
        [0, 0, 0], [0, 0, 1], [0, 0, 5], [[3, 0, 4]], [WHITE],
        r_a=BLACK, r_d=BLACK, r_s=[1, 0.5, 0.25], m=2,
    )  # fmt: skip
    np.testing.assert_allclose(terms.specular[0], [0.64, 0.32, 0.16], rtol=8 * EPS)
    ex = exact_specular((0, 0, 0), (0, 0, 1), (3, 0, 4), (0, 0, 5), (1, 0.5, 0.25), (1, 1, 1), 2)
    assert ex == (sympy.Rational(16, 25), sympy.Rational(8, 25), sympy.Rational(4, 25))


def test_blinn_phong_specular_by_hand():
    # L = (0.6,0,0.8), E = (0,0,1): L+E = (0.6,0,1.8), |L+E|² = 0.36+3.24 = 3.6,
    # N·H = 1.8/sqrt(3.6); (N·H)^4 = (3.24/3.6)² = 0.9² = 0.81.
    got = specular(
        [0, 0, 1], [0.6, 0, 0.8], [0, 0, 1], WHITE, [1, 2, 0], 4, model=SpecularModel.BLINN
    )
    np.testing.assert_allclose(got, [0.81, 1.62, 0.0], rtol=16 * EPS)
    H = half_vector([0.6, 0, 0.8], [0, 0, 1])
    np.testing.assert_allclose(H, np.array([0.6, 0, 1.8]) / math.sqrt(3.6), rtol=4 * EPS)
    ex = exact_specular(
        (0, 0, 0), (0, 0, 1), (3, 0, 4), (0, 0, 1), (1, 1, 1), (1, 2, 0), 4,
        model=SpecularModel.BLINN,
    )  # fmt: skip
    assert [sympy.nsimplify(c) for c in ex] == [sympy.Rational(81, 100), sympy.Rational(81, 50), 0]


def test_two_lights_total_by_hand():
    # Point 0, N = z. Light A (3,0,4): N·L = 0.8; light B (0,-4,3): N·L = 0.6.
    # r_d = (1, 0.5, 0), colours A = (1,1,1), B = (0,1,2): diffuse A = (0.8, 0.4, 0),
    # diffuse B = (0, 0.3, 0)·... = (1·0·0.6, 0.5·1·0.6, 0·2·0.6) = (0, 0.3, 0).
    # ambient r_a ⊙ L_a = (0.5,0.5,0.5) ⊙ (0.2,0.4,0) = (0.1, 0.2, 0). Total (0.9, 0.9, 0).
    got = phong(
        [0, 0, 0], [0, 0, 2], [0, 0, 9], [[3, 0, 4], [0, -4, 3]], [[1, 1, 1], [0, 1, 2]],
        r_a=[0.5, 0.5, 0.5], r_d=[1, 0.5, 0], r_s=BLACK, m=3, ambient_light=[0.2, 0.4, 0],
    )  # fmt: skip
    np.testing.assert_allclose(got, [0.9, 0.9, 0.0], rtol=8 * EPS, atol=ZERO_FLOOR)
    assert float(dot([1, 2, 3], [4, 5, 6])) == 32.0  # 4 + 10 + 18


def test_results_are_not_clamped():
    # docs/conventions.md §1: luminances may exceed 1. r_d = 2, light (0,0,1) above: N·L = 1 → 2·3.
    got = phong([0, 0, 0], [0, 0, 1], [0, 0, 2], [[0, 0, 1]], [[3, 3, 3]],
                r_a=BLACK, r_d=[2, 2, 2], r_s=BLACK, m=1)  # fmt: skip
    assert got.tolist() == [6.0, 6.0, 6.0]


# --------------------------------------------------------------------------------------------
# Normalisation (docs/conventions.md §7)
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "v",
    [
        [3e200, 0.0, 4e200],
        [1e200, 1e200, 1e200],
        [1e-200, 2e-200, 2e-200],
        [3e-200, 0.0, -4e-200],
        [5e-324, 0.0, 0.0],
        [5e-324, 5e-324, 5e-324],
        [1e200, 1e-200, 5e-324],
        [1e308, -1e308, 1e308],
    ],
)
def test_normalize_extreme_scales_within_2_ulp(v):
    got = normalize(v)
    assert np.isfinite(got).all()
    for g, e in zip(got.tolist(), exact_unit(v), strict=True):
        assert ulps(g, e) <= 2.0


def test_numpy_norm_fails_where_normalize_does_not():
    # docs/conventions.md §7: np.linalg.norm squares without scaling.
    with np.errstate(over="ignore", under="ignore"):
        assert np.linalg.norm([1e200, 0, 0]) == np.inf
        assert np.linalg.norm([1e-200, 0, 0]) == 0.0
    assert normalize([1e200, 0, 0]).tolist() == [1.0, 0.0, 0.0]
    assert normalize([1e-200, 0, 0]).tolist() == [1.0, 0.0, 0.0]


finite_components = st.floats(allow_nan=False, allow_infinity=False)


@FAST
@given(st.lists(finite_components, min_size=3, max_size=3))
def test_normalize_random_scales_within_stated_bound(v):
    # Stated bound: 2.5 ulp of the exact component (power-of-two scaling is exact; the norm
    # and the final division add ≈ 2 ulp at worst; measured max 2.002 over 20000 vectors).
    assume(any(x != 0.0 for x in v))
    got = normalize(v)
    for g, e in zip(got.tolist(), exact_unit(v), strict=True):
        assert ulps(g, e) <= 2.5


def test_normalize_broadcasts_and_axis():
    a = np.array([[[3.0, 0, 4], [0, 5, 0]], [[1, 1, 1], [2, 0, 0]]])
    got = normalize(a)
    for idx in np.ndindex(2, 2):
        assert np.array_equal(got[idx], normalize(a[idx]))
    assert np.array_equal(normalize(a.T, axis=0), got.T)


def test_zero_vector_errors():
    with pytest.raises(ZeroVectorError, match="zero vector"):
        normalize([0, 0, 0])
    with pytest.raises(ZeroVectorError, match=r"index \(1,\)"):
        normalize([[1, 0, 0], [0, 0, 0], [0, 1, 0]])
    with pytest.raises(ZeroVectorError, match="finite"):
        normalize([np.nan, 0, 1])
    with pytest.raises(ZeroVectorError, match="finite"):
        normalize([np.inf, 0, 1])
    with pytest.raises(ZeroVectorError):
        exact_normalize((0, 0, 0))


def test_phong_errors_name_the_culprit():
    kw = dict(r_a=BLACK, r_d=WHITE, r_s=WHITE, m=1)
    with pytest.raises(ZeroVectorError, match=r"normal at index \(1,\)"):
        phong([[0, 0, 0], [1, 0, 0]], [[0, 0, 1], [0, 0, 0]], [0, 0, 5], [[0, 0, 3]], [WHITE], **kw)
    with pytest.raises(ZeroVectorError, match=r"eye coincides with the point at index \(1,\)"):
        phong([[0, 0, 0], [0, 0, 5]], [0, 0, 1], [0, 0, 5], [[0, 0, 3]], [WHITE], **kw)
    with pytest.raises(ZeroVectorError, match=r"eye coincides with the point: "):
        phong([0, 0, 5], [0, 0, 1], [0, 0, 5], [[0, 0, 3]], [WHITE], **kw)
    with pytest.raises(ZeroVectorError, match=r"Light 1 .* coincides with the point"):
        phong([[0, 0, 0], [1, 2, 3]], [0, 0, 1], [0, 0, 5], [[0, 0, 3], [1, 2, 3]],
              [WHITE, WHITE], **kw)  # fmt: skip
    with pytest.raises(DomainError, match="shininess"):
        phong([0, 0, 0], [0, 0, 1], [0, 0, 5], [[0, 0, 3]], [WHITE], r_a=BLACK, r_d=WHITE,
              r_s=WHITE, m=-1)  # fmt: skip
    with pytest.raises(DomainError, match="RGB"):
        ambient([-1, 0, 0], WHITE)
    with pytest.raises(DomainError, match="numbers"):
        phong("0 0 0", [0, 0, 1], [0, 0, 5], [[0, 0, 3]], [WHITE], **kw)
    with pytest.raises(DomainError, match="unit vector"):
        diffuse([0, 0, 2], [0, 0, 1], WHITE, WHITE)
    with pytest.raises(DomainError, match="text"):
        exact_number("1/2")


# --------------------------------------------------------------------------------------------
# Edge-case policies
# --------------------------------------------------------------------------------------------


def test_opposite_light_and_eye_give_no_highlight_not_nan():
    # docs/conventions.md §1: L + E = 0 → H undefined → no highlight.
    assert half_vector([0, 0, 1], [0, 0, -1]).tolist() == [0.0, 0.0, 0.0]
    assert half_vector([[0.6, 0, 0.8]], [[-0.6, 0, -0.8]]).tolist() == [[0.0, 0.0, 0.0]]
    got = specular([0, 0, 1], [0.6, 0, 0.8], [-0.6, 0, -0.8], WHITE, WHITE, 5,
                   model=SpecularModel.BLINN, backface=Backface.SLIDES)  # fmt: skip
    assert got.tolist() == [0.0, 0.0, 0.0]
    # Positions: light (3,0,4) and eye (−6,0,−8) seen from 0 are exactly opposite, but the
    # float L and E need not sum to exactly 0; they still give no highlight and no NaN.
    for bf in Backface:
        t = phong_terms([0, 0, 0], [0, 0, 1], [-6, 0, -8], [[3, 0, 4]], [WHITE],
                        r_a=BLACK, r_d=BLACK, r_s=WHITE, m=3, model=SpecularModel.BLINN,
                        backface=bf)  # fmt: skip
        assert t.specular.tolist() == [[0.0, 0.0, 0.0]]
    q = sympy.Rational(1, 5)
    assert exact_half_vector((3 * q, 0, 4 * q), (-3 * q, 0, -4 * q)) == (0, 0, 0)


def test_powers_never_complex_or_nan():
    # (−1e−17) ** 0.5 would be complex (docs/conventions.md §7): max(0, x) ** m instead.
    x = np.array([-1e-17, -1.0, 0.0, 1e-300, 0.5, 1.0])
    for m in (0.0, 0.5, 1.0, 7.0, 1e4):
        got = lighting._power(x, m)
        assert np.isfinite(got).all() and (got >= 0).all() and got.dtype == np.float64
    # m = 0: the condition x > 0 wins (0**0 would be 1).
    assert lighting._power(np.array([-0.5, 0.0, 0.5]), 0.0).tolist() == [0.0, 0.0, 1.0]
    # a cosine a few ulps above 1 is clamped
    assert specular([0, 0, 1], [0, 0, 1], [0, 0, 1], WHITE, WHITE, 1e4).tolist() == [1, 1, 1]


@pytest.mark.parametrize(
    ("n", "u"), [((-4, -3, 0), (-3, 4, 0)), ((-4, 0, 3), (-3, 0, -4)), ((-3, -4, 0), (4, -3, 0))]
)
def test_grazing_integer_light_is_not_facing(n, u):
    # The light lies exactly in the tangent plane: n·u = 12 − 12 = 0, so N·L = 0 exactly, but
    # the float N = normalize(n) gives N·u ≈ +9e-17·|u| (checked below). The eye sits in the
    # mirror direction R = −L, so a "facing" decision would switch on a full OPENGL highlight.
    N = normalize(n)
    assert (N[0] * u[0] + N[1] * u[1]) + N[2] * u[2] > 0.0  # rounding says "facing"
    kw = dict(r_a=BLACK, r_d=WHITE, r_s=WHITE, m=1)
    for k in (1.0, 3.0, 1e6):
        light = [[k * c for c in u]]
        eye = [-k * c for c in u]
        t = phong_terms([0, 0, 0], n, eye, light, [WHITE], **kw)
        assert t.diffuse.tolist() == [[0.0, 0.0, 0.0]]
        assert t.specular.tolist() == [[0.0, 0.0, 0.0]]
        ex = exact_phong_terms((0, 0, 0), n, eye, light, [(1, 1, 1)], r_a=(0, 0, 0),
                               r_d=(1, 1, 1), r_s=(1, 1, 1), m=1)  # fmt: skip
        assert ex.lights[0].n_dot_l == 0 and ex.total == (0, 0, 0)


def test_backface_conventions_differ_on_constructed_scene():
    # Light below the surface: L = (0, 0.6, −0.8), N·L = −0.8; R = 2(−0.8)(0,0,1) − L =
    # (0, −0.6, −0.8); the eye at (0,−3,−4) sees E = R, R·E = 1: SLIDES gives a highlight,
    # OPENGL (f = 0 for N·L ≤ 0) none. Diffuse is 0 for both.
    args = ([0, 0, 0], [0, 0, 1], [0, -3, -4], [[0, 3, -4]], [[1, 0.5, 0.25]])
    kw = dict(r_a=BLACK, r_d=WHITE, r_s=WHITE, m=10)
    gl = phong(*args, backface=Backface.OPENGL, **kw)
    sl = phong(*args, backface=Backface.SLIDES, **kw)
    assert gl.tolist() == [0.0, 0.0, 0.0]
    np.testing.assert_allclose(sl, [1, 0.5, 0.25], rtol=BY_HAND_REL)
    assert backface_conventions_differ(*args[:4]).tolist() == [True]
    half, quarter = Fraction(1, 2), Fraction(1, 4)
    ex = exact_specular((0, 0, 0), (0, 0, 1), (0, 3, -4), (0, -3, -4), (1, 1, 1),
                        (1, half, quarter), 10, backface=Backface.SLIDES)  # fmt: skip
    assert ex == (1, sympy.Rational(1, 2), sympy.Rational(1, 4))
    assert exact_phong_terms((0, 0, 0), (0, 0, 1), (0, -3, -4), [(0, 3, -4)], [(1, 1, 1)],
                             r_a=(0, 0, 0), r_d=(1, 1, 1), r_s=(1, 1, 1),
                             m=10).lights[0].conventions_differ  # fmt: skip


small = st.integers(-6, 6)
vec3 = st.tuples(small, small, small)
nonzero_vec3 = vec3.filter(lambda v: v != (0, 0, 0))


@FAST
@given(
    n=nonzero_vec3,
    eye=vec3,
    lights=st.lists(vec3, min_size=1, max_size=5),
    model=st.sampled_from(SpecularModel),
)
# Exactly grazing light with R·E = 0 exactly: float R·E ~ 1e-16 must give no highlight.
@example(n=(1, -5, 3), eye=(1, -5, 3), lights=[(1, 2, 3)], model=SpecularModel.PHONG)
def test_backface_conventions_agree_where_they_should(n, eye, lights, model):
    assume(eye != (0, 0, 0) and all(lp != (0, 0, 0) for lp in lights))
    kw = dict(r_a=[0.1, 0.2, 0.3], r_d=[0.5, 0.5, 0.5], r_s=[0.7, 0.6, 0.5], m=3, model=model)
    args = ([0, 0, 0], n, eye, lights, [[1, 1, 1]] * len(lights))
    gl = phong_terms(*args, backface=Backface.OPENGL, **kw)
    sl = phong_terms(*args, backface=Backface.SLIDES, **kw)
    differ = backface_conventions_differ(*args[:4], model=model)
    assert np.array_equal(gl.diffuse, sl.diffuse)
    assert np.array_equal(gl.specular[~differ], sl.specular[~differ])
    assert (gl.specular[differ] == 0).all() and (sl.specular[differ] > 0).all()
    if not differ.any():
        assert np.array_equal(gl.total, sl.total)


# --------------------------------------------------------------------------------------------
# Broadcasting, batching, skipping
# --------------------------------------------------------------------------------------------


def random_scene(seed: int, P: int, J: int, away: float = 0.5):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-5, 5, (P, 3))
    normals = rng.normal(size=(P, 3))
    lights = rng.uniform(-10, 10, (J, 3))
    colors = rng.uniform(0, 1, (J, 3))
    colors[rng.random(J) < 0.2] = 0.0
    spec = rng.uniform(0, 1, (J, 3))
    spec[rng.random(J) < 0.2] = 0.0
    return points, normals, lights, colors, spec


def test_batch_equals_one_at_a_time_bitwise():
    points, normals, lights, colors, spec = random_scene(1, 25, 11)
    kw = dict(r_a=[0.1, 0.2, 0.3], r_d=[0.5, 0.6, 0.7], r_s=[0.9, 0.8, 0.7], m=13.5,
              ambient_light=[1, 1, 1], light_specular=spec)  # fmt: skip
    for model in SpecularModel:
        for bf in Backface:
            batch = phong(points, normals, [1, 2, 20], lights, colors, model=model, backface=bf,
                          **kw)  # fmt: skip
            single = np.stack([
                phong(p, n, [1, 2, 20], lights, colors, model=model, backface=bf, **kw)
                for p, n in zip(points, normals, strict=True)
            ])  # fmt: skip
            assert np.array_equal(batch, single)
            shaped = phong(points.reshape(5, 5, 3), normals.reshape(5, 5, 3), [1, 2, 20],
                           lights, colors, model=model, backface=bf, **kw)  # fmt: skip
            assert shaped.shape == (5, 5, 3)
            assert np.array_equal(shaped.reshape(25, 3), batch)


def test_terms_broadcast_like_the_single_term_functions():
    rng = np.random.default_rng(2)
    N = normalize(rng.normal(size=(7, 3)))
    L = normalize(rng.normal(size=(7, 3)))
    E = normalize(rng.normal(size=(7, 3)))
    r, c = rng.uniform(0, 1, (7, 3)), rng.uniform(0, 1, 3)
    d = diffuse(N, L, r, c)
    assert d.shape == (7, 3)
    assert all(np.array_equal(d[i], diffuse(N[i], L[i], r[i], c)) for i in range(7))
    for model in SpecularModel:
        for bf in Backface:
            s = specular(N, L, E, r, c, 4.5, model=model, backface=bf)
            assert all(
                np.array_equal(
                    s[i], specular(N[i], L[i], E[i], r[i], c, 4.5, model=model, backface=bf)
                )  # fmt: skip
                for i in range(7)
            )
    assert np.array_equal(reflect(N, L)[3], reflect(N[3], L[3]))
    assert np.array_equal(half_vector(L, E)[3], half_vector(L[3], E[3]))
    assert np.array_equal(ambient(r, c)[3], ambient(r[3], c))


def test_phong_matches_the_term_functions():
    points, normals, lights, colors, _ = random_scene(3, 9, 4)
    eye = np.array([0.5, -1.0, 12.0])
    for model in SpecularModel:
        t = phong_terms(points, normals, eye, lights, colors, r_a=[0.2, 0.2, 0.2],
                        r_d=[0.3, 0.6, 0.9], r_s=[1, 1, 1], m=8, ambient_light=[1, 0.5, 0.25],
                        model=model)  # fmt: skip
        for i, (x, n) in enumerate(zip(points, normals, strict=True)):
            N, E = normalize(n), normalize(eye - x)
            for j, lp in enumerate(lights):
                L = normalize(lp - x)
                dj = diffuse(N, L, [0.3, 0.6, 0.9], colors[j])
                sj = specular(N, L, E, [1, 1, 1], colors[j], 8, model=model)
                np.testing.assert_allclose(
                    t.diffuse[i, j], dj, rtol=TERMS_DIFFUSE_REL, atol=TERMS_ABS
                )
                np.testing.assert_allclose(
                    t.specular[i, j], sj, rtol=TERMS_SPECULAR_REL, atol=TERMS_ABS
                )
        amb = np.array([0.2, 0.1, 0.05])
        np.testing.assert_allclose(
            t.total, amb + t.diffuse.sum(axis=1) + t.specular.sum(axis=1), rtol=TERMS_SUM_REL
        )


@FAST
@given(
    seed=st.integers(0, 2**32 - 1),
    P=st.integers(1, 40),
    J=st.integers(1, 9),
    model=st.sampled_from(SpecularModel),
    backface=st.sampled_from(Backface),
    chunk=st.sampled_from([1, 5, 16, 1 << 16]),
    m=st.sampled_from([0.0, 1.0, 2.5, 40.0, 1e4]),
    zero_rs=st.booleans(),
    per_point=st.booleans(),
)
def test_skip_is_bitwise_identical(seed, P, J, model, backface, chunk, m, zero_rs, per_point):
    points, normals, lights, colors, spec = random_scene(seed, P, J)
    rng = np.random.default_rng(seed + 1)
    r_d = rng.uniform(0, 1, (P, 3)) if per_point else [0.5, 0.6, 0.7]
    r_s = BLACK if zero_rs else [0.9, 0.8, 0.7]
    kw = dict(r_a=[0.1, 0.0, 0.3], r_d=r_d, r_s=r_s, m=m, ambient_light=[1, 1, 1],
              light_specular=spec, model=model, backface=backface)  # fmt: skip
    eye = [1.0, 2.0, 8.0]
    with mock.patch.object(lighting, "PAIR_CHUNK", chunk):
        fast = phong(points, normals, eye, lights, colors, skip=True, **kw)
        full = phong(points, normals, eye, lights, colors, skip=False, **kw)
        t_fast = phong_terms(points, normals, eye, lights, colors, skip=True, **kw)
        t_full = phong_terms(points, normals, eye, lights, colors, skip=False, **kw)
    default = phong(points, normals, eye, lights, colors, skip=True, **kw)
    assert np.isfinite(fast).all()
    assert np.array_equal(fast, full)
    assert np.array_equal(fast, default)  # the block size changes nothing
    assert np.array_equal(t_fast.total, fast) and np.array_equal(t_full.total, fast)
    assert np.array_equal(t_fast.diffuse, t_full.diffuse)
    assert np.array_equal(t_fast.specular, t_full.specular)


def test_skip_really_skips_the_expensive_work():
    # 8 points on z = 0 facing up; 1 light above, 3 below: with skip, only the 8 facing pairs
    # are normalised and raised to the power (OPENGL); without, all 32.
    points = np.c_[np.arange(8.0), np.zeros(8), np.zeros(8)]
    lights = [[0, 0, 5], [1, 1, -5], [2, 0, -1], [3, 3, -2]]
    sizes: dict[str, list[int]] = {"pow": [], "unit": []}
    real_power, real_unit3 = lighting._power, lighting._unit3

    def power(x, m):
        sizes["pow"].append(x.size)
        return real_power(x, m)

    def unit3(x, y, z, **kw):
        sizes["unit"].append(x.size)
        return real_unit3(x, y, z, **kw)

    kw = dict(r_a=BLACK, r_d=WHITE, r_s=WHITE, m=5)
    with mock.patch.object(lighting, "_power", power), mock.patch.object(lighting, "_unit3", unit3):
        for skip, expected in ((True, 8), (False, 32)):
            sizes["pow"].clear()
            sizes["unit"].clear()
            phong(points, [0, 0, 1], [0, 0, 9], lights, [WHITE] * 4, skip=skip, **kw)
            assert sum(sizes["pow"]) == expected
            assert sum(sizes["unit"]) == expected + 16  # + N and E, once per point
        sizes["pow"].clear()
        # zero r_s: no specular work at all
        phong(points, [0, 0, 1], [0, 0, 9], lights, [WHITE] * 4,
              r_a=BLACK, r_d=WHITE, r_s=BLACK, m=5)  # fmt: skip
        assert sizes["pow"] == []


def test_reference_float_agrees_with_phong():
    points, normals, lights, colors, spec = random_scene(4, 50, 6)
    for model in SpecularModel:
        for bf in Backface:
            kw = dict(r_a=[0.1, 0.2, 0.3], r_d=[0.5, 0.6, 0.7], r_s=[0.9, 0.8, 0.7], m=12,
                      ambient_light=[1, 1, 1], light_specular=spec, model=model,
                      backface=bf)  # fmt: skip
            a = phong(points, normals, [0, 0, 15], lights, colors, **kw)
            b = phong_reference_float(points, normals, [0, 0, 15], lights, colors, **kw)
            np.testing.assert_allclose(a, b, rtol=REFERENCE_REL, atol=REFERENCE_ABS)


# --------------------------------------------------------------------------------------------
# Exact (sympy) versus float64
# --------------------------------------------------------------------------------------------


def _halfway_slack(point, eye, light, model) -> float:
    """Blinn-Phong's H = (L̂ + V̂)/|L̂ + V̂|: the few ulps by which the float unit vectors
    differ from the exact ones become an error of about 16·eps/|L̂ + V̂| in H, and so in N·H.
    Where the light is nearly opposite the eye the sum nearly cancels: at |L̂ + V̂| ≈ 1e-11
    H from the float L̂ and V̂ may be off by about 4e-4 (the exact path is not; the code says
    so at OPPOSITE_TOLERANCE). 0 for Phong, whose R has no such cancellation."""
    if model is not SpecularModel.BLINN:
        return 0.0
    to_l = np.subtract(light, point, dtype=float)
    to_e = np.subtract(eye, point, dtype=float)
    s = float(np.linalg.norm(to_l / np.linalg.norm(to_l) + to_e / np.linalg.norm(to_e)))
    return 16 * EPS / s if s > 0 else 0.0  # exactly opposite: no highlight on both paths


def compare_with_exact(point, normal, eye, lights, colors, r_a, r_d, r_s, m, La, model, bf,
                       *, rel=EXACT_REL, spec_abs_per_m=16 * EPS, diff_abs=16 * EPS,
                       decision_band=0.0):  # fmt: skip
    """Float64 phong_terms against exact_phong_terms, term by term.

    Stated bound per component: |float − exact| <= rel·|exact| + absolute part, where the
    absolute part is diff_abs·(r_d ⊙ L_d) for diffuse (an absolute error of N·L of a few eps
    matters where N·L ≈ 0) and m·spec_abs_per_m·(r_s ⊙ L_s) for specular (x^m amplifies an
    absolute error δ of the cosine to about m·δ), plus for Blinn-Phong m·(r_s ⊙ L_s) times
    the error the halfway vector's cancellation gives N·H (:func:`_halfway_slack`). Where
    the exact N·L lies within ``decision_band`` of 0 the facing decision may go either way (a
    discontinuity under OPENGL): those lights' specular terms are not compared.
    """
    t = phong_terms(point, normal, eye, lights, colors, r_a=r_a, r_d=r_d, r_s=r_s, m=m,
                    ambient_light=La, model=model, backface=bf)  # fmt: skip
    ex = exact_phong_terms(point, normal, eye, lights, colors, r_a=r_a, r_d=r_d, r_s=r_s, m=m,
                           ambient_light=La, model=model, backface=bf)  # fmt: skip
    np.testing.assert_allclose(t.ambient, [to_float(c) for c in ex.ambient], rtol=rel)
    ok = True
    for j, steps in enumerate(ex.lights):
        cd = np.multiply(r_d, colors[j])
        cs = np.multiply(r_s, colors[j])
        ambiguous = abs(to_float(steps.n_dot_l)) <= decision_band
        for c in range(3):
            e_d = to_float(steps.diffuse[c])
            assert abs(t.diffuse[j, c] - e_d) <= rel * abs(e_d) + diff_abs * cd[c], (j, c)
            if ambiguous and bf is Backface.OPENGL:
                ok = False
                continue
            e_s = to_float(steps.specular[c])
            per_m = spec_abs_per_m + _halfway_slack(point, eye, lights[j], model)
            bound = rel * abs(e_s) + max(m, 1) * per_m * cs[c] + ZERO_FLOOR
            assert abs(t.specular[j, c] - e_s) <= bound, (j, c, t.specular[j, c], e_s)
    if ok:
        for c in range(3):
            e = to_float(ex.total[c])
            slack = sum(diff_abs * colors[j][c] * r_d[c] + max(m, 1)
                        * (spec_abs_per_m + _halfway_slack(point, eye, lights[j], model))
                        * colors[j][c] * r_s[c] for j in range(len(lights)))  # fmt: skip
            assert abs(t.total[c] - e) <= rel * abs(e) + slack + ZERO_FLOOR


dyadic = st.integers(0, 8).map(lambda k: k / 8)  # exact in binary: float and exact agree
rgb = st.tuples(dyadic, dyadic, dyadic)


COORDS = st.integers(-5, 5)


@st.composite
def int_scene(draw, coords=COORDS):
    v = st.tuples(coords, coords, coords)
    point = draw(v)
    normal = draw(v.filter(lambda n: n != (0, 0, 0)))
    eye = draw(v.filter(lambda e: e != point))
    lights = draw(st.lists(v.filter(lambda lp: lp != point), min_size=1, max_size=3))
    colors = [draw(rgb) for _ in lights]
    return point, normal, eye, lights, colors


@pytest.mark.slow  # exact sympy arithmetic on 60 examples: ~2.5 s
@SLOW
@given(
    scene=int_scene(),
    r_a=rgb, r_d=rgb, r_s=rgb, La=rgb,
    m=st.integers(0, 12),
    model=st.sampled_from(SpecularModel),
    bf=st.sampled_from(Backface),
)  # fmt: skip
def test_exact_vs_float_small_integer_scenes(scene, r_a, r_d, r_s, La, m, model, bf):
    point, normal, eye, lights, colors = scene
    compare_with_exact(point, normal, eye, lights, colors, r_a, r_d, r_s, m, La, model, bf)


@settings(deadline=None, max_examples=30)
@given(
    scene=int_scene(st.integers(-4, 4)),
    scale=st.sampled_from([1e12, 1e-12, 2.0**40, 3e-9]),
    offset=st.sampled_from([0.0, 1e12, -7.5e11]),
    m=st.integers(1, 8),
    model=st.sampled_from(SpecularModel),
    bf=st.sampled_from(Backface),
)
def test_exact_vs_float_huge_and_tiny_coordinates(scene, scale, offset, m, model, bf):
    # Positions scaled to 1e12 / 1e-12 (and shifted by 1e12); the exact side takes the very
    # same float inputs at their exact binary value.
    point, normal, eye, lights, colors = scene
    off = offset * (scale if scale < 1 else 1.0)

    def f(v):
        return tuple(float(c) * scale + off for c in v)

    p, e, ls = f(point), f(eye), [f(lp) for lp in lights]
    assume(e != p and all(lp != p for lp in ls))
    compare_with_exact(p, normal, e, ls, colors, (0.25, 0.5, 0.75), (0.5, 0.5, 1.0),
                       (1.0, 0.5, 0.25), m, (1.0, 1.0, 1.0), model, bf)  # fmt: skip


@settings(deadline=None, max_examples=30)
@given(
    n=st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(1, 3)),
    t=st.integers(1, 5),
    eps_exp=st.integers(-14, -11),
    sign=st.sampled_from([-1.0, 1.0]),
    eye=st.tuples(st.integers(-5, 5), st.integers(-5, 5), st.integers(-5, 5)),
    model=st.sampled_from(SpecularModel),
    bf=st.sampled_from(Backface),
    m=st.integers(1, 20),
)
@example(n=(0, -2, 1), t=1, eps_exp=-11, sign=1.0, eye=(0, -2, -4), model=SpecularModel.BLINN,
         bf=Backface.OPENGL, m=1)  # fmt: skip  # the eye opposite the light: |L̂ + V̂| ≈ 1e-11
def test_exact_vs_float_grazing_light(n, t, eps_exp, sign, eye, model, bf, m):
    # Light at t·u ± 10^k·n from the point 0, with u ⟂ n: N·L is within ~1e-11 of 0.
    u = np.cross(n, (1, 0, 0)) if n[1] or n[2] else np.cross(n, (0, 1, 0))
    assume(np.any(u) and eye != (0, 0, 0))
    light = tuple(float(t * a + sign * 10.0**eps_exp * b) for a, b in zip(u, n, strict=True))
    # The absolute bound for diffuse covers N·L ≈ 0; the facing decision may flip only where
    # |N·L| <= 1e-14 (FACING_TOLERANCE plus rounding), so those highlights are not compared.
    compare_with_exact((0, 0, 0), n, eye, [light], [(1.0, 1.0, 1.0)], (0.0, 0.0, 0.0),
                       (1.0, 0.5, 0.25), (1.0, 1.0, 1.0), m, (0.0, 0.0, 0.0), model, bf,
                       decision_band=FACING_BAND)  # fmt: skip


@pytest.mark.slow  # exact sympy powers up to m = 10,000: ~2.5 s
@settings(deadline=None, max_examples=30)
@given(
    n=st.tuples(st.integers(-2, 2), st.integers(-2, 2), st.integers(1, 3)),
    d=st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(1, 4)),
    wobble=st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3)),
    k=st.sampled_from([50, 200, 1000]),
    m=st.sampled_from([100, 1000, 5000, 10000]),
    model=st.sampled_from(SpecularModel),
)
def test_exact_vs_float_huge_shininess(n, d, wobble, k, m, model):
    # Eye near the mirror direction of the light, so (R·E)^m with m up to 1e4 is not
    # negligible. Mirror of d about n: 2(n·d)n − |n|² d (integers, scaled by |n|²).
    nn = np.array(n)
    dd = np.array(d)
    assume(int(nn @ dd) > 0)
    mirror = 2 * int(nn @ dd) * nn - int(nn @ nn) * dd
    eye = tuple(int(c) for c in k * mirror + np.array(wobble))
    assume(eye != (0, 0, 0))
    # Stated bound: x^m amplifies the relative error of the cosine x ≈ 1 (a few eps) by m:
    # relative error <= 1e-12 + m·32·eps.
    for bf in Backface:
        compare_with_exact((0, 0, 0), n, eye, [d], [(1.0, 1.0, 1.0)], (0.0, 0.0, 0.0),
                           (0.0, 0.0, 0.0), (1.0, 0.5, 0.25), m, (0.0, 0.0, 0.0), model, bf,
                           rel=EXACT_REL + m * 32 * EPS)  # fmt: skip


def test_exact_twins_by_hand():
    # R for N = z, L = (3,0,4)/5: (−3/5, 0, 4/5); H for L = x, E = y: (1,1,0)/sqrt(2).
    L = exact_normalize((3, 0, 4))
    assert L == (sympy.Rational(3, 5), 0, sympy.Rational(4, 5))
    assert exact_reflect((0, 0, 1), L) == (-sympy.Rational(3, 5), 0, sympy.Rational(4, 5))
    H = exact_half_vector((1, 0, 0), (0, 1, 0))
    assert H == (1 / sympy.sqrt(2), 1 / sympy.sqrt(2), 0)
    assert to_float(sympy.sqrt(2)) == math.sqrt(2)  # correctly rounded
    assert to_float(sympy.Rational(1, 10)) == 0.1
    # floats are taken at their exact binary value, never through text
    assert exact_number(0.1) == sympy.Rational(3602879701896397, 36028797018963968)
    assert exact_number(Decimal("0.1")) == sympy.Rational(1, 10)


@given(st.fractions(max_denominator=10**6).filter(lambda q: q != 0), st.integers(2, 10**7))
def test_a_rational_surd_is_its_own_simpler_form(q, n):
    # the worked solution skips radsimp(expand(e)) for q·√n (exact.rational_surd): that form
    # is what sympy gives back anyway; its sign and finiteness are read from its shape
    from cgtutor.math.exact import _sign, exact_number, rational_surd

    e = sympy.Rational(q.numerator, q.denominator) * sympy.sqrt(n)
    full = sympy.radsimp(sympy.expand(e))
    assert full == e and sympy.sstr(full) == sympy.sstr(e)
    assert rational_surd(e)
    assert _sign(e) == (1 if q > 0 else -1) == (1 if e.is_positive else -1)
    assert rational_surd(sympy.sqrt(n)) and _sign(sympy.sqrt(n)) == 1
    assert exact_number(e) is e
    assert not rational_surd(sympy.sqrt(2) + 1) and not rational_surd(sympy.sqrt(sympy.sqrt(2) + 1))
