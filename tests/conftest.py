"""Shared fixtures.

``run`` runs the command line in process: the real entry point :func:`cgtutor.cli.main`
with its error handling, under click's :class:`~click.testing.CliRunner` isolation (the
standard streams are captured, ``input`` is the standard input). It returns a
:class:`Result`. Test modules take it as a fixture (``def test_x(run): ...``) instead of
importing it, so that both ``pytest`` and ``python -m pytest`` collect them (``tests`` is
not a package).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import pytest
from click.testing import CliRunner

from cgtutor.cli import main

#: The test depth: "quick" (the default: every code path, in minutes) or "full" (also the
#: heavy volumes, marked ``full``: 1,000 seeds per kind, 18,000 GIFT questions, 1M rows).
#: ``python -m pytest --depth full`` or CGTUTOR_TEST_DEPTH=full; .ci/run runs both.
DEPTHS = ("quick", "full")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--depth",
        choices=DEPTHS,
        default=None,
        help="quick (default): every code path; full: also the heavy volumes (marker full)",
    )


def test_depth(config: pytest.Config) -> str:
    import os

    depth = config.getoption("--depth") or os.environ.get("CGTUTOR_TEST_DEPTH") or "quick"
    if depth not in DEPTHS:
        raise pytest.UsageError(f"CGTUTOR_TEST_DEPTH must be one of {DEPTHS}, not {depth!r}")
    return depth


test_depth.__test__ = False  # type: ignore[attr-defined]  # a helper, not a test


def pytest_configure(config: pytest.Config) -> None:
    import os

    # Test modules read the depth at import (to size their seed sets): CGTUTOR_TEST_DEPTH.
    os.environ["CGTUTOR_TEST_DEPTH"] = test_depth(config)
    # xdist's loadgroup would hand out the groups with the most tests first, and a long
    # test of its own (the million rows) last: keep the order _FIRST gives instead
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False


#: The longest tests (the full depth's: about a minute down to 10 s each on the 2-core
#: machine; then the pdflatex compiles of many documents, 10–30 s), run first; a kind's group
#: follows its first test. The rest keep their order.
_FIRST = {
    name: rank
    for rank, name in enumerate(
        (
            "test_fault_injection_over_a_million_rows",
            "test_gift_of_1000_variants_per_kind_parses",
            "test_targets_on_200_seeds",
            "test_answer_cache_memory_with_many_long_distinct_answers",
            "test_latex_roster_of_30_compiles_with_every_name",
            "test_no_line_runs_into_the_margin",
        )
    )
}


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    # The volume tests of one kind run in one worker under ``-n 2 --dist loadgroup`` (the
    # full depth's command): they sweep the same 1,000 seeds, drawn once (tests/generated.py).
    from cgtutor.kinds import kind_names

    kinds = set(kind_names())
    for item in items:
        if "full" in item.keywords or "volume" in item.keywords:
            spec = getattr(item, "callspec", None)
            params = spec.params if spec is not None else {}
            kind = next((v for v in params.values() if isinstance(v, str) and v in kinds), None)
            if kind is not None:
                item.add_marker(pytest.mark.xdist_group(f"kind-{kind}"))
    # the longest first, so that no worker is left alone with one at the end: xdist hands
    # out tests (and groups) in this order
    items.sort(key=lambda item: _FIRST.get(getattr(item, "originalname", ""), len(_FIRST)))
    if test_depth(config) == "full":
        return
    skip = pytest.mark.skip(reason="heavy volume: runs with --depth full (.ci/run does)")
    for item in items:
        if "full" in item.keywords:
            item.add_marker(skip)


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


def check_named(kind: Any, params: Any, mis: Any, lang: str = "en") -> Any:
    """Check the answer of the named mistake ``mis`` and assert that it is named: alone (its
    code, its message) where no other named mistake or null answer of the variant gives the
    same answer; else among the candidates with every one that does, and a null answer's
    code (no credit) first where one is among them. Returns the CheckResult."""
    from cgtutor.kinds.base import Verdict, values_match

    exp = kind.expected(params)
    text = exp.text_for(mis.values, lang)
    given = kind.parse(params, text, exp=exp, lang=lang).values
    tol = exp.tolerance
    # the null answers as grading reads them (null_evidence: a kind may add its own, such as
    # a draw question's texture copied)
    evidence = kind.null_evidence(params, exp)[0]
    nulls = [z.code for z in evidence if values_match(given, z.values, tol)]
    hits = [m.code for m in kind.misconceptions(params) if values_match(given, m.values, tol)]
    if hits:  # a constant that a named mistake gives is named as that mistake (grade_values)
        nulls = [c for c in nulls if c != "constant"]
    res = kind.check(params, text, lang)
    assert res.verdict is not Verdict.CORRECT, (mis, res)
    assert mis.code in hits, (mis, text, hits)
    assert res.candidates == tuple(dict.fromkeys([*nulls, *hits])), (mis, text, res)
    assert res.code == (nulls or hits)[0], (mis, res)
    if len(res.candidates) == 1:
        assert res.feedback == kind.message(mis.code, lang), (mis, res)
    return res


@pytest.fixture(scope="session")
def pdflatex() -> Callable[..., Any]:
    """``pdflatex(folder, name, doc, timeout=120)``: writes ``doc`` to ``folder/name.tex`` and
    compiles it there (no shell escape, stopping at the first error), returning the finished
    process; the log and PDF are ``folder/name.log`` and ``.pdf``. For the tests that compile
    the LaTeX exports (marker ``tex``). Where pdflatex is not installed they skip; with
    ``CI=true`` they fail instead, since .ci/run installs TeX Live (``.ci/install-tex``) for
    them and a skip would prove nothing."""
    import os
    import shutil
    import subprocess
    from pathlib import Path

    path = shutil.which("pdflatex")
    if path is None:
        if os.environ.get("CI") == "true":
            pytest.fail("pdflatex is not installed (CI=true: run .ci/install-tex first)")
        pytest.skip("pdflatex is not installed (.ci/install-tex installs it)")

    def compile_tex(
        folder: Path, name: str, doc: str, timeout: int = 120
    ) -> subprocess.CompletedProcess[str]:
        (folder / f"{name}.tex").write_text(doc, encoding="utf-8")
        cmd = [path, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", name]
        return subprocess.run(cmd, cwd=folder, capture_output=True, text=True, errors="replace",
                              timeout=timeout, check=False)  # fmt: skip

    return compile_tex


@pytest.fixture(scope="session")
def named() -> Callable[..., Any]:
    """:func:`check_named`: ``named(KIND, params, misconception)``."""
    return check_named


@pytest.fixture
def english(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """The frame and the exercises in English (``CGTUTOR_LANG=en``), for a test that states
    an English message; German, the default, is tested in tests/test_i18n.py. (``main``
    reads the variable; a command invoked through click directly reads the frame's state.)"""
    from cgtutor.cli import i18n

    monkeypatch.setenv("CGTUTOR_LANG", "en")
    i18n.install("en", "en")
    yield
    i18n.install("de", None)
