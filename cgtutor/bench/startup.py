"""Start-up timing of the commands: each run as a subprocess (bytecode cached) against the bare
``import numpy, click, rich``, and what the slowest ``check`` imports beyond it."""

from __future__ import annotations

import math
import subprocess
import sys
import time
from collections.abc import Mapping
from typing import Any

#: Start-up target: ``cgtutor check`` within this factor of ``import numpy, click, rich``.
STARTUP_TARGET_RATIO = 1.3


def _entry() -> list[str]:
    """How a person starts cgtutor: the console script installed beside this interpreter
    (run by this interpreter, so a pyenv shim adds nothing), else ``-m cgtutor``."""
    from pathlib import Path

    script = Path(sys.executable).with_name("cgtutor")
    try:
        is_python_script = script.read_bytes()[:2] == b"#!"
    except OSError:
        is_python_script = False
    return [str(script)] if is_python_script else ["-m", "cgtutor"]


_CLI = _entry()
BARE = "bare import numpy, click, rich"
BARE_CODE = "import numpy, click, rich"
#: The same bare import with one BLAS thread, as cgtutor's one-exercise commands run
#: (:data:`cgtutor.cli.ONE_EXERCISE_COMMANDS`): shows that the ratio is not bought by a slower
#: baseline.
BARE_ONE_THREAD = "bare import, OPENBLAS_NUM_THREADS=1"
STARTUP_OTHER: dict[str, list[str]] = {
    "new mipmap --seed 1": [*_CLI, "new", "mipmap", "--seed", "1"],
    "show slides#mipmap": [*_CLI, "show", "slides#mipmap"],
    "solve slides#mipmap": [*_CLI, "solve", "slides#mipmap"],
}


def startup_commands() -> dict[str, list[str]]:
    """The timed commands: the bare import, ``check`` of every shipped slide exercise with the
    key's own canonical answer (so each exits 0), then ``new``, ``show`` and ``solve``."""
    from cgtutor.kinds import get_kind
    from cgtutor.sheets.refs import shipped_sheet

    cmds: dict[str, list[str]] = {
        BARE: ["-c", BARE_CODE],
        BARE_ONE_THREAD: ["-c", f"import os; os.environ['OPENBLAS_NUM_THREADS']='1'; {BARE_CODE}"],
    }
    for ex in shipped_sheet("slides").exercises:
        answer = get_kind(ex.kind).expected(ex.params).canonical(ex.lang)
        cmds[f"check slides#{ex.id}"] = [*_CLI, "check", f"slides#{ex.id}", answer]
    return {**cmds, **STARTUP_OTHER}


def _startup_env(cache_dir: str) -> dict[str, str]:
    """The environment of the start-up runs: bytecode cached (in ``cache_dir``, so nothing is
    written into the package), as on an installed machine. Without it every run would
    compile cgtutor's modules from source while numpy, click and rich come precompiled."""
    import os

    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = cache_dir
    return env


def _run_once(args: list[str], env: dict[str, str] | None = None) -> tuple[float, int]:
    t0 = time.perf_counter()
    p = subprocess.run(  # noqa: S603
        [sys.executable, *args], capture_output=True, check=False, env=env
    )
    return time.perf_counter() - t0, p.returncode


def _import_times(
    args: list[str], env: dict[str, str] | None = None
) -> dict[str, tuple[float, float]]:
    """module -> (self, cumulative) seconds from ``python -X importtime``."""
    p = subprocess.run([sys.executable, "-X", "importtime", *args], capture_output=True,  # noqa: S603
                       text=True, check=False, env=env)  # fmt: skip
    out: dict[str, tuple[float, float]] = {}
    for line in p.stderr.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        self_us, cum_us, name = line[len("import time:") :].split("|", 2)
        out[name.strip()] = (int(self_us) / 1e6, int(cum_us) / 1e6)
    return out


def import_costs(
    args: list[str], baseline: list[str], top: int = 15, env: dict[str, str] | None = None
) -> dict[str, Any]:
    """What ``args`` imports beyond ``baseline`` (both via ``python -X importtime``, in
    ``env``): the extra modules' self times, grouped (cgtutor modules one by one, others by
    package)."""
    mine, base = _import_times(args, env), _import_times(baseline, env)
    extra: dict[str, float] = {}
    count: dict[str, int] = {}
    for mod, (self_s, _) in mine.items():
        if mod in base:
            continue
        key = mod if mod.startswith("cgtutor") else mod.split(".")[0]
        extra[key] = extra.get(key, 0.0) + self_s
        count[key] = count.get(key, 0) + 1
    rows = sorted(extra.items(), key=lambda kv: -kv[1])
    return {
        "extra_self_seconds_total": sum(extra.values()),
        "baseline_self_seconds_total": sum(s for s, _ in base.values()),
        "extra_modules": [{"module": k, "self_s": v, "modules": count[k]} for k, v in rows[:top]],
    }


def bench_startup(runs: int) -> dict[str, Any]:
    """Start-up of the commands (subprocess, best of ``runs``) against the bare import.

    The target holds when every ``check`` (one per shipped slide exercise) is within
    :data:`STARTUP_TARGET_RATIO` of the bare import and exits 0; when it does not, the
    report says what the slowest ``check`` imports beyond the bare import."""
    import tempfile

    commands = startup_commands()
    checks = [k for k in commands if k.startswith("check ")]
    best = dict.fromkeys(commands, math.inf)
    codes = dict.fromkeys(commands, 0)
    res: dict[str, Any] = {
        "runs": runs,
        "python": sys.executable,
        "commands": {},
        "bytecode": "cached (PYTHONPYCACHEPREFIX, one warm-up run each)",
        "target_ratio": STARTUP_TARGET_RATIO,
    }
    with tempfile.TemporaryDirectory(prefix="cgtutor-pycache-") as cache:
        env = _startup_env(cache)
        for args in commands.values():
            _run_once(args, env)  # warm-up: writes the bytecode cache
        # Interleaved rounds, so that a change of load hits every command alike.
        for _ in range(runs):
            for name, args in commands.items():
                t, codes[name] = _run_once(args, env)
                best[name] = min(best[name], t)
        for name in commands:
            res["commands"][name] = {"seconds": best[name], "exit_code": codes[name],
                                     "ratio_to_bare": best[name] / best[BARE]}  # fmt: skip
        worst = _worst_check(best)
        res["check_worst"] = worst
        res["check_worst_ratio"] = res["commands"][worst]["ratio_to_bare"]
        res["check_meets_target"] = all(
            res["commands"][k]["ratio_to_bare"] <= STARTUP_TARGET_RATIO and codes[k] == 0
            for k in checks
        )
        if not res["check_meets_target"]:
            res["check_imports"] = import_costs(commands[worst], commands[BARE], env=env)
    return res


def _worst_check(seconds: Mapping[str, float]) -> str:
    return max((k for k in seconds if k.startswith("check ")), key=lambda k: seconds[k])
