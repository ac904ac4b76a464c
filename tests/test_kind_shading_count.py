"""Tests for the exercise kind ``shading-count`` (docs/conventions.md §2, §3)."""

from __future__ import annotations

import os

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict, distinct_misconceptions
from cgtutor.sheets.sheet import generate

#: The generator's shares over these seeds (the full depth: 1,000; the quick depth: 250, the
#: same bounds).
GEN_SEEDS = range(1000 if os.environ.get("CGTUTOR_TEST_DEPTH") == "full" else 250)

K = get_kind("shading-count")
SLIDES = {"triangle": [[1, 1], [12, 3], [4, 14]], "viewport": [16, 16]}


def _key(params):
    return tuple(int(v) for v in K.expected(K.validate(params)).values)


# -- answer keys -----------------------------------------------------------------------------
def test_slides_triangle_is_1_3_69():
    # flat 1, Gouraud 3 (one per vertex), Phong 69 covered pixels (Mesa, docs/conventions.md §3).
    p = K.validate(SLIDES)
    assert _key(p) == (1, 3, 69)
    for text in ("1 3 69", "1, 3, 69", "1; 3; 69"):
        assert K.check(p, text, "en").verdict is Verdict.CORRECT
    exp = K.expected(p)
    assert exp.integer and exp.labels == ("Flat", "Gouraud", "Phong")
    assert K.check(p, exp.canonical("de"), "de").correct


@pytest.mark.parametrize(
    ("triangle", "viewport", "pixels"),
    [
        # Mesa values quoted from docs/conventions.md §3.
        ([[0, 0], [5, 0], [5, 5]], [5, 5], 15),
        ([[0, 5], [0, 0], [5, 5]], [5, 5], 10),
        ([["0.5", "0.5"], ["6.5", "0.5"], ["0.5", "6.5"]], [8, 8], 21),
        ([[0.5, 6.5], [6.5, 6.5], [6.5, 0.5]], [8, 8], 15),
        # the same as exact fractions
        ([["1/2", "1/2"], ["13/2", "1/2"], ["1/2", "13/2"]], [8, 8], 21),
    ],
)
def test_mesa_values(triangle, viewport, pixels):
    assert _key({"triangle": triangle, "viewport": viewport}) == (1, 3, pixels)


def test_winding_does_not_matter():
    cw = {"triangle": [[1, 1], [4, 14], [12, 3]], "viewport": [16, 16]}
    assert _key(cw) == (1, 3, 69)


def test_triangle_outside_viewport_covers_nothing():
    # the triangle lies right of a 4×4 viewport: no fragment, Phong 0
    assert _key({"triangle": [[5, 0], [9, 0], [5, 4]], "viewport": [4, 4]}) == (1, 3, 0)


# -- misconceptions ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "code"),
    [
        ("1 1 69", "gouraud-once"),
        ("1 3 3", "phong-three"),
        ("1 3 1", "phong-once"),
        ("3 1 69", "swapped-gouraud-flat"),
        # bounding box [1, 12] × [1, 14]: centres i = 1..11 (11), j = 1..13 (13): 11·13 = 143
        ("1 3 143", "bbox-pixels"),
        # area = |11·13 − 3·2| / 2 = 137/2 = 68.5
        ("1 3 68.5", "area-as-pixels"),
        # the one centre on an edge, (2.5, 7.5) on c→a (x = 1 + 3·6.5/13 = 2.5), left out
        ("1 3 68", "ties-excluded"),
        # every pixel of the 16 × 16 viewport: 256
        ("1 3 256", "viewport-pixels"),
    ],
)
def test_slides_misconceptions(text, code):
    res = K.check(K.validate(SLIDES), text, "de")
    assert res.code == code
    assert res.verdict is not Verdict.CORRECT
    assert K.message(code, "de") and K.message(code, "en")
    assert "69" not in K.message(code, "de") + K.message(code, "en")


def test_viewport_pixels_costs_the_phong_count():
    # flat 1 and Gouraud 3 hold for every triangle (the null answer 1 3 0 gets them right:
    # "given away", they earn nothing), Phong 256 = 16·16 (every viewport pixel) instead of
    # 69: nothing of this triangle is right, 0
    res = K.check(K.validate(SLIDES), "1 3 256", "en")
    assert res.code == "viewport-pixels" and res.verdict is Verdict.INCORRECT
    assert res.basis == ("given-away", "given-away", "mistake")
    assert res.score == 0
    assert "covers" in res.feedback and "256" not in res.feedback
    # a mistake in Gouraud with the right count keeps the count's credit: 1 of 2 counted
    res = K.check(K.validate(SLIDES), "1 1 69", "en")
    assert res.code == "gouraud-once" and res.score == pytest.approx(1 / 2)


def test_ties_counted_twice():
    # (0,5),(0,0),(5,5) is counter-clockwise (cross = 0·0 − 5·(−5) = 25) and covers 10; the
    # 5 diagonal centres (k+½, k+½) lie on its edge (0,0)→(5,5), which runs upward (a right
    # edge): not counted. Counting them as well gives 10 + 5 = 15.
    p = K.validate({"triangle": [[0, 5], [0, 0], [5, 5]], "viewport": [5, 5]})
    assert K.check(p, "1 3 15", "en").code == "ties-counted-twice"
    assert "ties-excluded" not in {m.code for m in K.misconceptions(p)}
    # its partner (0,0),(5,0),(5,5) counts the diagonal: leaving it out gives 15 − 5 = 10
    q = K.validate({"triangle": [[0, 0], [5, 0], [5, 5]], "viewport": [5, 5]})
    assert K.check(q, "1 3 10", "en").code == "ties-excluded"
    assert "ties-counted-twice" not in {m.code for m in K.misconceptions(q)}


def test_area_misconception_left_out_when_it_is_the_count():
    # (0,0),(4,0),(0,3): area 6; centres (½,½),(1½,½),(2½,½),(½,1½),(1½,1½),(½,2½) are
    # inside (4y + 3x < 12: 2+1.5, 2+4.5, 2+7.5, 6+1.5, 6+4.5, 10+1.5), none on an edge: 6.
    p = K.validate({"triangle": [[0, 0], [4, 0], [0, 3]], "viewport": [5, 5]})
    assert _key(p) == (1, 3, 6)
    assert "area-as-pixels" not in {m.code for m in K.misconceptions(p)}


def test_wrong_count_and_unparseable():
    p = K.validate(SLIDES)
    assert K.check(p, "1 3", "en").code == "wrong-count"
    assert K.check(p, "eins", "de").verdict is Verdict.UNPARSEABLE


# -- validation ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("params", "field"),
    [
        ({"triangle": [[0, 0], [2, 2], [4, 4]], "viewport": [8, 8]}, "triangle"),
        ({"triangle": [[1, 1], [1, 1], [5, 3]], "viewport": [8, 8]}, "triangle"),
        ({"triangle": [[0, 0], [2, 2]], "viewport": [8, 8]}, "triangle"),
        ({"triangle": "0 0 1 1 2 0", "viewport": [8, 8]}, "triangle"),
        ({"triangle": [[0, 0], [2, 2, 1], [4, 0]], "viewport": [8, 8]}, "triangle[1]"),
        ({"triangle": [[0, 0], [2, "x"], [4, 0]], "viewport": [8, 8]}, "triangle[1][1]"),
        ({"triangle": [[0, 0], [2, 2], [4, 0]], "viewport": [0, 8]}, "viewport[0]"),
        ({"triangle": [[0, 0], [2, 2], [4, 0]], "viewport": [8, 4097]}, "viewport[1]"),
        ({"triangle": [[0, 0], [2, 2], [4, 0]], "viewport": [8.5, 8]}, "viewport[0]"),
        ({"triangle": [[0, 0], [2, 2], [4, 0]], "viewport": [8]}, "viewport"),
        ({"triangle": [[0, 0], [2, 2], [4, 0]]}, "viewport"),
        ({"viewport": [8, 8]}, "triangle"),
        ({"triangle": [[0, 0], [2, 2], [4, 0]], "viewport": [8, 8], "colour": 1}, "colour"),
        ({"triangle": [[0, 0], [2, 2], [4, 0]], "viewport": [8, 8], "tolerance": 3}, "tolerance"),
    ],
)
def test_validation_errors_name_the_field(params, field):
    with pytest.raises(SheetError) as err:
        K.validate(params, exercise="t")
    assert err.value.field == field


def test_validate_normalises_and_drops_tolerance():
    p = K.validate(
        {"triangle": [[0.5, "1/4"], [6, 0], [0, 6]], "viewport": [8, 8], "tolerance": {"places": 2}}
    )
    assert p == {"triangle": [["0.5", "0.25"], [6, 0], [0, 6]], "viewport": [8, 8]}
    assert K.validate(p) == p


# -- statement and explanation ----------------------------------------------------------------
def test_statements_de_en():
    p = K.validate(SLIDES)
    de, en = K.statement(p, "de"), K.statement(p, "en")
    assert "Viewport von 16 × 16" in de.text and "(12; 3)" in de.text  # German points use ";"
    assert "16 × 16 pixels" in en.text and "(12, 3)" in en.text
    assert "Top-Left-Regel" in de.text and "top-left rule" in en.text  # (2.5, 7.5) is a tie
    assert "exakt" in de.answer_format and "exactly" in en.answer_format
    (fig,) = de.figures
    assert fig.type == "mask"
    mask = fig.data["mask"]
    assert len(mask) == 16 and all(len(r) == 16 for r in mask)
    assert not any(any(r) for r in mask)  # the statement does not reveal the coverage
    # vertex (1, 1) → pixel (1, 1) → top-first row 16 − 1 − 1 = 14, column 1
    assert [14, 1] in fig.data["marks"]


def test_statement_without_ties_does_not_mention_the_rule():
    p = K.validate({"triangle": [[0, 0], [4, 0], [0, 3]], "viewport": [5, 5]})
    assert "top-left" not in K.statement(p, "en").text


def test_explain_slides_triangle():
    p = K.validate(SLIDES)
    sol = K.explain(p, "en")
    # flat shading: no claim about a "first vertex"; OpenGL's provoking vertex is the last
    flat = sol.steps[0]
    assert "first vertex" not in flat.formula + flat.note
    assert "GL_LAST_VERTEX_CONVENTION" in flat.note and "last one" in flat.note
    assert "ersten Ecke" not in K.explain(p, "de").steps[0].formula
    assert sol.answer_exact == "1 3 69"
    assert K.check(p, sol.answer_decimal, "en").correct
    rows = [s for s in sol.steps if s.title.startswith("row j")]
    assert sum(int(s.exact) for s in rows) == 69
    assert any(
        "(2.5, 7.5) on c→a (left edge, runs downward): counted" in s.substitution for s in sol.steps
    )
    assert any("Top-left rule" in c for c in (*sol.conventions, *(s.note for s in sol.steps)))
    de = K.explain(p, "de")
    assert any(s.title.startswith("Zeile j") for s in de.steps)


def test_explain_rows_by_hand():
    # (0,0),(5,0),(5,5): centre (i+½, j+½) inside iff y ≤ x (diagonal counted, left edge):
    # row j covers i = j..4, i.e. 5, 4, 3, 2, 1 pixels.
    p = K.validate({"triangle": [[0, 0], [5, 0], [5, 5]], "viewport": [5, 5]})
    rows = [s for s in K.explain(p, "en").steps if s.title.startswith("row j")]
    assert [s.substitution for s in rows] == [f"pixels i = {j} … 4" for j in range(5)]
    assert [s.exact for s in rows] == ["5", "4", "3", "2", "1"]


# -- generation ----------------------------------------------------------------------------------
GOLDEN = {
    0: {"triangle": [[10, 4], [7, 11], [11, 11]], "viewport": [13, 15]},
    1: {"triangle": [[14, 11], [4, 10], [14, 3]], "viewport": [14, 12]},
    2: {"triangle": [[10, 3], [3, 6], [2, 9]], "viewport": [11, 16]},
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("shading-count", seed).params == GOLDEN[seed]


def test_generated_variants_look_like_the_slides():
    with_ties = 0
    for seed in GEN_SEEDS:
        p = generate("shading-count", seed).params
        w, h = p["viewport"]
        assert 8 <= w <= 16 and 8 <= h <= 16
        assert all(isinstance(c, int) for v in p["triangle"] for c in v)
        exp = K.expected(p)
        flat, gouraud, phong = exp.values
        assert (flat, gouraud) == (1, 3) and phong >= 4
        wrong = K.misconceptions(p)
        codes = {m.code for m in wrong}
        assert len(codes) >= 3 and "viewport-pixels" in codes
        # every mistake the generator keeps apart gives its own answer, none the all-zero one
        # (the others, issue 21, may coincide: then the candidates list them all)
        assert distinct_misconceptions(exp, K.kept_apart(p), K.null_answers(p)), seed
        assert K.check(p, "0 0 0", "en").score == 0
        if "top-left" in K.statement(p, "en").text:
            with_ties += 1
            assert "ties-excluded" in codes
    assert 0 < with_ties < len(GEN_SEEDS)
