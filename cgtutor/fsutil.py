"""File helpers: sets of files replaced as a unit (:class:`FileSet`), atomic single files
(:class:`AtomicOutput`, :func:`atomic_write`), input files opened safely
(:func:`open_regular`) and safe names for files derived from untrusted ids."""

from __future__ import annotations

import errno
import io
import os
import re
import stat
import unicodedata
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import BinaryIO, TextIO

from cgtutor.errors import CgtutorError, InputFileError

__all__ = [
    "EXISTS_MESSAGE",
    "MAX_STEM",
    "NEW_FILE_MODE",
    "AtomicOutput",
    "FileSet",
    "OutputError",
    "OutputExistsError",
    "atomic_write",
    "check_output",
    "inside",
    "is_stream",
    "open_regular",
    "safe_stem",
]

#: The longest file-name stem derived from an id.
MAX_STEM = 80
#: The mode new files are created with, before the umask: that of a plain ``open()``, so an
#: atomically written file gets the permissions a plain write would give it (0644 under
#: umask 022).
NEW_FILE_MODE = 0o666
#: What a :class:`FileSet` that may not overwrite says when a target exists (``{path}``).
EXISTS_MESSAGE = "{path} exists; use --force to overwrite it."
#: Its German twin.
EXISTS_MESSAGE_DE = "{path} gibt es schon; mit --force wird die Datei überschrieben."

#: The reasons of the operating system's common errors in German (errno → text); any other
#: keeps the system's own (English) text.
OS_REASONS_DE: dict[int, str] = {
    errno.ENOSPC: "Kein Platz mehr auf dem Gerät",
    errno.EROFS: "Das Dateisystem ist schreibgeschützt",
    errno.EACCES: "Keine Berechtigung",
    errno.EPERM: "Nicht erlaubt",
    errno.ENOENT: "Datei oder Ordner nicht gefunden",
    errno.EEXIST: "Gibt es schon",
    errno.EISDIR: "Ist ein Ordner",
    errno.ENOTDIR: "Ist kein Ordner",
    errno.EDQUOT: "Das Kontingent ist erschöpft",
    errno.EIO: "Ein-/Ausgabefehler",
}


def os_reason_de(err: OSError) -> str:
    """The reason of an error of the operating system in German where it is a common one,
    else the system's own text."""
    if err.errno in OS_REASONS_DE:
        return OS_REASONS_DE[err.errno]
    return err.strerror or str(err)


# link() is not supported on this file system (vfat, some FUSE file systems).
_NO_LINK = {errno.EPERM, errno.EOPNOTSUPP, errno.ENOTSUP, errno.EMLINK, errno.ENOSYS}


class OutputError(CgtutorError, OSError):
    """An output file that cannot be written: full disk, read-only file system, no permission,
    a missing folder, a file where a folder should be. ``str(err)`` names the file. It is
    also an :class:`OSError`, so code that catches those keeps working."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class OutputExistsError(OutputError):
    """A target of a :class:`FileSet` that may not overwrite exists (a dangling symlink counts)."""


def _reason(err: OSError) -> str:
    return err.strerror or str(err)


def _output_error(path: Path | str, err: BaseException) -> BaseException:
    """``err`` as an :class:`OutputError` naming ``path`` (other exceptions unchanged)."""
    if isinstance(err, OutputError) or not isinstance(err, OSError):
        return err
    if err.errno == errno.ENOTDIR:
        return OutputError(f"{path}: cannot write: a part of the path is a file, not a folder"
                           ).with_german(f"{path}: kann nicht geschrieben werden: Ein Teil des "
                                         "Pfads ist eine Datei, kein Ordner")  # fmt: skip
    if err.errno == errno.ENOENT and not os.path.isdir(Path(path).parent):
        return OutputError(f"{path}: cannot write: the folder {Path(path).parent} does not exist"
                           ).with_german(f"{path}: kann nicht geschrieben werden: Den Ordner "
                                         f"{Path(path).parent} gibt es nicht")  # fmt: skip
    return OutputError(f"{path}: cannot write: {_reason(err)}").with_german(
        f"{path}: kann nicht geschrieben werden: {os_reason_de(err)}")  # fmt: skip


class _RawOut(io.FileIO):
    """The raw file under a :class:`FileSet` text file: a failed write (a full disk) raises
    :class:`OutputError` naming the target, not the temporary file."""

    target = ""

    def write(self, b: bytes | bytearray | memoryview) -> int:  # type: ignore[override]
        try:
            return super().write(b)
        except OSError as e:
            raise _output_error(self.target, e) from None


#: The temporary files :meth:`FileSet.write` leaves open (unnamed, so that nothing is left
#: behind); beyond them each is synced, named and closed as it is written.
MAX_OPEN = 200


class _Entry:
    __slots__ = ("path", "target", "file", "tmp", "unnamed", "stream")

    def __init__(self, path: Path, target: Path, file: TextIO, tmp: str | None,
                 stream: int | None = None):  # fmt: skip
        self.path = path  # as given (messages)
        self.target = target  # where the file goes (a symlink's target when followed)
        self.file = file
        self.tmp = tmp  # the temporary file's name; None for an unnamed O_TMPFILE
        self.unnamed = tmp is None
        #: a character device or named pipe written in place: its open descriptor (``file``
        #: is then an unnamed temporary file holding the text until the commit)
        self.stream = stream


class FileSet:
    """Files that are replaced together, as a unit (context manager).

    :meth:`open` gives, for each target, a text file (UTF-8, no newline translation; bytes
    go to ``file.buffer``) that is a temporary file in the target's folder: an unnamed
    ``O_TMPFILE`` on Linux (nothing is left behind even after SIGKILL), else a hidden
    ``.NAME.*.tmp``; either is created with :data:`NEW_FILE_MODE` less the umask, as
    ``open()`` creates a file. :meth:`commit` then

    1. flushes and fsyncs every temporary file (a full disk fails here, before any target
       changed);
    2. puts them in place in the order they were opened (put the file that marks the set as
       complete last), then fsyncs the folders. Without ``overwrite`` each file is linked to
       its name with ``link()``, which fails when the name exists (a dangling symlink too):
       the existence check is atomic, so of two runs started together one gets the files and
       the other :class:`OutputExistsError`. With ``overwrite`` each replaces its target with
       ``rename()``. A symlink is written through to its target (the link stays); only
       ``follow_symlinks=False`` replaces the link itself.

    Only a regular file is ever replaced. What else may be at a name (:func:`check_output`):
    a character device (``/dev/null``, a terminal) or a named pipe is written to in place,
    never replaced or removed, and needs no ``overwrite`` (nothing is lost); its text is held
    in an unnamed temporary file until :meth:`commit` and only then written to it (before the
    regular files are put in place), so a failed run writes nothing there. A named pipe must
    have a reader when :meth:`open` is called. A folder, a socket or a block device is refused
    (:class:`OutputError`).

    An error while committing undoes what was done (new names removed, replaced files
    restored from hard links taken just before), so the old set stays whole; SIGINT, SIGTERM
    and SIGHUP wait until the commit is done. Only a SIGKILL or a power cut during the few
    renames themselves (microseconds) can leave a mix. Leaving the block without
    :meth:`commit` (an error, Ctrl-C) discards every temporary file and the folders
    :meth:`open` created. Errors of the file system are :class:`OutputError` naming the file.

    A set may hold thousands of files (a course's handouts), more than a process may keep
    open (often 1,024 or fewer): a file given whole to :meth:`write` is synced and
    closed at once when :data:`MAX_OPEN` temporary files are open already, an unnamed one
    first given its hidden name (``.NAME.*.tmp``, which only a SIGKILL before the commit
    leaves behind).

    Example
    -------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with FileSet(overwrite=False) as fs:
    ...     _ = fs.open(d / "a.txt").write("a\\n")
    ...     _ = fs.open(d / "b.txt").write("b\\n")
    ...     fs.commit()
    >>> sorted(p.name for p in d.iterdir())
    ['a.txt', 'b.txt']
    """

    def __init__(
        self,
        *,
        overwrite: bool = True,
        follow_symlinks: bool = True,
        errors: str = "strict",
        exists_message: str = EXISTS_MESSAGE,
        exists_message_de: str | None = EXISTS_MESSAGE_DE,
    ):
        self.overwrite = overwrite
        self.follow_symlinks = follow_symlinks
        self.errors = errors
        self.exists_message = exists_message
        self.exists_message_de = exists_message_de
        self.entries: list[_Entry] = []
        self._keys: set[str] = set()  # the targets opened (a set: thousands of files)
        self.created: list[Path] = []  # folders made by open(), outermost first
        self.committed = False
        self._open = 0  # files of write() left open

    def __enter__(self) -> FileSet:
        return self

    def __exit__(self, *exc: object) -> None:
        if not self.committed:
            self.discard()

    # -- opening ---------------------------------------------------------------------------
    def open(self, path: Path | str, *, make_parents: bool = False) -> TextIO:
        """A new temporary file for ``path`` (the folder is created with ``make_parents``).
        A character device or named pipe at ``path`` (or at a symlink's target) is opened
        for writing now, so a pipe without a reader or a device that cannot be written is
        reported before any work; see the class."""
        p = Path(path)
        target = p
        if self.overwrite and self.follow_symlinks and os.path.islink(p):
            target = Path(os.path.realpath(p))
        if make_parents:
            self._make_parents(p, target.parent)
        kind = _existing_kind(p, target)  # (through a symlink: a device behind it is written)
        key = os.path.normcase(os.path.abspath(target))
        if key in self._keys:
            raise OutputError(f"{p}: two outputs would be written to the same file").with_german(
                f"{p}: Zwei Ausgaben würden in dieselbe Datei geschrieben")  # fmt: skip
        if kind == "stream":
            sfd = _open_stream(p, target)
            if sfd is not None:
                self._keys.add(key)
                return self._add_stream(p, target, sfd)
        try:
            fd, tmp = _create_temp(target)
        except OSError as e:
            raise _output_error(p, e) from None
        raw = _RawOut(fd, "w")
        raw.target = str(p)
        buf = io.BufferedWriter(raw)  # type: ignore[type-var]
        file = io.TextIOWrapper(buf, encoding="utf-8", errors=self.errors, newline="")
        self.entries.append(_Entry(p, target, file, tmp))
        self._keys.add(key)
        return file

    def write(self, path: Path | str, text: str, *, make_parents: bool = False) -> None:
        """:meth:`open` ``path`` and write the whole ``text``; beyond :data:`MAX_OPEN` open
        temporary files the file is synced and closed at once (see the class)."""
        file = self.open(path, make_parents=make_parents)
        file.write(text)
        e = self.entries[-1]
        if e.stream is not None:
            return
        self._open += 1
        if self._open <= MAX_OPEN:
            return
        try:
            file.flush()
            os.fsync(file.fileno())
            if e.unnamed:
                e.tmp = _link_unnamed(file.fileno(), e.target)
                e.unnamed = False
        except OSError as err:
            raise _output_error(e.path, err) from None
        _close_quietly(file)
        self._open -= 1

    def _add_stream(self, p: Path, target: Path, sfd: int) -> TextIO:
        import tempfile

        try:
            tfd, name = tempfile.mkstemp(prefix=".cgtutor-", suffix=".tmp")
            os.unlink(name)
        except OSError as e:
            _close_fd(sfd)
            raise OutputError(f"{p}: cannot make a temporary file: {_reason(e)}").with_german(
                f"{p}: Eine temporäre Datei lässt sich nicht anlegen: {os_reason_de(e)}"
            ) from None  # fmt: skip
        raw = _RawOut(tfd, "w")
        raw.target = str(p)
        buf = io.BufferedWriter(raw)  # type: ignore[type-var]
        file = io.TextIOWrapper(buf, encoding="utf-8", errors=self.errors, newline="")
        self.entries.append(_Entry(p, target, file, None, stream=sfd))
        return file

    def _make_parents(self, shown: Path, folder: Path) -> None:
        missing = []
        d = folder
        while not os.path.isdir(d):
            if os.path.lexists(d):
                raise OutputError(f"{shown}: cannot write: {d} is a file, not a folder"
                                  ).with_german(f"{shown}: kann nicht geschrieben werden: {d} "
                                                "ist eine Datei, kein Ordner")  # fmt: skip
            missing.append(d)
            if d.parent == d:
                break
            d = d.parent
        for d in reversed(missing):
            try:
                os.mkdir(d)
            except FileExistsError:
                if not os.path.isdir(d):
                    raise OutputError(f"{shown}: cannot write: {d} is a file, not a folder"
                                      ).with_german(f"{shown}: kann nicht geschrieben werden: "
                                                    f"{d} ist eine Datei, kein Ordner") \
                        from None  # fmt: skip
                continue
            except OSError as e:
                raise OutputError(f"{shown}: cannot create the folder {d}: {_reason(e)}"
                                  ).with_german(f"{shown}: Der Ordner {d} lässt sich nicht "
                                                f"anlegen: {os_reason_de(e)}") \
                    from None  # fmt: skip
            self.created.append(d)

    # -- committing ------------------------------------------------------------------------
    def commit(self) -> None:
        """Sync every file, then put them all in place (see the class)."""
        if self.committed:
            return
        streams = [e for e in self.entries if e.stream is not None]
        entries = [e for e in self.entries if e.stream is None]
        for e in entries:
            if e.file.closed:
                continue  # synced when it was closed (write)
            try:
                e.file.flush()
                os.fsync(e.file.fileno())
            except OSError as err:
                raise _output_error(e.path, err) from None
        for e in streams:  # written in place: the text goes out now (a reader may block us)
            _copy_to_stream(e)
        with _signals_held():
            if self.overwrite:
                self._replace_all(entries)
            else:
                self._link_all(entries)
            self.committed = True
            for e in entries:
                _close_quietly(e.file)
            for d in dict.fromkeys([*(e.target.parent for e in entries),
                                    *(c.parent for c in self.created)]):  # fmt: skip
                _fsync_dir(d)

    def _link_all(self, entries: list[_Entry]) -> None:
        done: list[_Entry] = []
        try:
            for e in entries:
                self._link_new(e)
                done.append(e)
        except BaseException as err:
            for e in reversed(done):
                _unlink(e.target)
            raise _output_error(entries[len(done)].path, err) from None
        for e in entries:
            if e.tmp is not None:
                _unlink(e.tmp)
                e.tmp = None

    def _exists(self, path: Path) -> OutputExistsError:
        err = OutputExistsError(self.exists_message.format(path=path))
        if self.exists_message_de:
            err.with_german(self.exists_message_de.format(path=path))
        return err

    def _link_new(self, e: _Entry) -> None:
        try:  # link(): fails with EEXIST when the name exists in any form
            if e.unnamed:
                _link_fd(e.file.fileno(), e.target)
            else:
                assert e.tmp is not None
                os.link(e.tmp, e.target, follow_symlinks=False)
            return
        except FileExistsError:
            raise self._exists(e.path) from None
        except OSError as err:
            if err.errno not in _NO_LINK or e.unnamed:
                raise
        # No hard links on this file system: check, then rename (not atomic; documented).
        assert e.tmp is not None
        if os.path.lexists(e.target):
            raise self._exists(e.path)
        os.rename(e.tmp, e.target)
        e.tmp = None

    def _replace_all(self, entries: list[_Entry]) -> None:
        backups: list[str | None] = []
        done = 0
        try:
            for e in entries:  # every temporary file gets a name before anything changes
                if e.unnamed:
                    e.tmp = _link_unnamed(e.file.fileno(), e.target)
            for e in entries:  # the old files stay reachable until the set is in place
                backups.append(_backup(e.target))
            for e in entries:
                assert e.tmp is not None
                os.replace(e.tmp, e.target)
                e.tmp = None
                done += 1
        except BaseException as err:
            for e, b in zip(entries[:done], backups):
                try:
                    if b is not None:
                        os.replace(b, e.target)
                    else:
                        os.unlink(e.target)
                except OSError:  # pragma: no cover - nothing more can be done
                    pass
            for b in backups[done:]:
                if b is not None:
                    _unlink(b)
            for e in entries:
                if e.tmp is not None:
                    _unlink(e.tmp)
                    e.tmp = None
            raise _output_error(entries[min(done, len(entries) - 1)].path, err) from None
        for b in backups:
            if b is not None:
                _unlink(b)

    # -- discarding ------------------------------------------------------------------------
    def discard(self) -> None:
        """Drop every temporary file (and the folders :meth:`open` created, when empty)."""
        for e in self.entries:
            _close_quietly(e.file)
            if e.stream is not None:
                _close_fd(e.stream)
                e.stream = None
            if e.tmp is not None and not self.committed:
                _unlink(e.tmp)
                e.tmp = None
        if not self.committed:
            for d in reversed(self.created):
                try:
                    os.rmdir(d)
                except OSError:
                    pass
            self.created = []


#: What an output may be (said when something else is at its name).
_NOT_AN_OUTPUT = (
    "an output can be a regular file, a character device such as /dev/null, or a named pipe"
)


def _existing_kind(shown: Path, target: Path) -> str:
    """What is at ``target`` now: ``"missing"``, ``"file"`` or ``"stream"`` (a character
    device or a named pipe); a folder, a socket or a block device is refused."""
    try:
        st = os.stat(target)
    except OSError:
        return "missing"  # creating the temporary file reports what is wrong, if anything
    mode = st.st_mode
    if stat.S_ISREG(mode):
        return "file"
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
        return "stream"
    if stat.S_ISDIR(mode):
        raise OutputError(f"{shown} is a folder; cannot write the file there").with_german(
            f"{shown} ist ein Ordner; die Datei kann dort nicht geschrieben werden"
        )
    raise _not_an_output(shown, mode)


def _open_stream(shown: Path, target: Path) -> int | None:
    """``target`` (a character device or named pipe) opened for writing in place, never
    truncated or created; ``None`` when it turned out to be a regular file after all (it was
    swapped: the caller replaces it as one)."""
    flags = os.O_WRONLY | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
    try:  # non-blocking: a named pipe without a reader fails (ENXIO) instead of hanging
        fd = os.open(target, flags | getattr(os, "O_NONBLOCK", 0))
    except OSError as e:
        if e.errno == errno.ENXIO:
            raise OutputError(f"{shown}: cannot write: a named pipe that nobody reads (start "
                              "the reader first)").with_german(
                f"{shown}: kann nicht geschrieben werden: eine benannte Pipe, die niemand liest "
                "(starten Sie zuerst den Leser)") from None  # fmt: skip
        raise _output_error(shown, e) from None
    try:
        mode = os.fstat(fd).st_mode
        if stat.S_ISREG(mode):
            os.close(fd)
            return None
        if not (stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)):
            raise _not_an_output(shown, mode)
        if getattr(os, "O_NONBLOCK", 0):
            os.set_blocking(fd, True)
    except BaseException:
        _close_fd(fd)
        raise
    return fd


def _copy_to_stream(e: _Entry) -> None:
    """Write the text held for a character device or named pipe to it, then close both."""
    assert e.stream is not None
    try:
        e.file.flush()
        tfd = e.file.fileno()
        os.lseek(tfd, 0, os.SEEK_SET)
        while chunk := os.read(tfd, 1 << 20):
            view = memoryview(chunk)
            while view:
                n = os.write(e.stream, view)
                view = view[n:]
    except BrokenPipeError:
        raise OutputError(f"{e.path}: cannot write: the reader of the pipe has gone").with_german(
            f"{e.path}: kann nicht geschrieben werden: Der Leser der Pipe ist fort"
        ) from None
    except OSError as err:
        raise _output_error(e.path, err) from None
    finally:
        _close_quietly(e.file)
        _close_fd(e.stream)
        e.stream = None


def _close_fd(fd: int) -> None:
    try:
        os.close(fd)
    except OSError:
        pass


def is_stream(path: Path | str) -> bool:
    """True when ``path`` (or its symlink's target) is a character device or a named pipe,
    which outputs write to in place (:class:`FileSet`)."""
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        return False
    return stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)


def check_output(path: Path | str, *, overwrite: bool, make_parents: bool = False) -> None:
    """Refuse, before any work, what an output at ``path`` cannot be (the writer checks
    again when it writes: :class:`FileSet`): without ``overwrite`` an existing regular file
    or a dangling symlink (:class:`OutputExistsError`, :data:`EXISTS_MESSAGE`); a folder, a
    socket or a block device; a missing folder (unless ``make_parents``) or a file where a
    folder should be; a folder that cannot be written. A character device or a named pipe
    passes, with or without ``overwrite``: it is written to in place, nothing is lost.

    Raises :class:`OutputError` naming ``path``.
    """
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        _check_new(p, overwrite=overwrite, make_parents=make_parents)
        return
    except NotADirectoryError:
        d = p.parent
        while d.parent != d and not os.path.lexists(d):
            d = d.parent
        raise _not_a_folder(p, d) from None
    except OSError as e:
        raise _output_error(p, e) from None
    mode = st.st_mode
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
        return
    if stat.S_ISDIR(mode):
        raise OutputError(f"{p} is a folder; cannot write the file there").with_german(
            f"{p} ist ein Ordner; die Datei kann dort nicht geschrieben werden"
        )
    if not stat.S_ISREG(mode):
        raise _not_an_output(p, mode)
    if not overwrite:
        raise _exists(p)
    folder = Path(os.path.realpath(p)).parent
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{p}: cannot write: the folder {folder} is not writable (the file "
                          "is replaced as a whole)").with_german(
            f"{p}: kann nicht geschrieben werden: Der Ordner {folder} ist nicht beschreibbar "
            "(die Datei wird als Ganzes ersetzt)")  # fmt: skip


def _exists(p: Path) -> OutputExistsError:
    err = OutputExistsError(EXISTS_MESSAGE.format(path=p))
    err.with_german(EXISTS_MESSAGE_DE.format(path=p))
    return err


def _not_a_folder(p: Path, d: Path) -> CgtutorError:
    return OutputError(f"{p}: cannot write: {d} is not a folder but a file").with_german(
        f"{p}: kann nicht geschrieben werden: {d} ist kein Ordner, sondern eine Datei"
    )


def _not_an_output(p: Path, mode: int) -> CgtutorError:
    return OutputError(f"{p} is {_kind_of(mode)}; {_NOT_AN_OUTPUT}").with_german(
        f"{p} ist {_kind_of(mode, 'de')}; eine Ausgabe kann eine gewöhnliche Datei sein, ein "
        "zeichenorientiertes Gerät wie /dev/null oder eine benannte Pipe"
    )


def _check_new(p: Path, *, overwrite: bool, make_parents: bool) -> None:
    if os.path.islink(p):  # a dangling symlink: its target would be created
        if not overwrite:
            raise _exists(p)
        folder = Path(os.path.realpath(p)).parent
    else:
        folder = p.parent
    d = folder
    while not os.path.isdir(d):  # the nearest part that exists says what is wrong
        if os.path.lexists(d):
            raise _not_a_folder(p, d)
        if d.parent == d:
            break
        d = d.parent
    if d != folder:
        if not make_parents:
            raise OutputError(f"{p}: the folder {folder} does not exist").with_german(
                f"{p}: Den Ordner {folder} gibt es nicht"
            )
        folder = d
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{p}: cannot write: the folder {folder} is not writable").with_german(
            f"{p}: kann nicht geschrieben werden: Der Ordner {folder} ist nicht beschreibbar"
        )


def _create_temp(target: Path) -> tuple[int, str | None]:
    """A temporary file in ``target``'s folder: an unnamed ``O_TMPFILE`` (name ``None``)
    where the system has it, else a new hidden ``.NAME.*.tmp`` (``O_EXCL``, like ``mkstemp``
    but with the permissions of ``open()``)."""
    folder = target.parent
    tmpfile = getattr(os, "O_TMPFILE", 0)
    if tmpfile and os.path.isdir("/proc/self/fd"):
        try:
            return os.open(folder, tmpfile | os.O_WRONLY | os.O_CLOEXEC, NEW_FILE_MODE), None
        except OSError:
            pass  # not supported here: a named temporary file
    flags = (os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
             | getattr(os, "O_BINARY", 0) | getattr(os, "O_CLOEXEC", 0))  # fmt: skip
    for _ in range(100):
        name = str(folder / f".{target.name}.{os.urandom(6).hex()}.tmp")
        try:
            return os.open(name, flags, NEW_FILE_MODE), name
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, f"cannot create a temporary file next to {target}")


def _link_fd(fd: int, dst: Path) -> None:
    """Give the open (unnamed ``O_TMPFILE``) file ``fd`` the name ``dst``: linkat() with
    AT_SYMLINK_FOLLOW on ``/proc/self/fd/FD`` (what ``os.link`` does given a folder fd)."""
    dfd = os.open(dst.parent, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    try:
        os.link(f"/proc/self/fd/{fd}", dst.name, dst_dir_fd=dfd)
    finally:
        os.close(dfd)


def _link_unnamed(fd: int, target: Path) -> str:
    """Give an unnamed ``O_TMPFILE`` a hidden name next to ``target``."""
    for _ in range(100):
        cand = target.parent / f".{target.name}.{os.urandom(6).hex()}.tmp"
        try:
            _link_fd(fd, cand)
        except FileExistsError:
            continue
        return str(cand)
    raise FileExistsError(errno.EEXIST, f"cannot name a temporary file next to {target}")


def _backup(target: Path) -> str | None:
    """A hidden hard link to the current ``target`` (``None`` when there is none, or the file
    system has no hard links: then an error while committing cannot restore it)."""
    if not os.path.lexists(target):
        return None
    for _ in range(100):
        cand = str(target.parent / f".{target.name}.{os.urandom(6).hex()}.old")
        try:
            os.link(target, cand, follow_symlinks=False)
        except FileExistsError:
            continue
        except OSError as e:
            if e.errno in _NO_LINK:
                return None
            raise
        return cand
    return None


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:  # some file systems cannot sync a folder; the files are synced
        pass
    finally:
        os.close(fd)


def _close_quietly(f: TextIO) -> None:
    try:
        f.close()
    except OSError:  # a write that failed once fails again on close; the file is closed
        pass


@contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT, SIGTERM and SIGHUP back while a set is being put in place (main thread
    only), then deliver them as they would have been."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []

    def hold(signum: int, frame: object) -> None:
        caught.append(signum)

    old = {}
    for name in ("SIGINT", "SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is None:
            continue
        prev = signal.getsignal(sig)
        if prev is None or prev == signal.SIG_IGN:
            continue
        old[sig] = signal.signal(sig, hold)
    try:
        yield
    finally:
        for sig, prev in old.items():
            signal.signal(sig, prev)
        for sig in dict.fromkeys(caught):
            signal.raise_signal(sig)


class AtomicOutput:
    """A text file that appears at ``path`` only when complete (context manager): a
    :class:`FileSet` of one file. A regular file at ``path`` is replaced (only with
    ``overwrite``; else :class:`OutputExistsError`, atomically), a symlink is written through
    to its target (the link stays), a character device or named pipe is written to in place
    (never replaced), anything else is refused. :meth:`commit` fsyncs and renames it into
    place; leaving the block without :meth:`commit` (an error, Ctrl-C) discards it and the
    old file stays intact. The temporary file is made when the object is created, so a
    missing folder is reported before any work. ``file`` is the text file (UTF-8, no newline
    translation; ``errors`` as for :func:`open`); bytes go to ``file.buffer``.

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

    def __init__(self, path: Path | str, *, errors: str = "strict", overwrite: bool = True):
        self.path = Path(path)
        self.dir = self.path.parent
        self._set = FileSet(overwrite=overwrite, errors=errors)
        self.file: TextIO = self._set.open(self.path)
        self.committed = False

    def __enter__(self) -> AtomicOutput:
        return self

    def commit(self) -> None:
        """Flush, fsync and move into place."""
        self._set.commit()
        self.committed = True

    def discard(self) -> None:
        self._set.discard()

    def __exit__(self, *exc: object) -> None:
        if not self.committed:
            self.discard()


def _unlink(name: str | Path) -> None:
    try:
        os.unlink(name)
    except FileNotFoundError:
        pass


def atomic_write(
    path: Path | str, data: str | bytes, *, encoding: str = "utf-8", overwrite: bool = True
) -> None:
    """Write ``data`` to ``path`` atomically through :class:`AtomicOutput` (the folder is
    created first; an existing file is replaced only with ``overwrite``). A crash or Ctrl-C
    leaves either the old file or the new one."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode(encoding) if isinstance(data, str) else data
    with AtomicOutput(p, overwrite=overwrite) as out:
        out.file.buffer.write(raw)
        out.commit()


def open_input(path: Path | str) -> tuple[int, os.stat_result]:
    """The one way input files are opened: a file descriptor for reading, and its
    ``fstat``, without blocking on a named pipe and without becoming a terminal's
    controlling process. The caller checks the kind and size (on the open file, so it cannot
    be swapped in between), then calls :func:`ready` or closes the descriptor. Raises
    OSError as the system does."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    fd = os.open(str(path), flags | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0))
    try:
        return fd, os.fstat(fd)
    except BaseException:
        os.close(fd)
        raise


def ready(fd: int) -> int:
    """Back to blocking reads once the file is known to be a regular file."""
    if getattr(os, "O_NONBLOCK", 0):
        os.set_blocking(fd, True)
    return fd


def open_regular(path: Path | str, *, max_bytes: int | None = None) -> BinaryIO:
    """Open an input file for reading in binary, refusing what is not a regular file (a
    folder, a named pipe, a device such as ``/dev/zero``) or is larger than ``max_bytes``,
    before a byte is read. The check is made on the opened file (``fstat``), so the file
    cannot be swapped in between, and opening a named pipe does not block.

    Raises :class:`~cgtutor.errors.InputFileError` naming the file.
    """
    p = str(path)
    try:
        fd, st = open_input(p)
    except FileNotFoundError:
        raise InputFileError(f"{p}: no such file").with_german(
            f"{p}: Diese Datei gibt es nicht"
        ) from None
    except IsADirectoryError:
        raise InputFileError(f"{p}: not a regular file (a folder)").with_german(
            f"{p}: keine gewöhnliche Datei (ein Ordner)"
        ) from None
    except OSError as e:
        raise InputFileError(f"{p}: cannot be read: {_reason(e)}").with_german(
            f"{p}: lässt sich nicht lesen: {os_reason_de(e)}"
        ) from None
    try:
        if not stat.S_ISREG(st.st_mode):
            raise InputFileError(f"{p}: not a regular file ({_kind_of(st.st_mode)})").with_german(
                f"{p}: keine gewöhnliche Datei ({_kind_of(st.st_mode, 'de')})"
            )
        if max_bytes is not None and st.st_size > max_bytes:
            raise InputFileError(f"{p}: the file is too large ({st.st_size:,} bytes; the limit "
                                 f"is {max_bytes:,})").with_german(
                f"{p}: Die Datei ist zu groß ({_de_int(st.st_size)} Byte; die Grenze liegt bei "
                f"{_de_int(max_bytes)})")  # fmt: skip
        return open(ready(fd), "rb")  # noqa: SIM115 - the caller closes it
    except BaseException:
        os.close(fd)
        raise


def _de_int(n: int) -> str:
    """A whole number in German notation (digit groups from five digits on, DIN 5008)."""
    return f"{n:,}".replace(",", "\u00a0") if abs(n) >= 10_000 else str(n)


_KINDS_DE = {
    "a folder": "ein Ordner",
    "a named pipe": "eine benannte Pipe",
    "a character device": "ein zeichenorientiertes Gerät",
    "a block device": "ein blockorientiertes Gerät",
    "a socket": "ein Socket",
    "an unusual file": "eine ungewöhnliche Datei",
}


def _kind_of(mode: int, lang: str = "en") -> str:
    if stat.S_ISDIR(mode):
        kind = "a folder"
    elif stat.S_ISFIFO(mode):
        kind = "a named pipe"
    elif stat.S_ISCHR(mode):
        kind = "a character device"
    elif stat.S_ISBLK(mode):
        kind = "a block device"
    elif stat.S_ISSOCK(mode):
        kind = "a socket"
    else:
        kind = "an unusual file"
    return _KINDS_DE[kind] if lang == "de" else kind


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
