"""What the filtering kinds ``bilinear`` and ``trilinear`` share (docs/conventions.md §5–§7):
the texture field of a sheet, the texture's table, texel indices written with the border word,
and the named mistakes of a tutor step."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Figure, Number
from cgtutor.kinds.text import num

VALUE_MIN, VALUE_MAX = 0, 255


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
