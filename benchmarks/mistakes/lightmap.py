"""Mistakes in modulating a texel by a bilinearly sampled light map (kind ``lightmap``, the
value question; the multiple-choice variant is left out: a model there would pick an option).

Sources: teaching experience with light-mapping exercises (the light added instead of
multiplied, the texel forgotten, the channels mixed, GL_LINEAR's −½ and weights, the light
map's rows read from the printed top) and the fixed-function combine modes students know
(GL_MODULATE against GL_ADD, OpenGL 1.x texture environment)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model
from benchmarks.mistakes._tex import fr

KIND = "lightmap"

RGB = list[Fraction]
Grid = list[list[RGB]]


class _L:
    def __init__(self, p: Mapping[str, Any], grid: Grid | None = None) -> None:
        self.texel = [fr(c) for c in p["texel"]]
        self.grid: Grid = grid or [
            [[fr(c) for c in cell] if isinstance(cell, list) else [fr(cell)] * 3 for cell in row]
            for row in p["lightmap"]
        ]
        self.h, self.w = len(self.grid), len(self.grid[0])
        self.s, self.t = (fr(c) for c in p["st"])


def _axis(
    x: Fraction, n: int, half: bool = True, repeat: bool = False
) -> tuple[int, int, Fraction]:
    u = x * n - (Fraction(1, 2) if half else 0)
    i0 = math.floor(u)
    a = u - i0
    if repeat:
        return i0 % n, (i0 + 1) % n, a
    return min(max(i0, 0), n - 1), min(max(i0 + 1, 0), n - 1), a


def _sample(q: _L, *, half: bool = True, repeat: bool = False, swap_ab: bool = False,
            flip: bool = False, weights: tuple[Fraction, Fraction] | None = None,
            s: Fraction | None = None, t: Fraction | None = None) -> RGB:  # fmt: skip
    i0, i1, a = _axis(q.s if s is None else s, q.w, half, repeat)
    j0, j1, b = _axis(q.t if t is None else t, q.h, half, repeat)
    if swap_ab:
        a, b = b, a
    if weights is not None:
        a, b = weights
    g = list(reversed(q.grid)) if flip else q.grid

    def c(i: int, j: int, k: int) -> Fraction:
        return g[j][i][k]

    return [(1 - a) * (1 - b) * c(i0, j0, k) + a * (1 - b) * c(i1, j0, k)
            + (1 - a) * b * c(i0, j1, k) + a * b * c(i1, j1, k) for k in range(3)]  # fmt: skip


def _whole(
    q: _L, light: Sequence[Fraction], colour: Sequence[Fraction] | None = None
) -> list[Fraction]:
    col = colour if colour is not None else [a * b for a, b in zip(q.texel, light, strict=True)]
    return [*light, *col]


def _value(p: Mapping[str, Any]) -> bool:
    return p.get("question", "value") == "value"


def key(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    return _whole(q, _sample(q))


def _sampled(**kw: Any) -> Any:
    def fn(p: Mapping[str, Any]) -> list[Fraction] | None:
        if not _value(p):
            return None
        q = _L(p)
        return _whole(q, _sample(q, **kw))

    return fn


_nearest_m = model("light-map-nearest", "the light map read with GL_NEAREST (one texel, no blend)",
                   "lightmap-nearest")  # fmt: skip


@_nearest_m
def _nearest(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    i = min(max(math.floor(q.s * q.w), 0), q.w - 1)
    j = min(max(math.floor(q.t * q.h), 0), q.h - 1)
    return _whole(q, q.grid[j][i])


_no_half = model("texel-centre-offset-forgotten", "u = s·w without the −½ of the texel centres",
                 "no-half-texel")(_sampled(half=False))  # fmt: skip


@model("weights-one-minus", "1 − α on i1 and α on i0 (likewise β)", "weights-swapped")
def _one_minus(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    _, _, a = _axis(q.s, q.w)
    _, _, b = _axis(q.t, q.h)
    return _whole(q, _sample(q, weights=(1 - a, 1 - b)))


@model("s-t-exchanged", "s used along t and t along s", "st-swapped")
def _st(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    if q.w != q.h:
        return None
    return _whole(q, _sample(q, s=q.t, t=q.s))


_repeat = model("repeat-not-clamp", "GL_REPEAT instead of GL_CLAMP_TO_EDGE at the light map's "
                "edge", "repeat-not-clamp")(_sampled(repeat=True))  # fmt: skip


@model("light-added", "colour = texel + light (GL_ADD) instead of texel ⊙ light",
       "lightmap-added")  # fmt: skip
def _added(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    light = _sample(q)
    return _whole(q, light, [a + b for a, b in zip(q.texel, light, strict=True)])


@model("texel-forgotten", "the light map's value given as the colour (the texel left out)",
       "texel-forgotten")  # fmt: skip
def _forgot(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    light = _sample(q)
    return _whole(q, light, light)


_flip = model("rows-in-reverse", "the light map's rows in reverse order (the picture's top "
              "line, row h − 1, taken as row 0)", "rows-from-top")(_sampled(flip=True))  # fmt: skip


@model("light-averaged-over-channels", "the light map's value averaged to one grey and the "
       "texel scaled by it (the channels not kept apart)", "light-averaged")  # fmt: skip
def _grey(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    light = _sample(q)
    m = sum(light, Fraction(0)) / 3
    return _whole(q, light, [c * m for c in q.texel])


@model("texel-and-light-averaged", "colour = ½(texel + light), a blend instead of modulation",
       "averaged-not-modulated")  # fmt: skip
def _blend(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    light = _sample(q)
    return _whole(q, light, [(a + b) / 2 for a, b in zip(q.texel, light, strict=True)])


_ab = model("alpha-beta-exchanged", "α computed from t and β from s", "alpha-beta-swapped")(
    _sampled(swap_ab=True)
)


@model("four-texels-averaged", "the four light-map texels averaged (weights ¼ each)",
       "plain-average")  # fmt: skip
def _avg(p: Mapping[str, Any]) -> list[Fraction] | None:
    if not _value(p):
        return None
    q = _L(p)
    half = Fraction(1, 2)
    return _whole(q, _sample(q, weights=(half, half)))


MODELS: list[Model] = [_nearest, _no_half, _one_minus, _st, _repeat, _added, _forgot, _flip,
                       _grey, _blend, _ab, _avg]  # fmt: skip
