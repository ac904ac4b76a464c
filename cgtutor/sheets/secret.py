"""The course secret: the key a sheet's per-student variants derive from.

A sheet made by ``cgtutor sheet`` derives its variants from a secret that lives only in the
instructor's files: ``variant seed = HMAC-SHA256(secret, [sheet seed, student, exercise id])``
(:func:`cgtutor.sheets.variants.variant_seed`). What students receive carries an opaque code
(:func:`cgtutor.sheets.variants.variant_code`), never a seed, so ``cgtutor solve`` cannot
rebuild a student's exercise without the secret (docs/sheets.md, "Secret sheets").

The secret is a file, :data:`SECRET_FILE` (``cgtutor-secret``), created on first use with mode
0600 next to the sheet, or found in the sheet's folder or a folder above it (a course folder
shared by several sheets), or given with ``--secret FILE``. It is never printed: its
:attr:`CourseSecret.id` (a one-way fingerprint) is what a sheet records (``secret_id``) and
what messages name. On POSIX systems a secret file must belong to the user and be readable by
no one else (like an SSH key): a file anyone could have planted or read is refused.

Nothing here imports click or rich; errors are :class:`SecretError` (a
:class:`~cgtutor.errors.CgtutorError`, one line at the command line).
"""

from __future__ import annotations

import os
from typing import Any

from cgtutor.errors import CgtutorError
from cgtutor.fsutil import os_reason_de
from cgtutor.records import replace
from cgtutor.sheets.sheet import Sheet

#: The file name of a course secret, looked for next to a sheet and in the folders above.
SECRET_FILE = "cgtutor-secret"
#: Random bytes in a new secret (256 bits).
SECRET_BYTES = 32
#: The fewest bytes a secret file may hold (128 bits).
MIN_SECRET_BYTES = 16
#: Hex digits of a secret's fingerprint (:attr:`CourseSecret.id`).
SECRET_ID_LENGTH = 16
#: The largest secret file read (bytes): a secret is a few lines.
MAX_SECRET_FILE = 4096

_HEADER = (
    "# cgtutor course secret. Keep this file private (mode 0600) and never hand it out:\n"
    "# with it and a sheet, anyone can rebuild every student's variant and its solution.\n"
    "# Keep a backup: without it, the sheets made with it cannot be regenerated.\n"
)


class SecretError(CgtutorError):
    """A course secret that is missing, unreadable, unsafe, or not the sheet's."""


class CourseSecret:
    """A course secret: HMAC-SHA256 derivations from a key that is never shown.

    ``repr`` and ``str`` show only the fingerprint :attr:`id` and the file; two secrets are
    equal when their keys are (compared in constant time).

    Example
    -------
    >>> s = CourseSecret(bytes(32))
    >>> s.id, s.derive("x", 1) == s.derive("x", 1), s.derive("x", 1) != s.derive("x", 2)
    ('f6b6bd2ea9d85adc', True, True)
    >>> repr(s)
    "CourseSecret(id='f6b6bd2ea9d85adc')"
    """

    __slots__ = ("_key", "path")

    def __init__(self, key: bytes, path: str | None = None) -> None:
        if len(key) < MIN_SECRET_BYTES:
            raise SecretError(
                f"a course secret needs at least {MIN_SECRET_BYTES} bytes"
            ).with_german(f"Ein Kursgeheimnis braucht mindestens {MIN_SECRET_BYTES} Bytes")
        self._key = bytes(key)
        self.path = path

    def _mac(self, *parts: object) -> bytes:
        import hashlib
        import hmac
        import json

        # JSON keeps the parts apart unambiguously (ids may contain any separator).
        msg = json.dumps([str(p) for p in parts], ensure_ascii=True).encode("ascii")
        return hmac.new(self._key, msg, hashlib.sha256).digest()

    def sign(self, *parts: object) -> str:
        """HMAC-SHA256(secret, parts) in hex: a tag only the secret's holder can make (the
        variants file's worked solutions, :mod:`cgtutor.sheets.store`)."""
        return self._mac("cgtutor-sign", *parts).hex()

    @property
    def id(self) -> str:
        """A fingerprint of the secret (one-way; what a sheet records as ``secret_id``)."""
        return self._mac("cgtutor-secret-id").hex()[:SECRET_ID_LENGTH]

    def derive(self, *parts: object) -> int:
        """A 63-bit number from HMAC-SHA256(secret, parts): the same on every machine."""
        return int.from_bytes(self._mac(*parts)[:8], "big") >> 1

    def __repr__(self) -> str:
        where = f", path={self.path!r}" if self.path else ""
        return f"CourseSecret(id={self.id!r}{where})"

    __str__ = __repr__

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, CourseSecret):
            return NotImplemented
        import hmac

        return hmac.compare_digest(self._key, other._key)

    def __hash__(self) -> int:
        return hash(self.id)

    def __reduce__(self) -> tuple[Any, ...]:  # grading workers get the sheet with its secret
        return (CourseSecret, (self._key, self.path))


class SecretSheet(Sheet):
    """A sheet together with its course secret (kept out of every file the sheet writes)."""

    secret: CourseSecret | None = None


def with_secret(sheet: Sheet, secret: CourseSecret | None) -> Sheet:
    """``sheet`` carrying ``secret`` (``sheet`` itself when ``secret`` is None)."""
    if secret is None:
        return sheet
    if isinstance(sheet, SecretSheet):
        return replace(sheet, secret=secret)
    return SecretSheet(
        title=sheet.title,
        lang=sheet.lang,
        exercises=sheet.exercises,
        path=sheet.path,
        seed=sheet.seed,
        meta=sheet.meta,
        secret=secret,
    )


def attached_secret(sheet: Sheet) -> CourseSecret | None:
    """The secret a sheet carries (:func:`with_secret`), else None."""
    return sheet.secret if isinstance(sheet, SecretSheet) else None


def new_secret() -> CourseSecret:
    """A fresh random secret (:data:`SECRET_BYTES` bytes from :mod:`secrets`)."""
    import secrets

    return CourseSecret(secrets.token_bytes(SECRET_BYTES))


def secret_text(secret: CourseSecret) -> str:
    """The text of a secret file (for :func:`create_secret_file`; never printed)."""
    return _HEADER + f'secret = "{secret._key.hex()}"\n'


def parse_secret(text: str, *, file: str | None = None) -> CourseSecret:
    """Read a secret file's text: ``secret = "HEX"`` (at least 32 hex digits).

    Messages never quote the file's content.
    """
    import tomllib

    where = file or "the secret"
    where_de = file or "Das Geheimnis"
    not_secret = SecretError(f'{where}: not a cgtutor secret file (expected secret = "…")')
    not_secret.with_german(f"{where_de}: keine Geheimnisdatei von cgtutor (erwartet: secret = „…“)")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        raise not_secret from None
    raw = data.get("secret")
    if not isinstance(raw, str):
        raise not_secret
    try:
        key = bytes.fromhex(raw)
    except ValueError:
        raise SecretError(f"{where}: the secret must be hexadecimal digits").with_german(
            f"{where_de}: Das Geheimnis muss aus Hexadezimalziffern bestehen"
        ) from None
    if len(key) < MIN_SECRET_BYTES:
        raise SecretError(
            f"{where}: the secret is shorter than {2 * MIN_SECRET_BYTES} digits"
        ).with_german(f"{where_de}: Das Geheimnis ist kürzer als {2 * MIN_SECRET_BYTES} Ziffern")
    return CourseSecret(key, file)


def _check_private(fd: int, name: str) -> None:
    """Refuse a secret file that is not a regular file, not the user's, or readable by others."""
    import stat

    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        raise SecretError(f"{name}: a course secret must be a regular file").with_german(
            f"{name}: Ein Kursgeheimnis muss eine gewöhnliche Datei sein"
        )
    if os.name != "posix":  # pragma: no cover - Windows has no such mode bits
        return
    if hasattr(os, "getuid") and st.st_uid != os.getuid():
        raise SecretError(
            f"{name}: the course secret belongs to another user; refusing it"
        ).with_german(f"{name}: Das Kursgeheimnis gehört einem anderen Benutzer; abgelehnt")
    if st.st_mode & 0o077:
        raise SecretError(
            f"{name}: the course secret is readable by others; make it private with "
            f"'chmod 600 {name}'"
        ).with_german(
            f"{name}: Das Kursgeheimnis ist für andere lesbar; machen Sie es mit "
            f"„chmod 600 {name}“ privat"
        )


def read_secret(path: str | os.PathLike[str]) -> CourseSecret:
    """Read the secret file ``path`` (private to the user: see the module docstring)."""
    name = os.fspath(path)
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(name, flags)
    except OSError as e:
        raise SecretError(f"{name}: the course secret cannot be read ({e.strerror})").with_german(
            f"{name}: Das Kursgeheimnis lässt sich nicht lesen ({os_reason_de(e)})"
        ) from None
    try:
        _check_private(fd, name)
        raw = os.read(fd, MAX_SECRET_FILE + 1)
    finally:
        os.close(fd)
    if len(raw) > MAX_SECRET_FILE:
        raise SecretError(f"{name}: not a cgtutor secret file (too long)").with_german(
            f"{name}: keine Geheimnisdatei von cgtutor (zu lang)"
        )
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise SecretError(f"{name}: not a cgtutor secret file (not UTF-8)").with_german(
            f"{name}: keine Geheimnisdatei von cgtutor (kein UTF-8)"
        ) from None
    return parse_secret(text, file=name)


def create_secret_file(
    path: str | os.PathLike[str], secret: CourseSecret | None = None
) -> CourseSecret:
    """Write ``secret`` (default: a new one) to a new file ``path`` with mode 0600, never
    overwriting a file.

    The file is created exclusively (``O_EXCL``, no symlink followed), written and synced;
    a file that appears meanwhile is not touched (:class:`SecretError`).
    """
    name = os.fspath(path)
    secret = secret or new_secret()
    flags = (os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
             | getattr(os, "O_BINARY", 0))  # fmt: skip
    try:
        fd = os.open(name, flags, 0o600)
    except FileExistsError:
        raise SecretError(f"{name} exists already; it was not replaced").with_german(
            f"{name} gibt es schon; die Datei wurde nicht ersetzt"
        ) from None
    except OSError as e:
        raise SecretError(
            f"{name}: the course secret cannot be created ({e.strerror})"
        ).with_german(
            f"{name}: Das Kursgeheimnis lässt sich nicht anlegen ({os_reason_de(e)})"
        ) from None
    try:
        if hasattr(os, "fchmod"):
            os.fchmod(fd, 0o600)  # whatever the umask: private
        os.write(fd, secret_text(secret).encode("ascii"))
        os.fsync(fd)
    except BaseException:
        os.close(fd)
        os.unlink(name)
        raise
    os.close(fd)
    return CourseSecret(secret._key, name)


def secret_file_for(sheet_path: str | os.PathLike[str]) -> str | None:
    """The nearest :data:`SECRET_FILE` in the sheet's folder or a folder above it, or None."""
    folder = os.path.dirname(os.path.abspath(os.fspath(sheet_path)))
    while True:
        candidate = os.path.join(folder, SECRET_FILE)
        if os.path.lexists(candidate):
            return candidate
        parent = os.path.dirname(folder)
        if parent == folder:
            return None
        folder = parent


#: Secrets read during this process, by (path, inode, size, mtime): a sheet's variants are
#: derived many times, the file is read once.
_READ: dict[tuple[Any, ...], CourseSecret] = {}


def find_secret(sheet_path: str | os.PathLike[str] | None) -> CourseSecret | None:
    """The secret found for the sheet at ``sheet_path`` (:func:`secret_file_for`), or None."""
    if sheet_path is None:
        return None
    found = secret_file_for(sheet_path)
    if found is None:
        return None
    try:
        st = os.stat(found)
        stamp: tuple[Any, ...] = (found, st.st_ino, st.st_size, st.st_mtime_ns)
    except OSError:
        stamp = (found,)
    hit = _READ.get(stamp)
    if hit is None:
        hit = read_secret(found)
        if len(_READ) > 64:
            _READ.clear()
        _READ[stamp] = hit
    return hit


def plan_secret(
    sheet_path: str | os.PathLike[str], explicit: str | os.PathLike[str] | None = None
) -> tuple[CourseSecret, bool]:
    """The secret for a new sheet at ``sheet_path``, and whether it is new (not yet on disk:
    write it with :func:`create_secret_file` (``secret.path``) once the sheet is written).

    ``explicit`` (``--secret FILE``) is read, or is where a new one goes when it does not
    exist; else the nearest ``cgtutor-secret`` in the sheet's folder or above is used; else a
    new one goes next to the sheet.
    """
    if explicit is not None:
        if os.path.lexists(explicit):
            return read_secret(explicit), False
        return CourseSecret(new_secret()._key, os.fspath(explicit)), True
    found = secret_file_for(sheet_path)
    if found is not None:
        return read_secret(found), False
    folder = os.path.dirname(os.path.abspath(os.fspath(sheet_path)))
    return CourseSecret(new_secret()._key, os.path.join(folder, SECRET_FILE)), True
