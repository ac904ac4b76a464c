"""Exercise kind ``texcoord``: texture coordinates at a point of a triangle (conventions §4).

The slides' exercise: a triangle a, b, c in the image plane carries texture coordinates
uv_a, uv_b, uv_c at its corners; the texture coordinate at a point x is
uv(x) = λ_a·uv_a + λ_b·uv_b + λ_c·uv_c with the barycentric coordinates
λ_a = A(x, b, c)/A(a, b, c), λ_b = A(a, x, c)/A(a, b, c), λ_c = A(a, b, x)/A(a, b, c)
(A the signed area). The shipped exercise: triangle a = (1,1), b = (5,2), c = (2,5) with uv
(0,0), (1,0), (½,1) and x = (3,3) gives λ = (1/5, 2/5, 2/5) and uv = (3/5, 2/5), and every named
mistake there gives its own answer. Null answers (no credit, :meth:`TexcoordKind.null_answers`):
all zeros, a corner's uv and the point x copied.

Parameters (JSON/TOML form, as :meth:`TexcoordKind.validate` returns them)::

    triangle  = [[0, 0], [4, 0], [0, 4]]   # a, b, c (exact numbers; not collinear)
    uv        = [[0, 0], [1, 0], [0, 1]]   # uv at a, b, c
    point     = [1, 2]                     # x (outside the triangle: extrapolated)
    tolerance = { places = 2 }             # optional (default: 2 decimal places)

The answer is ``u v``: two numbers, exact fractions (``1/4``) or decimals to the stated places.

Steps (:meth:`TexcoordKind.steps`): ``lam``, the barycentric coordinates (λ_a, λ_b, λ_c) of x
(mistake there: the areas not divided by A(a, b, c)); then ``uv`` = Σ λ_k·uv_k, the whole
answer, computed from the student's own λ (follow-through), with the pairing, swapping and
bounding-box mistakes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import DEFAULT_TOLERANCE, Tolerance, format_number, fraction_tex, fraction_text
from cgtutor.errors import DegenerateTriangleError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import Expected, Misconception, Solution, Step, TutorStep, keep_distinct, tr
from cgtutor.kinds.text import num, paren, point_text
from cgtutor.math.texture import texcoord_at

FIELDS = ("triangle", "uv", "point", "tolerance")
#: Largest |coordinate| a sheet may give (keeps pictures and fractions sane).
MAX_COORD = 1000
#: Generated corner and point coordinates lie in 0..GEN_MAX (small integers as on the slides).
GEN_MAX = 6
#: Smallest doubled area |(b−a)×(c−a)| of a generated triangle.
GEN_MIN_DOUBLE_AREA = 8
#: Generated texture coordinates: each component from this set (0, ½, 1).
GEN_UV_VALUES = (Fraction(0), Fraction(1, 2), Fraction(1))
#: Generated answers have denominators from this set ("simple fractions").
GEN_DENOMINATORS = frozenset({1, 2, 3, 4, 5, 6, 8})
#: Places of the decimal values shown in worked solutions (non-terminating fractions).
DECIMAL_PLACES = 4
#: Entries of the per-parameters caches of the answer key and the mistakes.
#: Bounded rejection sampling.
MAX_TRIES = 200

Pair = tuple[Fraction, Fraction]

# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------

if TYPE_CHECKING:
    import random

    from cgtutor.kinds.glcheck import GLComparison


def tolerance_of(params: Mapping[str, Any], default: Tolerance = DEFAULT_TOLERANCE) -> Tolerance:
    return schema.tolerance_of(params, default)


def decimal_text(x: Fraction, lang: str) -> str:
    """A terminating decimal in full, anything else rounded to DECIMAL_PLACES places."""
    t = num(x, lang)
    return format_number(x, DECIMAL_PLACES, lang) if "/" in t else t


def _quotient_part(x: Fraction) -> str:
    """A fraction as a dividend or divisor: ``(3/2)`` in parentheses, whole numbers bare."""
    t = fraction_text(x)
    return f"({t})" if "/" in t or x < 0 else t


def _pairs(
    value: Any, n: int, *, exercise: str | None, field: str, limit: int = MAX_COORD
) -> tuple[Pair, ...]:
    de = f"erwartet wird eine Liste aus {n} Paaren [x, y]"
    return tuple(schema.pairs(value, n, limit, exercise=exercise, field=field,
                              what=f"a list of {n} pairs [x, y]", what_de=de))  # fmt: skip


# --------------------------------------------------------------------------------------------
# the mathematics
# --------------------------------------------------------------------------------------------


def _read(params: Mapping[str, Any]) -> tuple[tuple[Pair, ...], tuple[Pair, ...], Pair]:
    tri = tuple((schema.exact(p[0]), schema.exact(p[1])) for p in params["triangle"])
    uv = tuple((schema.exact(p[0]), schema.exact(p[1])) for p in params["uv"])
    x = (schema.exact(params["point"][0]), schema.exact(params["point"][1]))
    return tri, uv, x


def signed_area(p: Pair, q: Pair, r: Pair) -> Fraction:
    """A(p, q, r) = ½·((q − p) × (r − p)): positive when p, q, r run counter-clockwise."""
    return ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])) / 2


def _strictly_inside_int(tri: Sequence[tuple[int, int]], x: tuple[int, int]) -> bool:
    """Integer test (generator): x strictly inside the counter-clockwise triangle."""

    def edge(p: tuple[int, int], q: tuple[int, int]) -> int:
        return (q[0] - p[0]) * (x[1] - p[1]) - (q[1] - p[1]) * (x[0] - p[0])

    a, b, c = tri
    return edge(a, b) > 0 and edge(b, c) > 0 and edge(c, a) > 0


def _areas(tri: Sequence[Pair], x: Pair) -> tuple[Fraction, Fraction, Fraction, Fraction]:
    a, b, c = tri
    return signed_area(a, b, c), signed_area(x, b, c), signed_area(a, x, c), signed_area(a, b, x)


def _combine(weights: Sequence[Fraction], uv: Sequence[Pair]) -> tuple[Fraction, Fraction]:
    u = sum((w * t[0] for w, t in zip(weights, uv, strict=True)), Fraction(0))
    v = sum((w * t[1] for w, t in zip(weights, uv, strict=True)), Fraction(0))
    return u, v


def _solve(params: Mapping[str, Any]) -> tuple[tuple[Fraction, ...], tuple[Fraction, Fraction]]:
    tri, uv, x = _read(params)
    res = texcoord_at(tri[0], tri[1], tri[2], uv[0], uv[1], uv[2], x)
    lam = tuple(Fraction(w) for w in res.weights)
    return lam, (Fraction(res.uv[0]), Fraction(res.uv[1]))


def _raw_misconceptions(
    params: Mapping[str, Any], lam_own: Sequence[Fraction] | None = None
) -> list[Misconception]:
    """Every mistake's answer, computed by making the mistake (may coincide with the key);
    with ``lam_own`` (a student's own λ) the mistakes made after λ start from it."""
    tri, uv, x = _read(params)
    lam, (u, v) = _solve(params)
    if lam_own is not None:
        lam = tuple(lam_own)
        u, v = _combine(lam, uv)
    tol = tolerance_of(params)
    out: list[Misconception] = []
    # weights-wrong-vertices: λ_a, λ_b, λ_c paired with the corners rotated by one (λ_a with
    # b, ...); if that rotation happens to give the key, the other rotation.
    for shift in (1, 2):
        rot = [uv[(k + shift) % 3] for k in range(3)]
        cand = _combine(lam, rot)
        if not (tol.accepts_number(cand[0], u) and tol.accepts_number(cand[1], v)):
            break
    out.append(Misconception("weights-wrong-vertices", cand))
    out.append(Misconception("uv-swapped", (v, u)))
    _, A_a, A_b, A_c = _areas(tri, x)
    out.append(Misconception("unnormalised-weights", _combine((A_a, A_b, A_c), uv)))
    xs = [p[0] for p in tri]
    ys = [p[1] for p in tri]
    w, h = max(xs) - min(xs), max(ys) - min(ys)
    out.append(Misconception("cartesian-as-uv", ((x[0] - min(xs)) / w, (x[1] - min(ys)) / h)))
    return out


def _finer_misconceptions(
    params: Mapping[str, Any], lam_own: Sequence[Fraction] | None = None
) -> list[Misconception]:
    """The mistakes named after :func:`_raw_misconceptions` (:func:`add_distinct` keeps those
    whose answer no earlier mistake, null answer or the key gives): the other pairings of
    weights and corners, the doubled areas as weights, the corners' mean, a term left out,
    weights over twice the area."""
    tri, uv, x = _read(params)
    lam = tuple(lam_own) if lam_own is not None else _solve(params)[0]
    _, A_a, A_b, A_c = _areas(tri, x)
    whole = signed_area(*tri)
    out = [
        Misconception("weights-wrong-vertices", _combine(lam, [uv[p] for p in perm]))
        for perm in ((1, 2, 0), (2, 0, 1), (0, 2, 1), (1, 0, 2), (2, 1, 0))
    ]
    out.append(Misconception("unnormalised-weights", _combine((2 * A_a, 2 * A_b, 2 * A_c), uv)))
    third = Fraction(1, 3)
    out.append(Misconception("uv-averaged", _combine((third, third, third), uv)))
    out.append(Misconception("weight-left-out", _combine(lam[:2], uv[:2])))
    halves = (
        tuple(a / (2 * whole) for a in (A_a, A_b, A_c))
        if lam_own is None
        else (tuple(w / 2 for w in lam))
    )
    out.append(Misconception("weights-halved", _combine(halves, uv)))
    return out


def _all_misconceptions(
    exp: Expected, params: Mapping[str, Any], lam_own: Sequence[Fraction] | None = None
) -> list[Misconception]:
    named = keep_distinct(exp, _raw_misconceptions(params, lam_own))
    return kb.add_distinct(exp, named, _finer_misconceptions(params, lam_own))


# --------------------------------------------------------------------------------------------
# the kind
# --------------------------------------------------------------------------------------------


class TexcoordKind(kb.Kind):
    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    def generate(self, rng: random.Random) -> dict[str, Any]:
        for _ in range(MAX_TRIES):
            tri = [(rng.randint(0, GEN_MAX), rng.randint(0, GEN_MAX)) for _ in range(3)]
            (ax, ay), (bx, by), (cx, cy) = tri
            two_a = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)  # 2·A(a, b, c), in integers
            if two_a < GEN_MIN_DOUBLE_AREA:  # counter-clockwise and not too small
                continue
            if rng.randint(0, 2) == 0:
                uvs = [
                    (Fraction(0), Fraction(0)),
                    (Fraction(1), Fraction(0)),
                    (Fraction(0), Fraction(1)),
                ]
                rng.shuffle(uvs)
            else:
                uvs = [(rng.choice(GEN_UV_VALUES), rng.choice(GEN_UV_VALUES)) for _ in range(3)]
            if signed_area(*uvs) == 0:
                continue
            inside = [
                (px, py)
                for px in range(GEN_MAX + 1)
                for py in range(GEN_MAX + 1)
                if _strictly_inside_int(tri, (px, py))
            ]
            if not inside:
                continue
            x = rng.choice(inside)
            params = {
                "triangle": [list(p) for p in tri],
                "uv": [[schema.to_json_number(q) for q in p] for p in uvs],
                "point": list(x),
            }
            lam, uv = _solve(params)
            if any(q.denominator not in GEN_DENOMINATORS for q in (*lam, *uv)):
                continue
            exp = self.expected(params)
            nulls = self.null_answers(params)
            if not kb.distinct_misconceptions(exp, _raw_misconceptions(params), nulls):
                continue
            if any(z.values[i] == exp.values[i] for z in nulls for i in range(2)):
                continue  # no null answer gets u or v right: each earns its credit
            return params
        # Fallback (never reached in practice): the shipped exercise.
        return {
            "triangle": [[1, 1], [5, 2], [2, 5]],
            "uv": [[0, 0], [1, 0], ["0.5", 1]],
            "point": [3, 3],
        }

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        schema.no_unknown(params, FIELDS, exercise=exercise)
        tri = _pairs(
            schema.require(params, "triangle", exercise=exercise),
            3,
            exercise=exercise,
            field="triangle",
        )
        uv = _pairs(
            schema.require(params, "uv", exercise=exercise), 3, exercise=exercise, field="uv"
        )
        x = schema.vector(
            schema.require(params, "point", exercise=exercise), 2, exercise=exercise, field="point"
        )
        schema.bounded(x, MAX_COORD, "coordinates", "Koordinaten", exercise=exercise, field="point")
        if signed_area(*tri) == 0:
            raise SheetError(
                "the triangle is degenerate (its corners are collinear), so it has no "
                "barycentric coordinates",
                exercise=exercise,
                field="triangle",
                message_de="das Dreieck ist entartet (seine Eckpunkte liegen auf einer Geraden) "
                "und hat daher keine baryzentrischen Koordinaten",
            )
        out: dict[str, Any] = {
            "triangle": [[schema.to_json_number(c) for c in p] for p in tri],
            "uv": [[schema.to_json_number(c) for c in p] for p in uv],
            "point": [schema.to_json_number(c) for c in x],
        }
        if params.get("tolerance") is not None:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=exercise)
        try:
            _solve(out)
        except DegenerateTriangleError as e:  # pragma: no cover - caught above
            raise SheetError(
                str(e), exercise=exercise, field="triangle", message_de=e.message_de
            ) from None
        return out

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        """The key and the distinct mistakes (memoised by :meth:`Kind.solve`)."""
        exp = self.compute_key(params)
        return exp, tuple(_all_misconceptions(exp, params))

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (:func:`_finer_misconceptions`) may coincide with them."""
        return keep_distinct(self.expected(params), _raw_misconceptions(params))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        _, uv = _solve(params)
        return Expected(values=uv, labels=("u", "v"), tolerance=tolerance_of(params))

    def steps(
        self, params: Mapping[str, Any], given: kb.Given | None = None
    ) -> tuple[TutorStep, ...]:
        """``lam`` (λ_a, λ_b, λ_c), then ``uv`` = Σ λ_k·uv_k from the student's own λ."""
        tri, uv, x = _read(params)
        lam, key_uv = _solve(params)
        tol = tolerance_of(params)
        _, A_a, A_b, A_c = _areas(tri, x)
        e_lam = Expected(values=lam, labels=("λ_a", "λ_b", "λ_c"), tolerance=tol)
        unnorm = [Misconception("unnormalised-weights", (A_a, A_b, A_c))]
        own = (given or {}).get("lam")
        lam_own = tuple(Fraction(w) for w in own) if own is not None and len(own) == 3 else lam
        e_uv = Expected(values=_combine(lam_own, uv), labels=("u", "v"), tolerance=tol)
        wrong = _all_misconceptions(e_uv, params, lam_own)
        t_lam = ("Baryzentrische Koordinaten λ_a, λ_b, λ_c von x",
                 "barycentric coordinates λ_a, λ_b, λ_c of x")  # fmt: skip
        t_uv = ("Texturkoordinaten (u, v) = Σ λ_k·uv_k", "texture coordinates (u, v) = Σ λ_k·uv_k")
        return (
            kit.whole_step("lam", t_lam, e_lam, lam, unnorm),
            kit.whole_step("uv", t_uv, e_uv, key_uv, wrong, after=("lam",)),
        )

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        """All zeros, each corner's uv and the point x, copied from the statement."""
        tri, uv, x = _read(params)
        out = super().null_answers(params)
        seen = {m.values for m in out}
        for pair in (*uv, x):
            if pair not in seen:
                seen.add(pair)
                out.append(Misconception(kb.COPIED_INPUT, pair))
        return out

    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        tri, uv, x = _read(params)
        lam, _ = _solve(params)
        names = ("a", "b", "c")
        corners = ", ".join(f"{n} = {point_text(p, lang)}" for n, p in zip(names, tri, strict=True))
        uvs = ", ".join(f"uv_{n} = {point_text(p, lang)}" for n, p in zip(names, uv, strict=True))
        text = tr(
            lang,
            de=f"Gegeben ist das Dreieck {corners} in der Bildebene mit den Texturkoordinaten "
            f"{uvs}. Berechnen Sie mit baryzentrischen Koordinaten die Texturkoordinaten "
            f"(u, v) im Punkt x = {point_text(x, lang)}.",
            en=f"The triangle {corners} in the image plane has the texture coordinates {uvs}. "
            f"Use barycentric coordinates to compute the texture coordinates (u, v) at the "
            f"point x = {point_text(x, lang)}.",
        )
        if any(w < 0 for w in lam):
            text += " " + tr(
                lang,
                de="Der Punkt liegt außerhalb des Dreiecks: Die Texturkoordinaten werden "
                "extrapoliert (ein baryzentrisches Gewicht ist negativ).",
                en="The point lies outside the triangle: the texture coordinates are "
                "extrapolated (one barycentric weight is negative).",
            )
        table = kb.Figure(
            "table",
            {
                "header": [tr(lang, de="Punkt", en="point"), "x", "y", "u", "v"],
                "rows": [
                    [n, num(p[0], lang), num(p[1], lang), num(q[0], lang), num(q[1], lang)]
                    for n, p, q in zip(names, tri, uv, strict=True)
                ]
                + [["x", num(x[0], lang), num(x[1], lang), "?", "?"]],
            },
            caption=tr(
                lang, de="Dreieck und Texturkoordinaten", en="Triangle and texture coordinates"
            ),
        )
        tol = tolerance_of(params)
        example = tr(lang, de="z. B. 1/3 0,75", en="e.g. 1/3 0.75")
        fmt = tr(
            lang,
            de=f"Antwort: zwei Zahlen u v, exakt (als Bruch) oder {tol.describe('de')}, {example}",
            en=f"Answer: two numbers u v, exact (as fractions) or {tol.describe('en')}, {example}",
        )
        return kb.Statement(text=text, figures=(table,), answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        tri, uv, x = _read(params)
        a, b, c = tri
        lam, (u, v) = _solve(params)
        A, A_a, A_b, A_c = _areas(tri, x)
        n = lambda q: paren(q, lang)  # noqa: E731

        def area_sub(p: Pair, q: Pair, r: Pair) -> str:
            return (
                f"½·(({n(q[0])} − {n(p[0])})·({n(r[1])} − {n(p[1])}) − "
                f"({n(q[1])} − {n(p[1])})·({n(r[0])} − {n(p[0])}))"
            )

        def dec(q: Fraction) -> str:
            return decimal_text(q, lang)

        steps = [
            Step(
                title=tr(
                    lang,
                    de="Fläche des Dreiecks (vorzeichenbehaftet)",
                    en="Signed area of the triangle",
                ),
                formula="A(a, b, c) = ½·((b_x − a_x)·(c_y − a_y) − (b_y − a_y)·(c_x − a_x))",
                formula_tex=r"A(a,b,c)=\tfrac12\big((b_x-a_x)(c_y-a_y)-(b_y-a_y)(c_x-a_x)\big)",
                substitution=area_sub(a, b, c),
                exact=fraction_text(A),
                decimal=dec(A),
                note=tr(
                    lang,
                    de="Positiv, weil a, b, c gegen den Uhrzeigersinn laufen."
                    if A > 0
                    else "Negativ, weil a, b, c im Uhrzeigersinn laufen; die Gewichte bleiben "
                    "gleich, da alle Teilflächen dasselbe Vorzeichen bekommen.",
                    en="Positive since a, b, c run counter-clockwise."
                    if A > 0
                    else "Negative since a, b, c run clockwise; the weights do not change, "
                    "as every partial area gets the same sign.",
                ),
            )
        ]
        for name, part, (p, q, r), w in (
            ("a", A_a, (x, b, c), lam[0]),
            ("b", A_b, (a, x, c), lam[1]),
            ("c", A_c, (a, b, x), lam[2]),
        ):
            args = {"a": "x, b, c", "b": "a, x, c", "c": "a, b, x"}[name]
            steps.append(
                Step(
                    title=f"λ_{name} = A({args}) / A(a, b, c)",
                    formula=f"A({args}) = ½·((q_x − p_x)·(r_y − p_y) − (q_y − p_y)·(r_x − p_x))"
                    f" {tr(lang, de='mit', en='with')} (p, q, r) = ({args})",
                    formula_tex=rf"\lambda_{name}=\frac{{A({args})}}{{A(a,b,c)}}",
                    substitution=f"A({args}) = {area_sub(p, q, r)} = {fraction_text(part)}; "
                    f"λ_{name} = {_quotient_part(part)} / {_quotient_part(A)}",
                    exact=fraction_text(w),
                    decimal=dec(w),
                    note=tr(
                        lang,
                        de="Negativ: x liegt jenseits der Kante gegenüber von "
                        f"{name} (Extrapolation).",
                        en=f"Negative: x lies beyond the edge opposite {name} (extrapolation).",
                    )
                    if w < 0
                    else "",
                )
            )
        steps.append(
            Step(
                title=tr(lang, de="Kontrolle", en="Check"),
                formula="λ_a + λ_b + λ_c = 1",
                substitution=" + ".join(fraction_text(x) for x in lam),
                exact=fraction_text(sum(lam, Fraction(0))),
            )
        )
        for comp, idx, val in (("u", 0, u), ("v", 1, v)):
            steps.append(
                Step(
                    title=tr(lang, de=f"Texturkoordinate {comp}", en=f"Texture coordinate {comp}"),
                    formula=f"{comp} = λ_a·{comp}_a + λ_b·{comp}_b + λ_c·{comp}_c",
                    formula_tex=rf"{comp}=\lambda_a {comp}_a+\lambda_b {comp}_b+\lambda_c {comp}_c",
                    substitution=" + ".join(
                        f"{fraction_text(w)}·{n(t[idx])}" for w, t in zip(lam, uv, strict=True)
                    ),
                    exact=fraction_text(val),
                    decimal=dec(val),
                )
            )
        exp = self.expected(params)
        return Solution(
            steps=tuple(steps),
            answer_exact=f"{fraction_text(u)}{tr(lang, de='; ', en=' ')}{fraction_text(v)}",
            answer_decimal=exp.text_for(exp.values, lang),
            answer_tex=rf"(u, v) = \left({fraction_tex(u)}, {fraction_tex(v)}\right)",
        )


KIND = TexcoordKind(
    name="texcoord",
    title_de="Texturkoordinaten im Dreieck",
    title_en="Texture coordinates in a triangle",
    messages={
        "weights-wrong-vertices": (
            "Die Gewichte gehören zu den falschen Ecken: λ_a ist die Fläche des Teildreiecks "
            "gegenüber von a (mit x statt a) und multipliziert uv_a.",
            "The weights belong to the wrong corners: λ_a is the area of the sub-triangle "
            "opposite a (x in place of a) and multiplies uv_a.",
        ),
        "uv-swapped": (
            "u und v sind vertauscht: u kommt aus den ersten, v aus den zweiten Komponenten "
            "der Texturkoordinaten.",
            "u and v are swapped: u comes from the first components of the texture "
            "coordinates, v from the second.",
        ),
        "unnormalised-weights": (
            "Die Teilflächen wurden nicht durch die Gesamtfläche A(a, b, c) geteilt: Die "
            "Gewichte müssen zusammen 1 ergeben.",
            "The partial areas were not divided by the total area A(a, b, c): the weights "
            "must add up to 1.",
        ),
        "cartesian-as-uv": (
            "Die Bildkoordinaten von x wurden nur auf das umschließende Rechteck des Dreiecks "
            "normiert; die Texturkoordinaten ergeben sich aber aus den baryzentrischen "
            "Gewichten und den uv-Werten der Ecken.",
            "The image coordinates of x were only normalised to the triangle's bounding box; "
            "the texture coordinates come from the barycentric weights and the corners' uv.",
        ),
        "uv-averaged": (
            "Das ist der Mittelwert der drei uv-Werte der Ecken (der Schwerpunkt): Die Lage "
            "von x geht so nicht ein. Gewichten Sie jede Ecke mit ihrer baryzentrischen "
            "Koordinate λ_a, λ_b, λ_c.",
            "This is the mean of the three corners' uv (the centroid's): where x lies does "
            "not enter. Weight each corner by its barycentric coordinate λ_a, λ_b, λ_c.",
        ),
        "weight-left-out": (
            "In der Summe fehlt ein Term: uv(x) = λ_a·uv_a + λ_b·uv_b + λ_c·uv_c hat drei "
            "Summanden, auch wenn ein Gewicht klein ist.",
            "A term is missing from the sum: uv(x) = λ_a·uv_a + λ_b·uv_b + λ_c·uv_c has three "
            "terms, even where a weight is small.",
        ),
        "weights-halved": (
            "Die Gewichte sind halb so groß, wie sie sein müssen. Rechnen Sie Teilflächen und "
            "Gesamtfläche A(a, b, c) mit demselben Faktor ½ (oder beide ohne); die Gewichte "
            "ergeben zusammen 1.",
            "The weights are half as large as they must be: take the partial areas and the "
            "total area A(a, b, c) with the same factor ½ (or both without); the weights add "
            "up to 1.",
        ),
    },
)


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    import math

    from cgtutor.gl.render import render_texcoords
    from cgtutor.kinds.glcheck import frac
    from cgtutor.math.texture import texcoord_at

    a, b, c = ([frac(x) for x in v] for v in params["triangle"])
    uva, uvb, uvc = ([frac(x) for x in v] for v in params["uv"])
    x = [frac(v) for v in params["point"]]
    res = texcoord_at(a, b, c, uva, uvb, uvc, x, exact=True)
    if not res.inside or res.on_edge:
        out.notes.append(
            tr(
                lang,
                de="Der Punkt liegt nicht im Innern: Der Treiber erzeugt dort kein Fragment.",
                en="The point is not inside: the driver makes no fragment there.",
            )
        )
        return
    # Move the triangle so that x lands on a pixel centre (noperspective interpolation is
    # affine, so a translation does not change the interpolated value).
    lo = [min(v[k] for v in (a, b, c)) for k in (0, 1)]
    shift = [Fraction(1, 2) - (x[k] - math.floor(x[k])) + 2 - math.floor(lo[k]) for k in (0, 1)]
    moved = [[float(v[k] + shift[k]) for k in (0, 1)] for v in (a, b, c)]
    px = [int(math.floor(x[k] + shift[k])) for k in (0, 1)]
    size = [int(math.ceil(max(v[k] for v in (a, b, c)) + shift[k])) + 2 for k in (0, 1)]
    img = render_texcoords(
        moved[0],
        moved[1],
        moved[2],
        [float(v) for v in uva],
        [float(v) for v in uvb],
        [float(v) for v in uvc],
        size[0],
        size[1],
    )
    if not img.mask[px[1], px[0]]:
        out.notes.append("OpenGL made no fragment at x.")
        return
    got = img.uv[px[1], px[0]]
    for name, key, val in (("u", res.uv[0], got[0]), ("v", res.uv[1], got[1])):
        ok = abs(float(key) - float(val)) <= 1e-5 * (1 + abs(float(key)))
        out.rows.append((name, f"{key} ≈ {float(key):.6f}", f"{float(val):.6f}", ok))
    out.notes.append(
        tr(
            lang,
            de="Der Treiber interpoliert in float32: Abweichungen in der 7. Stelle sind "
            "Rundungsfehler.",
            en="The driver interpolates in float32: differences in the 7th digit are rounding.",
        )
    )
