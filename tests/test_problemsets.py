"""Problem sets: generated sheets, rosters and per-student variants, keys, file safety.

The CLI is run in process through the real entry point (``cgtutor.cli.main``), so exit codes
and the one-line error messages are those a person sees.
"""

from __future__ import annotations

import csv
import importlib.util
import io
import json
from pathlib import Path

import pytest

from cgtutor.errors import CgtutorError, SheetError
from cgtutor.kinds import KIND_MODULES
from cgtutor.outputs import problemsets as ps
from cgtutor.sheets.secret import SECRET_FILE, read_secret
from cgtutor.sheets.sheet import generate, load_sheet, parse_sheet, stable_seed
from cgtutor.sheets.variants import (
    exercise_seed,
    expand_variants,
    redraw_of,
    variant_code,
    variant_seed,
)

ROOT = Path(__file__).resolve().parents[1]
#: The kinds whose module exists (others are being written in parallel).
AVAILABLE = [k for k, mod in KIND_MODULES.items() if importlib.util.find_spec(mod) is not None]
#: Cheap kinds for the CLI tests (fast explain), falling back to whatever exists.
CHEAP = [k for k in ("mipmap", "wrap", "texcoord") if k in AVAILABLE] or AVAILABLE[:1]

#: Student ids that must neither escape the output folder nor overwrite each other.
NASTY_IDS = [
    "../../x",
    "a/b",
    "a\\b",
    "a_b",
    "a\x00b",
    ".",
    "..",
    "...",
    "x" * 190,
    "Zoë",
    "学生-7",
    "ﬁ",
    "fi",
    "CON",
    "con.txt",
    "Anna",
    "anna",
    " spaced ",
    "a\nb",
    "-rf",
    "~root",
    "$HOME",
    "a:b",
    "NUL",
]


def write_roster(
    path: Path,
    ids: list[str],
    *,
    delimiter: str = ",",
    header: str = "student",
    bom: bool = False,
    extra: bool = True,
) -> Path:
    buf = io.StringIO()
    w = csv.writer(buf, delimiter=delimiter)
    w.writerow(["name", header] if extra else [header])
    for n, sid in enumerate(ids):
        w.writerow([f"Person {n}", sid] if extra else [sid])
    path.write_text(("\ufeff" if bom else "") + buf.getvalue(), encoding="utf-8", newline="")
    return path


def all_files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*") if p.is_file())


# ------------------------------------------------------------------------------------------
# kind specs and ids
# ------------------------------------------------------------------------------------------


def test_kind_spec_forms():
    assert ps.parse_kind_spec("mipmap") == ps.KindCount("mipmap", 1)
    assert ps.parse_kind_spec(" mipmap:3 ") == ps.KindCount("mipmap", 3)
    assert ps.parse_kind_specs(["mipmap:2,wrap", "mipmap"]) == [
        ps.KindCount("mipmap", 2),
        ps.KindCount("wrap", 1),
        ps.KindCount("mipmap", 1),
    ]


@pytest.mark.parametrize(
    "bad", ["nokind", "mipmap:0", "mipmap:101", "mipmap:x", "mipmap:-1", "mipmap:"]
)
def test_kind_spec_errors_are_sentences(bad):
    with pytest.raises(CgtutorError) as e:
        ps.parse_kind_spec(bad)
    assert str(e.value).endswith(".") and repr(bad) in str(e.value)


def test_exercise_ids_number_on_when_a_kind_repeats():
    specs = [ps.KindCount("mipmap", 2), ps.KindCount("wrap", 1), ps.KindCount("mipmap", 1)]
    assert ps.exercise_ids(specs) == [
        ("mipmap-1", "mipmap"),
        ("mipmap-2", "mipmap"),
        ("wrap-1", "wrap"),
        ("mipmap-3", "mipmap"),
    ]


# ------------------------------------------------------------------------------------------
# shared sheets
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", AVAILABLE)
def test_shared_sheet_records_seeds_and_round_trips(kind):
    sheet = ps.build_sheet([ps.KindCount(kind, 2)], 11, name="w1", lang="en")
    assert [e.id for e in sheet.exercises] == [f"{kind}-1", f"{kind}-2"]
    for ex in sheet.exercises:
        assert ex.seed == stable_seed(11, ex.id)
        assert ex.params == generate(kind, ex.seed).params
        assert ex.student is None
    back = parse_sheet(ps.dump_sheet(sheet))
    assert back.exercises == sheet.exercises and back.seed == 11
    assert back.meta["kinds"] == [f"{kind}:2"] and back.meta["name"] == "w1"
    assert ps.regenerate(back).exercises == sheet.exercises


def test_build_sheet_refuses_a_bad_language():
    with pytest.raises(CgtutorError):
        ps.build_sheet([ps.KindCount(CHEAP[0])], 1, name="x", lang="fr")


# ------------------------------------------------------------------------------------------
# rosters
# ------------------------------------------------------------------------------------------


def test_roster_bom_semicolons_and_default_column(tmp_path):
    p = tmp_path / "r.csv"
    p.write_bytes("\ufeffName;Student;Mail\nAnna;s1;a@x\n\nBen; s2 ;b@x\n".encode())
    assert ps.read_roster(p) == ["s1", "s2"]  # header match ignores case, ids are stripped


def test_roster_first_column_tabs_and_named_column(tmp_path):
    p = tmp_path / "r.csv"
    p.write_text("matrikel\tname\n111\tAnna\n222\tBen\n", encoding="utf-8")
    assert ps.read_roster(p) == ["111", "222"]
    assert ps.read_roster(p, id_column="NAME") == ["Anna", "Ben"]


def test_roster_errors_name_file_and_line(tmp_path):
    p = tmp_path / "r.csv"
    p.write_text("student,name\ns1,A\n,B\n", encoding="utf-8")
    with pytest.raises(ps.RosterError, match=r"line 3: the student id \(column 1\) is empty"):
        ps.read_roster(p)
    p.write_text("student\ns1\ns2\ns1\n", encoding="utf-8")
    with pytest.raises(ps.RosterError, match=r"line 4: the student id 's1' is already on line 2"):
        ps.read_roster(p)
    with pytest.raises(ps.RosterError, match=r"no column 'id'; the columns are 'student'"):
        ps.read_roster(p, id_column="id")
    p.write_text("student\n", encoding="utf-8")
    with pytest.raises(ps.RosterError, match="no students"):
        ps.read_roster(p)
    p.write_bytes(b"student\nJ\xf6rg\n")  # Windows-1252, as answers files (issue 22)
    assert ps.read_roster(p) == ["J\u00f6rg"]
    p.write_bytes(b"student\nJ\xc3\xb6rg\nJ\xf6rg\n")  # UTF-8 but line 3
    with pytest.raises(ps.RosterError, match="line 3: byte 2 is not UTF-8"):
        ps.read_roster(p)
    p.write_text("student\n" + "x" * 201 + "\n", encoding="utf-8")
    with pytest.raises(ps.RosterError, match="longer than 200"):
        ps.read_roster(p)
    with pytest.raises(ps.RosterError, match="cannot be read"):
        ps.read_roster(tmp_path / "missing.csv")


def test_nasty_ids_survive_the_csv_round_trip(tmp_path):
    p = write_roster(tmp_path / "r.csv", NASTY_IDS, delimiter=";", bom=True)
    assert ps.read_roster(p) == [s.strip() for s in NASTY_IDS]


def test_student_stems_are_safe_and_distinct_ignoring_case():
    ids = [s.strip() for s in NASTY_IDS]
    stems = ps.student_stems(ids)
    assert len({s.casefold() for s in stems.values()}) == len(ids)
    for stem in stems.values():
        assert stem and stem not in (".", "..") and "/" not in stem and "\\" not in stem
        assert all(ch.isascii() and (ch.isalnum() or ch in "-_.") for ch in stem)
        assert not stem.startswith(".") and len(stem) <= 120
        assert stem.split(".")[0].upper() not in ("CON", "NUL", "PRN", "AUX")


# ------------------------------------------------------------------------------------------
# per-student variants
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", AVAILABLE)
def test_variants_derive_from_the_sheet_alone_and_differ(kind):
    students = [f"s{i}" for i in range(6)]
    sheet = ps.build_sheet([ps.KindCount(kind)], 99, name="w", students=students)
    assert sheet.meta["per_student"] is True and sheet.meta["students"] == students
    (sample,) = sheet.exercises
    assert sample.seed is None and sample.student is None  # grading rule 2: derived
    full = expand_variants(parse_sheet(ps.dump_sheet(sheet)))
    assert [e.student for e in full.exercises] == students
    for ex in full.exercises:
        seed = stable_seed(99, ex.student, f"{kind}-1")
        assert ex.seed == seed and ex.variant == f"{kind}@{seed}" and ex.id == f"{kind}-1"
        assert ex.params == generate(kind, seed).params
    distinct = {json.dumps(e.params, sort_keys=True) for e in full.exercises}
    assert len(distinct) >= 2, "six students should not all get the same variant"


@pytest.mark.skipif(
    importlib.util.find_spec("cgtutor.grading.engine") is None,
    reason="cgtutor.grading.engine not written yet",
)
def test_variants_are_those_grading_resolves():
    from cgtutor.sheets.variants import resolve_variant

    kind = CHEAP[0]
    sheet = parse_sheet(
        ps.dump_sheet(ps.build_sheet([ps.KindCount(kind, 2)], 5, name="w", students=["a", "b/c"]))
    )
    for ex in expand_variants(sheet).exercises:
        assert ex.student is not None
        assert resolve_variant(sheet, ex.student, ex.id) == ex


def test_student_sheet_holds_explicit_entries():
    kind = CHEAP[0]
    sheet = ps.build_sheet([ps.KindCount(kind, 2)], 3, name="w", students=["a", "b"])
    sub = ps.student_sheet(sheet, "b")
    assert [(e.id, e.student) for e in sub.exercises] == [(f"{kind}-1", "b"), (f"{kind}-2", "b")]
    back = parse_sheet(ps.dump_sheet(sub))
    assert back.exercises == sub.exercises
    with pytest.raises(CgtutorError):
        ps.student_sheet(sheet, "nobody")


def test_key_has_every_student_and_exercise():
    kind = CHEAP[0]
    sheet = ps.build_sheet([ps.KindCount(kind, 2)], 3, name="w", students=["a", "b"])
    key = ps.answer_key(sheet)
    assert key["roster"] == ["a", "b"] and key["exercises"] == {}
    assert set(key["students"]) == {"a", "b"}
    for sid in ("a", "b"):
        assert set(key["students"][sid]) == {f"{kind}-1", f"{kind}-2"}
        for ex_id, entry in key["students"][sid].items():
            seed = stable_seed(3, sid, ex_id)
            assert entry["seed"] == seed and entry["variant"] == f"{kind}@{seed}"
            assert entry["canonical"]["de"] and entry["labels"]
            assert len(entry["bands"]) == len(entry["values"])


# ------------------------------------------------------------------------------------------
# the command: files, safety, --force, regenerating the key
# ------------------------------------------------------------------------------------------


def _sheet_args(out: Path, *extra: str) -> list[str]:
    kinds = ",".join(f"{k}:1" for k in CHEAP)
    return [
        "sheet",
        "--kind",
        kinds,
        "--seed",
        "42",
        "-o",
        str(out / "w1.toml"),
        "--solutions-dir",
        str(out / "solutions"),
        *extra,
    ]


def test_sheet_without_roster_writes_sheet_key_and_solutions(tmp_path, run):
    out = tmp_path / "out"
    res = run(*_sheet_args(out, "--lang", "en", "--solution-lang", "de", "--solution-lang", "en"))
    assert res.exit_code == 0, res.stderr
    names = sorted(str(p.relative_to(out)) for p in all_files(out))
    assert names == [
        SECRET_FILE,  # created on first use, next to the sheet
        "solutions/w1.de.md",
        "solutions/w1.en.md",
        "solutions/w1.key.json",
        "w1.toml",
    ]
    sheet = load_sheet(out / "w1.toml")
    secret = read_secret(out / SECRET_FILE)
    assert sheet.meta["secret_id"] == secret.id
    assert [e.id for e in sheet.exercises] == [f"{k}-1" for k in CHEAP]
    assert all(e.seed == exercise_seed(42, e.id, secret) for e in sheet.exercises)
    key = json.loads((out / "solutions" / "w1.key.json").read_text("utf-8"))
    assert set(key["exercises"]) == {e.id for e in sheet.exercises}
    assert key["students"] == {} and key["roster"] is None
    md = (out / "solutions" / "w1.en.md").read_text("utf-8")
    assert all(f"({e.id})" in md for e in sheet.exercises) and "Worked solution" in md


def test_sheet_with_nasty_roster_stays_inside_the_output_folder(tmp_path, run):
    roster = write_roster(tmp_path / "roster.csv", NASTY_IDS, delimiter=";", bom=True)
    out = tmp_path / "out"
    outside_before = sorted(p for p in tmp_path.rglob("*") if out not in p.parents and p != out)
    res = run(*_sheet_args(out, "--roster", str(roster)))
    assert res.exit_code == 0, res.stderr
    files = all_files(out)
    root = out.resolve()
    for p in files:  # every file written is inside out/
        assert root in p.resolve().parents
    outside_after = sorted(p for p in tmp_path.rglob("*") if out not in p.parents and p != out)
    assert outside_after == outside_before  # nothing appeared next to out/
    ids = [s.strip() for s in NASTY_IDS]
    handouts = [p for p in files if p.parent == root / "w1" and p.name != "index.csv"]
    records = [p for p in files if p.parent == root / "solutions" / "w1"]
    assert len(handouts) == len(records) == len(ids)  # one .md and one .toml each
    assert all(p.suffix == ".md" for p in handouts) and all(p.suffix == ".toml" for p in records)
    secret = read_secret(out / SECRET_FILE)
    # each student's TOML is a valid sheet holding exactly that student's variants
    # (a student whose variant an earlier student of the roster already has gets it redrawn:
    # the sheet records how often, and the seed says the same; with a fresh course secret
    # each run, whether a cheap kind repeats among 24 students is chance)
    main_sheet = load_sheet(out / "w1.toml")
    seen = set()
    for p in records:
        sub = load_sheet(p)
        (sid,) = {e.student for e in sub.exercises}
        seen.add(sid)
        for ex in sub.exercises:
            n = redraw_of(main_sheet, sid, ex.id)
            assert ex.seed == variant_seed(42, sid, ex.id, secret, n), (sid, ex.id, n)
        md = (root / "w1" / p.with_suffix(".md").name).read_text("utf-8")
        assert all(variant_code(ex) in md for ex in sub.exercises)  # identity shown
        assert not any(ex.variant in md for ex in sub.exercises)  # but no KIND@SEED
    assert seen == set(ids)


def test_handouts_and_records_are_kept_apart(tmp_path, run):
    roster = write_roster(tmp_path / "roster.csv", ["anna", "ben"])
    out = tmp_path / "out"
    assert run(*_sheet_args(out, "--roster", str(roster))).exit_code == 0
    secret = read_secret(out / SECRET_FILE)
    handouts = sorted(p.name for p in (out / "w1").glob("*.md"))
    assert handouts == ["anna.md", "ben.md"]  # what students receive: codes only
    assert (out / "w1" / "index.csv").is_file()  # which file is whose
    records = sorted(p.name for p in (out / "solutions" / "w1").iterdir())
    assert records == ["anna.toml", "ben.toml"]  # the instructor's record of the parameters
    main_sheet = load_sheet(out / "w1.toml")
    for sid in ("anna", "ben"):
        sub = load_sheet(out / "solutions" / "w1" / f"{sid}.toml")
        md = (out / "w1" / f"{sid}.md").read_text("utf-8")
        for ex in sub.exercises:
            n = redraw_of(main_sheet, sid, ex.id)  # ben's is redrawn if anna has it already
            assert ex.seed == variant_seed(42, sid, ex.id, secret, n)
            assert variant_code(ex) in md and str(ex.seed) not in md and ex.variant not in md


@pytest.mark.usefixtures("english")
def test_existing_files_block_everything_without_force(tmp_path, run):
    out = tmp_path / "out"
    (out / "solutions").mkdir(parents=True)
    key = out / "solutions" / "w1.key.json"
    key.write_text("mine", encoding="utf-8")
    res = run(*_sheet_args(out))
    assert res.exit_code == 2  # checked before the work (issue 22)
    assert res.stderr.strip() == f"Error: {key.resolve()} exists; use --force to overwrite it."
    assert all_files(out) == [key] and key.read_text("utf-8") == "mine"  # nothing written
    res = run(*_sheet_args(out, "--force"))
    assert res.exit_code == 0, res.stderr
    assert json.loads(key.read_text("utf-8"))["seed"] == 42
    assert (out / "w1.toml").is_file()


@pytest.mark.usefixtures("english")
def test_regenerated_key_equals_the_original(tmp_path, run):
    roster = write_roster(tmp_path / "r.csv", ["anna", "ben", "../x"])
    out = tmp_path / "out"
    assert run(*_sheet_args(out, "--roster", str(roster))).exit_code == 0
    res = run(
        "sheet",
        "--regenerate-key",
        str(out / "w1.toml"),
        "--solutions-dir",
        str(tmp_path / "again"),
    )
    assert res.exit_code == 0, res.stderr
    original = (out / "solutions" / "w1.key.json").read_text("utf-8")
    assert (tmp_path / "again" / "w1.key.json").read_text("utf-8") == original
    # the key really is rebuilt: a sheet whose sample was edited by hand is refused
    path = out / "w1.toml"
    text = path.read_text("utf-8")
    sheet = load_sheet(path)
    first = sheet.exercises[0]
    edited = text.replace(f'id = "{first.id}"', f'id = "{first.id}"\nseed = 1', 1)
    path.write_text(edited, encoding="utf-8")
    res = run("sheet", "--regenerate-key", str(path), "--solutions-dir", str(tmp_path / "x"))
    assert res.exit_code == 2 and f"exercise '{first.id}'" in res.stderr
    assert "differs from what the sheet's seed generates" in res.stderr


@pytest.mark.usefixtures("english")
def test_regenerate_key_of_a_hand_written_sheet(tmp_path, run):
    sheet = load_sheet(ROOT / "exercises" / "slides.toml")
    if not all(importlib.util.find_spec(KIND_MODULES[e.kind]) for e in sheet.exercises):
        pytest.skip("a kind of the slides is not written yet")
    res = run(
        "sheet",
        "--regenerate-key",
        str(ROOT / "exercises" / "slides.toml"),
        "--solutions-dir",
        str(tmp_path),
    )
    assert res.exit_code == 0, res.stderr
    key = json.loads((tmp_path / "slides.key.json").read_text("utf-8"))
    assert set(key["exercises"]) == {e.id for e in sheet.exercises}
    res = run(
        "sheet",
        "--regenerate-key",
        str(ROOT / "exercises" / "slides.toml"),
        "--solutions-dir",
        str(tmp_path),
    )
    assert res.exit_code == 2 and "use --force" in res.stderr


@pytest.mark.usefixtures("english")
def test_usage_errors_exit_2(tmp_path, run):
    res = run("sheet", "--kind", CHEAP[0], "--seed", "1")
    assert res.exit_code == 2 and "-o exercises/NAME.toml" in res.stderr
    res = run("sheet", "--kind", "nokind", "--seed", "1", "-o", str(tmp_path / "a.toml"))
    assert res.exit_code == 2 and "Unknown exercise kind 'nokind'" in res.stderr
    empty = tmp_path / "r.csv"
    empty.write_text("student\n\n", encoding="utf-8")
    res = run(
        "sheet",
        "--kind",
        CHEAP[0],
        "--seed",
        "1",
        "-o",
        str(tmp_path / "a.toml"),
        "--roster",
        str(empty),
    )
    assert res.exit_code == 2 and "no students" in res.stderr
    assert not (tmp_path / "a.toml").exists()


def test_verify_generated_notices_a_changed_roster():
    sheet = ps.build_sheet([ps.KindCount(CHEAP[0])], 3, name="w", students=["a"])
    ps.verify_generated(sheet)
    sheet.meta["kinds"] = [f"{CHEAP[0]}:2"]
    with pytest.raises(SheetError, match="has 1 exercises, but"):
        ps.verify_generated(sheet)


def test_a_hostile_sheet_name_stays_inside(tmp_path, run):
    out = tmp_path / "out"
    sheet = ps.build_sheet([ps.KindCount(CHEAP[0])], 3, name="../../evil", students=["a"])
    path = out / "w.toml"
    path.parent.mkdir()
    path.write_text(ps.dump_sheet(sheet), encoding="utf-8")
    res = run("sheet", "--regenerate-key", str(path), "--solutions-dir", str(out / "sol"))
    assert res.exit_code == 0, res.stderr
    written = all_files(out / "sol")  # the key and the worked solutions
    assert len(written) == 2
    assert all(w.parent == out / "sol" and ".." not in w.name for w in written)
    # a sheet file called '...toml' has the stem '..': its student folder is made safe too
    res = run(
        "sheet",
        "--kind",
        CHEAP[0],
        "--seed",
        "1",
        "--roster",
        str(write_roster(tmp_path / "r.csv", ["a"])),
        "-o",
        str(out / "...toml"),
        "--solutions-dir",
        str(out / "sol2"),
    )
    assert res.exit_code == 0, res.stderr
    for p in all_files(tmp_path):
        assert p.parent in (tmp_path, out) or out in p.parents
