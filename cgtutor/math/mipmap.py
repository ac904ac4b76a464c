"""Mip-maps: the slides' box filter (exact and fast), Mesa's 8-bit model, and level of detail.

Everything here follows docs/conventions.md §6 and the OpenGL 4.6 core specification, §8.14.1
(scale factor and level of detail) and §8.14.3 (mipmapping). Only numpy and the standard
library are used.

Conventions
-----------
* A channel (one colour component of a texture) is indexed ``C[row][column]``, i.e. ``C[y][x]``;
  its *height* is the number of rows and its *width* the number of columns. Sizes are written
  ``width×height``.
* The exact path (:func:`box_reduce`, :func:`pyramid`) works on :class:`fractions.Fraction`
  and returns levels as tuples of tuples of ``Fraction`` (type :data:`ExactLevel`). A level is
  integral iff every entry has denominator 1.
* The fast path (:func:`pyramid_float`) works on float64 arrays of shape ``(..., height, width)``.
  A sum of four 8-bit values divided by 4 is exact in float64, so on 8-bit input the two paths
  agree exactly.
* A dimension that has reached 1 stays 1 while the other keeps halving (OpenGL's rule); the box
  then spans 2 texels along the other axis only: ``C_d[i, 0] = ½ (C[2i, 0] + C[2i+1, 0])``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from decimal import Decimal
from enum import StrEnum
from fractions import Fraction
from numbers import Rational
from typing import TYPE_CHECKING, TypeAlias, TypeVar, overload

import numpy as np
import numpy.typing as npt

from cgtutor.errors import DomainError
from cgtutor.records import Record

if TYPE_CHECKING:
    import random

__all__ = [
    "DEFAULT_MAX_LOD",
    "DEFAULT_MIN_LOD",
    "MAGNIFICATION_THRESHOLD",
    "MESA_BLEND_ROUND",
    "MESA_BLEND_SHIFT",
    "MESA_BLEND_WEIGHT",
    "NEAREST_MIPMAP_THRESHOLD",
    "ExactLevel",
    "MipFilter",
    "MipSelection",
    "NonPowerOfTwo",
    "Rounding",
    "box_reduce",
    "integral_levels",
    "level_count",
    "level_sizes",
    "lod",
    "make_integral_channel",
    "mesa_u8_pyramid",
    "pyramid",
    "pyramid_float",
    "scale_factor",
    "scale_factor_st",
    "select_mip",
    "texture_lod",
]

ExactLevel: TypeAlias = tuple[tuple[Fraction, ...], ...]
"""One exact mip level: rows of :class:`~fractions.Fraction` texel values."""

FloatArray: TypeAlias = npt.NDArray[np.float64]

# --- conventions and constants -------------------------------------------------------------

BOX_SPAN = 2
"""Texels per axis that one box-filter step averages (the slides' 2×2 box)."""

HALF = Fraction(1, 2)
"""½, used by the half-up rounding policy: round(x) = ⌊x + ½⌋."""

MESA_BLEND_WEIGHT = 128
"""Weight of each operand in Mesa's 8-bit linear blend (docs/conventions.md §6): 128/256 = ½."""

MESA_BLEND_ROUND = 128
"""Rounding term added before the shift in Mesa's 8-bit blend (docs/conventions.md §6)."""

MESA_BLEND_SHIFT = 8
"""Right shift of Mesa's 8-bit blend: blend(a, b) = (128·a + 128·b + 128) >> 8."""

U8_MAX = 255
"""Largest value of an 8-bit unsigned texel."""

DEFAULT_MIN_LOD = -1000.0
"""Initial value of GL_TEXTURE_MIN_LOD (OpenGL 4.6 §8.14.1 and its state tables)."""

DEFAULT_MAX_LOD = 1000.0
"""Initial value of GL_TEXTURE_MAX_LOD (OpenGL 4.6 §8.14.1 and its state tables)."""

MAGNIFICATION_THRESHOLD = 0.0
"""The constant c of OpenGL 4.6 §8.14.1: λ ≤ c means magnification (docs/conventions.md §6: λ ≤
0)."""

NEAREST_MIPMAP_THRESHOLD = 0.5
"""For *_MIPMAP_NEAREST, λ ≤ ½ selects the base level (OpenGL 4.6 §8.14.3)."""


class Rounding(StrEnum):
    """How each computed level is rounded before the next level is built.

    ``EXACT`` keeps exact fractions (the slides). ``HALF_UP`` rounds to the nearest integer with
    halves going up (towards +∞: ⌊x + ½⌋). ``FLOOR`` rounds down (⌊x⌋). Level 0 (the texture as
    given) is never rounded.
    """

    EXACT = "exact"
    HALF_UP = "half-up"
    FLOOR = "floor"


class NonPowerOfTwo(StrEnum):
    """What to do with a size that is not a power of two.

    ``ERROR`` raises :class:`~cgtutor.errors.DomainError` (the slides assume n = 2^k).
    ``FLOOR`` follows OpenGL 4.6 §8.14.3: the next size is max(1, ⌊n/2⌋). OpenGL leaves the
    filter to the implementation; this module averages the 2×2 block whose top-left texel is
    ``(2i, 2j)`` and ignores the leftover last row/column of an odd size.
    """

    ERROR = "error"
    FLOOR = "floor"


class MipFilter(StrEnum):
    """Which mip levels a minified lookup reads (OpenGL 4.6 §8.14.3).

    ``NEAREST`` is GL_NEAREST_MIPMAP_NEAREST / GL_LINEAR_MIPMAP_NEAREST (one level);
    ``LINEAR`` is GL_NEAREST_MIPMAP_LINEAR / GL_LINEAR_MIPMAP_LINEAR (two levels, blended).
    """

    NEAREST = "nearest"
    LINEAR = "linear"


_E = TypeVar("_E", bound=StrEnum)


def _enum(cls: type[_E], value: str, name: str) -> _E:
    try:
        return cls(value)
    except ValueError:
        choices = ", ".join(repr(m.value) for m in cls)
        raise DomainError(f"The {name} must be one of {choices}, got {value!r}.") from None


# --- sizes ---------------------------------------------------------------------------------


def _check_size(value: object, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise DomainError(f"The texture {name} must be a whole number of texels, got {value!r}.")
    size = int(value)
    if size < 1:
        raise DomainError(f"The texture {name} must be at least 1 texel, got {size}.")
    return size


def _is_power_of_two(n: int) -> bool:
    return n >= 1 and n & (n - 1) == 0


def _next_size(n: int) -> int:
    return max(1, n // BOX_SPAN)


def _check_npot(width: int, height: int, npot: NonPowerOfTwo) -> None:
    if npot is NonPowerOfTwo.FLOOR:
        return
    bad = [
        f"{name} {n}"
        for name, n in (("width", width), ("height", height))
        if not _is_power_of_two(n)
    ]
    if bad:
        raise DomainError(
            f"The texture size {width}×{height} is not a power of two ({' and '.join(bad)} "
            f"{'is' if len(bad) == 1 else 'are'} not of the form 2^k); "
            f"the slide formula assumes n = 2^k. "
            f"Use npot='floor' for OpenGL's rule max(1, ⌊n/2⌋)."
        )


def level_sizes(
    width: int, height: int | None = None, *, npot: NonPowerOfTwo | str = NonPowerOfTwo.ERROR
) -> list[tuple[int, int]]:
    """Sizes ``(width, height)`` of every mip level, from level 0 down to 1×1.

    Implements docs/conventions.md §6 and OpenGL 4.6 §8.14.3: each level is max(1, ⌊w/2⌋) ×
    max(1, ⌊h/2⌋) of the previous one.

    Parameters
    ----------
    width, height : int
        Size of level 0 in texels (``height`` defaults to ``width``: a square texture).
    npot : NonPowerOfTwo
        ``"error"`` (default) rejects sizes that are not powers of two; ``"floor"`` uses
        OpenGL's floor rule.

    Raises
    ------
    DomainError
        A size below 1, not an integer, or not a power of two under ``npot="error"``.

    Examples
    --------
    >>> level_sizes(5, 3, npot="floor")
    [(5, 3), (2, 1), (1, 1)]
    """
    w = _check_size(width, "width")
    h = w if height is None else _check_size(height, "height")
    _check_npot(w, h, _enum(NonPowerOfTwo, npot, "non-power-of-two policy"))
    sizes = [(w, h)]
    while w > 1 or h > 1:
        w, h = _next_size(w), _next_size(h)
        sizes.append((w, h))
    return sizes


def level_count(
    width: int, height: int | None = None, *, npot: NonPowerOfTwo | str = NonPowerOfTwo.ERROR
) -> int:
    """Number of mip levels of a ``width×height`` texture, level 0 included.

    docs/conventions.md §6: an n×n texture with n = 2^k has k + 1 levels. In general (OpenGL 4.6
    §8.14.3) the count is ⌊log2 max(w, h)⌋ + 1.

    Parameters
    ----------
    width, height : int
        Size of level 0 in texels (``height`` defaults to ``width``).
    npot : NonPowerOfTwo
        ``"error"`` (default) or ``"floor"``, as in :func:`level_sizes`.

    Raises
    ------
    DomainError
        As :func:`level_sizes`.

    Examples
    --------
    >>> level_count(4), level_count(8, 2), level_count(5, 3, npot="floor")
    (3, 4, 3)
    """
    w = _check_size(width, "width")
    h = w if height is None else _check_size(height, "height")
    _check_npot(w, h, _enum(NonPowerOfTwo, npot, "non-power-of-two policy"))
    return max(w, h).bit_length()


def _check_max_level(max_level: int | None, count: int) -> int:
    last = count - 1
    if max_level is None:
        return last
    if isinstance(max_level, bool) or not isinstance(max_level, int | np.integer):
        raise DomainError(f"The largest level wanted must be a whole number, got {max_level!r}.")
    if not 0 <= max_level <= last:
        raise DomainError(
            f"The largest level wanted is {max_level}, but this texture has levels 0 to {last}."
        )
    return int(max_level)


# --- the exact path ------------------------------------------------------------------------


def _to_fraction(value: object, row: int, col: int) -> Fraction:
    if type(value) is Fraction:  # the common cases first: levels built by box_reduce,
        return value
    if type(value) is int:  # and 8-bit channels
        return Fraction(value)
    where = f"Texel [{row}][{col}]"
    if isinstance(value, bool | np.bool_):
        raise DomainError(f"{where} is the truth value {value!r}, not a number.")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, int | np.integer):
        return Fraction(int(value))
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise DomainError(f"{where} is {value!r}; texel values must be finite numbers.")
        return Fraction(value)
    if isinstance(value, float | np.floating):
        if not math.isfinite(value):
            raise DomainError(f"{where} is {value!r}; texel values must be finite numbers.")
        return Fraction(float(value))
    if isinstance(value, Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    raise DomainError(
        f"{where} is {value!r}, which is not a number; texel values must be integers, "
        f"fractions, decimals or finite floats."
    )


def _as_exact_level(channel: object) -> ExactLevel:
    if isinstance(channel, np.ndarray) and channel.ndim != 2:
        raise DomainError(
            f"A channel must be a 2-D grid of texels (rows of columns), got an array of "
            f"{channel.ndim} dimensions; use pyramid_float for batches."
        )
    rows: object = channel.tolist() if isinstance(channel, np.ndarray) else channel
    if not isinstance(rows, Sequence) or isinstance(rows, str | bytes) or len(rows) == 0:
        raise DomainError("A channel must be a non-empty sequence of rows of texel values.")
    out: list[tuple[Fraction, ...]] = []
    width: int | None = None
    for r, row in enumerate(rows):
        if not isinstance(row, Sequence) or isinstance(row, str | bytes) or len(row) == 0:
            raise DomainError(f"Row {r} of the channel is not a non-empty sequence of texels.")
        if width is None:
            width = len(row)
        elif len(row) != width:
            raise DomainError(
                f"Row {r} of the channel has {len(row)} texels but row 0 has {width}; "
                f"every row must have the same length."
            )
        out.append(tuple(_to_fraction(v, r, c) for c, v in enumerate(row)))
    return tuple(out)


def _round(x: Fraction, rounding: Rounding) -> Fraction:
    if rounding is Rounding.HALF_UP:
        return Fraction(math.floor(x + HALF))
    if rounding is Rounding.FLOOR:
        return Fraction(math.floor(x))
    return x


def box_reduce(
    level: object,
    *,
    rounding: Rounding | str = Rounding.EXACT,
    npot: NonPowerOfTwo | str = NonPowerOfTwo.ERROR,
) -> ExactLevel:
    """One box-filter step: the next mip level, exactly.

    Slide formula (docs/conventions.md §6):
    C_d[i,j] = ¼ (C[2i,2j] + C[2i+1,2j] + C[2i,2j+1] + C[2i+1,2j+1]). A dimension of size 1
    stays 1 and the box spans only the other axis (an average of 2). Under ``npot="floor"``
    an odd dimension loses its last row/column (see :class:`NonPowerOfTwo`).

    Parameters
    ----------
    level : sequence of rows, or 2-D array
        Texel values: int, Fraction, Decimal or finite float (floats are taken exactly).
    rounding : Rounding
        Applied to the result (``"exact"``, ``"half-up"`` or ``"floor"``).
    npot : NonPowerOfTwo
        ``"error"`` (default) or ``"floor"``.

    Returns
    -------
    ExactLevel
        The reduced level as tuples of tuples of Fraction.

    Raises
    ------
    DomainError
        A ragged, empty or non-numeric level; a 1×1 level (it is the last one); a size that is
        not a power of two under ``npot="error"``.

    Examples
    --------
    >>> box_reduce([[159, 160], [157, 156]])  # (159 + 160 + 157 + 156) / 4 = 632 / 4
    ((Fraction(158, 1),),)
    """
    rounding = _enum(Rounding, rounding, "rounding policy")
    npot = _enum(NonPowerOfTwo, npot, "non-power-of-two policy")
    lv = _as_exact_level(level)
    h, w = len(lv), len(lv[0])
    if h == 1 and w == 1:
        raise DomainError("A 1×1 level is the last mip level; there is no level below it.")
    _check_npot(w, h, npot)
    sy = BOX_SPAN if h > 1 else 1
    sx = BOX_SPAN if w > 1 else 1
    count = sy * sx
    # The sums in integers over a common denominator (exactly the Fraction sums, and much
    # faster for the large levels of a 256×256 texture).
    den = math.lcm(*{v.denominator for row in lv for v in row})
    scaled = [[v.numerator * (den // v.denominator) for v in row] for row in lv]
    return tuple(
        tuple(
            _round(
                Fraction(
                    sum(scaled[sy * i + a][sx * j + b] for a in range(sy) for b in range(sx)),
                    count * den,
                ),
                rounding,
            )
            for j in range(_next_size(w))
        )
        for i in range(_next_size(h))
    )


def pyramid(
    channel: object,
    *,
    rounding: Rounding | str = Rounding.EXACT,
    npot: NonPowerOfTwo | str = NonPowerOfTwo.ERROR,
    max_level: int | None = None,
) -> list[ExactLevel]:
    """The exact mip pyramid of one channel, level 0 first (docs/conventions.md §6).

    Each level is :func:`box_reduce` of the previous (rounded) level; only levels
    0 … ``max_level`` are computed.

    Parameters
    ----------
    channel : sequence of rows, or 2-D array
        Level 0 (never rounded).
    rounding : Rounding
        Applied to every computed level before the next one is built.
    npot : NonPowerOfTwo
        ``"error"`` (default) or ``"floor"``.
    max_level : int, optional
        Last level wanted (default: down to 1×1).

    Returns
    -------
    list of ExactLevel
        ``max_level + 1`` levels of Fractions.

    Raises
    ------
    DomainError
        Invalid channel or size, or ``max_level`` outside 0 … last level.

    Examples
    --------
    >>> levels = pyramid([[159, 160, 133, 133], [157, 156, 133, 133],
    ...                   [110, 113, 8, 107], [116, 113, 208, 109]])
    >>> [[int(v) for v in row] for row in levels[1]], levels[2]
    ([[158, 133], [113, 108]], ((Fraction(128, 1),),))
    """
    rounding = _enum(Rounding, rounding, "rounding policy")
    npot = _enum(NonPowerOfTwo, npot, "non-power-of-two policy")
    levels = [_as_exact_level(channel)]
    count = level_count(len(levels[0][0]), len(levels[0]), npot=npot)
    for _ in range(_check_max_level(max_level, count)):
        levels.append(box_reduce(levels[-1], rounding=rounding, npot=npot))
    return levels


def integral_levels(channel: object, *, npot: NonPowerOfTwo | str = NonPowerOfTwo.ERROR) -> bool:
    """True iff every exact mip level of ``channel`` (level 0 included) is an integer grid.

    Uses the exact slide formula (docs/conventions.md §6); stops at the first fractional level.

    Parameters
    ----------
    channel : sequence of rows, or 2-D array
        Level 0.
    npot : NonPowerOfTwo
        ``"error"`` (default) or ``"floor"``.

    Raises
    ------
    DomainError
        As :func:`pyramid`.

    Examples
    --------
    >>> integral_levels([[1, 3], [2, 2]]), integral_levels([[1, 2], [2, 2]])
    (True, False)
    """
    npot = _enum(NonPowerOfTwo, npot, "non-power-of-two policy")
    level = _as_exact_level(channel)
    count = level_count(len(level[0]), len(level), npot=npot)
    for d in range(count):
        if d > 0:
            level = box_reduce(level, npot=npot)
        if any(v.denominator != 1 for row in level for v in row):
            return False
    return True


def make_integral_channel(
    rng: random.Random, n: int, low: int = 0, high: int = U8_MAX
) -> tuple[tuple[int, ...], ...]:
    """A random n×n channel (n = 2^k) in [low, high] whose every mip level is an integer.

    Built top-down: the 1×1 level is drawn uniformly from [low, high]; each parent value p is
    split into 4 children in [low, high] with sum 4·p (so their box average is p), drawn one at
    a time from the range that keeps the rest feasible, in a shuffled order. Only ``rng`` is
    used, so a seed gives the same channel on every platform (for exercise generators).

    Parameters
    ----------
    rng : random.Random
        The only source of randomness.
    n : int
        Size, a power of two ≥ 1.
    low, high : int
        Inclusive value range, ``low <= high``.

    Returns
    -------
    tuple of tuples of int
        Rows of the channel.

    Raises
    ------
    DomainError
        ``n`` not a power of two, or ``low > high``.
    TypeError
        ``rng`` is not a :class:`random.Random`.

    Examples
    --------
    >>> import random
    >>> ch = make_integral_channel(random.Random(7), 4)
    >>> integral_levels(ch), all(0 <= v <= 255 for row in ch for v in row)
    (True, True)
    """
    import random  # (only the generators draw: `check` does not load random)

    if not isinstance(rng, random.Random):
        raise TypeError(f"rng must be a random.Random instance, got {type(rng).__name__}.")
    size = _check_size(n, "size n")
    _check_npot(size, size, NonPowerOfTwo.ERROR)
    for name, v in (("low", low), ("high", high)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer):
            raise DomainError(f"The bound {name} must be an integer, got {v!r}.")
    lo, hi = int(low), int(high)
    if lo > hi:
        raise DomainError(f"The range is empty: low = {lo} is greater than high = {hi}.")
    grid = [[rng.randint(lo, hi)]]
    while len(grid) < size:
        m = len(grid)
        child = [[0] * (2 * m) for _ in range(2 * m)]
        for i in range(m):
            for j in range(m):
                cells = [(2 * i + a, 2 * j + b) for a in range(2) for b in range(2)]
                rng.shuffle(cells)
                remaining = 4 * grid[i][j]
                for k, (y, x) in enumerate(cells):
                    rest = len(cells) - k - 1
                    v = rng.randint(max(lo, remaining - rest * hi), min(hi, remaining - rest * lo))
                    child[y][x] = v
                    remaining -= v
        grid = child
    return tuple(tuple(row) for row in grid)


# --- the fast float path -------------------------------------------------------------------


def _as_float_batch(channel: npt.ArrayLike, what: str) -> FloatArray:
    arr = np.asarray(channel)
    if arr.dtype.kind not in "iuf":
        raise DomainError(f"The {what} must hold real numbers, got an array of {arr.dtype}.")
    if arr.ndim < 2 or arr.shape[-1] == 0 or arr.shape[-2] == 0:
        raise DomainError(
            f"The {what} must have shape (..., height, width) with height, width ≥ 1, "
            f"got shape {arr.shape}."
        )
    out = arr.astype(np.float64)
    if not np.all(np.isfinite(out)):
        raise DomainError(f"The {what} contains NaN or infinite texel values.")
    return out


def _reduce_float(a: FloatArray) -> FloatArray:
    h, w = a.shape[-2:]
    sy = BOX_SPAN if h > 1 else 1
    sx = BOX_SPAN if w > 1 else 1
    oh, ow = h // sy, w // sx
    blocks = a[..., : oh * sy, : ow * sx].reshape(a.shape[:-2] + (oh, sy, ow, sx))
    return np.asarray(blocks.mean(axis=(-3, -1)), dtype=np.float64)


def pyramid_float(
    channel: npt.ArrayLike,
    *,
    max_level: int | None = None,
    npot: NonPowerOfTwo | str = NonPowerOfTwo.ERROR,
) -> list[FloatArray]:
    """The mip pyramid in float64, vectorised (reshape and mean), with batch axes.

    Same box filter and size rules as :func:`pyramid` (docs/conventions.md §6, OpenGL 4.6 §8.14.3),
    no rounding. For 8-bit input every level equals the exact pyramid exactly.

    Parameters
    ----------
    channel : array_like, shape (..., height, width)
        Real, finite texel values; leading axes are a batch.
    max_level : int, optional
        Last level wanted (default: down to 1×1); later levels are not computed.
    npot : NonPowerOfTwo
        ``"error"`` (default) or ``"floor"``.

    Returns
    -------
    list of ndarray
        float64 arrays of shape (..., h_d, w_d); level 0 is a copy of the input.

    Raises
    ------
    DomainError
        Non-numeric or non-finite values, fewer than 2 axes, a bad size or ``max_level``.

    Examples
    --------
    >>> [lv.tolist() for lv in pyramid_float([[1, 2], [3, 6]])]
    [[[1.0, 2.0], [3.0, 6.0]], [[3.0]]]
    """
    npot = _enum(NonPowerOfTwo, npot, "non-power-of-two policy")
    arr = _as_float_batch(channel, "channel")
    h, w = arr.shape[-2:]
    last = _check_max_level(max_level, level_count(w, h, npot=npot))
    levels = [arr]
    for _ in range(last):
        levels.append(_reduce_float(levels[-1]))
    return levels


# --- Mesa's 8-bit model --------------------------------------------------------------------


def _mesa_blend(a: npt.NDArray[np.int64], b: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
    return (MESA_BLEND_WEIGHT * a + MESA_BLEND_WEIGHT * b + MESA_BLEND_ROUND) >> MESA_BLEND_SHIFT


def _mesa_reduce(a: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
    h, w = a.shape[-2:]
    if w > 1:  # the two horizontal neighbours in each row of the block
        a = _mesa_blend(a[..., :, 0::2], a[..., :, 1::2])
    if h > 1:  # then the two row results
        a = _mesa_blend(a[..., 0::2, :], a[..., 1::2, :])
    return a


def mesa_u8_pyramid(
    channel: npt.ArrayLike, *, max_level: int | None = None
) -> list[npt.NDArray[np.uint8]]:
    """The 8-bit mip pyramid that Mesa's glGenerateMipmap produced (docs/conventions.md §6).

    blend(a, b) = (128·a + 128·b + 128) >> 8; per 2×2 block, first the two horizontal
    neighbours in each of its two rows, then the two row results; each level is built from the
    previous rounded level. A dimension of size 1 skips its blend (an extrapolation: Mesa was
    measured on square textures only). This is not the slide formula (OpenGL leaves the filter
    to the implementation); answer keys use :func:`pyramid`.

    Parameters
    ----------
    channel : array_like of int, shape (..., height, width)
        Values in 0 … 255 (integer-valued floats are accepted); power-of-two sizes;
        leading axes are a batch.
    max_level : int, optional
        Last level wanted (default: down to 1×1).

    Returns
    -------
    list of ndarray of uint8

    Raises
    ------
    DomainError
        Values outside 0 … 255 or not whole numbers, fewer than 2 axes, a size that is not a
        power of two, or a bad ``max_level``.

    Examples
    --------
    >>> [lv.tolist() for lv in mesa_u8_pyramid([[159, 160], [157, 156]])][1]  # 160, 157 -> 159
    [[159]]
    """
    arr = _as_float_batch(channel, "8-bit channel")
    if np.any(arr != np.floor(arr)) or np.any(arr < 0) or np.any(arr > U8_MAX):
        raise DomainError(
            f"An 8-bit channel must hold whole numbers from 0 to {U8_MAX}; this one does not."
        )
    h, w = arr.shape[-2:]
    last = _check_max_level(max_level, level_count(w, h))
    level = arr.astype(np.int64)
    levels = [level.astype(np.uint8)]
    for _ in range(last):
        level = _mesa_reduce(level)
        levels.append(level.astype(np.uint8))
    return levels


# --- level of detail -----------------------------------------------------------------------


def _real_array(x: npt.ArrayLike, name: str) -> FloatArray:
    arr = np.asarray(x)
    if arr.dtype.kind not in "biuf":
        raise DomainError(f"The {name} must be a real number, got {x!r}.")
    return arr.astype(np.float64)


def _result(x: FloatArray, scalar: bool) -> float | FloatArray:
    return float(x) if scalar else x


def _check_finite(arrs: Sequence[FloatArray], names: str) -> None:
    if not all(np.all(np.isfinite(a)) for a in arrs):
        raise DomainError(f"The {names} must be finite numbers (no NaN or infinity).")


@overload
def scale_factor(dudx: float, dvdx: float, dudy: float, dvdy: float) -> float: ...
@overload
def scale_factor(
    dudx: npt.ArrayLike, dvdx: npt.ArrayLike, dudy: npt.ArrayLike, dvdy: npt.ArrayLike
) -> float | FloatArray: ...
def scale_factor(
    dudx: npt.ArrayLike, dvdx: npt.ArrayLike, dudy: npt.ArrayLike, dvdy: npt.ArrayLike
) -> float | FloatArray:
    """The scale factor ρ of OpenGL 4.6 §8.14.1, from derivatives in texels.

    ρ = max(√((∂u/∂x)² + (∂v/∂x)²), √((∂u/∂y)² + (∂v/∂y)²)), computed with ``hypot`` (no
    overflow or underflow in the squares; docs/conventions.md §8). u, v are in texels (u = w·s).

    Parameters
    ----------
    dudx, dvdx, dudy, dvdy : float or array_like
        Finite derivatives in texels per pixel; arrays broadcast.

    Returns
    -------
    float or ndarray
        ρ ≥ 0 (a float when every input is a scalar).

    Raises
    ------
    DomainError
        A non-finite derivative, or ρ too large for float64 (above about 1.8e308; use
        :func:`texture_lod`, which works in the log domain).

    Examples
    --------
    >>> scale_factor(3.0, 4.0, 0.0, 2.0)  # max(√(9 + 16), √(0 + 4)) = max(5, 2)
    5.0
    """
    raw = (dudx, dvdx, dudy, dvdy)
    scalar = all(np.ndim(x) == 0 for x in raw)
    a, b, c, d = np.broadcast_arrays(*(_real_array(x, "derivative") for x in raw))
    _check_finite((a, b, c, d), "texel derivatives")
    with np.errstate(over="ignore"):
        rho = np.maximum(np.hypot(a, b), np.hypot(c, d))
    if not np.all(np.isfinite(rho)):
        raise DomainError(
            "The scale factor is too large to represent as a float; use texture_lod, "
            "which computes the level of detail without forming it."
        )
    return _result(rho, scalar)


@overload
def scale_factor_st(
    dsdx: float, dtdx: float, dsdy: float, dtdy: float, width: int, height: int
) -> float: ...
@overload
def scale_factor_st(
    dsdx: npt.ArrayLike,
    dtdx: npt.ArrayLike,
    dsdy: npt.ArrayLike,
    dtdy: npt.ArrayLike,
    width: int,
    height: int,
) -> float | FloatArray: ...
def scale_factor_st(
    dsdx: npt.ArrayLike,
    dtdx: npt.ArrayLike,
    dsdy: npt.ArrayLike,
    dtdy: npt.ArrayLike,
    width: int,
    height: int,
) -> float | FloatArray:
    """ρ from derivatives of the texture coordinates s, t (OpenGL 4.6 §8.14.1).

    u = w·s and v = h·t (texel units), then :func:`scale_factor`.

    Parameters
    ----------
    dsdx, dtdx, dsdy, dtdy : float or array_like
        Finite derivatives of s and t per pixel step in x and y.
    width, height : int
        Size of the base level in texels.

    Returns
    -------
    float or ndarray
        ρ ≥ 0.

    Raises
    ------
    DomainError
        As :func:`scale_factor`, or a bad size.

    Examples
    --------
    >>> scale_factor_st(1 / 64, 0.0, 0.0, 1 / 128, 256, 256)  # max(256/64, 256/128)
    4.0
    """
    w = _check_size(width, "width")
    h = _check_size(height, "height")
    scalar = all(np.ndim(x) == 0 for x in (dsdx, dtdx, dsdy, dtdy))
    parts = [_real_array(x, "derivative") for x in (dsdx, dtdx, dsdy, dtdy)]
    _check_finite(parts, "texture-coordinate derivatives")
    with np.errstate(over="ignore"):
        texel = [w * parts[0], h * parts[1], w * parts[2], h * parts[3]]
    if not all(np.all(np.isfinite(t)) for t in texel):
        raise DomainError(
            "The derivatives in texels are too large to represent as floats; use texture_lod."
        )
    rho = scale_factor(*texel)
    return float(rho) if scalar else rho


def _check_lod_params(bias: float, min_lod: float, max_lod: float) -> None:
    for name, v in (("bias", bias), ("min_lod", min_lod), ("max_lod", max_lod)):
        if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating):
            raise DomainError(f"The LOD parameter {name} must be a real number, got {v!r}.")
        if not math.isfinite(v):
            raise DomainError(f"The LOD parameter {name} must be finite, got {v!r}.")
    if min_lod > max_lod:
        raise DomainError(
            f"min_lod = {min_lod} is greater than max_lod = {max_lod}; OpenGL leaves λ "
            f"undefined then."
        )


@overload
def lod(rho: float, *, bias: float = ..., min_lod: float = ..., max_lod: float = ...) -> float: ...
@overload
def lod(
    rho: npt.ArrayLike, *, bias: float = ..., min_lod: float = ..., max_lod: float = ...
) -> float | FloatArray: ...
def lod(
    rho: npt.ArrayLike,
    *,
    bias: float = 0.0,
    min_lod: float = DEFAULT_MIN_LOD,
    max_lod: float = DEFAULT_MAX_LOD,
) -> float | FloatArray:
    """Level of detail λ = clamp(log2 ρ + bias, min_lod, max_lod) (OpenGL 4.6 §8.14.1).

    ρ = 0 gives log2 ρ = −∞, clamped to ``min_lod``: magnification, never NaN. ρ = +∞ is
    clamped to ``max_lod``. The bias is used as given (GL would also clamp it to
    ±MAX_TEXTURE_LOD_BIAS, an implementation constant).

    Parameters
    ----------
    rho : float or array_like
        Scale factor(s) ρ ≥ 0.
    bias : float
        Sum of the texture, unit and shader LOD biases.
    min_lod, max_lod : float
        GL_TEXTURE_MIN_LOD / GL_TEXTURE_MAX_LOD (defaults −1000 and 1000, as in GL).

    Returns
    -------
    float or ndarray
        λ, finite.

    Raises
    ------
    DomainError
        ρ negative or NaN; non-finite parameters; ``min_lod > max_lod``.

    Examples
    --------
    >>> lod(8.0), lod(8.0, bias=-0.5), lod(0.0, min_lod=-2.0)
    (3.0, 2.5, -2.0)
    """
    _check_lod_params(bias, min_lod, max_lod)
    r = _real_array(rho, "scale factor")
    if np.any(np.isnan(r)) or np.any(r < 0):
        raise DomainError("The scale factor ρ must be a number ≥ 0 (it is a length).")
    with np.errstate(divide="ignore"):
        lam_base = np.log2(r)
    lam = np.clip(lam_base + float(bias), float(min_lod), float(max_lod))
    return _result(np.asarray(lam, dtype=np.float64), np.ndim(rho) == 0)


@overload
def texture_lod(
    dudx: float,
    dvdx: float,
    dudy: float,
    dvdy: float,
    *,
    bias: float = ...,
    min_lod: float = ...,
    max_lod: float = ...,
) -> float: ...
@overload
def texture_lod(
    dudx: npt.ArrayLike,
    dvdx: npt.ArrayLike,
    dudy: npt.ArrayLike,
    dvdy: npt.ArrayLike,
    *,
    bias: float = ...,
    min_lod: float = ...,
    max_lod: float = ...,
) -> float | FloatArray: ...
def texture_lod(
    dudx: npt.ArrayLike,
    dvdx: npt.ArrayLike,
    dudy: npt.ArrayLike,
    dvdy: npt.ArrayLike,
    *,
    bias: float = 0.0,
    min_lod: float = DEFAULT_MIN_LOD,
    max_lod: float = DEFAULT_MAX_LOD,
) -> float | FloatArray:
    """λ straight from texel derivatives: ``lod(scale_factor(...))`` without overflow.

    OpenGL 4.6 §8.14.1. The four derivatives are scaled by an exact power of two 2^−e (e the
    binary exponent of the largest magnitude) before ``hypot``, and e is added back to log2, so
    any finite derivatives (zeros, 1e-320, 1e308) give a finite λ, never NaN.

    Parameters
    ----------
    dudx, dvdx, dudy, dvdy : float or array_like
        Finite derivatives in texels per pixel; arrays broadcast.
    bias, min_lod, max_lod : float
        As in :func:`lod`.

    Returns
    -------
    float or ndarray
        λ, finite.

    Raises
    ------
    DomainError
        A non-finite derivative or parameter; ``min_lod > max_lod``.

    Examples
    --------
    >>> texture_lod(3.0, 4.0, 0.0, 2.0)  # ρ = 5, λ = log2 5
    2.321928094887362
    """
    _check_lod_params(bias, min_lod, max_lod)
    raw = (dudx, dvdx, dudy, dvdy)
    scalar = all(np.ndim(x) == 0 for x in raw)
    a, b, c, d = np.broadcast_arrays(*(_real_array(x, "derivative") for x in raw))
    _check_finite((a, b, c, d), "texel derivatives")
    biggest = np.maximum(np.maximum(np.abs(a), np.abs(b)), np.maximum(np.abs(c), np.abs(d)))
    _, e = np.frexp(biggest)
    neg_e = -e
    rho_scaled = np.maximum(
        np.hypot(np.ldexp(a, neg_e), np.ldexp(b, neg_e)),
        np.hypot(np.ldexp(c, neg_e), np.ldexp(d, neg_e)),
    )
    with np.errstate(divide="ignore"):
        lam_base = np.log2(rho_scaled) + e
    lam = np.clip(lam_base + float(bias), float(min_lod), float(max_lod))
    return _result(np.asarray(lam, dtype=np.float64), scalar)


# --- mip level selection -------------------------------------------------------------------


class MipSelection(Record):
    """Which levels a lookup reads, and how they are blended (OpenGL 4.6 §8.14.3).

    The result is ``(1 − weight)·τ[level0] + weight·τ[level1]``. ``magnified`` is True when
    λ ≤ c (= 0): the magnification filter reads the base level only.
    """

    level0: int
    level1: int
    weight: float
    magnified: bool


def select_mip(lam: float, level_count: int, mode: MipFilter | str) -> MipSelection:
    """Select the mip level(s) for a level of detail λ (OpenGL 4.6 §8.14.3).

    With q = level_count − 1 (base level 0):

    * λ ≤ 0: magnified, base level only.
    * ``NEAREST`` (GL_*_MIPMAP_NEAREST): d = 0 if λ ≤ ½; d = ⌈λ + ½⌉ − 1 if ½ < λ ≤ q + ½;
      else d = q (so λ = 1.5 selects level 1: halves round down).
    * ``LINEAR`` (GL_*_MIPMAP_LINEAR): d1 = ⌊λ⌋, d2 = d1 + 1, weight frac(λ) when λ < q;
      d1 = d2 = q (weight 0) when λ ≥ q.

    The same rule is given by the GLSL 4.60 textureQueryLod pseudo-code
    (``ceil(computedLod + 0.5) - 1.0`` for *_MIPMAP_NEAREST).

    Parameters
    ----------
    lam : float
        λ from :func:`lod` (−∞ and +∞ are accepted).
    level_count : int
        Number of levels (≥ 1), e.g. from :func:`level_count`.
    mode : MipFilter
        ``"nearest"`` or ``"linear"``.

    Returns
    -------
    MipSelection

    Raises
    ------
    DomainError
        λ is NaN or not a number; level_count < 1.

    Examples
    --------
    >>> select_mip(1.25, 3, "linear")
    MipSelection(level0=1, level1=2, weight=0.25, magnified=False)
    >>> select_mip(1.5, 3, "nearest")  # ⌈1.5 + ½⌉ − 1 = 1
    MipSelection(level0=1, level1=1, weight=0.0, magnified=False)
    """
    mode = _enum(MipFilter, mode, "mip filter")
    count = _check_size(level_count, "level count")
    if isinstance(lam, bool) or not isinstance(lam, int | float | np.integer | np.floating):
        raise DomainError(f"The level of detail λ must be a real number, got {lam!r}.")
    x = float(lam)
    if math.isnan(x):
        raise DomainError("The level of detail λ is NaN; it must be a number.")
    q = count - 1
    if x <= MAGNIFICATION_THRESHOLD:
        return MipSelection(0, 0, 0.0, True)
    if mode is MipFilter.NEAREST:
        if x <= NEAREST_MIPMAP_THRESHOLD:
            d = 0
        elif x <= q + NEAREST_MIPMAP_THRESHOLD:
            d = math.ceil(x + NEAREST_MIPMAP_THRESHOLD) - 1
        else:
            d = q
        return MipSelection(d, d, 0.0, False)
    if x >= q:
        return MipSelection(q, q, 0.0, False)
    d1 = math.floor(x)
    return MipSelection(d1, d1 + 1, x - d1, False)
