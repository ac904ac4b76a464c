"""Tests for the exercise kind ``mesh-count`` (docs/conventions.md §2)."""

from __future__ import annotations

import os

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict, distinct_misconceptions
from cgtutor.sheets.sheet import generate

K = get_kind("mesh-count")
SLIDES_256 = {"sphere_triangles": 256, "covered_pixels": 12000}
UV_16_9 = {"sphere": {"slices": 16, "rings": 9}, "covered_pixels": 12000}
#: The generator's shares over these seeds (the full depth: 1,000; the quick depth: 250, the
#: same bounds).
GEN_SEEDS = range(1000 if os.environ.get("CGTUTOR_TEST_DEPTH") == "full" else 250)


def _key(params):
    return tuple(int(v) for v in K.expected(K.validate(params)).values)


# -- answer keys -----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("params", "key"),
    [
        # a closed triangulated sphere, T = 256: V = T/2 + 2 = 130 (Euler: V − 3T/2 + T = 2)
        (SLIDES_256, (256, 130, 12000)),
        # s = 16, r = 9: T = 2·16·8 = 256, V = 16·8 + 2 = 130
        ({"sphere": {"slices": 16, "rings": 9}, "covered_pixels": 12000}, (256, 130, 12000)),
        # T = 1024: V = 512 + 2 = 514
        ({"sphere_triangles": 1024, "covered_pixels": 5000}, (1024, 514, 5000)),
        # T = 16384: V = 8192 + 2 = 8194
        ({"sphere_triangles": 16384, "covered_pixels": 40000}, (16384, 8194, 40000)),
        # any even T: T = 6 (a double pyramid over a triangle), V = 3 + 2 = 5
        ({"sphere_triangles": 6, "covered_pixels": 50}, (6, 5, 50)),
        # 40 fragments per triangle on average: P = 40·256 = 10240
        ({"sphere": {"slices": 16, "rings": 9}, "fragments_per_triangle": 40}, (256, 130, 10240)),
        # not shared: Gouraud 3·256 = 768
        ({**SLIDES_256, "shared": False}, (256, 768, 12000)),
        # s = 4, r = 3: T = 2·4·2 = 16, V = 4·2 + 2 = 10
        ({"sphere": {"slices": 4, "rings": 3}, "covered_pixels": 900}, (16, 10, 900)),
        # a cube: 12 triangles, 8 vertices; unshared 3·12 = 36
        ({"mesh": {"triangles": 12, "vertices": 8}, "covered_pixels": 700}, (12, 8, 700)),
        (
            {"mesh": {"triangles": 12, "vertices": 8}, "shared": False, "covered_pixels": 700},
            (12, 36, 700),
        ),
    ],
)
def test_answer_keys(params, key):
    assert _key(params) == key
    p = K.validate(params)
    assert K.check(p, " ".join(map(str, key)), "de").verdict is Verdict.CORRECT
    assert K.check(p, K.expected(p).canonical("de"), "de").correct


# -- misconceptions ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "code"),
    [
        ("256 768 12000", "gouraud-three-per-triangle"),  # 3·256
        ("256 256 12000", "gouraud-once"),
        ("256 130 130", "phong-per-vertex"),
        ("256 130 768", "phong-three"),
        ("256 130 256", "phong-once"),
    ],
)
def test_slides_sphere_misconceptions(text, code):
    res = K.check(K.validate(SLIDES_256), text, "en")
    assert res.code == code
    assert res.verdict is not Verdict.CORRECT
    de, en = K.messages[code]
    assert not any(n in de + en for n in ("256", "130", "12000", "12 000"))


def test_uv_sphere_misconceptions():
    p = K.validate(UV_16_9)
    res = K.check(p, "256 144 12000", "en")  # s·r = 16·9 vertices
    # Phong = 12000 is copied from the statement (16 9 12000 is a null answer): right, but no
    # credit and not counted; flat right: 1 of 2
    assert res.code == "vertices-formula" and res.basis == ("correct", "mistake", "given-away")
    assert res.score == pytest.approx(1 / 2)
    # a closed sphere given by its triangle count has no s and r to multiply
    assert "vertices-formula" not in {m.code for m in K.misconceptions(K.validate(SLIDES_256))}


def test_fragments_per_triangle():
    # s = 16, r = 9, 40 fragments per triangle: T = 256, V = 130, P = 40·256 = 10240
    p = K.validate({"sphere": {"slices": 16, "rings": 9}, "fragments_per_triangle": 40})
    res = K.check(p, "256 130 40", "en")  # the average taken for the whole mesh
    assert res.code == "fragments-per-triangle" and res.score == pytest.approx(2 / 3)
    # the statement's numbers copied (s, r, f): a null answer, no credit
    res = K.check(p, "16 9 40", "en")
    assert res.code == "copied-input" and res.score == 0
    assert K.check(p, "0 0 0", "en").code == "all-zero"
    text = K.statement(p, "en").text
    assert "40 fragments per triangle on average" in text
    assert not any(str(v) in text for v in (256, 130, 10240))
    sol = K.explain(p, "en")
    assert sol.answer_exact == "256 130 10240"
    assert any(s.substitution == "P = f·T = 40·256" for s in sol.steps)


def test_unshared_misconceptions():
    p = K.validate({**SLIDES_256, "shared": False})
    assert K.check(p, "256 130 12000", "en").code == "gouraud-shared-assumed"
    assert K.check(p, "256 256 12000", "en").code == "gouraud-once"
    assert K.check(p, "256 768 768", "en").code == "phong-per-vertex"
    codes = {m.code for m in K.misconceptions(p)}
    assert "gouraud-three-per-triangle" not in codes and len(codes) >= 3


def test_vertices_formula_only_for_spheres():
    p = K.validate({"mesh": {"triangles": 12, "vertices": 8}, "covered_pixels": 700})
    assert "vertices-formula" not in {m.code for m in K.misconceptions(p)}


# -- validation ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("params", "field"),
    [
        ({"covered_pixels": 100}, "sphere"),
        (
            {"sphere_triangles": 256, "mesh": {"triangles": 1, "vertices": 3}, "covered_pixels": 1},
            "mesh",
        ),
        # a closed triangle mesh has 3T = 2E: T is even, and at least 4 (a tetrahedron)
        ({"sphere_triangles": 255, "covered_pixels": 100}, "sphere_triangles"),
        ({"sphere_triangles": 2, "covered_pixels": 100}, "sphere_triangles"),
        ({"sphere_triangles": 256.0, "covered_pixels": 100}, "sphere_triangles"),
        ({"sphere": {"slices": 2, "rings": 9}, "covered_pixels": 100}, "sphere.slices"),
        ({"sphere": {"slices": 16}, "covered_pixels": 100}, "sphere.rings"),
        ({"sphere": {"slices": 16, "rings": 9, "radius": 1}, "covered_pixels": 100}, "radius"),
        ({"sphere": 16, "covered_pixels": 100}, "sphere"),
        ({"mesh": {"triangles": 12, "vertices": 2}, "covered_pixels": 100}, "mesh.vertices"),
        ({"mesh": {"triangles": 12, "vertices": 37}, "covered_pixels": 100}, "mesh.vertices"),
        ({"mesh": {"triangles": 0, "vertices": 3}, "covered_pixels": 100}, "mesh.triangles"),
        ({**SLIDES_256, "shared": "yes"}, "shared"),
        ({"sphere_triangles": 256}, "fragments_per_triangle"),
        ({"sphere_triangles": 256, "covered_pixels": -1}, "covered_pixels"),
        ({"sphere_triangles": 256, "fragments_per_triangle": 0}, "fragments_per_triangle"),
        ({**SLIDES_256, "fragments_per_triangle": 4}, "covered_pixels"),
        ({**SLIDES_256, "culling": True}, "culling"),
        ({**SLIDES_256, "tolerance": "exact"}, "tolerance"),
    ],
)
def test_validation_errors_name_the_field(params, field):
    with pytest.raises(SheetError) as err:
        K.validate(params, exercise="m")
    assert err.value.field == field


def test_validate_normalises():
    p = K.validate({**SLIDES_256, "tolerance": {"absolute": 0}})
    assert p == {"sphere_triangles": 256, "shared": True, "covered_pixels": 12000}
    assert K.validate(p) == p


# -- statement and explanation ----------------------------------------------------------------
def test_statements_de_en():
    p = K.validate(SLIDES_256)
    de, en = K.statement(p, "de"), K.statement(p, "en")
    # the slides give only the count: no construction is claimed for it
    assert "256 Dreiecken" in de.text and "geschlossene, triangulierte Kugel" in de.text
    assert "s =" not in de.text and "UV" not in en.text
    assert "12000" in de.text.replace("\u202f", "")
    assert "share" in en.text and "count every fragment that rasterization produces" in en.text
    # no claim about the depth test either way
    assert "depth test" not in en.text and "Tiefentest" not in de.text
    assert "exakt" in de.answer_format and "exactly" in en.answer_format
    # the sphere form asks for the counts: they are not given away
    q = K.validate(UV_16_9)
    assert "256" not in K.statement(q, "en").text and "130" not in K.statement(q, "en").text
    u = K.validate({**SLIDES_256, "shared": False})
    assert "nothing is shared" in K.statement(u, "en").text


def test_explain_slides_sphere():
    p = K.validate(SLIDES_256)
    sol = K.explain(p, "en")
    assert sol.answer_exact == "256 130 12000"
    assert K.check(p, sol.answer_decimal, "en").correct
    # Euler, for any closed triangulated sphere: V = 256/2 + 2
    euler = sol.steps[0]
    assert euler.formula == "V − E + T = 2, E = 3T/2 ⇒ V = T/2 + 2"
    assert euler.substitution == "V = 256/2 + 2 = 128 + 2" and euler.exact == "130"
    assert [s.exact for s in sol.steps] == ["130", "256", "130", "12000"]
    notes = " ".join(s.note for s in sol.steps)
    assert "hidden" not in notes and "depth test" not in notes
    uv = K.explain(K.validate(UV_16_9), "en")
    subs = [s.substitution for s in uv.steps]
    assert "T = 2·16·(9 − 1) = 2·16·8" in subs
    assert "V = 16·(9 − 1) + 2 = 16·8 + 2" in subs
    assert [s.exact for s in uv.steps] == ["256", "130", "256", "130", "12000"]
    assert K.explain(K.validate(UV_16_9), "de").steps[0].title == "Dreiecke der UV-Kugel"


def test_explain_unshared_mesh():
    p = K.validate({"mesh": {"triangles": 12, "vertices": 8}, "shared": False,
                    "covered_pixels": 700})  # fmt: skip
    sol = K.explain(p, "en")
    assert sol.answer_exact == "12 36 700"
    assert any(s.substitution == "3·T = 3·12" for s in sol.steps)


# -- generation ----------------------------------------------------------------------------------
GOLDEN = {
    0: {"sphere": {"slices": 23, "rings": 8}, "shared": True, "fragments_per_triangle": 31},
    4: {"sphere": {"slices": 128, "rings": 65}, "shared": True, "fragments_per_triangle": 32},
    7: {"sphere": {"slices": 11, "rings": 16}, "shared": False, "fragments_per_triangle": 56},
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("mesh-count", seed).params == GOLDEN[seed]


def test_golden_seed_0_key():
    # s = 23, r = 8: T = 2·23·7 = 322, V = 23·7 + 2 = 163, P = 31·322 = 9982
    assert _key(GOLDEN[0]) == (322, 163, 9982)


def test_generated_variants_ask_rather_than_tell():
    """No count of the answer is a number of the statement (s, r, f): each is computed.
    Every named mistake gives its own answer, none a null answer's."""
    slides = unshared = 0
    for seed in GEN_SEEDS:
        p = generate("mesh-count", seed).params
        assert set(p) == {"sphere", "shared", "fragments_per_triangle"}
        s, r = p["sphere"]["slices"], p["sphere"]["rings"]
        f = p["fragments_per_triangle"]
        exp = K.expected(p)
        assert not set(exp.values) & {s, r, f}, seed
        t = 2 * s * (r - 1)
        assert exp.values == (t, s * (r - 1) + 2 if p["shared"] else 3 * t, f * t), seed
        if t in (256, 1024, 16384):
            slides += 1
        unshared += not p["shared"]
        wrong = K.misconceptions(p)
        nulls = K.null_answers(p)
        assert len({m.code for m in wrong}) >= 3
        # the mistakes the generator keeps apart are distinct (the others, issue 21, may
        # coincide with one of them: then grading lists them all)
        assert distinct_misconceptions(exp, K.kept_apart(p), nulls), seed
        assert [z.values for z in nulls] == [(0, 0, 0), (s, r, f)]
        for z in nulls:
            assert K.check(p, exp.text_for(z.values, "en"), "en").score == 0
    assert 0.2 < slides / len(GEN_SEEDS) < 0.5
    assert 0.1 < unshared / len(GEN_SEEDS) < 0.3
