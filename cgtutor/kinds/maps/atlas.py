"""Exercise kind ``atlas``: a sub-texture in a texture atlas (docs/conventions.md §7 "Texture
atlas"; OpenGL 4.6 §8.14.2 for the texel selection, §8.14.4 for the mip-maps).

A sub-texture at the texel offset (u₀, v₀) with w × h texels lies in a W × H atlas. The
question: where does the sub-texture's (u, v) land in the atlas, u' = (u₀ + u·w)/W,
v' = (v₀ + v·h)/H; which atlas texel GL_NEAREST reads there (i, j) = (⌊u'·W⌋, ⌊v'·H⌋), after
the wrap mode, which acts on the whole atlas; which columns i₀, i₁ = i₀ + 1 and rows j₀,
j₁ = j₀ + 1 GL_LINEAR blends (i₀ = ⌊u'·W − ½⌋), so that at the sub-texture's border it reads
the neighbour (bleeding); and, with a padding of p texels around the sub-texture, how many mip
levels from level 0 on hold only the sub-texture and its padding
(:func:`cgtutor.math.atlas.clean_mip_levels`). A coordinate outside [0, 1] under GL_REPEAT shows
that the wrap mode does not repeat the sub-texture.

Parameters (JSON/TOML form, as :meth:`AtlasKind.validate` returns them)::

    atlas  = [256, 256]        # W, H in texels (powers of two when padding is asked)
    offset = [64, 128]         # u₀, v₀: the sub-texture's first texel (whole numbers)
    size   = [32, 32]          # w, h in texels; the sub-texture lies inside the atlas
    uv     = ["0.01", "0.5"]   # (u, v) of the sub-texture (exact numbers, |u|, |v| ≤ 16)
    wrap   = "GL_CLAMP_TO_EDGE"    # optional: GL_REPEAT, GL_MIRRORED_REPEAT, GL_CLAMP_TO_EDGE
    padding = 2                # optional: asks the clean mip levels
    tolerance = { places = 4 }     # optional (default: 4 decimal places)

The answer, in rows: ``u' v'; i j; i₀ i₁ j₀ j₁`` and ``; D`` when the padding is given. The parts
build on each other (u', v' → the texels): a texel computed correctly from the student's own
u', v' earns its credit (:meth:`AtlasKind.follow_through`).
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance, format_number, fraction_text
from cgtutor.errors import AnswerFormatError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import Expected, Given, Misconception, Number, Solution, Step, TutorStep, tr
from cgtutor.kinds.text import num, paren, point_text
from cgtutor.math import atlas as am
from cgtutor.math.texture import Wrap, wrap_coord_exact, wrap_index_exact

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison

FIELDS = ("atlas", "offset", "size", "uv", "wrap", "padding", "tolerance")
MAX_ATLAS = 8192
#: |u|, |v| allowed in a sheet.
MAX_UV = 16
MAX_PADDING = 64
WRAPS = (Wrap.CLAMP_TO_EDGE, Wrap.REPEAT, Wrap.MIRRORED_REPEAT)
DEFAULT_WRAP = Wrap.CLAMP_TO_EDGE
DEFAULT_TOLERANCE = Tolerance.places(4)
#: Generated atlases, sub-texture sides, offset grid, paddings.
GEN_ATLAS = (64, 128, 256)
GEN_SIDES = (8, 16, 32)
GEN_GRIDS = (2, 4, 8, 16)
GEN_PADDINGS = (0, 1, 2, 3, 4)
#: One variant in GEN_PADDING_ONE_IN asks no padding question; one in GEN_OUTSIDE_ONE_IN has a
#: coordinate outside [0, 1] under GL_REPEAT or GL_MIRRORED_REPEAT.
GEN_NO_PADDING_ONE_IN = 3
GEN_OUTSIDE_ONE_IN = 3
#: Generated (u, v) in hundredths.
GEN_HUNDREDTHS = 100
MAX_TRIES = 400
REQUIRED = frozenset(
    {"no-offset", "no-scale", "offset-not-divided", "texel-off-by-one", "linear-no-half"}
)
UV_MISTAKES = ("no-offset", "no-scale", "offset-not-divided", "repeat-in-subtexture")
NEAREST_MISTAKES = ("texel-off-by-one",)
LINEAR_MISTAKES = ("linear-no-half", "linear-inside")
MIP_MISTAKES = ("mip-all-clean", "alignment-ignored")
#: Named beyond those (issue 21): they may give another mistake's answer (then grading names
#: every one), so the generator does not judge its variants by them.
UV_FINER = ("size-swapped",)
NEAREST_FINER = ("texel-round", "subtexture-indices")
LINEAR_FINER = ("subtexture-indices",)
MIP_FINER = ("levels-after-base",)

STEP_TITLES = {
    "uv": ("Atlas-Koordinaten (u', v')", "Atlas coordinates (u', v')"),
    "nearest": ("Texel (i, j) bei GL_NEAREST", "Texel (i, j) under GL_NEAREST"),
    "linear": ("Spalten i₀, i₁ und Zeilen j₀, j₁ bei GL_LINEAR",
               "Columns i₀, i₁ and rows j₀, j₁ under GL_LINEAR"),
    "mip": ("Mip-Map-Stufen D ohne Einmischung", "Clean mip levels D"),
    "answer": ("Ergebnis", "Result"),
}  # fmt: skip
STEP_LABELS = {
    "uv": ("u'", "v'"),
    "nearest": ("i", "j"),
    "linear": ("i0", "i1", "j0", "j1"),
    "mip": ("D",),
}
STEP_AFTER = {"uv": (), "nearest": ("uv",), "linear": ("uv",), "mip": ()}


class _Ex:
    def __init__(self, params: Mapping[str, Any]) -> None:
        self.big = (int(params["atlas"][0]), int(params["atlas"][1]))
        self.off = (int(params["offset"][0]), int(params["offset"][1]))
        self.size = (int(params["size"][0]), int(params["size"][1]))
        self.uv = (schema.exact(params["uv"][0]), schema.exact(params["uv"][1]))
        self.wrap = Wrap.parse(params.get("wrap", str(DEFAULT_WRAP)))
        self.padding: int | None = (
            int(params["padding"]) if params.get("padding") is not None else None
        )
        self.tol = schema.tolerance_of(params, DEFAULT_TOLERANCE)

    def names(self) -> tuple[str, ...]:
        base = ("uv", "nearest", "linear")
        return (*base, "mip") if self.padding is not None else base


def _sub_wrap(u: Fraction, mode: Wrap) -> Fraction:
    """The 'repeat-in-subtexture' mistake: the wrap mode applied to u within the sub-texture."""
    f = math.floor(u)
    if mode is Wrap.REPEAT:
        return u - f
    if mode is Wrap.MIRRORED_REPEAT:
        return u - f if f % 2 == 0 else 1 - (u - f)
    return min(max(u, Fraction(0)), Fraction(1))


def _uv(ex: _Ex, code: str | None = None) -> tuple[Fraction, Fraction] | None:
    out = []
    for a in (0, 1):
        u, u0, w, big = ex.uv[a], ex.off[a], ex.size[a], ex.big[a]
        if code == "no-offset":
            out.append(u * w / big)
        elif code == "no-scale":
            out.append((u0 + u) / big)
        elif code == "offset-not-divided":
            out.append(u0 + u * w / big)
        elif code == "size-swapped":
            out.append((u0 + u * ex.size[1 - a]) / big)
        elif code == "repeat-in-subtexture":
            if ex.wrap is Wrap.CLAMP_TO_EDGE or 0 <= u <= 1:
                out.append(am.atlas_coord(u, u0, w, big))
            else:
                out.append(am.atlas_coord(_sub_wrap(u, ex.wrap), u0, w, big))
        else:
            out.append(am.atlas_coord(u, u0, w, big))
    pair = (out[0], out[1])
    if code == "repeat-in-subtexture" and pair == _uv(ex):
        return None
    return pair


def _nearest(ex: _Ex, uv: Sequence[Fraction], code: str | None = None) -> tuple[Fraction, ...]:
    out = []
    for a in (0, 1):
        big = ex.big[a]
        if code == "texel-round":  # u'·W rounded, not floored
            half = Fraction(1, 2)
            if ex.wrap is Wrap.MIRRORED_REPEAT:
                m = wrap_coord_exact(Fraction(uv[a]), ex.wrap, big)
                i = min(max(math.floor(m * big + half), 0), big - 1)
            else:
                i = wrap_index_exact(math.floor(Fraction(uv[a]) * big + half), big, ex.wrap)
        elif code == "subtexture-indices":  # the index within the sub-texture
            w = ex.size[a]
            i = min(max(math.floor(ex.uv[a] * w), 0), w - 1)
        else:
            i = am.nearest_texel(Fraction(uv[a]), big, ex.wrap)
        out.append(Fraction(i + 1 if code == "texel-off-by-one" else i))
    return tuple(out)


def _linear(
    ex: _Ex, uv: Sequence[Fraction], code: str | None = None
) -> tuple[Fraction, ...] | None:
    out: list[Fraction] = []
    for a in (0, 1):
        big = ex.big[a]
        if code == "subtexture-indices":  # the pair within the sub-texture
            w = ex.size[a]
            f = math.floor(ex.uv[a] * w - Fraction(1, 2))
            i0, i1 = min(max(f, 0), w - 1), min(max(f + 1, 0), w - 1)
        elif code == "linear-no-half":  # the sample point taken half a texel too far down
            i0, i1 = am.linear_texels(Fraction(uv[a]) + Fraction(1, 2 * big), big, ex.wrap)
        else:
            i0, i1 = am.linear_texels(Fraction(uv[a]), big, ex.wrap)
            if code == "linear-inside":
                lo, hi = ex.off[a], ex.off[a] + ex.size[a] - 1
                i0, i1 = min(max(i0, lo), hi), min(max(i1, lo), hi)
        out.extend((Fraction(i0), Fraction(i1)))
    return tuple(out)


def _mip(ex: _Ex, code: str | None = None) -> tuple[Fraction, ...]:
    assert ex.padding is not None
    total = am.mip_levels(*ex.big)
    if code == "mip-all-clean":
        return (Fraction(total),)
    if code == "alignment-ignored":
        return (Fraction(am.padding_only_levels(ex.padding, total)),)
    if code == "levels-after-base":
        return (Fraction(am.clean_mip_levels(ex.off, ex.size, ex.big, ex.padding) - 1),)
    return (Fraction(am.clean_mip_levels(ex.off, ex.size, ex.big, ex.padding)),)


class _Plan:
    """Each step's value from the earlier values used (the student's own where given), and
    (``mistakes``) the mistakes' values at each step."""

    def __init__(
        self, ex: _Ex, given: Given | None = None, code: str | None = None, mistakes: bool = True
    ) -> None:
        g = {k: [Fraction(x) for x in v] for k, v in (given or {}).items()}
        self.values: dict[str, tuple[Fraction, ...]] = {}
        self.wrong: dict[str, list[tuple[str, tuple[Fraction, ...]]]] = {}
        self.ok = True
        uv = _uv(ex, code if code in UV_MISTAKES + UV_FINER else None)
        if uv is None:
            self.ok = False
            return
        self.values["uv"] = uv
        if mistakes:
            self.wrong["uv"] = [(c, v) for c in UV_MISTAKES if (v := _uv(ex, c)) is not None]
        own = g.get("uv")
        uv_u = tuple(own) if own is not None and len(own) == 2 else uv
        near = code if code in NEAREST_MISTAKES + NEAREST_FINER else None
        self.values["nearest"] = _nearest(ex, uv_u, near)
        if mistakes:
            self.wrong["nearest"] = [(c, _nearest(ex, uv_u, c)) for c in NEAREST_MISTAKES]
        lin = _linear(ex, uv_u, code if code in LINEAR_MISTAKES + LINEAR_FINER else None)
        assert lin is not None
        self.values["linear"] = lin
        if mistakes:
            self.wrong["linear"] = [
                (c, lv) for c in LINEAR_MISTAKES if (lv := _linear(ex, uv_u, c))
            ]
        if ex.padding is not None:
            self.values["mip"] = _mip(ex, code if code in MIP_MISTAKES + MIP_FINER else None)
            if mistakes:
                self.wrong["mip"] = [(c, _mip(ex, c)) for c in MIP_MISTAKES]

    def answer(self, ex: _Ex) -> tuple[Fraction, ...]:
        return tuple(v for n in ex.names() for v in self.values[n])


def _expected_of(ex: _Ex, names: Sequence[str], values: Sequence[Number]) -> Expected:
    """The key of the steps ``names``: (u, v) to the places, texel indices and levels as whole
    numbers, a row per step."""
    n_uv = 2 if names[0] == "uv" else 0
    rows = [STEP_LABELS[n] for n in names]
    n_whole = sum(map(len, rows)) - n_uv
    return kit.rows_expected(values, rows, ex.tol, ("number",) * n_uv + ("whole",) * n_whole)


def _raw_misconceptions(ex: _Ex, finer: bool = False) -> list[Misconception]:
    """The mistakes the generator keeps apart, or (``finer``) those named beyond them."""
    if finer:
        codes = [*UV_FINER, *dict.fromkeys((*NEAREST_FINER, *LINEAR_FINER))]
        if ex.padding is not None:
            codes += MIP_FINER
    else:
        codes = [*UV_MISTAKES, *NEAREST_MISTAKES, *LINEAR_MISTAKES]
        if ex.padding is not None:
            codes += MIP_MISTAKES
    return kit.planned_mistakes(codes, lambda c: _Plan(ex, code=c, mistakes=False), ex)


class AtlasKind(kb.Kind):
    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    def generate(self, rng: random.Random) -> dict[str, Any]:
        outside = rng.randint(1, GEN_OUTSIDE_ONE_IN) == 1
        ask_mip = rng.randint(1, GEN_NO_PADDING_ONE_IN) != 1
        for _ in range(MAX_TRIES):
            big = rng.choice(GEN_ATLAS)
            size = [rng.choice(GEN_SIDES), rng.choice(GEN_SIDES)]
            pad = rng.choice(GEN_PADDINGS) if ask_mip else 0
            grid = rng.choice(GEN_GRIDS)
            off = []
            for a in (0, 1):
                lo, hi = pad, big - size[a] - pad
                cells = [k for k in range(0, big, grid) if lo <= k <= hi]
                if not cells:
                    break
                off.append(rng.choice(cells))
            if len(off) != 2:
                continue
            uv: list[Fraction] = []
            for a in (0, 1):
                w = size[a]
                how = rng.randint(0, 2)
                if outside and a == 0:
                    k = rng.choice((rng.randint(-60, -5), rng.randint(105, 160)))
                elif how == 0:  # within half a texel of the lower border: GL_LINEAR bleeds
                    k = rng.randint(1, max(1, (GEN_HUNDREDTHS - 1) // (2 * w)))
                elif how == 1:  # near the upper border
                    k = GEN_HUNDREDTHS - rng.randint(1, max(1, (GEN_HUNDREDTHS - 1) // (2 * w)))
                else:
                    k = rng.randint(10, 90)
                uv.append(Fraction(k, GEN_HUNDREDTHS))
            params: dict[str, Any] = {
                "atlas": [big, big],
                "offset": off,
                "size": size,
                "uv": [schema.to_json_number(x) for x in uv],
                "wrap": str(rng.choice((Wrap.REPEAT, Wrap.MIRRORED_REPEAT)))
                if outside
                else str(DEFAULT_WRAP),
            }
            if ask_mip:
                params["padding"] = pad
            ex = _Ex(params)
            # stay off texel boundaries (NEAREST and LINEAR), where float32 could decide
            coords = _uv(ex)
            assert coords is not None
            if any((c * b).denominator == 1 or (c * b - Fraction(1, 2)).denominator == 1
                   for c, b in zip(coords, ex.big, strict=True)):  # fmt: skip
                continue
            required = set(REQUIRED)
            if outside:
                required.add("repeat-in-subtexture")
            if ask_mip:
                required.add("mip-all-clean")
            if self.teaching(params, required):
                return params
        return {  # pragma: no cover
            "atlas": [256, 256], "offset": [64, 128], "size": [32, 32], "uv": ["0.01", "0.5"],
            "wrap": str(DEFAULT_WRAP), "padding": 2,
        }  # fmt: skip

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        schema.no_unknown(params, FIELDS, exercise=exercise)

        def ints(name: str, lo: int) -> list[int]:
            raw = schema.require(params, name, exercise=exercise)
            schema.sized(raw, 2, "expected a list of two whole numbers",
                         "erwartet wird eine Liste aus zwei ganzen Zahlen",
                         exercise=exercise, field=name)  # fmt: skip
            return [
                schema.integer(v, exercise=exercise, field=f"{name}[{i}]", minimum=lo,
                               maximum=MAX_ATLAS)
                for i, v in enumerate(raw)
            ]  # fmt: skip

        big, off, size = ints("atlas", 1), ints("offset", 0), ints("size", 1)
        for a in (0, 1):
            if off[a] + size[a] > big[a]:
                raise SheetError(
                    f"the sub-texture reaches past the atlas (offset + size > {big[a]})",
                    exercise=exercise,
                    field=f"size[{a}]",
                    message_de="die Teiltextur reicht über den Texturatlas hinaus (Versatz + "
                    f"Größe > {big[a]})",
                )
        uv = schema.vector(schema.require(params, "uv", exercise=exercise), 2, exercise=exercise,
                           field="uv")  # fmt: skip
        schema.bounded(uv, MAX_UV, "u and v", "u und v", exercise=exercise, field="uv")
        try:
            wrap = Wrap.parse(params.get("wrap", str(DEFAULT_WRAP)))
        except AnswerFormatError as e:
            raise SheetError(
                str(e), exercise=exercise, field="wrap", message_de=e.message_de
            ) from None
        if wrap not in WRAPS:
            raise SheetError(
                f"the wrap mode must be one of {', '.join(str(w) for w in WRAPS)} (a border "
                "colour has no texel index)",
                exercise=exercise,
                field="wrap",
                message_de="der Wrap-Modus muss einer der Werte "
                f"{', '.join(str(w) for w in WRAPS)} sein (eine Randfarbe hat keinen "
                "Texelindex)",
            )
        out: dict[str, Any] = {
            "atlas": big,
            "offset": off,
            "size": size,
            "uv": [schema.to_json_number(c) for c in uv],
            "wrap": str(wrap),
        }
        if params.get("padding") is not None:
            pad = schema.integer(params["padding"], exercise=exercise, field="padding",
                                 minimum=0, maximum=MAX_PADDING)  # fmt: skip
            for side in big:
                if side & (side - 1):
                    raise SheetError(
                        "mip-mapped atlas sides must be powers of two", exercise=exercise,
                        field="atlas",
                        message_de="die Seiten eines Texturatlas mit Mip-Maps müssen "
                        "Zweierpotenzen sein",)  # fmt: skip
            out["padding"] = pad
        if params.get("tolerance") is not None:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=exercise)
        return out

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        ex = _Ex(params)
        exp = _expected_of(ex, ex.names(), _Plan(ex, mistakes=False).answer(ex))
        kept = kb.keep_distinct(exp, _raw_misconceptions(ex))
        return exp, tuple(kb.add_distinct(exp, kept, _raw_misconceptions(ex, finer=True)))

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (UV_FINER, NEAREST_FINER, LINEAR_FINER, MIP_FINER) may
        coincide with them."""
        return kb.keep_distinct(self.expected(params), _raw_misconceptions(_Ex(params)))

    #: follow_through gives values for every answer of the key's length
    FOLLOWS = True

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[Number | None] | None:
        """The texels from the student's own u', v' (the padding question stands alone)."""
        ex = _Ex(params)
        plan = _Plan(ex, {"uv": list(given[:2])}, mistakes=False)
        out: list[Number | None] = [None, None, *plan.values["nearest"], *plan.values["linear"]]
        if ex.padding is not None:
            out.append(None)
        return out

    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        """``uv`` (u', v'), ``nearest`` (i, j), ``linear`` (i₀ i₁ j₀ j₁), ``mip`` (D, when the
        padding is given) and the whole answer (``answer``); the texels follow from the
        student's own u', v'."""
        ex = _Ex(params)
        right = _Plan(ex)
        plan = _Plan(ex, given) if given else right
        out: list[TutorStep] = []
        for name in ex.names():
            exp = _expected_of(ex, (name,), plan.values[name])
            key = right.values[name]
            cands = plan.wrong[name]
            out.append(kit.tutor_step(name, STEP_TITLES[name], exp, key, cands, STEP_AFTER[name]))
        full, wrong = self.solve(params)
        exp = _expected_of(ex, ex.names(), plan.answer(ex))
        final = kb.step_mistakes(exp, full.values, [(m.code, m.values) for m in wrong])
        out.append(
            TutorStep(
                name="answer", title_de=STEP_TITLES["answer"][0], title_en=STEP_TITLES["answer"][1],
                expected=exp, key=full.values, mistakes=final, after=ex.names(),
            )
        )  # fmt: skip
        return tuple(out)

    # -- texts ------------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        ex = _Ex(params)
        (big_w, big_h), (u0, v0), (w, h) = ex.big, ex.off, ex.size
        uv = point_text(ex.uv, lang)
        text = tr(
            lang,
            de=f"Ein Texturatlas ist {big_w}×{big_h} Texel groß. Eine Teiltextur von {w}×{h} "
            f"Texeln beginnt bei Texel ({u0}; {v0}) (Spalte, Zeile). Der Sampler verwendet "
            f"{ex.wrap}. Gegeben sind die Texturkoordinaten (u, v) = {uv} bezüglich der "
            "Teiltextur. Berechnen Sie "
            "die Atlas-Koordinaten (u', v'), das Texel (i, j) des Atlas, das GL_NEAREST liest, "
            "und die Spalten i₀, i₁ = i₀ + 1 und Zeilen j₀, j₁ = j₀ + 1, die GL_LINEAR mischt.",
            en=f"A texture atlas is {big_w}×{big_h} texels. A sub-texture of {w}×{h} texels "
            f"starts at texel ({u0}, {v0}) (column, row). The sampler uses {ex.wrap}. For the "
            f"sub-texture's texture coordinates (u, v) = {uv}: compute the atlas coordinates "
            "(u', v'), the atlas texel (i, j) GL_NEAREST reads, and the columns i₀, i₁ = i₀ + 1 "
            "and rows j₀, j₁ = j₀ + 1 GL_LINEAR blends.",
        )
        if ex.padding is not None:
            text += " " + tr(
                lang,
                de=f"Um die Teiltextur liegt ein Rand (Padding) von {ex.padding} Texeln, die "
                "zu ihr gehören (ihre Randtexel wiederholt). Die Mip-Map-Stufen entstehen mit dem "
                "2×2-Boxfilter. Für wie viele Stufen D (ab Stufe 0 gezählt) enthält jedes Texel, "
                "das die Teiltextur überdeckt, ausschließlich Texel der Teiltextur oder ihres "
                "Rands?",
                en=f"Around the sub-texture lies a padding of {ex.padding} texels that belong to "
                "it (its edge texels repeated). The mip levels are built with the 2×2 box "
                "filter. How many levels D, from level 0 on, hold in every texel that covers the "
                "sub-texture only texels of the sub-texture or its padding?",
            )
        desc = ex.tol.describe(lang)
        shape = "u' v'; i j; i₀ i₁ j₀ j₁" + ("; D" if ex.padding is not None else "")
        eg = (
            "9/32 0,5; 72 128; 71 72 127 128" if lang == "de" else "9/32 0.5; 72 128; 71 72 127 128"
        )
        if ex.padding is not None:
            eg += "; 3"
        fmt = tr(
            lang,
            de=f"Antwort: {shape}, Zeilen durch „;“ getrennt; u', v' exakt (als Bruch) oder "
            f"{desc}, die Indizes als ganze Zahlen, z. B. {eg}",
            en=f"Answer: {shape}, rows separated by ';'; u', v' exact (as fractions) or {desc}, "
            f"the indices as whole numbers, e.g. {eg}",
        )
        fig = kb.Figure(
            "table",
            {
                "header": ["", "W/H", tr(lang, de="Versatz", en="offset"),
                           tr(lang, de="Größe", en="size"), "u/v"],
                "rows": [
                    ["s", str(big_w), str(u0), str(w), num(ex.uv[0], lang)],
                    ["t", str(big_h), str(v0), str(h), num(ex.uv[1], lang)],
                ],
            },
            caption=tr(lang, de="Atlas und Teiltextur", en="Atlas and sub-texture"),
        )  # fmt: skip
        return kb.Statement(text=text, figures=(fig,), answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        ex = _Ex(params)
        plan = _Plan(ex, mistakes=False)
        places = ex.tol.canonical_places()
        (big_w, big_h), (u0, v0), (w, h) = ex.big, ex.off, ex.size
        u1, v1 = plan.values["uv"]

        def dec(x: Fraction) -> str:
            return format_number(x, places if places is not None else 4, lang)

        steps = [
            Step(
                title=tr(lang, de=STEP_TITLES["uv"][0], en=STEP_TITLES["uv"][1]),
                formula="u' = (u₀ + u·w)/W, v' = (v₀ + v·h)/H",
                formula_tex=r"u'=\frac{u_0+u\,w}{W},\ v'=\frac{v_0+v\,h}{H}",
                substitution=f"u' = ({u0} + {paren(ex.uv[0], lang)}·{w})/{big_w}, "
                f"v' = ({v0} + {paren(ex.uv[1], lang)}·{h})/{big_h}",
                exact=f"u' = {fraction_text(u1)}, v' = {fraction_text(v1)}",
                decimal=f"u' ≈ {dec(u1)}, v' ≈ {dec(v1)}",
                note=tr(
                    lang,
                    de="Der Versatz ist in Texeln angegeben und wird ebenfalls durch W (bzw. H) "
                    "geteilt.",
                    en="The offset is given in texels and is divided by W (or H) too.",
                ),
            )
        ]
        i, j = plan.values["nearest"]
        inside = all(
            ex.off[a] <= int(plan.values["nearest"][a]) < ex.off[a] + ex.size[a] for a in (0, 1)
        )
        steps.append(
            Step(
                title=tr(lang, de=STEP_TITLES["nearest"][0], en=STEP_TITLES["nearest"][1]),
                formula=f"i = ⌊u'·W⌋, j = ⌊v'·H⌋ ({ex.wrap} " + tr(lang, de="auf dem Atlas)",
                                                               en="on the atlas)"),
                substitution=f"⌊{num(u1 * big_w, lang)}⌋, ⌊{num(v1 * big_h, lang)}⌋",
                exact=f"({int(i)}, {int(j)})",
                note=tr(
                    lang,
                    de="Das Texel liegt in der Teiltextur." if inside else
                    "Das Texel liegt außerhalb der Teiltextur: Der Wrap-Modus wirkt auf den "
                    "ganzen Atlas, nicht auf die Teiltextur (GL_REPEAT wiederholt sie nicht).",
                    en="The texel lies in the sub-texture." if inside else
                    "The texel lies outside the sub-texture: the wrap mode acts on the whole "
                    "atlas, not on the sub-texture (GL_REPEAT does not repeat it).",
                ),
            )
        )  # fmt: skip
        i0, i1, j0, j1 = (int(x) for x in plan.values["linear"])
        bleed = not (u0 <= i0 and i1 < u0 + w and v0 <= j0 and j1 < v0 + h)
        steps.append(
            Step(
                title=tr(lang, de=STEP_TITLES["linear"][0], en=STEP_TITLES["linear"][1]),
                formula="i₀ = ⌊u'·W − ½⌋, i₁ = i₀ + 1, j₀ = ⌊v'·H − ½⌋, j₁ = j₀ + 1",
                substitution=f"⌊{num(u1 * big_w - Fraction(1, 2), lang)}⌋, "
                f"⌊{num(v1 * big_h - Fraction(1, 2), lang)}⌋",
                exact=f"{i0} {i1}; {j0} {j1}",
                note=tr(
                    lang,
                    de=f"GL_LINEAR liest ein Texel außerhalb der Teiltextur (Spalten {u0} bis "
                    f"{u0 + w - 1}, Zeilen {v0} bis {v0 + h - 1}): Texel der Umgebung im Atlas "
                    "werden eingemischt (Texture Bleeding)."
                    if bleed else "Alle vier Texel liegen in der Teiltextur.",
                    en=f"GL_LINEAR reads a texel outside the sub-texture (columns {u0} to "
                    f"{u0 + w - 1}, rows {v0} to {v0 + h - 1}): the neighbours bleed in."
                    if bleed else "All four texels lie in the sub-texture.",
                ),
            )
        )  # fmt: skip
        if ex.padding is not None:
            total = am.mip_levels(*ex.big)
            d_clean = int(plan.values["mip"][0])
            parts = []
            for d in range(min(total, d_clean + 1)):
                ok = all(am.level_clean(d, ex.off[a], ex.size[a], ex.padding, ex.big[a])
                         for a in (0, 1))  # fmt: skip
                size = 1 << d
                parts.append(
                    tr(lang, de=f"Stufe {d} (Blöcke {size}×{size}): ", en=f"level {d} "
                       f"(blocks {size}×{size}): ")
                    + (tr(lang, de="ohne Einmischung", en="clean") if ok else
                       tr(lang, de="mischt Nachbarn ein", en="mixes in neighbours"))
                )  # fmt: skip
            steps.append(
                Step(
                    title=tr(lang, de=STEP_TITLES["mip"][0], en=STEP_TITLES["mip"][1]),
                    formula=tr(
                        lang,
                        de="Stufe d ohne Einmischung ⇔ jeder 2^d-Block über der Teiltextur liegt "
                        "in [u₀ − p; u₀ + w + p) (und ebenso für v)",
                        en="level d clean ⇔ every 2^d block over the sub-texture lies within "
                        "[u₀ − p, u₀ + w + p) (and likewise for v)",
                    ),
                    substitution="; ".join(parts),
                    exact=str(d_clean),
                    note=tr(
                        lang,
                        de="Entscheidend ist auch die Ausrichtung: Versatz und Größe als "
                        "Vielfache von 2^d halten die Blöcke von Stufe d in der Teiltextur.",
                        en="The alignment matters too: offset and size that are multiples of "
                        "2^d keep level d's blocks inside the sub-texture.",
                    ),
                )
            )
        exp = self.expected(params)
        return Solution(
            steps=tuple(steps),
            answer_exact=f"{fraction_text(u1)} {fraction_text(v1)}; {int(i)} {int(j)}; "
            f"{i0} {i1} {j0} {j1}"
            + (f"; {int(plan.values['mip'][0])}" if ex.padding is not None else ""),
            answer_decimal=exp.text_for(exp.values, lang),
        )


KIND = AtlasKind(
    name="atlas",
    title_de="Texturatlas: Koordinaten, Texel und Texture Bleeding",
    title_en="Texture atlas: coordinates, texels and bleeding",
    messages={
        "no-offset": (
            "Der Versatz (u₀, v₀) der Teiltextur fehlt: u' = (u₀ + u·w)/W.",
            "The sub-texture's offset (u₀, v₀) is missing: u' = (u₀ + u·w)/W.",
        ),
        "no-scale": (
            "u wurde nicht mit der Größe der Teiltextur skaliert: u läuft über w Texel, nicht "
            "über eines.",
            "u was not scaled by the sub-texture's size: u runs over w texels, not one.",
        ),
        "offset-not-divided": (
            "Der Versatz ist in Texeln angegeben und muss ebenfalls durch W (bzw. H) geteilt "
            "werden; Atlas-Koordinaten liegen in [0; 1].",
            "The offset is given in texels and must be divided by W (or H) as well; atlas "
            "coordinates lie in [0, 1].",
        ),
        "texel-off-by-one": (
            "Der Texelindex ist um eins verschoben: GL_NEAREST nimmt ⌊u'·W⌋, gezählt ab 0.",
            "The texel index is off by one: GL_NEAREST takes ⌊u'·W⌋, counted from 0.",
        ),
        "linear-no-half": (
            "Bei GL_LINEAR fehlt die halbe Texelverschiebung: Die Texelmitten liegen bei "
            "(i + ½)/W, also i₀ = ⌊u'·W − ½⌋.",
            "GL_LINEAR's half-texel shift is missing: texel centres lie at (i + ½)/W, so "
            "i₀ = ⌊u'·W − ½⌋.",
        ),
        "linear-inside": (
            "GL_LINEAR weiß nichts von der Teiltextur: Am Rand mischt es das Nachbartexel des "
            "Atlas ein (Texture Bleeding).",
            "GL_LINEAR knows nothing of the sub-texture: at its border it blends in the atlas's "
            "neighbouring texel (bleeding).",
        ),
        "repeat-in-subtexture": (
            "Der Wrap-Modus wurde auf die Teiltextur angewandt: Er wirkt auf die "
            "Atlas-Koordinaten, GL_REPEAT wiederholt also den ganzen Atlas, nicht die "
            "Teiltextur.",
            "The wrap mode was applied to the sub-texture: it acts on the atlas coordinates, so "
            "GL_REPEAT repeats the whole atlas, not the sub-texture.",
        ),
        "mip-all-clean": (
            "Nicht jede Mip-Map-Stufe bleibt ohne Einmischung: Ein Texel der Stufe d mittelt einen "
            "2^d×2^d-Block, der über den Rand der Teiltextur hinausreichen kann.",
            "Not every mip level stays clean: a texel of level d averages a 2^d×2^d block, "
            "which can reach past the sub-texture's border.",
        ),
        "alignment-ignored": (
            "Nur der Rand (Padding) wurde berücksichtigt: Die Blöcke der Stufe d beginnen bei "
            "Vielfachen von 2^d, auf die Lage der Teiltextur kommt es also auch an.",
            "Only the padding was taken into account: the blocks of level d start at multiples "
            "of 2^d, so the sub-texture's position matters as well.",
        ),
        "size-swapped": (
            "Breite und Höhe der Teiltextur sind vertauscht: u läuft über die w Spalten, v "
            "über die h Zeilen.",
            "The sub-texture's width and height are swapped: u runs over its w columns, v over "
            "its h rows.",
        ),
        "texel-round": (
            "Der Texelindex wurde gerundet: GL_NEAREST nimmt ⌊u'·W⌋, also abrunden.",
            "The texel index was rounded: GL_NEAREST takes ⌊u'·W⌋, i.e. rounds down.",
        ),
        "subtexture-indices": (
            "Die Indizes sind die der Teiltextur; gefragt sind die Texel des Atlas, den der "
            "Sampler liest: i = ⌊u'·W⌋ mit den Atlas-Koordinaten, ab dem Anfang des Atlas "
            "gezählt.",
            "These are the sub-texture's indices; asked are the atlas texels the sampler "
            "reads: i = ⌊u'·W⌋ from the atlas coordinates, counted from the atlas's start.",
        ),
        "levels-after-base": (
            "Stufe 0 fehlt in der Zählung: D zählt die Stufen ohne Einmischung ab Stufe 0 mit.",
            "Level 0 is missing from the count: D counts the clean levels from level 0 on.",
        ),
    },
)


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    """The atlas texels the driver reads: an atlas whose texels hold their own column (row),
    sampled at u' (v') with GL_NEAREST; GL_LINEAR's pair from the blend of a texture holding
    column indices (the two texels and the weight give back i₀ when the weight is not 0)."""
    import numpy as np

    from cgtutor.gl.render import sample_texture
    from cgtutor.math.texture import linear_texels_exact

    ex = _Ex(params)
    plan = _Plan(ex, mistakes=False)
    uv = plan.values["uv"]
    for a, name in ((0, "i"), (1, "j")):
        big = ex.big[a]
        tex = np.arange(big, dtype=np.float32).reshape(1, big)
        got = sample_texture(tex, [float(uv[a])], [0.5], wrap_s=str(ex.wrap),
                             wrap_t="GL_CLAMP_TO_EDGE", filter="GL_NEAREST")  # fmt: skip
        key = int(plan.values["nearest"][a])
        gl = int(round(float(np.ravel(got)[0])))
        out.rows.append((f"GL_NEAREST {name}", str(key), str(gl), key == gl))
        # GL_LINEAR on texels holding their own index: (1 − α)·i₀ + α·i₁
        i0, i1, alpha = linear_texels_exact(uv[a], big, ex.wrap)
        blend = (1 - alpha) * i0 + alpha * i1
        got = sample_texture(tex, [float(uv[a])], [0.5], wrap_s=str(ex.wrap),
                             wrap_t="GL_CLAMP_TO_EDGE", filter="GL_LINEAR")  # fmt: skip
        val = float(np.ravel(got)[0])
        out.rows.append((f"GL_LINEAR {name}₀ {name}₁", f"{i0} {i1} (α = {num(alpha, lang)})",
                         f"{val:.4f}", abs(val - float(blend)) <= 1e-3))  # fmt: skip
    out.notes.append(
        tr(
            lang,
            de="Der Treiber wendet den Wrap-Modus auf den ganzen Atlas an (docs/conventions.md "
            "§7); er rechnet in float32.",
            en="The driver applies the wrap mode to the whole atlas (docs/conventions.md §7); "
            "it computes in float32.",
        )
    )
