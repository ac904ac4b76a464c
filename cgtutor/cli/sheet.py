"""The ``sheet`` and ``export`` commands (loaded lazily by :class:`cgtutor.cli.LazyGroup`).

Thin: read the options, call :mod:`cgtutor.outputs.problemsets` /
:mod:`cgtutor.outputs.export`, report.
Library errors are :class:`~cgtutor.errors.CgtutorError` and become one line, exit 2.
"""

from __future__ import annotations

from pathlib import Path

import click

from cgtutor.cli import i18n
from cgtutor.cli.options import (
    SEED,
    force_option,
    jobs_option,
    lang_option,
    refuse_existing,
    secret_option,
)

#: Folder for the key and the worked solutions (relative to the working directory).
DEFAULT_SOLUTIONS_DIR = "solutions"
#: ``--jobs`` of ``sheet`` and ``export``: the files are the same with any number.
JOBS_HELP = "Worker processes that draw the variants of a roster (0: one per CPU)."


@click.command("sheet")
@click.option(
    "--kind",
    "kinds",
    multiple=True,
    metavar="KIND[:COUNT]",
    help="Exercise kind and how many (repeatable, or comma-separated).",
)
@click.option(
    "--seed",
    type=SEED,
    default=None,
    help="Seed of the sheet (default: a random one, recorded in the sheet).",
)
@lang_option("Language of the sheet.", default="de", show_default=True)
@click.option("--title", default=None, help="Title of the sheet (default: from its name).")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False),
    default=None,
    help="The sheet to write, e.g. exercises/week1.toml.",
)
@force_option("Overwrite existing files.")
@click.option(
    "--roster",
    type=click.Path(dir_okay=False),
    default=None,
    help="CSV of students: every student gets their own variant of every exercise.",
)
@click.option(
    "--id-column",
    default=None,
    help="Header of the roster's id column (default: 'student', else the first).",
)
@click.option(
    "--name-column",
    default=None,
    help="Header of the roster's display-name column, printed on each handout (default: a "
    "column headed 'name', else none).",
)
@click.option(
    "--solutions-dir",
    type=click.Path(file_okay=False),
    default=DEFAULT_SOLUTIONS_DIR,
    show_default=True,
    help="Folder for NAME.key.json and the worked solutions NAME.LANG.md.",
)
@click.option(
    "--solution-lang",
    "solution_langs",
    multiple=True,
    type=click.Choice(["de", "en"]),
    help="Languages of the worked solutions (repeatable; default: the sheet's).",
)
@click.option(
    "--no-student-files",
    is_flag=True,
    help="With --roster: do not write NAME/STUDENT.md and .toml per student.",
)
@click.option(
    "--regenerate-key",
    "regen",
    type=click.Path(dir_okay=False, exists=True),
    default=None,
    metavar="SHEET",
    help="Rebuild SHEET's answer key from the sheet alone (checks the variants).",
)
@secret_option(
    "The course secret the variants derive from (default: cgtutor-secret next to the "
    "sheet or above it; created, mode 0600, on first use).",
    must_exist=False,
)
@click.option(
    "--no-secret",
    is_flag=True,
    help="A public sheet: seeds from the sheet's seed alone (anyone with the sheet can "
    "rebuild it).",
)
@jobs_option(JOBS_HELP)
def sheet_cmd(
    kinds: tuple[str, ...],
    seed: int | None,
    lang: str,
    title: str | None,
    output: str | None,
    force: bool,
    roster: str | None,
    id_column: str | None,
    name_column: str | None,
    solutions_dir: str,
    solution_langs: tuple[str, ...],
    no_student_files: bool,
    regen: str | None,
    secret_file: str | None,
    no_secret: bool,
    jobs: int,
) -> None:
    """Write a sheet of generated exercises, its answer key and its worked solutions.

    Exercise ids are KIND-1, KIND-2, …; each records its seed. With --roster every student
    gets a variant of every exercise, plus NAME/STUDENT.md next to the sheet (the handout:
    codes, no seeds) and NAME/STUDENT.toml in the solutions folder (the instructor's record).
    The variants derive from a course secret (HMAC-SHA256; cgtutor-secret, never printed);
    hand out only the .md files and the exports without --solutions.

    \b
    Examples:
        cgtutor sheet --kind diffuse:2 --kind mipmap --seed 7 -o exercises/week1.toml
        cgtutor sheet --kind phong:3 --seed 7 --roster students.csv -o exercises/w2.toml
        cgtutor sheet --regenerate-key exercises/w2.toml --solutions-dir check
        cgtutor sheet --regenerate-key exercises/slides.toml --solution-lang de \\
            --solution-lang en --force
    """
    from cgtutor.fsutil import safe_stem
    from cgtutor.outputs import problemsets as ps
    from cgtutor.sheets.sheet import load_sheet
    from cgtutor.sheets.variants import derived_in_workers

    click.get_current_context().with_resource(derived_in_workers(jobs))

    if no_secret and secret_file:
        raise click.UsageError(
            i18n.tr(
                de="--secret und --no-secret schließen einander aus.",
                en="--secret and --no-secret exclude each other.",
            )
        )
    if regen is not None:
        if kinds or roster or output or no_secret:
            raise click.UsageError(i18n.tr(
                de="--regenerate-key nimmt nur das Blatt (und --solutions-dir, --secret, "
                "--force).",
                en="--regenerate-key takes only the sheet (and --solutions-dir, --secret, "
                "--force)."))  # fmt: skip
        from cgtutor.outputs.markdown import sheet_markdown
        from cgtutor.sheets.secret import read_secret, with_secret

        sheet = load_sheet(regen)
        if secret_file is not None:
            sheet = with_secret(sheet, read_secret(secret_file))
        key = ps.regenerate_key(sheet)
        name = ps.sheet_name(sheet)  # a safe stem
        files = {Path(solutions_dir) / f"{name}.key.json": ps.key_json(key)}
        if ps.is_generated(sheet):
            sheet = ps.regenerate(sheet)
        for lg in dict.fromkeys(solution_langs or (sheet.lang,)):
            files[Path(solutions_dir) / f"{name}.{lg}.md"] = sheet_markdown(
                sheet, lang=lg, solutions=True
            )
        written = ps.write_files(ps.Outputs(files), force=force)
        shown = ", ".join(str(p) for p in written)
        click.echo(i18n.tr(de=f"geschrieben: {shown}", en=f"wrote {shown}"), err=True)
        return
    if output is None:
        raise click.UsageError(i18n.tr(
            de="Geben Sie das zu schreibende Blatt mit -o exercises/NAME.toml an.",
            en="Give the sheet to write with -o exercises/NAME.toml."))  # fmt: skip
    specs = ps.parse_kind_specs(kinds)
    if seed is None:
        import secrets

        seed = secrets.randbelow(10**9)
        click.echo(i18n.tr(de=f"Startwert {seed}", en=f"seed {seed}"), err=True)
    notes: list[str] = []
    students = ps.read_roster(roster, id_column=id_column, notices=notes) if roster else None
    for note in notes:
        click.echo(i18n.tr(de=f"Hinweis: {i18n.note_de(note)}", en=f"Note: {note}"), err=True)
    names = (
        ps.read_roster_names(roster, students, id_column=id_column, name_column=name_column)
        if roster and students
        else None
    )
    name = safe_stem(Path(output).stem)
    # before the work: the sheet, its key and worked solutions (every file of the set, the
    # students' too, is checked again when it is written)
    sol = Path(solutions_dir)
    for p in (
        Path(output),
        sol / f"{name}.key.json",
        *(sol / f"{name}.{lg}.md" for lg in dict.fromkeys(solution_langs or (lang,))),
    ):
        refuse_existing(p, force)  # fmt: skip
    secret, new_secret = None, False
    if not no_secret:
        from cgtutor.sheets.secret import plan_secret

        secret, new_secret = plan_secret(output, secret_file)
    sheet = ps.build_sheet(
        specs,
        seed,
        name=name,
        lang=lang,
        title=title,
        students=students,
        secret=secret,
        names=names,
        redraws=False,  # found while the files are written: every variant is drawn once
    )
    langs = list(dict.fromkeys(solution_langs)) or None
    paths = ps.plan_paths(
        sheet, output, solutions_dir, solution_langs=langs, student_files=not no_student_files
    )
    from cgtutor.sheets.sheet import dump_sheet

    dump_sheet(sheet)  # a text the sheet file cannot hold is refused before anything is written
    if (
        secret is not None
        and new_secret
        and (force or not any(p.exists() or p.is_symlink() for p in paths))
    ):
        from cgtutor.sheets.secret import create_secret_file

        assert secret.path is not None
        Path(secret.path).parent.mkdir(parents=True, exist_ok=True)
        create_secret_file(secret.path, secret)  # before the sheet that needs it
    written = ps.write_problem_set(
        sheet,
        output,
        solutions_dir,
        solution_langs=langs,
        student_files=not no_student_files,
        force=force,
        distinct=True,
    )
    if secret is not None:
        state = "created" if new_secret else "used"
        state_de = "angelegt" if new_secret else "verwendet"
        click.echo(i18n.tr(
            de=f"Kursgeheimnis {secret.path} {state_de} (ID {secret.id}); halten Sie es geheim",
            en=f"{state} the course secret {secret.path} (id {secret.id}); keep it private",
        ), err=True)  # fmt: skip
    click.echo(i18n.tr(
        de=f"{len(written)} Dateien geschrieben: {output}, den Lösungsschlüssel und die "
        f"Lösungswege in {solutions_dir}",
        en=f"wrote {len(written)} files: {output}, the key and the worked solutions in "
        f"{solutions_dir}",
    ), err=True)  # fmt: skip
    if students:
        where = (
            ""
            if no_student_files
            else f"; handouts in {Path(output).parent / name}, "
            f"parameter records in {Path(solutions_dir) / name}"
        )
        n = len(students) * len(sheet.exercises)
        where_de = (
            ""
            if no_student_files
            else f"; Handouts in {Path(output).parent / name}, "
            f"Parameterprotokolle in {Path(solutions_dir) / name}"
        )
        click.echo(i18n.tr(de=f"{len(students)} Studierende, {n} Varianten{where_de}",
                           en=f"{len(students)} students, {n} variants{where}"),
                   err=True)  # fmt: skip


@click.command("export")
@click.argument("sheet_path", metavar="SHEET", type=click.Path(dir_okay=False, exists=True))
@click.option(
    "--format",
    "fmt",
    required=True,
    type=click.Choice(["markdown", "latex", "moodle-xml", "gift", "json"]),
    help="Export format.",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False),
    default=None,
    help="File to write (default: standard output).",
)
@click.option(
    "--solutions",
    is_flag=True,
    help="markdown/latex: the worked solutions instead of the printable sheet.",
)
@lang_option("Language (default: the sheet's).")
@force_option()
@secret_option()
@jobs_option(JOBS_HELP)
def export_cmd(
    sheet_path: str,
    fmt: str,
    output: str | None,
    solutions: bool,
    lang: str | None,
    force: bool,
    secret_file: str | None,
    jobs: int,
) -> None:
    """Export SHEET as Markdown, LaTeX, Moodle XML, GIFT or JSON.

    Moodle XML: one category per exercise, one question per variant (numerical, cloze for
    several values, multichoice), each wrong answer a named mistake with its feedback; GIFT:
    the same where its grammar can carry it (several values: one multiple-choice question of
    whole answers). Student-facing exports carry codes, never seeds; JSON is the
    instructor's (it holds the key).

    \b
    Examples:
        cgtutor export exercises/week1.toml --format latex -o week1.tex
        cgtutor export exercises/week1.toml --format latex --solutions -o week1-solutions.tex
        cgtutor export exercises/w2.toml --format moodle-xml -o w2.xml
    """
    from cgtutor.fsutil import AtomicOutput
    from cgtutor.outputs.export import write_export
    from cgtutor.sheets import store
    from cgtutor.sheets.sheet import load_sheet
    from cgtutor.sheets.variants import derived_in_workers

    click.get_current_context().with_resource(derived_in_workers(jobs))
    click.get_current_context().with_resource(store.reading())  # the variants sheet drew

    if solutions and fmt not in ("markdown", "latex"):
        raise click.UsageError(i18n.tr(
            de="--solutions gilt nur für --format markdown und latex.",
            en="--solutions applies to --format markdown and latex only."))  # fmt: skip
    if output is not None:
        refuse_existing(Path(output), force)  # before the work
    sheet = load_sheet(sheet_path)
    if secret_file is not None:
        from cgtutor.sheets.secret import read_secret, with_secret

        sheet = with_secret(sheet, read_secret(secret_file))
    pictures = None
    if (
        fmt == "markdown"
        and output is not None
        and (Path(output).is_file() or not Path(output).exists())  # not beside a device node
    ):  # the pictures beside it, in figures/
        from cgtutor.outputs.figures import Pictures

        pictures = Pictures()
    if output is None:
        # to a temporary file first: standard output gets the export whole or, on an error
        # (a GiftError), nothing, as before; memory stays bounded either way
        import tempfile

        with tempfile.TemporaryFile("w+", encoding="utf-8", newline="") as spool:
            write_export(sheet, fmt, spool, lang=lang, solutions=solutions)
            spool.seek(0)
            while chunk := spool.read(1 << 20):
                click.echo(chunk, nl=False)
        return
    target = Path(output)
    target.parent.mkdir(parents=True, exist_ok=True)
    with AtomicOutput(target, overwrite=force) as out:  # appears only when complete
        write_export(sheet, fmt, out.file, lang=lang, solutions=solutions, pictures=pictures)
        if pictures is not None and pictures.files:
            from cgtutor.outputs.markdown import PICTURE_DIR

            folder = target.parent / PICTURE_DIR
            pictures.write(folder)  # content-addressed: same name, same file
            click.echo(i18n.tr(de=f"{len(pictures.files)} Bilder geschrieben in {folder}",
                               en=f"wrote {len(pictures.files)} pictures in {folder}"),
                       err=True)  # fmt: skip
        out.commit()
    click.echo(i18n.tr(de=f"geschrieben: {target}", en=f"wrote {target}"), err=True)
