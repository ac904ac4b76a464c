"""cgtutor bench: the JSON report has every kernel and method with finite numbers."""

from __future__ import annotations

import io
import json
import math
import re
from typing import Any

from click.testing import CliRunner

from cgtutor.bench import kernels
from cgtutor.bench.report import headline_error, pareto
from cgtutor.bench.startup import startup_commands
from cgtutor.cli import cli
from cgtutor.cli.bench import _scene_tables, plot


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
    # the scene, batched and start-up tables in both languages (issue 24)
    de, en = _rendered(_scene_tables(report, "de")), _rendered(_scene_tables(report, "en"))
    for title in ("Auslassen, was eine Szene nicht braucht", "Phong-Modell im Stapel",
                  "Start der Befehle (Unterprozess", "Verhältnis zum bloßen Import",
                  "bloßer Import numpy"):  # fmt: skip
        assert title in de and title not in en, title
    for title in ("Skip what a scene does not need", "Full Phong, batched", "Start-up",
                  "ratio to bare import", "bare import numpy"):  # fmt: skip
        assert title in en and title not in de, title
    ratio = report["batched"]["runs"][0]["ratio"]
    assert f"{ratio:.2f}".replace(".", ",") + " (Ziel ≤ " in de  # a decimal comma in German
    assert f"{ratio:.2f} (target ≤ " in en


def _rendered(tables: list[Any]) -> str:
    from rich.console import Console

    console = Console(width=400, record=True, file=io.StringIO())
    for t in tables:
        console.print(t)
    return console.export_text()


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


SMALL = ("bench", "--kernel", "texel", "--items", "16", "--subsample", "4", "--repeats", "1")


def test_table_output_renders() -> None:
    res = CliRunner().invoke(cli, [*SMALL, "--lang", "en"])
    assert res.exit_code == 0, res.output
    assert "texel" in res.output and "time per item against error" in res.output


def test_bench_is_german_by_default_and_english_on_request(run, monkeypatch) -> None:
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    monkeypatch.setenv("COLUMNS", "300")  # every header in full
    de = run(*SMALL)
    assert de.exit_code == 0, de.output
    assert de.stderr == "… Kernel texel, Eingaben typisch\n… Kernel texel, Eingaben Stresstest\n"
    for text in ("Verfahren", "Umsetzung", "Genauigkeit und Laufzeit (Zeit je Element; Fehler",
                 "Zeit/Element", "abgelehnt", "Zeit je Element gegen Fehler, Eingaben typisch",
                 "Zeit je Element gegen Fehler, Eingaben Stresstest", "GROSSBUCHSTABE = auf der",
                 "Elemente", "falsch", "insgesamt ",
                 "texture.nearest_texel_exact (Dezimaltext)"):  # fmt: skip
        assert text in de.stdout, text
    for word in ("Methods", "Accuracy and speed", "time per item", "items", "wrong", "total",
                 "CAPITAL", "refused", "decimal text"):  # fmt: skip
        assert word not in de.stdout, word
    assert re.search(r"\d,\d+ [µm]?s", de.stdout)  # times with a decimal comma
    assert not re.search(r"\d\.\d+ [µm]?s", de.stdout)
    en = run(*SMALL, "--lang", "en")
    assert en.exit_code == 0, en.output
    assert en.stderr == "… texel / typical\n… texel / stress\n"
    for text in ("Methods", "Accuracy and speed (time per item; error against the exact result)",
                 "time per item against error, typical inputs", "CAPITAL", "items",
                 "total "):  # fmt: skip
        assert text in en.stdout, text
    assert "Verfahren" not in en.stdout and "insgesamt" not in en.stdout
    monkeypatch.setenv("CGTUTOR_LANG", "en")
    assert run(*SMALL).stderr == en.stderr
    assert run("bench", "--help").output.startswith("Usage: cgtutor bench [OPTIONS]")
    monkeypatch.delenv("CGTUTOR_LANG")
    assert "Jeden Kernel und jedes Verfahren messen" in run("bench", "--help").output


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


def test_counts_have_german_digit_groups() -> None:
    from cgtutor.cli import bench as cli_bench

    r = {"wrong_items": 12, "compared": 20000, "wrong_fraction": 0.0006,
         "elements": 8265682, "wrong_elements": 12345}  # fmt: skip
    nb = "\u00a0"  # DIN 5008: groups of three from five digits on, a no-break space between
    de = cli_bench._error_cells(r, "de")[0]
    assert de == f"12/20{nb}000 Elemente, 12{nb}345/8{nb}265{nb}682 px"
    assert cli_bench._error_cells(r, "en")[0] == "12/20000 items, 12345/8265682 px"
    assert cli_bench._g(1234, lang="de") == "1234"
    assert cli_bench._g(54321, lang="de") == f"54{nb}321"


def test_the_variant_cost_benchmark_measures_each_duty():
    # benchmarks/variant_cost.py (docs/performance.md): one kind, two seeds
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "benchmarks" / "variant_cost.py"
    spec = importlib.util.spec_from_file_location("variant_cost", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    got = mod.measure("mesh-count", 2)
    assert set(got) == {"generate", "explain", "gift"}
    assert all(math.isfinite(v) and v >= 0 for v in got.values())
    assert got["gift"] > 0  # a GIFT question is never free


def test_the_lms_benchmark_compares_both_ways(capsys):
    # benchmarks/lms_bench.py (docs/performance.md): two kinds, two seeds, one round
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "benchmarks" / "lms_bench.py"
    spec = importlib.util.spec_from_file_location("lms_bench", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.main(["--seeds", "2", "--kind", "diffuse", "--kind", "wrap", "--rounds", "1"])
    out = capsys.readouterr().out
    assert "numeric fields" in out and "built on integers" in out and "gift_escape" in out
    work, texts = mod.fields(["diffuse"], 2, "de")
    assert len(texts) == 2 and len(work) == 6  # two variants, three colour components each
