"""The project's own checks: ruff (lint and format) and mypy pass, and CI runs the README's
test command."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tool(name: str) -> list[str]:
    exe = shutil.which(name)
    if exe is None:
        pytest.skip(f"{name} is not installed (pip install -e '.[test]')")
    return [exe]


def test_ruff_lint_passes():
    subprocess.run([*_tool("ruff"), "check", "cgtutor", "tests"], cwd=ROOT, check=True)


def test_ruff_format_is_clean():
    subprocess.run([*_tool("ruff"), "format", "--check", "cgtutor", "tests"], cwd=ROOT, check=True)


def test_mypy_passes():
    subprocess.run([sys.executable, "-m", "mypy"], cwd=ROOT, check=True)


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
