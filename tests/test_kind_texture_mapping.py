"""Tests of the exercise kind ``texture-mapping`` (docs/conventions.md §5, the slides'
rectangle)."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from cgtutor.errors import SheetError
from cgtutor.kinds.base import Verdict, distinct_misconceptions
from cgtutor.kinds.texturing.texture_mapping import KIND, PALETTE
from cgtutor.sheets.sheet import generate

SLIDES = Path(__file__).resolve().parents[1] / "exercises" / "slides.toml"
R, G, Bl, Y, K = ([float(c) for c in PALETTE[n][0]] for n in ("red", "green", "blue", "yellow",
                                                               "black"))  # fmt: skip


def _slides_params(ex_id: str) -> dict:
    data = tomllib.loads(SLIDES.read_text("utf-8"))
    (table,) = [t for t in data["exercise"] if t["id"] == ex_id]
    assert table["kind"] == KIND.name
    return {k: v for k, v in table.items() if k not in ("id", "kind")}


@pytest.fixture
def slides():
    return KIND.validate(_slides_params("rechteck"))


def _pictures(params, lang="en"):
    figs = KIND.statement(params, lang).figures
    return [f.data["cells"] for f in figs[1:]]


def test_slides_rectangle(slides):
    assert slides["size"] == [8, 4] and slides["question"] == "choice"
    cands = slides["candidates"]
    assert cands.count("correct") == 1 and 3 <= len(cands) <= 4
    # Pixel column c has its centre at x = (2c+1)/16, so s = 2x = (2c+1)/8 and s·2 = (2c+1)/4:
    # ⌊·⌋ = 0 0 1 1 2 2 3 3, REPEAT mod 2 → columns 0 0 1 1 0 0 1 1. Pixel row j (from the
    # bottom) has t = (2j+1)/8, t·2 = (2j+1)/4 → texture row 0 (the bottom = blue yellow) for
    # j = 0, 1 and row 1 (the top as written = red green) for j = 2, 3.
    top = [R, R, G, G, R, R, G, G]
    bottom = [Bl, Bl, Y, Y, Bl, Bl, Y, Y]
    right = [top, top, bottom, bottom]
    pics = _pictures(slides)
    k = cands.index("correct")
    assert pics[k] == right
    assert all(p != right for i, p in enumerate(pics) if i != k)
    assert all(pics[i] != pics[j] for i in range(len(pics)) for j in range(i))
    letter = "ABCD"[k]
    assert KIND.check(slides, letter).verdict is Verdict.CORRECT
    assert KIND.check(slides, f"({letter.lower()})").verdict is Verdict.CORRECT
    assert KIND.explain(slides, "de").answer_exact == letter


def test_wrong_candidates_report_their_code(slides):
    for i, code in enumerate(slides["candidates"]):
        if code == "correct":
            continue
        res = KIND.check(slides, "ABCD"[i], "en")
        assert res.code == code and res.verdict is Verdict.INCORRECT and res.score == 0.0


def test_candidate_pictures_are_the_mistakes():
    p = KIND.validate({
        "texture": [["red", "green"], ["blue", "yellow"]],
        "uv": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "wrap": "GL_REPEAT",
        "size": [2, 2],
        "candidates": ["correct", "v-flipped", "uv-swapped", "rotated"],
    })  # fmt: skip
    pics = _pictures(p)
    # uv = (x, y) at the four pixel centres (¼ or ¾): the texture itself, top row first
    assert pics[0] == [[R, G], [Bl, Y]]
    # t counted from the top: the rows exchange
    assert pics[1] == [[Bl, Y], [R, G]]
    # u and v swapped: s = y, t = x → transposed: top-left (x=¼, y=¾) gets s=¾, t=¼: yellow
    assert pics[2] == [[Y, G], [Bl, R]]
    # uv rotated by one corner: bl gets (1,0), br (1,1), tr (0,1), tl (0,0): s = 1 − y, t = x
    # top-left pixel: s = ¼, t = ¼ → blue; top-right (x=¾): s = ¼, t = ¾ → red
    assert pics[3] == [[Bl, R], [Y, G]]
    # mirrored-for-repeat and clamp-for-repeat render like the key inside [0, 1]: refused
    with pytest.raises(SheetError) as info:
        KIND.validate({**p, "candidates": ["correct", "clamp-for-repeat", "mirrored-for-repeat"]})
    assert info.value.field == "candidates"


def test_identical_candidates_are_dropped():
    p = KIND.validate({
        "texture": [["red", "green"], ["blue", "yellow"]],
        "uv": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "wrap": "GL_CLAMP_TO_EDGE",
        "candidates": ["clamp-for-repeat", "correct", "v-flipped"],
    })  # fmt: skip
    assert p["candidates"] == ["correct", "v-flipped"]
    assert KIND.expected(p).choices == ("A", "B")
    assert KIND.validate(p) == p


def test_default_order_is_reproducible(slides):
    raw = _slides_params("rechteck")
    assert KIND.validate(raw) == slides == KIND.validate(slides)


def test_border_and_texels_question():
    # s from −1 to 1 across the rectangle, t from 0 to 1; CLAMP_TO_BORDER, border white.
    p = KIND.validate({
        "texture": [["red", "green"], ["blue", "yellow"]],
        "uv": [[-1, 0], [1, 0], [1, 1], [-1, 1]],
        "wrap": "GL_CLAMP_TO_BORDER",
        "border": "weiß",
        "question": "texels",
        "points": [[0.4, 0.9], [0.7, 0.9], ["0.9", "0.1"]],
    })  # fmt: skip
    assert p["border"] == "white"
    # P1: s = −1 + 2·0.4 = −0.2 < 0 → border (white)
    # P2: s = 0.4, t = 0.9: column ⌊0.8⌋ = 0, row ⌊1.8⌋ = 1 (the top row) → red
    # P3: s = 0.8, t = 0.1: column ⌊1.6⌋ = 1, row 0 (the bottom row) → yellow
    exp = KIND.expected(p)
    assert exp.canonical("en") == "white red yellow"
    assert exp.canonical("de") == "weiß rot gelb"
    for text in ("white red yellow", "Weiss, Rot, Gelb", "border red yellow", "rand rot gelb"):
        assert KIND.check(p, text).verdict is Verdict.CORRECT, text
    # border as edge: P1 clamps to column 0 of the top row (t = 0.9) → red
    assert KIND.check(p, "red red yellow").code == "clamp-to-border-as-edge"
    # repeat for border: P1 s' = 0.8 → column 1 of the top row → green
    assert KIND.check(p, "green red yellow").code == "clamp-for-repeat"
    # t from the top: P2 → written row 1 (blue), P3 → written row 0 (green)
    assert KIND.check(p, "white blue green").code == "v-flipped"
    res = KIND.check(p, "white red purple-ish")
    assert res.verdict is Verdict.UNPARSEABLE
    st = KIND.statement(p, "de")
    assert "Randfarbe weiß" in st.text and "P1 = (0,4; 0,9)" in st.text
    sol = KIND.explain(p, "en")
    assert sol.answer_exact == "white red yellow"
    assert KIND.check(p, sol.answer_decimal).correct


def test_all_red_is_a_null_answer_only_where_red_is_not_in_the_picture():
    """Colour answers: the all-zero answer is red everywhere (palette index 0). Where red is
    a texel, reds are an answer like any other and earn the credit of the red points; where
    red is neither a texel nor the border, red everywhere shows no working: no credit."""
    p = KIND.validate({
        "texture": [["red", "green"], ["blue", "yellow"]],
        "uv": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "wrap": "GL_REPEAT",
        "question": "texels",
        "points": [["0.3", "0.7"], ["0.7", "0.7"], ["0.3", "0.2"]],
    })  # fmt: skip
    # P1 (0.3, 0.7): column 0, top row → red; P2: column 1, top row → green; P3: blue
    assert KIND.expected(p).canonical("en") == "red green blue"
    assert KIND.null_answers(p) == []
    res = KIND.check(p, "red red red", "en")
    assert res.code is None and res.score == pytest.approx(1 / 3)
    assert KIND.check(p, "0 0 0", "en").verdict is Verdict.UNPARSEABLE
    q = KIND.validate({**p, "texture": [["white", "green"], ["blue", "yellow"]]})
    assert [z.code for z in KIND.null_answers(q)] == ["all-zero"]
    res = KIND.check(q, "rot rot rot", "de")
    assert res.code == "all-zero" and res.score == 0 and "Überall Rot" in res.feedback
    # a letter has no null answer
    assert KIND.null_answers(KIND.validate({**BASE, "candidates": ["correct", "rotated"]})) == []


def test_statements_exist(slides):
    de = KIND.statement(slides, "de")
    en = KIND.statement(slides, "en")
    assert "Skizzieren" in de.text and "Sketch" in en.text
    assert de.figures[0].type == "colors" and len(de.figures) == 1 + len(slides["candidates"])
    # each caption names the picture, then its legend (the codes of its cells)
    assert [f.caption.split(" (")[0] for f in en.figures[1:]] == [
        f"Picture {c}" for c in "ABCD"[: len(slides["candidates"])]
    ]
    assert de.figures[0].data["labels"] == [["ro", "gn"], ["bl", "ge"]]
    assert de.figures[0].caption == "Textur (ro = rot, gn = grün, bl = blau, ge = gelb)"
    assert en.figures[0].caption == "Texture (re = red, gn = green, bl = blue, ye = yellow)"
    assert "Buchstabe" in de.answer_format and "letter" in en.answer_format


def test_rgb_cells():
    p = KIND.validate({
        "texture": [[[1, 0, 0], [0.25, 0.5, 0.75]]],
        "uv": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "wrap": "repeat",
        "size": [2, 1],
        "candidates": ["correct", "rotated"],
    })  # fmt: skip
    assert p["texture"] == [["red", ["0.25", "0.5", "0.75"]]]
    assert p["wrap"] == "GL_REPEAT"
    assert _pictures(p)[0] == [[R, [0.25, 0.5, 0.75]]]


BASE = {
    "texture": [["red", "green"], ["blue", "yellow"]],
    "uv": [[0, 0], [2, 0], [2, 1], [0, 1]],
    "wrap": "GL_REPEAT",
}


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"texture": [["red", "green"], ["blue"]]}, "texture"),
        ({"texture": "red"}, "texture"),
        ({"texture": [["red", "mauve"]]}, "texture[0][1]"),
        ({"texture": [["red", [1, 2, 0]]]}, "texture[0][1]"),
        ({"uv": [[0, 0], [2, 0], [2, 1]]}, "uv"),
        ({"uv": [[0, 0], [2, 0], [3, 1], [0, 1]]}, "uv"),
        ({"uv": [[0, 0], [2, 0], [2, 1], [0, "a"]]}, "uv[3][1]"),
        ({"wrap": "GL_CLAMP"}, "wrap"),
        ({"border": "transparent"}, "border"),
        ({"size": [8]}, "size"),
        ({"size": [0, 4]}, "size[0]"),
        ({"question": "sketch"}, "question"),
        ({"candidates": ["correct", "upside-down"]}, "candidates[1]"),
        ({"candidates": ["uv-swapped", "rotated"]}, "candidates"),
        ({"candidates": ["correct", "clamp-to-border-as-edge"]}, "candidates[1]"),
        ({"points": [[0.5, 0.5]]}, "points"),
        ({"question": "texels"}, "points"),
        ({"question": "texels", "points": [[0.5, 1.5]]}, "points[0]"),
        ({"question": "texels", "points": [[0.5, 0.5]], "candidates": ["correct"]}, "candidates"),
        ({"question": "texels", "points": [[0.5, 0.5]], "border": [0.1, 0.2, 0.3]}, "question"),
        ({"filter": "GL_LINEAR"}, "filter"),
    ],
)
def test_validation_names_the_field(change, field):
    with pytest.raises(SheetError) as info:
        KIND.validate({**BASE, **change}, exercise="r")
    assert info.value.field == field


def test_generated_choices_have_four_distinct_pictures():
    for seed in range(60):
        p = generate("texture-mapping", seed).params
        if p["question"] != "choice":
            wrong = KIND.kept_apart(p)  # the finer mistakes may coincide with these
            assert len(wrong) >= 3
            assert distinct_misconceptions(KIND.expected(p), wrong, KIND.null_answers(p))
            assert "red" not in {c for row in p["texture"] for c in row}
            assert [z.code for z in KIND.null_answers(p)] == ["all-zero"]
            continue
        pics = _pictures(p)
        assert len(pics) == 4
        assert all(pics[i] != pics[j] for i in range(4) for j in range(i)), seed


GOLDEN = {
    1: {"texture": [["magenta", "blue", "orange"], ["green", "yellow", "red"]],
        "uv": [[2, 0], [0, 0], [0, 1], [2, 1]], "wrap": "GL_MIRRORED_REPEAT", "border": "black",
        "size": [12, 4], "question": "choice",
        "candidates": ["rotated", "correct", "repeat-for-mirrored", "clamp-for-repeat"]},
    2: {"texture": [["green", "white"], ["orange", "purple"], ["red", "magenta"]],
        "uv": [[0, -1], [2, -1], [2, 1], [0, 1]], "wrap": "GL_REPEAT", "border": "black",
        "size": [8, 6], "question": "choice",
        "candidates": ["clamp-for-repeat", "uv-swapped", "v-flipped", "correct"]},
    # a texels question: red replaced (by the first unused colour, green), so that red
    # everywhere, the all-zero answer, names no colour of the picture
    4: {"texture": [["orange", "magenta", "green"], ["cyan", "blue", "white"]],
        "uv": [[0, 0], [2, 0], [2, 1], [0, 1]], "wrap": "GL_CLAMP_TO_BORDER", "border": "black",
        "size": [12, 4], "question": "texels",
        "points": [["0.6", "0.6"], ["0.6", "0.3"], ["0.4", "0.2"]]},
}  # fmt: skip


@pytest.mark.parametrize("seed", sorted(GOLDEN))
def test_golden_seeds(seed):
    assert generate("texture-mapping", seed).params == GOLDEN[seed]


def test_pictures_agree_with_float_sampling():
    """The right candidate equals cgtutor.math.texture.sample (float64, row 0 at t = 0) at the pixel
    centres; generated pictures keep off texel boundaries, so float and exact agree."""
    import numpy as np

    from cgtutor.math.texture import sample

    for seed in range(40):
        p = generate("texture-mapping", seed).params
        if p["question"] != "choice":
            continue
        tex = np.array([[PALETTE[c][0] for c in row] for row in p["texture"]], dtype=float)
        cols, rows = p["size"]
        bl, br, _, tl = (np.array([float(v) for v in q]) for q in p["uv"])
        x = (np.arange(cols) + 0.5) / cols
        y = ((np.arange(rows) + 0.5) / rows)[::-1]  # top row first
        X, Y = np.meshgrid(x, y)
        uv = bl + X[..., None] * (br - bl) + Y[..., None] * (tl - bl)
        border = [float(c) for c in PALETTE[p["border"]][0]]
        pic = sample(tex[::-1], uv[..., 0], uv[..., 1], wrap_s=p["wrap"], border=border)
        right = _pictures(p)[p["candidates"].index("correct")]
        assert pic.tolist() == right, seed
