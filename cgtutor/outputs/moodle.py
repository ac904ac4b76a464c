"""Moodle XML: cloze questions with HTML statements, figures and worked solutions."""

from __future__ import annotations

import hashlib
import html
import io
import json
import re
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from fractions import Fraction
from typing import Any, TextIO

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Expected, Figure, Kind, Misconception, Statement, tr
from cgtutor.outputs.common import (
    _lang_of,
    _sheet_name,
    by_id,
    clean_text,
    identity_line,
    one_line,
    plain_decimal,
    variant_code,
)
from cgtutor.outputs.feedback import (
    choice_feedback,
    component_wrongs,
    right_feedback,
)
from cgtutor.outputs.latex import tex_math
from cgtutor.outputs.markdown import MASK_SYMBOLS, _figure_rows, figure_notes, mask_marked_symbols
from cgtutor.outputs.record import bands, component_text, is_numeric_text
from cgtutor.sheets.sheet import Exercise, Sheet

#: Moodle: the mark of one question (a cloze question: of each embedded answer).
MOODLE_DEFAULT_GRADE = 1
#: Moodle: the penalty per wrong try in interactive mode (Moodle's own default).
MOODLE_PENALTY = "0.3333333"
#: Moodle: the category path prefix (``$course$`` = the course's default category).
MOODLE_CATEGORY_ROOT = "$course$/top"


# ---------------------------------------------------------------------------------------------
# HTML (for Moodle)
# ---------------------------------------------------------------------------------------------


def html_text(text: str) -> str:
    """Text as HTML: control characters replaced (XML 1.0), ``& < >`` escaped, and ``{ }``
    as character references, so that no text from a sheet or roster (``{1:MULTICHOICE:=a~b}``
    in a title) becomes a graded field of a cloze question."""
    out = html.escape(clean_text(text), quote=False)
    return out.replace("{", "&#123;").replace("}", "&#125;")


def html_line(text: str) -> str:
    """:func:`html_text` on one line (names, ids, titles)."""
    return html_text(one_line(text))


def _html_rgb(c: Sequence[Any]) -> str:
    r, g, b = (max(0, min(255, round(float(x) * 255))) for x in c[:3])
    return f"#{r:02x}{g:02x}{b:02x}"


def figure_html(fig: Figure, lang: str) -> str:
    """A figure as an HTML table (colours as cell backgrounds), rows labelled and noted as in
    Markdown."""
    header, rows = _figure_rows(fig, lang)
    parts = []
    if fig.caption:
        parts.append(f"<p><strong>{html_line(fig.caption)}</strong></p>")
    parts.append('<table border="1" style="border-collapse:collapse">')
    parts.append("<tr>" + "".join(f"<th>{html_line(h)}</th>" for h in header) + "</tr>")
    colors = fig.data.get("cells") if fig.type == "colors" else None
    for i, row in enumerate(rows):
        cells = [f"<td>{html_line(row[0])}</td>"] if colors is not None else []
        for j, c in enumerate(row[1:] if colors is not None else row):
            if colors is not None:
                bg = _html_rgb(colors[i][j])
                cells.append(f'<td style="background:{bg}">{html_line(c)}</td>')
            else:
                cells.append(f"<td>{html_line(c)}</td>")
        parts.append("<tr>" + "".join(cells) + "</tr>")
    parts.append("</table>")
    symbols = mask_marked_symbols(fig, MASK_SYMBOLS) if fig.type == "mask" else []
    parts += [f"<p><small>{html_line(n)}</small></p>" for n in figure_notes(fig, lang, symbols)]
    return "".join(parts)


def statement_html(st: Statement, lang: str, identity: str = "") -> str:
    """A statement as HTML: paragraphs, figures, the answer format in italics."""
    parts = []
    if identity:
        parts.append(f"<p><small>{html_line(identity)}</small></p>")
    parts += [f"<p>{html_text(p)}</p>" for p in st.text.split("\n") if p.strip()]
    parts += [figure_html(f, lang) for f in st.figures]
    if st.answer_format:
        parts.append(f"<p><em>{html_text(st.answer_format)}</em></p>")
    return "".join(parts)


def solution_html(ex: Exercise, lang: str) -> str:
    """The worked solution as HTML (steps as a list; math in ``\\( … \\)`` for MathJax)."""
    sol = get_kind(ex.kind).explain(ex.params, lang)
    items = []
    for s in sol.steps:
        bits = [f"<strong>{html_text(s.title)}</strong>"]
        for plain, texf in (
            (s.formula, s.formula_tex),
            (s.substitution, s.substitution_tex),
            (s.exact, s.exact_tex),
        ):
            if texf:
                bits.append(html.escape(clean_text(rf"\({tex_math(texf, lang)}\)"), quote=False))
            elif plain:
                bits.append(html_text(plain))
        if s.decimal and s.decimal != s.exact:
            bits.append("≈ " + html_text(s.decimal))
        if s.note:
            bits.append(f"<em>{html_text(s.note)}</em>")
        items.append("<li>" + "<br>".join(bits) + "</li>")
    ans = html_text(sol.answer_exact)
    if sol.answer_decimal and sol.answer_decimal != sol.answer_exact:
        ans += " ≈ " + html_text(sol.answer_decimal)
    out = "<ol>" + "".join(items) + "</ol>"
    out += f"<p><strong>{tr(lang, de='Ergebnis', en='Answer')}:</strong> {ans}</p>"
    out += "".join(f"<p><em>{html_text(c)}</em></p>" for c in sol.conventions)
    return out


# ---------------------------------------------------------------------------------------------
# Moodle XML
# ---------------------------------------------------------------------------------------------


class _Cdata:
    """Placeholders for CDATA sections: ElementTree cannot write CDATA, so texts are stored
    under unique tokens and substituted after serialisation (``]]>`` inside is split)."""

    def __init__(self, salt: str):
        self.nonce = hashlib.sha256(salt.encode("utf-8", "surrogatepass")).hexdigest()[:16]
        self.texts: list[str] = []

    def token(self, text: str) -> str:
        self.texts.append(clean_text(text))
        return f"@@cdata-{self.nonce}-{len(self.texts) - 1}@@"

    def fill(self, xml_text: str) -> str:
        def sub(m: re.Match[str]) -> str:
            body = self.texts[int(m.group(1))].replace("]]>", "]]]]><![CDATA[>")
            return "<![CDATA[" + body + "]]>"

        return re.sub(rf"@@cdata-{self.nonce}-(\d+)@@", sub, xml_text)


def _text_el(
    parent: ET.Element, tag: str, text: str, cdata: _Cdata | None = None, fmt: str | None = None
) -> ET.Element:
    el = ET.SubElement(parent, tag, {"format": fmt} if fmt else {})
    t = ET.SubElement(el, "text")
    t.text = cdata.token(text) if cdata else clean_text(text)
    return el


def _cloze_escape(text: str) -> str:
    """Escape a cloze answer or feedback text (``}`` ``#`` ``~`` ``/`` ``"`` ``\\`` are
    syntax)."""
    return re.sub(r'([}#~/"\\])', r"\\\1", text)


def _cloze_feedback(text: str) -> str:
    """A feedback text inside a cloze field: HTML without quotes' entities (their ``#``
    would need escaping), then the cloze escapes."""
    return _cloze_escape(html.escape(one_line(text), quote=False))


def _question_common(
    q: ET.Element,
    name: str,
    text_html: str,
    feedback_html: str,
    grade: int,
    cdata: _Cdata,
    idnumber: str,
) -> None:
    _text_el(q, "name", name)
    _text_el(q, "questiontext", text_html, cdata, "html")
    _text_el(q, "generalfeedback", feedback_html, cdata, "html")
    ET.SubElement(q, "defaultgrade").text = str(grade)
    ET.SubElement(q, "penalty").text = MOODLE_PENALTY
    ET.SubElement(q, "hidden").text = "0"
    ET.SubElement(q, "idnumber").text = clean_text(idnumber)


def _question_name(ex: Exercise, lang: str) -> str:
    """The question's name: exercise, kind and code, never a student (a random draw from
    the exercise's category may give any student any variant)."""
    return one_line(f"{ex.id} ({get_kind(ex.kind).title(lang)}, {variant_code(ex)})")


def moodle_category(sheet: Sheet, ref: str) -> str:
    """The Moodle category path of exercise ``ref`` (one category per exercise)."""
    top = " ".join(one_line(_sheet_name(sheet) or sheet.title or "cgtutor").split())
    name = " ".join(one_line(ref).split()) or "-"
    return f"{MOODLE_CATEGORY_ROOT}/{top.replace('/', '-')}/{name.replace('/', '-')}"


def moodle_xml(sheet: Sheet, *, lang: str | None = None) -> str:
    """The sheet as Moodle quiz XML (one category per exercise, one question per variant).

    Single values become ``numerical`` questions (``<tolerance>`` = the key's absolute band),
    several values one ``cloze`` question with ``{1:NUMERICAL:=value:tolerance#…}`` per
    component (``SHORTANSWER`` for a component written as a word, e.g. ``border``), choices
    a ``multichoice`` question. Every named misconception's answer is offered at 0 % with
    ``check``'s feedback (:mod:`cgtutor.outputs.feedback`). Texts are HTML in CDATA, valid
    XML 1.0 whatever the sheet holds; the worked solution is the general feedback. No
    question names a student: Moodle's random question may give anyone any variant.
    """
    buf = io.StringIO()
    write_moodle_xml(sheet, buf, lang=lang)
    return buf.getvalue()


def write_moodle_xml(sheet: Sheet, out: TextIO, *, lang: str | None = None) -> None:
    """:func:`moodle_xml` written to ``out`` one question at a time (bounded memory): each
    question is built, indented and serialised on its own, exactly as the whole quiz's
    ``ET.indent`` and ``ET.tostring`` would write it."""
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    cdata = _Cdata(
        json.dumps(
            [sheet.title, [e.to_table() for e in sheet.exercises]], sort_keys=True, default=str
        )
    )
    out.write('<?xml version="1.0" encoding="UTF-8"?>\n')
    opened = False

    def emit(holder: ET.Element) -> None:
        nonlocal opened
        for q in holder:
            ET.indent(q, level=1)  # as ET.indent(quiz) indents a question
            body = ET.tostring(q, encoding="unicode")
            for t in cdata.texts:
                if f"@@cdata-{cdata.nonce}-" in t:  # pragma: no cover - a text with the token
                    raise ValueError("a text contains the CDATA placeholder")
            out.write(("" if opened else "<quiz>") + "\n  " + cdata.fill(body))
            cdata.texts.clear()
            opened = True

    for ref, variants in by_id(sheet):
        holder = ET.Element("quiz")
        cat = ET.SubElement(holder, "question", {"type": "category"})
        _text_el(cat, "category", moodle_category(sheet, ref))
        _text_el(cat, "info", "", None, "html")
        emit(holder)
        for n, ex in enumerate(variants, 1):
            holder = ET.Element("quiz")
            _moodle_question(holder, ex, lg, name, cdata, f"{one_line(ref)}:{n}:{variant_code(ex)}")
            emit(holder)
    out.write("\n</quiz>\n" if opened else "<quiz />\n")


def _answer_el(
    q: ET.Element, fraction: str, text: str, feedback: str, tolerance: str | None = None
) -> None:
    a = ET.SubElement(q, "answer", {"fraction": fraction, "format": "moodle_auto_format"})
    ET.SubElement(a, "text").text = clean_text(text)
    if tolerance is not None:
        ET.SubElement(a, "tolerance").text = tolerance
    _text_el(a, "feedback", html_text(feedback), None, "html")


def _moodle_question(
    quiz: ET.Element, ex: Exercise, lang: str, sheet_name: str | None, cdata: _Cdata, idnumber: str
) -> None:
    k = get_kind(ex.kind)
    exp = k.expected(ex.params)
    wrong = k.misconceptions(ex.params)
    st = k.statement(ex.params, lang)
    text = statement_html(st, lang, identity_line(ex, sheet_name, lang, with_student=False))
    feedback = solution_html(ex, lang)
    qname = _question_name(ex, lang)
    if exp.choices is not None:
        q = ET.SubElement(quiz, "question", {"type": "multichoice"})
        _question_common(q, qname, text, feedback, MOODLE_DEFAULT_GRADE, cdata, idnumber)
        ET.SubElement(q, "single").text = "true"
        ET.SubElement(q, "shuffleanswers").text = "0"
        ET.SubElement(q, "answernumbering").text = "none"
        right = int(exp.values[0])
        why = choice_feedback(k, exp, wrong, lang)
        for i, choice in enumerate(exp.choices):
            a = ET.SubElement(
                q, "answer", {"fraction": "100" if i == right else "0", "format": "html"}
            )
            ET.SubElement(a, "text").text = html_line(choice)
            fb = right_feedback(lang) if i == right else why.get(i, "")
            _text_el(a, "feedback", html_text(fb), None, "html")
        return
    band = bands(exp)
    if len(exp.values) == 1 and is_numeric_text(component_text(exp, 0, "en")):
        q = ET.SubElement(quiz, "question", {"type": "numerical"})
        _question_common(q, qname, text, feedback, MOODLE_DEFAULT_GRADE, cdata, idnumber)
        _answer_el(
            q, "100", plain_decimal(exp.values[0]), right_feedback(lang), plain_decimal(band[0])
        )
        for w in component_wrongs(k, exp, wrong, 0, lang):
            tol = plain_decimal(exp.tolerance.band(Fraction(w.value)))
            _answer_el(q, "0", plain_decimal(w.value), w.feedback, tol)
        ET.SubElement(q, "unitgradingtype").text = "0"
        ET.SubElement(q, "unitpenalty").text = "0.1000000"
        ET.SubElement(q, "showunits").text = "3"
        ET.SubElement(q, "unitsleft").text = "0"
        return
    fields = []
    for i, label in enumerate(exp.labels):
        fields.append(
            f"<tr><td>{html_line(label)}</td><td>{cloze_field(k, exp, wrong, i, lang)}</td></tr>"
        )
    cloze_text = text + "<table>" + "".join(fields) + "</table>"
    q = ET.SubElement(quiz, "question", {"type": "cloze"})
    _question_common(q, qname, cloze_text, feedback, len(exp.values), cdata, idnumber)


def cloze_field(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], i: int, lang: str
) -> str:
    """The cloze field of component ``i``: ``{1:NUMERICAL:=value:tolerance#right~%0%…}`` with
    each misconception's value at 0 % and its feedback (``SHORTANSWER`` for a word)."""
    ok = _cloze_feedback(right_feedback(lang))
    word = component_text(exp, i, lang)
    wrongs = component_wrongs(kind, exp, wrong, i, lang)
    if is_numeric_text(word):
        band = exp.tolerance.band(Fraction(exp.values[i]))
        parts = [f"={plain_decimal(exp.values[i])}:{plain_decimal(band)}#{ok}"]
        for w in wrongs:
            if not is_numeric_text(w.text):
                continue  # e.g. 'border' where a number is asked: the field cannot hold it
            tol = plain_decimal(exp.tolerance.band(Fraction(w.value)))
            parts.append(f"%0%{plain_decimal(w.value)}:{tol}#{_cloze_feedback(w.feedback)}")
        return "{1:NUMERICAL:" + "~".join(parts) + "}"
    words = dict.fromkeys([word, component_text(exp, i, "en"), component_text(exp, i, "de")])
    parts = [f"={_cloze_escape(html_line(w))}#{ok}" for w in words]
    rights = {w.casefold() for w in words}
    for w in wrongs:
        if w.text.casefold() not in rights:
            parts.append(f"%0%{_cloze_escape(html_line(w.text))}#{_cloze_feedback(w.feedback)}")
    return "{1:SHORTANSWER:" + "~".join(parts) + "}"
