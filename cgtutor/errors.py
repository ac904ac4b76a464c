"""Errors that carry a message meant for a person.

Every error cgtutor raises on purpose derives from :class:`CgtutorError`; the CLI turns
these into one clear line (never a traceback). Math errors also derive from ``ValueError``
so that library users can catch them the usual way.
"""

from __future__ import annotations


class CgtutorError(Exception):
    """Base class: ``str(err)`` is a complete sentence for the user, in English;
    ``message_de`` is its German twin where one is written (:meth:`localized` picks)."""

    message_de: str | None = None

    def localized(self, lang: str) -> str:
        """The message in ``lang``: German for ``"de"`` when a German text exists, else
        English (``str(err)``)."""
        if lang == "de" and self.message_de:
            return self.message_de
        return str(self)

    def with_german(self, message_de: str) -> CgtutorError:
        """This error with its German message (returns ``self``, for ``raise``)."""
        self.message_de = message_de
        return self


class DomainError(CgtutorError, ValueError):
    """An input outside a function's domain (zero vector, degenerate triangle, bad size)."""


class ZeroVectorError(DomainError):
    """A vector of length zero (or non-finite) cannot be normalised."""


class DegenerateTriangleError(DomainError):
    """A triangle of zero area has no barycentric coordinates."""


class AnswerFormatError(CgtutorError, ValueError):
    """A student's answer could not be parsed. Unparseable is not wrong: it is not graded.

    ``position`` is the 0-based character offset where parsing failed, when known.
    ``str(err)`` is the English message; ``message_de`` is its German twin, when given (the
    lecture's language): use :meth:`localized` to pick the one for a student.
    """

    def __init__(
        self,
        message: str,
        position: int | None = None,
        text: str | None = None,
        *,
        message_de: str | None = None,
    ):
        super().__init__(message)
        self.position = position
        self.text = text
        self.message_de = message_de

    def localized(self, lang: str) -> str:
        """The message in ``lang``: German for ``"de"`` when a German text exists, else
        English (``str(err)``).

        Example
        -------
        >>> err = AnswerFormatError("The answer is empty.", message_de="Die Antwort ist leer.")
        >>> err.localized("de"), err.localized("en")
        ('Die Antwort ist leer.', 'The answer is empty.')
        """
        if lang == "de" and self.message_de:
            return self.message_de
        return str(self)


class SheetError(CgtutorError):
    """An exercise sheet (TOML) that does not validate: names the file, exercise and field.

    ``message_de`` (or :meth:`with_german`) gives the German twin of ``message``; the place
    is then named in German too ("Aufgabe „x“, Feld „y“: …").
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        exercise: str | None = None,
        field: str | None = None,
        line: int | None = None,
        column: int | None = None,
        message_de: str | None = None,
    ):
        self.file = file
        self.exercise = exercise
        self.field = field
        self.line = line
        self.column = column
        self.detail = message
        self.detail_de: str | None = None
        super().__init__(self.where("en") + message)
        if message_de is not None:
            self.with_german(message_de)

    def where(self, lang: str) -> str:
        """The place, as a prefix ending in ": " (empty when nothing is known)."""
        where = []
        if self.file:
            loc = self.file
            if self.line is not None:
                loc += f":{self.line}" + (f":{self.column}" if self.column is not None else "")
            where.append(loc)
        if lang == "de":
            if self.exercise:
                where.append(f"Aufgabe „{self.exercise}“")
            if self.field:
                where.append(f"Feld „{self.field}“")
        else:
            if self.exercise:
                where.append(f"exercise {self.exercise!r}")
            if self.field:
                where.append(f"field {self.field!r}")
        return ", ".join(where) + ": " if where else ""

    def with_german(self, message_de: str) -> SheetError:
        """This error with the German twin of its detail (the place is named in German)."""
        self.detail_de = message_de
        self.message_de = self.where("de") + message_de
        return self


class InputFileError(CgtutorError):
    """A file of answers or a roster that cannot be read at all (not a single bad row)."""
