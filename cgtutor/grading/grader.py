"""The :class:`Grader`: one (student, exercise, answer) triple → one :data:`Result`, with the
prepared variants and the answers cached (the fast path first, the kind's own ``check`` else)."""

from __future__ import annotations

import bisect
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from cgtutor.answers import Answer
from cgtutor.errors import AnswerFormatError
from cgtutor.grading.fast import (
    Bound,
    FastValue,
    accepts_value,
    accepts_values,
    bound,
    fast_capable,
    fast_scalars,
    float_interval,
)
from cgtutor.grading.results import Result, Status, fmt_score
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import (
    DEFAULT_LANG,
    Expected,
    Kind,
    Matched,
    Misconception,
    Verdict,
    grade_values,
    tr,
    unreadable,
)
from cgtutor.sheets.sheet import Exercise, Sheet, policy_of
from cgtutor.sheets.variants import (
    CodeIndex,
    StudentIds,
    UnknownExerciseError,
    UnknownStudentError,
    is_per_student,
    looks_like_code,
    resolve_variant,
)

__all__ = ["ANSWER_CACHE_BYTES", "ANSWER_CACHE_MAX", "VARIANT_CACHE_MAX", "Grader"]

#: Cached (variant, answer text) results; the cache is emptied when it holds more.
ANSWER_CACHE_MAX = 200_000
#: The answer cache's size in bytes (the answer texts and the results, as ``sys.getsizeof``
#: counts them, plus a fixed cost per entry); the cache is emptied before it grows past it.
#: Per process: each worker of ``jobs > 1`` has its own.
ANSWER_CACHE_BYTES = 64 * 1024 * 1024
#: Bytes counted per cached answer besides its texts (the dict slot and the result tuple).
_ENTRY_BYTES = 200
#: Cached prepared variants (keys, misconceptions, bounds); emptied when it holds more.
VARIANT_CACHE_MAX = 20_000

#: A null answer or a named mistake as the fast path tests it: the values' bounds, and the
#: float interval holding every answer value its first bound accepts (:func:`float_interval`).
Candidate = tuple[Misconception, list[Bound], float, float]


@dataclass
class _Prepared:
    """A variant as the grader grades it: the key and its bounds at once; the named mistakes
    and, for a kind graded by the shared credit model alone, its evidence (:meth:`evidence`)
    when the first answer needs them (a right answer needs neither, a course's grading run
    usually meets each variant once)."""

    kind: Kind
    params: Mapping[str, Any]
    exp: Expected
    lang: str
    fast: bool
    exp_bounds: list[Bound]
    #: key of the shared "correct" cache: same kind, labels and tolerance → same text
    fb_key: tuple[str, tuple[str, ...], Any]
    answers: dict[str, Result] = field(default_factory=dict)
    #: whether the matches of the shared credit model (:func:`grade_values`) are decided
    #: here, with the bounds of :meth:`evidence` (the fast path, and a kind that keeps it)
    shared: bool = False
    _wrong: list[Misconception] | None = None
    _evidence: tuple[Candidates, tuple[bool, ...], Candidates] | None = None
    #: the verdicts worded so far, by what the values decided (``grade_values``'s ``memo``),
    #: and their report rows, by the verdict's identity (the verdict kept beside its row)
    verdicts: dict[Any, Any] = field(default_factory=dict)
    rows: dict[int, tuple[Any, Result]] = field(default_factory=dict)
    #: whether the kind reads answers with the answer grammar alone (no words of its own), so
    #: that an answer the fast reader leaves to the grammar still gets the shared model's
    #: matches and kept verdicts (with :attr:`shared`)
    grammar_only: bool = False

    @property
    def wrong(self) -> list[Misconception]:
        """The variant's named mistakes (computed when first asked for)."""
        if self._wrong is None:
            self._wrong = list(self.kind.misconceptions(self.params))
        return self._wrong

    def evidence(self) -> tuple[Candidates, tuple[bool, ...], Candidates]:
        """For :attr:`shared`: the null answers with the bounds of their values, whether a
        null answer gets each component right, and the named mistakes with their bounds
        (those of the key's length); computed when first asked for."""
        if self._evidence is None:
            exp, n = self.exp, len(self.exp.values)
            nulls, away = self.kind.null_evidence(self.params, exp)
            self._evidence = (
                Candidates([_candidate(z, exp) for z in nulls if len(z.values) == n]),
                away,
                Candidates([_candidate(m, exp) for m in self.wrong if len(m.values) == n]),
            )
        return self._evidence


def _prepare(ex: Exercise, lang: str) -> _Prepared:
    kind = get_kind(ex.kind)
    exp = kind.key(ex.params)  # the key alone, where the kind can: the mistakes wait
    fast = fast_capable(kind, exp)
    exp_bounds = [bound(v, exp) for v in exp.values] if fast else []
    prep = _Prepared(kind, ex.params, exp, lang, fast, exp_bounds,
                     (kind.name, exp.labels, exp.tolerance))  # fmt: skip
    if fast and kind.shared_grade:
        prep.shared = True
        t = type(kind)
        prep.grammar_only = t.parse is Kind.parse and t.read_answer is Kind.read_answer
    return prep


def _grammar_values(prep: _Prepared, text: str) -> list[FastValue] | Answer | AnswerFormatError:
    """An answer the fast reader leaves to the grammar, read by the kind (which reads it with
    the grammar alone, :attr:`_Prepared.grammar_only`): its values as the fast reader gives
    them when it has the key's number of values, else the parsed answer, or the grammar's
    refusal."""
    try:
        answer = prep.kind.parse(prep.params, text, exp=prep.exp, lang=prep.lang)
    except AnswerFormatError as err:
        return err
    if len(answer.values) != len(prep.exp.values):
        return answer
    return [
        (None, None, sc) if sc.exact is None else (sc.exact.numerator, sc.exact.denominator, sc)
        for sc in answer.values
    ]


def _candidate(m: Misconception, exp: Expected) -> Candidate:
    lo, hi = float_interval(m.values[0], exp)
    return (m, [bound(v, exp) for v in m.values], lo, hi)


class Candidates:
    """Null answers or named mistakes as the fast path tests them, ordered by the low end of
    their first value's float interval (:func:`float_interval`), so that the few whose
    interval can hold an answer's first value are found by bisection, not by testing all."""

    __slots__ = ("_items", "_los", "_width")

    def __init__(self, cands: list[Candidate]) -> None:
        order = sorted(range(len(cands)), key=lambda i: cands[i][2])
        self._items = [(i, *cands[i]) for i in order]
        self._los = [cands[i][2] for i in order]
        # every interval is at most this wide (widened past the float rounding of x - width)
        width = max((hi - lo for _, _, lo, hi in cands), default=0.0)
        self._width = width * (1 + 2.0**-20) + 2.0**-60

    def __len__(self) -> int:
        return len(self._items)

    def hits(self, vals: list[Any], exp: Expected) -> list[Misconception]:
        """The candidates whose every value accepts the answer's (as ``values_match``
        decides), in their order."""
        x = vals[0][2].value
        los = self._los
        a = bisect.bisect_left(los, x - self._width)
        b = bisect.bisect_right(los, x)
        if a == b:
            return []
        found = [(i, m) for i, m, bs, _, hi in self._items[a:b]
                 if x <= hi
                 and all(accepts_value(bd, v, exp) for bd, v in zip(bs, vals))]  # fmt: skip
        found.sort(key=lambda f: f[0])
        return [m for _, m in found]


class Grader:
    """Grades (student, exercise, answer) triples against one sheet, with caches.

    A :data:`Result` depends only on the sheet, the language and the triple: the caches
    change the speed, never a result. ``stats`` counts fast-path decisions, full checks by the
    kind, cache hits and prepared variants.

    Example
    -------
    >>> from cgtutor.sheets.refs import shipped_sheet
    >>> g = Grader(shipped_sheet("slides"), lang="en")
    >>> g.grade("s1", "mipmap", "158 133; 113 108; 128")[:3]
    ('graded', 'correct', '1')
    """

    def __init__(self, sheet: Sheet, *, lang: str | None = None):
        self.sheet = sheet
        self.lang = lang or sheet.lang or DEFAULT_LANG
        self._shared_only: set[str] = set()
        per_student_ids = {e.id for e in sheet.exercises if e.student is not None}
        derive = is_per_student(sheet)
        for e in sheet.exercises:
            if (
                e.student is None
                and e.id not in per_student_ids
                and not (derive and e.seed is None)
            ):
                self._shared_only.add(e.id)
        self._variants: dict[Any, _Prepared | Result] = {}
        self._correct: dict[tuple[str, tuple[str, ...], Any], Result] = {}
        self.policy = policy_of(sheet)
        #: codes of handouts written in the exercise column (read once, when first seen)
        self.codes = CodeIndex(sheet)
        #: ids compared after NFC normalisation, the sheet's spelling kept
        self.ids = StudentIds(sheet)
        self._cached = 0
        self._cached_bytes = 0
        self.stats = {"fast": 0, "full": 0, "cached": 0, "variants": 0}

    # -- variants --------------------------------------------------------------------
    def _variant(self, student: str, ex_id: str) -> _Prepared | Result:
        key: Any = ex_id if ex_id in self._shared_only else (student, ex_id)
        got = self._variants.get(key)
        if got is not None:
            return got
        if len(self._variants) >= VARIANT_CACHE_MAX:
            self._variants.clear()
            self._cached = self._cached_bytes = 0
        lang = self.lang
        out: _Prepared | Result
        try:
            ex = resolve_variant(self.sheet, student, ex_id)
        except UnknownExerciseError:
            msg = tr(lang, de=f"Das Blatt hat keine Aufgabe {ex_id!r}.",
                     en=f"The sheet has no exercise {ex_id!r}.")  # fmt: skip
            out = (Status.UNKNOWN_EXERCISE.value, "", "", "", msg)
        except UnknownStudentError:
            msg = tr(lang, de=f"Das Blatt hat keine Variante von {ex_id!r} für {student!r}.",
                     en=f"The sheet has no variant of {ex_id!r} for {student!r}.")  # fmt: skip
            out = (Status.UNKNOWN_STUDENT.value, "", "", "", msg)
        else:
            self.stats["variants"] += 1
            out = _prepare(ex, lang)
        self._variants[key] = out
        return out

    # -- answers ---------------------------------------------------------------------
    def grade(self, student: str, ex_id: str, answer: str) -> Result:
        """Grade one answer (``student`` and ``ex_id`` stripped and non-empty). ``ex_id`` may
        be the code of the student's handout (:class:`~cgtutor.sheets.variants.CodeIndex`);
        ``student`` is compared after NFC normalisation (:class:`StudentIds`)."""
        if not (student.isascii() and self.ids.ascii_same):
            student = self.ids.canonical(student)
        if ex_id not in self.codes.ids:
            found = self.codes.lookup(ex_id)
            if found is not None:
                who, real = found
                if who is not None and who != student:
                    msg = tr(
                        self.lang,
                        de=f"Der Code {ex_id!r} gehört zur Variante einer anderen Person, "
                        f"nicht zu der von {student!r}.",
                        en=f"The code {ex_id!r} is another person's variant, not {student!r}'s.",
                    )
                    return (Status.UNKNOWN_STUDENT.value, "", "", "", msg)
                ex_id = real
            elif self.codes.error is not None and self.codes.lookup(ex_id) is None:
                code = ex_id.rsplit("#", 1)[-1].strip().lower()
                if looks_like_code(code):
                    msg = tr(
                        self.lang,
                        de=f"Das Blatt hat keine Aufgabe {ex_id!r}; Codes lassen sich nur mit "
                        f"dem Kursgeheimnis lesen ({self.codes.error}).",
                        en=f"The sheet has no exercise {ex_id!r}; codes can be read only with "
                        f"the course secret ({self.codes.error}).",
                    )
                    return (Status.UNKNOWN_EXERCISE.value, "", "", "", msg)
        prep = self._variant(student, ex_id)
        if isinstance(prep, tuple):
            return prep
        hit = prep.answers.get(answer)
        if hit is not None:
            self.stats["cached"] += 1
            return hit
        worded = len(prep.verdicts)
        res = self._grade_new(prep, answer)
        size = _ENTRY_BYTES + sys.getsizeof(answer) + sys.getsizeof(res[4])
        if len(prep.verdicts) > worded:  # a new verdict and its row kept too (same texts)
            size += 2 * _ENTRY_BYTES
        if self._cached >= ANSWER_CACHE_MAX or self._cached_bytes + size > ANSWER_CACHE_BYTES:
            for v in self._variants.values():
                if not isinstance(v, tuple):
                    v.answers.clear()
                    v.verdicts.clear()
                    v.rows.clear()
            self._cached = self._cached_bytes = 0
        prep.answers[answer] = res
        self._cached += 1
        self._cached_bytes += size
        return res

    def _grade_new(self, prep: _Prepared, text: str) -> Result:
        """The fast path only reads: a plain numeric answer (decimals, fractions, roots) is
        read by :func:`fast_scalars` instead of the full grammar, and a right one (every
        component within its exact bound) is answered from a cache of the library's own
        "correct" result. Everything else is decided by the kind's credit model
        (:meth:`Kind.grade`); for a kind that keeps the shared one (:func:`grade_values`),
        the matches of the key, the null answers and the mistakes are decided here with the
        same bounds, and handed to it. Where such a kind reads its answers with the grammar
        alone, an answer the fast reader leaves to the grammar (``1.342`` in German, an
        expression) is read by the grammar and then decided the same way."""
        if prep.fast:
            exp = prep.exp
            vals = fast_scalars(text, len(exp.values), prep.lang)
            path = "fast"
            if vals is None and prep.grammar_only:
                path = "full"
                read = _grammar_values(prep, text)
                if isinstance(read, AnswerFormatError):  # refused: as the kind's check says
                    self.stats["full"] += 1
                    return self._result(unreadable(read, prep.lang))
                if isinstance(read, Answer):  # another number of values: the kind grades it
                    self.stats["full"] += 1
                    return self._result(prep.kind.grade(
                        prep.params, read, prep.lang, exp=exp, wrong=prep.wrong,
                        policy=self.policy,
                    ))  # fmt: skip
                vals = read
            if vals is not None:
                comps = accepts_values(prep.exp_bounds, vals, exp)
                right = all(comps)
                if right:
                    hit = self._correct.get(prep.fb_key)
                    if hit is not None:
                        self.stats[path] += 1
                        return hit
                given = tuple(v[2] for v in vals)
                if prep.shared:
                    nulls, away, mistakes = prep.evidence()
                    matched = Matched(comps, away, nulls.hits(vals, exp),
                                      mistakes.hits(vals, exp))  # fmt: skip
                    full = grade_values(prep.kind, prep.params, exp, given, prep.lang,
                                        prep.wrong, self.policy, matched=matched,
                                        memo=prep.verdicts)  # fmt: skip
                    self.stats[path] += 1
                    row = prep.rows.get(id(full))
                    if row is not None and row[0] is full:  # a verdict worded before
                        return row[1]
                    if not right:
                        res = self._result(full)
                        prep.rows[id(full)] = (full, res)
                        return res
                else:
                    answer = Answer(given, None, text)
                    full = prep.kind.grade(prep.params, answer, prep.lang, exp=exp,
                                           wrong=prep.wrong, policy=self.policy)  # fmt: skip
                    self.stats["full"] += 1
                res = self._result(full)
                if right:
                    if full.verdict is Verdict.CORRECT:
                        self._correct[prep.fb_key] = res
                    else:  # never expected: the library's verdict wins, the fast path stops
                        prep.fast = False
                return res
        self.stats["full"] += 1
        checked = prep.kind.check(prep.params, text, prep.lang, exp=prep.exp, wrong=prep.wrong,
                                  policy=self.policy)  # fmt: skip
        return self._result(checked)

    @staticmethod
    def _result(res: Any) -> Result:
        status = Status.UNPARSEABLE if res.verdict is Verdict.UNPARSEABLE else Status.GRADED
        return (status.value, str(res.verdict), fmt_score(res.score), res.code or "",
                res.feedback)  # fmt: skip
