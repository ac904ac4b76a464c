"""What a GPU shows: a model of Mesa llvmpipe's texture filtering in float32 and 8 bits.

The answer keys are exact (:mod:`cgtutor.math.filtering`). A driver computes in float32, and on
8-bit textures partly in fixed point, so it shows a slightly different number. This module
states that number by a model, reproduced from Mesa 22.3.6's llvmpipe (LLVM 15, 256 bits) and
held against it bit for bit by ``tests/test_gl_filtering.py`` (the ``gpu-model`` tests print
how many samples agree). Nothing here needs a driver; only numpy and the standard library.

The model, per axis of a w-texel level (x = s rounded to float32, a denormal x taken as 0, every
operation rounded to float32, ⌊·⌋ the floor, fma(a, b, c) = a·b + c rounded once)::

    GL_REPEAT, w a power of two   u = (x·w) − ½
    GL_REPEAT, other w            u = ((x − ⌊x⌋)·w) − ½
    GL_CLAMP_TO_EDGE, _BORDER     u = (x·w) − ½
    GL_MIRRORED_REPEAT            m = |2·(x/2 − rne(x/2))| (rne: round half to even),
                                  u = (m·w) − ½, i0 = max(⌊u⌋, 0), i1 = min(⌊u⌋ + 1, w − 1)

    i0 = ⌊u⌋, i1 = i0 + 1 (wrapped: repeat mod w, clamp to 0 … w − 1, border outside),
    α = u − ⌊u⌋;  lerp(α, a, b) = fma(α, b − a, a): along s on both rows, then along t.

- **R32F** (a float texture): the texels as float32, the value float32.
- **R8** (unsigned normalized, integers 0 … 255): when both wrap modes are GL_REPEAT or
  GL_CLAMP_TO_EDGE, llvmpipe filters in fixed point: v = rne(x·w·256) − 128 (the coordinate in
  1/256 texel), i0 = v >> 8, α = v & 255 (in 1/256), lerp(α, a, b) = a + ((α·(b − a) + 128) >> 8)
  on the integers; the result is an integer 0 … 255. With any other mode, the float path above
  on the texels k·(1/255) (float32), and the result is not rounded to 8 bits.
- **GL_NEAREST** (:func:`nearest_texel_float32`): i = ⌊x·w⌋ (GL_REPEAT on a side that is not a
  power of two: ⌊(x − ⌊x⌋)·w⌋; GL_MIRRORED_REPEAT: min(⌊m·w⌋, w − 1)), wrapped.
- **GL_LINEAR_MIPMAP_LINEAR** (R32F, λ from ``textureLod``): λ as float32; λ ≤ 0: level 0;
  λ ≥ q (the last level): level q; else d = ⌊λ⌋, f = λ − d and v = fma(f, v1 − v0, v0) with v0,
  v1 the GL_LINEAR values of levels d and d + 1.

Examples
--------
>>> float(linear_float32([[0, 10], [20, 30]], 0.5, 0.5, "GL_REPEAT"))
15.0
>>> linear_unorm8([[0, 255]], 0.5, 0.5, "GL_REPEAT")   # exact key 127.5; fixed point: 128
128.0
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from cgtutor.errors import DomainError
from cgtutor.math.texture import Wrap

__all__ = [
    "MODEL_DRIVER",
    "round_float32",
    "fixed_point_path",
    "linear_float32",
    "linear_unorm8",
    "nearest_texel_float32",
    "trilinear_float32",
]

#: The driver the model was measured on (and is held against in tests/test_gl_filtering.py).
MODEL_DRIVER = "Mesa 22.3.6 llvmpipe (LLVM 15.0.6, 256 bits)"

_F32 = np.float32
_HALF = _F32(0.5)
_BORDER = -1


def round_float32(q: Fraction) -> np.float32:
    """q rounded once to the nearest float32 (ties to even)."""
    f = _F32(float(q))  # within one float32 step of q; pick the nearest of f and its neighbours
    best = f
    for c in (np.nextafter(f, _F32(np.inf)), np.nextafter(f, _F32(-np.inf))):
        d_best, d_c = abs(Fraction(float(best)) - q), abs(Fraction(float(c)) - q)
        if d_c < d_best or (d_c == d_best and int(np.array(c).view(np.int32)) % 2 == 0):
            best = c
    return _F32(best)


def _fma(a: np.float32, b: np.float32, c: np.float32) -> np.float32:
    """a·b + c rounded once to float32."""
    return round_float32(Fraction(float(a)) * Fraction(float(b)) + Fraction(float(c)))


def _mode(m: Wrap | str) -> Wrap:
    w = Wrap.parse(m)
    if w not in (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE, Wrap.CLAMP_TO_BORDER):
        raise DomainError(f"The model covers the four wrap modes of the slides, not {w}.")
    return w


def _ftz(x: float) -> np.float32:
    """x in float32, denormals flushed to zero (as llvmpipe does)."""
    xf = _F32(x)
    return _F32(0) if abs(float(xf)) < 2.0**-126 else xf


def nearest_texel_float32(s: float, w: int, mode: Wrap | str) -> int:
    """The texel index GL_NEAREST reads on one axis of a w-texel level, as Mesa llvmpipe
    computes it in float32 (−1: the border colour): i = ⌊x·w⌋ (GL_REPEAT on a side that is not
    a power of two: ⌊(x − ⌊x⌋)·w⌋; GL_MIRRORED_REPEAT: min(⌊m·w⌋, w − 1) with the module's m),
    wrapped; denormal coordinates count as 0.

    >>> nearest_texel_float32(-0.2, 5, "GL_REPEAT")  # exact: ⌊0.8·5⌋ = 3; float32: 4
    4
    """
    m = _mode(mode)
    n = int(w)
    if n < 1:
        raise DomainError("A texture has at least one texel.")
    xf = _ftz(s)
    if m is Wrap.MIRRORED_REPEAT:
        h = _F32(xf * _HALF)
        mm = _F32(abs(_F32(_F32(h - _F32(np.round(h))) * _F32(2))))
        return min(int(_F32(mm * _F32(n))), n - 1)
    if m is Wrap.REPEAT:
        if n & (n - 1):
            xf = _F32(xf - _F32(np.floor(xf)))
        return math.floor(_F32(xf * _F32(n))) % n
    i = math.floor(_F32(xf * _F32(n)))
    if m is Wrap.CLAMP_TO_EDGE:
        return min(max(i, 0), n - 1)
    return i if 0 <= i < n else _BORDER


def _axis(x: float, n: int, mode: Wrap) -> tuple[int, int, np.float32]:
    """(i0, i1, α) of the float path on one axis (i = −1: the border colour)."""
    xf = _ftz(x)
    if mode is Wrap.MIRRORED_REPEAT:
        h = _F32(xf * _HALF)
        m = _F32(abs(_F32(_F32(h - _F32(np.round(h))) * _F32(2))))
        u = _F32(_F32(m * _F32(n)) - _HALF)
        i = math.floor(u)
        return max(i, 0), min(i + 1, n - 1), _F32(u - _F32(i))
    if mode is Wrap.REPEAT and n & (n - 1):
        xf = _F32(xf - _F32(np.floor(xf)))
    u = _F32(_F32(xf * _F32(n)) - _HALF)
    i = math.floor(u)
    a = _F32(u - _F32(i))
    if mode is Wrap.REPEAT:
        return i % n, (i + 1) % n, a
    if mode is Wrap.CLAMP_TO_EDGE:
        return min(max(i, 0), n - 1), min(max(i + 1, 0), n - 1), a
    inside = lambda k: k if 0 <= k < n else _BORDER  # noqa: E731
    return inside(i), inside(i + 1), a


def _grid(texture: Any) -> list[list[Any]]:
    rows = [list(r) for r in texture]
    if not rows or not rows[0] or any(len(r) != len(rows[0]) for r in rows):
        raise DomainError("A texture must be a non-empty list of rows of equal length.")
    return rows


def _float_path(
    rows: Sequence[Sequence[np.float32]], s: float, t: float, ms: Wrap, mt: Wrap,
    border: np.float32,
) -> np.float32:  # fmt: skip
    h, w = len(rows), len(rows[0])
    i0, i1, a = _axis(s, w, ms)
    j0, j1, b = _axis(t, h, mt)

    def tex(i: int, j: int) -> np.float32:
        return border if i == _BORDER or j == _BORDER else rows[j][i]

    def lerp(x: np.float32, p: np.float32, q: np.float32) -> np.float32:
        return _fma(x, _F32(q - p), p)

    return lerp(b, lerp(a, tex(i0, j0), tex(i1, j0)), lerp(a, tex(i0, j1), tex(i1, j1)))


def linear_float32(
    texture: Any, s: float, t: float, wrap_s: Wrap | str, wrap_t: Wrap | str | None = None,
    border: float = 0.0,
) -> np.float32:  # fmt: skip
    """GL_LINEAR on an R32F texture (``texture[j][i]``, row 0 at t = 0) as Mesa llvmpipe
    computes it (the module's float path).

    >>> float(linear_float32([[0.0, 1.0]], 0.3, 0.5, "GL_CLAMP_TO_EDGE"))  # float32(0.3)·2 − ½
    0.10000002384185791
    """
    rows = [[_F32(float(v)) for v in r] for r in _grid(texture)]
    ms = _mode(wrap_s)
    mt = ms if wrap_t is None else _mode(wrap_t)
    return _float_path(rows, float(s), float(t), ms, mt, _F32(float(border)))


def fixed_point_path(wrap_s: Wrap | str, wrap_t: Wrap | str | None = None) -> bool:
    """True when llvmpipe filters an R8 texture in fixed point (both modes GL_REPEAT or
    GL_CLAMP_TO_EDGE), so that the result is rounded to 8 bits."""
    ms = _mode(wrap_s)
    mt = ms if wrap_t is None else _mode(wrap_t)
    return {ms, mt} <= {Wrap.REPEAT, Wrap.CLAMP_TO_EDGE}


def linear_unorm8(
    texture: Any, s: float, t: float, wrap_s: Wrap | str, wrap_t: Wrap | str | None = None,
    border: int = 0, *, normalized: bool = False,
) -> float:  # fmt: skip
    """GL_LINEAR on an R8 texture (integers 0 … 255) as Mesa llvmpipe computes it, in texel
    units (0 … 255): an integer on the fixed-point path, else the float path's float32 value
    in 0 … 1 times 255 (with ``normalized``: that float32 value itself, or k/255 for the
    integer k of the fixed-point path, as the shader sees them).

    >>> linear_unorm8([[0, 255]], 0.3, 0.5, "GL_CLAMP_TO_EDGE")  # key 25.5; α = 26/256
    26.0
    """
    grid = _grid(texture)
    if any(not float(v).is_integer() or not 0 <= v <= 255 for r in grid for v in r):
        raise DomainError("An 8-bit texture holds integers from 0 to 255.")
    ms = _mode(wrap_s)
    mt = ms if wrap_t is None else _mode(wrap_t)
    if not fixed_point_path(ms, mt):
        scale = _F32(1 / 255)
        rows = [[_F32(_F32(int(v)) * scale) for v in r] for r in grid]
        value = _float_path(rows, float(s), float(t), ms, mt, _F32(int(border) / 255))
        return float(value) if normalized else float(value) * 255
    h, w = len(grid), len(grid[0])

    def axis(x: float, n: int, mode: Wrap) -> tuple[int, int, int]:
        v = int(np.rint(_F32(_F32(_F32(x) * _F32(n)) * _F32(256)))) - 128
        i, a = v >> 8, v & 255
        if mode is Wrap.REPEAT:
            return i % n, (i + 1) % n, a
        return min(max(i, 0), n - 1), min(max(i + 1, 0), n - 1), a

    i0, i1, a = axis(float(s), w, ms)
    j0, j1, b = axis(float(t), h, mt)

    def lerp(x: int, p: int, q: int) -> int:
        return p + ((x * (q - p) + 128) >> 8)

    def tex(i: int, j: int) -> int:
        return int(grid[j][i])

    k = lerp(b, lerp(a, tex(i0, j0), tex(i1, j0)), lerp(a, tex(i0, j1), tex(i1, j1)))
    return k / 255 if normalized else float(k)


def trilinear_float32(
    levels: Sequence[Any], s: float, t: float, lam: float, wrap_s: Wrap | str,
    wrap_t: Wrap | str | None = None, border: float = 0.0,
) -> np.float32:  # fmt: skip
    """GL_LINEAR_MIPMAP_LINEAR on R32F levels (level 0 first) at the level of detail λ given
    to ``textureLod``, as Mesa llvmpipe computes it.

    >>> float(trilinear_float32([[[0.0, 4.0], [8.0, 12.0]], [[6.0]]], 0.25, 0.25, 0.5, "repeat"))
    3.0
    """
    q = len(levels) - 1
    if q < 0:
        raise DomainError("At least one level is needed.")
    x = _F32(float(lam))
    if not math.isfinite(float(x)):
        raise DomainError("The level of detail λ must be finite.")
    if x <= 0 or q == 0:
        return linear_float32(levels[0], s, t, wrap_s, wrap_t, border)
    if x >= q:
        return linear_float32(levels[q], s, t, wrap_s, wrap_t, border)
    d = math.floor(x)
    f = _F32(x - _F32(d))
    v0 = linear_float32(levels[d], s, t, wrap_s, wrap_t, border)
    v1 = linear_float32(levels[d + 1], s, t, wrap_s, wrap_t, border)
    return _fma(f, _F32(v1 - v0), v0)
