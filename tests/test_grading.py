"""Batch grading (issue 4): every kind of row, counts, atomic output, determinism, jobs, CLI."""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import stat
import subprocess
import sys
import time
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as hs

from cgtutor.answers import parse_answer
from cgtutor.cli import cli
from cgtutor.errors import InputFileError
from cgtutor.fsutil import atomic_write
from cgtutor.grading.engine import grade_file
from cgtutor.grading.fast import fast_scalars, fast_values
from cgtutor.grading.grader import Grader
from cgtutor.grading.reader import KEEP_CHARS, MAX_FIELD, GradeOptions
from cgtutor.grading.report import ROW_COLUMNS, CsvRows
from cgtutor.grading.results import fmt_score
from cgtutor.kinds import get_kind, kind_names
from cgtutor.kinds.base import Verdict
from cgtutor.records import replace
from cgtutor.sheets.refs import shipped_sheet
from cgtutor.sheets.sheet import Sheet, dump_sheet, generate, load_sheet, stable_seed
from cgtutor.sheets.variants import UnknownExerciseError, UnknownStudentError, resolve_variant

ROOT = Path(__file__).resolve().parent.parent
SLIDES = ROOT / "exercises" / "slides.toml"

# The slides' mip-map (docs/conventions.md §6, test_kind_mipmap): level 1 = 158 133 / 113 108,
# level 2 = 128; e.g. (159+160+157+156)/4 = 158.
MIPMAP_OK = "158 133; 113 108; 128"


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def _mipmap_misconception() -> tuple[str, str]:
    ex = shipped_sheet("slides").get("mipmap")
    k = get_kind("mipmap")
    exp = k.expected(ex.params)
    mis = k.misconceptions(ex.params)[0]
    return exp.text_for(mis.values, "en"), mis.code


@pytest.fixture()
def sheet() -> Sheet:
    return load_sheet(SLIDES)


# -- resolve_variant -------------------------------------------------------------------------
def _roster_sheet(tmp_path: Path) -> Path:
    shared = generate("mesh-count", 5, ex_id="mesh")
    own = replace(generate("mipmap", 1, ex_id="mip"), seed=None)
    s = Sheet(title="t", lang="en", exercises=[shared, own], seed=99,
              meta={"per_student": True, "students": ["anna", "ben"]})  # fmt: skip
    p = tmp_path / "roster.toml"
    p.write_text(dump_sheet(s), encoding="utf-8")
    return p


def test_resolve_variant_rules(tmp_path: Path) -> None:
    sheet = load_sheet(_roster_sheet(tmp_path))
    # rule 2: derived from stable_seed(sheet seed, student, exercise id)
    a = resolve_variant(sheet, "anna", "mip")
    expect = generate("mipmap", stable_seed(99, "anna", "mip"), ex_id="mip")
    assert a.params == expect.params and a.student == "anna"
    assert resolve_variant(sheet, "ben", "mip").params != a.params
    # an exercise with its own seed is shared by everyone
    assert (
        resolve_variant(sheet, "anna", "mesh").params == resolve_variant(sheet, "x", "mesh").params
    )
    with pytest.raises(UnknownStudentError):
        resolve_variant(sheet, "zoe", "mip")  # not on the roster
    with pytest.raises(UnknownExerciseError):
        resolve_variant(sheet, "anna", "nope")
    # rule 1: an explicit per-student entry wins
    mine = replace(generate("mipmap", 7, ex_id="mip"), student="anna")
    sheet2 = replace(sheet, exercises=[mine, *sheet.exercises])
    assert resolve_variant(sheet2, "anna", "mip") is mine
    # rule 4: only other students' entries → unknown student
    sheet3 = Sheet(title="t", lang="en", exercises=[mine])
    with pytest.raises(UnknownStudentError):
        resolve_variant(sheet3, "ben", "mip")


# -- the fast path gives the same values and verdicts as the full parser ----------------------
_num = hs.builds(
    lambda sign, a, b: f"{sign}{a}" + (f".{b}" if b is not None else ""),
    hs.sampled_from(["", "-", "+"]),
    hs.integers(0, 10**6).map(str) | hs.sampled_from(["0", "007", "1"]),
    hs.none() | hs.integers(0, 10**5).map(str),
)
_sep = hs.sampled_from([" ", "  ", ", ", ",", "; ", ";", "\n", " ; ", "\t", ",  ", " , "])


@settings(deadline=None, max_examples=300)
@given(hs.lists(_num, min_size=1, max_size=6), hs.data(), hs.booleans())
def test_fast_values_match_parse_answer(nums: list[str], data: hs.DataObject, comma: bool) -> None:
    if comma:
        nums = [n.replace(".", ",") for n in nums]
    seps = [data.draw(_sep) for _ in nums[1:]]
    text = nums[0] + "".join(s + n for s, n in zip(seps, nums[1:]))
    for n in {len(nums), len(nums) + 1}:
        fast = fast_values(text, n)
        if fast is None:
            continue
        full = parse_answer(text, expected_count=n)
        assert [s.exact for s in full.values] == [Fraction(N, 10**k) for N, k, _ in fast]


@settings(deadline=None, max_examples=120)
@given(
    hs.sampled_from(
        ["diffuse", "specular", "phong", "mipmap", "mesh-count", "shading-count", "texcoord"]
    ),  # fmt: skip
    hs.integers(0, 50),
    hs.data(),
)
def test_fast_path_verdicts_equal_kind_check(
    kind_name: str, seed: int, data: hs.DataObject
) -> None:
    ex = generate(kind_name, seed)
    k = get_kind(kind_name)
    exp = k.expected(ex.params)
    wrong = k.misconceptions(ex.params)
    # candidates: the key, each misconception, and perturbed keys (near the tolerance edge)
    base = [exp.values, *(m.values for m in wrong)]
    vals = list(data.draw(hs.sampled_from(base)))
    band = exp.tolerance.band(Fraction(vals[0]))
    for i in data.draw(hs.lists(hs.integers(0, len(vals) - 1), max_size=2)):
        step = data.draw(hs.sampled_from([Fraction(0), band, -band, band * 2, Fraction(1, 1000)]))
        vals[i] = Fraction(vals[i]) + step
    places = data.draw(hs.sampled_from([0, 1, 2, 3, 4, 6]))
    text = data.draw(hs.sampled_from(["; ", ", ", " "])).join(
        f"{float(v):.{places}f}" for v in vals
    )
    if data.draw(hs.booleans()):
        text = text.replace(".", ",") if "; " in text or " " in text else text
    g = Grader(Sheet(title="t", lang="en", exercises=[ex]), lang="en")
    got = g.grade("s", ex.id, text)
    ref = k.check(ex.params, text, "en", exp=exp, wrong=wrong)
    assert got[1:4] == (str(ref.verdict), fmt_score(ref.score), ref.code or "")
    assert got[4] == ref.feedback
    # a second, fresh grader that has seen other outcomes first decides the same way
    g2 = Grader(Sheet(title="t", lang="en", exercises=[ex]), lang="en")
    g2.grade("s", ex.id, exp.canonical("en"))
    assert g2.grade("s", ex.id, text) == got


def test_fast_path_is_taken() -> None:
    g = Grader(shipped_sheet("slides"), lang="en")
    for text in (
        MIPMAP_OK,
        "158 133; 113 108; 127",
        "158 133; 113 108; 126",
        " 158 133 113 108 128",
    ):
        g.grade("s", "mipmap", text)
    # the fast reader takes every one of them; a right answer is answered from the cache of
    # the kind's own first "correct" result, everything else the shared credit model decides
    # with the grader's matches (mipmap grades answers of every level with it alone)
    assert g.stats["fast"] == 4 and g.stats["full"] == 0 and g.stats["cached"] == 0
    g.grade("s", "mipmap", "158 133; 113 108; 1,5/2")  # not read fast: the grammar decides
    assert g.stats["full"] == 1


_value = hs.one_of(
    _num,
    hs.builds(lambda s, p, q: f"{s}{p}/{q}", hs.sampled_from(["", "-", "+"]),
              hs.integers(0, 10**6), hs.integers(0, 50)),
    hs.builds(lambda s, a, b, c: f"{s}{a}√{b}{c}", hs.sampled_from(["", "-"]),
              hs.sampled_from(["", "2", "07", "13"]), hs.integers(0, 200),
              hs.sampled_from(["", "/2", "/7", "/0", "/30"])),
)  # fmt: skip


@settings(deadline=None, max_examples=300)
@given(hs.lists(_value, min_size=1, max_size=6), hs.data(), hs.booleans(),
       hs.sampled_from([None, "de", "en"]))  # fmt: skip
def test_fast_scalars_match_parse_answer(
    vals: list[str], data: hs.DataObject, comma: bool, lang: str | None
) -> None:
    """Decimals, fractions and roots read fast are exactly the grammar's scalars (and a text
    the grammar refuses is never read fast)."""
    if comma:
        vals = [v.replace(".", ",") for v in vals]
    seps = [data.draw(_sep) for _ in vals[1:]]
    text = vals[0] + "".join(s + v for s, v in zip(seps, vals[1:]))
    for n in {len(vals), len(vals) + 1}:
        fast = fast_scalars(text, n, lang)
        if fast is None:
            continue
        full = parse_answer(text, expected_count=n, lang=lang)
        assert [(s.value, s.exact) for s in full.values] == [
            (sc.value, sc.exact) for _, _, sc in fast
        ]
        assert all(N is None or Fraction(N, D) == sc.exact for N, D, sc in fast)


@settings(deadline=None, max_examples=300)
@given(hs.lists(_value, min_size=1, max_size=30), hs.data(), hs.booleans())
def test_counted_patterns_cut_as_the_general_one(
    vals: list[str], data: hs.DataObject, comma: bool
) -> None:
    """The pattern written out for n values accepts exactly the texts of n values the general
    pattern accepts, and its groups are the tokens the general scan finds."""
    from cgtutor.grading import fast

    if comma:
        vals = [v.replace(".", ",") for v in vals]
    seps = [data.draw(_sep) for _ in vals[1:]]
    text = vals[0] + "".join(s + v for s, v in zip(seps, vals[1:]))
    tight = fast._TIGHT_COMMA.search(text) is not None
    full = fast._VFULL_COMMA if tight else fast._VFULL_DOT
    tok = fast._VTOK_COMMA if tight else fast._VTOK_DOT
    general = tok.findall(text) if full.match(text) else None
    for n in {len(vals) - 1, len(vals), len(vals) + 1} - {0}:
        m = fast._values_pattern(n, tight).match(text)
        want = general if general is not None and len(general) == n else None
        assert (None if m is None else list(m.groups())) == want


def test_fast_scalars_of_more_values_than_counted() -> None:
    """Beyond the counted patterns, the general pattern reads the same values."""
    from cgtutor.grading import fast

    n = fast._COUNTED + 6
    text = "; ".join(f"{i},25" if i % 3 else f"{i}/7" for i in range(n))
    got = fast_scalars(text, n, "de")
    assert got is not None
    assert [sc.exact for _, _, sc in got] == [
        s.exact for s in parse_answer(text, expected_count=n, lang="de").values
    ]
    assert fast_scalars(text, n - 1, "de") is None and fast_scalars(text, n + 1, "de") is None


def test_fast_scalars_examples() -> None:
    # roots and fractions of whole numbers; the grammar's refusals stay the grammar's
    got = fast_scalars("√2/2; 3/4; 2√3", 3, "de")
    assert got is not None
    assert [sc.exact for _, _, sc in got] == [None, Fraction(3, 4), None]
    assert got[0][2].value == parse_answer("√2/2").values[0].value
    assert fast_scalars("1/0", 1) is None and fast_scalars("√2/0", 1) is None
    assert fast_scalars("1 / 2", 1) is None  # spaces around a slash: the grammar decides
    assert fast_scalars("1,5/2", 1) is None and fast_scalars("1/2/3", 1) is None
    assert fast_scalars("√4", 1) is not None and fast_scalars("√4", 1)[0][2].exact == 2


def test_fast_scalars_keep_a_bounded_number_of_values() -> None:
    """The values read are kept by their text (read again, the same scalars, places and
    refusals), and no more than TOKEN_CACHE of them."""
    from cgtutor.grading import fast

    first = fast_scalars("0,500; 3/4; 2√3", 3, "de")
    again = fast_scalars("0,500; 3/4; 2√3", 3, "de")
    assert first == again and first is not None and first[0][2].places == 3
    assert fast_scalars("1/0", 1) is None and fast_scalars("1/0", 1) is None
    for i in range(fast.TOKEN_CACHE + 50):
        assert fast_scalars(f"{i}/7", 1) is not None
    assert len(fast._tokens) <= fast.TOKEN_CACHE
    assert fast_scalars("12/7", 1) == [(12, 7, parse_answer("12/7").values[0])]


# -- a file with every kind of row ------------------------------------------------------------
def _every_row_file(path: Path) -> tuple[int, dict[str, int]]:
    mis_text, _ = _mipmap_misconception()
    lines = [
        "student;exercise;answer",
        f"anna;mipmap;{MIPMAP_OK}",  # 5 fields: unquoted ';' → malformed
        f'anna;mipmap;"{MIPMAP_OK}"',  # correct
        'ben;mipmap;"158 133; 113 108; 100"',  # partial (4 of 5)
        f'carl;mipmap;"{mis_text}"',  # a misconception
        # x = (3, 3) in a=(1,1), b=(5,2), c=(2,5) with uv (0,0), (1,0), (½,1): weights 1/5,
        # 2/5, 2/5 → (u, v) = (2/5 + 1/5, 2/5) = (3/5, 2/5); decimal commas
        'dora;texturkoordinaten;"0,60; 0,40"',
        "eva;mipmap;sqrt(",  # unparseable
        "fritz;nope;1",  # unknown exercise
        "gina;mipmap",  # too few fields
        "",  # blank line
        "  ;  ; ",  # blank record
        'hans;mipmap;"158 133\n113 108\n128"',  # quoted newlines: one record, 3 lines
        "ida;mipmap;\x00\x01\x02",  # binary junk (valid UTF-8 control characters)
        "jan;mipmap;" + "9" * (MAX_FIELD + 5),  # over-long field
    ]
    raw = ("\ufeff" + "\n".join(lines) + "\n").encode("utf-8")
    raw += b"kai;mipmap;\xff\xfe junk\n"  # bytes that are not UTF-8
    raw += b'lena;mipmap;"128"\n'  # wrong count
    path.write_bytes(raw)
    expect = {"graded": 6, "unparseable": 2, "unknown-exercise": 1, "unknown-student": 0,
              "malformed-row": 4, "blank": 2}  # fmt: skip
    return 15, expect


def test_every_kind_of_row(tmp_path: Path, sheet: Sheet) -> None:
    src = tmp_path / "answers.csv"
    n_records, expect = _every_row_file(src)
    out = tmp_path / "report.csv"
    summary = grade_file(src, sheet, out, GradeOptions(lang="en"))
    rows = _rows(out)
    assert len(rows) == n_records == summary.records
    assert summary.status == expect
    assert sum(summary.status.values()) == summary.records
    assert summary.lines == 18  # header + 14 + 2 extra lines of the quoted newlines + 2 bytes rows
    assert summary.delimiter == ";" and summary.encoding == "utf-8-sig"
    by_student = {r["student"]: r for r in rows if r["student"]}
    assert by_student["anna"]["status"] == "graded" and by_student["anna"]["verdict"] == "correct"
    assert [r["line"] for r in rows][:3] == ["2", "3", "4"]
    assert rows[0]["status"] == "malformed-row" and "5 fields" in rows[0]["feedback"]
    assert by_student["ben"]["verdict"] == "partial" and by_student["ben"]["score"] == "0.8"
    _, code = _mipmap_misconception()
    assert by_student["carl"]["misconception"] == code
    assert by_student["dora"]["verdict"] == "correct"
    assert by_student["eva"]["status"] == "unparseable"
    assert by_student["fritz"]["status"] == "unknown-exercise"
    assert by_student["gina"]["status"] == "malformed-row"
    assert by_student["hans"]["verdict"] == "correct" and by_student["hans"]["line"] == "12"
    assert by_student["hans"]["answer"] == "158 133\n113 108\n128"  # verbatim
    assert by_student["ida"]["status"] == "unparseable"
    jan = by_student["jan"]
    assert jan["status"] == "malformed-row" and "longer than 100,000" in jan["feedback"]
    assert jan["answer"].startswith("9" * KEEP_CHARS) and "truncated" in jan["answer"]
    assert len(jan["answer"]) < KEEP_CHARS + 100
    assert by_student["kai"]["status"] == "malformed-row"
    assert by_student["kai"]["feedback"] == "malformed row: not UTF-8"
    assert by_student["lena"]["misconception"] == "wrong-count"
    assert [r["status"] for r in rows].count("blank") == 2
    # totals: students in order of first appearance; items in sheet order
    students = _rows(Path(str(out) + ".students.csv"))
    assert students[0]["student"] == "anna" and students[0]["score"] == "1"
    # anna's malformed row (5 fields) counts among her rows, 0 toward her score (issue 16)
    assert (students[0]["rows"], students[0]["malformed"]) == ("2", "1")
    # the malformed rows of ids seen nowhere else (gina, kai, jan) are in the summary only
    assert {s["student"] for s in students} == {"anna", "ben", "carl", "dora", "eva", "fritz",
                                                "hans", "ida", "lena"}  # fmt: skip
    items = {r["exercise"]: r for r in _rows(Path(str(out) + ".items.csv"))}
    assert list(items) == ["diffus", "schattierung", "rechteck", "texturkoordinaten", "mipmap"]
    mip = items["mipmap"]
    # mipmap rows graded: anna, ben, carl, hans, lena (+ unparseable eva, ida)
    assert (mip["n"], mip["graded"], mip["correct"], mip["unparseable"]) == ("7", "5", "2", "2")
    # scores 1 (anna), 1 (hans), 0.8 (ben: level 1 right, level 2 wrong), 0 (carl: the GPU's
    # rounding changes both levels, docs/credit.md), 0 (lena: wrong count); the mean counts the
    # unparseable answers as 0: 2.8/7 = 0.4; mean_graded leaves them out: 2.8/5 = 0.56
    assert (mip["mean_score"], mip["mean_graded"]) == ("0.4", "0.56")
    assert f"{code}=1" in mip["misconceptions"]


def test_cp1252_file(tmp_path: Path, sheet: Sheet) -> None:
    src = tmp_path / "excel.csv"
    text = 'student;exercise;answer\r\nMüller;texturkoordinaten;"0,6; 0,4"\r\nJürgen;mipmap;x\r\n'
    src.write_bytes(text.encode("cp1252"))
    s = grade_file(src, sheet, tmp_path / "r.csv")
    rows = _rows(tmp_path / "r.csv")
    assert s.encoding == "cp1252" and any("Windows-1252" in n for n in s.notices)
    assert rows[0]["student"] == "Müller" and rows[0]["verdict"] == "correct"
    assert rows[1]["student"] == "Jürgen" and rows[1]["status"] == "unparseable"


def test_tsv_and_jsonl(tmp_path: Path, sheet: Sheet) -> None:
    tsv = tmp_path / "a.tsv"
    tsv.write_text(f"Student\tExercise\tAnswer\nanna\tmipmap\t{MIPMAP_OK}\n", encoding="utf-8")
    assert grade_file(tsv, sheet, tmp_path / "t.csv").status["graded"] == 1
    jl = tmp_path / "a.jsonl"
    jl.write_text(
        json.dumps({"student": "anna", "exercise": "mipmap", "answer": MIPMAP_OK}) + "\n"
        + '{"student": "ben", "exercise": "schattierung", "answer": 1}\n'
        + "\n" + "not json\n" + "[1]\n" + '{"student": "x"}\n',
        encoding="utf-8",
    )  # fmt: skip
    s = grade_file(jl, sheet, tmp_path / "j.json", GradeOptions(format="json"))
    doc = json.loads((tmp_path / "j.json").read_text(encoding="utf-8"))
    assert [r["status"] for r in doc["rows"]] == [
        "graded",
        "graded",
        "blank",
        "malformed-row",
        "malformed-row",
        "malformed-row",
    ]
    assert doc["rows"][1]["answer"] == "1" and doc["rows"][1]["verdict"] == "incorrect"
    assert doc["summary"]["records"] == 6 == s.records
    assert doc["students"][0]["student"] == "anna" and doc["items"][-1]["exercise"] == "mipmap"


def test_header_errors(tmp_path: Path, sheet: Sheet) -> None:
    p = tmp_path / "a.csv"
    p.write_text("name,task,value\n1,2,3\n", encoding="utf-8")
    with pytest.raises(InputFileError, match="no column 'student'"):
        grade_file(p, sheet, tmp_path / "r.csv")
    assert not (tmp_path / "r.csv").exists()
    s = grade_file(p, sheet, tmp_path / "r.csv",
                   GradeOptions(columns=("name", "task", "value")))  # fmt: skip
    assert s.status["unknown-exercise"] == 1
    (tmp_path / "e.csv").write_bytes(b"")
    with pytest.raises(InputFileError, match="empty"):
        grade_file(tmp_path / "e.csv", sheet, tmp_path / "r2.csv")


# -- atomic output, determinism, jobs -------------------------------------------------------
def _big_file(path: Path, n: int) -> None:
    with open(path, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student", "exercise", "answer"])
        for i in range(n):
            ans = [MIPMAP_OK, f"158 133; 113 108; {i % 300}", "x", "0,5; 0,25"][i % 4]
            ex = ["mipmap", "mipmap", "diffus", "texturkoordinaten"][i % 4]
            w.writerow([f"s{i % 97}", ex, ans])


def test_failure_mid_write_keeps_old_report(tmp_path: Path, sheet: Sheet,
                                            monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    src = tmp_path / "a.csv"
    _big_file(src, 3000)
    out = tmp_path / "report.csv"
    out.write_text("old report\n", encoding="utf-8")
    calls = {"n": 0}
    real = CsvRows.__init__

    def flaky_init(self: CsvRows, f: io.TextIOBase, *args: object, **kw: object) -> None:
        real(self, f, *args, **kw)  # type: ignore[arg-type]
        inner = self.unchecked

        def writerow(row: tuple[object, ...]) -> None:
            calls["n"] += 1
            if calls["n"] > 1000:
                raise OSError("disk full (simulated)")
            inner(row)

        self.unchecked = writerow  # the engine writes through it

    monkeypatch.setattr(CsvRows, "__init__", flaky_init)
    with pytest.raises(OSError, match="simulated"):
        grade_file(src, sheet, out)
    assert out.read_text(encoding="utf-8") == "old report\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "report.csv"]


# The permissions open() gives a new file: 0666 less the umask (written out, not computed).
_OPEN_MODE = {0o022: 0o644, 0o002: 0o664, 0o077: 0o600}


@pytest.mark.parametrize("umask", sorted(_OPEN_MODE), ids=lambda u: f"umask{u:03o}")
@pytest.mark.parametrize("tmpfile", [True, False], ids=["O_TMPFILE", "named-temp"])
def test_report_and_atomic_write_get_open_permissions(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, umask: int, tmpfile: bool
) -> None:
    """A report written by ``grade`` (its side files too) and a file written by atomic_write
    get the permissions of a plain open(), whether the temporary file is an unnamed O_TMPFILE
    or (without it) a named one: never mkstemp's private 0600."""
    if not tmpfile:
        monkeypatch.delattr(os, "O_TMPFILE", raising=False)
    src = tmp_path / "a.csv"
    src.write_text(f'student,exercise,answer\nanna,mipmap,"{MIPMAP_OK}"\n', encoding="utf-8")
    out = tmp_path / "out"
    out.mkdir()
    old = os.umask(umask)
    try:
        for name in ("r.csv", "r.json"):
            res = CliRunner().invoke(cli, ["grade", str(src), "--sheet", str(SLIDES), "--out",
                                           str(out / name), "--no-summary"])  # fmt: skip
            assert res.exit_code == 0, res.output
        atomic_write(out / "text.txt", "x")
        atomic_write(out / "new" / "bytes.bin", b"x")  # a new folder too
    finally:
        os.umask(old)
    files = sorted(p for p in out.rglob("*") if p.is_file())
    assert [p.relative_to(out).as_posix() for p in files] == [
        "new/bytes.bin", "r.csv", "r.csv.items.csv", "r.csv.students.csv", "r.json", "text.txt",
    ]  # fmt: skip
    assert {p.name: oct(stat.S_IMODE(p.stat().st_mode)) for p in files} == {
        p.name: oct(_OPEN_MODE[umask]) for p in files
    }


def test_deterministic_and_jobs(tmp_path: Path, sheet: Sheet) -> None:
    src = tmp_path / "a.csv"
    _big_file(src, 12_000)  # more than two work units of CHUNK_ROWS
    outs = []
    for name, jobs in (("a", 1), ("b", 1), ("c", 2)):
        out = tmp_path / f"{name}.csv"
        grade_file(src, sheet, out, GradeOptions(jobs=jobs))
        outs.append([out.read_bytes(), Path(f"{out}.students.csv").read_bytes(),
                     Path(f"{out}.items.csv").read_bytes()])  # fmt: skip
    assert outs[0] == outs[1] == outs[2]
    j1 = tmp_path / "j1.json"
    j2 = tmp_path / "j2.json"
    grade_file(src, sheet, j1, GradeOptions(format="json"))
    grade_file(src, sheet, j2, GradeOptions(format="json", jobs=2))
    assert j1.read_bytes() == j2.read_bytes()
    assert len(json.loads(j1.read_text(encoding="utf-8"))["rows"]) == 12_000


def test_per_student_sheet_grading(tmp_path: Path) -> None:
    sp = _roster_sheet(tmp_path)
    sheet = load_sheet(sp)
    k = get_kind("mipmap")
    ok = k.expected(resolve_variant(sheet, "anna", "mip").params).canonical("en")
    src = tmp_path / "a.csv"
    src.write_text(f"student,exercise,answer\nanna,mip,\"{ok}\"\nben,mip,\"{ok}\"\n"
                   f"zoe,mip,1\n", encoding="utf-8")  # fmt: skip
    s = grade_file(src, sheet, tmp_path / "r.csv")
    rows = _rows(tmp_path / "r.csv")
    # ben has another variant and copies anna's key: her level 1 is no slip of ben's (another
    # variant's value), so her level 2, computed from it, earns no follow-through (issue 21)
    assert [r["verdict"] for r in rows[:2]] == ["correct", "incorrect"]
    assert rows[1]["score"] == "0"
    assert rows[2]["status"] == "unknown-student" and s.status["unknown-student"] == 1


# -- CLI --------------------------------------------------------------------------------------
@pytest.mark.usefixtures("english")
def test_cli_exit_codes_and_messages(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "a.csv"
    src.write_text(f'student,exercise,answer\nanna,mipmap,"{MIPMAP_OK}"\nben,mipmap,zzz\n',
                   encoding="utf-8")  # fmt: skip
    r = CliRunner()
    out = tmp_path / "r.csv"
    res = r.invoke(cli, ["grade", str(src), "--sheet", str(SLIDES), "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "graded" in res.output and out.exists()
    # exists without --force → usage error (exit 2 through cgtutor.cli.main)
    from cgtutor.cli import main

    def run(args: list[str]) -> tuple[int, str]:
        capsys.readouterr()
        try:
            main(args)
        except SystemExit as e:
            code = int(e.code or 0)
        else:
            code = 0
        got = capsys.readouterr()
        return code, got.out + got.err

    code, msg = run(["grade", str(src), "--sheet", str(SLIDES), "--out", str(out)])
    assert code == 2 and "exists; use --force" in msg
    code, msg = run(["grade", str(src), "--sheet", str(SLIDES), "--out", str(out), "--force",
                     "--no-summary"])  # fmt: skip
    assert code == 0 and msg == ""
    code, msg = run(["grade", str(tmp_path / "missing.csv"), "--sheet", str(SLIDES)])
    assert code == 2 and "missing.csv: no such file" in msg
    bad_sheet = tmp_path / "bad.toml"
    bad_sheet.write_text("title = 1\n", encoding="utf-8")
    code, msg = run(["grade", str(src), "--sheet", str(bad_sheet)])
    assert code == 2 and "bad.toml" in msg
    (tmp_path / "h.csv").write_text("a,b\n", encoding="utf-8")
    code, msg = run(["grade", str(tmp_path / "h.csv"), "--sheet", str(SLIDES)])
    assert code == 2 and "line 1: the header has no column 'student'" in msg
    # without --out: rows on stdout
    res = r.invoke(cli, ["grade", str(src), "--sheet", str(SLIDES), "--no-summary",
                         "--lang", "en"])  # fmt: skip
    assert res.exit_code == 0
    assert res.output.splitlines()[0] == ",".join(ROW_COLUMNS)
    assert "Correct." in res.output


# -- a real process killed mid-run ------------------------------------------------------------
def test_sigkill_leaves_no_partial_report(tmp_path: Path) -> None:
    """Killed while the report is half written (its temporary file, named or unnamed, has
    bytes in it): no report and no temporary file is left, and the same run then completes."""
    src = tmp_path / "big.csv"
    rows = 100_000
    _big_file(src, rows)
    out = tmp_path / "report.csv"
    cmd = [sys.executable, "-m", "cgtutor", "grade", str(src), "--sheet", str(SLIDES),
           "--out", str(out), "--no-summary"]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(cmd, env=env, cwd=tmp_path)

    def report_bytes() -> int:
        """The bytes in the child's open files under tmp_path other than the input."""
        fds = Path(f"/proc/{proc.pid}/fd")
        n = 0
        for fd in list(fds.iterdir()) if fds.exists() else []:
            try:
                target = os.readlink(fd)
                if target.startswith(str(tmp_path)) and target != str(src):
                    n += os.stat(fd).st_size
            except OSError:
                pass  # closed meanwhile
        return n

    deadline = time.monotonic() + 60
    while report_bytes() == 0 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.002)
    assert proc.poll() is None, "the run ended before it could be killed"
    assert report_bytes() > 0, "no report was being written"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["big.csv"]  # no temp file either
    done = subprocess.run(cmd + ["--force"], env=env, cwd=tmp_path, capture_output=True,
                          timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    with open(out, encoding="utf-8", newline="") as f:
        assert sum(1 for _ in csv.reader(f)) == rows + 1


@settings(deadline=None, max_examples=80)
@given(
    hs.sampled_from(["diffuse", "phong", "mipmap", "lod", "bump", "shading-count", "lightmap"]),
    hs.integers(0, 30),
    hs.data(),
)
def test_fast_path_fractions_and_roots_equal_kind_check(
    kind_name: str, seed: int, data: hs.DataObject
) -> None:
    """Answers written with fractions and roots, right, a mistake's or wrong: the grader's
    verdict (read fast, matched with its bounds) is the kind's own check."""
    ex = generate(kind_name, seed)
    k = get_kind(kind_name)
    exp = k.expected(ex.params)
    wrong = k.misconceptions(ex.params)
    vals = list(data.draw(hs.sampled_from([exp.values, *(m.values for m in wrong)])))
    parts = []
    for v in vals:
        how = data.draw(hs.sampled_from(["frac", "root", "wrong", "same"]))
        q = Fraction(v).limit_denominator(1000)
        if how == "frac":
            parts.append(f"{q.numerator}/{q.denominator}")
        elif how == "root":
            parts.append(data.draw(hs.sampled_from(["√2/2", "2√3", "-√5/7", "√4"])))
        elif how == "wrong":
            parts.append(f"{data.draw(hs.integers(-50, 500))}/{data.draw(hs.integers(1, 40))}")
        else:
            parts.append(f"{float(v):.6f}")
    text = "; ".join(parts)
    g = Grader(Sheet(title="t", lang="de", exercises=[ex]), lang="de")
    got = g.grade("s", ex.id, text)
    ref = k.check(ex.params, text, "de", exp=exp, wrong=wrong)
    assert got[1:] == (str(ref.verdict), fmt_score(ref.score), ref.code or "", ref.feedback)


@pytest.mark.parametrize("kind_name", ["diffuse", "specular", "phong", "texcoord"])
def test_a_right_answer_computes_no_mistakes(kind_name: str, monkeypatch: Any) -> None:
    """``check`` of a right answer needs the key only: the named mistakes (the costly part of
    these kinds' keys) are computed only for an answer that is not right."""
    ex = generate(kind_name, 11)
    k = get_kind(kind_name)
    right = k.expected(ex.params).canonical("de")
    monkeypatch.setattr(k, "_solved", {})  # nothing remembered from generating it

    def no_mistakes(params: Any) -> Any:
        raise AssertionError("the mistakes were computed for a right answer")

    monkeypatch.setattr(k, "compute", no_mistakes)
    assert k.check(ex.params, right, "de").verdict is Verdict.CORRECT
    monkeypatch.undo()
    wrong = k.check(ex.params, "0; " * (len(k.expected(ex.params).values) - 1) + "7", "de")
    assert wrong.verdict is not Verdict.CORRECT


_TOLS = hs.sampled_from(
    [("places", 0), ("places", 2), ("places", 6), ("absolute", Fraction(0)),
     ("absolute", Fraction(1, 20)), ("relative", Fraction(1, 100)), ("significant", 3)]
)  # fmt: skip


@settings(deadline=None, max_examples=400)
@given(
    _TOLS,
    hs.fractions(max_denominator=10**6).filter(lambda q: abs(q) < 10**9)
    | hs.sampled_from([Fraction(1, 10**12), Fraction(10**14, 3), Fraction(0)]),
    hs.booleans(),
    hs.integers(-3, 3),
    hs.sampled_from([Fraction(0), Fraction(1, 10**15), Fraction(-1, 10**15), Fraction(1, 7)]),
    hs.booleans(),
)
def test_float_interval_holds_every_accepted_value(
    tol_spec: tuple[str, Any], target: Fraction, as_float: bool, k: int, nudge: Fraction,
    root: bool,
) -> None:  # fmt: skip
    """The grader's quick pre-test (:func:`float_interval`) turns away no value that the
    exact bound accepts: values at the band's edges, just past them, irrational ones."""
    from cgtutor.answers import Scalar, Tolerance
    from cgtutor.grading.fast import accepts_value, bound, float_interval
    from cgtutor.kinds.base import Expected

    tol = getattr(Tolerance, tol_spec[0])(tol_spec[1])
    key: Any = float(target) if as_float else target
    exp = Expected(values=(key,), labels=("x",), tolerance=tol)
    band = tol.band(Fraction(key))
    q = Fraction(key) + band * k / 2 + nudge * band
    lo, hi = float_interval(key, exp)
    if root:  # an irrational answer: only its float is known
        v: Any = (None, None, Scalar(float(q) * (1 + 2.0**-50)))
    else:
        v = (q.numerator, q.denominator, Scalar(float(q), q))
    if accepts_value(bound(key, exp), v, exp):
        assert lo <= v[2].value <= hi


def _numeric_kinds() -> list[str]:
    out = []
    for name in sorted(kind_names()):
        k = get_kind(name)
        if k.fast_parse and k.expected(generate(name, 1).params).choices is None:
            out.append(name)
    return out


@settings(deadline=None, max_examples=250)
@given(hs.sampled_from(_numeric_kinds()), hs.integers(0, 40), hs.data())
def test_grader_equals_kind_check_on_diverse_answers(
    kind_name: str, seed: int, data: hs.DataObject
) -> None:
    """Answers of every shape a class writes (the key, a mistake's or a null answer's values
    with some parts changed, random decimals, fractions and roots, German and English), to
    every numeric kind: the batch grader, warmed by other answers first, decides exactly as
    the kind's own check, feedback included; also an answer the fast reader leaves to the
    grammar (an expression, a German point), which the grammar reads for the shared model."""
    ex = generate(kind_name, seed)
    k = get_kind(kind_name)
    exp = k.expected(ex.params)
    wrong = k.misconceptions(ex.params)
    nulls, _ = k.null_evidence(ex.params, exp)
    lang = data.draw(hs.sampled_from(["de", "en"]))
    n = len(exp.values)
    bases = [exp.values, *(m.values for m in wrong), *(z.values for z in nulls)]
    vals = list(data.draw(hs.sampled_from([b for b in bases if len(b) == n])))
    parts = []
    for v in vals:
        how = data.draw(
            hs.sampled_from(["same", "same", "dec", "frac", "root", "int", "near", "expr", "point"])
        )
        q = Fraction(v)
        if how == "same":
            t = f"{float(q):.{data.draw(hs.integers(0, 6))}f}"
        elif how == "dec":
            x = data.draw(hs.floats(-2, 2 * abs(float(q)) + 2))
            t = f"{x:.{data.draw(hs.integers(0, 4))}f}"
        elif how == "frac":
            t = f"{data.draw(hs.integers(-40, 400))}/{data.draw(hs.integers(1, 40))}"
        elif how == "root":
            t = data.draw(hs.sampled_from(["√2/2", "2√3", "-√5/7", "√4", "3√11"]))
        elif how == "int":
            t = str(data.draw(hs.integers(-20, 300)))
        elif how == "expr":  # left to the grammar: an expression
            t = data.draw(hs.sampled_from([f"({q.numerator})/{q.denominator}", f"2*{q}/2",
                                           "sqrt(2)/2", f"{q} + 0", "2^-1"]))  # fmt: skip
        elif how == "point":  # a decimal point in German, where another value has one
            parts.append(f"{float(q) + 1:.3f}")
            continue
        else:  # the value to more places, or cut off (truncated) instead of rounded
            t = str(float(q))[: data.draw(hs.integers(3, 8))]
        parts.append(t.replace(".", ",") if lang == "de" else t)
    text = ("; " if lang == "de" else data.draw(hs.sampled_from(["; ", ", ", " "]))).join(parts)
    g = Grader(Sheet(title="t", lang=lang, exercises=[ex]), lang=lang)
    for other in ("0; " * (n - 1) + "0", exp.canonical(lang), "7; " * (n - 1) + "7"):
        g.grade("s", ex.id, other)
    got = g.grade("s", ex.id, text)
    ref = k.check(ex.params, text, lang, exp=exp, wrong=wrong)
    assert got[1:] == (str(ref.verdict), fmt_score(ref.score), ref.code or "", ref.feedback)


@settings(deadline=None, max_examples=150)
@given(hs.sampled_from(_numeric_kinds()), hs.integers(0, 40), hs.data())
def test_candidates_find_what_testing_every_one_finds(
    kind_name: str, seed: int, data: hs.DataObject
) -> None:
    """The grader's index of null answers and mistakes (:class:`Candidates`, by bisection on
    their first value's interval) finds exactly the candidates, in their order, that testing
    every one with its bounds finds, for values at, near and beside theirs."""
    from cgtutor.grading.fast import accepts_value, fast_scalars
    from cgtutor.grading.grader import Candidates, _candidate

    ex = generate(kind_name, seed)
    k = get_kind(kind_name)
    exp = k.expected(ex.params)
    n = len(exp.values)
    nulls, _ = k.null_evidence(ex.params, exp)
    cands = [
        _candidate(m, exp) for m in (*nulls, *k.misconceptions(ex.params)) if len(m.values) == n
    ]
    if not cands:
        return
    base = data.draw(hs.sampled_from([c[0].values for c in cands]))
    band = exp.tolerance.band(Fraction(base[0]))
    first = Fraction(base[0]) + data.draw(hs.sampled_from([0, 1, -1, 2])) * band
    text = "; ".join(f"{float(v):.9f}" for v in (first, *base[1:]))
    vals = fast_scalars(text, n, "en")
    assert vals is not None
    want = [m for m, bs, _, _ in cands if all(accepts_value(b, v, exp) for b, v in zip(bs, vals))]
    assert Candidates(cands).hits(vals, exp) == want


@pytest.mark.parametrize("kind_name", _numeric_kinds())
def test_answers_left_to_the_grammar_are_graded_as_check_grades_them(kind_name: str) -> None:
    """What the fast reader leaves to the grammar (refusals, expressions, German points,
    another count of values) gets the kind's own verdict and wording, in both languages."""
    ex = generate(kind_name, 3)
    k = get_kind(kind_name)
    exp = k.expected(ex.params)
    n = len(exp.values)
    texts = ["1.000; 2", "54.500", "1,5,2", "abc", "1/0", "nan", "1e309", "2^-1",
             "; ".join(["1.250"] * n), "; ".join(["0.5*2"] * n), "; ".join(["1"] * (n + 1)),
             "(" * 300 + "1" + ")" * 300]  # fmt: skip
    for lang in ("de", "en"):
        g = Grader(Sheet(title="t", lang=lang, exercises=[ex]), lang=lang)
        g.grade("s", ex.id, exp.canonical(lang))
        for text in texts:
            ref = k.check(ex.params, text, lang, exp=exp, wrong=k.misconceptions(ex.params))
            want = (str(ref.verdict), fmt_score(ref.score), ref.code or "", ref.feedback)
            assert g.grade("s", ex.id, text)[1:] == want, (lang, text)
