"""Conformance of the shading kinds with Mesa llvmpipe (docs/conventions.md §7).

Marked ``gl``: without an OpenGL context the module is skipped, except under ``CI=true``,
where that is an error. The Gouraud colour is Mesa's own smooth interpolation of the vertex
colours at the pixel centre; the Phong-shaded value comes from a fragment shader that
normalises the interpolated normal (cgtutor.gl.shading). Both are held against the exact keys
within float32 precision (RGBA32F) and within half an 8-bit step (RGBA8).
"""

from __future__ import annotations

import os
from fractions import Fraction as F  # noqa: N817

import numpy as np
import pytest

from cgtutor.gl import render as glrender
from cgtutor.gl.shading import GL_FLOAT_TOLERANCE, place_triangle, render_gouraud, render_phong
from cgtutor.kinds import get_kind
from cgtutor.kinds.shading.gouraud import solved as gouraud_solved
from cgtutor.kinds.shading.phong_shading import solved as phong_solved
from cgtutor.math import interpolation as ip
from cgtutor.sheets.sheet import generate

pytestmark = pytest.mark.gl

#: float32 rounding of a shader's normalize, dot and pow: relative error of a Phong factor
#: (measured: at most 5e-7 on these 80 seeds; pow multiplies the cosine's error by m ≤ 20).
PHONG_TOLERANCE = 1e-5
#: An 8-bit channel is round(255·v): within half a step of the exact value, plus float32 slack.
U8_TOLERANCE = 0.5 + 1e-3
GOURAUD = get_kind("gouraud")


@pytest.fixture(scope="module", autouse=True)
def gl_context() -> None:
    ok, why = glrender.gl_available()
    if not ok:
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true but the OpenGL conformance tests cannot run: {why}")
        pytest.skip(why)


def test_harness_gouraud_by_hand() -> None:
    # (0,0), (4,0), (0,4), pixel (0,0): centre (0.5, 0.5), λ = (3/4, 1/8, 1/8): red, green and
    # blue corners give (0.75, 0.125, 0.125), exact in float32.
    img = render_gouraud([(0, 0), (4, 0), (0, 4)], [(1, 0, 0), (0, 1, 0), (0, 0, 1)], 4, 4)
    assert img[0, 0, :3].tolist() == [0.75, 0.125, 0.125] and img[0, 0, 3] == 1
    assert img[3, 3, 3] == 0  # centre (3.5, 3.5) lies outside
    img8 = render_gouraud(
        [(0, 0), (4, 0), (0, 4)], [(1, 0, 0), (0, 1, 0), (0, 0, 1)], 4, 4, dtype="f1"
    )
    assert img8[0, 0, :3].tolist() == [191, 32, 32]  # round(255·0.75) = 191, round(31.875) = 32


def test_harness_phong_by_hand() -> None:
    # N = (0,0,1) everywhere, L = (0, 0.6, 0.8): N·L = 0.8; E = (0, −0.6, 0.8) is the mirror
    # direction R = 2·0.8·N − L, so R·E = 1 and the highlight factor is 1 for any m.
    tri = [(0, 0), (4, 0), (0, 4)]
    f = render_phong(tri, [(0, 0, 1)] * 3, 4, 4, light=(0, 3, 4))
    assert float(f[1, 1]) == pytest.approx(0.8, rel=1e-6)
    s = render_phong(
        tri, [(0, 0, 1)] * 3, 4, 4, light=(0, 3, 4), eye=(0, -3, 4), term="specular", shininess=7
    )
    assert float(s[1, 1]) == pytest.approx(1.0, rel=1e-6)
    # halfway normals: n = (0.3, 0, 0.9) at the centre of the edge between (0,0,1) and
    # (0.6, 0, 0.8) is shorter than 1 (|n|² = 0.9); without normalize() N·L = 0.72
    n = [(0, 0, 1), (0.6, 0, 0.8), (0.6, 0, 0.8)]
    big = [(0, 0), (2, 0), (0, 16)]
    raw = render_phong(big, n, 2, 16, light=(0, 0, 1), normalize=False)
    lam = ip.barycentric((F(0), F(0)), (F(2), F(0)), (F(0), F(16)), (F(1, 2), F(1, 2)))
    nn = ip.combine(lam, [tuple(F(str(c)) for c in v) for v in n])
    assert float(raw[0, 0]) == pytest.approx(float(nn[2]), rel=1e-6)


def test_gouraud_keys_equal_mesa_smooth_interpolation() -> None:
    worst = 0.0
    checked = 0
    for seed in range(120):
        ex = generate("gouraud", seed)
        p = ex.params
        s = gouraud_solved(p)
        placed = place_triangle(s.tri, p["pixel"])
        i, j = placed.pixel
        cols = [[float(v) for v in c] for c in s.colors]
        img = render_gouraud(placed.triangle, cols, placed.width, placed.height)
        got = img[j, i, :3].astype(np.float64)
        want = np.array([float(v) for v in s.gouraud])
        if p.get("ask", "color") == "color":
            assert np.allclose([float(v) for v in GOURAUD.expected(p).values], want)
        err = np.abs(got - want) / (1 + np.abs(want))
        worst = max(worst, float(err.max()))
        assert err.max() <= GL_FLOAT_TOLERANCE, (seed, got.tolist(), want.tolist())
        if want.max() <= 1:
            img8 = render_gouraud(placed.triangle, cols, placed.width, placed.height, "f1")
            diff = np.abs(img8[j, i, :3].astype(np.float64) - 255 * want)
            assert diff.max() <= U8_TOLERANCE, (seed, img8[j, i].tolist(), (255 * want).tolist())
        checked += 1
    assert checked == 120 and worst < GL_FLOAT_TOLERANCE
    print(f"gouraud: 120 generated exercises, worst relative {worst:.1e} (RGBA32F)")


def test_scanline_interpolation_equals_mesa_at_every_pixel() -> None:
    # the slides' edge-and-scan-line interpolation (exact) against Mesa at every covered pixel
    rng = np.random.default_rng(5)
    for _ in range(12):
        tri = [(F(int(x), 4), F(int(y), 4)) for x, y in rng.integers(0, 48, size=(3, 2))]
        if ip.edge_function(*tri) == 0:
            continue
        cols = [tuple(F(int(c), 8) for c in rng.integers(0, 9, size=3)) for _ in range(3)]
        img = render_gouraud(
            [(float(x), float(y)) for x, y in tri], [[float(c) for c in v] for v in cols], 12, 12
        )
        for j in range(12):
            for i in range(12):
                x = (F(2 * i + 1, 2), F(2 * j + 1, 2))
                lam = ip.barycentric(*tri, x)
                if any(w <= 0 for w in lam):
                    continue  # ties on an edge: covered or not by the top-left rule
                assert img[j, i, 3] == 1
                want = ip.scanline_interpolate(tri, cols, x).value
                got = img[j, i, :3]
                for g, w in zip(got, want, strict=True):
                    assert abs(float(g) - float(w)) <= GL_FLOAT_TOLERANCE, (tri, i, j)


def test_phong_shading_keys_equal_a_fragment_shader() -> None:
    seen = {"diffuse": 0, "specular": 0}
    worst = 0.0
    for seed in range(80):
        p = generate("phong-shading", seed).params
        s = phong_solved(p)
        h = s.light
        placed = place_triangle(s.tri, p["pixel"])
        i, j = placed.pixel
        normals = [[float(c) for c in n] for n in s.normals]
        eye = [float(c) for c in h.e] if h.e is not None else [0.0, 0.0, 1.0]
        k = h.kd if s.term == "diffuse" else h.ks
        for flag, key in ((True, s.phong), (False, s.lit(s.n, renormalize=False))):
            img = render_phong(
                placed.triangle,
                normals,
                placed.width,
                placed.height,
                light=[float(c) for c in h.l],
                eye=eye,
                term=s.term,
                shininess=h.m,
                normalize=flag,
            )
            f = float(img[j, i])
            for c in range(3):
                want = float(key[c])
                got = float(k[c]) * f
                assert abs(got - want) <= PHONG_TOLERANCE * (1 + abs(want)), (seed, flag, c)
                if flag:
                    worst = max(worst, abs(got - want) / (1 + abs(want)))
            if flag:
                img8 = render_phong(
                    placed.triangle,
                    normals,
                    placed.width,
                    placed.height,
                    light=[float(c) for c in h.l],
                    eye=eye,
                    term=s.term,
                    shininess=h.m,
                    dtype="f1",
                )
                factor = float(key[0]) / float(k[0]) if k[0] else None
                if factor is not None and factor <= 1:
                    assert abs(int(img8[j, i]) - 255 * factor) <= U8_TOLERANCE, seed
        # the Gouraud value of the same pixel from the driver's smooth colours
        img = render_gouraud(
            placed.triangle, [[float(v) for v in c] for c in s.vertex], placed.width, placed.height
        )
        for c in range(3):
            want = float(s.gouraud[c])
            assert abs(float(img[j, i, c]) - want) <= GL_FLOAT_TOLERANCE * (1 + abs(want))
        seen[s.term] += 1
    assert seen["diffuse"] > 10 and seen["specular"] > 10
    print(f"phong-shading: 80 generated exercises, worst relative {worst:.1e} (with normalize())")


def test_normalisation_matters_on_mesa() -> None:
    # docs/conventions.md §7: leaving out the normalisation changes the lit value visibly
    # in generated exercises (the key's tolerance is 0.0005).
    big = 0.0
    for seed in range(40):
        p = generate("phong-shading", seed).params
        s = phong_solved(p)
        big = max(
            big,
            max(abs(float(a) - float(b)) for a, b in zip(s.phong, s.lit(s.n, renormalize=False))),
        )
    assert big > 0.01
    print(f"phong-shading: leaving out normalize() changes a term by up to {big:.2f} on 40 "
          "generated exercises")  # fmt: skip


def test_phong_shading_normals_of_any_length_equal_a_fragment_shader() -> None:
    """Issue 25: generated phong-shading exercises with each vertex normal scaled by a seeded
    factor 1/2 … 3 (normals of length 2 among them), interpolated as given or normalised
    first, against the fragment shader (which interpolates what the vertex stage passes)."""
    import random

    rng = random.Random(25)
    worst, checked = 0.0, 0
    for seed in range(60):
        p = dict(generate("phong-shading", seed).params)
        factors = [rng.choice(("1/2", 2, 3, "3/2")) for _ in range(3)]
        p["normals"] = [
            [ip.dot([F(c)], [F(f)]) for c in nk]
            for nk, f in zip(p["normals"], factors, strict=True)
        ]
        p["normals"] = [[str(c) for c in nk] for nk in p["normals"]]
        p["vertex_normals"] = "normalised" if seed % 2 else "as-given"
        p = get_kind("phong-shading").validate(p)
        s = phong_solved(p)
        h = s.light
        placed = place_triangle(s.tri, p["pixel"])
        i, j = placed.pixel
        img = render_phong(
            placed.triangle, [[float(c) for c in n] for n in s.normals], placed.width,
            placed.height, light=[float(c) for c in h.l],
            eye=[float(c) for c in h.e] if h.e is not None else [0.0, 0.0, 1.0], term=s.term,
            shininess=h.m,
        )  # fmt: skip
        k = h.kd if s.term == "diffuse" else h.ks
        for c in range(3):
            want = float(s.phong[c])
            err = abs(float(k[c]) * float(img[j, i]) - want) / (1 + abs(want))
            worst = max(worst, err)
            assert err <= PHONG_TOLERANCE, (seed, p["normals"], c)
        checked += 1
    print(f"phong-shading, normals of any length: {checked} exercises, worst relative {worst:.1e}")
    assert checked == 60


def test_gouraud_edge_pixels_and_negative_colours_against_mesa() -> None:
    """Issue 25: seeded triangles with corners on the half-pixel grid (so many centres lie on
    edges) and vertex colours k/8 in −2 … 2: every pixel the kind accepts is one the driver
    covers, every centre on an edge the kind refuses is one it does not cover, and the key
    equals the float (RGBA32F) colour, negative values kept."""
    import random

    from cgtutor.errors import SheetError

    rng = random.Random(2025)
    accepted = refused = on_edge = 0
    worst = 0.0
    for _ in range(40):
        tri = [[F(rng.randint(0, 24), 2), F(rng.randint(0, 24), 2)] for _ in range(3)]
        if ip.edge_function(*tri) == 0:
            continue
        cols = [[F(rng.randint(-16, 16), 8) for _ in range(3)] for _ in range(3)]
        img = render_gouraud([(float(x), float(y)) for x, y in tri],
                             [[float(c) for c in v] for v in cols], 12, 12)  # fmt: skip
        for j in range(12):
            for i in range(12):
                params = {"triangle": [[str(c) for c in p] for p in tri], "pixel": [i, j],
                          "colors": [[str(c) for c in v] for v in cols]}  # fmt: skip
                lam = ip.barycentric(*tri, (F(2 * i + 1, 2), F(2 * j + 1, 2)))
                edge = any(w == 0 for w in lam) and all(w >= 0 for w in lam)
                on_edge += edge
                try:
                    p = GOURAUD.validate(params)
                except SheetError:
                    assert img[j, i, 3] == 0, (tri, i, j)  # refused: no fragment there
                    refused += edge
                    continue
                assert img[j, i, 3] == 1, (tri, i, j)
                accepted += 1
                want = [float(v) for v in GOURAUD.expected(p).values]
                err = max(abs(float(g) - w) / (1 + abs(w)) for g, w in zip(img[j, i, :3], want))
                worst = max(worst, err)
                assert err <= GL_FLOAT_TOLERANCE, (tri, i, j, want, img[j, i].tolist())
    print(
        f"gouraud: {accepted} pixels accepted, {on_edge} centres on edges ({refused} refused "
        f"by the top-left rule), worst relative {worst:.1e}"
    )
    assert on_edge > 50 and refused > 10


def test_done_when_phong_shading_normals_of_length_2() -> None:
    """Issue 25: a phong-shading triangle whose vertex normals have length 2, through
    ``cgtutor gl`` (key, driver with and without normalize(), Gouraud)."""
    from cgtutor.kinds.glcheck import compare

    p = get_kind("phong-shading").validate({
        "triangle": [[1, 1], [8, 2], [3, 7]], "pixel": [4, 3],
        "normals": [["1.2", 0, "1.6"], [0, 0, 2], ["-4/3", "2/3", "4/3"]],
        "light": [1, 2, 2], "term": "diffuse", "reflectance": {"diffuse": [0.8, 0.6, 0.2]},
    })  # fmt: skip
    out = compare("phong-shading", p, "en")
    assert out.rows and out.agree, out.rows
