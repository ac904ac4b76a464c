"""Exact square roots of rationals: the one rule that the math modules and the kinds share.

A square root is rational only when numerator and denominator (in lowest terms) are both
perfect squares; :func:`rational_sqrt` tests that with integer square roots, exactly.

Negative input: a negative number has no real square root, so it has no rational one either,
and :func:`rational_sqrt` answers None, as it does for an irrational root. Callers for which a
negative radicand is an error (it cannot occur in their formula) say so themselves
(:func:`cgtutor.math.envmap.sqrt_number` raises :class:`~cgtutor.errors.DomainError`).
"""

from __future__ import annotations

import math
from fractions import Fraction

__all__ = ["rational_sqrt"]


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
