"""Texture filtering: GL_LINEAR within one level and GL_LINEAR_MIPMAP_LINEAR across two levels.

Implements docs/conventions.md §5 and §7 ("GL_LINEAR within one level", "GL_LINEAR_MIPMAP_LINEAR")
after OpenGL 4.6 §8.14.2 "Coordinate Wrapping and Texel Selection" (the LINEAR formulas) and
§8.14.3 "Mipmapping" (the two levels ⌊λ⌋ and ⌊λ⌋ + 1, blended by frac(λ)); the behaviour was
measured on Mesa llvmpipe (tests/test_gl_filtering.py holds these functions against it).

One axis of GL_LINEAR, in the form OpenGL 4.6 §8.14.2 writes it (the *index-space* form, for
every wrap mode)::

    u  = s·w − ½            (s in texture units, w texels wide)
    i0 = wrap(⌊u⌋), i1 = wrap(⌊u⌋ + 1), α = u − ⌊u⌋ = frac(u)

and the value, with τ[i, j] the texel in column i (from s) and row j (from t; row 0 at t = 0)::

    τ = (1−α)(1−β)·τ[i0,j0] + α(1−β)·τ[i1,j0] + (1−α)β·τ[i0,j1] + αβ·τ[i1,j1]

where a texel whose index is outside the texture under GL_CLAMP_TO_BORDER is the border colour.
``wrap`` is :func:`cgtutor.math.texture.wrap_index_exact` (Vulkan's index-space wrap). For the
mirrored modes :func:`cgtutor.math.texture.linear_texels_exact` uses the coordinate-space rule
instead; the two agree wherever ⌊s⌋ is even, and give the same *value* everywhere (in an odd
mirror band i0 and i1 swap and α becomes 1 − α).

Two kinds of functions: exact ones (``*_exact``, Fractions in, Fractions out: every value of a
texture of integers at rational (s, t) is rational) and float64 ones, vectorised with numpy, for
comparisons with a driver. Only numpy and the standard library are imported.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cgtutor.errors import DomainError
from cgtutor.math.rational import sum_of_products
from cgtutor.math.texture import (
    BORDER,
    LINEAR_TEXEL_OFFSET,
    ExactLike,
    Wrap,
    as_fraction,
    sample,
    wrap_index_exact,
)
from cgtutor.records import Record

__all__ = [
    "BilinearResult",
    "TrilinearResult",
    "bilinear_exact",
    "blend_exact",
    "box_levels_exact",
    "linear_axis_exact",
    "mip_levels_exact",
    "texel_exact",
    "trilinear",
    "trilinear_exact",
]

#: A channel as exact rows: ``grid[j][i]``, row j (from t) = 0 at t = 0, column i from s.
Grid = Sequence[Sequence[Fraction]]


class BilinearResult(Record):
    """GL_LINEAR at one (s, t): the unwrapped u, v, the four texel indices after wrapping
    (BORDER for the border colour), the weights α, β of i1, j1, and the value."""

    u: Fraction
    v: Fraction
    i0: int
    i1: int
    j0: int
    j1: int
    alpha: Fraction
    beta: Fraction
    value: Fraction


class TrilinearResult(Record):
    """GL_LINEAR_MIPMAP_LINEAR at one (s, t) and λ: the two levels d0 ≤ d1, the weight f of
    d1, the bilinear values v0, v1 of the two levels and the blend v0 + f·(v1 − v0)."""

    d0: int
    d1: int
    f: Fraction
    v0: Fraction
    v1: Fraction
    value: Fraction


def _grid(texture: Any) -> tuple[tuple[Fraction, ...], ...]:
    rows = tuple(tuple(as_fraction(v) for v in row) for row in texture)
    if not rows or not rows[0] or any(len(r) != len(rows[0]) for r in rows):
        raise DomainError("A texture must be a non-empty list of rows of equal length.")
    return rows


def linear_axis_exact(
    s: ExactLike, w: int, mode: Wrap | str
) -> tuple[Fraction, int, int, Fraction]:
    """One axis of GL_LINEAR (OpenGL 4.6 §8.14.2): (u, i0, i1, α) with u = s·w − ½,
    i0 = wrap(⌊u⌋), i1 = wrap(⌊u⌋ + 1), α = u − ⌊u⌋ (index-space form for every mode).

    Examples
    --------
    >>> linear_axis_exact("1.05", 4, "repeat")      # u = 4.2 − 0.5 = 3.7: texels 3 and 4 mod 4
    (Fraction(37, 10), 3, 0, Fraction(7, 10))
    >>> linear_axis_exact("-0.05", 4, "border")     # u = −0.7: ⌊u⌋ = −1 is the border
    (Fraction(-7, 10), -1, 0, Fraction(3, 10))
    >>> linear_axis_exact("0.05", 4, "mirrored_repeat")[1:3]   # −1 mirrors onto 0
    (0, 0)
    """
    m = Wrap.parse(mode)
    u = as_fraction(s) * w - LINEAR_TEXEL_OFFSET
    f = math.floor(u)
    return u, wrap_index_exact(f, w, m), wrap_index_exact(f + 1, w, m), u - f


def texel_exact(grid: Grid, i: int, j: int, border: Fraction) -> Fraction:
    """τ[i, j] (column i, row j), or the border colour when either index is BORDER.

    Example
    -------
    >>> texel_exact([[1, 2], [3, 4]], 1, 0, Fraction(9)), texel_exact([[1, 2]], -1, 0, Fraction(9))
    (2, Fraction(9, 1))
    """
    if i == BORDER or j == BORDER:
        return Fraction(border)
    return grid[j][i]


def blend_exact(
    grid: Grid, i0: int, i1: int, j0: int, j1: int, alpha: Fraction, beta: Fraction,
    border: Fraction = Fraction(0),
) -> Fraction:  # fmt: skip
    """The bilinear blend of the four texels with the weights α (of i1) and β (of j1).

    Example
    -------
    >>> blend_exact([[0, 10], [20, 30]], 0, 1, 0, 1, Fraction(1, 4), Fraction(1, 2))
    Fraction(25, 2)
    """
    t = lambda i, j: texel_exact(grid, i, j, border)  # noqa: E731
    a, b = Fraction(alpha), Fraction(beta)
    texels = (t(i0, j0), t(i1, j0), t(i0, j1), t(i1, j1))
    if all(type(c) is int or type(c) is Fraction for c in texels):  # on integers, one reduction
        weights = ((1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b)
        return sum_of_products(weights, texels)
    c00, c10, c01, c11 = texels
    return Fraction((1 - a) * (1 - b) * c00 + a * (1 - b) * c10 + (1 - a) * b * c01 + a * b * c11)


def bilinear_exact(
    texture: Any, s: ExactLike, t: ExactLike, wrap_s: Wrap | str,
    wrap_t: Wrap | str | None = None, border: ExactLike = 0,
) -> BilinearResult:  # fmt: skip
    """GL_LINEAR at (s, t) on one level, exactly (OpenGL 4.6 §8.14.2; Mesa computes the same
    in float32, within float32 rounding on float textures, docs/conventions.md §7; what it
    shows bit for bit: :mod:`cgtutor.math.gpu`).

    ``texture[j][i]``: row j from t (row 0 at t = 0), column i from s, as glTexImage2D.

    Examples
    --------
    >>> r = bilinear_exact([[0, 10], [20, 30]], "0.5", "0.5", "repeat")
    >>> (r.i0, r.i1, r.j0, r.j1, r.alpha, r.beta, r.value)
    (0, 1, 0, 1, Fraction(1, 2), Fraction(1, 2), Fraction(15, 1))
    >>> # u = 0.2 − 0.5 = −0.3: i0 is the border (100), α = 0.7; β = 0.5 between the rows
    >>> bilinear_exact([[0, 10], [20, 30]], "0.1", "0.5", "border", border=100).value
    Fraction(37, 1)
    """
    grid = _grid(texture)
    h, w = len(grid), len(grid[0])
    ms = Wrap.parse(wrap_s)
    mt = ms if wrap_t is None else Wrap.parse(wrap_t)
    u, i0, i1, a = linear_axis_exact(s, w, ms)
    v, j0, j1, b = linear_axis_exact(t, h, mt)
    bc = as_fraction(border)
    return BilinearResult(
        u=u, v=v, i0=i0, i1=i1, j0=j0, j1=j1, alpha=a, beta=b,
        value=blend_exact(grid, i0, i1, j0, j1, a, b, bc),
    )  # fmt: skip


def box_levels_exact(texture: Any) -> list[tuple[tuple[Fraction, ...], ...]]:
    """The mip levels of an n×n channel (n = 2^k) by the slides' 2×2 box filter, level 0
    first, exact (docs/conventions.md §6; the same as :func:`cgtutor.math.mipmap.pyramid`).

    Example
    -------
    >>> [lv for lv in box_levels_exact([[0, 4], [8, 12]])][1]
    ((Fraction(6, 1),),)
    """
    from cgtutor.math.mipmap import pyramid

    return [tuple(tuple(Fraction(v) for v in row) for row in lv) for lv in pyramid(_grid(texture))]


def mip_levels_exact(lam: ExactLike, last: int) -> tuple[int, int, Fraction]:
    """The levels GL_*_MIPMAP_LINEAR reads for a rational λ, and the weight of the second
    (OpenGL 4.6 §8.14.3): (⌊λ⌋, ⌊λ⌋ + 1, λ − ⌊λ⌋) for 0 < λ < q; (0, 0, 0) for λ ≤ 0
    (magnification: the base level with the GL_LINEAR magnification filter); (q, q, 0) for
    λ ≥ q (at or beyond the last level only that level).

    Examples
    --------
    >>> mip_levels_exact("1.25", 2), mip_levels_exact(3, 2), mip_levels_exact("-0.5", 2)
    ((1, 2, Fraction(1, 4)), (2, 2, Fraction(0, 1)), (0, 0, Fraction(0, 1)))
    """
    x = as_fraction(lam)
    if x <= 0:
        return 0, 0, Fraction(0)
    if x >= last:
        return last, last, Fraction(0)
    d = math.floor(x)
    return d, d + 1, x - d


def trilinear_exact(
    texture: Any, s: ExactLike, t: ExactLike, lam: ExactLike, wrap: Wrap | str,
    border: ExactLike = 0, levels: Sequence[Grid] | None = None,
) -> TrilinearResult:  # fmt: skip
    """GL_LINEAR_MIPMAP_LINEAR at (s, t) with level of detail λ, exactly: the levels of
    :func:`mip_levels_exact`, each sampled by :func:`bilinear_exact` (its own size in
    u = s·w_d − ½), blended v0 + f·(v1 − v0) (docs/conventions.md §7, Mesa). ``levels``
    defaults to :func:`box_levels_exact` of ``texture``.

    Example
    -------
    >>> tex = [[0, 4, 8, 12], [16, 20, 24, 28], [32, 36, 40, 44], [48, 52, 56, 60]]
    >>> r = trilinear_exact(tex, "0.5", "0.5", "0.5", "repeat")
    >>> (r.d0, r.d1, r.f, r.v0, r.v1, r.value)
    (0, 1, Fraction(1, 2), Fraction(30, 1), Fraction(30, 1), Fraction(30, 1))
    """
    pyr = list(levels) if levels is not None else box_levels_exact(texture)
    d0, d1, f = mip_levels_exact(lam, len(pyr) - 1)
    v0 = bilinear_exact(pyr[d0], s, t, wrap, border=border).value
    v1 = v0 if d1 == d0 else bilinear_exact(pyr[d1], s, t, wrap, border=border).value
    return TrilinearResult(d0=d0, d1=d1, f=f, v0=v0, v1=v1, value=v0 + f * (v1 - v0))


def trilinear(
    levels: Sequence[ArrayLike], s: ArrayLike, t: ArrayLike, lam: float, wrap: Wrap | str,
    border: float = 0.0,
) -> NDArray[np.float64]:  # fmt: skip
    """Float64 GL_LINEAR_MIPMAP_LINEAR over many (s, t) at one λ (the levels given, level 0
    first), with :func:`cgtutor.math.texture.sample` per level.

    Example
    -------
    >>> float(trilinear([[[0.0, 4.0], [8.0, 12.0]], [[6.0]]], 0.25, 0.25, 0.5, "repeat"))
    3.0
    """
    if not math.isfinite(float(lam)):
        raise DomainError("The level of detail λ must be finite.")
    q = len(levels) - 1
    x = float(lam)
    if x <= 0:
        d0, d1, f = 0, 0, 0.0
    elif x >= q:
        d0, d1, f = q, q, 0.0
    else:
        d0 = math.floor(x)
        d1, f = d0 + 1, x - d0
    kw: dict[str, Any] = {"wrap_s": wrap, "filter": "linear", "border": border}
    v0 = sample(levels[d0], s, t, **kw)
    v1 = v0 if d1 == d0 else sample(levels[d1], s, t, **kw)
    return np.asarray(v0 + f * (v1 - v0), dtype=np.float64)
