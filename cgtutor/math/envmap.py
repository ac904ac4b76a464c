"""Environment mapping: the reflection vector, the cube-map face and (s, t), the sphere map.

Implements docs/conventions.md §7 ("Cube maps", "Reflection vector"), following the OpenGL 4.6
specification §8.13 "Cube Map Texture Selection" (Table 8.19: the major axis direction picks the
face, then (sc, tc, ma) per face and s = ½(sc/|ma| + 1), t = ½(tc/|ma| + 1)) and, for the sphere
map, OpenGL 1.x's texture-coordinate generation GL_SPHERE_MAP (OpenGL 2.1 §2.11.4, equation 2.39,
in eye space): m = 2·√(r_x² + r_y² + (r_z + 1)²), s = r_x/m + ½, t = r_y/m + ½.

The reflection vector: with E the unit vector from the surface point to the eye and N the unit
normal, R = 2(N·E)N − E (the slides' form). GLSL's ``reflect(I, N) = I − 2(N·I)N`` takes the
incident direction I = −E and gives the same R.

OpenGL leaves ties between axes (|r_x| = |r_y| ≥ |r_z| …) to the implementation. The rule
used here is Mesa's (docs/conventions.md §7): z wins when |r_z| ≥ max(|r_x|, |r_y|); otherwise
x, but only if |r_x| > |r_y|; otherwise y. So |x| = |y| gives ±Y and all three equal give ±Z.

Faces are written ``+X``, ``-X``, …; in answer keys a face is the signed axis number
(:data:`FACE_CODES`: +X = 1, −X = −1, +Y = 2, −Y = −2, +Z = 3, −Z = −3), so no face is 0.
Their order in GL (GL_TEXTURE_CUBE_MAP_POSITIVE_X + k) is :data:`FACES`.

Everything is exact (:class:`fractions.Fraction`) where the inputs are: the direction of R is
rational for rational N and E of any length (:func:`reflect_direction`: R = d/|E| with
d = 2(N·E)/|N|²·N − E), so the face (the major axis of d) and the cube map's s and t (ratios of
d's components) never need a square root. R itself is exact when |E| is rational, else each
component d_k/|E| is a correctly rounded float (:func:`surd_quotient`). The sphere map's m is
irrational in general: a correctly rounded float (of R to :data:`SQRT_DIGITS` digits,
:func:`unit_approx`, where R is irrational).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import TypeAlias

from cgtutor.errors import DomainError
from cgtutor.math.rational import rational_sqrt

__all__ = [
    "CUBE_TABLE",
    "FACES",
    "FACE_CODES",
    "cube_coords",
    "cube_texel",
    "dot",
    "face_code",
    "face_name",
    "major_axis",
    "rational_sqrt",
    "reflect",
    "reflect_direction",
    "reflect_unit",
    "reflected",
    "sphere_map",
    "sqrt_number",
    "surd_quotient",
    "unit",
    "unit_approx",
]

Number: TypeAlias = Fraction | float
Vec: TypeAlias = tuple[Fraction, Fraction, Fraction]

#: The six faces in GL's order (GL_TEXTURE_CUBE_MAP_POSITIVE_X + k, k = 0 … 5).
FACES: tuple[str, ...] = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")
#: A face's code in answer keys: the signed axis number (x = 1, y = 2, z = 3).
FACE_CODES: dict[str, int] = {"+X": 1, "-X": -1, "+Y": 2, "-Y": -2, "+Z": 3, "-Z": -3}
_NAMES = {v: k for k, v in FACE_CODES.items()}

#: OpenGL 4.6 Table 8.19: face code -> (sc, tc, ma) as (axis index, sign) pairs.
CUBE_TABLE: dict[int, tuple[tuple[int, int], tuple[int, int], tuple[int, int]]] = {
    1: ((2, -1), (1, -1), (0, 1)),  # +X: sc = −rz, tc = −ry, ma = rx
    -1: ((2, 1), (1, -1), (0, 1)),  # −X: sc = +rz, tc = −ry, ma = rx
    2: ((0, 1), (2, 1), (1, 1)),  # +Y: sc = +rx, tc = +rz, ma = ry
    -2: ((0, 1), (2, -1), (1, 1)),  # −Y: sc = +rx, tc = −rz, ma = ry
    3: ((0, 1), (1, -1), (2, 1)),  # +Z: sc = +rx, tc = −ry, ma = rz
    -3: ((0, -1), (1, -1), (2, 1)),  # −Z: sc = −rx, tc = −ry, ma = rz
}

#: Decimal digits of the rational approximation behind a correctly rounded square root.
SQRT_DIGITS = 40


def face_name(code: int) -> str:
    """``'+X'`` … ``'-Z'`` for a face code.

    >>> face_name(-3)
    '-Z'
    """
    if code not in _NAMES:
        raise DomainError(f"{code!r} is not a cube-map face code (±1, ±2, ±3).")
    return _NAMES[code]


def face_code(name: str) -> int:
    """The code of ``'+X'`` … ``'-Z'`` (also ``'px'`` … ``'nz'``, ``'−x'``; any case).

    >>> face_code("nz"), face_code("+y"), face_code("−X")
    (-3, 2, -1)
    """
    key = name.strip().upper().replace("−", "-").replace(" ", "")
    if len(key) == 2 and key[0] in "PN" and key[1] in "XYZ":
        key = ("+" if key[0] == "P" else "-") + key[1]
    if key not in FACE_CODES:
        raise DomainError(f"{name!r} is not a cube-map face (+X, -X, +Y, -Y, +Z, -Z).")
    return FACE_CODES[key]


def dot(a: Sequence[Fraction], b: Sequence[Fraction]) -> Fraction:
    """a·b, exactly."""
    return sum((Fraction(x) * Fraction(y) for x, y in zip(a, b, strict=True)), Fraction(0))


def sqrt_number(q: Fraction) -> Number:
    """√q exactly when rational, else the float nearest to it (computed from an integer square
    root to :data:`SQRT_DIGITS` digits, so the float is correctly rounded).

    >>> sqrt_number(Fraction(25, 16)), sqrt_number(Fraction(2))
    (Fraction(5, 4), 1.4142135623730951)
    """
    if q < 0:
        raise DomainError("A square root of a negative number.")
    exact = rational_sqrt(q)
    if exact is not None:
        return exact
    return float(_sqrt_approx(Fraction(q)))


def _sqrt_approx(q: Fraction) -> Fraction:
    """√q to :data:`SQRT_DIGITS` decimal digits (rounded down), exactly as a Fraction."""
    root = math.isqrt(q.numerator * q.denominator * 10 ** (2 * SQRT_DIGITS))
    return Fraction(root, q.denominator * 10**SQRT_DIGITS)


def surd_quotient(p: Fraction, q: Fraction) -> Number:
    """p/√q (q > 0): exact when √q is rational, else the float nearest to it (its sign is p's;
    |p|/√q = √(p²/q) from an integer square root to :data:`SQRT_DIGITS` digits).

    >>> surd_quotient(Fraction(3), Fraction(9, 4)), surd_quotient(Fraction(-1), Fraction(2))
    (Fraction(2, 1), -0.7071067811865476)
    """
    p, q = Fraction(p), Fraction(q)
    if q <= 0:
        raise DomainError("A division by the square root of a number that is not positive.")
    root = rational_sqrt(q)
    if root is not None:
        return p / root
    if p == 0:
        return 0.0
    mag = float(_sqrt_approx(p * p / q))
    return mag if p > 0 else -mag


def reflect_direction(n: Sequence[Fraction], e: Sequence[Fraction]) -> Vec:
    """d = 2(N·E)/|N|²·N − E: the direction of the unit reflection vector R = d/|E|, exact for
    rational N ≠ 0 and E of any length (R̂ = 2(N̂·Ê)N̂ − Ê = (2(N·E)N/|N|² − E)/|E|).

    >>> reflect_direction((0, 1, 1), (1, 2, 3))
    (Fraction(-1, 1), Fraction(3, 1), Fraction(2, 1))
    """
    nn = tuple(Fraction(x) for x in n)
    ee = tuple(Fraction(x) for x in e)
    n2 = dot(nn, nn)
    if n2 == 0 or dot(ee, ee) == 0:
        raise DomainError("N and E must not be the zero vector.")
    k = 2 * dot(nn, ee) / n2
    return (k * nn[0] - ee[0], k * nn[1] - ee[1], k * nn[2] - ee[2])


def reflected(n: Sequence[Fraction], e: Sequence[Fraction]) -> tuple[Number, Number, Number]:
    """The unit reflection vector R = 2(N̂·Ê)N̂ − Ê for rational N ≠ 0 and E of any length:
    exact when |E| is rational, else correctly rounded floats.

    >>> reflected((0, 0, 2), (2, 3, 6))
    (Fraction(-2, 7), Fraction(-3, 7), Fraction(6, 7))
    >>> reflected((0, 1, 1), (1, 2, 3))  # d = (−1, 3, 2), |E| = √14
    (-0.2672612419124244, 0.8017837257372732, 0.5345224838248488)
    """
    d = reflect_direction(n, e)
    e2 = dot([Fraction(x) for x in e], [Fraction(x) for x in e])
    return (surd_quotient(d[0], e2), surd_quotient(d[1], e2), surd_quotient(d[2], e2))


def unit_approx(v: Sequence[Fraction]) -> Vec:
    """v/|v| to :data:`SQRT_DIGITS` digits (each magnitude rounded down, the sign kept, so
    equal magnitudes stay equal), exact where |v| is rational.

    >>> [round(float(c), 12) for c in unit_approx((1, 1, 0))]
    [0.707106781187, 0.707106781187, 0.0]
    """
    vv = tuple(Fraction(x) for x in v)
    q = dot(vv, vv)
    if q == 0:
        raise DomainError("The zero vector has no direction.")
    root = rational_sqrt(q)
    if root is not None:
        return (vv[0] / root, vv[1] / root, vv[2] / root)

    def one(c: Fraction) -> Fraction:
        mag = _sqrt_approx(c * c / q)
        return mag if c >= 0 else -mag

    return (one(vv[0]), one(vv[1]), one(vv[2]))


def unit(v: Sequence[Fraction]) -> Vec:
    """v/|v| exactly; raises DomainError when |v| is irrational or v is zero.

    >>> unit((3, 4, 0))
    (Fraction(3, 5), Fraction(4, 5), Fraction(0, 1))
    """
    vv = tuple(Fraction(x) for x in v)
    length = rational_sqrt(dot(vv, vv))
    if length is None:
        raise DomainError(f"The vector {v!r} has an irrational length.")
    if length == 0:
        raise DomainError("The zero vector has no direction.")
    return (vv[0] / length, vv[1] / length, vv[2] / length)


def reflect_unit(n: Sequence[Fraction], e: Sequence[Fraction]) -> Vec:
    """R = 2(N·E)N − E for unit N and E (no normalisation; the slides' formula as written).

    >>> reflect_unit((0, 0, 1), (Fraction(3, 5), 0, Fraction(4, 5)))
    (Fraction(-3, 5), Fraction(0, 1), Fraction(4, 5))
    """
    ne = dot(n, e)
    return tuple(2 * ne * Fraction(a) - Fraction(b) for a, b in zip(n, e, strict=True))  # type: ignore[return-value]


def reflect(n: Sequence[Fraction], e: Sequence[Fraction]) -> Vec:
    """R = 2(N̂·Ê)N̂ − Ê: the unit reflection vector for any nonzero N and an E of rational
    length (N̂(N̂·Ê) = N(N·Ê)/|N|², so N's length may be irrational).

    >>> reflect((0, 0, 2), (2, 3, 6))
    (Fraction(-2, 7), Fraction(-3, 7), Fraction(6, 7))
    """
    nn = tuple(Fraction(x) for x in n)
    n2 = dot(nn, nn)
    if n2 == 0:
        raise DomainError("The normal must not be the zero vector.")
    eh = unit(e)
    k = 2 * dot(nn, eh) / n2
    return (k * nn[0] - eh[0], k * nn[1] - eh[1], k * nn[2] - eh[2])


def major_axis(r: Sequence[Fraction]) -> int:
    """The face code the direction r selects, ties decided as Mesa does (see the module).

    >>> major_axis((1, -1, 0)), major_axis((1, 1, -1)), major_axis((-2, 1, 1))
    (-2, -3, -1)
    """
    x, y, z = (abs(Fraction(c)) for c in r)
    if x == y == z == 0:
        raise DomainError("The zero vector selects no cube-map face.")
    if z >= x and z >= y:
        axis = 2
    elif x > y:
        axis = 0
    else:
        axis = 1
    return (axis + 1) * (1 if Fraction(r[axis]) >= 0 else -1)


def cube_coords(
    r: Sequence[Fraction], face: int | None = None
) -> tuple[Fraction, Fraction, Fraction, Fraction, Fraction]:
    """(sc, tc, ma, s, t) of direction r on ``face`` (default: the face r selects), by
    OpenGL 4.6 Table 8.19: s = ½(sc/|ma| + 1), t = ½(tc/|ma| + 1).

    >>> cube_coords((Fraction(-2, 7), Fraction(-3, 7), Fraction(6, 7)))[3:]
    (Fraction(1, 3), Fraction(3, 4))
    """
    f = major_axis(r) if face is None else face
    (ia, sa), (ib, sb), (im, _) = CUBE_TABLE[f]
    rr = tuple(Fraction(c) for c in r)
    sc, tc, ma = sa * rr[ia], sb * rr[ib], rr[im]
    if ma == 0:
        raise DomainError("The direction has no component along the face's axis.")
    s = (sc / abs(ma) + 1) / 2
    t = (tc / abs(ma) + 1) / 2
    return sc, tc, ma, s, t


def cube_texel(s: Fraction, t: Fraction, n: int) -> tuple[int, int]:
    """The texel (i, j) = (⌊s·n⌋, ⌊t·n⌋) on an n×n face, clamped to 0 … n − 1 (Mesa clamps to
    the edge on cube maps whatever the wrap mode).

    >>> cube_texel(Fraction(1, 3), Fraction(1), 8)
    (2, 7)
    """

    def one(x: Fraction) -> int:
        return min(max(math.floor(Fraction(x) * n), 0), n - 1)

    return one(s), one(t)


def sphere_map(r: Sequence[Fraction]) -> tuple[Number, Number, Number]:
    """(m, s, t) of the sphere map for the eye-space reflection vector r:
    m = 2·√(r_x² + r_y² + (r_z + 1)²), s = r_x/m + ½, t = r_y/m + ½ (exact when m is rational,
    else correctly rounded floats).

    >>> sphere_map((Fraction(24, 25), 0, Fraction(-7, 25)))
    (Fraction(12, 5), Fraction(9, 10), Fraction(1, 2))
    >>> sphere_map((Fraction(3, 5), 0, Fraction(4, 5)))  # m = 2·√(18/5)
    (3.794733192202055, 0.658113883008419, 0.5)
    """
    x, y, z = (Fraction(c) for c in r)
    q = x * x + y * y + (z + 1) ** 2
    if q == 0:
        raise DomainError("r = (0, 0, −1) has no sphere-map coordinates (m = 0).")
    half = rational_sqrt(q)
    if half is not None:
        m = 2 * half
        return m, x / m + Fraction(1, 2), y / m + Fraction(1, 2)
    # s − ½ = x/(2√q): square it to stay exact, then take one correctly rounded root
    m_f = sqrt_number(4 * q)

    def coord(c: Fraction) -> float:
        if c == 0:
            return 0.5
        mag = _sqrt_approx(c * c / (4 * q))
        return float((mag if c > 0 else -mag) + Fraction(1, 2))

    return m_f, coord(x), coord(y)
