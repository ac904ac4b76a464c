"""The project's own checks: ruff (lint and format) and mypy pass, and CI runs the README's
test command."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _tool(name: str) -> list[str]:
    """The tool as `python -m NAME` of this interpreter: found whatever PATH says, and a
    missing tool fails loudly (never a skip)."""
    probe = subprocess.run([sys.executable, "-m", name, "--version"], capture_output=True)
    assert probe.returncode == 0, f"{name} is not installed here (pip install -e '.[test]')"
    return [sys.executable, "-m", name]


def test_ruff_lint_passes():
    subprocess.run([*_tool("ruff"), "check", "cgtutor", "tests"], cwd=ROOT, check=True)


def test_ruff_format_is_clean():
    subprocess.run([*_tool("ruff"), "format", "--check", "cgtutor", "tests"], cwd=ROOT, check=True)


def test_mypy_passes():
    subprocess.run([*_tool("mypy")], cwd=ROOT, check=True)


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text("utf-8")
    blocks = re.findall(r"```bash\n(.*?)\n```", readme, flags=re.S)
    test_cmd = blocks[1].strip()
    assert "pytest" in test_cmd
    assert test_cmd in (ROOT / ".ci" / "run").read_text("utf-8")


def test_no_text_is_evaluated():
    # Nothing in the package evaluates text: no eval/exec, no sympify/parse_expr.
    pattern = re.compile(r"\b(eval|exec)\(|sympify\(|parse_expr\(")
    hits = []
    for path in (ROOT / "cgtutor").rglob("*.py"):
        for n, line in enumerate(path.read_text("utf-8").splitlines(), 1):
            code = line.split("#", 1)[0]
            if pattern.search(code) and "benchmark baseline" not in line:
                hits.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not hits, hits


def test_test_tools_are_pinned_exactly_and_installed_as_pinned():
    # The test extra pins every tool exactly, and what runs is what the pin says: a newer
    # release elsewhere cannot change what `pip install -e '.[test]'` checks with.
    import tomllib
    from importlib.metadata import version

    extra = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"][
        "optional-dependencies"
    ]["test"]
    pins = dict(req.split("==") for req in extra)
    assert len(pins) == len(extra), f"every test requirement is an exact pin: {extra}"
    assert {"pytest", "ruff", "mypy", "hypothesis"} <= pins.keys()
    for name, pinned in pins.items():
        assert version(name) == pinned, f"{name} {version(name)} installed, {pinned} pinned"


def test_runtime_dependencies_have_an_upper_bound():
    import tomllib

    deps = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"]["dependencies"]
    assert deps and all("<" in d for d in deps), deps
