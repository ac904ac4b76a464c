"""One row convention for every figure of a grid, stated in the same words everywhere
(issue 21, "Statements that give the key's answer"; docs/conventions.md §5, "Rows of a
figure").

Every statement that shows a grid (texels, a mip-map's level 0, a light map, heights, pixels)
shows its top row first, labels each row with its index j, j = 0 the bottom row, and says
so in these words. The words are written out here, not taken from the code, so that a
statement that words it differently (or not at all) fails.
"""

from __future__ import annotations

import random
import re
from pathlib import Path
from typing import Any

import pytest

from cgtutor.kinds import get_kind, kind_names
from cgtutor.kinds.base import Figure, Statement
from cgtutor.outputs.figures import figure_rows
from cgtutor.sheets.sheet import load_sheet

SLIDES_SHEET = Path(__file__).resolve().parents[1] / "cgtutor" / "data" / "slides.toml"

SEEDS = range(12)

#: The sentence every such statement holds (the part in parentheses names the coordinate
#: that is 0 on the bottom row: t for texels, y for pixels, v for heights; mipmap names none).
SAID = {
    "de": "Tabellen und Bilder zeigen die oberste Zeile zuerst (wie auf den Folien), links "
    "neben jeder Zeile ihren Index j; Zeile j = 0 liegt unten{at}.",
    "en": "Tables and pictures show the top row first (as the slides draw them), each row's "
    "index j at its left; row j = 0 lies at the bottom{at}.",
}
AT = {"de": " (bei {} = 0)", "en": " (at {} = 0)"}
#: An answer written row by row is written in the figures' order.
ROWS_ANSWER = {"de": "oberste Zeile zuerst", "en": "top row first"}
#: What statements said before the convention was one (each a second convention).
OLD = (
    "Zeile 0 ist oben",
    "row 0 is the top one",
    "Zeile j = 0 zuerst",
    "row j = 0 first",
    "oben: Zeile j",
    "top: row j",
)


def said(lang: str, text: str) -> bool:
    """Whether ``text`` states the convention (with some coordinate, or none)."""
    forms = [SAID[lang].format(at="")]
    forms += [SAID[lang].format(at=AT[lang].format(a)) for a in ("t", "y", "v")]
    return any(f in text for f in forms)


def is_grid(fig: Figure) -> bool:
    """A figure that shows a grid: the grid types, or a table of texels (its first header
    cell names the row index j)."""
    if fig.type in ("grid", "colors", "mask"):
        return True
    return fig.type == "table" and str(fig.data["header"][0]).startswith("j ")


def statements() -> list[tuple[str, str, Any, Statement]]:
    """Every kind's statements over a few seeds, with the shipped sheet's exercises and the
    other questions of the kinds whose question a sheet picks."""
    out = []
    for name in kind_names():
        kind = get_kind(name)
        for seed in SEEDS:
            params = kind.generate(random.Random(seed))
            for lang in ("de", "en"):
                out.append((f"{name}@{seed}", lang, params, kind.statement(params, lang)))
    sheet = load_sheet(SLIDES_SHEET)
    for ex in sheet.exercises:
        kind = get_kind(ex.kind)
        for lang in ("de", "en"):
            out.append((f"slides#{ex.id}", lang, ex.params, kind.statement(ex.params, lang)))
    tm = get_kind("texture-mapping")
    texture = [["red", "green", "blue"], ["yellow", "white", "black"]]
    uv = [[0, 0], [1, 0], [1, 1], [0, 1]]
    for extra in (
        {"question": "draw", "size": [4, 3]},
        {"question": "draw", "size": [3, 1]},
        {"question": "texels", "points": [[0.25, 0.75]]},
    ):
        p = tm.validate({"texture": texture, "uv": uv, "wrap": "GL_REPEAT", **extra})
        for lang in ("de", "en"):
            out.append((f"texture-mapping {extra['question']}", lang, p, tm.statement(p, lang)))
    return out


STATEMENTS = statements()


@pytest.mark.parametrize(
    "where,lang,params,st", STATEMENTS, ids=[f"{s[0]}-{s[1]}" for s in STATEMENTS]
)
def test_every_grid_figure_is_stated_and_labelled(where, lang, params, st):
    grids = [f for f in st.figures if is_grid(f)]
    for old in OLD:
        assert old not in st.text and old not in st.answer_format, (where, old)
        assert all(old not in f.caption for f in st.figures), (where, old)
    if not grids:
        assert not said(lang, st.text), where  # said only where a grid is shown
        return
    assert said(lang, st.text), (where, st.text)
    for fig in grids:
        # every view labels the rows by j from the bottom
        assert fig.data.get("origin") == "bottom-left", (where, fig.caption)
        _, rows = figure_rows(fig, lang)
        labels = [r[0] for r in rows]
        n = len(labels)
        if fig.data.get("truncated"):
            continue  # the top rows of a larger texture (a terminal-only figure)
        # the top row first: j = n − 1, …, 1, 0
        assert labels == [str(j) for j in range(n - 1, -1, -1)], (where, fig.caption, labels)


@pytest.mark.parametrize(
    "where,lang,params,st", STATEMENTS, ids=[f"{s[0]}-{s[1]}" for s in STATEMENTS]
)
def test_answers_written_row_by_row_say_top_row_first(where, lang, params, st):
    row_by_row = re.search(
        r"zeilenweise|Zeilen? aus je|row by row|rows? of \d+ colour", st.answer_format
    )
    if row_by_row:
        assert ROWS_ANSWER[lang] in st.answer_format, (where, st.answer_format)


def test_a_texel_table_lists_the_texture_top_row_first():
    """bilinear's sheet gives the texture row j = 0 (t = 0) first; the table shows it last,
    under the label 0, and the top row (j = 1) first."""
    kind = get_kind("bilinear")
    p = kind.validate({"texture": [[10, 20], [30, 40]], "s": 0.5, "t": 0.5,
                       "wrap": "GL_REPEAT"})  # fmt: skip
    (fig,) = kind.statement(p, "en").figures
    assert fig.data["rows"] == [["1", "30", "40"], ["0", "10", "20"]]


def test_lightmap_and_bump_tables_top_row_first():
    """The light map's and the bump map's tables were the two that listed j = 0 first."""
    lm = get_kind("lightmap")
    p = lm.validate({"texel": [1, 1, 1], "lightmap": [[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]],
                     "st": [0.5, 0.5]})  # fmt: skip
    table, pic = lm.statement(p, "en").figures
    assert [r[0] for r in table.data["rows"]] == ["2", "1", "0"]
    assert table.data["rows"][0][1:] == ["(0.5, 0.5, 0.5)", "(0.6, 0.6, 0.6)"]
    assert pic.data["cells"][0][0] == [0.5, 0.5, 0.5]  # the picture's top row: j = 2 too
    bump = get_kind("bump")
    heights = [[0, 1, 2], [3, 4, 5], [6, 7, 8]]
    p = bump.validate({"heights": heights, "at": [1, 1], "light": [0, 0, 1]})
    (table,) = bump.statement(p, "de").figures
    assert table.data["rows"] == [["2", "6", "7", "8"], ["1", "3", "4", "5"], ["0", "0", "1", "2"]]


def test_terminal_labels_rows_from_the_bottom():
    """The terminal's text figures label the rows as every export does."""
    import io

    from rich.console import Console

    from cgtutor.cli.render import figure

    fig = (
        get_kind("mipmap")
        .statement(load_sheet(SLIDES_SHEET).by_id()["mipmap"].params, "en")
        .figures[0]
    )
    buf = io.StringIO()
    figure(Console(file=buf, width=80, color_system=None), fig)
    lines = [ln for ln in buf.getvalue().splitlines() if "│" in ln][1:]
    assert [ln.split("│")[0].strip() for ln in lines] == ["3", "2", "1", "0"]
    assert lines[0].split("│")[1].split() == ["159", "160", "133", "133"]  # the top row first
