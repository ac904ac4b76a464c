"""Exercise kind ``bump``: Blinn's perturbed normal from a height grid, and its diffuse term.

docs/conventions.md §7 ("Bump mapping", after J. F. Blinn, "Simulation of wrinkled surfaces",
SIGGRAPH 1978): on a flat patch with unit tangent T = ∂P/∂u, unit bitangent B = ∂P/∂v and
normal N = T × B, the height field h moves the point to P' = P + h·N, and the perturbed normal
is N' = normalize(N − h_u·T − h_v·B). h_u and h_v are finite differences of the height grid
(spacing 1), forward or central as the statement says. The diffuse factor with N' is
max(N'·L, 0) beside max(N·L, 0) with the unperturbed normal (docs/conventions.md §1; white
light, r_d = 1), L = l/|l|.

h_u, h_v are exact; N' and the diffuse factors bring square roots and are correctly rounded
floats (exact where the root is rational), asked to 3 places like the lighting kinds.

The variant ``question = "gouraud"`` asks, as a multiple choice, why Gouraud shading cannot
show a bump map: it evaluates the lighting at the vertices with their normals and
interpolates colours, while the perturbed normals exist per pixel only. Its wrong options are
named misconceptions.

Parameters (JSON/TOML form, as :meth:`BumpKind.validate` returns them)::

    question = "value"                   # or "gouraud" (then only `options` besides)
    heights = [[0, 0.1, 0.3],            # h[j][i]: row j along v (row 0 first), column i
               [0.1, 0.2, 0.5],          # along u, grid spacing 1
               [0.2, 0.4, 0.6]]
    at = [1, 1]                          # the grid point (i, j)
    differences = "central"              # or "forward"
    tangent = [1, 0, 0]                  # optional, a unit vector (default (1, 0, 0))
    bitangent = [0, 1, 0]                # optional, unit and orthogonal to T (default (0, 1, 0))
    light = [2, 1, 2]                    # direction towards the light (normalised: L = l/|l|)
    tolerance = { places = 3 }           # optional (default: 3 places)

The answer: h_u h_v; N'_x N'_y N'_z; max(N'·L, 0) max(N·L, 0). Its parts build on each other
(h_u, h_v → N' → max(N'·L, 0)): a part computed correctly from the student's own earlier part
earns its credit (:meth:`BumpKind.follow_through`).
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from cgtutor.answers import Tolerance
from cgtutor.errors import DomainError, SheetError
from cgtutor.kinds import base as kb
from cgtutor.kinds import choice
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import (
    COPIED_INPUT,
    Expected,
    Given,
    Misconception,
    Number,
    Solution,
    Step,
    TutorStep,
    tr,
)
from cgtutor.kinds.text import num, paren, point_text
from cgtutor.math.maps import (
    Differences,
    cross_exact,
    dot_exact,
    height_differences,
    perturbed_direction,
    rational_sqrt,
    sqrt_ratio,
    unit_exact,
)

VALUE, GOURAUD = "value", "gouraud"
QUESTIONS = (VALUE, GOURAUD)
VALUE_FIELDS = ("question", "heights", "at", "differences", "tangent", "bitangent", "light",
                "tolerance")  # fmt: skip
MIN_GRID, MAX_GRID = 2, 8
MAX_HEIGHT = Fraction(1000)
MAX_LIGHT = Fraction(1000)
DEFAULT_T = (Fraction(1), Fraction(0), Fraction(0))
DEFAULT_B = (Fraction(0), Fraction(1), Fraction(0))
DEFAULT_PLACES = 3
DEFAULT_TOLERANCE = Tolerance.places(DEFAULT_PLACES)
LABELS = ("h_u", "h_v", "N'x", "N'y", "N'z", "max(N'·L,0)", "max(N·L,0)")
ROWS = (2, 3, 2)
PARTS = ((0, 1), (2, 3, 4), (5,), (6,))
#: Answers are told apart when a component differs by more than this many half-widths.
SEPARATION = 3

# -- generator ---------------------------------------------------------------------------------
GEN_SIZES = (3, 4, 5)
GEN_TENTHS = (0, 8)
#: Patches: (T, B) with N = T × B — the xy-plane, the floor (N = +y), a wall (N = +x), and a
#: tangent frame turned in the plane (3/5, 4/5, 0).
GEN_FRAMES: tuple[tuple[tuple[Fraction, ...], tuple[Fraction, ...]], ...] = tuple(
    (tuple(Fraction(c) for c in t), tuple(Fraction(c) for c in b))
    for t, b in (
        ((1, 0, 0), (0, 1, 0)),
        ((1, 0, 0), (0, 1, 0)),
        ((1, 0, 0), (0, 0, -1)),
        ((0, 1, 0), (0, 0, 1)),
        (("3/5", "4/5", 0), ("-4/5", "3/5", 0)),
    )
)
#: Light directions with whole lengths (L = l/|l| is rational), signs drawn at random.
GEN_LIGHTS = ((1, 2, 2), (2, 1, 2), (2, 2, 1), (0, 3, 4), (3, 0, 4), (4, 0, 3), (0, 4, 3),
              (2, 3, 6), (3, 2, 6), (6, 2, 3), (1, 4, 8), (4, 4, 7), (4, 1, 8))  # fmt: skip
GEN_CHOICE_ONE_IN = 5
MIN_DIFFUSE = 0.05
MAX_TRIES = 400
REQUIRED = frozenset({"no-renormalize", "height-sign", "unperturbed-diffuse"})

# -- the Gouraud question --------------------------------------------------------------------
OPTIONS: dict[str, tuple[str, str]] = {
    # Options of like length and form (issue 21: the longest option must not be the key):
    # each a claim and its reason, about 100 to 130 characters.
    choice.CORRECT: (
        "Gouraud-Shading beleuchtet nur an den Eckpunkten, mit deren Normalen; die perturbierten "
        "Normalen N' gibt es nur je Pixel.",
        "Gouraud shading lights only at the vertices, with their normals; the perturbed "
        "normals N' arise only per pixel.",
    ),
    "gouraud-interpolates-normals": (
        "Gouraud-Shading interpoliert die Normalen, normiert sie aber nicht, so dass die "
        "perturbierten Normalen dort zu kurz werden.",
        "Gouraud shading interpolates the normals but does not normalise them, so the "
        "perturbed normals come out too short.",
    ),
    "bump-moves-vertices": (
        "Bump-Mapping verschiebt die Eckpunkte, Gouraud-Shading rechnet aber weiter mit den "
        "ursprünglichen Positionen.",
        "Bump mapping moves the vertices, but Gouraud shading goes on computing with the "
        "original vertex positions.",
    ),
    "gouraud-no-textures": (
        "Gouraud-Shading kann überhaupt keine Texturen verwenden, also auch keine Höhenkarte "
        "für die Normalen.",
        "Gouraud shading cannot use textures at all, so it cannot use a height map for the "
        "normals either.",
    ),
    "bump-specular-only": (
        "Bump-Mapping ändert nur den spekularen Anteil, und Gouraud-Shading lässt den "
        "spekularen Anteil ganz weg.",
        "Bump mapping changes only the specular term, and Gouraud shading leaves the specular "
        "term out entirely.",
    ),
}
DEFAULT_OPTIONS = tuple(OPTIONS)
#: The question's text (German, English); the options follow it.
QUESTION = (
    "Ein Dreiecksnetz trägt eine Bump-Map (eine Höhenkarte, aus der die perturbierte "
    "Normale N' = n/|n| mit n = N − h_u·T − h_v·B gebildet wird). Warum zeigt "
    "Gouraud-Shading die Unebenheiten nicht?",
    "A triangle mesh carries a bump map (a height map from which the perturbed normal "
    "N' = n/|n| with n = N − h_u·T − h_v·B is formed). Why does Gouraud shading not show the "
    "bumps?",
)

#: The worked solution of the question: title, formula, reasoning (German, English).
REASONING: tuple[choice.Reasoning, ...] = (
    (
        ("Wo wird beleuchtet?", "Where is the lighting evaluated?"),
        (
            "Gouraud: Farbe je Eckpunkt, dann Farben interpolieren",
            "Gouraud: a colour per vertex, then interpolate the colours",
        ),
        (
            "Gouraud: an den Eckpunkten, mit den Normalen der Eckpunkte; "
            "dazwischen werden Farben interpoliert.",
            "Gouraud: at the vertices, with the vertices' normals; in "
            "between, colours are interpolated.",
        ),
    ),
    (
        ("Wo entsteht N'?", "Where does N' arise?"),
        (
            "N' = n/|n| mit n = N − h_u·T − h_v·B, je Pixel",
            "N' = n/|n| with n = N − h_u·T − h_v·B, per pixel",
        ),
        (
            "Je Pixel aus der Höhenkarte (h_u, h_v am Fragment). Nur "
            "Beleuchtung je Pixel (Phong-Shading) kann sie zeigen.",
            "Per pixel, from the height map (h_u, h_v at the fragment). "
            "Only per-pixel lighting (Phong shading) can show it.",
        ),
    ),
)

MESSAGES: dict[str, tuple[str, str]] = {
    "no-renormalize": (
        "N − h_u·T − h_v·B wurde nicht normiert. Die perturbierte Normale muss die Länge 1 "
        "haben, sonst ist N'·L kein Kosinus: N' = n/|n| mit n = N − h_u·T − h_v·B.",
        "N − h_u·T − h_v·B was not normalised. The perturbed normal must have length 1, "
        "otherwise N'·L is no cosine: N' = n/|n| with n = N − h_u·T − h_v·B.",
    ),
    "height-sign": (
        "Die Höhendifferenzen wurden in die falsche Richtung angebracht (N + h_u·T + h_v·B). "
        "Steigt die Höhe in u-Richtung, kippt die Normale nach −T: N − h_u·T − h_v·B.",
        "The height differences were applied the wrong way (N + h_u·T + h_v·B). Where the "
        "height rises along u the normal tilts towards −T: N − h_u·T − h_v·B.",
    ),
    "forward-not-central": (
        "Es wurden Vorwärtsdifferenzen h[i+1] − h[i] gebildet; verlangt sind zentrale "
        "Differenzen (h[i+1] − h[i−1])/2.",
        "Forward differences h[i+1] − h[i] were taken; central differences "
        "(h[i+1] − h[i−1])/2 are asked.",
    ),
    "central-not-forward": (
        "Es wurden zentrale Differenzen (h[i+1] − h[i−1])/2 gebildet; verlangt sind "
        "Vorwärtsdifferenzen h[i+1] − h[i].",
        "Central differences (h[i+1] − h[i−1])/2 were taken; forward differences "
        "h[i+1] − h[i] are asked.",
    ),
    "central-no-half": (
        "Bei der zentralen Differenz fehlt der Faktor ½: Die beiden Nachbarn liegen zwei "
        "Gitterabstände auseinander, h_u = (h[i+1] − h[i−1])/2.",
        "The central difference lacks the factor ½: the two neighbours are two grid steps "
        "apart, h_u = (h[i+1] − h[i−1])/2.",
    ),
    "axes-swapped": (
        "h_u und h_v sind vertauscht: h_u ist die Änderung entlang u (Spalte i, Richtung T), "
        "h_v die entlang v (Zeile j, Richtung B).",
        "h_u and h_v are swapped: h_u is the change along u (column i, direction T), h_v the "
        "one along v (row j, direction B).",
    ),
    "unperturbed-diffuse": (
        "Der diffuse Anteil mit Bump-Map wurde mit der nicht perturbierten Normalen N berechnet; "
        "gerade dafür wird N' gebildet: max(N'·L, 0).",
        "The diffuse term with the bump map was computed with the unperturbed normal N; N' is "
        "formed exactly for it: max(N'·L, 0).",
    ),
    "light-not-normalized": (
        "Die Lichtrichtung l wurde nicht normiert. Im Kosinus steht L = l/|l| mit Länge 1.",
        "The light direction l was not normalised. The cosine takes L = l/|l| of length 1.",
    ),
    "backward-differences": (
        "Das sind Rückwärtsdifferenzen h(i) − h(i − 1); verlangt sind Vorwärtsdifferenzen: "
        "h_u = h(i + 1, j) − h(i, j), h_v = h(i, j + 1) − h(i, j).",
        "These are backward differences h(i) − h(i − 1); forward differences are asked: "
        "h_u = h(i + 1, j) − h(i, j), h_v = h(i, j + 1) − h(i, j).",
    ),
    "grid-transposed": (
        "Zeile und Spalte des Höhenfelds sind vertauscht: h[j][i] steht in Zeile j (entlang "
        "v) und Spalte i (entlang u).",
        "Row and column of the height grid are exchanged: h[j][i] is in row j (along v) and "
        "column i (along u).",
    ),
    "v-direction-reversed": (
        "v läuft hier in die falsche Richtung: Zeile j + 1 liegt in Richtung +v (in der "
        "Tabelle über Zeile j, die oberste Zeile steht zuerst), also h_v aus der Zeile j + 1.",
        "v runs the wrong way here: row j + 1 lies towards +v (in the table above row j, the "
        "top row comes first), so h_v comes from row j + 1.",
    ),
    "gouraud-interpolates-normals": (
        "Normalen interpolieren (und normieren) ist Phong-Shading. Gouraud-Shading "
        "interpoliert die an den Eckpunkten berechneten Farben.",
        "Interpolating (and normalising) normals is Phong shading. Gouraud shading "
        "interpolates the colours computed at the vertices.",
    ),
    "bump-moves-vertices": (
        "Bump-Mapping verschiebt keine Geometrie, es ändert nur die Normalen für die "
        "Beleuchtung. (Die Geometrie verschiebt erst das Displacement-Mapping.)",
        "Bump mapping moves no geometry; it only changes the normals used for lighting "
        "(moving geometry is displacement mapping).",
    ),
    "gouraud-no-textures": (
        "Auch Gouraud-schattierte Dreiecke können texturiert werden. Entscheidend ist, wo das "
        "Beleuchtungsmodell ausgewertet wird.",
        "Gouraud-shaded triangles can be textured as well. What matters is where the lighting "
        "model is evaluated.",
    ),
    "bump-specular-only": (
        "Die perturbierte Normale ändert auch den diffusen Anteil (N'·L), und Gouraud-Shading "
        "kann den spekularen Anteil an den Eckpunkten sehr wohl berechnen.",
        "The perturbed normal changes the diffuse term too (N'·L), and Gouraud shading can "
        "well compute the specular term at the vertices.",
    ),
}

Vec = tuple[Fraction, ...]


# --------------------------------------------------------------------------------------------
# the model
# --------------------------------------------------------------------------------------------


class _Setup:
    """The validated exercise, exactly."""

    def __init__(self, params: Mapping[str, Any]) -> None:
        self.heights = tuple(tuple(schema.exact(v) for v in row) for row in params["heights"])
        self.i, self.j = (int(c) for c in params["at"])
        self.scheme = Differences(params["differences"])
        self.T = tuple(schema.exact(c) for c in params.get("tangent", DEFAULT_T))
        self.B = tuple(schema.exact(c) for c in params.get("bitangent", DEFAULT_B))
        self.N = cross_exact(self.T, self.B)
        self.l = tuple(schema.exact(c) for c in params["light"])
        self.ll = dot_exact(self.l, self.l)
        self.tol = schema.tolerance_of(params, DEFAULT_TOLERANCE)

    def dh(self, scheme: Differences | None = None) -> tuple[Fraction, Fraction]:
        return height_differences(self.heights, self.i, self.j, scheme or self.scheme)

    def normal(self, hu: Fraction, hv: Fraction, *, sign: int = -1, unit: bool = True
               ) -> tuple[Number, ...]:  # fmt: skip
        n = perturbed_direction(self.T, self.B, hu, hv, sign)
        return unit_exact(n) if unit else n

    def cosine(self, n: Sequence[Number], *, normalized_light: bool = True) -> Number:
        """max(n·L, 0) with L = l/|l| (or l itself): exact when n is exact and |l| rational."""
        if all(isinstance(c, Fraction) for c in n):
            p = dot_exact([Fraction(c) for c in n], self.l)
            if p <= 0:
                return Fraction(0)
            return sqrt_ratio(p, self.ll) if normalized_light else p
        p_f = sum(float(a) * float(b) for a, b in zip(n, self.l, strict=True))
        if p_f <= 0:
            return Fraction(0)
        return p_f / float(self.ll) ** 0.5 if normalized_light else p_f

    def answer(self, hu: Fraction, hv: Fraction) -> tuple[Number, ...]:
        Np = self.normal(hu, hv)
        return (hu, hv, *Np, self.cosine(Np), self.cosine(self.N))


def _exact_cosine(st: _Setup, hu: Fraction, hv: Fraction) -> Number:
    """max(N'·L, 0) = (n·l)/√(|n|²·|l|²), correctly rounded (n = N − h_u·T − h_v·B)."""
    n = perturbed_direction(st.T, st.B, hu, hv)
    p = dot_exact(n, st.l)
    if p <= 0:
        return Fraction(0)
    return sqrt_ratio(p, dot_exact(n, n) * st.ll)


def _key_values(st: _Setup, hu: Fraction, hv: Fraction) -> tuple[Number, ...]:
    return (hu, hv, *st.normal(hu, hv), _exact_cosine(st, hu, hv), st.cosine(st.N))


def _dh_mistakes(st: _Setup) -> list[tuple[str, tuple[Fraction, Fraction]]]:
    hu, hv = st.dh()
    out: list[tuple[str, tuple[Fraction, Fraction]]] = []
    if st.scheme is Differences.CENTRAL:
        out.append(("forward-not-central", st.dh(Differences.FORWARD)))
        out.append(("central-no-half", (2 * hu, 2 * hv)))
    else:
        try:
            out.append(("central-not-forward", st.dh(Differences.CENTRAL)))
        except DomainError:  # no neighbour at i − 1 or j − 1: that mistake cannot be made
            pass
    out.append(("axes-swapped", (hv, hu)))
    return out


def _normal_mistakes(st: _Setup, hu: Fraction, hv: Fraction
                     ) -> list[tuple[str, tuple[Number, ...]]]:  # fmt: skip
    """N' and max(N'·L, 0) as the named normal mistakes give them, from h_u, h_v."""
    raw = st.normal(hu, hv, unit=False)
    plus = st.normal(hu, hv, sign=+1)
    return [
        ("no-renormalize", (*raw, st.cosine(raw))),
        ("height-sign", (*plus, st.cosine(plus))),
    ]


def _whole_mistakes(st: _Setup, dh: tuple[Fraction, Fraction] | None = None,
                    Np: Sequence[Number] | None = None) -> list[Misconception]:  # fmt: skip
    """Whole-answer mistakes; with the student's own h_u, h_v (``dh``) and N' (``Np``) the
    later mistakes are computed from them, the earlier ones are left out."""
    d = st.cosine(st.N)
    out: list[Misconception] = []
    if dh is None:
        for code, (a, b) in _dh_mistakes(st):
            out.append(Misconception(code, _key_values(st, a, b)))
        dh = st.dh()
    if Np is None:
        for code, v in _normal_mistakes(st, *dh):
            out.append(Misconception(code, (*dh, *v, d)))
        Np = st.normal(*dh)
    Np = tuple(Np)
    out.append(Misconception("unperturbed-diffuse", (*dh, *Np, d, d)))
    if rational_sqrt(st.ll) != 1:
        out.append(Misconception(
            "light-not-normalized",
            (*dh, *Np, st.cosine(Np, normalized_light=False),
             st.cosine(st.N, normalized_light=False)),
        ))  # fmt: skip
    return out


def _finer_mistakes(st: _Setup) -> list[Misconception]:
    """The mistakes named after :func:`_whole_mistakes` (:func:`add_distinct`): backward
    differences for forward ones, the grid read transposed, v running against the rows."""
    h, i, j = st.heights, st.i, st.j
    rows = len(h)
    out: list[tuple[str, tuple[Fraction, Fraction]]] = []
    if st.scheme is Differences.FORWARD and i >= 1 and j >= 1:
        out.append(("backward-differences", (h[j][i] - h[j][i - 1], h[j][i] - h[j - 1][i])))
    others = (
        ("grid-transposed", tuple(zip(*h, strict=True)), i, j),
        ("v-direction-reversed", tuple(reversed(h)), i, rows - 1 - j),
    )
    for code, grid, ii, jj in others:
        try:
            out.append((code, height_differences(grid, ii, jj, st.scheme)))
        except (DomainError, IndexError):
            continue
    return [Misconception(c, _key_values(st, a, b)) for c, (a, b) in out]


def _value_expected(params: Mapping[str, Any]) -> Expected:
    st = _Setup(params)
    return Expected(values=_key_values(st, *st.dh()), labels=LABELS, tolerance=st.tol,
                    rows=ROWS, parts=PARTS)  # fmt: skip


def _coincide(a: Sequence[Number], b: Sequence[Number], tol: Tolerance) -> bool:
    return len(a) == len(b) and all(
        abs(float(x) - float(y)) <= SEPARATION * tol.float_band(float(y))
        for x, y in zip(a, b, strict=True)
    )


def _separated(exp: Expected, answers: Sequence[Sequence[Number]]) -> bool:
    """The key and the given answers pairwise apart by more than SEPARATION half-widths."""
    return kb.all_apart(exp, answers, _coincide)


def _clean(
    key: Sequence[Number], exp: Expected, mis: Sequence[Misconception]
) -> tuple[Misconception, ...]:
    """Step mistakes an answer can show (:func:`~cgtutor.kinds.base.step_mistakes`)."""
    return kb.step_mistakes(exp, key, [(m.code, m.values) for m in mis])


def _json(x: Fraction) -> int | str:
    return schema.to_json_number(x)


# --------------------------------------------------------------------------------------------
# the kind
# --------------------------------------------------------------------------------------------


class BumpKind(kb.Kind):
    """Blinn's perturbed normal and its diffuse term."""

    def generate(self, rng: random.Random) -> dict[str, Any]:
        if rng.randint(1, GEN_CHOICE_ONE_IN) == 1:
            return choice.draw(rng, GOURAUD, DEFAULT_OPTIONS)
        for _ in range(MAX_TRIES):
            p = self._draw(rng)
            if p is None:
                continue
            st = _Setup(p)
            hu, hv = st.dh()
            if hu == 0 or hv == 0 or hu == hv:
                continue
            exp = self.expected(p)
            if not MIN_DIFFUSE <= float(exp.values[5]) or float(exp.values[6]) >= 1:
                continue
            if self.teaching(p, REQUIRED, apart=_coincide) is None:
                continue
            if not all(_separated(s.expected, [m.values for m in s.mistakes])
                       for s in self.steps(p)):  # fmt: skip
                continue
            return p
        raise RuntimeError("no acceptable bump exercise found")  # pragma: no cover

    def _draw(self, rng: random.Random) -> dict[str, Any] | None:
        w, h = rng.choice(GEN_SIZES), rng.choice(GEN_SIZES)
        heights = [[Fraction(rng.randint(*GEN_TENTHS), 10) for _ in range(w)] for _ in range(h)]
        i, j = rng.randint(1, w - 2), rng.randint(1, h - 2)
        T, B = rng.choice(GEN_FRAMES)
        N = cross_exact(T, B)
        base = list(rng.choice(GEN_LIGHTS))
        rng.shuffle(base)
        light = [c * rng.choice((-1, 1)) for c in base]
        cos = dot_exact(N, light)
        if cos <= 0:
            return None
        p: dict[str, Any] = {
            "question": VALUE,
            "heights": [[_json(v) for v in row] for row in heights],
            "at": [i, j],
            "differences": str(rng.choice(tuple(Differences))),
        }
        if (T, B) != (DEFAULT_T, DEFAULT_B):
            p["tangent"] = [_json(c) for c in T]
            p["bitangent"] = [_json(c) for c in B]
        p["light"] = light
        return p

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        if choice.question_of(params, QUESTIONS, exercise=exercise) == GOURAUD:
            return choice.validate(params, GOURAUD, DEFAULT_OPTIONS, exercise=exercise)
        schema.no_unknown(params, VALUE_FIELDS, exercise=exercise)
        raw = schema.require(params, "heights", exercise=exercise)
        if (not isinstance(raw, Sequence) or isinstance(raw, str)
                or not MIN_GRID <= len(raw) <= MAX_GRID):  # fmt: skip
            raise SheetError(f"expected a list of {MIN_GRID} to {MAX_GRID} rows (row j = 0 first)",
                             exercise=exercise, field="heights",
                             message_de=f"erwartet wird eine Liste aus {MIN_GRID} bis {MAX_GRID} "
                             "Zeilen (Zeile j = 0 zuerst)")  # fmt: skip
        heights: list[list[int | str]] = []
        for j, row in enumerate(raw):
            fld = f"heights[{j}]"
            if (not isinstance(row, Sequence) or isinstance(row, str)
                    or not MIN_GRID <= len(row) <= MAX_GRID):  # fmt: skip
                raise SheetError(f"expected a row of {MIN_GRID} to {MAX_GRID} heights",
                                 exercise=exercise, field=fld,
                                 message_de=f"erwartet wird eine Zeile aus {MIN_GRID} bis "
                                 f"{MAX_GRID} Höhenwerten")  # fmt: skip
            if heights and len(row) != len(heights[0]):
                raise SheetError("every row must have as many heights as row 0",
                                 exercise=exercise, field=fld,
                                 message_de="jede Zeile muss so viele Höhenwerte haben wie "
                                 "Zeile 0")  # fmt: skip
            heights.append([
                _json(schema.number(v, exercise=exercise, field=f"{fld}[{i}]",
                                    minimum=-MAX_HEIGHT, maximum=MAX_HEIGHT))
                for i, v in enumerate(row)
            ])  # fmt: skip
        w, h = len(heights[0]), len(heights)
        scheme = params.get("differences", str(Differences.CENTRAL))
        schema.choice(scheme, [str(d) for d in Differences], exercise=exercise, field="differences")
        at = schema.require(params, "at", exercise=exercise)
        schema.sized(at, 2, "expected the grid point [i, j]",
                     "erwartet wird der Gitterpunkt [i, j]",
                     exercise=exercise, field="at")  # fmt: skip
        lo = 1 if scheme == Differences.CENTRAL else 0
        i = schema.integer(at[0], exercise=exercise, field="at[0]", minimum=lo, maximum=w - 2)
        j = schema.integer(at[1], exercise=exercise, field="at[1]", minimum=lo, maximum=h - 2)
        out: dict[str, Any] = {"question": VALUE, "heights": heights, "at": [i, j],
                               "differences": scheme}  # fmt: skip
        if "tangent" in params or "bitangent" in params:
            T = schema.vector(params.get("tangent", list(DEFAULT_T)), 3, exercise=exercise,
                              field="tangent")  # fmt: skip
            B = schema.vector(params.get("bitangent", list(DEFAULT_B)), 3, exercise=exercise,
                              field="bitangent")  # fmt: skip
            for name, v in (("tangent", T), ("bitangent", B)):
                if dot_exact(v, v) != 1:
                    raise SheetError(
                        "must be a unit vector (length exactly 1)",
                        exercise=exercise,
                        field=name,
                        message_de="muss ein Einheitsvektor sein (Länge genau 1)",
                    )
            if dot_exact(T, B) != 0:
                raise SheetError(
                    "must be orthogonal to the tangent (T·B = 0)",
                    exercise=exercise,
                    field="bitangent",
                    message_de="muss orthogonal zur Tangente sein (T·B = 0)",
                )
            if (T, B) != (DEFAULT_T, DEFAULT_B):
                out["tangent"] = [_json(c) for c in T]
                out["bitangent"] = [_json(c) for c in B]
        light = schema.nonzero_vector(schema.require(params, "light", exercise=exercise), 3,
                                      exercise=exercise, field="light")  # fmt: skip
        schema.within(light, MAX_LIGHT, exercise=exercise, field="light")
        out["light"] = [_json(c) for c in light]
        if "tolerance" in params:
            out["tolerance"] = schema.tolerance_field(params["tolerance"], exercise=exercise,
                                                      positive=True)  # fmt: skip
        return out

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        if params.get("question") == GOURAUD:
            return choice.solve(params["options"])
        exp = _value_expected(params)
        st = _Setup(params)
        kept = kb.keep_distinct(exp, _whole_mistakes(st))
        return exp, tuple(kb.add_distinct(exp, kept, _finer_mistakes(st)))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        if params.get("question") == GOURAUD:
            return choice.solve(params["options"])[0]
        return _value_expected(params)

    def null_evidence(
        self, params: Mapping[str, Any], exp: Expected
    ) -> tuple[tuple[Misconception, ...], tuple[bool, ...]]:
        """The null answers, and the bump map ignored (h = 0, so N' = N and both cosines are
        the flat one: the statement's normal copied, issue 21). An answer that is it scores
        0, even where a named mistake gives it too (then both are named); the flat cosine
        alone, which needs no map, keeps its own credit (not "given away")."""
        nulls, away = super().null_evidence(params, exp)
        if params.get("question") == GOURAUD:
            return nulls, away
        zero = Fraction(0)

        def build(p: Mapping[str, Any]) -> Misconception:
            return Misconception(COPIED_INPUT, _key_values(_Setup(p), zero, zero))

        ignored = kb.memoised(self.__dict__.setdefault("_ignored", {}), params, build,
                              self.SOLVE_CACHE)  # fmt: skip
        return (*nulls, ignored), away

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other and from the null
        answers; the finer ones (:func:`_finer_mistakes`) may coincide with them."""
        if params.get("question") == GOURAUD:
            return self.misconceptions(params)
        return kb.keep_distinct(self.expected(params), _whole_mistakes(_Setup(params)))

    def follows(self, params: Mapping[str, Any]) -> bool:
        """For every answer of the key's length, except to the Gouraud question (its parts do not
        build on each other)."""
        return params.get("question") != GOURAUD

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[Number | None] | None:
        """N' from the student's own h_u, h_v; max(N'·L, 0) from their own N'."""
        if params.get("question") == GOURAUD or len(given) != len(LABELS):
            return None
        # the exercise read once for the variant (grading asks for every answer)
        st = kb.memoised(self.__dict__.setdefault("_setups", {}), params, _Setup,
                         self.SOLVE_CACHE)  # fmt: skip
        hu, hv = given[0], given[1]
        return (None, None, *st.normal(hu, hv), st.cosine(tuple(given[2:5])), None)

    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        if params.get("question") == GOURAUD:
            return super().steps(params, given)
        given = given or {}
        st = _Setup(params)
        tol = st.tol
        key_dh = st.dh()
        dh_exp = Expected(values=key_dh, labels=LABELS[:2], tolerance=tol)
        dh_mis = [Misconception(c, v) for c, v in _dh_mistakes(st)]
        steps = [TutorStep(
            name="dh", title_de="Höhendifferenzen h_u, h_v", title_en="Height differences h_u, h_v",
            expected=dh_exp, key=key_dh, mistakes=tuple(_clean(key_dh, dh_exp, dh_mis)),
        )]  # fmt: skip
        g = given.get("dh")
        dh = (Fraction(g[0]), Fraction(g[1])) if g is not None and len(g) == 2 else key_dh
        key_np = st.normal(*key_dh)
        np_exp = Expected(values=st.normal(*dh), labels=LABELS[2:5], tolerance=tol)
        np_mis = [Misconception(c, v[:3]) for c, v in _normal_mistakes(st, *dh)]
        if g is None:
            np_mis += [Misconception(c, st.normal(a, b)) for c, (a, b) in _dh_mistakes(st)]
        steps.append(TutorStep(
            name="Np", title_de="Perturbierte Normale N'", title_en="The perturbed normal N'",
            expected=np_exp, key=key_np, mistakes=tuple(_clean(key_np, np_exp, np_mis)),
            after=("dh",),
        ))  # fmt: skip
        gn = given.get("Np")
        Np = tuple(Fraction(v) for v in gn) if gn is not None and len(gn) == 3 else np_exp.values
        full_key = _key_values(st, *key_dh)
        own_dh = g is not None
        own_np = gn is not None or own_dh
        full_vals = (*dh, *Np, st.cosine(Np) if gn is not None else _exact_cosine(st, *dh),
                     st.cosine(st.N))  # fmt: skip
        full_exp = Expected(values=full_vals, labels=LABELS, tolerance=tol, rows=ROWS, parts=PARTS)
        mis = _whole_mistakes(st, dh if own_dh else None, Np if own_np else None)
        steps.append(TutorStep(
            name="answer", title_de="Diffuse Anteile (Gesamtergebnis)",
            title_en="The diffuse terms (the whole answer)", expected=full_exp, key=full_key,
            mistakes=tuple(_clean(full_key, full_exp, mis)), after=("dh", "Np"),
        ))  # fmt: skip
        return tuple(steps)

    # -- texts ----------------------------------------------------------------------------
    def statement(self, params: Mapping[str, Any], lang: str) -> kb.Statement:
        if params.get("question") == GOURAUD:
            return choice.statement(QUESTION, params["options"], OPTIONS, lang)
        st = _Setup(params)
        exp = self.key(params)
        T, B, N = (point_text(v, lang) for v in (st.T, st.B, st.N))
        ij = point_text((st.i, st.j), lang)
        if st.scheme is Differences.CENTRAL:
            f_de = f_en = "h_u = (h[i+1, j] − h[i−1, j])/2, h_v = (h[i, j+1] − h[i, j−1])/2"
            name_de, name_en = "zentralen Differenzen", "central differences"
        else:
            f_de = f_en = "h_u = h[i+1, j] − h[i, j], h_v = h[i, j+1] − h[i, j]"
            name_de, name_en = "Vorwärtsdifferenzen", "forward differences"
        text = tr(
            lang,
            de=f"Eine ebene Fläche hat die Tangente T = {T}, die Bitangente B = {B} und die "
            f"Normale N = T × B = {N}. Eine Bump-Map enthält die Höhen h[i, j] auf einem Gitter "
            "(Tabelle; Spalte i entlang u, also T, Zeile j entlang v, also B; Gitterabstand 1). "
            f"{kb.rows_convention('de', 'v')}\n"
            f"Berechnen Sie am Gitterpunkt (i, j) = {ij} h_u und h_v mit {name_de} ({f_de}), "
            "die perturbierte Normale N' = n/|n| mit n = N − h_u·T − h_v·B (Blinn) und den "
            f"diffusen Faktor max(N'·L, 0) für das Licht aus Richtung l = {point_text(st.l, lang)} "
            "(L = l/|l|), zum Vergleich auch max(N·L, 0) ohne Bump-Map.",
            en=f"A flat surface has the tangent T = {T}, the bitangent B = {B} and the normal "
            f"N = T × B = {N}. A bump map gives the heights h[i, j] on a grid (table; column i "
            "along u, i.e. T, row j along v, i.e. B; grid spacing 1). "
            f"{kb.rows_convention('en', 'v')}\n"
            f"At the grid point (i, j) = {ij}, compute h_u and h_v by {name_en} ({f_en}), the "
            "perturbed normal N' = n/|n| with n = N − h_u·T − h_v·B (Blinn) and the diffuse factor "
            f"max(N'·L, 0) for light from the direction l = {point_text(st.l, lang)} "
            "(L = l/|l|), and for comparison max(N·L, 0) without the bump map.",
        )
        w = len(st.heights[0])
        table = kb.Figure(
            "table",
            {
                "header": ["j \\ i"] + [str(i) for i in range(w)],
                "rows": [  # the top row first, each labelled with its j (rows_convention)
                    [str(j)] + [num(v, lang) for v in st.heights[j]]
                    for j in reversed(range(len(st.heights)))
                ],
                "origin": "bottom-left",
            },
            caption=tr(lang, de="Höhen h[i, j]", en="Heights h[i, j]"),
        )
        return kb.Statement(text=text, figures=(table,), answer_format=_answer_format(exp, lang))

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        if params.get("question") == GOURAUD:
            return choice.explain(REASONING, params["options"], lang)
        st = _Setup(params)
        exp = self.expected(params)
        places = exp.tolerance.canonical_places()
        hu, hv = st.dh()
        hs, i, j = st.heights, st.i, st.j
        if st.scheme is Differences.CENTRAL:
            form = "h_u = (h[i+1, j] − h[i−1, j])/2, h_v = (h[i, j+1] − h[i, j−1])/2"
            sub = (
                f"h_u = ({num(hs[j][i + 1], lang)} − {num(hs[j][i - 1], lang)})/2, "
                f"h_v = ({num(hs[j + 1][i], lang)} − {num(hs[j - 1][i], lang)})/2"
            )
        else:
            form = "h_u = h[i+1, j] − h[i, j], h_v = h[i, j+1] − h[i, j]"
            sub = (
                f"h_u = {num(hs[j][i + 1], lang)} − {num(hs[j][i], lang)}, "
                f"h_v = {num(hs[j + 1][i], lang)} − {num(hs[j][i], lang)}"
            )
        n = perturbed_direction(st.T, st.B, hu, hv)
        q = dot_exact(n, n)
        Np = st.normal(hu, hv)
        p = dot_exact(n, st.l)
        d_prime, d = exp.values[5], exp.values[6]
        root_l = rational_sqrt(st.ll)
        l_len = num(root_l, lang) if root_l is not None else f"√{num(st.ll, lang)}"
        steps = [
            Step(
                title=tr(lang, de="Höhendifferenzen", en="Height differences"),
                formula=form,
                substitution=sub,
                exact=f"h_u = {num(hu, lang)}, h_v = {num(hv, lang)}",
                note=tr(
                    lang,
                    de=(
                        "Zentrale Differenzen"
                        if st.scheme is Differences.CENTRAL
                        else "Vorwärtsdifferenzen"
                    )
                    + ", wie gefragt; Gitterabstand 1.",
                    en=f"{st.scheme.value.capitalize()} differences, as asked; grid spacing 1.",
                ),
            ),  # fmt: skip
            Step(
                title=tr(
                    lang, de="Unnormierte perturbierte Normale", en="Unnormalised perturbed normal"
                ),
                formula="n = N − h_u·T − h_v·B",
                substitution=f"{point_text(st.N, lang)} − {paren(hu, lang)}·"
                f"{point_text(st.T, lang)} − {paren(hv, lang)}·{point_text(st.B, lang)}",
                exact=point_text(n, lang),
                note=tr(
                    lang,
                    de="Blinn: Die Normale kippt gegen den Anstieg.",
                    en="Blinn: the normal tilts against the slope.",
                ),
            ),  # fmt: skip
            Step(
                title=tr(lang, de="Normieren", en="Normalise"),
                formula="N' = n/|n|",
                substitution=f"|n|² = {num(q, lang)}",
                exact=_over_root(n, q, lang),
                decimal=point_text(Np, lang, places),
            ),
            Step(
                title=tr(lang, de="Diffuser Faktor mit N'", en="Diffuse factor with N'"),
                formula="max(N'·L, 0) = max(n·l, 0)/(|n|·|l|)",
                substitution=f"n·l = {num(p, lang)}, |l| = {l_len}",
                exact=_ratio_text(p, q * st.ll, lang) if p > 0 else "0",
                decimal=num(d_prime, lang, places),
            ),
            Step(
                title=tr(lang, de="Zum Vergleich: mit N", en="For comparison: with N"),
                formula="max(N·L, 0) = max(N·l, 0)/|l|",
                substitution=f"N·l = {num(dot_exact(st.N, st.l), lang)}, |l| = {l_len}",
                exact=(
                    _ratio_text(dot_exact(st.N, st.l), st.ll, lang)
                    if dot_exact(st.N, st.l) > 0
                    else "0"
                ),  # fmt: skip
                decimal=num(d, lang, places),
                note=tr(
                    lang,
                    de="Gouraud-Shading könnte das nicht zeigen: N' gibt es nur je Pixel.",
                    en="Gouraud shading could not show this: N' exists per pixel only.",
                ),
            ),  # fmt: skip
        ]
        nl = dot_exact(st.N, st.l)
        exact = "; ".join([
            f"{num(hu, lang)} {num(hv, lang)}", _over_root(n, q, lang),
            f"{_ratio_text(p, q * st.ll, lang) if p > 0 else '0'} "
            f"{_ratio_text(nl, st.ll, lang) if nl > 0 else '0'}",
        ])  # fmt: skip
        return Solution(steps=tuple(steps), answer_exact=exact, answer_decimal=exp.canonical(lang),
                        conventions=(tr(lang,
                                        de="Blinns perturbierte Normale N' = n/|n| mit "
                                        "n = N − h_u·T − h_v·B.",
                                        en="Blinn's perturbed normal N' = n/|n| with "
                                        "n = N − h_u·T − h_v·B."),))  # fmt: skip


def _ratio_text(p: Fraction, q: Fraction, lang: str) -> str:
    """p/√q as text: rational where √q is, else "p/√q"."""
    r = rational_sqrt(q)
    if r is not None:
        return num(p / r, lang)
    return f"{num(p, lang)}/√{num(q, lang)}"


def _over_root(n: Sequence[Fraction], q: Fraction, lang: str) -> str:
    r = rational_sqrt(q)
    if r is not None:
        return point_text([c / r for c in n], lang)
    return f"{point_text(n, lang)}/√{num(q, lang)}"


def _answer_format(exp: Expected, lang: str) -> str:
    from cgtutor.answers import format_number

    places = exp.tolerance.canonical_places()

    def f(*vs: Fraction) -> str:
        return " ".join(format_number(v, places, lang) for v in vs)

    ex = (f"{f(Fraction(1, 4), Fraction(-1, 2))}; "
          f"{f(Fraction(-1, 5), Fraction(2, 5), Fraction(9, 10))}; "
          f"{f(Fraction(3, 4), Fraction(2, 3))}")  # fmt: skip
    return tr(
        lang,
        de="Antwort: sieben Zahlen in drei Gruppen, durch „;“ getrennt: h_u h_v; N'x N'y N'z; "
        f"max(N'·L, 0) max(N·L, 0), {exp.tolerance.describe('de')}, z. B. {ex}",
        en="Answer: seven numbers in three groups separated by ';': h_u h_v; N'x N'y N'z; "
        f"max(N'·L, 0) max(N·L, 0), {exp.tolerance.describe('en')}, e.g. {ex}",
    )


KIND = BumpKind(
    name="bump",
    title_de="Bump-Mapping: perturbierte Normale und diffuser Anteil",
    title_en="Bump mapping: the perturbed normal and the diffuse term",
    messages=MESSAGES,
)
