"""Exercise kind ``texture-mapping``: sketch a textured rectangle (docs/conventions.md §5).

The slides' exercise "sketch the textured rectangle": a rectangle carries texture coordinates
at its four corners; the texture is drawn with a wrap mode and GL_NEAREST. cgtutor samples the
rectangle at the centres of a small grid of pixels (default 8 × 4) and asks either which of
several drawn candidates is right (``question = "choice"``), which colour is seen at given
points (``question = "texels"``), or asks the student to draw the rectangle
(``question = "draw"``): the answer is the colour grid in words, ``rows`` rows of ``cols``
colour names or codes, top pixel row first, rows separated by ``;``, new lines or `` / ``
(the grammar of the texels answer). One in :data:`GEN_DRAW_ONE_IN` generated picture questions
is a draw question, sampled with one pixel per texel span so that it stays short to write;
``slides#rechteck`` keeps the choice of pictures (the slides say "skizzieren"; a sheet selects
the drawing with ``question = "draw"``). The wrong candidates, and the named mistakes of the
other questions, come from real mistakes (u and v swapped, clamping for repeating, mirrored for
repeat, the corners' uv rotated, t counted from the top).

Colours are written as names (English or German) or as the pictures' two-letter codes, of
either language, case-insensitive (``ro``, ``re``, ``rot``, ``Red``); the caption of every
picture carries its legend (``ro = rot, gn = grün``), so it reads without colour too.

Steps (:meth:`TextureMappingKind.steps`) of a texels question: ``st`` (s, t) of each point,
``texel`` the texel (i, j) there, j counted from the bottom like the texture's row labels
(``Rand``/``border`` for the border colour), then ``answer`` the colours, each from the
student's own earlier values (follow-through). Choice and draw questions are one step.

Parameters (JSON/TOML form, as :meth:`TextureMappingKind.validate` returns them)::

    texture    = [["red", "green"], ["blue", "yellow"]]  # top row first, as drawn;
                                                         # names or RGB triples in 0..1
    uv         = [[0, 0], [2, 0], [2, 1], [0, 1]]        # at bottom-left, bottom-right,
                                                         # top-right, top-left
    wrap       = "GL_REPEAT"           # any GL wrap mode (for s and t)
    border     = "black"               # border colour (GL_CLAMP_TO_BORDER), default black
    size       = [8, 4]                # columns, rows of the sampled picture
    question   = "choice"              # or "texels", or "draw" (the colour grid in words)
    candidates = ["rotated", "correct", "uv-swapped", "v-flipped"]   # choice: A, B, C, D
    points     = [["0.3", "0.6"], ...] # texels: points (x, y) in [0, 1]², (0, 0) bottom-left

Conventions: s runs to the right, t upwards; the texture's bottom row (as written, the last)
is at t = 0, its top row at t = 1 (OpenGL's first row is t = 0; the slides draw images top
row first). The rectangle is drawn as two triangles, so uv is affine across it: the four
corners' uv must form a parallelogram. Texel selection is :func:`cgtutor.math.texture.
nearest_texel_exact` per axis (coordinate-space rule for mirrored modes).
"""

from __future__ import annotations

import functools
import json
import math
import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from cgtutor.answers import Answer, Tolerance, parse_answer
from cgtutor.answers.tokens import parse_tokens
from cgtutor.errors import AnswerFormatError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import (
    ALL_ZERO,
    COPIED_INPUT,
    Expected,
    Misconception,
    Number,
    Step,
    TutorStep,
    keep_distinct,
    tr,
    variant_cache,
)
from cgtutor.kinds.text import num, point_text, register_format
from cgtutor.math.texture import (
    BORDER,
    Wrap,
    nearest_texel_exact,
    wrap_coord_exact,
    wrap_index_exact,
)
from cgtutor.records import Record, replace

FIELDS = ("texture", "uv", "wrap", "border", "size", "question", "candidates", "points")
QUESTIONS = ("choice", "texels", "draw")
#: Questions answered with colour names (palette colours only).
COLOUR_QUESTIONS = ("texels", "draw")
MAX_TEX = 8
MAX_SIZE = 16
#: Generated pictures: two pixels per texel where that keeps them at most this tall.
MAX_ROWS_GENERATED = 8
DEFAULT_SIZE = (8, 4)
MAX_UV = 16
MAX_POINTS = 8
#: At most this many wrong candidates are drawn next to the right one (A–D).
MAX_WRONG = 3
LETTERS = "ABCDEFGH"
CORRECT = "correct"
MAX_TRIES = 200
INTEGER_TOLERANCE = Tolerance.absolute(0)
#: Precision of the texture coordinates (s, t) in the steps of a ``texels`` question.
COORD_TOLERANCE = Tolerance.places(3)
#: Words for the border colour (GL_CLAMP_TO_BORDER), casefolded.
BORDER_WORDS = frozenset({"border", "rand"})
#: The mistakes made in the texture coordinates themselves (the rest: in the texel lookup).
UV_MISTAKES = ("uv-swapped", "rotated")
DEFAULT_BORDER = "black"

RGB = tuple[Fraction, Fraction, Fraction]
Pair = tuple[Fraction, Fraction]
Picture = tuple[tuple[RGB, ...], ...]

#: Entries in each of the pictures' caches.
CACHE_SIZE = 1024


def _f(*v: int | str) -> RGB:
    r, g, b = (Fraction(x) for x in v)
    return (r, g, b)


#: The palette: English name -> (RGB, German name, short label en, short label de). The
#: two-letter codes label the pictures' cells (a legend in each caption names them); in each
#: language no two codes are equal or anagrams of each other (``ro``/``or``, ``ws``/``sw``
#: would be), and across both languages every code names one colour, so a student may answer
#: with the codes of either language (:data:`COLOUR_WORDS`).
PALETTE: dict[str, tuple[RGB, str, str, str]] = {
    "red": (_f(1, 0, 0), "rot", "re", "ro"),
    "green": (_f(0, 1, 0), "grün", "gn", "gn"),
    "blue": (_f(0, 0, 1), "blau", "bl", "bl"),
    "yellow": (_f(1, 1, 0), "gelb", "ye", "ge"),
    "white": (_f(1, 1, 1), "weiß", "wh", "ws"),
    "black": (_f(0, 0, 0), "schwarz", "bk", "sz"),
    "orange": (_f(1, "1/2", 0), "orange", "or", "og"),
    "purple": (_f("1/2", 0, "1/2"), "violett", "pu", "vi"),
    "cyan": (_f(0, 1, 1), "cyan", "cy", "cy"),
    "magenta": (_f(1, 0, 1), "magenta", "ma", "ma"),
    "gray": (_f("1/2", "1/2", "1/2"), "grau", "gy", "gr"),
}
PALETTE_NAMES = tuple(PALETTE)
_BY_RGB = {v[0]: k for k, v in PALETTE.items()}
#: Words a student (or a sheet) may use for a palette colour, casefolded: the English and
#: German names, both languages' codes, and a few spellings.
COLOUR_WORDS: dict[str, str] = {
    **{k: k for k in PALETTE},
    **{v[1].casefold(): k for k, v in PALETTE.items()},
    **{v[2]: k for k, v in PALETTE.items()},
    **{v[3]: k for k, v in PALETTE.items()},
    "grey": "gray",
    "violet": "purple",
    "lila": "purple",
    "gruen": "green",
    "weiss": "white",
    "türkis": "cyan",
    "tuerkis": "cyan",
}
#: Colours the generator draws textures from (border colours: the rest).
GEN_COLOURS = ("red", "green", "blue", "yellow", "white", "orange", "purple", "cyan", "magenta")
GEN_SHAPES = ((2, 2), (2, 3), (3, 2))
GEN_U_RANGES = ((0, 1), (0, 2), (-1, 1), (0, 3), (-1, 2), (1, -1), (2, 0))
GEN_V_RANGES = ((0, 1), (0, 2), (-1, 1), (1, 0))
GEN_WRAPS = (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE, Wrap.CLAMP_TO_BORDER)
#: Generated texel points: coordinates in tenths.
GEN_POINT_TENTHS = tuple(range(1, 10))
GEN_POINTS = 3
#: One in this many generated picture questions asks the student to draw the rectangle
#: (``question = "draw"``) instead of picking one of the pictures.
GEN_DRAW_ONE_IN = 3

CORNERS = ("bottom-left", "bottom-right", "top-right", "top-left")
CORNERS_DE = ("unten links", "unten rechts", "oben rechts", "oben links")

# --------------------------------------------------------------------------------------------
# reading parameters
# --------------------------------------------------------------------------------------------


def _colour(value: Any, *, exercise: str | None, field: str) -> str | list[int | str]:
    """A palette name (English or German) or an RGB triple in 0..1 (named when in the palette)."""
    if isinstance(value, str):
        key = COLOUR_WORDS.get(value.strip().casefold())
        if key is None:
            raise SheetError(
                f"unknown colour {value!r}; use one of {', '.join(PALETTE_NAMES)} "
                "or an RGB triple [r, g, b] in 0..1",
                exercise=exercise,
                field=field,
                message_de=f"unbekannte Farbe {schema.quote(value)}; verwenden Sie einen der "
                f"Namen {', '.join(PALETTE_NAMES)} oder ein RGB-Tripel [r, g, b] mit "
                "Komponenten in [0; 1]",
            )
        return key
    rgb = schema.vector(value, 3, exercise=exercise, field=field)
    if any(not 0 <= c <= 1 for c in rgb):
        raise SheetError(
            "RGB components must lie in 0..1",
            exercise=exercise,
            field=field,
            message_de="RGB-Komponenten müssen in [0; 1] liegen",
        )
    r, g, b = rgb
    name = _BY_RGB.get((r, g, b))
    return name if name is not None else [schema.to_json_number(c) for c in rgb]


def _rgb(c: str | Sequence[Any]) -> RGB:
    if isinstance(c, str):
        return PALETTE[c][0]
    r, g, b = (schema.exact(x) for x in c)
    return (r, g, b)


class _Setup(Record):
    texture: tuple[tuple[RGB, ...], ...]  # top row first
    uv: tuple[Pair, Pair, Pair, Pair]
    wrap: Wrap
    border: RGB
    size: tuple[int, int]


def _setup(params: Mapping[str, Any]) -> _Setup:
    tex = tuple(tuple(_rgb(c) for c in row) for row in params["texture"])
    uvs = tuple((schema.exact(p[0]), schema.exact(p[1])) for p in params["uv"])
    assert len(uvs) == 4
    size = params.get("size", DEFAULT_SIZE)
    return _Setup(
        tex,
        (uvs[0], uvs[1], uvs[2], uvs[3]),
        Wrap(params["wrap"]),
        _rgb(params.get("border", DEFAULT_BORDER)),
        (int(size[0]), int(size[1])),
    )


# --------------------------------------------------------------------------------------------
# sampling, and the mistakes
# --------------------------------------------------------------------------------------------


class _Variant(Record):
    uv: tuple[Pair, Pair, Pair, Pair]
    wrap: Wrap
    flip: bool = False


def _uv_at(uv: Sequence[Pair], x: Fraction, y: Fraction) -> Pair:
    """Affine uv across the rectangle: uv_bl + x·(uv_br − uv_bl) + y·(uv_tl − uv_bl)."""
    bl, br, _, tl = uv
    return _affine(bl[0], br[0], tl[0], x, y), _affine(bl[1], br[1], tl[1], x, y)


def _affine(a: Fraction, b: Fraction, t: Fraction, x: Fraction, y: Fraction) -> Fraction:
    """a + x·(b − a) + y·(t − a), exactly, on integers (one common denominator, one
    reduction: a picture asks for this at every pixel of every way of sampling it)."""
    an, ad = a.numerator, a.denominator
    bn, bd = b.numerator, b.denominator
    tn, td = t.numerator, t.denominator
    xn, xd = x.numerator, x.denominator
    yn, yd = y.numerator, y.denominator
    xb, yt = xd * bd, yd * td
    num = an * xb * yt + xn * (bn * ad - an * bd) * yt + yn * (tn * ad - an * td) * xb
    return Fraction(num, ad * xb * yt)


@functools.lru_cache(maxsize=4 * CACHE_SIZE)  # of no one variant
def _index(s: Fraction, n: int, wrap: Wrap) -> int:
    return nearest_texel_exact(s, n, wrap)


def _texel(st: _Setup, var: _Variant, s: Fraction, t: Fraction) -> tuple[int, int]:
    """(column, row as written) of the texel, or (BORDER, BORDER)."""
    H, W = len(st.texture), len(st.texture[0])
    i = _index(s, W, var.wrap)
    j = _index(t, H, var.wrap)
    if i == BORDER or j == BORDER:
        return BORDER, BORDER
    return i, (j if var.flip else H - 1 - j)


def _colour_at(st: _Setup, var: _Variant, x: Fraction, y: Fraction) -> RGB:
    s, t = _uv_at(var.uv, x, y)
    i, r = _texel(st, var, s, t)
    return st.border if i == BORDER else st.texture[r][i]


def _centres(st: _Setup) -> tuple[tuple[Fraction, ...], tuple[Fraction, ...]]:
    cols, rows = st.size
    xs = tuple(Fraction(2 * c + 1, 2 * cols) for c in range(cols))
    ys = tuple(Fraction(2 * (rows - 1 - r) + 1, 2 * rows) for r in range(rows))  # top first
    return xs, ys


@variant_cache(CACHE_SIZE)
def _picture(st: _Setup, var: _Variant) -> Picture:
    xs, ys = _centres(st)
    return tuple(tuple(_colour_at(st, var, x, y) for x in xs) for y in ys)


def _mistakes(st: _Setup) -> list[tuple[str, list[_Variant]]]:
    """Each applicable mistake with its variant(s) (a list: the first that differs counts)."""
    uv, w = st.uv, st.wrap
    out: list[tuple[str, list[_Variant]]] = []
    swapped = tuple((p[1], p[0]) for p in uv)
    out.append(("uv-swapped", [_Variant((swapped[0], swapped[1], swapped[2], swapped[3]), w)]))
    if w in (Wrap.CLAMP_TO_EDGE, Wrap.CLAMP_TO_BORDER):
        out.append(("clamp-for-repeat", [_Variant(uv, Wrap.REPEAT)]))
    else:
        out.append(("clamp-for-repeat", [_Variant(uv, Wrap.CLAMP_TO_EDGE)]))
    if w is Wrap.REPEAT:
        out.append(("mirrored-for-repeat", [_Variant(uv, Wrap.MIRRORED_REPEAT)]))
    elif w is Wrap.MIRRORED_REPEAT:
        out.append(("repeat-for-mirrored", [_Variant(uv, Wrap.REPEAT)]))
    if w is Wrap.CLAMP_TO_BORDER:
        out.append(("clamp-to-border-as-edge", [_Variant(uv, Wrap.CLAMP_TO_EDGE)]))
    fwd = (uv[1], uv[2], uv[3], uv[0])
    back = (uv[3], uv[0], uv[1], uv[2])
    out.append(("rotated", [_Variant(fwd, w), _Variant(back, w)]))
    out.append(("v-flipped", [_Variant(uv, w, flip=True)]))
    return out


@variant_cache(CACHE_SIZE)
def _mistake_pictures_cached(st: _Setup) -> tuple[tuple[str, Picture], ...]:
    right = _picture(st, _Variant(st.uv, st.wrap))
    out = []
    for code, variants in _mistakes(st):
        for var in variants:
            pic = _picture(st, var)
            if pic != right:
                break
        out.append((code, pic))
    return tuple(out)


def _mistake_pictures(st: _Setup) -> dict[str, Picture]:
    """Mistake code -> the picture it draws (the first of its variants that differs from the
    right picture; it may still equal the right one)."""
    return dict(_mistake_pictures_cached(st))


def _distinct_pictures(st: _Setup, codes: Sequence[str] | None = None) -> dict[str, Picture]:
    """The mistakes among ``codes`` (default: all, in the fixed order of :func:`_mistakes`)
    whose picture differs from the right one and from every earlier one's among ``codes``."""
    pics = _mistake_pictures(st)
    seen = [_picture(st, _Variant(st.uv, st.wrap))]
    out: dict[str, Picture] = {}
    for code in pics if codes is None else codes:
        if code in pics and pics[code] not in seen:
            seen.append(pics[code])
            out[code] = pics[code]
    return out


def _points(params: Mapping[str, Any]) -> tuple[Pair, ...]:
    return tuple((schema.exact(p[0]), schema.exact(p[1])) for p in params.get("points", ()))


def _colour_index(st: _Setup, rgb: RGB) -> int:
    return PALETTE_NAMES.index(_BY_RGB[rgb])


def _texel_values(st: _Setup, var: _Variant, pts: Sequence[Pair]) -> tuple[Fraction, ...]:
    return tuple(Fraction(_colour_index(st, _colour_at(st, var, x, y))) for x, y in pts)


def _flat_picture(pic: Picture) -> tuple[Fraction, ...]:
    """A picture as palette indices, top row first (the answer of a ``draw`` question)."""
    return tuple(Fraction(PALETTE_NAMES.index(_BY_RGB[c])) for row in pic for c in row)


def _raw_draw_misconceptions(params: Mapping[str, Any]) -> list[Misconception]:
    """Each mistake's picture as palette indices (may equal the right picture)."""
    st = _setup(params)
    return [Misconception(code, _flat_picture(pic)) for code, pic in _mistake_pictures(st).items()]


def _raw_texel_misconceptions(params: Mapping[str, Any]) -> list[Misconception]:
    st = _setup(params)
    pts = _points(params)
    right = _texel_values(st, _Variant(st.uv, st.wrap), pts)
    out = []
    for code, variants in _mistakes(st):
        for var in variants:
            vals = _texel_values(st, var, pts)
            if vals != right:
                break
        out.append(Misconception(code, vals))
    return out


# -- the finer mistakes (issue 21): named beside those above, they may give another's answer --

#: How a finer mistake samples: (corners' uv, wrap mode, texel index rounded, s mirrored,
#: pixel corners instead of centres).
_Way = tuple[tuple[Pair, Pair, Pair, Pair], Wrap, bool, bool, bool]


def _finer_ways(st: _Setup) -> list[tuple[str, _Way]]:
    uv, w = st.uv, st.wrap
    out: list[tuple[str, _Way]] = [
        ("rotated", ((uv[3], uv[0], uv[1], uv[2]), w, False, False, False)),
        ("texel-rounded", (uv, w, True, False, False)),
        ("u-flipped", (uv, w, False, True, False)),
        ("pixel-corner", (uv, w, False, False, True)),
    ]
    if w is Wrap.CLAMP_TO_EDGE:
        out.append(("edge-as-border", (uv, Wrap.CLAMP_TO_BORDER, False, False, False)))
    return out


def _rounded_index(s: Fraction, n: int, wrap: Wrap) -> int:
    """The texel index of s·n rounded instead of floored (mirrored modes: s mirrored first)."""
    half = Fraction(1, 2)
    if wrap in (Wrap.MIRRORED_REPEAT, Wrap.MIRROR_CLAMP_TO_EDGE):
        return min(max(math.floor(wrap_coord_exact(s, wrap, n) * n + half), 0), n - 1)
    return wrap_index_exact(math.floor(s * n + half), n, wrap)


def _way_colour(st: _Setup, way: _Way, x: Fraction, y: Fraction) -> RGB:
    uv, wrap, rounded, mirrored, _ = way
    s, t = _uv_at(uv, x, y)
    H, W = len(st.texture), len(st.texture[0])
    index = _rounded_index if rounded else _index
    i, j = index(s, W, wrap), index(t, H, wrap)
    if i == BORDER or j == BORDER:
        return st.border
    return st.texture[H - 1 - j][W - 1 - i if mirrored else i]


def _way_picture(st: _Setup, way: _Way) -> Picture:
    if not way[4]:
        xs, ys = _centres(st)
    else:  # each pixel's top-left corner
        cols, rows = st.size
        xs = tuple(Fraction(c, cols) for c in range(cols))
        ys = tuple(Fraction(rows - r, rows) for r in range(rows))
    return tuple(tuple(_way_colour(st, way, x, y) for x in xs) for y in ys)


def _finer_misconceptions(params: Mapping[str, Any]) -> list[Misconception]:
    """The finer mistakes' answers: a draw question's picture, a texels question's colours,
    or in a choice question the option whose picture the mistake draws (a mistake whose
    picture is not shown cannot be chosen)."""
    st = _setup(params)
    question = params.get("question", "choice")
    out: list[Misconception] = []
    if question == "texels":
        pts = _points(params)
        for code, way in _finer_ways(st):
            vals = tuple(Fraction(_colour_index(st, _way_colour(st, way, x, y))) for x, y in pts)
            out.append(Misconception(code, vals))
        return out
    if question == "draw":
        return [Misconception(c, _flat_picture(_way_picture(st, w))) for c, w in _finer_ways(st)]
    pics = _mistake_pictures(st)
    right = _picture(st, _Variant(st.uv, st.wrap))
    shown = [right if c == CORRECT else pics.get(c) for c in params["candidates"]]
    for code, way in _finer_ways(st):
        pic = _way_picture(st, way)
        for k, option in enumerate(shown):
            if option == pic and params["candidates"][k] not in (CORRECT, code):
                out.append(Misconception(code, (Fraction(k),)))
    return out


# --------------------------------------------------------------------------------------------
# answers written as colour names
# --------------------------------------------------------------------------------------------


def colour_name(name: str, lang: str) -> str:
    return PALETTE[name][1] if lang == "de" else name


def _rgb_text(c: RGB, lang: str) -> str:
    name = _BY_RGB.get(c)
    if name is not None:
        return colour_name(name, lang)
    return "RGB(" + ", ".join(num(x, "en") for x in c) + ")"


def _label(c: RGB, lang: str) -> str:
    name = _BY_RGB.get(c)
    if name is None:
        return "  "
    return PALETTE[name][3] if lang == "de" else PALETTE[name][2]


def _colour_text(v: kb.Number, places: int | None, lang: str) -> str:
    """A palette index written as its colour's name."""
    return colour_name(PALETTE_NAMES[int(v)], lang)


def _colour_words(v: Number) -> tuple[str, ...]:
    """Every spelling of a palette colour the kind reads (names and codes of both languages)."""
    name = PALETTE_NAMES[int(v)]
    return tuple(
        dict.fromkeys([PALETTE[name][1], name, *(w for w, n in COLOUR_WORDS.items() if n == name)])
    )


def _colour_note(lang: str) -> str:
    return tr(
        lang,
        de="Farbnamen oder Farbkürzel wie in der Legende",
        en="colour names or codes as in the legend",
    )


register_format("colour", _colour_text, _colour_words, _colour_note)


def legend(pic: Picture, lang: str) -> str:
    """What the codes of ``pic``'s cells mean (``ro = rot, gn = grün``), in the order they
    first appear (top row first); empty when no cell is a palette colour."""
    seen: dict[str, None] = {}
    for row in pic:
        for c in row:
            name = _BY_RGB.get(c)
            if name is not None:
                seen.setdefault(name, None)
    return ", ".join(f"{_label(PALETTE[n][0], lang)} = {colour_name(n, lang)}" for n in seen)


def _colour_figure(pic: Picture, lang: str, caption: str) -> kb.Figure:
    """A picture of colours, each cell labelled with its code; the caption carries the
    legend, so every output (terminal, Markdown, LaTeX, Moodle) shows it, in colour or not."""
    key = legend(pic, lang)
    if key:
        caption = f"{caption} ({key})"
    return kb.Figure(
        "colors",
        {
            "cells": [[[float(x) for x in c] for c in row] for row in pic],
            "labels": [[_label(c, lang) for c in row] for row in pic],
            "label": caption,
            "origin": "bottom-left",  # rows top first, labelled by t (texel) or y (pixel) index
        },
        caption=caption,
    )


def _expected(params: Mapping[str, Any]) -> Expected:
    if params.get("question", "choice") == "draw":
        st = _setup(params)
        cols, rows = st.size
        pic = _picture(st, _Variant(st.uv, st.wrap))
        values = _flat_picture(pic)
        return Expected(
            values=values,
            labels=tuple(f"[{r + 1},{c + 1}]" for r in range(rows) for c in range(cols)),
            tolerance=INTEGER_TOLERANCE,
            rows=tuple(cols for _ in range(rows)),
            integer=True,
            formats=("colour",) * len(values),
            layout="pictures",
        )
    if params.get("question", "choice") == "texels":
        st = _setup(params)
        pts = _points(params)
        vals = _texel_values(st, _Variant(st.uv, st.wrap), pts)
        labels = tuple(f"P{k + 1}" for k in range(len(pts)))
        return Expected(
            values=vals,
            labels=labels,
            tolerance=INTEGER_TOLERANCE,
            integer=True,
            formats=("colour",) * len(vals),
            layout="pictures",
        )
    cands = params["candidates"]
    return Expected(
        values=(Fraction(cands.index(CORRECT)),),
        labels=(tr("en", de="Bild", en="picture"),),
        tolerance=INTEGER_TOLERANCE,
        choices=tuple(LETTERS[: len(cands)]),
        integer=True,
    )


def _texel_index(st: _Setup, var: _Variant, s: Fraction, t: Fraction) -> tuple[int, int]:
    """(i, j) of the texel at (s, t), j counted from the bottom (t), or (BORDER, BORDER)."""
    i, r = _texel(st, var, s, t)
    if i == BORDER:
        return BORDER, BORDER
    return i, len(st.texture) - 1 - r


def _own(given: kb.Given, name: str, default: tuple[Fraction, ...]) -> tuple[Fraction, ...]:
    vals = given.get(name)
    if vals is None or len(vals) != len(default):
        return default
    return tuple(Fraction(v) for v in vals)


# --------------------------------------------------------------------------------------------
# the kind
# --------------------------------------------------------------------------------------------


class TextureMappingKind(kb.Kind):
    def generate(self, rng: random.Random) -> dict[str, Any]:
        for _ in range(MAX_TRIES):
            H, W = rng.choice(GEN_SHAPES)
            names = rng.sample(GEN_COLOURS, H * W)
            texture = [names[r * W : (r + 1) * W] for r in range(H)]
            u0, u1 = rng.choice(GEN_U_RANGES)
            v0, v1 = rng.choice(GEN_V_RANGES)
            wrap = rng.choice(GEN_WRAPS)
            border = "black"
            du, dv = abs(u1 - u0), abs(v1 - v0)
            cols = du * W * 2 if du * W * 2 <= MAX_SIZE else du * W
            rows = dv * H * 2 if dv * H * 2 <= MAX_ROWS_GENERATED else dv * H
            params: dict[str, Any] = {
                "texture": texture,
                "uv": [[u0, v0], [u1, v0], [u1, v1], [u0, v1]],
                "wrap": str(wrap),
                "border": border,
                "size": [cols, rows],
            }
            if rng.randint(0, 2) == 0:
                # no red in the picture: red everywhere (all zeros) then shows no working
                spare = next(c for c in GEN_COLOURS if c not in names and c != PALETTE_NAMES[0])
                params["texture"] = [
                    [spare if c == PALETTE_NAMES[0] else c for c in row] for row in texture
                ]
                params["question"] = "texels"
                pts = [
                    [
                        schema.to_json_number(Fraction(rng.choice(GEN_POINT_TENTHS), 10))
                        for _ in range(2)
                    ]
                    for _ in range(GEN_POINTS)
                ]
                params["points"] = pts
                if not self._points_clear(params):
                    continue
                exp = self.expected(params)
                nulls = self.null_answers(params)
                if not kb.distinct_misconceptions(exp, _raw_texel_misconceptions(params), nulls):
                    continue
                return params
            params["question"] = "choice"
            st = _setup(params)
            wrong = list(_distinct_pictures(st))
            if len(wrong) < MAX_WRONG:
                continue
            order = [*rng.sample(wrong, MAX_WRONG), CORRECT]
            rng.shuffle(order)
            params["candidates"] = order
            if rng.randint(1, GEN_DRAW_ONE_IN) == 1:
                # the student draws the rectangle: one pixel per texel span (short to write)
                draw = {k: v for k, v in params.items() if k != "candidates"}
                # no red in the picture: red everywhere (all zeros) then shows no working
                spare = next(c for c in GEN_COLOURS if c not in names and c != PALETTE_NAMES[0])
                draw["texture"] = [
                    [spare if c == PALETTE_NAMES[0] else c for c in row] for row in texture
                ]
                draw["question"] = "draw"
                draw["size"] = [du * W, dv * H]
                exp, wrong_draw = self._kept(draw)
                if len(wrong_draw) >= MAX_WRONG and kb.distinct_misconceptions(
                    exp, wrong_draw, self.null_answers(draw)
                ):
                    return draw
            return params
        return {
            "texture": [["red", "green"], ["blue", "yellow"]],  # pragma: no cover
            "uv": [[0, 0], [2, 0], [2, 1], [0, 1]],
            "wrap": "GL_REPEAT",
            "border": "black",
            "size": [8, 2],
            "question": "choice",
            "candidates": ["uv-swapped", "correct", "rotated", "v-flipped"],
        }

    @staticmethod
    def _points_clear(params: Mapping[str, Any]) -> bool:
        """No point's s·W or t·H is a whole number (off texel boundaries) in any mistake."""
        st = _setup(params)
        H, W = len(st.texture), len(st.texture[0])
        variants = [_Variant(st.uv, st.wrap)] + [v for _, vs in _mistakes(st) for v in vs]
        for x, y in _points(params):
            for var in variants:
                s, t = _uv_at(var.uv, x, y)
                if (s * W).denominator == 1 or (t * H).denominator == 1:
                    return False
        return True

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        ex = exercise
        schema.no_unknown(params, FIELDS, exercise=ex)
        raw = schema.require(params, "texture", exercise=ex)
        if (
            not isinstance(raw, Sequence)
            or isinstance(raw, str)
            or not 1 <= len(raw) <= MAX_TEX
            or any(not isinstance(r, Sequence) or isinstance(r, str) for r in raw)
        ):
            raise SheetError(
                f"expected 1 to {MAX_TEX} rows of colours, top row first",
                exercise=ex,
                field="texture",
                message_de=f"erwartet werden 1 bis {MAX_TEX} Zeilen aus Farben, die oberste "
                "Zeile zuerst",
            )
        widths = {len(r) for r in raw}
        if len(widths) != 1 or not 1 <= widths.pop() <= MAX_TEX:
            raise SheetError(
                f"every row must have the same number (1 to {MAX_TEX}) of colours",
                exercise=ex,
                field="texture",
                message_de=f"jede Zeile muss gleich viele Farben haben (1 bis {MAX_TEX})",
            )
        texture = [
            [_colour(c, exercise=ex, field=f"texture[{r}][{k}]") for k, c in enumerate(row)]
            for r, row in enumerate(raw)
        ]
        uv_raw = schema.require(params, "uv", exercise=ex)
        schema.sized(uv_raw, 4,
                     "expected 4 pairs [u, v]: bottom-left, bottom-right, top-right, top-left",
                     "erwartet werden 4 Paare [u, v]: unten links, unten rechts, oben "
                     "rechts, oben links", exercise=ex, field="uv")  # fmt: skip
        uvs = [schema.vector(p, 2, exercise=ex, field=f"uv[{i}]") for i, p in enumerate(uv_raw)]
        schema.bounded((c for p in uvs for c in p), MAX_UV, "texture coordinates",
                       "Texturkoordinaten", exercise=ex, field="uv")  # fmt: skip
        bl, br, tr_, tl = uvs
        if any(bl[k] + tr_[k] != br[k] + tl[k] for k in range(2)):
            raise SheetError(
                "the corners' texture coordinates must form a parallelogram "
                "(uv_bottom-left + uv_top-right = uv_bottom-right + uv_top-left): the rectangle "
                "is drawn as two triangles, so otherwise the picture depends on the diagonal",
                exercise=ex,
                field="uv",
                message_de="die Texturkoordinaten der Ecken müssen ein Parallelogramm bilden "
                "(uv unten links + uv oben rechts = uv unten rechts + uv oben "
                "links): Das Rechteck wird als zwei Dreiecke gezeichnet, sonst hinge "
                "das Bild von der Diagonale ab",
            )
        try:
            wrap = str(Wrap.parse(schema.require(params, "wrap", exercise=ex)))
        except AnswerFormatError as e:
            raise SheetError(str(e), exercise=ex, field="wrap", message_de=e.message_de) from None
        border = _colour(params.get("border", DEFAULT_BORDER), exercise=ex, field="border")
        size_raw = params.get("size", list(DEFAULT_SIZE))
        schema.sized(size_raw, 2, "expected [columns, rows]", "erwartet wird [Spalten, Zeilen]",
                     exercise=ex, field="size")  # fmt: skip
        size = [
            schema.integer(v, exercise=ex, field=f"size[{i}]", minimum=1, maximum=MAX_SIZE)
            for i, v in enumerate(size_raw)
        ]
        question = schema.choice(
            params.get("question", "choice"), QUESTIONS, exercise=ex, field="question"
        )
        out: dict[str, Any] = {
            "texture": texture,
            "uv": [[schema.to_json_number(c) for c in p] for p in uvs],
            "wrap": wrap,
            "border": border,
            "size": size,
            "question": question,
        }
        if question in COLOUR_QUESTIONS:
            if "candidates" in params:
                raise SheetError(
                    'only for question = "choice"',
                    exercise=ex,
                    field="candidates",
                    message_de="nur bei question = „choice“",
                )
            named = all(isinstance(c, str) for row in texture for c in row)
            if not named or not isinstance(border, str):
                raise SheetError(
                    f'question = "{question}" needs palette colours (names) in the '
                    "texture and the border",
                    exercise=ex,
                    field="question",
                    message_de=f"question = „{question}“ braucht Palettenfarben (Namen) in der "
                    "Textur und als Randfarbe",
                )
        if "points" in params and question != "texels":
            raise SheetError(
                'only for question = "texels"',
                exercise=ex,
                field="points",
                message_de="nur bei question = „texels“",
            )
        if question == "draw":
            return out
        if question == "texels":
            pts_raw = schema.require(params, "points", exercise=ex)
            if (
                not isinstance(pts_raw, Sequence)
                or isinstance(pts_raw, str)
                or not 1 <= len(pts_raw) <= MAX_POINTS
            ):
                raise SheetError(
                    f"expected 1 to {MAX_POINTS} points [x, y]",
                    exercise=ex,
                    field="points",
                    message_de=f"erwartet werden 1 bis {MAX_POINTS} Punkte [x, y]",
                )
            pts = []
            for i, p in enumerate(pts_raw):
                x, y = schema.vector(p, 2, exercise=ex, field=f"points[{i}]")
                if not (0 <= x <= 1 and 0 <= y <= 1):
                    raise SheetError(
                        "points lie in the rectangle: 0 ≤ x, y ≤ 1",
                        exercise=ex,
                        field=f"points[{i}]",
                        message_de="die Punkte müssen im Rechteck liegen: 0 ≤ x, y ≤ 1",
                    )
                pts.append([schema.to_json_number(x), schema.to_json_number(y)])
            out["points"] = pts
            return out
        out["candidates"] = self._candidates(out, params.get("candidates"), ex)
        return out

    @staticmethod
    def _candidates(out: Mapping[str, Any], raw: Any, ex: str | None) -> list[str]:
        st = _setup(out)
        distinct = _distinct_pictures(st)
        allowed = (CORRECT, *(code for code, _ in _mistakes(st)))
        if raw is None:
            key = json.dumps(out, sort_keys=True)
            rng = random.Random(key)  # str seeds are hashed with SHA-512: stable everywhere
            wrong = list(distinct)
            order = [*rng.sample(wrong, min(MAX_WRONG, len(wrong))), CORRECT]
            rng.shuffle(order)
        else:
            if not isinstance(raw, Sequence) or isinstance(raw, str):
                raise SheetError(
                    f"expected a list of codes from {', '.join(allowed)}",
                    exercise=ex,
                    field="candidates",
                    message_de=f"erwartet wird eine Liste von Codes aus {', '.join(allowed)}",
                )
            for i, c in enumerate(raw):
                if c not in allowed:
                    raise SheetError(
                        f"unknown candidate {c!r} for {st.wrap}; use {', '.join(allowed)}",
                        exercise=ex,
                        field=f"candidates[{i}]",
                        message_de=f"unbekannter Kandidat {schema.quote(c)} für {st.wrap}; "
                        f"möglich sind: {', '.join(allowed)}",
                    )
            if len(set(raw)) != len(raw) or raw.count(CORRECT) != 1:
                raise SheetError(
                    'each code at most once, and "correct" exactly once',
                    exercise=ex,
                    field="candidates",
                    message_de="jeder Code darf höchstens einmal vorkommen und „correct“ genau "
                    "einmal",
                )
            if len(raw) > len(LETTERS):
                raise SheetError(
                    f"at most {len(LETTERS)} candidates",
                    exercise=ex,
                    field="candidates",
                    message_de=f"höchstens {len(LETTERS)} Kandidaten",
                )
            # drop candidates that look exactly like the right picture or an earlier one
            listed = _distinct_pictures(st, raw)
            order = [c for c in raw if c == CORRECT or c in listed]
        if len(order) < 2:
            raise SheetError(
                "no listed mistake gives a picture different from the right one; change uv or wrap",
                exercise=ex,
                field="candidates" if raw is not None else "uv",
                message_de="kein aufgeführter Fehler ergibt ein anderes Bild als das richtige; "
                "ändern Sie „uv“ oder „wrap“",
            )
        return order

    # -- keys -----------------------------------------------------------------------------
    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        """The key and the mistakes (memoised by :meth:`Kind.solve`): those the generator
        keeps apart, then the finer ones (:func:`_finer_misconceptions`)."""
        exp, kept = self._kept(params)
        return exp, tuple(kb.add_distinct(exp, kept, _finer_misconceptions(params)))

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones may coincide with them."""
        return list(self._kept(params)[1])

    @staticmethod
    def _kept(params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        exp = _expected(params)
        if params.get("question", "choice") == "texels":
            return exp, tuple(keep_distinct(exp, _raw_texel_misconceptions(params)))
        if params.get("question", "choice") == "draw":
            return exp, tuple(keep_distinct(exp, _raw_draw_misconceptions(params)))
        wrong = tuple(
            Misconception(c, (Fraction(i),))
            for i, c in enumerate(params["candidates"])
            if c != CORRECT
        )
        return exp, wrong

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        """A letter has none. Colour names: the all-zero answer is red at every point
        (palette index 0), a null answer only where red is neither a texel nor the border
        colour; where it is, an answer of reds is an answer like any other. No number of the
        statement can be copied into a colour name."""
        if params.get("question", "choice") not in COLOUR_QUESTIONS:
            return []
        st = _setup(params)
        red = PALETTE[PALETTE_NAMES[0]][0]
        if red == st.border or any(red in row for row in st.texture):
            return []
        return super().null_answers(params)

    def null_evidence(
        self, params: Mapping[str, Any], exp: Expected
    ) -> tuple[tuple[Misconception, ...], tuple[bool, ...]]:
        """The null answers, and for a draw question the texture copied into the grid
        (scaled to it, as drawn and upside down): no sampling shown (issue 21). Such an
        answer scores 0; a cell it gets right keeps its credit in other answers."""
        nulls, away = super().null_evidence(params, exp)
        if params.get("question") != "draw" or exp.rows is None:
            return nulls, away
        tex = params["texture"]
        if not all(isinstance(c, str) and c in PALETTE_NAMES for row in tex for c in row):
            return nulls, away
        rows, cols = len(exp.rows), exp.rows[0]
        copies = []
        for t in (tex, tex[::-1]):
            grid = tuple(
                Fraction(PALETTE_NAMES.index(t[i * len(t) // rows][j * len(t[0]) // cols]))
                for i in range(rows)
                for j in range(cols)
            )
            if len(grid) == len(exp.values) and grid != tuple(exp.values):
                copies.append(Misconception(COPIED_INPUT, grid))
        return (*nulls, *copies), away

    def read_answer(
        self, params: Mapping[str, Any], text: str, exp: Expected, lang: str | None
    ) -> Answer:
        if params.get("question", "choice") not in COLOUR_QUESTIONS:
            return super().read_answer(params, text, exp, lang)
        border = PALETTE_NAMES.index(params.get("border", DEFAULT_BORDER))

        def word(tok: str) -> int | None:
            if tok in BORDER_WORDS:
                return border
            name = COLOUR_WORDS.get(tok)
            return None if name is None else PALETTE_NAMES.index(name)

        return parse_tokens(
            text,
            word,
            numbers=False,
            unknown="a colour name or code",
            unknown_de="kein Farbname und kein Farbkürzel",
        )

    def parse_step(
        self, params: Mapping[str, Any], st: TutorStep, text: str, *, lang: str | None = None
    ) -> Answer:
        """``st``: numbers; ``texel``: whole numbers and the word ``Rand``/``border``; the
        colours: colour names and codes, as :meth:`parse`."""
        if st.name == "st":
            return parse_answer(text, expected_count=len(st.expected.values), lang=lang)
        if st.name == "texel":
            return parse_tokens(text, lambda tok: BORDER if tok in BORDER_WORDS else None)
        return self.parse(params, text, exp=st.expected, lang=lang)

    # -- steps ----------------------------------------------------------------------------
    def steps(
        self, params: Mapping[str, Any], given: kb.Given | None = None
    ) -> tuple[TutorStep, ...]:
        """A ``texels`` question as its worked solution computes it: ``st``, the texture
        coordinates (s, t) of every point; ``texel``, the texel indices (i, j) there (j from
        the bottom, as the texture's rows are labelled; ``Rand`` for the border colour) from the
        student's own (s, t); ``answer``, the colours of the student's own texels. The other
        questions are one step, the answer."""
        if params.get("question", "choice") != "texels":
            return super().steps(params, given)
        given = given or {}
        st = _setup(params)
        pts = _points(params)
        right = _Variant(st.uv, st.wrap)
        k = len(pts)

        def coords(var: _Variant) -> tuple[Fraction, ...]:
            return tuple(c for x, y in pts for c in _uv_at(var.uv, x, y))

        def texels(var: _Variant, vals: Sequence[Fraction]) -> tuple[Fraction, ...]:
            return tuple(
                Fraction(v)
                for n in range(k)
                for v in _texel_index(st, var, vals[2 * n], vals[2 * n + 1])
            )

        key_st = coords(right)
        e_st = Expected(
            values=key_st,
            labels=tuple(f"{c}(P{n + 1})" for n in range(k) for c in ("s", "t")),
            tolerance=COORD_TOLERANCE,
        )
        own_st = _own(given, "st", key_st)
        key_tx = texels(right, key_st)
        own_tx = texels(right, own_st)
        e_tx = Expected(
            values=own_tx,
            labels=tuple(f"{c}(P{n + 1})" for n in range(k) for c in ("i", "j")),
            tolerance=INTEGER_TOLERANCE,
            integer=True,
            formats=("index",) * len(own_tx),
            layout="rows",
        )
        mis_st: list[Misconception] = []
        mis_tx: list[Misconception] = []
        for code, variants in _mistakes(st):
            if code in UV_MISTAKES:  # the mistake is in (s, t)
                for var in variants:
                    vals = coords(var)
                    if vals != key_st:
                        break
                mis_st.append(Misconception(code, vals))
            else:  # in the wrap mode or the rows: the texel from the student's own (s, t)
                for var in variants:
                    vals = texels(var, own_st)
                    if vals != e_tx.values:
                        break
                mis_tx.append(Misconception(code, vals))
        own_tx = _own(given, "texel", key_tx)
        exp = self.expected(params)
        border = Fraction(PALETTE_NAMES.index(_BY_RGB[st.border]))
        H, W = len(st.texture), len(st.texture[0])
        colours = []
        for n in range(k):
            i, j = own_tx[2 * n], own_tx[2 * n + 1]
            if i == BORDER and j == BORDER:
                colours.append(border)
            elif i.denominator == j.denominator == 1 and 0 <= i < W and 0 <= j < H:
                colours.append(Fraction(_colour_index(st, st.texture[H - 1 - int(j)][int(i)])))
            else:  # no texel of the texture: nothing follows from it
                colours.append(Fraction(exp.values[n]))
        e_ans = replace(exp, values=tuple(colours))
        t_st = ("Texturkoordinaten (s; t) der Punkte", "texture coordinates (s, t) of the points")
        t_tx = ("Texel (i; j) der Punkte (GL_NEAREST, Wrap-Modus)",
                "texels (i, j) of the points (GL_NEAREST, wrap mode)")  # fmt: skip
        t_ans = ("Farben an den Punkten", "colours at the points")
        wrong = self.misconceptions(params)
        return (
            kit.whole_step("st", t_st, e_st, key_st, mis_st),
            kit.whole_step("texel", t_tx, e_tx, key_tx, mis_tx, after=("st",)),
            kit.whole_step("answer", t_ans, e_ans, exp.values, wrong, after=("texel",)),
        )

    def check_step(
        self,
        params: Mapping[str, Any],
        name: str,
        text: str,
        lang: str = "de",
        *,
        given: kb.Given | None = None,
    ) -> kb.CheckResult:
        """As :meth:`Kind.check_step`; an all-zero answer gets the message that fits it: for
        numbers (s, t, texel indices) the shared one, for colours "red everywhere" only where
        red is no colour of the picture (else it is graded like any other answer)."""
        res = super().check_step(params, name, text, lang, given=given)
        if res.code != ALL_ZERO:
            return res
        if name in ("st", "texel"):
            de, en = kb.SHARED_MESSAGES[ALL_ZERO]
            return replace(res, feedback=tr(lang, de=de, en=en))
        if self.null_answers(params):
            return res
        st_ = {s.name: s for s in self.steps(params, given)}[name]
        comps = res.components
        score = sum(comps) / len(comps) if comps else 0.0
        bad = [lbl for lbl, c in zip(st_.expected.labels, comps, strict=True) if not c]
        fb = tr(lang, de=f"Falsch: {', '.join(bad)}.", en=f"Not right: {', '.join(bad)}.")
        return kb.CheckResult(
            kb.Verdict.PARTIAL if score > 0 else kb.Verdict.INCORRECT, score, fb, None, comps, (),
            tuple(kb.Basis.CORRECT.value if c else kb.Basis.WRONG.value for c in comps),
        )  # fmt: skip

    # -- texts ----------------------------------------------------------------------------
    def _setting_text(self, st: _Setup, lang: str) -> str:
        H, W = len(st.texture), len(st.texture[0])
        corners = CORNERS_DE if lang == "de" else CORNERS
        uv = ", ".join(f"{c} {point_text(p, lang)}" for c, p in zip(corners, st.uv, strict=True))
        border = ""
        if st.wrap is Wrap.CLAMP_TO_BORDER or any(
            code == "clamp-to-border-as-edge" for code, _ in _mistakes(st)
        ):
            border = tr(
                lang,
                de=f", Randfarbe {_rgb_text(st.border, 'de')}",
                en=f", border colour {_rgb_text(st.border, 'en')}",
            )
        return tr(
            lang,
            de=f"Ein Rechteck wird mit der abgebildeten Textur ({W} × {H} Texel; s läuft nach "
            f"rechts, t nach oben, die oberste Zeile liegt bei t = 1) texturiert. "
            f"{kb.rows_convention('de')} "
            f"Texturkoordinaten (s; t) an den Ecken: {uv}. Wrap-Modus (Texturüberlauf) {st.wrap} "
            "für s und t, "
            f"Filter GL_NEAREST{border}.",
            en=f"A rectangle is textured with the texture shown ({W} × {H} texels; s runs to "
            f"the right, t upwards, the top row lies at t = 1). {kb.rows_convention('en')} "
            "Texture coordinates (s, t) at "
            f"the corners: {uv}. Wrap mode {st.wrap} for s and t, filter GL_NEAREST{border}.",
        )

    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        st = _setup(params)
        text = self._setting_text(st, lang)
        figs = [_colour_figure(st.texture, lang, tr(lang, de="Textur", en="Texture"))]
        cols, rows = st.size
        if params.get("question", "choice") == "texels":
            pts = _points(params)
            pt = ", ".join(f"P{k + 1} = {point_text(p, lang)}" for k, p in enumerate(pts))
            text += " " + tr(
                lang,
                de=f"Welche Farbe zeigt das Rechteck an den Punkten {pt}? (Koordinaten im "
                "Rechteck: (0; 0) unten links, (1; 1) oben rechts.)",
                en=f"Which colour does the rectangle show at the points {pt}? (Coordinates in "
                "the rectangle: (0, 0) bottom-left, (1, 1) top-right.)",
            )
            fmt = tr(
                lang,
                de="Antwort: je Punkt ein Farbname in der Reihenfolge P1, P2, …, "
                "z. B. rot blau gelb",
                en="Answer: one colour name per point in the order P1, P2, …, exactly, "
                "e.g. red blue yellow",
            )
            return kb.Statement(text=text, figures=tuple(figs), answer_format=fmt)
        if params.get("question", "choice") == "draw":
            text += " " + tr(
                lang,
                de=f"Skizzieren Sie das texturierte Rechteck: welche Farbe zeigt es in den "
                f"Mitten von {cols} × {rows} Pixeln ({kb.counted(cols, 'Spalte', 'Spalten')}, "
                f"{kb.counted(rows, 'Zeile', 'Zeilen')})? Schreiben "
                "Sie die Farben Zeile für Zeile, die oberste Pixelzeile zuerst, jede Zeile von "
                "links nach rechts.",
                en=f"Sketch the textured rectangle: which colour does it show at the centres of "
                f"{cols} × {rows} pixels ({kb.counted(cols, 'column', 'columns')}, "
                f"{kb.counted(rows, 'row', 'rows')})? Write the colours row by "
                "row, the top pixel row first, each row from left to right.",
            )
            fmt = tr(
                lang,
                de=f"Antwort: {kb.counted(rows, 'Zeile', 'Zeilen')} aus je "
                f"{kb.counted(cols, 'Farbname oder Farbkürzel', 'Farbnamen oder Farbkürzeln')} "
                "(wie in "
                f"der Legende), {kb.rows_answer('de')}, Zeilen durch „;“ oder „/“ getrennt, "
                "z. B. ro ro gn gn / bl bl ge ge",
                en=f"Answer: {kb.counted(rows, 'row', 'rows')} of "
                f"{kb.counted(cols, 'colour name or code', 'colour names or codes')} each "
                "(as in the "
                f"legend), {kb.rows_answer('en')}, rows separated by ; or /, exactly, "
                "e.g. re re gn gn / bl bl ye ye",
            )
            return kb.Statement(text=text, figures=tuple(figs), answer_format=fmt)
        cands = params["candidates"]
        letters = LETTERS[: len(cands)]
        text += " " + tr(
            lang,
            de=f"Skizzieren Sie das texturierte Rechteck: Welches der Bilder "
            f"{letters[0]}–{letters[-1]} zeigt es (abgetastet in den Mitten von {cols} × {rows} "
            "Pixeln)?",
            en=f"Sketch the textured rectangle: which of the pictures {letters[0]}–{letters[-1]} "
            f"shows it (sampled at the centres of {cols} × {rows} pixels)?",
        )
        pics = self._candidate_pictures(params)
        for letter, pic in zip(letters, pics, strict=True):
            figs.append(
                _colour_figure(pic, lang, tr(lang, de=f"Bild {letter}", en=f"Picture {letter}"))
            )
        fmt = tr(
            lang,
            de=f"Antwort: ein Buchstabe ({', '.join(letters[:-1])} oder {letters[-1]})",
            en=f"Answer: one letter {', '.join(letters)}",
        )
        return kb.Statement(text=text, figures=tuple(figs), answer_format=fmt)

    @staticmethod
    def _candidate_pictures(params: Mapping[str, Any]) -> list[Picture]:
        st = _setup(params)
        right = _picture(st, _Variant(st.uv, st.wrap))
        wrong = _mistake_pictures(st)
        return [right if c == CORRECT else wrong[c] for c in params["candidates"]]

    def explain(self, params: Mapping[str, Any], lang: str) -> kb.Solution:
        st = _setup(params)
        H, W = len(st.texture), len(st.texture[0])
        corners = CORNERS_DE if lang == "de" else CORNERS
        steps: list[Step] = []
        steps.append(
            Step(
                title=tr(lang, de="Ecken in Texelkoordinaten", en="Corners in texel units"),
                formula=f"(s·W, t·H) = (s·{W}, t·{H})",
                substitution="; ".join(
                    f"{c}: {point_text(p, lang)} → {point_text((p[0] * W, p[1] * H), lang)}"
                    for c, p in zip(corners, st.uv, strict=True)
                ),
                note=tr(
                    lang,
                    de="Die unterste Texturzeile liegt bei t ∈ [0; 1/H), die oberste bei "
                    "t ∈ [(H−1)/H; 1]; s zählt die Spalten von links.",
                    en="The bottom texture row lies at t ∈ [0, 1/H), the top row at "
                    "t ∈ [(H−1)/H, 1]; s counts columns from the left.",
                ),
            )
        )
        s_vals = [p[0] for p in st.uv]
        t_vals = [p[1] for p in st.uv]
        steps.append(
            Step(
                title=tr(lang, de=f"Wrap-Modus {st.wrap}", en=f"Wrap mode {st.wrap}"),
                formula=_WRAP_EFFECT[st.wrap][0 if lang == "de" else 1],
                substitution=tr(
                    lang,
                    de=f"s läuft von {num(min(s_vals), lang)} bis {num(max(s_vals), lang)}, "
                    f"t von {num(min(t_vals), lang)} bis {num(max(t_vals), lang)}",
                    en=f"s runs from {num(min(s_vals), lang)} to {num(max(s_vals), lang)}, "
                    f"t from {num(min(t_vals), lang)} to {num(max(t_vals), lang)}",
                ),
            )
        )
        right = _picture(st, _Variant(st.uv, st.wrap))
        rows_text = " / ".join(" ".join(_rgb_text(c, lang) for c in row) for row in right)
        steps.append(
            Step(
                title=tr(
                    lang,
                    de="Das texturierte Rechteck (oberste Pixelzeile zuerst)",
                    en="The textured rectangle (top pixel row first)",
                ),
                formula=tr(
                    lang,
                    de="Pixelmitte (x, y) → uv = uv_ul + x·(uv_ur − uv_ul) + y·(uv_ol − uv_ul) "
                    "→ Texel (⌊s'·W⌋, ⌊t'·H⌋)",
                    en="pixel centre (x, y) → uv = uv_bl + x·(uv_br − uv_bl) + y·(uv_tl − uv_bl) "
                    "→ texel (⌊s'·W⌋, ⌊t'·H⌋)",
                ),
                exact=rows_text,
            )
        )
        exp = self.expected(params)
        if params.get("question", "choice") == "texels":
            for k, (x, y) in enumerate(_points(params)):
                s, t = _uv_at(st.uv, x, y)
                i, r = _texel(st, _Variant(st.uv, st.wrap), s, t)
                colour = _colour_at(st, _Variant(st.uv, st.wrap), x, y)
                where = (
                    tr(lang, de="Randfarbe", en="border colour")
                    if i == BORDER
                    else tr(
                        lang,
                        de=f"Spalte {i + 1} von links, Zeile {r + 1} von oben",
                        en=f"column {i + 1} from the left, row {r + 1} from the top",
                    )
                )
                steps.append(
                    Step(
                        title=f"P{k + 1} = {point_text((x, y), lang)}",
                        substitution=f"(s, t) = {point_text((s, t), lang)} → {where}",
                        exact=_rgb_text(colour, lang),
                    )
                )
            answer = exp.text_for(exp.values, lang)
        elif params.get("question", "choice") == "draw":
            answer = exp.text_for(exp.values, lang)
        else:
            answer = LETTERS[params["candidates"].index(CORRECT)]
            others = [
                f"{LETTERS[i]}: {self.message(c, lang)}"
                for i, c in enumerate(params["candidates"])
                if c != CORRECT
            ]
            steps.append(
                Step(
                    title=tr(
                        lang, de="Vergleich mit den Bildern", en="Comparison with the pictures"
                    ),
                    substitution=" ".join(others),
                    exact=tr(lang, de=f"Bild {answer}", en=f"picture {answer}"),
                )
            )
        conventions: tuple[str, ...] = ()
        if st.wrap in (Wrap.MIRRORED_REPEAT, Wrap.MIRROR_CLAMP_TO_EDGE):
            conventions = (
                tr(
                    lang,
                    de="Gespiegelte Modi: Koordinatenraum-Regel (erst spiegeln, dann ⌊s'·W⌋), "
                    "wie Mesa.",
                    en="Mirrored modes: coordinate-space rule (mirror first, then ⌊s'·W⌋), as "
                    "Mesa does.",
                ),
            )
        return kb.Solution(
            steps=tuple(steps), answer_exact=answer, answer_decimal=answer, conventions=conventions
        )


_WRAP_EFFECT: dict[Wrap, tuple[str, str]] = {
    Wrap.REPEAT: (
        "s' = s − ⌊s⌋: Die Textur wiederholt sich in jedem ganzzahligen Intervall.",
        "s' = s − ⌊s⌋: the texture repeats in every unit interval.",
    ),
    Wrap.MIRRORED_REPEAT: (
        "Wie GL_REPEAT, aber jede zweite Wiederholung (⌊s⌋ ungerade) ist gespiegelt.",
        "Like GL_REPEAT, but every second repetition (⌊s⌋ odd) is mirrored.",
    ),
    Wrap.CLAMP_TO_EDGE: (
        "Koordinaten außerhalb von [0; 1] werden begrenzt: Das Randtexel wird gestreckt.",
        "Coordinates outside [0, 1] are clamped: the edge texel is stretched.",
    ),
    Wrap.CLAMP_TO_BORDER: (
        "Außerhalb von [0; 1] erscheint die Randfarbe.",
        "Outside [0, 1] the border colour appears.",
    ),
    Wrap.MIRROR_CLAMP_TO_EDGE: (
        "Einmal an 0 gespiegelt (|s|), dann wie GL_CLAMP_TO_EDGE.",
        "Mirrored once at 0 (|s|), then like GL_CLAMP_TO_EDGE.",
    ),
}


KIND = TextureMappingKind(
    name="texture-mapping",
    title_de="Texturiertes Rechteck skizzieren",
    title_en="Sketch the textured rectangle",
    messages={
        ALL_ZERO: (
            "Überall Rot, eine Farbe, die weder in der Textur noch als Randfarbe vorkommt: "
            "Diese Antwort lässt keinen Rechenweg erkennen und erhält keine Punkte.",
            "Red everywhere, a colour that is neither in the texture nor the border colour: "
            "this answer shows no working; it earns no credit.",
        ),
        "uv-swapped": (
            "s und t sind vertauscht: s läuft entlang der Spalten (nach rechts), t entlang der "
            "Zeilen (nach oben).",
            "s and t are swapped: s runs along the columns (to the right), t along the rows "
            "(upwards).",
        ),
        "clamp-for-repeat": (
            "Wiederholen und Begrenzen wurden verwechselt: GL_REPEAT wiederholt die Textur, die "
            "CLAMP-Modi strecken den Rand bzw. zeigen die Randfarbe.",
            "Repeating and clamping were confused: GL_REPEAT repeats the texture, the CLAMP "
            "modes stretch the edge or show the border colour.",
        ),
        "mirrored-for-repeat": (
            "Bei GL_REPEAT wird nicht gespiegelt: Jede Wiederholung zeigt die Textur in derselben "
            "Orientierung.",
            "GL_REPEAT does not mirror: every repetition shows the texture the same way round.",
        ),
        "repeat-for-mirrored": (
            "Bei GL_MIRRORED_REPEAT ist jede zweite Wiederholung gespiegelt.",
            "Under GL_MIRRORED_REPEAT every second repetition is mirrored.",
        ),
        "clamp-to-border-as-edge": (
            "GL_CLAMP_TO_BORDER streckt nicht das Randtexel: Außerhalb von [0; 1] erscheint die "
            "Randfarbe.",
            "GL_CLAMP_TO_BORDER does not stretch the edge texel: outside [0, 1] the border "
            "colour appears.",
        ),
        "rotated": (
            "Die Texturkoordinaten gehören zu den falschen Ecken (um eine Ecke verdreht): Die "
            "Liste beginnt unten links und läuft gegen den Uhrzeigersinn.",
            "The texture coordinates belong to the wrong corners (rotated by one): the list "
            "starts at the bottom left and runs counter-clockwise.",
        ),
        "v-flipped": (
            "t wurde von oben gezählt: t = 0 ist die unterste Zeile der Textur, t = 1 die oberste.",
            "t was counted from the top: t = 0 is the texture's bottom row, t = 1 its top row.",
        ),
        "texel-rounded": (
            "Der Texelindex wurde gerundet: GL_NEAREST nimmt das Texel, in dem s·w liegt, "
            "also ⌊s·w⌋ (abgerundet).",
            "The texel index was rounded: GL_NEAREST takes the texel that s·w falls in, i.e. "
            "⌊s·w⌋ (rounded down).",
        ),
        "u-flipped": (
            "s wurde von rechts gezählt (das Bild ist links-rechts gespiegelt): s = 0 ist die "
            "linke Spalte der Textur.",
            "s was counted from the right (the picture is mirrored left to right): s = 0 is "
            "the texture's left column.",
        ),
        "pixel-corner": (
            "Abgetastet wurde an den Ecken der Pixel; ein Pixel zeigt die Farbe an seiner Mitte.",
            "The pixels were sampled at their corners; a pixel shows the colour at its centre.",
        ),
        "edge-as-border": (
            "GL_CLAMP_TO_EDGE wiederholt außerhalb von [0; 1] das Randtexel der Textur; die "
            "Randfarbe gibt es nur bei GL_CLAMP_TO_BORDER.",
            "GL_CLAMP_TO_EDGE repeats the texture's edge texel outside [0, 1]; the border "
            "colour belongs to GL_CLAMP_TO_BORDER only.",
        ),
    },
)
