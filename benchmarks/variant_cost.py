"""What one variant costs, kind by kind (issues 20 and 22): drawing it (``generate``, which
draws scenes until one separates every named mistake), its worked solution (``explain``) and
its GIFT question (``gift`` of a one-exercise sheet: the statement, the answers with the
mistakes' feedback, the worked solution).

Usage::

    python benchmarks/variant_cost.py                    # 40 seeds per kind, every kind
    python benchmarks/variant_cost.py --seeds 100 --kind phong --kind texture-mapping

Each figure is CPU time of this process per variant (``time.process_time``), over the seeds
1 … N of the kind, in German, after one warm-up variant (seed 0: imports, first caches). The
three are measured in turn on the same variants, so ``explain`` and ``gift`` find the key and
mistakes that ``generate`` computed (as an export does after ``sheet``). The machine is
shared: run it twice and compare figures from one run only.
"""

from __future__ import annotations

import argparse
import time

from cgtutor.kinds import get_kind, kind_names
from cgtutor.outputs import gift
from cgtutor.sheets.sheet import Sheet, generate


def measure(kind: str, seeds: int) -> dict[str, float]:
    """Milliseconds of CPU per variant for generate, explain and gift."""
    k = get_kind(kind)
    warm = generate(kind, 0)
    k.explain(warm.params, "de")
    gift.gift(Sheet(title="w", lang="de", exercises=[warm], meta={"name": "w"}))
    t = time.process_time()
    exs = [generate(kind, s) for s in range(1, seeds + 1)]
    t_gen = time.process_time() - t
    t = time.process_time()
    for ex in exs:
        k.explain(ex.params, "de")
    t_explain = time.process_time() - t
    t = time.process_time()
    gift.gift(Sheet(title="w", lang="de", exercises=exs, meta={"name": "w"}))
    t_gift = time.process_time() - t
    return {
        "generate": t_gen / seeds * 1e3,
        "explain": t_explain / seeds * 1e3,
        "gift": t_gift / seeds * 1e3,
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=40)
    ap.add_argument("--kind", action="append", help="a kind (repeatable; default: all)")
    args = ap.parse_args(argv)
    kinds = args.kind or list(kind_names())
    total = {"generate": 0.0, "explain": 0.0, "gift": 0.0}
    print(f"CPU ms per variant, {args.seeds} seeds a kind (German)")
    print(f"{'kind':16s} {'generate':>9s} {'explain':>9s} {'gift':>9s}")
    for kind in kinds:
        got = measure(kind, args.seeds)
        for key in total:
            total[key] += got[key]
        print(f"{kind:16s} {got['generate']:9.2f} {got['explain']:9.2f} {got['gift']:9.2f}")
    print(f"{'all of them':16s} {total['generate']:9.2f} {total['explain']:9.2f} "
          f"{total['gift']:9.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
