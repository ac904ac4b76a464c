"""One kernel on one input family: every method timed on the batch and compared with the exact
reference on a subsample (absolute, relative and ulp errors, wrong items, stated bound ratios).
"""

from __future__ import annotations

import functools
import math
import statistics
from collections.abc import Callable
from fractions import Fraction
from typing import Any

from cgtutor.bench.bounds import BOUNDS, KERNEL_BOUND, bound_ratios
from cgtutor.bench.kernels import KERNELS, Kernel, batch_size, make_inputs, take
from cgtutor.bench.timing import best_time


def _accepted(fn: Callable[[dict[str, Any]], Any], inp: dict[str, Any], idx: Any) -> list[int]:
    """Items of ``idx`` the method accepts (bisection on the batch when it raises)."""
    from cgtutor.errors import CgtutorError

    try:
        fn(take(inp, idx))
        return list(idx)
    except (CgtutorError, ValueError, ArithmeticError):
        if len(idx) == 1:
            return []
        mid = len(idx) // 2
        return _accepted(fn, inp, idx[:mid]) + _accepted(fn, inp, idx[mid:])


def _stats(values: list[float]) -> tuple[float | None, float | None]:
    if not values:
        return None, None
    return max(values), statistics.median(values)


def _errors(kernel: Kernel, out: Any, ref: list[Any], ulp_dtype: Any) -> dict[str, Any]:
    """Error figures of ``out`` (per item) against ``ref`` (exact, None = skip)."""
    import numpy as np

    res: dict[str, Any] = {"compared": 0, "nonfinite": 0}
    if kernel.discrete:
        wrong_items = wrong_el = elements = 0
        for y, r in zip(out, ref):
            if r is None:
                continue
            ya, ra = np.asarray(y).ravel(), np.asarray(r).ravel()
            res["compared"] += 1
            bad = int(np.count_nonzero(ya != ra))
            wrong_items += bad > 0
            wrong_el += bad
            elements += ra.size
        frac = wrong_items / res["compared"] if res["compared"] else None
        res.update(wrong_items=wrong_items, wrong_elements=wrong_el, elements=elements,
                   wrong_fraction=frac)  # fmt: skip
        return res
    abs_e: list[float] = []
    rel_e: list[float] = []
    ulp_e: list[float] = []
    for y, r in zip(out, ref):
        if r is None:
            continue
        res["compared"] += 1
        ya = np.asarray(y, dtype=np.float64).ravel()
        if not np.all(np.isfinite(ya)):
            res["nonfinite"] += 1
            continue
        err = max(
            (abs(Fraction(float(a)) - b) for a, b in zip(ya.tolist(), r)), default=Fraction(0)
        )
        scale = max((abs(b) for b in r), default=Fraction(0))
        e = float(err)
        abs_e.append(e)
        if scale > 0:
            rel_e.append(float(err / scale))
            ulp = float(np.spacing(ulp_dtype(float(scale))))
            ulp_e.append(e / ulp if ulp > 0 else 0.0)
    res["abs_max"], res["abs_median"] = _stats(abs_e)
    res["rel_max"], res["rel_median"] = _stats(rel_e)
    res["ulp_max"], res["ulp_median"] = _stats(ulp_e)
    res["ulp_of"] = np.dtype(ulp_dtype).name
    return res


def _finite_or_none(x: float | None) -> float | None:
    return x if x is None or math.isfinite(x) else None


def bench_kernel(
    name: str, family: str, items: int, subsample: int, repeats: int
) -> list[dict[str, Any]]:
    """Time and error of every method of kernel ``name`` on one input family."""
    import numpy as np

    kernel = KERNELS[name]
    n = max(4, int(items * kernel.share))
    inp = make_inputs(name, family, n)
    n = batch_size(inp)
    sub = np.linspace(0, n - 1, min(n, max(2, subsample))).astype(int)
    sub = np.unique(sub)
    sub_inp = take(inp, sub)
    rows: list[dict[str, Any]] = []
    ref: list[Any] = []
    t_robust = None
    for method, label, fn in kernel.methods:
        row: dict[str, Any] = {"kernel": name, "method": method, "label": label, "family": family}
        if method == "exact":
            ref = list(fn(sub_inp))
            t = best_time(functools.partial(fn, sub_inp), min(repeats, 2))
            row.update(items_timed=len(sub), seconds_per_item=t / len(sub), refused=0,
                       compared=sum(r is not None for r in ref))  # fmt: skip
            row.update(_errors(kernel, ref, ref, np.float64))
            rows.append(row)
            continue
        ok = _accepted(fn, inp, np.arange(n))
        ok_arr = np.asarray(ok, dtype=int)
        timed = take(inp, ok_arr)
        t = best_time(functools.partial(fn, timed), repeats) if ok else math.nan
        ok_set = set(ok)
        sub_ok = np.array([i for i in sub if i in ok_set], dtype=int)
        sub_ref = [r for i, r in zip(sub, ref) if i in ok_set]
        out = list(fn(take(inp, sub_ok))) if len(sub_ok) else []
        dt = np.float32 if method == "float32" else np.float64
        row.update(items_timed=len(ok), seconds_per_item=_finite_or_none(t / max(1, len(ok))),
                   refused=n - len(ok), refused_in_subsample=len(sub) - len(sub_ok))  # fmt: skip
        row.update(_errors(kernel, out, sub_ref, dt))
        if name == "texel":
            # separate decimal-input rounding from the algorithm: exact on the rounded input
            rounded = [
                (_texel_exact_rounded(s, w, m, np.float32 if method == "float32" else float),)
                for s, w, m in zip(sub_inp["s"], sub_inp["w"].tolist(), sub_inp["mode"])
            ]
            keep = [r for i, r in zip(sub, rounded) if i in ok_set]
            row["wrong_items_vs_rounded_input"] = _errors(kernel, out, keep, dt)["wrong_items"]
        if method == "float64-robust":
            t_robust = row["seconds_per_item"]
            if name in KERNEL_BOUND:
                ratios = bound_ratios(name, take(inp, sub_ok), out, sub_ref)
                row["bound_name"] = next(k for k, v in BOUNDS.items() if k.startswith(name.upper()))
                row["bound"] = KERNEL_BOUND[name]
                row["bound_ratio_max"] = _finite_or_none(max(ratios, default=0.0))
        rows.append(row)
    for row in rows:
        t = row["seconds_per_item"]
        row["time_vs_robust"] = t / t_robust if t and t_robust else None
    return rows


def _texel_exact_rounded(s: str, w: int, mode: str, cast: Any) -> int:
    from cgtutor.math import texture

    return texture.nearest_texel_exact(float(cast(float(s))), w, mode)
