"""Mistakes in GL_LINEAR_MIPMAP_LINEAR (kind ``trilinear``).

Sources: teaching experience with the slides' trilinear exercise (which level the weight
frac(λ) belongs to, λ rounded, the coarser level sampled with the base level's size, the texel
centres' −½, the texture's rows read top-down) and the specification's rules (§8.14.3) that
students simplify (one level only, the whole λ as the weight)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model
from benchmarks.mistakes._tex import (
    BORDER,
    EDGE,
    REPEAT,
    box_level,
    fr,
    linear_setup,
    wrap_index,
)

KIND = "trilinear"

Grid = list[list[Fraction]]


class _P:
    def __init__(self, p: Mapping[str, Any], grid: Grid | None = None, div: int = 4) -> None:
        g = grid or [[Fraction(int(v)) for v in row] for row in p["texture"]]
        self.levels = [g]
        while len(self.levels[-1]) > 1:
            nxt = box_level(self.levels[-1])
            self.levels.append([[v * 4 / div for v in row] for row in nxt])
        self.q = len(self.levels) - 1
        self.n = len(g)
        self.s, self.t, self.lam = fr(p["s"]), fr(p["t"]), fr(p["lod"])
        self.mode = p["wrap"]
        self.border = Fraction(int(p.get("border", 0)))


def _linear(q: _P, d: int, *, size: int | None = None, half: bool = True,
            mode: str | None = None) -> Fraction:  # fmt: skip
    lv = q.levels[d]
    w = len(lv)
    m = mode or q.mode
    axes = []
    for x in (q.s, q.t):
        i0, i1, a = linear_setup(x, size or w, half)
        axes.append((wrap_index(i0, w, m), wrap_index(i1, w, m), a))
    (i0, i1, a), (j0, j1, b) = axes

    def tx(i: int, j: int) -> Fraction:
        return q.border if BORDER in (i, j) else lv[j][i]

    return ((1 - a) * (1 - b) * tx(i0, j0) + a * (1 - b) * tx(i1, j0)
            + (1 - a) * b * tx(i0, j1) + a * b * tx(i1, j1))  # fmt: skip


def _levels(lam: Fraction, top: int) -> tuple[int, int, Fraction]:
    if lam <= 0:
        return 0, 0, Fraction(0)
    if lam >= top:
        return top, top, Fraction(0)
    d0 = math.floor(lam)
    return d0, d0 + 1, lam - d0


def _answer(q: _P, lam: Fraction | None = None, **kw: Any) -> list[Fraction]:
    d0, d1, f = _levels(q.lam if lam is None else lam, q.q)
    v0 = _linear(q, d0, **kw)
    v1 = _linear(q, d1, **kw)
    return [Fraction(d0), Fraction(d1), f, v0, v1, v0 + f * (v1 - v0)]


def key(p: Mapping[str, Any]) -> list[Fraction]:
    return _answer(_P(p))


@model("blend-weight-on-finer-level", "frac(λ) taken as the weight of level d0: "
       "v = v1 + f·(v0 − v1)", "blend-reversed")  # fmt: skip
def _rev(p: Mapping[str, Any]) -> list[Fraction]:
    k = key(p)
    return [*k[:5], k[4] + k[2] * (k[3] - k[4])]


@model("nearest-level-only", "GL_LINEAR_MIPMAP_NEAREST: only the nearer level's value",
       "mipmap-nearest")  # fmt: skip
def _nearest(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    k = key(p)
    d = 0 if q.lam <= Fraction(1, 2) else min(q.q, math.ceil(q.lam + Fraction(1, 2)) - 1)
    return [*k[:5], _linear(q, d)]


@model("lambda-rounded", "λ rounded to a whole level first (then f = 0)", "lambda-rounded")
def _round(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    return _answer(q, Fraction(math.floor(q.lam + Fraction(1, 2))))


@model("coarse-level-with-base-size", "each level sampled with u = s·n − ½ of level 0's size n",
       "base-size-coords")  # fmt: skip
def _base(p: Mapping[str, Any]) -> list[Fraction]:
    q = _P(p)
    return _answer(q, size=q.n)


@model("texel-centre-offset-forgotten", "u = s·w without the −½ on both levels",
       "corner-weights")  # fmt: skip
def _corner(p: Mapping[str, Any]) -> list[Fraction]:
    return _answer(_P(p), half=False)


@model("levels-exchanged", "the two levels' values written in the wrong order and blended so",
       "levels-swapped")  # fmt: skip
def _swap(p: Mapping[str, Any]) -> list[Fraction]:
    k = key(p)
    return [*k[:3], k[4], k[3], k[4] + k[2] * (k[3] - k[4])]


@model("whole-lambda-as-weight", "the blend weight f = λ instead of λ − ⌊λ⌋",
       "weight-not-fractional")  # fmt: skip
def _whole(p: Mapping[str, Any]) -> list[Fraction] | None:
    q = _P(p)
    k = key(p)
    if q.lam < 1 or k[0] == k[1]:
        return None
    return [k[0], k[1], q.lam, k[3], k[4], k[3] + q.lam * (k[4] - k[3])]


@model("finer-level-only", "only level d0 sampled, its value given as the result (the blend "
       "left out)", "one-level-only")  # fmt: skip
def _one(p: Mapping[str, Any]) -> list[Fraction]:
    k = key(p)
    return [*k[:5], k[3]]


@model("rows-read-from-printed-top", "the texture's rows read from the printed table's top "
       "(the top line as row 0), levels built from that", "rows-from-top")  # fmt: skip
def _flip(p: Mapping[str, Any]) -> list[Fraction]:
    g = [[Fraction(int(v)) for v in row] for row in p["texture"]]
    return _answer(_P(p, list(reversed(g))))


@model("box-filter-halved", "the mip levels built with ÷2 instead of ÷4 (sum of four over two)",
       "box-divided-by-2")  # fmt: skip
def _half(p: Mapping[str, Any]) -> list[Fraction]:
    return _answer(_P(p, div=2))


@model("clamp-for-repeat", "GL_REPEAT read as GL_CLAMP_TO_EDGE on both levels",
       "clamp-for-repeat")  # fmt: skip
def _clamp(p: Mapping[str, Any]) -> list[Fraction] | None:
    if p["wrap"] != REPEAT:
        return None
    return _answer(_P(p), mode=EDGE)


MODELS: list[Model] = [_rev, _nearest, _round, _base, _corner, _swap, _whole, _one, _flip,
                       _half, _clamp]  # fmt: skip
