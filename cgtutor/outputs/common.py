"""What every output shares: a variant's code and identity line, numbers for other programs,
and the grouping of a sheet's exercises (by student, by id)."""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Iterator
from fractions import Fraction
from typing import TextIO, TypeVar

from cgtutor.answers import is_terminating
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Number, tr
from cgtutor.sheets.sheet import Exercise, Sheet
from cgtutor.sheets.variants import VARIANT_CODE_LENGTH as _VARIANT_CODE_LENGTH
from cgtutor.sheets.variants import (
    expand_variants,
    iter_variants,
    rendered_by_id,
    rendered_by_student,
    rendered_variants,
)
from cgtutor.sheets.variants import variant_code as variant_code  # derived there, once

#: Length of the variant code printed on every exercise (hex digits).
VARIANT_CODE_LENGTH = _VARIANT_CODE_LENGTH

_T = TypeVar("_T")


# ---------------------------------------------------------------------------------------------
# identity and answers shared by all formats
# ---------------------------------------------------------------------------------------------


def identity_line(
    ex: Exercise, sheet_name: str | None, lang: str, *, with_student: bool = True
) -> str:
    """One line naming a variant: sheet, student, exercise and its opaque code (plain text).

    Never a seed or a ``KIND@SEED`` reference: what a student receives must not let
    ``cgtutor solve`` rebuild the exercise (the code leads back to it only with the sheet,
    and for a secret sheet its course secret). ``with_student=False`` leaves the student out
    (questions a learning platform draws at random for anyone).
    """
    parts = []
    if sheet_name:
        parts.append(tr(lang, de=f"Blatt {sheet_name}", en=f"Sheet {sheet_name}"))
    if ex.student is not None and with_student:
        parts.append(tr(lang, de="Studierenden-ID ", en="Student ") + printable(ex.student))
    parts.append(tr(lang, de=f"Aufgabe {ex.id}", en=f"Exercise {ex.id}"))
    parts.append("Code " + variant_code(ex))
    return " · ".join(parts)


def printable(text: str) -> str:
    """``text`` as is when it is printable, else its JSON form (control characters shown)."""
    if all(ch.isprintable() for ch in text) and text.strip() == text and text:
        return text
    return json.dumps(text, ensure_ascii=False)


def _xml_char_ok(ch: str) -> bool:
    c = ord(ch)
    return (
        (
            c in (0x9, 0xA, 0xD)
            or 0x20 <= c <= 0xD7FF
            or 0xE000 <= c <= 0xFFFD
            or 0x10000 <= c <= 0x10FFFF
        )
        and not (0x7F <= c <= 0x9F)
        and not (0xFDD0 <= c <= 0xFDEF)
        and (c & 0xFFFE) != 0xFFFE
    )


#: The characters :func:`_xml_char_ok` refuses, as one character class (a regular expression
#: scans a text in C; tests/test_outputs_common.py holds it against the function for every
#: code point).
_NOT_XML = re.compile(
    "[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f\ud800-\udfff\ufdd0-\ufdef\ufffe\uffff"
    + "".join(f"{chr(p << 16 | 0xFFFE)}{chr(p << 16 | 0xFFFF)}" for p in range(1, 17))
    + "]"
)


def clean_text(text: str) -> str:
    """``text`` without the characters no output format may carry: control characters
    (other than tab and line breaks), surrogates and non-characters (U+FFFE, U+FFFF, …)
    become U+FFFD, so every text is valid XML 1.0 and prints in LaTeX."""
    if text.isprintable() or _NOT_XML.search(text) is None:  # printable: none of them (a test
        return text  # holds it for every code point); tabs and line breaks: the pattern looks
    return _NOT_XML.sub("\ufffd", text)


_LINE_BREAKS = re.compile(r"[\r\n\v\f\x1c-\x1e\x85\u2028\u2029]+")


def one_line(text: str) -> str:
    """``text`` on one line (:func:`clean_text`; line breaks of any kind become spaces):
    for names, ids and titles that land in a heading, a table cell or a GIFT line."""
    return _LINE_BREAKS.sub(" ", clean_text(text).replace("\t", " "))


def plain_decimal(v: Number | int) -> str:
    """A number in plain decimal notation (never ``1e-10``; ``.`` as separator), for formats
    whose grammar has no exponent (GIFT) and for every LMS answer: exact for an integer or a
    terminating fraction, else the float's shortest round-trip digits written out.

    Example
    -------
    >>> plain_decimal(2.0370359763344249e-10), plain_decimal(Fraction(1, 8)), plain_decimal(3)
    ('0.00000000020370359763344249', '0.125', '3')
    """
    if isinstance(v, int):
        return str(v)
    if isinstance(v, Fraction) and v.denominator == 1:
        return str(v.numerator)
    from decimal import Decimal

    if isinstance(v, Fraction) and is_terminating(v):
        d = Decimal(v.numerator) / Decimal(v.denominator)  # exact: a terminating fraction
        exact = Fraction(d)
        if exact != v:  # more digits than the decimal context holds
            d = Decimal(repr(float(v)))
    else:
        d = Decimal(repr(float(v)))
    text = format(d, "f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def student_names(sheet: Sheet) -> dict[str, str]:
    """Each student's display name (``names``, the roster's name column, in the order of
    ``students``; one student's sheet: ``student_name``); a student without one is absent."""
    one, name = sheet.meta.get("student"), sheet.meta.get("student_name")
    if isinstance(one, str) and isinstance(name, str) and name.strip():
        return {one: name}  # one student's sheet (problemsets.student_sheet)
    ids, names = sheet.meta.get("students"), sheet.meta.get("names")
    if not isinstance(ids, list) or not isinstance(names, list) or len(ids) != len(names):
        return {}
    return {
        i: n
        for i, n in zip(ids, names, strict=True)
        if isinstance(i, str) and isinstance(n, str) and n.strip()
    }


def student_heading(sheet: Sheet, student: str, lang: str) -> str:
    """The heading of a student's handout: the display name and the id (``Zoë Weiß
    (s102)``), or ``Studierenden-ID s102`` without a name."""
    name = student_names(sheet).get(student)
    if name is not None and name.strip() != student:
        return f"{printable(name.strip())} ({printable(student)})"
    return tr(lang, de="Studierenden-ID ", en="Student ") + printable(student)


def _lang_of(sheet: Sheet, lang: str | None) -> str:
    return lang or sheet.lang


def _sheet_name(sheet: Sheet) -> str | None:
    name = sheet.meta.get("name")
    return name if isinstance(name, str) else None


def rendered_students(
    sheet: Sheet, render: Callable[[Sheet, str | None, list[Exercise], list[Exercise]], _T]
) -> Iterator[tuple[str | None, list[Exercise], _T]]:
    """The exercises of :func:`expanded` grouped by student, one student at a time, each group
    with ``render(sheet, student, drawn, fixed)``, done in the worker that drew the group
    where there are workers (:func:`~cgtutor.sheets.variants.rendered_by_student`)."""
    return rendered_by_student(sheet, render)


def rendered(sheet: Sheet, render: Callable[[Exercise, int], _T]) -> Iterator[tuple[Exercise, _T]]:
    """:func:`variants`, each with ``render(exercise, position)``, done in the worker that drew
    the variant where there are workers
    (:func:`~cgtutor.sheets.variants.rendered_variants`)."""
    return rendered_variants(sheet, render)


def rendered_groups(
    sheet: Sheet, render: Callable[[Exercise, int], _T]
) -> Iterator[tuple[str, Iterator[tuple[Exercise, _T]]]]:
    """The exercises of :func:`expanded` grouped by exercise id, one exercise at a time, each
    with ``render(exercise, position in its group)``
    (:func:`~cgtutor.sheets.variants.rendered_by_id`)."""
    return rendered_by_id(sheet, render)


def variants(sheet: Sheet) -> Iterator[Exercise]:
    """The exercises of :func:`expanded`, one at a time
    (:func:`~cgtutor.sheets.variants.iter_variants`)."""
    return iter_variants(sheet)


class JoinedLines:
    """Writes pieces to ``out`` exactly as ``"\n".join(pieces).rstrip("\n") + "\n"``
    would, one piece at a time (trailing line breaks are held back until text follows)."""

    def __init__(self, out: TextIO) -> None:
        self.out = out
        self.first = True
        self.held = ""

    def add(self, piece: str) -> None:
        text = piece if self.first else "\n" + piece
        self.first = False
        body = text.rstrip("\n")
        if body:
            self.out.write(self.held + body)
            self.held = text[len(body) :]
        else:
            self.held += text

    def close(self) -> None:
        self.out.write("\n")


def expanded(sheet: Sheet) -> Sheet:
    """The sheet with per-student variants explicit
    (:func:`~cgtutor.sheets.variants.expand_variants`)."""
    return expand_variants(sheet)


def _title(ex: Exercise, lang: str) -> str:
    return f"{get_kind(ex.kind).title(lang)} ({ex.id})"
