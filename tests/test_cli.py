"""The command line, in process (click's CliRunner): exit codes and exact messages."""

from __future__ import annotations

import json
from pathlib import Path

import click
import pytest

from cgtutor.cli import cli

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name", ["slides", "texturen"])
def test_shipped_sheet_is_the_packaged_copy(name):
    packaged = ROOT / "cgtutor" / "data" / f"{name}.toml"
    assert packaged.read_bytes() == (ROOT / "exercises" / f"{name}.toml").read_bytes()


def test_help_lists_commands_with_examples(run):
    res = run("--help")
    assert res.exit_code == 0
    for cmd in (
        "list",
        "new",
        "show",
        "check",
        "solve",
        "practice",
        "sheet",
        "export",
        "grade",
        "bench",
        "gl",
    ):
        assert cmd in res.output
        sub = run(cmd, "--help")
        assert sub.exit_code == 0, cmd
        assert "Beispiel" in sub.output and "Aufruf:" in sub.output, cmd  # German by default
        sub = run(cmd, "--help", "--lang", "en")
        assert "Example" in sub.output and "Usage:" in sub.output, cmd


def test_list_names_kinds_and_slides(run):
    res = run("list")
    assert res.exit_code == 0
    assert "mipmap" in res.output and "slides#mipmap" in res.output


def test_check_slides_mipmap_correct_and_json(run):
    res = run("check", "slides#mipmap", "158 133 / 113 108 / 128", "--json")
    assert res.exit_code == 0
    data = json.loads(res.output)
    assert data["verdict"] == "correct" and data["score"] == 1.0
    assert data["misconception"] is None


def test_check_gpu_rounding_is_named(run):
    # Mesa's 8-bit result (docs/conventions.md §6) is a named misconception, exit status 1.
    res = run("check", "slides#mipmap", "159 133 / 114 109 / 129", "--json")
    assert res.exit_code == 1
    data = json.loads(res.output)
    # The mistake changes both levels (159 133 / 114 109 and 129): each level is a part, and
    # a part a named mistake changes earns nothing, the 133 in it included.
    assert data["verdict"] == "incorrect" and data["score"] == 0.0
    assert data["misconception"] == "gpu-8bit-rounding"
    assert data["basis"] == ["mistake"] * 5


def test_check_unparseable_exits_2_with_message(run):
    res = run("check", "slides#mipmap", "158 133 / 113 108 / ((", "--json")
    assert res.exit_code == 2
    assert json.loads(res.output)["verdict"] == "unparseable"


def test_unknown_ref_is_one_line_exit_2(run):
    res = run("check", "nosuchkind@1", "1")
    assert res.exit_code == 2
    assert res.output.startswith("Fehler: Eine Aufgabenart „nosuchkind“ gibt es nicht;")
    assert "Traceback" not in res.output
    res = run("check", "nosuchkind@1", "1", "--lang", "en")
    assert res.output.startswith("Error: unknown exercise kind 'nosuchkind';")


@pytest.mark.usefixtures("english")
def test_missing_sheet_file_is_one_line(run):
    res = run("show", "does/not/exist.toml#x")
    assert res.exit_code == 2
    assert "does/not/exist.toml" in res.output and "cannot be read" in res.output


def test_new_is_reproducible_and_writes_sheet(tmp_path, run):
    a = run("new", "mipmap", "--seed", "5", "--json")
    b = run("new", "mipmap", "--seed", "5", "--json")
    assert a.exit_code == 0 and a.output == b.output
    out = tmp_path / "one.toml"
    res = run("new", "mipmap", "--seed", "5", "-o", str(out))
    assert res.exit_code == 0 and out.exists()
    again = run("new", "mipmap", "--seed", "5", "-o", str(out))
    assert again.exit_code == 2 and "--force" in again.output
    # the written sheet is usable as a reference
    sol = run("solve", f"{out}#mipmap@5", "--format", "json")
    assert sol.exit_code == 0
    assert json.loads(sol.output)[0]["kind"] == "mipmap"


def test_solve_json_canonical_text_checks(run):
    res = run("solve", "slides#mipmap", "--format", "json")
    assert res.exit_code == 0
    entry = json.loads(res.output)[0]
    assert entry["answer"]["values"] == [158, 133, 113, 108, 128]
    assert entry["answer"]["exact"] == ["158", "133", "113", "108", "128"]
    chk = run("check", "slides#mipmap", entry["answer"]["canonical"]["de"])
    assert chk.exit_code == 0


@pytest.mark.parametrize("fmt", ["text", "markdown", "latex", "json"])
def test_solve_sheet_every_format(fmt, run):
    res = run("solve", str(ROOT / "exercises" / "slides.toml"), "--format", fmt)
    assert res.exit_code == 0, res.output
    assert "Traceback" not in res.output


def test_show_slides_mipmap_has_grid(run):
    res = run("show", "slides#mipmap", "--lang", "en")
    assert res.exit_code == 0
    assert "159" in res.output and "208" in res.output


def test_practice_loop_scores_and_quits(run):
    res = run("practice", "mipmap", "--seed", "1", "--count", "2", "--lang", "en", input="s\nq\n")
    assert res.exit_code == 0
    assert "Score:" in res.output


def test_practice_hint_shows_the_method_not_the_answer(run):
    from cgtutor.kinds import get_kind
    from cgtutor.sheets.sheet import generate

    # the first hint is the idea, the second the formulas
    res = run("practice", "mipmap", "--seed", "1", "--count", "1", "--lang", "en",
              input="h\nh\nq\n")  # fmt: skip
    assert res.exit_code == 0
    assert res.output.index("Hint 1/") < res.output.index("Hint 2/")
    # the slide formula C_d[i,j] = ¼ (C[2i,2j] + C[2i+1,2j] + C[2i,2j+1] + C[2i+1,2j+1]) of the
    # first texel written (i the column; the top row first, j = 0 the bottom row: for an n×n
    # texture level 1's top-left texel is C1[0, n/2 − 1], from rows n − 2 and n − 1)
    ex = generate("mipmap", 1, lang="en")
    n = len(ex.params["channel"])
    m, a, b = n // 2 - 1, n - 2, n - 1
    assert f"C1[0,{m}] = ¼ (C0[0,{a}] + C0[1,{a}] + C0[0,{b}] + C0[1,{b}])" in res.output
    assert "Score: 0.00 of 0" in res.output
    key = get_kind("mipmap").expected(ex.params).canonical("en")
    assert key not in res.output


def test_hint_of_every_kind_has_formulas_and_no_key():
    from cgtutor.kinds import get_kind, kind_names
    from cgtutor.kinds.base import HINT_LINES
    from cgtutor.sheets.sheet import generate

    for name in kind_names():
        ex = generate(name, 3, lang="de")
        k = get_kind(name)
        lines = k.hint(ex.params, "de")
        assert 1 <= len(lines) <= HINT_LINES, name
        assert all(": " in line or line == "…" for line in lines), name
        key = k.expected(ex.params).canonical("de")
        if len(key) > 2:  # a choice letter ("D") is in any German text
            assert key not in "\n".join(lines), name


def test_worked_solutions_show_the_statements_figures(run):
    # the slides' 4×4 red channel (its rows, the top row first, labelled j = 3 … 0) and the
    # four candidate pictures of the rectangle
    md = run("solve", "slides#mipmap", "--format", "markdown", "--lang", "en").stdout
    assert "| 3 | 159 | 160 | 133 | 133 |" in md and "| 0 | 116 | 113 | 208 | 109 |" in md
    assert md.index("| 3 | 159") < md.index("**Worked solution**")
    md = run("solve", "slides#rechteck", "--format", "markdown", "--lang", "en").stdout
    assert all(f"**Picture {c} (" in md for c in "ABCD")  # each with its legend
    assert "re = red" in md
    tex = run("solve", "slides#mipmap", "--format", "latex").stdout
    assert "208" in tex.split(r"\begin{enumerate}")[0]


def test_internal_error_is_one_line(monkeypatch, run):
    import cgtutor.sheets.refs

    def boom(*a, **k):
        raise RuntimeError("kaputt")

    monkeypatch.setattr(cgtutor.sheets.refs, "resolve", boom)
    res = run("show", "slides#mipmap")
    assert res.exit_code == 3
    assert "Interner Fehler (RuntimeError): kaputt" in res.output
    assert "Traceback" not in res.output


def test_cli_group_object_is_click():
    assert isinstance(cli, click.Group)


@pytest.mark.parametrize(
    ("ex_id", "kind_modules"),
    [
        (
            "diffus",
            [
                "cgtutor.kinds.lighting",
                "cgtutor.kinds.lighting._codes",
                "cgtutor.kinds.lighting._common",
                "cgtutor.kinds.lighting._generate",
                "cgtutor.kinds.lighting._key",
                "cgtutor.kinds.lighting._scene",
                "cgtutor.kinds.lighting.diffuse",
            ],
        ),
        ("schattierung", ["cgtutor.kinds.shading", "cgtutor.kinds.shading.shading_count"]),
        ("rechteck", ["cgtutor.kinds.texturing", "cgtutor.kinds.texturing.texture_mapping"]),
        ("texturkoordinaten", ["cgtutor.kinds.texturing", "cgtutor.kinds.texturing.texcoord"]),
        ("mipmap", ["cgtutor.kinds.texturing", "cgtutor.kinds.texturing.mipmap"]),
    ],
)
def test_check_imports_only_what_it_needs(ex_id, kind_modules):
    # Start-up: `check` loads its own kind only (with the modules it is built from), neither
    # sympy nor rich's console, and no dataclasses (they compile code at import).
    import subprocess
    import sys

    from cgtutor.kinds import get_kind
    from cgtutor.sheets.refs import shipped_sheet

    ex = shipped_sheet("slides").get(ex_id)
    answer = get_kind(ex.kind).expected(ex.params).canonical(ex.lang)
    code = (
        "import sys\n"
        "from cgtutor.cli import main\n"
        "try:\n"
        f"    main(['check', 'slides#{ex_id}', {answer!r}])\n"
        "except SystemExit as e:\n"
        "    assert e.code == 0, e.code\n"
        "mods = set(sys.modules)\n"
        "shared = {'cgtutor.kinds.base', 'cgtutor.kinds.fields', 'cgtutor.kinds.kit',\n"
        "          'cgtutor.kinds.text'}\n"
        "kinds = sorted(m for m in mods if m.startswith('cgtutor.kinds.') and m not in shared)\n"
        f"assert kinds == {kind_modules!r}, kinds\n"
        "assert 'sympy' not in mods and 'rich.console' not in mods, 'heavy import'\n"
        "assert 'dataclasses' not in mods, 'records on the start-up path are cgtutor.records'\n"
        "assert 'cgtutor.sheets.variants' not in mods, 'an exercise id is no variant code'\n"
        # random only where the check itself draws (the texture-mapping kind shuffles the
        # choices of a sheet that does not list them); the rest import it for annotations only
        f"assert {ex_id == 'rechteck'} or 'random' not in mods, 'random at start-up'\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr


@pytest.mark.parametrize("kind", ["diffuse", "specular", "phong"])
@pytest.mark.parametrize("answer", ["key", "mistake", "wrong"])
def test_check_of_a_lighting_kind_imports_no_worked_solution(kind, answer):
    # The worked solution (_explain) and the tutor steps (_steps) are re-exported lazily by
    # _common: a check, right or wrong (the mistakes are computed then), loads neither, nor
    # the texture mathematics, nor the variant codes.
    import subprocess
    import sys

    from cgtutor.kinds import get_kind
    from cgtutor.sheets.refs import resolve

    ex = resolve(f"{kind}@7")[0]
    k = get_kind(ex.kind)
    exp = k.expected(ex.params)
    mistakes = k.misconceptions(ex.params)
    assert mistakes, "a generated variant names mistakes"
    text = {
        "key": exp.canonical("de"),
        "mistake": " ".join(str(float(v)) for v in mistakes[0].values),
        "wrong": " ".join(str(float(v) + 0.5) for v in exp.values),
    }[answer]
    code = (
        "import sys\n"
        "from cgtutor.cli import main\n"
        "try:\n"
        f"    main(['check', '{kind}@7', {text!r}])\n"
        "except SystemExit as e:\n"
        f"    assert e.code == {0 if answer == 'key' else 1}, e.code\n"
        "mods = set(sys.modules)\n"
        "lazy = {'cgtutor.kinds.lighting._explain', 'cgtutor.kinds.lighting._steps'}\n"
        "assert 'cgtutor.kinds.lighting._key' in mods\n"
        "assert not lazy & mods, sorted(lazy & mods)\n"
        "assert 'cgtutor.math.texture' not in mods and 'cgtutor.sheets.variants' not in mods\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr


def test_lazy_reexports_are_the_modules_names():
    # Every lazily re-exported name of the lighting kinds' _common is the object of its
    # module (and the kinds' worked solutions still find them).
    import importlib

    from cgtutor.kinds.lighting import _common as lc

    assert lc.LAZY
    for name, module in lc.LAZY.items():
        assert getattr(lc, name) is getattr(importlib.import_module(module), name), name
    with pytest.raises(AttributeError):
        lc.no_such_name  # noqa: B018


def test_constants_kept_apart_for_start_up_agree():
    # kinds.text and sheets.refs keep copies of a constant so that `check` does not import
    # the module that owns it.
    from cgtutor.kinds import text
    from cgtutor.math import texture
    from cgtutor.sheets import refs, variants

    assert text.BORDER == texture.BORDER
    assert refs.CODE_LENGTH == variants.VARIANT_CODE_LENGTH


def _entry_state(*args: str, env_extra: dict[str, str] | None = None) -> tuple[int, str]:
    """Run ``cgtutor.cli.entry`` as a process; its BLAS thread variable and whether the GC
    was frozen, as seen at exit."""
    import os
    import subprocess
    import sys

    code = (
        "import atexit, gc, os, sys\n"
        "atexit.register(lambda: sys.stderr.write("
        "f\"STATE {os.environ.get('OPENBLAS_NUM_THREADS')} {gc.get_freeze_count() > 0}\\n\"))\n"
        f"sys.argv = ['cgtutor', *{list(args)!r}]\n"
        "from cgtutor.cli import entry\n"
        "entry()\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS",)}
    env.update(env_extra or {})
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    state = next(line for line in p.stderr.splitlines() if line.startswith("STATE "))
    return p.returncode, state.removeprefix("STATE ")


def test_entry_one_blas_thread_for_one_exercise_commands_and_frozen_gc_at_exit(run):
    assert _entry_state("check", "slides#mipmap", "158 133 / 113 108 / 128") == (0, "1 True")
    assert _entry_state("--debug", "check", "slides#mipmap", "1") == (1, "1 True")
    # a user's own setting wins; commands with batched work keep the BLAS default
    assert _entry_state("show", "slides#mipmap", env_extra={"OPENBLAS_NUM_THREADS": "3"}) == (
        0,
        "3 True",
    )
    assert _entry_state("bench", "--help") == (0, "None True")
    # main() itself (called in process by tests and library users) changes neither
    import gc
    import os

    frozen, blas = gc.get_freeze_count(), os.environ.get("OPENBLAS_NUM_THREADS")
    res = run("check", "slides#mipmap", "158 133 / 113 108 / 128")
    assert res.exit_code == 0
    assert (gc.get_freeze_count(), os.environ.get("OPENBLAS_NUM_THREADS")) == (frozen, blas)


def test_command_name():
    from cgtutor.cli import command_name

    assert command_name(["--debug", "check", "x", "-0.5"]) == "check"
    assert command_name(["--version"]) is None
    assert command_name([]) is None


def test_console_script_and_module_run_entry():
    import sys
    import tomllib

    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"]["scripts"]
    assert scripts == {"cgtutor": "cgtutor.cli:entry"}
    import subprocess

    p = subprocess.run(
        [sys.executable, "-m", "cgtutor", "check", "slides#mipmap", "158 133 / 113 108 / 128"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0 and "Richtig." in p.stdout, p.stderr


@pytest.mark.tex
def test_solve_latex_compiles(tmp_path, run, pdflatex):
    res = run("solve", str(ROOT / "exercises" / "slides.toml"), "--format", "latex")
    assert res.exit_code == 0
    proc = pdflatex(tmp_path, "s", res.stdout)
    assert proc.returncode == 0, proc.stdout[-2000:]
