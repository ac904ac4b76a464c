"""Options and checks the commands share: ``--lang``, ``--force``, ``--jobs`` and the
existing-file rule."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import click

if TYPE_CHECKING:
    from pathlib import Path

#: Exit statuses: a correct answer (or a completed command), a wrong or partly right answer,
#: bad usage or an unreadable answer, an internal error.
EXIT_CORRECT, EXIT_INCORRECT, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3

#: The languages of statements, feedback and sheets (German is the lecture's, and the default).
LANG_CHOICES = ("de", "en")
LANG_HELP = "Language of statements and feedback (default: the sheet's, else German)."
#: The help of ``--lang`` where it applies to the frame alone (the group, bench).
FRAME_LANG_HELP = "Language of everything cgtutor prints (default: CGTUTOR_LANG, else German)."


def lang_option(
    help: str = LANG_HELP, *, default: str | None = None, show_default: bool = False
) -> Callable[[Any], Any]:
    """The ``--lang`` option (each command says what the language applies to). Not given,
    it takes the language asked for elsewhere: ``cgtutor --lang en …`` or CGTUTOR_LANG
    (:func:`cgtutor.cli.i18n.asked`), else ``default``."""

    def fallback(ctx: click.Context, param: click.Parameter, value: str | None) -> str | None:
        from cgtutor.cli import i18n

        return value or i18n.asked() or default

    return click.option(
        "--lang",
        type=click.Choice(list(LANG_CHOICES)),
        default=None,
        show_default=repr(default) if show_default else False,
        callback=fallback,
        help=help,
    )


def force_option(help: str = "Overwrite an existing output file.") -> Callable[[Any], Any]:
    """The ``--force`` flag that allows replacing an existing output."""
    return click.option("--force", is_flag=True, help=help)


def refuse_existing(path: Path | str, force: bool, *, make_parents: bool = True) -> None:
    """Check an output path before any work (one rule and one message for every command,
    :func:`cgtutor.fsutil.check_output`): an existing file is replaced only with ``--force``;
    a character device or named pipe is written to in place; a folder, a socket or a block
    device is refused; without ``make_parents`` a missing folder too."""
    from cgtutor.fsutil import check_output

    check_output(path, overwrite=force, make_parents=make_parents)


def jobs_option(help: str = "Worker processes (0: one per CPU).") -> Callable[[Any], Any]:
    """The ``--jobs N`` (``-j``) option of the batch commands: worker processes, default 1,
    ``0`` for one per CPU (:func:`cgtutor.workers.cpu_jobs`); the output is the same with
    any number."""

    def workers(ctx: click.Context, param: click.Parameter, value: int) -> int:
        from cgtutor.workers import cpu_jobs

        return cpu_jobs(value)

    return click.option(
        "--jobs", "-j", type=click.IntRange(0, 64), default=1, show_default=True,
        callback=workers, help=help,
    )  # fmt: skip


SECRET_HELP = "The sheet's course secret (default: cgtutor-secret next to the sheet or above it)."


def secret_option(help: str = SECRET_HELP, *, must_exist: bool = True) -> Callable[[Any], Any]:
    """The ``--secret FILE`` option (a sheet's course secret, docs/sheets.md)."""
    return click.option(
        "--secret",
        "secret_file",
        type=click.Path(dir_okay=False, exists=must_exist),
        default=None,
        metavar="FILE",
        help=help,
    )


class SeedType(click.ParamType):
    """A seed: ASCII digits only, 0 … 2^63 − 1 (``int()`` alone would take ``'٣'`` and
    ``'²'``-free Unicode digits, and ``+7`` or ``7_0``; references take ASCII digits only)."""

    name = "seed"
    MAX = 2**63 - 1

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> int:
        if isinstance(value, int) and not isinstance(value, bool):
            text = str(value)
        else:
            text = str(value).strip()
        if not (text.isascii() and text.isdigit()) or len(text) > 19 or int(text) > self.MAX:
            from cgtutor.cli import i18n

            self.fail(i18n.tr(de=f"„{value}“ ist keine ganze Zahl von 0 bis {self.MAX}",
                              en=f"{value!r} is not a whole number from 0 to {self.MAX}"),
                      param, ctx)  # fmt: skip
        return int(text)


#: The ``--seed`` option's type, shared by new, practice and sheet.
SEED = SeedType()
