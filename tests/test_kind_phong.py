"""Tests of the exercise kind ``phong`` (docs/conventions.md §1: the full model, n lights)."""

from __future__ import annotations

import pytest
import sympy as sp

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.lighting import _common as lc
from cgtutor.sheets.sheet import generate

K = get_kind("phong")
#: The key's float against a value worked by hand in fractions (components <= 1): a few
#: roundings (1e-15 ≈ 4.5 ulps of 1).
BY_HAND_ABS = 1e-15
#: ... against a hand formula that is itself evaluated in floats (roots and a cube), so both
#: sides carry rounding: 1e-14 ≈ 45 ulps of 1.
BY_HAND_FLOAT_ABS = 1e-14

# Two coloured lights, by hand. x = 0, n = (0,0,1), observer (−3,0,4): E = (−3/5, 0, 4/5).
# Light 1 (3,0,4) red: L1 = (3/5,0,4/5), N·L1 = 4/5, R1 = (−3/5,0,4/5) = E, R1·E = 1.
#   diffuse1 = 0.5·(1,0,0)·4/5 = (0.4,0,0); specular1 = 0.5·(1,0,0)·1^2 = (0.5,0,0).
# Light 2 (0,0,2) green: L2 = (0,0,1), N·L2 = 1, R2 = (0,0,1), R2·E = 4/5.
#   diffuse2 = (0,0.5,0); specular2 = 0.5·(0,1,0)·(4/5)^2 = (0,0.32,0).
# ambient = 0.5·0.2 = (0.1,0.1,0.1). Total = (1.0, 0.92, 0.1).
TWO = {
    "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [-3, 0, 4],
    "ambient_light": [0.2, 0.2, 0.2],
    "reflectance": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.5, 0.5, 0.5],
                    "specular": [0.5, 0.5, 0.5]},
    "lights": [{"position": [3, 0, 4], "color": [1, 0, 0]},
               {"position": [0, 0, 2], "color": [0, 1, 0]}],
    "shininess": 2,
}  # fmt: skip


def test_two_coloured_lights_by_hand_and_sympy():
    p = K.validate(TWO)
    half, E = sp.Rational(1, 2), sp.Matrix([-3, 0, 4]) / 5
    L1, L2, N = sp.Matrix([3, 0, 4]) / 5, sp.Matrix([0, 0, 1]), sp.Matrix([0, 0, 1])
    R1, R2 = 2 * N.dot(L1) * N - L1, 2 * N.dot(L2) * N - L2
    red = half / 5 + half * N.dot(L1) + half * R1.dot(E) ** 2
    green = half / 5 + half * N.dot(L2) + half * R2.dot(E) ** 2
    assert (red, green) == (1, sp.Rational(23, 25))
    assert K.expected(p).values == pytest.approx((1.0, 0.92, 0.1), abs=BY_HAND_ABS)
    assert K.check(p, "1 0.92 0.1").correct
    sol = K.explain(p, "en")
    assert sol.answer_exact == "(1, 23/25, 1/10)"
    assert K.check(p, sol.answer_decimal).correct
    assert "may exceed 1" in sol.steps[-1].note
    assert sol.conventions == ()


def test_misconceptions_by_hand(named):
    p = K.validate(TWO)
    mis = {m.code: m.values for m in K.misconceptions(p)}
    assert mis["ambient-per-light"] == pytest.approx((1.1, 1.02, 0.2))
    assert mis["missing-ambient"] == pytest.approx((0.9, 0.82, 0.0))
    assert mis["missing-specular"] == pytest.approx((0.5, 0.6, 0.1))
    assert mis["only-first-light"] == pytest.approx((1.0, 0.1, 0.1))
    # dot products r·c: ambient 0.3, diffuse 0.5·0.8 and 0.5·1, specular 0.5 and 0.5·0.64
    assert mis["color-not-componentwise"] == pytest.approx((2.02,) * 3)
    # L1 = (3,0,4): N·L1 = 4, R1 = (−3,0,4), R1·E = 5 → 0.5·25; L2 = (0,0,2): N·L2 = 2,
    # R2 = (0,0,2), R2·E = 8/5 → 0.5·64/25 = 1.28
    assert mis["light-not-normalized"] == pytest.approx((14.6, 2.38, 0.1))
    for m in K.misconceptions(p):
        named(K, p, m, "de")
    assert K.check(p, "1.1 1.02 0.2").feedback == K.message("ambient-per-light", "de")


def test_one_light_drops_coinciding_misconceptions():
    p = K.validate({**TWO, "lights": TWO["lights"][:1]})
    codes = [m.code for m in K.misconceptions(p)]
    assert "only-first-light" not in codes and "ambient-per-light" not in codes
    assert {"missing-ambient", "missing-specular", "color-not-componentwise"} <= set(codes)


def test_backface_note_in_phong():
    # light 2 below the surface, eye where its mirror image points (docs/conventions.md §1)
    scene = {
        **TWO, "observer": [0, -3, -4],
        "lights": [{"position": [0, 0, 2], "color": [1, 1, 1]},
                   {"position": [0, 3, -4], "color": [1, 1, 1]}],
    }  # fmt: skip
    gl, slides = K.validate(scene), K.validate({**scene, "backface": "slides"})
    # ambient 0.1 + diffuse1 0.5 (N·L1 = 1) + specular1: R1 = (0,0,1), R1·E = −4/5 → 0
    assert K.expected(gl).values == pytest.approx((0.6, 0.6, 0.6))
    # the slides add light 2's highlight 0.5·1^2
    assert K.expected(slides).values == pytest.approx((1.1, 1.1, 1.1))
    for p in (gl, slides):
        sol = K.explain(p, "de")
        assert [
            c for c in (*sol.conventions, *(s.note for s in sol.steps)) if "Licht 2" in c
        ]  # said once


def test_statements_de_en():
    p = K.validate(TWO)
    de, en = K.statement(p, "de"), K.statement(p, "en")
    assert "2 farbigen Punktlichtquellen" in de.text and "L_a = (0,2; 0,2; 0,2)" in de.text
    assert "2 coloured point lights" in en.text
    rows = de.figures[0].data["rows"]
    assert ["Licht 2: Farbe", "(0; 1; 0)"] in rows
    assert "3 Nachkommastellen" in de.answer_format


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"shininess": -2}, "shininess"),
        ({"normal": [0, 0, 0]}, "normal"),
        ({"ambient_light": [0.1, 0.1]}, "ambient_light"),
        ({"reflectance": {"diffuse": [1, 1, 1], "specular": [1, 1, 1]}}, "reflectance.ambient"),
        ({"light": 1}, "light"),  # the phong kind sums over all lights
        ({"lights": [{"position": [0, 0, 0], "color": [1, 1, 1]}]}, "lights[0].position"),
        ({"lights": [{"position": [1, 0, 0], "color": [1, 1, 1]}] * 9}, "lights"),
    ],
)
def test_validation_errors_name_the_field(change, field):
    with pytest.raises(SheetError) as err:
        K.validate({**TWO, **change})
    assert err.value.field == field


def test_generated_scenes_have_several_lights_some_behind_and_conventions_agree():
    behind = 0
    for seed in range(200):
        sc = lc.scene_of(generate("phong", seed).params)
        assert not any(lc.conventions_differ(sc))
        assert 2 <= len(sc.lights) <= 3  # "several lights"
        assert lc.facing(sc)[0]  # the first light makes the highlight
        behind += any(lc.behind(sc))
        if any(lc.behind(sc)):  # the slides' "sonst 0": a missing clamp is named
            assert "no-clamp" in {m.code for m in K.misconceptions(generate("phong", seed).params)}
    assert 40 <= behind <= 120  # about a third (BEHIND_ONE_IN = 2, before rejections)


GOLDEN = {
    1: {
        "point": [1, 0, 3],
        "normal": [0, 1, 0],
        "observer": [-1, 2, 2],
        "lights": [
            {"position": [1, 4, 6], "color": [1, 0, 0], "specular": ["0.5", "0.5", "0.5"]},
            {"position": [-1, 1, 5], "color": [0, 1, 0], "specular": [1, 1, 1]},
            {"position": [7, 2, 0], "color": [1, 1, 1], "specular": [1, 0, 1]},
        ],
        "reflectance": {
            "ambient": ["0.3", "0.9", "0.9"],
            "diffuse": ["0.3", "0.9", "0.9"],
            "specular": ["0.9", "0.8", "0.1"],
        },
        "ambient_light": ["0.2", "0.2", "0.2"],
        "shininess": 5,
    },
    2: {
        "point": [3, 0, 2],
        "normal": [0, 0, 2],
        "observer": [2, 2, 4],
        "lights": [
            {"position": [1, -1, 4], "color": [1, 0, 0], "specular": [1, 1, 1]},
            {"position": [3, 4, 5], "color": [1, 1, 1], "specular": [1, 0, 1]},
        ],
        "reflectance": {
            "ambient": ["0.4", "0.3", "0.5"],
            "diffuse": ["0.4", "0.3", "0.5"],
            "specular": ["0.7", "0.7", "0.9"],
        },
        "ambient_light": ["0.1", "0.1", "0.1"],
        "shininess": 1,
    },
    3: {
        "point": [3, 1, 2],
        "normal": [0, 0, 1],
        "observer": [5, 0, 4],
        "lights": [
            {"position": [2, -1, 4], "color": [1, 1, 0], "specular": ["0.5", "0.5", "0.5"]},
            {"position": [5, 5, 6], "color": [1, 1, 1], "specular": ["0.5", "0.5", "0.5"]},
            {"position": [7, 3, 6], "color": [1, 0, 1], "specular": ["0.5", "0.5", "0.5"]},
        ],
        "reflectance": {
            "ambient": ["0.6", "0.6", "0.5"],
            "diffuse": ["0.6", "0.6", "0.5"],
            "specular": ["0.5", "0.9", "0.5"],
        },
        "ambient_light": ["0.3", "0.3", "0.3"],
        "shininess": 2,
    },
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("phong", seed).params == GOLDEN[seed]


def test_golden_seed_2_by_hand():
    # N = (0, 0, 1); E = (−1, 2, 2)/3. Light 1: L = (−2, −1, 2)/3, N·L = 2/3,
    # R = (2, 1, 2)/3, R·E = 4/9, m = 1. Light 2: L = (0, 4, 3)/5, N·L = 3/5,
    # R = (0, −4, 3)/5, R·E = −2/15 → no highlight. Ambient (0.04, 0.03, 0.05);
    # diffuse (4/15, 0, 0) + (0.24, 0.18, 0.3); specular 4/9·(0.7, 0.7, 0.9):
    # R = 1/25 + 4/15 + 6/25 + 14/45 = 193/225, G = 3/100 + 9/50 + 14/45 = 469/900,
    # B = 1/20 + 3/10 + 2/5 = 3/4
    assert K.expected(GOLDEN[2]).values == pytest.approx((193 / 225, 469 / 900, 3 / 4))
    assert K.explain(GOLDEN[2], "en").answer_exact == "(193/225, 469/900, 3/4)"


def test_mistaken_evaluator_without_mistakes_is_the_key():
    for seed in range(30):
        sc = lc.scene_of(generate("phong", seed).params)
        assert lc.total(lc.mistaken_terms(sc)) == pytest.approx(lc.total(lc.key_terms(sc)))
