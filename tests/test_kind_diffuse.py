"""Tests of the exercise kind ``diffuse`` (docs/conventions.md §1, the slides' exercise 1)."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import pytest
import sympy as sp

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.kinds.lighting import _common as lc
from cgtutor.sheets.sheet import generate

K = get_kind("diffuse")
SLIDES = Path(__file__).resolve().parents[1] / "exercises" / "slides.toml"
#: The key's float against the exact (sympy) value rounded once: a normalisation and a product,
#: a few roundings (1e-15 ≈ 4.5 ulps of 2⁻⁵²).
KEY_REL = 1e-15
#: The mistaken-term evaluator with no mistake against the key's evaluator: one formula along
#: two code paths. Relative 1e-12 for terms of order 1 (loose: any real mistake is far larger);
#: the absolute part lets a term that is 0 in one path be a rounding residue in the other.
SAME_FORMULA_REL = 1e-12
SAME_FORMULA_ABS = 1e-15


def slides_params() -> dict:
    table = next(
        e for e in tomllib.loads(SLIDES.read_text("utf-8"))["exercise"] if e["id"] == "diffus"
    )
    return K.validate({k: v for k, v in table.items() if k not in ("id", "kind")})


# The slides: x = (2,1,0), n = (0,0,1), light (6,1,6), white, r_d = (0.8, 0.6, 0.2).
# l − x = (4,0,6), |l − x| = √52 = 2√13, N·L = 6/(2√13) = 3/√13 ≈ 0.83205;
# answer (0.8·3/√13, 0.6·3/√13, 0.2·3/√13) ≈ (0.66564, 0.49923, 0.16641).
SLIDES_EXACT = [sp.Rational(r, 10) * 3 / sp.sqrt(13) for r in (8, 6, 2)]


def test_slides_answer_exact_and_float():
    p = slides_params()
    exp = K.expected(p)
    for got, want in zip(exp.values, SLIDES_EXACT, strict=True):
        assert math.isclose(got, float(want), rel_tol=KEY_REL)
    assert exp.canonical("en") == "0.666, 0.499, 0.166"
    assert K.check(p, "0.666 0.499 0.166").verdict is Verdict.CORRECT
    assert K.check(p, "0,666; 0,499; 0,166", "de").verdict is Verdict.CORRECT
    assert K.check(p, "0.8*3/sqrt(13), 0.6*3/sqrt(13), 0.2*3/sqrt(13)").correct
    assert K.check(p, "0.67 0.50 0.17").verdict is not Verdict.CORRECT  # 3 places asked


def test_slides_explanation_is_exact():
    p = slides_params()
    sol = K.explain(p, "de")
    values = [sp.sqrt(13) * 12 / 65, sp.sqrt(13) * 9 / 65, sp.sqrt(13) * 3 / 65]
    assert [sp.simplify(v - w) for v, w in zip(values, SLIDES_EXACT, strict=True)] == [0, 0, 0]
    assert sol.answer_exact == "(12·√13/65; 9·√13/65; 3·√13/65)"
    titles = " ".join(s.title for s in sol.steps)
    assert "Richtung zum Licht" in titles
    nl = next(s for s in sol.steps if s.formula == "N·L")
    assert nl.exact == "3·√13/13" and nl.decimal == "0,8321"
    assert "Beobachter wird für den diffusen Anteil nicht gebraucht" in sol.steps[-1].note
    assert "größer als 1" in sol.steps[-1].note
    assert K.check(p, sol.answer_decimal, "de").correct
    en = K.explain(p, "en")
    assert "observer is not needed" in en.steps[-1].note


def test_statements_de_en():
    p = slides_params()
    de, en = K.statement(p, "de"), K.statement(p, "en")
    assert "(6; 1; 6)" in str(de.figures[0].data["rows"]) and "Beobachter" in de.text
    assert "observer" in en.text and "(0.8, 0.6, 0.2)" in en.text
    assert "3 Nachkommastellen" in de.answer_format
    assert "3 decimal places" in en.answer_format
    assert de.figures[0].type == "table"


def _codes(p):
    return [m.code for m in K.misconceptions(p)]


def test_slides_misconceptions_computed_and_detected(named):
    p = slides_params()
    mis = {m.code: m.values for m in K.misconceptions(p)}
    # light-not-normalized: N·(l − x) = 6 → r_d·6 = (4.8, 3.6, 1.2)
    assert mis["light-not-normalized"] == pytest.approx((4.8, 3.6, 1.2))
    # observer-in-diffuse: e − x = (−2, 4, 1), N·E = 1/√21
    assert mis["observer-in-diffuse"] == pytest.approx([r / 10 / math.sqrt(21) for r in (8, 6, 2)])
    # color-not-componentwise: (r_d · L_d) = 1.6 in every channel, times 3/√13
    assert mis["color-not-componentwise"] == pytest.approx([1.6 * 3 / math.sqrt(13)] * 3)
    # the normal is a unit vector: that mistake changes nothing and is dropped
    assert "normal-not-normalized" not in mis
    assert "no-clamp" not in mis  # the light is in front
    for m in K.misconceptions(p):
        named(K, p, m)
    # L turned round but clamped: every channel 0, the null answer, and said so
    rev = K.check(p, "0 0 0", "en")
    assert rev.candidates == ("all-zero", "vector-reversed")
    assert K.message("vector-reversed", "en") in rev.feedback
    zero = K.check(p, "0 0 0")  # a null answer: no credit, whatever else gives it
    assert zero.code == "all-zero" and zero.score == 0
    assert K.check(p, "-0.666 -0.499 -0.166").code == "vector-reversed"


def test_normal_not_normalized_and_no_clamp():
    p = K.validate({
        "point": [0, 0, 0], "normal": [0, 0, 2],
        "lights": [{"position": [3, 0, 4], "color": [1, 1, 1]}],
        "reflectance": {"diffuse": [0.5, 0.5, 0.5]},
    })  # fmt: skip
    # N·L = 4/5 → 0.4; with n = (0,0,2): 8/5 → 0.8
    assert K.expected(p).values == pytest.approx((0.4, 0.4, 0.4))
    assert K.check(p, "0.8 0.8 0.8").code == "normal-not-normalized"
    assert "observer-in-diffuse" not in _codes(p)  # no observer on this sheet
    behind = K.validate({
        "point": [0, 0, 0], "normal": [0, 0, 1],
        "lights": [{"position": [3, 0, -4], "color": [1, 1, 1]}],
        "reflectance": {"diffuse": [0.5, 0.5, 0.5]},
    })  # fmt: skip
    assert K.expected(behind).values == (0.0, 0.0, 0.0)
    # N·L = −4/5 not clamped → −0.4
    assert K.check(behind, "-0.4 -0.4 -0.4").code == "no-clamp"
    assert K.check(behind, "0.4 0.4 0.4").code == "vector-reversed"
    sol = K.explain(behind, "en")
    assert any("behind the surface" in s.note for s in sol.steps)


def test_second_light_is_asked():
    p = K.validate({
        "point": [0, 0, 0], "normal": [0, 0, 1], "light": 2,
        "lights": [{"position": [3, 0, 4], "color": [1, 1, 1]},
                   {"position": [0, 0, 2], "color": [1, 0, 0]}],
        "reflectance": {"diffuse": [0.5, 0.5, 0.5]},
    })  # fmt: skip
    assert K.expected(p).values == pytest.approx((0.5, 0.0, 0.0))  # N·L_2 = 1, red light


def test_mistaken_evaluator_without_mistakes_is_the_key():
    for seed in range(30):
        p = generate("diffuse", seed).params
        sc = lc.scene_of(p)
        for got, key in zip(lc.mistaken_terms(sc).diffuse, lc.key_terms(sc).diffuse, strict=True):
            assert got == pytest.approx(key, rel=SAME_FORMULA_REL, abs=SAME_FORMULA_ABS)


BASE = {
    "point": [2, 1, 0], "normal": [0, 0, 1], "observer": [0, 5, 1],
    "lights": [{"position": [6, 1, 6], "color": [1, 1, 1]}],
    "reflectance": {"diffuse": [0.8, 0.6, 0.2]},
}  # fmt: skip


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"normal": [0, 0, 0]}, "normal"),
        ({"point": [1, 2]}, "point"),
        ({"colour": [1, 1, 1]}, "colour"),
        ({"shininess": 3}, "shininess"),  # not a field of the diffuse kind
        ({"observer": [2, 1, 0]}, "observer"),
        ({"lights": []}, "lights"),
        ({"lights": [{"position": [2, 1, 0], "color": [1, 1, 1]}]}, "lights[0].position"),
        ({"lights": [{"position": [6, 1, 6], "color": [1, -1, 1]}]}, "lights[0].color[1]"),
        ({"lights": [{"position": [6, 1, 6]}]}, "lights[0].color"),
        ({"lights": [{"position": [6, 1, 6], "color": [1, 1, 1], "size": 2}]}, "lights[0].size"),
        ({"reflectance": {"specular": [1, 1, 1]}}, "reflectance.specular"),
        ({"reflectance": {}}, "reflectance.diffuse"),
        ({"light": 2}, "light"),
        ({"tolerance": {"digits": 3}}, "tolerance.digits"),
        ({"tolerance": {"absolute": 0}}, "tolerance.absolute"),
    ],
)
def test_validation_errors_name_the_field(change, field):
    with pytest.raises(SheetError) as err:
        K.validate({**BASE, **change}, exercise="x")
    assert err.value.field == field


def test_validate_is_idempotent_and_missing_field():
    p = K.validate(BASE)
    assert K.validate(p) == p
    with pytest.raises(SheetError) as err:
        K.validate({k: v for k, v in BASE.items() if k != "normal"})
    assert err.value.field == "normal"


def test_tolerance_field():
    p = K.validate({**BASE, "tolerance": {"places": 2}})
    assert K.check(p, "0.67 0.50 0.17").correct
    p = K.validate({**BASE, "tolerance": {"absolute": 0.01}})
    assert K.check(p, "0.67 0.50 0.17").correct


GOLDEN = {
    1: {
        "point": [1, 2, 2],
        "normal": [0, 0, 2],
        "observer": [1, 2, 5],
        "lights": [
            {"position": [-1, -2, 7], "color": [0, 0, 1]},
            {"position": [-2, 5, 3], "color": [1, 1, 1]},
        ],
        "reflectance": {"diffuse": ["0.2", "0.7", "0.3"]},
        "light": 1,
    },
    2: {
        "point": [3, 3, 0],
        "normal": [1, 0, 0],
        "observer": [6, 7, 0],
        "lights": [{"position": [6, 2, -1], "color": ["0.5", "0.5", "0.5"]}],
        "reflectance": {"diffuse": ["0.4", "0.9", "0.2"]},
    },
    3: {
        "point": [3, 0, 3],
        "normal": [1, 1, 0],
        "observer": [3, 4, 6],
        "lights": [{"position": [6, 0, -1], "color": [1, 0, 1]}],
        "reflectance": {"diffuse": ["0.1", "0.5", "0.8"]},
    },
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("diffuse", seed).params == GOLDEN[seed]


def test_golden_seed_2_by_hand():
    # l − x = (3, −1, −1), |·| = √11, N·L = 3/√11; grey light ½: (0.2, 0.45, 0.1)·3/√11
    exp = K.expected(GOLDEN[2])
    r11 = math.sqrt(11)
    assert exp.values == pytest.approx([0.6 / r11, 1.35 / r11, 0.3 / r11], rel=1e-15)
