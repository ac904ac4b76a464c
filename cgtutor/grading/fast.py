"""The fast path for plain numeric answers: :func:`fast_values` and :func:`fast_scalars` read
exactly what :func:`~cgtutor.answers.parse_answer` reads, and the comparison bounds decide a
verdict with exact integer arithmetic (float keys: a float test with a safety margin, else the
exact :meth:`~cgtutor.answers.Tolerance.accepts`)."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from cgtutor.answers import MAX_LENGTH, Scalar
from cgtutor.kinds.base import Expected, Kind

__all__ = [
    "FLOAT_MARGIN",
    "POW10",
    "ROOT_CACHE",
    "TOKEN_CACHE",
    "Bound",
    "FastValue",
    "accepts",
    "accepts_value",
    "accepts_values",
    "bound",
    "fast_capable",
    "fast_scalars",
    "fast_values",
    "float_interval",
]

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
# fast_scalars also reads a fraction of whole numbers (3/4) and a root of a whole number with
# an optional whole factor and divisor (2√3, √2/2, -3√5/7): each is one value of the grammar
# whatever surrounds it (no comma, no point, no space inside; a slash without spaces is a
# division, docs/conventions.md), and none of them changes how the commas are read.
_RATIO = r"[0-9]{1,15}/[0-9]{1,15}"
_ROOT = r"[0-9]{0,15}√[0-9]{1,15}(?:/[0-9]{1,15})?"
_VAL_DOT = rf"[+-]?(?:{_ROOT}|{_RATIO}|[0-9]{{1,15}}(?:\.[0-9]{{1,15}})?)"
_VAL_COMMA = rf"[+-]?(?:{_ROOT}|{_RATIO}|[0-9]{{1,15}}(?:[.,][0-9]{{1,15}})?)"
_VFULL_DOT = re.compile(rf"[ \t]*{_VAL_DOT}(?:{_SEP_DOT}{_VAL_DOT})*[ \t]*\Z")
_VFULL_COMMA = re.compile(rf"[ \t]*{_VAL_COMMA}(?:{_SEP_COMMA}{_VAL_COMMA})*[ \t]*\Z")
_VTOK_DOT = re.compile(_VAL_DOT)
_VTOK_COMMA = re.compile(_VAL_COMMA)
#: Roots read by the grammar and kept (their float is the grammar's own: 50 digits, rounded
#: once); the oldest is dropped beyond this many, so memory stays bounded.
ROOT_CACHE = 4096
_roots: dict[str, Scalar | None] = {}
#: Values read and kept, by their text (roots, fractions, decimals): a token's value does not
#: depend on what surrounds it, and a class writes the same numbers again and again. The
#: cache is emptied when it holds this many (dropping the oldest one by one would cost a
#: scan of the dict each time), so memory stays bounded; the roots stay in theirs.
TOKEN_CACHE = 16384
_tokens: dict[str, FastValue | None] = {}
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
    if not _pre_screen(text, lang):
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


#: One value read by :func:`fast_scalars`: ``(N, D, scalar)``, the value being ``N / D`` for a
#: rational, or ``(None, None, scalar)`` for an irrational (a root: the grammar's float).
FastValue = tuple[int | None, int | None, Scalar]


def _pre_screen(text: str, lang: str | None) -> bool:
    """False for the texts the grammar must decide (refusals of thousands separators and
    German thousands points, over-long texts). Each pattern needs its mark (a comma, a
    point), so a text without it is not searched."""
    if len(text) > MAX_LENGTH:
        return False
    point = "." in text
    if (lang == "en" or point) and "," in text and _THOUSANDS.search(text):
        return False  # 16,384 in English, 1,000 beside 0.5: the grammar decides (refuses)
    return not (lang == "de" and point and _GERMAN_POINT.search(text))  # 54.500 in German


#: Up to this many values, an answer is matched and cut into its values by one pattern made
#: for that count (:func:`_values_pattern`); longer ones by the general pattern and a scan.
_COUNTED = 24
_counted: dict[tuple[int, bool], re.Pattern[str]] = {}


def _values_pattern(n: int, comma: bool) -> re.Pattern[str]:
    """The pattern of exactly ``n`` values (1 ≤ n ≤ :data:`_COUNTED`), one group each: the
    general pattern (``_VFULL_*``) with its repetition written out, so it accepts the same
    texts of n values and its groups are the tokens ``_VTOK_*`` finds in them."""
    got = _counted.get((n, comma))
    if got is None:
        val, sep = (_VAL_COMMA, _SEP_COMMA) if comma else (_VAL_DOT, _SEP_DOT)
        got = re.compile(rf"[ \t]*({val})" + rf"(?:{sep})({val})" * (n - 1) + r"[ \t]*\Z")
        _counted[(n, comma)] = got
    return got


def _root(tok: str, lang: str | None) -> Scalar | None:
    """The grammar's value of one root token (None when it refuses it: a division by 0)."""
    hit = _roots.get(tok, False)
    if hit is not False:
        return hit  # type: ignore[return-value]
    from cgtutor.answers import parse_answer
    from cgtutor.errors import AnswerFormatError

    try:
        ans = parse_answer(tok, expected_count=1, lang=lang)
        got: Scalar | None = ans.values[0] if len(ans.values) == 1 else None
    except AnswerFormatError:
        got = None
    if len(_roots) >= ROOT_CACHE:
        del _roots[next(iter(_roots))]
    _roots[tok] = got
    return got


def fast_scalars(text: str, n: int, lang: str | None = None) -> list[FastValue] | None:
    """Read an answer of exactly ``n`` values written as decimals (as :func:`fast_values`
    reads them), fractions of whole numbers (``3/4``) or roots of whole numbers (``2√3``,
    ``√2/2``), or ``None`` when unsure (then the full grammar decides).

    Each value is exactly what :func:`~cgtutor.answers.parse_answer` ``(text,
    expected_count=n, lang=lang)`` reads: a decimal or a fraction exact (``N / D``), a root
    with the grammar's own float (the token is read by the grammar, and remembered).

    Example
    -------
    >>> [(N, D) for N, D, _ in fast_scalars("0,5; 3/4; -2", 3)]
    [(5, 10), (3, 4), (-2, 1)]
    >>> fast_scalars("√2/2", 1)[0][2].value
    0.7071067811865476
    """
    if not _pre_screen(text, lang):
        return None
    comma = "," in text and _TIGHT_COMMA.search(text) is not None
    toks: Sequence[str]
    if 0 < n <= _COUNTED:
        m = _values_pattern(n, comma).match(text)
        if m is None:
            return None
        toks = m.groups()
    else:
        if not (_VFULL_COMMA if comma else _VFULL_DOT).match(text):
            return None
        toks = (_VTOK_COMMA if comma else _VTOK_DOT).findall(text)
        if len(toks) != n:
            return None
    out: list[FastValue] = []
    for t in toks:
        hit = _tokens.get(t, False)
        if hit is None:
            return None  # a division by zero: the grammar says so
        if hit is not False:
            out.append(hit)  # type: ignore[arg-type]
            continue
        got = _token(t, lang)
        if len(_tokens) >= TOKEN_CACHE:
            _tokens.clear()
        _tokens[t] = got
        if got is None:
            return None
        out.append(got)
    return out


def _token(t: str, lang: str | None) -> FastValue | None:
    """One token's value (a root, a fraction or a decimal), None when the grammar refuses it
    (a division by zero)."""
    if "√" in t:
        sc = _root(t, lang)
        if sc is None:
            return None
        if sc.exact is not None:
            return (sc.exact.numerator, sc.exact.denominator, sc)
        return (None, None, sc)
    i = t.find("/")
    if i >= 0:
        den = int(t[i + 1 :])
        if den == 0:
            return None  # a division by zero: the grammar says so
        num = int(t[:i])
        places: int | None = None  # an expression states no precision
    else:
        i = t.find(".")
        if i < 0:
            i = t.find(",")
        if i < 0:
            num, den, places = int(t), 1, 0
        else:
            places = len(t) - i - 1  # as typed: 0.500 has 3
            num, den = int(t[:i] + t[i + 1 :]), POW10[places]
    # int / int is correctly rounded, as float() of the Fraction is
    return (num, den, Scalar(num / den if num else 0.0, Fraction(num, den), places))


#: A comparison bound: (True, lo_num, lo_den, hi_num, hi_den, target) for an exact target, or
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
    return (True, lo.numerator, lo.denominator, hi.numerator, hi.denominator, target)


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


def accepts_values(bounds: list[Bound], vals: list[FastValue], exp: Expected) -> tuple[bool, ...]:
    """:func:`accepts_value` of each value against its bound, in one loop (the rational
    value against an exact bound, the usual case, decided here in integers)."""
    out = []
    for b, v in zip(bounds, vals):
        N, D = v[0], v[1]
        if b[0] and N is not None and D is not None:
            out.append(b[1] * D <= N * b[2] and N * b[4] <= b[3] * D)
        else:
            out.append(accepts_value(b, v, exp))
    return tuple(out)


def accepts_value(b: Bound, v: FastValue, exp: Expected) -> bool:
    """Whether the value ``v`` (from :func:`fast_scalars`) lies within the bound ``b``: the
    same decision as :meth:`~cgtutor.answers.Tolerance.accepts` of its scalar."""
    N, D, sc = v
    if N is None or D is None:  # an irrational answer: the tolerance's own test
        return exp.tolerance.accepts(sc, b[5] if b[0] else b[3])
    if b[0]:
        return bool(b[1] * D <= N * b[2] and N * b[4] <= b[3] * D)
    g = sc.value
    e = b[1]
    ag, ae = abs(g), abs(e)
    rhs = b[2] + _SLACK * (ag if ag > ae else ae)
    d = abs(g - e)
    m = FLOAT_MARGIN * (ag + ae + b[2])
    if d <= rhs - m:
        return True
    if d > rhs + m:
        return False
    return exp.tolerance.accepts(sc, b[3])


#: How far :func:`float_interval` widens a bound: relatively, and absolutely (far beyond the
#: float slack of :meth:`~cgtutor.answers.Tolerance.accepts`, 2**-45 of the magnitudes).
_WIDEN = 2.0**-20
_WIDEN_ABS = 2.0**-40


def float_interval(target: Any, exp: Expected) -> tuple[float, float]:
    """A float interval that holds every answer value the bound of ``target`` accepts
    (:func:`accepts_value`), rational or not: a quick pre-test, never a verdict. A value
    outside it is surely refused; one inside is decided by :func:`accepts_value`.

    Why it holds: float rounding is monotone, so a rational within the exact bound rounds
    into the rounded bound; an irrational answer's float is accepted within the band plus a
    slack of 2**-45 of the larger magnitude, which for any accepted value is at most
    2**-45 · (2·|target| + 2·band + 1), far inside the widening.

    Example
    -------
    >>> from cgtutor.kinds.base import Expected
    >>> from cgtutor.answers import Tolerance
    >>> exp = Expected(values=(Fraction(1, 4),), labels=("x",), tolerance=Tolerance.places(2))
    >>> lo, hi = float_interval(Fraction(1, 4), exp)
    >>> lo < 0.245 < 0.255 < hi < 0.2551
    True
    """
    try:
        e = float(target)
        b = float(exp.tolerance.band(Fraction(target)))
    except OverflowError:
        return -math.inf, math.inf
    w = b * (1 + _WIDEN) + _WIDEN * (abs(e) + b) + _WIDEN_ABS
    return e - w, e + w
