"""Writing the report: the row writers (CSV or one JSON document), the per-student totals and
the per-exercise item analysis (:class:`Totals`), the run's :class:`Summary`, and the side
files ``REPORT.students.csv`` and ``REPORT.items.csv``."""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from cgtutor.fsutil import AtomicOutput
from cgtutor.grading.results import Result, Status, fmt_score
from cgtutor.kinds.base import Verdict
from cgtutor.sheets.sheet import Sheet

__all__ = [
    "ITEM_COLUMNS",
    "ROW_COLUMNS",
    "STUDENT_COLUMNS",
    "CsvRows",
    "JsonRows",
    "Summary",
    "Totals",
    "write_side_files",
    "write_table",
]

#: The report's row columns, in order.
ROW_COLUMNS = (
    "line", "student", "exercise", "answer", "status", "verdict", "score", "misconception",
    "feedback",
)  # fmt: skip
#: Per-student totals (``REPORT.students.csv``).
STUDENT_COLUMNS = (
    "student", "rows", "graded", "correct", "partial", "incorrect", "unparseable",
    "not_graded", "exercises", "score",
)  # fmt: skip
#: Per-exercise item analysis (``REPORT.items.csv``).
ITEM_COLUMNS = (
    "exercise", "kind", "n", "graded", "correct", "partial", "incorrect", "unparseable",
    "mean_score", "misconceptions",
)  # fmt: skip


class Totals:
    """Counts while the rows stream by; per-student totals and the item analysis at the end.

    Per row only one dict is touched: outcomes are counted per (student, exercise, result).
    Students come in order of first appearance, items in sheet order.
    """

    def __init__(self, sheet: Sheet):
        self.sheet = sheet
        self.outcomes: dict[tuple[str, str, Result], int] = {}
        self.unattributed: dict[str, int] = {}

    def add(self, st: str, ex: str, res: Result) -> None:
        status = res[0]
        if status == "blank" or status == "malformed-row":
            self.unattributed[status] = self.unattributed.get(status, 0) + 1
            return
        k = (st.strip(), ex.strip(), res)
        self.outcomes[k] = self.outcomes.get(k, 0) + 1

    def status_counts(self) -> dict[str, int]:
        out = {s.value: 0 for s in Status}
        for (_, _, res), n in self.outcomes.items():
            out[res[0]] += n
        for k, n in self.unattributed.items():
            out[k] += n
        return out

    def verdict_counts(self) -> dict[str, int]:
        out = {v.value: 0 for v in Verdict}
        for (_, _, res), n in self.outcomes.items():
            if res[1]:
                out[res[1]] += n
        return out

    def student_rows(self) -> list[list[str]]:
        # rows, graded, correct, partial, incorrect, unparseable, not_graded
        stats: dict[str, list[int]] = {}
        best: dict[tuple[str, str], float] = {}
        col = {"correct": 2, "partial": 3, "incorrect": 4}
        for (st, ex, res), n in self.outcomes.items():
            row = stats.get(st)
            if row is None:
                row = stats[st] = [0] * 7
            row[0] += n
            status = res[0]
            if status == "graded":
                row[1] += n
                row[col[res[1]]] += n
            elif status == "unparseable":
                row[5] += n
            else:
                row[6] += n
                continue
            score = float(res[2])
            if best.get((st, ex), -1.0) < score:
                best[(st, ex)] = score
        total: dict[str, float] = {}
        count: dict[str, int] = {}
        for (st, _), score in best.items():
            total[st] = total.get(st, 0.0) + score
            count[st] = count.get(st, 0) + 1
        return [[st, *(str(x) for x in row), str(count.get(st, 0)),
                 fmt_score(total.get(st, 0.0))] for st, row in stats.items()]  # fmt: skip

    def _items(self) -> dict[str, list[Any]]:
        items: dict[str, list[Any]] = {}
        for e in self.sheet.exercises:
            if e.id not in items:
                # kind, n, graded, correct, partial, incorrect, unparseable, score sum, codes
                items[e.id] = [e.kind, 0, 0, 0, 0, 0, 0, 0.0, {}]
        col = {"correct": 3, "partial": 4, "incorrect": 5}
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
        out = []
        for ex, (kind, n, graded, c, p, i, u, total, codes) in self._items().items():
            mean = fmt_score(total / graded) if graded else ""
            mis = "; ".join(f"{k}={codes[k]}" for k in sorted(codes))
            out.append([ex, kind, str(n), str(graded), str(c), str(p), str(i), str(u), mean, mis])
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
    """The report's rows as CSV, the header (:data:`ROW_COLUMNS`) first."""

    def __init__(self, f: IO[str]):
        self.w = csv.writer(f)
        self.w.writerow(ROW_COLUMNS)
        self.writerow = self.w.writerow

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


def write_table(path: Path, cols: Sequence[str], rows: Iterable[list[str]]) -> None:
    """A CSV file (header ``cols``, then ``rows``), written atomically."""
    with AtomicOutput(path) as ao:
        w = csv.writer(ao.file)
        w.writerow(cols)
        w.writerows(rows)
        ao.commit()


def write_side_files(report: Path, totals: Totals) -> list[str]:
    """Write ``REPORT.students.csv`` and ``REPORT.items.csv`` next to ``report`` (a CSV
    report); returns their paths."""
    written = []
    for suffix, cols, rows in (
        (".students.csv", STUDENT_COLUMNS, totals.student_rows()),
        (".items.csv", ITEM_COLUMNS, totals.item_rows()),
    ):
        side = Path(str(report) + suffix)
        write_table(side, cols, rows)
        written.append(str(side))
    return written
