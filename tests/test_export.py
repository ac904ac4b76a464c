"""Exports, each parsed back: Moodle XML (xml.etree), GIFT (a small parser of its grammar
written here), JSON (round trip), Markdown (every exercise present), LaTeX (balanced
environments; compiled with pdflatex where it is installed)."""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cgtutor.kinds import KIND_MODULES, get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.outputs import common, gift, json_export, latex, markdown, moodle, record
from cgtutor.outputs import problemsets as ps
from cgtutor.sheets.sheet import Sheet, load_sheet, sheet_from_data
from cgtutor.sheets.variants import expand_variants

ROOT = Path(__file__).resolve().parents[1]
AVAILABLE = [k for k, mod in KIND_MODULES.items() if importlib.util.find_spec(mod) is not None]
STUDENTS = ["anna", "b/c", "Zoë"]
PDFLATEX = shutil.which("pdflatex")
#: Relative agreement of a number written to text and read back (repr round-trips exactly;
#: this only absorbs the decimal text of an exact fraction).
REL = 1e-12


def shared_sheet(kind: str) -> Sheet:
    return ps.build_sheet([ps.KindCount(kind, 2)], 21, name="w1", lang="en")


def roster_sheet(kind: str) -> Sheet:
    return ps.build_sheet([ps.KindCount(kind, 1)], 21, name="w2", lang="de", students=STUDENTS)


def sheets_for(kind: str) -> list[Sheet]:
    return [shared_sheet(kind), roster_sheet(kind)]


def key_of(ex) -> tuple:
    exp = get_kind(ex.kind).expected(ex.params)
    return exp, [float(v) for v in exp.values], [float(b) for b in record.bands(exp)]


def close(a: float, b: float) -> bool:
    return abs(a - b) <= REL * max(1.0, abs(a), abs(b))


# ------------------------------------------------------------------------------------------
# Moodle XML
# ------------------------------------------------------------------------------------------

CLOZE = re.compile(r"\{1:(NUMERICAL|SHORTANSWER):([^}]*)\}")


@pytest.mark.parametrize("kind", AVAILABLE)
@pytest.mark.parametrize("which", ["shared", "roster"])
def test_moodle_xml_parses_with_required_elements_and_key_values(kind, which):
    sheet = shared_sheet(kind) if which == "shared" else roster_sheet(kind)
    text = moodle.moodle_xml(sheet)
    assert text.startswith('<?xml version="1.0" encoding="UTF-8"?>')
    assert "<![CDATA[" in text
    root = ET.fromstring(text.encode("utf-8"))
    assert root.tag == "quiz"
    variants = expand_variants(sheet).exercises
    expected_by_cat: dict[str, list] = {}
    for ex in variants:
        expected_by_cat.setdefault(moodle.moodle_category(sheet, ex.id), []).append(ex)
    current = None
    got_by_cat: dict[str, list[ET.Element]] = {}
    for q in root:
        assert q.tag == "question"
        if q.get("type") == "category":
            current = q.findtext("category/text")
            got_by_cat[current] = []
            continue
        assert current is not None, "a question before the first category"
        got_by_cat[current].append(q)
    assert list(got_by_cat) == list(expected_by_cat)  # one category per exercise, in order
    for cat, questions in got_by_cat.items():
        assert len(questions) == len(expected_by_cat[cat])  # one question per variant
        for q, ex in zip(questions, expected_by_cat[cat], strict=True):
            _check_question(q, ex)


def _check_question(q: ET.Element, ex) -> None:
    for path in (
        "name/text",
        "questiontext/text",
        "generalfeedback/text",
        "defaultgrade",
        "penalty",
        "hidden",
    ):
        assert q.find(path) is not None, path
    assert q.find("questiontext").get("format") == "html"
    assert q.findtext("name/text").startswith(ex.id)
    qtext = q.findtext("questiontext/text")
    assert common.variant_code(ex) in qtext  # the variant's identity is shown
    if ex.student is not None:
        assert ex.variant in qtext
    assert q.findtext("hidden") == "0" and float(q.findtext("penalty")) > 0
    exp, values, bands = key_of(ex)
    kind = q.get("type")
    if exp.choices is not None:
        assert kind == "multichoice"
        answers = q.findall("answer")
        assert [a.findtext("text") for a in answers] == list(exp.choices)
        right = [i for i, a in enumerate(answers) if a.get("fraction") == "100"]
        assert right == [int(exp.values[0])]
    elif kind == "numerical":
        assert len(values) == 1
        (a,) = q.findall("answer")
        assert a.get("fraction") == "100"
        assert close(float(a.findtext("text")), values[0])
        assert close(float(a.findtext("tolerance")), bands[0])
    else:
        assert kind == "cloze"
        fields = CLOZE.findall(qtext)
        assert len(fields) == len(values)
        assert int(q.findtext("defaultgrade")) == len(values)
        for i, (typ, body) in enumerate(fields):
            if typ == "NUMERICAL":
                value, tol = body.removeprefix("=").split(":")
                assert close(float(value), values[i]) and close(float(tol), bands[i])
            else:  # a word, e.g. 'border': the canonical component text
                words = [w.removeprefix("=") for w in body.split("~")]
                assert record.component_text(exp, i, ex.lang) in words


def test_moodle_cdata_survives_a_closing_marker():
    cd = moodle._Cdata("x")
    tok = cd.token("a]]>b")
    xml = cd.fill(f"<t>{tok}</t>")
    assert ET.fromstring(xml).text == "a]]>b"


# ------------------------------------------------------------------------------------------
# GIFT: a small parser of its grammar
# ------------------------------------------------------------------------------------------


def gift_unescape(text: str) -> str:
    return re.sub(r"\\(.)", r"\1", text)


def gift_split(text: str, start: int, opener: str, closer: str) -> int:
    """Index of the first unescaped ``closer`` at or after ``start``."""
    i = start
    while i < len(text):
        if text[i] == "\\":
            i += 2
            continue
        if text.startswith(closer, i):
            return i
        i += 1
    raise AssertionError(f"no {closer!r} after {opener!r}")


def parse_gift(text: str) -> list[dict]:
    """Questions as dicts: category, name, body, and answer (numeric list, words, choices)."""
    questions = []
    category = None
    for block in re.split(r"\n\s*\n", text.strip()):
        lines = [ln for ln in block.splitlines() if not ln.startswith("//")]
        if not lines:
            continue
        if lines[0].startswith("$CATEGORY:"):
            assert len(lines) == 1
            category = lines[0].removeprefix("$CATEGORY:").strip()
            continue
        q = "\n".join(lines)
        assert q.startswith("::"), q[:40]
        end = gift_split(q, 2, "::", "::")
        name = gift_unescape(q[2:end])
        rest = q[end + 2 :]
        fmt = None
        m = re.match(r"\[(html|moodle|plain|markdown)\]", rest)
        if m:
            fmt, rest = m.group(1), rest[m.end() :]
        open_at = gift_split(rest, 0, "body", "{")
        close_at = gift_split(rest, open_at + 1, "{", "}")
        assert rest[close_at + 1 :].strip() == "", "text after the answer"
        body = gift_unescape(rest[:open_at]).strip()
        ans = rest[open_at + 1 : close_at]
        if ans.startswith("#"):
            value, tol = ans[1:].split(":")
            answer = {"numerical": (float(value), float(tol))}
        elif ans.lstrip().startswith("=") and "~" not in ans:
            words = [gift_unescape(w).strip() for w in re.split(r"(?<!\\)=", ans) if w.strip()]
            answer = {"words": words}
        else:
            opts = re.findall(r"(?<!\\)([=~])((?:\\.|[^=~\\])*)", ans)
            answer = {"choices": [(mark == "=", gift_unescape(t).strip()) for mark, t in opts]}
        questions.append(
            {"category": category, "name": name, "format": fmt, "body": body, **answer}
        )
    return questions


@pytest.mark.parametrize("kind", AVAILABLE)
@pytest.mark.parametrize("which", ["shared", "roster"])
def test_gift_parses_back_to_the_key(kind, which):
    sheet = shared_sheet(kind) if which == "shared" else roster_sheet(kind)
    questions = parse_gift(gift.gift(sheet))
    i = 0
    for ex in expand_variants(sheet).exercises:
        exp, values, bands = key_of(ex)
        n = 1 if exp.choices is not None else len(values)
        mine, i = questions[i : i + n], i + n
        assert len(mine) == n
        for j, q in enumerate(mine):
            assert q["category"] == moodle.moodle_category(sheet, ex.id)
            assert q["name"].startswith(ex.id) and q["format"] == "html"
            assert common.variant_code(ex) in q["body"]
            if exp.choices is not None:
                assert [t for _, t in q["choices"]] == list(exp.choices)
                assert [ok for ok, _ in q["choices"]].index(True) == int(exp.values[0])
            elif "numerical" in q:
                value, tol = q["numerical"]
                assert close(value, values[j]) and close(tol, bands[j])
            else:
                assert record.component_text(exp, j, ex.lang) in q["words"]
    assert i == len(questions)


@settings(deadline=None, max_examples=200)
@given(st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=40))
def test_gift_escape_round_trips(text):
    flat = " ".join(text.split("\n"))
    escaped = gift.gift_escape(flat)
    for ch in "~=#{}:":
        assert re.search(rf"(?<!\\){re.escape(ch)}", escaped.replace("\\\\", "")) is None
    assert gift_unescape(escaped) == re.sub(r"\s*\n\s*", " ", flat)


# ------------------------------------------------------------------------------------------
# JSON
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", AVAILABLE)
def test_json_round_trips_and_its_canonical_texts_check_correct(kind):
    for sheet in sheets_for(kind):
        data = json.loads(json_export.sheet_json(sheet))
        assert data["format"] == json_export.JSON_FORMAT
        back = sheet_from_data(data["sheet"])
        assert back.exercises == sheet.exercises and back.meta == sheet.meta
        assert back.seed == sheet.seed and back.title == sheet.title
        variants = expand_variants(sheet).exercises
        assert [(e["id"], e["student"]) for e in data["exercises"]] == [
            (v.id, v.student) for v in variants
        ]
        for item, ex in zip(data["exercises"], variants, strict=True):
            k = get_kind(ex.kind)
            exp = k.expected(ex.params)
            assert item["answer"]["values"] == [float(v) for v in exp.values]
            for lang in ("de", "en"):
                text = item["answer"]["canonical"][lang]
                assert k.check(ex.params, text, lang).verdict is Verdict.CORRECT
            exact = [Fraction(x) for x in item["answer"]["exact"] if x is not None]
            assert exact == [v for v in exp.values if isinstance(v, Fraction)]


# ------------------------------------------------------------------------------------------
# Markdown and LaTeX
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", AVAILABLE)
def test_markdown_contains_every_exercise(kind):
    for sheet in sheets_for(kind):
        lang = sheet.lang
        md = markdown.sheet_markdown(sheet)
        sol = markdown.sheet_markdown(sheet, solutions=True)
        for ex in expand_variants(sheet).exercises:
            k = get_kind(ex.kind)
            stmt = k.statement(ex.params, lang)
            assert markdown.md_escape(stmt.text.split("\n")[0]) in md
            assert (
                common.identity_line(ex, "w1" if sheet.meta["name"] == "w1" else "w2", lang).split(
                    " · "
                )[-1]
                in md
            )
            assert f"({ex.id})" in sol
        if sheet.meta.get("per_student"):
            for sid in STUDENTS:
                assert f" {markdown.md_escape(sid)}\n" in md
        assert md.count("\n| ") >= 1 or not any(
            get_kind(e.kind).statement(e.params, lang).figures for e in sheet.exercises
        )


def _environments_balanced(tex: str) -> bool:
    stack = []
    for m in re.finditer(r"\\(begin|end)\{([^}]*)\}", tex):
        if m.group(1) == "begin":
            stack.append(m.group(2))
        elif not stack or stack.pop() != m.group(2):
            return False
    return not stack


def _braces_balanced(tex: str) -> bool:
    depth = 0
    body = re.sub(r"\\[{}\\]", "", tex)  # escaped braces and \\ line breaks
    for ch in body:
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if depth < 0:
            return False
    return depth == 0


def latex_docs(kind: str) -> list[str]:
    return [latex.sheet_latex(s, solutions=sol) for s in sheets_for(kind) for sol in (False, True)]


@pytest.mark.parametrize("kind", AVAILABLE)
def test_latex_is_balanced_and_declares_its_unicode(kind):
    for doc in latex_docs(kind):
        assert _environments_balanced(doc) and _braces_balanced(doc)
        assert doc.startswith(r"\documentclass") and doc.rstrip().endswith(r"\end{document}")
        declared = set(re.findall(r"\\DeclareUnicodeCharacter\{([0-9A-F]+)\}", doc))
        body = doc.split(r"\begin{document}", 1)[1]
        for ch in set(body):
            if ord(ch) > 0xFF:
                assert f"{ord(ch):04X}" in declared, repr(ch)


def test_unicode_declarations_cover_known_symbols():
    lines = latex.unicode_declarations("λΛ⌊x⌋ ≤ ½ é ü \u202f ✓ ⊕ ο")
    text = "\n".join(lines)
    assert r"{03BB}{\ensuremath{\lambda}}" in text and r"{230A}{\ensuremath{\lfloor}}" in text
    assert r"{039B}{\ensuremath{\Lambda}}" in text and "{03BF}{o}" in text
    assert "00E9" not in text and "00FC" not in text  # Latin-1 letters need no declaration
    assert "{2295}" in text  # an unknown symbol still gets a (visible) replacement


def _pdflatex(tmp_path: Path, name: str, doc: str) -> subprocess.CompletedProcess[str]:
    src = tmp_path / f"{name}.tex"
    src.write_text(doc, encoding="utf-8")
    return subprocess.run(
        [PDFLATEX, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", src.name],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        errors="replace",
        timeout=120,
        check=False,
    )


@pytest.mark.skipif(PDFLATEX is None, reason="pdflatex is not installed")
@pytest.mark.parametrize("kind", AVAILABLE)
def test_latex_compiles(tmp_path, kind):
    for n, doc in enumerate(latex_docs(kind)):
        res = _pdflatex(tmp_path, f"doc{n}", doc)
        assert res.returncode == 0, res.stdout[-3000:]
        assert (tmp_path / f"doc{n}.pdf").stat().st_size > 1000


@pytest.mark.skipif(PDFLATEX is None, reason="pdflatex is not installed")
def test_slides_latex_compiles(tmp_path):
    sheet = load_sheet(ROOT / "exercises" / "slides.toml")
    if not all(importlib.util.find_spec(KIND_MODULES[e.kind]) for e in sheet.exercises):
        pytest.skip("a kind of the slides is not written yet")
    for sol in (False, True):
        res = _pdflatex(tmp_path, f"slides{int(sol)}", latex.sheet_latex(sheet, solutions=sol))
        assert res.returncode == 0, res.stdout[-3000:]


# ------------------------------------------------------------------------------------------
# the command
# ------------------------------------------------------------------------------------------


def test_export_command_writes_refuses_and_prints(tmp_path, run):
    kind = AVAILABLE[0]
    sheet_path = tmp_path / "w1.toml"
    sheet_path.write_text(ps.dump_sheet(shared_sheet(kind)), encoding="utf-8")
    out = tmp_path / "w1.xml"
    res = run("export", str(sheet_path), "--format", "moodle-xml", "-o", str(out))
    code, _, err = res.exit_code, res.stdout, res.stderr
    assert code == 0, err
    ET.fromstring(out.read_bytes())
    res = run("export", str(sheet_path), "--format", "gift", "-o", str(out))
    code, _, err = res.exit_code, res.stdout, res.stderr
    assert code == 2 and err.strip() == f"Error: {out} exists; use --force to overwrite it."
    res = run("export", str(sheet_path), "--format", "gift", "-o", str(out), "--force")
    code, _, err = res.exit_code, res.stdout, res.stderr
    assert code == 0 and out.read_text("utf-8").startswith("//")
    res = run("export", str(sheet_path), "--format", "json")
    code, stdout, _ = res.exit_code, res.stdout, res.stderr
    assert code == 0 and json.loads(stdout)["sheet"]["seed"] == 21
    res = run("export", str(sheet_path), "--format", "latex", "--solutions")
    code, stdout, _ = res.exit_code, res.stdout, res.stderr
    assert code == 0 and _environments_balanced(stdout)
    res = run("export", str(sheet_path), "--format", "gift", "--solutions")
    code, _, err = res.exit_code, res.stdout, res.stderr
    assert code == 2 and "--solutions applies to" in err
    res = run("export", str(tmp_path / "nope.toml"), "--format", "json")
    code, _, err = res.exit_code, res.stdout, res.stderr
    assert code == 2
