"""How long the exact answers of generated lighting exercises are (issue 12: "exact answers
kept short, as on the slides").

For each of ``--seeds`` seeds per lighting kind, the longest channel of the exact answer as the
worked solution writes it (``solve``'s exact form, split at the channel separator). Prints the
maximum per kind and the share above ``--bound`` characters.

    python tools/exact_lengths.py --seeds 10000 --bound 24
"""

from __future__ import annotations

import argparse
import sys

from cgtutor.answers import fraction_text
from cgtutor.kinds import get_kind
from cgtutor.kinds.lighting import _common as lc
from cgtutor.sheets.sheet import generate


def channel_lengths(kind: str, seed: int) -> list[int]:
    ex = generate(kind, seed)
    sc = lc.scene_of(ex.params)
    if kind != "diffuse":
        every = range(len(sc.lights)) if kind == "phong" else None
        exact = lc.rational_answer(sc, specular=True, ambient=kind == "phong", lights=every)
        if exact is None:
            return [10**6]
        return [len(fraction_text(v)) for v in exact]
    text = get_kind(kind).explain(ex.params, "en").answer_exact  # "(a, b, c)"
    return [len(c.strip()) for c in text.strip("()").split(", ")]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10_000)
    ap.add_argument("--bound", type=int, default=lc.MAX_GENERATED_EXACT)
    ap.add_argument("--kinds", nargs="*", default=["specular", "phong", "diffuse"])
    a = ap.parse_args(argv)
    for kind in a.kinds:
        worst = 0
        above = 0
        for seed in range(a.seeds):
            m = max(channel_lengths(kind, seed))
            worst = max(worst, m)
            above += m > a.bound
        print(
            f"{kind}: {a.seeds:,} seeds, longest channel {worst} characters, "
            f"{above:,} above {a.bound}",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
