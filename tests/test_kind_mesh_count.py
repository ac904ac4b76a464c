"""Tests for the exercise kind ``mesh-count`` (docs/conventions.md §2)."""

from __future__ import annotations

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.sheets.sheet import generate

K = get_kind("mesh-count")
SLIDES_256 = {"sphere_triangles": 256, "covered_pixels": 12000}


def _key(params):
    return tuple(int(v) for v in K.expected(K.validate(params)).values)


# -- answer keys -----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("params", "key"),
    [
        # s = 16, r = 9: T = 2·16·8 = 256, V = 16·8 + 2 = 130
        (SLIDES_256, (256, 130, 12000)),
        ({"sphere": {"slices": 16, "rings": 9}, "covered_pixels": 12000}, (256, 130, 12000)),
        # s = 32, r = 17: T = 2·32·16 = 1024, V = 32·16 + 2 = 514
        ({"sphere_triangles": 1024, "covered_pixels": 5000}, (1024, 514, 5000)),
        # s = 128, r = 65: T = 2·128·64 = 16384, V = 128·64 + 2 = 8194
        ({"sphere_triangles": 16384, "covered_pixels": 40000}, (16384, 8194, 40000)),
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
        ("256 144 12000", "vertices-formula"),  # s·r = 16·9
    ],
)
def test_slides_sphere_misconceptions(text, code):
    res = K.check(K.validate(SLIDES_256), text, "en")
    assert res.code == code
    assert res.verdict is not Verdict.CORRECT
    de, en = K.messages[code]
    assert not any(n in de + en for n in ("256", "130", "12000", "12 000"))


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
        ({"sphere_triangles": 250, "covered_pixels": 100}, "sphere_triangles"),  # not 4·k²
        ({"sphere_triangles": 256.0, "covered_pixels": 100}, "sphere_triangles"),
        ({"sphere": {"slices": 2, "rings": 9}, "covered_pixels": 100}, "sphere.slices"),
        ({"sphere": {"slices": 16}, "covered_pixels": 100}, "sphere.rings"),
        ({"sphere": {"slices": 16, "rings": 9, "radius": 1}, "covered_pixels": 100}, "radius"),
        ({"sphere": 16, "covered_pixels": 100}, "sphere"),
        ({"mesh": {"triangles": 12, "vertices": 2}, "covered_pixels": 100}, "mesh.vertices"),
        ({"mesh": {"triangles": 12, "vertices": 37}, "covered_pixels": 100}, "mesh.vertices"),
        ({"mesh": {"triangles": 0, "vertices": 3}, "covered_pixels": 100}, "mesh.triangles"),
        ({**SLIDES_256, "shared": "yes"}, "shared"),
        ({"sphere_triangles": 256}, "covered_pixels"),
        ({"sphere_triangles": 256, "covered_pixels": -1}, "covered_pixels"),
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
    assert "256 Dreiecken" in de.text and "s = 16" in de.text and "r = 9" in de.text
    assert "12000" in de.text.replace("\u202f", "")
    assert "before the depth test" in en.text and "share" in en.text
    assert "exakt" in de.answer_format and "exactly" in en.answer_format
    # the sphere form asks for the counts: they are not given away
    q = K.validate({"sphere": {"slices": 16, "rings": 9}, "covered_pixels": 12000})
    assert "256" not in K.statement(q, "en").text and "130" not in K.statement(q, "en").text
    u = K.validate({**SLIDES_256, "shared": False})
    assert "nothing is shared" in K.statement(u, "en").text


def test_explain_slides_sphere():
    p = K.validate(SLIDES_256)
    sol = K.explain(p, "en")
    assert sol.answer_exact == "256 130 12000"
    assert K.check(p, sol.answer_decimal, "en").correct
    subs = [s.substitution for s in sol.steps]
    assert "T = 2·16·(9 − 1) = 2·16·8" in subs
    assert "V = 16·(9 − 1) + 2 = 16·8 + 2" in subs
    assert [s.exact for s in sol.steps] == ["256", "130", "256", "130", "12000"]
    assert K.explain(p, "de").steps[0].title == "Dreiecke der UV-Kugel"


def test_explain_unshared_mesh():
    p = K.validate({"mesh": {"triangles": 12, "vertices": 8}, "shared": False,
                    "covered_pixels": 700})  # fmt: skip
    sol = K.explain(p, "en")
    assert sol.answer_exact == "12 36 700"
    assert any(s.substitution == "3·T = 3·12" for s in sol.steps)


# -- generation ----------------------------------------------------------------------------------
GOLDEN = {
    0: {"sphere": {"slices": 23, "rings": 8}, "shared": True, "covered_pixels": 30500},
    4: {"sphere_triangles": 16384, "shared": True, "covered_pixels": 31500},
    7: {"sphere": {"slices": 11, "rings": 16}, "shared": False, "covered_pixels": 55000},
}


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("mesh-count", seed).params == GOLDEN[seed]


def test_generated_variants():
    slides = 0
    for seed in range(60):
        p = generate("mesh-count", seed).params
        assert p["covered_pixels"] % 500 == 0
        if "sphere_triangles" in p:
            slides += 1
            assert p["sphere_triangles"] in (256, 1024, 16384)
        assert len({m.code for m in K.misconceptions(p)}) >= 3
    assert 0 < slides < 60
