"""Exports of an exercise sheet: printable Markdown and LaTeX, Moodle XML and GIFT, JSON.

Every export is built from the kinds' own duties (statement, expected, explain), so what is
printed, imported into Moodle or handed to another tool is the same key that ``cgtutor check``
grades with. No click, no rich here (the CLI in :mod:`cgtutor.cli.sheet` is thin).

Formats (docs/exports.md):

``markdown`` / ``latex``
    a printable sheet (statements, figures as Markdown tables / LaTeX ``tabular``, an answer
    line per exercise) or, with ``solutions=True``, the worked solutions. The LaTeX document
    needs only packages of a standard TeX installation (inputenc, fontenc, lmodern, babel,
    amsmath, amssymb, geometry, color).
``moodle-xml``
    Moodle's quiz import XML (built with :mod:`xml.etree.ElementTree`): one ``category``
    question per exercise, then one whole question per variant: ``numerical`` for a single
    value, ``cloze`` (``{1:NUMERICAL:=value:tolerance#…~%0%wrong:tolerance#…}``) for several
    values, ``multichoice`` for multiple-choice kinds; every named misconception's answer at
    0 % with ``check``'s feedback. Moodle's random question then draws one variant per student.
``gift``
    Moodle's GIFT text format, where its grammar can carry the exercise (several values: one
    multiple-choice question of whole answers; :mod:`cgtutor.outputs.gift`).
``json``
    the sheet (re-readable by :func:`cgtutor.sheets.sheet.sheet_from_data`), statements, answers,
    canonical texts and tolerances, for other tools (the instructor's: it holds the key).

What students receive names each variant by an opaque code, never a seed
(:func:`cgtutor.outputs.common.identity_line`); text from a sheet or a roster is escaped for each
format. Tolerances are absolute bands: :meth:`cgtutor.answers.Tolerance.band` of each expected
value (inclusive, like Moodle's own comparison).
"""

from __future__ import annotations

import io
from enum import StrEnum
from typing import TYPE_CHECKING, TextIO

from cgtutor.sheets.sheet import Sheet

if TYPE_CHECKING:  # pragma: no cover
    from cgtutor.outputs.figures import Pictures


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
    buf = io.StringIO()
    write_export(sheet, fmt, buf, lang=lang, solutions=solutions)
    return buf.getvalue()


def write_export(
    sheet: Sheet,
    fmt: ExportFormat | str,
    out: TextIO,
    *,
    lang: str | None = None,
    solutions: bool = False,
    pictures: Pictures | None = None,
) -> None:
    """:func:`export_sheet` written to ``out`` as it is made: one student (Markdown, LaTeX)
    or one question (Moodle XML, GIFT, JSON) at a time, each variant derived once when it is
    reached, so memory does not grow with the roster. Only the format's own module is
    imported, and worked solutions are built only where the format shows them (Markdown and
    LaTeX with ``solutions``, Moodle XML and GIFT as the general feedback). On an error what
    was written is incomplete: write to a file that is discarded then. With ``pictures``
    (Markdown only), the figures are images too, their files collected there for the caller
    to write beside the output (:data:`cgtutor.outputs.markdown.PICTURE_DIR`); Moodle XML
    embeds its pictures, LaTeX draws them with TikZ."""
    f = ExportFormat(fmt)
    if f is ExportFormat.MARKDOWN:
        from cgtutor.outputs.markdown import write_sheet_markdown

        write_sheet_markdown(sheet, out, lang=lang, solutions=solutions, pictures=pictures)
    elif f is ExportFormat.LATEX:
        from cgtutor.outputs.latex import write_sheet_latex

        write_sheet_latex(sheet, out, lang=lang, solutions=solutions)
    elif f is ExportFormat.MOODLE_XML:
        from cgtutor.outputs.moodle import write_moodle_xml

        write_moodle_xml(sheet, out, lang=lang)
    elif f is ExportFormat.GIFT:
        from cgtutor.outputs.gift import write_gift

        write_gift(sheet, out, lang=lang)
    else:
        from cgtutor.outputs.json_export import write_sheet_json

        write_sheet_json(sheet, out, lang=lang)
