"""Mistakes in GL_NEAREST's texel under the wrap modes (kind ``wrap``).

Sources: teaching experience with the slides' "Texturüberlauf" exercise (modes confused with one
another, the fractional part of a negative coordinate, the texel index rounded or truncated
instead of floored, the clamp to w rather than w − 1, indices counted from 1), and the
specification's coordinate-space mirror (ARB_texture_mirrored_repeat) read with the wrong
parity."""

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

KIND = "wrap"

DEFAULT = (REPEAT, MIRRORED, EDGE, BORDER_MODE)

Rule = Callable[[Fraction, int, str], int]


def _read(p: Mapping[str, Any]) -> tuple[int, list[Fraction], list[str]]:
    return int(p["width"]), [fr(s) for s in p["coords"]], list(p.get("modes") or DEFAULT)


def _rows(
    p: Mapping[str, Any], rule: Rule, only: Callable[[str], bool] = lambda m: True
) -> list[int] | None:
    w, coords, modes = _read(p)
    if not any(only(m) for m in modes):
        return None
    return [rule(s, w, m) if only(m) else nearest(s, w, m) for m in modes for s in coords]


def key(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, nearest)


def _as(mode: str) -> Rule:
    return lambda s, w, m: nearest(s, w, mode)


@model("repeat-for-mirrored", "GL_MIRRORED_REPEAT computed as GL_REPEAT", "repeat-for-mirrored")
def _rep_mir(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, _as(REPEAT), lambda m: m == MIRRORED)


@model("border-as-edge", "GL_CLAMP_TO_BORDER computed as GL_CLAMP_TO_EDGE (the edge texel, not "
       "the border colour)", "clamp-to-border-as-edge")  # fmt: skip
def _border_edge(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, _as(EDGE), lambda m: m == BORDER_MODE)


@model("ceil-not-floor", "the texel index as ⌈s·w⌉ instead of ⌊s·w⌋ in every mode",
       "ceil-not-floor")  # fmt: skip
def _ceil(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, lambda s, w, m: nearest(s, w, m, math.ceil))


@model("fract-of-negative-without-sign", "GL_REPEAT: the fractional part of a negative s taken "
       "as its digits (frac(−0.3) = 0.3, not 0.7)", "negative-mod")  # fmt: skip
def _neg(p: Mapping[str, Any]) -> list[int] | None:
    def rule(s: Fraction, w: int, m: str) -> int:
        a = abs(s)
        return math.floor((a - math.floor(a)) * w)

    return _rows(p, rule, lambda m: m == REPEAT)


@model("rounded-not-floored", "the texel index s·w rounded to the nearest integer instead of "
       "floored, in every mode", "rounded-not-floored")  # fmt: skip
def _round(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, lambda s, w, m: nearest(s, w, m, round_half_up))


@model("truncated-toward-zero", "⌊s·w⌋ of a negative s·w taken as truncation toward zero "
       "(a C cast), in every mode", "truncated-toward-zero")  # fmt: skip
def _trunc(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, lambda s, w, m: nearest(s, w, m, math.trunc))


@model("clamp-to-w", "GL_CLAMP_TO_EDGE: s clamped to [0, 1], then ⌊s·w⌋ without the clamp to "
       "w − 1 (s ≥ 1 gives the index w)", "clamp-to-width")  # fmt: skip
def _clamp_w(p: Mapping[str, Any]) -> list[int] | None:
    def rule(s: Fraction, w: int, m: str) -> int:
        return math.floor(min(max(s, Fraction(0)), Fraction(1)) * w)

    return _rows(p, rule, lambda m: m == EDGE)


@model("indices-from-one", "texel indices counted from 1 (every index one too large, the "
       "border colour as it is)", "one-based")  # fmt: skip
def _one(p: Mapping[str, Any]) -> list[int] | None:
    k = key(p)
    return None if k is None else [v if v == BORDER else v + 1 for v in k]


@model("edge-as-border", "GL_CLAMP_TO_EDGE computed as GL_CLAMP_TO_BORDER (the border colour "
       "outside [0, 1])", "edge-as-border")  # fmt: skip
def _edge_border(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, _as(BORDER_MODE), lambda m: m == EDGE)


@model("mirror-parity-swapped", "GL_MIRRORED_REPEAT mirrored in the even periods instead of the "
       "odd ones", "mirror-parity")  # fmt: skip
def _parity(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, lambda s, w, m: nearest(s + 1, w, MIRRORED), lambda m: m == MIRRORED)


@model("clamp-for-repeat", "GL_REPEAT computed as GL_CLAMP_TO_EDGE", "clamp-for-repeat")
def _clamp_rep(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, _as(EDGE), lambda m: m == REPEAT)


@model("mirrored-for-repeat", "GL_REPEAT computed as GL_MIRRORED_REPEAT", "mirrored-for-repeat")
def _mir_rep(p: Mapping[str, Any]) -> list[int] | None:
    return _rows(p, _as(MIRRORED), lambda m: m == REPEAT)


MODELS: list[Model] = [_rep_mir, _border_edge, _ceil, _neg, _round, _trunc, _clamp_w, _one,
                       _edge_border, _parity, _clamp_rep, _mir_rep]  # fmt: skip
