"""The answer-key record: one JSON form of an answer key, used by ``key.json``, the JSON
export and ``solve --format json``."""

from __future__ import annotations

import re

#: Version tag of the JSON export (bump on incompatible changes).
from fractions import Fraction
from typing import Any

from cgtutor.answers import fraction_text
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Expected, Number
from cgtutor.records import replace
from cgtutor.sheets.sheet import Exercise


def bands(exp: Expected) -> list[Number]:
    """The absolute tolerance band of each expected value (``Tolerance.band``)."""
    return [exp.tolerance.band(Fraction(v)) for v in exp.values]


def component_text(exp: Expected, i: int, lang: str) -> str:
    """The canonical text of component ``i`` alone (a number, or a word such as ``border``)."""
    one = replace(exp, values=(exp.values[i],), labels=(exp.labels[i],), rows=None)
    return one.text_for((exp.values[i],), lang)


def is_numeric_text(text: str) -> bool:
    """True for a plain number (``-1``, ``0.25``, ``0,25``, ``1/3``)."""
    return re.fullmatch(r"-?\d+([.,]\d+)?(/\d+)?", text.strip()) is not None


def answer_record(exp: Expected) -> dict[str, Any]:
    """The JSON form of an answer key: values (floats), exact values (``"p/q"`` or null),
    labels, shape, canonical texts in both languages, tolerance and its bands.

    Example
    -------
    >>> from cgtutor.answers import Tolerance
    >>> r = answer_record(Expected((Fraction(1, 8),), ("u",), Tolerance.places(2)))
    >>> r["values"], r["exact"], r["canonical"], r["bands"]
    ([0.125], ['1/8'], {'de': '0,13', 'en': '0.13'}, [0.005])
    """
    tol = exp.tolerance
    return {
        "values": [float(v) for v in exp.values],
        "exact": [
            (f"{v.numerator}/{v.denominator}" if v.denominator != 1 else str(v.numerator))
            if isinstance(v, Fraction)
            else None
            for v in exp.values
        ],
        "labels": list(exp.labels),
        "rows": list(exp.rows) if exp.rows else None,
        "choices": list(exp.choices) if exp.choices is not None else None,
        "integer": exp.integer,
        "canonical": {"de": exp.canonical("de"), "en": exp.canonical("en")},
        "components": {
            lang: [component_text(exp, i, lang) for i in range(len(exp.values))]
            for lang in ("de", "en")
        }
        if exp.choices is None
        else None,
        "tolerance": {
            "kind": str(tol.kind),
            "value": fraction_text(tol.value),
            "describe": {"de": tol.describe("de"), "en": tol.describe("en")},
        },
        "bands": [float(b) for b in bands(exp)],
    }


def solution_record(ex: Exercise) -> dict[str, Any]:
    """``solve --format json`` for one exercise: its identity, the answer key as
    :func:`answer_record` writes it (the same shape as ``key.json`` and the JSON export), and
    the worked solution (exact and decimal answer, steps, conventions)."""
    from cgtutor.records import as_dict

    k = get_kind(ex.kind)
    sol = k.explain(ex.params, ex.lang)
    return {
        "id": ex.id,
        "kind": ex.kind,
        "seed": ex.seed,
        "student": ex.student,
        "variant": ex.variant,
        "answer": answer_record(k.key(ex.params)),
        "exact": sol.answer_exact,
        "decimal": sol.answer_decimal,
        "steps": [as_dict(s) for s in sol.steps],
        "conventions": list(sol.conventions),
    }
