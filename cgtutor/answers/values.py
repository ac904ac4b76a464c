"""The values an answer is read into: :class:`Scalar` (exact and float), :class:`Answer`."""

from __future__ import annotations

from enum import StrEnum
from fractions import Fraction

from cgtutor.errors import DomainError
from cgtutor.records import Record

# --------------------------------------------------------------------------------------------
# Values
# --------------------------------------------------------------------------------------------


class Language(StrEnum):
    """Languages of texts this module writes (German is the lecture's language)."""

    DE = "de"
    EN = "en"


def _lang(lang: Language | str) -> Language:
    try:
        return Language(lang)
    except ValueError:
        raise DomainError(f"The language {lang!r} is not supported; use 'de' or 'en'.") from None


class Scalar(Record):
    """One value of an answer.

    ``value`` is the float (correctly rounded from the exact or 50-digit value); ``exact`` is
    the exact rational value when the expression is rational (``sqrt`` of a perfect-square
    rational stays exact), else ``None``. ``places`` is the number of decimal places the
    student wrote when the value is one decimal literal (``0.500``: 3, trailing zeros
    included; ``-2``: 0), else ``None`` (an expression such as ``2/3`` states no precision).

    Example
    -------
    >>> from cgtutor.answers import parse_answer
    >>> parse_answer("0.290").values[0]
    Scalar(value=0.29, exact=Fraction(29, 100), places=3)
    """

    value: float
    exact: Fraction | None = None
    places: int | None = None

    def __init__(
        self, value: float, exact: Fraction | None = None, places: int | None = None
    ) -> None:
        # Written out (one Scalar per value of every graded answer): twice as fast as
        # Record's generic __init__.
        d = self.__dict__
        d["value"] = value
        d["exact"] = exact
        d["places"] = places


class Answer(Record):
    """A parsed answer: its values in reading order, the row lengths if the student wrote
    rows (see the module docstring), and the text as typed."""

    values: tuple[Scalar, ...]
    rows: tuple[int, ...] | None
    text: str

    def __init__(self, values: tuple[Scalar, ...], rows: tuple[int, ...] | None, text: str) -> None:
        d = self.__dict__
        d["values"] = values
        d["rows"] = rows
        d["text"] = text

    @property
    def floats(self) -> tuple[float, ...]:
        """The values as floats."""
        return tuple(s.value for s in self.values)
