"""Exercise kind ``bilinear``: the GL_LINEAR value of a small texture at (s, t) under a wrap mode
(docs/conventions.md §5 and §7; OpenGL 4.6 §8.14.2 "Coordinate Wrapping and Texel Selection").

A W×H texture of grey values (integers 0 … 255) is sampled with GL_LINEAR (magnification, level 0
only) at the texture coordinates (s, t), under one wrap mode for both axes. With τ[i, j] the
texel in column i (from s) and row j (from t, row 0 at t = 0)::

    u = s·W − ½,  i0 = wrap(⌊u⌋),  i1 = wrap(⌊u⌋ + 1),  α = u − ⌊u⌋
    v = t·H − ½,  j0 = wrap(⌊v⌋),  j1 = wrap(⌊v⌋ + 1),  β = v − ⌊v⌋
    τ = (1−α)(1−β)·τ[i0,j0] + α(1−β)·τ[i1,j0] + (1−α)β·τ[i0,j1] + αβ·τ[i1,j1]

The wrap mode acts on the texel indices (OpenGL's index-space form, for every mode); under
GL_CLAMP_TO_BORDER an index outside the texture is the border colour. Everything is exact
(:mod:`cgtutor.math.filtering`).

Parameters (JSON/TOML form, as :meth:`BilinearKind.validate` returns them)::

    texture = [[10, 200], [90, 40]]   # H rows of W values, row 0 at t = 0; 1..16 a side:
                                      # grey values 0..255, or any exact numbers (float)
    s = "1.05"                         # exact (decimals are read as written)
    t = "-0.3"
    wrap = "GL_REPEAT"                 # one of the four modes of the slides (both axes)
    border = 0                         # the border colour (GL_CLAMP_TO_BORDER; default 0),
                                       # any number
    tolerance = { places = 2 }         # optional (default: 2 decimal places)

The answer: ``i0 i1; j0 j1; α β; τ`` (``3 0; 1 2; 0,70 0,30; 123,45``); a texel index that is
the border colour is written ``Rand`` / ``border`` (or ``-1``). Parts: the s indices, the t
indices, α, β, τ; a τ computed correctly from the student's own indices and weights earns its
credit (:meth:`BilinearKind.follow_through`).

Mirrored repeat: the key follows OpenGL's index-space form (u from the unwrapped s). Where ⌊s⌋
is odd, the coordinate-space form (mirror s first) swaps i0 and i1 and gives 1 − α; the value is
the same. Generated exercises keep ⌊s⌋ and ⌊t⌋ even, where the two forms agree.
"""

from __future__ import annotations

import math
import random
import re
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Answer, Tolerance, fraction_text
from cgtutor.errors import AnswerFormatError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Misconception, Number, Step, TutorStep, step_mistakes, tr
from cgtutor.kinds.text import index_text, num, paren
from cgtutor.kinds.texturing._filtering import (
    MAX_FLOAT_VALUE,
    float32_text,
    gpu_step,
    is_8bit,
    model_note,
    teaches,
    texture_rows,
)
from cgtutor.kinds.texturing._filtering import given_values as _steps_given
from cgtutor.kinds.texturing._filtering import texture_figure as _texture_figure
from cgtutor.math import filtering as flt
from cgtutor.math.texture import BORDER, Wrap, wrap_coord_exact, wrap_index_exact

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison

FIELDS = ("texture", "s", "t", "wrap", "border", "tolerance")
MIN_SIZE, MAX_SIZE = 1, 16
VALUE_MIN, VALUE_MAX = 0, 255
#: |s|, |t| allowed in sheets.
MAX_COORD = 100
MODES = (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE, Wrap.CLAMP_TO_BORDER)
MIRRORED = Wrap.MIRRORED_REPEAT
DEFAULT_TOLERANCE = Tolerance.places(2)
INDEX_TOLERANCE = Tolerance.absolute(0)

#: Generated sizes (W, H), coordinates in twentieths (s = m/20: with W, H ∈ {2, 4} the weights
#: are tenths, so τ has at most two decimals and the 2-place key is exact), border colours.
GEN_SIZES = ((2, 2), (4, 4), (4, 4), (4, 2), (2, 4))
GEN_TWENTIETHS = (-30, 50)
GEN_BORDERS = (0, 0, 255, 128)
MAX_TRIES = 400
#: Mistakes every generated variant tells apart from the key and from each other.
REQUIRED_COMMON = frozenset(
    {"corner-weights", "weights-swapped", "nearest-not-linear", "weights-reversed"}
)
REQUIRED_EXTRA = {
    Wrap.REPEAT: "wrap-coordinate",
    Wrap.MIRRORED_REPEAT: "repeat-for-mirrored",
    Wrap.CLAMP_TO_EDGE: "wrap-coordinate",
    Wrap.CLAMP_TO_BORDER: "border-as-edge",
}

LABELS = ("i0", "i1", "j0", "j1", "α", "β", "τ")
ROWS = (2, 2, 2, 1)
PARTS = ((0, 1), (2, 3), (4,), (5,), (6,))
#: The texel indices i0 i1 j0 j1 as whole numbers (the border as a word), α β τ as numbers.
INDEX_FORMATS = ("index",) * 4

_BORDER_RE = re.compile(r"(?<![\w.])(?:border|rand|b|r)(?![\w.])", re.IGNORECASE)


# --------------------------------------------------------------------------------------------
# the mathematics and the mistakes
# --------------------------------------------------------------------------------------------


def _values_word(p: _P, lang: str) -> str:
    """'grey values' for an 8-bit texture (whole numbers 0..255), else 'values'."""
    grey = all(v.denominator == 1 and 0 <= v <= 255 for row in p.grid for v in row)
    return tr(lang, de="Grauwerte" if grey else "Werte", en="grey values" if grey else "values")


class _P:
    """The parameters, read once."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.grid = tuple(tuple(schema.exact(v) for v in row) for row in params["texture"])
        self.h, self.w = len(self.grid), len(self.grid[0])
        self.s = schema.exact(params["s"])
        self.t = schema.exact(params["t"])
        self.mode = Wrap(params["wrap"])
        self.border = schema.exact(params.get("border", 0))


def _axis(u: Fraction, n: int, mode: Wrap) -> tuple[int, int, Fraction]:
    f = math.floor(u)
    return wrap_index_exact(f, n, mode), wrap_index_exact(f + 1, n, mode), u - f


def _blend(p: _P, idx: Sequence[int], a: Fraction, b: Fraction) -> Fraction:
    i0, i1, j0, j1 = idx
    return flt.blend_exact(p.grid, i0, i1, j0, j1, a, b, p.border)


def _valid_indices(p: _P, idx: Sequence[Fraction]) -> bool:
    if any(Fraction(v).denominator != 1 for v in idx):
        return False
    ok_i = all(0 <= v < p.w or (v == BORDER and p.mode is Wrap.CLAMP_TO_BORDER) for v in idx[:2])
    ok_j = all(0 <= v < p.h or (v == BORDER and p.mode is Wrap.CLAMP_TO_BORDER) for v in idx[2:])
    return ok_i and ok_j


def _coord_wrapped(x: Fraction, n: int, mode: Wrap) -> Fraction:
    """The 'wrap-coordinate' mistake's coordinate: the wrap mode applied to s itself (repeat:
    s − ⌊s⌋; mirrored: mirrored into [0, 1]; clamp to edge: clamped to [0, 1])."""
    if mode is Wrap.CLAMP_TO_EDGE:
        return min(max(x, Fraction(0)), Fraction(1))
    return wrap_coord_exact(x, mode, n)


def _wrap_coordinate_axis(x: Fraction, n: int, mode: Wrap) -> tuple[Fraction, int, int, Fraction]:
    """Wrapped s, then u = s'·n − ½ and ⌊u⌋, ⌊u⌋ + 1 kept inside the texture (clamped)."""
    u = _coord_wrapped(x, n, mode) * n - Fraction(1, 2)
    f = math.floor(u)
    return u, min(max(f, 0), n - 1), min(max(f + 1, 0), n - 1), u - f


def _nearest_value(p: _P, idx: Sequence[int], a: Fraction, b: Fraction) -> Fraction:
    """GL_NEAREST's texel from the LINEAR pair: ⌊s·w⌋ = ⌊u + ½⌋ is i1 when α ≥ ½, else i0."""
    i = idx[1] if a >= Fraction(1, 2) else idx[0]
    j = idx[3] if b >= Fraction(1, 2) else idx[2]
    return flt.texel_exact(p.grid, i, j, p.border)


def _key(p: _P) -> tuple[Fraction, ...]:
    r = flt.bilinear_exact(p.grid, p.s, p.t, p.mode, border=p.border)
    return tuple(Fraction(v) for v in (r.i0, r.i1, r.j0, r.j1, r.alpha, r.beta, r.value))


def _uv(p: _P) -> tuple[Fraction, Fraction]:
    return p.s * p.w - Fraction(1, 2), p.t * p.h - Fraction(1, 2)


def _raw_mistakes(p: _P) -> list[tuple[str, tuple[Fraction, ...]]]:
    key = _key(p)
    idx = tuple(int(v) for v in key[:4])
    a, b = key[4], key[5]
    out: list[tuple[str, tuple[Fraction, ...]]] = []
    # corner-weights: u = s·w (no −½)
    ci0, ci1, ca = _axis(p.s * p.w, p.w, p.mode)
    cj0, cj1, cb = _axis(p.t * p.h, p.h, p.mode)
    cidx = (ci0, ci1, cj0, cj1)
    out.append(("corner-weights", (*map(Fraction, cidx), ca, cb, _blend(p, cidx, ca, cb))))
    # weights-swapped: α taken along t, β along s
    out.append(("weights-swapped", (*key[:4], b, a, _blend(p, idx, b, a))))
    # the wrap mode applied to the coordinate, or the border treated as the edge
    if p.mode is Wrap.CLAMP_TO_BORDER:
        eidx = tuple(
            wrap_index_exact(math.floor(u) + k, n, Wrap.CLAMP_TO_EDGE)
            for u, n in zip(_uv(p), (p.w, p.h), strict=True)
            for k in (0, 1)
        )
        out.append(("border-as-edge", (*map(Fraction, eidx), a, b, _blend(p, eidx, a, b))))
    else:
        _, wi0, wi1, wa = _wrap_coordinate_axis(p.s, p.w, p.mode)
        _, wj0, wj1, wb = _wrap_coordinate_axis(p.t, p.h, p.mode)
        widx = (wi0, wi1, wj0, wj1)
        out.append(("wrap-coordinate", (*map(Fraction, widx), wa, wb, _blend(p, widx, wa, wb))))
    if p.mode is MIRRORED:
        ri0, ri1, _ = _axis(_uv(p)[0], p.w, Wrap.REPEAT)
        rj0, rj1, _ = _axis(_uv(p)[1], p.h, Wrap.REPEAT)
        ridx = (ri0, ri1, rj0, rj1)
        out.append(("repeat-for-mirrored", (*map(Fraction, ridx), a, b, _blend(p, ridx, a, b))))
    # GL_NEAREST's texel instead of the blend
    out.append(("nearest-not-linear", (*key[:6], _nearest_value(p, idx, a, b))))
    # the weights on the wrong texels: (1 − α) for i1
    out.append(("weights-reversed", (*key[:6], _blend(p, idx, 1 - a, 1 - b))))
    return out


def _finer_mistakes(p: _P) -> list[Misconception]:
    """The mistakes named after :func:`_raw_mistakes` (:func:`add_distinct`): the texture's
    rows read from the printed table's top, the four texels averaged, GL_REPEAT clamped, the
    border colour taken as 0, ⌊u⌋ of a negative u truncated toward zero."""
    key = _key(p)
    idx = tuple(int(v) for v in key[:4])
    a, b = key[4], key[5]
    out: list[Misconception] = []
    if p.h > 1:
        flipped = _P.__new__(_P)
        flipped.__dict__.update(vars(p))
        flipped.grid = tuple(reversed(p.grid))
        out.append(Misconception("rows-from-top", (*key[:6], _blend(flipped, idx, a, b))))
    half = Fraction(1, 2)
    out.append(Misconception("plain-average", (*key[:6], _blend(p, idx, half, half))))
    if p.mode is Wrap.REPEAT:
        cidx = tuple(
            wrap_index_exact(math.floor(u) + k, n, Wrap.CLAMP_TO_EDGE)
            for u, n in zip(_uv(p), (p.w, p.h), strict=True)
            for k in (0, 1)
        )
        out.append(
            Misconception("clamp-for-repeat", (*map(Fraction, cidx), a, b, _blend(p, cidx, a, b)))
        )
    if p.mode is Wrap.CLAMP_TO_BORDER and p.border != 0:
        black = _P.__new__(_P)
        black.__dict__.update(vars(p))
        black.border = Fraction(0)
        out.append(Misconception("border-as-zero", (*key[:6], _blend(black, idx, a, b))))
    u, v = _uv(p)
    if u < 0 or v < 0:
        tr_axes = []
        for x, n in ((u, p.w), (v, p.h)):
            f = math.trunc(x)
            tr_axes.append((wrap_index_exact(f, n, p.mode), wrap_index_exact(f + 1, n, p.mode),
                            abs(x - f)))  # fmt: skip
        (ti0, ti1, ta), (tj0, tj1, tb) = tr_axes
        tidx = (ti0, ti1, tj0, tj1)
        out.append(
            Misconception(
                "negative-truncated", (*map(Fraction, tidx), ta, tb, _blend(p, tidx, ta, tb))
            )
        )
    return out


class BilinearKind(kb.Kind):
    """GL_LINEAR on one level: the four texels, their weights and the value."""

    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    # -- generate / validate ------------------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        """A variant whose 2×2 footprint straddles an edge of the texture on at least one axis,
        with a coordinate outside [0, 1] (where the wrap modes differ); weights in tenths other
        than 0 and ½; mirrored repeat only where ⌊s⌋, ⌊t⌋ are even."""
        mode = rng.choice(MODES)
        params: dict[str, Any] = {}
        for _ in range(MAX_TRIES):
            w, h = rng.choice(GEN_SIZES)
            ms, mt = (rng.randint(*GEN_TWENTIETHS) for _ in range(2))
            s, t = Fraction(ms, 20), Fraction(mt, 20)
            if mode is MIRRORED and (math.floor(s) % 2 or math.floor(t) % 2):
                continue
            if not (s < 0 or s > 1 or t < 0 or t > 1):
                continue
            us, vt = s * w - Fraction(1, 2), t * h - Fraction(1, 2)
            if {us - math.floor(us), vt - math.floor(vt)} & {Fraction(0), Fraction(1, 2)}:
                continue
            if not (math.floor(us) % w == w - 1 or math.floor(vt) % h == h - 1):
                continue
            texture = [[rng.randint(VALUE_MIN, VALUE_MAX) for _ in range(w)] for _ in range(h)]
            params = {
                "texture": texture,
                "s": schema.to_json_number(s),
                "t": schema.to_json_number(t),
                "wrap": str(mode),
            }
            if mode is Wrap.CLAMP_TO_BORDER:
                params["border"] = rng.choice(GEN_BORDERS)
            if teaches(self, params, REQUIRED_COMMON | {REQUIRED_EXTRA[mode]}):
                return params
        return params  # pragma: no cover - 400 rejections in a row do not happen

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        ex = exercise
        schema.no_unknown(params, FIELDS, exercise=ex)
        texture = texture_rows(schema.require(params, "texture", exercise=ex), ex, MAX_SIZE,
                               float_limit=MAX_FLOAT_VALUE)  # fmt: skip
        coords = {
            name: schema.number(
                schema.require(params, name, exercise=ex), exercise=ex, field=name,
                minimum=-MAX_COORD, maximum=MAX_COORD,
            )
            for name in ("s", "t")
        }  # fmt: skip
        mode = _mode(params.get("wrap", str(Wrap.REPEAT)), ex)
        out: dict[str, Any] = {
            "texture": texture,
            "s": schema.to_json_number(coords["s"]),
            "t": schema.to_json_number(coords["t"]),
            "wrap": str(mode),
        }
        if "border" in params or mode is Wrap.CLAMP_TO_BORDER:
            out["border"] = schema.to_json_number(schema.number(
                params.get("border", 0), exercise=ex, field="border",
                minimum=-MAX_FLOAT_VALUE, maximum=MAX_FLOAT_VALUE,
            ))  # fmt: skip
        if "tolerance" in params:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=ex)
        return out

    # -- key and mistakes ---------------------------------------------------------------
    def _expected(self, params: Mapping[str, Any], values: Sequence[Number]) -> Expected:
        return Expected(
            values=tuple(values),
            labels=LABELS,
            tolerance=schema.tolerance_of(params, DEFAULT_TOLERANCE),
            rows=ROWS,
            parts=PARTS,
            formats=INDEX_FORMATS,
        )

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        p = _P(params)
        exp = self._expected(params, _key(p))
        wrong = kb.keep_distinct(exp, [Misconception(c, v) for c, v in _raw_mistakes(p)])
        return exp, tuple(kb.add_distinct(exp, wrong, _finer_mistakes(p)))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        return self._expected(params, _key(_P(params)))

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (:func:`_finer_mistakes`) may coincide with them. The key
        alone is needed (:meth:`key`): a drawn variant is mostly rejected here."""
        exp = self.key(params)
        return kb.keep_distinct(exp, [Misconception(c, v) for c, v in _raw_mistakes(_P(params))])

    #: follow_through gives values for every answer of the key's length
    FOLLOWS = True

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[Number | None] | None:
        """τ from the student's own indices and weights (where the indices name texels)."""
        if len(given) != len(LABELS):
            return None
        p = _P(params)
        out: list[Number | None] = [None] * len(LABELS)
        if _valid_indices(p, given[:4]):
            out[6] = _blend(p, [int(v) for v in given[:4]], given[4], given[5])
        return out

    def read_answer(
        self, params: Mapping[str, Any], text: str, exp: Expected, lang: str | None
    ) -> Answer:
        """The answer grammar, with the words ``Rand``/``border`` (``b``, ``r``) read as the
        border colour's index −1."""
        return kb.parse_with_words(text, exp, lang, _BORDER_RE, "(-1)")

    # -- steps ----------------------------------------------------------------------------
    def steps(
        self, params: Mapping[str, Any], given: kb.Given | None = None
    ) -> tuple[TutorStep, ...]:
        p = _P(params)
        tol = schema.tolerance_of(params, DEFAULT_TOLERANCE)
        key = _key(p)
        u_key = _uv(p)
        uv = _steps_given(given, "uv", 2) or u_key
        # uv
        exp_uv = Expected(values=u_key, labels=("u", "v"), tolerance=tol)
        raw_uv: list[tuple[str, Sequence[Number]]] = [("corner-weights", (p.s * p.w, p.t * p.h))]
        if p.mode is not Wrap.CLAMP_TO_BORDER:
            raw_uv.append(("wrap-coordinate", (
                _coord_wrapped(p.s, p.w, p.mode) * p.w - Fraction(1, 2),
                _coord_wrapped(p.t, p.h, p.mode) * p.h - Fraction(1, 2),
            )))  # fmt: skip
        st_uv = TutorStep(
            name="uv", title_de="u = s·W − ½ und v = t·H − ½",
            title_en="u = s·W − ½ and v = t·H − ½", expected=exp_uv, key=u_key,
            mistakes=step_mistakes(exp_uv, u_key, raw_uv),
        )  # fmt: skip
        # ij
        ia = _axis(uv[0], p.w, p.mode)
        ja = _axis(uv[1], p.h, p.mode)
        ij_exp = tuple(Fraction(v) for v in (ia[0], ia[1], ja[0], ja[1]))
        ij_key = key[:4]
        exp_ij = Expected(
            values=ij_exp, labels=LABELS[:4], tolerance=INDEX_TOLERANCE, rows=(2, 2),
            integer=True, formats=INDEX_FORMATS,
        )  # fmt: skip
        raw_ij: list[tuple[str, Sequence[Number]]] = []
        if p.mode is Wrap.CLAMP_TO_BORDER:
            e = [wrap_index_exact(math.floor(x) + k, n, Wrap.CLAMP_TO_EDGE)
                 for x, n in zip(uv, (p.w, p.h), strict=True) for k in (0, 1)]  # fmt: skip
            raw_ij.append(("border-as-edge", tuple(map(Fraction, e))))
        else:
            wi = _wrap_coordinate_axis((uv[0] + Fraction(1, 2)) / p.w, p.w, p.mode)
            wj = _wrap_coordinate_axis((uv[1] + Fraction(1, 2)) / p.h, p.h, p.mode)
            raw_ij.append(("wrap-coordinate", tuple(map(Fraction, (*wi[1:3], *wj[1:3])))))
        if p.mode is MIRRORED:
            r = [wrap_index_exact(math.floor(x) + k, n, Wrap.REPEAT)
                 for x, n in zip(uv, (p.w, p.h), strict=True) for k in (0, 1)]  # fmt: skip
            raw_ij.append(("repeat-for-mirrored", tuple(map(Fraction, r))))
        st_ij = TutorStep(
            name="ij", title_de="Die vier Texel: i0, i1 (Spalten) und j0, j1 (Zeilen) nach dem "
            "Wrap-Modus", title_en="The four texels: i0, i1 (columns) and j0, j1 (rows) after "
            "the wrap mode", expected=exp_ij, key=ij_key,
            mistakes=step_mistakes(exp_ij, ij_key, raw_ij), after=("uv",),
        )  # fmt: skip
        # ab
        ab_exp = (ia[2], ja[2])
        ab_key = key[4:6]
        exp_ab = Expected(values=ab_exp, labels=("α", "β"), tolerance=tol)
        raw_ab: list[tuple[str, Sequence[Number]]] = [
            ("weights-swapped", (ab_exp[1], ab_exp[0])),
            ("corner-weights", tuple(x + Fraction(1, 2) - math.floor(x + Fraction(1, 2))
                                     for x in uv)),
            ("weights-reversed", (1 - ab_exp[0], 1 - ab_exp[1])),
        ]  # fmt: skip
        st_ab = TutorStep(
            name="ab", title_de="Die Gewichte α und β", title_en="The weights α and β",
            expected=exp_ab, key=ab_key, mistakes=step_mistakes(exp_ab, ab_key, raw_ab),
            after=("uv",),
        )  # fmt: skip
        # tau
        gij = _steps_given(given, "ij", 4)
        idx = gij if gij is not None and _valid_indices(p, gij) else ij_exp
        iidx = [int(v) for v in idx]
        gab = _steps_given(given, "ab", 2) or ab_exp
        tau_exp = (_blend(p, iidx, gab[0], gab[1]),)
        tau_key = key[6:]
        exp_tau = Expected(values=tau_exp, labels=("τ",), tolerance=tol)
        raw_tau: list[tuple[str, Sequence[Number]]] = [
            ("nearest-not-linear", (_nearest_value(p, iidx, gab[0], gab[1]),)),
            ("weights-reversed", (_blend(p, iidx, 1 - gab[0], 1 - gab[1]),)),
        ]
        st_tau = TutorStep(
            name="tau", title_de="Der Wert τ: die vier Texel gewichtet gemischt",
            title_en="The value τ: the four texels blended by their weights",
            expected=exp_tau, key=tau_key, mistakes=step_mistakes(exp_tau, tau_key, raw_tau),
            after=("ij", "ab"),
        )  # fmt: skip
        # answer
        gtau = _steps_given(given, "tau", 1)
        whole = (*idx, *gab, *(gtau or tau_exp))
        exp_all = self._expected(params, whole)
        raw_all = [(m.code, m.values) for m in self.misconceptions(params)]
        st_all = TutorStep(
            name="answer", title_de="Gesamtergebnis", title_en="The whole answer",
            expected=exp_all, key=key, mistakes=step_mistakes(exp_all, key, raw_all),
            after=("ij", "ab", "tau"),
        )  # fmt: skip
        return (st_uv, st_ij, st_ab, st_tau, st_all)

    # -- texts ----------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        p = _P(params)
        exp = self.key(params)
        mode = str(p.mode)
        border = ""
        if p.mode is Wrap.CLAMP_TO_BORDER:
            border = tr(
                lang,
                de=f" Die Randfarbe (GL_TEXTURE_BORDER_COLOR) ist {num(p.border, lang)}.",
                en=f" The border colour (GL_TEXTURE_BORDER_COLOR) is {num(p.border, lang)}.",
            )
        if p.mode is Wrap.MIRRORED_REPEAT:
            # the index form is asked (OpenGL 4.6 §8.14.2): said, since mirroring s itself
            # first gives other texels where ⌊s⌋ is odd
            border = tr(
                lang,
                de=" Der Wrap-Modus wirkt wie in OpenGL auf die Texelindizes: erst u = s·W − ½, "
                "i0 = ⌊u⌋, i1 = i0 + 1, dann werden i0 und i1 gespiegelt (nicht s vor dem "
                "Filtern); ebenso in t.",
                en=" As in OpenGL the wrap mode acts on the texel indices: first u = s·W − ½, "
                "i0 = ⌊u⌋, i1 = i0 + 1, then i0 and i1 are mirrored (not s before filtering); "
                "likewise in t.",
            )
        text = tr(
            lang,
            de=f"Eine Textur mit {p.w} × {p.h} Texeln ({_values_word(p, 'de')}, Tabelle) wird mit "
            "GL_LINEAR "
            f"(Vergrößerung, nur Stufe 0) an der Stelle (s; t) = ({num(p.s, lang)}; "
            f"{num(p.t, lang)}) gelesen, Wrap-Modus (Texturüberlauf) {mode} in s und t.{border} "
            "τ[i, j] ist das "
            "Texel in Spalte i (aus s) und Zeile j (aus t). "
            f"{kb.rows_convention('de')} Geben Sie "
            "die vier beteiligten Texel an, also die Spalten i0, i1 und die Zeilen j0, j1 nach "
            "Anwendung des Wrap-Modus, die Gewichte α (von i1) und β (von j1) und den gefilterten "
            "Wert τ.",
            en=f"A texture of {p.w} × {p.h} texels ({_values_word(p, 'en')}, table) is read with "
            "GL_LINEAR "
            f"(magnification, level 0 only) at (s, t) = ({num(p.s, lang)}, {num(p.t, lang)}), "
            f"wrap mode {mode} in s and t.{border} τ[i, j] is the texel in column i (from s) "
            f"and row j (from t). {kb.rows_convention('en')} Give the four texels involved, "
            "i.e. the "
            "columns i0, i1 and the rows j0, j1 after the wrap mode, the weights α (of i1) and "
            "β (of j1), and the filtered value τ.",
        )
        fig = _texture_figure(p.grid, lang, tr(lang, de="Die Textur τ[i, j]",
                                                en="The texture τ[i, j]"))  # fmt: skip
        example = exp.text_for([3, 0, BORDER, 0, Fraction(7, 10), Fraction(3, 10),
                                Fraction(12345, 100)], lang)  # fmt: skip
        fmt = tr(
            lang,
            de="Antwort: i0 i1; j0 j1; α β; τ (Gruppen durch „;“ getrennt), Indizes als ganze "
            f"Zahlen, für die Randfarbe „Rand“, Gewichte und τ {exp.tolerance.describe('de')}, "
            f"z. B. {example}",
            en="Answer: i0 i1; j0 j1; α β; τ (groups separated by ';'), indices as whole "
            f"numbers, 'border' for the border colour, weights and τ "
            f"{exp.tolerance.describe('en')}, e.g. {example}",
        )
        return kb.Statement(text=text, figures=(fig,), answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> kb.Solution:
        p = _P(params)
        exp = self.expected(params)
        places = exp.tolerance.canonical_places()
        i0, i1, j0, j1, a, b, value = exp.values
        u, v = _uv(p)
        idx = [int(x) for x in (i0, i1, j0, j1)]
        steps = [
            Step(
                title=tr(lang, de="Texelkoordinaten u, v", en="Texel coordinates u, v"),
                formula="u = s·W − ½, v = t·H − ½",
                formula_tex=r"u = s\,W - \tfrac12,\ v = t\,H - \tfrac12",
                substitution=f"{paren(p.s, lang)}·{p.w} − ½; {paren(p.t, lang)}·{p.h} − ½",
                exact=f"u = {num(u, lang)}{tr(lang, de='; ', en=', ')}v = {num(v, lang)}",
                note=tr(
                    lang,
                    de="Das −½ verschiebt die Koordinate auf die Texelmitten: Texel i hat seine "
                    "Mitte bei "
                    "u = i (OpenGL 4.6 §8.14.2).",
                    en="The −½ moves to the texel centres: texel i has its centre at u = i "
                    "(OpenGL 4.6 §8.14.2).",
                ),
            ),
            Step(
                title=tr(
                    lang,
                    de="Die vier Texel (Wrap-Modus auf die Indizes)",
                    en="The four texels (wrap mode on the indices)",
                ),  # fmt: skip
                formula="i0 = wrap(⌊u⌋), i1 = wrap(⌊u⌋ + 1), j0 = wrap(⌊v⌋), j1 = wrap(⌊v⌋ + 1)",
                formula_tex=r"i_0 = \mathrm{wrap}(\lfloor u\rfloor),\ "
                r"i_1 = \mathrm{wrap}(\lfloor u\rfloor + 1)",
                substitution=f"⌊u⌋ = {math.floor(u)}, ⌊v⌋ = {math.floor(v)}; {p.mode}",
                exact=f"i0 = {index_text(idx[0], lang)}, i1 = {index_text(idx[1], lang)}, "
                f"j0 = {index_text(idx[2], lang)}, j1 = {index_text(idx[3], lang)}",
                note=_wrap_note(p.mode, lang),
            ),
            Step(
                title=tr(lang, de="Gewichte", en="Weights"),
                formula="α = u − ⌊u⌋, β = v − ⌊v⌋",
                formula_tex=r"\alpha = u - \lfloor u\rfloor,\ \beta = v - \lfloor v\rfloor",
                substitution=f"{num(u, lang)} − {paren(Fraction(math.floor(u)), lang)}; "
                f"{num(v, lang)} − {paren(Fraction(math.floor(v)), lang)}",
                exact=f"α = {num(a, lang)}{tr(lang, de='; ', en=', ')}β = {num(b, lang)}",
                note=tr(
                    lang,
                    de="α gehört zu i1 (und 1 − α zu i0), β zu j1.",
                    en="α belongs to i1 (and 1 − α to i0), β to j1.",
                ),  # fmt: skip
            ),
            Step(
                title=tr(lang, de="Bilineare Mischung", en="Bilinear blend"),
                formula="τ = (1−α)(1−β)·τ[i0,j0] + α(1−β)·τ[i1,j0] + (1−α)β·τ[i0,j1] + αβ·τ[i1,j1]",
                formula_tex=r"\tau = (1-\alpha)(1-\beta)\tau_{i_0j_0} + \alpha(1-\beta)"
                r"\tau_{i_1j_0} + (1-\alpha)\beta\tau_{i_0j_1} + \alpha\beta\tau_{i_1j_1}",
                substitution=_blend_text(p, idx, Fraction(a), Fraction(b), lang),
                exact=fraction_text(Fraction(value)),
                decimal=num(value, lang, places),
            ),
        ]
        conv = tr(
            lang,
            de="OpenGL 4.6 §8.14.2: Der Wrap-Modus wirkt auf die Texelindizes (Indexraum-Form); "
            "bei GL_CLAMP_TO_BORDER liefert ein Index außerhalb die Randfarbe. Mesa rechnet "
            "dasselbe in float32.",
            en="OpenGL 4.6 §8.14.2: the wrap mode acts on the texel indices (index-space "
            "form); under GL_CLAMP_TO_BORDER an index outside gives the border colour. Mesa "
            "computes the same in float32.",
        )
        if p.mode is MIRRORED and (math.floor(p.s) % 2 or math.floor(p.t) % 2):
            conv += " " + tr(
                lang,
                de="Hier ist ⌊s⌋ oder ⌊t⌋ ungerade: Spiegelt man zuerst s (Koordinatenraum-Regel), "
                "sind i0 und i1 vertauscht und α wird zu 1 − α; der Wert τ bleibt gleich.",
                en="Here ⌊s⌋ or ⌊t⌋ is odd: mirroring s first (coordinate space) swaps i0 and "
                "i1 and gives 1 − α, but the same value τ.",
            )
        steps.append(Step(title=tr(lang, de="Konvention", en="Convention"), note=conv))
        exact_vals = [index_text(k, lang) for k in idx] + [
            fraction_text(Fraction(x)) for x in (a, b, value)
        ]
        exact_text = "; ".join(
            [" ".join(exact_vals[0:2]), " ".join(exact_vals[2:4]), " ".join(exact_vals[4:6]),
             exact_vals[6]]
        )  # fmt: skip
        shown = _gpu_step(p, Fraction(value), lang)
        if shown is not None:
            steps.append(shown)
        return kb.Solution(
            steps=tuple(steps),
            answer_exact=exact_text,
            answer_decimal=exp.text_for(exp.values, lang),
            conventions=(conv,),
        )


def _gpu_models(p: _P) -> tuple[Any, float | None, bool]:
    """What Mesa llvmpipe shows (cgtutor.math.gpu): the R32F value, the R8 value (for an
    8-bit texture, else None) and whether R8 takes the fixed-point path."""
    from cgtutor.math import gpu

    grid = [[float(v) for v in row] for row in p.grid]
    s, t, b = float(p.s), float(p.t), float(p.border)
    r32f = gpu.linear_float32(grid, s, t, p.mode, p.mode, b)
    if not is_8bit(p.grid, p.border):
        return r32f, None, False
    r8 = gpu.linear_unorm8(grid, s, t, p.mode, p.mode, int(p.border))
    return r32f, r8, gpu.fixed_point_path(p.mode, p.mode)


def _gpu_step(p: _P, key: Fraction, lang: str) -> Step | None:
    r32f, r8, fixed = _gpu_models(p)
    return gpu_step(key, r32f, r8, fixed, lang)


#: The key against the driver on an R8 texture: llvmpipe's 8-bit fixed point (weights in
#: 1/256, the result rounded to 8 bits) is up to 1.5 units off (tests/test_gl_filtering.py).
GL_U8_TOLERANCE = 2.5


def _wrap_note(mode: Wrap, lang: str) -> str:
    notes = {
        Wrap.REPEAT: ("GL_REPEAT: Index modulo Breite, −1 wird zum letzten Texel.",
                      "GL_REPEAT: index modulo the width, −1 becomes the last texel."),
        Wrap.MIRRORED_REPEAT: ("GL_MIRRORED_REPEAT: Jede zweite Kopie ist gespiegelt, −1 wird "
                               "zu 0.",
                               "GL_MIRRORED_REPEAT: every second copy mirrored, −1 becomes 0."),
        Wrap.CLAMP_TO_EDGE: ("GL_CLAMP_TO_EDGE: Indizes auf 0 … W − 1 begrenzt.",
                             "GL_CLAMP_TO_EDGE: indices clamped to 0 … W − 1."),
        Wrap.CLAMP_TO_BORDER: ("GL_CLAMP_TO_BORDER: Ein Index außerhalb liefert die Randfarbe.",
                               "GL_CLAMP_TO_BORDER: an index outside gives the border colour."),
    }  # fmt: skip
    de, en = notes.get(mode, ("", ""))
    return tr(lang, de=de, en=en)


def _blend_text(p: _P, idx: Sequence[int], a: Fraction, b: Fraction, lang: str) -> str:
    i0, i1, j0, j1 = idx
    t = lambda i, j: num(flt.texel_exact(p.grid, i, j, p.border), lang)  # noqa: E731
    na, nb = num(1 - a, lang), num(1 - b, lang)
    sa, sb = num(a, lang), num(b, lang)
    return (
        f"{na}·{nb}·{t(i0, j0)} + {sa}·{nb}·{t(i1, j0)} + {na}·{sb}·{t(i0, j1)} "
        f"+ {sa}·{sb}·{t(i1, j1)}"
    )


def _mode(value: Any, ex: str | None) -> Wrap:
    try:
        mode = Wrap.parse(value)
    except AnswerFormatError as e:
        raise SheetError(str(e), exercise=ex, field="wrap", message_de=e.message_de) from None
    if mode not in MODES:
        raise SheetError(
            "use one of " + ", ".join(str(m) for m in MODES),
            exercise=ex,
            field="wrap",
            message_de="erwartet wird einer der Werte " + ", ".join(str(m) for m in MODES),
        )
    return mode


KIND = BilinearKind(
    name="bilinear",
    title_de="Bilineare Filterung (GL_LINEAR) mit Wrap-Modus",
    title_en="Bilinear filtering (GL_LINEAR) with a wrap mode",
    messages={
        "corner-weights": (
            "Die Gewichte wurden von der Texelecke aus gemessen: GL_LINEAR rechnet von den "
            "Texelmitten aus, also mit u = s·W − ½ (und v = t·H − ½).",
            "The weights were measured from the texel corner: GL_LINEAR works from the texel "
            "centres, i.e. with u = s·W − ½ (and v = t·H − ½).",
        ),
        "weights-swapped": (
            "α und β sind vertauscht: α kommt aus s und gewichtet die Spalten i0, i1; β kommt "
            "aus t und gewichtet die Zeilen j0, j1.",
            "α and β are swapped: α comes from s and weights the columns i0, i1; β comes from "
            "t and weights the rows j0, j1.",
        ),
        "wrap-coordinate": (
            "Der Wrap-Modus wurde auf die Koordinate s angewandt und die Indizes dann nur in "
            "die Textur geschoben: Er wird auf jeden der beiden Texelindizes ⌊u⌋ und ⌊u⌋ + 1 "
            "(nach u = s·W − ½) einzeln angewandt.",
            "The wrap mode was applied to the coordinate s, and the indices then just pushed "
            "into the texture: it applies to the two texel indices ⌊u⌋ and ⌊u⌋ + 1 (after "
            "u = s·W − ½), each on its own.",
        ),
        "border-as-edge": (
            "GL_CLAMP_TO_BORDER wurde wie GL_CLAMP_TO_EDGE behandelt: ein Texelindex außerhalb "
            "der Textur liefert die Randfarbe, nicht das Randtexel.",
            "GL_CLAMP_TO_BORDER was treated like GL_CLAMP_TO_EDGE: a texel index outside the "
            "texture gives the border colour, not the edge texel.",
        ),
        "repeat-for-mirrored": (
            "Bei GL_MIRRORED_REPEAT wurde wie bei GL_REPEAT periodisch wiederholt: Jede zweite "
            "Kopie der "
            "Textur ist gespiegelt, der Nachbar über die Kante ist also das gespiegelte Texel.",
            "GL_MIRRORED_REPEAT was wrapped like GL_REPEAT: every second copy of the texture is "
            "mirrored, so the neighbour across the edge is the mirrored texel.",
        ),
        "nearest-not-linear": (
            "Das ist der Wert von GL_NEAREST (das nächste Texel allein): GL_LINEAR mischt die "
            "vier Texel mit den Gewichten.",
            "That is the value of GL_NEAREST (the nearest texel alone): GL_LINEAR blends the "
            "four texels by their weights.",
        ),
        "weights-reversed": (
            "Die Gewichte sind den falschen Texeln zugeordnet: α gehört zu i1 (je größer α, "
            "desto näher liegt u an i1), 1 − α zu i0; ebenso β zu j1.",
            "The weights sit on the wrong texels: α belongs to i1 (the texel u approaches as α "
            "grows), 1 − α to i0; likewise β to j1.",
        ),
        "rows-from-top": (
            "Die Zeilen der Textur wurden von oben gezählt: In der Tabelle steht Zeile j = 0 "
            "unten (bei t = 0), die oberste Zeile ist j = H − 1.",
            "The texture's rows were counted from the top: in the table row j = 0 is at the "
            "bottom (at t = 0), the top row is j = H − 1.",
        ),
        "plain-average": (
            "Die vier Texel wurden zu gleichen Teilen gemittelt. GL_LINEAR gewichtet sie mit "
            "(1 − α)(1 − β), α(1 − β), (1 − α)β und αβ.",
            "The four texels were averaged in equal parts. GL_LINEAR weights them by "
            "(1 − α)(1 − β), α(1 − β), (1 − α)β and αβ.",
        ),
        "clamp-for-repeat": (
            "Die Indizes wurden am Rand festgehalten (GL_CLAMP_TO_EDGE); bei GL_REPEAT wird "
            "modulo der Größe weitergezählt: Der Nachbar des letzten Texels ist Texel 0.",
            "The indices were held at the edge (GL_CLAMP_TO_EDGE); under GL_REPEAT they count "
            "on modulo the size: the neighbour of the last texel is texel 0.",
        ),
        "border-as-zero": (
            "Für die Randfarbe wurde 0 genommen; GL_CLAMP_TO_BORDER liest die angegebene "
            "Randfarbe.",
            "The border colour was taken as 0; GL_CLAMP_TO_BORDER reads the given border colour.",
        ),
        "negative-truncated": (
            "⌊u⌋ einer negativen Zahl wurde zur Null hin abgeschnitten: ⌊−0,3⌋ = −1, nicht 0; "
            "α = u − ⌊u⌋ liegt immer in [0, 1).",
            "⌊u⌋ of a negative number was cut toward zero: ⌊−0.3⌋ = −1, not 0; α = u − ⌊u⌋ "
            "always lies in [0, 1).",
        ),
    },
)


#: Key against the driver: the driver rounds s, t to float32 (relative 6e-8) and blends in
#: float32; for values up to 255 on textures up to 8 texels wide that is below 1e-3.
GL_VALUE_TOLERANCE = 1e-3


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    import numpy as np

    from cgtutor.gl.render import sample_texture

    p = _P(params)
    exp = KIND.expected(params)
    tex = np.array([[float(v) for v in row] for row in p.grid], dtype=np.float32)
    b = float(p.border)
    kw: dict[str, Any] = {"border_color": (b, b, b, b)}
    got = float(
        np.ravel(sample_texture(tex, [float(p.s)], [float(p.t)], str(p.mode), str(p.mode),
                                "GL_LINEAR", **kw))[0]
    )  # fmt: skip
    near = float(
        np.ravel(sample_texture(tex, [float(p.s)], [float(p.t)], str(p.mode), str(p.mode),
                                "GL_NEAREST", **kw))[0]
    )  # fmt: skip
    key = float(exp.values[6])
    r32f, r8, fixed = _gpu_models(p)
    out.models[len(out.rows)] = float32_text(r32f, "en")
    out.rows.append(("τ (GL_LINEAR, R32F)", f"{key:.4f}", float32_text(got, "en"),
                     abs(got - key) <= GL_VALUE_TOLERANCE))  # fmt: skip
    same = [bool(np.float32(got) == r32f)]
    if r8 is not None:
        from cgtutor.gl.filtering import sample_mipmapped

        g8 = float(sample_mipmapped([tex], [float(p.s)], [float(p.t)], 0.0, str(p.mode),
                                    "GL_LINEAR", border=b, dtype="u1")[0])  # fmt: skip
        out.models[len(out.rows)] = str(int(r8)) if fixed else f"{r8:.4f}"
        out.rows.append(("τ (GL_LINEAR, R8)", f"{key:.4f}", f"{g8:.4f}",
                         abs(g8 - key) <= GL_U8_TOLERANCE))  # fmt: skip
        same.append(abs(g8 - r8) < 1e-3)
    p_near = _P(params)
    idx = [int(v) for v in exp.values[:4]]
    near_key = float(_nearest_value(p_near, idx, Fraction(exp.values[4]), Fraction(exp.values[5])))
    out.rows.append(("τ (GL_NEAREST)", f"{near_key:g}", f"{near:g}",
                     abs(near - near_key) <= GL_VALUE_TOLERANCE))  # fmt: skip
    out.notes.append(
        tr(
            lang,
            de="Float-Textur (R32F), s und t als float32; der Treiber liest mit "
            "textureLod(tex, st, 0). Die GL_NEAREST-Zeile zeigt, was der Fehler "
            "'nearest-not-linear' ergibt.",
            en="Float texture (R32F), s and t as float32; the driver reads with "
            "textureLod(tex, st, 0). The GL_NEAREST row shows what the mistake "
            "'nearest-not-linear' gives.",
        )
    )
    out.notes.append(model_note(sum(same), len(same), lang))
