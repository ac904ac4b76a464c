"""The documentation tells the truth about the code: every module path and name it mentions
exists, its Python examples run (doctest), and its links point at files that exist."""

from __future__ import annotations

import doctest
import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = sorted([ROOT / "README.md", ROOT / "CONTRIBUTING.md", *(ROOT / "docs").glob("*.md")])
DOTTED = re.compile(r"(?<![\w/.])cgtutor(?:\.[A-Za-z_][A-Za-z0-9_]*)+")
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


def resolves(dotted: str) -> bool:
    """True when ``dotted`` is a module, or an attribute reached from the longest module."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        try:
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return False
        return True
    return False


@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_every_module_path_and_name_exists(page: Path) -> None:
    text = page.read_text("utf-8")
    missing = sorted({d for d in DOTTED.findall(text) if not resolves(d.rstrip("."))})
    assert not missing, f"{page.name} names what the code does not have: {missing}"


@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_links_point_at_files_that_exist(page: Path) -> None:
    text = page.read_text("utf-8")
    broken = [
        link
        for link in LINK.findall(text)
        if "://" not in link and not (page.parent / link).exists()
    ]
    assert not broken, f"{page.name} links to missing files: {broken}"


def test_python_api_examples_run() -> None:
    page = ROOT / "docs" / "python-api.md"
    result = doctest.testfile(str(page), module_relative=False, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0, "the API page should show runnable examples"
    assert result.failed == 0


def test_resolves_tells_missing_names_apart() -> None:
    assert resolves("cgtutor.answers.parse_answer")
    assert resolves("cgtutor.math.lighting")
    assert not resolves("cgtutor.answers.no_such_function")
    assert not resolves("cgtutor.no_such_module")


TRANSCRIPT = re.compile(r"```text\n\$ printf '([^']*)' \| cgtutor (practice[^\n]*)\n(.*?)```", re.S)


def _transcripts() -> list[tuple[str, str, str]]:
    return TRANSCRIPT.findall((ROOT / "README.md").read_text("utf-8"))


def test_the_readme_shows_practice_in_german_and_english() -> None:
    found = _transcripts()
    assert len(found) >= 2
    assert any("--lang en" in cmd for _, cmd, _ in found)
    assert any("--lang" not in cmd for _, cmd, _ in found)  # German, the default


@pytest.mark.parametrize("case", range(2))
def test_readme_practice_transcripts_replay(case: int, run, monkeypatch) -> None:
    """Each transcript is what its command prints: its lines appear in the output in order
    (``⋮`` stands for lines left out)."""
    import shlex

    typed, cmd, shown = _transcripts()[case]
    monkeypatch.setenv("COLUMNS", "80")
    res = run(*shlex.split(cmd), input=typed.encode().decode("unicode_escape"))
    assert res.exit_code == 0, res.output
    out = [line.rstrip() for line in res.output.splitlines()]
    at = 0
    for line in shown.splitlines():
        if line == "⋮":
            continue
        while at < len(out) and out[at] != line.rstrip():
            at += 1
        assert at < len(out), f"README line not in the output (in order): {line!r}"
        at += 1


def test_the_architecture_names_every_module_and_only_real_ones() -> None:
    """docs/architecture.md's layout table names every module of the package by its path
    (``kinds/lighting/_codes.py``), and every path it names is a module."""
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    layout = text[text.index("## Layout") : text.index("Beside the package:")]
    named = set(re.findall(r"`((?:[a-z0-9_]+/)*[a-z0-9_]+\.py)`", layout))
    modules = {str(p.relative_to(ROOT / "cgtutor")) for p in (ROOT / "cgtutor").rglob("*.py")}
    missing = sorted(m for m in modules if m not in named and not m.endswith("/__init__.py"))
    assert not missing, f"docs/architecture.md does not name: {missing}"
    assert named <= modules, f"docs/architecture.md names no such module: {sorted(named - modules)}"
