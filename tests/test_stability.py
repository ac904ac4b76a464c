"""The default (float64 robust) paths held to exact results on the stress families (issue 5).

References are exact: Fractions (with 40-digit square roots, logarithms and exponentials for
lighting), computed in cgtutor.kernels.kernels from the exact binary values of the float inputs.
The bounds are the named constants of cgtutor.kernels.bounds (quoted in the README).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cgtutor import answers
from cgtutor.bench import bounds, kernels
from cgtutor.math import mipmap, shading, texture

N = 400  # stress items per continuous kernel


def _robust(kernel: str):  # noqa: ANN202
    return dict((m[0], m[2]) for m in kernels.KERNELS[kernel].methods)["float64-robust"]


@pytest.mark.parametrize(
    ("kernel", "n"),
    [
        ("diffuse", N),
        ("specular", N),
        ("phong", 60),
        ("barycentric", N),
        ("bilinear", N),
        ("mipmap", 40),
    ],  # fmt: skip
)
@pytest.mark.parametrize("family", ["stress", "typical"])
def test_continuous_default_paths_meet_stated_bounds(kernel: str, n: int, family: str) -> None:
    inp = kernels.make_inputs(kernel, family, n, seed=11)
    out = np.asarray(_robust(kernel)(inp))
    assert np.all(np.isfinite(out))
    ref = kernels.reference(kernel, inp)
    ratios = bounds.bound_ratios(kernel, inp, out, ref)
    assert len(ratios) >= 0.95 * kernels.batch_size(inp)
    assert max(ratios) <= bounds.KERNEL_BOUND[kernel]


def test_textbook_norm_overflows_where_robust_does_not() -> None:
    # docs/conventions.md §8: np.linalg.norm of a 1e200 vector is inf; the robust path normalises.
    inp = kernels.make_inputs("diffuse", "stress", N, seed=11)
    assert not np.all(np.isfinite(kernels._diffuse_textbook(inp)))
    assert np.all(np.isfinite(kernels._diffuse_robust(inp)))


def test_sliver_refused_by_cramer_solved_by_edge_form() -> None:
    # θ = 1e-9 rad: Gram determinant sin²θ = 1e-18 is rounding noise; the edge form keeps
    # ε/sin θ ≈ 2e-7 relative accuracy.
    a, b = (0.0, 0.0), (1.0, 0.0)
    c = (math.cos(1e-9), math.sin(1e-9))
    x = (0.5, 0.25e-9)
    with pytest.raises(texture.DegenerateTriangleError):
        texture.barycentric_cramer(a, b, c, x)
    lam = texture.barycentric(a, b, c, x)
    exact = texture.barycentric_exact(a, b, c, x)
    kappa = 1 / math.sin(1e-9)
    for got, want in zip(lam.tolist(), exact):
        assert abs(Fraction(got) - want) <= bounds.BARYCENTRIC_REL_BOUND * bounds.EPS64 * kappa * 2


@settings(deadline=None, max_examples=60)
@given(
    theta_exp=st.floats(-9, -1),
    phi=st.floats(0, 6.28),
    offset_exp=st.floats(-12, 12),
    w=st.tuples(st.floats(0, 1), st.floats(0, 1)),
)
def test_barycentric_slivers_hypothesis(
    theta_exp: float, phi: float, offset_exp: float, w: tuple[float, float]
) -> None:
    theta = 10.0**theta_exp
    o = 10.0**offset_exp
    size = max(1.0, o * 1e-3)
    a = (o, -o)
    b = (a[0] + size * math.cos(phi), a[1] + size * math.sin(phi))
    c = (a[0] + size * math.cos(phi + theta), a[1] + size * math.sin(phi + theta))
    wb, wc = w[0] * 0.5, w[1] * 0.5
    x = (
        a[0] + wb * (b[0] - a[0]) + wc * (c[0] - a[0]),
        a[1] + wb * (b[1] - a[1]) + wc * (c[1] - a[1]),
    )
    try:
        exact = texture.barycentric_exact(a, b, c, x)
    except texture.DegenerateTriangleError:
        return
    inp = {k: np.array([v]) for k, v in zip("abcx", (a, b, c, x))}
    try:
        lam = texture.barycentric(a, b, c, x)
    except texture.DegenerateTriangleError:
        # refused only when the area is below its own rounding error
        assert bounds.bound_units("barycentric", inp, 0) > 1e-3
        return
    assert np.all(np.isfinite(lam))
    ratio = bounds.bound_ratios("barycentric", inp, [lam], [exact])[0]
    assert ratio <= bounds.BARYCENTRIC_REL_BOUND


def test_mipmap_8bit_extremes_exact() -> None:
    inp = kernels.make_inputs("mipmap", "stress", 40, seed=3)
    tex = np.where(inp["tex"] > 127, 255.0, 0.0)
    levels = mipmap.pyramid_float(tex)
    for k in range(0, len(tex), 7):
        exact = mipmap.pyramid(tex[k].astype(int).tolist())
        for lv, ex in zip(levels, exact):
            assert [[Fraction(v) for v in row] for row in lv[k].tolist()] == [list(r) for r in ex]


# -- discrete outputs: exactly right -----------------------------------------------------------


def test_coverage_exact_on_stress_family() -> None:
    inp = kernels.make_inputs("coverage", "stress", 120, seed=5)
    S = kernels.COVERAGE_SIZE
    for tri in inp["tri"].tolist():
        got = shading.coverage([tuple(p) for p in tri], S, S).mask
        assert np.array_equal(got, kernels._coverage_oracle(tri, S, S)), tri


@settings(deadline=None, max_examples=60)
@given(st.lists(st.tuples(st.integers(-20, 340), st.integers(-20, 340)), min_size=3, max_size=3),
       st.sampled_from([2, 10, 20]))  # fmt: skip
def test_coverage_hypothesis_centres_on_edges(pts: list[tuple[int, int]], den: int) -> None:
    # vertices on a 1/den grid: many centres lie exactly on edges
    tri = [(f"{x}/{den}", f"{y}/{den}") for x, y in pts]
    got = shading.coverage(tri, kernels.COVERAGE_SIZE, kernels.COVERAGE_SIZE).mask
    assert np.array_equal(
        got, kernels._coverage_oracle(tri, kernels.COVERAGE_SIZE, kernels.COVERAGE_SIZE)
    )


def _texel_oracle(s: Fraction, w: int, mode: str) -> int:
    """docs/conventions.md §5 by hand: coordinate-space mirror, ⌊s·w⌋, index wrap."""
    if mode == "mirrored_repeat":
        f = math.floor(s)
        sp = s - f if f % 2 == 0 else 1 - (s - f)
        return min(max(math.floor(sp * w), 0), w - 1)
    i = math.floor(s * w)
    if mode == "repeat":
        return i % w
    if mode == "clamp_to_edge":
        return min(max(i, 0), w - 1)
    return texture.BORDER if i < 0 or i >= w else i


def test_texel_answer_key_path_exact_on_boundaries() -> None:
    inp = kernels.make_inputs("texel", "stress", 3000, seed=5)
    for s, w, m in zip(inp["s"], inp["w"].tolist(), inp["mode"]):
        assert texture.nearest_texel_exact(s, w, m) == _texel_oracle(Fraction(s), w, m), (s, w, m)


def test_texel_float_path_wrong_only_within_rounding_of_a_boundary() -> None:
    # nearest_texel rounds s·w (docs/conventions.md §5); on its own float input it may only miss
    # when
    # s·w (or s'·w for mirrored modes) is within a few ulps of an integer.
    inp = kernels.make_inputs("texel", "stress", 3000, seed=5)
    s = np.array([float(v) for v in inp["s"]])
    got = kernels._texel_robust(inp)[:, 0]
    for k, (sv, w, m) in enumerate(zip(s.tolist(), inp["w"].tolist(), inp["mode"])):
        want = texture.nearest_texel_exact(sv, w, m)
        if got[k] != want:
            q = Fraction(sv)
            if m == "mirrored_repeat":
                f = math.floor(q)
                q = q - f if f % 2 == 0 else 1 - (q - f)
            u = q * w
            assert abs(u - round(u)) <= 4 * bounds.EPS64 * max(1, abs(float(u)), abs(sv) * w)


def test_answers_decisions_exact_on_tolerance_boundaries() -> None:
    inp = kernels.make_inputs("answers", "stress", 600, seed=5)
    got = kernels._answers_robust(inp)[:, 0].tolist()
    want = [r[0] for r in kernels._answers_exact(inp)]
    assert got == want
    # the float textbook comparison gets some of these wrong (0.13 − 0.125 > 0.005 in float)
    assert kernels._answers_textbook(inp)[:, 0].tolist() != want


@settings(deadline=None, max_examples=80)
@given(st.integers(-(10**6), 10**6), st.sampled_from([-1, 0, 1, 2]), st.sampled_from([0, 12, -12]))
def test_answers_hypothesis_ties(cents: int, step: int, exp: int) -> None:
    mag = Fraction(10) ** exp
    key = Fraction(cents, 100) + mag + Fraction(1, 200)
    given_value = Fraction(cents + step, 100) + mag
    text = kernels._decimal_text(given_value)
    ok = answers.Tolerance.places(2).accepts(
        answers.parse_answer(text, expected_count=1).values[0], key
    )
    assert ok == (abs(given_value - key) <= Fraction(1, 200))
