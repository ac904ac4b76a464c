"""Texture arithmetic of the texturing and maps catalogues, written for the benchmark alone
(exact, with fractions): wrap rules, texel selection, GL_LINEAR, the box-filter pyramid. The
kinds' own code is never called: a model's answer is computed here from the parameters, so
the benchmark measures whether a kind names a mistake, not whether it agrees with itself."""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

#: The border colour as a texel index (the kinds' answer keys write it so).
BORDER = -1

REPEAT = "GL_REPEAT"
MIRRORED = "GL_MIRRORED_REPEAT"
EDGE = "GL_CLAMP_TO_EDGE"
BORDER_MODE = "GL_CLAMP_TO_BORDER"
MIRROR_CLAMP = "GL_MIRROR_CLAMP_TO_EDGE"


def fr(x: Any) -> Fraction:
    """An exact number from a sheet value (``"0.3"``, ``3``, ``[1, 2]`` is not one)."""
    if isinstance(x, float):
        return Fraction(str(x))
    return Fraction(x)


def frac(x: Fraction) -> Fraction:
    return x - math.floor(x)


def mirror(s: Fraction, mode: str) -> Fraction:
    """The coordinate-space mirror of ARB_texture_mirrored_repeat."""
    if mode == MIRROR_CLAMP:
        return min(abs(s), Fraction(1))
    f = s - 2 * math.floor(s / 2)
    return 2 - f if f > 1 else f


def wrap_index(i: int, n: int, mode: str) -> int:
    """An integer texel index wrapped by ``mode`` (index-space, OpenGL §8.14.2)."""
    if mode == REPEAT:
        return i % n
    if mode == MIRRORED:
        k = i % (2 * n)
        return k if k < n else 2 * n - 1 - k
    if mode == MIRROR_CLAMP:
        k = -1 - i if i < 0 else i
        return min(k, n - 1)
    if mode == BORDER_MODE:
        return i if 0 <= i < n else BORDER
    return min(max(i, 0), n - 1)


def nearest(s: Fraction, n: int, mode: str, index: Any = math.floor) -> int:
    """GL_NEAREST's texel of s on n texels: mirrored modes mirror the coordinate first;
    ``index`` is how the student turns s·n into an integer (floor when right)."""
    if mode in (MIRRORED, MIRROR_CLAMP):
        return min(max(int(index(mirror(s, mode) * n)), 0), n - 1)
    return wrap_index(int(index(s * n)), n, mode)


def round_half_up(x: Fraction) -> int:
    return math.floor(x + Fraction(1, 2))


def linear_setup(s: Fraction, n: int, half: bool = True) -> tuple[int, int, Fraction]:
    """(⌊u⌋, ⌊u⌋ + 1, α) of GL_LINEAR with u = s·n − ½ (without the ½ if ``half`` is False)."""
    u = s * n - (Fraction(1, 2) if half else 0)
    i0 = math.floor(u)
    return i0, i0 + 1, u - i0


def lerp(a: Fraction, b: Fraction, w: Fraction) -> Fraction:
    return a + w * (b - a)


def box_level(grid: Sequence[Sequence[Fraction]]) -> list[list[Fraction]]:
    """The next mip level of the 2×2 box filter, exactly."""
    n = len(grid) // 2
    m = len(grid[0]) // 2
    return [
        [
            (grid[2 * r][2 * c] + grid[2 * r][2 * c + 1] + grid[2 * r + 1][2 * c]
             + grid[2 * r + 1][2 * c + 1]) / 4
            for c in range(m)
        ]
        for r in range(n)
    ]  # fmt: skip


def pyramid(grid: Sequence[Sequence[Any]]) -> list[list[list[Fraction]]]:
    """Every level of the box-filter pyramid, level 0 first."""
    out = [[[fr(v) for v in row] for row in grid]]
    while len(out[-1]) > 1:
        out.append(box_level(out[-1]))
    return out


def vec(v: Sequence[Any]) -> list[Fraction]:
    return [fr(x) for x in v]


def dot(a: Sequence[Any], b: Sequence[Any]) -> Any:
    return sum((x * y for x, y in zip(a, b, strict=True)), Fraction(0))


def norm(v: Sequence[Any]) -> float:
    return math.sqrt(float(dot(v, v)))


def unit(v: Sequence[Any]) -> list[float]:
    n = norm(v)
    return [float(x) / n for x in v]
