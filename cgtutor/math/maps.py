"""Light maps and bump maps: the exact arithmetic of the lecture's second half.

Implements docs/conventions.md §7 ("Light maps", "Bump mapping"):

* **Light maps.** The colour shown is the texel colour multiplied channel by channel (⊙) by
  the light map's value, and the light map, of lower resolution than the texture, is sampled
  with GL_LINEAR: u = s·w − ½, i0 = ⌊u⌋, α = u − i0, both indices wrapped (here
  GL_CLAMP_TO_EDGE), blended along s on both rows, then along t (OpenGL 4.6 §8.14.2
  "Coordinate Wrapping and Texel Selection"; docs/conventions.md §5 and §7, measured bit-exact on
  Mesa llvmpipe). :func:`bilinear_exact` is that sample with rationals, built on
  :func:`cgtutor.math.texture.linear_texels_exact`; :func:`modulate` is ⊙.
* **Bump mapping** (J. F. Blinn, "Simulation of wrinkled surfaces", SIGGRAPH 1978). For
  P' = P + h·N/|N| on a flat patch with unit tangent T = ∂P/∂u, bitangent B = ∂P/∂v and
  normal N = T × B, the perturbed normal is N' = normalize(N − h_u·T − h_v·B), with h_u, h_v
  finite differences of the height grid (:func:`height_differences`, forward or central).

Exact inputs stay exact (:class:`fractions.Fraction`); a normalisation brings a square root,
and :func:`sqrt_ratio` returns p/√q *correctly rounded* to float64 (or the exact Fraction when
q is the square of a rational). Only numpy and the standard library are used.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from enum import StrEnum
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cgtutor.errors import DomainError
from cgtutor.math.rational import as_exact, rational_sqrt, sum_of_products
from cgtutor.math.texture import Wrap, linear_texels_exact, nearest_texel_exact
from cgtutor.records import Record

__all__ = [
    "Bilinear",
    "Differences",
    "bilinear_exact",
    "cross_exact",
    "dot_exact",
    "height_differences",
    "height_gradients",
    "modulate",
    "nearest_exact",
    "perturbed_direction",
    "rational_sqrt",
    "sqrt_ratio",
    "unit_exact",
]

Number = Fraction | float
RGB = tuple[Fraction, ...]

#: Extra bits beyond float64's 53 that :func:`sqrt_ratio` carries before rounding once.
SQRT_GUARD_BITS = 72


class Differences(StrEnum):
    """Which finite differences estimate h_u and h_v on a grid of spacing 1."""

    #: h_u = h[j][i+1] − h[j][i], h_v = h[j+1][i] − h[j][i].
    FORWARD = "forward"
    #: h_u = (h[j][i+1] − h[j][i−1]) / 2, h_v = (h[j+1][i] − h[j−1][i]) / 2.
    CENTRAL = "central"


# --------------------------------------------------------------------------------------------
# Square roots, correctly rounded
# --------------------------------------------------------------------------------------------


def sqrt_ratio(p: Fraction | int, q: Fraction | int) -> Number:
    """p/√q for q > 0: the exact Fraction when √q is rational, else the float64 nearest to
    the real value (correctly rounded, round-half-even; no intermediate float).

    Method: x = |p|/√q = √(p²/q) = √(a/b); with 2^e scaling, s = ⌊√(a·4^e/b)⌋ has more than
    53 + :data:`SQRT_GUARD_BITS` bits, so x lies strictly inside (s, s+1)/2^e when it is not
    s/2^e itself. Every rounding boundary of float64 near x is a multiple of 2^−e, so none
    lies strictly inside that interval, and the midpoint (2s+1)/2^(e+1) rounds as x does;
    ``float(Fraction)`` rounds it correctly.

    >>> sqrt_ratio(1, 2) == math.sqrt(0.5)
    True
    >>> sqrt_ratio(Fraction(3), Fraction(9, 4))
    Fraction(2, 1)
    >>> sqrt_ratio(-1, 3)          # 1/math.sqrt(3) is one ulp off: 0.5773502691896258
    -0.5773502691896257
    """
    p, q = Fraction(p), Fraction(q)
    if q <= 0:
        raise DomainError("sqrt_ratio needs q > 0.")
    if p == 0:
        return Fraction(0)
    root = rational_sqrt(q)
    if root is not None:
        return p / root
    x2 = p * p / q
    a, b = x2.numerator, x2.denominator
    e = max(0, (53 + SQRT_GUARD_BITS) - (a.bit_length() - b.bit_length()) // 2 + 2)
    num = (a << (2 * e)) // b
    s = math.isqrt(num)
    if s * s * b == a << (2 * e):  # exact (cannot happen when √q is irrational and p ≠ 0)
        val = Fraction(s, 1 << e)
    else:
        val = Fraction(2 * s + 1, 1 << (e + 1))
    out = float(val)
    return -out if p < 0 else out


# --------------------------------------------------------------------------------------------
# Vectors, exactly
# --------------------------------------------------------------------------------------------


def dot_exact(a: Sequence[Fraction | int], b: Sequence[Fraction | int]) -> Fraction:
    """Σ a_k·b_k, exactly.

    >>> dot_exact([1, 2, 3], [4, 5, 6])
    Fraction(32, 1)
    """
    if len(a) != len(b):
        raise DomainError("A dot product needs two vectors of the same length.")
    return sum_of_products([as_exact(x) for x in a], [as_exact(y) for y in b])


def cross_exact(a: Sequence[Fraction | int], b: Sequence[Fraction | int]) -> tuple[Fraction, ...]:
    """a × b, exactly (right-handed): (1, 0, 0) × (0, 1, 0) = (0, 0, 1).

    >>> [int(c) for c in cross_exact([1, 0, 0], [0, 1, 0])]
    [0, 0, 1]
    """
    if len(a) != 3 or len(b) != 3:
        raise DomainError("A cross product needs two vectors of three components.")
    ax, ay, az = (as_exact(c) for c in a)
    bx, by, bz = (as_exact(c) for c in b)
    return (
        sum_of_products((ay, az), (bz, -by)),
        sum_of_products((az, ax), (bx, -bz)),
        sum_of_products((ax, ay), (by, -bx)),
    )


def unit_exact(v: Sequence[Fraction | int]) -> tuple[Number, ...]:
    """v/|v| per component: exact Fractions when |v| is rational, else correctly rounded
    floats (:func:`sqrt_ratio`). A zero vector has no direction (DomainError).

    >>> unit_exact([3, 0, 4])
    (Fraction(3, 5), Fraction(0, 1), Fraction(4, 5))
    >>> unit_exact([1, 1, 0])[0] == math.sqrt(0.5)
    True
    """
    q = dot_exact(v, v)
    if q == 0:
        raise DomainError("The zero vector has no direction.")
    return tuple(sqrt_ratio(Fraction(c), q) for c in v)


# --------------------------------------------------------------------------------------------
# Light maps
# --------------------------------------------------------------------------------------------


class Bilinear(Record):
    """A GL_LINEAR sample of a grid: the texel columns i0, i1 with weight α of i1 along s,
    the rows j0, j1 with weight β of j1 along t, the two row blends and the value."""

    i0: int
    i1: int
    alpha: Fraction
    j0: int
    j1: int
    beta: Fraction
    u: Fraction
    v: Fraction
    row0: RGB
    row1: RGB
    value: RGB


def _grid(grid: Sequence[Sequence[Sequence[Fraction | int]]]) -> tuple[int, int]:
    h = len(grid)
    if h < 1 or any(len(r) != len(grid[0]) for r in grid) or len(grid[0]) < 1:
        raise DomainError("A light map is a non-empty grid of rows of equal length.")
    return len(grid[0]), h


def _lerp(a: Sequence[Fraction | int], b: Sequence[Fraction | int], w: Fraction) -> RGB:
    return tuple((1 - w) * Fraction(x) + w * Fraction(y) for x, y in zip(a, b, strict=True))


def blend(
    grid: Sequence[Sequence[Sequence[Fraction | int]]],
    i0: int,
    i1: int,
    alpha: Fraction,
    j0: int,
    j1: int,
    beta: Fraction,
) -> tuple[RGB, RGB, RGB]:
    """Blend along s on rows j0 and j1 with weight α of column i1, then along t with weight β
    of row j1 (docs/conventions.md §7). Returns (row j0, row j1, value).

    >>> g = [[[0], [10]], [[20], [30]]]
    >>> [int(x[0]) for x in blend(g, 0, 1, Fraction(1, 2), 0, 1, Fraction(1, 4))]
    [5, 25, 10]
    """
    r0 = _lerp(grid[j0][i0], grid[j0][i1], Fraction(alpha))
    r1 = _lerp(grid[j1][i0], grid[j1][i1], Fraction(alpha))
    return r0, r1, _lerp(r0, r1, Fraction(beta))


def bilinear_exact(
    grid: Sequence[Sequence[Sequence[Fraction | int]]],
    s: Fraction | int | str,
    t: Fraction | int | str,
    wrap: Wrap | str = Wrap.CLAMP_TO_EDGE,
) -> Bilinear:
    """GL_LINEAR sample of ``grid`` at (s, t), exactly (OpenGL 4.6 §8.14.2; docs/conventions.md
    §7: Mesa bit-exact). ``grid[j][i]`` is the texel in row j (t direction, row 0 at t = 0) and
    column i (s direction); each texel is a tuple of channels. The border colour is not
    supported (use a wrap mode other than GL_CLAMP_TO_BORDER).

    >>> g = [[[0], [10]], [[20], [30]]]       # 2×2, one channel
    >>> b = bilinear_exact(g, "0.5", "0.5")     # u = 0.5·2 − ½ = 0.5: the centre
    >>> (b.i0, b.i1, b.alpha, int(b.value[0]))
    (0, 1, Fraction(1, 2), 15)
    >>> bilinear_exact(g, "0.1", "0.9").value   # clamped to the edge: column 0, row 1
    (Fraction(20, 1),)
    """
    w, h = _grid(grid)
    if Wrap(wrap) is Wrap.CLAMP_TO_BORDER:
        raise DomainError("bilinear_exact does not blend in the border colour.")
    s, t = Fraction(s), Fraction(t)
    i0, i1, a = linear_texels_exact(s, w, wrap)
    j0, j1, b = linear_texels_exact(t, h, wrap)
    r0, r1, val = blend(grid, i0, i1, a, j0, j1, b)
    return Bilinear(
        i0=i0, i1=i1, alpha=a, j0=j0, j1=j1, beta=b,
        u=s * w - Fraction(1, 2), v=t * h - Fraction(1, 2), row0=r0, row1=r1, value=val,
    )  # fmt: skip


def nearest_exact(
    grid: Sequence[Sequence[Sequence[Fraction | int]]],
    s: Fraction | int | str,
    t: Fraction | int | str,
    wrap: Wrap | str = Wrap.CLAMP_TO_EDGE,
) -> tuple[int, int, RGB]:
    """GL_NEAREST texel (i, j) = (⌊s·w⌋, ⌊t·h⌋), wrapped, and its value (docs/conventions.md §5).

    >>> nearest_exact([[[0], [10]], [[20], [30]]], "0.6", "0.4")
    (1, 0, (Fraction(10, 1),))
    """
    w, h = _grid(grid)
    i = nearest_texel_exact(Fraction(s), w, wrap)
    j = nearest_texel_exact(Fraction(t), h, wrap)
    return i, j, tuple(Fraction(c) for c in grid[j][i])


def modulate(texel: Sequence[Fraction | int], light: Sequence[Fraction | int]) -> RGB:
    """The colour shown: texel ⊙ light, channel by channel (docs/conventions.md §1 ⊙, §7).

    >>> modulate([Fraction(4, 5), 1, 0], [Fraction(1, 2), Fraction(1, 2), 1])
    (Fraction(2, 5), Fraction(1, 2), Fraction(0, 1))
    """
    if len(texel) != len(light):
        raise DomainError("Texel and light value need the same number of channels.")
    return tuple(Fraction(a) * Fraction(b) for a, b in zip(texel, light, strict=True))


# --------------------------------------------------------------------------------------------
# Bump maps
# --------------------------------------------------------------------------------------------


def height_differences(
    heights: Sequence[Sequence[Fraction | int]],
    i: int,
    j: int,
    scheme: Differences | str = Differences.CENTRAL,
) -> tuple[Fraction, Fraction]:
    """(h_u, h_v) at grid point (i, j) of ``heights[j][i]`` (column i along u, row j along v,
    spacing 1), by forward or central differences (docs/conventions.md §7: an exercise says
    which). The neighbours the scheme needs must exist (DomainError otherwise).

    >>> hs = [[0, 1, 4], [0, 2, 6], [1, 3, 9]]
    >>> height_differences(hs, 1, 1, "central")
    (Fraction(3, 1), Fraction(1, 1))
    >>> height_differences(hs, 1, 1, "forward")
    (Fraction(4, 1), Fraction(1, 1))
    """
    sch = Differences(scheme)
    rows, cols = len(heights), len(heights[0]) if heights else 0
    lo = 1 if sch is Differences.CENTRAL else 0
    if not (lo <= i <= cols - 2 and lo <= j <= rows - 2):
        raise DomainError(
            f"{sch.value} differences at ({i}, {j}) need neighbours outside the grid."
        )
    h = heights
    if sch is Differences.FORWARD:
        return (
            Fraction(h[j][i + 1]) - Fraction(h[j][i]),
            Fraction(h[j + 1][i]) - Fraction(h[j][i]),
        )
    return (
        (Fraction(h[j][i + 1]) - Fraction(h[j][i - 1])) / 2,
        (Fraction(h[j + 1][i]) - Fraction(h[j - 1][i])) / 2,
    )


def perturbed_direction(
    T: Sequence[Fraction | int],
    B: Sequence[Fraction | int],
    h_u: Fraction,
    h_v: Fraction,
    sign: int = -1,
) -> tuple[Fraction, ...]:
    """N + sign·(h_u·T + h_v·B) with N = T × B, before normalising: Blinn's N − h_u·T − h_v·B
    for the default ``sign = −1`` (docs/conventions.md §7). N' is its :func:`unit_exact`.

    >>> [str(c) for c in perturbed_direction([1, 0, 0], [0, 1, 0], Fraction(1, 2), Fraction(-1))]
    ['-1/2', '1', '1']
    """
    N = cross_exact(T, B)
    coef = (1, sign * Fraction(h_u), sign * Fraction(h_v))
    return tuple(
        sum_of_products(coef, (n, as_exact(t), as_exact(b)))
        for n, t, b in zip(N, T, B, strict=True)
    )


def height_gradients(
    heights: ArrayLike, scheme: Differences | str = Differences.CENTRAL
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Float64 h_u, h_v at every grid point where the scheme's neighbours exist (the same
    differences as :func:`height_differences`, vectorised): arrays of shape (H−2, W−2) for
    central differences (points 1..H−2 × 1..W−2), (H−1, W−1) for forward ones.

    >>> hu, hv = height_gradients([[0, 1, 4], [0, 2, 6], [1, 3, 9]])
    >>> float(hu[0, 0]), float(hv[0, 0])
    (3.0, 1.0)
    """
    h = np.asarray(heights, dtype=np.float64)
    if h.ndim != 2 or not np.all(np.isfinite(h)):
        raise DomainError("A height grid is a 2-D array of finite numbers.")
    if Differences(scheme) is Differences.FORWARD:
        return h[:-1, 1:] - h[:-1, :-1], h[1:, :-1] - h[:-1, :-1]
    return (h[1:-1, 2:] - h[1:-1, :-2]) / 2, (h[2:, 1:-1] - h[:-2, 1:-1]) / 2
