"""The lighting kinds' solution steps (Kind.steps, practice --steps): the slides' chain
L → N·L → term → sum, each step's key, follow-through from a student's own wrong earlier
values, and the named mistakes at the step where they happen.

Every value here is worked out independently: by hand in the comments, and exactly with
fractions or sympy in the test (REFERENCE.md §1: L = normalize(l − x), N·L, r_d ⊙ L_d ·
max(N·L, 0), R = 2(N·L)N − L, H = normalize(L + E), r_s ⊙ L_s · max(cos, 0)^m).
"""

from __future__ import annotations

import tomllib
from fractions import Fraction
from pathlib import Path

import pytest
import sympy as sp

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Basis, Verdict

DIFFUSE, SPECULAR, PHONG = get_kind("diffuse"), get_kind("specular"), get_kind("phong")
SLIDES = Path(__file__).resolve().parents[1] / "exercises" / "slides.toml"


def slides_table() -> dict:
    table = next(
        e for e in tomllib.loads(SLIDES.read_text("utf-8"))["exercise"] if e["id"] == "diffus"
    )
    return {k: v for k, v in table.items() if k not in ("id", "kind")}


def rounded(e) -> float:
    """The correctly rounded float of an exact sympy value (50 digits, then one rounding)."""
    return float(sp.N(e, 50))


def by_name(kind, params, given=None):
    return {st.name: st for st in kind.steps(params, given)}


def fr(*xs) -> list[Fraction]:
    return [Fraction(x) for x in xs]


def assert_follow_through(kind, params, name, text, given):
    """``text`` is right from the wrong ``given`` (credited, said so) and wrong without it."""
    res = kind.check_step(params, name, text, "en", given=given)
    assert res.correct, res
    assert Basis.FOLLOW_THROUGH.value in res.basis, res
    assert "Follow-through" in res.feedback
    alone = kind.check_step(params, name, text, "en")
    assert not alone.correct, alone


def assert_mistake(kind, params, name, text, code, given=None):
    res = kind.check_step(params, name, text, "en", given=given)
    assert not res.correct and res.score == 0, res
    assert res.code == code, res


# --------------------------------------------------------------------------------------------
# diffuse: the slides' exercise 1
# --------------------------------------------------------------------------------------------

# x = (2,1,0), n = (0,0,1) (unit: no N step), light (6,1,6) white, r_d = (0.8, 0.6, 0.2),
# observer (0,5,1). l − x = (4,0,6), |l − x| = √52: L = (4,0,6)/√52; N·L = 6/√52 = 3/√13.
SQ52 = sp.sqrt(52)
SLIDES_L = [sp.Integer(4) / SQ52, sp.Integer(0), sp.Integer(6) / SQ52]
SLIDES_NL = sp.Integer(6) / SQ52
SLIDES_RD = [sp.Rational(8, 10), sp.Rational(6, 10), sp.Rational(2, 10)]


def test_slides_diffuse_steps_and_keys():
    p = DIFFUSE.validate(slides_table())
    steps = DIFFUSE.steps(p)
    assert [st.name for st in steps] == ["L", "NL", "diff"]
    L, NL, diff = steps
    # the key of each step, correctly rounded where irrational, exact where rational
    assert L.key == (rounded(SLIDES_L[0]), Fraction(0), rounded(SLIDES_L[2]))
    assert NL.key == (rounded(SLIDES_NL),)
    assert NL.after == ("L",) and diff.after == ("NL",) and L.after == ()
    # the last step is the whole answer: same values, labels, tolerance
    exp = DIFFUSE.expected(p)
    assert diff.key == exp.values and diff.expected == exp
    assert [float(v) for v in exp.values] == pytest.approx(
        [rounded(r * SLIDES_NL) for r in SLIDES_RD], rel=1e-15
    )
    for lang, texts in {
        "en": ("4/sqrt(52), 0, 6/sqrt(52)", "0.832", "0.666 0.499 0.166"),
        "de": ("0,555; 0; 0,832", "0,832", "0,666; 0,499; 0,166"),
    }.items():
        for name, text in zip(("L", "NL", "diff"), texts, strict=True):
            assert DIFFUSE.check_step(p, name, text, lang).verdict is Verdict.CORRECT, (lang, name)
    assert not DIFFUSE.check_step(p, "NL", "0.83").correct  # 3 places asked at every step


def test_slides_diffuse_mistakes_at_their_step():
    p = DIFFUSE.validate(slides_table())
    # L: l − x unnormalised; x − l normalised; the light's position (6,1,6)/√73 as direction
    assert_mistake(DIFFUSE, p, "L", "4 0 6", "light-not-normalized")
    assert_mistake(DIFFUSE, p, "L", "-4/sqrt(52) 0 -6/sqrt(52)", "vector-reversed")
    assert_mistake(DIFFUSE, p, "L", "6/sqrt(73) 1/sqrt(73) 6/sqrt(73)", "position-as-direction")
    # N·L: the observer's direction E = (−2,4,1)/√21 instead, N·E = 1/√21 ≈ 0.218
    assert rounded(1 / sp.sqrt(21)) == pytest.approx(0.2182, abs=1e-4)
    assert_mistake(DIFFUSE, p, "NL", "1/sqrt(21)", "observer-in-diffuse")
    # the term: r_d forgotten: (1,1,1)·3/√13; r_d·L_d as a scalar product: 1.6·3/√13
    assert_mistake(DIFFUSE, p, "diff", "3/sqrt(13) 3/sqrt(13) 3/sqrt(13)", "reflectance-forgotten")
    text = " ".join(["1.6*3/sqrt(13)"] * 3)
    assert_mistake(DIFFUSE, p, "diff", text, "color-not-componentwise")
    # N·L = 0.83 rounded early: 0.8·0.83 = 0.664 ≠ 0.666
    assert_mistake(DIFFUSE, p, "diff", "0.664 0.498 0.166", "rounded-early")


def test_slides_diffuse_follow_through():
    p = DIFFUSE.validate(slides_table())
    # L given unnormalised (4,0,6): N·L from it is 6, credited as follow-through
    bad_l = {"L": fr(4, 0, 6)}
    assert_follow_through(DIFFUSE, p, "NL", "6", bad_l)
    assert by_name(DIFFUSE, p, bad_l)["NL"].expected.values == (Fraction(6),)
    # ... and the term from the student's N·L = 6: r_d · 6 = (4.8, 3.6, 1.2)
    assert_follow_through(DIFFUSE, p, "diff", "4.8 3.6 1.2", {**bad_l, "NL": fr(6)})
    # the key stays the right one
    st = by_name(DIFFUSE, p, {**bad_l, "NL": fr(6)})["diff"]
    assert st.key == DIFFUSE.expected(p).values
    assert st.expected.values == (Fraction(24, 5), Fraction(18, 5), Fraction(6, 5))


def test_diffuse_colour_light_behind_and_sum():
    # the slides' point with a coloured light (1, 0.5, 0) and a second light behind the surface
    # at (6,1,−6) (N·L_2 = −3/√13), both summed (light = "all")
    table = slides_table()
    table["lights"] = [
        {"position": [6, 1, 6], "color": [1, 0.5, 0]},
        {"position": [6, 1, -6], "color": [1, 1, 1]},
    ]
    table["light"] = "all"
    p = DIFFUSE.validate(table)
    steps = DIFFUSE.steps(p)
    assert [st.name for st in steps] == ["L1", "NL1", "diff1", "L2", "NL2", "diff2", "sum"]
    s = by_name(DIFFUSE, p)
    assert s["NL2"].key == (rounded(-SLIDES_NL),)
    assert s["diff2"].key == (0, 0, 0)
    assert s["sum"].key == DIFFUSE.expected(p).values
    # light 1's colour ignored: r_d · 3/√13 = (0.666, 0.499, 0.166) instead of (0.666, 0.250, 0)
    assert_mistake(DIFFUSE, p, "diff1", "0.666 0.499 0.166", "light-color-ignored")
    # light 2 not clamped: (0.8, 0.6, 0.2)·(−3/√13)
    assert_mistake(DIFFUSE, p, "diff2", "-0.666 -0.499 -0.166", "no-clamp")
    # the sum from the student's own per-light terms, each a slip of the method (issue 21:
    # follow-through needs evidence): diff1 = (0.7, 0.25, 0) has two of three components
    # right and 0.7 within 10 % of 0.666; diff2 = (0.1, 0, 0) two of three right. By hand:
    # (0.7 + 0.1, 0.25 + 0, 0 + 0) = (0.8, 0.25, 0)
    slips = {"diff1": fr("0.7", "0.25", 0), "diff2": fr("0.1", 0, 0)}
    assert_follow_through(DIFFUSE, p, "sum", "0.8 0.25 0", slips)
    # diff1 = (0.5, 0.5, 0.5) is no slip (0.5 is 25 % off 0.666 and 100 % off 0.25, 0.5 ≠ 0):
    # no evidence, so the sum 0.5 + 0.1 = 0.6, 0.5, 0.5 built on it is measured against the
    # key (0.666, 0.250, 0): every component wrong, 0 (before issue 21 it was credited)
    weak = {"diff1": fr("0.5", "0.5", "0.5"), "diff2": fr("0.1", 0, 0)}
    res = DIFFUSE.check_step(p, "sum", "0.6 0.5 0.5", "en", given=weak)
    assert res.score == 0.0 and "follow-through" not in res.basis


def test_a_step_whose_key_a_null_answer_gives_counts_neither_way():
    """Light 2 of the two-light table above is behind the surface: its term diff2 is
    (0, 0, 0), by hand max(0, −3/√13)·(0.8, 0.6, 0.2). The answer 0 0 0 is right but shows
    nothing (all zeros is a null answer): score 0, every component given away (issue 21);
    the session leaves such a step out of the mean."""
    table = slides_table()
    table["lights"] = [
        {"position": [6, 1, 6], "color": [1, 0.5, 0]},
        {"position": [6, 1, -6], "color": [1, 1, 1]},
    ]
    table["light"] = "all"
    p = DIFFUSE.validate(table)
    res = DIFFUSE.check_step(p, "diff2", "0 0 0", "en")
    assert res.correct and res.score == 0.0
    assert res.basis == ("given-away",) * 3
    # light 1's term is (0.666, 0.250, 0): R right, G wrong, B's right 0 is what all zeros
    # gives too, so it counts neither way: 1 right of the 2 counted components
    res = DIFFUSE.check_step(p, "diff1", "0.666 0.9 0", "en")
    assert res.score == 0.5 and res.basis == ("correct", "wrong", "given-away")


def test_diffuse_one_of_several_lights():
    # light 1 of two; light 2 at (2,4,4): l − x = (0,3,4), N·L_2 = 4/5, term (0.64, 0.48, 0.16)
    table = slides_table()
    table["lights"] = [
        {"position": [6, 1, 6], "color": [1, 1, 1]},
        {"position": [2, 4, 4], "color": [1, 1, 1]},
    ]
    table["light"] = 1
    p = DIFFUSE.validate(table)
    assert [st.name for st in DIFFUSE.steps(p)] == ["L1", "NL1", "diff1"]
    assert_mistake(DIFFUSE, p, "diff1", "0.64 0.48 0.16", "wrong-light")
    both = [rounded(r * SLIDES_NL + r * sp.Rational(4, 5)) for r in SLIDES_RD]
    assert_mistake(DIFFUSE, p, "diff1", " ".join(f"{v:.3f}" for v in both), "all-lights-summed")


def test_unit_normal_step_when_n_is_not_unit():
    # n = (0,0,2): the step N = (0,0,1) comes first; N·L = 3/√13 as before
    table = slides_table()
    table["normal"] = [0, 0, 2]
    p = DIFFUSE.validate(table)
    steps = DIFFUSE.steps(p)
    assert [st.name for st in steps] == ["N", "L", "NL", "diff"]
    s = by_name(DIFFUSE, p)
    assert s["N"].key == (0, 0, 1) and s["NL"].after == ("N", "L")
    assert_mistake(DIFFUSE, p, "N", "0 0 2", "normal-not-normalized")
    # n·L = 2·6/√52 ≈ 1.664 at the N·L step
    assert_mistake(DIFFUSE, p, "NL", "12/sqrt(52)", "normal-not-normalized")
    # but from the student's own N = (0,0,2) it is follow-through
    assert_follow_through(DIFFUSE, p, "NL", "12/sqrt(52)", {"N": fr(0, 0, 2)})


# --------------------------------------------------------------------------------------------
# specular
# --------------------------------------------------------------------------------------------

# Phong by hand: x = 0, n = (0,0,1), light (3,0,4): L = (3/5,0,4/5), N·L = 4/5,
# R = 2·(4/5)·(0,0,1) − L = (−3/5,0,4/5); observer (0,0,5): E = (0,0,1); R·E = 4/5;
# m = 2, r_s = 0.5, white: 0.5·16/25 = 0.32.
PHONG_SCENE = {
    "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [0, 0, 5],
    "lights": [{"position": [3, 0, 4], "color": [1, 1, 1]}],
    "reflectance": {"specular": [0.5, 0.5, 0.5]}, "shininess": 2,
}  # fmt: skip


def test_specular_phong_steps_exact():
    p = SPECULAR.validate(PHONG_SCENE)
    steps = SPECULAR.steps(p)
    assert [st.name for st in steps] == ["E", "L", "NL", "R", "RE", "spec"]
    s = by_name(SPECULAR, p)
    assert s["E"].key == (0, 0, 1)
    assert s["L"].key == (Fraction(3, 5), 0, Fraction(4, 5))
    assert s["NL"].key == (Fraction(4, 5),)
    assert s["R"].key == (Fraction(-3, 5), 0, Fraction(4, 5))
    assert s["RE"].key == (Fraction(4, 5),)
    assert s["R"].after == ("L", "NL") and s["RE"].after == ("R", "E")
    exp = SPECULAR.expected(p)
    assert s["spec"].key == exp.values and s["spec"].expected == exp
    assert [float(v) for v in exp.values] == pytest.approx([0.32] * 3, abs=1e-15)


def test_specular_phong_mistakes_and_follow_through():
    p = SPECULAR.validate(PHONG_SCENE)
    assert_mistake(SPECULAR, p, "L", "3 0 4", "light-not-normalized")
    # R with the wrong sign: 2(N·L)N + L = (3/5, 0, 12/5); GLSL's reflect(L, N) = −R
    assert_mistake(SPECULAR, p, "R", "0.6 0 2.4", "reflect-plus")
    assert_mistake(SPECULAR, p, "R", "0.6 0 -0.8", "glsl-reflect-sign")
    # Blinn's N·H instead of R·E: H = (3,0,9)/|…| = (1,0,3)/√10, N·H = 3/√10
    assert_mistake(SPECULAR, p, "RE", "3/sqrt(10)", "blinn-for-phong")
    # m forgotten: 0.5·4/5 = 0.4
    assert_mistake(SPECULAR, p, "spec", "0.4 0.4 0.4", "no-exponent")
    # follow-through from L = (3,0,4) unnormalised: N·L = 4, R = 8·(0,0,1) − (3,0,4) =
    # (−3,0,4), R·E = 4, the term 0.5·4² = 8
    g = {"L": fr(3, 0, 4)}
    assert_follow_through(SPECULAR, p, "NL", "4", g)
    g["NL"] = fr(4)
    assert_follow_through(SPECULAR, p, "R", "-3 0 4", g)
    g["R"] = fr(-3, 0, 4)
    assert_follow_through(SPECULAR, p, "RE", "4", g)
    g["RE"] = fr(4)
    assert_follow_through(SPECULAR, p, "spec", "8 8 8", g)


def test_specular_on_the_slides_scene():
    # the slides' geometry with a highlight: observer (0,5,1), E = (−2,4,1)/√21;
    # R = 2(6/√52)(0,0,1) − (4,0,6)/√52 = (−4,0,6)/√52; R·E = (8 + 6)/√(52·21) = 14/√1092;
    # m = 2, r_s = 0.5: 0.5·196/1092 = 7/78
    table = slides_table()
    table.pop("reflectance")
    table.update(reflectance={"specular": [0.5, 0.5, 0.5]}, shininess=2, observer=[0, 5, 1])
    p = SPECULAR.validate(table)
    s = by_name(SPECULAR, p)
    E = [sp.Integer(c) / sp.sqrt(21) for c in (-2, 4, 1)]
    assert s["E"].key == tuple(rounded(c) for c in E)
    assert s["L"].key == (rounded(SLIDES_L[0]), 0, rounded(SLIDES_L[2]))
    R = [sp.Integer(c) / SQ52 for c in (-4, 0, 6)]
    assert s["R"].key == (rounded(R[0]), 0, rounded(R[2]))
    re = sum(a * b for a, b in zip(R, E, strict=True))
    assert sp.simplify(re - 14 / sp.sqrt(1092)) == 0
    assert s["RE"].key == (rounded(re),)
    assert sp.simplify(sp.Rational(1, 2) * re**2) == sp.Rational(7, 78)
    assert s["spec"].key == pytest.approx([7 / 78] * 3, rel=1e-15)
    assert SPECULAR.check_step(p, "spec", "0.090 0.090 0.090").correct


def test_specular_blinn_half_vector():
    # light (0,3,4): L = (0,3/5,4/5); observer (0,0,2): E = (0,0,1); L + E = (0,3/5,9/5),
    # H = (0,1,3)/√10, N·H = 3/√10, m = 4: 81/100; r_s = 0.4, colour (1, 0.5, 0)
    scene = {
        "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [0, 0, 2],
        "lights": [{"position": [0, 3, 4], "color": [1, 0.5, 0]}],
        "reflectance": {"specular": [0.4, 0.4, 0.4]}, "shininess": 4, "model": "blinn-phong",
    }  # fmt: skip
    p = SPECULAR.validate(scene)
    assert [st.name for st in SPECULAR.steps(p)] == ["E", "L", "NL", "H", "NH", "spec"]
    s = by_name(SPECULAR, p)
    assert s["H"].key == (0, rounded(1 / sp.sqrt(10)), rounded(3 / sp.sqrt(10)))
    assert s["NH"].key == (rounded(3 / sp.sqrt(10)),)
    assert_mistake(SPECULAR, p, "H", "0 0.6 1.8", "halfway-not-normalized")
    # Phong's R = (0,−3/5,4/5) instead of H
    assert_mistake(SPECULAR, p, "H", "0 -0.6 0.8", "phong-for-blinn")
    # from the student's own N·H = 0.9: 0.4·(1, 0.5, 0)·0.9⁴ = (0.26244, 0.13122, 0)
    assert_follow_through(SPECULAR, p, "spec", "0.262 0.131 0", {"NH": fr("0.9")})


# --------------------------------------------------------------------------------------------
# phong: two coloured lights and ambient light
# --------------------------------------------------------------------------------------------

# x = 0, n = (0,0,1), observer (−3,0,4): E = (−3/5,0,4/5). Light 1 (3,0,4) red: L1 = (3/5,0,4/5),
# N·L1 = 4/5, diffuse (0.4,0,0), R1 = (−3/5,0,4/5), R1·E = 1, specular (0.5,0,0). Light 2 (0,0,2)
# green: L2 = (0,0,1), N·L2 = 1, diffuse (0,0.5,0), R2·E = 4/5, specular (0,0.32,0).
# Ambient 0.5·0.2 = 0.1. Total (1, 0.92, 0.1).
TWO = {
    "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [-3, 0, 4],
    "ambient_light": [0.2, 0.2, 0.2],
    "reflectance": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.5, 0.5, 0.5],
                    "specular": [0.5, 0.5, 0.5]},
    "lights": [{"position": [3, 0, 4], "color": [1, 0, 0]},
               {"position": [0, 0, 2], "color": [0, 1, 0]}],
    "shininess": 2,
}  # fmt: skip


def test_phong_steps_by_hand():
    p = PHONG.validate(TWO)
    names = [st.name for st in PHONG.steps(p)]
    per = ["L{}", "NL{}", "diff{}", "R{}", "RE{}", "spec{}"]
    assert names == ["E", *(f.format(1) for f in per), *(f.format(2) for f in per), "amb", "total"]
    s = by_name(PHONG, p)
    half, tenth = Fraction(1, 2), Fraction(1, 10)
    assert s["E"].key == (Fraction(-3, 5), 0, Fraction(4, 5))
    assert s["diff1"].key == (Fraction(2, 5), 0, 0)
    assert s["RE1"].key == (1,) and s["spec1"].key == (half, 0, 0)
    assert s["diff2"].key == (0, half, 0) and s["spec2"].key == (0, Fraction(8, 25), 0)
    assert s["amb"].key == (tenth, tenth, tenth)
    exp = PHONG.expected(p)
    assert s["total"].key == exp.values and s["total"].expected == exp
    assert set(s["total"].after) == {"amb", "diff1", "diff2", "spec1", "spec2"}


def test_phong_mistakes_and_follow_through():
    p = PHONG.validate(TWO)
    assert_mistake(PHONG, p, "L1", "3 0 4", "light-not-normalized")
    assert_mistake(PHONG, p, "amb", "0.3 0.3 0.3", "color-not-componentwise")
    assert_mistake(PHONG, p, "total", "0.9 0.82 0", "missing-ambient")
    assert_mistake(PHONG, p, "total", "1.1 1.02 0.2", "ambient-per-light")
    assert_mistake(PHONG, p, "total", "0.5 0.6 0.1", "missing-specular")
    # light 2's diffuse term with N·E = 4/5 instead of N·L2 = 1: (0, 0.4, 0)
    assert_mistake(PHONG, p, "diff2", "0 0.4 0", "observer-in-diffuse")
    # L1 unnormalised (3,0,4): N·L1 = 4, diffuse 0.5·(1,0,0)·4 = (2,0,0)
    g = {"L1": fr(3, 0, 4)}
    assert_follow_through(PHONG, p, "NL1", "4", g)
    g["NL1"] = fr(4)
    assert_follow_through(PHONG, p, "diff1", "2 0 0", g)
    # the sum from the student's own terms: 0.1 + (2,0,0) + (0.5,0,0) + (0,0.5,0) + (0,0.32,0)
    own = {
        "amb": fr("0.1", "0.1", "0.1"), "diff1": fr(2, 0, 0), "spec1": fr("0.5", 0, 0),
        "diff2": fr(0, "0.5", 0), "spec2": fr(0, "0.32", 0),
    }  # fmt: skip
    assert_follow_through(PHONG, p, "total", "2.6 0.92 0.1", own)


# --------------------------------------------------------------------------------------------
# the first hint
# --------------------------------------------------------------------------------------------


def test_idea_names_the_quantities():
    d = DIFFUSE.validate(slides_table())
    de, en = DIFFUSE.idea(d, "de"), DIFFUSE.idea(d, "en")
    assert all(w in de for w in ("Lichtquelle L", "N·L", "r_d", "L_d", "Beobachter"))
    assert all(w in en for w in ("light L", "N·L", "r_d", "L_d", "observer"))
    s = SPECULAR.validate(PHONG_SCENE)
    assert "R = 2(N·L)N − L" in SPECULAR.idea(s, "de") and "R·E" in SPECULAR.idea(s, "en")
    assert "r_a ⊙ L_a" in PHONG.idea(PHONG.validate(TWO), "de")
    for kind, params in ((DIFFUSE, d), (SPECULAR, s), (PHONG, PHONG.validate(TWO))):
        assert kind.idea(params, "de") != kind.idea(params, "en")
