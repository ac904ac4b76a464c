"""A conceptual multiple-choice question inside a kind (the light map's "why no moving
highlight", the bump map's "why Gouraud cannot show it"): named options, one of them
``"correct"``, every other one a named misconception whose message is the option's feedback.

Sheet form: ``options = ["correct", "resolution-only", …]`` (the order is the letters A, B, …;
``"correct"`` and at least :data:`MIN_WRONG_OPTIONS` others).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from cgtutor.answers import Tolerance
from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Misconception, Statement, tr

#: The option that is right.
CORRECT = "correct"
#: The letters the options are answered with.
LETTERS = "ABCDEFGH"
#: At least this many wrong options.
MIN_WRONG_OPTIONS = 3


def validate_options(
    params: Mapping[str, Any], known: Sequence[str], *, exercise: str | None
) -> list[str]:
    """The sheet's ``options`` (default: ``known`` in order): known names, none twice,
    ``"correct"`` and at least :data:`MIN_WRONG_OPTIONS` others, at most ``len(LETTERS)``."""
    raw = params.get("options", list(known))
    if not isinstance(raw, Sequence) or isinstance(raw, str):
        raise SheetError(
            "expected a list of option names",
            exercise=exercise,
            field="options",
            message_de="erwartet wird eine Liste von Namen der Antwortmöglichkeiten",
        )
    out: list[str] = []
    for k, o in enumerate(raw):
        schema.choice(o, tuple(known), exercise=exercise, field=f"options[{k}]")
        if o in out:
            raise SheetError(
                f"{o} is listed twice",
                exercise=exercise,
                field="options",
                message_de=f"„{o}“ steht zweimal in der Liste",
            )
        out.append(o)
    if CORRECT not in out or len(out) - 1 < MIN_WRONG_OPTIONS or len(out) > len(LETTERS):
        raise SheetError(
            f"the options need {CORRECT!r} and at least {MIN_WRONG_OPTIONS} others (at most "
            f"{len(LETTERS)} in all)",
            exercise=exercise,
            field="options",
            message_de=f"die Antwortmöglichkeiten brauchen „{CORRECT}“ und mindestens "
            f"{MIN_WRONG_OPTIONS} weitere (höchstens {len(LETTERS)} insgesamt)",
        )
    return out


def expected(options: Sequence[str]) -> Expected:
    """The key: the letter of ``"correct"``."""
    return Expected(
        values=(Fraction(list(options).index(CORRECT)),), labels=("choice",),
        tolerance=Tolerance.absolute(0), choices=tuple(LETTERS[: len(options)]), integer=True,
    )  # fmt: skip


def mistakes(options: Sequence[str]) -> list[Misconception]:
    """Every wrong option, as the misconception of its name."""
    return [Misconception(o, (Fraction(k),)) for k, o in enumerate(options) if o != CORRECT]


def letter(options: Sequence[str]) -> str:
    """The right option's letter."""
    return LETTERS[list(options).index(CORRECT)]


def statement(
    question: tuple[str, str], options: Sequence[str], texts: Mapping[str, tuple[str, str]],
    lang: str,
) -> Statement:  # fmt: skip
    """The question (German, English), then one line per option ``A) …`` (``texts`` maps
    an option's name to its German and English text), and the answer format."""
    lines = [
        f"{LETTERS[k]}) {tr(lang, de=texts[o][0], en=texts[o][1])}" for k, o in enumerate(options)
    ]
    text = tr(lang, de=question[0], en=question[1]) + "\n" + "\n".join(lines)
    letters = ", ".join(LETTERS[: len(options)])
    fmt = tr(
        lang,
        de=f"Antwort: ein Buchstabe ({letters}), z. B. B",
        en=f"Answer: one letter ({letters}), e.g. B",
    )
    return Statement(text=text, answer_format=fmt)
