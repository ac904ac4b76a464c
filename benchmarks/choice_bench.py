"""Multiple choice at chance (issue 21): can a student who knows nothing find the key?

Usage::

    python benchmarks/choice_bench.py                 # 200 seeds, every kind
    python benchmarks/choice_bench.py --seeds 50 --kinds wrap --kinds atlas

Two strategies, for every kind and every seed 0 … N−1 (``kind.generate(random.Random(seed))``):

majority (GIFT)
    An answer of several values is exported to GIFT as one multiple-choice question: the key
    and the wrong whole answers of :func:`cgtutor.outputs.feedback.whole_wrongs`. The
    student takes the most common value of each component and picks the option that holds
    the most of them (:func:`cgtutor.outputs.feedback.majority_scores`; ties: uniformly
    among the best). Reported: the expected number of keys picked, against chance (the sum
    of 1/options).
sweep (practice)
    A multiple-choice exercise answered A, B, C, … in ``cgtutor practice`` with as many
    attempts as options: the mean score, against chance (the mean of 1/options).

Target: neither strategy above chance on any kind.
"""

from __future__ import annotations

import argparse
import random
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from cgtutor.kinds import get_kind, kind_names  # noqa: E402
from cgtutor.outputs.feedback import choice_distractors, majority_scores  # noqa: E402
from cgtutor.tutor import Session, Settings  # noqa: E402


class _Sweep:
    """A terminal that answers the options in order, then quits."""

    def __init__(self, lines: list[str]):
        self.lines = lines

    def ask(self, prompt: str) -> str | None:
        return self.lines.pop(0) if self.lines else None

    def __getattr__(self, name: str):  # keys, exercise, result, solution, hint, say, summary
        return lambda *a, **k: None


def measure(name: str, seeds: int) -> dict[str, float]:
    kind = get_kind(name)
    out = {"questions": 0, "picked": 0.0, "chance": 0.0, "sweeps": 0, "sweep": 0.0, "sc": 0.0}
    for seed in range(seeds):
        params = kind.generate(random.Random(seed))
        exp = kind.expected(params)
        if exp.choices is not None:
            session = Session(_Sweep([*exp.choices, "q"]), [(name, seed)], lang="en",
                              settings=Settings(attempts=len(exp.choices)))  # fmt: skip
            log = session.run()
            out["sweeps"] += 1
            out["sweep"] += log.exercises[0].best
            out["sc"] += 1 / len(exp.choices)
            continue
        if len(exp.values) < 2:
            continue
        wrong = kind.misconceptions(params)
        others = [v for _, v in choice_distractors(kind, exp, wrong, "en")]
        if not others:
            continue
        score = majority_scores(exp, [tuple(exp.values), *others])
        best = [j for j, s in enumerate(score) if s == max(score)]
        out["questions"] += 1
        out["picked"] += (1 / len(best)) if 0 in best else 0.0
        out["chance"] += 1 / (len(others) + 1)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=200)
    ap.add_argument("--kinds", action="append", default=None)
    a = ap.parse_args(argv)
    names = a.kinds or kind_names()
    print(f"Multiple choice by a student who knows nothing, seeds 0–{a.seeds - 1} per kind")
    print(f"{'kind':16s} {'GIFT questions':>14s} {'majority':>9s} {'chance':>7s}"
          f" {'sweeps':>7s} {'sweep':>6s} {'chance':>7s}  target")  # fmt: skip
    ok = True
    for name in names:
        m = measure(name, a.seeds)
        q, s = m["questions"], m["sweeps"]
        maj = f"{m['picked'] / q:9.3f} {m['chance'] / q:7.3f}" if q else f"{'–':>9s} {'–':>7s}"
        sw = f"{m['sweep'] / s:6.3f} {m['sc'] / s:7.3f}" if s else f"{'–':>6s} {'–':>7s}"
        met = m["picked"] <= m["chance"] + 1e-9 and m["sweep"] <= m["sc"] + 1e-9
        ok &= met
        print(f"{name:16s} {q:14d} {maj} {s:7d} {sw}  {'met' if met else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
