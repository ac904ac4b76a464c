"""Exercise kind ``specular``: the specular (highlight) term of light source j.

docs/conventions.md §1 (the slides' Phong model): Phong L_spec = r_s ⊙ L_s,j · (R·E)^m with
R = 2(N·L)N − L, for R·E > 0; Blinn-Phong L_spec = r_s ⊙ L_s,j · (N·H)^m with
H = normalize(L + E), for N·H > 0. A light behind the surface (N·L ≤ 0) gives no highlight
under the default convention ``backface = "opengl"`` (OpenGL 2.1 §2.14.1); ``"slides"`` asks
only the cosine condition. Generated exercises avoid scenes where the two differ.

Sheet fields::

    point = [0, 0, 0]
    normal = [0, 0, 1]
    observer = [-3, 0, 4]
    reflectance = { specular = [0.5, 0.5, 0.5] }
    lights = [{ position = [3, 0, 4], color = [1, 1, 1] }]   # optional specular = [...]
    shininess = 4
    model = "phong"            # optional: "phong" (default) or "blinn-phong"
    backface = "opengl"        # optional: "opengl" (default) or "slides"
    light = 1                  # optional: which light j (1-based)
    tolerance = { places = 3 } # optional (default: 3 places)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from cgtutor.kinds import base as kb
from cgtutor.kinds.base import Expected, Given, Misconception, Solution, Statement, Step, tr
from cgtutor.kinds.lighting import _common as lc
from cgtutor.math.lighting import Backface, SpecularModel
from cgtutor.records import replace

if TYPE_CHECKING:  # annotations only: `check` never draws a variant
    import random

FIELDS = lc.SceneFields(
    reflectance=("specular",),
    observer_required=True,
    specular=True,
    ambient_light=False,
    asks_light=True,
)

#: Shininess exponents of generated exercises (small ones more often: hand computation).
SHININESS = (1, 2, 2, 3, 3, 4, 4, 5, 6, 8, 10)
#: The smallest largest channel of a generated answer (a visible highlight).
MIN_ANSWER = 0.05
#: Every generated variant carries these misconceptions (plus the model swap).
CORE_CODES = frozenset({lc.NO_EXPONENT, lc.LIGHT_NOT_NORMALIZED})

CODES = (
    lc.BLINN_FOR_PHONG,
    lc.PHONG_FOR_BLINN,
    lc.REFLECT_PLUS,
    lc.NO_HIGHLIGHT,
    lc.HALFWAY_NOT_NORMALIZED,
    lc.NO_EXPONENT,
    lc.LIGHT_NOT_NORMALIZED,
    lc.NORMAL_NOT_NORMALIZED,
    lc.LIGHT_COLOR_IGNORED,
    lc.REFLECTANCE_FORGOTTEN,
    lc.POSITION_AS_DIRECTION,
    lc.EYE_POSITION_AS_DIRECTION,
    lc.ROUNDED_EARLY,
    lc.CLAMPED_TO_ONE,
)
#: Mistakes named only at a step of the solution (``practice --steps``), not in the answer.
STEP_CODES = (
    lc.VECTOR_REVERSED,
    lc.GLSL_REFLECT_SIGN,
    lc.COLOR_NOT_COMPONENTWISE,
    lc.ALL_LIGHTS_SUMMED,
    lc.WRONG_LIGHT,
)
#: Named beyond the generators' separated mistakes (issue 21): they may coincide with others.
MORE_CODES = (
    lc.EYE_NOT_NORMALIZED,
    lc.EYE_REVERSED,
    lc.EXPONENT_ON_COLOR,
    lc.EXPONENT_AS_FACTOR,
    lc.SPECULAR_COLOR_FROM_DIFFUSE,
    lc.DIFFUSE_COSINE_IN_SPECULAR,
)


def swap_code(model: SpecularModel) -> str:
    return lc.BLINN_FOR_PHONG if model is SpecularModel.PHONG else lc.PHONG_FOR_BLINN


def _draw(rng: random.Random, blinn: bool) -> dict[str, Any] | None:
    x = (rng.randint(0, 3), rng.randint(0, 3), rng.randint(0, 3))
    n = rng.choice(lc.UNIT_LENGTH_NORMALS)
    # N, L and E of integer lengths: the exact answer stays a short fraction
    d = lc.nice_offset_on_side(rng, n, 1)  # no highlight from behind (conventions agree)
    if d is None:
        return None
    e: list[Any] = list(lc.blinn_observer(rng, d) if blinn else lc.nice_offset(rng))
    if lc.frac_dot(n, e) <= 0:
        return None
    color = rng.choice(lc.COLORS)
    specular = rng.choice([c for c in lc.COLORS if c != color])  # L_s ≠ L_d
    p: dict[str, Any] = {
        "point": lc.json_int(x),
        "normal": lc.json_int(n),
        "observer": lc.json_int([a + b for a, b in zip(x, e, strict=True)]),
        "lights": [
            {
                "position": lc.json_int([a + b for a, b in zip(x, d, strict=True)]),
                "color": lc.json_rgb(color),
                "specular": lc.json_rgb(specular),
            }
        ],
        "reflectance": {"specular": lc.json_rgb(lc.coloured_rgb(rng))},
        "shininess": rng.choice(SHININESS),
    }
    if blinn:
        p["model"] = str(SpecularModel.BLINN)
    return p


class SpecularKind(lc.SceneKind):
    FIELDS = FIELDS

    def generate(self, rng: random.Random) -> dict[str, Any]:
        def accept(p: dict[str, Any]) -> bool:
            sc = lc.scene_of(p)
            if any(lc.conventions_differ(sc)) or lc.cosine_is_one(sc):
                return False
            if not lc.exact_short(lc.rational_answer(sc, specular=True, ambient=False)):
                return False
            exp = self.compute_key(p)  # the key alone: most drawn scenes are refused
            if max(exp.values) < MIN_ANSWER:
                return False
            wrong = self._mistakes(p)
            codes = {m.code for m in wrong}
            return CORE_CODES | {swap_code(sc.model)} <= codes and lc.well_separated(
                exp, wrong, self.null_answers(p)
            )

        blinn = rng.randint(0, 2) == 0  # one in three exercises is Blinn-Phong
        return lc.generate_until(rng, lambda r: _draw(r, blinn), accept, "specular")

    def _key(self, params: Mapping[str, Any]) -> Expected:
        sc = lc.scene_of(params)
        return lc.expected_rgb(lc.key_terms(sc).specular[sc.light - 1], sc.tolerance)

    def _more(self, params: Mapping[str, Any]) -> list[tuple[str, lc.FVec]]:
        """Mistakes named although their answer may equal another's or a null answer's (then
        the feedback says that several mistakes give it): E not normalised (equal to "L not
        normalised" where |l − x| = |e − x|), E or L reversed (no highlight, or another one
        under Blinn-Phong), GLSL's reflect(L, N), the exponent on the colour or as a factor,
        the diffuse colour or cosine in the highlight, the early rounding near the key."""
        sc = lc.scene_of(params)
        j = sc.light - 1

        def made(*mistakes: str, scene: lc.Scene = sc) -> lc.FVec:
            return lc.mistaken_terms(scene, mistakes).specular[j]

        # a student who turns L around does not apply the back-face rule to it
        turned = replace(sc, backface=Backface.SLIDES)
        out = [
            (lc.EYE_NOT_NORMALIZED, made(lc.EYE_NOT_NORMALIZED)),
            (lc.EYE_REVERSED, made(lc.EYE_REVERSED)),
            (lc.VECTOR_REVERSED, made(lc.VECTOR_REVERSED, scene=turned)),
            (lc.EXPONENT_ON_COLOR, made(lc.EXPONENT_ON_COLOR)),
            (lc.EXPONENT_AS_FACTOR, made(lc.EXPONENT_AS_FACTOR)),
            (lc.SPECULAR_COLOR_FROM_DIFFUSE, made(lc.SPECULAR_COLOR_FROM_DIFFUSE)),
            (lc.DIFFUSE_COSINE_IN_SPECULAR, made(lc.DIFFUSE_COSINE_IN_SPECULAR)),
            (lc.ROUNDED_EARLY, made(lc.ROUNDED_EARLY)),
        ]
        if sc.model is SpecularModel.PHONG:
            out.append((lc.GLSL_REFLECT_SIGN, made(lc.GLSL_REFLECT_SIGN)))
        return out

    def _cands(self, params: Mapping[str, Any]) -> list[tuple[str, lc.FVec]]:
        sc = lc.scene_of(params)
        j = sc.light - 1

        def made(*mistakes: str) -> tuple[float, float, float]:
            return lc.mistaken_terms(sc, mistakes).specular[j]

        swap = swap_code(sc.model)
        cands = [(swap, made(swap))]
        if sc.model is SpecularModel.PHONG:
            cands.append((lc.REFLECT_PLUS, made(lc.REFLECT_PLUS)))
        else:
            cands.append((lc.HALFWAY_NOT_NORMALIZED, made(lc.HALFWAY_NOT_NORMALIZED)))
        cands += [
            (lc.NO_EXPONENT, made(lc.NO_EXPONENT)),
            (lc.LIGHT_NOT_NORMALIZED, made(lc.LIGHT_NOT_NORMALIZED)),
            (lc.NORMAL_NOT_NORMALIZED, made(lc.NORMAL_NOT_NORMALIZED)),
            (lc.LIGHT_COLOR_IGNORED, made(lc.LIGHT_COLOR_IGNORED)),
            (lc.REFLECTANCE_FORGOTTEN, made(lc.REFLECTANCE_FORGOTTEN)),
            (lc.POSITION_AS_DIRECTION, made(lc.POSITION_AS_DIRECTION)),
            (lc.EYE_POSITION_AS_DIRECTION, made(lc.EYE_POSITION_AS_DIRECTION)),
            (lc.ROUNDED_EARLY, made(lc.ROUNDED_EARLY)),
            (lc.CLAMPED_TO_ONE, lc.clamped_to_one(made())),
        ]
        return cands

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        # All zeros is "no highlight": what a reflected vector of the wrong sign gives too
        zero = Misconception(lc.NO_HIGHLIGHT, (0.0, 0.0, 0.0))
        return [zero, *lc.copied_inputs(lc.scene_of(params))]

    def steps(
        self, params: Mapping[str, Any], given: Given | None = None
    ) -> tuple[kb.TutorStep, ...]:
        """N (when n is not of length 1), E, L_j, N·L_j, R_j (Phong) or H_j (Blinn-Phong),
        the specular cosine, and the specular term (the answer)."""
        return lc.steps_of(self, params, given, diffuse=False, specular=True, ambient=False)

    def idea(self, params: Mapping[str, Any], lang: str) -> str:
        sc = lc.scene_of(params)
        if sc.model is SpecularModel.PHONG:
            return tr(
                lang,
                de="Benötigt werden die Richtungen zur Lichtquelle L und zum Beobachter E, die "
                "ideal reflektierte Lichtrichtung R = 2(N·L)N − L, der Kosinus R·E, potenziert "
                "mit dem Glanzexponenten m, sowie r_s und die spekulare Lichtfarbe L_s; N·L "
                "entscheidet, ob das Licht "
                "die Fläche überhaupt von vorn trifft.",
                en="What matters is the directions to the light L and to the observer E, the "
                "reflected vector R = 2(N·L)N − L, its cosine R·E with the shininess m, and r_s "
                "and the light's specular colour L_s; N·L decides whether the light reaches "
                "the front of the surface at all.",
            )
        return tr(
            lang,
            de="Benötigt werden die Richtungen zur Lichtquelle L und zum Beobachter E, die "
            "Halbrichtung H = (L + E)/|L + E|, der Kosinus N·H, potenziert mit dem "
            "Glanzexponenten m, sowie "
            "r_s und die spekulare Lichtfarbe L_s; N·L entscheidet, ob das Licht die Fläche "
            "überhaupt von vorn trifft.",
            en="What matters is the directions to the light L and to the observer E, the half "
            "vector H = (L + E)/|L + E|, its cosine N·H with the shininess m, and r_s and the "
            "light's specular colour L_s; N·L decides whether the light reaches the front of "
            "the surface at all.",
        )

    def statement(self, params: Mapping[str, Any], lang: str) -> Statement:
        sc = lc.scene_of(params)
        exp = self.key(params)
        j = sc.light
        many = len(sc.lights) > 1
        assert sc.observer is not None
        rs = lc.point_text(sc.r_s, lang)
        m = lc.num(sc.shininess, lang)
        light_de = f"der Lichtquelle {j}" if many else "der Lichtquelle"
        light_en = f"light source {j}" if many else "the light source"
        text = tr(
            lang,
            de=f"Ein Flächenpunkt x = {lc.point_text(sc.point, lang)} mit der Normalen "
            f"n = {lc.point_text(sc.normal, lang)} wird von "
            f"{'Punktlichtquellen' if many else 'einer Punktlichtquelle'} beleuchtet "
            f"({'Positionen und Farben' if many else 'Position und Farbe'} siehe Tabelle); der "
            f"Beobachter befindet sich bei {lc.point_text(sc.observer, lang)}. Der spekulare "
            "Reflexionsgrad ist "
            f"r_s = {rs}, der Glanzexponent m = {m}.\n"
            f"Berechnen Sie den spekularen Anteil (Glanzlicht) {light_de} nach "
            f"{lc.model_name(sc.model, lang)}.",
            en=f"A surface point x = {lc.point_text(sc.point, lang)} with normal "
            f"n = {lc.point_text(sc.normal, lang)} is lit by "
            f"{'point lights' if many else 'a point light'} (positions and colours in the "
            f"table); the observer is at {lc.point_text(sc.observer, lang)}. The specular "
            f"reflectance is r_s = {rs}, the shininess m = {m}.\n"
            f"Compute the specular term (highlight) of {light_en} by "
            f"{lc.model_name(sc.model, lang)}.",
        )
        if lc.conventions_differ(sc)[j - 1]:
            text += " " + lc.convention_sentence(sc, lang)
        rows = [
            (tr(lang, de="r_s (spekular)", en="r_s (specular)"), rs),
            (tr(lang, de="Glanzexponent m", en="shininess m"), m),
        ]
        fig = lc.scene_table(sc, lang, rows=rows)
        return Statement(text=text, figures=(fig,), answer_format=lc.answer_format(exp, lang))

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        sc = lc.scene_of(params)
        exp = self.expected(params)
        ex = lc.exact_scene(sc, with_specular=True)
        j = sc.light
        lt = ex.lights[j - 1]
        light = sc.lights[j - 1]
        tag = f"_{j}" if len(sc.lights) > 1 else ""
        steps: list[Step] = [lc.normal_step(sc, ex, lang)]
        steps += lc.observer_steps(sc, ex, lang)
        steps += lc.light_steps(sc, ex, j, lang, with_specular=True)
        cos = f"R{tag}·E" if sc.model is SpecularModel.PHONG else f"N·H{tag}"
        cos_tex = rf"R{tag} \cdot E" if sc.model is SpecularModel.PHONG else rf"N \cdot H{tag}"
        sub = tag.replace("_", ",")  # L_s,1 as in L_d,j
        conventions: tuple[str, ...] = ()
        note = lc.luminance_note(lang)
        if lc.conventions_differ(sc)[j - 1]:
            conv = lc.backface_note(sc, j, lang)
            conventions = (conv,)
            note = conv + " " + note
        steps.append(
            lc.channel_step(
                tr(lang, de="Spekularer Anteil, je Farbkanal", en="Specular term, per channel"),
                f"L_spec = r_s ⊙ L_s{sub} · max({cos}, 0)^m",
                rf"L_{{spec}} = r_s \odot L_{{s{sub}}} \cdot \max({cos_tex}, 0)^m",
                f"{lc.point_text(sc.r_s, lang)} ⊙ {lc.point_text(light.L_s, lang)} · "
                f"{lc.paren(lc.sym_text(lt.spec))}",
                lt.specular,
                lang,
                note=note,
            )
        )
        return Solution(
            steps=tuple(steps),
            answer_exact=lc.sym_vec_text(lt.specular, lang),
            answer_decimal=lc.final_decimal(exp, lang),
            answer_tex=lc.sym_vec_tex(lt.specular),
            conventions=conventions,
        )


KIND = SpecularKind(
    name="specular",
    title_de="Spekulare Reflexion (Glanzlicht)",
    title_en="Specular reflection (highlight)",
    messages={code: lc.MESSAGES[code] for code in (*CODES, *STEP_CODES, *MORE_CODES)},
)
