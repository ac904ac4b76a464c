"""`cgtutor gl`: the slides' exercises rendered by the local OpenGL, beside the key.

Marked ``gl``; skips without an OpenGL context except under CI=true (as tests/test_gl.py).
"""

from __future__ import annotations

import os

import pytest

from cgtutor.kinds.glcheck import compare, supported_kinds
from cgtutor.sheets.refs import resolve

pytestmark = pytest.mark.gl


@pytest.fixture(scope="module", autouse=True)
def _need_gl():
    from cgtutor.gl.render import gl_available

    ok, why = gl_available()
    if not ok:
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true but no OpenGL context: {why}")
        pytest.skip(why)


@pytest.mark.parametrize(
    "ref", ["slides#schattierung", "slides#texturkoordinaten", "slides#mipmap"]
)
def test_slides_exercises_render_and_agree(ref):
    ex, _ = resolve(ref)
    res = compare(ex.kind, ex.params, "en")
    assert "llvmpipe" in res.renderer
    assert res.rows and res.agree


def test_lod_exercise_renders_and_agrees():
    ex, _ = resolve("lod@3")
    res = compare(ex.kind, ex.params, "en")
    assert res.rows and res.agree
    assert "lod" in supported_kinds()


def test_slides_triangle_covers_12_on_the_driver():
    # (1, 1), (6, 3), (4, 7) in 8×8: pixel centres by hand, rows 1 + 3 + 4 + 2 + 2, none on
    # an edge
    ex, _ = resolve("slides#schattierung")
    res = compare(ex.kind, ex.params, "en")
    assert res.rows[0][1:3] == ("12", "12")


def test_mipmap_shows_the_drivers_8bit_levels():
    ex, _ = resolve("slides#mipmap")
    res = compare(ex.kind, ex.params, "en")
    rows = {r[0]: r[2] for r in res.rows}
    assert rows["level 1 (8-bit, model)"] == "159 133 114 109"  # docs/conventions.md §6
    assert rows["level 2 (8-bit, model)"] == "129"
    assert rows["level 1 (float)"] == "158 133 113 108"


def test_wrap_mesa_table_agrees():
    # docs/conventions.md §5: 4 texels, s = 1.3, -0.2, 2.9, -1.1.
    params = {
        "width": 4,
        "coords": ["1.3", "-0.2", "2.9", "-1.1"],
        "modes": ["GL_REPEAT", "GL_MIRRORED_REPEAT", "GL_CLAMP_TO_EDGE", "GL_CLAMP_TO_BORDER"],
    }
    res = compare("wrap", params, "en")
    assert res.agree
    got = [r[2] for r in res.rows]
    assert got == ["1", "3", "3", "3", "2", "0", "3", "3", "3", "0", "3", "0"] + ["border"] * 4


def test_unsupported_kind_says_which_are():
    from cgtutor.errors import CgtutorError

    with pytest.raises(CgtutorError, match="has no GPU picture"):
        compare("diffuse", {}, "en")
    assert "mipmap" in supported_kinds()
