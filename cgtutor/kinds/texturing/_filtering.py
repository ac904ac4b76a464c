"""What the filtering kinds ``bilinear`` and ``trilinear`` share (docs/conventions.md §5–§7):
the texture field of a sheet, the texture's table, texel indices written with the border word,
and the named mistakes of a tutor step."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Figure, Misconception, Number
from cgtutor.kinds.text import num
from cgtutor.math.texture import BORDER

VALUE_MIN, VALUE_MAX = 0, 255
#: The word written for the border colour's index (BORDER, −1) in keys.
BORDER_TEXT = {"de": "Rand", "en": "border"}


#: Every spelling of the border colour's index the filtering kinds read (case-insensitive).
BORDER_SPELLINGS = ("Rand", "border", "b", "r")


def border_note(lang: str) -> str:
    """The border word for a learning platform's statement."""
    return (
        "für die Randfarbe: Rand (oder b)"
        if lang == "de"
        else "border (or b) for the border colour"
    )


def index_text(i: int, lang: str) -> str:
    """A texel index, or the border word."""
    return BORDER_TEXT["de" if lang == "de" else "en"] if i == BORDER else str(i)


def texture_rows(value: Any, ex: str | None, max_size: int) -> list[list[int]]:
    """The ``texture`` field: rows of grey values 0..255 of equal length (SheetError names
    the field, and the texel)."""
    fld = "texture"
    if not isinstance(value, Sequence) or isinstance(value, str) or not value:
        raise SheetError("expected a list of rows of grey values (integers 0..255)",
                         exercise=ex, field=fld)  # fmt: skip
    rows: list[list[int]] = []
    for r, row in enumerate(value):
        if not isinstance(row, Sequence) or isinstance(row, str) or not row:
            raise SheetError(f"row {r} is not a list of grey values", exercise=ex, field=fld)
        if rows and len(row) != len(rows[0]):
            raise SheetError(f"row {r} has {len(row)} values but row 0 has {len(rows[0])}",
                             exercise=ex, field=fld)  # fmt: skip
        rows.append([
            schema.integer(v, exercise=ex, field=f"texture[{r}][{c}]", minimum=VALUE_MIN,
                           maximum=VALUE_MAX)
            for c, v in enumerate(row)
        ])  # fmt: skip
    if not (len(rows) <= max_size and len(rows[0]) <= max_size):
        raise SheetError(f"the texture must have 1 to {max_size} rows and columns",
                         exercise=ex, field=fld)  # fmt: skip
    return rows


def texture_figure(grid: Sequence[Sequence[Fraction]], lang: str, caption: str) -> Figure:
    """The texels as a table, top row j = H − 1 (t grows upward, as in OpenGL)."""
    w = len(grid[0])
    header = ["j \\ i", *(str(i) for i in range(w))]
    rows = [[str(j), *(num(v, lang) for v in grid[j])] for j in range(len(grid) - 1, -1, -1)]
    return Figure("table", {"header": header, "rows": rows}, caption=caption)


def given_values(given: Mapping[str, Sequence[Fraction]] | None, name: str,
                 n: int) -> tuple[Fraction, ...] | None:  # fmt: skip
    """The student's own values of an earlier step, when there are ``n`` of them."""
    if not given or name not in given:
        return None
    vals = tuple(Fraction(v) for v in given[name])
    return vals if len(vals) == n else None


def step_mistakes(
    exp: Expected, key: Sequence[Number], raw: Sequence[tuple[str, Sequence[Number]]]
) -> tuple[Misconception, ...]:
    """A step's named mistakes, without those the tolerance cannot tell from the key or from
    the step's expected value, and without an all-zero answer (graded as such first)."""
    tol = exp.tolerance
    out = []
    for code, vals in raw:
        vs = tuple(vals)
        same_key = all(tol.accepts_number(x, y) for x, y in zip(vs, key, strict=True))
        same_exp = all(tol.accepts_number(x, y) for x, y in zip(vs, exp.values, strict=True))
        if same_key or same_exp or all(v == 0 for v in vs):
            continue
        out.append(Misconception(code, vs))
    return tuple(out)


def clearly_distinct(exp: Expected, answers: Sequence[Sequence[Number]]) -> bool:
    """True when the key and every answer in ``answers`` differ pairwise by more than twice
    the tolerance band in some component, so that they stay apart once written to the
    exercise's precision (a generated variant must not let a rounded mistake pass)."""
    tol = exp.tolerance
    rows = [tuple(exp.values), *(tuple(a) for a in answers)]
    for x in range(len(rows)):
        for y in range(x + 1, len(rows)):
            a, b = rows[x], rows[y]
            if not any(
                abs(Fraction(p) - Fraction(q)) > 2 * tol.band(Fraction(q))
                for p, q in zip(a, b, strict=True)
            ):
                return False
    return True
