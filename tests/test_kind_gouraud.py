"""Tests of the exercise kind ``gouraud`` (docs/conventions.md §4, §7) and of
cgtutor.math.interpolation. Every value below is worked out by hand in the comments (or with
fractions), independently of the kind's code."""

from __future__ import annotations

import math
import random
from decimal import Decimal, getcontext
from fractions import Fraction as F  # noqa: N817

import pytest
import sympy

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.math import interpolation as ip
from cgtutor.sheets.sheet import generate

K = get_kind("gouraud")

# a = (8,6), b = (6,8), c = (1,4); pixel (4,5), centre x = (4.5, 5.5)
PLAIN = {
    "triangle": [[8, 6], [6, 8], [1, 4]],
    "pixel": [4, 5],
    "colors": [[0.9, 0.3, 0.2], [0.5, 0.4, 0.4], [0.3, 0.5, 1]],
}
# Scan line y = 5.5. Sorted by y: c (4), a (6), b (8): the long edge c→b, and since 5.5 < 6
# the short edge c→a.
#   c→b: s = (5.5 − 4)/(8 − 4) = 3/8, x = 1 + 3/8·5 = 2.875 (left end),
#        C_L = 5/8·(0.3, 0.5, 1) + 3/8·(0.5, 0.4, 0.4) = (0.375, 0.4625, 0.775)
#   c→a: s = (5.5 − 4)/(6 − 4) = 3/4, x = 1 + 3/4·7 = 6.25 (right end),
#        C_R = 1/4·(0.3, 0.5, 1) + 3/4·(0.9, 0.3, 0.2) = (0.75, 0.35, 0.4)
#   t = (4.5 − 2.875)/(6.25 − 2.875) = 1.625/3.375 = 13/27
#   C = 14/27·C_L + 13/27·C_R: R = (5.25 + 9.75)/27 = 5/9, G = (6.475 + 4.55)/27 = 49/120,
#       B = (10.85 + 5.2)/27 = 107/180.
# Barycentric: A(a,b,c) = ½((6−8)(4−6) − (8−6)(1−8)) = 9; A(x,b,c) = ½(1.5·(−1.5) − 2.5·(−3.5))
# = 3.25, A(a,x,c) = ½((−3.5)(−2) − (−0.5)(−7)) = 1.75, A(a,b,x) = 4: λ = (13/36, 7/36, 4/9).
KEY = (F(5, 9), F(49, 120), F(107, 180))


@pytest.fixture
def plain():
    return K.validate(PLAIN)


def test_plain_key_by_scanline_and_by_weights(plain):
    assert plain["method"] == "scanline" and plain["colors"][0] == ["0.9", "0.3", "0.2"]
    assert K.expected(plain).values == KEY
    tri = [(F(8), F(6)), (F(6), F(8)), (F(1), F(4))]
    x = (F(9, 2), F(11, 2))
    assert ip.barycentric(*tri, x) == (F(13, 36), F(7, 36), F(4, 9))
    cols = [
        (F("0.9"), F("0.3"), F("0.2")),
        (F("0.5"), F("0.4"), F("0.4")),
        (F("0.3"), F("0.5"), F(1)),
    ]
    res = ip.scanline_interpolate(tri, cols, x)
    assert (res.left.x, res.right.x, res.t) == (F(23, 8), F(25, 4), F(13, 27))
    assert res.left.value == (F(3, 8), F(37, 80), F(31, 40))
    assert res.right.value == (F(3, 4), F(7, 20), F(2, 5))
    assert res.value == KEY
    for text in ("5/9 49/120 107/180", "0.556 0.408 0.594", "0,556; 0,408; 0,594"):
        assert K.check(plain, text, "de").verdict is Verdict.CORRECT, text


@pytest.mark.parametrize(
    ("answer", "code"),
    [
        # t·C_L + (1 − t)·C_R: R = (13·0.375 + 14·0.75)/27 = 15.375/27 = 0.5694…,
        # G = (13·0.4625 + 14·0.35)/27 = 10.9125/27 = 0.4042, B = (10.075 + 5.6)/27 = 0.5806
        ("0.569 0.404 0.581", "scanline-weights-swapped"),
        # areas without the division: 3.25·C_a + 1.75·C_b + 4·C_c = (5, 3.675, 5.35)
        ("5 3.675 5.35", "weights-not-normalized"),
        # nearest corner: |x − b|² = 1.5² + 2.5² = 8.5 < 12.5 (a), 14.5 (c)
        ("0.5 0.4 0.4", "nearest-vertex"),
        # the span ended at the middle corner a = (8, 6) instead of on the edge c→a:
        # t = (4.5 − 2.875)/(8 − 2.875) = 13/41, C = 28/41·C_L + 13/41·C_a
        # = ((10.5 + 11.7)/41, (12.95 + 3.9)/41, (21.7 + 2.6)/41)
        ("0.541 0.411 0.593", "wrong-edge-pair"),
        # the mean of the corners: (1.7, 1.2, 1.6)/3
        ("0.567 0.4 0.533", "average-of-vertices"),
    ],
)
def test_plain_mistakes_are_named(plain, answer, code):
    res = K.check(plain, answer, "en")
    assert res.code == code and not res.correct, res
    assert res.feedback == K.message(code, "en")
    assert "5/9" not in res.feedback and "0.556" not in res.feedback


def test_steps_scanline_with_follow_through(plain):
    steps = K.steps(plain)
    assert [st.name for st in steps] == ["CL", "CR", "t", "answer"]
    assert steps[2].key == (F(13, 27),)
    assert K.check_step(plain, "t", "13/27", "en").correct
    res = K.check_step(plain, "t", "14/27", "en")
    assert res.code == "scanline-weights-swapped"
    # a slip in the left end (0.4, 0.45, 0.8) (each within 7 % of (0.375, 0.4625, 0.775)),
    # then the right scan-line blend of it:
    # 14/27·(0.4, 0.45, 0.8) + 13/27·(0.75, 0.35, 0.4) = (15.35, 10.85, 16.4)/27
    given = {"CL": [F(2, 5), F(9, 20), F(4, 5)]}
    text = " ".join(f"{v:.4f}" for v in (15.35 / 27, 10.85 / 27, 16.4 / 27))
    res = K.check_step(plain, "answer", text, "en", given=given)
    assert res.correct and "follow" in res.feedback.lower()
    # a left end with nothing right and G 14 % off (0.4, 0.4, 0.8) is no evidence
    given = {"CL": [F(2, 5), F(2, 5), F(4, 5)]}
    text = " ".join(f"{v:.4f}" for v in (15.35 / 27, 10.15 / 27, 16.4 / 27))
    assert not K.check_step(plain, "answer", text, "en", given=given).correct


def test_barycentric_method_steps():
    p = K.validate({**PLAIN, "method": "barycentric"})
    steps = K.steps(p)
    assert [st.name for st in steps] == ["lam", "answer"]
    assert steps[0].key == (F(13, 36), F(7, 36), F(4, 9))
    # the areas undivided (3.25, 1.75, 4) are named at the step
    assert K.check_step(p, "lam", "3.25 1.75 4", "en").code == "weights-not-normalized"
    sol = K.explain(p, "de")
    assert "13/36, 7/36, 4/9" in sol.steps[0].exact


# The highlight Gouraud misses. Corners around the centroid (2.5, 2.5), the centre of pixel
# (2, 2): λ = (1/3, 1/3, 1/3). l = e = (0, 0, 1), m = 2, r_d = r_s = 0.5 (white light).
#   a, b: N = (±3/5, 0, 4/5): N·L = 4/5, R = 2·(4/5)·N − L = (±24/25, 0, 7/25), R·E = 7/25,
#         C = 0.5·4/5 + 0.5·(7/25)² = 2/5 + 49/1250 = 549/1250
#   c:    N = (0, 0, 1): C = 0.5 + 0.5 = 1
#   Gouraud: (2·549/1250 + 1)/3 = 2348/3750 = 1174/1875
#   Phong: n = (0, 0, 13/15) → N = (0, 0, 1): 0.5 + 0.5 = 1; Δ = 1 − 1174/1875 = 701/1875
#   without the normalisation: 0.5·13/15 + 0.5·((2·(13/15)² − 1))² = 13/30 + 0.5·(113/225)²
HIGHLIGHT = {
    "triangle": [["0.5", "0.5"], ["6.5", "0.5"], ["0.5", "6.5"]],
    "pixel": [2, 2],
    "normals": [["0.6", 0, "0.8"], ["-0.6", 0, "0.8"], [0, 0, 1]],
    "light": [0, 0, 1],
    "observer": [0, 0, 1],
    "reflectance": {"diffuse": [0.5, 0.5, 0.5], "specular": [0.5, 0.5, 0.5]},
    "shininess": 2,
    "ask": "both",
}


def test_highlight_key_and_mistakes():
    p = K.validate(HIGHLIGHT)
    g, d = F(1174, 1875), F(701, 1875)
    assert K.expected(p).values == (g, g, g, d, d, d)
    steps = {st.name: st for st in K.steps(p)}
    assert steps["Ca"].key == (F(549, 1250),) * 3 and steps["Cc"].key == (F(1),) * 3
    assert steps["P"].key == (F(1),) * 3
    raw = F(13, 30) + F(1, 2) * F(113, 225) ** 2
    wrong = {m.code: m.values for m in K.misconceptions(p)}
    assert wrong["normal-not-renormalized"] == (g, g, g, raw - g, raw - g, raw - g)
    assert wrong["difference-reversed"][3:] == (-d, -d, -d)
    res = K.check(p, f"{float(g):.3f} " * 3 + f"{float(-d):.3f} " * 3, "en")
    assert res.code == "difference-reversed" and res.score == 0.5  # the Gouraud part counts


def test_generated_highlights_sit_at_the_centre():
    """In every generated highlight variant R·E = 1 at the pixel (the highlight's peak, checked
    with sympy), and no corner comes closer than the pixel: Gouraud misses the peak."""
    seen = 0
    for seed in range(300):
        p = generate("gouraud", seed).params
        if "normals" not in p:
            continue
        seen += 1
        tri = [tuple(sympy.Rational(str(c)) for c in v) for v in p["triangle"]]
        cx = sum(v[0] for v in tri) / 3
        cy = sum(v[1] for v in tri) / 3
        assert (cx, cy) == (
            sympy.Rational(2 * p["pixel"][0] + 1, 2),
            sympy.Rational(2 * p["pixel"][1] + 1, 2),
        )
        normals = [sympy.Matrix([sympy.Rational(str(c)) for c in v]) for v in p["normals"]]
        n = (normals[0] + normals[1] + normals[2]) / 3
        N = n / n.norm()
        L = sympy.Matrix(p["light"]) / sympy.Matrix(p["light"]).norm()
        E = sympy.Matrix(p["observer"]) / sympy.Matrix(p["observer"]).norm()
        R = 2 * N.dot(L) * N - L
        assert sympy.simplify(R.dot(E) - 1) == 0, seed
        for nk in normals:
            rk = 2 * nk.dot(L) * nk - L
            assert float(rk.dot(E)) < 1, seed
    assert seen > 50


def test_validation_names_the_field(plain):
    cases = [
        ({**PLAIN, "pixel": [9, 9]}, "pixel"),
        ({**PLAIN, "triangle": [[0, 0], [1, 1], [2, 2]]}, "triangle"),
        ({**PLAIN, "colors": [[1, 0, 0], [0, 1, 0]]}, "colors"),
        ({**PLAIN, "colors": [[1, 0, -1001], [0, 1, 0], [0, 0, 1]]}, "colors[0][2]"),
        # (0, 5), (0, 0), (5, 5): the centre (2.5, 2.5) lies on the diagonal, which the
        # top-left rule gives to (0, 0), (5, 0), (5, 5) (docs/conventions.md §3)
        ({**PLAIN, "triangle": [[0, 5], [0, 0], [5, 5]], "pixel": [2, 2]}, "pixel"),
        ({**PLAIN, "method": "zigzag"}, "method"),
        ({**PLAIN, "colour": 1}, "colour"),
        ({**HIGHLIGHT, "normals": [[1, 1, 0], [0, 0, 1], [0, 0, 1]]}, "normals[0]"),
        ({**HIGHLIGHT, "ask": "all"}, "ask"),
        ({**HIGHLIGHT, "shininess": 1.5}, "shininess"),
        ({**HIGHLIGHT, "colors": PLAIN["colors"]}, "colors"),
    ]
    for params, field in cases:
        with pytest.raises(SheetError) as err:
            K.validate(params, exercise="ex1")
        assert err.value.field == field, (params, err.value)
        assert "ex1" in str(err.value)


def test_statement_and_solution_in_both_languages(plain):
    de, en = K.statement(plain, "de"), K.statement(plain, "en")
    assert "Scanline" in de.text and "(4,5; 5,5)" in de.text and "Gouraud" in de.text
    assert "scan line" in en.text and "(4.5, 5.5)" in en.text
    assert "Nachkommastellen" in de.answer_format and "decimal places" in en.answer_format
    sol = K.explain(plain, "en")
    assert sol.answer_exact == "5/9 49/120 107/180"
    assert "13/27" in sol.steps[2].substitution
    assert K.check(plain, sol.answer_decimal, "en").correct
    h = K.validate(HIGHLIGHT)
    assert "Glanzlicht" in K.explain(h, "de").steps[-2].note


# -- cgtutor.math.interpolation --------------------------------------------------------------


def test_scanline_equals_barycentric_on_random_triangles():
    rng = random.Random(7)
    done = 0
    while done < 300:
        tri = [(F(rng.randint(0, 40), 4), F(rng.randint(0, 40), 4)) for _ in range(3)]
        if ip.edge_function(*tri) == 0:
            continue
        x = (F(2 * rng.randint(0, 9) + 1, 2), F(2 * rng.randint(0, 9) + 1, 2))
        lam = ip.barycentric(*tri, x)
        if any(w <= 0 for w in lam):
            continue
        vals = [(F(rng.randint(0, 10), 10),) for _ in range(3)]
        assert ip.scanline_interpolate(tri, vals, x).value == ip.combine(lam, vals)
        done += 1


def test_sqrt_float_is_correctly_rounded():
    getcontext().prec = 60
    rng = random.Random(3)
    for _ in range(500):
        p, q = rng.randint(1, 10**12), rng.randint(1, 10**12)
        assert ip.sqrt_float(F(p, q)) == float((Decimal(p) / Decimal(q)).sqrt())
    assert ip.sqrt_float(F(2)) == math.sqrt(2)
    assert ip.Surd(F(1, 2), F(4)).value() == F(1)  # ½·√4 is exact


def test_golden_seeds():
    for seed in (1, 3):
        ex = generate("gouraud", seed)
        exp = K.expected(ex.params)
        assert K.check(ex.params, exp.canonical("de"), "de").correct
    # gouraud@1 is the plain exercise above, generated
    assert generate("gouraud", 1).params == K.validate(PLAIN)


def test_negative_colours_and_a_centre_on_an_edge():
    """Issue 25: colours −1000 … 1000; the centre (2.5, 2.5) on the diagonal a–c of
    (0, 0), (5, 0), (5, 5), which the top-left rule gives to this triangle (15 pixels, the
    diagonal's five included; docs/conventions.md §3): λ = (½, 0, ½), so the colour is
    ½·(−1, 0, 0.5) + ½·(0, 0, 1) = (−0.5, 0, 0.75)."""
    p = K.validate({"triangle": [[0, 0], [5, 0], [5, 5]], "pixel": [2, 2],
                    "colors": [[-1, 0, "0.5"], [0, 1, 0], [0, 0, 1]]})  # fmt: skip
    assert K.expected(p).values == (F(-1, 2), F(0), F(3, 4))
    sol = K.explain(p, "en")
    assert any("top-left rule" in c for c in (*sol.conventions, *(s.note for s in sol.steps)))
    assert K.check(p, "-0.5 0 0.75", "en").correct
    # the same pixel of the neighbour (0, 5), (0, 0), (5, 5) is refused: no fragment there
    with pytest.raises(SheetError) as err:
        K.validate({**p, "triangle": [[0, 5], [0, 0], [5, 5]]}, exercise="g")
    assert err.value.field == "pixel" and "top-left" in str(err.value)
