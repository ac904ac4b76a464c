"""The frame in the reader's language: help texts, click's messages and the error lines are
German by default and English with ``--lang en`` or ``CGTUTOR_LANG=en`` (issue 24)."""

from __future__ import annotations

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
    assert "Die Antwort ANSWER zur Aufgabe REF prüfen." in de.output
    assert "Das Urteil als JSON ausgeben." in de.output
    en = run("check", "--help", "--lang", "en")
    assert "Check ANSWER to the exercise REF." in en.output
    missing = run("check")
    assert missing.exit_code == 2
    assert missing.stderr.splitlines()[-1] == "Fehler: Es fehlt das Argument 'REF'."
    assert "Hilfe: 'cgtutor check --help'." in missing.stderr
    monkeypatch.setenv("CGTUTOR_LANG", "en")
    assert run("check").stderr.splitlines()[-1] == "Error: Missing argument 'REF'."


def test_an_unknown_kind_is_named_in_the_language(run, monkeypatch):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    de = run("check", "nix@1", "1")
    assert de.exit_code == 2
    assert de.stderr.startswith("Fehler: Eine Aufgabenart 'nix' gibt es nicht; bekannt sind: ")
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
