# pre-commit hooks that run the project's own checks (as tests/test_tooling.py does), with the
# tools the `[test]` extra installs (pip install -e '.[test]'): local hooks, nothing is
# downloaded, so they work offline. Install with `pre-commit install` (pre-commit itself is
# not a dependency of the project).
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff (lint)
        entry: python -m ruff check --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: ruff-format
        name: ruff format
        entry: python -m ruff format --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: mypy
        name: mypy
        # The files to check come from pyproject.toml ([tool.mypy] files = ["cgtutor"]):
        # mypy checks the whole package at once, not the staged files one by one.
        entry: python -m mypy
        language: system
        types_or: [python, pyi]
        pass_filenames: false
        require_serial: true
