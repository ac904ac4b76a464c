"""Writing the report: the row writers (CSV or one JSON document), the per-student totals and
the per-exercise item analysis (:class:`Totals`), the run's :class:`Summary`, and the side
files ``REPORT.students.csv`` and ``REPORT.items.csv``. CSV cells that a spreadsheet would
run as a formula are escaped (:func:`csv_cell`); the JSON report is verbatim."""

from __future__ import annotations

import csv
import json
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from cgtutor.fsutil import AtomicOutput, FileSet
from cgtutor.grading.results import Result, Status, fmt_score
from cgtutor.kinds.base import Verdict
from cgtutor.sheets.sheet import Sheet
from cgtutor.sheets.variants import CodeIndex, students_of

__all__ = [
    "FORMULA_START",
    "ITEM_COLUMNS",
    "REPORT_ERRORS",
    "ROW_COLUMNS",
    "SIDE_SUFFIXES",
    "STUDENT_COLUMNS",
    "CsvRows",
    "JsonRows",
    "Summary",
    "Totals",
    "csv_cell",
    "csv_row",
    "needs_escape",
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
#: First characters that make a spreadsheet read a CSV cell as a formula (OWASP, "CSV
#: injection"): such a cell gets a leading ``'``, unless it is only numbers (:func:`csv_cell`).
#: All of them sort before ``"A"`` (the engine tests that first, for speed).
FORMULA_START = frozenset("=+-@\t\r")
#: A signed number or list of numbers: digits, spaces and ``. , ; / + -`` only, a digit
#: among the first characters. A spreadsheet can at most compute with it: no function,
#: reference or link can be written with these characters.
_NUMBERS = re.compile(r"[+-][.,]*[0-9][0-9.,;/ +-]*\Z")


def csv_cell(text: str) -> str:
    """A cell as the CSV reports write it: text starting with ``=``, ``+``, ``-``, ``@``, a
    tab or a carriage return gets a leading ``'`` so that no spreadsheet runs it as a
    formula (``=HYPERLINK(…)``, ``=cmd|' /C calc'!A0``, ``-1+cmd|…``, ``@SUM(…)``), except a
    signed number or list of numbers (``-0.5``, ``-0,521; 0,25``, ``-1/2``), which students
    write and which holds nothing a spreadsheet could run.

    Example
    -------
    >>> csv_cell("=1+1"), csv_cell("-0.5"), csv_cell("-0,5; 1"), csv_cell("-sqrt(2)")
    ("'=1+1", '-0.5', '-0,5; 1', "'-sqrt(2)")
    """
    if text[:1] in FORMULA_START and not (text[0] in "+-" and _NUMBERS.match(text)):
        return "'" + text
    return text


def needs_escape(row: tuple[Any, ...]) -> bool:
    """Whether a report row (:data:`ROW_COLUMNS`) has a text cell :func:`csv_cell` changes
    (the engine makes this test inline, for speed)."""
    f = FORMULA_START
    return any(row[i][:1] in f for i in (1, 2, 3, 7, 8))


def csv_row(row: tuple[Any, ...]) -> tuple[Any, ...]:
    """A report row with its text cells (student, exercise, answer, misconception,
    feedback) through :func:`csv_cell`."""
    line, st, ex, an, status, verdict, score, code, feedback = row
    return (line, csv_cell(st), csv_cell(ex), csv_cell(an), status, verdict, score,
            csv_cell(code), csv_cell(feedback))  # fmt: skip


def report_files(report: Path | str, fmt: str = "csv") -> list[Path]:
    """The files a report ``report`` of format ``fmt`` consists of, the report itself first
    (a CSV report has its two side files, :data:`SIDE_SUFFIXES`)."""
    p = Path(report)
    if fmt != "csv":
        return [p]
    return [p, *(Path(str(p) + suffix) for suffix in SIDE_SUFFIXES)]


class Totals:
    """Counts while the rows stream by; per-student totals and the item analysis at the end.

    Per row two dicts are touched: outcomes are counted per (student, exercise, result), and
    per (student, exercise) the first, last and best score and the number of rows (which
    one counts: the sheet's ``repeated_answers``, the last by default). Students come in
    order of first appearance, items in sheet order.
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

    def add(self, st: str, ex: str, res: Result) -> None:
        status = res[0]
        if status == "blank" or status == "malformed-row":
            sid = st.strip() if status == "malformed-row" else ""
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
        """The warning about repeated rows, with the policy that decided (empty when none)."""
        n = self.repeated_pairs()
        if not n:
            return []
        which = {"last": "the last row", "first": "the first row", "best": "the best row"}
        return [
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
        """One row per known student (:data:`STUDENT_COLUMNS`), in order of first appearance:
        a student of a record that is not malformed, or of the sheet's roster. Their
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
        if self.malformed:
            roster = set(students_of(self.sheet))
            for st, (n, pos) in self.malformed.items():
                row = stats.get(st)
                if row is None:
                    if st not in roster:
                        continue
                    row = stats[st] = [0] * 8
                order[st] = min(order.get(st, (pos, 0)), (pos, 0))
                row[0] += n
                row[7] += n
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
        """The number of known students (the rows of :meth:`student_rows`)."""
        known = {k[0] for k in self.outcomes}
        if self.malformed:
            roster = set(students_of(self.sheet))
            known.update(s for s in self.malformed if s in roster)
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
    input (and the texts) through :func:`csv_cell`."""

    def __init__(self, f: IO[str]):
        self.w = csv.writer(f)
        self.w.writerow(ROW_COLUMNS)
        #: writes a row as it is (for a caller that checked it: :func:`needs_escape`)
        self.unchecked = self.w.writerow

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


def write_csv_table(f: IO[str], cols: Sequence[str], rows: Iterable[list[str]]) -> None:
    """A CSV table (header ``cols``, then ``rows``, every cell through :func:`csv_cell`)."""
    w = csv.writer(f)
    w.writerow(cols)
    w.writerows([csv_cell(c) for c in r] for r in rows)


def write_table(path: Path, cols: Sequence[str], rows: Iterable[list[str]]) -> None:
    """A CSV file (header ``cols``, then ``rows``), written atomically."""
    with AtomicOutput(path, errors=REPORT_ERRORS) as ao:
        write_csv_table(ao.file, cols, rows)
        ao.commit()


def side_tables(totals: Totals) -> list[tuple[str, Sequence[str], list[list[str]]]]:
    """The side files' contents: (suffix, columns, rows) per :data:`SIDE_SUFFIXES`."""
    return [
        (SIDE_SUFFIXES[0], STUDENT_COLUMNS, totals.student_rows()),
        (SIDE_SUFFIXES[1], ITEM_COLUMNS, totals.item_rows()),
    ]


def write_side_files(report: Path, totals: Totals) -> list[str]:
    """Write ``REPORT.students.csv`` and ``REPORT.items.csv`` next to ``report`` (a CSV
    report), both or neither (one :class:`~cgtutor.fsutil.FileSet`); returns their paths."""
    written = []
    with FileSet(overwrite=True, errors=REPORT_ERRORS) as fs:
        for suffix, cols, rows in side_tables(totals):
            side = Path(str(report) + suffix)
            write_csv_table(fs.open(side), cols, rows)
            written.append(str(side))
        fs.commit()
    return written
