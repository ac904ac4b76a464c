"""Tests of the exercise kind ``lod`` (docs/conventions.md §6: λ = log2 ρ, ρ the larger footprint;
OpenGL 4.6 §8.14.3 for the levels). Expected values are worked by hand below, λ with sympy."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict
from cgtutor.kinds.lod import KIND
from cgtutor.math import mipmap as mm

# 256×256 texels on 100×192 pixels, coordinates up to (2, 3):
#   ∂u/∂x = 256·2/100 = 512/100 = 128/25 = 5.12,  ∂v/∂y = 256·3/192 = 768/192 = 4
#   ρ = max(5.12, 4) = 128/25;  λ = log2(5.12) = 2.3561…  (2² = 4 ≤ 5.12 < 8 = 2³)
#   NEAREST: ⌈2.356 + ½⌉ − 1 = ⌈2.856⌉ − 1 = 2;  LINEAR: levels 2 and 3, w = 0.3561…
EXAMPLE = {"texture": [256, 256], "quad": [100, 192], "repeat": [2, 3]}

#: λ and the LINEAR weight of the key against sympy's 30-digit log2 rounded once: the key's
#: float log2 is within an ulp or two; 1e-14 is ≈ 20 ulps at λ ≈ 2.4.
LAMBDA_ABS = 1e-14
#: The key's exact ρ against mipmap.scale_factor on the float derivatives (each rounded once,
#: then a maximum): a few ulps.
RHO_REL = 1e-15
#: λ and the weight from the exact ρ against math.log2 of the float ρ: log2 turns ρ's relative
#: error δ into an absolute error δ/ln 2 of λ (a few 1e-16); 1e-12 is loose on purpose, since
#: the level decisions next to it are compared exactly.
LAMBDA_FLOAT_ABS = 1e-12


def _lam(num: int, den: int) -> float:
    return float(sympy.log(sympy.Rational(num, den), 2).evalf(30))


def test_example_by_hand():
    exp = KIND.expected(KIND.validate(EXAMPLE))
    rho, lam, d, d1, d2, w = exp.values
    assert rho == Fraction(128, 25)
    assert lam == pytest.approx(_lam(128, 25), abs=LAMBDA_ABS)
    assert (d, d1, d2) == (2, 2, 3)
    assert w == pytest.approx(_lam(128, 25) - 2, abs=LAMBDA_ABS)
    assert exp.canonical("de") == "5,12; 2,36; 2,00; 2,00; 3,00; 0,36"
    for text in ("5,12; 2,36; 2; 2; 3; 0,36", "128/25, 2.36, 2, 2, 3, 0.36"):
        lang = "de" if ";" in text else "en"
        assert KIND.check(EXAMPLE, text, lang).verdict is Verdict.CORRECT, text


@pytest.mark.parametrize(
    ("params", "key"),
    [
        # ρ = 256/64 = 4 exactly: λ = 2, NEAREST ⌈2.5⌉ − 1 = 2, LINEAR levels 2 and 3, w = 0
        ({"texture": [256, 256], "quad": [64, 64]}, (4, 2, 2, 2, 3, 0)),
        # magnification: ρ = 64/256 = 1/4, λ = −2: the base level only
        ({"texture": [64, 64], "quad": [256, 256]}, (Fraction(1, 4), -2, 0, 0, 0, 0)),
        # ρ = 16·4/1 = 64 (λ = 6) beyond the last level q = log2 16 = 4: level 4, no blend
        ({"texture": [16, 16], "quad": [1, 1], "repeat": [4, 4]}, (64, 6, 4, 4, 4, 0)),
        # ρ = 4/3, λ = 0.415 ≤ ½: NEAREST takes level 0; LINEAR blends 0 and 1 by 0.415
        ({"texture": [4, 4], "quad": [3, 3]}, (Fraction(4, 3), _lam(4, 3), 0, 0, 1, _lam(4, 3))),
        # non-square texture 512×128 on 64×64: ρ = max(8, 2) = 8, q = 9
        ({"texture": [512, 128], "quad": [64, 64]}, (8, 3, 3, 3, 4, 0)),
    ],
)
def test_boundaries_by_hand(params, key):
    exp = KIND.expected(KIND.validate(params))
    assert exp.values[0] == key[0] and exp.values[2:5] == key[2:5]
    assert exp.values[1] == pytest.approx(key[1], abs=LAMBDA_ABS)
    assert exp.values[5] == pytest.approx(key[5], abs=LAMBDA_ABS)


@settings(max_examples=300, deadline=None)
@given(
    st.sampled_from([1, 2, 4, 16, 64, 256, 1024, 8192]),
    st.sampled_from([1, 2, 8, 128, 4096]),
    st.integers(1, 8192),
    st.integers(1, 8192),
    st.fractions(min_value=Fraction(1, 64), max_value=1024, max_denominator=64),
    st.fractions(min_value=Fraction(1, 64), max_value=1024, max_denominator=64),
)
def test_levels_agree_with_select_mip_and_scale_factor(w, h, px, py, s, t):
    params = KIND.validate({"texture": [w, h], "quad": [px, py], "repeat": [str(s), str(t)]})
    rho, lam, d, d1, d2, weight = KIND.expected(params).values
    rho_f = mm.scale_factor(float(w * s / px), 0.0, 0.0, float(h * t / py))
    assert float(rho) == pytest.approx(rho_f, rel=RHO_REL)
    q = mm.level_count(w, h) - 1
    lam_f = math.log2(rho_f)
    assert lam == pytest.approx(lam_f, abs=LAMBDA_FLOAT_ABS)
    near = mm.select_mip(lam_f, q + 1, "nearest")
    lin = mm.select_mip(lam_f, q + 1, "linear")
    assert d == near.level0
    assert (d1, d2) == (lin.level0, lin.level1)
    assert weight == pytest.approx(lin.weight, abs=LAMBDA_FLOAT_ABS)


def test_misconceptions_are_the_mistakes():
    codes = {m.code: m.values for m in KIND.misconceptions(KIND.validate(EXAMPLE))}
    # pixels per texel: ρ' = 25/128, λ' = −2.356 → magnification, level 0
    assert codes["rho-inverted"][0] == Fraction(25, 128) and codes["rho-inverted"][2:5] == (0, 0, 0)
    # the texture once, not 2 × 3 times: ρ' = max(256/100, 256/192) = 2.56
    assert codes["repeat-ignored"][0] == Fraction(64, 25)
    # the smaller footprint: ρ' = 4, λ' = 2
    assert codes["min-footprint"][:2] == (4, 2)
    # the weight of the finer level: 1 − 0.356
    assert codes["weight-reversed"][5] == pytest.approx(1 - (_lam(128, 25) - 2), abs=LAMBDA_ABS)
    # λ taken as ρ itself (5.12): NEAREST ⌈5.62⌉ − 1 = 5, LINEAR levels 5 and 6, w = 0.12
    assert codes["lambda-not-log"][1:5] == (5.12, 5, 5, 6)
    # λ's fraction 0.356 < ½: truncating gives the same NEAREST level, so it is not offered
    assert "nearest-truncated" not in codes
    res = KIND.check(EXAMPLE, "2,56; 1,36; 1; 1; 2; 0,36", "de")
    assert res.code == "repeat-ignored" and res.verdict is Verdict.PARTIAL


def test_nearest_truncated_when_the_fraction_exceeds_a_half():
    # 128·4/80 = 6.4 > 128/192: ρ = 32/5, λ = log2 6.4 = 2.678: NEAREST ⌈3.178⌉ − 1 = 3, not 2
    params = KIND.validate({"texture": [128, 128], "quad": [80, 192], "repeat": [4, 1]})
    exp = KIND.expected(params)
    assert exp.values[2] == 3
    res = KIND.check(params, "6,4; 2,68; 2; 2; 3; 0,68", "de")
    assert res.code == "nearest-truncated"


@pytest.mark.parametrize(
    ("params", "fld"),
    [
        ({"texture": [100, 100], "quad": [10, 10]}, "texture[0]"),
        ({"texture": [64, 64], "quad": [0, 10]}, "quad[0]"),
        ({"texture": [64, 64], "quad": [10, 10], "repeat": [0, 1]}, "repeat[0]"),
        ({"texture": [64, 64], "quad": [10, 10], "zoom": 2}, "zoom"),
        ({"texture": [64], "quad": [10, 10]}, "texture"),
        ({"quad": [10, 10]}, "texture"),
    ],
)
def test_validation_names_the_field(params, fld):
    with pytest.raises(SheetError) as e:
        KIND.validate(params, exercise="x")
    assert e.value.field == fld


def test_statement_and_solution_in_both_languages():
    params = KIND.validate(EXAMPLE)
    de, en = KIND.statement(params, "de"), KIND.statement(params, "en")
    assert "256 × 256 Texeln" in de.text and "100 × 192 Pixeln" in de.text and "(2; 3)" in de.text
    assert "GL_LINEAR_MIPMAP_LINEAR" in en.text and "(2, 3)" in en.text
    sol = KIND.explain(params, "en")
    assert sol.answer_exact == "128/25, log₂(128/25), 2, 2, 3, log₂(128/25) − 2"
    assert KIND.check(params, sol.answer_decimal, "en").verdict is Verdict.CORRECT
    assert any("max(128/25, 4)" in s.substitution for s in sol.steps)
