"""The variants file: the parameters of a roster's variants, as ``cgtutor sheet`` drew them,
for the commands that derive them again (``export``, ``grade``).

Drawing a variant (``generate(kind, seed)``: scenes drawn until one separates every named
mistake) is most of what an export of a course costs, and every export and every grading
run of a per-student sheet draws each student's variants again. ``cgtutor sheet --roster``
therefore writes, beside the sheet, ``.NAME.variants.jsonl`` (``NAME`` the sheet file's stem):
one line per variant it drew, its code ``kind@seed`` and its parameters. ``export`` and
``grade`` read it, and take a variant's parameters from it instead of drawing it again.

It is a cache, never a second truth:

- **The same code.** The first line records a fingerprint of the code that drew the variants
  (:func:`code_fingerprint`: SHA-256 of every file of the installed package, the Python and
  numpy versions, the machine's architecture). A file written by other code is not read at
  all: another version of a generator may draw another variant from the same seed, and the
  commands draw again.
- **The same variant.** A line names the variant by kind and seed, which is all
  ``generate`` depends on; the seed is the one the sheet's rule derives (its seed, the
  student, the exercise, the course secret, the redraw), so a line can only serve the variant
  it was drawn for, whatever sheet it sits beside.
- **Read as data.** Lines are parsed as JSON (never evaluated), and the parameters are
  validated by their kind as a sheet's are; a line that does not read, does not validate,
  or is not what validating it gives (as every drawn variant is) is not used, and the
  variant is drawn. A missing, unreadable or foreign file costs nothing but the time.
- **Written only where a file was.** ``sheet`` writes it to a temporary file and renames it
  into place only where nothing is, or a regular file; a symlink, device node or pipe at that
  path is left alone (and no file is written). It is not one of the sheet's outputs: failing
  to write it fails nothing.

**Worked solutions and mistakes, signed.** A sheet with a course secret also records each
variant's worked solution in every language ``sheet`` wrote the solutions in, and its key and
named mistakes (one line each, ``{"signed": "kind@seed/de", "tag": …, "value": …}``,
``…/mistakes``, after the variants' lines and :data:`SIGNED_SECTION`), for the exports that
show them (``--solutions``, Moodle, GIFT: the lighting kinds' exact solutions cost more
than drawing the variant, and computing the mistakes is a large part of an LMS question).
Neither can be checked by validating it, and a solution's LaTeX goes into the exports as it
is; so each line carries an HMAC-SHA256 tag made with the course secret
(:meth:`~cgtutor.sheets.secret.CourseSecret.sign`) over the fingerprint, the line's name, the
variant's parameters and the value. A line whose tag is not right (edited by hand, or
written with another secret) is not used, and the value is worked out again; without a
secret nothing is signed. Signed lines stop at :data:`MAX_SIGNED` bytes, so that the file of
the largest roster stays below :data:`MAX_FILE`.

Only commands that derive many variants read it (:func:`reading`): a single ``check`` draws
its one variant faster than it would read the fingerprint.
"""

from __future__ import annotations

import functools
import json
import os
import re
import stat
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any

#: The first line's format tag.
FORMAT = "cgtutor-variants/1"
#: The longest line read (a variant's parameters are a few hundred bytes).
MAX_LINE = 1 << 20
#: The largest file read (10,000 students × 10 exercises is about 23 MB of parameters; a
#: larger file is not read, and its variants are drawn).
MAX_FILE = 1 << 28
#: At most this many bytes of signed lines are written (about 4.4 KB a variant with one
#: language): past it a variant's line holds its parameters only, and its solutions and
#: mistakes are worked out when shown, so that the file of the largest roster stays readable.
MAX_SIGNED = 3 * MAX_FILE // 4
#: A variant's line: its code, then its parameters (as :class:`StoreWriter` writes it); a
#: signed line: the variant's code and what it holds (a language, ``mistakes``), its tag,
#: the value.
_LINE = re.compile(
    rb'\{"(?:variant|signed)": "([a-z][a-z0-9-]*@[0-9]+(?:/[a-z]{2,8})?)", "(?:params|tag)": '
)
#: What a signed line's tag is made for (:func:`_tag`).
_SIGNED_TAG = "cgtutor-variants-signed"
#: The line after the variants' lines and before the signed ones: a command that reads
#: parameters only (``grade``, most exports) stops there, the signed lines are indexed when
#: one is first asked for.
SIGNED_SECTION = b'{"section": "signed"}\n'


def store_path(sheet_path: str | os.PathLike[str]) -> str:
    """Where the variants file of the sheet at ``sheet_path`` lives: beside it,
    ``.NAME.variants.jsonl``."""
    folder, name = os.path.split(os.fspath(sheet_path))
    stem = name.rsplit(".", 1)[0] if "." in name else name
    return os.path.join(folder, f".{stem}.variants.jsonl")


@functools.lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """SHA-256 of every file of the cgtutor package (its path and bytes, in order), the
    Python version, numpy's version and the machine's architecture: what the drawing of a
    variant depends on besides its kind and seed."""
    import hashlib
    import platform
    import sys

    import numpy

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    h = hashlib.sha256()
    h.update(f"{sys.version_info[:3]}|{numpy.__version__}|{platform.machine()}".encode())
    found = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        found += [os.path.join(folder, f) for f in files if not f.endswith((".pyc", ".pyo"))]
    for path in sorted(found):
        h.update(b"\0" + os.path.relpath(path, root).encode("utf-8", "surrogateescape") + b"\0")
        with open(path, "rb") as f:
            h.update(f.read())
    return h.hexdigest()


def _read_at(fd: int, n: int, offset: int) -> bytes:
    """``n`` bytes at ``offset``: ``os.pread`` where there is one (no shared file offset),
    else a seek and a read (each process opens the file itself)."""
    pread = getattr(os, "pread", None)
    if pread is not None:
        return bytes(pread(fd, n, offset))
    os.lseek(fd, offset, os.SEEK_SET)
    return os.read(fd, n)


def _index(f: Any) -> tuple[dict[str, tuple[int, int]], int | None] | None:
    """Where each variant's line of the open variants file ``f`` is (offset, length), and
    where its signed lines start (:data:`SIGNED_SECTION`; None: there are none), or None
    when its first line is not this code's."""
    head = f.readline(MAX_LINE)
    try:
        meta = json.loads(head)
    except ValueError:
        return None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        return None
    if meta.get("code") != code_fingerprint():
        return None
    index: dict[str, tuple[int, int]] = {}
    return index, _scan(f, len(head), index, stop=SIGNED_SECTION)


def _scan(f: Any, at: int, index: dict[str, tuple[int, int]], stop: bytes | None) -> int | None:
    """Index the lines of ``f`` from offset ``at`` (where ``f`` stands) into ``index``, up to
    the line ``stop``: the offset after it, or None when the file ends first."""
    while line := f.readline(MAX_LINE + 1):
        start, at = at, at + len(line)
        if line == stop:
            return at
        if not line.endswith(b"\n"):  # longer than MAX_LINE, or the last line cut off:
            while more := f.readline(MAX_LINE + 1):  # skipped whole
                at += len(more)
                if more.endswith(b"\n"):
                    break
            continue
        m = _LINE.match(line)
        if m is not None and line.endswith(b"}\n"):
            index[m.group(1).decode("ascii")] = (start, len(line))
    return None


class VariantStore:
    """The variants file of one sheet, indexed: :meth:`params` of a variant's code, and
    :meth:`signed` (its signed lines indexed when one is first asked for). The file is read
    where it is asked (:func:`_read_at`: forked workers share no file offset)."""

    def __init__(
        self, path: str, index: dict[str, tuple[int, int]], signed_at: int | None = None
    ) -> None:
        self.path = path
        self.index = index
        self.signed_at = signed_at
        self._signed: dict[str, tuple[int, int]] | None = None
        self._fd: int | None = None
        self._pid = -1

    @classmethod
    def open(cls, sheet_path: str | os.PathLike[str]) -> VariantStore | None:
        """The variants file beside ``sheet_path``, or None when there is none that this
        code wrote (absent, not a regular file, unreadable, too large, another
        fingerprint)."""
        path = store_path(sheet_path)
        try:
            fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        except OSError:
            return None
        found = None
        try:
            st = os.fstat(fd)
            if stat.S_ISREG(st.st_mode) and st.st_size <= MAX_FILE:  # not a pipe, a device
                with os.fdopen(os.dup(fd), "rb") as f:
                    found = _index(f)
        except OSError:
            os.close(fd)
            return None
        if found is None:
            os.close(fd)
            return None
        out = cls(path, *found)
        out._fd, out._pid = fd, os.getpid()  # read where it was indexed (not a newer file)
        return out

    def _file(self) -> int:
        if self._fd is None or self._pid != os.getpid():
            self._fd = os.open(self.path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
            self._pid = os.getpid()
        return self._fd

    def _signed_index(self) -> dict[str, tuple[int, int]]:
        """Where each signed line is (indexed when first asked for)."""
        if self._signed is None:
            self._signed = {}
            if self.signed_at is not None:
                try:
                    with os.fdopen(os.dup(self._file()), "rb") as f:
                        f.seek(self.signed_at)
                        _scan(f, self.signed_at, self._signed, stop=None)
                except OSError:
                    pass
        return self._signed

    def _item(self, key: str, field: str) -> dict[str, Any] | None:
        """The line of ``key`` (a variant's code, or ``code/what`` for a signed line) parsed,
        when it names ``key`` in ``field``; else None."""
        got = self._line(key, field)
        return got[1] if got is not None else None

    def _line(self, key: str, field: str) -> tuple[str, dict[str, Any]] | None:
        """:meth:`_item`, with the line's text."""
        index = self.index if field == "variant" else self._signed_index()
        where = index.get(key)
        if where is None:
            return None
        try:
            line = _read_at(self._file(), where[1], where[0]).decode("utf-8")
            item = json.loads(line)
        except (OSError, ValueError):
            return None
        if not isinstance(item, dict) or item.get(field) != key:
            return None
        return line, item

    def params(self, variant: str) -> dict[str, Any] | None:
        """The parameters recorded for ``variant`` (``kind@seed``), unvalidated, or None."""
        item = self._item(variant, "variant")
        params = item.get("params") if item is not None else None
        return params if isinstance(params, dict) else None

    def signed(self, name: str, params: Mapping[str, Any], secret: Any) -> Any:
        """The value of the signed line ``name`` (``kind@seed/de``, ``kind@seed/mistakes``),
        when its tag is the one ``secret`` makes for it and the variant's ``params``; else
        None."""
        got = self._line(name, "signed")
        if got is None:
            return None
        line, item = got
        tag, value = item.get("tag"), item.get("value")
        if not isinstance(tag, str) or value is None:
            return None
        # the tag is checked on the value's text as the line holds it (not written again): a
        # right tag means it is a text the writer signed, one JSON value, so the line's value
        # is that text's (tests/test_variant_store.py: a second value behind it is refused);
        # a line laid out otherwise is checked on its value's JSON text (_text)
        head = f'{{"signed": "{name}", "tag": "{tag}", "value": '
        if line.startswith(head) and line.endswith("}\n"):
            value_text = line[len(head) : -2]
        else:
            value_text = _text(value)
        import hmac

        want = _tag(secret, name, _text(params), value_text)
        return value if hmac.compare_digest(tag, want) else None

    def __getstate__(self) -> dict[str, Any]:  # to a spawned worker: the index, no descriptor
        return {"path": self.path, "index": self.index, "signed_at": self.signed_at}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(state["path"], state["index"], state["signed_at"])  # type: ignore[misc]


#: The store the batch commands read (:func:`reading`), by the sheet's path.
_ACTIVE: dict[str, VariantStore | None] | None = None


@contextmanager
def reading() -> Iterator[None]:
    """Within the block, variants derived from a sheet with a file path take their
    parameters from its variants file where it has them (:func:`lookup`)."""
    global _ACTIVE
    before, _ACTIVE = _ACTIVE, {}
    try:
        yield
    finally:
        _ACTIVE = before


def active() -> bool:
    """True within :func:`reading` (a worker started there is told so)."""
    return _ACTIVE is not None


def enable() -> None:
    """Read variants files in this process from now on (a worker of a reading command)."""
    global _ACTIVE
    if _ACTIVE is None:
        _ACTIVE = {}


def _store(sheet_path: str | None) -> VariantStore | None:
    if _ACTIVE is None or sheet_path is None:
        return None
    if sheet_path not in _ACTIVE:
        _ACTIVE[sheet_path] = VariantStore.open(sheet_path)
    return _ACTIVE[sheet_path]


def lookup(sheet_path: str | None, kind: str, seed: int) -> dict[str, Any] | None:
    """The recorded parameters of ``kind@seed`` beside the sheet at ``sheet_path``, within
    :func:`reading` (else None, at once)."""
    store = _store(sheet_path)
    return store.params(f"{kind}@{seed}") if store is not None else None


def lookup_signed(
    sheet_path: str | None, secret: Any, variant: str, what: str, params: Mapping[str, Any]
) -> Any:
    """What the variant ``variant`` (``kind@seed``, whose parameters are ``params``) has
    recorded as ``what`` (a language's worked solution, ``mistakes``) beside the sheet at
    ``sheet_path``, signed with ``secret`` (:meth:`VariantStore.signed`), within
    :func:`reading`; else None."""
    if secret is None:
        return None
    store = _store(sheet_path)
    return store.signed(f"{variant}/{what}", params, secret) if store is not None else None


def _tag(secret: Any, name: str, params_text: str, value_text: str) -> str:
    """The tag of a signed line: over the code's fingerprint, the line's name
    (``kind@seed/what``), and the JSON texts (:func:`_text`) of the variant's parameters and
    the value."""
    return str(secret.sign(_SIGNED_TAG, code_fingerprint(), name, params_text, value_text))


def _text(data: Any) -> str:
    """The JSON text the variants file writes of ``data`` (and signs)."""
    return json.dumps(data, ensure_ascii=False, sort_keys=True)


class StoreWriter:
    """Writes the variants file of the sheet at ``sheet_path`` (a context manager): :meth:`add`
    each variant drawn, then :meth:`commit` once the sheet is written; leaving the block
    without it (an error, Ctrl-C) discards what was added (:meth:`discard`). The
    lines wait in unnamed temporary files (memory stays bounded; the signed ones in a file of
    their own); at :meth:`commit` they are copied to a temporary file beside the sheet, the
    signed lines after :data:`SIGNED_SECTION`, which is renamed into place. Every
    failure to write is swallowed: the file is a cache. ``secret``: the sheet's course secret,
    which signs the values :meth:`add` is given (without one none is written)."""

    def __init__(self, sheet_path: str | os.PathLike[str], secret: Any = None) -> None:
        self.target = store_path(sheet_path)
        self.secret = secret
        self.signed_bytes = 0
        self._buf: Any = None
        self._signed: Any = None
        self._lines = 0
        import tempfile

        try:
            self._buf = tempfile.TemporaryFile("w+", encoding="utf-8", newline="\n")
            self._buf.write(json.dumps({"format": FORMAT, "code": code_fingerprint()}) + "\n")
            if secret is not None:
                self._signed = tempfile.TemporaryFile("w+", encoding="utf-8", newline="\n")
        except OSError:
            self.discard()

    def __enter__(self) -> StoreWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.discard()

    def add(
        self,
        variant: str,
        params: Mapping[str, Any],
        signed: Mapping[str, Any] | None = None,
    ) -> None:
        """Record the parameters of ``variant`` (``kind@seed``), and with a secret the values
        ``signed`` (what → JSON data: a language → its worked solution's fields,
        ``mistakes`` → the key and the named mistakes')."""
        if self._buf is None:
            return
        try:
            text = _text(params)
            self._buf.write(f'{{"variant": {json.dumps(variant)}, "params": {text}}}\n')
            self._lines += 1
            if self._signed is None or not signed or self.signed_bytes >= MAX_SIGNED:
                return
            for what, value in signed.items():
                name = f"{variant}/{what}"
                body = _text(value)
                tag = _tag(self.secret, name, text, body)  # the texts written, signed
                line = f'{{"signed": "{name}", "tag": "{tag}", "value": {body}}}\n'
                size = len(line.encode("utf-8"))
                if size > MAX_LINE or self.signed_bytes + size > MAX_SIGNED:
                    continue  # not read (a line too long), or the budget is spent
                self.signed_bytes += size
                self._signed.write(line)
        except (OSError, TypeError, ValueError):
            self.discard()

    def commit(self) -> None:
        """Rename the file into place where nothing is, or a regular file; else (and when no
        variant was added) write nothing."""
        buf, self._buf = self._buf, None
        signed, self._signed = self._signed, None
        if buf is None:
            return
        tmp = None
        try:
            if not self._lines:
                return
            try:
                mode: int | None = os.lstat(self.target).st_mode
            except FileNotFoundError:
                mode = None
            if mode is not None and not stat.S_ISREG(mode):
                return  # a symlink, a device node, a pipe, a folder: left alone
            import tempfile

            fd, tmp = tempfile.mkstemp(prefix=".cgtutor-variants-", suffix=".tmp",
                                       dir=os.path.dirname(self.target) or ".")  # fmt: skip
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as out:
                buf.seek(0)
                while chunk := buf.read(1 << 20):
                    out.write(chunk)
                if signed is not None and self.signed_bytes:
                    out.write(SIGNED_SECTION.decode("ascii"))
                    signed.seek(0)
                    while chunk := signed.read(1 << 20):
                        out.write(chunk)
            os.replace(tmp, self.target)
            tmp = None
        except OSError:
            pass
        finally:
            buf.close()
            if signed is not None:
                signed.close()
            if tmp is not None:
                try:
                    os.unlink(tmp)
                except OSError:
                    pass

    def discard(self) -> None:
        """Drop what was written (nothing is renamed)."""
        for buf in (self._buf, self._signed):
            if buf is not None:
                try:
                    buf.close()
                except OSError:
                    pass
        self._buf = self._signed = None
