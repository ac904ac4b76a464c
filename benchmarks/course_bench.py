"""Benchmark of a whole course (issue 22): ``cgtutor sheet`` for a roster and every export of
the sheet it writes, each command in its own subprocess, with its wall time and peak memory.

Usage::

    python benchmarks/course_bench.py                      # 1,000 students × 10 kinds
    python benchmarks/course_bench.py --students 200 --repeat 3
    python benchmarks/course_bench.py --kind phong --kind mipmap --students 1000

It writes, in a temporary folder, a roster CSV of ``--students`` ids and runs
``python -m cgtutor sheet --kind K1 … --roster students.csv --seed 22 -o course/course.toml``
(a secret sheet: a course secret is created beside it, as an instructor's first run does), then
``python -m cgtutor export course/course.toml --format F -o FILE`` for every format ``export``
offers (Markdown and LaTeX also with ``--solutions``), then ``python -m cgtutor grade
answers.csv --sheet course/course.toml --out report.csv`` of every student's every exercise
answered with the key's own text (:func:`write_answers`). ``sheet`` writes the variants file
beside the sheet (docs/sheets.md), which the exports and ``grade`` read; ``--no-variants-file``
deletes it after ``sheet``, so that every command draws the variants again (as before it
existed). Each command runs under a small parent
process of its own, so ``resource.getrusage(RUSAGE_CHILDREN).ru_maxrss`` is that command's
peak resident memory. ``--repeat N`` runs every command N times and prints the best wall time
(the machine is shared: the fastest run is the least disturbed one) and the largest peak.
``--jobs N`` passes ``--jobs N`` to every command (repeated, ``--jobs 1 --jobs 2``: each command
runs with each in turn, and the speed-up over the first is printed): the CPU time printed is
then that of every process of the command (its workers are waited for), and the peak RSS that
of its largest process (``ru_maxrss`` of the children is the largest child's, not a sum).

The default kinds are ten of the eighteen, from every part of the lecture (lighting, shading,
texturing, maps); ``--kind`` chooses others. A kind whose exercises GIFT cannot carry (several
values and no whole wrong answer) makes ``export --format gift`` fail with its message; that
is printed, not hidden.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent

#: Ten kinds from every part of the lecture.
DEFAULT_KINDS = (
    "diffuse",
    "phong",
    "gouraud",
    "shading-count",
    "texcoord",
    "wrap",
    "mipmap",
    "bilinear",
    "envmap",
    "bump",
)
#: Every export ``cgtutor export`` offers (format, extra options, file suffix).
EXPORTS = (
    ("markdown", (), ".md"),
    ("markdown", ("--solutions",), ".solutions.md"),
    ("latex", (), ".tex"),
    ("latex", ("--solutions",), ".solutions.tex"),
    ("moodle-xml", (), ".xml"),
    ("gift", (), ".gift.txt"),
    ("json", (), ".json"),
)
#: The targets of issue 22, per command.
TARGET_SECONDS = 10.0
TARGET_MB = 200.0

_PARENT = (
    "import resource, subprocess, sys, time, json\n"
    "t = time.perf_counter()\n"
    "p = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)\n"
    "w = time.perf_counter() - t\n"
    "r = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
    "print(json.dumps({'rc': p.returncode, 'wall': w, 'cpu': r.ru_utime + r.ru_stime,"
    " 'maxrss_kb': r.ru_maxrss, 'err': p.stderr.decode('utf-8', 'replace')[-400:]}))\n"
)


def run(cmd: list[str], cwd: Path) -> dict[str, Any]:
    """Run ``cmd`` under its own parent; its wall time, CPU time and peak RSS."""
    p = subprocess.run([sys.executable, "-c", _PARENT, *cmd], capture_output=True, text=True,
                       cwd=cwd, check=True)  # fmt: skip
    out: dict[str, Any] = json.loads(p.stdout.strip().splitlines()[-1])
    return out


def write_answers(key_file: Path, answers: Path) -> None:
    """An answers file of the course: every student's every exercise, answered with the
    key's own text in the sheet's language (``grade`` of a whole course, right answers)."""
    import csv

    key = json.loads(key_file.read_text(encoding="utf-8"))
    lang = key.get("lang", "de")
    with answers.open("w", encoding="utf-8", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student", "exercise", "answer"])
        for student, entries in key["students"].items():
            for ex_id, entry in entries.items():
                w.writerow([student, ex_id, entry["canonical"][lang]])


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        load = "load average " + ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = ""
    return (f"{os.cpu_count()} cores, {cpu}, Python {platform.python_version()}, "
            f"{platform.system()} {platform.release()}; {load}")  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--students", type=int, default=1000)
    ap.add_argument("--kind", dest="kinds", action="append", help="repeatable (default: ten kinds)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per command (best wall)")
    ap.add_argument("--only", action="append", help="run only these commands (sheet, FORMAT)")
    ap.add_argument("--keep", type=Path, default=None, help="folder to keep the files in")
    ap.add_argument(
        "--no-variants-file",
        action="store_true",
        help="delete the variants file after sheet (every command draws again)",
    )
    ap.add_argument("--jobs", type=int, action="append",
                    help="--jobs of every command (worker processes; 0: one per CPU); "
                    "repeatable: each command runs with each, in turn (default: 1)")  # fmt: skip
    args = ap.parse_args(argv)
    kinds = args.kinds or list(DEFAULT_KINDS)
    jobs = args.jobs or [1]
    folder = args.keep or Path(tempfile.mkdtemp(prefix="course-bench-"))
    folder.mkdir(parents=True, exist_ok=True)
    roster = folder / "students.csv"
    roster.write_text(
        "student,name\n" + "".join(f"s{n:05d},Student {n}\n" for n in range(args.students)),
        encoding="utf-8",
    )
    py = [sys.executable, "-m", "cgtutor"]
    sheet = folder / "course" / "course.toml"
    sheet_cmd = [*py, "sheet", *(a for k in kinds for a in ("--kind", k)), "--roster",
                 str(roster), "--seed", "22", "-o", str(sheet), "--solutions-dir",
                 str(folder / "solutions"), "--force"]  # fmt: skip
    commands: list[tuple[str, list[str], Path | None]] = [("sheet", sheet_cmd, None)]
    for fmt, extra, suffix in EXPORTS:
        target = folder / f"export{suffix}"
        name = " ".join([fmt, *extra])
        commands.append((name, [*py, "export", str(sheet), "--format", fmt, *extra, "-o",
                                str(target), "--force"], target))  # fmt: skip
    answers, report = folder / "answers.csv", folder / "report.csv"
    commands.append(("grade", [*py, "grade", str(answers), "--sheet", str(sheet), "--out",
                               str(report), "--force"], report))  # fmt: skip
    print(f"machine: {machine()}")
    print(f"folder: {folder}")
    n = args.students * len(kinds)
    print(f"{args.students:,} students × {len(kinds)} kinds ({', '.join(kinds)}) = {n:,} "
          f"variants; best of {args.repeat} run(s) each; --jobs "
          f"{', '.join(map(str, jobs))}{' in turn' if len(jobs) > 1 else ''}")  # fmt: skip
    ok = True
    for name, cmd, target in commands:
        if args.only and name.split()[0] not in args.only and name not in args.only:
            continue
        first_wall = None
        for j in jobs:
            if name == "grade" and not answers.exists():
                write_answers(folder / "solutions" / "course.key.json", answers)
            runs = [run([*cmd, "--jobs", str(j)], ROOT) for _ in range(args.repeat)]
            failed = [r for r in runs if r["rc"] != 0]
            if failed:
                print(f"{name:22s} FAILED (exit {failed[0]['rc']}): {failed[0]['err'].strip()}")
                ok = False
                if name == "sheet":
                    return 1
                continue
            if name == "sheet" and args.no_variants_file:
                (sheet.parent / ".course.variants.jsonl").unlink(missing_ok=True)
            wall = min(r["wall"] for r in runs)
            mb = max(r["maxrss_kb"] for r in runs) / 1024
            size = ""
            if target is not None and target.exists():
                size = f", {target.stat().st_size / 1e6:.1f} MB written"
            elif name == "sheet":
                total = sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())
                size = f", {total / 1e6:.1f} MB in the folder"
            within = wall <= TARGET_SECONDS and mb <= TARGET_MB
            ok &= within
            walls = "/".join(f"{r['wall']:.1f}" for r in runs)
            cpu = min(r["cpu"] for r in runs)
            first_wall = first_wall or wall
            gain = f", {first_wall / wall:.2f}× --jobs {jobs[0]}" if j != jobs[0] else ""
            label = f"{name} -j{j}" if len(jobs) > 1 else name
            print(f"{label:26s} {wall:6.2f} s wall (runs {walls} s), {cpu:6.2f} s CPU, "
                  f"peak RSS {mb:5.0f} MB{size}{gain}  {'ok' if within else 'ABOVE'} "
                  f"(≤ {TARGET_SECONDS:.0f} s, ≤ {TARGET_MB:.0f} MB)")  # fmt: skip
    if args.keep is None:
        shutil.rmtree(folder, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
