"""Exact arithmetic of the references: Fractions of the binary values of float inputs, and
Decimals to :data:`EXACT_DIGITS` significant digits for square roots, logarithms and exponentials.
"""

from __future__ import annotations

from collections.abc import Sequence
from decimal import Context, Decimal
from fractions import Fraction

#: Significant digits of the decimal square roots, logarithms and exponentials of the exact
#: references (the rational parts are exact).
EXACT_DIGITS = 40


def _ctx() -> Context:
    return Context(prec=EXACT_DIGITS)


def _dec(q: Fraction) -> Decimal:
    return _ctx().divide(Decimal(q.numerator), Decimal(q.denominator))


def _dsqrt(q: Fraction) -> Decimal:
    return _ctx().sqrt(_dec(q))


def _fr(x: float) -> Fraction:
    return Fraction(float(x))


def _fvec(v: Sequence[float]) -> list[Fraction]:
    return [Fraction(float(c)) for c in v]


def _fdot(a: Sequence[Fraction], b: Sequence[Fraction]) -> Fraction:
    return sum((x * y for x, y in zip(a, b)), Fraction(0))


#: References below this magnitude are taken as 0 (far below float64's smallest subnormal;
#: keeps the rationals small).
NEGLIGIBLE = Decimal("1e-400")


def _tidy(d: Decimal) -> Fraction:
    return Fraction(0) if abs(d) < NEGLIGIBLE else Fraction(d)


def _power_dec(x: Decimal, m: float) -> Decimal:
    if x <= 0:
        return Decimal(0)
    if m == 0:
        return Decimal(1)
    c = _ctx()
    p = c.exp(c.multiply(Decimal(m), c.ln(x)))
    return Decimal(0) if p < NEGLIGIBLE else p
