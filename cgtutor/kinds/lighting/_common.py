"""Shared machinery of the lighting kinds ``diffuse``, ``specular`` and ``phong``.

One shape for the three kinds (docs/conventions.md §1):

* :class:`SceneFields` says which fields a kind takes; :func:`validate_scene` checks a sheet's
  table field by field (SheetError naming the field) and returns the normalised JSON form;
  :func:`scene_of` turns that form into a :class:`Scene`.
* :func:`key_terms` is the answer key's path: :func:`cgtutor.math.lighting.phong_terms` (float64,
  scale-safe, no sympy).
* :func:`mistaken_terms` evaluates the same model in plain floats *while making named
  mistakes* (a set of misconception codes); with no mistakes it is the model itself. The kinds
  compose their answers from its terms, so every misconception is computed, never hard-coded.
* :func:`separated_misconceptions` drops the mistakes whose answers coincide with the key or
  with an earlier mistake, with a safety margin so that a rounded mistaken answer can never
  be read as another one.
* :func:`exact_scene` and the ``*_step`` helpers build the worked solution with sympy, which
  they import inside (never at module import time).
* :func:`tutor_steps` (through :func:`steps_of`, memoised) is the kinds' ``Kind.steps``: the
  slides' chain N, E, L_j, N·L_j, the terms, the sum, each step from the student's own earlier
  values (follow-through) and from the right ones (the key), with the mistakes at their step;
  exact (Fractions) where the values are, 60-digit decimals rounded once to a float where not.
* :func:`generate_scene` draws slide-like scenes (small integers, simple normals, one-decimal
  reflectances) from a :class:`random.Random` using only ``randint``/``choice``.
"""

from __future__ import annotations

import decimal
import functools
import json
import math
import random
from collections.abc import Callable, Iterable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance, format_number, fraction_text
from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import (
    COPIED_INPUT,
    Expected,
    Figure,
    Given,
    Misconception,
    Number,
    Step,
    TutorStep,
    keep_distinct,
    tr,
)
from cgtutor.kinds.text import num, point_text
from cgtutor.math import lighting
from cgtutor.math.lighting import Backface, SpecularModel
from cgtutor.records import Record

if TYPE_CHECKING:  # pragma: no cover
    import sympy

Vec = tuple[Fraction, Fraction, Fraction]
FVec = tuple[float, float, float]

#: Lighting answers are irrational in general: correctly rounded to 3 decimal places by default.
DEFAULT_PLACES = 3
DEFAULT_TOLERANCE = Tolerance.places(DEFAULT_PLACES)
#: A sheet may list at most this many lights.
MAX_LIGHTS = 8
#: Colours, reflectances and the shininess must not exceed these bounds on a sheet. The
#: shininess bound is OpenGL's (GL_SHININESS lies in [0, 128]); the exact worked solution
#: raises a cosine to m, and m = 9999.99 took minutes (docs/security.md).
MAX_COLOR = Fraction(1000)
MAX_SHININESS = Fraction(128)
#: Two answers "coincide" when every component is within this many tolerance half-widths:
#: more than 2 keeps a mistaken answer written with the key's precision apart from the key
#: (and from every other mistake).
SEPARATION_FACTOR = 3
#: Mistaken answers larger than this are not offered (nobody types them; keeps texts short).
MAX_MISCONCEPTION_MAGNITUDE = 1e9
#: Entries of the caches of scenes and terms (small frozen values).
CACHE_SIZE = 4096
#: Bounded rejection sampling in the generators.
GENERATE_TRIES = 400
#: Channel labels.
CHANNELS = ("R", "G", "B")
#: Decimal places of intermediate values in worked solutions.
EXPLAIN_PLACES = 4
#: Exact forms longer than this are shown as decimals with LONG_DECIMAL_PLACES places.
MAX_EXACT_TEXT = 60
#: Exact rationals with more bits than this are shown as decimals.
MAX_EXACT_BITS = 160
#: Exact powers (cosine)^m are expanded only up to this whole m.
MAX_EXPAND_POWER = 64
LONG_DECIMAL_PLACES = 10

# Misconception codes (stable, kebab-case).
LIGHT_NOT_NORMALIZED = "light-not-normalized"
NORMAL_NOT_NORMALIZED = "normal-not-normalized"
OBSERVER_IN_DIFFUSE = "observer-in-diffuse"
COLOR_NOT_COMPONENTWISE = "color-not-componentwise"
VECTOR_REVERSED = "vector-reversed"
NO_CLAMP = "no-clamp"
REFLECT_PLUS = "reflect-plus"
BLINN_FOR_PHONG = "blinn-for-phong"
PHONG_FOR_BLINN = "phong-for-blinn"
NO_EXPONENT = "no-exponent"
HALFWAY_NOT_NORMALIZED = "halfway-not-normalized"
AMBIENT_PER_LIGHT = "ambient-per-light"
MISSING_AMBIENT = "missing-ambient"
MISSING_SPECULAR = "missing-specular"
ONLY_FIRST_LIGHT = "only-first-light"
LIGHT_COLOR_IGNORED = "light-color-ignored"
REFLECTANCE_FORGOTTEN = "reflectance-forgotten"
POSITION_AS_DIRECTION = "position-as-direction"
EYE_POSITION_AS_DIRECTION = "eye-position-as-direction"
ROUNDED_EARLY = "rounded-early"
GLSL_REFLECT_SIGN = "glsl-reflect-sign"
#: The specular kind's all-zero answer: no highlight (also what R of the wrong sign gives).
NO_HIGHLIGHT = "no-highlight"
CLAMPED_TO_ONE = "clamped-to-one"
ALL_LIGHTS_SUMMED = "all-lights-summed"
WRONG_LIGHT = "wrong-light"
#: A null answer of the phong kind: the ambient term r_a ⊙ L_a alone.
AMBIENT_ONLY = "ambient-only"
#: Places to which ROUNDED_EARLY rounds the cosines (as a hand computation that writes
#: N·L ≈ 0,83 and goes on with it).
EARLY_PLACES = 2

#: The German and English messages of every code (explain the mistake, never the answer).
MESSAGES: dict[str, tuple[str, str]] = {
    LIGHT_NOT_NORMALIZED: (
        "Der Lichtvektor L = Lichtposition − x wurde nicht normiert. Alle Vektoren im "
        "Phong-Modell müssen Länge 1 haben: L = (l − x)/|l − x|.",
        "The light vector L = light position − x was not normalised. Every vector in the "
        "Phong model must have length 1: L = (l − x)/|l − x|.",
    ),
    NORMAL_NOT_NORMALIZED: (
        "Die Normale wurde nicht normiert. Auch N muss Länge 1 haben: N = n/|n|.",
        "The normal was not normalised. N must have length 1 as well: N = n/|n|.",
    ),
    OBSERVER_IN_DIFFUSE: (
        "Für den diffusen Anteil wurde die Richtung zum Beobachter statt der Richtung zum "
        "Licht verwendet. Diffuse Reflexion hängt nur von N·L ab, nicht vom Beobachter.",
        "The direction to the observer was used for the diffuse term instead of the direction "
        "to the light. Diffuse reflection depends only on N·L, not on the observer.",
    ),
    COLOR_NOT_COMPONENTWISE: (
        "Reflexionskoeffizient und Lichtfarbe wurden wie Vektoren skalar multipliziert. "
        "Farben werden komponentenweise multipliziert (⊙): jeder Kanal R, G, B für sich.",
        "Reflectance and light colour were combined by a dot product. Colours are multiplied "
        "component-wise (⊙): each channel R, G, B on its own.",
    ),
    VECTOR_REVERSED: (
        "Der Lichtvektor zeigt in die falsche Richtung: L zeigt vom Punkt x zum Licht, "
        "also L = l − x (nicht x − l).",
        "The light vector points the wrong way: L points from the point x to the light, "
        "L = l − x (not x − l).",
    ),
    NO_CLAMP: (
        "N·L ist hier negativ: das Licht liegt hinter der Fläche. Der diffuse Anteil ist dann "
        "0 (max(N·L, 0)), er wird nie negativ.",
        "N·L is negative here: the light is behind the surface. The diffuse term is then 0 "
        "(max(N·L, 0)); it is never negative.",
    ),
    REFLECT_PLUS: (
        "Der reflektierte Vektor wurde mit dem falschen Vorzeichen gebildet. Richtig ist "
        "R = 2(N·L)N − L.",
        "The reflected vector has the wrong sign. It is R = 2(N·L)N − L.",
    ),
    BLINN_FOR_PHONG: (
        "Hier ist das Phong-Modell mit (R·E)^m gefragt, nicht Blinn-Phong mit dem Halbvektor H.",
        "This asks for Phong's (R·E)^m, not Blinn-Phong's half vector H.",
    ),
    PHONG_FOR_BLINN: (
        "Hier ist Blinn-Phong mit (N·H)^m und H = normalize(L + E) gefragt, nicht Phongs (R·E)^m.",
        "This asks for Blinn-Phong's (N·H)^m with H = normalize(L + E), not Phong's (R·E)^m.",
    ),
    NO_EXPONENT: (
        "Der Glanzexponent m wurde vergessen: der Kosinus wird mit m potenziert.",
        "The shininess exponent m was forgotten: the cosine is raised to the power m.",
    ),
    HALFWAY_NOT_NORMALIZED: (
        "Der Halbvektor wurde nicht normiert: H = (L + E)/|L + E|.",
        "The half vector was not normalised: H = (L + E)/|L + E|.",
    ),
    AMBIENT_PER_LIGHT: (
        "Der ambiente Anteil wurde für jede Lichtquelle addiert. Er hängt von keiner "
        "Lichtquelle ab und kommt genau einmal vor: r_a ⊙ L_a + Σ_j (…).",
        "The ambient term was added once per light. It does not depend on any light and "
        "appears exactly once: r_a ⊙ L_a + Σ_j (…).",
    ),
    MISSING_AMBIENT: (
        "Der ambiente Anteil r_a ⊙ L_a fehlt in der Summe.",
        "The ambient term r_a ⊙ L_a is missing from the sum.",
    ),
    MISSING_SPECULAR: (
        "Der spekulare Anteil fehlt in der Summe (auch ein reflektierter Vektor mit falschem "
        "Vorzeichen, wie ihn GLSLs reflect(L, N) liefert, lässt ihn verschwinden: "
        "R = 2(N·L)N − L = reflect(−L, N)).",
        "The specular term is missing from the sum (a reflected vector of the wrong sign, as "
        "GLSL's reflect(L, N) gives, makes it vanish too: R = 2(N·L)N − L = reflect(−L, N)).",
    ),
    NO_HIGHLIGHT: (
        "Die Antwort ist 0: kein Glanzlicht. Gefragt ist r_s ⊙ L_s · max(cos, 0)^m mit dem "
        "spekularen Kosinus der Szene. Ein reflektierter Vektor mit falschem Vorzeichen "
        "(GLSLs reflect(L, N) statt reflect(−L, N)) gibt genau diese 0.",
        "The answer is 0: no highlight. The question asks r_s ⊙ L_s · max(cos, 0)^m with the "
        "scene's specular cosine. A reflected vector of the wrong sign (GLSL's reflect(L, N) "
        "instead of reflect(−L, N)) gives exactly this 0.",
    ),
    ONLY_FIRST_LIGHT: (
        "Es wurde nur die erste Lichtquelle berücksichtigt. Diffuser und spekularer Anteil "
        "werden über alle Lichtquellen summiert.",
        "Only the first light was used. The diffuse and specular terms are summed over all lights.",
    ),
    LIGHT_COLOR_IGNORED: (
        "Die Farbe der Lichtquelle fehlt: der Reflexionskoeffizient wird komponentenweise mit "
        "der Lichtfarbe multipliziert (r ⊙ L), ein farbiges Licht ist nicht weiß.",
        "The light's colour is missing: the reflectance is multiplied component-wise by the "
        "light's colour (r ⊙ L); a coloured light is not white.",
    ),
    REFLECTANCE_FORGOTTEN: (
        "Der Reflexionskoeffizient der Fläche fehlt: das Licht wird mit r ⊙ L gewichtet, "
        "nicht mit der Lichtfarbe allein.",
        "The surface's reflectance is missing: the light is weighted by r ⊙ L, not by the "
        "light's colour alone.",
    ),
    POSITION_AS_DIRECTION: (
        "Die Position der Lichtquelle wurde als Richtung verwendet. Die Richtung zum Licht "
        "geht vom Flächenpunkt aus: L = (l − x)/|l − x|.",
        "The light's position was used as the direction. The direction to the light starts "
        "at the surface point: L = (l − x)/|l − x|.",
    ),
    EYE_POSITION_AS_DIRECTION: (
        "Die Position des Beobachters wurde als Richtung verwendet. Die Richtung zum "
        "Beobachter geht vom Flächenpunkt aus: E = (e − x)/|e − x|.",
        "The observer's position was used as the direction. The direction to the observer "
        "starts at the surface point: E = (e − x)/|e − x|.",
    ),
    ROUNDED_EARLY: (
        "Zwischenergebnisse (die Kosinus) wurden zu früh gerundet; der Fehler wächst durch "
        "die weiteren Schritte. Mit vollen Stellen weiterrechnen und erst am Ende runden.",
        "Intermediate values (the cosines) were rounded too early; the error grows in the "
        "later steps. Keep every digit and round only at the end.",
    ),
    GLSL_REFLECT_SIGN: (
        "Der reflektierte Vektor zeigt in die falsche Richtung: GLSLs reflect(I, N) "
        "erwartet den einfallenden Vektor I = −L; R = 2(N·L)N − L = reflect(−L, N).",
        "The reflected vector points the wrong way: GLSL's reflect(I, N) takes the incident "
        "vector I = −L; R = 2(N·L)N − L = reflect(−L, N).",
    ),
    CLAMPED_TO_ONE: (
        "Das Ergebnis wurde auf 1 abgeschnitten. Gefragt ist die Leuchtdichte; sie darf "
        "größer als 1 sein (abgeschnitten wird nur für die Anzeige).",
        "The result was clamped to 1. The luminance is asked; it may exceed 1 (it is "
        "clamped only for display).",
    ),
    ALL_LIGHTS_SUMMED: (
        "Gefragt ist der Anteil einer einzigen Lichtquelle, nicht die Summe über alle.",
        "The term of one light source is asked, not the sum over all of them.",
    ),
    WRONG_LIGHT: (
        "Das ist der Anteil einer anderen Lichtquelle als der gefragten.",
        "This is the term of another light source than the one asked.",
    ),
    AMBIENT_ONLY: (
        "Das ist nur der ambiente Anteil r_a ⊙ L_a; diffuser und spekularer Anteil der "
        "Lichtquellen fehlen ganz.",
        "This is the ambient term r_a ⊙ L_a alone; the lights' diffuse and specular terms "
        "are missing.",
    ),
}


# --------------------------------------------------------------------------------------------
# Scenes
# --------------------------------------------------------------------------------------------


class Light(Record):
    position: Vec
    color: Vec
    specular_color: Vec | None = None

    @property
    def L_s(self) -> Vec:
        """The specular colour (defaults to the light's colour)."""
        return self.specular_color if self.specular_color is not None else self.color


class Scene(Record):
    """A validated scene with exact (Fraction) inputs."""

    point: Vec
    normal: Vec
    observer: Vec | None
    lights: tuple[Light, ...]
    r_a: Vec
    r_d: Vec
    r_s: Vec
    ambient_light: Vec
    shininess: Fraction
    model: SpecularModel
    backface: Backface
    light: int  # 1-based index of the light asked (diffuse/specular); 0: all lights summed
    tolerance: Tolerance

    @property
    def asked(self) -> Light:
        return self.lights[self.light - 1]

    @property
    def asked_lights(self) -> list[int]:
        """The 0-based indices of the lights whose terms the answer sums."""
        return list(range(len(self.lights))) if self.light == 0 else [self.light - 1]


class SceneFields(Record):
    """Which fields a lighting kind takes."""

    #: Keys of ``reflectance`` the kind needs (all required).
    reflectance: tuple[str, ...]
    #: The observer is required (it is optional where only the diffuse term is asked).
    observer_required: bool
    #: ``shininess``, ``model``, ``backface`` and per-light ``specular`` colours.
    specular: bool
    #: ``ambient_light`` (required when present).
    ambient_light: bool
    #: ``light = j`` selects the light asked.
    asks_light: bool
    #: Most lights a sheet may list.
    max_lights: int = MAX_LIGHTS

    def allowed(self) -> tuple[str, ...]:
        out = ["point", "normal", "observer", "lights", "reflectance", "tolerance"]
        if self.specular:
            out += ["shininess", "model", "backface"]
        if self.ambient_light:
            out.append("ambient_light")
        if self.asks_light:
            out.append("light")
        return tuple(out)


ZERO: Vec = (Fraction(0), Fraction(0), Fraction(0))
#: ``light = "all"``: the answer sums the term over every light.
ALL_LIGHTS = "all"


def _json_vec(v: Sequence[Fraction]) -> list[int | str]:
    return [schema.to_json_number(c) for c in v]


def _vec3(v: Sequence[Fraction]) -> Vec:
    return (Fraction(v[0]), Fraction(v[1]), Fraction(v[2]))


def _rgb(value: Any, exercise: str | None, fld: str) -> Vec:
    v = schema.vector(value, 3, exercise=exercise, field=fld)
    for i, c in enumerate(v):
        if c < 0:
            raise SheetError(
                f"colours and reflectances must not be negative, got {value!r}",
                exercise=exercise,
                field=f"{fld}[{i}]",
            )
        if c > MAX_COLOR:
            raise SheetError(
                f"must be at most {MAX_COLOR}, got {value!r}",
                exercise=exercise,
                field=f"{fld}[{i}]",
            )
    return _vec3(v)


def validate_scene(
    params: Mapping[str, Any], fields: SceneFields, *, exercise: str | None = None
) -> dict[str, Any]:
    """Check a lighting exercise's table and return its normalised JSON form.

    Every error is a :class:`~cgtutor.errors.SheetError` naming the field: unknown fields,
    wrong vector lengths, a zero normal, a light or the observer at the point, negative
    colours, a negative shininess, an unknown model or convention, a light index out of
    range.
    """
    if not isinstance(params, Mapping):
        raise SheetError("the exercise must be a table", exercise=exercise)
    schema.no_unknown(params, fields.allowed(), exercise=exercise)
    out: dict[str, Any] = {}
    point = _vec3(schema.vector(schema.require(params, "point", exercise=exercise), 3,
                                exercise=exercise, field="point"))  # fmt: skip
    out["point"] = _json_vec(point)
    normal = schema.nonzero_vector(
        schema.require(params, "normal", exercise=exercise), 3, exercise=exercise, field="normal"
    )
    out["normal"] = _json_vec(normal)
    if "observer" in params or fields.observer_required:
        obs = _vec3(schema.vector(schema.require(params, "observer", exercise=exercise), 3,
                                  exercise=exercise, field="observer"))  # fmt: skip
        if obs == point:
            raise SheetError(
                "the observer is at the surface point, so the direction to the observer is "
                "undefined",
                exercise=exercise,
                field="observer",
            )
        out["observer"] = _json_vec(obs)
    raw_lights = schema.require(params, "lights", exercise=exercise)
    if not isinstance(raw_lights, Sequence) or isinstance(raw_lights, str) or not raw_lights:
        raise SheetError(
            "expected a non-empty list of lights, e.g. [{ position = [6, 1, 6], "
            "color = [1, 1, 1] }]",
            exercise=exercise,
            field="lights",
        )
    if len(raw_lights) > fields.max_lights:
        raise SheetError(
            f"at most {fields.max_lights} lights, got {len(raw_lights)}",
            exercise=exercise,
            field="lights",
        )
    lights_out = []
    light_keys = ("position", "color", "specular") if fields.specular else ("position", "color")
    for i, raw in enumerate(raw_lights):
        fld = f"lights[{i}]"
        tab = schema.table(raw, exercise=exercise, field=fld)
        for key in tab:
            if key not in light_keys:
                raise SheetError(
                    f"unknown field; allowed: {', '.join(light_keys)}",
                    exercise=exercise,
                    field=f"{fld}.{key}",
                )
        if "position" not in tab:
            raise SheetError("is missing", exercise=exercise, field=f"{fld}.position")
        if "color" not in tab:
            raise SheetError("is missing", exercise=exercise, field=f"{fld}.color")
        pos = _vec3(schema.vector(tab["position"], 3, exercise=exercise, field=f"{fld}.position"))
        if pos == point:
            raise SheetError(
                "the light is at the surface point, so the direction to the light is undefined",
                exercise=exercise,
                field=f"{fld}.position",
            )
        entry: dict[str, Any] = {
            "position": _json_vec(pos),
            "color": _json_vec(_rgb(tab["color"], exercise, f"{fld}.color")),
        }
        if "specular" in tab:
            entry["specular"] = _json_vec(_rgb(tab["specular"], exercise, f"{fld}.specular"))
        lights_out.append(entry)
    out["lights"] = lights_out
    refl = schema.table(
        schema.require(params, "reflectance", exercise=exercise),
        exercise=exercise,
        field="reflectance",
    )
    for key in refl:
        if key not in fields.reflectance:
            raise SheetError(
                f"unknown field; allowed: {', '.join(fields.reflectance)}",
                exercise=exercise,
                field=f"reflectance.{key}",
            )
    refl_out = {}
    for key in fields.reflectance:
        if key not in refl:
            raise SheetError("is missing", exercise=exercise, field=f"reflectance.{key}")
        refl_out[key] = _json_vec(_rgb(refl[key], exercise, f"reflectance.{key}"))
    out["reflectance"] = refl_out
    if fields.ambient_light:
        amb = schema.require(params, "ambient_light", exercise=exercise)
        out["ambient_light"] = _json_vec(_rgb(amb, exercise, "ambient_light"))
    if fields.specular:
        m = schema.number(
            schema.require(params, "shininess", exercise=exercise),
            exercise=exercise,
            field="shininess",
            minimum=0,
            maximum=MAX_SHININESS,
        )
        out["shininess"] = schema.to_json_number(m)
        if "model" in params:
            out["model"] = schema.choice(
                params["model"], [str(x) for x in SpecularModel], exercise=exercise, field="model"
            )
        if "backface" in params:
            out["backface"] = schema.choice(
                params["backface"], [str(x) for x in Backface], exercise=exercise, field="backface"
            )
    if fields.asks_light and "light" in params:
        if params["light"] == ALL_LIGHTS:
            out["light"] = ALL_LIGHTS
        else:
            out["light"] = schema.integer(
                params["light"], exercise=exercise, field="light", minimum=1,
                maximum=len(lights_out),
            )  # fmt: skip
    if "tolerance" in params:
        out["tolerance"] = schema.tolerance_field(
            params["tolerance"], exercise=exercise, positive=True
        )
    return out


def scene_of(params: Mapping[str, Any]) -> Scene:
    """The :class:`Scene` of normalised parameters (missing fields take their defaults).

    Cached on the parameters' JSON text (a frozen key: later changes to ``params`` are
    seen), since checking one answer asks for the key and every misconception."""
    try:
        key = json.dumps(params, sort_keys=True)
    except (TypeError, ValueError):
        return _scene_of(params)
    return _scene_cached(key)


@functools.lru_cache(maxsize=CACHE_SIZE)
def _scene_cached(key: str) -> Scene:
    return _scene_of(json.loads(key))


def _scene_of(params: Mapping[str, Any]) -> Scene:

    def vec(v: Any) -> Vec:
        return _vec3([schema.exact(c) for c in v])

    refl = params.get("reflectance", {})
    lights = tuple(
        Light(
            vec(x["position"]),
            vec(x["color"]),
            vec(x["specular"]) if "specular" in x else None,
        )
        for x in params["lights"]
    )
    return Scene(
        point=vec(params["point"]),
        normal=vec(params["normal"]),
        observer=vec(params["observer"]) if "observer" in params else None,
        lights=lights,
        r_a=vec(refl["ambient"]) if "ambient" in refl else ZERO,
        r_d=vec(refl["diffuse"]) if "diffuse" in refl else ZERO,
        r_s=vec(refl["specular"]) if "specular" in refl else ZERO,
        ambient_light=vec(params["ambient_light"]) if "ambient_light" in params else ZERO,
        shininess=schema.exact(params.get("shininess", 1)),
        model=SpecularModel(params.get("model", SpecularModel.PHONG)),
        backface=Backface(params.get("backface", Backface.OPENGL)),
        light=0 if params.get("light") == ALL_LIGHTS else int(params.get("light", 1)),
        tolerance=schema.tolerance_of(params, DEFAULT_TOLERANCE),
    )


# --------------------------------------------------------------------------------------------
# The key (lighting.phong_terms) and the mistaken evaluator
# --------------------------------------------------------------------------------------------


def _f(v: Sequence[Fraction]) -> list[float]:
    return [float(c) for c in v]


def _eye(sc: Scene) -> Vec:
    """The observer, or (for a diffuse-only exercise without one) a stand-in above the point:
    only the specular term uses it, and it is zero there."""
    if sc.observer is not None:
        return sc.observer
    return _vec3([p + n for p, n in zip(sc.point, sc.normal, strict=True)])


class Terms(Record):
    """The model's terms at the point: ambient, and diffuse and specular per light."""

    ambient: FVec
    diffuse: tuple[FVec, ...]
    specular: tuple[FVec, ...]


@functools.lru_cache(maxsize=CACHE_SIZE)
def key_terms(sc: Scene) -> Terms:
    """The answer key's terms: :func:`cgtutor.math.lighting.phong_terms` (float64, robust)."""
    t = lighting.phong_terms(
        _f(sc.point),
        _f(sc.normal),
        _f(_eye(sc)),
        [_f(x.position) for x in sc.lights],
        [_f(x.color) for x in sc.lights],
        r_a=_f(sc.r_a),
        r_d=_f(sc.r_d),
        r_s=_f(sc.r_s),
        m=float(sc.shininess),
        ambient_light=_f(sc.ambient_light),
        light_specular=[_f(x.L_s) for x in sc.lights],
        model=sc.model,
        backface=sc.backface,
    )

    def tri(a: Any) -> FVec:
        return (float(a[0]), float(a[1]), float(a[2]))

    return Terms(
        tri(t.ambient),
        tuple(tri(d) for d in t.diffuse),
        tuple(tri(s) for s in t.specular),
    )


def _sub(a: Sequence[float], b: Sequence[float]) -> FVec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _add(a: Sequence[float], b: Sequence[float]) -> FVec:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _scale(k: float, a: Sequence[float]) -> FVec:
    return (k * a[0], k * a[1], k * a[2])


def _dot(a: Sequence[float], b: Sequence[float]) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _unit(a: Sequence[float]) -> FVec:
    n = math.hypot(a[0], a[1], a[2])
    if n == 0.0:
        return (0.0, 0.0, 0.0)
    return (a[0] / n, a[1] / n, a[2] / n)


def _power(x: float, m: float) -> float:
    """max(0, x)^m with the condition x > 0 deciding for m = 0 (docs/conventions.md §8)."""
    if x <= 0.0:
        return 0.0
    if m == 0.0:
        return 1.0
    try:
        return x**m
    except OverflowError:
        return math.inf


def mistaken_terms(sc: Scene, mistakes: Iterable[str] = ()) -> Terms:
    """See :func:`_mistaken_terms` (cached on the frozen scene and the set of mistakes)."""
    return _mistaken_terms(sc, frozenset(mistakes))


@functools.lru_cache(maxsize=CACHE_SIZE)
def _mistaken_terms(sc: Scene, mk: frozenset[str]) -> Terms:
    """The model's terms in plain floats, making the named mistakes (misconception codes).

    Mistakes that change the terms: ``light-not-normalized`` (L = l − x), ``normal-not-
    normalized`` (N = n), ``observer-in-diffuse`` (N·E in the diffuse term), ``vector-
    reversed`` (L from the light to the point), ``no-clamp`` (diffuse N·L not clamped at 0),
    ``color-not-componentwise`` (r·c as a scalar in every channel), ``reflect-plus`` (R =
    2(N·L)N + L), ``blinn-for-phong`` / ``phong-for-blinn`` (the other model),
    ``no-exponent`` (m = 1), ``halfway-not-normalized`` (H = L + E). The back-face
    convention of the scene is kept, decided by the (mistaken) N·L. Without mistakes this is
    the model of docs/conventions.md §1 (the tests hold it against :func:`key_terms`).
    """
    x = _f(sc.point)
    n = _f(sc.normal)
    N = tuple(n) if NORMAL_NOT_NORMALIZED in mk else _unit(n)
    eye = _f(_eye(sc))
    E = _unit(eye) if EYE_POSITION_AS_DIRECTION in mk else _unit(_sub(eye, x))
    early = ROUNDED_EARLY in mk

    def cut(c: float) -> float:
        return round(c, EARLY_PLACES) if early else c

    model = sc.model
    if BLINN_FOR_PHONG in mk or PHONG_FOR_BLINN in mk:
        model = SpecularModel.BLINN if model is SpecularModel.PHONG else SpecularModel.PHONG
    m = 1.0 if NO_EXPONENT in mk else float(sc.shininess)

    def color(r: Vec, c: Vec) -> FVec:
        rf, cf = _f(r), _f(c)
        if LIGHT_COLOR_IGNORED in mk:
            cf = [1.0, 1.0, 1.0]
        if REFLECTANCE_FORGOTTEN in mk:
            rf = [1.0, 1.0, 1.0]
        if COLOR_NOT_COMPONENTWISE in mk:
            s = _dot(rf, cf)
            return (s, s, s)
        return (rf[0] * cf[0], rf[1] * cf[1], rf[2] * cf[2])

    diffs: list[FVec] = []
    specs: list[FVec] = []
    for light in sc.lights:
        d = _f(light.position) if POSITION_AS_DIRECTION in mk else _sub(_f(light.position), x)
        if VECTOR_REVERSED in mk:
            d = _scale(-1.0, d)
        L = d if LIGHT_NOT_NORMALIZED in mk else _unit(d)
        n_dot_l = cut(_dot(N, L))
        k_d = cut(_dot(N, E)) if OBSERVER_IN_DIFFUSE in mk else n_dot_l
        if NO_CLAMP not in mk:
            k_d = max(k_d, 0.0)
        diffs.append(_scale(k_d, color(sc.r_d, light.color)))
        if model is SpecularModel.PHONG:
            two = _scale(2.0 * n_dot_l, N)
            R = _add(two, L) if REFLECT_PLUS in mk else _sub(two, L)
            if GLSL_REFLECT_SIGN in mk:
                R = _scale(-1.0, R)  # reflect(L, N) = L − 2(N·L)N = −R
            cosine = cut(_dot(R, E))
        else:
            H = _add(L, E)
            if HALFWAY_NOT_NORMALIZED not in mk:
                H = _unit(H)
            cosine = cut(_dot(N, H))
        s = _power(cosine, m)
        if sc.backface is Backface.OPENGL and n_dot_l <= 0.0:
            s = 0.0
        specs.append(_scale(s, color(sc.r_s, light.L_s)))
    amb = (
        _f(sc.r_a)[0] * _f(sc.ambient_light)[0],
        _f(sc.r_a)[1] * _f(sc.ambient_light)[1],
        _f(sc.r_a)[2] * _f(sc.ambient_light)[2],
    )
    if COLOR_NOT_COMPONENTWISE in mk:
        amb = color(sc.r_a, sc.ambient_light)
    return Terms(amb, tuple(diffs), tuple(specs))


def facing(sc: Scene) -> list[bool]:
    """N·(l_j − x) > 0 for each light, exactly (Fractions)."""
    out = []
    for light in sc.lights:
        d = [a - b for a, b in zip(light.position, sc.point, strict=True)]
        out.append(sum((a * b for a, b in zip(sc.normal, d, strict=True)), Fraction(0)) > 0)
    return out


def conventions_differ(sc: Scene) -> list[bool]:
    """Per light: whether OpenGL's and the slides' back-face conventions give different
    highlights (:func:`cgtutor.math.lighting.backface_conventions_differ`)."""
    if sc.observer is None:
        return [False] * len(sc.lights)
    res = lighting.backface_conventions_differ(
        _f(sc.point),
        _f(sc.normal),
        _f(sc.observer),
        [_f(x.position) for x in sc.lights],
        model=sc.model,
    )
    return [bool(v) for v in res]


def expected_rgb(values: Sequence[float], tol: Tolerance) -> Expected:
    return Expected(values=tuple(float(v) for v in values), labels=CHANNELS, tolerance=tol)


def _coincide(a: Sequence[Number], b: Sequence[Number], tol: Tolerance) -> bool:
    """All components within SEPARATION_FACTOR half-widths (floats suffice for a margin)."""
    for x, y in zip(a, b, strict=True):
        fx, fy = float(x), float(y)
        band = float(tol.band(Fraction(fy))) * SEPARATION_FACTOR
        band += lighting.EPS * 64 * max(abs(fx), abs(fy))
        if abs(fx - fy) > band:
            return False
    return True


def separated_misconceptions(
    exp: Expected, candidates: Iterable[tuple[str, Sequence[float]]]
) -> list[Misconception]:
    """The candidates whose answers differ from the key and from every earlier kept one by
    more than :data:`SEPARATION_FACTOR` tolerance half-widths in some component; the others
    are dropped (they would teach nothing, or could not be told apart). Values that are not
    finite or exceed :data:`MAX_MISCONCEPTION_MAGNITUDE` are dropped too."""
    kept: list[Misconception] = []
    for code, vals in candidates:
        v = tuple(float(c) for c in vals)
        if not all(math.isfinite(c) and abs(c) <= MAX_MISCONCEPTION_MAGNITUDE for c in v):
            continue
        if _coincide(v, exp.values, exp.tolerance):
            continue
        if any(k.code == code and _coincide(v, k.values, exp.tolerance) for k in kept):
            continue  # the same mistake reached twice (the same answer)
        kept.append(Misconception(code, v))
    return kept


def well_separated(
    exp: Expected, wrong: Sequence[Misconception], nulls: Sequence[Misconception]
) -> bool:
    """For generators: every mistake's answer is more than :data:`SEPARATION_FACTOR`
    half-widths away from every other mistake's and from every null answer (so grading can
    name it for sure), and no null answer is near the key."""
    tol = exp.tolerance
    if any(_coincide(z.values, exp.values, tol) for z in nulls):
        return False
    for i, m in enumerate(wrong):
        if any(_coincide(m.values, z.values, tol) for z in nulls):
            return False
        if any(_coincide(m.values, o.values, tol) for o in wrong[i + 1 :]):
            return False
    return True


def scene_vectors(sc: Scene) -> list[Vec]:
    """Every vector of three numbers the statement shows (what an answer could copy)."""
    out: list[Vec] = [sc.point, sc.normal]
    if sc.observer is not None:
        out.append(sc.observer)
    for light in sc.lights:
        out += [light.position, light.color]
        if light.specular_color is not None:
            out.append(light.specular_color)
    out += [v for v in (sc.r_a, sc.r_d, sc.r_s, sc.ambient_light) if v != ZERO]
    return out


def copied_inputs(sc: Scene) -> list[Misconception]:
    """The null answers of a lighting kind besides all zeros: each input vector copied."""
    seen: set[Vec] = set()
    out = []
    for v in scene_vectors(sc):
        if v not in seen and v != ZERO:
            seen.add(v)
            out.append(Misconception(COPIED_INPUT, tuple(v)))
    return out


#: The longest exact form (characters of ``p/q``) of a channel of a generated specular or
#: phong answer: the slides' answers are short (√2/2, 1/4), so are generated ones.
MAX_GENERATED_EXACT = 24


def _isqrt_exact(q: Fraction) -> Fraction | None:
    """√q when q is the square of a fraction, else None."""
    if q < 0:
        return None
    a, b = math.isqrt(q.numerator), math.isqrt(q.denominator)
    return Fraction(a, b) if a * a == q.numerator and b * b == q.denominator else None


def _runit(v: Sequence[Fraction]) -> tuple[Fraction, ...] | None:
    n = _isqrt_exact(frac_dot(v, v))
    if not n:
        return None
    return tuple(c / n for c in v)


def rational_answer(
    sc: Scene, *, specular: bool, ambient: bool, lights: Sequence[int] | None = None
) -> list[Fraction] | None:
    """The exact answer as fractions when every direction has a rational length (the
    diffuse and, with ``specular``, the specular terms of ``lights`` (default: the asked
    lights); with ``ambient``
    the ambient term too), else None. No sympy: generators use it to keep exact answers
    short (:data:`MAX_GENERATED_EXACT`)."""
    N = _runit(sc.normal)
    if N is None:
        return None
    x = sc.point
    E = None
    if specular:
        if sc.observer is None or sc.shininess.denominator != 1:
            return None
        E = _runit([a - b for a, b in zip(sc.observer, x, strict=True)])
        if E is None:
            return None
    m = int(sc.shininess)
    acc = [sc.r_a[c] * sc.ambient_light[c] if ambient else Fraction(0) for c in range(3)]
    for j in sc.asked_lights if lights is None else lights:
        light = sc.lights[j]
        L = _runit([a - b for a, b in zip(light.position, x, strict=True)])
        if L is None:
            return None
        nl = frac_dot(N, L)
        for c in range(3):
            acc[c] += sc.r_d[c] * light.color[c] * max(nl, Fraction(0))
        if not specular or E is None:
            continue
        if sc.model is SpecularModel.PHONG:
            R = [2 * nl * n - lc for n, lc in zip(N, L, strict=True)]
            cos = frac_dot(R, E)
        else:
            H = _runit([a + b for a, b in zip(L, E, strict=True)])
            if H is None:
                return None
            cos = frac_dot(N, H)
        spec = Fraction(0) if cos <= 0 or (sc.backface is Backface.OPENGL and nl <= 0) else cos**m
        for c in range(3):
            acc[c] += sc.r_s[c] * light.L_s[c] * spec
    return acc


def exact_short(values: Sequence[Fraction] | None) -> bool:
    """Every channel's exact form ``p/q`` has at most :data:`MAX_GENERATED_EXACT` characters."""
    return values is not None and all(len(fraction_text(v)) <= MAX_GENERATED_EXACT for v in values)


def cosine_is_one(sc: Scene) -> bool:
    """Some light lies exactly along the normal (N·L = 1): then r_d ⊙ L_d is the answer and
    the normalisation is never exercised."""
    for light in sc.lights:
        d = [a - b for a, b in zip(light.position, sc.point, strict=True)]
        nd = frac_dot(sc.normal, d)
        if nd > 0 and nd * nd == frac_dot(sc.normal, sc.normal) * frac_dot(d, d):
            return True
    return False


def behind(sc: Scene) -> list[bool]:
    """Per light: N·(l − x) < 0, the light is behind the surface."""
    out = []
    for light in sc.lights:
        d = [a - b for a, b in zip(light.position, sc.point, strict=True)]
        out.append(frac_dot(sc.normal, d) < 0)
    return out


def summed(terms: Sequence[FVec], lights: Sequence[int]) -> FVec:
    """Σ of the terms of the given lights (0-based), per channel."""
    acc = [0.0, 0.0, 0.0]
    for j in lights:
        for c in range(3):
            acc[c] += terms[j][c]
    return (acc[0], acc[1], acc[2])


def clamped_to_one(v: Sequence[float]) -> FVec:
    return (min(v[0], 1.0), min(v[1], 1.0), min(v[2], 1.0))


def total(t: Terms, lights: Sequence[int] | None = None) -> FVec:
    """ambient + Σ_j (diffuse_j + specular_j) over the given light indices (0-based)."""
    idx = range(len(t.diffuse)) if lights is None else lights
    acc = list(t.ambient)
    for j in idx:
        for c in range(3):
            acc[c] += t.diffuse[j][c] + t.specular[j][c]
    return (acc[0], acc[1], acc[2])


# --------------------------------------------------------------------------------------------
# Texts
# --------------------------------------------------------------------------------------------


def dec(x: float, lang: str, places: int = EXPLAIN_PLACES) -> str:
    """A float of a worked solution, to :data:`EXPLAIN_PLACES` places."""
    return num(x, lang, places)


def dec_vec(v: Sequence[float], lang: str, places: int = EXPLAIN_PLACES) -> str:
    """A vector of floats of a worked solution, to :data:`EXPLAIN_PLACES` places."""
    return point_text(v, lang, places)


def scene_table(sc: Scene, lang: str, *, rows: Sequence[tuple[str, str]] = ()) -> Figure:
    """A table of the scene: point, normal, observer, lights, and the kind's own rows."""
    body: list[list[str]] = [
        [tr(lang, de="Punkt x", en="point x"), point_text(sc.point, lang)],
        [tr(lang, de="Normale n", en="normal n"), point_text(sc.normal, lang)],
    ]
    if sc.observer is not None:
        body.append([tr(lang, de="Beobachter (Auge)", en="observer (eye)"),
                     point_text(sc.observer, lang)])  # fmt: skip
    for j, light in enumerate(sc.lights, 1):
        body.append([tr(lang, de=f"Licht {j}: Position", en=f"light {j}: position"),
                     point_text(light.position, lang)])  # fmt: skip
        body.append([tr(lang, de=f"Licht {j}: Farbe", en=f"light {j}: colour"),
                     point_text(light.color, lang)])  # fmt: skip
        if light.specular_color is not None:
            body.append([
                tr(lang, de=f"Licht {j}: spekulare Farbe L_s", en=f"light {j}: specular L_s"),
                point_text(light.specular_color, lang),
            ])  # fmt: skip
    body.extend([a, b] for a, b in rows)
    header = [tr(lang, de="Größe", en="quantity"), tr(lang, de="Wert", en="value")]
    scene = {  # also drawn: x, n, the lights and the observer (cgtutor.outputs.figures)
        "point": [float(c) for c in sc.point],
        "normal": [float(c) for c in sc.normal],
        "lights": [[float(c) for c in light.position] for light in sc.lights],
        "observer": None if sc.observer is None else [float(c) for c in sc.observer],
    }
    return Figure("table", {"header": header, "rows": body, "scene": scene},
                  tr(lang, de="Szene", en="Scene"))  # fmt: skip


def answer_format(exp: Expected, lang: str) -> str:
    places = exp.tolerance.canonical_places()
    ex = [Fraction(1, 10), Fraction(1, 4), Fraction(3, 2)]
    example = " ".join(format_number(v, places, lang) for v in ex)
    return tr(
        lang,
        de=f"Antwort: drei Zahlen R G B (durch Leerzeichen getrennt), "
        f"{exp.tolerance.describe('de')}, z. B. {example}. Werte über 1 nicht abschneiden.",
        en=f"Answer: three numbers R G B (separated by spaces), "
        f"{exp.tolerance.describe('en')}, e.g. {example}. Do not clamp values above 1.",
    )


def final_decimal(exp: Expected, lang: str) -> str:
    """The key as the worked solution's decimal answer (accepted by check)."""
    places = exp.tolerance.canonical_places()
    return " ".join(format_number(v, places if places is not None else 10, lang)
                    for v in exp.values)  # fmt: skip


def model_name(model: SpecularModel, lang: str) -> str:
    if model is SpecularModel.PHONG:
        return tr(lang, de="Phong, (R·E)^m mit R = 2(N·L)N − L",
                  en="Phong, (R·E)^m with R = 2(N·L)N − L")  # fmt: skip
    return tr(lang, de="Blinn-Phong, (N·H)^m mit H = normalize(L + E)",
              en="Blinn-Phong, (N·H)^m with H = normalize(L + E)")  # fmt: skip


def luminance_note(lang: str) -> str:
    return tr(
        lang,
        de="Die Ergebnisse sind Leuchtdichten, als Farben geschrieben: sie dürfen größer als 1 "
        "sein und werden nur für die Anzeige auf [0, 1] abgeschnitten.",
        en="The results are luminances written as colours: they may exceed 1 and are clamped "
        "to [0, 1] only for display.",
    )


def backface_note(sc: Scene, j: int, lang: str) -> str:
    """Says which convention decided light j's highlight (only called where they differ)."""
    if sc.backface is Backface.OPENGL:
        return tr(
            lang,
            de=f"Licht {j} liegt hinter der Fläche (N·L ≤ 0), der spekulare Kosinus ist aber "
            "positiv. Verwendet wird die OpenGL-Konvention (OpenGL 2.1 §2.14.1): kein "
            "Glanzlicht, wenn N·L ≤ 0. Die Folien verlangen nur R·E > 0 (backface = "
            '"slides") und gäben hier ein Glanzlicht.',
            en=f"Light {j} is behind the surface (N·L ≤ 0), but the specular cosine is "
            "positive. The OpenGL convention is used (OpenGL 2.1 §2.14.1): no highlight when "
            'N·L ≤ 0. The slides ask only R·E > 0 (backface = "slides") and would give a '
            "highlight here.",
        )
    return tr(
        lang,
        de=f"Licht {j} liegt hinter der Fläche (N·L ≤ 0), der spekulare Kosinus ist aber "
        "positiv. Verwendet wird die Konvention der Folien (nur R·E > 0 bzw. N·H > 0): es gibt "
        "ein Glanzlicht. OpenGL (2.1 §2.14.1) setzt es bei N·L ≤ 0 auf 0.",
        en=f"Light {j} is behind the surface (N·L ≤ 0), but the specular cosine is positive. "
        "The slides' convention is used (only R·E > 0 resp. N·H > 0): there is a highlight. "
        "OpenGL (2.1 §2.14.1) sets it to 0 when N·L ≤ 0.",
    )


def convention_sentence(sc: Scene, lang: str) -> str:
    """A sentence for the statement naming the back-face convention (where it matters)."""
    if sc.backface is Backface.OPENGL:
        return tr(
            lang,
            de="Konvention (OpenGL): liegt das Licht hinter der Fläche (N·L ≤ 0), gibt es kein "
            "Glanzlicht.",
            en="Convention (OpenGL): a light behind the surface (N·L ≤ 0) gives no highlight.",
        )
    return tr(
        lang,
        de="Konvention (Folien): es zählt nur die Bedingung des spekularen Kosinus (> 0), auch "
        "wenn das Licht hinter der Fläche liegt.",
        en="Convention (slides): only the specular cosine condition (> 0) counts, even when "
        "the light is behind the surface.",
    )


# --------------------------------------------------------------------------------------------
# Exact worked solutions (sympy, imported inside)
# --------------------------------------------------------------------------------------------


def sym_text(e: sympy.Expr, lang: str = "en") -> str:
    """Unicode text of an exact value: 3·√13/13, 2/5. A value whose exact form is longer
    than :data:`MAX_EXACT_TEXT` characters (nested roots from a half vector, say) is written
    as a 10-place decimal ``≈ 0.1234567890`` instead."""
    import re

    import sympy as sp

    if e.is_Rational and max(abs(int(e.p)), int(e.q)).bit_length() > MAX_EXACT_BITS:
        return "≈ " + format_number(sym_float(e), LONG_DECIMAL_PLACES, lang)
    try:
        s = sp.sstr(e)
    except ValueError:  # integers beyond Python's str limit
        return "≈ " + format_number(sym_float(e), LONG_DECIMAL_PLACES, lang)
    s = re.sub(r"sqrt\((\d+)\)", r"√\1", s)
    s = s.replace("sqrt(", "√(").replace("**", "^").replace("*", "·")
    if len(s) > MAX_EXACT_TEXT:
        return "≈ " + format_number(sym_float(e), LONG_DECIMAL_PLACES, lang)
    return s


def paren(s: str) -> str:
    """Parenthesise a compound text (2·√13 → (2·√13)) where it follows a '/' or '^'."""
    return f"({s})" if any(c in s for c in "·/+−- ") else s


def sym_vec_text(v: Sequence[sympy.Expr], lang: str) -> str:
    sep = "; " if lang == "de" else ", "
    return "(" + sep.join(sym_text(c, lang) for c in v) + ")"


def sym_tex(e: sympy.Expr) -> str:
    """LaTeX of an exact value (a decimal where the exact form is too long, see sym_text)."""
    import sympy as sp

    t = sym_text(e)
    if t.startswith("≈"):
        return r"\approx " + t[2:]
    return str(sp.latex(e))


def sym_vec_tex(v: Sequence[sympy.Expr]) -> str:
    return r"\left(" + ", ".join(sym_tex(c) for c in v) + r"\right)"


def sym_float(e: sympy.Expr) -> float:
    import sympy as sp

    return float(sp.N(e, 30))


def sym_dec_vec(v: Sequence[sympy.Expr], lang: str) -> str:
    return dec_vec([sym_float(c) for c in v], lang)


class ExactLight(Record):
    d: tuple[Any, ...]  # l − x
    length: Any  # |l − x|
    L: tuple[Any, ...]
    n_dot_l: Any
    R: tuple[Any, ...] | None
    H: tuple[Any, ...] | None  # None for L + E = 0 (no highlight)
    cosine: Any  # R·E or N·H (not clamped)
    spec: Any  # the specular factor after clamp, power and convention
    diffuse: tuple[Any, ...]
    specular: tuple[Any, ...]


class ExactScene(Record):
    N: tuple[Any, ...]
    n_len: Any
    e: tuple[Any, ...] | None
    e_len: Any
    E: tuple[Any, ...] | None
    ambient: tuple[Any, ...]
    lights: tuple[ExactLight, ...]


def expandable(sc: Scene) -> bool:
    """Whether exact powers (cosine)^m may be expanded: m a whole number ≤ MAX_EXPAND_POWER
    (an expanded (a + b√c)^10000 would never finish)."""
    return sc.shininess.denominator == 1 and sc.shininess <= MAX_EXPAND_POWER


def simpler(e: Any) -> Any:
    """``radsimp(expand(e))`` where that is shorter (and printable), else ``e``."""
    import sympy as sp

    try:
        out = sp.radsimp(sp.expand(e))
        return out if len(sp.sstr(out)) <= len(sp.sstr(e)) else e
    except ValueError:  # a rational too long to print: keep it, sym_text writes a decimal
        return e


def exact_sum(sc: Scene, terms: Sequence[Any]) -> Any:
    """The exact sum of terms, simplified where that is safe (see :func:`expandable`)."""
    import sympy as sp

    total = sp.Add(*terms)
    return simpler(total) if expandable(sc) else total


def exact_scene(sc: Scene, *, with_specular: bool) -> ExactScene:
    """Every intermediate value exactly: :func:`cgtutor.math.exact.exact_phong_terms` (sympy,
    imported here), plus the unnormalised vectors and their lengths for the substitutions.
    Values are put in a simpler form for display (radicals out of denominators, powers
    expanded where they stay short); a specular factor is kept where ``with_specular``."""
    import sympy as sp

    from cgtutor.math.exact import exact_phong_terms

    def simple(e: Any) -> Any:
        return simpler(e)

    def simple_spec(e: Any) -> Any:
        return simpler(e) if expandable(sc) else e

    def sv(v: Sequence[Any]) -> tuple[Any, ...]:
        return tuple(simple(c) for c in v)

    def q(v: Sequence[Fraction]) -> tuple[Any, ...]:
        return tuple(sp.Rational(c.numerator, c.denominator) for c in v)

    def norm(v: Sequence[Any]) -> Any:
        return sp.sqrt(sum(c * c for c in v))

    x = q(sc.point)
    zero = (Fraction(0),) * 3
    t = exact_phong_terms(
        sc.point,
        sc.normal,
        _eye(sc),
        [lt.position for lt in sc.lights],
        [lt.color for lt in sc.lights],
        r_a=sc.r_a,
        r_d=sc.r_d,
        r_s=sc.r_s if with_specular else zero,
        m=sc.shininess,
        ambient_light=sc.ambient_light,
        light_specular=[lt.L_s for lt in sc.lights],
        model=sc.model,
        backface=sc.backface,
    )
    e = e_len = E = None
    if sc.observer is not None:
        e = tuple(a - b for a, b in zip(q(sc.observer), x, strict=True))
        e_len = norm(e)
        E = sv(t.E)
    out = []
    for light, st in zip(sc.lights, t.lights, strict=True):
        d = tuple(a - b for a, b in zip(q(light.position), x, strict=True))
        R = H = None
        if sc.model is SpecularModel.PHONG:
            R = sv(st.R_or_H)
        elif any(c != 0 for c in st.R_or_H):
            H = sv(st.R_or_H)
        out.append(
            ExactLight(
                d=d,
                length=norm(d),
                L=sv(st.L),
                n_dot_l=simple(st.n_dot_l),
                R=R,
                H=H,
                cosine=simple(st.spec_cosine),
                spec=simple_spec(st.spec_factor),
                diffuse=sv(st.diffuse),
                specular=tuple(simple_spec(c) for c in st.specular),
            )
        )
    return ExactScene(sv(t.N), norm(q(sc.normal)), e, e_len, E, sv(t.ambient), tuple(out))


def light_steps(sc: Scene, ex: ExactScene, j: int, lang: str, *, with_specular: bool) -> list[Step]:
    """The steps for light j (1-based): L, N·L, and (with_specular) R or H, the cosine, the
    power."""

    lt = ex.lights[j - 1]
    light = sc.lights[j - 1]
    tag = f"_{j}" if len(sc.lights) > 1 else ""
    steps = [
        Step(
            title=tr(lang, de=f"Richtung zum Licht {j}", en=f"Direction to light {j}"),
            formula=f"L{tag} = (l{tag} − x)/|l{tag} − x|",
            formula_tex=rf"L{tag} = \frac{{l{tag} - x}}{{\lVert l{tag} - x \rVert}}",
            substitution=f"({point_text(light.position, lang)} − {point_text(sc.point, lang)})"
            f"/|{sym_vec_text(lt.d, lang)}| = "
            f"{sym_vec_text(lt.d, lang)}/{paren(sym_text(lt.length))}",
            substitution_tex=rf"\frac{{{sym_vec_tex(lt.d)}}}{{{sym_tex(lt.length)}}}",
            exact=sym_vec_text(lt.L, lang),
            exact_tex=sym_vec_tex(lt.L),
            decimal=sym_dec_vec(lt.L, lang),
        )
    ]
    facing_txt = (
        tr(lang, de="N·L > 0: das Licht beleuchtet die Vorderseite.",
           en="N·L > 0: the light shines on the front side.")
        if lt.n_dot_l > 0
        else tr(lang, de="N·L ≤ 0: das Licht liegt hinter der Fläche, der diffuse Anteil ist 0.",
                en="N·L ≤ 0: the light is behind the surface; the diffuse term is 0.")
    )  # fmt: skip
    steps.append(
        Step(
            title=tr(lang, de="Kosinus N·L", en="Cosine N·L"),
            formula=f"N·L{tag}",
            formula_tex=rf"N \cdot L{tag}",
            substitution=f"{sym_vec_text(ex.N, lang)} · {sym_vec_text(lt.L, lang)}",
            exact=sym_text(lt.n_dot_l),
            exact_tex=sym_tex(lt.n_dot_l),
            decimal=dec(sym_float(lt.n_dot_l), lang),
            note=facing_txt,
        )
    )
    if not with_specular:
        return steps
    if sc.model is SpecularModel.PHONG and lt.R is not None:
        steps.append(
            Step(
                title=tr(lang, de="Reflektierter Vektor R", en="Reflected vector R"),
                formula=f"R{tag} = 2(N·L{tag})N − L{tag}",
                formula_tex=rf"R{tag} = 2(N \cdot L{tag})\,N - L{tag}",
                substitution=f"2·{paren(sym_text(lt.n_dot_l))}·{sym_vec_text(ex.N, lang)} − "
                f"{sym_vec_text(lt.L, lang)}",
                exact=sym_vec_text(lt.R, lang),
                exact_tex=sym_vec_tex(lt.R),
                decimal=sym_dec_vec(lt.R, lang),
            )
        )
        cos_name, cos_tex = f"R{tag}·E", rf"R{tag} \cdot E"
        assert ex.E is not None
        sub = f"{sym_vec_text(lt.R, lang)} · {sym_vec_text(ex.E, lang)}"
    else:
        assert ex.E is not None
        if lt.H is None:
            steps.append(
                Step(
                    title=tr(lang, de="Halbvektor H", en="Half vector H"),
                    formula=f"H{tag} = (L{tag} + E)/|L{tag} + E|",
                    exact=tr(lang, de="undefiniert (L + E = 0)", en="undefined (L + E = 0)"),
                    note=tr(
                        lang,
                        de="L und E zeigen genau entgegengesetzt: kein Glanzlicht.",
                        en="L and E point exactly opposite: no highlight.",
                    ),
                )  # fmt: skip
            )
            sub = "0"
        else:
            steps.append(
                Step(
                    title=tr(lang, de="Halbvektor H", en="Half vector H"),
                    formula=f"H{tag} = (L{tag} + E)/|L{tag} + E|",
                    formula_tex=rf"H{tag} = \frac{{L{tag} + E}}{{\lVert L{tag} + E \rVert}}",
                    substitution=f"({sym_vec_text(lt.L, lang)} + {sym_vec_text(ex.E, lang)})/|…|",
                    exact=sym_vec_text(lt.H, lang),
                    exact_tex=sym_vec_tex(lt.H),
                    decimal=sym_dec_vec(lt.H, lang),
                )
            )
            sub = f"{sym_vec_text(ex.N, lang)} · {sym_vec_text(lt.H, lang)}"
        cos_name, cos_tex = f"N·H{tag}", rf"N \cdot H{tag}"
    steps.append(
        Step(
            title=tr(lang, de=f"Spekularer Kosinus {cos_name}", en=f"Specular cosine {cos_name}"),
            formula=cos_name,
            formula_tex=cos_tex,
            substitution=sub,
            exact=sym_text(lt.cosine),
            exact_tex=sym_tex(lt.cosine),
            decimal=dec(sym_float(lt.cosine), lang),
        )
    )
    m = sc.shininess
    if lt.cosine > 0 and (lt.n_dot_l > 0 or sc.backface is Backface.SLIDES):
        note = ""
    elif not lt.cosine > 0:
        note = tr(lang, de=f"{cos_name} ≤ 0: kein Glanzlicht.",
                  en=f"{cos_name} ≤ 0: no highlight.")  # fmt: skip
    else:
        note = tr(lang, de="N·L ≤ 0: nach der OpenGL-Konvention kein Glanzlicht.",
                  en="N·L ≤ 0: no highlight under the OpenGL convention.")  # fmt: skip
    steps.append(
        Step(
            title=tr(lang, de="Potenz mit dem Glanzexponenten m", en="Power with shininess m"),
            formula=f"max({cos_name}, 0)^m",
            formula_tex=rf"\max({cos_tex}, 0)^{{m}}",
            substitution=f"max({sym_text(lt.cosine)}, 0)^{num(m, lang)}",
            exact=sym_text(lt.spec),
            exact_tex=sym_tex(lt.spec),
            decimal=dec(sym_float(lt.spec), lang),
            note=note,
        )
    )
    return steps


def observer_steps(sc: Scene, ex: ExactScene, lang: str) -> list[Step]:

    assert sc.observer is not None and ex.e is not None and ex.E is not None
    return [
        Step(
            title=tr(lang, de="Richtung zum Beobachter", en="Direction to the observer"),
            formula="E = (eye − x)/|eye − x|",
            formula_tex=r"E = \frac{eye - x}{\lVert eye - x \rVert}",
            substitution=f"({point_text(sc.observer, lang)} − {point_text(sc.point, lang)})"
            f"/|{sym_vec_text(ex.e, lang)}| = "
            f"{sym_vec_text(ex.e, lang)}/{paren(sym_text(ex.e_len))}",
            substitution_tex=rf"\frac{{{sym_vec_tex(ex.e)}}}{{{sym_tex(ex.e_len)}}}",
            exact=sym_vec_text(ex.E, lang),
            exact_tex=sym_vec_tex(ex.E),
            decimal=sym_dec_vec(ex.E, lang),
        )
    ]


def normal_step(sc: Scene, ex: ExactScene, lang: str) -> Step:
    return Step(
        title=tr(lang, de="Normierte Normale", en="Unit normal"),
        formula="N = n/|n|",
        formula_tex=r"N = \frac{n}{\lVert n \rVert}",
        substitution=f"{point_text(sc.normal, lang)}/{paren(sym_text(ex.n_len))}",
        exact=sym_vec_text(ex.N, lang),
        exact_tex=sym_vec_tex(ex.N),
        decimal=sym_dec_vec(ex.N, lang),
        note=""
        if ex.n_len == 1
        else tr(lang, de="n hat nicht Länge 1: erst normieren.",
                en="n does not have length 1: normalise it first."),
    )  # fmt: skip


def channel_step(
    title: str,
    formula: str,
    formula_tex: str,
    substitution: str,
    values: Sequence[Any],
    lang: str,
    note: str = "",
) -> Step:
    return Step(
        title=title,
        formula=formula,
        formula_tex=formula_tex,
        substitution=substitution,
        exact=sym_vec_text(values, lang),
        exact_tex=sym_vec_tex(values),
        decimal=sym_dec_vec(values, lang),
        note=note,
    )


# --------------------------------------------------------------------------------------------
# Generation (slide-like scenes)
# --------------------------------------------------------------------------------------------

#: Normals as on the slides: axis-aligned, or simple like (0, 1, 1).
NORMALS: tuple[tuple[int, int, int], ...] = (
    (0, 0, 1), (0, 1, 0), (1, 0, 0), (0, 0, 1), (0, 1, 0),
    (0, 1, 1), (1, 0, 1), (1, 1, 0), (0, 0, 2),
)  # fmt: skip
#: Offsets with integer lengths (3, 5, 6, 7, 9): exact forms stay simple.
NICE_OFFSETS: tuple[tuple[int, int, int], ...] = (
    (3, 0, 4), (0, 3, 4), (4, 0, 3), (0, 4, 3), (1, 2, 2), (2, 1, 2), (2, 2, 1),
    (2, 3, 6), (3, 2, 6), (6, 2, 3), (4, 4, 2), (2, 4, 4), (0, 0, 5), (0, 0, 3),
)  # fmt: skip
#: Reflectances with one decimal.
TENTHS = tuple(Fraction(k, 10) for k in range(1, 10))
#: Simple light colours.
COLORS: tuple[tuple[Fraction, Fraction, Fraction], ...] = tuple(
    _vec3([Fraction(c) for c in v])
    for v in (
        (1, 1, 1), (1, 1, 1), (1, 1, 1), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0),
        (Fraction(1, 2), Fraction(1, 2), Fraction(1, 2)), (1, Fraction(1, 2), 0),
        (0, Fraction(1, 2), 1), (1, 0, 1),
    )
)  # fmt: skip


def nice_offset(rng: random.Random) -> tuple[int, int, int]:
    """A permuted, signed one of NICE_OFFSETS (an integer length)."""
    base = list(rng.choice(NICE_OFFSETS))
    rng.shuffle(base)
    return (
        base[0] * rng.choice((1, -1)),
        base[1] * rng.choice((1, -1)),
        base[2] * rng.choice((1, -1)),
    )


#: The NORMALS of integer length (specular and phong keep every length rational).
UNIT_LENGTH_NORMALS = tuple(
    v for v in NORMALS if math.isqrt(sum(c * c for c in v)) ** 2 == sum(c * c for c in v)
)


def nice_offset_on_side(
    rng: random.Random, n: Sequence[int], side: int, tries: int = 30
) -> tuple[int, int, int] | None:
    """A :func:`nice_offset` in front of the surface (``side = 1``) or behind it (``-1``)."""
    for _ in range(tries):
        d = nice_offset(rng)
        if frac_dot(n, d) * side > 0:
            return d
    return None


def blinn_observer(rng: random.Random, d: Sequence[int]) -> tuple[int, int, int]:
    """An observer offset for light offset ``d`` whose half vector is a nice direction h:
    e = 2(h·d)h − |h|²d mirrors d about h, so L + E ∥ h and every length is an integer
    (H, N·H and the answer stay rational)."""
    h = nice_offset(rng)
    hh = frac_dot(h, h)
    e = [2 * frac_dot(h, d) * a - hh * b for a, b in zip(h, d, strict=True)]
    g = math.gcd(*(int(c) for c in e)) or 1
    return (int(e[0]) // g, int(e[1]) // g, int(e[2]) // g)


def offset(rng: random.Random) -> tuple[int, int, int]:
    """A small integer offset: :func:`nice_offset`, or random like the slides' (4, 0, 6)."""
    if rng.randint(0, 1):
        return nice_offset(rng)
    return (rng.randint(-5, 6), rng.randint(-5, 6), rng.randint(-5, 6))


def frac_dot(a: Sequence[Fraction | int], b: Sequence[Fraction | int]) -> Fraction:
    return sum((Fraction(x) * Fraction(y) for x, y in zip(a, b, strict=True)), Fraction(0))


def mirror_offset(n: Sequence[int], d: Sequence[int]) -> tuple[Fraction, Fraction, Fraction]:
    """The mirror image 2(n·d)n/|n|² − d of d about n (integer for the NORMALS)."""
    k = 2 * frac_dot(n, d) / frac_dot(n, n)
    return _vec3([k * a - b for a, b in zip(n, d, strict=True)])


def one_decimal_rgb(rng: random.Random, *, gray: bool = False) -> Vec:
    if gray:
        v = rng.choice(TENTHS)
        return (v, v, v)
    return (rng.choice(TENTHS), rng.choice(TENTHS), rng.choice(TENTHS))


def coloured_rgb(rng: random.Random) -> Vec:
    """A reflectance with one decimal whose channels are not all equal (a coloured surface)."""
    while True:
        v = one_decimal_rgb(rng)
        if len(set(v)) > 1:
            return v


def json_rgb(v: Sequence[Fraction]) -> list[int | str]:
    return _json_vec(v)


def json_int(v: Sequence[int | Fraction]) -> list[int | str]:
    return _json_vec([Fraction(c) for c in v])


def generate_until(
    rng: random.Random,
    draw: Callable[[random.Random], dict[str, Any] | None],
    accept: Callable[[dict[str, Any]], bool],
    what: str,
) -> dict[str, Any]:
    """Draw candidates until one is accepted (bounded; a RuntimeError is a generator bug)."""
    for _ in range(GENERATE_TRIES):
        p = draw(rng)
        if p is not None and accept(p):
            return p
    raise RuntimeError(f"no acceptable {what} exercise found in {GENERATE_TRIES} tries")


# --------------------------------------------------------------------------------------------
# Tutor steps (Kind.steps, practice --steps): the slides' chain, with follow-through
# --------------------------------------------------------------------------------------------

#: Significant digits of the irrational values of a step chain (square roots, fractional
#: powers): far beyond float64's 17, so each step's float is correctly rounded except in ties
#: closer than about 1e-40 relative. No sympy: this is the checking path.
STEP_DIGITS = 60
_SCTX = decimal.Context(prec=STEP_DIGITS, Emax=10**6, Emin=-(10**6), traps=[])
#: A sum of decimals at most this share of its largest addend is an exact cancellation (0):
#: the addends carry STEP_DIGITS digits, so a true sum this small is a zero (a grazing light,
#: a light exactly opposite the eye) that rounding left a residue of.
_CANCEL = decimal.Decimal(10) ** -(STEP_DIGITS - 15)
#: Exact powers whose result would exceed this many bits are taken in decimals instead.
MAX_STEP_BITS = 4096
#: A value computed from a student's earlier values beyond this magnitude is not expected
#: (the right value is, for that component): no follow-through from absurd numbers, and
#: every expected value can be written out (at most 60 digits).
MAX_STEP_MAGNITUDE = Fraction(10) ** 12

#: A value of a step chain: exact (Fraction), or a STEP_DIGITS-digit decimal where irrational.
X = Fraction | decimal.Decimal
XVec = tuple[X, ...]


def _xd(a: X) -> decimal.Decimal:
    if isinstance(a, decimal.Decimal):
        return a
    return _SCTX.divide(decimal.Decimal(a.numerator), decimal.Decimal(a.denominator))


def x_sum(terms: Iterable[X]) -> X:
    """Σ terms: exact when every term is; an exact cancellation of decimals gives 0."""
    ts = list(terms)
    if all(isinstance(t, Fraction) for t in ts):
        return sum(ts, Fraction(0))
    s = decimal.Decimal(0)
    big = decimal.Decimal(0)
    for t in ts:
        d = _xd(t)
        s = _SCTX.add(s, d)
        big = max(big, d.copy_abs())
    if s.is_zero() or s.copy_abs() <= _SCTX.multiply(big, _CANCEL):
        return Fraction(0)
    return s


def x_neg(a: X) -> X:
    return a.copy_negate() if isinstance(a, decimal.Decimal) else -a


def x_mul(a: X, b: X) -> X:
    if a == 0 or b == 0:
        return Fraction(0)
    if isinstance(a, Fraction) and isinstance(b, Fraction):
        return a * b
    return _SCTX.multiply(_xd(a), _xd(b))


def x_div(a: X, b: X) -> X:
    """a / b (b ≠ 0)."""
    if a == 0:
        return Fraction(0)
    if isinstance(a, Fraction) and isinstance(b, Fraction):
        return a / b
    return _SCTX.divide(_xd(a), _xd(b))


def x_sqrt(q: X) -> X:
    """√q (q ≥ 0): exact where q is the square of a fraction."""
    if isinstance(q, Fraction):
        r = _isqrt_exact(q)
        if r is not None:
            return r
    return _SCTX.sqrt(_xd(q))


def x_pow(a: X, m: Fraction) -> X:
    """a^m for a > 0 (exact for a whole m and an exact a of moderate size)."""
    if m == 0:
        return Fraction(1)
    if m.denominator == 1:
        k = int(m)
        if isinstance(a, Fraction):
            bits = (a.numerator.bit_length() + a.denominator.bit_length()) * abs(k)
            if bits <= MAX_STEP_BITS:
                return a**k
        return _SCTX.power(_xd(a), k)
    return _SCTX.power(_xd(a), _xd(m))


def x_round(a: X, places: int) -> Fraction:
    return round(Fraction(a), places)


def x_out(a: X) -> Number | None:
    """The value a step shows: the Fraction where exact, else the correctly rounded float;
    None beyond :data:`MAX_STEP_MAGNITUDE` (or not finite)."""
    if isinstance(a, Fraction):
        return a if abs(a) <= MAX_STEP_MAGNITUDE else None
    if not a.is_finite() or a.copy_abs() > MAX_STEP_MAGNITUDE:
        return None
    return float(a)


def xv(v: Sequence[Fraction | int]) -> XVec:
    return tuple(Fraction(c) for c in v)


def xv_dot(a: Sequence[X], b: Sequence[X]) -> X:
    return x_sum(x_mul(p, q) for p, q in zip(a, b, strict=True))


def xv_add(a: Sequence[X], b: Sequence[X]) -> XVec:
    return tuple(x_sum((p, q)) for p, q in zip(a, b, strict=True))


def xv_sub(a: Sequence[X], b: Sequence[X]) -> XVec:
    return tuple(x_sum((p, x_neg(q))) for p, q in zip(a, b, strict=True))


def xv_scale(k: X, a: Sequence[X]) -> XVec:
    return tuple(x_mul(k, c) for c in a)


def xv_unit(a: Sequence[X]) -> XVec:
    """a/|a| (the zero vector stays zero, as in :func:`_unit`)."""
    n2 = xv_dot(a, a)
    if n2 == 0:
        return tuple(Fraction(0) for _ in a)
    n = x_sqrt(n2)
    return tuple(x_div(c, n) for c in a)


def _clamp0(c: X) -> X:
    return c if c > 0 else Fraction(0)


def _clamp1(v: Sequence[X]) -> XVec:
    return tuple(c if c < 1 else Fraction(1) for c in v)


_ONES: Vec = (Fraction(1), Fraction(1), Fraction(1))


def _weighted(r: Vec, c: Vec, k: X, mistake: str | None = None) -> XVec:
    """r ⊙ c · k, or what the named mistake makes of it (the colour of a term)."""
    rf: Sequence[Fraction] = _ONES if mistake == REFLECTANCE_FORGOTTEN else r
    cf: Sequence[Fraction] = _ONES if mistake == LIGHT_COLOR_IGNORED else c
    if mistake == COLOR_NOT_COMPONENTWISE:
        s = x_mul(frac_dot(rf, cf), k)
        return (s, s, s)
    return tuple(x_mul(a * b, k) for a, b in zip(rf, cf, strict=True))


def _reflected(N: Sequence[X], L: Sequence[X], nl: X, *, plus: bool = False) -> XVec:
    """R = 2(N·L)N − L (``plus``: the wrong sign, 2(N·L)N + L)."""
    two = xv_scale(x_mul(Fraction(2), nl), N)
    return xv_add(two, L) if plus else xv_sub(two, L)


def _spec_factor(sc: Scene, cos: X, nl: X, m: Fraction) -> X:
    """max(cos, 0)^m, and 0 for a light behind the surface under the OpenGL convention."""
    if sc.backface is Backface.OPENGL and not nl > 0:
        return Fraction(0)
    if not cos > 0:
        return Fraction(0)
    return x_pow(cos, m)


def _vsum(vs: Sequence[Sequence[X]]) -> XVec:
    return tuple(x_sum(v[c] for v in vs) for c in range(3))


def _right_light(sc: Scene, i: int) -> tuple[XVec, XVec]:
    """The right diffuse and specular terms of light i (0-based), for the mistakes that use
    another light's term."""
    x, light = xv(sc.point), sc.lights[i]
    N = xv_unit(xv(sc.normal))
    L = xv_unit(xv_sub(xv(light.position), x))
    nl = xv_dot(N, L)
    diff = _weighted(sc.r_d, light.color, _clamp0(nl))
    if sc.observer is None:
        return diff, (Fraction(0),) * 3
    E = xv_unit(xv_sub(xv(sc.observer), x))
    if sc.model is SpecularModel.PHONG:
        cos = xv_dot(_reflected(N, L, nl), E)
    else:
        cos = xv_dot(N, xv_unit(xv_add(L, E)))
    return diff, _weighted(sc.r_s, light.L_s, _spec_factor(sc, cos, nl, sc.shininess))


def _near(a: Sequence[Number], b: Sequence[Number], tol: Tolerance) -> bool:
    """Every component within SEPARATION_FACTOR half-widths (as :func:`_coincide`; floats
    decide where they decide for sure, exact fractions near the edge and for huge values)."""
    slack = lighting.EPS * 64
    for x, y in zip(a, b, strict=True):
        try:
            fx, fy = float(x), float(y)
        except OverflowError:
            fx = fy = math.inf
        if math.isfinite(fx) and math.isfinite(fy):
            if tol.kind == "places":
                band = 0.5 * 10.0 ** -int(tol.value)
            else:
                band = float(tol.band(Fraction(y)))
            lim = band * SEPARATION_FACTOR + slack * max(abs(fx), abs(fy))
            d = abs(fx - fy)
            if d > lim * (1 + 1e-9) + 1e-300:
                return False
            if d < lim * (1 - 1e-9):
                continue
        ex, ey = Fraction(x), Fraction(y)
        band_x = tol.band(ey) * SEPARATION_FACTOR + Fraction(slack) * max(abs(ex), abs(ey))
        if abs(ex - ey) > band_x:
            return False
    return True


def _xyz(name: str) -> tuple[str, str, str]:
    return (f"{name} (x)", f"{name} (y)", f"{name} (z)")


Values = Mapping[str, XVec]
Mistakes = Callable[[Values], Iterable[tuple[str, Sequence[X]]]]


class _Chain:
    """Builds the steps in order. Each value is computed twice: from the right earlier values
    (the step's key) and from the student's own (``given``, where there; else what the
    student's earlier values give: follow-through). The mistakes are computed from the
    student's values, like ``expected``."""

    def __init__(self, sc: Scene, given: Given | None, codes: frozenset[str]) -> None:
        self.sc = sc
        self.given = given or {}
        self.codes = codes
        self.right: dict[str, XVec] = {}
        self.mine: dict[str, XVec] = {}
        self.hidden: set[str] = set()
        self.steps: list[TutorStep] = []

    def add(
        self,
        name: str,
        title_de: str,
        title_en: str,
        labels: Sequence[str],
        value: Callable[[Values], XVec],
        *,
        after: Sequence[str] = (),
        mistakes: Mistakes | None = None,
        hidden: bool = False,
        final: Expected | None = None,
    ) -> None:
        right = value(self.right)
        self.right[name] = right
        if hidden:  # used by later steps, not asked (a normal of length 1, say)
            self.mine[name] = right
            self.hidden.add(name)
            return
        mine = value(self.mine)
        key = tuple(_shown(c) for c in right)
        if final is not None:
            key = final.values
        if mine == right:
            values = key
        else:
            values = tuple(
                k if v is None else v for v, k in zip((x_out(c) for c in mine), key, strict=True)
            )
        g = self.given.get(name)
        if g is not None and len(g) == len(right):
            self.mine[name] = tuple(Fraction(c) for c in g)
        else:
            self.mine[name] = mine
        tol = self.sc.tolerance
        exp = Expected(values=tuple(values), labels=tuple(labels), tolerance=tol)
        wrong = self._keep(exp, key, mistakes(self.mine) if mistakes is not None else ())
        self.steps.append(
            TutorStep(
                name=name,
                title_de=title_de,
                title_en=title_en,
                expected=exp,
                key=tuple(key),
                mistakes=wrong,
                after=tuple(a for a in after if a in self.right and a not in self.hidden),
            )
        )

    def _keep(
        self,
        exp: Expected,
        key: Sequence[Number],
        cands: Iterable[tuple[str, Sequence[X]]],
    ) -> tuple[Misconception, ...]:
        """The mistakes grading can tell apart: a code of the kind, finite and of sensible
        size, clearly apart from the key, from the expected value and from all zeros."""
        tol = exp.tolerance
        zero = tuple(Fraction(0) for _ in key)
        kept: list[Misconception] = []
        for code, vals in cands:
            if code not in self.codes:
                continue
            out = [x_out(c) for c in vals]
            v = tuple(c for c in out if c is not None)
            if len(v) != len(out) or any(abs(float(c)) > MAX_MISCONCEPTION_MAGNITUDE for c in v):
                continue
            if _near(v, key, tol) or _near(v, exp.values, tol) or _near(v, zero, tol):
                continue
            if any(k.code == code and _near(v, k.values, tol) for k in kept):
                continue
            kept.append(Misconception(code, v))
        return tuple(keep_distinct(exp, kept))


def _shown(c: X) -> Number:
    """A key value (always of sheet size: the inputs are bounded)."""
    v = x_out(c)
    return v if v is not None else float(_xd(c))


def steps_of(
    kind: Any,
    params: Mapping[str, Any],
    given: Given | None,
    *,
    diffuse: bool,
    specular: bool,
    ambient: bool,
) -> tuple[TutorStep, ...]:
    """:func:`tutor_steps` of a lighting kind, memoised on the parameters' and the given
    values' canonical text (checking a step asks for every step again)."""
    try:
        pkey = json.dumps(params, sort_keys=True)
    except (TypeError, ValueError):
        pkey = None
    gkey = tuple(sorted((k, tuple(Fraction(c) for c in v)) for k, v in (given or {}).items()))
    if pkey is None:
        return tutor_steps(scene_of(params), kind.expected(params), given, kind.messages,
                           diffuse=diffuse, specular=specular, ambient=ambient)  # fmt: skip
    return _steps_memo(kind, pkey, gkey, diffuse, specular, ambient)


@functools.lru_cache(maxsize=CACHE_SIZE)
def _steps_memo(
    kind: Any, pkey: str, gkey: tuple[tuple[str, tuple[Fraction, ...]], ...],
    diffuse: bool, specular: bool, ambient: bool,
) -> tuple[TutorStep, ...]:  # fmt: skip
    params = json.loads(pkey)
    return tutor_steps(
        scene_of(params), kind.expected(params), dict(gkey), kind.messages,
        diffuse=diffuse, specular=specular, ambient=ambient,
    )  # fmt: skip


def tutor_steps(
    sc: Scene,
    exp: Expected,
    given: Given | None,
    codes: Iterable[str],
    *,
    diffuse: bool,
    specular: bool,
    ambient: bool,
) -> tuple[TutorStep, ...]:
    """The steps of a lighting exercise, as the slides compute them: N (when n is not of
    length 1), E (where the highlight is asked), per asked light L_j, N·L_j, the diffuse
    term, R_j or H_j, the specular cosine and term; then the ambient term and the sum where
    the kind has them. The last step is the whole answer ``exp``."""
    ch = _Chain(sc, given, frozenset(codes))
    x, n = xv(sc.point), xv(sc.normal)
    lights = list(range(len(sc.lights))) if ambient else sc.asked_lights
    ch.add(
        "N", "Normierte Normale N = n/|n|", "Unit normal N = n/|n|", _xyz("N"),
        lambda v: xv_unit(n),
        hidden=frac_dot(sc.normal, sc.normal) == 1,
        mistakes=lambda v: [(NORMAL_NOT_NORMALIZED, n)],
    )  # fmt: skip
    has_eye = sc.observer is not None
    if has_eye:
        assert sc.observer is not None
        eye = xv(sc.observer)
        ch.add(
            "E", "Richtung zum Beobachter E = (e − x)/|e − x|",
            "Direction to the observer E = (e − x)/|e − x|", _xyz("E"),
            lambda v: xv_unit(xv_sub(eye, x)),
            hidden=not specular,
            mistakes=lambda v: [(EYE_POSITION_AS_DIRECTION, xv_unit(eye))],
        )  # fmt: skip
    diffs: list[str] = []
    specs: list[str] = []
    for i in lights:
        terms = _light_steps(
            ch, sc, exp, i, diffuse=diffuse, specular=specular,
            last_diff=not specular and not ambient and len(lights) == 1,
        )  # fmt: skip
        if diffuse:
            diffs.append(terms[0])
        if specular:
            specs.append(terms[-1])
    if ambient:
        amb_codes = (COLOR_NOT_COMPONENTWISE, LIGHT_COLOR_IGNORED, REFLECTANCE_FORGOTTEN)
        ch.add(
            "amb", "Ambienter Anteil r_a ⊙ L_a", "Ambient term r_a ⊙ L_a", CHANNELS,
            lambda v: _weighted(sc.r_a, sc.ambient_light, Fraction(1)),
            mistakes=lambda v: [
                (mk, _weighted(sc.r_a, sc.ambient_light, Fraction(1), mk)) for mk in amb_codes
            ],
        )  # fmt: skip

        def total_value(v: Values) -> XVec:
            return _vsum([v["amb"], *(v[a] for a in diffs), *(v[b] for b in specs)])

        def total_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
            amb = v["amb"]
            lit = [*(v[a] for a in diffs), *(v[b] for b in specs)]
            k = Fraction(len(lights))
            return [
                (AMBIENT_PER_LIGHT, _vsum([xv_scale(k, amb), *lit])),
                (MISSING_AMBIENT, _vsum(lit)),
                (MISSING_SPECULAR, _vsum([amb, *(v[a] for a in diffs)])),
                (ONLY_FIRST_LIGHT, _vsum([amb, v[diffs[0]], v[specs[0]]])),
                (CLAMPED_TO_ONE, _clamp1(total_value(v))),
                (AMBIENT_ONLY, amb),
            ]

        ch.add(
            "total",
            "Gesamtfarbe L_Phong = L_amb + Σ_j (L_diff,j + L_spec,j)",
            "Total colour L_Phong = L_amb + Σ_j (L_diff,j + L_spec,j)",
            CHANNELS, total_value, after=("amb", *diffs, *specs),
            mistakes=total_mistakes, final=exp,
        )  # fmt: skip
    elif diffuse and len(lights) > 1:

        def sum_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
            return [
                (ONLY_FIRST_LIGHT, v[diffs[0]]),
                (CLAMPED_TO_ONE, _clamp1(_vsum([v[a] for a in diffs]))),
            ]

        ch.add(
            "sum", "Summe über die Lichtquellen: Σ_j L_diff,j",
            "Sum over the lights: Σ_j L_diff,j", CHANNELS,
            lambda v: _vsum([v[a] for a in diffs]),
            after=tuple(diffs), mistakes=sum_mistakes, final=exp,
        )  # fmt: skip
    return tuple(ch.steps)


def _light_steps(
    ch: _Chain, sc: Scene, exp: Expected, i: int, *, diffuse: bool, specular: bool, last_diff: bool
) -> list[str]:
    """Add light i's steps (0-based) to the chain: L, N·L, the diffuse term, R or H, the
    specular cosine and term. Returns the names of its terms (diffuse, specular)."""
    x, n = xv(sc.point), xv(sc.normal)
    many = len(sc.lights) > 1
    m = sc.shininess
    names: list[str] = []
    j = i + 1
    t = str(j) if many else ""
    d = f"_{j}" if many else ""
    tagc = f",{j}" if many else ""
    sp_j = f" {j}" if many else ""
    of_de = f" von Licht {j}" if many else ""
    of_en = f" of light {j}" if many else ""
    light = sc.lights[i]
    pos = xv(light.position)
    Ln, NLn = f"L{t}", f"NL{t}"
    ch.add(
        Ln,
        f"Richtung zum Licht{sp_j}: L{d} = (l{d} − x)/|l{d} − x|",
        f"Direction to the light{sp_j}: L{d} = (l{d} − x)/|l{d} − x|",
        _xyz(f"L{d}"),
        lambda v: xv_unit(xv_sub(pos, x)),
        mistakes=lambda v: [
            (LIGHT_NOT_NORMALIZED, xv_sub(pos, x)),
            (VECTOR_REVERSED, xv_unit(xv_sub(x, pos))),
            (POSITION_AS_DIRECTION, xv_unit(pos)),
        ],
    )

    def nl_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
        out: list[tuple[str, Sequence[X]]] = [(NORMAL_NOT_NORMALIZED, (xv_dot(n, v[Ln]),))]
        if diffuse and not specular and "E" in v:  # only the diffuse term uses N·L
            out.append((OBSERVER_IN_DIFFUSE, (xv_dot(v["N"], v["E"]),)))
        return out

    ch.add(
        NLn, f"Kosinus N·L{d}", f"Cosine N·L{d}", (f"N·L{d}",),
        lambda v: (xv_dot(v["N"], v[Ln]),),
        after=("N", Ln), mistakes=nl_mistakes,
    )  # fmt: skip
    if diffuse:
        Dn = f"diff{t}"
        last = exp if last_diff else None

        def diff_value(v: Values) -> XVec:
            return _weighted(sc.r_d, light.color, _clamp0(v[NLn][0]))

        def diff_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
            nl = v[NLn][0]
            c = _clamp0(nl)
            out: list[tuple[str, Sequence[X]]] = [
                (NO_CLAMP, _weighted(sc.r_d, light.color, nl)),
                *(
                    (mk, _weighted(sc.r_d, light.color, c, mk))
                    for mk in (LIGHT_COLOR_IGNORED, REFLECTANCE_FORGOTTEN,
                               COLOR_NOT_COMPONENTWISE)
                ),  # fmt: skip
                (ROUNDED_EARLY,
                 _weighted(sc.r_d, light.color, _clamp0(x_round(nl, EARLY_PLACES)))),
            ]  # fmt: skip
            if specular and "E" in v:  # the full model: the observer in the diffuse term
                ne = _clamp0(xv_dot(v["N"], v["E"]))
                out.append((OBSERVER_IN_DIFFUSE, _weighted(sc.r_d, light.color, ne)))
            if last is not None:
                out += _last_mistakes(sc, diff_value(v), i, 0)
            return out

        ch.add(
            Dn,
            f"Diffuser Anteil{of_de}: r_d ⊙ L_d{tagc} · max(N·L{d}, 0)",
            f"Diffuse term{of_en}: r_d ⊙ L_d{tagc} · max(N·L{d}, 0)",
            CHANNELS, diff_value, after=(NLn,), mistakes=diff_mistakes, final=last,
        )  # fmt: skip
        names.append(Dn)
    if not specular:
        return names
    Cn: str | None
    if sc.model is SpecularModel.PHONG:
        Rn, Cn = f"R{t}", f"RE{t}"
        ch.add(
            Rn,
            f"Reflektierter Vektor R{d} = 2(N·L{d})N − L{d}",
            f"Reflected vector R{d} = 2(N·L{d})N − L{d}",
            _xyz(f"R{d}"),
            lambda v: _reflected(v["N"], v[Ln], v[NLn][0]),
            after=("N", Ln, NLn),
            mistakes=lambda v: [
                (REFLECT_PLUS, _reflected(v["N"], v[Ln], v[NLn][0], plus=True)),
                (
                    GLSL_REFLECT_SIGN,
                    tuple(x_neg(c) for c in _reflected(v["N"], v[Ln], v[NLn][0])),
                ),
            ],  # fmt: skip
        )
        ch.add(
            Cn, f"Spekularer Kosinus R{d}·E", f"Specular cosine R{d}·E", (f"R{d}·E",),
            lambda v: (xv_dot(v[Rn], v["E"]),),
            after=(Rn, "E"),
            mistakes=lambda v: [
                (BLINN_FOR_PHONG, (xv_dot(v["N"], xv_unit(xv_add(v[Ln], v["E"]))),)),
            ],
        )  # fmt: skip
    elif any(c != 0 for c in xv_add(ch.right[Ln], ch.right["E"])):
        Hn, Cn = f"H{t}", f"NH{t}"
        ch.add(
            Hn,
            f"Halbvektor H{d} = (L{d} + E)/|L{d} + E|",
            f"Half vector H{d} = (L{d} + E)/|L{d} + E|",
            _xyz(f"H{d}"),
            lambda v: xv_unit(xv_add(v[Ln], v["E"])),
            after=(Ln, "E"),
            mistakes=lambda v: [
                (HALFWAY_NOT_NORMALIZED, xv_add(v[Ln], v["E"])),
                (PHONG_FOR_BLINN, _reflected(v["N"], v[Ln], v[NLn][0])),
            ],
        )
        ch.add(
            Cn, f"Spekularer Kosinus N·H{d}", f"Specular cosine N·H{d}", (f"N·H{d}",),
            lambda v: (xv_dot(v["N"], v[Hn]),),
            after=("N", Hn),
            mistakes=lambda v: [
                (PHONG_FOR_BLINN, (xv_dot(_reflected(v["N"], v[Ln], v[NLn][0]), v["E"]),)),
            ],
        )  # fmt: skip
    else:  # L + E = 0: no half vector, no highlight (docs/conventions.md §1)
        Cn = None
    Sn = f"spec{t}"
    last = exp if not diffuse else None
    cos_name = f"R{d}·E" if sc.model is SpecularModel.PHONG else f"N·H{d}"

    def cos_of(v: Values) -> X:
        return v[Cn][0] if Cn is not None else Fraction(0)

    def spec_value(v: Values) -> XVec:
        return _weighted(sc.r_s, light.L_s, _spec_factor(sc, cos_of(v), v[NLn][0], m))

    def spec_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
        cos, nl = cos_of(v), v[NLn][0]
        f = _spec_factor(sc, cos, nl, m)
        out: list[tuple[str, Sequence[X]]] = [
            (NO_EXPONENT, _weighted(sc.r_s, light.L_s, _spec_factor(sc, cos, nl, Fraction(1)))),
            *(
                (mk, _weighted(sc.r_s, light.L_s, f, mk))
                for mk in (LIGHT_COLOR_IGNORED, REFLECTANCE_FORGOTTEN, COLOR_NOT_COMPONENTWISE)
            ),
            (ROUNDED_EARLY, _weighted(
                sc.r_s, light.L_s, _spec_factor(sc, x_round(cos, EARLY_PLACES), nl, m))),
        ]  # fmt: skip
        if last is not None:
            out += _last_mistakes(sc, spec_value(v), i, 1)
        return out

    ch.add(
        Sn,
        f"Spekularer Anteil{of_de}: r_s ⊙ L_s{tagc} · max({cos_name}, 0)^m",
        f"Specular term{of_en}: r_s ⊙ L_s{tagc} · max({cos_name}, 0)^m",
        CHANNELS, spec_value,
        after=(Cn, NLn) if Cn is not None else (NLn,),
        mistakes=spec_mistakes, final=last,
    )  # fmt: skip
    names.append(Sn)
    return names


def _last_mistakes(sc: Scene, mine: XVec, i: int, which: int) -> list[tuple[str, Sequence[X]]]:
    """The mistakes of the whole answer when it is one light's term (``which``: 0 diffuse,
    1 specular): clamped to 1; another light's term; all lights summed."""
    out: list[tuple[str, Sequence[X]]] = [(CLAMPED_TO_ONE, _clamp1(mine))]
    if len(sc.lights) > 1:
        others = [_right_light(sc, k)[which] for k in range(len(sc.lights)) if k != i]
        out.append((ALL_LIGHTS_SUMMED, _vsum([mine, *others])))
        out += [(WRONG_LIGHT, o) for o in others]
    return out
