"""Markdown: statements, figures as tables, sheets, and worked solutions."""

from __future__ import annotations

import io
import json
import re
from collections.abc import Sequence
from fractions import Fraction
from typing import Any, TextIO

from cgtutor.answers import format_number
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Figure, Solution, Step, tr
from cgtutor.outputs.common import (
    JoinedLines,
    _lang_of,
    _sheet_name,
    _title,
    by_student,
    clean_text,
    identity_line,
    one_line,
    printable,
)
from cgtutor.sheets.sheet import Exercise, Sheet

# ---------------------------------------------------------------------------------------------
# Markdown
# ---------------------------------------------------------------------------------------------
#
# The Markdown renders the same in a plain CommonMark renderer and in a math-aware one (GitHub,
# Pandoc, Jupyter): no ``$…$`` math (a plain renderer eats its ``\,`` and turns ``_`` into
# emphasis), the worked solutions' plain Unicode fields instead (``3·√13/13``), and a
# backslash only before a character that would otherwise be syntax (``$`` too, which a
# math-aware renderer would read as math). External text (titles, ids, student ids) is put on
# one line (:func:`~cgtutor.outputs.common.one_line`) and escaped (:func:`md_inline`).

#: Characters escaped everywhere; ``_`` only where it could open or close emphasis.
_MD_SPECIAL = re.compile(r"([\\`*\[\]<>|$~&])|(?<![0-9A-Za-z])_|_(?![0-9A-Za-z])")


def md_escape(text: str) -> str:
    r"""Escape Markdown's inline syntax characters (``\ ` * [ ] < > | $ ~ &``, and ``_``
    unless it stands between letters or digits, as in ``r_d``) with a backslash.

    Example
    -------
    >>> md_escape("r_d * 2 <b> $x$ _a_")
    'r_d \\* 2 \\<b\\> \\$x\\$ \\_a\\_'
    """
    return _MD_SPECIAL.sub(lambda m: "\\" + m.group(0), text)


def md_inline(text: str) -> str:
    """External text (a title, an id, a student id) for a heading, a table cell or an
    emphasis: on one line, control characters replaced, syntax escaped."""
    return md_escape(one_line(text))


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


def bottom_up(fig: Figure) -> bool:
    """True for a figure whose rows are counted from the bottom (``data["origin"] ==
    "bottom-left"``: pixel rows by y, texel rows by t); its rows are still stored top row
    first."""
    return fig.data.get("origin") == "bottom-left"


def row_labels(fig: Figure, n_rows: int) -> list[str]:
    """The label of each stored row (top row first): its index from the top, or for a
    :func:`bottom_up` figure its y (or t) index, 0 at the bottom."""
    if bottom_up(fig):
        return [str(n_rows - 1 - i) for i in range(n_rows)]
    return [str(i) for i in range(n_rows)]


#: Mask cells: (set, marked) → symbol.
MASK_SYMBOLS = {(True, False): "■", (False, False): "·", (True, True): "(■)", (False, True): "(·)"}


def mask_marked_symbols(fig: Figure, symbols: dict[tuple[bool, bool], str]) -> list[str]:
    """The symbols the marked cells of a mask figure show, in a fixed order (for a legend
    that says what the cells show)."""
    mask = fig.data["mask"]
    used = {bool(mask[i][j]) for i, j in (tuple(m) for m in fig.data.get("marks", ()))
            if 0 <= i < len(mask) and 0 <= j < len(mask[i])}  # fmt: skip
    return [symbols[(v, True)] for v in (True, False) if v in used]


def figure_notes(fig: Figure, lang: str, symbols: Sequence[str] = ()) -> list[str]:
    """The lines under a figure: where row 0 is, and what the marked cells' symbols mean
    (``symbols``: as the format draws them, :func:`mask_marked_symbols`)."""
    notes = []
    if bottom_up(fig):
        notes.append(
            tr(
                lang,
                de="Zeile 0 unten, Spalte 0 links",
                en="row 0 at the bottom, column 0 at the left",
            )
        )
    if symbols:
        what = tr(lang, de="markierte Pixel", en="marked pixels")
        notes.append(f"{', '.join(symbols)} = {what}")
    return notes


def _figure_rows(fig: Figure, lang: str) -> tuple[list[str], list[list[str]]]:
    """A figure as a header and rows of plain cell texts (shared by Markdown and HTML); the
    first column of a grid, colour or mask figure holds the row labels (:func:`row_labels`)."""
    if fig.type == "table":
        return [str(h) for h in fig.data["header"]], [
            [str(x) for x in row] for row in fig.data["rows"]
        ]
    if fig.type == "grid":
        cells = fig.data["cells"]
        width = max((len(r) for r in cells), default=0)
        labels = row_labels(fig, len(cells))
        return [""] + [str(j) for j in range(width)], [
            [labels[i]] + ["" if v is None else _num(v, lang) for v in row]
            for i, row in enumerate(cells)
        ]
    if fig.type == "colors":
        cells = fig.data["cells"]
        names = fig.data.get("labels")
        width = max((len(r) for r in cells), default=0)
        labels = row_labels(fig, len(cells))
        rows = []
        for i, row in enumerate(cells):
            out = [labels[i]]
            for j, col in enumerate(row):
                lab = names[i][j] if names else ""
                out.append(f"{lab} {_rgb_text(col, lang)}".strip())
            rows.append(out)
        return [""] + [str(j) for j in range(width)], rows
    if fig.type == "mask":
        mask = fig.data["mask"]
        marks = {tuple(m) for m in fig.data.get("marks", ())}
        width = max((len(r) for r in mask), default=0)
        labels = row_labels(fig, len(mask))
        rows = []
        for i, row in enumerate(mask):
            out = [labels[i]]
            for j, v in enumerate(row):
                out.append(MASK_SYMBOLS[(bool(v), (i, j) in marks)])
            rows.append(out)
        return [""] + [str(j) for j in range(width)], rows
    return ["data"], [[json.dumps(dict(fig.data), ensure_ascii=False, default=str)]]


def figure_markdown(fig: Figure, lang: str) -> str:
    """A figure as a Markdown (GFM) table, with its caption in bold above it and its notes
    (:func:`figure_notes`) below."""
    header, rows = _figure_rows(fig, lang)
    lines = []
    if fig.caption:
        lines += [f"**{md_inline(fig.caption)}**", ""]
    if fig.type == "colors" and fig.data.get("label") and fig.data.get("label") != fig.caption:
        lines += [md_inline(str(fig.data["label"])), ""]
    lines.append("| " + " | ".join(md_inline(h) or " " for h in header) + " |")
    lines.append("|" + "|".join("---" for _ in header) + "|")
    for row in rows:
        lines.append("| " + " | ".join(md_inline(c) or " " for c in row) + " |")
    symbols = mask_marked_symbols(fig, MASK_SYMBOLS) if fig.type == "mask" else []
    notes = figure_notes(fig, lang, symbols)
    if notes:
        lines += ["", "  \n".join(md_inline(n) for n in notes)]
    return "\n".join(lines) + "\n"


def _answer_word(lang: str) -> str:
    return tr(lang, de="Antwort", en="Answer")


def _paragraphs(text: str) -> list[str]:
    """A kind's text, one escaped Markdown paragraph per line."""
    return [md_escape(clean_text(p)) for p in text.split("\n") if p.strip()]


def exercise_markdown(
    ex: Exercise, lang: str, number: int, *, sheet_name: str | None = None
) -> str:
    """One exercise as Markdown: heading, identity, statement, figures, answer format, line."""
    k = get_kind(ex.kind)
    st = k.statement(ex.params, lang)
    lines = [f"## {number}. {md_inline(_title(ex, lang))}", ""]
    lines += [f"*{md_inline(identity_line(ex, sheet_name, lang))}*", ""]
    lines += [p + "\n" for p in _paragraphs(st.text)]
    for fig in st.figures:
        lines += [figure_markdown(fig, lang)]
    if st.answer_format:
        lines += [f"*{md_inline(st.answer_format)}*", ""]
    lines += [f"**{_answer_word(lang)}:** " + "_" * 40, ""]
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
    buf = io.StringIO()
    write_sheet_markdown(sheet, buf, lang=lang, solutions=solutions)
    return buf.getvalue()


def write_sheet_markdown(
    sheet: Sheet, out: TextIO, *, lang: str | None = None, solutions: bool = False
) -> None:
    """:func:`sheet_markdown` written to ``out`` one student at a time (bounded memory)."""
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    head = sheet.title + (tr(lg, de=" — Lösungen", en=" — solutions") if solutions else "")
    w = JoinedLines(out)
    w.add(f"# {md_inline(head)}")
    w.add("")
    for student, exercises in by_student(sheet):
        markdown_group(w, student, exercises, lg, name, solutions=solutions)
    w.close()


def markdown_group(
    w: JoinedLines,
    student: str | None,
    exercises: Sequence[Exercise],
    lg: str,
    name: str | None,
    *,
    solutions: bool,
) -> None:
    """One student's section of :func:`sheet_markdown` (the shared exercises: ``None``)."""
    if student is not None:
        who = tr(lg, de="Studierenden-ID", en="Student")
        w.add(f"# {who} {md_inline(printable(student))}")
        w.add("")
    for n, ex in enumerate(exercises, 1):
        if solutions:
            k = get_kind(ex.kind)
            st = k.statement(ex.params, lg)
            figs = [figure_markdown(f, lg) for f in st.figures]
            w.add(
                solution_markdown(
                    f"{n}. {_title(ex, lg)}",
                    st.text,
                    k.explain(ex.params, lg),
                    lg,
                    figs,
                    identity=identity_line(ex, name, lg),
                )
            )
        else:
            w.add(exercise_markdown(ex, lg, n, sheet_name=name))


def _md_step(i: int, s: Step, lang: str) -> list[str]:
    out = [f"{i}. **{md_inline(s.title)}**"]
    if s.formula:
        out.append(f"   - {tr(lang, de='Formel', en='Formula')}: {md_inline(s.formula)}")
    if s.substitution:
        out.append(
            f"   - {tr(lang, de='Eingesetzt', en='Substituted')}: {md_inline(s.substitution)}"
        )
    if s.exact or s.decimal:
        val = md_inline(s.exact or s.decimal)
        if s.exact and s.decimal and s.decimal != s.exact:
            val += f" ≈ {md_inline(s.decimal)}"
        out.append(f"   - {tr(lang, de='Wert', en='Value')}: {val}")
    if s.note:
        out.append(f"   - *{md_inline(s.note)}*")
    return out


def solution_markdown(
    title: str,
    statement: str,
    sol: Solution,
    lang: str,
    figures: Sequence[str] = (),
    *,
    identity: str = "",
) -> str:
    """A worked solution as Markdown; ``figures`` are the statement's figures, already
    rendered (:func:`cgtutor.outputs.markdown.figure_markdown`), shown after the statement.
    ``title``, ``statement`` and ``identity`` are plain text (escaped here); the steps are
    written from their plain Unicode fields, so a plain and a math-aware renderer show the
    same."""
    lines = [f"### {md_inline(title)}", ""]
    for p in _paragraphs(statement):
        lines += [p, ""]
    if identity:
        lines += [f"*{md_inline(identity)}*", ""]
    for fig in figures:
        lines += [fig.rstrip("\n"), ""]
    lines.append(f"**{tr(lang, de='Lösungsweg', en='Worked solution')}**")
    lines.append("")
    for i, s in enumerate(sol.steps, 1):
        lines.extend(_md_step(i, s, lang))
    lines.append("")
    lines.append(f"**{tr(lang, de='Ergebnis', en='Answer')}:** {md_inline(sol.answer_exact)}")
    if sol.answer_decimal and sol.answer_decimal != sol.answer_exact:
        lines.append("")
        lines.append(f"({tr(lang, de='dezimal', en='decimal')}: {md_inline(sol.answer_decimal)})")
    for c in sol.conventions:
        lines.append("")
        lines.append(f"> {md_inline(c)}")
    return "\n".join(lines) + "\n"
