"""Exercise kind ``lightmap``: a texel colour modulated by a bilinearly sampled light map.

docs/conventions.md §7 ("Light maps"): the colour shown is the texel colour times the light
map's value, channel by channel (⊙). The light map has a lower resolution than the texture and
is sampled with GL_LINEAR and GL_CLAMP_TO_EDGE (OpenGL 4.6 §8.14.2; docs/conventions.md §5,
§7, Mesa bit-exact): u = s·w − ½, i0 = ⌊u⌋, i1 = i0 + 1, α = u − i0, both columns clamped to
[0, w − 1]; the same along t with h, j0, j1, β; blend along s on rows j0 and j1, then along t.
Every value is exact (rationals in, rationals out).

The variant ``question = "phong"`` asks, as a multiple choice, what goes wrong when the light
map was precomputed with the full Phong model: the specular term depends on the direction to
the observer E, and a light map stores one value per surface point, so it cannot hold a
highlight that moves with the observer. Its wrong options are named misconceptions.

Parameters (JSON/TOML form, as :meth:`LightmapKind.validate` returns them)::

    question = "value"                       # or "phong" (then only `options` besides)
    texel = [0.8, 0.6, 0.4]                  # the texture's texel colour at the fragment (RGB)
    lightmap = [[[1, 0.8, 0.6], [0.4, 0.4, 0.4]],      # row j = 0 (t = 0) first, column i = 0
                [[0.6, 0.6, 1], [0.2, 0.3, 0.2]]]      # first; a number stands for grey
    st = [0.3, 0.6]                          # the fragment's light-map coordinates (s, t)
    base_size = [64, 64]                     # optional: the texture's size (statement only)
    tolerance = { places = 3 }               # optional (default: 3 places)

    question = "phong"
    options = ["correct", "resolution-only", ...]   # optional: which options, in which order

The answer: the light-map value R G B; the colour shown R G B (``0,5 0,4 0,3; 0,4 0,24 0,12``).
It has two parts: a colour computed correctly from the student's own light value earns its
credit (:meth:`LightmapKind.follow_through`).
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance
from cgtutor.errors import SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import choice
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Given, Misconception, Number, Solution, Step, TutorStep, tr
from cgtutor.kinds.text import num, point_text
from cgtutor.math.maps import bilinear_exact, blend, modulate, nearest_exact
from cgtutor.math.texture import Wrap

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison

VALUE, PHONG = "value", "phong"
QUESTIONS = (VALUE, PHONG)
VALUE_FIELDS = ("question", "texel", "lightmap", "st", "base_size", "tolerance")
#: Light-map size a sheet may give (texels per side), and the bounds of its numbers.
MAX_MAP = 8
MAX_COLOR = Fraction(100)
MAX_COORD = Fraction(100)
MAX_BASE = 8192
#: Exact answers, asked to 3 places like the lighting kinds.
DEFAULT_PLACES = 3
DEFAULT_TOLERANCE = Tolerance.places(DEFAULT_PLACES)
WRAP = Wrap.CLAMP_TO_EDGE
CHANNELS = ("R", "G", "B")
LABELS = tuple(f"L {c}" for c in CHANNELS) + tuple(f"colour {c}" for c in CHANNELS)
PARTS = ((0, 1, 2), (3, 4, 5))
ROWS = (3, 3)
#: Two answers are told apart when some component differs by more than this many
#: tolerance half-widths (a mistaken answer rounded to the key's places stays itself).
SEPARATION = 3

# -- generator ranges ------------------------------------------------------------------------
GEN_WIDTHS = (2, 4, 5)
GEN_HEIGHTS = (2, 4, 5)
#: Weights α, β of generated samples: tenths and quarters (s stays a terminating decimal).
GEN_WEIGHTS = tuple(Fraction(k, 10) for k in (2, 4, 6, 8)) + (
    Fraction(1, 4), Fraction(1, 2), Fraction(3, 4),
)  # fmt: skip
#: One generated variant in GEN_EDGE_ONE_IN samples beyond the first or last texel centre
#: along one axis (GL_CLAMP_TO_EDGE decides); one in GEN_PHONG_ONE_IN asks the Phong question.
GEN_EDGE_ONE_IN = 4
GEN_PHONG_ONE_IN = 5
GEN_TENTHS = (1, 10)
GEN_BASE = (32, 64, 128, 256)
MAX_TRIES = 300
#: Mistakes every generated value variant shows, each with its own answer.
REQUIRED = frozenset({"lightmap-added", "lightmap-nearest", "no-half-texel", "texel-forgotten"})

# -- the Phong question ----------------------------------------------------------------------
#: Option id -> (German, English) text. The right one first.
OPTIONS: dict[str, tuple[str, str]] = {
    # Options of like length and form (issue 21: the longest option must not be the key):
    # each a claim and its reason, about 110 to 130 characters.
    choice.CORRECT: (
        "Das Glanzlicht bleibt, wo es vorberechnet wurde: Der spekulare Anteil hängt von E "
        "ab, die Light-Map hat einen Wert je Punkt.",
        "The highlight stays where it was when precomputed: the specular term depends on E, "
        "but the light map holds one value per point.",
    ),
    "resolution-only": (
        "Nur die geringe Auflösung stört: Mit genug Texeln würde das vorberechnete Glanzlicht "
        "dem Beobachter richtig folgen.",
        "Only the low resolution is a problem: with enough texels the precomputed highlight "
        "would follow the observer correctly.",
    ),
    "specular-view-independent": (
        "Nichts: Der spekulare Anteil hängt wie der diffuse nur von N und L ab, ein Wert je "
        "Punkt bleibt also für jeden Beobachter richtig.",
        "Nothing: like the diffuse term, the specular term depends only on N and L, so one "
        "value per point stays right for every observer.",
    ),
    "interpolation-moves-highlight": (
        "Nichts: Weil die Light-Map je Fragment bilinear abgetastet wird, wandert das "
        "Glanzlicht mit der Richtung E des Beobachters mit.",
        "Nothing: since the light map is sampled bilinearly per fragment, the highlight moves "
        "along with the observer's direction E.",
    ),
    "diffuse-view-dependent": (
        "Die ganze Light-Map wird falsch: Nicht nur das Glanzlicht, auch der diffuse Anteil "
        "ändert sich, wenn sich der Beobachter bewegt.",
        "The whole light map becomes wrong: not only the highlight, the diffuse term too "
        "changes when the observer moves.",
    ),
}
DEFAULT_OPTIONS = tuple(OPTIONS)
#: The question's text (German, English); the options follow it.
QUESTION = (
    "Eine Light-Map wird mit dem vollständigen Phong-Modell vorberechnet (ambient, "
    "diffus und spekular, für einen Beobachter an einer festen Position) und beim Zeichnen "
    "nur noch mit der Texelfarbe multipliziert. Was geschieht, wenn sich der Beobachter "
    "bewegt?",
    "A light map is precomputed with the full Phong model (ambient, diffuse and "
    "specular, for an observer at a fixed position) and when drawing only multiplied by "
    "the texel colour. What happens when the observer moves?",
)

#: The worked solution of the question: title, formula, reasoning (German, English).
REASONING: tuple[choice.Reasoning, ...] = (
    (
        ("Was hängt vom Beobachter ab?", "What depends on the observer?"),
        "L_diff = r_d ⊙ L_d · (N·L);  L_spec = r_s ⊙ L_s · (R·E)^m",
        (
            "N und L sind je Flächenpunkt fest; E = normalize(e − x) ändert "
            "sich mit dem Beobachter e.",
            "N and L are fixed per surface point; E = normalize(e − x) "
            "changes with the observer e.",
        ),
    ),
    (
        ("Was speichert die Light-Map?", "What does the light map store?"),
        (
            "Light-Map: ein Wert je Flächenpunkt, für einen Beobachter",
            "Light map: one value per surface point, for one observer",
        ),
        (
            "Einen Wert je Flächenpunkt, berechnet für den einen Beobachter "
            "der Vorberechnung: Das Glanzlicht ist eingebrannt und bleibt "
            "stehen. Der ambiente und der diffuse Anteil bleiben richtig.",
            "One value per surface point, computed for the one observer of "
            "the precomputation: the highlight is baked in and stays put. "
            "Ambient and diffuse stay right.",
        ),
    ),
)

MESSAGES: dict[str, tuple[str, str]] = {
    "lightmap-added": (
        "Der Lichtwert wurde zur Texelfarbe addiert. Eine Light-Map moduliert die Farbe: "
        "Texelfarbe und Lichtwert werden komponentenweise multipliziert (⊙).",
        "The light value was added to the texel colour. A light map modulates the colour: "
        "texel colour and light value are multiplied component-wise (⊙).",
    ),
    "lightmap-nearest": (
        "Die Light-Map wurde wie mit GL_NEAREST gelesen (ein einziges Texel). Gefragt ist "
        "GL_LINEAR: Die vier nächsten Texel werden mit den Gewichten α und β gemischt.",
        "The light map was read as with GL_NEAREST (a single texel). GL_LINEAR is asked: the "
        "four nearest texels are blended with the weights α and β.",
    ),
    "no-half-texel": (
        "Das halbe Texel fehlt: Bei GL_LINEAR liegt die Texelmitte bei i + ½, also "
        "u = s·w − ½ (ebenso v = t·h − ½), nicht u = s·w.",
        "The half texel is missing: under GL_LINEAR a texel's centre lies at i + ½, so "
        "u = s·w − ½ (likewise v = t·h − ½), not u = s·w.",
    ),
    "weights-swapped": (
        "Die Gewichte sind vertauscht: α = u − i0 ist das Gewicht des Texels i0 + 1, das "
        "Texel i0 bekommt 1 − α (ebenso β in t-Richtung).",
        "The weights are swapped: α = u − i0 weighs texel i0 + 1, and texel i0 gets 1 − α "
        "(likewise β along t).",
    ),
    "st-swapped": (
        "s und t wurden vertauscht: s läuft entlang der Spalten i, t entlang der Zeilen j.",
        "s and t were swapped: s runs along the columns i, t along the rows j.",
    ),
    "repeat-not-clamp": (
        "Am Rand wurde wie mit GL_REPEAT das Texel der gegenüberliegenden Seite gemischt. "
        "Bei GL_CLAMP_TO_EDGE werden die Indizes auf 0 … w − 1 begrenzt.",
        "At the edge the texel of the opposite side was blended in, as with GL_REPEAT. Under "
        "GL_CLAMP_TO_EDGE the indices are clamped to 0 … w − 1.",
    ),
    "texel-forgotten": (
        "Die angezeigte Farbe ist nicht der Lichtwert allein: Die Light-Map moduliert die "
        "Texelfarbe der Textur (Texelfarbe ⊙ Lichtwert).",
        "The colour shown is not the light value alone: the light map modulates the texture's "
        "texel colour (texel colour ⊙ light value).",
    ),
    "rows-from-top": (
        "Die Zeilen der Light-Map wurden in umgekehrter Reihenfolge gelesen: Zeile j = 0 liegt "
        "bei t = 0 (in Tabelle und Bild die unterste, die oberste Zeile steht zuerst).",
        "The light map's rows were read in reverse order: row j = 0 lies at t = 0 (the bottom "
        "row of the table and the picture, whose top row comes first).",
    ),
    "light-averaged": (
        "Der Lichtwert wurde zu einem Grauwert gemittelt; moduliert wird Kanal für Kanal: "
        "R mit R, G mit G, B mit B (⊙).",
        "The light value was averaged to one grey; the modulation goes channel by channel: "
        "R with R, G with G, B with B (⊙).",
    ),
    "averaged-not-modulated": (
        "Texelfarbe und Lichtwert wurden gemittelt (überblendet); eine Light-Map moduliert: "
        "beide werden komponentenweise multipliziert (⊙).",
        "Texel colour and light value were averaged (blended); a light map modulates: the "
        "two are multiplied component-wise (⊙).",
    ),
    "alpha-beta-swapped": (
        "α und β sind vertauscht: α kommt aus s (u = s·w − ½) und gewichtet die Spalte i1, β "
        "aus t und gewichtet die Zeile j1.",
        "α and β are swapped: α comes from s (u = s·w − ½) and weights column i1, β from t "
        "and weights row j1.",
    ),
    "plain-average": (
        "Die vier Texel der Light-Map wurden zu gleichen Teilen gemittelt; GL_LINEAR "
        "gewichtet sie mit α und β nach der Lage des Punkts.",
        "The light map's four texels were averaged in equal parts; GL_LINEAR weights them by "
        "α and β, after where the point lies.",
    ),
    "resolution-only": (
        "Es liegt nicht an der Auflösung: Auch eine Light-Map mit beliebig vielen Texeln speichert "
        "je Flächenpunkt nur einen Wert, berechnet für einen einzigen Beobachter.",
        "It is not the resolution: a light map with any number of texels still holds one "
        "value per surface point, computed for a single observer.",
    ),
    "specular-view-independent": (
        "Der spekulare Anteil hängt sehr wohl vom Beobachter ab: (R·E)^m enthält die Richtung "
        "E zum Beobachter. Nur der diffuse Anteil ist davon unabhängig.",
        "The specular term does depend on the observer: (R·E)^m contains the direction E to "
        "the observer. Only the diffuse term is independent of it.",
    ),
    "interpolation-moves-highlight": (
        "Bilineares Abtasten mischt nur gespeicherte Werte; es rechnet die Beleuchtung für "
        "den neuen Beobachter nicht neu aus.",
        "Bilinear sampling only blends stored values; it does not recompute the lighting for "
        "the new observer.",
    ),
    "diffuse-view-dependent": (
        "Der diffuse Anteil r_d ⊙ L_d · (N·L) hängt nicht vom Beobachter ab; er bleibt in "
        "der Light-Map für jeden Beobachter richtig.",
        "The diffuse term r_d ⊙ L_d · (N·L) does not depend on the observer; it stays right "
        "in the light map for every observer.",
    ),
}

Grid = tuple[tuple[tuple[Fraction, ...], ...], ...]


# --------------------------------------------------------------------------------------------
# reading the parameters
# --------------------------------------------------------------------------------------------


def _read(params: Mapping[str, Any]) -> tuple[tuple[Fraction, ...], Grid, Fraction, Fraction]:
    texel = _texel(params)
    grid = tuple(tuple(tuple(schema.exact(c) for c in cell) for cell in row)
                 for row in params["lightmap"])  # fmt: skip
    s, t = (schema.exact(c) for c in params["st"])
    return texel, grid, s, t


def _texel(params: Mapping[str, Any]) -> tuple[Fraction, ...]:
    """The texture's texel alone (follow-through needs no more of the exercise)."""
    return tuple(schema.exact(c) for c in params["texel"])


def _size(grid: Grid) -> tuple[int, int]:
    return len(grid[0]), len(grid)


def _tol(params: Mapping[str, Any]) -> Tolerance:
    return schema.tolerance_of(params, DEFAULT_TOLERANCE)


def _coincide(a: Sequence[Number], b: Sequence[Number], tol: Tolerance) -> bool:
    return len(a) == len(b) and all(
        abs(Fraction(x) - Fraction(y)) <= SEPARATION * tol.band(Fraction(y))
        for x, y in zip(a, b, strict=True)
    )


def _separated(exp: Expected, answers: Sequence[Sequence[Number]]) -> bool:
    """The key and the given answers pairwise apart by more than SEPARATION half-widths."""
    return kb.all_apart(exp, answers, _coincide)


# --------------------------------------------------------------------------------------------
# the mathematics and the mistakes
# --------------------------------------------------------------------------------------------


def _light(grid: Grid, s: Fraction, t: Fraction) -> tuple[Fraction, ...]:
    return bilinear_exact(grid, s, t, WRAP).value


def _no_half(
    grid: Grid, s: Fraction, t: Fraction
) -> tuple[tuple[Fraction, ...], Fraction, Fraction]:
    """The no-half-texel mistake: u = s·w, v = t·h (indices clamped as GL_CLAMP_TO_EDGE)."""
    w, h = _size(grid)
    b = bilinear_exact(grid, s + Fraction(1, 2 * w), t + Fraction(1, 2 * h), WRAP)
    return b.value, b.alpha, b.beta


def _light_mistakes(grid: Grid, s: Fraction, t: Fraction,
                    alpha: Fraction | None = None, beta: Fraction | None = None
                    ) -> list[tuple[str, tuple[Fraction, ...]]]:  # fmt: skip
    """The light-map values the named sampling mistakes give (weights α, β as given)."""
    w, h = _size(grid)
    key = bilinear_exact(grid, s, t, WRAP)
    a = key.alpha if alpha is None else alpha
    b = key.beta if beta is None else beta
    out: list[tuple[str, tuple[Fraction, ...]]] = [
        ("lightmap-nearest", nearest_exact(grid, s, t, WRAP)[2]),
        ("no-half-texel", _no_half(grid, s, t)[0]),
        ("weights-swapped", blend(grid, key.i0, key.i1, 1 - a, key.j0, key.j1, 1 - b)[2]),
    ]
    if w == h:
        out.append(("st-swapped", _light(grid, t, s)))
    rep = bilinear_exact(grid, s, t, Wrap.REPEAT)
    if (rep.i0, rep.i1, rep.j0, rep.j1) != (key.i0, key.i1, key.j0, key.j1):
        out.append(("repeat-not-clamp", blend(grid, rep.i0, rep.i1, a, rep.j0, rep.j1, b)[2]))
    return out


def _colour_mistakes(texel: Sequence[Fraction], light: Sequence[Fraction]
                     ) -> list[tuple[str, tuple[Fraction, ...]]]:  # fmt: skip
    return [
        ("lightmap-added", tuple(a + b for a, b in zip(texel, light, strict=True))),
        ("texel-forgotten", tuple(light)),
    ]


def _finer_mistakes(params: Mapping[str, Any]) -> list[Misconception]:
    """The mistakes named after :func:`_value_mistakes` (:func:`add_distinct`): the rows read
    from the printed top, the light averaged over the channels, texel and light averaged, α
    and β exchanged, the four texels averaged."""
    texel, grid, s, t = _read(params)
    key = bilinear_exact(grid, s, t, WRAP)
    light = key.value
    half = Fraction(1, 2)
    grey = sum(light, Fraction(0)) / 3
    out = [
        ("rows-from-top", _whole(texel, _light(tuple(reversed(grid)), s, t))),
        ("averaged-not-modulated",
         (*light, *((a + b) / 2 for a, b in zip(texel, light, strict=True)))),
        ("alpha-beta-swapped", _whole(texel, blend(grid, key.i0, key.i1, key.beta, key.j0,
                                                   key.j1, key.alpha)[2])),
        ("plain-average", _whole(texel, blend(grid, key.i0, key.i1, half, key.j0, key.j1,
                                              half)[2])),
    ]  # fmt: skip
    if len(set(light)) > 1:
        out.append(("light-averaged", (*light, *(c * grey for c in texel))))
    return [Misconception(c, v) for c, v in out]


def _whole(texel: Sequence[Fraction], light: Sequence[Fraction]) -> tuple[Fraction, ...]:
    return (*light, *modulate(texel, light))


def _value_expected(params: Mapping[str, Any]) -> Expected:
    texel, grid, s, t = _read(params)
    return Expected(
        values=_whole(texel, _light(grid, s, t)), labels=LABELS, tolerance=_tol(params),
        rows=ROWS, parts=PARTS,
    )  # fmt: skip


def _value_mistakes(params: Mapping[str, Any], light: Sequence[Fraction] | None = None,
                    alpha: Fraction | None = None, beta: Fraction | None = None
                    ) -> list[Misconception]:  # fmt: skip
    """Whole-answer mistakes: sampling mistakes carry into the colour; colour mistakes use
    ``light`` (the student's own light value where given, else the right one)."""
    texel, grid, s, t = _read(params)
    out: list[Misconception] = []
    if light is None:
        out += [
            Misconception(c, _whole(texel, v)) for c, v in _light_mistakes(grid, s, t, alpha, beta)
        ]
        light = _light(grid, s, t)
    out += [Misconception(c, (*light, *v)) for c, v in _colour_mistakes(texel, light)]
    return out


# -- the Phong question ----------------------------------------------------------------------


# --------------------------------------------------------------------------------------------
# the kind
# --------------------------------------------------------------------------------------------


def _json(x: Fraction) -> int | str:
    return schema.to_json_number(x)


class LightmapKind(kb.Kind):
    """A texel colour modulated by a bilinearly sampled light map."""

    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    # -- generate / validate ------------------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        if rng.randint(1, GEN_PHONG_ONE_IN) == 1:
            return choice.draw(rng, PHONG, DEFAULT_OPTIONS)
        for _ in range(MAX_TRIES):
            p = self._draw(rng)
            if self.teaching(p, REQUIRED, apart=_coincide) is None:
                continue
            if not self._steps_separated(p):
                continue
            return p
        raise RuntimeError("no acceptable lightmap exercise found")  # pragma: no cover

    def _draw(self, rng: random.Random) -> dict[str, Any]:
        w, h = rng.choice(GEN_WIDTHS), rng.choice(GEN_HEIGHTS)
        edge = rng.randint(1, GEN_EDGE_ONE_IN) == 1
        edge_axis = rng.randint(0, 1)

        def coord(n: int, at_edge: bool) -> Fraction:
            a = rng.choice(GEN_WEIGHTS)
            if at_edge:  # beyond the first or last texel centre: u in (−½, 0) or (n − 1, n − ½)
                u = a - Fraction(1, 2) if a < Fraction(1, 2) else n - 1 + a - Fraction(1, 2)
                if not (-Fraction(1, 2) < u < 0 or n - 1 < u < n - Fraction(1, 2)):
                    u = -Fraction(1, 4)
            else:
                u = rng.randint(0, n - 2) + a
            return (u + Fraction(1, 2)) / n

        s = coord(w, edge and edge_axis == 0)
        t = coord(h, edge and edge_axis == 1)
        grey = rng.randint(0, 1) == 0

        def tenth() -> Fraction:
            return Fraction(rng.randint(*GEN_TENTHS), 10)

        def cell() -> list[int | str]:
            if grey:
                v = tenth()
                return [_json(v)] * 3
            return [_json(tenth()) for _ in range(3)]

        return {
            "question": VALUE,
            "texel": [_json(tenth()) for _ in range(3)],
            "lightmap": [[cell() for _ in range(w)] for _ in range(h)],
            "st": [_json(s), _json(t)],
            "base_size": [rng.choice(GEN_BASE)] * 2,
        }

    def _steps_separated(self, params: Mapping[str, Any]) -> bool:
        for st in self.steps(params):
            vals = [m.values for m in st.mistakes]
            if not _separated(st.expected, vals):
                return False
            if any(all(v == 0 for v in m) for m in vals):
                return False
        return True

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        if choice.question_of(params, QUESTIONS, exercise=exercise) == PHONG:
            return choice.validate(params, PHONG, DEFAULT_OPTIONS, exercise=exercise)
        schema.no_unknown(params, VALUE_FIELDS, exercise=exercise)
        texel = _rgb(schema.require(params, "texel", exercise=exercise), exercise, "texel")
        raw = schema.require(params, "lightmap", exercise=exercise)
        if (not isinstance(raw, Sequence) or isinstance(raw, str)
                or not 1 <= len(raw) <= MAX_MAP):  # fmt: skip
            raise SheetError(f"expected a list of 1 to {MAX_MAP} rows (row j = 0 first)",
                             exercise=exercise, field="lightmap",
                             message_de=f"erwartet wird eine Liste aus 1 bis {MAX_MAP} Zeilen "
                             "(Zeile j = 0 zuerst)")  # fmt: skip
        rows: list[list[list[int | str]]] = []
        for j, row in enumerate(raw):
            fld = f"lightmap[{j}]"
            if (
                not isinstance(row, Sequence)
                or isinstance(row, str)
                or not 1 <= len(row) <= MAX_MAP
            ):
                raise SheetError(f"expected a row of 1 to {MAX_MAP} light values",
                                 exercise=exercise, field=fld,
                                 message_de=f"erwartet wird eine Zeile aus 1 bis {MAX_MAP} "
                                 "Lichtwerten")  # fmt: skip
            if rows and len(row) != len(rows[0]):
                raise SheetError(
                    "every row must have as many texels as row 0",
                    exercise=exercise,
                    field=fld,
                    message_de="jede Zeile muss so viele Texel haben wie Zeile 0",
                )
            out_row = []
            for i, c in enumerate(row):
                f = f"{fld}[{i}]"
                if isinstance(c, (int, float, str)) and not isinstance(c, bool):
                    v = schema.number(c, exercise=exercise, field=f, minimum=0, maximum=MAX_COLOR)
                    out_row.append([_json(v)] * 3)
                else:
                    out_row.append(_rgb(c, exercise, f))
            rows.append(out_row)
        st = schema.vector(schema.require(params, "st", exercise=exercise), 2,
                           exercise=exercise, field="st")  # fmt: skip
        schema.within(st, MAX_COORD, exercise=exercise, field="st")
        out: dict[str, Any] = {"question": VALUE, "texel": texel, "lightmap": rows,
                               "st": [_json(c) for c in st]}  # fmt: skip
        if "base_size" in params:
            bs = params["base_size"]
            if not isinstance(bs, Sequence) or isinstance(bs, str) or len(bs) != 2:
                raise SheetError("expected [width, height] in texels", exercise=exercise,
                                 field="base_size",
                                 message_de="erwartet wird [Breite, Höhe] in Texeln")  # fmt: skip
            out["base_size"] = [
                schema.integer(v, exercise=exercise, field=f"base_size[{k}]", minimum=1,
                               maximum=MAX_BASE)
                for k, v in enumerate(bs)
            ]  # fmt: skip
        if "tolerance" in params:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=exercise)
        return out

    # -- the key --------------------------------------------------------------------------
    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        if params.get("question") == PHONG:
            return choice.solve(params["options"])
        exp = _value_expected(params)
        kept = kb.keep_distinct(exp, _value_mistakes(params))
        return exp, tuple(kb.add_distinct(exp, kept, _finer_mistakes(params)))

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (:func:`_finer_mistakes`) may coincide with them."""
        if params.get("question") == PHONG:
            return self.misconceptions(params)
        return kb.keep_distinct(self.expected(params), _value_mistakes(params))

    def follows(self, params: Mapping[str, Any]) -> bool:
        """For every answer of the key's length, except to the Phong question (its parts do not
        build on each other)."""
        return params.get("question") != PHONG

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[Number | None] | None:
        """The colour from the student's own light value: texel ⊙ L (their L)."""
        if params.get("question") == PHONG or len(given) != len(LABELS):
            return None
        return (None, None, None, *modulate(_texel(params), given[:3]))

    # -- steps ----------------------------------------------------------------------------
    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        if params.get("question") == PHONG:
            return super().steps(params, given)
        given = given or {}
        texel, grid, s, t = _read(params)
        tol = _tol(params)
        key = bilinear_exact(grid, s, t, WRAP)
        ab_key = (key.alpha, key.beta)
        ab_mis = [
            Misconception("no-half-texel", _no_half(grid, s, t)[1:]),
            Misconception("weights-swapped", (1 - key.alpha, 1 - key.beta)),
        ]
        ab_exp = Expected(values=ab_key, labels=("α", "β"), tolerance=tol)
        steps = [TutorStep(
            name="ab", title_de="Gewichte α und β", title_en="The weights α and β",
            expected=ab_exp, key=ab_key, mistakes=tuple(_clean(ab_exp, ab_exp, ab_mis)),
        )]  # fmt: skip
        ab = given.get("ab")
        a, b = (Fraction(ab[0]), Fraction(ab[1])) if ab is not None and len(ab) == 2 else ab_key
        light_exp_vals = blend(grid, key.i0, key.i1, a, key.j0, key.j1, b)[2]
        light_exp = Expected(values=light_exp_vals, labels=LABELS[:3], tolerance=tol)
        light_key = Expected(values=key.value, labels=LABELS[:3], tolerance=tol)
        light_mis = [Misconception(c, v) for c, v in _light_mistakes(grid, s, t, a, b)]
        steps.append(TutorStep(
            name="light", title_de="Wert der Light-Map (bilinear)",
            title_en="The light map's value (bilinear)", expected=light_exp, key=key.value,
            mistakes=tuple(_clean(light_key, light_exp, light_mis)), after=("ab",),
        ))  # fmt: skip
        lg = given.get("light")
        light = (tuple(Fraction(v) for v in lg) if lg is not None and len(lg) == 3
                 else light_exp_vals)  # fmt: skip
        full_key = _value_expected(params)
        full_exp = Expected(values=_whole(texel, light), labels=LABELS, tolerance=tol,
                            rows=ROWS, parts=PARTS)  # fmt: skip
        own = lg is not None or ab is not None
        mis = _value_mistakes(params, light if own else None, a, b)
        steps.append(TutorStep(
            name="colour", title_de="Angezeigte Farbe (Gesamtergebnis)",
            title_en="The colour shown (the whole answer)", expected=full_exp,
            key=full_key.values, mistakes=tuple(_clean(full_key, full_exp, mis)),
            after=("ab", "light"),
        ))  # fmt: skip
        return tuple(steps)

    # -- texts ----------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        if params.get("question") == PHONG:
            return choice.statement(QUESTION, params["options"], OPTIONS, lang)
        texel, grid, s, t = _read(params)
        w, h = _size(grid)
        exp = self.key(params)
        base = params.get("base_size")
        base_de = f" (die Textur selbst hat {base[0]}×{base[1]} Texel)" if base else ""
        base_en = f" (the texture itself has {base[0]}×{base[1]} texels)" if base else ""
        text = tr(
            lang,
            de=f"An einem Fragment hat das Texel der Textur die Farbe c = "
            f"{point_text(texel, lang)}. Die vorberechnete Beleuchtung liegt in einer Light-Map "
            f"mit nur {w}×{h} Texeln{base_de}; ihre Werte (RGB) stehen in der Tabelle. Texel "
            f"(i, j): Spalte i in s-Richtung, Zeile j in t-Richtung. "
            f"{kb.rows_convention('de')}\n"
            f"Die Light-Map wird an (s, t) = {point_text((s, t), lang)} mit GL_LINEAR und "
            "GL_CLAMP_TO_EDGE abgetastet und moduliert die Texelfarbe. Welchen Wert L liefert "
            "die Light-Map, und welche Farbe wird angezeigt?",
            en=f"At a fragment the texture's texel has the colour c = "
            f"{point_text(texel, lang)}. The precomputed lighting is stored in a light map of "
            f"only {w}×{h} texels{base_en}; its values (RGB) are in the table. Texel (i, j): "
            f"column i along s, row j along t. {kb.rows_convention('en')}\n"
            f"The light map is sampled at (s, t) = {point_text((s, t), lang)} with GL_LINEAR "
            "and GL_CLAMP_TO_EDGE and modulates the texel colour. Which value L does the light "
            "map give, and which colour is shown?",
        )
        table = kb.Figure(
            "table",
            {
                "header": ["j \\ i"] + [str(i) for i in range(w)],
                "rows": [  # the top row first, each labelled with its j (rows_convention)
                    [str(j)] + [point_text(c, lang) for c in grid[j]] for j in reversed(range(h))
                ],
                "origin": "bottom-left",
            },
            caption=tr(lang, de="Light-Map", en="Light map"),
        )
        pic = kb.Figure(
            "colors",
            {
                "cells": [
                    [[min(1.0, float(x)) for x in c] for c in grid[j]] for j in reversed(range(h))
                ],  # fmt: skip
                "label": tr(lang, de="Light-Map", en="Light map"),
                "origin": "bottom-left",
            },
            caption=tr(
                lang,
                de="Light-Map als Bild (Werte über 1 hell gezeigt)",
                en="Light map as a picture (values above 1 shown bright)",
            ),
        )
        return kb.Statement(
            text=text, figures=(table, pic), answer_format=_answer_format(exp, lang)
        )

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        if params.get("question") == PHONG:
            return choice.explain(REASONING, params["options"], lang)
        texel, grid, s, t = _read(params)
        w, h = _size(grid)
        b = bilinear_exact(grid, s, t, WRAP)
        exp = self.expected(params)
        places = exp.tolerance.canonical_places()

        def axis(name: str, c: Fraction, n: int, u: Fraction, i0: int, i1: int, wgt: Fraction,
                 idx: str, wname: str) -> Step:  # fmt: skip
            raw = u - wgt
            clamp = ""
            if (int(raw), int(raw) + 1) != (i0, i1):
                clamp = tr(lang,
                           de=f"; GL_CLAMP_TO_EDGE begrenzt {int(raw)}, {int(raw) + 1} auf "
                           f"0 … {n - 1}: {idx}0 = {i0}, {idx}1 = {i1}",
                           en=f"; GL_CLAMP_TO_EDGE clamps {int(raw)}, {int(raw) + 1} to "
                           f"0 … {n - 1}: {idx}0 = {i0}, {idx}1 = {i1}")  # fmt: skip
            coord = "u" if name == "s" else "v"
            return Step(
                title=tr(
                    lang,
                    de=f"Texel und Gewicht entlang {name}",
                    en=f"Texels and weight along {name}",
                ),  # fmt: skip
                formula=f"{coord} = {name}·{'w' if name == 's' else 'h'} − ½, "
                f"{idx}0 = ⌊{coord}⌋, {idx}1 = {idx}0 + 1, {wname} = {coord} − {idx}0",
                substitution=f"{coord} = {num(c, lang)}·{n} − ½ = {num(u, lang)}, "
                f"{idx}0 = {int(raw)}{clamp}",
                exact=f"{wname} = {num(wgt, lang)}",
                note=tr(
                    lang,
                    de=f"Texelmitten liegen bei {idx} + ½ (OpenGL 4.6 §8.14.2).",
                    en=f"Texel centres lie at {idx} + ½ (OpenGL 4.6 §8.14.2).",
                ),  # fmt: skip
            )

        a_, be = num(b.alpha, lang), num(b.beta, lang)
        om_a, om_b = num(1 - b.alpha, lang), num(1 - b.beta, lang)
        steps = [
            axis("s", s, w, b.u, b.i0, b.i1, b.alpha, "i", "α"),
            axis("t", t, h, b.v, b.j0, b.j1, b.beta, "j", "β"),
            Step(
                title=tr(
                    lang, de="Mischen entlang s (zwei Zeilen)", en="Blend along s (two rows)"
                ),  # fmt: skip
                formula="τ_j = (1 − α)·τ[i0, j] + α·τ[i1, j]",
                substitution=f"j = {b.j0}: {om_a}·{point_text(grid[b.j0][b.i0], lang)} + {a_}·"
                f"{point_text(grid[b.j0][b.i1], lang)}; j = {b.j1}: {om_a}·"
                f"{point_text(grid[b.j1][b.i0], lang)} + {a_}·{point_text(grid[b.j1][b.i1], lang)}",
                exact=f"{point_text(b.row0, lang)}; {point_text(b.row1, lang)}",
            ),
            Step(
                title=tr(
                    lang,
                    de="Mischen entlang t: Wert der Light-Map",
                    en="Blend along t: the light map's value",
                ),  # fmt: skip
                formula="L = (1 − β)·τ_j0 + β·τ_j1",
                substitution=f"{om_b}·{point_text(b.row0, lang)} + {be}·{point_text(b.row1, lang)}",
                exact=point_text(b.value, lang),
                decimal=point_text(b.value, lang, places),
            ),
            Step(
                title=tr(lang, de="Modulieren: angezeigte Farbe", en="Modulate: the colour shown"),
                formula="c ⊙ L = (c_R·L_R, c_G·L_G, c_B·L_B)",
                substitution=f"{point_text(texel, lang)} ⊙ {point_text(b.value, lang)}",
                exact=point_text(modulate(texel, b.value), lang),
                decimal=point_text(modulate(texel, b.value), lang, places),
                note=tr(
                    lang,
                    de="Die Light-Map wird multipliziert, nicht addiert.",
                    en="The light map multiplies, it is not added.",
                ),
            ),  # fmt: skip
        ]
        return Solution(
            steps=tuple(steps),
            answer_exact="; ".join(" ".join(num(v, lang) for v in exp.values[k:k + 3])
                                   for k in (0, 3)),
            answer_decimal=exp.canonical(lang),
            conventions=(tr(lang,
                            de="GL_LINEAR mit u = s·w − ½ und GL_CLAMP_TO_EDGE.",
                            en="GL_LINEAR with u = s·w − ½ and GL_CLAMP_TO_EDGE."),),
        )  # fmt: skip


def _clean(key: Expected, exp: Expected, mis: Sequence[Misconception]) -> tuple[Misconception, ...]:
    """Step mistakes that an answer can show (:func:`~cgtutor.kinds.base.step_mistakes`; the
    key and the step share the exercise's tolerance)."""
    return kb.step_mistakes(exp, key.values, [(m.code, m.values) for m in mis])


def _rgb(value: Any, exercise: str | None, fld: str) -> list[int | str]:
    v = schema.vector(value, 3, exercise=exercise, field=fld)
    for k, c in enumerate(v):
        if not 0 <= c <= MAX_COLOR:
            raise SheetError(f"must lie in [0, {MAX_COLOR}]", exercise=exercise,
                             field=f"{fld}[{k}]",
                             message_de=f"muss in [0; {MAX_COLOR}] liegen")  # fmt: skip
    return [_json(c) for c in v]


def _answer_format(exp: Expected, lang: str) -> str:
    places = exp.tolerance.canonical_places()
    from cgtutor.answers import format_number

    ex = " ".join(format_number(Fraction(k, 4), places, lang) for k in (1, 2, 3))
    ex2 = " ".join(format_number(Fraction(k, 8), places, lang) for k in (1, 2, 3))
    return tr(
        lang,
        de=f"Antwort: sechs Zahlen, erst der Wert L der Light-Map (R G B), dann nach „;“ die "
        f"angezeigte Farbe (R G B), {exp.tolerance.describe('de')}, z. B. {ex}; {ex2}",
        en=f"Answer: six numbers, first the light map's value L (R G B), then after ';' the "
        f"colour shown (R G B), {exp.tolerance.describe('en')}, e.g. {ex}; {ex2}",
    )


KIND = LightmapKind(
    name="lightmap",
    title_de="Light-Map: bilinear abgetastet und moduliert",
    title_en="Light map: sampled bilinearly and modulated",
    messages=MESSAGES,
)


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    """The light map sampled by the driver (GL_LINEAR on an RGB32F texture, clamp to edge)."""
    if params.get("question") == PHONG:
        out.notes.append(tr(lang, de="Eine Auswahlfrage: nichts zu zeichnen.",
                            en="A multiple-choice question: nothing to draw."))  # fmt: skip
        return
    import numpy as np

    from cgtutor.gl.maps import sample_lightmap

    texel, grid, s, t = _read(params)
    key = bilinear_exact(grid, s, t, WRAP).value
    got = sample_lightmap(grid, float(s), float(t))
    for c, k, g in zip(CHANNELS, key, np.ravel(got), strict=True):
        ok = abs(float(g) - float(k)) <= GL_TOLERANCE * max(1.0, abs(float(k)))
        out.rows.append((f"L {c}", f"{float(k):.6f}", f"{float(g):.6f}", ok))
    out.notes.append(tr(
        lang,
        de="Der Treiber rechnet in float32 (Koordinaten, Gewichte, Texel); der Lösungsschlüssel "
        "ist exakt.",
        en="The driver computes in float32 (coordinates, weights, texels); the key exactly.",
    ))  # fmt: skip


#: The driver's float32 bilinear sample against the exact key (relative to max(1, |L|)):
#: float32 weights and texels, a few ulps (2⁻²³ ≈ 1.2e-7) each.
GL_TOLERANCE = 1e-5
