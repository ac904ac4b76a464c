"""Gouraud and Phong shading inside one triangle: interpolation at a pixel centre, exactly.

Implements docs/conventions.md §7 ("Gouraud and Phong shading") with the lighting of §1:

* In the image plane (window coordinates, w = 1) smooth interpolation is linear. The slides
  interpolate along the two edges that the scan line crosses, to the scan line's ends, and then
  along the scan line (:func:`scanline_interpolate`); that is the same as the barycentric
  weights of the pixel centre, λ_a = A(x, b, c)/A(a, b, c), … (§4, :func:`barycentric`).
  Mesa's smooth interpolation agrees with both (tests/test_gl_shading.py).
* Gouraud shading interpolates the vertex *colours*; Phong shading interpolates the vertex
  *normals* and normalises the result before lighting (N = n/|n|, §7: leaving it out is a real
  mistake).
* The lighting at a point: N·L (diffuse, clamped at 0) and the Phong highlight
  (R·E)^m with R = 2(N·L)N − L, 0 when N·L ≤ 0 (OpenGL 2.1 §2.14.1, the default of §1).

Every input is exact (int or :class:`fractions.Fraction`). Quantities with a square root are
kept as :class:`Surd` (q·√r with rational q, r), so a product with a rational stays exact and
:meth:`Surd.value` rounds once: a Fraction when r is a rational square, else the correctly
rounded float. Only the standard library is imported (no numpy needed here, no sympy).

Example
-------
>>> from fractions import Fraction as F
>>> tri = ((F(0), F(0)), (F(4), F(0)), (F(0), F(4)))
>>> barycentric(*tri, (F(1, 2), F(3, 2)))
(Fraction(1, 2), Fraction(1, 8), Fraction(3, 8))
>>> r = scanline_interpolate(tri, ((F(1),), (F(0),), (F(0),)), (F(1, 2), F(3, 2)))
>>> r.value, r.t
((Fraction(1, 2),), Fraction(1, 5))
>>> unit((F(1), F(1), F(0)))[0]
0.7071067811865476
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import cast

from cgtutor.errors import DegenerateTriangleError, DomainError, ZeroVectorError
from cgtutor.math.rational import EXACT_TYPES, as_exact, rational_sqrt, sum_of_products
from cgtutor.records import Record

__all__ = [
    "EdgePoint",
    "ScanlineResult",
    "Surd",
    "barycentric",
    "combine",
    "diffuse_cosine",
    "dot",
    "edge_function",
    "partial_areas",
    "scanline_edges",
    "scanline_interpolate",
    "specular_cosine",
    "specular_factor",
    "sqrt_float",
    "unit",
]

Pair = tuple[Fraction, Fraction]
Number = Fraction | float
#: A vector of exact numbers (a float is taken at its exact binary value).
Vec = Sequence[Fraction | float | int]

#: :func:`sqrt_float` works with an integer square root of at least this many bits, so the one
#: rounding to float64 (53 bits) is correct: the sticky bit lies below every rounding boundary.
SQRT_BITS = 64


def edge_function(p: Pair, q: Pair, x: Pair) -> Fraction:
    """E_pq(x) = (q − p) × (x − p): twice the signed area of p, q, x (conventions §3, §4)."""
    return (q[0] - p[0]) * (x[1] - p[1]) - (q[1] - p[1]) * (x[0] - p[0])


def partial_areas(a: Pair, b: Pair, c: Pair, x: Pair) -> tuple[Fraction, ...]:
    """(A(a, b, c), A(x, b, c), A(a, x, c), A(a, b, x)): the signed areas (halves of the edge
    functions) of the triangle and of the three sub-triangles at x (conventions §4)."""
    return tuple(
        edge_function(p, q, r) / 2 for p, q, r in ((a, b, c), (x, b, c), (a, x, c), (a, b, x))
    )


def barycentric(a: Pair, b: Pair, c: Pair, x: Pair) -> tuple[Fraction, Fraction, Fraction]:
    """The barycentric weights (λ_a, λ_b, λ_c) of x, exactly; they sum to 1 (conventions §4).

    Raises DegenerateTriangleError for a triangle of zero area.

    >>> from fractions import Fraction as F
    >>> barycentric((F(1), F(1)), (F(5), F(2)), (F(2), F(5)), (F(3), F(3)))
    (Fraction(1, 5), Fraction(2, 5), Fraction(2, 5))
    """
    A, A_a, A_b, A_c = partial_areas(a, b, c, x)
    if A == 0:
        raise DegenerateTriangleError(
            "The triangle has zero area (its corners are collinear), so it has no barycentric "
            "coordinates."
        )
    return A_a / A, A_b / A, A_c / A


def combine(weights: Sequence[Number], values: Sequence[Sequence[Number]]) -> tuple[Number, ...]:
    """Σ_k w_k · v_k, component by component (exact for Fractions)."""
    n = len(values[0])
    if len(weights) != len(values):
        raise ValueError("combine() needs one weight per value")
    if all(type(w) in EXACT_TYPES for w in weights) and all(
        type(c) in EXACT_TYPES for v in values for c in v
    ):
        exact = cast("Sequence[Sequence[Fraction | int]]", values)
        ws = cast("Sequence[Fraction | int]", weights)
        return tuple(sum_of_products(ws, [v[i] for v in exact]) for i in range(n))
    out = []
    for i in range(n):
        acc: Number = Fraction(0)
        for w, v in zip(weights, values):
            acc = acc + w * v[i]
        out.append(acc)
    return tuple(out)


# -- the slides' scan-line interpolation --------------------------------------------------------


class EdgePoint(Record):
    """Where the scan line meets the edge p → q (vertex indices, p the lower end): the
    parameter s = (y − p_y)/(q_y − p_y), the point's x = p_x + s·(q_x − p_x) and the value
    (1 − s)·V_p + s·V_q."""

    p: int
    q: int
    s: Fraction
    x: Fraction
    value: tuple[Number, ...]


class ScanlineResult(Record):
    """The slides' interpolation at x: the scan line's left and right ends on two edges, the
    weight t = (x − x_L)/(x_R − x_L) along it, and the value (1 − t)·V_L + t·V_R."""

    y: Fraction
    left: EdgePoint
    right: EdgePoint
    t: Fraction
    value: tuple[Number, ...]


def scanline_edges(tri: Sequence[Pair], y: Fraction) -> tuple[tuple[int, int], tuple[int, int]]:
    """The two edges (p, q), p the lower end, that the scan line at height y crosses, for a y
    strictly between the lowest and the highest corner. When the line runs through the middle
    corner, the long edge and the lower short edge (which ends in that corner) are taken.

    Raises DomainError when y is not strictly inside the triangle's height.
    """
    order = sorted(range(3), key=lambda k: (tri[k][1], k))
    lo, mid, hi = order
    if not tri[lo][1] < y < tri[hi][1]:
        raise DomainError("The scan line must run through the inside of the triangle.")
    long_edge = (lo, hi)
    if tri[lo][1] == tri[mid][1]:  # a horizontal bottom edge: the line crosses mid → hi
        return long_edge, (mid, hi)
    if tri[mid][1] == tri[hi][1]:  # a horizontal top edge
        return long_edge, (lo, mid)
    short = (lo, mid) if y <= tri[mid][1] else (mid, hi)
    return long_edge, short


def edge_point(
    tri: Sequence[Pair], values: Sequence[Sequence[Number]], p: int, q: int, y: Fraction
) -> EdgePoint:
    """Interpolate along the edge p → q to the scan line at height y (the edge's line is used
    beyond its ends too: that is an extrapolation)."""
    (px, py), (qx, qy) = tri[p], tri[q]
    if py == qy:
        raise DomainError("A horizontal edge does not meet a scan line in one point.")
    s = (y - py) / (qy - py)
    val = tuple((1 - s) * a + s * b for a, b in zip(values[p], values[q], strict=True))
    return EdgePoint(p=p, q=q, s=s, x=px + s * (qx - px), value=val)


def scanline_interpolate(
    tri: Sequence[Pair],
    values: Sequence[Sequence[Number]],
    x: Pair,
    edges: tuple[tuple[int, int], tuple[int, int]] | None = None,
) -> ScanlineResult:
    """The slides' Gouraud interpolation at x: along two edges to the scan line's ends, then
    along the scan line. ``edges`` overrides the pair of edges (a mistake's computation).

    Equals :func:`combine` (:func:`barycentric` (…), values) for the right edges.
    """
    y = x[1]
    e1, e2 = edges if edges is not None else scanline_edges(tri, y)
    m1, m2 = edge_point(tri, values, *e1, y), edge_point(tri, values, *e2, y)
    left, right = (m1, m2) if m1.x <= m2.x else (m2, m1)
    if left.x == right.x:
        raise DomainError("The scan line's ends coincide: there is no span to interpolate on.")
    t = (x[0] - left.x) / (right.x - left.x)
    val = tuple((1 - t) * a + t * b for a, b in zip(left.value, right.value, strict=True))
    return ScanlineResult(y=y, left=left, right=right, t=t, value=val)


# -- square roots, rounded once ----------------------------------------------------------------


def sqrt_float(r: Fraction) -> float:
    """The correctly rounded float64 of √r for a rational r ≥ 0.

    The integer square root N = ⌊√r · 2^k⌋ has at least :data:`SQRT_BITS` bits; a sticky bit
    (N + ½ when √r·2^k is not an integer) keeps the single rounding of Fraction → float correct.

    >>> sqrt_float(Fraction(2)) == 2 ** 0.5
    True
    """
    if r < 0:
        raise DomainError("A square root of a negative number is not real.")
    if r == 0:
        return 0.0
    p, q = r.numerator, r.denominator
    k = max(0, SQRT_BITS + (q.bit_length() - p.bit_length()) // 2 + 2)
    scaled = (p << (2 * k)) // q
    n = math.isqrt(scaled)
    inexact = n * n * q != p << (2 * k)
    return float(Fraction(2 * n + (1 if inexact else 0), 1 << (k + 1)))


class Surd(Record):
    """The number coef · √rad with rational coef and rad ≥ 0, kept exact."""

    coef: Fraction
    rad: Fraction = Fraction(1)

    def times(self, k: Fraction | int) -> Surd:
        return Surd(self.coef * k, self.rad)

    def value(self) -> Number:
        """A Fraction when √rad is rational, else the correctly rounded float."""
        root = rational_sqrt(self.rad)
        if root is not None:
            return self.coef * root
        if self.coef == 0:
            return Fraction(0)
        sign = 1.0 if self.coef > 0 else -1.0
        return sign * sqrt_float(self.coef * self.coef * self.rad)

    def positive(self) -> bool:
        return self.coef > 0 and self.rad > 0


def dot(a: Vec, b: Vec) -> Fraction:
    """a·b, exactly (a float is taken at its exact value)."""
    if len(a) != len(b):
        raise ValueError("dot() needs two vectors of one length")
    return sum_of_products([as_exact(x) for x in a], [as_exact(y) for y in b])


def _nonzero(v: Vec, what: str) -> Fraction:
    nn = dot(v, v)
    if nn == 0:
        raise ZeroVectorError(f"Cannot normalise {what}: it is the zero vector.")
    return nn


def unit_surds(n: Vec) -> tuple[Surd, ...]:
    """N = n/|n| as surds: n_i/|n| = (n_i/(n·n)) · √(n·n)."""
    nn = _nonzero(n, "the normal")
    return tuple(Surd(Fraction(c) / nn, nn) for c in n)


def unit(n: Vec) -> tuple[Number, ...]:
    """n/|n|, each component exact or correctly rounded (conventions §1, §7)."""
    return tuple(s.value() for s in unit_surds(n))


def diffuse_cosine(n: Vec, l: Vec, *, renormalize: bool = True) -> Surd:
    """N·L with L = l/|l| and N = n/|n| (``renormalize=False``: N = n as given, the mistake of
    conventions §7). Not clamped; the diffuse term is r_d ⊙ L_d · max(N·L, 0)."""
    ll = _nonzero(l, "the direction to the light")
    nl = dot(n, l)
    if not renormalize:
        return Surd(nl / ll, ll)
    t = _nonzero(n, "the normal") * ll
    return Surd(nl / t, t)


def specular_cosine(n: Vec, l: Vec, e: Vec, *, renormalize: bool = True) -> Surd:
    """R·E with R = 2(N·L)N − L, L = l/|l|, E = e/|e| and N = n/|n| (or n itself):
    R·E = (2(n·l)(n·e)/(n·n) − l·e) / (|l|·|e|)."""
    ll = _nonzero(l, "the direction to the light")
    ee = _nonzero(e, "the direction to the observer")
    nn = _nonzero(n, "the normal") if renormalize else Fraction(1)
    q = 2 * dot(n, l) * dot(n, e) / nn - dot(l, e)
    s = ll * ee
    return Surd(q / s, s)


def specular_factor(n: Vec, l: Vec, e: Vec, m: int, *, renormalize: bool = True) -> Surd:
    """max(R·E, 0)^m, and 0 when N·L ≤ 0 (OpenGL 2.1 §2.14.1, conventions §1). With a whole
    m, (q·√s)^m is again a surd: q^m·s^(m/2) for even m, q^m·s^((m−1)/2)·√s for odd m."""
    if isinstance(m, bool) or not isinstance(m, int) or m < 0:
        raise DomainError(f"The shininess must be a whole number ≥ 0, not {m!r}.")
    if dot(n, l) <= 0:
        return Surd(Fraction(0))
    c = specular_cosine(n, l, e, renormalize=renormalize)
    if c.coef <= 0:  # R·E ≤ 0: no highlight (the slides' "sonst 0"), for every m
        return Surd(Fraction(0))
    if m % 2 == 0:
        return Surd(c.coef**m * c.rad ** (m // 2))
    return Surd(c.coef**m * c.rad ** (m // 2), c.rad)
