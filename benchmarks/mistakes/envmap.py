"""Mistakes in the reflection vector and the environment-map lookup (kind ``envmap``).

Sources: teaching experience with the slides' environment-mapping exercise (R's sign, the
vectors not normalised, the face's sign, s and t exchanged, the +1 or the ½ of
s = ½(sc/|ma| + 1) left out, the texel rounded), the OpenGL cube-map table (§8.13, Table
8.19) read with a wrong sign, and the sphere map's m (OpenGL 2.1 §2.11.4) without its +1, its
factor 2 or the +½ of s and t."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model
from benchmarks.mistakes._tex import dot, fr

KIND = "envmap"

V = list[Fraction]

#: Face (signed axis number) -> (s axis, s sign), (t axis, t sign), major axis: Table 8.19.
TABLE = {
    1: ((2, -1), (1, -1), 0), -1: ((2, 1), (1, -1), 0),
    2: ((0, 1), (2, 1), 1), -2: ((0, 1), (2, -1), 1),
    3: ((0, 1), (1, -1), 2), -3: ((0, -1), (1, -1), 2),
}  # fmt: skip


def _length(v: Sequence[Fraction]) -> Fraction:
    """|v| exactly (the kind's inputs have rational lengths)."""
    q = dot(v, v)
    n, d = math.isqrt(q.numerator), math.isqrt(q.denominator)
    assert n * n == q.numerator and d * d == q.denominator
    return Fraction(n, d)


def _unit(v: Sequence[Fraction]) -> V:
    n = _length(v)
    return [c / n for c in v]


def _read(p: Mapping[str, Any]) -> tuple[V, V, V, V]:
    n_raw, e_raw = [fr(c) for c in p["normal"]], [fr(c) for c in p["eye"]]
    return n_raw, e_raw, _unit(n_raw), _unit(e_raw)


def _reflect(n: V, e: V, sign: int = -1) -> V:
    k = 2 * dot(n, e)
    return [k * a + sign * b for a, b in zip(n, e, strict=True)]


def _major(r: V) -> int:
    a = [abs(c) for c in r]
    if a[2] >= max(a[0], a[1]):
        i = 2
    elif a[0] > a[1]:
        i = 0
    else:
        i = 1
    return (i + 1) * (1 if r[i] > 0 else -1)


def _st(r: V, face: int, variant: str = "") -> tuple[Fraction, Fraction]:
    (ia, sa), (ib, sb), im = TABLE[face]
    sc, tc, ma = sa * r[ia], sb * r[ib], r[im]
    m = ma if variant == "ma-signed" else abs(ma)
    if variant == "no-plus-one":
        return sc / m / 2, tc / m / 2
    if variant == "no-half":
        return sc / m + 1, tc / m + 1
    return (sc / m + 1) / 2, (tc / m + 1) / 2


def _texel(s: Fraction, t: Fraction, n: int, rnd: bool = False) -> list[Fraction]:
    def one(x: Fraction) -> Fraction:
        k = math.floor(x * n + (Fraction(1, 2) if rnd else 0))
        return Fraction(min(max(k, 0), n - 1))

    return [one(s), one(t)]


def _cube(p: Mapping[str, Any], r: V, face: int | None = None, variant: str = "",
          swap: bool = False, rnd: bool = False) -> list[Any]:  # fmt: skip
    f = _major(r) if face is None else face
    s, t = _st(r, f, variant)
    if swap:
        s, t = t, s
    out: list[Any] = [*r, Fraction(f), s, t]
    if p.get("size") is not None:
        out += _texel(s, t, int(p["size"]), rnd)
    return out


def _sphere(r: V, m_variant: str = "", st_variant: str = "", swap: bool = False) -> list[Any]:
    x, y, z = r
    q = x * x + y * y + (z * z if m_variant == "no-plus-one" else (z + 1) ** 2)
    m: Any = math.sqrt(float(q))
    if m_variant != "no-factor-2":
        m *= 2
    half = 0 if st_variant == "no-half" else 0.5
    s, t = float(x) / m + half, float(y) / m + half
    if swap:
        s, t = t, s
    return [*r, m, s, t]


def _answer(p: Mapping[str, Any], r: V, **kw: Any) -> list[Any]:
    if p.get("map", "cube") == "cube":
        return _cube(p, r, **{k: v for k, v in kw.items() if k != "m_variant"})
    return _sphere(r, kw.get("m_variant", ""), kw.get("variant", ""), kw.get("swap", False))


def _right_r(p: Mapping[str, Any]) -> V:
    _, _, n, e = _read(p)
    return _reflect(n, e)


def key(p: Mapping[str, Any]) -> list[Any]:
    return _answer(p, _right_r(p))


def _cube_only(p: Mapping[str, Any]) -> bool:
    return p.get("map", "cube") == "cube"


@model("reflect-toward-surface", "R = E − 2(N·E)N: the reflection pointing into the surface "
       "(the incident direction's formula with E)", "reflect-toward")  # fmt: skip
def _toward(p: Mapping[str, Any]) -> list[Any]:
    return _answer(p, [-c for c in _right_r(p)])


@model("reflect-plus-e", "R = 2(N·E)N + E (the sign of E wrong)", "reflect-plus-e")
def _plus(p: Mapping[str, Any]) -> list[Any]:
    _, _, n, e = _read(p)
    return _answer(p, _reflect(n, e, +1))


@model("vectors-not-normalised", "R from the given N and E without normalising them",
       "not-normalised")  # fmt: skip
def _raw(p: Mapping[str, Any]) -> list[Any]:
    n_raw, e_raw, _, _ = _read(p)
    return _answer(p, _reflect(n_raw, e_raw))


@model("cube-face-sign", "the cube face of the major axis with the wrong sign (+X for a "
       "negative x), s and t read on that face", "face-sign")  # fmt: skip
def _face_sign(p: Mapping[str, Any]) -> list[Any] | None:
    if not _cube_only(p):
        return None
    r = _right_r(p)
    return _cube(p, r, face=-_major(r))


@model("minor-axis-face", "the face of the smallest |component| instead of the largest",
       "minor-axis")  # fmt: skip
def _minor(p: Mapping[str, Any]) -> list[Any] | None:
    if not _cube_only(p):
        return None
    r = _right_r(p)
    a = [abs(c) for c in r]
    low = min(a)
    if a.count(low) > 1 or low == 0:
        return None
    i = a.index(low)
    return _cube(p, r, face=(i + 1) * (1 if r[i] > 0 else -1))


@model("st-exchanged", "s and t written in the wrong order", "st-swapped")
def _swap(p: Mapping[str, Any]) -> list[Any]:
    return _answer(p, _right_r(p), swap=True)


@model("st-without-plus-one", "s = ½·sc/|ma| (the +1 left out)", "st-no-plus-one")
def _no_one(p: Mapping[str, Any]) -> list[Any] | None:
    if not _cube_only(p):
        return None
    return _cube(p, _right_r(p), variant="no-plus-one")


@model("st-without-half", "s = sc/|ma| + 1 (the ÷2 left out)", "st-no-half")
def _no_half(p: Mapping[str, Any]) -> list[Any] | None:
    if not _cube_only(p):
        return None
    return _cube(p, _right_r(p), variant="no-half")


@model("ma-signed", "sc and tc divided by ma instead of |ma|", "ma-not-abs")
def _ma(p: Mapping[str, Any]) -> list[Any] | None:
    if not _cube_only(p):
        return None
    return _cube(p, _right_r(p), variant="ma-signed")


@model("texel-rounded", "the texel index s·n rounded instead of floored", "texel-round")
def _rnd(p: Mapping[str, Any]) -> list[Any] | None:
    if not _cube_only(p) or p.get("size") is None:
        return None
    return _cube(p, _right_r(p), rnd=True)


@model("sphere-m-without-plus-one", "m = 2·|R| (the +1 of R_z + 1 left out)",
       "sphere-no-plus-one")  # fmt: skip
def _m_one(p: Mapping[str, Any]) -> list[Any] | None:
    if _cube_only(p):
        return None
    return _sphere(_right_r(p), "no-plus-one")


@model("sphere-m-without-2", "m = √(R_x² + R_y² + (R_z + 1)²) without the factor 2",
       "sphere-no-factor-2")  # fmt: skip
def _m_two(p: Mapping[str, Any]) -> list[Any] | None:
    if _cube_only(p):
        return None
    return _sphere(_right_r(p), "no-factor-2")


@model("sphere-st-without-half", "s = R_x/m without the +½", "sphere-no-half")
def _s_half(p: Mapping[str, Any]) -> list[Any] | None:
    if _cube_only(p):
        return None
    return _sphere(_right_r(p), st_variant="no-half")


MODELS: list[Model] = [_toward, _plus, _raw, _face_sign, _minor, _swap, _no_one, _no_half, _ma,
                       _rnd, _m_one, _m_two, _s_half]  # fmt: skip
