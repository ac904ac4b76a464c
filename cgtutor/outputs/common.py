"""What every output shares: a variant's code and identity line, numbers for other programs,
and the grouping of a sheet's exercises (by student, by id)."""

from __future__ import annotations

import hashlib
import json

#: Version tag of the JSON export (bump on incompatible changes).
from fractions import Fraction

from cgtutor.answers import format_number, is_terminating
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Number, tr
from cgtutor.sheets.sheet import Exercise, Sheet
from cgtutor.sheets.variants import expand_variants

#: Length of the variant code printed on every per-student exercise (hex digits).
VARIANT_CODE_LENGTH = 8


# ---------------------------------------------------------------------------------------------
# identity and answers shared by all formats
# ---------------------------------------------------------------------------------------------


def variant_code(ex: Exercise) -> str:
    """A short code identifying a variant's content (kind and parameters, SHA-256).

    Printed on every exercise of a student's sheet, so a question about "my diffuse-1" can be
    traced to the exact parameters (and a hand-edited sheet is noticed: the code changes).

    Example
    -------
    >>> from cgtutor.sheets.sheet import Exercise
    >>> variant_code(Exercise("a", "mipmap", {"channel": [[1]]}))
    'eaa61a7a'
    """
    blob = json.dumps({"kind": ex.kind, "params": ex.params}, sort_keys=True, ensure_ascii=True)
    return hashlib.sha256(blob.encode("ascii")).hexdigest()[:VARIANT_CODE_LENGTH]


def identity_line(ex: Exercise, sheet_name: str | None, lang: str) -> str:
    """One line naming a variant: sheet, student, exercise, seed and code (plain text)."""
    parts = []
    if sheet_name:
        parts.append(tr(lang, de=f"Blatt {sheet_name}", en=f"Sheet {sheet_name}"))
    if ex.student is not None:
        parts.append(tr(lang, de="Student/in ", en="Student ") + printable(ex.student))
    parts.append(tr(lang, de=f"Aufgabe {ex.id}", en=f"Exercise {ex.id}"))
    if ex.variant is not None:
        parts.append(tr(lang, de=f"Variante {ex.variant}", en=f"Variant {ex.variant}"))
    elif ex.seed is not None:
        parts.append(f"Seed {ex.seed}")
    parts.append(tr(lang, de="Code ", en="Code ") + variant_code(ex))
    return " · ".join(parts)


def printable(text: str) -> str:
    """``text`` as is when it is printable, else its JSON form (control characters shown)."""
    if all(ch.isprintable() for ch in text) and text.strip() == text and text:
        return text
    return json.dumps(text, ensure_ascii=False)


def number_text(v: Number | int) -> str:
    """A key value written for other programs: an integer, a terminating decimal in full,
    else the float's shortest repr (``1/3`` → ``0.3333333333333333``); ``.`` as separator."""
    if isinstance(v, Fraction):
        try:
            return format_number(v, None, "en") if is_terminating(v) else repr(float(v))
        except ValueError:  # more digits than format_number writes
            return repr(float(v))
    if isinstance(v, int):
        return str(v)
    return repr(float(v))


def _lang_of(sheet: Sheet, lang: str | None) -> str:
    return lang or sheet.lang


def _sheet_name(sheet: Sheet) -> str | None:
    name = sheet.meta.get("name")
    return name if isinstance(name, str) else None


def _by_student(sheet: Sheet) -> list[tuple[str | None, list[Exercise]]]:
    """Exercises grouped by student (shared exercises first, under ``None``), in order."""
    groups: dict[str | None, list[Exercise]] = {}
    for ex in sheet.exercises:
        groups.setdefault(ex.student, []).append(ex)
    return list(groups.items())


def _by_id(sheet: Sheet) -> list[tuple[str, list[Exercise]]]:
    """Exercises grouped by exercise id (all variants of one exercise together)."""
    groups: dict[str, list[Exercise]] = {}
    for ex in sheet.exercises:
        groups.setdefault(ex.id, []).append(ex)
    return list(groups.items())


def expanded(sheet: Sheet) -> Sheet:
    """The sheet with per-student variants explicit
    (:func:`~cgtutor.sheets.variants.expand_variants`)."""
    return expand_variants(sheet)


def _title(ex: Exercise, lang: str) -> str:
    return f"{get_kind(ex.kind).title(lang)} ({ex.id})"
