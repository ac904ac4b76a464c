"""``cgtutor practice``: the tutor's session (:mod:`cgtutor.tutor`) drawn with rich.

On a terminal the answers are read with a prompt; piped into standard input, one line is one
input and is echoed after its prompt, so a session can be replayed and read back as a
transcript.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import click

from cgtutor.cli.options import SEED, force_option, lang_option, refuse_existing

if TYPE_CHECKING:
    from rich.console import Console

    from cgtutor.kinds.base import CheckResult, Kind, Solution, Statement
    from cgtutor.sheets.sheet import Exercise
    from cgtutor.tutor.session import SessionLog


class RichTerminal:
    """A :class:`cgtutor.tutor.Terminal` on a rich console (standard output, or standard
    error when the session's JSON goes to standard output)."""

    def __init__(self, con: Console, lang: str, *, tty: bool, err: bool = False) -> None:
        self.con = con
        self.lang = lang
        self.tty = tty
        self.err = err

    def t(self, de: str, en: str) -> str:
        from cgtutor.kinds.base import tr

        return tr(self.lang, de=de, en=en)

    def ask(self, prompt: str) -> str | None:
        from cgtutor.cli import render

        if self.tty:
            try:
                line: str = click.prompt(
                    prompt, prompt_suffix="> ", default="", show_default=False, err=self.err
                )
            except click.Abort:
                self.con.print()  # the summary starts on a line of its own
                return None
            return line
        self.con.print(render.text(f"{prompt}> "), end="")
        stream = sys.stdin
        line = stream.readline() if stream is not None and not stream.closed else ""
        if not line:
            self.con.print()
            return None
        line = line.rstrip("\r\n")
        self.con.print(render.text(line))  # the transcript shows what was typed
        return line

    def keys(self, lines: Sequence[str]) -> None:
        from cgtutor.cli import render

        for line in lines:
            self.con.print(render.text(line, "dim"))

    def exercise(self, index: int, total: int, kind: Kind, ex: Exercise, st: Statement) -> None:
        from cgtutor.cli import render

        self.con.print()
        self.con.print(
            render.text(self.t(f"Aufgabe {index}/{total}", f"Exercise {index}/{total}"), "bold")
        )
        render.statement(self.con, kind.title(self.lang), ex.id, st)

    def result(self, res: CheckResult, note: str = "") -> None:
        from cgtutor.cli import render

        render.check_result(self.con, res, self.lang)
        if note:
            self.con.print(render.text(note, "dim"))

    def solution(self, sol: Solution) -> None:
        from cgtutor.cli import render

        render.solution(self.con, sol, self.lang)

    def hint(self, level: int, levels: int, lines: Sequence[str]) -> None:
        from cgtutor.cli import render

        self.con.print(
            render.text(self.t(f"Hinweis {level}/{levels}", f"Hint {level}/{levels}"), "bold")
        )
        for line in lines:
            self.con.print(render.text("  " + line))

    def say(self, line: str) -> None:
        from cgtutor.cli import render

        self.con.print(render.text(line, "dim"))

    def summary(self, log: SessionLog) -> None:
        from cgtutor.cli import render
        from cgtutor.tutor.session import score_text

        rows = []
        shown = [e for e in log.exercises if e.attempts or e.steps or e.hints or e.finished]
        for k, e in enumerate(shown, 1):
            tries = len(e.attempts) if not e.steps else sum(len(s.attempts) for s in e.steps)
            how = ""
            if e.steps:
                how = self.t(
                    f"{len(e.steps)} {'Schritt' if len(e.steps) == 1 else 'Schritte'}",
                    f"{len(e.steps)} {'step' if len(e.steps) == 1 else 'steps'}",
                )
            if e.solution_shown:
                how = ", ".join(x for x in (how, self.t("Lösung gezeigt", "solution shown")) if x)
            rows.append(
                [str(k), e.ref, str(tries), str(len(e.hints)), score_text(e.score, self.lang), how]
            )
        self.con.print()
        if rows and not any(r[-1] for r in rows):
            rows = [r[:-1] for r in rows]
        if rows:
            render.figure(
                self.con,
                _table(
                    self.t("Zusammenfassung", "Summary"),
                    [
                        "#",
                        self.t("Aufgabe", "Exercise"),
                        self.t("Versuche", "Attempts"),
                        self.t("Hinweise", "Hints"),
                        self.t("Punkte", "Score"),
                        self.t("Modus", "Mode"),
                    ][: len(rows[0])],
                    rows,
                ),
            )
        total = score_text(log.score, self.lang)
        out_of = len(log.counted)
        self.con.print(
            render.text(
                self.t(f"Punkte: {total} von {out_of}", f"Score: {total} of {out_of}"), "bold"
            )
        )


def _plan(what: tuple[str, ...]) -> tuple[list[str], list[Any], Any, str | None]:
    """Kinds, exercises (of sheets and references), the last sheet named (its practice
    settings apply) and its language, from practice's arguments."""
    import os

    from cgtutor.errors import CgtutorError
    from cgtutor.kinds import KIND_MODULES
    from cgtutor.sheets.refs import SHIPPED_SHEETS, resolve, shipped_sheet
    from cgtutor.sheets.sheet import load_sheet
    from cgtutor.sheets.variants import is_per_student

    kinds: list[str] = []
    exercises: list[Any] = []
    sheet = None
    for arg in what:
        if arg in KIND_MODULES:
            kinds.append(arg)
            continue
        if "#" in arg or "@" in arg:
            ex, from_sheet = resolve(arg)
            exercises.append(_named(ex, arg))
            sheet = from_sheet or sheet
            continue
        if arg in SHIPPED_SHEETS and not os.path.exists(arg):
            sh = shipped_sheet(arg)
        elif os.path.exists(arg):
            sh = load_sheet(arg)
        else:
            raise CgtutorError(
                f"{arg!r} is neither a kind ({', '.join(KIND_MODULES)}), a sheet file, a "
                f"shipped sheet ({', '.join(SHIPPED_SHEETS)}) nor a reference (FILE#ID, "
                "KIND@SEED)."
            ).with_german(
                f"„{arg}“ ist weder eine Aufgabenart ({', '.join(KIND_MODULES)}) noch eine "
                f"Blattdatei, ein mitgeliefertes Blatt ({', '.join(SHIPPED_SHEETS)}) oder ein "
                "Verweis (DATEI#ID, ART@STARTWERT)."
            )
        if is_per_student(sh):
            raise CgtutorError(
                f"{arg}: a per-student sheet; practise your own variant with FILE#CODE (the "
                "code on your sheet)."
            ).with_german(
                f"{arg}: ein Blatt je Person; üben Sie Ihre eigene Variante mit DATEI#CODE (dem "
                "Code auf Ihrem Blatt)."
            )
        exercises.extend(_named(e, f"{arg}#{e.id}") for e in sh.exercises if e.student is None)
        sheet = sh
    return kinds, exercises, sheet, sheet.lang if sheet is not None else None


def _named(ex: Any, ref: str) -> Any:
    """``ex`` shown and logged under the reference that reaches it (``slides#mipmap``)."""
    from cgtutor.sheets.sheet import Exercise

    return Exercise(ref, ex.kind, ex.params, ex.lang, ex.seed, ex.student, ex.variant)


def _table(caption: str, header: list[str], rows: list[list[str]]) -> Any:
    from cgtutor.kinds.base import Figure

    return Figure(type="table", data={"header": header, "rows": rows}, caption=caption)


@click.command("practice")
@click.argument("what", nargs=-1, metavar="[KIND|SHEET|REF]...")
@lang_option()
@click.option(
    "--seed",
    type=SEED,
    default=None,
    help="Seed of the first exercise (the next ones follow from it).",
)
@click.option(
    "--count", type=click.IntRange(1, 1000), default=None,
    help="How many exercises of the kinds (default 5; a sheet's: all of them).",
)  # fmt: skip
@click.option("--steps", is_flag=True, help="Ask each exercise step by step (follow-through).")
@click.option(
    "--attempts", type=click.IntRange(1, 20), default=None,
    help="Answers allowed per exercise (and per step); default 3, or the sheet's.",
)  # fmt: skip
@click.option(
    "--penalty", type=click.FloatRange(0, 1), default=None,
    help="What each further attempt costs, as a share of the score; default 0.25, or the "
    "sheet's.",
)  # fmt: skip
@click.option(
    "--hint-cost", type=click.FloatRange(0, 1), default=None,
    help="What each hint level costs, as a share of the score; default 0, or the sheet's.",
)  # fmt: skip
@click.option(
    "--json", "as_json", is_flag=True,
    help="Write the session's log as JSON to standard output (the session itself goes to "
    "standard error).",
)  # fmt: skip
@click.option(
    "--log", "log_file", type=click.Path(dir_okay=False), default=None, metavar="FILE",
    help="Also write the session's log as JSON to FILE (checked before the session starts).",
)  # fmt: skip
@force_option("Overwrite an existing --log file.")
def practice_cmd(
    what: tuple[str, ...],
    lang: str | None,
    seed: int | None,
    count: int | None,
    steps: bool,
    attempts: int | None,
    penalty: float | None,
    hint_cost: float | None,
    as_json: bool,
    log_file: str | None,
    force: bool,
) -> None:
    """Practise: exercise, answer, feedback, another attempt; 'h' for hints that escalate,
    'x' step by step, 's' for the solution, 'n' another variant, 'q' to quit.

    WHAT is exercise kinds (generated variants, by default every kind), a sheet (a FILE or a
    shipped sheet such as slides: all its exercises, with the sheet's practice settings), or
    exercise references (FILE#ID, slides#mipmap, KIND@SEED). Piped into standard input, one
    line is one input (a session can be replayed).

    \b
    Examples:
        cgtutor practice diffuse mipmap --lang en
        cgtutor practice slides
        cgtutor practice diffuse --steps --seed 7
        printf '0.5 0.5 0.5\\nq\\n' | cgtutor practice diffuse --seed 7 --lang en
    """
    import secrets

    from cgtutor.kinds import get_kind, kind_names

    kinds, plan_items, sheet, sheet_lang = _plan(what)
    names = kinds or ([] if plan_items else kind_names())
    for n in names:
        get_kind(n)  # unknown kinds fail before the first question
    lg = lang or sheet_lang or "de"
    base = secrets.randbelow(10**6) if seed is None else seed
    n_kinds = 5 if count is None else count
    plan: list[Any] = list(plan_items)
    if count is not None and plan:
        plan = plan[:count]
    plan += [(names[i % len(names)], base + i) for i in range(n_kinds)] if names else []
    log_out = None
    if log_file is not None:  # before the session: a session is never lost to a bad path
        from cgtutor.fsutil import AtomicOutput

        refuse_existing(log_file, force, make_parents=False)
        log_out = AtomicOutput(log_file, overwrite=force)
    try:
        data = _session(plan, lg, sheet, attempts, penalty, hint_cost, steps, as_json)
        if log_out is not None:
            log_out.file.write(data + "\n")
            log_out.commit()
    finally:
        if log_out is not None:
            log_out.discard()
    if as_json:
        click.echo(data)


def _session(plan: list[Any], lg: str, sheet: Any, attempts: int | None,
             penalty: float | None, hint_cost: float | None, steps: bool,
             as_json: bool) -> str:  # fmt: skip
    """Run the session; its log as JSON text."""
    import json

    from cgtutor.cli.render import make_console
    from cgtutor.tutor import Session
    from cgtutor.tutor.session import settings_of

    con = make_console(stderr=as_json)
    stream = sys.stdin
    tty = bool(stream is not None and not stream.closed and stream.isatty())
    term = RichTerminal(con, lg, tty=tty, err=as_json)
    settings = settings_of(
        sheet, attempts=attempts, penalty=penalty, hint_cost=hint_cost, steps=steps or None
    )
    log = Session(term, plan, lang=lg, settings=settings).run()
    return json.dumps(log.to_json(), ensure_ascii=False, indent=2)
