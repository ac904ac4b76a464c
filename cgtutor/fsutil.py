"""File helpers: atomic writes (:class:`AtomicOutput`, :func:`atomic_write`) and safe names for
files derived from untrusted ids."""

from __future__ import annotations

import os
import re
import unicodedata
from pathlib import Path
from typing import TextIO

__all__ = ["MAX_STEM", "NEW_FILE_MODE", "AtomicOutput", "atomic_write", "inside", "safe_stem"]

#: The longest file-name stem derived from an id.
MAX_STEM = 80
#: The mode new files are created with, before the umask: that of a plain ``open()``, so an
#: atomically written file gets the permissions a plain write would give it (0644 under
#: umask 022).
NEW_FILE_MODE = 0o666


class AtomicOutput:
    """A text file that appears at ``path`` only when complete (context manager).

    On Linux the data goes to an unnamed ``O_TMPFILE`` in the same folder (nothing is left
    behind even after SIGKILL); elsewhere to a hidden ``.NAME.*.tmp`` file that is removed on
    any exception. Either is created with :data:`NEW_FILE_MODE` less the umask, as ``open()``
    creates a file. :meth:`commit` fsyncs and ``os.replace``-s it into place; leaving the block
    without :meth:`commit` (an error, Ctrl-C) discards it and the old file stays intact.
    ``file`` is the text file (UTF-8, no newline translation); bytes go to ``file.buffer``.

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
                fd = os.open(self.dir, tmpfile | os.O_WRONLY, NEW_FILE_MODE)
            except OSError:
                fd = -1
        if fd < 0:
            fd, self._name = self._create_named()
        self.file: TextIO = open(fd, "w", encoding="utf-8", newline="")  # noqa: SIM115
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

    def _create_named(self) -> tuple[int, str]:
        """A new hidden ``.NAME.*.tmp`` next to the target (``O_EXCL``, like ``mkstemp`` but
        with the permissions of ``open()``)."""
        flags = (os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
                 | getattr(os, "O_BINARY", 0))  # fmt: skip
        for _ in range(100):
            name = str(self.dir / f".{self.path.name}.{os.urandom(6).hex()}.tmp")
            try:
                return os.open(name, flags, NEW_FILE_MODE), name
            except FileExistsError:
                continue
        raise FileExistsError(f"cannot create a temporary file next to {self.path}")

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


def atomic_write(path: Path | str, data: str | bytes, *, encoding: str = "utf-8") -> None:
    """Write ``data`` to ``path`` atomically through :class:`AtomicOutput` (the folder is
    created first). A crash or Ctrl-C leaves either the old file or the new one."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode(encoding) if isinstance(data, str) else data
    with AtomicOutput(p) as out:
        out.file.buffer.write(raw)
        out.commit()


def safe_stem(ident: str) -> str:
    """A file-name stem from an untrusted id: letters, digits, ``-``, ``_`` and ``.`` only,
    no leading dot, never empty, never ``.``/``..``; distinct ids that collide after cleaning
    keep distinct names through a short hash suffix."""
    import hashlib

    norm = unicodedata.normalize("NFKC", ident)
    clean = re.sub(r"[^A-Za-z0-9_.-]+", "_", norm).strip("._")[:MAX_STEM] or "id"
    if clean != ident:
        clean += "-" + hashlib.sha256(ident.encode("utf-8", "surrogatepass")).hexdigest()[:8]
    return clean


def inside(folder: Path, name: str) -> Path:
    """``folder / name``, refusing anything that would resolve outside ``folder``."""
    base = folder.resolve()
    target = (base / name).resolve()
    if target.parent != base:
        raise ValueError(f"refusing to write outside {folder}: {name!r}")
    return target
