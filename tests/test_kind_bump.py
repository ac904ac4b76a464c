"""The ``bump`` kind: Blinn's perturbed normal N' = normalize(N − h_u·T − h_v·B) and its
diffuse term (docs/conventions.md §7).

Reference values are worked by hand (squares and roots written out below) and checked to
1e-4, the exact ones (differences, |n|², rational cosines) exactly.
"""

from __future__ import annotations

import json
import math
import random
from fractions import Fraction as F  # noqa: N817 (short name keeps values readable)

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.math import maps

KIND = get_kind("bump")

HEIGHTS = [[0, "0.1", "0.3"], ["0.1", "0.2", "0.5"], ["0.2", "0.4", "0.6"]]
BASE = {"question": "value", "heights": HEIGHTS, "at": [1, 1], "differences": "central",
        "light": [2, 1, 2]}  # fmt: skip
ROOT17 = 4.123105625617661  # √17 by hand (4.1231² ≈ 16.99995)


def mistake(params, code):
    return {m.code: m.values for m in KIND.misconceptions(params)}.get(code)


def test_central_key_by_hand():
    # h_u = (0.5 − 0.1)/2 = 0.2, h_v = (0.4 − 0.1)/2 = 0.15
    # n = (−0.2, −0.15, 1), |n|² = 0.04 + 0.0225 + 1 = 17/16, N' = (−0.8, −0.6, 4)/√17
    # L = (2, 1, 2)/3; n·l = −0.4 − 0.15 + 2 = 1.45; N'·L = 1.45·4/(3√17) = 5.8/(3√17)
    exp = KIND.expected(BASE)
    v = exp.values
    assert v[:2] == (F(1, 5), F(3, 20))
    assert [float(x) for x in v[2:5]] == pytest.approx([-0.8 / ROOT17, -0.6 / ROOT17,
                                                        4 / ROOT17], abs=1e-12)  # fmt: skip
    assert float(v[5]) == pytest.approx(5.8 / (3 * ROOT17), abs=1e-12)  # 0.46891
    assert v[6] == F(2, 3)
    assert KIND.check(BASE, "0.2 0.15; -0.194 -0.146 0.970; 0.469 0.667", "en").correct
    assert KIND.check(BASE, "0,2 0,15; −0,194 −0,146 0,970; 0,469 0,667", "de").correct


def test_forward_key_by_hand():
    p = dict(BASE, differences="forward")
    # h_u = 0.5 − 0.2 = 0.3, h_v = 0.4 − 0.2 = 0.2; |n|² = 1.13; n·l = −0.6 − 0.2 + 2 = 1.2
    v = KIND.expected(p).values
    assert v[:2] == (F(3, 10), F(1, 5))
    r = 1.0630145812734648  # √1.13
    assert float(v[2]) == pytest.approx(-0.3 / r, abs=1e-12)
    assert float(v[5]) == pytest.approx(1.2 / (3 * r), abs=1e-12)  # 0.37629
    # the other differences are a named mistake in both directions
    assert mistake(p, "central-not-forward")[:2] == (F(1, 5), F(3, 20))
    assert mistake(BASE, "forward-not-central")[:2] == (F(3, 10), F(1, 5))


def test_misconceptions_by_hand():
    # no renormalisation: n itself and n·L = 1.45/3
    m = mistake(BASE, "no-renormalize")
    assert m[2:5] == (F(-1, 5), F(-3, 20), F(1)) and m[5] == F(29, 60)
    # N + h_u·T + h_v·B: (0.2, 0.15, 1)/√(17/16); n·l = 0.4 + 0.15 + 2 = 2.55
    m = mistake(BASE, "height-sign")
    assert float(m[2]) == pytest.approx(0.8 / ROOT17, abs=1e-12)
    assert float(m[5]) == pytest.approx(2.55 * 4 / (3 * ROOT17), abs=1e-9)  # 0.82462
    # central without ½: h_u = 0.4, h_v = 0.3
    assert mistake(BASE, "central-no-half")[:2] == (F(2, 5), F(3, 10))
    # diffuse with the unperturbed normal: N·L = 2/3 twice
    assert mistake(BASE, "unperturbed-diffuse")[5:] == (F(2, 3), F(2, 3))
    # light not normalised: n'·l and N·l = 2
    m = mistake(BASE, "light-not-normalized")
    assert float(m[5]) == pytest.approx(5.8 / ROOT17, abs=1e-9) and m[6] == 2
    assert mistake(BASE, "axes-swapped")[:2] == (F(3, 20), F(1, 5))


def test_mistakes_are_named_when_answered():
    res = KIND.check(BASE, "0.2 0.15; -0.2 -0.15 1; 0.483 0.667", "en")
    assert res.code == "no-renormalize" and 0 < res.score < 1
    res = KIND.check(BASE, "0.2 0.15; 0.194 0.146 0.970; 0.825 0.667", "en")
    assert res.code == "height-sign"
    res = KIND.check(BASE, "0.2 0.15; -0.194 -0.146 0.970; 0.667 0.667", "en")
    assert res.code == "unperturbed-diffuse"
    assert res.score == pytest.approx(6 / 7)
    assert "N'" in res.feedback


def test_follow_through_from_own_differences():
    # wrong h_u, right h_v: (0.4, 0.15) for (0.2, 0.15), a slip in one difference (evidence
    # of the method, issue 21); N' = (−0.4, −0.15, 1)/√1.1825 and its cosine with
    # L = (2, 1, 2)/3, (−0.8 − 0.15 + 2)/(3·√1.1825), from them: credited
    r = math.sqrt(1.1825)
    np_ = [-0.4 / r, -0.15 / r, 1 / r]
    dprime = (-0.8 - 0.15 + 2) / (3 * r)
    text = f"0.4 0.15; {np_[0]:.3f} {np_[1]:.3f} {np_[2]:.3f}; {dprime:.3f} 0.667"
    res = KIND.check(BASE, text, "en")
    assert res.basis[1] == "correct" and res.basis[2:6] == ("follow-through",) * 4
    assert res.basis[6] == "correct"
    assert res.score == pytest.approx(6 / 7)


def test_steps():
    steps = KIND.steps(BASE)
    assert [s.name for s in steps] == ["dh", "Np", "answer"]
    assert KIND.check_step(BASE, "dh", "0.2 0.15", "en").correct
    assert KIND.check_step(BASE, "dh", "0.3 0.2", "en").code == "forward-not-central"
    assert KIND.check_step(BASE, "Np", "-0.2 -0.15 1", "en").code == "no-renormalize"
    # follow-through from a slip (h_u wrong, h_v right: evidence of the method), as in a
    # whole answer: N' = (−0.4, −0.15, 1)/√1.1825
    given = {"dh": [F(2, 5), F(3, 20)]}
    r = math.sqrt(1.1825)
    text = f"{-0.4 / r:.3f} {-0.15 / r:.3f} {1 / r:.3f}"
    res = KIND.check_step(BASE, "Np", text, "en", given=given)
    assert res.correct and "follow-through" in res.basis
    # from (0.4, 0), nothing of it right and far from the key, no evidence: N' from it
    # (−0.4, 0, 1)/√1.16 earns nothing (issue 21)
    given = {"dh": [F(2, 5), F(0)]}
    r = math.sqrt(1.16)
    res = KIND.check_step(BASE, "Np", f"{-0.4 / r:.3f} 0 {1 / r:.3f}", "en", given=given)
    assert not res.correct and res.score == 0


def test_gouraud_question():
    p = KIND.validate({"question": "gouraud"})
    exp = KIND.expected(p)
    assert exp.choices is not None and int(exp.values[0]) == 0
    assert KIND.check(p, "A", "en").correct
    res = KIND.check(p, "b", "de")
    assert res.code == "gouraud-interpolates-normals" and "Phong" in res.feedback
    assert "Gouraud" in KIND.statement(p, "de").text
    assert KIND.explain(p, "de").answer_exact == "A"


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"heights": [[1, 2]]}, "heights"),
        ({"heights": [[1, 2, 3], [1, 2]]}, "heights[1]"),
        ({"at": [0, 1]}, "at[0]"),  # central differences need i − 1
        ({"at": [1, 2]}, "at[1]"),  # and j + 1
        ({"differences": "backward"}, "differences"),
        ({"tangent": [1, 1, 0]}, "tangent"),
        ({"tangent": [1, 0, 0], "bitangent": [1, 0, 0]}, "bitangent"),
        ({"light": [0, 0, 0]}, "light"),
        ({"tolerance": {"absolute": 0}}, "tolerance.absolute"),
        ({"normal": [0, 0, 1]}, "normal"),
    ],
)
def test_validation_names_the_field(change, field):
    with pytest.raises(SheetError) as err:
        KIND.validate({**BASE, **change}, exercise="b1")
    assert err.value.field == field and err.value.exercise == "b1"


def test_forward_allows_the_first_row_and_column():
    p = KIND.validate({**BASE, "differences": "forward", "at": [0, 0]})
    # h_u = 0.1 − 0 and h_v = 0.1 − 0 at (0, 0)
    assert KIND.expected(p).values[:2] == (F(1, 10), F(1, 10))
    assert "central-not-forward" not in {m.code for m in KIND.misconceptions(p)}


def test_rotated_frame():
    # the floor: T = (1, 0, 0), B = (0, 0, −1), N = T × B = (0, 1, 0)
    p = KIND.validate({**BASE, "tangent": [1, 0, 0], "bitangent": [0, 0, -1]})
    v = KIND.expected(p).values
    # n = N − 0.2·T − 0.15·B = (−0.2, 1, 0.15), |n|² = 17/16; N·L = 1/3
    assert float(v[3]) == pytest.approx(4 / ROOT17, abs=1e-12)
    assert float(v[4]) == pytest.approx(0.6 / ROOT17, abs=1e-12)
    assert v[6] == F(1, 3)


def test_statements_and_solutions_in_both_languages():
    for lang in ("de", "en"):
        st = KIND.statement(BASE, lang)
        assert "N' = n/|n|" in st.text and "n = N − h_u·T − h_v·B" in st.text
        sol = KIND.explain(BASE, lang)
        assert KIND.check(BASE, sol.answer_decimal, lang).correct
    de = KIND.explain(BASE, "de")
    assert "√17" in de.answer_exact or "√1,0625" in de.answer_exact
    assert "zentralen Differenzen" in KIND.statement(BASE, "de").text
    assert "Vorwärtsdifferenzen" in KIND.statement(dict(BASE, differences="forward"), "de").text


def test_generated_variants():
    kinds = {"gouraud": 0, "central": 0, "forward": 0}
    for seed in range(150):
        p = KIND.validate(KIND.generate(random.Random(seed)))
        assert KIND.validate(json.loads(json.dumps(p))) == p
        if p["question"] == "gouraud":
            kinds["gouraud"] += 1
            continue
        kinds[p["differences"]] += 1
        codes = {m.code for m in KIND.misconceptions(p)}
        assert {"no-renormalize", "height-sign", "unperturbed-diffuse"} <= codes
    assert min(kinds.values()) >= 15, kinds


def test_sqrt_ratio_is_correctly_rounded():
    # against a 60-digit decimal square root (independent of the integer method)
    from decimal import Decimal, getcontext

    getcontext().prec = 60
    rng = random.Random(3)
    for _ in range(300):
        p = F(rng.randint(-999, 999), rng.randint(1, 99))
        q = F(rng.randint(1, 10**6), rng.randint(1, 999))
        got = maps.sqrt_ratio(p, q)
        ref = (
            Decimal(p.numerator)
            / Decimal(p.denominator)
            / (Decimal(q.numerator) / Decimal(q.denominator)).sqrt()
        )
        if isinstance(got, F):
            assert Decimal(got.numerator) / Decimal(got.denominator) == pytest.approx(ref)
            continue
        lo, hi = math.nextafter(got, -math.inf), math.nextafter(got, math.inf)
        err = abs(Decimal(got) - ref)
        assert err <= abs(Decimal(lo) - ref) and err <= abs(Decimal(hi) - ref)
