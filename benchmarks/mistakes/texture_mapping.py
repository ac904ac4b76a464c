"""Mistakes in drawing a textured rectangle with GL_NEAREST and a wrap mode (kind
``texture-mapping``: the drawing, the colours at points, and the choice among pictures).

Sources: teaching experience with the slides' "skizzieren Sie das texturierte Rechteck"
exercise (u and v exchanged, the wrap modes confused, the corners' uv paired with the wrong
corners, t counted from the top, the texel index rounded, the picture drawn mirrored, pixel
corners sampled instead of pixel centres). A model computes the picture the student draws;
in the choice question the student picks the shown picture that equals it (none: skipped)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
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
    nearest,
    round_half_up,
)
from cgtutor.kinds.texturing.texture_mapping import PALETTE, PALETTE_NAMES

KIND = "texture-mapping"

Pair = tuple[Fraction, Fraction]


class _S:
    """A way of drawing: the corners' uv, the wrap mode, and the slips a student makes."""

    def __init__(self, p: Mapping[str, Any], **kw: Any) -> None:
        self.tex = p["texture"]
        self.uv: list[Pair] = [(fr(a), fr(b)) for a, b in p["uv"]]
        self.wrap: str = p["wrap"]
        self.border = p.get("border", "black")
        self.cols, self.rows = (int(v) for v in p.get("size", [8, 4]))
        self.index: Callable[[Fraction], int] = math.floor
        self.swap = self.flip_rows = self.flip_u = self.corner = self.flip_y = False
        for k, v in kw.items():
            setattr(self, k, v)

    def colour(self, x: Fraction, y: Fraction) -> str:
        if self.flip_y:
            y = 1 - y
        bl, br, _, tl = self.uv
        s = bl[0] + x * (br[0] - bl[0]) + y * (tl[0] - bl[0])
        t = bl[1] + x * (br[1] - bl[1]) + y * (tl[1] - bl[1])
        if self.swap:
            s, t = t, s
        h, w = len(self.tex), len(self.tex[0])
        i = nearest(s, w, self.wrap, self.index)
        j = nearest(t, h, self.wrap, self.index)
        if BORDER in (i, j):
            return self.border
        if self.flip_u:
            i = w - 1 - i
        return self.tex[j if self.flip_rows else h - 1 - j][i]

    def picture(self) -> list[list[str]]:
        if self.corner:
            xs = [Fraction(c, self.cols) for c in range(self.cols)]
            ys = [Fraction(self.rows - r, self.rows) for r in range(self.rows)]
        else:
            xs = [Fraction(2 * c + 1, 2 * self.cols) for c in range(self.cols)]
            ys = [Fraction(2 * (self.rows - 1 - r) + 1, 2 * self.rows) for r in range(self.rows)]
        return [[self.colour(x, y) for x in xs] for y in ys]


def _rgb(name: Any) -> tuple[float, ...]:
    if isinstance(name, str):
        return tuple(float(c) for c in PALETTE[name][0])
    return tuple(float(fr(c)) for c in name)


def _answer(p: Mapping[str, Any], sampler: _S) -> list[int] | None:
    """The student's answer in the question's form, or None (a choice question whose
    pictures do not show the student's picture)."""
    q = p.get("question", "choice")
    if q == "draw":
        return [PALETTE_NAMES.index(c) for row in sampler.picture() for c in row]
    if q == "texels":
        return [PALETTE_NAMES.index(sampler.colour(fr(x), fr(y))) for x, y in p["points"]]
    from cgtutor.kinds import get_kind

    mine = [[_rgb(c) for c in row] for row in sampler.picture()]
    shown = [f for f in get_kind(KIND).statement(p, "en").figures[1:]]
    for k, fig in enumerate(shown):
        cells = [[tuple(float(v) for v in c) for c in row] for row in fig.data["cells"]]
        if cells == mine:
            return [k]
    return None


def key(p: Mapping[str, Any]) -> list[int] | None:
    return _answer(p, _S(p))


def _drawn(**kw: Any) -> Callable[[Mapping[str, Any]], list[int] | None]:
    def fn(p: Mapping[str, Any]) -> list[int] | None:
        return _answer(p, _S(p, **kw))

    return fn


def _mode(p: Mapping[str, Any], wrap: str) -> list[int] | None:
    return _answer(p, _S(p, wrap=wrap))


_swap = model("u-v-exchanged", "s taken from v and t from u", "uv-swapped")(_drawn(swap=True))


@model("clamp-for-repeat", "a repeating mode drawn clamped (CLAMP_TO_EDGE), or a clamping mode "
       "drawn repeated", "clamp-for-repeat")  # fmt: skip
def _clamp(p: Mapping[str, Any]) -> list[int] | None:
    return _mode(p, REPEAT if p["wrap"] in (EDGE, BORDER_MODE) else EDGE)


@model("mirrored-for-repeat", "GL_REPEAT drawn mirrored", "mirrored-for-repeat")
def _mir(p: Mapping[str, Any]) -> list[int] | None:
    return _mode(p, MIRRORED) if p["wrap"] == REPEAT else None


@model("repeat-for-mirrored", "GL_MIRRORED_REPEAT drawn repeated", "repeat-for-mirrored")
def _rep(p: Mapping[str, Any]) -> list[int] | None:
    return _mode(p, REPEAT) if p["wrap"] == MIRRORED else None


@model("border-as-edge", "GL_CLAMP_TO_BORDER drawn as GL_CLAMP_TO_EDGE",
       "clamp-to-border-as-edge")  # fmt: skip
def _border(p: Mapping[str, Any]) -> list[int] | None:
    return _mode(p, EDGE) if p["wrap"] == BORDER_MODE else None


@model("corners-rotated-forward", "the corners' uv given to the next corner (bl's uv at br …)",
       "rotated")  # fmt: skip
def _rot_f(p: Mapping[str, Any]) -> list[int] | None:
    uv = [(fr(a), fr(b)) for a, b in p["uv"]]
    return _answer(p, _S(p, uv=[uv[1], uv[2], uv[3], uv[0]]))


@model("corners-rotated-back", "the corners' uv given to the previous corner", "rotated")
def _rot_b(p: Mapping[str, Any]) -> list[int] | None:
    uv = [(fr(a), fr(b)) for a, b in p["uv"]]
    return _answer(p, _S(p, uv=[uv[3], uv[0], uv[1], uv[2]]))


_vflip = model("t-from-the-top", "t counted from the texture's top row (the first row as "
               "written at t = 0)", "v-flipped")(_drawn(flip_rows=True))  # fmt: skip
_round = model("texel-index-rounded", "the texel index s·w rounded instead of floored",
               "texel-rounded")(_drawn(index=round_half_up))  # fmt: skip
_uflip = model("s-from-the-right", "s counted from the texture's right edge (the picture "
               "mirrored left to right)", "u-flipped")(_drawn(flip_u=True))  # fmt: skip
_corner = model("pixel-corners-sampled", "each pixel sampled at its corner, not its centre",
                "pixel-corner")(_drawn(corner=True))  # fmt: skip


@model("edge-as-border", "GL_CLAMP_TO_EDGE drawn with the border colour outside [0, 1]",
       "edge-as-border")  # fmt: skip
def _edge(p: Mapping[str, Any]) -> list[int] | None:
    return _mode(p, BORDER_MODE) if p["wrap"] == EDGE else None


MODELS: list[Model] = [_swap, _clamp, _mir, _rep, _border, _rot_f, _rot_b, _vflip, _round,
                       _uflip, _corner, _edge]  # fmt: skip
