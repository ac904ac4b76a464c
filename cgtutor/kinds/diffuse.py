"""Exercise kind ``diffuse``: the diffuse colour reflected from light source j.

docs/conventions.md §1 (the slides' Phong model): L_diff = r_d ⊙ L_d,j · (N·L_j) for N·L_j > 0,
else 0, with L_j = normalize(l_j − x) and N = normalize(n). The observer is not needed.

Sheet fields (the slides' exercise 1, ``slides#diffus``)::

    point = [2, 1, 0]
    normal = [0, 0, 1]
    observer = [0, 5, 1]                              # optional (not needed for the answer)
    reflectance = { diffuse = [0.8, 0.6, 0.2] }
    lights = [{ position = [6, 1, 6], color = [1, 1, 1] }]
    light = 1                                         # optional: which light j (1-based)
    tolerance = { places = 3 }                        # optional (default: 3 places)
"""

from __future__ import annotations

import random
from collections.abc import Mapping
from typing import Any

from cgtutor.kinds import _lighting_common as lc
from cgtutor.kinds.base import Expected, Kind, Misconception, Solution, Statement, Step, tr

FIELDS = lc.SceneFields(
    reflectance=("diffuse",),
    observer_required=False,
    specular=False,
    ambient_light=False,
    asks_light=True,
)

#: Every generated variant carries these misconceptions.
CORE_CODES = frozenset(
    {lc.LIGHT_NOT_NORMALIZED, lc.OBSERVER_IN_DIFFUSE, lc.COLOR_NOT_COMPONENTWISE}
)
#: The smallest largest channel of a generated answer (no near-black answers).
MIN_ANSWER = 0.05

CODES = (
    lc.LIGHT_NOT_NORMALIZED,
    lc.NORMAL_NOT_NORMALIZED,
    lc.OBSERVER_IN_DIFFUSE,
    lc.COLOR_NOT_COMPONENTWISE,
    lc.VECTOR_REVERSED,
    lc.NO_CLAMP,
)


def _draw(rng: random.Random) -> dict[str, Any] | None:
    x = (rng.randint(0, 3), rng.randint(0, 3), rng.randint(0, 3))
    n = rng.choice(lc.NORMALS)
    count = rng.choice((1, 1, 1, 2))
    lights = []
    for _ in range(count):
        d = lc.offset(rng)
        if lc.frac_dot(n, d) <= 0:
            return None  # generated lights are never behind the surface
        pos = [a + b for a, b in zip(x, d, strict=True)]
        lights.append({"position": lc.json_int(pos), "color": lc.json_rgb(rng.choice(lc.COLORS))})
    e = lc.offset(rng)
    if lc.frac_dot(n, e) <= 0:
        return None  # the observer looks at the front side
    p: dict[str, Any] = {
        "point": lc.json_int(x),
        "normal": lc.json_int(n),
        "observer": lc.json_int([a + b for a, b in zip(x, e, strict=True)]),
        "lights": lights,
        "reflectance": {"diffuse": lc.json_rgb(lc.one_decimal_rgb(rng))},
    }
    if count > 1:
        p["light"] = rng.randint(1, count)
    return p


class DiffuseKind(Kind):
    def generate(self, rng: random.Random) -> dict[str, Any]:
        def accept(p: dict[str, Any]) -> bool:
            exp = self.expected(p)
            if max(exp.values) < MIN_ANSWER:
                return False
            codes = {m.code for m in self.misconceptions(p)}
            return CORE_CODES <= codes

        return lc.generate_until(rng, _draw, accept, "diffuse")

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        return lc.validate_scene(params, FIELDS, exercise=exercise)

    def expected(self, params: Mapping[str, Any]) -> Expected:
        sc = lc.scene_of(params)
        return lc.expected_rgb(lc.key_terms(sc).diffuse[sc.light - 1], sc.tolerance)

    def misconceptions(self, params: Mapping[str, Any]) -> list[Misconception]:
        sc = lc.scene_of(params)
        exp = self.expected(params)
        j = sc.light - 1

        def made(*mistakes: str) -> tuple[float, float, float]:
            return lc.mistaken_terms(sc, mistakes).diffuse[j]

        cands: list[tuple[str, tuple[float, float, float]]] = [
            (lc.LIGHT_NOT_NORMALIZED, made(lc.LIGHT_NOT_NORMALIZED)),
            (lc.NORMAL_NOT_NORMALIZED, made(lc.NORMAL_NOT_NORMALIZED)),
        ]
        if sc.observer is not None:
            cands.append((lc.OBSERVER_IN_DIFFUSE, made(lc.OBSERVER_IN_DIFFUSE)))
        cands += [
            (lc.COLOR_NOT_COMPONENTWISE, made(lc.COLOR_NOT_COMPONENTWISE)),
            # reversed L: clamped (the surface seems lit from behind) or not clamped
            (lc.VECTOR_REVERSED, made(lc.VECTOR_REVERSED)),
            (lc.VECTOR_REVERSED, made(lc.VECTOR_REVERSED, lc.NO_CLAMP)),
            (lc.NO_CLAMP, made(lc.NO_CLAMP)),
        ]
        return lc.separated_misconceptions(exp, cands)

    def statement(self, params: Mapping[str, Any], lang: str) -> Statement:
        sc = lc.scene_of(params)
        exp = self.expected(params)
        j = sc.light
        many = len(sc.lights) > 1
        rd = lc.point_text(sc.r_d, lang)
        light_de = f"der Lichtquelle {j}" if many else "der Lichtquelle"
        light_en = f"light source {j}" if many else "the light source"
        obs_de = (
            f" Der Betrachter befindet sich bei {lc.point_text(sc.observer, lang)}."
            if sc.observer is not None
            else ""
        )
        obs_en = (
            f" The observer is at {lc.point_text(sc.observer, lang)}." if sc.observer is not None
            else ""
        )  # fmt: skip
        text = tr(
            lang,
            de=f"Ein Flächenpunkt x = {lc.point_text(sc.point, lang)} mit der Normalen "
            f"n = {lc.point_text(sc.normal, lang)} wird von "
            f"{'Punktlichtquellen' if many else 'einer Punktlichtquelle'} beleuchtet "
            f"(Positionen und Farben siehe Tabelle).{obs_de} Der diffuse "
            f"Reflexionskoeffizient ist r_d = {rd}.\n"
            f"Welche diffuse Farbe wird von {light_de} zum Betrachter reflektiert? "
            "(Nur der diffuse Anteil des Phong-Modells.)",
            en=f"A surface point x = {lc.point_text(sc.point, lang)} with normal "
            f"n = {lc.point_text(sc.normal, lang)} is lit by "
            f"{'point lights' if many else 'a point light'} (positions and colours in the "
            f"table).{obs_en} The diffuse reflectance is r_d = {rd}.\n"
            f"Which diffuse colour is reflected from {light_en} to the observer? (Only the "
            "diffuse term of the Phong model.)",
        )
        fig = lc.scene_table(sc, lang, rows=[(tr(lang, de="r_d (diffus)", en="r_d (diffuse)"), rd)])
        return Statement(text=text, figures=(fig,), answer_format=lc.answer_format(exp, lang))

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        import sympy as sp

        sc = lc.scene_of(params)
        exp = self.expected(params)
        ex = lc.exact_scene(sc, with_specular=False)
        j = sc.light
        lt = ex.lights[j - 1]
        light = sc.lights[j - 1]
        steps: list[Step] = [lc.normal_step(sc, ex, lang)]
        steps += lc.light_steps(sc, ex, j, lang, with_specular=False)
        tag = f"_{j}" if len(sc.lights) > 1 else ""
        clamp = sp.Max(lt.n_dot_l, 0)
        steps.append(
            lc.channel_step(
                tr(lang, de="Diffuser Anteil, je Farbkanal", en="Diffuse term, per channel"),
                f"L_diff = r_d ⊙ L_d{tag} · max(N·L{tag}, 0)",
                rf"L_{{diff}} = r_d \odot L_{{d{tag}}} \cdot \max(N \cdot L{tag}, 0)",
                f"{lc.point_text(sc.r_d, lang)} ⊙ {lc.point_text(light.color, lang)} · "
                f"{lc.sym_text(clamp)}",
                lt.diffuse,
                lang,
                note=tr(
                    lang,
                    de="Der Betrachter wird für den diffusen Anteil nicht gebraucht: diffuse "
                    "Reflexion ist in alle Richtungen gleich hell. " + lc.luminance_note(lang),
                    en="The observer is not needed for the diffuse term: diffuse reflection "
                    "is equally bright in every direction. " + lc.luminance_note(lang),
                ),
            )
        )
        return Solution(
            steps=tuple(steps),
            answer_exact=lc.sym_vec_text(lt.diffuse, lang),
            answer_decimal=lc.final_decimal(exp, lang),
            answer_tex=lc.sym_vec_tex(lt.diffuse),
        )


KIND = DiffuseKind(
    name="diffuse",
    title_de="Diffuse Reflexion einer Lichtquelle",
    title_en="Diffuse reflection of one light",
    messages={code: lc.MESSAGES[code] for code in CODES},
)
