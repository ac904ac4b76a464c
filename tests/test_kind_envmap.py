"""The envmap kind: reflection vector, cube-map face and (s, t), texel, sphere map.

Every expected value below is worked by hand (in the docstrings and comments) from
R = 2(N·E)N − E, OpenGL 4.6 Table 8.19 and the sphere map m = 2·√(R_x² + R_y² + (R_z + 1)²)
(docs/conventions.md §7).
"""

from __future__ import annotations

from decimal import Decimal, getcontext
from fractions import Fraction

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.math import envmap as em

F = Fraction
K = get_kind("envmap")

#: N = (0, 0, 1), E = (2, 3, 6) (|E| = 7): N·E = 6/7, R = (12/7)(0, 0, 1) − (2, 3, 6)/7
#: = (−2/7, −3/7, 6/7). |R_z| largest, positive: +Z; sc = r_x = −2/7, tc = −r_y = 3/7,
#: ma = 6/7; s = ½(−1/3 + 1) = 1/3, t = ½(1/2 + 1) = 3/4; on 5×5: ⌊5/3⌋ = 1, ⌊15/4⌋ = 3.
CUBE = {"normal": [0, 0, 1], "eye": [2, 3, 6], "map": "cube", "size": 5}
CUBE_KEY = (F(-2, 7), F(-3, 7), F(6, 7), F(3), F(1, 3), F(3, 4), F(1), F(3))
#: N = (0, 0, 1), E = (−24, 0, 7) (|E| = 25): N·E = 7/25, R = (14/25)(0, 0, 1) − E/25
#: = (24/25, 0, 7/25); m = 2·√((24/25)² + (32/25)²) = 2·40/25 = 16/5;
#: s = (24/25)/(16/5) + ½ = 3/10 + ½ = 4/5, t = ½.
SPHERE = {"normal": [0, 0, 1], "eye": [-24, 0, 7], "map": "sphere"}
SPHERE_KEY = (F(24, 25), F(0), F(7, 25), F(16, 5), F(4, 5), F(1, 2))


def test_cube_key() -> None:
    assert K.expected(CUBE).values == CUBE_KEY
    assert K.check(CUBE, "-2/7 -3/7 6/7; +Z; 1/3 3/4; 1 3", "en").correct
    # German decimals, the face in other spellings
    for face in ("+Z", "+z", "pz", "PZ"):
        res = K.check(CUBE, f"-0,29 -0,43 0,86; {face}; 0,33 0,75; 1 3", "de")
        assert res.correct, (face, res)


def test_sphere_key() -> None:
    assert K.expected(SPHERE).values == SPHERE_KEY
    assert K.check(SPHERE, "24/25 0 7/25; 16/5; 4/5 1/2", "en").correct


def test_sphere_irrational_m_correctly_rounded() -> None:
    """E = (3, 0, 4)/5, N = z: R = (8/5)(0, 0, 1) − (3, 0, 4)/5 = (−3/5, 0, 4/5);
    m = 2·√(9/25 + 81/25) = 2·√(18/5); s = −(3/5)/m + ½ (50 digits with decimal)."""
    p = {"normal": [0, 0, 1], "eye": [3, 0, 4], "map": "sphere"}
    getcontext().prec = 50
    m = 2 * (Decimal(18) / 5).sqrt()
    s = Decimal("-0.6") / m + Decimal("0.5")
    vals = K.expected(p).values
    assert vals[:3] == (F(-3, 5), F(0), F(4, 5))
    assert vals[3] == float(m) and vals[4] == float(s) and vals[5] == F(1, 2)
    assert K.check(p, "-0.6 0 0.8; 3.79; 0.34 0.5", "en").correct


@pytest.mark.parametrize(
    ("text", "code"),
    [
        # −R = (2/7, 3/7, −6/7): −Z, sc = −r_x = −2/7, tc = −r_y = −3/7, ma = −6/7:
        # s = ½(−1/3 + 1) = 1/3, t = ½(−1/2 + 1) = 1/4, texel (1, 1)
        ("2/7 3/7 -6/7; -Z; 1/3 1/4; 1 1", "reflect-toward"),
        # unnormalised: N·E = 6, R = 12·(0, 0, 1) − (2, 3, 6) = (−2, −3, 6), same face, s, t
        ("-2 -3 6; +Z; 1/3 3/4; 1 3", "not-normalised"),
        # the smallest |component| is x, negative: −X, sc = r_z = 6/7, tc = −r_y = 3/7,
        # ma = −2/7: s = ½(3 + 1) = 2, t = ½(3/2 + 1) = 5/4, texels clamped to 4
        ("-2/7 -3/7 6/7; -X; 2 5/4; 4 4", "minor-axis"),
        ("-2/7 -3/7 6/7; +Z; 3/4 1/3; 3 1", "st-swapped"),
        ("-2/7 -3/7 6/7; +Z; 2/3 3/4; 3 3", "sc-sign"),
        ("-2/7 -3/7 6/7; +Z; 1/3 1/4; 1 1", "tc-sign"),
        # round instead of floor: ⌊5/3 + ½⌋ = 2, ⌊15/4 + ½⌋ = 4
        ("-2/7 -3/7 6/7; +Z; 1/3 3/4; 2 4", "texel-round"),
    ],
)
def test_cube_mistakes(text: str, code: str) -> None:
    res = K.check(CUBE, text, "en")
    assert res.code == code and not res.correct, res
    assert res.feedback == K.message(code, "en")
    assert "1/3" not in res.feedback and "3/4" not in res.feedback  # no value given away


@pytest.mark.parametrize(
    ("text", "code"),
    [
        # −R = (−24/25, 0, −7/25): m = 2·√(576/625 + 324/625) = 2·30/25 = 12/5,
        # s = −(24/25)/(12/5) + ½ = −2/5 + ½ = 1/10
        ("-24/25 0 -7/25; 12/5; 1/10 1/2", "reflect-toward"),
        # m = 2·|R| = 2: s = 12/25 + ½ = 49/50
        ("24/25 0 7/25; 2; 49/50 1/2", "sphere-no-plus-one"),
        # m = √(…) = 8/5: s = (24/25)/(8/5) + ½ = 3/5 + ½ = 11/10
        ("24/25 0 7/25; 8/5; 11/10 1/2", "sphere-no-factor-2"),
        ("24/25 0 7/25; 16/5; 3/10 0", "sphere-no-half"),
        ("24/25 0 7/25; 16/5; 1/2 4/5", "st-swapped"),
    ],
)
def test_sphere_mistakes(text: str, code: str) -> None:
    res = K.check(SPHERE, text, "en")
    assert res.code == code and not res.correct, res


def test_tie_follows_mesa() -> None:
    """N = (0, 0, 1), E = (−2, 2, 1) (|E| = 3): N·E = 1/3, R = (2/3)(0, 0, 1) − E/3
    = (2/3, −2/3, 1/3): |x| = |y| > |z|, so Mesa takes y: −Y; sc = r_x = 2/3, tc = −r_z = −1/3,
    ma = −2/3: s = ½(1 + 1) = 1, t = ½(−1/2 + 1) = 1/4. The other choice (+X) is 'tie-rule'."""
    p = {"normal": [0, 0, 1], "eye": [-2, 2, 1]}
    assert K.expected(p).values == (F(2, 3), F(-2, 3), F(1, 3), F(-2), F(1), F(1, 4))
    # +X: sc = −r_z = −1/3, tc = −r_y = 2/3, ma = 2/3: s = ¼, t = 1
    assert K.check(p, "2/3 -2/3 1/3; +X; 1/4 1", "en").code == "tie-rule"
    sol = K.explain(p, "en")
    assert any("Mesa" in c for c in (*sol.conventions, *(s.note for s in sol.steps)))


def test_follow_through_in_the_whole_answer() -> None:
    """A wrong R (−1/7, −3/7, 6/7), then face, s, t and texel from it: +Z, s = ½(−1/6 + 1)
    = 5/12, t = 3/4, texel (⌊25/12⌋, 3) = (2, 3): s and i earn follow-through credit."""
    res = K.check(CUBE, "-1/7 -3/7 6/7; +Z; 5/12 3/4; 2 3", "en")
    assert res.verdict is Verdict.PARTIAL
    assert res.basis == ("wrong", "correct", "correct", "correct", "follow-through", "correct",
                         "follow-through", "correct")  # fmt: skip


def test_steps_and_follow_through() -> None:
    names = [st.name for st in K.steps(CUBE)]
    assert names == ["NE", "R", "face", "st", "texel", "answer"]
    assert K.check_step(CUBE, "NE", "6/7", "en").correct
    # unnormalised N·E = 6 is named at its step
    assert K.check_step(CUBE, "NE", "6", "en").code == "not-normalised"
    # with the student's own N·E = 4/5 (a slip: 1/15 of the key 6/7 off):
    # R = 2·(4/5)·(0, 0, 1) − (2, 3, 6)/7 = (−2/7, −3/7, 8/5 − 6/7) = (−2/7, −3/7, 26/35)
    res = K.check_step(CUBE, "R", "-2/7 -3/7 26/35", "en", given={"NE": [F(4, 5)]})
    assert res.correct and "follow-through" in res.basis
    assert K.check_step(CUBE, "face", "-X", "en").code == "minor-axis"
    # from the student's own R (−2/7, −3/7, −6/7) (a sign slip in R_z, two of three right)
    # the major axis is still z, now negative: the face is −Z
    res = K.check_step(CUBE, "face", "-Z", "en", given={"R": [F(-2, 7), F(-3, 7), F(-6, 7)]})
    assert res.correct and res.basis == ("follow-through",)
    # from the student's own s, t = (1/3, 1/2) (s right, t a slip): texel (⌊5/3⌋, ⌊2.5⌋) = (1, 2)
    res = K.check_step(CUBE, "texel", "1 2", "en", given={"st": [F(1, 3), F(1, 2)]})
    assert res.correct and "follow-through" in res.basis
    # from s, t = (1/2, 1/2), nothing of it right and t 1/3 off: no evidence, no follow-through
    assert not K.check_step(CUBE, "texel", "2 2", "en", given={"st": [F(1, 2), F(1, 2)]}).correct
    assert [st.name for st in K.steps(SPHERE)] == ["NE", "R", "m", "st", "answer"]


def test_unreadable_face_is_a_format_error() -> None:
    res = K.check(CUBE, "-2/7 -3/7 6/7; Z; 1/3 3/4; 1 3", "en")
    assert res.verdict is Verdict.UNPARSEABLE


def test_canonical_text_writes_the_face_word() -> None:
    exp = K.expected(CUBE)
    assert exp.canonical("en") == "-0.29 -0.43 0.86; +Z; 0.33 0.75; 1 3"
    assert exp.canonical("de") == "-0,29 -0,43 0,86; +Z; 0,33 0,75; 1 3"


@pytest.mark.parametrize(
    ("params", "field"),
    [
        ({"normal": [0, 0, 1], "eye": [1, 1, 0]}, "eye"),  # N·E = 0: in the plane
        ({"normal": [0, 0, 1], "eye": [2, 3, 6], "wrap": "GL_SIDEWAYS"}, "wrap"),
        ({"normal": [0, 0, 1], "eye": [2, 3, 6], "map": "sphere", "wrap": "repeat"}, "wrap"),
        ({"normal": [0, 0, 1], "eye": [2, 3, -6]}, "eye"),  # N·E < 0: behind
        ({"normal": [0, 0, 0], "eye": [2, 3, 6]}, "normal"),
        ({"normal": [0, 0, 1], "eye": [2, 3, 6], "map": "sphere", "size": 4}, "size"),
        ({"normal": [0, 0, 1], "eye": [2, 3, 6], "map": "dual-paraboloid"}, "map"),
        ({"normal": [0, 0, 1], "eye": [2, 3, 6], "size": 0}, "size"),
        ({"normal": [0, 0, 1], "eye": [2, 3, 6], "colour": 1}, "colour"),
        ({"eye": [2, 3, 6]}, "normal"),
    ],
)
def test_validation_names_the_field(params: dict, field: str) -> None:
    with pytest.raises(SheetError) as e:
        K.validate(params, exercise="ex1")
    assert e.value.field == field


def test_validate_normal_form() -> None:
    assert K.validate({"normal": [0, 0, 1], "eye": [2, 3, 6]}) == {
        "normal": [0, 0, 1], "eye": [2, 3, 6], "map": "cube",
    }  # fmt: skip


def test_statements_and_solutions_in_both_languages() -> None:
    de, en = K.statement(CUBE, "de"), K.statement(CUBE, "en")
    assert "Beobachter" in de.text and "Cube-Map" in de.text and "viewer" in en.text
    assert "+X" in de.answer_format and "5×5" in en.text
    table = de.figures[0].data["rows"]
    assert ["+X", "−rz", "−ry", "rx"] in table and ["-Y", "+rx", "−rz", "ry"] in table
    for lang in ("de", "en"):
        sol = K.explain(CUBE, lang)
        assert sol.steps and "+Z" in sol.answer_exact
        assert K.check(CUBE, sol.answer_decimal, lang).correct
        sol = K.explain(SPHERE, lang)
        assert "16/5" in sol.answer_exact


def test_math_table_matches_the_convention() -> None:
    """docs/conventions.md §7's table, row by row, on r = (1, 2, 3)."""
    r = (F(1), F(2), F(3))
    rows = {1: (-3, -2, 1), -1: (3, -2, 1), 2: (1, 3, 2), -2: (1, -3, 2), 3: (1, -2, 3),
            -3: (-1, -2, 3)}  # fmt: skip
    for face, (sc, tc, ma) in rows.items():
        got = em.cube_coords(r, face)[:3]
        assert got == (F(sc), F(tc), F(ma)), face


def test_generated_variants() -> None:
    from cgtutor.sheets.sheet import generate

    maps = {generate("envmap", s).params["map"] for s in range(40)}
    assert maps == {"cube", "sphere"}
    for s in range(40):
        p = generate("envmap", s).params
        r = em.reflect(p["normal"], p["eye"])
        if p["map"] == "cube":
            mags = sorted((abs(c) for c in r), reverse=True)
            assert mags[0] > mags[1], (s, r)  # off ties


# --- directions of any length (issue 25) --------------------------------------------------------

#: N = (0, 1, 1), E = (1, 2, 3): |N| = √2, |E| = √14, N·E = 5, so N̂·Ê = 5/√28 and
#: R = (2·5/2·(0, 1, 1) − (1, 2, 3))/√14 = (−1, 3, 2)/√14. |d_y| = 3 is largest, positive: +Y;
#: sc = r_x, tc = r_z, ma = r_y: s = ½(−1/3 + 1) = 1/3, t = ½(2/3 + 1) = 5/6; on 8×8:
#: ⌊8/3⌋ = 2, ⌊20/3⌋ = 6. Sphere: m = 2·√(2 + 2·2/√14) (R_x² + R_y² + R_z² = 1).
IRRATIONAL = {"normal": [0, 1, 1], "eye": [1, 2, 3]}


def _sympy_r(n: list[int], e: list[int]) -> list:
    import sympy as sp

    nn, ee = sp.Matrix(n), sp.Matrix(e)
    nh, eh = nn / nn.norm(), ee / ee.norm()
    return list(2 * nh.dot(eh) * nh - eh)


def test_irrational_lengths_cube_key_exact_face_and_st() -> None:
    p = K.validate({**IRRATIONAL, "size": 8, "wrap": "GL_REPEAT"}, exercise="e")
    assert p["wrap"] == "GL_REPEAT"
    key = K.expected(p).values
    r = _sympy_r([0, 1, 1], [1, 2, 3])
    assert key[:3] == tuple(float(c.evalf(30)) for c in r)  # correctly rounded
    assert key[3:] == (F(2), F(1, 3), F(5, 6), F(2), F(6))
    assert K.check(p, "-0.27 0.80 0.53; +Y; 1/3 5/6; 2 6", "en").correct
    sol = K.explain(p, "en")
    assert "√14" in sol.steps[0].substitution and "(-1, 3, 2)/√14" in sol.steps[2].substitution
    assert "GL_REPEAT" in K.statement(p, "en").text


def test_irrational_lengths_sphere_key_correctly_rounded() -> None:
    import sympy as sp

    p = K.validate({**IRRATIONAL, "map": "sphere"})
    r = _sympy_r([0, 1, 1], [1, 2, 3])
    m = 2 * sp.sqrt(r[0] ** 2 + r[1] ** 2 + (r[2] + 1) ** 2)
    want = [*r, m, r[0] / m + sp.Rational(1, 2), r[1] / m + sp.Rational(1, 2)]
    got = K.expected(p).values
    for g, w in zip(got, want, strict=True):
        assert abs(Fraction(g) - Fraction(str(sp.N(w, 40)))) <= Fraction(abs(float(w))) * 2**-53


def test_irrational_lengths_ties_decided_exactly() -> None:
    """N = (1, 1, 1), E = (1, 0, 0): d = 2/3·(1, 1, 1) − (1, 0, 0) = (−1/3, 2/3, 2/3): |y| = |z|
    tie exactly, Mesa's rule gives +Z; scaling N or E keeps the direction and the tie."""
    for n, e in (([1, 1, 1], [1, 0, 0]), ([2, 2, 2], [2, 0, 0]), ([1, 1, 1], [3, 0, 0])):
        p = K.validate({"normal": n, "eye": e})
        assert K.expected(p).values[3] == 3  # +Z
    # |N| = √3, |E| = √2: N = (1, 1, 1), E = (1, 1, 0): d = 4/3·(1, 1, 1) − (1, 1, 0)
    # = (1/3, 1/3, 4/3): +Z with s = ½(1/4 + 1) = 5/8, t = ½(−1/4 + 1) = 3/8.
    p = K.validate({"normal": [1, 1, 1], "eye": [1, 1, 0]})
    assert K.expected(p).values[3:] == (F(3), F(5, 8), F(3, 8))


def test_irrational_lengths_mistakes_and_follow_through() -> None:
    p = K.validate({**IRRATIONAL, "size": 8})
    # not normalised: R = 2·5·(0, 1, 1) − (1, 2, 3) = (−1, 8, 7): +Y, s = ½(−1/8 + 1) = 7/16,
    # t = ½(7/8 + 1) = 15/16; texel (3, 7).
    res = K.check(p, "-1 8 7; +Y; 7/16 15/16; 3 7", "en")
    assert res.code == "not-normalised" and not res.correct, res
    # the student's own R (rounded) carries the face and (s, t): full follow-through credit
    res = K.check(p, "-0.27 0.80 0.53; +Y; 0.33 0.83; 2 6", "en")
    assert res.correct


def test_an_exact_tolerance_is_refused_where_the_key_is_irrational():
    """|E| = √14: R cannot be written exactly, so a zero absolute tolerance would let no
    answer pass; it is refused naming the field. With |E| = 7 it stays allowed."""
    with pytest.raises(SheetError) as err:
        K.validate({**IRRATIONAL, "tolerance": {"absolute": 0}}, exercise="e")
    assert err.value.field == "tolerance.absolute"
    K.validate({**CUBE, "tolerance": {"absolute": 0}})
