"""Tests of the exercise kind ``texcoord`` (docs/conventions.md §4)."""

from __future__ import annotations

import tomllib
from fractions import Fraction
from pathlib import Path

import pytest
import sympy

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict
from cgtutor.kinds.texcoord import KIND
from cgtutor.sheets.sheet import generate

SLIDES = Path(__file__).resolve().parents[1] / "exercises" / "slides.toml"


def _slides_params(ex_id: str) -> dict:
    data = tomllib.loads(SLIDES.read_text("utf-8"))
    (table,) = [t for t in data["exercise"] if t["id"] == ex_id]
    assert table["kind"] == KIND.name
    return {k: v for k, v in table.items() if k not in ("id", "kind")}


@pytest.fixture
def slides():
    return KIND.validate(_slides_params("texturkoordinaten"))


def test_slides_exercise(slides):
    # a = (0,0), b = (4,0), c = (0,4), x = (1,2):
    # A(a,b,c) = ½·(4·4 − 0·0) = 8
    # A(x,b,c) = ½·((4−1)(4−2) − (0−2)(0−1)) = ½·(6 − 2) = 2  → λ_a = 1/4
    # A(a,x,c) = ½·((1−0)(4−0) − (2−0)(0−0)) = 2             → λ_b = 1/4
    # A(a,b,x) = ½·((4−0)(2−0) − (0−0)(1−0)) = 4             → λ_c = 1/2
    # uv = 1/4·(0,0) + 1/4·(1,0) + 1/2·(0,1) = (1/4, 1/2)
    exp = KIND.expected(slides)
    assert exp.values == (Fraction(1, 4), Fraction(1, 2))
    for text in ("1/4 1/2", "0.25 0.5", "0,25; 0,5", "0.25, 0.50"):
        assert KIND.check(slides, text).verdict is Verdict.CORRECT, text
    sol = KIND.explain(slides, "de")
    exacts = [s.exact for s in sol.steps]
    assert exacts[:4] == ["8", "1/4", "1/4", "1/2"]
    assert sol.answer_exact == "1/4 1/2"


def test_statements_exist(slides):
    de = KIND.statement(slides, "de")
    en = KIND.statement(slides, "en")
    assert "baryzentrisch" in de.text and "barycentric" in en.text
    assert "x = (1; 2)" in de.text and "x = (1, 2)" in en.text
    assert "Nachkommastellen" in de.answer_format and "decimal places" in en.answer_format
    assert "außerhalb" not in de.text


def test_misconceptions_on_slides(slides):
    codes = {m.code: m.values for m in KIND.misconceptions(slides)}
    # λ_a with uv_b, λ_b with uv_c, λ_c with uv_a: 1/4·(1,0) + 1/4·(0,1) + 1/2·(0,0)
    assert codes["weights-wrong-vertices"] == (Fraction(1, 4), Fraction(1, 4))
    assert codes["uv-swapped"] == (Fraction(1, 2), Fraction(1, 4))
    # areas 2, 2, 4 not divided by 8: 2·(0,0) + 2·(1,0) + 4·(0,1) = (2, 4)
    assert codes["unnormalised-weights"] == (2, 4)
    # the bounding box [0,4]² gives (1/4, 1/2) = the key: not a diagnosable mistake here
    assert "cartesian-as-uv" not in codes
    for text, code in (("1/4 1/4", "weights-wrong-vertices"), ("1/2 1/4", "uv-swapped"),
                       ("2 4", "unnormalised-weights")):  # fmt: skip
        res = KIND.check(slides, text, "en")
        assert res.code == code and res.verdict is not Verdict.CORRECT
        assert "1/4" not in res.feedback and "0.25" not in res.feedback


def test_cartesian_as_uv():
    # uv (0,0), (1,0), (1,1) at a, b, c; x = (1, 2), λ = (1/4, 1/4, 1/2):
    # u = 1/4 + 1/2 = 3/4, v = 1/2; bounding box [0,4]²: (1/4, 1/2)
    p = KIND.validate({"triangle": [[0, 0], [4, 0], [0, 4]], "uv": [[0, 0], [1, 0], [1, 1]],
                       "point": [1, 2]})  # fmt: skip
    assert KIND.expected(p).values == (Fraction(3, 4), Fraction(1, 2))
    assert KIND.check(p, "0.25 0.5").code == "cartesian-as-uv"


def test_point_outside_is_extrapolated():
    # x = (4,4): A(x,b,c) = ½·((4−4)(4−4) − (0−4)(0−4)) = −8 → λ_a = −1; λ_b = 8/8 = 1;
    # λ_c = 1; uv = −1·(0,0) + (1,0) + (0,1) = (1, 1)
    p = KIND.validate({"triangle": [[0, 0], [4, 0], [0, 4]], "uv": [[0, 0], [1, 0], [0, 1]],
                       "point": [4, 4]})  # fmt: skip
    assert KIND.expected(p).values == (1, 1)
    assert "außerhalb" in KIND.statement(p, "de").text
    assert "extrapolated" in KIND.statement(p, "en").text
    notes = [s.note for s in KIND.explain(p, "en").steps]
    assert any("extrapolation" in n for n in notes)


def test_clockwise_triangle_same_answer():
    p = KIND.validate({"triangle": [[0, 0], [0, 4], [4, 0]], "uv": [[0, 0], [0, 1], [1, 0]],
                       "point": [1, 2]})  # fmt: skip
    assert KIND.expected(p).values == (Fraction(1, 4), Fraction(1, 2))
    assert KIND.explain(p, "en").steps[0].exact == "-8"


def test_tolerance_field():
    base = {"triangle": [[0, 0], [3, 0], [0, 3]], "uv": [[0, 0], [1, 0], [0, 1]], "point": [1, 1]}
    # λ = (1/3, 1/3, 1/3): uv = (1/3, 1/3)
    p = KIND.validate({**base, "tolerance": {"places": 3}})
    assert KIND.check(p, "0.333 0.333").verdict is Verdict.CORRECT
    assert KIND.check(p, "0.33 0.33").verdict is not Verdict.CORRECT
    assert KIND.check(p, "1/3 1/3").verdict is Verdict.CORRECT
    assert "3 Nachkommastellen" in KIND.statement(p, "de").answer_format


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"triangle": [[0, 0], [1, 1], [2, 2]]}, "triangle"),
        ({"triangle": [[0, 0], [1, 1]]}, "triangle"),
        ({"triangle": [[0, 0], [1, "x"], [2, 0]]}, "triangle[1][1]"),
        ({"uv": [[0, 0], [1, 0]]}, "uv"),
        ({"point": [1, 2, 3]}, "point"),
        ({"points": [1, 2]}, "points"),
        ({"tolerance": {"digits": 3}}, "tolerance.digits"),
        ({"tolerance": {"places": -1}}, "tolerance.places"),
    ],
)
def test_validation_names_the_field(slides, change, field):
    with pytest.raises(SheetError) as info:
        KIND.validate({**slides, **change}, exercise="t")
    assert info.value.field == field


def test_missing_field():
    with pytest.raises(SheetError) as info:
        KIND.validate({"triangle": [[0, 0], [4, 0], [0, 4]], "uv": [[0, 0], [1, 0], [0, 1]]})
    assert info.value.field == "point"


def test_validate_is_idempotent(slides):
    p = KIND.validate({**slides, "point": [0.5, "1/3"]})
    assert p["point"] == ["0.5", "1/3"]
    assert KIND.validate(p) == p


def test_generated_against_sympy():
    """Generated exercises: x strictly inside, answer = sympy's solution of the linear system
    x = λ_a a + λ_b b + λ_c c, λ_a + λ_b + λ_c = 1 (an independent oracle)."""
    for seed in range(40):
        p = generate("texcoord", seed).params
        (a, b, c), uv, x = p["triangle"], p["uv"], p["point"]
        la, lb, lc = sympy.symbols("la lb lc")
        sol = sympy.solve(
            [
                la * a[0] + lb * b[0] + lc * c[0] - x[0],
                la * a[1] + lb * b[1] + lc * c[1] - x[1],
                la + lb + lc - 1,
            ],
            [la, lb, lc],
        )
        lam = [sol[la], sol[lb], sol[lc]]
        assert all(w > 0 for w in lam), seed
        uvs = [[sympy.Rational(str(q)) for q in t] for t in uv]
        u = sum(w * t[0] for w, t in zip(lam, uvs, strict=True))
        v = sum(w * t[1] for w, t in zip(lam, uvs, strict=True))
        assert KIND.expected(p).values == (Fraction(str(u)), Fraction(str(v))), seed
        assert len(KIND.misconceptions(p)) == 4, seed


GOLDEN = {
    1: {"triangle": [[4, 4], [2, 0], [5, 2]], "uv": [[0, 1], [0, 0], ["0.5", 0]], "point": [4, 3]},
    2: {"triangle": [[0, 5], [4, 1], [6, 1]], "uv": [[0, 0], [1, 0], [0, 1]], "point": [4, 2]},
    3: {"triangle": [[5, 2], [1, 6], [4, 1]], "uv": [[0, 0], [0, 1], [1, 0]], "point": [4, 2]},
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("texcoord", seed).params == GOLDEN[seed]
