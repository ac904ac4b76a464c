"""Mistakes in GL_LINEAR on one level under a wrap mode (kind ``bilinear``).

Sources: teaching experience with the slides' filtering exercise (the texel centres' −½, which
weight belongs to which texel, wrap modes confused, the printed table read top-down), and the
OpenGL specification's index-space rules (§8.14.2) that students replace by the coordinate-
space ones they know from GL_NEAREST."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model
from benchmarks.mistakes._tex import (
    BORDER,
    BORDER_MODE,
    EDGE,
    MIRRORED,
    REPEAT,
    fr,
    frac,
    linear_setup,
    mirror,
    wrap_index,
)

KIND = "bilinear"


class _P:
    def __init__(self, p: Mapping[str, Any]) -> None:
        self.grid = [[Fraction(int(v)) for v in row] for row in p["texture"]]
        self.h, self.w = len(self.grid), len(self.grid[0])
        self.s, self.t = fr(p["s"]), fr(p["t"])
        self.mode = p["wrap"]
        self.border = Fraction(int(p.get("border", 0)))


def _texel(q: _P, i: int, j: int, flip: bool = False, border: Fraction | None = None) -> Fraction:
    if i == BORDER or j == BORDER:
        return q.border if border is None else border
    return q.grid[q.h - 1 - j if flip else j][i]


def _value(q: _P, idx: Sequence[int], a: Fraction, b: Fraction, **kw: Any) -> Fraction:
    i0, i1, j0, j1 = idx
    return ((1 - a) * (1 - b) * _texel(q, i0, j0, **kw) + a * (1 - b) * _texel(q, i1, j0, **kw)
            + (1 - a) * b * _texel(q, i0, j1, **kw) + a * b * _texel(q, i1, j1, **kw))  # fmt: skip


def _axes(
    q: _P, mode: str | None = None, half: bool = True
) -> tuple[list[int], Fraction, Fraction]:
    m = mode or q.mode
    i0, i1, a = linear_setup(q.s, q.w, half)
    j0, j1, b = linear_setup(q.t, q.h, half)
    idx = [wrap_index(i0, q.w, m), wrap_index(i1, q.w, m), wrap_index(j0, q.h, m),
           wrap_index(j1, q.h, m)]  # fmt: skip
    return idx, a, b


def _answer(idx: Sequence[int], a: Fraction, b: Fraction, v: Fraction) -> list[Fraction]:
    return [*(Fraction(k) for k in idx), a, b, v]


def key(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    idx, a, b = _axes(q)
    return _answer(idx, a, b, _value(q, idx, a, b))


@model("texel-centre-offset-forgotten", "u = s·w without the −½ of the texel centres (indices "
       "and weights from the texel corners)", "corner-weights")  # fmt: skip
def _no_half(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    idx, a, b = _axes(q, half=False)
    return _answer(idx, a, b, _value(q, idx, a, b))


@model("alpha-beta-exchanged", "α computed from t and β from s (the two weights exchanged)",
       "weights-swapped")  # fmt: skip
def _ab(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    idx, a, b = _axes(q)
    return _answer(idx, b, a, _value(q, idx, b, a))


@model("weights-one-minus", "1 − α on i1 and α on i0 (and likewise β): each weight on the "
       "wrong texel", "weights-reversed")  # fmt: skip
def _reversed(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    idx, a, b = _axes(q)
    return _answer(idx, a, b, _value(q, idx, 1 - a, 1 - b))


@model("wrap-on-coordinate", "the wrap mode applied to s and t first (as for GL_NEAREST), "
       "then u = s'·w − ½ with the indices kept inside the texture", "wrap-coordinate")  # fmt: skip
def _coord(p: Mapping[str, Any]) -> list[Fraction] | None:
    q = _P(p)
    if q.mode == BORDER_MODE:
        return None

    def axis(x: Fraction, n: int) -> tuple[int, int, Fraction]:
        if q.mode == EDGE:
            xs = min(max(x, Fraction(0)), Fraction(1))
        elif q.mode == REPEAT:
            xs = frac(x)
        else:
            xs = mirror(x, q.mode)
        i0, i1, a = linear_setup(xs, n)
        return min(max(i0, 0), n - 1), min(max(i1, 0), n - 1), a

    i0, i1, a = axis(q.s, q.w)
    j0, j1, b = axis(q.t, q.h)
    idx = [i0, i1, j0, j1]
    return _answer(idx, a, b, _value(q, idx, a, b))


@model("border-as-edge", "GL_CLAMP_TO_BORDER treated as GL_CLAMP_TO_EDGE (the edge texels "
       "instead of the border colour)", "border-as-edge")  # fmt: skip
def _border_edge(p: Mapping[str, Any]) -> list[Fraction] | None:
    q = _P(p)
    if q.mode != BORDER_MODE:
        return None
    idx, a, b = _axes(q, EDGE)
    return _answer(idx, a, b, _value(q, idx, a, b))


@model("repeat-for-mirrored", "GL_MIRRORED_REPEAT computed as GL_REPEAT", "repeat-for-mirrored")
def _rep_mirror(p: Mapping[str, Any]) -> list[Fraction] | None:
    q = _P(p)
    if q.mode != MIRRORED:
        return None
    idx, a, b = _axes(q, REPEAT)
    return _answer(idx, a, b, _value(q, idx, a, b))


@model("nearest-texel", "GL_NEAREST's texel given as the value, no blend",
       "nearest-not-linear")  # fmt: skip
def _nearest(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    idx, a, b = _axes(q)
    i = idx[1] if a >= Fraction(1, 2) else idx[0]
    j = idx[3] if b >= Fraction(1, 2) else idx[2]
    return _answer(idx, a, b, _texel(q, i, j))


@model("rows-read-from-printed-top", "row j read from the printed table's top (the top line "
       "taken as row 0), the indices right", "rows-from-top")  # fmt: skip
def _flip(p: Mapping[str, Any]) -> list[Fraction] | None:
    q = _P(p)
    if q.h == 1:
        return None
    idx, a, b = _axes(q)
    return _answer(idx, a, b, _value(q, idx, a, b, flip=True))


@model("four-texels-averaged", "the four texels averaged (weights ¼ each)", "plain-average")
def _average(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    idx, a, b = _axes(q)
    half = Fraction(1, 2)
    return _answer(idx, a, b, _value(q, idx, half, half))


@model("clamp-for-repeat", "GL_REPEAT computed as GL_CLAMP_TO_EDGE (indices clamped instead "
       "of taken modulo the size)", "clamp-for-repeat")  # fmt: skip
def _clamp_rep(p: Mapping[str, Any]) -> list[Fraction] | None:
    q = _P(p)
    if q.mode != REPEAT:
        return None
    idx, a, b = _axes(q, EDGE)
    return _answer(idx, a, b, _value(q, idx, a, b))


@model("border-colour-black", "the border colour taken as 0 (black) instead of the given one",
       "border-as-zero")  # fmt: skip
def _border_zero(p: Mapping[str, Any]) -> list[Fraction] | None:
    q = _P(p)
    if q.mode != BORDER_MODE or q.border == 0:
        return None
    idx, a, b = _axes(q)
    return _answer(idx, a, b, _value(q, idx, a, b, border=Fraction(0)))


@model("floor-not-taken-for-negative-u", "⌊u⌋ of a negative u taken as truncation toward zero "
       "(int() in C), α = |u − trunc u|", "negative-truncated")  # fmt: skip
def _trunc(p: Mapping[str, Any]) -> list[Fraction] | None:
    q = _P(p)
    u, v = q.s * q.w - Fraction(1, 2), q.t * q.h - Fraction(1, 2)
    if u >= 0 and v >= 0:
        return None

    def axis(x: Fraction, n: int) -> tuple[int, int, Fraction]:
        i0 = math.trunc(x)
        return wrap_index(i0, n, q.mode), wrap_index(i0 + 1, n, q.mode), abs(x - i0)

    i0, i1, a = axis(u, q.w)
    j0, j1, b = axis(v, q.h)
    idx = [i0, i1, j0, j1]
    return _answer(idx, a, b, _value(q, idx, a, b))


MODELS: list[Model] = [_no_half, _ab, _reversed, _coord, _border_edge, _rep_mirror, _nearest,
                       _flip, _average, _clamp_rep, _border_zero, _trunc]  # fmt: skip
