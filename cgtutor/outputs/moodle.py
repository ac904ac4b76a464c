"""Moodle XML: cloze questions with HTML statements, figures and worked solutions."""

from __future__ import annotations

import base64
import functools
import hashlib
import html
import io
import json
import re
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import Any, TextIO

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Expected, Figure, Kind, Misconception, Statement, tr
from cgtutor.outputs.common import (
    _lang_of,
    _sheet_name,
    clean_text,
    identity_line,
    one_line,
    rendered_groups,
    variant_code,
)
from cgtutor.outputs.feedback import choice_feedback, right_feedback
from cgtutor.outputs.figures import (
    MASK_SYMBOLS,
    Pictures,
    figure_notes,
    figure_rows,
    mask_marked_symbols,
    picture,
    require_whole,
)
from cgtutor.outputs.latex import tex_math
from cgtutor.outputs.lms import lms_answer_format, lms_field, numerical_field
from cgtutor.records import replace
from cgtutor.sheets.sheet import Exercise, Sheet
from cgtutor.sheets.variants import key_and_mistakes, worked_solution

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


def figure_html(fig: Figure, lang: str, pictures: Pictures | None = None) -> str:
    """A figure as an HTML table (colours as cell backgrounds), rows labelled and noted as in
    Markdown; with ``pictures``, its picture above the table as an image of the question's
    own files (``@@PLUGINFILE@@/NAME.svg``; the SVG is added to ``pictures``)."""
    header, rows = figure_rows(fig, lang)
    parts = []
    if fig.caption:
        parts.append(f"<p><strong>{html_line(fig.caption)}</strong></p>")
    drawing = picture(fig, lang) if pictures is not None else None
    if drawing is not None and pictures is not None:
        alt = html.escape(one_line(fig.caption or "figure"), quote=True).replace("{", "&#123;")
        parts.append(
            f'<p><img src="@@PLUGINFILE@@/{pictures.add(drawing)}" alt="{alt}" '
            f'width="{round(drawing.width)}" height="{round(drawing.height)}" '
            'style="max-width:100%;height:auto"></p>'
        )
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


def statement_html(
    st: Statement, lang: str, identity: str = "", pictures: Pictures | None = None
) -> str:
    """A statement as HTML: paragraphs, figures (with ``pictures``: also as images,
    :func:`figure_html`), the answer format in italics."""
    parts = []
    if identity:
        parts.append(f"<p><small>{html_line(identity)}</small></p>")
    parts += [f"<p>{html_text(p)}</p>" for p in st.text.split("\n") if p.strip()]
    parts += [figure_html(f, lang, pictures) for f in st.figures]
    if st.answer_format:
        parts.append(f"<p><em>{html_text(st.answer_format)}</em></p>")
    return "".join(parts)


def solution_html(ex: Exercise, lang: str) -> str:
    """The worked solution as HTML (steps as a list; math in ``\\( … \\)`` for MathJax)."""
    sol = worked_solution(ex, lang)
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

    def __init__(self, salt: str = "", *, nonce: str | None = None):
        self.nonce = nonce or hashlib.sha256(salt.encode("utf-8", "surrogatepass")).hexdigest()[:16]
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


def cloze_escape(text: str) -> str:
    r"""Plain text for a cloze answer or feedback, written so that Moodle's multianswer
    parser gives it back: the parser decodes HTML character references, then removes the
    backslash of ``\}`` and ``\#`` and no other (``qtype_multianswer_extract_question``),
    and the stored feedback is shown as HTML. So the text is HTML-escaped twice (``<`` →
    ``&amp;lt;``, stored as ``&lt;``), ``\`` becomes ``&amp;#92;`` (stored ``&#92;``, never
    a backslash the parser could read), ``~`` and ``{`` character references (a ``~`` ends
    an answer), and ``}`` is ``\}``: the only backslash written. A student never reads
    ``(l − x)\/|l − x|``.

    Example
    -------
    >>> cloze_escape("a/b ~ {x} #1 < \\")
    'a/b &#126; &#123;x\\} #1 &amp;lt; &amp;#92;'
    """
    out = html.escape(clean_text(text), quote=False).replace("&", "&amp;")
    out = out.replace("\\", "&amp;#92;").replace("~", "&#126;").replace("{", "&#123;")
    return out.replace("}", "\\}")


def cloze_answer(text: str) -> str:
    r"""Plain text for a cloze short answer (compared with what the student types, not shown
    as HTML), written so that Moodle's parser gives it back: ``&`` ``~`` ``{`` ``\`` as
    character references, ``}`` and ``#`` as ``\}`` and ``\#``.

    Example
    -------
    >>> cloze_answer("a&b~{c}#")
    'a&amp;b&#126;&#123;c\\}\\#'
    """
    out = clean_text(text).replace("&", "&amp;").replace("\\", "&#92;")
    out = out.replace("~", "&#126;").replace("{", "&#123;")
    return out.replace("}", "\\}").replace("#", "\\#").replace("&\\#", "&#")


def _cloze_feedback(text: str) -> str:
    """A feedback text inside a cloze field: on one line, :func:`cloze_escape`."""
    return cloze_escape(one_line(text))


def _question_common(
    q: ET.Element,
    name: str,
    text_html: str,
    feedback_html: str,
    grade: int,
    cdata: _Cdata,
    idnumber: str,
    pictures: Pictures | None = None,
) -> None:
    _text_el(q, "name", name)
    qt = _text_el(q, "questiontext", text_html, cdata, "html")
    for fname, svg_text in (pictures.files if pictures is not None else {}).items():
        f = ET.SubElement(qt, "file", {"name": fname, "path": "/", "encoding": "base64"})
        f.text = base64.b64encode(svg_text.encode("utf-8")).decode("ascii")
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
    question is built, indented and serialised on its own (:func:`_question_text`, in the
    worker that drew the variant where there are workers), exactly as the whole quiz's
    ``ET.indent`` and ``ET.tostring`` would write it."""
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    nonce = _Cdata(
        json.dumps(
            [sheet.title, [e.to_table() for e in sheet.exercises]], sort_keys=True, default=str
        )
    ).nonce
    out.write('<?xml version="1.0" encoding="UTF-8"?>\n')
    opened = False

    def emit(text: str) -> None:
        nonlocal opened
        out.write(("" if opened else "<quiz>") + "\n  " + text)
        opened = True

    question = functools.partial(_question_text, lg, name, nonce)
    for ref, variants in rendered_groups(sheet, question):
        holder = ET.Element("quiz")
        cat = ET.SubElement(holder, "question", {"type": "category"})
        _text_el(cat, "category", moodle_category(sheet, ref))
        _text_el(cat, "info", "", None, "html")
        emit(_serialised(holder, _Cdata(nonce=nonce)))
        for _ex, text in variants:
            emit(text)
    out.write("\n</quiz>\n" if opened else "<quiz />\n")


def _question_text(lang: str, sheet_name: str | None, nonce: str, ex: Exercise, n: int) -> str:
    """The question of ``ex``, the ``n``-th of its category, as :func:`write_moodle_xml`
    writes it (``nonce``: the quiz's CDATA placeholders)."""
    holder, cdata = ET.Element("quiz"), _Cdata(nonce=nonce)
    _moodle_question(
        holder, ex, lang, sheet_name, cdata, f"{one_line(ex.id)}:{n}:{variant_code(ex)}"
    )
    return _serialised(holder, cdata)


def _serialised(holder: ET.Element, cdata: _Cdata) -> str:
    """The questions in ``holder``, each indented and serialised as the whole quiz's
    ``ET.indent`` and ``ET.tostring`` would write it, its CDATA filled in."""
    pieces = []
    for q in holder:
        ET.indent(q, level=1)  # as ET.indent(quiz) indents a question
        body = ET.tostring(q, encoding="unicode")
        for t in cdata.texts:
            if f"@@cdata-{cdata.nonce}-" in t:  # pragma: no cover - a text with the token
                raise ValueError("a text contains the CDATA placeholder")
        pieces.append(cdata.fill(body))
        cdata.texts.clear()
    return "\n  ".join(pieces)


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
    exp, wrong = key_and_mistakes(ex)
    st = k.statement(ex.params, lang)
    require_whole(st.figures, ex.id)
    feedback = solution_html(ex, lang)
    qname = _question_name(ex, lang)
    pictures = Pictures()  # the figures' SVG files, embedded in the question
    identity = identity_line(ex, sheet_name, lang, with_student=False)
    if exp.choices is not None:
        text = statement_html(st, lang, identity, pictures)
        q = ET.SubElement(quiz, "question", {"type": "multichoice"})
        _question_common(q, qname, text, feedback, MOODLE_DEFAULT_GRADE, cdata, idnumber, pictures)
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
    text = statement_html(
        replace(st, answer_format=lms_answer_format(exp, lang, st.answer_format)),
        lang,
        identity,
        pictures,
    )
    if len(exp.values) == 1 and not exp.spellings(0, exp.values[0]):
        q = ET.SubElement(quiz, "question", {"type": "numerical"})
        _question_common(q, qname, text, feedback, MOODLE_DEFAULT_GRADE, cdata, idnumber, pictures)
        for ans in numerical_field(k, exp, wrong, 0, lang).answers:
            _answer_el(q, str(ans.fraction), ans.text, ans.feedback, ans.tolerance)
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
    _question_common(q, qname, cloze_text, feedback, len(exp.values), cdata, idnumber, pictures)


def cloze_field(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], i: int, lang: str
) -> str:
    """The cloze field of component ``i`` (:func:`cgtutor.outputs.lms.lms_field`):
    ``{1:NUMERICAL:=value:tolerance#right~%0%value:tolerance#feedback…}`` with the values
    rounded and the bands kept apart, or ``{1:SHORTANSWER:=word#right~…}`` with every
    spelling the kind reads; each misconception's answer at 0 % with its feedback."""
    field = lms_field(kind, exp, wrong, i, lang)
    parts = []
    for a in field.answers:
        mark = "=" if a.fraction == 100 else f"%{a.fraction}%"
        body = f"{a.text}:{a.tolerance}" if a.tolerance is not None else cloze_answer(a.text)
        parts.append(f"{mark}{body}#{_cloze_feedback(a.feedback)}")
    return "{1:" + field.type.upper() + ":" + "~".join(parts) + "}"
