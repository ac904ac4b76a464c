"""What a lecturer hands out unchanged (issue 23): Moodle questions read as Moodle's own
parser reads them (the model in test_export.py), pictures from the one figure model, printed
handouts that name each student, number from 1 and set every Latin-script name."""

from __future__ import annotations

import base64
import csv
import io
import re
import xml.etree.ElementTree as ET
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_export import html_unescape, parse_cloze

from cgtutor.kinds import KIND_MODULES, get_kind
from cgtutor.kinds.base import Misconception
from cgtutor.outputs import figures, gift, latex, lms, markdown, moodle
from cgtutor.outputs import problemsets as ps
from cgtutor.sheets.refs import shipped_sheet
from cgtutor.sheets.sheet import Sheet, dump_sheet, load_sheet, parse_sheet

ROOT = Path(__file__).resolve().parents[1]
#: The names of the issue: pdflatex sets each with T1 fonts and utf8 input.
NAMES = ["Ayşe Şahin", "Łukasz Nowak", "Antonín Dvořák", "Elif Gündoğan", "Zoë Weiß"]
#: Kinds whose statements have a picture (the figure model draws it).
PICTURED = [
    "diffuse",
    "phong",
    "shading-count",
    "mipmap",
    "envmap",
    "texture-mapping",
    "bilinear",
    "trilinear",
]


def _questions(sheet: Sheet) -> list[ET.Element]:
    root = ET.fromstring(moodle.moodle_xml(sheet).encode("utf-8"))
    return [q for q in root if q.get("type") != "category"]


def _sheets() -> list[Sheet]:
    out = [shipped_sheet("slides"), shipped_sheet("texturen")]
    out += [ps.build_sheet([ps.KindCount(k, 10)], 5, name="v", lang="de") for k in KIND_MODULES]
    return out


# ------------------------------------------------------------------------------------------
# Moodle: as the statement says
# ------------------------------------------------------------------------------------------


def test_moodle_feedback_statements_and_faces_as_moodle_reads_them():
    """Both shipped sheets and 10 variants of every kind: no feedback with a backslash
    Moodle leaves in, every answer format states the decimal point (no decimal comma, no
    fraction Moodle would not accept), envmap's face a word field accepting the faces the
    statement names."""
    faces_seen = 0
    for sheet in _sheets():
        for q in _questions(sheet):
            qtext = q.findtext("questiontext/text")
            fmt = " ".join(re.findall(r"<p><em>(.*?)</em></p>", qtext))
            if q.get("type") != "multichoice":
                assert not re.search(r"\d,\d", fmt), fmt  # Moodle reads 0,666 as 666
                assert "Bruch" not in fmt and "fraction" not in fmt, fmt
                assert any(w in fmt for w in ("Dezimalpunkt", "ganze Zahl", "Farbnamen")), fmt
            if q.get("type") == "cloze":
                fields = parse_cloze(qtext)
                assert len(fields) == qtext.count("{1:")
                for f in fields:
                    for a in f["answers"]:
                        assert "\\" not in a["feedback"], a["feedback"][:80]
                        assert not re.search(r"\\[^}#]", a["raw_feedback"])
                    if f["type"] == "SHORTANSWER" and "Seite als" in fmt:
                        words = {a["text"] for a in f["answers"] if a["fraction"] == 100}
                        if words & {"+X", "-X", "+Y", "-Y", "+Z", "-Z"}:
                            faces_seen += 1
            for a in q.findall("answer"):
                assert "\\" not in (a.findtext("feedback/text") or "")
                text = a.findtext("text") + (a.findtext("tolerance") or "")
                assert not re.search(r"\d\.\d{10,}", text), text  # no float repr
    assert faces_seen >= 5  # every cube-map variant asks its face as a word


def test_envmap_face_is_a_word_every_spelling_of_it_graded_as_check_grades():
    ex = next(
        e
        for e in ps.build_sheet([ps.KindCount("envmap", 10)], 5, name="v", lang="de").exercises
        if "face" in (get_kind("envmap").expected(e.params).formats or ())
    )
    k = get_kind("envmap")
    exp = k.expected(ex.params)
    assert exp.formats is not None
    i = exp.formats.index("face")
    field = lms.lms_field(k, exp, k.misconceptions(ex.params), i, "de")
    assert field.type == "shortanswer"
    rights = [a.text for a in field.answers if a.fraction == 100]
    name = {1: "+X", -1: "-X", 2: "+Y", -2: "-Y", 3: "+Z", -3: "-Z"}[int(exp.values[i])]
    assert rights[0] == name and name.replace("-", "−") in rights
    canon = exp.canonical("de")
    for w in rights:  # each spelling Moodle accepts is one check accepts
        assert k.check(ex.params, canon.replace(name, w, 1)).correct, w


def test_wrap_border_accepts_b_as_the_statement_says():
    k = get_kind("wrap")
    for seed in range(40):
        from cgtutor.sheets.sheet import generate

        ex = generate("wrap", seed, lang="de", ex_id="w")
        exp = k.expected(ex.params)
        idx = [j for j, v in enumerate(exp.values) if exp.spellings(j, v)]
        if idx:
            break
    else:  # pragma: no cover - the generator always asks GL_CLAMP_TO_BORDER
        pytest.fail("no border answer in 40 wrap variants")
    field = lms.lms_field(k, exp, k.misconceptions(ex.params), idx[0], "de")
    rights = {a.text.casefold() for a in field.answers if a.fraction == 100}
    assert {"rand", "border", "b"} <= rights
    assert "für die Randfarbe: Rand (oder b)" in lms.lms_answer_format(exp, "de")


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 3000), min_size=1, max_size=12))
def test_a_wrong_answers_band_reaches_half_way_to_the_nearest_other(thousandths):
    """Each wrong answer's band is the key's, narrowed to half the distance to the nearest
    other wrong answer: the rule written for every pair (numerical_field takes neighbours)."""
    ex = load_sheet(ROOT / "exercises" / "slides.toml", only="diffus").get("diffus")
    k = get_kind("diffuse")
    exp = k.expected(ex.params)
    wrong = [
        Misconception("light-not-normalized", (Fraction(t, 1000), Fraction(1), Fraction(1)))
        for t in thousandths
    ]
    _, *others = lms.numerical_field(k, exp, wrong, 0, "en").answers
    centres = [Fraction(w.text) for w in others]
    for w, v in zip(others, centres, strict=True):
        want = min([exp.tolerance.band(v), *(abs(o - v) / 2 for o in centres if o != v)])
        assert Fraction(w.tolerance) == want


_FIELD_TOLERANCES = ("places:0", "places:2", "places:3", "abs:1/40", "abs:3", "abs:0")
_FIELD_VALUES = st.one_of(
    st.integers(-4000, 4000).map(lambda k: Fraction(k, 2000)),  # ties at 3 places and fewer
    st.integers(-40, 40).map(Fraction),
    st.fractions(min_value=-10, max_value=10, max_denominator=10**4),
    st.floats(-10, 10, allow_nan=False).map(lambda x: round(x, 4)),
    st.integers(-40, 40).map(float),
)


@settings(max_examples=200, deadline=None)
@given(
    st.sampled_from(_FIELD_TOLERANCES),
    _FIELD_VALUES,
    st.lists(st.tuples(st.sampled_from(["light-not-normalized", "normal-not-normalized",
                                        "observer-in-diffuse"]), _FIELD_VALUES), max_size=12),
)  # fmt: skip
def test_a_field_built_on_integers_is_the_field_built_on_fractions(how, key, mistakes):
    """numerical_field's integer path (a band the same for every value) gives the field its
    Fraction path gives: the same rounded texts, groups, narrowed bands and feedback, for
    ties, whole numbers, floats and an exact (band 0) answer."""
    from cgtutor.answers.tolerance import Tolerance
    from cgtutor.records import replace

    kind_, arg = how.split(":")
    tol = Tolerance.places(int(arg)) if kind_ == "places" else Tolerance.absolute(Fraction(arg))
    ex = load_sheet(ROOT / "exercises" / "slides.toml", only="diffus").get("diffus")
    k = get_kind("diffuse")
    exp = replace(k.expected(ex.params), tolerance=tol)
    exp = replace(exp, values=(key, *exp.values[1:]))
    wrong = [Misconception(c, (v, Fraction(1), Fraction(1))) for c, v in mistakes]
    fast = lms._numerical_scaled(k, exp, wrong, 0, "de")
    slow = lms._numerical_fractions(k, exp, wrong, 0, "de")
    assert fast is None or fast == slow
    whole = all(Fraction(v).denominator == 1 for v in (key, *(v for _, v in mistakes)))
    if tol.value or whole:
        assert fast == slow  # the integer path took it: a band, or whole values of an exact one


def test_mistakes_that_round_alike_share_one_answer_naming_both():
    # slides#diffus, R: key 0.66564… (3 places: 0.666). Two mistakes 0.0008 apart, 0.5006
    # and 0.5014, both round to 0.501: one answer 0.501 whose feedback names both (a band
    # around each unrounded value would give the student of the second the first's).
    ex = load_sheet(ROOT / "exercises" / "slides.toml", only="diffus").get("diffus")
    k = get_kind("diffuse")
    exp = k.expected(ex.params)
    a, b, c = "light-not-normalized", "normal-not-normalized", "observer-in-diffuse"
    wrong = [
        Misconception(a, (Fraction(5006, 10000), Fraction(1), Fraction(1))),
        Misconception(b, (Fraction(5014, 10000), Fraction(2), Fraction(2))),
        Misconception(c, (Fraction(5004, 10000), Fraction(3), Fraction(3))),  # → 0.500
    ]
    field = lms.numerical_field(k, exp, wrong, 0, "en")
    right, *others = field.answers
    assert (right.text, right.tolerance) == ("0.666", "0.0005")
    assert [(w.text, w.codes) for w in others] == [("0.501", (a, b)), ("0.500", (c,))]
    # Moodle's first matching band: 0.501 typed (mistake a or b rounded) → the shared one
    typed = {Fraction("0.501"): (a, b), Fraction("0.5"): (c,), Fraction("0.5014"): (a, b)}
    for value, codes in typed.items():
        hit = next(
            w for w in field.answers if abs(value - Fraction(w.text)) <= Fraction(w.tolerance)
        )
        assert hit.codes == codes


def test_cloze_escape_writes_only_the_backslashes_moodle_removes():
    # Moodle: html_entity_decode, then \} → } and \# → #; the feedback is shown as HTML
    for text in ["L = (l − x)/|l − x|", 'a "b" ~ c {1:NUMERICAL:=1} #2 \\ \\} \\#', "x < y & z"]:
        raw = moodle.cloze_escape(text)
        assert re.findall(r"\\.", raw) == ["\\}"] * len(re.findall(r"\\.", raw))
        assert "~" not in raw and "{" not in raw
        stored = html_unescape(raw).replace("\\}", "}").replace("\\#", "#")
        assert html_unescape(stored) == text  # what the browser shows
        answer = moodle.cloze_answer(text)  # a short answer: compared as plain text
        assert html_unescape(answer).replace("\\}", "}").replace("\\#", "#") == text
        parsed = parse_cloze("{1:SHORTANSWER:=" + answer + "#" + raw + "}")
        assert parsed[0]["answers"][0]["text"] == text
        assert html_unescape(parsed[0]["answers"][0]["feedback"]) == text


def test_gift_statements_state_a_decimal_point():
    for kind in ("lod", "texcoord", "mesh-count"):
        sheet = ps.build_sheet([ps.KindCount(kind, 3)], 5, name="v", lang="de")
        text = gift.gift(sheet)
        for fmt in re.findall(r"<p><em>(.*?)</em></p>", text):
            assert not re.search(r"\d,\d", fmt) and "Bruch" not in fmt, fmt


# ------------------------------------------------------------------------------------------
# pictures
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", PICTURED)
def test_moodle_xml_embeds_each_picture_as_a_file(kind):
    sheet = ps.build_sheet([ps.KindCount(kind, 4)], 3, name="p", lang="de")
    pictured = 0
    for q in _questions(sheet):
        qt = q.find("questiontext")
        files = {f.get("name"): f for f in qt.findall("file")}
        pictured += bool(files)
        srcs = re.findall(r'src="@@PLUGINFILE@@/([^"]+)"', qt.findtext("text"))
        assert set(srcs) == set(files)
        for f in files.values():
            assert f.get("encoding") == "base64" and f.get("path") == "/"
            svg = ET.fromstring(base64.b64decode(f.text))
            assert svg.tag == "{http://www.w3.org/2000/svg}svg"
    assert pictured >= 2, f"{kind}: no picture file"  # (a sphere-map envmap has no cube)


def test_grey_texture_is_drawn_cell_by_cell_with_the_tables_values():
    from cgtutor.kinds.texturing._filtering import texture_figure

    # τ[i, j]: row j = 0 is the bottom row; the picture, like the table, shows j = 1 on top
    grid = [[Fraction(0), Fraction(255)], [Fraction(51), Fraction(1, 2)]]
    d = figures.picture(texture_figure(grid, "de", "Textur"), "de")
    assert d is not None
    rects = [s for s in d.shapes if isinstance(s, figures.Rect)]
    labels = [s.text for s in d.shapes if isinstance(s, figures.Label)]
    # top row (j = 1): 51 → grey 0.2, 1/2 → 0.5/255; bottom row (j = 0): 0 black, 255 white
    assert [r.fill for r in rects] == [
        (0.2, 0.2, 0.2),
        (1 / 510, 1 / 510, 1 / 510),
        (0.0, 0.0, 0.0),
        (1.0, 1.0, 1.0),
    ]
    assert rects[0].y < rects[2].y and rects[0].x < rects[1].x
    assert {"51", "0,5", "0", "255", "1"} <= set(labels)  # values, and j, i indices


def test_markdown_links_the_pictures_it_collects():
    sheet = ps.build_sheet([ps.KindCount(k, 1) for k in PICTURED], 3, name="p", lang="en")
    pics = figures.Pictures()
    text = markdown.sheet_markdown(sheet, pictures=pics)
    linked = re.findall(r"!\[(?:\\.|[^\]\\])*\]\(figures/(figure-[0-9a-f]{12}\.svg)\)", text)
    assert linked and set(linked) == set(pics.files)
    for svg in pics.files.values():
        ET.fromstring(svg.encode("utf-8"))
    assert "](figures/" not in markdown.sheet_markdown(sheet)  # no pictures: tables only


def test_pictures_are_written_as_one_set_and_kept_where_they_are_already(tmp_path):
    """Pictures.write puts every picture in its folder; a later export finds a picture whose
    file holds its bytes already and leaves that file as it is (its name is its content's
    hash), and rewrites one whose file differs (damaged, or another file at that name)."""
    import os

    sheet = ps.build_sheet([ps.KindCount(k, 1) for k in PICTURED], 3, name="p", lang="en")
    pics = figures.Pictures()
    markdown.sheet_markdown(sheet, pictures=pics)
    folder = tmp_path / "figures"
    pics.write(folder)
    assert {p.name: p.read_text(encoding="utf-8") for p in folder.iterdir()} == pics.files
    first, second, *_ = sorted(pics.files)
    kept = os.stat(folder / first)
    (folder / second).write_text("damaged", encoding="utf-8")
    pics.write(folder)
    assert os.stat(folder / first).st_ino == kept.st_ino  # not replaced
    assert (folder / second).read_text(encoding="utf-8") == pics.files[second]


def test_the_triangle_is_drawn_on_its_pixel_grid_with_the_centres():
    from cgtutor.sheets.sheet import generate

    ex = generate("shading-count", 2, lang="en", ex_id="s")
    (fig,) = get_kind("shading-count").statement(ex.params, "en").figures
    d = figures.picture(fig, "en")
    assert d is not None
    mask = fig.data["mask"]
    dots = [s for s in d.shapes if isinstance(s, figures.Dot)]
    (tri,) = [s for s in d.shapes if isinstance(s, figures.Poly)]
    assert len(dots) == len(mask) * len(mask[0]) + 3  # every pixel centre, and the corners
    assert len(tri.points) == 3


# ------------------------------------------------------------------------------------------
# printed handouts
# ------------------------------------------------------------------------------------------


def _roster_sheet(n: int = 30) -> Sheet:
    ids = [f"s{k:02d}" for k in range(1, n + 1)]
    names = (NAMES * n)[:n]
    kinds = ["diffuse", "shading-count", "mipmap", "envmap", "texture-mapping", "lod"]
    return ps.build_sheet(
        [ps.KindCount(k, 1) for k in kinds], 7, name="w", lang="de", students=ids, names=names
    )


def test_latex_handouts_name_each_student_and_number_from_1():
    sheet = _roster_sheet()
    doc = latex.sheet_latex(sheet)
    assert "U+" not in doc and "DeclareUnicodeCharacter{015F}" not in doc
    sections = doc.split(r"\section*{")[1:]
    assert len(sections) == 30
    for k, sec in enumerate(sections):
        assert sec.startswith(f"{NAMES[k % 5]} (s{k + 1:02d})}}")
        nums = re.findall(r"\\subsection\*\{(\d+)\. ", sec)
        assert nums == [str(i) for i in range(1, 7)]
    assert r"\subsection{" not in doc  # no 0.1, 0.2 …
    assert r"\ensuremath{C_{d-1}[2i,2j]}" in doc or "C_{d" not in doc
    assert "r\\_\\allowbreak{}d" not in doc and "L\\_\\allowbreak{}a" not in doc


@pytest.mark.tex
def test_latex_roster_of_30_compiles_with_every_name(tmp_path, pdflatex):
    res = pdflatex(tmp_path, "r", latex.sheet_latex(_roster_sheet()), timeout=300)
    assert res.returncode == 0, res.stdout[-3000:]
    log = (tmp_path / "r.log").read_text(errors="replace")
    assert "Missing character" not in log
    assert (tmp_path / "r.pdf").stat().st_size > 10_000


def test_markdown_handout_formulas_read_as_written():
    from cgtutor.sheets.sheet import generate

    ex = generate("mipmap", 0, lang="de", ex_id="m")
    text = markdown.sheet_markdown(Sheet(title="t", lang="de", exercises=[ex]))
    assert "C_(d−1)[2i,2j]" in text and "C\\_(" not in text and "\\[2i" not in text


def test_latex_formulas_are_math_not_code():
    # written by hand: a symbol with its subscript in math, upright where it is a word
    assert latex.tex_escape("L_spec + L_diff") == (
        r"\ensuremath{L_{\mathrm{spec}}} + \ensuremath{L_{\mathrm{diff}}}"
    )
    assert latex.tex_escape("uv_ul") == r"\ensuremath{uv_{\mathrm{ul}}}"
    assert latex.tex_escape("r_d") == r"\ensuremath{r_{d}}"
    assert latex.tex_escape("C_(d−1)[2i,2j]") == r"\ensuremath{C_{d-1}[2i,2j]}"
    assert latex.tex_escape("GL_REPEAT") == r"GL\_\allowbreak{}REPEAT"  # a name stays text
    for name in ("slides", "texturen"):
        for solutions in (False, True):
            text = latex.sheet_latex(shipped_sheet(name), solutions=solutions)
            shown = re.findall(r"(?<![A-Za-z\\])(?:[A-Za-z]|uv|st)\\_\\allowbreak", text)
            assert not shown, (name, solutions, shown[:3])


def test_handout_files_keep_the_letters_and_an_index_maps_ids(tmp_path):
    assert ps.transliterate("Zoë Weiß") == "Zoe Weiss"
    # a roster whose ids are the names (the issue's): the files keep the letters
    kinds = [ps.KindCount("diffuse", 1)]
    sheet = ps.build_sheet(kinds, 7, name="w", lang="de", students=NAMES)
    out = ps.plan_outputs(sheet, tmp_path / "w.toml", tmp_path / "sol")
    names = {p.name for p in out.files if p.parent == tmp_path / "w"}
    assert {"Ayse_Sahin.md", "Lukasz_Nowak.md", "Antonin_Dvorak.md", "Elif_Gundogan.md",
            "Zoe_Weiss.md", "index.csv"} <= names  # fmt: skip
    index = out.files[tmp_path / "w" / "index.csv"].splitlines()
    assert index[0] == "student,name,handout" and index[5] == "Zoë Weiß,,Zoe_Weiss.md"
    # ids and a name column: the handout is named by the id, headed by the name
    out = ps.plan_outputs(_roster_sheet(5), tmp_path / "two" / "w.toml", tmp_path / "sol")
    index = out.files[tmp_path / "two" / "w" / "index.csv"].splitlines()
    assert index[5] == "s05,Zoë Weiß,s05.md"
    zoe = out.files[tmp_path / "two" / "w" / "s05.md"]
    assert zoe.splitlines()[2] == "# Zoë Weiß (s05)" and "## 1. " in zoe
    assert any(p.parent.name == "figures" for p in out.files)  # pictures beside the handouts


def test_roster_names_come_from_the_name_column():
    text = "student;name;mail\ns1;Zoë Weiß;z@x\ns2;;b@x\n"
    ids = ps.parse_roster(text)
    assert ps.roster_names(text, ids) == ["Zoë Weiß", ""]
    assert ps.roster_names(text, ids, name_column="mail") == ["z@x", "b@x"]
    assert ps.roster_names("student\ns1\n", ["s1"]) is None
    with pytest.raises(ps.RosterError, match="no column 'Name2'"):
        ps.roster_names(text, ids, name_column="Name2")


_ROWS = ", ".join(
    "[" + ", ".join(str((r * 7 + c) % 256) for c in range(32)) + "]" for r in range(32)
)
BIG_MIPMAP = f"""
title = "t"
lang = "de"
[[exercise]]
id = "big"
kind = "mipmap"
channel = [{_ROWS}]
"""


def test_a_mipmap_larger_than_a_handout_shows_is_refused_with_a_clear_message():
    sheet = parse_sheet(BIG_MIPMAP)
    for render in (
        lambda: markdown.sheet_markdown(sheet),
        lambda: latex.sheet_latex(sheet),
        lambda: moodle.moodle_xml(sheet),
        lambda: gift.gift(sheet),
    ):
        with pytest.raises(figures.FigureTooLargeError, match=r"'big'.*32×32.*16×16"):
            render()
    assert "Lösungsweg" in markdown.sheet_markdown(sheet, solutions=True)  # the key is fine


# ------------------------------------------------------------------------------------------
# distinct variants within a roster
# ------------------------------------------------------------------------------------------


def test_no_two_students_of_a_roster_get_the_same_variant_where_the_space_allows():
    import json

    from cgtutor.sheets.variants import (
        expand_variants,
        find_code,
        redraw_of,
        resolve_variant,
        variant_code,
    )

    ids = [f"s{i:03d}" for i in range(200)]
    sheet = ps.build_sheet([ps.KindCount("mesh-count", 1)], 11, name="d", students=ids)
    full = [e for e in expand_variants(sheet).exercises if e.id == "mesh-count-1"]
    params = [json.dumps(e.params, sort_keys=True) for e in full]
    assert len(set(params)) == 200  # every student their own numbers
    redrawn = sheet.meta["redraws"]["mesh-count-1"]
    assert len(redrawn) == 7  # without them 7 students share a variant (docs/sheets.md)
    for sid in redrawn:  # grading, codes and records all find the redrawn variant
        ex = resolve_variant(sheet, sid, "mesh-count-1")
        assert redraw_of(sheet, sid, "mesh-count-1") == redrawn[sid]
        assert ex.params == next(e for e in full if e.student == sid).params
        assert find_code(sheet, variant_code(ex)) == (sid, "mesh-count-1")
        assert ps.student_sheet(sheet, sid).get("mesh-count-1").params == ex.params
    back = parse_sheet(dump_sheet(sheet))
    assert back.meta["redraws"] == sheet.meta["redraws"]
    ps.verify_generated(back)  # regenerating gives the same redraws
    # a sheet written without redraws keeps its variants
    plain = Sheet(
        title=sheet.title,
        lang=sheet.lang,
        exercises=sheet.exercises,
        seed=sheet.seed,
        meta={k: v for k, v in sheet.meta.items() if k != "redraws"},
    )
    assert all(redraw_of(plain, sid, "mesh-count-1") == 0 for sid in ids)


def test_the_redraws_found_while_the_files_are_written_are_the_sheets_redraws(tmp_path):
    """``cgtutor sheet`` draws each variant once: the redraws are found while the files are
    written (``write_problem_set(distinct=True)``), and every file has the bytes of the sheet
    whose redraws were found first (``build_sheet``, then ``plan_outputs``)."""
    ids = [f"s{i:03d}" for i in range(60)]
    specs = [ps.KindCount("mesh-count", 2), ps.KindCount("mipmap", 1)]
    first = ps.build_sheet(specs, 11, name="d", students=ids)
    assert first.meta["redraws"]  # the roster is large enough for repeats
    planned = ps.plan_outputs(first, tmp_path / "a" / "d.toml", tmp_path / "a" / "sol")
    late = ps.build_sheet(specs, 11, name="d", students=ids, redraws=False)
    assert "redraws" not in late.meta
    written = ps.write_problem_set(
        late, tmp_path / "b" / "d.toml", tmp_path / "b" / "sol", distinct=True
    )
    assert set(written) <= {tmp_path / "b" / q.relative_to(tmp_path / "a") for q in planned.files}
    made = {q.relative_to(tmp_path / "b") for q in (tmp_path / "b").rglob("*") if q.is_file()}
    # and the variants file beside the sheet, which only the streaming writer writes (a
    # cache of what it drew, not one of the planned outputs: tests/test_variant_store.py)
    assert made == {q.relative_to(tmp_path / "a") for q in planned.files} | {
        Path("d.toml"), Path(".d.variants.jsonl")}  # fmt: skip
    for path, text in planned.files.items():
        other = tmp_path / "b" / path.relative_to(tmp_path / "a")
        assert other.read_text(encoding="utf-8") == text, other
    back = load_sheet(tmp_path / "b" / "d.toml")
    assert back.meta["redraws"] == first.meta["redraws"]
    assert list(back.meta["redraws"]) == list(first.meta["redraws"])  # the same order


def test_writers_forget_the_variants_they_wrote_and_write_the_same(monkeypatch):
    """The streaming writers forget what the kinds remember of the variants already written
    (``forget_variants``), so that memory does not grow with the roster; the output is the
    same whether they forget after every student or never."""
    from cgtutor.kinds import base
    from cgtutor.outputs.export import export_sheet
    from cgtutor.sheets import variants

    ids = [f"s{i:02d}" for i in range(24)]
    specs = [ps.KindCount("mipmap", 1), ps.KindCount("wrap", 1), ps.KindCount("texcoord", 1)]
    sheet = ps.build_sheet(specs, 5, name="m", students=ids)
    monkeypatch.setattr(variants, "FORGET_EVERY", 10**6)
    base.forget_variants()
    kept = export_sheet(sheet, "moodle-xml")
    most = max(len(m) for m in base._MEMOS.values())
    assert most >= len(ids)  # without forgetting, every variant is remembered
    monkeypatch.setattr(variants, "FORGET_EVERY", 1)
    base.forget_variants()
    assert export_sheet(sheet, "moodle-xml") == kept
    assert max(len(m) for m in base._MEMOS.values()) <= 2  # one student's variant a kind


def test_the_index_is_inert_in_a_spreadsheet_whichever_delimiter_it_splits_on(tmp_path):
    # a roster's ids and names are the students' own text: a German spreadsheet splits the
    # line on ";", so a formula behind one is as live as one at the start of the cell
    evil = ["x;=cmd|' /C calc'!A0;", "a|@SUM(A1)", "b,-2+cmd|' /C calc'!A0", "+1 anna"]
    kinds = [ps.KindCount("mipmap", 1)]
    sheet = ps.build_sheet(kinds, 7, name="w", lang="de", students=["s1", *evil],
                           names=[*evil, "Eve"])  # fmt: skip
    out = ps.plan_outputs(sheet, tmp_path / "w.toml", tmp_path / "sol")
    text = out.files[tmp_path / "w" / "index.csv"]
    rows = list(csv.reader(io.StringIO(text)))
    assert len(rows) == 6 and rows[0] == ["student", "name", "handout"]
    live = [(d, part) for d in ",;\t|" for line in text.splitlines() for part in line.split(d)
            if part.lstrip(' "')[:1] in ("=", "+", "-", "@")]  # fmt: skip
    assert live == []
    # the text is kept: only a ' before each formula character
    assert rows[1][1] == "x;'=cmd|' /C calc'!A0;" and rows[2][0] == "x;'=cmd|' /C calc'!A0;"
    assert rows[5][0] == "'+1 anna" and rows[5][1] == "Eve"
