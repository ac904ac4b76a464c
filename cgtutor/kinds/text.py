"""Numbers and points as the kinds write them in statements and worked solutions.

German uses the decimal comma, so the components of a point are separated by ``;``
(``(0,5; 1)``); English writes ``(0.5, 1)``. Exact numbers are written in full when they
terminate, else as ``p/q``; ``places`` rounds (floats, or a fixed number of places).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from cgtutor.answers import format_number


def num(x: Fraction | float | int, lang: str, places: int | None = None) -> str:
    """A number as text: integers and terminating decimals in full, else ``p/q`` (or rounded
    to ``places``)."""
    return format_number(Fraction(x) if isinstance(x, int) else x, places, lang)


def paren(x: Fraction, lang: str) -> str:
    """A number for a product: negative numbers in parentheses."""
    t = num(x, lang)
    return f"({t})" if x < 0 else t


def point_text(p: Sequence[Fraction | float | int], lang: str, places: int | None = None) -> str:
    """``(0,5; 1)`` in German (the comma is the decimal comma), ``(0.5, 1)`` in English."""
    sep = "; " if lang == "de" else ", "
    return "(" + sep.join(num(c, lang, places) for c in p) + ")"
