"""Exercise kind ``phong-shading``: the interpolated normal at a pixel and the lighting with it.

Phong shading interpolates the vertex *normals* over the triangle (in the image plane:
barycentric weights of the pixel centre, the same as along the edges and the scan line,
docs/conventions.md §4, §7), normalises the result, N = n/|n|, and evaluates the lighting
model at the pixel with N: the diffuse term r_d ⊙ L · max(N·L, 0), or the Phong highlight
r_s ⊙ L · max(R·E, 0)^m with R = 2(N·L)N − L (no highlight for N·L ≤ 0, OpenGL's rule,
docs/conventions.md §1). Light and observer are directional (far away): the same l and e at
every point. With ``ask = "compare"`` the answer also gives the Gouraud colour at the same
pixel (the same term evaluated at the vertices, the colours interpolated).

The vertex normals may have any nonzero length (a mesh's float32 normals are not exactly unit):
by default they are interpolated as given (a normal of length 2 weighs double), with
``vertex_normals = "normalised"`` each is normalised first; the statement says which.
Even with unit vertex normals the blend n is shorter than 1: leaving out the normalisation is
a real mistake (docs/conventions.md §7). :mod:`cgtutor.math.interpolation` computes exactly;
square roots are rounded once (correctly rounded floats), the answer is checked to 3 places.

Parameters::

    triangle = [[1, 1], [8, 2], [3, 7]]        # window coordinates (pixels, y up); exact
    pixel = [4, 3]                             # its centre must lie inside the triangle
    normals = [["0.6", 0, "0.8"], [0, 0, 2], ["-2/3", "1/3", "2/3"]]  # any nonzero length
    vertex_normals = "as-given"                # optional: or "normalised" (each N_k/|N_k|
                                               # first; then every length must be rational)
    light = [1, 2, 2]                          # direction to the light (every point)
    observer = [0, 0, 1]                       # direction to the observer (specular only)
    term = "diffuse"                           # or "specular"
    reflectance = { diffuse = [0.8, 0.6, 0.2] }  # the one of the term asked
    shininess = 10                             # specular only: whole number 0..128
    color = [1, 1, 1]                          # optional light colour (default white)
    face_normal = [0, 0, 1]                    # optional: the triangle's own normal
    ask = "term"                               # or "compare" (then also the Gouraud colour)
    tolerance = { places = 3 }                 # optional (default: 3 places)
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from functools import partial
from typing import TYPE_CHECKING, Any

from cgtutor.answers import format_number, fraction_text
from cgtutor.errors import SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Given, Misconception, Number, Solution, Step, TutorStep, tr
from cgtutor.kinds.shading import _common as sh
from cgtutor.kinds.text import num, point_text
from cgtutor.math import interpolation as ip

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison

Pair = tuple[Fraction, Fraction]

TERMS = ("diffuse", "specular")
ASKS = ("term", "compare")
FIELDS = (
    "triangle",
    "pixel",
    "normals",
    "light",
    "observer",
    "term",
    "reflectance",
    "shininess",
    "color",
    "face_normal",
    "ask",
    "vertex_normals",
    "tolerance",
)
#: How the vertex normals enter the blend: as given, or each normalised first.
VERTEX_NORMALS = ("as-given", "normalised")
CHANNELS = sh.CHANNELS
NAMES = sh.NAMES
#: Generated corners lie in 0..GEN_MAX; doubled areas between these bounds.
GEN_MAX = 8
GEN_MIN_DOUBLE_AREA = 14
GEN_MAX_DOUBLE_AREA = 48
GEN_SHININESS = (4, 5, 8, 10, 16, 20)
GEN_TRIES = 500
#: Largest |component| of a generated observer direction.
GEN_MAX_OBSERVER = 99
#: One generated variant in this many asks for the comparison with Gouraud.
GEN_COMPARE_ONE_IN = 3
#: Rational unit normals within about 60° of +z: (0,3,4)/5, (1,2,2)/3, (2,3,6)/7, (2,6,9)/11.
UNIT_NORMALS: tuple[tuple[Fraction, Fraction, Fraction], ...] = tuple(
    sorted(
        {
            (Fraction(p[0] * sx, d), Fraction(p[1] * sy, d), Fraction(p[2], d))
            for base, d in (((0, 3, 4), 5), ((1, 2, 2), 3), ((2, 3, 6), 7), ((2, 6, 9), 11))
            for p in (
                (base[0], base[1], base[2]),
                (base[1], base[0], base[2]),
                (base[0], base[2], base[1]),
                (base[2], base[0], base[1]),
                (base[1], base[2], base[0]),
                (base[2], base[1], base[0]),
            )
            for sx in (1, -1)
            for sy in (1, -1)
            if 2 * p[2] >= d
        }
    )
)
FACE_NORMAL = (Fraction(0), Fraction(0), Fraction(1))

# misconception codes
NOT_RENORMALIZED = "normal-not-renormalized"
COLORS_INTERPOLATED = "colors-interpolated"
FACE_NORMAL_USED = "face-normal"
NEAREST_NORMAL = "nearest-vertex-normal"
WRONG_VERTICES = "weights-wrong-vertices"
NOT_NORMALIZED = "weights-not-normalized"
NO_EXPONENT = sh.NO_EXPONENT
SWAPPED = "phong-gouraud-swapped"
GOURAUD_LIKE_PHONG = "gouraud-interpolates-normals"
PIXEL_CORNER = "pixel-corner"
AVERAGE_NORMAL = "average-of-normals"
LIGHT_NOT_NORMALIZED = "light-not-normalized"
REFLECT_PLUS = "reflect-plus"
BLINN_FOR_PHONG = "blinn-for-phong"

MESSAGES: dict[str, tuple[str, str]] = {
    NOT_RENORMALIZED: (
        "Die interpolierte Normale wurde nicht normiert. Auch wenn die Eckpunktnormalen die "
        "Länge 1 haben, ist ihre Mischung kürzer als 1: Bilden Sie vor der Beleuchtung "
        "N = n/|n|.",
        "The interpolated normal was not normalised. Even when the vertex normals have length "
        "1, their blend is shorter than 1: form N = n/|n| before the lighting.",
    ),
    COLORS_INTERPOLATED: (
        "Hier wurden die Farben der Ecken interpoliert: Das ist Gouraud-Shading. Phong-Shading "
        "interpoliert die Normalen und beleuchtet an jedem Pixel.",
        "This interpolates the corners' colours: that is Gouraud shading. Phong shading "
        "interpolates the normals and lights every pixel.",
    ),
    FACE_NORMAL_USED: (
        "Beleuchtet wurde mit der Flächennormale des Dreiecks (wie beim Flat Shading). Phong-"
        "Shading verwendet die aus den Eckpunktnormalen interpolierte Normale.",
        "The lighting used the triangle's face normal (as in flat shading). Phong shading uses "
        "the normal interpolated from the vertex normals.",
    ),
    NEAREST_NORMAL: (
        "Das ist die Normale der nächstgelegenen Ecke. Phong-Shading mischt die Normalen aller "
        "drei Ecken mit den baryzentrischen Gewichten des Pixels.",
        "This is the normal of the nearest corner. Phong shading blends the normals of all "
        "three corners with the pixel's barycentric weights.",
    ),
    WRONG_VERTICES: (
        "Die Gewichte gehören zu den falschen Ecken: λ_a ist die Teilfläche gegenüber von a "
        "(x an Stelle von a) und multipliziert die Normale von a.",
        "The weights belong to the wrong corners: λ_a is the partial area opposite a (x in "
        "place of a) and multiplies the normal of a.",
    ),
    NOT_NORMALIZED: (
        "Die Gewichte ergeben zusammen nicht 1: Die Teilflächen müssen durch die Fläche des "
        "ganzen Dreiecks geteilt werden, λ_a = A(x, b, c)/A(a, b, c).",
        "The weights do not add up to 1: the partial areas must be divided by the area of the "
        "whole triangle, λ_a = A(x, b, c)/A(a, b, c).",
    ),
    NO_EXPONENT: sh.NO_EXPONENT_MESSAGE,
    SWAPPED: (
        "Die beiden Farben sind vertauscht: zuerst die Phong-Farbe (interpolierte Normale), "
        "dann die Gouraud-Farbe (interpolierte Eckfarben).",
        "The two colours are swapped: first the Phong-shaded colour (interpolated normal), then "
        "the Gouraud colour (interpolated corner colours).",
    ),
    GOURAUD_LIKE_PHONG: (
        "Gouraud-Shading interpoliert keine Normalen: Es beleuchtet nur die drei Ecken und "
        "interpoliert deren Farben, darum unterscheidet es sich von Phong-Shading.",
        "Gouraud shading does not interpolate normals: it lights the three corners only and "
        "interpolates their colours, which is why it differs from Phong shading.",
    ),
    PIXEL_CORNER: (
        "Gerechnet wurde an der Ecke (i, j) des Pixels statt an seinem Mittelpunkt: Die "
        "Gewichte gehören zum Mittelpunkt (i + ½, j + ½).",
        "This was computed at the pixel's corner (i, j) instead of its centre: the weights "
        "belong to the centre (i + ½, j + ½).",
    ),
    AVERAGE_NORMAL: (
        "Das ist der Mittelwert der drei Normalen; er gilt nur im Schwerpunkt. Die Gewichte "
        "hängen von der Lage des Pixels im Dreieck ab.",
        "This is the mean of the three normals, which holds only at the centroid. The weights "
        "depend on where the pixel lies in the triangle.",
    ),
    LIGHT_NOT_NORMALIZED: (
        "Die Richtung zur Lichtquelle wurde nicht normiert. Auch L muss die Länge 1 haben: "
        "L = l/|l|.",
        "The direction to the light was not normalised. L must have length 1 as well: L = l/|l|.",
    ),
    REFLECT_PLUS: (
        "Die ideal reflektierte Lichtrichtung wurde mit dem falschen Vorzeichen gebildet. "
        "Richtig ist R = 2(N·L)N − L.",
        "The reflected vector has the wrong sign. It is R = 2(N·L)N − L.",
    ),
    BLINN_FOR_PHONG: (
        "Hier ist das Phong-Modell mit (R·E)^m gefragt, nicht Blinn-Phong mit der Halbrichtung H.",
        "This asks for Phong's (R·E)^m, not Blinn-Phong's half vector H.",
    ),
}


def solved(params: Mapping[str, Any]) -> Solved:
    """:class:`Solved` for params, memoised (:meth:`~sh.AtPixel.of`)."""
    return Solved.of(params)


class Solved(sh.AtPixel):
    """The key's computation, once per parameter set."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        super().__init__(params)
        self.light = sh.Lighting(params)
        self.given_normals = self.light.normals
        self.normalise_first = params.get("vertex_normals", "as-given") == "normalised"
        self.normals = (
            [sh.unit_exact(nk) for nk in self.given_normals]
            if self.normalise_first
            else self.given_normals
        )
        self.term = params["term"]
        self.ask = params["ask"]
        self.tol = sh.tolerance_of(params)
        self.face = tuple(sh.exact(c) for c in params.get("face_normal", [0, 0, 1]))
        self.n = ip.combine(self.lam, self.normals)
        self.N = ip.unit(self.n)
        self.phong = self.lit(self.n)
        self.vertex = [self.lit(nk) for nk in self.normals]
        self.gouraud = ip.combine(self.lam, self.vertex)

    def lit(self, n: Sequence[Number], renormalize: bool = True) -> tuple[Number, ...]:
        """The asked term with the normal n (floats are taken at their exact value)."""
        nf = [Fraction(c) for c in n]
        if self.term == "diffuse":
            return self.light.diffuse(nf, renormalize)
        return self.light.specular(nf, renormalize)

    def cosine(self, n: Sequence[Number], renormalize: bool = True) -> Number:
        """N·L (diffuse) or R·E (specular) with the normal n."""
        nf = [Fraction(c) for c in n]
        if self.term == "diffuse":
            return ip.diffuse_cosine(nf, self.light.l, renormalize=renormalize).value()
        assert self.light.e is not None
        return ip.specular_cosine(nf, self.light.l, self.light.e, renormalize=renormalize).value()

    def from_cosine(self, c: Number) -> tuple[Number, ...]:
        """The term from its cosine (the follow-through of the last step)."""
        k = self.light.kd if self.term == "diffuse" else self.light.ks
        if c <= 0 or (self.term == "specular" and ip.dot(self.n, self.light.l) <= 0):
            return (Fraction(0),) * 3
        f = c if self.term == "diffuse" else c**self.light.m
        return tuple(kk * f for kk in k)

    def mistakes(self) -> list[tuple[str, Sequence[Number]]]:
        """:func:`_mistakes`, once."""
        got = self.__dict__.get("_mistakes")
        if got is None:
            got = self.__dict__["_mistakes"] = _mistakes(self)
        return list(got)

    def answer(self, p: Sequence[Number], g: Sequence[Number]) -> tuple[Number, ...]:
        return tuple(p) if self.ask == "term" else (*p, *g)

    def expected(self) -> Expected:
        labels: tuple[str, ...] = CHANNELS
        parts = None
        if self.ask == "compare":
            labels = tuple(f"Phong {c}" for c in CHANNELS) + tuple(f"Gouraud {c}" for c in CHANNELS)
            parts = ((0, 1, 2), (3, 4, 5))
        return Expected(
            values=self.answer(self.phong, self.gouraud),
            labels=labels,
            tolerance=self.tol,
            parts=parts,
        )


def _mistakes(s: Solved) -> list[tuple[str, Sequence[Number]]]:
    raw = s.lit(s.n, renormalize=False)
    near = sh.nearest(s.tri, s.x)
    rot = ip.combine(s.lam, [s.normals[(k + 1) % 3] for k in range(3)])
    out: list[tuple[str, Sequence[Number]]] = [(NOT_RENORMALIZED, s.answer(raw, s.gouraud))]
    if s.ask == "term":
        out.append((COLORS_INTERPOLATED, s.gouraud))
    else:
        out.append((COLORS_INTERPOLATED, s.answer(s.gouraud, s.gouraud)))
        out.append((GOURAUD_LIKE_PHONG, s.answer(s.phong, s.phong)))
        out.append((SWAPPED, s.answer(s.gouraud, s.phong)))
    out.append((FACE_NORMAL_USED, s.answer(s.lit(s.face), s.gouraud)))
    if near is not None:
        out.append((NEAREST_NORMAL, s.answer(s.vertex[near], s.gouraud)))
    out.append((WRONG_VERTICES, s.answer(s.lit(rot), s.gouraud)))
    if s.term == "specular":
        c = s.cosine(s.n)
        if c > 0 and ip.dot(s.n, s.light.l) > 0 and s.light.m != 1:
            out.append((NO_EXPONENT, s.answer(tuple(k * c for k in s.light.ks), s.gouraud)))
    return out


def _lit_as(s: Solved, n: Sequence[Number], how: str) -> tuple[float, ...]:
    """The asked term with the normal n (renormalised) lit with a mistake ``how``:
    ``l-raw`` (L = l, not normalised), ``plus`` (R = 2(N·L)N + L), ``blinn`` ((N·H)^m)."""
    N = [float(c) for c in ip.unit([Fraction(c) for c in n])]
    lt = s.light
    lf = [float(c) for c in lt.l]
    ln = math.sqrt(sum(c * c for c in lf))
    L = lf if how == "l-raw" else [c / ln for c in lf]
    nl = sum(a * b for a, b in zip(N, L, strict=True))
    if s.term == "diffuse":
        return tuple(max(nl, 0.0) * float(k) for k in lt.kd)
    E = [float(c) for c in ip.unit(list(lt.eye))]
    if nl <= 0:
        return (0.0, 0.0, 0.0)
    if how == "blinn":
        h = [a + b for a, b in zip(L, E, strict=True)]
        hn = math.sqrt(sum(c * c for c in h))
        cos = sum(a * b / hn for a, b in zip(N, h, strict=True))
    else:
        sign = 1.0 if how == "plus" else -1.0
        R = [2 * nl * a + sign * b for a, b in zip(N, L, strict=True)]
        cos = sum(a * b for a, b in zip(R, E, strict=True))
    f = 0.0 if cos <= 0 else cos**lt.m
    return tuple(f * float(k) for k in lt.ks)


def _more(s: Solved) -> list[tuple[str, Sequence[Number]]]:
    """Named mistakes beyond the generator's well-separated ones (issue 21); their answers
    may coincide with another's or a null answer's (then grading lists every one): the
    weights given to the wrong corners in any other order or not divided by the whole (which
    the renormalisation hides at the pixel, not at the corners), the pixel corner (i, j) taken for
    its centre, the normals averaged, L not normalised, R = 2(N·L)N + L, Blinn-Phong's
    highlight; each made at the pixel and, for the comparison, at the corners too."""
    out: list[tuple[str, Sequence[Number]]] = []

    def weighted(w: Sequence[Number]) -> tuple[Number, ...]:
        n = ip.combine(w, s.normals)
        return s.answer(s.lit(n), ip.combine(w, s.vertex))

    for perm in ((2, 0, 1), (1, 2, 0), (1, 0, 2), (0, 2, 1), (2, 1, 0)):
        out.append((WRONG_VERTICES, weighted([s.lam[perm[k]] for k in range(3)])))
    out.append((NOT_NORMALIZED, weighted([abs(a) for a in s.areas[1:]])))
    corner = (s.x[0] - Fraction(1, 2), s.x[1] - Fraction(1, 2))
    out.append((PIXEL_CORNER, weighted(ip.barycentric(s.tri[0], s.tri[1], s.tri[2], corner))))
    out.append((AVERAGE_NORMAL, weighted([Fraction(1, 3)] * 3)))
    hows = [(LIGHT_NOT_NORMALIZED, "l-raw")] if s.term == "diffuse" else [
        (REFLECT_PLUS, "plus"), (BLINN_FOR_PHONG, "blinn")]  # fmt: skip
    for code, how in hows:
        g = ip.combine(s.lam, [_lit_as(s, nk, how) for nk in s.normals])
        out.append((code, s.answer(_lit_as(s, s.n, how), g)))
    return out


def _unit_float_text(v: Sequence[Number], lang: str) -> str:
    return point_text(v, lang, sh.EXPLAIN_PLACES)


class PhongShadingKind(kb.Kind):
    """The interpolated normal at a pixel, its normalisation, the lighting with it."""

    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    # -- generate -------------------------------------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        for _ in range(GEN_TRIES):
            p = _draw(rng)
            if p is None:
                continue
            exp, wrong = self.solve(p)[0], self.kept_apart(p)
            codes = {m.code for m in wrong}
            if not {NOT_RENORMALIZED, COLORS_INTERPOLATED, FACE_NORMAL_USED} <= codes:
                continue
            if max(abs(float(v)) for v in exp.values) < 0.05:
                continue
            if not sh.well_separated(exp, wrong, self.null_answers(p)):
                continue
            if not all(
                sh.well_separated(st.expected, list(st.mistakes), []) for st in self.steps(p)
            ):
                continue
            return p
        raise RuntimeError("no phong-shading exercise found")  # pragma: no cover

    # -- validate ----------------------------------------------------------------------------
    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        schema.no_unknown(params, FIELDS, exercise=exercise)
        tri, ij = sh.validate_geometry(params, exercise=exercise)
        out: dict[str, Any] = {"triangle": [sh.json_vec(p) for p in tri], "pixel": ij}
        given = sh.vertex_normals(
            schema.require(params, "normals", exercise=exercise), exercise=exercise
        )
        out["normals"] = [sh.json_vec(n) for n in given]
        how = schema.choice(
            params.get("vertex_normals", "as-given"), VERTEX_NORMALS, exercise=exercise,
            field="vertex_normals",
        )  # fmt: skip
        normals = given
        if how == "normalised":
            out["vertex_normals"] = how
            for k, nk in enumerate(given):
                if not sh.has_rational_length(nk):
                    raise SheetError(
                        'with vertex_normals = "normalised" every vertex normal needs a '
                        "rational length (e.g. [0, 0, 2] or [1, 2, 2]); or interpolate them "
                        'as given (vertex_normals = "as-given")',
                        exercise=exercise,
                        field=f"normals[{k}]",
                        message_de="mit vertex_normals = „normalised“ braucht jede "
                        "Eckpunktnormale eine rationale Länge (z. B. „[0, 0, 2]“ "
                        "oder „[1, 2, 2]“); oder interpolieren Sie sie wie angegeben "
                        "(vertex_normals = „as-given“)",
                    )
            normals = [sh.unit_exact(nk) for nk in given]
        term = schema.choice(params.get("term", "diffuse"), TERMS, exercise=exercise, field="term")
        light = schema.nonzero_vector(
            schema.require(params, "light", exercise=exercise), 3, exercise=exercise, field="light"
        )
        out["light"] = sh.json_vec(light)
        if term == "specular" or params.get("observer") is not None:
            eye = schema.nonzero_vector(
                schema.require(params, "observer", exercise=exercise),
                3,
                exercise=exercise,
                field="observer",
            )
            out["observer"] = sh.json_vec(eye)
        out["term"] = term
        refl = schema.table(
            schema.require(params, "reflectance", exercise=exercise),
            exercise=exercise,
            field="reflectance",
        )
        schema.no_unknown(refl, (term,), exercise=exercise)
        out["reflectance"] = {
            term: sh.json_vec(
                sh.rgb(
                    schema.require(refl, term, exercise=exercise),
                    exercise=exercise,
                    field=f"reflectance.{term}",
                )
            )
        }
        if term == "specular":
            out["shininess"] = schema.integer(
                schema.require(params, "shininess", exercise=exercise),
                exercise=exercise,
                field="shininess",
                minimum=0,
                maximum=sh.MAX_SHININESS,
            )
        elif "shininess" in params:
            raise SheetError(
                "only the specular term has a shininess",
                exercise=exercise,
                field="shininess",
                message_de="nur der spekulare Term hat einen Glanzexponenten",
            )
        out["color"] = sh.json_vec(
            sh.rgb(params.get("color", [1, 1, 1]), exercise=exercise, field="color")
        )
        face = schema.nonzero_vector(
            params.get("face_normal", [0, 0, 1]), 3, exercise=exercise, field="face_normal"
        )
        out["face_normal"] = sh.json_vec(face)
        out["ask"] = schema.choice(params.get("ask", "term"), ASKS, exercise=exercise, field="ask")
        if params.get("tolerance") is not None:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=exercise)
        n = ip.combine(ip.barycentric(tri[0], tri[1], tri[2], sh.centre_of(out)), normals)
        if all(c == 0 for c in n):
            raise SheetError(
                "the interpolated normal at the pixel is the zero vector: it has no direction",
                exercise=exercise,
                field="normals",
                message_de="die interpolierte Normale im Pixel ist der Nullvektor: Sie hat "
                "keine Richtung",
            )
        return out

    # -- key and mistakes ----------------------------------------------------------------------
    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        s = solved(params)
        exp = s.expected()
        kept = self.kept_apart(params)
        # ... among the generator's mistakes; named beyond them (the separated ones again, so
        # that near the key or at a null answer they are named too; issue 21)
        more = sh.more_kept(exp, kept, [*s.mistakes(), *_more(s)])
        return exp, (*kept, *more)

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart (the others may coincide with one of
        them or a null answer: then grading lists every one); once per parameter set (on the
        memoised :class:`Solved`: the generator asks for them, then for the key)."""
        s = solved(params)
        kept = s.__dict__.get("_kept")
        if kept is None:
            exp = s.expected()
            nulls = self.null_answers(params, exp)
            kept = tuple(
                m
                for m in sh.exact_kept(exp, s.mistakes())
                if not any(sh.coincide(m.values, z.values, exp.tolerance) for z in nulls)
            )  # a mistake that gives a null answer (no highlight at all) is left to that answer
            s.__dict__["_kept"] = kept
        return list(kept)

    def null_answers(
        self, params: Mapping[str, Any], exp: Expected | None = None
    ) -> list[Misconception]:
        """All zeros, and the reflectance (or r ⊙ L) copied from the statement."""
        s = solved(params)
        n = len((exp or s.expected()).values)
        out = [Misconception("all-zero", (Fraction(0),) * n)]
        k = s.light.kd if s.term == "diffuse" else s.light.ks
        refl = tuple(sh.exact(c) for c in params["reflectance"][s.term])
        for v in dict.fromkeys((refl, tuple(k))):
            vals = v if n == 3 else (*v, *v)
            if all(z.values != vals for z in out):
                out.append(Misconception(kb.COPIED_INPUT, vals))
        return out

    # -- steps ---------------------------------------------------------------------------------
    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        s = solved(params)
        g = {k: tuple(Fraction(x) for x in v) for k, v in (given or {}).items()}
        out: list[TutorStep] = []

        def mine(name: str, right: Sequence[Number]) -> tuple[Number, ...]:
            v = g.get(name)
            return tuple(v) if v is not None and len(v) == len(right) else tuple(right)

        step = partial(sh.add_step, out, s.tol)

        areas = tuple(abs(a) for a in s.areas[1:])
        step(
            "lam",
            "Baryzentrische Gewichte des Pixelmittelpunkts",
            "Barycentric weights of the pixel centre",
            s.lam,
            s.lam,
            ("λ_a", "λ_b", "λ_c"),
            [(NOT_NORMALIZED, areas)],
        )
        lam = mine("lam", s.lam)
        n_want = ip.combine(lam, s.normals)
        rot = ip.combine(lam, [s.normals[(k + 1) % 3] for k in range(3)])
        step(
            "n",
            "Interpolierte Normale n",
            "Interpolated normal n",
            s.n,
            n_want,
            ("n_x", "n_y", "n_z"),
            [(WRONG_VERTICES, rot), (NOT_NORMALIZED, ip.combine(areas, s.normals))],
            ("lam",),
        )
        n_g = mine("n", s.n)
        N_want = ip.unit([Fraction(c) for c in n_g]) if any(n_g) else n_g
        step(
            "N",
            "Normierte Normale N = n/|n|",
            "Normalised normal N = n/|n|",
            s.N,
            N_want,
            ("N_x", "N_y", "N_z"),
            [(NOT_RENORMALIZED, n_g)],
            ("n",),
        )
        N_g = mine("N", s.N)
        what_de, what_en = ("N·L", "N·L") if s.term == "diffuse" else ("R·E", "R·E")
        c_want = s.cosine(N_g, renormalize=False) if any(N_g) else Fraction(0)
        step(
            "cos",
            f"Kosinus {what_de} mit N",
            f"Cosine {what_en} with N",
            (s.cosine(s.n),),
            (c_want,),
            (what_en,),
            [
                (NOT_RENORMALIZED, (s.cosine(s.n, renormalize=False),)),
                (FACE_NORMAL_USED, (s.cosine(s.face),)),
            ],
            ("N",),
        )
        c_g = mine("cos", (s.cosine(s.n),))[0]
        p_want = s.from_cosine(c_g)
        lam_g = [Fraction(w) for w in lam]
        g_want = ip.combine(lam_g, s.vertex)
        exp = s.expected()
        want = s.answer(p_want, g_want)
        ms = [(m.code, m.values) for m in self.kept_apart(params)]
        if s.ask == "compare":
            ms.append((SWAPPED, s.answer(g_want, p_want)))
        step(
            "answer",
            "Ergebnis" if s.ask == "compare" else "Beleuchtung mit N",
            "Result" if s.ask == "compare" else "Lighting with N",
            exp.values,
            want,
            exp.labels,
            ms,
            ("cos", "lam") if s.ask == "compare" else ("cos",),
        )
        return tuple(out)

    # -- statement ---------------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        s = solved(params)
        exp = s.expected()
        h = s.light
        corners = ", ".join(f"{n} = {point_text(p, lang)}" for n, p in zip(NAMES, s.tri))
        i, j = params["pixel"]
        xc = point_text(s.x, lang)
        r = h.r_d if s.term == "diffuse" else h.r_s
        if s.term == "diffuse":
            term_de = (
                "den diffusen Anteil r_d ⊙ L_d · max(N·L, 0); dabei ist "
                f"r_d = {point_text(r, lang)}"
            )
            term_en = f"the diffuse term r_d ⊙ L_d · max(N·L, 0) with r_d = {point_text(r, lang)}"
            eye_de = eye_en = ""
        else:
            assert h.e is not None
            term_de = (
                f"den spekularen Anteil r_s ⊙ L_s · max(R·E, 0)^m (Phong, R = 2(N·L)N − L; kein "
                f"Glanzlicht für N·L ≤ 0); dabei ist r_s = {point_text(r, lang)}, m = {h.m}"
            )
            term_en = (
                f"the specular term r_s ⊙ L_s · max(R·E, 0)^m (Phong, R = 2(N·L)N − L; no "
                f"highlight for N·L ≤ 0) with r_s = {point_text(r, lang)}, m = {h.m}"
            )
            eye_de = f", die zum Beobachter e = {point_text(h.e, lang)}"
            eye_en = f", to the observer e = {point_text(h.e, lang)}"
        ask_de = (
            "Welchen Wert liefert Phong-Shading dort?"
            if s.ask == "term"
            else "Geben Sie den Wert mit Phong-Shading und den mit Gouraud-Shading an "
            "(derselbe Anteil an den Ecken ausgewertet, die Farben interpoliert)."
        )
        ask_en = (
            "Which value does Phong shading give there?"
            if s.ask == "term"
            else "Give the value with Phong shading, and the one with Gouraud shading (the same "
            "term evaluated at the corners, the colours interpolated)."
        )
        text = tr(
            lang,
            de=f"Ein Dreieck mit den Ecken {corners} (Fensterkoordinaten in Pixeln, y nach oben; "
            f"Flächennormale {point_text(s.face, lang)}) hat an den Ecken die Normalen der "
            f"Tabelle. Licht und Beobachter sind weit entfernt: Die Richtung zur Lichtquelle ist "
            f"l = {point_text(h.l, lang)}{eye_de} (an jedem Punkt gleich, noch zu normieren), "
            f"Lichtfarbe {'L_d' if s.term == 'diffuse' else 'L_s'} = "
            f"{point_text(h.color, lang)}. Berechnen Sie mit Phong-Shading für das Pixel "
            f"({i}; {j}) (Mittelpunkt {xc}) {term_de}. {ask_de}",
            en=f"A triangle with the corners {corners} (window coordinates in pixels, y up; face "
            f"normal {point_text(s.face, lang)}) has the vertex normals of the table. Light and "
            f"observer are far away: the direction to the light is l = {point_text(h.l, lang)}"
            f"{eye_en} (the same at every point, still to be normalised), light colour "
            f"{'L_d' if s.term == 'diffuse' else 'L_s'} = {point_text(h.color, lang)}. For pixel "
            f"({i}, {j}) with centre {xc}, compute with "
            f"Phong shading {term_en}. {ask_en}",
        )
        text += _vertex_normals_note(s, lang)
        fig = sh.corner_table(s.tri, s.given_normals, lang, *sh.NORMALS_TABLE)
        tol = exp.tolerance
        n = len(exp.values)
        example = sh.rgb_example(tol, n, lang)
        what = tr(lang, de="drei Zahlen R G B", en="three numbers R G B")
        if n == 6:
            what = tr(
                lang,
                de="sechs Zahlen: Phong R G B, dann Gouraud R G B",
                en="six numbers: Phong R G B, then Gouraud R G B",
            )
        fmt = tr(
            lang,
            de=f"Antwort: {what}, durch Leerzeichen getrennt, {tol.describe('de')}, z. B. "
            f"{example}. Werte über 1 nicht abschneiden.",
            en=f"Answer: {what}, separated by spaces, {tol.describe('en')}, e.g. {example}. "
            "Do not clamp values above 1.",
        )
        return kb.Statement(text=text, figures=(fig,), answer_format=fmt)

    # -- worked solution --------------------------------------------------------------------------
    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        s = solved(params)
        exp = s.expected()
        h = s.light
        A = s.areas[0]
        nn = ip.dot(s.n, s.n)
        steps = [
            Step(
                title=tr(
                    lang,
                    de="Baryzentrische Gewichte des Pixelmittelpunkts",
                    en="Barycentric weights of the pixel centre",
                ),
                formula="λ_a = A(x, b, c)/A(a, b, c), λ_b = A(a, x, c)/A(a, b, c), "
                "λ_c = A(a, b, x)/A(a, b, c)",
                substitution=f"x = {point_text(s.x, lang)}, A(a, b, c) = {fraction_text(A)}; "
                + ", ".join(f"A = {fraction_text(v)}" for v in s.areas[1:]),
                exact=", ".join(fraction_text(w) for w in s.lam),
                note=tr(
                    lang,
                    de="Dasselbe ergibt die Interpolation entlang der Kanten und der "
                    "Rasterzeile (im Bildraum ist sie linear).",
                    en="Interpolating along the edges and the scan line gives the same (in "
                    "the image plane it is linear).",
                ),
            ),
            Step(
                title=tr(lang, de="Normalen interpolieren", en="Interpolate the normals"),
                formula="n = λ_a·N_a + λ_b·N_b + λ_c·N_c",
                substitution=" + ".join(
                    f"{fraction_text(w)}·{point_text(nv, lang)}" for w, nv in zip(s.lam, s.normals)
                ),
                exact=sh.exact_vec(s.n, lang),
                decimal=sh.dec_vec(s.n, lang),
                note=_vertex_normals_note(s, lang).strip(),
            ),
            Step(
                title=tr(lang, de="Normieren", en="Normalise"),
                formula="N = n/|n|",
                substitution=f"|n|² {sh.eq(nn, lang)}, |n| ≈ "
                f"{format_number(ip.sqrt_float(nn), sh.EXPLAIN_PLACES, lang)}",
                decimal=_unit_float_text(s.N, lang),
                note=tr(
                    lang,
                    de="Eine interpolierte Normale aus Einheitsvektoren ist im Allgemeinen kürzer "
                    "als 1: Ohne Normieren wäre die Beleuchtung zu dunkel.",
                    en="A blend of unit vectors is shorter than 1: without normalising, the "
                    "lighting would come out too dark.",
                )
                if all(ip.dot(nk, nk) == 1 for nk in s.normals)
                else tr(
                    lang,
                    de="Die Mischung hat nicht die Länge 1: ohne Normieren wäre die "
                    "Beleuchtung falsch.",
                    en="The blend does not have length 1: without normalising, the lighting "
                    "would come out wrong.",
                ),
            ),
        ]
        ll = ip.dot(h.l, h.l)
        if s.term == "diffuse":
            steps.append(
                Step(
                    title=tr(lang, de="Diffuser Anteil mit N", en="Diffuse term with N"),
                    formula="L = l/|l|, L_diff = r_d ⊙ L_d · max(N·L, 0)",
                    substitution=f"|l|² = {num(ll, lang)}, N·L {sh.eq(s.cosine(s.n), lang)}",
                    exact=sh.exact_vec(s.phong, lang),
                    decimal=sh.dec_vec(s.phong, lang),
                )
            )
        else:
            steps.append(
                Step(
                    title=tr(lang, de="Spekularer Anteil mit N", en="Specular term with N"),
                    formula="L = l/|l|, E = e/|e|, R = 2(N·L)N − L, "
                    "L_spec = r_s ⊙ L_s · max(R·E, 0)^m",
                    substitution=f"N·L {sh.eq(ip.diffuse_cosine(s.n, h.l).value(), lang)}"
                    f", R·E {sh.eq(s.cosine(s.n), lang)}, m = {h.m}",
                    exact=sh.exact_vec(s.phong, lang),
                    decimal=sh.dec_vec(s.phong, lang),
                    note=tr(
                        lang,
                        de="Kein Glanzlicht für N·L ≤ 0 (OpenGL-Regel).",
                        en="No highlight for N·L ≤ 0 (OpenGL's rule).",
                    ),
                )
            )
        if s.ask == "compare":
            steps.append(
                Step(
                    title=tr(
                        lang,
                        de="Zum Vergleich: Gouraud-Shading",
                        en="For comparison: Gouraud shading",
                    ),
                    formula="C_k = Term(N_k) an jeder Ecke, C = λ_a·C_a + λ_b·C_b + λ_c·C_c"
                    if lang == "de"
                    else "C_k = term(N_k) at each corner, C = λ_a·C_a + λ_b·C_b + λ_c·C_c",
                    substitution="; ".join(
                        f"C_{nm} = {sh.vec_text(c, lang)}" for nm, c in zip(NAMES, s.vertex)
                    ),
                    exact=sh.exact_vec(s.gouraud, lang),
                    decimal=sh.dec_vec(s.gouraud, lang),
                )
            )
        places = exp.tolerance.canonical_places()
        edge = sh.edge_note(s.lam, lang)
        if edge:
            steps.append(Step(title=tr(lang, de="Pixel auf einer Kante", en="Pixel on an edge"),
                              note=edge))  # fmt: skip
        return Solution(
            steps=tuple(steps),
            conventions=(edge,) if edge else (),
            answer_exact=sh.answer_text(exp.values, lang),
            answer_decimal=" ".join(
                format_number(v, places if places is not None else 10, lang) for v in exp.values
            ),
        )


def _draw(rng: random.Random) -> dict[str, Any] | None:
    tri = [(rng.randint(0, GEN_MAX), rng.randint(0, GEN_MAX)) for _ in range(3)]
    F = [(Fraction(p[0]), Fraction(p[1])) for p in tri]
    d = abs(ip.edge_function(*F))
    if not GEN_MIN_DOUBLE_AREA <= d <= GEN_MAX_DOUBLE_AREA:
        return None
    pix = sh.inside_pixels(F)
    if not pix:
        return None
    normals = [rng.choice(UNIT_NORMALS) for _ in range(3)]
    if len(set(normals)) < 3:
        return None
    term = rng.choice(TERMS)
    l = rng.choice(sh.NICE_OFFSETS)
    l = (l[0] * rng.choice((1, -1)), l[1] * rng.choice((1, -1)), l[2])
    p: dict[str, Any] = {
        "triangle": [list(q) for q in tri],
        "pixel": rng.choice(pix),
        "normals": [sh.json_vec(n) for n in normals],
        "light": list(l),
    }
    if term == "specular":  # near the mirror direction of l about the normal at the pixel
        lam = ip.barycentric(F[0], F[1], F[2], sh.centre_of(p))
        n = ip.combine(lam, normals)
        m = [round(4 * c) for c in n]  # a short integer direction near n, moved a little
        m[rng.randint(0, 2)] += rng.choice((-1, 0, 1))
        e = sh.int_dir(
            [2 * sh.frac_dot(m, l) * a - sh.frac_dot(m, m) * b for a, b in zip(m, l, strict=True)]
        )
        if e is None or max(abs(c) for c in e) > GEN_MAX_OBSERVER or e[2] <= 0:
            return None  # the observer looks at the front of the triangle
        p["observer"] = list(e)
    p["term"] = term
    p["reflectance"] = {
        term: sh.json_vec(
            sh.tenths_rgb(rng, coloured=True)
            if term == "diffuse"
            else sh.tenths_rgb(rng, gray=True)
        )
    }
    if term == "specular":
        p["shininess"] = rng.choice(GEN_SHININESS)
    p["color"] = [1, 1, 1]
    p["face_normal"] = [0, 0, 1]
    p["ask"] = "compare" if rng.randint(1, GEN_COMPARE_ONE_IN) == 1 else "term"
    return p


KIND = PhongShadingKind(
    name="phong-shading",
    title_de="Phong-Shading: interpolierte Normale an einem Pixel",
    title_en="Phong shading: the interpolated normal at a pixel",
    messages=MESSAGES,
)


def _vertex_normals_note(s: Solved, lang: str) -> str:
    """What the statement says about vertex normals that are not all unit (empty otherwise)."""
    if all(ip.dot(nk, nk) == 1 for nk in s.given_normals):
        return ""
    if s.normalise_first:
        return tr(
            lang,
            de=" Die Eckpunktnormalen haben nicht alle die Länge 1: Jede wird zuerst normiert "
            "(N_k/|N_k|), dann wird interpoliert.",
            en=" The vertex normals are not all of length 1: each is normalised first "
            "(N_k/|N_k|), then they are interpolated.",
        )
    return tr(
        lang,
        de=" Die Eckpunktnormalen haben nicht alle die Länge 1: Sie werden so interpoliert, wie "
        "sie "
        "gegeben sind (nicht vorher normiert), wie ein Vertex-Shader ohne normalize() sie "
        "weitergibt.",
        en=" The vertex normals are not all of length 1: they are interpolated as given (not "
        "normalised first), as a vertex shader without normalize() passes them on.",
    )


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.shading import GL_FLOAT_TOLERANCE, place_triangle, render_gouraud, render_phong

    s = solved(params)
    h = s.light
    placed = place_triangle(s.tri, params["pixel"])
    i, j = placed.pixel
    normals = [[float(c) for c in n] for n in s.normals]
    l3 = [float(c) for c in h.l]
    e3 = [float(c) for c in h.e] if h.e is not None else [0.0, 0.0, 1.0]
    k = h.kd if s.term == "diffuse" else h.ks
    for flag, key, what in (
        (True, s.phong, tr(lang, de="Phong", en="Phong")),
        (
            False,
            s.lit(s.n, renormalize=False),
            tr(lang, de="ohne normalize()", en="without normalize()"),
        ),
    ):
        img = render_phong(
            placed.triangle,
            normals,
            placed.width,
            placed.height,
            light=l3,
            eye=e3,
            term=s.term,
            shininess=h.m,
            normalize=flag,
        )
        f = float(img[j, i])
        for c, ch in enumerate(CHANNELS):
            val = float(k[c]) * f
            ok = abs(float(key[c]) - val) <= GL_FLOAT_TOLERANCE * 10 * (1 + abs(float(key[c])))
            out.rows.append((f"{what} {ch}", f"{float(key[c]):.6f}", f"{val:.6f}", ok))
    cols = [[float(v) for v in c] for c in s.vertex]
    img = render_gouraud(placed.triangle, cols, placed.width, placed.height)
    for c, ch in enumerate(CHANNELS):
        want = float(s.gouraud[c])
        val = float(img[j, i, c])
        ok = abs(want - val) <= GL_FLOAT_TOLERANCE * (1 + abs(want))
        out.rows.append((f"Gouraud {ch}", f"{want:.6f}", f"{val:.6f}", ok))
    out.notes.append(
        tr(
            lang,
            de="Phong: Fragment-Shader mit interpolierter (noperspective) Normale, float32; die "
            "Zeile ohne normalize() zeigt den Fehler, den die Aufgabe benennt.",
            en="Phong: a fragment shader with the interpolated (noperspective) normal, float32; "
            "the "
            "row without normalize() shows the mistake the exercise names.",
        )
    )
