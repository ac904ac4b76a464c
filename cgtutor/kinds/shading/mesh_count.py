"""Exercise kind ``mesh-count``: lighting evaluations for a whole mesh (docs/conventions.md §2).

Flat shading evaluates the lighting model once per triangle, Gouraud shading once per distinct
vertex when the triangles share their vertices (else three times per triangle), Phong shading
once per fragment. The mesh is a UV sphere (``s`` slices, ``r`` rings: ``2·s·(r−1)``
triangles, ``s·(r−1)+2`` vertices; :func:`cgtutor.math.shading.uv_sphere`), a closed
triangulated sphere given by its triangle count (the slides give only the counts 256, 1024 and
16384; any closed triangulated sphere has V = T/2 + 2 vertices, by Euler's formula), or a mesh
given by its counts.

Parameters (exactly one of ``sphere``, ``sphere_triangles``, ``mesh``, and exactly one of
``covered_pixels``, ``fragments_per_triangle``)::

    sphere = { slices = 16, rings = 9 }
    sphere_triangles = 256                 # a closed triangulated sphere (T even, T ≥ 4)
    mesh = { triangles = 12, vertices = 8 }
    shared = true                          # optional, default true (indexed mesh)
    fragments_per_triangle = 40            # fragments per triangle on average: P = 40·T
    covered_pixels = 12000                 # or: the fragments of all triangles together
    tolerance = { ... }                    # optional, ignored: the answer is three integers

Generated variants are UV spheres with ``fragments_per_triangle``: every count is computed,
none is a number of the statement. Null answers: all zeros, and the statement's three numbers
copied in order (s, r, f for a UV sphere).

Steps (:meth:`MeshCountKind.steps`), as the worked solution computes them: ``T`` (triangles of a
UV sphere) and ``V`` (its vertices; of a closed sphere: V = T/2 + 2) where the statement does
not give them, then ``flat``, ``gouraud``, ``phong`` and ``answer`` (the three counts). Each
follows through from the student's own T and V.
"""

from __future__ import annotations

import random
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from cgtutor.answers import Tolerance
from cgtutor.errors import DomainError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import Expected, Given, Kind, Misconception, Solution, Step, TutorStep, tr
from cgtutor.math.shading import (
    GOURAUD_EVALUATIONS_PER_TRIANGLE,
    Shading,
    mesh_evaluations,
    uv_sphere,
)
from cgtutor.records import Record, replace

#: The slides' spheres (docs/conventions.md §2) have 256, 1024 and 16384 triangles; the UV
#: spheres with these counts (slices = 2·(rings − 1)) are among the generated ones.
SLIDES_SPHERE_TRIANGLES = (256, 1024, 16384)
SLIDES_UV_SPHERES = ((16, 9), (32, 17), (128, 65))
#: Largest count a sheet may give (slices, rings, triangles, vertices, fragments).
MAX_COUNT = 10**9
#: Slices and rings of generated UV spheres; one in GEN_SLIDES_ONE_IN has a slides' count.
GEN_SLICES = (4, 24)
GEN_RINGS = (3, 16)
GEN_SLIDES_ONE_IN = 3
#: Generated fragments per triangle (on average).
GEN_FRAGMENTS = (2, 60)
#: One in this many generated meshes stores every triangle's vertices separately.
GEN_UNSHARED_ONE_IN = 5
GEN_TRIES = 200
#: A closed triangulated sphere: 3T = 2E needs an even T, and the smallest has 4 triangles.
MIN_SPHERE_TRIANGLES = 4

SHAPES = ("sphere", "sphere_triangles", "mesh")
FRAGMENTS = ("fragments_per_triangle", "covered_pixels")
FIELDS = (*SHAPES, "shared", *FRAGMENTS, "tolerance")
LABELS = ("Flat", "Gouraud", "Phong")


class _Mesh(Record):
    triangles: int
    vertices: int
    shared: bool
    pixels: int
    per_triangle: int | None = None
    slices: int | None = None
    rings: int | None = None


def _mesh(params: Mapping[str, Any]) -> _Mesh:
    shared = bool(params.get("shared", True))
    slices = rings = None
    if "mesh" in params:
        t, v = int(params["mesh"]["triangles"]), int(params["mesh"]["vertices"])
    elif "sphere" in params:
        sph = uv_sphere(params["sphere"]["slices"], params["sphere"]["rings"])
        t, v, slices, rings = sph.triangles, sph.vertices, sph.slices, sph.rings
    else:
        t = int(params["sphere_triangles"])
        v = t // 2 + 2  # Euler: V − E + T = 2 with E = 3T/2
    per = params.get("fragments_per_triangle")
    per_triangle = None if per is None else int(per)
    pixels = per_triangle * t if per_triangle is not None else int(params["covered_pixels"])
    return _Mesh(t, v, shared, pixels, per_triangle, slices, rings)


def _inputs(params: Mapping[str, Any]) -> tuple[int, ...]:
    """The numbers of the statement, in its order."""
    out: list[int] = []
    if "mesh" in params:
        out += [int(params["mesh"]["triangles"]), int(params["mesh"]["vertices"])]
    elif "sphere" in params:
        out += [int(params["sphere"]["slices"]), int(params["sphere"]["rings"])]
    else:
        out.append(int(params["sphere_triangles"]))
    for key in FRAGMENTS:
        if key in params:
            out.append(int(params[key]))
    return tuple(out)


def _answer(m: _Mesh) -> tuple[int, int, int]:
    t, v, sh = m.triangles, m.vertices, m.shared
    return (
        mesh_evaluations(Shading.FLAT, triangles=t, vertices=v, shared=sh),
        mesh_evaluations(Shading.GOURAUD, triangles=t, vertices=v, shared=sh),
        mesh_evaluations(
            Shading.PHONG, triangles=t, vertices=v, shared=sh, covered_pixels=m.pixels
        ),
    )


def _n(x: int, lang: str) -> str:
    """An integer with thin-space thousands groups from 10 000 on (never a '.' or ',')."""
    return f"{x:,}".replace(",", "\u202f") if x >= 10_000 else str(x)


def _f(*xs: int) -> tuple[Fraction, ...]:
    return tuple(Fraction(x) for x in xs)


def _own(given: Given, name: str, default: int) -> int:
    """The student's own whole value of step ``name`` (else ``default``)."""
    vals = given.get(name)
    if vals is None or len(vals) != 1 or Fraction(vals[0]).denominator != 1:
        return default
    return int(vals[0])


def _pixels(m: _Mesh, triangles: int) -> int:
    """The fragments: f·T from the (student's) T, or the statement's total."""
    return m.per_triangle * triangles if m.per_triangle is not None else m.pixels


def _counts(m: _Mesh) -> tuple[int, int, int]:
    """Flat, Gouraud, Phong for any counts (the student's own T and V too): T, V or 3·T, P."""
    gouraud = m.vertices if m.shared else GOURAUD_EVALUATIONS_PER_TRIANGLE * m.triangles
    return m.triangles, gouraud, m.pixels


def _step(
    name: str, title_de: str, title_en: str, value: int, key: int,
    mistakes: list[Misconception] | None = None, after: tuple[str, ...] = (),
) -> TutorStep:  # fmt: skip
    exp = Expected(values=_f(value), labels=(name,), tolerance=Tolerance.absolute(0),
                   integer=True)  # fmt: skip
    return kit.whole_step(name, (title_de, title_en), exp, _f(key), mistakes or [], after)


def _misconceptions(m: _Mesh) -> list[Misconception]:
    """Every named mistake's answer for the mesh ``m`` (its counts may be a student's own)."""
    flat, gouraud, phong = _counts(m)
    per_corner = GOURAUD_EVALUATIONS_PER_TRIANGLE * m.triangles
    out = [
        Misconception("gouraud-once", _f(flat, m.triangles, phong)),
        Misconception("phong-per-vertex", _f(flat, gouraud, gouraud)),
        Misconception("phong-once", _f(flat, gouraud, m.triangles)),
    ]
    if m.shared:
        out.append(Misconception("gouraud-three-per-triangle", _f(flat, per_corner, phong)))
        out.append(Misconception("phong-three", _f(flat, gouraud, per_corner)))
        if m.slices is not None and m.rings is not None:
            out.append(Misconception("vertices-formula", _f(flat, m.slices * m.rings, phong)))
    else:
        out.append(Misconception("gouraud-shared-assumed", _f(flat, m.vertices, phong)))
    if m.per_triangle is not None:
        # the average per triangle taken for the whole mesh
        out.append(Misconception("fragments-per-triangle", _f(flat, gouraud, m.per_triangle)))
    exp = _f(flat, gouraud, phong)
    return [mis for mis in out if mis.values != exp]


def _more(m: _Mesh) -> list[Misconception]:
    """Named mistakes beyond the generator's distinct ones (issue 21); their answers may
    coincide with another mistake's (then grading lists both): flat counted at the corners,
    flat and Gouraud swapped, the fragments counted per vertex, and for a UV sphere its
    vertices without the poles or with a pole per slice, its triangles with the polar fans
    counted as quads or every quad as one triangle."""
    flat, gouraud, phong = _counts(m)
    out = [
        Misconception("flat-per-vertex", _f(GOURAUD_EVALUATIONS_PER_TRIANGLE * flat, gouraud,
                                            phong)),
        Misconception("swapped-gouraud-flat", _f(gouraud, flat, phong)),
    ]  # fmt: skip
    if m.per_triangle is not None:
        out.append(
            Misconception(
                "phong-fragments-per-vertex", _f(flat, gouraud, m.per_triangle * m.vertices)
            )
        )
    s, r = m.slices, m.rings
    if s is not None and r is not None:
        if m.shared:
            out.append(Misconception("vertices-poles-forgotten", _f(flat, s * (r - 1), phong)))
            out.append(Misconception("vertices-poles-per-slice", _f(flat, s * (r + 1), phong)))
        for code, t in (("triangles-caps-as-quads", 2 * s * r), ("triangles-as-quads", s * r)):
            wrong = replace(m, triangles=t, pixels=_pixels(m, t))
            out.append(Misconception(code, _f(*_counts(wrong))))
    exp = _f(flat, gouraud, phong)
    return [mis for mis in out if mis.values != exp]


class MeshCountKind(Kind):
    """Lighting evaluations for a whole mesh: flat, Gouraud, Phong shading."""

    def generate(self, rng: random.Random) -> dict[str, Any]:
        """A UV sphere (one in GEN_SLIDES_ONE_IN with a slides' triangle count) and the
        fragments per triangle: every count of the answer must be computed, none is a number
        of the statement, and every named mistake gives its own answer."""
        params: dict[str, Any] = {}
        for _ in range(GEN_TRIES):
            if rng.randint(1, GEN_SLIDES_ONE_IN) == 1:
                s, r = rng.choice(SLIDES_UV_SPHERES)
            else:
                s, r = rng.randint(*GEN_SLICES), rng.randint(*GEN_RINGS)
            params = {
                "sphere": {"slices": s, "rings": r},
                "shared": rng.randint(1, GEN_UNSHARED_ONE_IN) != 1,
                "fragments_per_triangle": rng.randint(*GEN_FRAGMENTS),
            }
            exp = self.expected(params)
            if set(exp.values) & set(_inputs(params)):
                continue
            if self.teaching(params):
                return params
        return {"sphere": {"slices": 16, "rings": 9}, "shared": True,
                "fragments_per_triangle": 40}  # fmt: skip

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        schema.no_unknown(params, FIELDS, exercise=exercise)
        if "tolerance" in params:  # accepted for uniformity, unused: counts are exact
            schema.table(params["tolerance"], exercise=exercise, field="tolerance")
        given = [s for s in SHAPES if s in params]
        if not given:
            raise SheetError(
                "is missing: give the mesh as sphere = { slices, rings }, sphere_triangles = N "
                "or mesh = { triangles, vertices }",
                exercise=exercise,
                field="sphere",
                message_de="fehlt: Geben Sie das Netz als „sphere = { slices, rings }“, "
                "„sphere_triangles = N“ oder „mesh = { triangles, vertices }“ an",
            )
        if len(given) > 1:
            raise SheetError(
                f"cannot be given together with {given[0]!r}: use only one of " + ", ".join(SHAPES),
                exercise=exercise,
                field=given[1],
                message_de=f"kann nicht zusammen mit „{given[0]}“ angegeben werden: Verwenden "
                "Sie nur eines von " + ", ".join(SHAPES),
            )
        out: dict[str, Any] = {}
        shape = given[0]

        def count(table: Mapping[str, Any], key: str, minimum: int) -> int:
            fld = f"{shape}.{key}"
            if key not in table:
                raise SheetError("is missing", exercise=exercise, field=fld, message_de="fehlt")
            return schema.integer(table[key], exercise=exercise, field=fld, minimum=minimum,
                                  maximum=MAX_COUNT)  # fmt: skip

        if shape == "sphere":
            table = schema.table(params["sphere"], exercise=exercise, field="sphere")
            schema.no_unknown(table, ("slices", "rings"), exercise=exercise)
            s = count(table, "slices", 3)
            r = count(table, "rings", 2)
            out["sphere"] = {"slices": s, "rings": r}
        elif shape == "sphere_triangles":
            n = schema.integer(params["sphere_triangles"], exercise=exercise,
                               field="sphere_triangles", minimum=MIN_SPHERE_TRIANGLES,
                               maximum=MAX_COUNT)  # fmt: skip
            if n % 2:
                raise SheetError(
                    f"a closed triangle mesh has an even number of triangles (3T = 2E), not {n}",
                    exercise=exercise,
                    field="sphere_triangles",
                    message_de="ein geschlossenes Dreiecksnetz hat eine gerade Anzahl Dreiecke "
                    f"(3T = 2E), nicht {n}",
                )
            out["sphere_triangles"] = n
        else:
            table = schema.table(params["mesh"], exercise=exercise, field="mesh")
            schema.no_unknown(table, ("triangles", "vertices"), exercise=exercise)
            t = count(table, "triangles", 1)
            v = count(table, "vertices", 3)
            try:
                mesh_evaluations(Shading.FLAT, triangles=t, vertices=v)
            except DomainError as e:
                raise SheetError(
                    str(e), exercise=exercise, field="mesh.vertices", message_de=e.message_de
                ) from None
            out["mesh"] = {"triangles": t, "vertices": v}
        shared = params.get("shared", True)
        if not isinstance(shared, bool):
            raise SheetError(
                f"expected true or false, got {shared!r}",
                exercise=exercise,
                field="shared",
                message_de=f"erwartet wird true oder false, nicht {schema.quote(shared)}",
            )
        out["shared"] = shared
        frag = [k for k in FRAGMENTS if k in params]
        if not frag:
            raise SheetError(
                "is missing: give fragments_per_triangle = N (fragments per triangle on "
                "average) or covered_pixels = N (the fragments of all triangles)",
                exercise=exercise,
                field="fragments_per_triangle",
                message_de="fehlt: Geben Sie „fragments_per_triangle = N“ (Fragmente je Dreieck "
                "im Mittel) oder „covered_pixels = N“ (die Fragmente aller Dreiecke) "
                "an",
            )
        if len(frag) > 1:
            raise SheetError(
                f"cannot be given together with {frag[0]!r}: use only one of "
                + ", ".join(FRAGMENTS),
                exercise=exercise,
                field=frag[1],
                message_de=f"kann nicht zusammen mit „{frag[0]}“ angegeben werden: Verwenden Sie "
                "nur eines von " + ", ".join(FRAGMENTS),
            )
        key = frag[0]
        out[key] = schema.integer(
            params[key],
            exercise=exercise,
            field=key,
            minimum=0 if key == "covered_pixels" else 1,
            maximum=MAX_COUNT,
        )
        return out

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        m = _mesh(params)
        core = _misconceptions(m)
        return self.compute_key(params), (*core, *(x for x in _more(m) if x not in core))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        return Expected(
            values=_f(*_answer(_mesh(params))),
            labels=LABELS,
            tolerance=Tolerance.absolute(0),
            integer=True,
        )

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart (the others may coincide with one of
        them or a null answer: then grading lists every one)."""
        return _misconceptions(_mesh(params))

    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        """T and V where the statement does not give them, then flat, gouraud, phong and the
        answer, each from the student's own T and V (follow-through)."""
        given = given or {}
        m = _mesh(params)
        out: list[TutorStep] = []
        earlier: list[str] = []
        t, v = m.triangles, m.vertices
        if m.slices is not None and m.rings is not None:
            out.append(_step("T", "Dreiecke der UV-Kugel", "triangles of the UV sphere", t, t))
            t_own = _own(given, "T", t)
            earlier.append("T")
        else:
            t_own = t
        if "mesh" not in params:
            # V = s·(r − 1) + 2 and V = T/2 + 2 use only the statement's numbers
            mis: list[Misconception] = []
            if m.slices is not None and m.rings is not None:
                mis = [Misconception("vertices-formula", _f(m.slices * m.rings))]
                title = ("Eckpunkte der UV-Kugel", "vertices of the UV sphere")
            else:
                title = ("Eckpunkte (Euler: V = T/2 + 2)", "vertices (Euler: V = T/2 + 2)")
            out.append(_step("V", *title, v, v, mis))
            v_own = _own(given, "V", v)
            earlier.append("V")
        else:
            v_own = v
        m_own = _Mesh(t_own, v_own, m.shared, _pixels(m, t_own), m.per_triangle, m.slices, m.rings)
        flat, gouraud, phong = _counts(m_own)
        kf, kg, kp = _counts(m)
        mis = _misconceptions(m_own)

        def at(k: int) -> list[Misconception]:
            """The mistakes that change component k, as one value."""
            right = (flat, gouraud, phong)
            return [
                Misconception(x.code, (x.values[k],))
                for x in mis
                if x.values[k] != right[k]
                and all(x.values[i] == right[i] for i in range(3) if i != k)
            ]

        after = tuple(earlier)
        out.append(_step("flat", "Flat Shading", "flat shading", flat, kf, at(0), after))
        out.append(_step("gouraud", "Gouraud-Shading", "Gouraud shading", gouraud, kg, at(1),
                         after))  # fmt: skip
        out.append(_step("phong", "Phong-Shading", "Phong shading", phong, kp, at(2), after))
        exp = Expected(values=_f(flat, gouraud, phong), labels=LABELS,
                       tolerance=Tolerance.absolute(0), integer=True)  # fmt: skip
        title = ("Ergebnis: Flat, Gouraud, Phong", "result: flat, Gouraud, Phong")
        out.append(kit.whole_step("answer", title, exp, _f(kf, kg, kp), mis, after))
        return tuple(out)

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        """All zeros, and the statement's numbers copied in order when there are three
        (never the key itself: a sheet may give its answer away, grading cannot tell)."""
        out = super().null_answers(params)
        copied = _f(*_inputs(params))
        if len(copied) == len(LABELS) and copied != _f(*_answer(_mesh(params))):
            out.append(Misconception(kb.COPIED_INPUT, copied))
        return out

    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        m = _mesh(params)
        if "mesh" in params:
            what = tr(
                lang,
                de=f"Ein Dreiecksnetz aus {_n(m.triangles, lang)} Dreiecken mit "
                f"{_n(m.vertices, lang)} verschiedenen Eckpunkten",
                en=f"A triangle mesh of {_n(m.triangles, lang)} triangles with "
                f"{_n(m.vertices, lang)} distinct vertices",
            )
        elif "sphere_triangles" in params:
            what = tr(
                lang,
                de=f"Eine geschlossene, triangulierte Kugel aus {_n(m.triangles, lang)} "
                "Dreiecken (wie die Kugeln der Folien)",
                en=f"A closed triangulated sphere of {_n(m.triangles, lang)} triangles (like "
                "the slides' spheres)",
            )
        else:
            what = tr(
                lang,
                de=f"Eine UV-Kugel mit s = {m.slices} Segmenten (Längengraden) und "
                f"r = {m.rings} Ringen (Breitenbändern)",
                en=f"A UV sphere with s = {m.slices} slices (longitudes) and r = {m.rings} rings "
                "(latitude bands)",
            )
        storage = (
            tr(
                lang,
                de="Die Dreiecke teilen sich ihre Eckpunkte (indiziertes Netz).",
                en="The triangles share their vertices (an indexed mesh).",
            )
            if m.shared
            else tr(
                lang,
                de="Jedes Dreieck speichert seine drei Eckpunkte selbst (kein Teilen).",
                en="Every triangle stores its own three vertices (nothing is shared).",
            )
        )
        if m.per_triangle is not None:
            fragments = tr(
                lang,
                de=f"Beim Rastern erzeugt jedes Dreieck im Mittel {_n(m.per_triangle, lang)} "
                "Fragmente.",
                en=f"Rasterization produces {_n(m.per_triangle, lang)} fragments per triangle "
                "on average.",
            )
        else:
            fragments = tr(
                lang,
                de=f"Beim Rastern entstehen insgesamt {_n(m.pixels, lang)} Fragmente (alle "
                "Dreiecke zusammen).",
                en=f"Rasterization produces {_n(m.pixels, lang)} fragments in total (all "
                "triangles together).",
            )
        text = tr(
            lang,
            de=f"{what} wird gezeichnet. {storage} {fragments} Wie oft wird das "
            "Beleuchtungsmodell für das ganze Netz beim Flat Shading, beim Gouraud-Shading und "
            "beim Phong-Shading ausgewertet? Zählen Sie bei Phong-Shading jedes Fragment, das "
            "beim Rastern entsteht.",
            en=f"{what} is drawn. {storage} {fragments} How often is the lighting model "
            "evaluated for the whole mesh with flat shading, with Gouraud shading and with "
            "Phong shading? For Phong shading, count every fragment that rasterization "
            "produces.",
        )
        exact_words = Tolerance.absolute(0).describe(lang)
        fmt = tr(
            lang,
            de="Antwort: drei ganze Zahlen Flat Gouraud Phong, durch Leerzeichen getrennt, "
            f"{exact_words}, z. B. 7 8 9",
            en="Answer: three whole numbers flat Gouraud Phong, separated by spaces, "
            f"{exact_words}, e.g. 7 8 9",
        )
        return kb.Statement(text=text, answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        m = _mesh(params)
        flat, gouraud, phong = _answer(m)
        steps: list[Step] = []
        if m.slices is not None and m.rings is not None:
            s, r = m.slices, m.rings
            steps.append(
                Step(
                    title=tr(lang, de="Dreiecke der UV-Kugel", en="triangles of the UV sphere"),
                    formula="T = 2·s·(r − 1)",
                    formula_tex=r"T = 2\,s\,(r-1)",
                    substitution=f"T = 2·{s}·({r} − 1) = 2·{s}·{r - 1}",
                    exact=str(m.triangles),
                    note=tr(
                        lang,
                        de="Die zwei Polkappen sind Dreiecksfächer (s Dreiecke je Pol), jedes "
                        "der r − 2 übrigen Bänder hat s Vierecke aus je zwei Dreiecken.",
                        en="The two polar caps are triangle fans (s triangles per pole); each of "
                        "the other r − 2 bands has s quads of two triangles.",
                    ),
                )
            )
            steps.append(
                Step(
                    title=tr(lang, de="Eckpunkte der UV-Kugel", en="vertices of the UV sphere"),
                    formula="V = s·(r − 1) + 2",
                    formula_tex=r"V = s\,(r-1) + 2",
                    substitution=f"V = {s}·({r} − 1) + 2 = {s}·{r - 1} + 2",
                    exact=str(m.vertices),
                    note=tr(
                        lang,
                        de="r − 1 Breitenkreise mit je s Punkten, dazu die zwei Pole.",
                        en="r − 1 circles of latitude with s points each, plus the two poles.",
                    ),
                )
            )
        elif "sphere_triangles" in params:
            t = m.triangles
            steps.append(
                Step(
                    title=tr(
                        lang,
                        de="Eckpunkte einer geschlossenen Dreieckskugel (Euler)",
                        en="vertices of a closed triangulated sphere (Euler)",
                    ),
                    formula="V − E + T = 2, E = 3T/2 ⇒ V = T/2 + 2",
                    formula_tex=r"V - E + T = 2,\ E = \tfrac32 T \Rightarrow V = \tfrac12 T + 2",
                    substitution=f"V = {t}/2 + 2 = {t // 2} + 2",
                    exact=str(m.vertices),
                    note=tr(
                        lang,
                        de="Jede Kante gehört zu genau zwei Dreiecken (E = 3T/2); das gilt für "
                        "jede geschlossene, triangulierte Kugel, wie auch immer sie gebaut ist.",
                        en="Every edge belongs to exactly two triangles (E = 3T/2); this holds "
                        "for any closed triangulated sphere, however it is built.",
                    ),
                )
            )
        steps.append(
            Step(
                title=tr(lang, de="Flat Shading", en="flat shading"),
                formula=tr(
                    lang, de="eine Auswertung pro Dreieck", en="one evaluation per triangle"
                ),
                substitution=f"T = {m.triangles}",
                exact=str(flat),
            )
        )
        if m.shared:
            steps.append(
                Step(
                    title=tr(lang, de="Gouraud-Shading", en="Gouraud shading"),
                    formula=tr(
                        lang,
                        de="eine Auswertung pro (geteiltem) Eckpunkt",
                        en="one evaluation per (shared) vertex",
                    ),
                    substitution=f"V = {m.vertices}",
                    exact=str(gouraud),
                    note=tr(
                        lang,
                        de=f"Nicht 3·T = {3 * m.triangles}: Ein geteilter Eckpunkt wird nur "
                        "einmal beleuchtet.",
                        en=f"Not 3·T = {3 * m.triangles}: a shared vertex is lit only once.",
                    ),
                )
            )
        else:
            steps.append(
                Step(
                    title=tr(lang, de="Gouraud-Shading", en="Gouraud shading"),
                    formula=tr(
                        lang,
                        de="drei Auswertungen pro Dreieck (nichts wird geteilt)",
                        en="three evaluations per triangle (nothing is shared)",
                    ),
                    substitution=f"3·T = 3·{m.triangles}",
                    exact=str(gouraud),
                )
            )
        if m.per_triangle is not None:
            phong_sub = f"P = f·T = {m.per_triangle}·{m.triangles}"
        else:
            phong_sub = tr(
                lang, de=f"{_n(m.pixels, lang)} Fragmente", en=f"{_n(m.pixels, lang)} fragments"
            )
        steps.append(
            Step(
                title=tr(lang, de="Phong-Shading", en="Phong shading"),
                formula=tr(
                    lang,
                    de="eine Auswertung pro Fragment (die Normalen werden interpoliert)",
                    en="one evaluation per fragment (the normals are interpolated)",
                ),
                substitution=phong_sub,
                exact=str(phong),
            )
        )
        answer = f"{flat} {gouraud} {phong}"
        return Solution(steps=tuple(steps), answer_exact=answer, answer_decimal=answer)


KIND = MeshCountKind(
    name="mesh-count",
    title_de="Auswertungen des Beleuchtungsmodells für ein Dreiecksnetz",
    title_en="Lighting evaluations for a triangle mesh",
    messages={
        "gouraud-once": (
            "Gouraud-Shading wertet nicht einmal pro Dreieck aus, sondern an den Eckpunkten.",
            "Gouraud shading does not evaluate once per triangle but at the vertices.",
        ),
        "gouraud-three-per-triangle": (
            "Die Dreiecke teilen sich ihre Eckpunkte: Jeder Eckpunkt wird nur einmal beleuchtet, "
            "nicht einmal für jedes Dreieck, zu dem er gehört.",
            "The triangles share their vertices: each vertex is lit once, not once for every "
            "triangle it belongs to.",
        ),
        "gouraud-shared-assumed": (
            "Hier teilen sich die Dreiecke keine Eckpunkte: Jedes Dreieck beleuchtet seine drei "
            "eigenen Ecken.",
            "Here the triangles share no vertices: every triangle lights its own three corners.",
        ),
        "phong-per-vertex": (
            "Phong-Shading interpoliert die Normalen und wertet für jedes Fragment aus, nicht an "
            "den Eckpunkten.",
            "Phong shading interpolates the normals and evaluates for every fragment, not at the "
            "vertices.",
        ),
        "phong-three": (
            "Phong-Shading wertet nicht dreimal pro Dreieck aus, sondern für jedes Fragment.",
            "Phong shading does not evaluate three times per triangle but for every fragment.",
        ),
        "phong-once": (
            "Phong-Shading heißt nicht, das Phong-Modell einmal pro Dreieck auszuwerten: Es wird "
            "für jedes Fragment ausgewertet.",
            "Phong shading does not mean evaluating the Phong model once per triangle: it runs "
            "for every fragment.",
        ),
        "fragments-per-triangle": (
            "Die Fragmentzahl je Dreieck ist ein Mittelwert: für das ganze Netz zählen die "
            "Fragmente aller Dreiecke zusammen.",
            "The fragments per triangle are an average: for the whole mesh the fragments of all "
            "triangles count together.",
        ),
        "flat-per-vertex": (
            "Flat Shading wertet einmal pro Dreieck aus, nicht an jeder Ecke: Das ganze Dreieck "
            "erhält eine Farbe.",
            "Flat shading evaluates once per triangle, not at every corner: the whole triangle "
            "gets one colour.",
        ),
        "swapped-gouraud-flat": (
            "Flat und Gouraud sind vertauscht: Flat Shading wertet einmal pro Dreieck aus, "
            "Gouraud-Shading an den Eckpunkten.",
            "Flat and Gouraud are swapped: flat shading evaluates once per triangle, Gouraud "
            "shading at the vertices.",
        ),
        "phong-fragments-per-vertex": (
            "Die Fragmente gehören zu den Dreiecken, nicht zu den Eckpunkten: Phong-Shading "
            "wertet für jedes Fragment jedes Dreiecks aus.",
            "The fragments belong to the triangles, not to the vertices: Phong shading "
            "evaluates for every fragment of every triangle.",
        ),
        "vertices-poles-forgotten": (
            "Zu den r − 1 Breitenkreisen mit je s Punkten kommen die zwei Pole als eigene "
            "Eckpunkte hinzu.",
            "The two poles are vertices of their own, besides the r − 1 circles of latitude "
            "with s points each.",
        ),
        "vertices-poles-per-slice": (
            "Jeder Pol ist ein einziger Eckpunkt, den alle s Dreiecke seiner Kappe teilen; er "
            "zählt nicht einmal pro Längenkreis.",
            "Each pole is a single vertex shared by all s triangles of its cap; it does not "
            "count once per slice.",
        ),
        "triangles-caps-as-quads": (
            "Die zwei Polkappen bestehen aus je s Dreiecken (Fächer), nicht aus Vierecken: Eine "
            "UV-Kugel hat 2·s·(r − 1) Dreiecke.",
            "The two polar caps are fans of s triangles each, not quads: a UV sphere has "
            "2·s·(r − 1) triangles.",
        ),
        "triangles-as-quads": (
            "Jedes Viereck zwischen zwei Breitenkreisen besteht aus zwei Dreiecken; gezählt "
            "werden Dreiecke, nicht Vierecke.",
            "Every quad between two circles of latitude is two triangles; count triangles, not "
            "quads.",
        ),
        "vertices-formula": (
            "Eine UV-Kugel hat r − 1 Breitenkreise mit je s Punkten und zusätzlich die zwei Pole, "
            "nicht s·r Eckpunkte.",
            "A UV sphere has r − 1 circles of latitude with s points each plus the two poles, "
            "not s·r vertices.",
        ),
    },
)
