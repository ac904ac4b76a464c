"""The diagnostics benchmark (issue 21): are the mistakes students make named truly?

Usage::

    python benchmarks/diagnose_bench.py                      # 200 seeds, every catalogued kind
    python benchmarks/diagnose_bench.py --seeds 50 --kinds diffuse --kinds phong
    python benchmarks/diagnose_bench.py --json               # the figures as JSON
    python benchmarks/diagnose_bench.py --kinds phong --by-model --show 5

For every kind with a catalogue in ``benchmarks/mistakes/`` and every seed 0 … N−1, the
variant ``kind.generate(random.Random(seed))`` is drawn; each modelled mistake computes, from
the parameters and with code of its own (never the kind's misconception code), the answer a
student making it writes. An answer the key's tolerance accepts is skipped (that mistake
cannot be seen in this variant); every other one is written in the kind's answer shape
(``Expected.text_for``) and checked (``kind.check(params, text, lang="en")``), then scored:

true named
    the diagnosis (``CheckResult.code``) is one of the model's true codes, or the answer
    lists several candidate mistakes (the feedback says several mistakes give it) and one
    of them is true;
false named
    a named mistake or null-answer code (anything but None, ``format``, ``wrong-count``)
    that is not true;
none
    no diagnosis (this includes an answer accepted as correct, which is also counted on its
    own as "accepted": a mistaken answer should never be).

"shared" is the part of the true ones named only among several candidates: the answer is
what several different mistakes give, and the feedback says so.

The targets (issue 21): at least 80 % true and at most 1 % false on every kind.
"""

from __future__ import annotations

import argparse
import json
import math
import random
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.mistakes import Model, catalogue  # noqa: E402
from cgtutor.kinds import get_kind, kind_names  # noqa: E402

DEFAULT_SEEDS = 200
#: Codes that are not a diagnosis of a mistake.
NOT_NAMED = (None, "format", "wrong-count")
TRUE_TARGET = 80.0
FALSE_TARGET = 1.0


@dataclass
class Tally:
    """Counts of one kind (or one model, or all kinds together)."""

    answers: int = 0
    true: int = 0
    false: int = 0
    none: int = 0
    accepted: int = 0
    #: True answers named only among several candidates (the feedback says that several
    #: mistakes give this answer).
    shared: int = 0
    #: Variants where the model does not apply or its answer is the key's.
    skipped: int = 0
    #: A few examples of false and unnamed answers: (seed, text, code, candidates).
    false_examples: list[tuple[int, str, str | None, tuple[str, ...]]] = field(default_factory=list)
    none_examples: list[tuple[int, str, str | None, tuple[str, ...]]] = field(default_factory=list)

    def add(self, other: Tally) -> None:
        self.answers += other.answers
        self.true += other.true
        self.false += other.false
        self.none += other.none
        self.accepted += other.accepted
        self.shared += other.shared
        self.skipped += other.skipped

    def pct(self, n: int) -> float:
        return 100.0 * n / self.answers if self.answers else 0.0

    def row(self) -> dict[str, Any]:
        return {
            "answers": self.answers,
            "true_pct": round(self.pct(self.true), 1),
            "false_pct": round(self.pct(self.false), 1),
            "none_pct": round(self.pct(self.none), 1),
            "accepted_pct": round(self.pct(self.accepted), 1),
            "true_among_several_pct": round(self.pct(self.shared), 1),
            "skipped": self.skipped,
        }

    def meets_targets(self) -> bool:
        return self.pct(self.true) >= TRUE_TARGET and self.pct(self.false) <= FALSE_TARGET


def _finite(values: Sequence[Any]) -> bool:
    return all(not isinstance(v, float) or math.isfinite(v) for v in values)


def classify(result: Any, true_codes: frozenset[str]) -> str:
    """ "true", "false" or "none" for one checked mistaken answer (see the module docstring)."""
    code = result.code
    cands = tuple(result.candidates)
    if code in true_codes or (len(cands) > 1 and any(c in true_codes for c in cands)):
        return "true"
    if code not in NOT_NAMED:
        return "false"
    return "none"


def score_answer(
    kind: Any, params: Mapping[str, Any], values: Sequence[Any], true_codes: frozenset[str]
) -> tuple[str, str, Any] | None:
    """(class, text, CheckResult) of one mistaken answer, or None when it is not one (the key's
    tolerance accepts it, or it cannot be written: not finite, wrong length)."""
    exp = kind.expected(params)
    if len(values) != len(exp.values) or not _finite(values):
        return None
    tol = exp.tolerance
    if all(tol.accepts_number(v, k) for v, k in zip(values, exp.values, strict=True)):
        return None
    text = exp.text_for(values, "en")
    r = kind.check(params, text, lang="en")
    return classify(r, true_codes), text, r


def run_kind(
    name: str, models: Sequence[Model], seeds: Sequence[int], examples: int = 0
) -> tuple[Tally, dict[str, Tally]]:
    """The tally of one kind over the seeds, and per model."""
    kind = get_kind(name)
    total = Tally()
    per: dict[str, Tally] = {m.name: Tally() for m in models}
    for seed in seeds:
        params = kind.generate(random.Random(seed))
        for m in models:
            t = per[m.name]
            try:
                values = m.answer(params)
            except Exception as e:  # a model's bug: say which, where
                raise RuntimeError(f"{name}: model {m.name!r} failed on seed {seed}: {e}") from e
            got = None if values is None else score_answer(kind, params, values, m.true_codes)
            if got is None:
                t.skipped += 1
                continue
            cls, text, r = got
            t.answers += 1
            setattr(t, cls, getattr(t, cls) + 1)
            if r.correct:
                t.accepted += 1
            if cls == "true" and len(set(r.candidates)) > 1:
                t.shared += 1
            ex = (seed, text, r.code, tuple(r.candidates))
            if cls == "false" and len(t.false_examples) < examples:
                t.false_examples.append(ex)
            elif cls == "none" and len(t.none_examples) < examples:
                t.none_examples.append(ex)
    for t in per.values():
        total.add(t)
    return total, per


def run(
    kinds: Sequence[str] | None = None, seeds: int = DEFAULT_SEEDS, examples: int = 0
) -> dict[str, tuple[Tally, dict[str, Tally]]]:
    """Kind -> (its tally, per model), for the given kinds (default: every catalogued kind,
    in the lecture's order)."""
    cat = catalogue()
    if kinds is None:
        kinds = [k for k in kind_names() if k in cat]
    missing = [k for k in kinds if k not in cat]
    if missing:
        known = ", ".join(k for k in kind_names() if k in cat)
        raise SystemExit(f"no catalogue for {', '.join(missing)} (catalogued: {known})")
    return {k: run_kind(k, cat[k], range(seeds), examples) for k in kinds}


def _table(results: Mapping[str, tuple[Tally, dict[str, Tally]]], by_model: bool) -> str:
    head = f"{'kind / model':<34} {'answers':>7} {'true %':>7} {'false %':>7} {'none %':>7} "
    head += f"{'accepted %':>10} {'shared %':>8}  targets"
    lines = [head, "-" * len(head)]

    def line(label: str, t: Tally, mark: str = "") -> str:
        r = t.row()
        return (
            f"{label:<34} {r['answers']:>7} {r['true_pct']:>7.1f} {r['false_pct']:>7.1f} "
            f"{r['none_pct']:>7.1f} {r['accepted_pct']:>10.1f} "
            f"{r['true_among_several_pct']:>8.1f}  {mark}"
        )

    overall = Tally()
    for name, (t, per) in results.items():
        overall.add(t)
        lines.append(line(name, t, "met" if t.meets_targets() else "NOT met"))
        if by_model:
            for mname, mt in per.items():
                lines.append(line("  " + mname, mt))
    lines.append("-" * len(head))
    lines.append(line("overall", overall))
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=DEFAULT_SEEDS, help="seeds 0 … N−1 per kind")
    ap.add_argument("--kinds", action="append", nargs="+", help="kinds (default: all)")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--by-model", action="store_true", help="a row per model too")
    ap.add_argument("--show", type=int, default=0, help="print N false/unnamed examples/model")
    args = ap.parse_args(argv)
    if args.seeds < 1:
        ap.error("--seeds must be at least 1")
    kinds = [k for group in args.kinds for k in group] if args.kinds else None
    results = run(kinds, args.seeds, args.show)
    if args.json:
        overall = Tally()
        out: dict[str, Any] = {"seeds": args.seeds, "kinds": {}}
        for name, (t, per) in results.items():
            overall.add(t)
            out["kinds"][name] = {
                **t.row(),
                "meets_targets": t.meets_targets(),
                "models": {m: mt.row() for m, mt in per.items()},
            }
        out["overall"] = overall.row()
        print(json.dumps(out, indent=2, ensure_ascii=False))
        return 0
    print(f"Diagnoses of modelled mistakes, seeds 0–{args.seeds - 1} per kind")
    print(_table(results, args.by_model))
    if args.show:
        for name, (_, per) in results.items():
            for mname, mt in per.items():
                for label, exs in (("FALSE", mt.false_examples), ("none", mt.none_examples)):
                    for seed, text, code, cands in exs:
                        print(f"{label:5} {name}@{seed} {mname}: {text!r} -> {code} {cands}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
