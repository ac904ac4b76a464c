"""Writing numbers back: canonical texts that the grammar reads again, fractions as text."""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from fractions import Fraction

from cgtutor.answers.limits import MAX_DIGITS
from cgtutor.answers.values import Language, Scalar, _lang
from cgtutor.errors import DomainError

# --------------------------------------------------------------------------------------------
# Writing numbers
# --------------------------------------------------------------------------------------------


def is_terminating(x: Fraction) -> bool:
    """True when ``x`` has a finite decimal expansion (denominator 2^a·5^b)."""
    return _decimal_places(x.denominator) is not None


def _decimal_places(q: int) -> int | None:
    """The places a fraction with the reduced denominator q = 2^a·5^b needs written out in
    full (max(a, b)); None when q has another prime factor (no finite expansion)."""
    a = (q & -q).bit_length() - 1  # the power of 2 in q
    q >>= a
    b = 0
    while q % 5 == 0:
        q //= 5
        b += 1
    return max(a, b) if q == 1 else None


def _plain_decimal(x: Fraction, lang: Language) -> str:
    """A terminating fraction written out in full (else 12 significant digits)."""
    places = _decimal_places(x.denominator)
    if places is not None:
        return _fixed(x, places, lang)
    return _fixed(x, max(0, 12 - _floor_log10(abs(x)) - 1), lang) if x else "0"


#: 10**k for the places a number is written to (0 … MAX_DIGITS)
_POW10 = tuple(10**k for k in range(MAX_DIGITS + 2))


def _fixed(x: Fraction, places: int, lang: Language) -> str:
    """Round half away from zero to ``places`` places and write with the language's comma."""
    num, den = x.numerator, x.denominator
    p10 = _POW10[places] if places < len(_POW10) else 10**places
    n, r = divmod(abs(num) * p10, den)
    if 2 * r >= den:
        n += 1
    digits = str(n).rjust(places + 1, "0")
    body = digits if places == 0 else digits[:-places] + "." + digits[-places:]
    if lang is Language.DE:
        body = body.replace(".", ",")
    return ("-" if num < 0 and n else "") + body


def _number_exact(x: Scalar | float | Fraction | int) -> Fraction:
    if type(x) is Fraction:
        return x
    if isinstance(x, Scalar):
        if x.exact is not None:
            return x.exact
        x = x.value
    if isinstance(x, float):
        if not math.isfinite(x):
            raise DomainError(f"Only finite numbers can be written, got {x!r}.")
        return Fraction(repr(x))  # as a person would read it: 2.675 stays 2.675
    return _exact_of(x, "A number")


def format_number(
    x: Scalar | float | Fraction | int, places: int | None, lang: Language | str = Language.EN
) -> str:
    """Canonical text of one number: ``'0.71'`` (en) or ``'0,71'`` (de).

    Rounds half away from zero (as taught in school) to ``places`` decimal places. A float is
    read as its shortest repr (``2.675`` → ``2.68``, not the binary value below it). With
    ``places=None`` the exact value is written: a terminating fraction in full, any other
    fraction as ``p/q``, a float as its shortest repr. The text is always readable by
    :func:`parse_answer` (ASCII ``-``, no thousands separators).

    Raises
    ------
    DomainError
        For non-finite numbers, or text that would exceed ``MAX_DIGITS`` digits.

    Example
    -------
    >>> format_number(Fraction(1, 8), 2, "de")
    '0,13'
    >>> format_number(Fraction(1, 3), None)
    '1/3'
    """
    t = type(x)
    if t is float or t is int or t is Fraction:
        return _format_plain(x, places, lang)
    return _format(x, places, lang)


def _format(x: Scalar | float | Fraction | int, places: int | None, lang: Language | str) -> str:
    lg = lang if type(lang) is Language else _lang(lang)
    v = _number_exact(x)
    limit = _POW10[MAX_DIGITS]
    if places is None:
        exact_places = _decimal_places(v.denominator)
        if exact_places is None:
            if abs(v.numerator) >= limit or v.denominator >= limit:
                raise _too_long()
            return f"{v.numerator}/{v.denominator}"
        if exact_places > MAX_DIGITS:
            raise _too_long()
        places = exact_places
    elif not isinstance(places, int) or not 0 <= places <= MAX_DIGITS:
        raise DomainError(f"Decimal places must be a whole number from 0 to {MAX_DIGITS}.")
    if abs(v.numerator) * _POW10[places] >= limit * v.denominator:  # |v|·10^places ≥ limit
        raise _too_long()
    return _fixed(v, places, lg)


# The same numbers are written again and again (a figure's cells, a table's colours, the
# answer formats of every variant): the texts of recent plain numbers are kept. ``typed``
# keeps a float apart from a Fraction of the same binary value (they are written differently:
# a float as its shortest repr); the cache is bounded.
_format_plain = functools.lru_cache(maxsize=16384, typed=True)(_format)


def _too_long() -> DomainError:
    return DomainError(f"The number cannot be written with at most {MAX_DIGITS} digits.")


def fraction_text(x: Fraction | int) -> str:
    """An exact rational as ``p/q``, an integer as itself (for worked solutions and keys).

    Example
    -------
    >>> fraction_text(Fraction(633, 4)), fraction_text(Fraction(-6, 3))
    ('633/4', '-2')
    """
    q = Fraction(x)
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def fraction_tex(x: Fraction | int) -> str:
    r"""An exact rational in LaTeX math: ``\tfrac{p}{q}``, the sign in front.

    Example
    -------
    >>> fraction_tex(Fraction(-1, 4)), fraction_tex(Fraction(5))
    ('-\\tfrac{1}{4}', '5')
    """
    q = Fraction(x)
    if q.denominator == 1:
        return str(q.numerator)
    sign = "-" if q < 0 else ""
    return rf"{sign}\tfrac{{{abs(q.numerator)}}}{{{q.denominator}}}"


def canonical_text(
    values: Sequence[Scalar | float | Fraction | int],
    lang: Language | str = Language.EN,
    places: int | None = 2,
    *,
    rows: Sequence[int] | None = None,
) -> str:
    """Canonical text of several values that :func:`parse_answer` reads back to them.

    Values are joined with ``", "`` (en) or ``"; "`` (de). With ``rows`` (row lengths, at
    least two rows), a row's values are separated by spaces and rows by ``"; "``. The
    German text of a single value (``0,71``) needs ``expected_count=1`` or
    ``decimal_comma=True`` to be read back (see :func:`parse_answer`).

    Example
    -------
    >>> canonical_text([Fraction(1, 2), 0.25], "de", 2)
    '0,50; 0,25'
    >>> canonical_text([159, 160, 157, 156], "en", 0, rows=(2, 2))
    '159 160; 157 156'
    """
    lg = _lang(lang)
    texts = [format_number(v, places, lg) for v in values]
    if rows is not None and len(rows) >= 2:
        if sum(rows) != len(texts) or any(r < 1 for r in rows):
            raise DomainError("The row lengths do not add up to the number of values.")
        out: list[str] = []
        k = 0
        for r in rows:
            out.append(" ".join(texts[k : k + r]))
            k += r
        return "; ".join(out)
    return ("; " if lg is Language.DE else ", ").join(texts)


def _exact_of(x: float | Fraction | int | str, what: str) -> Fraction:
    if isinstance(x, bool):
        raise DomainError(f"{what} must be a number, not a bool.")
    if isinstance(x, float) and not math.isfinite(x):
        raise DomainError(f"{what} must be finite, got {x!r}.")
    if isinstance(x, str):
        return Fraction(x)
    return Fraction(x)


def _floor_log10(a: Fraction) -> int:
    """The e with 10^e ≤ a < 10^(e+1), exactly (a > 0)."""
    e = math.floor((a.numerator.bit_length() - a.denominator.bit_length()) * math.log10(2))
    while Fraction(10) ** e > a:
        e -= 1
    while Fraction(10) ** (e + 1) <= a:
        e += 1
    return e
