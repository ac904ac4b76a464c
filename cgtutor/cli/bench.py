"""``cgtutor bench``: accuracy and speed of every kernel and method (issue 5).

The measuring is in :mod:`cgtutor.bench` (the report is built by :mod:`cgtutor.bench.report`);
this module parses options and draws the tables and the time-against-error plot with rich.
"""

from __future__ import annotations

import json
import math
from typing import Any

import click

from cgtutor.bench.kernels import FAMILIES, KERNELS
from cgtutor.bench.report import headline_error, pareto, run_bench
from cgtutor.cli.options import FRAME_LANG_HELP, lang_option

PLOT_ROWS = 14
PLOT_COLS = 64
METHOD_LETTER = {
    "exact": "e",
    "float64-robust": "r",
    "float64-textbook": "t",
    "float32": "f",
    "uint8-mesa": "m",
}


def _g(x: Any, digits: int = 2) -> str:
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if x == 0:
        return "0"
    return f"{x:.{digits}g}" if abs(x) < 1e4 and abs(x) >= 1e-3 else f"{x:.{digits}e}"


def _time(s: float | None) -> str:
    if s is None:
        return "–"
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if s >= f:
            return f"{s / f:.3g} {unit}"
    return f"{s / 1e-9:.3g} ns"


def _error_cells(r: dict[str, Any]) -> list[str]:
    if "wrong_items" in r:
        frac = r["wrong_fraction"]
        extra = ""
        if "wrong_items_vs_rounded_input" in r:
            extra = f" ({r['wrong_items_vs_rounded_input']} vs own float input)"
        wrong = f"{r['wrong_items']}/{r['compared']} items{extra}"
        if r.get("elements", 0) > r["compared"]:
            wrong += f", {r['wrong_elements']}/{r['elements']} px"
        return [wrong, _g(frac), "", ""]
    nonfinite = f" +{r['nonfinite']} NaN/inf" if r.get("nonfinite") else ""
    return [
        f"{_g(r.get('abs_max'))} / {_g(r.get('abs_median'))}{nonfinite}",
        f"{_g(r.get('rel_max'))} / {_g(r.get('rel_median'))}",
        f"{_g(r.get('ulp_max'))} / {_g(r.get('ulp_median'))}",
        r.get("ulp_of", ""),
    ]


def _results_table(report: dict[str, Any]) -> Any:
    from rich.table import Table

    t = Table(title="Accuracy and speed (time per item; error against the exact result)")
    for col in ("kernel", "family", "method", "time/item", "×robust", "refused",
                "abs err max/med", "rel err max/med", "ulps max/med"):  # fmt: skip
        t.add_column(col, justify="right" if col in ("time/item", "×robust", "refused") else "left")
    last = None
    for r in report["results"]:
        if last is not None and r["kernel"] != last:
            t.add_section()
        last = r["kernel"]
        cells = _error_cells(r)
        if "wrong_items" in r:
            cells = [cells[0], f"wrong {cells[1]}", ""]
        else:
            cells = [cells[0], cells[1], f"{cells[2]} ({cells[3]})"]
        t.add_row(
            r["kernel"], r["family"], r["method"], _time(r["seconds_per_item"]),
            _g(r.get("time_vs_robust")), str(r.get("refused", 0)), *cells,
        )  # fmt: skip
    return t


def _methods_table(report: dict[str, Any]) -> Any:
    from rich.table import Table

    t = Table(title="Methods")
    t.add_column("kernel")
    t.add_column("method")
    t.add_column("what")
    seen = set()
    for r in report["results"]:
        if (r["kernel"], r["method"]) not in seen:
            seen.add((r["kernel"], r["method"]))
            t.add_row(r["kernel"], r["method"], r["label"])
    return t


def plot(report: dict[str, Any], family: str) -> str:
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
    lines = [f"time per item against error, {family} inputs (log-log)"]
    for y, row in enumerate(grid):
        lines.append(f"{labels.get(y, ''):>8} |" + "".join(row))
    lines.append(" " * 9 + "+" + "-" * PLOT_COLS)
    lines.append(
        " " * 10 + f"{_time(10**t_lo):<{PLOT_COLS // 2}}{_time(10**t_hi):>{PLOT_COLS // 2}}"
    )
    lines.append("  kernels: " + ", ".join(f"{i + 1} {k}" for i, k in enumerate(kernels)))
    lines.append("  methods: e exact, r float64 robust, t float64 textbook, f float32, m uint8 "
                 "(Mesa); CAPITAL = on the kernel's Pareto front")  # fmt: skip
    lines.append("  error: wrong fraction (discrete) or max normwise relative error")
    return "\n".join(lines)


def _scene_tables(report: dict[str, Any]) -> list[Any]:
    from rich.table import Table

    out = []
    sc = report.get("scenes")
    if sc:
        t = Table(title="Skip what a scene does not need")
        for c in ("case", "fast", "slow", "ratio", "note"):
            t.add_column(c)
        ls = sc["lighting_skip"]
        t.add_row(f"phong {ls['points']} points × {ls['lights']} lights, {ls['facing_away']} away",
                  f"skip {_time(ls['seconds_skip'])}", f"no skip {_time(ls['seconds_no_skip'])}",
                  _g(ls["ratio"], 3), f"target ≥ {ls['target_ratio']}; array_equal: "
                  f"{ls['array_equal']}")  # fmt: skip
        z = sc["zero_terms"]
        t.add_row("r_s = 0 vs r_s ≠ 0", _time(z["seconds_r_s_zero"]),
                  _time(z["seconds_r_s_nonzero"]), _g(z["ratio_r_s"], 3), "")  # fmt: skip
        t.add_row("light colours 0 vs ≠ 0", _time(z["seconds_colours_zero"]),
                  _time(z["seconds_colours_nonzero"]), _g(z["ratio_colours"], 3),
                  f"all zero: {_time(z['seconds_all_zero'])}")  # fmt: skip
        m = sc["mipmap_levels"]
        t.add_row(f"pyramid_float {m['float_size']}², max_level=1 vs all",
                  _time(m["float_seconds_level1"]), _time(m["float_seconds_all"]),
                  _g(m["float_ratio"], 3), "")  # fmt: skip
        t.add_row(f"pyramid (exact) {m['exact_size']}², max_level=1 vs all",
                  _time(m["exact_seconds_level1"]), _time(m["exact_seconds_all"]),
                  _g(m["exact_ratio"], 3), "")  # fmt: skip
        c = sc["coverage_bbox"]
        t.add_row(f"coverage {c['viewport']}²: {c['small_pixels']} px vs {c['large_pixels']} px",
                  _time(c["seconds_small"]), _time(c["seconds_large"]), _g(c["ratio"], 3),
                  f"coverage_float: {_time(c['float_seconds_small'])} vs "
                  f"{_time(c['float_seconds_large'])}")  # fmt: skip
        out.append(t)
    b = report.get("batched")
    if b:
        t = Table(title=f"Full Phong, batched: lighting.phong vs {b['baseline']}")
        for c in ("points × lights", "phong", "numpy", "ratio", "max |difference|"):
            t.add_column(c)
        for r in b["runs"]:
            t.add_row(f"{r['points']} × {r['lights']}", _time(r["seconds_phong"]),
                      _time(r["seconds_numpy"]), f"{r['ratio']:.2f} (target ≤ {b['target_ratio']})",
                      _g(r["max_abs_difference"]))  # fmt: skip
        out.append(t)
    s = report.get("startup")
    if s:
        verdict = "met" if s["check_meets_target"] else "MISSED"
        t = Table(title=f"Start-up (subprocess, best of {s['runs']}); target: every check within "
                  f"{s['target_ratio']}× of the bare import: {verdict} (slowest: "
                  f"{s['check_worst']}, {s['check_worst_ratio']:.2f}×)")  # fmt: skip
        for c in ("command", "time", "ratio to bare import", "exit code"):
            t.add_column(c)
        for name, v in s["commands"].items():
            t.add_row(name, _time(v["seconds"]), f"{v['ratio_to_bare']:.2f}", str(v["exit_code"]))
        out.append(t)
        if s.get("check_imports"):
            ci = s["check_imports"]
            total = _time(ci["extra_self_seconds_total"])
            t = Table(title="What `cgtutor check` imports beyond numpy, click, rich (self times, "
                      f"python -X importtime): {total} in all")  # fmt: skip
            t.add_column("module or package")
            t.add_column("self time")
            t.add_column("modules")
            for r in ci["extra_modules"]:
                t.add_row(r["module"], _time(r["self_s"]), str(r["modules"]))
            out.append(t)
    return out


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

    def progress(msg: str) -> None:
        if not as_json:
            click.echo(f"… {msg}", err=True)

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
    console.print(_methods_table(report))
    console.print(_results_table(report))
    for fam in FAMILIES:
        console.print(plot(report, fam), highlight=False, markup=False)
    for t in _scene_tables(report):
        console.print(t)
    console.print(f"total {report['meta']['seconds_total']:.1f} s", highlight=False)
