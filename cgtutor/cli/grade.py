"""``cgtutor grade``: batch grading from the command line (a thin layer over
:mod:`cgtutor.grading`; rich is imported only for the summary table and the progress bar)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click

from cgtutor.cli import i18n
from cgtutor.cli.options import force_option, jobs_option, lang_option, secret_option
from cgtutor.errors import CgtutorError


@click.command("grade")
@click.argument("answers", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--sheet",
    "sheet_path",
    required=True,
    type=click.Path(path_type=Path),
    metavar="SHEET",
    help="The exercise sheet (TOML) the answers belong to, or a shipped one (slides).",
)
@click.option(
    "-o",
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Report file (written atomically). Without it the rows go to stdout.",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["csv", "json"]),
    default=None,
    help="Report format (default: json for a .json report, else csv).",
)
@jobs_option()
@click.option(
    "--student-column",
    default="student",
    show_default=True,
    help="Header name (JSON key) of the student id.",
)
@click.option(
    "--exercise-column",
    default="exercise",
    show_default=True,
    help="Header name (JSON key) of the exercise id.",
)
@click.option(
    "--answer-column",
    default="answer",
    show_default=True,
    help="Header name (JSON key) of the answer.",
)
@click.option(
    "--encoding",
    default=None,
    help="Encoding of ANSWERS (default: UTF-8, else Windows-1252, detected per file).",
)
@click.option(
    "--delimiter",
    default=None,
    help="CSV delimiter (default: detected from the header line; \\t for a tab).",
)
@click.option(
    "--csv-dialect",
    type=click.Choice(["en", "de"]),
    default=None,
    help="How a CSV report is written: en (',' and a decimal point, the default) or de (';' "
    "and a decimal comma, with a UTF-8 byte-order mark: what a German spreadsheet opens).",
)
@lang_option("Language of the feedback (default: the sheet's).")
@force_option("Overwrite an existing report and its side files (a symlink is written through).")
@click.option(
    "--summary/--no-summary", default=True, show_default=True, help="Print a summary table."
)
@secret_option()
def grade_cmd(answers: Path, sheet_path: Path, out: Path | None, fmt: str | None, jobs: int,
              student_column: str, exercise_column: str, answer_column: str,
              encoding: str | None, delimiter: str | None, csv_dialect: str | None,
              lang: str | None, force: bool, summary: bool,
              secret_file: str | None = None) -> None:  # fmt: skip
    """Grade a file of answers (CSV, TSV or JSON Lines) against SHEET.

    Columns student, exercise, answer (names configurable). Every input row appears in the
    report with a status (graded, unparseable, unknown-exercise, unknown-student,
    malformed-row, blank). A CSV report gets REPORT.students.csv and REPORT.items.csv next to
    it. Exit status 0 when the run completed, 2 when it could not be done.

    \b
    Example:
        cgtutor grade answers.csv --sheet exercises/slides.toml --out report.csv
    """
    from cgtutor.grading.engine import grade_file
    from cgtutor.grading.reader import GradeOptions
    from cgtutor.sheets.refs import SHIPPED_SHEETS, shipped_sheet
    from cgtutor.sheets.sheet import load_sheet

    if delimiter is not None:
        delimiter = {"\\t": "\t", "tab": "\t", "TAB": "\t"}.get(delimiter, delimiter)
        if len(delimiter) != 1 or delimiter in '"\r\n':
            raise CgtutorError(f"--delimiter must be one character other than a quote or a "
                               f"newline, got {delimiter!r}").with_german(
                f"--delimiter muss ein Zeichen sein, weder Anführungszeichen noch "
                f"Zeilenumbruch, nicht {delimiter!r}")  # fmt: skip
    if encoding is not None:
        import codecs

        try:
            info = codecs.lookup(encoding)
        except LookupError:
            raise CgtutorError(f"--encoding: unknown encoding {encoding!r}").with_german(
                f"--encoding: unbekannte Zeichenkodierung {encoding!r}"
            ) from None
        if not getattr(info, "_is_text_encoding", True):  # rot13, zlib, base64, …
            raise CgtutorError(f"--encoding: {encoding!r} is not a text encoding").with_german(
                f"--encoding: {encoding!r} ist keine Zeichenkodierung für Text"
            )
    if fmt is None:
        fmt = "json" if out is not None and out.suffix.lower() == ".json" else "csv"
    if csv_dialect is not None and fmt != "csv":
        raise click.UsageError(i18n.tr(
            de="--csv-dialect gilt nur für einen CSV-Bericht (--format csv).",
            en="--csv-dialect applies to a CSV report only (--format csv)."))  # fmt: skip
    if out is not None:
        _check_report_paths(answers, out, fmt, force)
    if str(sheet_path) in SHIPPED_SHEETS and not sheet_path.exists():
        sheet = shipped_sheet(str(sheet_path))
    else:
        sheet = load_sheet(sheet_path)
    if secret_file is not None or "secret_id" in sheet.meta:  # a secret sheet's variants
        from cgtutor.sheets.secret import read_secret, with_secret
        from cgtutor.sheets.variants import sheet_secret

        given = read_secret(secret_file) if secret_file is not None else None
        sheet = with_secret(sheet, sheet_secret(sheet, given) or given)  # found once, up front
    opts = GradeOptions(
        columns=(student_column, exercise_column, answer_column), encoding=encoding,
        delimiter=delimiter, lang=lang, format=fmt, jobs=jobs,
        csv_dialect=csv_dialect or "en",
    )  # fmt: skip
    err = sys.stderr
    progress_cb, bar = _progress(err)
    from cgtutor.sheets import store

    click.get_current_context().with_resource(store.reading())  # the variants sheet drew
    try:
        if out is None:
            res = grade_file(answers, sheet, None, opts, stream=sys.stdout,
                             progress=progress_cb)  # fmt: skip
        else:
            res = grade_file(answers, sheet, out, opts, progress=progress_cb, overwrite=force)
    finally:
        if bar is not None:
            bar.stop()
    for note in res.notices:
        click.echo(i18n.tr(de=f"Hinweis: {i18n.note_de(note)}", en=f"Note: {note}"), err=True)
    if summary:
        _print_summary(res, to_stdout=out is not None)


def _check_report_paths(answers: Path, out: Path, fmt: str, force: bool) -> None:
    """Refuse early what the report cannot be (the library checks again, atomically, when it
    puts the files in place; :func:`cgtutor.fsutil.check_output`): without --force an
    existing report or side file, a dangling symlink too; the answers file; a folder that is
    missing or a file; a folder, socket or block device at a report's name. A character
    device or named pipe is written to in place (and has no side files)."""
    from cgtutor.fsutil import check_output
    from cgtutor.grading.report import report_files

    paths = report_files(out, fmt)
    if answers.exists():
        src = answers.resolve()
        for p in paths:
            if p.resolve() == src:
                raise CgtutorError(f"{p}: the report would overwrite the answers file").with_german(
                    f"{p}: Der Bericht würde die Antwortdatei überschreiben"
                )
    for p in paths:
        check_output(p, overwrite=force)


def _progress(stream: Any) -> tuple[Any, Any]:
    """A rich progress bar over the bytes read, on a terminal only (no refresh thread, so
    worker processes can be forked safely)."""
    if not (hasattr(stream, "isatty") and stream.isatty()):
        return None, None
    from rich.console import Console
    from rich.progress import BarColumn, DownloadColumn, Progress, TimeRemainingColumn

    bar = Progress("[progress.description]{task.description}", BarColumn(), DownloadColumn(),
                   TimeRemainingColumn(), console=Console(file=stream), auto_refresh=False,
                   transient=True)  # fmt: skip
    task = bar.add_task("grading", total=None)
    bar.start()

    def cb(done: int, total: int) -> None:
        bar.update(task, completed=done, total=total)
        bar.refresh()

    return cb, bar


def _print_summary(res: Any, *, to_stdout: bool) -> None:
    from rich.console import Console
    from rich.table import Table

    from cgtutor.cli.render import text

    con = Console(file=sys.stdout if to_stdout else sys.stderr)
    # file names come from the command line: shown as written, never read as markup
    de = i18n.current() == "de"

    def n(x: int) -> str:  # digit groups: 12,345 in English, 12 345 in German (DIN 5008)
        return (f"{x:,}".replace(",", "\u00a0") if x >= 10_000 else str(x)) if de else f"{x:,}"

    t = Table(title=text(i18n.tr(
        de=f"{res.answers}: {n(res.records)} Zeilen ({n(res.lines)} Dateizeilen) gegen "
        f"{res.sheet}",
        en=f"{res.answers}: {res.records:,} rows ({res.lines:,} lines) against {res.sheet}",
    )))  # fmt: skip
    t.add_column(i18n.tr(de="Status", en="status"))
    t.add_column(i18n.tr(de="Zeilen", en="rows"), justify="right")
    for k, v in res.status.items():
        t.add_row(STATUS_DE.get(k, k) if de else k, n(v))
    t.add_section()
    for k, v in res.verdicts.items():
        t.add_row(i18n.tr(de=f"  Urteil: {VERDICT_DE.get(k, k)}", en=f"  verdict {k}"), n(v))
    t.add_section()
    t.add_row(i18n.tr(de="Studierende", en="students"), n(res.students))
    mean = "—" if res.mean_score is None else f"{res.mean_score:.3f}"
    t.add_row(i18n.tr(de="Mittelwert der Punkte (bewertet)", en="mean score (graded)"),
              mean.replace(".", ",") if de else mean)  # fmt: skip
    con.print(t)
    for p in res.outputs:
        con.print(text(i18n.tr(de=f"geschrieben: {p}", en=f"wrote {p}")))


#: The statuses of the report (stable codes in the files) as the German summary names them.
STATUS_DE = {
    "graded": "bewertet",
    "unparseable": "nicht lesbar",
    "unknown-exercise": "unbekannte Aufgabe",
    "unknown-student": "unbekannte Person",
    "malformed-row": "fehlerhafte Zeile",
    "blank": "leer",
}
#: The verdicts (stable codes) as the German summary names them.
VERDICT_DE = {
    "correct": "richtig",
    "partial": "teilweise richtig",
    "imprecise": "zu ungenau",
    "incorrect": "falsch",
    "unparseable": "nicht lesbar",
}
