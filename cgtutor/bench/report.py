"""The whole benchmark: :func:`run_bench` builds the JSON-serialisable report from the kernels,
scenes and start-up; :func:`pareto` and :func:`headline_error` read its rows.

Example
-------
>>> report = run_bench(quick=True, kernels=["answers"], items=40, subsample=10,
...                    startup_runs=0, scenes=False)
>>> sorted({r["method"] for r in report["results"]})
['exact', 'float32', 'float64-robust', 'float64-textbook']
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

from cgtutor.bench.accuracy import bench_kernel
from cgtutor.bench.bounds import BOUNDS
from cgtutor.bench.exact import EXACT_DIGITS
from cgtutor.bench.kernels import FAMILIES, KERNELS
from cgtutor.bench.scenes import bench_batched, bench_scenes
from cgtutor.bench.startup import bench_startup

#: Items per batch, exact subsample and repeats: (quick, full).
QUICK_ITEMS, FULL_ITEMS = 4_000, 40_000
QUICK_SUBSAMPLE, FULL_SUBSAMPLE = 150, 600
QUICK_REPEATS, FULL_REPEATS = 3, 5
QUICK_STARTUP_RUNS, FULL_STARTUP_RUNS = 5, 15


def run_bench(
    *,
    quick: bool = False,
    kernels: Sequence[str] | None = None,
    items: int | None = None,
    subsample: int | None = None,
    repeats: int | None = None,
    startup_runs: int | None = None,
    scenes: bool = True,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run the benchmark; every figure in a JSON-serialisable dict.

    Parameters
    ----------
    quick
        Smaller batches and fewer repeats (under 30 s on a 2-core machine).
    kernels
        Names from :data:`KERNELS` (default: all).
    items, subsample, repeats, startup_runs
        Override the batch size, the exact subsample, the timing repeats, the start-up runs
        (0: no start-up measurement).
    scenes
        Also time the scene effects, batched Phong and (if ``startup_runs``) start-up.
    """
    import numpy as np

    names = list(kernels) if kernels else list(KERNELS)
    unknown = [k for k in names if k not in KERNELS]
    if unknown:
        raise ValueError(f"Unknown kernel(s) {', '.join(unknown)}; known: {', '.join(KERNELS)}.")
    n = items or (QUICK_ITEMS if quick else FULL_ITEMS)
    sub = subsample or (QUICK_SUBSAMPLE if quick else FULL_SUBSAMPLE)
    rep = repeats or (QUICK_REPEATS if quick else FULL_REPEATS)
    srun = (
        (QUICK_STARTUP_RUNS if quick else FULL_STARTUP_RUNS)
        if startup_runs is None
        else startup_runs
    )
    say = progress or (lambda s: None)
    t0 = time.perf_counter()
    results = []
    for name in names:
        for fam in FAMILIES:
            say(f"{name} / {fam}")
            results.extend(bench_kernel(name, fam, n, sub, rep))
    report: dict[str, Any] = {
        "meta": {"quick": quick, "items": n, "subsample": sub, "repeats": rep,
                 "python": sys.version.split()[0], "numpy": np.__version__,
                 "exact_digits": EXACT_DIGITS, "timer": "time.perf_counter, best of repeats"},
        "bounds": dict(BOUNDS),
        "results": results,
    }  # fmt: skip
    if scenes:
        scale = min(1.0, n / (QUICK_ITEMS if quick else FULL_ITEMS))
        say("scenes")
        report["scenes"] = bench_scenes(quick, rep, scale)
        say("batched")
        report["batched"] = bench_batched(quick, rep, scale)
    if srun:
        say("start-up")
        report["startup"] = bench_startup(srun)
    report["meta"]["seconds_total"] = time.perf_counter() - t0
    return report


def pareto(points: Sequence[tuple[float, float]]) -> list[bool]:
    """Which (time, error) points no other point beats in both (ties count as not beaten).

    Example
    -------
    >>> pareto([(1, 1), (2, 0), (3, 3), (1, 2)])
    [True, True, False, False]
    """
    flags = []
    for i, (t, e) in enumerate(points):
        beaten = any(
            (t2 <= t and e2 <= e) and (t2 < t or e2 < e)
            for j, (t2, e2) in enumerate(points)
            if j != i
        )
        flags.append(not beaten)
    return flags


def headline_error(row: dict[str, Any]) -> float:
    """The error plotted: wrong fraction (discrete), else max normwise relative error; inf
    when the method returned NaN/inf for some item."""
    if row.get("nonfinite"):
        return math.inf
    if "wrong_fraction" in row:
        return float(row["wrong_fraction"] or 0.0)
    v = row.get("rel_max")
    return float(v) if v is not None else float(row.get("abs_max") or 0.0)
