"""``cgtutor bench``: accuracy and speed of every kernel and method (issue 5).

The measuring is in :mod:`cgtutor.bench` (the report is built by :mod:`cgtutor.bench.report`);
this module parses options and draws the tables and the time-against-error plot with rich, in
the frame's language (German by default, issue 24): titles, headers, progress and the words of
the cells; the kernels', families' and methods' names and the functions measured stay as the
JSON report names them (identifiers), numbers get decimal commas in German.
"""

from __future__ import annotations

import json
import math
from typing import Any

import click

from cgtutor.bench.kernels import FAMILIES, KERNELS
from cgtutor.bench.report import headline_error, pareto, run_bench
from cgtutor.cli.options import FRAME_LANG_HELP, lang_option
from cgtutor.i18n import german_numbers

PLOT_ROWS = 14
PLOT_COLS = 64
METHOD_LETTER = {
    "exact": "e",
    "float64-robust": "r",
    "float64-textbook": "t",
    "float32": "f",
    "uint8-mesa": "m",
}


def _tr(lang: str, de: str, en: str) -> str:
    """``de`` in a German report, else ``en``."""
    return de if lang == "de" else en


def _num(text: str, lang: str) -> str:
    """A cell of figures with German number punctuation in German (``1.5e-16`` → ``1,5e-16``)."""
    return german_numbers(text) if lang == "de" else text


def _i(n: int, lang: str = "en") -> str:
    """A count: in German with digit groups from five digits on (``8 265 682``, DIN 5008)."""
    from cgtutor.kinds.fields import de_int

    return de_int(n) if lang == "de" else str(n)


def _g(x: Any, digits: int = 2, lang: str = "en") -> str:
    if x is None:
        return "–"
    if isinstance(x, bool):
        return _tr(lang, "ja", "yes") if x else _tr(lang, "nein", "no")
    if isinstance(x, int):
        return _i(x, lang)
    if x == 0:
        return "0"
    text = f"{x:.{digits}g}" if abs(x) < 1e4 and abs(x) >= 1e-3 else f"{x:.{digits}e}"
    return _num(text, lang)


def _time(s: float | None, lang: str = "en") -> str:
    if s is None:
        return "–"
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if s >= f:
            return _num(f"{s / f:.3g} {unit}", lang)
    return _num(f"{s / 1e-9:.3g} ns", lang)


def _error_cells(r: dict[str, Any], lang: str = "en") -> list[str]:
    if "wrong_items" in r:
        frac = r["wrong_fraction"]
        extra = ""
        if "wrong_items_vs_rounded_input" in r:
            n = r["wrong_items_vs_rounded_input"]
            extra = _tr(
                lang,
                f" ({_i(n, lang)} gegen die eigene float-Eingabe)",
                f" ({n} vs own float input)",
            )
        wrong = (
            f"{_i(r['wrong_items'], lang)}/{_i(r['compared'], lang)} "
            f"{_tr(lang, 'Elemente', 'items')}{extra}"
        )
        if r.get("elements", 0) > r["compared"]:
            wrong += f", {_i(r['wrong_elements'], lang)}/{_i(r['elements'], lang)} px"
        return [wrong, _g(frac, lang=lang), "", ""]
    nonfinite = f" +{r['nonfinite']} NaN/inf" if r.get("nonfinite") else ""
    return [
        f"{_g(r.get('abs_max'), lang=lang)} / {_g(r.get('abs_median'), lang=lang)}{nonfinite}",
        f"{_g(r.get('rel_max'), lang=lang)} / {_g(r.get('rel_median'), lang=lang)}",
        f"{_g(r.get('ulp_max'), lang=lang)} / {_g(r.get('ulp_median'), lang=lang)}",
        r.get("ulp_of", ""),
    ]


#: The results table's columns: (English, German, right-justified).
RESULT_COLUMNS = (
    ("kernel", "Kernel", False),
    ("family", "Eingaben", False),
    ("method", "Verfahren", False),
    ("time/item", "Zeit/Element", True),
    ("×robust", "×robust", True),
    ("refused", "abgelehnt", True),
    ("abs err max/med", "abs. Fehler max/Median", False),
    ("rel err max/med", "rel. Fehler max/Median", False),
    ("ulps max/med", "ULPs max/Median", False),
)
#: The input families in German (the report's names are identifiers).
FAMILY_DE = {"typical": "typisch", "stress": "Stresstest"}
#: The words in the methods' descriptions (the rest quotes functions and formulas).
LABEL_DE = {
    "Fraction + 40-digit sqrt": "Fraction + sqrt auf 40 Stellen",
    "Fraction + 40-digit sqrt/ln/exp": "Fraction + sqrt/ln/exp auf 40 Stellen",
    "texture.nearest_texel_exact (decimal text)": "texture.nearest_texel_exact (Dezimaltext)",
    "s − ⌊s⌋ then ⌊s'·w⌋": "s − ⌊s⌋, dann ⌊s'·w⌋",
    "numpy one-liner, float32": "numpy-Einzeiler, float32",
    "edge form, float32": "Kantenform, float32",
    "texture.barycentric (edge form)": "texture.barycentric (Kantenform)",
    "same, float32": "dasselbe, float32",
    "u = s·w − ½, index wrap": "u = s·w − ½, Wrap der Indizes",
    "sum of 4 slices / 4": "Summe von 4 Teilfeldern / 4",
    "Fraction edge functions per pixel": "Kantenfunktionen in Fractions je Pixel",
    "float32 edge functions": "Kantenfunktionen in float32",
    "shading.coverage (integer)": "shading.coverage (ganzzahlig)",
}


def _family(name: str, lang: str) -> str:
    return FAMILY_DE.get(name, name) if lang == "de" else name


def _results_table(report: dict[str, Any], lang: str = "en") -> Any:
    from rich.table import Table

    t = Table(title=_tr(lang, "Genauigkeit und Laufzeit (Zeit je Element; Fehler gegen das "
                              "exakte Ergebnis)",
                        "Accuracy and speed (time per item; error against the exact "
                        "result)"))  # fmt: skip
    for en, de, right in RESULT_COLUMNS:
        t.add_column(_tr(lang, de, en), justify="right" if right else "left")
    last = None
    for r in report["results"]:
        if last is not None and r["kernel"] != last:
            t.add_section()
        last = r["kernel"]
        cells = _error_cells(r, lang)
        if "wrong_items" in r:
            cells = [cells[0], f"{_tr(lang, 'falsch', 'wrong')} {cells[1]}", ""]
        else:
            cells = [cells[0], cells[1], f"{cells[2]} ({cells[3]})"]
        t.add_row(
            r["kernel"], _family(r["family"], lang), r["method"],
            _time(r["seconds_per_item"], lang), _g(r.get("time_vs_robust"), lang=lang),
            str(r.get("refused", 0)), *cells,
        )  # fmt: skip
    return t


def _methods_table(report: dict[str, Any], lang: str = "en") -> Any:
    from rich.table import Table

    t = Table(title=_tr(lang, "Verfahren", "Methods"))
    t.add_column("Kernel" if lang == "de" else "kernel")
    t.add_column(_tr(lang, "Verfahren", "method"))
    t.add_column(_tr(lang, "Umsetzung", "what"))
    seen = set()
    for r in report["results"]:
        if (r["kernel"], r["method"]) not in seen:
            seen.add((r["kernel"], r["method"]))
            label = LABEL_DE.get(r["label"], r["label"]) if lang == "de" else r["label"]
            t.add_row(r["kernel"], r["method"], label)
    return t


def plot(report: dict[str, Any], family: str, lang: str = "en") -> str:
    """A log-log scatter of time per item (x) against error (y) in text characters.

    Each point is the kernel's digit and the method's letter (e exact, r robust, t textbook,
    f float32, m Mesa uint8); a capital letter marks the kernel's Pareto front (no other
    method of that kernel is both faster and more accurate). Zero errors sit on the bottom
    row, NaN/inf on the top row.
    """
    rows = [r for r in report["results"] if r["family"] == family and r["seconds_per_item"]]
    kernels = list(dict.fromkeys(r["kernel"] for r in rows))
    pts = [(r["seconds_per_item"], headline_error(r)) for r in rows]
    front: dict[int, bool] = {}
    for k in kernels:
        idx = [i for i, r in enumerate(rows) if r["kernel"] == k]
        for i, f in zip(idx, pareto([pts[i] for i in idx])):
            front[i] = f
    ts = [math.log10(t) for t, _ in pts]
    errs = [math.log10(e) for _, e in pts if 0 < e < math.inf]
    t_lo, t_hi = (min(ts), max(ts)) if ts else (0.0, 1.0)
    e_lo, e_hi = (min(errs), max(errs)) if errs else (-17.0, 0.0)
    t_hi = max(t_hi, t_lo + 1e-9)
    e_hi = max(e_hi, e_lo + 1e-9)
    grid = [[" "] * PLOT_COLS for _ in range(PLOT_ROWS)]
    for i, (t, e) in enumerate(pts):
        x = round((math.log10(t) - t_lo) / (t_hi - t_lo) * (PLOT_COLS - 2))
        if e == 0:
            y = PLOT_ROWS - 1
        elif e == math.inf:
            y = 0
        else:
            y = 1 + round((e_hi - math.log10(e)) / (e_hi - e_lo) * (PLOT_ROWS - 3))
        letter = METHOD_LETTER.get(rows[i]["method"], "?")
        glyph = str(kernels.index(rows[i]["kernel"]) + 1) + (letter.upper() if front[i] else letter)
        grid[y][x] = glyph[0]
        grid[y][x + 1] = glyph[1]
    labels = {0: "NaN/inf", 1: f"1e{e_hi:.0f}", PLOT_ROWS - 2: f"1e{e_lo:.0f}", PLOT_ROWS - 1: "0"}
    lines = [_tr(lang, f"Zeit je Element gegen Fehler, Eingaben {_family(family, lang)} (log-log)",
                 f"time per item against error, {family} inputs (log-log)")]  # fmt: skip
    for y, row in enumerate(grid):
        lines.append(f"{labels.get(y, ''):>8} |" + "".join(row))
    lines.append(" " * 9 + "+" + "-" * PLOT_COLS)
    lines.append(
        " " * 10
        + f"{_time(10**t_lo, lang):<{PLOT_COLS // 2}}{_time(10**t_hi, lang):>{PLOT_COLS // 2}}"
    )
    lines.append(_tr(lang, "  Kernel: ", "  kernels: ")
                 + ", ".join(f"{i + 1} {k}" for i, k in enumerate(kernels)))  # fmt: skip
    lines.append(_tr(lang, "  Verfahren: e exakt, r float64 robust, t float64 nach Lehrbuch, "
                           "f float32, m uint8 (Mesa); GROSSBUCHSTABE = auf der Pareto-Front "
                           "des Kernels",
                     "  methods: e exact, r float64 robust, t float64 textbook, f float32, m uint8 "
                     "(Mesa); CAPITAL = on the kernel's Pareto front"))  # fmt: skip
    lines.append(_tr(lang, "  Fehler: Anteil falscher Ergebnisse (diskret) oder größter "
                           "normweiser relativer Fehler",
                     "  error: wrong fraction (discrete) or max normwise relative "
                     "error"))  # fmt: skip
    return "\n".join(lines)


def _scene_tables(report: dict[str, Any], lang: str = "en") -> list[Any]:
    from rich.table import Table

    def tr(de: str, en: str) -> str:
        return _tr(lang, de, en)

    def tm(x: float | None) -> str:
        return _time(x, lang)

    def g(x: Any, digits: int = 2) -> str:
        return _g(x, digits, lang)

    out = []
    sc = report.get("scenes")
    if sc:
        t = Table(title=tr("Auslassen, was eine Szene nicht braucht",
                           "Skip what a scene does not need"))  # fmt: skip
        for c in (tr("Fall", "case"), tr("schnell", "fast"), tr("langsam", "slow"),
                  tr("Verhältnis", "ratio"), tr("Anmerkung", "note")):  # fmt: skip
            t.add_column(c)
        ls = sc["lighting_skip"]
        t.add_row(tr(f"phong {ls['points']} Punkte × {ls['lights']} Lichtquellen, "
                     f"{ls['facing_away']} abgewandt",
                     f"phong {ls['points']} points × {ls['lights']} lights, "
                     f"{ls['facing_away']} away"),
                  tr(f"auslassen {tm(ls['seconds_skip'])}", f"skip {tm(ls['seconds_skip'])}"),
                  tr(f"nicht auslassen {tm(ls['seconds_no_skip'])}",
                     f"no skip {tm(ls['seconds_no_skip'])}"),
                  g(ls["ratio"], 3),
                  tr(f"Ziel ≥ {_num(str(ls['target_ratio']), lang)}; array_equal: "
                     f"{ls['array_equal']}",
                     f"target ≥ {ls['target_ratio']}; array_equal: "
                     f"{ls['array_equal']}"))  # fmt: skip
        z = sc["zero_terms"]
        t.add_row("r_s = 0 vs r_s ≠ 0", tm(z["seconds_r_s_zero"]),
                  tm(z["seconds_r_s_nonzero"]), g(z["ratio_r_s"], 3), "")  # fmt: skip
        t.add_row(tr("Lichtfarben 0 vs ≠ 0", "light colours 0 vs ≠ 0"),
                  tm(z["seconds_colours_zero"]), tm(z["seconds_colours_nonzero"]),
                  g(z["ratio_colours"], 3),
                  tr(f"alle null: {tm(z['seconds_all_zero'])}",
                     f"all zero: {tm(z['seconds_all_zero'])}"))  # fmt: skip
        m = sc["mipmap_levels"]
        t.add_row(tr(f"pyramid_float {m['float_size']}², max_level=1 vs alle",
                     f"pyramid_float {m['float_size']}², max_level=1 vs all"),
                  tm(m["float_seconds_level1"]), tm(m["float_seconds_all"]),
                  g(m["float_ratio"], 3), "")  # fmt: skip
        t.add_row(tr(f"pyramid (exakt) {m['exact_size']}², max_level=1 vs alle",
                     f"pyramid (exact) {m['exact_size']}², max_level=1 vs all"),
                  tm(m["exact_seconds_level1"]), tm(m["exact_seconds_all"]),
                  g(m["exact_ratio"], 3), "")  # fmt: skip
        c = sc["coverage_bbox"]
        t.add_row(f"coverage {c['viewport']}²: {_i(c['small_pixels'], lang)} px vs "
                  f"{_i(c['large_pixels'], lang)} px",
                  tm(c["seconds_small"]), tm(c["seconds_large"]), g(c["ratio"], 3),
                  f"coverage_float: {tm(c['float_seconds_small'])} vs "
                  f"{tm(c['float_seconds_large'])}")  # fmt: skip
        out.append(t)
    b = report.get("batched")
    if b:
        t = Table(title=tr(f"Phong-Modell im Stapel: lighting.phong vs {b['baseline']}",
                           f"Full Phong, batched: lighting.phong vs {b['baseline']}"))  # fmt: skip
        for c in (tr("Punkte × Lichtquellen", "points × lights"), "phong", "numpy",
                  tr("Verhältnis", "ratio"),
                  tr("max. |Differenz|", "max |difference|")):  # fmt: skip
            t.add_column(c)
        for r in b["runs"]:
            ratio = _num(f"{r['ratio']:.2f}", lang)
            target = _num(str(b["target_ratio"]), lang)
            t.add_row(f"{r['points']} × {r['lights']}", tm(r["seconds_phong"]),
                      tm(r["seconds_numpy"]), tr(f"{ratio} (Ziel ≤ {target})",
                                                 f"{ratio} (target ≤ {target})"),
                      g(r["max_abs_difference"]))  # fmt: skip
        out.append(t)
    s = report.get("startup")
    if s:
        met = s["check_meets_target"]
        verdict = tr("erreicht", "met") if met else tr("VERFEHLT", "MISSED")
        target = _num(str(s["target_ratio"]), lang)
        worst = _num(f"{s['check_worst_ratio']:.2f}", lang)
        t = Table(title=tr(f"Start der Befehle (Unterprozess, bestes von {s['runs']}); Ziel: jedes "
                           f"check innerhalb von {target}× des bloßen Imports: {verdict} "
                           f"(am langsamsten: {s['check_worst']}, {worst}×)",
                           f"Start-up (subprocess, best of {s['runs']}); target: every check "
                           f"within {target}× of the bare import: {verdict} (slowest: "
                           f"{s['check_worst']}, {worst}×)"))  # fmt: skip
        for c in (tr("Befehl", "command"), tr("Zeit", "time"),
                  tr("Verhältnis zum bloßen Import", "ratio to bare import"),
                  tr("Exit-Status", "exit code")):  # fmt: skip
            t.add_column(c)
        for name, v in s["commands"].items():
            if lang == "de" and name.startswith("bare import"):
                name = "bloßer Import" + name.removeprefix("bare import")
            t.add_row(name, tm(v["seconds"]), _num(f"{v['ratio_to_bare']:.2f}", lang),
                      str(v["exit_code"]))  # fmt: skip
        out.append(t)
        if s.get("check_imports"):
            ci = s["check_imports"]
            total = tm(ci["extra_self_seconds_total"])
            t = Table(title=tr("Was `cgtutor check` über numpy, click und rich hinaus importiert "
                               f"(Eigenzeiten, python -X importtime): {total} insgesamt",
                               "What `cgtutor check` imports beyond numpy, click, rich (self "
                               f"times, python -X importtime): {total} in all"))  # fmt: skip
            t.add_column(tr("Modul oder Paket", "module or package"))
            t.add_column(tr("Eigenzeit", "self time"))
            t.add_column(tr("Module", "modules"))
            for r in ci["extra_modules"]:
                t.add_row(r["module"], tm(r["self_s"]), str(r["modules"]))
            out.append(t)
    return out


#: The steps :func:`cgtutor.bench.report.run_bench` reports, in German (a kernel's step is
#: "KERNEL / FAMILY").
PROGRESS_DE = {"scenes": "Szenen", "batched": "Phong im Stapel", "start-up": "Start der Befehle"}


def _progress(msg: str, lang: str) -> str:
    """A progress line of the benchmark in ``lang``."""
    if lang != "de":
        return msg
    if msg in PROGRESS_DE:
        return PROGRESS_DE[msg]
    kernel, _, family = msg.partition(" / ")
    return f"Kernel {kernel}, Eingaben {_family(family, lang)}" if family else msg


@click.command("bench")
@lang_option(FRAME_LANG_HELP)
@click.option("--quick", is_flag=True, help="Smaller batches (under 30 s).")
@click.option("--json", "as_json", is_flag=True, help="Print every figure as JSON.")
@click.option("--kernel", "kernels", multiple=True, type=click.Choice(list(KERNELS)),
              help="Only these kernels (repeatable).")  # fmt: skip
@click.option("--items", type=click.IntRange(8), default=None, hidden=True)
@click.option("--subsample", type=click.IntRange(2), default=None, hidden=True)
@click.option("--repeats", type=click.IntRange(1), default=None, hidden=True)
@click.option("--startup-runs", type=click.IntRange(0), default=None, hidden=True)
@click.option("--no-scenes", is_flag=True, hidden=True)
def bench_cmd(
    lang: str | None, quick: bool, as_json: bool, kernels: tuple[str, ...], items: int | None,
    subsample: int | None, repeats: int | None, startup_runs: int | None, no_scenes: bool,
) -> None:  # fmt: skip
    """Time every kernel and method and measure its error against exact results.

    Kernels: lighting (diffuse, specular, full Phong), barycentric coordinates, texel
    selection, bilinear sampling, mip-maps, pixel coverage, answer checking. Methods:
    exact, float64 robust (the default path), float64 textbook, float32. Also times what a
    scene does not need, batched Phong and the start-up of the commands.

    \b
    Example:
        cgtutor bench --quick --kernel barycentric --kernel coverage
    """
    import sys

    from cgtutor.cli import i18n

    lang = lang or i18n.current()

    def progress(msg: str) -> None:
        if not as_json:
            click.echo(f"… {_progress(msg, lang)}", err=True)

    report = run_bench(
        quick=quick, kernels=list(kernels) or None, items=items, subsample=subsample,
        repeats=repeats, startup_runs=0 if kernels and startup_runs is None else startup_runs,
        scenes=not no_scenes and not kernels, progress=progress,
    )  # fmt: skip
    if as_json:
        click.echo(json.dumps(report, indent=2, allow_nan=False))
        return
    from rich.console import Console

    console = Console(file=sys.stdout)
    console.print(_methods_table(report, lang))
    console.print(_results_table(report, lang))
    for fam in FAMILIES:
        console.print(plot(report, fam, lang), highlight=False, markup=False)
    for t in _scene_tables(report, lang):
        console.print(t)
    total = _num(f"{report['meta']['seconds_total']:.1f} s", lang)
    console.print(_tr(lang, f"insgesamt {total}", f"total {total}"), highlight=False)
