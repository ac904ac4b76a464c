"""Exports of an exercise sheet: printable Markdown and LaTeX, Moodle XML and GIFT, JSON.

Every export is built from the kinds' own duties (statement, expected, explain), so what is
printed, imported into Moodle or handed to another tool is the same key that ``cgtutor check``
grades with. No click, no rich here (the CLI in :mod:`cgtutor.cli.sheet` is thin).

Formats (README "Exports"):

``markdown`` / ``latex``
    a printable sheet (statements, figures as Markdown tables / LaTeX ``tabular``, an answer
    line per exercise) or, with ``solutions=True``, the worked solutions (math from the
    ``Step.*_tex`` fields). The LaTeX document needs only packages of a standard TeX
    installation (inputenc, fontenc, babel, amsmath, amssymb, geometry, color).
``moodle-xml``
    Moodle's quiz import XML (built with :mod:`xml.etree.ElementTree`): one ``category``
    question per exercise, then one question per variant: ``numerical`` for a single value,
    ``cloze`` (``{1:NUMERICAL:=value:tolerance}``) for several values, ``multichoice`` for
    multiple-choice kinds. Moodle's random question then draws one variant per student.
``gift``
    Moodle's GIFT text format: ``$CATEGORY:`` lines, ``::name:: text {#value:tolerance}``;
    several values become one question per component (GIFT has no cloze).
``json``
    the sheet (re-readable by :func:`cgtutor.sheets.sheet.sheet_from_data`), statements, answers,
    canonical texts and tolerances, for other tools.

Tolerances are absolute bands: :meth:`cgtutor.answers.Tolerance.band` of each expected value
(inclusive, like Moodle's own comparison).
"""

from __future__ import annotations

import hashlib
import html
import json
import re
import unicodedata
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from enum import StrEnum
from fractions import Fraction
from typing import Any

from cgtutor.answers import format_number, fraction_text, is_terminating
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Expected, Figure, Number, Statement, tr
from cgtutor.outputs.solution import solution_latex, solution_markdown, tex_escape
from cgtutor.records import replace
from cgtutor.sheets.sheet import Exercise, Sheet
from cgtutor.sheets.variants import expand_variants

#: Version tag of the JSON export (bump on incompatible changes).
JSON_FORMAT = "cgtutor-sheet/1"
#: Moodle: the mark of one question (a cloze question: of each embedded answer).
MOODLE_DEFAULT_GRADE = 1
#: Moodle: the penalty per wrong try in interactive mode (Moodle's own default).
MOODLE_PENALTY = "0.3333333"
#: Moodle: the category path prefix (``$course$`` = the course's default category).
MOODLE_CATEGORY_ROOT = "$course$/top"
#: Length of the variant code printed on every per-student exercise (hex digits).
VARIANT_CODE_LENGTH = 8
#: Characters GIFT treats as syntax; escaped with a backslash in names and texts.
GIFT_SPECIAL = "\\~=#{}:"


class ExportFormat(StrEnum):
    """The export formats of ``cgtutor export --format``."""

    MARKDOWN = "markdown"
    LATEX = "latex"
    MOODLE_XML = "moodle-xml"
    GIFT = "gift"
    JSON = "json"


#: The file suffix of each format.
SUFFIX = {
    ExportFormat.MARKDOWN: ".md",
    ExportFormat.LATEX: ".tex",
    ExportFormat.MOODLE_XML: ".xml",
    ExportFormat.GIFT: ".gift.txt",
    ExportFormat.JSON: ".json",
}


# ---------------------------------------------------------------------------------------------
# identity and answers shared by all formats
# ---------------------------------------------------------------------------------------------


def variant_code(ex: Exercise) -> str:
    """A short code identifying a variant's content (kind and parameters, SHA-256).

    Printed on every exercise of a student's sheet, so a question about "my diffuse-1" can be
    traced to the exact parameters (and a hand-edited sheet is noticed: the code changes).

    Example
    -------
    >>> from cgtutor.sheets.sheet import Exercise
    >>> variant_code(Exercise("a", "mipmap", {"channel": [[1]]}))
    'eaa61a7a'
    """
    blob = json.dumps({"kind": ex.kind, "params": ex.params}, sort_keys=True, ensure_ascii=True)
    return hashlib.sha256(blob.encode("ascii")).hexdigest()[:VARIANT_CODE_LENGTH]


def identity_line(ex: Exercise, sheet_name: str | None, lang: str) -> str:
    """One line naming a variant: sheet, student, exercise, seed and code (plain text)."""
    parts = []
    if sheet_name:
        parts.append(tr(lang, de=f"Blatt {sheet_name}", en=f"Sheet {sheet_name}"))
    if ex.student is not None:
        parts.append(tr(lang, de="Student/in ", en="Student ") + printable(ex.student))
    parts.append(tr(lang, de=f"Aufgabe {ex.id}", en=f"Exercise {ex.id}"))
    if ex.variant is not None:
        parts.append(tr(lang, de=f"Variante {ex.variant}", en=f"Variant {ex.variant}"))
    elif ex.seed is not None:
        parts.append(f"Seed {ex.seed}")
    parts.append(tr(lang, de="Code ", en="Code ") + variant_code(ex))
    return " · ".join(parts)


def printable(text: str) -> str:
    """``text`` as is when it is printable, else its JSON form (control characters shown)."""
    if all(ch.isprintable() for ch in text) and text.strip() == text and text:
        return text
    return json.dumps(text, ensure_ascii=False)


def number_text(v: Number | int) -> str:
    """A key value written for other programs: an integer, a terminating decimal in full,
    else the float's shortest repr (``1/3`` → ``0.3333333333333333``); ``.`` as separator."""
    if isinstance(v, Fraction):
        try:
            return format_number(v, None, "en") if is_terminating(v) else repr(float(v))
        except ValueError:  # more digits than format_number writes
            return repr(float(v))
    if isinstance(v, int):
        return str(v)
    return repr(float(v))


def bands(exp: Expected) -> list[Number]:
    """The absolute tolerance band of each expected value (``Tolerance.band``)."""
    return [exp.tolerance.band(Fraction(v)) for v in exp.values]


def component_text(exp: Expected, i: int, lang: str) -> str:
    """The canonical text of component ``i`` alone (a number, or a word such as ``border``)."""
    one = replace(exp, values=(exp.values[i],), labels=(exp.labels[i],), rows=None)
    return one.text_for((exp.values[i],), lang)


def is_numeric_text(text: str) -> bool:
    """True for a plain number (``-1``, ``0.25``, ``0,25``, ``1/3``)."""
    return re.fullmatch(r"-?\d+([.,]\d+)?(/\d+)?", text.strip()) is not None


def answer_record(exp: Expected) -> dict[str, Any]:
    """The JSON form of an answer key: values (floats), exact values (``"p/q"`` or null),
    labels, shape, canonical texts in both languages, tolerance and its bands.

    Example
    -------
    >>> from cgtutor.answers import Tolerance
    >>> r = answer_record(Expected((Fraction(1, 8),), ("u",), Tolerance.places(2)))
    >>> r["values"], r["exact"], r["canonical"], r["bands"]
    ([0.125], ['1/8'], {'de': '0,13', 'en': '0.13'}, [0.005])
    """
    tol = exp.tolerance
    return {
        "values": [float(v) for v in exp.values],
        "exact": [
            (f"{v.numerator}/{v.denominator}" if v.denominator != 1 else str(v.numerator))
            if isinstance(v, Fraction)
            else None
            for v in exp.values
        ],
        "labels": list(exp.labels),
        "rows": list(exp.rows) if exp.rows else None,
        "choices": list(exp.choices) if exp.choices is not None else None,
        "integer": exp.integer,
        "canonical": {"de": exp.canonical("de"), "en": exp.canonical("en")},
        "components": {
            lang: [component_text(exp, i, lang) for i in range(len(exp.values))]
            for lang in ("de", "en")
        }
        if exp.choices is None
        else None,
        "tolerance": {
            "kind": str(tol.kind),
            "value": fraction_text(tol.value),
            "describe": {"de": tol.describe("de"), "en": tol.describe("en")},
        },
        "bands": [float(b) for b in bands(exp)],
    }


def _lang_of(sheet: Sheet, lang: str | None) -> str:
    return lang or sheet.lang


def _sheet_name(sheet: Sheet) -> str | None:
    name = sheet.meta.get("name")
    return name if isinstance(name, str) else None


def _by_student(sheet: Sheet) -> list[tuple[str | None, list[Exercise]]]:
    """Exercises grouped by student (shared exercises first, under ``None``), in order."""
    groups: dict[str | None, list[Exercise]] = {}
    for ex in sheet.exercises:
        groups.setdefault(ex.student, []).append(ex)
    return list(groups.items())


def _by_id(sheet: Sheet) -> list[tuple[str, list[Exercise]]]:
    """Exercises grouped by exercise id (all variants of one exercise together)."""
    groups: dict[str, list[Exercise]] = {}
    for ex in sheet.exercises:
        groups.setdefault(ex.id, []).append(ex)
    return list(groups.items())


def expanded(sheet: Sheet) -> Sheet:
    """The sheet with per-student variants explicit
    (:func:`~cgtutor.sheets.variants.expand_variants`)."""
    return expand_variants(sheet)


def _title(ex: Exercise, lang: str) -> str:
    return f"{get_kind(ex.kind).title(lang)} ({ex.id})"


# ---------------------------------------------------------------------------------------------
# Markdown
# ---------------------------------------------------------------------------------------------

_MD_SPECIAL = re.compile(r"([\\`*_\[\]<>|])")


def md_escape(text: str) -> str:
    """Escape Markdown's inline syntax characters (``\\ ` * _ [ ] < > |``) with a backslash."""
    return _MD_SPECIAL.sub(r"\\\1", text)


def _num(x: Any, lang: str) -> str:
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, int | float | Fraction):
        try:
            return format_number(x, None, lang)
        except ValueError:
            return str(x)
    return str(x)


def _rgb_text(c: Sequence[Any], lang: str) -> str:
    sep = "; " if lang == "de" else ", "
    return "(" + sep.join(_num(x, lang) for x in c[:3]) + ")"


def _figure_rows(fig: Figure, lang: str) -> tuple[list[str], list[list[str]]]:
    """A figure as a header and rows of plain cell texts (shared by Markdown and HTML)."""
    if fig.type == "table":
        return [str(h) for h in fig.data["header"]], [
            [str(x) for x in row] for row in fig.data["rows"]
        ]
    if fig.type == "grid":
        cells = fig.data["cells"]
        width = max((len(r) for r in cells), default=0)
        return [""] + [str(j) for j in range(width)], [
            [str(i)] + ["" if v is None else _num(v, lang) for v in row]
            for i, row in enumerate(cells)
        ]
    if fig.type == "colors":
        cells = fig.data["cells"]
        labels = fig.data.get("labels")
        width = max((len(r) for r in cells), default=0)
        rows = []
        for i, row in enumerate(cells):
            out = [str(i)]
            for j, col in enumerate(row):
                lab = labels[i][j] if labels else ""
                out.append(f"{lab} {_rgb_text(col, lang)}".strip())
            rows.append(out)
        return [""] + [str(j) for j in range(width)], rows
    if fig.type == "mask":
        mask = fig.data["mask"]
        marks = {tuple(m) for m in fig.data.get("marks", ())}
        width = max((len(r) for r in mask), default=0)
        rows = []
        for i, row in enumerate(mask):
            out = [str(i)]
            for j, v in enumerate(row):
                ch = "■" if v else "·"
                out.append(f"({ch})" if (i, j) in marks else ch)
            rows.append(out)
        return [""] + [str(j) for j in range(width)], rows
    return ["data"], [[json.dumps(dict(fig.data), ensure_ascii=False, default=str)]]


def figure_markdown(fig: Figure, lang: str) -> str:
    """A figure as a Markdown (GFM) table, with its caption in bold above it."""
    header, rows = _figure_rows(fig, lang)
    lines = []
    if fig.caption:
        lines += [f"**{md_escape(fig.caption)}**", ""]
    if fig.type == "colors" and fig.data.get("label") and fig.data.get("label") != fig.caption:
        lines += [md_escape(str(fig.data["label"])), ""]
    lines.append("| " + " | ".join(md_escape(h) or " " for h in header) + " |")
    lines.append("|" + "|".join("---" for _ in header) + "|")
    for row in rows:
        lines.append("| " + " | ".join(md_escape(c) or " " for c in row) + " |")
    if fig.type == "mask" and fig.data.get("marks"):
        lines += ["", tr(lang, de="(■) = markierte Pixel", en="(■) = marked pixels")]
    return "\n".join(lines) + "\n"


def _answer_word(lang: str) -> str:
    return tr(lang, de="Antwort", en="Answer")


def exercise_markdown(
    ex: Exercise, lang: str, number: int, *, sheet_name: str | None = None
) -> str:
    """One exercise as Markdown: heading, identity, statement, figures, answer format, line."""
    k = get_kind(ex.kind)
    st = k.statement(ex.params, lang)
    lines = [f"## {number}. {md_escape(_title(ex, lang))}", ""]
    lines += [f"*{md_escape(identity_line(ex, sheet_name, lang))}*", ""]
    lines += [md_escape(p) + "\n" for p in st.text.split("\n")]
    for fig in st.figures:
        lines += [figure_markdown(fig, lang)]
    if st.answer_format:
        lines += [f"*{md_escape(st.answer_format)}*", ""]
    lines += [f"**{_answer_word(lang)}:** " + r"\_" * 40, ""]
    return "\n".join(lines)


def sheet_markdown(sheet: Sheet, *, lang: str | None = None, solutions: bool = False) -> str:
    """The sheet as printable Markdown (``solutions=True``: the worked solutions).

    A per-student sheet gets one section per student. Figures are Markdown tables.

    Example
    -------
    >>> from cgtutor.sheets.refs import shipped_sheet
    >>> "## 5." in sheet_markdown(shipped_sheet("slides"))
    True
    """
    sheet = expanded(sheet)
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    head = sheet.title + (tr(lg, de=" — Lösungen", en=" — solutions") if solutions else "")
    out = [f"# {md_escape(head)}", ""]
    for student, exercises in _by_student(sheet):
        if student is not None:
            who = tr(lg, de="Student/in", en="Student")
            out += [f"# {who} {md_escape(printable(student))}", ""]
        for n, ex in enumerate(exercises, 1):
            if solutions:
                k = get_kind(ex.kind)
                st = k.statement(ex.params, lg)
                text = st.text + "\n\n" + identity_line(ex, name, lg)
                figs = [figure_markdown(f, lg) for f in st.figures]
                out.append(
                    solution_markdown(
                        f"{n}. {_title(ex, lg)}", text, k.explain(ex.params, lg), lg, figs
                    )
                )
            else:
                out.append(exercise_markdown(ex, lg, n, sheet_name=name))
    return "\n".join(out).rstrip("\n") + "\n"


# ---------------------------------------------------------------------------------------------
# LaTeX
# ---------------------------------------------------------------------------------------------

#: Characters beyond Latin-1 that pdflatex's utf8 input does not know everywhere, as TeX.
_TEX_CHARS: dict[str, str] = {
    "\u202f": r"\,",
    "\u2009": r"\,",
    "\u2007": r"\enspace{}",
    "\u2011": "-",
    "\u2010": "-",
    "\u2212": r"\ensuremath{-}",
    "\u2013": r"\textendash{}",
    "\u2014": r"\textemdash{}",
    "\u2018": "`",
    "\u2019": "'",
    "\u201a": r"\quotesinglbase{}",
    "\u201c": "``",
    "\u201d": "''",
    "\u201e": r"\quotedblbase{}",
    "\u2026": r"\ldots{}",
    "\u2022": r"\textbullet{}",
    "\u221a": r"\ensuremath{\surd}",
    "\u2264": r"\ensuremath{\le}",
    "\u2265": r"\ensuremath{\ge}",
    "\u2248": r"\ensuremath{\approx}",
    "\u2260": r"\ensuremath{\ne}",
    "\u21d4": r"\ensuremath{\Leftrightarrow}",
    "\u21d2": r"\ensuremath{\Rightarrow}",
    "\u2192": r"\ensuremath{\to}",
    "\u2190": r"\ensuremath{\leftarrow}",
    "\u2194": r"\ensuremath{\leftrightarrow}",
    "\u21a6": r"\ensuremath{\mapsto}",
    "\u230a": r"\ensuremath{\lfloor}",
    "\u230b": r"\ensuremath{\rfloor}",
    "\u2308": r"\ensuremath{\lceil}",
    "\u2309": r"\ensuremath{\rceil}",
    "\u22c5": r"\ensuremath{\cdot}",
    "\u2299": r"\ensuremath{\odot}",
    "\u2016": r"\ensuremath{\|}",
    "\u221e": r"\ensuremath{\infty}",
    "\u2208": r"\ensuremath{\in}",
    "\u2211": r"\ensuremath{\sum}",
    "\u220f": r"\ensuremath{\prod}",
    "\u2227": r"\ensuremath{\wedge}",
    "\u2228": r"\ensuremath{\vee}",
    "\u2261": r"\ensuremath{\equiv}",
    "\u2200": r"\ensuremath{\forall}",
    "\u2202": r"\ensuremath{\partial}",
    "\u2207": r"\ensuremath{\nabla}",
    "\u2032": r"\ensuremath{'}",
    "\u2033": r"\ensuremath{''}",
    "\u2116": "No.",
    "\u25a0": r"\ensuremath{\blacksquare}",
    "\u25a1": r"\ensuremath{\square}",
    "\u2713": r"\ensuremath{\checkmark}",
    "\u2717": r"\ensuremath{\times}",
    "\u00b7": r"\ensuremath{\cdot}",
    "\u00d7": r"\ensuremath{\times}",
    "\u00bd": r"\ensuremath{\tfrac12}",
    "\u00bc": r"\ensuremath{\tfrac14}",
    "\u00be": r"\ensuremath{\tfrac34}",
    "\u2153": r"\ensuremath{\tfrac13}",
    "\u2154": r"\ensuremath{\tfrac23}",
    "\u215b": r"\ensuremath{\tfrac18}",
    "\u00b2": r"\ensuremath{^2}",
    "\u00b3": r"\ensuremath{^3}",
    "\u00b9": r"\ensuremath{^1}",
    "\u2070": r"\ensuremath{^0}",
    "\u2074": r"\ensuremath{^4}",
    "\u207f": r"\ensuremath{^n}",
    "\u2080": r"\ensuremath{_0}",
    "\u2081": r"\ensuremath{_1}",
    "\u2082": r"\ensuremath{_2}",
    "\u2083": r"\ensuremath{_3}",
    "\u00b1": r"\ensuremath{\pm}",
    "\u00b0": r"\ensuremath{^\circ}",
}
#: Latin-1 characters that T1 + utf8 typeset in text mode (letters and common signs).
_LATIN1_TEXT = {chr(c) for c in range(0xC0, 0x100)} - {"\u00d7", "\u00f7"} | set("§«»¡¿£©®")


#: Greek capitals that differ from Latin letters (LaTeX has a command for each).
_GREEK_CAPITALS = frozenset("gamma delta theta lambda xi pi sigma upsilon phi psi omega".split())


def _greek_tex(ch: str) -> str | None:
    name = unicodedata.name(ch, "")
    m = re.fullmatch(r"GREEK (SMALL|CAPITAL) LETTER ([A-Z]+)", name)
    if not m:
        return None
    word = {"lamda": "lambda"}.get(m.group(2).lower(), m.group(2).lower())
    if m.group(1) == "CAPITAL":
        if word in _GREEK_CAPITALS:
            return rf"\ensuremath{{\{word.capitalize()}}}"
        return None
    if word == "omicron":
        return "o"
    return rf"\ensuremath{{\{word}}}" if word != "o" else "o"


def unicode_declarations(text: str) -> list[str]:
    """``\\DeclareUnicodeCharacter`` lines for every character of ``text`` beyond ASCII that
    pdflatex's utf8 input would not typeset (explain's fragments keep Unicode in notes)."""
    out = []
    for ch in sorted(set(text)):
        if ord(ch) < 0x80 or ch in _LATIN1_TEXT:
            continue
        tex = _TEX_CHARS.get(ch) or _greek_tex(ch)
        if tex is None:
            if unicodedata.category(ch).startswith("Z"):
                tex = " "
            else:
                tex = rf"\ensuremath{{\langle}}U+{ord(ch):04X}\ensuremath{{\rangle}}"
        out.append(rf"\DeclareUnicodeCharacter{{{ord(ch):04X}}}{{{tex}}}")
    return out


def tex(text: str) -> str:
    """Escape text for LaTeX text mode (explain.tex_escape; line breaks become paragraphs)."""
    return "\n\n".join(tex_escape(p) for p in text.split("\n"))


def _tex_rgb(c: Sequence[Any]) -> str:
    r, g, b = (max(0.0, min(1.0, float(x))) for x in c[:3])
    return f"{r:.3f},{g:.3f},{b:.3f}"


def figure_latex(fig: Figure, lang: str) -> str:
    """A figure as a LaTeX ``tabular`` (colours as coloured boxes), with its caption."""
    lines = [r"\begin{center}"]
    if fig.caption:
        lines.append(r"\textbf{" + tex_escape(fig.caption) + r"}\\[2pt]")
    if fig.type in ("grid", "colors", "mask"):
        key = "mask" if fig.type == "mask" else "cells"
        cells = fig.data[key]
        width = max((len(r) for r in cells), default=0)
        marks = {tuple(m) for m in fig.data.get("marks", ())}
        labels = fig.data.get("labels")
        small = r"\scriptsize" if width > 8 else r"\small"
        lines.append(r"{" + small + r"\setlength{\tabcolsep}{2pt}")
        lines.append(r"\begin{tabular}{r|" + "c" * width + "}")
        lines.append(" & ".join([""] + [str(j) for j in range(width)]) + r" \\ \hline")
        for i, row in enumerate(cells):
            out = [str(i)]
            for j, v in enumerate(row):
                if fig.type == "grid":
                    out.append("" if v is None else tex_escape(_num(v, lang)))
                elif fig.type == "colors":
                    box = r"\textcolor[rgb]{" + _tex_rgb(v) + r"}{\rule{1.4em}{1.4em}}"
                    lab = labels[i][j] if labels else ""
                    out.append(
                        box
                        + (
                            r"\llap{\makebox[1.4em]{\tiny\colorbox{white}{"
                            + tex_escape(str(lab))
                            + "}}}"
                            if lab
                            else ""
                        )
                    )
                else:
                    sym = r"$\blacksquare$" if v else r"$\cdot$"
                    if (i, j) in marks:
                        sym = r"$\boxtimes$" if v else r"$\square$"
                    out.append(sym)
            lines.append(" & ".join(out) + r" \\")
        lines.append(r"\end{tabular}}")
        if fig.type == "mask" and marks:
            lines.append(
                r"\\[2pt]{\small $\boxtimes$/$\square$: "
                + tr(lang, de="markierte Pixel", en="marked pixels")
                + "}"
            )
    else:
        header, rows = _figure_rows(fig, lang)
        lines.append(r"\begin{tabular}{" + "l" * len(header) + "}")
        lines.append(" & ".join(r"\textbf{" + tex_escape(h) + "}" for h in header) + r" \\ \hline")
        for row in rows:
            lines.append(" & ".join(tex_escape(c) for c in row) + r" \\")
        lines.append(r"\end{tabular}")
    lines.append(r"\end{center}")
    return "\n".join(lines)


def exercise_latex(ex: Exercise, lang: str, *, sheet_name: str | None = None) -> str:
    """One exercise as a LaTeX fragment: subsection, identity, statement, figures, answer line."""
    k = get_kind(ex.kind)
    st = k.statement(ex.params, lang)
    lines = [
        r"\subsection{" + tex_escape(_title(ex, lang)) + "}",
        r"{\footnotesize " + tex_escape(identity_line(ex, sheet_name, lang)) + r"}\par\smallskip",
        tex(st.text),
    ]
    lines += [figure_latex(fig, lang) for fig in st.figures]
    if st.answer_format:
        lines.append(r"\par\emph{" + tex_escape(st.answer_format) + "}")
    lines.append(
        r"\par\bigskip\noindent "
        + _answer_word(lang)
        + r": \makebox[0.8\linewidth]{\hrulefill}\par\bigskip"
    )
    return "\n".join(lines) + "\n"


def latex_document(title: str, body: Sequence[str], lang: str) -> str:
    """A complete LaTeX document (pdflatex, standard packages only) around ``body``."""
    babel = "ngerman" if lang == "de" else "english"
    text = "\n".join(body)
    head = [
        r"\documentclass[11pt,a4paper]{article}",
        r"\usepackage[utf8]{inputenc}",
        r"\usepackage[T1]{fontenc}",
        rf"\usepackage[{babel}]{{babel}}",
        r"\usepackage{amsmath,amssymb}",
        r"\usepackage{color}",
        r"\usepackage[margin=2cm]{geometry}",
        r"\setlength{\parindent}{0pt}",
        r"\setlength{\parskip}{4pt}",
        *unicode_declarations(text + title),
        rf"\title{{{tex_escape(title)}}}",
        r"\author{}",
        r"\date{}",
        r"\begin{document}",
        r"\maketitle",
    ]
    return "\n".join(head) + "\n" + text + "\n\\end{document}\n"


def sheet_latex(sheet: Sheet, *, lang: str | None = None, solutions: bool = False) -> str:
    """The sheet as a LaTeX document (``solutions=True``: the worked solutions).

    A per-student sheet gets one section per student, each starting on a new page.
    """
    sheet = expanded(sheet)
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    body: list[str] = []
    for n_group, (student, exercises) in enumerate(_by_student(sheet)):
        if student is not None:
            if n_group:
                body.append(r"\clearpage")
            body.append(
                r"\section*{"
                + tr(lg, de="Student/in ", en="Student ")
                + tex_escape(printable(student))
                + "}"
            )
        for ex in exercises:
            if solutions:
                k = get_kind(ex.kind)
                st = k.statement(ex.params, lg)
                figs = [figure_latex(f, lg) for f in st.figures]
                frag = solution_latex(_title(ex, lg), st.text, k.explain(ex.params, lg), lg, figs)
                body.append(frag)
                body.append(r"{\footnotesize " + tex_escape(identity_line(ex, name, lg)) + "}")
            else:
                body.append(exercise_latex(ex, lg, sheet_name=name))
    title = sheet.title + (tr(lg, de=" — Lösungen", en=" — solutions") if solutions else "")
    return latex_document(title or "cgtutor", body, lg)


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


# ---------------------------------------------------------------------------------------------
# GIFT
# ---------------------------------------------------------------------------------------------


def gift_escape(text: str) -> str:
    """Escape GIFT's special characters ``~ = # { } :`` (and ``\\``) with a backslash;
    line breaks become spaces (a blank line would end the question)."""
    out = re.sub(r"([\\~=#{}:])", r"\\\1", text)
    return re.sub(r"\s*\n\s*", " ", out)


def gift(sheet: Sheet, *, lang: str | None = None) -> str:
    """The sheet as Moodle GIFT text.

    ``$CATEGORY:`` per exercise; a single value is ``{#value:tolerance}``, several values
    become one question per component (GIFT has no cloze; use Moodle XML to keep a student's
    components together); a component written as a word is a short answer ``{=word}``;
    choices are ``{=right ~wrong …}``. Texts are ``[html]``.
    """
    sheet = expanded(sheet)
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    blocks = [f"// {' '.join(sheet.title.split())} (cgtutor)"]
    for ref, variants in _by_id(sheet):
        blocks.append(f"$CATEGORY: {moodle_category(sheet, ref)}")
        for ex in variants:
            blocks.extend(_gift_questions(ex, lg, name))
    return "\n\n".join(blocks) + "\n"


def _gift_questions(ex: Exercise, lang: str, sheet_name: str | None) -> Iterable[str]:
    k = get_kind(ex.kind)
    exp = k.expected(ex.params)
    st = k.statement(ex.params, lang)
    text = statement_html(st, lang, identity_line(ex, sheet_name, lang))
    qname = _question_name(ex, lang)
    if exp.choices is not None:
        right = int(exp.values[0])
        opts = " ".join(
            ("=" if i == right else "~") + gift_escape(c) for i, c in enumerate(exp.choices)
        )
        yield f"::{gift_escape(qname)}::[html]{gift_escape(text)} {{{opts}}}"
        return
    band = bands(exp)
    n = len(exp.values)
    for i, label in enumerate(exp.labels):
        word = component_text(exp, i, lang)
        if is_numeric_text(word):
            ans = f"{{#{number_text(exp.values[i])}:{number_text(band[i])}}}"
        else:
            words = dict.fromkeys(
                [word, component_text(exp, i, "en"), component_text(exp, i, "de")]
            )
            ans = "{" + " ".join("=" + gift_escape(w) for w in words) + "}"
        if n == 1:
            yield f"::{gift_escape(qname)}::[html]{gift_escape(text)} {ans}"
        else:
            ask = tr(lang, de=f"Wert {i + 1} von {n}: {label}", en=f"Value {i + 1} of {n}: {label}")
            part = text + f"<p><strong>{html.escape(ask)}</strong></p>"
            yield f"::{gift_escape(qname + ' [' + label + ']')}::[html]{gift_escape(part)} {ans}"


# ---------------------------------------------------------------------------------------------
# JSON
# ---------------------------------------------------------------------------------------------


def sheet_data(sheet: Sheet) -> dict[str, Any]:
    """The sheet as the data :func:`cgtutor.sheets.sheet.sheet_from_data` reads (TOML's shape)."""
    data: dict[str, Any] = {"title": sheet.title, "lang": sheet.lang}
    if sheet.seed is not None:
        data["seed"] = sheet.seed
    data.update(sheet.meta)
    data["exercise"] = [ex.to_table() for ex in sheet.exercises]
    return data


def _figure_json(fig: Figure) -> dict[str, Any]:
    return {
        "type": fig.type,
        "caption": fig.caption,
        "data": json.loads(json.dumps(dict(fig.data), default=str)),
    }


def sheet_json_data(sheet: Sheet, *, lang: str | None = None) -> dict[str, Any]:
    """The JSON export as data: the sheet, and per exercise its statement and answer key."""
    original, sheet = sheet, expanded(sheet)
    lg = _lang_of(sheet, lang)
    exercises = []
    for ex in sheet.exercises:
        k = get_kind(ex.kind)
        st = k.statement(ex.params, lg)
        exercises.append(
            {
                "id": ex.id,
                "ref": ex.ref,
                "kind": ex.kind,
                "seed": ex.seed,
                "student": ex.student,
                "variant": ex.variant,
                "code": variant_code(ex),
                "title": k.title(lg),
                "statement": {
                    "text": st.text,
                    "answer_format": st.answer_format,
                    "figures": [_figure_json(f) for f in st.figures],
                },
                "answer": answer_record(k.expected(ex.params)),
            }
        )
    return {
        "format": JSON_FORMAT,
        "lang": lg,
        "sheet": sheet_data(original),
        "exercises": exercises,
    }


def sheet_json(sheet: Sheet, *, lang: str | None = None) -> str:
    """The JSON export as text (UTF-8, indented)."""
    return json.dumps(sheet_json_data(sheet, lang=lang), ensure_ascii=False, indent=2) + "\n"


# ---------------------------------------------------------------------------------------------
# dispatch
# ---------------------------------------------------------------------------------------------


def export_sheet(
    sheet: Sheet, fmt: ExportFormat | str, *, lang: str | None = None, solutions: bool = False
) -> str:
    """Export ``sheet`` in format ``fmt`` (``solutions`` applies to markdown and latex).

    Example
    -------
    >>> from cgtutor.sheets.refs import shipped_sheet
    >>> export_sheet(shipped_sheet("slides"), "gift").startswith("//")
    True
    """
    f = ExportFormat(fmt)
    if f is ExportFormat.MARKDOWN:
        return sheet_markdown(sheet, lang=lang, solutions=solutions)
    if f is ExportFormat.LATEX:
        return sheet_latex(sheet, lang=lang, solutions=solutions)
    if f is ExportFormat.MOODLE_XML:
        return moodle_xml(sheet, lang=lang)
    if f is ExportFormat.GIFT:
        return gift(sheet, lang=lang)
    return sheet_json(sheet, lang=lang)
