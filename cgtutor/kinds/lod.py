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
of the second (``2,67; 1,42; 1; 1; 2; 0,42``).
"""

from __future__ import annotations

import functools
import math
import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance, canonical_text, fraction_tex, fraction_text
from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import (
    Expected,
    Figure,
    Kind,
    Misconception,
    Number,
    Solution,
    Statement,
    Step,
    distinct_misconceptions,
    keep_distinct,
    tr,
)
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
#: λ of a generated exercise lies in (GEN_LAMBDA_MIN, q − 1) and its fractional part keeps
#: GEN_FRACTION_MARGIN away from 0, ½ and 1 (no hair-splitting at the rounding points).
GEN_LAMBDA_MIN = 0.6
GEN_FRACTION_MARGIN = 0.1
#: The two footprints of a generated exercise differ by at least this factor.
GEN_FOOTPRINT_RATIO = Fraction(5, 4)
MAX_TRIES = 400
DEFAULT_TOLERANCE = Tolerance.places(2)

FIELDS = ("texture", "quad", "repeat", "tolerance")
#: Mistakes every generated variant must tell apart from the key and from each other.
REQUIRED_CODES = frozenset(
    {"rho-inverted", "lambda-not-log", "repeat-ignored", "min-footprint", "weight-reversed"}
)

_Key = tuple[int, int, int, int, Fraction, Fraction]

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


@functools.lru_cache(maxsize=512)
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


def _good_generated(rho: Fraction, q: int) -> bool:
    lam = _log2(rho)
    frac = lam - math.floor(lam)
    m = GEN_FRACTION_MARGIN
    return GEN_LAMBDA_MIN < lam < q - 1 and m < frac < 1 - m and abs(frac - 0.5) > m


# --------------------------------------------------------------------------------------------
# texts
# --------------------------------------------------------------------------------------------


LABELS = ("ρ", "λ", "d (MIPMAP_NEAREST)", "d1 (MIPMAP_LINEAR)", "d2 (MIPMAP_LINEAR)", "w")


class LodKind(Kind):
    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    """Scale factor ρ, level of detail λ and the mip levels of a screen-aligned textured
    rectangle."""

    # -- generate / validate ------------------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        params: dict[str, Any] = {}
        for _ in range(MAX_TRIES):
            n = rng.choice(GEN_SIZES)
            px, py = rng.choice(GEN_PIXELS), rng.choice(GEN_PIXELS)
            s, t = rng.choice(GEN_REPEATS), rng.choice(GEN_REPEATS)
            if (s, t) == (1, 1):
                continue
            rx, ry = Fraction(n * s, px), Fraction(n * t, py)
            if max(rx, ry) < GEN_FOOTPRINT_RATIO * min(rx, ry):
                continue
            if not _good_generated(max(rx, ry), _last_level(n, n)):
                continue
            params = {"texture": [n, n], "quad": [px, py], "repeat": [s, t]}
            exp = self.expected(params)
            wrong = self.misconceptions(params)
            if {m.code for m in wrong} >= REQUIRED_CODES and distinct_misconceptions(exp, wrong):
                return params
        return params  # pragma: no cover - 400 rejections in a row do not happen

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        ex = exercise
        schema.no_unknown(params, FIELDS, exercise=ex)
        tex = schema.require(params, "texture", exercise=ex)
        if not isinstance(tex, Sequence) or isinstance(tex, str) or len(tex) != 2:
            raise SheetError("expected [width, height] in texels", exercise=ex, field="texture")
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
                )
        quad = schema.require(params, "quad", exercise=ex)
        if not isinstance(quad, Sequence) or isinstance(quad, str) or len(quad) != 2:
            raise SheetError("expected [width, height] in pixels", exercise=ex, field="quad")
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
    def expected(self, params: Mapping[str, Any]) -> Expected:
        values, _ = _solve(_key(params))
        return Expected(
            values=values, labels=LABELS, tolerance=schema.tolerance_of(params, DEFAULT_TOLERANCE)
        )

    def misconceptions(self, params: Mapping[str, Any]) -> list[Misconception]:
        _, wrong = _solve(_key(params))
        exp = self.expected(params)
        return keep_distinct(exp, [Misconception(code, values) for code, values in wrong])

    # -- texts ----------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> Statement:
        w, h, px, py, s, t = _key(params)
        exp = self.expected(params)
        corner = point_text((s, t), lang)
        text = tr(
            lang,
            de=f"Eine Textur mit {w} × {h} Texeln und vollständiger Mip-Map wird auf ein "
            f"bildschirmparalleles Rechteck von {px} × {py} Pixeln abgebildet; die "
            f"Texturkoordinaten laufen von (0; 0) in der einen Ecke bis {corner} in der "
            "gegenüberliegenden (GL_REPEAT). Berechnen Sie den Skalierungsfaktor ρ (Texel pro "
            "Pixelschritt, der größere der beiden Richtungen), die Detailstufe λ = log₂ ρ, die "
            "Mip-Map-Stufe d, die GL_LINEAR_MIPMAP_NEAREST liest, sowie die beiden Stufen "
            "d₁ < d₂ und das Gewicht w der Stufe d₂ bei GL_LINEAR_MIPMAP_LINEAR.",
            en=f"A texture of {w} × {h} texels with a complete mip-map is drawn on a "
            f"screen-aligned rectangle of {px} × {py} pixels; its texture coordinates run from "
            f"(0, 0) at one corner to {corner} at the opposite one (GL_REPEAT). Compute the "
            "scale factor ρ (texels per pixel step, the larger of the two directions), the "
            "level of detail λ = log₂ ρ, the mip level d that GL_LINEAR_MIPMAP_NEAREST reads, "
            "and the two levels d₁ < d₂ and the weight w of level d₂ for "
            "GL_LINEAR_MIPMAP_LINEAR.",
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
        figure = Figure(
            "table",
            {"header": [tr(lang, de="Größe", en="quantity"), tr(lang, de="Wert", en="value")],
             "rows": rows},
            caption=tr(lang, de="Gegeben", en="Given"),
        )  # fmt: skip
        example = exp.text_for([Fraction(5, 2), 1.32, 1, 1, 2, 0.32], lang)
        fmt = tr(
            lang,
            de="Antwort: sechs Werte ρ; λ; d; d₁; d₂; w durch ';' getrennt, "
            f"{exp.tolerance.describe('de')} (ρ auch als Bruch), z. B. {example}",
            en="Answer: six values ρ, λ, d, d₁, d₂, w separated by ',', "
            f"{exp.tolerance.describe('en')} (ρ also as a fraction), e.g. {example}",
        )
        return Statement(text=text, figures=(figure,), answer_format=fmt)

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
                    de="Der größere Fußabdruck zählt: sonst flimmert die Textur (Aliasing) "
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
                substitution=f"⌈{num(lam, lang, places)} + ½⌉ − 1",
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
        return Solution(
            steps=tuple(steps),
            answer_exact=exact_text,
            answer_decimal=canonical_text(exp.values, lang, places),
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
            "Die Detailstufe ist der Logarithmus zur Basis 2 des Skalierungsfaktors: jede "
            "Mip-Map-Stufe halbiert die Texelzahl je Richtung.",
            "The level of detail is the base-2 logarithm of the scale factor: each mip level "
            "halves the texels per direction.",
        ),
        "repeat-ignored": (
            "Die Texturkoordinaten laufen über mehr (oder weniger) als eine Kopie der Textur: "
            "die Texel pro Pixel hängen auch davon ab, wie oft sie sich wiederholt.",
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
            "Das Gewicht λ − ⌊λ⌋ gehört zur gröberen Stufe d₂, nicht zur feineren: bei λ knapp "
            "über d₁ zählt fast nur Stufe d₁.",
            "The weight λ − ⌊λ⌋ belongs to the coarser level d₂, not the finer one: for λ just "
            "above d₁ almost only level d₁ counts.",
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
            de="Jede Stufe der Textur hält ihre Nummer als Wert: gelesen wird also die Stufe "
            "(MIPMAP_NEAREST) bzw. d₁ + w (MIPMAP_LINEAR); λ liefert textureQueryLod. llvmpipe "
            f"rechnet log₂ genähert (bis {MESA_LOD_TOLERANCE} neben log₂ ρ); der Schlüssel "
            "folgt der Formel der Spezifikation.",
            en="Each level of the texture holds its number as its value, so the lookup reads "
            "the level (MIPMAP_NEAREST) or d₁ + w (MIPMAP_LINEAR); textureQueryLod gives λ. "
            f"llvmpipe approximates log₂ (within {MESA_LOD_TOLERANCE} of log₂ ρ); the key "
            "follows the specification's formula.",
        )
    )
