"""Limits: everything an untrusted answer text can make the parser do is bounded by these."""

from __future__ import annotations

from fractions import Fraction

# --------------------------------------------------------------------------------------------
# Limits (everything an untrusted text can make the parser do is bounded by these)
# --------------------------------------------------------------------------------------------

#: Longest answer text accepted (characters), checked before anything else is done.
MAX_LENGTH = 4_000
#: Deepest nesting of parentheses, brackets and roots.
MAX_DEPTH = 16
#: Most digits in one number literal (integer and fractional part together).
MAX_DIGITS = 60
#: Largest |exponent| written in scientific notation (``1e400``).
MAX_EXPONENT = 400
#: Largest |integer exponent| of a power (``2^64``).
MAX_POWER = 64
#: Most values in one answer.
MAX_VALUES = 1_024
#: Largest magnitude of any value or intermediate result (well inside float range).
MAX_MAGNITUDE = Fraction(10) ** 300
#: Smallest magnitude of a non-zero value or intermediate result (no float underflow).
MIN_MAGNITUDE = Fraction(1, 10**300)
#: Exact rationals whose numerator + denominator exceed this many bits are continued with
#: 50-digit decimals instead (bounds the cost of chains of powers like ``((a/b)^64)^64``).
MAX_EXACT_BITS = 4_096
#: Significant digits used for irrational intermediate values (sqrt, pi).
WORKING_DIGITS = 50
#: Largest number of decimal places / significant figures a tolerance may ask for.
MAX_PLACES = 15
#: Relative slack added to a tolerance band when one side is an (inexact) float, so that a
#: float answer key that lies a few ulps off a rounding boundary does not reject a correctly
#: rounded answer: 2^-45 is about 128 ulps of double precision.
FLOAT_SLACK_RELATIVE = Fraction(1, 2**45)
