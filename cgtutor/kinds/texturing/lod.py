"""Exercise kind ``lod``: level of detail and the mip levels a lookup reads (docs/conventions.md §6;
OpenGL 4.6 §8.14.1 scale factor and level of detail, §8.14.3 mipmapping).

A W×H texture is drawn on a screen-aligned rectangle of Px×Py pixels, its texture coordinates
running from (0, 0) to (S, T) (S, T > 1 repeat the texture). Across the rectangle
∂u/∂x = W·S/Px and ∂v/∂y = H·T/Py texels per pixel, ∂v/∂x = ∂u/∂y = 0, so::

    ρ = max(√((∂u/∂x)² + (∂v/∂x)²), √((∂u/∂y)² + (∂v/∂y)²)) = max(W·S/Px, H·T/Py)
    λ = log2 ρ                              (λ ≤ 0: magnification, the base level only)
    GL_*_MIPMAP_NEAREST: d = ⌈λ + ½⌉ − 1    (0 for λ ≤ ½, at most q)
    GL_*_MIPMAP_LINEAR:  d1 = ⌊λ⌋, d2 = d1 + 1, weight w = λ − ⌊λ⌋ of level d2
                         (d1 = d2 = q, w = 0 for λ ≥ q)

with q = log2 max(W, H) the last level. ρ is exact (a fraction), and every level decision is
made on ρ exactly (λ ≤ ½ ⇔ ρ² ≤ 2, ⌊λ⌋ = d ⇔ 2^d ≤ ρ < 2^(d+1)); λ and w are irrational in
general and are checked to the exercise's precision (2 decimal places by default). The rules
are those of :func:`cgtutor.math.mipmap.select_mip` (tests hold the two against each other).

Parameters (JSON/TOML form, as :meth:`LodKind.validate` returns them)::

    texture = [256, 256]      # W, H in texels: powers of two, 1 … 8192
    quad = [96, 64]           # Px, Py in pixels: 1 … 8192
    repeat = [2, 1]           # S, T: the texture coordinates at the far corner (default [1, 1])
    tolerance = { places = 2 }   # optional

The answer: ρ; λ; the GL_*_MIPMAP_NEAREST level; the two GL_*_MIPMAP_LINEAR levels; the weight
of the second (``2,67; 1,42; 1; 1; 2; 0,42``). It comes in parts that build on each other
(ρ → λ → d; λ → d₁, d₂ → w): a part computed correctly from the student's own earlier values
earns its credit (:meth:`LodKind.follow_through`), also after a named mistake in an earlier
part (:meth:`LodKind.grade`). Null answers: all zeros, and the six inputs W, H, Px, Py, S, T
copied in the statement's order.

Steps (``practice --steps``, :meth:`LodKind.steps`): ``rho``, ``lam``, ``d``, ``d12``, ``w`` (the
answer's parts, each from the student's own earlier steps), then the whole answer ``answer``.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance, canonical_text, fraction_tex, fraction_text
from cgtutor.errors import SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import Expected, Given, Misconception, Number, Solution, Step, TutorStep, tr
from cgtutor.kinds.text import num, point_text
from cgtutor.math import mipmap as mm

#: Largest texture side and rectangle side a sheet may give.
MAX_TEXELS = 8192
MAX_PIXELS = 8192
#: Texture coordinates at the far corner: from 1/64 (a small part of the texture) to 1024.
MIN_REPEAT, MAX_REPEAT = Fraction(1, 64), Fraction(1024)
#: Generated exercises: square textures, rectangle sides and repeats like a lecture's.
GEN_SIZES = (64, 128, 256, 512, 1024)
GEN_PIXELS = (16, 20, 24, 32, 40, 48, 60, 64, 80, 96, 100, 120, 128, 160, 192, 200, 256)
GEN_REPEATS = (1, 2, 3, 4)
#: Magnifying variants: smaller textures on the same rectangles.
GEN_MAGNIFY_SIZES = (8, 16, 32, 64)
#: Of every GEN_CASES generated variants, GEN_MAGNIFY magnify (λ ≤ 0), GEN_NO_REPEAT minify
#: one copy of the texture (repeat = [1, 1]); the rest minify a repeated texture.
GEN_CASES, GEN_MAGNIFY, GEN_NO_REPEAT = 10, 2, 2
#: λ of a minifying generated exercise lies in (GEN_LAMBDA_MIN, q − 1) and its fractional part
#: keeps GEN_FRACTION_MARGIN away from 0, ½ and 1 (no hair-splitting at the rounding points);
#: a magnifying one has GEN_MAGNIFY_LAMBDA ≤ λ ≤ −GEN_FRACTION_MARGIN (clear of λ = 0).
GEN_LAMBDA_MIN = 0.6
GEN_FRACTION_MARGIN = 0.1
GEN_MAGNIFY_LAMBDA = -3.0
#: The two footprints of a generated exercise differ by at least this factor.
GEN_FOOTPRINT_RATIO = Fraction(5, 4)
MAX_TRIES = 400
DEFAULT_TOLERANCE = Tolerance.places(2)

FIELDS = ("texture", "quad", "repeat", "tolerance")
#: Mistakes every generated variant must tell apart from the key and from each other (a
#: repeated texture adds "repeat-ignored"; λ ≤ 0 reads level 0 only, so no weight to reverse).
REQUIRED_MINIFY = frozenset({"rho-inverted", "lambda-not-log", "min-footprint", "weight-reversed"})
REQUIRED_MAGNIFY = frozenset({"rho-inverted", "lambda-not-log", "min-footprint"})
#: The parts of the answer: ρ → λ → d (MIPMAP_NEAREST); λ → d₁, d₂ (MIPMAP_LINEAR) → w.
PARTS = ((0,), (1,), (2,), (3, 4), (5,))

_Key = tuple[int, int, int, int, Fraction, Fraction]
#: One step of :meth:`LodKind.steps`: name, titles, the answer's components, the values it
#: expects, its named mistakes, the steps it uses.
_PlanRow = tuple[
    str,
    str,
    str,
    tuple[int, ...],
    tuple[Number, ...],
    list[tuple[str, tuple[Number, ...]]],
    tuple[str, ...],
]

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison


def _key(params: Mapping[str, Any]) -> _Key:
    (w, h), (px, py) = params["texture"], params["quad"]
    s, t = (schema.exact(v) for v in params.get("repeat", (1, 1)))
    return int(w), int(h), int(px), int(py), s, t


def _last_level(w: int, h: int) -> int:
    return max(w, h).bit_length() - 1


def _log2(x: Fraction) -> float:
    """log2 of a positive fraction, without forming a float of x itself."""
    return math.log2(x.numerator) - math.log2(x.denominator)


def _nearest_level(rho: Fraction, q: int) -> int:
    """d = ⌈λ + ½⌉ − 1 (0 for λ ≤ ½), at most q, decided exactly: the d with
    2^(2d−1) < ρ² ≤ 2^(2d+1)."""
    r2 = rho * rho
    d = 0
    while d < q and r2 > 2 ** (2 * d + 1):
        d += 1
    return d


def _linear_levels(rho: Fraction, q: int) -> tuple[int, int, Number]:
    """(d1, d2, w): ⌊λ⌋, ⌊λ⌋ + 1 and λ − ⌊λ⌋; (0, 0, 0) when magnified, (q, q, 0) for λ ≥ q."""
    if rho <= 1:
        return 0, 0, Fraction(0)
    if rho >= 2**q:
        return q, q, Fraction(0)
    d1 = 0
    while rho >= 2 ** (d1 + 1):
        d1 += 1
    return d1, d1 + 1, _log2(rho / 2**d1)


def _levels_of_lambda(lam: Fraction, q: int) -> tuple[int, int, int]:
    """(d, d1, d2) for a rational λ (a student's own, or a mistake's): d = 0 for λ ≤ ½, else
    ⌈λ + ½⌉ − 1, at most q; d1 = ⌊λ⌋, d2 = d1 + 1, both 0 for λ ≤ 0 and q for λ ≥ q."""
    d = 0 if lam <= Fraction(1, 2) else min(q, math.ceil(lam + Fraction(1, 2)) - 1)
    if lam <= 0:
        return d, 0, 0
    if lam >= q:
        return d, q, q
    d1 = math.floor(lam)
    return d, d1, d1 + 1


def _answer(rho: Fraction, q: int) -> tuple[Number, ...]:
    d1, d2, w = _linear_levels(rho, q)
    return (rho, _log2(rho), Fraction(_nearest_level(rho, q)), Fraction(d1), Fraction(d2), w)


def _answer_from_lambda(rho: Number, lam: float, q: int) -> tuple[Number, ...]:
    """The answer someone gives who took ``lam`` as the level of detail (for the mistakes
    that change λ itself; the GL rules applied to a float, as by select_mip)."""
    near = mm.select_mip(lam, q + 1, mm.MipFilter.NEAREST)
    lin = mm.select_mip(lam, q + 1, mm.MipFilter.LINEAR)
    return (rho, lam, Fraction(near.level0), Fraction(lin.level0), Fraction(lin.level1),
            lin.weight)  # fmt: skip


@kb.variant_cache(512)
def _solve(key: _Key) -> tuple[tuple[Number, ...], tuple[tuple[str, tuple[Number, ...]], ...]]:
    """The key and every mistake's answer (before the distinctness filter)."""
    w, h, px, py, s, t = key
    q = _last_level(w, h)
    rx, ry = Fraction(w) * s / px, Fraction(h) * t / py
    rho = max(rx, ry)
    right = _answer(rho, q)
    wrong: list[tuple[str, tuple[Number, ...]]] = [
        ("rho-inverted", _answer_from_lambda(1 / rho, -_log2(rho), q)),
        ("lambda-not-log", _answer_from_lambda(rho, float(rho), q)),
    ]
    if (s, t) != (1, 1):
        wrong.append(("repeat-ignored", _answer(max(Fraction(w, px), Fraction(h, py)), q)))
    if rx != ry:
        wrong.append(("min-footprint", _answer(min(rx, ry), q)))
    d1, d2, weight = right[3:]
    # ⌊λ⌋ for MIPMAP_NEAREST: the key's d1 (0 when magnified, q beyond the last level)
    wrong.append(("nearest-truncated", (*right[:2], d1, *right[3:])))
    if d1 != d2:
        wrong.append(("weight-reversed", (*right[:5], 1 - weight)))
    return right, tuple(wrong)


def _finer(key: _Key) -> list[Misconception]:
    """The mistakes named after those of :func:`_solve` (:func:`add_distinct`): another
    logarithm for log₂, and ρ from another length (the two screen axes' derivatives combined,
    the root forgotten, the footprint's area)."""
    w, h, px, py, s, t = key
    q = _last_level(w, h)
    rx, ry = Fraction(w) * s / px, Fraction(h) * t / py
    rho = max(rx, ry)
    mixed = math.sqrt(float(rx * rx + ry * ry))
    area = math.sqrt(float(rx * ry))
    out = [
        ("lambda-ln", _answer_from_lambda(rho, math.log(rho), q)),
        ("lambda-log10", _answer_from_lambda(rho, math.log10(rho), q)),
        ("rho-axes-mixed", _answer_from_lambda(mixed, math.log2(mixed), q)),
        ("lambda-of-rho-squared", _answer_from_lambda(rho * rho, 2 * _log2(rho), q)),
        ("rho-from-area", _answer_from_lambda(area, math.log2(area), q)),
    ]
    return [Misconception(code, values) for code, values in out]


def _good_generated(rho: Fraction, q: int) -> bool:
    lam = _log2(rho)
    frac = lam - math.floor(lam)
    m = GEN_FRACTION_MARGIN
    return GEN_LAMBDA_MIN < lam < q - 1 and m < frac < 1 - m and abs(frac - 0.5) > m


# --------------------------------------------------------------------------------------------
# texts
# --------------------------------------------------------------------------------------------


def _nearest_substitution(rho: Fraction, lam: Number, q: int, lang: str, places: int | None) -> str:
    """The NEAREST rule applied: "λ ≤ ½ → 0" (λ ≤ 0: magnification), ⌈λ + ½⌉ − 1, or the
    last level when that lies beyond it. Decided on ρ exactly (λ ≤ ½ ⇔ ρ² ≤ 2)."""
    lam_t = num(lam, lang, places)
    if rho <= 1:
        return tr(
            lang,
            de=f"λ = {lam_t} ≤ 0: Vergrößerung, gelesen wird Stufe 0",
            en=f"λ = {lam_t} ≤ 0: magnification, level 0 is read",
        )
    if rho * rho <= 2:
        return tr(lang, de=f"λ = {lam_t} ≤ ½ → d = 0", en=f"λ = {lam_t} ≤ ½ → d = 0")
    raw = 0  # ⌈λ + ½⌉ − 1, decided exactly: the d with 2^(2d−1) < ρ² ≤ 2^(2d+1)
    while rho * rho > 2 ** (2 * raw + 1):
        raw += 1
    text = f"⌈{lam_t} + ½⌉ − 1 = {raw}"
    if raw > q:
        text += tr(lang, de=f" > q → d = {q}", en=f" > q → d = {q}")
    return text


LABELS = ("ρ", "λ", "d (MIPMAP_NEAREST)", "d1 (MIPMAP_LINEAR)", "d2 (MIPMAP_LINEAR)", "w")
#: How each component is written: the mip levels d, d₁, d₂ are whole numbers (never asked to
#: decimal places), ρ, λ and w numbers to the key's places.
FORMATS = ("number", "number", "whole", "whole", "whole", "number")


def _named(params: Mapping[str, Any]) -> list[Misconception]:
    """The mistakes of :func:`_solve`, before those that read as the key are left out."""
    _, wrong = _solve(_key(params))
    return [Misconception(code, values) for code, values in wrong]


class LodKind(kb.Kind):
    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    """Scale factor ρ, level of detail λ and the mip levels of a screen-aligned textured
    rectangle."""

    # -- generate / validate ------------------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        """A variant: GEN_MAGNIFY in GEN_CASES magnify (λ ≤ 0), GEN_NO_REPEAT in GEN_CASES
        minify one copy of the texture, the rest minify a repeated one. Every named mistake
        gives its own answer, none a null answer's, and no null answer gets a component of
        the key right (but the zeros that magnification gives)."""
        case = rng.randint(1, GEN_CASES)
        magnify = case <= GEN_MAGNIFY
        no_repeat = GEN_MAGNIFY < case <= GEN_MAGNIFY + GEN_NO_REPEAT
        params: dict[str, Any] = {}
        for _ in range(MAX_TRIES):
            n = rng.choice(GEN_MAGNIFY_SIZES if magnify else GEN_SIZES)
            px, py = rng.choice(GEN_PIXELS), rng.choice(GEN_PIXELS)
            s, t = (1, 1) if no_repeat else (rng.choice(GEN_REPEATS), rng.choice(GEN_REPEATS))
            if (s, t) == (1, 1) and not (no_repeat or magnify):
                continue
            rx, ry = Fraction(n * s, px), Fraction(n * t, py)
            if max(rx, ry) < GEN_FOOTPRINT_RATIO * min(rx, ry):
                continue
            q = _last_level(n, n)
            rho = max(rx, ry)
            if magnify:
                if not GEN_MAGNIFY_LAMBDA <= _log2(rho) <= -GEN_FRACTION_MARGIN:
                    continue
            elif not _good_generated(rho, q):
                continue
            params = {"texture": [n, n], "quad": [px, py], "repeat": [s, t]}
            required = REQUIRED_MAGNIFY if magnify else REQUIRED_MINIFY
            if (s, t) != (1, 1):
                required = required | {"repeat-ignored"}
            drawn = self.teaching(params, required)
            if drawn is None:
                continue
            exp, _, nulls = drawn
            tol = exp.tolerance
            if any(
                v != 0 and tol.accepts_number(z.values[i], v)
                for z in nulls
                for i, v in enumerate(exp.values)
            ):
                continue
            return params
        return params  # pragma: no cover - 400 rejections in a row do not happen

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        ex = exercise
        schema.no_unknown(params, FIELDS, exercise=ex)
        tex = schema.require(params, "texture", exercise=ex)
        schema.sized(tex, 2, "expected [width, height] in texels",
                     "erwartet wird [Breite, Höhe] in Texeln",
                     exercise=ex, field="texture")  # fmt: skip
        size = [
            schema.integer(v, exercise=ex, field=f"texture[{i}]", minimum=1, maximum=MAX_TEXELS)
            for i, v in enumerate(tex)
        ]
        for i, v in enumerate(size):
            if v & (v - 1):
                raise SheetError(
                    f"{v} is not a power of two; mip-maps need sides 2^k",
                    exercise=ex,
                    field=f"texture[{i}]",
                    message_de=f"{v} ist keine Zweierpotenz; Mip-Maps brauchen Seiten 2^k",
                )
        quad = schema.require(params, "quad", exercise=ex)
        schema.sized(quad, 2, "expected [width, height] in pixels",
                     "erwartet wird [Breite, Höhe] in Pixeln",
                     exercise=ex, field="quad")  # fmt: skip
        pixels = [
            schema.integer(v, exercise=ex, field=f"quad[{i}]", minimum=1, maximum=MAX_PIXELS)
            for i, v in enumerate(quad)
        ]
        rep_raw = params.get("repeat", [1, 1])
        rep = schema.vector(rep_raw, 2, exercise=ex, field="repeat")
        for i, c in enumerate(rep):
            if not MIN_REPEAT <= c <= MAX_REPEAT:
                raise SheetError(
                    f"the texture coordinate {fraction_text(c)} is outside 1/64 … 1024",
                    exercise=ex,
                    field=f"repeat[{i}]",
                    message_de=f"die Texturkoordinate {fraction_text(c)} liegt außerhalb "
                    "des Bereichs 1/64 … 1024",
                )
        out: dict[str, Any] = {
            "texture": size,
            "quad": pixels,
            "repeat": [schema.to_json_number(v) for v in rep],
        }
        if "tolerance" in params:
            out["tolerance"] = schema.tolerance_field(
                params["tolerance"], exercise=ex, positive=True
            )
        return out

    # -- key and mistakes ---------------------------------------------------------------
    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        exp = self.compute_key(params)
        named = kb.keep_distinct(exp, _named(params))
        return exp, tuple(kb.add_distinct(exp, named, _finer(_key(params))))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        values, _ = _solve(_key(params))
        return Expected(
            values=values,
            labels=LABELS,
            tolerance=schema.tolerance_of(params, DEFAULT_TOLERANCE),
            parts=PARTS,
            formats=FORMATS,
        )

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (:func:`_finer`) may coincide with them."""
        return kb.keep_distinct(self.expected(params), _named(params))

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        """All zeros, and the statement's six numbers W, H, Px, Py, S, T copied in order."""
        w, h, px, py, s, t = _key(params)
        copied = tuple(Fraction(v) for v in (w, h, px, py, s, t))
        return [*super().null_answers(params), Misconception(kb.COPIED_INPUT, copied)]

    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        """The answer's parts (:data:`PARTS`) as steps ``rho``, ``lam``, ``d``, ``d12``,
        ``w``, and last the whole answer (``answer``): ρ, λ = log₂ ρ, the MIPMAP_NEAREST level
        d, the MIPMAP_LINEAR levels d₁, d₂ and the weight w. Each step's ``expected`` follows
        from the student's own earlier steps by the rules of :meth:`follow_through` (λ from
        their ρ; d, d₁, d₂ from their λ, or exactly from their ρ; w = λ − d₁ from their λ and
        d₁, 0 where d₁ = d₂). The final step restates the parts, each judged as at its own
        step (its ρ is the key's). Mistakes are named where they happen: ``rho-inverted``,
        ``repeat-ignored`` and ``min-footprint`` at ρ, ``lambda-not-log`` at λ,
        ``nearest-truncated`` at d, ``weight-reversed`` at w; the final step names the kind's
        misconceptions."""
        g = given or {}
        key = _key(params)
        w, h, px, py, s, t = key
        q = _last_level(w, h)
        tol = schema.tolerance_of(params, DEFAULT_TOLERANCE)
        right, _ = _solve(key)

        def own(name: str, n: int) -> list[Fraction] | None:
            v = g.get(name)
            return [Fraction(x) for x in v] if v is not None and len(v) == n else None

        rho_g, lam_g, d12_g = own("rho", 1), own("lam", 1), own("d12", 2)
        rho_own = rho_g[0] if rho_g and rho_g[0] > 0 else None
        # λ: from the student's ρ (log₂ of a positive ρ), else the key's
        lam_e: Number = _log2(rho_own) if rho_own is not None else right[1]
        # d, d₁, d₂: from the student's λ (the GL rules on a rational λ), else exactly from
        # their ρ, else the key's
        if lam_g is not None:
            lam_used: Number = lam_g[0]
            d_e, d1_e, d2_e = (Fraction(x) for x in _levels_of_lambda(lam_g[0], q))
        elif rho_own is not None:
            lam_used = lam_e
            d_e = Fraction(_nearest_level(rho_own, q))
            a, b, _ = _linear_levels(rho_own, q)
            d1_e, d2_e = Fraction(a), Fraction(b)
        else:
            lam_used = right[1]
            d_e, d1_e, d2_e = (Fraction(x) for x in right[2:5])
        # w: λ − d₁ from the student's λ and d₁ (0 where d₁ = d₂)
        d1_w, d2_w = (d12_g[0], d12_g[1]) if d12_g is not None else (d1_e, d2_e)
        if lam_g is None and rho_own is None and d12_g is None:
            w_e: Number = right[5]
        elif d1_w == d2_w:
            w_e = Fraction(0)
        else:
            w_e = lam_used - d1_w
        rx, ry = Fraction(w) * s / px, Fraction(h) * t / py
        rho_wrong: list[tuple[str, Number]] = [("rho-inverted", 1 / right[0])]
        if (s, t) != (1, 1):
            rho_wrong.append(("repeat-ignored", max(Fraction(w, px), Fraction(h, py))))
        if rx != ry:
            rho_wrong.append(("min-footprint", min(rx, ry)))
        rho_prev: Number = rho_own if rho_own is not None else right[0]
        trunc = (
            Fraction(_levels_of_lambda(lam_g[0], q)[1]) if lam_g is not None else d1_e
        )  # ⌊λ⌋ instead of ⌈λ + ½⌉ − 1
        w_wrong: list[tuple[str, tuple[Number, ...]]] = (
            [("weight-reversed", (1 - w_e,))] if d1_w != d2_w else []
        )
        plan: list[_PlanRow] = [
            ("rho", "Skalierungsfaktor ρ", "Scale factor ρ", (0,), (right[0],),
             [(c, (v,)) for c, v in rho_wrong], ()),
            ("lam", "Detailstufe λ = log₂ ρ", "Level of detail λ = log₂ ρ", (1,), (lam_e,),
             [("lambda-not-log", (float(rho_prev),))], ("rho",)),
            ("d", "Stufe d (GL_LINEAR_MIPMAP_NEAREST)", "Level d (GL_LINEAR_MIPMAP_NEAREST)",
             (2,), (d_e,), [("nearest-truncated", (trunc,))], ("lam",)),
            ("d12", "Stufen d₁, d₂ (GL_LINEAR_MIPMAP_LINEAR)",
             "Levels d₁, d₂ (GL_LINEAR_MIPMAP_LINEAR)", (3, 4), (d1_e, d2_e), [], ("lam",)),
            ("w", "Gewicht w der Stufe d₂", "Weight w of level d₂", (5,), (w_e,),
             w_wrong, ("lam", "d12")),
        ]  # fmt: skip
        out: list[TutorStep] = []
        whole: list[Number] = []
        for name, de, en, idx, values, mistakes, after in plan:
            exp = Expected(values=values, labels=tuple(LABELS[i] for i in idx), tolerance=tol,
                           formats=tuple(FORMATS[i] for i in idx))  # fmt: skip
            kv = tuple(right[i] for i in idx)
            whole.extend(values)
            out.append(kit.tutor_step(name, (de, en), exp, kv, mistakes, after))
        full = self.expected(params)
        final = kit.carried_mistakes(full, whole, self.misconceptions(params), tol.accepts_number)
        out.append(
            kit.answer_step(
                full, whole, final,
                title_de="Ergebnis: ρ; λ; d; d₁; d₂; w", title_en="Result: ρ, λ, d, d₁, d₂, w",
                after=("rho", "lam", "d", "d12", "w"),
            )
        )  # fmt: skip
        return tuple(out)

    #: follow_through gives values for every answer of the key's length
    FOLLOWS = True

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[Number | None] | None:
        """From the student's own values: λ = log₂ ρ; d, d₁, d₂ from their λ by the GL rules;
        w = λ − d₁ from their λ and d₁ (0 where their d₁ = d₂).

        A value written to the asked precision stands for any value within its tolerance
        band, so each part is what follows from some value of that band: the student's own
        answer clamped into the range the band allows (λ from a ρ of 0.20 may be anything
        from log₂ 0.195 to log₂ 0.205)."""
        if len(given) != len(LABELS):
            return None
        w, h, *_ = _key(params)
        q = _last_level(w, h)
        tol = schema.tolerance_of(params, DEFAULT_TOLERANCE)
        rho, lam, d, d1, d2, weight = given
        out: list[Number | None] = [None] * len(LABELS)
        lo, hi = rho - tol.band(rho), rho + tol.band(rho)
        if lo > 0:
            out[1] = min(max(float(lam), _log2(lo)), _log2(hi))
        band = tol.band(lam)
        low, high = _levels_of_lambda(lam - band, q), _levels_of_lambda(lam + band, q)
        for i, mine in ((2, d), (3, d1), (4, d2)):
            k = i - 2
            out[i] = Fraction(min(max(mine, Fraction(low[k])), Fraction(high[k])))
        if d1 == d2:
            out[5] = Fraction(0)
        else:
            out[5] = min(max(weight, lam - band - d1), lam + band - d1)
        return out

    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        w, h, px, py, s, t = _key(params)
        exp = self.key(params)
        corner = point_text((s, t), lang)
        text = tr(
            lang,
            de=f"Eine Textur mit {w} × {h} Texeln und vollständiger Mip-Map wird auf ein "
            f"bildschirmparalleles Rechteck von {px} × {py} Pixeln abgebildet; die "
            f"Texturkoordinaten laufen von (0; 0) in der einen Ecke bis {corner} in der "
            "gegenüberliegenden (GL_REPEAT). Berechnen Sie den Skalierungsfaktor ρ (Texel pro "
            "Pixelschritt; es zählt die Richtung, in der er größer ist), die Detailstufe "
            "λ = log₂ ρ, die Mip-Map-Stufe d, die GL_LINEAR_MIPMAP_NEAREST liest, sowie die "
            "beiden Stufen d₁ ≤ d₂, die GL_LINEAR_MIPMAP_LINEAR mischt, und das Gewicht w der "
            "Stufe d₂. Wird nur eine Stufe gelesen (bei Vergrößerung, λ ≤ 0, ist das Stufe 0), "
            "dann ist d₁ = d₂ und w = 0.",
            en=f"A texture of {w} × {h} texels with a complete mip-map is drawn on a "
            f"screen-aligned rectangle of {px} × {py} pixels; its texture coordinates run from "
            f"(0, 0) at one corner to {corner} at the opposite one (GL_REPEAT). Compute the "
            "scale factor ρ (texels per pixel step, in the direction where it is larger), the "
            "level of detail λ = log₂ ρ, the mip level d that GL_LINEAR_MIPMAP_NEAREST reads, "
            "and the two levels d₁ ≤ d₂ that GL_LINEAR_MIPMAP_LINEAR blends, with the weight w "
            "of level d₂. Where only one level is read (under magnification, λ ≤ 0, that is "
            "level 0), d₁ = d₂ and w = 0.",
        )
        q = _last_level(w, h)
        texels = tr(lang, de="Texel", en="texels")
        pixels = tr(lang, de="Pixel", en="pixels")
        rows = [
            [tr(lang, de="Textur", en="texture"), f"{w} × {h} {texels}"],
            [tr(lang, de="Mip-Map-Stufen", en="mip levels"), f"0 … {q}"],
            [tr(lang, de="Rechteck", en="rectangle"), f"{px} × {py} {pixels}"],
            [
                tr(lang, de="Texturkoordinaten", en="texture coordinates"),
                f"{point_text((0, 0), lang)} … {corner}",
            ],
        ]
        figure = kb.Figure(
            "table",
            {"header": [tr(lang, de="Größe", en="quantity"), tr(lang, de="Wert", en="value")],
             "rows": rows},
            caption=tr(lang, de="Gegeben", en="Given"),
        )  # fmt: skip
        example = exp.text_for([Fraction(5, 2), 1.32, 1, 1, 2, 0.32], lang)
        # the levels are whole numbers: written so in the example (2.50, 1.32, 1, 1, 2, 0.32)
        sep = "; " if lang == "de" else ", "
        parts = example.split(sep)
        if len(parts) == 6:
            parts[2:5] = ["1", "1", "2"]
            example = sep.join(parts)
        fmt = tr(
            lang,
            de="Antwort: sechs Werte ρ; λ; d; d₁; d₂; w durch „;“ getrennt, ρ, λ und w "
            f"{exp.tolerance.describe('de')} (ρ auch als Bruch), die Stufen d, d₁, d₂ als "
            f"ganze Zahlen, z. B. {example}",
            en="Answer: six values ρ, λ, d, d₁, d₂, w separated by ',', ρ, λ and w "
            f"{exp.tolerance.describe('en')} (ρ also as a fraction), the levels d, d₁, d₂ as "
            f"whole numbers, e.g. {example}",
        )
        return kb.Statement(text=text, figures=(figure,), answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        w, h, px, py, s, t = _key(params)
        q = _last_level(w, h)
        exp = self.expected(params)
        rho, lam, d, d1, d2, weight = exp.values
        rx, ry = Fraction(w) * s / px, Fraction(h) * t / py
        places = exp.tolerance.canonical_places()
        rho_f = Fraction(rho)
        steps = [
            Step(
                title=tr(
                    lang, de="Ableitungen in Texeln pro Pixel", en="Derivatives in texels per pixel"
                ),
                formula="∂u/∂x = W·S/Px, ∂v/∂y = H·T/Py, ∂v/∂x = ∂u/∂y = 0",
                formula_tex=r"\frac{\partial u}{\partial x} = \frac{W S}{P_x},\ "
                r"\frac{\partial v}{\partial y} = \frac{H T}{P_y},\ "
                r"\frac{\partial v}{\partial x} = \frac{\partial u}{\partial y} = 0",
                substitution=f"∂u/∂x = {w}·{num(s, lang)}/{px} = {fraction_text(rx)}, "
                f"∂v/∂y = {h}·{num(t, lang)}/{py} = {fraction_text(ry)}",
                substitution_tex=rf"\frac{{\partial u}}{{\partial x}} = {fraction_tex(rx)},\ "
                rf"\frac{{\partial v}}{{\partial y}} = {fraction_tex(ry)}",
                note=tr(
                    lang,
                    de="Das Rechteck liegt parallel zum Bildschirm: u ändert sich nur mit x, "
                    "v nur mit y (u = W·s, v = H·t in Texeln).",
                    en="The rectangle is screen-aligned: u changes only with x, v only "
                    "with y (u = W·s, v = H·t in texels).",
                ),
            ),
            Step(
                title=tr(lang, de="Skalierungsfaktor ρ", en="Scale factor ρ"),
                formula="ρ = max(√((∂u/∂x)² + (∂v/∂x)²), √((∂u/∂y)² + (∂v/∂y)²))",
                formula_tex=r"\rho = \max\Big(\sqrt{(\partial u/\partial x)^2 + "
                r"(\partial v/\partial x)^2},\ \sqrt{(\partial u/\partial y)^2 + "
                r"(\partial v/\partial y)^2}\Big)",
                substitution=f"max({fraction_text(rx)}, {fraction_text(ry)})",
                substitution_tex=rf"\max({fraction_tex(rx)}, {fraction_tex(ry)})",
                exact=fraction_text(rho_f),
                exact_tex=fraction_tex(rho_f),
                decimal=num(rho_f, lang, places),
                note=tr(
                    lang,
                    de="Der größere Footprint zählt: Sonst flimmert die Textur (Aliasing) "
                    "in der Richtung mit mehr Texeln pro Pixel.",
                    en="The larger footprint counts: otherwise the texture aliases in "
                    "the direction with more texels per pixel.",
                ),
            ),
            Step(
                title=tr(lang, de="Detailstufe λ", en="Level of detail λ"),
                formula="λ = log₂ ρ",
                formula_tex=r"\lambda = \log_2 \rho",
                substitution=f"log₂({fraction_text(rho_f)})",
                substitution_tex=rf"\log_2 {fraction_tex(rho_f)}",
                decimal=num(lam, lang, places),
                note=tr(
                    lang,
                    de="λ > 0: Verkleinerung, die Mip-Map wird benutzt."
                    if float(lam) > 0
                    else "λ ≤ 0: Vergrößerung, nur die Basisstufe 0 wird gelesen.",
                    en="λ > 0: minification, the mip-map is used."
                    if float(lam) > 0
                    else "λ ≤ 0: magnification, only the base level 0 is read.",
                ),
            ),
            Step(
                title=tr(
                    lang,
                    de="GL_LINEAR_MIPMAP_NEAREST: eine Stufe",
                    en="GL_LINEAR_MIPMAP_NEAREST: one level",
                ),
                formula=f"d = ⌈λ + ½⌉ − 1 (0 für λ ≤ ½, höchstens q = {q})"
                if lang == "de"
                else f"d = ⌈λ + ½⌉ − 1 (0 for λ ≤ ½, at most q = {q})",
                formula_tex=r"d = \lceil \lambda + \tfrac12 \rceil - 1",
                substitution=_nearest_substitution(rho_f, lam, q, lang, places),
                exact=num(d, lang),
                decimal=num(d, lang),
                note=tr(
                    lang,
                    de="Die Stufe, deren Texelgröße auf der log₂-Skala am nächsten liegt "
                    "(λ wird gerundet, nicht abgeschnitten).",
                    en="The level whose texel size is nearest on the log₂ scale (λ is "
                    "rounded, not truncated).",
                ),
            ),
            Step(
                title=tr(
                    lang,
                    de="GL_LINEAR_MIPMAP_LINEAR: zwei Stufen und ihr Gewicht",
                    en="GL_LINEAR_MIPMAP_LINEAR: two levels and their weight",
                ),
                formula="d₁ = ⌊λ⌋, d₂ = d₁ + 1, w = λ − ⌊λ⌋; τ = (1 − w)·τ[d₁] + w·τ[d₂]",
                formula_tex=r"d_1 = \lfloor\lambda\rfloor,\ d_2 = d_1 + 1,\ "
                r"w = \lambda - \lfloor\lambda\rfloor;\ \tau = (1 - w)\,\tau_{d_1} + w\,\tau_{d_2}",
                substitution=f"d₁ = {num(d1, lang)}, d₂ = {num(d2, lang)}, "
                f"w = {num(lam, lang, places)} − {num(d1, lang)}",
                decimal=num(weight, lang, places),
                note=tr(
                    lang,
                    de="w gewichtet die gröbere Stufe d₂: je größer λ, desto mehr zählt sie.",
                    en="w weights the coarser level d₂: the larger λ, the more it counts.",
                ),
            ),
        ]
        if d1 == d2:
            steps[-1] = Step(
                title=steps[-1].title,
                formula=steps[-1].formula,
                formula_tex=steps[-1].formula_tex,
                substitution=tr(
                    lang,
                    de=f"λ ≥ q = {q}: beide Stufen q, w = 0"
                    if d1 == q
                    else "λ ≤ 0: Vergrößerung, beide Stufen 0, w = 0",
                    en=f"λ ≥ q = {q}: both levels q, w = 0"
                    if d1 == q
                    else "λ ≤ 0: magnification, both levels 0, w = 0",
                ),
                decimal="0",
            )
        convention = tr(
            lang,
            de="OpenGL 4.6 §8.14: ρ mit der exakten Formel (die Spezifikation erlaubt "
            "Näherungen; für ein bildschirmparalleles Rechteck stimmen sie überein), "
            "λ ohne LOD-Bias und ohne Begrenzung durch TEXTURE_MIN/MAX_LOD.",
            en="OpenGL 4.6 §8.14: ρ by the exact formula (the specification allows "
            "approximations; for a screen-aligned rectangle they agree), λ without LOD bias "
            "and without clamping to TEXTURE_MIN/MAX_LOD.",
        )
        steps.append(Step(title=tr(lang, de="Konvention", en="Convention"), note=convention))
        sep = "; " if lang == "de" else ", "
        exact_text = sep.join(
            [fraction_text(rho_f), f"log₂({fraction_text(rho_f)})", num(d, lang), num(d1, lang),
             num(d2, lang),
             (f"log₂({fraction_text(rho_f)}) − {num(d1, lang)}" if d1 != d2 else "0")]
        )  # fmt: skip
        # the levels d, d₁, d₂ are whole numbers: written without decimals (4,80; 2,26; 2; 2; 3)
        decimal = canonical_text(exp.values, lang, places).split(sep)
        if len(decimal) == 6:
            decimal[2:5] = [num(d, lang), num(d1, lang), num(d2, lang)]
        return Solution(
            steps=tuple(steps),
            answer_exact=exact_text,
            answer_decimal=sep.join(decimal),
            conventions=(convention,),
        )


KIND = LodKind(
    name="lod",
    title_de="Detailstufe (LOD) und Mip-Map-Auswahl",
    title_en="Level of detail and mip-level selection",
    messages={
        "rho-inverted": (
            "ρ zählt Texel pro Pixel, nicht Pixel pro Texel: wenn mehr Texel als Pixel auf das "
            "Rechteck fallen, ist ρ > 1 und λ > 0 (Verkleinerung).",
            "ρ counts texels per pixel, not pixels per texel: when more texels than pixels "
            "fall on the rectangle, ρ > 1 and λ > 0 (minification).",
        ),
        "lambda-not-log": (
            "Die Detailstufe ist der Logarithmus zur Basis 2 des Skalierungsfaktors: Jede "
            "Mip-Map-Stufe halbiert die Texelzahl je Richtung.",
            "The level of detail is the base-2 logarithm of the scale factor: each mip level "
            "halves the texels per direction.",
        ),
        "repeat-ignored": (
            "Die Texturkoordinaten laufen über mehr (oder weniger) als eine Kopie der Textur: "
            "Die Texel pro Pixel hängen auch davon ab, wie oft sich die Textur wiederholt.",
            "The texture coordinates span more (or less) than one copy of the texture: the "
            "texels per pixel also depend on how often it repeats.",
        ),
        "min-footprint": (
            "OpenGL nimmt die größere der beiden Ableitungslängen (x- und y-Richtung); mit der "
            "kleineren flimmert die Textur in der anderen Richtung.",
            "OpenGL takes the larger of the two derivative lengths (x and y direction); the "
            "smaller one lets the texture alias in the other direction.",
        ),
        "nearest-truncated": (
            "GL_*_MIPMAP_NEAREST rundet λ zur nächsten Stufe (⌈λ + ½⌉ − 1), statt die "
            "Nachkommastellen abzuschneiden.",
            "GL_*_MIPMAP_NEAREST rounds λ to the nearest level (⌈λ + ½⌉ − 1) instead of "
            "dropping the fractional part.",
        ),
        "weight-reversed": (
            "Das Gewicht λ − ⌊λ⌋ gehört zur gröberen Stufe d₂, nicht zur feineren: Bei λ knapp "
            "über d₁ zählt fast nur Stufe d₁.",
            "The weight λ − ⌊λ⌋ belongs to the coarser level d₂, not the finer one: for λ just "
            "above d₁ almost only level d₁ counts.",
        ),
        "lambda-ln": (
            "λ ist hier der natürliche Logarithmus ln ρ; die Mip-Map-Stufen halbieren die "
            "Auflösung, daher λ = log₂ ρ (= ln ρ / ln 2).",
            "λ here is the natural logarithm ln ρ; the mip levels halve the resolution, so "
            "λ = log₂ ρ (= ln ρ / ln 2).",
        ),
        "lambda-log10": (
            "λ ist hier der Zehnerlogarithmus log₁₀ ρ; die Mip-Map-Stufen halbieren die "
            "Auflösung, daher λ = log₂ ρ (= log₁₀ ρ / log₁₀ 2).",
            "λ here is the base-10 logarithm log₁₀ ρ; the mip levels halve the resolution, so "
            "λ = log₂ ρ (= log₁₀ ρ / log₁₀ 2).",
        ),
        "rho-axes-mixed": (
            "In ρ stecken hier Ableitungen beider Bildschirmrichtungen in einer Länge "
            "(∂u/∂x mit ∂v/∂y). Jede Länge gehört zu einer Richtung: √((∂u/∂x)² + (∂v/∂x)²) "
            "für x, √((∂u/∂y)² + (∂v/∂y)²) für y; ρ ist die größere.",
            "Here ρ combines derivatives of both screen directions in one length (∂u/∂x with "
            "∂v/∂y). Each length belongs to one direction: √((∂u/∂x)² + (∂v/∂x)²) for x, "
            "√((∂u/∂y)² + (∂v/∂y)²) for y; ρ is the larger.",
        ),
        "lambda-of-rho-squared": (
            "Hier fehlt die Wurzel der Länge: λ wurde aus ρ² statt aus ρ berechnet und ist "
            "doppelt so groß.",
            "The length's square root is missing: λ was computed from ρ² instead of ρ and is "
            "twice as large.",
        ),
        "rho-from-area": (
            "ρ ist hier die Wurzel aus der Fläche des Footprints (beide Richtungen "
            "gemittelt). OpenGL nimmt die größere der beiden Längen: ρ = max(…), sonst wird "
            "in der gestreckten Richtung unterabgetastet.",
            "Here ρ is the square root of the footprint's area (both directions averaged). "
            "OpenGL takes the larger of the two lengths: ρ = max(…); otherwise the stretched "
            "direction is undersampled.",
        ),
    },
)


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.render import render_lod
    from cgtutor.kinds.glcheck import MESA_LOD_TOLERANCE, frac

    rho, lam, d, d1, d2, w = KIND.expected(params).values
    (tw, th), quad = params["texture"], params["quad"]
    rep = tuple(float(frac(v)) for v in params.get("repeat", (1, 1)))
    gl = render_lod((int(tw), int(th)), (int(quad[0]), int(quad[1])), (rep[0], rep[1]))
    blend = float(d1) + float(w)
    out.rows += [
        ("λ", f"{float(lam):.4f}", f"{gl.lod:.4f}", abs(gl.lod - float(lam)) <= MESA_LOD_TOLERANCE),
        (tr(lang, de="Stufe (GL_LINEAR_MIPMAP_NEAREST)", en="level (GL_LINEAR_MIPMAP_NEAREST)"),
         str(int(d)), f"{gl.nearest_level:g}", gl.nearest_level == float(d)),
        (tr(lang, de="d₁ + w (GL_LINEAR_MIPMAP_LINEAR)", en="d₁ + w (GL_LINEAR_MIPMAP_LINEAR)"),
         f"{blend:.4f}", f"{gl.linear_value:.4f}",
         abs(gl.linear_value - blend) <= MESA_LOD_TOLERANCE),
    ]  # fmt: skip
    out.notes.append(
        tr(
            lang,
            de="Jede Stufe speichert als Wert ihre eigene Nummer: Gelesen wird also die Stufe "
            "(MIPMAP_NEAREST) bzw. d₁ + w (MIPMAP_LINEAR); λ liefert textureQueryLod. llvmpipe "
            f"berechnet log₂ näherungsweise (bis {MESA_LOD_TOLERANCE} neben log₂ ρ); der "
            "Lösungsschlüssel "
            "folgt der Formel der Spezifikation.",
            en="Each level of the texture holds its number as its value, so the lookup reads "
            "the level (MIPMAP_NEAREST) or d₁ + w (MIPMAP_LINEAR); textureQueryLod gives λ. "
            f"llvmpipe approximates log₂ (within {MESA_LOD_TOLERANCE} of log₂ ρ); the key "
            "follows the specification's formula.",
        )
    )
