"""The lighting kinds' shared constants: precision and limits, the misconception codes and
their messages (German, English).
"""

from __future__ import annotations

from fractions import Fraction
from typing import TYPE_CHECKING

from cgtutor.answers import Tolerance

if TYPE_CHECKING:  # pragma: no cover
    pass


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
#: Named mistakes of issue 21 (the diagnostics benchmark, benchmarks/diagnose_bench.py).
EYE_NOT_NORMALIZED = "eye-not-normalized"
NOTHING_NORMALIZED = "nothing-normalized"
EYE_REVERSED = "eye-reversed"
EXPONENT_ON_COLOR = "exponent-on-colour"
EXPONENT_AS_FACTOR = "exponent-as-factor"
SPECULAR_COLOR_FROM_DIFFUSE = "specular-color-from-diffuse"
DIFFUSE_COSINE_IN_SPECULAR = "diffuse-cosine-in-specular"
MISSING_DIFFUSE = "missing-diffuse"
AMBIENT_WITH_DIFFUSE_REFLECTANCE = "ambient-with-diffuse-reflectance"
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
    EYE_NOT_NORMALIZED: (
        "Die Richtung zum Beobachter E = e − x wurde nicht normiert. Auch E muss die Länge 1 "
        "haben: E = (e − x)/|e − x|.",
        "The direction to the observer E = e − x was not normalised. E must have length 1 as "
        "well: E = (e − x)/|e − x|.",
    ),
    NOTHING_NORMALIZED: (
        "Weder die Normale noch die Richtung zur Lichtquelle wurde normiert. Beide müssen die "
        "Länge 1 haben: N = n/|n| und L = (l − x)/|l − x|.",
        "Neither the normal nor the direction to the light was normalised. Both must have "
        "length 1: N = n/|n| and L = (l − x)/|l − x|.",
    ),
    EYE_REVERSED: (
        "Die Richtung zum Beobachter zeigt in die falsche Richtung: E zeigt vom Punkt x zum "
        "Beobachter, also E = (e − x)/|e − x| (nicht x − e).",
        "The direction to the observer points the wrong way: E points from the point x to the "
        "observer, E = (e − x)/|e − x| (not x − e).",
    ),
    EXPONENT_ON_COLOR: (
        "Mit der Bündelung m wird nur der Kosinus potenziert, nicht das Produkt mit r_s und "
        "L_s: r_s ⊙ L_s · (cos)^m.",
        "Only the cosine is raised to the shininess m, not its product with r_s and L_s: "
        "r_s ⊙ L_s · (cos)^m.",
    ),
    EXPONENT_AS_FACTOR: (
        "Die Bündelung m ist ein Exponent, kein Faktor: (cos)^m, nicht m · cos.",
        "The shininess m is an exponent, not a factor: (cos)^m, not m · cos.",
    ),
    SPECULAR_COLOR_FROM_DIFFUSE: (
        "Für den spekularen Anteil zählt die spekulare Farbe der Lichtquelle L_s, nicht ihre "
        "diffuse Farbe L_d: r_s ⊙ L_s · (cos)^m.",
        "The specular term takes the light's specular colour L_s, not its diffuse colour L_d: "
        "r_s ⊙ L_s · (cos)^m.",
    ),
    DIFFUSE_COSINE_IN_SPECULAR: (
        "Für das Glanzlicht wurde der Kosinus N·L des diffusen Anteils potenziert. Gefragt ist "
        "der Kosinus des Glanzwinkels: R·E (Phong) bzw. N·H (Blinn-Phong).",
        "The highlight raised the diffuse cosine N·L to the power m. The specular cosine is "
        "asked: R·E (Phong) or N·H (Blinn-Phong).",
    ),
    MISSING_DIFFUSE: (
        "Der diffuse Anteil Σ_j r_d ⊙ L_d,j · max(N·L_j, 0) fehlt in der Summe.",
        "The diffuse term Σ_j r_d ⊙ L_d,j · max(N·L_j, 0) is missing from the sum.",
    ),
    AMBIENT_WITH_DIFFUSE_REFLECTANCE: (
        "Der ambiente Anteil wurde mit dem diffusen Reflexionsgrad r_d gebildet. Er verwendet "
        "den ambienten Reflexionsfaktor: r_a ⊙ L_a.",
        "The ambient term was formed with the diffuse reflectance r_d. It takes the ambient "
        "reflectance: r_a ⊙ L_a.",
    ),
}
