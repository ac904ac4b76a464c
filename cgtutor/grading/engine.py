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

from cgtutor.fsutil import AtomicOutput
from cgtutor.grading.grader import Grader
from cgtutor.grading.reader import GradeOptions, Reader, Record
from cgtutor.grading.report import CsvRows, JsonRows, Summary, Totals, write_side_files
from cgtutor.grading.results import Result
from cgtutor.sheets.sheet import Sheet

__all__ = ["CHUNK_ROWS", "IN_FLIGHT_PER_JOB", "grade_file"]

#: Rows per work unit with ``jobs > 1``.
CHUNK_ROWS = 5_000
#: Work units in flight per worker (bounds memory with ``jobs > 1``).
IN_FLIGHT_PER_JOB = 3


# Worker-process state for jobs > 1.
_WORKER: Grader | None = None


def _worker_init(sheet: Sheet, lang: str | None) -> None:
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
) -> Summary:
    """Grade every record of ``answers`` against ``sheet`` and write the report.

    ``out`` is the report path (written atomically; for the CSV format
    ``REPORT.students.csv`` and ``REPORT.items.csv`` are written next to it, the main report
    last). With ``out=None`` the report goes to ``stream`` (no totals files). ``progress(done,
    total)`` (bytes) is called every :data:`CHUNK_ROWS` records. A bad row never stops the run.

    Raises
    ------
    InputFileError
        The answers file is missing, unreadable or empty, or its header lacks a column.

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
            return _grade_to(stream, reader, records, grader, totals, opts, sheet, progress)
        outp = Path(out)
        with AtomicOutput(outp) as ao:
            summary = _grade_to(ao.file, reader, records, grader, totals, opts, sheet, progress)
            if opts.format == "csv":
                summary.outputs.extend(write_side_files(outp, totals))
            ao.commit()  # the main report last: when it is there, the set is complete
        summary.outputs.insert(0, str(outp))
        return summary
    finally:
        reader.close()


def _grade_to(
    f: IO[str], reader: Reader, records: Iterator[Record], grader: Grader, totals: Totals,
    opts: GradeOptions, sheet: Sheet, progress: Callable[[int, int], None] | None,
) -> Summary:  # fmt: skip
    writer = CsvRows(f) if opts.format == "csv" else JsonRows(f)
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
        students=len({k[0] for k in totals.outcomes}),
        mean_score=totals.mean_score(),
        notices=list(reader.notices),
        cache=stats,
    )
    writer.finish(totals, summary)
    return summary


def _run(
    records: Iterator[Record], grader: Grader, writer: CsvRows | JsonRows, totals: Totals,
    opts: GradeOptions, sheet: Sheet, reader: Reader,
    progress: Callable[[int, int], None] | None,
) -> dict[str, int]:  # fmt: skip
    writerow = writer.writerow
    add = totals.add
    if opts.jobs <= 1:
        grade = grader.grade
        n = 0
        for line, st, ex, an, res in records:
            if res is None:
                res = grade(st.strip(), ex.strip(), an)
            writerow((line, st, ex, an, *res))
            add(st, ex, res)
            n += 1
            if progress is not None and n % CHUNK_ROWS == 0:
                progress(reader.bytes_done(), reader.size)
        if progress is not None:
            progress(reader.size, reader.size)
        return dict(grader.stats)
    import multiprocessing as mp
    import threading

    method = "fork" if "fork" in mp.get_all_start_methods() and threading.active_count() == 1 \
        else "spawn"  # fmt: skip
    ctx = mp.get_context(method)
    stats: dict[int, dict[str, int]] = {}
    with ctx.Pool(opts.jobs, initializer=_worker_init, initargs=(sheet, opts.lang)) as pool:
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
