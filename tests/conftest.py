"""Shared fixtures.

``run`` runs the command line in process: the real entry point :func:`cgtutor.cli.main`
with its error handling, under click's :class:`~click.testing.CliRunner` isolation (the
standard streams are captured, ``input`` is the standard input). It returns a
:class:`Result`. Test modules take it as a fixture (``def test_x(run): ...``) instead of
importing it, so that both ``pytest`` and ``python -m pytest`` collect them (``tests`` is
not a package).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import pytest
from click.testing import CliRunner

from cgtutor.cli import main


@dataclass
class Result:
    """How one in-process run of the command line ended."""

    exit_code: int
    stdout: str
    stderr: str
    output: str  # stdout and stderr interleaved, as a person sees them


def run_cli(*args: str, input: str | None = None) -> Result:
    """Run the real entry point ``main`` in process, with its error handling."""
    runner = CliRunner()
    with runner.isolation(input=input) as streams:
        try:
            main(list(args))
            code = 0
        except SystemExit as e:
            # sys.exit() / sys.exit(None) is success; any other non-int (a message) is 1.
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    out, err, both = (s.getvalue().decode("utf-8") for s in streams)
    return Result(code, out, err, both)


@pytest.fixture(scope="session")
def run() -> Callable[..., Result]:
    """The in-process command line: ``run("check", "slides#mipmap", "1 2 3")``.

    Session-scoped: the runner keeps no state between calls, and a session fixture is
    allowed in hypothesis' ``@given`` tests (a function-scoped one is not).
    """
    return run_cli
