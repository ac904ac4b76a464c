"""The lighting kinds' texts and exact worked solutions: numbers and scene tables in both
languages, notes, and the sympy steps (sympy imported inside, never at import time).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import format_number
from cgtutor.kinds.base import (
    Expected,
    Figure,
    Step,
    tr,
)
from cgtutor.kinds.text import num, point_text
from cgtutor.math.lighting import Backface, SpecularModel
from cgtutor.records import Record

if TYPE_CHECKING:  # pragma: no cover
    import sympy
from cgtutor.kinds.lighting._codes import (
    EXPLAIN_PLACES,
    LONG_DECIMAL_PLACES,
    MAX_EXACT_BITS,
    MAX_EXACT_TEXT,
    MAX_EXPAND_POWER,
)
from cgtutor.kinds.lighting._key import (
    _eye,
)
from cgtutor.kinds.lighting._scene import (
    Scene,
)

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
        body.append([tr(lang, de=f"Lichtquelle {j}: Position", en=f"light {j}: position"),
                     point_text(light.position, lang)])  # fmt: skip
        body.append([tr(lang, de=f"Lichtquelle {j}: Farbe", en=f"light {j}: colour"),
                     point_text(light.color, lang)])  # fmt: skip
        if light.specular_color is not None:
            body.append([
                tr(lang, de=f"Lichtquelle {j}: spekulare Farbe L_s", en=f"light {j}: specular L_s"),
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
        return tr(lang, de="dem Phong-Modell, also mit (R·E)^m und R = 2(N·L)N − L",
                  en="Phong, (R·E)^m with R = 2(N·L)N − L")  # fmt: skip
    return tr(lang, de="dem Blinn-Phong-Modell, also mit (N·H)^m und H = (L + E)/|L + E|",
              en="Blinn-Phong, (N·H)^m with H = (L + E)/|L + E|")  # fmt: skip


def luminance_note(lang: str) -> str:
    return tr(
        lang,
        de="Die Ergebnisse sind Leuchtdichten (als RGB-Farben angegeben). Sie dürfen größer als "
        "1 sein und werden nur für die Anzeige auf [0; 1] abgeschnitten. Schreibweise: ⊙ ist die "
        "komponentenweise Multiplikation (Folien: *), max(N·L, 0) die Fallunterscheidung der "
        "Folien „falls N·L > 0, sonst 0“.",
        en="The results are luminances written as colours: they may exceed 1 and are clamped "
        "to [0, 1] only for display. Notation: ⊙ is component-wise multiplication (slides: *), "
        "max(N·L, 0) the slides' case distinction 'if N·L > 0, else 0'.",
    )


def backface_note(sc: Scene, j: int, lang: str) -> str:
    """Says which convention decided light j's highlight (only called where they differ)."""
    if sc.backface is Backface.OPENGL:
        return tr(
            lang,
            de=f"Lichtquelle {j} liegt hinter der Fläche (N·L ≤ 0), der Kosinus des Glanzwinkels "
            "ist aber positiv. Verwendet wird die OpenGL-Konvention (OpenGL 2.1 §2.14.1): kein "
            "Glanzlicht, wenn N·L ≤ 0. Nach der Bedingung der Folien (nur R·E > 0) gäbe es hier "
            "ein Glanzlicht.",
            en=f"Light {j} is behind the surface (N·L ≤ 0), but the specular cosine is "
            "positive. The OpenGL convention is used (OpenGL 2.1 §2.14.1): no highlight when "
            'N·L ≤ 0. The slides ask only R·E > 0 (backface = "slides") and would give a '
            "highlight here.",
        )
    return tr(
        lang,
        de=f"Lichtquelle {j} liegt hinter der Fläche (N·L ≤ 0), der Kosinus des Glanzwinkels "
        "ist aber positiv. Verwendet wird die Konvention der Folien (nur R·E > 0 bzw. "
        "N·H > 0): Es gibt ein Glanzlicht. OpenGL (2.1 §2.14.1) setzt es bei N·L ≤ 0 auf 0.",
        en=f"Light {j} is behind the surface (N·L ≤ 0), but the specular cosine is positive. "
        "The slides' convention is used (only R·E > 0 resp. N·H > 0): there is a highlight. "
        "OpenGL (2.1 §2.14.1) sets it to 0 when N·L ≤ 0.",
    )


def convention_sentence(sc: Scene, lang: str) -> str:
    """A sentence for the statement naming the back-face convention (where it matters)."""
    if sc.backface is Backface.OPENGL:
        return tr(
            lang,
            de="Konvention (OpenGL): Liegt das Licht hinter der Fläche (N·L ≤ 0), gibt es kein "
            "Glanzlicht.",
            en="Convention (OpenGL): a light behind the surface (N·L ≤ 0) gives no highlight.",
        )
    return tr(
        lang,
        de="Konvention (Folien): Es zählt nur die Bedingung an den Kosinus des Glanzwinkels "
        "(> 0), auch wenn das Licht hinter der Fläche liegt.",
        en="Convention (slides): only the specular cosine condition (> 0) counts, even when "
        "the light is behind the surface.",
    )


# --------------------------------------------------------------------------------------------
# Exact worked solutions (sympy, imported inside)
# --------------------------------------------------------------------------------------------


# A worked solution prints each exact value several times (its text, its LaTeX, its length
# when choosing the simpler form); sympy's printers are most of its cost, so the printed forms
# of recent values are kept (bounded: a few thousand small expressions).
@functools.lru_cache(maxsize=4096)  # texts of values, shared by variants
def _sstr(e: sympy.Expr) -> str:
    import sympy as sp

    return str(sp.sstr(e))


@functools.lru_cache(maxsize=4096)
def _latex(e: sympy.Expr) -> str:
    import sympy as sp

    return str(sp.latex(e))


@functools.lru_cache(maxsize=4096)
def sym_float(e: sympy.Expr) -> float:
    import sympy as sp

    return float(sp.N(e, 30))


def sym_text(e: sympy.Expr, lang: str = "en") -> str:
    """Unicode text of an exact value: 3·√13/13, 2/5. A value whose exact form is longer
    than :data:`MAX_EXACT_TEXT` characters (nested roots from a half vector, say) is written
    as a 10-place decimal ``≈ 0.1234567890`` instead."""
    import re

    if e.is_Rational and max(abs(int(e.p)), int(e.q)).bit_length() > MAX_EXACT_BITS:
        return "≈ " + format_number(sym_float(e), LONG_DECIMAL_PLACES, lang)
    try:
        s = _sstr(e)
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
    t = sym_text(e)
    if t.startswith("≈"):
        return r"\approx " + t[2:]
    return _latex(e)


def sym_vec_tex(v: Sequence[sympy.Expr]) -> str:
    return r"\left(" + ", ".join(sym_tex(c) for c in v) + r"\right)"


def sym_dec_vec(v: Sequence[sympy.Expr], lang: str) -> str:
    return dec_vec([sym_float(c) for c in v], lang)


def scalar_value(e: sympy.Expr, lang: str) -> dict[str, str]:
    """A step's value fields (:class:`~cgtutor.kinds.base.Step`) for the exact scalar ``e``:
    exact, in LaTeX, and as a decimal."""
    return {"exact": sym_text(e), "exact_tex": sym_tex(e), "decimal": dec(sym_float(e), lang)}


def vector_value(v: Sequence[sympy.Expr], lang: str) -> dict[str, str]:
    """A step's value fields for the exact vector ``v``."""
    return {
        "exact": sym_vec_text(v, lang),
        "exact_tex": sym_vec_tex(v),
        "decimal": sym_dec_vec(v, lang),
    }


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

    if getattr(e, "is_Rational", False):  # already simplest (0, 1, p/q): radsimp gives it back
        return e
    from cgtutor.math.exact import rational_surd

    if rational_surd(e):  # q·√n: sympy keeps it simplest (tests/test_lighting.py)
        return e
    try:
        out = sp.radsimp(sp.expand(e))
        return out if len(_sstr(out)) <= len(_sstr(e)) else e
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
            title=tr(lang, de=f"Richtung zur Lichtquelle {j}", en=f"Direction to light {j}"),
            formula=f"L{tag} = (l{tag} − x)/|l{tag} − x|",
            formula_tex=rf"L{tag} = \frac{{l{tag} - x}}{{\lVert l{tag} - x \rVert}}",
            substitution=f"({point_text(light.position, lang)} − {point_text(sc.point, lang)})"
            f"/|{sym_vec_text(lt.d, lang)}| = "
            f"{sym_vec_text(lt.d, lang)}/{paren(sym_text(lt.length))}",
            substitution_tex=rf"\frac{{{sym_vec_tex(lt.d)}}}{{{sym_tex(lt.length)}}}",
            **vector_value(lt.L, lang),
        )
    ]
    facing_txt = (
        tr(lang, de="N·L > 0: Das Licht beleuchtet die Vorderseite.",
           en="N·L > 0: the light shines on the front side.")
        if lt.n_dot_l > 0
        else tr(lang, de="N·L ≤ 0: Das Licht liegt hinter der Fläche, der diffuse Anteil ist 0.",
                en="N·L ≤ 0: the light is behind the surface; the diffuse term is 0.")
    )  # fmt: skip
    steps.append(
        Step(
            title=tr(lang, de="Kosinus N·L", en="Cosine N·L"),
            formula=f"N·L{tag}",
            formula_tex=rf"N \cdot L{tag}",
            substitution=f"{sym_vec_text(ex.N, lang)} · {sym_vec_text(lt.L, lang)}",
            **scalar_value(lt.n_dot_l, lang),
            note=facing_txt,
        )
    )
    if not with_specular:
        return steps
    if sc.model is SpecularModel.PHONG and lt.R is not None:
        steps.append(
            Step(
                title=tr(lang, de="Ideal reflektierte Lichtrichtung R", en="Reflected vector R"),
                formula=f"R{tag} = 2(N·L{tag})N − L{tag}",
                formula_tex=rf"R{tag} = 2(N \cdot L{tag})\,N - L{tag}",
                substitution=f"2·{paren(sym_text(lt.n_dot_l))}·{sym_vec_text(ex.N, lang)} − "
                f"{sym_vec_text(lt.L, lang)}",
                **vector_value(lt.R, lang),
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
                    title=tr(lang, de="Halbrichtung H", en="Half vector H"),
                    formula=f"H{tag} = (L{tag} + E)/|L{tag} + E|",
                    exact=tr(lang, de="undefiniert (L + E = 0)", en="undefined (L + E = 0)"),
                    note=tr(
                        lang,
                        de="L und E zeigen in genau entgegengesetzte Richtungen: kein Glanzlicht.",
                        en="L and E point exactly opposite: no highlight.",
                    ),
                )  # fmt: skip
            )
            sub = "0"
        else:
            steps.append(
                Step(
                    title=tr(lang, de="Halbrichtung H", en="Half vector H"),
                    formula=f"H{tag} = (L{tag} + E)/|L{tag} + E|",
                    formula_tex=rf"H{tag} = \frac{{L{tag} + E}}{{\lVert L{tag} + E \rVert}}",
                    substitution=f"({sym_vec_text(lt.L, lang)} + {sym_vec_text(ex.E, lang)})/|…|",
                    **vector_value(lt.H, lang),
                )
            )
            sub = f"{sym_vec_text(ex.N, lang)} · {sym_vec_text(lt.H, lang)}"
        cos_name, cos_tex = f"N·H{tag}", rf"N \cdot H{tag}"
    steps.append(
        Step(
            title=tr(
                lang, de=f"Kosinus des Glanzwinkels {cos_name}", en=f"Specular cosine {cos_name}"
            ),
            formula=cos_name,
            formula_tex=cos_tex,
            substitution=sub,
            **scalar_value(lt.cosine, lang),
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
            **scalar_value(lt.spec, lang),
            note=note,
        )
    )
    return steps


def observer_steps(sc: Scene, ex: ExactScene, lang: str) -> list[Step]:

    assert sc.observer is not None and ex.e is not None and ex.E is not None
    return [
        Step(
            title=tr(lang, de="Richtung zum Beobachter", en="Direction to the observer"),
            formula="E = (e − x)/|e − x|",
            formula_tex=r"E = \frac{e - x}{\lVert e - x \rVert}",
            substitution=f"({point_text(sc.observer, lang)} − {point_text(sc.point, lang)})"
            f"/|{sym_vec_text(ex.e, lang)}| = "
            f"{sym_vec_text(ex.e, lang)}/{paren(sym_text(ex.e_len))}",
            substitution_tex=rf"\frac{{{sym_vec_tex(ex.e)}}}{{{sym_tex(ex.e_len)}}}",
            **vector_value(ex.E, lang),
        )
    ]


def normal_step(sc: Scene, ex: ExactScene, lang: str) -> Step:
    return Step(
        title=tr(lang, de="Normierte Normale", en="Unit normal"),
        formula="N = n/|n|",
        formula_tex=r"N = \frac{n}{\lVert n \rVert}",
        substitution=f"{point_text(sc.normal, lang)}/{paren(sym_text(ex.n_len))}",
        **vector_value(ex.N, lang),
        note=""
        if ex.n_len == 1
        else tr(lang, de="n hat nicht die Länge 1: Normieren Sie zuerst n.",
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
        **vector_value(values, lang),
        note=note,
    )
