"""``sheet`` and ``export`` with ``--jobs``: the variants of a roster are drawn in worker
processes (:func:`cgtutor.sheets.variants.derived_in_workers`), and every file is the same as
with one process."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cgtutor.errors import CgtutorError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Kind, forget_variants
from cgtutor.outputs import problemsets as ps
from cgtutor.outputs.export import export_sheet
from cgtutor.sheets import variants
from cgtutor.sheets.sheet import Sheet, generate, load_sheet

IDS = [f"s{i:03d}" for i in range(40)]  # at least MIN_PARALLEL_STUDENTS
SPECS = [ps.KindCount("mesh-count", 1), ps.KindCount("wrap", 1), ps.KindCount("diffuse", 1)]


@pytest.fixture(scope="module")
def course() -> Sheet:
    return ps.build_sheet(SPECS, 3, name="p", students=IDS)


@pytest.fixture
def handed_over(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The kinds of the variants whose key a worker handed to this process."""
    got: list[str] = []
    keep = Kind.remember_solved

    def counted(self: Kind, params: object, solved: object) -> None:
        got.append(self.name)
        keep(self, params, solved)  # type: ignore[arg-type]

    monkeypatch.setattr(Kind, "remember_solved", counted)
    return got


def _export(sheet: Sheet, fmt: str, solutions: bool = False) -> str:
    forget_variants()
    try:
        return export_sheet(sheet, fmt, solutions=solutions)
    except CgtutorError as e:  # GIFT cannot carry every kind: the same message either way
        return f"error: {e}"


@pytest.mark.parametrize(
    ("fmt", "solutions"),
    [("json", False), ("moodle-xml", False), ("gift", False), ("markdown", True),
     ("latex", False)],
)  # fmt: skip
def test_an_export_drawn_in_workers_is_the_same(course, fmt, solutions, handed_over):
    alone = _export(course, fmt, solutions)
    assert not handed_over
    with variants.derived_in_workers(2):
        drawn = _export(course, fmt, solutions)
    assert drawn == alone
    # the workers drew every variant (and handed its key over) but the first group's, drawn
    # here before they are forked (a student's variants, or one variant)
    first = len(SPECS) if fmt in ("markdown", "latex") else 1
    assert len(handed_over) == len(IDS) * len(SPECS) - first


def test_markdown_pictures_drawn_in_workers_are_the_same(course, handed_over):
    """The pictures a Markdown export links to come back from the workers with the text that
    links to them, in the same order."""
    import io

    from cgtutor.outputs.figures import Pictures
    from cgtutor.outputs.markdown import write_sheet_markdown

    made = []
    for jobs in (1, 2):
        forget_variants()
        out, pictures = io.StringIO(), Pictures()
        with variants.derived_in_workers(jobs):
            write_sheet_markdown(course, out, pictures=pictures)
        made.append((out.getvalue(), list(pictures.files.items())))
    assert made[0] == made[1]
    assert made[0][1]  # wrap's pictures
    assert len(handed_over) == (len(IDS) - 1) * len(SPECS)


def test_a_short_roster_is_drawn_here(handed_over):
    sheet = ps.build_sheet(SPECS, 3, name="p", students=IDS[: variants.MIN_PARALLEL_STUDENTS - 1])
    with variants.derived_in_workers(2):
        _export(sheet, "json")
    assert not handed_over


def test_the_iterators_give_the_same_variants_in_workers(course):
    """Every iterator (by variant, by student, by exercise id) gives the same variants in the
    same order; a group of iter_by_id left unread does not disturb the next one."""
    alone = [e.to_table() for e in variants.iter_variants(course)]
    by_student = [(w, [e.to_table() for e in g]) for w, g in variants.iter_by_student(course)]
    by_id = [(r, [e.to_table() for e in g]) for r, g in variants.iter_by_id(course)]
    with variants.derived_in_workers(2):
        assert [e.to_table() for e in variants.iter_variants(course)] == alone
        got = [(w, [e.to_table() for e in g]) for w, g in variants.iter_by_student(course)]
        assert got == by_student
        assert [(r, [e.to_table() for e in g]) for r, g in variants.iter_by_id(course)] == by_id
        skipped = []
        for ref, group in variants.iter_by_id(course):
            if ref == "wrap-1":
                next(group)  # one variant read, the rest left
                continue
            skipped.append((ref, [e.to_table() for e in group]))
        assert skipped == [x for x in by_id if x[0] != "wrap-1"]


@pytest.mark.parametrize("jobs", [1, 2])
def test_sheet_with_jobs_writes_the_same_files_and_redraws(tmp_path, jobs, handed_over):
    """The redraws that keep students apart are found as the variants arrive from the workers:
    the files and the sheet's redraws are those of the sheet whose redraws were found first
    (mesh-count repeats within 60 students)."""
    ids = [f"s{i:03d}" for i in range(60)]
    specs = [ps.KindCount("mesh-count", 2), ps.KindCount("mipmap", 1)]
    first = ps.build_sheet(specs, 11, name="d", students=ids)
    assert first.meta["redraws"]
    planned = ps.plan_outputs(first, tmp_path / "a" / "d.toml", tmp_path / "a" / "sol")
    late = ps.build_sheet(specs, 11, name="d", students=ids, redraws=False)
    with variants.derived_in_workers(jobs):
        ps.write_problem_set(late, tmp_path / "b" / "d.toml", tmp_path / "b" / "sol", distinct=True)
    assert len(handed_over) == (0 if jobs == 1 else (len(ids) - 1) * 3)
    for path, text in planned.files.items():
        other = tmp_path / "b" / path.relative_to(tmp_path / "a")
        assert other.read_text(encoding="utf-8") == text, other
    written = load_sheet(tmp_path / "b" / "d.toml")
    assert written.meta["redraws"] == first.meta["redraws"]


def test_the_cli_takes_jobs_and_writes_the_same(tmp_path: Path, run):
    roster = tmp_path / "r.csv"
    roster.write_text("student\n" + "\n".join(IDS) + "\n", encoding="utf-8")
    outs = {}
    for jobs in ("1", "2"):
        d = tmp_path / jobs
        r = run("sheet", "--kind", "mesh-count", "--kind", "wrap", "--seed", "4",
                "--roster", str(roster), "--no-secret", "-o", str(d / "c.toml"),
                "--solutions-dir", str(d / "sol"), "--jobs", jobs)  # fmt: skip
        assert r.exit_code == 0, r.output
        r = run("export", str(d / "c.toml"), "--format", "json",
                "-o", str(d / "c.json"), "-j", jobs)  # fmt: skip
        assert r.exit_code == 0, r.output
        outs[jobs] = {p.relative_to(d): p.read_bytes() for p in d.rglob("*") if p.is_file()}
    assert outs["1"] == outs["2"]
    assert json.loads(outs["2"][Path("c.json")])  # a real export
    r = run("export", str(tmp_path / "1" / "c.toml"), "--format", "json", "--jobs", "-1")
    assert r.exit_code == 2 and "--jobs" in r.output


def test_a_worker_hands_over_the_key_it_computed():
    """What a worker's generator computed (the key and the mistakes) reaches the writer with
    the variant: solving it again here computes nothing."""
    ex = generate("diffuse", 12)
    k = get_kind("diffuse")
    solved = k.solved_memo(ex.params)
    assert solved is not None and solved[0].values == k.compute(ex.params)[0].values
    forget_variants()
    assert k.solved_memo(ex.params) is None
    k.remember_solved(ex.params, solved)
    assert k.solve(ex.params) is solved
    forget_variants()  # and forgetting forgets it
    assert k.solved_memo(ex.params) is None


def test_an_error_in_a_worker_reaches_the_writer_as_it_would_here(course, monkeypatch):
    """A variant the format cannot carry stops the export with its message, whether it was
    rendered here or in a worker (which inherits the patched renderer: it is forked)."""
    from cgtutor.outputs import gift
    from cgtutor.workers import can_fork

    if not can_fork():  # pragma: no cover - a spawned worker would not see the patch
        pytest.skip("the workers are spawned here, not forked")
    keep = gift._gift_questions

    def refusing(ex, lang, sheet_name):
        if ex.student == "s020" and ex.kind == "wrap":
            raise gift.GiftError(f"cannot carry {ex.variant}")
        return keep(ex, lang, sheet_name)

    monkeypatch.setattr(gift, "_gift_questions", refusing)
    alone = _export(course, "gift")
    assert alone.startswith("error: cannot carry wrap@")
    with variants.derived_in_workers(2):
        assert _export(course, "gift") == alone
