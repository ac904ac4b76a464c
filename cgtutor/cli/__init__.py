"""The command line: parse arguments, call the library, render, exit. Kept thin.

Library errors (:class:`~cgtutor.errors.CgtutorError`) and errors of the operating system
(:class:`OSError`: a full disk, a read-only file system, permission denied …) become one clear
line on stderr and exit status 2, as does running out of memory; Ctrl-C ends with one line and
status 130; an unexpected error prints one line saying it is a bug (the traceback only with
``--debug``). Every such line shows control characters as escapes (they may come from a
sheet, a roster or an answer).
"""

from __future__ import annotations

import gc
import os
import sys

import click

from cgtutor.cli import i18n
from cgtutor.cli.options import EXIT_INTERNAL, EXIT_USAGE, FRAME_LANG_HELP, LANG_CHOICES
from cgtutor.errors import CgtutorError


class _CtrlCError(Exception):
    """Ctrl-C inside a command, carried past click (which would print a blank line and
    "Aborted.") to :func:`main`."""


class LazyGroup(click.Group):
    """A group whose bigger commands live in their own modules, imported only when used
    (click's documented lazy-loading pattern), so start-up stays small."""

    #: command name -> "module:attribute"
    lazy: dict[str, str] = {
        "list": "cgtutor.cli.exercise:list_cmd",
        "new": "cgtutor.cli.exercise:new_cmd",
        "show": "cgtutor.cli.exercise:show_cmd",
        "check": "cgtutor.cli.exercise:check_cmd",
        "solve": "cgtutor.cli.exercise:solve_cmd",
        "practice": "cgtutor.cli.practice:practice_cmd",
        "sheet": "cgtutor.cli.sheet:sheet_cmd",
        "export": "cgtutor.cli.sheet:export_cmd",
        "grade": "cgtutor.cli.grade:grade_cmd",
        "bench": "cgtutor.cli.bench:bench_cmd",
        "gl": "cgtutor.cli.gl:gl_cmd",
    }

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted([*super().list_commands(ctx), *self.lazy])

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name in self.lazy:
            import importlib

            module, _, attr = self.lazy[cmd_name].partition(":")
            try:
                mod = importlib.import_module(module)
            except ModuleNotFoundError as e:
                if e.name != module:
                    raise
                return None
            cmd: click.Command = getattr(mod, attr)
            return i18n.localize(cmd)
        found = super().get_command(ctx, cmd_name)
        return None if found is None else i18n.localize(found)

    def invoke(self, ctx: click.Context) -> object:
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            raise _CtrlCError from None


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--debug", is_flag=True, help="Show tracebacks of internal errors.")
@click.option(
    "--lang",
    type=click.Choice(list(LANG_CHOICES)),
    default=None,
    help=FRAME_LANG_HELP,
)
@click.version_option(package_name="cgtutor")
def cli(debug: bool, lang: str | None) -> None:
    """cgtutor: exercises on Phong illumination, shading and textures, checked precisely.

    \b
    Example:
        cgtutor solve exercises/slides.toml
    """
    # --debug and --lang are read by main() from the arguments (errors while parsing need
    # them too); the commands' own --lang falls back to this one (cgtutor.cli.i18n.asked).


#: Commands that work on one exercise. Their numpy work is a few small arrays, so a BLAS
#: thread pool is pure overhead: OpenBLAS starts it when numpy loads, and its worker spins
#: while the main thread finishes start-up (on a 2-core machine `check slides#mipmap` took
#: ~25 ms longer with it). They run with one BLAS thread unless the user set the variables.
ONE_EXERCISE_COMMANDS = frozenset({"check", "new", "show", "solve", "list", "practice"})
SINGLE_THREAD_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")
#: The longest error line printed (characters); longer messages are cut.
MAX_ERROR_LINE = 2_000


def command_name(args: list[str]) -> str | None:
    """The subcommand in ``args`` (the first word that is not a group option)."""
    return next((a for a in args if not a.startswith("-")), None)


def entry() -> None:
    """The console script's (and ``python -m cgtutor``'s) entry point: :func:`main` as a
    process of its own (tests call :func:`main` in process; this function changes the
    process's environment and garbage collector, so they do not).

    - One-exercise commands get one BLAS thread (:data:`ONE_EXERCISE_COMMANDS`), set before
      numpy loads.
    - When the command is done, every object moves to the GC's permanent generation
      (:func:`gc.freeze`), so the final collection at shut-down does not walk them all
      (~15 ms of a ``check``). Nothing depends on that collection: files are written through
      context managers, and the standard streams are flushed at exit as always.
    """
    if command_name(sys.argv[1:]) in ONE_EXERCISE_COMMANDS:
        for var in SINGLE_THREAD_ENV:
            os.environ.setdefault(var, "1")
    try:
        main()
    finally:
        gc.freeze()


def _line(text: object) -> str:
    """One line of an error message, with control characters shown as escapes, and cut at
    :data:`MAX_ERROR_LINE` characters (a message may quote a value from a 4 MiB sheet)."""
    from cgtutor.answers.grammar import visible

    line = visible(str(text))
    if len(line) > MAX_ERROR_LINE:
        line = f"{line[: MAX_ERROR_LINE - 40]}… ({len(line):,} characters in all)"
    return line


def _os_error(e: OSError, lang: str = "en") -> str:
    """``FILE: reason`` for an error of the operating system (the reason alone without a file)."""
    reason = e.strerror or str(e) or type(e).__name__
    if lang == "de":
        from cgtutor.fsutil import os_reason_de

        reason = os_reason_de(e)
    names = [n for n in (e.filename, e.filename2) if n is not None]
    if (
        isinstance(e, FileExistsError)
        and isinstance(e.filename, str)
        and os.path.isfile(e.filename)
    ):
        # an output path through a file
        reason += (
            " (eine Datei, wo ein Ordner nötig ist)"
            if lang == "de"
            else (" (a file, where a folder is needed)")
        )
    if not names:
        return reason
    shown = [os.fsdecode(n) if isinstance(n, str | bytes) else str(n) for n in names]
    return f"{' -> '.join(shown)}: {reason}"


def _interrupted() -> None:
    # On a terminal the ^C echo is still on the line: start a new one.
    click.echo(("\n" if sys.stderr is not None and sys.stderr.isatty() else "")
               + i18n.tr(de="Unterbrochen.", en="Interrupted."), err=True)  # fmt: skip
    sys.exit(130)


def _error(text: str, lang: str) -> None:
    """One error line on stderr, ``Fehler: …`` in German, ``Error: …`` in English (a message
    that has no German twin yet keeps its English prefix: no line mixes the languages)."""
    click.echo(f"{'Fehler' if lang == 'de' else 'Error'}: {_line(text)}", err=True)


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI, turning every error into one clear line."""
    args = sys.argv[1:] if argv is None else argv
    if sys.stdin is None:  # started with standard input closed (`cgtutor practice <&-`)
        sys.stdin = open(os.devnull)  # noqa: SIM115 - read as an empty input, for the whole run
    debug = "--debug" in args or os.environ.get("CGTUTOR_DEBUG") == "1"
    from cgtutor.i18n import arg_lang, env_lang, frame_lang

    lang = frame_lang(args)
    i18n.install(lang, arg_lang(args) or env_lang())
    i18n.localize(cli)
    # Text from the command line may hold bytes that are not UTF-8 (surrogate escapes):
    # write them escaped instead of failing on output.
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="backslashreplace")
            except (ValueError, OSError):  # pragma: no cover - a stream that cannot
                pass
    try:
        cli.main(args=args, prog_name="cgtutor", standalone_mode=False)
    except click.exceptions.Exit as e:
        sys.exit(e.exit_code)
    except click.Abort as e:
        if isinstance(e.__context__, KeyboardInterrupt):
            _interrupted()
        click.echo(i18n.tr(de="Abgebrochen.", en="Aborted."), err=True)
        sys.exit(130)
    except click.ClickException as e:
        if lang == "de":  # click quotes names and values as 'x' (repr): German writes „x“
            english = e.format_message
            e.format_message = lambda: i18n.german_quotes(english())  # type: ignore[method-assign]
        e.show()
        sys.exit(EXIT_USAGE)
    except CgtutorError as e:
        text = e.localized(lang)
        _error(text, lang if text != str(e) or lang == "en" else "en")
        sys.exit(EXIT_USAGE)
    except (KeyboardInterrupt, _CtrlCError):
        _interrupted()
    except BrokenPipeError:
        sys.exit(0)
    except OSError as e:  # not a bug: the disk is full, a folder is read-only, …
        if debug:
            raise
        _error(_os_error(e, lang), lang)
        sys.exit(EXIT_USAGE)
    except MemoryError:
        if debug:
            raise
        what = _line(command_name(args) or "cgtutor")
        _error(i18n.tr(de=f"Der Speicher reicht nicht für „cgtutor {what}“.",
                       en=f"out of memory while running 'cgtutor {what}'."), lang)  # fmt: skip
        sys.exit(EXIT_USAGE)
    except Exception as e:  # the last line of defence: never a traceback without --debug
        if debug:
            raise
        click.echo(
            i18n.tr(
                de=f"Interner Fehler ({type(e).__name__}): {_line(e)}. Das ist ein Fehler in "
                "cgtutor (mit --debug zeigt cgtutor die Aufrufliste).",
                en=f"Internal error ({type(e).__name__}): {_line(e)}. This is a bug in cgtutor "
                "(run with --debug for the traceback).",
            ),
            err=True,
        )
        sys.exit(EXIT_INTERNAL)
