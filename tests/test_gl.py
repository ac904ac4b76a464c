"""Conformance suite: cgtutor's answer keys against a real OpenGL driver (Mesa llvmpipe).

Every test is marked ``gl``. Without an OpenGL context the module is skipped with the reason
from :func:`cgtutor.gl.render.gl_available` -- except under CI (``CI=true``), where a missing
context is an error: CI must not pass by skipping the comparison with the driver.

First the harness itself is checked against values measured on Mesa and quoted in
docs/conventions.md §3, §5 and §6; then cgtutor's math modules are compared with the driver on many
seeded random cases, batched so that the module runs in a few seconds.
"""

from __future__ import annotations

import os
from fractions import Fraction

import numpy as np
import numpy.typing as npt
import pytest

from cgtutor.gl import render as glrender
from cgtutor.math import mipmap, shading, texture
from cgtutor.math.texture import BORDER, Filter, Wrap

pytestmark = pytest.mark.gl

#: Mesa llvmpipe's sub-pixel grid (docs/conventions.md §3): vertices on it reach the rasterizer
# exactly.
GRID = 256
#: Set by CI; there a missing OpenGL context must fail the run instead of skipping it.
CI_FLAG = "CI"
#: float32 machine epsilon: the driver computes coordinates, weights and varyings in float32.
EPS32 = float(np.finfo(np.float32).eps)
#: A coordinate whose float32 value is closer than this many float32 ulps (relative to
#: max(1, |s*w|)) to a texel boundary, without being on it, is left out (docs/conventions.md §5).
NEAR_BOUNDARY_ULPS = 4
#: Tolerances in units of the float32 rounding scale (measured worst cases: about 2.4 for
#: LINEAR weights, 0.73 for varyings, measured with this suite).
WEIGHT_TOLERANCE_ULPS = 8
VARYING_TOLERANCE_ULPS = 4
#: Each mip level adds at most a few float32 roundings of values of magnitude <= 1.
LEVEL_TOLERANCE_ULPS = 8
#: A hand-worked LINEAR blend (0.7) read back from the driver's float32 result: a few float32
#: ulps (2⁻²³ ≈ 1.2e-7) of the blend and the weights.
HARNESS_BLEND_ABS = 1e-6


@pytest.fixture(scope="module", autouse=True)
def gl_context() -> None:
    """Skip the module without OpenGL (or fail it under CI=true)."""
    ok, why = glrender.gl_available()
    if not ok:
        if os.environ.get(CI_FLAG) == "true":
            pytest.fail(f"CI=true but the OpenGL conformance tests cannot run: {why}")
        pytest.skip(why)


def grid_points(rng: np.random.Generator, n: int, lo: float, hi: float) -> npt.NDArray[np.float64]:
    """``n`` random (x, y) on the 1/256 grid in [lo, hi]: exact in float32 and float64."""
    return rng.integers(int(lo * GRID), int(hi * GRID) + 1, size=(n, 2)) / GRID


def assert_same_coverage(triangles: npt.ArrayLike, width: int, height: int) -> None:
    """cgtutor's exact coverage equals the driver's for each triangle (both windings)."""
    failures = []
    for tri in np.asarray(triangles, dtype=np.float64):
        mesa = glrender.render_coverage(tri, width, height)
        mesa_reversed = glrender.render_coverage(tri[::-1], width, height)
        ours = shading.coverage([tuple(v) for v in tri.tolist()], width, height)
        if not (np.array_equal(ours.mask, mesa) and np.array_equal(mesa, mesa_reversed)):
            failures.append((tri.tolist(), int(ours.count), int(mesa.sum())))
        assert ours.count == int(ours.mask.sum())
    assert not failures, (
        f"{len(failures)} triangles differ (vertices, cgtutor, Mesa): {failures[:5]}"
    )
    print(f"coverage: {len(np.asarray(triangles))} triangles in {width}×{height}, both windings, "
          "all equal")  # fmt: skip


# ----------------------------------------------------------------------------------------------
# The harness, against the Mesa values quoted in docs/conventions.md


def test_renderer_is_llvmpipe() -> None:
    # docs/conventions.md's measured values are llvmpipe's; a hardware driver may snap differently.
    assert "llvmpipe" in glrender.gl_renderer()


@pytest.mark.parametrize(
    ("vertices", "size", "count"),
    [
        # docs/conventions.md §3, "Mesa values".
        ([(0, 0), (5, 0), (5, 5)], 8, 15),
        ([(0, 5), (0, 0), (5, 5)], 8, 10),
        ([(0.5, 0.5), (6.5, 0.5), (0.5, 6.5)], 8, 21),
        ([(0.5, 6.5), (6.5, 6.5), (6.5, 0.5)], 8, 15),
        ([(1, 1), (12, 3), (4, 14)], 16, 69),
    ],
)
def test_harness_coverage_counts(
    vertices: list[tuple[float, float]], size: int, count: int
) -> None:
    assert int(glrender.render_coverage(vertices, size, size).sum()) == count


def test_harness_coverage_orientation() -> None:
    # (0,0),(5,0),(5,5) lies below the diagonal y = x: row j = 0 (bottom) has 5 pixels, the
    # top row j = 4 one pixel (i = 4): 5+4+3+2+1 = 15. Nothing above row 4 or right of column 4.
    mask = glrender.render_coverage([(0, 0), (5, 0), (5, 5)], 8, 8)
    assert mask.shape == (8, 8)
    assert mask.sum(axis=1).tolist() == [5, 4, 3, 2, 1, 0, 0, 0]
    assert mask[4, 4] and not mask[4, 3]


def test_harness_shared_diagonal_counted_once() -> None:
    # docs/conventions.md §3: the two halves of the 5x5 square cover 15 + 10 = 25 pixels, none
    # twice.
    counts = glrender.render_count_overlaps(
        [[(0, 0), (5, 0), (5, 5)], [(0, 5), (0, 0), (5, 5)]], 5, 5
    )
    assert counts.tolist() == [[1] * 5] * 5


def test_harness_zero_area_covers_nothing() -> None:
    assert not glrender.render_coverage([(1, 1), (3, 3), (5, 5)], 8, 8).any()


def test_harness_texcoords() -> None:
    # a=(0,0), b=(4,0), c=(0,4) with uv = (0,0), (1,0), (0,1): uv(x, y) = (x/4, y/4).
    # Centre (0.5, 0.5) -> (0.125, 0.125); (2.5, 0.5) -> (0.625, 0.125). Covered: centres with
    # x + y < 4, i.e. i + j <= 2: 3 + 2 + 1 = 6; the centres with i + j = 3 lie on the edge
    # b -> c, which runs upward in CCW order (not a left or bottom edge), so they are out.
    img = glrender.render_texcoords((0, 0), (4, 0), (0, 4), (0, 0), (1, 0), (0, 1), 4, 4)
    assert img.mask.sum() == 6
    assert img.uv[0, 0].tolist() == [0.125, 0.125]
    assert img.uv[0, 2].tolist() == [0.625, 0.125]
    assert img.uv[3, 3].tolist() == [0.0, 0.0]  # not covered


TEXELS_4 = [[0.0, 1.0, 2.0, 3.0]]  # texel i holds the value i


@pytest.mark.parametrize(
    ("wrap", "expected"),
    [
        # docs/conventions.md §5, Mesa values for 4 texels, NEAREST, s = 1.3, -0.2, 2.9, -1.1.
        ("GL_REPEAT", [1, 3, 3, 3]),
        ("GL_MIRRORED_REPEAT", [2, 0, 3, 3]),
        ("GL_CLAMP_TO_EDGE", [3, 0, 3, 0]),
        ("GL_CLAMP_TO_BORDER", [-1, -1, -1, -1]),  # the border colour, -1 here
    ],
)
def test_harness_wrap_modes(wrap: str, expected: list[int]) -> None:
    got = glrender.sample_texture(
        TEXELS_4, [1.3, -0.2, 2.9, -1.1], 0.5, wrap, wrap, "GL_NEAREST", -1.0
    )
    assert got.tolist() == expected


def test_harness_mirrored_boundary_follows_coordinate_space_rule() -> None:
    # docs/conventions.md §5: w = 2, s = -0.5: mirror first (f = -1 odd: s' = 1 - 0.5 = 0.5, texel
    # floor(0.5 * 2) = 1), not floor(s * w) = -1 mirrored to index 0.
    got = glrender.sample_texture([[0.0, 1.0]], -0.5, 0.5, "GL_MIRRORED_REPEAT", "GL_REPEAT")
    assert got.tolist() == 1.0


def test_harness_float32_repeat_rounding() -> None:
    # docs/conventions.md §5: s = float32(-0.2), w = 5: exact s*w is just below -1 (texel 3), Mesa's
    # float32 frac(s) * 5 = 4.0 gives texel 4.
    got = glrender.sample_texture([[0.0, 1.0, 2.0, 3.0, 4.0]], np.float32(-0.2), 0.5)
    assert got.tolist() == 4.0


def test_harness_denormal_coordinates_flushed_to_zero() -> None:
    # docs/conventions.md §5: Mesa flushes denormal coordinates to 0. s = -1e-40 (a float32
    # denormal)
    # then reads texel 0 under REPEAT (exactly: frac(s) * 4 is just below 4, texel 3) and
    # texel 0, not the border, under CLAMP_TO_BORDER. s = -1e-30 is normal: REPEAT gives 3.
    def texel(s: float, wrap: str) -> float:
        return float(glrender.sample_texture(TEXELS_4, s, 0.5, wrap, wrap, "GL_NEAREST", -1.0))

    assert texel(-1e-40, "GL_REPEAT") == 0.0
    assert texel(-1e-40, "GL_CLAMP_TO_BORDER") == 0.0
    assert texel(-1e-30, "GL_REPEAT") == 3.0
    assert texel(-1e-30, "GL_CLAMP_TO_BORDER") == -1.0


def test_harness_linear_blend() -> None:
    # 3x2 texture, value at [row j, column i] = 3j + i. s = 0.1: u = 0.3 - 0.5 = -0.2, i0 = -1
    # (REPEAT: 2), i1 = 0, alpha = 0.8. t = 0.2: v = 0.4 - 0.5 = -0.1, j0 = -1 (REPEAT: 1),
    # j1 = 0, beta = 0.9. Row 1: 0.2*5 + 0.8*3 = 3.4; row 0: 0.2*2 + 0.8*0 = 0.4;
    # 0.1*3.4 + 0.9*0.4 = 0.7.
    tex = [[0.0, 1.0, 2.0], [3.0, 4.0, 5.0]]
    got = glrender.sample_texture(tex, 0.1, 0.2, filter="GL_LINEAR")
    assert got.tolist() == pytest.approx(0.7, abs=HARNESS_BLEND_ABS)


def test_harness_multichannel_texture_shape() -> None:
    tex = np.arange(24, dtype=np.float64).reshape(2, 3, 4)  # [row, column, channel]
    # s = 0.5 -> column 1, t = 0.75 -> row 1: channels 12..15 + 4 = 16..19
    got = glrender.sample_texture(tex, [[0.5]], [[0.75]])
    assert got.shape == (1, 1, 4)
    assert got[0, 0].tolist() == [16.0, 17.0, 18.0, 19.0]


SLIDE_RED = [
    [159, 160, 133, 133],
    [157, 156, 133, 133],
    [110, 113, 8, 107],
    [116, 113, 208, 109],
]


def test_harness_mipmaps_slides() -> None:
    # docs/conventions.md §6: float texture -> the slide formula 158 133 / 113 108 and 128;
    # 8-bit texture -> Mesa's 159 133 / 114 109 and 129.
    f4 = glrender.generate_mipmaps(SLIDE_RED, "f4")
    u1 = glrender.generate_mipmaps(SLIDE_RED, "u1")
    assert [lv.tolist() for lv in f4[1:]] == [[[158, 133], [113, 108]], [[128]]]
    assert [lv.tolist() for lv in u1[1:]] == [[[159, 133], [114, 109]], [[129]]]
    assert f4[0].tolist() == SLIDE_RED and u1[0].dtype == np.uint8


# ----------------------------------------------------------------------------------------------
# Coverage: cgtutor.math.shading.coverage against the driver


def test_coverage_random_small_viewport() -> None:
    rng = np.random.default_rng(20240601)
    tris = grid_points(rng, 3 * 300, 0, 16).reshape(-1, 3, 2)
    assert_same_coverage(tris, 16, 16)


def test_coverage_random_large_viewport() -> None:
    # A viewport that is not a power of two; triangles up to the whole viewport.
    rng = np.random.default_rng(7)
    xs = rng.integers(0, 1000 * GRID + 1, size=(25, 3)) / GRID
    ys = rng.integers(0, 700 * GRID + 1, size=(25, 3)) / GRID
    assert_same_coverage(np.stack([xs, ys], axis=-1), 1000, 700)


def test_coverage_large_viewport_4096() -> None:
    # The largest viewport the harness takes: the NDC round trip still snaps back exactly.
    rng = np.random.default_rng(8)
    assert_same_coverage(grid_points(rng, 3 * 4, 0, 4096).reshape(-1, 3, 2), 4096, 4096)


def test_coverage_off_grid_vertices_with_snap() -> None:
    # Off the 1/256 grid the driver snaps first (docs/conventions.md §3): shading.coverage(snap=256)
    # models the round-half-to-even snap. Half steps (exact ties, exact in float32 in a 16 px
    # viewport) and random float32 vertices.
    rng = np.random.default_rng(9)
    half_steps = rng.integers(0, 16 * 2 * GRID + 1, size=(200, 3, 2)) / (2 * GRID)
    random32 = rng.uniform(0, 16, size=(200, 3, 2)).astype(np.float32).astype(np.float64)
    failures = []
    for tri in np.concatenate([half_steps, random32]):
        mesa = glrender.render_coverage(tri, 16, 16)
        ours = shading.coverage([tuple(v) for v in tri.tolist()], 16, 16, snap=GRID)
        if not np.array_equal(ours.mask, mesa):
            failures.append(tri.tolist())
    assert not failures, failures[:5]


def crossing_triangles() -> npt.NDArray[np.float64]:
    """Seeded triangles with at least one vertex outside the 16 x 16 viewport."""
    rng = np.random.default_rng(20240601)
    tris = grid_points(rng, 3 * 600, -4, 20).reshape(-1, 3, 2)
    outside = ((tris < 0) | (tris > 16)).any(axis=(1, 2))
    return tris[outside]


@pytest.mark.xfail(
    strict=True,
    reason="Mesa clips triangles that leave the viewport; the clipped vertices snap to the "
    "1/256 grid and move the edge by up to 1/512 px, so centres that close to an edge can "
    "flip. shading.coverage models no clipping (docs/opengl.md).",
)
def test_coverage_triangles_crossing_the_viewport_border() -> None:
    assert_same_coverage(crossing_triangles(), 16, 16)


def test_coverage_crossing_differences_are_clipping_only() -> None:
    # Where the two differ for a crossing triangle, the pixel centre lies within 1/256 px of an
    # edge, and drawing the same triangle shifted into a larger viewport (no clipping) agrees.
    differing = 0
    for tri in crossing_triangles():
        mesa = glrender.render_coverage(tri, 16, 16)
        ours = shading.coverage([tuple(v) for v in tri.tolist()], 16, 16).mask
        if np.array_equal(mesa, ours):
            continue
        differing += 1
        for j, i in np.argwhere(mesa != ours):
            centre = np.array([i + 0.5, j + 0.5])
            edge = np.roll(tri, -1, axis=0) - tri
            off = centre - tri
            distance = np.abs(edge[:, 0] * off[:, 1] - edge[:, 1] * off[:, 0]) / np.hypot(
                edge[:, 0], edge[:, 1]
            )
            assert distance.min() < 1 / GRID, (tri.tolist(), (i, j))
        unclipped = glrender.render_coverage(tri + 8, 32, 32)[8:24, 8:24]
        assert np.array_equal(unclipped, ours), tri.tolist()
    assert differing > 0  # the xfail above really fails
    print(f"coverage, crossing the viewport border: {differing} of {len(crossing_triangles())} "
          "triangles differ, each by clipping only")  # fmt: skip


def test_coverage_vertices_on_pixel_centres() -> None:
    rng = np.random.default_rng(11)
    tris = rng.integers(0, 12, size=(300, 3, 2)) + 0.5
    assert_same_coverage(tris, 12, 12)


def test_coverage_integer_vertices() -> None:
    rng = np.random.default_rng(12)
    tris = rng.integers(0, 13, size=(300, 3, 2)).astype(np.float64)
    assert_same_coverage(tris, 12, 12)


def test_coverage_edges_through_pixel_centres() -> None:
    # Two vertices on pixel centres so that the edge between them runs through centres:
    # horizontal (dy = 0), vertical (dx = 0) and diagonal (|dx| = |dy|); the third vertex is
    # anywhere on the grid (either side, so both windings and all tie cases occur).
    rng = np.random.default_rng(13)
    tris = []
    for direction in [(1, 0), (0, 1), (1, 1), (1, -1), (-1, 0), (0, -1), (-1, -1), (-1, 1)]:
        for _ in range(40):
            a = rng.integers(2, 14, size=2) + 0.5
            b = a + rng.integers(1, 8) * np.array(direction)
            c = grid_points(rng, 1, 0, 16)[0]
            tris.append([a, b, c])
    assert_same_coverage(np.array(tris), 16, 16)


def test_coverage_slivers() -> None:
    # Long thin triangles: c is 1/256 to 3/256 px off the line through a and b, or on
    # centres along a shallow line (slope 1/7), where the float edge function is fragile.
    rng = np.random.default_rng(14)
    tris = []
    for _ in range(150):
        a = grid_points(rng, 1, 0, 32)[0]
        b = grid_points(rng, 1, 0, 32)[0]
        t = rng.integers(1, 255) / GRID
        off = rng.integers(-3, 4, size=2) / GRID
        c = a + t * (b - a)
        c = np.round(c * GRID) / GRID + off
        tris.append([a, b, c])
    for k in range(50):
        a = np.array([0.5, 0.5 + k % 8])
        tris.append([a, a + (28.0, 4.0), a + (14.0, 2.0 + (k % 5 - 2) / GRID)])
    assert_same_coverage(np.array(tris), 32, 32)


def test_coverage_degenerate_covers_nothing() -> None:
    tris = [
        [(1, 1), (3, 3), (5, 5)],
        [(2.5, 2.5), (2.5, 2.5), (6, 1)],
        [(0.5, 1.5), (7.5, 1.5), (3, 1.5)],
    ]
    for tri in tris:
        assert not glrender.render_coverage(tri, 8, 8).any()
        assert shading.coverage(tri, 8, 8).count == 0


def fan(centre: tuple[float, float], ring: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Triangles (centre, ring[k], ring[k+1]) around a closed ring."""
    nxt = np.roll(ring, -1, axis=0)
    c = np.broadcast_to(np.asarray(centre, dtype=np.float64), ring.shape)
    return np.stack([c, ring, nxt], axis=1)


def test_shared_edges_fan_each_pixel_once() -> None:
    # A fan of 24 triangles around (16, 16) whose ring vertices lie on the 1/256 grid, some on
    # pixel centres; the union is the star polygon. The driver counts every pixel inside it
    # exactly once, and so does the sum of cgtutor's masks.
    rng = np.random.default_rng(15)
    angles = np.sort(rng.uniform(0, 2 * np.pi, 24))
    radius = rng.uniform(6, 15, 24)
    ring = (
        np.round(np.stack([16 + radius * np.cos(angles), 16 + radius * np.sin(angles)], 1) * GRID)
        / GRID
    )
    ring[::4] = np.floor(ring[::4]) + 0.5  # every fourth ring vertex on a pixel centre
    for centre in [(16.0, 16.0), (16.5, 16.5)]:
        tris = fan(centre, ring)
        counts = glrender.render_count_overlaps(tris, 32, 32)
        ours = sum(
            shading.coverage([tuple(v) for v in t.tolist()], 32, 32).mask.astype(int) for t in tris
        )
        assert counts.max() == 1
        assert np.array_equal(counts, ours)


def test_shared_edges_grid_mesh_covers_every_pixel_once() -> None:
    # A 6x6 grid of quads (corners on pixel centres and on pixel corners, jittered on the 1/256
    # grid), each split along a random diagonal, covering [0, 24]^2 minus nothing: every pixel
    # whose centre is inside the mesh is counted exactly once; mixed windings.
    rng = np.random.default_rng(16)
    n = 6
    xs = np.linspace(0, 24, n + 1)
    pts = np.stack(np.meshgrid(xs, xs, indexing="ij"), -1)
    inner = (slice(1, n), slice(1, n))
    pts[inner] += grid_points(rng, (n - 1) ** 2, -1.5, 1.5).reshape(n - 1, n - 1, 2)
    pts[2, 3] = (8.5, 12.5)  # some inner vertices exactly on pixel centres
    pts[4, 1] = (16.5, 4.5)
    tris = []
    for i in range(n):
        for j in range(n):
            p00, p10, p01, p11 = pts[i, j], pts[i + 1, j], pts[i, j + 1], pts[i + 1, j + 1]
            if rng.integers(2):
                quad = [[p00, p10, p11], [p00, p11, p01]]
            else:
                quad = [[p00, p10, p01], [p10, p11, p01][::-1]]
            tris.extend(quad)
    counts = glrender.render_count_overlaps(np.array(tris), 24, 24)
    assert counts.tolist() == [[1] * 24] * 24
    ours = sum(
        shading.coverage([tuple(v) for v in t], 24, 24).mask.astype(int)
        for t in np.array(tris).tolist()
    )
    assert np.array_equal(counts, ours)


# ----------------------------------------------------------------------------------------------
# Mip-maps: cgtutor.math.mipmap against glGenerateMipmap


def test_mipmaps_float_integer_values_equal_slide_formula_exactly() -> None:
    # Integer texels 0..255: every box average k / 4^d is exact in float32, so the driver's
    # float result must equal the exact Fractions of the slide formula.
    rng = np.random.default_rng(17)
    texels = 0
    for size in [(2, 2), (4, 4), (8, 8), (16, 16), (32, 32), (8, 2), (2, 16)]:
        channel = rng.integers(0, 256, size=size)
        mesa = glrender.generate_mipmaps(channel, "f4")
        exact = mipmap.pyramid(channel.tolist())
        assert len(mesa) == len(exact)
        for got, want in zip(mesa[1:], exact[1:], strict=True):
            assert [[Fraction(float(v)) for v in row] for row in got.tolist()] == [
                list(r) for r in want
            ]
            texels += got.size
    print(f"glGenerateMipmap R32F, integer texels: {texels} texels of levels ≥ 1 equal the "
          "slide formula exactly")  # fmt: skip


def test_mipmaps_float_random_values_within_float32() -> None:
    rng = np.random.default_rng(18)
    texels, worst = 0, 0.0
    for size in [(4, 4), (16, 16), (32, 32)]:
        channel = rng.uniform(-1, 1, size=size).astype(np.float32)
        mesa = glrender.generate_mipmaps(channel, "f4")
        ours = mipmap.pyramid_float(channel.astype(np.float64))
        for got, want in zip(mesa[1:], ours[1:], strict=True):
            np.testing.assert_allclose(got, want, rtol=0, atol=LEVEL_TOLERANCE_ULPS * EPS32)
            texels += got.size
            worst = max(worst, float(np.max(np.abs(got - want))) / EPS32)
    print(f"glGenerateMipmap R32F, values in [−1, 1]: {texels} texels of levels ≥ 1 within "
          f"{worst:.2f} float32 ulps (2^-23) of the box average")  # fmt: skip


def test_mipmaps_u8_equal_mesa_model() -> None:
    # docs/conventions.md §6: Mesa's 8-bit levels are the rounded linear blends of mesa_u8_pyramid.
    rng = np.random.default_rng(19)
    texels = 0
    for size in [2, 4, 8, 16, 32, 64]:
        for _ in range(3):
            channel = rng.integers(0, 256, size=(size, size))
            mesa = glrender.generate_mipmaps(channel, "u1")
            model = mipmap.mesa_u8_pyramid(channel)
            assert len(mesa) == len(model)
            for got, want in zip(mesa[1:], model[1:], strict=True):
                assert np.array_equal(got, want), (channel.tolist(), got.tolist(), want.tolist())
                texels += got.size
    print(f"glGenerateMipmap R8: {texels} texels of levels ≥ 1 equal mesa_u8_pyramid")


def test_mipmaps_u8_non_square_equal_mesa_model() -> None:
    # mesa_u8_pyramid extrapolates to non-square textures (a dimension at 1 skips its blend).
    rng = np.random.default_rng(20)
    for size in [(2, 8), (8, 2), (4, 16), (32, 4), (1, 8), (8, 1)]:
        channel = rng.integers(0, 256, size=size)
        mesa = glrender.generate_mipmaps(channel, "u1")
        model = mipmap.mesa_u8_pyramid(channel)
        assert len(mesa) == len(model)
        for got, want in zip(mesa, model, strict=True):
            assert np.array_equal(got, want), (size, channel.tolist(), got.tolist(), want.tolist())


# ----------------------------------------------------------------------------------------------
# Level of detail: the lod kind's key against the driver's λ and the levels it reads


def test_lod_harness_powers_of_two_are_exact() -> None:
    # ρ a power of two: every log2 is exact, also llvmpipe's approximation.
    # 256/64 = 4 → λ = 2: MIPMAP_NEAREST ⌈2.5⌉ − 1 = 2, MIPMAP_LINEAR levels 2, 3 with w = 0
    assert glrender.render_lod((256, 256), (64, 64)) == glrender.LodImage(2.0, 2.0, 2.0)
    # 64/256 = 1/4 → λ = −2: magnification, the base level
    assert glrender.render_lod((64, 64), (256, 256)) == glrender.LodImage(0.0, 0.0, -2.0)
    # 16·4/1 = 64 → λ = 6 beyond the last level 4: both filters read level 4
    assert glrender.render_lod((16, 16), (1, 1), (4, 4)) == glrender.LodImage(4.0, 4.0, 6.0)


def test_lod_kind_levels_equal_the_drivers_and_lambda_within_its_log2() -> None:
    from cgtutor.kinds.glcheck import MESA_LOD_TOLERANCE
    from cgtutor.kinds.texturing.lod import KIND
    from cgtutor.sheets.sheet import generate

    worst = 0.0
    for seed in range(150):
        p = generate("lod", seed).params
        rho, lam, d, d1, d2, w = KIND.expected(p).values
        rep = tuple(float(Fraction(str(v))) for v in p["repeat"])
        gl = glrender.render_lod(tuple(p["texture"]), tuple(p["quad"]), rep)
        assert gl.nearest_level == float(d), (seed, p, gl)
        worst = max(worst, abs(gl.lod - float(lam)), abs(gl.linear_value - float(d1) - float(w)))
    print(f"lod: 150 generated exercises, levels equal; λ within {worst:.3f} of log2 ρ")
    # llvmpipe's approximate log2 (measured worst 0.043); the level decisions above are exact
    # because generated λ keep 0.1 away from the rounding points.
    assert worst <= MESA_LOD_TOLERANCE


# ----------------------------------------------------------------------------------------------
# Texture coordinates: cgtutor.math.texture.barycentric / interpolate against noperspective varyings


def test_texcoords_interpolated_at_every_covered_centre() -> None:
    # The driver evaluates the plane uv = a0 + gx*x + gy*y in float32, so its error is a few
    # ulps of |a0| + |gx|*W + |gy|*H (the plane's magnitudes over the viewport) -- large for
    # slivers, whose gradients are large.
    rng = np.random.default_rng(21)
    checked = 0
    for size in [8, 8, 32, 32, 200] * 24:
        tri = grid_points(rng, 3, 0, size)
        uvs = rng.uniform(-2, 2, size=(3, 2)).astype(np.float32).astype(np.float64)
        ours = shading.coverage([tuple(v) for v in tri.tolist()], size, size)
        img = glrender.render_texcoords(*tri, *uvs, size, size)
        assert np.array_equal(img.mask, ours.mask)
        if ours.count == 0:
            continue
        jj, ii = np.nonzero(img.mask)
        centres = np.stack([ii + 0.5, jj + 0.5], axis=-1)
        want = texture.interpolate(texture.barycentric(tri[0], tri[1], tri[2], centres), uvs)
        plane = np.linalg.solve(np.column_stack([np.ones(3), tri]), uvs)  # rows a0, gx, gy
        scale = EPS32 * (
            np.abs(plane[0])
            + np.abs(plane[1]) * size
            + np.abs(plane[2]) * size
            + np.abs(uvs).max(0)
        )
        err = np.abs(img.uv[jj, ii] - want) / scale
        assert err.max() <= VARYING_TOLERANCE_ULPS, (tri.tolist(), uvs.tolist(), float(err.max()))
        checked += ours.count
    assert checked > 10_000
    print(f"texcoords: {checked} covered centres within {VARYING_TOLERANCE_ULPS} float32 ulps")


def test_texcoords_exact_at_a_few_centres() -> None:
    # Dyadic corners and uvs: the exact interpolant at these centres is a short binary fraction,
    # which the float32 plane reproduces exactly (texcoord_at with exact=True as the oracle).
    a, b, c = (0.0, 0.0), (16.0, 0.0), (0.0, 16.0)
    uv_a, uv_b, uv_c = (0.0, 0.0), (2.0, 0.0), (0.0, -4.0)
    img = glrender.render_texcoords(a, b, c, uv_a, uv_b, uv_c, 16, 16)
    for i, j in [(0, 0), (3, 5), (7, 7), (14, 0), (0, 14)]:
        want = texture.texcoord_at(a, b, c, uv_a, uv_b, uv_c, (i + 0.5, j + 0.5))
        assert img.mask[j, i] and want.inside
        assert [Fraction(float(v)) for v in img.uv[j, i]] == list(want.uv)


# ----------------------------------------------------------------------------------------------
# Sampling: cgtutor.math.texture against the driver's wrap and filter


def float32_coords(rng: np.random.Generator, w: int, n: int = 500) -> npt.NDArray[np.float32]:
    """Random coordinates in [-3, 3], every texel boundary k/w in [-3, 3], ±1, ±2, ±3, and the
    float32 neighbours of all boundaries -- as float32 (what the driver sees)."""
    boundaries = np.concatenate([np.arange(-3 * w, 3 * w + 1) / w, [-2.0, 2.0, -1.0, 1.0, 0.0]])
    base = np.concatenate([rng.uniform(-3, 3, n), boundaries]).astype(np.float32)
    up = np.nextafter(base[n:], np.float32(np.inf))
    down = np.nextafter(base[n:], np.float32(-np.inf))
    return np.concatenate([base, up, down]).astype(np.float32)


def near_boundary(s32: npt.NDArray[np.float32], w: int, offset: Fraction) -> npt.NDArray[np.bool_]:
    """True where s*w - offset (exact, from the float32 value) is within a few float32 ulps
    of an integer without being one: docs/conventions.md §5 says to leave those out."""
    x = [Fraction(float(v)) * w - offset for v in s32]
    distance = np.array([float(abs(v - round(v))) for v in x])
    tol = NEAR_BOUNDARY_ULPS * EPS32 * np.maximum(1.0, np.abs(s32.astype(np.float64)) * w)
    return (distance > 0) & (distance < tol)


SIZES = [(1, 1), (2, 3), (4, 4), (5, 7), (8, 2), (16, 13)]


@pytest.mark.parametrize(("W", "H"), SIZES)
def test_nearest_texel_choice_every_wrap_mode(W: int, H: int) -> None:
    # An RG texture whose texel (i, j) holds (i, j); the border colour (-1, -1) marks BORDER.
    # texture.nearest_texel per axis (and texture.sample) must pick the driver's texel.
    rng = np.random.default_rng(22 + W * 100 + H)
    tex = np.zeros((H, W, 2))
    tex[..., 0] = np.arange(W)[np.newaxis, :]
    tex[..., 1] = np.arange(H)[:, np.newaxis]
    kept = 0
    for ms in Wrap:
        for mt in Wrap:
            s = float32_coords(rng, W)
            t = np.resize(rng.permutation(float32_coords(rng, H)), s.shape)
            mesa = glrender.sample_texture(tex, s, t, ms, mt, Filter.NEAREST, (-1, -1, 0, 0))
            i = texture.nearest_texel(s.astype(np.float64), W, ms)
            j = texture.nearest_texel(t.astype(np.float64), H, mt)
            want = np.stack([i, j], axis=-1).astype(np.float64)
            want[(i == BORDER) | (j == BORDER)] = -1
            ours = texture.sample(tex, s, t, wrap_s=ms, wrap_t=mt, border=(-1, -1, 0, 0))
            keep = ~(near_boundary(s, W, Fraction(0)) | near_boundary(t, H, Fraction(0)))
            assert keep.sum() > 300  # random ones, exact boundaries and their neighbours kept
            wrong = np.nonzero(np.any(mesa != want, axis=-1) & keep)[0]
            assert wrong.size == 0, [
                (ms.value, mt.value, float(s[k]), float(t[k]), want[k].tolist(), mesa[k].tolist())
                for k in wrong[:5]
            ]
            assert np.array_equal(ours[keep], want[keep])
            kept += int(keep.sum())
    print(f"GL_NEAREST {W}×{H}: {kept} coordinates (every pair of wrap modes) pick the same texel")


@pytest.mark.parametrize("W", [1, 2, 3, 4, 5, 8])
def test_linear_texels_and_weights_every_wrap_mode(W: int) -> None:
    # The weight of texel k is what LINEAR returns from a texture that is 1 at texel k and 0
    # elsewhere (four texels per pass, one per channel); the border's weight comes from a zero
    # texture with border colour 1. One row (H = 1, t = 0.5, CLAMP_TO_EDGE: beta = 0).
    rng = np.random.default_rng(23 + W)
    for ms in Wrap:
        s = float32_coords(rng, W)
        columns = []
        for k0 in range(0, W, 4):
            deltas = np.zeros((1, W, 4))
            for ch in range(min(4, W - k0)):
                deltas[0, k0 + ch, ch] = 1.0
            got = glrender.sample_texture(
                deltas, s, 0.5, ms, Wrap.CLAMP_TO_EDGE, Filter.LINEAR, 0.0
            )
            columns.append(got[:, : min(4, W - k0)])
        border = glrender.sample_texture(
            np.zeros((1, W)), s, 0.5, ms, Wrap.CLAMP_TO_EDGE, Filter.LINEAR, 1.0
        )
        mesa = np.concatenate([*columns, border[:, np.newaxis]], axis=1)  # column W: border
        i0, i1, alpha = texture.linear_texels(s.astype(np.float64), W, ms)
        want = np.zeros_like(mesa, dtype=np.float64)
        rows = np.arange(s.size)
        for index, weight in ((i0, 1 - alpha), (i1, alpha)):
            np.add.at(want, (rows, np.where(index == BORDER, W, index)), weight)
        keep = ~near_boundary(s, W, Fraction(1, 2))
        scale = EPS32 * (1 + np.abs(s.astype(np.float64)) * W)
        err = np.abs(mesa - want).max(axis=1) / scale
        err[~keep] = 0
        worst = int(np.argmax(err))
        assert err[worst] <= WEIGHT_TOLERANCE_ULPS, (
            ms.value,
            float(s[worst]),
            want[worst].tolist(),
            mesa[worst].tolist(),
        )


def test_linear_sample_2d_random_textures() -> None:
    # texture.sample with LINEAR on random RGBA textures, random wrap pairs and border colours,
    # against the driver: values within float32 rounding of the (bounded) texel magnitudes.
    rng = np.random.default_rng(24)
    modes = list(Wrap)
    for W, H in SIZES:
        tex = rng.uniform(-1, 1, size=(H, W, 4)).astype(np.float32).astype(np.float64)
        border = rng.uniform(-1, 1, 4).astype(np.float32).astype(np.float64)
        ms, mt = modes[rng.integers(len(modes))], modes[rng.integers(len(modes))]
        s = rng.uniform(-3, 3, 2000).astype(np.float32)
        t = rng.uniform(-3, 3, 2000).astype(np.float32)
        mesa = glrender.sample_texture(tex, s, t, ms, mt, Filter.LINEAR, border)
        ours = texture.sample(tex, s, t, wrap_s=ms, wrap_t=mt, filter=Filter.LINEAR, border=border)
        keep = ~(near_boundary(s, W, Fraction(1, 2)) | near_boundary(t, H, Fraction(1, 2)))
        tol = 4 * WEIGHT_TOLERANCE_ULPS * EPS32 * (1 + 3 * max(W, H))
        np.testing.assert_allclose(mesa[keep], ours[keep], rtol=0, atol=tol)


def test_mipmaps_non_power_of_two_level_sizes() -> None:
    # OpenGL 4.6 §8.14.3 (docs/conventions.md §6): max(1, floor(n/2)) per level. Only the sizes are
    # compared: for odd sizes Mesa's filter is not the 2x2 box (see gl-report.md).
    for w, h in [(3, 3), (5, 4), (6, 6), (7, 3), (1, 5), (12, 5)]:
        levels = glrender.generate_mipmaps(np.ones((h, w)), "f4")
        sizes = [(lv.shape[1], lv.shape[0]) for lv in levels]
        assert sizes == mipmap.level_sizes(w, h, npot="floor")
        assert all(np.all(lv == 1.0) for lv in levels)  # a constant stays constant
