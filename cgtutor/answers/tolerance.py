"""Tolerances: how close an answer must be to the key (places, absolute, relative)."""

from __future__ import annotations

import math
from enum import StrEnum
from fractions import Fraction
from typing import ClassVar

from cgtutor.answers.limits import FLOAT_SLACK_RELATIVE, MAX_PLACES
from cgtutor.answers.numbers import _exact_of, _floor_log10, _plain_decimal
from cgtutor.answers.values import Language, Scalar, _lang
from cgtutor.errors import DomainError
from cgtutor.records import Record

# --------------------------------------------------------------------------------------------
# Tolerances
# --------------------------------------------------------------------------------------------


def _to_float(x: object) -> float:
    """``float(x)``, quicker for the usual types: int / int is correctly rounded, as float()
    of a Fraction is (and raises OverflowError past the float range, as it does)."""
    if type(x) is float:
        return x
    if type(x) is Fraction:
        return x.numerator / x.denominator
    return float(x)  # type: ignore[arg-type]  # an int, or what float() refuses


class ToleranceKind(StrEnum):
    """How close an answer must be to the key."""

    ABSOLUTE = "absolute"  #: |given − expected| ≤ value
    RELATIVE = "relative"  #: |given − expected| ≤ value · |expected|
    PLACES = "places"  #: correctly rounded to ``value`` decimal places
    SIGNIFICANT = "significant"  #: correctly rounded to ``value`` significant figures


class Tolerance(Record):
    """An accepted precision. Build with :meth:`places`, :meth:`significant`,
    :meth:`absolute` or :meth:`relative`.

    A correctly rounded answer to the stated precision passes: for ``places(p)`` the band is
    ``|given − expected| ≤ ½·10^−p`` (inclusive, so both roundings of an exact tie pass); for
    ``significant(n)`` it is ``½·10^(e−n+1)`` with ``10^e ≤ |expected| < 10^(e+1)``. The
    comparison is exact (``Fraction``); when the key or the answer is an inexact float, a slack
    of ``FLOAT_SLACK_RELATIVE · max(|given|, |expected|)`` is added.

    Example
    -------
    >>> from cgtutor.answers import parse_answer
    >>> Tolerance.places(2).accepts(parse_answer("0.71").values[0], 0.7071067811865476)
    True
    >>> Tolerance.places(2).describe("de")
    'auf 2 Nachkommastellen'
    """

    kind: ToleranceKind
    value: Fraction
    #: Set per instance in ``__post_init__`` (the float decision's band for places and
    #: absolute tolerances, the factor of a relative one); not fields.
    _fband: ClassVar[float | None] = None
    _frel: ClassVar[float | None] = None
    _xband: ClassVar[float | None] = None

    def __post_init__(self) -> None:
        kind = ToleranceKind(self.kind)
        value = _exact_of(self.value, "A tolerance")
        if value < 0:
            raise DomainError("A tolerance cannot be negative.")
        if kind in (ToleranceKind.PLACES, ToleranceKind.SIGNIFICANT):
            if value.denominator != 1 or value > MAX_PLACES:
                raise DomainError(f"Decimal places must be a whole number from 0 to {MAX_PLACES}.")
            if kind is ToleranceKind.SIGNIFICANT and value < 1:
                raise DomainError("At least one significant figure is needed.")
        object.__setattr__(self, "kind", kind)
        object.__setattr__(self, "value", value)
        # the float decision's constants, computed once (not fields: equality and hashing
        # still compare kind and value only)
        if kind is ToleranceKind.PLACES:
            fband: float | None = 0.5 * 10.0 ** -int(value)
        elif kind is ToleranceKind.ABSOLUTE:
            fband = float(value)
        else:
            fband = None
        object.__setattr__(self, "_fband", fband)
        object.__setattr__(self, "_frel", float(value) if kind is ToleranceKind.RELATIVE else None)
        # the band as float(band(...)) gives it, where it does not depend on the value
        xband = float(self.band(Fraction(0))) if fband is not None else None
        object.__setattr__(self, "_xband", xband)

    @classmethod
    def places(cls, n: int) -> Tolerance:
        """Correctly rounded to ``n`` decimal places (0 ≤ n ≤ MAX_PLACES)."""
        return cls(ToleranceKind.PLACES, Fraction(n))

    @classmethod
    def significant(cls, n: int) -> Tolerance:
        """Correctly rounded to ``n`` significant figures (1 ≤ n ≤ MAX_PLACES)."""
        return cls(ToleranceKind.SIGNIFICANT, Fraction(n))

    @classmethod
    def absolute(cls, x: float | Fraction | int | str) -> Tolerance:
        """Within ``x`` of the key (``absolute(0)``: exactly equal, e.g. integers)."""
        return cls(ToleranceKind.ABSOLUTE, _exact_of(x, "A tolerance"))

    @classmethod
    def relative(cls, x: float | Fraction | int | str) -> Tolerance:
        """Within ``x·|expected|`` of the key (``relative("0.01")``: 1 %)."""
        return cls(ToleranceKind.RELATIVE, _exact_of(x, "A tolerance"))

    def band(self, expected: Fraction) -> Fraction:
        """The accepted half-width around ``expected`` (without float slack)."""
        k, v = self.kind, self.value
        if k is ToleranceKind.ABSOLUTE:
            return v
        if k is ToleranceKind.RELATIVE:
            return v * abs(expected)
        if k is ToleranceKind.PLACES:
            return Fraction(1, 2 * 10 ** int(v))
        a = abs(expected)
        if not a:
            return Fraction(0)
        e = _floor_log10(a)
        return Fraction(1, 2) * Fraction(10) ** (e - int(v) + 1)

    @property
    def fixed_band(self) -> float | None:
        """``float(self.band(...))`` where the band does not depend on the value (places,
        absolute), else None."""
        return self._xband

    def float_band(self, expected: float) -> float:
        """``float(self.band(Fraction(expected)))``, the same float, without the fractions
        where the band does not depend on the value (places, absolute): for generators that
        compare many answers by float margins."""
        xband = self._xband
        return xband if xband is not None else float(self.band(Fraction(expected)))

    def accepts(
        self, given: Scalar | float | Fraction | int, expected: float | Fraction | int
    ) -> bool:
        """True when ``given`` is within this tolerance of ``expected``.

        Raises DomainError for a non-finite ``expected`` (an answer-key bug).
        """
        fband, frel = self._fband, self._frel
        if fband == 0.0:  # exactly equal (indices, counts): two exact values decide by ==
            x = given.exact if isinstance(given, Scalar) else given
            tx, te = type(x), type(expected)
            if (tx is int or tx is Fraction) and (te is int or te is Fraction):
                return x == expected
        # The float decision (inlined: a hot path): the verdict when floats decide it for
        # sure, the distance more than a relative 1e-9 (plus 1e-12 of the magnitudes) away
        # from the band's edge, far beyond any rounding of the floats involved; near the
        # edge, and for significant figures, the exact comparison below decides.
        if fband is not None or frel is not None:
            g = given.value if isinstance(given, Scalar) else given
            try:
                gf = g if type(g) is float else _to_float(g)
                ef = expected if type(expected) is float else _to_float(expected)
            except (OverflowError, TypeError, ValueError):
                gf = ef = math.inf
            if gf - gf == 0 and ef - ef == 0:  # both finite
                if fband is None:
                    fband = (frel or 0.0) * abs(ef)
                d = abs(gf - ef)
                margin = 1e-9 * fband + 1e-12 * max(abs(gf), abs(ef))
                if d > fband + margin:
                    return False
                if d < fband - margin:
                    return True
        exact_e = not isinstance(expected, float)
        e = expected if type(expected) is Fraction else _exact_of(expected, "An expected value")
        if isinstance(given, Scalar):
            exact_g = given.exact is not None
            g = given.exact if given.exact is not None else _exact_of(given.value, "An answer")
        else:
            exact_g = not isinstance(given, float)
            g = given if type(given) is Fraction else _exact_of(given, "An answer")
        band = self.band(e)
        if not (exact_e and exact_g):
            band += FLOAT_SLACK_RELATIVE * max(abs(e), abs(g))
        return abs(g - e) <= band

    def accepts_number(
        self, given: float | Fraction | int, expected: float | Fraction | int
    ) -> bool:
        """:meth:`accepts` for two plain numbers (a float counts as inexact)."""
        return self.accepts(given, expected)

    def canonical_places(self) -> int | None:
        """Decimal places for writing a key so that this tolerance accepts it: ``p`` for
        ``places(p)``, the fewest places whose rounding error fits an absolute tolerance, and
        ``None`` (full precision) for relative and significant tolerances."""
        k, v = self.kind, self.value
        if k is ToleranceKind.PLACES:
            return int(v)
        if k is ToleranceKind.ABSOLUTE:
            if v == 0:
                return None
            for p in range(MAX_PLACES + 1):
                if Fraction(1, 2 * 10**p) <= v:
                    return p
        return None

    def describe(self, lang: Language | str = Language.DE) -> str:
        """The precision in words: "auf 2 Nachkommastellen" / "to 2 decimal places"."""
        de = _lang(lang) is Language.DE
        k, v = self.kind, self.value
        n = int(v) if v.denominator == 1 else 0
        if k is ToleranceKind.PLACES:
            if n == 0:
                return "auf ganze Zahlen gerundet" if de else "rounded to whole numbers"
            if de:
                return f"auf {n} Nachkommastelle{'n' if n != 1 else ''}"
            return f"to {n} decimal place{'s' if n != 1 else ''}"
        if k is ToleranceKind.SIGNIFICANT:
            if de:
                return f"auf {n} signifikante Stelle{'n' if n != 1 else ''}"
            return f"to {n} significant figure{'s' if n != 1 else ''}"
        if k is ToleranceKind.ABSOLUTE:
            if v == 0:
                return "exakt" if de else "exactly"
            txt = _plain_decimal(v, Language.DE if de else Language.EN)
            return f"mit einer Toleranz von ±{txt}" if de else f"within ±{txt}"
        txt = _plain_decimal(v * 100, Language.DE if de else Language.EN)
        return f"mit einer relativen Toleranz von {txt} %" if de else f"within {txt} % (relative)"


#: The default precision of answers: correctly rounded to 2 decimal places.
DEFAULT_TOLERANCE = Tolerance.places(2)
