"""Reading an answers file as a stream of records: the encoding and the format (CSV/TSV or
JSON Lines) detected per file, lines and fields capped, and every record after the header
turned into exactly one :data:`Record` (bad ones already carrying their ``malformed-row``
result); also :class:`GradeOptions`, the options of a run."""

from __future__ import annotations

import codecs
import csv
import io
import itertools
import json
import re
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import IO, Any

from cgtutor import records
from cgtutor.errors import InputFileError
from cgtutor.grading.results import Result, Status

__all__ = [
    "CSV_FIELD_LIMIT",
    "DEFAULT_COLUMNS",
    "KEEP_CHARS",
    "MAX_FIELD",
    "MAX_LINE",
    "SCAN_CHUNK",
    "GradeOptions",
    "InputInfo",
    "Reader",
    "Record",
    "detect_encoding",
    "detect_format",
]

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
#: Default column names (header names; JSON keys).
DEFAULT_COLUMNS = ("student", "exercise", "answer")


class InputInfo(records.Record):
    format: str  #: "csv" or "jsonl"
    encoding: str
    delimiter: str | None
    notices: tuple[str, ...]
    clean: bool  #: every byte decodes in ``encoding`` (no per-row check needed)


_SURROGATE = re.compile("[\udc80-\udcff]")


def detect_encoding(path: Path, encoding: str | None = None) -> tuple[str, bool, str | None]:
    """Decide how to decode the answers file: ``(encoding, clean, notice)``.

    The rule is in :mod:`cgtutor.grading` ("Encoding"). ``clean`` is True when the whole file
    decodes strictly (rows need no per-row check). Raises :class:`InputFileError` when the file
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


class Reader:
    """The records of an answers file after its header (:attr:`records`, an iterator of
    :data:`Record`), and the count of physical lines."""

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
