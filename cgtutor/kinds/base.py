"""The contract every exercise kind fulfils, and the generic checking machinery.

A kind is one module in :mod:`cgtutor.kinds` exposing a :class:`Kind` instance ``KIND``.
Its duties (the PrairieLearn shape: generate → parse → grade, data kept JSON-serialisable):

``generate(rng)``
    parameters from a :class:`random.Random` (deterministic on every platform: only
    ``rng.randint``, ``rng.choice``, ``rng.shuffle``, ``rng.random`` are used, never numpy's RNG);
``validate(params)``
    normalise parameters read from a sheet, raising :class:`~cgtutor.errors.SheetError` that
    names the field;
``expected(params)``
    the answer key as exact values (:class:`fractions.Fraction`) or correctly rounded floats
    where the value is irrational; this path never imports sympy;
``misconceptions(params)``
    the answers that named mistakes produce (computed, never hard-coded);
``statement(params, lang)``
    the text and figures a student sees;
``explain(params, lang)``
    the worked solution, step by step (may import sympy lazily).

Parsing and checking are generic (:meth:`Kind.parse`, :meth:`Kind.check`) and driven by the
:class:`Expected` answer and the misconception answers; a kind may override them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from enum import StrEnum
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import (
    DEFAULT_TOLERANCE,
    Answer,
    Scalar,
    Tolerance,
    canonical_text,
    parse_answer,
)
from cgtutor.errors import AnswerFormatError
from cgtutor.records import Record

if TYPE_CHECKING:
    import random

    from cgtutor.kinds.glcheck import GLComparison

LANGS = ("de", "en")
DEFAULT_LANG = "de"

#: At most this many lines in a hint (:meth:`Kind.hint`).
HINT_LINES = 8

#: A value in an answer key: exact where the inputs are exact, else a float.
Number = Fraction | float


def tr(lang: str, *, de: str, en: str) -> str:
    """Pick the German or English text (German is the lecture's language and the default)."""
    return en if lang == "en" else de


class Verdict(StrEnum):
    CORRECT = "correct"
    PARTIAL = "partial"
    INCORRECT = "incorrect"
    UNPARSEABLE = "unparseable"


class Expected(Record):
    """The answer key of one exercise.

    ``values`` are the components in the order a student writes them; ``labels`` name them
    (``"R"``, ``"G"``, ``"B"``; ``"level 1 [0,0]"`` …) for feedback; ``rows`` gives the row
    lengths when the answer is a matrix (or a list of levels); ``tolerance`` is the accepted
    precision (exact integers use :meth:`Tolerance.absolute` ``(0)``); ``choices`` is set for
    multiple-choice answers (then ``values`` holds the index of the right option).
    """

    values: tuple[Number, ...]
    labels: tuple[str, ...]
    tolerance: Tolerance = DEFAULT_TOLERANCE
    rows: tuple[int, ...] | None = None
    choices: tuple[str, ...] | None = None
    integer: bool = False

    def __post_init__(self) -> None:
        if len(self.values) != len(self.labels):
            raise ValueError("Expected: values and labels differ in length")

    def canonical(self, lang: str = "en") -> str:
        """A text that :func:`~cgtutor.answers.parse_answer` reads back as this answer."""
        return self.text_for(self.values, lang)

    def text_for(self, values: Sequence[Number], lang: str = "en") -> str:
        """The canonical text of ``values`` written in this answer's shape and precision
        (used for the key, and to write out what a misconception would answer)."""
        if self.choices is not None:
            return self.choices[int(values[0])]
        places = self.tolerance.canonical_places()
        return canonical_text(values, lang=lang, places=places, rows=self.rows)


class Misconception(Record):
    """A named mistake: its stable code, and the answer it produces for these parameters."""

    code: str
    values: tuple[Number, ...]


class CheckResult(Record):
    """The verdict on one answer. ``code`` is a misconception code, ``"format"`` for an
    unparseable answer, ``"wrong-count"`` for the wrong number of values, or ``None``."""

    verdict: Verdict
    score: float
    feedback: str
    code: str | None = None
    components: tuple[bool, ...] = ()

    def __init__(
        self,
        verdict: Verdict,
        score: float,
        feedback: str,
        code: str | None = None,
        components: tuple[bool, ...] = (),
    ) -> None:
        # Written out (one per graded answer): twice as fast as Record's generic __init__.
        d = self.__dict__
        d["verdict"] = verdict
        d["score"] = score
        d["feedback"] = feedback
        d["code"] = code
        d["components"] = components

    @property
    def correct(self) -> bool:
        return self.verdict is Verdict.CORRECT

    def to_json(self) -> dict[str, Any]:
        return {
            "verdict": str(self.verdict),
            "score": self.score,
            "feedback": self.feedback,
            "misconception": self.code,
            "components": list(self.components),
        }


class Step(Record):
    """One step of a worked solution: formula, then substitution, then value.

    Plain fields are Unicode text for the terminal and Markdown; ``*_tex`` fields are LaTeX
    math (without ``$``). ``exact`` and ``decimal`` are the value of the step; ``note`` says
    which convention decided it, where one did.
    """

    title: str
    formula: str = ""
    formula_tex: str = ""
    substitution: str = ""
    substitution_tex: str = ""
    exact: str = ""
    exact_tex: str = ""
    decimal: str = ""
    note: str = ""


class Figure(Record):
    """Data for a picture; :mod:`cgtutor.cli.render` draws it.

    ``type`` is one of ``"grid"`` (``data["cells"]``: rows of numbers or ``None``, top row
    first), ``"colors"`` (``data["cells"]``: rows of RGB triples in 0..1, top row first;
    optional ``data["label"]``), ``"mask"`` (``data["mask"]``: rows of bools, top row first,
    optional ``data["marks"]``: list of (row, col) cells to highlight), ``"table"``
    (``data["header"]``, ``data["rows"]``).
    """

    type: str
    data: Mapping[str, Any]
    caption: str = ""


class Statement(Record):
    text: str
    figures: tuple[Figure, ...] = ()
    answer_format: str = ""


class Solution(Record):
    """The worked solution: the steps and the final answer in exact and decimal form."""

    steps: tuple[Step, ...]
    answer_exact: str
    answer_decimal: str
    answer_tex: str = ""
    conventions: tuple[str, ...] = ()


class Kind:
    """One exercise kind. Subclass and fill in the duties; see the module docstring.

    ``messages`` maps each misconception code to its (German, English) message, which
    explains the mistake and never gives the answer away.
    """

    def __init__(
        self,
        name: str = "",
        title_de: str = "",
        title_en: str = "",
        messages: dict[str, tuple[str, str]] | None = None,
    ) -> None:
        self.name = name
        self.title_de = title_de
        self.title_en = title_en
        self.messages: dict[str, tuple[str, str]] = dict(messages or {})

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r})"

    #: How many parameter sets :meth:`solve` keeps (least recently used first out).
    SOLVE_CACHE = 1024
    #: Whether grading may read this kind's plain numeric answers with its fast reader
    #: (:mod:`cgtutor.grading.fast`) instead of :meth:`parse`. ``None``: decided from the
    #: class (True unless it overrides :meth:`parse`, :meth:`check` or :meth:`grade`). A
    #: kind that overrides them and still reads plain numbers as the grammar does sets True.
    FAST_PARSE: bool | None = None

    @property
    def fast_parse(self) -> bool:
        """True when grading may use the fast numeric reader for this kind (see FAST_PARSE)."""
        t = type(self)
        if t.check is not Kind.check or t.grade is not Kind.grade:
            return False
        if self.FAST_PARSE is not None:
            return self.FAST_PARSE
        return t.parse is Kind.parse

    def solve(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        """The answer key and the named mistakes of ``params``, memoised on the parameters'
        canonical JSON text (a frozen key: later changes to ``params`` are seen), since
        checking one answer asks for the key and every misconception. The work is
        :meth:`compute`'s."""
        import json

        key = json.dumps(params, sort_keys=True, default=str)
        memo = self.__dict__.setdefault("_solved", {})
        hit = memo.pop(key, None)
        if hit is None:
            hit = self.compute(json.loads(key))
            if len(memo) >= self.SOLVE_CACHE:
                del memo[next(iter(memo))]
        memo[key] = hit  # (re)inserted last: the dict's order is the recency order
        return hit

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        """The key and the distinct named mistakes, not memoised (kinds that implement it
        inherit :meth:`expected` and :meth:`misconceptions` through :meth:`solve`)."""
        raise NotImplementedError

    # -- duties every kind implements -------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        raise NotImplementedError

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        raise NotImplementedError

    def expected(self, params: Mapping[str, Any]) -> Expected:
        return self.solve(params)[0]

    def misconceptions(self, params: Mapping[str, Any]) -> list[Misconception]:
        return list(self.solve(params)[1])

    def statement(self, params: Mapping[str, Any], lang: str) -> Statement:
        raise NotImplementedError

    def explain(self, params: Mapping[str, Any], lang: str) -> Solution:
        raise NotImplementedError

    def gl_compare(self, params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
        """Optional: fill ``out`` with what a real OpenGL driver (Mesa llvmpipe, through
        :mod:`cgtutor.gl.render`) does with this exercise, beside the key (``cgtutor gl``).
        Kinds without a GPU picture do not override it."""
        raise NotImplementedError

    # -- shared machinery ---------------------------------------------------------------
    def hint(self, params: Mapping[str, Any], lang: str) -> list[str]:
        """The method without the working: the worked solution's steps as "title: formula",
        each formula once, at most :data:`HINT_LINES` of them (practice's 'h')."""
        seen: set[str] = set()
        lines: list[str] = []
        for step in self.explain(params, lang).steps:
            if step.formula and step.formula not in seen:
                seen.add(step.formula)
                lines.append(f"{step.title}: {step.formula}")
        if len(lines) > HINT_LINES:
            lines = [*lines[: HINT_LINES - 1], "…"]
        return lines

    def title(self, lang: str) -> str:
        return tr(lang, de=self.title_de, en=self.title_en)

    def message(self, code: str, lang: str) -> str:
        de, en = self.messages[code]
        return tr(lang, de=de, en=en)

    def parse(self, params: Mapping[str, Any], text: str, *, exp: Expected | None = None) -> Answer:
        """Parse a student's text for this exercise (raises AnswerFormatError)."""
        exp = exp or self.expected(params)
        if exp.choices is not None:
            from cgtutor.answers import parse_choice

            idx = exp.choices.index(parse_choice(text, exp.choices))
            return Answer(values=(Scalar(float(idx), Fraction(idx)),), rows=None, text=text)
        return parse_answer(text, expected_count=len(exp.values))

    def check(
        self,
        params: Mapping[str, Any],
        text: str,
        lang: str = DEFAULT_LANG,
        *,
        exp: Expected | None = None,
        wrong: Sequence[Misconception] | None = None,
    ) -> CheckResult:
        """Check a student's text: parse it, compare per component, diagnose mistakes."""
        exp = exp or self.expected(params)
        try:
            answer = self.parse(params, text, exp=exp)
        except AnswerFormatError as err:
            return CheckResult(Verdict.UNPARSEABLE, 0.0, _format_feedback(err, lang), "format")
        return self.grade(params, answer, lang, exp=exp, wrong=wrong)

    def grade(
        self,
        params: Mapping[str, Any],
        answer: Answer,
        lang: str = DEFAULT_LANG,
        *,
        exp: Expected | None = None,
        wrong: Sequence[Misconception] | None = None,
    ) -> CheckResult:
        """Grade a parsed answer against the key (partial credit per component)."""
        exp = exp or self.expected(params)
        return grade_values(
            self,
            exp,
            answer.values,
            lang,
            lambda: wrong if wrong is not None else self.misconceptions(params),
        )


def _format_feedback(err: AnswerFormatError, lang: str) -> str:
    prefix = tr(lang, de="Die Antwort ist nicht lesbar", en="The answer could not be read")
    return f"{prefix}: {err.localized(lang)}"


def values_match(given: Sequence[Scalar], target: Sequence[Number], tol: Tolerance) -> bool:
    return len(given) == len(target) and all(
        tol.accepts(g, t) for g, t in zip(given, target, strict=True)
    )


def grade_values(
    kind: Kind,
    exp: Expected,
    given: Sequence[Scalar],
    lang: str,
    wrong: Callable[[], Sequence[Misconception]],
) -> CheckResult:
    """The generic grading rule shared by all kinds.

    Full marks when every component is within the tolerance. Otherwise each named
    misconception's answer is compared with the given one (all components within the same
    tolerance); the first that matches names the mistake. The score is the share of
    correct components (partial credit), 0 for a multiple-choice answer that is wrong.
    """
    n = len(exp.values)
    if len(given) != n:
        msg = tr(
            lang,
            de=f"Erwartet werden {n} Werte, die Antwort hat {len(given)}.",
            en=f"{n} values are expected, the answer has {len(given)}.",
        )
        return CheckResult(Verdict.INCORRECT, 0.0, msg, "wrong-count")
    tol = exp.tolerance
    comps = tuple(tol.accepts(g, t) for g, t in zip(given, exp.values, strict=True))
    if all(comps):
        ok = tr(lang, de="Richtig.", en="Correct.")
        return CheckResult(Verdict.CORRECT, 1.0, ok, None, comps)
    for mis in wrong():
        if values_match(given, mis.values, tol):
            score = 0.0 if exp.choices is not None else sum(comps) / n
            verdict = Verdict.PARTIAL if score > 0 else Verdict.INCORRECT
            return CheckResult(verdict, score, kind.message(mis.code, lang), mis.code, comps)
    score = 0.0 if exp.choices is not None else sum(comps) / n
    if exp.choices is not None:
        fb = tr(lang, de="Diese Wahl ist nicht richtig.", en="That choice is not right.")
    elif n == 1:
        fb = tr(
            lang,
            de=f"Der Wert ist nicht richtig ({tol.describe('de')} verlangt).",
            en=f"The value is not right ({tol.describe('en')} required).",
        )
    else:
        bad = ", ".join(lbl for lbl, ok in zip(exp.labels, comps, strict=True) if not ok)
        fb = tr(
            lang,
            de=f"Nicht richtig: {bad} ({tol.describe('de')} verlangt).",
            en=f"Not right: {bad} ({tol.describe('en')} required).",
        )
    verdict = Verdict.PARTIAL if score > 0 else Verdict.INCORRECT
    return CheckResult(verdict, score, fb, None, comps)


def distinct_misconceptions(exp: Expected, wrong: Sequence[Misconception]) -> bool:
    """True when no misconception's answer is accepted as correct, and no two coincide.

    Generators reject variants for which this is False: such a variant teaches nothing
    about the mistake (its answer would pass, or could not be told from another mistake).
    """
    tol = exp.tolerance
    seen: list[tuple[Number, ...]] = []
    for mis in wrong:
        if len(mis.values) == len(exp.values) and all(
            tol.accepts_number(m, t) for m, t in zip(mis.values, exp.values, strict=True)
        ):
            return False
        for other in seen:
            if len(other) == len(mis.values) and all(
                tol.accepts_number(m, t) for m, t in zip(mis.values, other, strict=True)
            ):
                return False
        seen.append(mis.values)
    return True


def keep_distinct(exp: Expected, wrong: Sequence[Misconception]) -> list[Misconception]:
    """The misconceptions, in order, without those whose answer the key's tolerance accepts
    as correct or as an earlier one's (for hand-written sheets, where generators could not
    reject the variant)."""
    kept: list[Misconception] = []
    for m in wrong:
        if distinct_misconceptions(exp, [*kept, m]):
            kept.append(m)
    return kept
