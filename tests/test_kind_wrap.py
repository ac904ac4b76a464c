"""Tests of the exercise kind ``wrap`` (docs/conventions.md §5)."""

from __future__ import annotations

import os
from fractions import Fraction

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict, distinct_misconceptions
from cgtutor.kinds.texturing.wrap import KIND
from cgtutor.sheets.sheet import generate

#: The generator's shares over these seeds (the full depth: 1,000; the quick depth: 250, the
#: same bounds).
GEN_SEEDS = range(1000 if os.environ.get("CGTUTOR_TEST_DEPTH") == "full" else 250)

B = -1  # the border colour in the answer key

#: docs/conventions.md §5, Mesa, 4 texels, NEAREST, s = 1.3, −0.2, 2.9, −1.1.
MESA = {"width": 4, "coords": [1.3, -0.2, 2.9, -1.1]}
MESA_KEY = (1, 3, 3, 3, 2, 0, 3, 3, 3, 0, 3, 0, B, B, B, B)


@pytest.fixture
def mesa():
    return KIND.validate(MESA)


def test_mesa_table(mesa):
    assert mesa["coords"] == ["1.3", "-0.2", "2.9", "-1.1"]  # exact decimals
    assert mesa["modes"] == ["GL_REPEAT", "GL_MIRRORED_REPEAT", "GL_CLAMP_TO_EDGE",
                             "GL_CLAMP_TO_BORDER"]  # fmt: skip
    exp = KIND.expected(mesa)
    assert exp.values == MESA_KEY
    assert exp.rows == (4, 4, 4, 4)
    assert exp.canonical("en") == "1 3 3 3; 2 0 3 3; 3 0 3 0; border border border border"
    assert exp.canonical("de") == "1 3 3 3; 2 0 3 3; 3 0 3 0; Rand Rand Rand Rand"


@pytest.mark.parametrize(
    "text",
    [
        "1 3 3 3; 2 0 3 3; 3 0 3 0; border border border border",
        "1 3 3 3\n2 0 3 3\n3 0 3 0\nRand Rand Rand Rand",
        "1,3,3,3; 2,0,3,3; 3,0,3,0; b,b,B,r",
        "1 3 3 3 / 2 0 3 3 / 3 0 3 0 / -1 -1 -1 -1",
        "[1 3 3 3] [2 0 3 3] [3 0 3 0] [BORDER border border border]",
    ],
)
def test_answer_forms(mesa, text):
    assert KIND.check(mesa, text).verdict is Verdict.CORRECT


def test_unparseable_and_wrong_count(mesa):
    res = KIND.check(mesa, "1 3 3 3; 2 0 3 3; 3 0 3 0; x b b b", "en")
    assert res.verdict is Verdict.UNPARSEABLE and "'x'" in res.feedback
    assert KIND.check(mesa, "1 3 3 3; 2 0 3 3; 1.5 0 3 0; b b b b").code == "format"
    assert KIND.check(mesa, "1 3 3").code == "wrong-count"


def test_misconceptions_on_mesa_table(mesa):
    mis = {m.code: m.values for m in KIND.misconceptions(mesa)}
    # repeat-for-mirrored: the mirrored row as REPEAT (1 3 3 3)
    assert mis["repeat-for-mirrored"] == (1, 3, 3, 3, 1, 3, 3, 3, 3, 0, 3, 0, B, B, B, B)
    # clamp-to-border-as-edge: the border row as CLAMP_TO_EDGE (3 0 3 0)
    assert mis["clamp-to-border-as-edge"] == (1, 3, 3, 3, 2, 0, 3, 3, 3, 0, 3, 0, 3, 0, 3, 0)
    # ceil: REPEAT ⌈5.2⌉=6→2, ⌈−0.8⌉=0, ⌈11.6⌉=12→0, ⌈−4.4⌉=−4→0;
    # MIRRORED s' = 0.7, 0.2, 0.9, 0.9: ⌈2.8⌉=3, ⌈0.8⌉=1, ⌈3.6⌉=4→3, 3;
    # EDGE 6→3, 0, 12→3, −4→0; BORDER 6→b, 0 (inside!), 12→b, −4→b
    assert mis["ceil-not-floor"] == (2, 0, 0, 0, 3, 1, 3, 3, 3, 0, 3, 0, B, 0, B, B)
    # negative-mod: −0.2 → 0.2·4 = 0.8 → 0; −1.1 → 0.1·4 = 0.4 → 0
    assert mis["negative-mod"] == (1, 0, 3, 0, 2, 0, 3, 3, 3, 0, 3, 0, B, B, B, B)
    # off texel boundaries the index-space mirror formula agrees: not a diagnosable mistake
    assert "index-space-mirror" not in mis
    texts = {
        "repeat-for-mirrored": "1 3 3 3; 1 3 3 3; 3 0 3 0; b b b b",
        "clamp-to-border-as-edge": "1 3 3 3; 2 0 3 3; 3 0 3 0; 3 0 3 0",
        "ceil-not-floor": "2 0 0 0; 3 1 3 3; 3 0 3 0; b 0 b b",
        "negative-mod": "1 0 3 0; 2 0 3 3; 3 0 3 0; b b b b",
    }
    for code, text in texts.items():
        res = KIND.check(mesa, text, "de")
        assert res.code == code and res.verdict is Verdict.PARTIAL
        assert res.feedback == KIND.message(code, "de")


# The key's zeros (MIRRORED s=−0.2, EDGE s=−0.2 and s=−1.1: positions 5, 9, 11) are what the
# all-zero answer gets right too: right, they earn no credit and do not count; changed by a
# mistake (position 5 in the MIRRORED row), they count.
GIVEN_AWAY = {5, 9, 11}


@pytest.mark.parametrize(
    ("code", "rows", "score"),
    [
        # the MIRRORED row (4–7, 5 included) costs its credit; REPEAT 4, EDGE 8 and 10,
        # BORDER 4 credited; 16 − 2 (9, 11) = 14 count
        ("repeat-for-mirrored", {1}, 10 / 14),
        # the BORDER row; REPEAT 4, MIRRORED 4, 6, 7, EDGE 8, 10; 16 − 3 count
        ("clamp-to-border-as-edge", {3}, 9 / 13),
        # the REPEAT row; MIRRORED 4, 6, 7, EDGE 8, 10, BORDER 4; 16 − 3 count
        ("negative-mod", {0}, 9 / 13),
        # ⌈·⌉ changes REPEAT, MIRRORED and BORDER; the EDGE row (clamped) keeps 8 and 10;
        # 16 − 2 count
        ("ceil-not-floor", {0, 1, 3}, 2 / 14),
    ],
)
def test_a_mistake_costs_its_rows(mesa, code, rows, score):
    exp = KIND.expected(mesa)
    assert exp.parts == ((0, 1, 2, 3), (4, 5, 6, 7), (8, 9, 10, 11), (12, 13, 14, 15))
    (mis,) = [m for m in KIND.misconceptions(mesa) if m.code == code]
    res = KIND.check(mesa, exp.text_for(mis.values, "en"), "en")
    assert res.code == code
    for k, b in enumerate(res.basis):
        if k // 4 in rows:
            assert b == "mistake", (k, b)
        else:
            assert b == ("given-away" if k in GIVEN_AWAY else "correct"), (k, b)
    assert res.score == pytest.approx(score)


def test_null_answer_scores_nothing(mesa):
    res = KIND.check(mesa, "0 0 0 0; 0 0 0 0; 0 0 0 0; 0 0 0 0", "en")
    assert res.code == "all-zero" and res.score == 0


def test_index_space_mirror_on_a_boundary():
    # docs/conventions.md §5: w = 2, s = −0.5: coordinate-space rule 1, index-space formula 0.
    # s = 1.3: f = 1 odd, s' = 0.7, ⌊1.4⌋ = 1; index space ⌊2.6⌋ = 2 → 1 − mirror(0) = 1.
    p = KIND.validate({"width": 2, "coords": [-0.5, 1.3], "modes": ["GL_MIRRORED_REPEAT"]})
    exp = KIND.expected(p)
    assert exp.values == (1, 1) and exp.rows is None
    assert KIND.check(p, "0 1").code == "index-space-mirror"
    sol = KIND.explain(p, "en")
    assert any("index-space formula: 0" in s.substitution for s in sol.steps)
    assert any("decides the answer" in c for c in sol.conventions)


def test_edges_from_reference():
    # s = 1: REPEAT s' = 0 → 0; MIRRORED f = 1 odd → s' = 1 → ⌊4⌋ clamped to 3;
    # EDGE clamp to 7/8 → 3; BORDER ⌊4⌋ = 4 ≥ w → border.
    # s = 2: REPEAT 0; MIRRORED f = 2 even → 0; EDGE 3; BORDER border.
    # s = −2: REPEAT 0; MIRRORED f = −2 even → s' = 0 → 0; EDGE 0; BORDER border.
    p = KIND.validate({"width": 4, "coords": [1, 2, -2]})
    assert KIND.expected(p).values == (0, 0, 0, 3, 0, 0, 3, 3, 0, B, B, B)
    # w = 1: every mode but border picks texel 0; s = 0.5 is inside for border too
    p1 = KIND.validate({"width": 1, "coords": [-0.7, 0.5, 3.2]})
    assert KIND.expected(p1).values == (0, 0, 0, 0, 0, 0, 0, 0, 0, B, 0, B)


def test_mirror_clamp_to_edge():
    # |−0.2| = 0.2 → ⌊0.8⌋ = 0; |−1.1| = 1.1 clamped to 7/8 → 3; 0.6 → ⌊2.4⌋ = 2
    p = KIND.validate({"width": 4, "coords": ["-0.2", "-1.1", "0.6"],
                       "modes": ["mirror_clamp"]})  # fmt: skip
    assert p["modes"] == ["GL_MIRROR_CLAMP_TO_EDGE"]
    assert KIND.expected(p).values == (0, 3, 2)


def test_statements_and_explanation(mesa):
    de = KIND.statement(mesa, "de")
    en = KIND.statement(mesa, "en")
    assert "4 Texel breit" in de.text and "4 texels wide" in en.text
    assert "Rand" in de.answer_format and "border" in en.answer_format
    sol = KIND.explain(mesa, "en")
    assert [s.exact for s in sol.steps] == ["1 3 3 3", "2 0 3 3", "3 0 3 0",
                                            "border border border border"]  # fmt: skip
    assert "s = 1.3: s' = 0.7, ⌊0.7·4⌋ = 2 → 2" in sol.steps[1].substitution
    assert any("coordinate-space rule" in c for c in sol.conventions)
    assert KIND.check(mesa, KIND.explain(mesa, "de").answer_decimal).correct


@pytest.mark.parametrize(
    ("params", "field"),
    [
        ({"width": 0, "coords": [1.3]}, "width"),
        ({"width": 17, "coords": [1.3]}, "width"),
        ({"width": 4.5, "coords": [1.3]}, "width"),
        ({"width": 4, "coords": "1.3"}, "coords"),
        ({"width": 4, "coords": []}, "coords"),
        ({"width": 4, "coords": [1.3, "zwei"]}, "coords[1]"),
        ({"width": 4, "coords": [1.3], "modes": ["GL_CLAMP"]}, "modes[0]"),
        ({"width": 4, "coords": [1.3], "modes": ["repeat", "GL_REPEAT"]}, "modes"),
        ({"width": 4, "coords": [1.3], "filter": "GL_LINEAR"}, "filter"),
        ({"width": 4, "coords": [1.3], "filter": "cubic"}, "filter"),
        ({"width": 4, "coords": [1.3], "border": "b"}, "border"),
        ({"coords": [1.3]}, "width"),
    ],
)
def test_validation_names_the_field(params, field):
    with pytest.raises(SheetError) as info:
        KIND.validate(params, exercise="w")
    assert info.value.field == field


def test_validate_is_idempotent(mesa):
    assert KIND.validate(mesa) == mesa
    # exact decimals: 0.75·4 = 3 exactly (REPEAT texel 3), and 2.675 stays 2.675
    p = KIND.validate({"width": 4, "coords": [0.75, 2.675], "modes": ["GL_REPEAT"]})
    assert p["coords"] == ["0.75", "2.675"]
    # 2.675: s' = 0.675, ·4 = 2.7 → 2
    assert KIND.expected(p).values == (3, 2)


def test_generated_exercises_mix_inside_and_outside():
    """Every variant has a coordinate inside [0, 1] (where all modes agree) and ones outside,
    below 0 and above 1 (where they differ); none on a texel boundary; the four named
    mistakes each give their own answer, and none the all-zero one."""
    for seed in GEN_SEEDS:
        p = generate("wrap", seed).params
        w = p["width"]
        coords = [Fraction(s) for s in p["coords"]]
        assert 2 <= w <= 8 and 3 <= len(coords) <= 4
        assert any(0 < s < 1 for s in coords), seed
        assert any(s < 0 for s in coords) and any(s > 1 for s in coords), seed
        assert all((s * w).denominator != 1 for s in coords)
        assert all((s * 10).denominator == 1 for s in coords)
        exp = KIND.expected(p)
        wrong = KIND.kept_apart(p)  # the finer mistakes may coincide with these
        assert {m.code for m in wrong} == {"repeat-for-mirrored", "clamp-to-border-as-edge",
                                           "ceil-not-floor", "negative-mod"}, seed  # fmt: skip
        assert distinct_misconceptions(exp, wrong, KIND.null_answers(p)), seed
        # the key is never the all-zero answer (the border row has the border colour)
        zeros = exp.text_for([0] * len(exp.values), "en")
        assert KIND.check(p, zeros, "en").code == "all-zero", seed
        # inside [0, 1] every mode picks ⌊s·w⌋
        n = len(coords)
        for k, s in enumerate(coords):
            if 0 < s < 1:
                assert {exp.values[m * n + k] for m in range(4)} == {int(s * w)}


GOLDEN = {
    1: {"width": 4, "coords": ["1.1", "-2.3", "0.8"]},
    2: {"width": 3, "coords": ["-1.9", "0.5", "1.7", "1.8"]},
    3: {"width": 4, "coords": ["0.6", "2.9", "-0.2", "1.4"]},
}
ALL_MODES = ["GL_REPEAT", "GL_MIRRORED_REPEAT", "GL_CLAMP_TO_EDGE", "GL_CLAMP_TO_BORDER"]


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("wrap", seed).params == {**GOLDEN[seed], "modes": ALL_MODES}
