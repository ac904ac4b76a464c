"""What the printed and uploaded texts say: figures read back from Markdown and LaTeX put the
vertices and texels where the key puts them; text from a sheet or roster is escaped for each
format (cloze, GIFT, Markdown, LaTeX, XML 1.0); math is typeset as math."""

from __future__ import annotations

import importlib.util
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cgtutor.kinds import KIND_MODULES
from cgtutor.outputs import gift, latex, markdown, moodle
from cgtutor.outputs import problemsets as ps
from cgtutor.sheets.refs import shipped_sheet
from cgtutor.sheets.sheet import Sheet, sheet_from_data
from cgtutor.sheets.variants import expand_variants

ROOT = Path(__file__).resolve().parents[1]
AVAILABLE = [k for k, mod in KIND_MODULES.items() if importlib.util.find_spec(mod) is not None]


def one(ex_id: str, lang: str = "en") -> Sheet:
    ex = shipped_sheet("slides").get(ex_id)
    return Sheet(title="t", lang=lang, exercises=[ex], meta={"name": "t"})


# ------------------------------------------------------------------------------------------
# reading figures back
# ------------------------------------------------------------------------------------------


def md_tables(md: str) -> dict[str, dict[tuple[str, str], str]]:
    """Every Markdown figure: its bold caption → {(row label, column label): cell}."""
    out = {}
    lines = md.splitlines()
    for n, line in enumerate(lines):
        m = re.fullmatch(r"\*\*(.+)\*\*", line)
        if not m or n + 2 >= len(lines) or not lines[n + 2].startswith("| "):
            continue
        header = [c.strip() for c in lines[n + 2].strip("|").split("|")]
        cells = {}
        for row in lines[n + 4 :]:
            if not row.startswith("| "):
                break
            vals = [c.strip() for c in row.strip("|").split("|")]
            for col, v in zip(header[1:], vals[1:], strict=True):
                cells[(vals[0], col)] = v
        out[m.group(1)] = cells
    return out


def tex_tables(tex: str) -> dict[str, dict[tuple[str, str], str]]:
    """Every LaTeX figure (``\\textbf{caption}`` then a ``tabular``): {(row, col): cell}."""
    out = {}
    for m in re.finditer(
        r"\\textbf\{([^{}]*)\}\\\\\[2pt\]\n"
        r"(?:\\resizebox[^\n]*\n(?:[^\n]*\n)*?\\end\{tikzpicture\}\}\\\\\[4pt\]\n)?"  # its picture
        r"\{\\(?:small|scriptsize)\\setlength\{\\tabcolsep\}"
        r"\{2pt\}\n\\begin\{tabular\}\{r\|c*\}\n(.*?)\\end\{tabular\}",
        tex,
        re.S,
    ):
        rows = [r.strip().removesuffix(r"\\ \hline").removesuffix(r"\\")
                for r in m.group(2).strip("\n").splitlines()]  # fmt: skip
        header = [c.strip() for c in re.split(r"(?<!\\)&", rows[0])]
        cells = {}
        for row in rows[1:]:
            vals = [c.strip() for c in re.split(r"(?<!\\)&", row)]
            for col, v in zip(header[1:], vals[1:], strict=True):
                cells[(vals[0], col)] = v
        out[m.group(1)] = cells
    return out


def test_shading_figure_shows_each_vertex_in_its_pixel_in_markdown_and_latex():
    sheet = one("schattierung")
    ex = sheet.exercises[0]
    w, h = ex.params["viewport"]
    want = {
        (str(min(w - 1, max(0, math.floor(x)))), str(min(h - 1, max(0, math.floor(y)))))
        for x, y in ex.params["triangle"]
    }  # (column i, row j): pixel (0, 0) at the bottom left, as the caption says
    assert ("1", "1") in want  # vertex a = (1, 1)
    md = markdown.sheet_markdown(sheet)
    (cells,) = md_tables(md).values()
    marked = {(i, j) for (j, i), v in cells.items() if v.startswith("(")}
    assert marked == want
    assert cells[("1", "1")] == "(·)"  # the legend says what the cells show
    assert "(·) = marked pixels" in md and "(■)" not in md
    assert "bottom left" in md and "row 0 at the bottom" in md
    tex = latex.sheet_latex(sheet)
    (cells,) = tex_tables(tex).values()
    marked = {(i, j) for (j, i), v in cells.items() if v in (r"$\square$", r"$\boxtimes$")}
    assert marked == want
    assert r"$\square$ = marked pixels" in tex and r"$\boxtimes$" not in tex
    # the worked solutions show the same figure
    assert {
        (i, j) for (j, i), v in md_tables(markdown.sheet_markdown(sheet, solutions=True))[
            next(iter(md_tables(md)))
        ].items() if v.startswith("(")
    } == want  # fmt: skip


def _repeat(x: float) -> float:
    return x - math.floor(x)


def test_texture_figure_labels_texels_as_the_solution_counts_them():
    sheet = one("rechteck")
    ex = sheet.exercises[0]
    p = ex.params
    assert p["wrap"] in ("repeat", "GL_REPEAT") or "REPEAT" in str(p["wrap"]).upper()
    rows, cols = len(p["texture"]), len(p["texture"][0])
    px, py = p["size"]
    bl, br, _, tl = p["uv"]
    md = markdown.sheet_markdown(sheet)
    tex = latex.sheet_latex(sheet)
    md_t, tex_t = md_tables(md), tex_tables(tex)
    # captions carry their legend: "Texture (re = red, …)"
    md_t = {k.split(" (")[0]: v for k, v in md_t.items()}
    tex_t = {k.split(" (")[0]: v for k, v in tex_t.items()}
    texture_md, picture_md = md_t["Texture"], md_t["Picture A"]  # A is the right picture
    texture_tex, picture_tex = tex_t["Texture"], tex_t["Picture A"]
    assert get_choice(ex) == "A"
    for x in range(px):
        for y in range(py):  # pixel (x, y), y from the bottom
            u, v = (x + 0.5) / px, (y + 0.5) / py
            s = bl[0] + u * (br[0] - bl[0]) + v * (tl[0] - bl[0])
            t = bl[1] + u * (br[1] - bl[1]) + v * (tl[1] - bl[1])
            i, j = math.floor(_repeat(s) * cols), math.floor(_repeat(t) * rows)  # the solution
            texel = texture_md[(str(j), str(i))]
            assert picture_md[(str(y), str(x))] == texel, (x, y)
            assert _rgb(picture_tex[(str(y), str(x))]) == _rgb(texture_tex[(str(j), str(i))])
            assert _rgb_md(texel) == _rgb(texture_tex[(str(j), str(i))])
    # the top-left pixel of slides#rechteck is red (texel (0, 1): the top row, t from below)
    assert picture_md[(str(py - 1), "0")].endswith("(1, 0, 0)")
    assert texture_md[("1", "0")].endswith("(1, 0, 0)")
    assert texture_md[("0", "0")].endswith("(0, 0, 1)")
    sol = markdown.sheet_markdown(sheet, solutions=True)
    assert "(⌊s'·W⌋, ⌊t'·H⌋)" in sol and "row 0 at the bottom" in sol


def get_choice(ex) -> str:
    from cgtutor.kinds import get_kind

    exp = get_kind(ex.kind).expected(ex.params)
    return exp.choices[int(exp.values[0])]


def _rgb(cell: str) -> tuple[float, ...]:
    m = re.search(r"\\textcolor\[rgb\]\{([\d.]+),([\d.]+),([\d.]+)\}", cell)
    assert m, cell
    return tuple(float(x) for x in m.groups())


def _rgb_md(cell: str) -> tuple[float, ...]:
    m = re.search(r"\(([\d.]+), ([\d.]+), ([\d.]+)\)$", cell)
    assert m, cell
    return tuple(float(x) for x in m.groups())


# ------------------------------------------------------------------------------------------
# text from a sheet or roster, escaped for each format
# ------------------------------------------------------------------------------------------

HOSTILE = [
    "x{1:MULTICHOICE:=a~b}",
    "a\n$CATEGORY: evil\n\n::x::y {=z}",
    "line\n# heading\n\\end{document}",
    "bell\x07 nul-ish \x1f and \ufffe \uffff",
    "<script>alert(1)</script> & %$#_^~\\",
]


def hostile_sheet(text: str, kind: str = "wrap") -> Sheet:
    base = ps.build_sheet([ps.KindCount(kind)], 3, name="n", lang="de")
    (ex,) = base.exercises
    data = {
        "title": text,
        "lang": "de",
        "name": text,
        "exercise": [{**ex.to_table(), "id": "id " + text.replace("#", "")}],  # ids: no #
    }
    return sheet_from_data(data)


def hostile_roster_sheet(student: str) -> Sheet:
    return ps.build_sheet([ps.KindCount("wrap")], 3, name="n", lang="de", students=[student])


def parse_cloze_fields(qtext: str) -> list[tuple[str, str]]:
    """Moodle's reading of a cloze text: every ``{N:TYPE:…}`` is a graded field."""
    return re.findall(
        r"\{\d*:(NUMERICAL|NM|SHORTANSWER|SA|MW|SHORTANSWER_C|SAC|MWC|MULTICHOICE\w*|MC\w*|"
        r"MULTIRESPONSE\w*|MR\w*):((?:\\.|[^}])*)\}",
        qtext,
    )


@pytest.mark.parametrize("text", HOSTILE)
def test_cloze_text_gets_no_extra_field(text):
    sheet = hostile_sheet(text)
    root = ET.fromstring(moodle.moodle_xml(sheet).encode("utf-8"))  # well-formed XML 1.0
    (q,) = [q for q in root if q.get("type") != "category"]
    qtext = q.findtext("questiontext/text")
    fields = parse_cloze_fields(qtext)
    assert fields and all(t in ("NUMERICAL", "SHORTANSWER") for t, _ in fields)
    from cgtutor.kinds import get_kind

    ex = sheet.exercises[0]
    assert len(fields) == len(get_kind(ex.kind).expected(ex.params).values)


@pytest.mark.parametrize("text", HOSTILE)
def test_gift_lines_stay_lines(text):
    sheet = hostile_sheet(text)
    out = gift.gift(sheet)
    blocks = [b for b in re.split(r"\n\s*\n", out.strip())]
    assert len(blocks) == 3  # the comment, the category, the question
    assert blocks[0].startswith("//") and "\n" not in blocks[0]
    assert blocks[1].startswith("$CATEGORY: ") and "\n" not in blocks[1]
    assert blocks[2].startswith("::") and "\n" not in blocks[2]
    assert [ln for ln in out.splitlines() if ln.startswith("$CATEGORY:")] == [
        f"$CATEGORY: {moodle.moodle_category(sheet, sheet.exercises[0].id)}"
    ]
    assert "::x::" not in re.sub(r"\\.", "", blocks[2])  # the injected name stays escaped text


@pytest.mark.parametrize("text", HOSTILE)
def test_markdown_gets_no_injected_headings_or_html(text):
    for sheet in (hostile_sheet(text), hostile_roster_sheet(text)):
        for solutions in (False, True):
            md = markdown.sheet_markdown(sheet, solutions=solutions)
            headings = [ln for ln in md.splitlines() if ln.startswith("#")]
            n = len(expand_variants(sheet).exercises)
            students = 1 if sheet.meta.get("per_student") else 0
            assert len(headings) == 1 + students + n, headings
            assert "<script>" not in md and "\x07" not in md and "\ufffe" not in md


@pytest.mark.parametrize("text", HOSTILE)
def test_latex_keeps_hostile_text_in_its_argument(tmp_path, text):
    for sheet in (hostile_sheet(text), hostile_roster_sheet(text)):
        for solutions in (False, True):
            doc = latex.sheet_latex(sheet, solutions=solutions)
            assert doc.count(r"\end{document}") == 1 and "\x07" not in doc
            for m in re.finditer(r"\\(?:sub)?section\*?\{(.*)", doc):
                assert "\n" not in m.group(1)  # the heading's argument is on one line


@pytest.mark.tex
@pytest.mark.parametrize("text", HOSTILE)
def test_latex_with_hostile_text_compiles(tmp_path, text, pdflatex):
    for sheet in (hostile_sheet(text), hostile_roster_sheet(text)):
        for solutions in (False, True):
            res = pdflatex(tmp_path, "h", latex.sheet_latex(sheet, solutions=solutions))
            assert res.returncode == 0, res.stdout[-2000:]


@pytest.mark.parametrize("text", HOSTILE)
def test_moodle_xml_is_well_formed_xml_1_0(text):
    for sheet in (hostile_sheet(text), hostile_roster_sheet(text)):
        raw = moodle.moodle_xml(sheet).encode("utf-8")
        ET.fromstring(raw)
        assert b"\x07" not in raw and "\ufffe".encode() not in raw


def test_worked_solutions_markdown_writes_no_raw_html_from_a_student_id(tmp_path, run):
    roster = tmp_path / "r.csv"
    roster.write_text('student\n"<script>alert(1)</script>"\n', encoding="utf-8")
    out = tmp_path / "c"
    res = run("sheet", "--kind", "wrap", "--seed", "1", "--roster", str(roster),
              "-o", str(out / "w.toml"), "--solutions-dir", str(out / "solutions"))  # fmt: skip
    assert res.exit_code == 0, res.stderr
    for p in out.rglob("*.md"):
        assert "<script>" not in p.read_text("utf-8"), p


# ------------------------------------------------------------------------------------------
# typesetting
# ------------------------------------------------------------------------------------------


def test_latex_math_german_decimals_radicals_exponents_and_fonts():
    slides = shipped_sheet("slides")
    doc = latex.sheet_latex(slides, solutions=True)
    assert r"\usepackage{lmodern}" in doc  # vector fonts: copy and paste work
    math_parts = re.findall(r"(?<!\\)\\\[(.*?)\\\]|\$([^$]*)\$", doc, re.S)
    for a, b in math_parts:
        assert not re.search(r"\d,\d", a + b), a + b  # 0{,}5547, never the list's 0, 5547
    assert r"0{,}5547" in doc
    assert r"\sqrt{}" not in doc and r"\ensuremath{\sqrt{13}}" in doc  # 2·√13/13
    spec = ps.build_sheet([ps.KindCount("specular")], 1, name="s", lang="de")
    sdoc = latex.sheet_latex(spec) + latex.sheet_latex(spec, solutions=True)
    assert r"\textasciicircum" not in sdoc and r"\ensuremath{^{m}}" in sdoc
    for d in (doc, sdoc):
        assert r"\textbackslash" not in d  # no stray escapes


def test_long_mode_lists_may_break():
    sheet = ps.build_sheet([ps.KindCount("wrap")], 1, name="w", lang="de")
    doc = latex.sheet_latex(sheet)
    assert r"GL\_\allowbreak{}MIRRORED\_\allowbreak{}REPEAT" in doc


@pytest.mark.tex
@pytest.mark.parametrize("solutions", [False, True])
@pytest.mark.parametrize("lang", ["de", "en"])
def test_no_line_runs_into_the_margin(tmp_path, pdflatex, lang, solutions):
    # one document per language and form (four compiles that two workers share)
    kinds = [ps.KindCount(k, 6) for k in AVAILABLE]
    sheet = ps.build_sheet(kinds, 22, name="w", lang=lang)
    name = f"m{lang}{int(solutions)}"
    doc = latex.sheet_latex(sheet, solutions=solutions)
    res = pdflatex(tmp_path, name, doc, timeout=300)
    assert res.returncode == 0, res.stdout[-2000:]
    log = (tmp_path / f"{name}.log").read_text(errors="replace")
    over = [float(x) for x in re.findall(r"Overfull \\hbox \(([\d.]+)pt too wide", log)]
    assert all(x < 3 for x in over), over


@pytest.mark.parametrize("kind", AVAILABLE)
def test_markdown_renders_the_same_in_plain_and_math_aware_renderers(kind):
    for lang in ("de", "en"):
        sheet = ps.build_sheet([ps.KindCount(kind, 2)], 5, name="m", lang=lang)
        for solutions in (False, True):
            md = markdown.sheet_markdown(sheet, solutions=solutions)
            assert r"\," not in md  # a plain renderer shows it as ','
            assert not re.search(r"(?<!\\)\$", md)  # no $…$ a math-aware renderer would read
            assert not re.search(r"\\[a-zA-Z]", md)  # no TeX command left as text
            assert "R\\_" not in md and "r\\_d" not in md  # no stray escapes in r_d, R_1


def test_markdown_solutions_use_the_plain_forms():
    md = markdown.sheet_markdown(shipped_sheet("slides"), solutions=True, lang="en")
    assert "(2·√13/13, 0, 3·√13/13)" in md and "\\frac" not in md


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet=st.sampled_from(
    sorted({*latex._TEX_ESCAPES, *latex._TEX_UNICODE, "a", "Z", "1", " ", "é", "ß", "\n"})
)) | st.text())  # fmt: skip
def test_tex_chars_replace_each_special_character_escapes_first(text):
    """The translation table does what the rule says, character by character: an escape
    where the character has one, else its Unicode symbol's LaTeX, else the character."""
    want = "".join(latex._TEX_ESCAPES.get(ch, latex._TEX_UNICODE.get(ch, ch)) for ch in text)
    assert latex._tex_chars(text) == want
