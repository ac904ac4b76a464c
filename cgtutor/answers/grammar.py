"""The answer grammar: a hand-written tokenizer and recursive-descent parser.

Students type answers in a terminal or in a CSV column: the text is **untrusted**. It is read
by a hand-written tokenizer and recursive-descent parser whose grammar accepts only what
answers need (docs/conventions.md §9: ``sympify``/``parse_expr``/``eval`` are never used). Every
rational value is kept exact as a :class:`fractions.Fraction` (``0.29`` is ``29/100``, never a
float first: docs/conventions.md §5 "Decimal input"); irrational values (``sqrt(2)``, ``pi``) are
computed with 50 significant digits and rounded once to a float.

Grammar (whitespace is space, tab, U+00A0, U+202F, U+2009; positions are 0-based offsets in
the NFC-normalised text, messages count characters from 1)::

    answer  := row (ROWSEP row)*            ROWSEP: ';'  newline  ' / ' (see below)
    row     := expr ((',' | whitespace) expr)*
    expr    := term (('+' | '-') term)*
    term    := unary (('*' | '·' | '×' | '⋅' | '/' | '÷') unary)*
    unary   := ['+' | '-'] implicit         (one sign; '−' U+2212 and '–' U+2013 are minus)
    implicit:= NUMBER (root | constant)+    (no space between: 2√3, 2pi, 2sqrt(3))
             | power
    power   := atom [('^' | '**') INTEGER]  (|INTEGER| <= 64, optionally signed or in parens)
    atom    := NUMBER | 'pi' | 'π' | '√' atom | 'sqrt' '(' expr ')'
             | '(' answer ')' | '[' answer ']'
    NUMBER  := digits ['.' digits] [('e'|'E') ['+'|'-'] digits]   (also '.5', '5.';
               with a decimal comma: digits ',' digits)

A parenthesised or bracketed list of several values is a vector; it cannot take part in
arithmetic. Rules that decide between readings:

* **Signs in whitespace-separated lists** (as in MATLAB): a ``+``/``-`` with whitespace before
  it and none after it starts a new value, so ``1 -2 3`` is three values while ``1 - 2`` and
  ``1-2`` are one.
* **Roots and powers**: ``√`` applies to the atom right after it (``√2/2`` is (√2)/2,
  ``√2^2`` is (√2)²); ``-2^2`` is −4; a power's exponent is one whole-number literal
  (``9**9**9`` and ``10^(10^10)`` are refused before anything is computed); ``0^0`` is
  refused; at most one sign in a row (``--1`` is refused, ``2--3`` is 2 − (−3)).
* **Implicit multiplication** only for a number literal directly followed (no space) by a root
  or ``pi``: ``2√3``, ``2π``; ``2 √3`` is two values and ``2(3)`` is refused.
* **Slash rows**: a ``/`` with whitespace on both sides separates rows when every row it
  produces holds at least two values (``159 160 133 133 / 157 156 133 133``); otherwise it is
  division (``1 / 2`` is one half). A slash without surrounding whitespace is division.
* **Rows**: :attr:`Answer.rows` holds the row lengths when the answer has at least two rows
  (rows separated by ``;``, newlines or slash rows, at the top level or inside one bracket
  pair, or written as a list of bracketed vectors ``[[1, 2], [3, 4]]``) and some row holds
  more than one value; a list like ``0,5; 0,25`` or a column ``[a; b; c]`` has ``rows=None``.
* **Digit groups**: U+00A0, U+202F or U+2009 between a head of one to three digits (not
  starting with 0) and groups of exactly three digits groups one number (``54 500`` as the
  statements write it is 54500); anywhere else it is whitespace. Plain spaces group digits
  only where the expected number of values decides (see :func:`parse_answer`).
* **Decimal commas, thousands commas and German thousands points**: see :func:`parse_answer`.
"""

from __future__ import annotations

import math
import re
import unicodedata
from collections.abc import Sequence
from decimal import Context, Decimal, DivisionByZero, InvalidOperation, Overflow
from enum import Enum
from fractions import Fraction
from typing import Any

from cgtutor.answers.limits import (
    MAX_DEPTH,
    MAX_DIGITS,
    MAX_EXACT_BITS,
    MAX_EXPONENT,
    MAX_LENGTH,
    MAX_MAGNITUDE,
    MAX_POWER,
    MAX_VALUES,
    MIN_MAGNITUDE,
    WORKING_DIGITS,
)
from cgtutor.answers.values import Answer, Language, Scalar
from cgtutor.errors import AnswerFormatError, DomainError

_CTX = Context(
    prec=WORKING_DIGITS,
    Emax=10_000,
    Emin=-10_000,
    traps=[InvalidOperation, DivisionByZero, Overflow],
)
_DEC_PI = Decimal("3.14159265358979323846264338327950288419716939937510582097494459")
_DEC_MAX = Decimal(10) ** 300
_DEC_MIN = Decimal(10) ** -300


# --------------------------------------------------------------------------------------------
# Character screening
# --------------------------------------------------------------------------------------------

_SPACES = frozenset(" \t\u00a0\u202f\u2009")
_NEWLINES = frozenset("\n\r")
_MINUS = frozenset("-\u2212\u2013")
_TIMES = frozenset("*\u00b7\u00d7\u22c5")
_DIVIDE = frozenset("/\u00f7")
_SYMBOLS = frozenset("+^()[],;.\u221a\u03c0") | _MINUS | _TIMES | _DIVIDE
_DIGITS = frozenset("0123456789")
_LETTERS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ")
_ALLOWED = _SPACES | _NEWLINES | _SYMBOLS | _DIGITS | _LETTERS

_ZERO_WIDTH = frozenset("\u200b\u200c\u200d\u2060\ufeff")
_BIDI = frozenset("\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069\u061c")
_CONTROL_NAMES = {
    0x00: "NULL",
    0x07: "BELL",
    0x08: "BACKSPACE",
    0x0B: "LINE TABULATION",
    0x0C: "FORM FEED",
    0x1B: "ESCAPE",
    0x7F: "DELETE",
}


_UNNAMED = {
    Language.EN: {
        "Cc": "(a control character)",
        "Cs": "(a lone surrogate)",
        "": "(an unassigned or private-use character)",
    },
    Language.DE: {
        "Cc": "(ein Steuerzeichen)",
        "Cs": "(ein einzelnes Surrogat)",
        "": "(ein nicht zugewiesenes Zeichen oder Zeichen zur privaten Nutzung)",
    },
}


def _char_label(ch: str, lang: Language = Language.EN) -> str:
    """``U+200B ZERO WIDTH SPACE`` style label for a character (Unicode names stay English)."""
    cp = ord(ch)
    name = unicodedata.name(ch, "") or _CONTROL_NAMES.get(cp, "")
    if not name:
        cat = unicodedata.category(ch)
        unnamed = _UNNAMED[lang]
        name = unnamed.get(cat, unnamed[""])
    if 0x20 < cp < 0x7F:
        shown = f"„{ch}“" if lang is Language.DE else f"'{ch}'"
        return f"{shown} (U+{cp:04X} {name})"
    return f"U+{cp:04X} {name}"


#: Unicode categories a terminal may act on or that cannot be seen: controls (C0, DEL, C1),
#: format characters (zero-width, text direction), lone surrogates, line/paragraph separators.
_HIDDEN_CATEGORIES = frozenset({"Cc", "Cf", "Cs", "Zl", "Zp"})


def _is_hidden(ch: str) -> bool:
    return ch in _BIDI or ch in _ZERO_WIDTH or unicodedata.category(ch) in _HIDDEN_CATEGORIES


def visible(text: str, *, keep: str = "") -> str:
    r"""``text`` with every character the answer screen refuses as control, invisible or
    text-direction character (C0 and C1 controls, DEL, zero-width and bidirectional
    characters, lone surrogates, line separators) written as a Python-style escape
    (``\x1b``, ``\u202e``), so that echoing untrusted text can neither drive a terminal
    nor reorder what is shown. Characters in ``keep`` (e.g. ``"\n"``) pass unchanged.

    Example
    -------
    >>> visible("1 \x1bc2 \u202e")
    '1 \\x1bc2 \\u202e'
    """
    if text.isprintable():  # every hidden character is unprintable: the common case, fast
        return text
    out = []
    for ch in text:
        if ch in keep or not _is_hidden(ch):
            out.append(ch)
            continue
        cp = ord(ch)
        out.append(f"\\x{cp:02x}" if cp < 0x100 else f"\\u{cp:04x}" if cp < 0x10000 else
                   f"\\U{cp:08x}")  # fmt: skip
    return "".join(out)


_REFUSAL_HINTS = {
    "digit": ("use the ASCII digits 0-9", "verwenden Sie die Ziffern 0-9"),
    "invisible": (
        "it is invisible (probably pasted), delete it",
        "das Zeichen ist unsichtbar (vermutlich mitkopiert), bitte löschen Sie es",
    ),
    "bidi": (
        "it is a text-direction control, delete it",
        "das Zeichen steuert die Schreibrichtung, bitte löschen Sie es",
    ),
    "control": (
        "control characters cannot be part of an answer",
        "Steuerzeichen können nicht Teil einer Antwort sein",
    ),
    "letter": (
        "the only words an answer may contain are sqrt and pi",
        "die einzigen Wörter, die eine Antwort enthalten darf, sind sqrt und pi",
    ),
}


def _refusal(ch: str, lang: Language = Language.EN) -> str:
    """Why ``ch`` is refused, in ``lang`` (the Unicode name stays English in both)."""
    cp = ord(ch)
    hint = None
    if 0xFF10 <= cp <= 0xFF19:
        hint = "digit"
    elif ch in _ZERO_WIDTH:
        hint = "invisible"
    elif ch in _BIDI:
        hint = "bidi"
    elif unicodedata.category(ch) == "Cc":
        hint = "control"
    elif unicodedata.category(ch).startswith("L"):
        hint = "letter"
    de = lang is Language.DE
    tail = "" if hint is None else "; " + _REFUSAL_HINTS[hint][1 if de else 0]
    verb = "ist nicht erlaubt" if de else "is not allowed"
    return f"{_char_label(ch, lang)} {verb}{tail}"


def _at(pos: int | None, message: str, lang: Language = Language.EN) -> str:
    if pos is None:
        return message
    where = "bei Zeichen" if lang is Language.DE else "at character"
    return f"{where} {pos + 1}: {message}"


def _sentence(text: str) -> str:
    return text if text.endswith(".") else text + "."


def _fail(message: str, pos: int | None, text: str, *, de: str) -> AnswerFormatError:
    """An AnswerFormatError with the English ``message`` and its German twin ``de``, both
    prefixed with the position ("at character N: " / "bei Zeichen N: ") when known."""
    return AnswerFormatError(
        _sentence(_at(pos, message)),
        pos,
        text,
        message_de=_sentence(_at(pos, de, Language.DE)),
    )


def _n_de(n: int) -> str:
    """A whole number with German thousands separators (4.000)."""
    return f"{n:,}".replace(",", ".")


def _prepare(text: str) -> str:
    """Length check first, then NFC normalisation, then the character screen."""
    if not isinstance(text, str):
        raise TypeError("an answer must be a str")
    if len(text) > MAX_LENGTH:
        raise _fail(
            f"the answer is {len(text):,} characters long; at most {MAX_LENGTH:,} are allowed",
            None,
            text,
            de=f"die Antwort ist {_n_de(len(text))} Zeichen lang; erlaubt sind höchstens "
            f"{_n_de(MAX_LENGTH)} Zeichen",
        )
    norm = unicodedata.normalize("NFC", text)
    if len(norm) > MAX_LENGTH:
        raise _fail(
            f"the answer is longer than {MAX_LENGTH:,} characters",
            None,
            text,
            de=f"die Antwort ist länger als {_n_de(MAX_LENGTH)} Zeichen",
        )
    for i, ch in enumerate(norm):
        if ch not in _ALLOWED:
            raise _fail(_refusal(ch), i, norm, de=_refusal(ch, Language.DE))
    return norm


# --------------------------------------------------------------------------------------------
# Tokenizer
# --------------------------------------------------------------------------------------------


class _K(Enum):
    NUM = "a number"
    PLUS = "'+'"
    MINUS = "'-'"
    MUL = "'*'"
    DIV = "'/'"
    POW = "'^'"
    LPAREN = "'('"
    RPAREN = "')'"
    LBRACK = "'['"
    RBRACK = "']'"
    COMMA = "','"
    SEMI = "';'"
    NEWLINE = "a line break"
    ROOT = "'√'"
    SQRT = "'sqrt'"
    PI = "'pi'"
    END = "the end of the answer"


class _Tok:
    """A token (mutable: the tokenizer sets the spacing flags afterwards)."""

    __slots__ = ("kind", "pos", "text", "value", "integer", "space_before", "space_after")

    def __init__(
        self,
        kind: _K,
        pos: int,
        text: str,
        value: Fraction | None = None,
        integer: bool = False,  # a plain digit string (usable as an exponent)
        space_before: bool = False,
        space_after: bool = False,
    ) -> None:
        self.kind = kind
        self.pos = pos
        self.text = text
        self.value = value
        self.integer = integer
        self.space_before = space_before
        self.space_after = space_after

    def __repr__(self) -> str:
        return f"_Tok({self.kind.name}, {self.pos}, {self.text!r})"

    def describe(self, lang: Language = Language.EN, *, dative: bool = False) -> str:
        """The token in words: "the end of the answer", "the number '3'", "')'". German
        needs the grammatical case: nominative ("das Ende der Antwort") or, after "nach" /
        "zwischen", dative ("dem Ende der Antwort")."""
        if lang is Language.DE:
            if self.kind is _K.NUM:
                return f"{'der' if dative else 'die'} Zahl '{self.text}'"
            if self.kind is _K.END:
                return f"{'dem' if dative else 'das'} Ende der Antwort"
            if self.kind is _K.NEWLINE:
                return "einem Zeilenumbruch" if dative else "ein Zeilenumbruch"
            return f"'{self.text}'"
        if self.kind in (_K.NUM, _K.END, _K.NEWLINE):
            return self.kind.value if self.kind is not _K.NUM else f"the number '{self.text}'"
        return f"'{self.text}'"

    def de(self) -> str:
        """German description, nominative."""
        return self.describe(Language.DE)

    def de_dat(self) -> str:
        """German description, dative."""
        return self.describe(Language.DE, dative=True)


_SINGLE = {
    "+": _K.PLUS,
    "^": _K.POW,
    "(": _K.LPAREN,
    ")": _K.RPAREN,
    "[": _K.LBRACK,
    "]": _K.RBRACK,
    ",": _K.COMMA,
    ";": _K.SEMI,
    "\u221a": _K.ROOT,
    "\u03c0": _K.PI,
}
_REFUSED_WORDS = {  # English, German
    "nan": (
        "'nan' (not a number) cannot be an answer",
        "'nan' (keine Zahl) kann keine Antwort sein",
    ),
    "inf": (
        "'inf' (infinity) cannot be an answer; answers are finite numbers",
        "'inf' (unendlich) kann keine Antwort sein; Antworten sind endliche Zahlen",
    ),
    "infinity": (
        "'infinity' cannot be an answer; answers are finite numbers",
        "'infinity' (unendlich) kann keine Antwort sein; Antworten sind endliche Zahlen",
    ),
    "e": (
        "'e' is not allowed here (scientific notation is written 1e-3; Euler's number is "
        "not part of answers)",
        "'e' ist hier nicht erlaubt (die wissenschaftliche Schreibweise ist 1e-3; die Eulersche "
        "Zahl kommt in Antworten nicht vor)",
    ),
}


def _tokenize(text: str, decimal_comma: bool) -> list[_Tok]:
    toks: list[_Tok] = []
    n = len(text)
    i = 0
    space = False
    while i < n:
        ch = text[i]
        if ch in _SPACES:
            space = True
            i += 1
            continue
        if ch in _NEWLINES:
            if toks:
                toks[-1].space_after = True
            if not toks or toks[-1].kind is not _K.NEWLINE:
                toks.append(_Tok(_K.NEWLINE, i, "\\n", space_before=space))
            space = True
            i += 1
            continue
        if ch in _DIGITS or ch == ".":
            tok, i = _scan_number(text, i, decimal_comma)
        elif ch in _LETTERS:
            j = i
            while j < n and text[j] in _LETTERS:
                j += 1
            word = text[i:j]
            low = word.lower()
            if low == "sqrt":
                tok = _Tok(_K.SQRT, i, word)
            elif low == "pi":
                tok = _Tok(_K.PI, i, word)
            elif low in _REFUSED_WORDS:
                en, de = _REFUSED_WORDS[low]
                raise _fail(en, i, text, de=de)
            else:
                shown = word if len(word) <= 20 else word[:20] + "…"
                raise _fail(
                    f"the word '{shown}' is not allowed; an answer consists of numbers, "
                    "+ - * / ^, parentheses, sqrt and pi",
                    i,
                    text,
                    de=f"das Wort „{shown}“ ist nicht erlaubt; eine Antwort besteht aus Zahlen, "
                    "+ - * / ^, Klammern, sqrt und pi",
                )
            i = j
        elif ch == "*" and i + 1 < n and text[i + 1] == "*":
            tok = _Tok(_K.POW, i, "**")
            i += 2
        elif ch in _TIMES:
            tok = _Tok(_K.MUL, i, ch)
            i += 1
        elif ch in _DIVIDE:
            tok = _Tok(_K.DIV, i, ch)
            i += 1
        elif ch in _MINUS:
            tok = _Tok(_K.MINUS, i, ch)
            i += 1
        else:
            tok = _Tok(_SINGLE[ch], i, ch)
            i += 1
        tok.space_before = space
        if toks:
            toks[-1].space_after = space
        toks.append(tok)
        space = False
    if toks:
        toks[-1].space_after = True
    toks.append(_Tok(_K.END, n, "", space_before=True))
    return toks


#: Spaces that group digits in a number (``54 500`` as the statements write it) when they
#: stand between a head of one to three digits and groups of exactly three digits.
_GROUP_SPACES = frozenset("\u00a0\u202f\u2009")


def _group_follows(text: str, i: int, parts: list[str]) -> bool:
    """Whether ``text[i]`` is a group separator inside the number whose integer digit groups
    so far are ``parts``: a no-break, narrow no-break or thin space after a head of one to
    three digits (not starting with 0) and groups of three, followed by exactly three digits.
    Anywhere else such a space separates values, as a plain space does."""
    head, n = parts[0], len(text)
    return (
        i + 3 < n
        and text[i] in _GROUP_SPACES
        and 1 <= len(head) <= 3
        and head[0] != "0"
        and all(len(p) == 3 for p in parts[1:])
        and all(c in _DIGITS for c in text[i + 1 : i + 4])
        and (i + 4 == n or text[i + 4] not in _DIGITS)
    )


def _scan_number(text: str, i: int, decimal_comma: bool) -> tuple[_Tok, int]:
    """Scan one number literal; digits are counted before any conversion."""
    n = len(text)
    start = i
    parts: list[str] = []  # the integer part's digit groups (one unless grouped: 54 500)
    count = 0
    while True:
        seg = i
        while i < n and text[i] in _DIGITS:
            i += 1
            count += 1
            if count > MAX_DIGITS:
                raise _fail(
                    f"a number may have at most {MAX_DIGITS} digits",
                    start,
                    text,
                    de=f"eine Zahl darf höchstens {MAX_DIGITS} Ziffern haben",
                )
        parts.append(text[seg:i])
        if not _group_follows(text, i, parts):
            break
        i += 1  # the group separator (U+00A0, U+202F or U+2009)
    int_digits = "".join(parts)
    int_end = i
    frac_digits = ""
    has_sep = False
    if i < n and (
        text[i] == "."
        or (
            decimal_comma and text[i] == "," and int_digits and i + 1 < n and text[i + 1] in _DIGITS
        )
    ):
        sep = text[i]
        has_sep = True
        i += 1
        frac_start = i
        while i < n and text[i] in _DIGITS:
            i += 1
            if len(int_digits) + (i - frac_start) > MAX_DIGITS:
                raise _fail(
                    f"a number may have at most {MAX_DIGITS} digits",
                    start,
                    text,
                    de=f"eine Zahl darf höchstens {MAX_DIGITS} Ziffern haben",
                )
        frac_digits = text[frac_start:i]
        if i < n and (
            text[i] == "."
            or (decimal_comma and text[i] == "," and i + 1 < n and text[i + 1] in _DIGITS)
        ):
            if text[i] != sep:
                raise _fail(
                    "a number cannot use both '.' and ',' as decimal separators",
                    i,
                    text,
                    de="eine Zahl kann nicht „.“ und „,“ zugleich als Dezimaltrennzeichen "
                    "verwenden",
                )
            if sep == ",":
                raise _fail(
                    "this comma is ambiguous after a decimal comma; separate values with "
                    "'; ' or ', ' (comma and space)",
                    i,
                    text,
                    de="dieses Komma ist nach einem Dezimalkomma mehrdeutig; trennen Sie Werte "
                    "mit '; ' oder ', ' (Komma und Leerzeichen)",
                )
            raise _fail(
                "a number has a second decimal point",
                i,
                text,
                de="eine Zahl hat ein zweites Dezimaltrennzeichen",
            )
    if not int_digits and not frac_digits:
        raise _fail(
            "expected digits before or after '.'",
            start,
            text,
            de="vor oder nach „.“ werden Ziffern erwartet",
        )
    exponent = 0
    if i < n and text[i] in "eE":
        j = i + 1
        if j < n and (text[j] == "+" or text[j] in _MINUS):
            j += 1
        exp_start = j
        while j < n and text[j] in _DIGITS:
            j += 1
            if j - exp_start > 4:
                break
        if j == exp_start:
            raise _fail(
                f"expected the digits of an exponent after '{text[i]}' (like 1e-3)",
                i,
                text,
                de=f"nach „{text[i]}“ werden die Ziffern eines Exponenten erwartet (wie in 1e-3)",
            )
        exp_text = text[exp_start:j]
        exponent = int(exp_text)
        if exp_start > i + 1 and text[i + 1] in _MINUS:
            exponent = -exponent
        if abs(exponent) > MAX_EXPONENT or (j < n and text[j] in _DIGITS):
            what = "too small" if exponent < 0 else "too large (overflow)"
            what_de = "zu klein" if exponent < 0 else "zu groß (Überlauf)"
            shown = text[start:j] if j - start <= 70 else text[start : start + 70] + "…"
            raise _fail(
                f"the number {shown} is {what}: the exponent may be at most {MAX_EXPONENT} in size",
                start,
                text,
                de=f"die Zahl {shown} ist {what_de}: der Exponent darf betragsmäßig höchstens "
                f"{MAX_EXPONENT} sein",
            )
        i = j
    if i < n and text[i] == ".":
        raise _fail(
            "unexpected '.' after a number", i, text, de="unerwarteter Punkt „.“ nach einer Zahl"
        )
    mantissa = int(int_digits + frac_digits) if (int_digits + frac_digits) else 0
    scale = exponent - len(frac_digits)
    value = Fraction(mantissa * 10**scale) if scale >= 0 else Fraction(mantissa, 10**-scale)
    literal = text[start:i]
    if value > MAX_MAGNITUDE:
        raise _fail(
            f"the number {literal} is too large (overflow): at most 1e300 in size is allowed",
            start,
            text,
            de=f"die Zahl {literal} ist zu groß (Überlauf): erlaubt ist betragsmäßig höchstens "
            "1e300",
        )
    if value and value < MIN_MAGNITUDE:
        raise _fail(
            f"the number {literal} is too small: a non-zero number must be at least 1e-300 in size",
            start,
            text,
            de=f"die Zahl {literal} ist zu klein: eine von null verschiedene Zahl muss "
            "betragsmäßig mindestens 1e-300 sein",
        )
    integer = not has_sep and i == int_end  # digits only (possibly grouped: 1 000)
    # the decimal places as written (trailing zeros count: 0.500 has 3)
    lit = _Written(value, max(0, len(frac_digits) - exponent))
    return _Tok(_K.NUM, start, literal, value=lit, integer=integer), i


# --------------------------------------------------------------------------------------------
# Arithmetic on bounded values: Fraction while exact and small, 50-digit Decimal otherwise
# --------------------------------------------------------------------------------------------

_Num = Fraction | Decimal


def _bits(x: Fraction) -> int:
    return x.numerator.bit_length() + x.denominator.bit_length()


def _dec(x: _Num) -> Decimal:
    if isinstance(x, Decimal):
        return x
    return _CTX.divide(Decimal(x.numerator), Decimal(x.denominator))


class _Written(Fraction):
    """A number literal's value with the decimal places it was written with (``places``).
    Arithmetic on it gives a plain :class:`~fractions.Fraction`: only a literal (or a
    negated one) states its precision."""

    __slots__ = ("places",)
    places: int

    def __new__(cls, value: Fraction, places: int) -> _Written:
        self = super().__new__(cls, value.numerator, value.denominator)
        self.places = places
        return self


class _Group:
    """A parenthesised/bracketed list of several values (a vector or matrix)."""

    __slots__ = ("rows", "pos")

    def __init__(self, rows: list[list[_Item]], pos: int):
        self.rows = rows
        self.pos = pos


_Item = Fraction | Decimal | _Group


#: What a list cannot be: English, German (see :meth:`_Parser.scalar`).
_ROOT_ARG = ("the argument of a square root", "das Argument einer Quadratwurzel sein")


class _Parser:
    def __init__(self, toks: list[_Tok], text: str, slash_rows: bool):
        self.toks = toks
        self.text = text
        self.slash_rows = slash_rows
        self.i = 0
        self.depth = 0
        self.count = 0

    # -- helpers ---------------------------------------------------------------------------
    def peek(self, k: int = 0) -> _Tok:
        return self.toks[min(self.i + k, len(self.toks) - 1)]

    def next(self) -> _Tok:
        tok = self.toks[self.i]
        if tok.kind is not _K.END:
            self.i += 1
        return tok

    def fail(self, message: str, pos: int | None, *, de: str) -> AnswerFormatError:
        return _fail(message, pos, self.text, de=de)

    def expected_number(self, tok: _Tok) -> AnswerFormatError:
        """'expected a number after X, found Y' for the token ``tok``."""
        prev = self.toks[self.i - 1] if self.i else None
        after = f" after {prev.describe()}" if prev else ""
        de = (
            f"nach {prev.de_dat()} wird eine Zahl erwartet, stattdessen folgt {tok.de()}"
            if prev
            else f"erwartet wird eine Zahl, stattdessen steht hier {tok.de()}"
        )
        return self.fail(f"expected a number{after}, found {tok.describe()}", tok.pos, de=de)

    def is_row_slash(self, tok: _Tok) -> bool:
        return self.slash_rows and tok.kind is _K.DIV and tok.space_before and tok.space_after

    @staticmethod
    def starts_value(tok: _Tok) -> bool:
        return tok.kind in (
            _K.NUM,
            _K.PLUS,
            _K.MINUS,
            _K.ROOT,
            _K.SQRT,
            _K.PI,
            _K.LPAREN,
            _K.LBRACK,
        )

    def check(self, v: _Num, pos: int) -> _Num:
        if isinstance(v, Fraction):
            a = abs(v)
            big, small = a > MAX_MAGNITUDE, bool(a) and a < MIN_MAGNITUDE
        else:
            d = abs(v)
            big, small = d > _DEC_MAX, bool(d) and d < _DEC_MIN
        if big:
            raise self.fail(
                "the result is too large (more than 1e300 in size)",
                pos,
                de="das Ergebnis ist zu groß (betragsmäßig über 1e300)",
            )
        if small:
            raise self.fail(
                "the result is too small (non-zero but below 1e-300 in size)",
                pos,
                de="das Ergebnis ist zu klein (nicht null, aber betragsmäßig unter 1e-300)",
            )
        if isinstance(v, Fraction) and _bits(v) > MAX_EXACT_BITS:
            return _dec(v)
        return v

    def scalar(self, item: _Item, pos: int, what: str, what_de: str) -> _Num:
        """``item`` as a number; a list cannot be ``what`` ("multiplied") / ``what_de``
        ("multipliziert werden")."""
        if isinstance(item, _Group):
            raise self.fail(
                f"a list of several values cannot be {what}; write each value on its own",
                item.pos,
                de=f"eine Liste mehrerer Werte kann nicht {what_de}; schreiben Sie jeden Wert "
                "einzeln",
            )
        return item

    # -- grammar ---------------------------------------------------------------------------
    def parse(self) -> list[list[_Item]]:
        while self.peek().kind is _K.NEWLINE:
            self.next()
        rows = self.rows(None)
        tok = self.peek()
        if tok.kind is not _K.END:
            raise self.fail(
                f"unexpected {tok.describe()}", tok.pos, de=f"hier steht unerwartet {tok.de()}"
            )
        return rows

    def rows(self, opener: _Tok | None) -> list[list[_Item]]:
        closer = {None: _K.END, _K.LPAREN: _K.RPAREN, _K.LBRACK: _K.RBRACK}[
            opener.kind if opener else None
        ]
        rows: list[list[_Item]] = []
        row: list[_Item] = []
        while True:
            tok = self.peek()
            if not self.starts_value(tok):
                if tok.kind is _K.END and opener is None and not rows and not row:
                    raise self.fail(
                        "the answer is empty: expected a number",
                        None,
                        de="die Antwort ist leer: erwartet wird eine Zahl",
                    )
                if tok.kind is _K.END and opener is not None:
                    raise self.fail(
                        f"'{opener.text}' at character {opener.pos + 1} is never closed",
                        tok.pos,
                        de=f"„{opener.text}“ bei Zeichen {opener.pos + 1} wird nie geschlossen",
                    )
                if tok.kind is closer and not rows and not row:
                    pair = f"{opener.text if opener else ''}{tok.text}"
                    raise self.fail(
                        f"empty '{pair}': expected a number",
                        tok.pos,
                        de=f"leeres „{pair}“: erwartet wird eine Zahl",
                    )
                raise self.expected_number(tok)
            row.append(self.expr())
            tok = self.peek()
            if tok.kind is _K.COMMA:
                self.next()
                self.skip_newlines()
            elif tok.kind is _K.SEMI or self.is_row_slash(tok):
                self.next()
                self.skip_newlines()
                rows.append(row)
                row = []
            elif tok.kind is _K.NEWLINE:
                self.skip_newlines()
                nxt = self.peek()
                if nxt.kind is closer:
                    break
                rows.append(row)
                row = []
            elif tok.kind is closer:
                break
            elif tok.space_before and self.starts_value(tok):
                continue
            elif tok.kind is _K.END:
                if opener:
                    raise self.fail(
                        f"'{opener.text}' at character {opener.pos + 1} is never closed",
                        tok.pos,
                        de=f"„{opener.text}“ bei Zeichen {opener.pos + 1} wird nie geschlossen",
                    )
                raise self.fail(
                    "unexpected end of the answer", tok.pos, de="unerwartetes Ende der Antwort"
                )
            elif tok.kind in (_K.RPAREN, _K.RBRACK):
                if opener is None:
                    raise self.fail(
                        f"{tok.describe()} has no matching opening bracket",
                        tok.pos,
                        de=f"zu {tok.de_dat()} fehlt die öffnende Klammer",
                    )
                want = ")" if closer is _K.RPAREN else "]"
                raise self.fail(
                    f"expected '{want}' to close "
                    f"'{opener.text}' at character {opener.pos + 1}, found {tok.describe()}",
                    tok.pos,
                    de=f"erwartet wird „{want}“, um „{opener.text}“ bei Zeichen {opener.pos + 1} "
                    f"zu schließen, stattdessen steht hier {tok.de()}",
                )
            else:
                prev = self.toks[self.i - 1]
                raise self.fail(
                    f"expected an operator or a separator between {prev.describe()} and "
                    f"{tok.describe()}",
                    tok.pos,
                    de=f"zwischen {prev.de_dat()} und {tok.de_dat()} fehlt ein Rechenzeichen "
                    "oder ein Trennzeichen",
                )
        rows.append(row)
        return rows

    def skip_newlines(self) -> None:
        while self.peek().kind is _K.NEWLINE:
            self.next()

    def expr(self) -> _Item:
        left = self.term()
        while True:
            tok = self.peek()
            if tok.kind not in (_K.PLUS, _K.MINUS):
                return left
            if tok.space_before and not tok.space_after:
                return left  # "1 -2": the sign of the next value
            self.next()
            right = self.term()
            plus = ("added or subtracted", "addiert oder subtrahiert werden")
            a = self.scalar(left, tok.pos, *plus)
            b = self.scalar(right, tok.pos, *plus)
            if isinstance(a, Fraction) and isinstance(b, Fraction):
                left = self.check(a + b if tok.kind is _K.PLUS else a - b, tok.pos)
            else:
                da, db = _dec(a), _dec(b)
                r = _CTX.add(da, db) if tok.kind is _K.PLUS else _CTX.subtract(da, db)
                left = self.check(r, tok.pos)

    def term(self) -> _Item:
        left = self.unary()
        while True:
            tok = self.peek()
            if tok.kind not in (_K.MUL, _K.DIV) or self.is_row_slash(tok):
                return left
            self.next()
            nxt = self.peek()
            if not self.starts_value(nxt):
                raise self.expected_number(nxt)
            right = self.unary()
            what = (
                ("multiplied", "multipliziert werden")
                if tok.kind is _K.MUL
                else ("divided", "dividiert werden")
            )
            a = self.scalar(left, tok.pos, *what)
            b = self.scalar(right, tok.pos, *what)
            left = self.mul(a, b, tok) if tok.kind is _K.MUL else self.div(a, b, tok)

    def mul(self, a: _Num, b: _Num, tok: _Tok) -> _Num:
        if isinstance(a, Fraction) and isinstance(b, Fraction):
            return self.check(a * b, tok.pos)
        return self.check(_CTX.multiply(_dec(a), _dec(b)), tok.pos)

    def div(self, a: _Num, b: _Num, tok: _Tok) -> _Num:
        if not b:
            raise self.fail("division by zero", tok.pos, de="Division durch null")
        if isinstance(a, Fraction) and isinstance(b, Fraction):
            return self.check(a / b, tok.pos)
        return self.check(_CTX.divide(_dec(a), _dec(b)), tok.pos)

    def unary(self) -> _Item:
        tok = self.peek()
        if tok.kind not in (_K.PLUS, _K.MINUS):
            return self.implicit()
        self.next()
        nxt = self.peek()
        if nxt.kind in (_K.PLUS, _K.MINUS):
            raise self.fail("two signs in a row", nxt.pos, de="zwei Vorzeichen hintereinander")
        if not self.starts_value(nxt):
            raise self.expected_number(nxt)
        v = self.implicit()
        if tok.kind is _K.PLUS:
            return v
        x = self.scalar(v, tok.pos, "negated", "negiert werden")
        if isinstance(x, _Written):
            return _Written(-x, x.places)
        return -x if isinstance(x, Fraction) else _CTX.minus(x)

    def implicit(self) -> _Item:
        tok = self.peek()
        nxt = self.peek(1)
        if not (
            tok.kind is _K.NUM and nxt.kind in (_K.ROOT, _K.SQRT, _K.PI) and not nxt.space_before
        ):
            return self.power()
        self.next()
        assert tok.value is not None
        v: _Num = tok.value
        while True:
            nxt = self.peek()
            if nxt.kind not in (_K.ROOT, _K.SQRT, _K.PI) or nxt.space_before:
                return v
            f = self.scalar(self.power(), nxt.pos, "multiplied", "multipliziert werden")
            v = self.mul(v, f, nxt)

    def power(self) -> _Item:
        base = self.atom()
        tok = self.peek()
        if tok.kind is not _K.POW:
            return base
        self.next()
        b = self.scalar(base, tok.pos, "raised to a power", "potenziert werden")
        e = self.exponent(tok)
        after = self.peek()
        if after.kind is _K.POW:
            raise self.fail(
                "powers cannot be chained (a^b^c); the exponent must be one whole number",
                after.pos,
                de="Potenzen können nicht verkettet werden (a^b^c); der Exponent muss eine "
                "einzelne ganze Zahl sein",
            )
        return self.pow(b, e, tok)

    def exponent(self, caret: _Tok) -> int:
        paren = None
        if self.peek().kind is _K.LPAREN:
            paren = self.next()
        sign = 1
        if self.peek().kind in (_K.PLUS, _K.MINUS):
            sign = -1 if self.next().kind is _K.MINUS else 1
        tok = self.peek()
        msg = (
            f"the exponent after '{caret.text}' must be a whole number between "
            f"-{MAX_POWER} and {MAX_POWER} (use sqrt(...) for square roots)"
        )
        msg_de = (
            f"der Exponent nach '{caret.text}' muss eine ganze Zahl zwischen "
            f"-{MAX_POWER} und {MAX_POWER} sein (für Quadratwurzeln verwenden Sie sqrt(...))"
        )
        if tok.kind is not _K.NUM or not tok.integer:
            raise self.fail(msg, tok.pos, de=msg_de)
        self.next()
        assert tok.value is not None
        e = sign * int(tok.value)
        if abs(e) > MAX_POWER:
            raise self.fail(
                f"the exponent {e} is too large; at most {MAX_POWER} in size is allowed",
                tok.pos,
                de=f"der Exponent {e} ist zu groß; erlaubt sind Exponenten von -{MAX_POWER} bis "
                f"{MAX_POWER}",
            )
        if paren is not None:
            close = self.peek()
            if close.kind is not _K.RPAREN:
                raise self.fail(msg, close.pos, de=msg_de)
            self.next()
        return e

    def pow(self, b: _Num, e: int, tok: _Tok) -> _Num:
        if not b:
            if e == 0:
                raise self.fail("0^0 is undefined", tok.pos, de="0^0 ist nicht definiert")
            if e < 0:
                raise self.fail(
                    "division by zero (0 to a negative power)",
                    tok.pos,
                    de="Division durch null (0 hoch eine negative Zahl)",
                )
            return Fraction(0)
        if e == 0:
            return Fraction(1)
        # Estimate the size of the result before computing it.
        if isinstance(b, Fraction):
            log10 = (b.numerator.bit_length() - b.denominator.bit_length()) * math.log10(2)
            slack = math.log10(2)
        else:
            log10 = float(b.copy_abs().adjusted())
            slack = 1.0
        if abs(log10 * e) > 300 + slack * abs(e) + 1:
            what = "too large" if log10 * e > 0 else "too small"
            what_de = (
                "zu groß (betragsmäßig über 1e300)"
                if log10 * e > 0
                else ("zu klein (betragsmäßig unter 1e-300)")
            )
            raise self.fail(
                f"the power is {what} (beyond 1e300 or 1e-300 in size)",
                tok.pos,
                de=f"die Potenz ist {what_de}",
            )
        if isinstance(b, Fraction) and _bits(b) * abs(e) <= MAX_EXACT_BITS:
            return self.check(b**e, tok.pos)
        return self.check(_CTX.power(_dec(b), e), tok.pos)

    def atom(self) -> _Item:
        tok = self.peek()
        if tok.kind is _K.NUM:
            self.next()
            assert tok.value is not None
            return tok.value
        if tok.kind is _K.PI:
            self.next()
            return _CTX.plus(_DEC_PI)
        if tok.kind is _K.ROOT:
            self.next()
            self.enter(tok)
            nxt = self.peek()
            if nxt.kind not in (_K.NUM, _K.PI, _K.ROOT, _K.SQRT, _K.LPAREN):
                raise self.expected_number(nxt)
            arg = self.scalar(self.atom(), tok.pos, *_ROOT_ARG)
            self.depth -= 1
            return self.sqrt(arg, tok)
        if tok.kind is _K.SQRT:
            self.next()
            opener = self.peek()
            if opener.kind is not _K.LPAREN:
                raise self.fail(
                    f"expected '(' after '{tok.text}' (write sqrt(2)), found {opener.describe()}",
                    opener.pos,
                    de=f"nach „{tok.text}“ wird „(“ erwartet (schreiben Sie sqrt(2)), "
                    f"stattdessen folgt {opener.de()}",
                )
            inner = self.atom()  # the parentheses count towards MAX_DEPTH
            arg = self.scalar(inner, tok.pos, *_ROOT_ARG)
            return self.sqrt(arg, tok)
        if tok.kind in (_K.LPAREN, _K.LBRACK):
            self.next()
            self.enter(tok)
            self.skip_newlines()
            rows = self.rows(tok)
            self.next()  # the closer, checked by rows()
            self.depth -= 1
            if len(rows) == 1 and len(rows[0]) == 1:
                return rows[0][0]
            return _Group(rows, tok.pos)
        raise self.expected_number(tok)

    def enter(self, tok: _Tok) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.fail(
                f"parentheses, brackets and roots are nested more than {MAX_DEPTH} deep",
                tok.pos,
                de=f"Klammern und Wurzeln sind mehr als {MAX_DEPTH}-fach ineinander verschachtelt",
            )

    def sqrt(self, x: _Num, tok: _Tok) -> _Num:
        if x < 0:
            raise self.fail(
                "the square root of a negative number is not a real number",
                tok.pos,
                de="die Quadratwurzel einer negativen Zahl ist keine reelle Zahl",
            )
        if isinstance(x, Fraction):
            p, q = x.numerator, x.denominator
            rp, rq = math.isqrt(p), math.isqrt(q)
            if rp * rp == p and rq * rq == q:
                return Fraction(rp, rq)
        return self.check(_CTX.sqrt(_dec(x)), tok.pos)


# --------------------------------------------------------------------------------------------
# From the parse tree to an Answer
# --------------------------------------------------------------------------------------------


def _flatten(rows: list[list[_Item]], out: list[_Num]) -> None:
    for row in rows:
        for item in row:
            if isinstance(item, _Group):
                _flatten(item.rows, out)
            else:
                out.append(item)


def _count(items: Sequence[_Item]) -> int:
    out: list[_Num] = []
    _flatten([list(items)], out)
    return len(out)


def _row_lengths(rows: list[list[_Item]]) -> tuple[int, ...] | None:
    if len(rows) >= 2:
        lens = tuple(_count(row) for row in rows)
    else:
        row = rows[0]
        if len(row) == 1 and isinstance(row[0], _Group):
            return _row_lengths(row[0].rows)
        if len(row) >= 2 and all(isinstance(it, _Group) for it in row):
            lens = tuple(_count([it]) for it in row)
        else:
            return None
    return None if all(n == 1 for n in lens) else lens


def _to_scalar(v: _Num) -> Scalar:
    if isinstance(v, _Written):
        plain = Fraction(v.numerator, v.denominator)
        return Scalar(float(plain) if plain else 0.0, plain, v.places)
    if isinstance(v, Fraction):
        return Scalar(float(v) if v else 0.0, v)
    f = float(v)
    return Scalar(f if f else 0.0, None)


def _parse_reading(
    text: str, decimal_comma: bool, expected_count: int | None = None
) -> tuple[list[list[_Item]], tuple[Scalar, ...]]:
    toks = _tokenize(text, decimal_comma)
    spaced = any(t.kind is _K.DIV and t.space_before and t.space_after for t in toks)
    tree: list[list[_Item]] | None = None
    if spaced:
        try:
            cand = _Parser(toks, text, slash_rows=True).parse()
        except AnswerFormatError:
            cand = None
        if cand is not None and len(cand) >= 2:
            if all(_count(r) >= 2 for r in cand):
                tree = cand
            elif expected_count is not None and sum(_count(r) for r in cand) == expected_count:
                # Rows of unequal length such as the levels of a mip-map ("158 133 / 113 108
                # / 128"): the slash reading is taken when it, and only it, gives the
                # expected number of values.
                try:
                    plain = _Parser(toks, text, slash_rows=False).parse()
                except AnswerFormatError:
                    plain = None
                if plain is None or sum(_count(r) for r in plain) != expected_count:
                    tree = cand
    if tree is None:
        tree = _Parser(toks, text, slash_rows=False).parse()
    flat: list[_Num] = []
    _flatten(tree, flat)
    if len(flat) > MAX_VALUES:
        raise _fail(
            f"an answer may hold at most {MAX_VALUES:,} values",
            None,
            text,
            de=f"eine Antwort darf höchstens {_n_de(MAX_VALUES)} Werte enthalten",
        )
    return tree, tuple(_to_scalar(v) for v in flat)


_TIGHT_COMMA = re.compile(r"([0-9]+),([0-9]+)")
_COMMA_CHAIN = re.compile(r"[0-9]+,[0-9]+,[0-9]")
_COMMA_SPACE = re.compile(",[ \t\u00a0\u202f\u2009\n\r]")


def _comma_heuristic(text: str) -> bool | None:
    """Decimal-comma reading for text with a comma between digits; None if undecidable."""
    if _COMMA_CHAIN.search(text) or "." in text:
        return False
    tight_other = any(
        m.end() < len(text) and text[m.end()] not in _SPACES | _NEWLINES
        for m in re.finditer(",", text)
        if not (
            0 < m.start()
            and text[m.start() - 1] in _DIGITS
            and text[m.end() : m.end() + 1] in _DIGITS
        )
    )
    if tight_other:
        return False
    if ";" in text or _COMMA_SPACE.search(text):
        return True
    return None


#: A number written with thousands separators (``1,000``, ``16,384``, ``1,000,000``): a first
#: group of one to three digits that does not start with 0, then groups of exactly three.
_THOUSANDS = re.compile(r"(?<![0-9.,])[1-9][0-9]{0,2}(?:,[0-9]{3})+(?![0-9]|,[0-9])(?:\.[0-9]+)?")


def _thousands_refusal(m: re.Match[str], text: str) -> AnswerFormatError:
    """``1,000.5``, ``1,000,000`` or (in English) ``16,384``: a thousands separator, which the
    grammar does not read, or a decimal comma, or a comma between values — it asks."""
    shown = m.group()
    plain = shown.replace(",", "")
    head, _, tail = shown.partition(",")
    if "," in tail or "." in tail:
        en = f"'{shown}' looks like {plain} written with thousands separators; write {plain}"
        de = f"„{shown}“ sieht wie {plain} mit Tausendertrennzeichen aus; schreiben Sie {plain}"
    else:
        en = (
            f"'{shown}' could be {plain} with a thousands separator or the decimal number "
            f"{head}.{tail}; write {plain} or {head}.{tail}"
        )
        de = (
            f"„{shown}“ kann {plain} mit Tausendertrennzeichen oder die Dezimalzahl {head},{tail} "
            f"bedeuten; schreiben Sie {plain} oder {head}.{tail}"
        )
    return _fail(
        f"{en} (thousands separators are not read), or separate values with ', ' (comma and space)",
        m.start() + len(head),
        text,
        de=f"{de} (Tausendertrennzeichen werden nicht gelesen), oder trennen Sie Werte mit „; “ "
        "oder „, “ (Komma und Leerzeichen)",
    )


def _refuse_thousands(text: str, expected_count: int | None, lang: Language | str | None) -> None:
    """Refuse a number written with thousands separators where it can be one: when the text
    uses decimal points (``1,000.5``) or is English (``16,384``), unless ``expected_count``
    rules the thousands reading out (``159,160,157,156`` as four texel values)."""
    m = _THOUSANDS.search(text)
    if m is None or not ("." in text or lang == Language.EN):
        return
    if expected_count is not None:
        joined = _THOUSANDS.sub(lambda g: g.group().replace(",", ""), text)
        try:
            count = len(_parse_reading(joined, False, expected_count)[1])
        except AnswerFormatError:
            count = None
        if count != expected_count:
            return
    raise _thousands_refusal(m, text)


#: A number written with German thousands points (``54.500``, ``1.024``, ``1.024.000``, also
#: ``1.500,5``): a head of one to three digits that does not start with 0, then groups of
#: exactly three digits after points. In a German answer it is refused as ambiguous.
_GERMAN_POINT = re.compile(
    r"(?<![0-9.,])[1-9][0-9]{0,2}(?:\.[0-9]{3})+(?![0-9eE]|\.[0-9])(?:,[0-9]+)?"
)


def _spaced(digits: str) -> str:
    """``54500`` → ``54 500`` (groups of three with plain spaces, as a person may type it)."""
    head = len(digits) % 3 or 3
    return " ".join([digits[:head]] + [digits[k : k + 3] for k in range(head, len(digits), 3)])


#: A decimal number with one point (a chain like ``1.024.000`` is not one).
_POINT = re.compile(r"(?<![0-9.])([0-9]*)\.([0-9]+)(?![0-9]|\.[0-9])")


def _points_are_decimal(text: str) -> bool:
    """Whether the text shows that its points are decimal points: some point cannot be a
    thousands point (``0.920``, ``3.14``, ``.5``, ``1234.500``) and no comma stands between
    digits (a German decimal comma would make the points thousands points)."""
    if _TIGHT_COMMA.search(text):
        return False
    for m in _POINT.finditer(text):
        head, frac = m.group(1), m.group(2)
        if not (1 <= len(head) <= 3 and head[0] != "0" and len(frac) == 3):
            return True
    return False


def _refuse_german_point(text: str) -> None:
    """In a German answer a point before exactly three digits (``54.500``, ``1.024``) can be a
    thousands point (54500) or a decimal point (54.5): it is refused, never read as 54.5,
    unless another number of the answer shows the points are decimal points (``1.000 0.920
    0.100``, see :func:`_points_are_decimal`). ``0.125`` (a head of 0) and ``3.14`` stay
    decimal points."""
    exempt: bool | None = None
    for m in _GERMAN_POINT.finditer(text):
        whole, _, frac = m.group().partition(",")
        if whole.count(".") == 1 and not frac:  # one point: decimal if the text shows it
            if exempt is None:
                exempt = _points_are_decimal(text)
            if exempt:
                continue
        raise _german_point_refusal(m, text)


def _german_point_refusal(m: re.Match[str], text: str) -> AnswerFormatError:
    """The refusal of ``54.500`` (or ``1.024.000``, ``1.500,5``) in a German answer."""
    shown = m.group()
    whole, _, frac = shown.partition(",")
    digits = whole.replace(".", "")
    head, _, tail = whole.partition(".")
    if frac or "." in tail:
        number = digits + ("," + frac if frac else "")
        spaced = _spaced(digits) + ("," + frac if frac else "")
        en = (
            f"'{shown}' looks like {number} written with German thousands points; write "
            f"{number} or {spaced}"
        )
        de = (
            f"„{shown}“ sieht wie {number} mit Tausenderpunkten aus; schreiben Sie {number} "
            f"oder {spaced}"
        )
    else:
        dec = tail.rstrip("0") or "0"
        en = (
            f"'{shown}' could be the whole number {digits} with a thousands point or the "
            f"decimal number {head}.{dec}; write {digits} or {_spaced(digits)} for the whole "
            f"number, {head},{dec} for the decimal number"
        )
        de = (
            f"„{shown}“ kann die ganze Zahl {digits} mit Tausenderpunkt oder die Dezimalzahl "
            f"{head},{dec} bedeuten; schreiben Sie {digits} oder {_spaced(digits)} für die "
            f"ganze Zahl, {head},{dec} für die Dezimalzahl"
        )
    return _fail(en, m.start() + len(head), text, de=de)


#: Where a plain space may group digits (``54 500``): a digit, one space, three digits.
_PLAIN_GROUP = re.compile(r"[0-9] [0-9]{3}(?![0-9])")
_RUN = re.compile(r"[0-9]+")
_SIGNS = frozenset("+") | _MINUS
_OPENERS = frozenset("([;") | _SPACES | _NEWLINES
_GROUP_END = frozenset(",;)]") | _SPACES | _NEWLINES


def _plain_groups(
    norm: str,
    plain: Answer,
    decimal_comma: bool | None,
    expected_count: int,
    lang: Language | str | None,
) -> Answer:
    """The answer read with plain spaces as digit-group separators where exactly one grouping
    gives ``expected_count`` values (``140 72 54 500`` with 3 expected: 140, 72, 54500);
    ``plain`` (the spaces separating values) when none does; refused when several do.

    A group is a whole number of exactly three digits after one plain space, directly after
    a head of one to three digits (not starting with 0, standing at the start of a value) or
    an earlier group; a group ends the number or is followed by a separator or by a decimal
    part (``1 500.5``). Every grouping joins two values into one, so the readings with
    ``len(plain.values) - expected_count`` joins are the ones that fit; they are counted
    (at most 2 are told apart) by a pass over the digit runs.
    """
    if not _PLAIN_GROUP.search(norm):
        return plain
    need = len(plain.values) - expected_count
    n = len(norm)
    runs = [(m.start(), m.end()) for m in _RUN.finditer(norm)]

    def head_ok(a: int, b: int) -> bool:
        if not (1 <= b - a <= 3) or norm[a] == "0":
            return False
        if a == 0 or norm[a - 1] in _OPENERS:
            return True
        return norm[a - 1] in _SIGNS and (a == 1 or norm[a - 2] in _OPENERS)

    def group_ok(k: int) -> bool:
        a, b = runs[k]
        pa, pb = runs[k - 1]
        if b - a != 3 or pb != a - 1 or norm[pb] != " ":
            return False
        if b == n or norm[b] in _GROUP_END:
            return True
        # a decimal part may follow the last group: 1 500.5, 1 500,5
        return norm[b] in ".," and b + 1 < n and norm[b + 1] in _DIGITS

    cand = [k > 0 and group_ok(k) for k in range(len(runs))]
    total = sum(cand)
    if total < need:
        return plain
    # states: (joins, the chain ending here takes a group) -> (readings, capped at 2; for a
    # single reading the gaps it joins, as a linked list (k, rest) of run indices)
    states: dict[tuple[int, bool], tuple[int, Any]] = {}
    left = total
    for k, (a, b) in enumerate(runs):
        ok = head_ok(a, b)
        if k == 0:
            states = {(0, ok): (1, None)}
            continue
        left -= cand[k]
        new: dict[tuple[int, bool], tuple[int, Any]] = {}
        for (j, takes), (ways, path) in states.items():
            moves = [((j, ok), path)]  # the space separates values
            if cand[k] and takes:
                moves.append(((j + 1, True), (k, path)))  # the space groups digits
            for key, p in moves:
                if key[0] > need or key[0] + left < need:
                    continue  # too many joins, or too few left to reach ``need``
                old = new.get(key)
                new[key] = (min(ways, 2), p) if old is None else (min(old[0] + ways, 2), None)
        states = new
    ways = sum(w for (j, _), (w, _p) in states.items() if j == need)
    if ways == 0:
        return plain
    first = next(k for k in range(len(runs)) if cand[k])
    a0, b0 = runs[first]
    pa0, pb0 = runs[first - 1]
    if ways >= 2:
        left_v, right_v, joined = norm[pa0:pb0], norm[a0:b0], norm[pa0:pb0] + norm[a0:b0]
        sep = "; " if lang == Language.DE else ", "
        raise _fail(
            f"{expected_count} values are expected and the answer has {len(plain.values)} if "
            f"every space separates values; read as digit groups ('{left_v} {right_v}' as "
            f"{joined}) its spaces give {expected_count} values in more than one way; write a "
            f"number without spaces inside ({joined}) and separate values with '{sep}' "
            f"({left_v}{sep}{right_v})",
            pb0,
            norm,
            de=f"erwartet werden {expected_count} Werte, und trennt jedes Leerzeichen Werte, hat "
            f"die Antwort {len(plain.values)}; als Zifferngruppen gelesen ('{left_v} {right_v}' "
            f"als {joined}) ergeben die Leerzeichen auf mehr als eine Weise {expected_count} "
            f"Werte; schreiben Sie Zahlen ohne Leerzeichen ({joined}) und trennen Sie Werte mit "
            f"'; ' ({left_v}; {right_v})",
        )
    path = next(p for (j, _), (w, p) in states.items() if j == need and w == 1)
    chars = list(norm)
    while path is not None:
        k, path = path
        chars[runs[k][0] - 1] = "\u202f"  # the same length: positions stay as typed
    try:
        grouped = _read("".join(chars), decimal_comma, expected_count, lang)
    except AnswerFormatError:
        return plain
    if len(grouped.values) != expected_count:
        return plain
    return Answer(grouped.values, grouped.rows, norm)


def parse_answer(
    text: str,
    *,
    decimal_comma: bool | None = None,
    expected_count: int | None = None,
    lang: Language | str | None = None,
) -> Answer:
    """Parse a student's answer (untrusted text) into exact and float values.

    Implements the grammar of this module's docstring (docs/conventions.md §5 "Decimal input" and
    §8 "Untrusted text"). The text is checked for length first, then NFC-normalised (never
    NFKC: full-width digits stay full-width and are refused), then screened character by
    character, then tokenized and parsed; nothing is evaluated by Python.

    Decimal commas (``decimal_comma``):

    * ``True``: a comma directly between two digits (``0,707``) is a decimal comma; a comma
      followed by a space, or after a non-digit, separates values. ``1,5,2`` is refused as
      ambiguous.
    * ``False``: every comma separates values (``1,5`` is two values).
    * ``None`` (auto): if the text has no comma between two digits, there is nothing to
      decide. Otherwise, if ``expected_count`` is given and exactly one of the two readings
      parses to that many values, that reading is used (``0,707`` with 1 expected is
      0.707, ``1,5`` with 2 expected is 1 and 5). Else these rules decide, in order: a chain
      ``1,0,0`` of digit-comma-digit-comma-digit, or any ``.`` in the text → commas separate;
      a ``;`` anywhere, or any comma followed by whitespace → a comma between digits is a
      decimal comma (so ``0,707; 0,5; 0,25`` is three numbers and ``(1,5, 2,5)`` is 1.5 and
      2.5). If none applies (``1,5`` alone) the answer is refused as ambiguous.

    Thousands separators are never read. In auto mode a number shaped like one (``1,000``,
    ``16,384``: one to three digits, then groups of exactly three) is refused as ambiguous
    when the text also uses a decimal point (``1,000.5``) or ``lang`` is English, unless
    ``expected_count`` rules that reading out (``159,160,157,156`` as four values).

    German thousands points are never read either: with ``lang="de"`` a point after a head of
    one to three digits (not starting with 0) and before exactly three digits (``54.500``,
    ``1.024``; also ``1.024.000`` and ``1.500,5``) is refused as ambiguous, with a message
    that says how to write the whole number (54500, 54 500) and the decimal (54,5). ``0.125``,
    ``3.14`` and ``1234.500`` keep their decimal point, and so does ``1.000`` where another
    number of the answer shows the points are decimal points (``1.000 0.920``).

    Digit groups: a no-break, narrow no-break or thin space between digit groups (see the
    module docstring) groups one number. Plain spaces do so only when ``expected_count`` is
    given, the answer read with every space separating values has more values than that,
    and exactly one grouping (heads of one to three digits at the start of a value, then
    whole groups of three) gives ``expected_count`` values: ``140 72 54 500`` with 3 expected
    is 140, 72, 54500. When two groupings give it (``1 500 2 500`` with 3 expected) the
    answer is refused as ambiguous; when none does, it is returned as read.

    ``expected_count`` only disambiguates; an answer with another number of values is
    returned as read (the caller reports the wrong count).

    Parameters
    ----------
    text : str
        What the student typed.
    decimal_comma : bool or None
        See above.
    expected_count : int or None
        The number of values the exercise expects, if known.
    lang : "de", "en" or None
        The language the student answers in, if known: in English (decimal points) a comma
        before a group of three digits may be a thousands separator, in German a point
        before a group of three digits may be a thousands point (see above).

    Returns
    -------
    Answer
        The values in reading order, the row lengths if rows were written, and the text.

    Raises
    ------
    AnswerFormatError
        For any text outside the grammar or the limits (``MAX_LENGTH``, ``MAX_DEPTH``,
        ``MAX_DIGITS``, ``MAX_EXPONENT``, ``MAX_POWER``, ``MAX_VALUES``, ``MAX_MAGNITUDE``,
        ``MIN_MAGNITUDE``), division by zero and square roots of negative numbers; the
        message says what was expected and where. Unparseable is not wrong.

    Example
    -------
    >>> parse_answer("sqrt(2)/2, 1/4").values[1]
    Scalar(value=0.25, exact=Fraction(1, 4), places=None)
    >>> [s.exact for s in parse_answer("0,707; 0,5; 0,25").values]
    [Fraction(707, 1000), Fraction(1, 2), Fraction(1, 4)]
    >>> parse_answer("[158 133; 113 108]").rows
    (2, 2)
    """
    if expected_count is not None and (
        isinstance(expected_count, bool)
        or not isinstance(expected_count, int)
        or expected_count < 1
    ):
        raise ValueError("expected_count must be a positive int or None")
    norm = _prepare(text)
    if lang == Language.DE:
        _refuse_german_point(norm)
    ans = _read(norm, decimal_comma, expected_count, lang)
    if expected_count is not None and len(ans.values) > expected_count:
        return _plain_groups(norm, ans, decimal_comma, expected_count, lang)
    return ans


def _read(
    norm: str,
    decimal_comma: bool | None,
    expected_count: int | None,
    lang: Language | str | None,
) -> Answer:
    """:func:`parse_answer` on the screened text, spaces read as written (no plain-space
    digit groups)."""
    if decimal_comma is None and "," in norm:
        _refuse_thousands(norm, expected_count, lang)
    if decimal_comma is None:
        if not _TIGHT_COMMA.search(norm):
            mode = False
        else:
            if expected_count is not None:
                found: dict[bool, tuple[list[list[_Item]], tuple[Scalar, ...]]] = {}
                for m in (True, False):
                    try:
                        found[m] = _parse_reading(norm, m, expected_count)
                    except AnswerFormatError:
                        pass
                matching = [m for m, r in found.items() if len(r[1]) == expected_count]
                if len(matching) == 1:
                    tree, values = found[matching[0]]
                    return Answer(values, _row_lengths(tree), norm)
            guess = _comma_heuristic(norm)
            if guess is None:
                m_ = _TIGHT_COMMA.search(norm)
                assert m_ is not None
                a, b = m_.group(1), m_.group(2)
                # in German a.b is itself ambiguous when b has three digits (1.500)
                point_de = (
                    ""
                    if lang == Language.DE and _GERMAN_POINT.fullmatch(f"{a}.{b}")
                    else f"schreiben Sie {a}.{b} (mit Punkt) oder "
                )
                raise _fail(
                    f"'{a},{b}' could be one number with a decimal comma ({a}.{b}) or two "
                    f"values ({a} and {b}); write {a}.{b}, or separate values with '; ' or "
                    "', ' (comma and space)",
                    m_.end(1),
                    norm,
                    de=f"„{a},{b}“ kann eine Zahl mit Dezimalkomma oder zwei Werte ({a} und {b}) "
                    f"bedeuten; {point_de}trennen Sie Werte mit "
                    "„; “ oder „, “ (Komma und Leerzeichen)",
                )
            mode = guess
    else:
        mode = bool(decimal_comma)
    tree, values = _parse_reading(norm, mode, expected_count)
    return Answer(values, _row_lengths(tree), norm)


def parse_int(text: str) -> int:
    """Parse an answer that must be one whole number (a count, a texel index, a level).

    Uses the grammar of :func:`parse_answer`, so ``12``, ``-3``, ``2^4`` and ``6/2`` are
    accepted; the value must be an exact integer (``3.0`` is 3, ``3.5`` is refused).

    Raises
    ------
    AnswerFormatError
        If the text is not one exact whole number.

    Example
    -------
    >>> parse_int(" 2^4 ")
    16
    """
    ans = parse_answer(text, expected_count=1)
    if len(ans.values) != 1:
        raise _fail(
            f"expected one whole number, found {len(ans.values)} values",
            None,
            text,
            de=f"erwartet wird eine einzelne ganze Zahl, die Antwort hat {len(ans.values)} Werte",
        )
    ex = ans.values[0].exact
    if ex is None or ex.denominator != 1:
        raise _fail(
            "expected a whole number (like 3 or -12)",
            None,
            text,
            de="erwartet wird eine ganze Zahl (wie 3 oder -12)",
        )
    return int(ex)


_CHOICE_STRIP = " \t\u00a0\u202f\u2009\n\r"


def parse_choice(text: str, options: Sequence[str]) -> str:
    """Parse a multiple-choice answer: one of ``options``, case-insensitive.

    Accepts the option itself (``B``, ``b``, ``linear``) and the letter forms ``b)``,
    ``(b)``, ``[b]``, ``b.`` with surrounding whitespace. The same length limit and the same
    refusal of control, zero-width and text-direction characters as :func:`parse_answer`
    apply (letters of any script are allowed, since options may be words).

    Returns
    -------
    str
        The matching entry of ``options``, spelled as in ``options``.

    Raises
    ------
    AnswerFormatError
        If the text matches no option; the message lists the options.
    DomainError
        If two options are equal ignoring case (a sheet error, not a student's).

    Example
    -------
    >>> parse_choice(" (b) ", ["A", "B", "C"])
    'B'
    """
    keys = [unicodedata.normalize("NFC", o).strip().casefold() for o in options]
    if len(set(keys)) != len(keys) or not keys:
        raise DomainError("Multiple-choice options must be non-empty and differ ignoring case.")
    if not isinstance(text, str):
        raise TypeError("an answer must be a str")
    if len(text) > MAX_LENGTH:
        raise _fail(
            f"the answer is longer than {MAX_LENGTH:,} characters",
            None,
            text,
            de=f"die Antwort ist länger als {_n_de(MAX_LENGTH)} Zeichen",
        )
    norm = unicodedata.normalize("NFC", text)
    for i, ch in enumerate(norm):
        cat = unicodedata.category(ch)
        if (cat in ("Cc", "Cf", "Cs", "Co", "Cn") and ch not in _CHOICE_STRIP) or ch in _BIDI:
            raise _fail(_refusal(ch), i, norm, de=_refusal(ch, Language.DE))
    s = norm.strip(_CHOICE_STRIP)
    candidates = [s]
    if len(s) >= 2 and (s[0], s[-1]) in (("(", ")"), ("[", "]")):
        candidates.append(s[1:-1].strip(_CHOICE_STRIP))
    if s.endswith((")", ".")):
        candidates.append(s[:-1].strip(_CHOICE_STRIP))
    for cand in candidates:
        key = cand.casefold()
        if key in keys:
            return options[keys.index(key)]
    listed = ", ".join(options)
    raise _fail(
        f"expected one of: {listed}",
        None,
        norm,
        de=f"erwartet wird eine der Antwortmöglichkeiten: {listed}",
    )
