"""What happened to one input record: its :class:`Status` and the :data:`Result` row written
to the report, with the score's written form (:func:`fmt_score`)."""

from __future__ import annotations

from enum import StrEnum

__all__ = ["Result", "Status", "fmt_score"]


class Status(StrEnum):
    """What happened to one input record."""

    GRADED = "graded"  #: the answer was read and graded (correct, partial or incorrect)
    UNPARSEABLE = "unparseable"  #: the answer could not be read (not graded, score 0)
    UNKNOWN_EXERCISE = "unknown-exercise"  #: no exercise with that id in the sheet
    UNKNOWN_STUDENT = "unknown-student"  #: per-student variants exist, none for this student
    MALFORMED = "malformed-row"  #: missing/extra fields, bad encoding, over-long field or line
    BLANK = "blank"  #: an empty record (counted, not graded)


#: The outcome of one record as written to the report: status, verdict, score (as written:
#: ``"1"``, ``"0.5"``, ``"0.3333"``; empty when not graded), misconception code, feedback.
#: For graded answers it is a pure function of (variant, answer text, language).
Result = tuple[str, str, str, str, str]


def fmt_score(x: float) -> str:
    """A score as the report writes it: at most four decimals, no trailing zeros.

    Example
    -------
    >>> fmt_score(1.0), fmt_score(0.5), fmt_score(1 / 3), fmt_score(0.0)
    ('1', '0.5', '0.3333', '0')
    """
    s = f"{x:.4f}".rstrip("0").rstrip(".")
    return s or "0"
