"""References to exercises: ``FILE#ID``, ``KIND@SEED``, ``KIND`` and the shipped sheets."""

from __future__ import annotations

import os

from cgtutor.errors import CgtutorError
from cgtutor.kinds import KIND_MODULES
from cgtutor.kinds.base import DEFAULT_LANG
from cgtutor.sheets.sheet import MAX_SEED, Exercise, Sheet, generate, load_sheet, parse_sheet

#: Sheets that ship with cgtutor, addressable as ``NAME#ID`` (e.g. ``slides#mipmap``).
SHIPPED_SHEETS = ("slides",)


def shipped_sheet(name: str, *, only: str | None = None) -> Sheet:
    path = os.path.join(os.path.dirname(os.path.dirname(__file__)), "data", f"{name}.toml")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return parse_sheet(text, file=f"{name}.toml", only=only)


class RefError(CgtutorError):
    pass


def resolve(ref: str, *, lang: str | None = None) -> tuple[Exercise, Sheet | None]:
    """Resolve ``FILE#ID``, ``KIND@SEED``, ``KIND`` (seed 1) or ``slides#ID``."""
    if "@" in ref and "#" not in ref:
        kind, _, seed_text = ref.partition("@")
        if not seed_text.isdigit() or len(seed_text) > 19 or int(seed_text) > MAX_SEED:
            raise RefError(f"{ref!r}: the seed must be a whole number from 0 to {MAX_SEED}")
        return generate(kind, int(seed_text), lang=lang or DEFAULT_LANG), None
    if "#" in ref:
        src, _, ex_id = ref.rpartition("#")
        if src in SHIPPED_SHEETS and not os.path.exists(src):
            sheet = shipped_sheet(src, only=ex_id)
        else:
            sheet = load_sheet(src, only=ex_id)
        ex = sheet.get(ex_id)
        if lang and lang != ex.lang:
            ex = Exercise(ex.id, ex.kind, ex.params, lang, ex.seed, ex.student, ex.variant)
        return ex, sheet
    if ref in KIND_MODULES:
        return generate(ref, 1, lang=lang or DEFAULT_LANG), None
    raise RefError(
        f"{ref!r} is not an exercise reference: use FILE#ID, KIND@SEED or slides#ID "
        f"(kinds: {', '.join(KIND_MODULES)})"
    )
