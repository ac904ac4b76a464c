"""What the shading kinds ``gouraud`` and ``phong-shading`` share (docs/conventions.md §7).

Reading and validating a triangle with a pixel inside it and unit vertex normals, the Phong
model for a directional light (:class:`Lighting`, exact through
:mod:`cgtutor.math.interpolation`), small vector helpers for exact and float values, the
selection of misconceptions that keeps exact values exact (:func:`exact_kept`), and how
values are written in worked solutions. No sympy.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any, ClassVar, Self

from cgtutor.answers import Tolerance, format_number, fraction_text
from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import (
    Expected,
    Figure,
    Misconception,
    Number,
    TutorStep,
    keep_distinct,
    memoised,
    tr,
)
from cgtutor.kinds.text import num, point_text
from cgtutor.math import interpolation as ip

Pair = tuple[Fraction, Fraction]

#: Shading answers are irrational in general (a normalised normal): 3 places, as the lighting
#: kinds (docs/conventions.md §1).
DEFAULT_PLACES = 3
DEFAULT_TOLERANCE = Tolerance.places(DEFAULT_PLACES)
#: Largest |coordinate| of a sheet's triangle (the GL picture draws it in a viewport).
MAX_COORD = 256
MAX_COLOR = Fraction(1000)
#: OpenGL's bound of GL_SHININESS; a whole number, so (R·E)^m stays a surd.
MAX_SHININESS = 128
#: Places of intermediate decimals in the worked solutions.
EXPLAIN_PLACES = 4
#: Exact texts longer than this are shown as decimals.
MAX_EXACT_TEXT = 24
CHANNELS = ("R", "G", "B")
NAMES = ("a", "b", "c")


def corner_table(
    tri: Sequence[Sequence[Number]], values: Sequence[Sequence[Number]], lang: str,
    header: tuple[str, str], caption: tuple[str, str],
) -> Figure:  # fmt: skip
    """The statement's table of the triangle's corners a, b, c: x, y and a vector at each
    (a colour, a normal); ``header`` names that column and ``caption`` the table, in German
    and English."""
    rows = [
        [n, num(p[0], lang), num(p[1], lang), point_text(v, lang)]
        for n, p, v in zip(NAMES, tri, values)
    ]
    head = [tr(lang, de="Ecke", en="corner"), "x", "y", tr(lang, de=header[0], en=header[1])]
    return Figure("table", {"header": head, "rows": rows},
                  caption=tr(lang, de=caption[0], en=caption[1]))  # fmt: skip


#: The corner table's column and caption for vertex normals (gouraud's highlight, phong-shading).
NORMALS_TABLE = (
    ("Normale", "normal"),
    ("Ecken und Eckpunktnormalen", "Corners and vertex normals"),
)


def rgb_example(tol: Tolerance, n: int, lang: str) -> str:
    """The example answer of an answer format of ``n`` colour values (0.1 0.25 1.5, …),
    written as ``tol`` asks."""
    return " ".join(
        format_number(v, tol.canonical_places(), lang)
        for v in (Fraction(1, 10), Fraction(1, 4), Fraction(3, 2)) * (n // 3)
    )


#: Two answers "coincide" when every component is within this many tolerance half-widths
#: (as in the lighting kinds: more than 2 keeps a mistake written to the key's precision apart
#: from the key and from every other mistake).
SEPARATION_FACTOR = 3
#: Direction offsets with integer lengths (3, 5, 6, 7, 9), as the lighting kinds use.
NICE_OFFSETS: tuple[tuple[int, int, int], ...] = (
    (3, 0, 4),
    (0, 3, 4),
    (4, 0, 3),
    (0, 4, 3),
    (1, 2, 2),
    (2, 1, 2),
    (2, 2, 1),
    (2, 3, 6),
    (3, 2, 6),
    (6, 2, 3),
    (4, 4, 2),
    (2, 4, 4),
    (0, 0, 5),
    (0, 0, 3),
)
TENTHS = tuple(Fraction(k, 10) for k in range(1, 10))
NO_EXPONENT = "no-exponent"
NO_EXPONENT_MESSAGE = (
    "Der Glanzexponent m wurde vergessen: Der Kosinus wird mit m potenziert.",
    "The shininess exponent m was forgotten: the cosine is raised to the power m.",
)


#: a·b exactly (floats at their exact value): the number core's one dot product
frac_dot = ip.dot


def tenths_rgb(rng: random.Random, *, gray: bool = False, coloured: bool = False) -> tuple:
    """A reflectance with one decimal (``gray``: equal channels; ``coloured``: not all
    equal)."""
    while True:
        if gray:
            v = rng.choice(TENTHS)
            return (v, v, v)
        out = (rng.choice(TENTHS), rng.choice(TENTHS), rng.choice(TENTHS))
        if not coloured or len(set(out)) > 1:
            return out


def well_separated(
    exp: Expected, wrong: Sequence[Misconception], nulls: Sequence[Misconception]
) -> bool:
    """For generators: :func:`~cgtutor.kinds.base.well_separated` with SEPARATION_FACTOR
    half-widths (:func:`coincide`)."""
    return kit.well_separated(exp, wrong, nulls, coincide)


def exact(x: Any) -> Fraction:
    """A number of validated parameters (an int, or a string such as "0.5" or "3/4")."""
    if isinstance(x, int) and not isinstance(x, bool):
        return Fraction(x)
    if isinstance(x, str) and "," not in x:
        try:
            return Fraction(x)
        except ValueError:
            pass
    return schema.exact(x)


def triangle_of(params: Mapping[str, Any]) -> tuple[Pair, Pair, Pair]:
    a, b, c = ((exact(p[0]), exact(p[1])) for p in params["triangle"])
    return a, b, c


def centre_of(params: Mapping[str, Any]) -> Pair:
    i, j = params["pixel"]
    return Fraction(2 * i + 1, 2), Fraction(2 * j + 1, 2)


def vecs(raw: Sequence[Any]) -> list[tuple[Fraction, ...]]:
    return [tuple(exact(c) for c in v) for v in raw]


def tolerance_of(params: Mapping[str, Any]) -> Tolerance:
    return schema.tolerance_of(params, DEFAULT_TOLERANCE)


def nearest(tri: Sequence[Pair], x: Pair) -> int | None:
    d = [(p[0] - x[0]) ** 2 + (p[1] - x[1]) ** 2 for p in tri]
    best = min(d)
    return d.index(best) if d.count(best) == 1 else None


def add(a: Sequence[Number], b: Sequence[Number]) -> tuple[Number, ...]:
    return tuple(x + y for x, y in zip(a, b, strict=True))


def sub(a: Sequence[Number], b: Sequence[Number]) -> tuple[Number, ...]:
    return tuple(x - y for x, y in zip(a, b, strict=True))


def scale(k: Number, a: Sequence[Number]) -> tuple[Number, ...]:
    return tuple(k * x for x in a)


class AtPixel:
    """The pixel centre x in the triangle and its barycentric weights and partial areas:
    where the key of every interpolating kind starts. A kind's ``Solved`` extends it;
    :meth:`of` memoises one per parameter set (on their canonical JSON text: the generator,
    the key, the null answers and the steps all ask for it)."""

    #: Entries of the memo of :meth:`of` (least recently used out first).
    CACHE = 1024
    _memo: ClassVar[dict[str, Any]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._memo = {}  # one memo per kind

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.tri = triangle_of(params)
        self.x = centre_of(params)
        self.lam = ip.barycentric(self.tri[0], self.tri[1], self.tri[2], self.x)
        self.areas = ip.partial_areas(self.tri[0], self.tri[1], self.tri[2], self.x)

    @classmethod
    def of(cls, params: Mapping[str, Any]) -> Self:
        solved: Self = memoised(cls._memo, params, cls, cls.CACHE)
        return solved


class Lighting:
    """The Phong model of docs/conventions.md §1 without the ambient term, for a
    directional light l and observer direction e (the same at every point of the triangle):
    r_d ⊙ L · max(N·L, 0) + r_s ⊙ L · max(R·E, 0)^m, no highlight for N·L ≤ 0 (OpenGL)."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.normals = vecs(params["normals"])
        self.l = tuple(exact(c) for c in params["light"])
        eye = params.get("observer")
        self.e = tuple(exact(c) for c in eye) if eye is not None else None
        refl = params["reflectance"]
        zero = [0, 0, 0]
        self.r_d = tuple(exact(c) for c in refl.get("diffuse", zero))
        self.r_s = tuple(exact(c) for c in refl.get("specular", zero))
        self.m = int(params.get("shininess", 0))
        self.color = tuple(exact(c) for c in params.get("color", [1, 1, 1]))
        self.kd = tuple(r * c for r, c in zip(self.r_d, self.color, strict=True))
        self.ks = tuple(r * c for r, c in zip(self.r_s, self.color, strict=True))

    @property
    def eye(self) -> tuple[Fraction, ...]:
        """The observer direction (where the exercise has one)."""
        if self.e is None:
            raise ValueError("this exercise has no observer")
        return self.e

    def diffuse(self, n: ip.Vec, renormalize: bool = True) -> tuple[Number, ...]:
        cos = ip.diffuse_cosine(n, self.l, renormalize=renormalize)
        if not cos.positive():
            return (Fraction(0),) * 3
        return tuple(cos.times(k).value() for k in self.kd)

    def specular(self, n: ip.Vec, renormalize: bool = True) -> tuple[Number, ...]:
        if self.e is None or not any(self.ks):
            return (Fraction(0),) * 3
        f = ip.specular_factor(n, self.l, self.e, self.m, renormalize=renormalize)
        return tuple(f.times(k).value() for k in self.ks)

    def colour(self, n: ip.Vec, renormalize: bool = True) -> tuple[Number, ...]:
        return add(self.diffuse(n, renormalize), self.specular(n, renormalize))


def rotated(lam: Sequence[Number], colors: Sequence[Sequence[Number]], shift: int):
    return ip.combine(lam, [colors[(k + shift) % 3] for k in range(3)])


def pairs3(value: Any, *, exercise: str | None, field: str) -> list[Pair]:
    return schema.pairs(value, 3, MAX_COORD, exercise=exercise, field=field,
                        what="three pairs [x, y]",
                        what_de="erwartet werden drei Paare [x, y]")  # fmt: skip


def rgb(
    value: Any, *, exercise: str | None, field: str, signed: bool = False
) -> tuple[Fraction, ...]:
    """An RGB triple with components in 0 … MAX_COLOR, or −MAX_COLOR … MAX_COLOR with
    ``signed`` (Gouraud's vertex colours: a float framebuffer keeps negative values)."""
    v = schema.vector(value, 3, exercise=exercise, field=field)
    lo = -MAX_COLOR if signed else 0
    for k, c in enumerate(v):
        if c < lo or c > MAX_COLOR:
            raise SheetError(
                f"colour components lie in {num(lo, 'en')}..{MAX_COLOR}",
                exercise=exercise,
                field=f"{field}[{k}]",
                message_de=f"Farbkomponenten müssen zwischen {num(lo, 'de')} und {MAX_COLOR} "
                "liegen",
            )
    return v


def json_vec(v: Sequence[Fraction]) -> list[int | str]:
    return [schema.to_json_number(c) for c in v]


def validate_geometry(
    params: Mapping[str, Any], *, exercise: str | None
) -> tuple[list[Pair], list[int]]:
    """The triangle (not degenerate) and a pixel whose centre lies strictly inside it."""
    tri = pairs3(
        schema.require(params, "triangle", exercise=exercise), exercise=exercise, field="triangle"
    )
    if ip.edge_function(*tri) == 0:
        raise SheetError(
            "the corners lie on one line: the triangle has no area",
            exercise=exercise,
            field="triangle",
            message_de="die Eckpunkte liegen auf einer Geraden: Das Dreieck hat keinen "
            "Flächeninhalt",
        )
    px = schema.require(params, "pixel", exercise=exercise)
    schema.sized(px, 2, "expected a pixel [i, j]", "erwartet wird ein Pixel [i, j]",
                 exercise=exercise, field="pixel", show=True)  # fmt: skip
    ij = [
        schema.integer(
            v, exercise=exercise, field=f"pixel[{k}]", minimum=-MAX_COORD, maximum=MAX_COORD
        )
        for k, v in enumerate(px)
    ]
    x = (Fraction(2 * ij[0] + 1, 2), Fraction(2 * ij[1] + 1, 2))
    lam = ip.barycentric(tri[0], tri[1], tri[2], x)
    if any(w < 0 for w in lam):
        raise SheetError(
            f"the pixel's centre ({num(x[0], 'en')}, {num(x[1], 'en')}) lies outside the "
            "triangle: the driver makes no fragment there",
            exercise=exercise,
            field="pixel",
            message_de=f"die Pixelmitte ({num(x[0], 'de')}; {num(x[1], 'de')}) liegt außerhalb "
            "des Dreiecks: Der Treiber erzeugt dort kein Fragment",
        )
    if any(w == 0 for w in lam) and not on_edge_covered(tri, ij):
        raise SheetError(
            f"the pixel's centre ({num(x[0], 'en')}, {num(x[1], 'en')}) lies on an edge that "
            "the top-left rule gives to the neighbouring triangle (docs/conventions.md §3): "
            "this triangle makes no fragment there",
            exercise=exercise,
            field="pixel",
            message_de=f"die Pixelmitte ({num(x[0], 'de')}; {num(x[1], 'de')}) liegt auf einer "
            "Kante, die die Top-Left-Regel dem Nachbardreieck zuteilt "
            "(docs/conventions.md §3): Dieses Dreieck erzeugt dort kein Fragment",
        )
    return tri, ij


def on_edge_covered(tri: Sequence[Pair], ij: Sequence[int]) -> bool:
    """True when the triangle covers pixel (i, j) by the top-left rule of docs/conventions.md
    §3 (the ``shading-count`` kind's :func:`cgtutor.math.shading.coverage`, on the 1×1
    viewport of that pixel)."""
    from cgtutor.math.shading import coverage

    i, j = ij
    moved = [(p[0] - i, p[1] - j) for p in tri]
    return bool(coverage(moved, 1, 1).mask[0, 0])


def edge_note(lam: Sequence[Fraction], lang: str) -> str:
    """The worked solution's word on a centre on an edge (a weight 0), else empty."""
    if not any(w == 0 for w in lam):
        return ""
    return tr(
        lang,
        de="Der Mittelpunkt liegt auf einer Kante (ein Gewicht ist 0); nach der Top-Left-Regel "
        "gehört das Pixel zu diesem Dreieck.",
        en="The centre lies on an edge (a weight is 0); by the top-left rule "
        "(docs/conventions.md §3) the pixel belongs to this triangle.",
    )


def unit_normals(value: Any, *, exercise: str | None) -> list[tuple[Fraction, ...]]:
    schema.sized(value, 3, "expected three vertex normals", "erwartet werden drei Eckpunktnormalen",
                 exercise=exercise, field="normals")  # fmt: skip
    out = []
    for k, v in enumerate(value):
        n = schema.vector(v, 3, exercise=exercise, field=f"normals[{k}]")
        if sum(c * c for c in n) != 1:
            raise SheetError(
                "a vertex normal must be a unit vector, given exactly (e.g. [0.6, 0, 0.8] or "
                '["2/3", "1/3", "2/3"]): a mesh stores its normals normalised',
                exercise=exercise,
                field=f"normals[{k}]",
                message_de="eine Eckpunktnormale muss ein Einheitsvektor sein, exakt angegeben "
                '(z. B. „[0.6, 0, 0.8]“ oder „["2/3", "1/3", "2/3"]“): Ein Netz '
                "speichert seine Normalen normiert",
            )
        out.append(n)
    return out


def vertex_normals(value: Any, *, exercise: str | None) -> list[tuple[Fraction, ...]]:
    """Three vertex normals of any nonzero length (a mesh's float32 normals are not exactly
    unit): SheetError names ``normals[k]``."""
    schema.sized(value, 3, "expected three vertex normals", "erwartet werden drei Eckpunktnormalen",
                 exercise=exercise, field="normals")  # fmt: skip
    return [
        schema.nonzero_vector(v, 3, exercise=exercise, field=f"normals[{k}]")
        for k, v in enumerate(value)
    ]


def has_rational_length(v: Sequence[Fraction]) -> bool:
    """True when |v| is rational (v/|v| exact)."""
    return all(isinstance(c, Fraction) for c in ip.unit(v))


def unit_exact(v: Sequence[Fraction]) -> tuple[Fraction, ...]:
    """v/|v| for a v of rational length (:func:`has_rational_length`), exactly."""
    out = ip.unit(v)
    if not all(isinstance(c, Fraction) for c in out):
        raise ValueError("the vector has an irrational length")
    return tuple(Fraction(c) for c in out)


def value_text(x: Number, lang: str) -> str:
    """An exact value in full when short, else ≈ a decimal."""
    if isinstance(x, Fraction) and len(fraction_text(x)) <= MAX_EXACT_TEXT:
        t = num(x, lang)
        if len(t) <= MAX_EXACT_TEXT:
            return t
    return "≈ " + format_number(x, EXPLAIN_PLACES, lang)


def vec_text(v: Sequence[Number], lang: str, sep: str | None = None, paren: bool = True) -> str:
    """A vector exactly when every component is short and exact, else ≈ its decimals."""
    sep = sep if sep is not None else ("; " if lang == "de" else ", ")
    exact = exact_vec(v, lang, sep=sep, paren=paren)
    if exact:
        return exact
    body = sep.join(format_number(x, EXPLAIN_PLACES, lang) for x in v)
    return "≈ " + (f"({body})" if paren else body)


def exact_vec(v: Sequence[Number], lang: str, sep: str | None = None, paren: bool = True) -> str:
    """The vector's exact text, or "" when a component is inexact or long."""
    sep = sep if sep is not None else ("; " if lang == "de" else ", ")
    if not all(isinstance(x, Fraction) and len(fraction_text(x)) <= MAX_EXACT_TEXT for x in v):
        return ""
    body = sep.join(num(x, lang) for x in v)
    return f"({body})" if paren else body


def eq(x: Number, lang: str) -> str:
    """ "= x" for a short exact value, else "≈ x" to EXPLAIN_PLACES places."""
    t = value_text(x, lang)
    return t if t.startswith("≈") else "= " + t


def answer_text(values: Sequence[Number], lang: str) -> str:
    """The answer exactly when every value is a short exact number, else ≈ 6 decimals."""
    if all(isinstance(v, Fraction) and len(fraction_text(v)) <= MAX_EXACT_TEXT for v in values):
        return " ".join(num(v, lang) for v in values)
    return "≈ " + " ".join(format_number(v, 6, lang) for v in values)


def dec_vec(v: Sequence[Number], lang: str) -> str:
    return point_text(v, lang, EXPLAIN_PLACES)


def coincide(a: Sequence[Number], b: Sequence[Number], tol: Tolerance) -> bool:
    """Every component within SEPARATION_FACTOR half-widths of the tolerance."""
    for x, y in zip(a, b, strict=True):
        band = tol.float_band(float(y)) * SEPARATION_FACTOR
        if abs(float(x) - float(y)) > band + 1e-12 * max(abs(float(x)), abs(float(y))):
            return False
    return True


def exact_kept(exp: Expected, cands: Sequence[tuple[str, Sequence[Number]]]) -> list[Misconception]:
    """The candidates that differ from the key (and from an earlier answer of the same code)
    by more than the separation margin, their values kept exact where they are
    (:func:`~cgtutor.kinds.base.separated_mistakes`)."""
    return kit.separated_mistakes(exp, cands, coincide)


def more_kept(
    exp: Expected,
    kept: Sequence[Misconception],
    cands: Sequence[tuple[str, Sequence[Number]]],
) -> list[Misconception]:
    """Named mistakes beyond the generators' well-separated ones (issue 21,
    :func:`~cgtutor.kinds.base.more_mistakes`), their values kept exact where they are."""
    return kit.more_mistakes(exp, kept, cands)


def add_step(
    out: list[TutorStep],
    tol: Tolerance,
    name: str,
    de: str,
    en: str,
    key: Sequence[Number],
    want: Sequence[Number],
    labels: Sequence[str],
    mistakes: Sequence[tuple[str, Sequence[Number]]],
    after: Sequence[str] = (),
) -> None:
    """Append the tutor step ``name`` (titles ``de``/``en``): the student is checked against
    ``want`` (their own earlier values carried forward), the key is ``key``, and the named
    ``mistakes`` are kept where they stay exact and distinct."""
    exp = Expected(values=tuple(want), labels=tuple(labels), tolerance=tol)
    kept = keep_distinct(exp, exact_kept(exp, mistakes))
    out.append(
        TutorStep(
            name=name,
            title_de=de,
            title_en=en,
            expected=exp,
            key=tuple(key),
            mistakes=tuple(kept),
            after=tuple(after),
        )
    )


def inside_pixels(tri: Sequence[Pair]) -> list[list[int]]:
    """The pixels [i, j] whose centre lies strictly inside the triangle (integer edge
    functions: every coordinate scaled by 2·D, D the common denominator)."""
    den = 2
    for p in tri:
        for c in p:
            den = den * c.denominator // math.gcd(den, c.denominator)
    pts = [(int(p[0] * den), int(p[1] * den)) for p in tri]
    if (pts[1][0] - pts[0][0]) * (pts[2][1] - pts[0][1]) < (pts[2][0] - pts[0][0]) * (
        pts[1][1] - pts[0][1]
    ):
        pts = [pts[0], pts[2], pts[1]]  # counter-clockwise
    half = den // 2
    xs = [p[0] for p in tri]
    ys = [p[1] for p in tri]
    out = []
    for i in range(math.floor(min(xs)) - 1, math.ceil(max(xs)) + 1):
        for j in range(math.floor(min(ys)) - 1, math.ceil(max(ys)) + 1):
            X, Y = i * den + half, j * den + half
            if all(
                (q[0] - p[0]) * (Y - p[1]) - (q[1] - p[1]) * (X - p[0]) > 0
                for p, q in ((pts[0], pts[1]), (pts[1], pts[2]), (pts[2], pts[0]))
            ):
                out.append([i, j])
    return out


def int_dir(v: Sequence[Number]) -> tuple[int, int, int] | None:
    """The shortest integer vector with the direction of the rational vector v (None for 0)."""
    q = [Fraction(c) for c in v]
    den = 1
    for c in q:
        den = den * c.denominator // math.gcd(den, c.denominator)
    ints = [int(c * den) for c in q]
    g = math.gcd(*ints)
    if g == 0:
        return None
    return (ints[0] // g, ints[1] // g, ints[2] // g)
