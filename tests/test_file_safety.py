"""Writes that respect what is at a path, and CSV reports a spreadsheet opens safely (issue 22).

Device nodes are copies of /dev/null's numbers made in a temporary folder (``os.mknod``, as
root); the real /dev/null is never named. Named pipes are made with ``os.mkfifo``.
"""

from __future__ import annotations

import csv
import os
import stat
import threading
import time
import unicodedata
from pathlib import Path

import pytest

from cgtutor.fsutil import AtomicOutput, FileSet, OutputError, OutputExistsError, check_output
from cgtutor.grading.engine import grade_file
from cgtutor.grading.report import SPLIT_CHARS, csv_cell
from cgtutor.kinds import get_kind
from cgtutor.outputs.problemsets import RosterError, parse_roster, read_roster
from cgtutor.records import replace
from cgtutor.sheets.sheet import Sheet, dump_sheet, generate, load_sheet
from cgtutor.sheets.variants import resolve_variant

ROOT = Path(__file__).resolve().parent.parent
SLIDES = ROOT / "exercises" / "slides.toml"
#: The slides' mip-map, right (docs/conventions.md §6; tests/test_grading.py).
MIPMAP_OK = "158 133; 113 108; 128"


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------
def _device(folder: Path, name: str = "null") -> Path:
    """A character device with /dev/null's numbers, made in ``folder`` (root only)."""
    p = folder / name
    rdev = os.stat("/dev/null").st_rdev  # read only: the real node is never opened
    try:
        os.mknod(p, 0o666 | stat.S_IFCHR, rdev)
    except PermissionError:
        pytest.skip("making a device node needs root")
    return p


def _is_same_device(p: Path) -> bool:
    st = os.lstat(p)
    return stat.S_ISCHR(st.st_mode) and st.st_rdev == os.stat("/dev/null").st_rdev


class _PipeReader:
    """Reads a named pipe in a thread: a reader from the moment it is made (the pipe is
    opened non-blocking at once), collecting until :meth:`result` is called after the
    writer is done (a writer that comes and goes does not end it)."""

    def __init__(self, fifo: Path):
        self.fd = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
        self.chunks: list[bytes] = []
        self.error: BaseException | None = None
        self.stop = threading.Event()
        self.t = threading.Thread(target=self._read, daemon=True)
        self.t.start()

    def _drain(self) -> bool:
        """Read what the pipe holds now; False when it is empty."""
        got = False
        while True:
            try:
                chunk = os.read(self.fd, 1 << 16)
            except BlockingIOError:  # a writer, no data yet
                return got
            if not chunk:
                return got
            self.chunks.append(chunk)
            got = True

    def _read(self) -> None:
        try:
            while True:
                if self._drain():
                    continue
                if self.stop.is_set():
                    return
                time.sleep(0.01)
        except BaseException as e:  # shown by result(), not lost with the thread
            self.error = e

    def result(self) -> bytes:
        self.stop.set()
        self.t.join(10)
        assert not self.t.is_alive(), "the pipe's reader did not stop"
        assert self.error is None, repr(self.error)
        self._drain()  # whatever came after the thread's last read
        os.close(self.fd)
        return b"".join(self.chunks)


def _one_line_error(res: object, *names: str) -> None:
    assert res.exit_code == 2, res.output  # type: ignore[attr-defined]
    err = res.stderr  # type: ignore[attr-defined]
    assert err.count("\n") == 1 and err.startswith("Error: "), err
    for n in names:
        assert n in err, (n, err)


def _answers(tmp_path: Path, rows: list[tuple[str, str, str]], name: str = "a.csv") -> Path:
    src = tmp_path / name
    with open(src, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student", "exercise", "answer"])
        w.writerows(rows)
    return src


# ---------------------------------------------------------------------------------------------
# device nodes, named pipes, symlinks, folders, sockets
# ---------------------------------------------------------------------------------------------
def test_device_node_is_written_in_place_by_every_command(tmp_path: Path, run) -> None:
    work = tmp_path / "w"
    work.mkdir()
    dev = _device(work)
    src = _answers(tmp_path, [("s1", "mipmap", MIPMAP_OK)])
    sheet = tmp_path / "w1.toml"
    assert run("new", "mipmap", "--seed", "3", "-o", str(sheet)).exit_code == 0
    cases = [
        ("practice", "mipmap", "--seed", "3", "--log", str(dev)),
        ("export", str(sheet), "--format", "markdown", "-o", str(dev)),
        ("export", str(sheet), "--format", "gift", "-o", str(dev), "--force"),
        ("grade", str(src), "--sheet", str(SLIDES), "--out", str(dev), "--no-summary"),
        ("grade", str(src), "--sheet", str(SLIDES), "--out", str(dev), "--force",
         "--format", "json", "--no-summary"),
        ("new", "diffuse", "--seed", "1", "-o", str(dev)),
    ]  # fmt: skip
    for args in cases:
        res = run(*args, input="q\n")
        assert res.exit_code == 0, (args, res.output)
        assert _is_same_device(dev), args  # still the node, not a regular file
        assert sorted(os.listdir(work)) == ["null"], (args, os.listdir(work))  # no side files


def test_device_behind_a_symlink_keeps_link_and_node(tmp_path: Path, run) -> None:
    dev = _device(tmp_path)
    link = tmp_path / "out.csv"
    link.symlink_to(dev)
    src = _answers(tmp_path, [("s1", "mipmap", MIPMAP_OK)])
    res = run("grade", str(src), "--sheet", str(SLIDES), "--out", str(link), "--no-summary")
    assert res.exit_code == 0, res.output
    assert link.is_symlink() and os.readlink(link) == str(dev)
    assert _is_same_device(dev)
    assert not (tmp_path / "out.csv.students.csv").exists()  # a stream has no side files


def test_named_pipe_gets_the_report_and_stays_a_pipe(tmp_path: Path, run) -> None:
    fifo = tmp_path / "report.csv"
    os.mkfifo(fifo)
    src = _answers(tmp_path, [("s1", "mipmap", MIPMAP_OK), ("s2", "mipmap", "1")])
    reader = _PipeReader(fifo)
    res = run("grade", str(src), "--sheet", str(SLIDES), "--out", str(fifo), "--no-summary")
    assert res.exit_code == 0, res.output
    text = reader.result().decode("utf-8")
    rows = list(csv.DictReader(text.splitlines()))
    assert [(r["student"], r["verdict"]) for r in rows] == [("s1", "correct"),
                                                            ("s2", "incorrect")], text  # fmt: skip
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(os.listdir(tmp_path)) == ["a.csv", "report.csv"]


@pytest.mark.usefixtures("english")
def test_named_pipe_without_reader_is_refused_before_the_work(tmp_path: Path, run) -> None:
    fifo = tmp_path / "log.json"
    os.mkfifo(fifo)
    t = time.monotonic()
    res = run("practice", "mipmap", "--seed", "3", "--log", str(fifo), input="q\n")
    _one_line_error(res, "log.json", "named pipe that nobody reads")
    assert "Aufgabe" not in res.output  # no session was started
    assert time.monotonic() - t < 30  # it did not block (generous: a loaded machine)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_fileset_writes_nothing_to_a_pipe_when_not_committed(tmp_path: Path) -> None:
    fifo = tmp_path / "p"
    os.mkfifo(fifo)
    reader = _PipeReader(fifo)
    with FileSet() as fs:
        fs.open(fifo).write("half a report")
        # left without commit (an error in the run): the pipe gets nothing, then its end
    assert reader.result() == b""
    reader = _PipeReader(fifo)
    with FileSet(overwrite=False) as fs:  # a pipe needs no overwrite: nothing is lost
        fs.open(fifo).write("all of it\n")
        fs.commit()
    assert reader.result() == b"all of it\n"


@pytest.mark.usefixtures("english")
def test_symlink_to_a_file_is_written_through(tmp_path: Path, run) -> None:
    real = tmp_path / "real.md"
    real.write_text("old\n")
    link = tmp_path / "link.md"
    link.symlink_to(real)
    sheet = tmp_path / "w1.toml"
    assert run("new", "mipmap", "--seed", "3", "-o", str(sheet)).exit_code == 0
    res = run("export", str(sheet), "--format", "markdown", "-o", str(link))
    _one_line_error(res, "link.md exists; use --force")
    assert real.read_text() == "old\n"
    res = run("export", str(sheet), "--format", "markdown", "-o", str(link), "--force")
    assert res.exit_code == 0, res.output
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text() != "old\n" and "mipmap" in real.read_text().lower()
    with AtomicOutput(link) as out:  # the library's single-file writer too
        out.file.write("new\n")
        out.commit()
    assert link.is_symlink() and real.read_text() == "new\n"


@pytest.mark.usefixtures("english")
def test_folder_and_socket_are_refused(tmp_path: Path, run) -> None:
    import socket

    (tmp_path / "d").mkdir()
    sock_path = tmp_path / "s"
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(sock_path))
    try:
        src = _answers(tmp_path, [("s1", "mipmap", MIPMAP_OK)])
        res = run("grade", str(src), "--sheet", str(SLIDES), "--out", str(sock_path),
                  "--force")  # fmt: skip
        _one_line_error(res, "is a socket")
        res = run("practice", "mipmap", "--log", str(tmp_path / "d"), input="q\n")
        assert res.exit_code == 2 and "Aufgabe" not in res.output
        with pytest.raises(OutputError, match="is a socket"):
            AtomicOutput(sock_path)
        with pytest.raises(OutputError, match="is a folder"):
            check_output(tmp_path / "d", overwrite=True)
        assert stat.S_ISSOCK(os.lstat(sock_path).st_mode)
        blk = tmp_path / "blk"  # a block device node (never opened: refused by its kind)
        try:
            os.mknod(blk, 0o600 | stat.S_IFBLK, os.makedev(7, 250))
        except PermissionError:
            return
        with pytest.raises(OutputError, match="is a block device"):
            check_output(blk, overwrite=True)
        with pytest.raises(OutputError, match="is a block device"):
            AtomicOutput(blk)
        assert stat.S_ISBLK(os.lstat(blk).st_mode)
    finally:
        sock.close()


def test_check_output_rules(tmp_path: Path) -> None:
    f = tmp_path / "f.csv"
    f.write_text("x")
    with pytest.raises(OutputExistsError, match="f.csv exists; use --force"):
        check_output(f, overwrite=False)
    check_output(f, overwrite=True)
    dangling = tmp_path / "dangling"
    dangling.symlink_to(tmp_path / "nowhere")
    with pytest.raises(OutputExistsError):
        check_output(dangling, overwrite=False)
    with pytest.raises(OutputError, match="the folder .*missing does not exist"):
        check_output(tmp_path / "missing" / "log.json", overwrite=True)
    check_output(tmp_path / "missing" / "log.json", overwrite=True, make_parents=True)
    with pytest.raises(OutputError, match="f.csv is not a folder"):
        check_output(f / "x.csv", overwrite=True)
    fifo = tmp_path / "p"
    os.mkfifo(fifo)
    check_output(fifo, overwrite=False)  # written in place: no --force needed


# ---------------------------------------------------------------------------------------------
# practice --log
# ---------------------------------------------------------------------------------------------
@pytest.mark.usefixtures("english")
def test_practice_log_needs_force_and_is_checked_first(tmp_path: Path, run) -> None:
    grades = tmp_path / "noten.csv"
    grades.write_text("student,score\nanna,1\n")
    res = run("practice", "mipmap", "--seed", "3", "--log", str(grades), input="q\n")
    _one_line_error(res, "noten.csv exists; use --force to overwrite it.")
    assert "Aufgabe" not in res.output  # refused before the session
    assert grades.read_text() == "student,score\nanna,1\n"
    missing = tmp_path / "nope" / "log.json"
    res = run("practice", "mipmap", "--seed", "3", "--log", str(missing), input="q\n")
    _one_line_error(res, "the folder", "nope does not exist")
    assert "Aufgabe" not in res.output
    res = run("practice", "mipmap", "--seed", "3", "--log", str(grades), "--force",
              "--lang", "en", input="q\n")  # fmt: skip
    assert res.exit_code == 0, res.output
    assert '"exercises"' in grades.read_text() or grades.read_text().lstrip().startswith("{")
    new = tmp_path / "new.json"
    res = run("practice", "mipmap", "--seed", "3", "--log", str(new), input="q\n")
    assert res.exit_code == 0 and new.read_text().startswith("{")


# ---------------------------------------------------------------------------------------------
# formulas behind any delimiter
# ---------------------------------------------------------------------------------------------
EVIL = [
    "x;=cmd|' /C calc'!A0;",
    'a,=HYPERLINK("http://example.invalid")',
    "a\t+1+cmd|' /C calc'!A0",
    "a|@SUM(A1)",
    "a\n-2+cmd|x",
    'x; "=1+1"',
    "x;\t=1",
    "=1",
]


def _live_parts(cell: str) -> list[str]:
    """The parts of ``cell`` that start with a formula character in a spreadsheet splitting
    on any one of , ; tab | or a line break (after spaces and quotes), except signed
    numbers (digits and . , / + - and spaces only)."""
    bad = []
    for d in ",;\t|\n\r":
        for part in cell.split(d):
            p = part.lstrip(' "')
            if p[:1] in ("=", "+", "-", "@"):
                body = p.rstrip('"')
                if not (
                    set(body) <= set("0123456789.,/ +-;") and any(c.isdigit() for c in body[:3])
                ):
                    bad.append(part)
    return bad


def test_formula_parts_are_inert_for_every_delimiter() -> None:
    assert SPLIT_CHARS == ",;\t|\r\n"
    assert csv_cell("x;=cmd|' /C calc'!A0;") == "x;'=cmd|' /C calc'!A0;"
    assert csv_cell("a|@SUM(A1)") == "a|'@SUM(A1)"
    assert csv_cell("x;\t=1") == "x;'\t'=1"
    assert csv_cell('x; "=1+1"') == 'x; "\'=1+1"'
    for cell in EVIL:
        assert _live_parts(cell), cell  # the helper sees the danger
        assert _live_parts(csv_cell(cell)) == [], (cell, csv_cell(cell))
    for fine in ["-0.5", "-0,521; -0,521; 0,000", "-1/2", "0,5;-0,25", "a, b", "x=1",
                 "158 133; 113 108; 128"]:  # fmt: skip
        assert csv_cell(fine) == fine


@pytest.mark.parametrize("dialect", ["en", "de"])
def test_semicolon_formula_cells_inert_in_both_dialects(tmp_path: Path, run, dialect) -> None:
    evil_id = "x;=cmd|' /C calc'!A0;"
    src = _answers(tmp_path, [(evil_id, "mipmap", "1;=HYPERLINK(\"http://e.invalid\")"),
                              ("anna", "mipmap", MIPMAP_OK)])  # fmt: skip
    out = tmp_path / "r.csv"
    res = run("grade", str(src), "--sheet", str(SLIDES), "--out", str(out), "--no-summary",
              "--csv-dialect", dialect)  # fmt: skip
    assert res.exit_code == 0, res.output
    for p in (out, Path(f"{out}.students.csv"), Path(f"{out}.items.csv")):
        raw = p.read_text(encoding="utf-8")
        assert raw.startswith("\ufeff") == (dialect == "de")
        for line in raw.lstrip("\ufeff").splitlines():
            for cell in next(csv.reader([line], delimiter=";" if dialect == "de" else ",")):
                assert _live_parts(cell) == [], (p.name, cell)
            assert _live_parts(line) == [], (p.name, line)  # split by a foreign dialect
    delim = ";" if dialect == "de" else ","
    with open(out, encoding="utf-8-sig", newline="") as f:
        rows = list(csv.DictReader(f, delimiter=delim))
    assert rows[0]["student"] == "x;'=cmd|' /C calc'!A0;"
    assert rows[0]["answer"] == '1;\'=HYPERLINK("http://e.invalid")'


@pytest.mark.usefixtures("english")
def test_german_dialect_decimal_comma(tmp_path: Path, run) -> None:
    # mipmap: one right (1), one wrong (0), one unparseable (0): mean over n = 1/3, over
    # graded = 1/2; anna's best is 1, ben's 0 → the scores 1 and 0
    src = _answers(tmp_path, [("anna", "mipmap", MIPMAP_OK), ("ben", "mipmap", "1 2; 3 4; 5"),
                              ("ben", "mipmap", "zzz")])  # fmt: skip
    out = tmp_path / "r.csv"
    res = run("grade", str(src), "--sheet", str(SLIDES), "--out", str(out), "--no-summary",
              "--csv-dialect", "de")  # fmt: skip
    assert res.exit_code == 0, res.output
    with open(f"{out}.items.csv", encoding="utf-8-sig", newline="") as f:
        items = {r["exercise"]: r for r in csv.DictReader(f, delimiter=";")}
    assert (items["mipmap"]["mean_score"], items["mipmap"]["mean_graded"]) == ("0,3333", "0,5")
    res = run("grade", str(src), "--sheet", str(SLIDES), "--out", str(tmp_path / "r.json"),
              "--csv-dialect", "de")  # fmt: skip
    assert res.exit_code == 2 and "--csv-dialect applies to a CSV report only" in res.output


# ---------------------------------------------------------------------------------------------
# totals: every roster student, ids after NFC
# ---------------------------------------------------------------------------------------------
ZOE_NFC = "Zo\u00eb Wei\u00df"
ZOE_NFD = "Zoe\u0308 Wei\u00df"


def _roster_sheet(tmp_path: Path, students: list[str]) -> Path:
    own = replace(generate("mipmap", 1, ex_id="mip"), seed=None)
    s = Sheet(title="t", lang="en", exercises=[own], seed=99,
              meta={"per_student": True, "students": students})  # fmt: skip
    p = tmp_path / "roster.toml"
    p.write_text(dump_sheet(s), encoding="utf-8")
    return p


def test_absent_roster_students_appear_with_zeros(tmp_path: Path) -> None:
    sheet = load_sheet(_roster_sheet(tmp_path, ["anna", "bob", "carl"]))
    src = _answers(tmp_path, [("anna", "mip", "zzz")])
    s = grade_file(src, sheet, tmp_path / "r.csv")
    with open(tmp_path / "r.csv.students.csv", encoding="utf-8", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[1:] == [
        ["anna", "1", "0", "0", "0", "0", "1", "0", "0", "1", "0", ""],
        ["bob", "0", "0", "0", "0", "0", "0", "0", "0", "0", "0", ""],
        ["carl", "0", "0", "0", "0", "0", "0", "0", "0", "0", "0", ""],
    ]
    assert s.students == 3


def test_decomposed_name_matches_the_roster(tmp_path: Path) -> None:
    assert ZOE_NFC != ZOE_NFD and unicodedata.normalize("NFC", ZOE_NFD) == ZOE_NFC
    sheet = load_sheet(_roster_sheet(tmp_path, [ZOE_NFC, "anna"]))
    ok = get_kind("mipmap").expected(resolve_variant(sheet, ZOE_NFC, "mip").params)
    src = _answers(tmp_path, [(ZOE_NFD, "mip", ok.canonical("en")),
                              (ZOE_NFC, "mip", "zzz")])  # fmt: skip
    s = grade_file(src, sheet, tmp_path / "r.csv")
    with open(tmp_path / "r.csv", encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [(r["status"], r["verdict"]) for r in rows] == [
        ("graded", "correct"),
        ("unparseable", "unparseable"),
    ]
    assert rows[0]["student"] == ZOE_NFD  # the report keeps what was written
    with open(tmp_path / "r.csv.students.csv", encoding="utf-8", newline="") as f:
        totals = list(csv.DictReader(f))
    assert [(t["student"], t["rows"], t["score"]) for t in totals] == [
        (ZOE_NFC, "2", "1"),
        ("anna", "0", "0"),
    ]
    notes = [n for n in s.notices if "Unicode" in n]
    assert len(notes) == 1 and "Zoe\\u0308" in notes[0], s.notices


def test_roster_ids_are_nfc_and_nfc_duplicates_refused() -> None:
    assert parse_roster(f"student\n{ZOE_NFD}\n") == [ZOE_NFC]
    with pytest.raises(RosterError, match="line 3: .*already on line 2 .*another Unicode form"):
        parse_roster(f"student\n{ZOE_NFC}\n{ZOE_NFD}\n")


# ---------------------------------------------------------------------------------------------
# roster encodings
# ---------------------------------------------------------------------------------------------
def test_roster_encodings_like_answers(tmp_path: Path) -> None:
    p = tmp_path / "r.csv"
    p.write_bytes("name;student\nM\u00fcller;m\u00fcller\nWei\u00df;wei\u00df\n".encode("cp1252"))
    notes: list[str] = []
    assert read_roster(p, notices=notes) == ["m\u00fcller", "wei\u00df"]
    assert notes == ["r.csv is not UTF-8; read as Windows-1252 (cp1252)"]
    p.write_bytes(b"\xef\xbb\xbfstudent\r\nZo\xc3\xab\r\n")  # UTF-8 with a BOM, CRLF
    assert read_roster(p) == ["Zo\u00eb"]
    p.write_bytes("student\nZo\u00eb\n".encode("utf-16"))
    assert read_roster(p) == ["Zo\u00eb"]
    p.write_bytes(b"student\nanna\nbad\x81x\n")  # 0x81 is in no Windows-1252 character
    with pytest.raises(RosterError, match="line 3: byte 4 .*0x81"):
        read_roster(p)
    p.write_bytes(b"student\nZo\xc3\xab\nM\xfcller\n")  # UTF-8, and one line that is not
    with pytest.raises(RosterError, match="line 3: byte 2 is not UTF-8, though line 2 is"):
        read_roster(p)


@pytest.mark.usefixtures("english")
def test_sheet_roster_in_cp1252_from_the_command_line(tmp_path: Path, run) -> None:
    roster = tmp_path / "students.csv"
    roster.write_bytes("student\nm\u00fcller\nanna\n".encode("cp1252"))
    res = run("sheet", "--kind", "mipmap", "--seed", "7", "--roster", str(roster), "-o",
              str(tmp_path / "w.toml"), "--no-secret", "--solutions-dir",
              str(tmp_path / "sol"))  # fmt: skip
    assert res.exit_code == 0, res.output
    assert "read as Windows-1252" in res.stderr
    sheet = load_sheet(tmp_path / "w.toml")
    assert list(sheet.meta["students"]) == ["m\u00fcller", "anna"]


@pytest.mark.usefixtures("english")
def test_sheet_decoding_error_names_line_and_byte(tmp_path: Path, run) -> None:
    p = tmp_path / "s.toml"
    p.write_bytes(b'title = "W"\nlang = "de"\n# W\xfcrfel\n')  # line 3, byte 4: 0xfc
    res = run("solve", str(p))
    _one_line_error(res, "s.toml:3: byte 4 of the line is not UTF-8 (0xfc)")


@pytest.mark.usefixtures("english")
def test_sheet_checks_its_key_before_the_work(tmp_path: Path, run) -> None:
    sol = tmp_path / "sol"
    sol.mkdir()
    (sol / "w.key.json").write_text("{}")  # a key left from an earlier sheet
    res = run("sheet", "--kind", "mipmap", "--seed", "7", "-o", str(tmp_path / "w.toml"),
              "--no-secret", "--solutions-dir", str(sol))  # fmt: skip
    _one_line_error(res, "w.key.json exists; use --force")
    assert not (tmp_path / "w.toml").exists() and (sol / "w.key.json").read_text() == "{}"


@pytest.mark.parametrize("overwrite", [False, True])
def test_a_fileset_of_more_files_than_it_keeps_open(tmp_path: Path, monkeypatch, overwrite) -> None:
    """Beyond MAX_OPEN open temporary files, write() syncs, names and closes each file: the
    set still appears whole on commit, and nothing of it on discard (no temporary left)."""
    import cgtutor.fsutil as fsutil

    monkeypatch.setattr(fsutil, "MAX_OPEN", 2)
    (tmp_path / "f3.txt").write_text("old\n", encoding="utf-8")
    with FileSet(overwrite=overwrite) as fs:
        for n in range(6):
            fs.write(tmp_path / "sub" / f"f{n}.txt", f"{n}\n", make_parents=True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f3.txt"]  # discarded: nothing new
    if not overwrite:
        (tmp_path / "f3.txt").unlink()
    with FileSet(overwrite=overwrite) as fs:
        for n in range(6):
            fs.write(tmp_path / f"f{n}.txt", f"{n}\n")
        closed = [e.file.closed for e in fs.entries]
        fs.commit()
    assert closed == [False, False, True, True, True, True]
    assert [(tmp_path / f"f{n}.txt").read_text(encoding="utf-8") for n in range(6)] == [
        f"{n}\n" for n in range(6)
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"f{n}.txt" for n in range(6)]


def test_a_roster_sheet_needs_fewer_open_files_than_it_writes(tmp_path: Path) -> None:
    """A course writes a handout, a record and pictures per student: more files than a
    process may have open (often 1,024). Under a limit of 256 descriptors, 150 students."""
    import subprocess
    import sys

    roster = tmp_path / "r.csv"
    roster.write_text("student\n" + "".join(f"s{n:03d}\n" for n in range(150)), encoding="utf-8")
    code = (
        "import resource, sys; resource.setrlimit(resource.RLIMIT_NOFILE, (256, 256)); "
        "from cgtutor.cli import main; sys.argv = ['cgtutor'] + sys.argv[1:]; main()"
    )
    cmd = [sys.executable, "-c", code, "sheet", "--kind", "mipmap", "--kind", "mesh-count",
           "--roster", str(roster), "--seed", "3", "-o", str(tmp_path / "c" / "c.toml"),
           "--solutions-dir", str(tmp_path / "sol"), "--no-secret"]  # fmt: skip
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    files = [q for q in tmp_path.rglob("*") if q.is_file()]
    assert len(files) > 256 + 150
    assert not [q for q in files if q.name.endswith(".tmp")]
