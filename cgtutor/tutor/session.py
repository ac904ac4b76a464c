"""A practice session: exercises one after another, with attempts, hints that escalate, the
solution as steps, another variant on request, and a log of everything (``practice --json``).

The session talks to a person only through a :class:`Terminal` (``ask`` a line, ``show``
things), so it runs the same in a terminal, on piped standard input and in tests. It imports
no click and no rich: :mod:`cgtutor.cli.practice` draws it.

How a session scores (stated to the student at the start, docs/usage.md):

- An exercise allows ``attempts`` answers (default 3). Attempt k earns the answer's score
  times ``1 − penalty·(k − 1)`` (default penalty 0.25: 1, 0.75, 0.5); the exercise keeps its
  best attempt. An unreadable answer is not an attempt. In multiple choice only the first
  answer earns credit (a sweep through the options scores at chance).
- Each hint level used costs ``hint_cost`` (default 0 in practice), taken off the exercise's
  score (never below 0).
- Asking for the solution before solving it ends the exercise with what was earned so far;
  so does the last hint level, which shows the answer (said at the start).
- Step by step (``--steps``, or ``x`` after a wrong answer) each step allows ``attempts``
  answers with the same penalty, is checked against the student's own earlier values
  (follow-through, but never from a value that shows nothing: all zeros, a 1, a copied
  input), and the exercise's score is the mean of its steps' scores. Steps opened after k
  failed attempts carry their penalty: a step's first answer earns at most what attempt
  k + 1 would. ``solved`` means the key itself was reached.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any, Protocol

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import (
    Basis,
    CheckResult,
    Kind,
    Solution,
    Statement,
    TutorStep,
    Verdict,
    tr,
)
from cgtutor.kinds.base import step_values as _step_values
from cgtutor.records import Record
from cgtutor.sheets.sheet import Exercise, generate

#: The keys of a session, with their German and English words (lower case; matched after
#: stripping). "?" and "hilfe" are the hint too.
KEYS: dict[str, tuple[str, ...]] = {
    "hint": ("h", "hint", "hinweis", "hilfe", "help", "?"),
    "solution": ("s", "solution", "lösung", "loesung", "losung"),
    "steps": ("x", "steps", "schritte", "schritt"),
    "new": ("n", "new", "neu", "another", "variante"),
    "quit": ("q", "quit", "exit", "ende", "beenden"),
    "skip": ("w", "weiter", "next", "skip"),
}


def command_of(text: str) -> str | None:
    """The session key ``text`` is (``"hint"``, ``"quit"``, …), or None for an answer."""
    t = text.strip().lower()
    for cmd, words in KEYS.items():
        if t in words:
            return cmd
    return None


class Settings(Record):
    """How a session scores (see the module docstring)."""

    attempts: int = 3
    penalty: float = 0.25
    hint_cost: float = 0.0
    steps: bool = False

    def __post_init__(self) -> None:
        if self.attempts < 1:
            raise ValueError("attempts must be at least 1")
        if not (0 <= self.penalty <= 1 and 0 <= self.hint_cost <= 1):
            raise ValueError("penalty and hint_cost are between 0 and 1")

    def factor(self, attempt: int) -> float:
        """What attempt ``attempt`` (1-based) can earn at most."""
        return max(0.0, 1.0 - self.penalty * (attempt - 1))


@dataclasses.dataclass
class Attempt:
    answer: str
    verdict: str
    score: float
    earned: float
    code: str | None = None
    basis: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {
            "answer": self.answer,
            "verdict": self.verdict,
            "score": self.score,
            "earned": self.earned,
            "misconception": self.code,
            "basis": list(self.basis),
        }


@dataclasses.dataclass
class StepLog:
    name: str
    title: str
    attempts: list[Attempt] = dataclasses.field(default_factory=list)
    score: float = 0.0
    shown: bool = False

    def to_json(self) -> dict[str, Any]:
        return {
            "step": self.name,
            "title": self.title,
            "attempts": [a.to_json() for a in self.attempts],
            "score": self.score,
            "shown": self.shown,
        }


@dataclasses.dataclass
class ExerciseLog:
    ref: str
    kind: str
    title: str
    attempts: list[Attempt] = dataclasses.field(default_factory=list)
    hints: list[int] = dataclasses.field(default_factory=list)
    steps: list[StepLog] = dataclasses.field(default_factory=list)
    solved: bool = False
    solution_shown: bool = False
    finished: bool = False
    best: float = 0.0

    @property
    def score(self) -> float:
        return self.best

    def to_json(self) -> dict[str, Any]:
        return {
            "exercise": self.ref,
            "kind": self.kind,
            "attempts": [a.to_json() for a in self.attempts],
            "hints": list(self.hints),
            "steps": [s.to_json() for s in self.steps],
            "solved": self.solved,
            "solution_shown": self.solution_shown,
            "finished": self.finished,
            "score": round(self.score, 6),
        }


@dataclasses.dataclass
class SessionLog:
    lang: str
    settings: Settings
    exercises: list[ExerciseLog] = dataclasses.field(default_factory=list)
    ended_by: str = "end"

    @property
    def score(self) -> float:
        return sum(e.score for e in self.exercises)

    @property
    def counted(self) -> list[ExerciseLog]:
        """The exercises that count: every one the student answered or finished."""
        return [e for e in self.exercises if e.attempts or e.steps or e.finished]

    def to_json(self) -> dict[str, Any]:
        s = self.settings
        return {
            "format": "cgtutor-practice-log",
            "version": 1,
            "lang": self.lang,
            "settings": {
                "attempts": s.attempts,
                "penalty": s.penalty,
                "hint_cost": s.hint_cost,
                "steps": s.steps,
            },
            "exercises": [e.to_json() for e in self.exercises],
            "score": round(self.score, 6),
            "out_of": len(self.counted),
            "ended_by": self.ended_by,
        }


class Terminal(Protocol):
    """What a session needs from the person's side."""

    def ask(self, prompt: str) -> str | None:
        """One line typed by the student; None at the end of the input (Ctrl-D, end of a
        pipe). Ctrl-C raises KeyboardInterrupt."""

    def keys(self, lines: Sequence[str]) -> None:
        """The session's keys and rules, once at the start."""

    def exercise(self, index: int, total: int, kind: Kind, ex: Exercise, st: Statement) -> None: ...

    def result(self, res: CheckResult, note: str = "") -> None: ...

    def solution(self, sol: Solution) -> None: ...

    def hint(self, level: int, levels: int, lines: Sequence[str]) -> None: ...

    def say(self, line: str) -> None: ...

    def summary(self, log: SessionLog) -> None: ...


class _QuitError(Exception):
    def __init__(self, how: str) -> None:
        self.how = how


#: One exercise of a session: a generated variant (kind, seed), or an exercise of a sheet.
PlanItem = tuple[str, int] | Exercise


def settings_of(sheet: Any, **given: Any) -> Settings:
    """The practice settings of ``sheet`` (its top-level ``practice`` table: ``attempts``,
    ``penalty``, ``hint_cost``), with the ``given`` ones (not None) taking precedence."""
    from cgtutor.errors import SheetError

    raw = sheet.meta.get("practice", {}) if sheet is not None else {}
    if not isinstance(raw, dict):
        raise SheetError("must be a table, e.g. practice = { attempts = 3 }", file=sheet.path,
                         field="practice", message_de="muss eine Tabelle sein, z. B. "
                         "practice = { attempts = 3 }")  # fmt: skip
    values: dict[str, Any] = {}
    for key, v in raw.items():
        if key == "attempts" and isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 20:
            values[key] = v
        elif key in ("penalty", "hint_cost") and isinstance(v, int | float) \
                and not isinstance(v, bool) and 0 <= v <= 1:  # fmt: skip
            values[key] = float(v)
        else:
            raise SheetError(
                "expected attempts (a whole number from 1 to 20), penalty and hint_cost "
                f"(numbers from 0 to 1); got {key} = {v!r}",
                message_de="erwartet werden attempts (eine ganze Zahl von 1 bis 20), penalty "
                f"und hint_cost (Zahlen von 0 bis 1), nicht {key} = {v!r}",
                file=sheet.path,
                field=f"practice.{key}",
            )
    values.update({k: v for k, v in given.items() if v is not None})
    return Settings(**values)


class Session:
    """One practice session over ``plan``: generated variants (kind, seed) or exercises of a
    sheet, in order."""

    def __init__(
        self,
        term: Terminal,
        plan: Sequence[PlanItem],
        *,
        lang: str = "de",
        settings: Settings | None = None,
        extra_seed: Callable[[str, int], int] | None = None,
    ) -> None:
        self.term = term
        self.plan = list(plan)
        self.lang = lang
        self.settings = settings or Settings()
        self.log = SessionLog(lang=lang, settings=self.settings)
        first = next((p[1] for p in self.plan if isinstance(p, tuple)), 0)
        self._extra = extra_seed or (lambda kind, k: first + len(plan) + k)
        self._extras = 0

    # -- the texts ---------------------------------------------------------------------
    def t(self, de: str, en: str) -> str:
        return tr(self.lang, de=de, en=en)

    def key_lines(self) -> list[str]:
        s = self.settings
        pen = _percent(s.penalty, self.lang)
        lines = [
            self.t(
                "Tasten: h Hinweis · s Lösung · x Schritte · n andere Variante · q Ende",
                "Keys: h hint · s solution · x step by step · n another variant · q quit",
            ),
            self.t(
                "Auch als Wort möglich: hilfe, lösung, schritte, neu, ende.",
                "Also as words: hint, solution, steps, new, quit.",
            ),
            self.t(
                f"{s.attempts} Versuche je Aufgabe, ab dem zweiten je {pen} Abzug; "
                + (
                    f"je Hinweis {_percent(s.hint_cost, 'de')} Abzug."
                    if s.hint_cost
                    else "Hinweise kosten nichts."
                ),
                f"{s.attempts} attempts per exercise, {pen} off for each further one; "
                + (
                    f"{_percent(s.hint_cost, 'en')} off per hint."
                    if s.hint_cost
                    else "hints are free."
                ),
            ),
            self.t(
                "Bei Auswahlaufgaben zählt nur die erste Antwort; weitere Versuche sind Übung.",
                "In multiple choice only the first answer counts; further attempts are practice.",
            ),
            self.t(
                "Der letzte Hinweis zeigt das Ergebnis: er zählt wie 's' (Lösung), die Aufgabe "
                "endet dann mit dem bis dahin Erreichten.",
                "The last hint shows the answer: it counts as 's' (solution), and the exercise "
                "ends with what was earned until then.",
            ),
        ]
        return lines

    def ask(self, prompt: str) -> str:
        try:
            line = self.term.ask(prompt)
        except KeyboardInterrupt:
            raise _QuitError("interrupt") from None
        if line is None:
            raise _QuitError("end-of-input")
        return line

    # -- the session -------------------------------------------------------------------
    def run(self) -> SessionLog:
        self.term.keys(self.key_lines())
        queue = list(self.plan)
        i = 0
        try:
            while i < len(queue):
                item = queue[i]
                kind = item.kind if isinstance(item, Exercise) else item[0]
                again = self._exercise(item, i + 1, len(queue))
                if again:
                    self._extras += 1
                    queue.insert(i + 1, (kind, self._extra(kind, self._extras)))
                i += 1
        except _QuitError as q:
            self.log.ended_by = q.how
        self.term.summary(self.log)
        return self.log

    def _exercise(self, item: PlanItem, index: int, total: int) -> bool:
        """Practise one exercise; True when the student asks for another variant."""
        if isinstance(item, Exercise):
            ex = item
        else:
            ex = generate(item[0], item[1], lang=self.lang)
        kind_name = ex.kind
        kind = get_kind(kind_name)
        st = kind.statement(ex.params, self.lang)
        log = ExerciseLog(ref=ex.id, kind=kind_name, title=kind.title(self.lang))
        self.log.exercises.append(log)
        self.term.exercise(index, total, kind, ex, st)
        ladder: list[list[str]] | None = None
        if self.settings.steps:
            self._steps(kind, ex, log)
            return self._after(log, kind, ex)
        while True:
            n = len(log.attempts)
            if n >= self.settings.attempts and not log.solved:
                return self._out_of_attempts(kind, ex, log)
            prompt = self.t(
                f"Antwort (Versuch {n + 1}/{self.settings.attempts})",
                f"Answer (attempt {n + 1}/{self.settings.attempts})",
            )
            text = self.ask(prompt)
            cmd = command_of(text)
            if cmd == "quit":
                raise _QuitError("quit")
            if cmd == "hint":
                if ladder is None:
                    ladder = kind.hint_ladder(ex.params, self.lang)
                self._hint(ladder, log)
                if log.solution_shown:
                    return self._after(log, kind, ex)
                continue
            if cmd == "solution":
                self._show_solution(kind, ex, log)
                return self._after(log, kind, ex)
            if cmd == "steps":
                self._steps(kind, ex, log)
                return self._after(log, kind, ex)
            if cmd == "new":
                log.finished = bool(log.attempts)
                return True
            if cmd == "skip":
                log.finished = True
                return False
            if not text.strip():
                continue
            res = kind.check(ex.params, text, self.lang)
            if res.verdict is Verdict.UNPARSEABLE:
                self.term.result(
                    res,
                    self.t("Das zählt nicht als Versuch.", "That does not count as an attempt."),
                )
                continue
            choice = kind.expected(ex.params).choices is not None
            # multiple choice: only the first answer earns credit, so that trying the
            # options one by one scores at chance, no more
            earned = self._earned(res.score, n + 1, log) if not (choice and n) else 0.0
            log.attempts.append(
                Attempt(text, str(res.verdict), res.score, earned, res.code, res.basis)
            )
            log.best = max(log.best, earned)
            if res.correct:
                log.solved = True
                log.finished = True
                self.term.result(res, self._earned_note(earned))
                return self._after(log, kind, ex)
            left = self.settings.attempts - len(log.attempts)
            if left > 0:
                note = self.t(
                    f"Noch {left} {'Versuch' if left == 1 else 'Versuche'}: 'h' Hinweis, "
                    "'x' Schritt für Schritt, 's' Lösung.",
                    f"{left} {'attempt' if left == 1 else 'attempts'} left: 'h' hint, "
                    "'x' step by step, 's' solution.",
                )
            else:
                note = ""
            self.term.result(res, note)

    def _earned(self, score: float, attempt: int, log: ExerciseLog) -> float:
        cost = self.settings.hint_cost * len(log.hints)
        return max(0.0, score * self.settings.factor(attempt) - cost)

    def _earned_note(self, earned: float) -> str:
        return self.t(
            f"Angerechnet: {score_text(earned, 'de')}.", f"Credited: {score_text(earned, 'en')}."
        )

    def _hint(self, ladder: list[list[str]], log: ExerciseLog) -> None:
        level = len(log.hints)
        if level >= len(ladder):
            self.term.say(
                self.t(
                    "Es gibt keine weiteren Hinweise: 's' zeigt die Lösung.",
                    "There are no more hints: 's' shows the solution.",
                )
            )
            return
        log.hints.append(level + 1)
        self.term.hint(level + 1, len(ladder), ladder[level])
        if level + 1 == len(ladder) and not log.solved:
            # the last level shows the answer: it counts as seeing the solution
            log.solution_shown = True
            log.finished = True
            self.term.say(
                self.t(
                    "Das war der letzte Hinweis: er zeigt das Ergebnis und zählt wie die Lösung; "
                    "die Aufgabe endet mit dem bis hierher Erreichten.",
                    "That was the last hint: it shows the answer and counts as the solution; "
                    "the exercise ends with what was earned so far.",
                )
            )

    def _show_solution(self, kind: Kind, ex: Exercise, log: ExerciseLog) -> None:
        log.solution_shown = True
        log.finished = True
        self.term.solution(kind.explain(ex.params, self.lang))

    def _out_of_attempts(self, kind: Kind, ex: Exercise, log: ExerciseLog) -> bool:
        self.term.say(
            self.t(
                "Keine Versuche mehr. 's' zeigt die Lösung, 'x' geht die Schritte durch, "
                "Enter → weiter.",
                "No attempts left. 's' shows the solution, 'x' goes through the steps, "
                "Enter → next.",
            )
        )
        log.finished = True
        while True:
            cmd = command_of(self.ask(""))
            if cmd == "quit":
                raise _QuitError("quit")
            if cmd == "solution":
                self._show_solution(kind, ex, log)
                return self._pause()
            if cmd == "steps":
                self._steps(kind, ex, log, counted=False)
                return self._after(log, kind, ex)
            if cmd == "new":
                return True
            return False

    def _after(self, log: ExerciseLog, kind: Kind, ex: Exercise) -> bool:
        """After an exercise: Enter → next, n → another variant of this kind, q → end."""
        if log.solved:
            msg = self.t(
                "Enter → weiter, 'n' → noch eine Variante dieser Art, 'q' → Ende.",
                "Enter → next, 'n' → another variant of this kind, 'q' → quit.",
            )
        else:
            msg = self.t(
                "Enter → weiter, 'n' → eine andere Variante, 'q' → Ende.",
                "Enter → next, 'n' → another variant, 'q' → quit.",
            )
        self.term.say(msg)
        cmd = command_of(self.ask(""))
        if cmd == "quit":
            raise _QuitError("quit")
        if cmd == "solution" and not log.solution_shown:
            self._show_solution(kind, ex, log)
            return self._pause()
        return cmd == "new"

    def _pause(self) -> bool:
        cmd = command_of(
            self.ask(
                self.t(
                    "Enter → weiter, 'n' → andere Variante", "Enter → next, 'n' → another variant"
                )
            )
        )
        if cmd == "quit":
            raise _QuitError("quit")
        return cmd == "new"

    # -- step by step --------------------------------------------------------------------
    def _steps(self, kind: Kind, ex: Exercise, log: ExerciseLog, *, counted: bool = True) -> None:
        """Ask the steps one by one, each checked against the student's own earlier values.
        ``counted``: the steps' mean becomes the exercise's score (False after the attempts
        are spent: then going through the steps is practice only)."""
        given: dict[str, list[Fraction]] = {}
        # Steps opened after failed attempts go on from them: step attempt k earns at most
        # what attempt (earlier attempts + k) of the whole answer would.
        prior = len(log.attempts)
        chain = kind.steps(ex.params)
        total = len(chain)
        self.term.say(
            self.t(
                f"Schritt für Schritt ({total} {'Schritt' if total == 1 else 'Schritte'}); "
                "'w' → weiter mit Ihrem letzten Wert, "
                "'s' zeigt den Schritt.",
                f"Step by step ({total} {'step' if total == 1 else 'steps'}); 'w' → go on with "
                "your last value, 's' shows the "
                "step.",
            )
        )
        ladder: list[list[str]] | None = None
        for k in range(total):
            step = kind.steps(ex.params, given)[k]
            slog = StepLog(step.name, step.title(self.lang))
            log.steps.append(slog)
            last_values: list[Fraction] | None = None
            while True:
                n = len(slog.attempts)
                if n >= self.settings.attempts:
                    if last_values is not None:
                        given[step.name] = last_values
                        self.term.say(
                            self.t(
                                "Es geht mit Ihrem Wert weiter; die folgenden Schritte werden "
                                "auf dieser Grundlage bewertet.",
                                "Going on with your value; the next steps are measured against it.",
                            )
                        )
                    break
                prompt = self.t(
                    f"Schritt {k + 1}/{total} · {step.title_de} ({_count_de(step)})",
                    f"Step {k + 1}/{total} · {step.title_en} ({_count_en(step)})",
                )
                text = self.ask(prompt)
                cmd = command_of(text)
                if cmd == "quit":
                    self._close_steps(log, counted, total)
                    raise _QuitError("quit")
                if cmd == "hint":
                    if ladder is None:
                        ladder = kind.hint_ladder(ex.params, self.lang)
                    self._hint(ladder, log)
                    if log.solution_shown:
                        self._close_steps(log, counted, total)
                        return
                    continue
                if cmd == "solution":
                    slog.shown = True
                    self.term.say(self._step_key_line(step))
                    given[step.name] = [Fraction(v) for v in step.expected.values]
                    break
                if cmd == "skip":
                    if last_values is not None:
                        given[step.name] = last_values
                    break
                if cmd is not None or not text.strip():
                    continue
                res = kind.check_step(ex.params, step.name, text, self.lang, given=given)
                if res.verdict is Verdict.UNPARSEABLE:
                    self.term.result(
                        res,
                        self.t(
                            "Das zählt nicht als Versuch.", "That does not count as an attempt."
                        ),
                    )
                    continue
                earned = max(0.0, res.score * self.settings.factor(prior + n + 1))
                slog.attempts.append(
                    Attempt(text, str(res.verdict), res.score, earned, res.code, res.basis)
                )
                slog.score = max(slog.score, earned)
                parsed = _parsed(kind, ex, step, text, self.lang)
                if parsed is not None and len(parsed) == len(step.expected.values):
                    last_values = parsed  # a value of the wrong length carries nothing
                if res.correct:
                    self.term.result(res)
                    if last_values is not None:
                        given[step.name] = last_values
                    break
                left = self.settings.attempts - len(slog.attempts)
                self.term.result(
                    res,
                    self.t(
                        f"Noch {left} {'Versuch' if left == 1 else 'Versuche'} für diesen Schritt.",
                        f"{left} {'attempt' if left == 1 else 'attempts'} left for this step.",
                    )
                    if left
                    else "",
                )
        self._close_steps(log, counted, total)

    def _close_steps(self, log: ExerciseLog, counted: bool, total: int) -> None:
        """The steps' mean over every step of the chain (a step not reached counts 0). A
        step answered right with a value that a null answer gives too (its key is 0, say)
        counts neither way: it is left out of the mean."""
        log.finished = True
        if not counted or not log.steps:
            return
        void = sum(1 for s in log.steps if _given_away(s))
        mean = sum(s.score for s in log.steps) / max(total - void, 1)
        cost = self.settings.hint_cost * len(log.hints)
        log.best = max(log.best, max(0.0, mean - cost))
        if log.steps and log.steps[-1].attempts and log.steps[-1].score > 0:
            # solved: the key itself was reached (not a follow-through from a wrong value)
            last = log.steps[-1].attempts[-1]
            reached = last.verdict == str(Verdict.CORRECT) and all(
                b == Basis.CORRECT.value for b in last.basis
            )
            log.solved = log.solved or reached
        self.term.say(
            self.t(
                f"Schritte: {score_text(log.best, 'de')} von 1 Punkt angerechnet (Mittelwert über "
                "alle Schritte).",
                f"Steps: {score_text(log.best, 'en')} of 1 credited (the mean of the steps).",
            )
        )

    def _step_key_line(self, step: TutorStep) -> str:
        exp = step.expected
        return self.t(
            f"{step.title_de}: {exp.text_for(exp.values, 'de')}",
            f"{step.title_en}: {exp.text_for(exp.values, 'en')}",
        )


def _parsed(
    kind: Kind, ex: Exercise, step: TutorStep, text: str, lang: str
) -> list[Fraction] | None:
    from cgtutor.errors import AnswerFormatError

    try:
        return list(_step_values(kind.parse_step(ex.params, step, text, lang=lang).values))
    except AnswerFormatError:
        return None


def _given_away(slog: StepLog) -> bool:
    """The step was closed with a right value that shows nothing (every component
    given away): it counts neither way."""
    if not slog.attempts:
        return False
    last = slog.attempts[-1]
    return (
        last.verdict == str(Verdict.CORRECT)
        and bool(last.basis)
        and all(b == Basis.GIVEN_AWAY.value for b in last.basis)
    )


def _count_de(step: TutorStep) -> str:
    n = len(step.expected.values)
    return "ein Wert" if n == 1 else f"{n} Werte"


def _count_en(step: TutorStep) -> str:
    n = len(step.expected.values)
    return "one value" if n == 1 else f"{n} values"


def score_text(x: float, lang: str) -> str:
    """A score as shown: two places, a decimal comma in German."""
    s = f"{x:.2f}"
    return s.replace(".", ",") if lang == "de" else s


def _percent(x: float, lang: str) -> str:
    p = x * 100
    s = f"{p:.0f}" if math.isclose(p, round(p)) else f"{p:.1f}"
    if lang == "de":
        return s.replace(".", ",") + " %"
    return s + "%"
