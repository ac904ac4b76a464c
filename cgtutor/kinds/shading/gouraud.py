"""Exercise kind ``gouraud``: the Gouraud colour at a pixel of a triangle (conventions §7).

Gouraud shading evaluates the lighting model at the three vertices and interpolates the
*colours* over the triangle. In the image plane the slides interpolate along the two edges
that the pixel's scan line crosses, to the ends of the scan line, and then along the scan line;
that is the same as the barycentric weights of the pixel centre (docs/conventions.md §4, §7),
and the same as what Mesa's smooth interpolation gives (tests/test_gl_shading.py).
:mod:`cgtutor.math.interpolation` does the mathematics, exactly.

Two variants. **Colours** given at the vertices (the answer is exact)::

    triangle = [[1, 1], [7, 2], [3, 6]]       # window coordinates (pixels, y up); exact
    pixel = [3, 3]                            # its centre (3.5, 3.5) must lie inside, or
                                              # on an edge the top-left rule gives it
    colors = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]  # components −1000 … 1000: a float target
                                              # keeps negative values (an 8-bit one clamps)
    method = "scanline"                       # or "barycentric": the way the solution goes
    tolerance = { places = 3 }                # optional (default: 3 places)

**The highlight Gouraud misses**: the vertex colours come from the Phong model at the vertices
(diffuse + specular, directional light and observer, docs/conventions.md §1), and the
vertex normals are chosen so that the highlight lies inside the triangle, where no vertex sees
it::

    triangle = [["0.5", "0.5"], ["6.5", "0.5"], ["0.5", "6.5"]]   # centroid (2.5, 2.5)
    pixel = [2, 2]
    normals = [["0.6", 0, "0.8"], ["-0.6", 0, "0.8"], [0, 0, 1]]  # exact unit vectors
    # (in this small example corner c sees the highlight too; generated exercises keep it
    # off every corner: tests/test_kind_gouraud.py)
    light = [0, 0, 1]                         # direction to the light (same at every point)
    observer = [0, 0, 1]                      # direction to the observer
    reflectance = { diffuse = [0.5, 0.5, 0.5], specular = [0.5, 0.5, 0.5] }
    shininess = 2                             # whole number 0..128
    color = [1, 1, 1]                         # optional light colour (default white)
    ask = "color"                             # "color", "difference" (Phong − Gouraud) or "both"

The answer is R G B (``both``: Gouraud R G B, then the difference R G B).
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from functools import partial
from typing import TYPE_CHECKING, Any

from cgtutor.answers import format_number, fraction_text
from cgtutor.errors import DomainError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Given, Misconception, Number, Step, TutorStep, tr
from cgtutor.kinds.shading import _common as sh
from cgtutor.kinds.text import num, point_text
from cgtutor.math import interpolation as ip

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison

Pair = tuple[Fraction, Fraction]
Vec = tuple[Fraction, Fraction, Fraction]

DEFAULT_TOLERANCE = sh.DEFAULT_TOLERANCE
MAX_COORD = sh.MAX_COORD
MAX_SHININESS = sh.MAX_SHININESS
METHODS = ("scanline", "barycentric")
ASKS = ("color", "difference", "both")
COLOR_FIELDS = ("triangle", "pixel", "colors", "method", "tolerance")
HIGHLIGHT_FIELDS = (
    "triangle",
    "pixel",
    "normals",
    "light",
    "observer",
    "reflectance",
    "shininess",
    "color",
    "ask",
    "tolerance",
)
#: Generated corners lie in 0..GEN_MAX; doubled areas at least GEN_MIN_DOUBLE_AREA.
GEN_MAX = 8
GEN_MIN_DOUBLE_AREA = 12
#: Largest denominator of a generated weight (the doubled area): hand-computable fractions.
GEN_MAX_DENOMINATOR = 40
#: One generated variant in this many is the highlight variant.
GEN_HIGHLIGHT_ONE_IN = 3
GEN_SHININESS = (10, 16, 20, 30, 40)
GEN_TRIES = 400
#: Component values of generated vertex colours.
GEN_COLOR_VALUES = tuple(Fraction(k, 10) for k in range(0, 11))
CHANNELS = sh.CHANNELS
NAMES = sh.NAMES

# misconception codes
SCANLINE_SWAPPED = "scanline-weights-swapped"
EDGE_SWAPPED = "edge-weights-swapped"
WRONG_EDGE_PAIR = "wrong-edge-pair"
NOT_NORMALIZED = "weights-not-normalized"
NEAREST_VERTEX = "nearest-vertex"
WRONG_VERTICES = "weights-wrong-vertices"
AVERAGE = "average-of-vertices"
SEES_HIGHLIGHT = "gouraud-sees-highlight"
VERTEX_SPECULAR_MISSING = "vertex-specular-missing"
DIFFERENCE_REVERSED = "difference-reversed"
NORMAL_NOT_RENORMALIZED = "normal-not-renormalized"
PIXEL_CORNER = "pixel-corner"

MESSAGES: dict[str, tuple[str, str]] = {
    SCANLINE_SWAPPED: (
        "Die Gewichte entlang der Rasterzeile sind vertauscht: Das Ende, dem das Pixel näher "
        "liegt, bekommt das größere Gewicht, t = (x − x_L)/(x_R − x_L) gehört zum rechten Ende.",
        "The weights along the scan line are swapped: the end nearer the pixel gets the larger "
        "weight; t = (x − x_L)/(x_R − x_L) belongs to the right end.",
    ),
    EDGE_SWAPPED: (
        "Entlang der Kanten sind die Gewichte vertauscht: Mit s = (y − p_y)/(q_y − p_y) ist "
        "die Farbe (1 − s)·C_p + s·C_q; die Ecke, der die Rasterzeile näher liegt, zählt mehr.",
        "The weights along the edges are swapped: with s = (y − p_y)/(q_y − p_y) the colour "
        "is (1 − s)·C_p + s·C_q; the corner nearer the scan line counts more.",
    ),
    WRONG_EDGE_PAIR: (
        "Ein Ende der Rasterzeile liegt auf der falschen Kante: Die Rasterzeile schneidet die "
        "lange "
        "Kante (unterste bis oberste Ecke) und die kurze Kante, die ihre Höhe y überspannt; "
        "die mittlere Ecke ist hier kein Ende der Rasterzeile.",
        "One end of the scan line lies on the wrong edge: the scan line crosses the long edge "
        "(lowest to highest corner) and the short edge that spans its height y; the middle "
        "corner is not an end of this scan line.",
    ),
    NOT_NORMALIZED: (
        "Die Gewichte ergeben zusammen nicht 1: Die Teilflächen müssen durch die Fläche des "
        "ganzen Dreiecks geteilt werden, λ_a = A(x, b, c)/A(a, b, c).",
        "The weights do not add up to 1: the partial areas must be divided by the area of the "
        "whole triangle, λ_a = A(x, b, c)/A(a, b, c).",
    ),
    NEAREST_VERTEX: (
        "Das ist die Farbe der nächstgelegenen Ecke (wie beim Flat Shading). Gouraud-Shading "
        "interpoliert die Farben aller drei Ecken über das Dreieck.",
        "This is the colour of the nearest corner (as in flat shading). Gouraud shading "
        "interpolates the colours of all three corners over the triangle.",
    ),
    WRONG_VERTICES: (
        "Die Gewichte gehören zu den falschen Ecken: λ_a ist die Teilfläche gegenüber von a "
        "(x an Stelle von a) und multipliziert die Farbe von a.",
        "The weights belong to the wrong corners: λ_a is the partial area opposite a (x in "
        "place of a) and multiplies the colour of a.",
    ),
    AVERAGE: (
        "Das ist der Mittelwert der drei Eckfarben; er gilt nur im Schwerpunkt. Die Gewichte "
        "hängen von der Lage des Pixels im Dreieck ab.",
        "This is the mean of the three corner colours, which holds only at the centroid. The "
        "weights depend on where the pixel lies in the triangle.",
    ),
    SEES_HIGHLIGHT: (
        "Das ist die Farbe mit Phong-Shading (interpolierte Normale, Beleuchtung am Pixel). "
        "Gouraud-Shading beleuchtet nur die Ecken und interpoliert deren Farben: Ein "
        "Glanzlicht, das keine Ecke sieht, fehlt.",
        "This is the Phong-shaded colour (interpolated normal, lighting at the pixel). Gouraud "
        "shading lights only the corners and interpolates their colours: a highlight that no "
        "corner sees is missing.",
    ),
    VERTEX_SPECULAR_MISSING: (
        "In den Eckfarben fehlt der spekulare Anteil: an jeder Ecke wird das ganze "
        "Phong-Modell ausgewertet, diffus plus spekular.",
        "The corner colours lack the specular term: at each corner the whole Phong model is "
        "evaluated, diffuse plus specular.",
    ),
    DIFFERENCE_REVERSED: (
        "Die Differenz hat das falsche Vorzeichen: gefragt ist Phong minus Gouraud, also wie "
        "viel Gouraud-Shading an Helligkeit fehlt.",
        "The difference has the wrong sign: Phong minus Gouraud is asked, i.e. how much "
        "brightness Gouraud shading misses.",
    ),
    NORMAL_NOT_RENORMALIZED: (
        "Für die Phong-Farbe wurde die interpolierte Normale nicht normiert. Auch wenn die "
        "Eckpunktnormalen die Länge 1 haben, ist ihre Mischung kürzer: N = n/|n|.",
        "For the Phong colour the interpolated normal was not normalised. Even when the vertex "
        "normals have length 1, their blend is shorter: N = n/|n|.",
    ),
    PIXEL_CORNER: (
        "Gerechnet wurde an der Ecke (i, j) des Pixels statt an seinem Mittelpunkt: Die Farbe "
        "eines Pixels gilt für den Mittelpunkt (i + ½, j + ½).",
        "This was computed at the pixel's corner (i, j) instead of its centre: a pixel's "
        "colour holds at its centre (i + ½, j + ½).",
    ),
}


# -- reading ------------------------------------------------------------------------------------


def _is_highlight(params: Mapping[str, Any]) -> bool:
    return "normals" in params


def solved(params: Mapping[str, Any]) -> Solved:
    """:class:`Solved` for params, memoised (:meth:`~sh.AtPixel.of`)."""
    return Solved.of(params)


class Solved(sh.AtPixel):
    """Everything the key, the mistakes, the steps and the solution need, computed once."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        super().__init__(params)
        self.highlight = sh.Lighting(params) if _is_highlight(params) else None
        self.ask = params.get("ask", "color")
        self.method = params.get("method", "barycentric")
        self.scan_along_edge = False
        self.tol = sh.tolerance_of(params)
        if self.highlight is None:
            self.colors: list[tuple[Number, ...]] = [tuple(c) for c in sh.vecs(params["colors"])]
            self.scan: ip.ScanlineResult | None = None
            try:
                self.scan = ip.scanline_interpolate(self.tri, self.colors, self.x)
            except DomainError:  # the centre on a horizontal edge (or the lowest/highest
                self.scan_along_edge = True  # corner): the scan line touches only that edge
                self.method = "barycentric"
        else:
            h = self.highlight
            self.colors = [h.colour(n) for n in h.normals]
            self.scan = None
            self.n = ip.combine(self.lam, h.normals)
            self.phong = h.colour(self.n)
            self.phong_raw = h.colour(self.n, renormalize=False)
            self.diffuse_only = [h.diffuse(n) for n in h.normals]
        self.gouraud = ip.combine(self.lam, self.colors)

    def answer(self, g: Sequence[Number], p: Sequence[Number] | None = None) -> tuple[Number, ...]:
        """The asked answer from a Gouraud colour g and a Phong colour p."""
        if self.ask == "color":
            return tuple(g)
        assert p is not None
        d = sh.sub(p, g)
        return d if self.ask == "difference" else (*g, *d)

    def labels(self) -> tuple[str, ...]:
        if self.ask == "both":
            return tuple(f"Gouraud {c}" for c in CHANNELS) + tuple(f"Δ {c}" for c in CHANNELS)
        return CHANNELS

    def expected(self) -> Expected:
        p = self.phong if self.highlight is not None else None
        parts = ((0, 1, 2), (3, 4, 5)) if self.ask == "both" else None
        return Expected(
            values=self.answer(self.gouraud, p),
            labels=self.labels(),
            tolerance=self.tol,
            parts=parts,
        )


def _plain_mistakes(s: Solved) -> list[tuple[str, Sequence[Number]]]:
    out: list[tuple[str, Sequence[Number]]] = []
    scan = s.scan
    if scan is not None:  # None: the scan line runs along a horizontal edge
        out.append(
            (
                SCANLINE_SWAPPED,
                sh.add(sh.scale(scan.t, scan.left.value), sh.scale(1 - scan.t, scan.right.value)),
            )
        )
        lv, rv = _swapped_edge(s, scan.left), _swapped_edge(s, scan.right)
        out.append((EDGE_SWAPPED, sh.add(sh.scale(1 - scan.t, lv), sh.scale(scan.t, rv))))
        wrong = _wrong_pair(s)
        if wrong is not None:
            out.append((WRONG_EDGE_PAIR, wrong))
    out.append((NOT_NORMALIZED, ip.combine([abs(a) for a in s.areas[1:]], s.colors)))
    near = sh.nearest(s.tri, s.x)
    if near is not None:
        out.append((NEAREST_VERTEX, s.colors[near]))
    out.append((WRONG_VERTICES, sh.rotated(s.lam, s.colors, 1)))
    out.append(
        (AVERAGE, sh.scale(Fraction(1, 3), sh.add(sh.add(s.colors[0], s.colors[1]), s.colors[2])))
    )
    return out


def _swapped_edge(s: Solved, pt: ip.EdgePoint) -> tuple[Number, ...]:
    return sh.add(sh.scale(pt.s, s.colors[pt.p]), sh.scale(1 - pt.s, s.colors[pt.q]))


def _wrong_pair(s: Solved) -> tuple[Number, ...] | None:
    """The short edge the scan line does not cross, taken as the span's end: its point
    nearest the scan line is the middle corner (interpolated along the edge, any edge's line
    would give the right answer, as the interpolation is linear; the mistake is to end the
    span on the wrong edge's segment). None where the middle corner lies on the scan line."""
    scan = s.scan
    assert scan is not None
    order = sorted(range(3), key=lambda k: (s.tri[k][1], k))
    lo, mid, hi = order
    long_pt = scan.left if (scan.left.p, scan.left.q) == (lo, hi) else scan.right
    if (long_pt.p, long_pt.q) != (lo, hi) or s.tri[mid][1] == s.x[1]:
        return None
    mx = s.tri[mid][0]
    if mx == long_pt.x:
        return None
    t = (s.x[0] - long_pt.x) / (mx - long_pt.x)
    return sh.add(sh.scale(1 - t, long_pt.value), sh.scale(t, s.colors[mid]))


def _highlight_mistakes(s: Solved) -> list[tuple[str, Sequence[Number]]]:
    near = sh.nearest(s.tri, s.x)
    g_diff = ip.combine(s.lam, s.diffuse_only)
    g_unnorm = ip.combine([abs(a) for a in s.areas[1:]], s.colors)
    out: list[tuple[str, Sequence[Number]]] = []
    if s.ask == "color":
        out.append((SEES_HIGHLIGHT, s.phong))
        out.append((VERTEX_SPECULAR_MISSING, g_diff))
        out.append((NOT_NORMALIZED, g_unnorm))
        if near is not None:
            out.append((NEAREST_VERTEX, s.colors[near]))
        out.append((WRONG_VERTICES, sh.rotated(s.lam, s.colors, 1)))
        return out
    if s.ask == "both":  # (for the difference alone it is the all-zero answer)
        out.append((SEES_HIGHLIGHT, s.answer(s.phong, s.phong)))
    out.append((DIFFERENCE_REVERSED, s.answer(s.gouraud, sh.sub(sh.scale(2, s.gouraud), s.phong))))
    out.append((NORMAL_NOT_RENORMALIZED, s.answer(s.gouraud, s.phong_raw)))
    out.append((VERTEX_SPECULAR_MISSING, s.answer(g_diff, s.phong)))
    if near is not None:
        out.append((NEAREST_VERTEX, s.answer(s.colors[near], s.phong)))
    out.append((NOT_NORMALIZED, s.answer(g_unnorm, s.phong)))
    return out


def _more(s: Solved) -> list[tuple[str, Sequence[Number]]]:
    """Named mistakes beyond the generator's well-separated ones (issue 21); their answers
    may coincide with another's or a null answer's (then grading lists every one): the
    weights given to the wrong corners in any other order, the pixel corner (i, j) taken for
    its centre, and, for the difference alone, the interpolated normals (a zero difference)."""
    p = s.phong if s.highlight is not None else None
    out: list[tuple[str, Sequence[Number]]] = []
    for perm in ((1, 2, 0), (1, 0, 2), (0, 2, 1), (2, 1, 0)):
        g = ip.combine([s.lam[perm[k]] for k in range(3)], s.colors)
        out.append((WRONG_VERTICES, s.answer(g, p)))
    i, j = s.x[0] - Fraction(1, 2), s.x[1] - Fraction(1, 2)
    lam = ip.barycentric(s.tri[0], s.tri[1], s.tri[2], (i, j))
    g = ip.combine(lam, s.colors)
    if s.highlight is not None:
        out.append(
            (PIXEL_CORNER, s.answer(g, s.highlight.colour(ip.combine(lam, s.highlight.normals))))
        )
        if s.ask == "difference":
            out.append((SEES_HIGHLIGHT, s.answer(s.phong, s.phong)))
    else:
        out.append((PIXEL_CORNER, g))
    return out


# -- validation ------------------------------------------------------------------------------


class GouraudKind(kb.Kind):
    """The Gouraud colour at a pixel; optionally the highlight Gouraud misses."""

    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(self, params, lang, out)

    # -- generate -------------------------------------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        highlight = rng.randint(1, GEN_HIGHLIGHT_ONE_IN) == 1
        draw = _draw_highlight if highlight else _draw_plain
        for _ in range(GEN_TRIES):
            p = draw(rng)
            if p is None:
                continue
            exp, wrong = self.solve(p)[0], self.kept_apart(p)
            raw = [m.code for m in wrong]
            core = {NEAREST_VERTEX, NOT_NORMALIZED}
            if not highlight:
                core.add(SCANLINE_SWAPPED)
            else:
                core.add(DIFFERENCE_REVERSED if p["ask"] == "difference" else SEES_HIGHLIGHT)
            if not core <= set(raw) or len(set(raw)) < 3:
                continue
            if not sh.well_separated(exp, wrong, self.null_answers(p)):
                continue
            if not self._steps_ok(p):
                continue
            return p
        raise RuntimeError("no gouraud exercise found")  # pragma: no cover

    def _steps_ok(self, p: dict[str, Any]) -> bool:
        steps = self.steps(p)
        for st in steps:
            if not sh.well_separated(st.expected, list(st.mistakes), []):
                return False
        return True

    # -- validate ----------------------------------------------------------------------------
    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        highlight = "normals" in params
        if highlight and "colors" in params:
            raise SheetError(
                "give either colors (at the vertices) or normals (the highlight variant), not both",
                exercise=exercise,
                field="colors",
                message_de="Geben Sie entweder „colors“ (Farben an den Eckpunkten) oder "
                "„normals“ (die Variante mit Glanzlicht) an, nicht beides",
            )
        schema.no_unknown(
            params, HIGHLIGHT_FIELDS if highlight else COLOR_FIELDS, exercise=exercise
        )
        tri, ij = sh.validate_geometry(params, exercise=exercise)
        out: dict[str, Any] = {"triangle": [sh.json_vec(p) for p in tri], "pixel": ij}
        if not highlight:
            raw = schema.require(params, "colors", exercise=exercise)
            schema.sized(raw, 3, "expected three colours [r, g, b]",
                         "erwartet werden drei Farben [r, g, b]",
                         exercise=exercise, field="colors")  # fmt: skip
            out["colors"] = [
                sh.json_vec(sh.rgb(c, exercise=exercise, field=f"colors[{k}]", signed=True))
                for k, c in enumerate(raw)
            ]
            out["method"] = schema.choice(
                params.get("method", "scanline"), METHODS, exercise=exercise, field="method"
            )
        else:
            out["normals"] = [
                sh.json_vec(n) for n in sh.unit_normals(params["normals"], exercise=exercise)
            ]
            for fld in ("light", "observer"):
                v = schema.nonzero_vector(
                    schema.require(params, fld, exercise=exercise), 3, exercise=exercise, field=fld
                )
                out[fld] = sh.json_vec(v)
            refl = schema.table(
                schema.require(params, "reflectance", exercise=exercise),
                exercise=exercise,
                field="reflectance",
            )
            schema.no_unknown(refl, ("diffuse", "specular"), exercise=exercise)
            out["reflectance"] = {
                k: sh.json_vec(
                    sh.rgb(
                        schema.require(refl, k, exercise=exercise),
                        exercise=exercise,
                        field=f"reflectance.{k}",
                    )
                )
                for k in ("diffuse", "specular")
            }
            out["shininess"] = schema.integer(
                schema.require(params, "shininess", exercise=exercise),
                exercise=exercise,
                field="shininess",
                minimum=0,
                maximum=MAX_SHININESS,
            )
            out["color"] = sh.json_vec(
                sh.rgb(params.get("color", [1, 1, 1]), exercise=exercise, field="color")
            )
            out["ask"] = schema.choice(
                params.get("ask", "color"), ASKS, exercise=exercise, field="ask"
            )
        if params.get("tolerance") is not None:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=exercise)
        return out

    # -- key and mistakes --------------------------------------------------------------------------
    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        s = solved(params)
        exp = s.expected()
        cands = _highlight_mistakes(s) if s.highlight is not None else _plain_mistakes(s)
        kept = sh.exact_kept(exp, cands)
        # the separated candidates again: near the key too they are named, not "imprecise"
        return exp, (*kept, *sh.more_kept(exp, kept, [*cands, *_more(s)]))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        return solved(params).expected()

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart (the others may coincide with one of
        them or a null answer: then grading lists every one)."""
        s = solved(params)
        exp = s.expected()
        cands = _highlight_mistakes(s) if s.highlight is not None else _plain_mistakes(s)
        return sh.exact_kept(exp, cands)

    # -- steps --------------------------------------------------------------------------------
    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        s = solved(params)
        g = {k: tuple(Fraction(x) for x in v) for k, v in (given or {}).items()}
        tol = s.tol
        out: list[TutorStep] = []

        step = partial(sh.add_step, out, tol)

        def mine(name: str, right: Sequence[Number]) -> tuple[Number, ...]:
            v = g.get(name)
            return tuple(v) if v is not None and len(v) == len(right) else tuple(right)

        exp = s.expected()
        wrong = dict((m.code, m.values) for m in self.kept_apart(params))
        if s.highlight is None and s.method == "scanline":
            scan = s.scan
            assert scan is not None
            step(
                "CL",
                "Farbe am linken Ende der Rasterzeile",
                "Colour at the scan line's left end",
                scan.left.value,
                scan.left.value,
                CHANNELS,
                [(EDGE_SWAPPED, _swapped_edge(s, scan.left))],
            )
            step(
                "CR",
                "Farbe am rechten Ende der Rasterzeile",
                "Colour at the scan line's right end",
                scan.right.value,
                scan.right.value,
                CHANNELS,
                [(EDGE_SWAPPED, _swapped_edge(s, scan.right))],
            )
            step(
                "t",
                "Gewicht t entlang der Rasterzeile",
                "Weight t along the scan line",
                (scan.t,),
                (scan.t,),
                ("t",),
                [(SCANLINE_SWAPPED, (1 - scan.t,))],
            )
            cl, cr, t = (
                mine("CL", scan.left.value),
                mine("CR", scan.right.value),
                mine("t", (scan.t,))[0],
            )  # noqa: E501
            want = sh.add(sh.scale(1 - t, cl), sh.scale(t, cr))
            ms = [(SCANLINE_SWAPPED, sh.add(sh.scale(t, cl), sh.scale(1 - t, cr)))]
            ms += [(c, wrong[c]) for c in (NEAREST_VERTEX, AVERAGE, WRONG_EDGE_PAIR) if c in wrong]
            step(
                "answer",
                "Farbe am Pixel",
                "Colour at the pixel",
                exp.values,
                want,
                exp.labels,
                ms,
                ("CL", "CR", "t"),
            )
            return tuple(out)
        after: list[str] = []
        colors = list(s.colors)
        if s.highlight is not None:
            for k, nm in enumerate(NAMES):
                step(
                    f"C{nm}",
                    f"Farbe der Ecke {nm} (Phong-Modell)",
                    f"Colour of corner {nm} (Phong model)",
                    s.colors[k],
                    s.colors[k],
                    CHANNELS,
                    [(VERTEX_SPECULAR_MISSING, s.diffuse_only[k])],
                )
                colors[k] = mine(f"C{nm}", s.colors[k])
                after.append(f"C{nm}")
        step(
            "lam",
            "Baryzentrische Gewichte des Pixelmittelpunkts",
            "Barycentric weights of the pixel centre",
            s.lam,
            s.lam,
            ("λ_a", "λ_b", "λ_c"),
            [(NOT_NORMALIZED, tuple(abs(a) for a in s.areas[1:]))],
        )
        lam = mine("lam", s.lam)
        after.append("lam")
        g_want = ip.combine(lam, colors)
        near = sh.nearest(s.tri, s.x)
        g_ms: list[tuple[str, Sequence[Number]]] = [
            (WRONG_VERTICES, sh.rotated(lam, colors, 1)),
            (NOT_NORMALIZED, ip.combine([abs(a) for a in s.areas[1:]], colors)),
        ]
        if near is not None:
            g_ms.append((NEAREST_VERTEX, colors[near]))
        if s.highlight is None:
            g_ms.append(
                (AVERAGE, sh.scale(Fraction(1, 3), sh.add(sh.add(colors[0], colors[1]), colors[2])))
            )
        else:
            g_ms.append((SEES_HIGHLIGHT, s.phong))
        if s.highlight is None or s.ask == "color":  # the colour is the whole answer
            de, en = (("Farbe am Pixel", "Colour at the pixel") if s.highlight is None
                      else ("Gouraud-Farbe am Pixel", "Gouraud colour at the pixel"))  # fmt: skip
            step("answer", de, en, exp.values, g_want, exp.labels, g_ms, after)
            return tuple(out)
        step(
            "G",
            "Gouraud-Farbe am Pixel",
            "Gouraud colour at the pixel",
            s.gouraud,
            g_want,
            CHANNELS,
            g_ms,
            after,
        )
        step(
            "P",
            "Phong-Farbe am Pixel (interpolierte, normierte Normale)",
            "Phong-shaded colour at the pixel (interpolated, normalised normal)",
            s.phong,
            s.phong,
            CHANNELS,
            [(NORMAL_NOT_RENORMALIZED, s.phong_raw)],
        )
        gg, pp = mine("G", s.gouraud), mine("P", s.phong)
        want = s.answer(gg, pp)
        ms = [(DIFFERENCE_REVERSED, s.answer(gg, sh.sub(sh.scale(2, gg), pp)))]
        step(
            "answer",
            "Ergebnis" if s.ask == "both" else "Differenz Phong − Gouraud",
            "Result" if s.ask == "both" else "Difference Phong − Gouraud",
            exp.values,
            want,
            exp.labels,
            ms,
            (*after, "G", "P"),
        )
        return tuple(out)

    # -- statement ---------------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        s = solved(params)
        exp = self.key(params)
        corners = ", ".join(f"{n} = {point_text(p, lang)}" for n, p in zip(NAMES, s.tri))
        i, j = params["pixel"]
        xc = point_text(s.x, lang)
        head = tr(
            lang,
            de=f"Ein Dreieck mit den Ecken {corners} (Fensterkoordinaten in Pixeln, y nach oben) "
            f"wird mit Gouraud-Shading gezeichnet.",
            en=f"A triangle with the corners {corners} (window coordinates in pixels, y up) is "
            "drawn with Gouraud shading.",
        )
        if s.highlight is None:
            how = (
                tr(
                    lang,
                    de="entlang der beiden Kanten, die die Rasterzeile (Scanline) des Pixels "
                    "schneidet, bis zu "
                    "den "
                    "Enden der Rasterzeile, dann entlang der Rasterzeile",
                    en="along the two edges that the pixel's scan line crosses to the ends of the "
                    "scan line, then along the scan line",
                )
                if s.method == "scanline"
                else tr(lang, de="mit baryzentrischen Gewichten", en="with barycentric weights")
            )
            text = (
                head
                + " "
                + tr(
                    lang,
                    de=f"An den Ecken sind die Farben gegeben (Tabelle). Welche Farbe erhält das "
                    f"Pixel ({i}; {j}) mit dem Mittelpunkt {xc}? Interpolieren Sie {how}.",
                    en=f"The colours at the corners are given (table). Which colour does pixel "
                    f"({i}, {j}) with centre {xc} get? Interpolate {how}.",
                )
            )
            fig = sh.corner_table(s.tri, s.colors, lang, ("Farbe (R, G, B)", "colour (R, G, B)"),
                                  ("Ecken und Farben", "Corners and colours"))  # fmt: skip
        else:
            h = s.highlight
            ask = {
                "color": tr(
                    lang,
                    de="Welche Farbe gibt Gouraud-Shading dem Pixel?",
                    en="Which colour does Gouraud shading give the pixel?",
                ),
                "difference": tr(
                    lang,
                    de="Wie groß ist dort die Differenz Phong-Shading minus Gouraud-Shading "
                    "(je Kanal)?",
                    en="What is the difference Phong shading minus Gouraud shading there (per "
                    "channel)?",
                ),
                "both": tr(
                    lang,
                    de="Geben Sie die Gouraud-Farbe des Pixels sowie dort die Differenz "
                    "Phong-Shading minus Gouraud-Shading (je Kanal) an.",
                    en="Give the pixel's Gouraud colour and the difference Phong shading minus "
                    "Gouraud shading there (per channel).",
                ),
            }[s.ask]
            text = (
                head
                + " "
                + tr(
                    lang,
                    de=f"An den Ecken wird das Phong-Modell (diffus + spekular, ohne ambienten "
                    "Anteil) mit den Eckpunktnormalen der Tabelle ausgewertet. Licht und "
                    "Beobachter "
                    "sind weit entfernt: Die Richtung zur Lichtquelle ist "
                    f"l = {point_text(h.l, lang)}, "
                    f"die zum Beobachter e = {point_text(h.eye, lang)} (beide noch zu normieren, "
                    f"an "
                    f"jedem Punkt gleich). r_d = {point_text(h.r_d, lang)}, r_s = "
                    f"{point_text(h.r_s, lang)}, m = {h.m}, Lichtfarbe L_d = L_s = "
                    f"{point_text(h.color, lang)}. "
                    f"Betrachtet wird das Pixel ({i}; {j}) mit dem Mittelpunkt {xc}. {ask} "
                    "(Phong-Shading: Die Normalen werden interpoliert und normiert, beleuchtet "
                    "wird "
                    "am Pixel; für den spekularen Anteil gilt die OpenGL-Regel: kein Glanzlicht "
                    "für N·L ≤ 0.)",
                    en=f"At the corners the Phong model (diffuse + specular, no ambient term) is "
                    f"evaluated with the vertex normals of the table. Light and observer are far "
                    f"away: the direction to the light is l = {point_text(h.l, lang)}, to the "
                    f"observer e = {point_text(h.eye, lang)} (both still to be normalised, the "
                    f"same "
                    f"at every point). r_d = {point_text(h.r_d, lang)}, r_s = "
                    f"{point_text(h.r_s, lang)}, m = {h.m}, light colour "
                    f"{point_text(h.color, lang)}. Consider pixel ({i}, {j}) with centre {xc}. "
                    f"{ask} (Phong shading: the normals are interpolated and normalised, the "
                    "lighting is evaluated at the pixel; the specular term follows OpenGL's rule: "
                    "no highlight for N·L ≤ 0.)",
                )
            )
            fig = sh.corner_table(s.tri, h.normals, lang, *sh.NORMALS_TABLE)
        n = len(exp.values)
        tol = exp.tolerance
        example = sh.rgb_example(tol, n, lang)
        what = tr(lang, de="drei Zahlen R G B", en="three numbers R G B")
        if n == 6:
            what = tr(
                lang,
                de="sechs Zahlen: Gouraud R G B, dann Differenz R G B",
                en="six numbers: Gouraud R G B, then the difference R G B",
            )
        fmt = tr(
            lang,
            de=f"Antwort: {what}, durch Leerzeichen getrennt, exakt (als Bruch) oder "
            f"{tol.describe('de')}, z. B. {example}",
            en=f"Answer: {what}, separated by spaces, exact (as fractions) or "
            f"{tol.describe('en')}, e.g. {example}",
        )
        return kb.Statement(text=text, figures=(fig,), answer_format=fmt)

    # -- worked solution --------------------------------------------------------------------------
    def explain(self, params: Mapping[str, Any], lang: str) -> kb.Solution:
        s = solved(params)
        exp = self.expected(params)
        steps: list[Step] = []
        a, b, c = s.tri
        x = s.x
        same = tr(
            lang,
            de="Im Bildraum (w = 1) ist die Interpolation linear: Kanten und Rasterzeile ergeben "
            "dasselbe wie die baryzentrischen Gewichte des Pixelmittelpunkts, und dasselbe "
            "rechnet OpenGL.",
            en="In the image plane (w = 1) the interpolation is linear: edges and scan line give "
            "the same as the pixel centre's barycentric weights, and OpenGL computes the same.",
        )
        if s.highlight is not None:
            h = s.highlight
            for k, nm in enumerate(NAMES):
                nv = h.normals[k]
                cos_d = ip.diffuse_cosine(nv, h.l).value()
                cos_s = ip.specular_cosine(nv, h.l, h.eye).value()
                steps.append(
                    Step(
                        title=tr(
                            lang,
                            de=f"Phong-Modell an der Ecke {nm}",
                            en=f"Phong model at corner {nm}",
                        ),
                        formula="C_k = r_d ⊙ L_d · max(N_k·L, 0) + r_s ⊙ L_s · max(R_k·E, 0)^m, "
                        "L = l/|l|, E = e/|e|, R = 2(N·L)N − L",
                        substitution=f"N_{nm} = {point_text(nv, lang)}: N·L {sh.eq(cos_d, lang)}, "
                        f"R·E {sh.eq(cos_s, lang)}",
                        exact=sh.exact_vec(s.colors[k], lang),
                        decimal=sh.dec_vec(s.colors[k], lang),
                    )
                )
        if s.highlight is None and s.method == "scanline":
            scan = s.scan
            assert scan is not None
            for side, pt in (
                (tr(lang, de="links", en="left"), scan.left),
                (tr(lang, de="rechts", en="right"), scan.right),
            ):
                p, q = NAMES[pt.p], NAMES[pt.q]
                P, Q = s.tri[pt.p], s.tri[pt.q]
                steps.append(
                    Step(
                        title=tr(
                            lang,
                            de=f"Kante {p}{q} ({side}): Schnitt mit der Rasterzeile "
                            f"y = {num(x[1], lang)}",
                            en=f"Edge {p}{q} ({side}): meets the scan line y = {num(x[1], lang)}",
                        ),
                        formula="s = (y − p_y)/(q_y − p_y), x = p_x + s·(q_x − p_x), "
                        "C = (1 − s)·C_p + s·C_q",
                        substitution=f"s = ({num(x[1], lang)} − {num(P[1], lang)})/"
                        f"({num(Q[1], lang)} − {num(P[1], lang)}) = {fraction_text(pt.s)}, "
                        f"x = {num(pt.x, lang)}",
                        exact=sh.exact_vec(pt.value, lang),
                        decimal=sh.dec_vec(pt.value, lang),
                    )
                )
            steps.append(
                Step(
                    title=tr(lang, de="Entlang der Rasterzeile", en="Along the scan line"),
                    formula="t = (x − x_L)/(x_R − x_L), C = (1 − t)·C_L + t·C_R",
                    substitution=f"t = ({num(x[0], lang)} − {num(scan.left.x, lang)})/"
                    f"({num(scan.right.x, lang)} − {num(scan.left.x, lang)}) = "
                    f"{fraction_text(scan.t)}",
                    exact=sh.exact_vec(s.gouraud, lang),
                    decimal=sh.dec_vec(s.gouraud, lang),
                    note=same,
                )
            )
        else:
            A = s.areas[0]
            steps.append(
                Step(
                    title=tr(
                        lang,
                        de="Baryzentrische Gewichte des Pixelmittelpunkts",
                        en="Barycentric weights of the pixel centre",
                    ),
                    formula="λ_a = A(x, b, c)/A(a, b, c), λ_b = A(a, x, c)/A(a, b, c), "
                    "λ_c = A(a, b, x)/A(a, b, c)",
                    substitution=f"x = {point_text(x, lang)}, A(a, b, c) = {fraction_text(A)}; "
                    + ", ".join(f"A = {fraction_text(v)}" for v in s.areas[1:]),
                    exact=", ".join(fraction_text(w) for w in s.lam),
                    note=tr(
                        lang, de="Kontrolle: λ_a + λ_b + λ_c = 1.", en="Check: λ_a + λ_b + λ_c = 1."
                    ),
                )
            )
            steps.append(
                Step(
                    title=tr(
                        lang,
                        de="Gouraud: Farben interpolieren",
                        en="Gouraud: interpolate the colours",
                    ),
                    formula="C = λ_a·C_a + λ_b·C_b + λ_c·C_c",
                    substitution=" + ".join(
                        f"{fraction_text(w)}·{sh.vec_text(col, lang)}"
                        for w, col in zip(s.lam, s.colors)
                    ),
                    exact=sh.exact_vec(s.gouraud, lang),
                    decimal=sh.dec_vec(s.gouraud, lang),
                    note=same,
                )
            )
        if s.highlight is not None:
            h = s.highlight
            N = ip.unit(s.n)
            steps.append(
                Step(
                    title=tr(lang, de="Phong-Shading am Pixel", en="Phong shading at the pixel"),
                    formula="n = λ_a·N_a + λ_b·N_b + λ_c·N_c, N = n/|n|, "
                    "C_P = r_d ⊙ L_d · max(N·L, 0)"
                    " + r_s ⊙ L_s · max(R·E, 0)^m",
                    substitution=f"n = {sh.vec_text(s.n, lang)}, N ≈ {sh.dec_vec(N, lang)}, N·L "
                    f"{sh.eq(ip.diffuse_cosine(s.n, h.l).value(), lang)}, R·E "
                    f"{sh.eq(ip.specular_cosine(s.n, h.l, h.eye).value(), lang)}",
                    exact=sh.exact_vec(s.phong, lang),
                    decimal=sh.dec_vec(s.phong, lang),
                    note=tr(
                        lang,
                        de="Das Glanzlicht liegt im Innern des Dreiecks: keine Ecke sieht es, "
                        "darum fehlt es bei Gouraud-Shading.",
                        en="The highlight lies inside the triangle: no corner sees it, so "
                        "Gouraud shading misses it.",
                    ),
                )
            )
            if s.ask != "color":
                d = sh.sub(s.phong, s.gouraud)
                steps.append(
                    Step(
                        title=tr(
                            lang, de="Differenz Phong − Gouraud", en="Difference Phong − Gouraud"
                        ),
                        formula="ΔC = C_P − C_G",
                        exact=sh.exact_vec(d, lang),
                        decimal=sh.dec_vec(d, lang),
                    )
                )
        places = exp.tolerance.canonical_places()
        edge = sh.edge_note(s.lam, lang)
        if s.scan_along_edge:
            edge += tr(
                lang,
                de=" Die Rasterzeile läuft hier entlang einer waagrechten Kante (oder nur durch "
                "eine Ecke): Die Interpolation entlang der Kanten hat keine zwei Enden, daher "
                "die baryzentrischen Gewichte (sie geben dasselbe).",
                en=" The scan line runs along a horizontal edge here (or through one corner "
                "only): the interpolation along the edges has no two ends, so the barycentric "
                "weights are used (they give the same).",
            )
        if edge:
            steps.append(Step(title=tr(lang, de="Pixel auf einer Kante", en="Pixel on an edge"),
                              note=edge))  # fmt: skip
        return kb.Solution(
            steps=tuple(steps),
            conventions=(edge,) if edge else (),
            answer_exact=sh.answer_text(exp.values, lang),
            answer_decimal=" ".join(
                format_number(v, places if places is not None else 10, lang) for v in exp.values
            ),
        )


# -- generation ---------------------------------------------------------------------------------


def _ccw_int_triangle(rng: random.Random) -> list[tuple[int, int]] | None:
    tri = [(rng.randint(0, GEN_MAX), rng.randint(0, GEN_MAX)) for _ in range(3)]
    F = [(Fraction(p[0]), Fraction(p[1])) for p in tri]
    d = ip.edge_function(*F)
    if abs(d) < GEN_MIN_DOUBLE_AREA or abs(d) > GEN_MAX_DENOMINATOR:
        return None
    return tri


def _draw_plain(rng: random.Random) -> dict[str, Any] | None:
    tri = _ccw_int_triangle(rng)
    if tri is None:
        return None
    F = [(Fraction(p[0]), Fraction(p[1])) for p in tri]
    pix = sh.inside_pixels(F)
    if not pix:
        return None
    colors = [[rng.choice(GEN_COLOR_VALUES) for _ in range(3)] for _ in range(3)]
    if len({tuple(c) for c in colors}) < 3:
        return None
    return {
        "triangle": [list(p) for p in tri],
        "pixel": rng.choice(pix),
        "colors": [sh.json_vec(c) for c in colors],
        "method": rng.choice(("scanline", "scanline", "barycentric")),
    }


#: Triples of rational unit vertex normals (within about 53° of +z, none the mirror image of
#: another about z) whose sum is a short integer direction (found by a search over the unit
#: vectors with denominators 3 to 17); the generator applies a symmetry of the xy plane.
HIGHLIGHT_NORMALS: tuple[tuple[tuple[int | str, ...], ...], ...] = (
    (("-4/5", 0, "3/5"), ("-2/3", "-2/15", "11/15"), ("1/3", "2/15", "14/15")),
    (("-4/5", 0, "3/5"), ("-4/9", "-4/9", "7/9"), ("1/9", "4/9", "8/9")),
    (("-4/5", 0, "3/5"), ("-4/9", "-1/9", "8/9"), ("2/15", "2/3", "11/15")),
    (("-4/5", 0, "3/5"), ("-1/3", "-2/3", "2/3"), ("2/15", "2/3", "11/15")),
    (("-4/5", 0, "3/5"), ("1/9", "-4/9", "8/9"), ("2/15", "-2/3", "11/15")),
    (("-4/5", 0, "3/5"), ("2/15", "-2/3", "11/15"), ("2/3", "-1/3", "2/3")),
    (("-4/5", 0, "3/5"), ("2/15", "-1/3", "14/15"), ("2/3", "1/3", "2/3")),
    (("-2/3", "-1/3", "2/3"), ("-4/9", "-1/9", "8/9"), ("-4/9", "4/9", "7/9")),
    (("-2/3", "-1/3", "2/3"), ("-4/9", "-1/9", "8/9"), ("-1/9", "4/9", "8/9")),
    (("-2/3", "-1/3", "2/3"), ("-1/3", "-2/3", "2/3"), ("-1/9", "4/9", "8/9")),
    (("-2/3", "-1/3", "2/3"), ("-1/3", "2/3", "2/3"), ("-2/15", "-1/3", "14/15")),
    (("-9/17", "-8/17", "12/17"), ("-9/17", "8/17", "12/17"), ("-8/17", 0, "15/17")),
)
#: Largest |component| of a generated observer direction.
GEN_MAX_OBSERVER = 60


def _draw_highlight(rng: random.Random) -> dict[str, Any] | None:
    """Corners around a pixel centre (the centroid), normals whose blend there mirrors the
    light into the observer: R·E = 1 at the centroid, the highlight's peak."""
    i, j = rng.randint(2, GEN_MAX - 2), rng.randint(2, GEN_MAX - 2)
    u = (rng.randint(-3, 3), rng.randint(-3, 3))
    v = (rng.randint(-3, 3), rng.randint(-3, 3))
    cx, cy = Fraction(2 * i + 1, 2), Fraction(2 * j + 1, 2)
    offs = [u, v, (-u[0] - v[0], -u[1] - v[1])]
    tri = [(cx + o[0], cy + o[1]) for o in offs]
    if any(not (0 <= p[0] <= GEN_MAX + 1 and 0 <= p[1] <= GEN_MAX + 1) for p in tri):
        return None
    d = ip.edge_function(*tri)
    if abs(d) < GEN_MIN_DOUBLE_AREA:
        return None
    normals = [tuple(Fraction(c) for c in n) for n in rng.choice(HIGHLIGHT_NORMALS)]
    sw, sx, sy = rng.randint(0, 1), rng.choice((1, -1)), rng.choice((1, -1))
    normals = [((n[1] if sw else n[0]) * sx, (n[0] if sw else n[1]) * sy, n[2]) for n in normals]
    rng.shuffle(normals)
    blend = sh.int_dir(ip.combine([Fraction(1)] * 3, normals))  # the blend at the centroid
    l = rng.choice(sh.NICE_OFFSETS)
    l = (l[0] * rng.choice((1, -1)), l[1] * rng.choice((1, -1)), l[2])
    if blend is None or any(sh.frac_dot(n, l) <= 0 for n in normals):
        return None
    bb = sh.frac_dot(blend, blend)
    if any(sh.frac_dot(n, blend) ** 2 == sh.frac_dot(n, n) * bb for n in normals):
        return None  # a corner with the blended normal would see the highlight itself
    bl = sh.frac_dot(blend, l)
    e = sh.int_dir([2 * bl * a - bb * b for a, b in zip(blend, l, strict=True)])
    if e is None or max(abs(c) for c in e) > GEN_MAX_OBSERVER or sh.frac_dot(e, l) == 0:
        return None
    rd = sh.tenths_rgb(rng, coloured=True)
    rs = sh.tenths_rgb(rng, gray=True)
    return {
        "triangle": [sh.json_vec(p) for p in tri],
        "pixel": [i, j],
        "normals": [sh.json_vec(n) for n in normals],
        "light": list(l),
        "observer": list(e),  # l mirrored about the blended normal
        "reflectance": {"diffuse": sh.json_vec(rd), "specular": sh.json_vec(rs)},
        "shininess": rng.choice(GEN_SHININESS),
        "color": [1, 1, 1],
        "ask": rng.choice(ASKS),
    }


KIND = GouraudKind(
    name="gouraud",
    title_de="Gouraud-Shading: Farbe an einem Pixel",
    title_en="Gouraud shading: the colour at a pixel",
    messages=MESSAGES,
)


# -- the GPU picture ---------------------------------------------------------------------------


def _gl_compare(kind: GouraudKind, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.shading import GL_FLOAT_TOLERANCE, place_triangle, render_gouraud, render_phong

    s = solved(params)
    placed = place_triangle(s.tri, params["pixel"])
    i, j = placed.pixel
    cols = [[float(v) for v in c] for c in s.colors]
    img = render_gouraud(placed.triangle, cols, placed.width, placed.height)
    img8 = render_gouraud(placed.triangle, cols, placed.width, placed.height, dtype="f1")
    got = img[j, i, :3]
    for k, ch in enumerate(CHANNELS):
        key = float(s.gouraud[k])
        ok = abs(key - float(got[k])) <= GL_FLOAT_TOLERANCE * (1 + abs(key))
        out.rows.append((f"Gouraud {ch}", f"{key:.6f}", f"{float(got[k]):.6f}", ok))
    if all(0 <= float(v) <= 1 for v in s.gouraud):
        b8 = [int(v) for v in img8[j, i, :3]]
        want8 = [float(v) * 255 for v in s.gouraud]
        ok8 = all(abs(b - w) <= 1 for b, w in zip(b8, want8, strict=True))
        out.rows.append(
            (
                tr(lang, de="Gouraud 8 Bit", en="Gouraud 8-bit"),
                " ".join(f"{w:.1f}" for w in want8),
                " ".join(map(str, b8)),
                ok8,
            )
        )
    if s.highlight is not None:
        h = s.highlight
        normals = [[float(c) for c in n] for n in h.normals]
        l3 = [float(c) for c in h.l]
        e3 = [float(c) for c in h.eye]
        dif = render_phong(
            placed.triangle, normals, placed.width, placed.height, light=l3, eye=e3, term="diffuse"
        )
        spe = render_phong(
            placed.triangle,
            normals,
            placed.width,
            placed.height,
            light=l3,
            eye=e3,
            term="specular",
            shininess=h.m,
        )
        for k, ch in enumerate(CHANNELS):
            key = float(s.phong[k])
            val = float(h.kd[k]) * float(dif[j, i]) + float(h.ks[k]) * float(spe[j, i])
            ok = abs(key - val) <= 1e-4 * (1 + abs(key))
            out.rows.append((f"Phong {ch}", f"{key:.6f}", f"{val:.6f}", ok))
    out.notes.append(
        tr(
            lang,
            de="Der Treiber interpoliert in float32 (glatte Interpolation, Pixelmittelpunkt); "
            "8 Bit: 255·Farbe, gerundet, auf ±1 genau.",
            en="The driver interpolates in float32 (smooth interpolation at the pixel centre); "
            "8-bit: within ±1 of 255·colour.",
        )
    )
