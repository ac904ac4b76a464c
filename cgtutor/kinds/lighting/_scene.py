"""The lighting kinds' scenes: :class:`Scene` and :class:`SceneFields`, the sheet's table
checked field by field (:func:`validate_scene`) and read (:func:`scene_of`).
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance
from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import variant_cache
from cgtutor.math.lighting import Backface, SpecularModel
from cgtutor.records import Record

if TYPE_CHECKING:  # pragma: no cover
    pass
from cgtutor.kinds.lighting._codes import (
    CACHE_SIZE,
    DEFAULT_TOLERANCE,
    MAX_COLOR,
    MAX_LIGHTS,
    MAX_SHININESS,
    Vec,
)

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
                message_de="Farben und Reflexionsgrade dürfen nicht negativ sein; angegeben: "
                f"{schema.quote(value)}",
            )
        if c > MAX_COLOR:
            raise SheetError(
                f"must be at most {MAX_COLOR}, got {value!r}",
                exercise=exercise,
                field=f"{fld}[{i}]",
                message_de=f"darf höchstens {MAX_COLOR} sein, nicht {schema.quote(value)}",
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
        raise SheetError(
            "the exercise must be a table",
            exercise=exercise,
            message_de="die Aufgabe muss eine Tabelle sein",
        )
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
                message_de="der Beobachter steht im Flächenpunkt, die Richtung zum Beobachter "
                "ist also nicht definiert",
            )
        out["observer"] = _json_vec(obs)
    raw_lights = schema.require(params, "lights", exercise=exercise)
    if not isinstance(raw_lights, Sequence) or isinstance(raw_lights, str) or not raw_lights:
        raise SheetError(
            "expected a non-empty list of lights, e.g. [{ position = [6, 1, 6], "
            "color = [1, 1, 1] }]",
            exercise=exercise,
            field="lights",
            message_de="erwartet wird eine nichtleere Liste von Lichtquellen, z. B. "
            "„[{ position = [6, 1, 6], color = [1, 1, 1] }]“",
        )
    if len(raw_lights) > fields.max_lights:
        raise SheetError(
            f"at most {fields.max_lights} lights, got {len(raw_lights)}",
            exercise=exercise,
            field="lights",
            message_de=f"höchstens {fields.max_lights} Lichtquellen, angegeben sind "
            f"{len(raw_lights)}",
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
                    message_de=f"unbekanntes Feld; erlaubt sind: {', '.join(light_keys)}",
                )
        if "position" not in tab:
            raise SheetError(
                "is missing", exercise=exercise, field=f"{fld}.position", message_de="fehlt"
            )
        if "color" not in tab:
            raise SheetError(
                "is missing", exercise=exercise, field=f"{fld}.color", message_de="fehlt"
            )
        pos = _vec3(schema.vector(tab["position"], 3, exercise=exercise, field=f"{fld}.position"))
        if pos == point:
            raise SheetError(
                "the light is at the surface point, so the direction to the light is undefined",
                exercise=exercise,
                field=f"{fld}.position",
                message_de="die Lichtquelle steht im Flächenpunkt, die Richtung zur Lichtquelle "
                "ist also nicht definiert",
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
                message_de=f"unbekanntes Feld; erlaubt sind: {', '.join(fields.reflectance)}",
            )
    refl_out = {}
    for key in fields.reflectance:
        if key not in refl:
            raise SheetError(
                "is missing", exercise=exercise, field=f"reflectance.{key}", message_de="fehlt"
            )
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


@variant_cache(CACHE_SIZE)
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
