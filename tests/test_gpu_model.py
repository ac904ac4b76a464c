"""cgtutor.math.gpu, the model of what Mesa llvmpipe shows, on hand-worked values (no driver;
tests/test_gl_filtering.py holds the model against the driver bit for bit)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from cgtutor.errors import DomainError
from cgtutor.kinds.texturing.bilinear import KIND as BILINEAR
from cgtutor.math import gpu


def test_fixed_point_path_rounds_to_8_bits():
    """R8, GL_REPEAT, texels 0 and 255, s = 0.5 on w = 2: v = rne(0.5·2·256) − 128 = 128, so
    i0 = 0, α = 128/256; the blend 0 + ((128·255 + 128) >> 8) = 32768 >> 8 = 128. t = 0.5 on
    h = 1: v = 0, β = 0. The exact key is 127.5."""
    assert gpu.fixed_point_path("GL_REPEAT") and gpu.fixed_point_path("repeat", "clamp_to_edge")
    assert gpu.linear_unorm8([[0, 255]], 0.5, 0.5, "GL_REPEAT") == 128.0
    assert gpu.linear_unorm8([[0, 255]], 0.5, 0.5, "GL_REPEAT", normalized=True) == 128 / 255


def test_float_path_of_8_bit_textures():
    """R8 under GL_CLAMP_TO_BORDER takes the float path: texel 255 is float32(255)·float32(1/255)
    = 1.0000000591… → 1.0 in float32; u = 0.5: fma(0.5, 1 − 0, 0) = 0.5; β = 0 (v = 0), so the
    border row does not count: 0.5·255 = 127.5, not rounded to 8 bits."""
    assert not gpu.fixed_point_path("GL_CLAMP_TO_BORDER", "GL_REPEAT")
    assert gpu.linear_unorm8([[0, 255]], 0.5, 0.5, "GL_CLAMP_TO_BORDER", border=9) == 127.5


def test_float32_repeat_on_a_side_that_is_not_a_power_of_two():
    """R32F [0, 1, 2], s = 0.9, GL_REPEAT, w = 3: float32(0.9) = 15099494·2⁻²⁴; ·3 =
    11324620.5·2⁻²² is a tie, rounded to even: 2.69999980926513671875; − ½ = 2.1999998…:
    i0 = 2, i1 = 0, α = 0.19999980926513671875; fma(α, 0 − 2, 2) = 1.6000003814697265625
    (the exact key: 2 − 2·0.2 = 1.6)."""
    got = gpu.linear_float32([[0, 1, 2]], 0.9, 0.5, "GL_REPEAT")
    assert Fraction(float(got)) == Fraction("1.6000003814697265625")
    assert got != gpu.round_float32(Fraction(8, 5))


def test_mirrored_repeat_coordinate():
    """GL_MIRRORED_REPEAT, s = 1.25 on w = 4: x/2 = 0.625, rne = 1, m = |2·(0.625 − 1)| = 0.75,
    u = 3 − ½ = 2.5: texels 2 and 3, α = ½ → (20 + 30)/2 = 25 (the exact key too)."""
    assert float(gpu.linear_float32([[0, 10, 20, 30]], 1.25, 0.5, "GL_MIRRORED_REPEAT")) == 25.0


def test_trilinear_blends_with_one_fma():
    """Levels [[0, 4], [8, 12]] and [[6]], s = t = 0.25, λ = 0.5: level 0 at u = v = 0 gives 0,
    level 1 gives 6; fma(0.5, 6 − 0, 0) = 3."""
    assert float(gpu.trilinear_float32([[[0, 4], [8, 12]], [[6]]], 0.25, 0.25, 0.5, "repeat")) == 3


def test_round_float32_is_correctly_rounded():
    # 1 + 2⁻²⁴ is halfway between 1 and 1 + 2⁻²³: ties to even gives 1
    assert gpu.round_float32(1 + Fraction(1, 2**24)) == np.float32(1)
    assert gpu.round_float32(1 + Fraction(3, 2**25)) == np.nextafter(np.float32(1), np.float32(2))


def test_refusals():
    with pytest.raises(DomainError):
        gpu.linear_unorm8([[0, 256]], 0.5, 0.5, "GL_REPEAT")
    with pytest.raises(DomainError):
        gpu.linear_float32([[0, 1]], 0.5, 0.5, "GL_MIRROR_CLAMP_TO_EDGE")


def test_bilinear_solution_states_what_a_gpu_shows():
    """An 8-bit texture whose key is not a whole number: the R8 fixed-point value differs, so
    the worked solution states it (s = 0.5 on [[0, 255]] under GL_REPEAT: 128, key 127.5)."""
    p = BILINEAR.validate({"texture": [[0, 255]], "s": "0.5", "t": "0.5", "wrap": "GL_REPEAT"})
    assert BILINEAR.expected(p).values[-1] == Fraction(255, 2)
    step = BILINEAR.explain(p, "en").steps[-1]
    assert step.title == "What a GPU shows (model)" and "R8: 128" in step.substitution


def test_wrap_solution_states_the_float32_texel_next_to_a_boundary():
    """s = 0.79999999 on 5 texels, GL_REPEAT: exactly ⌊3.99999995⌋ = 3; float32(s) =
    0.800000011920929 (the float32 nearest, 2.2e-8 away), ·5 = 4.0000000596 → 4.0 in float32,
    texel 4: the solution says what a GPU shows."""
    from cgtutor.kinds.texturing.wrap import KIND as WRAP

    assert gpu.nearest_texel_float32(0.79999999, 5, "GL_REPEAT") == 4
    p = WRAP.validate({"width": 5, "coords": ["0.79999999"], "modes": ["GL_REPEAT"]})
    assert WRAP.expected(p).values == (3,)
    step = WRAP.explain(p, "en").steps[-1]
    assert step.title == "What a GPU shows (model)" and "4 (key 3)" in step.substitution
    # the slides' −0.2 on 5 texels: the decimal key and the float32 GPU agree (texel 4)
    p = WRAP.validate({"width": 5, "coords": ["-0.2"], "modes": ["GL_REPEAT"]})
    assert all(st.title != "What a GPU shows (model)" for st in WRAP.explain(p, "en").steps)
