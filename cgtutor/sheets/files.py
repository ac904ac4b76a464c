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

    def __init__(self, path: str, detail: str):
        self.path = path
        self.detail = detail
        super().__init__(f"{path}: {detail}")


def _what_it_is(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a named pipe"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _size(n: int) -> str:
    return f"{n / 2**20:.0f} MiB" if n % 2**20 == 0 else f"{n:,} bytes"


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
        raise UnreadableFileError(name, f"cannot be read ({e.strerror or e})") from None
    try:
        if not stat.S_ISREG(st.st_mode):
            raise UnreadableFileError(
                name, f"cannot be read: it is {_what_it_is(st.st_mode)}, not a {what} file"
            )
        most = f"a {what} may be at most {_size(limit)} ({limit:,} bytes)"
        if st.st_size > limit:
            raise UnreadableFileError(name, f"is too large: {st.st_size:,} bytes; {most}")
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
            raise UnreadableFileError(name, f"is too large: it grew while it was read; {most}")
        return b"".join(chunks)
    except OSError as e:
        raise UnreadableFileError(name, f"cannot be read ({e.strerror or e})") from None
    finally:
        os.close(fd)
