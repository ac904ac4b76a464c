"""Exercise kind ``diffuse``: the diffuse colour reflected from light source j, or from all.

docs/conventions.md §1 (the slides' Phong model): L_diff = r_d ⊙ L_d,j · (N·L_j) for N·L_j > 0,
else 0 (the slides' "sonst 0"), with L_j = normalize(l_j − x) and N = normalize(n). The
observer is not needed. With ``light = "all"`` the answer is the sum over every light, and a
light behind the surface contributes 0.

Sheet fields (the slides' exercise 1, ``slides#diffus``)::

    point = [2, 1, 0]
    normal = [0, 0, 1]
    observer = [0, 5, 1]                              # optional (not needed for the answer)
    reflectance = { diffuse = [0.8, 0.6, 0.2] }
    lights = [{ position = [6, 1, 6], color = [1, 1, 1] }]
    light = 1                                         # optional: which light j (1-based), or "all"
    tolerance = { places = 3 }                        # optional (default: 3 places)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from cgtutor.kinds import base as kb
from cgtutor.kinds.base import Expected, Given, Misconception, Solution, Statement, Step, tr
from cgtutor.kinds.lighting import _common as lc

if TYPE_CHECKING:  # annotations only: `check` never draws a variant
    import random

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
#: How generated variants ask: one light, one of several, or the sum over two lights with one
#: of them behind the surface (the slides' "sonst 0").
MODES = ("one", "one", "one-of-several", "all-with-one-behind")

CODES = (
    lc.LIGHT_NOT_NORMALIZED,
    lc.NORMAL_NOT_NORMALIZED,
    lc.OBSERVER_IN_DIFFUSE,
    lc.COLOR_NOT_COMPONENTWISE,
    lc.VECTOR_REVERSED,
    lc.NO_CLAMP,
    lc.LIGHT_COLOR_IGNORED,
    lc.REFLECTANCE_FORGOTTEN,
    lc.POSITION_AS_DIRECTION,
    lc.ROUNDED_EARLY,
    lc.CLAMPED_TO_ONE,
    lc.ALL_LIGHTS_SUMMED,
    lc.WRONG_LIGHT,
    lc.ONLY_FIRST_LIGHT,
)
#: Named beyond the generators' separated mistakes (issue 21): they may coincide with others.
MORE_CODES = (lc.NOTHING_NORMALIZED,)


def _front(rng: random.Random, n: Sequence[int], sign: int = 1) -> tuple[int, int, int] | None:
    """An offset in front of the surface (``sign = -1``: behind it), or None."""
    for _ in range(20):
        d = lc.offset(rng)
        if lc.frac_dot(n, d) * sign > 0:
            return d
    return None


def _draw(rng: random.Random) -> dict[str, Any] | None:
    x = (rng.randint(0, 3), rng.randint(0, 3), rng.randint(0, 3))
    n = rng.choice(lc.NORMALS)
    mode = rng.choice(MODES)
    offsets: list[tuple[int, int, int] | None]
    if mode == "one":
        offsets = [_front(rng, n)]
    elif mode == "one-of-several":
        offsets = [_front(rng, n) for _ in range(rng.choice((2, 2, 3)))]
    else:  # one light in front, one behind; both summed
        offsets = [_front(rng, n), _front(rng, n, -1)]
    if any(d is None for d in offsets):
        return None
    lights = [
        {
            "position": lc.json_int([a + b for a, b in zip(x, d, strict=True)]),
            "color": lc.json_rgb(rng.choice(lc.COLORS)),
        }
        for d in offsets
        if d is not None
    ]
    e = _front(rng, n)  # the observer looks at the front side
    if e is None:
        return None
    p: dict[str, Any] = {
        "point": lc.json_int(x),
        "normal": lc.json_int(n),
        "observer": lc.json_int([a + b for a, b in zip(x, e, strict=True)]),
        "lights": lights,
        "reflectance": {"diffuse": lc.json_rgb(lc.one_decimal_rgb(rng))},
    }
    if mode == "one-of-several":
        p["light"] = rng.randint(1, len(lights))
    elif mode == "all-with-one-behind":
        p["light"] = lc.ALL_LIGHTS
    return p


class DiffuseKind(lc.SceneKind):
    FIELDS = FIELDS

    def generate(self, rng: random.Random) -> dict[str, Any]:
        def accept(p: dict[str, Any]) -> bool:
            sc = lc.scene_of(p)
            if lc.cosine_is_one(sc):
                return False  # N·L = 1: r_d ⊙ L_d is the answer, nothing is normalised
            exp = self.compute_key(p)  # the key alone: most drawn scenes are refused
            if max(exp.values) < MIN_ANSWER:
                return False
            wrong = self._mistakes(p)
            codes = {m.code for m in wrong}
            if sc.light == 0 and lc.NO_CLAMP not in codes:
                return False
            return CORE_CODES <= codes and lc.well_separated(exp, wrong, self.null_answers(p))

        return lc.generate_until(rng, _draw, accept, "diffuse")

    def _key(self, params: Mapping[str, Any]) -> Expected:
        sc = lc.scene_of(params)
        return lc.expected_rgb(lc.summed(lc.key_terms(sc).diffuse, sc.asked_lights), sc.tolerance)

    def _more(self, params: Mapping[str, Any]) -> list[tuple[str, lc.FVec]]:
        """Mistakes named although their answer may equal another's (then the feedback says
        that several mistakes give it): L reversed but clamped (the lit side turns dark),
        neither N nor L normalised, and the early rounding near the key."""
        sc = lc.scene_of(params)

        def made(*mistakes: str) -> lc.FVec:
            return lc.summed(lc.mistaken_terms(sc, mistakes).diffuse, sc.asked_lights)

        out = [
            (lc.VECTOR_REVERSED, made(lc.VECTOR_REVERSED)),
            (lc.ROUNDED_EARLY, made(lc.ROUNDED_EARLY)),
        ]
        if lc.frac_dot(sc.normal, sc.normal) != 1:
            both = made(lc.LIGHT_NOT_NORMALIZED, lc.NORMAL_NOT_NORMALIZED)
            out.append((lc.NOTHING_NORMALIZED, both))
        return out

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        return [*super().null_answers(params), *lc.copied_inputs(lc.scene_of(params))]

    def _cands(self, params: Mapping[str, Any]) -> list[tuple[str, lc.FVec]]:
        sc = lc.scene_of(params)
        asked = sc.asked_lights

        def made(*mistakes: str) -> tuple[float, float, float]:
            return lc.summed(lc.mistaken_terms(sc, mistakes).diffuse, asked)

        cands: list[tuple[str, tuple[float, float, float]]] = [
            (lc.LIGHT_NOT_NORMALIZED, made(lc.LIGHT_NOT_NORMALIZED)),
            (lc.NORMAL_NOT_NORMALIZED, made(lc.NORMAL_NOT_NORMALIZED)),
        ]
        if sc.observer is not None:
            cands.append((lc.OBSERVER_IN_DIFFUSE, made(lc.OBSERVER_IN_DIFFUSE)))
        cands += [
            (lc.COLOR_NOT_COMPONENTWISE, made(lc.COLOR_NOT_COMPONENTWISE)),
            # reversed L, not clamped (clamped it gives 0 for a light in front: no answer
            # at all, which the null answers cover)
            (lc.VECTOR_REVERSED, made(lc.VECTOR_REVERSED, lc.NO_CLAMP)),
            (lc.NO_CLAMP, made(lc.NO_CLAMP)),
            (lc.LIGHT_COLOR_IGNORED, made(lc.LIGHT_COLOR_IGNORED)),
            (lc.REFLECTANCE_FORGOTTEN, made(lc.REFLECTANCE_FORGOTTEN)),
            (lc.POSITION_AS_DIRECTION, made(lc.POSITION_AS_DIRECTION)),
            (lc.ROUNDED_EARLY, made(lc.ROUNDED_EARLY)),
            (lc.CLAMPED_TO_ONE, lc.clamped_to_one(made())),
        ]
        terms = lc.mistaken_terms(sc, ()).diffuse
        if sc.light == 0:
            cands.append((lc.ONLY_FIRST_LIGHT, terms[0]))
        elif len(sc.lights) > 1:
            cands.append((lc.ALL_LIGHTS_SUMMED, lc.summed(terms, range(len(terms)))))
            cands += [(lc.WRONG_LIGHT, t) for k, t in enumerate(terms) if k != sc.light - 1]
        return cands

    def steps(
        self, params: Mapping[str, Any], given: Given | None = None
    ) -> tuple[kb.TutorStep, ...]:
        """N (when n is not of length 1), then per asked light L_j, N·L_j and the diffuse
        term; with ``light = "all"`` the sum over the lights last."""
        return lc.steps_of(self, params, given, diffuse=True, specular=False, ambient=False)

    def idea(self, params: Mapping[str, Any], lang: str) -> str:
        sc = lc.scene_of(params)
        summed_de = ", summiert über alle Lichtquellen" if sc.light == 0 else ""
        summed_en = ", summed over all lights" if sc.light == 0 else ""
        return tr(
            lang,
            de="Gebraucht werden die Richtung zur Lichtquelle L, ihr Kosinus mit der Normalen "
            f"N·L (nur wenn positiv), r_d und die Lichtfarbe L_d{summed_de}; der Beobachter "
            "spielt für den diffusen Anteil keine Rolle.",
            en="What matters is the direction to the light L, its cosine with the normal N·L "
            f"(only where positive), r_d and the light's colour L_d{summed_en}; the observer "
            "plays no part in the diffuse term.",
        )

    def statement(self, params: Mapping[str, Any], lang: str) -> Statement:
        sc = lc.scene_of(params)
        exp = self.key(params)
        j = sc.light
        many = len(sc.lights) > 1
        rd = lc.point_text(sc.r_d, lang)
        light_de = f"Lichtquelle {j}" if many else "der Lichtquelle"
        light_en = f"light source {j}" if many else "the light source"
        if j == 0:
            light_de = "allen Lichtquellen zusammen (summiert)"
            light_en = "all the light sources together (summed)"
        obs_de = (
            f" Der Beobachter befindet sich bei {lc.point_text(sc.observer, lang)}."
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
            f"({'Positionen und Farben' if many else 'Position und Farbe'} siehe Tabelle).{obs_de} "
            f"Der diffuse Reflexionsgrad ist r_d = {rd}.\n"
            f"Berechnen Sie die Leuchtdichte (als Farbe), die von {light_de} diffus zum "
            "Beobachter reflektiert wird. (Nur der diffuse Anteil des Phong-Modells.)",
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
        steps: list[Step] = [lc.normal_step(sc, ex, lang)]
        note = tr(
            lang,
            de="Der Beobachter wird für den diffusen Anteil nicht gebraucht: diffuse "
            "Reflexion ist in alle Richtungen gleich hell. " + lc.luminance_note(lang),
            en="The observer is not needed for the diffuse term: diffuse reflection "
            "is equally bright in every direction. " + lc.luminance_note(lang),
        )
        asked = [j + 1 for j in sc.asked_lights]
        for j in asked:
            lt = ex.lights[j - 1]
            light = sc.lights[j - 1]
            steps += lc.light_steps(sc, ex, j, lang, with_specular=False)
            tag = f"_{j}" if len(sc.lights) > 1 else ""
            clamp = sp.Max(lt.n_dot_l, 0)
            behind_note = ""
            if lt.n_dot_l.is_negative:
                behind_note = tr(
                    lang,
                    de=f"N·L{tag} < 0: Lichtquelle {j} liegt hinter der Fläche und trägt 0 bei "
                    "(„sonst 0“).",
                    en=f"N·L{tag} < 0: light {j} is behind the surface and contributes 0.",
                )
            steps.append(
                lc.channel_step(
                    tr(lang, de="Diffuser Anteil, je Farbkanal", en="Diffuse term, per channel")
                    if len(asked) == 1
                    else tr(
                        lang,
                        de=f"Diffuser Anteil von Lichtquelle {j}",
                        en=f"Diffuse term of light {j}",
                    ),
                    f"L_diff{tag.replace('_', ',')} = r_d ⊙ L_d{tag.replace('_', ',')} · "
                    f"max(N·L{tag}, 0)",
                    rf"L_{{diff{tag.replace('_', ',')}}} = r_d \odot "
                    rf"L_{{d{tag.replace('_', ',')}}} \cdot \max(N \cdot L{tag}, 0)",
                    f"{lc.point_text(sc.r_d, lang)} ⊙ {lc.point_text(light.color, lang)} · "
                    f"{lc.sym_text(clamp)}",
                    lt.diffuse,
                    lang,
                    note=behind_note or (note if len(asked) == 1 else ""),
                )
            )
        if len(asked) == 1:
            total = list(ex.lights[asked[0] - 1].diffuse)
        else:
            total = [
                lc.exact_sum(sc, [ex.lights[j - 1].diffuse[c] for j in asked]) for c in range(3)
            ]
            steps.append(
                lc.channel_step(
                    tr(lang, de="Summe über die Lichtquellen", en="Sum over the lights"),
                    "L_diff = Σ_j L_diff,j",
                    r"L_{diff} = \sum_j L_{diff,j}",
                    " + ".join(lc.sym_dec_vec(ex.lights[j - 1].diffuse, lang) for j in asked),
                    total,
                    lang,
                    note=note,
                )
            )
        return Solution(
            steps=tuple(steps),
            answer_exact=lc.sym_vec_text(total, lang),
            answer_decimal=lc.final_decimal(exp, lang),
            answer_tex=lc.sym_vec_tex(total),
        )


KIND = DiffuseKind(
    name="diffuse",
    title_de="Diffuse Reflexion einer Lichtquelle",
    title_en="Diffuse reflection of one light",
    messages={code: lc.MESSAGES[code] for code in (*CODES, *MORE_CODES)},
)
