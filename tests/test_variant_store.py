"""The variants file (:mod:`cgtutor.sheets.store`): ``sheet --roster`` records the variants it
drew beside the sheet, ``export`` and ``grade`` take them from it instead of drawing them
again, and every output is the same bytes as without it. A file of other code, a damaged or
altered line, a pipe or a symlink at its path: the variants are drawn, nothing fails."""

from __future__ import annotations

import hashlib
import hmac
import json
import os
from fractions import Fraction
from pathlib import Path

import pytest

from cgtutor.kinds import get_kind, kind_names
from cgtutor.kinds.base import Expected, Kind, Misconception, Solution, forget_variants
from cgtutor.sheets import store, variants
from cgtutor.sheets.secret import CourseSecret, read_secret
from cgtutor.sheets.sheet import generate

IDS = [f"s{i:03d}" for i in range(34)]  # at least MIN_PARALLEL_STUDENTS (workers)
KINDS = ("mipmap", "wrap", "diffuse", "shading-count")
FORMATS = (("json",), ("markdown",), ("markdown", "--solutions"), ("latex",),
           ("latex", "--solutions"), ("moodle-xml",), ("gift",))  # fmt: skip


@pytest.fixture
def course(tmp_path: Path, run) -> Path:
    """A secret per-student sheet of four kinds, as ``cgtutor sheet --roster`` writes it."""
    roster = tmp_path / "r.csv"
    roster.write_text("student\n" + "\n".join(IDS) + "\n", encoding="utf-8")
    args = [a for k in KINDS for a in ("--kind", k)]
    r = run("sheet", *args, "--seed", "8", "--roster", str(roster), "-o",
            str(tmp_path / "c" / "c.toml"), "--solutions-dir", str(tmp_path / "sol"))  # fmt: skip
    assert r.exit_code == 0, r.output
    return tmp_path / "c" / "c.toml"


@pytest.fixture
def drawn(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The variants drawn in this process (``generate`` as the variant rule calls it)."""
    got: list[str] = []
    keep = variants.generate

    def counted(kind: str, seed: int, **kw: object):  # type: ignore[no-untyped-def]
        got.append(f"{kind}@{seed}")
        return keep(kind, seed, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(variants, "generate", counted)
    return got


def _lines(sheet: Path) -> list[dict]:
    text = Path(store.store_path(sheet)).read_text(encoding="utf-8")
    return [json.loads(line) for line in text.splitlines()]


def _export(run, sheet: Path, out: Path, *fmt: str, jobs: str = "1") -> bytes:
    forget_variants()
    r = run("export", str(sheet), "--format", fmt[0], *fmt[1:], "-o", str(out), "--force",
            "--jobs", jobs)  # fmt: skip
    assert r.exit_code == 0, r.output
    return out.read_bytes()


def test_sheet_records_every_variant_it_drew(course: Path):
    head, *items = _lines(course)
    assert head == {"format": store.FORMAT, "code": store.code_fingerprint()}
    lines = [item for item in items if "variant" in item]
    assert len(lines) == len(IDS) * len(KINDS)
    for item in lines:  # each line is generate(kind, seed): the variant it names
        kind, seed = item["variant"].split("@")
        assert item["params"] == generate(kind, int(seed)).params
    assert (os.stat(store.store_path(course)).st_mode & 0o777) == 0o600  # as secret as the sheet


@pytest.mark.parametrize("fmt", FORMATS, ids=" ".join)
def test_an_export_from_the_file_is_the_same_and_draws_nothing(course, tmp_path, run, drawn,
                                                                fmt):  # fmt: skip
    with_file = _export(run, course, tmp_path / "a.out", *fmt)
    assert drawn == []  # every variant came from the file
    os.rename(store.store_path(course), tmp_path / "kept")
    without = _export(run, course, tmp_path / "b.out", *fmt)
    assert len(drawn) == len(IDS) * len(KINDS)
    assert with_file == without


def test_workers_read_the_file_and_export_the_same(course, tmp_path, run):
    one = _export(run, course, tmp_path / "a.json", "json")
    two = _export(run, course, tmp_path / "b.json", "json", jobs="2")
    os.remove(store.store_path(course))
    assert one == two == _export(run, course, tmp_path / "c.json", "json", jobs="2")


def test_grading_from_the_file_is_the_same(course, tmp_path, run, drawn):
    answers = tmp_path / "a.csv"
    rows = [f"{s},{k}-1,{a}" for s in IDS[:12] for k, a in
            zip(KINDS, ("158 133; 113 108; 128", "1 2", "0.5 0.5 0.5", "3 3 3"))]  # fmt: skip
    answers.write_text("student,exercise,answer\n" + "\n".join(rows) + "\n", encoding="utf-8")
    (tmp_path / "r").mkdir()
    reports = []
    for name in ("a.csv", "b.csv"):
        forget_variants()
        r = run("grade", str(answers), "--sheet", str(course), "--out", str(tmp_path / "r" / name))
        assert r.exit_code == 0, r.output
        reports.append((tmp_path / "r" / name).read_bytes())
        if name == "a.csv":
            assert drawn == []
            os.remove(store.store_path(course))
    assert len(drawn) == 12 * len(KINDS)
    assert reports[0] == reports[1]


def test_a_file_of_other_code_is_not_read(course, tmp_path, run, drawn):
    path = Path(store.store_path(course))
    head, *rest = path.read_text(encoding="utf-8").splitlines(keepends=True)
    other = json.dumps({"format": store.FORMAT, "code": "0" * 64}) + "\n"
    path.write_text(other + "".join(rest), encoding="utf-8")
    _export(run, course, tmp_path / "a.json", "json")
    assert len(drawn) == len(IDS) * len(KINDS)


def test_damaged_and_altered_lines_are_drawn_again(course, tmp_path, run, drawn):
    """A line that does not read, whose parameters the kind refuses, or that validating
    changes, is not used: that variant is drawn, the others come from the file (also after
    a line too long to be a variant's, and with the last line cut off)."""
    want = _export(run, course, tmp_path / "a.json", "json")
    path = Path(store.store_path(course))
    head, *lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    lines = [x for x in lines if x.startswith('{"variant": ')]  # (no worked solutions)
    items = [json.loads(x) for x in lines]
    assert items[2]["variant"].startswith("diffuse@")
    broken = items[0]["variant"]
    refused, changed = items[1], items[2]
    refused["params"] = {"nonsense": 1}
    # the point written "3.0" for 3: the kind reads it, but gives 3 back
    changed["params"]["point"] = [f"{c}.0" for c in changed["params"]["point"]]
    huge = '{"variant": "wrap@1", "params": {"x": "' + "9" * store.MAX_LINE + '"}}\n'
    new = [lines[0][:40] + "\n", json.dumps(refused) + "\n", json.dumps(changed) + "\n",
           *lines[3:10], huge, *lines[10:-1], lines[-1][:-5]]  # fmt: skip
    path.write_text(head + "".join(new), encoding="utf-8")
    forget_variants()
    drawn.clear()
    assert _export(run, course, tmp_path / "b.json", "json") == want
    last = items[-1]["variant"]
    assert sorted(drawn) == sorted([broken, refused["variant"], changed["variant"], last])


def test_not_json_at_all_is_no_file(course, tmp_path, run, drawn):
    Path(store.store_path(course)).write_bytes(b"\xff\x00 not a variants file\n")
    _export(run, course, tmp_path / "a.json", "json")
    assert len(drawn) == len(IDS) * len(KINDS)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes")
def test_a_pipe_or_a_symlink_at_its_path_is_left_alone(course, tmp_path, run):
    """``sheet --force`` neither replaces nor writes to what is not a regular file at the
    variants file's path; ``export`` does not block on a pipe there."""
    path = Path(store.store_path(course))
    os.remove(path)
    os.mkfifo(path)
    want = _export(run, course, tmp_path / "a.json", "json")  # would hang if it read the pipe
    roster = tmp_path / "r.csv"
    args = [a for k in KINDS for a in ("--kind", k)]
    r = run("sheet", *args, "--seed", "8", "--roster", str(roster), "-o", str(course),
            "--solutions-dir", str(tmp_path / "sol"), "--force")  # fmt: skip
    assert r.exit_code == 0, r.output
    assert path.is_fifo()
    os.remove(path)
    target = tmp_path / "elsewhere.jsonl"
    target.write_text("mine\n", encoding="utf-8")
    path.symlink_to(target)
    r = run("sheet", *args, "--seed", "8", "--roster", str(roster), "-o", str(course),
            "--solutions-dir", str(tmp_path / "sol"), "--force")  # fmt: skip
    assert r.exit_code == 0, r.output
    assert path.is_symlink() and target.read_text(encoding="utf-8") == "mine\n"
    assert _export(run, course, tmp_path / "b.json", "json") == want
    assert not [p for p in course.parent.iterdir() if p.name.startswith(".cgtutor-variants-")]


def test_a_single_check_does_not_read_it(course, run, monkeypatch):
    """Only the batch commands read the file: ``check`` of one variant draws it."""
    opened: list[str] = []
    monkeypatch.setattr(store.VariantStore, "open", classmethod(lambda cls, p: opened.append(p)))
    code = next(iter(json.loads(Path(course.parent.parent / "sol" / "c.key.json").read_text(
        encoding="utf-8"))["students"][IDS[0]].values()))["code"]  # fmt: skip
    r = run("check", f"{course}#{code}", "1 2 3")
    assert r.exit_code in (0, 1), r.output
    assert opened == []


@pytest.mark.parametrize("kind", kind_names())
def test_every_kind_reads_back_what_it_drew(kind):
    """The file's rule rests on this: a drawn variant's parameters survive JSON unchanged,
    and validating them gives them back (so an altered line is told by validating it)."""
    k = get_kind(kind)
    for seed in range(12):
        p = generate(kind, seed).params
        back = json.loads(json.dumps(p, ensure_ascii=False, sort_keys=True))
        assert back == p
        assert k.validate(back, exercise="x") == p


def test_the_fingerprint_follows_the_code(tmp_path, monkeypatch):
    """The fingerprint is of the package's files: a changed byte in any of them changes it."""
    import shutil

    import cgtutor

    pkg = Path(cgtutor.__file__).parent
    copy = tmp_path / "cgtutor"
    shutil.copytree(pkg, copy, ignore=shutil.ignore_patterns("__pycache__"))

    def at(root: Path) -> str:
        store.code_fingerprint.cache_clear()
        monkeypatch.setattr(store, "__file__", str(root / "sheets" / "store.py"))
        return store.code_fingerprint()

    try:
        first = at(copy)
        assert first == at(pkg)  # the same files
        data = copy / "data" / "slides.toml"
        data.write_bytes(data.read_bytes() + b"\n")
        assert at(copy) != first
    finally:
        monkeypatch.undo()
        store.code_fingerprint.cache_clear()


def test_a_platform_without_pread_reads_the_same(course, tmp_path, run, drawn, monkeypatch):
    """Where ``os.pread`` is missing (Windows), a line is read by a seek and a read."""
    want = _export(run, course, tmp_path / "a.json", "json")
    monkeypatch.delattr(os, "pread")
    assert _export(run, course, tmp_path / "b.json", "json") == want
    assert drawn == []


# -- worked solutions, signed with the course secret ----------------------------------------
SHOWN = (("markdown", "--solutions"), ("latex", "--solutions"), ("moodle-xml",), ("gift",))


def _counted(monkeypatch: pytest.MonkeyPatch, method: str) -> list[str]:
    """The calls of ``method`` of the course's kinds in this process, by kind."""
    got: list[str] = []
    for kind in KINDS:
        cls = type(get_kind(kind))
        keep = getattr(cls, method)

        def counted(self, *args, _keep=keep, _kind=kind):  # type: ignore[no-untyped-def]
            got.append(_kind)
            return _keep(self, *args)

        monkeypatch.setattr(cls, method, counted)
    return got


@pytest.fixture
def explained(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The worked solutions worked out in this process (``explain`` of the course's kinds)."""
    return _counted(monkeypatch, "explain")


def _signed(sheet: Path) -> dict[str, dict]:
    return {item["signed"]: item for item in _lines(sheet)[1:] if "signed" in item}


def test_sheet_records_every_solution_and_mistake_signed_with_the_secret(course: Path):
    items = _lines(course)[1:]
    params = {i["variant"]: i["params"] for i in items if "variant" in i}
    signed = _signed(course)
    # the solutions in the language of the sheet's solutions, and the named mistakes
    assert set(signed) == {f"{v}/{what}" for v in params for what in ("de", "mistakes")}
    key = read_secret(course.parent / "cgtutor-secret")._key
    for name, item in signed.items():
        variant, what = name.split("/")
        k, p = get_kind(variant.split("@")[0]), params[variant]
        if what == "mistakes":  # [code, values]: a Fraction as "p/q", a float as a number
            assert item["value"]["mistakes"] == [[m.code, [v if isinstance(v, float) else
                                                           f"{v.numerator}/{v.denominator}"
                                                           for v in m.values]]
                                                 for m in k.misconceptions(p)]  # fmt: skip
            assert Expected.from_fields(item["value"]["key"]) == k.key(p)
        else:
            assert item["value"] == k.explain(p, what).fields()
        # HMAC-SHA256 with the secret over the fingerprint, the line's name, the variant's
        # parameters and the value (CourseSecret's message: the parts as a JSON list)
        texts = [json.dumps(x, ensure_ascii=False, sort_keys=True) for x in (p, item["value"])]
        msg = json.dumps(["cgtutor-sign", "cgtutor-variants-signed", store.code_fingerprint(),
                          name, *texts])  # fmt: skip
        assert item["tag"] == hmac.new(key, msg.encode("ascii"), hashlib.sha256).hexdigest()


@pytest.fixture
def solved(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The variants whose key and mistakes were asked for in this process (``Kind.solve``,
    once per ask: ``expected`` and ``misconceptions`` each ask), by kind and parameters."""
    got: list[str] = []
    keep = Kind.solve

    def counted(self, params):  # type: ignore[no-untyped-def]
        got.append(self.name + json.dumps(params, sort_keys=True, default=str))
        return keep(self, params)

    monkeypatch.setattr(Kind, "solve", counted)
    return got


@pytest.fixture
def keyed(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The keys computed alone in this process (``compute_key`` of the course's kinds)."""
    return _counted(monkeypatch, "compute_key")


@pytest.mark.parametrize("fmt", SHOWN, ids=" ".join)
def test_exports_show_the_recorded_solutions_and_work_out_none(course, tmp_path, run, drawn,
                                                                explained, solved, keyed,
                                                                fmt):  # fmt: skip
    with_file = _export(run, course, tmp_path / "a.out", *fmt)
    # parameters, solutions and (for the LMS formats) the keys and mistakes from the file
    assert drawn == [] and explained == [] and solved == []
    if fmt[0] in ("moodle-xml", "gift"):
        assert keyed == []
    os.rename(store.store_path(course), tmp_path / "kept")
    assert _export(run, course, tmp_path / "b.out", *fmt) == with_file
    assert len(explained) >= len(IDS) * len(KINDS)
    if fmt[0] in ("moodle-xml", "gift"):
        assert len(set(solved)) >= len(IDS) * len(KINDS)  # (and the draws generate refused)


def test_an_altered_or_foreign_solution_is_worked_out_again(course, tmp_path, run, explained):
    """A solution whose text was changed (its tag kept), one signed with another secret, and
    one whose tag is cut are not shown: those three are worked out, the rest come from the
    file, and the export is what it is without the file."""
    want = _export(run, course, tmp_path / "a.md", "markdown", "--solutions")
    path = Path(store.store_path(course))
    head, *lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    at = [i for i, x in enumerate(lines) if x.startswith('{"signed": ') and "/de" in x][:3]
    items = [json.loads(lines[i]) for i in at]
    params = {x["variant"]: x["params"] for x in map(json.loads, lines) if "variant" in x}
    items[0]["value"]["answer_exact"] = r"\input{/etc/passwd}"
    items[1]["value"]["answer_exact"] = "42"
    other = CourseSecret(bytes(range(32)))
    name = items[1]["signed"]
    items[1]["tag"] = store._tag(other, name, store._text(params[name.split("/")[0]]),
                                 store._text(items[1]["value"]))  # fmt: skip
    items[2]["tag"] = items[2]["tag"][:10]
    for i, item in zip(at, items, strict=True):
        lines[i] = json.dumps(item, ensure_ascii=False) + "\n"
    path.write_text(head + "".join(lines), encoding="utf-8")
    explained.clear()
    assert _export(run, course, tmp_path / "b.md", "markdown", "--solutions") == want
    assert len(explained) == 3


def test_a_second_value_behind_a_signed_one_is_refused(course, tmp_path, run, explained):
    """The tag is checked on the value's text as the line holds it: a line that keeps its
    tag and its signed value and adds a second ``"value"`` behind it (which JSON reads in
    place of the first) is refused, and that solution is worked out again."""
    want = _export(run, course, tmp_path / "a.md", "markdown", "--solutions")
    path = Path(store.store_path(course))
    head, *lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    i = next(i for i, x in enumerate(lines) if x.startswith('{"signed": ') and "/de" in x)
    forged = dict(json.loads(lines[i])["value"], answer_exact=r"\input{/etc/passwd}")
    lines[i] = lines[i][: -len("}\n")] + ', "value": ' + json.dumps(forged) + "}\n"
    assert json.loads(lines[i])["value"] == forged  # what a reader of the JSON alone gets
    path.write_text(head + "".join(lines), encoding="utf-8")
    explained.clear()
    assert _export(run, course, tmp_path / "b.md", "markdown", "--solutions") == want
    assert len(explained) == 1


def test_without_a_secret_no_solution_is_recorded(tmp_path, run):
    roster = tmp_path / "r.csv"
    roster.write_text("student\n" + "\n".join(IDS[:5]) + "\n", encoding="utf-8")
    sheet = tmp_path / "c" / "c.toml"
    r = run("sheet", "--kind", "diffuse", "--seed", "8", "--roster", str(roster), "--no-secret",
            "-o", str(sheet), "--solutions-dir", str(tmp_path / "sol"))  # fmt: skip
    assert r.exit_code == 0, r.output
    items = _lines(sheet)[1:]
    assert len(items) == 5 and all("variant" in i for i in items)


@pytest.mark.parametrize("kind", kind_names())
def test_every_kind_s_worked_solution_survives_the_file(kind):
    k = get_kind(kind)
    for seed in range(3):
        p = generate(kind, seed).params
        for lang in ("de", "en"):
            sol = k.explain(p, lang)
            text = json.dumps(sol.fields(), ensure_ascii=False, sort_keys=True)
            assert Solution.from_fields(json.loads(text)) == sol


def test_data_that_is_no_solution_is_refused():
    good = get_kind("mipmap").explain(generate("mipmap", 1).params, "de").fields()
    step = good["steps"][0]
    assert Solution.from_fields(good) is not None
    for bad in (None, [], {**good, "more": ""}, {k: v for k, v in good.items() if k != "steps"},
                {**good, "answer_tex": 1}, {**good, "steps": {}}, {**good, "conventions": [None]},
                {**good, "steps": [{**step, "title": 5}]}, {**good, "steps": [{"title": "x"}]},
                {**good, "steps": ["x"]}):  # fmt: skip
        assert Solution.from_fields(bad) is None, bad


def test_altered_or_foreign_mistakes_are_computed_again(course, tmp_path, run, solved):
    """Mistakes whose value was changed (the tag kept), or a key changed and signed with
    another secret, are not used: those two variants' keys and mistakes are computed, the
    export is the same."""
    want = _export(run, course, tmp_path / "a.xml", "moodle-xml")
    path = Path(store.store_path(course))
    head, *lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    at = [i for i, x in enumerate(lines) if x.startswith('{"signed": ') and "/mistakes" in x][:2]
    items = [json.loads(lines[i]) for i in at]
    params = {x["variant"]: x["params"] for x in map(json.loads, lines) if "variant" in x}
    items[0]["value"]["mistakes"] = items[0]["value"]["mistakes"][1:]  # one feedback lost
    name = items[1]["signed"]
    items[1]["value"]["key"]["values"][0] = "1/3"  # another key
    items[1]["tag"] = store._tag(CourseSecret(bytes(range(32))), name,
                                 store._text(params[name.split("/")[0]]),
                                 store._text(items[1]["value"]))  # fmt: skip
    for i, item in zip(at, items, strict=True):
        lines[i] = json.dumps(item, ensure_ascii=False) + "\n"
    path.write_text(head + "".join(lines), encoding="utf-8")
    solved.clear()
    assert _export(run, course, tmp_path / "b.xml", "moodle-xml") == want
    assert len(set(solved)) == 2


@pytest.mark.parametrize("kind", kind_names())
def test_every_kind_s_mistakes_survive_the_file(kind):
    """Exactly: a float reads back as the same float, a Fraction as the same Fraction."""
    k = get_kind(kind)
    for seed in range(6):
        wrong = k.misconceptions(generate(kind, seed).params)
        data = [m.fields() for m in wrong]
        assert all(d is not None for d in data)
        back = [Misconception.from_fields(d) for d in json.loads(json.dumps(data))]
        assert back == wrong
        assert [[type(v) for v in m.values] for m in back if m is not None] == \
            [[type(v) for v in m.values] for m in wrong]  # fmt: skip


def test_data_that_is_no_mistake_is_refused():
    m = Misconception("x", (Fraction(1, 3), 0.5))
    assert Misconception.from_fields(json.loads(json.dumps(m.fields()))) == m
    assert Misconception("x", (1,)).fields() is None  # an int: not a value the kinds give
    assert Misconception("x", (float("nan"),)).fields() is None
    for bad in (None, "x", ["x"], ["x", "1/3"], [1, []], ["x", [1]], ["x", ["1/0"]],
                ["x", ["a/3"]], ["x", [None]], ["x", [True]], ["x", ["1/3", "2"]]):  # fmt: skip
        assert Misconception.from_fields(bad) is None, bad


def test_past_the_budget_of_signed_lines_only_parameters_are_recorded(tmp_path, run,
                                                                      monkeypatch):  # fmt: skip
    """The largest roster's file stays readable: past :data:`store.MAX_SIGNED` bytes of
    signed lines, a variant's line holds its parameters only; the export is the same."""
    monkeypatch.setattr(store, "MAX_SIGNED", 30_000)
    roster = tmp_path / "r.csv"
    roster.write_text("student\n" + "\n".join(IDS[:12]) + "\n", encoding="utf-8")
    sheet = tmp_path / "c" / "c.toml"
    r = run("sheet", "--kind", "diffuse", "--seed", "8", "--roster", str(roster), "-o",
            str(sheet), "--solutions-dir", str(tmp_path / "sol"))  # fmt: skip
    assert r.exit_code == 0, r.output
    items = _lines(sheet)[1:]
    signed = [i for i in items if "signed" in i]
    assert len([i for i in items if "variant" in i]) == 12
    assert 0 < len(signed) < 24  # some variants have theirs, the later ones not
    assert sum(len(json.dumps(i, ensure_ascii=False)) + 1 for i in signed) <= 30_000
    with_file = _export(run, sheet, tmp_path / "a.md", "markdown", "--solutions")
    os.remove(store.store_path(sheet))
    assert _export(run, sheet, tmp_path / "b.md", "markdown", "--solutions") == with_file


def test_a_command_that_reads_parameters_only_does_not_index_the_signed_lines(course):
    """The signed lines come after the variants' lines and a section line; the parameters'
    index stops there, and the signed lines are indexed when one is first asked for."""
    text = Path(store.store_path(course)).read_bytes()
    head, tail = text.split(store.SIGNED_SECTION)
    assert b'{"signed": ' not in head and all(
        line.startswith(b'{"signed": ') for line in tail.splitlines())  # fmt: skip
    s = store.VariantStore.open(course)
    assert s is not None and s.signed_at == len(head) + len(store.SIGNED_SECTION)
    variant = json.loads(head.splitlines()[1])["variant"]
    assert s.params(variant) is not None and all("/" not in k for k in s.index)
    assert s._signed is None  # not read for the parameters
    secret = read_secret(course.parent / "cgtutor-secret")
    assert s.signed(f"{variant}/de", s.params(variant), secret) is not None
    assert s._signed is not None and len(s._signed) == 2 * len(s.index)


@pytest.mark.parametrize("kind", kind_names())
def test_every_kind_s_key_survives_the_file(kind):
    """Exactly, with its values' types, tolerance, shape and formats."""
    k = get_kind(kind)
    for seed in range(6):
        exp = k.key(generate(kind, seed).params)
        data = exp.fields()
        if type(exp) is not Expected:  # a kind's own subclass: not recorded (computed)
            assert data is None
            continue
        assert data is not None
        back = Expected.from_fields(json.loads(json.dumps(data)))
        assert back == exp
        assert back is not None and [type(v) for v in back.values] == [type(v) for v in exp.values]
        assert back.tolerance == exp.tolerance and back.part_of() == exp.part_of()


def test_data_that_is_no_key_is_refused():
    good = get_kind("mipmap").key(generate("mipmap", 1).params).fields()
    assert good is not None and Expected.from_fields(good) is not None
    for change in ({"values": [1]}, {"values": "1/3"}, {"labels": [1, 2, 3]},
                   {"labels": ["R"]}, {"tolerance": ["absolute"]},
                   {"tolerance": ["nearly", "0/1"]}, {"tolerance": ["absolute", 0.5]},
                   {"rows": [1.5]}, {"rows": "1"}, {"choices": [None]}, {"integer": 1},
                   {"parts": [[0], ["x"]]}, {"parts": 3}, {"formats": [3]},
                   {"layout": "spiral"}, {"layout": 3}):  # fmt: skip
        assert Expected.from_fields({**good, **change}) is None, change
    assert Expected.from_fields({k: v for k, v in good.items() if k != "rows"}) is None
    assert Expected.from_fields(None) is None and Expected.from_fields([]) is None


def test_without_pread_and_in_a_spawned_worker_the_signed_lines_read_the_same(
    course, tmp_path, run, explained, solved, monkeypatch
):
    """A platform without ``os.pread`` (Windows) reads the signed lines by a seek and a read;
    a store sent to a spawned worker (pickled: the index, no descriptor) finds them too."""
    import pickle

    want = _export(run, course, tmp_path / "a.gift", "gift")
    explained.clear()
    solved.clear()
    monkeypatch.delattr(os, "pread")
    assert _export(run, course, tmp_path / "b.gift", "gift") == want
    assert explained == [] and solved == []
    s = store.VariantStore.open(course)
    assert s is not None
    sent = pickle.loads(pickle.dumps(s))
    assert sent.signed_at == s.signed_at and sent._signed is None
    secret = read_secret(course.parent / "cgtutor-secret")
    name, item = next(iter(_signed(course).items()))
    params = s.params(name.split("/")[0])
    assert params is not None and sent.signed(name, params, secret) == item["value"]
