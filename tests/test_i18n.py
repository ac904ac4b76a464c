"""The frame in the reader's language: help texts, click's messages and the error lines are
German by default and English with ``--lang en`` or ``CGTUTOR_LANG=en`` (issue 24)."""

from __future__ import annotations

import re

import click
import pytest

from cgtutor.cli import cli, i18n


def _commands() -> list[tuple[str, click.Command]]:
    ctx = click.Context(cli)
    return [("", cli)] + [(n, cli.get_command(ctx, n)) for n in cli.list_commands(ctx)]


def _english_texts(cmd: click.Command) -> list[str]:
    saved = cmd.__dict__.get("_cgtutor_english")
    if saved:
        texts = [saved["help"], *saved["params"]]
    else:
        texts = [cmd.help, *(getattr(p, "help", None) for p in cmd.params)]
    return [t for t in texts if t]


@pytest.mark.parametrize(
    ("name", "cmd"), _commands(), ids=lambda x: x if isinstance(x, str) else ""
)
def test_every_help_text_has_a_german_twin(name, cmd):
    missing = [t for t in _english_texts(cmd) if i18n.key(t) not in i18n.HELP_DE]
    assert not missing, f"cgtutor {name}: no German in cgtutor/cli/i18n.py for {missing}"


@pytest.mark.parametrize(
    ("name", "cmd"), _commands(), ids=lambda x: x if isinstance(x, str) else ""
)
def test_every_placeholder_has_a_german_twin(name, cmd):
    saved = cmd.__dict__.get("_cgtutor_english")  # localized: the English ones are kept
    english = saved["metavars"] if saved else [i18n.english_metavar(p) for p in cmd.params]
    shown = [m for m in english if m is not None]
    assert shown or name in ("", "list", "bench"), name  # the commands take placeholders
    missing = [m for m in shown if m not in i18n.METAVARS_DE]
    assert not missing, f"cgtutor {name}: no German in METAVARS_DE for {missing}"


#: English placeholders that are no German words: none of them is left in a German help.
ENGLISH_PLACEHOLDERS = re.compile(
    r"\b(REF|ANSWERS?|KIND|SHEET|FILE|WHAT|REPORT|VALUES|COUNT|SEED|INTEGER|FLOAT|"
    r"DIRECTORY|PATH|OPTIONS|COMMAND|ARGS)\b"
)


def test_no_english_placeholder_in_a_german_help(run, monkeypatch):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    assert ENGLISH_PLACEHOLDERS.search("Usage: cgtutor check [OPTIONS] REF ANSWER...")
    for name, _ in _commands():
        args = [name, "--help"] if name else ["--help"]
        de = run(*args).output
        assert not ENGLISH_PLACEHOLDERS.findall(de.replace("cgtutor-secret", "")), (name, de)
        en = run(*args, "--lang", "en").output
        assert en.startswith(f"Usage: cgtutor {name}".rstrip() + " [OPTIONS]"), (name, en)


def test_help_is_german_by_default_and_english_on_request(run, monkeypatch):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    de = run("--help")
    assert de.exit_code == 0
    assert de.output.startswith("Aufruf: cgtutor [OPTIONEN] BEFEHL [ARGUMENTE]...")
    assert "Diese Hilfe zeigen und beenden." in de.output and "Befehle:" in de.output
    en = run("--lang", "en", "--help")
    assert en.output.startswith("Usage: cgtutor [OPTIONS] COMMAND [ARGS]...")
    assert "Show this message and exit." in en.output and "Commands:" in en.output
    monkeypatch.setenv("CGTUTOR_LANG", "en")
    assert run("--help").output == en.output
    assert run("--lang", "de", "--help").output == de.output  # --lang wins over the variable


def test_check_help_and_click_errors_follow_the_language(run, monkeypatch):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    de = run("check", "--help")
    assert de.output.startswith("Aufruf: cgtutor check [OPTIONEN] AUFGABE ANTWORT...\n")
    assert "Die Antwort ANTWORT zur Aufgabe AUFGABE prüfen." in de.output
    assert "Das Urteil als JSON ausgeben." in de.output
    for option in ("--step SCHRITT ", "--given SCHRITT=WERTE ", "--secret DATEI "):
        assert option in de.output, option
    en = run("check", "--help", "--lang", "en")
    assert en.output.startswith("Usage: cgtutor check [OPTIONS] REF ANSWER...\n")
    assert "Check ANSWER to the exercise REF." in en.output
    for option in ("--step NAME ", "--given NAME=VALUES ", "--secret FILE "):
        assert option in en.output, option
    assert run("check", "--help").output == de.output  # after English, German again
    missing = run("check")
    assert missing.exit_code == 2
    assert missing.stderr.splitlines()[-1] == "Fehler: Es fehlt das Argument „AUFGABE“."
    assert "Hilfe: „cgtutor check --help“." in missing.stderr
    monkeypatch.setenv("CGTUTOR_LANG", "en")
    assert run("check").stderr.splitlines()[-1] == "Error: Missing argument 'REF'."


def test_an_unknown_kind_is_named_in_the_language(run, monkeypatch):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    de = run("check", "nix@1", "1")
    assert de.exit_code == 2
    assert de.stderr.startswith("Fehler: Eine Aufgabenart „nix“ gibt es nicht; bekannt sind: ")
    en = run("check", "nix@1", "1", "--lang", "en")
    assert en.stderr.startswith("Error: unknown exercise kind 'nix'; known kinds: ")


def test_the_variable_sets_the_exercise_language_too(run, monkeypatch):
    monkeypatch.setenv("CGTUTOR_LANG", "en")
    assert (
        run("show", "slides#mipmap").output == run("show", "slides#mipmap", "--lang", "en").output
    )
    monkeypatch.delenv("CGTUTOR_LANG")
    assert (
        run("show", "slides#mipmap").output != run("show", "slides#mipmap", "--lang", "en").output
    )


# --- every frame message has a German twin ------------------------------------------------
#: The frame: the command line, the errors, the files written, grading, sheets, the tutor,
#: the exports' frame words and the kinds' errors (their sheet errors: test_sheet_errors_de.py).
FRAME = ["cgtutor/cli", "cgtutor/grading", "cgtutor/sheets", "cgtutor/tutor", "cgtutor/outputs",
         "cgtutor/kinds", "cgtutor/errors.py", "cgtutor/fsutil.py", "cgtutor/i18n.py"]  # fmt: skip
#: Files whose person-facing literals stay English, and why (none now: ``cgtutor bench``
#: draws its tables in the frame's language too, quoting the functions it measures).
ENGLISH_ONLY: set[str] = set()


def _error_classes() -> set[str]:
    import importlib
    import pkgutil

    import cgtutor
    from cgtutor.errors import CgtutorError

    for m in pkgutil.walk_packages(cgtutor.__path__, "cgtutor."):
        if not m.name.endswith("__main__"):
            importlib.import_module(m.name)

    def subs(c: type) -> set[type]:
        return {c}.union(*(subs(s) for s in c.__subclasses__()))

    return {c.__name__ for c in subs(CgtutorError)} | {"UsageError", "BadParameter"}


def _untranslated() -> list[str]:
    """Every ``raise SomeError("literal" …)`` of a cgtutor or click error without a German
    twin (``message_de=``, ``.with_german(…)``, a ``tr(de=…, en=…)`` argument, or a
    ``detail_de`` as UnreadableFileError's third argument), and every ``echo``/``print``/
    rich ``Table(title=…)``/``add_column`` of an English literal, in the frame's files."""
    import ast
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    names = _error_classes()
    files = [p for f in FRAME for p in sorted((root / f).rglob("*.py")) or [root / f]]

    def name(f: ast.expr) -> str | None:
        return f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)

    def literal(a: ast.expr) -> str | None:
        if isinstance(a, ast.Constant) and isinstance(a.value, str):
            return a.value
        if isinstance(a, ast.JoinedStr):
            return "".join(v.value for v in a.values if isinstance(v, ast.Constant))
        return None

    bad = []
    for p in files:
        rel = p.relative_to(root).as_posix()
        if rel in ENGLISH_ONLY:
            continue
        for node in ast.walk(ast.parse(p.read_text("utf-8"))):
            if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call):
                c = node.exc
                n = name(c.func)
                if n == "with_german" or n not in names:
                    continue
                if any(k.arg in ("message_de", "detail_de") for k in c.keywords):
                    continue
                if n == "UnreadableFileError" and len(c.args) >= 3:
                    continue
                if any(literal(a) for a in c.args):
                    bad.append(f"{rel}:{node.lineno}: raise {n}(…) without a German twin")
            elif isinstance(node, ast.Call) and node.args:
                n = name(node.func)
                first = literal(node.args[0])
                shown = n in ("echo", "print", "add_column") or (
                    n == "Table" and any(k.arg == "title" for k in node.keywords)
                )
                if shown and first and re.search(r"[A-Za-z]{3,}", first):
                    bad.append(f"{rel}:{node.lineno}: {n}({first[:40]!r}) shows English text")
                for k in node.keywords:
                    t = literal(k.value)
                    if n == "Table" and k.arg == "title" and t and re.search(r"[A-Za-z]{3}", t):
                        bad.append(f"{rel}:{node.lineno}: Table(title={t[:40]!r}) is English")
    return bad


def test_every_frame_message_has_a_german_twin():
    bad = _untranslated()
    assert not bad, "\n".join(bad)


def test_a_step_error_is_one_language_per_line(run, monkeypatch):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    de = run("check", "slides#diffus", "1 1 1", "--step", "foo")
    assert de.exit_code == 2
    assert de.stderr == (
        "Fehler: Die Lösung hat keinen Schritt „foo“; mögliche Schritte: L, NL, diff.\n"
    )
    en = run("check", "slides#diffus", "1 1 1", "--step", "foo", "--lang", "en")
    assert en.stderr == "Error: The solution has no step 'foo'; its steps: L, NL, diff.\n"


def test_a_bad_reference_is_named_in_the_language(run, monkeypatch):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    de = run("show", "slides")
    assert de.stderr.startswith("Fehler: „slides“ ist keine Aufgabenangabe: Schreiben Sie ")
    assert run("show", "slides", "--lang", "en").stderr.startswith(
        "Error: 'slides' is not an exercise reference: use FILE#ID"
    )
    de = run("show", "nix@x")
    assert de.stderr.startswith("Fehler: „nix@x“: Der Startwert muss eine ganze Zahl von 0 bis ")


def test_grade_summary_report_and_notices_follow_the_language(run, monkeypatch, tmp_path):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    answers = tmp_path / "a.csv"
    # anna answers diffus twice (a repeated row), the last row has no student (malformed)
    answers.write_text(
        "student,exercise,answer\nanna,diffus,1 1 1\nanna,diffus,0 0 0\n,diffus,1\n", "utf-8"
    )
    de = run("grade", str(answers), "--sheet", "slides", "-o", str(tmp_path / "r.csv"))
    assert de.exit_code == 0, de.stderr
    for word in (
        "Status",
        "Zeilen",
        "bewertet",
        "fehlerhafte Zeile",
        "Urteil: falsch",
        "Studierende",
        "Mittelwert der Punkte (bewertet)",
        "0,000",
        "geschrieben: ",
    ):
        assert word in de.output, word  # fmt: skip
    assert "Hinweis: Einmal hat jemand eine Aufgabe in mehreren Zeilen beantwortet; gezählt " \
        "wurde die letzte Zeile" in de.stderr  # fmt: skip
    report = (tmp_path / "r.csv").read_text("utf-8")
    assert report.splitlines()[0].startswith("line,student,exercise,answer,status")  # codes
    assert report.splitlines()[-1].endswith(",malformed-row,,,,fehlerhafte Zeile: keine "
                                            "Studierenden-ID")  # fmt: skip
    en = run("grade", str(answers), "--sheet", "slides", "-o", str(tmp_path / "r.csv"),
             "--force", "--lang", "en")  # fmt: skip
    assert "mean score (graded)" in en.output and "0.000" in en.output and "wrote " in en.output
    assert "Note: 1 time a student answered one exercise in several rows" in en.stderr
    assert (
        (tmp_path / "r.csv")
        .read_text("utf-8")
        .splitlines()[-1]
        .endswith(",malformed-row,,,,malformed row: no student")
    )


def test_every_malformed_row_message_has_german():
    from cgtutor.grading.reader import malformed_de

    cases = {
        "malformed row: 4 fields, the header has 3 (an unquoted delimiter or decimal comma in "
        "a field?)": "fehlerhafte Zeile: 4 Felder, die Kopfzeile hat 3 (ein Trennzeichen oder "
        "Dezimalkomma ohne Anführungszeichen in einem Feld?)",
        "malformed row: line 7 is longer than 1,000,000 characters (2,500,000); it was "
        "skipped": "fehlerhafte Zeile: Zeile 7 ist länger als 1\u00a0000\u00a0000 Zeichen "
        "(2\u00a0500\u00a0000); sie wurde übersprungen",
        "malformed row: no 'answer' field": "fehlerhafte Zeile: kein Feld „answer“",
        "malformed row: not UTF-8": "fehlerhafte Zeile: kein UTF-8",
    }
    for en, de in cases.items():
        assert malformed_de(en) == de


def test_gl_cells_use_german_number_punctuation():
    from cgtutor.i18n import german_numbers

    assert german_numbers("0,75 ≈ 0.750000") == "0,75 ≈ 0,750000"  # review 7.17
    assert german_numbers("71.6000") == "71,6000"
    assert german_numbers("(24, 47)") == "(24; 47)"  # review 9.17
    assert german_numbers("GL_REPEAT s=1.1") == "GL_REPEAT s=1,1"  # review 6.6
    assert german_numbers("level 1 (8-bit, model)") == "level 1 (8-bit, model)"  # words stay


def test_roster_errors_are_german(tmp_path):
    from cgtutor.outputs.problemsets import read_roster

    roster = tmp_path / "r.csv"
    roster.write_text("student\nanna\nanna\n", "utf-8")
    with pytest.raises(Exception) as info:
        read_roster(roster)
    assert info.value.localized("de") == (
        f"{roster}: Zeile 3: Die Studierenden-ID „anna“ steht schon in Zeile 2."
    )
    assert str(info.value) == f"{roster}: line 3: the student id 'anna' is already on line 2."
