"""Issue 16, "Nothing lost, nothing injected": hostile answers files and hostile conditions for
``cgtutor grade`` (and the file set of ``cgtutor sheet``).

One row or one file never stops the run and no row is lost (undecodable and unencodable
records, a quoted field with ten million newlines, line ends at the line limit, totals that
count every record); reports are replaced as a unit and never overwritten by surprise (a
failure or a kill before the commit leaves the old set, the existence check is atomic, Ctrl-C
is clean); CSV reports escape formulas; memory and inputs are bounded; operating-system errors
are one line.

The fault-injection tests run ``cgtutor grade`` in a child process (:data:`FAULT_RUNNER`)
that patches the file layer before running the real command line: ``enospc:N`` makes the
report files' writes fail with ENOSPC after N bytes (``cgtutor.fsutil._RawOut.write``), and
``fsync:K``, ``link:K``, ``replace:K`` make the K-th call of that ``os`` function fail. cgtutor
itself has no test hook. A SIGKILL at a random time covers everything else.
"""

from __future__ import annotations

import csv
import errno
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from cgtutor import fsutil
from cgtutor.errors import InputFileError
from cgtutor.fsutil import FileSet, OutputError, OutputExistsError
from cgtutor.grading import grader as grader_mod
from cgtutor.grading import reader as reader_mod
from cgtutor.grading.engine import grade_file
from cgtutor.grading.grader import ANSWER_CACHE_BYTES, Grader
from cgtutor.grading.reader import MAX_LINE, GradeOptions, _csv_state
from cgtutor.grading.report import csv_cell
from cgtutor.kinds import get_kind
from cgtutor.sheets.refs import shipped_sheet
from cgtutor.sheets.sheet import Sheet, dump_sheet, generate, load_sheet

ROOT = Path(__file__).resolve().parents[1]
SLIDES = ROOT / "exercises" / "slides.toml"
MIPMAP_OK = "158 133; 113 108; 128"
ENV = {**os.environ, "PYTHONPATH": str(ROOT), "CGTUTOR_LANG": "en"}  # English messages stated
FULL = os.environ.get("CGTUTOR_TEST_DEPTH") == "full"


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def _files(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def _one_line_error(res: object, *names: str) -> None:
    """Exit status 2 and one line on stderr, ``Error: …`` naming ``names``, no traceback."""
    assert res.exit_code == 2, res.output  # type: ignore[attr-defined]
    err = res.stderr  # type: ignore[attr-defined]
    assert err.count("\n") == 1 and err.startswith("Error: "), err
    assert "Traceback" not in res.output  # type: ignore[attr-defined]
    for n in names:
        assert n in err, (n, err)


# ---------------------------------------------------------------------------------------------
# one row or one file stops everything, or a row is lost
# ---------------------------------------------------------------------------------------------
def test_jsonl_lone_surrogate_escape_is_one_malformed_row(tmp_path: Path, run) -> None:
    """A JSON ``\\ud800`` escape is valid JSON, not text: that record is one malformed-row,
    the rest is graded, and no report format fails on it (it was exit 3, no report)."""
    src = tmp_path / "a.jsonl"
    src.write_text(
        '{"student": "a", "exercise": "mipmap", "answer": "\\ud800"}\n'
        f'{{"student": "b", "exercise": "mipmap", "answer": "{MIPMAP_OK}"}}\n'
        '{"student": "c\\udc80", "exercise": "mipmap", "answer": "1"}\n',
        encoding="ascii",
    )
    for name in ("r.csv", "r.json"):
        res = run("grade", str(src), "--sheet", str(SLIDES), "-o", str(tmp_path / name),
                  "--no-summary", "--lang", "en")  # fmt: skip
        assert res.exit_code == 0, res.output
    rows = _rows(tmp_path / "r.csv")
    assert [(r["line"], r["status"]) for r in rows] == [
        ("1", "malformed-row"), ("2", "graded"), ("3", "malformed-row"),
    ]  # fmt: skip
    assert rows[0]["answer"] == "\\ud800"  # written backslash-escaped
    assert "'answer' field holds a lone surrogate (a \\ud800 escape)" in rows[0]["feedback"]
    assert "'student' field holds a lone surrogate" in rows[2]["feedback"]
    assert rows[1]["verdict"] == "correct"
    doc = json.loads((tmp_path / "r.json").read_text("utf-8"))
    assert [r["status"] for r in doc["rows"]] == ["malformed-row", "graded", "malformed-row"]
    assert doc["rows"][0]["answer"] == "\\ud800" and doc["summary"]["records"] == 3
    res = run("grade", str(src), "--sheet", str(SLIDES), "--no-summary")  # to stdout
    assert res.exit_code == 0 and res.stdout.count("malformed-row") == 2


def _utf16_file(path: Path) -> None:
    good = "student,exercise,answer\na,mipmap,1\n".encode("utf-16")  # with a BOM
    lone = b"\x00\xd8"  # a high surrogate alone (little-endian)
    path.write_bytes(
        good
        + "b,mipmap,".encode("utf-16-le") + lone + "\n".encode("utf-16-le")
        + f'c,mipmap,"{MIPMAP_OK}"\n'.encode("utf-16-le")
        + b"x"  # an odd final byte
    )  # fmt: skip


def test_utf16_lone_surrogate_and_odd_final_byte(tmp_path: Path, run) -> None:
    src = tmp_path / "u16.csv"
    _utf16_file(src)
    for name in ("r.csv", "r.json"):
        res = run("grade", str(src), "--sheet", str(SLIDES), "-o", str(tmp_path / name),
                  "--no-summary", "--lang", "en")  # fmt: skip
        assert res.exit_code == 0, res.output
    rows = _rows(tmp_path / "r.csv")
    assert [(r["line"], r["student"], r["status"]) for r in rows] == [
        ("2", "a", "graded"), ("3", "b", "malformed-row"), ("4", "c", "graded"),
        ("5", "\\x78", "malformed-row"),
    ]  # fmt: skip
    assert rows[1]["feedback"] == "malformed row: not UTF-16"
    assert rows[1]["answer"] == "\\x00\\xd8"  # the bytes, escaped
    assert rows[2]["verdict"] == "correct"
    doc = json.loads((tmp_path / "r.json").read_text("utf-8"))
    assert doc["summary"]["status"]["malformed-row"] == 2 and doc["summary"]["records"] == 4


def test_quoted_field_of_ten_million_newlines_is_one_row(tmp_path: Path) -> None:
    """A quoted field of 10**7 newlines in a 5-record file: one malformed-row for it, the next
    records read as written (it was 8,999,999 phantom blanks and a garbled student)."""
    src = tmp_path / "q.csv"
    with open(src, "w", encoding="utf-8", newline="") as f:
        f.write('student,exercise,answer\na,mipmap,1\nb,mipmap,"')
        f.write("\n" * 10**7)
        f.write(f'"\nc,mipmap,"{MIPMAP_OK}"\nd,mipmap,2\ne,mipmap,3\n')
    start = time.perf_counter()
    s = grade_file(src, shipped_sheet("slides"), tmp_path / "r.csv", GradeOptions(lang="en"))
    took = time.perf_counter() - start
    rows = _rows(tmp_path / "r.csv")
    assert s.records == 5 and len(rows) == 5 and s.status["blank"] == 0
    assert [r["student"] for r in rows] == ["a", "b", "c", "d", "e"]
    assert rows[1]["status"] == "malformed-row" and rows[1]["line"] == "3"
    assert "lines 3 to 10,000,003" in rows[1]["feedback"]
    assert len(rows[1]["answer"]) < 1100
    assert (rows[2]["line"], rows[2]["verdict"]) == ("10000004", "correct")
    assert s.lines == 10_000_006
    assert took < 60, took
    print(f"\n10**7 newlines in one quoted field: {took:.1f} s")


@pytest.mark.usefixtures("english")
def test_records_of_many_short_lines_are_bounded(tmp_path: Path) -> None:
    """A record that goes on through ``","`` lines (many small fields, each closed and the
    next opened) is stopped at MAX_RECORD too; an unclosed quote takes the rest of the file
    into one row that says so."""
    src = tmp_path / "f.csv"
    with open(src, "w", encoding="utf-8", newline="") as f:
        f.write('student,exercise,answer\na,mipmap,"x\n')
        f.write('","\n' * 600_000)
        f.write(f'"\nb,mipmap,"{MIPMAP_OK}"\nc,mipmap,"open\nd,mipmap,1\n')
    s = grade_file(src, shipped_sheet("slides"), tmp_path / "r.csv")
    rows = _rows(tmp_path / "r.csv")
    assert [(r["student"], r["status"]) for r in rows] == [
        ("a", "malformed-row"), ("b", "graded"), ("c", "unparseable"),
    ]  # fmt: skip
    assert "Zeilen 2 bis 600\u00a0003" in rows[0]["feedback"]  # a German sheet: German feedback
    assert s.records == 3 and rows[1]["line"] == "600004"
    assert rows[2]["answer"] == "open\nd,mipmap,1\n"  # the unclosed quote took the rest


@settings(deadline=None, max_examples=300)
@given(hs.text(alphabet='a,"\n', max_size=40))
def test_record_ends_match_the_csv_module(text: str) -> None:
    """The reader's own record-end rule (used to read a stopped record to its end) is the
    csv module's: the same lines end a record."""
    lines = text.splitlines(keepends=True)
    want = []
    n = 0

    def counted():
        nonlocal n
        for line in lines:
            n += 1
            yield line

    reader = csv.reader(counted(), strict=False)
    for _ in reader:
        want.append(n)
    got = []
    state = 0
    for i, line in enumerate(lines, start=1):
        state = _csv_state(line.rstrip("\r\n"), state, ",")
        if state != 2:
            got.append(i)
            state = 0
    if lines and state == 2:
        got.append(len(lines))  # an unclosed quote ends at the end of the file
    assert got == want


@pytest.mark.usefixtures("english")
def test_line_limit_edges(tmp_path: Path) -> None:
    sheet = shipped_sheet("slides")
    # a last line of exactly MAX_LINE characters, no line end: within the limit
    src = tmp_path / "last.csv"
    src.write_text("student,exercise,answer\r\na,mipmap," + "9" * (MAX_LINE - 9), "ascii")
    grade_file(src, sheet, tmp_path / "r1.csv")
    (row,) = _rows(tmp_path / "r1.csv")
    # the sheet is German, so is its report's feedback (the status stays a code)
    assert row["status"] == "malformed-row" and row["feedback"].startswith(
        "fehlerhafte Zeile: Die Antwort ist länger als 100\u00a0000 Zeichen")  # fmt: skip
    # CRLF lines at and around the limit: no phantom record, line numbers right
    src = tmp_path / "crlf.csv"
    lines = [
        "student,exercise,answer",
        "a,mipmap," + "1" * (MAX_LINE - 10),  # MAX_LINE - 1 characters, then CRLF
        "b,mipmap," + "1" * (MAX_LINE - 9),  # exactly MAX_LINE
        "c,mipmap," + "1" * (MAX_LINE - 8),  # MAX_LINE + 1: too long
        f'd,mipmap,"{MIPMAP_OK}"',
    ]
    src.write_text("\r\n".join(lines) + "\r\n", "ascii")
    s = grade_file(src, sheet, tmp_path / "r2.csv", GradeOptions(lang="en"))
    rows = _rows(tmp_path / "r2.csv")
    assert [(r["line"], r["status"]) for r in rows] == [
        ("2", "malformed-row"), ("3", "malformed-row"), ("4", "malformed-row"), ("5", "graded"),
    ]  # fmt: skip
    assert "the answer is longer than 100,000" in rows[0]["feedback"]
    assert "the answer is longer than 100,000" in rows[1]["feedback"]
    assert rows[2]["feedback"] == (
        "malformed row: line 4 is longer than 1,000,000 characters (1,000,001); it was skipped"
    )
    assert s.status["blank"] == 0 and s.lines == 5
    # an over-long header is called that, not "empty"
    src = tmp_path / "head.csv"
    src.write_text("student,exercise,answer" + "x" * MAX_LINE + "\na,mipmap,1\n", "ascii")
    with pytest.raises(InputFileError, match="line 1: the header line is longer than 1,000,000"):
        grade_file(src, sheet, tmp_path / "r3.csv")


def test_totals_count_every_record_of_a_known_student(tmp_path: Path) -> None:
    """Malformed rows of a known student (seen in another row, or on the roster) count in
    students.csv (0 toward the score, a ``malformed`` column); the item mean counts
    unparseable answers as 0 (``mean_score``), ``mean_graded`` leaves them out."""
    shared = generate("mipmap", 5, ex_id="mip")
    sheet = Sheet(title="t", lang="en", exercises=[shared], seed=3,
                  meta={"per_student": True, "students": ["anna", "zoe"]})  # fmt: skip
    sp = tmp_path / "s.toml"
    sp.write_text(dump_sheet(sheet), encoding="utf-8")
    sheet = load_sheet(sp)
    key = get_kind("mipmap").expected(shared.params).canonical("en")
    src = tmp_path / "a.csv"
    src.write_text(
        "student;exercise;answer\n"
        f"zoe;mip;{key};extra\n"  # malformed (4 fields), zoe is on the roster
        f'anna;mip;"{key}"\n'
        "anna;mip;sqrt(\n"  # unparseable
        "anna;mip\n"  # malformed (2 fields)
        "ghost;mip\n"  # malformed, an id seen nowhere else
        "\n",
        encoding="utf-8",
    )
    s = grade_file(src, sheet, tmp_path / "r.csv")
    students = _rows(Path(f"{tmp_path / 'r.csv'}.students.csv"))
    assert [r["student"] for r in students] == ["zoe", "anna"]  # order of first appearance
    zoe, anna = students
    assert (zoe["rows"], zoe["malformed"], zoe["exercises"], zoe["score"]) == ("1", "1", "0", "0")
    assert (anna["rows"], anna["graded"], anna["unparseable"], anna["malformed"]) == (
        "3", "1", "1", "1")  # fmt: skip
    assert anna["score"] == "1" and anna["exercises"] == "1"
    assert s.status["malformed-row"] == 3 and s.records == 6 and s.students == 2
    (item,) = _rows(Path(f"{tmp_path / 'r.csv'}.items.csv"))
    assert (item["n"], item["graded"], item["unparseable"]) == ("2", "1", "1")
    assert (item["mean_score"], item["mean_graded"]) == ("0.5", "1")


# ---------------------------------------------------------------------------------------------
# reports are replaced as a unit, files are not overwritten
# ---------------------------------------------------------------------------------------------
#: The rows of :func:`_answers`, by ``i % 4``: correct, partial or wrong, unparseable, correct.
_ROW_FORMATS = (
    's{s},mipmap,"' + MIPMAP_OK + '"\n',
    "s{s},mipmap,158 133 113 108 {v}\n",
    "s{s},diffus,x\n",
    's{s},texturkoordinaten,"0,5; 0,25"\n',
)


def _answers(path: Path, n: int) -> None:
    """``n`` rows of answers, written in blocks (the 1M-row file in about a second)."""
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write("student,exercise,answer\n")
        for start in range(0, n, 100_000):
            f.write("".join(_ROW_FORMATS[i % 4].format(s=i % 97, v=i % 300)
                            for i in range(start, min(n, start + 100_000))))  # fmt: skip


def _old_set(out: Path) -> dict[str, bytes]:
    old = {out.name: b"old report\n", f"{out.name}.students.csv": b"old students\n",
           f"{out.name}.items.csv": b"old items\n"}  # fmt: skip
    for name, data in old.items():
        (out.parent / name).write_bytes(data)
    return old


def _set(out: Path) -> dict[str, bytes]:
    names = [out.name, f"{out.name}.students.csv", f"{out.name}.items.csv"]
    return {n: (out.parent / n).read_bytes() for n in names if (out.parent / n).exists()}


def test_failure_before_commit_leaves_the_old_set(tmp_path: Path, monkeypatch) -> None:
    src = tmp_path / "a.csv"
    _answers(src, 3000)
    out = tmp_path / "r.csv"
    sheet = shipped_sheet("slides")
    grade_file(src, sheet, out)
    main = out.stat().st_size  # written in 8 KiB blocks while grading, the rest when synced
    real_write = fsutil._RawOut.write
    # the main report's first block, a later one, and the side files (synced first)
    for budget in (0, 10_000, main // 8192 * 8192 + 10):
        old = _old_set(out)
        left = [budget]

        def full(self: fsutil._RawOut, b: bytes, left: list[int] = left) -> int:
            left[0] -= len(b)
            if left[0] < 0:
                raise fsutil._output_error(self.target, OSError(errno.ENOSPC, "No space left"))
            return real_write(self, b)

        monkeypatch.setattr(fsutil._RawOut, "write", full)
        with pytest.raises(OutputError, match=r"r\.csv.*: cannot write: No space left"):
            grade_file(src, sheet, out)
        monkeypatch.setattr(fsutil._RawOut, "write", real_write)
        assert _set(out) == old and _files(tmp_path) == ["a.csv", *sorted(old)]
    # an fsync that fails (the last one: the main report's) changes nothing either
    real_fsync = os.fsync
    calls = []

    def bad_fsync(fd: int) -> None:
        calls.append(fd)
        if len(calls) == 3:
            raise OSError(errno.EIO, "Input/output error")
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", bad_fsync)
    with pytest.raises(OutputError, match="r.csv: cannot write: Input/output error"):
        grade_file(src, sheet, out)
    monkeypatch.setattr(os, "fsync", real_fsync)
    assert _set(out) == old and _files(tmp_path) == ["a.csv", *sorted(old)]
    # a rename that fails while the set is put in place: the replaced files come back
    real_replace = os.replace
    n = []

    def bad_replace(a: str, b: str) -> None:
        n.append(b)
        if len(n) == 3:  # the main report, after both side files were replaced
            raise OSError(errno.ENOSPC, "No space left on device")
        real_replace(a, b)

    monkeypatch.setattr(os, "replace", bad_replace)
    with pytest.raises(OutputError, match="No space left"):
        grade_file(src, sheet, out)
    monkeypatch.setattr(os, "replace", real_replace)
    assert _set(out) == old and _files(tmp_path) == ["a.csv", *sorted(old)]


@pytest.mark.usefixtures("english")
def test_without_force_nothing_is_replaced(tmp_path: Path, run) -> None:
    src = tmp_path / "a.csv"
    _answers(src, 10)
    out = tmp_path / "r.csv"
    side = tmp_path / "r.csv.items.csv"
    side.write_text("mine\n", encoding="utf-8")  # only a side file exists
    res = run("grade", str(src), "--sheet", str(SLIDES), "-o", str(out), "--no-summary")
    _one_line_error(res, "r.csv.items.csv exists; use --force")
    assert _files(tmp_path) == ["a.csv", "r.csv.items.csv"] and side.read_text() == "mine\n"
    side.unlink()
    out.symlink_to(tmp_path / "nowhere.csv")  # a dangling symlink
    res = run("grade", str(src), "--sheet", str(SLIDES), "-o", str(out), "--no-summary")
    _one_line_error(res, "r.csv exists")
    assert out.is_symlink() and not (tmp_path / "nowhere.csv").exists()
    # the library checks again when it puts the set in place: a report that appeared while
    # grading (another run) is kept, and nothing of this run is left
    out.unlink()

    def other_run(done: int, total: int) -> None:
        if done == total:
            out.write_text("the other run's report\n", encoding="utf-8")

    with pytest.raises(OutputExistsError, match="r.csv exists"):
        grade_file(src, shipped_sheet("slides"), out, progress=other_run, overwrite=False)
    assert _files(tmp_path) == ["a.csv", "r.csv"]
    assert out.read_text("utf-8") == "the other run's report\n"


@pytest.mark.usefixtures("english")
def test_two_runs_started_together_one_wins_whole(tmp_path: Path) -> None:
    src = tmp_path / "a.csv"
    _answers(src, 40_000)
    ref = tmp_path / "ref"
    ref.mkdir()
    cmd = [sys.executable, "-m", "cgtutor", "grade", str(src), "--sheet", str(SLIDES),
           "--no-summary"]  # fmt: skip
    subprocess.run([*cmd, "-o", str(ref / "r.csv")], env=ENV, check=True, timeout=300)
    want = _set(ref / "r.csv")
    for trial in range(2):
        d = tmp_path / f"t{trial}"
        d.mkdir()
        procs = [subprocess.Popen([*cmd, "-o", str(d / "r.csv")], env=ENV,
                                  stderr=subprocess.PIPE) for _ in range(2)]  # fmt: skip
        outs = [(p.returncode, p.communicate(timeout=300)[1].decode()) for p in procs]
        outs = [(p.returncode, e) for p, (_, e) in zip(procs, outs)]
        codes = sorted(c for c, _ in outs)
        assert codes == [0, 2], outs
        loser = next(e for c, e in outs if c == 2)
        assert loser.count("\n") == 1 and "exists; use --force" in loser
        assert _set(d / "r.csv") == want and _files(d) == sorted(want)


def test_force_writes_through_a_symlink(tmp_path: Path, run) -> None:
    src = tmp_path / "a.csv"
    _answers(src, 10)
    real = tmp_path / "real"
    real.mkdir()
    (real / "target.csv").write_text("old\n", encoding="utf-8")
    link = tmp_path / "r.csv"
    link.symlink_to(real / "target.csv")
    res = run("grade", str(src), "--sheet", str(SLIDES), "-o", str(link), "--force",
              "--no-summary")  # fmt: skip
    assert res.exit_code == 0, res.output
    assert link.is_symlink() and os.readlink(link) == str(real / "target.csv")
    assert len(_rows(real / "target.csv")) == 10
    assert (tmp_path / "r.csv.students.csv").is_file()  # named after -o


def test_filesets_put_in_place_together_or_not_at_all(tmp_path: Path, monkeypatch) -> None:
    a, b = tmp_path / "a.txt", tmp_path / "sub" / "b.txt"
    with FileSet(overwrite=False) as fs:
        fs.open(a).write("a")
        fs.open(b, make_parents=True).write("b")
        fs.commit()
    assert a.read_text() == "a" and b.read_text() == "b"
    (tmp_path / "c.txt").write_text("theirs")
    with pytest.raises(OutputExistsError), FileSet(overwrite=False) as fs:  # b exists: no a2
        fs.open(tmp_path / "a2.txt").write("x")
        fs.open(tmp_path / "c.txt").write("y")
        fs.commit()
    assert not (tmp_path / "a2.txt").exists() and (tmp_path / "c.txt").read_text() == "theirs"
    with FileSet() as fs:  # discarded: the folders it made are gone again
        fs.open(tmp_path / "new" / "deep" / "x.txt", make_parents=True).write("x")
    assert _files(tmp_path) == ["a.txt", "c.txt", "sub"]
    with pytest.raises(OutputError, match="two outputs"), FileSet() as fs:
        fs.open(a)
        fs.open(tmp_path / "sub" / ".." / "a.txt")
    # without O_TMPFILE (named temporary files) the same holds
    monkeypatch.delattr(os, "O_TMPFILE", raising=False)
    with pytest.raises(OutputExistsError), FileSet(overwrite=False) as fs:
        fs.open(tmp_path / "a3.txt").write("x")
        fs.open(a).write("y")
        fs.commit()
    assert _files(tmp_path) == ["a.txt", "c.txt", "sub"] and a.read_text() == "a"


@pytest.mark.usefixtures("english")
def test_sheet_files_are_one_set(tmp_path: Path, run, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "r.csv").write_text("student\nanna\nben\n", encoding="utf-8")
    args = ["sheet", "--kind", "mipmap", "--seed", "1", "--roster", "r.csv", "--no-secret"]
    res = run(*args, "-o", "out")  # the sheet `out` beside the student folder `out/`
    _one_line_error(res, "out would be both a file and the folder of", "out.toml")
    assert _files(tmp_path) == ["r.csv"]
    real_write = fsutil._RawOut.write
    seen = []

    def full(self: fsutil._RawOut, b: bytes) -> int:
        seen.append(self.target)
        if len(seen) == 4:  # a full disk in the middle of the set
            raise fsutil._output_error(self.target, OSError(errno.ENOSPC, "No space left"))
        return real_write(self, b)

    monkeypatch.setattr(fsutil._RawOut, "write", full)
    res = run(*args, "-o", "out.toml")
    _one_line_error(res, ": cannot write: No space left")
    monkeypatch.setattr(fsutil._RawOut, "write", real_write)
    assert _files(tmp_path) == ["r.csv"]  # no file, no folder left: the rerun works
    res = run(*args, "-o", "out.toml")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "out.toml").is_file() and (tmp_path / "solutions" / "out.key.json").is_file()


def _sigint_default() -> None:
    """In the child before exec: SIGINT to its default, as in a terminal. A shell runs a
    background job (``cmd &``) with SIGINT ignored, and an ignored signal stays ignored across
    exec, so without this the child would never see the Ctrl-C the test sends."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupted(args: list[str], delay: float) -> str:
    """Run ``cgtutor ARGS``, send SIGINT to its process group (what Ctrl-C sends) after
    ``delay`` seconds, and assert a clean end: exit 130, one line, no traceback, never a hang.
    Returns what it printed."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "cgtutor", *args], env=ENV, stderr=subprocess.PIPE,
        start_new_session=True, preexec_fn=_sigint_default,
    )  # fmt: skip
    time.sleep(delay)
    assert proc.poll() is None, "the run ended before the interrupt"
    os.killpg(proc.pid, signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:  # pragma: no cover - the bug
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail(f"cgtutor {args[0]} hung after Ctrl-C")
    text = err.decode()
    assert proc.returncode == 130, text
    # one line ("Abgebrochen." from click's Abort, or "Unterbrochen." before click ran)
    assert text.strip() in ("Aborted.", "Interrupted.") and "Traceback" not in text
    return text


def test_ctrl_c_with_jobs_is_clean(tmp_path: Path) -> None:
    """A real SIGINT to the process group (what Ctrl-C sends) while ``--jobs 2`` runs: exit
    130, one line, no traceback, no report; never a hang (it hung in 2 of 8 tries, and
    printed the workers' tracebacks in the others)."""
    src = tmp_path / "a.csv"
    _answers(src, 400_000)
    rng = random.Random(16)
    for trial in range(4):
        out = tmp_path / f"r{trial}.csv"
        _interrupted(["grade", str(src), "--sheet", str(SLIDES), "-o", str(out), "--jobs", "2",
                      "--no-summary"], rng.uniform(0.2, 2.5))  # fmt: skip
        assert _files(tmp_path) == ["a.csv"]


def test_ctrl_c_while_sheet_draws_in_workers_is_clean(tmp_path: Path) -> None:
    """A real SIGINT to the process group while ``sheet --jobs 2`` draws a roster's variants
    in its workers: exit 130, one line, no traceback, nothing written, never a hang."""
    roster = tmp_path / "r.csv"
    roster.write_text("student\n" + "".join(f"s{i:04d}\n" for i in range(400)), encoding="utf-8")
    rng = random.Random(22)
    for trial in range(3):
        _interrupted(["sheet", "--kind", "phong", "--kind", "texcoord", "--roster", str(roster),
                      "--seed", "5", "--no-secret", "-o", str(tmp_path / "out" / "c.toml"),
                      "--solutions-dir", str(tmp_path / "sol"), "--jobs", "2"],
                     rng.uniform(0.8, 2.0))  # fmt: skip
        assert _files(tmp_path) == ["r.csv"], trial  # the file set was discarded whole


# ---------------------------------------------------------------------------------------------
# fault injection: a kill or a full disk anywhere leaves the whole old set or the whole new one
# ---------------------------------------------------------------------------------------------
#: The child process of the fault-injection tests: patches the file layer as FAULT says, then
#: runs the real command line (see the module docstring).
FAULT_RUNNER = r"""
import errno, os, sys
kind, _, arg = os.environ.get("FAULT", "none:0").partition(":")
import cgtutor.fsutil as fs
if kind == "enospc":
    left = [int(arg)]
    real = fs._RawOut.write
    def write(self, b):
        left[0] -= len(b)
        if left[0] < 0:
            raise fs._output_error(self.target, OSError(errno.ENOSPC, os.strerror(errno.ENOSPC)))
        return real(self, b)
    fs._RawOut.write = write
elif kind in ("fsync", "link", "replace"):
    k, calls, real = int(arg), [0], getattr(os, kind)
    def fail(*a, **kw):
        calls[0] += 1
        if calls[0] == k:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(*a, **kw)
    setattr(os, kind, fail)
from cgtutor.cli import main
main(sys.argv[1:])
"""


def _fault_trials(
    tmp_path: Path, rows: int, kills: int, disk_faults: int, *, commit_faults: bool = True
) -> None:
    src = tmp_path / "answers.csv"
    t = time.perf_counter()
    _answers(src, rows)
    made = time.perf_counter() - t
    ref = tmp_path / "ref"
    ref.mkdir()
    cmd = [sys.executable, "-c", FAULT_RUNNER, "grade", str(src), "--sheet", str(SLIDES),
           "--no-summary"]  # fmt: skip
    t = time.perf_counter()
    subprocess.run([*cmd, "-o", str(ref / "r.csv")], env=ENV, check=True, timeout=600)
    full_run = time.perf_counter() - t
    new = _set(ref / "r.csv")
    total = sum(len(v) for v in new.values())
    work = tmp_path / "work"
    work.mkdir()
    out = work / "r.csv"
    rng = random.Random(rows)
    outcomes = {"old": 0, "new": 0}
    # kill times over the whole run, its start-up and its end (the commit) included: one at a
    # random time in each of ``kills`` equal slices of 1.2 times the run, so that every phase
    # of a short run is hit too
    span = full_run * 1.2 / kills
    faults = [("kill", rng.uniform(i * span, (i + 1) * span)) for i in range(kills)]
    faults += [("enospc", rng.randrange(total)) for _ in range(disk_faults)]
    if commit_faults:
        faults += [("fsync", k) for k in (1, 2, 3)] + [("replace", k) for k in (1, 2, 3)]
        faults += [("link", k) for k in (1, 2, 3)]  # the backups taken before replacing
    for kind, arg in faults:
        old = _old_set(out)
        env = {**ENV, "FAULT": f"{kind}:{int(arg)}" if kind != "kill" else "none:0"}
        proc = subprocess.Popen([*cmd, "-o", str(out), "--force"], env=env,
                                stderr=subprocess.PIPE)  # fmt: skip
        if kind == "kill":
            time.sleep(arg)
            proc.send_signal(signal.SIGKILL)
        _, err = proc.communicate(timeout=600)
        got = _set(out)
        state = "old" if got == old else "new" if got == new else "mixed"
        assert state != "mixed", (kind, arg, proc.returncode, err.decode()[-500:])
        left = [n for n in _files(work) if n not in new]
        if kind == "kill" and left and all(n[0] == "." and n.endswith(".old") for n in left):
            # killed during the commit's few renames (nothing defers a SIGKILL): the set is
            # whole, and the hidden hard links of the replaced files are left (docs/grading.md)
            for n in left:
                (work / n).unlink()
        assert _files(work) == sorted(new), (kind, arg, _files(work))  # no temporary file
        if kind != "kill" and state == "old":
            text = err.decode()
            assert proc.returncode == 2 and text.count("\n") == 1, text
            assert "r.csv" in text and "No space left on device" in text, text
        outcomes[state] += 1
    # without --force and no old set: nothing, or the whole new set
    for k in (1, 2, 3) if commit_faults else ():
        for name in _files(work):
            (work / name).unlink()
        proc = subprocess.run([*cmd, "-o", str(out)], env={**ENV, "FAULT": f"link:{k}"},
                              capture_output=True, timeout=600)  # fmt: skip
        assert proc.returncode == 2 and _files(work) == [], proc.stderr
    print(
        f"\n{rows:,} rows: input written in {made:.1f} s, a full run {full_run:.1f} s; "
        f"{len(faults)} faults: {outcomes}"
    )


@pytest.mark.usefixtures("english")
def test_fault_injection_keeps_old_or_new_set(tmp_path: Path) -> None:
    """20,000 rows in the quick depth (60,000 in the full depth, which also runs 1M rows)."""
    _fault_trials(tmp_path, 60_000 if FULL else 20_000, kills=8, disk_faults=4)


@pytest.mark.full  # 1M rows
def test_fault_injection_over_a_million_rows(tmp_path: Path) -> None:
    """The faults whose moment depends on the size: kills spread over the whole run and a
    full disk at random rows. The faults at the commit (fsync, replace and link of each of
    the set's three files, and without --force) come after all the rows are graded and do
    not depend on how many there were: the test above makes them, in the same full depth,
    at 60,000 rows (each would cost a whole million-row run here)."""
    _fault_trials(tmp_path, 1_000_000, kills=6, disk_faults=3, commit_faults=False)


# ---------------------------------------------------------------------------------------------
# formula injection
# ---------------------------------------------------------------------------------------------
def test_formulas_are_escaped_in_csv_reports_only(tmp_path: Path, run) -> None:
    evil = ["=HYPERLINK(\"http://x\",\"y\")", "=cmd|' /C calc'!A0", "@SUM(1+1)", "+1+cmd|x!A",
            "-1+cmd|' /C calc'!A0", "\t=1", "\r=1"]  # fmt: skip
    fine = ["-0.5", "+1,5", "-0,521; -0,521; 0,000", "-1/2", "0.5", "x=1"]
    src = tmp_path / "a.csv"
    with open(src, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student", "exercise", "answer"])
        for a in evil + fine:
            w.writerow(["=evil()", "mipmap", a])
        w.writerow(["-anna", "@mipmap", "1"])
    res = run("grade", str(src), "--sheet", str(SLIDES), "-o", str(tmp_path / "r.csv"),
              "--no-summary")  # fmt: skip
    assert res.exit_code == 0, res.output
    rows = _rows(tmp_path / "r.csv")
    # a tab or CR is a split point too: the part after it gets its own quote (issue 22)
    assert [r["answer"] for r in rows[: len(evil)]] == [
        "'=HYPERLINK(\"http://x\",\"y\")", "'=cmd|' /C calc'!A0", "'@SUM(1+1)", "'+1+cmd|x!A",
        "'-1+cmd|' /C calc'!A0", "'\t'=1", "'\r'=1"]  # fmt: skip
    assert [r["answer"] for r in rows[len(evil) : -1]] == fine
    assert {r["student"] for r in rows[:-1]} == {"'=evil()"}
    assert (rows[-1]["student"], rows[-1]["exercise"]) == ("'-anna", "'@mipmap")
    students = _rows(Path(f"{tmp_path / 'r.csv'}.students.csv"))
    assert [s["student"] for s in students] == ["'=evil()", "'-anna"]
    res = run("grade", str(src), "--sheet", str(SLIDES), "--no-summary")  # stdout: CSV too
    assert "'=cmd|" in res.stdout and "\n=cmd" not in res.stdout
    res = run("grade", str(src), "--sheet", str(SLIDES), "-o", str(tmp_path / "r.json"),
              "--no-summary")  # fmt: skip
    doc = json.loads((tmp_path / "r.json").read_text("utf-8"))
    assert [r["answer"] for r in doc["rows"][: len(evil)]] == evil  # verbatim
    assert doc["students"][0]["student"] == "=evil()"
    assert csv_cell("=1") == "'=1" and csv_cell("-0.5") == "-0.5"


# ---------------------------------------------------------------------------------------------
# resources and operating-system errors
# ---------------------------------------------------------------------------------------------
def test_answer_cache_is_bounded_in_bytes(monkeypatch) -> None:
    monkeypatch.setattr(grader_mod, "ANSWER_CACHE_BYTES", 2 * 1024 * 1024)
    g = Grader(shipped_sheet("slides"), lang="en")
    for i in range(300):
        g.grade("s", "mipmap", "9" * 20_000 + str(i))
        assert g._cached_bytes <= 2 * 1024 * 1024
    assert 0 < g._cached < 300
    assert ANSWER_CACHE_BYTES == 64 * 1024 * 1024


def _cache_peak(answers: int, cache_mib: int | None = None) -> tuple[float, float]:
    """Grade ``answers`` distinct 99,000-character answers in a child process, with the
    answer cache bounded at ``cache_mib`` MiB (None: the shipped ANSWER_CACHE_BYTES); return
    the child's peak resident memory (VmHWM) in MB before the loop and after it."""
    code = (
        "from cgtutor.grading import grader\n"
        "from cgtutor.grading.grader import Grader\n"
        "from cgtutor.sheets.refs import shipped_sheet\n"
        "def hwm():\n"
        "    st = open('/proc/self/status').read().splitlines()\n"
        "    return [ln for ln in st if ln.startswith('VmHWM')][0].split()[1]\n"
        + (f"grader.ANSWER_CACHE_BYTES = {cache_mib} * 1024 * 1024\n" if cache_mib else "")
        + "g = Grader(shipped_sheet('slides'), lang='en')\n"
        "g.grade('s', 'mipmap', '1')\n"
        "base = hwm()\n"
        f"for i in range({answers}):\n"
        "    g.grade('s', 'mipmap', f'{i:08d}' + '7' * 98_992)\n"
        "print(base, hwm())\n"
    )
    t = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code], env=ENV, capture_output=True,
                          text=True, timeout=300)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    base_mb, peak_mb = (int(x) / 1024 for x in proc.stdout.split()[-2:])
    print(
        f"\n{answers:,} answers of 99,000 characters, cache {cache_mib or 'shipped'} MiB: "
        f"peak {peak_mb:.0f} MB (before {base_mb:.0f} MB), {time.perf_counter() - t:.1f} s"
    )
    return base_mb, peak_mb


def test_answer_cache_memory_with_long_distinct_answers() -> None:
    """The quick depth's size: 1,000 distinct 99,000-character answers (99 MB, which an
    unbounded cache keeps: it grew by 93 MB) through a cache bounded at 8 MiB: the peak grows
    by less than four times the bound (it grows by about 7 MB)."""
    base_mb, peak_mb = _cache_peak(1000, cache_mib=8)
    assert peak_mb - base_mb < 4 * 8 * 1.048576, (base_mb, peak_mb)


@pytest.mark.full  # 8,000 answers, 792 MB
def test_answer_cache_memory_with_many_long_distinct_answers() -> None:
    """8,000 distinct 99,000-character answers (they peaked at 812 MB): the peak stays near
    the cache's 64 MiB."""
    _, peak_mb = _cache_peak(8000)
    assert peak_mb < 250, peak_mb


@pytest.mark.usefixtures("english")
def test_answers_file_must_be_a_regular_file_under_the_limit(tmp_path: Path, run,
                                                             monkeypatch) -> None:  # fmt: skip
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    t = time.perf_counter()
    res = run("grade", str(fifo), "--sheet", str(SLIDES))  # no writer: must not block
    _one_line_error(res, "fifo.csv: not a regular file (a named pipe)")
    res = run("grade", "/dev/zero", "--sheet", str(SLIDES))
    _one_line_error(res, "/dev/zero: not a regular file (a character device)")
    assert time.perf_counter() - t < 10
    src = tmp_path / "a.csv"
    _answers(src, 100)
    monkeypatch.setattr(reader_mod, "MAX_INPUT_BYTES", 1000)
    res = run("grade", str(src), "--sheet", str(SLIDES))
    _one_line_error(res, "a.csv: the file is too large", "the limit is 1,000")
    monkeypatch.setattr(reader_mod, "MAX_INPUT_BYTES", 2 * 1024**3)
    with pytest.raises(InputFileError, match="not a regular file .a folder."):
        grade_file(tmp_path, shipped_sheet("slides"), None)


@pytest.mark.usefixtures("english")
def test_os_errors_are_one_line_naming_the_file(tmp_path: Path, run, monkeypatch) -> None:
    src = tmp_path / "a.csv"
    _answers(src, 100)
    out = tmp_path / "r.csv"
    grade = ("grade", str(src), "--sheet", str(SLIDES), "--no-summary")
    real_write = fsutil._RawOut.write

    def full(self: fsutil._RawOut, b: bytes) -> int:
        raise fsutil._output_error(self.target, OSError(errno.ENOSPC, "No space left on device"))

    monkeypatch.setattr(fsutil._RawOut, "write", full)
    _one_line_error(run(*grade, "-o", str(out)), "r.csv", "cannot write: No space left")
    monkeypatch.setattr(fsutil._RawOut, "write", real_write)
    real_create = fsutil._create_temp
    for err in (OSError(errno.EROFS, "Read-only file system"),
                PermissionError(errno.EACCES, "Permission denied")):  # fmt: skip

        def refuse(target: Path, err: OSError = err) -> tuple[int, str | None]:
            raise err

        monkeypatch.setattr(fsutil, "_create_temp", refuse)
        _one_line_error(run(*grade, "-o", str(out)), "r.csv", err.strerror)
    monkeypatch.setattr(fsutil, "_create_temp", real_create)
    assert _files(tmp_path) == ["a.csv"]
    (tmp_path / "file").write_text("x")
    _one_line_error(run(*grade, "-o", str(tmp_path / "file" / "r.csv")), "is not a folder")
    _one_line_error(run(*grade, "--encoding", "utf-16"), "a.csv", "utf-16")
    _one_line_error(run(*grade, "--encoding", "rot13"), "'rot13' is not a text encoding")
    _one_line_error(run(*grade, "--encoding", "zlib"), "'zlib' is not a text encoding")
    with pytest.raises(InputFileError, match="not a text encoding"):
        grade_file(src, shipped_sheet("slides"), None, GradeOptions(encoding="base64"))
    with pytest.raises(OutputError, match="does not exist"):
        grade_file(src, shipped_sheet("slides"), tmp_path / "missing" / "r.csv")
