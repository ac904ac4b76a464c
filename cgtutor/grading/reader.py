"""Reading an answers file as a stream of records: the encoding and the format (CSV/TSV or
JSON Lines) detected per file, lines, records and fields capped, and every record after the
header turned into exactly one :data:`Record` (bad ones already carrying their
``malformed-row`` result); also :class:`GradeOptions`, the options of a run."""

from __future__ import annotations

import codecs
import csv
import io
import itertools
import json
import os
import re
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from typing import IO, Any

from cgtutor import records
from cgtutor.errors import InputFileError
from cgtutor.fsutil import open_regular, os_reason_de
from cgtutor.grading.results import Result, Status

__all__ = [
    "CSV_FIELD_LIMIT",
    "DECODE_ERRORS",
    "DEFAULT_COLUMNS",
    "KEEP_CHARS",
    "MAX_FIELD",
    "MAX_INPUT_BYTES",
    "MAX_LINE",
    "MAX_RECORD",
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
#: Longest physical input line read, in characters, not counting its line end; a longer line
#: is skipped (its record is malformed-row).
MAX_LINE = 1_000_000
#: Longest CSV record that spans several lines (quoted newlines), in characters, its line ends
#: included; a longer one is one malformed-row, read to its end.
MAX_RECORD = 1_000_000
#: The csv module's field limit, above anything a record within the limits can hold (the
#: reader stops a record itself, at :data:`MAX_RECORD`).
CSV_FIELD_LIMIT = MAX_LINE + MAX_RECORD + 8
#: Largest answers file read, in bytes (checked before reading, with the file's type).
MAX_INPUT_BYTES = 2 * 1024**3
#: Bytes read at a time while checking the encoding.
SCAN_CHUNK = 1 << 20
#: Default column names (header names; JSON keys).
DEFAULT_COLUMNS = ("student", "exercise", "answer")
#: The decoding error handler: every byte that cannot be decoded becomes U+DC00 + byte (as
#: ``surrogateescape``, for all bytes), so that a bad byte in any encoding (UTF-16 too) is
#: kept in its row, which becomes malformed-row, and never stops the reading.
DECODE_ERRORS = "cgtutor-bytes"


def _escape_bytes(err: UnicodeError) -> tuple[str, int]:
    if isinstance(err, UnicodeDecodeError):
        bad = err.object[err.start : err.end]
        return "".join(chr(0xDC00 + b) for b in bad), err.end
    raise err


codecs.register_error(DECODE_ERRORS, _escape_bytes)


class InputInfo(records.Record):
    format: str  #: "csv" or "jsonl"
    encoding: str
    delimiter: str | None
    notices: tuple[str, ...]
    clean: bool  #: every byte decodes in ``encoding`` (no per-row check needed)


#: Text that cannot be written as UTF-8: lone surrogates (from bytes that could not be
#: decoded, or a JSON ``\ud800`` escape).
_SURROGATE = re.compile("[\ud800-\udfff]")
_BYTE_ESCAPES = re.compile("[\udc00-\udcff]+")
_UTF8_BYTE_ESCAPES = re.compile("[\udc80-\udcff]+")
#: Codecs whose strict decoding never yields a lone surrogate (the others are checked row by
#: row even when the whole file decodes, e.g. ``unicode_escape``, ``utf-7``).
_NO_SURROGATES = re.compile(
    r"(utf-8(-sig)?|utf-16(-[lb]e)?|utf-32(-[lb]e)?|ascii|latin-1|iso8859-\d+|cp\d+|mac-.+"
    r"|koi8-.+|windows-\d+|gb.+|big5.*|euc.+|shift_jis.*|iso2022.+)\Z"
)


def _lookup(path: Path, encoding: str) -> str:
    """The codec's name; refuses unknown encodings and codecs that do not decode bytes to
    text (``rot13``, ``zlib``)."""
    try:
        info = codecs.lookup(encoding)
    except LookupError:
        raise InputFileError(f"{path}: unknown encoding {encoding!r}").with_german(
            f"{path}: unbekannte Zeichenkodierung {encoding!r}"
        ) from None
    if not getattr(info, "_is_text_encoding", True):
        raise InputFileError(f"{path}: {encoding!r} is not a text encoding (it does not decode "
                             "bytes to text)").with_german(
            f"{path}: {encoding!r} ist keine Zeichenkodierung (sie macht aus Bytes keinen Text)"
        )  # fmt: skip
    return info.name


def _display_encoding(encoding: str) -> str:
    name = encoding.lower()
    if name.startswith("utf-8") or name.startswith("utf8"):
        return "UTF-8"
    if name.startswith("utf"):
        return encoding.upper()
    return encoding


def detect_encoding(path: Path, encoding: str | None = None) -> tuple[str, bool, str | None]:
    """Decide how to decode the answers file: ``(encoding, clean, notice)``.

    The rule is in :mod:`cgtutor.grading` ("Encoding"). ``clean`` is True when the whole file
    decodes strictly and the codec cannot yield text that is not Unicode (rows need no
    per-row check). Raises :class:`InputFileError` when the file cannot be read, is not a
    regular file or is too large, or ``encoding`` is not a text encoding.

    Example
    -------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "a.csv"
    >>> _ = p.write_bytes("student;answer\\nM\\xfcller;0,5\\n".encode("cp1252"))
    >>> detect_encoding(p)[:2]
    ('cp1252', True)
    """
    with open_regular(path, max_bytes=MAX_INPUT_BYTES) as f:
        return _detect(f, Path(path), encoding)


def _detect(f: IO[bytes], path: Path, encoding: str | None) -> tuple[str, bool, str | None]:
    try:
        head = f.read(4)
        if encoding is not None:
            name = _lookup(path, encoding)
            clean = _decodes(f, encoding) and bool(_NO_SURROGATES.match(name))
            return encoding, clean, None
        if head.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
            return "utf-16", _decodes(f, "utf-16"), None
        if _decodes(f, "utf-8"):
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
        if real:
            return (
                "utf-8-sig",
                False,
                (
                    f"{path.name} is UTF-8 with some bytes that are not; those rows are "
                    "reported as malformed-row"
                ),
            )
        clean = _decodes(f, "cp1252")
    except OSError as e:
        raise InputFileError(f"{path}: cannot be read: {e.strerror or e}").with_german(
            f"{path}: lässt sich nicht lesen: {os_reason_de(e)}"
        ) from None
    return "cp1252", clean, f"{path.name} is not UTF-8; read as Windows-1252 (cp1252)"


def _decodes(f: IO[bytes], encoding: str) -> bool:
    f.seek(0)
    dec = codecs.getincrementaldecoder(encoding)("strict")
    try:
        while chunk := f.read(SCAN_CHUNK):
            dec.decode(chunk)
        dec.decode(b"", final=True)
    except (UnicodeDecodeError, LookupError, TypeError, ValueError):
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
    #: how a CSV report is written: "en" (``,``, decimal point) or "de" (``;``, decimal
    #: comma, a byte-order mark); :data:`cgtutor.grading.report.CSV_DIALECTS`
    csv_dialect: str = "en"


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


# -- where a CSV record ends ---------------------------------------------------------------
# The states of the csv module's reader (default dialect, strict=False) that matter for where
# a record ends: at a field's start, in an unquoted field, in a quoted field, just after a
# quote in a quoted field. A record goes on past a line end only in a quoted field.
_START, _FIELD, _QUOTED, _QUOTE = 0, 1, 2, 3
_QUOTED_RUN = re.compile(r'[^"]*(?:""[^"]*)*')
_UNQUOTED_RUNS: dict[str, re.Pattern[str]] = {}


def _csv_state(text: str, state: int, delim: str) -> int:
    """The csv reader's state after ``text`` (part of a line, or a whole line without its
    end) from ``state``; the regular expressions skip whole runs, so the work per character
    is done in C."""
    runs = _UNQUOTED_RUNS.get(delim)
    if runs is None:
        d = re.escape(delim)
        runs = _UNQUOTED_RUNS[delim] = re.compile(rf'(?:(?:[^"{d}][^{d}]*)?{d})*')
    i, n = 0, len(text)
    while i < n:
        if state == _QUOTED:
            i = _QUOTED_RUN.match(text, i).end()  # type: ignore[union-attr]
            if i >= n:
                return _QUOTED
            i += 1  # a quote: the end of the quoted field, or the first of a pair
            state = _QUOTE
        elif state == _QUOTE:
            c = text[i]
            i += 1
            state = _QUOTED if c == '"' else _START if c == delim else _FIELD
        elif state == _START:
            i = runs.match(text, i).end()  # type: ignore[union-attr]
            if i >= n:
                return _START
            if text[i] == '"':
                i += 1
                state = _QUOTED
            else:
                state = _FIELD
        else:
            j = text.find(delim, i)
            if j < 0:
                return _FIELD
            i, state = j + 1, _START
    return state


def _line_end(s: str) -> int:
    """Length of the line end of ``s`` (``\\r\\n``, ``\\n`` or ``\\r``; 0 for none)."""
    if s.endswith("\r\n"):
        return 2
    return 1 if s and s[-1] in "\r\n" else 0


#: A record: (first line number, student, exercise, answer, result or None = to be graded).
Record = tuple[int, str, str, str, "Result | None"]
_BLANK: Result = (Status.BLANK.value, "", "", "", "")
#: What the csv module is given to end a record that grew past MAX_RECORD (it is in a quoted
#: field then: the quote closes it, the newline ends the record).
_CUT = '"\n'


def _truncated(s: str) -> str:
    return f"{s[:KEEP_CHARS]} […truncated: {len(s):,} characters]"


def _cap(s: str) -> str:
    return s if len(s) <= MAX_FIELD else _truncated(s)


def _writable(s: str, utf8: bool) -> str:
    """``s`` with every lone surrogate made into text: bytes of a UTF-8 file that are not
    UTF-8 → U+FFFD (as a UTF-8 decoder replaces them), bytes of another encoding →
    ``\\xNN``, any other lone surrogate → ``\\uXXXX``."""
    if s.isascii() or not _SURROGATE.search(s):
        return s
    if utf8:
        s = _UTF8_BYTE_ESCAPES.sub(
            lambda m: m.group().encode("utf-8", "surrogateescape").decode("utf-8", "replace"), s
        )
    else:
        s = _BYTE_ESCAPES.sub(lambda m: "".join(f"\\x{ord(c) - 0xDC00:02x}" for c in m.group()), s)
    return _SURROGATE.sub(lambda m: f"\\u{ord(m.group()):04x}", s)


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not allowed")


def _de_int(n: int) -> str:
    """A whole number in German notation (digit groups from five digits on, DIN 5008)."""
    return f"{n:,}".replace(",", "\u00a0") if abs(n) >= 10_000 else str(n)


def _hint_de(hint: str) -> str:
    """The German twin of the encoding hint of the header errors (empty stays empty)."""
    if not hint:
        return ""
    enc = hint.split("as ", 1)[1].split(",", 1)[0]
    return (f"; die Datei lässt sich nicht als {enc} lesen, die angegebene Kodierung: Ist sie "
            "die richtige?")  # fmt: skip


def _column_index(header: list[str], names: Sequence[str], path: Path, hint: str) -> list[int]:
    norm = [h.strip().casefold() for h in header]
    out = []
    for name in names:
        want = name.strip().casefold()
        hits = [i for i, h in enumerate(norm) if h == want]
        if not hits:
            have = ", ".join(repr(h.strip()) for h in header) or "(nothing)"
            have_de = ", ".join(f"„{h.strip()}“" for h in header) or "(nichts)"
            raise InputFileError(
                f"{path}, line 1: the header has no column {name!r}; it has: {have} "
                f"(use --student-column/--exercise-column/--answer-column to name them){hint}"
            ).with_german(
                f"{path}, Zeile 1: Die Kopfzeile hat keine Spalte „{name}“; sie hat: {have_de} "
                "(mit --student-column/--exercise-column/--answer-column lassen sich die Spalten "
                f"benennen){_hint_de(hint)}"
            )
        if len(hits) > 1:
            raise InputFileError(f"{path}, line 1: the header has the column {name!r} twice"
                                 ).with_german(f"{path}, Zeile 1: Die Kopfzeile hat die Spalte "
                                               f"„{name}“ zweimal")  # fmt: skip
        out.append(hits[0])
    return out


class Reader:
    """The records of an answers file after its header (:attr:`records`, an iterator of
    :data:`Record`), and the count of physical lines (:attr:`line_count`).

    The file is opened once (:func:`cgtutor.fsutil.open_regular`: a regular file of at most
    :data:`MAX_INPUT_BYTES`), its encoding decided, then read line by line: a line longer
    than :data:`MAX_LINE` characters is skipped (``overlong``), a CSV record whose lines
    hold more than :data:`MAX_RECORD` characters is stopped and read to its end (one
    malformed-row), every byte that does not decode is kept (:data:`DECODE_ERRORS`) and its
    row reported.
    """

    def __init__(self, path: Path, opts: GradeOptions):
        self.path = path
        raw = open_regular(path, max_bytes=MAX_INPUT_BYTES)
        try:
            enc, clean, notice = _detect(raw, path, opts.encoding)
            raw.seek(0)
            self.size = os.fstat(raw.fileno()).st_size
        except BaseException:
            raw.close()
            raise
        self.encoding, self.clean = enc, clean
        self.given_encoding = opts.encoding is not None
        self.utf8 = _display_encoding(enc) == "UTF-8"
        self.notices = [notice] if notice else []
        self.f = io.TextIOWrapper(raw, encoding=enc, errors=DECODE_ERRORS, newline="")
        self.raw: IO[bytes] = raw
        self.overlong: dict[int, tuple[str, int]] = {}
        self.n = 0  #: physical lines read so far
        self.delimiter: str | None = None
        # The CSV record being read: [its first line (0: none)]; the line source counts its
        # characters and stops the record at MAX_RECORD (``cut``).
        self._rec = [0]
        self.cut = 0
        self._skipping = False
        try:
            self.lines = self._lines()
            first = next(self.lines, "")
            if not first:
                raise InputFileError(f"{path}: the file is empty; expected a header line"
                                     ).with_german(f"{path}: Die Datei ist leer; erwartet wird "
                                                   "eine Kopfzeile")  # fmt: skip
            self.format, self.delimiter = detect_format(path, first, opts.delimiter)
            if self.format == "jsonl":
                self.records: Iterator[Record] = self._jsonl(
                    itertools.chain([first], self.lines), opts.columns
                )
            else:
                if 1 in self.overlong:
                    total = self.overlong[1][1]
                    raise InputFileError(f"{path}, line 1: the header line is longer than "
                                         f"{MAX_LINE:,} characters ({total:,})").with_german(
                        f"{path}, Zeile 1: Die Kopfzeile ist länger als {_de_int(MAX_LINE)} "
                        f"Zeichen ({_de_int(total)})")  # fmt: skip
                assert self.delimiter is not None
                csv.field_size_limit(max(csv.field_size_limit(), CSV_FIELD_LIMIT))
                self._rec[0] = 1  # the header is a record too (its first line not counted)
                src = itertools.chain([first], self.lines)
                self.reader = csv.reader(src, delimiter=self.delimiter, strict=False)
                self.records = self._csv(opts.columns)
        except BaseException:
            self.f.close()
            raise

    @property
    def line_count(self) -> int:
        return self.n

    def bytes_done(self) -> int:
        try:
            return min(self.raw.tell(), self.size)
        except (OSError, ValueError):
            return 0

    def close(self) -> None:
        self.f.close()

    # -- lines -----------------------------------------------------------------------------
    def _lines(self) -> Iterator[str]:
        """Physical lines, each at most MAX_LINE characters (a longer one is replaced by a
        stand-in, see :meth:`_long`); counts them (``n``) and stops a CSV record growing past
        MAX_RECORD characters (``cut``)."""
        try:
            readline = self.f.readline
            size = MAX_LINE + 2  # a line of MAX_LINE characters and a CRLF
            rec = self._rec
            pending: list[str] = []  # a line read ahead (after a CR at the limit)
            n = chars = 0
            while True:
                line = pending.pop() if pending else readline(size)
                if not line:
                    return
                if len(line) > MAX_LINE:
                    line = self._long(line, n + 1, readline, size, pending)
                n += 1
                self.n = n
                first = rec[0]
                if first:
                    if n > first:
                        chars += len(line)
                        if chars > MAX_RECORD:
                            # Stop the record: read on to its end here, then end it for the
                            # csv module (which is in a quoted field: see _CUT).
                            rec[0] = 0
                            self.cut = first
                            n = self._skip_quoted(line, n, readline, size, pending)
                            yield _CUT
                            continue
                    else:
                        chars = len(line)
                yield line
        except OSError as e:
            raise InputFileError(f"{self.path}: cannot be read: {e.strerror or e}").with_german(
                f"{self.path}: lässt sich nicht lesen: {os_reason_de(e)}"
            ) from None
        except UnicodeError as e:  # a codec's own refusal, e.g. UTF-16 without a BOM
            hint = " (is the encoding given the right one?)" if self.given_encoding else ""
            # the decoder reads ahead: the bytes are in a line after the last one read
            where = "line 1" if self.n == 0 else f"after line {self.n:,}"
            where_de = "Zeile 1" if self.n == 0 else f"nach Zeile {_de_int(self.n)}"
            hint_de = " (ist die angegebene Kodierung die richtige?)" if hint else ""
            raise InputFileError(f"{self.path}, {where}: cannot be read as {self.encoding}: "
                                 f"{e}{hint}").with_german(
                f"{self.path}, {where_de}: lässt sich nicht als {self.encoding} lesen: "
                f"{e}{hint_de}") from None  # fmt: skip

    def _long(self, line: str, n: int, readline: Any, size: int, pending: list[str]) -> str:
        """``line`` (from ``readline(size)``) has more than MAX_LINE characters: the whole
        line if its text (without the line end) is within MAX_LINE, else the rest of the line
        is read and dropped, recorded in ``overlong`` (line number → first characters,
        length), and a stand-in returned that leaves a CSV reader in the same state (in a
        quoted field or not) as the line would have."""
        if len(line) - _line_end(line) <= MAX_LINE:
            return line  # MAX_LINE characters and a line end
        delim = self.delimiter if self._rec[0] or self._skipping else None
        quoted = bool(self._skipping or (self._rec[0] and n > self._rec[0]))
        state = _QUOTED if quoted else _START
        keep = line[:KEEP_CHARS]
        total = 0
        chunk = line
        while True:
            end = _line_end(chunk)
            total += len(chunk) - end
            if delim is not None:
                state = _csv_state(chunk[: len(chunk) - end], state, delim)
            if end and chunk[-1] == "\r" and len(chunk) == size:
                nxt = readline(size)  # a CRLF cut at the limit: "\n" is the rest of it
                if nxt and nxt != "\n":
                    pending.append(nxt)
                break
            if end or len(chunk) < size:
                break
            chunk = readline(size)
            if not chunk:
                break
        self.overlong[n] = (keep, total)
        if delim is None or quoted == (state == _QUOTED):
            return "\n"
        return '"\n'

    def _drop_overlong(self, start: int, end: int) -> tuple[int, tuple[str, int]] | None:
        """Remove the over-long lines of lines ``start``..``end``; returns the first."""
        found = None
        for n in sorted(k for k in self.overlong if start <= k <= end):
            got = self.overlong.pop(n)
            if found is None:
                found = (n, got)
        return found

    def _overlong_record(self, start: int, end: int) -> Record | None:
        found = self._drop_overlong(start, end)
        if found is None:
            return None
        n, (keep, total) = found
        return self._malformed(start, "", "", f"{keep} […truncated: {total:,} characters]",
                               f"malformed row: line {n} is longer than {MAX_LINE:,} "
                               f"characters ({total:,}); it was skipped")  # fmt: skip

    def _skip_quoted(self, line: str, n: int, readline: Any, size: int,
                     pending: list[str]) -> int:  # fmt: skip
        """Read the rest of a record stopped in a quoted field, from its line ``line`` (number
        ``n``) to the line where it ends (or the end of the file); returns that line's
        number (also in ``n``)."""
        assert self.delimiter is not None
        delim = self.delimiter
        state = _QUOTED
        self._skipping = True
        try:
            while True:
                if '"' in line:
                    state = _csv_state(line[: len(line) - _line_end(line)], state, delim)
                    if state != _QUOTED:
                        break
                line = pending.pop() if pending else readline(size)
                if not line:
                    break
                if len(line) > MAX_LINE:
                    line = self._long(line, n + 1, readline, size, pending)
                n += 1
        finally:
            self._skipping = False
            self.n = n
        return n

    # -- records ---------------------------------------------------------------------------
    def _malformed(self, line: int, student: str, exercise: str, answer: str,
                   msg: str) -> Record:  # fmt: skip
        res = (Status.MALFORMED.value, "", "", "", msg)
        u = self.utf8
        return (line, _writable(student, u), _writable(exercise, u), _writable(answer, u), res)

    def _check_fields(self, line: int, student: str, exercise: str, answer: str) -> Record:
        """The slow checks of one record (the reader calls this only when a quick test
        fails, or the file is not clean)."""
        if not self.clean:
            for name, v in (("student", student), ("exercise", exercise), ("answer", answer)):
                if not v.isascii():
                    m = _SURROGATE.search(v)
                    if m is not None:
                        msg = self._not_text(name, m.group())
                        return self._malformed(line, _cap(student), _cap(exercise),
                                               _cap(answer), msg)  # fmt: skip
        for name, v in (("student", student), ("exercise", exercise), ("answer", answer)):
            if len(v) > MAX_FIELD:
                s, e, a = (_truncated(x) if len(x) > MAX_FIELD else x
                           for x in (student, exercise, answer))  # fmt: skip
                return self._malformed(line, s, e, a,
                                       f"malformed row: the {name} is longer than "
                                       f"{MAX_FIELD:,} characters ({len(v):,}); the report "
                                       f"keeps the first {KEEP_CHARS:,}")  # fmt: skip
        if not student.strip():
            return self._malformed(line, student, exercise, answer, "malformed row: no student")
        if not exercise.strip():
            return self._malformed(line, student, exercise, answer, "malformed row: no exercise")
        return (line, student, exercise, answer, None)

    def _not_text(self, name: str, char: str, *, escape: bool = False) -> str:
        if 0xDC00 <= ord(char) <= 0xDCFF and not self.clean and not escape:
            return f"malformed row: not {_display_encoding(self.encoding)}"
        how = f"a \\u{ord(char):04x} escape" if escape else f"U+{ord(char):04X}"
        return (f"malformed row: the {name} holds a lone surrogate ({how}), which is not text "
                "and cannot be written as UTF-8")  # fmt: skip

    def _csv(self, columns: Sequence[str]) -> Iterator[Record]:
        reader, path, clean, enc = self.reader, self.path, self.clean, self.encoding
        rec = self._rec
        try:
            header = next(reader)
        except (csv.Error, StopIteration) as e:
            raise InputFileError(f"{path}, line 1: the header cannot be read: {e}").with_german(
                f"{path}, Zeile 1: Die Kopfzeile lässt sich nicht lesen: {e}"
            ) from None
        if self.cut:
            raise InputFileError(f"{path}, line 1: the header record is longer than "
                                 f"{MAX_RECORD:,} characters (an unclosed quote?)").with_german(
                f"{path}, Zeile 1: Der Kopfdatensatz ist länger als {_de_int(MAX_RECORD)} "
                "Zeichen (ein nicht geschlossenes Anführungszeichen?)")  # fmt: skip
        if not any(h.strip() for h in header):
            raise InputFileError(f"{path}, line 1: the header line is empty").with_german(
                f"{path}, Zeile 1: Die Kopfzeile ist leer"
            )
        hint = ""
        if not clean and self.given_encoding:
            hint = (f"; the file does not decode as {enc}, the encoding given: is it the right "
                    "one?")  # fmt: skip
        if not clean and any(_SURROGATE.search(h) for h in header):
            raise InputFileError(f"{path}, line 1: the header is not valid "
                                 f"{_display_encoding(enc)}{hint}").with_german(
                f"{path}, Zeile 1: Die Kopfzeile ist kein gültiges {_display_encoding(enc)}"
                f"{_hint_de(hint)}")  # fmt: skip
        si, ei, ai = _column_index(header, columns, path, hint)
        width = len(header)
        overlong = self.overlong
        delim = self.delimiter or ","
        limit = MAX_FIELD
        while True:
            start = self.n + 1
            rec[0] = start
            try:
                row = next(reader)
            except StopIteration:
                return
            except csv.Error as e:  # not expected (the records are capped before): one row
                end = self.n
                yield self._overlong_record(start, end) or self._malformed(
                    start, "", "", "", f"malformed row: {e}")  # fmt: skip
                continue
            if self.cut:
                self.cut = 0
                end = self.n
                self._drop_overlong(start, end)
                st = row[si] if si < len(row) else ""
                ex = row[ei] if ei < len(row) else ""
                an = row[ai] if ai < len(row) else ""
                yield self._malformed(
                    start, _cap(st), _cap(ex), f"{an[:KEEP_CHARS]} […truncated]",
                    f"malformed row: the record is longer than {MAX_RECORD:,} characters "
                    f"(lines {start:,} to {end:,}: a quoted field with newlines, or an "
                    "unclosed quote); it was skipped")  # fmt: skip
                continue
            if overlong:
                bad = self._overlong_record(start, self.n)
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
                    yield self._check_fields(start, st, ex, an)
                    continue
            if not "".join(row).strip():
                yield (start, "", "", "", _BLANK)
                continue
            st = row[si] if si < len(row) else ""
            ex = row[ei] if ei < len(row) else ""
            an = delim.join(row[ai:]) if ai < len(row) else ""
            checked = self._check_fields(start, st, ex, an)
            if checked[4] is not None:
                yield checked
                continue
            hint = " (an unquoted delimiter or decimal comma in a field?)" if len(row) > width \
                else ""  # fmt: skip
            msg = f"malformed row: {len(row)} fields, the header has {width}{hint}"
            yield self._malformed(start, st, ex, an, msg)

    def _jsonl(self, src: Iterable[str], columns: Sequence[str]) -> Iterator[Record]:
        skey, ekey, akey = columns
        clean = self.clean
        for line in src:
            n = self.n
            if self.overlong:
                bad = self._overlong_record(n, n)
                if bad is not None:
                    yield bad
                    continue
            text = line.rstrip("\r\n")
            if not text.strip():
                yield (n, "", "", "", _BLANK)
                continue
            if not clean:
                m = _SURROGATE.search(text)
                if m is not None:
                    yield self._malformed(n, "", "", _cap(text), self._not_text("line", m.group()))
                    continue
            try:
                obj = json.loads(text, parse_float=str, parse_int=str,
                                 parse_constant=_reject_constant)  # fmt: skip
            except (ValueError, RecursionError) as e:
                yield self._malformed(n, "", "", _cap(text), f"malformed row: not JSON ({e})")
                continue
            if not isinstance(obj, dict):
                yield self._malformed(n, "", "", _cap(text), "malformed row: not a JSON object")
                continue
            vals: list[str] = []
            bad_msg = None
            for key in (skey, ekey, akey):
                v = obj.get(key)
                if v is None:
                    bad_msg = f"malformed row: no {key!r} field"
                    break
                if not isinstance(v, str):
                    bad_msg = f"malformed row: the {key!r} field must be a string or a number"
                    break
                vals.append(v)
                m = None if v.isascii() else _SURROGATE.search(v)
                if m is not None:  # a \ud800 escape: valid JSON, not text
                    bad_msg = self._not_text(f"{key!r} field", m.group(), escape=True)
                    break
            if bad_msg:
                vals += [""] * (3 - len(vals))
                yield self._malformed(n, _cap(vals[0]), _cap(vals[1]), _cap(vals[2]) or _cap(text),
                                      bad_msg)  # fmt: skip
                continue
            yield self._check_fields(n, vals[0], vals[1], vals[2])


# -- the German of a malformed row's message (the report's feedback column) -----------------
_FIELD_DE = {
    "student": "Die Studierenden-ID",
    "exercise": "Die Aufgabe",
    "answer": "Die Antwort",
    "line": "Die Zeile",
}


def _n_de(text: str) -> str:
    """A number as the English message wrote it (``12,345``) in German (``12 345``)."""
    digits = text.replace(",", "")
    return f"{int(digits):,}".replace(",", "\u00a0") if int(digits) >= 10_000 else digits


_MALFORMED_DE: list[tuple[str, Callable[[re.Match[str]], str]]] = [
    (r"no student", lambda m: "keine Studierenden-ID"),
    (r"no exercise", lambda m: "keine Aufgabe"),
    (r"not (?P<e>[\w-]+)", lambda m: f"kein {m['e']}"),
    (r"not a JSON object", lambda m: "kein JSON-Objekt"),
    (r"not JSON \((?P<e>.*)\)", lambda m: f"kein JSON ({m['e']})"),
    (r"no '(?P<k>[^']*)' field", lambda m: f"kein Feld „{m['k']}“"),
    (
        r"the '(?P<k>[^']*)' field must be a string or a number",
        lambda m: f"Das Feld „{m['k']}“ muss eine Zeichenkette oder eine Zahl sein",
    ),
    (
        r"(?P<n>\d+) fields, the header has (?P<w>\d+)(?P<h> \(an unquoted delimiter or decimal "
        r"comma in a field\?\))?",
        lambda m: (
            f"{m['n']} Felder, die Kopfzeile hat {m['w']}"
            + (
                " (ein Trennzeichen oder Dezimalkomma ohne Anführungszeichen in einem Feld?)"
                if m["h"]
                else ""
            )
        ),
    ),
    (
        r"line (?P<n>[\d,]+) is longer than (?P<max>[\d,]+) characters \((?P<t>[\d,]+)\); it was "
        r"skipped",
        lambda m: (
            f"Zeile {_n_de(m['n'])} ist länger als {_n_de(m['max'])} Zeichen "
            f"({_n_de(m['t'])}); sie wurde übersprungen"
        ),
    ),
    (
        r"the (?P<f>student|exercise|answer) is longer than (?P<max>[\d,]+) characters "
        r"\((?P<t>[\d,]+)\); the report keeps the first (?P<k>[\d,]+)",
        lambda m: (
            f"{_FIELD_DE[m['f']]} ist länger als {_n_de(m['max'])} Zeichen ({_n_de(m['t'])});"
            f" der Bericht behält die ersten {_n_de(m['k'])}"
        ),
    ),
    (
        r"the record is longer than (?P<max>[\d,]+) characters \(lines (?P<a>[\d,]+) to "
        r"(?P<b>[\d,]+): a quoted field with newlines, or an unclosed quote\); it was skipped",
        lambda m: (
            f"Der Datensatz ist länger als {_n_de(m['max'])} Zeichen (Zeilen {_n_de(m['a'])} "
            f"bis {_n_de(m['b'])}: ein Feld in Anführungszeichen mit Zeilenumbrüchen oder ein "
            "nicht geschlossenes Anführungszeichen); er wurde übersprungen"
        ),
    ),
    (
        r"the (?P<f>student|exercise|answer|line) holds a lone surrogate \((?P<h>.*)\), which is "
        r"not text and cannot be written as UTF-8",
        lambda m: (
            f"{_FIELD_DE[m['f']]} enthält ein einzelnes Surrogat ({m['h']}), das kein Text "
            "ist und sich nicht als UTF-8 schreiben lässt"
        ),
    ),
]


def malformed_de(message: str) -> str:
    """The German of a ``malformed-row`` message (the report's feedback column in a German
    report), or the message itself when it has no German twin (a CSV parser's own text).

    >>> malformed_de("malformed row: no student")
    'fehlerhafte Zeile: keine Studierenden-ID'
    >>> malformed_de("malformed row: 4 fields, the header has 3")
    'fehlerhafte Zeile: 4 Felder, die Kopfzeile hat 3'
    """
    head = "malformed row: "
    if not message.startswith(head):
        return message
    rest = message[len(head) :]
    for pattern, german in _MALFORMED_DE:
        m = re.fullmatch(pattern, rest, flags=re.S)
        if m:
            return "fehlerhafte Zeile: " + german(m)
    return message
