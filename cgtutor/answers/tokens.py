"""Answers written with words and whole numbers (texel indices, ``border``, colour names).

The number grammar (:func:`~cgtutor.answers.parse_answer`) reads each numeric token; words
are the caller's (a kind passes a function that maps a word to its value).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from fractions import Fraction

from cgtutor.answers import MAX_LENGTH, Answer, Scalar, parse_answer, visible
from cgtutor.errors import AnswerFormatError

_TOKEN = re.compile(r"[^\s,;/\[\]()]+")
_ROW_SPLIT = re.compile(r"[;\n]|\s/\s")
#: A short whole number in ASCII digits: what the grammar reads as itself (its limits are far)
_SHORT_INT = re.compile(r"[+-]?[0-9]{1,9}")


def parse_tokens(
    text: str,
    word: Callable[[str], int | None],
    *,
    numbers: bool = True,
    unknown: str = "a texel index or the word 'border'",
    unknown_de: str = "kein Texelindex und nicht das Wort „Rand“ (oder „border“)",
) -> Answer:
    """Read an answer of whitespace/comma/semicolon-separated tokens.

    ``word(token)`` maps a word (casefolded) to its value or returns None; other tokens must be
    one whole number read with :func:`~cgtutor.answers.parse_answer` (when ``numbers``).
    Rows are separated by ``;``, new lines or `` / ``. An unknown token is reported as
    "'x' is not {unknown}" / "'x' ist {unknown_de}" (so ``unknown_de`` is negated:
    "kein Farbname"); every error carries both texts (``AnswerFormatError.localized``).

    Raises
    ------
    AnswerFormatError
        For a token that is neither a known word nor a whole number.
    """
    if not isinstance(text, str):
        raise TypeError("an answer must be a str")
    if len(text) > MAX_LENGTH:
        raise AnswerFormatError(
            f"The answer is longer than {MAX_LENGTH:,} characters.",
            None,
            text[:80],
            message_de=f"Die Antwort ist länger als {MAX_LENGTH:,} Zeichen.".replace(",", "."),
        )
    values: list[Scalar] = []
    for m in _TOKEN.finditer(text):
        tok = m.group()
        w = word(tok.casefold())
        if w is not None:
            values.append(Scalar(float(w), Fraction(w)))
            continue
        at, bei = f"at character {m.start() + 1}", f"bei Zeichen {m.start() + 1}"
        shown = visible(tok[:20])  # echoed: a control character is written as an escape
        if numbers and _SHORT_INT.fullmatch(tok):
            q = Fraction(int(tok))
            values.append(Scalar(float(q), q))
            continue
        if not numbers or tok.isalpha():
            raise AnswerFormatError(
                f"{at}: '{shown}' is not {unknown}.",
                m.start(),
                text,
                message_de=f"{bei}: „{shown}“ ist {unknown_de}.",
            )
        try:
            ans = parse_answer(tok, decimal_comma=False, expected_count=1)
        except AnswerFormatError as e:
            raise AnswerFormatError(
                f"{at}: '{shown}': {e}",
                m.start(),
                text,
                message_de=f"{bei}: „{shown}“: {e.localized('de')}",
            ) from None
        ex = ans.values[0].exact if len(ans.values) == 1 else None
        if ex is None or ex.denominator != 1:
            raise AnswerFormatError(
                f"{at}: '{shown}' is not a whole number (a texel index) or the word 'border'.",
                m.start(),
                text,
                message_de=f"{bei}: „{shown}“ ist weder eine ganze Zahl (ein Texelindex) noch "
                "das Wort „Rand“ (oder „border“).",
            )
        values.append(Scalar(float(ex), ex))
    if not values:
        raise AnswerFormatError("The answer is empty.", 0, text, message_de="Die Antwort ist leer.")
    lens = [len(_TOKEN.findall(part)) for part in _ROW_SPLIT.split(text)]
    lens = [n for n in lens if n]
    rows = tuple(lens) if len(lens) >= 2 and sum(lens) == len(values) else None
    return Answer(values=tuple(values), rows=rows, text=text)
