"""Wall-clock helpers shared by the benchmarks: best of a few repeats, and two callables timed
interleaved (:func:`time.perf_counter`)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable


def best_time(fn: Callable[[], object], repeats: int) -> float:
    """The best (minimum) wall time of ``repeats`` calls of ``fn``, in seconds.

    Example
    -------
    >>> best_time(lambda: sum(range(10)), 3) >= 0.0
    True
    """
    best = math.inf
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _timed_pair(
    f: Callable[[], object], g: Callable[[], object], repeats: int
) -> tuple[float, float]:
    """Best times of f and g, interleaved so that load changes hit both alike."""
    tf = tg = math.inf
    for _ in range(max(1, repeats)):
        tf = min(tf, best_time(f, 1))
        tg = min(tg, best_time(g, 1))
    return tf, tg
