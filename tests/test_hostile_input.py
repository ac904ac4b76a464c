"""Nothing lost, nothing injected: hostile text and files through the real command line.

One test (or one parametrized case) per reproduction: rich markup and terminal control
characters from sheets and answers, the TOML writer's escaping, resources without bounds
(viewports, shininess, file sizes, pipes and devices, exercise counts, nesting), errors that
are not bugs (the operating system's, memory, seeds, numbers that cannot be written back,
thousands separators) and Ctrl-C. The limits are stated in docs/security.md.
"""

from __future__ import annotations

import errno
import io
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cgtutor.answers import parse_answer, visible
from cgtutor.errors import AnswerFormatError, SheetError
from cgtutor.sheets.files import MAX_SHEET_BYTES
from cgtutor.sheets.sheet import (
    MAX_EXERCISES,
    MAX_STUDENTS,
    Exercise,
    Sheet,
    dump_sheet,
    load_sheet,
    parse_sheet,
)

#: Characters that must never reach a terminal raw: ESC, BEL, DEL, C1 CSI and NEL, the bidi
#: overrides and isolates, a zero-width space.
HIDDEN = "\x1b\x07\x7f\x9b\x85\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069\u200b"
MARKUP_TITLE = "x [/foo] y [link=http://evil.example]click[/link] [bold]b"
MIPMAP = 'kind = "mipmap"\nchannel = [[1, 2], [3, 4]]\n'


def _sheet(tmp_path: Path, body: str, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(body, "utf-8")
    return p


def _one_line(res) -> None:
    assert res.stderr.count("\n") == 1, res.stderr
    assert "Traceback" not in res.output


# ------------------------------------------------------------------------------------------
# Rich markup and terminal control
# ------------------------------------------------------------------------------------------


def test_markup_in_title_and_id_is_shown_as_written(tmp_path, monkeypatch, run):
    # was: `x [/foo] y` → exit 3 MarkupError; `[link=…]` printed a clickable link
    monkeypatch.chdir(tmp_path)
    ex_id = "[link=http://e]e[/link]"
    _sheet(
        tmp_path, f'title = "{MARKUP_TITLE}"\nlang = "en"\n[[exercise]]\nid = "{ex_id}"\n{MIPMAP}'
    )
    res = run("solve", "s.toml")
    assert res.exit_code == 0, res.output
    assert MARKUP_TITLE in res.stdout
    res = run("show", f"s.toml#{ex_id}")
    assert res.exit_code == 0, res.output
    assert ex_id in res.stdout


def test_render_on_a_terminal_makes_no_links_and_no_raw_controls():
    from rich.console import Console

    from cgtutor.cli import render
    from cgtutor.kinds.base import Figure, Statement

    out = io.StringIO()
    con = Console(file=out, force_terminal=True, width=200, color_system="truecolor")
    fig = Figure("table", {"header": ["[link=http://e]h[/link]"], "rows": [["\x1b[2J[red]"]]})
    st_ = Statement(text=f"body [link=http://e]x[/link] {HIDDEN}", figures=(fig,),
                    answer_format="[/nope]")  # fmt: skip
    render.statement(con, f"t [/x]{HIDDEN}", "[link=http://e]ref[/link]", st_)
    render.heading(con, MARKUP_TITLE + HIDDEN)
    text = out.getvalue()
    assert "\x1b]8;" not in text  # no OSC 8 hyperlink
    assert "[link=http://e]ref[/link]" in text and "[/nope]" in text
    assert not any(ch in text for ch in HIDDEN.replace("\x1b", "")), repr(text)
    assert "\\x1b[2J" in text and "\x1b[2J" not in text  # rich's own colours use ESC, not this


@pytest.mark.parametrize("ref", ["wrap@1", "texture-mapping@2"])
@pytest.mark.parametrize("ch", list(HIDDEN))
def test_token_answers_echo_controls_as_escapes(ref, ch, run):
    # was: `cgtutor check wrap@1 $'1 \x1bc2'` reset the terminal (the token echoed raw)
    for as_json in ((), ("--json",)):
        res = run("check", ref, f"1 x{ch}c2", "--lang", "en", *as_json)
        assert res.exit_code in (1, 2), res.output
        assert ch not in res.output, (ch, res.output)


def test_visible_keeps_ordinary_text():
    assert visible("0,5; 1 ½ – äöü π √2 \u00a0") == "0,5; 1 ½ – äöü π √2 \u00a0"
    assert visible("a\x1bb\u202ec\udcff\n", keep="\n") == "a\\x1bb\\u202ec\\udcff\n"
    assert visible("\U000e0041") == "\\U000e0041"  # a tag character (invisible)


def test_json_output_escapes_controls_and_keeps_the_data(run):
    import json

    answer = "1 \x9b\u202e\u2028x"
    res = run("check", "wrap@1", answer, "--json")
    assert res.exit_code == 2
    assert not any(ch in res.stdout for ch in "\x9b\u202e\u2028")
    assert json.loads(res.stdout)["answer"] == answer


# ------------------------------------------------------------------------------------------
# TOML written by `cgtutor sheet` reads back
# ------------------------------------------------------------------------------------------


def test_sheet_with_del_and_escape_in_title_reads_back(tmp_path, run):
    # was: a DEL (U+007F) from --title was written raw and the sheet could not be read back
    title = 'a\x7fb\x1b[31m "q" \\ \u202e \x85 \x00 \t\n end'
    out = tmp_path / "w.toml"
    res = run("sheet", "--kind", "mipmap", "--seed", "1", "--title", title, "-o", str(out),
              "--solutions-dir", str(tmp_path / "sol"))  # fmt: skip
    assert res.exit_code == 0, res.output
    raw = out.read_text("utf-8")
    assert not any(ch in raw for ch in "\x7f\x1b\x85\u202e\x00"), raw
    assert load_sheet(out).title == title
    assert run("show", f"{out}#mipmap-1").exit_code == 0


_ID_TEXT = st.text(min_size=1, max_size=40).filter(
    lambda s: s.strip() and "#" not in s and "\x00" not in s
)


@settings(deadline=None, max_examples=150)
@given(title=st.text(max_size=60), ex_id=_ID_TEXT, note=st.text(max_size=30),
       key=st.text(min_size=1, max_size=12))  # fmt: skip
def test_toml_round_trip_of_any_text(title, ex_id, note, key):
    if key in ("title", "lang", "language", "seed", "exercise", "students"):
        key += "_"
    ex = Exercise(id=ex_id, kind="mipmap", params={"channel": [[1, 2], [3, 4]]}, lang="en",
                  student=note or None)  # fmt: skip
    sheet = Sheet(title=title, lang="en", exercises=[ex], meta={key: note, "list": [note, title]})
    back = parse_sheet(dump_sheet(sheet, header=title), file="s.toml")
    assert back.title == title
    assert back.meta == {key: note, "list": [note, title]}
    assert [(e.id, e.student) for e in back.exercises] == [(ex_id, note or None)]


def test_text_that_is_not_unicode_is_refused_with_the_field(tmp_path, run):
    # was: a non-UTF-8 --title (a lone surrogate) → Internal error (UnicodeEncodeError), exit 3
    res = run("sheet", "--kind", "mipmap", "--seed", "1", "--title", "a\udcffb",
              "-o", str(tmp_path / "w.toml"), "--solutions-dir", str(tmp_path / "sol"))  # fmt: skip
    assert res.exit_code == 2, res.output
    assert "Feld „title“" in res.stderr and "U+DCFF, ein einzelnes Surrogat" in res.stderr
    _one_line(res)
    en = run("sheet", "--kind", "mipmap", "--seed", "1", "--title", "a\udcffb", "--lang", "en",
             "-o", str(tmp_path / "w.toml"), "--solutions-dir", str(tmp_path / "sol"))  # fmt: skip
    assert "field 'title'" in en.stderr and "U+DCFF, a lone surrogate" in en.stderr
    # refused before anything is written, the course secret included
    assert sorted(p.name for p in tmp_path.iterdir()) == []
    # and a TOML escape of a surrogate is refused at load with the place
    with pytest.raises(SheetError, match=r"s\.toml:1:"):
        parse_sheet('title = "\\udcff"\n[[exercise]]\nid = "a"\n' + MIPMAP, file="s.toml")


# ------------------------------------------------------------------------------------------
# Resources without bounds
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("body", "field", "limit"),
    [
        # was: 4096 × 4096 → a 554 MB GIFT export, `solve` 639 s printing 50 MB
        ('kind = "shading-count"\ntriangle = [[0, 0], [4096, 0], [0, 4096]]\n'
         "viewport = [4096, 4096]", "viewport[0]", "64"),
        # was: m = 9999.99 with a reflectance ≠ 1 → the exact solution ran for minutes
        ('kind = "specular"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nobserver = [0, 1, 1]\n'
         'lights = [{ position = [1, 1, 1], color = [1, 1, 1] }]\n'
         'reflectance = { specular = [1, "1/3", 1] }\nshininess = "9999.99"', "shininess",
         "128"),
        ('kind = "diffuse"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n'
         "lights = [" + ", ".join(["{ position = [1, 1, 1], color = [1, 1, 1] }"] * 9) + "]\n"
         "reflectance = { diffuse = [1, 1, 1] }", "lights", "8"),
        ('kind = "mipmap"\nchannel = ' + str([[1] * 512] * 512), "channel", "256"),
    ],
)  # fmt: skip
def test_sizes_that_drive_output_are_bounded(body, field, limit):
    with pytest.raises(SheetError) as err:
        parse_sheet(f'title = "t"\n[[exercise]]\nid = "e"\n{body}\n', file="s.toml")
    msg = str(err.value)
    assert f"field '{field}'" in msg and limit in msg, msg


def test_the_largest_shading_count_exercise_stays_small(tmp_path, run):
    p = _sheet(tmp_path, 'title = "t"\n[[exercise]]\nid = "e"\nkind = "shading-count"\n'
               "triangle = [[0, 0], [64, 0], [0, 64]]\nviewport = [64, 64]\n")  # fmt: skip
    for args in (("solve", str(p)), ("show", f"{p}#e"), ("export", str(p), "--format", "gift"),
                 ("export", str(p), "--format", "json")):  # fmt: skip
        start = time.perf_counter()
        res = run(*args)
        assert res.exit_code == 0, res.output
        assert len(res.stdout.encode()) < 1_000_000, (args, len(res.stdout))
        assert time.perf_counter() - start < 10, args


@pytest.mark.usefixtures("english")
def test_a_large_sheet_is_refused_before_it_is_read(tmp_path, run):
    # was: a 33 MB sheet parsed for 188 s before anything refused it
    big = tmp_path / "big.toml"
    with big.open("wb") as f:
        f.truncate(MAX_SHEET_BYTES + 1)  # sparse: nothing to read, only to refuse
    start = time.perf_counter()
    res = run("check", f"{big}#e", "1")
    assert time.perf_counter() - start < 2
    assert res.exit_code == 2 and "too large" in res.stderr and "4 MiB" in res.stderr
    _one_line(res)


def _run_cli_process(*args: str, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "cgtutor", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        stdin=subprocess.DEVNULL,
    )


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes are POSIX")
@pytest.mark.usefixtures("english")
def test_pipes_and_devices_are_refused_without_reading(tmp_path):
    # was: `check /dev/zero#e 1` grew to 24 GB; a FIFO as sheet or roster hung forever
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    cases = [("check", f"{fifo}#e", "1"), ("export", str(fifo), "--format", "json"),
             ("sheet", "--kind", "mipmap", "--seed", "1", "--roster", str(fifo),
              "-o", str(tmp_path / "w.toml"))]  # fmt: skip
    if os.path.exists("/dev/zero"):
        cases.append(("check", "/dev/zero#e", "1"))
    for args in cases:
        res = _run_cli_process(*args, timeout=30)
        assert res.returncode == 2, (args, res.stderr)
        assert "not a" in res.stderr and res.stderr.count("\n") == 1, res.stderr


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes are POSIX")
def test_roster_reader_refuses_a_pipe(tmp_path):
    from cgtutor.outputs.problemsets import RosterError, read_roster

    fifo = tmp_path / "r.csv"
    os.mkfifo(fifo)
    with pytest.raises(RosterError, match="named pipe"):
        read_roster(fifo)  # opened without blocking: no writer is needed to refuse it


def test_too_many_exercises_are_refused_before_validation():
    # was: 100,000 exercises (or 20,000 per-student entries) took over a minute
    tables = "".join(
        f'[[exercise]]\nid = "e{i}"\nkind = "nope"\n' for i in range(MAX_EXERCISES + 1)
    )
    start = time.perf_counter()
    with pytest.raises(SheetError, match="at most 1,000"):
        parse_sheet('title = "t"\n' + tables, file="s.toml")
    personal = "".join(
        f'[[exercise]]\nid = "e"\nstudent = "s{i}"\nkind = "nope"\n' for i in range(10_001)
    )
    with pytest.raises(SheetError, match="per-student .* at most 10,000"):
        parse_sheet('title = "t"\n' + personal, file="s.toml")
    students = ", ".join(f'"s{i}"' for i in range(MAX_STUDENTS + 1))
    with pytest.raises(SheetError, match="field 'students'"):
        parse_sheet(f'title = "t"\nseed = 1\nper_student = true\nstudents = [{students}]\n'
                    f'[[exercise]]\nid = "e"\n{MIPMAP}', file="s.toml")  # fmt: skip
    assert time.perf_counter() - start < 10


@pytest.mark.usefixtures("english")
def test_deep_nesting_is_a_clear_error(tmp_path, run):
    # was: TOML nested 5,000 deep → RecursionError, exit 3
    p = _sheet(tmp_path, "x = " + "[" * 5000 + "]" * 5000 + "\n")
    res = run("check", f"{p}#e", "1")
    assert res.exit_code == 2 and "nested too deeply" in res.stderr
    _one_line(res)


# ------------------------------------------------------------------------------------------
# Errors that are not bugs
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("code", "reason"),
    [(errno.ENOSPC, "Kein Platz mehr auf dem Gerät"),
     (errno.EROFS, "Das Dateisystem ist schreibgeschützt"), (errno.EACCES, "Keine Berechtigung")],
)  # fmt: skip
def test_operating_system_errors_are_one_line(code, reason, tmp_path, monkeypatch, run):
    # was: Internal error (OSError) … This is a bug in cgtutor; please report it at <no such site>
    import cgtutor.fsutil

    def fail(path, *a, **k):
        raise OSError(code, os.strerror(code), str(path))

    monkeypatch.setattr(cgtutor.fsutil, "atomic_write", fail)
    out = tmp_path / "n.toml"
    res = run("new", "mipmap", "--seed", "1", "-o", str(out))
    assert res.exit_code == 2, res.output
    assert res.stderr == f"Fehler: {out}: {reason}\n"
    res = run("new", "mipmap", "--seed", "1", "-o", str(out), "--lang", "en")
    assert res.stderr == f"Error: {out}: {os.strerror(code)}\n"


def test_output_through_a_file_is_one_line(tmp_path, run):
    (tmp_path / "f").write_text("x", "utf-8")
    res = run("new", "mipmap", "--seed", "1", "-o", str(tmp_path / "f" / "n.toml"))
    assert res.exit_code == 2 and res.stderr.startswith(("Fehler: ", "Error: "))
    assert "Fehler in cgtutor" not in res.stderr and "bug" not in res.stderr
    _one_line(res)


def test_a_full_standard_output_is_one_line(monkeypatch, run):
    import cgtutor.cli.exercise

    def full(text):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(cgtutor.cli.exercise, "json_text", full)
    res = run("solve", "slides#mipmap", "--format", "json")
    assert res.exit_code == 2 and res.stderr == "Fehler: Kein Platz mehr auf dem Gerät\n"


def test_memory_error_is_one_line(monkeypatch, run):
    import cgtutor.sheets.refs

    def exhausted(*a, **k):
        raise MemoryError

    monkeypatch.setattr(cgtutor.sheets.refs, "resolve", exhausted)
    res = run("show", "slides#mipmap")
    assert res.exit_code == 2
    assert res.stderr == "Fehler: Der Speicher reicht nicht für „cgtutor show“.\n"
    res = run("show", "slides#mipmap", "--lang", "en")
    assert res.stderr == "Error: out of memory while running 'cgtutor show'.\n"


def test_internal_error_names_no_invented_address(monkeypatch, run):
    import cgtutor.sheets.refs

    def boom(*a, **k):
        raise RuntimeError("kaputt \x1b[2J")

    monkeypatch.setattr(cgtutor.sheets.refs, "resolve", boom)
    res = run("show", "slides#mipmap")
    assert res.exit_code == 3
    assert "http" not in res.stderr and "\x1b" not in res.stderr
    assert "Das ist ein Fehler in cgtutor (mit --debug zeigt cgtutor die Aufrufliste)" in res.stderr
    _one_line(res)


@pytest.mark.parametrize("ref", ["mipmap@²", "mipmap@٣", "mipmap@１", "mipmap@-1"])
@pytest.mark.usefixtures("english")
def test_seeds_are_ascii_digits(ref, run):
    # was: `check mipmap@²` → Internal error (ValueError); `mipmap@٣` was accepted as seed 3
    res = run("check", ref, "1")
    assert res.exit_code == 2 and "the seed must be a whole number" in res.stderr
    _one_line(res)


@pytest.mark.parametrize("seed", ["٣", "１", "+7", "7_0", "-1", "9223372036854775808", "0x1"])
@pytest.mark.parametrize("cmd", ["new", "practice", "sheet"])
@pytest.mark.usefixtures("english")
def test_seed_options_are_ascii_digits(seed, cmd, run):
    # was: `cgtutor new mipmap --seed ٣` made mipmap@3 (click's int() takes Unicode digits)
    args = {"new": ("new", "mipmap"), "practice": ("practice", "mipmap"),
            "sheet": ("sheet", "--kind", "mipmap")}[cmd]  # fmt: skip
    res = run(*args, "--seed", seed, input="q\n")
    assert res.exit_code == 2 and "is not a whole number from 0 to" in res.stderr, res.output


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ('kind = "texcoord"\ntriangle = [[0, 0], [4, 0], [0, 4]]\n'
         "uv = [[0, 0], [1, 0], [5e-324, 1]]\npoint = [1, 2]", "uv[2][0]"),
        ('kind = "texcoord"\ntriangle = [[0, 0], [4, 0], [0, 4]]\n'
         "uv = [[0, 0], [1, 0], [0, 1]]\npoint = [1, 2]\ntolerance = { absolute = 1e-300 }",
         "tolerance.absolute"),
        ('kind = "diffuse"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n'
         "lights = [{ position = [1, 1, 9], color = [1, 1, 1] }]\n"
         "reflectance = { diffuse = [1e-200, 1, 1] }", "reflectance.diffuse[0]"),
    ],
)  # fmt: skip
@pytest.mark.usefixtures("english")
def test_numbers_that_cannot_be_written_back_are_refused_at_load(body, field, tmp_path, run):
    # was: every command failed with "The number cannot be written with at most 60 digits."
    p = _sheet(tmp_path, f'title = "t"\n[[exercise]]\nid = "e"\n{body}\n')
    for args in (("show", f"{p}#e"), ("export", str(p), "--format", "gift")):
        res = run(*args)
        assert res.exit_code == 2, res.output
        assert f"{p}, exercise 'e', field '{field}'" in res.stderr, res.stderr
        _one_line(res)


@pytest.mark.parametrize(
    ("text", "count", "lang"),
    [("1,000.5", 1, None), ("1,000.5", None, "de"), ("16,384", 1, "en"),
     ("1,000,000", 1, "en"), ("2, 1,000.25", 2, None)],
)  # fmt: skip
def test_thousands_separators_are_refused_as_ambiguous(text, count, lang):
    # was: `1,000.5` read as the two values 1 and 0.5, `16,384` as 16.384 in English
    with pytest.raises(AnswerFormatError) as err:
        parse_answer(text, expected_count=count, lang=lang)
    assert "thousands separator" in str(err.value)
    assert "Tausendertrennzeichen" in err.value.localized("de")
    assert err.value.position is not None and text[err.value.position] == ","


@pytest.mark.parametrize(
    ("text", "count", "lang", "want"),
    [("16,384", 1, "de", ["2048/125"]), ("1,234", 1, None, ["617/500"]),
     ("0,707", 1, "en", ["707/1000"]), ("159,160,157,156", 4, "en", ["159", "160", "157", "156"]),
     ("1.5,2", None, None, ["3/2", "2"]), ("158,25 133,25; 128,125", 3, None,
      ["633/4", "533/4", "1025/8"])],
)  # fmt: skip
def test_readings_that_stay(text, count, lang, want):
    values = parse_answer(text, expected_count=count, lang=lang).values
    assert [str(v.exact) for v in values] == want


def test_practice_with_standard_input_closed_ends_cleanly():
    # was: `cgtutor practice <&-` → Internal error (RuntimeError: lost sys.stdin), exit 3
    if os.name != "posix":
        pytest.skip("closing a child's standard input is POSIX")
    res = subprocess.run(
        [sys.executable, "-m", "cgtutor", "practice", "--count", "1", "--seed", "1"],
        capture_output=True,
        text=True,
        timeout=60,
        preexec_fn=lambda: os.close(0),  # noqa: PLW1509 - only closes the child's stdin
    )
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr and "Internal error" not in res.stderr


# ------------------------------------------------------------------------------------------
# Ctrl-C
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("target", "args"),
    [
        ("cgtutor.outputs.problemsets.build_sheet", ("sheet", "--kind", "mipmap", "--seed", "1",
                                                     "-o", "{tmp}/w.toml")),
        ("cgtutor.outputs.export.write_export", ("export", "{root}/exercises/slides.toml",
                                                 "--format", "gift")),
        ("cgtutor.sheets.refs.resolve", ("solve", "slides#mipmap")),
        ("cgtutor.sheets.sheet.load_sheet", ("solve", "{root}/exercises/slides.toml")),
        ("cgtutor.sheets.refs.resolve", ("check", "slides#mipmap", "1")),
        ("cgtutor.sheets.refs.resolve", ("show", "slides#mipmap")),
        ("cgtutor.cli.bench.run_bench", ("bench",)),
    ],
)  # fmt: skip
def test_ctrl_c_is_one_line_and_status_130(target, args, tmp_path, monkeypatch, run):
    import importlib

    module, _, name = target.rpartition(".")

    def interrupt(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(importlib.import_module(module), name, interrupt)
    root = Path(__file__).resolve().parents[1]
    res = run(*(a.format(tmp=tmp_path, root=root) for a in args))
    assert res.exit_code == 130, res.output
    assert res.stderr == "Unterbrochen.\n"
    assert res.stdout == ""


def test_a_number_whose_solution_needs_more_than_60_digits_names_the_field(tmp_path):
    """Issue 25: 1/6 + 2^-149 (46 digits over 46) as a light map's texel colour makes the
    worked solution's products longer than 60 digits: the refusal names file, exercise and
    field, not only "The number cannot be written with at most 60 digits."."""
    from fractions import Fraction

    x = Fraction(1, 6) + Fraction(1, 2**149)
    sheet = tmp_path / "long.toml"
    sheet.write_text(
        'title = "t"\nlang = "en"\n[[exercise]]\nid = "lm"\nkind = "lightmap"\n'
        f'texel = ["{x.numerator}/{x.denominator}", 0.6, 0.4]\n'
        "lightmap = [[[1, 0.8, 0.6], [0.2, 0.4, 0.2]], [[0.6, 0.6, 1], [0, 0.2, 0.4]]]\n"
        "st = [0.3, 0.6]\n",
        encoding="utf-8",
    )
    with pytest.raises(SheetError) as err:
        load_sheet(sheet)
    e = err.value
    assert (e.file, e.exercise, e.field) == (str(sheet), "lm", "texel[0]"), e
    assert "at most 60 digits" in str(e)
    # the same sheet with a short number loads
    sheet.write_text(sheet.read_text(encoding="utf-8").replace(
        f"{x.numerator}/{x.denominator}", "1/6"), encoding="utf-8")  # fmt: skip
    assert load_sheet(sheet).exercises[0].id == "lm"
