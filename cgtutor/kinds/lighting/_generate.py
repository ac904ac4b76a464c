"""The lighting kinds' generators: slide-like scenes (small integers, simple normals,
one-decimal reflectances) from a :class:`random.Random`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.math.interpolation import dot

if TYPE_CHECKING:  # pragma: no cover - annotations only: `check` never draws
    import random
from cgtutor.kinds.lighting._codes import (
    GENERATE_TRIES,
    Vec,
)
from cgtutor.kinds.lighting._scene import (
    _json_vec,
    _vec3,
)

# --------------------------------------------------------------------------------------------
# Generation (slide-like scenes)
# --------------------------------------------------------------------------------------------

#: Normals as on the slides: axis-aligned, or simple like (0, 1, 1).
NORMALS: tuple[tuple[int, int, int], ...] = (
    (0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 0, 1), (0, 1, 0),
    (0, 1, 1), (1, 0, 1), (1, 1, 0), (0, 0, 2),
)  # fmt: skip
#: Offsets with integer lengths (3, 5, 6, 7, 9): exact forms stay simple.
NICE_OFFSETS: tuple[tuple[int, int, int], ...] = (
    (3, 0, 4), (0, 3, 4), (4, 0, 3), (0, 4, 3), (1, 2, 2), (2, 1, 2), (2, 2, 1),
    (2, 3, 6), (3, 2, 6), (6, 2, 3), (4, 4, 2), (2, 4, 4), (0, 0, 5), (0, 0, 3),
)  # fmt: skip
#: Reflectances with one decimal.
TENTHS = tuple(Fraction(k, 10) for k in range(1, 10))
#: Simple light colours.
COLORS: tuple[tuple[Fraction, Fraction, Fraction], ...] = tuple(
    _vec3([Fraction(c) for c in v])
    for v in (
        (1, 1, 1), (1, 1, 1), (1, 1, 1), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0),
        (Fraction(1, 2), Fraction(1, 2), Fraction(1, 2)), (1, Fraction(1, 2), 0),
        (0, Fraction(1, 2), 1), (1, 0, 1),
    )
)  # fmt: skip


def nice_offset(rng: random.Random) -> tuple[int, int, int]:
    """A permuted, signed one of NICE_OFFSETS (an integer length)."""
    base = list(rng.choice(NICE_OFFSETS))
    rng.shuffle(base)
    return (
        base[0] * rng.choice((1, -1)),
        base[1] * rng.choice((1, -1)),
        base[2] * rng.choice((1, -1)),
    )


#: The NORMALS of integer length (specular and phong keep every length rational).
UNIT_LENGTH_NORMALS = tuple(
    v for v in NORMALS if math.isqrt(sum(c * c for c in v)) ** 2 == sum(c * c for c in v)
)


def nice_offset_on_side(
    rng: random.Random, n: Sequence[int], side: int, tries: int = 30
) -> tuple[int, int, int] | None:
    """A :func:`nice_offset` in front of the surface (``side = 1``) or behind it (``-1``)."""
    for _ in range(tries):
        d = nice_offset(rng)
        if frac_dot(n, d) * side > 0:
            return d
    return None


def blinn_observer(rng: random.Random, d: Sequence[int]) -> tuple[int, int, int]:
    """An observer offset for light offset ``d`` whose half vector is a nice direction h:
    e = 2(h·d)h − |h|²d mirrors d about h, so L + E ∥ h and every length is an integer
    (H, N·H and the answer stay rational)."""
    h = nice_offset(rng)
    hh = frac_dot(h, h)
    e = [2 * frac_dot(h, d) * a - hh * b for a, b in zip(h, d, strict=True)]
    g = math.gcd(*(int(c) for c in e)) or 1
    return (int(e[0]) // g, int(e[1]) // g, int(e[2]) // g)


def offset(rng: random.Random) -> tuple[int, int, int]:
    """A small integer offset: :func:`nice_offset`, or random like the slides' (4, 0, 6)."""
    if rng.randint(0, 1):
        return nice_offset(rng)
    return (rng.randint(-5, 6), rng.randint(-5, 6), rng.randint(-5, 6))


#: a·b exactly: the number core's one dot product
frac_dot = dot


def mirror_offset(n: Sequence[int], d: Sequence[int]) -> tuple[Fraction, Fraction, Fraction]:
    """The mirror image 2(n·d)n/|n|² − d of d about n (integer for the NORMALS)."""
    k = 2 * frac_dot(n, d) / frac_dot(n, n)
    return _vec3([k * a - b for a, b in zip(n, d, strict=True)])


def one_decimal_rgb(rng: random.Random, *, gray: bool = False) -> Vec:
    if gray:
        v = rng.choice(TENTHS)
        return (v, v, v)
    return (rng.choice(TENTHS), rng.choice(TENTHS), rng.choice(TENTHS))


def coloured_rgb(rng: random.Random) -> Vec:
    """A reflectance with one decimal whose channels are not all equal (a coloured surface)."""
    while True:
        v = one_decimal_rgb(rng)
        if len(set(v)) > 1:
            return v


def json_rgb(v: Sequence[Fraction]) -> list[int | str]:
    return _json_vec(v)


def json_int(v: Sequence[int | Fraction]) -> list[int | str]:
    return _json_vec([Fraction(c) for c in v])


def generate_until(
    rng: random.Random,
    draw: Callable[[random.Random], dict[str, Any] | None],
    accept: Callable[[dict[str, Any]], bool],
    what: str,
) -> dict[str, Any]:
    """Draw candidates until one is accepted (bounded; a RuntimeError is a generator bug)."""
    for _ in range(GENERATE_TRIES):
        p = draw(rng)
        if p is not None and accept(p):
            return p
    raise RuntimeError(f"no acceptable {what} exercise found in {GENERATE_TRIES} tries")
