"""Tests for cgtutor.answers: the answer grammar, its limits, tolerances and canonical text.

Expected exact values are worked out by hand in the comments (or with Fraction); irrational
values are compared with math.sqrt / math.pi, which are correctly rounded for these inputs.
"""

from __future__ import annotations

import decimal
import math
import unicodedata
from fractions import Fraction as F  # noqa: N817 (short name keeps tables readable)

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cgtutor.answers import (
    DEFAULT_TOLERANCE,
    FLOAT_SLACK_RELATIVE,
    MAX_DEPTH,
    MAX_DIGITS,
    MAX_EXPONENT,
    MAX_LENGTH,
    MAX_POWER,
    MAX_VALUES,
    Answer,
    Scalar,
    Tolerance,
    ToleranceKind,
    canonical_text,
    format_number,
    parse_answer,
    parse_choice,
    parse_int,
)
from cgtutor.errors import AnswerFormatError, DomainError

#: A parsed irrational (50 working digits, rounded once to the nearest double) against math's
#: float expression of it, which rounds at every step: about two ulps (2⁻⁵² ≈ 2.2e-16).
IRRATIONAL_REL = 4e-16
#: ((1.000000001^64)^64)^64 (exact while small, then 50 digits) against an 80-digit decimal
#: oracle rounded once: a few ulps (≈ 4.5·2⁻⁵²).
NESTED_POWER_REL = 1e-15


def exact(text: str, **kw: object) -> tuple[F | None, ...]:
    return tuple(s.exact for s in parse_answer(text, **kw).values)  # type: ignore[arg-type]


def refused(text: str, **kw: object) -> AnswerFormatError:
    with pytest.raises(AnswerFormatError) as info:
        parse_answer(text, **kw)  # type: ignore[arg-type]
    return info.value


# ----------------------------------------------------------------------------------------
# Accepted numbers, with exact values worked out by hand
# ----------------------------------------------------------------------------------------

ACCEPTED: list[tuple[str, tuple[F, ...]]] = [
    ("7", (F(7),)),
    ("0.707", (F(707, 1000),)),
    (".5", (F(1, 2),)),
    ("5.", (F(5),)),
    ("0.29", (F(29, 100),)),  # never 0.28999999999999998 first (docs/conventions.md §5)
    ("1e-3", (F(1, 1000),)),
    ("2.5E+2", (F(250),)),  # 2.5 · 100
    ("1E2", (F(100),)),
    ("1/4", (F(1, 4),)),
    ("-3/4", (F(-3, 4),)),
    ("\u22123", (F(-3),)),  # U+2212 MINUS SIGN
    ("\u20132", (F(-2),)),  # U+2013 EN DASH
    ("1e\u22122", (F(1, 100),)),  # minus sign in an exponent
    ("+2", (F(2),)),
    ("2*-3", (F(-6),)),
    ("2--3", (F(5),)),  # 2 − (−3)
    ("1-2", (F(-1),)),
    ("1 - 2", (F(-1),)),
    ("3·4", (F(12),)),
    ("3×4", (F(12),)),
    ("3⋅4", (F(12),)),
    ("6÷4", (F(3, 2),)),
    ("2^10", (F(1024),)),
    ("2**3", (F(8),)),
    ("2^-1", (F(1, 2),)),
    ("2^(-3)", (F(1, 8),)),
    ("(1/2)^2", (F(1, 4),)),
    ("-2^2", (F(-4),)),  # −(2²): power binds tighter than the sign
    ("(-2)^2", (F(4),)),
    ("(1+2)*3", (F(9),)),
    ("1+2*3", (F(7),)),
    ("8/4/2", (F(1),)),  # left associative: (8/4)/2
    ("sqrt(9/4)", (F(3, 2),)),  # perfect squares stay exact
    ("√(9/4)", (F(3, 2),)),
    ("sqrt(0.25)", (F(1, 2),)),
    ("√16", (F(4),)),
    ("2√9", (F(6),)),
    ("sqrt(0)", (F(0),)),
    ("SQRT(4)", (F(2),)),
    ("[0.5]", (F(1, 2),)),
    ("((((1))))", (F(1),)),
    ("1e300", (F(10) ** 300,)),
    ("1e-300", (F(1, 10**300),)),
    ("-0", (F(0),)),
    ("0.000", (F(0),)),
    ("  42\n", (F(42),)),
]


@pytest.mark.parametrize(("text", "want"), ACCEPTED)
def test_accepted_exact(text: str, want: tuple[F, ...]) -> None:
    ans = parse_answer(text)
    assert tuple(s.exact for s in ans.values) == want
    # the float is the correctly rounded exact value
    assert tuple(s.value for s in ans.values) == tuple(float(w) for w in want)


def test_negative_zero_is_plain_zero() -> None:
    v = parse_answer("-0").values[0].value
    assert v == 0 and math.copysign(1.0, v) == 1.0


IRRATIONAL: list[tuple[str, float]] = [
    ("sqrt(2)/2", math.sqrt(2) / 2),
    ("√2/2", math.sqrt(2) / 2),  # √ binds to the following atom: (√2)/2
    ("√(2)", math.sqrt(2)),
    ("2√3", 2 * math.sqrt(3)),
    ("2sqrt(3)", 2 * math.sqrt(3)),
    ("pi", math.pi),
    ("π", math.pi),
    ("PI/2", math.pi / 2),
    ("2π", 2 * math.pi),
    ("-2√3", -2 * math.sqrt(3)),
    ("sqrt(1/3)", math.sqrt(F(1, 3))),
    ("1/sqrt(2)", 1 / math.sqrt(2)),
]


@pytest.mark.parametrize(("text", "want"), IRRATIONAL)
def test_accepted_irrational(text: str, want: float) -> None:
    (s,) = parse_answer(text).values
    assert s.exact is None
    assert math.isclose(s.value, want, rel_tol=IRRATIONAL_REL)


def test_irrational_float_is_correctly_rounded() -> None:
    # 50 working digits, rounded once: sqrt(2)/2 = 0.70710678118654752440… → nearest double
    assert parse_answer("sqrt(2)/2").values[0].value == 0.7071067811865476
    assert parse_answer("pi").values[0].value == math.pi
    # √3·2 = 3.46410161513775458705… ; the nearest double is 3.4641016151377544
    assert parse_answer("2√3").values[0].value == 3.4641016151377544


def test_powers_of_roots() -> None:
    # 2·(√3)² = 6; the root is irrational so the value is a float, but an exact 6.0
    (s,) = parse_answer("2√3^2").values
    assert s.value == 6.0 and s.exact is None
    assert parse_answer("sqrt(2)^2").values[0].value == 2.0


# ----------------------------------------------------------------------------------------
# Structures
# ----------------------------------------------------------------------------------------

STRUCTURES: list[tuple[str, tuple[F, ...] | None, tuple[int, ...] | None]] = [
    ("(1, 2, 3)", (F(1), F(2), F(3)), None),
    ("[1, 2, 3]", (F(1), F(2), F(3)), None),
    ("[1; 2; 3]", (F(1), F(2), F(3)), None),  # a column: rows of one value are no matrix
    ("1 2 3", (F(1), F(2), F(3)), None),
    ("1, 2, 3", (F(1), F(2), F(3)), None),
    ("1,2,3", (F(1), F(2), F(3)), None),
    ("1 -2 3", (F(1), F(-2), F(3)), None),  # sign rule: '-' after a space starts a value
    ("1 +2", (F(1), F(2)), None),
    ("1\t2\u00a03\u202f4\u20095", (F(1), F(2), F(3), F(4), F(5)), None),
    ("sqrt(4) 1/2 0.25", (F(2), F(1, 2), F(1, 4)), None),
    ("(0.5, 0.5) 0.25", (F(1, 2), F(1, 2), F(1, 4)), None),
    ("(1/2, -1/2, 0)", (F(1, 2), F(-1, 2), F(0)), None),
    ("[158 133; 113 108]", (F(158), F(133), F(113), F(108)), (2, 2)),
    ("[158, 133; 113, 108]", (F(158), F(133), F(113), F(108)), (2, 2)),
    ("158 133\n113 108", (F(158), F(133), F(113), F(108)), (2, 2)),
    ("158 133\r\n\r\n113 108\n", (F(158), F(133), F(113), F(108)), (2, 2)),
    ("1 2; 3 4; 5 6", tuple(F(i) for i in range(1, 7)), (2, 2, 2)),
    ("[[1, 2], [3, 4]]", (F(1), F(2), F(3), F(4)), (2, 2)),
    ("[[1,2],[3,4]]", (F(1), F(2), F(3), F(4)), (2, 2)),
    ("(1, 2) (3, 4)", (F(1), F(2), F(3), F(4)), (2, 2)),
    ("[\n1 2\n3 4\n]", (F(1), F(2), F(3), F(4)), (2, 2)),
    ("1,\n2", (F(1), F(2)), None),  # a line break after ',' continues the row
    (
        "159 160 133 133 / 157 156 133 133",
        tuple(F(v) for v in (159, 160, 133, 133, 157, 156, 133, 133)),
        (4, 4),
    ),
    ("1 2 / 3 4 / 5 6", tuple(F(i) for i in range(1, 7)), (2, 2, 2)),
    ("1/2 3/4 / 5 6", (F(1, 2), F(3, 4), F(5), F(6)), (2, 2)),  # tight slashes divide
    ("1 / 2", (F(1, 2),), None),  # rows of one value: the slash divides
    ("sqrt(2) / 2", None, None),  # checked below: division
    ("6 / 2 / 3", (F(1),), None),
    ("1 2 3 / 4", None, None),  # second "row" has one value: division, 1, 2, 3/4
]


@pytest.mark.parametrize(("text", "want", "rows"), STRUCTURES)
def test_structures(text: str, want: tuple[F, ...] | None, rows: tuple[int, ...] | None) -> None:
    ans = parse_answer(text)
    if want is not None:
        assert tuple(s.exact for s in ans.values) == want
    assert ans.rows == rows
    assert ans.text == text


def test_spaced_slash_falls_back_to_division() -> None:
    assert parse_answer("sqrt(2) / 2").values[0].value == math.sqrt(2) / 2
    assert exact("1 2 3 / 4") == (F(1), F(2), F(3, 4))


def test_answer_is_frozen_and_has_floats() -> None:
    ans = parse_answer("1/2, 1/4")
    assert isinstance(ans, Answer)
    assert ans.floats == (0.5, 0.25)
    with pytest.raises(AttributeError):
        ans.text = "x"  # type: ignore[misc]


# ----------------------------------------------------------------------------------------
# Decimal commas (the documented auto rule)
# ----------------------------------------------------------------------------------------


def test_german_list_is_three_numbers() -> None:
    assert exact("0,707; 0,5; 0,25") == (F(707, 1000), F(1, 2), F(1, 4))


@pytest.mark.parametrize(
    ("text", "count", "want"),
    [
        ("0,707", 1, (F(707, 1000),)),
        ("1,5", 2, (F(1), F(5))),
        ("1,5", 1, (F(3, 2),)),
        ("1,5e3", 1, (F(1500),)),
        ("1,5 2,5", 2, (F(3, 2), F(5, 2))),
        ("1,5 2,5", 4, (F(1), F(5), F(2), F(5))),
        ("(1,0) (0,1)", 4, (F(1), F(0), F(0), F(1))),
    ],
)
def test_expected_count_disambiguates(text: str, count: int, want: tuple[F, ...]) -> None:
    assert exact(text, expected_count=count) == want


@pytest.mark.parametrize(
    ("text", "want"),
    [
        ("(1,5, 2,5)", (F(3, 2), F(5, 2))),  # comma + space separates, tight comma is decimal
        ("[1,5; 2,5]", (F(3, 2), F(5, 2))),  # ';' present → decimal comma
        ("1,0,0", (F(1), F(0), F(0))),  # a chain cannot be decimals
        ("1.5,2", (F(3, 2), F(2))),  # '.' present → commas separate
        ("[[1,2],[3,4]]", (F(1), F(2), F(3), F(4))),  # tight comma after ']' separates
        ("1, 5", (F(1), F(5))),  # comma + space always separates
        ("0,5; 1", (F(1, 2), F(1))),
    ],
)
def test_auto_comma_rules(text: str, want: tuple[F, ...]) -> None:
    assert exact(text) == want


@pytest.mark.parametrize("text", ["0,707", "1,5", "0,5 0,25", "(1,2)*3"])
def test_auto_comma_ambiguous_is_refused(text: str) -> None:
    err = refused(text)
    assert "decimal comma" in str(err)
    assert err.position is not None and text[err.position] == ","


def test_ambiguous_without_matching_count_is_refused() -> None:
    refused("1,5", expected_count=3)


def test_count_mismatch_is_returned_not_refused() -> None:
    # expected_count only disambiguates; the caller reports a wrong count
    assert len(parse_answer("1, 2", expected_count=3).values) == 2


def test_explicit_decimal_comma() -> None:
    assert exact("0,707", decimal_comma=True) == (F(707, 1000),)
    assert exact("1,5, 2", decimal_comma=True) == (F(3, 2), F(2))
    assert exact("1,5", decimal_comma=False) == (F(1), F(5))
    assert exact("0,707", decimal_comma=False) == (F(0), F(707))
    assert "ambiguous" in str(refused("1,5,2", decimal_comma=True))
    assert "both" in str(refused("1.000,5", decimal_comma=True))


def test_expected_count_must_be_positive() -> None:
    with pytest.raises(ValueError):
        parse_answer("1", expected_count=0)


# ----------------------------------------------------------------------------------------
# Error messages and positions
# ----------------------------------------------------------------------------------------


def test_error_message_names_position_and_expectation() -> None:
    err = refused("1 + 2/")
    assert str(err) == "at character 7: expected a number after '/', found the end of the answer."
    assert err.position == 6 and err.text == "1 + 2/"


@pytest.mark.parametrize(
    ("text", "fragment", "pos"),
    [
        ("1\u200b2", "U+200B ZERO WIDTH SPACE is not allowed", 1),
        ("\u202e12", "U+202E RIGHT-TO-LEFT OVERRIDE is not allowed", 0),
        ("１２", "U+FF11 FULLWIDTH DIGIT ONE is not allowed", 0),
        ("1\x002", "U+0000 NULL", 1),
        ("\x07", "U+0007 BELL", 0),
        ("1\ufeff", "U+FEFF ZERO WIDTH NO-BREAK SPACE", 1),
        ("1\u2066", "U+2066 LEFT-TO-RIGHT ISOLATE", 1),
        ("ä", "U+00E4 LATIN SMALL LETTER A WITH DIAERESIS", 0),
        ("2α", "U+03B1 GREEK SMALL LETTER ALPHA", 1),
        ("😀", "U+1F600 GRINNING FACE", 0),
        ("1_000", "U+005F LOW LINE", 1),
        ("x", "the word 'x' is not allowed", 0),
        ("nan", "'nan'", 0),
        ("-inf", "'inf'", 1),
        ("Infinity", "'infinity'", 0),
        ("1/0", "division by zero", 1),
        ("sqrt(-1)", "square root of a negative number", 0),
        ("9**9**9", "cannot be chained", 4),
        ("2^65", "at most 64", 2),
        ("2^0.5", "whole number", 2),
        ("((1", "never closed", 3),
        ("(1]", "expected ')'", 2),
        ("2(3)", "expected an operator or a separator", 1),
        ("1..2", "second decimal point", 2),
        ("--1", "two signs in a row", 1),
        ("(1, 2)*3", "cannot be multiplied", 0),
        ("sqrt 2", "expected '(' after 'sqrt'", 5),
        ("0^0", "0^0 is undefined", 1),
        ("()", "empty", 1),
        ("", "empty", None),
    ],
)
def test_specific_refusals(text: str, fragment: str, pos: int | None) -> None:
    err = refused(text)
    assert fragment in str(err)
    assert err.position == pos
    assert str(err).endswith(".")


def test_nfc_not_nfkc() -> None:
    # NFC composes a + combining diaeresis into ä (refused as a letter); NFKC would have
    # turned the full-width digits into ASCII digits, NFC keeps (and refuses) them.
    assert "U+00E4" in str(refused("a\u0308"))
    assert unicodedata.normalize("NFC", "１") == "１"
    refused("１")


# ----------------------------------------------------------------------------------------
# Limits
# ----------------------------------------------------------------------------------------


def test_length_limit() -> None:
    ok = "1" + " " * (MAX_LENGTH - 1)
    assert exact(ok) == (F(1),)
    err = refused(ok + " ")
    assert "at most 4,000" in str(err)


def test_length_is_checked_before_conversion() -> None:
    # a 100,000-digit number is refused by the length check (no int() of it is attempted)
    err = refused("9" * 100_000)
    assert "100,000 characters" in str(err)


def test_depth_limit() -> None:
    assert exact("(" * MAX_DEPTH + "1" + ")" * MAX_DEPTH) == (F(1),)
    assert "nested" in str(refused("(" * (MAX_DEPTH + 1) + "1" + ")" * (MAX_DEPTH + 1)))
    assert "nested" in str(refused("√" * (MAX_DEPTH + 1) + "2"))
    # 1,000 levels: the depth error, never a RecursionError
    assert "nested" in str(refused("(" * 1000 + "1" + ")" * 1000))
    assert "nested" in str(refused("[" * 1000))


def test_digit_limit() -> None:
    assert exact("1" * MAX_DIGITS) == (F(int("1" * MAX_DIGITS)),)
    assert exact("0." + "5" * (MAX_DIGITS - 1)) == (
        F(int("5" * (MAX_DIGITS - 1)), 10 ** (MAX_DIGITS - 1)),
    )
    assert "at most 60 digits" in str(refused("1" * (MAX_DIGITS + 1)))
    assert "at most 60 digits" in str(refused("0." + "5" * MAX_DIGITS))


def test_exponent_limits() -> None:
    assert exact("1e300") == (F(10) ** 300,)
    assert "too large" in str(refused("1e301"))  # within the exponent limit, beyond 1e300
    assert "too small" in str(refused("1e-301"))
    assert "too large" in str(refused(f"1e{MAX_EXPONENT}"))
    assert "overflow" in str(refused(f"1e{MAX_EXPONENT + 1}"))
    assert "overflow" in str(refused("1e999"))
    assert "too small" in str(refused("1e-999"))
    assert "exponent" in str(refused("1e"))
    assert "too large" in str(refused("1e300*10"))
    assert "too small" in str(refused("1e-200*1e-200"))


def test_power_limits() -> None:
    assert exact(f"2^{MAX_POWER}") == (F(2**MAX_POWER),)
    assert exact(f"2^-{MAX_POWER}") == (F(1, 2**MAX_POWER),)
    assert "too large" in str(refused(f"2^{MAX_POWER + 1}"))
    assert "too large" in str(refused("(10^60)^64"))
    assert "too small" in str(refused("(10^-60)^64"))
    # nested powers of a value near 1 stay bounded: exact while small, then 50 digits
    (s,) = parse_answer("((1.000000001^64)^64)^64").values
    assert s.exact is None
    # oracle: 80-digit decimal arithmetic of 1.000000001^262144 (64³ = 262144)
    with decimal.localcontext() as ctx:
        ctx.prec = 80
        want = float(decimal.Decimal("1.000000001") ** (64**3))
    assert math.isclose(s.value, want, rel_tol=NESTED_POWER_REL)


def test_value_count_limit() -> None:
    assert len(parse_answer(" ".join(["1"] * MAX_VALUES)).values) == MAX_VALUES
    assert "at most 1,024 values" in str(refused(" ".join(["1"] * (MAX_VALUES + 1))))


# ----------------------------------------------------------------------------------------
# Hostile corpus: every entry must be refused with AnswerFormatError
# ----------------------------------------------------------------------------------------

HOSTILE: list[str] = [
    "__import__('os').system('ls')",
    "lambda: 0",
    "().__class__",
    "x.__dict__",
    "exec('1')",
    "eval('1')",
    "f'{1}'",
    "open('/etc/passwd')",
    "1 if 1 else 2",
    "[i for i in range(9)]",
    "9**9**9",
    "10^(10^10)",
    "2**1000000",
    "'1'*10**6",
    "9" * 100_000,
    "1e999",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "１２",
    "1\u200b000",
    "\u202e1\u202c",
    "1\x00",
    "\x07",
    "\x1b[2J",
    "sqrt(-1)",
    "1/0",
    "(" * 1000 + "1" + ")" * 1000,
    "((((",
    "))))",
    "😀",
    "0x1F",
    "0b101",
    "1_000",
    "1..2",
    "1.2.3",
    "'; DROP TABLE students; --",
    "1; DROP TABLE students",
    "$(rm -rf /)",
    "`reboot`",
    "| cat /etc/passwd",
    "1 && ls",
    "{1: 2}",
    "1 == 1",
    "a = 1",
    "print(1)",
    "import os",
    "1j",
    "2e",
    "e",
    "1 % 2",
    "\\x41",
    "<script>alert(1)</script>",
    "=cmd|' /C calc'!A0",  # CSV formula injection
    "@SUM(1+1)",
    "1e-999",
    "0/0",
    "(1,2)^2",
    "√-4",
    "sqrt()",
    "",
    " \n\t ",
    "1,",
    ",1",
    "1;;2",
    "-",
    "+",
    "*2",
    "2^",
    "2^^2",
    "(1]",
    "∞",
    "１.５",
    "١٢",  # Arabic-Indic digits
    "\ud800",  # lone surrogate
    "1\u0000" * 10,
    "\u2028",  # LINE SEPARATOR
    "2**-1000",
    "(10^60)^64",
]


@pytest.mark.parametrize("text", HOSTILE, ids=[repr(h[:25]) for h in HOSTILE])
def test_hostile_corpus_is_refused(text: str) -> None:
    assert len(HOSTILE) >= 40
    err = refused(text)
    assert isinstance(err.args[0], str) and err.args[0]


# ----------------------------------------------------------------------------------------
# Fuzzing: only an Answer or an AnswerFormatError, nothing else
# ----------------------------------------------------------------------------------------

VALID = [
    "0.707",
    "sqrt(2)/2",
    "√2/2, 1/4",
    "(1, 2, 3)",
    "[158 133; 113 108]",
    "159 160 133 133 / 157 156 133 133",
    "0,707; 0,5; 0,25",
    "2√3 -1 2^-2",
    "1e-3 2.5E+2",
    "(1/2)^2 π",
]
ALPHABET = list("0123456789.,;:+-*/^()[] \n\teEπ√·×_'x") + [
    "sqrt",
    "pi",
    "**",
    "\u2212",
    "\u00a0",
    "\u200b",
    "\u202e",
    "\x00",
    "１",
    "nan",
    "9" * 70,
    "(" * 20,
    "e999",
]


def _only_answer_or_format_error(text: str, **kw: object) -> None:
    try:
        ans = parse_answer(text, **kw)  # type: ignore[arg-type]
    except AnswerFormatError as err:
        assert str(err)
        return
    assert isinstance(ans, Answer)
    for s in ans.values:
        assert math.isfinite(s.value)
        if s.exact is not None:
            assert s.value == float(s.exact)


@settings(deadline=None, max_examples=500)
@given(st.text(max_size=200))
def test_fuzz_arbitrary_text(text: str) -> None:
    _only_answer_or_format_error(text)


@st.composite
def mutated(draw: st.DrawFn) -> str:
    text = draw(st.sampled_from(VALID))
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["insert", "delete", "replace", "duplicate"]))
        piece = draw(st.sampled_from(ALPHABET))
        if op == "insert":
            text = text[:i] + piece + text[i:]
        elif op == "delete":
            text = text[:i] + text[i + 1 :]
        elif op == "replace":
            text = text[:i] + piece + text[i + 1 :]
        else:
            text = text[:i] + text[i:] * 2
    return text


@settings(deadline=None, max_examples=500, suppress_health_check=[HealthCheck.too_slow])
@given(mutated(), st.sampled_from([None, True, False]), st.sampled_from([None, 1, 2, 3, 4]))
def test_fuzz_near_valid(text: str, dc: bool | None, count: int | None) -> None:
    _only_answer_or_format_error(text, decimal_comma=dc, expected_count=count)


# ----------------------------------------------------------------------------------------
# parse_int and parse_choice
# ----------------------------------------------------------------------------------------


def test_parse_int() -> None:
    assert parse_int("12") == 12
    assert parse_int(" -3 ") == -3
    assert parse_int("2^4") == 16
    assert parse_int("6/2") == 3
    assert parse_int("3.0") == 3
    for bad in ["3.5", "sqrt(2)", "1 2", "x", ""]:
        with pytest.raises(AnswerFormatError):
            parse_int(bad)


@pytest.mark.parametrize("text", ["B", "b", "b)", "(b)", "[B]", "b.", "  b \n", "\u00a0B"])
def test_parse_choice_letters(text: str) -> None:
    assert parse_choice(text, ["A", "B", "C"]) == "B"


def test_parse_choice_names_and_refusals() -> None:
    opts = ["nearest", "linear", "Mipmap-Linear"]
    assert parse_choice("LINEAR", opts) == "linear"
    assert parse_choice("mipmap-linear", opts) == "Mipmap-Linear"
    err = None
    with pytest.raises(AnswerFormatError) as info:
        parse_choice("cubic", opts)
    err = info.value
    assert "expected one of: nearest, linear, Mipmap-Linear" in str(err)
    with pytest.raises(AnswerFormatError, match="U\\+200B"):
        parse_choice("line\u200bar", opts)
    with pytest.raises(AnswerFormatError, match="U\\+202E"):
        parse_choice("\u202elinear", opts)
    with pytest.raises(AnswerFormatError):
        parse_choice("a" * (MAX_LENGTH + 1), opts)
    with pytest.raises(DomainError):
        parse_choice("a", ["A", "a"])


# ----------------------------------------------------------------------------------------
# Tolerances
# ----------------------------------------------------------------------------------------


def sc(text: str) -> Scalar:
    (s,) = parse_answer(text, decimal_comma=False).values
    return s


def test_places_band_is_inclusive_half_unit() -> None:
    t = Tolerance.places(2)
    # exact key 1/8 = 0.125: both 0.12 and 0.13 are exactly 0.005 away and pass
    assert t.accepts(sc("0.13"), F(1, 8))
    assert t.accepts(sc("0.12"), F(1, 8))
    # 0.13 − (0.125 − 1e-9) = 0.005000001 > 0.005: just outside, exact comparison
    assert not t.accepts(sc("0.13"), F(1, 8) - F(1, 10**9))
    assert not t.accepts(sc("0.131"), F(1, 8))  # 0.006 > 0.005
    assert t.accepts(sc("0.125"), F(1, 8))  # more precise is fine
    assert not t.accepts(sc("0.1"), F(1, 8))  # 0.025 off: not enough precision


def test_places_with_irrational_key() -> None:
    t = DEFAULT_TOLERANCE
    assert t == Tolerance.places(2)
    key = math.sqrt(2) / 2  # 0.7071…
    assert t.accepts(sc("0.71"), key)  # 0.0029 off
    assert t.accepts(sc("sqrt(2)/2"), key)
    assert not t.accepts(sc("0.70"), key)  # truncated: 0.0071 off
    assert not t.accepts(sc("0.72"), key)


def test_float_key_just_off_a_rounding_boundary() -> None:
    # float 1.005 is 1.00499999999999989…; a person rounds 1.005 to 1.01: 5.000000000000001e-3
    # off the float, within the 2^-45 relative slack. With an exact key there is no slack.
    t = Tolerance.places(2)
    assert t.accepts(sc("1.01"), 1.005)
    assert t.accepts(sc("1.00"), 1.005)
    assert t.accepts(sc("1.01"), F(1005, 1000))
    assert not t.accepts(sc("1.01"), F(1005, 1000) - F(1, 10**12))  # exact: 0.005000000001


def test_slack_is_tiny() -> None:
    assert FLOAT_SLACK_RELATIVE == F(1, 2**45)
    t = Tolerance.places(2)
    assert not t.accepts(sc("1.0051"), 1.0)  # slack does not widen the band noticeably


def test_absolute_relative_significant() -> None:
    assert Tolerance.absolute(0).accepts(sc("3"), 3)
    assert not Tolerance.absolute(0).accepts(sc("3.0001"), 3)
    a = Tolerance.absolute("0.01")
    assert a.value == F(1, 100)
    assert a.accepts(sc("0.51"), F(1, 2)) and not a.accepts(sc("0.5101"), F(1, 2))
    r = Tolerance.relative("0.01")  # 1 % of 200 = 2
    assert r.accepts(sc("202"), 200) and not r.accepts(sc("202.01"), 200)
    s3 = Tolerance.significant(3)
    # 12345 to 3 significant figures: 12300, band ½·10^(4−3+1) = 50
    assert s3.accepts(sc("12300"), 12345) and not s3.accepts(sc("12290"), 12345)
    # 0.0012345 → band ½·10^(−3−2) = 0.000005
    assert s3.accepts(sc("0.00123"), F(12345, 10**7))
    assert not s3.accepts(sc("0.00122"), F(12345, 10**7))
    assert s3.accepts(sc("0"), 0) and not s3.accepts(sc("0.001"), 0)
    assert ToleranceKind.PLACES == "places"


def test_accepts_plain_numbers() -> None:
    t = Tolerance.places(2)
    assert t.accepts_number(0.704, F(707, 1000))
    assert not t.accepts_number(F(69, 100), F(707, 1000))
    assert t.accepts(F(1, 2), 0.5)


def test_tolerance_validation() -> None:
    for bad in (
        lambda: Tolerance.places(-1),
        lambda: Tolerance.places(99),
        lambda: Tolerance.absolute(-1),
        lambda: Tolerance.significant(0),
        lambda: Tolerance.absolute(math.nan),
    ):
        with pytest.raises(DomainError):
            bad()
    with pytest.raises(DomainError):
        Tolerance.places(2).accepts(sc("1"), math.inf)


def test_describe() -> None:
    assert Tolerance.places(2).describe("de") == "auf 2 Nachkommastellen"
    assert Tolerance.places(2).describe("en") == "to 2 decimal places"
    assert Tolerance.places(1).describe("de") == "auf 1 Nachkommastelle"
    assert Tolerance.places(1).describe("en") == "to 1 decimal place"
    assert Tolerance.places(0).describe("en") == "rounded to whole numbers"
    assert Tolerance.significant(3).describe("en") == "to 3 significant figures"
    assert Tolerance.absolute("0.01").describe("de") == "mit einer Toleranz von ±0,01"
    assert Tolerance.absolute(0).describe("en") == "exactly"
    assert Tolerance.relative("0.01").describe("en") == "within 1 % (relative)"
    with pytest.raises(DomainError):
        Tolerance.places(2).describe("fr")


def test_canonical_places() -> None:
    assert Tolerance.places(3).canonical_places() == 3
    assert Tolerance.absolute(0).canonical_places() is None
    assert Tolerance.absolute("0.01").canonical_places() == 2  # ½·10^-2 ≤ 0.01 < ½·10^-1
    assert Tolerance.absolute("0.004").canonical_places() == 3
    assert Tolerance.relative("0.01").canonical_places() is None


# ----------------------------------------------------------------------------------------
# Writing numbers and the round trip
# ----------------------------------------------------------------------------------------


def test_format_number() -> None:
    assert format_number(math.sqrt(2) / 2, 2, "en") == "0.71"
    assert format_number(math.sqrt(2) / 2, 2, "de") == "0,71"
    assert format_number(F(1, 8), 2) == "0.13"  # half away from zero
    assert format_number(F(-1, 8), 2) == "-0.13"
    assert format_number(2.675, 2) == "2.68"  # the float as written, not its binary value
    assert format_number(F(-1, 1000), 2) == "0.00"  # no negative zero
    assert format_number(7, 0) == "7"
    assert format_number(F(1, 3), None) == "1/3"
    assert format_number(F(3, 8), None, "de") == "0,375"
    assert format_number(0.1, None) == "0.1"
    assert format_number(Scalar(0.5, F(1, 2)), 1) == "0.5"
    with pytest.raises(DomainError):
        format_number(math.inf, 2)
    with pytest.raises(DomainError):
        format_number(F(10) ** 70, 0)


def test_canonical_text_shapes() -> None:
    assert canonical_text([F(1, 2), 0.25], "de", 2) == "0,50; 0,25"
    assert canonical_text([F(1, 2), 0.25], "en", 2) == "0.50, 0.25"
    assert canonical_text([159, 160, 157, 156], "en", 0, rows=(2, 2)) == "159 160; 157 156"
    assert parse_answer("159 160; 157 156").rows == (2, 2)
    with pytest.raises(DomainError):
        canonical_text([1, 2, 3], "en", 0, rows=(2, 2))


finite_fraction = st.fractions(min_value=F(-(10**6)), max_value=F(10**6), max_denominator=10**6)


@settings(deadline=None, max_examples=200)
@given(
    st.lists(finite_fraction | st.floats(-1e6, 1e6), min_size=1, max_size=6),
    st.sampled_from(["de", "en"]),
    st.integers(0, 6),
)
def test_round_trip_places(values: list[F | float], lang: str, places: int) -> None:
    text = canonical_text(values, lang, places)
    for kw in ({"expected_count": len(values)}, {"decimal_comma": lang == "de"}):
        ans = parse_answer(text, **kw)
        assert len(ans.values) == len(values)
        for s, v in zip(ans.values, values, strict=True):
            x = F(repr(v)) if isinstance(v, float) else v
            # exactly the half-away-from-zero rounding of x to `places` places
            scaled = abs(x) * 10**places
            n = math.floor(scaled) + (1 if scaled - math.floor(scaled) >= F(1, 2) else 0)
            assert s.exact == F(n if x >= 0 else -n, 10**places)
            # and the rounded text is accepted by the matching tolerance
            assert Tolerance.places(places).accepts(s, v)


@settings(deadline=None, max_examples=150)
@given(
    st.lists(finite_fraction, min_size=1, max_size=6),
    st.sampled_from(["de", "en"]),
)
def test_round_trip_exact(values: list[F], lang: str) -> None:
    text = canonical_text(values, lang, None)
    ans = parse_answer(text, expected_count=len(values))
    assert tuple(s.exact for s in ans.values) == tuple(values)


@settings(deadline=None, max_examples=100)
@given(
    st.lists(st.integers(0, 255), min_size=4, max_size=4),
    st.sampled_from(["de", "en"]),
)
def test_round_trip_rows(values: list[int], lang: str) -> None:
    text = canonical_text(values, lang, 0, rows=(2, 2))
    ans = parse_answer(text)
    assert ans.rows == (2, 2)
    assert tuple(s.exact for s in ans.values) == tuple(F(v) for v in values)


def test_spaced_slash_rows_of_unequal_length_use_the_expected_count():
    # The slides' mip-map answer: levels 1 and 2 written as rows "158 133 / 113 108 / 128".
    ans = parse_answer("158 133 / 113 108 / 128", expected_count=5)
    assert [v.exact for v in ans.values] == [158, 133, 113, 108, 128]
    assert ans.rows == (2, 2, 1)
    # Without the count the last row of one value makes the slashes divisions.
    assert len(parse_answer("158 133 / 113 108 / 128").values) == 3
    # A lone spaced slash is still a division when one value is expected.
    assert parse_answer("1 / 2", expected_count=1).values[0].exact == F(1, 2)


# ----------------------------------------------------------------------------------------
# German messages: every format error has a German twin (the lecture's language)
# ----------------------------------------------------------------------------------------

#: English fragments that must not leak into a German message.
ENGLISH_MARKERS = ("at character", "expected", "is not allowed", "the answer", "number")


@pytest.mark.parametrize("text", HOSTILE, ids=[repr(h[:25]) for h in HOSTILE])
def test_hostile_corpus_has_german_messages(text: str) -> None:
    err = refused(text)
    assert err.message_de and err.message_de != str(err)
    assert err.localized("de") == err.message_de
    assert err.localized("en") == str(err)
    assert not any(m in err.message_de for m in ENGLISH_MARKERS), err.message_de
    if err.position is not None:
        assert err.message_de.startswith(f"bei Zeichen {err.position + 1}: ")


def test_german_messages_quoted() -> None:
    # the position prefix and the token descriptions in both grammatical cases
    err = refused("1,")
    assert str(err) == "at character 3: expected a number after ',', found the end of the answer."
    assert err.localized("de") == (
        "bei Zeichen 3: nach ',' wird eine Zahl erwartet, stattdessen folgt das Ende der Antwort."
    )
    err = refused("5[6")
    assert err.localized("de") == (
        "bei Zeichen 2: zwischen der Zahl '5' und '[' fehlt ein Rechenzeichen oder ein "
        "Trennzeichen."
    )
    # Unicode names stay English; the rest is German
    assert refused("１２").localized("de") == (
        "bei Zeichen 1: U+FF11 FULLWIDTH DIGIT ONE ist nicht erlaubt; verwenden Sie die Ziffern "
        "0-9."
    )
    # German thousands separator: 1.024, not 1,024
    assert refused(" ".join(["1"] * (MAX_VALUES + 1))).localized("de") == (
        "eine Antwort darf höchstens 1.024 Werte enthalten."
    )
    # a language other than "de" falls back to the English text
    assert refused("1/0").localized("en") == "at character 2: division by zero."
    assert refused("1/0").localized("fr") == "at character 2: division by zero."


def test_german_messages_of_parse_int_and_parse_choice() -> None:
    with pytest.raises(AnswerFormatError) as info:
        parse_int("3.5")
    assert info.value.localized("de") == "erwartet wird eine ganze Zahl (wie 3 oder -12)."
    with pytest.raises(AnswerFormatError) as info:
        parse_choice("d", ["A", "B", "C"])
    assert info.value.localized("de") == "erwartet wird eine der Antwortmöglichkeiten: A, B, C."
    with pytest.raises(AnswerFormatError) as info:
        parse_choice("a\u200b", ["A", "B"])
    assert info.value.localized("de").startswith("bei Zeichen 2: U+200B ZERO WIDTH SPACE ist ")


def test_german_message_survives_pickling() -> None:
    import pickle

    err = refused("9**9**9")
    back = pickle.loads(pickle.dumps(err))
    assert (str(back), back.message_de, back.position) == (
        str(err),
        err.message_de,
        err.position,
    )


def test_german_feedback_end_to_end() -> None:
    from cgtutor.kinds import get_kind
    from cgtutor.sheets.sheet import generate

    mip = get_kind("mipmap")
    params = generate("mipmap", 1).params
    de = mip.check(params, "9**9**9", "de")
    assert de.code == "format"
    assert de.feedback == (
        "Die Antwort ist nicht lesbar: bei Zeichen 5: Potenzen können nicht verkettet werden "
        "(a^b^c); der Exponent muss eine einzelne ganze Zahl sein."
    )
    # the English feedback is unchanged
    assert mip.check(params, "9**9**9", "en").feedback == (
        "The answer could not be read: at character 5: powers cannot be chained (a^b^c); "
        "the exponent must be one whole number."
    )
    assert mip.check(params, "１２", "de").feedback == (
        "Die Antwort ist nicht lesbar: bei Zeichen 1: U+FF11 FULLWIDTH DIGIT ONE ist nicht "
        "erlaubt; verwenden Sie die Ziffern 0-9."
    )
    # answers read word by word (wrap modes: texel indices or 'Rand'), also nested errors
    wrap = get_kind("wrap")
    wparams = generate("wrap", 1).params
    assert wrap.check(wparams, "rand foo", "de").feedback == (
        "Die Antwort ist nicht lesbar: bei Zeichen 6: „foo“ ist kein Texelindex und nicht das "
        "Wort „Rand“ (oder „border“)."
    )
    assert wrap.check(wparams, "rand foo", "en").feedback == (
        "The answer could not be read: at character 6: 'foo' is not a texel index or the word "
        "'border'."
    )
    nested = wrap.check(wparams, "1 9**9**9", "de").feedback
    assert nested.startswith("Die Antwort ist nicht lesbar: bei Zeichen 3: „9**9**9“: bei ")
    assert "at character" not in nested and "Potenzen" in nested
