"""Conformance: GL_LINEAR and GL_LINEAR_MIPMAP_LINEAR from Mesa llvmpipe against the exact keys of
:mod:`cgtutor.math.filtering` and the kinds ``bilinear`` and ``trilinear`` (docs/conventions.md §7).

Marked ``gl``; without an OpenGL context the module is skipped, under ``CI=true`` it fails.

Precision, stated:

* float textures (R32F): the driver rounds s, t to float32 (|s| ≤ 2.5: half an ulp is
  2⁻²³ ≈ 1.2e-7), so u = s·w moves by at most 8 · 1.2e-7 ≈ 1e-6 texels, which changes a
  blend of values 0…255 by at most 255 · 1e-6 ≈ 2.5e-4; the float32 blend itself adds a few
  float32 roundings of 255 (≈ 1.5e-5 each). FLOAT_ABS = 5e-4 for sides up to 8 and values
  spread over 255, scaled up in proportion for sides up to 16 and wider spreads (each test
  prints its measured worst). The ``gpu_model`` tests need no tolerance: the model of
  cgtutor.math.gpu equals the driver bit for bit.
* 8-bit textures (R8 unorm, values k/255, compared in units of 1/255): llvmpipe's 8-bit path
  blends with 8-bit fixed-point weights (steps of 1/256 on each axis, up to 255 · 2/256 ≈ 2
  units) and rounds the result to 8 bits (½ unit). U8_ABS = 2.5 units (measured worst: 1.5).
"""

from __future__ import annotations

import os
import random
from fractions import Fraction

import pytest

from cgtutor.gl import render as glrender
from cgtutor.math import filtering as flt

pytestmark = pytest.mark.gl

CI_FLAG = "CI"
FLOAT_ABS = 5e-4
U8_ABS = 2.5
MODES = ("GL_REPEAT", "GL_MIRRORED_REPEAT", "GL_CLAMP_TO_EDGE", "GL_CLAMP_TO_BORDER")
#: Coordinates in fortieths in [−1.5, 2.5]: every float32 rounding is far from a texel boundary
#: (a boundary of a w ≤ 8 texture is a multiple of 1/16 away from s·w − ½, in sixteenths).
COORD_RANGE = (-60, 100)
GL_SEEDS = range(0, 400, 20)


@pytest.fixture(scope="module", autouse=True)
def gl_context() -> None:
    ok, why = glrender.gl_available()
    if not ok:
        if os.environ.get(CI_FLAG) == "true":
            pytest.fail(f"CI=true but the OpenGL conformance tests cannot run: {why}")
        pytest.skip(why)


def _sample(*args, **kwargs):
    from cgtutor.gl.filtering import sample_mipmapped

    return sample_mipmapped(*args, **kwargs)


def _coords(rng: random.Random, n: int) -> list[Fraction]:
    return [Fraction(rng.randint(*COORD_RANGE), 40) for _ in range(n)]


# ----------------------------------------------------------------------------------------------
# hand-worked values


def test_bilinear_by_hand_on_the_driver():
    tex = [[0, 10], [20, 30]]  # row j = 0 at t = 0
    # (0.5, 0.5): u = v = 0.5: the four texels with weight ¼ each: (0 + 10 + 20 + 30)/4 = 15.
    # (0.1, 0.5) under CLAMP_TO_BORDER (border 100): u = −0.3, i0 = border, α = 0.7; v = 0.5:
    #   0.3·0.5·100 + 0.7·0.5·0 + 0.3·0.5·100 + 0.7·0.5·20 = 15 + 0 + 15 + 7 = 37.
    # (1.05, 0.25) under REPEAT: u = 1.6, i0 = 1, i1 = 2 mod 2 = 0, α = 0.6; v = 0 → j0 = 0, j1 = 1,
    #   β = 0: 0.4·10 + 0.6·0 = 4.
    cases = [(0.5, 0.5, "GL_REPEAT", 15.0), (0.1, 0.5, "GL_CLAMP_TO_BORDER", 37.0),
             (1.05, 0.25, "GL_REPEAT", 4.0)]  # fmt: skip
    for s, t, mode, want in cases:
        got = _sample([tex], [s], [t], 0.0, mode, "GL_LINEAR", border=100.0)
        assert abs(float(got[0]) - want) <= FLOAT_ABS, (s, t, mode, got)


def test_trilinear_by_hand_on_the_driver():
    tex = [[0, 4, 8, 12], [16, 20, 24, 28], [32, 36, 40, 44], [48, 52, 56, 60]]
    # level 1 (box): [[10, 18], [42, 50]], level 2: 30.
    levels = [[[float(v) for v in row] for row in lv] for lv in flt.box_levels_exact(tex)]
    assert levels[1] == [[10.0, 18.0], [42.0, 50.0]] and levels[2] == [[30.0]]
    # (s, t) = (0.25, 0.25): level 0: u = v = 0.5, between texels 0, 1 and rows 0, 1:
    #   (0 + 4 + 16 + 20)/4 = 10; level 1: u = v = 0: texel [0][0] = 10. λ = 0.25: 10.
    # λ = 1.75: levels 1 and 2, f = 0.75: 10 + 0.75·(30 − 10) = 25.
    # λ = 3 (beyond the last level 2): only level 2: 30.
    for lam, want in ((0.25, 10.0), (1.75, 25.0), (3.0, 30.0), (2.0, 30.0)):
        got = _sample(levels, [0.25], [0.25], [lam], "GL_REPEAT")
        assert abs(float(got[0]) - want) <= FLOAT_ABS, (lam, got)


# ----------------------------------------------------------------------------------------------
# random cases against the exact keys


@pytest.mark.parametrize("mode", MODES)
def test_bilinear_float_texture_matches_exact_key(mode):
    """Sides 1 … 16 (the bilinear kind's range), values 0…255 and, in every other texture,
    float values k/8 from −8 to 320 and a border k/8 (issue 25). Prints the worst gap."""
    rng = random.Random(f"bilinear-{mode}")
    worst, count = 0.0, 0
    for k in range(12):
        w, h = rng.choice((1, 2, 3, 4, 8, 11, 16)), rng.choice((1, 2, 4, 5, 8, 16))
        if k % 2:
            tex = [[Fraction(rng.randint(-64, 2560), 8) for _ in range(w)] for _ in range(h)]
            border = Fraction(rng.randint(-80, 2560), 8)
        else:
            tex = [[Fraction(rng.randint(0, 255)) for _ in range(w)] for _ in range(h)]
            border = Fraction(rng.choice((0, 77, 255)))
        ss, ts = _coords(rng, 100), _coords(rng, 100)
        got = _sample([[[float(v) for v in row] for row in tex]], [float(x) for x in ss],
                      [float(x) for x in ts], 0.0, mode, "GL_LINEAR",
                      border=float(border))  # fmt: skip
        bad = []
        spread = float(max(*(v for r in tex for v in r), border)
                       - min(*(v for r in tex for v in r), border))  # fmt: skip
        tol = FLOAT_ABS * max(1, max(w, h) / 8) * max(1, spread / 255)  # the bound scales
        for s, t, g in zip(ss, ts, got, strict=True):
            key = flt.bilinear_exact(tex, s, t, mode, border=border).value
            worst = max(worst, abs(float(g) - float(key)))
            count += 1
            if abs(float(g) - float(key)) > tol:
                bad.append((str(s), str(t), float(key), float(g)))
        assert not bad, (tex, bad[:5])
    print(f"GL_LINEAR R32F, {mode}: {count} samples, worst |key − Mesa| {worst:.1e}")


@pytest.mark.parametrize("mode", MODES)
def test_bilinear_8bit_texture_within_8bit_precision(mode):
    rng = random.Random(f"bilinear-u8-{mode}")
    worst = 0.0
    for _ in range(12):
        w, h = rng.choice((2, 4, 8)), rng.choice((2, 4, 8))
        tex = [[rng.randint(0, 255) for _ in range(w)] for _ in range(h)]
        border = rng.choice((0, 77, 255))
        ss, ts = _coords(rng, 100), _coords(rng, 100)
        got = _sample([tex], [float(x) for x in ss], [float(x) for x in ts], 0.0, mode,
                      "GL_LINEAR", border=float(border), dtype="u1")  # fmt: skip
        for s, t, g in zip(ss, ts, got, strict=True):
            key = flt.bilinear_exact(tex, s, t, mode, border=border).value
            assert abs(float(g) - float(key)) <= U8_ABS, (tex, str(s), str(t), float(key), g)
            worst = max(worst, abs(float(g) - float(key)))
    print(f"GL_LINEAR R8, {mode}: 1200 samples, worst |key − Mesa| {worst:.2f} units of 1/255")


@pytest.mark.parametrize("mode", MODES)
def test_trilinear_float_texture_matches_exact_key(mode):
    """λ in tenths from −1 (magnification: level 0, GL_LINEAR) to 4 (beyond the last level)."""
    rng = random.Random(f"trilinear-{mode}")
    worst = 0.0
    for _ in range(10):
        n = rng.choice((2, 4, 8))
        tex = [[rng.randint(0, 255) for _ in range(n)] for _ in range(n)]
        levels = flt.box_levels_exact(tex)
        border = rng.choice((0, 200))
        ss, ts = _coords(rng, 100), _coords(rng, 100)
        lams = [Fraction(rng.randint(-10, 40), 10) for _ in range(100)]
        got = _sample([[[float(v) for v in row] for row in lv] for lv in levels],
                      [float(x) for x in ss], [float(x) for x in ts], [float(x) for x in lams],
                      mode, border=float(border))  # fmt: skip
        bad = []
        for s, t, lam, g in zip(ss, ts, lams, got, strict=True):
            key = flt.trilinear_exact(tex, s, t, lam, mode, border=border, levels=levels).value
            worst = max(worst, abs(float(g) - float(key)))
            if abs(float(g) - float(key)) > FLOAT_ABS:
                bad.append((str(s), str(t), str(lam), float(key), float(g)))
        assert not bad, (tex, bad[:5])
    print(f"GL_LINEAR_MIPMAP_LINEAR R32F, {mode}: 1000 samples, worst |key − Mesa| {worst:.1e}")


def test_trilinear_float_helper_agrees_with_exact():
    # the float64 twin in cgtutor.math.filtering against the exact one (no driver needed,
    # but kept beside the driver comparison it explains): a few ulps of 255.
    rng = random.Random(3)
    tex = [[rng.randint(0, 255) for _ in range(4)] for _ in range(4)]
    levels = flt.box_levels_exact(tex)
    flevels = [[[float(v) for v in row] for row in lv] for lv in levels]
    for lam in (Fraction(-1, 2), Fraction(3, 10), Fraction(17, 10), Fraction(5, 2)):
        s, t = Fraction(-13, 40), Fraction(57, 40)
        want = flt.trilinear_exact(tex, s, t, lam, "GL_REPEAT", levels=levels).value
        got = float(flt.trilinear(flevels, float(s), float(t), float(lam), "GL_REPEAT"))
        assert abs(got - float(want)) <= 1e-9


# ----------------------------------------------------------------------------------------------
# the kinds' `cgtutor gl` pictures


@pytest.mark.parametrize("name", ["bilinear", "trilinear"])
def test_kind_gl_compare_agrees_on_generated_exercises(name):
    from cgtutor.kinds.glcheck import compare
    from cgtutor.sheets.sheet import generate

    for seed in GL_SEEDS:
        ex = generate(name, seed)
        out = compare(name, ex.params, "en")
        assert out.rows and out.agree, (seed, out.rows)


#: Issue 25's general trilinear inputs: every mip filter, wrap_s ≠ wrap_t, float textures (values
#: k/8 from −8 to 320, exact in float32, as are their box levels) and any border colour.
GENERAL_FILTERS = ("GL_LINEAR_MIPMAP_LINEAR", "GL_NEAREST_MIPMAP_LINEAR",
                   "GL_LINEAR_MIPMAP_NEAREST", "GL_NEAREST_MIPMAP_NEAREST")  # fmt: skip


def _near_boundary(p, lam: Fraction) -> bool:
    """A GL_NEAREST coordinate on a texel boundary of a level read (float32 decides there)."""
    from cgtutor.kinds.texturing import trilinear as tri

    if not p.nearest_texels or lam <= 0:
        return False
    d0, d1, _ = tri._levels_read(p, lam)
    return any((x * (p.n >> d)).denominator == 1 for x in (p.s, p.t) for d in {d0, d1})


@pytest.mark.parametrize("fil", GENERAL_FILTERS)
def test_trilinear_general_inputs_match_exact_key(fil):
    """Seeded draws: n = 2, 4, 8, wrap_s and wrap_t drawn apart, border any k/8, λ in tenths
    from −1 to 4 (off k + ½ under GL_*_MIPMAP_NEAREST); the kind's key (``_answer``) against
    ``textureLod`` with the same min filter. Prints the worst difference."""
    from cgtutor.kinds.texturing import trilinear as tri

    rng = random.Random(f"trilinear-general-{fil}")
    worst, count = 0.0, 0
    for _ in range(10):
        n = rng.choice((2, 4, 8))
        tex = [[Fraction(rng.randint(-64, 2560), 8) for _ in range(n)] for _ in range(n)]
        ms, mt = rng.sample(MODES, 2)
        border = Fraction(rng.randint(-80, 2560), 8)
        cases = []
        while len(cases) < 100:
            s, t = _coords(rng, 2)
            lam = Fraction(rng.randint(-10, 40), 10)
            if fil.endswith("_MIPMAP_NEAREST") and (lam * 2).denominator == 1 and lam > 0 \
                    and (lam * 2).numerator % 2:  # fmt: skip
                continue
            params = {"texture": [[str(v) for v in row] for row in tex], "s": str(s),
                      "t": str(t), "lod": str(lam), "wrap_s": ms, "wrap_t": mt,
                      "border": str(border), "filter": fil}  # fmt: skip
            p = tri._P(params)
            if _near_boundary(p, lam):
                continue
            cases.append((s, t, lam, tri._answer(p, lam)[5]))
        levels = [[[float(v) for v in row] for row in lv] for lv in flt.box_levels_exact(tex)]
        got = _sample(levels, [float(c[0]) for c in cases], [float(c[1]) for c in cases],
                      [float(c[2]) for c in cases], ms, fil, border=float(border),
                      wrap_t=mt)  # fmt: skip
        for (s, t, lam, key), g in zip(cases, got, strict=True):
            err = abs(float(g) - float(key))
            worst = max(worst, err)
            assert err <= FLOAT_ABS, (fil, ms, mt, str(s), str(t), str(lam), float(key), float(g))
            count += 1
    print(f"trilinear general inputs, {fil}: {count} samples, worst |key − Mesa| {worst:.1e}")


def test_done_when_trilinear_nearest_mipmap_linear_float_texture():
    """Issue 25: GL_NEAREST_MIPMAP_LINEAR, wrap_s ≠ wrap_t, a float texture, through
    ``cgtutor gl``."""
    from cgtutor.kinds.glcheck import compare
    from cgtutor.kinds.texturing.trilinear import KIND

    p = KIND.validate({"texture": [[0, "4.5", 8, 12], [16, 20, 24, "28/3"], [32, 36, 40, 44],
                                   [48, 52, 56, 60]], "s": "0.35", "t": "0.6", "lod": "1.3",
                       "wrap_s": "GL_REPEAT", "wrap_t": "GL_CLAMP_TO_BORDER",
                       "border": "-2.5", "filter": "GL_NEAREST_MIPMAP_LINEAR"})  # fmt: skip
    out = compare("trilinear", p, "en")
    assert out.rows and out.agree, out.rows


# ----------------------------------------------------------------------------------------------
# what a GPU shows: the model of cgtutor.math.gpu against Mesa, bit for bit (issue 25)

ALL_PAIRS = [(a, b) for a in MODES for b in MODES]
#: Sides of the model's draws: powers of two and not (GL_REPEAT differs between them).
MODEL_SIDES = (1, 2, 3, 4, 5, 7, 8, 11, 16)


def _model_coords(rng: random.Random, k: int) -> list[float]:
    """Coordinates of any float64 value in [−1.5, 2.5] (boundaries included by chance, and a
    few exactly on texel boundaries of small sides)."""
    out = [rng.uniform(-1.5, 2.5) for _ in range(k - 8)]
    return out + [rng.choice((-1, 0, 1, 2)) + rng.randint(0, 16) / 16 for _ in range(8)]


def test_gpu_model_linear_r32f_bit_for_bit():
    """cgtutor.math.gpu.linear_float32 equals Mesa's R32F GL_LINEAR in every bit: every pair of
    wrap modes (wrap_s, wrap_t), sides 1 … 16, float values k/8 and decimals."""
    from cgtutor.math import gpu

    rng = random.Random("gpu-model-r32f")
    total = same = 0
    for ms, mt in ALL_PAIRS:
        for k in range(3):
            w, h = rng.choice(MODEL_SIDES), rng.choice(MODEL_SIDES)
            if k % 2:
                tex = [[rng.randint(-64, 2560) / 8 for _ in range(w)] for _ in range(h)]
            else:
                tex = [[round(rng.uniform(-1, 300), 3) for _ in range(w)] for _ in range(h)]
            border = rng.choice((0.0, 77.5, -2.25))
            ss, ts = _model_coords(rng, 100), _model_coords(rng, 100)
            got = _sample([tex], ss, ts, 0.0, ms, "GL_LINEAR", border=border, wrap_t=mt)
            for s, t, g in zip(ss, ts, got, strict=True):
                m = gpu.linear_float32(tex, s, t, ms, mt, border)
                total += 1
                same += bool(m == g)
                assert m == g, (ms, mt, w, h, tex, s, t, float(m), float(g))
    print(f"gpu model, GL_LINEAR R32F: {same} of {total} samples bit for bit")


def test_gpu_model_linear_r8_bit_for_bit():
    """cgtutor.math.gpu.linear_unorm8 equals Mesa's R8 GL_LINEAR in every bit: the fixed-point
    path (GL_REPEAT, GL_CLAMP_TO_EDGE; an integer 0 … 255) and the float path (any other
    mode; the driver's float32 value in 0 … 1), every pair of wrap modes, sides 1 … 16."""
    import numpy as np

    from cgtutor.math import gpu

    rng = random.Random("gpu-model-r8")
    total = same = fixed = 0
    for ms, mt in ALL_PAIRS:
        for _ in range(3):
            w, h = rng.choice(MODEL_SIDES), rng.choice(MODEL_SIDES)
            tex = [[rng.randint(0, 255) for _ in range(w)] for _ in range(h)]
            border = rng.randint(0, 255)
            ss, ts = _model_coords(rng, 100), _model_coords(rng, 100)
            got = _sample([tex], ss, ts, 0.0, ms, "GL_LINEAR", border=float(border),
                          dtype="u1", wrap_t=mt)  # fmt: skip
            for s, t, g in zip(ss, ts, got, strict=True):
                v = gpu.linear_unorm8(tex, s, t, ms, mt, border, normalized=True)
                want = np.float32(v) * np.float32(255)  # the harness reads back ×255
                if gpu.fixed_point_path(ms, mt):
                    fixed += 1
                    ok = float(np.rint(g)) == round(v * 255) and abs(float(g) - v * 255) < 1e-3
                else:
                    ok = bool(want == g)
                total += 1
                same += ok
                assert ok, (ms, mt, w, h, tex, s, t, v * 255, float(g))
    print(f"gpu model, GL_LINEAR R8: {same} of {total} samples bit for bit ({fixed} on the "
          "fixed-point path)")  # fmt: skip


def test_gpu_model_trilinear_r32f_bit_for_bit():
    """cgtutor.math.gpu.trilinear_float32 equals Mesa's GL_LINEAR_MIPMAP_LINEAR (textureLod,
    R32F levels: the exact box levels in float32) in every bit, λ any float in [−1, 5]."""
    from cgtutor.math import gpu

    rng = random.Random("gpu-model-trilinear")
    total = 0
    for ms, mt in ALL_PAIRS:
        for _ in range(2):
            n = rng.choice((2, 4, 8, 16))
            tex = [[Fraction(rng.randint(-64, 2560), 8) for _ in range(n)] for _ in range(n)]
            levels = [[[float(v) for v in row] for row in lv] for lv in flt.box_levels_exact(tex)]
            border = rng.choice((0.0, 200.0, -1.5))
            ss, ts = _model_coords(rng, 100), _model_coords(rng, 100)
            lams = [rng.uniform(-1, 5) for _ in range(100)]
            got = _sample(levels, ss, ts, lams, ms, border=border, wrap_t=mt)
            for s, t, lam, g in zip(ss, ts, lams, got, strict=True):
                m = gpu.trilinear_float32(levels, s, t, lam, ms, mt, border)
                total += 1
                assert m == g, (ms, mt, n, s, t, lam, float(m), float(g))
    print(f"gpu model, GL_LINEAR_MIPMAP_LINEAR R32F: {total} of {total} samples bit for bit")


def test_gpu_model_nearest_texel_bit_for_bit():
    """cgtutor.math.gpu.nearest_texel_float32 picks Mesa's GL_NEAREST texel on every coordinate:
    random ones, every texel boundary k/w in [−3, 3], their float32 neighbours and denormals,
    four wrap modes, sides 1 … 16 (powers of two and not)."""
    import numpy as np

    from cgtutor.math import gpu

    rng = random.Random("gpu-model-nearest")
    total = 0
    for mode in MODES:
        for n in MODEL_SIDES:
            base = [rng.uniform(-3, 3) for _ in range(200)] + [
                k / n for k in range(-3 * n, 3 * n + 1)
            ]
            s32 = np.array(base + [1e-45, -1e-45], dtype=np.float32)
            s32 = np.concatenate([s32, np.nextafter(s32, np.float32(9)),
                                  np.nextafter(s32, np.float32(-9))])  # fmt: skip
            tex = np.arange(n, dtype=np.float64).reshape(1, n)
            got = np.ravel(glrender.sample_texture(tex, s32, 0.5, mode, "GL_CLAMP_TO_EDGE",
                                                   "GL_NEAREST", -1.0))  # fmt: skip
            for s, g in zip(s32.tolist(), got.tolist(), strict=True):
                assert gpu.nearest_texel_float32(s, n, mode) == int(g), (mode, n, s, g)
                total += 1
    print(f"gpu model, GL_NEAREST: {total} of {total} coordinates pick Mesa's texel")
