"""Students' answers: the grammar that reads them, the values, tolerances, and number writing.

The text of an answer is untrusted: :mod:`cgtutor.answers.grammar` reads it with a grammar of
its own (never ``eval``/``sympify``). The public names are re-exported here.
"""

from __future__ import annotations

from cgtutor.answers.grammar import parse_answer, parse_choice, parse_int, visible
from cgtutor.answers.limits import (
    FLOAT_SLACK_RELATIVE,
    MAX_DEPTH,
    MAX_DIGITS,
    MAX_EXACT_BITS,
    MAX_EXPONENT,
    MAX_LENGTH,
    MAX_MAGNITUDE,
    MAX_PLACES,
    MAX_POWER,
    MAX_VALUES,
    MIN_MAGNITUDE,
    WORKING_DIGITS,
)
from cgtutor.answers.numbers import (
    canonical_text,
    format_number,
    fraction_tex,
    fraction_text,
    is_terminating,
)
from cgtutor.answers.tolerance import DEFAULT_TOLERANCE, Tolerance, ToleranceKind
from cgtutor.answers.values import Answer, Language, Scalar

__all__ = [
    "MAX_EXACT_BITS",
    "WORKING_DIGITS",
    "is_terminating",
    "DEFAULT_TOLERANCE",
    "FLOAT_SLACK_RELATIVE",
    "MAX_DEPTH",
    "MAX_DIGITS",
    "MAX_EXPONENT",
    "MAX_LENGTH",
    "MAX_MAGNITUDE",
    "MAX_PLACES",
    "MAX_POWER",
    "MAX_VALUES",
    "MIN_MAGNITUDE",
    "Answer",
    "Language",
    "Scalar",
    "Tolerance",
    "ToleranceKind",
    "canonical_text",
    "format_number",
    "fraction_tex",
    "fraction_text",
    "parse_answer",
    "parse_choice",
    "parse_int",
    "visible",
]
