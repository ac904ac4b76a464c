"""What the filtering kinds ``bilinear`` and ``trilinear`` share (docs/conventions.md §5–§7):
the texture field of a sheet, the texture's table, texel indices written with the border word,
and the named mistakes of a tutor step."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Figure, Number, Step, tr
from cgtutor.kinds.text import num

if TYPE_CHECKING:
    from cgtutor.kinds.base import Kind

VALUE_MIN, VALUE_MAX = 0, 255
#: Largest magnitude of a texel value or border colour of a float texture.
MAX_FLOAT_VALUE = 10**6


def texture_rows(
    value: Any, ex: str | None, max_size: int, float_limit: int | None = None
) -> list[list[Any]]:
    """The ``texture`` field: rows of grey values 0..255 of equal length (SheetError names
    the field, and the texel). With ``float_limit``, any exact numbers of magnitude at most
    that (a float texture), in their JSON form (whole numbers stay ints)."""
    fld = "texture"
    if not isinstance(value, Sequence) or isinstance(value, str) or not value:
        raise SheetError("expected a list of rows of grey values (integers 0..255)",
                         exercise=ex, field=fld,
                         message_de="erwartet wird eine Liste von Zeilen aus Grauwerten (ganze "
                         "Zahlen von 0 bis 255)")  # fmt: skip
    rows: list[list[Any]] = []
    grid = schema.grid_rows(value, "grey values", "Grauwerten", exercise=ex, field=fld,
                            nonempty=True)  # fmt: skip
    for r, row in enumerate(grid):
        if float_limit is not None:
            rows.append([
                schema.to_json_number(schema.number(
                    v, exercise=ex, field=f"texture[{r}][{c}]", minimum=-float_limit,
                    maximum=float_limit,
                ))
                for c, v in enumerate(row)
            ])  # fmt: skip
            continue
        rows.append([
            schema.integer(v, exercise=ex, field=f"texture[{r}][{c}]", minimum=VALUE_MIN,
                           maximum=VALUE_MAX)
            for c, v in enumerate(row)
        ])  # fmt: skip
    if not (len(rows) <= max_size and len(rows[0]) <= max_size):
        raise SheetError(
            f"the texture must have 1 to {max_size} rows and columns",
            exercise=ex,
            field=fld,
            message_de=f"die Textur muss 1 bis {max_size} Zeilen und Spalten haben",
        )
    return rows


def float32_text(x: Any, lang: str) -> str:
    """A float32 value in its shortest form that reads back as the same float32."""
    import numpy as np

    t = np.format_float_positional(np.float32(x), unique=True, trim="-")
    return t.replace(".", ",") if lang == "de" else t


def is_8bit(grid: Sequence[Sequence[Fraction]], border: Fraction) -> bool:
    """True for an 8-bit texture: whole numbers 0 … 255 (and such a border colour)."""
    vals = [*(v for row in grid for v in row), Fraction(border)]
    return all(v.denominator == 1 and VALUE_MIN <= v <= VALUE_MAX for v in vals)


def gpu_step(key: Fraction, r32f: Any, r8: float | None, r8_fixed: bool, lang: str) -> Step | None:
    """The worked solution's "what a GPU shows": the value of :mod:`cgtutor.math.gpu`'s model
    of Mesa llvmpipe on an R32F texture and (``r8``, for an 8-bit texture) on an R8 one, where
    either differs from the exact key (R32F: from the key rounded to float32); None where
    both show the key."""
    from cgtutor.math.gpu import MODEL_DRIVER, round_float32

    differs = r32f != round_float32(key) or (r8 is not None and Fraction(r8) != key)
    if not differs:
        return None
    parts = [f"R32F: {float32_text(r32f, lang)}"]
    if r8 is not None:
        r8_text = str(int(r8)) if r8_fixed else num(Fraction(r8), lang, 4)
        parts.append(f"R8: {r8_text}")
    how = tr(
        lang,
        de="float32: u = s·w − ½ in float32, jede Mischung fma(α, b − a, a); R8 unter "
        "GL_REPEAT und GL_CLAMP_TO_EDGE: Festkomma, α in 1/256, auf 8 Bit gerundet",
        en="float32: u = s·w − ½ in float32, every blend fma(α, b − a, a); R8 under GL_REPEAT "
        "and GL_CLAMP_TO_EDGE: fixed point, α in 1/256, rounded to 8 bits",
    )
    note = tr(
        lang,
        de=f"Der Lösungsschlüssel ist exakt. Eine GPU rechnet in float32 (8-Bit-Texturen teils in "
        f"Festkomma) und zeigt daher diesen Wert; das Modell (cgtutor.math.gpu) gleicht "
        f"{MODEL_DRIVER} Bit für Bit (tests/test_gl_filtering.py). Andere GPUs runden anders.",
        en=f"The key is exact. A GPU computes in float32 (8-bit textures partly in fixed point) "
        f"and so shows this value; the model (cgtutor.math.gpu) equals {MODEL_DRIVER} bit for "
        "bit (tests/test_gl_filtering.py). Other GPUs round differently.",
    )
    return Step(
        title=tr(lang, de="Was eine GPU zeigt (Modell)", en="What a GPU shows (model)"),
        formula=how,
        substitution="; ".join(parts),
        note=note,
    )


def texture_figure(grid: Sequence[Sequence[Fraction]], lang: str, caption: str) -> Figure:
    """The texels as a table, top row j = H − 1 first, each row labelled with its j (t grows
    upward, as in OpenGL; the one row convention, :func:`cgtutor.kinds.base.rows_convention`)."""
    w = len(grid[0])
    header = ["j \\ i", *(str(i) for i in range(w))]
    rows = [[str(j), *(num(v, lang) for v in grid[j])] for j in range(len(grid) - 1, -1, -1)]
    # also drawn as grey cells labelled with the table's values (cgtutor.outputs.figures)
    data = {"header": header, "rows": rows, "picture": "texture", "origin": "bottom-left"}
    return Figure("table", data, caption=caption)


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


def teaches(kind: Kind, params: Mapping[str, Any], required: Iterable[str]) -> bool:
    """For the filtering kinds' generators: the drawn variant teaches every ``required``
    mistake (:meth:`~cgtutor.kinds.base.Kind.teaching`), and the key, its mistakes and the
    null answers are :func:`clearly_distinct`."""
    drawn = kind.teaching(params, required)
    if drawn is None:
        return False
    exp, wrong, nulls = drawn
    return clearly_distinct(exp, [m.values for m in (*wrong, *nulls)])


def model_note(same: int, total: int, lang: str) -> str:
    """The note under a GPU comparison: how many of its rows the driver model of
    :mod:`cgtutor.math.gpu` equals bit for bit."""
    from cgtutor.math.gpu import MODEL_DRIVER

    return tr(
        lang,
        de=f"Modell: cgtutor.math.gpu, Mesa llvmpipe nachgebildet ({MODEL_DRIVER}); es gleicht "
        f"diesem Treiber in {same} von {total} Zeilen Bit für Bit.",
        en=f"Model: cgtutor.math.gpu, after Mesa llvmpipe ({MODEL_DRIVER}); it equals this "
        f"driver bit for bit in {same} of {total} rows.",
    )
