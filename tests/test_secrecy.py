"""Secrecy by design: what students receive never lets ``cgtutor solve`` rebuild their
exercise; the instructor's files (the sheet and its course secret) do.

A roster sheet is made with the real command line (in process), exported in every
student-facing format, and then: no seed or ``KIND@SEED`` appears in what students receive;
every code printed there solves with the instructor's files and fails without them; check and
grade work for whoever holds the secret; the secret file is private and never printed.
"""

from __future__ import annotations

import csv
import json
import os
import pickle
import re
import shutil
import stat
from pathlib import Path

import pytest

from cgtutor.kinds import get_kind
from cgtutor.outputs import problemsets as ps
from cgtutor.sheets.refs import resolve
from cgtutor.sheets.secret import (
    SECRET_FILE,
    CourseSecret,
    SecretError,
    create_secret_file,
    read_secret,
)
from cgtutor.sheets.sheet import load_sheet, stable_seed
from cgtutor.sheets.variants import (
    SecretRequiredError,
    expand_variants,
    variant_code,
    variant_seed,
)

KINDS = "diffuse,mipmap,wrap"
STUDENTS = ["anna", "bob"]
STUDENT_FACING = ("markdown", "latex", "moodle-xml", "gift")
CODE = re.compile(r"Code ([0-9a-f]{12})")


@pytest.fixture(scope="module")
def course(tmp_path_factory, run) -> dict[str, Path]:
    """A course folder made by ``cgtutor sheet --roster`` and ``cgtutor export``."""
    root = tmp_path_factory.mktemp("course")
    roster = root / "students.csv"
    roster.write_text("student\n" + "\n".join(STUDENTS) + "\n", encoding="utf-8")
    sheet = root / "exercises" / "w2.toml"
    res = run("sheet", "--kind", KINDS, "--seed", "7", "--roster", str(roster), "-o", str(sheet),
              "--solutions-dir", str(root / "solutions"))  # fmt: skip
    assert res.exit_code == 0, res.stderr
    (root / "sheet-command.log").write_text(res.output, encoding="utf-8")  # what it printed
    handout = root / "handout"
    handout.mkdir()
    for fmt in STUDENT_FACING:
        res = run("export", str(sheet), "--format", fmt, "-o", str(handout / f"w2.{fmt}"))
        assert res.exit_code == 0, res.stderr
    return {"root": root, "sheet": sheet, "secret": sheet.parent / SECRET_FILE}


def student_facing(course: dict[str, Path]) -> dict[Path, str]:
    """What students receive: their handouts and the student-facing exports."""
    files = sorted(p for p in (course["sheet"].parent / "w2").rglob("*") if p.is_file())
    files += sorted(p for p in (course["root"] / "handout").rglob("*") if p.is_file())
    return {p: p.read_text("utf-8") for p in files}


def instructor_variants(course: dict[str, Path]) -> list:
    return expand_variants(load_sheet(course["sheet"])).exercises


def test_the_secret_is_private_and_the_sheet_records_only_its_id(course):
    secret_path = course["secret"]
    assert stat.S_IMODE(secret_path.stat().st_mode) == 0o600
    secret = read_secret(secret_path)
    sheet_text = course["sheet"].read_text("utf-8")
    assert f'secret_id = "{secret.id}"' in sheet_text
    key_hex = re.search(r'secret = "([0-9a-f]+)"', secret_path.read_text()).group(1)
    printed = (course["root"] / "sheet-command.log").read_text("utf-8")
    assert secret.id in printed and str(secret_path) in printed  # named, never shown
    for p in course["root"].rglob("*"):
        if p.is_file() and p != secret_path:  # the command's output included
            assert key_hex not in p.read_text("utf-8", errors="replace"), p
    assert key_hex not in repr(secret) and key_hex not in str(secret)
    assert pickle.loads(pickle.dumps(secret)) == secret  # grading workers get it


def test_student_facing_outputs_carry_no_seed_and_no_public_reference(course):
    variants = instructor_variants(course)
    assert {v.student for v in variants} == set(STUDENTS)
    texts = student_facing(course)
    assert {p.suffix for p in texts} >= {".md"} and not any(p.suffix == ".toml" for p in texts)
    for path, text in texts.items():
        assert not re.search(r"[a-z-]+@\d", text), path  # no KIND@SEED
        assert "Seed" not in text and "Variant" not in text, path
        for v in variants:
            assert str(v.seed) not in text, (path, v.id, v.student)
            assert v.variant not in text
    # the codes of every variant are there, and nothing else is named
    codes = {variant_code(v) for v in variants}
    handouts = [t for p, t in texts.items() if p.parent.name == "w2"]
    assert set(CODE.findall("".join(handouts))) == codes
    for p, t in texts.items():
        assert set(CODE.findall(t)) <= codes, p


def test_every_code_solves_with_the_instructors_files_only(course, run, tmp_path):
    sheet = course["sheet"]
    codes = set()
    for text in student_facing(course).values():
        codes |= set(CODE.findall(text))
    by_code = {variant_code(v): v for v in instructor_variants(course)}
    assert codes == set(by_code)
    # with the sheet and the secret next to it
    for code in sorted(codes):
        v = by_code[code]
        res = run("solve", f"{sheet}#{code}", "--format", "json")
        assert res.exit_code == 0, res.stderr
        (entry,) = json.loads(res.stdout)
        assert (entry["id"], entry["student"], entry["seed"]) == (v.id, v.student, v.seed)
        same = run("solve", f"{sheet}#{v.id}", "--student", v.student, "--format", "json")
        assert same.exit_code == 0 and json.loads(same.stdout) == [entry]
    # without the instructor's files: a code alone is no reference, a handout no sheet
    code = sorted(codes)[0]
    assert run("solve", code).exit_code == 2
    handout = next(iter(sorted((sheet.parent / "w2").glob("*.md"))))
    assert run("solve", f"{handout}#{code}").exit_code == 2
    copy = tmp_path / "student" / "w2.toml"  # even a copy of the sheet without its secret
    copy.parent.mkdir()
    shutil.copy(sheet, copy)
    for code in sorted(codes):
        res = run("solve", f"{copy}#{code}")
        assert res.exit_code == 2 and "course secret" in res.stderr, res.stderr
        assert "Traceback" not in res.output
    res = run("solve", f"{copy}#wrap-1", "--student", "anna")
    assert res.exit_code == 2 and "course secret" in res.stderr
    # the secret given explicitly works wherever the sheet is
    res = run("solve", f"{copy}#{code}", "--secret", str(course["secret"]), "--format", "json")
    assert res.exit_code == 0 and json.loads(res.stdout)[0]["seed"] == by_code[code].seed


def test_check_and_grade_work_for_whoever_holds_the_secret(course, run, tmp_path):
    sheet = course["sheet"]
    v = next(x for x in instructor_variants(course) if x.student == "bob" and x.kind == "wrap")
    right = get_kind(v.kind).expected(v.params).canonical("de")
    res = run("check", f"{sheet}#{v.id}", "--student", "bob", right)
    assert res.exit_code == 0, res.output
    res = run("check", f"{sheet}#{variant_code(v)}", right)  # the code from bob's sheet
    assert res.exit_code == 0, res.output
    answers = tmp_path / "answers.csv"
    with answers.open("w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student", "exercise", "answer"])
        w.writerow(["bob", v.id, right])
        w.writerow(["anna", v.id, right])  # anna's variant differs
    report = tmp_path / "report.csv"
    res = run("grade", str(answers), "--sheet", str(sheet), "--no-summary", "--out", str(report))
    assert res.exit_code == 0, res.stderr
    rows = list(csv.DictReader(report.read_text("utf-8").splitlines()))
    assert [r["status"] for r in rows] == ["graded", "graded"]
    assert rows[0]["verdict"] == "correct"
    copy = tmp_path / "w2.toml"
    shutil.copy(sheet, copy)
    res = run("grade", str(answers), "--sheet", str(copy), "--no-summary")
    assert res.exit_code == 2 and "course secret" in res.stderr
    res = run("grade", str(answers), "--sheet", str(copy), "--secret", str(course["secret"]),
              "--no-summary")  # fmt: skip
    assert res.exit_code == 0, res.stderr
    res = run("check", f"{copy}#{v.id}", "--student", "bob", right)
    assert res.exit_code == 2 and "course secret" in res.stderr


def test_regenerating_the_key_needs_the_secret(course, run, tmp_path):
    sheet = course["sheet"]
    res = run("sheet", "--regenerate-key", str(sheet), "--solutions-dir", str(tmp_path / "a"))
    assert res.exit_code == 0, res.stderr
    original = (course["root"] / "solutions" / "w2.key.json").read_text("utf-8")
    assert (tmp_path / "a" / "w2.key.json").read_text("utf-8") == original
    copy = tmp_path / "elsewhere" / "w2.toml"
    copy.parent.mkdir()
    shutil.copy(sheet, copy)
    res = run("sheet", "--regenerate-key", str(copy), "--solutions-dir", str(tmp_path / "b"))
    assert res.exit_code == 2 and "course secret" in res.stderr
    assert not (tmp_path / "b").exists()
    res = run("sheet", "--regenerate-key", str(copy), "--solutions-dir", str(tmp_path / "c"),
              "--secret", str(course["secret"]))  # fmt: skip
    assert res.exit_code == 0, res.stderr
    assert (tmp_path / "c" / "w2.key.json").read_text("utf-8") == original


def test_a_wrong_or_exposed_secret_is_refused(course, tmp_path):
    copy = tmp_path / "w2.toml"
    shutil.copy(course["sheet"], copy)
    other = create_secret_file(tmp_path / SECRET_FILE)  # another course's secret next to it
    with pytest.raises(SecretError, match=f"its id is {other.id}, the sheet needs"):
        resolve(f"{copy}#wrap-1", student="anna")
    os.chmod(tmp_path / SECRET_FILE, 0o644)
    with pytest.raises(SecretError, match="readable by others"):
        read_secret(tmp_path / SECRET_FILE)
    with pytest.raises(SecretError, match="exists already"):
        create_secret_file(tmp_path / SECRET_FILE)


def test_the_secret_is_found_in_a_course_folder_above_the_sheet(tmp_path):
    secret = create_secret_file(tmp_path / SECRET_FILE)
    sheet = ps.build_sheet([ps.KindCount("wrap")], 3, name="w", students=["a"], secret=secret)
    path = tmp_path / "week" / "w.toml"
    path.parent.mkdir()
    path.write_text(ps.dump_sheet(sheet), encoding="utf-8")
    ex, _ = resolve(f"{path}#wrap-1", student="a")
    assert ex.seed == variant_seed(3, "a", "wrap-1", secret) != stable_seed(3, "a", "wrap-1")
    (tmp_path / SECRET_FILE).unlink()
    with pytest.raises(SecretRequiredError, match="give it with --secret FILE"):
        resolve(f"{path}#wrap-1", student="a")


def test_variants_derive_from_the_secret_once(tmp_path):
    a, b = CourseSecret(b"a" * 32), CourseSecret(b"b" * 32)
    assert variant_seed(1, "anna", "x", a) != variant_seed(1, "anna", "x", b)
    assert variant_seed(1, "anna", "x", a) == a.derive("cgtutor-variant", 1, "anna", "x")
    sa = ps.build_sheet([ps.KindCount("wrap")], 1, name="w", students=["anna"], secret=a)
    sb = ps.build_sheet([ps.KindCount("wrap")], 1, name="w", students=["anna"], secret=b)
    (va,), (vb,) = expand_variants(sa).exercises, expand_variants(sb).exercises
    assert va.seed == variant_seed(1, "anna", "wrap-1", a) and va.seed != vb.seed
    assert ps.answer_key(sa)["secret_id"] == a.id


def test_sheets_without_a_secret_keep_working(tmp_path, run):
    sheet = ps.build_sheet([ps.KindCount("wrap")], 5, name="w", students=["anna"])
    assert "secret_id" not in sheet.meta
    (v,) = expand_variants(sheet).exercises
    assert v.seed == stable_seed(5, "anna", "wrap-1")
    out = tmp_path / "pub"
    res = run("sheet", "--kind", "wrap", "--seed", "5", "--no-secret", "-o", str(out / "p.toml"),
              "--solutions-dir", str(out / "solutions"))  # fmt: skip
    assert res.exit_code == 0, res.stderr
    assert not (out / SECRET_FILE).exists()
    assert "secret_id" not in load_sheet(out / "p.toml").meta
    res = run("solve", f"{out / 'p.toml'}#wrap-1")
    assert res.exit_code == 0
    res = run("sheet", "--kind", "wrap", "--no-secret", "--secret", "x", "-o", str(out / "q.toml"))
    assert res.exit_code == 2


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_grade_reads_the_handouts_codes_in_the_exercise_column(course, run, tmp_path, jobs):
    """Students copy the code printed on their handout into the exercise column: it is graded
    as their exercise, counted under that exercise in the item analysis and once per student;
    another student's code is not graded as theirs."""
    sheet = course["sheet"]
    mine = next(x for x in instructor_variants(course) if x.student == "bob" and x.kind == "wrap")
    code = variant_code(mine)
    handout = (sheet.parent / "w2" / "bob.md").read_text("utf-8")
    assert f"Code {code}" in handout  # the code as the student sees it
    right = get_kind(mine.kind).expected(mine.params).canonical("de")
    answers = tmp_path / "answers.csv"
    with answers.open("w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student", "exercise", "answer"])
        w.writerow(["bob", code, right])
        w.writerow(["bob", f"w2#{code.upper()}", right])  # as FILE#CODE, in capitals
        w.writerow(["anna", code, right])  # bob's code in anna's row
        w.writerow(["bob", "0123456789ab", right])  # no code of this sheet
    report = tmp_path / "report.csv"
    res = run("grade", str(answers), "--sheet", str(sheet), "--no-summary", "--out", str(report),
              "--jobs", jobs)  # fmt: skip
    assert res.exit_code == 0, res.stderr
    rows = list(csv.DictReader(report.read_text("utf-8").splitlines()))
    assert [r["status"] for r in rows] == [
        "graded", "graded", "unknown-student", "unknown-exercise",
    ]  # fmt: skip
    assert rows[0]["verdict"] == rows[1]["verdict"] == "correct"
    assert rows[0]["exercise"] == code  # the report keeps what was written
    assert "another person" in rows[2]["feedback"] or "anderen Person" in rows[2]["feedback"]
    items = {r["exercise"]: r for r in csv.DictReader(
        (tmp_path / "report.csv.items.csv").read_text("utf-8").splitlines())}  # fmt: skip
    assert code not in items and items[mine.id]["graded"] == "2"
    students = {r["student"]: r for r in csv.DictReader(
        (tmp_path / "report.csv.students.csv").read_text("utf-8").splitlines())}  # fmt: skip
    assert students["bob"]["exercises"] == "1" and students["bob"]["score"] == "1"
