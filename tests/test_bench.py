"""cgtutor bench: the JSON report has every kernel and method with finite numbers."""

from __future__ import annotations

import json
import math
from typing import Any

from click.testing import CliRunner

from cgtutor.bench import kernels
from cgtutor.bench.report import headline_error, pareto
from cgtutor.bench.startup import startup_commands
from cgtutor.cli import cli
from cgtutor.cli.bench import plot


def _numbers(x: Any) -> list[float]:
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return []
    if isinstance(x, int | float):
        return [float(x)]
    if isinstance(x, dict):
        return [v for item in x.values() for v in _numbers(item)]
    if isinstance(x, list):
        return [v for item in x for v in _numbers(item)]
    raise AssertionError(f"unexpected JSON value {x!r}")


def test_quick_json_has_every_kernel_and_method() -> None:
    res = CliRunner().invoke(
        cli,
        [
            "bench",
            "--quick",
            "--json",
            "--items",
            "24",
            "--subsample",
            "4",
            "--repeats",
            "1",
            "--startup-runs",
            "1",
        ],  # fmt: skip
    )
    assert res.exit_code == 0, res.output
    report = json.loads(res.output)
    got = {(r["kernel"], r["method"], r["family"]) for r in report["results"]}
    want = {
        (k.name, m[0], f)
        for k in kernels.KERNELS.values()
        for m in k.methods
        for f in kernels.FAMILIES
    }
    assert got == want
    for r in report["results"]:
        assert r["seconds_per_item"] is not None and r["seconds_per_item"] > 0, r
        assert r["compared"] > 0, r
    nums = _numbers(report)
    assert nums and all(math.isfinite(v) for v in nums)
    assert report["scenes"]["lighting_skip"]["array_equal"] is True
    assert set(report["startup"]["commands"]) == set(startup_commands())
    assert {"abs_max", "rel_max", "ulp_max"} <= set(
        next(r for r in report["results"] if r["kernel"] == "diffuse")
    )
    text = plot(report, "stress")
    assert "Pareto" in text and "1 diffuse" in text


def test_kernel_option_limits_the_run() -> None:
    res = CliRunner().invoke(
        cli,
        [
            "bench",
            "--json",
            "--kernel",
            "answers",
            "--items",
            "16",
            "--subsample",
            "4",
            "--repeats",
            "1",
        ],  # fmt: skip
    )
    assert res.exit_code == 0, res.output
    report = json.loads(res.output)
    assert {r["kernel"] for r in report["results"]} == {"answers"}
    assert "startup" not in report and "scenes" not in report


def test_table_output_renders() -> None:
    res = CliRunner().invoke(
        cli, ["bench", "--kernel", "texel", "--items", "16", "--subsample", "4", "--repeats", "1"]
    )
    assert res.exit_code == 0, res.output
    assert "texel" in res.output and "time per item against error" in res.output


def test_pareto_and_headline() -> None:
    # (1, 1) and (2, 0) are not beaten; (3, 3) is beaten by both; (1, 2) by (1, 1)
    assert pareto([(1, 1), (2, 0), (3, 3), (1, 2)]) == [True, True, False, False]
    assert headline_error({"nonfinite": 2, "rel_max": 1e-16}) == math.inf
    assert headline_error({"nonfinite": 0, "wrong_fraction": 0.25}) == 0.25
    assert headline_error({"nonfinite": 0, "rel_max": 3e-16}) == 3e-16


def test_decimal_text_is_exact() -> None:
    from fractions import Fraction

    assert kernels._decimal_text(Fraction(29, 100)) == "0.29"
    assert kernels._decimal_text(Fraction(-1, 8)) == "-0.125"
    assert kernels._decimal_text(Fraction(10**12) + Fraction(3, 4)) == "1000000000000.75"
    assert Fraction(kernels._exact_text(Fraction(1, 3))) == Fraction(1, 3)
