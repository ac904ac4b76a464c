"""The kinds' shared kit: the rules that generators, keys and tutor steps of many kinds
follow, each written once on the contract of :mod:`cgtutor.kinds.base`.

* an answer written a row per step, a part per row (:func:`rows_expected`,
  :func:`consecutive_parts`);
* tutor steps: one whose candidate mistakes pass the step-mistake filter
  (:func:`tutor_step`), one whose mistakes are given whole (:func:`whole_step`), and the
  final step after the part steps with each mistake carried (:func:`answer_step`,
  :func:`carried_mistakes`);
* the mistakes a generator keeps apart, by a kind's margin and in its number domain
  (:func:`separated_mistakes`, :func:`more_mistakes`, :func:`well_separated`; the key and
  answers pairwise apart, :func:`~cgtutor.kinds.base.all_apart`, and a drawn variant that
  teaches, :meth:`~cgtutor.kinds.base.Kind.teaching`, stay with the contract).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from fractions import Fraction
from typing import Any

from cgtutor.answers import Tolerance
from cgtutor.kinds.base import (
    Coincide,
    Expected,
    Misconception,
    Number,
    TutorStep,
    keep_distinct,
    same_values,
    step_mistakes,
)
from cgtutor.records import replace


def consecutive_parts(sizes: Iterable[int]) -> tuple[tuple[int, ...], ...]:
    """The parts of an answer made of consecutive blocks of ``sizes`` components (a row, a
    level, a step each): the component indices of each block, in order."""
    out: list[tuple[int, ...]] = []
    k = 0
    for n in sizes:
        out.append(tuple(range(k, k + n)))
        k += n
    return tuple(out)


def rows_expected(
    values: Sequence[Number],
    rows: Sequence[Sequence[str]],
    tolerance: Tolerance,
    formats: Sequence[str],
) -> Expected:
    """The key of an answer written a row per step (``rows``: each step's labels), each row
    a part of its own (a mistake in one carries into the next); a single row is a plain
    list (no rows, no parts)."""
    sizes = tuple(len(r) for r in rows)
    return Expected(
        values=tuple(values),
        labels=tuple(label for r in rows for label in r),
        tolerance=tolerance,
        rows=sizes if len(sizes) >= 2 else None,
        parts=consecutive_parts(sizes) if len(sizes) >= 2 else None,
        formats=tuple(formats),
        layout="rows",
    )


def tutor_step(
    name: str,
    title: tuple[str, str],
    exp: Expected,
    key: tuple[Number, ...],
    candidates: Iterable[tuple[str, Sequence[Number]]],
    after: tuple[str, ...] = (),
) -> TutorStep:
    """A tutor step (``title`` in German, English) expecting ``exp`` (from the student's own
    earlier values), the key ``key``, and the named mistakes among ``candidates`` that an
    answer can show (:func:`step_mistakes`)."""
    return TutorStep(
        name=name, title_de=title[0], title_en=title[1], expected=exp, key=key,
        mistakes=step_mistakes(exp, key, candidates), after=after,
    )  # fmt: skip


def whole_step(
    name: str,
    title: tuple[str, str],
    exp: Expected,
    key: tuple[Number, ...],
    mistakes: Sequence[Misconception],
    after: tuple[str, ...] = (),
) -> TutorStep:
    """A tutor step (``title`` in German, English) whose named ``mistakes`` are given as this
    step's answers: those an answer can show are kept, not the ones read as its expected
    value (:func:`keep_distinct`) nor all zeros (an all-zero answer is graded as such first,
    :func:`grade_step`)."""
    shown = tuple(m for m in keep_distinct(exp, mistakes) if any(v != 0 for v in m.values))
    return TutorStep(
        name=name, title_de=title[0], title_en=title[1], expected=exp, key=key, mistakes=shown,
        after=after,
    )  # fmt: skip


def carried_mistakes(
    full: Expected,
    own: Sequence[Number],
    mistakes: Iterable[Misconception],
    same: Callable[[Number, Number], bool],
) -> list[tuple[str, tuple[Number, ...]]]:
    """The final step's named mistakes where the steps before it are the answer's parts:
    each mistake's values in the parts (:attr:`Expected.parts` of the key ``full``) where it
    differs from the key (a component not ``same`` as the key's), the student's ``own``
    values of the part steps in the others (what they carry forward)."""
    part = full.part_of()
    out = []
    for mis in mistakes:
        changed = {
            part[i] for i, (a, b) in enumerate(zip(mis.values, full.values, strict=False))
            if not same(a, b)
        }  # fmt: skip
        out.append(
            (mis.code, tuple(v if part[i] in changed else own[i] for i, v in enumerate(mis.values)))
        )
    return out


def answer_step(
    full: Expected,
    own: Sequence[Number],
    mistakes: Iterable[tuple[str, Sequence[Number]]],
    *,
    title_de: str,
    title_en: str,
    after: tuple[str, ...],
) -> TutorStep:
    """The final tutor step ``answer`` after the part steps: the key ``full`` written with the
    student's ``own`` values of those steps expected, and the ``mistakes`` an answer can
    show (:func:`step_mistakes`, :func:`carried_mistakes`)."""
    return tutor_step(
        "answer", (title_de, title_en), replace(full, values=tuple(own)), full.values, mistakes,
        after,
    )  # fmt: skip


def planned_mistakes(
    codes: Iterable[str], plan: Callable[[str], Any], ex: Any
) -> list[Misconception]:
    """The mistakes ``codes`` as a kind's plan computes them (``plan(code)``: ``.ok`` when the
    mistake can be made in the exercise ``ex``, ``.answer(ex)`` its values), in order."""
    out = []
    for c in codes:
        p = plan(c)
        if p.ok:
            out.append(Misconception(c, p.answer(ex)))
    return out


#: A candidate mistake's values as kept (floats, say), or None to drop the candidate.
Reader = Callable[[Sequence[Number]], "tuple[Number, ...] | None"]


def _exact_round(x: Number, places: int) -> Fraction:
    return Fraction(round(Fraction(x), places))


def separated_mistakes(
    exp: Expected,
    candidates: Iterable[tuple[str, Sequence[Number]]],
    coincide: Coincide,
    read: Reader = tuple,
) -> list[Misconception]:
    """The candidates (code, values) whose answers ``coincide`` neither with the key nor with
    an earlier kept answer of the same code (the same mistake reached twice), in order.
    ``read`` gives the values kept; a candidate it drops, or of another length than the key,
    is left out. The generators keep their variants' mistakes apart with these."""
    tol = exp.tolerance
    kept: list[Misconception] = []
    for code, vals in candidates:
        v = read(vals)
        if v is None or len(v) != len(exp.values) or coincide(v, exp.values, tol):
            continue
        if any(k.code == code and coincide(v, k.values, tol) for k in kept):
            continue
        kept.append(Misconception(code, v))
    return kept


def more_mistakes(
    exp: Expected,
    kept: Sequence[Misconception],
    candidates: Iterable[tuple[str, Sequence[Number]]],
    read: Reader = tuple,
    rounded: Callable[[Number, int], Fraction] = _exact_round,
) -> list[Misconception]:
    """Named mistakes beyond the generators' separated ones (``kept``, issue 21): each
    candidate whose answer the key's tolerance does not accept, nor its value written to the
    asked places (``rounded``), and that no kept mistake of the same code gives already.
    They may coincide with another mistake or a null answer: grading then lists every one as
    a candidate (:func:`grade_values`). ``read`` as in :func:`separated_mistakes`."""
    tol = exp.tolerance
    places = tol.canonical_places()
    out = list(kept)
    for code, vals in candidates:
        v = read(vals)
        if v is None or len(v) != len(exp.values) or same_values(v, exp.values, tol):
            continue
        if places is not None and all(
            tol.accepts_number(rounded(a, places), b) for a, b in zip(v, exp.values, strict=True)
        ):
            continue  # written to the asked places it reads as the key
        if any(k.code == code and same_values(v, k.values, tol) for k in out):
            continue  # the same mistake's answer again
        out.append(Misconception(code, v))
    return out[len(kept) :]


def well_separated(
    exp: Expected,
    wrong: Sequence[Misconception],
    nulls: Sequence[Misconception],
    coincide: Coincide,
) -> bool:
    """For generators: no null answer ``coincide``s with the key, and every mistake's answer
    with no null answer and no other mistake's (so that grading can name it for sure)."""
    tol = exp.tolerance
    if any(coincide(z.values, exp.values, tol) for z in nulls):
        return False
    for i, m in enumerate(wrong):
        if any(coincide(m.values, z.values, tol) for z in nulls):
            return False
        if any(coincide(m.values, o.values, tol) for o in wrong[i + 1 :]):
            return False
    return True
