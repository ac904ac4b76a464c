"""Hostile and malformed input through the real command line and the sheet reader.

Every hostile answer of the corpus in tests/test_answers.py is refused by ``cgtutor check``
with exit status 2 and no side effect (no file appears, nothing is run); sheets that do not
validate get a message naming the file, line and column, or the exercise and the field.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

# tests/ is not a package: pytest's default ("prepend") import mode puts tests/ itself on
# sys.path and imports tests/test_answers.py as the module `test_answers`, so this is the same
# module under both `pytest` and `python -m pytest` (`tests.test_answers` is not importable
# under plain `pytest`).
from test_answers import HOSTILE

from cgtutor.errors import SheetError
from cgtutor.sheets.sheet import parse_sheet

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("ref", ["slides#mipmap", "slides#diffus", "slides#texturkoordinaten"])
def test_hostile_answers_exit_2_without_side_effects(ref, tmp_path, monkeypatch, run):
    monkeypatch.chdir(tmp_path)
    canary = tmp_path / "pwned"
    for text in HOSTILE + [
        f"__import__('os').system('touch {canary}')",
        f"open('{canary}', 'w')",
    ]:
        res = run("check", ref, text, "--json")
        assert res.exit_code == 2, (text[:80], res.output[:300])
        assert '"verdict": "unparseable"' in res.stdout
        assert "Traceback" not in res.output
    assert not canary.exists()
    assert sorted(os.listdir(tmp_path)) == []


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ('title = "x"\n[[exercise]\nid = "a"\n', "s.toml:2:"),
        ('title = "x"\nlang = "fr"\n[[exercise]]\nid="a"\nkind="mipmap"\n', "field 'lang'"),
    ],
)
def test_toml_and_header_errors_name_the_place(text, where):
    with pytest.raises(SheetError) as err:
        parse_sheet(text, file="s.toml")
    assert where in str(err.value)


SHEET_ERRORS = [
    # (exercise table body, field named in the message)
    ('kind = "nope"', "field 'kind'"),
    ('kind = "mipmap"\nchannel = [[1, 2, 3], [4, 5, 6], [7, 8, 9]]', "field 'channel'"),
    ('kind = "mipmap"\nchannel = [[1, 2], [3]]', "field 'channel'"),
    ('kind = "diffuse"\npoint = [0, 0, 0]\nnormal = [0, 0, 0]\n'
     'lights = [{ position = [1, 1, 1], color = [1, 1, 1] }]\n'
     'reflectance = { diffuse = [1, 1, 1] }', "field 'normal'"),
    ('kind = "diffuse"\npoint = [0, 0]\nnormal = [0, 0, 1]\n'
     'lights = [{ position = [1, 1, 1], color = [1, 1, 1] }]\n'
     'reflectance = { diffuse = [1, 1, 1] }', "field 'point'"),
    ('kind = "specular"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nobserver = [0, 1, 1]\n'
     'lights = [{ position = [1, 1, 1], color = [1, 1, 1] }]\n'
     'reflectance = { specular = [1, 1, 1] }\nshininess = -2', "field 'shininess'"),
    ('kind = "texcoord"\ntriangle = [[0, 0], [1, 1], [2, 2]]\nuv = [[0, 0], [1, 0], [0, 1]]\n'
     'point = [1, 1]', "field 'triangle'"),
    ('kind = "shading-count"\ntriangle = [[0, 0], [4, 0], [8, 0]]\nviewport = [8, 8]',
     "field 'triangle'"),
    ('kind = "wrap"\nwidth = 4\ncoords = [0.5]\nmodes = ["GL_CLAMP"]', "field 'modes"),
    ('kind = "mipmap"\nchannel = [[1, 2], [3, 4]]\ncolour = 1', "field 'colour'"),
]  # fmt: skip


@pytest.mark.parametrize(("body", "field"), SHEET_ERRORS)
def test_schema_errors_name_exercise_and_field(body, field):
    text = f'title = "t"\n[[exercise]]\nid = "ex1"\n{body}\n'
    with pytest.raises(SheetError) as err:
        parse_sheet(text, file="s.toml")
    msg = str(err.value)
    assert msg.startswith("s.toml, exercise 'ex1', ") or "exercise 'ex1'" in msg, msg
    assert field in msg, msg


def test_duplicate_ids_are_named():
    text = (
        'title = "t"\n'
        '[[exercise]]\nid = "a"\nkind = "mipmap"\nchannel = [[1, 2], [3, 4]]\n'
        '[[exercise]]\nid = "a"\nkind = "mipmap"\nchannel = [[1, 2], [3, 4]]\n'
    )
    with pytest.raises(SheetError, match="exercise 'a', field 'id': is used twice"):
        parse_sheet(text, file="s.toml")


@pytest.mark.usefixtures("english")
def test_bad_sheet_through_cli_is_one_line(tmp_path, run):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'title = "t"\n[[exercise]]\nid = "m"\nkind = "mipmap"\n'
        "channel = [[1, 2, 3], [4, 5, 6], [7, 8, 9]]\n",
        "utf-8",
    )
    res = run("solve", str(bad))
    assert res.exit_code == 2
    assert res.stderr.count("\n") == 1 and "exercise 'm', field 'channel'" in res.stderr
    binary = tmp_path / "junk.toml"
    binary.write_bytes(b"\xff\xfe\x00\x01garbage")
    res = run("solve", str(binary))
    assert res.exit_code == 2 and "is not UTF-8" in res.stderr


def test_grading_survives_a_100_mb_line(tmp_path):
    """A 100 MB line between good rows: the good rows are graded, the long one is reported
    with its line number, and memory stays far below the line's size (streaming)."""
    import csv
    import subprocess
    import sys

    src = tmp_path / "answers.csv"
    with src.open("wb") as f:
        f.write(b"student,exercise,answer\n")
        f.write(b'anna,mipmap,"158 133 / 113 108 / 128"\n')
        f.write(b"bert,mipmap," + b"7" * 100_000_000 + b"\n")
        f.write(b'carl,mipmap,"158 133 / 113 108 / 129"\n')
    sheet = ROOT / "exercises" / "slides.toml"
    out = tmp_path / "report.csv"
    # The child reports its own peak: VmHWM of its own address space (ru_maxrss would carry
    # the forked parent's size across exec, and RUSAGE_CHILDREN counts other children).
    code = (
        "import sys\n"
        "from cgtutor.cli import main\n"
        "code = 0\n"
        "try:\n"
        "    main(sys.argv[1:])\n"
        "except SystemExit as e:\n"
        "    code = e.code\n"
        "hwm = [ln for ln in open('/proc/self/status') if ln.startswith('VmHWM')]\n"
        "print(hwm[0].split()[1] if hwm else -1, file=sys.stderr)\n"
        "sys.exit(code)\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code, "grade", str(src), "--sheet", str(sheet),
         "--out", str(out), "--no-summary"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    peak_kb = int(proc.stderr.strip().splitlines()[-1])
    if peak_kb >= 0:  # Linux: far below the 100 MB line, i.e. the line is never held
        assert peak_kb < 80 * 1024, peak_kb
    with out.open(encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["student"] for r in rows if r["status"] == "graded"] == ["anna", "carl"]
    bad = [r for r in rows if r["status"] == "malformed-row"]
    assert len(bad) == 1 and bad[0]["line"] == "3"
    assert len(rows) == 3
