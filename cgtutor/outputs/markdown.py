"""Markdown: statements, figures as tables, sheets, and worked solutions."""

from __future__ import annotations

import json
import re

#: Version tag of the JSON export (bump on incompatible changes).
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from cgtutor.answers import format_number
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Figure, Solution, Step, tr
from cgtutor.outputs.common import (
    _by_student,
    _lang_of,
    _sheet_name,
    _title,
    expanded,
    identity_line,
    printable,
)
from cgtutor.sheets.sheet import Exercise, Sheet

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


def _md_step(i: int, s: Step, lang: str) -> list[str]:
    out = [f"{i}. **{s.title}**"]
    if s.formula_tex or s.formula:
        out.append(
            f"   - {tr(lang, de='Formel', en='Formula')}: "
            + (f"${s.formula_tex}$" if s.formula_tex else s.formula)
        )
    if s.substitution_tex or s.substitution:
        out.append(
            f"   - {tr(lang, de='Eingesetzt', en='Substituted')}: "
            + (f"${s.substitution_tex}$" if s.substitution_tex else s.substitution)
        )
    if s.exact_tex or s.exact:
        val = f"${s.exact_tex}$" if s.exact_tex else s.exact
        if s.decimal and s.decimal != s.exact:
            val += f" ≈ {s.decimal}"
        out.append(f"   - {tr(lang, de='Wert', en='Value')}: {val}")
    elif s.decimal:
        out.append(f"   - {tr(lang, de='Wert', en='Value')}: {s.decimal}")
    if s.note:
        out.append(f"   - *{s.note}*")
    return out


def solution_markdown(
    title: str, statement: str, sol: Solution, lang: str, figures: Sequence[str] = ()
) -> str:
    """A worked solution as Markdown; ``figures`` are the statement's figures, already
    rendered (:func:`cgtutor.outputs.markdown.figure_markdown`), shown after the statement."""
    lines = [f"### {title}", "", statement, ""]
    for fig in figures:
        lines += [fig.rstrip("\n"), ""]
    lines.append(f"**{tr(lang, de='Lösungsweg', en='Worked solution')}**")
    lines.append("")
    for i, s in enumerate(sol.steps, 1):
        lines.extend(_md_step(i, s, lang))
    lines.append("")
    ans = f"${sol.answer_tex}$" if sol.answer_tex else sol.answer_exact
    lines.append(f"**{tr(lang, de='Ergebnis', en='Answer')}:** {ans}")
    if sol.answer_decimal and sol.answer_decimal != sol.answer_exact:
        lines.append(f"({tr(lang, de='dezimal', en='decimal')}: {sol.answer_decimal})")
    for c in sol.conventions:
        lines.append(f"> {c}")
    return "\n".join(lines) + "\n"
