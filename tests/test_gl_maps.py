"""The ``lightmap`` kind against the driver: its bilinear light-map sample (GL_LINEAR on an
RGB32F texture, GL_CLAMP_TO_EDGE) as Mesa llvmpipe computes it (docs/conventions.md §5, §7).

Marked ``gl``; skipped without an OpenGL context, an error under CI=true (as tests/test_gl.py).
"""

from __future__ import annotations

import os
import random
from fractions import Fraction

import numpy as np
import pytest

from cgtutor.gl import render as glrender
from cgtutor.math import maps
from cgtutor.sheets.sheet import generate

pytestmark = pytest.mark.gl

#: float32 weights and texels in [0, 1]: a few float32 ulps (2⁻²³ ≈ 1.2e-7) of the blend.
BLEND_ABS = 1e-6


@pytest.fixture(scope="module", autouse=True)
def gl_context() -> None:
    ok, why = glrender.gl_available()
    if not ok:
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true but the OpenGL tests cannot run: {why}")
        pytest.skip(why)


def test_hand_worked_sample() -> None:
    from cgtutor.gl.maps import sample_lightmap

    # tests/test_kind_lightmap.py: (s, t) = (0.3, 0.6) on this 2×2 map gives (0.654, 0.62, 0.826)
    grid = [[[1, 0.8, 0.6], [0.2, 0.4, 0.2]], [[0.6, 0.6, 1], [0, 0.2, 0.4]]]
    got = sample_lightmap(grid, 0.3, 0.6)
    assert got.tolist() == pytest.approx([0.654, 0.62, 0.826], abs=BLEND_ABS)


def test_random_light_maps_agree_with_the_exact_sample() -> None:
    from cgtutor.gl.maps import sample_lightmap

    rng = random.Random(11)
    for _ in range(20):
        w, h = rng.randint(1, 6), rng.randint(1, 6)
        grid = [[[Fraction(rng.randint(0, 16), 16) for _ in range(3)] for _ in range(w)]
                for _ in range(h)]  # fmt: skip
        # coordinates on a 1/64 grid: exact in float32, off texel-centre ties by float noise
        st = [(Fraction(rng.randint(-16, 80), 64), Fraction(rng.randint(-16, 80), 64))
              for _ in range(16)]  # fmt: skip
        s = np.array([float(a) for a, _ in st])
        t = np.array([float(b) for _, b in st])
        got = sample_lightmap(grid, s, t)
        for k, (a, b) in enumerate(st):
            want = [float(v) for v in maps.bilinear_exact(grid, a, b).value]
            assert got[k].tolist() == pytest.approx(want, abs=BLEND_ABS), (w, h, a, b)


def test_generated_exercises_agree_on_the_driver() -> None:
    from cgtutor.kinds.glcheck import compare

    shown = 0
    for seed in range(30):
        ex = generate("lightmap", seed)
        out = compare("lightmap", ex.params, "en")
        if ex.params["question"] == "phong":
            assert not out.rows and out.notes
            continue
        shown += 1
        assert len(out.rows) == 3 and out.agree, (seed, out.rows)
    assert shown >= 15
