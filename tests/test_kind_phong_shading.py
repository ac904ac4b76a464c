"""Tests of the exercise kind ``phong-shading`` (docs/conventions.md §1, §7). The values are
worked out by hand in the comments, exactly with fractions, or with sympy."""

from __future__ import annotations

import math
from fractions import Fraction as F  # noqa: N817

import pytest
import sympy

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.sheets.sheet import generate

K = get_kind("phong-shading")

# a = (0,0), b = (4,0), c = (0,4); pixel (0,0), centre (0.5, 0.5): λ_b = 0.5/4 = 1/8,
# λ_c = 1/8, λ_a = 3/4. N_a = (0,0,1), N_b = (3/5,0,4/5), N_c = (0,3/5,4/5):
# n = 3/4·N_a + 1/8·N_b + 1/8·N_c = (3/40, 3/40, 3/4 + 1/10 + 1/10) = (3/40, 3/40, 19/20),
# |n|² = (9 + 9 + 1444)/1600 = 1462/1600, so N = (3, 3, 38)/√1462.
# l = (0,3,4), L = (0, 0.6, 0.8): N·L = (9 + 152)/(5·√1462) = 32.2/√1462 ≈ 0.842095.
DIFFUSE = {
    "triangle": [[0, 0], [4, 0], [0, 4]],
    "pixel": [0, 0],
    "normals": [[0, 0, 1], ["0.6", 0, "0.8"], [0, "0.6", "0.8"]],
    "light": [0, 3, 4],
    "term": "diffuse",
    "reflectance": {"diffuse": [0.8, 0.6, 0.2]},
}
COS = 32.2 / math.sqrt(1462)
RD = (0.8, 0.6, 0.2)


@pytest.fixture
def diffuse():
    return K.validate(DIFFUSE)


def test_diffuse_key(diffuse):
    exp = K.expected(diffuse)
    for got, r in zip(exp.values, RD, strict=True):
        assert got == pytest.approx(r * COS, rel=1e-15)
    assert K.check(diffuse, "0.674 0.505 0.168", "en").correct  # 0.8·0.842095 = 0.67368
    assert K.check(diffuse, exp.canonical("de"), "de").correct


def test_diffuse_mistakes(diffuse):
    # not renormalised: n·L = 3/40·0.6 + 19/20·0.8 = 0.045 + 0.76 = 0.805, times r_d. With no
    # corner facing away this is also the Gouraud value: 3/4·0.8 + 1/8·0.64 + 1/8·1 = 0.805
    # (N_b·L = 0.64, N_c·L = 0.36 + 0.64 = 1), so the answer names both mistakes.
    res = K.check(diffuse, "0.644 0.483 0.161", "en")
    assert set(res.candidates) == {"normal-not-renormalized", "colors-interpolated"}
    assert res.score == 0 and not res.correct
    # the face normal (0,0,1) gives N·L = 0.8: r_d·0.8 = (0.64, 0.48, 0.16); the nearest
    # corner a has the same normal, and the pixel's corner (0, 0) is the corner a (weights
    # (1, 0, 0)), so all three are named
    res = K.check(diffuse, "0.64 0.48 0.16", "en")
    assert set(res.candidates) == {"face-normal", "nearest-vertex-normal", "pixel-corner"}
    assert "several" in res.feedback
    # L not normalised: |l| = 5, so 5·N·L = 161/√1462 ≈ 4.2105, times r_d
    res = K.check(diffuse, "3.369 2.526 0.842", "en")
    assert res.candidates == ("light-not-normalized",)


def test_diffuse_steps_and_follow_through(diffuse):
    steps = {st.name: st for st in K.steps(diffuse)}
    assert list(steps) == ["lam", "n", "N", "cos", "answer"]
    assert steps["lam"].key == (F(3, 4), F(1, 8), F(1, 8))
    assert steps["n"].key == (F(3, 40), F(3, 40), F(19, 20))
    root = math.sqrt(1462)
    assert steps["N"].key == pytest.approx((3 / root, 3 / root, 38 / root), rel=1e-15)
    assert steps["cos"].key[0] == pytest.approx(COS, rel=1e-15)
    # the interpolated normal given as N: the named mistake at that step
    res = K.check_step(diffuse, "N", "0.075 0.075 0.95", "en")
    assert res.code == "normal-not-renormalized"
    # a slip in n = (0.075, 0.075, 0.9) (two of three right) normalised correctly:
    # (3, 3, 36)/40 ∝ (1, 1, 12), so N = (1, 1, 12)/√146 — follow-through
    given = {"n": [F(3, 40), F(3, 40), F(9, 10)]}
    r = math.sqrt(146)
    text = f"{1 / r:.3f} {1 / r:.3f} {12 / r:.3f}"
    res = K.check_step(diffuse, "N", text, "en", given=given)
    assert res.correct and res.basis == ("follow-through",) * 3
    # from n = (0.1, 0.1, 0.9) (nothing right, a third off): no evidence, no follow-through
    r = math.sqrt(83)
    text = f"{1 / r:.3f} {1 / r:.3f} {9 / r:.3f}"
    bad = {"n": [F(1, 10), F(1, 10), F(9, 10)]}
    assert not K.check_step(diffuse, "N", text, "en", given=bad).correct


# The same triangle with the Phong highlight: e = (0,−3,4), m = 2, r_s = 0.5.
# R·E = (2(n·l)(n·e)/(n·n) − l·e)/(|l||e|) with n ∝ (3,3,38): n·l = 161, n·e = −9 + 152 = 143,
# n·n = 1462, l·e = −9 + 16 = 7, |l||e| = 25: R·E = (46046/1462 − 7)/25 = 17906/18275.
# Without the normalisation (n = (3/40, 3/40, 19/20)): (2·161·143/1600 − 7)/25 = 17423/20000.
# Gouraud: a: R = 1.6·N_a − L = (0, −0.6, 0.8) = E, R·E = 1 → 0.5;
#          b: N·L = 0.64, R = 1.28·(0.6, 0, 0.8) − L = (0.768, −0.6, 0.224), R·E = 0.5392;
#          c: N·L = 1, R = (0, 0.6, 0.8), R·E = −0.36 + 0.64 = 0.28;
#          3/4·0.5 + 1/8·0.5·0.5392² + 1/8·0.5·0.28² = 0.39807104.
SPECULAR = {
    **{k: v for k, v in DIFFUSE.items() if k != "reflectance"},
    "observer": [0, -3, 4],
    "term": "specular",
    "reflectance": {"specular": [0.5, 0.5, 0.5]},
    "shininess": 2,
    "ask": "compare",
}


def test_specular_compare_exact():
    p = K.validate(SPECULAR)
    phong = F(1, 2) * F(17906, 18275) ** 2
    gouraud = F("0.39807104")
    assert K.expected(p).values == (phong,) * 3 + (gouraud,) * 3
    wrong = {m.code: m.values for m in K.misconceptions(p)}
    assert (
        wrong["normal-not-renormalized"] == (F(1, 2) * F(17423, 20000) ** 2,) * 3 + (gouraud,) * 3
    )
    assert wrong["phong-gouraud-swapped"] == (gouraud,) * 3 + (phong,) * 3
    assert wrong["no-exponent"][:3] == (F(1, 2) * F(17906, 18275),) * 3
    # a Phong part that forgot the normalisation keeps the credit of the right Gouraud part
    raw = float(F(1, 2) * F(17423, 20000) ** 2)
    res = K.check(p, f"{raw:.3f} " * 3 + "0.398 0.398 0.398", "en")
    assert res.code == "normal-not-renormalized" and res.score == 0.5


def test_generated_keys_against_sympy():
    for seed in range(0, 200, 7):
        p = generate("phong-shading", seed).params
        r = lambda v: sympy.Rational(str(v))  # noqa: E731
        tri = [(r(x), r(y)) for x, y in p["triangle"]]
        cx, cy = (sympy.Rational(2 * c + 1, 2) for c in p["pixel"])
        (ax, ay), (bx, by), (qx, qy) = tri
        area = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax)
        lb = ((cx - ax) * (qy - ay) - (cy - ay) * (qx - ax)) / area
        lc = ((bx - ax) * (cy - ay) - (by - ay) * (cx - ax)) / area
        normals = [sympy.Matrix([r(c) for c in v]) for v in p["normals"]]
        n = (1 - lb - lc) * normals[0] + lb * normals[1] + lc * normals[2]
        N = n / n.norm()
        L = sympy.Matrix(p["light"]) / sympy.Matrix(p["light"]).norm()
        term = p["term"]
        k = [r(c) for c in p["reflectance"][term]]
        if term == "diffuse":
            f = sympy.Max(N.dot(L), 0)
        else:
            E = sympy.Matrix(p["observer"]) / sympy.Matrix(p["observer"]).norm()
            c = (2 * N.dot(L) * N - L).dot(E)
            f = sympy.Max(c, 0) ** p["shininess"] if N.dot(L) > 0 else 0
        want = [float(kk * f) for kk in k]
        got = [float(v) for v in K.expected(p).values[:3]]
        assert got == pytest.approx(want, rel=1e-12, abs=1e-15), seed


def test_validation_names_the_field():
    cases = [
        ({**DIFFUSE, "normals": [[0, 0, 0], [0, 0, 1], [0, 0, 1]]}, "normals[0]"),
        (
            {
                **DIFFUSE,
                "normals": [[0, 0, 2], [1, 1, 0], [0, 0, 1]],
                "vertex_normals": "normalised",
            },
            "normals[1]",
        ),  # |N_b| = √2: not exact once normalised
        ({**DIFFUSE, "vertex_normals": "renormalised"}, "vertex_normals"),
        ({**DIFFUSE, "pixel": [3, 3]}, "pixel"),
        ({**DIFFUSE, "term": "ambient"}, "term"),
        ({**DIFFUSE, "light": [0, 0, 0]}, "light"),
        ({**DIFFUSE, "shininess": 4}, "shininess"),
        ({**DIFFUSE, "reflectance": {"specular": [1, 1, 1]}}, "specular"),
        ({**SPECULAR, "observer": None}, "observer"),
        ({**SPECULAR, "shininess": 200}, "shininess"),
        ({**DIFFUSE, "ask": "both"}, "ask"),
        ({**DIFFUSE, "eye": [0, 0, 1]}, "eye"),
    ]
    for params, field in cases:
        with pytest.raises(SheetError) as err:
            K.validate(params, exercise="ps")
        assert err.value.field == field, (params, err.value)


def test_statement_and_solution(diffuse):
    de, en = K.statement(diffuse, "de"), K.statement(diffuse, "en")
    assert "Phong-Shading" in de.text and "diffusen" in de.text and "(0,5; 0,5)" in de.text
    assert "Phong shading" in en.text and "diffuse term" in en.text
    sol = K.explain(diffuse, "en")
    assert sol.steps[1].exact == "(0.075, 0.075, 0.95)"  # = (3/40, 3/40, 19/20)
    assert "|n|² = 0.91375" in sol.steps[2].substitution  # 1462/1600
    assert K.check(diffuse, sol.answer_decimal, "en").verdict is Verdict.CORRECT
    assert "without normalising" in sol.steps[2].note


@pytest.mark.parametrize("how", ["as-given", "normalised"])
def test_vertex_normals_of_any_length(how):
    """Issue 25: normals of length 2 (and 2·(0.6, 0, 0.8)), worked with sympy: as given,
    n = Σ λ_k N_k; normalised first, n = Σ λ_k N_k/|N_k|; then N = n/|n| and
    r_d · max(N·L, 0). λ at (0.5, 0.5) in (0,0), (4,0), (0,4): (3/4, 1/8, 1/8)."""
    normals = [[0, 0, 2], ["1.2", 0, "1.6"], [0, "0.6", "0.8"]]
    p = K.validate({**DIFFUSE, "normals": normals, "vertex_normals": how})
    lam = [sympy.Rational(3, 4), sympy.Rational(1, 8), sympy.Rational(1, 8)]
    vs = [sympy.Matrix([sympy.Rational(str(c)) for c in nk]) for nk in normals]
    if how == "normalised":
        vs = [v / v.norm() for v in vs]
    n = sum((w * v for w, v in zip(lam, vs, strict=True)), sympy.zeros(3, 1))
    L = sympy.Matrix([0, 3, 4]) / 5
    cos = (n / n.norm()).dot(L)
    want = [float(sympy.Rational(str(r)) * cos) for r in RD]
    assert [float(v) for v in K.expected(p).values] == pytest.approx(want, rel=1e-15)
    text = K.statement(p, "en").text
    assert ("each is normalised first" in text) == (how == "normalised")
    assert "interpolated as given" in text or how == "normalised"
