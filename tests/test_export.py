"""Exports, each parsed back: Moodle XML (xml.etree), GIFT (a small parser of its grammar
written here), JSON (round trip), Markdown (every exercise present), LaTeX (balanced
environments; compiled with pdflatex where it is installed)."""

from __future__ import annotations

import importlib.util
import itertools
import json
import math
import re
import xml.etree.ElementTree as ET
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from cgtutor.kinds import KIND_MODULES, get_kind
from cgtutor.kinds.base import Verdict
from cgtutor.outputs import common, feedback, gift, json_export, latex, markdown, moodle, record
from cgtutor.outputs import problemsets as ps
from cgtutor.sheets.sheet import Sheet, load_sheet, sheet_from_data
from cgtutor.sheets.variants import expand_variants

ROOT = Path(__file__).resolve().parents[1]
AVAILABLE = [k for k, mod in KIND_MODULES.items() if importlib.util.find_spec(mod) is not None]
STUDENTS = ["anna", "b/c", "Zoë"]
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


# A model of Moodle's multianswer parser (qtype_multianswer_extract_question in
# question/type/multianswer/questiontype.php): its regular expressions (PCRE's variable
# look-behind written as three), then, for an answer and a feedback, html_entity_decode and
# the removal of the backslash of \\} and \\# -- no other.
_M_FRACTION = r"=|%(-?[0-9]+(?:[.,][0-9]*)?)%"
_M_ANSWER = r".+?(?<!\\)(?<!&)(?<!&amp;)(?=[~#}]|$)"
_M_FEEDBACK = r".*?(?<!\\)(?=[~}]|$)"
_M_ALT = "(" + _M_FRACTION + ")?(" + _M_ANSWER + ")(#(" + _M_FEEDBACK + "))?"
_M_TYPES = r"(NUMERICAL|NM)|(MULTICHOICE|MC)|(SHORTANSWER|SA|MW)"
_M_FIELD = r"\{([0-9]*):(" + _M_TYPES + "):(" + _M_ALT + "(~" + _M_ALT + ")*)\\}"
_M_NUMBER = r"-?(([0-9]+[.,]?[0-9]*|[.,][0-9]+)([eE][-+]?[0-9]+)?)"
_M_NUMERICAL = "^(" + _M_NUMBER + ")(:" + _M_NUMBER + ")?$"


def moodle_decode(raw: str) -> str:
    """What Moodle stores of an answer or feedback text (shown as HTML)."""
    import html

    return html.unescape(raw).replace("\\}", "}").replace("\\#", "#")


def parse_cloze(qtext: str) -> list[dict]:
    """The embedded answers of a cloze question text as Moodle reads them: type, and per
    answer its fraction, text (numerical: value and tolerance, as exact fractions) and the
    feedback Moodle stores. Strict: a field Moodle would not read fails the test."""
    fields = []
    while (m := re.search(_M_FIELD, qtext, re.S)) is not None:
        typ = "NUMERICAL" if m.group(3) else "MULTICHOICE" if m.group(4) else "SHORTANSWER"
        rest = m.group(6)
        answers = []
        while rest:
            a = re.match("~?" + _M_ALT, rest, re.S)
            assert a and a.group(0), f"Moodle reads no answer in {rest[:60]!r}"
            fraction = 100.0 if a.group(1) == "=" else float(a.group(2) or 0)
            fb = moodle_decode(a.group(5)) if a.group(5) is not None else ""
            entry = {"fraction": fraction, "feedback": fb, "raw_feedback": a.group(5) or ""}
            if typ == "NUMERICAL":
                nm = re.match(_M_NUMERICAL, a.group(3), re.S)
                assert nm, f"not a number Moodle reads: {a.group(3)!r}"
                assert re.fullmatch(r"-?\d+(\.\d+)?:\d+(\.\d+)?", a.group(3)), a.group(3)
                entry["value"], entry["tol"] = (Fraction(x) for x in a.group(3).split(":"))
            else:
                entry["text"] = moodle_decode(a.group(3))
            answers.append(entry)
            rest = rest[len(a.group(0)) :]
        fields.append({"type": typ, "weight": int(m.group(1) or 1), "answers": answers})
        qtext = qtext[: m.start()] + "{#}" + qtext[m.end() :]
    return fields


def round_half_away(x: Fraction, places: int) -> Fraction:
    """``x`` rounded to ``places`` decimal places, half away from zero (as taught)."""
    scale = 10**places
    sign = -1 if x < 0 else 1
    return sign * Fraction(math.floor(abs(x) * scale + Fraction(1, 2)), scale)


def exact(v) -> Fraction:
    return Fraction(repr(v)) if isinstance(v, float) else Fraction(v)


def key_places(exp) -> int | None:
    """The places Moodle's answers are rounded to: the fewest whose rounding error the
    key's band holds (None: an exact key)."""
    band = exp.tolerance.band(exact(exp.values[0]))
    if band == 0:
        return None
    return next(p for p in range(16) if Fraction(1, 2 * 10**p) <= band)


def first_match(answers: list[dict], typed: Fraction) -> dict | None:
    """Moodle's numerical grading: the first answer whose band holds the response."""
    return next((a for a in answers if abs(typed - a["value"]) <= a["tol"]), None)


def replaced_token(canonical: str, i: int, word: str) -> str | None:
    """The canonical answer text with its ``i``-th value written as ``word`` (None when
    the text's tokens are not its values one by one)."""
    toks = list(re.finditer(r"[^\s;/]+", canonical))
    if i >= len(toks):
        return None
    t = toks[i]
    return canonical[: t.start()] + word + canonical[t.end() :]


def html_unescape(text: str) -> str:
    import html

    return html.unescape(text)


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
        assert len(questions) == len(expected_by_cat[cat])  # one whole question per variant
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
    name = q.findtext("name/text")
    assert name.startswith(ex.id)
    qtext = q.findtext("questiontext/text")
    assert common.variant_code(ex) in qtext and common.variant_code(ex) in name
    # a random draw gives any student this question: no student, no seed, no KIND@SEED
    assert "Student" not in qtext and (ex.student is None or ex.student not in name)
    assert ex.variant is None or ex.variant not in text_of(q)
    assert ex.seed is None or ex.seed < 10**6 or str(ex.seed) not in text_of(q)
    assert q.findtext("hidden") == "0" and float(q.findtext("penalty")) > 0
    assert "<ol>" in q.findtext("generalfeedback/text")  # the worked solution
    k = get_kind(ex.kind)
    exp, values, bands = key_of(ex)
    wrong = k.misconceptions(ex.params)
    kind = q.get("type")
    if exp.choices is not None:
        assert kind == "multichoice"
        answers = q.findall("answer")
        assert [html_unescape(a.findtext("text")) for a in answers] == list(exp.choices)
        right = [i for i, a in enumerate(answers) if a.get("fraction") == "100"]
        assert right == [int(exp.values[0])]
        why = feedback.choice_feedback(k, exp, wrong, ex.lang)
        for i, a in enumerate(answers):
            if i in why:
                assert html_unescape(a.findtext("feedback/text")) == why[i]
    elif kind == "numerical":  # one number: the same answers as a cloze field
        assert len(values) == 1
        answers = [
            {
                "fraction": float(a.get("fraction")),
                "value": Fraction(a.findtext("text")),
                "tol": Fraction(a.findtext("tolerance")),
                "feedback": a.findtext("feedback/text"),
                "raw_feedback": "",
            }
            for a in q.findall("answer")
        ]
        field = {"type": "NUMERICAL", "answers": answers}
        _check_cloze_field(k, exp, wrong, 0, field, ex.lang, values[0], bands[0], ex.params)
    else:
        assert kind == "cloze"  # several values: one question, one field per component
        fields = parse_cloze(qtext)
        assert len(fields) == len(values) == qtext.count("{1:")
        assert int(q.findtext("defaultgrade")) == len(values)
        for i, field in enumerate(fields):
            _check_cloze_field(k, exp, wrong, i, field, ex.lang, values[i], bands[i], ex.params)


def _check_cloze_field(k, exp, wrong, i, field, lang, value, band, params=None) -> None:
    right, *others = field["answers"]
    assert right["fraction"] == 100
    for a in field["answers"]:  # Moodle stores what check says, no stray backslash
        assert "\\" not in a["feedback"] and "\\" not in a.get("text", "")
        assert not re.search(r"\\[^}#]", a["raw_feedback"])  # only what Moodle undoes
    if field["type"] == "NUMERICAL":
        key = exact(exp.values[i])
        p = key_places(exp)
        centre = key if p is None or key.denominator == 1 else round_half_away(key, p)
        assert right["value"] == centre  # rounded as the statement asks: 0.666, not 0.6656…
        assert abs(key - right["value"]) <= right["tol"] and right["tol"] == exp.tolerance.band(
            centre
        )
        assert all(a["fraction"] == 0 for a in others)
        for a, b in itertools.combinations(others, 2):  # no two mistakes' bands overlap
            assert abs(a["value"] - b["value"]) >= a["tol"] + b["tol"]
        for m in wrong:  # a student who makes mistake m and rounds gets m's feedback
            if len(m.values) != len(exp.values) or exp.spellings(i, m.values[i]):
                continue
            mv = exact(m.values[i])
            typed = mv if p is None or mv.denominator == 1 else round_half_away(mv, p)
            hit = first_match(field["answers"], typed)
            if exp.tolerance.accepts_number(m.values[i], exp.values[i]) or typed == centre:
                continue  # the key's own answer (check accepts it too, or it reads as it)
            assert hit is not None and hit is not right, (m.code, typed)
            assert html_unescape(hit["feedback"]).find(k.message(m.code, lang)) >= 0
    else:  # a word, e.g. 'border', a face '+X', a colour: every spelling the kind reads
        rights = [a for a in field["answers"] if a["fraction"] == 100]
        others = [a for a in field["answers"] if a["fraction"] != 100]
        words = [a["text"] for a in rights]
        assert list(exp.spellings(i, exp.values[i])) == [
            w for w in dict.fromkeys(exp.spellings(i, exp.values[i])) if w in words
        ] or set(words) <= set(exp.spellings(i, exp.values[i]))
        if params is not None:
            canon = exp.canonical(lang)
            for w in words + [a["text"] for a in others]:
                text = replaced_token(canon, i, w)
                if text is None:
                    break
                res = k.check(params, text)
                assert res.components[i] is (w in words), (w, text)
        for a in others:
            assert a["feedback"] and html_unescape(a["feedback"]) != right_fb(lang)


def right_fb(lang: str) -> str:
    return feedback.right_feedback(lang)


def text_of(q: ET.Element) -> str:
    return "\n".join(t.text or "" for t in q.iter("text"))


def test_every_cloze_field_carries_the_misconceptions_with_feedback():
    # the slides' diffuse exercise: 'light-not-normalized' gives (0.8, 0.6, 0.2)·3 … at 0 %
    sheet = load_sheet(ROOT / "exercises" / "slides.toml", only="diffus")
    sheet = Sheet(title="s", lang="de", exercises=[sheet.get("diffus")])
    q = next(q for q in ET.fromstring(moodle.moodle_xml(sheet)) if q.get("type") == "cloze")
    fields = parse_cloze(q.findtext("questiontext/text"))
    k = get_kind("diffuse")
    ex = sheet.exercises[0]
    codes = {m.code for m in k.misconceptions(ex.params)}
    for field in fields:
        assert field["answers"][0]["fraction"] == 100
        seen = {a["feedback"] for a in field["answers"][1:]}
        assert all(a["fraction"] == 0 for a in field["answers"][1:])
        assert len(field["answers"]) > 1
        assert seen <= {feedback.shared_feedback(k, [c], "de") for c in codes} | {
            f for f in seen if "verschiedene Fehler entstehen" in f
        }
    qtext = q.findtext("questiontext/text")
    # the key 0.66564023547028… as the statement asks for it (3 places), Moodle's band ½·10⁻³
    assert "{1:NUMERICAL:=0.666:0.0005#Richtig.~" in qtext
    # the example: "L = (l − x)/|l − x|", never "(l − x)\/|l − x|"
    assert "(l − x)/|l − x|" in qtext and "\\/" not in qtext


def test_a_value_two_misconceptions_share_names_both():
    from cgtutor.kinds.base import Misconception

    ex = load_sheet(ROOT / "exercises" / "slides.toml", only="diffus").get("diffus")
    k = get_kind("diffuse")
    exp = k.expected(ex.params)
    a, b = "light-not-normalized", "normal-not-normalized"
    same = (Fraction(2), Fraction(3), Fraction(4))
    wrong = [Misconception(a, same), Misconception(b, same)]
    for lang in ("de", "en"):
        (w,) = feedback.component_wrongs(k, exp, wrong, 0, lang)
        assert w.codes == (a, b)
        assert k.message(a, lang) in w.feedback and k.message(b, lang) in w.feedback
        assert ("2 verschiedene Fehler" if lang == "de" else "2 different mistakes") in (w.feedback)
        field = moodle.cloze_field(k, exp, wrong, 0, lang)
        (parsed,) = parse_cloze(field)
        assert [x["fraction"] for x in parsed["answers"]] == [100, 0]  # one answer for both
        assert html_unescape(parsed["answers"][1]["feedback"]) == w.feedback


def test_moodle_cdata_survives_a_closing_marker():
    cd = moodle._Cdata("x")
    tok = cd.token("a]]>b")
    xml = cd.fill(f"<t>{tok}</t>")
    assert ET.fromstring(xml).text == "a]]>b"


# ------------------------------------------------------------------------------------------
# GIFT: a parser of its grammar (numerical, short answer, multiple choice, feedback)
# ------------------------------------------------------------------------------------------

GIFT_NUMBER = r"-?\d+(?:\.\d+)?"  # GIFT's numbers: plain decimals, no exponent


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


def _unescaped(text: str, chars: str) -> list[str]:
    """The unescaped characters of ``chars`` in ``text``."""
    return [ch for ch in re.sub(r"\\.", "", text) if ch in chars]


def _gift_answers(block: str) -> dict:
    """One answer block (between ``{`` and ``}``) by the GIFT grammar."""
    general = None
    parts = re.split(r"(?<!\\)####", block)
    if len(parts) > 1:
        *head, general = parts
        block = "####".join(head)
        general = gift_unescape(general).strip()
    block = block.strip()
    if block.startswith("#"):  # numerical
        body = block[1:].strip()
        answers = []
        if not body.startswith("="):
            m = re.fullmatch(rf"({GIFT_NUMBER}):({GIFT_NUMBER})(?:#(.*))?", body, re.S)
            assert m, f"not a numerical answer: {body[:80]!r}"
            answers.append((100.0, float(m.group(1)), float(m.group(2)), m.group(3) or ""))
        else:
            for raw in [a for a in re.split(r"(?<!\\)=", body) if a.strip()]:
                m = re.fullmatch(
                    rf"\s*(?:%(-?\d+(?:\.\d+)?)%)?({GIFT_NUMBER}):({GIFT_NUMBER})(?:#(.*?))?\s*",
                    raw,
                    re.S,
                )
                assert m, f"not a numerical answer: {raw[:80]!r}"
                fraction = float(m.group(1)) if m.group(1) is not None else 100.0
                fb = gift_unescape(m.group(4) or "").strip()
                answers.append((fraction, float(m.group(2)), float(m.group(3)), fb))
        return {"type": "numerical", "answers": answers, "general": general}
    opts = re.findall(r"(?<!\\)([=~])((?:\\.|[^=~\\])*)", block)
    assert opts and re.sub(r"(?<!\\)[=~]((?:\\.|[^=~\\])*)", "", block).strip() == ""
    answers = []
    for mark, raw in opts:
        m = re.fullmatch(r"\s*(?:%(-?\d+(?:\.\d+)?)%)?((?:\\.|[^#\\])*)(?:#(.*))?", raw, re.S)
        assert m, raw
        assert not _unescaped(m.group(2), "{}#:"), f"unescaped syntax in {raw!r}"
        fraction = float(m.group(1)) if m.group(1) else (100.0 if mark == "=" else 0.0)
        fb = gift_unescape(m.group(3) or "").strip()
        answers.append((fraction, gift_unescape(m.group(2)).strip(), fb))
    kind = "multichoice" if any(mark == "~" for mark, _ in opts) else "shortanswer"
    return {"type": kind, "answers": answers, "general": general}


def parse_gift(text: str) -> list[dict]:
    """Questions as dicts: category, name, format, body, type, answers (fraction, value or
    text, [tolerance,] feedback) and the general feedback. Strict: text GIFT would read
    differently (an unescaped ``{ } ~ = #`` in a name or text, a category over two lines, a
    number with an exponent, text after the answer block) fails the test."""
    questions = []
    category = None
    for block in re.split(r"\n\s*\n", text.strip()):
        lines = [ln for ln in block.splitlines() if not ln.startswith("//")]
        if not lines:
            continue
        if lines[0].startswith("$CATEGORY:"):
            assert len(lines) == 1, "a category is one line"
            category = lines[0].removeprefix("$CATEGORY:").strip()
            continue
        q = "\n".join(lines)
        assert "\n" not in q, "a question on several lines"
        assert q.startswith("::"), q[:40]
        end = gift_split(q, 2, "::", "::")
        assert not _unescaped(q[2:end], "{}~=#:"), "unescaped syntax in a name"
        name = gift_unescape(q[2:end])
        rest = q[end + 2 :]
        fmt = None
        m = re.match(r"\[(html|moodle|plain|markdown)\]", rest)
        if m:
            fmt, rest = m.group(1), rest[m.end() :]
        open_at = gift_split(rest, 0, "body", "{")
        close_at = gift_split(rest, open_at + 1, "{", "}")
        assert rest[close_at + 1 :].strip() == "", "text after the answer"
        assert not _unescaped(rest[:open_at], "}~=#"), "unescaped syntax in the text"
        body = gift_unescape(rest[:open_at]).strip()
        ans = _gift_answers(rest[open_at + 1 : close_at])
        questions.append({"category": category, "name": name, "format": fmt, "body": body, **ans})
    return questions


def check_gift(sheet: Sheet, questions: list[dict]) -> None:
    """Every variant is one question in its exercise's category, carrying the key and each
    misconception with check's feedback; no student, no seed."""
    variants = expand_variants(sheet).exercises
    assert len(questions) == len(variants)
    for q, ex in zip(questions, variants, strict=True):
        k = get_kind(ex.kind)
        exp, values, bands = key_of(ex)
        wrong = k.misconceptions(ex.params)
        lang = ex.lang
        assert q["category"] == moodle.moodle_category(sheet, ex.id)
        assert q["name"].startswith(ex.id) and q["format"] == "html"
        assert common.variant_code(ex) in q["body"] and "Student" not in q["body"]
        assert ex.seed is None or ex.seed < 10**6 or str(ex.seed) not in q["body"] + q["name"]
        assert q["general"] and "<ol>" in q["general"]  # the worked solution
        if exp.choices is not None:
            assert q["type"] == "multichoice"
            assert [html_unescape(t) for _, t, _ in q["answers"]] == list(exp.choices)
            assert [f for f, _, _ in q["answers"]].index(100.0) == int(exp.values[0])
            why = feedback.choice_feedback(k, exp, wrong, lang)
            for i, (_, _, fb) in enumerate(q["answers"]):
                if i in why:
                    assert html_unescape(fb) == why[i]
        elif len(values) == 1 and record.is_numeric_text(record.component_text(exp, 0, lang)):
            assert q["type"] == "numerical"
            (f0, v0, t0, _), *others = q["answers"]
            assert f0 == 100 and close(v0, values[0]) and close(t0, bands[0])
            wrongs = [
                w
                for w in feedback.component_wrongs(k, exp, wrong, 0, lang)
                if record.is_numeric_text(w.text)
            ]
            assert len(others) == len(wrongs)
            for (f, v, _, fb), w in zip(others, wrongs, strict=True):
                assert f == 0 and close(v, float(w.value)) and html_unescape(fb) == w.feedback
        elif len(values) == 1:
            assert q["type"] == "shortanswer"
            texts = [t for f, t, _ in q["answers"] if f == 100]
            assert record.component_text(exp, 0, lang) in texts
            for f, t, fb in q["answers"]:
                if f == 0:
                    res = k.check(ex.params, t, lang)
                    assert (
                        res.feedback == html_unescape(fb)
                        or "verschieden" in fb
                        or ("different" in fb)
                    )
        else:  # several values: the whole exercise as one multiple-choice question
            assert q["type"] == "multichoice"
            rights = [t for f, t, _ in q["answers"] if f == 100]
            assert rights == [exp.canonical(lang)]
            options = feedback.whole_wrongs(k, exp, wrong, lang)
            assert sorted((t, html_unescape(fb)) for f, t, fb in q["answers"] if f == 0) == sorted(
                (w.text, w.feedback) for w in options
            )
            for w in options:
                res = k.check(ex.params, w.text, lang)  # what check says to this answer
                assert res.verdict is not Verdict.CORRECT
                if len(w.codes) == 1 and res.code == w.codes[0]:
                    assert res.feedback == w.feedback


@pytest.mark.parametrize("kind", AVAILABLE)
@pytest.mark.parametrize("which", ["shared", "roster"])
def test_gift_parses_back_to_the_key(kind, which):
    sheet = shared_sheet(kind) if which == "shared" else roster_sheet(kind)
    check_gift(sheet, parse_gift(gift.gift(sheet)))


def variants_sheet(kind: str, n: int, lang: str = "de") -> Sheet:
    from generated import generate  # one generation per (kind, seed) in this process

    exercises = [generate(kind, seed, lang=lang, ex_id=f"{kind}-{seed}") for seed in range(n)]
    return Sheet(title=f"{n} {kind}", lang=lang, exercises=exercises, meta={"name": "v"})


@pytest.mark.parametrize("kind", AVAILABLE)
def test_gift_of_many_variants_parses(kind):
    sheet = variants_sheet(kind, 20)  # every code occurs by seed 14 (test_kinds_meta)
    check_gift(sheet, parse_gift(gift.gift(sheet)))


@pytest.mark.full  # 18,000 questions
@pytest.mark.parametrize("kind", AVAILABLE)
def test_gift_of_1000_variants_per_kind_parses(kind):
    sheet = variants_sheet(kind, 1000)
    check_gift(sheet, parse_gift(gift.gift(sheet)))


TINY_KEY_SHEET = """
title = "tiny"
lang = "en"
[[exercise]]
id = "tiny"
kind = "specular"
point = [0, 0, 0]
normal = [0, 0, 1]
observer = [5, 0, 1]
lights = [{ position = [-1, 0, 4], color = [1, 1, 1] }]
reflectance = { specular = [1, 0.5, 0.25] }
shininess = 30
model = "phong"
tolerance = { relative = 0.001 }
"""


def test_a_key_below_1e_4_is_plain_decimal_in_gift_and_moodle():
    from cgtutor.sheets.sheet import parse_sheet

    sheet = parse_sheet(TINY_KEY_SHEET)
    (ex,) = sheet.exercises
    exp = get_kind(ex.kind).expected(ex.params)
    assert 0 < min(float(v) for v in exp.values) < 1e-4
    text = gift.gift(sheet)
    (q,) = parse_gift(text)
    assert all(not re.search(r"\d[eE][-+]?\d", a[1]) for a in q["answers"])
    check_gift(sheet, [q])
    q = next(q for q in ET.fromstring(moodle.moodle_xml(sheet)) if q.get("type") == "cloze")
    qtext = q.findtext("questiontext/text")
    fields = parse_cloze(qtext)  # numbers are plain decimals, or the parser fails
    assert close(fields[0]["answers"][0]["value"], float(exp.values[0]))
    assert common.plain_decimal(2.0370359763344249e-10) == "0.00000000020370359763344249"


def test_gift_refuses_what_it_cannot_carry():
    exp_sheet = variants_sheet("diffuse", 1)
    k = get_kind("diffuse")
    ex = exp_sheet.exercises[0]
    # a diffuse exercise whose mistakes were all removed: no whole answer to choose from
    orig = k.misconceptions
    try:
        k.misconceptions = lambda params: []  # type: ignore[method-assign]
        with pytest.raises(gift.GiftError, match="moodle-xml"):
            gift.gift(exp_sheet)
    finally:
        k.misconceptions = orig  # type: ignore[method-assign]
    assert ex.id in gift.gift(exp_sheet)


@settings(deadline=None, max_examples=200)
@given(st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=40))
def test_gift_escape_round_trips(text):
    flat = " ".join(text.split("\n"))
    escaped = gift.gift_escape(flat)
    for ch in "~=#{}:":
        assert re.search(rf"(?<!\\){re.escape(ch)}", escaped.replace("\\\\", "")) is None
    assert gift_unescape(escaped) == re.sub(r"\s*\n\s*", " ", flat)


@settings(deadline=None, max_examples=300)
@given(st.text(alphabet=st.sampled_from("\\~=#{}:ab \n\t\r\u2028\xa0"), max_size=30) | st.text())
def test_gift_escape_is_the_rule(text):
    """The table holds to the rule as a regular expression states it: a backslash before
    each special character, and a line break with the blanks around it one space."""
    rule = re.sub(r"\s*\n\s*", " ", re.sub(r"([\\~=#{}:])", r"\\\1", text))
    assert gift.gift_escape(text) == rule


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


@pytest.mark.tex
@pytest.mark.parametrize("kind", AVAILABLE)
def test_latex_compiles(tmp_path, kind, pdflatex):
    for n, doc in enumerate(latex_docs(kind)):
        res = pdflatex(tmp_path, f"doc{n}", doc)
        assert res.returncode == 0, res.stdout[-3000:]
        assert (tmp_path / f"doc{n}.pdf").stat().st_size > 1000


@pytest.mark.tex
def test_slides_latex_compiles(tmp_path, pdflatex):
    sheet = load_sheet(ROOT / "exercises" / "slides.toml")
    if not all(importlib.util.find_spec(KIND_MODULES[e.kind]) for e in sheet.exercises):
        pytest.skip("a kind of the slides is not written yet")
    for sol in (False, True):
        doc = latex.sheet_latex(sheet, solutions=sol)
        res = pdflatex(tmp_path, f"slides{int(sol)}", doc)
        assert res.returncode == 0, res.stdout[-3000:]


# ------------------------------------------------------------------------------------------
# the command
# ------------------------------------------------------------------------------------------


@pytest.mark.usefixtures("english")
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


def test_lms_places_of_a_fixed_band_are_those_of_every_value():
    """lms_places finds the places of a band that does not depend on the value (places,
    absolute) once; they are the places the rule gives for any value, and a relative band's
    still follow the value."""
    from fractions import Fraction

    from cgtutor.answers import Tolerance
    from cgtutor.answers.limits import MAX_PLACES
    from cgtutor.outputs.lms import lms_places

    def rule(tol: Tolerance, v: Fraction) -> int | None:
        band = tol.band(v)
        if band <= 0:
            return None
        return next((p for p in range(MAX_PLACES + 1) if Fraction(1, 2 * 10**p) <= band),
                    MAX_PLACES)  # fmt: skip

    for tol in (Tolerance.places(3), Tolerance.absolute(Fraction(1, 40)), Tolerance.absolute(0),
                Tolerance.relative(Fraction(1, 100))):  # fmt: skip
        for v in (Fraction(0), Fraction(1, 3), Fraction(-250), Fraction(7, 10**6), 0.1, 12.5):
            assert lms_places(tol, v) == rule(tol, Fraction(v)), (tol, v)


# (100 and 20201/200 are 1 % apart one way only: a relative band is the second value's)
_OPTION_VALUES = st.sampled_from([Fraction(1, 2), 0.5, Fraction(1, 3), 0.3333, Fraction(0), 0.0,
                                  Fraction(-2, 7), 1e-9, 12.5, Fraction(25, 2), Fraction(100),
                                  Fraction(20201, 200)])  # fmt: skip


@settings(max_examples=150, deadline=None)
@given(st.integers(1, 4).flatmap(lambda n: st.lists(
    st.lists(_OPTION_VALUES, min_size=n, max_size=n), min_size=1, max_size=9)))  # fmt: skip
def test_agreements_are_every_pair_compared(options):
    """The choice sets' comparison of every two options in every component, made once per
    distinct value, is what comparing each pair gives (a relative band: not symmetric)."""
    from cgtutor.answers.tolerance import Tolerance

    n = len(options[0])
    for tol in (Tolerance.relative(Fraction(1, 100)), Tolerance.absolute(Fraction(1, 10))):
        eq = feedback.agreements(options, n, tol.accepts_number)
        want = [[[tol.accepts_number(a[i], b[i]) for b in options] for a in options]
                for i in range(n)]  # fmt: skip
        assert eq.tolist() == want


@settings(max_examples=300, deadline=None)
@given(st.one_of(st.fractions(max_denominator=10**6).filter(lambda f: abs(f) < 10**9),
                 st.floats(-1e9, 1e9, allow_nan=False, allow_infinity=False)),
       st.sampled_from(["places:0", "places:2", "places:3", "rel:1/100", "abs:1/20"]))  # fmt: skip
@example(Fraction(1, 200), "places:2")  # ties: half away from zero
@example(-0.125, "places:2")
@example(2.675, "places:2")  # a float as its shortest repr: 2.68
@example(Fraction(5, 2), "places:0")
def test_an_lms_value_is_the_key_rounded_as_its_text_says(value, how):
    """lms_value and lms_number round on integers; they are what reading back the number
    format_number writes to the LMS places gives (half away from zero, a float as its
    shortest repr), and that number's text."""
    from cgtutor.answers import format_number
    from cgtutor.answers.tolerance import Tolerance
    from cgtutor.outputs.common import plain_decimal
    from cgtutor.outputs.lms import lms_number, lms_places, lms_value

    kind, arg = how.split(":")
    tol = (Tolerance.places(int(arg)) if kind == "places" else
           Tolerance.relative(Fraction(arg)) if kind == "rel" else
           Tolerance.absolute(Fraction(arg)))  # fmt: skip
    p = lms_places(tol, value)
    x = Fraction(repr(value)) if isinstance(value, float) else Fraction(value)
    want = x if p is None or x.denominator == 1 else Fraction(format_number(value, p, "en"))
    assert lms_value(tol, value) == want
    text = lms_number(tol, value)
    assert Fraction(text) == want
    assert text == (plain_decimal(want) if p is None or want.denominator == 1
                    else format_number(want, p, "en"))  # fmt: skip
