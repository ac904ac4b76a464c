"""The fast path for plain numeric answers: :func:`fast_values` reads exactly what
:func:`~cgtutor.answers.parse_answer` reads, and the comparison bounds decide a verdict with
exact integer arithmetic (float keys: a float test with a safety margin, else the exact
:meth:`~cgtutor.answers.Tolerance.accepts`)."""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Any

from cgtutor.answers import MAX_LENGTH, Scalar
from cgtutor.kinds.base import Expected, Kind

__all__ = ["FLOAT_MARGIN", "POW10", "Bound", "accepts", "bound", "fast_capable", "fast_values"]

_TIGHT_COMMA = re.compile(r"[0-9],[0-9]")
#: A number shaped like one with thousands separators (as the grammar's refusal reads it).
_THOUSANDS = re.compile(r"(?<![0-9.,])[1-9][0-9]{0,2}(?:,[0-9]{3})+(?![0-9]|,[0-9])")
#: A number shaped like one with German thousands points (``54.500``, ``1.024``): refused as
#: ambiguous in a German answer (as the grammar's refusal reads it; ``0.125`` is not).
_GERMAN_POINT = re.compile(r"(?<![0-9.,])[1-9][0-9]{0,2}(?:\.[0-9]{3})+(?![0-9eE]|\.[0-9])")
_NUM_DOT = r"[+-]?[0-9]{1,15}(?:\.[0-9]{1,15})?"
_NUM_COMMA = r"[+-]?[0-9]{1,15}(?:[.,][0-9]{1,15})?"
# Separators the grammar reads as "next value": spaces, one ';' or newline, or a comma (a
# comma between digits is a decimal comma in the comma mode, so there it must be followed by
# whitespace: ``1,5,2`` is refused by the parser as ambiguous and never taken here).
_SEP_DOT = r"(?:[ \t]*[,;\n][ \t]*|[ \t]+)"
_SEP_COMMA = r"(?:[ \t]*[;\n][ \t]*|[ \t]*,[ \t]+|[ \t]+)"
_FULL_DOT = re.compile(rf"[ \t]*{_NUM_DOT}(?:{_SEP_DOT}{_NUM_DOT})*[ \t]*\Z")
_FULL_COMMA = re.compile(rf"[ \t]*{_NUM_COMMA}(?:{_SEP_COMMA}{_NUM_COMMA})*[ \t]*\Z")
_TOK_DOT = re.compile(_NUM_DOT)
_TOK_COMMA = re.compile(_NUM_COMMA)
#: ``10**k`` for the decimal places a fast value can have.
POW10 = tuple(10**k for k in range(16))
#: Relative safety margin of the float test for float keys (far above float64 rounding).
FLOAT_MARGIN = 2.0**-40
_SLACK = 2.0**-45  # = answers.FLOAT_SLACK_RELATIVE


def fast_capable(kind: Kind, exp: Expected) -> bool:
    """Whether the answers to a variant of ``kind`` with key ``exp`` may take the fast path:
    numeric values (no choices) and a kind that allows it (:attr:`Kind.fast_parse`)."""
    return exp.choices is None and kind.fast_parse


def fast_values(text: str, n: int, lang: str | None = None) -> list[tuple[int, int, str]] | None:
    """Read a plain numeric answer of exactly ``n`` values, or ``None`` when unsure.

    Accepts only what :func:`~cgtutor.answers.parse_answer` ``(text, expected_count=n)``
    reads to the same ``n`` exact decimals: optionally signed decimals (at most 15 digits on
    each side of the point) separated by spaces, one ``;``, one newline, or a comma; a comma
    between digits makes every such comma a decimal comma (then a separating comma needs a
    space after it). Returns ``(N, k, token)`` per value, the value being ``N / 10**k``.
    ``None`` means "use the full parser", never "wrong": so for digit groups (``54 500``
    with a no-break or a plain space: as many tokens as values is read as the grammar reads
    it, any other count goes to the grammar), German thousands points (``54.500`` with
    ``lang="de"``) and English thousands commas (``16,384`` with ``lang="en"``).

    Example
    -------
    >>> fast_values("0,5; -1,25", 2)
    [(5, 1, '0,5'), (-125, 2, '-1,25')]
    >>> fast_values("1,5", 2) is None
    True
    """
    if (lang == "en" or "." in text) and _THOUSANDS.search(text):
        return None  # 16,384 in English, 1,000 beside 0.5: the grammar decides (refuses)
    if lang == "de" and _GERMAN_POINT.search(text):
        return None  # 54.500 in German: the grammar decides (refused as ambiguous)
    if len(text) > MAX_LENGTH:
        return None
    if _TIGHT_COMMA.search(text):
        if not _FULL_COMMA.match(text):
            return None
        toks = _TOK_COMMA.findall(text)
    else:
        if not _FULL_DOT.match(text):
            return None
        toks = _TOK_DOT.findall(text)
    if len(toks) != n:
        return None
    out = []
    for t in toks:
        i = t.find(".")
        if i < 0:
            i = t.find(",")
        if i < 0:
            out.append((int(t), 0, t))
        else:
            out.append((int(t[:i] + t[i + 1 :]), len(t) - i - 1, t))
    return out


#: A comparison bound: (True, lo_num, lo_den, hi_num, hi_den) for an exact target, or
#: (False, target_float, band_float, target) for a float target.
Bound = tuple[Any, ...]


def bound(target: Any, exp: Expected) -> Bound:
    """The bound of one key (or misconception) value under ``exp``'s tolerance."""
    tol = exp.tolerance
    if isinstance(target, float):
        band = tol.band(Fraction(target))
        return (False, target, float(band), target)
    e = Fraction(target)
    band = tol.band(e)
    lo, hi = e - band, e + band
    return (True, lo.numerator, lo.denominator, hi.numerator, hi.denominator)


def accepts(b: Bound, v: tuple[int, int, str], exp: Expected) -> bool:
    """Whether the fast value ``v`` (from :func:`fast_values`) lies within the bound ``b``."""
    N, k, tok = v
    if b[0]:
        p = POW10[k]
        return bool(b[1] * p <= N * b[2] and N * b[4] <= b[3] * p)
    g = float(tok.replace(",", "."))
    e = b[1]
    ag, ae = abs(g), abs(e)
    rhs = b[2] + _SLACK * (ag if ag > ae else ae)
    d = abs(g - e)
    m = FLOAT_MARGIN * (ag + ae + b[2])
    if d <= rhs - m:
        return True
    if d > rhs + m:
        return False
    return exp.tolerance.accepts(Scalar(g, Fraction(N, POW10[k])), b[3])
