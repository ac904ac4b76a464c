"""Mistakes with a sub-texture in a texture atlas (kind ``atlas``).

Sources: teaching experience with atlas exercises (the offset forgotten, not scaled or not
divided by the atlas size; the sub-texture's width and height exchanged; indices counted
from 1 or rounded; indices given within the sub-texture instead of the atlas), the bleeding
of GL_LINEAR at a sub-texture's border and the wrap modes acting on the whole atlas (the
reasons atlases are padded), and the mip levels' blocks that reach past the padding."""

from __future__ import annotations

import math
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model
from benchmarks.mistakes._tex import (
    EDGE,
    MIRRORED,
    REPEAT,
    fr,
    frac,
    linear_setup,
    mirror,
    nearest,
    round_half_up,
    wrap_index,
)

KIND = "atlas"


class _A:
    def __init__(self, p: Mapping[str, Any]) -> None:
        self.big = [int(v) for v in p["atlas"]]
        self.off = [int(v) for v in p["offset"]]
        self.size = [int(v) for v in p["size"]]
        self.uv = [fr(v) for v in p["uv"]]
        self.wrap = p.get("wrap", EDGE)
        self.pad = p.get("padding")


def _coords(
    a: _A, uv: list[Fraction] | None = None, size: list[int] | None = None
) -> list[Fraction]:
    u = uv or a.uv
    s = size or a.size
    return [(a.off[k] + u[k] * s[k]) / a.big[k] for k in (0, 1)]


def _nearest(a: _A, c: list[Fraction], index: Any = math.floor) -> list[int]:
    return [nearest(c[k], a.big[k], a.wrap, index) for k in (0, 1)]


def _base(a: _A, x: Fraction) -> Fraction:
    """The coordinate GL_LINEAR starts from: mirrored first under GL_MIRRORED_REPEAT (the
    coordinate-space form the kind states; the two texels are the same as index-space's)."""
    return mirror(x, MIRRORED) if a.wrap == MIRRORED else x


def _linear(a: _A, c: list[Fraction], half: bool = True) -> list[int]:
    out = []
    for k in (0, 1):
        i0, i1, _ = linear_setup(_base(a, c[k]), a.big[k], half)
        out += [wrap_index(i0, a.big[k], a.wrap), wrap_index(i1, a.big[k], a.wrap)]
    return out


def _clean(a: _A) -> int:
    total = max(a.big).bit_length()
    count = 0
    for d in range(total):
        s = 1 << d
        ok = True
        for k in (0, 1):
            lo = (a.off[k] // s) * s
            hi = ((a.off[k] + a.size[k] - 1) // s + 1) * s
            ok = ok and lo >= a.off[k] - a.pad and hi <= a.off[k] + a.size[k] + a.pad
        if not ok:
            break
        count += 1
    return count


def _answer(a: _A, c: list[Fraction], near: list[int] | None = None,
            lin: list[int] | None = None, d: int | None = None) -> list[Any]:  # fmt: skip
    out: list[Any] = [*c, *(near or _nearest(a, c)), *(lin or _linear(a, c))]
    if a.pad is not None:
        out.append(_clean(a) if d is None else d)
    return out


def key(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    return _answer(a, _coords(a))


@model("offset-forgotten", "u' = u·w/W: the sub-texture's offset left out", "no-offset")
def _no_off(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    return _answer(a, [a.uv[k] * a.size[k] / a.big[k] for k in (0, 1)])


@model("scale-forgotten", "u' = (u₀ + u)/W: u not scaled by the sub-texture's size", "no-scale")
def _no_scale(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    return _answer(a, [(a.off[k] + a.uv[k]) / a.big[k] for k in (0, 1)])


@model("offset-not-divided", "u' = u₀ + u·w/W: the offset in texels added to a coordinate",
       "offset-not-divided")  # fmt: skip
def _off_texels(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    return _answer(a, [a.off[k] + a.uv[k] * a.size[k] / a.big[k] for k in (0, 1)])


@model("nearest-from-one", "the GL_NEAREST texel counted from 1 (⌊u'·W⌋ + 1)",
       "texel-off-by-one")  # fmt: skip
def _from_one(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    c = _coords(a)
    return _answer(a, c, near=[i + 1 for i in _nearest(a, c)])


@model("linear-without-half", "GL_LINEAR's i₀ = ⌊u'·W⌋ (the texel centres' −½ forgotten)",
       "linear-no-half")  # fmt: skip
def _no_half(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    c = _coords(a)
    return _answer(a, c, lin=_linear(a, c, half=False))


@model("no-bleeding", "GL_LINEAR's texels kept inside the sub-texture (as if the filter knew "
       "its border)", "linear-inside")  # fmt: skip
def _inside(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    c = _coords(a)
    lin = _linear(a, c)
    out = []
    for k in (0, 1):
        lo, hi = a.off[k], a.off[k] + a.size[k] - 1
        out += [min(max(v, lo), hi) for v in lin[2 * k : 2 * k + 2]]
    return _answer(a, c, lin=out)


@model("wrap-within-subtexture", "the wrap mode applied to u within the sub-texture (GL_REPEAT "
       "taken to repeat the sub-texture)", "repeat-in-subtexture")  # fmt: skip
def _sub_wrap(p: Mapping[str, Any]) -> list[Any] | None:
    a = _A(p)
    if a.wrap not in (REPEAT, MIRRORED) or all(0 <= u <= 1 for u in a.uv):
        return None
    uv = [frac(u) if a.wrap == REPEAT else mirror(u, MIRRORED) for u in a.uv]
    return _answer(a, _coords(a, uv))


@model("every-level-clean", "D = every mip level (the padding taken to protect them all)",
       "mip-all-clean")  # fmt: skip
def _all(p: Mapping[str, Any]) -> list[Any] | None:
    a = _A(p)
    if a.pad is None:
        return None
    return _answer(a, _coords(a), d=max(a.big).bit_length())


@model("padding-only", "D from the padding alone (levels with 2^d − 1 ≤ p), the alignment of "
       "the blocks ignored", "alignment-ignored")  # fmt: skip
def _pad_only(p: Mapping[str, Any]) -> list[Any] | None:
    a = _A(p)
    if a.pad is None:
        return None
    d = min(int(math.log2(a.pad + 1)) + 1, max(a.big).bit_length())
    return _answer(a, _coords(a), d=d)


@model("nearest-rounded", "GL_NEAREST's texel u'·W rounded instead of floored", "texel-round")
def _rounded(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    c = _coords(a)
    return _answer(a, c, near=_nearest(a, c, round_half_up))


@model("width-height-exchanged", "u scaled by the sub-texture's height and v by its width",
       "size-swapped")  # fmt: skip
def _swapped(p: Mapping[str, Any]) -> list[Any] | None:
    a = _A(p)
    if a.size[0] == a.size[1]:
        return None
    return _answer(a, _coords(a, size=[a.size[1], a.size[0]]))


@model("indices-in-subtexture", "the texel indices given within the sub-texture (⌊u·w⌋, "
       "⌊u·w − ½⌋), not in the atlas", "subtexture-indices")  # fmt: skip
def _sub_idx(p: Mapping[str, Any]) -> list[Any]:
    a = _A(p)
    near, lin = [], []
    for k in (0, 1):
        w = a.size[k]
        near.append(min(max(math.floor(a.uv[k] * w), 0), w - 1))
        i0, i1, _ = linear_setup(a.uv[k], w)
        lin += [min(max(i0, 0), w - 1), min(max(i1, 0), w - 1)]
    return _answer(a, _coords(a), near=near, lin=lin)


@model("levels-above-base", "D counted without level 0 (the clean levels above the base)",
       "levels-after-base")  # fmt: skip
def _above(p: Mapping[str, Any]) -> list[Any] | None:
    a = _A(p)
    if a.pad is None:
        return None
    return _answer(a, _coords(a), d=_clean(a) - 1)


MODELS: list[Model] = [_no_off, _no_scale, _off_texels, _from_one, _no_half, _inside, _sub_wrap,
                       _all, _pad_only, _rounded, _swapped, _sub_idx, _above]  # fmt: skip
