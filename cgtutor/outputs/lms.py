"""What Moodle XML and GIFT share: the answers a learning platform grades, written as Moodle
reads them.

- **Numbers** are plain decimals with a point (every Moodle reads ``0.666``; a Moodle whose
  language uses a decimal point reads ``0,666`` as 666), rounded to the precision the key's
  tolerance asks for (:func:`lms_places`): the right answer a student sees in review is
  ``0.666``, never ``0.66564023547028``, and no wrong answer is a float's repr
  (``4.800000000000001``). Each answer is offered with the key's band around the rounded
  value; wrong answers that round to the same text are one answer (its feedback names every
  mistake that gives it), one that rounds to the right answer is left out (the right answer
  catches it), and the bands of the others are narrowed so that no two overlap: a rounded
  mistake never gets another mistake's feedback.
- **Words** (the border colour, a colour name, a cube-map face) are short answers accepting
  every spelling the kind reads (:meth:`~cgtutor.kinds.base.Expected.spellings`).
- **The answer format** of a statement is said for the fields a platform shows
  (:func:`lms_answer_format`): one value per field, decimal point, the precision, the words,
  and no promise the platform cannot keep (no fraction: Moodle's numerical field reads none).
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence
from fractions import Fraction

from cgtutor.answers import format_number
from cgtutor.answers.limits import MAX_DIGITS, MAX_PLACES
from cgtutor.answers.numbers import _too_long
from cgtutor.answers.tolerance import Tolerance
from cgtutor.kinds.base import Expected, Kind, Misconception, Number, tr
from cgtutor.outputs.common import plain_decimal
from cgtutor.outputs.feedback import component_wrongs, right_feedback, shared_feedback
from cgtutor.records import Record


class LmsAnswer(Record):
    """One answer of a graded field: its text (a plain decimal or a word), its fraction
    (100 or 0), the tolerance of a number (a plain decimal, else None), the misconception
    codes that give it and the feedback."""

    text: str
    fraction: int
    tolerance: str | None
    codes: tuple[str, ...]
    feedback: str


class LmsField(Record):
    """One graded field: ``numerical`` or ``shortanswer``, and its answers (the right ones
    first)."""

    type: str
    answers: tuple[LmsAnswer, ...]


def lms_places(tol: Tolerance, value: Number) -> int | None:
    """The decimal places a platform's answer is written with: the fewest whose rounding
    error the tolerance's band around ``value`` holds (``places(3)`` → 3), None for a band of
    0 (an exact answer)."""
    if tol.fixed_band is not None:  # places, absolute: the same band for every value
        return _fixed_places(tol)
    return _places_of(tol.band(Fraction(value)))


@functools.lru_cache(maxsize=64)
def _fixed_places(tol: Tolerance) -> int | None:
    """:func:`lms_places` of a tolerance whose band does not depend on the value."""
    return _places_of(tol.band(Fraction(0)))


@functools.lru_cache(maxsize=64)
def _places_of(band: Fraction) -> int | None:
    """The fewest decimal places whose rounding error ``band`` holds (None for 0)."""
    if band <= 0:
        return None
    n, d = band.numerator, band.denominator
    for p in range(MAX_PLACES + 1):
        if d <= 2 * 10**p * n:  # 1 / (2 · 10^p) ≤ n / d, in integers
            return p
    return MAX_PLACES


def _lms(tol: Tolerance, value: Number) -> tuple[Fraction, str]:
    """:func:`lms_value` and :func:`lms_number` of ``value``, its places found once."""
    p = lms_places(tol, value)
    x = Fraction(value) if not isinstance(value, float) else Fraction(repr(value))
    if p is None or x.denominator == 1:
        return x, plain_decimal(x)
    n = _scaled(x, p)  # rounded half away from zero, as format_number writes it
    if n is None:
        raise _too_long()  # format_number's error
    return Fraction(n, 10**p), _scaled_text(n, p)


#: :func:`format_number` writes no number of ``MAX_DIGITS`` digits before the point.
_TEXT_LIMIT = 10**MAX_DIGITS


def lms_value(tol: Tolerance, value: Number) -> Fraction:
    """``value`` rounded as :func:`lms_places` says (exact: a whole number stays whole)."""
    return _lms(tol, value)[0]


def lms_number(tol: Tolerance, value: Number) -> str:
    """The text of :func:`lms_value`: ``0.666``, ``25``, ``-0.05`` (never an exponent)."""
    return _lms(tol, value)[1]


def numerical_field(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], i: int, lang: str
) -> LmsField:
    """The answers of component ``i`` as a number: the right one (rounded, the key's band),
    then each mistake's rounded value that differs from it (see the module docstring).

    Where the tolerance's band is the same for every value (places, absolute) the values
    are rounded to one number of places, and the field is built on the rounded values as
    integers (:func:`_numerical_scaled`); otherwise, and near the longest number a text
    holds, with Fractions (:func:`_numerical_fractions`). Both give the same field
    (tests/test_handouts.py holds them equal)."""
    field = _numerical_scaled(kind, exp, wrong, i, lang)
    return field if field is not None else _numerical_fractions(kind, exp, wrong, i, lang)


def _numerical_scaled(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], i: int, lang: str
) -> LmsField | None:
    """:func:`numerical_field` for a band that does not depend on the value, each rounded
    value ``n / 10^p`` kept as the integer ``n`` (a band of 0, exact answers: whole values
    as themselves); None where the band depends on the value, a value of an exact answer is
    not whole, or one is not finite or too long to write."""
    tol = exp.tolerance
    if tol.fixed_band is None:
        return None
    p = _fixed_places(tol)
    exact = p is None
    if p is None:
        p = 0
    right = _scaled(exp.values[i], p, exact)
    if right is None:
        return None
    groups: dict[int, tuple[str, list[str]]] = {}
    for m in wrong:  # as in _numerical_fractions
        if len(m.values) != len(exp.values) or exp.spellings(i, m.values[i]):
            continue
        v = _scaled(m.values[i], p, exact)
        if v is None:
            return None
        if v == right or tol.accepts_number(m.values[i], exp.values[i]):
            continue
        entry = groups.get(v)
        if entry is None:
            entry = groups[v] = (_scaled_text(v, p), [])
        if m.code not in entry[1]:
            entry[1].append(m.code)
    band = tol.band(Fraction(0))
    bands = dict.fromkeys(groups, band)
    ordered = sorted(groups)
    twice = 2 * 10**p
    for a, b in zip(ordered, ordered[1:]):  # half the distance, (b − a) / (2 · 10^p), in integers
        if (b - a) * band.denominator < twice * band.numerator:
            half = Fraction(b - a, twice)
            bands[a] = min(bands[a], half)
            bands[b] = min(bands[b], half)
    band_text = plain_decimal(band)
    out = [LmsAnswer(_scaled_text(right, p), 100, band_text, (), right_feedback(lang))]
    for v, (text, codes) in groups.items():
        bv = bands[v]
        out.append(
            LmsAnswer(
                text,
                0,
                band_text if bv is band else plain_decimal(bv),
                tuple(codes),
                shared_feedback(kind, codes, lang),
            )
        )
    return LmsField("numerical", tuple(out))


def _scaled(value: Number, p: int, exact: bool = False) -> int | None:
    """``value`` rounded half away from zero to ``p`` places, times ``10^p``, on integers
    (as :func:`format_number` rounds; a float read as its shortest repr); None for a value
    that is not finite, whose text would be too long for :func:`format_number`, or,
    ``exact``, that rounding would change."""
    if type(value) is float:
        if value - value != 0:
            return None
        x = Fraction(repr(value))
        num, den = x.numerator, x.denominator
    elif type(value) is Fraction or type(value) is int:
        num, den = value.numerator, value.denominator
    else:
        return None
    n, rem = divmod(abs(num) * 10**p, den)
    if exact and rem:
        return None
    if 2 * rem >= den:
        n += 1
    if n >= _TEXT_LIMIT:
        return None
    return -n if num < 0 else n


def _scaled_text(n: int, p: int) -> str:
    """The text of ``n / 10^p`` as :func:`lms_number` writes it: a whole number as itself,
    else with ``p`` places (``0.250``)."""
    whole, frac = divmod(abs(n), 10**p)
    sign = "-" if n < 0 else ""
    return f"{sign}{whole}" if not frac else f"{sign}{whole}.{frac:0{p}d}"


def _numerical_fractions(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], i: int, lang: str
) -> LmsField:
    """:func:`numerical_field` with the rounded values as Fractions (any tolerance)."""
    tol = exp.tolerance
    right, right_text = _lms(tol, exp.values[i])
    groups: dict[Fraction, tuple[str, list[str]]] = {}
    for m in wrong:  # grouped by the value a student who makes the mistake and rounds types
        if len(m.values) != len(exp.values) or exp.spellings(i, m.values[i]):
            continue  # another shape; or a word where a number is asked (no field holds it)
        v, v_text = _lms(tol, m.values[i])
        if v == right or tol.accepts_number(m.values[i], exp.values[i]):
            continue  # the key's own answer: the right answer catches it, as in check
        text, codes = groups.setdefault(v, (v_text, []))
        if m.code not in codes:
            codes.append(m.code)
    # each wrong answer's band: the key's, narrowed to half the distance to the nearest other
    # wrong answer (a neighbour in order of size)
    bands = {v: tol.band(v) for v in groups}
    ordered = sorted(groups)
    for a, b in zip(ordered, ordered[1:]):
        half = (b - a) / 2
        bands[a] = min(bands[a], half)
        bands[b] = min(bands[b], half)
    out = [LmsAnswer(right_text, 100, plain_decimal(tol.band(right)), (), right_feedback(lang))]
    for v, (text, codes) in groups.items():
        out.append(
            LmsAnswer(
                text, 0, plain_decimal(bands[v]), tuple(codes), shared_feedback(kind, codes, lang)
            )
        )
    return LmsField("numerical", tuple(out))


def shortanswer_field(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], i: int, lang: str
) -> LmsField:
    """The answers of component ``i`` as a word: every spelling of the right value at 100 %,
    then each mistake's word (or whole number) at 0 % with its feedback."""
    out: list[LmsAnswer] = []
    seen: set[str] = set()
    ok = right_feedback(lang)
    for s in exp.spellings(i, exp.values[i]):
        if s.casefold() not in seen:
            seen.add(s.casefold())
            out.append(LmsAnswer(s, 100, None, (), ok))
    for w in component_wrongs(kind, exp, wrong, i, lang):
        words = exp.spellings(i, w.value)
        if not words:
            x = Fraction(w.value) if not isinstance(w.value, float) else None
            if x is None or x.denominator != 1:
                continue  # a fraction where a word is asked: nobody types it into this field
            words = (str(x.numerator),)
        fb = shared_feedback(kind, w.codes, lang)
        for s in words:
            if s.casefold() not in seen:
                seen.add(s.casefold())
                out.append(LmsAnswer(s, 0, None, w.codes, fb))
    return LmsField("shortanswer", tuple(out))


def lms_field(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], i: int, lang: str
) -> LmsField:
    """The graded field of component ``i``: a word (short answer) or a number."""
    if exp.spellings(i, exp.values[i]):
        return shortanswer_field(kind, exp, wrong, i, lang)
    return numerical_field(kind, exp, wrong, i, lang)


#: A sentence boundary in an answer format ("… 1,500. Werte über 1 …"), not "z. B. 0,1".
_SENTENCE = re.compile(r"(?<![\s(][A-Za-z])\.\s+(?=[A-ZÄÖÜ])")


def lms_answer_format(exp: Expected, lang: str, kind_format: str = "") -> str:
    """The answer format of a question whose fields a platform shows: one value per field,
    numbers with a decimal point rounded as the key's tolerance says (an example written
    so), the words the answer may hold (:meth:`~cgtutor.kinds.base.Expected.word_note`).
    The sentences of the kind's own format after its first (``Werte über 1 nicht
    abschneiden.``) are kept; its first sentence, written for a typed answer (separators,
    decimal commas, fractions), is not."""
    tol = exp.tolerance
    numbers = [i for i, v in enumerate(exp.values) if not exp.spellings(i, v)]
    # the whole numbers by the answer's spec (levels, texel indices) are never asked to
    # decimal places; the others say the key's precision
    decimals = [i for i in numbers if not exp.is_whole(i)]
    wholes = [i for i in numbers if exp.is_whole(i)]
    one = len(exp.values) == 1
    parts = []
    if numbers:
        first = exp.values[(decimals or numbers)[0]]
        places = lms_places(tol, first)
        if places is None or (places == 0 and tol.band(Fraction(first)) < 1):
            parts.append(
                tr(lang, de="eine ganze Zahl, exakt", en="a whole number, exactly")
                if one
                else tr(lang, de="ganze Zahlen, exakt", en="whole numbers, exactly")
            )
        elif not decimals:
            parts.append(
                tr(lang, de="eine ganze Zahl", en="a whole number")
                if one
                else tr(lang, de="ganze Zahlen", en="whole numbers")
            )
        else:
            eg = format_number(Fraction(1, 4), places, "en") if places else "2"
            how = _point_decimals(tol.describe(lang))
            parts.append(
                tr(
                    lang,
                    de=f"{'eine Zahl' if one else 'Zahlen'} mit Dezimalpunkt, {how}, z. B. {eg}",
                    en=f"{'a number' if one else 'numbers'} with a decimal point, {how}, e.g. {eg}",
                )
            )
            if wholes:
                names = ", ".join(exp.labels[i] for i in wholes)
                single = len(wholes) == 1
                de_n = "eine ganze Zahl" if single else "ganze Zahlen"
                en_n = "a whole number" if single else "whole numbers"
                parts.append(tr(lang, de=f"{names} als {de_n}", en=f"{names} as {en_n}"))
    note = exp.word_note(lang)
    if note:
        parts.append(note)
    if one:
        head = tr(lang, de="Antwort: ", en="Answer: ")
    else:
        head = tr(lang, de="Antwort: je Feld ein Wert; ", en="Answer: one value per field; ")
    rest = [_point_decimals(r) for r in _SENTENCE.split(kind_format.strip())[1:]]
    return " ".join([head + "; ".join(parts) + ".", *rest]).strip()


def _point_decimals(text: str) -> str:
    """German decimal commas in a text as points (``±0,01`` → ``±0.01``)."""
    return re.sub(r"(?<=\d),(?=\d)", ".", text)
