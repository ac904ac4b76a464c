"""Exercise sheets: TOML files of exercises, references to exercises, and seeds.

A sheet is a title, a language and a list of ``[[exercise]]`` tables, each with ``id``,
``kind`` and the kind's parameters (see docs/sheets.md). Generated exercises are
reproducible: a variant's seed derives from a stable hash (SHA-256), never from Python's
``hash`` or numpy's generators, so the same seed gives the same exercise everywhere.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from cgtutor.answers import visible
from cgtutor.errors import DomainError, SheetError
from cgtutor.kinds import KIND_MODULES, get_kind
from cgtutor.kinds.base import DEFAULT_LANG, LANGS, Policy
from cgtutor.records import Record

if TYPE_CHECKING:  # pathlib costs ~3 ms at start-up; os.path does the job here
    import random
    from pathlib import Path

#: The largest seed accepted on the command line and in sheets.
MAX_SEED = 2**63 - 1
#: Reserved exercise keys (everything else belongs to the kind).
RESERVED_KEYS = ("id", "kind", "seed", "variant", "title", "student")
#: The most shared ``[[exercise]]`` tables (no ``student``) in one sheet: ten kinds of
#: ``cgtutor sheet --kind KIND:100``. Checked before any exercise is validated.
MAX_EXERCISES = 1_000
#: The most per-student ``[[exercise]]`` tables (with ``student``) in one sheet, and the
#: longest ``students`` list: the roster limit (10,000 students).
MAX_STUDENT_ENTRIES = 10_000
MAX_STUDENTS = 10_000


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
        raise SheetError(
            f"has no exercise {ex_id!r}; it has: {known}",
            file=self.path,
            message_de=f"enthält keine Aufgabe „{ex_id}“; vorhanden: {known}",
        )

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
    import random  # only drawing a variant needs it, not checking a sheet's exercise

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
    except RecursionError:  # tomllib reads nested arrays and tables recursively
        raise SheetError(
            "TOML syntax error: arrays or tables are nested too deeply",
            file=file,
            message_de="TOML-Syntaxfehler: Listen oder Tabellen sind zu tief verschachtelt",
        ) from None
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        line = col = None
        import re

        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        if m:
            line, col = int(m.group(1)), int(m.group(2))
            msg = msg[: m.start()].strip()
        raise SheetError(
            f"TOML syntax error: {msg}",
            file=file,
            line=line,
            column=col,
            message_de=f"TOML-Syntaxfehler ({msg})",
        ) from None
    except ValueError:  # an integer of more than 4,300 digits (int()'s own limit)
        raise SheetError(
            "TOML syntax error: a number has too many digits",
            file=file,
            message_de="TOML-Syntaxfehler: Eine Zahl hat zu viele Stellen",
        ) from None
    return sheet_from_data(data, file=file, only=only)


def sheet_from_data(
    data: Mapping[str, Any], *, file: str | None = None, only: str | None = None
) -> Sheet:
    """Build and validate a sheet. With ``only``, just that exercise's parameters are
    validated (its kind alone is imported: start-up stays small); the others are read as
    they are, but their ids and kinds are still checked."""
    title = data.get("title", "")
    if not isinstance(title, str):
        raise SheetError(
            "must be a string", file=file, field="title", message_de="muss eine Zeichenkette sein"
        )
    lang = data.get("lang", data.get("language", DEFAULT_LANG))
    if lang not in LANGS:
        raise SheetError(
            f"must be one of {', '.join(LANGS)}, got {lang!r}",
            file=file,
            field="lang",
            message_de=f"muss einer der Werte {', '.join(LANGS)} sein, nicht {lang!r}",
        )
    seed = data.get("seed")
    if seed is not None and not _is_seed(seed):
        raise SheetError(
            f"must be a whole number from 0 to {MAX_SEED}",
            file=file,
            field="seed",
            message_de=f"muss eine ganze Zahl von 0 bis {MAX_SEED} sein",
        )
    raw = data.get("exercise", [])
    if not isinstance(raw, list) or not raw:
        raise SheetError(
            "has no [[exercise]] tables",
            file=file,
            message_de="enthält keine [[exercise]]-Tabellen",
        )
    _check_counts(data, raw, file)
    exercises: list[Exercise] = []
    seen: set[str] = set()
    for n, table in enumerate(raw, start=1):
        exercises.append(_exercise_from_table(table, n, lang, file, seen, only))
    meta = {
        k: v for k, v in data.items() if k not in ("title", "lang", "language", "seed", "exercise")
    }
    return Sheet(title=title, lang=lang, exercises=exercises, path=file, seed=seed, meta=meta)


def _de_int(n: int) -> str:
    """A whole number in German notation: digit groups of three, with a no-break space from
    five digits on (DIN 5008)."""
    return f"{n:,}".replace(",", "\u00a0") if abs(n) >= 10_000 else str(n)


def _is_seed(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool) and 0 <= x <= MAX_SEED


def _check_counts(data: Mapping[str, Any], raw: list[Any], file: str | None) -> None:
    """The size limits of a sheet, checked before any exercise is validated."""
    personal = sum(1 for t in raw if isinstance(t, Mapping) and "student" in t)
    if len(raw) - personal > MAX_EXERCISES:
        raise SheetError(
            f"has {len(raw) - personal:,} [[exercise]] tables; a sheet may have at most "
            f"{MAX_EXERCISES:,} (split it into several sheets)",
            file=file,
            message_de=f"enthält {_de_int(len(raw) - personal)} [[exercise]]-Tabellen; ein "
            f"Blatt darf höchstens {_de_int(MAX_EXERCISES)} haben (teilen Sie es auf mehrere "
            "Blätter auf)",
        )
    if personal > MAX_STUDENT_ENTRIES:
        raise SheetError(
            f"has {personal:,} per-student [[exercise]] tables (with 'student'); a sheet may "
            f"have at most {MAX_STUDENT_ENTRIES:,}",
            file=file,
            message_de=f"enthält {_de_int(personal)} [[exercise]]-Tabellen je Person (mit "
            f"„student“); ein Blatt darf höchstens {_de_int(MAX_STUDENT_ENTRIES)} haben",
        )
    students = data.get("students")
    if isinstance(students, list) and len(students) > MAX_STUDENTS:
        raise SheetError(
            f"lists {len(students):,} students; at most {MAX_STUDENTS:,} are allowed",
            file=file,
            field="students",
            message_de=f"nennt {_de_int(len(students))} Studierende; erlaubt sind höchstens "
            f"{_de_int(MAX_STUDENTS)}",
        )


#: A number of a sheet whose numerator or denominator has more digits than this may make a
#: value of the worked solution too long to write (at most 60 digits): the solution is then
#: worked once at load time, so that the refusal names the file, exercise and field.
LONG_NUMBER_DIGITS = 15


def _numbers(value: Any, path: str = "") -> list[tuple[str, Any]]:
    """Every number (int, float, numeric string) in a validated parameter table, with its
    field path (``s``, ``texture[0][1]``, ``reflectance.diffuse[2]``)."""
    out: list[tuple[str, Any]] = []
    if isinstance(value, Mapping):
        for k, v in value.items():
            out += _numbers(v, f"{path}.{k}" if path else str(k))
    elif isinstance(value, list | tuple):
        for i, v in enumerate(value):
            out += _numbers(v, f"{path}[{i}]")
    elif isinstance(value, int | float | str) and not isinstance(value, bool):
        out.append((path, value))
    return out


def _digits(value: Any) -> int:
    """Digits of the longer of numerator and denominator (0 for a non-number)."""
    from fractions import Fraction

    try:
        x = Fraction(str(value)) if not isinstance(value, int) else Fraction(value)
    except (ValueError, ZeroDivisionError):
        return 0
    return max(len(str(abs(x.numerator))), len(str(x.denominator)))


def _check_writable(
    kind: str, params: Mapping[str, Any], lang: str, file: str | None, ex_id: str
) -> None:
    """Refuse, naming the field, an exercise whose key, statement or worked solution needs a
    number of more than 60 digits (only when some number of it is long: the check works the
    solution, which the other exercises need not pay for)."""
    nums = [(p, _digits(v)) for p, v in _numbers(params)]
    long = [(d, p) for p, d in nums if d > LONG_NUMBER_DIGITS]
    if not long:
        return
    k = get_kind(kind)
    lg = lang if lang in LANGS else DEFAULT_LANG
    try:
        exp = k.expected(params)
        exp.text_for(exp.values, lg)
        k.statement(params, lg)
        k.explain(params, lg)
    except DomainError as e:
        field = max(long)[1]
        raise SheetError(
            f"{e} A value worked from this number (the longest of the exercise, "
            f"{max(long)[0]} digits) needs more; give it with fewer digits",
            file=file,
            exercise=ex_id,
            field=field,
            message_de=f"{e.localized('de')} Ein aus dieser Zahl berechneter Wert (der "
            f"längsten der Aufgabe, {max(long)[0]} Ziffern) braucht mehr Stellen; geben Sie "
            "sie mit weniger Ziffern an",
        ) from None


def _exercise_from_table(
    table: Any, n: int, lang: str, file: str | None, seen: set[str], only: str | None = None
) -> Exercise:
    where = f"#{n}"
    if not isinstance(table, Mapping):
        raise SheetError(
            "must be a table", file=file, exercise=where, message_de="muss eine Tabelle sein"
        )
    ex_id = table.get("id")
    if not isinstance(ex_id, str) or not ex_id.strip():
        raise SheetError(
            "is missing or not a non-empty string",
            file=file,
            exercise=where,
            field="id",
            message_de="fehlt oder ist keine nichtleere Zeichenkette",
        )
    if "#" in ex_id or "\x00" in ex_id or len(ex_id) > 200:
        raise SheetError(
            "must not contain '#' or NUL and be at most 200 characters",
            file=file,
            exercise=where,
            field="id",
            message_de="darf weder „#“ noch NUL enthalten und höchstens 200 Zeichen lang sein",
        )
    if ex_id in seen:
        raise SheetError(
            "is used twice in this sheet",
            file=file,
            exercise=ex_id,
            field="id",
            message_de="kommt in diesem Blatt zweimal vor",
        )
    seen.add(ex_id)
    kind = table.get("kind")
    if kind not in KIND_MODULES:
        raise SheetError(
            f"unknown kind {kind!r}; known kinds: {', '.join(KIND_MODULES)}",
            file=file,
            exercise=ex_id,
            field="kind",
            message_de=f"unbekannte Aufgabenart „{kind}“; bekannt sind: {', '.join(KIND_MODULES)}",
        )
    params = {k: v for k, v in table.items() if k not in RESERVED_KEYS}
    seed = table.get("seed")
    if seed is not None and not _is_seed(seed):
        raise SheetError(
            f"must be a whole number from 0 to {MAX_SEED}",
            file=file,
            exercise=ex_id,
            field="seed",
            message_de=f"muss eine ganze Zahl von 0 bis {MAX_SEED} sein",
        )
    student = table.get("student")
    variant = table.get("variant")
    if only is not None and ex_id != only:
        return Exercise(id=ex_id, kind=kind, params=dict(params), lang=lang, seed=seed)
    try:
        clean = get_kind(kind).validate(params, exercise=ex_id)
    except SheetError as e:
        raise SheetError(
            e.detail, file=file, exercise=ex_id, field=e.field, message_de=e.detail_de
        ) from None
    except DomainError as e:  # a check below the fields' own: still name the place
        raise SheetError(str(e), file=file, exercise=ex_id, message_de=e.message_de) from None
    _check_writable(kind, clean, lang, file, ex_id)
    return Exercise(
        id=ex_id,
        kind=kind,
        params=clean,
        lang=lang,
        seed=seed,
        student=student if isinstance(student, str) else None,
        variant=variant if isinstance(variant, str) else None,
    )


def policy_of(sheet: Sheet) -> Policy:
    """How the sheet wants answers credited: its top-level ``imprecise_credit`` (a number
    from 0 to 1, default 0: the score of the right values to fewer places than asked;
    docs/credit.md) and ``repeated_answers`` (``"last"``, the default, ``"first"`` or
    ``"best"``: which of several rows of one student for one exercise counts in ``grade``)."""
    raw = sheet.meta.get("imprecise_credit", 0)
    if isinstance(raw, bool) or not isinstance(raw, int | float) or not 0 <= raw <= 1:
        raise SheetError(
            f"must be a number from 0 to 1, got {raw!r}",
            file=sheet.path,
            field="imprecise_credit",
            message_de=f"muss eine Zahl von 0 bis 1 sein, nicht {raw!r}",
        )
    from cgtutor.kinds.base import REPEATED_ANSWERS

    rep = sheet.meta.get("repeated_answers", "last")
    if rep not in REPEATED_ANSWERS:
        raise SheetError(
            f"must be one of {', '.join(map(repr, REPEATED_ANSWERS))} (which row counts when a "
            f"student answers an exercise in several rows), got {rep!r}",
            message_de=f"muss einer der Werte {', '.join(f'„{r}“' for r in REPEATED_ANSWERS)} "
            "sein (welche Zeile zählt, wenn jemand eine Aufgabe in mehreren Zeilen beantwortet), "
            f"nicht {rep!r}",
            file=sheet.path,
            field="repeated_answers",
        )
    return Policy(imprecise_credit=float(raw), repeated_answers=rep)


def load_sheet(path: str | Path, *, only: str | None = None) -> Sheet:
    """Read and validate the sheet file ``path`` (a regular file of at most
    :data:`~cgtutor.sheets.files.MAX_SHEET_BYTES`, UTF-8); see :func:`parse_sheet`."""
    from cgtutor.sheets.files import MAX_SHEET_BYTES, UnreadableFileError, line_of, read_limited

    name = os.fspath(path)
    try:
        raw = read_limited(name, MAX_SHEET_BYTES, "sheet")
    except UnreadableFileError as e:
        raise SheetError(e.detail, file=name, message_de=e.detail_de) from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line, col = line_of(raw, e.start)
        raise SheetError(f"byte {col} of the line is not UTF-8 (0x{raw[e.start]:02x}); a TOML "
                         "sheet is UTF-8: save it so", file=name, line=line,
                         message_de=f"Byte {col} der Zeile ist kein UTF-8 (0x{raw[e.start]:02x}); "
                         "ein TOML-Blatt ist in UTF-8: Speichern Sie es so") from None  # fmt: skip
    return parse_sheet(text, file=name, only=only)


# -- writing ---------------------------------------------------------------------------
class _NotTextError(ValueError):
    """A string with a lone surrogate (no Unicode text: it has no UTF-8 form)."""

    def __init__(self, ch: str):
        super().__init__(
            f"contains U+{ord(ch):04X}, a lone surrogate (a byte that is not UTF-8, e.g. "
            "from the command line), which cannot be written to a sheet"
        )
        self.message_de = (
            f"enthält U+{ord(ch):04X}, ein einzelnes Surrogat (ein Byte, das kein UTF-8 ist, "
            "z. B. von der Kommandozeile), das sich nicht in ein Blatt schreiben lässt"
        )


#: The short escapes of TOML basic strings.
_TOML_ESCAPES = {
    '"': '\\"',
    "\\": "\\\\",
    "\b": "\\b",
    "\t": "\\t",
    "\n": "\\n",
    "\f": "\\f",
    "\r": "\\r",
}


def _toml_string(text: str) -> str:
    """``text`` as a TOML basic string: the quote, the backslash and every control character
    escaped (TOML 1.0 requires U+0000–U+001F and U+007F to be; C1 controls, text-direction
    and other invisible characters are escaped too, so the file shows them). A lone
    surrogate raises :class:`_NotTextError`."""
    if text.isprintable() and '"' not in text and "\\" not in text:
        return f'"{text}"'
    import unicodedata

    out = ['"']
    for ch in text:
        esc = _TOML_ESCAPES.get(ch)
        if esc is not None:
            out.append(esc)
            continue
        cat = unicodedata.category(ch)
        if cat == "Cs":
            raise _NotTextError(ch)
        if cat in ("Cc", "Cf", "Zl", "Zp"):
            cp = ord(ch)
            out.append(f"\\u{cp:04X}" if cp < 0x10000 else f"\\U{cp:08X}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(v)
    if isinstance(v, str):
        return _toml_string(v)
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _toml_key(k: str) -> str:
    import re

    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else _toml_value(k)


def _toml_line(key: str, value: Any, exercise: str | None = None) -> str:
    try:
        return f"{_toml_key(key)} = {_toml_value(value)}"
    except _NotTextError as e:
        raise SheetError(str(e), exercise=exercise, field=key, message_de=e.message_de) from None


def dump_sheet(sheet: Sheet, *, header: str = "") -> str:
    """The sheet as TOML text that :func:`parse_sheet` reads back to the same sheet (every
    string escaped as TOML requires). Raises :class:`~cgtutor.errors.SheetError` naming the
    field for a string that is not Unicode text (a lone surrogate)."""
    lines = [f"# {visible(h)}" for h in header.splitlines()] if header else []
    lines.append(_toml_line("title", sheet.title))
    lines.append(_toml_line("lang", sheet.lang))
    if sheet.seed is not None:
        lines.append(f"seed = {sheet.seed}")
    for k, v in sheet.meta.items():
        lines.append(_toml_line(k, v))
    for ex in sheet.exercises:
        lines.append("")
        lines.append("[[exercise]]")
        for k, v in ex.to_table().items():
            lines.append(_toml_line(k, v, ex.id))
    return "\n".join(lines) + "\n"
