"""Local illumination: the Phong model with ambient, diffuse and specular terms.

Implements docs/conventions.md §1 (the lecture slides' Phong model: coloured lights as
component-wise products ⊙, n light sources, Phong and Blinn-Phong highlights) with the
floating-point rules of docs/conventions.md §8 (scale-safe normalisation, cosines clamped to [−1,
1], powers as
``max(0, x) ** m``).

Conventions are named parameters:

* :class:`Backface` -- whether a light behind the surface (N·L ≤ 0) may still give a highlight.
  The default, :attr:`Backface.OPENGL`, follows OpenGL 2.1 §2.14.1 (the specular term is
  multiplied by f = 0 when N·L ≤ 0); :attr:`Backface.SLIDES` asks only R·E > 0 (resp. N·H > 0),
  as the slides state it.
* :class:`SpecularModel` -- Phong's (R·E)^m or Blinn-Phong's (N·H)^m.

Results are luminances written as RGB colours; they may exceed 1 and are never clamped here
(clamp only for display). Only numpy and the standard library are imported; the exact twins
of these functions live in :mod:`cgtutor.math.exact`.
"""

from __future__ import annotations

import math
import numbers
from enum import StrEnum
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cgtutor.errors import DomainError, ZeroVectorError
from cgtutor.records import Record, replace

__all__ = [
    "COLOR_LIMIT",
    "COORDINATE_LIMIT",
    "FACING_TOLERANCE",
    "OPPOSITE_TOLERANCE",
    "PAIR_CHUNK",
    "UNIT_TOLERANCE",
    "Backface",
    "PhongTerms",
    "SpecularModel",
    "ambient",
    "backface_conventions_differ",
    "diffuse",
    "dot",
    "half_vector",
    "normalize",
    "phong",
    "phong_reference_float",
    "phong_terms",
    "reflect",
    "specular",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: float64 machine epsilon (2**-52).
EPS: float = float(np.finfo(np.float64).eps)

#: A cosine N·L at most this counts as facing away (grazing light: no diffuse term and, under
#: OPENGL, no highlight). Normalising N and L leaves a few ulps of rounding, so an exactly
#: grazing light (N·L = 0, common in integer scenes) must not flip to "facing" by rounding.
#: The same bound applies to the specular cosine when m = 0 (the only exponent for which the
#: factor jumps at 0).
FACING_TOLERANCE: float = 8.0 * EPS

#: A direction passed to :func:`reflect`, :func:`half_vector`, :func:`diffuse` or
#: :func:`specular` must have length 1 within this relative tolerance (float32-rounded unit
#: vectors pass; a forgotten normalisation does not).
UNIT_TOLERANCE: float = 1e-6

#: L + E counts as exactly opposite (no half vector, no highlight) when every component of
#: L + E is within this bound of 0. Normalising L and E leaves a few ulps of rounding, so an
#: exactly opposite scene rarely sums to an exact 0.0; 8 eps is far below any real half vector
#: of two unit vectors that float64 can represent with any accuracy (its direction error is
#: about eps / |L + E|).
OPPOSITE_TOLERANCE: float = 8.0 * EPS

#: Positions (points, eye, lights) must satisfy |coordinate| <= this bound, so that
#: differences and dot products of positions cannot overflow.
COORDINATE_LIMIT: float = 1e300

#: Colours and reflection coefficients must lie in [0, COLOR_LIMIT] so that products and sums
#: over any realistic number of lights stay finite (luminances may exceed 1).
COLOR_LIMIT: float = 1e100

#: :func:`phong` works through the (point, light) pairs in blocks of about this many pairs,
#: so that its temporaries stay in the CPU cache. The block size does not change any result.
PAIR_CHUNK: int = 1 << 16

#: Facing test N·(light − x) > 0: a product-sum computed by matrix multiplication decides the
#: sign when it exceeds this many eps times the size of the operands; otherwise the direct
#: formula decides. Either way the decision equals the direct formula's (see ``_front``).
FRONT_CERTAINTY_FACTOR: float = 16.0

#: Absolute part of the facing-test bound (covers underflow of products of tiny coordinates).
FRONT_ABSOLUTE_FLOOR: float = 1e-290


class Backface(StrEnum):
    """Which specular condition applies when the light is behind the surface (N·L ≤ 0).

    docs/conventions.md §1: the slides state only R·E > 0; OpenGL 2.1 §2.14.1 multiplies the
    specular term by f = 0 when N·L ≤ 0. The two differ only when N·L ≤ 0 and the specular
    cosine is positive (see :func:`backface_conventions_differ`).
    """

    #: f = 0 when N·L ≤ 0 (OpenGL 2.1 §2.14.1). The default.
    OPENGL = "opengl"
    #: The specular term only requires R·E > 0 (Phong) resp. N·H > 0 (Blinn-Phong).
    SLIDES = "slides"


class SpecularModel(StrEnum):
    """The highlight model (docs/conventions.md §1)."""

    #: (R·E)^m with R = 2(N·L)N − L.
    PHONG = "phong"
    #: (N·H)^m with H = normalize(L + E). Exponent ≈ 4m resembles Phong's m only for small
    #: angles: an approximation, never an identity.
    BLINN = "blinn-phong"


# --------------------------------------------------------------------------------------------
# Validation helpers
# --------------------------------------------------------------------------------------------


def _as_float_array(value: ArrayLike, name: str) -> FloatArray:
    """Convert numbers (never text) to a float64 array, or raise DomainError."""
    if isinstance(value, str | bytes):
        raise DomainError(f"{name} must be numbers, not the text {value!r}.")
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as err:
        raise DomainError(f"{name} must be an array of numbers ({err}).") from None
    if arr.dtype.kind == "O":
        for item in arr.flat:
            if isinstance(item, bool) or not isinstance(item, numbers.Real):
                raise DomainError(f"{name} must contain only numbers; found {item!r}.")
    elif arr.dtype.kind not in "iuf":
        raise DomainError(f"{name} must contain only numbers; got values of type {arr.dtype}.")
    return np.asarray(arr, dtype=np.float64)


def _index_text(index: tuple[Any, ...]) -> str:
    return "(" + ", ".join(str(int(i)) for i in index) + ("," if len(index) == 1 else "") + ")"


def _vector_text(v: FloatArray) -> str:
    return "(" + ", ".join(f"{float(c):g}" for c in v) + ")"


def _as_vectors(value: ArrayLike, name: str, *, limit: float | None = None) -> FloatArray:
    """Finite float64 array with 3 components in the last axis (|coordinate| <= limit)."""
    arr = _as_float_array(value, name)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise DomainError(
            f"{name} must have 3 components (x, y, z) in its last axis; got shape {arr.shape}."
        )
    finite = np.isfinite(arr)
    ok = bool(finite.all()) and (limit is None or not bool((np.abs(arr) > limit).any()))
    if not ok:
        bad_c = ~finite
        if limit is not None:
            bad_c |= np.abs(np.where(finite, arr, 0.0)) > limit
        where = tuple(int(i) for i in np.argwhere(bad_c.any(axis=-1))[0])
        at = f" at index {_index_text(where)}" if arr.ndim > 1 else ""
        bound = f" of size at most {limit:g}" if limit is not None else ""
        raise DomainError(
            f"{name}{at} is {_vector_text(arr[where])}; its components must be finite "
            f"numbers{bound}."
        )
    return arr


def _as_rgb(value: ArrayLike, name: str) -> FloatArray:
    """Finite, non-negative RGB triples (last axis 3) not above COLOR_LIMIT."""
    arr = _as_float_array(value, name)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise DomainError(f"{name} must be an RGB triple (3 components); got shape {arr.shape}.")
    ok = np.isfinite(arr) & (arr >= 0.0) & (arr <= COLOR_LIMIT)
    if not ok.all():
        bad = tuple(int(i) for i in np.argwhere(~ok)[0])
        raise DomainError(
            f"{name} has the component {float(arr[bad]):g}; RGB values must be finite numbers "
            f"between 0 and {COLOR_LIMIT:g}."
        )
    return arr


def _check_shininess(m: Any) -> float:
    """The specular exponent as a float >= 0, or DomainError."""
    if isinstance(m, bool) or not isinstance(m, numbers.Real):
        raise DomainError(f"The shininess exponent m must be a number; got {m!r}.")
    value = float(m)
    if not math.isfinite(value) or value < 0.0:
        raise DomainError(f"The shininess exponent m must be a finite number >= 0; got {value:g}.")
    return value


def _lengths(a: FloatArray) -> FloatArray:
    """Scale-safe Euclidean lengths over the last axis (0 for zero vectors)."""
    s = np.max(np.abs(a), axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        w = a / np.where(s > 0, s, 1.0)
        n = np.sqrt(np.sum(w * w, axis=-1, keepdims=True))
    return np.asarray((s * n)[..., 0], dtype=np.float64)


def _as_unit(value: ArrayLike, name: str) -> FloatArray:
    """Finite vectors (last axis 3) of length 1 within UNIT_TOLERANCE."""
    arr = _as_vectors(value, name)
    length = _lengths(arr)
    bad = np.abs(length - 1.0) > UNIT_TOLERANCE
    if bad.any():
        where = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        at = f" at index {_index_text(where)}" if arr.ndim > 1 else ""
        raise DomainError(
            f"{name}{at} must be a unit vector, but {_vector_text(arr[where])} has length "
            f"{float(length[where]):.6g}; normalise it first (cgtutor.math.lighting.normalize)."
        )
    return arr


def _normalize(a: FloatArray, what: str) -> FloatArray:
    """Scale-safe normalisation over the last axis; ZeroVectorError names ``what``.

    Divides by the power of two 2^k with s/2 < 2^k <= s, s the largest |component| (exact:
    only the exponent changes), then by the norm of the scaled vector (which lies in
    [1, 2 sqrt(n)], so it neither overflows nor underflows).
    """
    if a.ndim == 0 or a.shape[-1] == 0:
        raise ZeroVectorError(f"Cannot normalise {what}: it has no components.")
    s = np.max(np.abs(a), axis=-1, keepdims=True)
    bad = ~(np.isfinite(s[..., 0]) & (s[..., 0] > 0.0))
    if bad.any():
        where = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        at = f" at index {_index_text(where)}" if a.ndim > 1 else ""
        vec = _vector_text(a[where])
        if np.isfinite(a[where]).all():
            reason = "it is the zero vector, which has no direction"
        else:
            reason = "its components must be finite numbers"
        raise ZeroVectorError(f"Cannot normalise {what}{at} {vec}: {reason}.")
    if a.shape[-1] == 3:  # column form: faster for many short vectors, same arithmetic
        x, y, z = _unit3(a[..., 0], a[..., 1], a[..., 2])
        return np.stack([x, y, z], axis=-1)
    w = a / _pow2_below(s)
    return np.asarray(w / np.sqrt(np.sum(w * w, axis=-1, keepdims=True)), dtype=np.float64)


def _pow2_below(s: FloatArray) -> FloatArray:
    """The power of two 2^k with s/2 < 2^k <= s, for finite s > 0 (subnormal s included)."""
    _, e = np.frexp(s)  # s = f * 2^e with 0.5 <= f < 1
    return np.asarray(np.ldexp(1.0, e - 1), dtype=np.float64)


def _unit3(
    x: FloatArray,
    y: FloatArray,
    z: FloatArray,
    *,
    opposite_tolerance: float | None = None,
    s: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Scale-safe normalisation of vectors given as component arrays (same algorithm as
    :func:`normalize`). With ``opposite_tolerance``, vectors whose largest |component| is at
    most that bound become the zero vector instead (used for L + E). ``s`` may pass the
    largest |component| if already known."""
    if s is None:
        s = np.maximum(np.maximum(np.abs(x), np.abs(y)), np.abs(z))
    scale = _pow2_below(s)  # dividing by a power of two is exact
    if opposite_tolerance is not None:
        zero = s <= opposite_tolerance
        if zero.any():
            scale = np.where(zero, np.inf, scale)  # x / inf = 0: the zero vector
    x = x / scale
    y = y / scale
    z = z / scale
    n = np.sqrt(x * x + y * y + z * z)
    if opposite_tolerance is not None:
        n = np.where(n > 0.0, n, 1.0)  # 0 / 1 = 0, never 0 / 0
    return x / n, y / n, z / n


def _length3(x: FloatArray, y: FloatArray, z: FloatArray) -> FloatArray:
    """Scale-safe Euclidean length of vectors given as component arrays."""
    s = np.maximum(np.maximum(np.abs(x), np.abs(y)), np.abs(z))
    t = np.where(s > 0.0, s, 1.0)
    x, y, z = x / t, y / t, z / t
    return np.asarray(s * np.sqrt(x * x + y * y + z * z), dtype=np.float64)


def _at_point(k: int, lead: tuple[int, ...]) -> str:
    """ " at index (i, j)" for flat point index k of an array of points, "" for one point."""
    return f" at index {_index_text(np.unravel_index(k, lead))}" if lead else ""


def _unit_columns(T: FloatArray, lead: tuple[int, ...], what: str) -> FloatArray:
    """Normalise the columns of a (3, P) array (scale-safe); ZeroVectorError names the point.

    ``what`` is "the normal" or "eye" (for eye − point, whose zero means the eye sits on the
    point).
    """
    s = np.maximum(np.maximum(np.abs(T[0]), np.abs(T[1])), np.abs(T[2]))
    bad = ~(s > 0.0) | (s == np.inf)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        where = _at_point(k, lead)
        if what == "eye":
            raise ZeroVectorError(
                f"The eye coincides with the point{where}: the direction to the eye is undefined."
            )
        raise ZeroVectorError(
            f"Cannot normalise {what}{where} {_vector_text(T[:, k])}: it is the zero vector, "
            f"which has no direction."
        )
    return np.stack(_unit3(T[0], T[1], T[2], s=s))


def _power(x: FloatArray, m: float) -> FloatArray:
    """x ** m for clamped cosines x > FACING_TOLERANCE, else 0 (for m = 0: 1 or 0).

    A cosine within rounding of 0 counts as 0 for every m, as for N·L: an exactly grazing
    highlight (R·E = 0 in exact arithmetic, ~1e-16 in float) gives no highlight rather than
    rounding noise, and the two back-face conventions agree wherever
    :func:`backface_conventions_differ` says they do.
    """
    if m == 0.0:
        return np.asarray(x > FACING_TOLERANCE, dtype=np.float64)
    with np.errstate(under="ignore"):
        return np.asarray(np.power(np.where(x > FACING_TOLERANCE, x, 0.0), m), dtype=np.float64)


# --------------------------------------------------------------------------------------------
# Vector helpers
# --------------------------------------------------------------------------------------------


def normalize(v: ArrayLike, axis: int = -1) -> FloatArray:
    """Scale a vector (or each vector of an array) to length 1, without overflow or underflow.

    docs/conventions.md §8: ``numpy.linalg.norm`` squares without scaling (1e200 → inf, 1e-200 → 0).
    This divides by the largest |component| first (rounded down to a power of two, so the
    division is exact) and then by the norm of the scaled vector, so components of 1e200,
    1e-200 or 5e-324 normalise to within 2 ulp.

    Parameters
    ----------
    v : array_like, shape (..., n, ...)
        Finite vectors; ``axis`` holds the components. Leading axes broadcast.
    axis : int
        The axis of the components (default: the last).

    Returns
    -------
    ndarray of float64, same shape as ``v``
        Unit vectors.

    Raises
    ------
    ZeroVectorError
        For a zero vector or one with a non-finite component (for arrays, the message names
        the index of the first such vector).

    Examples
    --------
    >>> normalize([3, 0, 4]).tolist()
    [0.6, 0.0, 0.8]
    >>> normalize([3e200, 0, 4e200]).round(15).tolist()  # np.linalg.norm would overflow
    [0.6, 0.0, 0.8]
    >>> normalize([[5e-324, 0, 0], [0, 3e-200, -4e-200]]).round(15).tolist()
    [[1.0, 0.0, 0.0], [0.0, 0.6, -0.8]]
    """
    a = _as_float_array(v, "The vector")
    if a.ndim == 0:
        raise ZeroVectorError("Cannot normalise a single number: a vector needs components.")
    moved = np.moveaxis(a, axis, -1)
    return np.moveaxis(_normalize(moved, "the vector"), -1, axis)


def dot(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Dot product over the last axis, broadcasting over the leading axes.

    Parameters
    ----------
    a, b : array_like, shape (..., n)
        Finite vectors of the same length n.

    Returns
    -------
    ndarray of float64, shape (...)
        Σ_i a_i b_i (a 0-d array for two single vectors). Not clamped.

    Examples
    --------
    >>> float(dot([1, 2, 3], [4, 5, 6]))
    32.0
    """
    A = _as_float_array(a, "The first vector")
    B = _as_float_array(b, "The second vector")
    if A.ndim == 0 or B.ndim == 0 or A.shape[-1] != B.shape[-1]:
        raise DomainError(
            f"A dot product needs two vectors of the same length; got shapes {A.shape} and "
            f"{B.shape}."
        )
    if not (np.isfinite(A).all() and np.isfinite(B).all()):
        raise DomainError("A dot product needs finite components; found inf or nan.")
    return np.asarray(np.sum(A * B, axis=-1), dtype=np.float64)


def _cos(N: FloatArray, L: FloatArray) -> FloatArray:
    """Clamped cosine between unit vectors (docs/conventions.md §8)."""
    return np.asarray(np.clip(np.sum(N * L, axis=-1), -1.0, 1.0), dtype=np.float64)


def reflect(N: ArrayLike, L: ArrayLike) -> FloatArray:
    """Mirror the light direction L about the normal N: R = 2(N·L)N − L.

    Slides "Phong model, specular term"; docs/conventions.md §1. N·L is clamped to [−1, 1]
    (docs/conventions.md §8). The result is a unit vector (to within rounding) pointing away from
    the surface when N·L > 0.

    Parameters
    ----------
    N, L : array_like, shape (..., 3)
        Unit vectors (length 1 within :data:`UNIT_TOLERANCE`); they broadcast.

    Returns
    -------
    ndarray of float64, shape (..., 3)

    Raises
    ------
    DomainError
        If N or L is not a unit vector (normalise first: it is not done here).

    Examples
    --------
    >>> reflect([0, 0, 1], [0.6, 0, 0.8]).round(12).tolist()
    [-0.6, 0.0, 0.8]
    """
    Nu = _as_unit(N, "The normal N")
    Lu = _as_unit(L, "The light direction L")
    c = _cos(Nu, Lu)[..., None]
    return np.asarray(2.0 * c * Nu - Lu, dtype=np.float64)


def half_vector(L: ArrayLike, E: ArrayLike) -> FloatArray:
    """Blinn's half vector H = normalize(L + E).

    Slides "Blinn-Phong"; docs/conventions.md §1. Where L + E = 0 (light exactly opposite the eye)
    H is undefined: the result is the zero vector, which means **no highlight** (N·H = 0),
    never NaN. "Exactly opposite" includes sums within :data:`OPPOSITE_TOLERANCE` of zero
    (rounding left by normalising L and E).

    Parameters
    ----------
    L, E : array_like, shape (..., 3)
        Unit vectors towards the light and towards the eye; they broadcast.

    Returns
    -------
    ndarray of float64, shape (..., 3)
        Unit vectors, or (0, 0, 0) where L and E are opposite.

    Raises
    ------
    DomainError
        If L or E is not a unit vector.

    Examples
    --------
    >>> half_vector([1, 0, 0], [0, 1, 0]).round(12).tolist()
    [0.707106781187, 0.707106781187, 0.0]
    >>> half_vector([0, 0, 1], [0, 0, -1]).tolist()
    [0.0, 0.0, 0.0]
    """
    Lu = _as_unit(L, "The light direction L")
    Eu = _as_unit(E, "The eye direction E")
    S = np.asarray(Lu + Eu, dtype=np.float64)
    x, y, z = _unit3(S[..., 0], S[..., 1], S[..., 2], opposite_tolerance=OPPOSITE_TOLERANCE)
    return np.stack([x, y, z], axis=-1)


# --------------------------------------------------------------------------------------------
# The three terms, for given unit vectors
# --------------------------------------------------------------------------------------------


def ambient(r_a: ArrayLike, L_a: ArrayLike) -> FloatArray:
    """Ambient term L_amb = r_a ⊙ L_a (docs/conventions.md §1; independent of the light sources).

    Parameters
    ----------
    r_a, L_a : array_like, shape (..., 3)
        Ambient reflection coefficients and ambient light, RGB in [0, COLOR_LIMIT].

    Returns
    -------
    ndarray of float64, shape (..., 3)
        The component-wise product (not clamped).

    Examples
    --------
    >>> ambient([1, 2, 3], [2, 3, 1]).tolist()
    [2.0, 6.0, 3.0]
    """
    return np.asarray(_as_rgb(r_a, "r_a") * _as_rgb(L_a, "L_a"), dtype=np.float64)


def diffuse(N: ArrayLike, L: ArrayLike, r_d: ArrayLike, L_d: ArrayLike) -> FloatArray:
    """Diffuse (Lambert) term L_diff = r_d ⊙ L_d · max(N·L, 0).

    Slides "Phong model, diffuse term"; docs/conventions.md §1 (zero when N·L ≤ 0). The cosine is
    clamped to [−1, 1] first (docs/conventions.md §8); N·L ≤ :data:`FACING_TOLERANCE` counts as 0
    (grazing: rounding must not turn an exact 0 into "facing").

    Parameters
    ----------
    N, L : array_like, shape (..., 3)
        Unit normal and unit direction towards the light (not normalised here).
    r_d, L_d : array_like, shape (..., 3)
        Diffuse reflection coefficients and the light's diffuse colour (RGB).

    Returns
    -------
    ndarray of float64, shape (..., 3)
        ``(r_d ⊙ L_d) · max(N·L, 0)``; all arguments broadcast.

    Raises
    ------
    DomainError
        For non-unit N or L, or RGB values outside [0, COLOR_LIMIT].

    Examples
    --------
    >>> diffuse([0, 0, 1], [0.6, 0, 0.8], [0.5, 1, 0], [1, 1, 1]).round(12).tolist()
    [0.4, 0.8, 0.0]
    """
    Nu = _as_unit(N, "The normal N")
    Lu = _as_unit(L, "The light direction L")
    c = _cos(Nu, Lu)
    k = np.where(c > FACING_TOLERANCE, c, 0.0)[..., None]
    return np.asarray((_as_rgb(r_d, "r_d") * _as_rgb(L_d, "L_d")) * k, dtype=np.float64)


def specular(
    N: ArrayLike,
    L: ArrayLike,
    E: ArrayLike,
    r_s: ArrayLike,
    L_s: ArrayLike,
    m: float,
    *,
    model: SpecularModel = SpecularModel.PHONG,
    backface: Backface = Backface.OPENGL,
) -> FloatArray:
    """Specular term r_s ⊙ L_s · (R·E)^m (Phong) or r_s ⊙ L_s · (N·H)^m (Blinn-Phong).

    Slides "Phong model, specular term" and "Blinn-Phong"; docs/conventions.md §1, §7. The cosine
    x = R·E resp. N·H is clamped to [−1, 1] and the power is ``max(0, x) ** m``: zero when
    x ≤ 0 (for m = 0: x ≤ :data:`FACING_TOLERANCE`), never complex or NaN. Under
    :attr:`Backface.OPENGL` (default) the term is also zero when N·L ≤ FACING_TOLERANCE
    (OpenGL 2.1 §2.14.1); :attr:`Backface.SLIDES` omits that
    condition. Opposite L and E give no Blinn-Phong highlight (see :func:`half_vector`).

    Parameters
    ----------
    N, L, E : array_like, shape (..., 3)
        Unit normal, unit direction to the light, unit direction to the eye.
    r_s, L_s : array_like, shape (..., 3)
        Specular reflection coefficients and the light's specular colour (RGB).
    m : float
        Shininess exponent, m >= 0 (large m such as 1e4 is fine).
    model : SpecularModel
        :attr:`SpecularModel.PHONG` (default) or :attr:`SpecularModel.BLINN`.
    backface : Backface
        :attr:`Backface.OPENGL` (default) or :attr:`Backface.SLIDES`.

    Returns
    -------
    ndarray of float64, shape (..., 3)

    Raises
    ------
    DomainError
        For non-unit directions, bad RGB values, or m < 0.

    Examples
    --------
    >>> # R = (-0.6, 0, 0.8) = E, so (R·E)^m = 1
    >>> specular([0, 0, 1], [0.6, 0, 0.8], [-0.6, 0, 0.8], [1, 1, 1], [1, 0.5, 0], 10).tolist()
    [1.0, 0.5, 0.0]
    """
    mm = _check_shininess(m)
    model = SpecularModel(model)
    backface = Backface(backface)
    Nu = _as_unit(N, "The normal N")
    Lu = _as_unit(L, "The light direction L")
    Eu = _as_unit(E, "The eye direction E")
    color = _as_rgb(r_s, "r_s") * _as_rgb(L_s, "L_s")
    n_dot_l = _cos(Nu, Lu)
    if model is SpecularModel.PHONG:
        R = 2.0 * n_dot_l[..., None] * Nu - Lu
        x = _cos(R, Eu)
    else:
        x = _cos(Nu, half_vector(Lu, Eu))
    s = _power(np.array(x, dtype=np.float64, order="C"), mm)  # contiguous copy
    if backface is Backface.OPENGL:
        s = np.where(n_dot_l > FACING_TOLERANCE, s, 0.0)
    return np.asarray(color * s[..., None], dtype=np.float64)


# --------------------------------------------------------------------------------------------
# Full Phong over many points and lights
# --------------------------------------------------------------------------------------------


class PhongTerms(Record):
    """The Phong model's terms for every point (read-only arrays).

    ``total = ambient + Σ_j (diffuse[..., j, :] + specular[..., j, :])``, summed light by
    light from j = 0 (exactly the value :func:`phong` returns).
    """

    #: r_a ⊙ L_a, shape (..., 3).
    ambient: FloatArray
    #: r_d ⊙ L_d,j · max(N·L_j, 0), shape (..., J, 3).
    diffuse: FloatArray
    #: r_s ⊙ L_s,j · spec_j, shape (..., J, 3).
    specular: FloatArray
    #: L_Phong, shape (..., 3).
    total: FloatArray
    #: The highlight model used.
    model: SpecularModel
    #: The back-face convention used.
    backface: Backface


class _Scene(Record):
    """Validated, flattened inputs of :func:`phong` in component-major layout."""

    lead: tuple[int, ...]
    P: int
    J: int
    XT: FloatArray  # (3, P) points
    NT: FloatArray  # (3, P) unit normals
    ET: FloatArray  # (3, P) unit directions to the eye
    lights: FloatArray  # (J, 3)
    light_l1_max: float
    cdJ: FloatArray  # (J, 3, Pm) r_d ⊙ L_d,j, Pm = 1 or P
    csJ: FloatArray  # (J, 3, Pm) r_s ⊙ L_s,j
    ambT: FloatArray  # (3, Pm) r_a ⊙ L_a
    m: float
    model: SpecularModel
    backface: Backface


def _material(value: ArrayLike, name: str) -> FloatArray:
    return _as_rgb(value, name)


def _prepare(
    points: ArrayLike,
    normals: ArrayLike,
    eye: ArrayLike,
    light_positions: ArrayLike,
    light_colors: ArrayLike,
    r_a: ArrayLike,
    r_d: ArrayLike,
    r_s: ArrayLike,
    m: float,
    ambient_light: ArrayLike,
    light_specular: ArrayLike | None,
    model: SpecularModel,
    backface: Backface,
) -> _Scene:
    mm = _check_shininess(m)
    model = SpecularModel(model)
    backface = Backface(backface)
    X = _as_vectors(points, "points", limit=COORDINATE_LIMIT)
    Nin = _as_vectors(normals, "normals")
    eye_a = _as_vectors(eye, "eye", limit=COORDINATE_LIMIT)
    lights = _as_vectors(light_positions, "light_positions", limit=COORDINATE_LIMIT)
    if lights.ndim > 2:
        raise DomainError(
            f"light_positions must be one position (3,) or a list of them (J, 3); got shape "
            f"{lights.shape}."
        )
    lights = lights.reshape(-1, 3)
    J = lights.shape[0]
    if J == 0:
        raise DomainError("light_positions must name at least one light.")
    Ld = _as_rgb(light_colors, "light_colors")
    Ls = Ld if light_specular is None else _as_rgb(light_specular, "light_specular")
    for arr, name in ((Ld, "light_colors"), (Ls, "light_specular")):
        if arr.ndim > 2 or (arr.ndim == 2 and arr.shape[0] not in (1, J)):
            raise DomainError(
                f"{name} must be one RGB colour (3,) or one per light ({J}, 3); got shape "
                f"{arr.shape}."
            )
    Ld = np.broadcast_to(Ld.reshape(-1, 3), (J, 3))
    Ls = np.broadcast_to(Ls.reshape(-1, 3), (J, 3))
    ra = _material(r_a, "r_a")
    rd = _material(r_d, "r_d")
    rs = _material(r_s, "r_s")
    La = _as_rgb(ambient_light, "ambient_light")
    if La.shape != (3,):
        raise DomainError(f"ambient_light must be one RGB colour (3,); got shape {La.shape}.")
    try:
        lead = np.broadcast_shapes(
            X.shape[:-1], Nin.shape[:-1], eye_a.shape[:-1], ra.shape[:-1], rd.shape[:-1],
            rs.shape[:-1],
        )  # fmt: skip
    except ValueError:
        raise DomainError(
            f"points {X.shape}, normals {Nin.shape}, eye {eye_a.shape} and the materials "
            f"r_a {ra.shape}, r_d {rd.shape}, r_s {rs.shape} do not broadcast together."
        ) from None
    P = math.prod(lead)

    def flat_t(a: FloatArray) -> FloatArray:
        """(3, P) component-major view or copy of a (..., 3) array broadcast to lead."""
        if a.ndim == 1:
            return np.broadcast_to(a[:, None], (3, P))
        if a.shape[:-1] == tuple(lead):
            return np.ascontiguousarray(a.reshape(P, 3).T)
        return np.ascontiguousarray(np.broadcast_to(a, (*lead, 3)).reshape(P, 3).T)

    def flat_material(a: FloatArray) -> FloatArray:
        if a.ndim == 1 or a.shape[:-1] == (1,) * (a.ndim - 1):
            return a.reshape(1, 3)
        return np.broadcast_to(a, (*lead, 3)).reshape(P, 3)

    XT = np.ascontiguousarray(flat_t(X))
    NT = _unit_columns(flat_t(Nin), lead, "the normal")
    if eye_a.ndim == 1:
        EvT = eye_a[:, None] - XT
    else:
        EvT = flat_t(eye_a) - XT
    ET = _unit_columns(EvT, lead, "eye")
    rdf, rsf, raf = flat_material(rd), flat_material(rs), flat_material(ra)
    cd = rdf[None, :, :] * Ld[:, None, :]  # (J, Pm, 3): r_d ⊙ L_d,j
    cs = rsf[None, :, :] * Ls[:, None, :]
    amb = raf * La  # (Pm, 3)
    return _Scene(
        lead=tuple(lead),
        P=P,
        J=J,
        XT=XT,
        NT=NT,
        ET=ET,
        lights=np.ascontiguousarray(lights),
        light_l1_max=float(np.max(np.sum(np.abs(lights), axis=-1))),
        cdJ=np.ascontiguousarray(cd.transpose(0, 2, 1)),
        csJ=np.ascontiguousarray(cs.transpose(0, 2, 1)),
        ambT=np.ascontiguousarray(amb.T),
        m=mm,
        model=model,
        backface=backface,
    )


def _lights_maybe_facing(sc: _Scene) -> BoolArray:
    """Lights that may face some point, shape (J,): stage 1 of :func:`_front` over all points.

    A light outside it is proven (by the same bound as :func:`_front`) to face away from
    every point, so its diffuse term is 0 everywhere (and, under Backface.OPENGL, its
    specular term too).
    """
    XT, NT = sc.XT, sc.NT
    n_dot_x = NT[0] * XT[0] + NT[1] * XT[1] + NT[2] * XT[2]
    x_l1_max = float(np.max(np.abs(XT[0]) + np.abs(XT[1]) + np.abs(XT[2])))
    bound = FRONT_CERTAINTY_FACTOR * EPS * (sc.light_l1_max + x_l1_max) + FRONT_ABSOLUTE_FLOOR
    n_lo, n_hi = NT.min(axis=1), NT.max(axis=1)
    a, b = sc.lights * n_lo, sc.lights * n_hi
    hi = np.maximum(a, b).sum(axis=1) - float(n_dot_x.min())
    out: BoolArray = hi >= -bound
    return out


def _front(sc: _Scene, p0: int, p1: int) -> BoolArray:
    """Facing test for the pairs (light j, point p0 + i), shape (J, Pc).

    Defined by the direct formula: ``(N_x d_x + N_y d_y) + N_z d_z > FACING_TOLERANCE·|d|``
    with d = light − x in float64 (|d| scale-safe), but computed faster, in three stages,
    each used only where a rigorous bound (Higham's γ_3 bound on the rounding of both
    formulas, times FRONT_CERTAINTY_FACTOR) proves it agrees with the direct formula:

    1. per light, interval bounds of N·light − N·x over the block (the box of the block's
       normals): decides whole rows, e.g. a light below a plane;
    2. for the other lights, N·light − N·x by one matrix product;
    3. the direct formula for the pairs still within the bound of 0.

    Raises ZeroVectorError if a light coincides with a point (d = 0 always reaches stage 3).
    """
    XT = sc.XT[:, p0:p1]
    NT = sc.NT[:, p0:p1]
    Pc = p1 - p0
    n_dot_x = NT[0] * XT[0] + NT[1] * XT[1] + NT[2] * XT[2]
    x_l1_max = float(np.max(np.abs(XT[0]) + np.abs(XT[1]) + np.abs(XT[2])))
    bound = FRONT_CERTAINTY_FACTOR * EPS * (sc.light_l1_max + x_l1_max) + FRONT_ABSOLUTE_FLOOR
    # Stage 1: N_p·l over the box [n_lo, n_hi] of the block's normals, minus N_p·x_p.
    n_lo, n_hi = NT.min(axis=1), NT.max(axis=1)
    a, b = sc.lights * n_lo, sc.lights * n_hi  # (J, 3)
    lo = np.minimum(a, b).sum(axis=1) - float(n_dot_x.max())
    hi = np.maximum(a, b).sum(axis=1) - float(n_dot_x.min())
    # above this, the cosine certainly exceeds FACING_TOLERANCE (|d| <= |l|_1 + |x|_1)
    high = bound + FACING_TOLERANCE * (np.sum(np.abs(sc.lights), axis=1) + x_l1_max)  # (J,)
    surely_front = lo > high
    undecided = np.flatnonzero(~surely_front & (hi >= -bound))
    front = np.zeros((sc.J, Pc), dtype=bool)
    front[surely_front] = True
    if undecided.size == 0:
        return front
    # Stage 2: one matrix product for the undecided lights.
    lights_u = sc.lights[undecided]
    approx = lights_u @ NT
    approx -= n_dot_x
    high_u = high[undecided][:, None]
    front_u = approx > high_u
    unclear = (approx >= -bound) & ~front_u
    if unclear.any():
        # Stage 3: the direct formula where the product is too close to 0 to tell.
        unsure = np.flatnonzero(unclear)
        j = unsure // Pc
        p = unsure - j * Pc
        dx = lights_u[:, 0].take(j) - XT[0].take(p)
        dy = lights_u[:, 1].take(j) - XT[1].take(p)
        dz = lights_u[:, 2].take(j) - XT[2].take(p)
        zero = (dx == 0.0) & (dy == 0.0) & (dz == 0.0)
        if zero.any():
            k = int(np.flatnonzero(zero)[0])
            jj = int(undecided[int(j[k])])
            raise ZeroVectorError(
                f"Light {jj} at {_vector_text(sc.lights[jj])} coincides with the point"
                f"{_at_point(int(p[k]) + p0, sc.lead)}: the light direction is undefined."
            )
        raw = (NT[0].take(p) * dx + NT[1].take(p) * dy) + NT[2].take(p) * dz
        front_u.ravel()[unsure] = raw > FACING_TOLERANCE * _length3(dx, dy, dz)
    front[undecided] = front_u
    return front


def _spec_cosine(
    sc: _Scene,
    N: tuple[FloatArray, FloatArray, FloatArray],
    L: tuple[FloatArray, FloatArray, FloatArray],
    E: tuple[FloatArray, FloatArray, FloatArray],
    n_dot_l: FloatArray,
) -> FloatArray:
    """Clamped R·E (Phong) or N·H (Blinn-Phong) for 1-D component arrays of pairs."""
    if sc.model is SpecularModel.PHONG:
        two_c = 2.0 * n_dot_l
        Rx = two_c * N[0] - L[0]
        Ry = two_c * N[1] - L[1]
        Rz = two_c * N[2] - L[2]
        x = Rx * E[0] + Ry * E[1] + Rz * E[2]
    else:
        Hx, Hy, Hz = _unit3(
            L[0] + E[0], L[1] + E[1], L[2] + E[2], opposite_tolerance=OPPOSITE_TOLERANCE
        )
        x = N[0] * Hx + N[1] * Hy + N[2] * Hz
    return np.clip(x, -1.0, 1.0, out=x)


Vec3 = tuple[FloatArray, FloatArray, FloatArray]


def _rows_of(T: FloatArray, n: int) -> Vec3:
    """The columns of a (3, Pc) array repeated for n lights, as 1-D (n·Pc,) arrays."""
    Pc = T.shape[1]
    return (
        np.broadcast_to(T[0], (n, Pc)).ravel(),
        np.broadcast_to(T[1], (n, Pc)).ravel(),
        np.broadcast_to(T[2], (n, Pc)).ravel(),
    )


def _dense_rows(
    sc: _Scene, rows: NDArray[np.intp] | None, p0: int, p1: int, front: BoolArray, want_spec: bool
) -> tuple[FloatArray, FloatArray | None]:
    """Factors for every pair of the lights ``rows`` (all lights if None), shape (n, Pc)."""
    XT, NT = sc.XT[:, p0:p1], sc.NT[:, p0:p1]
    lights = sc.lights if rows is None else sc.lights[rows]
    fr = (front if rows is None else front[rows]).ravel()
    n, Pc = lights.shape[0], p1 - p0
    d = [(lights[:, c, None] - XT[c][None, :]).ravel() for c in range(3)]
    N = _rows_of(NT, n)
    L = _unit3(d[0], d[1], d[2])
    n_dot_l = np.clip(N[0] * L[0] + N[1] * L[1] + N[2] * L[2], -1.0, 1.0)
    kd = np.where(fr, np.maximum(n_dot_l, 0.0), 0.0).reshape(n, Pc)
    if not want_spec:
        return kd, None
    E = _rows_of(sc.ET[:, p0:p1], n)
    s = _power(_spec_cosine(sc, N, L, E, n_dot_l), sc.m)
    if sc.backface is Backface.OPENGL:
        s = np.where(fr, s, 0.0)
    return kd, s.reshape(n, Pc)


def _chunk_factors(
    sc: _Scene, p0: int, p1: int, skip: bool, diff_on: BoolArray, spec_on: BoolArray
) -> tuple[FloatArray, FloatArray | None]:
    """Diffuse factors max(N·L, 0) and specular factors spec_j, shape (J, Pc) each.

    ``skip=False`` evaluates every pair. ``skip=True`` evaluates only the pairs whose term
    can be non-zero: lights that need every pair of the block are evaluated row-wise, the
    other needed pairs are gathered. Every value is computed by the same element-wise
    operations in each case, so all give bitwise identical factors. Returns ``None`` for the
    specular factors when ``skip`` is set and no light has a non-zero specular colour.
    """
    J, Pc = sc.J, p1 - p0
    front = _front(sc, p0, p1)
    if not skip:
        return _dense_rows(sc, None, p0, p1, front, True)

    opengl = sc.backface is Backface.OPENGL
    any_spec = bool(spec_on.any())
    # A pair needs work if it can have a diffuse term (it faces the light) or a specular
    # term (OPENGL: it faces the light; SLIDES: always), for a light of non-zero colour.
    need = front & (diff_on | spec_on)[:, None] if opengl else front & diff_on[:, None]
    if not opengl and any_spec:
        need |= spec_on[:, None]
    kd = np.zeros((J, Pc))
    ks = np.zeros((J, Pc)) if any_spec else None
    count = np.count_nonzero(need, axis=1)
    whole = count == Pc
    # Whole rows: the specular term is needed for all pairs of the row or for none.
    for with_spec in (True, False):
        rows = np.flatnonzero(whole & (spec_on == with_spec))
        if rows.size:
            kd_r, ks_r = _dense_rows(sc, rows, p0, p1, front, with_spec)
            kd[rows] = kd_r
            if ks is not None and ks_r is not None:
                ks[rows] = ks_r
    part = (count > 0) & ~whole
    if not part.any():
        return kd, ks
    idx = np.flatnonzero(need & part[:, None])
    j = idx // Pc
    p = idx - j * Pc
    XT, NT, ET = sc.XT[:, p0:p1], sc.NT[:, p0:p1], sc.ET[:, p0:p1]
    d = [sc.lights[:, c].take(j) - XT[c].take(p) for c in range(3)]
    N: Vec3 = (NT[0].take(p), NT[1].take(p), NT[2].take(p))
    L = _unit3(d[0], d[1], d[2])
    n_dot_l = np.clip(N[0] * L[0] + N[1] * L[1] + N[2] * L[2], -1.0, 1.0)
    front_g = front.ravel().take(idx)
    kd.ravel()[idx] = np.where(front_g, np.maximum(n_dot_l, 0.0), 0.0)
    if ks is not None:
        sel = spec_on.take(j)
        if opengl:
            sel &= front_g
        if not sel.all():
            keep = np.flatnonzero(sel)
            idx, p, n_dot_l = idx.take(keep), p.take(keep), n_dot_l.take(keep)
            N = (N[0].take(keep), N[1].take(keep), N[2].take(keep))
            L = (L[0].take(keep), L[1].take(keep), L[2].take(keep))
        E: Vec3 = (ET[0].take(p), ET[1].take(p), ET[2].take(p))
        ks.ravel()[idx] = _power(_spec_cosine(sc, N, L, E, n_dot_l), sc.m)
    return kd, ks


def _evaluate(
    sc: _Scene, *, skip: bool, want_terms: bool
) -> tuple[FloatArray, FloatArray | None, FloatArray | None]:
    """Totals (3, P) and, if wanted, diffuse and specular terms (J, 3, P).

    Per pair, C_j = (r_d ⊙ L_d,j) · kd_j + (r_s ⊙ L_s,j) · ks_j; per point,
    total = (((ambient + C_0) + C_1) + ...) in light order. With ``skip`` the rows C_j that
    are zero for every point of a block are not formed and not added: adding an exact 0.0
    changes no sum, so the totals are bitwise those of ``skip=False``.
    """
    J, P = sc.J, sc.P
    if skip:
        diff_on = (sc.cdJ != 0.0).any(axis=(1, 2))
        spec_on = (sc.csJ != 0.0).any(axis=(1, 2))
    else:
        diff_on = np.ones(J, dtype=bool)
        spec_on = np.ones(J, dtype=bool)
    step = max(1, PAIR_CHUNK // max(1, J))  # blocks sized by all lights, as without skip
    if skip and not want_terms and J:
        # Lights proven to add nothing at any point are dropped before the blocks are cut:
        # their rows would be exact zeros, and adding 0.0 changes no sum.
        work = _lights_maybe_facing(sc) & (diff_on | spec_on)
        if sc.backface is not Backface.OPENGL:
            work |= spec_on
        if not work.all():
            keep = np.flatnonzero(work)
            sc = replace(sc, J=int(keep.size), lights=sc.lights[keep], cdJ=sc.cdJ[keep],
                         csJ=sc.csJ[keep])  # fmt: skip
            diff_on, spec_on, J = diff_on[keep], spec_on[keep], int(keep.size)
    total = np.empty((3, P))
    D_all = np.empty((J, 3, P)) if want_terms else None
    S_all = np.empty((J, 3, P)) if want_terms else None
    with np.errstate(under="ignore"):
        for p0 in range(0, P, step):
            p1 = min(P, p0 + step)
            kd, ks = _chunk_factors(sc, p0, p1, skip, diff_on, spec_on)
            cd = sc.cdJ[:, :, p0:p1] if sc.cdJ.shape[2] > 1 else sc.cdJ
            cs = sc.csJ[:, :, p0:p1] if sc.csJ.shape[2] > 1 else sc.csJ
            if want_terms or not skip:
                D = kd[:, None, :] * cd
                S = ks[:, None, :] * cs if ks is not None else np.zeros_like(D)
                C = D + S
                if D_all is not None and S_all is not None:
                    D_all[:, :, p0:p1] = D
                    S_all[:, :, p0:p1] = S
            else:
                act = kd.any(axis=1)
                if ks is not None:
                    act |= ks.any(axis=1)
                rows = np.flatnonzero(act)
                C = kd[rows][:, None, :] * cd[rows]
                if ks is not None:
                    C = C + ks[rows][:, None, :] * cs[rows]
            amb = sc.ambT[:, p0:p1] if sc.ambT.shape[1] > 1 else sc.ambT
            acc = np.array(np.broadcast_to(amb, (3, p1 - p0)))
            for k in range(C.shape[0]):
                np.add(acc, C[k], out=acc)
            total[:, p0:p1] = acc
    return total, D_all, S_all


def phong(
    points: ArrayLike,
    normals: ArrayLike,
    eye: ArrayLike,
    light_positions: ArrayLike,
    light_colors: ArrayLike,
    *,
    r_a: ArrayLike,
    r_d: ArrayLike,
    r_s: ArrayLike,
    m: float,
    ambient_light: ArrayLike = (0.0, 0.0, 0.0),
    light_specular: ArrayLike | None = None,
    model: SpecularModel = SpecularModel.PHONG,
    backface: Backface = Backface.OPENGL,
    skip: bool = True,
) -> FloatArray:
    """The Phong model at many points for n lights.

    docs/conventions.md §1 (slides: ambient, diffuse, specular; coloured lights as ⊙; n lights):
    ``L_Phong = r_a ⊙ L_a + Σ_j (r_d ⊙ L_d,j · max(N·L_j, 0) + r_s ⊙ L_s,j · spec_j)`` with
    N = normalize(normal), L_j = normalize(light_j − x), E = normalize(eye − x) (all
    scale-safe), spec_j = max(0, R_j·E)^m (Phong) or max(0, N·H_j)^m (Blinn-Phong), and under
    :attr:`Backface.OPENGL` spec_j = 0 where the pair faces away. A pair faces the light
    when N·(light_j − x) > FACING_TOLERANCE·|light_j − x| in float64 (so an exactly grazing
    light counts as facing away despite rounding). The lights are added to the ambient term one
    after another, light 0 first, so a point's value never depends on the other points.

    With ``skip=True`` (default) the work a scene does not need is not done: pairs facing
    away get no diffuse work (and under OPENGL no specular work), lights with zero diffuse
    (resp. specular) colour get none. The result is bitwise identical to ``skip=False``.

    Parameters
    ----------
    points, normals : array_like, shape (..., 3)
        Surface points and normals (normals need not be unit; they broadcast together).
    eye : array_like, shape (3,) or (..., 3)
        The observer's position.
    light_positions : array_like, shape (J, 3) or (3,)
        Point lights.
    light_colors : array_like, shape (J, 3) or (3,)
        Each light's diffuse colour L_d,j (one colour for all lights if (3,)).
    r_a, r_d, r_s : array_like, shape (3,) or (..., 3)
        Ambient, diffuse, specular reflection coefficients (RGB, may vary per point).
    m : float
        Shininess exponent, m >= 0.
    ambient_light : array_like, shape (3,)
        L_a (default black).
    light_specular : array_like, shape (J, 3) or (3,), optional
        Each light's specular colour L_s,j (default: ``light_colors``).
    model, backface
        See :class:`SpecularModel`, :class:`Backface`.
    skip : bool
        Skip work the scene does not need (results unchanged).

    Returns
    -------
    ndarray of float64, shape (..., 3)
        Luminances (not clamped; may exceed 1).

    Raises
    ------
    DomainError
        For bad shapes, non-finite or out-of-range values, m < 0.
    ZeroVectorError
        For a zero normal, or a light or the eye coinciding with a point.

    Examples
    --------
    >>> # slides: point (2, 1, 0), normal (0, 0, 1), light (6, 1, 6): N·L = 3/sqrt(13)
    >>> phong([2, 1, 0], [0, 0, 1], [0, 5, 1], [[6, 1, 6]], [[1, 1, 1]],
    ...       r_a=[0, 0, 0], r_d=[0.8, 0.6, 0.2], r_s=[0, 0, 0], m=1).round(6).tolist()
    [0.66564, 0.49923, 0.16641]
    """
    sc = _prepare(
        points, normals, eye, light_positions, light_colors, r_a, r_d, r_s, m,
        ambient_light, light_specular, model, backface,
    )  # fmt: skip
    total, _, _ = _evaluate(sc, skip=skip, want_terms=False)
    return np.ascontiguousarray(total.T).reshape(*sc.lead, 3)


def phong_terms(
    points: ArrayLike,
    normals: ArrayLike,
    eye: ArrayLike,
    light_positions: ArrayLike,
    light_colors: ArrayLike,
    *,
    r_a: ArrayLike,
    r_d: ArrayLike,
    r_s: ArrayLike,
    m: float,
    ambient_light: ArrayLike = (0.0, 0.0, 0.0),
    light_specular: ArrayLike | None = None,
    model: SpecularModel = SpecularModel.PHONG,
    backface: Backface = Backface.OPENGL,
    skip: bool = True,
) -> PhongTerms:
    """The Phong model's terms, per light, for explanations (same arguments as :func:`phong`).

    docs/conventions.md §1. ``phong_terms(...).total`` is bitwise equal to ``phong(...)``.

    Returns
    -------
    PhongTerms
        ``ambient`` (..., 3), ``diffuse`` (..., J, 3), ``specular`` (..., J, 3), ``total``
        (..., 3), and the ``model`` and ``backface`` used.

    Examples
    --------
    >>> t = phong_terms([0, 0, 0], [0, 0, 1], [-3, 0, 4], [[3, 0, 4]], [[1, 1, 1]],
    ...                 r_a=[1, 1, 1], r_d=[1, 0, 0], r_s=[0, 1, 0], m=5,
    ...                 ambient_light=[0.1, 0.1, 0.1])
    >>> t.diffuse.round(12).tolist(), t.specular.round(12).tolist()
    ([[0.8, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    >>> t.total.round(12).tolist()
    [0.9, 1.1, 0.1]
    """
    sc = _prepare(
        points, normals, eye, light_positions, light_colors, r_a, r_d, r_s, m,
        ambient_light, light_specular, model, backface,
    )  # fmt: skip
    total, D, S = _evaluate(sc, skip=skip, want_terms=True)
    assert D is not None and S is not None
    amb = np.broadcast_to(sc.ambT.T, (sc.P, 3)).reshape(*sc.lead, 3).copy()
    diff = np.ascontiguousarray(D.transpose(2, 0, 1)).reshape(*sc.lead, sc.J, 3)
    spec = np.ascontiguousarray(S.transpose(2, 0, 1)).reshape(*sc.lead, sc.J, 3)
    tot = np.ascontiguousarray(total.T).reshape(*sc.lead, 3)
    for arr in (amb, diff, spec, tot):
        arr.setflags(write=False)
    return PhongTerms(amb, diff, spec, tot, sc.model, sc.backface)


def backface_conventions_differ(
    points: ArrayLike,
    normals: ArrayLike,
    eye: ArrayLike,
    light_positions: ArrayLike,
    *,
    model: SpecularModel = SpecularModel.PHONG,
) -> BoolArray:
    """Where :attr:`Backface.OPENGL` and :attr:`Backface.SLIDES` give different highlights.

    docs/conventions.md §1: generated exercises should avoid scenes where the two conventions
    differ. They differ exactly for the pairs that face away (N·L ≤ 0, decided as in
    :func:`phong`) while the specular cosine (R·E or N·H) is positive.

    Returns
    -------
    ndarray of bool, shape (..., J)

    Examples
    --------
    >>> # light below the surface, eye where its mirror image R points
    >>> backface_conventions_differ([0, 0, 0], [0, 0, 1], [0, 3, -4], [[0, 3, 4]]).tolist()
    [False]
    >>> backface_conventions_differ([0, 0, 0], [0, 0, 1], [0, -3, -4], [[0, 3, -4]]).tolist()
    [True]
    """
    one = np.ones(3)
    sc = _prepare(
        points, normals, eye, light_positions, one, one, one, one, 1.0, (0.0, 0.0, 0.0), None,
        model, Backface.SLIDES,
    )  # fmt: skip
    out = np.empty((sc.J, sc.P), dtype=bool)
    step = max(1, PAIR_CHUNK // sc.J)
    for p0 in range(0, sc.P, step):
        p1 = min(sc.P, p0 + step)
        front = _front(sc, p0, p1)
        XT, NT, ET = sc.XT[:, p0:p1], sc.NT[:, p0:p1], sc.ET[:, p0:p1]
        J, Pc = sc.J, p1 - p0
        d = [(sc.lights[:, c, None] - XT[c][None, :]).ravel() for c in range(3)]
        N = tuple(np.broadcast_to(NT[c], (J, Pc)).ravel() for c in range(3))
        E = tuple(np.broadcast_to(ET[c], (J, Pc)).ravel() for c in range(3))
        L = _unit3(d[0], d[1], d[2])
        n_dot_l = np.clip(N[0] * L[0] + N[1] * L[1] + N[2] * L[2], -1.0, 1.0)
        x = _spec_cosine(sc, (N[0], N[1], N[2]), L, (E[0], E[1], E[2]), n_dot_l)
        out[:, p0:p1] = ~front & (x.reshape(J, Pc) > FACING_TOLERANCE)
    return np.ascontiguousarray(out.T).reshape(*sc.lead, sc.J)


def phong_reference_float(
    points: ArrayLike,
    normals: ArrayLike,
    eye: ArrayLike,
    light_positions: ArrayLike,
    light_colors: ArrayLike,
    *,
    r_a: ArrayLike,
    r_d: ArrayLike,
    r_s: ArrayLike,
    m: float,
    ambient_light: ArrayLike = (0.0, 0.0, 0.0),
    light_specular: ArrayLike | None = None,
    model: SpecularModel = SpecularModel.PHONG,
    backface: Backface = Backface.OPENGL,
) -> FloatArray:
    """The shortest plain-numpy Phong model: a baseline for benchmarks, not for answers.

    Same formula and arguments as :func:`phong` (docs/conventions.md §1), written as direct
    broadcasting over (points, lights, 3) with ``np.linalg.norm``: no scale-safe
    normalisation (coordinates beyond ~1e150 overflow, docs/conventions.md §8), no skipping, no
    validation beyond what numpy does. Opposite L and E give no Blinn-Phong highlight.
    Points of shape (P, 3) or (3,); lights (J, 3).

    Returns
    -------
    ndarray of float64, shape (P, 3) or (3,)

    Examples
    --------
    >>> phong_reference_float([2, 1, 0], [0, 0, 1], [0, 5, 1], [[6, 1, 6]], [[1, 1, 1]],
    ...     r_a=[0, 0, 0], r_d=[0.8, 0.6, 0.2], r_s=[0, 0, 0], m=1).round(6).tolist()
    [0.66564, 0.49923, 0.16641]
    """
    X = np.asarray(points, dtype=np.float64)[..., None, :]  # (P, 1, 3)
    N = np.asarray(normals, dtype=np.float64)[..., None, :]
    N = N / np.linalg.norm(N, axis=-1, keepdims=True)
    Ld = np.asarray(light_colors, dtype=np.float64)
    Ls = Ld if light_specular is None else np.asarray(light_specular, dtype=np.float64)
    L = np.asarray(light_positions, dtype=np.float64) - X  # (P, J, 3)
    L = L / np.linalg.norm(L, axis=-1, keepdims=True)
    E = np.asarray(eye, dtype=np.float64) - X
    E = E / np.linalg.norm(E, axis=-1, keepdims=True)
    n_dot_l = np.sum(N * L, axis=-1, keepdims=True)
    if SpecularModel(model) is SpecularModel.PHONG:
        x = np.sum((2 * n_dot_l * N - L) * E, axis=-1, keepdims=True)
    else:
        H = L + E
        h = np.linalg.norm(H, axis=-1, keepdims=True)
        x = np.sum(N * H, axis=-1, keepdims=True) / np.where(h > 0, h, 1.0)
    spec = np.where(x > 0, np.abs(x) ** m, 0.0)
    if Backface(backface) is Backface.OPENGL:
        spec = spec * (n_dot_l > 0)
    terms = np.asarray(r_d) * Ld * np.maximum(n_dot_l, 0) + np.asarray(r_s) * Ls * spec
    return np.asarray(
        np.asarray(r_a) * np.asarray(ambient_light) + np.sum(terms, axis=-2), dtype=np.float64
    )
