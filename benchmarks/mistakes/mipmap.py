"""Mistakes in building mip-map levels with the 2×2 box filter (kind ``mipmap``).

Sources: teaching experience with the slides' mip-map exercise (÷2 instead of ÷4, the sum
without the ¼, the four texels of the wrong block, rows and columns exchanged, the rows
written bottom-up, two texels averaged instead of four) and the rounding rules a sheet sets
(each level rounded before the next one is built, OpenGL leaves this open: §8.14.4)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model

KIND = "mipmap"

Grid = list[list[Fraction]]


def _round(x: Fraction, rounding: str) -> Fraction:
    if rounding == "half-up":
        return Fraction(math.floor(x + Fraction(1, 2)))
    if rounding == "floor":
        return Fraction(math.floor(x))
    return x


def _read(p: Mapping[str, Any]) -> tuple[Grid, list[int], str]:
    g = [[Fraction(int(v)) for v in row] for row in p["channel"]]
    n = len(g)
    levels = list(p.get("levels") or range(1, int(math.log2(n)) + 1))
    return g, levels, str(p.get("rounding", "exact"))


def _quad(g: Grid, r: int, c: int) -> Fraction:
    return g[2 * r][2 * c] + g[2 * r][2 * c + 1] + g[2 * r + 1][2 * c] + g[2 * r + 1][2 * c + 1]


Step = Callable[[Grid, int, int], Fraction]


def _chain(p: Mapping[str, Any], step: Step, rounding: str | None = None) -> list[Grid]:
    """Levels 0 … max asked, each from the previous by ``step``, rounded by the policy."""
    g, levels, pol = _read(p)
    rule = pol if rounding is None else rounding
    out = [g]
    for _ in range(max(levels)):
        prev = out[-1]
        m = len(prev) // 2
        out.append([[_round(step(prev, r, c), rule) for c in range(m)] for r in range(m)])
    return out


def _flat(
    p: Mapping[str, Any], pyr: Sequence[Grid], f: Callable[[Grid], Grid] = lambda g: g
) -> list[Fraction]:
    _, levels, _ = _read(p)
    return [v for d in levels for row in f(pyr[d]) for v in row]


def _box(g: Grid, r: int, c: int) -> Fraction:
    return _quad(g, r, c) / 4


def key(p: Mapping[str, Any]) -> list[Fraction]:
    return _flat(p, _chain(p, _box))


@model("divided-by-2", "the four texels' sum divided by 2 instead of 4", "divided-by-2")
def _half(p: Mapping[str, Any]) -> list[Fraction]:
    return _flat(p, _chain(p, lambda g, r, c: _quad(g, r, c) / 2))


@model("sum-not-average", "the four texels added, the ¼ forgotten", "sum-not-average")
def _sum(p: Mapping[str, Any]) -> list[Fraction]:
    return _flat(p, _chain(p, _quad, "exact"))


@model("every-level-from-level-0", "each level's texel from the top-left 2×2 of its block in "
       "level 0 (the filter always applied to the base level)", "from-level-0")  # fmt: skip
def _from0(p: Mapping[str, Any]) -> list[Fraction]:
    g, levels, pol = _read(p)
    out = []
    for d in levels:
        s = 2**d
        m = len(g) // s
        out += [_round(_box([row[s * c: s * c + 2] for row in g[s * r: s * r + 2]], 0, 0), pol)
                for r in range(m) for c in range(m)]  # fmt: skip
    return out


@model("rows-and-columns-exchanged", "C_d[i,j] written with i as the row (each level "
       "transposed)", "transposed")  # fmt: skip
def _transposed(p: Mapping[str, Any]) -> list[Fraction]:
    return _flat(p, _chain(p, _box), lambda g: [list(col) for col in zip(*g, strict=True)])


@model("top-left-texel", "each 2×2 block represented by its top-left texel (point sampling, "
       "no average)", "top-left-texel")  # fmt: skip
def _tl(p: Mapping[str, Any]) -> list[Fraction]:
    return _flat(p, _chain(p, lambda g, r, c: g[2 * r][2 * c]))


@model("two-texels-averaged", "only the two texels of a block's top row averaged",
       "two-texels-averaged")  # fmt: skip
def _two(p: Mapping[str, Any]) -> list[Fraction]:
    return _flat(p, _chain(p, lambda g, r, c: (g[2 * r][2 * c] + g[2 * r][2 * c + 1]) / 2))


@model("rows-bottom-first", "each level's rows written bottom row first (v flipped)",
       "v-flipped")  # fmt: skip
def _flip(p: Mapping[str, Any]) -> list[Fraction]:
    return _flat(p, _chain(p, _box), lambda g: list(reversed(g)))


@model("levels-not-rounded", "the sheet's rounding rule ignored: exact averages",
       "levels-not-rounded")  # fmt: skip
def _exact(p: Mapping[str, Any]) -> list[Fraction] | None:
    if _read(p)[2] == "exact":
        return None
    return _flat(p, _chain(p, _box, "exact"))


@model("other-rounding", "rounded the other way (down for half-up, half-up for down)",
       "other-rounding")  # fmt: skip
def _other(p: Mapping[str, Any]) -> list[Fraction] | None:
    pol = _read(p)[2]
    if pol == "exact":
        return None
    return _flat(p, _chain(p, _box, "floor" if pol == "half-up" else "half-up"))


@model("levels-coarsest-first", "the asked levels written coarsest first (the 1×1 level "
       "before the larger ones)", "levels-reversed")  # fmt: skip
def _reversed(p: Mapping[str, Any]) -> list[Fraction]:
    _, levels, _ = _read(p)
    pyr = _chain(p, _box)
    return [v for d in reversed(levels) for row in pyr[d] for v in row]


@model("rounded-only-at-the-end", "the levels built from exact values and rounded only when "
       "written (not before the next level is built)", "rounded-late")  # fmt: skip
def _late(p: Mapping[str, Any]) -> list[Fraction] | None:
    pol = _read(p)[2]
    if pol == "exact":
        return None
    return [_round(v, pol) for v in _flat(p, _chain(p, _box, "exact"))]


MODELS: list[Model] = [_half, _sum, _from0, _transposed, _tl, _two, _flip, _exact, _other,
                       _reversed, _late]  # fmt: skip
