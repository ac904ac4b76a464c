"""Exercise kind ``trilinear``: GL_LINEAR_MIPMAP_LINEAR at (s, t) for a given footprint
(docs/conventions.md §6 and §7; OpenGL 4.6 §8.14.3 "Mipmapping", §8.14.2 for GL_LINEAR).

An n×n texture of grey values (n = 2^k) has the mip levels of the slides' 2×2 box filter (as in
the ``mipmap`` kind). A pixel's footprint is given as its scale factor ρ = 2^λ with a rational
exponent λ, so that the level of detail λ = log₂ ρ is exact (a clean exercise: with ρ itself a
fraction, λ and everything after it would be irrational). GL_LINEAR_MIPMAP_LINEAR reads::

    d0 = ⌊λ⌋, d1 = d0 + 1, f = λ − ⌊λ⌋       (0 < λ < q, q = log₂ n the last level)
    v0 = GL_LINEAR on level d0, v1 = GL_LINEAR on level d1   (each with its own size w_d)
    v  = v0 + f·(v1 − v0)

For λ ≤ 0 (magnification) only level 0 is read with GL_LINEAR, and at or beyond the last level
(λ ≥ q) only level q: then d0 = d1 and f = 0. Everything is exact
(:func:`cgtutor.math.filtering.trilinear_exact`).

Parameters (JSON/TOML form, as :meth:`TrilinearKind.validate` returns them)::

    texture = [[...], ...]     # n×n values, n = 2, 4, 8 or 16, row 0 at t = 0: grey values
                               # 0..255 (8-bit) or any exact numbers (a float texture)
    s = "0.35"                 # exact
    t = "1.15"
    lod = "1.3"                # λ, rational (ρ = 2^λ), −8 … 8
    wrap = "GL_REPEAT"         # any of the four modes of the slides (both axes), or
    wrap_s = "GL_REPEAT"       # … one per axis (wrap_s, wrap_t; either defaults to wrap)
    wrap_t = "GL_CLAMP_TO_EDGE"
    filter = "GL_LINEAR_MIPMAP_LINEAR"  # optional: the min filter, any of the four mip-map
                               # filters (the magnification filter is GL_LINEAR)
    border = 0                 # the border colour (GL_CLAMP_TO_BORDER; default 0), any number
    tolerance = { places = 2 } # optional

The other min filters fit the same answer: GL_NEAREST_MIPMAP_LINEAR reads the same two levels
with GL_NEAREST on each (v0, v1 the texels); GL_*_MIPMAP_NEAREST reads one level,
d = 0 for λ ≤ ½, else ⌈λ + ½⌉ − 1 (at most q), so d0 = d1 = d and f = 0. λ ≤ 0 magnifies
with GL_LINEAR on level 0 whatever the min filter (Mesa switches at λ = 0). A tie λ = k + ½
under GL_*_MIPMAP_NEAREST is refused: OpenGL takes the lower level, Mesa rounds to even.

The answer: ``d0 d1 f; v0 v1; v``. Parts: the levels with f, v0, v1, v; v0 and v1 computed
correctly on the student's own levels, and v from the student's own f, v0, v1, earn their credit
(:meth:`TrilinearKind.follow_through`).
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance, fraction_text
from cgtutor.errors import AnswerFormatError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Misconception, Number, Step, TutorStep, step_mistakes, tr
from cgtutor.kinds.text import index_text, num, paren
from cgtutor.kinds.texturing._filtering import (
    MAX_FLOAT_VALUE,
    float32_text,
    given_values,
    gpu_step,
    model_note,
    teaches,
    texture_figure,
    texture_rows,
)
from cgtutor.math import filtering as flt
from cgtutor.math.texture import Wrap, nearest_texel_exact, wrap_index_exact
from cgtutor.records import replace

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison

FIELDS = ("texture", "s", "t", "lod", "wrap", "wrap_s", "wrap_t", "filter", "border", "tolerance")
#: The min filters with mip-maps; the first is the default.
FILTERS = (
    "GL_LINEAR_MIPMAP_LINEAR",
    "GL_NEAREST_MIPMAP_LINEAR",
    "GL_LINEAR_MIPMAP_NEAREST",
    "GL_NEAREST_MIPMAP_NEAREST",
)
DEFAULT_FILTER = FILTERS[0]

MIN_SIZE, MAX_SIZE = 2, 16
VALUE_MIN, VALUE_MAX = 0, 255
MAX_COORD = 100
MAX_LOD = 8
MODES = (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE, Wrap.CLAMP_TO_BORDER)
DEFAULT_TOLERANCE = Tolerance.places(2)
#: Generated: 4×4 textures; λ in tenths inside (0, 2), off integers and off k + ½ (where f and
#: 1 − f coincide and GL_*_MIPMAP_NEAREST has a tie); s, t in twentieths, so the weights on
#: levels 0 and 1 are tenths; the modes without a border (whose 1×1 level would need one).
GEN_SIZE = 4
GEN_LOD_TENTHS = tuple(k for k in range(1, 20) if k % 5)
GEN_TWENTIETHS = (-30, 50)
GEN_MODES = (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE)
MAX_TRIES = 400
REQUIRED_CODES = frozenset(
    {"blend-reversed", "mipmap-nearest", "lambda-rounded", "base-size-coords"}
)

LABELS = ("d0", "d1", "f", "v0", "v1", "v")
ROWS = (3, 2, 1)
PARTS = ((0, 1, 2), (3,), (4,), (5,))
#: The levels d0 d1 as whole numbers, the rest to the tolerance's places.
LEVEL_FORMATS = ("whole", "whole")


class TrilinearExpected(Expected):
    """A key whose :attr:`formats` hold for the whole answer and the level step only: a
    lone component (as the JSON record writes each one) is written as a number to the
    places, the levels too (``0,00``), as this kind has always written it. Kept apart so
    that the output does not change; making it the rule of every key is a change of output.
    """

    def text_for(self, values: Sequence[Number], lang: str = "en") -> str:
        if len(values) not in (3, 6):
            return Expected.text_for(replace(self, formats=None), values, lang)
        return super().text_for(values, lang)


class _P:
    def __init__(self, params: Mapping[str, Any]) -> None:
        self.grid = tuple(tuple(schema.exact(v) for v in row) for row in params["texture"])
        self.n = len(self.grid)
        self.s = schema.exact(params["s"])
        self.t = schema.exact(params["t"])
        self.lam = schema.exact(params["lod"])
        self.ms = Wrap(params.get("wrap_s", params.get("wrap", str(Wrap.REPEAT))))
        self.mt = Wrap(params.get("wrap_t", params.get("wrap", str(Wrap.REPEAT))))
        self.mode = self.ms
        self.filter = str(params.get("filter", DEFAULT_FILTER))
        self.border = schema.exact(params.get("border", 0))
        self.levels = flt.box_levels_exact(self.grid)
        self.q = len(self.levels) - 1
        #: :func:`_bil` of each level asked so far (the sampling point is the exercise's)
        self.sampled: dict[int, Fraction] = {}

    @property
    def nearest_texels(self) -> bool:
        """GL_NEAREST within a level (GL_NEAREST_MIPMAP_*)."""
        return self.filter.startswith("GL_NEAREST_")

    @property
    def nearest_level(self) -> bool:
        """One level only (GL_*_MIPMAP_NEAREST)."""
        return self.filter.endswith("_MIPMAP_NEAREST")

    def values_word(self, lang: str) -> str:
        """'grey values' for an 8-bit texture (whole numbers 0..255), else 'values'."""
        grey = all(v.denominator == 1 and 0 <= v <= 255 for row in self.grid for v in row)
        return tr(lang, de="Grauwerte" if grey else "Werte", en="grey values" if grey else "values")

    def wrap_text(self) -> str:
        return str(self.ms) if self.ms is self.mt else f"{self.ms} (s), {self.mt} (t)"


def _linear(p: _P, d: int) -> Fraction:
    return flt.bilinear_exact(p.levels[d], p.s, p.t, p.ms, p.mt, border=p.border).value


def _nearest(p: _P, d: int) -> Fraction:
    lv = p.levels[d]
    i = nearest_texel_exact(p.s, len(lv[0]), p.ms)
    j = nearest_texel_exact(p.t, len(lv), p.mt)
    return flt.texel_exact(lv, i, j, p.border)


def _bil(p: _P, d: int) -> Fraction:
    """Level d with the min filter's texel filter (GL_LINEAR or GL_NEAREST); λ ≤ 0 magnifies
    with GL_LINEAR. Kept per level in ``p.sampled``."""
    got = p.sampled.get(d)
    if got is None:
        got = p.sampled[d] = _nearest(p, d) if p.nearest_texels and p.lam > 0 else _linear(p, d)
    return got


def _bil_corner(p: _P, d: int) -> Fraction:
    """Level d sampled without the −½ (weights from the texel corner)."""
    lv = p.levels[d]
    w = len(lv)
    out = []
    for x, m in ((p.s, p.ms), (p.t, p.mt)):
        u = x * w
        f = math.floor(u)
        out.append((wrap_index_exact(f, w, m), wrap_index_exact(f + 1, w, m), u - f))
    (i0, i1, a), (j0, j1, b) = out
    return flt.blend_exact(lv, i0, i1, j0, j1, a, b, p.border)


def _bil_base(p: _P, d: int) -> Fraction:
    """Level d sampled with level 0's size in u = s·n − ½ (indices wrapped on level d)."""
    lv = p.levels[d]
    w = len(lv)
    out = []
    for x, m in ((p.s, p.ms), (p.t, p.mt)):
        u = x * p.n - Fraction(1, 2)
        f = math.floor(u)
        out.append((wrap_index_exact(f, w, m), wrap_index_exact(f + 1, w, m), u - f))
    (i0, i1, a), (j0, j1, b) = out
    return flt.blend_exact(lv, i0, i1, j0, j1, a, b, p.border)


def _nearest_level(lam: Fraction, q: int) -> int:
    """GL_*_MIPMAP_NEAREST (OpenGL 4.6 §8.14.3): 0 for λ ≤ ½, else ⌈λ + ½⌉ − 1, at most q."""
    if lam <= Fraction(1, 2):
        return 0
    return min(q, math.ceil(lam + Fraction(1, 2)) - 1)


def _levels_read(p: _P, lam: Fraction) -> tuple[int, int, Fraction]:
    """(d0, d1, f) the min filter reads at λ (λ ≤ 0: level 0, magnification)."""
    if p.nearest_level and lam > 0:
        d = _nearest_level(lam, p.q)
        return d, d, Fraction(0)
    return flt.mip_levels_exact(lam, p.q)


def _answer(p: _P, lam: Fraction, sampler: Any = _bil) -> tuple[Fraction, ...]:
    d0, d1, f = _levels_read(p, lam)
    v0 = sampler(p, d0)
    v1 = v0 if d1 == d0 else sampler(p, d1)
    return (Fraction(d0), Fraction(d1), f, v0, v1, v0 + f * (v1 - v0))


def _raw_mistakes(p: _P) -> list[tuple[str, tuple[Fraction, ...]]]:
    key = _answer(p, p.lam)
    d0, d1, f, v0, v1, _ = key
    out: list[tuple[str, tuple[Fraction, ...]]] = []
    out.append(("blend-reversed", (*key[:5], v1 + f * (v0 - v1))))
    near = _nearest_level(p.lam, p.q)
    out.append(("mipmap-nearest", (*key[:5], _bil(p, near))))
    r = Fraction(math.floor(p.lam + Fraction(1, 2)))
    rd0, rd1, _ = _levels_read(p, r)
    rv0 = _bil(p, rd0)
    rv1 = rv0 if rd1 == rd0 else _bil(p, rd1)
    out.append(("lambda-rounded", (Fraction(rd0), Fraction(rd1), Fraction(0), rv0, rv1, rv0)))
    out.append(("base-size-coords", _answer(p, p.lam, _bil_base)))
    out.append(("corner-weights", _answer(p, p.lam, _bil_corner)))
    return out


def _variant(p: _P, levels: Sequence[Sequence[Sequence[Fraction]]]) -> _P:
    """``p`` with other mip levels (a mistake's pyramid)."""
    out = _P.__new__(_P)
    out.__dict__.update(vars(p))
    out.levels = [tuple(tuple(row) for row in lv) for lv in levels]
    out.sampled = {}  # its own levels, its own samples
    return out


def _finer_mistakes(p: _P) -> list[Misconception]:
    """The mistakes named after :func:`_raw_mistakes` (:func:`add_distinct`): the two levels'
    values exchanged, λ itself as the weight, the blend left out, the texture's rows read from
    the printed table's top, the box filter ÷ 2, GL_REPEAT clamped."""
    key = _answer(p, p.lam)
    d0, d1, f, v0, v1, _ = key
    out = [
        Misconception("levels-swapped", (d0, d1, f, v1, v0, v1 + f * (v0 - v1))),
        Misconception("one-level-only", (*key[:5], v0)),
    ]
    if p.lam >= 1 and d0 != d1:
        out.append(Misconception("weight-not-fractional", (d0, d1, p.lam, v0, v1,
                                                            v0 + p.lam * (v1 - v0))))  # fmt: skip
    flipped = flt.box_levels_exact(list(reversed(p.grid)))
    out.append(Misconception("rows-from-top", _answer(_variant(p, flipped), p.lam)))
    halved = [p.levels[0]]
    for _ in range(1, len(p.levels)):
        below = halved[-1]
        m = len(below) // 2
        halved.append(tuple(
            tuple((below[2 * r][2 * c] + below[2 * r][2 * c + 1] + below[2 * r + 1][2 * c]
                   + below[2 * r + 1][2 * c + 1]) / 2 for c in range(m))
            for r in range(m)
        ))  # fmt: skip
    out.append(Misconception("box-divided-by-2", _answer(_variant(p, halved), p.lam)))
    if p.mode is Wrap.REPEAT:
        clamped = _variant(p, p.levels)
        clamped.mode = Wrap.CLAMP_TO_EDGE
        out.append(Misconception("clamp-for-repeat", _answer(clamped, p.lam)))
    return out


def _level_ok(p: _P, d: Fraction) -> bool:
    return d.denominator == 1 and 0 <= d <= p.q


class TrilinearKind(kb.Kind):
    """GL_LINEAR_MIPMAP_LINEAR: two levels, each bilinear, blended by frac(λ)."""

    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    def generate(self, rng: random.Random) -> dict[str, Any]:
        """A 4×4 variant with 0 < λ < 2 (tenths, off integers and halves), a coordinate
        outside [0, 1], mirrored repeat only where ⌊s⌋, ⌊t⌋ are even; every named mistake
        gives its own answer."""
        mode = rng.choice(GEN_MODES)
        params: dict[str, Any] = {}
        n = GEN_SIZE
        for _ in range(MAX_TRIES):
            lam = Fraction(rng.choice(GEN_LOD_TENTHS), 10)
            s, t = (Fraction(rng.randint(*GEN_TWENTIETHS), 20) for _ in range(2))
            if mode is Wrap.MIRRORED_REPEAT and (math.floor(s) % 2 or math.floor(t) % 2):
                continue
            if not (s < 0 or s > 1 or t < 0 or t > 1):
                continue
            if any((x * w * 2).denominator == 1 and (x * w * 2).numerator % 2 == 0
                   for x in (s, t) for w in (n, n // 2)):  # fmt: skip
                continue  # a texel boundary of level 0 or 1: α = ½ there
            texture = [[rng.randint(VALUE_MIN, VALUE_MAX) for _ in range(n)] for _ in range(n)]
            params = {
                "texture": texture,
                "s": schema.to_json_number(s),
                "t": schema.to_json_number(t),
                "lod": schema.to_json_number(lam),
                "wrap": str(mode),
            }
            if teaches(self, params, REQUIRED_CODES):
                return params
        return params  # pragma: no cover - 400 rejections in a row do not happen

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        ex = exercise
        schema.no_unknown(params, FIELDS, exercise=ex)
        texture = _texture(schema.require(params, "texture", exercise=ex), ex)
        vals = {
            name: schema.number(
                schema.require(params, name, exercise=ex), exercise=ex, field=name,
                minimum=-lim, maximum=lim,
            )
            for name, lim in (("s", MAX_COORD), ("t", MAX_COORD), ("lod", MAX_LOD))
        }  # fmt: skip
        modes = {}
        for name, default in (("wrap", str(Wrap.REPEAT)), ("wrap_s", None), ("wrap_t", None)):
            raw = params.get(name, default)
            if raw is None:
                continue
            try:
                mode = Wrap.parse(raw)
            except AnswerFormatError as e:
                raise SheetError(str(e), exercise=ex, field=name, message_de=e.message_de) from None
            if mode not in MODES:
                raise SheetError(
                    "use one of " + ", ".join(str(m) for m in MODES),
                    exercise=ex,
                    field=name,
                    message_de="erwartet wird einer der Werte " + ", ".join(str(m) for m in MODES),
                )
            modes[name] = mode
        ms = modes.get("wrap_s", modes["wrap"])
        mt = modes.get("wrap_t", modes["wrap"])
        fil = schema.choice(params.get("filter", DEFAULT_FILTER), FILTERS, exercise=ex,
                            field="filter")  # fmt: skip
        out: dict[str, Any] = {
            "texture": texture,
            "s": schema.to_json_number(vals["s"]),
            "t": schema.to_json_number(vals["t"]),
            "lod": schema.to_json_number(vals["lod"]),
        }
        if ms is mt:
            out["wrap"] = str(ms)
        else:
            out["wrap_s"], out["wrap_t"] = str(ms), str(mt)
        if fil != DEFAULT_FILTER:
            out["filter"] = fil
            lam = vals["lod"]
            if fil.endswith("_MIPMAP_NEAREST") and lam > 0 and (2 * lam).denominator == 1 \
                    and (2 * lam).numerator % 2 == 1:  # fmt: skip
                raise SheetError(
                    f"λ = {num(lam, 'en')} is a tie between two levels under {fil}: OpenGL "
                    "takes the lower level, Mesa rounds to the even one; choose λ off k + ½",
                    exercise=ex,
                    field="lod",
                    message_de=f"λ = {num(lam, 'de')} liegt unter {fil} genau zwischen zwei "
                    "Stufen: OpenGL nimmt die untere Stufe, Mesa rundet zur geraden Stufe; "
                    "wählen Sie λ abseits von k + ½",
                )
        if "border" in params or Wrap.CLAMP_TO_BORDER in (ms, mt):
            out["border"] = schema.to_json_number(schema.number(
                params.get("border", 0), exercise=ex, field="border",
                minimum=-MAX_FLOAT_VALUE, maximum=MAX_FLOAT_VALUE,
            ))  # fmt: skip
        if "tolerance" in params:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=ex)
        return out

    def _expected(self, params: Mapping[str, Any], values: Sequence[Number]) -> Expected:
        return TrilinearExpected(
            values=tuple(values), labels=LABELS,
            tolerance=schema.tolerance_of(params, DEFAULT_TOLERANCE), rows=ROWS, parts=PARTS,
            formats=LEVEL_FORMATS,
        )  # fmt: skip

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        p = _P(params)
        exp = self._expected(params, _answer(p, p.lam))
        wrong = kb.keep_distinct(exp, [Misconception(c, v) for c, v in _raw_mistakes(p)])
        return exp, tuple(kb.add_distinct(exp, wrong, _finer_mistakes(p)))

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (:func:`_finer_mistakes`) may coincide with them."""
        exp = self.expected(params)
        return kb.keep_distinct(exp, [Misconception(c, v) for c, v in _raw_mistakes(_P(params))])

    #: follow_through gives values for every answer of the key's length
    FOLLOWS = True

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[Number | None] | None:
        """v0 and v1 on the student's own levels; v from the student's own f, v0, v1 (the
        texture's levels built once for the variant: grading asks for every answer)."""
        if len(given) != len(LABELS):
            return None
        p = kb.memoised(self.__dict__.setdefault("_setups", {}), params, _P, self.SOLVE_CACHE)
        d0, d1, f, v0, v1, _ = given
        out: list[Number | None] = [None, None, None, None, None, v0 + f * (v1 - v0)]
        if _level_ok(p, d0):
            out[3] = _bil(p, int(d0))
        if _level_ok(p, d1):
            out[4] = _bil(p, int(d1))
        return out

    # -- steps ----------------------------------------------------------------------------
    def steps(
        self, params: Mapping[str, Any], given: kb.Given | None = None
    ) -> tuple[TutorStep, ...]:
        p = _P(params)
        tol = schema.tolerance_of(params, DEFAULT_TOLERANCE)
        key = _answer(p, p.lam)
        lev_key = key[:3]
        exp_lev = TrilinearExpected(
            values=lev_key, labels=LABELS[:3], tolerance=tol, formats=LEVEL_FORMATS
        )
        r = Fraction(math.floor(p.lam + Fraction(1, 2)))
        rd0, rd1, _ = flt.mip_levels_exact(r, p.q)
        raw_lev: list[tuple[str, Sequence[Number]]] = [
            ("lambda-rounded", (Fraction(rd0), Fraction(rd1), Fraction(0))),
            ("blend-reversed", (lev_key[0], lev_key[1], 1 - lev_key[2])),
        ]
        st_lev = TutorStep(
            name="lev",
            title_de="Die gelesene Stufe d (d0 = d1 = d, f = 0)" if p.nearest_level else
            "Die Stufen d0 = ⌊λ⌋, d1 = d0 + 1 und das Gewicht f = λ − ⌊λ⌋",
            title_en="The level read, d (d0 = d1 = d, f = 0)" if p.nearest_level else
            "The levels d0 = ⌊λ⌋, d1 = d0 + 1 and the weight f = λ − ⌊λ⌋",
            expected=exp_lev, key=lev_key, mistakes=step_mistakes(exp_lev, lev_key, raw_lev),
        )  # fmt: skip
        glev = given_values(given, "lev", 3)
        d0 = glev[0] if glev and _level_ok(p, glev[0]) else key[0]
        d1 = glev[1] if glev and _level_ok(p, glev[1]) else key[1]
        f = glev[2] if glev else key[2]
        out = [st_lev]
        for name, d, k in (("v0", d0, 3), ("v1", d1, 4)):
            e = Expected(values=(_bil(p, int(d)),), labels=(name,), tolerance=tol)
            raw = [("corner-weights", (_bil_corner(p, int(d)),)),
                   ("base-size-coords", (_bil_base(p, int(d)),))]  # fmt: skip
            out.append(TutorStep(
                name=name,
                title_de=f"{name}: {_texel_filter(p)} auf Stufe {'d0' if k == 3 else 'd1'}",
                title_en=f"{name}: {_texel_filter(p)} on level {'d0' if k == 3 else 'd1'}",
                expected=e, key=(key[k],), mistakes=step_mistakes(e, (key[k],), raw),
                after=("lev",),
            ))  # fmt: skip
        g0 = given_values(given, "v0", 1)
        g1 = given_values(given, "v1", 1)
        v0 = g0[0] if g0 else out[1].expected.values[0]
        v1 = g1[0] if g1 else out[2].expected.values[0]
        whole = (d0, d1, f, v0, v1, v0 + f * (v1 - v0))
        exp_all = self._expected(params, whole)
        raw_all = [(m.code, m.values) for m in self.misconceptions(params)]
        out.append(TutorStep(
            name="answer", title_de="Die Mischung v = v0 + f·(v1 − v0): Gesamtergebnis",
            title_en="The blend v = v0 + f·(v1 − v0): the whole answer", expected=exp_all,
            key=key, mistakes=step_mistakes(exp_all, key, raw_all), after=("lev", "v0", "v1"),
        ))  # fmt: skip
        return tuple(out)

    # -- texts ----------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        p = _P(params)
        exp = self.key(params)
        rho = 2.0 ** float(p.lam)
        border = ""
        if Wrap.CLAMP_TO_BORDER in (p.ms, p.mt):
            border = tr(lang, de=f" Die Randfarbe ist {num(p.border, lang)}.",
                        en=f" The border colour is {num(p.border, lang)}.")  # fmt: skip
        text = tr(
            lang,
            de=f"Eine Textur mit {p.n} × {p.n} Texeln ({p.values_word('de')}, Tabelle) hat eine "
            "vollständige "
            "Mip-Map; jede Stufe entsteht aus der vorigen mit dem 2×2-Boxfilter der Folien "
            "(Mittelwert von vier Texeln). Für ein Pixel wird die Textur mit "
            f"{p.filter} an "
            f"(s; t) = ({num(p.s, lang)}; {num(p.t, lang)}) gelesen, Wrap-Modus "
            f"{p.wrap_text()}.{border} "
            f"Sein Skalierungsfaktor ist ρ = 2^{num(p.lam, lang)} ≈ {num(rho, lang, 3)} Texel "
            "pro Pixel (so angegeben, damit λ = log₂ ρ exakt ist). Geben Sie die beiden "
            "gelesenen Stufen d0 ≤ d1, das Gewicht f der Stufe d1, die "
            f"{_texel_filter(p)}-Werte v0 und v1 der beiden Stufen und das Ergebnis v an. "
            "Wird nur eine Stufe gelesen, ist "
            "d0 = d1 und f = 0; für λ ≤ 0 (Vergrößerung) liest der Vergrößerungsfilter "
            "GL_LINEAR nur Stufe 0. Die Textur ist eine Float-Textur: Alle Werte, auch die der "
            "Stufen, sind exakt, nichts wird auf 8 Bit gerundet. τ[i, j]: Spalte i aus s, "
            f"Zeile j aus t. {kb.rows_convention('de')}",
            en=f"A texture of {p.n} × {p.n} texels ({p.values_word('en')}, table) has a "
            "complete mip-map; "
            "each level is made from the previous one with the slides' 2×2 box filter (the "
            f"average of four texels). A pixel is read with {p.filter} at "
            f"(s, t) = ({num(p.s, lang)}, {num(p.t, lang)}), wrap mode {p.wrap_text()}.{border} "
            "Its "
            f"scale factor is ρ = 2^{num(p.lam, lang)} ≈ {num(rho, lang, 3)} texels per pixel "
            "(given so that λ = log₂ ρ is exact). Give the two levels read, d0 ≤ d1, the "
            f"weight f of level d1, the {_texel_filter(p)} values v0 and v1 of the two levels, "
            "and the result v. Where only one level is read, d0 = d1 and f = 0; for λ ≤ 0 "
            "(magnification) the magnification filter GL_LINEAR reads level 0 only. The "
            "texture is a float texture: every value, those of the levels too, is exact, "
            "nothing is rounded to 8 bits. τ[i, j]: column i "
            f"from s, row j from t. {kb.rows_convention('en')}",
        )
        text += _filter_rule(p, lang)
        fig = texture_figure(p.grid, lang, tr(lang, de="Stufe 0", en="Level 0"))
        example = exp.text_for([1, 2, Fraction(3, 10), Fraction(12345, 100),
                                Fraction(6789, 100), Fraction(10271, 100)], lang)  # fmt: skip
        fmt = tr(
            lang,
            de="Antwort: d0 d1 f; v0 v1; v (Gruppen durch „;“ getrennt), Stufen als ganze "
            f"Zahlen, sonst {exp.tolerance.describe('de')}, z. B. {example}",
            en="Answer: d0 d1 f; v0 v1; v (groups separated by ';'), levels as whole numbers, "
            f"the rest {exp.tolerance.describe('en')}, e.g. {example}",
        )
        return kb.Statement(text=text, figures=(fig,), answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> kb.Solution:
        p = _P(params)
        exp = self.expected(params)
        places = exp.tolerance.canonical_places()
        d0, d1, f, v0, v1, v = exp.values
        lam_t = num(p.lam, lang)
        if p.lam <= 0:
            sub = tr(
                lang,
                de=f"λ = {lam_t} ≤ 0: Vergrößerung, nur Stufe 0 (GL_LINEAR)",
                en=f"λ = {lam_t} ≤ 0: magnification, level 0 only (GL_LINEAR)",
            )
        elif p.lam >= p.q:
            sub = tr(
                lang,
                de=f"λ = {lam_t} ≥ q = {p.q}: nur die letzte Stufe {p.q}",
                en=f"λ = {lam_t} ≥ q = {p.q}: the last level {p.q} only",
            )
        elif p.nearest_level:
            sub = f"d = ⌈{lam_t} + ½⌉ − 1 = {int(d0)}" if p.lam > Fraction(1, 2) else \
                f"λ = {lam_t} ≤ ½: d = 0"  # fmt: skip
        else:
            sub = f"d0 = ⌊{lam_t}⌋ = {int(d0)}, d1 = {int(d1)}, f = {lam_t} − {int(d0)}"
        steps = [
            Step(
                title=tr(lang, de="Detailstufe λ", en="Level of detail λ"),
                formula="λ = log₂ ρ",
                formula_tex=r"\lambda = \log_2 \rho",
                substitution=f"log₂ 2^{lam_t}",
                exact=lam_t,
            ),
            Step(
                title=tr(lang, de="Die beiden Stufen und ihr Gewicht",
                         en="The two levels and their weight"),
                formula="d0 = d1 = d, f = 0" if p.nearest_level else
                "d0 = ⌊λ⌋, d1 = d0 + 1, f = λ − ⌊λ⌋",
                formula_tex=r"d_0 = d_1 = d,\ f = 0" if p.nearest_level else
                r"d_0 = \lfloor\lambda\rfloor,\ d_1 = d_0 + 1,\ "
                r"f = \lambda - \lfloor\lambda\rfloor",
                substitution=sub,
                exact=f"{int(d0)} {int(d1)} {num(f, lang)}",
                note=tr(lang, de="f gewichtet die gröbere Stufe d1.",
                        en="f weights the coarser level d1."),
            ),
        ]  # fmt: skip
        used = sorted({int(d0), int(d1)})
        sep = tr(lang, de="; ", en=", ")
        for d in used:
            lv = p.levels[d]
            w = len(lv)
            if d > 0:
                rows = " / ".join(" ".join(num(x, lang) for x in row) for row in lv)
                steps.append(Step(
                    title=tr(lang, de=f"Stufe {d} ({w} × {w}) mit dem 2×2-Boxfilter",
                             en=f"Level {d} ({w} × {w}) by the 2×2 box filter"),
                    formula="C_d[i,j] = ¼ (C_{d−1}[2i,2j] + C_{d−1}[2i+1,2j] + C_{d−1}[2i,2j+1] "
                    "+ C_{d−1}[2i+1,2j+1])",
                    exact=rows,
                    note=tr(lang, de="Zeilen j = 0, 1, … durch / getrennt.",
                            en="Rows j = 0, 1, … separated by /."),
                ))  # fmt: skip
            if _texel_filter(p) == "GL_NEAREST":
                i = nearest_texel_exact(p.s, w, p.ms)
                j = nearest_texel_exact(p.t, w, p.mt)
                val = flt.texel_exact(lv, i, j, p.border)
                steps.append(Step(
                    title=tr(lang, de=f"GL_NEAREST auf Stufe {d} (Breite {w})",
                             en=f"GL_NEAREST on level {d} (width {w})"),
                    formula="i = wrap(⌊s·w_d⌋), j = wrap(⌊t·w_d⌋)",
                    substitution=f"⌊{paren(p.s, lang)}·{w}⌋ → i = {_idx(i, lang)}{sep}"
                    f"⌊{paren(p.t, lang)}·{w}⌋ → j = {_idx(j, lang)}",
                    exact=fraction_text(val),
                    decimal=num(val, lang, places),
                ))  # fmt: skip
                continue
            r = flt.bilinear_exact(lv, p.s, p.t, p.ms, p.mt, border=p.border)
            steps.append(Step(
                title=tr(lang, de=f"GL_LINEAR auf Stufe {d} (Breite {w})",
                         en=f"GL_LINEAR on level {d} (width {w})"),
                formula="u = s·w_d − ½, v = t·w_d − ½; i0 = wrap(⌊u⌋), i1 = wrap(⌊u⌋ + 1), "
                "α = u − ⌊u⌋ (ebenso j, β)" if lang == "de" else
                "u = s·w_d − ½, v = t·w_d − ½; i0 = wrap(⌊u⌋), i1 = wrap(⌊u⌋ + 1), "
                "α = u − ⌊u⌋ (likewise j, β)",
                substitution=f"u = {paren(p.s, lang)}·{w} − ½ = {num(r.u, lang)}{sep}"
                f"v = {paren(p.t, lang)}·{w} − ½ = {num(r.v, lang)}{sep}"
                f"i0 = {_idx(r.i0, lang)}{sep}i1 = {_idx(r.i1, lang)}{sep}"
                f"j0 = {_idx(r.j0, lang)}{sep}j1 = {_idx(r.j1, lang)}{sep}"
                f"α = {num(r.alpha, lang)}{sep}β = {num(r.beta, lang)}",
                exact=fraction_text(r.value),
                decimal=num(r.value, lang, places),
            ))  # fmt: skip
        steps.append(Step(
            title=tr(lang, de="Mischung der Stufen", en="Blend of the levels"),
            formula="v = v0 + f·(v1 − v0)",
            formula_tex=r"v = v_0 + f\,(v_1 - v_0)",
            substitution=f"{num(v0, lang, places)} + {num(f, lang)}·({num(v1, lang, places)} − "
            f"{num(v0, lang, places)})",
            exact=fraction_text(Fraction(v)),
            decimal=num(v, lang, places),
        ))  # fmt: skip
        conv = tr(
            lang,
            de="OpenGL 4.6 §8.14.3: GL_LINEAR_MIPMAP_LINEAR liest die Stufen ⌊λ⌋ und ⌊λ⌋ + 1, "
            "jede bilinear mit ihrer eigenen Größe, und mischt mit f = λ − ⌊λ⌋; ab der letzten "
            "Stufe nur diese (Mesa). Die Stufen folgen dem Boxfilter "
            "der Folien.",
            en="OpenGL 4.6 §8.14.3: GL_LINEAR_MIPMAP_LINEAR reads the levels ⌊λ⌋ and ⌊λ⌋ + 1, "
            "each bilinearly at its own size, and blends with f = λ − ⌊λ⌋; at or beyond the "
            "last level only that one (Mesa). The levels follow the "
            "slides' box filter.",
        )
        steps.append(Step(title=tr(lang, de="Konvention", en="Convention"), note=conv))
        exact_text = "; ".join([
            f"{int(d0)} {int(d1)} {fraction_text(Fraction(f))}",
            f"{fraction_text(Fraction(v0))} {fraction_text(Fraction(v1))}",
            fraction_text(Fraction(v)),
        ])  # fmt: skip
        model = _gpu_model(p)
        shown = None if model is None else gpu_step(Fraction(v), model, None, False, lang)
        if shown is not None:
            steps.insert(len(steps) - 1, shown)  # before the convention
        return kb.Solution(
            steps=tuple(steps),
            answer_exact=exact_text,
            answer_decimal=exp.text_for(exp.values, lang),
            conventions=(conv,),
        )


def _gpu_model(p: _P) -> Any:
    """What Mesa llvmpipe shows for GL_LINEAR_MIPMAP_LINEAR on R32F levels (the exact box
    levels in float32; cgtutor.math.gpu), None for the other filters (no model)."""
    if p.filter != DEFAULT_FILTER:
        return None
    from cgtutor.math import gpu

    levels = [[[float(x) for x in row] for row in lv] for lv in p.levels]
    return gpu.trilinear_float32(levels, float(p.s), float(p.t), float(p.lam), p.ms, p.mt,
                                 float(p.border))  # fmt: skip


def _texel_filter(p: _P) -> str:
    """The filter within a level: GL_NEAREST for GL_NEAREST_MIPMAP_* when minifying, else
    GL_LINEAR (the magnification filter, and GL_LINEAR_MIPMAP_*)."""
    return "GL_NEAREST" if p.nearest_texels and p.lam > 0 else "GL_LINEAR"


def _filter_rule(p: _P, lang: str) -> str:
    """The statement's sentence on a min filter other than GL_LINEAR_MIPMAP_LINEAR."""
    if p.filter == DEFAULT_FILTER:
        return ""
    within = "GL_NEAREST" if p.nearest_texels else "GL_LINEAR"
    if p.nearest_level:
        de = (
            f" {p.filter} liest eine Stufe, d = 0 für λ ≤ ½, sonst d = ⌈λ + ½⌉ − 1 (höchstens "
            f"die letzte), mit {within}: dann ist d0 = d1 = d und f = 0."
        )
        en = (
            f" {p.filter} reads one level, d = 0 for λ ≤ ½, else d = ⌈λ + ½⌉ − 1 (at most the "
            f"last), with {within}: then d0 = d1 = d and f = 0."
        )
    else:
        de = (
            f" {p.filter} liest die Stufen ⌊λ⌋ und ⌊λ⌋ + 1, jede mit {within}, und mischt "
            "sie mit f = λ − ⌊λ⌋."
        )
        en = (
            f" {p.filter} reads the levels ⌊λ⌋ and ⌊λ⌋ + 1, each with {within}, and blends "
            "them with f = λ − ⌊λ⌋."
        )
    de += " Für λ ≤ 0 (Vergrößerung) liest der Vergrößerungsfilter GL_LINEAR Stufe 0."
    en += " For λ ≤ 0 (magnification) the magnification filter GL_LINEAR reads level 0."
    return tr(lang, de=de, en=en)  # fmt: skip


def _idx(i: int, lang: str) -> str:
    return index_text(i, lang)


def _texture(value: Any, ex: str | None) -> list[list[int | str]]:
    rows = texture_rows(value, ex, MAX_SIZE, float_limit=MAX_FLOAT_VALUE)
    n = len(rows)
    if len(rows[0]) != n or n & (n - 1) or not MIN_SIZE <= n <= MAX_SIZE:
        raise SheetError(
            f"the texture is {len(rows[0])}×{n}; a mip-map needs a square n×n texture with "
            f"n = 2^k from {MIN_SIZE} to {MAX_SIZE}",
            exercise=ex,
            field="texture",
            message_de=f"die Textur ist {len(rows[0])}×{n}; eine Mip-Map braucht eine "
            f"quadratische n×n-Textur mit n = 2^k von {MIN_SIZE} bis {MAX_SIZE}",
        )
    return rows


KIND = TrilinearKind(
    name="trilinear",
    title_de="Trilineare Filterung (GL_LINEAR_MIPMAP_LINEAR)",
    title_en="Trilinear filtering (GL_LINEAR_MIPMAP_LINEAR)",
    messages={
        "blend-reversed": (
            "Die Stufen sind falsch herum gemischt: f = λ − ⌊λ⌋ ist das Gewicht der gröberen "
            "Stufe d1; bei λ knapp über d0 zählt fast nur Stufe d0.",
            "The levels are blended the wrong way round: f = λ − ⌊λ⌋ is the weight of the "
            "coarser level d1; for λ just above d0 almost only level d0 counts.",
        ),
        "mipmap-nearest": (
            "Das ist GL_LINEAR_MIPMAP_NEAREST: nur die nächste Stufe. GL_LINEAR_MIPMAP_LINEAR "
            "mischt die beiden Stufen um λ.",
            "That is GL_LINEAR_MIPMAP_NEAREST: the nearest level only. GL_LINEAR_MIPMAP_LINEAR "
            "blends the two levels around λ.",
        ),
        "lambda-rounded": (
            "λ wurde vor dem Mischen gerundet: Die Nachkommastellen von λ sind genau das "
            "Gewicht zwischen den beiden Stufen.",
            "λ was rounded before blending: the fractional part of λ is exactly the weight "
            "between the two levels.",
        ),
        "base-size-coords": (
            "Auf der gröberen Stufe wurde mit der Breite von Stufe 0 gerechnet: Jede Stufe "
            "hat ihre eigene Größe w_d = n / 2^d, also u = s·w_d − ½.",
            "On the coarser level the width of level 0 was used: each level has its own size "
            "w_d = n / 2^d, so u = s·w_d − ½.",
        ),
        "corner-weights": (
            "Die bilinearen Gewichte wurden von der Texelecke aus gemessen: GL_LINEAR rechnet "
            "von den Texelmitten aus, mit u = s·w − ½ auf jeder Stufe.",
            "The bilinear weights were measured from the texel corner: GL_LINEAR works from "
            "the texel centres, with u = s·w − ½ on every level.",
        ),
        "levels-swapped": (
            "Die Werte der beiden Stufen sind vertauscht: v0 gehört zur feineren Stufe d0, "
            "v1 zur gröberen Stufe d1, und v = v0 + f·(v1 − v0).",
            "The two levels' values are swapped: v0 belongs to the finer level d0, v1 to the "
            "coarser level d1, and v = v0 + f·(v1 − v0).",
        ),
        "one-level-only": (
            "Als Ergebnis steht der Wert der Stufe d0 allein; GL_LINEAR_MIPMAP_LINEAR mischt "
            "beide Stufen: v = v0 + f·(v1 − v0).",
            "The result is level d0's value alone; GL_LINEAR_MIPMAP_LINEAR blends both "
            "levels: v = v0 + f·(v1 − v0).",
        ),
        "weight-not-fractional": (
            "Als Gewicht wurde λ selbst genommen; gemischt wird mit dem Nachkommaanteil "
            "f = λ − ⌊λ⌋, der zwischen 0 und 1 liegt.",
            "λ itself was taken as the weight; the blend uses its fractional part "
            "f = λ − ⌊λ⌋, which lies between 0 and 1.",
        ),
        "rows-from-top": (
            "Die Zeilen der Textur wurden von oben gezählt: In der Tabelle steht Zeile j = 0 "
            "unten (bei t = 0), die oberste Zeile ist j = n − 1.",
            "The texture's rows were counted from the top: in the table row j = 0 is at the "
            "bottom (at t = 0), the top row is j = n − 1.",
        ),
        "box-divided-by-2": (
            "Die Mip-Map-Stufen wurden mit ÷ 2 statt ÷ 4 gebildet: Der 2×2-Boxfilter mittelt "
            "vier Texel, C_d[i,j] = ¼ (… vier Texel der Stufe d − 1 …).",
            "The mip levels were built with ÷ 2 instead of ÷ 4: the 2×2 box filter averages "
            "four texels, C_d[i,j] = ¼ (… four texels of level d − 1 …).",
        ),
        "clamp-for-repeat": (
            "Die Indizes wurden am Rand festgehalten (GL_CLAMP_TO_EDGE); bei GL_REPEAT wird "
            "auf jeder Stufe modulo ihrer Größe weitergezählt.",
            "The indices were held at the edge (GL_CLAMP_TO_EDGE); under GL_REPEAT they count "
            "on modulo each level's size.",
        ),
    },
)

#: The key against the driver on a float texture (R32F levels uploaded exactly): s, t rounded
#: to float32 and float32 blends, well below 1e-3 for values up to 255; llvmpipe also carries
#: the level weight f in float (measured in tests/test_gl_filtering.py).
GL_VALUE_TOLERANCE = 1e-3


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.filtering import sample_mipmapped

    p = _P(params)
    exp = KIND.expected(params)
    levels = [[[float(x) for x in row] for row in lv] for lv in p.levels]
    kw: dict[str, Any] = {"wrap_t": str(p.mt), "min_filter": p.filter, "border": float(p.border)}
    got = sample_mipmapped(levels, [float(p.s)], [float(p.t)], [float(p.lam)], str(p.ms), **kw)
    key = float(exp.values[5])
    g = float(got[0])
    model = _gpu_model(p)
    if model is not None:
        out.models[len(out.rows)] = float32_text(model, "en")
    out.rows.append((f"v ({p.filter})", f"{key:.4f}", float32_text(g, "en"),
                     abs(g - key) <= GL_VALUE_TOLERANCE))  # fmt: skip
    within = _texel_filter(p)
    one = {**kw, "min_filter": within}
    for d, k in ((int(exp.values[0]), 3), (int(exp.values[1]), 4)):
        # level d on its own, with the filter the key uses there (λ = 1 minifies a one-level
        # texture: GL_NEAREST then applies; λ = 0 magnifies with GL_LINEAR)
        lam_d = 1.0 if within == "GL_NEAREST" else 0.0
        gd = float(sample_mipmapped([levels[d]], [float(p.s)], [float(p.t)], [lam_d],
                                    str(p.ms), **one)[0])  # fmt: skip
        kd = float(exp.values[k])
        out.rows.append((tr(lang, de=f"Stufe {d} allein (λ = {d})", en=f"level {d} alone "
                            f"(λ = {d})"), f"{kd:.4f}", f"{gd:.4f}",
                         abs(gd - kd) <= GL_VALUE_TOLERANCE))  # fmt: skip
    if model is not None:
        out.notes.append(model_note(int(bool(model == got[0])), 1, lang))
    out.notes.append(
        tr(
            lang,
            de="Float-Textur (R32F) mit den Stufen des Boxfilters; der Treiber liest mit "
            "textureLod(tex, st, λ), also genau mit diesem λ.",
            en="Float texture (R32F) with the box filter's levels; the driver reads with "
            "textureLod(tex, st, λ), i.e. with exactly this λ.",
        )
    )
