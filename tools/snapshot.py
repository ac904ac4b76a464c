"""Record what every command prints and writes, to show that a refactoring changed nothing.

Runs the real entry point (``cgtutor.cli.main``) in process over the shipped sheet and
``--seeds`` seeds per kind: ``list``, ``new`` (text and JSON), ``show``, ``check`` (the key's
own answer, a wrong answer, an unreadable one; text and JSON), ``solve`` in every format,
``practice`` with piped input, ``sheet`` with a roster, ``export`` in every format, ``grade``
(CSV and JSON reports), ``--help`` of every command, and a few errors. Each run is one file
in OUT holding the exit code, stdout, stderr and the files the command wrote.

Usage (from a checkout, with cgtutor importable)::

    python tools/snapshot.py OUT [--seeds 100]
    diff -r OUT_BEFORE OUT_AFTER

Only the command line is used, so the same script records any layout of the package.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

from click.testing import CliRunner

from cgtutor.cli import main

KINDS = (
    "diffuse",
    "specular",
    "phong",
    "shading-count",
    "mesh-count",
    "texture-mapping",
    "texcoord",
    "wrap",
    "mipmap",
    "lod",
    "envmap",
    "atlas",
    "bilinear",
    "trilinear",
    "lightmap",
    "bump",
    "gouraud",
    "phong-shading",
)
SLIDES = ("diffus", "schattierung", "rechteck", "texturkoordinaten", "mipmap")
ROOT = Path(__file__).resolve().parents[1]
COMMANDS = ("list", "new", "show", "check", "solve", "practice", "sheet", "export", "grade")


def run(args: list[str], input: str | None = None) -> tuple[int, str, str]:
    runner = CliRunner()
    with runner.isolation(input=input) as streams:
        try:
            main(list(args))
            code = 0
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    out, err, _ = (s.getvalue().decode("utf-8", "backslashreplace") for s in streams)
    return code, out, err


def _unfingerprinted(path: Path, data: bytes) -> bytes:
    """A variants file (docs/sheets.md) with its code fingerprint and the tags of its signed
    lines masked: both change with every change to the code (a tag also with the course
    secret), the variants, solutions and mistakes it records must not."""
    if not path.name.endswith(".variants.jsonl"):
        return data
    import re

    data = re.sub(rb'^(\{"format": "[^"]*", "code": ")[0-9a-f]{64}"', rb'\1CODE"', data, count=1)
    return re.sub(rb'^(\{"signed": "[^"]*", "tag": ")[0-9a-f]{64}"', rb'\1TAG"', data,
                  flags=re.MULTILINE)  # fmt: skip


class Recorder:
    def __init__(self, out: Path, work: Path) -> None:
        self.out = out
        self.work = work
        self.n = 0

    def record(
        self,
        name: str,
        args: list[str],
        input: str | None = None,
        *,
        given: dict[str, str] | None = None,
        secret: bool = False,
    ) -> tuple[int, str]:
        """Run ``args`` in the emptied work folder holding the files ``given`` (name → text)
        and, with ``secret``, the fixed course secret."""
        for p in self.work.iterdir():
            shutil.rmtree(p) if p.is_dir() else p.unlink()
        for fname, text in (given or {}).items():
            (self.work / fname).write_text(text, "utf-8")
        if secret:
            _write_secret(self.work / "cgtutor-secret")
        code, out, err = run(args, input)
        files = []
        for p in sorted(self.work.rglob("*")):
            if p.is_file():
                data = _unfingerprinted(p, p.read_bytes())
                rel = p.relative_to(self.work)
                if len(data) < 200_000:
                    files.append(f"--- file {rel}\n{data.decode('utf-8', 'backslashreplace')}")
                else:
                    files.append(f"--- file {rel} sha256 {hashlib.sha256(data).hexdigest()}")
        shown = [a.replace(str(ROOT), "ROOT") for a in args]
        text = (
            f"args: {json.dumps(shown, ensure_ascii=False)}\ninput: {input!r}\nexit: {code}\n"
            f"--- stdout\n{out}--- stderr\n{err}" + "\n".join(files)
        ).replace(str(self.work), "WORK")  # the temporary folder's name differs every run
        safe = "".join(c if c.isalnum() or c in "-_.@#" else "_" for c in name)
        (self.out / f"{safe}.txt").write_text(text, "utf-8")
        self.n += 1
        return code, out


def key_answers(rec: Recorder, ref: str, lang: str) -> list[str]:
    """The key's canonical answer for ``ref`` (from ``solve --format json``)."""
    code, out = rec.record(
        f"solve-json-{ref}-{lang}", ["solve", ref, "--format", "json", "--lang", lang]
    )
    if code != 0:
        return []
    data = json.loads(out)
    out = []
    for item in data:  # solve's JSON before and after the answer record became one shape
        c = item["canonical"] if "canonical" in item else item["answer"]["canonical"][lang]
        out.append(c)
    return out


def per_exercise(rec: Recorder, ref: str, lang: str, first: bool) -> None:
    other = "en" if lang == "de" else "de"
    rec.record(f"show-{ref}-{lang}", ["show", ref, "--lang", lang])
    answers = key_answers(rec, ref, lang)
    for fmt in ("text", "markdown", "latex") if first else ("text",):
        rec.record(f"solve-{fmt}-{ref}-{lang}", ["solve", ref, "--format", fmt, "--lang", lang])
    if answers:
        rec.record(f"check-key-{ref}-{lang}", ["check", ref, answers[0], "--lang", lang])
        rec.record(
            f"check-key-json-{ref}-{other}", ["check", ref, answers[0], "--json", "--lang", other]
        )
    for i, wrong in enumerate(("0 0 0", "1", "1 2; 3 4", "x")):
        rec.record(f"check-wrong{i}-{ref}-{lang}", ["check", ref, wrong, "--json", "--lang", lang])


def main_(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--kinds", nargs="*", default=list(KINDS))
    ap.add_argument("--no-files", action="store_true", help="Skip sheet/export/grade.")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix="cgtutor-snapshot-"))
    cwd = os.getcwd()
    root = ROOT
    os.chdir(work)
    work_dir = work / "w"
    work_dir.mkdir()
    os.chdir(work_dir)
    rec = Recorder(a.out, work_dir)
    try:
        rec.record("help", ["--help"])
        for cmd in COMMANDS:
            rec.record(f"help-{cmd}", [cmd, "--help"])
        rec.record("list", ["list"])
        for kind in a.kinds:
            for seed in range(a.seeds):
                lang = "de" if seed % 2 == 0 else "en"
                rec.record(f"new-{kind}-{seed}", ["new", kind, "--seed", str(seed)])
                rec.record(
                    f"new-json-{kind}-{seed}",
                    ["new", kind, "--seed", str(seed), "--json", "--lang", "en"],
                )
                per_exercise(rec, f"{kind}@{seed}", lang, first=seed < 5)
            rec.record(
                f"practice-{kind}",
                ["practice", kind, "--seed", "3", "--count", "2"],
                input="h\n0 0 0\ns\n\n1\n\nq\n",
            )
        for ex in SLIDES:
            for lang in ("de", "en"):
                per_exercise(rec, f"slides#{ex}", lang, first=True)
        sheet = str(root / "exercises" / "slides.toml")
        for lang in ("de", "en"):
            for fmt in ("text", "markdown", "latex", "json"):
                rec.record(
                    f"solve-sheet-{fmt}-{lang}", ["solve", sheet, "--format", fmt, "--lang", lang]
                )
        for bad in (
            ["check", "nope@1", "1"],
            ["check", "diffuse@x", "1"],
            ["show", "missing.toml#a"],
            ["new", "nokind"],
            ["solve", "slides#nix"],
        ):
            rec.record("error-" + "-".join(bad), bad)
        if not a.no_files:
            files(rec, root)
    finally:
        os.chdir(cwd)
        shutil.rmtree(work, ignore_errors=True)
    print(f"{rec.n} runs recorded in {a.out}")
    return 0


#: The course secret of the snapshot's sheet (fixed, so that two runs write the same files).
SNAPSHOT_SECRET = hashlib.sha256(b"cgtutor snapshot").hexdigest()


def _write_secret(path: Path) -> None:
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(f'secret = "{SNAPSHOT_SECRET}"\n')


def files(rec: Recorder, root: Path) -> None:
    roster = "student,name\nanna,Anna\nbob,Bob\n"
    kinds = ",".join(f"{k}:1" for k in KINDS)

    def with_sheet(
        name: str, extra: list[str], prepare_answers: bool = False, input: str | None = None
    ) -> None:
        # Each recorded command runs in an emptied folder: rebuild the sheet first.
        for p in list(rec.work.iterdir()):
            shutil.rmtree(p) if p.is_dir() else p.unlink()
        (rec.work / "roster.csv").write_text(roster, "utf-8")
        # A fixed course secret (else every run derives other variants from a new random one).
        _write_secret(rec.work / "cgtutor-secret")
        code, _, err = run(
            [
                "sheet",
                "--kind",
                kinds,
                "--seed",
                "11",
                "--roster",
                "roster.csv",
                "-o",
                "week.toml",
                "--solution-lang",
                "de",
                "--solution-lang",
                "en",
            ]
        )
        assert code == 0, err
        sheet_text = (rec.work / "week.toml").read_text("utf-8")
        (rec.work / "keep").mkdir()
        (rec.work / "keep" / "week.toml").write_text(sheet_text, "utf-8")
        _write_secret(rec.work / "keep" / "cgtutor-secret")
        for p in list(rec.work.iterdir()):
            if p.name != "keep":
                shutil.rmtree(p) if p.is_dir() else p.unlink()
        if prepare_answers:
            lines = ["student,exercise,answer"]
            for i, k in enumerate(KINDS):
                for st in ("anna", "bob", "carl"):
                    lines.append(f'{st},{k}-1,"{["0 0 0", "1", "2; 3", "x"][i % 4]}"')
            lines.append("anna,nope,1")
            lines.append("broken")
            (rec.work / "keep" / "answers.csv").write_text("\n".join(lines) + "\n", "utf-8")
            js = [
                json.dumps({"student": "anna", "exercise": f"{k}-1", "answer": "1"}) for k in KINDS
            ]
            (rec.work / "keep" / "answers.jsonl").write_text("\n".join(js) + "\n", "utf-8")
        code, out, err = run(extra, input)
        saved = rec.work / "keep"
        # record: the listing of what exists after, and the outputs
        rec_args = [a.replace(str(ROOT), "ROOT") for a in extra]
        tmp_out = rec.out / f"{name}.txt"
        parts = [f"args: {json.dumps(rec_args)}\nexit: {code}\n--- stdout\n{out}--- stderr\n{err}"]
        for p in sorted(rec.work.rglob("*")):
            if p.is_file() and not (
                p.parent == saved
                and p.name in ("week.toml", "answers.csv", "answers.jsonl", "cgtutor-secret")
            ):
                parts.append(
                    f"--- file {p.relative_to(rec.work)}\n"
                    + _unfingerprinted(p, p.read_bytes()).decode("utf-8", "backslashreplace")
                )
        tmp_out.write_text("\n".join(parts), "utf-8")
        rec.n += 1

    # The sheet command itself, with everything it writes.
    for p in list(rec.work.iterdir()):
        shutil.rmtree(p) if p.is_dir() else p.unlink()
    rec.record(
        "sheet-roster",
        [
            "sheet",
            "--kind",
            kinds,
            "--seed",
            "11",
            "--roster",
            "roster.csv",
            "-o",
            "week.toml",
            "--solution-lang",
            "de",
            "--solution-lang",
            "en",
        ],
        given={"roster.csv": roster},
        secret=True,
    )
    rec.record(
        "sheet-plain",
        ["sheet", "--kind", kinds, "--seed", "5", "-o", "plain.toml", "--lang", "en"],
        secret=True,
    )
    for fmt in ("markdown", "latex", "moodle-xml", "gift", "json"):
        for lang in ("de", "en"):
            with_sheet(
                f"export-{fmt}-{lang}",
                ["export", "keep/week.toml", "--format", fmt, "--lang", lang, "-o", f"out.{fmt}"],
            )
    with_sheet(
        "regenerate", ["sheet", "--regenerate-key", "keep/week.toml", "--solutions-dir", "regen"]
    )
    with_sheet("solve-week", ["solve", "keep/week.toml", "--lang", "en"])
    with_sheet(
        "grade-csv",
        ["grade", "keep/answers.csv", "--sheet", "keep/week.toml", "--out", "report.csv"],
        prepare_answers=True,
    )
    with_sheet(
        "grade-json",
        [
            "grade",
            "keep/answers.jsonl",
            "--sheet",
            "keep/week.toml",
            "--out",
            "report.json",
            "--lang",
            "en",
        ],
        prepare_answers=True,
    )
    with_sheet(
        "grade-stdout",
        ["grade", "keep/answers.csv", "--sheet", "keep/week.toml", "--no-summary"],
        prepare_answers=True,
    )
    with_sheet(
        "grade-slides", ["grade", "keep/answers.csv", "--sheet", "slides"], prepare_answers=True
    )
    rec.record(
        "export-slides-json",
        ["export", str(root / "exercises" / "slides.toml"), "--format", "json"],
    )


if __name__ == "__main__":
    sys.exit(main_())
