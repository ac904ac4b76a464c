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

from cgtutor.cli.options import lang_option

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
                [str(k), e.ref, str(tries), str(len(e.hints)), _num(e.score, self.lang), how]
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
                        "",
                    ][: len(rows[0])],
                    rows,
                ),
            )
        total = _num(log.score, self.lang)
        out_of = len(log.counted)
        self.con.print(
            render.text(
                self.t(f"Punkte: {total} von {out_of}", f"Score: {total} of {out_of}"), "bold"
            )
        )


def _table(caption: str, header: list[str], rows: list[list[str]]) -> Any:
    from cgtutor.kinds.base import Figure

    return Figure(type="table", data={"header": header, "rows": rows}, caption=caption)


def _num(x: float, lang: str) -> str:
    s = f"{x:.2f}"
    return s.replace(".", ",") if lang == "de" else s


@click.command("practice")
@click.argument("kinds", nargs=-1)
@lang_option()
@click.option(
    "--seed",
    type=click.IntRange(0, 2**63 - 1),
    default=None,
    help="Seed of the first exercise (the next ones follow from it).",
)
@click.option(
    "--count", type=click.IntRange(1, 1000), default=5, show_default=True,
    help="How many exercises.",
)  # fmt: skip
@click.option("--steps", is_flag=True, help="Ask each exercise step by step (follow-through).")
@click.option(
    "--attempts", type=click.IntRange(1, 20), default=3, show_default=True,
    help="Answers allowed per exercise (and per step).",
)  # fmt: skip
@click.option(
    "--penalty", type=click.FloatRange(0, 1), default=0.25, show_default=True,
    help="What each further attempt costs, as a share of the score.",
)  # fmt: skip
@click.option(
    "--hint-cost", type=click.FloatRange(0, 1), default=0.0, show_default=True,
    help="What each hint level costs, as a share of the score.",
)  # fmt: skip
@click.option(
    "--json", "as_json", is_flag=True,
    help="Write the session's log as JSON to standard output (the session itself goes to "
    "standard error).",
)  # fmt: skip
@click.option(
    "--log", "log_file", type=click.Path(dir_okay=False), default=None, metavar="FILE",
    help="Also write the session's log as JSON to FILE.",
)  # fmt: skip
def practice_cmd(
    kinds: tuple[str, ...],
    lang: str | None,
    seed: int | None,
    count: int,
    steps: bool,
    attempts: int,
    penalty: float,
    hint_cost: float,
    as_json: bool,
    log_file: str | None,
) -> None:
    """Practise: exercise, answer, feedback, another attempt; 'h' for hints that escalate,
    'x' step by step, 's' for the solution, 'n' another variant, 'q' to quit.

    Piped into standard input, one line is one input (a session can be replayed).

    \b
    Examples:
        cgtutor practice diffuse mipmap --lang en
        cgtutor practice diffuse --steps --seed 7
        printf '0.5 0.5 0.5\\nq\\n' | cgtutor practice diffuse --seed 7 --lang en
    """
    import json
    import secrets

    from cgtutor.cli.render import make_console
    from cgtutor.kinds import get_kind, kind_names
    from cgtutor.tutor import Session, Settings

    names = list(kinds) or kind_names()
    for n in names:
        get_kind(n)  # unknown kinds fail before the first question
    lg = lang or "de"
    base = secrets.randbelow(10**6) if seed is None else seed
    plan = [(names[i % len(names)], base + i) for i in range(count)]
    con = make_console(stderr=as_json)
    stream = sys.stdin
    tty = bool(stream is not None and not stream.closed and stream.isatty())
    term = RichTerminal(con, lg, tty=tty, err=as_json)
    settings = Settings(attempts=attempts, penalty=penalty, hint_cost=hint_cost, steps=steps)
    log = Session(term, plan, lang=lg, settings=settings).run()
    data = json.dumps(log.to_json(), ensure_ascii=False, indent=2)
    if log_file is not None:
        from pathlib import Path

        from cgtutor.fsutil import AtomicOutput

        with AtomicOutput(Path(log_file)) as out:
            out.file.write(data + "\n")
            out.commit()
    if as_json:
        click.echo(data)
