"""Reading the input files a person names (sheets, rosters): regular files of bounded size.

:func:`read_limited` refuses what is not a regular file (a folder, a named pipe, a device such
as ``/dev/zero``) and a file over the limit before a byte is read — the check is made on the
opened file (``fstat``), so the file cannot be swapped in between, and opening a named pipe
does not block — and then reads at most ``limit + 1`` bytes, so a file that grows while it is
read is refused too. The limits are stated in docs/security.md.
"""

from __future__ import annotations

import os
import stat

from cgtutor.errors import InputFileError
from cgtutor.fsutil import open_input, ready

#: The largest sheet read (bytes). A per-student sheet for the largest roster (10,000 ASCII
#: ids of 200 characters) is about 2 MiB; tomllib reads 4 MiB in 0.5 s (a list of ids) to
#: about 4 s (the slowest TOML: inline tables).
MAX_SHEET_BYTES = 4 * 1024 * 1024
#: The largest roster read (bytes): 10,000 students with a few columns each.
MAX_ROSTER_BYTES = 4 * 1024 * 1024


class UnreadableFileError(InputFileError):
    """A file that cannot be read as asked; ``detail`` is the reason without the file name
    (callers that name the file their own way use it)."""

    def __init__(self, path: str, detail: str, detail_de: str | None = None):
        self.path = path
        self.detail = detail
        self.detail_de = detail_de
        super().__init__(f"{path}: {detail}")
        if detail_de is not None:
            self.message_de = f"{path}: {detail_de}"


#: The files' names in German messages ("sheet" → "Blatt").
WHAT_DE = {"sheet": "Blatt", "roster": "Teilnehmerliste", "answers": "Antwortdatei"}


def _what_de(what: str) -> str:
    return WHAT_DE.get(what, what)


def _os_reason_de(e: OSError) -> str:
    from cgtutor.fsutil import os_reason_de

    return os_reason_de(e)


def _what_it_is(mode: int, lang: str = "en") -> str:
    de = lang == "de"
    if stat.S_ISDIR(mode):
        return "ein Ordner" if de else "a folder"
    if stat.S_ISFIFO(mode):
        return "eine benannte Pipe" if de else "a named pipe"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "ein Gerät" if de else "a device"
    if stat.S_ISSOCK(mode):
        return "ein Socket" if de else "a socket"
    return "keine gewöhnliche Datei" if de else "not a regular file"


def _size(n: int, lang: str = "en") -> str:
    if n % 2**20 == 0:
        return f"{n / 2**20:.0f} MiB"
    return f"{_de_int(n)} Byte" if lang == "de" else f"{n:,} bytes"


def _de_int(n: int) -> str:
    """A whole number in German notation (digit groups from five digits on, DIN 5008)."""
    return f"{n:,}".replace(",", "\u00a0") if abs(n) >= 10_000 else str(n)


def read_limited(path: str | os.PathLike[str], limit: int, what: str) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them.

    ``what`` names the file in messages ("sheet", "roster"). Raises
    :class:`UnreadableFileError` (an :class:`~cgtutor.errors.InputFileError`) for a file that
    is missing or unreadable, not a regular file, or larger than ``limit``; nothing is read
    from a file that is refused.
    """
    name = os.fspath(path)
    try:
        fd, st = open_input(name)
    except OSError as e:
        raise UnreadableFileError(
            name,
            f"cannot be read ({e.strerror or e})",
            f"lässt sich nicht lesen ({_os_reason_de(e)})",
        ) from None
    try:
        if not stat.S_ISREG(st.st_mode):
            raise UnreadableFileError(
                name,
                f"cannot be read: it is {_what_it_is(st.st_mode)}, not a {what} file",
                f"lässt sich nicht lesen: {_what_it_is(st.st_mode, 'de')}, keine Datei "
                f"({_what_de(what)})",
            )
        most = f"a {what} may be at most {_size(limit)} ({limit:,} bytes)"
        most_de = (f"höchstens {_size(limit, 'de')} ({_de_int(limit)} Byte) sind erlaubt "
                   f"({_what_de(what)})")  # fmt: skip
        if st.st_size > limit:
            raise UnreadableFileError(
                name,
                f"is too large: {st.st_size:,} bytes; {most}",
                f"ist zu groß: {_de_int(st.st_size)} Byte; {most_de}",
            )
        ready(fd)
        chunks: list[bytes] = []
        left = limit + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
        if left <= 0:  # it grew while it was read
            raise UnreadableFileError(
                name,
                f"is too large: it grew while it was read; {most}",
                f"ist zu groß: Sie wuchs beim Lesen; {most_de}",
            )
        return b"".join(chunks)
    except OSError as e:
        raise UnreadableFileError(
            name,
            f"cannot be read ({e.strerror or e})",
            f"lässt sich nicht lesen ({_os_reason_de(e)})",
        ) from None
    finally:
        os.close(fd)


#: Windows-1252, as the encoding of a file that is not UTF-8 (what Excel writes as "CSV").
CP1252 = "cp1252"


def line_of(raw: bytes, offset: int) -> tuple[int, int]:
    """The line (from 1) and the byte in it (from 1) of ``offset`` in ``raw``."""
    start = raw.rfind(b"\n", 0, offset) + 1
    return raw.count(b"\n", 0, offset) + 1, offset - start + 1


def decode_text(raw: bytes, name: str, what: str) -> tuple[str, str | None]:
    """The text of a small input file (a roster) and a note, by the rule the answers files
    follow (:mod:`cgtutor.grading`, "Encoding"): UTF-16 with a byte-order mark, UTF-8 with or
    without one, else Windows-1252 when no line is valid non-ASCII UTF-8 (the note says so).
    Raises :class:`UnreadableFileError` naming the line and byte that do not decode.

    Example
    -------
    >>> decode_text("student\\nM\\xfcller\\n".encode("cp1252"), "r.csv", "roster")
    ('student\\nMüller\\n', 'r.csv is not UTF-8; read as Windows-1252 (cp1252)')
    """
    import codecs

    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        try:
            return raw.decode("utf-16"), None
        except UnicodeDecodeError as e:
            raise UnreadableFileError(
                name,
                f"is not valid UTF-16 (byte {e.start + 1} of the file); save the {what} as CSV "
                "UTF-8",
                f"ist kein gültiges UTF-16 (Byte {e.start + 1} der Datei); speichern Sie die "
                "Datei als CSV UTF-8",
            ) from None
    try:
        return raw.decode("utf-8-sig"), None
    except UnicodeDecodeError as e:
        first_bad = e.start
    utf8_line = None
    for n, line in enumerate(raw.split(b"\n"), 1):
        if not line.isascii():
            try:
                line.decode("utf-8")
            except UnicodeDecodeError:
                continue
            utf8_line = n
            break
    if utf8_line is not None:
        ln, col = line_of(raw, first_bad)
        raise UnreadableFileError(name, f"line {ln}: byte {col} is not UTF-8, though line "
                                  f"{utf8_line} is; save the {what} as CSV UTF-8",
                                  f"Zeile {ln}: Byte {col} ist kein UTF-8, Zeile {utf8_line} "
                                  "aber schon; speichern Sie die Datei als CSV UTF-8")  # fmt: skip
    try:
        text = raw.decode(CP1252)
    except UnicodeDecodeError as e:
        ln, col = line_of(raw, e.start)
        raise UnreadableFileError(
            name,
            f"line {ln}: byte {col} (0x{raw[e.start]:02x}) is neither UTF-8 nor Windows-1252; "
            f"save the {what} as CSV UTF-8",
            f"Zeile {ln}: Byte {col} (0x{raw[e.start]:02x}) ist weder UTF-8 noch Windows-1252; "
            "speichern Sie die Datei als CSV UTF-8",
        ) from None
    return text, f"{os.path.basename(name)} is not UTF-8; read as Windows-1252 (cp1252)"
