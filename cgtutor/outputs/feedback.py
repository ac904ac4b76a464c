"""The feedback a learning platform gives, taken from the kinds: for each named misconception
(:meth:`~cgtutor.kinds.base.Kind.misconceptions`) its answer, at 0 %, with the message
``cgtutor check`` gives (:meth:`~cgtutor.kinds.base.Kind.message`).

Moodle's cloze fields and GIFT's numerical and short-answer items are graded one value at a
time, so a wrong answer is offered per component: the value the mistake gives there, with the
exercise's tolerance. A component value the key's tolerance accepts is left out (the right
answer catches it, as in ``check``); values that two mistakes share become one wrong answer
whose feedback names both.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from cgtutor.kinds.base import Expected, Kind, Misconception, Number, tr
from cgtutor.records import Record, replace


class WrongAnswer(Record):
    """One wrong answer to offer: its value (a number, or the index of a choice), its text
    as a student writes it, the misconception codes that give it, and their feedback."""

    value: Number
    text: str
    codes: tuple[str, ...]
    feedback: str


def right_feedback(lang: str) -> str:
    """The feedback of a right answer (``check``'s)."""
    return tr(lang, de="Richtig.", en="Correct.")


def shared_feedback(kind: Kind, codes: Sequence[str], lang: str) -> str:
    """The message of one mistake; for an answer several mistakes give, all of them."""
    msgs = list(dict.fromkeys(kind.message(c, lang) for c in codes))
    if len(msgs) == 1:
        return msgs[0]
    head = tr(
        lang,
        de=f"Diese Antwort kann durch {len(msgs)} verschiedene Fehler entstehen:",
        en=f"This answer comes from {len(msgs)} different mistakes:",
    )
    return head + " " + " ".join(f"({n}) {m}" for n, m in enumerate(msgs, 1))


def value_text(exp: Expected, i: int, value: Number, lang: str) -> str:
    """The text of ``value`` written as component ``i`` of ``exp`` (a number or a word)."""
    one = replace(exp, values=(value,), labels=(exp.labels[i],), rows=None)
    return one.text_for((value,), lang)


def component_wrongs(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], i: int, lang: str
) -> list[WrongAnswer]:
    """The wrong answers to offer for component ``i``: each misconception's value there,
    unless the key's tolerance accepts it, merged when two give the same value."""
    tol = exp.tolerance
    groups: list[tuple[Number, list[str]]] = []
    for m in wrong:
        if len(m.values) != len(exp.values):
            continue
        v = m.values[i]
        if tol.accepts_number(v, exp.values[i]):
            continue
        for value, codes in groups:
            if tol.accepts_number(v, value) and tol.accepts_number(value, v):
                codes.append(m.code)
                break
        else:
            groups.append((v, [m.code]))
    return [
        WrongAnswer(v, value_text(exp, i, v, lang), tuple(c), shared_feedback(kind, c, lang))
        for v, c in groups
    ]


def whole_wrongs(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], lang: str
) -> list[WrongAnswer]:
    """The wrong whole answers to offer (a multiple-choice question of whole answers): each
    misconception's answer text, unless it reads as the right one; one per distinct text."""
    right = exp.canonical(lang)
    groups: dict[str, list[str]] = {}
    values: dict[str, Number] = {}
    for m in wrong:
        if len(m.values) != len(exp.values):
            continue
        text = exp.text_for(m.values, lang)
        if text == right:
            continue
        groups.setdefault(text, []).append(m.code)
        values.setdefault(text, m.values[0] if m.values else Fraction(0))
    return [
        WrongAnswer(values[t], t, tuple(c), shared_feedback(kind, c, lang))
        for t, c in groups.items()
    ]


def choice_feedback(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], lang: str
) -> dict[int, str]:
    """For a multiple-choice key: the feedback of each wrong choice a mistake picks."""
    codes: dict[int, list[str]] = {}
    right = int(exp.values[0])
    for m in wrong:
        if len(m.values) == 1 and int(m.values[0]) != right:
            codes.setdefault(int(m.values[0]), []).append(m.code)
    return {i: shared_feedback(kind, c, lang) for i, c in codes.items()}
