"""How often the lighting model runs, and which pixels a triangle covers.

Two topics from the lecture's shading part:

* **Evaluation counts** (docs/conventions.md §2): flat shading evaluates the lighting model once per
  triangle, Gouraud shading once per vertex, Phong shading once per covered pixel (fragment).
  :func:`uv_sphere` and :func:`sphere_for_triangles` give the sizes of the slides' UV spheres.
* **Coverage** (docs/conventions.md §3): pixel ``(i, j)`` is covered when its centre
  ``(i + 1/2, j + 1/2)`` lies inside the triangle, with the top-left tie rule written for y-up
  window coordinates. :func:`coverage` decides every centre *exactly* with integer edge
  functions; :func:`coverage_float` is the textbook float64 version, kept for benchmarks and
  for showing where floating point goes wrong.

Only numpy and the standard library are imported here.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from decimal import Decimal
from enum import StrEnum
from fractions import Fraction
from typing import Any, TypeAlias

import numpy as np
import numpy.typing as npt

from cgtutor.errors import DomainError
from cgtutor.records import Record

__all__ = [
    "Coverage",
    "Shading",
    "SphereSize",
    "coverage",
    "coverage_float",
    "evaluations_per_triangle",
    "mesh_evaluations",
    "sphere_for_triangles",
    "uv_sphere",
]

# --------------------------------------------------------------------------------------------
# Named constants
# --------------------------------------------------------------------------------------------

#: Vertices of a triangle.
TRIANGLE_VERTICES = 3
#: Coordinates per vertex in window space (x, y).
WINDOW_DIMENSIONS = 2
#: Lighting evaluations per triangle for flat shading (docs/conventions.md §2).
FLAT_EVALUATIONS_PER_TRIANGLE = 1
#: Lighting evaluations per triangle for Gouraud shading: once per vertex (docs/conventions.md §2).
GOURAUD_EVALUATIONS_PER_TRIANGLE = TRIANGLE_VERTICES
#: Fewest slices of a UV sphere (two slices give a flat, degenerate "sphere").
MIN_SLICES = 3
#: Fewest rings (latitude bands) of a UV sphere: two polar fans, no middle band.
MIN_RINGS = 2
#: Mesa llvmpipe's sub-pixel grid: vertices are snapped to 1/256 pixel (docs/conventions.md §3).
MESA_SUBPIXEL_STEPS = 256
#: Largest value an int64 can hold; the exact path uses int64 numpy only below this bound.
INT64_MAX = np.iinfo(np.int64).max
#: Longest coordinate text accepted (untrusted input must not cost unbounded time).
MAX_COORDINATE_TEXT_LENGTH = 400
#: Largest decimal exponent accepted in text or ``Decimal`` input (1e±1000 is plenty: float64
#: ends near 1e308 and its smallest subnormal is about 5e-324).
MAX_DECIMAL_EXPONENT = 1000
#: The float path evaluates this many pixel centres at a time (bounds its memory use).
FLOAT_CHUNK_PIXELS = 1 << 20

# A decimal like "-12.5e-3" or a ratio of integers like "1/3" (no underscores, no eval).
_DECIMAL_TEXT = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE]([+-]?\d+))?")
_RATIO_TEXT = re.compile(r"[+-]?\d+/\d+")

#: What a single coordinate may be.
Coordinate: TypeAlias = int | Fraction | Decimal | str | float | np.integer | np.floating
#: Three vertices (x, y) in window coordinates, pixels, y up.
Triangle: TypeAlias = Sequence[Sequence[Coordinate]] | npt.NDArray[Any]


class Shading(StrEnum):
    """Shading methods of the lecture (docs/conventions.md §2).

    Example
    -------
    >>> Shading("gouraud") is Shading.GOURAUD
    True
    """

    FLAT = "flat"
    GOURAUD = "gouraud"
    PHONG = "phong"


# --------------------------------------------------------------------------------------------
# Evaluation counts (docs/conventions.md §2)
# --------------------------------------------------------------------------------------------


def _as_shading(shading: Shading | str) -> Shading:
    if isinstance(shading, Shading):
        return shading
    if isinstance(shading, str):
        try:
            return Shading(shading.strip().lower())
        except ValueError:
            pass
    choices = ", ".join(s.value for s in Shading)
    raise DomainError(f"Unknown shading method {shading!r}; choose one of {choices}.")


def _count(value: object, name: str, minimum: int = 0) -> int:
    """A whole number >= ``minimum`` (bools and floats are refused)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise DomainError(f"The {name} must be a whole number, not {value!r}.")
    number = int(value)
    if number < minimum:
        raise DomainError(f"The {name} must be at least {minimum}, not {number}.")
    return number


def evaluations_per_triangle(shading: Shading | str, covered_pixels: int | None = None) -> int:
    """Lighting-model evaluations needed to shade one triangle (docs/conventions.md §2).

    Parameters
    ----------
    shading
        :class:`Shading` member or its value (``"flat"``, ``"gouraud"``, ``"phong"``).
    covered_pixels
        Pixels (fragments) the triangle covers, e.g. ``coverage(...).count``. Required for
        Phong shading; for flat and Gouraud shading it is checked when given, then unused.

    Returns
    -------
    int
        1 for flat shading, 3 for Gouraud shading (once per vertex), ``covered_pixels`` for
        Phong shading (once per fragment).

    Raises
    ------
    DomainError
        Unknown shading; Phong shading without ``covered_pixels``; a negative or non-integer
        pixel count.

    Example
    -------
    >>> evaluations_per_triangle(Shading.GOURAUD)
    3
    >>> evaluations_per_triangle("phong", covered_pixels=69)
    69
    """
    method = _as_shading(shading)
    pixels = None if covered_pixels is None else _count(covered_pixels, "number of covered pixels")
    if method is Shading.FLAT:
        return FLAT_EVALUATIONS_PER_TRIANGLE
    if method is Shading.GOURAUD:
        return GOURAUD_EVALUATIONS_PER_TRIANGLE
    if pixels is None:
        raise DomainError(
            "Phong shading evaluates the lighting model once per covered pixel, "
            "so the number of covered pixels is needed."
        )
    return pixels


def mesh_evaluations(
    shading: Shading | str,
    *,
    triangles: int,
    vertices: int,
    covered_pixels: int | None = None,
    shared: bool = True,
) -> int:
    """Lighting-model evaluations needed to shade a whole mesh (docs/conventions.md §2).

    Parameters
    ----------
    shading
        :class:`Shading` member or its value.
    triangles
        Number of triangles (>= 0).
    vertices
        Number of distinct vertices the triangles use. A mesh with ``T >= 1`` triangles uses
        between 3 and ``3*T`` distinct vertices; with ``T = 0`` it uses none.
    covered_pixels
        Fragments the mesh produces *before* the depth test (every covered pixel of every
        triangle, hidden ones included). Required for Phong shading.
    shared
        Gouraud only: ``True`` when triangles share vertices (an indexed mesh, one evaluation
        per distinct vertex), ``False`` when every triangle has its own three vertices.

    Returns
    -------
    int
        Flat: ``triangles``. Gouraud: ``vertices`` if ``shared`` else ``3 * triangles``.
        Phong: ``covered_pixels``.

    Raises
    ------
    DomainError
        Unknown shading, negative or inconsistent counts, Phong without ``covered_pixels``.

    Example
    -------
    >>> sphere = uv_sphere(16, 9)
    >>> mesh_evaluations("gouraud", triangles=sphere.triangles, vertices=sphere.vertices)
    130
    >>> mesh_evaluations("gouraud", triangles=256, vertices=130, shared=False)
    768
    """
    method = _as_shading(shading)
    n_triangles = _count(triangles, "number of triangles")
    n_vertices = _count(vertices, "number of vertices")
    pixels = None if covered_pixels is None else _count(covered_pixels, "number of covered pixels")
    if n_triangles == 0 and n_vertices != 0:
        raise DomainError(
            f"A mesh without triangles uses no vertices, not {n_vertices}."
        ).with_german(f"Ein Netz ohne Dreiecke hat keine Eckpunkte, nicht {n_vertices}.")
    if n_triangles > 0 and not (TRIANGLE_VERTICES <= n_vertices <= TRIANGLE_VERTICES * n_triangles):
        raise DomainError(
            f"A mesh of {n_triangles} triangles uses between {TRIANGLE_VERTICES} and "
            f"{TRIANGLE_VERTICES * n_triangles} distinct vertices, not {n_vertices}."
        ).with_german(
            f"Ein Netz aus {n_triangles} Dreiecken hat zwischen {TRIANGLE_VERTICES} und "
            f"{TRIANGLE_VERTICES * n_triangles} verschiedene Eckpunkte, nicht {n_vertices}."
        )
    if method is Shading.FLAT:
        return n_triangles * FLAT_EVALUATIONS_PER_TRIANGLE
    if method is Shading.GOURAUD:
        return n_vertices if shared else GOURAUD_EVALUATIONS_PER_TRIANGLE * n_triangles
    if pixels is None:
        raise DomainError(
            "Phong shading evaluates the lighting model once per fragment, "
            "so the number of covered pixels (before the depth test) is needed."
        )
    return pixels


# --------------------------------------------------------------------------------------------
# UV spheres (docs/conventions.md §2)
# --------------------------------------------------------------------------------------------


class SphereSize(Record):
    """Size of a UV sphere with ``slices`` longitudes and ``rings`` latitude bands.

    ``vertices`` counts shared (indexed) vertices; ``unshared_vertices = 3 * triangles``
    counts one vertex per triangle corner.
    """

    slices: int
    rings: int
    triangles: int
    vertices: int
    unshared_vertices: int


def uv_sphere(slices: int, rings: int) -> SphereSize:
    """Triangle and vertex counts of a UV sphere (docs/conventions.md §2).

    The ``rings`` latitude bands are bounded by ``rings - 1`` circles of ``slices`` vertices
    plus the two poles; the two polar bands are triangle fans, every other band is
    ``slices`` quads of two triangles. Hence ``2*s*(r-1)`` triangles and ``s*(r-1) + 2``
    vertices.

    Parameters
    ----------
    slices
        Longitudes, at least 3.
    rings
        Latitude bands, at least 2.

    Raises
    ------
    DomainError
        Fewer than 3 slices or 2 rings, or non-integer counts.

    Example
    -------
    >>> uv_sphere(16, 9)
    SphereSize(slices=16, rings=9, triangles=256, vertices=130, unshared_vertices=768)
    """
    s = _count(slices, "number of slices", MIN_SLICES)
    r = _count(rings, "number of rings", MIN_RINGS)
    triangles = 2 * s * (r - 1)
    return SphereSize(
        slices=s,
        rings=r,
        triangles=triangles,
        vertices=s * (r - 1) + 2,
        unshared_vertices=TRIANGLE_VERTICES * triangles,
    )


def sphere_for_triangles(n: int) -> SphereSize:
    """The UV sphere with ``slices = 2*(rings - 1)`` that has exactly ``n`` triangles.

    With ``k = rings - 1`` such a sphere has ``2 * 2k * k = 4*k**2`` triangles, so ``n`` must
    be four times a square with ``k >= 2`` (16, 36, 64, ...). The slides' 256, 1024 and 16384
    triangles give s=16, r=9 / s=32, r=17 / s=128, r=65 (docs/conventions.md §2).

    Raises
    ------
    DomainError
        No such sphere has exactly ``n`` triangles.

    Example
    -------
    >>> sphere_for_triangles(1024)
    SphereSize(slices=32, rings=17, triangles=1024, vertices=514, unshared_vertices=3072)
    """
    count = _count(n, "number of triangles", 1)
    k = math.isqrt(count // 4)
    if count % 4 != 0 or 4 * k * k != count or 2 * k < MIN_SLICES:
        raise DomainError(
            f"No UV sphere with slices = 2*(rings - 1) has exactly {count} triangles; "
            "such spheres have 4*k**2 triangles for k = 2, 3, 4, ... (16, 36, 64, ..., 256)."
        )
    return uv_sphere(2 * k, k + 1)


# --------------------------------------------------------------------------------------------
# Coverage (docs/conventions.md §3)
# --------------------------------------------------------------------------------------------


class Coverage(Record):
    """The pixels a triangle covers.

    Attributes
    ----------
    mask
        Read-only ``bool`` array of shape ``(height, width)`` indexed ``mask[j, i]``: row ``j``
        is the pixel row with centre ``y = j + 1/2`` counted from the *bottom* (y up), column
        ``i`` has centre ``x = i + 1/2``. Print it with ``mask[::-1]`` to see it upright.
    count
        Number of covered pixels (``mask.sum()``).

    Instances compare by identity: numpy arrays have no single truth value.
    """

    mask: npt.NDArray[np.bool_]
    count: int

    __eq__ = object.__eq__
    __hash__ = object.__hash__


def _fraction(value: object) -> Fraction:
    """One coordinate as an exact Fraction (no eval; bounded cost for untrusted text)."""
    if isinstance(value, bool):
        raise DomainError(f"A coordinate must be a number, not the truth value {value!r}.")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, int | np.integer):
        return Fraction(int(value))
    if isinstance(value, float | np.floating):
        number = float(value)
        if not math.isfinite(number):
            raise DomainError(f"A coordinate must be a finite number, not {number!r}.")
        return Fraction(number)  # exact: every finite float is a dyadic rational
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise DomainError(f"A coordinate must be a finite number, not {value!r}.")
        if abs(value.as_tuple().exponent) > MAX_DECIMAL_EXPONENT:  # type: ignore[arg-type]
            raise DomainError(
                f"The coordinate {value} has an exponent beyond ±{MAX_DECIMAL_EXPONENT}."
            )
        return Fraction(value)
    if isinstance(value, str):
        text = value.strip()
        if len(text) > MAX_COORDINATE_TEXT_LENGTH:
            raise DomainError(
                f"A coordinate written as text may have at most "
                f"{MAX_COORDINATE_TEXT_LENGTH} characters."
            )
        decimal_match = _DECIMAL_TEXT.fullmatch(text)
        if decimal_match is not None:
            exponent = decimal_match.group(1)
            if exponent is not None and abs(int(exponent)) > MAX_DECIMAL_EXPONENT:
                raise DomainError(
                    f"The coordinate {text!r} has an exponent beyond ±{MAX_DECIMAL_EXPONENT}."
                )
            return Fraction(text)
        if _RATIO_TEXT.fullmatch(text) is not None:
            if int(text.split("/")[1]) == 0:
                raise DomainError(f"The coordinate {text!r} divides by zero.")
            return Fraction(text)
        raise DomainError(
            f"The coordinate {value!r} is not a number; write a decimal like 0.5 or a "
            "fraction like 1/3."
        )
    raise DomainError(f"A coordinate must be a number, not {type(value).__name__} {value!r}.")


def _parse_triangle(vertices: Triangle) -> list[tuple[Fraction, Fraction]]:
    """Three (x, y) vertices as exact Fractions."""
    if isinstance(vertices, str | bytes):
        raise DomainError("A triangle must be given as three (x, y) vertices, not as text.")
    try:
        points: list[Any] = list(vertices)
    except TypeError:
        raise DomainError(
            f"A triangle must be given as three (x, y) vertices, not {vertices!r}."
        ) from None
    if len(points) != TRIANGLE_VERTICES:
        raise DomainError(f"A triangle has three vertices; {len(points)} were given.")
    parsed = []
    for point in points:
        if isinstance(point, str | bytes):
            raise DomainError(f"A vertex must be an (x, y) pair, not the text {point!r}.")
        try:
            coords = list(point)
        except TypeError:
            raise DomainError(f"A vertex must be an (x, y) pair, not {point!r}.") from None
        if len(coords) != WINDOW_DIMENSIONS:
            raise DomainError(
                f"A vertex in window coordinates has two coordinates (x, y), not {point!r}."
            )
        parsed.append((_fraction(coords[0]), _fraction(coords[1])))
    return parsed


def _viewport(width: object, height: object) -> tuple[int, int]:
    return _count(width, "viewport width", 1), _count(height, "viewport height", 1)


def _snap(value: Fraction, steps: int) -> Fraction:
    # round() on a Fraction rounds half to even, like _mm_cvtps_epi32 in Mesa's SSE setup.
    return Fraction(round(value * steps), steps)


def _empty(width: int, height: int) -> Coverage:
    mask = np.zeros((height, width), dtype=bool)
    mask.flags.writeable = False
    return Coverage(mask=mask, count=0)


def _ceil_div(numerator: Any, denominator: Any) -> Any:
    """Ceiling of numerator / denominator (denominator > 0), for ints or integer arrays."""
    return -((-numerator) // denominator)


def coverage(vertices: Triangle, width: int, height: int, *, snap: int | None = None) -> Coverage:
    """Pixels whose centres lie inside a triangle, decided exactly (docs/conventions.md §3).

    Pixel ``(i, j)`` is the square ``[i, i+1) x [j, j+1)`` in window coordinates (y up); it
    is covered when its centre ``(i + 1/2, j + 1/2)`` is inside. A centre exactly on an edge
    follows Mesa's rule (Direct3D's top-left rule in y-up form): with the triangle ordered
    counter-clockwise, it counts when that edge runs downward (a left edge) or horizontally
    to the right (a bottom edge). So two triangles sharing an edge never both cover a pixel
    and never both miss one. Winding does not matter (no culling); a zero-area triangle
    covers nothing.

    Method: every coordinate becomes an exact :class:`~fractions.Fraction`; all coordinates
    are multiplied by ``2*D`` (``D`` the least common denominator, ``2`` for the half-pixel
    centres), giving integers. For each pixel row inside the triangle's bounding box
    (clipped to the viewport) the covered span ``lo <= i <= hi`` follows from the three
    integer edge functions by floor division, vectorised over the rows. The arithmetic is
    int64 when ``8*B**2 + 1 <= 2**63 - 1`` for ``B`` the largest scaled magnitude involved
    (so no intermediate can overflow), else exact Python integers (numpy object arrays).

    Parameters
    ----------
    vertices
        Three ``(x, y)`` vertices in pixels. Each coordinate is an ``int``, ``Fraction``,
        ``Decimal``, ``float`` (used exactly as the binary value it holds) or a string like
        ``"0.1"``, ``"-2.5e-3"`` or ``"1/3"`` (parsed exactly, never evaluated).
    width, height
        Viewport size in pixels, each at least 1.
    snap
        If given, first round each coordinate to the nearest multiple of ``1/snap``, ties to
        even (``snap=256`` models Mesa llvmpipe, whose SSE setup converts
        ``(x - 1/2) * 256`` with ``_mm_cvtps_epi32``, round half to even; subtracting the
        half pixel shifts by 128 steps, an even number, so the ties go the same way).
        Mesa rounds in float32 after converting the input to float32; this function rounds
        the exact value.

    Returns
    -------
    Coverage
        ``mask`` of shape ``(height, width)`` indexed ``[j, i]`` (row ``j`` from the bottom)
        and ``count``.

    Raises
    ------
    DomainError
        Not three ``(x, y)`` vertices; a coordinate that is not a finite number; a viewport
        size or ``snap`` that is not a positive integer.

    Example
    -------
    >>> coverage([(0, 0), (5, 0), (5, 5)], 5, 5).count
    15
    >>> coverage([("0.5", "0.5"), ("6.5", "0.5"), ("0.5", "6.5")], 8, 8).count
    21
    """
    w, h = _viewport(width, height)
    points = _parse_triangle(vertices)
    if snap is not None:
        steps = _count(snap, "snap grid (steps per pixel)", 1)
        points = [(_snap(x, steps), _snap(y, steps)) for x, y in points]

    D = math.lcm(*(c.denominator for point in points for c in point))
    S = 2 * D
    X = [int(x * S) for x, _ in points]
    Y = [int(y * S) for _, y in points]

    area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0])
    if area2 == 0:
        return _empty(w, h)
    if area2 < 0:  # make it counter-clockwise; coverage does not depend on winding
        X[1], X[2] = X[2], X[1]
        Y[1], Y[2] = Y[2], Y[1]

    # Bounding box of the centres, D*(2i+1) in [min X, max X], clipped to the viewport.
    i0 = max(0, _ceil_div(min(X) - D, S))
    i1 = min(w - 1, (max(X) - D) // S)
    j0 = max(0, _ceil_div(min(Y) - D, S))
    j1 = min(h - 1, (max(Y) - D) // S)
    if i0 > i1 or j0 > j1:
        return _empty(w, h)

    # Largest magnitude any term can reach: |dx|, |dy| <= 2B, |py - Ya| <= 2B, so each
    # numerator below is at most 4B^2 + 2B^2 + 2B^2 + 1.
    B = max(*(abs(v) for v in X + Y), D * (2 * max(w, h) + 1))
    dtype: type[Any] = np.int64 if 8 * B * B + 1 <= INT64_MAX else object

    rows = np.arange(j0, j1 + 1, dtype=np.int64)
    if dtype is object:
        rows = rows.astype(object)
    py = D * (2 * rows + 1)
    lo = np.full(rows.shape, i0, dtype=dtype)
    hi = np.full(rows.shape, i1, dtype=dtype)
    row_ok = np.ones(rows.shape, dtype=bool)

    for k in range(TRIANGLE_VERTICES):
        xa, ya = X[k], Y[k]
        xb, yb = X[(k + 1) % TRIANGLE_VERTICES], Y[(k + 1) % TRIANGLE_VERTICES]
        dx, dy = xb - xa, yb - ya
        # E(px, py) = dx*(py - ya) - dy*(px - xa) > 0 inside; on the edge (E = 0) the centre
        # counts for a left edge (dy < 0) or a bottom edge (dy = 0, dx > 0): need E >= t.
        t = 0 if (dy < 0 or (dy == 0 and dx > 0)) else 1
        along = dx * (py - ya)
        if dy == 0:
            row_ok &= along >= t
        elif dy < 0:
            # E = along + a*(px - xa) >= t with a = -dy, px = S*i + D  =>  a*S*i >= N
            a = -dy
            lo = np.maximum(lo, _ceil_div(t - along + a * xa - a * D, a * S))
        else:
            # E = along - dy*(px - xa) >= t  =>  dy*S*i <= M
            hi = np.minimum(hi, (along + dy * xa - dy * D - t) // (dy * S))

    # Clip into [i0, i1 + 1] and [i0 - 1, i1] so both fit int64 even from object arrays.
    lo64 = np.minimum(lo, i1 + 1).astype(np.int64)
    hi64 = np.maximum(hi, i0 - 1).astype(np.int64)
    lengths = np.where(row_ok, np.maximum(hi64 - lo64 + 1, 0), 0)

    mask = np.zeros((h, w), dtype=bool)
    for row, start, length in zip(range(j0, j1 + 1), lo64.tolist(), lengths.tolist(), strict=True):
        if length > 0:
            mask[row, start : start + length] = True
    mask.flags.writeable = False
    return Coverage(mask=mask, count=int(lengths.sum()))


def coverage_float(vertices: Triangle, width: int, height: int) -> Coverage:
    """Coverage by the textbook float64 edge functions: no exactness guarantee.

    Same conventions as :func:`coverage` (docs/conventions.md §3: pixel centres, top-left tie rule
    in y-up form, either winding, zero area covers nothing), but the vertices are rounded to
    float64 and the edge functions ``E = dx*(y - ya) - dy*(x - xa)`` are evaluated in float64
    at every pixel centre of the clipped bounding box. Rounding can flip the sign of ``E`` for
    centres on or very near an edge (decimal vertices such as 0.1 are not even representable),
    so results may differ from :func:`coverage`. Kept for benchmarks and demonstrations.

    Parameters
    ----------
    vertices
        Three ``(x, y)`` vertices; same accepted types as :func:`coverage` (converted to the
        nearest float64).
    width, height
        Viewport size in pixels, each at least 1.

    Returns
    -------
    Coverage

    Raises
    ------
    DomainError
        As :func:`coverage`; also when a coordinate is too large for float64.

    Example
    -------
    >>> coverage_float([(0, 0), (5, 0), (5, 5)], 5, 5).count
    15
    """
    w, h = _viewport(width, height)
    points = []
    for x, y in _parse_triangle(vertices):
        try:
            points.append((float(x), float(y)))
        except OverflowError:
            raise DomainError(
                "A coordinate is too large for a float64; use coverage() instead."
            ) from None
    (x0, y0), (x1, y1), (x2, y2) = points
    area2 = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if not area2 or not math.isfinite(area2):
        return _empty(w, h)
    if area2 < 0:
        points[1], points[2] = points[2], points[1]

    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    i0 = max(0, math.ceil(min(xs) - 0.5))
    i1 = min(w - 1, math.floor(max(xs) - 0.5))
    j0 = max(0, math.ceil(min(ys) - 0.5))
    j1 = min(h - 1, math.floor(max(ys) - 0.5))
    mask = np.zeros((h, w), dtype=bool)
    if i0 <= i1 and j0 <= j1:
        px = np.arange(i0, i1 + 1, dtype=np.float64) + 0.5
        chunk = max(1, FLOAT_CHUNK_PIXELS // px.size)
        edges = []
        for k in range(TRIANGLE_VERTICES):
            (xa, ya), (xb, yb) = points[k], points[(k + 1) % TRIANGLE_VERTICES]
            dx, dy = xb - xa, yb - ya
            edges.append((xa, ya, dx, dy, dy < 0 or (dy == 0 and dx > 0)))
        for start in range(j0, j1 + 1, chunk):
            stop = min(j1 + 1, start + chunk)
            py = (np.arange(start, stop, dtype=np.float64) + 0.5)[:, None]
            inside = np.ones((stop - start, px.size), dtype=bool)
            for xa, ya, dx, dy, included in edges:
                with np.errstate(over="ignore", invalid="ignore"):  # inf/nan: sign is lost
                    E = dx * (py - ya) - dy * (px - xa)
                inside &= (E >= 0) if included else (E > 0)
            mask[start:stop, i0 : i1 + 1] = inside
    mask.flags.writeable = False
    return Coverage(mask=mask, count=int(mask.sum()))
