"""The ``lightmap`` kind: a texel colour modulated by a bilinearly sampled light map.

Reference values are worked by hand (docs/conventions.md §5, §7: u = s·w − ½, i0 = ⌊u⌋,
α = u − i0, GL_CLAMP_TO_EDGE; colour = texel ⊙ L) and written here as exact decimals.
"""

from __future__ import annotations

import json
import random
from fractions import Fraction as F  # noqa: N817 (short name keeps values readable)

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.math import maps

KIND = get_kind("lightmap")

#: 2×2 light map, row j = 0 first; coloured so that ⊙ shows per channel.
GRID = [
    [[1, "0.8", "0.6"], ["0.2", "0.4", "0.2"]],
    [["0.6", "0.6", 1], [0, "0.2", "0.4"]],
]
BASE = {"question": "value", "texel": ["0.8", "0.6", "0.4"], "lightmap": GRID, "st": ["0.3", "0.6"]}


def d(*xs: str) -> tuple[F, ...]:
    return tuple(F(x) for x in xs)


def mistake(params, code):
    return {m.code: m.values for m in KIND.misconceptions(params)}.get(code)


def test_key_by_hand():
    # u = 0.3·2 − ½ = 0.1: i0 = 0, α = 0.1; v = 0.6·2 − ½ = 0.7: j0 = 0, β = 0.7.
    # row 0: 0.9·(1, .8, .6) + 0.1·(.2, .4, .2) = (.92, .76, .56)
    # row 1: 0.9·(.6, .6, 1) + 0.1·(0, .2, .4) = (.54, .56, .94)
    # L = 0.3·row0 + 0.7·row1 = (.654, .62, .826); colour = (.8, .6, .4) ⊙ L
    exp = KIND.expected(BASE)
    assert exp.values == d("0.654", "0.62", "0.826", "0.5232", "0.372", "0.3304")
    assert all(isinstance(v, F) for v in exp.values)
    assert KIND.check(BASE, "0.654 0.620 0.826; 0.523 0.372 0.330", "en").correct
    assert KIND.check(BASE, "0,654 0,62 0,826; 0,523 0,372 0,33", "de").correct


def test_misconceptions_by_hand():
    # nearest: texel (⌊0.6⌋, ⌊1.2⌋) = (0, 1) = (.6, .6, 1)
    assert mistake(BASE, "lightmap-nearest") == d("0.6", "0.6", "1", "0.48", "0.36", "0.4")
    # no half texel: u = 0.6 (i0 = 0, α = .6), v = 1.2 (rows 1 and 2 → 1 clamped)
    assert mistake(BASE, "no-half-texel") == d("0.24", "0.36", "0.64", "0.192", "0.216", "0.256")
    # weights swapped: α' = .9, β' = .3 → rows (.28, .44, .24), (.06, .24, .46)
    assert mistake(BASE, "weights-swapped")[:3] == d("0.214", "0.38", "0.306")
    # s and t swapped (square map): sampled at (0.6, 0.3)
    assert mistake(BASE, "st-swapped")[:3] == d("0.414", "0.5", "0.346")
    assert mistake(BASE, "lightmap-added") == d("0.654", "0.62", "0.826", "1.454", "1.22", "1.226")
    assert mistake(BASE, "texel-forgotten") == d("0.654", "0.62", "0.826") * 2
    assert mistake(BASE, "repeat-not-clamp") is None  # no edge reached here


def test_each_mistake_is_named_and_costs_its_part():
    res = KIND.check(BASE, "0.654 0.62 0.826; 1.454 1.22 1.226", "en")
    assert res.code == "lightmap-added" and res.score == pytest.approx(0.5)
    assert "multipl" in res.feedback
    res = KIND.check(BASE, "0.6 0.6 1; 0.48 0.36 0.4", "en")
    assert res.code == "lightmap-nearest" and res.score == 0
    res = KIND.check(BASE, "0,24 0,36 0,64; 0,192 0,216 0,256", "de")
    assert res.code == "no-half-texel" and "½" in res.feedback


def test_edge_clamps():
    p = dict(BASE, st=["0.1", "0.6"])
    # u = −0.3: i0 = −1 → 0, i1 = 0, α = 0.7: column 0 only; β = 0.7
    assert KIND.expected(p).values[:3] == d("0.72", "0.66", "0.88")
    # GL_REPEAT would blend column 1 (i0 = −1 → 1) with weight 0.3
    assert mistake(p, "repeat-not-clamp")[:3] == d("0.522", "0.54", "0.718")


def test_follow_through_colour_from_own_light():
    # a slip in the light value (0.6 0.6 0.8 for 0.654 0.62 0.826, each within 10 %), the
    # colour computed correctly from it (c = 0.8 0.6 0.4, so 0.48 0.36 0.32): the colour part
    # earns follow-through (issue 21: follow-through from evidence of the method)
    res = KIND.check(BASE, "0.6 0.6 0.8; 0.48 0.36 0.32", "en")
    assert res.score == pytest.approx(0.5)
    assert res.basis[3:] == ("follow-through",) * 3
    # a guessed constant light (0.5 everywhere: no slip, no named mistake) founds nothing,
    # though the colour is c ⊙ 0.5
    res = KIND.check(BASE, "0.5 0.5 0.5; 0.4 0.3 0.2", "en")
    assert res.score == 0 and "follow-through" not in res.basis


def test_steps_and_follow_through():
    steps = KIND.steps(BASE)
    assert [s.name for s in steps] == ["ab", "light", "colour"]
    assert steps[0].key == d("0.1", "0.7")
    assert KIND.check_step(BASE, "ab", "0.1 0.7", "en").correct
    res = KIND.check_step(BASE, "ab", "0.6 0.2", "en")
    assert res.code == "no-half-texel"
    # α right, β = ½ a slip (half of the weights right), the light blended correctly from
    # them: rows (.92, .76, .56) and (.54, .56, .94) (test_key_by_hand), ½ each = (.73, .66, .75)
    given = {"ab": [F(1, 10), F(1, 2)]}
    st = KIND.steps(BASE, given)[1]
    assert st.expected.values == d("0.73", "0.66", "0.75")
    res = KIND.check_step(BASE, "light", "0.73 0.66 0.75", "en", given=given)
    assert res.correct and "follow-through" in res.basis
    # α = β = ½ (nothing right, far from the key): no evidence, no follow-through
    bad = {"ab": [F(1, 2), F(1, 2)]}
    assert not KIND.check_step(BASE, "light", "0.45 0.5 0.55", "en", given=bad).correct
    # the colour from the student's own light value (0.7, 0.6, 0.8), a slip of (.654, .62, .826):
    # (0.8, 0.6, 0.4) ⊙ (0.7, 0.6, 0.8) = (0.56, 0.36, 0.32)
    given2 = {"ab": [F(1, 10), F(1, 2)], "light": [F(7, 10), F(3, 5), F(4, 5)]}
    res = KIND.check_step(BASE, "colour", "0.7 0.6 0.8; 0.56 0.36 0.32", "en", given=given2)
    assert res.correct
    # added instead of multiplied: (0.8 + 0.7, 0.6 + 0.6, 0.4 + 0.8) = (1.5, 1.2, 1.2)
    res = KIND.check_step(BASE, "colour", "0.7 0.6 0.8; 1.5 1.2 1.2", "en", given=given2)
    assert res.code == "lightmap-added"


def test_phong_question():
    p = KIND.validate({"question": "phong"})
    exp = KIND.expected(p)
    assert exp.choices == ("A", "B", "C", "D", "E") and int(exp.values[0]) == 0
    assert KIND.check(p, "a)", "de").correct
    res = KIND.check(p, "B", "en")
    assert res.code == "resolution-only" and res.score == 0
    res = KIND.check(p, "C", "de")
    assert res.code == "specular-view-independent" and "Beobachter" in res.feedback
    st = KIND.statement(p, "de")
    assert "spekular" in st.text and "Beobachter" in st.text
    p2 = KIND.validate(
        {
            "question": "phong",
            "options": [
                "diffuse-view-dependent",
                "correct",
                "resolution-only",
                "interpolation-moves-highlight",
            ],
        }
    )
    assert int(KIND.expected(p2).values[0]) == 1
    assert KIND.explain(p2, "en").answer_exact == "B"


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"texel": [1, 2]}, "texel"),
        ({"texel": [1, -1, 0]}, "texel[1]"),
        ({"lightmap": []}, "lightmap"),
        ({"lightmap": [[[1, 1, 1]], [[1, 1, 1], [0, 0, 0]]]}, "lightmap[1]"),
        ({"lightmap": [[[1, 1, 1], [1, "x", 1]]]}, "lightmap[0][1][1]"),
        ({"st": [0.5]}, "st"),
        ({"st": [0.5, 500]}, "st[1]"),
        ({"base_size": [0, 4]}, "base_size[0]"),
        ({"question": "why"}, "question"),
        ({"colour": 1}, "colour"),
    ],
)
def test_validation_names_the_field(change, field):
    with pytest.raises(SheetError) as err:
        KIND.validate({**BASE, **change}, exercise="ex1")
    assert err.value.field == field and err.value.exercise == "ex1"


def test_validation_of_options():
    with pytest.raises(SheetError) as err:
        KIND.validate({"question": "phong", "options": ["correct", "resolution-only"]})
    assert err.value.field == "options"
    with pytest.raises(SheetError) as err:
        KIND.validate({"question": "phong", "texel": [1, 1, 1]})
    assert err.value.field == "texel"


def test_grey_numbers_and_normal_form():
    p = KIND.validate({**BASE, "lightmap": [[1, "0.5"], [0.25, 0]], "st": [0.5, 0.5]})
    assert p["lightmap"][0][1] == ["0.5", "0.5", "0.5"]
    assert KIND.validate(p) == p
    # the mean of the four texels (1 + 0.5 + 0.25 + 0)/4 = 0.4375
    assert KIND.expected(p).values[:3] == (F(7, 16),) * 3


def test_statements_and_solutions_in_both_languages():
    for lang in ("de", "en"):
        st = KIND.statement(BASE, lang)
        assert "GL_LINEAR" in st.text and "GL_CLAMP_TO_EDGE" in st.text
        sol = KIND.explain(BASE, lang)
        assert KIND.check(BASE, sol.answer_decimal, lang).correct
        assert any("⊙" in s.formula for s in sol.steps)
    assert "Light-Map" in KIND.statement(BASE, "de").text
    assert "0,654" in KIND.explain(BASE, "de").answer_exact


def test_generated_variants():
    seen = {"phong": 0, "edge": 0}
    for seed in range(200):
        p = KIND.validate(KIND.generate(random.Random(seed)))
        assert KIND.validate(json.loads(json.dumps(p))) == p
        if p["question"] == "phong":
            seen["phong"] += 1
            continue
        codes = {m.code for m in KIND.misconceptions(p)}
        seen["edge"] += "repeat-not-clamp" in codes
        assert {"lightmap-added", "lightmap-nearest", "no-half-texel"} <= codes
    assert seen["phong"] >= 20 and seen["edge"] >= 10


def test_math_agrees_with_texture_sample():
    # maps.bilinear_exact against the float sampler of cgtutor.math.texture on random grids
    import numpy as np

    from cgtutor.math import texture

    rng = random.Random(7)
    for _ in range(50):
        w, h = rng.randint(1, 5), rng.randint(1, 5)
        grid = [[[F(rng.randint(0, 10), 10)] * 3 for _ in range(w)] for _ in range(h)]
        s, t = F(rng.randint(-20, 120), 100), F(rng.randint(-20, 120), 100)
        ours = maps.bilinear_exact(grid, s, t).value[0]
        tex = np.array([[float(c[0]) for c in row] for row in grid])
        ref = texture.sample(tex, float(s), float(t), wrap_s="clamp", filter="linear")
        assert float(ours) == pytest.approx(float(ref), abs=1e-12)


def test_check_unparseable():
    res = KIND.check(BASE, "rot", "de")
    assert res.verdict is Verdict.UNPARSEABLE
