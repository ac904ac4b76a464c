"""Numbers and points as the kinds write them in statements and worked solutions, and the
answer's shape as data: how each component of a key is written (:data:`COMPONENT_FORMATS`,
named in :attr:`~cgtutor.kinds.base.Expected.formats`) and how the components are joined
(:data:`LAYOUTS`, :attr:`~cgtutor.kinds.base.Expected.layout`).

German uses the decimal comma, so the components of a point are separated by ``;``
(``(0,5; 1)``); English writes ``(0.5, 1)``. Exact numbers are written in full when they
terminate, else as ``p/q``; ``places`` rounds (floats, or a fixed number of places).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from fractions import Fraction

from cgtutor.answers import canonical_text, format_number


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


# -- the answer's shape ----------------------------------------------------------------------

#: The border colour's index, :data:`cgtutor.math.texture.BORDER` (tests/test_cli.py holds them
#: equal): not imported from there, so that a kind without textures (``check slides#diffus``)
#: does not load the texture mathematics at start-up.
BORDER = -1
#: The word written for the border colour's index (BORDER, −1) in keys.
BORDER_TEXT = {"de": "Rand", "en": "border"}


def index_text(i: int, lang: str) -> str:
    """A texel index, or the border word."""
    return BORDER_TEXT["de" if lang == "de" else "en"] if i == BORDER else str(i)


#: How one component is written: (value, the key's places, language) → text.
ComponentWriter = Callable[[Fraction | float | int, int | None, str], str]


def _number(v: Fraction | float | int, places: int | None, lang: str) -> str:
    return format_number(v, places, lang)


def _whole(v: Fraction | float | int, places: int | None, lang: str) -> str:
    x = Fraction(v)
    return format_number(x, None if x.denominator == 1 else places, lang)


def _index(v: Fraction | float | int, places: int | None, lang: str) -> str:
    return (
        index_text(int(v), lang) if Fraction(v).denominator == 1 else format_number(v, places, lang)
    )


#: The component formats by name: ``number`` (to the key's places), ``whole`` (a whole number
#: without decimals, any other to the places: levels, texel indices), ``index`` (a texel index,
#: the border's −1 as the word ``Rand``/``border``). A kind adds its own words with
#: :func:`register_format` (``face`` in envmap, ``colour`` in texture-mapping).
COMPONENT_FORMATS: dict[str, ComponentWriter] = {
    "number": _number,
    "whole": _whole,
    "index": _index,
}

#: How the components are joined: ``list`` (the grammar's canonical text: ``", "`` or, in
#: German, ``"; "``; with two or more rows, a row's components by spaces and rows by ``"; "``),
#: ``rows`` (spaces within a row, ``"; "`` between rows; no rows: one row), ``pictures``
#: (spaces within a row, `` / `` between rows, top row first; no rows: one row).
LAYOUTS = ("list", "rows", "pictures")


#: The words a student may write for a component's value (the ones keys write first: German,
#: English), or ``()`` where the value is written as a number: value → words.
ComponentWords = Callable[[Fraction | float | int], tuple[str, ...]]
#: The phrase that tells a learning platform's student which words a format takes:
#: language → phrase (e.g. "für die Randfarbe: Rand (oder b)").
ComponentNote = Callable[[str], str]

#: Every spelling of the border colour's index the filtering kinds read (case-insensitive).
BORDER_SPELLINGS = ("Rand", "border", "b", "r")


def _index_words(v: Fraction | float | int) -> tuple[str, ...]:
    return BORDER_SPELLINGS if Fraction(v) == BORDER else ()


def border_note(lang: str) -> str:
    """The border word for a learning platform's statement."""
    return (
        "für die Randfarbe: Rand (oder b)"
        if lang == "de"
        else "border (or b) for the border colour"
    )


#: The words of the formats that have some (:func:`register_format`).
COMPONENT_WORDS: dict[str, ComponentWords] = {"index": _index_words}
#: The phrases saying those words (:data:`COMPONENT_WORDS`).
COMPONENT_NOTES: dict[str, ComponentNote] = {"index": border_note}


def register_format(
    name: str,
    writer: ComponentWriter,
    words: ComponentWords | None = None,
    note: ComponentNote | None = None,
) -> None:
    """Add a component format (a kind's words); a name is given once. ``words`` gives every
    spelling of a value the kind reads (a learning platform's short-answer field accepts
    exactly these, ignoring case: :mod:`cgtutor.outputs.lms`), ``note`` the phrase that says
    them in a statement."""
    if COMPONENT_FORMATS.get(name, writer) is not writer:
        raise ValueError(f"the component format {name!r} exists already")
    COMPONENT_FORMATS[name] = writer
    if words is not None:
        COMPONENT_WORDS[name] = words
    if note is not None:
        COMPONENT_NOTES[name] = note


def component_words(fmt: str, value: Fraction | float | int) -> tuple[str, ...]:
    """The words of ``value`` in format ``fmt`` (:data:`COMPONENT_WORDS`; ``()``: a number)."""
    words = COMPONENT_WORDS.get(fmt)
    return () if words is None else words(value)


def format_notes(formats: Sequence[str] | None, lang: str) -> str:
    """The phrases of the word formats among ``formats``, each once, joined by ``; ``."""
    notes = dict.fromkeys(
        COMPONENT_NOTES[f](lang) for f in dict.fromkeys(formats or ()) if f in COMPONENT_NOTES
    )
    return "; ".join(n for n in notes if n)


def _in_rows(words: Sequence[str], rows: Sequence[int]) -> list[str]:
    out, k = [], 0
    for r in rows:
        out.append(" ".join(words[k : k + r]))
        k += r
    return out


def answer_text(
    values: Sequence[Fraction | float | int],
    formats: Sequence[str] | None,
    layout: str,
    rows: Sequence[int] | None,
    places: int | None,
    lang: str,
) -> str:
    """The text of an answer's ``values``: each component in its format (``formats[k]``;
    ``number`` where none is named), joined as ``layout`` says (:data:`LAYOUTS`)."""
    if formats is None and layout == "list":
        return canonical_text(values, lang=lang, places=places, rows=rows)
    fmts = formats or ()
    words = [
        COMPONENT_FORMATS[fmts[k] if k < len(fmts) else "number"](v, places, lang)
        for k, v in enumerate(values)
    ]
    if layout == "rows":
        return "; ".join(_in_rows(words, rows or (len(words),)))
    if layout == "pictures":
        if not rows or sum(rows) != len(words):
            return " ".join(words)
        return " / ".join(_in_rows(words, rows))
    if not rows or len(rows) < 2:
        return ("; " if lang == "de" else ", ").join(words)
    return "; ".join(_in_rows(words, rows))
