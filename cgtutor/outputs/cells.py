"""Cells a spreadsheet opens as text: the CSV outputs (the grade reports, the handouts'
``index.csv``) write every text cell through :func:`csv_cell`, so that no spreadsheet runs a
formula from it, whichever delimiter it splits the line on (OWASP, "CSV injection")."""

from __future__ import annotations

import re

#: Characters that make a spreadsheet read a CSV cell as a formula when one starts it (OWASP,
#: "CSV injection"); a tab or carriage return may be dropped before such a character.
FORMULA_START = frozenset("=+-@\t\r")
#: Characters a spreadsheet may split a line into cells on: the delimiters it offers or guesses
#: (``,``, ``;``, tab, ``|``) and line breaks. A cell is checked at its start and after every
#: one of these (:func:`csv_cell`), so that it is inert whichever a spreadsheet splits on.
SPLIT_CHARS = ",;\t|\r\n"
#: Where a part of a cell (in some spreadsheet's split) starts with a formula character, after
#: spaces and double quotes (a superset of what :func:`csv_cell` changes: the engine tests it
#: first, for speed).
_RISK = re.compile(r'(?:\A|[,;\t|\r\n])[ "]*[=+\-@\t\r]')
_PART_START = re.compile(r'(?:\A|(?<=[,;\t|\r\n]))[ "]*(?=[=+\-@\t\r])')
#: A signed number or list of numbers from a part's start: digits, spaces and ``. , ; / + -``
#: only, a digit among the first characters, up to the end of the cell or to a split character
#: outside that set (tab, ``|``, a line break). A spreadsheet can at most compute with it: no
#: function, reference or link can be written with these characters.
_NUMBERS = re.compile(r"[+-][.,]*[0-9][0-9.,;/ +-]*(?=\Z|[\t|\r\n])")
#: Whether a cell may need :func:`csv_cell` (``None``: it is certainly unchanged).
risky = _RISK.search


def csv_cell(text: str) -> str:
    """A cell as the CSV reports write it, inert in a spreadsheet whichever delimiter it
    splits the line on: wherever a part of the cell starts (the cell's start, and after each
    of :data:`SPLIT_CHARS`) with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return
    (after spaces and double quotes), a ``'`` is put before that character, so that no
    spreadsheet runs it as a formula (``=HYPERLINK(…)``, ``=cmd|' /C calc'!A0``,
    ``-1+cmd|…``, ``@SUM(…)``, and ``x;=cmd…``, which a German spreadsheet splits on ``;``).
    A signed number or list of numbers (``-0.5``, ``-0,521; 0,25``, ``-1/2``), which students
    write and which holds nothing a spreadsheet could run, is left as it is.

    Example
    -------
    >>> csv_cell("=1+1"), csv_cell("-0.5"), csv_cell("-0,5; 1"), csv_cell("-sqrt(2)")
    ("'=1+1", '-0.5', '-0,5; 1', "'-sqrt(2)")
    >>> csv_cell("x;=cmd|' /C calc'!A0;"), csv_cell("a, b"), csv_cell('1,"@SUM(A1)"')
    ("x;'=cmd|' /C calc'!A0;", 'a, b', '1,"\\'@SUM(A1)"')
    """
    if _RISK.search(text) is None:
        return text
    out: list[str] = []
    last = 0
    for m in _PART_START.finditer(text):
        i = m.end()
        if text[i] in "+-" and _NUMBERS.match(text, i):
            continue
        out.append(text[last:i])
        out.append("'")
        last = i
    if not out:
        return text
    out.append(text[last:])
    return "".join(out)
