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

import functools
import math
import re
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from enum import StrEnum
from fractions import Fraction
from typing import TYPE_CHECKING, Any, TypeVar

from cgtutor.answers import (
    DEFAULT_TOLERANCE,
    Answer,
    Scalar,
    Tolerance,
    ToleranceKind,
    parse_answer,
)
from cgtutor.errors import AnswerFormatError, CgtutorError
from cgtutor.kinds.text import LAYOUTS, answer_text, component_words, format_notes
from cgtutor.records import Record, as_dict

if TYPE_CHECKING:
    import random

    from cgtutor.kinds.glcheck import GLComparison

LANGS = ("de", "en")
DEFAULT_LANG = "de"

#: At most this many lines in a hint (:meth:`Kind.hint`).
HINT_LINES = 8

#: A value in an answer key: exact where the inputs are exact, else a float.
Number = Fraction | float


def memoised(
    memo: dict[str, Any], params: Mapping[str, Any], build: Callable[[Any], Any], size: int
) -> Any:
    """``build(params)``, remembered in ``memo`` under the parameters' canonical JSON text (a
    frozen key: later changes to ``params`` are seen; ``build`` gets a fresh copy), keeping the
    ``size`` most recently used (the dict's order is the recency order). The one memo rule
    of the kinds' keys, null answers and shared computations."""
    import json

    key = json.dumps(params, sort_keys=True, default=str)
    hit = memo.pop(key, None)
    if hit is None:
        if not memo:
            _MEMOS.setdefault(id(memo), memo)  # for forget_variants
        hit = build(json.loads(key))
        if len(memo) >= size:
            del memo[next(iter(memo))]
    memo[key] = hit  # (re)inserted last
    return hit


_T = TypeVar("_T")
#: The memos of :func:`memoised` (by id; they live as long as their kinds and classes) and
#: the caches of :func:`variant_cache`: what :func:`forget_variants` clears.
_MEMOS: dict[int, dict[str, Any]] = {}
_CACHES: list[Callable[[], None]] = []


def variant_cache(
    maxsize: int,
) -> Callable[[Callable[..., _T]], functools._lru_cache_wrapper[_T]]:
    """``functools.lru_cache(maxsize)`` for work on one variant's parameters, which
    :func:`forget_variants` clears."""

    def wrap(fn: Callable[..., _T]) -> functools._lru_cache_wrapper[_T]:
        cached = functools.lru_cache(maxsize=maxsize)(fn)
        _CACHES.append(cached.cache_clear)
        return cached

    return wrap


def forget_variants() -> None:
    """Forget what the kinds remember of the variants seen so far (the memos of the keys,
    mistakes, null answers and shared computations). The memos make a variant that is asked
    about again cheap (checking one answer asks for the key and every mistake); a writer
    that reaches each variant of a course once calls this between variants, so that its
    memory does not grow with the roster. Only speed changes, never a result."""
    for memo in _MEMOS.values():
        memo.clear()
    for clear in _CACHES:
        clear()


def tr(lang: str, *, de: str, en: str) -> str:
    """Pick the German or English text (German is the lecture's language and the default)."""
    return en if lang == "en" else de


class Verdict(StrEnum):
    CORRECT = "correct"
    PARTIAL = "partial"
    #: The right values, but to fewer places than asked (or rounded the wrong way).
    IMPRECISE = "imprecise"
    INCORRECT = "incorrect"
    UNPARSEABLE = "unparseable"


class Basis(StrEnum):
    """Why a component earned its credit, or did not (``check --json``: ``"basis"``)."""

    #: Within the tolerance of the key.
    CORRECT = "correct"
    #: Computed correctly from the student's own (wrong) earlier part.
    FOLLOW_THROUGH = "follow-through"
    #: Right, but a null answer (all zero, a copied input) gets it right too: no evidence.
    GIVEN_AWAY = "given-away"
    #: Changed by the named mistake the answer shows.
    MISTAKE = "mistake"
    #: Not right.
    WRONG = "wrong"


#: The basis values as plain strings (an enum member's ``.value`` costs a lookup per use).
_B_CORRECT = Basis.CORRECT.value
_B_FOLLOW_THROUGH = Basis.FOLLOW_THROUGH.value
_B_GIVEN_AWAY = Basis.GIVEN_AWAY.value
_B_MISTAKE = Basis.MISTAKE.value
_B_WRONG = Basis.WRONG.value


class Policy(Record):
    """How a sheet wants answers credited (top-level keys of a sheet; defaults here).

    ``imprecise_credit`` is the score of an :attr:`Verdict.IMPRECISE` answer (the right values
    to fewer places than asked), from 0 (the default) to 1. ``repeated_answers`` says which
    row counts when ``grade`` reads several rows of one student for one exercise: ``"last"``
    (the default, as a learning platform counts the last submission), ``"first"`` or
    ``"best"``.
    """

    imprecise_credit: float = 0.0
    repeated_answers: str = "last"


DEFAULT_POLICY = Policy()
#: The values of :attr:`Policy.repeated_answers`.
REPEATED_ANSWERS = ("last", "first", "best")

#: Codes of the answers that show no use of the asked computation (no credit, ever).
ALL_ZERO = "all-zero"
COPIED_INPUT = "copied-input"
#: A degenerate value (a cosine of 1, an identity) where the key is not: no evidence.
DEGENERATE = "degenerate"
#: One constant written for every component (:func:`constant_answers`).
CONSTANT = "constant"
#: A right answer to fewer places than asked (or truncated instead of rounded).
IMPRECISE = "imprecise"

#: Messages of the codes every kind shares (German, English).
SHARED_MESSAGES: dict[str, tuple[str, str]] = {
    ALL_ZERO: (
        "Eine Antwort aus lauter Nullen lässt keinen Rechenweg erkennen und erhält keine Punkte.",
        "An answer of all zeros shows no working; it earns no credit.",
    ),
    COPIED_INPUT: (
        "Diese Antwort ist ein Wert aus der Aufgabenstellung, unverändert übernommen; "
        "gefragt ist, was sich daraus ergibt.",
        "This answer is a value from the statement, copied unchanged; the question asks what "
        "follows from it.",
    ),
    CONSTANT: (
        "Überall derselbe Wert lässt keinen Rechenweg erkennen; diese Antwort erhält keine Punkte.",
        "The same value everywhere shows no working; this answer earns no credit.",
    ),
    DEGENERATE: (
        "Dieser Wert (eine 1, eine Einheitsmatrix) ändert nichts und lässt keinen Rechenweg "
        "erkennen; er erhält keine Punkte, und was aus ihm folgt, auch nicht.",
        "This value (a 1, an identity) changes nothing and shows no working; it earns no "
        "credit, and neither does what follows from it.",
    ),
}


class Expected(Record):
    """The answer key of one exercise.

    ``values`` are the components in the order a student writes them; ``labels`` name them
    (``"R"``, ``"G"``, ``"B"``; ``"level 1 [0,0]"`` …) for feedback; ``rows`` gives the row
    lengths when the answer is a matrix (or a list of levels); ``tolerance`` is the accepted
    precision (exact integers use :meth:`Tolerance.absolute` ``(0)``); ``choices`` is set for
    multiple-choice answers (then ``values`` holds the index of the right option).

    The answer's written shape is data: ``formats`` names each component's format (a name
    of :data:`cgtutor.kinds.text.COMPONENT_FORMATS`: ``number``, ``whole``, ``index``, a
    kind's words; None or a shorter tuple: ``number`` for the rest) and ``layout`` how the
    components are joined (:data:`cgtutor.kinds.text.LAYOUTS`).
    """

    values: tuple[Number, ...]
    labels: tuple[str, ...]
    tolerance: Tolerance = DEFAULT_TOLERANCE
    rows: tuple[int, ...] | None = None
    choices: tuple[str, ...] | None = None
    integer: bool = False
    #: The parts of the answer (component indices, in order), where a mistake in one part
    #: carries into the next (lod's ρ → λ → levels, a mip-map's levels) or parts belong
    #: together (wrap's rows). None: every component is a part of its own.
    parts: tuple[tuple[int, ...], ...] | None = None
    formats: tuple[str, ...] | None = None
    layout: str = "list"

    def __post_init__(self) -> None:
        if len(self.values) != len(self.labels):
            raise ValueError("Expected: values and labels differ in length")
        if self.layout not in LAYOUTS:
            raise ValueError(f"Expected: unknown layout {self.layout!r}")

    def fields(self) -> dict[str, Any] | None:
        """The key as JSON data, exactly (values as :meth:`Misconception.fields` writes
        them), or None where a value is not a Fraction or a finite float, or for a kind's
        own subclass (its methods are not data): :meth:`from_fields` gives it back."""
        values = _number_fields(self.values)
        if values is None or type(self) is not Expected:
            return None
        return {
            "values": values,
            "labels": list(self.labels),
            "tolerance": [str(self.tolerance.kind), _fraction_text(self.tolerance.value)],
            "rows": None if self.rows is None else list(self.rows),
            "choices": None if self.choices is None else list(self.choices),
            "integer": self.integer,
            "parts": None if self.parts is None else [list(p) for p in self.parts],
            "formats": None if self.formats is None else list(self.formats),
            "layout": self.layout,
        }

    @classmethod
    def from_fields(cls, data: Any) -> Expected | None:
        """The key of :meth:`fields`' data, or None where ``data`` is not such data."""
        if not isinstance(data, dict) or set(data) != _EXPECTED_FIELDS:
            return None
        values = _numbers_of(data["values"])
        tol = data["tolerance"]
        if values is None or not (isinstance(tol, list) and len(tol) == 2):
            return None
        tvalue = _numbers_of([tol[1]])
        if tvalue is None or type(tvalue[0]) is not Fraction or tol[0] not in _TOLERANCE_KINDS:
            return None

        def texts(x: Any) -> tuple[str, ...] | None:
            ok = isinstance(x, list) and all(isinstance(t, str) for t in x)
            return tuple(x) if ok else None

        def ints(x: Any) -> tuple[int, ...] | None:
            ok = isinstance(x, list) and all(type(t) is int for t in x)
            return tuple(x) if ok else None

        labels = texts(data["labels"])
        rows = None if data["rows"] is None else ints(data["rows"])
        choices = None if data["choices"] is None else texts(data["choices"])
        formats = None if data["formats"] is None else texts(data["formats"])
        parts = None
        if data["parts"] is not None:
            got = [ints(p) for p in data["parts"]] if isinstance(data["parts"], list) else [None]
            if any(p is None for p in got):
                return None
            parts = tuple(p for p in got if p is not None)
        refused = (
            labels is None
            or (data["rows"] is not None and rows is None)
            or (data["choices"] is not None and choices is None)
            or (data["formats"] is not None and formats is None)
            or type(data["integer"]) is not bool
            or not isinstance(data["layout"], str)
        )
        if refused or labels is None:
            return None
        try:
            return cls(values=values, labels=labels,
                       tolerance=Tolerance(ToleranceKind(tol[0]), tvalue[0]), rows=rows,
                       choices=choices, integer=data["integer"], parts=parts, formats=formats,
                       layout=data["layout"])  # fmt: skip
        except (ValueError, CgtutorError):
            return None

    def part_of(self) -> tuple[int, ...]:
        """The part index of every component (found once for each shape of parts: grading
        asks for every answer)."""
        return _part_of(self.parts, len(self.values))

    def canonical(self, lang: str = "en") -> str:
        """A text that :func:`~cgtutor.answers.parse_answer` reads back as this answer."""
        return self.text_for(self.values, lang)

    def text_for(self, values: Sequence[Number], lang: str = "en") -> str:
        """The canonical text of ``values`` written in this answer's shape and precision
        (used for the key, and to write out what a misconception would answer)."""
        if self.choices is not None:
            return self.choices[int(values[0])]
        places = self.tolerance.canonical_places()
        return answer_text(values, self.formats, self.layout, self.rows, places, lang)

    def spellings(self, i: int, value: Number) -> tuple[str, ...]:
        """The words a student may write for ``value`` as component ``i`` (the ones keys
        write first: German, English), or ``()`` where it is written as a number: its
        format's words (:func:`cgtutor.kinds.text.component_words`). A learning platform's
        short-answer field accepts exactly these, ignoring case (:mod:`cgtutor.outputs.lms`);
        each is one that the kind's parser reads."""
        fmts = self.formats or ()
        return component_words(fmts[i], value) if i < len(fmts) else ()

    def is_whole(self, i: int) -> bool:
        """Whether component ``i`` is a whole number (or a word) by the answer's spec: an
        integer key, a multiple choice, or a component format other than ``number``
        (``whole``, ``index``, a kind's words). Such a component is never asked to decimal
        places: statements say "als ganze Zahl" / "as a whole number"."""
        if self.integer or self.choices is not None:
            return True
        fmts = self.formats or ()
        return i < len(fmts) and fmts[i] != "number"

    def word_note(self, lang: str) -> str:
        """The words this answer may hold, said in a phrase for a learning platform's
        statement (``''``: numbers only), whether or not the key holds one (the note gives
        nothing away): e.g. "für die Randfarbe: Rand (oder b)"."""
        return format_notes(self.formats, lang)


@functools.lru_cache(maxsize=256)
def _part_of(parts: tuple[tuple[int, ...], ...] | None, n: int) -> tuple[int, ...]:
    if parts is None:
        return tuple(range(n))
    out = [0] * n
    for k, idx in enumerate(parts):
        for i in idx:
            out[i] = k
    return tuple(out)


class Misconception(Record):
    """A named mistake: its stable code, and the answer it produces for these parameters."""

    code: str
    values: tuple[Number, ...]

    def fields(self) -> list[Any] | None:
        """The mistake as JSON data, exactly: ``[code, values]``, a Fraction as the text
        ``"p/q"``, a float as a finite JSON number (which reads back as the same float);
        None where a value is neither."""
        values = _number_fields(self.values)
        return None if values is None else [self.code, values]

    @classmethod
    def from_fields(cls, data: Any) -> Misconception | None:
        """The mistake of :meth:`fields`' data, or None where ``data`` is not such data."""
        if not (isinstance(data, list) and len(data) == 2 and isinstance(data[0], str)):
            return None
        values = _numbers_of(data[1])
        return None if values is None else cls(data[0], values)


#: A Fraction's text in :meth:`Misconception.fields`.
_FRACTION_TEXT = re.compile(r"(-?[0-9]{1,400})/([1-9][0-9]{0,399})")


def _fraction_text(v: Fraction) -> str:
    return f"{v.numerator}/{v.denominator}"


def _number_fields(values: Sequence[Any]) -> list[Any] | None:
    """Values as JSON data, exactly: a Fraction as ``"p/q"``, a finite float as itself;
    None where one is neither."""
    out: list[Any] = []
    for v in values:
        if type(v) is float and math.isfinite(v):
            out.append(v)
        elif type(v) is Fraction:
            out.append(_fraction_text(v))
        else:
            return None
    return out


def _numbers_of(data: Any) -> tuple[Number, ...] | None:
    """The values of :func:`_number_fields`' data, or None where it is not such data."""
    if not isinstance(data, list):
        return None
    values: list[Number] = []
    for v in data:
        if isinstance(v, float):
            values.append(v)
        elif isinstance(v, str) and (m := _FRACTION_TEXT.fullmatch(v)) is not None:
            values.append(Fraction(int(m[1]), int(m[2])))
        else:
            return None
    return tuple(values)


class CheckResult(Record):
    """The verdict on one answer. ``code`` is a misconception code, ``"format"`` for an
    unparseable answer, ``"wrong-count"`` for the wrong number of values, or ``None``."""

    verdict: Verdict
    score: float
    feedback: str
    code: str | None = None
    components: tuple[bool, ...] = ()
    #: Every named mistake (or null answer) the answer matches, ``code`` first: where several
    #: mistakes give the same answer, the answer cannot tell which one was made.
    candidates: tuple[str, ...] = ()
    #: Per component, why it earned its credit or not (:class:`Basis` values).
    basis: tuple[str, ...] = ()

    def __init__(
        self,
        verdict: Verdict,
        score: float,
        feedback: str,
        code: str | None = None,
        components: tuple[bool, ...] = (),
        candidates: tuple[str, ...] = (),
        basis: tuple[str, ...] = (),
    ) -> None:
        # Written out (one per graded answer): twice as fast as Record's generic __init__.
        d = self.__dict__
        d["verdict"] = verdict
        d["score"] = score
        d["feedback"] = feedback
        d["code"] = code
        d["components"] = components
        d["candidates"] = candidates
        d["basis"] = basis

    @property
    def correct(self) -> bool:
        return self.verdict is Verdict.CORRECT

    def to_json(self) -> dict[str, Any]:
        return {
            "verdict": str(self.verdict),
            "score": self.score,
            "feedback": self.feedback,
            "misconception": self.code,
            "candidates": list(self.candidates),
            "components": list(self.components),
            "basis": list(self.basis),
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


def _own_statement(t: str) -> bool:
    """Whether ``t`` is an equation of its own (``|n|² = 1.1``, ``a = 1, b = 2``), not the
    continuation of the one before (``1024·4/40 = 512/5``): it has an "=" with a named
    quantity on its left, or several equations side by side."""
    if "=" not in t:
        return False
    if _several(t):
        return True
    return any(ch.isalpha() for ch in t.split("=", 1)[0])


def _several(t: str) -> bool:
    """Whether ``t`` holds several equations side by side (``a = 1, b = 2``): split at the
    commas and semicolons outside brackets, more than one part has an "="."""
    depth = 0
    parts = [""]
    for ch in t:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if depth == 0 and ch in ",;":
            parts.append("")
        else:
            parts[-1] += ch
    return sum("=" in p for p in parts) > 1


def step_parts(step: Step, *, decimal: bool = True) -> list[str]:
    """A worked step's formula, substitution and value as lines that never chain unrelated
    equalities: a substitution that is an equation of its own is not prefixed with "=", and
    the value after an equation of its own (or several) is introduced with "⇒", not "=".
    ``decimal``: the exact value followed by its decimal (else the exact value alone)."""
    out: list[str] = []
    prev = ""
    if step.formula:
        out.append(step.formula)
        prev = step.formula
    if step.substitution:
        own = _own_statement(step.substitution)
        out.append(step.substitution if own or not prev else "= " + step.substitution)
        prev = step.substitution if own or not prev else prev + " = " + step.substitution
    value = step.exact or step.decimal
    if value:
        if decimal and step.exact and step.decimal and step.decimal != step.exact:
            value = f"{step.exact}  ≈ {step.decimal}"
        joiner = "≈ " if not step.exact else "= "
        several = _several(prev) or (bool(step.substitution) and _own_statement(step.substitution))
        out.append(("⇒ " if several else joiner) + value)
    return out


def counted(n: int, one: str, many: str) -> str:
    """``n`` and its noun in the right number: ``1 step``, ``2 steps`` (``1 Zeile``,
    ``2 Zeilen``); never "(1 steps)"."""
    return f"{n} {one if n == 1 else many}"


def rows_convention(lang: str, axis: str | None = "t") -> str:
    """The one row convention of every figure that shows a grid (texels, pixels, heights;
    figure types ``grid``, ``colors``, ``mask`` and the tables of texels), said in the same
    words in every statement that shows one (tests/test_rows.py holds them to it): the top
    row first, as the slides draw it, each row labelled with its index j, j = 0 the bottom
    row (OpenGL's order: at t = 0, or y = 0 for pixels). ``axis``: the coordinate that is 0
    on the bottom row (None: none named)."""
    at_de = f" (bei {axis} = 0)" if axis else ""
    at_en = f" (at {axis} = 0)" if axis else ""
    return tr(
        lang,
        de="Tabellen und Bilder zeigen die oberste Zeile zuerst (wie auf den Folien), links "
        f"neben jeder Zeile ihren Index j; Zeile j = 0 liegt unten{at_de}.",
        en="Tables and pictures show the top row first (as the slides draw them), each row's "
        f"index j at its left; row j = 0 lies at the bottom{at_en}.",
    )


def rows_answer(lang: str) -> str:
    """The order of an answer written row by row (a mip-map level, a drawn picture), in
    the same words everywhere: as the figures show them, the top row first."""
    return tr(lang, de="oberste Zeile zuerst", en="top row first")


class Figure(Record):
    """Data for a picture; :mod:`cgtutor.cli.render` draws it.

    ``type`` is one of ``"grid"`` (``data["cells"]``: rows of numbers or ``None``, top row
    first), ``"colors"`` (``data["cells"]``: rows of RGB triples in 0..1, top row first;
    optional ``data["label"]``), ``"mask"`` (``data["mask"]``: rows of bools, top row first,
    optional ``data["marks"]``: list of (row, col) cells to highlight), ``"table"``
    (``data["header"]``, ``data["rows"]``).

    Rows (one convention for every grid, :func:`rows_convention`): stored and shown top row
    first; a statement's grid has ``data["origin"] == "bottom-left"``, so that every view
    labels each row with its index j counted from the bottom (a table of texels writes the
    label in its first column, the top row's j = H − 1 first).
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

    def __post_init__(self) -> None:
        # a convention that a step's note already states is said once, in the step
        notes = [s.note for s in self.steps if s.note]
        kept = tuple(c for c in self.conventions if not any(c in n for n in notes))
        if kept != self.conventions:
            object.__setattr__(self, "conventions", kept)

    def fields(self) -> dict[str, Any]:
        """The solution as JSON data (texts only): :meth:`from_fields` gives it back."""
        return {
            "steps": [as_dict(st) for st in self.steps],
            "answer_exact": self.answer_exact,
            "answer_decimal": self.answer_decimal,
            "answer_tex": self.answer_tex,
            "conventions": list(self.conventions),
        }

    @classmethod
    def from_fields(cls, data: Any) -> Solution | None:
        """The solution of :meth:`fields`' data, or None where ``data`` is not such data
        (a field missing or not a text)."""
        if not isinstance(data, dict) or set(data) != _SOLUTION_FIELDS:
            return None
        steps, conv = data["steps"], data["conventions"]
        texts = [data["answer_exact"], data["answer_decimal"], data["answer_tex"]]
        if not (isinstance(steps, list) and isinstance(conv, list)):
            return None
        if not all(isinstance(t, str) for t in (*texts, *conv)):
            return None
        out = []
        for st in steps:
            if not (isinstance(st, dict) and set(st) == _STEP_FIELDS
                    and all(isinstance(v, str) for v in st.values())):  # fmt: skip
                return None
            out.append(Step(**st))
        return cls(steps=tuple(out), answer_exact=texts[0], answer_decimal=texts[1],
                   answer_tex=texts[2], conventions=tuple(conv))  # fmt: skip


_STEP_FIELDS = frozenset(Step._fields)
_EXPECTED_FIELDS = frozenset(Expected._fields)
_TOLERANCE_KINDS = frozenset(str(k) for k in ToleranceKind)
_SOLUTION_FIELDS = frozenset(Solution._fields)


class TutorStep(Record):
    """One step of a solution that a student can be asked for (``practice --steps``,
    ``check --step``).

    ``name`` is a short ASCII id (``L1``, ``NL1``, ``rho``), stable across releases, since
    scripts name it. ``expected`` is the step's value computed from the student's *own*
    earlier step values where they were given (follow-through), ``key`` the value computed
    from the right earlier values; they differ only after a wrong earlier step. ``mistakes``
    are the answers named mistakes give at this step (codes in :attr:`Kind.messages`), from
    the same earlier values as ``expected``. ``after`` names the earlier steps this one uses.
    """

    name: str
    title_de: str
    title_en: str
    expected: Expected
    key: tuple[Number, ...]
    mistakes: tuple[Misconception, ...] = ()
    after: tuple[str, ...] = ()
    #: Values that show nothing of this step's method (a copied input, N' = N where a map
    #: should tilt it), beside the degenerate ones every step has (:func:`degenerate`):
    #: such a value scores 0 here and earns no follow-through for the later steps.
    nulls: tuple[tuple[Number, ...], ...] = ()

    def title(self, lang: str) -> str:
        return tr(lang, de=self.title_de, en=self.title_en)


#: Earlier step values a student gave: step name -> the values (exact where written exactly).
Given = Mapping[str, Sequence[Fraction]]


class UnknownStepError(CgtutorError):
    """``check --step NAME`` with a name the exercise's solution does not have."""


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
    #: (:mod:`cgtutor.grading.fast`) instead of :meth:`parse` (the verdict is still the
    #: kind's own :meth:`grade`). ``None``: decided from the class (True unless it overrides
    #: :meth:`parse`, :meth:`read_answer` or :meth:`check`). A kind that overrides them and
    #: still reads plain numbers as the grammar does sets True.
    FAST_PARSE: bool | None = None

    #: Whether :meth:`grade` of a plain numeric answer (numbers only, no word) with the key's
    #: number of values is the shared credit model alone (:func:`grade_values`), so that batch
    #: grading may decide the matches of the key, the null answers and the mistakes with its
    #: own bounds (:class:`Matched`). ``None``: True unless the class overrides :meth:`grade`.
    SHARED_GRADE: bool | None = None

    @property
    def shared_grade(self) -> bool:
        """True when plain numeric answers of the key's length are graded by
        :func:`grade_values` alone (see SHARED_GRADE)."""
        if self.SHARED_GRADE is not None:
            return self.SHARED_GRADE
        return type(self).grade is Kind.grade

    @property
    def fast_parse(self) -> bool:
        """True when grading may use the fast numeric reader for this kind (see FAST_PARSE)."""
        t = type(self)
        if t.check is not Kind.check:
            return False
        if self.FAST_PARSE is not None:
            return self.FAST_PARSE
        return t.parse is Kind.parse and t.read_answer is Kind.read_answer

    def solve(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        """The answer key and the named mistakes of ``params``, memoised on the parameters'
        canonical JSON text (a frozen key: later changes to ``params`` are seen), since
        checking one answer asks for the key and every misconception. The work is
        :meth:`compute`'s."""
        memo = self.__dict__.setdefault("_solved", {})
        return memoised(memo, params, self.compute, self.SOLVE_CACHE)

    def solved_memo(self, params: Mapping[str, Any]) -> Any:
        """What :meth:`solve` remembers of ``params`` (None when nothing): a worker process
        that drew the variant hands it to the writer with the variant
        (:meth:`remember_solved`), which would otherwise compute it again."""
        memo = self.__dict__.get("_solved")
        if not memo:
            return None
        import json

        return memo.get(json.dumps(params, sort_keys=True, default=str))

    def remember_solved(self, params: Mapping[str, Any], solved: Any) -> None:
        """Remember ``solved`` (a worker's :meth:`solved_memo`) as :meth:`solve` of
        ``params``, by :meth:`solve`'s memo rule."""
        memo = self.__dict__.setdefault("_solved", {})
        memoised(memo, params, lambda _: solved, self.SOLVE_CACHE)

    def remember_key(self, params: Mapping[str, Any], exp: Expected) -> None:
        """Remember ``exp`` (the key recorded for ``params``, as :meth:`key` computes it) as
        :meth:`key` of ``params``, by its memo rule."""
        keys = self.__dict__.setdefault("_keys", {})
        memoised(keys, params, lambda _: exp, self.SOLVE_CACHE)

    def null_evidence(
        self, params: Mapping[str, Any], exp: Expected
    ) -> tuple[tuple[Misconception, ...], tuple[bool, ...]]:
        """The null answers of ``params`` and, per component, whether one of them is right
        there too ("given away"); memoised like :meth:`solve` (grading asks for every
        answer)."""

        def build(p: Mapping[str, Any]) -> tuple[tuple[Misconception, ...], tuple[bool, ...]]:
            nulls = tuple(self.null_answers(p))
            n = len(exp.values)
            tol = exp.tolerance
            away = tuple(
                any(
                    len(z.values) == n and tol.accepts_number(z.values[i], exp.values[i])
                    for z in nulls
                )
                for i in range(n)
            )
            return (*nulls, *constant_answers(exp, nulls)), away

        memo = self.__dict__.setdefault("_nulls", {})
        return memoised(memo, params, build, self.SOLVE_CACHE)

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        """The key and the distinct named mistakes, not memoised (kinds that implement it
        inherit :meth:`expected` and :meth:`misconceptions` through :meth:`solve`)."""
        raise NotImplementedError

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        """Optional: the key alone, ``compute(params)[0]`` without the mistakes, for a kind
        whose mistakes cost more than its key (:meth:`key` uses it)."""
        return self.expected(params)

    def key(self, params: Mapping[str, Any]) -> Expected:
        """The answer key, without computing the named mistakes where the kind can
        (:meth:`compute_key`) and they are not known yet: checking a right answer, a
        statement and the JSON export need none of them (:meth:`check`). Memoised like
        :meth:`solve` (:func:`forget_variants` clears it)."""
        if type(self).compute_key is Kind.compute_key:
            return self.expected(params)
        memo = self.__dict__.get("_solved")
        if memo:
            import json

            hit = memo.get(json.dumps(params, sort_keys=True, default=str))
            if hit is not None:
                return hit[0]
        # remembered as solve remembers (a statement and the key of one export ask for it)
        keys = self.__dict__.setdefault("_keys", {})
        return memoised(keys, params, self.compute_key, self.SOLVE_CACHE)

    # -- duties every kind implements -------------------------------------------------
    def generate(self, rng: random.Random) -> dict[str, Any]:
        raise NotImplementedError

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        raise NotImplementedError

    def expected(self, params: Mapping[str, Any]) -> Expected:
        return self.solve(params)[0]

    def misconceptions(self, params: Mapping[str, Any]) -> list[Misconception]:
        return list(self.solve(params)[1])

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes the generator keeps apart from each other, from the key and
        from the null answers (issue 21: the finer ones may coincide with them)."""
        raise NotImplementedError

    def teaching(
        self,
        params: Mapping[str, Any],
        required: Iterable[str] = (),
        apart: Coincide | None = None,
    ) -> tuple[Expected, list[Misconception], list[Misconception]] | None:
        """For generators: the key, the kept-apart mistakes and the null answers of the drawn
        variant ``params`` when it teaches: every ``required`` code is among its kept-apart
        mistakes, and they are told apart (:func:`distinct_misconceptions`; with ``apart``,
        also the key, the null answers and the mistakes pairwise, :func:`all_apart`). Else
        None, and the generator draws again."""
        wrong = self.kept_apart(params)  # first: most rejected draws lack a required one
        if not {m.code for m in wrong} >= set(required):
            return None
        exp = self.expected(params)
        nulls = self.null_answers(params)
        if not distinct_misconceptions(exp, wrong, nulls):
            return None
        if apart is not None and not all_apart(exp, [m.values for m in (*nulls, *wrong)], apart):
            return None
        return exp, wrong, nulls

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

    # -- steps, for the tutor -------------------------------------------------------------
    def steps(self, params: Mapping[str, Any], given: Given | None = None) -> tuple[TutorStep, ...]:
        """The solution as named steps, in order, the last one being the whole answer.

        ``given`` holds the student's own values of earlier steps: each step's ``expected``
        is computed from them where present (follow-through), its ``key`` from the right
        values. The default is one step, the answer; kinds override it with the chain their
        worked solution computes (the steps a student can be asked for one by one)."""
        exp = self.expected(params)
        wrong = keep_distinct(exp, self.misconceptions(params))
        return (
            TutorStep(
                name="answer", title_de="Ergebnis", title_en="Result", expected=exp,
                key=exp.values, mistakes=tuple(wrong),
            ),
        )  # fmt: skip

    def check_step(
        self,
        params: Mapping[str, Any],
        name: str,
        text: str,
        lang: str = DEFAULT_LANG,
        *,
        given: Given | None = None,
    ) -> CheckResult:
        """Check the student's ``text`` for the step ``name``, against the step computed from
        the student's own earlier values ``given`` (raises :class:`UnknownStepError`)."""
        if given:
            given = self.snap_given(params, given)
        by_name = {st.name: st for st in self.steps(params, given)}
        if name not in by_name:
            raise UnknownStepError(
                f"The solution has no step {name!r}; its steps: {', '.join(by_name)}."
            ).with_german(
                f"Die Lösung hat keinen Schritt „{name}“; mögliche Schritte: {', '.join(by_name)}."
            )
        st = by_name[name]
        try:
            answer = self.parse_step(params, st, text, lang=lang)
        except AnswerFormatError as err:
            return unreadable(err, lang)
        weak = self.unsupported_steps(params, given) if given else frozenset()
        return grade_step(self, st, answer.values, lang, given or {}, weak)

    def unsupported_steps(self, params: Mapping[str, Any], given: Given) -> frozenset[str]:
        """The earlier steps whose given values are no evidence of their method, so that no
        later step earns follow-through from them: a value off the key that is degenerate
        (:func:`degenerate`: a zero vector, a zero cosine, an identity) or one of the step's
        :attr:`TutorStep.nulls`, or a value that follows only from such a value."""
        weak: set[str] = set()
        right_chain = {st.name: st for st in self.steps(params)}
        for st in self.steps(params, given):
            if st.name not in given:
                continue
            own = [Fraction(v) for v in given[st.name]]
            tol = st.expected.tolerance
            if len(own) != len(st.key):
                weak.add(st.name)
                continue
            on_key = [tol.accepts_number(g, k) for g, k in zip(own, st.key, strict=True)]
            if all(on_key):
                continue
            founded = not any(a in weak for a in st.after)
            ok = [
                k or (founded and tol.accepts_number(g, e))
                for k, g, e in zip(on_key, own, st.expected.values, strict=True)
            ]
            right = right_chain.get(st.name)
            named = [m.values for m in (*st.mistakes, *(right.mistakes if right else ()))]
            if (
                degenerate(own, st.key, tol, integer=_integer(st.expected))
                or any(same_values(own, z, tol) for z in st.nulls)
                or not founds(own, st.key, ok, tol, named)
            ):
                weak.add(st.name)
        return frozenset(weak)

    def snap_given(self, params: Mapping[str, Any], given: Given) -> dict[str, list[Fraction]]:
        """The student's earlier step values, each replaced by the exact value it stands for
        when it is within the step's tolerance of it: of the step computed from the student's
        own earlier values (follow-through), else of the key. A student types N = 0.707 for
        √2/2; the next steps are then computed from √2/2, not from the rounded 0.707, so that
        rounding never turns a right next step wrong."""
        out: dict[str, list[Fraction]] = {}
        for st in self.steps(params):
            if st.name not in given:
                continue
            own = list(given[st.name])
            now = next(x for x in self.steps(params, out) if x.name == st.name)
            tol = now.expected.tolerance
            for target in (now.expected.values, now.key):
                if same_values(own, target, tol):
                    own = [Fraction(t) for t in target]
                    break
            out[st.name] = own
        for n, v in given.items():  # names the chain does not have stay as given
            out.setdefault(n, list(v))
        return out

    def parse_step(
        self, params: Mapping[str, Any], st: TutorStep, text: str, *, lang: str | None = None
    ) -> Answer:
        """Parse a student's text for one step: by default :meth:`parse` with the step's own
        key (so a kind's vocabulary, colour names or ``Rand``, is read at every step)."""
        return self.parse(params, text, exp=st.expected, lang=lang)

    def idea(self, params: Mapping[str, Any], lang: str) -> str:
        """The first hint: which quantities matter, in the order they are computed (the
        steps' titles). Kinds may say more."""
        titles = [st.title(lang) for st in self.steps(params)]
        if len(titles) <= 1:  # one step, the answer: the worked solution's steps say more
            sol = self.explain(params, lang).steps
            titles = list(dict.fromkeys(st.title for st in sol[:-1] or sol))
            first = next((st for st in sol if st.formula), None)
            if first is not None and len(titles) <= 1:
                return tr(lang, de="Ansatz: ", en="Start from: ") + (
                    f"{first.title}: {first.formula}."
                )
        return tr(lang, de="Lösungsweg: ", en="The way: ") + " → ".join(titles) + "."

    def hint_ladder(self, params: Mapping[str, Any], lang: str) -> list[list[str]]:
        """Hints that escalate, one list of lines per level: the idea, then the formulas,
        then the worked solution's steps one by one with this exercise's numbers, up to the
        first that shows the answer, which is the last level: reaching it counts as seeing
        the solution (the session says so at the start)."""
        levels = [[self.idea(params, lang)], self.hint(params, lang)]
        sol = self.explain(params, lang)
        exp = self.expected(params)
        shown = {x for x in (sol.answer_exact, sol.answer_decimal, exp.canonical(lang)) if x}
        for step in sol.steps:
            parts = step_parts(step, decimal=False)
            if not (step.formula or step.substitution) and parts:
                parts = [parts[0][2:]]  # the value alone: "title: value"
            line = f"{step.title}: " + " ".join(parts)
            levels.append([line] + ([step.note] if step.note else []))
            if step.exact in shown or step.decimal in shown or any(a in line for a in shown):
                break
        return levels

    def title(self, lang: str) -> str:
        return tr(lang, de=self.title_de, en=self.title_en)

    def message(self, code: str, lang: str) -> str:
        de, en = self.messages[code] if code in self.messages else SHARED_MESSAGES[code]
        return tr(lang, de=de, en=en)

    def null_answers(self, params: Mapping[str, Any]) -> list[Misconception]:
        """Answers that show no use of the asked computation: all zeros (numeric answers),
        and what a kind adds (a vector of the statement copied, the ambient term alone).
        Such an answer scores 0, and a component that one of them gets right earns no credit
        of its own (:class:`Basis` ``given-away``)."""
        exp = self.expected(params)
        if exp.choices is not None:
            return []
        return [Misconception(ALL_ZERO, tuple(Fraction(0) for _ in exp.values))]

    def follow_through(
        self, params: Mapping[str, Any], given: Sequence[Fraction]
    ) -> Sequence[Number | None] | None:
        """For answers in parts that build on each other: what each component should be,
        computed from the student's own earlier parts (None where nothing follows). A part
        that matches it earns its credit even where the earlier part was wrong."""
        return None

    #: The promise of :meth:`follows` where it does not depend on the parameters.
    FOLLOWS: bool = False

    def follows(self, params: Mapping[str, Any]) -> bool:
        """A promise: True only when :meth:`follow_through` gives values (not None) for every
        exact answer of the key's length, so that grading may skip it where an unfounded
        first wrong part leaves nothing to follow. False (the default) promises nothing:
        grading then asks :meth:`follow_through`. By default :attr:`FOLLOWS`."""
        return self.FOLLOWS

    def parse(
        self,
        params: Mapping[str, Any],
        text: str,
        *,
        exp: Expected | None = None,
        lang: str | None = None,
    ) -> Answer:
        """Parse a student's text for this exercise (raises AnswerFormatError). ``lang`` is
        the student's language: in English a number shaped like ``16,384`` is refused as
        ambiguous (docs/usage.md)."""
        exp = exp or self.expected(params)
        if exp.choices is not None:
            from cgtutor.answers import parse_choice

            idx = exp.choices.index(parse_choice(text, exp.choices))
            return Answer(values=(Scalar(float(idx), Fraction(idx)),), rows=None, text=text)
        return self.read_answer(params, text, exp, lang)

    def read_answer(
        self, params: Mapping[str, Any], text: str, exp: Expected, lang: str | None
    ) -> Answer:
        """A value answer (the key has no choices): the answer grammar. A kind whose answers
        hold words (the border, a face, a colour) overrides this, not :meth:`parse`, so that
        the value-or-choice switch stays in one place."""
        return parse_answer(text, expected_count=len(exp.values), lang=lang)

    def check(
        self,
        params: Mapping[str, Any],
        text: str,
        lang: str = DEFAULT_LANG,
        *,
        exp: Expected | None = None,
        wrong: Sequence[Misconception] | None = None,
        policy: Policy = DEFAULT_POLICY,
    ) -> CheckResult:
        """Check a student's text: parse it, compare per component, diagnose mistakes (the
        mistakes are computed only for an answer that is not right)."""
        exp = exp or self.key(params)
        try:
            answer = self.parse(params, text, exp=exp, lang=lang)
        except AnswerFormatError as err:
            return unreadable(err, lang)
        return self.grade(params, answer, lang, exp=exp, wrong=wrong, policy=policy)

    def grade(
        self,
        params: Mapping[str, Any],
        answer: Answer,
        lang: str = DEFAULT_LANG,
        *,
        exp: Expected | None = None,
        wrong: Sequence[Misconception] | None = None,
        policy: Policy = DEFAULT_POLICY,
    ) -> CheckResult:
        """Grade a parsed answer against the key (see :func:`grade_values`); the mistakes, when
        not given, are computed when the credit model first asks for them."""
        exp = exp or self.key(params)
        return grade_values(
            self,
            params,
            exp,
            answer.values,
            lang,
            wrong if wrong is not None else _LazyMistakes(self, params),
            policy,
        )


def parse_with_words(
    text: str,
    exp: Expected,
    lang: str | None,
    words: re.Pattern[str],
    number: str | Callable[[re.Match[str]], str],
) -> Answer:
    """The answer grammar after each match of ``words`` is replaced by ``number`` (a text or a
    function of the match: the border word as ``(-1)``, a face word as its code), the
    student's text kept as written. A text over 10,000 characters is read as it is (the
    grammar refuses it with its own message)."""
    if not isinstance(text, str):
        raise TypeError("an answer must be a str")
    read = words.sub(number, text) if len(text) <= 10_000 else text
    ans = parse_answer(read, expected_count=len(exp.values), lang=lang)
    return Answer(values=ans.values, rows=ans.rows, text=text)


class _LazyMistakes(Sequence[Misconception]):
    """``kind.misconceptions(params)``, computed on first use (a right answer needs none)."""

    def __init__(self, kind: Kind, params: Mapping[str, Any]) -> None:
        self._kind = kind
        self._params = params
        self._list: list[Misconception] | None = None

    def _get(self) -> list[Misconception]:
        if self._list is None:
            self._list = self._kind.misconceptions(self._params)
        return self._list

    def __len__(self) -> int:
        return len(self._get())

    def __getitem__(self, i: Any) -> Any:
        return self._get()[i]

    def __iter__(self) -> Iterator[Misconception]:
        return iter(self._get())


def _format_feedback(err: AnswerFormatError, lang: str) -> str:
    prefix = tr(lang, de="Die Antwort ist nicht lesbar", en="The answer could not be read")
    return f"{prefix}: {err.localized(lang)}"


def unreadable(err: AnswerFormatError, lang: str) -> CheckResult:
    """The verdict on an answer the grammar refuses: unparseable, 0, and why (one wording for
    :meth:`Kind.check`, the steps and the batch grader)."""
    return CheckResult(Verdict.UNPARSEABLE, 0.0, _format_feedback(err, lang), "format")


def values_match(given: Sequence[Scalar], target: Sequence[Number], tol: Tolerance) -> bool:
    """True when ``given`` has ``target``'s length and ``tol`` accepts every component."""
    return _all_accepted(given, target, tol)


def _all_accepted(a: Sequence[Any], b: Sequence[Any], tol: Tolerance) -> bool:
    """The one loop of the tolerance-aware equalities (a hot path: no generator)."""
    if len(a) != len(b):
        return False
    accepts = tol.accepts
    for x, y in zip(a, b):
        if not accepts(x, y):
            return False
    return True


def same_values(a: Sequence[Number], b: Sequence[Number], tol: Tolerance) -> bool:
    """True when ``a`` and ``b`` have the same length and ``tol`` accepts every component of
    ``a`` as the one of ``b`` (``b`` is the reference: a relative band is taken around it).
    The one tolerance-aware equality of answer vectors (misconceptions, keys, null answers)."""
    return _all_accepted(a, b, tol)


def step_mistakes(
    exp: Expected, key: Sequence[Number], raw: Iterable[tuple[str, Sequence[Number]]]
) -> tuple[Misconception, ...]:
    """A step's named mistakes that an answer can show, in order, their values as given.

    Dropped: a candidate of another length than the step's answer, and one that the step's
    tolerance accepts as the key, as the step's expected value (the student's own
    follow-through value) or as all zeros. The last is decided with the tolerance, not
    exactly: a mistake whose answer cannot be told from zeros to the asked precision is
    never named (an answer of zeros is graded as all-zero first, :func:`grade_step`)."""
    tol = exp.tolerance
    n = len(exp.values)
    out = []
    for code, vals in raw:
        vs = tuple(vals)
        if len(vs) != n or same_values(vs, key, tol) or same_values(vs, exp.values, tol):
            continue
        if same_values(vs, [0] * n, tol):
            continue
        out.append(Misconception(code, vs))
    return tuple(out)


class Matched(Record):
    """What :func:`grade_values` first decides about an answer, decided by a caller that has
    the same tests faster (the batch grader's bounds, :mod:`cgtutor.grading.fast`): per
    component whether the key accepts it, per component whether a null answer is right there
    too (:meth:`Kind.null_evidence`), the null answers and the misconceptions whose every
    value accepts the answer (as :func:`values_match` decides), in their order."""

    comps: tuple[bool, ...]
    given_away: tuple[bool, ...]
    null_hits: list[Misconception]
    hits: list[Misconception]

    def __init__(
        self, comps: tuple[bool, ...], given_away: tuple[bool, ...],
        null_hits: list[Misconception], hits: list[Misconception],
    ) -> None:  # fmt: skip
        # Written out (one per answer the batch grader reads fast), as Scalar's is.
        d = self.__dict__
        d["comps"] = comps
        d["given_away"] = given_away
        d["null_hits"] = null_hits
        d["hits"] = hits


def grade_values(
    kind: Kind,
    params: Mapping[str, Any],
    exp: Expected,
    given: Sequence[Scalar],
    lang: str,
    wrong: Sequence[Misconception],
    policy: Policy = DEFAULT_POLICY,
    *,
    matched: Matched | None = None,
    memo: dict[Any, CheckResult] | None = None,
) -> CheckResult:
    """The credit model every kind shares (docs/credit.md).

    1. Every component within the tolerance: correct, full marks.
    2. A null answer (all zeros, a copied input, :meth:`Kind.null_answers`): 0.
    3. A named mistake's answer: 0 on every part the mistake changes; the other parts keep
       their credit. Where several mistakes (or a null answer) give the same answer, all of
       them are candidates and the feedback says that the answer cannot tell them apart.
    4. The right values to fewer places than asked, or truncated: *imprecise*, scored
       ``policy.imprecise_credit`` (default 0).
    5. Otherwise the share of the components that show understanding: a component earns
       credit when it is right, or computed correctly from the student's own earlier part
       (:meth:`Kind.follow_through`), and no null answer gets it right as well.

    A multiple-choice answer scores 1 or 0. ``matched`` (numeric answers of the key's length
    only) hands in the first decisions, made by the caller with the same tests.

    The values decide a few things (which components are right, which null answers and
    mistakes they match, whether they are the key rounded too coarsely, what follows from
    the earlier parts); the verdict is a function of those alone (:func:`_verdict`), so a
    caller grading many answers to one variant passes a ``memo`` (a dict it keeps for that
    variant, with the same ``kind``, ``exp``, ``lang`` and ``policy``) and each outcome is
    worded once.
    """
    n = len(exp.values)
    if len(given) != n:
        return CheckResult(
            Verdict.INCORRECT, 0.0, _count_message(n, len(given), lang), "wrong-count"
        )
    tol = exp.tolerance
    if matched is not None:
        comps = matched.comps
    else:
        comps = tuple(tol.accepts(g, t) for g, t in zip(given, exp.values, strict=True))
    if all(comps):
        ok = tr(lang, de="Richtig.", en="Correct.")
        basis = tuple(_B_CORRECT for _ in comps)
        return CheckResult(Verdict.CORRECT, 1.0, ok, None, comps, (), basis)
    if exp.choices is not None:
        chosen = list(dict.fromkeys(m.code for m in wrong if values_match(given, m.values, tol)))
        if chosen:
            fb = (
                kind.message(chosen[0], lang)
                if len(chosen) == 1
                else _several_mistakes(kind, chosen, lang)
            )
            return CheckResult(
                Verdict.INCORRECT, 0.0, fb, chosen[0], comps, tuple(chosen),
                (_B_MISTAKE,),
            )  # fmt: skip
        fb = tr(lang, de="Diese Antwort trifft nicht zu.", en="That choice is not right.")
        return CheckResult(Verdict.INCORRECT, 0.0, fb, None, comps, (), (_B_WRONG,))
    if matched is not None:
        given_away, null_hits, hits = (
            matched.given_away,
            list(matched.null_hits),
            list(matched.hits),
        )
    else:
        nulls, given_away = kind.null_evidence(params, exp)
        null_hits = [z for z in nulls if values_match(given, z.values, tol)]
        hits = [m for m in wrong if values_match(given, m.values, tol)]
    # a constant that a named mistake gives is named as that mistake, and scores 0
    one = n >= 4 and _one_constant(given, exp)
    constant = one or any(z.code == CONSTANT for z in null_hits)
    if hits:
        null_hits = [z for z in null_hits if z.code != CONSTANT]
    elif not null_hits and one:
        null_hits = [Misconception(CONSTANT, tuple(step_values(given)))]
    rough: tuple[str, int] | None = None
    follow: tuple[bool, ...] | None = None
    void: int | None = None
    if not null_hits and not hits:
        rough = _imprecise(exp, given, comps)
        if rough is None and exp.parts is None:  # every component a part of its own
            follow = tuple(False for _ in comps)
        elif rough is None:
            # after a part that shows nothing (R = 0 0 0), or one that is no slip of the
            # method (a neighbouring variant's value), a right later part is no evidence
            void = _void_part(exp, given, comps)
            follow, unfounded = _followed(kind, params, exp, given, comps, wrong, void=void)
            if unfounded is not None:
                void = unfounded if void is None else min(void, unfounded)
    null_codes = tuple(z.code for z in null_hits)
    if memo is None:
        return _verdict(kind, exp, lang, policy, comps, given_away, null_codes, tuple(hits),
                        constant, rough, follow, void)  # fmt: skip
    key = (comps, given_away, null_codes, tuple(hits), constant, rough, follow, void)
    got = memo.get(key)
    if got is None:
        got = memo[key] = _verdict(kind, exp, lang, policy, *key)
    return got


def _verdict(
    kind: Kind, exp: Expected, lang: str, policy: Policy, comps: tuple[bool, ...],
    given_away: tuple[bool, ...], nulls: tuple[str, ...], hits: tuple[Misconception, ...],
    constant: bool, rough: tuple[str, int] | None, follow: tuple[bool, ...] | None,
    void: int | None,
) -> CheckResult:  # fmt: skip
    """The verdict of :func:`grade_values` on what the values decided: the right components,
    whether a null answer gives each away, the codes of the null answers matched, the
    mistakes matched, whether the answer is one constant, how it is imprecise, what follows
    from the earlier parts (None: not asked) and the first part after which nothing counts."""
    n = len(exp.values)
    tol = exp.tolerance
    candidates = tuple(dict.fromkeys((*nulls, *(m.code for m in hits))))
    if nulls:
        code = nulls[0]
        fb = kind.message(code, lang)
        if hits:
            fb += " " + _also_mistakes(kind, list(dict.fromkeys(m.code for m in hits)), lang)
        basis = tuple(_B_GIVEN_AWAY if c else _B_WRONG for c in comps)
        return CheckResult(Verdict.INCORRECT, 0.0, fb, code, comps, candidates, basis)
    part = exp.part_of()
    if hits:
        changed = {
            part[i]
            for m in hits
            for i in range(n)
            if not tol.accepts_number(m.values[i], exp.values[i])
        }
        basis = tuple(
            _B_MISTAKE
            if part[i] in changed
            else (_B_GIVEN_AWAY if given_away[i] else _B_CORRECT)
            if comps[i]
            else _B_WRONG
            for i in range(n)
        )
        score = 0.0 if constant else credit_share(basis, given_away)
        codes = list(dict.fromkeys(m.code for m in hits))  # one mistake may give it twice
        if len(codes) == 1:
            fb = kind.message(codes[0], lang)
        else:
            fb = _several_mistakes(kind, codes, lang)
        verdict = Verdict.PARTIAL if score > 0 else Verdict.INCORRECT
        return CheckResult(verdict, score, fb, hits[0].code, comps, candidates, basis)
    if rough is not None:
        basis = tuple(_B_CORRECT if c else _B_WRONG for c in comps)
        fb = _imprecise_feedback(rough, tol, lang)
        credit = float(policy.imprecise_credit)
        return CheckResult(Verdict.IMPRECISE, credit, fb, IMPRECISE, comps, (IMPRECISE,), basis)
    assert follow is not None
    part = exp.part_of()
    basis = tuple(
        (_B_GIVEN_AWAY if given_away[i] or (void is not None and part[i] > void) else _B_CORRECT)
        if comps[i]
        else _B_FOLLOW_THROUGH
        if follow[i]
        else _B_WRONG
        for i in range(n)
    )
    score = credit_share(basis, given_away)
    bad = [lbl for lbl, b in zip(exp.labels, basis, strict=True) if b == _B_WRONG]
    fb = _not_right(n, bad, tol, lang, _whole_labels(exp))
    ft = [lbl for lbl, b in zip(exp.labels, basis, strict=True) if b == _B_FOLLOW_THROUGH]
    if ft:
        fb += " " + tr(
            lang,
            de="Als Folgefehler berücksichtigt (mit Ihren eigenen Zwischenergebnissen richtig "
            f"weitergerechnet) und angerechnet: {_de_list(ft)}.",
            en=f"Computed correctly from your own earlier values, and credited: {', '.join(ft)}.",
        )
    away = [lbl for lbl, b in zip(exp.labels, basis, strict=True) if b == _B_GIVEN_AWAY]
    if away and score < 1:
        fb += " " + tr(
            lang,
            de=f"Für {_de_list(away)} gibt es keine Punkte: Diese Werte träfe auch eine Antwort "
            "ohne Rechnung (etwa lauter Nullen).",
            en=f"No credit where a null answer is right too: {', '.join(away)}.",
        )
    verdict = Verdict.PARTIAL if score > 0 else Verdict.INCORRECT
    return CheckResult(verdict, score, fb, None, comps, (), basis)


def step_values(given: Sequence[Scalar]) -> tuple[Fraction, ...]:
    """A step's parsed values as exact rationals, to carry into the next steps."""
    return tuple(g.exact if g.exact is not None else Fraction(g.value) for g in given)


#: The constants a guesser writes everywhere (0 is :data:`ALL_ZERO`).
GUESSED_CONSTANTS = (Fraction(1), Fraction(2), Fraction(-1), Fraction(1, 2))


def constant_answers(
    exp: Expected, nulls: Sequence[Misconception] = ()
) -> tuple[Misconception, ...]:
    """One constant written for every component (1, 2, −1, ½), of an answer of several
    values: null answers that are matched whole (score 0, code ``constant``), never the key.
    They do not make a right component "given away" (a constant often hits an index or a
    level): only the answer that is the constant everywhere shows nothing."""
    n = len(exp.values)
    if exp.choices is not None or n < 2:
        return ()
    tol = exp.tolerance
    out = []
    for c in GUESSED_CONSTANTS:
        vals = (c,) * n
        if same_values(exp.values, vals, tol) or any(
            same_values(z.values, vals, tol) for z in nulls
        ):
            continue
        out.append(Misconception(CONSTANT, vals))
    return tuple(out)


def _integer(exp: Expected) -> bool:
    """Whether the answer is whole numbers (counts, indices, mip levels): asked exactly,
    flagged, or whole in every component by the answer's spec (:meth:`Expected.is_whole`)."""
    if exp.integer or (exp.tolerance.kind == "absolute" and exp.tolerance.value == 0):
        return True
    return bool(exp.values) and all(exp.is_whole(i) for i in range(len(exp.values)))


def _one_constant(given: Sequence[Scalar], exp: Expected) -> bool:
    """An answer of at least four values, all one number, where the key is not one number
    (a mip-map filled with one value, its mean say): a null answer whatever the number."""
    if len(given) < 4 or exp.choices is not None:
        return False
    first = given[0].value
    if any(g.value != first for g in given):
        return False
    return not all(exp.tolerance.accepts_number(v, exp.values[0]) for v in exp.values)


def _constant_part(values: Sequence[Number], key: Sequence[Number], tol: Tolerance) -> bool:
    """A part of four or more values (a matrix, a mip-map level) written as one constant
    where the key's part is not one: nothing follows from it. (Three equal values can be an
    honest grey colour.)"""
    if len(values) < 4 or any(v != values[0] for v in values):
        return False
    return not same_values(key, [key[0]] * len(key), tol)


def degenerate(
    values: Sequence[Number], key: Sequence[Number], tol: Tolerance, *, integer: bool = False
) -> bool:
    """True when ``values`` is a degenerate value that the key is not: all zeros (a zero
    vector, a zero cosine), the single value 1 (a cosine of 1, a factor that changes
    nothing; not for ``integer`` answers, counts and indices, where 1 is a value like any
    other) or an identity matrix (4, 9, 16 values). Such a value shows no use of the
    method; what follows from it earns no follow-through."""
    return any(
        same_values(values, z, tol) and not same_values(key, z, tol)
        for z in _degenerate_shapes(len(values), integer)
    )


@functools.lru_cache(maxsize=64)
def _degenerate_shapes(n: int, integer: bool) -> tuple[tuple[Fraction, ...], ...]:
    """The degenerate values of ``n`` components :func:`degenerate` knows: all zeros, the
    single value 1 (not for ``integer`` answers), an identity matrix."""
    shapes: list[tuple[Fraction, ...]] = [(Fraction(0),) * n]
    if n == 1 and not integer:
        shapes.append((Fraction(1),))
    k = math.isqrt(n)
    if k >= 2 and k * k == n:
        shapes.append(tuple(Fraction(int(i // k == i % k)) for i in range(n)))
    return tuple(shapes)


def grade_step(
    kind: Kind,
    st: TutorStep,
    given: Sequence[Scalar],
    lang: str,
    earlier: Given,
    weak: frozenset[str] = frozenset(),
) -> CheckResult:
    """Grade one step: right against the key; right from the student's own earlier values
    (follow-through, full credit for the step, said so) unless one of them is no evidence
    (``weak``, :meth:`Kind.unsupported_steps`: then the step is measured against the key);
    a degenerate value or a null answer of the step (0); a named mistake (0, its message);
    else the share of the right components."""
    exp = st.expected
    n = len(exp.values)
    if len(given) != n:
        return CheckResult(
            Verdict.INCORRECT, 0.0, _count_message(n, len(given), lang), "wrong-count"
        )
    tol = exp.tolerance
    on_key = tuple(tol.accepts(g, t) for g, t in zip(given, st.key, strict=True))
    mine = step_values(given)
    null = step_null_parts(st, mine)
    if all(on_key):
        if all(null):  # the key is what a null answer gives: it shows nothing
            basis = tuple(_B_GIVEN_AWAY for _ in on_key)
            return CheckResult(
                Verdict.CORRECT, 0.0, _given_away_step(lang), None, on_key, (), basis
            )
        basis = tuple(_B_CORRECT for _ in on_key)
        ok = tr(lang, de="Richtig.", en="Correct.")
        return CheckResult(Verdict.CORRECT, 1.0, ok, None, on_key, (), basis)
    if any(a in weak for a in st.after):
        comps = on_key  # built on a value that shows nothing: no follow-through
    else:
        comps = tuple(tol.accepts(g, t) for g, t in zip(given, exp.values, strict=True))
    named = any(values_match(given, m.values, tol) for m in st.mistakes)
    if (
        exp.choices is None
        and not named
        and (
            degenerate(mine, st.key, tol, integer=_integer(exp))
            or any(same_values(mine, z, tol) for z in st.nulls)
        )
    ):
        basis = tuple(Basis.WRONG.value for _ in comps)
        code = ALL_ZERO if all(g.value == 0 for g in given) else COPIED_INPUT
        if code == COPIED_INPUT and not any(same_values(mine, z, tol) for z in st.nulls):
            code = DEGENERATE
        return CheckResult(
            Verdict.INCORRECT, 0.0, kind.message(code, lang), code, comps, (code,), basis
        )
    if all(comps):
        used = [a for a in st.after if a in earlier]
        basis = tuple(_B_CORRECT if k else _B_FOLLOW_THROUGH for k in on_key)
        fb = tr(
            lang,
            de="Als Folgefehler berücksichtigt: Mit Ihren eigenen Zwischenergebnissen"
            + (f" ({', '.join(used)})" if used else "")
            + " richtig weitergerechnet; der Schritt zählt. Mit den richtigen Werten ergäbe "
            "sich ein anderer Wert.",
            en="Follow-through: computed correctly from your own earlier values"
            + (f" ({', '.join(used)})" if used else "")
            + "; the step counts. With the right values it would come out differently.",
        )
        return CheckResult(Verdict.CORRECT, 1.0, fb, None, comps, (), basis)
    hits = [m for m in st.mistakes if values_match(given, m.values, tol)]
    if hits:
        codes = tuple(dict.fromkeys(m.code for m in hits))
        fb = (
            kind.message(codes[0], lang)
            if len(codes) == 1
            else _several_mistakes(kind, list(codes), lang)
        )
        basis = tuple(_B_MISTAKE for _ in comps)
        return CheckResult(Verdict.INCORRECT, 0.0, fb, codes[0], comps, codes, basis)
    # a right component that a null answer (zeros, a copied input) gets right too counts
    # neither way, as in a whole answer (credit_share)
    away = tuple(c and z for c, z in zip(comps, null, strict=True))
    basis = tuple(
        _B_GIVEN_AWAY if a else _B_CORRECT if c else _B_WRONG
        for a, c in zip(away, comps, strict=True)
    )
    score = credit_share(basis, away)
    bad = [lbl for lbl, c in zip(exp.labels, comps, strict=True) if not c]
    fb = _not_right(n, bad, tol, lang, _whole_labels(exp))
    verdict = Verdict.PARTIAL if score > 0 else Verdict.INCORRECT
    return CheckResult(verdict, score, fb, None, comps, (), basis)


def step_null_parts(st: TutorStep, values: Sequence[Number]) -> tuple[bool, ...]:
    """Per component of a step's answer ``values``, whether a null answer gives that value
    there too: zero (the answer all zeros), or the value of one of the step's
    :attr:`TutorStep.nulls` (a copied input). Where the key is a degenerate value as a whole
    (a cosine of 1, an identity), every component. Such a component, right, shows nothing:
    it counts neither way (as a given-away component of a whole answer)."""
    exp = st.expected
    tol = exp.tolerance
    n = len(values)
    if exp.choices is not None or n != len(st.key):
        return tuple(False for _ in values)
    if degenerate(values, [Fraction(7, 3)] * n, tol, integer=_integer(exp)):
        return tuple(True for _ in values)  # all zeros, a 1, an identity
    out = []
    for i, v in enumerate(values):
        out.append(
            tol.accepts_number(v, 0)
            or any(len(z) == n and tol.accepts_number(v, z[i]) for z in st.nulls)
        )
    return tuple(out)


def _given_away_step(lang: str) -> str:
    return tr(
        lang,
        de="Richtig, aber diesen Wert träfe auch eine Antwort ohne Rechnung (lauter Nullen, "
        "ein abgeschriebener Wert): Der Schritt zählt weder für noch gegen Sie.",
        en="Right, but an answer without any working (all zeros, a copied value) gives it "
        "too: the step counts neither way.",
    )


def _not_right(
    n: int, bad: Sequence[str], tol: Tolerance, lang: str, whole: Sequence[str] = ()
) -> str:
    """The feedback on wrong values: the one value, or the components by their labels.
    ``whole``: the labels among ``bad`` that are whole numbers by the answer's spec
    (:meth:`Expected.is_whole`), whose precision is never said in decimal places."""
    if tol.kind is ToleranceKind.ABSOLUTE and tol.value == 0:
        whole = ()  # "exakt" fits whole numbers too
    return _not_right_text(n, tuple(bad), tol, lang, tuple(w for w in whole if w in bad))


def _whole_labels(exp: Expected) -> tuple[str, ...]:
    """The labels of the components that are whole numbers by the answer's spec."""
    return tuple(lbl for i, lbl in enumerate(exp.labels) if exp.is_whole(i))


@functools.lru_cache(maxsize=1024)
def _not_right_text(
    n: int, bad: tuple[str, ...], tol: Tolerance, lang: str, whole: tuple[str, ...] = ()
) -> str:
    rest = [b for b in bad if b not in whole]
    if n == 1:
        if whole:
            return tr(
                lang,
                de="Der Wert ist falsch (gefragt ist eine ganze Zahl).",
                en="The value is not right (a whole number is asked).",
            )
        return tr(
            lang,
            de=f"Der Wert ist falsch (Genauigkeit: {tol.describe('de')}).",
            en=f"The value is not right ({tol.describe('en')} required).",
        )
    if whole:
        one = len(whole) == 1
        de_w = f"{_de_list(list(whole))} als ganze {'Zahl' if one else 'Zahlen'}"
        en_w = f"{', '.join(whole)} as {'a whole number' if one else 'whole numbers'}"
        if rest:
            de_how = f"Genauigkeit: {tol.describe('de')}; {de_w}"
            en_how = f"{tol.describe('en')} required; {en_w}"
        else:
            de_how = "gefragt ist eine ganze Zahl" if one else "gefragt sind ganze Zahlen"
            en_how = "a whole number is asked" if one else "whole numbers are asked"
    else:
        de_how, en_how = f"Genauigkeit: {tol.describe('de')}", f"{tol.describe('en')} required"
    return tr(
        lang,
        de=f"Falsch {'ist' if len(bad) == 1 else 'sind'} {_de_list(bad)} ({de_how}).",
        en=f"Not right: {', '.join(bad)} ({en_how}).",
    )


#: English words in component labels and their German forms (labels are built once, in English
#: where a word is needed: ``colour R``; German feedback names them in German).
_DE_LABEL_WORDS = (("colour ", "Farbe "),)
#: A coordinate in a label, ``GL_REPEAT s=1.1``: German writes ``GL_REPEAT, s = 1,1``.
_LABEL_COORD = re.compile(r" ([stuv])=(-?\d+(?:\.\d+)?)")


def label_text(label: str, lang: str) -> str:
    """A component label as a reader of ``lang`` reads it: German words and decimal commas."""
    if lang != "de":
        return label
    for en, de in _DE_LABEL_WORDS:
        label = label.replace(en, de)
    return _LABEL_COORD.sub(lambda m: f", {m[1]} = {m[2].replace('.', ',')}", label)


def _de_list(items: Sequence[str]) -> str:
    """A German enumeration of labels: "R", "R und G", "R, G und B" (separated by "; " where
    a label has a comma of its own: "GL_REPEAT, s = 1,1; GL_REPEAT, s = 2,5")."""
    items = [label_text(x, "de") for x in items]
    if len(items) <= 1:
        return "".join(items)
    sep = "; " if any("," in x for x in items) else ", "
    return f"{sep.join(items[:-1])} und {items[-1]}"


def _count_message(n: int, got: int, lang: str) -> str:
    if n == 1:
        return tr(
            lang,
            de=f"Erwartet wird ein Wert, Ihre Antwort enthält {got}.",
            en=f"One value is expected, the answer has {got}.",
        )
    return tr(
        lang,
        de=f"Erwartet werden {n} Werte, Ihre Antwort enthält {got}.",
        en=f"{n} values are expected, the answer has {got}.",
    )


def credit_share(basis: Sequence[str], given_away: Sequence[bool]) -> float:
    """Credited components over the components that count: a component that a null answer
    gets right too counts only when the student got it wrong (no credit, no penalty when
    right); every other component counts."""
    good = (_B_CORRECT, _B_FOLLOW_THROUGH)
    counted = sum(1 for b in basis if b != _B_GIVEN_AWAY)
    if counted == 0:
        return 0.0
    return sum(1 for b in basis if b in good) / counted


def _several_mistakes(kind: Kind, codes: Sequence[str], lang: str) -> str:
    head = tr(
        lang,
        # each of several different mistakes gives it (not: several together; german-review 2.1)
        de="Diese Antwort kann durch verschiedene Fehler entstehen; welcher vorliegt, lässt sich "
        "an ihr nicht erkennen:",
        en="This answer is what several mistakes give; which one was made cannot be told from it:",
    )
    return head + " " + " ".join(f"({k + 1}) {kind.message(c, lang)}" for k, c in enumerate(codes))


def _also_mistakes(kind: Kind, codes: Sequence[str], lang: str) -> str:
    head = tr(lang, de="Sie kann auch entstehen durch:", en="It is also what this gives:")
    return head + " " + " ".join(f"({k + 1}) {kind.message(c, lang)}" for k, c in enumerate(codes))


def _places_written(x: Fraction) -> int | None:
    """How many decimal places ``x`` was written with (None: not a terminating decimal)."""
    d = x.denominator
    twos = fives = 0
    while d % 2 == 0:
        d //= 2
        twos += 1
    while d % 5 == 0:
        d //= 5
        fives += 1
    return max(twos, fives) if d == 1 else None


def _imprecise(
    exp: Expected, given: Sequence[Scalar], comps: Sequence[bool]
) -> tuple[str, int] | None:
    """("short", places) when every wrong component is the key to fewer places than asked,
    ("truncated", places) when they are the key cut off instead of rounded; else None."""
    tol = exp.tolerance
    asked = tol.canonical_places() if tol.kind == "places" else None
    if asked is None:
        return None
    how: set[str] = set()
    fewest = asked
    for g, t, ok in zip(given, exp.values, comps, strict=True):
        if ok:
            continue
        if g.exact is None:
            return None
        # the places as typed (0.500: 3); an expression's value where nothing was typed
        p = g.places if g.places is not None else _places_written(g.exact)
        if p is None:
            return None
        # farther from the key than one unit of those places (by floats, far beyond their
        # rounding): neither short nor truncated, and no exact arithmetic is needed
        try:
            kf = float(t)
        except OverflowError:  # beyond the floats: the exact test below decides
            kf = math.nan
        if abs(g.value - kf) > 1.5 * 10.0**-p + 1e-12 * (abs(g.value) + abs(kf)):
            return None
        key = Fraction(t)
        unit = Fraction(1, 10**p)
        if p < asked and abs(g.exact - key) <= unit / 2:
            how.add("short")
            fewest = min(fewest, p)
        elif p >= asked and 0 < abs(g.exact - key) < unit and abs(g.exact) <= abs(key):
            how.add("truncated")
        else:
            return None
    if not how:
        return None
    return ("truncated", asked) if how == {"truncated"} else ("short", fewest)


def _imprecise_feedback(rough: tuple[str, int], tol: Tolerance, lang: str) -> str:
    how, _ = rough
    if how == "short":
        return tr(
            lang,
            de=f"Die Werte stimmen, sind aber zu ungenau angegeben (Genauigkeit: "
            f"{tol.describe('de')}).",
            en=f"The values are right but given too coarsely: {tol.describe('en')} required.",
        )
    return tr(
        lang,
        de="Die Werte wurden abgeschnitten statt gerundet. Verlangt ist eine Rundung zur "
        f"nächsten Stelle (Genauigkeit: {tol.describe('de')}).",
        en=f"The values are cut off instead of rounded: {tol.describe('en')} required, "
        "rounded to the nearest.",
    )


def _void_part(exp: Expected, given: Sequence[Scalar], comps: Sequence[bool]) -> int | None:
    """The first part of an answer in parts (:attr:`Expected.parts`) that is wrong and shows
    nothing, a part of several values: all zeros or an identity (:func:`degenerate`), or one
    constant where the key's part is not. What comes after it builds on nothing: no
    follow-through, and a right value there is no evidence (it does not count). None when
    there is no such part."""
    if exp.parts is None or exp.choices is not None or any(g.exact is None for g in given):
        return None
    tol = exp.tolerance
    exact = [g.exact for g in given if g.exact is not None]
    for k, idx in enumerate(exp.parts):
        if len(idx) < 2 or all(comps[i] for i in idx):
            continue  # a single value (a level 0, a face) can be an honest answer
        mine = [exact[i] for i in idx]
        key = [exp.values[i] for i in idx]
        if degenerate(mine, key, tol, integer=True) or _constant_part(mine, key, tol):
            return k
    return None


#: How far (relative to the key) an earlier value may be off and still be a slip in the
#: method, from which later parts earn follow-through.
SLIP = Fraction(1, 10)
_SLIP_FLOAT = float(SLIP)


def a_slip(
    own: Sequence[Number], key: Sequence[Number], tol: Tolerance,
    mistakes: Sequence[Sequence[Number]] = (),
) -> bool:  # fmt: skip
    """True when a wrong earlier value is evidence of the method, so that what follows from
    it can earn follow-through: a named mistake's value there, at least half of its
    components right (one slip in a level of a mip-map), or every component near the key's:
    within :data:`SLIP` of it (an arithmetic or rounding slip), or one off a whole number
    (a level or an index off by one). Another variant's value (a neighbouring seed's key
    copied) is none of these."""
    # three tests joined by "or": the cheap ones first, the named mistakes last
    right = sum(tol.accepts_number(g, k) for g, k in zip(own, key, strict=True))
    if right and 2 * right >= len(own):
        return True
    if all(_near(g, k) for g, k in zip(own, key, strict=True)):
        return True
    return bool(mistakes) and _a_mistake(own, mistakes, tol)


def _near(g: Number, k: Number) -> bool:
    """One off a whole number, or within :data:`SLIP` of the key ``k``. Floats decide where
    the two sides are apart by far more than their rounding; the exact test decides the rest
    (and values beyond the floats)."""
    if not isinstance(g, Fraction):
        g = Fraction(g)
    if not isinstance(k, Fraction):
        k = Fraction(k)
    if k.denominator == 1 and g.denominator == 1 and abs(g - k) <= 1:
        return True
    try:
        gf, kf = float(g), float(k)
    except OverflowError:
        gf = kf = math.nan
    if gf == gf:  # not beyond the floats
        d = abs(gf - kf) - _SLIP_FLOAT * abs(kf)
        if d > 2.0**-40 * (abs(gf) + abs(kf)) + 2.0**-1000:
            return False
        if d < -(2.0**-40 * (abs(gf) + abs(kf)) + 2.0**-1000):
            return True
    return abs(g - k) <= SLIP * abs(k)


def _a_mistake(own: Sequence[Number], mistakes: Sequence[Sequence[Number]], tol: Tolerance) -> bool:
    """Whether ``own`` is one of the ``mistakes`` (:func:`same_values`). Where the band does
    not depend on the value (decimal places, an absolute tolerance), a float test of the
    first component, far wider than its rounding and the float slack, turns most of them
    away first."""
    band = tol.fixed_band
    if band is None:
        return any(same_values(own, m, tol) for m in mistakes)
    try:
        o = float(own[0])
        for m in mistakes:
            x = float(m[0])
            if abs(o - x) <= band + 2.0**-30 * (abs(o) + abs(x) + band) and same_values(
                own, m, tol
            ):
                return True
    except OverflowError:  # beyond the floats: the exact test alone
        return any(same_values(own, m, tol) for m in mistakes)
    return False


def founds(
    own: Sequence[Number], key: Sequence[Number], ok: Sequence[bool], tol: Tolerance,
    mistakes: Sequence[Sequence[Number]] = (),
) -> bool:  # fmt: skip
    """The evidence rule, one for a whole answer's parts (:func:`_followed`) and for the
    steps (:meth:`Kind.unsupported_steps`): an earlier value ``own`` founds follow-through
    for what comes after it only when every component is right or computed correctly from
    the student's own founded earlier values (``ok``), or the value is a slip of the method
    (:func:`a_slip`: a named mistake's value, at least half of it right, within
    :data:`SLIP` of the key, or one off a whole number)."""
    return all(ok) or a_slip(own, key, tol, mistakes)


def _followed(
    kind: Kind, params: Mapping[str, Any], exp: Expected, given: Sequence[Scalar],
    comps: Sequence[bool], wrong: Sequence[Misconception] = (), *, void: int | None,
) -> tuple[tuple[bool, ...], int | None]:  # fmt: skip
    """Which wrong components follow correctly from the student's own earlier parts. A
    wrong part that does not follow and is no slip of the method (:func:`a_slip`) is no
    evidence: nothing after it follows. Returns the flags and that part's index (None when
    every wrong part is founded). ``void``: the answer's :func:`_void_part`, as the caller
    found it."""
    n = len(exp.values)
    if all(comps) or exp.parts is None or any(g.exact is None for g in given):
        return tuple(False for _ in range(n)), None
    part = exp.part_of()
    first_wrong = min((part[i] for i in range(n) if not comps[i]), default=None)
    if all(comps[i] or part[i] == first_wrong for i in range(n)):
        return tuple(False for _ in range(n)), None  # no wrong part after the first: none follows
    exact = [g.exact for g in given if g.exact is not None]
    tol = exp.tolerance
    assert exp.parts is not None
    if kind.follows(params):
        # The loop below stops first at the first part with a wrong value. Where all of that
        # part lies in the first wrong part, nothing in it can have followed, so whether it
        # is founded does not depend on what follows; unfounded, nothing after it follows,
        # and the kind need not compute it.
        for k, idx in enumerate(exp.parts):
            if all(comps[i] for i in idx):
                continue
            if all(part[i] == first_wrong for i in idx) and not _founded(
                exp, exact, idx, [comps[i] for i in idx], wrong
            ):
                return tuple(False for _ in range(n)), k
            break
    want = kind.follow_through(params, exact)
    if want is None:
        return tuple(False for _ in range(n)), None
    # A wrong part that is degenerate (all zeros, a 1, an identity) is no evidence: nothing
    # after it earns follow-through (lod's ρ = 1, so λ = 0, so level 0): ``void``.
    out = []
    for i in range(n):
        w = want[i]
        out.append(
            not comps[i]
            and w is not None
            and part[i] != first_wrong
            and (void is None or part[i] < void)
            and tol.accepts(given[i], w)
        )
    for k, idx in enumerate(exp.parts):
        if all(comps[i] or out[i] for i in idx):
            continue  # right, or followed from what came before
        if not _founded(exp, exact, idx, [comps[i] or out[i] for i in idx], wrong):
            # an unfounded part: nothing after it follows
            return tuple(o and part[i] <= k for i, o in enumerate(out)), k
    return tuple(out), None


def _founded(
    exp: Expected, exact: Sequence[Fraction], idx: Sequence[int], ok: Sequence[bool],
    wrong: Sequence[Misconception],
) -> bool:  # fmt: skip
    """:func:`founds` for the part ``idx`` of an answer (``exact``: its values; ``ok``: which
    of the part's values are right or followed), the named mistakes' values there included."""
    n = len(exp.values)
    return founds(
        [exact[i] for i in idx], [exp.values[i] for i in idx], ok, exp.tolerance,
        [[m.values[i] for i in idx] for m in wrong if len(m.values) == n],
    )  # fmt: skip


def distinct_misconceptions(
    exp: Expected, wrong: Sequence[Misconception], nulls: Sequence[Misconception] = ()
) -> bool:
    """True when no misconception's answer is accepted as correct, no two coincide, and none
    coincides with a null answer (:meth:`Kind.null_answers`).

    Generators reject variants for which this is False: such a variant teaches nothing
    about the mistake (its answer would pass, or could not be told from another mistake).
    """
    tol = exp.tolerance
    seen: list[tuple[Number, ...]] = [z.values for z in nulls]
    for mis in wrong:
        if same_values(mis.values, exp.values, tol) or any(
            same_values(mis.values, o, tol) for o in seen
        ):
            return False
        seen.append(mis.values)
    return True


def keep_distinct(exp: Expected, wrong: Sequence[Misconception]) -> list[Misconception]:
    """The misconceptions, in order, without those whose answer the key's tolerance accepts
    as correct (such a mistake cannot be seen in an answer). Mistakes that give the same
    answer are all kept: grading names every one of them as a candidate."""
    return [m for m in wrong if not same_values(m.values, exp.values, exp.tolerance)]


def add_distinct(
    exp: Expected, named: Sequence[Misconception], more: Sequence[Misconception]
) -> list[Misconception]:
    """``named`` (the mistakes a generator keeps apart from each other and from the null
    answers, :meth:`Kind.kept_apart`) followed by the finer-grained mistakes of ``more`` that
    an answer can show: not one that reads as the key (within twice its tolerance band, so
    that written to the asked places it is not taken for the key), nor one that gives the
    same answer as an earlier mistake of the same code. They may give another mistake's or a
    null answer's answer: grading then names every one of them as a candidate and says that
    several different mistakes give it (:func:`grade_values`). Generators keep judging their
    variants by ``named`` alone, so the variants they draw stay the same."""
    tol = exp.tolerance

    def same(a: Sequence[Number], b: Sequence[Number]) -> bool:
        return len(a) == len(b) and all(
            tol.accepts_number(x, y) or abs(Fraction(x) - Fraction(y)) <= 2 * tol.band(Fraction(y))
            for x, y in zip(a, b, strict=True)
        )

    out = list(named)
    for m in more:
        if same(m.values, exp.values):
            continue
        if any(o.code == m.code and same(m.values, o.values) for o in out):
            continue
        out.append(m)
    return out


#: When a generator takes two answer vectors for one (each kind's margin around the key's
#: tolerance, wider than it so that a mistake written to the asked places stays apart).
Coincide = Callable[[Sequence[Number], Sequence[Number], Tolerance], bool]


def all_apart(exp: Expected, answers: Iterable[Sequence[Number]], coincide: Coincide) -> bool:
    """For generators: the key and the ``answers`` pairwise apart (no answer ``coincide``s
    with the key or with an answer before it)."""
    seen: list[Sequence[Number]] = [exp.values]
    for a in answers:
        if any(coincide(a, o, exp.tolerance) for o in seen):
            return False
        seen.append(a)
    return True
