"""The run of ``cgtutor grade``: :func:`grade_file` streams the records of an answers file
through a :class:`~cgtutor.grading.grader.Grader` (in worker processes with ``jobs > 1``)
into the report, written atomically."""

from __future__ import annotations

import itertools
import os
from collections import deque
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

from cgtutor.errors import CgtutorError
from cgtutor.fsutil import FileSet, OutputError
from cgtutor.grading.grader import Grader
from cgtutor.grading.reader import GradeOptions, Reader, Record
from cgtutor.grading.report import (
    CSV_DIALECTS,
    REPORT_ERRORS,
    CsvRows,
    JsonRows,
    Summary,
    Totals,
    csv_row,
    report_files,
    row_risky,
    side_tables,
    write_csv_table,
)
from cgtutor.grading.results import Result, Status
from cgtutor.sheets.sheet import Sheet
from cgtutor.workers import ignore_sigint, start_pool

__all__ = ["CHUNK_ROWS", "IN_FLIGHT_PER_JOB", "grade_file"]

#: Rows per work unit with ``jobs > 1``.
CHUNK_ROWS = 5_000
#: Work units in flight per worker (bounds memory with ``jobs > 1``).
IN_FLIGHT_PER_JOB = 3


# Worker-process state for jobs > 1.
_WORKER: Grader | None = None


def _worker_init(sheet: Sheet, lang: str | None, stored: bool = False) -> None:
    ignore_sigint()
    if stored:  # the command reads the sheet's variants file (a spawned worker is told so)
        from cgtutor.sheets import store

        store.enable()
    global _WORKER
    _WORKER = Grader(sheet, lang=lang)


def _worker_grade(items: list[tuple[str, str, str]]) -> tuple[list[Result], dict[str, int]]:
    assert _WORKER is not None
    g = _WORKER.grade
    return [g(s, e, a) for s, e, a in items], {**_WORKER.stats, "pid": os.getpid()}


def grade_file(
    answers: Path | str,
    sheet: Sheet,
    out: Path | str | None,
    opts: GradeOptions | None = None,
    *,
    stream: IO[str] | None = None,
    progress: Callable[[int, int], None] | None = None,
    overwrite: bool = True,
) -> Summary:
    """Grade every record of ``answers`` against ``sheet`` and write the report.

    ``out`` is the report path; for the CSV format ``REPORT.students.csv`` and
    ``REPORT.items.csv`` go next to it. The report's files are one
    :class:`~cgtutor.fsutil.FileSet`: written to temporary files, all synced, then put in
    place together (the main report last), so a failure or a kill leaves the old set or the
    new one. ``overwrite=False`` refuses, atomically and when the files are put in place,
    to replace any of them (:class:`~cgtutor.fsutil.OutputExistsError`); with ``overwrite``
    a symlink is written through to its target. With ``out=None`` the report goes to
    ``stream`` (no totals files). ``progress(done, total)`` (bytes) is called every
    :data:`CHUNK_ROWS` records. A bad row never stops the run.

    Raises
    ------
    InputFileError
        The answers file is missing, unreadable, not a regular file, too large or empty, or
        its header lacks a column.
    OutputError
        A report file cannot be written (full disk, read-only file system, no permission),
        or exists and ``overwrite`` is false.

    Example
    -------
    >>> import tempfile, pathlib
    >>> from cgtutor.sheets.refs import shipped_sheet
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "a.csv").write_text("student,exercise,answer\\ns1,mipmap,158 133; 113 108; 128\\n")
    >>> grade_file(d / "a.csv", shipped_sheet("slides"), d / "r.csv").status["graded"]
    1
    """
    opts = opts or GradeOptions()
    reader = Reader(Path(answers), opts)
    try:
        records = reader.records
        first = list(itertools.islice(records, 1))  # reads the header: fails before output
        records = itertools.chain(first, records)
        totals = Totals(sheet)
        grader = Grader(sheet, lang=opts.lang)
        if out is None:
            assert stream is not None
            try:
                summary = _grade_to(stream, reader, records, grader, totals, opts, sheet,
                                    progress)  # fmt: skip
                stream.flush()
                return summary
            except (BrokenPipeError, CgtutorError):
                raise
            except OSError as e:
                name = getattr(stream, "name", "the output")
                from cgtutor.fsutil import os_reason_de

                raise OutputError(f"{name}: cannot write the report: {e.strerror or e}") \
                    .with_german(f"{name}: Der Bericht kann nicht geschrieben werden: "
                                 f"{os_reason_de(e)}") from None  # fmt: skip
        outp = Path(out)
        paths = report_files(outp, opts.format)
        with FileSet(overwrite=overwrite, follow_symlinks=True, errors=REPORT_ERRORS) as fs:
            # the side files first, the main report last: when it is new, so is the set
            side_files = [fs.open(p) for p in paths[1:]]
            main = fs.open(outp)
            summary = _grade_to(main, reader, records, grader, totals, opts, sheet, progress,
                                bom=True)  # fmt: skip
            dialect = CSV_DIALECTS[opts.csv_dialect]
            for f, (_, cols, rows) in zip(side_files, side_tables(totals)):
                write_csv_table(f, cols, rows, dialect, bom=True)
            fs.commit()
        summary.outputs.extend(str(p) for p in paths)
        return summary
    finally:
        reader.close()


def _grade_to(
    f: IO[str], reader: Reader, records: Iterator[Record], grader: Grader, totals: Totals,
    opts: GradeOptions, sheet: Sheet, progress: Callable[[int, int], None] | None,
    *, bom: bool = False,
) -> Summary:  # fmt: skip
    writer = CsvRows(f, CSV_DIALECTS[opts.csv_dialect], bom=bom) if opts.format == "csv" \
        else JsonRows(f)  # fmt: skip
    stats = _run(records, grader, writer, totals, opts, sheet, reader, progress)
    status = totals.status_counts()
    summary = Summary(
        answers=reader.path.name,
        sheet=Path(sheet.path).name if sheet.path else "",
        input_format=reader.format,
        encoding=reader.encoding,
        delimiter=reader.delimiter,
        lines=reader.line_count,
        records=sum(status.values()),
        status=status,
        verdicts=totals.verdict_counts(),
        students=totals.student_count(),
        mean_score=totals.mean_score(),
        notices=[*reader.notices, *totals.notices()],
        cache=stats,
    )
    writer.finish(totals, summary)
    return summary


def _german_malformed(records: Iterator[Record]) -> Iterator[Record]:
    """``records`` with the message of a ``malformed-row`` in German
    (:func:`~cgtutor.grading.reader.malformed_de`); the status stays the stable code."""
    from cgtutor.grading.reader import malformed_de

    malformed = Status.MALFORMED.value
    for rec in records:
        res = rec[4]
        if res is not None and res[0] == malformed:
            rec = (*rec[:4], (*res[:4], malformed_de(res[4])))
        yield rec


def _run(
    records: Iterator[Record], grader: Grader, writer: CsvRows | JsonRows, totals: Totals,
    opts: GradeOptions, sheet: Sheet, reader: Reader,
    progress: Callable[[int, int], None] | None,
) -> dict[str, int]:  # fmt: skip
    if grader.lang == "de":  # the report's feedback column in the report's language
        records = _german_malformed(records)
    writerow = writer.writerow
    # A CSV report's cells are checked for formulas here (row_risky, then csv_cell); the
    # JSON report is verbatim.
    escape = isinstance(writer, CsvRows)
    if escape:
        writerow = writer.unchecked  # type: ignore[union-attr,assignment]
    R = row_risky
    add = totals.add
    if opts.jobs <= 1:
        grade = grader.grade
        n = 0
        for line, st, ex, an, res in records:
            if res is None:
                res = grade(st.strip(), ex.strip(), an)
            if escape and R(st, ex, an, res):
                writerow(csv_row((line, st, ex, an, *res)))
            else:
                writerow((line, st, ex, an, *res))
            add(st, ex, res)
            n += 1
            if progress is not None and n % CHUNK_ROWS == 0:
                progress(reader.bytes_done(), reader.size)
        if progress is not None:
            progress(reader.size, reader.size)
        return dict(grader.stats)
    stats: dict[int, dict[str, int]] = {}
    from cgtutor.sheets import store

    with start_pool(opts.jobs, _worker_init, (sheet, opts.lang, store.active())) as pool:
        pending: deque[tuple[list[Record], Any]] = deque()
        limit = opts.jobs * IN_FLIGHT_PER_JOB

        def drain_one() -> None:
            chunk, ar = pending.popleft()
            results, wstats = ar.get()
            stats[wstats.pop("pid")] = wstats
            it = iter(results)
            for line, st, ex, an, res in chunk:
                if res is None:
                    res = next(it)
                if escape and R(st, ex, an, res):
                    writerow(csv_row((line, st, ex, an, *res)))
                else:
                    writerow((line, st, ex, an, *res))
                add(st, ex, res)
            if progress is not None:
                progress(reader.bytes_done(), reader.size)

        while True:
            chunk = list(itertools.islice(records, CHUNK_ROWS))
            if not chunk:
                break
            items = [(st.strip(), ex.strip(), an) for _, st, ex, an, res in chunk if res is None]
            pending.append((chunk, pool.apply_async(_worker_grade, (items,))))
            if len(pending) >= limit:
                drain_one()
        while pending:
            drain_one()
    total: dict[str, int] = {}
    for s in stats.values():
        for k, v in s.items():
            total[k] = total.get(k, 0) + v
    return total
