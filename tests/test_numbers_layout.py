"""Numbers written as the statements write them (digit groups, German thousands points), and
the terminal layout at 80 columns (panel titles, ``cgtutor list``).

Every expected value below is written out by hand: 54 500 is 54500, 1 000 000 is 10**6,
54.500 read as a decimal is 109/2.
"""

from __future__ import annotations

import re
from fractions import Fraction as F  # noqa: N817 (short name keeps tables readable)

import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs
from rich.cells import cell_len
from rich.console import Console

from cgtutor.answers import parse_answer
from cgtutor.cli import render
from cgtutor.errors import AnswerFormatError
from cgtutor.grading.fast import fast_values
from cgtutor.kinds.base import Statement, Verdict

NNBSP, NBSP, THIN = "\u202f", "\u00a0", "\u2009"


def values(text: str, count: int | None = None, lang: str | None = None) -> tuple[F, ...]:
    return tuple(s.exact for s in parse_answer(text, expected_count=count, lang=lang).values)


# -- digit groups with no-break, narrow no-break and thin spaces -------------------------------


@pytest.mark.parametrize(
    ("text", "count", "want"),
    [
        (f"54{NNBSP}500", None, (F(54500),)),
        (f"54{NBSP}500", 1, (F(54500),)),
        (f"54{THIN}500", None, (F(54500),)),
        (f"140 72 54{NNBSP}500", None, (F(140), F(72), F(54500))),
        (f"140 72 54{NNBSP}500", 3, (F(140), F(72), F(54500))),
        (f"1{NBSP}000{NBSP}000", None, (F(10**6),)),
        (f"-1{NNBSP}024", None, (F(-1024),)),
        (f"12{NNBSP}500.5", None, (F(25001, 2),)),  # 12500.5
        (f"54{NNBSP}500,5; 2", None, (F(109001, 2), F(2))),  # 54500,5 and 2
        # not a group of three after a head of one to three digits: separates as before
        (f"1{NBSP}2", None, (F(1), F(2))),
        (f"1234{NNBSP}567", None, (F(1234), F(567))),
        (f"0{NNBSP}500", None, (F(0), F(500))),
        (f"1{NNBSP}5000", None, (F(1), F(5000))),
    ],
)
def test_no_break_spaces_group_digits(text, count, want):
    ans = parse_answer(text, expected_count=count)
    assert tuple(s.exact for s in ans.values) == want
    assert ans.text == text


def test_statement_numbers_read_back_in_a_check():
    # the issue: `check mesh-count@2 "140 72 54 500"` (as the statement writes 54 500) said
    # 4 values were given. Any variant whose key has a value of five digits or more: each
    # value written with narrow no-break spaces (and with plain spaces) is the right answer.
    from cgtutor.kinds import get_kind
    from cgtutor.sheets.sheet import generate

    k = get_kind("mesh-count")
    for seed in range(1, 200):
        ex = generate("mesh-count", seed, lang="de")
        key = [int(v) for v in k.expected(ex.params).values]
        if any(v >= 10_000 for v in key):
            break
    else:  # pragma: no cover - the kind has such variants (55 fragments x 1 000 triangles)
        pytest.skip("no mesh-count variant with a five-digit value")
    grouped = " ".join(f"{v:,}".replace(",", NNBSP) for v in key)
    assert k.check(ex.params, grouped, "de").verdict is Verdict.CORRECT
    # with plain spaces: right where one grouping gives three values, else refused as
    # ambiguous with a way to write it (never graded as wrong)
    plain = k.check(ex.params, " ".join(f"{v:,}".replace(",", " ") for v in key), "de")
    if plain.verdict is Verdict.UNPARSEABLE:
        assert "ohne Leerzeichen" in plain.feedback and "'; '" in plain.feedback
    else:
        assert plain.verdict is Verdict.CORRECT


# -- plain spaces between digit groups, where the expected count decides ---------------------


@pytest.mark.parametrize(
    ("text", "count", "want"),
    [
        ("140 72 54 500", 3, (F(140), F(72), F(54500))),
        ("140 72 54 500", 4, (F(140), F(72), F(54), F(500))),  # the plain reading fits
        ("140 72 54 500", None, (F(140), F(72), F(54), F(500))),  # nothing to decide by
        ("140 72 54 500", 2, (F(140), F(72), F(54), F(500))),  # no grouping gives 2: as is
        ("1 000 000", 1, (F(10**6),)),
        ("1 500 2 500", 2, (F(1500), F(2500))),
        ("-1 500 2", 2, (F(-1500), F(2))),
        ("1 500.5", 1, (F(3001, 2),)),  # 1500.5
        ("(1 500, 2)", 2, (F(1500), F(2))),
        ("0 500", 1, (F(0), F(500))),  # a head does not start with 0
        ("1234 567", 1, (F(1234), F(567))),  # a head has at most three digits
        ("12 3456", 1, (F(12), F(3456))),  # a group has exactly three digits
        ("2^2 500", 1, (F(4), F(500))),  # a head stands at the start of a value
        ("1 500e3", 1, (F(1), F(500000))),  # a group is not followed by an exponent
    ],
)
def test_plain_space_digit_groups(text, count, want):
    ans = parse_answer(text, expected_count=count)
    assert tuple(s.exact for s in ans.values) == want
    assert ans.text == text


@pytest.mark.parametrize(
    ("text", "count"), [("1 500 2 500", 3), ("1 500 000", 2), ("159 160 133 133", 2)]
)
def test_two_groupings_that_fit_are_refused(text, count):
    # "1 500 2 500" as 3 values: 1500, 2, 500 or 1, 500, 2500
    with pytest.raises(AnswerFormatError) as info:
        parse_answer(text, expected_count=count)
    err = info.value
    first_two = text.split()[:2]
    joined = "".join(first_two)
    assert joined in str(err) and f"{first_two[0]}, {first_two[1]}" in str(err)
    assert joined in err.localized("de") and f"{first_two[0]}; {first_two[1]}" in (
        err.localized("de")
    )
    assert err.position == len(first_two[0])  # the space between them
    assert err.localized("de") != str(err)


# -- German thousands points ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "whole", "spaced", "decimal"),
    [("54.500", "54500", "54 500", "54,5"), ("1.024", "1024", "1 024", "1,024"),
     ("140 72 54.500", "54500", "54 500", "54,5"), ("-2.000", "2000", "2 000", "2,0")],
)  # fmt: skip
def test_german_point_before_three_digits_is_refused(text, whole, spaced, decimal):
    with pytest.raises(AnswerFormatError) as info:
        parse_answer(text, expected_count=len(text.split()), lang="de")
    de, en = info.value.localized("de"), str(info.value)
    for how in (whole, spaced, decimal):
        assert how in de and how in en
    assert "Tausenderpunkt" in de and "thousands point" in en
    assert text[info.value.position] == "."


@pytest.mark.parametrize(
    ("text", "how"), [("1.024.000", "1024000"), ("1.500,5", "1500,5"), ("0.5 1.024.000", "1024000")]
)
def test_german_thousands_chains_are_refused(text, how):
    with pytest.raises(AnswerFormatError) as info:
        parse_answer(text, lang="de")
    assert how in info.value.localized("de") and "Tausenderpunkten" in info.value.localized("de")


@pytest.mark.parametrize(
    ("text", "lang", "want"),
    [
        ("0.125", "de", (F(1, 8),)),  # a head of 0: a decimal point, as before
        ("3.14", "de", (F(157, 50),)),
        ("12.5", "de", (F(25, 2),)),
        ("1234.500", "de", (F(2469, 2),)),  # a head of four digits cannot be a thousands group
        ("1.000 0.920 0.100", "de", (F(1), F(23, 25), F(1, 10))),  # 0.920 shows the points
        ("54.500", "en", (F(109, 2),)),
        ("54.500", None, (F(109, 2),)),
        ("16,384", "de", (F(2048, 125),)),  # the German decimal comma, as before
    ],
)
def test_points_that_stay_decimal_points(text, lang, want):
    assert values(text, len(text.split()), lang) == want


def test_german_point_in_a_kind_check_says_how_to_write_it():
    from cgtutor.kinds import get_kind
    from cgtutor.sheets.sheet import generate

    k = get_kind("mesh-count")
    ex = generate("mesh-count", 1, lang="de")
    res = k.check(ex.params, "1.024 1 2", "de")
    assert res.verdict is Verdict.UNPARSEABLE
    assert "1024" in res.feedback and "1,024" in res.feedback
    res_en = k.check(ex.params, "1.024 1 2", "en")
    assert res_en.verdict is not Verdict.UNPARSEABLE  # in English the point is a decimal point


# -- the fast reader agrees with the grammar --------------------------------------------------

_group = hs.integers(0, 999).map(lambda n: f"{n:03d}")
_head = hs.sampled_from(["", "-"]).flatmap(lambda s: hs.integers(0, 999).map(lambda n: f"{s}{n}"))
_number = hs.one_of(
    hs.builds(lambda h, g: f"{h}.{g}", _head, _group),  # 54.500, 0.125
    hs.builds(lambda h, g: f"{h},{g}", _head, _group),  # 54,500
    hs.builds(lambda h, g, sep: f"{h}{sep}{g}", _head, _group, hs.sampled_from([" ", NNBSP])),
    _head,
    hs.builds(lambda h, g: f"{h}.{g}", _head, hs.integers(0, 99).map(str)),
)
_sep = hs.sampled_from([" ", "; ", ", ", "\n"])


@settings(deadline=None, max_examples=300)
@given(hs.lists(_number, min_size=1, max_size=4), hs.data(), hs.sampled_from(["de", "en", None]))
def test_fast_values_agree_with_the_grammar(nums, data, lang):
    seps = [data.draw(_sep) for _ in nums[1:]]
    text = nums[0] + "".join(s + n for s, n in zip(seps, nums[1:], strict=True))
    for n in range(1, len(text.split()) + 2):
        fast = fast_values(text, n, lang)
        if fast is None:
            continue  # the grammar decides
        full = parse_answer(text, expected_count=n, lang=lang)  # must not refuse
        assert [s.exact for s in full.values] == [F(N, 10**k) for N, k, _ in fast]


def test_fast_values_leave_groups_and_points_to_the_grammar():
    assert fast_values("54.500", 1, "de") is None
    assert fast_values("140 72 54 500", 3, "de") is None
    assert fast_values(f"140 72 54{NNBSP}500", 3, "de") is None
    assert fast_values("0.125", 1, "de") == [(125, 3, "0.125")]
    assert fast_values("54.500", 1, "en") == [(54500, 3, "54.500")]


def test_grader_verdicts_equal_check_for_groups_and_points():
    from cgtutor.grading.grader import Grader
    from cgtutor.kinds import get_kind
    from cgtutor.sheets.sheet import Sheet, generate

    k = get_kind("mesh-count")
    ex = generate("mesh-count", 1, lang="de")
    key = [int(v) for v in k.expected(ex.params).values]
    texts = [
        " ".join(map(str, key)),
        " ".join(f"{v:,}".replace(",", " ") for v in key),
        " ".join(f"{v:,}".replace(",", NNBSP) for v in key),
        " ".join(f"{v:,}".replace(",", ".") for v in key),
        "1.024 " + " ".join(map(str, key[1:])),
        "0.125 " + " ".join(map(str, key[1:])),
    ]
    g = Grader(Sheet(title="t", lang="de", exercises=[ex]), lang="de")
    for text in texts:
        got = g.grade("s", ex.id, text)
        ref = k.check(ex.params, text, "de")
        assert got[1] == str(ref.verdict), text
        assert got[4] == ref.feedback, text


# -- panel titles at 80 columns ---------------------------------------------------------------

LONG_DE = "Phong-Beleuchtungsmodell mit mehreren Lichtquellen"
STATEMENT = Statement(text="Berechnen Sie die Farbe.", answer_format="drei Zahlen")


def _panel(title: str, ref: str, width: int = 80) -> list[str]:
    con = Console(width=width, record=True, highlight=False, soft_wrap=False)
    render.statement(con, title, ref, STATEMENT)
    return con.export_text().splitlines()


@pytest.mark.parametrize(
    "ref", ["phong@2049209672270804912", "phong@20492096722708049123", "blatt.toml#aufgabe-1"]
)
def test_a_long_title_is_shortened_and_the_reference_kept(ref):
    lines = _panel(LONG_DE, ref)
    top = lines[0]
    # the whole reference, followed only by the border: never a cut reference
    assert re.search(re.escape(ref) + r" ─*╮$", top), top
    if cell_len(LONG_DE) + 2 + len(ref) > 80 - 6:
        assert "…" in top
        shown = top.split("…")[0].lstrip("╭─ ")
        assert LONG_DE.startswith(shown)
    assert all(cell_len(line) <= 80 for line in lines)


def test_a_title_that_fits_is_not_shortened():
    top = _panel("Mip-Map-Stufen", "slides#mipmap")[0]
    assert "Mip-Map-Stufen  slides#mipmap" in top and "…" not in top


def test_a_reference_wider_than_the_title_line_gets_its_own_line():
    ref = "uebungen/woche-12/" + "x" * 70 + ".toml#aufgabe"  # 95 characters
    lines = _panel(LONG_DE, ref)
    assert lines[0] == ref  # whole, on one line of its own (the terminal wraps it)
    assert lines[1].startswith("╭") and LONG_DE in lines[1]  # the title fits beside no ref
    assert all(cell_len(line) <= 80 for line in lines[1:])


def test_shorten_counts_cells_and_prefers_whole_words():
    assert render.shorten(LONG_DE, 80) == LONG_DE
    assert render.shorten(LONG_DE, 40) == "Phong-Beleuchtungsmodell mit mehreren…"
    assert render.shorten("Abcdefghijklmnopqrstuvwxyz", 10) == "Abcdefghi…"
    wide = render.shorten("漢字漢字漢字漢字", 7)  # two cells per character
    assert wide == "漢字漢…" and cell_len(wide) == 7


# -- cgtutor list at 80 columns ---------------------------------------------------------------


@pytest.mark.parametrize("lang", ["de", "en"])
def test_list_in_one_language_fits_80_columns(run, monkeypatch, lang):
    from cgtutor.kinds import get_kind, kind_names

    monkeypatch.setenv("COLUMNS", "80")
    res = run("list", "--lang", lang)
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert all(cell_len(line) <= 80 for line in lines), [ln for ln in lines if cell_len(ln) > 80]
    flat = " ".join(res.stdout.split())  # continuation lines joined: words were not broken
    other = "en" if lang == "de" else "de"
    for name in kind_names():
        k = get_kind(name)
        assert any(line.startswith(f"  {name}  ") for line in lines), name
        assert k.title(lang) in flat, name
        if k.title(other) != k.title(lang):
            assert k.title(other) not in flat, name
    assert "slides#mipmap" in res.stdout and "(mipmap)" in res.stdout
    assert ("Kinds" in res.stdout) == (lang == "en")


def test_entry_lines_wrap_between_words():
    rows = [("texture-mapping", "Ein sehr langer Titel " * 6 + "(texture-mapping)")]
    lines = render.entry_lines(rows, 60)
    assert lines[0].startswith("  texture-mapping  Ein sehr")
    assert all(cell_len(line) <= 60 for line in lines)
    assert " ".join(" ".join(lines).split()) == "texture-mapping " + " ".join(rows[0][1].split())
    assert lines[-1].strip().endswith("(texture-mapping)")
