"""Tests of the exercise kind ``specular`` (docs/conventions.md §1: Phong and Blinn-Phong)."""

from __future__ import annotations

import math

import pytest
import sympy as sp

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.kinds.lighting import _common as lc
from cgtutor.sheets.sheet import generate

K = get_kind("specular")
#: The key's float against a value worked by hand (components <= 1): a normalisation, a
#: reflection or halfway vector and a power, a few roundings (1e-15 ≈ 4.5 ulps of 1).
BY_HAND_ABS = 1e-15
#: The mistaken-term evaluator with no mistake against the key's evaluator: one formula along
#: two code paths. Relative 1e-12 for terms of order 1 (loose: any real mistake is far larger);
#: the absolute part lets a term that is 0 in one path be a rounding residue in the other.
SAME_FORMULA_REL = 1e-12
SAME_FORMULA_ABS = 1e-15

# Phong by hand: x = 0, n = (0,0,1), light (3,0,4): L = (3/5, 0, 4/5), N·L = 4/5;
# R = 2·(4/5)·(0,0,1) − L = (−3/5, 0, 4/5); observer (0,0,5): E = (0,0,1); R·E = 4/5;
# m = 2: (4/5)^2 = 16/25; r_s = 0.5, white light: 0.5·16/25 = 0.32 per channel.
PHONG = {
    "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [0, 0, 5],
    "lights": [{"position": [3, 0, 4], "color": [1, 1, 1]}],
    "reflectance": {"specular": [0.5, 0.5, 0.5]}, "shininess": 2,
}  # fmt: skip

# Blinn-Phong by hand: light (0,3,4): L = (0, 3/5, 4/5); observer (0,0,2): E = (0,0,1);
# L + E = (0, 3/5, 9/5), |L + E| = 3√10/5, H = (0, 1, 3)/√10, N·H = 3/√10;
# m = 4: (3/√10)^4 = 81/100; r_s = 0.4, light colour (1, 0.5, 0): (0.324, 0.162, 0).
BLINN = {
    "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [0, 0, 2],
    "lights": [{"position": [0, 3, 4], "color": [1, 0.5, 0]}],
    "reflectance": {"specular": [0.4, 0.4, 0.4]}, "shininess": 4, "model": "blinn-phong",
}  # fmt: skip


def test_phong_by_hand():
    p = K.validate(PHONG)
    assert K.expected(p).values == pytest.approx((0.32, 0.32, 0.32), abs=BY_HAND_ABS)
    assert K.check(p, "0.32 0.32 0.32").correct
    sol = K.explain(p, "en")
    assert sol.answer_exact == "(8/25, 8/25, 8/25)"
    assert any(s.exact == "(-3/5, 0, 4/5)" for s in sol.steps)  # R
    assert K.check(p, sol.answer_decimal).correct


def test_phong_misconceptions_by_hand():
    p = K.validate(PHONG)
    mis = {m.code: m.values for m in K.misconceptions(p)}
    # blinn-for-phong: H = (1,0,3)/√10, N·H = 3/√10, ^2 = 9/10 → 0.45
    assert mis["blinn-for-phong"] == pytest.approx((0.45,) * 3)
    # reflect-plus: R = (3/5, 0, 12/5), R·E = 12/5, ^2 = 144/25 → 2.88
    assert mis["reflect-plus"] == pytest.approx((2.88,) * 3)
    # no-exponent: 0.5·4/5 = 0.4
    assert mis["no-exponent"] == pytest.approx((0.4,) * 3)
    # light-not-normalized: L = (3,0,4), R = 8·(0,0,1) − L = (−3,0,4), R·E = 4, ^2 = 16 → 8
    assert mis["light-not-normalized"] == pytest.approx((8.0,) * 3)
    assert "normal-not-normalized" not in mis  # n is a unit vector
    for code, text in [
        ("blinn-for-phong", "0.45 0.45 0.45"),
        ("reflect-plus", "2.88 2.88 2.88"),
        ("no-exponent", "0.4 0.4 0.4"),
        ("light-not-normalized", "8 8 8"),
    ]:
        res = K.check(p, text, "en")
        assert res.code == code and res.verdict is Verdict.INCORRECT  # fmt: skip


def test_blinn_by_hand(named):
    p = K.validate(BLINN)
    exact = [sp.Rational(4, 10) * c * (3 / sp.sqrt(10)) ** 4 for c in (1, sp.Rational(1, 2), 0)]
    assert exact == [sp.Rational(81, 250), sp.Rational(81, 500), 0]
    assert K.expected(p).values == pytest.approx([float(v) for v in exact], abs=BY_HAND_ABS)
    sol = K.explain(p, "de")
    assert sol.answer_exact == "(81/250; 81/500; 0)"
    h = next(s for s in sol.steps if s.title == "Halbvektor H")
    assert h.exact == "(0; √10/10; 3·√10/10)"
    mis = {m.code: m.values for m in K.misconceptions(p)}
    # phong-for-blinn: R = (0, −3/5, 4/5), R·E = 4/5, ^4 = 256/625
    assert mis["phong-for-blinn"] == pytest.approx([0.4 * c * 256 / 625 for c in (1, 0.5, 0)])
    # halfway-not-normalized: N·(L + E) = 9/5, ^4 = 6561/625
    assert mis["halfway-not-normalized"] == pytest.approx(
        [0.4 * c * 6561 / 625 for c in (1, 0.5, 0)]
    )
    # no-exponent: 3/√10
    assert mis["no-exponent"] == pytest.approx([0.4 * c * 3 / math.sqrt(10) for c in (1, 0.5, 0)])
    # light-not-normalized: H = normalize((0,3,4) + (0,0,1)) = (0,3,5)/√34, N·H = 5/√34
    assert mis["light-not-normalized"] == pytest.approx([0.4 * c * 625 / 1156 for c in (1, 0.5, 0)])
    for m in K.misconceptions(p):
        named(K, p, m, "de")


def test_normal_not_normalized():
    p = K.validate({**PHONG, "normal": [0, 0, 2]})
    # N = (0,0,2): N·L = 8/5, R = 2·(8/5)·(0,0,2) − L = (−3/5, 0, 28/5), R·E = 28/5 → 0.5·784/25
    assert K.check(p, "15.68 15.68 15.68").code == "normal-not-normalized"


def test_specular_colour_and_second_light():
    p = K.validate({
        **PHONG, "light": 2,
        "lights": [{"position": [0, 0, 9], "color": [1, 1, 1]},
                   {"position": [3, 0, 4], "color": [1, 1, 1], "specular": [1, 0, 0]}],
    })  # fmt: skip
    assert K.expected(p).values == pytest.approx((0.32, 0.0, 0.0))


# Light below the surface, eye where its mirror image points (lighting's docstring scene):
# N·L = −4/5 ≤ 0, R = (0, −3/5, −4/5) = E, R·E = 1: OpenGL gives 0, the slides 0.5.
BACKFACE = {
    "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [0, -3, -4],
    "lights": [{"position": [0, 3, -4], "color": [1, 1, 1]}],
    "reflectance": {"specular": [0.5, 0.5, 0.5]}, "shininess": 3,
}  # fmt: skip


def test_backface_conventions_named():
    gl = K.validate(BACKFACE)
    slides = K.validate({**BACKFACE, "backface": "slides"})
    assert K.expected(gl).values == (0.0, 0.0, 0.0)
    assert K.expected(slides).values == pytest.approx((0.5, 0.5, 0.5))
    for p in (gl, slides):
        sol = K.explain(p, "en")
        assert any(
            "behind the surface" in c for c in (*sol.conventions, *(s.note for s in sol.steps))
        )
        assert "Convention" in K.statement(p, "en").text

    def said(p: dict) -> list[str]:
        sol = K.explain(p, "en")
        return [*sol.conventions, *(s.note for s in sol.steps)]

    assert any("OpenGL convention is used" in c for c in said(gl))
    assert any("slides' convention is used" in c for c in said(slides))
    assert K.explain(K.validate(PHONG), "en").conventions == ()
    assert "Convention" not in K.statement(K.validate(PHONG), "en").text


def test_generated_never_differ_in_convention():
    for seed in range(100):
        p = generate("specular", seed).params
        assert not any(lc.conventions_differ(lc.scene_of(p)))
        assert all(lc.facing(lc.scene_of(p)))


def test_statements_de_en():
    p = K.validate(BLINN)
    de, en = K.statement(p, "de"), K.statement(p, "en")
    assert "Blinn-Phong" in de.text and "Glanzexponent m = 4" in de.text
    assert "Blinn-Phong" in en.text and "shininess m = 4" in en.text
    assert "3 Nachkommastellen" in de.answer_format and "3 decimal places" in en.answer_format


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"shininess": -1}, "shininess"),
        ({"normal": [0, 0, 0]}, "normal"),
        ({"model": "cook-torrance"}, "model"),
        ({"backface": "gl"}, "backface"),
        ({"observer": [0, 0, 0]}, "observer"),
        ({"reflectance": {"diffuse": [1, 1, 1]}}, "reflectance.diffuse"),
        ({"lights": [{"position": [3, 0, 4], "color": [1, 1, 1], "specular": [1, 1]}]},
         "lights[0].specular"),
    ],
)  # fmt: skip
def test_validation_errors_name_the_field(change, field):
    with pytest.raises(SheetError) as err:
        K.validate({**PHONG, **change})
    assert err.value.field == field


def test_observer_is_required():
    with pytest.raises(SheetError) as err:
        K.validate({k: v for k, v in PHONG.items() if k != "observer"})
    assert err.value.field == "observer"


GOLDEN = {
    1: {
        "point": [3, 0, 3],
        "normal": [0, 0, 1],
        "observer": [3, 3, 7],
        "lights": [{"position": [0, -6, 5], "color": [0, "0.5", 1], "specular": [1, 0, 1]}],
        "reflectance": {"specular": ["0.5", "0.8", "0.6"]},
        "shininess": 3,
    },
    2: {
        "point": [0, 0, 2],
        "normal": [0, 0, 2],
        "observer": [4, 2, 6],
        "lights": [{"position": [-6, 2, 5], "color": [1, 1, 1], "specular": [0, "0.5", 1]}],
        "reflectance": {"specular": ["0.8", "0.6", "0.8"]},
        "shininess": 3,
    },
    3: {
        "point": [1, 2, 2],
        "normal": [0, 0, 1],
        "observer": [1, -1, 6],
        "lights": [{"position": [-1, 3, 4], "color": [1, 1, 1], "specular": [0, 0, 1]}],
        "reflectance": {"specular": ["0.7", "0.4", "0.5"]},
        "shininess": 6,
    },
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("specular", seed).params == GOLDEN[seed]


def test_golden_seed_3_by_hand():
    # e − x = (0, −3, 4), |·| = 5, E = (0, −3, 4)/5; l − x = (−2, 1, 2), |·| = 3, N·L = 2/3;
    # R = 2(2/3)(0, 0, 1) − L = (2, −1, 2)/3, R·E = (3 + 8)/15 = 11/15; m = 6;
    # L_s = (0, 0, 1), r_s = (0.7, 0.4, 0.5): B = 0.5·(11/15)^6 = 1771561/22781250
    exp = K.expected(GOLDEN[3])
    assert exp.values == pytest.approx((0.0, 0.0, 1771561 / 22781250), abs=BY_HAND_ABS)
    assert K.explain(GOLDEN[3], "en").answer_exact == "(0, 0, 1771561/22781250)"


def test_mistaken_evaluator_without_mistakes_is_the_key():
    for seed in range(30):
        sc = lc.scene_of(generate("specular", seed).params)
        for got, key in zip(lc.mistaken_terms(sc).specular, lc.key_terms(sc).specular,
                            strict=True):  # fmt: skip
            assert got == pytest.approx(key, rel=SAME_FORMULA_REL, abs=SAME_FORMULA_ABS)
