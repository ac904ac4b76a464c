"""Exercise kind ``mipmap``: all mip-map levels of one n×n texture channel (docs/conventions.md §6).

The slides' exercise: the 4×4 red channel 159 160 133 133 / 157 156 133 133 / 110 113 8 107 /
116 113 208 109 reduced with the 2×2 box filter
C_d[i,j] = ¼ (C_{d−1}[2i,2j] + C_{d−1}[2i+1,2j] + C_{d−1}[2i,2j+1] + C_{d−1}[2i+1,2j+1])
gives level 1 = 158 133 / 113 108 and level 2 = 128.

Parameters (JSON/TOML form, as :meth:`MipmapKind.validate` returns them)::

    channel   = [[159, 160, 133, 133], ...]   # n×n integers 0..255, n = 2^k, 2 ≤ n ≤ 256
    levels    = [1, 2]                         # the levels asked (default: every level ≥ 1;
                                               # above 32×32 the levels of ≤ 16×16 texels)
    rounding  = "exact"                        # or "half-up" / "floor" (math.mipmap.Rounding)
    tolerance = { places = 2 }                 # optional

The answer is every asked level's texels row by row (top row first), level after level
(``158 133; 113 108; 128``, one value per line, or ``158 133 / 113 108 / 128``). As on the
slides, C_d[i,j] is the texel in column i (i runs over the width) and row j; as in every
figure of a grid (:func:`cgtutor.kinds.base.rows_convention`) the figure shows the top row
first, each row labelled with its j, and j = 0 is the bottom row (OpenGL's order, as in
``trilinear``); the labels of the key follow that (the first value written is
C_d[0, m − 1]). The box formula is the same either way round. Each level is a part of the
answer: a level computed correctly from the student's own previous level earns its credit
(:meth:`MipmapKind.follow_through`).
An answer that leaves out the last level asked is named ("missing-last-level") and graded on
the levels it gives (:meth:`MipmapKind.grade`).

Large textures (32×32 … 256×256). By hand one computes the levels of a 4×4 or 8×8 texture; a
larger one belongs to an exercise where the levels are computed with a program, and what an
instructor checks is a few small levels, not 256² + 128² + … values. So the answer holds the
asked levels only, at most MAX_ANSWER_VALUES = 341 values (every level of a 32×32 texture, or
the five smallest of any: 16×16 … 1×1), well inside the answer parser's limits; a sheet that
asks more is refused (field ``levels``), and without ``levels`` a texture above 32×32 asks its
levels of at most 16×16 texels (for 256×256: levels 4 … 8). The statement's picture shows the
top-left 16×16 texels with an ellipsis row and column and says so (the whole texture is in the
sheet); the worked solution works a level of more than 8×8 texels by its first texel and a
summary; the tutor's steps (:meth:`MipmapKind.steps`) start at the first level of at most 256
values. Generated variants stay 4×4 and 8×8.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import (
    Tolerance,
    canonical_text,
    fraction_tex,
    fraction_text,
)
from cgtutor.errors import AnswerFormatError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import (
    Basis,
    CheckResult,
    Expected,
    Misconception,
    Step,
    TutorStep,
    tr,
    variant_cache,
)
from cgtutor.kinds.text import num
from cgtutor.math import mipmap as mm

#: Smallest and largest texture size n (n = 2^k) a sheet may give.
MIN_SIZE = 2
MAX_SIZE = 256
#: Most values an answer may hold: every level of a 32×32 texture, or the five smallest
#: levels of any (16² + 8² + 4² + 2² + 1 = 341). Well inside the answer parser's limits
#: (1,024 values, 4,000 characters: 341 values of "127.75" and a separator are 2,387).
MAX_ANSWER_VALUES = 341
#: Without ``levels``, a texture up to this size asks every level; a larger one asks the
#: levels of at most this many texels per side (the five smallest: 16×16 … 1×1).
FULL_LEVELS_SIZE = 32
DEFAULT_LEVEL_SIDE = 16
#: The statement's picture of a channel shows at most FIGURE_CELLS × FIGURE_CELLS texels (the
#: top-left corner, then an ellipsis column and row): 17 columns of 3-digit values fit 80.
FIGURE_CELLS = 16
ELLIPSIS = "…"
#: The worked solution works every texel of a level with at most EXPLAIN_SIDE texels per side
#: (every level of a texture up to 16×16); a larger level shows its first texel worked and a
#: summary.
EXPLAIN_SIDE = 8
#: A tutor step (one level) holds at most this many values (a 16×16 level); the steps of a
#: larger texture start at the first level that small, computed from level 0.
MAX_STEP_VALUES = 256
#: The answer format's example writes out at most this many values (every level of 16×16);
#: a longer answer is described by its rows.
EXAMPLE_VALUES = 85
#: Texel values are 8-bit unsigned (as on the slides).
VALUE_MIN = 0
VALUE_MAX = 255
#: Generated sizes: mostly the slides' 4×4; rarely 8×8, then only the two smallest levels are
#: asked (five numbers, as for 4×4).
GENERATED_SIZES = (4,) * 9 + (8,)
GENERATED_LEVELS = {4: (1, 2), 8: (2, 3)}
#: Range of the overall average (the 1×1 level) of a generated channel, and at most one texel
#: in CLIPPED_SHARE may be 0 or 255 (keeps numbers like the slides': 8 … 208, not all 255).
GENERATED_AVERAGE = (48, 207)
CLIPPED_SHARE = 8
#: One in GEN_ROUNDED_ONE_IN generated variants has averages that are not whole numbers and a
#: rounding rule (half-up or floor, stated in the text); at least GEN_MIN_FRACTIONS of the
#: first asked level's exact averages are then fractions.
GEN_ROUNDED_ONE_IN = 3
GEN_ROUNDINGS = (mm.Rounding.HALF_UP, mm.Rounding.FLOOR)
GEN_MIN_FRACTIONS = 2
#: Bounded rejection sampling in :meth:`MipmapKind.generate`.
MAX_TRIES = 200
#: Precision for hand-written sheets whose exact levels are not integers: the exact fraction
#: or 2 decimal places (every level value has a terminating decimal expansion, 1/4^d).
FRACTIONAL_TOLERANCE = Tolerance.places(2)
#: Integral answer keys are checked exactly.
INTEGER_TOLERANCE = Tolerance.absolute(0)

#: Mistakes every generated variant must tell apart from the key and from each other
#: ("rounded-levels" only differs when exact levels are not integers, never in an exact
#: generated variant; a GPU's rounded blends can be the key of a rounded one).
REQUIRED_CODES = frozenset(
    {"gpu-8bit-rounding", "from-level-0", "sum-not-average", "transposed", "top-left-texel"}
)
REQUIRED_ROUNDED = frozenset(
    {"from-level-0", "sum-not-average", "transposed", "top-left-texel", "levels-not-rounded"}
)
MISSING_LAST_LEVEL = "missing-last-level"

FIELDS = ("channel", "levels", "rounding", "tolerance")

#: `` / `` between values: a row separator when the parser read it as a division.

Grid = tuple[tuple[Fraction, ...], ...]

_ROUNDING_TEXT = {
    mm.Rounding.HALF_UP: (
        "Runden Sie jede Stufe auf ganze Zahlen (x,5 wird aufgerundet), bevor Sie die nächste "
        "berechnen.",
        "Round every level to whole numbers (x.5 rounds up) before computing the next one.",
    ),
    mm.Rounding.FLOOR: (
        "Runden Sie jede Stufe auf ganze Zahlen ab, bevor Sie die nächste berechnen.",
        "Round every level down to whole numbers before computing the next one.",
    ),
}

_ROUNDED_WORD = {
    mm.Rounding.HALF_UP: ("gerundet (x,5 aufgerundet)", "rounded (x.5 up)"),
    mm.Rounding.FLOOR: ("abgerundet", "rounded down"),
}

# --------------------------------------------------------------------------------------------
# the answer key and the mistakes (all cached on a frozen key: channel, levels, rounding)
# --------------------------------------------------------------------------------------------

_Key = tuple[tuple[tuple[int, ...], ...], tuple[int, ...], str]

if TYPE_CHECKING:
    import random

    from cgtutor.answers import Answer
    from cgtutor.kinds.glcheck import GLComparison


def _default_levels(n: int) -> list[int]:
    """The levels asked when a sheet names none: every level ≥ 1 of a texture up to
    FULL_LEVELS_SIZE, else the levels of at most DEFAULT_LEVEL_SIDE texels per side."""
    last = n.bit_length() - 1
    if n <= FULL_LEVELS_SIZE:
        return list(range(1, last + 1))
    return [d for d in range(1, last + 1) if n >> d <= DEFAULT_LEVEL_SIDE]


def _key(params: Mapping[str, Any]) -> _Key:
    channel = tuple(tuple(int(v) for v in row) for row in params["channel"])
    n = len(channel)
    levels = tuple(params.get("levels") or _default_levels(n))
    return channel, levels, str(params.get("rounding", mm.Rounding.EXACT))


def _flatten(grids: Sequence[Grid]) -> tuple[Fraction, ...]:
    return tuple(v for g in grids for row in g for v in row)


def _transpose(g: Grid) -> Grid:
    return tuple(zip(*g, strict=True))


def _rounded(x: Fraction, rounding: str) -> Fraction:
    """The sheet's rounding policy (as cgtutor.math.mipmap.Rounding) applied to one value."""
    if rounding == mm.Rounding.HALF_UP:
        return Fraction(math.floor(x + Fraction(1, 2)))
    if rounding == mm.Rounding.FLOOR:
        return Fraction(math.floor(x))
    return x


def _corner_level(channel: Grid, d: int, rounding: str) -> Grid:
    """Level d taken straight from level 0: only the top-left 2×2 of each 2^d×2^d block
    (rounded by the sheet's policy, as the key's levels are)."""
    s = 2**d
    m = len(channel) // s
    return tuple(
        tuple(
            _rounded(
                (
                    channel[s * i][s * j]
                    + channel[s * i + 1][s * j]
                    + channel[s * i][s * j + 1]
                    + channel[s * i + 1][s * j + 1]
                )
                / 4,
                rounding,
            )
            for j in range(m)
        )
        for i in range(m)
    )


def _top_left_level(channel: Grid, d: int) -> Grid:
    """Level d when every step picks the top-left texel of each 2×2 block instead of
    averaging the four: the level-0 texel at the top-left of each 2^d×2^d block."""
    s = 2**d
    m = len(channel) // s
    return tuple(tuple(channel[s * r][s * c] for c in range(m)) for r in range(m))


def _other_rounding(rounding: str) -> str:
    """The rounding a student uses who rounds the other way than the exercise says."""
    return mm.Rounding.FLOOR if rounding == mm.Rounding.HALF_UP else mm.Rounding.HALF_UP


def _box_sum(g: Grid) -> Grid:
    """One step of the 'sum-not-average' mistake: the four texels of each 2×2 block added."""
    m = len(g) // 2
    return tuple(
        tuple(g[2 * i][2 * j] + g[2 * i][2 * j + 1] + g[2 * i + 1][2 * j] + g[2 * i + 1][2 * j + 1]
              for j in range(m))
        for i in range(m)
    )  # fmt: skip


def _sum_levels(channel: Sequence[Sequence[int]], top: int) -> list[Grid]:
    """Levels 0 … top when every step adds the four texels and forgets the ¼ (block sums,
    each level from the previous one; summed as integers)."""
    out: list[Any] = [tuple(tuple(int(v) for v in row) for row in channel)]
    for _ in range(top):
        out.append(_box_sum(out[-1]))
    return [tuple(tuple(Fraction(v) for v in row) for row in g) for g in out]


@variant_cache(512)
def _solve(key: _Key) -> tuple[list[Grid], tuple[tuple[str, tuple[Fraction, ...]], ...]]:
    """The pyramid under the sheet's rounding (levels 0 … max asked) and every mistake's
    answer (before filtering out those that coincide with the key)."""
    channel_i, levels, rounding = key
    top = max(levels)
    pyr = mm.pyramid(channel_i, rounding=rounding, max_level=top)
    channel = pyr[0]
    wrong: list[tuple[str, tuple[Fraction, ...]]] = []
    mesa = mm.mesa_u8_pyramid(channel_i, max_level=top)
    mesa_levels = [tuple(tuple(Fraction(int(v)) for v in row) for row in mesa[d]) for d in levels]
    wrong.append(("gpu-8bit-rounding", _flatten(mesa_levels)))
    wrong.append(("from-level-0", _flatten([_corner_level(channel, d, rounding) for d in levels])))
    sums = _sum_levels(channel_i, top)
    wrong.append(("sum-not-average", _flatten([sums[d] for d in levels])))
    wrong.append(("transposed", _flatten([_transpose(pyr[d]) for d in levels])))
    wrong.append(("top-left-texel", _flatten([_top_left_level(channel, d) for d in levels])))
    if rounding == mm.Rounding.EXACT:
        half_up = mm.pyramid(channel, rounding=mm.Rounding.HALF_UP, max_level=top)
        wrong.append(("rounded-levels", _flatten([half_up[d] for d in levels])))
    else:
        exact = mm.pyramid(channel, max_level=top)
        wrong.append(("levels-not-rounded", _flatten([exact[d] for d in levels])))
        other = mm.pyramid(channel, rounding=_other_rounding(rounding), max_level=top)
        wrong.append(("other-rounding", _flatten([other[d] for d in levels])))
    return pyr, tuple(wrong)


def _finer_mistakes(key: _Key) -> list[Misconception]:
    """The mistakes named after those of :func:`_solve` (:func:`add_distinct`): ÷ 2 instead of
    ÷ 4, two texels averaged, each level's rows written bottom-up, the levels written coarsest
    first, and (with a rounding rule) the levels rounded only when written."""
    channel_i, levels, rounding = key
    top = max(levels)
    pyr = mm.pyramid(channel_i, rounding=rounding, max_level=top)

    def chain(step: Any) -> list[Grid]:
        out = [pyr[0]]
        for _ in range(top):
            g = out[-1]
            m = len(g) // 2
            out.append(tuple(tuple(_rounded(step(g, r, c), rounding) for c in range(m))
                             for r in range(m)))  # fmt: skip
        return out

    def quad(g: Grid, r: int, c: int) -> Fraction:
        return g[2 * r][2 * c] + g[2 * r][2 * c + 1] + g[2 * r + 1][2 * c] + g[2 * r + 1][2 * c + 1]

    halved = chain(lambda g, r, c: quad(g, r, c) / 2)
    two = chain(lambda g, r, c: (g[2 * r][2 * c] + g[2 * r][2 * c + 1]) / 2)
    out = [
        Misconception("divided-by-2", _flatten([halved[d] for d in levels])),
        Misconception("two-texels-averaged", _flatten([two[d] for d in levels])),
        Misconception("v-flipped", _flatten([tuple(reversed(pyr[d])) for d in levels])),
    ]
    if len(levels) > 1:
        out.append(Misconception("levels-reversed", _flatten([pyr[d] for d in reversed(levels)])))
    if rounding != mm.Rounding.EXACT:
        exact = mm.pyramid(channel_i, max_level=top)
        late = [
            tuple(tuple(_rounded(v, rounding) for v in row) for row in exact[d]) for d in levels
        ]
        out.append(Misconception("rounded-late", _flatten(late)))
    return out


# --------------------------------------------------------------------------------------------
# steps (practice --steps): level after level, each from the student's own previous level
# --------------------------------------------------------------------------------------------


def _box_average(g: Sequence[Sequence[Fraction]]) -> Grid:
    """The exact 2×2 box averages of a level (rows of values, top row first)."""
    m = len(g) // 2
    return tuple(
        tuple((g[2 * r][2 * c] + g[2 * r][2 * c + 1] + g[2 * r + 1][2 * c]
               + g[2 * r + 1][2 * c + 1]) / 4 for c in range(m))
        for r in range(m)
    )  # fmt: skip


def _round_grid(g: Grid, rounding: str) -> Grid:
    return tuple(tuple(_rounded(v, rounding) for v in row) for row in g)


def _grid_of(values: Sequence[Fraction], m: int) -> Grid:
    return tuple(tuple(Fraction(v) for v in values[r * m : (r + 1) * m]) for r in range(m))


def _level_mistakes(
    prev: Grid, channel: Grid, d: int, rounding: str
) -> list[tuple[str, tuple[Fraction, ...]]]:
    """What the named mistakes give for level d when made in this step, from the level
    ``prev`` the step is computed from (the student's own where given)."""
    box = _box_average(prev)
    m = len(box)
    out: list[tuple[str, tuple[Fraction, ...]]] = [
        ("sum-not-average", _flatten([tuple(tuple(4 * v for v in row) for row in box)])),
        ("top-left-texel",
         tuple(prev[2 * r][2 * c] for r in range(m) for c in range(m))),
        ("transposed", _flatten([_transpose(_round_grid(box, rounding))])),
    ]  # fmt: skip
    if all(v.denominator == 1 and VALUE_MIN <= v <= VALUE_MAX for row in prev for v in row):
        gpu = mm.mesa_u8_pyramid([[int(v) for v in row] for row in prev], max_level=1)[1]
        out.append(("gpu-8bit-rounding", tuple(Fraction(int(v)) for row in gpu for v in row)))
    if d >= 2:
        out.append(("from-level-0", _flatten([_corner_level(channel, d, rounding)])))
    if rounding == mm.Rounding.EXACT:
        out.append(("rounded-levels", _flatten([_round_grid(box, mm.Rounding.HALF_UP)])))
    else:
        out.append(("levels-not-rounded", _flatten([box])))
        out.append(("other-rounding", _flatten([_round_grid(box, _other_rounding(rounding))])))
    return out


def _fractions_in_first_level(params: Mapping[str, Any]) -> int:
    """How many box averages of the first asked level are not whole numbers (before the
    exercise's rounding; built from the rounded previous level)."""
    key = _key(params)
    pyr, _ = _solve(key)
    d = key[1][0]
    raw = mm.box_reduce(pyr[d - 1])
    return sum(1 for row in raw for v in row if v.denominator != 1)


def _looks_like_slides(channel: Sequence[Sequence[int]]) -> bool:
    """A generated channel like the slides': a mid-range overall average, and few texels
    clipped to 0 or 255 (a bright or dark average forces its block towards the bound)."""
    n = len(channel)
    flat = [v for row in channel for v in row]
    clipped = sum(v in (VALUE_MIN, VALUE_MAX) for v in flat)
    return (
        GENERATED_AVERAGE[0] * n * n <= sum(flat) <= GENERATED_AVERAGE[1] * n * n
        and clipped * CLIPPED_SHARE <= n * n
    )


# --------------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------------


def _channel(value: Any, exercise: str | None) -> list[list[int]]:
    fld = "channel"
    if not isinstance(value, Sequence) or isinstance(value, str) or not value:
        raise SheetError(
            "expected a list of rows of texel values (integers 0..255)",
            exercise=exercise,
            field=fld,
            message_de="erwartet wird eine Liste von Zeilen aus Texelwerten (ganze Zahlen von 0 "
            "bis 255)",
        )
    rows: list[list[int]] = []
    grid = schema.grid_rows(value, "texel values", "Texelwerten", exercise=exercise, field=fld)
    for r, row in enumerate(grid):
        rows.append(
            [
                schema.integer(
                    v,
                    exercise=exercise,
                    field=f"channel[{r}][{c}]",
                    minimum=VALUE_MIN,
                    maximum=VALUE_MAX,
                )
                for c, v in enumerate(row)
            ]
        )
    h, w = len(rows), len(rows[0])
    if w != h:
        raise SheetError(
            f"the channel has {h} rows of {w} values; a mip-map exercise needs a square n×n "
            "texture",
            exercise=exercise,
            field=fld,
            message_de=f"der Kanal hat {h} Zeilen aus je {w} Werten; eine Mip-Map-Aufgabe "
            "braucht eine quadratische n×n-Textur",
        )
    if h & (h - 1):
        raise SheetError(
            f"the size {h}×{h} is not a power of two; the slides' mip-maps need n = 2^k "
            f"(2, 4, 8, …, {MAX_SIZE})",
            exercise=exercise,
            field=fld,
            message_de=f"die Größe {h}×{h} ist keine Zweierpotenz; die Mip-Maps der Folien "
            f"brauchen n = 2^k (also 2, 4, 8, … bis {MAX_SIZE})",
        )
    if not MIN_SIZE <= h <= MAX_SIZE:
        raise SheetError(
            f"the size {h}×{h} is not allowed: a mip-map exercise needs n = 2^k with "
            f"{MIN_SIZE} ≤ n ≤ {MAX_SIZE}",
            exercise=exercise,
            field=fld,
            message_de=f"die Größe {h}×{h} ist nicht erlaubt: Eine Mip-Map-Aufgabe braucht n = "
            f"2^k mit {MIN_SIZE} ≤ n ≤ {MAX_SIZE}",
        )
    return rows


def _levels(value: Any, n: int, exercise: str | None) -> list[int]:
    last = n.bit_length() - 1
    if value is None:
        return _default_levels(n)
    if not isinstance(value, Sequence) or isinstance(value, str) or not value:
        raise SheetError(
            f"expected a non-empty list of level numbers from 1 to {last}",
            exercise=exercise,
            field="levels",
            message_de=f"erwartet wird eine nichtleere Liste von Stufennummern von 1 bis {last}",
        )
    out = [
        schema.integer(v, exercise=exercise, field=f"levels[{i}]", minimum=1, maximum=last)
        for i, v in enumerate(value)
    ]
    if len(set(out)) != len(out):
        raise SheetError(
            "a level is listed twice",
            exercise=exercise,
            field="levels",
            message_de="eine Stufe steht zweimal in der Liste",
        )
    count = sum((n >> d) ** 2 for d in out)
    if count > MAX_ANSWER_VALUES:
        raise SheetError(
            f"the levels asked hold {count:,} values in all; an answer may hold at most "
            f"{MAX_ANSWER_VALUES} (ask smaller levels: level d of {n}×{n} has (n/2^d)² "
            f"values, e.g. levels = {_default_levels(n)})",
            exercise=exercise,
            field="levels",
            message_de=f"die gefragten Stufen enthalten zusammen {schema.de_int(count)} Werte; "
            f"eine Antwort darf höchstens {MAX_ANSWER_VALUES} enthalten (fragen Sie "
            f"kleinere Stufen: Stufe d von {n}×{n} hat (n/2^d)² Werte, z. B. levels = "
            f"{_default_levels(n)})",
        )
    return sorted(out)


# --------------------------------------------------------------------------------------------
# texts
# --------------------------------------------------------------------------------------------


def _exact_text(values: Sequence[Fraction | float], rows: Sequence[int] | None, lang: str) -> str:
    """The key with exact fractions (``317/2``), rows joined by ``; `` like canonical_text."""
    texts = [fraction_text(Fraction(v)) for v in values]
    if rows is None:
        return tr(lang, de="; ", en=", ").join(texts)
    out, k = [], 0
    for r in rows:
        out.append(" ".join(texts[k : k + r]))
        k += r
    return "; ".join(out)


def _article(n: int) -> str:
    """English article before "n×n" as read aloud ("an 8×8", "a 4×4")."""
    return "an" if str(n).startswith("8") else "a"


def _word(levels: Sequence[int], lang: str) -> str:
    one = len(levels) == 1
    return tr(lang, de="Stufe" if one else "Stufen", en="level" if one else "levels")


def _channel_figure(channel: Sequence[Sequence[int]], lang: str) -> kb.Figure:
    """Level 0 as a grid; a channel wider than FIGURE_CELLS shows its top-left
    FIGURE_CELLS × FIGURE_CELLS texels (row and column numbers stay those of the texture),
    an ellipsis column and row, and a caption that says so."""
    n = len(channel)
    if n <= FIGURE_CELLS:
        cells: list[list[Any]] = [list(row) for row in channel]
        caption = tr(lang, de=f"Stufe 0 ({n}×{n})", en=f"Level 0 ({n}×{n})")
    else:
        k = FIGURE_CELLS
        cells = [[*channel[r][:k], ELLIPSIS] for r in range(k)]
        cells.append([ELLIPSIS] * (k + 1))
        caption = tr(
            lang,
            de=f"Stufe 0 ({n}×{n}), gezeigt sind die oberen linken {k}×{k} Texel; die ganze "
            "Textur steht im Aufgabenblatt",
            en=f"Level 0 ({n}×{n}), showing the top-left {k}×{k} texels; the whole texture "
            "is in the sheet",
        )
    data: dict[str, Any] = {"cells": cells, "picture": "pyramid", "origin": "bottom-left"}
    if n > FIGURE_CELLS:  # what a handout cannot show (cgtutor.outputs.figures refuses it)
        data["truncated"] = {"size": [n, n], "shown": FIGURE_CELLS}
    return kb.Figure(type="grid", data=data, caption=caption)


def _labels(d: int, m: int) -> tuple[str, ...]:
    """The labels of level ``d`` (m × m) in the order the answer writes its values: row by
    row, the top row (j = m − 1) first, i ascending in each row; j = 0 is the bottom row
    (:func:`cgtutor.kinds.base.rows_convention`)."""
    return tuple(f"C{d}[{i},{j}]" for j in reversed(range(m)) for i in range(m))


def _shape_text(n: int, levels: Sequence[int], lang: str) -> str:
    """The shape of a long answer in words: per asked level its rows of values."""
    parts = []
    for d in levels:
        m = n >> d
        if m == 1:
            parts.append(tr(lang, de=f"Stufe {d}: ein Wert", en=f"level {d}: one value"))
        else:
            parts.append(
                tr(lang, de=f"Stufe {d}: {m} Zeilen mit je {m} Werten",
                   en=f"level {d}: {m} rows of {m} values")
            )  # fmt: skip
    return "; ".join(parts)


def _levels_text(levels: Sequence[int], lang: str) -> str:
    words = [str(d) for d in levels]
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + tr(lang, de=" und ", en=" and ") + words[-1]


def _folded(values: Sequence[Fraction], lang: str, shown: int = FIGURE_CELLS) -> str:
    """At most ``shown`` values of a long list, then how many there are in all."""
    head = " ".join(num(v, lang) for v in values[:shown])
    if len(values) <= shown:
        return head
    rest = f"{len(values):,}".replace(",", "." if lang == "de" else ",")
    return head + tr(lang, de=f" … ({rest} Werte)", en=f" … ({rest} values)")


def _level_summary(d: int, grid: Grid, rounding: str, lang: str) -> Step:
    """The worked solution's line for a level too large to work texel by texel: the same
    rule for every texel, its first row shown (folded), its smallest and largest value."""
    side = len(grid)
    flat = [v for row in grid for v in row]
    rounded = rounding != mm.Rounding.EXACT
    de_how = " und gerundet" if rounded else ""
    en_how = " and rounded" if rounded else ""
    return Step(
        title=tr(
            lang,
            de=f"Stufe {d} ({side}×{side}): alle Texel ebenso",
            en=f"Level {d} ({side}×{side}): every texel alike",
        ),
        formula=f"C{d}[i,j] = ¼ (C{d - 1}[2i,2j] + C{d - 1}[2i+1,2j] + C{d - 1}[2i,2j+1] "
        f"+ C{d - 1}[2i+1,2j+1])",
        substitution=tr(lang, de="oberste Zeile: ", en="top row: ") + _folded(list(grid[0]), lang),
        note=tr(
            lang,
            de=f"{side * side} Mittelwerte{de_how}, von {num(min(flat), lang)} bis "
            f"{num(max(flat), lang)}; ausgeschrieben wird jede Stufe bis {EXPLAIN_SIDE}×"
            f"{EXPLAIN_SIDE}.",
            en=f"{side * side} averages{en_how}, from {num(min(flat), lang)} to "
            f"{num(max(flat), lang)}; each level up to {EXPLAIN_SIDE}×{EXPLAIN_SIDE} is worked "
            "texel by texel.",
        ),
    )


class MipmapKind(kb.Kind):
    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    """All (or some) mip-map levels of an n×n channel by the slides' 2×2 box filter."""

    # -- generate / validate ------------------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        """A variant: mostly the slides' 4×4 with whole-number averages ("exact"); one in
        GEN_ROUNDED_ONE_IN has averages that are not whole numbers and a rounding rule. Every
        named mistake gives its own answer, none a null answer's."""
        rounding = mm.Rounding.EXACT
        if rng.randint(1, GEN_ROUNDED_ONE_IN) == 1:
            rounding = rng.choice(GEN_ROUNDINGS)
        params: dict[str, Any] = {}
        for _ in range(MAX_TRIES):
            n = rng.choice(GENERATED_SIZES)
            if rounding == mm.Rounding.EXACT:
                channel = mm.make_integral_channel(rng, n, VALUE_MIN, VALUE_MAX)
            else:
                channel = tuple(
                    tuple(rng.randint(VALUE_MIN, VALUE_MAX) for _ in range(n)) for _ in range(n)
                )
            params = {
                "channel": [list(row) for row in channel],
                "levels": list(GENERATED_LEVELS[n]),
                "rounding": str(rounding),
            }
            if not _looks_like_slides(channel):
                continue
            if (
                rounding != mm.Rounding.EXACT
                and _fractions_in_first_level(params) < GEN_MIN_FRACTIONS
            ):
                continue
            required = REQUIRED_CODES if rounding == mm.Rounding.EXACT else REQUIRED_ROUNDED
            if self.teaching(params, required):
                return params
        return params  # pragma: no cover - 200 rejections in a row do not happen

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        schema.no_unknown(params, FIELDS, exercise=exercise)
        channel = _channel(schema.require(params, "channel", exercise=exercise), exercise)
        levels = _levels(params.get("levels"), len(channel), exercise)
        rounding = schema.choice(
            params.get("rounding", str(mm.Rounding.EXACT)),
            [str(r) for r in mm.Rounding],
            exercise=exercise,
            field="rounding",
        )
        out: dict[str, Any] = {"channel": channel, "levels": levels, "rounding": rounding}
        if "tolerance" in params:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=exercise)
        return out

    # -- key and mistakes ---------------------------------------------------------------
    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        exp = self.compute_key(params)
        named = self._kept_apart(params, exp)
        return exp, tuple(kb.add_distinct(exp, named, _finer_mistakes(_key(params))))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        key = _key(params)
        pyr, _ = _solve(key)
        levels = key[1]
        values = _flatten([pyr[d] for d in levels])
        # C_d[i,j]: i the column, j the row, j = 0 the bottom row (rows_convention); values
        # row by row, the top row (j = m − 1) first
        labels = tuple(label for d in levels for label in _labels(d, len(pyr[d])))
        rows = tuple(len(pyr[d]) for d in levels for _ in pyr[d])
        parts = kit.consecutive_parts(len(pyr[d]) ** 2 for d in levels)
        integer = all(v.denominator == 1 for v in values)
        if "tolerance" in params:
            tol = schema.tolerance_of(params, FRACTIONAL_TOLERANCE)
        else:
            tol = INTEGER_TOLERANCE if integer else FRACTIONAL_TOLERANCE
        return Expected(
            values=values,
            labels=labels,
            tolerance=tol,
            rows=rows if len(rows) >= 2 else None,
            integer=integer,
            parts=parts,
        )

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (:func:`_finer_mistakes`) may coincide with them."""
        return self._kept_apart(params, self.expected(params))

    def _kept_apart(self, params: Mapping[str, Any], exp: Expected) -> list[Misconception]:
        tol = exp.tolerance
        out: list[Misconception] = []
        for code, values in _solve(_key(params))[1]:
            if not kb.same_values(values, exp.values, tol):
                out.append(Misconception(code, values))
        return out

    #: follow_through gives values for every answer of the key's length
    FOLLOWS = True

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[kb.Number | None] | None:
        """Level d from the student's own level d − 1 (where both are asked): the 2×2 box
        averages of their values, rounded by the exercise's rule."""
        channel, levels, rounding = _key(params)
        n = len(channel)
        sizes = [n >> d for d in levels]
        if len(given) != sum(m * m for m in sizes):
            return None
        out: list[kb.Number | None] = []
        start = 0
        prev: list[list[Fraction]] | None = None
        for k, (d, m) in enumerate(zip(levels, sizes, strict=True)):
            grid = [list(given[start + r * m : start + (r + 1) * m]) for r in range(m)]
            if prev is not None and k > 0 and levels[k - 1] == d - 1:
                out.extend(
                    _rounded(
                        (prev[2 * r][2 * c] + prev[2 * r][2 * c + 1] + prev[2 * r + 1][2 * c]
                         + prev[2 * r + 1][2 * c + 1]) / 4,
                        rounding,
                    )
                    for r in range(m)
                    for c in range(m)
                )  # fmt: skip
            else:
                out.extend(None for _ in range(m * m))
            prev = grid
            start += m * m
        return out

    #: An answer with every level's values is graded by the shared credit model alone.
    SHARED_GRADE = True

    def grade(
        self,
        params: Mapping[str, Any],
        answer: Answer,
        lang: str = kb.DEFAULT_LANG,
        *,
        exp: Expected | None = None,
        wrong: Sequence[Misconception] | None = None,
        policy: kb.Policy = kb.DEFAULT_POLICY,
    ) -> CheckResult:
        """The shared credit model, and one named wrong count: all asked levels but the last
        ("missing-last-level"), graded on the levels given (their right values over all
        values of the key that a null answer does not get right as well)."""
        exp = exp or self.expected(params)
        channel, levels, _ = _key(params)
        last = (len(channel) >> levels[-1]) ** 2
        given = answer.values
        if len(levels) < 2 or len(given) != len(exp.values) - last:
            return super().grade(params, answer, lang, exp=exp, wrong=wrong, policy=policy)
        tol = exp.tolerance
        n = len(exp.values)
        comps = tuple(i < len(given) and tol.accepts(given[i], exp.values[i]) for i in range(n))
        nulls = self.null_answers(params)
        away = [any(tol.accepts_number(z.values[i], v) for z in nulls)
                for i, v in enumerate(exp.values)]  # fmt: skip
        basis = tuple(
            (Basis.GIVEN_AWAY if away[i] else Basis.CORRECT).value if c else Basis.WRONG.value
            for i, c in enumerate(comps)
        )
        score = kb.credit_share(basis, away)  # the shared rule for values a null answer gets right
        feedback = self.message(MISSING_LAST_LEVEL, lang)
        bad = [lbl for lbl, c in zip(exp.labels[: len(given)], comps, strict=False) if not c]
        if bad:
            feedback += " " + tr(
                lang,
                de=f"Falsch: {', '.join(bad)} (Genauigkeit: {tol.describe('de')}).",
                en=f"Not right: {', '.join(bad)} ({tol.describe('en')} required).",
            )
        verdict = kb.Verdict.PARTIAL if score > 0 else kb.Verdict.INCORRECT
        return CheckResult(
            verdict, score, feedback, MISSING_LAST_LEVEL, comps, (MISSING_LAST_LEVEL,), basis
        )

    # -- steps ----------------------------------------------------------------------------
    def steps(
        self, params: Mapping[str, Any], given: kb.Given | None = None
    ) -> tuple[TutorStep, ...]:
        """Level after level as the worked solution computes them: ``L1`` (the 2×2 box
        averages of level 0, rounded by the exercise's rule where it has one), then ``L2``
        from the student's own ``L1`` where given (follow-through), … down to the last level
        asked; last the whole answer (``answer``: the asked levels, each judged as at its own
        step). A texture larger than 16×16 starts at the first level of at most
        MAX_STEP_VALUES values, computed from level 0. Mistakes at the level where they are
        made, from the level the step builds on: a wrong box rule (``sum-not-average``,
        ``top-left-texel``, ``from-level-0``), ``transposed``, ``gpu-8bit-rounding``, and
        the rounding mistakes; the final step also names an answer without its last level
        (``missing-last-level``, :meth:`check_step`)."""
        g = given or {}
        channel_i, levels, rounding = _key(params)
        pyr, _ = _solve((channel_i, levels, rounding))
        n = len(channel_i)
        top = max(levels)
        full = self.expected(params)
        tol = full.tolerance
        d0 = next(d for d in range(1, levels[0] + 1) if (n >> d) ** 2 <= MAX_STEP_VALUES)
        out: list[TutorStep] = []
        expects: dict[int, tuple[Fraction, ...]] = {}
        for d in range(d0, top + 1):
            m = n >> d
            prev = pyr[d - 1]
            own = g.get(f"L{d - 1}") if d > d0 else None
            if own is not None and len(own) == (2 * m) ** 2:
                prev = _grid_of(own, 2 * m)
            values = _flatten([_round_grid(_box_average(prev), rounding)])
            expects[d] = values
            key = _flatten([pyr[d]])
            exp = Expected(
                values=values,
                labels=_labels(d, m),
                tolerance=tol,
                rows=(m,) * m if m >= 2 else None,
                integer=all(v.denominator == 1 for v in values),
            )
            title = (f"Stufe {d} ({m}×{m}) aus Stufe {d - 1}",
                     f"Level {d} ({m}×{m}) from level {d - 1}")  # fmt: skip
            wrong = _level_mistakes(prev, pyr[0], d, rounding)
            after = (f"L{d - 1}",) if d > d0 else ()
            out.append(kit.tutor_step(f"L{d}", title, exp, key, wrong, after))
        whole = tuple(v for d in levels for v in expects[d])
        final = kit.carried_mistakes(full, whole, self.misconceptions(params), tol.accepts_number)
        out.append(
            kit.answer_step(
                full, whole, final,
                title_de=f"Ergebnis: {_word(levels, 'de')} {_levels_text(levels, 'de')}",
                title_en=f"Result: {_word(levels, 'en')} {_levels_text(levels, 'en')}",
                after=tuple(f"L{d}" for d in levels),
            )
        )  # fmt: skip
        return tuple(out)

    def check_step(
        self,
        params: Mapping[str, Any],
        name: str,
        text: str,
        lang: str = kb.DEFAULT_LANG,
        *,
        given: kb.Given | None = None,
    ) -> CheckResult:
        """As :meth:`Kind.check_step`; at the final step an answer that leaves out the last
        level asked is named ("missing-last-level") and graded on the levels it gives, as
        :meth:`grade` does for the whole answer."""
        if name == "answer":
            _, levels, _ = _key(params)
            st = self.steps(params, given)[-1]
            try:
                answer = self.parse_step(params, st, text, lang=lang)
            except AnswerFormatError:
                answer = None
            if answer is not None and len(levels) >= 2:
                n = len(params["channel"])
                if len(answer.values) == len(st.expected.values) - (n >> levels[-1]) ** 2:
                    return self.grade(params, answer, lang, exp=st.expected)
        return super().check_step(params, name, text, lang, given=given)

    # -- texts ----------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        channel, levels, rounding = _key(params)
        n = len(channel)
        exp = self.key(params)
        all_levels = list(levels) == list(range(1, n.bit_length()))
        if all_levels:
            ask = tr(
                lang,
                de="Berechnen Sie alle Mip-Map-Stufen des folgenden Rotkanals einer "
                f"{n}×{n}-Textur.",
                en="Compute all mip-map levels of the following red channel of "
                f"{_article(n)} {n}×{n} texture.",
            )
        else:
            which = _levels_text(levels, lang)
            word = tr(
                lang,
                de="Stufe" if len(levels) == 1 else "Stufen",
                en="level" if len(levels) == 1 else "levels",
            )
            ask = tr(
                lang,
                de=f"Berechnen Sie die Mip-Map-{word} {which} des folgenden Rotkanals einer "
                f"{n}×{n}-Textur.",
                en=f"Compute mip-map {word} {which} of the following red channel of "
                f"{_article(n)} {n}×{n} texture.",
            )
        rule = tr(
            lang,
            de="Jedes Texel einer Stufe ist der Mittelwert des 2×2-Blocks der vorigen Stufe "
            "(Stufe 0 ist die Textur): Das Texel in Spalte i und Zeile j der Stufe d ist "
            "¼ (C_(d−1)[2i,2j] + C_(d−1)[2i+1,2j] + C_(d−1)[2i,2j+1] + C_(d−1)[2i+1,2j+1]). "
            "Wie auf den Folien läuft der erste Index über die Breite (die Spalten), der zweite "
            f"über die Zeilen. {kb.rows_convention('de', None)}",
            en="Each texel of a level is the average of a 2×2 block of the previous level "
            "(level 0 is the texture): the texel in column i and row j of level d is "
            "¼ (C_(d−1)[2i,2j] + C_(d−1)[2i+1,2j] + C_(d−1)[2i,2j+1] + C_(d−1)[2i+1,2j+1]). "
            "As on the slides, the first index runs over the width (the columns), the second "
            f"over the rows. {kb.rows_convention('en', None)}",
        )
        parts = [ask, rule]
        if rounding in _ROUNDING_TEXT:
            de, en = _ROUNDING_TEXT[mm.Rounding(rounding)]
            parts.append(tr(lang, de=de, en=en))
        figure = _channel_figure(channel, lang)
        if len(exp.values) <= EXAMPLE_VALUES:
            sample = [Fraction(k) for k in range(1, len(exp.values) + 1)]
            example = exp.text_for(sample, lang)
        else:
            example = _shape_text(n, levels, lang)
        asked = f"{_word(levels, lang)} {_levels_text(levels, lang)}"
        fmt = tr(
            lang,
            de=f"Antwort: die Werte der {asked} zeilenweise "
            f"({kb.rows_answer('de')}, in jeder Zeile i = 0, 1, …), Stufe für Stufe; Zeilen durch "
            f"„;“, „ / “ oder Zeilenumbruch getrennt, {exp.tolerance.describe('de')}, in dieser "
            f"Form: {example}",
            en=f"Answer: the values of {asked} row by row ({kb.rows_answer('en')}, "
            "each row i = 0, 1, …), level after level; rows separated by ';', ' / ' or "
            f"line breaks, {exp.tolerance.describe('en')}, in this shape: {example}",
        )
        return kb.Statement(text=" ".join(parts), figures=(figure,), answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> kb.Solution:
        channel_i, levels, rounding = _key(params)
        pyr, _ = _solve((channel_i, levels, rounding))
        exp = self.expected(params)
        steps: list[Step] = []
        rounded = rounding != mm.Rounding.EXACT
        for d in range(1, max(levels) + 1):
            prev = pyr[d - 1]
            side = len(pyr[d])
            for row in range(side):  # the stored rows, the top one first (as the answer)
                j = side - 1 - row  # its index: j = 0 the bottom row (rows_convention)
                for i in range(side):  # column i (across the width)
                    if side > EXPLAIN_SIDE and (i, row) != (0, 0):
                        continue  # a large level: its first texel, then a summary
                    # the slide formula's four texels C[2i,2j], C[2i+1,2j], C[2i,2j+1],
                    # C[2i+1,2j+1] as (column, row j), and where they are stored: (stored
                    # row, column), row j of the previous level stored 2·side − 1 − j
                    cols_rows = [(2 * i, 2 * j), (2 * i + 1, 2 * j), (2 * i, 2 * j + 1),
                                 (2 * i + 1, 2 * j + 1)]  # fmt: skip
                    idx = [(2 * side - 1 - r, c) for c, r in cols_rows]
                    terms = [prev[r][c] for r, c in idx]
                    total = sum(terms, start=Fraction(0))
                    value = total / 4
                    lhs = f"C{d}[{i},{j}]"
                    src = " + ".join(f"C{d - 1}[{c},{r}]" for c, r in cols_rows)
                    src_tex = " + ".join(f"C_{{{d - 1}}}[{c},{r}]" for c, r in cols_rows)
                    nums = " + ".join(num(t, lang) for t in terms)
                    nums_tex = " + ".join(num(t, lang) for t in terms)
                    note = ""
                    if rounded and pyr[d][row][i] != value:
                        de_word, en_word = _ROUNDED_WORD[mm.Rounding(rounding)]
                        shown = num(pyr[d][row][i], lang)
                        note = tr(lang, de=f"{de_word}: {shown}", en=f"{en_word}: {shown}")
                    exact_txt = fraction_text(value)
                    exact_tex = fraction_tex(value)
                    steps.append(
                        Step(
                            title=tr(
                                lang,
                                de=f"Stufe {d}, Texel [{i},{j}]",
                                en=f"Level {d}, texel [{i},{j}]",
                            ),
                            formula=f"{lhs} = ¼ ({src})",
                            formula_tex=rf"C_{{{d}}}[{i},{j}] = \tfrac14\,({src_tex})",
                            substitution=f"¼ ({nums}) = {num(total, lang)}/4",
                            substitution_tex=rf"\tfrac14\,({nums_tex}) = "
                            rf"\tfrac{{{num(total, lang)}}}{{4}}",
                            exact=exact_txt,
                            exact_tex=exact_tex,
                            decimal=num(value, lang),
                            note=note,
                        )
                    )
            if side > EXPLAIN_SIDE:
                steps.append(_level_summary(d, pyr[d], rounding, lang))
        mesa = mm.mesa_u8_pyramid(channel_i, max_level=max(levels))
        mesa_vals = [Fraction(int(v)) for d in levels for row in mesa[d] for v in row]
        mesa_txt = canonical_text(mesa_vals, lang, None, rows=exp.rows)
        key_note = tr(
            lang,
            de="Der Lösungsschlüssel folgt der Box-Formel der Folien.",
            en="The answer key follows the slides' box formula.",
        )
        gl_note = tr(
            lang,
            de="OpenGL überlässt den Filter von glGenerateMipmap der Implementierung („a box "
            "filter is recommended“). Mesas 8-Bit-Pfad mischt gerundet, blend(a, b) = "
            "(128·a + 128·b + 128) >> 8, erst in jeder Zeile des Blocks, dann die beiden "
            f"Zeilenergebnisse; er ergibt hier {mesa_txt}.",
            en='OpenGL leaves the filter of glGenerateMipmap to the implementation ("a box '
            "filter is recommended\"). Mesa's 8-bit path blends with rounding, blend(a, b) = "
            "(128·a + 128·b + 128) >> 8, first within each row of the block, then the two row "
            f"results; here it gives {mesa_txt}.",
        )
        steps.append(
            Step(title=tr(lang, de="Konvention", en="Convention"), note=f"{key_note} {gl_note}")
        )
        places = exp.tolerance.canonical_places()
        return kb.Solution(
            steps=tuple(steps),
            answer_exact=_exact_text(exp.values, exp.rows, lang),
            answer_decimal=canonical_text(exp.values, lang, places, rows=exp.rows),
            conventions=(gl_note,),
        )


KIND = MipmapKind(
    name="mipmap",
    title_de="Mip-Map-Stufen",
    title_en="Mip-map levels",
    messages={
        "gpu-8bit-rounding": (
            "Das entspricht dem, was eine GPU mit 8-Bit-Texturen liefert (gerundete paarweise "
            "Mischungen). Gefragt ist die Box-Formel der Folien: der exakte Mittelwert der vier "
            "Texel.",
            "That is what a GPU can give for an 8-bit texture (rounded pairwise blends). The "
            "slides' box formula is asked: the exact average of the four texels.",
        ),
        "from-level-0": (
            "Jede Stufe wird aus der vorigen Stufe berechnet, nicht aus einer 2×2-Ecke von "
            "Stufe 0: Alle Texel des Blocks zählen.",
            "Each level is built from the previous level, not from a 2×2 corner of level 0: "
            "every texel of the block counts.",
        ),
        "sum-not-average": (
            "Die vier Texel werden nicht nur addiert: Der Mittelwert teilt die Summe noch durch "
            "vier.",
            "The four texels are not just added: the average also divides the sum by four.",
        ),
        "transposed": (
            "Die Werte stehen spaltenweise statt zeilenweise. In C[i,j] ist i die Spalte (i "
            "läuft über die Breite) und j die Zeile; geschrieben wird jede Stufe Zeile für "
            "Zeile, die oberste zuerst, in jeder Zeile i aufsteigend.",
            "The values are written column by column. In C[i,j], i is the column (i runs over "
            "the width) and j the row; each level is written row by row, the top row first, "
            "i ascending in each row.",
        ),
        "top-left-texel": (
            "Ein Texel der nächsten Stufe ist der Mittelwert aller vier Texel seines "
            "2×2-Blocks, nicht der Wert des Texels oben links.",
            "A texel of the next level is the average of all four texels of its 2×2 block, not "
            "the value of its top-left texel.",
        ),
        "other-rounding": (
            "Gerundet wurde anders, als die Aufgabe verlangt: Sie legt fest, ob zur nächsten "
            "ganzen Zahl gerundet wird (die Hälfte aufwärts) oder stets abwärts.",
            "The rounding is not the one the exercise asks for: it says whether to round to "
            "the nearest whole number (halves up) or always down.",
        ),
        MISSING_LAST_LEVEL: (
            "Die Antwort endet eine Stufe zu früh: Die letzte gefragte Stufe fehlt (sind alle "
            "Stufen gefragt, ist das die kleinste, ein einzelnes Texel). Bewertet sind die "
            "angegebenen Stufen.",
            "The answer stops one level early: the last level asked is missing (when all "
            "levels are asked, that is the smallest, a single texel). The levels given are "
            "graded.",
        ),
        "rounded-levels": (
            "Die Zwischenstufen wurden gerundet. Die Folien rechnen exakt weiter: Runden Sie "
            "keine Stufe, bevor Sie die nächste berechnen.",
            "The intermediate levels were rounded. The slides keep exact values: do not round a "
            "level before computing the next one.",
        ),
        "levels-not-rounded": (
            "Die Aufgabe verlangt, jede Stufe auf ganze Zahlen zu runden, bevor die nächste "
            "berechnet wird.",
            "The exercise asks to round each level to whole numbers before the next one is "
            "computed.",
        ),
        "divided-by-2": (
            "Die Summe der vier Texel wurde durch zwei geteilt; der 2×2-Boxfilter mittelt "
            "vier Texel: ein Viertel der Summe.",
            "The four texels' sum was divided by two; the 2×2 box filter averages four "
            "texels: a quarter of the sum.",
        ),
        "two-texels-averaged": (
            "Gemittelt wurden nur zwei Texel eines Blocks; der Boxfilter nimmt den Mittelwert "
            "aller vier Texel des 2×2-Blocks der vorigen Stufe.",
            "Only two texels of a block were averaged; the box filter takes the mean of all "
            "four texels of the previous level's 2×2 block.",
        ),
        "v-flipped": (
            "Die Zeilen jeder Stufe stehen in umgekehrter Reihenfolge: Gefragt ist wie in der "
            "Abbildung die oberste Zeile zuerst.",
            "Each level's rows are in reverse order: as in the figure, the top row comes first.",
        ),
        "levels-reversed": (
            "Die Stufen stehen in umgekehrter Reihenfolge: Gefragt ist Stufe für Stufe mit "
            "steigender Nummer, die feinste (größte) zuerst.",
            "The levels are in reverse order: the answer goes level by level in rising number, "
            "the finest (largest) first.",
        ),
        "rounded-late": (
            "Gerundet wurde erst am Ende; die Aufgabe rundet jede Stufe, bevor aus ihr die "
            "nächste berechnet wird.",
            "The values were rounded only at the end; the exercise rounds each level before "
            "the next one is computed from it.",
        ),
    },
)


def _gl_values(texts: Sequence[str], lang: str) -> str:
    """A level's values for a row of ``cgtutor gl``: all of a small level; of a level with
    larger level (more texels than an 8×8 one) the first eight and the count (the agreement
    column compares all)."""
    if len(texts) <= EXPLAIN_SIDE * EXPLAIN_SIDE:
        return " ".join(texts)
    count = f"{len(texts):,}".replace(",", "." if lang == "de" else ",")
    return " ".join(texts[:8]) + tr(lang, de=f" … ({count} Werte)", en=f" … ({count} values)")


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:

    import numpy as np

    from cgtutor.gl.render import generate_mipmaps
    from cgtutor.math.mipmap import mesa_u8_pyramid, pyramid

    channel = params["channel"]
    key = pyramid(channel)
    model = mesa_u8_pyramid(np.array(channel, dtype=np.uint8))
    f32 = generate_mipmaps(np.array(channel, dtype=np.float32), dtype="f4")
    u8 = generate_mipmaps(np.array(channel, dtype=np.uint8), dtype="u1")
    for d in range(1, len(key)):
        exact = [v for row in key[d] for v in row]
        got_f = [float(v) for v in np.ravel(f32[d])]
        got_b = [int(v) for v in np.ravel(u8[d])]
        want_b = [int(v) for v in np.ravel(model[d])]
        out.rows.append(
            (
                tr(lang, de=f"Stufe {d} (float)", en=f"level {d} (float)"),
                _gl_values([str(v) for v in exact], lang),
                _gl_values([f"{v:g}" for v in got_f], lang),
                [float(v) for v in exact] == got_f,
            )
        )
        out.rows.append(
            (
                tr(lang, de=f"Stufe {d} (8 Bit, Rundungsmodell)", en=f"level {d} (8-bit, model)"),
                _gl_values([str(v) for v in want_b], lang),
                _gl_values([str(v) for v in got_b], lang),
                want_b == got_b,
            )
        )
    out.notes.append(
        tr(
            lang,
            de="OpenGL überlässt den Filter von glGenerateMipmap der Implementierung („a box "
            "filter is recommended“): Die 8-Bit-Stufen weichen vom Lösungsschlüssel ab; ihre Zeile "
            "vergleicht das Rundungsmodell aus docs/conventions.md §6 mit dem Treiber.",
            en="OpenGL leaves glGenerateMipmap's filter to the implementation (\"a box filter is "
            'recommended"): the 8-bit levels differ from the key; their row holds the rounding '
            "model of docs/conventions.md §6 against the driver.",
        )
    )


#: Mesa llvmpipe computes λ with an approximate log2: measured within 0.043 of log2 ρ on the
#: generated ``lod`` exercises and the edge cases of tests/test_gl.py.
