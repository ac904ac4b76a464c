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

import itertools
from collections.abc import Callable, Sequence
from typing import Any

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
    """The wrong whole answers to offer (a multiple-choice question of whole answers), chosen
    so that no per-component majority gives the key away (:func:`choice_distractors`)."""
    return [w for w, _ in choice_distractors(kind, exp, wrong, lang)]


def agreements(
    options: Sequence[Sequence[Number]], n: int, accepts: Callable[[Number, Number], bool]
) -> Any:
    """``eq[i, a, b]``: whether ``accepts(options[a][i], options[b][i])`` (not symmetric: a
    relative band is the second value's), as a boolean array. Most options share most
    components' values, so each component compares its distinct values once (told apart by
    type too) and every pair of options looks its answer up."""
    import numpy as np

    count = len(options)
    eq = np.empty((n, count, count), dtype=bool)
    for i in range(n):
        seen: dict[tuple[type, Number], int] = {}
        at = np.array([seen.setdefault((type(o[i]), o[i]), len(seen)) for o in options])
        distinct = [v for _, v in seen]
        small = np.array([[accepts(a, b) for b in distinct] for a in distinct], dtype=bool)
        eq[i] = small[at[:, None], at[None, :]]
    return eq


def choice_distractors(
    kind: Kind, exp: Expected, wrong: Sequence[Misconception], lang: str
) -> list[tuple[WrongAnswer, tuple[Number, ...]]]:
    """The wrong whole answers of a multiple-choice question built from the named mistakes,
    with their values, one per distinct text (none that reads as the key).

    Most mistakes change one part of the answer only, so among the key and all of them the
    key holds the most common value of every component: taking each component's majority
    would find it. So the set is chosen to be symmetric: two mistakes A and B that change
    different components, and A and B made together (the key, A, B, A+B: every component
    has each of its two values twice, no option stands out). Without such a pair the
    mistakes are offered as they are when the key does not stand out
    (:func:`stands_out`): the most of them (up to :data:`MAX_DISTRACTORS`) for which
    it does not, else one mistake only (two options, a coin toss)."""
    right = exp.canonical(lang)
    tol = exp.tolerance
    n = len(exp.values)
    groups: dict[str, list[str]] = {}
    values: dict[str, tuple[Number, ...]] = {}
    for m in wrong:
        if len(m.values) != n:
            continue
        text = exp.text_for(m.values, lang)
        if text == right:
            continue
        groups.setdefault(text, []).append(m.code)
        values.setdefault(text, tuple(m.values))
    plain = [
        (WrongAnswer(values[t][0], t, tuple(c), shared_feedback(kind, c, lang)), values[t])
        for t, c in groups.items()
    ]
    if len(plain) < 2:
        return plain
    support = [
        frozenset(i for i in range(n) if not tol.accepts_number(v[i], exp.values[i]))
        for _, v in plain
    ]
    for a in range(len(plain)):
        for b in range(a + 1, len(plain)):
            if support[a] & support[b]:
                continue
            both = tuple(plain[b][1][i] if i in support[b] else plain[a][1][i] for i in range(n))
            text = exp.text_for(both, lang)
            if text in groups or text == right:
                continue
            codes = (*plain[a][0].codes, *plain[b][0].codes)
            fb = tr(
                lang,
                de="Diese Antwort vereint zwei Fehler:",
                en="This answer makes two mistakes at once:",
            )
            fb += f" (1) {plain[a][0].feedback} (2) {plain[b][0].feedback}"
            return [plain[a], plain[b], (WrongAnswer(both[0], text, codes, fb), both)]
    # stands_out(exp, pick) for every pick at once: the comparisons of every two options
    # in every component are made once, and each size's picks are scored together
    import numpy as np

    options = [tuple(exp.values), *(v for _, v in plain)]
    count = len(options)
    eq = agreements(options, n, tol.accepts_number)
    for size in range(min(len(plain), MAX_DISTRACTORS), 1, -1):
        picks = np.array(list(itertools.combinations(range(1, count), size)), dtype=np.intp)
        idx = np.concatenate([np.zeros((len(picks), 1), dtype=np.intp), picks], axis=1)
        # counts[i, p, a]: how many options of pick p hold option a's value in component i
        counts = eq[:, idx[:, :, None], idx[:, None, :]].sum(axis=3)
        top = counts.max(axis=2, keepdims=True)
        scores = (counts == top).sum(axis=0)  # per pick and option: majority_scores
        level = (scores == scores[:, :1]).all(axis=1)  # the key does not stand out
        if level.any():
            first = int(np.argmax(level))  # the first pick in combinations' order
            return [plain[int(k) - 1] for k in picks[first]]
    return plain[:1]


#: The most wrong answers offered beside the key when they are the mistakes as they are.
MAX_DISTRACTORS = 4


def stands_out(exp: Expected, others: Sequence[Sequence[Number]]) -> bool:
    """True unless every option (the key and ``others``) holds a most common value in as
    many components as every other: then no strategy that counts the components' values
    (take the majority, or the minority) tells the key from the rest."""
    options = [tuple(exp.values), *(tuple(o) for o in others)]
    return len(set(majority_scores(exp, options))) > 1


def majority_scores(exp: Expected, options: Sequence[Sequence[Number]]) -> list[int]:
    """Per option, the number of components where it holds a most common value (ties: every
    tied value is a most common one), values compared within the key's tolerance (option
    ``a`` holds option ``b``'s value in component ``i`` when the tolerance accepts ``a``'s
    as ``b``'s). :func:`choice_distractors` computes the same with numpy for many picks."""
    accepts = exp.tolerance.accepts_number

    def same(i: int, a: int, b: int) -> bool:
        return accepts(options[a][i], options[b][i])

    k = range(len(options))
    out = [0] * len(options)
    for i in range(len(exp.values)):
        counts = [sum(same(i, a, b) for b in k) for a in k]
        top = max(counts)
        for j, c in enumerate(counts):
            out[j] += c == top
    return out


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
