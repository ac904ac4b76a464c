"""References to exercises: ``FILE#ID``, ``KIND@SEED``, ``KIND`` and the shipped sheets."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from cgtutor.errors import CgtutorError
from cgtutor.kinds import KIND_MODULES
from cgtutor.kinds.base import DEFAULT_LANG
from cgtutor.sheets.sheet import MAX_SEED, Exercise, Sheet, generate, load_sheet, parse_sheet

if TYPE_CHECKING:
    from cgtutor.sheets.secret import CourseSecret

#: Sheets that ship with cgtutor, addressable as ``NAME#ID`` (e.g. ``slides#mipmap``).
SHIPPED_SHEETS = ("slides", "texturen")
#: The length of a variant code, :data:`cgtutor.sheets.variants.VARIANT_CODE_LENGTH` (a test
#: holds them equal): an id of another length is no code, and variants is not loaded for it.
CODE_LENGTH = 12


def shipped_sheet(name: str, *, only: str | None = None) -> Sheet:
    path = os.path.join(os.path.dirname(os.path.dirname(__file__)), "data", f"{name}.toml")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return parse_sheet(text, file=f"{name}.toml", only=only)


class RefError(CgtutorError):
    pass


def resolve(
    ref: str,
    *,
    lang: str | None = None,
    student: str | None = None,
    secret: CourseSecret | None = None,
) -> tuple[Exercise, Sheet | None]:
    """Resolve ``FILE#ID``, ``FILE#CODE``, ``KIND@SEED``, ``KIND`` (seed 1) or ``slides#ID``.

    ``FILE#ID`` with ``student``: that student's variant (the per-student rule,
    :func:`cgtutor.sheets.variants.resolve_variant`). ``FILE#CODE``: the variant whose code
    (as printed on a student's sheet) is CODE. The variants of a secret sheet need its
    course secret: ``secret``, else the ``cgtutor-secret`` next to the sheet or above it.
    """
    if "@" in ref and "#" not in ref:
        kind, _, seed_text = ref.partition("@")
        # ASCII digits only, as in answers: str.isdigit() and int() also take '²' and '٣'
        ascii_digits = seed_text.isascii() and seed_text.isdigit()
        if not ascii_digits or len(seed_text) > 19 or int(seed_text) > MAX_SEED:
            raise RefError(
                f"{ref!r}: the seed must be a whole number from 0 to {MAX_SEED}"
            ).with_german(f"„{ref}“: Der Startwert muss eine ganze Zahl von 0 bis {MAX_SEED} sein")
        return generate(kind, int(seed_text), lang=lang or DEFAULT_LANG), None
    if "#" in ref:
        src, _, ex_id = ref.rpartition("#")
        if student is not None or secret is not None or _is_code_ref(src, ex_id):
            return _resolve_variant_ref(src, ex_id, lang, student, secret)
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
    ).with_german(
        f"„{ref}“ ist keine Aufgabenangabe: Schreiben Sie DATEI#ID, ART@STARTWERT oder slides#ID "
        f"(Aufgabenarten: {', '.join(KIND_MODULES)})"
    )


def _load(src: str) -> Sheet:
    if src in SHIPPED_SHEETS and not os.path.exists(src):
        return shipped_sheet(src)
    return load_sheet(src)


def _is_code_ref(src: str, ex_id: str) -> bool:
    """``FILE#CODE``: the part after ``#`` is written like a code and is no exercise id."""
    code = ex_id.strip()
    if len(code) != CODE_LENGTH or not all(c in "0123456789abcdefABCDEF" for c in code):
        return False  # an id such as "diffus": no need to load the variants
    from cgtutor.sheets.variants import looks_like_code

    if not looks_like_code(ex_id):
        return False
    try:
        return all(e.id != ex_id for e in _load(src).exercises)
    except CgtutorError:
        return False  # the usual error follows from the usual path


def _resolve_variant_ref(
    src: str, ex_id: str, lang: str | None, student: str | None, secret: CourseSecret | None
) -> tuple[Exercise, Sheet]:
    """``FILE#ID`` with a student, or ``FILE#CODE``: a variant by the per-student rule."""
    from cgtutor.records import replace
    from cgtutor.sheets.secret import with_secret
    from cgtutor.sheets.variants import looks_like_code, resolve_code, resolve_variant

    sheet = with_secret(_load(src), secret)
    if student is not None:
        ex = resolve_variant(sheet, student, ex_id)
    elif looks_like_code(ex_id) and all(e.id != ex_id for e in sheet.exercises):
        ex = resolve_code(sheet, ex_id)
    else:
        ex = sheet.get(ex_id)
    if lang and lang != ex.lang:
        ex = replace(ex, lang=lang)
    return ex, sheet
