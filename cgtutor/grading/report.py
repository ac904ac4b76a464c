"""Writing the report: the row writers (CSV or one JSON document), the per-student totals and
the per-exercise item analysis (:class:`Totals`), the run's :class:`Summary`, and the side
files ``REPORT.students.csv`` and ``REPORT.items.csv``. CSV cells that a spreadsheet would
run as a formula are escaped (:func:`csv_cell`); the JSON report is verbatim."""

from __future__ import annotations

import csv
import json
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from cgtutor.fsutil import AtomicOutput, FileSet, is_stream
from cgtutor.grading.results import Result, Status, fmt_score
from cgtutor.kinds.base import Verdict
from cgtutor.outputs.cells import _RISK, FORMULA_START, SPLIT_CHARS, csv_cell, risky
from cgtutor.records import Record
from cgtutor.sheets.sheet import Sheet
from cgtutor.sheets.variants import CodeIndex, StudentIds, students_of

__all__ = [
    "FORMULA_START",
    "ITEM_COLUMNS",
    "REPORT_ERRORS",
    "ROW_COLUMNS",
    "SIDE_SUFFIXES",
    "STUDENT_COLUMNS",
    "CSV_DIALECTS",
    "DEFAULT_DIALECT",
    "SPLIT_CHARS",
    "CsvDialect",
    "CsvRows",
    "JsonRows",
    "Summary",
    "Totals",
    "csv_cell",
    "csv_row",
    "needs_escape",
    "risky",
    "row_risky",
    "report_files",
    "side_tables",
    "write_csv_table",
    "write_side_files",
    "write_table",
]

#: The report's row columns, in order.
ROW_COLUMNS = (
    "line", "student", "exercise", "answer", "status", "verdict", "score", "misconception",
    "feedback",
)  # fmt: skip
#: Per-student totals (``REPORT.students.csv``): every record of a known student counts
#: (``rows`` = graded + unparseable + not_graded + malformed; unparseable and malformed
#: records count 0 toward ``score``).
STUDENT_COLUMNS = (
    "student", "rows", "graded", "correct", "partial", "incorrect", "unparseable",
    "not_graded", "malformed", "exercises", "score", "repeated",
)  # fmt: skip
#: Per-exercise item analysis (``REPORT.items.csv``): ``n`` = graded + unparseable;
#: ``mean_score`` counts the unparseable answers as 0, ``mean_graded`` leaves them out.
ITEM_COLUMNS = (
    "exercise", "kind", "n", "graded", "correct", "partial", "incorrect", "unparseable",
    "mean_score", "mean_graded", "misconceptions",
)  # fmt: skip
#: The side files of a CSV report ``REPORT``: ``REPORT.students.csv``, ``REPORT.items.csv``.
SIDE_SUFFIXES = (".students.csv", ".items.csv")
#: How the report files write text that is not Unicode (never expected: the reader makes
#: such rows malformed-row and escapes them): backslash escapes, never a failure.
REPORT_ERRORS = "backslashreplace"
#: The library's texts of a result (feedback, misconception) → whether they may need
#: :func:`csv_cell`: the same few texts come back row after row (emptied when full).
_TEXT_RISK: dict[str, bool] = {}
_TEXT_RISK_MAX = 10_000


def row_risky(st: str, ex: str, an: str, res: Result) -> bool:
    """Whether a report row's text cells (student, exercise, answer, and the result's
    misconception and feedback) may need :func:`csv_cell` (the engine's test per row: a
    plain search for a formula character first, the library's texts remembered)."""
    s = st + ex + an
    if ("=" in s or "-" in s or "+" in s or "@" in s or "\t" in s or "\r" in s) and (
        _RISK.search(an) or _RISK.search(st) or _RISK.search(ex)
    ):
        return True
    memo = _TEXT_RISK
    for text in (res[4], res[3]):
        if not text:
            continue
        got = memo.get(text)
        if got is None:
            if len(memo) >= _TEXT_RISK_MAX:
                memo.clear()
            got = memo[text] = _RISK.search(text) is not None
        if got:
            return True
    return False


def needs_escape(row: tuple[Any, ...]) -> bool:
    """Whether a report row (:data:`ROW_COLUMNS`) has a text cell :func:`csv_cell` may change
    (the engine makes this test inline, for speed)."""
    r = _RISK.search
    return any(r(row[i]) for i in (1, 2, 3, 7, 8))


def csv_row(row: tuple[Any, ...]) -> tuple[Any, ...]:
    """A report row with its text cells (student, exercise, answer, misconception,
    feedback) through :func:`csv_cell`."""
    line, st, ex, an, status, verdict, score, code, feedback = row
    return (line, csv_cell(st), csv_cell(ex), csv_cell(an), status, verdict, score,
            _library_cell(code), _library_cell(feedback))  # fmt: skip


#: The library's texts (feedback, misconception codes) as :func:`csv_cell` writes them: the
#: same few come back row after row (emptied when full).
_LIBRARY_CELLS: dict[str, str] = {}


def _library_cell(text: str) -> str:
    got = _LIBRARY_CELLS.get(text)
    if got is None:
        if len(_LIBRARY_CELLS) >= _TEXT_RISK_MAX:
            _LIBRARY_CELLS.clear()
        got = _LIBRARY_CELLS[text] = csv_cell(text)
    return got


class CsvDialect(Record):
    """How the CSV reports are written for a spreadsheet (``grade --csv-dialect``):
    ``en`` (the default) ``,`` between cells and a decimal point, ``de`` (a German
    spreadsheet) ``;`` and a decimal comma, with a UTF-8 byte-order mark at the start of
    a report file, which a spreadsheet needs to read the file as UTF-8."""

    name: str
    delimiter: str
    decimal: str
    bom: bool

    def number(self, text: str) -> str:
        """A score or mean as this dialect writes it (``0.75`` → ``0,75`` in ``de``)."""
        return text if self.decimal == "." else text.replace(".", self.decimal)


#: The CSV dialects of ``grade --csv-dialect`` (docs/grading.md).
CSV_DIALECTS = {
    "en": CsvDialect("en", ",", ".", False),
    "de": CsvDialect("de", ";", ",", True),
}
#: The dialect used when none is asked for.
DEFAULT_DIALECT = CSV_DIALECTS["en"]


def report_files(report: Path | str, fmt: str = "csv") -> list[Path]:
    """The files a report ``report`` of format ``fmt`` consists of, the report itself first
    (a CSV report has its two side files, :data:`SIDE_SUFFIXES`, unless it goes to a
    character device or named pipe such as ``/dev/stdout``: then, as on standard output,
    the report alone)."""
    p = Path(report)
    if fmt != "csv" or is_stream(p):
        return [p]
    return [p, *(Path(str(p) + suffix) for suffix in SIDE_SUFFIXES)]


class Totals:
    """Counts while the rows stream by; per-student totals and the item analysis at the end.

    Per row two dicts are touched: outcomes are counted per (student, exercise, result), and
    per (student, exercise) the first, last and best score and the number of rows (which
    one counts: the sheet's ``repeated_answers``, the last by default). Students come in
    order of first appearance (then the roster's students without a row), items in sheet
    order. Student ids count after NFC normalisation, in the sheet's spelling
    (:class:`~cgtutor.sheets.variants.StudentIds`).
    """

    def __init__(self, sheet: Sheet):
        from cgtutor.sheets.sheet import policy_of

        self.sheet = sheet
        self.repeated = policy_of(sheet).repeated_answers
        #: (student, exercise) → [first, last, best score of the graded rows, rows, graded?]
        self.answered: dict[tuple[str, str], list[Any]] = {}
        self.outcomes: dict[tuple[str, str, Result], int] = {}
        self.unattributed: dict[str, int] = {}
        #: malformed-row records with a student id: id → [count, len(outcomes) when first
        #: seen] (the position keeps the students in order of first appearance)
        self.malformed: dict[str, list[int]] = {}
        #: a code written in the exercise column counts for its exercise
        self.codes = CodeIndex(sheet)
        self.ids = StudentIds(sheet)

    def add(self, st: str, ex: str, res: Result) -> None:
        status = res[0]
        if status == "blank" or status == "malformed-row":
            sid = self.ids.canonical(st.strip()) if status == "malformed-row" else ""
            if sid:
                m = self.malformed.get(sid)
                if m is None:
                    self.malformed[sid] = [1, len(self.outcomes)]
                else:
                    m[0] += 1
                return
            self.unattributed[status] = self.unattributed.get(status, 0) + 1
            return
        st, ex = st.strip(), ex.strip()
        if not (st.isascii() and self.ids.ascii_same):
            st = self.ids.canonical(st)
        if ex not in self.codes.ids and status in ("graded", "unparseable"):
            ex = self.codes.exercise_id(st, ex)
        k = (st, ex, res)
        self.outcomes[k] = self.outcomes.get(k, 0) + 1
        if status == "graded" or status == "unparseable":
            # an unreadable row is no submission (as in practice): it scores 0 only where
            # the student has no graded row for the exercise
            graded = status == "graded"
            score = float(res[2]) if graded else 0.0
            a = self.answered.get((st, ex))
            if a is None:
                self.answered[(st, ex)] = [score, score, score, 1, graded]
            elif graded and not a[4]:
                a[:] = [score, score, score, a[3] + 1, True]
            else:
                if graded:
                    a[1] = score
                    if score > a[2]:
                        a[2] = score
                a[3] += 1

    def repeated_pairs(self) -> int:
        """How many (student, exercise) pairs were answered in more than one row."""
        return sum(1 for a in self.answered.values() if a[3] > 1)

    def notices(self) -> list[str]:
        """Notes for the summary: ids written in more than one Unicode form, and the warning
        about repeated rows with the policy that decided."""
        out = self.ids.notices()
        n = self.repeated_pairs()
        if not n:
            return out
        which = {"last": "the last row", "first": "the first row", "best": "the best row"}
        return out + [
            f"{n} time{'s' if n != 1 else ''} a student answered one exercise in several rows; "
            f"counted: {which[self.repeated]} (sheet setting repeated_answers = "
            f'"{self.repeated}"; the students file lists the rows per exercise).'
        ]

    def status_counts(self) -> dict[str, int]:
        out = {s.value: 0 for s in Status}
        for (_, _, res), n in self.outcomes.items():
            out[res[0]] += n
        for k, n in self.unattributed.items():
            out[k] += n
        out[Status.MALFORMED.value] += sum(m[0] for m in self.malformed.values())
        return out

    def verdict_counts(self) -> dict[str, int]:
        out = {v.value: 0 for v in Verdict}
        for (_, _, res), n in self.outcomes.items():
            if res[1]:
                out[res[1]] += n
        return out

    def student_rows(self) -> list[list[str]]:
        """One row per known student (:data:`STUDENT_COLUMNS`): a student of a record that is
        not malformed, in order of first appearance, and every student of the sheet's roster
        (the ones without any record last, in the roster's order, with zeros). Their
        malformed-row records count in ``rows`` and ``malformed`` (0 toward the score);
        malformed records of other ids stay in the summary's count only."""
        # rows, graded, correct, partial, incorrect, unparseable, not_graded, malformed
        stats: dict[str, list[int]] = {}
        order: dict[str, tuple[int, int]] = {}
        # an imprecise answer (right values, too few places) counts with the partial ones
        col = {"correct": 2, "partial": 3, "imprecise": 3, "incorrect": 4}
        for i, ((st, _ex, res), n) in enumerate(self.outcomes.items()):
            row = stats.get(st)
            if row is None:
                row = stats[st] = [0] * 8
                order[st] = (i, 1)
            row[0] += n
            status = res[0]
            if status == "graded":
                row[1] += n
                row[col[res[1]]] += n
            elif status == "unparseable":
                row[5] += n
            else:
                row[6] += n
        listed = students_of(self.sheet)
        if self.malformed:
            roster = set(listed)
            for st, (n, pos) in self.malformed.items():
                row = stats.get(st)
                if row is None:
                    if st not in roster:
                        continue
                    row = stats[st] = [0] * 8
                order[st] = min(order.get(st, (pos, 0)), (pos, 0))
                row[0] += n
                row[7] += n
        end = len(self.outcomes) + 1
        for k, st in enumerate(listed):  # the roster's students without a row: zeros
            if st not in stats:
                stats[st] = [0] * 8
                order[st] = (end + k, 2)
        total: dict[str, float] = {}
        count: dict[str, int] = {}
        repeated: dict[str, list[str]] = {}
        pick = {"first": 0, "last": 1, "best": 2}[self.repeated]
        for (st, ex), a in self.answered.items():
            total[st] = total.get(st, 0.0) + a[pick]
            count[st] = count.get(st, 0) + 1
            if a[3] > 1:
                repeated.setdefault(st, []).append(f"{ex}={int(a[3])}")
        return [[st, *(str(x) for x in stats[st]), str(count.get(st, 0)),
                 fmt_score(total.get(st, 0.0)), "; ".join(repeated.get(st, ()))]
                for st in sorted(stats, key=order.__getitem__)]  # fmt: skip

    def student_count(self) -> int:
        """The number of known students (the rows of :meth:`student_rows`: the roster's
        students, and every other id of a record that is not malformed)."""
        known = {k[0] for k in self.outcomes}
        known.update(students_of(self.sheet))
        return len(known)

    def _items(self) -> dict[str, list[Any]]:
        items: dict[str, list[Any]] = {}
        for e in self.sheet.exercises:
            if e.id not in items:
                # kind, n, graded, correct, partial, incorrect, unparseable, score sum, codes
                items[e.id] = [e.kind, 0, 0, 0, 0, 0, 0, 0.0, {}]
        col = {"correct": 3, "partial": 4, "imprecise": 4, "incorrect": 5}
        for (_, ex, res), n in self.outcomes.items():
            status = res[0]
            if status != "graded" and status != "unparseable":
                continue
            it = items[ex]
            it[1] += n
            if status == "unparseable":
                it[6] += n
                continue
            it[2] += n
            it[col[res[1]]] += n
            it[7] += float(res[2]) * n
            if res[3]:
                it[8][res[3]] = it[8].get(res[3], 0) + n
        return items

    def item_rows(self) -> list[list[str]]:
        """One row per exercise of the sheet (:data:`ITEM_COLUMNS`), in sheet order."""
        out = []
        for ex, (kind, n, graded, c, p, i, u, total, codes) in self._items().items():
            mean = fmt_score(total / n) if n else ""  # unparseable answers count as 0
            mean_graded = fmt_score(total / graded) if graded else ""
            mis = "; ".join(f"{k}={codes[k]}" for k in sorted(codes))
            out.append([ex, kind, str(n), str(graded), str(c), str(p), str(i), str(u), mean,
                        mean_graded, mis])  # fmt: skip
        return out

    def mean_score(self) -> float | None:
        graded = total = 0.0
        for it in self._items().values():
            graded += it[2]
            total += it[7]
        return round(total / graded, 6) if graded else None


@dataclass
class Summary:
    """What a run did. ``status`` counts add up to ``records`` (every record after the header
    is one report row); ``lines`` counts physical lines, the header included."""

    answers: str
    sheet: str
    input_format: str
    encoding: str
    delimiter: str | None
    lines: int
    records: int
    status: dict[str, int]
    verdicts: dict[str, int]
    students: int
    mean_score: float | None
    notices: list[str]
    outputs: list[str] = field(default_factory=list)
    cache: dict[str, int] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The deterministic part (written into JSON reports)."""
        return {
            "answers": self.answers, "sheet": self.sheet, "input_format": self.input_format,
            "encoding": self.encoding, "delimiter": self.delimiter, "lines": self.lines,
            "records": self.records, "status": self.status, "verdicts": self.verdicts,
            "students": self.students, "mean_score": self.mean_score, "notices": self.notices,
        }  # fmt: skip


class CsvRows:
    """The report's rows as CSV, the header (:data:`ROW_COLUMNS`) first; the cells from the
    input (and the texts) through :func:`csv_cell`; ``dialect`` a :class:`CsvDialect`
    (``bom``: write its byte-order mark first, for a file)."""

    def __init__(self, f: IO[str], dialect: CsvDialect = DEFAULT_DIALECT, *,
                 bom: bool = False):  # fmt: skip
        if bom and dialect.bom:
            f.write("\ufeff")
        self.w = csv.writer(f, delimiter=dialect.delimiter)
        self.w.writerow(ROW_COLUMNS)
        #: writes a row as it is (for a caller that checked it: :func:`needs_escape`)
        self.unchecked: Callable[[tuple[Any, ...]], None] = self.w.writerow
        if dialect.decimal != ".":
            write, number = self.w.writerow, dialect.number

            def unchecked(row: tuple[Any, ...]) -> None:
                score = row[6]
                if "." in score:
                    row = (*row[:6], number(score), *row[7:])
                write(row)

            self.unchecked = unchecked

    def writerow(self, row: tuple[Any, ...]) -> None:
        self.unchecked(csv_row(row) if needs_escape(row) else row)

    def finish(self, totals: Totals, summary: Summary) -> None:
        pass


class JsonRows:
    """One JSON document, written as it goes: ``{"rows": [...], "students": [...], "items":
    [...], "summary": {...}}``."""

    def __init__(self, f: IO[str]):
        self.f = f
        self.first = True
        f.write('{"rows": [')

    def writerow(self, row: tuple[Any, ...]) -> None:
        line, st, ex, an, status, verdict, score, code, feedback = row
        obj = {"line": line, "student": st, "exercise": ex, "answer": an, "status": status,
               "verdict": verdict or None, "score": float(score) if score else None,
               "misconception": code or None, "feedback": feedback}  # fmt: skip
        self.f.write(("\n" if self.first else ",\n") + json.dumps(obj, ensure_ascii=False))
        self.first = False

    def finish(self, totals: Totals, summary: Summary) -> None:
        students = [dict(zip(STUDENT_COLUMNS, r)) for r in totals.student_rows()]
        items = [dict(zip(ITEM_COLUMNS, r)) for r in totals.item_rows()]
        self.f.write('\n],\n"students": ' + json.dumps(students, ensure_ascii=False))
        self.f.write(',\n"items": ' + json.dumps(items, ensure_ascii=False))
        self.f.write(',\n"summary": ' + json.dumps(summary.to_json(), ensure_ascii=False))
        self.f.write("}\n")


#: The columns of the side files that hold a decimal number (written in the dialect's way).
DECIMAL_COLUMNS = frozenset({"score", "mean_score", "mean_graded"})


def write_csv_table(
    f: IO[str],
    cols: Sequence[str],
    rows: Iterable[list[str]],
    dialect: CsvDialect = DEFAULT_DIALECT,
    *,
    bom: bool = False,
) -> None:
    """A CSV table (header ``cols``, then ``rows``, every cell through :func:`csv_cell`; the
    :data:`DECIMAL_COLUMNS` in the dialect's decimal sign; ``bom``: the dialect's
    byte-order mark first)."""
    if bom and dialect.bom:
        f.write("\ufeff")
    w = csv.writer(f, delimiter=dialect.delimiter)
    w.writerow(cols)
    dec = [i for i, c in enumerate(cols) if c in DECIMAL_COLUMNS] if dialect.decimal != "." \
        else []  # fmt: skip
    for r in rows:
        cells = [csv_cell(c) for c in r]
        for i in dec:
            cells[i] = dialect.number(cells[i])
        w.writerow(cells)


def write_table(path: Path, cols: Sequence[str], rows: Iterable[list[str]],
                dialect: CsvDialect = DEFAULT_DIALECT) -> None:  # fmt: skip
    """A CSV file (header ``cols``, then ``rows``), written atomically."""
    with AtomicOutput(path, errors=REPORT_ERRORS) as ao:
        write_csv_table(ao.file, cols, rows, dialect, bom=True)
        ao.commit()


def side_tables(totals: Totals) -> list[tuple[str, Sequence[str], list[list[str]]]]:
    """The side files' contents: (suffix, columns, rows) per :data:`SIDE_SUFFIXES`."""
    return [
        (SIDE_SUFFIXES[0], STUDENT_COLUMNS, totals.student_rows()),
        (SIDE_SUFFIXES[1], ITEM_COLUMNS, totals.item_rows()),
    ]


def write_side_files(report: Path, totals: Totals,
                     dialect: CsvDialect = DEFAULT_DIALECT) -> list[str]:  # fmt: skip
    """Write ``REPORT.students.csv`` and ``REPORT.items.csv`` next to ``report`` (a CSV
    report), both or neither (one :class:`~cgtutor.fsutil.FileSet`); returns their paths."""
    written = []
    with FileSet(overwrite=True, errors=REPORT_ERRORS) as fs:
        for suffix, cols, rows in side_tables(totals):
            side = Path(str(report) + suffix)
            write_csv_table(fs.open(side), cols, rows, dialect, bom=True)
            written.append(str(side))
        fs.commit()
    return written
