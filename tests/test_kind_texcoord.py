"""Tests of the exercise kind ``texcoord`` (docs/conventions.md §4)."""

from __future__ import annotations

import os
import tomllib
from fractions import Fraction
from pathlib import Path

import pytest
import sympy

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict, distinct_misconceptions
from cgtutor.kinds.texturing.texcoord import KIND
from cgtutor.sheets.sheet import generate

#: The generator's shares over these seeds (the full depth: 1,000; the quick depth: 250, the
#: same bounds).
GEN_SEEDS = range(1000 if os.environ.get("CGTUTOR_TEST_DEPTH") == "full" else 250)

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
    # a = (1,1), b = (5,2), c = (2,5), x = (3,3), uv (0,0), (1,0), (½,1):
    # A(a,b,c) = ½·((5−1)(5−1) − (2−1)(2−1)) = ½·(16 − 1) = 15/2
    # A(x,b,c) = ½·((5−3)(5−3) − (2−3)(2−3)) = ½·(4 − 1) = 3/2   → λ_a = 3/15 = 1/5
    # A(a,x,c) = ½·((3−1)(5−1) − (3−1)(2−1)) = ½·(8 − 2) = 3     → λ_b = 6/15 = 2/5
    # A(a,b,x) = ½·((5−1)(3−1) − (2−1)(3−1)) = ½·(8 − 2) = 3     → λ_c = 2/5
    # uv = 1/5·(0,0) + 2/5·(1,0) + 2/5·(½,1) = (2/5 + 1/5, 2/5) = (3/5, 2/5)
    assert slides == {"triangle": [[1, 1], [5, 2], [2, 5]], "uv": [[0, 0], [1, 0], ["0.5", 1]],
                      "point": [3, 3]}  # fmt: skip
    exp = KIND.expected(slides)
    assert exp.values == (Fraction(3, 5), Fraction(2, 5))
    for text in ("3/5 2/5", "0.6 0.4", "0,6; 0,4", "0.60, 0.40"):
        assert KIND.check(slides, text).verdict is Verdict.CORRECT, text
    sol = KIND.explain(slides, "de")
    exacts = [s.exact for s in sol.steps]
    assert exacts[:4] == ["15/2", "1/5", "2/5", "2/5"]
    assert "λ_a = (3/2) / (15/2)" in sol.steps[1].substitution
    assert sol.answer_exact == "3/5; 2/5"  # as the decimal form: 0,60; 0,40


def test_statements_exist(slides):
    de = KIND.statement(slides, "de")
    en = KIND.statement(slides, "en")
    assert "baryzentrisch" in de.text and "barycentric" in en.text
    assert "x = (3; 3)" in de.text and "x = (3, 3)" in en.text
    assert "uv_c = (0,5; 1)" in de.text and "uv_c = (0.5, 1)" in en.text
    assert "Nachkommastellen" in de.answer_format and "decimal places" in en.answer_format
    assert "außerhalb" not in de.text


def test_misconceptions_on_slides(slides):
    """The shipped values are chosen so that every mistake gives its own answer, distinct
    from the key and from the null answers (zeros, a corner's uv, x)."""
    codes: dict[str, tuple] = {}
    for m in KIND.misconceptions(slides):  # a code's first answer (pairings: the rotation)
        codes.setdefault(m.code, m.values)
    # λ_a with uv_b, λ_b with uv_c, λ_c with uv_a: 1/5·(1,0) + 2/5·(½,1) + 2/5·(0,0) = (2/5, 2/5)
    assert codes["weights-wrong-vertices"] == (Fraction(2, 5), Fraction(2, 5))
    assert codes["uv-swapped"] == (Fraction(2, 5), Fraction(3, 5))
    # areas 3/2, 3, 3 not divided by 15/2: 3·(1,0) + 3·(½,1) = (9/2, 3)
    assert codes["unnormalised-weights"] == (Fraction(9, 2), 3)
    # the bounding box [1,5]²: ((3−1)/4, (3−1)/4) = (½, ½), not (3/5, 2/5)
    assert codes["cartesian-as-uv"] == (Fraction(1, 2), Fraction(1, 2))
    exp = KIND.expected(slides)
    assert distinct_misconceptions(exp, KIND.misconceptions(slides), KIND.null_answers(slides))
    answers = {
        "2/5 2/5": "weights-wrong-vertices",
        "0.4 0.6": "uv-swapped",
        "4.5 3": "unnormalised-weights",
        "1/2 1/2": "cartesian-as-uv",
    }
    for text, code in answers.items():
        res = KIND.check(slides, text, "en")
        assert res.code == code and res.candidates == (code,)
        assert res.verdict is not Verdict.CORRECT
        assert "3/5" not in res.feedback and "0.6" not in res.feedback


def test_null_answers_on_slides(slides):
    nulls = [(m.code, m.values) for m in KIND.null_answers(slides)]
    # zeros (= uv_a, listed once), uv_b, uv_c, x
    assert nulls == [
        ("all-zero", (0, 0)),
        ("copied-input", (1, 0)),
        ("copied-input", (Fraction(1, 2), 1)),
        ("copied-input", (3, 3)),
    ]
    for text in ("0 0", "1 0", "0.5 1", "3 3"):
        res = KIND.check(slides, text, "en")
        assert res.score == 0 and res.code in ("all-zero", "copied-input"), text


def test_old_shipped_values_hid_a_mistake():
    """Why the shipped exercise changed: on (0,0), (4,0), (0,4) with uv (0,0), (1,0), (0,1)
    the uv is x/4, so the bounding-box shortcut gives the key and cannot be seen."""
    old = KIND.validate({"triangle": [[0, 0], [4, 0], [0, 4]], "uv": [[0, 0], [1, 0], [0, 1]],
                         "point": [1, 2]})  # fmt: skip
    # λ = (1/4, 1/4, 1/2), uv = (1/4, 1/2); bounding box [0,4]²: (1/4, 2/4) — the same
    assert KIND.expected(old).values == (Fraction(1, 4), Fraction(1, 2))
    assert "cartesian-as-uv" not in {m.code for m in KIND.misconceptions(old)}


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
        codes = {m.code for m in KIND.misconceptions(p)}
        assert {"weights-wrong-vertices", "uv-swapped", "unnormalised-weights",
                "cartesian-as-uv"} <= codes, seed  # fmt: skip


def test_generated_variants_tell_mistakes_and_copies_apart():
    """Over many seeds: the four mistakes the generator keeps apart give four answers, none
    the key's or a null answer's, and no null answer (zeros, a corner's uv, x) gets u or v of
    the key right."""
    for seed in GEN_SEEDS:
        p = generate("texcoord", seed).params
        exp = KIND.expected(p)
        nulls = KIND.null_answers(p)
        wrong = KIND.kept_apart(p)
        assert len(wrong) == 4 and distinct_misconceptions(exp, wrong, nulls), seed
        assert not any(z.values[i] == exp.values[i] for z in nulls for i in (0, 1)), seed
        for z in nulls:
            assert KIND.check(p, exp.text_for(z.values, "en"), "en").score == 0, (seed, z)


GOLDEN = {
    1: {"triangle": [[4, 4], [2, 0], [5, 2]], "uv": [[0, 1], [0, 0], ["0.5", 0]], "point": [4, 3]},
    2: {"triangle": [[0, 5], [4, 1], [6, 1]], "uv": [[0, 0], [1, 0], [0, 1]], "point": [4, 2]},
    3: {"triangle": [[5, 2], [1, 6], [4, 1]], "uv": [[0, 0], [0, 1], [1, 0]], "point": [4, 2]},
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("texcoord", seed).params == GOLDEN[seed]
