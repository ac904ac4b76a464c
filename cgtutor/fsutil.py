"""File helpers: atomic writes and safe names for files derived from untrusted ids."""

from __future__ import annotations

import os
import re
import tempfile
import unicodedata
from pathlib import Path

#: The longest file-name stem derived from an id.
MAX_STEM = 80


def atomic_write(path: Path | str, data: str | bytes, *, encoding: str = "utf-8") -> None:
    """Write ``data`` to ``path`` atomically: a temporary file in the same folder, fsync,
    then ``os.replace``. A crash or Ctrl-C leaves either the old file or the new one."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode(encoding) if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        # mkstemp makes the file private (0600); give it the permissions of a normal file.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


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
