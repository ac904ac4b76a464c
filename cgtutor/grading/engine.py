"""Batch grading: a file of answers (CSV, TSV or JSON Lines) against a sheet → a report.

Issue 4, "Batch grading". The library side of ``cgtutor grade`` (no click, no rich here):

* **Input** is read as a stream. CSV/TSV: the delimiter is ``--delimiter``, else a tab for a
  ``.tsv`` file or a header line holding a tab, else ``;`` when the header line holds more
  ``;`` than ``,`` (German spreadsheets), else ``,``. JSON Lines (``.jsonl``/``.ndjson``, or a
  first line starting with ``{``): one object per line. Column (key) names are configurable.
* **Encoding**, decided per file before reading (:func:`detect_encoding`): a UTF-16 BOM →
  UTF-16; the whole file strictly valid UTF-8 (BOM or not) → UTF-8; otherwise, if no line of
  the file is non-ASCII valid UTF-8 → Windows-1252 (German Excel), with a notice; else UTF-8,
  and each row holding bytes that are not UTF-8 becomes ``malformed-row`` ("malformed row:
  not UTF-8"). Undecodable bytes never stop the run.
* **Nothing is lost**: every record after the header (a CSV record may span several physical
  lines through a quoted newline; a JSON Lines record is one line) becomes exactly one report
  row with a :class:`Status`; ``sum(summary["status"].values()) == summary["records"]``.
  Blank records (nothing but whitespace and delimiters) are reported with status ``blank``.
* **Limits**: a field longer than :data:`MAX_FIELD` characters makes its row ``malformed-row``
  and the report keeps the first :data:`KEEP_CHARS` characters plus a marker; a physical line
  longer than :data:`MAX_LINE` characters is skipped (the record holding it is
  ``malformed-row``); a CSV field growing past :data:`CSV_FIELD_LIMIT` characters (an unclosed
  quote) ends its record as ``malformed-row``. Memory stays bounded by these limits, the caches
  (:data:`ANSWER_CACHE_MAX`, :data:`VARIANT_CACHE_MAX`) and the per-student/per-item totals.
* **Output** is written atomically (:class:`AtomicOutput`): an unnamed temporary file in the
  report's folder (``O_TMPFILE`` on Linux, else a hidden ``.NAME.*.tmp``), fsync, then
  ``os.replace``. The rows file holds no timestamp; rows keep the input order; the same input
  gives a byte-identical report, with any ``jobs``.
* **Speed**: prepared variants (key, misconceptions, exact comparison bounds) are cached; results
  are cached per (variant, answer text); plain numeric answers take a fast path
  (:func:`fast_values`) that reads exactly what :func:`~cgtutor.answers.parse_answer` reads and
  decides with exact integer arithmetic (float keys: a float test with a safety margin, the
  exact :meth:`~cgtutor.answers.Tolerance.accepts` when inside the margin); anything else goes
  through the kind's own ``check``.
"""

from __future__ import annotations

import codecs
import csv
import io
import itertools
import json
import os
import re
import tempfile
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from fractions import Fraction
from pathlib import Path
from typing import IO, Any

from cgtutor import records
from cgtutor.answers import MAX_LENGTH, Answer, Scalar
from cgtutor.errors import InputFileError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import DEFAULT_LANG, Expected, Kind, Misconception, Verdict, tr
from cgtutor.sheets.sheet import Exercise, Sheet
from cgtutor.sheets.variants import (
    UnknownExerciseError,
    UnknownStudentError,
    is_per_student,
    resolve_variant,
)

__all__ = [
    "ITEM_COLUMNS",
    "ROW_COLUMNS",
    "STUDENT_COLUMNS",
    "AtomicOutput",
    "Grader",
    "GradeOptions",
    "Status",
    "Summary",
    "detect_encoding",
    "detect_format",
    "fast_values",
    "grade_file",
    "resolve_variant",
]

# --------------------------------------------------------------------------------------------
# Limits and conventions
# --------------------------------------------------------------------------------------------

#: Longest field (student, exercise, answer) graded; longer → malformed-row.
MAX_FIELD = 100_000
#: Characters of an over-long field kept in the report.
KEEP_CHARS = 1_000
#: Longest physical input line read; a longer line is skipped (its record is malformed-row).
MAX_LINE = 1_000_000
#: The csv module's field limit: a quoted field growing past it (an unclosed quote) ends the
#: record as malformed-row.
CSV_FIELD_LIMIT = MAX_LINE
#: Bytes read at a time while checking the encoding.
SCAN_CHUNK = 1 << 20
#: Rows per work unit with ``jobs > 1``.
CHUNK_ROWS = 5_000
#: Work units in flight per worker (bounds memory with ``jobs > 1``).
IN_FLIGHT_PER_JOB = 3
#: Cached (variant, answer text) results; the cache is emptied when it holds more.
ANSWER_CACHE_MAX = 200_000
#: Cached prepared variants (keys, misconceptions, bounds); emptied when it holds more.
VARIANT_CACHE_MAX = 20_000
#: Kinds overriding ``parse`` whose parse returns ``parse_answer(text, expected_count=n)``
#: whenever that reading has ``n`` values (mipmap only adds a fallback for other counts).
FAST_PARSE_COMPATIBLE = frozenset({"mipmap"})
#: Default column names (header names; JSON keys).
DEFAULT_COLUMNS = ("student", "exercise", "answer")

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


class Status(StrEnum):
    """What happened to one input record."""

    GRADED = "graded"  #: the answer was read and graded (correct, partial or incorrect)
    UNPARSEABLE = "unparseable"  #: the answer could not be read (not graded, score 0)
    UNKNOWN_EXERCISE = "unknown-exercise"  #: no exercise with that id in the sheet
    UNKNOWN_STUDENT = "unknown-student"  #: per-student variants exist, none for this student
    MALFORMED = "malformed-row"  #: missing/extra fields, bad encoding, over-long field or line
    BLANK = "blank"  #: an empty record (counted, not graded)


#: The outcome of one record as written to the report: status, verdict, score (as written:
#: ``"1"``, ``"0.5"``, ``"0.3333"``; empty when not graded), misconception code, feedback.
#: For graded answers it is a pure function of (variant, answer text, language).
Result = tuple[str, str, str, str, str]


# --------------------------------------------------------------------------------------------
# Per-student variants
# --------------------------------------------------------------------------------------------


# --------------------------------------------------------------------------------------------
# The fast path for plain numeric answers
# --------------------------------------------------------------------------------------------

_TIGHT_COMMA = re.compile(r"[0-9],[0-9]")
_NUM_DOT = r"[+-]?[0-9]{1,15}(?:\.[0-9]{1,15})?"
_NUM_COMMA = r"[+-]?[0-9]{1,15}(?:[.,][0-9]{1,15})?"
# Separators the grammar reads as "next value": spaces, one ';' or newline, or a comma (a
# comma between digits is a decimal comma in the comma mode, so there it must be followed by
# whitespace: ``1,5,2`` is refused by the parser as ambiguous and never taken here).
_SEP_DOT = r"(?:[ \t]*[,;\n][ \t]*|[ \t]+)"
_SEP_COMMA = r"(?:[ \t]*[;\n][ \t]*|[ \t]*,[ \t]+|[ \t]+)"
_FULL_DOT = re.compile(rf"[ \t]*{_NUM_DOT}(?:{_SEP_DOT}{_NUM_DOT})*[ \t]*\Z")
_FULL_COMMA = re.compile(rf"[ \t]*{_NUM_COMMA}(?:{_SEP_COMMA}{_NUM_COMMA})*[ \t]*\Z")
_TOK_DOT = re.compile(_NUM_DOT)
_TOK_COMMA = re.compile(_NUM_COMMA)
_POW10 = tuple(10**k for k in range(16))
#: Relative safety margin of the float test for float keys (far above float64 rounding).
FLOAT_MARGIN = 2.0**-40
_SLACK = 2.0**-45  # = answers.FLOAT_SLACK_RELATIVE


def fast_values(text: str, n: int) -> list[tuple[int, int, str]] | None:
    """Read a plain numeric answer of exactly ``n`` values, or ``None`` when unsure.

    Accepts only what :func:`~cgtutor.answers.parse_answer` ``(text, expected_count=n)``
    reads to the same ``n`` exact decimals: optionally signed decimals (at most 15 digits on
    each side of the point) separated by spaces, one ``;``, one newline, or a comma; a comma
    between digits makes every such comma a decimal comma (then a separating comma needs a
    space after it). Returns ``(N, k, token)`` per value, the value being ``N / 10**k``.
    ``None`` means "use the full parser", never "wrong".

    Example
    -------
    >>> fast_values("0,5; -1,25", 2)
    [(5, 1, '0,5'), (-125, 2, '-1,25')]
    >>> fast_values("1,5", 2) is None
    True
    """
    if len(text) > MAX_LENGTH:
        return None
    if _TIGHT_COMMA.search(text):
        if not _FULL_COMMA.match(text):
            return None
        toks = _TOK_COMMA.findall(text)
    else:
        if not _FULL_DOT.match(text):
            return None
        toks = _TOK_DOT.findall(text)
    if len(toks) != n:
        return None
    out = []
    for t in toks:
        i = t.find(".")
        if i < 0:
            i = t.find(",")
        if i < 0:
            out.append((int(t), 0, t))
        else:
            out.append((int(t[:i] + t[i + 1 :]), len(t) - i - 1, t))
    return out


# A comparison bound: (True, lo_num, lo_den, hi_num, hi_den) for an exact target, or
# (False, target_float, band_float, target) for a float target.
_Bound = tuple[Any, ...]


def _bound(target: Any, exp: Expected) -> _Bound:
    tol = exp.tolerance
    if isinstance(target, float):
        band = tol.band(Fraction(target))
        return (False, target, float(band), target)
    e = Fraction(target)
    band = tol.band(e)
    lo, hi = e - band, e + band
    return (True, lo.numerator, lo.denominator, hi.numerator, hi.denominator)


def _accepts(b: _Bound, v: tuple[int, int, str], exp: Expected) -> bool:
    N, k, tok = v
    if b[0]:
        p = _POW10[k]
        return bool(b[1] * p <= N * b[2] and N * b[4] <= b[3] * p)
    g = float(tok.replace(",", "."))
    e = b[1]
    ag, ae = abs(g), abs(e)
    rhs = b[2] + _SLACK * (ag if ag > ae else ae)
    d = abs(g - e)
    m = FLOAT_MARGIN * (ag + ae + b[2])
    if d <= rhs - m:
        return True
    if d > rhs + m:
        return False
    return exp.tolerance.accepts(Scalar(g, Fraction(N, _POW10[k])), b[3])


# --------------------------------------------------------------------------------------------
# Prepared variants and the grader
# --------------------------------------------------------------------------------------------


def _fast_capable(kind: Kind, exp: Expected) -> bool:
    t = type(kind)
    if exp.choices is not None or t.check is not Kind.check or t.grade is not Kind.grade:
        return False
    return t.parse is Kind.parse or kind.name in FAST_PARSE_COMPATIBLE


@dataclass
class _Prepared:
    kind: Kind
    params: Mapping[str, Any]
    exp: Expected
    wrong: list[Misconception]
    lang: str
    fast: bool
    exp_bounds: list[_Bound]
    mis_bounds: list[tuple[str, list[_Bound]]]
    #: key of the shared feedback cache: same kind, labels and tolerance → same texts
    fb_key: tuple[str, tuple[str, ...], Any]
    answers: dict[str, Result] = field(default_factory=dict)


def _prepare(ex: Exercise, lang: str) -> _Prepared:
    kind = get_kind(ex.kind)
    exp = kind.expected(ex.params)
    wrong = list(kind.misconceptions(ex.params))
    fast = _fast_capable(kind, exp)
    n = len(exp.values)
    exp_bounds = [_bound(v, exp) for v in exp.values] if fast else []
    mis_bounds = (
        [(m.code, [_bound(v, exp) for v in m.values]) for m in wrong if len(m.values) == n]
        if fast
        else []
    )
    return _Prepared(kind, ex.params, exp, wrong, lang, fast, exp_bounds, mis_bounds,
                     (kind.name, exp.labels, exp.tolerance))  # fmt: skip


def _fmt_score(x: float) -> str:
    s = f"{x:.4f}".rstrip("0").rstrip(".")
    return s or "0"


class Grader:
    """Grades (student, exercise, answer) triples against one sheet, with caches.

    A :data:`Result` depends only on the sheet, the language and the triple: the caches
    change the speed, never a result. ``stats`` counts fast-path decisions, full checks by the
    kind, cache hits and prepared variants.

    Example
    -------
    >>> from cgtutor.sheets.refs import shipped_sheet
    >>> g = Grader(shipped_sheet("slides"), lang="en")
    >>> g.grade("s1", "mipmap", "158 133; 113 108; 128")[:3]
    ('graded', 'correct', '1')
    """

    def __init__(self, sheet: Sheet, *, lang: str | None = None):
        self.sheet = sheet
        self.lang = lang or sheet.lang or DEFAULT_LANG
        self._shared_only: set[str] = set()
        per_student_ids = {e.id for e in sheet.exercises if e.student is not None}
        derive = is_per_student(sheet)
        for e in sheet.exercises:
            if (
                e.student is None
                and e.id not in per_student_ids
                and not (derive and e.seed is None)
            ):
                self._shared_only.add(e.id)
        self._variants: dict[Any, _Prepared | Result] = {}
        self._feedback: dict[tuple[Any, tuple[bool, ...], str | None], str] = {}
        self._cached = 0
        self.stats = {"fast": 0, "full": 0, "cached": 0, "variants": 0}

    # -- variants --------------------------------------------------------------------
    def _variant(self, student: str, ex_id: str) -> _Prepared | Result:
        key: Any = ex_id if ex_id in self._shared_only else (student, ex_id)
        got = self._variants.get(key)
        if got is not None:
            return got
        if len(self._variants) >= VARIANT_CACHE_MAX:
            self._variants.clear()
            self._cached = 0
        lang = self.lang
        out: _Prepared | Result
        try:
            ex = resolve_variant(self.sheet, student, ex_id)
        except UnknownExerciseError:
            msg = tr(lang, de=f"Das Blatt hat keine Aufgabe {ex_id!r}.",
                     en=f"The sheet has no exercise {ex_id!r}.")  # fmt: skip
            out = (Status.UNKNOWN_EXERCISE.value, "", "", "", msg)
        except UnknownStudentError:
            msg = tr(lang, de=f"Das Blatt hat keine Variante von {ex_id!r} für {student!r}.",
                     en=f"The sheet has no variant of {ex_id!r} for {student!r}.")  # fmt: skip
            out = (Status.UNKNOWN_STUDENT.value, "", "", "", msg)
        else:
            self.stats["variants"] += 1
            out = _prepare(ex, lang)
        self._variants[key] = out
        return out

    # -- answers ---------------------------------------------------------------------
    def grade(self, student: str, ex_id: str, answer: str) -> Result:
        """Grade one answer (``student`` and ``ex_id`` stripped and non-empty)."""
        prep = self._variant(student, ex_id)
        if isinstance(prep, tuple):
            return prep
        hit = prep.answers.get(answer)
        if hit is not None:
            self.stats["cached"] += 1
            return hit
        res = self._grade_new(prep, answer)
        if self._cached >= ANSWER_CACHE_MAX:
            for v in self._variants.values():
                if not isinstance(v, tuple):
                    v.answers.clear()
            self._cached = 0
        prep.answers[answer] = res
        self._cached += 1
        return res

    def _grade_new(self, prep: _Prepared, text: str) -> Result:
        if prep.fast:
            vals = fast_values(text, len(prep.exp.values))
            if vals is not None:
                verdict, score, code, comps = self._fast(prep, vals)
                fkey = (prep.fb_key, comps, code)
                fb = self._feedback.get(fkey)
                if fb is not None:
                    self.stats["fast"] += 1
                    return (Status.GRADED.value, verdict, _fmt_score(score), code or "", fb)
                # First time this outcome is seen: the library writes the feedback (and
                # confirms the fast verdict).
                exact = [Fraction(N, _POW10[k]) for N, k, _ in vals]
                answer = Answer(tuple(Scalar(float(q), q) for q in exact), None, text)
                full = prep.kind.grade(prep.params, answer, prep.lang, exp=prep.exp,
                                       wrong=prep.wrong)  # fmt: skip
                self.stats["full"] += 1
                if (str(full.verdict), full.score, full.code, full.components) == (
                    verdict,
                    score,
                    code,
                    comps,
                ):
                    self._feedback[fkey] = full.feedback
                else:  # never expected: the library's verdict wins, the fast path stops
                    prep.fast = False
                return self._result(full)
        self.stats["full"] += 1
        res = prep.kind.check(prep.params, text, prep.lang, exp=prep.exp, wrong=prep.wrong)
        return self._result(res)

    @staticmethod
    def _result(res: Any) -> Result:
        status = Status.UNPARSEABLE if res.verdict is Verdict.UNPARSEABLE else Status.GRADED
        return (status.value, str(res.verdict), _fmt_score(res.score), res.code or "",
                res.feedback)  # fmt: skip

    @staticmethod
    def _fast(
        prep: _Prepared, vals: list[tuple[int, int, str]]
    ) -> tuple[str, float, str | None, tuple[bool, ...]]:
        exp = prep.exp
        comps = tuple(_accepts(b, v, exp) for b, v in zip(prep.exp_bounds, vals))
        n = len(comps)
        if all(comps):
            return (Verdict.CORRECT.value, 1.0, None, comps)
        score = sum(comps) / n
        verdict = (Verdict.PARTIAL if score > 0 else Verdict.INCORRECT).value
        for code, bounds in prep.mis_bounds:
            if all(_accepts(b, v, exp) for b, v in zip(bounds, vals)):
                return (verdict, score, code, comps)
        return (verdict, score, None, comps)


# --------------------------------------------------------------------------------------------
# Reading the answers file
# --------------------------------------------------------------------------------------------


class InputInfo(records.Record):
    format: str  #: "csv" or "jsonl"
    encoding: str
    delimiter: str | None
    notices: tuple[str, ...]
    clean: bool  #: every byte decodes in ``encoding`` (no per-row check needed)


_SURROGATE = re.compile("[\udc80-\udcff]")


def detect_encoding(path: Path, encoding: str | None = None) -> tuple[str, bool, str | None]:
    """Decide how to decode the answers file: ``(encoding, clean, notice)``.

    See the module docstring for the rule. ``clean`` is True when the whole file decodes
    strictly (rows need no per-row check). Raises :class:`InputFileError` when the file
    cannot be read.

    Example
    -------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "a.csv"
    >>> _ = p.write_bytes("student;answer\\nM\\xfcller;0,5\\n".encode("cp1252"))
    >>> detect_encoding(p)[:2]
    ('cp1252', True)
    """
    try:
        with open(path, "rb") as f:
            head = f.read(4)
            if encoding is not None:
                return encoding, _decodes(f, encoding, head), None
            if head.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
                return "utf-16", _decodes(f, "utf-16", head), None
            if _decodes(f, "utf-8", head):
                return "utf-8-sig", True, None
            # Not UTF-8: is any line valid non-ASCII UTF-8?
            f.seek(0)
            real = False
            while line := f.readline(SCAN_CHUNK):
                if line.isascii():
                    continue
                try:
                    line.decode("utf-8")
                except UnicodeDecodeError:
                    continue
                real = True
                break
    except OSError as e:
        raise InputFileError(f"{path}: cannot be read: {e.strerror}") from None
    if real:
        return (
            "utf-8-sig",
            False,
            (
                f"{path.name} is UTF-8 with some bytes that are not; those rows are reported as "
                "malformed-row"
            ),
        )
    with open(path, "rb") as f:
        clean = _decodes(f, "cp1252", b"")
    return "cp1252", clean, f"{path.name} is not UTF-8; read as Windows-1252 (cp1252)"


def _decodes(f: IO[bytes], encoding: str, head: bytes) -> bool:
    f.seek(0)
    dec = codecs.getincrementaldecoder(encoding)("strict")
    try:
        while chunk := f.read(SCAN_CHUNK):
            dec.decode(chunk)
        dec.decode(b"", final=True)
    except (UnicodeDecodeError, LookupError):
        return False
    return True


class GradeOptions(records.Record):
    """How to read the answers and write the report (the CLI's options)."""

    columns: tuple[str, str, str] = DEFAULT_COLUMNS
    encoding: str | None = None
    delimiter: str | None = None
    lang: str | None = None
    format: str = "csv"  #: "csv" or "json"
    jobs: int = 1


def detect_format(
    path: Path, first_line: str, delimiter: str | None = None
) -> tuple[str, str | None]:
    """``("jsonl", None)`` or ``("csv", delimiter)`` from the file name and header line.

    Example
    -------
    >>> detect_format(Path("a.csv"), "student;exercise;answer\\n")
    ('csv', ';')
    """
    suffix = path.suffix.lower()
    if delimiter is None and (
        suffix in (".jsonl", ".ndjson") or first_line.lstrip().startswith("{")
    ):
        return "jsonl", None
    if delimiter is not None:
        return "csv", delimiter
    if suffix == ".tsv" or "\t" in first_line:
        return "csv", "\t"
    if first_line.count(";") > first_line.count(","):
        return "csv", ";"
    return "csv", ","


def _capped_lines(f: IO[str], overlong: dict[int, tuple[str, int]]) -> Iterator[str]:
    """Physical lines of ``f``, each at most MAX_LINE characters. A longer line is replaced by
    a bare newline and recorded in ``overlong`` (line number → first characters, length)."""
    readline = f.readline
    cap = MAX_LINE
    n = 0
    while True:
        line = readline(cap)
        if not line:
            return
        n += 1
        if len(line) == cap and line[-1] not in "\r\n":
            total = len(line)
            keep = line[:KEEP_CHARS]
            while True:
                more = readline(cap)
                total += len(more)
                if not more or more[-1] in "\r\n":
                    break
            overlong[n] = (keep, total)
            yield "\n"
            continue
        yield line


#: A record: (first line number, student, exercise, answer, result or None = to be graded).
Record = tuple[int, str, str, str, "Result | None"]
_BLANK: Result = (Status.BLANK.value, "", "", "", "")


def _truncated(s: str) -> str:
    return f"{s[:KEEP_CHARS]} […truncated: {len(s):,} characters]"


def _desurrogate(s: str) -> str:
    if s.isascii():
        return s
    return s.encode("utf-8", "surrogateescape").decode("utf-8", "replace")


def _malformed(line: int, student: str, exercise: str, answer: str, msg: str) -> Record:
    res = (Status.MALFORMED.value, "", "", "", msg)
    return (line, _desurrogate(student), _desurrogate(exercise), _desurrogate(answer), res)


def _check_fields(
    line: int, student: str, exercise: str, answer: str, clean: bool, encoding: str
) -> Record:
    """The slow checks of one record (the reader calls this only when a quick test fails)."""
    if not clean:
        for v in (student, exercise, answer):
            if not v.isascii() and _SURROGATE.search(v):
                name = "UTF-8" if encoding.startswith("utf-8") else encoding
                return _malformed(line, student, exercise, answer, f"malformed row: not {name}")
    for name, v in (("student", student), ("exercise", exercise), ("answer", answer)):
        if len(v) > MAX_FIELD:
            s, e, a = (_truncated(x) if len(x) > MAX_FIELD else x
                       for x in (student, exercise, answer))  # fmt: skip
            return _malformed(line, s, e, a,
                              f"malformed row: the {name} is longer than {MAX_FIELD:,} "
                              f"characters ({len(v):,}); the report keeps the first "
                              f"{KEEP_CHARS:,}")  # fmt: skip
    if not student.strip():
        return _malformed(line, student, exercise, answer, "malformed row: no student")
    if not exercise.strip():
        return _malformed(line, student, exercise, answer, "malformed row: no exercise")
    return (line, student, exercise, answer, None)


def _open_text(path: Path, encoding: str) -> IO[str]:
    try:
        raw = open(path, "rb")  # noqa: SIM115 - closed through the wrapper by the caller
    except OSError as e:
        raise InputFileError(f"{path}: cannot be read: {e.strerror}") from None
    return io.TextIOWrapper(raw, encoding=encoding, errors="surrogateescape", newline="")


def _column_index(header: list[str], names: Sequence[str], path: Path) -> list[int]:
    norm = [h.strip().casefold() for h in header]
    out = []
    for name in names:
        want = name.strip().casefold()
        hits = [i for i, h in enumerate(norm) if h == want]
        if not hits:
            have = ", ".join(repr(h.strip()) for h in header) or "(nothing)"
            raise InputFileError(
                f"{path}, line 1: the header has no column {name!r}; it has: {have} "
                "(use --student-column/--exercise-column/--answer-column to name them)"
            )
        if len(hits) > 1:
            raise InputFileError(f"{path}, line 1: the header has the column {name!r} twice")
        out.append(hits[0])
    return out


class _Reader:
    """The records of an answers file after its header, and the count of physical lines."""

    def __init__(self, path: Path, opts: GradeOptions):
        if not path.is_file():
            raise InputFileError(f"{path}: no such file" if not path.exists()
                                 else f"{path}: not a file")  # fmt: skip
        self.path = path
        enc, clean, notice = detect_encoding(path, opts.encoding)
        self.encoding, self.clean = enc, clean
        self.notices = [notice] if notice else []
        self.size = path.stat().st_size
        self.f = _open_text(path, enc)
        self.raw: IO[bytes] = self.f.buffer  # type: ignore[attr-defined]
        self.overlong: dict[int, tuple[str, int]] = {}
        self._jsonl_lines = 0
        try:
            self.lines = _capped_lines(self.f, self.overlong)
            first = next(self.lines, "")
            if not first:
                raise InputFileError(f"{path}: the file is empty; expected a header line")
            self.format, self.delimiter = detect_format(path, first, opts.delimiter)
            src = itertools.chain([first], self.lines)
            if self.format == "jsonl":
                self.records: Iterator[Record] = self._jsonl(src, opts.columns)
            else:
                assert self.delimiter is not None
                csv.field_size_limit(max(csv.field_size_limit(), CSV_FIELD_LIMIT))
                self.reader = csv.reader(src, delimiter=self.delimiter, strict=False)
                self.records = self._csv(opts.columns)
        except BaseException:
            self.f.close()
            raise

    @property
    def line_count(self) -> int:
        return self._jsonl_lines if self.format == "jsonl" else self.reader.line_num

    def bytes_done(self) -> int:
        try:
            return min(self.raw.tell(), self.size)
        except (OSError, ValueError):
            return 0

    def close(self) -> None:
        self.f.close()

    def _overlong_record(self, start: int, end: int) -> Record | None:
        for n in range(start, end + 1):
            if n in self.overlong:
                keep, total = self.overlong.pop(n)
                return _malformed(start, "", "", f"{keep} […truncated: {total:,} characters]",
                                  f"malformed row: line {n} is longer than {MAX_LINE:,} "
                                  f"characters ({total:,}); it was skipped")  # fmt: skip
        return None

    def _csv(self, columns: Sequence[str]) -> Iterator[Record]:
        reader, path, clean, enc = self.reader, self.path, self.clean, self.encoding
        try:
            header = next(reader)
        except (csv.Error, StopIteration) as e:
            raise InputFileError(f"{path}, line 1: the header cannot be read: {e}") from None
        if not any(h.strip() for h in header):
            raise InputFileError(f"{path}, line 1: the header line is empty")
        if not clean and any(_SURROGATE.search(h) for h in header):
            raise InputFileError(f"{path}, line 1: the header is not valid {enc}")
        si, ei, ai = _column_index(header, columns, path)
        width = len(header)
        overlong = self.overlong
        delim = self.delimiter or ","
        seen = reader.line_num
        limit = MAX_FIELD
        while True:
            start = seen + 1
            try:
                row = next(reader)
            except StopIteration:
                return
            except csv.Error as e:
                seen = reader.line_num
                yield self._overlong_record(start, seen) or _malformed(
                    start, "", "", "", f"malformed row: {e} (an unclosed quote?)")  # fmt: skip
                continue
            end = seen = reader.line_num
            if overlong:
                bad = self._overlong_record(start, end)
                if bad is not None:
                    yield bad
                    continue
            if len(row) == width:
                st, ex, an = row[si], row[ei], row[ai]
                if (clean and len(an) <= limit and len(st) <= limit and len(ex) <= limit
                        and st.strip() and ex.strip()):  # fmt: skip
                    yield (start, st, ex, an, None)
                    continue
                if "".join(row).strip():
                    yield _check_fields(start, st, ex, an, clean, enc)
                    continue
            if not "".join(row).strip():
                yield (start, "", "", "", _BLANK)
                continue
            st = row[si] if si < len(row) else ""
            ex = row[ei] if ei < len(row) else ""
            an = delim.join(row[ai:]) if ai < len(row) else ""
            rec = _check_fields(start, st, ex, an, clean, enc)
            if rec[4] is not None:
                yield rec
                continue
            hint = " (an unquoted delimiter or decimal comma in a field?)" if len(row) > width \
                else ""  # fmt: skip
            msg = f"malformed row: {len(row)} fields, the header has {width}{hint}"
            yield _malformed(start, st, ex, an, msg)

    def _jsonl(self, src: Iterable[str], columns: Sequence[str]) -> Iterator[Record]:
        skey, ekey, akey = columns
        clean, enc = self.clean, self.encoding
        for n, line in enumerate(src, start=1):
            self._jsonl_lines = n
            if self.overlong:
                bad = self._overlong_record(n, n)
                if bad is not None:
                    yield bad
                    continue
            text = line.rstrip("\r\n")
            if not text.strip():
                yield (n, "", "", "", _BLANK)
                continue
            if not clean and _SURROGATE.search(text):
                name = "UTF-8" if enc.startswith("utf-8") else enc
                yield _malformed(n, "", "", text[:MAX_FIELD], f"malformed row: not {name}")
                continue
            try:
                obj = json.loads(text, parse_float=str, parse_int=str,
                                 parse_constant=_reject_constant)  # fmt: skip
            except (ValueError, RecursionError) as e:
                yield _malformed(n, "", "", _cap(text), f"malformed row: not JSON ({e})")
                continue
            if not isinstance(obj, dict):
                yield _malformed(n, "", "", _cap(text), "malformed row: not a JSON object")
                continue
            vals: list[str] = []
            bad_msg = None
            for key in (skey, ekey, akey):
                v = obj.get(key)
                if v is None:
                    bad_msg = f"malformed row: no {key!r} field"
                elif not isinstance(v, str):
                    bad_msg = f"malformed row: the {key!r} field must be a string or a number"
                if bad_msg:
                    break
                vals.append(str(v))
            if bad_msg:
                vals += [""] * (3 - len(vals))
                yield _malformed(n, vals[0], vals[1], vals[2] or _cap(text), bad_msg)
                continue
            yield _check_fields(n, vals[0], vals[1], vals[2], True, enc)


def _cap(s: str) -> str:
    return s if len(s) <= MAX_FIELD else _truncated(s)


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not allowed")


# --------------------------------------------------------------------------------------------
# Writing: atomic output
# --------------------------------------------------------------------------------------------


class AtomicOutput:
    """A text file that appears at ``path`` only when complete (context manager).

    On Linux the data goes to an unnamed ``O_TMPFILE`` in the same folder (nothing is left
    behind even after SIGKILL); elsewhere to a hidden ``.NAME.*.tmp`` file that is removed on
    any exception. :meth:`commit` fsyncs and ``os.replace``-s it into place; leaving the block
    without :meth:`commit` (an error, Ctrl-C) discards it and the old file stays intact.

    Example
    -------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "r.csv"
    >>> with AtomicOutput(p) as out:
    ...     _ = out.file.write("x\\n")
    ...     out.commit()
    >>> p.read_text()
    'x\\n'
    """

    def __init__(self, path: Path | str):
        self.path = Path(path)
        self.dir = self.path.parent
        self._name: str | None = None
        fd = -1
        tmpfile = getattr(os, "O_TMPFILE", 0)
        if tmpfile and os.path.isdir("/proc/self/fd"):
            try:
                fd = os.open(self.dir, tmpfile | os.O_WRONLY, 0o644)
            except OSError:
                fd = -1
        if fd < 0:
            fd, self._name = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".tmp",
                                              dir=self.dir)  # fmt: skip
        self.file: IO[str] = open(fd, "w", encoding="utf-8", newline="")  # noqa: SIM115
        self.committed = False

    def __enter__(self) -> AtomicOutput:
        return self

    def commit(self) -> None:
        """Flush, fsync and move into place."""
        self.file.flush()
        os.fsync(self.file.fileno())
        if self._name is None:
            self._name = self._link()
        self.file.close()
        try:
            os.replace(self._name, self.path)
        except BaseException:
            _unlink(self._name)
            raise
        self.committed = True

    def _link(self) -> str:
        dfd = os.open(self.dir, os.O_RDONLY)
        try:
            for _ in range(100):
                cand = f".{self.path.name}.{os.urandom(6).hex()}.tmp"
                try:  # linkat(AT_SYMLINK_FOLLOW): give the unnamed file a name
                    os.link(f"/proc/self/fd/{self.file.fileno()}", cand, dst_dir_fd=dfd)
                except FileExistsError:
                    continue
                return str(self.dir / cand)
        finally:
            os.close(dfd)
        raise OSError(f"cannot create a temporary file next to {self.path}")

    def discard(self) -> None:
        if not self.file.closed:
            self.file.close()
        if self._name is not None and not self.committed:
            _unlink(self._name)

    def __exit__(self, *exc: object) -> None:
        if not self.committed:
            self.discard()


def _unlink(name: str) -> None:
    try:
        os.unlink(name)
    except FileNotFoundError:
        pass


# --------------------------------------------------------------------------------------------
# Totals
# --------------------------------------------------------------------------------------------


class _Totals:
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
                 _fmt_score(total.get(st, 0.0))] for st, row in stats.items()]  # fmt: skip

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
            mean = _fmt_score(total / graded) if graded else ""
            mis = "; ".join(f"{k}={codes[k]}" for k in sorted(codes))
            out.append([ex, kind, str(n), str(graded), str(c), str(p), str(i), str(u), mean, mis])
        return out

    def mean_score(self) -> float | None:
        graded = total = 0.0
        for it in self._items().values():
            graded += it[2]
            total += it[7]
        return round(total / graded, 6) if graded else None


# --------------------------------------------------------------------------------------------
# The run
# --------------------------------------------------------------------------------------------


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
    reader = _Reader(Path(answers), opts)
    try:
        records = reader.records
        first = list(itertools.islice(records, 1))  # reads the header: fails before output
        records = itertools.chain(first, records)
        totals = _Totals(sheet)
        grader = Grader(sheet, lang=opts.lang)
        if out is None:
            assert stream is not None
            return _grade_to(stream, reader, records, grader, totals, opts, sheet, progress)
        outp = Path(out)
        with AtomicOutput(outp) as ao:
            summary = _grade_to(ao.file, reader, records, grader, totals, opts, sheet, progress)
            if opts.format == "csv":
                for suffix, cols, rows in (
                    (".students.csv", STUDENT_COLUMNS, totals.student_rows()),
                    (".items.csv", ITEM_COLUMNS, totals.item_rows()),
                ):
                    side = Path(str(outp) + suffix)
                    _write_table(side, cols, rows)
                    summary.outputs.append(str(side))
            ao.commit()  # the main report last: when it is there, the set is complete
        summary.outputs.insert(0, str(outp))
        return summary
    finally:
        reader.close()


def _write_table(path: Path, cols: Sequence[str], rows: Iterable[list[str]]) -> None:
    with AtomicOutput(path) as ao:
        w = csv.writer(ao.file)
        w.writerow(cols)
        w.writerows(rows)
        ao.commit()


def _grade_to(
    f: IO[str], reader: _Reader, records: Iterator[Record], grader: Grader, totals: _Totals,
    opts: GradeOptions, sheet: Sheet, progress: Callable[[int, int], None] | None,
) -> Summary:  # fmt: skip
    writer = _CsvRows(f) if opts.format == "csv" else _JsonRows(f)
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


class _CsvRows:
    def __init__(self, f: IO[str]):
        self.w = csv.writer(f)
        self.w.writerow(ROW_COLUMNS)
        self.writerow = self.w.writerow

    def finish(self, totals: _Totals, summary: Summary) -> None:
        pass


class _JsonRows:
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

    def finish(self, totals: _Totals, summary: Summary) -> None:
        students = [dict(zip(STUDENT_COLUMNS, r)) for r in totals.student_rows()]
        items = [dict(zip(ITEM_COLUMNS, r)) for r in totals.item_rows()]
        self.f.write('\n],\n"students": ' + json.dumps(students, ensure_ascii=False))
        self.f.write(',\n"items": ' + json.dumps(items, ensure_ascii=False))
        self.f.write(',\n"summary": ' + json.dumps(summary.to_json(), ensure_ascii=False))
        self.f.write("}\n")


def _run(
    records: Iterator[Record], grader: Grader, writer: _CsvRows | _JsonRows, totals: _Totals,
    opts: GradeOptions, sheet: Sheet, reader: _Reader,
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
