"""Markdown: statements, figures as tables, sheets, and worked solutions."""

from __future__ import annotations

import functools
import io
import re
from collections.abc import Sequence
from typing import TextIO

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Figure, Solution, Step, tr
from cgtutor.outputs.common import (
    JoinedLines,
    _lang_of,
    _sheet_name,
    _title,
    clean_text,
    identity_line,
    one_line,
    printable,
    rendered_students,
    student_heading,
)
from cgtutor.outputs.figures import (
    MASK_SYMBOLS,
    Pictures,
    figure_notes,
    figure_rows,
    mask_marked_symbols,
    picture,
    require_whole,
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

#: Characters escaped everywhere; ``_`` only where it could open emphasis (after a
#: character that is not a letter or digit: an ``_`` after one, as in ``C_{d−1}``, can only
#: close an emphasis, and every opener is escaped); ``[`` only at the start of a line (a
#: link reference definition) and ``]`` only where a link could follow (``](``, ``][``,
#: ``]:``), so that ``[2i,2j]`` stays as written.
_MD_SPECIAL = re.compile(r"([\\`*<>|$~&])|(?<![0-9A-Za-z])_|^\s{0,3}\[|\](?=[(\[:])", re.MULTILINE)


def md_escape(text: str) -> str:
    r"""Escape Markdown's inline syntax characters (``\ ` * < > | $ ~ &``; ``_`` where it
    could open emphasis; ``[ ]`` where they could make a link) with a backslash.

    Example
    -------
    >>> md_escape("r_d * 2 <b> $x$ _a_ C_{d−1}[2i,2j] [x](y)")
    'r_d \\* 2 \\<b\\> \\$x\\$ \\_a_ C_{d−1}[2i,2j] [x\\](y)'
    """
    return _MD_SPECIAL.sub(_md_backslash, text)


def _md_backslash(m: re.Match[str]) -> str:
    t = m.group(0)
    return t[:-1] + "\\" + t[-1]  # "   [" → "   \[": the indentation kept


def md_inline(text: str) -> str:
    """External text (a title, an id, a student id) for a heading, a table cell or an
    emphasis: on one line, control characters replaced, syntax escaped."""
    return md_escape(one_line(text))


#: The folder, beside a Markdown file, that holds its pictures.
PICTURE_DIR = "figures"


def figure_markdown(fig: Figure, lang: str, pictures: Pictures | None = None) -> str:
    """A figure as a Markdown (GFM) table, with its caption in bold above it and its notes
    (:func:`figure_notes`) below; with ``pictures``, its picture
    (:func:`~cgtutor.outputs.figures.picture`) too, as an image ``figures/NAME.svg`` whose
    file is added to ``pictures`` (written beside the Markdown file)."""
    header, rows = figure_rows(fig, lang)
    lines = []
    if fig.caption:
        lines += [f"**{md_inline(fig.caption)}**", ""]
    drawing = picture(fig, lang) if pictures is not None else None
    if drawing is not None and pictures is not None:
        alt = md_inline(fig.caption or tr(lang, de="Abbildung", en="figure"))
        lines += [
            f"![{_bracket_escape(alt)}]({PICTURE_DIR}/{pictures.add(drawing)})",
            "",
        ]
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


def _bracket_escape(text: str) -> str:
    """An image's alt text with every bracket escaped (md_inline leaves ``[2i,2j]`` as
    written, but inside ``![…]`` a bracket would end the text or open a link)."""
    return re.sub(r"\\.|[\[\]]", lambda m: m[0] if len(m[0]) == 2 else "\\" + m[0], text)


def _answer_word(lang: str) -> str:
    return tr(lang, de="Antwort", en="Answer")


def _paragraphs(text: str) -> list[str]:
    """A kind's text, one escaped Markdown paragraph per line."""
    return [md_escape(clean_text(p)) for p in text.split("\n") if p.strip()]


def exercise_markdown(
    ex: Exercise,
    lang: str,
    number: int,
    *,
    sheet_name: str | None = None,
    pictures: Pictures | None = None,
) -> str:
    """One exercise as Markdown: heading, identity, statement, figures, answer format, line."""
    k = get_kind(ex.kind)
    st = k.statement(ex.params, lang)
    require_whole(st.figures, ex.id)
    lines = [f"## {number}. {md_inline(_title(ex, lang))}", ""]
    lines += [f"*{md_inline(identity_line(ex, sheet_name, lang))}*", ""]
    lines += [p + "\n" for p in _paragraphs(st.text)]
    for fig in st.figures:
        lines += [figure_markdown(fig, lang, pictures)]
    if st.answer_format:
        lines += [f"*{md_inline(st.answer_format)}*", ""]
    lines += [f"**{_answer_word(lang)}:** " + "_" * 40, ""]
    return "\n".join(lines)


def sheet_markdown(
    sheet: Sheet,
    *,
    lang: str | None = None,
    solutions: bool = False,
    pictures: Pictures | None = None,
) -> str:
    """The sheet as printable Markdown (``solutions=True``: the worked solutions).

    A per-student sheet gets one section per student, headed by the student's name and id;
    each student's exercises are numbered from 1. Figures are Markdown tables; with
    ``pictures`` also images (``figures/NAME.svg``, the files collected in ``pictures`` for
    the caller to write beside the Markdown file).

    Example
    -------
    >>> from cgtutor.sheets.refs import shipped_sheet
    >>> "## 5." in sheet_markdown(shipped_sheet("slides"))
    True
    """
    buf = io.StringIO()
    write_sheet_markdown(sheet, buf, lang=lang, solutions=solutions, pictures=pictures)
    return buf.getvalue()


def write_sheet_markdown(
    sheet: Sheet,
    out: TextIO,
    *,
    lang: str | None = None,
    solutions: bool = False,
    pictures: Pictures | None = None,
) -> None:
    """:func:`sheet_markdown` written to ``out`` one student at a time (bounded memory; the
    pictures, content-addressed, are collected in ``pictures``)."""
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    head = sheet.title + (tr(lg, de=" — Lösungen", en=" — solutions") if solutions else "")
    w = JoinedLines(out)
    w.add(f"# {md_inline(head)}")
    w.add("")
    one = sheet.meta.get("student")
    if isinstance(one, str):  # one student's handout: the name on top, exercises from 1
        w.add(f"# {md_inline(student_heading(sheet, one, lg))}")
        w.add("")
        markdown_group(
            w, None, list(sheet.exercises), lg, name, solutions=solutions, pictures=pictures
        )
    else:
        render = functools.partial(_markdown_pieces, lg, name, solutions, pictures is not None)
        for student, _exercises, (pieces, files) in rendered_students(sheet, render):
            markdown_head(w, student, lg, sheet)
            for piece in pieces:
                w.add(piece)
            if pictures is not None and files:
                for fname, svg_text in files.items():  # content-addressed: the first stays
                    pictures.files.setdefault(fname, svg_text)
    w.close()


def markdown_group(
    w: JoinedLines,
    student: str | None,
    exercises: Sequence[Exercise],
    lg: str,
    name: str | None,
    *,
    solutions: bool,
    pictures: Pictures | None = None,
    sheet: Sheet | None = None,
) -> None:
    """One student's section of :func:`sheet_markdown` (the shared exercises: ``None``),
    headed by the student's name and id (:func:`~cgtutor.outputs.common.student_heading`)."""
    markdown_head(w, student, lg, sheet)
    for piece in markdown_pieces(exercises, lg, name, solutions=solutions, pictures=pictures):
        w.add(piece)


def markdown_head(w: JoinedLines, student: str | None, lg: str, sheet: Sheet | None) -> None:
    """The heading of a student's section (none for the shared exercises, ``None``)."""
    if student is not None:
        if sheet is not None:
            w.add(f"# {md_inline(student_heading(sheet, student, lg))}")
        else:
            w.add(f"# {tr(lg, de='Studierenden-ID', en='Student')} {md_inline(printable(student))}")
        w.add("")


def markdown_pieces(
    exercises: Sequence[Exercise],
    lg: str,
    name: str | None,
    *,
    solutions: bool,
    pictures: Pictures | None = None,
) -> list[str]:
    """The exercises of a section of :func:`sheet_markdown` (or their worked solutions),
    numbered from 1, each a piece for :class:`~cgtutor.outputs.common.JoinedLines`."""
    from cgtutor.sheets.variants import worked_solution

    out = []
    for n, ex in enumerate(exercises, 1):
        if solutions:
            k = get_kind(ex.kind)
            st = k.statement(ex.params, lg)
            figs = [figure_markdown(f, lg, pictures) for f in st.figures]
            out.append(
                solution_markdown(
                    f"{n}. {_title(ex, lg)}",
                    st.text,
                    worked_solution(ex, lg),
                    lg,
                    figs,
                    identity=identity_line(ex, name, lg),
                )
            )
        else:
            out.append(exercise_markdown(ex, lg, n, sheet_name=name, pictures=pictures))
    return out


def _markdown_pieces(
    lg: str,
    name: str | None,
    solutions: bool,
    with_pictures: bool,
    sheet: Sheet,
    who: str | None,
    drawn: list[Exercise],
    fixed: list[Exercise],
) -> tuple[list[str], dict[str, str] | None]:
    """A student's :func:`markdown_pieces` and the picture files they link to (with
    ``with_pictures``), as :func:`write_sheet_markdown` renders them in a worker."""
    pictures = Pictures() if with_pictures else None
    pieces = markdown_pieces([*drawn, *fixed], lg, name, solutions=solutions, pictures=pictures)
    return pieces, (pictures.files if pictures is not None else None)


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
