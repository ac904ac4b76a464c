"""Exercise sheets: TOML files of exercises, references to exercises, and seeds.

A sheet is a title, a language and a list of ``[[exercise]]`` tables, each with ``id``,
``kind`` and the kind's parameters (see docs/sheets.md). Generated exercises are
reproducible: a variant's seed derives from a stable hash (SHA-256), never from Python's
``hash`` or numpy's generators, so the same seed gives the same exercise everywhere.
"""

from __future__ import annotations

import os
import random
import tomllib
from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from cgtutor.errors import SheetError
from cgtutor.kinds import KIND_MODULES, get_kind
from cgtutor.kinds.base import DEFAULT_LANG, LANGS
from cgtutor.records import Record

if TYPE_CHECKING:  # pathlib costs ~3 ms at start-up; os.path does the job here
    from pathlib import Path

#: The largest seed accepted on the command line and in sheets.
MAX_SEED = 2**63 - 1
#: Reserved exercise keys (everything else belongs to the kind).
RESERVED_KEYS = ("id", "kind", "seed", "variant", "title", "student")


class Exercise(Record):
    id: str
    kind: str
    params: dict[str, Any]
    lang: str = DEFAULT_LANG
    seed: int | None = None
    student: str | None = None
    variant: str | None = None

    @property
    def ref(self) -> str:
        return self.variant or self.id

    def to_table(self) -> dict[str, Any]:
        out: dict[str, Any] = {"id": self.id, "kind": self.kind}
        if self.seed is not None:
            out["seed"] = self.seed
        if self.student is not None:
            out["student"] = self.student
        if self.variant is not None:
            out["variant"] = self.variant
        out.update(self.params)
        return out


class Sheet(Record):
    title: str
    lang: str
    exercises: list[Exercise]
    path: str | None = None
    seed: int | None = None
    #: The sheet's other top-level keys (read-only).
    meta: Mapping[str, Any] = MappingProxyType({})

    def get(self, ex_id: str) -> Exercise:
        for ex in self.exercises:
            if ex.id == ex_id:
                return ex
        known = ", ".join(e.id for e in self.exercises)
        raise SheetError(f"has no exercise {ex_id!r}; it has: {known}", file=self.path)

    def by_id(self) -> dict[str, Exercise]:
        return {e.id: e for e in self.exercises}


# -- seeds -----------------------------------------------------------------------------
def stable_seed(*parts: object) -> int:
    """A 63-bit seed from the parts, identical on every machine and Python version."""
    text = "\x1f".join(str(p) for p in parts)
    import hashlib  # only generated exercises need it: kept off the start-up path

    return int.from_bytes(hashlib.sha256(text.encode("utf-8")).digest()[:8], "big") >> 1


def rng_for(kind: str, seed: int) -> random.Random:
    """The random generator for exercise ``kind@seed``."""
    return random.Random(stable_seed("cgtutor-exercise", kind, seed))


def generate(
    kind: str, seed: int, *, lang: str = DEFAULT_LANG, ex_id: str | None = None
) -> Exercise:
    """Generate exercise ``kind@seed`` (the kind validates its own output)."""
    k = get_kind(kind)
    params = k.validate(k.generate(rng_for(kind, seed)), exercise=ex_id or f"{kind}@{seed}")
    return Exercise(id=ex_id or f"{kind}@{seed}", kind=kind, params=params, lang=lang, seed=seed)


# -- reading ---------------------------------------------------------------------------
def parse_sheet(text: str, *, file: str | None = None, only: str | None = None) -> Sheet:
    """Parse and validate a sheet's TOML text. Errors name the file, line, exercise, field."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        line = col = None
        import re

        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        if m:
            line, col = int(m.group(1)), int(m.group(2))
            msg = msg[: m.start()].strip()
        raise SheetError(f"TOML syntax error: {msg}", file=file, line=line, column=col) from None
    return sheet_from_data(data, file=file, only=only)


def sheet_from_data(
    data: Mapping[str, Any], *, file: str | None = None, only: str | None = None
) -> Sheet:
    """Build and validate a sheet. With ``only``, just that exercise's parameters are
    validated (its kind alone is imported: start-up stays small); the others are read as
    they are, but their ids and kinds are still checked."""
    title = data.get("title", "")
    if not isinstance(title, str):
        raise SheetError("must be a string", file=file, field="title")
    lang = data.get("lang", data.get("language", DEFAULT_LANG))
    if lang not in LANGS:
        raise SheetError(
            f"must be one of {', '.join(LANGS)}, got {lang!r}", file=file, field="lang"
        )
    seed = data.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise SheetError("must be a whole number ≥ 0", file=file, field="seed")
    raw = data.get("exercise", [])
    if not isinstance(raw, list) or not raw:
        raise SheetError("has no [[exercise]] tables", file=file)
    exercises: list[Exercise] = []
    seen: set[str] = set()
    for n, table in enumerate(raw, start=1):
        exercises.append(_exercise_from_table(table, n, lang, file, seen, only))
    meta = {
        k: v for k, v in data.items() if k not in ("title", "lang", "language", "seed", "exercise")
    }
    return Sheet(title=title, lang=lang, exercises=exercises, path=file, seed=seed, meta=meta)


def _exercise_from_table(
    table: Any, n: int, lang: str, file: str | None, seen: set[str], only: str | None = None
) -> Exercise:
    where = f"#{n}"
    if not isinstance(table, Mapping):
        raise SheetError("must be a table", file=file, exercise=where)
    ex_id = table.get("id")
    if not isinstance(ex_id, str) or not ex_id.strip():
        raise SheetError(
            "is missing or not a non-empty string", file=file, exercise=where, field="id"
        )
    if "#" in ex_id or "\x00" in ex_id or len(ex_id) > 200:
        raise SheetError(
            "must not contain '#' or NUL and be at most 200 characters",
            file=file,
            exercise=where,
            field="id",
        )
    if ex_id in seen:
        raise SheetError("is used twice in this sheet", file=file, exercise=ex_id, field="id")
    seen.add(ex_id)
    kind = table.get("kind")
    if kind not in KIND_MODULES:
        raise SheetError(
            f"unknown kind {kind!r}; known kinds: {', '.join(KIND_MODULES)}",
            file=file,
            exercise=ex_id,
            field="kind",
        )
    params = {k: v for k, v in table.items() if k not in RESERVED_KEYS}
    seed = table.get("seed")
    student = table.get("student")
    variant = table.get("variant")
    if only is not None and ex_id != only:
        return Exercise(id=ex_id, kind=kind, params=dict(params), lang=lang, seed=seed)
    try:
        clean = get_kind(kind).validate(params, exercise=ex_id)
    except SheetError as e:
        raise SheetError(e.detail, file=file, exercise=ex_id, field=e.field) from None
    return Exercise(
        id=ex_id,
        kind=kind,
        params=clean,
        lang=lang,
        seed=seed,
        student=student if isinstance(student, str) else None,
        variant=variant if isinstance(variant, str) else None,
    )


def load_sheet(path: str | Path, *, only: str | None = None) -> Sheet:
    name = os.fspath(path)
    try:
        with open(name, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise SheetError(f"cannot be read: {e.strerror}", file=name) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise SheetError(f"is not UTF-8 (byte {e.start})", file=name) from None
    return parse_sheet(text, file=name, only=only)


# -- writing ---------------------------------------------------------------------------
def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(v)
    if isinstance(v, str):
        import json

        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _toml_key(k: str) -> str:
    import re

    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else _toml_value(k)


def dump_sheet(sheet: Sheet, *, header: str = "") -> str:
    lines = [f"# {h}" for h in header.splitlines()] if header else []
    lines.append(f"title = {_toml_value(sheet.title)}")
    lines.append(f"lang = {_toml_value(sheet.lang)}")
    if sheet.seed is not None:
        lines.append(f"seed = {sheet.seed}")
    for k, v in sheet.meta.items():
        lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
    for ex in sheet.exercises:
        lines.append("")
        lines.append("[[exercise]]")
        for k, v in ex.to_table().items():
            lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
    return "\n".join(lines) + "\n"
