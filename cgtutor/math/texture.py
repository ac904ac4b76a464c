"""Texture coordinates inside a triangle, wrap modes and texel lookup.

Implements docs/conventions.md §4 (barycentric texture coordinates) and §5 (wrap modes, NEAREST and
LINEAR texel selection), following OpenGL 4.6 §8.14.2 "Coordinate Wrapping and Texel
Selection", the Vulkan specification ("Texel Coordinate Systems", "Wrapping Operation") and
the extension ARB_texture_mirrored_repeat.

Two kinds of functions live here:

* fast float64 functions (``barycentric``, ``wrap_coord``, ``nearest_texel``, ...), vectorised
  with numpy and broadcasting over leading axes; they always return numpy arrays;
* exact scalar twins with the suffix ``_exact`` (``barycentric_exact``, ``nearest_texel_exact``,
  ...). They take ints, :class:`~fractions.Fraction`, :class:`~decimal.Decimal`, floats (converted
  exactly) or decimal/fraction strings such as ``"0.29"`` or ``"1/3"`` (parsed by ``Fraction``,
  never evaluated) and compute with rationals. Use them wherever an index depends on what a
  person typed: ``nearest_texel_exact("0.29", 100, Wrap.REPEAT)`` is 29, while the float
  ``0.29 * 100`` is 28.999999999999996 and gives texel 28 (docs/conventions.md §5).

Convention for mirrored wrap modes (docs/conventions.md §5): texel selection uses the
*coordinate-space* rule of ARB_texture_mirrored_repeat (mirror s, then take ``⌊s'·w⌋``), which
Mesa follows. The *index-space* formula as the Vulkan specification states it (take ``⌊s·w⌋``,
then mirror the index) is available as ``nearest_texel_index_space`` so the difference can be
shown; the two differ only on exact texel boundaries (w = 2, s = −0.5: texel 1 versus 0).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from decimal import Decimal
from enum import StrEnum
from fractions import Fraction
from typing import Any, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cgtutor.errors import AnswerFormatError, DegenerateTriangleError, DomainError
from cgtutor.math.rational import sum_of_products
from cgtutor.records import Record

__all__ = [
    "BORDER",
    "DEGENERATE_RELATIVE_AREA",
    "FLOAT_EPS",
    "Filter",
    "TexcoordResult",
    "Wrap",
    "as_fraction",
    "barycentric",
    "barycentric_cramer",
    "barycentric_exact",
    "interpolate",
    "linear_texels",
    "linear_texels_exact",
    "linear_texels_index_space",
    "nearest_texel",
    "nearest_texel_exact",
    "nearest_texel_index_space",
    "nearest_texel_index_space_exact",
    "sample",
    "texcoord_at",
    "wrap_coord",
    "wrap_coord_exact",
    "wrap_index",
    "wrap_index_exact",
]

# --------------------------------------------------------------------------------------------
# Named constants
# --------------------------------------------------------------------------------------------

#: Machine epsilon of float64 (2**-52), the spacing of floats just above 1.
FLOAT_EPS: float = float(np.finfo(np.float64).eps)

#: Near-degenerate policy of the float barycentric functions. With the edge function
#: A = d1_x·d2_y − d1_y·d2_x, the rounding error of the computed A is below about
#: 4·(FLOAT_EPS/2)·(|d1_x·d2_y| + |d1_y·d2_x|). A triangle whose computed |A| is not larger
#: than DEGENERATE_RELATIVE_AREA times that magnitude has an area that is rounding noise, so
#: it is reported as degenerate (never NaN). Angles down to about 1e-13 rad pass.
DEGENERATE_RELATIVE_AREA: float = 16.0 * FLOAT_EPS

#: Index returned for "the border colour" by the wrap and texel-selection functions
#: (Vulkan's clamp-to-border indices −1 and w are both reported as BORDER).
BORDER: int = -1

#: Half-texel offset of LINEAR filtering: u = s·w − ½ (OpenGL 4.6 §8.14.2).
LINEAR_TEXEL_OFFSET: Fraction = Fraction(1, 2)


ExactLike: TypeAlias = int | Fraction | Decimal | float | str
PointLike: TypeAlias = Sequence[ExactLike]
Number: TypeAlias = Fraction | float


# --------------------------------------------------------------------------------------------
# Conventions
# --------------------------------------------------------------------------------------------


class Wrap(StrEnum):
    """Texture wrap mode (``GL_TEXTURE_WRAP_S/T``), docs/conventions.md §5, OpenGL 4.6 §8.14.2.

    The legacy ``GL_CLAMP`` (removed from core OpenGL 3.1) is not modelled; the short name
    ``"clamp"`` means ``GL_CLAMP_TO_EDGE`` as in Direct3D and Vulkan usage.

    Examples
    --------
    >>> Wrap.parse("mirrored repeat") is Wrap.MIRRORED_REPEAT
    True
    >>> str(Wrap.parse("clamp"))
    'GL_CLAMP_TO_EDGE'
    """

    REPEAT = "GL_REPEAT"
    MIRRORED_REPEAT = "GL_MIRRORED_REPEAT"
    CLAMP_TO_EDGE = "GL_CLAMP_TO_EDGE"
    CLAMP_TO_BORDER = "GL_CLAMP_TO_BORDER"
    MIRROR_CLAMP_TO_EDGE = "GL_MIRROR_CLAMP_TO_EDGE"

    @classmethod
    def parse(cls, text: str) -> Wrap:
        """Read a wrap mode from text, case-insensitively.

        Accepts the GL names (``"GL_REPEAT"``), names without the prefix (``"repeat"``,
        ``"mirrored_repeat"``, ``"clamp-to-edge"``), Vulkan names
        (``"VK_SAMPLER_ADDRESS_MODE_REPEAT"``) and short names: ``"mirror"``/``"mirrored"``
        (mirrored repeat), ``"clamp"``/``"edge"`` (clamp to edge), ``"border"`` (clamp to border),
        ``"mirror_clamp"``/``"mirror_once"`` (mirror clamp to edge). Spaces and hyphens count as
        underscores.

        Raises
        ------
        AnswerFormatError
            For an unknown name (also for the legacy ``GL_CLAMP``).

        Examples
        --------
        >>> Wrap.parse("GL_MIRROR_CLAMP_TO_EDGE") is Wrap.MIRROR_CLAMP_TO_EDGE
        True
        """
        if isinstance(text, cls):
            return text
        if not isinstance(text, str):
            raise AnswerFormatError(
                f"A wrap mode must be given as text such as 'GL_REPEAT', not {text!r}.",
                message_de=f"Ein Wrap-Modus wird als Text wie „GL_REPEAT“ angegeben, nicht als "
                f"„{text!r}“.",
            )
        key = text.strip().upper().replace("-", "_").replace(" ", "_")
        if key == "GL_CLAMP":
            raise AnswerFormatError(
                "GL_CLAMP is a legacy mode (removed from core OpenGL 3.1) and is not supported; "
                "use GL_CLAMP_TO_EDGE or GL_CLAMP_TO_BORDER.",
                text=text,
                message_de="GL_CLAMP ist ein veralteter Modus (seit OpenGL 3.1 nicht mehr im "
                "Kern) und wird nicht unterstützt; verwenden Sie GL_CLAMP_TO_EDGE oder "
                "GL_CLAMP_TO_BORDER.",
            )
        for prefix in ("VK_SAMPLER_ADDRESS_MODE_", "GL_"):
            if key.startswith(prefix):
                key = key[len(prefix) :]
                break
        member = _WRAP_ALIASES.get(key)
        if member is None:
            names = ", ".join(m.value for m in cls)
            raise AnswerFormatError(
                f"{text!r} is not a wrap mode; use one of {names} (or a short name such as "
                "'repeat', 'mirrored_repeat', 'clamp', 'border', 'mirror_clamp').",
                text=text,
                message_de=f"„{text}“ ist kein Wrap-Modus; verwenden Sie einen der Werte {names} "
                "(oder einen Kurznamen wie „repeat“, „mirrored_repeat“, „clamp“, „border“, "
                "„mirror_clamp“).",
            )
        return member


_WRAP_ALIASES: dict[str, Wrap] = {
    "REPEAT": Wrap.REPEAT,
    "WRAP": Wrap.REPEAT,
    "MIRRORED_REPEAT": Wrap.MIRRORED_REPEAT,
    "MIRROR_REPEAT": Wrap.MIRRORED_REPEAT,
    "MIRRORED": Wrap.MIRRORED_REPEAT,
    "MIRROR": Wrap.MIRRORED_REPEAT,
    "CLAMP_TO_EDGE": Wrap.CLAMP_TO_EDGE,
    "CLAMP": Wrap.CLAMP_TO_EDGE,
    "EDGE": Wrap.CLAMP_TO_EDGE,
    "CLAMP_TO_BORDER": Wrap.CLAMP_TO_BORDER,
    "BORDER": Wrap.CLAMP_TO_BORDER,
    "MIRROR_CLAMP_TO_EDGE": Wrap.MIRROR_CLAMP_TO_EDGE,
    "MIRROR_CLAMP": Wrap.MIRROR_CLAMP_TO_EDGE,
    "MIRROR_ONCE": Wrap.MIRROR_CLAMP_TO_EDGE,
}

_MIRRORED_MODES = frozenset({Wrap.MIRRORED_REPEAT, Wrap.MIRROR_CLAMP_TO_EDGE})


class Filter(StrEnum):
    """Texture filter (``GL_TEXTURE_MIN/MAG_FILTER`` without mip-maps), docs/conventions.md §5.

    Examples
    --------
    >>> Filter.parse("linear") is Filter.LINEAR
    True
    """

    NEAREST = "GL_NEAREST"
    LINEAR = "GL_LINEAR"

    @classmethod
    def parse(cls, text: str) -> Filter:
        """Read a filter from text: ``"GL_NEAREST"``, ``"nearest"``, ``"point"``, ``"linear"``,
        ``"bilinear"`` (case-insensitive).

        Raises
        ------
        AnswerFormatError
            For an unknown name.

        Examples
        --------
        >>> Filter.parse("GL_NEAREST") is Filter.NEAREST
        True
        """
        if isinstance(text, cls):
            return text
        if not isinstance(text, str):
            raise AnswerFormatError(
                f"A filter must be given as text such as 'GL_LINEAR', not {text!r}.",
                message_de=f"Ein Filter wird als Text wie „GL_LINEAR“ angegeben, nicht als "
                f"„{text!r}“.",
            )
        key = text.strip().upper().replace("-", "_").replace(" ", "_")
        if key.startswith("GL_"):
            key = key[3:]
        member = {"NEAREST": cls.NEAREST, "POINT": cls.NEAREST, "LINEAR": cls.LINEAR,
                  "BILINEAR": cls.LINEAR}.get(key)  # fmt: skip
        if member is None:
            raise AnswerFormatError(
                f"{text!r} is not a texture filter; use GL_NEAREST or GL_LINEAR.",
                text=text,
                message_de=f"„{text}“ ist kein Texturfilter; verwenden Sie GL_NEAREST oder "
                "GL_LINEAR.",
            )
        return member


# --------------------------------------------------------------------------------------------
# Input helpers
# --------------------------------------------------------------------------------------------


def as_fraction(value: ExactLike) -> Fraction:
    """Convert a number or a number written as text to an exact :class:`~fractions.Fraction`.

    Accepts int, Fraction (and other ``numbers.Rational`` such as numpy integers), Decimal
    (exact), float (exact binary value: ``Fraction(0.29)`` is not 29/100) and strings that
    ``Fraction`` parses: ``"0.29"``, ``"-1/3"``, ``"1e-3"``. Strings are never evaluated.

    Raises
    ------
    AnswerFormatError
        A string that is not a decimal or fraction literal.
    DomainError
        NaN, infinities, booleans and non-numbers.

    Examples
    --------
    >>> as_fraction("0.29"), as_fraction("1/3"), as_fraction(Decimal("2.5"))
    (Fraction(29, 100), Fraction(1, 3), Fraction(5, 2))
    """
    if isinstance(value, bool):
        raise DomainError(f"Expected a number, but got the truth value {value}.")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, int):
        return Fraction(value)
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise DomainError(f"The number {value} is not finite; give a finite number.")
        return Fraction(value)
    if isinstance(value, str):
        text = value.strip()
        try:
            return Fraction(text)
        except (ValueError, ZeroDivisionError):
            raise AnswerFormatError(
                f"{value!r} is not a number; write a decimal such as 0.25 or a fraction such "
                "as 1/4.",
                position=0,
                text=value,
            ) from None
    if isinstance(value, numbers.Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, numbers.Real):
        f = float(value)
        if not math.isfinite(f):
            raise DomainError(f"The number {f} is not finite; give a finite number.")
        return Fraction(f)
    raise DomainError(f"Expected a number, but got a value of type {type(value).__name__}.")


def _exact_point(p: PointLike, name: str) -> tuple[Fraction, Fraction]:
    if isinstance(p, str | bytes) or len(p) != 2:
        raise DomainError(f"The point {name} must be a pair (x, y) of numbers, not {p!r}.")
    return as_fraction(p[0]), as_fraction(p[1])


def _float_pair(p: PointLike, name: str) -> NDArray[np.float64]:
    """One point as float64, parsing strings and Fractions like the exact path (rounded once)."""
    return np.array([float(v) for v in _exact_point(p, name)], dtype=np.float64)


def _float_points(v: ArrayLike, name: str) -> NDArray[np.float64]:
    arr = np.asarray(v, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 2:
        raise DomainError(f"The point(s) {name} must have shape (..., 2), not {arr.shape}.")
    if not np.all(np.isfinite(arr)):
        raise DomainError(f"The point(s) {name} contain NaN or infinity; give finite numbers.")
    return arr


def _float_coords(s: ArrayLike, name: str = "s") -> NDArray[np.float64]:
    arr = np.asarray(s, dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        raise DomainError(
            f"The texture coordinate {name} contains NaN or infinity; give finite numbers."
        )
    return arr


def _size(w: object, name: str = "w") -> int:
    if isinstance(w, bool) or not isinstance(w, numbers.Integral) or int(w) < 1:
        raise DomainError(f"The texture size {name} must be a whole number >= 1, not {w!r}.")
    return int(w)


def _wrap(mode: Wrap | str) -> Wrap:
    return Wrap.parse(mode)


def _cross(
    p: NDArray[np.float64], q: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """2-D cross product p × q and the magnitude |p_x q_y| + |p_y q_x| of its two terms."""
    t1 = p[..., 0] * q[..., 1]
    t2 = p[..., 1] * q[..., 0]
    return t1 - t2, np.abs(t1) + np.abs(t2)


def _power_of_two_scale(
    vectors: Sequence[NDArray[np.float64]], extent: Sequence[NDArray[np.float64]]
) -> list[NDArray[np.float64]]:
    """Scale difference vectors by a power of two so that the triangle's largest edge
    component lies in [1/2, 1).

    The weights are scale-invariant, and the scaling is exact (except for components more
    than ~1e300 times smaller than the largest, which underflow), so products neither
    overflow nor underflow for huge (1e200) or tiny (1e-200, subnormal) coordinates.
    """
    m = np.max(np.stack([np.max(np.abs(v), axis=-1) for v in extent]), axis=0)
    _, e = np.frexp(m)
    k = (-e)[..., None]
    return [np.ldexp(v, k) for v in vectors]


def _first_bad(mask: NDArray[np.bool_]) -> str:
    if mask.ndim == 0:
        return ""
    idx = tuple(int(i) for i in np.argwhere(mask)[0])
    return f" (first at index {idx})"


# --------------------------------------------------------------------------------------------
# Barycentric coordinates (docs/conventions.md §4)
# --------------------------------------------------------------------------------------------


def barycentric(a: ArrayLike, b: ArrayLike, c: ArrayLike, x: ArrayLike) -> NDArray[np.float64]:
    """Barycentric coordinates (λ_a, λ_b, λ_c) of x in triangle abc, edge-function form.

    docs/conventions.md §4: λ_a = A(x, b, c)/A(a, b, c), λ_b = A(a, x, c)/A, λ_c = A(a, b, x)/A with
    A the signed area (edge function). Each edge function is formed from differences relative to a
    vertex of that edge (λ_a relative to b, λ_b and λ_c and A relative to a), which keeps the result
    translation-robust. Error: |λ_k − λ_k*| ≲ 4·ε·(M_k + |λ_k|·M_A)/|A| with M = |p_x q_y| + |p_y
    q_x| the term magnitudes of each cross product (ε = FLOAT_EPS); for a point in a sliver of angle
    θ this is about ε/sin θ (docs/conventions.md §4). The differences are first scaled by an exact
    power of two (largest edge component in [1/2, 1)), so coordinates of 1e200 or 1e-200 neither
    overflow nor underflow.

    Parameters
    ----------
    a, b, c, x
        Points of shape (..., 2), broadcast against each other (usually one triangle and many
        points x).

    Returns
    -------
    ndarray, shape (..., 3), float64
        The weights; they sum to 1 up to rounding. A point outside the triangle has a negative
        weight (extrapolation).

    Raises
    ------
    DegenerateTriangleError
        A = 0, or |A| ≤ DEGENERATE_RELATIVE_AREA·M_A (area below its own rounding error:
        use :func:`barycentric_exact`).
    DomainError
        Non-finite input, or weights too large for float64 (x absurdly far from a tiny triangle).

    Examples
    --------
    >>> barycentric((0, 0), (4, 0), (0, 4), (1, 1)).tolist()
    [0.5, 0.25, 0.25]
    """
    pa, pb, pc, px = np.broadcast_arrays(
        _float_points(a, "a"), _float_points(b, "b"), _float_points(c, "c"), _float_points(x, "x")
    )
    with np.errstate(all="ignore"):
        ab, ac, ax, bc, bx = pb - pa, pc - pa, px - pa, pc - pb, px - pb
        if not all(np.all(np.isfinite(v)) for v in (ab, ac, ax, bc, bx)):
            raise DomainError(
                "The coordinates are too large for float64 arithmetic; use barycentric_exact."
            )
        ab, ac, ax, bc, bx = _power_of_two_scale([ab, ac, ax, bc, bx], [ab, ac, bc])
        A, M_A = _cross(ab, ac)
        degenerate = ~(np.abs(A) > DEGENERATE_RELATIVE_AREA * M_A)
        if np.any(degenerate):
            raise DegenerateTriangleError(
                "The triangle is degenerate (its area is zero or below float64 rounding error)"
                f"{_first_bad(degenerate)}, so it has no barycentric coordinates; "
                "use barycentric_exact for exact input."
            )
        E_a, _ = _cross(bc, bx)
        E_b, _ = _cross(ax, ac)
        E_c, _ = _cross(ab, ax)
        lam = np.stack([E_a, E_b, E_c], axis=-1) / A[..., None]
    if not np.all(np.isfinite(lam)):
        raise DomainError(
            "The point is so far from the triangle that its barycentric coordinates do not fit "
            "in float64; use barycentric_exact."
        )
    return lam


def barycentric_cramer(
    a: ArrayLike, b: ArrayLike, c: ArrayLike, x: ArrayLike
) -> NDArray[np.float64]:
    """Barycentric coordinates by the textbook Gram/Cramer form (Ericson, *Real-Time Collision
    Detection* §3.4; trimesh's "cramer" method). Kept for benchmarks and for teaching.

    With v0 = b − a, v1 = c − a, v2 = x − a and d_ij the dot products:
    λ_b = (d11·d20 − d01·d21)/D, λ_c = (d00·d21 − d01·d20)/D, λ_a = 1 − λ_b − λ_c,
    D = d00·d11 − d01². D = |v0|²|v1|² sin²θ, so the error grows like ε/sin²θ on slivers
    (docs/conventions.md §4), against ε/sin θ for :func:`barycentric`.

    Parameters and return value as for :func:`barycentric`.

    Raises
    ------
    DegenerateTriangleError
        D ≤ DEGENERATE_RELATIVE_AREA·(d00·d11 + d01²): the Gram determinant is rounding noise
        (this form gives up on slivers with sin θ ≲ 6e-8, where the edge form still works).
    DomainError
        Non-finite input or results.

    Examples
    --------
    >>> barycentric_cramer((0, 0), (4, 0), (0, 4), (1, 1)).tolist()
    [0.5, 0.25, 0.25]
    """
    pa, pb, pc, px = np.broadcast_arrays(
        _float_points(a, "a"), _float_points(b, "b"), _float_points(c, "c"), _float_points(x, "x")
    )
    with np.errstate(all="ignore"):
        v0, v1, v2 = pb - pa, pc - pa, px - pa
        if not all(np.all(np.isfinite(v)) for v in (v0, v1, v2)):
            raise DomainError(
                "The coordinates are too large for float64 arithmetic; use barycentric_exact."
            )
        v0, v1, v2 = _power_of_two_scale([v0, v1, v2], [v0, v1])
        d00 = np.sum(v0 * v0, axis=-1)
        d01 = np.sum(v0 * v1, axis=-1)
        d11 = np.sum(v1 * v1, axis=-1)
        d20 = np.sum(v2 * v0, axis=-1)
        d21 = np.sum(v2 * v1, axis=-1)
        D = d00 * d11 - d01 * d01
        degenerate = ~(np.abs(D) > DEGENERATE_RELATIVE_AREA * (d00 * d11 + d01 * d01))
        if np.any(degenerate):
            raise DegenerateTriangleError(
                "The triangle is degenerate for the Gram/Cramer form (its Gram determinant is "
                f"zero or below float64 rounding error){_first_bad(degenerate)}; "
                "use barycentric or barycentric_exact."
            )
        lam_b = (d11 * d20 - d01 * d21) / D
        lam_c = (d00 * d21 - d01 * d20) / D
        lam = np.stack([1.0 - lam_b - lam_c, lam_b, lam_c], axis=-1)
    if not np.all(np.isfinite(lam)):
        raise DomainError(
            "The barycentric coordinates do not fit in float64; use barycentric_exact."
        )
    return lam


def barycentric_exact(
    a: PointLike, b: PointLike, c: PointLike, x: PointLike
) -> tuple[Fraction, Fraction, Fraction]:
    """Exact barycentric coordinates with rationals (docs/conventions.md §4, edge-function form).

    Parameters
    ----------
    a, b, c, x
        Pairs of ints, Fractions, Decimals, floats (taken at their exact binary value) or
        number strings (``"0.5"``, ``"1/3"``; see :func:`as_fraction`).

    Returns
    -------
    tuple of three Fractions
        (λ_a, λ_b, λ_c), summing to exactly 1; negative entries mean x is outside.

    Raises
    ------
    DegenerateTriangleError
        The triangle has exactly zero area.

    Examples
    --------
    >>> barycentric_exact((0, 0), (4, 0), (0, 4), ("1", "1"))
    (Fraction(1, 2), Fraction(1, 4), Fraction(1, 4))
    """
    pts = (*_exact_point(a, "a"), *_exact_point(b, "b"), *_exact_point(c, "c"),
           *_exact_point(x, "x"))  # fmt: skip
    # Each coordinate is a ratio of two areas, both of degree 2 in the points: scaled by one
    # common denominator, the points are whole numbers and the areas integers.
    den = math.lcm(*(q.denominator for q in pts))
    ax_, ay, bx_, by, cx_, cy, px, py = (q.numerator * (den // q.denominator) for q in pts)
    A = (bx_ - ax_) * (cy - ay) - (by - ay) * (cx_ - ax_)
    if A == 0:
        raise DegenerateTriangleError(
            "The triangle has zero area (its corners are collinear), so it has no barycentric "
            "coordinates."
        )
    lam_a = Fraction((cx_ - bx_) * (py - by) - (cy - by) * (px - bx_), A)
    lam_b = Fraction((px - ax_) * (cy - ay) - (py - ay) * (cx_ - ax_), A)
    lam_c = Fraction((bx_ - ax_) * (py - ay) - (by - ay) * (px - ax_), A)
    return lam_a, lam_b, lam_c


class TexcoordResult(Record):
    """Texture coordinates of a point in a triangle (docs/conventions.md §4).

    Attributes
    ----------
    weights
        (λ_a, λ_b, λ_c): Fractions on the exact path, floats on the float path.
    uv
        (u, v) = Σ λ_k · uv_k; outside the triangle this is an extrapolation.
    inside
        All weights ≥ 0 (points on an edge count as inside).
    on_edge
        Inside and at least one weight is exactly 0 (on an edge or a corner). On the float path
        this is the computed weight being exactly 0.0, reliable only for exactly representable
        input; decide edge cases with the exact path.
    """

    weights: tuple[Number, Number, Number]
    uv: tuple[Number, Number]
    inside: bool
    on_edge: bool


def texcoord_at(
    a: PointLike,
    b: PointLike,
    c: PointLike,
    uv_a: PointLike,
    uv_b: PointLike,
    uv_c: PointLike,
    x: PointLike,
    *,
    exact: bool = True,
) -> TexcoordResult:
    """Texture coordinate at image-plane point x of a triangle with per-vertex uv
    (docs/conventions.md §4: uv(x) = Σ λ_k · uv_k, affine interpolation in the image plane, no
    perspective).

    Points outside the triangle are not an error: they get a negative weight, ``inside=False``
    and an extrapolated uv.

    Parameters
    ----------
    a, b, c
        Triangle corners (x, y).
    uv_a, uv_b, uv_c
        Texture coordinates (u, v) at the corners.
    x
        The point.
    exact
        True (default): parse everything with :func:`as_fraction` and return Fractions.
        False: float64 via :func:`barycentric`; returns Python floats.

    Raises
    ------
    DegenerateTriangleError
        Zero-area triangle (float path: also near-degenerate, see :func:`barycentric`).

    Examples
    --------
    >>> r = texcoord_at((0, 0), (4, 0), (0, 4), (0, 0), (1, 0), (0, 1), (1, 1))
    >>> r.uv, r.inside, r.on_edge
    ((Fraction(1, 4), Fraction(1, 4)), True, False)
    """
    weights: tuple[Number, Number, Number]
    uv: tuple[Number, Number]
    if exact:
        lam = barycentric_exact(a, b, c, x)
        uvs = [_exact_point(p, n) for p, n in ((uv_a, "uv_a"), (uv_b, "uv_b"), (uv_c, "uv_c"))]
        u = sum_of_products(lam, [p[0] for p in uvs])
        v = sum_of_products(lam, [p[1] for p in uvs])
        weights, uv = lam, (u, v)
    else:
        pts = [_float_pair(p, n) for p, n in ((a, "a"), (b, "b"), (c, "c"), (x, "x"))]
        lam_f = barycentric(*pts)
        uv_f = interpolate(
            lam_f,
            np.stack(
                [_float_pair(p, n) for p, n in ((uv_a, "uv_a"), (uv_b, "uv_b"), (uv_c, "uv_c"))]
            ),
        )
        weights = (float(lam_f[0]), float(lam_f[1]), float(lam_f[2]))
        uv = (float(uv_f[0]), float(uv_f[1]))
    inside = all(w >= 0 for w in weights)
    on_edge = inside and any(w == 0 for w in weights)
    return TexcoordResult(weights=weights, uv=uv, inside=inside, on_edge=on_edge)


def interpolate(weights: ArrayLike, uvs: ArrayLike) -> NDArray[np.float64]:
    """Interpolate per-vertex attributes with barycentric weights: Σ_k λ_k · uv_k
    (docs/conventions.md §4).

    Parameters
    ----------
    weights
        Shape (..., 3).
    uvs
        Shape (3,) for a scalar attribute, or (..., 3, k) for k-vectors (e.g. uv with k = 2);
        leading axes broadcast against those of ``weights``.

    Returns
    -------
    ndarray
        Shape (...,) for (3,) attributes, else (..., k).

    Raises
    ------
    DomainError
        Wrong shapes or non-finite values.

    Examples
    --------
    >>> interpolate([0.5, 0.25, 0.25], [[0, 0], [1, 0], [0, 1]]).tolist()
    [0.25, 0.25]
    """
    w = np.asarray(weights, dtype=np.float64)
    q = np.asarray(uvs, dtype=np.float64)
    if w.ndim == 0 or w.shape[-1] != 3:
        raise DomainError(f"The weights must have shape (..., 3), not {w.shape}.")
    if not (np.all(np.isfinite(w)) and np.all(np.isfinite(q))):
        raise DomainError("The weights and attributes must be finite numbers.")
    if q.ndim == 1:
        if q.shape != (3,):
            raise DomainError(f"Scalar attributes must have shape (3,), not {q.shape}.")
        return np.asarray(np.sum(w * q, axis=-1), dtype=np.float64)
    if q.shape[-2] != 3:
        raise DomainError(f"The attributes must have shape (3,) or (..., 3, k), not {q.shape}.")
    return np.asarray(np.sum(w[..., :, None] * q, axis=-2), dtype=np.float64)


# --------------------------------------------------------------------------------------------
# Wrapping: coordinate space and index space (docs/conventions.md §5)
# --------------------------------------------------------------------------------------------


def _mirror_float(s: NDArray[np.float64], mode: Wrap) -> NDArray[np.float64]:
    """Mirror step of the mirrored modes, s' in [0, 1] (no edge clamp yet).

    MIRRORED_REPEAT: the triangle wave |s − 2·round(s/2)|, which equals the rule of
    docs/conventions.md (f = ⌊s⌋; s − f if f even, else 1 − (s − f)) and is computed exactly in
    float64 (s/2 and the subtraction are exact, Sterbenz). MIRROR_CLAMP_TO_EDGE: min(|s|, 1).
    """
    if mode is Wrap.MIRRORED_REPEAT:
        return np.asarray(np.abs(s - 2.0 * np.round(s / 2.0)), dtype=np.float64)
    return np.asarray(np.minimum(np.abs(s), 1.0), dtype=np.float64)


def _mirror_exact(s: Fraction, mode: Wrap) -> Fraction:
    if mode is Wrap.MIRRORED_REPEAT:
        f = math.floor(s)
        r = s - f
        return r if f % 2 == 0 else 1 - r
    return min(abs(s), Fraction(1))


def wrap_coord(s: ArrayLike, mode: Wrap | str, w: int) -> NDArray[np.float64]:
    """Wrap a normalised texture coordinate in coordinate space (docs/conventions.md §5 table).

    ============================  ==============================================================
    REPEAT                        s − ⌊s⌋, in [0, 1) (a tiny negative s whose s − ⌊s⌋ rounds
                                  to 1.0 returns the largest float below 1)
    MIRRORED_REPEAT               f = ⌊s⌋; s − f if f even, else 1 − (s − f); in [0, 1]
                                  (computed exactly as a triangle wave)
    CLAMP_TO_EDGE                 clamp to [1/(2w), 1 − 1/(2w)]
    CLAMP_TO_BORDER               s unchanged: texel selection decides the border
    MIRROR_CLAMP_TO_EDGE          mirror once (|s|), then clamp like CLAMP_TO_EDGE
    ============================  ==============================================================

    Parameters
    ----------
    s
        Coordinates (any shape), finite.
    mode
        A :class:`Wrap` or a name accepted by :meth:`Wrap.parse`.
    w
        Texture size along this axis, ≥ 1.

    Returns
    -------
    ndarray, float64, same shape as s.

    Examples
    --------
    >>> wrap_coord([1.25, -0.25], Wrap.MIRRORED_REPEAT, 4).tolist()
    [0.75, 0.25]
    """
    m = _wrap(mode)
    n = _size(w)
    x = _float_coords(s)
    lo, hi = 1.0 / (2 * n), 1.0 - 1.0 / (2 * n)
    if m is Wrap.REPEAT:
        r = x - np.floor(x)
        return np.asarray(np.where(r >= 1.0, np.nextafter(1.0, 0.0), r), dtype=np.float64)
    if m is Wrap.MIRRORED_REPEAT:
        return _mirror_float(x, m)
    if m is Wrap.CLAMP_TO_EDGE:
        return np.asarray(np.clip(x, lo, hi), dtype=np.float64)
    if m is Wrap.CLAMP_TO_BORDER:
        return np.array(x, dtype=np.float64)
    return np.asarray(np.clip(np.abs(x), lo, hi), dtype=np.float64)


def wrap_coord_exact(s: ExactLike, mode: Wrap | str, w: int) -> Fraction:
    """Exact twin of :func:`wrap_coord` for one coordinate (docs/conventions.md §5 table).

    Parameters
    ----------
    s
        Anything :func:`as_fraction` accepts (``"0.29"``, ``Fraction(1, 3)``, ...).
    mode, w
        As for :func:`wrap_coord`.

    Returns
    -------
    Fraction
        REPEAT in [0, 1), MIRRORED_REPEAT in [0, 1], the clamped modes in
        [1/(2w), 1 − 1/(2w)], CLAMP_TO_BORDER unchanged.

    Examples
    --------
    >>> wrap_coord_exact("-0.2", "repeat", 4), wrap_coord_exact("1", "mirrored_repeat", 4)
    (Fraction(4, 5), Fraction(1, 1))
    """
    m = _wrap(mode)
    n = _size(w)
    x = as_fraction(s)
    lo, hi = Fraction(1, 2 * n), 1 - Fraction(1, 2 * n)
    if m is Wrap.REPEAT:
        return x - math.floor(x)
    if m is Wrap.MIRRORED_REPEAT:
        return _mirror_exact(x, m)
    if m is Wrap.CLAMP_TO_EDGE:
        return min(max(x, lo), hi)
    if m is Wrap.CLAMP_TO_BORDER:
        return x
    return min(max(abs(x), lo), hi)


def _wrap_index_array(i: NDArray[Any], n: int, m: Wrap) -> NDArray[np.int64]:
    """Vulkan index-space wrap on integer-valued arrays (int64, or float64 holding integers)."""
    if m is Wrap.REPEAT:
        r = np.mod(i, n)
    elif m is Wrap.MIRRORED_REPEAT:
        t = np.mod(i, 2 * n) - n
        r = (n - 1) - np.where(t >= 0, t, -(1 + t))
    elif m is Wrap.CLAMP_TO_EDGE:
        r = np.clip(i, 0, n - 1)
    elif m is Wrap.CLAMP_TO_BORDER:
        r = np.where((i < 0) | (i >= n), BORDER, i)
    else:
        r = np.clip(np.where(i >= 0, i, -(1 + i)), 0, n - 1)
    return np.asarray(r).astype(np.int64)


def wrap_index(i: ArrayLike, w: int, mode: Wrap | str) -> NDArray[np.int64]:
    """Wrap integer texel indices, as the Vulkan specification states it ("Wrapping Operation";
    docs/conventions.md §5). mod is floored (as Python's %), mirror(n) = n for n ≥ 0 else −(1 + n):

    ======================  ================================================
    REPEAT                  i mod w
    MIRRORED_REPEAT         (w − 1) − mirror((i mod 2w) − w)
    CLAMP_TO_EDGE           clamp(i, 0, w − 1)
    CLAMP_TO_BORDER         i if 0 ≤ i < w, else BORDER (= −1)
    MIRROR_CLAMP_TO_EDGE    clamp(mirror(i), 0, w − 1)
    ======================  ================================================

    Parameters
    ----------
    i
        Integer indices (any shape; int64 or integer-valued).
    w
        Texture size, ≥ 1.
    mode
        A :class:`Wrap` or its name.

    Returns
    -------
    ndarray, int64, same shape as i; BORDER marks the border colour.

    Raises
    ------
    DomainError
        Non-integer indices.

    Examples
    --------
    >>> wrap_index([-1, 4, 5], 4, Wrap.MIRRORED_REPEAT).tolist()
    [0, 3, 2]
    """
    m = _wrap(mode)
    n = _size(w)
    arr = np.asarray(i)
    if arr.dtype.kind not in "iub":
        as_float = np.asarray(arr, dtype=np.float64)
        if not np.all(np.isfinite(as_float)) or not np.all(as_float == np.floor(as_float)):
            raise DomainError("Texel indices must be whole numbers.")
        arr = as_float
    else:
        arr = arr.astype(np.int64)
    return _wrap_index_array(arr, n, m)


def wrap_index_exact(i: ExactLike, w: int, mode: Wrap | str) -> int:
    """Exact twin of :func:`wrap_index` for one index (Python int, any size).

    Parameters
    ----------
    i
        A whole number (int, or anything :func:`as_fraction` accepts with value an integer).
    w, mode
        As for :func:`wrap_index`.

    Returns
    -------
    int
        The wrapped index, or BORDER.

    Examples
    --------
    >>> wrap_index_exact(-1, 4, "repeat"), wrap_index_exact(-1, 4, "border")
    (3, -1)
    """
    m = _wrap(mode)
    n = _size(w)
    q = as_fraction(i)
    if q.denominator != 1:
        raise DomainError(f"A texel index must be a whole number, not {q}.")
    k = int(q)
    if m is Wrap.REPEAT:
        return k % n
    if m is Wrap.MIRRORED_REPEAT:
        t = (k % (2 * n)) - n
        return (n - 1) - (t if t >= 0 else -(1 + t))
    if m is Wrap.CLAMP_TO_EDGE:
        return min(max(k, 0), n - 1)
    if m is Wrap.CLAMP_TO_BORDER:
        return k if 0 <= k < n else BORDER
    return min(max(k if k >= 0 else -(1 + k), 0), n - 1)


# --------------------------------------------------------------------------------------------
# Texel selection (docs/conventions.md §5; OpenGL 4.6 §8.14.2)
# --------------------------------------------------------------------------------------------


def _scaled(x: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    with np.errstate(over="ignore"):
        y = x * n
    if not np.all(np.isfinite(y)):
        raise DomainError("The texture coordinate times the texture size is too large for float64.")
    return np.asarray(y, dtype=np.float64)


def nearest_texel(s: ArrayLike, w: int, mode: Wrap | str) -> NDArray[np.int64]:
    """GL_NEAREST texel index along one axis (docs/conventions.md §5), float64.

    Non-mirrored modes: i = ⌊s·w⌋, then :func:`wrap_index` (CLAMP_TO_EDGE clamps to
    [0, w − 1]; CLAMP_TO_BORDER gives BORDER for i < 0 or i ≥ w). Mirrored modes use the
    coordinate-space rule of ARB_texture_mirrored_repeat, as Mesa does: mirror s to s', then
    i = ⌊s'·w⌋ clamped to [0, w − 1] (the same as clamping s' to [1/(2w), 1 − 1/(2w)] first).
    See :func:`nearest_texel_index_space` for the Vulkan index-space variant.

    Float hazard (docs/conventions.md §5): s·w is rounded, so coordinates within rounding of a texel
    boundary can pick the neighbour (0.29·100 = 28.999999999999996 gives texel 28). Use
    :func:`nearest_texel_exact` for typed decimals.

    Parameters
    ----------
    s
        Coordinates (any shape), finite.
    w
        Texture size, ≥ 1.
    mode
        A :class:`Wrap` or its name.

    Returns
    -------
    ndarray, int64, shape of s; BORDER for the border colour.

    Examples
    --------
    >>> nearest_texel([1.3, -0.2, 2.9, -1.1], 4, Wrap.MIRRORED_REPEAT).tolist()
    [2, 0, 3, 3]
    """
    m = _wrap(mode)
    n = _size(w)
    x = _float_coords(s)
    if m in _MIRRORED_MODES:
        fi = np.floor(_scaled(_mirror_float(x, m), n))
        return np.asarray(np.clip(fi, 0, n - 1)).astype(np.int64)
    return _wrap_index_array(np.floor(_scaled(x, n)), n, m)


def nearest_texel_index_space(s: ArrayLike, w: int, mode: Wrap | str) -> NDArray[np.int64]:
    """GL_NEAREST texel by the index-space formula for every mode: i = ⌊s·w⌋ then
    :func:`wrap_index` (Vulkan "Wrapping Operation"). Same as :func:`nearest_texel` except for
    mirrored modes on exact texel boundaries (docs/conventions.md §5: w = 2, s = −0.5 gives 0 here,
    1 by the coordinate-space rule). For teaching the difference; answer keys use
    :func:`nearest_texel`.

    Examples
    --------
    >>> int(nearest_texel_index_space(-0.5, 2, "mirrored_repeat")), int(
    ...     nearest_texel(-0.5, 2, "mirrored_repeat"))
    (0, 1)
    """
    m = _wrap(mode)
    n = _size(w)
    return _wrap_index_array(np.floor(_scaled(_float_coords(s), n)), n, m)


def nearest_texel_exact(s: ExactLike, w: int, mode: Wrap | str) -> int:
    """Exact twin of :func:`nearest_texel` (coordinate-space rule for mirrored modes).

    Parameters
    ----------
    s
        Anything :func:`as_fraction` accepts; ``"0.29"`` is exactly 29/100.
    w, mode
        As for :func:`nearest_texel`.

    Returns
    -------
    int
        Texel index or BORDER.

    Examples
    --------
    >>> nearest_texel_exact("0.29", 100, Wrap.REPEAT), nearest_texel_exact(0.29, 100, "repeat")
    (29, 28)
    """
    m = _wrap(mode)
    n = _size(w)
    x = as_fraction(s)
    if m in _MIRRORED_MODES:
        return min(max(math.floor(_mirror_exact(x, m) * n), 0), n - 1)
    return wrap_index_exact(math.floor(x * n), n, m)


def nearest_texel_index_space_exact(s: ExactLike, w: int, mode: Wrap | str) -> int:
    """Exact twin of :func:`nearest_texel_index_space`: ⌊s·w⌋ then :func:`wrap_index_exact`.

    Examples
    --------
    >>> nearest_texel_index_space_exact("-1/2", 2, "mirrored_repeat")
    0
    """
    n = _size(w)
    return wrap_index_exact(math.floor(as_fraction(s) * n), n, _wrap(mode))


def linear_texels(
    s: ArrayLike, w: int, mode: Wrap | str
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
    """GL_LINEAR texel pair and weight along one axis (docs/conventions.md §5, OpenGL 4.6 §8.14.2).

    u = s·w − ½, i0 = ⌊u⌋, i1 = i0 + 1, α = u − i0 ∈ [0, 1); both indices go through
    :func:`wrap_index`; the filtered value is (1 − α)·τ[i0] + α·τ[i1]. For the mirrored modes
    u is computed from the mirrored coordinate s' (coordinate-space rule, see
    :func:`nearest_texel`), so u ∈ [−½, w − ½] and the index wrap only reflects −1 → 0 and
    w → w − 1. OpenGL 4.6 and Vulkan state the index-space form (u from the raw s, mirror the
    indices: :func:`linear_texels_index_space`). The triples can differ (in an odd mirror band
    i0 and i1 swap and α becomes 1 − α) but the filtered value is the same for every s, since
    LINEAR is continuous and the mirror maps texel centres onto texel centres.

    Returns
    -------
    (i0, i1, alpha)
        int64 index arrays (BORDER for the border colour under CLAMP_TO_BORDER) and the float64
        weight of i1, each with the shape of s.

    Examples
    --------
    >>> i0, i1, a = linear_texels(0.3, 4, Wrap.REPEAT)   # u = 1.2 − 0.5 = 0.7
    >>> int(i0), int(i1), round(float(a), 12)
    (0, 1, 0.7)
    """
    m = _wrap(mode)
    n = _size(w)
    x = _float_coords(s)
    base = _mirror_float(x, m) if m in _MIRRORED_MODES else x
    return _linear_from_u(_scaled(base, n) - float(LINEAR_TEXEL_OFFSET), n, m)


def linear_texels_index_space(
    s: ArrayLike, w: int, mode: Wrap | str
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
    """GL_LINEAR texels by the index-space form for every mode (OpenGL 4.6 §8.14.2 / Vulkan):
    u = s·w − ½ from the unwrapped s, then both indices through :func:`wrap_index`. Same as
    :func:`linear_texels` for non-mirrored modes; same filtered value for mirrored ones.

    Examples
    --------
    >>> [int(v) for v in linear_texels_index_space(1.3, 4, "mirrored_repeat")[:2]]
    [3, 2]
    """
    m = _wrap(mode)
    n = _size(w)
    return _linear_from_u(_scaled(_float_coords(s), n) - float(LINEAR_TEXEL_OFFSET), n, m)


def _linear_from_u(
    u: NDArray[np.float64], n: int, m: Wrap
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
    f = np.floor(u)
    alpha = u - f
    # For tiny negative u, u − ⌊u⌋ can round to 1.0: move to the next texel with weight 0.
    roll = alpha >= 1.0
    f = np.where(roll, f + 1.0, f)
    alpha = np.where(roll, 0.0, alpha)
    return (
        _wrap_index_array(f, n, m),
        _wrap_index_array(f + 1.0, n, m),
        np.asarray(alpha, dtype=np.float64),
    )


def linear_texels_exact(s: ExactLike, w: int, mode: Wrap | str) -> tuple[int, int, Fraction]:
    """Exact twin of :func:`linear_texels`: (i0, i1, α) with α a Fraction in [0, 1).

    Examples
    --------
    >>> linear_texels_exact("0.3", 4, "repeat")
    (0, 1, Fraction(7, 10))
    """
    m = _wrap(mode)
    n = _size(w)
    x = as_fraction(s)
    base = _mirror_exact(x, m) if m in _MIRRORED_MODES else x
    u = base * n - LINEAR_TEXEL_OFFSET
    f = math.floor(u)
    return wrap_index_exact(f, n, m), wrap_index_exact(f + 1, n, m), u - f


def _border_vector(border: ArrayLike, channels: int) -> NDArray[np.float64]:
    vec = np.atleast_1d(np.asarray(border, dtype=np.float64))
    if vec.ndim != 1 or not np.all(np.isfinite(vec)):
        raise DomainError("The border colour must be a finite number or a list of numbers.")
    if vec.size == 1:
        return np.full(channels, vec[0])
    if vec.size < channels:
        raise DomainError(
            f"The border colour has {vec.size} components but the texture has {channels} channels."
        )
    return vec[:channels]


def sample(
    texture: ArrayLike,
    s: ArrayLike,
    t: ArrayLike,
    *,
    wrap_s: Wrap | str,
    wrap_t: Wrap | str | None = None,
    filter: Filter | str = Filter.NEAREST,
    border: ArrayLike = (0.0, 0.0, 0.0, 0.0),
) -> NDArray[np.float64]:
    """Sample a texture at (s, t) with GL wrap modes and NEAREST or LINEAR filtering, no
    mip-maps (docs/conventions.md §5, OpenGL 4.6 §8.14.2).

    Column index from s (width W = shape[1]), row index from t (height H = shape[0]); row 0
    is at t = 0. NEAREST takes :func:`nearest_texel` per axis; LINEAR blends the four texels of
    :func:`linear_texels` per axis: (1−α)(1−β)τ[j0,i0] + α(1−β)τ[j0,i1] + (1−α)βτ[j1,i0] +
    αβτ[j1,i1]. A texel whose row or column is BORDER contributes the border colour.

    Parameters
    ----------
    texture
        Shape (H, W) or (H, W, C), finite numbers (computed in float64).
    s, t
        Coordinates, broadcast against each other.
    wrap_s, wrap_t
        Wrap modes; ``wrap_t`` defaults to ``wrap_s``.
    filter
        :class:`Filter` or its name.
    border
        Border colour as RGBA (as ``GL_TEXTURE_BORDER_COLOR``); a texture with C channels uses
        the first C components (an (H, W) texture uses the first), a single number fills all.

    Returns
    -------
    ndarray, float64
        Shape broadcast(s, t) for an (H, W) texture, broadcast(s, t) + (C,) otherwise.

    Examples
    --------
    >>> tex = [[0.0, 10.0], [20.0, 30.0]]
    >>> float(sample(tex, 0.75, 0.25, wrap_s="repeat"))
    10.0
    >>> float(sample(tex, 0.5, 0.5, wrap_s="clamp", filter="linear"))
    15.0
    """
    tex = np.asarray(texture, dtype=np.float64)
    if tex.ndim not in (2, 3) or tex.shape[0] < 1 or tex.shape[1] < 1:
        raise DomainError(f"A texture must have shape (H, W) or (H, W, C), not {tex.shape}.")
    if tex.ndim == 3 and tex.shape[2] < 1:
        raise DomainError("A texture must have at least one channel.")
    if not np.all(np.isfinite(tex)):
        raise DomainError("The texture contains NaN or infinity.")
    H, W = tex.shape[0], tex.shape[1]
    texels = tex if tex.ndim == 3 else tex[:, :, None]
    C = texels.shape[2]
    border_vec = _border_vector(border, C)
    ms = _wrap(wrap_s)
    mt = ms if wrap_t is None else _wrap(wrap_t)
    flt = Filter.parse(filter)
    ss, tt = np.broadcast_arrays(_float_coords(s, "s"), _float_coords(t, "t"))

    def fetch(j: NDArray[np.int64], i: NDArray[np.int64]) -> NDArray[np.float64]:
        valid = (i != BORDER) & (j != BORDER)
        vals = texels[np.where(valid, j, 0), np.where(valid, i, 0)]
        return np.asarray(np.where(valid[..., None], vals, border_vec), dtype=np.float64)

    if flt is Filter.NEAREST:
        out = fetch(nearest_texel(tt, H, mt), nearest_texel(ss, W, ms))
    else:
        i0, i1, a = linear_texels(ss, W, ms)
        j0, j1, b = linear_texels(tt, H, mt)
        a3, b3 = a[..., None], b[..., None]
        out = (
            (1 - a3) * (1 - b3) * fetch(j0, i0)
            + a3 * (1 - b3) * fetch(j0, i1)
            + (1 - a3) * b3 * fetch(j1, i0)
            + a3 * b3 * fetch(j1, i1)
        )
    return out if tex.ndim == 3 else out[..., 0]
