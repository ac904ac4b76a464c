"""Every German text a student reads for one generated exercise: title, statement, answer
format, figure captions, worked solution, hints, tutor step titles, the kind's messages, and
the feedback to the key, to each named mistake, to each null answer and to a wrong answer.
Used by tests/test_german_glossary.py to hold the texts against the glossary."""

from __future__ import annotations

from collections.abc import Iterator

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import SHARED_MESSAGES
from cgtutor.sheets.sheet import generate


def german_texts(name: str, seed: int) -> Iterator[tuple[str, str]]:
    """(where, text) for every German text of the exercise ``name`` at ``seed``."""
    k = get_kind(name)
    params = generate(name, seed).params
    yield "title", k.title("de")
    st = k.statement(params, "de")
    yield "statement", st.text
    yield "answer format", st.answer_format
    for f in st.figures:
        yield "figure caption", f.caption
        if f.type == "table":
            for cell in [
                *f.data.get("header", ()),
                *(c for r in f.data.get("rows", ()) for c in r),
            ]:
                if isinstance(cell, str):
                    yield "figure table", cell
    sol = k.explain(params, "de")
    for s in sol.steps:
        yield "step title", s.title
        yield "step note", s.note
        for part in (s.formula, s.substitution, s.exact, s.decimal):
            yield "step formula", part
    yield "answer", sol.answer_exact
    yield "answer", sol.answer_decimal
    for c in sol.conventions:
        yield "convention", c
    for level in k.hint_ladder(params, "de"):
        for line in level:
            yield "hint", line
    for ts in k.steps(params):
        yield "tutor step", ts.title("de")
    for de, _en in k.messages.values():
        yield "message", de
    exp = k.expected(params)
    answers = [exp.canonical("de")]
    answers += [exp.text_for(m.values, "de") for m in k.misconceptions(params)]
    answers += [exp.text_for(z.values, "de") for z in k.null_answers(params)]
    if exp.choices is None:
        try:  # a wrong answer (a palette index + 7 may be no colour: then none)
            answers.append(exp.text_for([v + 7 for v in exp.values], "de"))
        except IndexError:
            pass
        answers.append(" ".join(["1"] * (len(exp.values) + 1)))  # the wrong count
    for a in answers:
        yield "feedback", k.check(params, a, "de").feedback


def shared_messages() -> Iterator[tuple[str, str]]:
    for de, _en in SHARED_MESSAGES.values():
        yield "shared message", de
