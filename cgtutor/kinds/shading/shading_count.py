"""Exercise kind ``shading-count``: lighting evaluations for one triangle (conventions §2, §3).

How often does the lighting model run when one triangle is drawn with flat, Gouraud and Phong
shading? Flat: once per triangle; Gouraud: once per vertex (3); Phong shading: once per covered
pixel (fragment), counted with pixel centres and the top-left tie rule of docs/conventions.md §3
(:func:`cgtutor.math.shading.coverage`).

Parameters (a sheet table or a generated variant)::

    triangle = [[1, 1], [12, 3], [4, 14]]   # window coordinates, pixels, y up; exact
    viewport = [16, 16]                     # width, height in pixels (1..4096)
    tolerance = { ... }                     # optional, ignored: the answer is three integers

The general answer. The slides ask "how often per triangle?" and answer "1, 3, once per covered
pixel". That answer is read in either language and any case: ``1 3 Pixel``, ``1 3 pixels``,
``1, 3, einmal pro bedecktem Pixel``, ``1 3 once per pixel``, ``1 3 Fragmente``; but the
statement asks for the count of a drawn triangle, and the word is right for every triangle,
as are 1 and 3: it scores 0 (code ``general-word``, its feedback says that the count is
asked, without giving it). For the same reason 1 and 3 earn no credit of their own (the null
answer ``1 3 0`` makes them "given away"): only the count of this triangle does. A word after
a number is read as its unit (``1 3 12 Pixel`` is ``1 3 12``). In the steps (``practice
--steps``) the word is read at the steps ``phong`` and ``answer`` (and scores 0 there), at
``pixels`` it is refused as unreadable.

Steps (:meth:`ShadingCountKind.steps`): ``flat`` (1), ``gouraud`` (3), ``pixels`` (the covered
pixel centres, counted), ``phong`` (= the student's own count, follow-through), ``answer``
(the three counts; its Phong part follows the student's own ``pixels``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Answer, Scalar, Tolerance, parse_answer
from cgtutor.errors import AnswerFormatError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import CheckResult, Expected, Figure, Misconception, Step, TutorStep, tr
from cgtutor.kinds.text import num, point_text
from cgtutor.math.shading import (
    FLAT_EVALUATIONS_PER_TRIANGLE,
    GOURAUD_EVALUATIONS_PER_TRIANGLE,
    Coverage,
    coverage,
)
from cgtutor.records import replace

#: Largest viewport side a sheet may ask for: the picture of every pixel is part of the
#: statement, the solution and each export, so this bounds their size (64 × 64 pixels: about
#: 110 KB for the largest export; 4096 × 4096 made a 554 MB GIFT file). docs/security.md.
MAX_VIEWPORT = 64
#: Viewport sides of generated exercises (like the slides' 16 × 16).
GEN_VIEWPORT_MIN, GEN_VIEWPORT_MAX = 8, 16
#: Fewest and most covered pixels of a generated triangle (countable by hand).
GEN_MIN_PIXELS, GEN_MAX_PIXELS = 4, 80
#: Tries before the generator falls back to the slides' triangle.
GEN_TRIES = 200
#: One in this many generated variants has pixel centres exactly on an edge.
GEN_TIE_ONE_IN = 3
#: More covered rows than this are summarised in one step of the worked solution.
MAX_ROW_STEPS = 40
#: The slides' triangle (docs/conventions.md §3: Mesa covers 69 pixels in 16 × 16).
SLIDES_TRIANGLE = ((1, 1), (12, 3), (4, 14))
SLIDES_VIEWPORT = (16, 16)

FIELDS = ("triangle", "viewport", "tolerance")
LABELS = ("Flat", "Gouraud", "Phong")
HALF = Fraction(1, 2)

Point = tuple[Fraction, Fraction]

#: The slides' general answer for Phong shading, "once per covered pixel", written after the
#: numbers (case-insensitive): ``Pixel``, ``pixels``, ``einmal pro bedecktem Pixel``,
#: ``once per covered pixel``, ``Fragmente``. After a number it is read as the number's unit.
_GENERAL = re.compile(
    r"(?:(?:einmal|once)\s+)?(?:(?:pro|je|per|for\s+each|for\s+every|each|every)\s+)?"
    r"(?:(?:bedeckte[mnrs]?|covered)\s+)?(?:pixel[ns]?|fragment(?:e|en|s)?)\s*[.!]?\s*\Z",
    re.IGNORECASE,
)
#: Steps at which the general answer is accepted (``pixels`` asks for the count itself).
GENERAL_STEPS = ("phong", "answer")

if TYPE_CHECKING:
    import random

    from cgtutor.kinds.glcheck import GLComparison


# -- geometry helpers (private; the coverage itself is cgtutor.math.shading.coverage) ------------
def _points(params: Mapping[str, Any]) -> list[Point]:
    return [(Fraction(schema.exact(x)), Fraction(schema.exact(y))) for x, y in params["triangle"]]


def _cross(a: Point, b: Point, c: Point) -> Fraction:
    """Twice the signed area of a, b, c (positive when counter-clockwise)."""
    return (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])


def _ccw_order(pts: Sequence[Point]) -> list[int]:
    """Vertex indices in counter-clockwise order, starting with the first vertex."""
    return [0, 1, 2] if _cross(*pts) > 0 else [0, 2, 1]


def _edge_centres(a: Point, b: Point, width: int, height: int) -> set[tuple[int, int]]:
    """Pixels (i, j) of the viewport whose centre lies exactly on the closed segment a–b.

    On integers: the coordinates are scaled by ``s``, twice their common denominator, so that
    a pixel centre (i + ½, j + ½) is (i·s + s/2, j·s + s/2); the centre of row j lies on the
    line where column i = ((j·s + s/2 − Ya)·ΔX + (Xa − s/2)·ΔY) / (s·ΔY) is a whole number."""
    out: set[tuple[int, int]] = set()
    (xa, ya), (xb, yb) = a, b
    if ya == yb:
        j = ya - HALF
        if j.denominator == 1 and 0 <= j < height:
            lo = max(0, math.ceil(min(xa, xb) - HALF))
            hi = min(width - 1, math.floor(max(xa, xb) - HALF))
            out.update((i, int(j)) for i in range(lo, hi + 1))
        return out
    lo = max(0, math.ceil(min(ya, yb) - HALF))
    hi = min(height - 1, math.floor(max(ya, yb) - HALF))
    s = 2 * math.lcm(xa.denominator, ya.denominator, xb.denominator, yb.denominator)
    half = s // 2
    big_xa, big_ya = xa.numerator * (s // xa.denominator), ya.numerator * (s // ya.denominator)
    dx = xb.numerator * (s // xb.denominator) - big_xa
    dy = yb.numerator * (s // yb.denominator) - big_ya
    den = s * dy
    rest = (big_xa - half) * dy
    for row in range(lo, hi + 1):
        col, r = divmod((row * s + half - big_ya) * dx + rest, den)
        if r == 0 and 0 <= col < width:
            out.add((col, row))
    return out


def _ties(pts: Sequence[Point], width: int, height: int) -> set[tuple[int, int]]:
    out: set[tuple[int, int]] = set()
    for k in range(3):
        out |= _edge_centres(pts[k], pts[(k + 1) % 3], width, height)
    return out


def _bbox_pixels(pts: Sequence[Point], width: int, height: int) -> int:
    """Pixels of the viewport whose centre lies in the triangle's (closed) bounding box."""
    xs = [p[0] for p in pts]
    ys = [p[1] for p in pts]
    nx = max(0, min(width - 1, math.floor(max(xs) - HALF)) - max(0, math.ceil(min(xs) - HALF)) + 1)
    ny = max(0, min(height - 1, math.floor(max(ys) - HALF)) - max(0, math.ceil(min(ys) - HALF)) + 1)
    return nx * ny


def _cov(params: Mapping[str, Any]) -> Coverage:
    w, h = params["viewport"]
    return coverage(_points(params), w, h)


def _centre(i: int, j: int, lang: str) -> str:
    return point_text((i + HALF, j + HALF), lang)


def _edge_side(dx: Fraction, dy: Fraction, lang: str) -> str:
    """Which side a counter-clockwise edge is on (y up): the words of the top-left rule."""
    if dy < 0:
        return tr(lang, de="linke Kante, läuft nach unten", en="left edge, runs downward")
    if dy > 0:
        return tr(lang, de="rechte Kante, läuft nach oben", en="right edge, runs upward")
    if dx > 0:
        return tr(lang, de="untere Kante, nach rechts", en="bottom edge, to the right")
    return tr(lang, de="obere Kante, nach links", en="top edge, to the left")


class ShadingCountKind(kb.Kind):
    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    """Lighting evaluations for one triangle: flat, Gouraud, Phong shading."""

    # -- generate ---------------------------------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        want_ties = rng.randint(1, GEN_TIE_ONE_IN) == 1
        for _ in range(GEN_TRIES):
            w = rng.randint(GEN_VIEWPORT_MIN, GEN_VIEWPORT_MAX)
            h = rng.randint(GEN_VIEWPORT_MIN, GEN_VIEWPORT_MAX)
            tri = [[rng.randint(0, w), rng.randint(0, h)] for _ in range(3)]
            params = {"triangle": tri, "viewport": [w, h]}
            pts = _points(params)
            if _cross(*pts) == 0:
                continue
            cov = coverage(pts, w, h)
            if not GEN_MIN_PIXELS <= cov.count <= GEN_MAX_PIXELS:
                continue
            ties = _ties(pts, w, h)
            if bool(ties) != want_ties:
                continue
            if want_ties and not any(cov.mask[j, i] for i, j in ties):
                continue  # the tie rule must decide at least one pixel in its favour
            exp = self.expected(params)
            wrong = _misconceptions(params)
            if not kb.distinct_misconceptions(exp, wrong, self.null_answers(params)):
                continue
            return params
        return {"triangle": [list(p) for p in SLIDES_TRIANGLE], "viewport": list(SLIDES_VIEWPORT)}

    # -- validate ---------------------------------------------------------------------------
    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        schema.no_unknown(params, FIELDS, exercise=exercise)
        if "tolerance" in params:  # accepted for uniformity, unused: counts are exact
            schema.table(params["tolerance"], exercise=exercise, field="tolerance")
        vp = schema.require(params, "viewport", exercise=exercise)
        schema.sized(vp, 2, "expected [width, height] in pixels",
                     "erwartet wird [Breite, Höhe] in Pixeln", exercise=exercise, field="viewport",
                     show=True)  # fmt: skip
        w, h = (
            schema.integer(
                v, exercise=exercise, field=f"viewport[{k}]", minimum=1, maximum=MAX_VIEWPORT
            )
            for k, v in enumerate(vp)
        )
        raw = schema.require(params, "triangle", exercise=exercise)
        schema.sized(raw, 3, "expected three vertices [[x, y], [x, y], [x, y]]",
                     "erwartet werden drei Eckpunkte [[x, y], [x, y], [x, y]]", exercise=exercise,
                     field="triangle", show=True)  # fmt: skip
        vecs = [
            schema.vector(p, 2, exercise=exercise, field=f"triangle[{k}]")
            for k, p in enumerate(raw)
        ]
        pts = [(v[0], v[1]) for v in vecs]
        if _cross(*pts) == 0:
            raise SheetError(
                "the three vertices lie on one line: a triangle of zero area covers no pixel",
                exercise=exercise,
                field="triangle",
                message_de="die drei Eckpunkte liegen auf einer Geraden: Ein Dreieck ohne "
                "Flächeninhalt bedeckt kein Pixel",
            )
        return {
            "triangle": [[schema.to_json_number(c) for c in p] for p in pts],
            "viewport": [w, h],
        }

    # -- answer key and mistakes ------------------------------------------------------------
    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        exp = self.compute_key(params)
        core = _misconceptions(params)
        return exp, (*core, *_more(params, exp, core))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        n = _cov(params).count
        return Expected(
            values=(
                Fraction(FLAT_EVALUATIONS_PER_TRIANGLE),
                Fraction(GOURAUD_EVALUATIONS_PER_TRIANGLE),
                Fraction(n),
            ),
            labels=LABELS,
            tolerance=Tolerance.absolute(0),
            integer=True,
        )

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart (the others may coincide with one of
        them or a null answer: then grading lists every one)."""
        return _misconceptions(params)

    # -- the general answer ("1 3 Pixel") -------------------------------------------------
    FAST_PARSE = True  # plain numbers are read by the grammar; only the word is the kind's
    SHARED_GRADE = True  # the word alone adds a note (grade); plain numbers get the shared model

    def read_answer(
        self, params: Mapping[str, Any], text: str, exp: Expected, lang: str | None
    ) -> Answer:
        """The grammar's numbers, or the slides' general answer ``1 3 Pixel`` (the word
        stands for the Phong count, so it is read as the key's count)."""
        general = Fraction(exp.values[-1]) if len(exp.values) == len(LABELS) else None
        return _parse(text, exp, lang, general)

    def parse_step(
        self, params: Mapping[str, Any], st: TutorStep, text: str, *, lang: str | None = None
    ) -> Answer:
        general = Fraction(st.key[-1]) if st.name in GENERAL_STEPS else None
        return _parse(text, st.expected, lang, general)

    def grade(
        self,
        params: Mapping[str, Any],
        answer: Answer,
        lang: str = "de",
        *,
        exp: Expected | None = None,
        wrong: Sequence[Misconception] | None = None,
        policy: kb.Policy = kb.DEFAULT_POLICY,
    ) -> CheckResult:
        res = super().grade(params, answer, lang, exp=exp, wrong=wrong, policy=policy)
        if not is_general(answer.text):
            return res
        # the word stands in for the count: nothing of this triangle was computed
        if res.code is not None and res.code in self.messages and res.code != GENERAL_WORD:
            return replace(res, verdict=kb.Verdict.INCORRECT, score=0.0)  # a named mistake too
        return _general_verdict(len(LABELS), lang)

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        """All zeros, and the counts that hold for every triangle, 1 and 3, with no count
        for Phong shading (the general answer's numbers): flat and Gouraud earn no credit of
        their own, only the count of this triangle does."""
        out = super().null_answers(params)
        if self.expected(params).values[-1] != 0:
            out.append(Misconception(GENERAL_WORD, (Fraction(1), Fraction(3), Fraction(0))))
        return out

    def check_step(
        self,
        params: Mapping[str, Any],
        name: str,
        text: str,
        lang: str = "de",
        *,
        given: kb.Given | None = None,
    ) -> CheckResult:
        if name in GENERAL_STEPS and is_general(text):
            n = len(LABELS) if name == "answer" else 1
            return _general_verdict(n, lang)
        return super().check_step(params, name, text, lang, given=given)

    # -- steps ------------------------------------------------------------------------------
    def steps(
        self, params: Mapping[str, Any], given: kb.Given | None = None
    ) -> tuple[TutorStep, ...]:
        """flat → gouraud → pixels (the covered centres) → phong (= the student's count) →
        answer (the three counts; Phong follows the student's own count)."""
        given = given or {}
        w, h = params["viewport"]
        n = Fraction(_cov(params).count)
        own = _given_one(given, "pixels", n)
        flat = Fraction(FLAT_EVALUATIONS_PER_TRIANGLE)
        gouraud = Fraction(GOURAUD_EVALUATIONS_PER_TRIANGLE)
        mis = _misconceptions(params)
        by_code: dict[str, list[tuple[Fraction, ...]]] = {}
        for m in mis:
            by_code.setdefault(m.code, []).append(tuple(Fraction(v) for v in m.values))

        def one(label: str, value: Fraction) -> Expected:
            return Expected(
                values=(value,), labels=(label,), tolerance=Tolerance.absolute(0), integer=True
            )

        def pick(e: Expected, ms: Sequence[Misconception]) -> tuple[Misconception, ...]:
            kept = kb.keep_distinct(e, ms)
            return tuple(m for m in kept if any(v != 0 for v in m.values))

        pixel_codes = ("bbox-pixels", "viewport-pixels", "area-as-pixels", "ties-counted-twice",
                       "ties-excluded")  # fmt: skip
        e_flat = one("flat", flat)
        e_gouraud = one("Gouraud", gouraud)
        e_pixels = one("covered pixels", n)
        e_phong = one("Phong", own)
        e_answer = replace(self.expected(params), values=(flat, gouraud, own))
        ans_mis = [
            Misconception(m.code, (m.values[0], m.values[1], own))
            if m.code in ("gouraud-once", "swapped-gouraud-flat")
            else m
            for m in mis
        ]
        return (
            TutorStep(
                name="flat", title_de="Flat Shading: Auswertungen pro Dreieck",
                title_en="flat shading: evaluations per triangle", expected=e_flat, key=(flat,),
                mistakes=pick(e_flat, [Misconception("swapped-gouraud-flat", (gouraud,))]),
            ),
            TutorStep(
                name="gouraud", title_de="Gouraud-Shading: Auswertungen pro Dreieck",
                title_en="Gouraud shading: evaluations per triangle", expected=e_gouraud,
                key=(gouraud,), mistakes=pick(e_gouraud, [Misconception("gouraud-once", (flat,))]),
            ),
            TutorStep(
                name="pixels", title_de="Bedeckte Pixel (Mittelpunkt im Dreieck)",
                title_en="covered pixels (centre inside the triangle)", expected=e_pixels,
                key=(n,),
                mistakes=pick(
                    e_pixels,
                    [Misconception(c, (v[2],)) for c in pixel_codes for v in by_code.get(c, [])],
                ),
            ),
            TutorStep(
                name="phong", title_de="Phong-Shading: Auswertungen (einmal pro bedecktem Pixel)",
                title_en="Phong shading: evaluations (once per covered pixel)", expected=e_phong,
                key=(n,),
                mistakes=pick(
                    e_phong,
                    [
                        Misconception("phong-three", (gouraud,)),
                        Misconception("phong-once", (flat,)),
                    ],
                ),
                after=("pixels",),
            ),
            TutorStep(
                name="answer", title_de="Ergebnis: Flat, Gouraud, Phong",
                title_en="result: flat, Gouraud, Phong", expected=e_answer,
                key=(flat, gouraud, n), mistakes=pick(e_answer, ans_mis), after=("pixels",),
            ),
        )  # fmt: skip

    # -- statement --------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        w, h = params["viewport"]
        pts = _points(params)
        names = ("a", "b", "c")
        corners = ", ".join(f"{nm} = {point_text(p, lang)}" for nm, p in zip(names, pts))
        text = tr(
            lang,
            de=(
                f"Ein Dreieck mit den Ecken {corners} (Fensterkoordinaten in Pixeln, y nach oben) "
                f"wird in einen Viewport von {w} × {h} Pixeln gerastert. Wie oft wird das "
                "Beleuchtungsmodell beim Flat Shading, beim Gouraud-Shading und beim "
                "Phong-Shading ausgewertet? Ein Pixel (i, j) ist bedeckt, wenn sein Mittelpunkt "
                f"(i + ½, j + ½) im Dreieck liegt. {kb.rows_convention('de', 'y')}"
            ),
            en=(
                f"A triangle with the vertices {corners} (window coordinates in pixels, y up) is "
                f"rasterized into a viewport of {w} × {h} pixels. How often is the lighting model "
                "evaluated with flat shading, with Gouraud shading and with Phong shading? A pixel "
                "(i, j) is covered when its centre (i + ½, j + ½) lies inside the triangle. "
                f"{kb.rows_convention('en', 'y')}"
            ),
        )
        if _ties(pts, w, h):
            text += " " + tr(
                lang,
                de=(
                    "Liegt ein Mittelpunkt genau auf einer Kante, gilt die Top-Left-Regel (y nach "
                    "oben, Ecken gegen den Uhrzeigersinn): Er zählt nur auf einer linken Kante "
                    "(sie läuft nach unten) oder einer unteren Kante (waagrecht nach rechts)."
                ),
                en=(
                    "A centre exactly on an edge follows the top-left rule (y up, vertices "
                    "counter-clockwise): it counts only on a left edge (running downward) or a "
                    "bottom edge (running horizontally to the right)."
                ),
            )
        marks = sorted(
            {
                (h - 1 - min(h - 1, max(0, math.floor(y))), min(w - 1, max(0, math.floor(x))))
                for x, y in pts
            }
        )
        fig = Figure(
            type="mask",
            data={
                "mask": [[False] * w for _ in range(h)],
                "marks": [list(m) for m in marks],
                "origin": "bottom-left",  # rows are stored top first and labelled by y
                "triangle": [[float(x), float(y)] for x, y in pts],  # drawn on the grid
            },
            caption=tr(
                lang,
                de=(
                    f"Viewport {w} × {h}, Pixel (0; 0) unten links; markiert: die Pixel, an "
                    "deren linker unterer Ecke (bzw. in denen) die Dreiecksecken liegen"
                ),
                en=(
                    f"Viewport {w} × {h}, pixel (0, 0) at the bottom left; marked: the pixels "
                    "whose lower-left corner is (or which contain) a triangle vertex"
                ),
            ),
        )
        fmt = tr(
            lang,
            de=(
                "Antwort: drei ganze Zahlen Flat Gouraud Phong, durch Leerzeichen getrennt, "
                f"{Tolerance.absolute(0).describe('de')}, z. B. 7 8 9"
            ),
            en=(
                "Answer: three whole numbers flat Gouraud Phong, separated by spaces, "
                f"{Tolerance.absolute(0).describe('en')}, e.g. 7 8 9"
            ),
        )
        return kb.Statement(text=text, figures=(fig,), answer_format=fmt)

    # -- worked solution --------------------------------------------------------------------
    def explain(self, params: Mapping[str, Any], lang: str) -> kb.Solution:
        w, h = params["viewport"]
        pts = _points(params)
        cov = coverage(pts, w, h)
        order = _ccw_order(pts)
        names = ("a", "b", "c")
        steps: list[Step] = [
            Step(
                title=tr(lang, de="Flat Shading", en="Flat shading"),
                formula=tr(
                    lang,
                    de="eine Auswertung pro Dreieck; die ganze Fläche bekommt diese eine Farbe",
                    en="one evaluation per triangle; the whole face gets that one colour",
                ),
                exact=str(FLAT_EVALUATIONS_PER_TRIANGLE),
                note=tr(
                    lang,
                    de="Die Folien sagen nur „einmal pro Polygon“. In OpenGL erhält die Fläche "
                    "die Farbe des „Provoking Vertex“, standardmäßig des letzten Eckpunkts "
                    "(GL_LAST_VERTEX_CONVENTION).",
                    en='The slides say only "once per polygon". In OpenGL the face gets the '
                    "colour of the provoking vertex, by default the last one "
                    "(GL_LAST_VERTEX_CONVENTION).",
                ),
            ),
            Step(
                title=tr(lang, de="Gouraud-Shading", en="Gouraud shading"),
                formula=tr(
                    lang,
                    de="eine Auswertung pro Ecke, die Farben werden über das Dreieck interpoliert",
                    en="one evaluation per vertex; the colours are interpolated over the triangle",
                ),
                substitution=tr(lang, de="3 Ecken a, b, c", en="3 vertices a, b, c"),
                exact=str(GOURAUD_EVALUATIONS_PER_TRIANGLE),
            ),
        ]
        edges = []
        for k in range(3):
            p, q = order[k], order[(k + 1) % 3]
            (xa, ya), (xb, yb) = pts[p], pts[q]
            dx, dy = xb - xa, yb - ya
            edges.append(
                f"E_{names[p]}{names[q]}(x, y) = ({num(dx, lang)})·(y − {num(ya, lang)})"
                f" − ({num(dy, lang)})·(x − {num(xa, lang)})"
            )
        ccw = " → ".join(names[k] for k in order)
        steps.append(
            Step(
                title=tr(
                    lang, de="Phong-Shading: Kantenfunktionen", en="Phong shading: edge functions"
                ),
                formula=tr(
                    lang,
                    de=(
                        "eine Auswertung pro bedecktem Pixel (Fragment); Pixel (i, j) bedeckt ⇔ "
                        "E(i + ½, j + ½) ≥ 0 für alle drei Kanten, E_pq(x, y) = "
                        "(q_x − p_x)(y − p_y) − (q_y − p_y)(x − p_x)"
                    ),
                    en=(
                        "one evaluation per covered pixel (fragment); pixel (i, j) covered ⇔ "
                        "E(i + ½, j + ½) ≥ 0 for all three edges, E_pq(x, y) = "
                        "(q_x − p_x)(y − p_y) − (q_y − p_y)(x − p_x)"
                    ),
                ),
                substitution=tr(
                    lang, de=f"gegen den Uhrzeigersinn {ccw}: ", en=f"counter-clockwise {ccw}: "
                )
                + "; ".join(edges),
                note=tr(
                    lang,
                    de="Bei E = 0 (Mittelpunkt auf der Kante) entscheidet die Top-Left-Regel.",
                    en="E = 0 (centre on the edge) is decided by the top-left rule.",
                ),
            )
        )
        spans: list[tuple[int, int, int]] = []
        for j in range(h):
            cols = [i for i in range(w) if cov.mask[j, i]]
            if cols:
                spans.append((j, cols[0], cols[-1]))
        if len(spans) <= MAX_ROW_STEPS:
            for j, i0, i1 in spans:
                steps.append(
                    Step(
                        title=tr(
                            lang,
                            de=f"Zeile j = {j} (y = {num(j + HALF, lang)})",
                            en=f"row j = {j} (y = {num(j + HALF, lang)})",
                        ),
                        substitution=tr(
                            lang, de=f"Pixel i = {i0} … {i1}", en=f"pixels i = {i0} … {i1}"
                        ),
                        exact=str(i1 - i0 + 1),
                    )
                )
        else:
            steps.append(
                Step(
                    title=tr(lang, de="Zeilen zählen", en="count the rows"),
                    substitution=tr(
                        lang,
                        de=f"{kb.counted(len(spans), 'Zeile', 'Zeilen')} j = {spans[0][0]} … "
                        f"{spans[-1][0]}",
                        en=f"{kb.counted(len(spans), 'row', 'rows')} j = {spans[0][0]} … "
                        f"{spans[-1][0]}",
                    ),
                    exact=str(cov.count),
                )
            )
        conventions: list[str] = []
        on_edges: dict[tuple[int, int], list[str]] = {}
        for k in range(3):
            p, q = order[k], order[(k + 1) % 3]
            dx, dy = pts[q][0] - pts[p][0], pts[q][1] - pts[p][1]
            side = _edge_side(dx, dy, lang)
            for c in _edge_centres(pts[p], pts[q], w, h):
                on_edges.setdefault(c, []).append(f"{names[p]}→{names[q]} ({side})")
        ties = sorted(on_edges, key=lambda t: (t[1], t[0]))
        if ties:
            listed = "; ".join(
                f"{_centre(i, j, lang)} {tr(lang, de='auf', en='on')} "
                + tr(lang, de=" und ", en=" and ").join(on_edges[(i, j)])
                + ": "
                + (
                    tr(lang, de="gezählt", en="counted")
                    if cov.mask[j, i]
                    else tr(lang, de="nicht gezählt", en="not counted")
                )
                for i, j in ties
            )
            rule = tr(
                lang,
                de=(
                    "Top-Left-Regel (Mesa, Direct3D; y nach oben, Ecken gegen den Uhrzeigersinn): "
                    "ein Mittelpunkt auf einer Kante zählt nur, wenn die Kante nach unten läuft "
                    "(linke Kante) oder waagrecht nach rechts (untere Kante); so gehört er zu "
                    "genau einem von zwei Dreiecken mit gemeinsamer Kante."
                ),
                en=(
                    "Top-left rule (Mesa, Direct3D; y up, vertices counter-clockwise): a centre "
                    "on an edge counts only when the edge runs downward (left edge) or "
                    "horizontally to the right (bottom edge); so it belongs to exactly one of two "
                    "triangles sharing the edge."
                ),
            )
            steps.append(
                Step(
                    title=tr(lang, de="Mittelpunkte auf einer Kante", en="centres on an edge"),
                    substitution=listed,
                    note=rule,
                )
            )
            conventions.append(rule)
        row_sum = " + ".join(str(i1 - i0 + 1) for _, i0, i1 in spans) or "0"
        steps.append(
            Step(
                title=tr(lang, de="Phong-Shading: Summe", en="Phong shading: total"),
                substitution=row_sum if len(spans) <= MAX_ROW_STEPS else "",
                exact=str(cov.count),
            )
        )
        answer = f"{FLAT_EVALUATIONS_PER_TRIANGLE} {GOURAUD_EVALUATIONS_PER_TRIANGLE} {cov.count}"
        return kb.Solution(
            steps=tuple(steps),
            answer_exact=answer,
            answer_decimal=answer,
            conventions=tuple(conventions),
        )


def _misconceptions(params: Mapping[str, Any]) -> list[Misconception]:
    """Every named mistake's answer (three counts) for these parameters."""
    w, h = params["viewport"]
    pts = _points(params)
    cov = coverage(pts, w, h)
    flat = Fraction(FLAT_EVALUATIONS_PER_TRIANGLE)
    gouraud = Fraction(GOURAUD_EVALUATIONS_PER_TRIANGLE)
    n = Fraction(cov.count)
    out = [
        Misconception("gouraud-once", (flat, flat, n)),  # Gouraud once per triangle
        Misconception("phong-three", (flat, gouraud, gouraud)),  # Phong at the vertices
        Misconception("phong-once", (flat, gouraud, flat)),  # Phong shading = model once
        Misconception("swapped-gouraud-flat", (gouraud, flat, n)),
        Misconception("bbox-pixels", (flat, gouraud, Fraction(_bbox_pixels(pts, w, h)))),
        # every pixel of the viewport shaded, not only the covered ones
        Misconception("viewport-pixels", (flat, gouraud, Fraction(w * h))),
    ]
    # The area as typed, and rounded like a count. For integer vertices and no centre on
    # an edge the area *equals* the count (a Pick-like lattice fact), so the mistake only
    # shows where the two differ; it is left out where it would be the right answer.
    area = abs(_cross(*pts)) / 2
    for guess in dict.fromkeys((area, Fraction(math.floor(area + HALF)))):
        if guess != n:
            out.append(Misconception("area-as-pixels", (flat, gouraud, guess)))
    ties = _ties(pts, w, h)
    counted = sum(1 for i, j in ties if cov.mask[j, i])
    if counted < len(ties):  # every centre on an edge counted
        out.append(Misconception("ties-counted-twice", (flat, gouraud, n + len(ties) - counted)))
    if counted > 0:  # no centre on an edge counted
        out.append(Misconception("ties-excluded", (flat, gouraud, n - counted)))
    return out


def _tie_count(pts: Sequence[Point], width: int, height: int, keep: Any) -> int:
    """The centres on an edge that a tie rule keeps: ``keep(dx, dy)`` of every
    counter-clockwise edge (y up) the centre lies on."""
    order = _ccw_order(pts)
    ccw = [pts[k] for k in order]
    n = 0
    for i, j in _ties(pts, width, height):
        c = (i + HALF, j + HALF)
        on = [
            (ccw[(k + 1) % 3][0] - ccw[k][0], ccw[(k + 1) % 3][1] - ccw[k][1])
            for k in range(3)
            if _cross(ccw[k], ccw[(k + 1) % 3], c) == 0
        ]
        n += all(keep(dx, dy) for dx, dy in on)
    return n


def _more(
    params: Mapping[str, Any], exp: Expected, core: Sequence[Misconception]
) -> list[Misconception]:
    """Named mistakes beyond the generator's distinct ones (issue 21); their answers may
    coincide with another mistake's (then grading lists both): flat counted at the vertices,
    Gouraud per pixel, the pixel corner (i, j) tested instead of its centre, the top-left rule
    taken literally in window coordinates (y up: top and left edges kept, where it keeps the
    bottom and left ones)."""
    w, h = params["viewport"]
    pts = _points(params)
    cov = coverage(pts, w, h)
    flat = Fraction(FLAT_EVALUATIONS_PER_TRIANGLE)
    gouraud = Fraction(GOURAUD_EVALUATIONS_PER_TRIANGLE)
    n = Fraction(cov.count)
    shifted = [(x + HALF, y + HALF) for x, y in pts]  # centres of the shifted = corners
    corners = Fraction(coverage(shifted, w, h).count)
    ties = _ties(pts, w, h)
    kept = sum(1 for i, j in ties if cov.mask[j, i])
    top = _tie_count(pts, w, h, lambda dx, dy: dy < 0 or (dy == 0 and dx < 0))
    cands = [
        Misconception("flat-per-vertex", (gouraud, gouraud, n)),
        Misconception("gouraud-per-pixel", (flat, n, n)),
        Misconception("corner-sampled", (flat, gouraud, corners)),
        Misconception("top-edge-kept", (flat, gouraud, n - kept + top)),
    ]
    return [
        m
        for m in cands
        if m.values != exp.values and not any(o.code == m.code and o.values == m.values
                                              for o in core)
    ]  # fmt: skip


def is_general(text: str) -> bool:
    """Whether ``text`` ends in the slides' general answer for Phong shading (a word, not a
    number: ``1 3 Pixel``); ``1 3 12 Pixel`` is not (the word is the count's unit)."""
    m = _GENERAL.search(text) if isinstance(text, str) else None
    if m is None:
        return False
    head = text[: m.start()].rstrip(" \t\n,;:")
    return not head or not head[-1].isdigit() or len(_numbers(head)) < len(LABELS)


def _numbers(head: str) -> list[str]:
    return re.findall(r"[0-9]+(?:[.,][0-9]+)?", head)


def _parse(text: str, exp: Expected, lang: str | None, general: Fraction | None) -> Answer:
    """The grammar's numbers; or numbers followed by the general answer's word (it stands for
    ``general``, the Phong count, where that is accepted), or by ``Pixel`` as their unit."""
    n = len(exp.values)
    m = _GENERAL.search(text) if isinstance(text, str) else None
    if m is None:
        return parse_answer(text, expected_count=n, lang=lang)
    head = text[: m.start()].rstrip(" \t\n,;:")
    if not head.strip():
        values: tuple[Scalar, ...] = ()
    else:
        values = parse_answer(head, expected_count=n, lang=lang).values
    if len(values) == n:  # "12 Pixel": the unit of the count
        return Answer(values=values, rows=None, text=text)
    if general is not None and len(values) == n - 1:
        return Answer(values=(*values, Scalar(float(general), Fraction(general))), rows=None,
                      text=text)  # fmt: skip
    word = m.group().strip()
    if general is None:
        raise AnswerFormatError(
            f"'{word}' stands for a count here: write the number of covered pixels.",
            m.start(),
            text,
            message_de=f"„{word}“ steht hier für eine Anzahl: schreiben Sie die Zahl der "
            "bedeckten Pixel.",
        )
    raise AnswerFormatError(
        f"{n} values are expected: {', '.join(exp.labels)} (the last may be the word 'pixel').",
        m.start(),
        text,
        message_de=f"Erwartet werden {n} Werte: {', '.join(exp.labels)} (der letzte darf das "
        "Wort „Pixel“ sein).",
    )


#: The slides' general answer where the count is asked, or 1 and 3 alone: no evidence.
GENERAL_WORD = "general-word"


def _general_verdict(n: int, lang: str) -> CheckResult:
    """The verdict on the general answer ("once per covered pixel") where the statement asks
    for the count: read, and 0 (the word is right for every triangle; the count is asked)."""
    comps = (True, True, False)[-n:] if n <= 3 else (False,) * n
    basis = tuple("given-away" if c else "wrong" for c in comps)
    msg = KIND.message(GENERAL_WORD, lang)
    return CheckResult(kb.Verdict.INCORRECT, 0.0, msg, GENERAL_WORD, comps, (GENERAL_WORD,), basis)


def _given_one(given: kb.Given, name: str, default: Fraction) -> Fraction:
    """The student's own single value of step ``name``, else ``default``."""
    vals = given.get(name)
    return Fraction(vals[0]) if vals is not None and len(vals) == 1 else default


KIND = ShadingCountKind(
    name="shading-count",
    title_de="Auswertungen des Beleuchtungsmodells pro Dreieck",
    title_en="Lighting evaluations per triangle",
    messages={
        GENERAL_WORD: (
            "Flat Shading einmal und Gouraud-Shading dreimal gilt für jedes Dreieck, und "
            "„einmal pro bedecktem Pixel“ auch; gefragt ist die Zahl für dieses Dreieck: wie "
            "viele Pixelmittelpunkte es bedeckt. Ohne diese Zahl zeigt die Antwort keine "
            "Rechnung und bekommt keine Punkte.",
            "Once for flat and three times for Gouraud shading hold for every triangle, and so "
            'does "once per covered pixel"; the question asks for the count of this triangle: '
            "how many pixel centres it covers. Without that count the answer shows no working "
            "and earns no credit.",
        ),
        "gouraud-once": (
            "Gouraud-Shading wertet das Beleuchtungsmodell nicht einmal pro Dreieck aus, sondern "
            "an jeder Ecke; dazwischen werden die Farben interpoliert.",
            "Gouraud shading does not evaluate the lighting model once per triangle but at every "
            "vertex; the colours in between are interpolated.",
        ),
        "phong-three": (
            "Phong-Shading wertet nicht nur an den Ecken aus: Die Normalen werden interpoliert und "
            "das Beleuchtungsmodell wird für jedes bedeckte Pixel (jedes Fragment) ausgewertet.",
            "Phong shading does not evaluate at the vertices only: the normals are interpolated "
            "and the lighting model runs for every covered pixel (fragment).",
        ),
        "phong-once": (
            "Phong-Shading heißt nicht, das Phong-Modell einmal pro Dreieck auszuwerten: Es wird "
            "für jedes bedeckte Pixel (jedes Fragment) ausgewertet.",
            "Phong shading does not mean evaluating the Phong model once per triangle: it is "
            "evaluated for every covered pixel (fragment).",
        ),
        "swapped-gouraud-flat": (
            "Flat und Gouraud sind vertauscht: Flat Shading wertet einmal pro Dreieck aus, "
            "Gouraud-Shading an jeder Ecke.",
            "Flat and Gouraud are swapped: flat shading evaluates once per triangle, Gouraud "
            "shading at every vertex.",
        ),
        "bbox-pixels": (
            "Gezählt werden nur die Pixel, deren Mittelpunkt im Dreieck liegt, nicht alle Pixel "
            "des umschließenden Rechtecks.",
            "Only pixels whose centre lies inside the triangle count, not every pixel of the "
            "bounding box.",
        ),
        "viewport-pixels": (
            "Phong-Shading wertet nicht für jedes Pixel des Viewports aus, sondern nur für die "
            "Pixel, die das Dreieck bedeckt (deren Mittelpunkt im Dreieck liegt).",
            "Phong shading does not evaluate for every pixel of the viewport, only for the "
            "pixels the triangle covers (whose centre lies inside the triangle).",
        ),
        "area-as-pixels": (
            "Die Fläche des Dreiecks ist nicht die Zahl der bedeckten Pixel: gezählt werden die "
            "Pixelmittelpunkte, die im Dreieck liegen.",
            "The triangle's area is not the number of covered pixels: count the pixel centres "
            "that lie inside the triangle.",
        ),
        "ties-counted-twice": (
            "Ein Mittelpunkt genau auf einer Kante zählt nicht immer: Nach der Top-Left-Regel nur "
            "auf einer linken oder unteren Kante (sonst zählten zwei Nachbardreiecke ihn doppelt).",
            "A centre exactly on an edge does not always count: by the top-left rule only on a "
            "left or bottom edge (else two neighbouring triangles would both count it).",
        ),
        "flat-per-vertex": (
            "Flat Shading wertet das Beleuchtungsmodell einmal pro Dreieck aus, nicht an jeder "
            "Ecke: Das ganze Dreieck erhält eine Farbe.",
            "Flat shading evaluates the lighting model once per triangle, not at every vertex: "
            "the whole triangle gets one colour.",
        ),
        "gouraud-per-pixel": (
            "Gouraud-Shading wertet das Beleuchtungsmodell nur an den drei Ecken aus; an den "
            "Pixeln werden die Farben nur interpoliert, nicht neu berechnet.",
            "Gouraud shading evaluates the lighting model at the three vertices only; at the "
            "pixels the colours are only interpolated, not computed anew.",
        ),
        "corner-sampled": (
            "Getestet wurde die Ecke (i, j) des Pixels statt seines Mittelpunkts. Ein Pixel "
            "gilt als bedeckt, wenn sein Mittelpunkt (i + ½, j + ½) im Dreieck liegt.",
            "The pixel's corner (i, j) was tested instead of its centre. A pixel is covered "
            "when its centre (i + ½, j + ½) lies inside the triangle.",
        ),
        "top-edge-kept": (
            "Auf einer waagrechten Kante zählt ein Mittelpunkt nur, wenn es die untere Kante "
            "ist: Die Top-Left-Regel ist für eine nach unten zeigende y-Achse formuliert; in "
            "Fensterkoordinaten (y nach oben) behält sie linke und untere Kanten.",
            "On a horizontal edge a centre counts only when it is the bottom edge: the top-left "
            "rule is stated for y pointing down; in window coordinates (y up) it keeps left and "
            "bottom edges.",
        ),
        "ties-excluded": (
            "Ein Mittelpunkt genau auf einer linken oder unteren Kante gehört nach der "
            "Top-Left-Regel zum Dreieck und wird mitgezählt.",
            "A centre exactly on a left or bottom edge belongs to the triangle by the top-left "
            "rule and is counted.",
        ),
    },
)


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:

    import numpy as np

    from cgtutor.gl.render import render_coverage
    from cgtutor.kinds.glcheck import SUBPIXEL, frac, mask_rows
    from cgtutor.math.shading import coverage

    tri = [tuple(frac(c) for c in v) for v in params["triangle"]]
    w, h = (int(x) for x in params["viewport"])
    key = coverage(tri, w, h)
    gl = render_coverage([[float(c) for c in v] for v in tri], w, h)
    diff = int(np.count_nonzero(key.mask != gl))
    out.rows.append(
        (
            tr(lang, de="bedeckte Pixel", en="covered pixels"),
            str(key.count),
            str(int(gl.sum())),
            diff == 0,
        )
    )
    out.figures.append(
        Figure(
            "mask",
            {"mask": mask_rows(key.mask), "origin": "bottom-left"},
            tr(lang, de="Lösungsschlüssel", en="answer key"),
        )
    )
    out.figures.append(Figure("mask", {"mask": mask_rows(gl), "origin": "bottom-left"}, "OpenGL"))
    if any((c * SUBPIXEL).denominator != 1 for v in tri for c in v):
        out.notes.append(
            tr(
                lang,
                de="Die Ecken liegen nicht auf dem 1/256-Raster: Der Treiber rundet sie zuerst.",
                en="The corners are not on the 1/256 grid: the driver snaps them first.",
            )
        )
    if any(c < 0 or c > lim for v in tri for c, lim in zip(v, (w, h), strict=True)):
        out.notes.append(
            tr(
                lang,
                de="Das Dreieck ragt aus dem Viewport: Der Treiber schneidet es am Viewport ab "
                "(Clipping), die neuen Ecken werden gerundet (bis 1/512 Pixel).",
                en="The triangle leaves the viewport: the driver clips it and snaps the new "
                "corners (up to 1/512 pixel).",
            )
        )
