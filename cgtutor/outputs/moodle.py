"""Moodle XML: cloze questions with HTML statements, figures and worked solutions."""

from __future__ import annotations

import hashlib
import html
import json
import re
import xml.etree.ElementTree as ET

#: Version tag of the JSON export (bump on incompatible changes).
from collections.abc import Sequence
from typing import Any

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Figure, Statement, tr
from cgtutor.outputs.common import (
    _by_id,
    _lang_of,
    _sheet_name,
    expanded,
    identity_line,
    number_text,
    printable,
    variant_code,
)
from cgtutor.outputs.markdown import _figure_rows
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


def _html_rgb(c: Sequence[Any]) -> str:
    r, g, b = (max(0, min(255, round(float(x) * 255))) for x in c[:3])
    return f"#{r:02x}{g:02x}{b:02x}"


def figure_html(fig: Figure, lang: str) -> str:
    """A figure as an HTML table (colours as cell backgrounds)."""
    header, rows = _figure_rows(fig, lang)
    parts = []
    if fig.caption:
        parts.append(f"<p><strong>{html.escape(fig.caption)}</strong></p>")
    parts.append('<table border="1" style="border-collapse:collapse">')
    parts.append("<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>")
    colors = fig.data.get("cells") if fig.type == "colors" else None
    for i, row in enumerate(rows):
        cells = [f"<td>{html.escape(row[0])}</td>"] if colors is not None else []
        for j, c in enumerate(row[1:] if colors is not None else row):
            if colors is not None:
                bg = _html_rgb(colors[i][j])
                cells.append(f'<td style="background:{bg}">{html.escape(c)}</td>')
            else:
                cells.append(f"<td>{html.escape(c)}</td>")
        parts.append("<tr>" + "".join(cells) + "</tr>")
    parts.append("</table>")
    return "".join(parts)


def statement_html(st: Statement, lang: str, identity: str = "") -> str:
    """A statement as HTML: paragraphs, figures, the answer format in italics."""
    parts = []
    if identity:
        parts.append(f"<p><small>{html.escape(identity)}</small></p>")
    parts += [f"<p>{html.escape(p)}</p>" for p in st.text.split("\n") if p.strip()]
    parts += [figure_html(f, lang) for f in st.figures]
    if st.answer_format:
        parts.append(f"<p><em>{html.escape(st.answer_format)}</em></p>")
    return "".join(parts)


def solution_html(ex: Exercise, lang: str) -> str:
    """The worked solution as HTML (steps as a list; math in ``\\( … \\)`` for MathJax)."""
    sol = get_kind(ex.kind).explain(ex.params, lang)
    items = []
    for s in sol.steps:
        bits = [f"<strong>{html.escape(s.title)}</strong>"]
        for plain, texf in (
            (s.formula, s.formula_tex),
            (s.substitution, s.substitution_tex),
            (s.exact, s.exact_tex),
        ):
            if texf:
                bits.append(html.escape(rf"\({texf}\)"))
            elif plain:
                bits.append(html.escape(plain))
        if s.decimal and s.decimal != s.exact:
            bits.append("≈ " + html.escape(s.decimal))
        if s.note:
            bits.append(f"<em>{html.escape(s.note)}</em>")
        items.append("<li>" + "<br>".join(bits) + "</li>")
    ans = html.escape(sol.answer_exact)
    if sol.answer_decimal and sol.answer_decimal != sol.answer_exact:
        ans += " ≈ " + html.escape(sol.answer_decimal)
    out = "<ol>" + "".join(items) + "</ol>"
    out += f"<p><strong>{tr(lang, de='Ergebnis', en='Answer')}:</strong> {ans}</p>"
    out += "".join(f"<p><em>{html.escape(c)}</em></p>" for c in sol.conventions)
    return out


# ---------------------------------------------------------------------------------------------
# Moodle XML
# ---------------------------------------------------------------------------------------------


class _Cdata:
    """Placeholders for CDATA sections: ElementTree cannot write CDATA, so texts are stored
    under unique tokens and substituted after serialisation (``]]>`` inside is split)."""

    def __init__(self, salt: str):
        self.nonce = hashlib.sha256(salt.encode("utf-8")).hexdigest()[:16]
        self.texts: list[str] = []

    def token(self, text: str) -> str:
        self.texts.append(text)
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
    t.text = cdata.token(text) if cdata else text
    return el


def _cloze_escape(text: str) -> str:
    """Escape a cloze answer text (``}`` ``#`` ``~`` ``/`` ``"`` ``\\`` are syntax)."""
    return re.sub(r'([}#~/"\\])', r"\\\1", text)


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
    ET.SubElement(q, "idnumber").text = idnumber


def _question_name(ex: Exercise, lang: str) -> str:
    who = f" — {printable(ex.student)}" if ex.student is not None else ""
    return f"{ex.id}{who} ({get_kind(ex.kind).title(lang)}, {variant_code(ex)})"


def moodle_category(sheet: Sheet, ref: str) -> str:
    """The Moodle category path of exercise ``ref`` (one category per exercise)."""
    top = " ".join((_sheet_name(sheet) or sheet.title or "cgtutor").split()).replace("/", "-")
    return f"{MOODLE_CATEGORY_ROOT}/{top}/{ref.replace('/', '-')}"


def moodle_xml(sheet: Sheet, *, lang: str | None = None) -> str:
    """The sheet as Moodle quiz XML (one category per exercise, one question per variant).

    Single values become ``numerical`` questions (``<tolerance>`` = the key's absolute band),
    several values one ``cloze`` question with ``{1:NUMERICAL:=value:tolerance}`` per
    component (``SHORTANSWER`` for a component written as a word, e.g. ``border``), choices
    a ``multichoice`` question. Texts are HTML in CDATA; the worked solution is the general
    feedback.
    """
    sheet = expanded(sheet)
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    cdata = _Cdata(
        json.dumps(
            [sheet.title, [e.to_table() for e in sheet.exercises]], sort_keys=True, default=str
        )
    )
    quiz = ET.Element("quiz")
    for ref, variants in _by_id(sheet):
        cat = ET.SubElement(quiz, "question", {"type": "category"})
        _text_el(cat, "category", moodle_category(sheet, ref))
        _text_el(cat, "info", "", None, "html")
        for n, ex in enumerate(variants, 1):
            _moodle_question(quiz, ex, lg, name, cdata, f"{ref}:{n}:{variant_code(ex)}")
    ET.indent(quiz)
    body = ET.tostring(quiz, encoding="unicode", xml_declaration=False)
    for t in cdata.texts:
        if f"@@cdata-{cdata.nonce}-" in t:  # pragma: no cover - a text containing the token
            raise ValueError("a text contains the CDATA placeholder")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + cdata.fill(body) + "\n"


def _moodle_question(
    quiz: ET.Element, ex: Exercise, lang: str, sheet_name: str | None, cdata: _Cdata, idnumber: str
) -> None:
    k = get_kind(ex.kind)
    exp = k.expected(ex.params)
    st = k.statement(ex.params, lang)
    text = statement_html(st, lang, identity_line(ex, sheet_name, lang))
    feedback = solution_html(ex, lang)
    qname = _question_name(ex, lang)
    if exp.choices is not None:
        q = ET.SubElement(quiz, "question", {"type": "multichoice"})
        _question_common(q, qname, text, feedback, MOODLE_DEFAULT_GRADE, cdata, idnumber)
        ET.SubElement(q, "single").text = "true"
        ET.SubElement(q, "shuffleanswers").text = "0"
        ET.SubElement(q, "answernumbering").text = "none"
        right = int(exp.values[0])
        for i, choice in enumerate(exp.choices):
            a = ET.SubElement(
                q, "answer", {"fraction": "100" if i == right else "0", "format": "html"}
            )
            ET.SubElement(a, "text").text = html.escape(choice)
            _text_el(a, "feedback", "", None, "html")
        return
    band = bands(exp)
    if len(exp.values) == 1 and is_numeric_text(component_text(exp, 0, "en")):
        q = ET.SubElement(quiz, "question", {"type": "numerical"})
        _question_common(q, qname, text, feedback, MOODLE_DEFAULT_GRADE, cdata, idnumber)
        a = ET.SubElement(q, "answer", {"fraction": "100", "format": "moodle_auto_format"})
        ET.SubElement(a, "text").text = number_text(exp.values[0])
        ET.SubElement(a, "tolerance").text = number_text(band[0])
        _text_el(a, "feedback", "", None, "html")
        ET.SubElement(q, "unitgradingtype").text = "0"
        ET.SubElement(q, "unitpenalty").text = "0.1000000"
        ET.SubElement(q, "showunits").text = "3"
        ET.SubElement(q, "unitsleft").text = "0"
        return
    fields = []
    for i, label in enumerate(exp.labels):
        word = component_text(exp, i, lang)
        if is_numeric_text(word):
            sub = f"{{1:NUMERICAL:={number_text(exp.values[i])}:{number_text(band[i])}}}"
        else:
            words = dict.fromkeys(
                [word, component_text(exp, i, "en"), component_text(exp, i, "de")]
            )
            sub = "{1:SHORTANSWER:" + "~".join(f"={_cloze_escape(w)}" for w in words) + "}"
        fields.append(f"<tr><td>{html.escape(label)}</td><td>{sub}</td></tr>")
    cloze_text = text + "<table>" + "".join(fields) + "</table>"
    q = ET.SubElement(quiz, "question", {"type": "cloze"})
    _question_common(q, qname, cloze_text, feedback, len(exp.values), cdata, idnumber)
