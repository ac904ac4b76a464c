"""The answer fields of the learning-platform exports (issue 22): Moodle's cloze fields and
GIFT's numerical items, built on integers against the same fields built with Fractions, and
GIFT's escaping against the rule as a regular expression, each pair timed in turn in one run.

Usage::

    python benchmarks/lms_bench.py                       # 100 seeds of the course's ten kinds
    python benchmarks/lms_bench.py --seeds 300 --kind phong --kind wrap --rounds 9

For every kind and seed 0 … N−1 (``kind.generate(random.Random(seed))``) it takes the key and
the named mistakes, and every component a number is asked for. Then, ``--rounds`` times, it
builds every such field with :func:`cgtutor.outputs.lms._numerical_fractions` (the rounded
values as Fractions, any tolerance) and with :func:`cgtutor.outputs.lms.numerical_field`
(what the exports call: on integers where the band is the same for every value), one after
the other, and prints the best time of each and their ratio; every field is checked to be the
same both ways first. The same for :func:`cgtutor.outputs.gift.gift_escape` against
``re.sub`` of the rule, on the statements' texts of the same variants (the texts GIFT
escapes most: long, German, with ``:`` and ``=``).
"""

from __future__ import annotations

import argparse
import random
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
for _p in (ROOT, ROOT / "benchmarks"):
    if str(_p) not in sys.path:
        sys.path.insert(0, str(_p))

from course_bench import DEFAULT_KINDS  # noqa: E402

from cgtutor.kinds import get_kind  # noqa: E402
from cgtutor.outputs import gift, lms  # noqa: E402


def fields(kinds: list[str], seeds: int, lang: str) -> tuple[list[tuple[Any, ...]], list[str]]:
    """The numeric fields (kind, key, mistakes, component, language) and statement texts."""
    out: list[tuple[Any, ...]] = []
    texts: list[str] = []
    for name in kinds:
        k = get_kind(name)
        for seed in range(seeds):
            params = k.generate(random.Random(seed))
            exp, wrong = k.expected(params), list(k.misconceptions(params))
            texts.append(k.statement(params, lang).text)
            if exp.choices is not None:
                continue
            out += [(k, exp, wrong, i, lang) for i, v in enumerate(exp.values)
                    if not exp.spellings(i, v)]  # fmt: skip
    return out, texts


def _escape_rule(text: str) -> str:
    return re.sub(r"\s*\n\s*", " ", re.sub(r"([\\~=#{}:])", r"\\\1", text))


def pair(
    rounds: int, work: list[Any], slow: Callable[..., Any], fast: Callable[..., Any]
) -> tuple[float, float]:
    """The best time of each over ``rounds`` rounds, the two taken in turn in every round."""
    ts: list[float] = []
    tf: list[float] = []
    for _ in range(rounds):
        t = time.perf_counter()
        for w in work:
            slow(*w)
        ts.append(time.perf_counter() - t)
        t = time.perf_counter()
        for w in work:
            fast(*w)
        tf.append(time.perf_counter() - t)
    return min(ts), min(tf)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--kind", dest="kinds", action="append", help="repeatable (default: ten)")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--lang", default="de", choices=["de", "en"])
    args = ap.parse_args(argv)
    kinds = args.kinds or list(DEFAULT_KINDS)
    work, texts = fields(kinds, args.seeds, args.lang)
    same = [lms._numerical_fractions(*w) == lms.numerical_field(*w) for w in work]
    if not all(same):
        sys.exit(f"lms_bench: {same.count(False)} fields differ between the two ways")
    on_ints = sum(lms._numerical_scaled(*w) is not None for w in work)
    answers = sum(len(lms.numerical_field(*w).answers) for w in work)
    print(f"{len(work):,} numeric fields ({answers:,} answers) of {len(kinds)} kinds × "
          f"{args.seeds} seeds; {on_ints:,} built on integers, the others with "
          "Fractions")  # fmt: skip
    slow, fast = pair(args.rounds, work, lms._numerical_fractions, lms.numerical_field)
    print(f"  fields with Fractions {slow:.3f} s, as the exports build them {fast:.3f} s: "
          f"{slow / fast:.2f}x (best of {args.rounds}, in turn)")  # fmt: skip
    one = [(t,) for t in texts]
    if any(_escape_rule(t) != gift.gift_escape(t) for t in texts):
        sys.exit("lms_bench: gift_escape differs from the rule")
    slow, fast = pair(args.rounds, one, _escape_rule, gift.gift_escape)
    size = sum(map(len, texts))
    print(f"  GIFT escaping of {len(texts):,} statements ({size:,} characters): the rule as "
          f"a pattern {slow * 1e3:.1f} ms, gift_escape {fast * 1e3:.1f} ms: "
          f"{slow / fast:.1f}x")  # fmt: skip


if __name__ == "__main__":
    main()
