"""A conceptual multiple-choice question inside a kind (the light map's "why no moving
highlight", the bump map's "why Gouraud cannot show it"): named options, one of them
``"correct"``, every other one a named misconception whose message is the option's feedback.

A kind gives the question, its options' texts and the worked solution's reasoning as data
(German, English pairs); :func:`statement` and :func:`explain` write them.

Sheet form: ``options = ["correct", "resolution-only", …]`` (the order is the letters A, B, …;
``"correct"`` and at least :data:`MIN_WRONG_OPTIONS` others).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance
from cgtutor.errors import SheetError
from cgtutor.kinds import fields as schema
from cgtutor.kinds.base import Expected, Misconception, Solution, Statement, Step, tr

if TYPE_CHECKING:
    import random

#: The option that is right.
CORRECT = "correct"
#: The letters the options are answered with.
LETTERS = "ABCDEFGH"
#: At least this many wrong options.
MIN_WRONG_OPTIONS = 3
#: The fields of a sheet's choice question.
FIELDS = ("question", "options")


def question_of(
    params: Mapping[str, Any], questions: Sequence[str], *, exercise: str | None
) -> str:
    """Which of a kind's ``questions`` the sheet asks (the first, its value question, by
    default)."""
    q = params.get("question", questions[0])
    if q not in questions:
        raise SheetError(f"expected one of {', '.join(questions)}; got {q!r}",
                         exercise=exercise, field="question",
                         message_de=f"erwartet wird einer der Werte {', '.join(questions)}; "
                         f"angegeben ist {schema.quote(q)}")  # fmt: skip
    return str(q)


def validate(
    params: Mapping[str, Any], question: str, known: Sequence[str], *, exercise: str | None
) -> dict[str, Any]:
    """The sheet's choice question ``question`` with its options (:func:`validate_options`)."""
    schema.no_unknown(params, FIELDS, exercise=exercise)
    return {"question": question, "options": validate_options(params, known, exercise=exercise)}


def draw(rng: random.Random, question: str, known: Sequence[str]) -> dict[str, Any]:
    """A generated choice question: the ``known`` options shuffled."""
    opts = list(known)
    rng.shuffle(opts)
    return {"question": question, "options": opts}


def solve(options: Sequence[str]) -> tuple[Expected, tuple[Misconception, ...]]:
    """The key and the mistakes (every wrong option) of the question."""
    return expected(options), tuple(mistakes(options))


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


#: A text in German and English, or one text for both (a formula).
Text = tuple[str, str] | str
#: One step of a question's worked solution: its title, the formula, the reasoning.
Reasoning = tuple[tuple[str, str], Text, tuple[str, str]]


def _text(t: Text, lang: str) -> str:
    return t if isinstance(t, str) else tr(lang, de=t[0], en=t[1])


def explain(reasoning: Sequence[Reasoning], options: Sequence[str], lang: str) -> Solution:
    """The worked solution: a step per ``reasoning`` entry (title, formula, reasoning), the
    last one giving the right option's letter, which is also the answer."""
    letter_ = letter(options)
    steps = tuple(
        Step(
            title=_text(title, lang),
            formula=_text(formula, lang),
            substitution=_text(why, lang),
            exact=letter_ if k == len(reasoning) - 1 else "",
        )
        for k, (title, formula, why) in enumerate(reasoning)
    )
    return Solution(steps=steps, answer_exact=letter_, answer_decimal=letter_)
