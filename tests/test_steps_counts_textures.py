"""Steps (``practice --steps``, ``check --step``) of shading-count, mesh-count, texcoord and
texture-mapping; the general answer "1 3 Pixel"; colour codes and legends; the draw question.

Every value is computed by hand in the comments (from the slides' rules, docs/conventions.md).
"""

from __future__ import annotations

import tomllib
from fractions import Fraction
from pathlib import Path

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Verdict

ROOT = Path(__file__).resolve().parents[1]
SC = get_kind("shading-count")
MC = get_kind("mesh-count")
TC = get_kind("texcoord")
TM = get_kind("texture-mapping")


def _sheet_item(ex_id: str, path: Path = ROOT / "exercises" / "slides.toml") -> dict:
    data = tomllib.loads(path.read_text("utf-8"))
    (table,) = [t for t in data["exercise"] if t["id"] == ex_id]
    return {k: v for k, v in table.items() if k not in ("id", "kind")}


def _names(kind, params):
    return [st.name for st in kind.steps(params)]


# -- shading-count ---------------------------------------------------------------------------
# The small triangle a = (1,1), b = (6,3), c = (4,7) in 8 × 8 (counter-clockwise, area 12).
# Edges: a→b x = 1 + 5(y−1)/2, b→c x = 6 − (y−3)/2, c→a x = 1 + (y−1)/2. Rows y = j + ½:
# j=1: x ∈ [1.25, 2.25] → i = 1 (1); j=2: [1.75, 4.75] → 2..4 (3); j=3: [2.25, 5.75] → 2..5 (4);
# j=4: [2.75, 5.25] → 3, 4 (2); j=5: [3.25, 4.75] → 3, 4 (2); j=6: [3.75, 4.25] → none.
# 1 + 3 + 4 + 2 + 2 = 12, and no centre is on an edge (no bound above is a half-integer).
# Mesa llvmpipe draws the same 12 pixels. Bounding box: i = 1..5, j = 1..6: 30; viewport 64.
SMALL = {"triangle": [[1, 1], [6, 3], [4, 7]], "viewport": [8, 8]}


def test_shipped_shading_item_is_the_small_triangle_without_ties():
    for path in (ROOT / "exercises" / "slides.toml", ROOT / "cgtutor" / "data" / "slides.toml"):
        p = SC.validate(_sheet_item("schattierung", path))
        assert p == SMALL
    assert (ROOT / "exercises" / "slides.toml").read_text("utf-8") == (
        ROOT / "cgtutor" / "data" / "slides.toml"
    ).read_text("utf-8")
    p = SC.validate(SMALL)
    assert SC.expected(p).values == (1, 3, 12)
    st = SC.statement(p, "de")
    assert "Top-Left" not in st.text  # no centre on an edge: the rule is not needed


def test_shading_steps_follow_the_worked_solution():
    p = SC.validate(SMALL)
    steps = SC.steps(p)
    assert [s.name for s in steps] == ["flat", "gouraud", "pixels", "phong", "answer"]
    assert [s.key for s in steps] == [(1,), (3,), (12,), (12,), (1, 3, 12)]
    assert SC.check_step(p, "flat", "1").correct
    assert SC.check_step(p, "flat", "3").code == "swapped-gouraud-flat"
    assert SC.check_step(p, "gouraud", "1").code == "gouraud-once"
    assert SC.check_step(p, "pixels", "12").correct
    assert SC.check_step(p, "pixels", "30").code == "bbox-pixels"
    assert SC.check_step(p, "pixels", "64").code == "viewport-pixels"
    assert SC.check_step(p, "phong", "3").code == "phong-three"
    assert SC.check_step(p, "phong", "1").code == "phong-once"


def test_shading_follow_through_from_the_students_own_count():
    p = SC.validate(SMALL)
    mine = {"pixels": [Fraction(13)]}  # one pixel too many: Phong is still "that count"
    res = SC.check_step(p, "phong", "13", "en", given=mine)
    assert res.correct and res.basis == ("follow-through",)
    res = SC.check_step(p, "answer", "1 3 13", "de", given=mine)
    assert res.correct and res.basis == ("correct", "correct", "follow-through")
    assert not SC.check_step(p, "answer", "1 3 13", "de").correct  # without it: wrong
    # Gouraud once per triangle, from the student's own count
    assert SC.check_step(p, "answer", "1 1 13", "de", given=mine).code == "gouraud-once"


@pytest.mark.parametrize(
    ("text", "lang"),
    [
        ("1 3 Pixel", "de"),
        ("1 3 pixel", "de"),
        ("1 3 PIXEL", "en"),
        ("1 3 pixels", "en"),
        ("1, 3, einmal pro bedecktem Pixel", "de"),
        ("1; 3; once per covered pixel", "en"),
        ("1 3 Fragmente", "de"),
    ],
)
def test_general_answer_of_the_slides_is_read_and_earns_nothing(text, lang):
    """The statement asks for the count of this triangle (12); the general word is right for
    every triangle, as are 1 and 3: no evidence, 0 (issue 21), and the count is not given."""
    p = SC.validate(SMALL)
    res = SC.check(p, text, lang)
    assert res.verdict is Verdict.INCORRECT and res.score == 0.0
    assert res.code == "general-word"
    assert "12" not in res.feedback  # the count is not given away


def test_general_answer_in_any_triangle_and_with_mistakes():
    tri = {"triangle": [[1, 1], [12, 3], [4, 14]], "viewport": [16, 16]}  # 69 pixels (Mesa)
    assert SC.check(SC.validate(tri), "1 3 Pixel", "de").score == 0
    p = SC.validate(SMALL)
    res = SC.check(p, "1 1 Pixel", "de")
    assert res.code == "gouraud-once" and res.score == 0
    assert SC.check(p, "3 1 pixels", "en").code == "swapped-gouraud-flat"
    # the word after a number is its unit
    assert SC.check(p, "1 3 12 Pixel", "de").correct
    # 1 and 3 hold for every triangle ("given away"): a wrong count leaves nothing credited
    res = SC.check(p, "1 3 13 Pixel", "de")
    assert res.score == 0 and res.basis == ("given-away", "given-away", "wrong")
    assert SC.check(p, "1 3 0", "de").code == "general-word"
    # at the steps: the word is read at phong and answer (and earns nothing), not at pixels
    assert SC.check_step(p, "phong", "Pixel", "de").score == 0
    assert SC.check_step(p, "answer", "1 3 pixels", "en").code == "general-word"
    assert SC.check_step(p, "pixels", "Pixel", "de").verdict is Verdict.UNPARSEABLE
    assert SC.check(p, "Pixel", "de").verdict is Verdict.UNPARSEABLE


# -- mesh-count ------------------------------------------------------------------------------
# UV sphere s = 16, r = 9: T = 2·16·8 = 256, V = 16·8 + 2 = 130; 40 fragments per triangle:
# P = 40·256 = 10240. The slides' sphere of 256 triangles.
SPHERE = {"sphere": {"slices": 16, "rings": 9}, "shared": True, "fragments_per_triangle": 40}


def test_mesh_steps_of_a_uv_sphere():
    p = MC.validate(SPHERE)
    steps = MC.steps(p)
    assert [s.name for s in steps] == ["T", "V", "flat", "gouraud", "phong", "answer"]
    assert [s.key for s in steps] == [(256,), (130,), (256,), (130,), (10240,),
                                      (256, 130, 10240)]  # fmt: skip
    assert MC.check_step(p, "V", "144").code == "vertices-formula"  # 16·9
    assert MC.check_step(p, "gouraud", "768").code == "gouraud-three-per-triangle"  # 3·256
    assert MC.check_step(p, "gouraud", "256").code == "gouraud-once"
    assert MC.check_step(p, "phong", "40").code == "fragments-per-triangle"
    assert MC.check_step(p, "phong", "130").code == "phong-per-vertex"


def test_mesh_follow_through_from_own_triangles():
    p = MC.validate(SPHERE)
    # follow-through needs evidence (issue 21): T = 240 against the key 2·16·8 = 256 is a
    # slip (6.25 % off, within 10 %); by hand flat = T = 240, phong = 40·240 = 9600
    mine = {"T": [Fraction(240)], "V": [Fraction(130)]}
    res = MC.check_step(p, "flat", "240", "en", given=mine)
    assert res.correct and res.basis == ("follow-through",)
    assert MC.check_step(p, "phong", "9600", "en", given=mine).correct  # 40·240
    res = MC.check_step(p, "answer", "240 130 9600", "en", given=mine)
    assert res.correct and res.basis == ("follow-through", "correct", "follow-through")
    # T = 288 (2·16·9) is 12.5 % off 256 and no named mistake: no evidence, so flat = 288 is
    # measured against the key 256 (before issue 21 it was credited as follow-through)
    weak = {"T": [Fraction(288)], "V": [Fraction(130)]}
    assert MC.check_step(p, "flat", "288", "en", given=weak).score == 0.0


def test_mesh_steps_of_given_counts_and_closed_sphere():
    p = MC.validate({"mesh": {"triangles": 12, "vertices": 8}, "shared": False,
                     "covered_pixels": 100})  # fmt: skip
    assert _names(MC, p) == ["flat", "gouraud", "phong", "answer"]
    assert MC.steps(p)[1].key == (36,)  # nothing shared: 3·12
    assert MC.check_step(p, "gouraud", "8").code == "gouraud-shared-assumed"
    q = MC.validate({"sphere_triangles": 1024, "covered_pixels": 5000})
    assert _names(MC, q) == ["V", "flat", "gouraud", "phong", "answer"]
    assert MC.steps(q)[0].key == (514,)  # Euler: 1024/2 + 2


# -- texcoord --------------------------------------------------------------------------------
# Slides: a = (1,1), b = (5,2), c = (2,5), x = (3,3). A(a,b,c) = ½(4·4 − 1·1) = 15/2,
# A(x,b,c) = ½(2·2 − (−1)(−1)) = 3/2, A(a,x,c) = 3, A(a,b,x) = 3: λ = (1/5, 2/5, 2/5);
# uv = 1/5·(0,0) + 2/5·(1,0) + 2/5·(½,1) = (3/5, 2/5).
def test_texcoord_steps():
    p = TC.validate(_sheet_item("texturkoordinaten"))
    steps = TC.steps(p)
    assert [s.name for s in steps] == ["lam", "uv"]
    assert steps[0].key == (Fraction(1, 5), Fraction(2, 5), Fraction(2, 5))
    assert steps[1].key == (Fraction(3, 5), Fraction(2, 5))
    assert TC.check_step(p, "lam", "1/5 2/5 2/5").correct
    assert TC.check_step(p, "lam", "0.2 0.4 0.4").correct
    assert TC.check_step(p, "lam", "3/2 3 3").code == "unnormalised-weights"
    assert TC.check_step(p, "uv", "0.4 0.6").code == "uv-swapped"


def test_texcoord_follow_through_from_own_weights():
    p = TC.validate(_sheet_item("texturkoordinaten"))
    # follow-through needs evidence (issue 21): λ = (1/5, 2/5, 1/2) has two of three
    # weights right (a slip); by hand uv = 1/5·(0,0) + 2/5·(1,0) + 1/2·(½,1) = (13/20, 1/2)
    mine = {"lam": [Fraction(1, 5), Fraction(2, 5), Fraction(1, 2)]}
    res = TC.check_step(p, "uv", "0.65 0.5", "de", given=mine)
    assert res.correct and res.basis == ("follow-through", "follow-through")
    assert TC.check_step(p, "uv", "1/2 13/20", "de", given=mine).code == "uv-swapped"
    # λ = (1/3, 1/3, 1/3), equal weights, is no slip of (1/5, 2/5, 2/5): no evidence, so
    # uv = (1/2, 1/3) from it is measured against the key (3/5, 2/5): 0 (credited before)
    weak = {"lam": [Fraction(1, 3), Fraction(1, 3), Fraction(1, 3)]}
    assert TC.check_step(p, "uv", "0.5 0.33", "de", given=weak).score == 0.0


# -- texture-mapping: codes and legends --------------------------------------------------------
def test_codes_are_neither_equal_nor_anagrams_and_name_one_colour():
    from cgtutor.kinds.texturing.texture_mapping import PALETTE

    for k in (2, 3):  # English codes, German codes
        codes = [v[k] for v in PALETTE.values()]
        assert len({"".join(sorted(c)) for c in codes}) == len(codes), codes
    by_code: dict[str, str] = {}
    for name, v in PALETTE.items():
        for code in (v[2], v[3]):
            assert by_code.setdefault(code, name) == name  # one colour per code, both languages
    assert PALETTE["white"][3] == "ws" and PALETTE["black"][3] != "sw"
    assert PALETTE["red"][3] == "ro" and PALETTE["orange"][3] != "or"


def test_every_picture_has_its_legend_in_the_caption():
    p = TM.validate(_sheet_item("rechteck"))
    for lang in ("de", "en"):
        for fig in TM.statement(p, lang).figures:
            codes = {c for row in fig.data["labels"] for c in row}
            for code in codes:
                assert f"{code} = " in fig.caption, (lang, fig.caption)


def test_markdown_shows_the_legend():
    from cgtutor.outputs.markdown import figure_markdown

    p = TM.validate(_sheet_item("rechteck"))
    md = figure_markdown(TM.statement(p, "de").figures[0], "de")
    assert "ro = rot, gn = grün, bl = blau, ge = gelb" in md


# A texels sheet: texture (top row first) white green / blue yellow, s = 2x, t = y, REPEAT.
# P1 = (0.3, 0.6): s = 0.6, t = 0.6 → i = ⌊1.2⌋ = 1, j = ⌊1.2⌋ = 1 (top row) → green.
# P2 = (0.7, 0.2): s = 1.4 → 0.4 → i = 0, t = 0.2 → j = 0 (bottom row) → blue.
TEXELS = {
    "texture": [["white", "green"], ["blue", "yellow"]],
    "uv": [[0, 0], [2, 0], [2, 1], [0, 1]],
    "wrap": "GL_REPEAT",
    "question": "texels",
    "points": [["0.3", "0.6"], ["0.7", "0.2"]],
}


@pytest.mark.parametrize(
    ("text", "lang"),
    [("grün blau", "de"), ("gn bl", "de"), ("GN BL", "en"), ("Green Blue", "en"),
     ("green blau", "de"), ("gn bl", "en")],
)  # fmt: skip
def test_colour_codes_and_names_are_answers_in_both_languages(text, lang):
    p = TM.validate(TEXELS)
    assert TM.check(p, text, lang).correct


def test_codes_of_the_other_language_are_read_too():
    p = TM.validate({**TEXELS, "texture": [["red", "green"], ["white", "yellow"]]})
    # P1 green, P2 white: "ws" (German) and "wh" (English) both mean white, "ro"/"re" red
    for text in ("gn ws", "gn wh", "grün weiss", "gn WEISS"):
        for lang in ("de", "en"):
            assert TM.check(p, text, lang).correct, (text, lang)
    res = TM.check(p, "ro ro", "en")
    assert res.verdict is not Verdict.UNPARSEABLE and not res.correct


def test_texel_steps():
    p = TM.validate(TEXELS)
    steps = TM.steps(p)
    assert [s.name for s in steps] == ["st", "texel", "answer"]
    assert steps[0].key == (Fraction(3, 5), Fraction(3, 5), Fraction(7, 5), Fraction(1, 5))
    assert steps[1].key == (1, 1, 0, 0)
    assert TM.check_step(p, "st", "0.6 0.6 1.4 0.2").correct
    # u and v swapped: s = y, t = 2x → (0.6, 0.6, 0.2, 1.4)
    assert TM.check_step(p, "st", "0.6 0.6 0.2 1.4").code == "uv-swapped"
    # t counted from the top: P1 row 0 from the top → j = 1 − 1 = 0; P2 → j = 1
    assert TM.check_step(p, "texel", "1 0 0 1").code == "v-flipped"
    # clamping instead of repeating: P2 s = 1.4 → the last column, i = 1
    res = TM.check_step(p, "texel", "1 1 1 0")
    assert not res.correct and "clamp-for-repeat" in res.candidates
    assert TM.check_step(p, "answer", "gn bl", "de").correct


def test_texel_steps_follow_through():
    p = TM.validate(TEXELS)
    # P2's s taken as 1.6 → 0.6 → i = 1
    mine = {"st": [Fraction(3, 5), Fraction(3, 5), Fraction(8, 5), Fraction(1, 5)]}
    res = TM.check_step(p, "texel", "1 1 1 0", "en", given=mine)
    assert res.correct and "follow-through" in res.basis
    # texel (1, 0) is the bottom row's right texel: yellow
    res = TM.check_step(p, "answer", "gn ye", "en", given={**mine, "texel": [1, 1, 1, 0]})
    assert res.correct and res.basis == ("correct", "follow-through")


def test_texel_step_border():
    p = TM.validate({**TEXELS, "wrap": "GL_CLAMP_TO_BORDER"})
    # P2: s = 1.4 lies outside [0, 1]: the border colour (black)
    assert TM.steps(p)[1].key == (1, 1, -1, -1)
    assert TM.check_step(p, "texel", "1 1 Rand Rand", "de").correct
    assert TM.check_step(p, "texel", "1 1 border border", "en").correct
    for text in ("grün schwarz", "gn sz", "green bk", "gn Rand"):
        assert TM.check_step(p, "answer", text, "de").correct, text


def test_all_zero_texels_get_a_fitting_message():
    p = TM.validate(TEXELS)
    res = TM.check_step(p, "texel", "0 0 0 0", "de")
    assert res.score == 0 and "Rot" not in res.feedback
    q = TM.validate({**TEXELS, "texture": [["red", "green"], ["blue", "yellow"]]})
    res = TM.check_step(q, "answer", "rot rot", "de")  # red is a texel here: just wrong
    assert res.score == 0 and "Überall Rot" not in res.feedback


# -- texture-mapping: the draw question ---------------------------------------------------------
# The slides' rectangle drawn at 4 × 2 pixels: x = 1/8, 3/8, 5/8, 7/8 → s = 2x, s·2 = 0.5, 1.5,
# 2.5, 3.5 → columns 0 1 0 1 (REPEAT); y = 3/4 → t·2 = 1.5 → the top row (red green), y = 1/4 →
# the bottom row (blue yellow).
DRAW = {**_sheet_item("rechteck"), "question": "draw", "size": [4, 2]}


def test_draw_question():
    p = TM.validate(DRAW)
    assert p["question"] == "draw" and "candidates" not in p
    for text, lang in (
        ("ro gn ro gn / bl ge bl ge", "de"),
        ("rot grün rot grün; blau gelb blau gelb", "de"),
        ("re gn re gn\nbl ye bl ye", "en"),
        ("red green red green blue yellow blue yellow", "en"),
    ):
        assert TM.check(p, text, lang).correct, text
    exp = TM.expected(p)
    assert exp.canonical("de") == "rot grün rot grün / blau gelb blau gelb"
    assert exp.rows == (4, 4)
    # t counted from the top: the rows swap
    assert TM.check(p, "bl ge bl ge / ro gn ro gn", "de").code == "v-flipped"
    res = TM.check(p, "ro gn ro gn / bl ge bl bl", "de")  # one cell wrong
    assert res.verdict is Verdict.PARTIAL and res.score == pytest.approx(7 / 8)
    st = TM.statement(p, "de")
    assert len(st.figures) == 1 and "Zeile für Zeile" in st.text
    assert TM.explain(p, "en").answer_exact == "red green red green / blue yellow blue yellow"


def test_draw_validation_and_generation():
    with pytest.raises(SheetError) as info:
        TM.validate({**DRAW, "candidates": ["correct", "rotated"]}, exercise="r")
    assert info.value.field == "candidates"
    with pytest.raises(SheetError) as info:
        TM.validate({**DRAW, "texture": [[[1, 0, 0], [0.25, 0.5, 0.75]]]}, exercise="r")
    assert info.value.field == "question"
    from cgtutor.sheets.sheet import generate

    questions = {generate("texture-mapping", seed).params["question"] for seed in range(60)}
    assert questions == {"choice", "texels", "draw"}
    # the shipped rectangle keeps the choice of pictures
    assert TM.validate(_sheet_item("rechteck"))["question"] == "choice"
