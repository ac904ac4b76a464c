"""The commands on one exercise: ``list``, ``new``, ``show``, ``check``, ``solve``, ``practice``.

Thin: resolve the reference, call the kind, render (:mod:`cgtutor.cli.render`), exit with
:data:`~cgtutor.cli.options.EXIT_CORRECT` and friends.
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any

import click

from cgtutor.cli import i18n
from cgtutor.cli.options import (
    EXIT_CORRECT,
    EXIT_INCORRECT,
    EXIT_USAGE,
    SEED,
    force_option,
    lang_option,
    refuse_existing,
    secret_option,
)

if TYPE_CHECKING:
    from pathlib import Path

LANG_OPTION = lang_option()
#: ``--student`` and ``--secret`` of show, check and solve: a student's variant of a sheet.
STUDENT_OPTION = click.option(
    "--student",
    default=None,
    metavar="ID",
    help="With FILE#ID: this student's variant (per-student sheets).",
)
SECRET_OPTION = secret_option()


def _resolve(ref: str, lang: str | None, student: str | None, secret_file: str | None) -> Any:
    """``resolve`` with a student and a course secret (read only when given)."""
    return _resolve_in(ref, lang, student, secret_file)[0]


def _resolve_in(
    ref: str, lang: str | None, student: str | None, secret_file: str | None
) -> tuple[Any, Any]:
    """The exercise and its sheet (None for ``KIND@SEED``)."""
    from cgtutor.sheets.refs import resolve

    if student is None and secret_file is None:
        return resolve(ref, lang=lang)
    if "#" not in ref:
        raise click.UsageError(i18n.tr(
            de="--student und --secret brauchen einen Verweis DATEI#ID (oder DATEI#CODE).",
            en="--student and --secret need a FILE#ID (or FILE#CODE) reference."))  # fmt: skip
    from cgtutor.sheets.secret import read_secret

    secret = read_secret(secret_file) if secret_file is not None else None
    return resolve(ref, lang=lang, student=student, secret=secret)


def _console() -> Any:
    from cgtutor.cli.render import make_console

    return make_console()


def _emit_json(data: Any) -> None:
    import json

    click.echo(json_text(json.dumps(data, ensure_ascii=False, indent=2)))


def json_text(dumped: str) -> str:
    """JSON text with every control, invisible and text-direction character written as a
    ``\\uXXXX`` escape (json.dumps with ``ensure_ascii=False`` leaves C1 controls, U+2028
    and bidirectional overrides raw): the same data, safe to print on a terminal."""
    if dumped.isprintable():
        return dumped
    from cgtutor.answers import visible

    def escape(ch: str) -> str:
        cp = ord(ch)
        if cp < 0x10000:
            return f"\\u{cp:04x}"
        hi, lo = divmod(cp - 0x10000, 0x400)  # JSON writes astral characters as a pair
        return f"\\u{0xD800 + hi:04x}\\u{0xDC00 + lo:04x}"

    # outside strings only the layout's new lines are unprintable (kept)
    return "".join(
        ch if ch.isprintable() or ch == "\n" or len(visible(ch)) == 1 else escape(ch)
        for ch in dumped
    )


@click.command("list")
@lang_option("Language of the titles (default: German).")
def list_cmd(lang: str | None) -> None:
    """List the exercise kinds and the shipped exercises.

    Lines fit the terminal's width (COLUMNS), wrapped between words.

    \b
    Example:
        cgtutor list --lang en
    """
    import shutil

    from cgtutor.answers import visible
    from cgtutor.cli.render import entry_lines, wrap_words
    from cgtutor.kinds import get_kind, kind_names
    from cgtutor.kinds.base import tr
    from cgtutor.sheets.refs import SHIPPED_SHEETS, shipped_sheet

    lg = lang or "de"
    width = shutil.get_terminal_size().columns
    click.echo(tr(lg, de="Aufgabenarten (cgtutor new KIND):", en="Kinds (cgtutor new KIND):"))
    for line in entry_lines([(n, get_kind(n).title(lg)) for n in kind_names()], width):
        click.echo(line)
    for sheet_name in SHIPPED_SHEETS:
        sheet = shipped_sheet(sheet_name)
        head = tr(
            lg,
            de=f"Mitgeliefertes Blatt „{sheet_name}“: {visible(sheet.title)}",
            en=f"Shipped sheet '{sheet_name}': {visible(sheet.title)}",
        )
        click.echo("")
        first, *rest = wrap_words(head, width - 2)
        click.echo(first)
        for line in rest:
            click.echo("  " + line)
        rows = [
            (f"{sheet_name}#{ex.id}", f"{get_kind(ex.kind).title(lg)} ({ex.kind})")
            for ex in sheet.exercises
        ]
        for line in entry_lines(rows, width):
            click.echo(line)


@click.command("new")
@click.argument("kind")
@click.option(
    "--seed",
    type=SEED,
    default=None,
    help="Seed of the variant (default: a random one, printed).",
)
@LANG_OPTION
@click.option("--json", "as_json", is_flag=True, help="Print the exercise as JSON.")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False),
    default=None,
    help="Write the exercise as a one-exercise sheet (TOML).",
)
@force_option()
def new_cmd(
    kind: str, seed: int | None, lang: str | None, as_json: bool, output: str | None, force: bool
) -> None:
    """Generate a new exercise of KIND.

    \b
    Example:
        cgtutor new diffuse --seed 7 --lang en
    """
    import secrets

    from cgtutor.kinds import get_kind
    from cgtutor.sheets.sheet import Sheet, dump_sheet, generate

    if seed is None:
        seed = secrets.randbelow(10**6)
    ex = generate(kind, seed, lang=lang or "de")
    k = get_kind(kind)
    st = k.statement(ex.params, ex.lang)
    if output:
        sheet = Sheet(title=f"{k.title(ex.lang)} ({ex.id})", lang=ex.lang, exercises=[ex])
        from pathlib import Path

        _write_new(Path(output), dump_sheet(sheet), force)
        click.echo(i18n.tr(de=f"geschrieben: {output}", en=f"wrote {output}"), err=True)
    if as_json:
        _emit_json(
            {
                "ref": ex.id,
                "kind": ex.kind,
                "seed": seed,
                "lang": ex.lang,
                "params": ex.params,
                "statement": st.text,
                "answer_format": st.answer_format,
            }
        )
        return
    from cgtutor.cli import render

    render.statement(_console(), k.title(ex.lang), ex.id, st)


def _write_new(path: Path, text: str, force: bool) -> None:
    from cgtutor.fsutil import atomic_write

    refuse_existing(path, force)
    atomic_write(path, text, overwrite=force)


@click.command("show")
@click.argument("ref")
@LANG_OPTION
@STUDENT_OPTION
@SECRET_OPTION
def show_cmd(ref: str, lang: str | None, student: str | None, secret_file: str | None) -> None:
    """Show an exercise's statement, with pictures where they help.

    REF is FILE#ID, KIND@SEED, or a shipped exercise such as slides#mipmap.

    \b
    Example:
        cgtutor show slides#mipmap
    """
    from cgtutor.cli import render
    from cgtutor.kinds import get_kind

    ex = _resolve(ref, lang, student, secret_file)
    k = get_kind(ex.kind)
    render.statement(_console(), k.title(ex.lang), ref, k.statement(ex.params, ex.lang))


@click.command("check", context_settings={"ignore_unknown_options": True})
@click.argument("ref")
@click.argument("answer", nargs=-1, required=True)
@LANG_OPTION
@click.option("--json", "as_json", is_flag=True, help="Print the verdict as JSON.")
@click.option(
    "--step",
    default=None,
    metavar="NAME",
    help="Check ANSWER as one step of the solution (practice --steps asks them in order).",
)
@click.option(
    "--given",
    multiple=True,
    metavar="NAME=VALUES",
    help="With --step: the student's own value of an earlier step (repeatable); the step is "
    "checked against it (follow-through).",
)
@STUDENT_OPTION
@SECRET_OPTION
def check_cmd(
    ref: str,
    answer: tuple[str, ...],
    lang: str | None,
    as_json: bool,
    step: str | None,
    given: tuple[str, ...],
    student: str | None,
    secret_file: str | None,
) -> None:
    """Check ANSWER to the exercise REF.

    ANSWER may be quoted or not; several words are joined with spaces, and an answer that
    starts with a minus sign (-0.5) is an answer, not an option.
    Exit status: 0 correct, 1 incorrect or partly correct, 2 unparseable or bad usage.

    \b
    Example:
        cgtutor check slides#mipmap "158 133 / 113 108 / 128"
    """
    from cgtutor.kinds import get_kind
    from cgtutor.kinds.base import Verdict

    text = " ".join(answer)
    ex, sheet = _resolve_in(ref, lang, student, secret_file)
    if given and step is None:
        raise click.UsageError(i18n.tr(de="--given braucht --step.", en="--given needs --step."))
    if step is not None:
        kind = get_kind(ex.kind)
        res = kind.check_step(ex.params, step, text, ex.lang, given=_given_steps(kind, ex, given))
    elif sheet is None:
        res = get_kind(ex.kind).check(ex.params, text, ex.lang)
    else:  # the sheet says how it credits an imprecise answer (docs/credit.md)
        from cgtutor.sheets.sheet import policy_of

        res = get_kind(ex.kind).check(ex.params, text, ex.lang, policy=policy_of(sheet))
    if as_json:
        head = {"ref": ref, "answer": text} | ({"step": step} if step is not None else {})
        _emit_json({**head, **res.to_json()})
    else:
        # Plain click output: `check` is the start-up-critical command, so it does not load
        # rich's console; colour only on a terminal, and never with NO_COLOR.
        from cgtutor.cli.render import check_lines

        color = False if os.environ.get("NO_COLOR") else None
        for line, fg, bold in check_lines(res, ex.lang):
            click.secho(line, fg=fg, bold=bold, color=color)
    code = {Verdict.CORRECT: EXIT_CORRECT, Verdict.UNPARSEABLE: EXIT_USAGE}.get(
        res.verdict, EXIT_INCORRECT
    )
    sys.exit(code)


def _given_steps(kind: Any, ex: Any, given: tuple[str, ...]) -> dict[str, list[Any]]:
    """``--given NAME=VALUES`` as step values, each read as its step reads an answer."""
    from cgtutor.errors import AnswerFormatError, CgtutorError
    from cgtutor.kinds.base import step_values

    steps = {st.name: st for st in kind.steps(ex.params)}
    out: dict[str, list[Any]] = {}
    for item in given:
        name, eq, values = item.partition("=")
        name = name.strip()
        if not eq or name not in steps:
            raise CgtutorError(
                f"--given {item!r}: expected NAME=VALUES with NAME one of the steps "
                f"{', '.join(steps)}."
            ).with_german(
                f"--given „{item}“: erwartet wird NAME=WERTE, NAME einer der Schritte "
                f"{', '.join(steps)}."
            )
        try:
            parsed = kind.parse_step(ex.params, steps[name], values, lang=ex.lang)
        except AnswerFormatError as err:
            raise CgtutorError(f"--given {name}: {err.localized('en')}").with_german(
                f"--given {name}: {err.localized('de')}"
            ) from None
        out[name] = list(step_values(parsed.values))
    return out


@click.command("solve")
@click.argument("ref")
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["text", "markdown", "latex", "json"]),
    default="text",
    show_default=True,
)
@LANG_OPTION
@STUDENT_OPTION
@SECRET_OPTION
def solve_cmd(
    ref: str, fmt: str, lang: str | None, student: str | None, secret_file: str | None
) -> None:
    """Show the worked solution of REF, or of every exercise in a sheet FILE.

    A per-student sheet's variant: FILE#ID --student S, or FILE#CODE with the code printed
    on the student's sheet; a secret sheet needs its course secret (found next to the sheet,
    or --secret FILE).

    \b
    Examples:
        cgtutor solve slides#diffus --format markdown
        cgtutor solve exercises/w2.toml#phong-1 --student anna
    """
    from cgtutor.kinds import get_kind
    from cgtutor.sheets.sheet import load_sheet

    if "#" not in ref and "@" not in ref and os.path.isfile(ref):
        sheet = load_sheet(ref)
        exercises = sheet.exercises
        if student is not None or secret_file is not None:
            from cgtutor.outputs.problemsets import student_sheet
            from cgtutor.sheets.secret import read_secret, with_secret

            if secret_file is not None:
                sheet = with_secret(sheet, read_secret(secret_file))
            if student is not None:
                exercises = student_sheet(sheet, student).exercises
        if lang:
            from cgtutor.records import replace

            exercises = [replace(e, lang=lang) for e in exercises]
        title = sheet.title
    else:
        exercises = [_resolve(ref, lang, student, secret_file)]
        title = ""
    if fmt == "json":
        from cgtutor.outputs.record import solution_record

        _emit_json([solution_record(e) for e in exercises])
        return
    if fmt in ("markdown", "latex"):
        from cgtutor.outputs.latex import figure_latex, latex_document, solution_latex
        from cgtutor.outputs.markdown import figure_markdown, solution_markdown

        parts = []
        for e in exercises:
            k = get_kind(e.kind)
            render_fn = solution_markdown if fmt == "markdown" else solution_latex
            figure_fn = figure_markdown if fmt == "markdown" else figure_latex
            st = k.statement(e.params, e.lang)
            parts.append(
                render_fn(
                    f"{k.title(e.lang)} ({e.id})",
                    st.text,
                    k.explain(e.params, e.lang),
                    e.lang,
                    [figure_fn(f, e.lang) for f in st.figures],
                )
            )
        from cgtutor.answers import visible

        if fmt == "markdown":
            doc = (f"# {title}\n\n" if title else "") + "\n".join(parts)
        else:
            doc = latex_document(title or "cgtutor", parts, exercises[0].lang)
        click.echo(visible(doc, keep="\n\t"))  # control characters from a sheet, as escapes
        return
    from cgtutor.cli import render

    con = _console()
    if title:
        render.heading(con, title)
    for e in exercises:
        k = get_kind(e.kind)
        render.statement(con, k.title(e.lang), e.id, k.statement(e.params, e.lang))
        render.solution(con, k.explain(e.params, e.lang), e.lang)
        con.print()
