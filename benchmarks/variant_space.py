"""How many different variants each kind's generator gives (issue 23): the effective size of
its variant space, estimated from the seeds 0 … N−1.

Usage::

    python benchmarks/variant_space.py              # 3,000 seeds per kind
    python benchmarks/variant_space.py --seeds 500 --kind mesh-count --kind lod

For each kind it generates the variants of the seeds 0 … n−1 (German), counts the distinct
parameter sets D, and solves S·(1 − (1 − 1/S)^n) = D for S: the size of a space, drawn from
uniformly, in which n draws give D distinct ones on average. When no two draws repeat, the
space is too large to measure with n draws: it is then larger than n²/6 at 95 % confidence
(no repeat has probability about exp(−n²/2S)), printed as ``> …``. A space whose variants are not
equally likely counts as smaller than it is (the estimate is the size that repeats as often),
which is what decides how often two students of a roster share a variant; the expected number
of students who repeat an earlier one in a roster of R is R − S·(1 − (1 − 1/S)^R), printed
for R = 200 (before cgtutor redraws them: ``docs/sheets.md``, "Distinct variants").
"""

from __future__ import annotations

import argparse
import json
import math

from cgtutor.kinds import KIND_MODULES
from cgtutor.sheets.sheet import generate


def distinct_count(kind: str, n: int) -> int:
    seen = {
        json.dumps(generate(kind, s, lang="de", ex_id="x").params, sort_keys=True, default=str)
        for s in range(n)
    }
    return len(seen)


def expected_distinct(space: float, draws: int) -> float:
    return space * -math.expm1(draws * math.log1p(-1 / space)) if space > 1 else 1.0


def space_size(distinct: int, draws: int) -> float | None:
    """S with expected_distinct(S, draws) = distinct (bisection), None if nothing repeated."""
    if distinct >= draws:
        return None
    lo, hi = float(distinct), float(distinct)
    while expected_distinct(hi, draws) < distinct:
        hi *= 2
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if expected_distinct(mid, draws) < distinct else (lo, mid)
    return (lo + hi) / 2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=3000)
    ap.add_argument("--kind", action="append", default=None)
    args = ap.parse_args()
    n = args.seeds
    print(f"{'kind':<18} {'distinct':>9} {'space':>12} {'repeats in 200':>15}   ({n} seeds)")
    for kind in args.kind or list(KIND_MODULES):
        d = distinct_count(kind, n)
        s = space_size(d, n)
        if s is None:
            print(f"{kind:<18} {d:>9} {'> ' + format(n * n // 6, ','):>12} {'< 0.1':>15}")
            continue
        repeats = 200 - expected_distinct(s, 200)
        print(f"{kind:<18} {d:>9} {round(s):>12,} {repeats:>15.1f}")


if __name__ == "__main__":
    main()
