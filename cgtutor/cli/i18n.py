"""The command line's frame in the reader's language: help texts, click's own messages and
the error lines (:mod:`cgtutor.i18n` chooses the language).

English is written in the code, beside each command; German lives here, keyed by the English
text (white space folded), so one translation serves every command that shares a help text,
and ``tests/test_i18n.py`` fails when a help text has no German twin. Click's messages
(``Usage:``, ``Missing argument``, ``Try … for help.``) go through its ``gettext`` calls; they
are answered from :data:`CLICK_DE`.
"""

from __future__ import annotations

import inspect
import re
from typing import Any

import click

#: The language of the frame for the running command line (set by :func:`install`).
_lang = "de"
#: The language the command line or CGTUTOR_LANG asked for (None: neither did), which the
#: commands' own ``--lang`` takes when it is not given.
_asked: str | None = None


def key(text: str) -> str:
    """The catalogue key of an English text: its words, white space folded."""
    return " ".join(inspect.cleandoc(text).split())


def current() -> str:
    """The frame's language."""
    return _lang


def asked() -> str | None:
    """The language ``--lang`` (anywhere on the command line) or ``CGTUTOR_LANG`` asked for."""
    return _asked


def tr(*, de: str, en: str) -> str:
    """The frame's text in its language."""
    return de if _lang == "de" else en


#: Click's own messages (click 8), English → German.
CLICK_DE: dict[str, str] = {
    "Usage:": "Aufruf:",
    "Options": "Optionen",
    "Commands": "Befehle",
    "Positional arguments": "Argumente",
    "Show this message and exit.": "Diese Hilfe zeigen und beenden.",
    "Show the version and exit.": "Die Version zeigen und beenden.",
    "%(prog)s, version %(version)s": "%(prog)s, Version %(version)s",
    "Error: {message}": "Fehler: {message}",
    "Try '{command} {option}' for help.": "Hilfe: „{command} {option}“.",
    "Missing argument": "Es fehlt das Argument",
    "Missing option": "Es fehlt die Option",
    "Missing parameter": "Es fehlt der Parameter",
    "Missing parameter: {param_name}": "Es fehlt: {param_name}",
    "Missing {param_type}": "Es fehlt: {param_type}",
    "Missing argument '{name}'.": "Das Argument „{name}“ fehlt.",
    "Missing option '{name}'.": "Die Option „{name}“ fehlt.",
    "Missing command.": "Der Befehl fehlt.",
    "No such command {name!r}.": "Einen Befehl „{name}“ gibt es nicht.",
    "No such option: {name}": "Eine Option {name} gibt es nicht.",
    "No such option {name!r}.": "Eine Option „{name}“ gibt es nicht.",
    "Option {name!r} does not take a value.": "Die Option „{name}“ nimmt keinen Wert.",
    "Option {name!r} requires an argument.": "Die Option „{name}“ braucht einen Wert.",
    "Option {name!r} requires {nargs} arguments.": "Die Option „{name}“ braucht {nargs} Werte.",
    "Argument {name!r} takes {nargs} values.": "Das Argument „{name}“ nimmt {nargs} Werte.",
    "Invalid value for {param_hint}: {message}": "Ungültiger Wert für {param_hint}: {message}",
    "Invalid value: {message}": "Ungültiger Wert: {message}",
    "Got unexpected extra argument ({args})": "Unerwartetes zusätzliches Argument ({args})",
    "Got unexpected extra arguments ({args})": "Unerwartete zusätzliche Argumente ({args})",
    "{value!r} is not {choice}.": "„{value}“ ist nicht {choice}.",
    "{value!r} is not one of {choices}.": "„{value}“ ist keiner der Werte {choices}.",
    "{value!r} is not a valid {number_type}.": "„{value}“ ist keine gültige Zahl ({number_type}).",
    "{value} is not in the range {range}.": "{value} liegt nicht im Bereich {range}.",
    "{value!r} is not a valid boolean.": "„{value}“ ist kein gültiger Wahrheitswert.",
    "{name} {filename!r} does not exist.": "{name} „{filename}“ gibt es nicht.",
    "{name} {filename!r} is a file.": "{name} „{filename}“ ist eine Datei.",
    "{name} {filename!r} is a directory.": "{name} „{filename}“ ist ein Ordner.",
    "{name} {filename!r} is not readable.": "{name} „{filename}“ ist nicht lesbar.",
    "{name} {filename!r} is not writable.": "{name} „{filename}“ ist nicht beschreibbar.",
    "Could not open file {filename!r}: {message}": "Die Datei „{filename}“ lässt sich nicht "
    "öffnen: {message}",
    "file": "Datei",
    "directory": "Ordner",
    "path": "Pfad",
    "File": "Datei",
    "Directory": "Ordner",
    "Path": "Pfad",
    "default: {default}": "Vorgabe: {default}",
    "required": "erforderlich",
    "env var: {var}": "Umgebungsvariable: {var}",
    "Aborted!": "Abgebrochen.",
    "(Deprecated)": "(veraltet)",
    "deprecated": "veraltet",
    "choice": "Auswahl",
    "integer": "ganze Zahl",
    "float": "Zahl",
}

#: ngettext messages: English singular → (German singular, German plural).
CLICK_NDE: dict[str, tuple[str, str]] = {
    "Got unexpected extra argument ({args})": (
        "Unerwartetes zusätzliches Argument ({args})",
        "Unerwartete zusätzliche Argumente ({args})",
    ),
    "Option {name!r} requires an argument.": (
        "Die Option {name!r} braucht einen Wert.",
        "Die Option {name!r} braucht {nargs} Werte.",
    ),
    "{value!r} is not {choice}.": (
        "{value!r} ist nicht {choice}.",
        "{value!r} ist keiner der Werte {choices}.",
    ),
    "Did you mean {possibility}?": (
        "Meinten Sie {possibility}?",
        "(Meinten Sie einen dieser Werte: {possibilities}?)",
    ),
    "Takes {nargs} values but 1 was given.": (
        "Nimmt {nargs} Werte, gegeben wurde 1.",
        "Nimmt {nargs} Werte, gegeben wurden {len}.",
    ),
}


def _gettext(message: str) -> str:
    if _lang == "de":
        return CLICK_DE.get(message, message)
    return message


def _ngettext(singular: str, plural: str, n: int) -> str:
    if _lang == "de" and singular in CLICK_NDE:
        de_one, de_many = CLICK_NDE[singular]
        return de_one if n == 1 else de_many
    return singular if n == 1 else plural


def install(lang: str, asked: str | None = None) -> None:
    """Make ``lang`` the frame's language: click's messages through :data:`CLICK_DE`, the
    help texts through :data:`HELP_DE` (applied by :func:`localize` to each command).
    ``asked`` is the language the user asked for, if any (:func:`asked`)."""
    global _lang, _asked
    _lang, _asked = lang, asked
    import click.core
    import click.decorators
    import click.exceptions
    import click.formatting
    import click.parser
    import click.termui
    import click.types
    import click.utils

    for mod in (click.core, click.decorators, click.exceptions, click.formatting, click.parser,
                click.termui, click.types, click.utils):  # fmt: skip
        if hasattr(mod, "_"):
            mod._ = _gettext  # type: ignore[attr-defined]
        if hasattr(mod, "ngettext"):
            mod.ngettext = _ngettext  # type: ignore[attr-defined]


#: A name or value that click quotes as 'x' (its parameter hints, repr of a value).
_CLICK_QUOTED = re.compile(r"'([^'\n]{1,80})'")


def german_quotes(message: str) -> str:
    """A click message in German quotation marks: ``'AUFGABE'`` → ``„AUFGABE“`` (click
    writes its parameter hints with ASCII quotes whatever the translation says)."""
    return _CLICK_QUOTED.sub(lambda m: f"„{m.group(1)}“", message)


def german_help(text: str | None) -> str | None:
    """The German twin of a help text (or the text itself where none is written)."""
    if text is None:
        return None
    return HELP_DE.get(key(text), text)


def localize(cmd: click.Command) -> click.Command:
    """``cmd`` with its help texts in the frame's language (German from :data:`HELP_DE`).
    The English texts are kept on the command, so this can be undone (tests run in-process
    in both languages)."""
    originals: dict[str, Any] = cmd.__dict__.setdefault("_cgtutor_english", {})
    if not originals:
        originals["help"] = cmd.help
        originals["short_help"] = cmd.short_help
        originals["params"] = [getattr(p, "help", None) for p in cmd.params]
        originals["metavars"] = [english_metavar(p) for p in cmd.params]
    de = _lang == "de"
    if getattr(cmd, "_help_option", None) is not None:
        cmd._help_option = None  # click keeps the --help option, with its text, once made
    cmd.options_metavar = "[OPTIONEN]" if de else "[OPTIONS]"
    if isinstance(cmd, click.Group):
        cmd.subcommand_metavar = "BEFEHL [ARGUMENTE]..." if de else "COMMAND [ARGS]..."
    cmd.help = german_help(originals["help"]) if de else originals["help"]
    cmd.short_help = german_help(originals["short_help"]) if de else originals["short_help"]
    for p, text in zip(cmd.params, originals["params"], strict=True):
        if isinstance(p, click.Option):
            p.help = german_help(text) if de else text
    for p, metavar in zip(cmd.params, originals["metavars"], strict=True):
        if metavar is not None:
            p.metavar = METAVARS_DE.get(metavar, metavar) if de else metavar
    return cmd


#: The placeholders of the usage lines and option lists (click's metavariables), English →
#: German; the German help texts name them so.
METAVARS_DE: dict[str, str] = {
    "REF": "AUFGABE",
    "ANSWER...": "ANTWORT...",
    "KIND": "ART",
    "ANSWERS": "ANTWORTEN",
    "SHEET": "BLATT",
    "[KIND|SHEET|REF]...": "[ART|BLATT|AUFGABE]...",
    "KIND[:COUNT]": "ART[:ANZAHL]",
    "NAME": "SCHRITT",
    "NAME=VALUES": "SCHRITT=WERTE",
    "ID": "ID",
    "FILE": "DATEI",
    "DIRECTORY": "ORDNER",
    "PATH": "PFAD",
    "FILENAME": "DATEINAME",
    "INTEGER": "GANZZAHL",
    "INTEGER RANGE": "GANZZAHL",
    "FLOAT": "ZAHL",
    "FLOAT RANGE": "ZAHL",
    "TEXT": "TEXT",
    "SEED": "STARTWERT",
}


def english_metavar(p: click.Parameter) -> str | None:
    """The placeholder click shows for ``p`` in English (None where it shows none or lists
    the choices): its ``metavar``, else an argument's name, else the type's English name.
    Computed here, not by click, because click names a path type in the language that was
    active when the command was built."""
    if p.metavar is not None:
        return p.metavar
    if isinstance(p, click.Option) and (p.is_flag or p.count):
        return None
    if isinstance(p.type, click.Choice):
        return None
    if isinstance(p, click.Argument):
        var = p.name.upper() if p.name else "ARG"
        if not p.required:
            var = f"[{var}]"
    elif isinstance(p.type, click.Path):
        t = p.type
        var = "FILE" if not t.dir_okay else "DIRECTORY" if not t.file_okay else "PATH"
    elif isinstance(p.type, click.File):
        var = "FILENAME"
    else:
        var = p.type.name.upper()
    return var + ("..." if p.nargs != 1 else "")


#: The frame's help texts, German, keyed by :func:`key` of the English text.
HELP_DE: dict[str, str] = {}


def _de(english: str, german: str) -> None:
    HELP_DE[key(english)] = german


# --- the group ----------------------------------------------------------------------------
_de(
    """cgtutor: exercises on Phong illumination, shading and textures, checked precisely.

    \b
    Example:
        cgtutor solve exercises/slides.toml
    """,
    """cgtutor: Übungen zu Phong-Beleuchtung, Shading und Texturen, genau geprüft.

    \b
    Beispiel:
        cgtutor solve exercises/slides.toml
    """,
)
_de("Show the version and exit.", "Die Version zeigen und beenden.")
_de("Show tracebacks of internal errors.", "Bei internen Fehlern die Aufrufliste zeigen.")
_de(
    "Language of everything cgtutor prints (default: CGTUTOR_LANG, else German).",
    "Sprache von allem, was cgtutor ausgibt (Vorgabe: CGTUTOR_LANG, sonst Deutsch).",
)

# --- shared options -----------------------------------------------------------------------
_de(
    "Language of statements and feedback (default: the sheet's, else German).",
    "Sprache der Aufgaben und Rückmeldungen (Vorgabe: die des Blatts, sonst Deutsch).",
)
_de("Overwrite an existing output file.", "Eine vorhandene Ausgabedatei überschreiben.")
_de(
    "The sheet's course secret (default: cgtutor-secret next to the sheet or above it).",
    "Das Kursgeheimnis des Blatts (Vorgabe: cgtutor-secret neben dem Blatt oder darüber).",
)
_de(
    "With FILE#ID: this student's variant (per-student sheets).",
    "Mit DATEI#ID: die Variante dieser Person (Blätter je Studierende).",
)

# --- list, new, show ------------------------------------------------------------------------
_de(
    """List the exercise kinds and the shipped exercises.

    Lines fit the terminal's width (COLUMNS), wrapped between words.

    \b
    Example:
        cgtutor list --lang en
    """,
    """Die Aufgabenarten und die mitgelieferten Aufgaben auflisten.

    Die Zeilen passen sich der Breite des Terminals an (COLUMNS), umbrochen zwischen Wörtern.

    \b
    Beispiel:
        cgtutor list --lang en
    """,
)
_de("Language of the titles (default: German).", "Sprache der Titel (Vorgabe: Deutsch).")
_de(
    """Generate a new exercise of KIND.

    \b
    Example:
        cgtutor new diffuse --seed 7 --lang en
    """,
    """Eine neue Aufgabe der Art ART erzeugen.

    \b
    Beispiel:
        cgtutor new diffuse --seed 7 --lang en
    """,
)
_de(
    "Seed of the variant (default: a random one, printed).",
    "Startwert (Seed) der Variante (Vorgabe: ein zufälliger, der ausgegeben wird).",
)
_de("Print the exercise as JSON.", "Die Aufgabe als JSON ausgeben.")
_de(
    "Write the exercise as a one-exercise sheet (TOML).",
    "Die Aufgabe als Blatt mit einer Aufgabe schreiben (TOML).",
)
_de(
    """Show an exercise's statement, with pictures where they help.

    REF is FILE#ID, KIND@SEED, or a shipped exercise such as slides#mipmap.

    \b
    Example:
        cgtutor show slides#mipmap
    """,
    """Die Aufgabenstellung einer Aufgabe zeigen, mit Bildern, wo sie helfen.

    AUFGABE ist DATEI#ID, ART@STARTWERT (z. B. mipmap@3) oder eine
    mitgelieferte Aufgabe wie slides#mipmap.

    \b
    Beispiel:
        cgtutor show slides#mipmap
    """,
)

# --- check, solve ---------------------------------------------------------------------------
_de(
    """Check ANSWER to the exercise REF.

    ANSWER may be quoted or not; several words are joined with spaces, and an answer that
    starts with a minus sign (-0.5) is an answer, not an option.
    Exit status: 0 correct, 1 incorrect or partly correct, 2 unparseable or bad usage.

    \b
    Example:
        cgtutor check slides#mipmap "158 133 / 113 108 / 128"
    """,
    """Die Antwort ANTWORT zur Aufgabe AUFGABE prüfen.

    ANTWORT darf in Anführungszeichen stehen oder nicht; mehrere Wörter werden mit Leerzeichen
    verbunden, und eine Antwort, die mit einem Minuszeichen beginnt (-0,5), ist eine Antwort,
    keine Option.
    Exit-Status: 0 richtig, 1 falsch oder teilweise richtig, 2 nicht lesbar oder falscher
    Aufruf.

    \b
    Beispiel:
        cgtutor check slides#mipmap "158 133 / 113 108 / 128"
    """,
)
_de("Print the verdict as JSON.", "Das Urteil als JSON ausgeben.")
_de(
    "Check ANSWER as one step of the solution (practice --steps asks them in order).",
    "ANTWORT als einen Schritt der Lösung prüfen (practice --steps fragt sie der Reihe nach).",
)
_de(
    "With --step: the student's own value of an earlier step (repeatable); the step is "
    "checked against it (follow-through).",
    "Mit --step: der eigene Wert eines früheren Schritts (wiederholbar); der Schritt wird "
    "daran gemessen (Folgefehler werden nicht doppelt bestraft).",
)
_de(
    """Show the worked solution of REF, or of every exercise in a sheet FILE.

    A per-student sheet's variant: FILE#ID --student S, or FILE#CODE with the code printed
    on the student's sheet; a secret sheet needs its course secret (found next to the sheet,
    or --secret FILE).

    \b
    Examples:
        cgtutor solve slides#diffus --format markdown
        cgtutor solve exercises/w2.toml#phong-1 --student anna
    """,
    """Den Lösungsweg von AUFGABE zeigen, oder den jeder Aufgabe eines Blatts DATEI.

    Die Variante eines Blatts je Studierende: DATEI#ID --student S, oder DATEI#CODE mit dem
    Code, der auf dem Blatt der Person steht; ein geheimes Blatt braucht sein Kursgeheimnis
    (neben dem Blatt gefunden, oder --secret DATEI).

    \b
    Beispiele:
        cgtutor solve slides#diffus --format markdown
        cgtutor solve exercises/w2.toml#phong-1 --student anna
    """,
)

# --- practice -------------------------------------------------------------------------------
_de(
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
    """,
    """Üben: Aufgabe, Antwort, Rückmeldung, ein weiterer Versuch; 'h' für Hinweise, die
    Stufe um Stufe mehr verraten, 'x' Schritt für Schritt, 's' für die Lösung, 'n' eine andere
    Variante, 'q' zum Beenden.

    Geübt werden Aufgabenarten (erzeugte Varianten, ohne Angabe alle Arten), ein Blatt (eine
    DATEI oder ein mitgeliefertes Blatt wie slides: alle seine Aufgaben, mit den
    Übungseinstellungen des Blatts) oder Aufgabenverweise (DATEI#ID, slides#mipmap,
    ART@STARTWERT). Über die Standardeingabe ist jede Zeile eine Eingabe (eine Sitzung lässt sich
    wiederholen).

    \b
    Beispiele:
        cgtutor practice diffuse mipmap --lang en
        cgtutor practice slides
        cgtutor practice diffuse --steps --seed 7
        printf '0,5 0,5 0,5\\nq\\n' | cgtutor practice diffuse --seed 7
    """,
)
_de(
    "Seed of the first exercise (the next ones follow from it).",
    "Startwert (Seed) der ersten Aufgabe (die weiteren folgen daraus).",
)
_de(
    "How many exercises of the kinds (default 5; a sheet's: all of them).",
    "Wie viele Aufgaben der Arten (Vorgabe 5; bei einem Blatt: alle).",
)
_de(
    "Ask each exercise step by step (follow-through).",
    "Jede Aufgabe Schritt für Schritt fragen (mit Folgefehlern).",
)
_de(
    "Answers allowed per exercise (and per step); default 3, or the sheet's.",
    "Erlaubte Antworten je Aufgabe (und je Schritt); Vorgabe 3, oder die des Blatts.",
)
_de(
    "What each further attempt costs, as a share of the score; default 0.25, or the sheet's.",
    "Was jeder weitere Versuch kostet, als Anteil der Punkte; Vorgabe 0,25, oder der Wert des "
    "Blatts.",
)
_de(
    "What each hint level costs, as a share of the score; default 0, or the sheet's.",
    "Was jede Hinweisstufe kostet, als Anteil der Punkte; Vorgabe 0, oder der Wert des Blatts.",
)
_de(
    "Write the session's log as JSON to standard output (the session itself goes to "
    "standard error).",
    "Das Protokoll der Sitzung als JSON auf die Standardausgabe schreiben (die Sitzung selbst "
    "geht auf die Standardfehlerausgabe).",
)
_de(
    "Also write the session's log as JSON to FILE (checked before the session starts).",
    "Das Protokoll der Sitzung zusätzlich als JSON in DATEI schreiben (vor Beginn der Sitzung "
    "geprüft).",
)
_de("Overwrite an existing --log file.", "Eine vorhandene --log-Datei überschreiben.")
_de(
    "Also write the session's log as JSON to FILE.",
    "Das Protokoll der Sitzung zusätzlich als JSON in DATEI schreiben.",
)

# --- sheet, export --------------------------------------------------------------------------
_de(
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
    """,
    """Ein Blatt erzeugter Aufgaben schreiben, mit Lösungsschlüssel und Lösungswegen.

    Die Aufgaben heißen ART-1, ART-2, …; jede hält ihren Startwert fest. Mit --roster
    bekommt jede Person eine Variante jeder Aufgabe, dazu NAME/ID.md neben dem Blatt
    (das Handout: Codes, keine Startwerte) und NAME/ID.toml im Lösungsordner (die
    Unterlage der Lehrenden). Die Varianten leiten sich aus einem Kursgeheimnis ab
    (HMAC-SHA256; cgtutor-secret, wird nie ausgegeben); geben Sie nur die .md-Dateien und die
    Exporte ohne --solutions aus.

    \b
    Beispiele:
        cgtutor sheet --kind diffuse:2 --kind mipmap --seed 7 -o exercises/week1.toml
        cgtutor sheet --kind phong:3 --seed 7 --roster students.csv -o exercises/w2.toml
        cgtutor sheet --regenerate-key exercises/w2.toml --solutions-dir check
        cgtutor sheet --regenerate-key exercises/slides.toml --solution-lang de \\
            --solution-lang en --force
    """,
)
_de(
    "Exercise kind and how many (repeatable, or comma-separated).",
    "Aufgabenart und Anzahl (wiederholbar, oder durch Kommas getrennt).",
)
_de(
    "Seed of the sheet (default: a random one, recorded in the sheet).",
    "Startwert (Seed) des Blatts (Vorgabe: ein zufälliger, im Blatt festgehalten).",
)
_de("Language of the sheet.", "Sprache des Blatts.")
_de("Title of the sheet (default: from its name).", "Titel des Blatts (Vorgabe: aus dem Namen).")
_de(
    "The sheet to write, e.g. exercises/week1.toml.",
    "Das zu schreibende Blatt, z. B. exercises/week1.toml.",
)
_de("Overwrite existing files.", "Vorhandene Dateien überschreiben.")
_de(
    "CSV of students: every student gets their own variant of every exercise.",
    "CSV der Studierenden: Jede Person bekommt ihre eigene Variante jeder Aufgabe.",
)
_de(
    "Header of the roster's id column (default: 'student', else the first).",
    "Kopfzeile der Kennungsspalte der Liste (Vorgabe: „student“, sonst die erste).",
)
_de(
    "Header of the roster's display-name column, printed on each handout (default: a column "
    "headed 'name', else none).",
    "Kopfzeile der Spalte mit den Anzeigenamen der Liste, auf jedes Aufgabenblatt gedruckt "
    "(Vorgabe: eine Spalte „name“, sonst keine).",
)
_de(
    "Folder for NAME.key.json and the worked solutions NAME.LANG.md.",
    "Ordner für NAME.key.json und die Lösungswege NAME.LANG.md.",
)
_de(
    "Languages of the worked solutions (repeatable; default: the sheet's).",
    "Sprachen der Lösungswege (wiederholbar; Vorgabe: die des Blatts).",
)
_de(
    "With --roster: do not write NAME/STUDENT.md and .toml per student.",
    "Mit --roster: NAME/ID.md und .toml je Person nicht schreiben.",
)
_de(
    "Rebuild SHEET's answer key from the sheet alone (checks the variants).",
    "Den Lösungsschlüssel von BLATT allein aus dem Blatt neu bauen (prüft die Varianten).",
)
_de(
    "The course secret the variants derive from (default: cgtutor-secret next to the sheet "
    "or above it; created, mode 0600, on first use).",
    "Das Kursgeheimnis, aus dem sich die Varianten ableiten (Vorgabe: cgtutor-secret neben "
    "dem Blatt oder darüber; beim ersten Gebrauch angelegt, Modus 0600).",
)
_de(
    "A public sheet: seeds from the sheet's seed alone (anyone with the sheet can rebuild it).",
    "Ein öffentliches Blatt: Startwerte allein aus dem des Blatts (wer das Blatt hat, kann es "
    "nachbauen).",
)
_de(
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
    """,
    """BLATT als Markdown, LaTeX, Moodle-XML, GIFT oder JSON exportieren.

    Moodle-XML: eine Kategorie je Aufgabe, eine Frage je Variante (numerisch, Lückentext
    (Cloze) für mehrere Werte, Multiple Choice), jede falsche Antwort ein benannter Fehler mit
    seiner Rückmeldung; GIFT: dasselbe, wo seine Grammatik es tragen kann (mehrere Werte:
    eine Multiple-Choice-Frage aus ganzen Antworten). Exporte für Studierende tragen Codes,
    nie Startwerte; JSON ist für Lehrende (es enthält den Schlüssel).

    \b
    Beispiele:
        cgtutor export exercises/week1.toml --format latex -o week1.tex
        cgtutor export exercises/week1.toml --format latex --solutions -o week1-solutions.tex
        cgtutor export exercises/w2.toml --format moodle-xml -o w2.xml
    """,
)
_de("Export format.", "Exportformat.")
_de(
    "File to write (default: standard output).",
    "Zu schreibende Datei (Vorgabe: die Standardausgabe).",
)
_de(
    "markdown/latex: the worked solutions instead of the printable sheet.",
    "markdown/latex: die Lösungswege statt des druckbaren Blatts.",
)
_de("Language (default: the sheet's).", "Sprache (Vorgabe: die des Blatts).")

# --- grade ----------------------------------------------------------------------------------
_de(
    """Grade a file of answers (CSV, TSV or JSON Lines) against SHEET.

    Columns student, exercise, answer (names configurable). Every input row appears in the
    report with a status (graded, unparseable, unknown-exercise, unknown-student,
    malformed-row, blank). A CSV report gets REPORT.students.csv and REPORT.items.csv next to
    it. Exit status 0 when the run completed, 2 when it could not be done.

    \b
    Example:
        cgtutor grade answers.csv --sheet exercises/slides.toml --out report.csv
    """,
    """Eine Datei mit Antworten (CSV, TSV oder JSON Lines) gegen BLATT bewerten.

    Spalten student, exercise, answer (Namen einstellbar). Jede Eingabezeile steht im Bericht
    mit einem Status (graded, unparseable, unknown-exercise, unknown-student, malformed-row,
    blank). Ein CSV-Bericht bekommt BERICHT.students.csv und BERICHT.items.csv daneben.
    Exit-Status 0, wenn der Lauf vollständig war, 2, wenn er nicht ausgeführt werden konnte.

    \b
    Beispiel:
        cgtutor grade answers.csv --sheet exercises/slides.toml --out report.csv
    """,
)
_de(
    "The exercise sheet (TOML) the answers belong to, or a shipped one (slides).",
    "Das Übungsblatt (TOML), zu dem die Antworten gehören, oder ein mitgeliefertes (slides).",
)
_de(
    "Report file (written atomically). Without it the rows go to stdout.",
    "Berichtsdatei (atomar geschrieben). Ohne sie gehen die Zeilen auf die Standardausgabe.",
)
_de(
    "Report format (default: json for a .json report, else csv).",
    "Berichtsformat (Vorgabe: json für einen .json-Bericht, sonst csv).",
)
_de("Worker processes (0: one per CPU).", "Arbeitsprozesse (0: einer je CPU).")
_de(
    "Worker processes that draw the variants of a roster (0: one per CPU).",
    "Arbeitsprozesse, die die Varianten einer Teilnehmerliste erzeugen (0: einer je CPU).",
)
_de("Header name (JSON key) of the student id.", "Spaltenname (JSON-Schlüssel) der Kennung.")
_de(
    "Header name (JSON key) of the exercise id.",
    "Spaltenname (JSON-Schlüssel) der Aufgabe.",
)
_de("Header name (JSON key) of the answer.", "Spaltenname (JSON-Schlüssel) der Antwort.")
_de(
    "Encoding of ANSWERS (default: UTF-8, else Windows-1252, detected per file).",
    "Zeichenkodierung von ANTWORTEN (Vorgabe: UTF-8, sonst Windows-1252, je Datei erkannt).",
)
_de(
    "CSV delimiter (default: detected from the header line; \\t for a tab).",
    "CSV-Trennzeichen (Vorgabe: aus der Kopfzeile erkannt; \\t für einen Tabulator).",
)
_de(
    "Language of the feedback (default: the sheet's).",
    "Sprache der Rückmeldungen (Vorgabe: die des Blatts).",
)
_de(
    "Overwrite an existing report and its side files (a symlink is written through).",
    "Einen vorhandenen Bericht und seine Nebendateien überschreiben (durch einen symbolischen "
    "Link hindurch).",
)
_de("Print a summary table.", "Eine Übersichtstabelle ausgeben.")
_de(
    "How a CSV report is written: en (',' and a decimal point, the default) or de (';' and a "
    "decimal comma, with a UTF-8 byte-order mark: what a German spreadsheet opens).",
    "Wie ein CSV-Bericht geschrieben wird: en („,“ und ein Dezimalpunkt, die Vorgabe) oder de "
    "(„;“ und ein Dezimalkomma, mit UTF-8-Byte-Order-Mark: was eine deutsche Tabellenkalkulation "
    "öffnet).",
)

# --- gl, bench ------------------------------------------------------------------------------
_de(
    """Render REF with the local OpenGL (Mesa llvmpipe) and show it beside the answer key.

    Needs the optional extra: pip install 'cgtutor[gl]' (and Mesa's EGL driver).

    \b
    Example:
        cgtutor gl slides#schattierung
    """,
    """AUFGABE mit dem lokalen OpenGL (Mesa llvmpipe) rendern und neben dem Lösungsschlüssel
    zeigen.

    Braucht das optionale Extra: pip install 'cgtutor[gl]' (und Mesas EGL-Treiber).

    \b
    Beispiel:
        cgtutor gl slides#schattierung
    """,
)
_de(
    """Time every kernel and method and measure its error against exact results.

    Kernels: lighting (diffuse, specular, full Phong), barycentric coordinates, texel
    selection, bilinear sampling, mip-maps, pixel coverage, answer checking. Methods:
    exact, float64 robust (the default path), float64 textbook, float32. Also times what a
    scene does not need, batched Phong and the start-up of the commands.

    \b
    Example:
        cgtutor bench --quick --kernel barycentric --kernel coverage
    """,
    """Jeden Kernel und jedes Verfahren messen: Laufzeit und Fehler gegen exakte Ergebnisse.

    Kernel: Beleuchtung (diffus, spiegelnd, das ganze Phong-Modell), baryzentrische
    Koordinaten, Texelwahl, bilineares Filtern, Mip-Maps, Pixelüberdeckung, Prüfen von
    Antworten. Verfahren: exakt, float64 robust (der Standardweg), float64 nach Lehrbuch,
    float32. Misst außerdem, was eine Szene nicht braucht, Phong im Stapel und den Start der
    Befehle.

    \b
    Beispiel:
        cgtutor bench --quick --kernel barycentric --kernel coverage
    """,
)
_de("Smaller batches (under 30 s).", "Kleinere Stapel (unter 30 s).")
_de("Print every figure as JSON.", "Jede Zahl als JSON ausgeben.")
_de("Only these kernels (repeatable).", "Nur diese Kernel (wiederholbar).")


# --- notes of the library (grade, sheet --roster) ------------------------------------------
#: The library's notes (English, also in the JSON results) → German, as patterns.
NOTES_DE: list[tuple[str, str]] = [
    (
        r"(?P<f>.+) is not UTF-8; read as Windows-1252 \(cp1252\)",
        "{f} ist kein UTF-8; als Windows-1252 (cp1252) gelesen",
    ),
    (
        r"(?P<f>.+) is UTF-8 with some bytes that are not; those rows are reported as "
        r"malformed-row",
        "{f} ist UTF-8 mit einigen Bytes, die es nicht sind; diese Zeilen erscheinen als "
        "malformed-row im Bericht",
    ),
    (
        r"the student id (?P<s>.+) \((?P<a>.+)\) was also written as (?P<o>.+): the same "
        r"letters in another Unicode form \(composed or decomposed\); counted as one student "
        r"\(ids are compared after NFC normalisation\)",
        "Die Kennung {s} ({a}) kommt auch als {o} vor: dieselben Buchstaben in einer anderen "
        "Unicode-Form (zusammengesetzt oder zerlegt); als eine Person gezählt (Kennungen "
        "werden nach NFC-Normalisierung verglichen)",
    ),
    (
        r"(?P<n>\d+) times? a student answered one exercise in several rows; counted: the "
        r"(?P<w>last|first|best) row \(sheet setting repeated_answers = \"(?P<r>[a-z]+)\"; the "
        r"students file lists the rows per exercise\)\.",
        "{n_de} hat jemand eine Aufgabe in mehreren Zeilen beantwortet; gezählt wurde {w_de} "
        "(Einstellung des Blatts: repeated_answers = „{r}“; die Datei der Studierenden führt die "
        "Zeilen je Aufgabe auf).",
    ),
]

#: Words the patterns above fill in: the German of a captured group (``n`` → ``n_de``).
_NOTE_WORDS: dict[str, Any] = {
    "w": {"last": "die letzte Zeile", "first": "die erste Zeile", "best": "die beste Zeile"}.get,
    "n": lambda n: "Einmal" if n == "1" else f"{n}-mal",
}


def note_de(note: str) -> str:
    """The German twin of a note of the library (the note itself when none is written)."""
    import re

    for pattern, german in NOTES_DE:
        m = re.fullmatch(pattern, note, flags=re.S)
        if m:
            groups = m.groupdict()
            extra = {f"{k}_de": f(groups[k]) for k, f in _NOTE_WORDS.items() if k in groups}
            return german.format(**groups, **extra)
    return note
