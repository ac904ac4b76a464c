"""Exercise kind ``phong``: the full Phong model with ambient light and n coloured lights.

docs/conventions.md §1: L_Phong = r_a ⊙ L_a + Σ_j (r_d ⊙ L_d,j · max(N·L_j, 0) + r_s ⊙ L_s,j ·
spec_j) with spec_j = (R_j·E)^m (Phong, R_j·E > 0) or (N·H_j)^m (Blinn-Phong, N·H_j > 0), and no
highlight from a light behind the surface under ``backface = "opengl"`` (the default).

Sheet fields::

    point = [0, 0, 0]
    normal = [0, 0, 1]
    observer = [-3, 0, 4]
    ambient_light = [0.2, 0.2, 0.2]
    reflectance = { ambient = [0.5, 0.5, 0.5], diffuse = [0.5, 0.5, 0.5],
                    specular = [0.5, 0.5, 0.5] }      # (one line in TOML)
    lights = [{ position = [3, 0, 4], color = [1, 0, 0] },
              { position = [0, 0, 2], color = [0, 1, 0] }]   # (one line in TOML)
    shininess = 2
    model = "phong"            # optional: "phong" (default) or "blinn-phong"
    backface = "opengl"        # optional: "opengl" (default) or "slides"
    tolerance = { places = 3 } # optional (default: 3 places)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.kinds import base as kb
from cgtutor.kinds.base import Expected, Given, Misconception, Solution, Statement, Step, tr
from cgtutor.kinds.lighting import _common as lc
from cgtutor.math.lighting import SpecularModel

if TYPE_CHECKING:  # annotations only: `check` never draws a variant
    import random

FIELDS = lc.SceneFields(
    reflectance=("ambient", "diffuse", "specular"),
    observer_required=True,
    specular=True,
    ambient_light=True,
    asks_light=False,
)

#: Shininess exponents of generated exercises.
SHININESS = (1, 2, 2, 3, 3, 4, 4, 5, 8, 10)
#: Ambient lights of generated exercises.
AMBIENT_LIGHTS = tuple(
    lc._vec3([Fraction(c) for c in v])
    for v in (
        ("0.1", "0.1", "0.1"), ("0.2", "0.2", "0.2"), ("0.3", "0.3", "0.3"), ("0.2", "0.2", "0.4"),
    )
)  # fmt: skip
#: Every generated variant carries these misconceptions.
CORE_CODES = frozenset({lc.MISSING_AMBIENT, lc.MISSING_SPECULAR, lc.COLOR_NOT_COMPONENTWISE})
#: One in this many generated variants has a light behind the surface (the slides' "sonst 0").
BEHIND_ONE_IN = 2

CODES = (
    lc.AMBIENT_PER_LIGHT,
    lc.MISSING_AMBIENT,
    lc.MISSING_SPECULAR,
    lc.ONLY_FIRST_LIGHT,
    lc.COLOR_NOT_COMPONENTWISE,
    lc.LIGHT_NOT_NORMALIZED,
    lc.NO_CLAMP,
    lc.LIGHT_COLOR_IGNORED,
    lc.POSITION_AS_DIRECTION,
    lc.EYE_POSITION_AS_DIRECTION,
    lc.ROUNDED_EARLY,
    lc.CLAMPED_TO_ONE,
    lc.AMBIENT_ONLY,
)
#: Mistakes named only at a step of the solution (``practice --steps``), not in the answer.
STEP_CODES = (
    lc.NORMAL_NOT_NORMALIZED,
    lc.VECTOR_REVERSED,
    lc.REFLECTANCE_FORGOTTEN,
    lc.OBSERVER_IN_DIFFUSE,
    lc.REFLECT_PLUS,
    lc.GLSL_REFLECT_SIGN,
    lc.BLINN_FOR_PHONG,
    lc.PHONG_FOR_BLINN,
    lc.HALFWAY_NOT_NORMALIZED,
    lc.NO_EXPONENT,
)
#: Numbers up to twelve are written out in German running text (dative: "von einer …").
_DE_NUMBERS = ("null", "einer", "zwei", "drei", "vier", "fünf", "sechs", "sieben", "acht", "neun",
               "zehn", "elf", "zwölf")  # fmt: skip
#: Named beyond the generators' separated mistakes (issue 21): they may coincide with others.
MORE_CODES = (
    lc.MISSING_DIFFUSE,
    lc.EYE_NOT_NORMALIZED,
    lc.SPECULAR_COLOR_FROM_DIFFUSE,
    lc.AMBIENT_WITH_DIFFUSE_REFLECTANCE,
)


def _on_side(
    rng: random.Random, n: Sequence[int], side: int, e: Sequence[int]
) -> tuple[int, int, int] | None:
    for _ in range(30):
        d = lc.blinn_observer(rng, e)
        if lc.frac_dot(n, d) * side > 0:
            return d
    return None


def _draw(rng: random.Random, blinn: bool) -> dict[str, Any] | None:
    x = (rng.randint(0, 3), rng.randint(0, 3), rng.randint(0, 3))
    n = rng.choice(lc.UNIT_LENGTH_NORMALS)
    count = rng.choice((2, 2, 3))  # "several lights": at least two
    sides = [1] * count  # the first light makes the highlight
    if rng.randint(1, BEHIND_ONE_IN) == 1:
        sides[rng.randrange(1, count)] = -1
    first = lc.nice_offset_on_side(rng, n, 1)
    if first is None:
        return None
    e: list[Any] = list(lc.blinn_observer(rng, first) if blinn else lc.nice_offset(rng))
    if lc.frac_dot(n, e) <= 0:
        return None
    offsets = [first]
    for side in sides[1:]:
        # Blinn-Phong: each light the mirror image of E about a nice half vector, so every
        # H_j is rational too
        d = _on_side(rng, n, side, e) if blinn else lc.nice_offset_on_side(rng, n, side)
        if d is None:
            return None
        offsets.append(d)
    r_d = lc.one_decimal_rgb(rng)
    r_a = r_d if rng.randint(0, 1) else lc.one_decimal_rgb(rng)
    lights = []
    for d in offsets:
        color = rng.choice(lc.COLORS)
        lights.append(
            {
                "position": lc.json_int([a + b for a, b in zip(x, d, strict=True)]),
                "color": lc.json_rgb(color),
                "specular": lc.json_rgb(rng.choice([c for c in lc.COLORS if c != color])),
            }
        )
    p: dict[str, Any] = {
        "point": lc.json_int(x),
        "normal": lc.json_int(n),
        "observer": lc.json_int([a + b for a, b in zip(x, e, strict=True)]),
        "ambient_light": lc.json_rgb(rng.choice(AMBIENT_LIGHTS)),
        "reflectance": {
            "ambient": lc.json_rgb(r_a),
            "diffuse": lc.json_rgb(r_d),
            "specular": lc.json_rgb(lc.coloured_rgb(rng)),
        },
        "lights": lights,
        "shininess": rng.choice(SHININESS),
    }
    if blinn:
        p["model"] = str(SpecularModel.BLINN)
    return p


class PhongKind(lc.SceneKind):
    FIELDS = FIELDS

    def generate(self, rng: random.Random) -> dict[str, Any]:
        def accept(p: dict[str, Any]) -> bool:
            sc = lc.scene_of(p)
            if any(lc.conventions_differ(sc)) or lc.cosine_is_one(sc):
                return False
            every = range(len(sc.lights))
            if not lc.exact_short(
                lc.rational_answer(sc, specular=True, ambient=True, lights=every)
            ):
                return False
            exp = self.compute_key(p)  # the key alone: most drawn scenes are refused
            wrong = self._mistakes(p)
            codes = {m.code for m in wrong}
            if any(lc.behind(sc)) and lc.NO_CLAMP not in codes:
                return False
            return CORE_CODES <= codes and lc.well_separated(exp, wrong, self.null_answers(p))

        blinn = rng.randint(0, 3) == 0  # one in four exercises is Blinn-Phong
        return lc.generate_until(rng, lambda r: _draw(r, blinn), accept, "phong")

    def _key(self, params: Mapping[str, Any]) -> Expected:
        sc = lc.scene_of(params)
        return lc.expected_rgb(lc.total(lc.key_terms(sc)), sc.tolerance)

    def _more(self, params: Mapping[str, Any]) -> list[tuple[str, lc.FVec]]:
        """Mistakes named although their answer may equal another's (then the feedback says
        that several mistakes give it): the diffuse term left out, Phong and Blinn-Phong
        swapped, E not normalised (equal to "L not normalised" where the lengths agree),
        R = 2(N·L)N + L, the exponent forgotten, H not normalised, L_d for L_s, r_d for r_a."""
        sc = lc.scene_of(params)
        t = lc.mistaken_terms(sc)

        def made(mistake: str) -> lc.FVec:
            return lc.total(lc.mistaken_terms(sc, [mistake]))

        zero = (0.0, 0.0, 0.0)
        no_diffuse = lc.Terms(t.ambient, (zero,) * len(sc.lights), t.specular)
        swap = lc.BLINN_FOR_PHONG if sc.model is SpecularModel.PHONG else lc.PHONG_FOR_BLINN
        out: list[tuple[str, lc.FVec]] = [
            (lc.MISSING_DIFFUSE, lc.total(no_diffuse)),
            (swap, made(swap)),
            (lc.EYE_NOT_NORMALIZED, made(lc.EYE_NOT_NORMALIZED)),
            (lc.NO_EXPONENT, made(lc.NO_EXPONENT)),
            (lc.SPECULAR_COLOR_FROM_DIFFUSE, made(lc.SPECULAR_COLOR_FROM_DIFFUSE)),
            (lc.AMBIENT_WITH_DIFFUSE_REFLECTANCE, made(lc.AMBIENT_WITH_DIFFUSE_REFLECTANCE)),
        ]
        if sc.model is SpecularModel.PHONG:
            out.append((lc.REFLECT_PLUS, made(lc.REFLECT_PLUS)))
        else:
            out.append((lc.HALFWAY_NOT_NORMALIZED, made(lc.HALFWAY_NOT_NORMALIZED)))
        return out

    def _cands(self, params: Mapping[str, Any]) -> list[tuple[str, lc.FVec]]:
        sc = lc.scene_of(params)
        t = lc.mistaken_terms(sc)

        def made(mistake: str) -> lc.FVec:
            return lc.total(lc.mistaken_terms(sc, [mistake]))

        n = len(sc.lights)
        zero = (0.0, 0.0, 0.0)
        no_amb = lc.Terms(zero, t.diffuse, t.specular)
        no_spec = lc.Terms(t.ambient, t.diffuse, (zero,) * n)
        per_light = tuple(a * n for a in t.ambient)
        cands = [
            (lc.AMBIENT_PER_LIGHT, lc.total(lc.Terms((per_light[0], per_light[1], per_light[2]),
                                                     t.diffuse, t.specular))),
            (lc.MISSING_AMBIENT, lc.total(no_amb)),
            (lc.MISSING_SPECULAR, lc.total(no_spec)),
            (lc.ONLY_FIRST_LIGHT, lc.total(t, [0])),
            (lc.COLOR_NOT_COMPONENTWISE, made(lc.COLOR_NOT_COMPONENTWISE)),
            (lc.LIGHT_NOT_NORMALIZED, made(lc.LIGHT_NOT_NORMALIZED)),
            (lc.NO_CLAMP, made(lc.NO_CLAMP)),
            (lc.LIGHT_COLOR_IGNORED, made(lc.LIGHT_COLOR_IGNORED)),
            (lc.POSITION_AS_DIRECTION, made(lc.POSITION_AS_DIRECTION)),
            (lc.EYE_POSITION_AS_DIRECTION, made(lc.EYE_POSITION_AS_DIRECTION)),
            (lc.ROUNDED_EARLY, made(lc.ROUNDED_EARLY)),
            (lc.CLAMPED_TO_ONE, lc.clamped_to_one(lc.total(t))),
        ]  # fmt: skip
        return cands

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        sc = lc.scene_of(params)
        ambient = Misconception(lc.AMBIENT_ONLY, lc.mistaken_terms(sc).ambient)
        return [*super().null_answers(params), *lc.copied_inputs(sc), ambient]

    def steps(
        self, params: Mapping[str, Any], given: Given | None = None
    ) -> tuple[kb.TutorStep, ...]:
        """N (when n is not of length 1), E, then per light L_j, N·L_j, the diffuse term,
        R_j or H_j, the specular cosine and term; the ambient term and the sum last."""
        return lc.steps_of(self, params, given, diffuse=True, specular=True, ambient=True)

    def idea(self, params: Mapping[str, Any], lang: str) -> str:
        sc = lc.scene_of(params)
        if sc.model is SpecularModel.PHONG:
            cos_de = "R_j·E mit R_j = 2(N·L_j)N − L_j"
            cos_en = "R_j·E with R_j = 2(N·L_j)N − L_j"
        else:
            cos_de = "N·H_j mit H_j = (L_j + E)/|L_j + E|"
            cos_en = "N·H_j with H_j = (L_j + E)/|L_j + E|"
        return tr(
            lang,
            de="Benötigt werden der ambiente Anteil r_a ⊙ L_a (genau einmal) und für jede "
            "Lichtquelle j die Richtung L_j, der Kosinus N·L_j für den diffusen Anteil mit r_d "
            f"und L_d,j sowie der Kosinus des Glanzwinkels {cos_de}, mit m potenziert, mit r_s und "
            "L_s,j; alle Anteile werden summiert.",
            en="What matters is the ambient term r_a ⊙ L_a (exactly once) and, for every light "
            "j, the direction L_j, the cosine N·L_j for the diffuse term with r_d and L_d,j, "
            f"and the specular cosine {cos_en}, raised to m, with r_s and L_s,j; all the "
            "terms are summed.",
        )

    def statement(self, params: Mapping[str, Any], lang: str) -> Statement:
        sc = lc.scene_of(params)
        exp = self.key(params)
        assert sc.observer is not None
        n = len(sc.lights)
        m = lc.num(sc.shininess, lang)
        text = tr(
            lang,
            de=f"Ein Flächenpunkt x = {lc.point_text(sc.point, lang)} mit der Normalen "
            f"n = {lc.point_text(sc.normal, lang)} wird von "
            f"{_DE_NUMBERS[n] if n < len(_DE_NUMBERS) else n} farbigen "
            f"Punktlichtquelle{'n' if n > 1 else ''} und ambientem Licht "
            f"L_a = {lc.point_text(sc.ambient_light, lang)} beleuchtet; der Beobachter befindet "
            f"sich bei {lc.point_text(sc.observer, lang)}. Reflexionsgrade, "
            "Positionen und Farben der Lichtquellen stehen in der Tabelle.\n"
            "Berechnen Sie die Farbe L_Phong im Punkt x nach dem Phong-Beleuchtungsmodell "
            "(ambienter + diffuser + spekularer Anteil, summiert über alle Lichtquellen); "
            f"Glanzlicht nach {lc.model_name(sc.model, lang)}, m = {m}.",
            en=f"A surface point x = {lc.point_text(sc.point, lang)} with normal "
            f"n = {lc.point_text(sc.normal, lang)} is lit by {n} coloured point "
            f"light{'s' if n > 1 else ''} and ambient light "
            f"L_a = {lc.point_text(sc.ambient_light, lang)}; the observer is at "
            f"{lc.point_text(sc.observer, lang)}. The reflectances, light positions and colours "
            "are in the table.\n"
            "Compute the colour L_Phong at x by the Phong illumination model (ambient + "
            "diffuse + specular, summed over all lights); highlight by "
            f"{lc.model_name(sc.model, lang)}, m = {m}.",
        )
        if any(lc.conventions_differ(sc)):
            text += " " + lc.convention_sentence(sc, lang)
        rows = [
            (tr(lang, de="ambientes Licht L_a", en="ambient light L_a"),
             lc.point_text(sc.ambient_light, lang)),
            (tr(lang, de="r_a (ambient)", en="r_a (ambient)"), lc.point_text(sc.r_a, lang)),
            (tr(lang, de="r_d (diffus)", en="r_d (diffuse)"), lc.point_text(sc.r_d, lang)),
            (tr(lang, de="r_s (spekular)", en="r_s (specular)"), lc.point_text(sc.r_s, lang)),
            (tr(lang, de="Glanzexponent m", en="shininess m"), m),
        ]  # fmt: skip
        fig = lc.scene_table(sc, lang, rows=rows)
        return Statement(text=text, figures=(fig,), answer_format=lc.answer_format(exp, lang))

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        import sympy as sp

        sc = lc.scene_of(params)
        exp = self.expected(params)
        ex = lc.exact_scene(sc, with_specular=True)
        n = len(sc.lights)
        steps: list[Step] = [lc.normal_step(sc, ex, lang)]
        steps += lc.observer_steps(sc, ex, lang)
        steps.append(
            lc.channel_step(
                tr(lang, de="Ambienter Anteil", en="Ambient term"),
                "L_amb = r_a ⊙ L_a",
                r"L_{amb} = r_a \odot L_a",
                f"{lc.point_text(sc.r_a, lang)} ⊙ {lc.point_text(sc.ambient_light, lang)}",
                ex.ambient,
                lang,
                note=tr(
                    lang,
                    de="Einmal, unabhängig von den Lichtquellen.",
                    en="Once, independent of the lights.",
                ),
            )  # fmt: skip
        )
        differ = lc.conventions_differ(sc)
        conventions: list[str] = []
        phong_model = sc.model is SpecularModel.PHONG
        for j in range(1, n + 1):
            lt = ex.lights[j - 1]
            light = sc.lights[j - 1]
            tag = f"_{j}" if n > 1 else ""
            sub = f",{j}" if n > 1 else ""  # L_diff,1 and L_d,1 as in the sum's L_diff,j
            cos = f"R{tag}·E" if phong_model else f"N·H{tag}"
            cos_tex = rf"R{tag} \cdot E" if phong_model else rf"N \cdot H{tag}"
            steps += lc.light_steps(sc, ex, j, lang, with_specular=True)
            steps.append(
                lc.channel_step(
                    tr(
                        lang,
                        de=f"Diffuser Anteil von Lichtquelle {j}",
                        en=f"Diffuse term of light {j}",
                    ),
                    f"L_diff{sub} = r_d ⊙ L_d{sub} · max(N·L{tag}, 0)",
                    rf"L_{{diff{sub}}} = r_d \odot L_{{d{sub}}} \cdot \max(N \cdot L{tag}, 0)",
                    f"{lc.point_text(sc.r_d, lang)} ⊙ {lc.point_text(light.color, lang)} · "
                    f"{lc.paren(lc.sym_text(sp.Max(lt.n_dot_l, 0)))}",
                    lt.diffuse,
                    lang,
                )
            )
            note = ""
            if differ[j - 1]:
                note = lc.backface_note(sc, j, lang)
                conventions.append(note)
            steps.append(
                lc.channel_step(
                    tr(
                        lang,
                        de=f"Spekularer Anteil von Lichtquelle {j}",
                        en=f"Specular term of light {j}",
                    ),
                    f"L_spec{sub} = r_s ⊙ L_s{sub} · max({cos}, 0)^m",
                    rf"L_{{spec{sub}}} = r_s \odot L_{{s{sub}}} \cdot \max({cos_tex}, 0)^m",
                    f"{lc.point_text(sc.r_s, lang)} ⊙ {lc.point_text(light.L_s, lang)} · "
                    f"{lc.paren(lc.sym_text(lt.spec))}",
                    lt.specular,
                    lang,
                    note=note,
                )  # fmt: skip
            )
        total = [
            lc.exact_sum(
                sc,
                [ex.ambient[c], *(t for lt in ex.lights for t in (lt.diffuse[c], lt.specular[c]))],
            )
            for c in range(3)
        ]
        sum_formula = "L_Phong = L_amb + Σ_j (L_diff,j + L_spec,j)"
        steps.append(
            lc.channel_step(
                tr(lang, de="Summe", en="Sum"),
                sum_formula,
                r"L_{Phong} = L_{amb} + \sum_j (L_{diff,j} + L_{spec,j})",
                " + ".join(
                    [lc.sym_dec_vec(ex.ambient, lang)]
                    + [
                        f"{lc.sym_dec_vec(lt.diffuse, lang)} + {lc.sym_dec_vec(lt.specular, lang)}"
                        for lt in ex.lights
                    ]
                ),
                total,
                lang,
                note=lc.luminance_note(lang),
            )
        )
        return Solution(
            steps=tuple(steps),
            answer_exact=lc.sym_vec_text(total, lang),
            answer_decimal=lc.final_decimal(exp, lang),
            answer_tex=lc.sym_vec_tex(total),
            conventions=tuple(conventions),
        )


KIND = PhongKind(
    name="phong",
    title_de="Phong-Beleuchtungsmodell mit mehreren Lichtquellen",
    title_en="Phong illumination with several lights",
    messages={code: lc.MESSAGES[code] for code in (*CODES, *STEP_CODES, *MORE_CODES)},
)
