"""Benchmark of ``cgtutor grade`` (issue 4): answers per second, wall time, peak memory, and
the ratio to a slow baseline that reads every answer with sympy.

Usage::

    python benchmarks/grade_bench.py            # 1,000,000 rows
    python benchmarks/grade_bench.py --quick    # 100,000 rows
    python benchmarks/grade_bench.py --rows 300000 --jobs 1 --jobs 2 --students 300
    python benchmarks/grade_bench.py --diverse 3600   # diverse answers against parse_expr
    python benchmarks/grade_bench.py --diverse 2000 --block 1   # answer by answer only
    python benchmarks/grade_bench.py --memory 160000  # RSS on distinct long answers

It builds, in a temporary folder, a sheet with one shared exercise of every kind that loads
(each with its own ``seed``), plus seed-less exercises of the cheap kinds that become
per-student variants (``seed`` + ``per_student = true`` + a ``students`` roster), and an answers
CSV mixing correct answers (English and German forms), every misconception's answer, partial
answers, random wrong numbers, unparseable text, unknown students and exercises, malformed rows
and blank lines. Then it runs ``python -m cgtutor grade`` in a subprocess per ``--jobs`` value
(each under its own small parent, so ``ru_maxrss`` of the children is that run's peak).

THE SYMPY BASELINE (the only place where text is parsed with sympy, and only text this script
generated itself, never user input): each component of a numeric answer is read with
``sympy.parse_expr`` and the same verdict rule (:func:`cgtutor.kinds.base.grade_values`) is
applied; it is timed on a subsample and extrapolated per row; its verdicts are checked against
``cgtutor.grading.grader.Grader`` on that subsample.

DIVERSE ANSWERS (``--diverse N``): N distinct answers of the right shape to the numeric variants
of the same sheet (no two alike, so no answer cache helps): random decimals to the key's
places with a point or a German comma, fractions ``p/q``, roots ``a√b`` and ``√b/c``, the key's
and a misconception's values mixed with wrong ones, and right answers. In process, each answer
is graded by a :class:`~cgtutor.grading.grader.Grader` whose variants are prepared beforehand
(as they are after the first rows of a real run), and, interleaved with it answer by answer (not
after it, so both see the same machine), its components are read by sympy's ``parse_expr``
alone (no verdict: the cost of reading them only; ``√b`` written ``sqrt(b)``, a decimal comma
as a point). With ``--block K`` the two alternate in blocks of K answers instead: each then
runs on what it left in the CPU's caches, as a batch of answers does (answer by answer, each
grading starts after a ``parse_expr`` call, which costs the grader about twice its time
here, and ``parse_expr`` little: docs/performance.md). Without ``--block`` it runs both,
answer by answer and in blocks of 100, one after the other in the same run (``--block`` is
repeatable). For each it prints the median and mean time per answer of both and their
ratios, in this thread's CPU time (what other processes on a shared machine disturb least)
and in wall time, and how many answers the fast path decided.
"""

from __future__ import annotations

import argparse
import csv
import json
import random
import re
import subprocess
import sys
import tempfile
import time
from fractions import Fraction
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from cgtutor.answers import Scalar, canonical_text  # noqa: E402
from cgtutor.grading.grader import Grader  # noqa: E402
from cgtutor.kinds import get_kind, kind_names  # noqa: E402
from cgtutor.kinds.base import grade_values  # noqa: E402
from cgtutor.records import replace  # noqa: E402
from cgtutor.sheets.sheet import Sheet, dump_sheet, generate, load_sheet  # noqa: E402
from cgtutor.sheets.variants import resolve_variant  # noqa: E402

#: Kinds whose variants are cheap to generate: these get per-student variants.
PER_STUDENT_KINDS = ("mipmap", "mesh-count")
GARBAGE = ("abc", "1,5,2", "sqrt(", "=SUM(A1)", "", "1 / / 2", "ⅷ", "0x1F", "--1", "NaN",
           "1e999", "(1, 2", "\u200b1")  # fmt: skip


def build_sheet(folder: Path, students: int) -> Path:
    exercises = []
    for i, name in enumerate(kind_names()):
        try:
            get_kind(name)
            exercises.append(generate(name, 1000 + i, ex_id=f"{name}-shared"))
        except Exception as e:  # a kind still being written: leave it out
            print(f"  (kind {name} left out: {type(e).__name__}: {e})", file=sys.stderr)
    for name in PER_STUDENT_KINDS:
        exercises.append(replace(generate(name, 1, ex_id=f"{name}-own"), seed=None))
    sheet = Sheet(title="grade benchmark", lang="de", exercises=exercises, seed=4242,
                  meta={"per_student": True,
                        "students": [f"s{n:05d}" for n in range(students)]})  # fmt: skip
    path = folder / "sheet.toml"
    path.write_text(dump_sheet(sheet), encoding="utf-8")
    return path


class _Variant:
    def __init__(self, ex: Any):
        k = get_kind(ex.kind)
        self.exp = k.expected(ex.params)
        self.texts = [self.exp.canonical("en"), self.exp.canonical("de")]
        self.mis = [self.exp.text_for(m.values, lang) for m in k.misconceptions(ex.params)
                    for lang in ("en", "de")]  # fmt: skip
        self.numeric = self.exp.choices is None and ex.kind != "wrap"


def build_answers(path: Path, sheet_path: Path, rows: int, students: int, seed: int = 1) -> dict:
    sheet = load_sheet(sheet_path)
    rng = random.Random(seed)
    ids = [e.id for e in sheet.exercises]
    roster = [f"s{n:05d}" for n in range(students)]
    cache: dict[tuple[str, str], _Variant] = {}
    counts: dict[str, int] = {}

    def variant(st: str, ex: str) -> _Variant:
        key = (st, ex) if ex.endswith("-own") else ("", ex)
        v = cache.get(key)
        if v is None:
            v = cache[key] = _Variant(resolve_variant(sheet, st, ex))
        return v

    with open(path, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student", "exercise", "answer"])
        for _ in range(rows):
            st = rng.choice(roster)
            ex = rng.choice(ids)
            r = rng.random()
            if r < 0.01:
                f.write("\n")
                cat = "blank"
            elif r < 0.03:
                w.writerow([st, ex] if rng.random() < 0.5 else [st, ex, "1", "2"])
                cat = "malformed"
            elif r < 0.045:
                w.writerow([st, "no-such-exercise", "1"])
                cat = "unknown-exercise"
            elif r < 0.06:
                w.writerow([f"x{rng.randrange(10**6)}", rng.choice(ids[-2:]), "1"])
                cat = "unknown-student"
            else:
                v = variant(st, ex)
                r2 = rng.random()
                if r2 < 0.45:
                    text, cat = rng.choice(v.texts), "correct"
                elif r2 < 0.65 and v.mis:
                    text, cat = rng.choice(v.mis), "misconception"
                elif r2 < 0.9 and v.numeric:
                    vals = [_number(x) for x in v.exp.values]
                    for j in rng.sample(range(len(vals)), rng.randint(1, len(vals))):
                        vals[j] = _number(Fraction(rng.randint(-999, 9999), 100))
                    sep = rng.choice([" ", ", ", "; "])
                    text, cat = sep.join(vals), "partial/wrong"
                else:
                    text, cat = rng.choice(GARBAGE), "garbage"
                w.writerow([st, ex, text])
            counts[cat] = counts.get(cat, 0) + 1
    return counts


def _number(x: Any) -> str:
    """A wrong answer's number, written with a point and two places: on the German sheet a
    point before exactly three digits (``81.170``) is refused as ambiguous (docs/usage.md),
    which would turn these rows into unparseable ones."""
    if isinstance(x, Fraction) and x.denominator == 1:
        return str(x.numerator)
    return f"{float(x):.2f}"


# -- the sympy baseline -------------------------------------------------------------------
_SPLIT = re.compile(r"[;\s]+|,\s+")


def sympy_check(
    kind: Any, params: Any, exp: Any, wrong: Any, text: str, lang: str
) -> tuple[str, str | None]:
    """BASELINE ONLY: read each component with sympy.parse_expr (benchmark-generated text)."""
    import sympy
    from sympy.parsing.sympy_parser import parse_expr

    parts = [p for p in _SPLIT.split(text.strip()) if p]
    if not parts:
        return "unparseable", "format"
    vals = []
    for p in parts:
        try:
            e = parse_expr(p.replace(",", "."), evaluate=True)
        except Exception:
            return "unparseable", "format"
        try:
            if isinstance(e, sympy.Rational):
                q = Fraction(int(e.p), int(e.q))
                vals.append(Scalar(float(q), q))
            elif isinstance(e, sympy.Float):
                q = Fraction(p.replace(",", "."))  # a decimal literal, read exactly
                vals.append(Scalar(float(q), q))
            elif e.is_number and e.is_real:
                vals.append(Scalar(float(e), None))
            else:
                return "unparseable", "format"
        except (OverflowError, ValueError, TypeError):
            return "unparseable", "format"
    try:
        res = grade_values(kind, params, exp, vals, lang, wrong)
    except Exception:
        return "unparseable", "format"
    return str(res.verdict), res.code


def baseline(answers: Path, sheet_path: Path, sample: int) -> dict[str, Any]:
    sheet = load_sheet(sheet_path)
    grader = Grader(sheet)
    rows = []
    with open(answers, encoding="utf-8", newline="") as f:
        for row in csv.reader(f):
            # numeric answers only (the baseline's domain): no garbage, which sympy reads
            # differently by design (it accepts "0x1F", "--1")
            if len(row) == 3 and row[1] != "exercise" and row[2] not in GARBAGE:
                rows.append(row)
            if len(rows) >= sample * 3:
                break
    rng = random.Random(7)
    picked = []
    prepared: dict[tuple[str, str], Any] = {}
    for st, ex, text in rng.sample(rows, min(len(rows), sample * 3)):
        try:
            e = resolve_variant(sheet, st, ex)
        except Exception:
            continue
        k = get_kind(e.kind)
        # the baseline reads numbers only: no choices, no kind that reads words of its own
        # (wrap's border, envmap's faces; Kind.fast_parse is False for those)
        if not k.fast_parse or k.expected(e.params).choices is not None:
            continue
        key = (st if ex.endswith("-own") else "", ex)
        if key not in prepared:
            exp = k.expected(e.params)
            prepared[key] = (k, e.params, exp, k.misconceptions(e.params))
        picked.append((key, st, ex, text))
        if len(picked) >= sample:
            break
    import sympy  # noqa: F401  (import time is not counted)

    t0 = time.perf_counter()
    slow = [sympy_check(*prepared[key], text, sheet.lang) for key, _, _, text in picked]
    t1 = time.perf_counter()
    agree = 0
    for (_, st, ex, text), (verdict, code) in zip(picked, slow):
        r = grader.grade(st, ex, text)
        agree += (r[1], r[3] or None) == (verdict, code)
    return {"rows": len(picked), "seconds": t1 - t0, "per_row_us": (t1 - t0) / len(picked) * 1e6,
            "agree": agree}  # fmt: skip


# -- diverse answers against parse_expr alone ---------------------------------------------------
def _diverse_number(rng: random.Random, key: Any, places: int, lang: str) -> tuple[str, str]:
    """One component: (the text a student writes, the same number as parse_expr reads it)."""
    r = rng.random()
    if r < 0.45:  # a decimal of the key's magnitude and places
        scale = max(1.0, abs(float(key)) * 2)
        x = rng.uniform(-0.2 * scale, scale)
        t = f"{x:.{places}f}" if places > 0 else str(round(x))
        return (t.replace(".", ",") if lang == "de" else t), t
    if r < 0.65:  # a fraction
        q = rng.randint(2, 40)
        t = f"{rng.randint(-q, 3 * q)}/{q}"
        return t, t
    if r < 0.8:  # a root
        b = rng.choice((2, 3, 5, 6, 7, 10, 11, 13, 14, 17))
        if rng.random() < 0.5:
            a = rng.randint(2, 9)
            return f"{a}√{b}", f"{a}*sqrt({b})"
        c = rng.randint(2, 9)
        return f"√{b}/{c}", f"sqrt({b})/{c}"
    if r < 0.9:  # a whole number
        t = str(rng.randint(-20, 300))
        return t, t
    t = f"{float(key):.{max(places, 1) + 2}f}"  # the key, more precisely than asked
    return (t.replace(".", ",") if lang == "de" else t), t


def diverse_answers(sheet: Sheet, n: int, seed: int = 22) -> list[tuple[str, str, str, str]]:
    """``n`` distinct (student, exercise, text, text for parse_expr) of the right shape."""
    rng = random.Random(seed)
    variants = []
    for ex in sheet.exercises:
        st = "s00000" if ex.seed is None else "s00001"
        e = resolve_variant(sheet, st, ex.id)
        k = get_kind(e.kind)
        exp = k.expected(e.params)
        if not k.fast_parse or exp.choices is not None:
            continue  # parse_expr reads numbers only (no choices, no words of a kind's own)
        places = exp.tolerance.canonical_places() if exp.tolerance.kind == "places" else 0
        wrong = [m.values for m in k.misconceptions(e.params)]
        variants.append((st, ex.id, exp, places or 0, wrong))
    out: list[tuple[str, str, str, str]] = []
    seen: set[tuple[str, str]] = set()
    while len(out) < n:
        st, ex_id, exp, places, wrong = rng.choice(variants)
        lang = rng.choice(("de", "de", "en"))
        sep = "; " if lang == "de" else rng.choice(("; ", ", ", " "))
        r = rng.random()
        base = list(exp.values)
        if r < 0.15 and wrong:  # a misconception's values, some components replaced
            base = list(rng.choice(wrong))
        parts = []
        for v in base:
            if r < 0.1:  # a right answer, written to the key's places
                t = canonical_text([v], lang=lang, places=exp.tolerance.canonical_places())
                parts.append((t, t.replace(",", ".")))
            else:
                parts.append(_diverse_number(rng, v, places, lang))
        text = sep.join(p for p, _ in parts)
        if (ex_id, text) in seen:
            continue
        seen.add((ex_id, text))
        out.append((st, ex_id, text, " ".join(p for _, p in parts)))
    return out


def bench_diverse(sheet_path: Path, n: int, block: int = 1) -> None:
    import statistics

    import sympy  # noqa: F401  (import time is not counted)
    from sympy.parsing.sympy_parser import parse_expr

    sheet = load_sheet(sheet_path)
    answers = diverse_answers(sheet, n)
    grader = Grader(sheet)
    for st, ex in {(a[0], a[1]) for a in answers}:  # the variants, prepared beforehand
        grader.grade(st, ex, "\x00")
    stats0 = dict(grader.stats)
    pc, cpu = time.perf_counter_ns, time.thread_time_ns
    t_grade: list[int] = []
    t_parse: list[int] = []
    c_grade: list[int] = []
    c_parse: list[int] = []
    for k in range(0, n, block):  # interleaved: answer by answer, or block by block
        chunk = answers[k : k + block]
        for st, ex, text, _ in chunk:
            c0, t0 = cpu(), pc()
            grader.grade(st, ex, text)
            c_grade.append(cpu() - c0)
            t_grade.append(pc() - t0)
        for *_, sym in chunk:
            c0, t0 = cpu(), pc()
            for p in sym.split():
                parse_expr(p, evaluate=True)
            c_parse.append(cpu() - c0)
            t_parse.append(pc() - t0)
    fast = grader.stats["fast"] - stats0["fast"]
    full = grader.stats["full"] - stats0["full"]
    how = "answer by answer" if block == 1 else f"in blocks of {block} answers"
    print(f"diverse answers: {n:,} distinct answers to {len({a[1] for a in answers})} numeric "
          f"exercises (e.g. {answers[0][2]!r}, {answers[1][2]!r}, {answers[2][2]!r}); "
          f"fast path {fast:,}, full grammar {full:,}; interleaved {how}")  # fmt: skip
    # CPU time of this thread is what a shared machine leaves least disturbed (a wall-clock
    # figure also holds the time slices other processes took); both are printed.
    for what, tg, tp in (("CPU time", c_grade, c_parse), ("wall time", t_grade, t_parse)):
        mg, mp = statistics.median(tg) / 1e3, statistics.median(tp) / 1e3
        sg, sp = sum(tg) / 1e3 / n, sum(tp) / 1e3 / n
        q = statistics.quantiles(tg, n=100)
        print(f"  {what}: cgtutor Grader median {mg:,.1f} µs, mean {sg:,.1f} µs, "
              f"p99 {q[98] / 1e3:,.0f} µs per answer; parse_expr alone median {mp:,.1f} µs, "
              f"mean {sp:,.1f} µs; ratio parse_expr / cgtutor {mp / mg:,.1f}x (medians), "
              f"{sp / sg:,.1f}x (means)")  # fmt: skip


def bench_memory(sheet_path: Path, n: int) -> None:
    """One Grader fed ``n`` distinct long answers from a generator (nothing else holds them):
    its resident size and CPU time per answer at eight points of the run."""
    sheet = load_sheet(sheet_path)
    targets = sorted(
        {(a[0], a[1], a[2].count(";") + 1) for a in diverse_answers(sheet, 400) if ";" in a[2]}
    )

    def rss_mb() -> float:
        return int(Path("/proc/self/statm").read_text().split()[1]) * 4096 / 2**20

    def answers() -> Any:
        rng = random.Random(22)
        for i in range(n):
            st, ex, k = targets[i % len(targets)]
            # k components of about 60 digits each, a German comma: none alike
            parts = [f"{rng.randint(0, 9)},{rng.getrandbits(190):058d}"[:62] for _ in range(k)]
            yield st, ex, "; ".join(parts)

    grader = Grader(sheet)
    t = time.process_time()
    chars = 0
    for i, (st, ex, text) in enumerate(answers(), 1):
        chars += len(text)
        grader.grade(st, ex, text)
        if i % max(1, n // 8) == 0:
            print(f"  {i:9,d} distinct answers ({chars / i:,.0f} characters each): RSS "
                  f"{rss_mb():6.1f} MB, {(time.process_time() - t) / i * 1e6:,.0f} µs CPU an "
                  f"answer; {grader.stats}", flush=True)  # fmt: skip


# -- running cgtutor grade ------------------------------------------------------------------
_PARENT = (
    "import resource, subprocess, sys, time, json\n"
    "t = time.perf_counter(); p = subprocess.run(sys.argv[1:]); w = time.perf_counter() - t\n"
    "r = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
    "print(json.dumps({'rc': p.returncode, 'wall': w, 'cpu': r.ru_utime + r.ru_stime,"
    " 'maxrss_kb': r.ru_maxrss}))\n"
)


def run_grade(answers: Path, sheet: Path, out: Path, jobs: int) -> dict[str, Any]:
    cmd = [sys.executable, "-m", "cgtutor", "grade", str(answers), "--sheet", str(sheet),
           "--out", str(out), "--force", "--no-summary", "--jobs", str(jobs)]  # fmt: skip
    p = subprocess.run([sys.executable, "-c", _PARENT, *cmd], capture_output=True, text=True,
                       cwd=ROOT, check=True)  # fmt: skip
    res: dict[str, Any] = json.loads(p.stdout.strip().splitlines()[-1])
    if res["rc"] != 0:
        raise SystemExit(f"cgtutor grade failed ({res['rc']}): {p.stderr}")
    return res


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--quick", action="store_true", help="100,000 rows")
    ap.add_argument("--students", type=int, default=300)
    ap.add_argument("--jobs", type=int, action="append", help="repeatable (default: 1 and 2)")
    ap.add_argument("--sample", type=int, default=2_000, help="rows for the sympy baseline")
    ap.add_argument("--keep", type=Path, default=None, help="folder to keep the files in")
    ap.add_argument("--diverse", type=int, default=0, metavar="N",
                    help="only the diverse-answers benchmark, with N answers")  # fmt: skip
    ap.add_argument("--block", type=int, action="append", metavar="K",
                    help="with --diverse: alternate blocks of K answers (1: answer by answer, "
                    "each right after the other's work); repeatable (default: 1, 100)")  # fmt: skip
    ap.add_argument("--memory", type=int, default=0, metavar="N",
                    help="only the memory run: N distinct long answers to one Grader")  # fmt: skip
    args = ap.parse_args(argv)
    rows = 100_000 if args.quick else args.rows
    jobs = args.jobs or [1, 2]
    folder = args.keep or Path(tempfile.mkdtemp(prefix="grade-bench-"))
    folder.mkdir(parents=True, exist_ok=True)
    print(f"folder: {folder}")
    sheet = build_sheet(folder, args.students)
    if args.diverse:
        for block in args.block or [1, 100]:
            bench_diverse(sheet, args.diverse, max(1, block))
        return
    if args.memory:
        bench_memory(sheet, args.memory)
        return
    answers = folder / "answers.csv"
    t = time.perf_counter()
    mix = build_answers(answers, sheet, rows, args.students)
    print(f"built {rows:,} rows ({answers.stat().st_size / 1e6:.1f} MB) in "
          f"{time.perf_counter() - t:.1f} s; mix: {mix}")  # fmt: skip
    reports = []
    walls = {}
    for j in jobs:
        out = folder / f"report-j{j}.csv"
        res = run_grade(answers, sheet, out, j)
        reports.append(out)
        walls[j] = res["wall"]
        print(
            f"cgtutor grade --jobs {j}: {res['wall']:.2f} s wall, {res['cpu']:.2f} s CPU "
            f"(all processes), {rows / res['wall']:,.0f} answers/s, "
            f"peak RSS {res['maxrss_kb'] / 1024:.0f} MB (largest process)"
        )
    if len(reports) > 1:
        same = len({p.read_bytes() for p in reports}) == 1
        print(f"reports identical across --jobs {jobs}: {same}")
    b = baseline(answers, sheet, args.sample)
    print(
        f"sympy baseline: {b['rows']:,} numeric rows in {b['seconds']:.2f} s = "
        f"{b['per_row_us']:,.0f} µs/row -> {b['per_row_us'] * rows / 1e6:,.0f} s for "
        f"{rows:,} rows; verdicts agree on {b['agree']:,}/{b['rows']:,}"
    )
    for j, wall in walls.items():
        print(
            f"ratio (sympy baseline extrapolated / cgtutor grade --jobs {j}): "
            f"{b['per_row_us'] * rows / 1e6 / wall:,.0f}x"
        )


if __name__ == "__main__":
    main()
