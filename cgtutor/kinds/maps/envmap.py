"""Exercise kind ``envmap``: the reflection vector and where it reads an environment map
(docs/conventions.md §7 "Cube maps", "Reflection vector"; OpenGL 4.6 §8.13 "Cube Map Texture
Selection", Table 8.19; the sphere map of OpenGL 2.1 §2.11.4, GL_SPHERE_MAP).

A Beobachter looks at a point of a mirroring surface with the normal N; E points from the
surface point to the eye. With unit vectors, the reflected view direction is
R = 2(N·E)N − E. A cube map is read on the face of R's major axis (ties as Mesa decides them:
z wins when |z| ≥ max(|x|, |y|), else x only if |x| > |y|, else y), at
s = ½(sc/|ma| + 1), t = ½(tc/|ma| + 1) with (sc, tc, ma) from the OpenGL table, and, on an
n×n face, at the texel (⌊s·n⌋, ⌊t·n⌋) clamped to n − 1. The sphere map (eye space) is read at
s = R_x/m + ½, t = R_y/m + ½ with m = 2·√(R_x² + R_y² + (R_z + 1)²).

Parameters (JSON/TOML form, as :meth:`EnvmapKind.validate` returns them)::

    normal = [0, 1, 1]       # N, any nonzero vector (normalised here)
    eye    = [1, 2, 3]       # E, from the surface point to the eye, any length, N·E > 0
    map    = "cube"          # optional: "cube" (default) or "sphere"
    size   = 8               # optional, cube only: the face is size × size texels; asks the texel
    wrap   = "GL_REPEAT"     # optional, cube only: the wrap mode set (Mesa clamps to the edge
                             # on cube maps whatever it is; the statement says so)
    tolerance = { places = 2 }   # optional (default: 2 decimal places)

The answer, in rows: ``R_x R_y R_z; face; s t`` and ``; i j`` when ``size`` is given (cube), or
``R_x R_y R_z; m; s t`` (sphere). The face is written ``+X``, ``-X``, ``+Y``, ``-Y``, ``+Z``,
``-Z`` (any case, the minus may be ``−``; ``px`` … ``nz`` work too); in the key it is the signed
axis number (+X = 1, −X = −1, … −Z = −3, :data:`cgtutor.math.envmap.FACE_CODES`). The parts build
on each other (R → face → (s, t) → texel; R → m → (s, t)): a part computed correctly from the
student's own earlier part earns its credit (:meth:`EnvmapKind.follow_through`).

N and E may have any length. R = d/|E| with the rational direction d = 2(N·E)/|N|²·N − E, so
the face, (s, t) and the texel come from d exactly (the major axis and the ratios decide); R and
N̂·Ê are exact where |E| and |N| are rational, else correctly rounded floats, and the sphere
map's m, s, t are correctly rounded floats where they are irrational.
"""

from __future__ import annotations

import random
import re
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Answer, Tolerance, format_number, fraction_text
from cgtutor.errors import AnswerFormatError, DomainError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import fields as schema
from cgtutor.kinds import kit
from cgtutor.kinds.base import Expected, Figure, Given, Misconception, Number, Step, TutorStep, tr
from cgtutor.kinds.text import num, point_text, register_format
from cgtutor.math import envmap as em
from cgtutor.math.texture import Wrap

if TYPE_CHECKING:
    from cgtutor.kinds.glcheck import GLComparison

FIELDS = ("normal", "eye", "map", "size", "wrap", "tolerance")
MAPS = ("cube", "sphere")
#: Largest |component| of N and E in a sheet.
MAX_COMPONENT = 1000
MIN_SIZE, MAX_SIZE = 1, 4096
DEFAULT_TOLERANCE = Tolerance.places(2)
#: Generated eye directions: integer vectors with integer lengths (Pythagorean quadruples),
#: used in every order and with every sign.
GEN_EYE_BASES = ((3, 4, 0), (1, 2, 2), (2, 3, 6), (1, 4, 8), (4, 4, 7), (2, 6, 9), (6, 6, 7))
#: Generated normals: the axes (GEN_AXIS_WEIGHT of GEN_AXIS_OF tries) or these, permuted.
GEN_NORMAL_BASES = ((3, 4, 0), (1, 2, 2))
GEN_AXIS_OF, GEN_AXIS_WEIGHT = 3, 2
#: One generated variant in GEN_SPHERE_ONE_IN asks the sphere map; of the cube variants, the
#: face size is asked in all but one in GEN_NO_SIZE_ONE_IN.
GEN_SPHERE_ONE_IN = 4
GEN_NO_SIZE_ONE_IN = 3
GEN_SIZES = (4, 8, 16)
#: Denominators of a generated R stay at most this (the answers are written as fractions).
GEN_MAX_DENOMINATOR = 100
MAX_TRIES = 400
#: The mistakes every generated variant shows, each with its own answer.
REQUIRED_CUBE = frozenset({"reflect-toward", "not-normalised", "st-swapped", "sc-sign", "tc-sign"})
REQUIRED_SPHERE = frozenset(
    {"reflect-toward", "not-normalised", "st-swapped", "sphere-no-plus-one", "sphere-no-half"}
)
#: The face words of an answer (read before the numbers): +X, -x, −Z, px, NZ, …
FACE_WORD = re.compile(
    r"(?<![0-9A-Za-z_.])(?:([+\-−])\s*([xyzXYZ])|([pnPN])([xyzXYZ]))(?![0-9A-Za-z_])"
)
#: The mistakes, by the step they happen at.
NE_MISTAKES = ("not-normalised",)
R_MISTAKES = ("reflect-toward", "not-normalised")
FACE_MISTAKES = ("minor-axis", "tie-rule")
ST_CUBE_MISTAKES = ("st-swapped", "sc-sign", "tc-sign", "ma-not-abs")
TEXEL_MISTAKES = ("texel-round",)
M_MISTAKES = ("sphere-no-plus-one", "sphere-no-factor-2")
ST_SPHERE_MISTAKES = ("st-swapped", "sphere-no-half")
#: Named beyond those (issue 21): they may give another mistake's answer (then grading names
#: every one), so the generator does not judge its variants by them.
R_FINER = ("reflect-plus-e",)
FACE_FINER = ("face-sign",)
ST_CUBE_FINER = ("st-no-plus-one", "st-no-half")

Vec = tuple[Fraction, Fraction, Fraction]


def _face_text(v: Number, places: int | None, lang: str) -> str:
    """The cube face component: a face code (±1, ±2, ±3) as its word (``+X`` … ``-Z``), any
    other value as a number (whole numbers without decimals)."""
    if v in em.FACE_CODES.values():
        return em.face_name(int(v))
    x = Fraction(v)
    return format_number(x, None if x.denominator == 1 else places, lang)


def _face_words(v: Number) -> tuple[str, ...]:
    """Every spelling of a face the kind reads: ``+X`` … ``-Z``, ``−Z``, ``px`` … ``nz``."""
    if v not in em.FACE_CODES.values():
        return ()
    name = em.face_name(int(v))
    return (name, name.replace("-", "−"), ("p" if name[0] == "+" else "n") + name[1])


def _face_note(lang: str) -> str:
    faces = ", ".join(em.FACES[:-1]) + tr(lang, de=" oder ", en=" or ") + em.FACES[-1]
    return tr(lang, de=f"die Seite als {faces}", en=f"the face as {faces}")


register_format("face", _face_text, _face_words, _face_note)


# --------------------------------------------------------------------------------------------
# the mathematics and the mistakes, step by step
# --------------------------------------------------------------------------------------------


class _Ex:
    """The parsed parameters; N̂, Ê, N̂·Ê and R exact where the lengths are rational, else
    correctly rounded floats; ``r_exact`` the R the later steps use: R itself when exact, else
    (cube) the rational direction d = |E|·R, which gives the same face and (s, t), or (sphere)
    R to 40 digits."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.n_raw: Vec = tuple(schema.exact(x) for x in params["normal"])  # type: ignore[assignment]
        self.e_raw: Vec = tuple(schema.exact(x) for x in params["eye"])  # type: ignore[assignment]
        self.n2 = em.dot(self.n_raw, self.n_raw)
        self.e2 = em.dot(self.e_raw, self.e_raw)
        self.n: tuple[Number, ...] = tuple(em.surd_quotient(c, self.n2) for c in self.n_raw)
        self.e: tuple[Number, ...] = tuple(em.surd_quotient(c, self.e2) for c in self.e_raw)
        self.ne: Number = em.surd_quotient(em.dot(self.n_raw, self.e_raw), self.n2 * self.e2)
        self.d = em.reflect_direction(self.n_raw, self.e_raw)
        self.r: tuple[Number, ...] = em.reflected(self.n_raw, self.e_raw)
        self.map = str(params.get("map", "cube"))
        self.wrap: str | None = params.get("wrap")
        if em.rational_sqrt(self.e2) is not None:
            self.r_exact: Vec = tuple(Fraction(c) for c in self.r)  # type: ignore[assignment]
        elif self.map == "cube":
            self.r_exact = self.d
        else:
            self.r_exact = em.unit_approx(self.d)
        self.size: int | None = int(params["size"]) if params.get("size") is not None else None
        self.tol = schema.tolerance_of(params, DEFAULT_TOLERANCE)

    @property
    def cube(self) -> bool:
        return self.map == "cube"


def _ne(ex: _Ex, code: str | None = None) -> Number:
    if code == "not-normalised":
        return em.dot(ex.n_raw, ex.e_raw)
    return ex.ne


def _r(ex: _Ex, ne: Number, code: str | None = None) -> tuple[Number, ...]:
    """R as the answer writes it (from N̂·Ê = ne)."""
    if code == "not-normalised":
        k = 2 * em.dot(ex.n_raw, ex.e_raw)
        return tuple(k * a - b for a, b in zip(ex.n_raw, ex.e_raw, strict=True))
    if code == "reflect-plus-e":
        if all(isinstance(c, Fraction) for c in (ne, *ex.n, *ex.e)):
            return tuple(
                2 * Fraction(ne) * Fraction(a) + Fraction(b)
                for a, b in zip(ex.n, ex.e, strict=True)
            )
        return tuple(2 * float(ne) * float(a) + float(b) for a, b in zip(ex.n, ex.e, strict=True))
    if ne == ex.ne:
        r = ex.r
    elif all(isinstance(c, Fraction) for c in (*ex.n, *ex.e)):
        r = tuple(
            2 * Fraction(ne) * Fraction(a) - Fraction(b) for a, b in zip(ex.n, ex.e, strict=True)
        )
    else:
        r = tuple(2 * float(ne) * float(a) - float(b) for a, b in zip(ex.n, ex.e, strict=True))
    if code == "reflect-toward":
        return tuple(-c for c in r)
    return r


def _r_used(ex: _Ex, ne: Number, code: str | None = None) -> Vec:
    """The exact R (or a positive multiple of it, for the cube) the later steps use."""
    if code != "not-normalised" and ne == ex.ne:
        r = ex.r_exact
        return tuple(-c for c in r) if code == "reflect-toward" else r  # type: ignore[return-value]
    return tuple(Fraction(c) for c in _r(ex, ne, code))  # type: ignore[return-value]


def _tied(r: Sequence[Fraction]) -> list[int]:
    """The axes whose |component| is the largest."""
    a = [abs(Fraction(c)) for c in r]
    top = max(a)
    return [i for i in range(3) if a[i] == top]


def _face(r: Sequence[Fraction], code: str | None = None) -> int | None:
    if all(c == 0 for c in r):
        return None
    if code == "minor-axis":
        a = [abs(Fraction(c)) for c in r]
        low = min(a)
        axes = [i for i in range(3) if a[i] == low]
        if len(axes) != 1 or low == 0:
            return None
        i = axes[0]
        return (i + 1) * (1 if r[i] > 0 else -1)
    if code == "face-sign":
        return -em.major_axis(r)
    if code == "tie-rule":
        tied = _tied(r)
        if len(tied) < 2:
            return None
        mesa = abs(em.major_axis(r)) - 1
        i = next(k for k in tied if k != mesa)
        return (i + 1) * (1 if r[i] >= 0 else -1)
    return em.major_axis(r)


def _st_cube(
    r: Sequence[Fraction], face: int, code: str | None = None
) -> tuple[Fraction, ...] | None:
    try:
        sc, tc, ma, s, t = em.cube_coords(r, face)
    except DomainError:
        return None
    if code == "st-swapped":
        return (t, s)
    if code == "sc-sign":
        return (1 - s, t)
    if code == "tc-sign":
        return (s, 1 - t)
    if code == "ma-not-abs":
        return ((sc / ma + 1) / 2, (tc / ma + 1) / 2)
    if code == "st-no-plus-one":
        return (sc / abs(ma) / 2, tc / abs(ma) / 2)
    if code == "st-no-half":
        return (sc / abs(ma) + 1, tc / abs(ma) + 1)
    return (s, t)


def _texel(st: Sequence[Number], n: int, code: str | None = None) -> tuple[Fraction, Fraction]:
    def one(x: Number) -> Fraction:
        x = Fraction(x)
        if code == "texel-round":
            return Fraction(min(max(int((x * n + Fraction(1, 2)) // 1), 0), n - 1))
        return Fraction(min(max(int((x * n) // 1), 0), n - 1))

    return one(st[0]), one(st[1])


def _m(r: Sequence[Fraction], code: str | None = None) -> Number | None:
    x, y, z = (Fraction(c) for c in r)
    if code == "sphere-no-plus-one":
        q = x * x + y * y + z * z
    else:
        q = x * x + y * y + (z + 1) ** 2
    if q == 0:
        return None
    root = em.sqrt_number(q)
    return root if code == "sphere-no-factor-2" else 2 * root


def _st_sphere(
    r: Sequence[Fraction], m: Number, code: str | None = None
) -> tuple[Number, ...] | None:
    if m == 0:
        return None
    x, y = Fraction(r[0]), Fraction(r[1])
    if isinstance(m, float):
        s: Number
        t: Number
        s, t = float(x) / m + 0.5, float(y) / m + 0.5
        if code == "sphere-no-half":
            s, t = float(x) / m, float(y) / m
        if x == 0:
            s = 0.0 if code == "sphere-no-half" else 0.5
        if y == 0:
            t = 0.0 if code == "sphere-no-half" else 0.5
        if m == _m(r) and code != "sphere-no-half":
            _, s_ex, t_ex = em.sphere_map(r)  # the correctly rounded key
            s, t = s_ex, t_ex
        pair: tuple[Number, Number] = (s, t)
    else:
        half = Fraction(0) if code == "sphere-no-half" else Fraction(1, 2)
        pair = (x / m + half, y / m + half)
    if code == "st-swapped":
        return (pair[1], pair[0])
    return pair


def _valid_face(v: Fraction) -> bool:
    return v in em.FACE_CODES.values()


class _Plan:
    """The chain of a solution: each step's value from the earlier values used (the
    student's own where given, else the right ones), and (``mistakes``) the mistakes' values
    there."""

    def __init__(
        self, ex: _Ex, given: Given | None = None, code: str | None = None, mistakes: bool = True
    ) -> None:
        g = {k: [Fraction(x) for x in v] for k, v in (given or {}).items()}
        self.values: dict[str, tuple[Number, ...]] = {}
        self.wrong: dict[str, list[tuple[str, tuple[Number, ...]]]] = {}
        self.ok = True

        def used(name: str, n: int) -> tuple[Number, ...]:
            v = g.get(name)
            if v is not None and len(v) == n:
                return tuple(v)
            return self.values[name]

        def at(name: str, codes: Sequence[str]) -> str | None:
            return code if code in codes else None

        ne = _ne(ex, at("NE", NE_MISTAKES))
        self.values["NE"] = (ne,)
        if mistakes:
            self.wrong["NE"] = [(c, (_ne(ex, c),)) for c in NE_MISTAKES]
        ne_u = used("NE", 1)[0]
        r = _r(ex, ne_u, at("R", R_MISTAKES + R_FINER))
        self.values["R"] = r
        if mistakes:
            self.wrong["R"] = [(c, _r(ex, ne_u, c)) for c in R_MISTAKES]
        g_r = g.get("R")
        if g_r is not None and len(g_r) == 3 and any(c != 0 for c in g_r):
            r_u: Vec = tuple(g_r)  # type: ignore[assignment]
        else:
            r_u = _r_used(ex, ne_u, at("R", R_MISTAKES + R_FINER))
        self.r_used = r_u
        if ex.cube:
            face = _face(r_u, at("face", FACE_MISTAKES + FACE_FINER))
            if face is None:
                self.ok = False
                return
            self.values["face"] = (Fraction(face),)
            if mistakes:
                self.wrong["face"] = [
                    (c, (Fraction(f),)) for c in FACE_MISTAKES if (f := _face(r_u, c)) is not None
                ]
            f_g = g.get("face")
            f_u = int(f_g[0]) if f_g and len(f_g) == 1 and _valid_face(f_g[0]) else face
            if r_u[abs(f_u) - 1] == 0:
                f_u = face
            st = _st_cube(r_u, f_u, at("st", ST_CUBE_MISTAKES + ST_CUBE_FINER))
            if st is None:
                self.ok = False
                return
            self.values["st"] = st
            if mistakes:
                self.wrong["st"] = [
                    (c, v) for c in ST_CUBE_MISTAKES if (v := _st_cube(r_u, f_u, c)) is not None
                ]
            if ex.size is not None:
                st_u = used("st", 2)
                self.values["texel"] = _texel(st_u, ex.size, at("texel", TEXEL_MISTAKES))
                if mistakes:
                    self.wrong["texel"] = [(c, _texel(st_u, ex.size, c)) for c in TEXEL_MISTAKES]
        else:
            m = _m(r_u, at("m", M_MISTAKES))
            if m is None:
                self.ok = False
                return
            self.values["m"] = (m,)
            if mistakes:
                self.wrong["m"] = [(c, (mv,)) for c in M_MISTAKES if (mv := _m(r_u, c)) is not None]
            m_u = used("m", 1)[0]
            if m_u == 0:
                m_u = m
            st_s = _st_sphere(r_u, m_u, at("st", ST_SPHERE_MISTAKES))
            if st_s is None:
                self.ok = False
                return
            self.values["st"] = st_s
            if mistakes:
                self.wrong["st"] = [
                    (c, sv)
                    for c in ST_SPHERE_MISTAKES
                    if (sv := _st_sphere(r_u, m_u, c)) is not None
                ]

    def answer(self, ex: _Ex) -> tuple[Number, ...]:
        names = _answer_steps(ex)
        return tuple(v for n in names for v in self.values[n])


def _answer_steps(ex: _Ex) -> tuple[str, ...]:
    if ex.cube:
        return ("R", "face", "st", "texel") if ex.size is not None else ("R", "face", "st")
    return ("R", "m", "st")


#: Step titles (German, English).
STEP_TITLES = {
    "NE": ("Skalarprodukt N·E der normierten Vektoren", "Dot product N·E of the unit vectors"),
    "R": ("Reflexionsvektor R = 2(N·E)N − E", "Reflection vector R = 2(N·E)N − E"),
    "face": ("Seite der Cube-Map (Hauptachse von R)", "Cube-map face (major axis of R)"),
    "st": ("Texturkoordinaten (s, t)", "Texture coordinates (s, t)"),
    "texel": ("Texel (i, j) auf der Seite", "Texel (i, j) on the face"),
    "m": ("m = 2·√(R_x² + R_y² + (R_z + 1)²)", "m = 2·√(R_x² + R_y² + (R_z + 1)²)"),
    "answer": ("Ergebnis", "Result"),
}
STEP_LABELS = {
    "NE": ("N·E",),
    "R": ("R_x", "R_y", "R_z"),
    "face": ("face",),
    "st": ("s", "t"),
    "texel": ("i", "j"),
    "m": ("m",),
}
STEP_AFTER = {
    "NE": (),
    "R": ("NE",),
    "face": ("R",),
    "st": ("R", "face"),
    "texel": ("st",),
    "m": ("R",),
}


def _expected_of(ex: _Ex, names: Sequence[str], values: Sequence[Number]) -> Expected:
    """The key of the steps ``names``: the face code written as a word, the texel indices as
    whole numbers, a row per step."""
    formats: list[str] = []
    for name in names:
        n = len(STEP_LABELS[name])
        if name == "face":
            formats.extend(["face"] + ["number"] * (n - 1))
        elif name == "texel":
            formats.extend(["whole", "whole"] + ["number"] * (n - 2))
        else:
            formats.extend(["number"] * n)
    return kit.rows_expected(values, [STEP_LABELS[n] for n in names], ex.tol, formats)


def _raw_misconceptions(ex: _Ex, finer: bool = False) -> list[Misconception]:
    """The mistakes the generator keeps apart, or (``finer``) those named beyond them."""
    if finer:
        codes = [*R_FINER, *FACE_FINER, *ST_CUBE_FINER] if ex.cube else [*R_FINER]
    elif ex.cube:
        codes = [*R_MISTAKES, *FACE_MISTAKES, *ST_CUBE_MISTAKES]
        if ex.size is not None:
            codes += TEXEL_MISTAKES
    else:
        codes = [*R_MISTAKES, *M_MISTAKES, *ST_SPHERE_MISTAKES]
    return kit.planned_mistakes(codes, lambda c: _Plan(ex, code=c, mistakes=False), ex)


# --------------------------------------------------------------------------------------------
# the kind
# --------------------------------------------------------------------------------------------


def _permuted(base: Sequence[int], rng: random.Random) -> list[int]:
    v = list(base)
    rng.shuffle(v)
    return [c * rng.choice((1, -1)) for c in v]


def _no_ties(r: Sequence[Fraction]) -> bool:
    return len(_tied(r)) == 1


class EnvmapKind(kb.Kind):
    FAST_PARSE = False

    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        _gl_compare(params, lang, out)

    def generate(self, rng: random.Random) -> dict[str, Any]:
        sphere = rng.randint(1, GEN_SPHERE_ONE_IN) == 1
        for _ in range(MAX_TRIES):
            if rng.randint(1, GEN_AXIS_OF) <= GEN_AXIS_WEIGHT:
                axis = rng.randint(0, 2)
                n = [0, 0, 0]
                n[axis] = rng.choice((1, -1)) * rng.choice((1, 1, 2))
            else:
                n = _permuted(rng.choice(GEN_NORMAL_BASES), rng)
            e = _permuted(rng.choice(GEN_EYE_BASES), rng)
            if sphere:
                e[2] = abs(e[2])  # the eye looks down −z: E points towards +z mostly
            nf = [Fraction(c) for c in n]
            ef = [Fraction(c) for c in e]
            if em.dot(nf, ef) <= 0:
                continue
            r = em.reflect(nf, ef)
            if r == em.unit(ef) or any(c.denominator > GEN_MAX_DENOMINATOR for c in r):
                continue
            params: dict[str, Any] = {"normal": n, "eye": e, "map": "sphere" if sphere else "cube"}
            if sphere:
                if abs(r[2]) == 1:
                    continue
            else:
                if not _no_ties(r):
                    continue
                if rng.randint(1, GEN_NO_SIZE_ONE_IN) != 1:
                    size = rng.choice(GEN_SIZES)
                    _, _, _, s, t = em.cube_coords(r)
                    if (s * size).denominator == 1 or (t * size).denominator == 1:
                        continue
                    params["size"] = size
            if self.teaching(params, REQUIRED_SPHERE if sphere else REQUIRED_CUBE):
                return params
        return {"normal": [0, 0, 1], "eye": [2, 3, 6], "map": "cube", "size": 8}  # pragma: no cover

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        schema.no_unknown(params, FIELDS, exercise=exercise)
        vecs = {}
        for name in ("normal", "eye"):
            v = schema.nonzero_vector(
                schema.require(params, name, exercise=exercise), 3, exercise=exercise, field=name
            )
            schema.bounded(v, MAX_COMPONENT, "components", "die Komponenten", exercise=exercise,
                           field=name)  # fmt: skip
            vecs[name] = v
        if em.dot(vecs["normal"], vecs["eye"]) <= 0:
            raise SheetError(
                "the eye lies behind the surface or in its plane (N·E ≤ 0)",
                exercise=exercise,
                field="eye",
                message_de="der Beobachter liegt hinter der Fläche oder in ihrer Ebene (N·E ≤ 0)",
            )
        kind = params.get("map", "cube")
        schema.choice(kind, MAPS, exercise=exercise, field="map")
        out: dict[str, Any] = {
            "normal": [schema.to_json_number(c) for c in vecs["normal"]],
            "eye": [schema.to_json_number(c) for c in vecs["eye"]],
            "map": kind,
        }
        if params.get("size") is not None:
            if kind != "cube":
                raise SheetError(
                    'a face size is asked only for map = "cube"',
                    exercise=exercise,
                    field="size",
                    message_de="nach einer Seitengröße wird nur bei map = „cube“ gefragt",
                )
            out["size"] = schema.integer(
                params["size"], exercise=exercise, field="size", minimum=MIN_SIZE, maximum=MAX_SIZE
            )
        if params.get("wrap") is not None:
            if kind != "cube":
                raise SheetError(
                    'a wrap mode is set only for map = "cube"',
                    exercise=exercise,
                    field="wrap",
                    message_de="einen Wrap-Modus gibt es nur bei map = „cube“",
                )
            try:
                out["wrap"] = str(Wrap.parse(params["wrap"]))
            except (AnswerFormatError, DomainError) as e:
                raise SheetError(
                    str(e), exercise=exercise, field="wrap", message_de=e.message_de
                ) from None
        r = em.reflect_direction(vecs["normal"], vecs["eye"])
        if kind == "sphere" and r[0] == r[1] == 0 and r[2] < 0:
            raise SheetError(
                "R = (0, 0, −1) has no sphere-map coordinates (m = 0)", exercise=exercise,
                field="eye",
                message_de="R = (0; 0; −1) hat keine Sphere-Map-Koordinaten (m = 0)",)  # fmt: skip
        if params.get("tolerance") is not None:
            ex = _Ex(out)
            irrational = any(isinstance(v, float) for v in _Plan(ex, mistakes=False).answer(ex))
            out["tolerance"] = schema.tolerance_field(
                params["tolerance"], exercise=exercise, positive=irrational
            )
        return out

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        ex = _Ex(params)
        exp = self._key_of(ex)
        kept = kb.keep_distinct(exp, _raw_misconceptions(ex))
        return exp, tuple(kb.add_distinct(exp, kept, _raw_misconceptions(ex, finer=True)))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        return self._key_of(_Ex(params))

    @staticmethod
    def _key_of(ex: _Ex) -> Expected:
        plan = _Plan(ex, mistakes=False)
        return _expected_of(ex, _answer_steps(ex), plan.answer(ex))

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (R_FINER, FACE_FINER, ST_CUBE_FINER) may coincide with them."""
        return kb.keep_distinct(self.expected(params), _raw_misconceptions(_Ex(params)))

    def read_answer(
        self, params: Mapping[str, Any], text: str, exp: Expected, lang: str | None
    ) -> Answer:
        """The number grammar, after each face word (``+X`` … ``-Z``, ``px`` … ``nz``) is read
        as its code (±1, ±2, ±3)."""

        def code(m: re.Match[str]) -> str:
            word = (m.group(1) or m.group(3)) + (m.group(2) or m.group(4))
            return f" {em.face_code(word)} "

        return kb.parse_with_words(text, exp, lang, FACE_WORD, code)

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[Number | None] | None:
        """Each part from the student's own earlier parts: the face from their R, (s, t) from
        their R and face (or m), the texel from their (s, t)."""
        ex = _Ex(params)
        names = _answer_steps(ex)
        own: dict[str, list[Fraction]] = {}
        k = 0
        for n in names:
            size = len(STEP_LABELS[n])
            own[n] = list(given[k : k + size])
            k += size
        plan = _Plan(ex, own, mistakes=False)
        if not plan.ok:
            return None
        out: list[Number | None] = [None, None, None]
        for n in names[1:]:
            out.extend(plan.values[n])
        return out

    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        """``NE`` (N̂·Ê), ``R``, then ``face``, ``st`` and ``texel`` (cube) or ``m`` and ``st``
        (sphere), and last the whole answer (``answer``). Each step's ``expected`` comes from
        the student's own earlier steps where given; the mistakes are named where they
        happen."""
        ex = _Ex(params)
        right = _Plan(ex)
        plan = _Plan(ex, given) if given else right
        if not plan.ok:
            plan = right
        names = ("NE", *_answer_steps(ex))
        out: list[TutorStep] = []
        for name in names:
            exp = _expected_of(ex, (name,), plan.values[name])
            key = right.values[name]
            after = ("R", "m") if name == "st" and not ex.cube else STEP_AFTER[name]
            cands = plan.wrong.get(name, [])
            out.append(kit.tutor_step(name, STEP_TITLES[name], exp, key, cands, after))
        full, wrong = self.solve(params)
        whole = plan.answer(ex)
        exp = _expected_of(ex, _answer_steps(ex), whole)
        final = kb.step_mistakes(exp, full.values, [(m.code, m.values) for m in wrong])
        out.append(
            TutorStep(
                name="answer", title_de=STEP_TITLES["answer"][0], title_en=STEP_TITLES["answer"][1],
                expected=exp, key=full.values, mistakes=final, after=names,
            )
        )  # fmt: skip
        return tuple(out)

    # -- texts ------------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        ex = _Ex(params)
        n, e = point_text(ex.n_raw, lang), point_text(ex.e_raw, lang)
        unit_note = _unit_note(ex, lang)
        text = tr(
            lang,
            de=f"Ein Beobachter blickt auf einen Punkt einer spiegelnden Fläche. Die Normale "
            f"dort ist N = {n}, der Vektor vom Flächenpunkt zum Beobachter E = {e}{unit_note}. "
            "Berechnen Sie mit den normierten Vektoren den Reflexionsvektor R = 2(N·E)N − E",
            en=f"A viewer looks at a point of a mirroring surface. The normal there is N = {n}, "
            f"the vector from the surface point to the eye E = {e}{unit_note}. Using the unit "
            "vectors, compute the reflection vector R = 2(N·E)N − E",
        )
        figures: list[Figure] = []
        if ex.cube:
            text += tr(
                lang,
                de=", die Seite der Cube-Map, die R auswählt (Hauptachse; bei gleich großen "
                "Beträgen gilt Mesas Regel: z, wenn |z| ≥ |x| und |z| ≥ |y|, sonst x nur bei "
                "|x| > |y|, sonst y; |x| = |y| ergibt also ±Y), und die Texturkoordinaten (s, t) "
                "auf dieser Seite, "
                "s = ½(sc/|ma| + 1), t = ½(tc/|ma| + 1) nach der Tabelle.",
                en=", the cube-map face R selects (major axis; when magnitudes tie, Mesa's rule: "
                "z if |z| ≥ |x| and |z| ≥ |y|, else x only if |x| > |y|, else y; so |x| = |y| "
                "gives ±Y), and the texture coordinates (s, t) on that face, "
                "s = ½(sc/|ma| + 1), t = ½(tc/|ma| + 1) by the table.",
            )
            if ex.size is not None:
                text += tr(
                    lang,
                    de=f" Jede Seite hat {ex.size}×{ex.size} Texel: Welches Texel (i, j) = "
                    f"(min(⌊s·{ex.size}⌋, {ex.size - 1}), min(⌊t·{ex.size}⌋, {ex.size - 1})) "
                    "liest GL_NEAREST?",
                    en=f" Each face has {ex.size}×{ex.size} texels: which texel (i, j) = "
                    f"(min(⌊s·{ex.size}⌋, {ex.size - 1}), min(⌊t·{ex.size}⌋, {ex.size - 1})) "
                    "does GL_NEAREST read?",
                )
            if ex.wrap is not None:
                text += tr(
                    lang,
                    de=f" Eingestellt ist der Wrap-Modus {ex.wrap}; Mesa begrenzt bei Cube-Maps "
                    "aber immer auf den Rand (GL_CLAMP_TO_EDGE), gleich welcher Modus gilt.",
                    en=f" The wrap mode set is {ex.wrap}; Mesa, however, clamps to the edge on "
                    "cube maps (GL_CLAMP_TO_EDGE) whatever the mode.",
                )
            figures.append(_cube_table(lang))
        else:
            text += tr(
                lang,
                de=" (im Kamerakoordinatensystem) und die Texturkoordinaten der Sphere-Map: "
                "m = 2·√(R_x² + R_y² + (R_z + 1)²), s = R_x/m + ½, t = R_y/m + ½.",
                en=" (in eye space) and the sphere-map texture coordinates: "
                "m = 2·√(R_x² + R_y² + (R_z + 1)²), s = R_x/m + ½, t = R_y/m + ½.",
            )
        desc = ex.tol.describe(lang)
        if ex.cube:
            shape_de = "R_x R_y R_z; Seite; s t" + ("; i j" if ex.size is not None else "")
            shape_en = "R_x R_y R_z; face; s t" + ("; i j" if ex.size is not None else "")
            eg_de = "z. B. 1/3 -2/3 0,67; -Y; 0,25 1/2" + ("; 1 2" if ex.size is not None else "")
            eg_en = "e.g. 1/3 -2/3 0.67; -Y; 0.25 1/2" + ("; 1 2" if ex.size is not None else "")
            fmt = tr(
                lang,
                de=f"Antwort: {shape_de}, Zeilen durch „;“ getrennt; die Seite als +X, -X, +Y, "
                f"-Y, +Z oder -Z; R, s und t exakt (als Bruch) oder {desc}"
                + ("; i, j als ganze Zahlen" if ex.size is not None else "")
                + f", {eg_de}",
                en=f"Answer: {shape_en}, rows separated by ';'; the face as +X, -X, +Y, -Y, +Z "
                f"or -Z; R, s and t exact (as fractions) or {desc}"
                + ("; i, j as whole numbers" if ex.size is not None else "")
                + f", {eg_en}",
            )
        else:
            fmt = tr(
                lang,
                de=f"Antwort: R_x R_y R_z; m; s t, Zeilen durch „;“ getrennt, exakt (als Bruch) "
                f"oder {desc}, z. B. 1/3 -2/3 2/3; 2,58; 0,63 0,24",
                en=f"Answer: R_x R_y R_z; m; s t, rows separated by ';', exact (as fractions) "
                f"or {desc}, e.g. 1/3 -2/3 2/3; 2.58; 0.63 0.24",
            )
        return kb.Statement(text=text, figures=tuple(figures), answer_format=fmt)

    def explain(self, params: Mapping[str, Any], lang: str) -> kb.Solution:
        ex = _Ex(params)
        plan = _Plan(ex, mistakes=False)
        r = ex.r_exact
        rv = plan.values["R"]
        ne = plan.values["NE"][0]
        places = ex.tol.canonical_places()
        exact_units = all(isinstance(c, Fraction) for c in (*ex.n, *ex.e))
        exact_r = all(isinstance(c, Fraction) for c in rv)

        def vec(v: Sequence[Number]) -> str:
            if all(isinstance(c, Fraction | int) for c in v):
                return point_text([Fraction(c) for c in v], lang)
            return point_text([float(c) for c in v], lang, 4)

        def dec(x: Number) -> str:
            return format_number(x, places if places is not None else 4, lang)

        len_n, len_e = _length_text(ex.n2, lang), _length_text(ex.e2, lang)
        ne_raw = em.dot(ex.n_raw, ex.e_raw)
        if exact_units:
            ne_sub = " + ".join(
                f"{_factor(a, lang)}·{_factor(b, lang)}" for a, b in zip(ex.n, ex.e, strict=True)
            )
            r_formula, r_sub = "R = 2(N̂·Ê)N̂ − Ê", f"2·{_factor(ne, lang)}·{vec(ex.n)} − {vec(ex.e)}"
        else:
            ne_sub = f"N·E/(|N|·|E|) = {num(ne_raw, lang)}/({len_n}·{len_e})"
            r_formula = "R = 2(N̂·Ê)N̂ − Ê = (2(N·E)/|N|²·N − E)/|E|"
            r_sub = (
                f"(2·{_factor(ne_raw, lang)}/{_factor(ex.n2, lang)}·{point_text(ex.n_raw, lang)}"
                " "
                f"− {point_text(ex.e_raw, lang)})/{len_e} = {point_text(ex.d, lang)}/{len_e}"
            )
        r_note = tr(
            lang,
            de="E zeigt zum Beobachter; R zeigt von der Fläche weg (GLSL: reflect(−E, N)).",
            en="E points to the viewer; R points away from the surface (GLSL: reflect(−E, N)).",
        )
        if not exact_r and ex.cube:
            r_note += tr(
                lang,
                de=f" Seite und (s, t) hängen nur von der Richtung ab: Sie folgen exakt aus "
                f"d = {point_text(ex.d, lang)} = |E|·R (Hauptachse und Verhältnisse).",
                en=f" The face and (s, t) depend on the direction only: they follow exactly from "
                f"d = {point_text(ex.d, lang)} = |E|·R (the major axis and the ratios).",
            )
        steps = [
            Step(
                title=tr(lang, de="Normieren", en="Normalise"),
                formula="N̂ = N/|N|, Ê = E/|E|",
                substitution=f"|N| = {len_n}, |E| = {len_e}",
                exact=f"N̂ = {vec(ex.n)}, Ê = {vec(ex.e)}" if exact_units else "",
                decimal="" if exact_units else f"{vec(ex.n)}, {vec(ex.e)}",
            ),
            Step(
                title=tr(lang, de=STEP_TITLES["NE"][0], en=STEP_TITLES["NE"][1]),
                formula="N̂·Ê = N̂_x·Ê_x + N̂_y·Ê_y + N̂_z·Ê_z",
                substitution=ne_sub,
                exact=fraction_text(ne) if isinstance(ne, Fraction) else "",
                decimal=dec(ne),
                note=tr(
                    lang,
                    de="Positiv: Der Beobachter liegt vor der Fläche.",
                    en="Positive: the viewer is in front of the surface.",
                ),
            ),
            Step(
                title=tr(lang, de=STEP_TITLES["R"][0], en=STEP_TITLES["R"][1]),
                formula=r_formula,
                formula_tex=r"R = 2(\hat N\cdot\hat E)\hat N - \hat E",
                substitution=r_sub,
                exact=vec(rv) if exact_r else "",
                decimal="" if exact_r else vec(rv),
                note=r_note,
            ),
        ]
        conventions: list[str] = []
        if ex.cube:
            face = int(plan.values["face"][0])
            tied = _tied(r)
            note = ""
            if len(tied) > 1:
                note = tr(
                    lang,
                    de="Gleich große Beträge: OpenGL überlässt die Wahl der Implementierung; "
                    "Mesas Regel entscheidet (z, wenn |z| ≥ |x| und |z| ≥ |y|, sonst x nur bei "
                    "|x| > |y|, sonst y).",
                    en="The magnitudes tie: OpenGL leaves the choice to the implementation; "
                    "Mesa's rule decides (z if |z| ≥ |x| and |z| ≥ |y|, else x only if "
                    "|x| > |y|, else y).",
                )
                conventions.append(note)
            steps.append(
                Step(
                    title=tr(lang, de=STEP_TITLES["face"][0], en=STEP_TITLES["face"][1]),
                    formula="max(|R_x|, |R_y|, |R_z|), " + tr(lang, de="Vorzeichen", en="sign"),
                    substitution=", ".join(
                        f"|{'R' if exact_r else 'd'}_{a}| = {num(abs(Fraction(c)), lang)}"
                        for a, c in zip("xyz", r, strict=True)
                    ),
                    exact=em.face_name(face),
                    note=note,
                )
            )
            sc, tc, ma, s, t = em.cube_coords(r, face)
            rowsc, rowtc, rowma = _table_row(face)
            steps.append(
                Step(
                    title=tr(lang, de=STEP_TITLES["st"][0], en=STEP_TITLES["st"][1]),
                    formula=f"{em.face_name(face)}: sc = {rowsc}, tc = {rowtc}, ma = {rowma}; "
                    "s = ½(sc/|ma| + 1), t = ½(tc/|ma| + 1)",
                    formula_tex=r"s=\tfrac12\left(\frac{s_c}{|m_a|}+1\right),\ "
                    r"t=\tfrac12\left(\frac{t_c}{|m_a|}+1\right)",
                    substitution=("" if exact_r else tr(lang, de="mit d: ", en="with d: "))
                    + f"sc = {num(sc, lang)}, tc = {num(tc, lang)}, "
                    f"ma = {num(ma, lang)}; "
                    f"s = ½({_factor(sc, lang)}/{_factor(abs(ma), lang)} + 1), "
                    f"t = ½({_factor(tc, lang)}/{_factor(abs(ma), lang)} + 1)",
                    exact=f"s = {fraction_text(s)}, t = {fraction_text(t)}",
                    decimal=f"s ≈ {dec(s)}, t ≈ {dec(t)}",
                )
            )
            if ex.size is not None:
                i, j = plan.values["texel"]
                steps.append(
                    Step(
                        title=tr(lang, de=STEP_TITLES["texel"][0], en=STEP_TITLES["texel"][1]),
                        formula="i = min(⌊s·n⌋, n − 1), j = min(⌊t·n⌋, n − 1)",
                        substitution=f"⌊{num(s, lang)}·{ex.size}⌋, ⌊{num(t, lang)}·{ex.size}⌋",
                        exact=point_text((int(i), int(j)), lang),
                        note=_clamp_note(ex, lang),
                    )
                )
        else:
            m = plan.values["m"][0]
            sx, tx = plan.values["st"]
            steps.append(
                Step(
                    title=STEP_TITLES["m"][0 if lang == "de" else 1],
                    formula="m = 2·√(R_x² + R_y² + (R_z + 1)²)",
                    formula_tex=r"m = 2\sqrt{R_x^2+R_y^2+(R_z+1)^2}",
                    substitution=f"2·√({num(Fraction(r[0]) ** 2, lang)} + "
                    f"{num(Fraction(r[1]) ** 2, lang)} + {num((Fraction(r[2]) + 1) ** 2, lang)})"
                    if exact_r
                    else f"2·√({dec(float(rv[0]) ** 2)} + {dec(float(rv[1]) ** 2)} + "
                    f"{dec((float(rv[2]) + 1) ** 2)})",
                    exact=fraction_text(m) if isinstance(m, Fraction) else "",
                    decimal=dec(m),
                )
            )
            steps.append(
                Step(
                    title=tr(lang, de=STEP_TITLES["st"][0], en=STEP_TITLES["st"][1]),
                    formula="s = R_x/m + ½, t = R_y/m + ½",
                    formula_tex=r"s=\frac{R_x}{m}+\tfrac12,\ t=\frac{R_y}{m}+\tfrac12",
                    substitution=f"s = {_factor(rv[0], lang)}/{_factor(m, lang)} + ½, "
                    f"t = {_factor(rv[1], lang)}/{_factor(m, lang)} + ½",
                    exact=(
                        f"s = {fraction_text(sx)}, t = {fraction_text(tx)}"
                        if isinstance(sx, Fraction) and isinstance(tx, Fraction)
                        else ""
                    ),
                    decimal=f"s ≈ {dec(sx)}, t ≈ {dec(tx)}",
                    note=tr(
                        lang,
                        de="Die Sphere-Map gilt im Kamerakoordinatensystem (Beobachter blickt "
                        "entlang −z).",
                        en="The sphere map works in eye space (the viewer looks along −z).",
                    ),
                )
            )
        exp = self.expected(params)
        exact_vals = exp.values
        exact_text = "; ".join(
            " ".join(
                em.face_name(int(v)) if exp.formats and exp.formats[i] == "face"
                else fraction_text(Fraction(v))
                if isinstance(v, Fraction) else dec(v)
                for i, v in enumerate(exact_vals)
                if i in idx
            )
            for idx in (exp.parts or (tuple(range(len(exact_vals))),))
        )  # fmt: skip
        return kb.Solution(
            steps=tuple(steps),
            answer_exact=exact_text,
            answer_decimal=exp.text_for(exp.values, lang),
            conventions=tuple(conventions),
        )


def _unit_note(ex: _Ex, lang: str) -> str:
    """Which of N and E the statement gives unnormalised."""
    n_raw, e_raw = ex.n2 != 1, ex.e2 != 1
    if n_raw and e_raw:
        return tr(lang, de=" (beide noch nicht normiert)", en=" (neither normalised yet)")
    if n_raw:
        return tr(lang, de=" (N noch nicht normiert)", en=" (N not normalised yet)")
    if e_raw:
        return tr(lang, de=" (E noch nicht normiert)", en=" (E not normalised yet)")
    return ""


def _factor(x: Number, lang: str) -> str:
    """A number as a factor or quotient part: fractions and negative numbers in parentheses,
    an irrational float to 4 places."""
    t = num(x, lang, 4) if isinstance(x, float) else num(x, lang)
    return f"({t})" if "/" in t or t.startswith("-") else t


def _length_text(q: Fraction, lang: str) -> str:
    """√q as text: the rational root, else ``√q``."""
    root = em.rational_sqrt(q)
    if root is not None:
        return num(root, lang)
    t = num(q, lang)
    return f"√{t}" if "/" not in t else f"√({t})"


def _clamp_note(ex: _Ex, lang: str) -> str:
    """Mesa clamps on cube maps whatever the wrap mode (the sheet's mode named)."""
    mode = f" ({ex.wrap})" if ex.wrap else ""
    return tr(
        lang,
        de="Mesa begrenzt bei Cube-Maps immer auf den Rand (GL_CLAMP_TO_EDGE), gleich welcher "
        f"Wrap-Modus eingestellt ist{mode}.",
        en=f"Mesa clamps to the edge on cube maps whatever the wrap mode{mode}.",
    )


def _table_row(face: int) -> tuple[str, str, str]:
    (ia, sa), (ib, sb), (im, _) = em.CUBE_TABLE[face]
    axes = "xyz"

    def signed(i: int, sign: int) -> str:
        return ("−" if sign < 0 else "+") + "r" + axes[i]

    return signed(ia, sa), signed(ib, sb), "r" + axes[im]


def _cube_table(lang: str) -> Figure:
    rows = [[name, *_table_row(em.FACE_CODES[name])] for name in em.FACES]
    return Figure(
        "table",
        {
            "header": [tr(lang, de="Seite", en="face"), "sc", "tc", "ma"],
            "rows": rows,
            "picture": "cube",  # also drawn as the unfolded cross
        },
        caption=tr(
            lang,
            de="OpenGL-Tabelle der Cube-Map-Seiten (OpenGL 4.6, Tabelle 8.19)",
            en="OpenGL's table of cube-map faces (OpenGL 4.6, Table 8.19)",
        ),
    )


KIND = EnvmapKind(
    name="envmap",
    title_de="Environment-Mapping: Reflexionsvektor, Cube- und Sphere-Map",
    title_en="Environment mapping: reflection vector, cube and sphere maps",
    messages={
        "reflect-toward": (
            "R zeigt in die falsche Richtung: gespiegelt wird der Vektor zum Beobachter an der "
            "Normalen, R = 2(N·E)N − E zeigt von der Fläche weg. Vertauschte Vorzeichen (oder "
            "−E statt E) kehren R um.",
            "R points the wrong way: the vector to the viewer is mirrored about the normal, and "
            "R = 2(N·E)N − E points away from the surface. Swapped signs (or −E in place of E) "
            "turn R around.",
        ),
        "not-normalised": (
            "N und E wurden nicht normiert: Die Formel R = 2(N·E)N − E gilt für Einheitsvektoren.",
            "N and E were not normalised: the formula R = 2(N·E)N − E holds for unit vectors.",
        ),
        "minor-axis": (
            "Die Seite wurde nach der kleinsten Komponente gewählt: Die Cube-Map nimmt die "
            "Hauptachse, die Komponente mit dem größten Betrag.",
            "The face was chosen by the smallest component: the cube map takes the major axis, "
            "the component of largest magnitude.",
        ),
        "tie-rule": (
            "Bei gleich großen Beträgen entscheidet die Implementierung; hier gilt Mesas Regel: "
            "z vor x, x nur bei |x| > |y|, sonst y.",
            "When magnitudes tie the implementation decides; here Mesa's rule applies: z before "
            "x, x only if |x| > |y|, else y.",
        ),
        "st-swapped": (
            "s und t sind vertauscht: s kommt aus sc, t aus tc (bei der Sphere-Map aus R_x "
            "und R_y).",
            "s and t are swapped: s comes from sc, t from tc (for the sphere map from R_x and "
            "R_y).",
        ),
        "sc-sign": (
            "Das Vorzeichen von sc stimmt nicht: Die Tabelle gibt für jede Seite an, welche "
            "Komponente mit welchem Vorzeichen sc ist.",
            "The sign of sc is wrong: the table gives, for each face, which component with which "
            "sign is sc.",
        ),
        "tc-sign": (
            "Das Vorzeichen von tc stimmt nicht: auf den Seiten ±X und ±Z ist tc = −r_y, t läuft "
            "also nach unten; die Tabelle gilt Seite für Seite.",
            "The sign of tc is wrong: on the faces ±X and ±Z, tc = −r_y, so t runs downwards; "
            "the table holds face by face.",
        ),
        "ma-not-abs": (
            "Geteilt wurde durch ma statt durch |ma|: auf den negativen Seiten kehrt das beide "
            "Koordinaten um.",
            "The division was by ma instead of |ma|: on the negative faces that flips both "
            "coordinates.",
        ),
        "texel-round": (
            "Der Texelindex wurde gerundet: GL_NEAREST nimmt ⌊s·n⌋, also abrunden.",
            "The texel index was rounded: GL_NEAREST takes ⌊s·n⌋, i.e. rounds down.",
        ),
        "sphere-no-plus-one": (
            "In m fehlt das +1 bei R_z: m = 2·√(R_x² + R_y² + (R_z + 1)²), nicht 2·|R|.",
            "m lacks the +1 on R_z: m = 2·√(R_x² + R_y² + (R_z + 1)²), not 2·|R|.",
        ),
        "sphere-no-factor-2": (
            "Der Faktor 2 vor der Wurzel fehlt in m.",
            "The factor 2 in front of the square root is missing in m.",
        ),
        "sphere-no-half": (
            "Das + ½ fehlt: s und t liegen in [0; 1], R_x/m und R_y/m in [−½; ½].",
            "The + ½ is missing: s and t lie in [0, 1], R_x/m and R_y/m in [−½, ½].",
        ),
        "reflect-plus-e": (
            "In R = 2(N·E)N − E wird E abgezogen, nicht addiert: Mit + E ist R nicht E an der "
            "Normalen gespiegelt, sondern liegt auf der Seite von E und ist länger als 1.",
            "In R = 2(N·E)N − E, E is subtracted, not added: with + E, R is not E mirrored "
            "about the normal but lies on E's side and is longer than 1.",
        ),
        "face-sign": (
            "Die Seite hat das falsche Vorzeichen: Sie folgt dem Vorzeichen der Hauptachse von "
            "R (ein negatives R_x liest die Seite −X).",
            "The face has the wrong sign: it follows the sign of R's major axis (a negative "
            "R_x reads the face −X).",
        ),
        "st-no-plus-one": (
            "Das + 1 fehlt: s = ½(sc/|ma| + 1) bildet sc/|ma| aus [−1; 1] auf [0; 1] ab, ebenso t.",
            "The + 1 is missing: s = ½(sc/|ma| + 1) maps sc/|ma| from [−1, 1] to [0, 1], and "
            "likewise t.",
        ),
        "st-no-half": (
            "Der Faktor ½ fehlt: s = ½(sc/|ma| + 1) bildet sc/|ma| aus [−1; 1] auf [0; 1] ab, "
            "ebenso t.",
            "The factor ½ is missing: s = ½(sc/|ma| + 1) maps sc/|ma| from [−1, 1] to [0, 1], "
            "and likewise t.",
        ),
    },
)


def _gl_compare(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    """R from GLSL's reflect(−E, N); for a cube map the face and texel Mesa samples
    (GL_NEAREST on a cube map whose texels hold their own face and index) and (s, t) (GL_LINEAR
    on a face whose texels hold their centres, exact inside the face)."""
    from cgtutor.gl.envmap import reflect_on_gpu, sample_cube_faces, sample_cube_st

    ex = _Ex(params)
    plan = _Plan(ex, mistakes=False)
    r = plan.values["R"]
    got = reflect_on_gpu([[float(c) for c in ex.n]], [[float(c) for c in ex.e]])[0]
    for name, key, val in zip(("R_x", "R_y", "R_z"), r, got, strict=True):
        ok = abs(float(key) - float(val)) <= 1e-5
        text = (
            f"{float(key):.6f}"
            if isinstance(key, float)
            else f"{num(key, lang)} ≈ {float(key):.6f}"
        )
        out.rows.append((name, text, f"{float(val):.6f}", ok))
    if not ex.cube:
        out.notes.append(
            tr(
                lang,
                de="Die Sphere-Map (GL_SPHERE_MAP) gibt es nur im alten Fixed-Function-OpenGL; "
                "verglichen wird hier nur R.",
                en="The sphere map (GL_SPHERE_MAP) exists only in legacy fixed-function OpenGL; "
                "only R is compared here.",
            )
        )
        return
    direction = [[float(c) for c in r]]
    n = ex.size or 1
    face, i, j = sample_cube_faces(direction, n, ex.wrap or "GL_CLAMP_TO_EDGE")[0]
    key_face = int(plan.values["face"][0])
    out.rows.append(
        (tr(lang, de="Seite", en="face"), em.face_name(key_face),
         em.face_name(int(face)) if int(face) in em.FACE_CODES.values() else str(face),
         int(face) == key_face)
    )  # fmt: skip
    s_gl, t_gl = sample_cube_st(direction)[0]
    for name, key, val in zip(("s", "t"), plan.values["st"], (s_gl, t_gl), strict=True):
        ok = abs(float(key) - float(val)) <= 1e-4
        out.rows.append((name, f"{num(key, lang)} ≈ {float(key):.6f}", f"{float(val):.6f}", ok))
    if ex.size is not None:
        ki, kj = (int(v) for v in plan.values["texel"])
        out.rows.append(("(i, j)", f"({ki}, {kj})", f"({int(i)}, {int(j)})", (ki, kj) == (i, j)))
    out.notes.append(
        tr(
            lang,
            de="Der Treiber liest s und t mit GL_LINEAR aus einer Seite, deren Texel jeweils ihre "
            "eigene Mittelpunktkoordinate speichern; das ist bis auf float32-Rundung genau "
            "(außer im halben Randtexel).",
            en="The driver's s and t are read with GL_LINEAR from a face whose texels hold their "
            "own centres: exact to float32 rounding, except within half a texel of the edge.",
        )
    )
