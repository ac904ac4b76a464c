"""Farming the steps (issue 21): what does ``practice --steps`` give an answer with no method?

Usage::

    python benchmarks/step_farming.py                  # 40 seeds, every kind with steps
    python benchmarks/step_farming.py --seeds 10 --kinds diffuse --kinds lod

For every kind whose solution has more than one step and every seed 0 … N−1 (the variant
``practice`` gives, :func:`cgtutor.sheets.sheet.generate`), a real :class:`Session` with
``--steps`` is run, one attempt per step, and after a wrong answer the student types ``w``
(go on with that value, the next steps measured against it). Two strategies:

zeros
    Every step answered with zeros (as many as the step asks).
neighbour
    Every step answered with the key of the same step of the neighbouring variant
    (seed + 1): a classmate's values copied step by step.

Reported per kind: the mean exercise score (the steps' mean) of each, and of the neighbour's
the part that steps credited as follow-through (``of it f-t``). A neighbour's value can be
this variant's key too (counts, indices and levels repeat between variants) or within 10 %
of it (a slip by the evidence rule): that credit is earned by the rule, not farmed. Target:
zeros 0; follow-through from a neighbour's values only where they are a slip.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from cgtutor.kinds import get_kind, kind_names  # noqa: E402
from cgtutor.sheets.sheet import generate  # noqa: E402
from cgtutor.tutor import Session, Settings  # noqa: E402

_STEP = re.compile(r"Step (\d+)/(\d+)")


class _Farmer:
    """A terminal that answers step k with ``answers[k]`` and types ``w`` after a wrong
    answer."""

    def __init__(self, answers: list[str]):
        self.answers = answers
        self.wrong = False

    def ask(self, prompt: str) -> str | None:
        m = _STEP.search(prompt)
        if m is None:
            return "q"
        if self.wrong:
            self.wrong = False
            return "w"
        k = int(m.group(1)) - 1
        return self.answers[k] if k < len(self.answers) else "q"

    def result(self, res, note: str = "") -> None:  # type: ignore[no-untyped-def]
        self.wrong = not res.correct

    def __getattr__(self, name: str):  # keys, exercise, solution, hint, say, summary
        return lambda *a, **k: None


def _score(name: str, seed: int, answers: list[str]) -> tuple[float, float]:
    """The exercise's score and the part of it that steps credited as follow-through."""
    term = _Farmer(answers)
    log = Session(term, [(name, seed)], lang="en", settings=Settings(steps=True)).run()
    ex = log.exercises[0]
    total = sum(s.score for s in ex.steps)
    ft = sum(s.score for s in ex.steps if s.attempts and "follow-through" in s.attempts[-1].basis)
    return ex.best, (ex.best * ft / total if total else 0.0)


def measure(name: str, seeds: int) -> dict[str, float] | None:
    kind = get_kind(name)
    zeros = neighbour = follow = 0.0
    for seed in range(seeds):
        chain = kind.steps(generate(name, seed).params)
        if len(chain) < 2:
            return None
        other = kind.steps(generate(name, seed + 1).params)
        z = [st.expected.text_for([0] * len(st.key), "en") for st in chain]
        nb = [
            st.expected.text_for(o.key, "en") if len(o.key) == len(st.key) else z[k]
            for k, (st, o) in enumerate(zip(chain, other, strict=False))
        ]
        zeros += _score(name, seed, z)[0]
        score, ft = _score(name, seed, nb)
        neighbour += score
        follow += ft
    return {"zeros": zeros / seeds, "neighbour": neighbour / seeds, "follow": follow / seeds}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=40)
    ap.add_argument("--kinds", action="append", default=None)
    args = ap.parse_args()
    print(f"{'kind':<16} {'zeros, w':>9} {'neighbour':>9} {'of it f-t':>9}"
          f"   (mean practice --steps score, {args.seeds} seeds)")  # fmt: skip
    for name in args.kinds or kind_names():
        out = measure(name, args.seeds)
        if out is None:
            continue
        print(f"{name:<16} {out['zeros']:>9.3f} {out['neighbour']:>9.3f} {out['follow']:>9.3f}")


if __name__ == "__main__":
    main()
