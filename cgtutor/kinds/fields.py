"""Small validators for exercise parameters read from sheets (TOML) or generated.

Each raises :class:`~cgtutor.errors.SheetError` naming the exercise and the field, and says
what was expected. Numbers are kept exact: a TOML float such as ``0.8`` is read as the decimal
the person wrote (``Fraction(repr(x))`` — the shortest repr round-trips), strings such as
``"1/3"`` or ``"0,5"`` are parsed with the answer grammar (never evaluated).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.errors import AnswerFormatError, DomainError, SheetError

if TYPE_CHECKING:
    from cgtutor.answers import Tolerance

#: Largest magnitude a parameter may have (keeps exact arithmetic and pictures sane).
MAX_PARAM_MAGNITUDE = Fraction(10) ** 12


def _err(msg: str, exercise: str | None, fld: str, de: str | None = None) -> SheetError:
    """The error naming ``exercise`` and ``fld``: ``msg`` in English, ``de`` its German twin."""
    return SheetError(msg, exercise=exercise, field=fld, message_de=de)


#: Numbers already read (an int, float, str or Fraction value → its Fraction): kinds read
#: their parameters again for every answer they grade; a string goes through the answer
#: grammar, and every number is checked to be writable back.
_EXACT_READ: dict[tuple[type, Any], Fraction] = {}
#: The cache is emptied when it holds more.
EXACT_CACHE_MAX = 4096


def exact(value: Any, *, exercise: str | None = None, field: str = "value") -> Fraction:
    """Read one number exactly: int, float (as written), or a string like ``"1/3"``."""
    if isinstance(value, str | float | int | Fraction) and not isinstance(value, bool):
        hit = _EXACT_READ.get((type(value), value))
        if hit is not None:
            return hit
        out = _exact(value, exercise=exercise, field=field)
        if len(_EXACT_READ) >= EXACT_CACHE_MAX:
            _EXACT_READ.clear()
        _EXACT_READ[(type(value), value)] = out
        return out
    return _exact(value, exercise=exercise, field=field)


def _de_num(x: Fraction | int) -> str:
    """A bound in German notation (decimal comma)."""
    return str(x).replace(".", ",")


def quote(value: Any) -> str:
    """A value of a sheet as a German message quotes it: „…“ around a string as written, around
    a truth value as TOML writes it, around anything else as Python writes it (the English
    messages write ``{value!r}``).

    >>> quote("GL_CLAMP"), quote([1, 2]), quote(True)
    ('„GL_CLAMP“', '„[1, 2]“', '„true“')
    """
    if isinstance(value, bool):
        return "„true“" if value else "„false“"
    return f"„{value if isinstance(value, str) else repr(value)}“"


def de_int(n: int) -> str:
    """A whole number in German notation (digit groups from five digits on, DIN 5008).

    >>> de_int(1234), de_int(12345)
    ('1234', '12\u00a0345')
    """
    return f"{n:,}".replace(",", "\u00a0") if abs(n) >= 10_000 else str(n)


def _exact(value: Any, *, exercise: str | None, field: str) -> Fraction:
    if isinstance(value, bool):
        raise _err(f"expected a number, got {value!r}", exercise, field,
                   f"erwartet wird eine Zahl, nicht {quote(value)}")  # fmt: skip
    if isinstance(value, int):
        out = Fraction(value)
    elif isinstance(value, float):
        if not math.isfinite(value):
            raise _err(f"expected a finite number, got {value!r}", exercise, field,
                       f"erwartet wird eine endliche Zahl, nicht {quote(value)}")  # fmt: skip
        out = Fraction(repr(value))
    elif isinstance(value, Fraction):
        out = value
    elif isinstance(value, str):
        from cgtutor.answers import parse_answer

        try:
            ans = parse_answer(value, expected_count=1)
        except AnswerFormatError as e:
            raise _err(f"expected a number, {e}", exercise, field,
                       f"erwartet wird eine Zahl: {e.localized('de')}") from None  # fmt: skip
        if len(ans.values) != 1 or ans.values[0].exact is None:
            raise _err(f"expected one rational number, got {value!r}", exercise, field,
                       f"erwartet wird eine rationale Zahl, nicht {quote(value)}")  # fmt: skip
        out = ans.values[0].exact
    else:
        raise _err(
            f"expected a number, got {type(value).__name__}",
            exercise,
            field,
            f"erwartet wird eine Zahl, kein Wert vom Typ „{type(value).__name__}“",
        )
    if abs(out) > MAX_PARAM_MAGNITUDE:
        raise _err(f"the number {value!r} is too large (at most 1e12)", exercise, field,
                   f"die Zahl {quote(value)} ist zu groß (höchstens 10^12)")  # fmt: skip
    if out and abs(out) < 1 / MAX_PARAM_MAGNITUDE:  # 5e-324 or 1e-300: no answer writes it
        raise _err(
            f"the number {value!r} is too small (other than 0: at least 1e-12)",
            exercise,
            field,
            f"die Zahl {quote(value)} ist zu klein (außer 0: mindestens 10^-12)",
        )
    from cgtutor.answers import format_number

    try:  # every number of a sheet is written back (keys, exports) and read by the grammar
        format_number(out, None)
    except DomainError:
        raise _err(f"the number {value!r} has too many digits to be written back",
                   exercise, field, f"die Zahl {quote(value)} hat zu viele Stellen, um wieder "
                   "geschrieben zu werden") from None  # fmt: skip
    return out


def bounded(
    values: Iterable[Fraction], limit: Fraction | int, what: str, what_de: str, *,
    exercise: str | None, field: str,
) -> None:  # fmt: skip
    """Raise unless every value lies within ±``limit``: "WHAT must lie within ±limit" /
    "WHAT_DE müssen im Bereich ±limit liegen" (``what``: the values in the plural)."""
    if any(abs(c) > limit for c in values):
        raise _err(f"{what} must lie within ±{limit}", exercise, field,
                   f"{what_de} müssen im Bereich ±{limit} liegen")  # fmt: skip


def grid_rows(
    value: Sequence[Any], what: str, what_de: str, *, exercise: str | None, field: str,
    nonempty: bool = False,
) -> list[Sequence[Any]]:  # fmt: skip
    """The rows of a grid (a texture, a channel): each a list (``nonempty``: of at least one
    value), all as long as row 0; ``what`` / ``what_de`` name the values in the errors
    ("grey values" / "Grauwerten")."""
    rows: list[Sequence[Any]] = []
    for r, row in enumerate(value):
        if not isinstance(row, Sequence) or isinstance(row, str) or (nonempty and not row):
            raise _err(f"row {r} is not a list of {what}", exercise, field,
                       f"Zeile {r} ist keine Liste von {what_de}")  # fmt: skip
        if rows and len(row) != len(rows[0]):
            raise _err(f"row {r} has {len(row)} values but row 0 has {len(rows[0])}; every row "
                       "must have the same length", exercise, field,
                       f"Zeile {r} hat {len(row)} Werte, Zeile 0 aber {len(rows[0])}; jede Zeile "
                       "muss gleich lang sein")  # fmt: skip
        rows.append(row)
    return rows


def sized(
    value: Any, n: int, message: str, message_de: str, *, exercise: str | None, field: str,
    show: bool = False,
) -> Sequence[Any]:  # fmt: skip
    """``value`` when it is a list of exactly ``n`` items (of any kind: pairs, colours, …);
    else the sheet error ``message`` (English) / ``message_de`` (German) naming ``field``,
    with ``show`` followed by what the sheet wrote (", got …" / ", nicht „…“"): the value is
    written only when the error is raised."""
    if not isinstance(value, Sequence) or isinstance(value, str) or len(value) != n:
        if show:
            message, message_de = f"{message}, got {value!r}", f"{message_de}, nicht {quote(value)}"
        raise _err(message, exercise, field, message_de)
    return value


def vector(
    value: Any, n: int = 3, *, exercise: str | None = None, field: str = "vector"
) -> tuple[Fraction, ...]:
    """A list of exactly ``n`` numbers."""
    if not isinstance(value, Sequence) or isinstance(value, str):
        raise _err(f"expected a list of {n} numbers, got {value!r}", exercise, field,
                   f"erwartet wird eine Liste aus {n} Zahlen, nicht {quote(value)}")  # fmt: skip
    if len(value) != n:
        raise _err(f"expected {n} numbers, got {len(value)}", exercise, field,
                   f"erwartet werden {n} Zahlen, angegeben sind {len(value)}")  # fmt: skip
    return tuple(exact(v, exercise=exercise, field=f"{field}[{i}]") for i, v in enumerate(value))


def within(
    values: Sequence[Fraction], limit: Fraction | int, *, exercise: str | None, field: str
) -> None:
    """Raise unless every component of ``values`` (the list ``field``) lies within ±``limit``."""
    for k, c in enumerate(values):
        if abs(c) > limit:
            raise _err(f"must lie within ±{limit}", exercise, f"{field}[{k}]",
                       f"muss im Bereich ±{limit} liegen")  # fmt: skip


def pairs(
    value: Any, n: int, limit: Fraction | int, *, exercise: str | None, field: str, what: str,
    what_de: str,
) -> list[tuple[Fraction, Fraction]]:  # fmt: skip
    """A list of ``n`` points [x, y] with coordinates within ±``limit``; ``what`` names the
    list in the English error ("expected WHAT"), ``what_de`` is the German one's opening
    ("erwartet werden drei Paare [x, y]")."""
    if not isinstance(value, Sequence) or isinstance(value, str) or len(value) != n:
        raise _err(f"expected {what}, got {value!r}", exercise, field,
                   f"{what_de}, nicht {quote(value)}")  # fmt: skip
    out = []
    for k, p in enumerate(value):
        x, y = vector(p, 2, exercise=exercise, field=f"{field}[{k}]")
        if abs(x) > limit or abs(y) > limit:
            raise _err(f"coordinates must lie within ±{limit}", exercise, f"{field}[{k}]",
                       f"Koordinaten müssen im Bereich ±{limit} liegen")  # fmt: skip
        out.append((x, y))
    return out


def nonzero_vector(
    value: Any, n: int = 3, *, exercise: str | None = None, field: str = "vector"
) -> tuple[Fraction, ...]:
    v = vector(value, n, exercise=exercise, field=field)
    if all(c == 0 for c in v):
        raise _err("must not be the zero vector", exercise, field,
                   "darf nicht der Nullvektor sein")  # fmt: skip
    return v


def _in_bounds(
    x: Fraction | int,
    value: Any,
    minimum: Fraction | int | None,
    maximum: Fraction | int | None,
    exercise: str | None,
    field: str,
) -> None:
    """Raise unless ``minimum`` ≤ ``x`` ≤ ``maximum`` (None: no bound); ``value`` is what the
    sheet wrote."""
    if minimum is not None and x < minimum:
        raise _err(f"must be at least {minimum}, got {value!r}", exercise, field,
                   f"muss mindestens {_de_num(minimum)} sein, nicht {quote(value)}")  # fmt: skip
    if maximum is not None and x > maximum:
        raise _err(f"must be at most {maximum}, got {value!r}", exercise, field,
                   f"darf höchstens {_de_num(maximum)} sein, nicht {quote(value)}")  # fmt: skip


def number(
    value: Any,
    *,
    exercise: str | None = None,
    field: str = "value",
    minimum: Fraction | int | None = None,
    maximum: Fraction | int | None = None,
) -> Fraction:
    x = exact(value, exercise=exercise, field=field)
    _in_bounds(x, value, minimum, maximum, exercise, field)
    return x


def integer(
    value: Any,
    *,
    exercise: str | None = None,
    field: str = "value",
    minimum: int | None = None,
    maximum: int | None = None,
) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise _err(f"expected a whole number, got {value!r}", exercise, field,
                   f"erwartet wird eine ganze Zahl, nicht {quote(value)}")  # fmt: skip
    _in_bounds(value, value, minimum, maximum, exercise, field)
    return value


def choice(value: Any, options: Sequence[str], *, exercise: str | None = None, field: str) -> str:
    if not isinstance(value, str) or value not in options:
        raise _err(
            f"expected one of {', '.join(options)}; got {value!r}",
            exercise,
            field,
            f"erwartet wird einer der Werte {', '.join(options)}; angegeben ist {quote(value)}",
        )
    return value


def table(value: Any, *, exercise: str | None = None, field: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _err(f"expected a table, got {value!r}", exercise, field,
                   f"erwartet wird eine Tabelle, nicht {quote(value)}")  # fmt: skip
    return value


def require(params: Mapping[str, Any], name: str, *, exercise: str | None = None) -> Any:
    if name not in params:
        raise _err("is missing", exercise, name, "fehlt")
    return params[name]


def no_unknown(
    params: Mapping[str, Any], allowed: Sequence[str], *, exercise: str | None = None
) -> None:
    """Unknown fields are errors: a typo must not silently change an exercise."""
    for key in params:
        if key not in allowed:
            raise _err(
                f"unknown field; allowed: {', '.join(sorted(allowed))}",
                exercise,
                key,
                f"unbekanntes Feld; erlaubt sind: {', '.join(sorted(allowed))}",
            )


def to_json_number(x: Fraction | int) -> int | str:
    """The canonical JSON/TOML form of an exact number: an int, or a string '0.25' / '3/4'."""
    from cgtutor.answers import format_number

    x = Fraction(x)
    return int(x) if x.denominator == 1 else format_number(x, None, "en")


def tolerance_field(
    value: Any, *, exercise: str | None = None, positive: bool = False
) -> dict[str, int | str]:
    """Validate a ``tolerance = { places = 3 }`` table — exactly one of places, significant,
    absolute, relative — and return its normalised JSON form. With ``positive``, an absolute
    or relative tolerance of 0 is refused (for answers that are irrational in general)."""
    from cgtutor.answers import ToleranceKind

    tab = table(value, exercise=exercise, field="tolerance")
    kinds = [str(k) for k in ToleranceKind]
    if len(tab) != 1:
        raise _err(f"expected exactly one of {', '.join(kinds)}, e.g. {{ places = 2 }}",
                   exercise, "tolerance", f"erwartet wird genau eines von {', '.join(kinds)}, "
                   "z. B. { places = 2 }")  # fmt: skip
    ((name, raw),) = tab.items()
    fld = f"tolerance.{name}"
    if name not in kinds:
        raise _err(f"unknown tolerance; use one of {', '.join(kinds)}", exercise, fld,
                   f"unbekannte Toleranz; möglich sind: {', '.join(kinds)}")  # fmt: skip
    if name in (ToleranceKind.PLACES, ToleranceKind.SIGNIFICANT):
        lo = 0 if name == ToleranceKind.PLACES else 1
        return {name: integer(raw, exercise=exercise, field=fld, minimum=lo, maximum=15)}
    x = number(raw, exercise=exercise, field=fld, minimum=0)
    if positive and x == 0:
        raise _err("must be greater than 0 (these answers are irrational in general)",
                   exercise, fld, "muss größer als 0 sein (diese Ergebnisse sind im "
                   "Allgemeinen irrational)")  # fmt: skip
    return {name: to_json_number(x)}


def tolerance_of(params: Mapping[str, Any], default: Tolerance) -> Tolerance:
    """The tolerance a validated exercise asks for, else ``default``."""
    from cgtutor.answers import Tolerance, ToleranceKind

    spec = params.get("tolerance")
    if not spec:
        return default
    ((name, raw),) = spec.items()
    return Tolerance(ToleranceKind(name), exact(raw))
