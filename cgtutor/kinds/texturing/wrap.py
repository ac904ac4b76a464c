"""Exercise kind ``wrap``: which texel GL_NEAREST picks under each wrap mode (conventions §5).

For a texture w texels wide and coordinates s outside [0, 1], name the texel index that
``GL_NEAREST`` selects under GL_REPEAT, GL_MIRRORED_REPEAT, GL_CLAMP_TO_EDGE and
GL_CLAMP_TO_BORDER (and GL_MIRROR_CLAMP_TO_EDGE if asked). docs/conventions.md §5's Mesa table:
w = 4, s = 1.3, −0.2, 2.9, −1.1 gives REPEAT 1 3 3 3, MIRRORED_REPEAT 2 0 3 3,
CLAMP_TO_EDGE 3 0 3 0 and CLAMP_TO_BORDER the border colour four times.

Parameters (JSON/TOML form, as :meth:`WrapKind.validate` returns them)::

    width  = 4                                  # texels, 1..16
    coords = ["1.3", "-0.2", "2.9", "-1.1"]     # s values, read as exact decimals
    modes  = ["GL_REPEAT", "GL_MIRRORED_REPEAT", "GL_CLAMP_TO_EDGE", "GL_CLAMP_TO_BORDER"]
    filter = "GL_NEAREST"                       # the only filter asked (optional)

Coordinates are read exactly (``1.3`` in TOML is 13/10, docs/conventions.md §5 "Decimal input").

Answer: one row per mode (in the order of ``modes``), one texel index per coordinate; rows
separated by ``;`` or new lines. The border colour is written ``border`` (German ``Rand``; the
short forms ``b`` and ``r`` and the number ``-1`` are accepted too). In the answer key the
border colour is the value −1 (:data:`cgtutor.math.texture.BORDER`). Mirrored modes follow the
coordinate-space rule of ARB_texture_mirrored_repeat (as Mesa does). Each row (one mode) is a
part of the answer: a mistake in one mode's rule costs that row's credit only.

Steps (``practice --steps``, :meth:`WrapKind.steps`): per mode its wrapped coordinates s'
(``repeat_s``, … exact numbers) and then its texels (``repeat_i``, …, from the student's own
s'); GL_CLAMP_TO_BORDER has only ``clamp_to_border_i``; last the whole answer (``answer``).
"""

from __future__ import annotations

import math
import operator
import random
from collections.abc import Callable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Answer, Tolerance, parse_answer
from cgtutor.answers.tokens import parse_tokens
from cgtutor.errors import AnswerFormatError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import Expected, Misconception, Solution, Step, TutorStep, tr
from cgtutor.kinds.text import index_text, num
from cgtutor.math.texture import (
    BORDER,
    Filter,
    Wrap,
    nearest_texel_exact,
    nearest_texel_index_space_exact,
    wrap_coord_exact,
    wrap_index_exact,
)

FIELDS = ("width", "coords", "modes", "filter")
MIN_WIDTH, MAX_WIDTH = 1, 16
MAX_COORDS = 8
#: |s| allowed in sheets.
MAX_COORD = 100
#: The four modes of the slides, the default of ``modes``.
DEFAULT_MODES = (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE, Wrap.CLAMP_TO_BORDER)
MIRRORED_MODES = frozenset({Wrap.MIRRORED_REPEAT, Wrap.MIRROR_CLAMP_TO_EDGE})
#: Generated widths, number of coordinates, and coordinates in tenths. Every generated
#: variant mixes coordinates inside [0, 1] (where the modes agree) with ones outside (where
#: they differ): at least one inside, one negative and one above 1.
GEN_WIDTHS = (2, 3, 4, 5, 6, 8)
GEN_COUNTS = (3, 4)
GEN_TENTHS = (-25, 35)
#: The named mistakes every generated variant shows, each with its own answer
#: ("index-space-mirror" differs only on texel boundaries, which generated variants avoid).
REQUIRED_CODES = frozenset(
    {"repeat-for-mirrored", "clamp-to-border-as-edge", "ceil-not-floor", "negative-mod"}
)
MAX_TRIES = 200
#: Integer answers are compared exactly.
INTEGER_TOLERANCE = Tolerance.absolute(0)

#: Words accepted for "the border colour" (case-insensitive), and the ones written.
BORDER_WORDS = frozenset({"border", "b", "rand", "r"})

#: Answer tokens: everything between separators (whitespace, ',', ';', '/', brackets).

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison


def _index_expected(**fields: Any) -> Expected:
    """The key of a wrap exercise (or step): texel indices, BORDER (−1) written as a word,
    a row per mode."""
    return Expected(formats=("index",) * len(fields["values"]), layout="rows", **fields)


def _border_word(tok: str) -> int | None:
    return BORDER if tok in BORDER_WORDS else None


# --------------------------------------------------------------------------------------------
# the mathematics and the mistakes
# --------------------------------------------------------------------------------------------


def _read(params: Mapping[str, Any]) -> tuple[int, tuple[Fraction, ...], tuple[Wrap, ...]]:
    w = int(params["width"])
    coords = tuple(schema.exact(s) for s in params["coords"])
    modes = tuple(Wrap(m) for m in params.get("modes") or DEFAULT_MODES)
    return w, coords, modes


def _ceil_texel(s: Fraction, w: int, mode: Wrap) -> int:
    """The 'ceil-not-floor' mistake: ⌈s·w⌉ (after mirroring for mirrored modes)."""
    if mode in MIRRORED_MODES:
        return min(max(math.ceil(wrap_coord_exact(s, mode, w) * w), 0), w - 1)
    return wrap_index_exact(math.ceil(s * w), w, mode)


def _negative_mod_texel(s: Fraction, w: int, mode: Wrap) -> int:
    """The 'negative-mod' mistake under REPEAT: the fractional part of a negative s taken
    as the digits after the point (|s| − ⌊|s|⌋, C's fmod without the sign)."""
    a = abs(s)
    return math.floor((a - math.floor(a)) * w)


def _rows(
    w: int,
    coords: Sequence[Fraction],
    modes: Sequence[Wrap],
    rule: Callable[[Fraction, int, Wrap], int],
    applies: Callable[[Wrap], bool] = lambda m: True,
) -> tuple[int, ...]:
    return tuple(
        rule(s, w, m) if applies(m) else nearest_texel_exact(s, w, m) for m in modes for s in coords
    )


Rule = Callable[[Fraction, int, Wrap], int]


def _as_mode(other: Wrap) -> Rule:
    """The mistake of reading with the mode ``other``."""
    return lambda s, n, m: nearest_texel_exact(s, n, other)


#: The named mistakes: code, the texel the mistake gives, the modes it is made under (the
#: right texel under the others); a mistake is named where one of its modes is asked.
RAW_MISTAKES: tuple[tuple[str, Rule, Callable[[Wrap], bool]], ...] = (
    ("repeat-for-mirrored", _as_mode(Wrap.REPEAT), lambda m: m is Wrap.MIRRORED_REPEAT),
    ("clamp-to-border-as-edge", _as_mode(Wrap.CLAMP_TO_EDGE), lambda m: m is Wrap.CLAMP_TO_BORDER),
    ("ceil-not-floor", _ceil_texel, lambda m: True),
    ("negative-mod", _negative_mod_texel, lambda m: m is Wrap.REPEAT),
    ("index-space-mirror", nearest_texel_index_space_exact, lambda m: m in MIRRORED_MODES),
)  # fmt: skip


def _raw_misconceptions(params: Mapping[str, Any]) -> list[Misconception]:
    w, coords, modes = _read(params)
    return [
        Misconception(code, _rows(w, coords, modes, rule, applies))
        for code, rule, applies in RAW_MISTAKES
        if any(applies(m) for m in modes)
    ]


def _rounded_texel(s: Fraction, w: int, mode: Wrap) -> int:
    """The 'rounded-not-floored' mistake: s·w rounded half up (after mirroring)."""
    half = Fraction(1, 2)
    if mode in MIRRORED_MODES:
        return min(max(math.floor(wrap_coord_exact(s, mode, w) * w + half), 0), w - 1)
    return wrap_index_exact(math.floor(s * w + half), w, mode)


def _truncated_texel(s: Fraction, w: int, mode: Wrap) -> int:
    """The 'truncated-toward-zero' mistake: s·w cut toward zero (a C cast)."""
    if mode in MIRRORED_MODES:
        return nearest_texel_exact(s, w, mode)
    return wrap_index_exact(math.trunc(s * w), w, mode)


def _finer_misconceptions(params: Mapping[str, Any]) -> list[Misconception]:
    """The mistakes named after :func:`_raw_misconceptions` (:func:`add_distinct`): the index
    rounded or truncated, the clamp to w, indices from 1, modes taken for one another, the
    mirror's parity swapped."""
    w, coords, modes = _read(params)

    def rows(
        rule: Callable[[Fraction, int, Wrap], int], applies: Callable[[Wrap], bool] = lambda m: True
    ) -> tuple[Fraction, ...]:
        return tuple(Fraction(v) for v in _rows(w, coords, modes, rule, applies))

    def as_mode(mode: Wrap) -> Callable[[Fraction, int, Wrap], int]:
        return lambda s, n, m: nearest_texel_exact(s, n, mode)

    key = rows(nearest_texel_exact)
    out = [
        Misconception("rounded-not-floored", rows(_rounded_texel)),
        Misconception("truncated-toward-zero", rows(_truncated_texel)),
        Misconception("one-based", tuple(v if v == BORDER else v + 1 for v in key)),
    ]
    if Wrap.CLAMP_TO_EDGE in modes:
        out.append(
            Misconception(
                "clamp-to-width",
                rows(
                    lambda s, n, m: math.floor(min(max(s, Fraction(0)), Fraction(1)) * n),
                    lambda m: m is Wrap.CLAMP_TO_EDGE,
                ),  # fmt: skip
            )
        )
        out.append(
            Misconception(
                "edge-as-border",
                rows(as_mode(Wrap.CLAMP_TO_BORDER), lambda m: m is Wrap.CLAMP_TO_EDGE),
            )
        )
    if Wrap.MIRRORED_REPEAT in modes:
        out.append(
            Misconception(
                "mirror-parity",
                rows(
                    lambda s, n, m: nearest_texel_exact(s + 1, n, Wrap.MIRRORED_REPEAT),
                    lambda m: m is Wrap.MIRRORED_REPEAT,
                ),  # fmt: skip
            )
        )
    if Wrap.REPEAT in modes:
        out.append(
            Misconception(
                "clamp-for-repeat", rows(as_mode(Wrap.CLAMP_TO_EDGE), lambda m: m is Wrap.REPEAT)
            )
        )
        out.append(
            Misconception(
                "mirrored-for-repeat",
                rows(as_mode(Wrap.MIRRORED_REPEAT), lambda m: m is Wrap.REPEAT),
            )
        )
    return out


def _expected(params: Mapping[str, Any]) -> Expected:
    w, coords, modes = _read(params)
    values = tuple(Fraction(nearest_texel_exact(s, w, m)) for m in modes for s in coords)
    labels = tuple(f"{m} s={num(s, 'en')}" for m in modes for s in coords)
    rows = (len(coords),) * len(modes) if len(modes) >= 2 else None
    parts = kit.consecutive_parts([len(coords)] * len(modes))
    return _index_expected(
        values=values,
        labels=labels,
        tolerance=INTEGER_TOLERANCE,
        rows=rows,
        integer=True,
        parts=parts,
    )


# --------------------------------------------------------------------------------------------
# steps (practice --steps): per mode the wrapped coordinates s', then the texel indices
# --------------------------------------------------------------------------------------------


def _step_id(m: Wrap) -> str:
    """``GL_MIRRORED_REPEAT`` → ``mirrored_repeat`` (step names ``mirrored_repeat_s``, …)."""
    return str(m).removeprefix("GL_").lower()


def _index_of(sp: Fraction, w: int) -> int:
    """The texel of a wrapped coordinate s' as the worked solution takes it: ⌊s'·w⌋, clamped
    to 0 … w − 1 (only an s' outside [0, 1) needs the clamp)."""
    return min(max(math.floor(sp * w), 0), w - 1)


def _ceil_of(sp: Fraction, w: int, m: Wrap) -> int:
    """The 'ceil-not-floor' mistake from a wrapped coordinate: ⌈s'·w⌉, wrapped as the mode's
    index (REPEAT: modulo w, as :func:`_ceil_texel`; the others clamped)."""
    if m is Wrap.REPEAT:
        return math.ceil(sp * w) % w
    return min(max(math.ceil(sp * w), 0), w - 1)


def _exact(
    wrong: Sequence[tuple[str, Sequence[kb.Number]]],
) -> list[tuple[str, tuple[Fraction, ...]]]:
    """The candidates with their values as Fractions (texel indices are computed as ints)."""
    return [(code, tuple(Fraction(v) for v in values)) for code, values in wrong]


def _mode_name(m: Wrap) -> str:
    return str(m)


# --------------------------------------------------------------------------------------------
# the kind
# --------------------------------------------------------------------------------------------


class WrapKind(kb.Kind):
    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    def generate(self, rng: random.Random) -> dict[str, Any]:
        for _ in range(MAX_TRIES):
            w = rng.choice(GEN_WIDTHS)
            n = rng.choice(GEN_COUNTS)
            tenths = [rng.randint(*GEN_TENTHS) for _ in range(n)]
            if len(set(tenths)) != n or 0 in tenths:
                continue
            coords = [Fraction(t, 10) for t in tenths]
            if not (
                any(0 < s < 1 for s in coords)
                and any(s < 0 for s in coords)
                and any(s > 1 for s in coords)
            ):
                continue
            # keep every coordinate off texel boundaries (decisive for the mirrored modes)
            if any((s * w).denominator == 1 for s in coords):
                continue
            params = {
                "width": w,
                "coords": [schema.to_json_number(s) for s in coords],
                "modes": [str(m) for m in DEFAULT_MODES],
            }
            exp = self.expected(params)
            wrong = self.kept_apart(params)
            if {m.code for m in wrong} != REQUIRED_CODES:
                continue
            if not kb.distinct_misconceptions(exp, wrong, self.null_answers(params)):
                continue
            return params
        return {
            "width": 4,
            "coords": ["1.3", "-0.2", "0.6", "-1.1"],  # pragma: no cover
            "modes": [str(m) for m in DEFAULT_MODES],
        }

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        schema.no_unknown(params, FIELDS, exercise=exercise)
        w = schema.integer(
            schema.require(params, "width", exercise=exercise),
            exercise=exercise,
            field="width",
            minimum=MIN_WIDTH,
            maximum=MAX_WIDTH,
        )
        raw = schema.require(params, "coords", exercise=exercise)
        if not isinstance(raw, Sequence) or isinstance(raw, str) or not 1 <= len(raw) <= MAX_COORDS:
            raise SheetError(
                f"expected a list of 1 to {MAX_COORDS} coordinates s",
                exercise=exercise,
                field="coords",
                message_de=f"erwartet wird eine Liste aus 1 bis {MAX_COORDS} Koordinaten s",
            )
        coords = [
            schema.number(
                s, exercise=exercise, field=f"coords[{i}]", minimum=-MAX_COORD, maximum=MAX_COORD
            )
            for i, s in enumerate(raw)
        ]
        modes_raw = params.get("modes", [str(m) for m in DEFAULT_MODES])
        if isinstance(modes_raw, str):
            modes_raw = [modes_raw]
        if not isinstance(modes_raw, Sequence) or not modes_raw:
            raise SheetError(
                'expected a list of wrap modes such as "GL_REPEAT"',
                exercise=exercise,
                field="modes",
                message_de="erwartet wird eine Liste von Wrap-Modi wie „GL_REPEAT“",
            )
        modes: list[str] = []
        for i, m in enumerate(modes_raw):
            try:
                mode = str(Wrap.parse(m))
            except AnswerFormatError as e:
                raise SheetError(
                    str(e), exercise=exercise, field=f"modes[{i}]", message_de=e.message_de
                ) from None
            if mode in modes:
                raise SheetError(
                    f"{mode} is listed twice",
                    exercise=exercise,
                    field="modes",
                    message_de=f"{mode} steht zweimal in der Liste",
                )
            modes.append(mode)
        flt = params.get("filter", str(Filter.NEAREST))
        try:
            f = Filter.parse(flt)
        except AnswerFormatError as e:
            raise SheetError(
                str(e), exercise=exercise, field="filter", message_de=e.message_de
            ) from None
        if f is not Filter.NEAREST:
            raise SheetError(
                "only GL_NEAREST is asked in this exercise kind",
                exercise=exercise,
                field="filter",
                message_de="in dieser Aufgabenart wird nur GL_NEAREST gefragt",
            )
        return {"width": w, "coords": [schema.to_json_number(s) for s in coords], "modes": modes}

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        """The key and the distinct mistakes (memoised by :meth:`Kind.solve`)."""
        exp = _expected(params)
        wrong = [
            Misconception(m.code, tuple(Fraction(v) for v in m.values))
            for m in _raw_misconceptions(params)
        ]
        more = _finer_misconceptions(params)
        return exp, tuple(kb.add_distinct(exp, kb.keep_distinct(exp, wrong), more))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        return _expected(params)

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (:func:`_finer_misconceptions`) may coincide with them."""
        return kb.keep_distinct(self.expected(params), _raw_misconceptions(params))

    def read_answer(
        self, params: Mapping[str, Any], text: str, exp: Expected, lang: str | None
    ) -> Answer:
        return parse_tokens(text, _border_word)

    def steps(
        self, params: Mapping[str, Any], given: kb.Given | None = None
    ) -> tuple[TutorStep, ...]:
        """The worked solution's order: per mode (in the order of ``modes``) the wrapped
        coordinates s' of every asked s (step ``MODE_s``, e.g. ``repeat_s``; exact values),
        then their texels ⌊s'·w⌋ (``MODE_i``, computed from the student's own s' where given);
        GL_CLAMP_TO_BORDER does not wrap, its step ``clamp_to_border_i`` takes ⌊s·w⌋ or the
        border. Last the whole answer (``answer``), each row judged as at its index step.
        Mistakes where they happen: ``negative-mod`` at REPEAT's s', ``repeat-for-mirrored``
        at MIRRORED_REPEAT's s', ``ceil-not-floor`` and ``index-space-mirror`` at the
        indices, ``clamp-to-border-as-edge`` at the border mode's indices."""
        g = given or {}
        w, coords, modes = _read(params)
        n = len(coords)
        full = self.expected(params)
        tol = full.tolerance
        out: list[TutorStep] = []
        whole: list[Fraction] = []
        for m in modes:
            sid = _step_id(m)
            name = str(m)
            right_idx = tuple(Fraction(nearest_texel_exact(s, w, m)) for s in coords)
            idx_wrong: list[tuple[str, tuple[int, ...]]] = []
            if m is Wrap.CLAMP_TO_BORDER:
                idx_e = right_idx
                idx_wrong.append(
                    ("clamp-to-border-as-edge",
                     tuple(nearest_texel_exact(s, w, Wrap.CLAMP_TO_EDGE) for s in coords))
                )  # fmt: skip
                idx_wrong.append(("ceil-not-floor", tuple(_ceil_texel(s, w, m) for s in coords)))
                after: tuple[str, ...] = ()
            else:
                right_sp = tuple(wrap_coord_exact(s, m, w) for s in coords)
                sp_wrong: list[tuple[str, tuple[Fraction, ...]]] = []
                if m is Wrap.REPEAT:
                    sp_wrong.append(
                        ("negative-mod", tuple(abs(s) - math.floor(abs(s)) for s in coords))
                    )
                if m is Wrap.MIRRORED_REPEAT:
                    sp_wrong.append(
                        ("repeat-for-mirrored", tuple(s - math.floor(s) for s in coords))
                    )
                sp_exp = Expected(
                    values=right_sp,
                    labels=tuple(f"{name} s={num(s, 'en')}: s'" for s in coords),
                    tolerance=tol,
                )
                title = (f"{name}: die umgerechnete Koordinate s' je s",
                         f"{name}: the wrapped coordinate s' of each s")  # fmt: skip
                out.append(kit.tutor_step(f"{sid}_s", title, sp_exp, right_sp, _exact(sp_wrong)))
                own = g.get(f"{sid}_s")
                sp = (
                    tuple(Fraction(v) for v in own)
                    if own is not None and len(own) == n
                    else right_sp
                )
                idx_e = tuple(Fraction(_index_of(v, w)) for v in sp)
                idx_wrong.append(("ceil-not-floor", tuple(_ceil_of(v, w, m) for v in sp)))
                if m in MIRRORED_MODES:
                    idx_wrong.append(
                        ("index-space-mirror",
                         tuple(nearest_texel_index_space_exact(s, w, m) for s in coords))
                    )  # fmt: skip
                after = (f"{sid}_s",)
            idx_exp = _index_expected(
                values=idx_e,
                labels=tuple(f"{name} s={num(s, 'en')}" for s in coords),
                tolerance=tol,
                integer=True,
            )
            whole.extend(idx_e)
            title = (f"{name}: das Texel (oder der Rand) je s",
                     f"{name}: the texel (or the border) of each s")  # fmt: skip
            out.append(
                kit.tutor_step(f"{sid}_i", title, idx_exp, right_idx, _exact(idx_wrong), after)
            )
        final = kit.carried_mistakes(full, whole, self.misconceptions(params), operator.eq)
        out.append(
            kit.answer_step(
                full, whole, _exact(final),
                title_de="Ergebnis: eine Zeile je Modus",
                title_en="Result: one row per mode",
                after=tuple(st.name for st in out if st.name.endswith("_i")),
            )
        )  # fmt: skip
        return tuple(out)

    def parse_step(
        self, params: Mapping[str, Any], st: TutorStep, text: str, *, lang: str | None = None
    ) -> Answer:
        """The s' steps are numbers (exact decimals or fractions, the answer grammar); the
        index steps and the answer are texel indices and the border word (:meth:`parse`)."""
        if st.name.endswith("_s"):
            return parse_answer(text, expected_count=len(st.expected.values), lang=lang)
        return self.parse(params, text, exp=st.expected, lang=lang)

    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        w, coords, modes = _read(params)
        cs = (
            ", ".join(num(s, lang) for s in coords)
            if lang == "en"
            else "; ".join(num(s, lang) for s in coords)
        )
        ms = ", ".join(_mode_name(m) for m in modes)
        text = tr(
            lang,
            de=f"Eine Textur ist {w} Texel breit (Texel 0 bis {w - 1}). Welches Texel wählt "
            f"GL_NEAREST für die Texturkoordinaten s = {cs} bei den Wrap-Modi (Texturüberlauf) "
            f"{ms}? (GL_REPEAT: periodisch wiederholen; GL_CLAMP_TO_EDGE: letzten Farbwert "
            "wiederholen.)",
            en=f"A texture is {kb.counted(w, 'texel', 'texels')} wide (texels 0 to {w - 1}). "
            "Which texel does "
            f"GL_NEAREST pick for the texture coordinates s = {cs} under the wrap modes {ms}?",
        )
        table = kb.Figure(
            "table",
            {
                "header": [tr(lang, de="Modus", en="mode")]
                + [f"s = {num(s, lang)}" for s in coords],
                "rows": [[_mode_name(m)] + ["?"] * len(coords) for m in modes],
            },
            caption=tr(lang, de="Gesuchte Texel", en="Texels asked"),
        )
        fmt = tr(
            lang,
            de=f"Antwort: eine Zeile je Modus in der Reihenfolge {ms}, je Koordinate ein "
            "Texelindex; Zeilen durch „;“ getrennt, für die Randfarbe „Rand“, "
            "exakt, z. B. 0 1 2; Rand 1 0",
            en=f"Answer: one row per mode in the order {ms}, one texel index per coordinate; "
            "rows separated by ';', 'border' (or b) for the border colour, exactly, "
            "e.g. 0 1 2; border 1 0",
        )
        return kb.Statement(text=text, figures=(table,), answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        w, coords, modes = _read(params)
        steps: list[Step] = []
        conventions: list[str] = []
        decided = False
        for m in modes:
            parts: list[str] = []
            results: list[str] = []
            for s in coords:
                i = nearest_texel_exact(s, w, m)
                results.append(index_text(i, lang))
                if m is Wrap.CLAMP_TO_BORDER:
                    raw = math.floor(s * w)
                    parts.append(
                        f"s = {num(s, lang)}: ⌊{num(s, lang)}·{w}⌋ = {raw} → {index_text(i, lang)}"
                    )
                    continue
                sp = wrap_coord_exact(s, m, w)
                fl = math.floor(sp * w)
                txt = f"s = {num(s, lang)}: s' = {num(sp, lang)}, ⌊{num(sp, lang)}·{w}⌋ = {fl}"
                if fl != i:
                    txt += tr(lang, de=f", begrenzt auf {i}", en=f", clamped to {i}")
                txt += f" → {i}"
                if m in MIRRORED_MODES and nearest_texel_index_space_exact(s, w, m) != i:
                    decided = True
                    txt += tr(
                        lang,
                        de=f" (Indexraum-Formel: {nearest_texel_index_space_exact(s, w, m)})",
                        en=f" (index-space formula: {nearest_texel_index_space_exact(s, w, m)})",
                    )
                parts.append(txt)
            formula, note = _mode_rule(m, w, lang)
            steps.append(
                Step(
                    title=_mode_name(m),
                    formula=formula,
                    substitution="; ".join(parts),
                    exact=" ".join(results),
                    note=note,
                )
            )
        if any(m in MIRRORED_MODES for m in modes):
            conventions.append(
                tr(
                    lang,
                    de="Gespiegelte Modi: Koordinatenraum-Regel (erst s spiegeln, dann ⌊s'·w⌋; "
                    "ARB_texture_mirrored_repeat, wie Mesa)."
                    + (
                        " Sie entscheidet hier: Die Indexraum-Formel der Vulkan-Spezifikation "
                        "ergibt auf Texelgrenzen ein anderes Texel."
                        if decided
                        else ""
                    ),
                    en="Mirrored modes: coordinate-space rule (mirror s first, then ⌊s'·w⌋; "
                    "ARB_texture_mirrored_repeat, as Mesa does)."
                    + (
                        " It decides the answer here: the Vulkan specification's index-space "
                        "formula picks another texel on texel boundaries."
                        if decided
                        else ""
                    ),
                )
            )
        shown = _gpu_step(w, coords, modes, lang)
        if shown is not None:
            steps.append(shown)
        exp = self.expected(params)
        text = exp.text_for(exp.values, lang)
        return Solution(
            steps=tuple(steps),
            answer_exact=text,
            answer_decimal=text,
            conventions=tuple(conventions),
        )


def _gpu_step(w: int, coords: Sequence[Fraction], modes: Sequence[Wrap], lang: str) -> Step | None:
    """What a GPU shows where float32 picks another texel than the exact key (s rounded to
    float32 next to a texel boundary): the model of cgtutor.math.gpu (Mesa llvmpipe); None where
    it agrees everywhere."""
    from cgtutor.math.gpu import MODEL_DRIVER, nearest_texel_float32

    rows = []
    for m in modes:
        if m not in (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE, Wrap.CLAMP_TO_BORDER):
            continue
        for sv in coords:
            key = nearest_texel_exact(sv, w, m)
            gpu = nearest_texel_float32(float(sv), w, m)
            if gpu != key:
                word = tr(lang, de="Schlüssel", en="key")
                rows.append(
                    f"{m}, s = {num(sv, lang)}: {index_text(gpu, lang)} "
                    f"({word} {index_text(key, lang)})"
                )
    if not rows:
        return None
    return Step(
        title=tr(lang, de="Was eine GPU zeigt (Modell)", en="What a GPU shows (model)"),
        formula=tr(lang, de="i = ⌊s·w⌋ mit s in float32", en="i = ⌊s·w⌋ with s in float32"),
        substitution="; ".join(rows),
        note=tr(
            lang,
            de="Der Lösungsschlüssel rechnet mit dem exakten s. Eine GPU rundet s vorher auf "
            "float32 "
            "und liegt so neben einer Texelgrenze auf der anderen Seite; das Modell "
            f"(cgtutor.math.gpu) gleicht {MODEL_DRIVER} Bit für Bit "
            "(tests/test_gl_filtering.py).",
            en="The key uses the exact s. A GPU rounds s to float32 first and so lands on the "
            "other side of a texel boundary next to it; the model (cgtutor.math.gpu) equals "
            f"{MODEL_DRIVER} bit for bit (tests/test_gl_filtering.py).",
        ),
    )


#: Per mode: (formula de, formula en, note de, note en); {lo}/{hi} are the clamp bounds.
_MODE_RULES: dict[Wrap, tuple[str, str, str, str]] = {
    Wrap.REPEAT: (
        "s' = s − ⌊s⌋, i = ⌊s'·w⌋",
        "s' = s − ⌊s⌋, i = ⌊s'·w⌋",
        "Nur der Nachkommateil zählt; für negative s ist s − ⌊s⌋ = 1 − |Nachkommateil|.",
        "Only the fractional part counts; for negative s, s − ⌊s⌋ = 1 − |fractional digits|.",
    ),
    Wrap.MIRRORED_REPEAT: (
        "f = ⌊s⌋; s' = s − f für gerades f, sonst 1 − (s − f); i = min(⌊s'·w⌋, w − 1)",
        "f = ⌊s⌋; s' = s − f for even f, else 1 − (s − f); i = min(⌊s'·w⌋, w − 1)",
        "Jede zweite Wiederholung ist gespiegelt.",
        "Every second repetition is mirrored.",
    ),
    Wrap.CLAMP_TO_EDGE: (
        "s' = clamp(s, 1/(2w), 1 − 1/(2w)) = clamp(s, {lo}, {hi}), i = ⌊s'·w⌋",
        "s' = clamp(s, 1/(2w), 1 − 1/(2w)) = clamp(s, {lo}, {hi}), i = ⌊s'·w⌋",
        "Außerhalb von [0; 1] wird das Randtexel wiederholt.",
        "Outside [0, 1] the edge texel is repeated.",
    ),
    Wrap.CLAMP_TO_BORDER: (
        "i = ⌊s·w⌋; i < 0 oder i ≥ w → Rand",
        "i = ⌊s·w⌋; i < 0 or i ≥ w → border",
        "Außerhalb der Textur wird die Randfarbe (GL_TEXTURE_BORDER_COLOR) geliefert.",
        "Outside the texture the border colour (GL_TEXTURE_BORDER_COLOR) is returned.",
    ),
    Wrap.MIRROR_CLAMP_TO_EDGE: (
        "s' = clamp(|s|, {lo}, {hi}), i = ⌊s'·w⌋",
        "s' = clamp(|s|, {lo}, {hi}), i = ⌊s'·w⌋",
        "Einmal an 0 gespiegelt, dann wie GL_CLAMP_TO_EDGE.",
        "Mirrored once at 0, then like GL_CLAMP_TO_EDGE.",
    ),
}


def _mode_rule(m: Wrap, w: int, lang: str) -> tuple[str, str]:
    lo, hi = num(Fraction(1, 2 * w), lang), num(1 - Fraction(1, 2 * w), lang)
    f_de, f_en, n_de, n_en = _MODE_RULES[m]
    return tr(lang, de=f_de, en=f_en).format(lo=lo, hi=hi), tr(lang, de=n_de, en=n_en)


KIND = WrapKind(
    name="wrap",
    title_de="Wrap-Modi und Texelauswahl",
    title_en="Wrap modes and texel selection",
    messages={
        "repeat-for-mirrored": (
            "Bei GL_MIRRORED_REPEAT wurde wie bei GL_REPEAT gerechnet: in jeder zweiten "
            "Wiederholung (⌊s⌋ ungerade) läuft die Textur gespiegelt.",
            "GL_MIRRORED_REPEAT was treated like GL_REPEAT: every second repetition "
            "(⌊s⌋ odd) runs mirrored.",
        ),
        "clamp-to-border-as-edge": (
            "GL_CLAMP_TO_BORDER wurde wie GL_CLAMP_TO_EDGE behandelt: außerhalb der Textur "
            "liefert es die Randfarbe, nicht das Randtexel.",
            "GL_CLAMP_TO_BORDER was treated like GL_CLAMP_TO_EDGE: outside the texture it "
            "returns the border colour, not the edge texel.",
        ),
        "ceil-not-floor": (
            "Der Texelindex wurde aufgerundet (oder gerundet): GL_NEAREST nimmt ⌊s·w⌋, also "
            "abrunden.",
            "The texel index was rounded up (or rounded): GL_NEAREST takes ⌊s·w⌋, i.e. "
            "rounds down.",
        ),
        "negative-mod": (
            "Für negative s wurden bei GL_REPEAT einfach die Nachkommastellen genommen (wie "
            "fmod in C): richtig ist s − ⌊s⌋, das für negative s von der anderen Seite zählt.",
            "For negative s under GL_REPEAT the digits after the point were used (like C's "
            "fmod): the rule is s − ⌊s⌋, which counts from the other side for negative s.",
        ),
        "index-space-mirror": (
            "Auf einer Texelgrenze wurde erst ⌊s·w⌋ gebildet und dann der Index gespiegelt; "
            "hier gilt die Koordinatenraum-Regel: erst s spiegeln, dann ⌊s'·w⌋.",
            "On a texel boundary ⌊s·w⌋ was taken first and the index mirrored; here the "
            "coordinate-space rule applies: mirror s first, then ⌊s'·w⌋.",
        ),
        "rounded-not-floored": (
            "Der Texelindex wurde gerundet; GL_NEAREST nimmt das Texel, in dem s·w liegt: "
            "⌊s·w⌋ (abgerundet, auch bei ,5 und mehr).",
            "The texel index was rounded; GL_NEAREST takes the texel that s·w falls in: "
            "⌊s·w⌋ (rounded down, also from .5 on).",
        ),
        "truncated-toward-zero": (
            "s·w wurde zur Null hin abgeschnitten; für negative Werte ist ⌊s·w⌋ die nächstkleinere "
            "ganze Zahl: ⌊−1,2⌋ = −2, nicht −1.",
            "s·w was cut toward zero; for negative values ⌊s·w⌋ is the next smaller integer: "
            "⌊−1.2⌋ = −2, not −1.",
        ),
        "one-based": (
            "Die Texel wurden ab 1 gezählt; die Indizes laufen von 0 bis w − 1.",
            "The texels were counted from 1; the indices run from 0 to w − 1.",
        ),
        "clamp-to-width": (
            "Bei GL_CLAMP_TO_EDGE ergibt s = 1 (oder mehr) mit ⌊s·w⌋ den Index w, den es nicht "
            "gibt: Der Index wird auf 0 … w − 1 begrenzt, das letzte Texel ist w − 1.",
            "Under GL_CLAMP_TO_EDGE, s = 1 (or more) with ⌊s·w⌋ gives the index w, which does "
            "not exist: the index is clamped to 0 … w − 1, the last texel is w − 1.",
        ),
        "edge-as-border": (
            "GL_CLAMP_TO_EDGE liest außerhalb von [0; 1] das Randtexel der Textur (letzten "
            "Farbwert wiederholen), nicht die Randfarbe; die gibt es nur bei "
            "GL_CLAMP_TO_BORDER.",
            "GL_CLAMP_TO_EDGE reads the texture's edge texel outside [0, 1] (the last colour "
            "repeated), not the border colour; that belongs to GL_CLAMP_TO_BORDER only.",
        ),
        "mirror-parity": (
            "Bei GL_MIRRORED_REPEAT wurden die falschen Perioden gespiegelt: [0, 1) bleibt, "
            "wie es ist, [1, 2) wird gespiegelt, [2, 3) wieder nicht, usw. (gespiegelt, wo ⌊s⌋ "
            "ungerade ist).",
            "Under GL_MIRRORED_REPEAT the wrong periods were mirrored: [0, 1) stays as it is, "
            "[1, 2) is mirrored, [2, 3) is not, and so on (mirrored where ⌊s⌋ is odd).",
        ),
        "clamp-for-repeat": (
            "Bei GL_REPEAT wurde am Rand festgehalten (wie GL_CLAMP_TO_EDGE); GL_REPEAT "
            "wiederholt die Textur periodisch: Index ⌊s·w⌋ modulo w.",
            "Under GL_REPEAT the index was held at the edge (as GL_CLAMP_TO_EDGE); GL_REPEAT "
            "repeats the texture periodically: index ⌊s·w⌋ modulo w.",
        ),
        "mirrored-for-repeat": (
            "Bei GL_REPEAT wurde gespiegelt (wie GL_MIRRORED_REPEAT); GL_REPEAT wiederholt die "
            "Textur ohne Spiegelung: Index ⌊s·w⌋ modulo w.",
            "Under GL_REPEAT the texture was mirrored (as GL_MIRRORED_REPEAT); GL_REPEAT "
            "repeats it without mirroring: index ⌊s·w⌋ modulo w.",
        ),
    },
)


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:

    import numpy as np

    from cgtutor.gl.render import sample_texture
    from cgtutor.kinds.glcheck import frac, texel_text
    from cgtutor.math.texture import BORDER, Wrap, nearest_texel_exact

    w = int(params["width"])
    coords = [frac(s) for s in params["coords"]]
    tex = np.arange(w, dtype=np.float32).reshape(1, w)
    s = np.array([float(v) for v in coords], dtype=np.float64)
    t = np.full_like(s, 0.5)
    for mode in params["modes"]:
        got = sample_texture(
            tex,
            s,
            t,
            wrap_s=mode,
            wrap_t="GL_CLAMP_TO_EDGE",
            filter="GL_NEAREST",
            border_color=(-1.0, -1.0, -1.0, -1.0),
        )
        for sv, g in zip(coords, np.ravel(got), strict=True):
            key = nearest_texel_exact(sv, w, Wrap(mode))
            gl_idx = int(round(float(g)))
            if Wrap(mode) in (Wrap.REPEAT, Wrap.MIRRORED_REPEAT, Wrap.CLAMP_TO_EDGE,
                              Wrap.CLAMP_TO_BORDER):  # fmt: skip
                from cgtutor.math.gpu import nearest_texel_float32

                out.models[len(out.rows)] = texel_text(nearest_texel_float32(float(sv), w, mode))
            out.rows.append(
                (
                    f"{mode} s={float(sv):g}",
                    texel_text(key),
                    texel_text(gl_idx),
                    (key == BORDER and gl_idx == -1) or key == gl_idx,
                )
            )
    out.notes.append(
        tr(
            lang,
            de="Der Treiber rechnet in float32: s wird vorher auf float32 gerundet "
            "(docs/conventions.md §5).",
            en="The driver computes in float32: s is rounded to float32 first "
            "(docs/conventions.md §5).",
        )
    )
