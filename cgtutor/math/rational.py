"""Exact square roots of rationals, and exact sums of products on integers: the rules that the
math modules and the kinds share.

A square root is rational only when numerator and denominator (in lowest terms) are both
perfect squares; :func:`rational_sqrt` tests that with integer square roots, exactly.

Negative input: a negative number has no real square root, so it has no rational one either,
and :func:`rational_sqrt` answers None, as it does for an irrational root. Callers for which a
negative radicand is an error (it cannot occur in their formula) say so themselves
(:func:`cgtutor.math.envmap.sqrt_number` raises :class:`~cgtutor.errors.DomainError`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

__all__ = ["EXACT_TYPES", "as_exact", "rational_sqrt", "sum_of_products"]


def rational_sqrt(q: Fraction | int) -> Fraction | None:
    """√q when q ≥ 0 is the square of a rational, else None (also for q < 0).

    >>> rational_sqrt(Fraction(9, 4)), rational_sqrt(Fraction(2)), rational_sqrt(-4)
    (Fraction(3, 2), None, None)
    """
    q = Fraction(q)
    if q < 0:
        return None
    a, b = math.isqrt(q.numerator), math.isqrt(q.denominator)
    return Fraction(a, b) if a * a == q.numerator and b * b == q.denominator else None


#: The exact number types (a value of another, a float, is taken at its exact value).
EXACT_TYPES = (int, Fraction)


def as_exact(x: Fraction | float | int) -> Fraction | int:
    """x itself when it is exact (an int or a Fraction), else its exact value (a float's
    binary value)."""
    return x if type(x) in EXACT_TYPES else Fraction(x)  # type: ignore[return-value]


def sum_of_products(a: Sequence[Fraction | int], b: Sequence[Fraction | int]) -> Fraction:
    """Σ a_i·b_i for exact numbers, on integers: one common denominator and one reduction at
    the end, where Fraction arithmetic would reduce after every product and every sum."""
    num, den = 0, 1
    for x, y in zip(a, b):
        pn, pd = x.numerator * y.numerator, x.denominator * y.denominator
        if pd == den:
            num += pn
        else:
            num, den = num * pd + pn * den, den * pd
    return Fraction(num, den)
