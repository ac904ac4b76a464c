"""Problem sets: generated sheets, per-student variants, answer keys and worked solutions.

A generated sheet records everything needed to rebuild it: its seed, the kind list
(``kinds = ["diffuse:2", "mipmap:1"]``) and, with a roster, the students' ids. Exercise
``E`` (ids ``diffuse-1``, ``diffuse-2``, …) of a shared sheet has the seed
``exercise_seed(sheet_seed, E)``; the variant of student ``S`` has the seed
``variant_seed(sheet_seed, S, E)`` (:mod:`cgtutor.sheets.variants`, the one place variants
are derived). ``cgtutor sheet`` makes **secret sheets**: the seeds derive from a course secret
(HMAC-SHA256, :mod:`cgtutor.sheets.secret`) kept in the instructor's ``cgtutor-secret``, and the
sheet records only its fingerprint (``secret_id``); a key can be regenerated at any time from
the sheet and the secret — no database, no list of seeds (docs/sheets.md).

A roster sheet is compact and follows the lookup rule of
:func:`cgtutor.sheets.variants.resolve_variant` (rule 2, "derived variant"): top-level
``seed``, ``per_student = true`` and ``students = [...]``, and one seed-less entry per exercise
whose parameters are only a sample. :func:`expand_variants` turns it into explicit per-student
exercises (``id = E``, ``student = S``, ``variant = "KIND@SEED"``, ``seed`` = the derived
seed), exactly as grading derives them. What students receive (``NAME/STEM.md`` next to the
sheet) names each variant by its opaque code; the explicit entries (``STEM.toml``) are the
instructor's record and go beside the key. Student ids reach file names only through
:func:`student_stems` (``fsutil.safe_stem``, a collision check that ignores case, and
``fsutil.inside``).

This module writes nothing by itself except in :func:`write_files`, which checks every target
before writing any (``force`` to overwrite).
"""

from __future__ import annotations

import csv
import functools
import hashlib
import io
import json
import unicodedata
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from cgtutor import records
from cgtutor.errors import CgtutorError, InputFileError, SheetError
from cgtutor.fsutil import FileSet, inside, safe_stem
from cgtutor.kinds import KIND_MODULES, get_kind
from cgtutor.kinds.base import LANGS, tr
from cgtutor.outputs.common import variant_code
from cgtutor.outputs.figures import Pictures
from cgtutor.outputs.markdown import PICTURE_DIR, md_inline, sheet_markdown
from cgtutor.outputs.record import answer_record
from cgtutor.records import Record
from cgtutor.sheets.secret import CourseSecret, attached_secret, with_secret
from cgtutor.sheets.sheet import MAX_STUDENTS, Exercise, Sheet, dump_sheet, generate
from cgtutor.sheets.store import StoreWriter
from cgtutor.sheets.variants import (
    derive_variant,
    distinct_redraws,
    exercise_seed,
    expand_variants,
    is_per_student,
    rendered_by_student,
    roster_of,
    sheet_secret,
    students_of,
)

#: Version tag of the answer key file (bump on incompatible changes).
KEY_FORMAT = "cgtutor-key/1"
#: The most exercises of one kind in a sheet (``--kind KIND:COUNT``).
MAX_COUNT = 100
#: The longest student id accepted from a roster (characters).
MAX_STUDENT_ID = 200
#: The default header of the roster's id column (else the first column is used).
DEFAULT_ID_COLUMN = "student"
#: Separators a roster may use (the header line decides).
ROSTER_DELIMITERS = (",", ";", "\t")
#: Device names Windows refuses as file names (whatever the extension).
_WINDOWS_RESERVED = frozenset(
    [
        "CON",
        "PRN",
        "AUX",
        "NUL",
        *(f"COM{i}" for i in range(1, 10)),
        *(f"LPT{i}" for i in range(1, 10)),
    ]
)


class RosterError(InputFileError):
    """A roster that cannot be used (names the file and line)."""


class KindCount(Record):
    """One ``--kind KIND[:COUNT]`` request."""

    kind: str
    count: int = 1

    def __str__(self) -> str:
        return f"{self.kind}:{self.count}"


def parse_kind_spec(text: str) -> KindCount:
    """Read ``KIND`` or ``KIND:COUNT`` (1 ≤ COUNT ≤ MAX_COUNT).

    Raises :class:`~cgtutor.errors.CgtutorError` for an unknown kind or a bad count.

    Example
    -------
    >>> parse_kind_spec("mipmap:3")
    KindCount(kind='mipmap', count=3)
    """
    kind, sep, count_text = text.strip().partition(":")
    kind = kind.strip()
    if kind not in KIND_MODULES:
        raise CgtutorError(
            f"Unknown exercise kind {kind!r} in --kind {text!r}; known kinds: "
            f"{', '.join(KIND_MODULES)}."
        ).with_german(
            f"Eine Aufgabenart „{kind}“ (in --kind „{text}“) gibt es nicht; bekannt sind: "
            f"{', '.join(KIND_MODULES)}."
        )
    if not sep:
        return KindCount(kind, 1)
    count_text = count_text.strip()
    if not count_text.isdigit() or not 1 <= int(count_text) <= MAX_COUNT:
        raise CgtutorError(
            f"The count in --kind {text!r} must be a whole number from 1 to {MAX_COUNT}."
        ).with_german(
            f"Die Anzahl in --kind „{text}“ muss eine ganze Zahl von 1 bis {MAX_COUNT} sein."
        )
    return KindCount(kind, int(count_text))


def parse_kind_specs(texts: Iterable[str]) -> list[KindCount]:
    """Read several ``--kind`` values; each may also be a comma-separated list."""
    out = [parse_kind_spec(part) for t in texts for part in t.split(",") if part.strip()]
    if not out:
        raise CgtutorError("Name at least one exercise kind with --kind KIND[:COUNT].").with_german(
            "Nennen Sie mit --kind ART[:ANZAHL] mindestens eine Aufgabenart."
        )
    return out


def exercise_ids(specs: Sequence[KindCount]) -> list[tuple[str, str]]:
    """The (exercise id, kind) pairs: ``diffuse-1``, ``diffuse-2``, … (numbering continues
    when a kind is named twice)."""
    seen: dict[str, int] = {}
    out = []
    for spec in specs:
        for _ in range(spec.count):
            seen[spec.kind] = seen.get(spec.kind, 0) + 1
            out.append((f"{spec.kind}-{seen[spec.kind]}", spec.kind))
    return out


# ---------------------------------------------------------------------------------------------
# rosters
# ---------------------------------------------------------------------------------------------


def _delimiter(header_line: str) -> str:
    counts = {d: header_line.count(d) for d in ROSTER_DELIMITERS}
    best = max(counts, key=lambda d: counts[d])
    return best if counts[best] else ","


def parse_roster(text: str, *, id_column: str | None = None, file: str = "roster") -> list[str]:
    """The student ids of a roster's text (CSV with a header row).

    The id column is ``id_column`` (header compared without case and surrounding spaces),
    else the column headed ``student``, else the first column. A UTF-8 BOM and ``;`` or tab
    separators are accepted. Ids are stripped of surrounding spaces and put in Unicode NFC
    form (composed letters; so ids that differ only in that are a duplicate); blank rows are
    skipped;
    an empty id in a row with other cells, a duplicate id, an id longer than
    ``MAX_STUDENT_ID`` or a roster without students is a :class:`RosterError` naming the line.

    Example
    -------
    >>> parse_roster("name;student\\nAnna;s1\\nBen;s2\\n")
    ['s1', 's2']
    """
    text = text.removeprefix("\ufeff")
    lines = text.splitlines()
    first = next((ln for ln in lines if ln.strip()), "")
    if not first:
        raise RosterError(f"{file}: the roster is empty.").with_german(
            f"{file}: Die Teilnehmerliste ist leer."
        )
    try:
        rows = list(csv.reader(io.StringIO(text, newline=""), delimiter=_delimiter(first)))
    except csv.Error as e:
        raise RosterError(f"{file}: the roster is not valid CSV ({e}).").with_german(
            f"{file}: Die Teilnehmerliste ist kein gültiges CSV ({e})."
        ) from None
    numbered = [(n, row) for n, row in enumerate(rows, 1) if any(c.strip() for c in row)]
    (header_line, header), body = numbered[0], numbered[1:]
    names = [h.strip().removeprefix("\ufeff").casefold() for h in header]
    if id_column is not None:
        want = id_column.strip().casefold()
        if want not in names:
            shown = ", ".join(repr(h.strip()) for h in header)
            shown_de = ", ".join(f"„{h.strip()}“" for h in header)
            raise RosterError(
                f"{file}: line {header_line}: there is no column {id_column!r}; "
                f"the columns are {shown}."
            ).with_german(
                f"{file}: Zeile {header_line}: Eine Spalte „{id_column}“ gibt es nicht; "
                f"die Spalten sind {shown_de}."
            )
        col = names.index(want)
    else:
        col = names.index(DEFAULT_ID_COLUMN) if DEFAULT_ID_COLUMN in names else 0
    ids: list[str] = []
    where: dict[str, int] = {}
    spelled: dict[str, str] = {}
    for n, row in body:
        # NFC: the same letters composed or decomposed (a Mac's NFD) are one id
        sid = unicodedata.normalize("NFC", row[col].strip()) if col < len(row) else ""
        if not sid:
            raise RosterError(
                f"{file}: line {n}: the student id (column {col + 1}) is empty."
            ).with_german(f"{file}: Zeile {n}: Die Studierenden-ID (Spalte {col + 1}) ist leer.")
        if len(sid) > MAX_STUDENT_ID:
            raise RosterError(
                f"{file}: line {n}: the student id is longer than {MAX_STUDENT_ID} characters."
            ).with_german(
                f"{file}: Zeile {n}: Die Studierenden-ID ist länger als {MAX_STUDENT_ID} Zeichen."
            )
        if sid in where:
            form = (" (the same letters, written in another Unicode form)"
                    if spelled[sid] != row[col].strip() else "")  # fmt: skip
            form_de = (" (dieselben Buchstaben, in einer anderen Unicode-Form geschrieben)"
                       if form else "")  # fmt: skip
            raise RosterError(
                f"{file}: line {n}: the student id {sid!r} is already on line {where[sid]}{form}."
            ).with_german(
                f"{file}: Zeile {n}: Die Studierenden-ID „{sid}“ steht schon in Zeile "
                f"{where[sid]}{form_de}."
            )
        where[sid] = n
        spelled[sid] = row[col].strip()
        ids.append(sid)
    if not ids:
        raise RosterError(f"{file}: the roster has a header but no students.").with_german(
            f"{file}: Die Teilnehmerliste hat eine Kopfzeile, aber keine Studierenden."
        )
    if len(ids) > MAX_STUDENTS:
        raise RosterError(f"{file}: the roster has more than {MAX_STUDENTS} students.").with_german(
            f"{file}: Die Teilnehmerliste hat mehr als {MAX_STUDENTS} Studierende."
        )
    return ids


def read_roster(
    path: str | Path, *, id_column: str | None = None, notices: list[str] | None = None
) -> list[str]:
    """The student ids of the roster file ``path`` (see :func:`parse_roster`), decoded as
    answers files are (UTF-8 with or without a BOM, UTF-16 with a BOM, else Windows-1252:
    :func:`cgtutor.sheets.files.decode_text`, which names the line of a byte that does not
    decode); a note on the encoding is added to ``notices``."""
    from cgtutor.sheets.files import (
        MAX_ROSTER_BYTES,
        UnreadableFileError,
        decode_text,
        read_limited,
    )

    p = Path(path)
    try:  # a regular file of bounded size (never a pipe or a device), checked before reading
        raw = read_limited(p, MAX_ROSTER_BYTES, "roster")
        text, note = decode_text(raw, str(p), "roster")
    except UnreadableFileError as e:
        raise RosterError(f"{p}: the roster {e.detail}.").with_german(
            f"{p}: Die Teilnehmerliste {e.detail_de or e.detail}."
        ) from None
    if note is not None and notices is not None:
        notices.append(note)
    return parse_roster(text, id_column=id_column, file=str(p))


#: Headers a roster's display-name column may have (compared without case), when no
#: ``name_column`` is given.
NAME_COLUMNS = ("name", "display name", "display_name", "anzeigename")


def roster_names(
    text: str,
    ids: Sequence[str],
    *,
    id_column: str | None = None,
    name_column: str | None = None,
    file: str = "roster",
) -> list[str] | None:
    """The display name of each student of ``ids`` (as :func:`parse_roster` read them from
    ``text``), from the column ``name_column`` (header compared without case and spaces),
    else the first column headed ``name`` (:data:`NAME_COLUMNS`), else None (no names).
    A name is put on one line; an empty cell gives ``""`` (the handout shows the id).

    Example
    -------
    >>> t = "name;student\\nZoë Weiß;s1\\nBen;s2\\n"
    >>> roster_names(t, parse_roster(t))
    ['Zoë Weiß', 'Ben']
    """
    from cgtutor.outputs.common import one_line

    text = text.removeprefix("\ufeff")
    first = next((ln for ln in text.splitlines() if ln.strip()), "")
    rows = [r for r in csv.reader(io.StringIO(text, newline=""), delimiter=_delimiter(first))
            if any(c.strip() for c in r)]  # fmt: skip
    header = [h.strip().removeprefix("\ufeff").casefold() for h in rows[0]]
    if name_column is not None:
        want = " ".join(name_column.split()).casefold()
        if want not in header:
            shown = ", ".join(repr(h.strip()) for h in rows[0])
            shown_de = ", ".join(f"„{h.strip()}“" for h in rows[0])
            raise RosterError(f"{file}: there is no column {name_column!r}; the columns are "
                              f"{shown}.").with_german(
                f"{file}: Eine Spalte „{name_column}“ gibt es nicht; die Spalten sind {shown_de}."
            )  # fmt: skip
        col = header.index(want)
    else:
        found = [header.index(h) for h in NAME_COLUMNS if h in header]
        if not found:
            return None
        col = found[0]
    id_col = (
        header.index(id_column.strip().casefold())
        if id_column is not None
        else header.index(DEFAULT_ID_COLUMN)
        if DEFAULT_ID_COLUMN in header
        else 0
    )
    if col == id_col:
        return None
    names = {}
    for row in rows[1:]:
        sid = row[id_col].strip() if id_col < len(row) else ""
        names[sid] = " ".join(one_line(row[col]).split()) if col < len(row) else ""
    return [names.get(sid, "") for sid in ids]


#: Letters a file name writes as ASCII (the rest by their decomposition: ë → e, ğ → g).
_TRANSLIT = {"ß": "ss", "ẞ": "SS", "æ": "ae", "Æ": "AE", "ø": "o", "Ø": "O", "đ": "d",
             "Đ": "D", "ł": "l", "Ł": "L", "œ": "oe", "Œ": "OE", "þ": "th", "Þ": "Th",
             "ð": "d", "Ð": "D", "ı": "i"}  # fmt: skip


def transliterate(text: str) -> str:
    """Latin letters as ASCII for a file name: ``Zoë Weiß`` → ``Zoe Weiss``, ``Łukasz`` →
    ``Lukasz``, ``Ayşe Şahin`` → ``Ayse Sahin`` (other characters as they are).

    Example
    -------
    >>> transliterate("Zoë Weiß, Dvořák, Gündoğan")
    'Zoe Weiss, Dvorak, Gundogan'
    """
    import unicodedata

    out = []
    for ch in text:
        if ch in _TRANSLIT:
            out.append(_TRANSLIT[ch])
            continue
        base = unicodedata.normalize("NFKD", ch)
        stripped = "".join(c for c in base if not unicodedata.combining(c))
        out.append(stripped if stripped.isascii() and stripped else ch)
    return "".join(out)


def read_roster_names(
    path: str | Path,
    ids: Sequence[str],
    *,
    id_column: str | None = None,
    name_column: str | None = None,
) -> list[str] | None:
    """:func:`roster_names` of the roster file ``path`` (read as :func:`read_roster` reads
    it)."""
    from cgtutor.sheets.files import (
        MAX_ROSTER_BYTES,
        UnreadableFileError,
        decode_text,
        read_limited,
    )

    p = Path(path)
    try:
        text, _ = decode_text(read_limited(p, MAX_ROSTER_BYTES, "roster"), str(p), "roster")
    except UnreadableFileError:
        return None  # read_roster has said why already
    return roster_names(text, ids, id_column=id_column, name_column=name_column, file=str(p))


def student_stems(ids: Sequence[str], names: Mapping[str, str] | None = None) -> dict[str, str]:
    """A distinct, safe file stem for every student id (from the student's display name in
    ``names`` where there is one), its letters kept as ASCII (:func:`transliterate`:
    ``Zoë Weiß`` → ``Zoe_Weiss``).

    ``fsutil.safe_stem`` cleans each id (hash suffix when it changed anything); stems are then
    made distinct ignoring case (case-insensitive file systems) by adding a longer hash of
    the id, and a Windows device name (``CON``, ``NUL.txt`` …) gets a leading ``_``.

    Example
    -------
    >>> student_stems(["anna", "Anna"])["Anna"].startswith("Anna-")
    True
    """
    used: set[str] = set()
    out: dict[str, str] = {}
    for sid in ids:
        label = (names or {}).get(sid) or sid
        stem = safe_stem("_".join(transliterate(label).split()))  # Zoë Weiß → Zoe_Weiss
        if stem.split(".")[0].upper() in _WINDOWS_RESERVED:
            stem = "_" + stem  # safe_stem never starts with "_": no other id gets this stem
        if stem.casefold() in used:
            digest = hashlib.sha256(sid.encode("utf-8", "surrogatepass")).hexdigest()
            stem = f"{stem}-{digest[:16]}"
        if stem.casefold() in used:
            raise RosterError(f"two student ids give the same file name {stem!r}.").with_german(
                f"Zwei Studierenden-IDs ergeben denselben Dateinamen „{stem}“."
            )
        used.add(stem.casefold())
        out[sid] = stem
    return out


# ---------------------------------------------------------------------------------------------
# building sheets
# ---------------------------------------------------------------------------------------------


def default_title(name: str, lang: str) -> str:
    return tr(lang, de=f"Übungsblatt {name}", en=f"Problem set {name}")


def build_sheet(
    specs: Sequence[KindCount],
    seed: int,
    *,
    name: str,
    lang: str = "de",
    title: str | None = None,
    students: Sequence[str] | None = None,
    secret: CourseSecret | None = None,
    names: Sequence[str] | None = None,
    redraws: bool = True,
) -> Sheet:
    """Generate a sheet of exercises ``KIND-1``, ``KIND-2``, … (docs/sheets.md).

    Without ``students`` every exercise is shared and records its seed
    ``stable_seed(seed, id)``. With ``students`` the sheet is per-student: ``per_student =
    true``, ``students = [...]`` and seed-less sample entries (their parameters are those of
    ``stable_seed(seed, id)``); :func:`expand_variants` gives each student's variants.
    The sheet records ``seed``, ``name`` and ``kinds`` either way; ``names`` (the roster's
    display names, in the order of ``students``) are recorded as ``names`` and head each
    student's handout.

    With a course ``secret`` every seed derives from it (:mod:`cgtutor.sheets.secret`): the
    sheet records ``secret_id`` (the secret's fingerprint, never the secret) and carries the
    secret for what is built from it (keys, exports, student files).

    A per-student sheet records the ``redraws`` that keep the students' variants apart
    (:func:`~cgtutor.sheets.variants.distinct_redraws`, which draws every variant); with
    ``redraws=False`` they are left out, for :func:`write_problem_set` ``(distinct=True)``
    to find while it draws the variants for the files.

    Example
    -------
    >>> s = build_sheet([KindCount("mipmap", 2)], 7, name="w1")
    >>> [e.id for e in s.exercises], s.meta["kinds"]
    (['mipmap-1', 'mipmap-2'], ['mipmap:2'])
    """
    if lang not in LANGS:
        raise CgtutorError(f"The language must be one of {', '.join(LANGS)}.").with_german(
            f"Die Sprache muss eine von {', '.join(LANGS)} sein."
        )
    ids = exercise_ids(specs)
    for _, kind in ids:
        _require_kind(kind)
    meta: dict[str, Any] = {"name": name, "kinds": [str(s) for s in specs]}
    exercises: list[Exercise] = []
    for ex_id, kind in ids:
        ex = generate(kind, exercise_seed(seed, ex_id, secret), lang=lang, ex_id=ex_id)
        if students is not None:  # a seed-less sample: every student's variant is derived
            ex = Exercise(ex.id, kind, ex.params, lang)
        exercises.append(ex)
    if students is not None:
        student_stems(students)  # refuses ids that cannot get distinct file names
        meta["per_student"] = True
        meta["students"] = list(students)
        if names is not None and any(n.strip() for n in names):
            if len(names) != len(students):
                raise CgtutorError("The roster's names and ids differ in number.").with_german(
                    "Die Teilnehmerliste hat nicht gleich viele Namen und IDs."
                )
            meta["names"] = [str(n) for n in names]
    if secret is not None:
        meta["secret_id"] = secret.id
    sheet = Sheet(
        title=title if title is not None else default_title(name, lang),
        lang=lang,
        exercises=exercises,
        seed=seed,
        meta=meta,
    )
    sheet = with_secret(sheet, secret)
    if students is not None and redraws:  # no two students the same variant, where the
        sheet = with_redraws(sheet, distinct_redraws(sheet, secret))  # kind allows it
    return sheet


def with_redraws(sheet: Sheet, redraws: Mapping[str, Mapping[str, int]]) -> Sheet:
    """The sheet with its ``redraws`` (none recorded when there are none), its secret kept."""
    meta = {k: v for k, v in sheet.meta.items() if k != "redraws"}
    if redraws:
        meta["redraws"] = {k: dict(v) for k, v in redraws.items()}
    return records.replace(sheet, meta=meta)


def _require_kind(kind: str) -> None:
    try:
        get_kind(kind)
    except ModuleNotFoundError:
        raise CgtutorError(
            f"The exercise kind {kind!r} is not available in this installation."
        ).with_german(
            f"Die Aufgabenart „{kind}“ ist in dieser Installation nicht verfügbar."
        ) from None


def sheet_name(sheet: Sheet, path: str | Path | None = None) -> str:
    """The sheet's name as a safe file stem: its ``name`` field, else the file's stem
    (``fsutil.safe_stem``, so a name such as ``../x`` never leads outside a folder)."""
    name = sheet.meta.get("name")
    if not (isinstance(name, str) and name):
        p = path or sheet.path
        name = Path(p).stem if p else "sheet"
    return safe_stem(name)


def is_generated(sheet: Sheet) -> bool:
    """True for a sheet written by :func:`build_sheet` (seed and kind list recorded)."""
    return sheet.seed is not None and isinstance(sheet.meta.get("kinds"), list)


def regenerate(sheet: Sheet, secret: CourseSecret | None = None) -> Sheet:
    """Rebuild a generated sheet from its seed, kind list and roster ids alone (and, for a
    secret sheet, its course secret: :func:`cgtutor.sheets.variants.sheet_secret`).

    Raises :class:`~cgtutor.errors.SheetError` when the sheet does not record them.
    """
    if not is_generated(sheet) or sheet.seed is None:
        raise SheetError(
            "was not generated by 'cgtutor sheet' (no seed and kinds recorded)",
            file=sheet.path,
            message_de="wurde nicht mit „cgtutor sheet“ erzeugt (kein Startwert und keine "
            "Aufgabenarten vermerkt)",
        )
    kinds = sheet.meta["kinds"]
    if not all(isinstance(k, str) for k in kinds):
        raise SheetError(
            "must be a list of strings KIND:COUNT",
            file=sheet.path,
            field="kinds",
            message_de="muss eine Liste von Zeichenketten ART:ANZAHL sein",
        )
    students = roster_of(sheet) if is_per_student(sheet) else None
    return build_sheet(
        parse_kind_specs(kinds),
        sheet.seed,
        name=sheet_name(sheet),
        lang=sheet.lang,
        title=sheet.title,
        students=students,
        secret=sheet_secret(sheet, secret),
        names=_names_of(sheet, students),
    )


def _names_of(sheet: Sheet, students: Sequence[str] | None) -> list[str] | None:
    names = sheet.meta.get("names")
    if students is None or not isinstance(names, list) or len(names) != len(students):
        return None
    return [n if isinstance(n, str) else "" for n in names]


def verify_generated(sheet: Sheet, secret: CourseSecret | None = None) -> None:
    """Check that a generated sheet's exercises are what its seed generates.

    Raises :class:`~cgtutor.errors.SheetError` naming the first exercise that differs (edited
    by hand, or generated by a different cgtutor version).
    """
    fresh = regenerate(sheet, secret)
    have = [_ex_tuple(e) for e in sheet.exercises]
    want = [_ex_tuple(e) for e in fresh.exercises]
    if len(have) != len(want):
        raise SheetError(
            f"has {len(have)} exercises, but its seed, kinds and students give {len(want)}",
            file=sheet.path,
            message_de=f"hat {len(have)} Aufgaben, aber Startwert, Aufgabenarten und "
            f"Studierende ergeben {len(want)}",
        )
    for h, w in zip(have, want, strict=True):
        if h != w:
            raise SheetError(
                "differs from what the sheet's seed generates (edited by hand, or made by "
                "another cgtutor version)",
                file=sheet.path,
                exercise=h[0],
                message_de="weicht von dem ab, was der Startwert des Blatts erzeugt (von Hand "
                "geändert oder mit einer anderen Version von cgtutor erzeugt)",
            )


def _ex_tuple(ex: Exercise) -> tuple[Any, ...]:
    return (ex.id, ex.kind, ex.seed, ex.student, ex.variant, json.dumps(ex.params, sort_keys=True))


def student_sheet(
    sheet: Sheet,
    student: str,
    secret: CourseSecret | None = None,
    *,
    derived: Sequence[Exercise] | None = None,
) -> Sheet:
    """The sheet of one student: the shared exercises and their own variants, as explicit
    entries (``id``, ``student``, ``variant``, ``seed``) in the order of the sheet.

    Written as TOML it is the instructor's record of the student's parameters (it solves
    without any secret); its Markdown carries only codes (what the student receives)."""
    per_student = is_per_student(sheet)
    samples = [e for e in sheet.exercises if per_student and e.student is None and e.seed is None]
    shared = [e for e in sheet.exercises if e.student is None and all(e is not x for x in samples)]
    if derived is not None:  # the student's derived variants, already made by the caller
        derived = list(derived)
    elif samples and student in roster_of(sheet):  # the rule of expand_variants, one student
        key = sheet_secret(sheet, secret)
        derived = [derive_variant(sheet, ex, student, key) for ex in samples]
    else:
        derived = []
    explicit = [e for e in sheet.exercises if e.student == student]
    exercises = [*shared, *derived, *explicit]
    if not any(ex.student == student for ex in exercises):
        raise CgtutorError(f"The sheet has no variants for student {student!r}.").with_german(
            f"Das Blatt hat keine Varianten für „{student}“."
        )
    order = {ex.id: n for n, ex in enumerate(sheet.exercises)}
    exercises.sort(key=lambda e: order.get(e.id, len(order)))
    meta: dict[str, Any] = {"name": sheet_name(sheet), "student": student}
    from cgtutor.outputs.common import student_names

    display = student_names(sheet).get(student)
    if display:
        meta["student_name"] = display
    return Sheet(
        title=sheet.title, lang=sheet.lang, exercises=exercises, seed=sheet.seed, meta=meta
    )


# ---------------------------------------------------------------------------------------------
# the answer key and the worked solutions
# ---------------------------------------------------------------------------------------------


def _key_entry(ex: Exercise) -> dict[str, Any]:
    k = get_kind(ex.kind)
    return {
        "id": ex.id,
        "kind": ex.kind,
        "seed": ex.seed,
        "variant": ex.variant,
        "code": variant_code(ex),
        **answer_record(k.key(ex.params)),
    }


def answer_key(
    sheet: Sheet, *, name: str | None = None, secret: CourseSecret | None = None
) -> dict[str, Any]:
    """The answer key: per exercise id (and per student) the values, exact values, labels,
    canonical texts, tolerance and bands (see :func:`cgtutor.outputs.record.answer_record`).

    ``exercises`` maps shared exercise ids to entries (for a per-student sheet: only entries
    with their own seed; the samples are not part of the key); ``students`` maps each student
    id to ``{exercise id: entry}``; ``roster`` lists the student ids in order.
    """
    full = expand_variants(sheet, secret)
    shared: dict[str, Any] = {}
    per_student: dict[str, dict[str, Any]] = {}
    for ex in full.exercises:
        if ex.student is None:
            shared[ex.id] = _key_entry(ex)
        else:
            per_student.setdefault(ex.student, {})[ex.id] = _key_entry(ex)
    return _key_data(sheet, name, shared, per_student)


def _key_data(
    sheet: Sheet,
    name: str | None,
    shared: dict[str, Any],
    per_student: dict[str, dict[str, Any]],
) -> dict[str, Any]:
    return {
        "format": KEY_FORMAT,
        "sheet": name or sheet_name(sheet),
        "title": sheet.title,
        "lang": sheet.lang,
        "seed": sheet.seed,
        "kinds": sheet.meta.get("kinds"),
        "roster": students_of(sheet) or None,
        "per_student": is_per_student(sheet),
        "secret_id": sheet.meta.get("secret_id"),
        "exercises": shared,
        "students": per_student,
    }


def key_json(key: Mapping[str, Any]) -> str:
    return json.dumps(key, ensure_ascii=False, indent=2, sort_keys=False) + "\n"


# ---------------------------------------------------------------------------------------------
# planning and writing the files
# ---------------------------------------------------------------------------------------------


class Outputs(Record):
    """Every file of a problem set, path → text, in writing order."""

    files: dict[Path, str]

    def existing(self) -> list[Path]:
        return [p for p in self.files if p.exists() or p.is_symlink()]


def plan_outputs(
    sheet: Sheet,
    sheet_path: str | Path,
    solutions_dir: str | Path,
    *,
    solution_langs: Sequence[str] | None = None,
    student_files: bool = True,
) -> Outputs:
    """All files of a problem set: the sheet (TOML), the key, the worked solutions per
    language and, for a roster, per student ``NAME/STEM.md`` next to the sheet (the handout)
    and ``NAME/STEM.toml`` in the solutions folder (the instructor's record). Every student
    path is built with ``fsutil.inside`` (never outside the folder).
    """
    sp = Path(sheet_path)
    name = sheet_name(sheet, sp)
    if sp.name in ("", ".", ".."):
        raise CgtutorError(f"{sheet_path} is not a file name for the sheet.").with_german(
            f"{sheet_path} ist kein Dateiname für das Blatt."
        )
    sol = Path(solutions_dir)
    files: dict[Path, str] = {}
    files[sp] = dump_sheet(sheet, header=_sheet_header(sheet))
    files[_inside(sol, f"{name}.key.json")] = key_json(answer_key(sheet, name=name))
    for lg in solution_langs or (sheet.lang,):
        files[_inside(sol, f"{name}.{lg}.md")] = sheet_markdown(sheet, lang=lg, solutions=True)
    students = students_of(sheet)
    if student_files and students:
        # Handouts (codes only) next to the sheet; the per-student parameters, which solve
        # without any secret, are the instructor's record and go beside the key.
        folder, records = sp.parent / name, sol / name
        stems = student_stems(students)
        for sid in students:
            sub = student_sheet(sheet, sid)
            pictures = Pictures()
            files[_inside(folder, stems[sid] + ".md")] = sheet_markdown(sub, pictures=pictures)
            for fname, svg_text in pictures.files.items():  # the figures, beside the handouts
                files[_inside(folder / PICTURE_DIR, fname)] = svg_text
            files[_inside(records, stems[sid] + ".toml")] = dump_sheet(sub)
        files[_inside(folder, "index.csv")] = handout_index(sheet, stems)
    _check_clashes(files)
    return Outputs(files)


def _sheet_header(sheet: Sheet) -> str:
    header = (
        f"Generated by cgtutor: cgtutor sheet --seed {sheet.seed} "
        f"{' '.join('--kind ' + k for k in sheet.meta.get('kinds', []))}\n"
        "Regenerate the key: cgtutor sheet --regenerate-key THIS_FILE"
    )
    if sheet.meta.get("secret_id"):
        header += (
            "\nIts variants derive from the course secret with this secret_id (cgtutor-secret"
            "\nnext to this file or above it): keep both away from students."
        )
    return header


def plan_paths(
    sheet: Sheet,
    sheet_path: str | Path,
    solutions_dir: str | Path,
    *,
    solution_langs: Sequence[str] | None = None,
    student_files: bool = True,
) -> list[Path]:
    """The files of :func:`plan_outputs`, in its order, without building any of them (no
    variant is derived): the sheet, the key, the worked solutions per language, then each
    student's handout and record. Raises :class:`~cgtutor.errors.CgtutorError` as
    :func:`plan_outputs` does for names that clash."""
    sp = Path(sheet_path)
    name = sheet_name(sheet, sp)
    if sp.name in ("", ".", ".."):
        raise CgtutorError(f"{sheet_path} is not a file name for the sheet.").with_german(
            f"{sheet_path} ist kein Dateiname für das Blatt."
        )
    sol = Path(solutions_dir)
    paths = [sp, _inside(sol, f"{name}.key.json")]
    paths += [_inside(sol, f"{name}.{lg}.md") for lg in solution_langs or (sheet.lang,)]
    students = students_of(sheet)
    if student_files and students:
        folder, records = sp.parent / name, sol / name
        stems = student_stems(students)
        for sid in students:
            paths += [_inside(folder, stems[sid] + ".md"), _inside(records, stems[sid] + ".toml")]
        paths.append(_inside(folder, "index.csv"))
    _check_clashes(paths)
    return paths


def _check_clashes(paths: Iterable[Path]) -> None:
    seen: set[str] = set()
    for p in paths:
        key = str(p.resolve()).casefold()
        if key in seen:  # pragma: no cover - stems are distinct by construction
            raise CgtutorError(f"Two outputs would be written to {p}.").with_german(
                f"Zwei Ausgaben würden nach {p} geschrieben."
            )
        seen.add(key)
    for p in paths:  # a name clash: a file planned where another needs its folder
        for folder in p.resolve().parents:
            if str(folder).casefold() in seen:
                raise CgtutorError(
                    f"{folder} would be both a file and the folder of {p}; give the sheet a "
                    f"name ending in .toml (e.g. {folder.name}.toml)."
                ).with_german(
                    f"{folder} wäre zugleich eine Datei und der Ordner von {p}; geben Sie dem "
                    f"Blatt einen Namen, der auf .toml endet (z. B. {folder.name}.toml)."
                )


def _refuse_existing(paths: Sequence[Path], force: bool) -> None:
    if not force:
        clash = [p for p in paths if p.exists() or p.is_symlink()]
        if clash:
            more = f" (and {len(clash) - 1} more)" if len(clash) > 1 else ""
            more_de = f" (und {len(clash) - 1} weitere)" if len(clash) > 1 else ""
            raise CgtutorError(f"{clash[0]} exists{more}; use --force to overwrite.").with_german(
                f"{clash[0]} gibt es schon{more_de}; mit --force wird überschrieben."
            )
    for p in paths:
        if p.is_dir():
            raise CgtutorError(f"{p} is a folder; cannot write the file there.").with_german(
                f"{p} ist ein Ordner; dorthin lässt sich die Datei nicht schreiben."
            )


def write_problem_set(
    sheet: Sheet,
    sheet_path: str | Path,
    solutions_dir: str | Path,
    *,
    solution_langs: Sequence[str] | None = None,
    student_files: bool = True,
    force: bool = False,
    distinct: bool = False,
) -> list[Path]:
    """Write the files of :func:`plan_outputs` (the same bytes) as :func:`write_files` writes
    them, all or none, but built one student at a time: each variant is derived once and
    goes to the key, the worked solutions and the student's handout and record as it is
    made, so memory does not grow with the roster. Returns the paths, in
    :func:`plan_paths`' order.

    ``distinct``: the sheet is one of :func:`build_sheet` ``(redraws=False)``; its variants
    are drawn apart as they are made (:func:`~cgtutor.sheets.variants.iter_by_student`
    with ``redraws``) and the sheet file records the redraws found, the same bytes as
    :func:`build_sheet` with its redraws gives."""
    paths = plan_paths(
        sheet, sheet_path, solutions_dir, solution_langs=solution_langs,
        student_files=student_files,
    )  # fmt: skip
    roster = roster_of(sheet) if is_per_student(sheet) else []
    if not roster or len(set(roster)) != len(roster):  # no roster (a small sheet), or a
        # hand-made one that names a student twice: built whole, as plan_outputs builds it
        if distinct and roster:
            sheet = with_redraws(sheet, distinct_redraws(sheet))
        return write_files(
            plan_outputs(sheet, sheet_path, solutions_dir, solution_langs=solution_langs,
                         student_files=student_files),
            force=force,
        )  # fmt: skip
    _refuse_existing(paths, force)
    from cgtutor.outputs.common import JoinedLines
    from cgtutor.outputs.markdown import markdown_head

    sp = Path(sheet_path)
    name = sheet_name(sheet, sp)
    langs = list(solution_langs or (sheet.lang,))
    students = students_of(sheet)
    stems = student_stems(students) if student_files and students else {}
    folder, records = sp.parent / name, Path(solutions_dir) / name
    with FileSet(overwrite=force, follow_symlinks=True,
                 exists_message="{path} exists; use --force to overwrite.") as fs, \
            StoreWriter(sp, attached_secret(sheet)) as variants_file:  # fmt: skip
        key_file = fs.open(paths[1], make_parents=True)
        mds = []
        for lg, p in zip(langs, paths[2:], strict=False):
            w = JoinedLines(fs.open(p, make_parents=True))
            head = sheet.title + tr(lg, de=" — Lösungen", en=" — solutions")
            w.add(f"# {md_inline(head)}")
            w.add("")
            mds.append((lg, w))
        key_started = False
        n_students = 0
        done: set[str] = set()
        drawn: set[str] = set()  # the pictures written so far (content-addressed names)

        def handout(texts: tuple[str, dict[str, str], str], stem: str) -> None:
            """A student's handout, its pictures beside it, and the instructor's record
            (:func:`_handout_texts`)."""
            text, pictures, record = texts
            fs.write(_inside(folder, stem + ".md"), text, make_parents=True)
            for fname, svg_text in pictures.items():
                if fname not in drawn:
                    drawn.add(fname)
                    fs.write(_inside(folder / PICTURE_DIR, fname), svg_text, make_parents=True)
            fs.write(_inside(records, stem + ".toml"), record, make_parents=True)

        def start_key(shared: dict[str, Any]) -> None:
            text = key_json(_key_data(sheet, name, shared, {}))
            tail = "{}\n}\n"
            assert text.endswith(tail)
            key_file.write(text[: -len(tail)])

        redraws: dict[str, dict[str, int]] | None = {} if distinct else None
        render = functools.partial(_student_outputs, name, tuple(langs), frozenset(stems))
        given = {id(e) for e in sheet.exercises}
        for who, exs, made in rendered_by_student(sheet, render, redraws=redraws):
            entries, solved, texts, worked = made
            for ex in exs:  # the variants drawn (not the sheet's own entries), for the
                if id(ex) not in given and ex.variant is not None:  # commands after this
                    variants_file.add(ex.variant, ex.params, worked.get(ex.variant))
            if not key_started:
                start_key(entries if who is None else {})
                key_started = True
            if who is not None:
                item = json.dumps(entries, ensure_ascii=False, indent=2).replace("\n", "\n    ")
                head = json.dumps(who, ensure_ascii=False)
                key_file.write(("{\n    " if not n_students else ",\n    ") + f"{head}: {item}")
                n_students += 1
            for (lg, w), pieces in zip(mds, solved, strict=True):
                markdown_head(w, who, lg, sheet)
                for piece in pieces:
                    w.add(piece)
            if texts is not None and who is not None:
                done.add(who)
                handout(texts, stems[who])
        if not key_started:
            start_key({})
        key_file.write("\n  }\n}\n" if n_students else "{}\n}\n")
        for _, w in mds:
            w.close()
        for sid in stems:  # a student without a group: student_sheet says why (or writes)
            if sid not in done:
                handout(_handout_texts(student_sheet(sheet, sid)), stems[sid])
        if stems:
            fs.open(_inside(folder, "index.csv"), make_parents=True).write(
                handout_index(sheet, stems)
            )
        if redraws is not None:
            sheet = with_redraws(sheet, redraws)
        fs.open(sp, make_parents=True).write(dump_sheet(sheet, header=_sheet_header(sheet)))
        fs.commit()
        variants_file.commit()
    return paths


def _student_outputs(
    name: str,
    langs: tuple[str, ...],
    with_handout: frozenset[str],
    sheet: Sheet,
    who: str | None,
    drawn: list[Exercise],
    fixed: list[Exercise],
) -> tuple[
    dict[str, Any],
    list[list[str]],
    tuple[str, dict[str, str], str] | None,
    dict[str, dict[str, Any]],
]:
    """What :func:`write_problem_set` writes of one student's group (in the worker that drew
    it where there are workers): the key's entries, the worked solutions' pieces per
    language, for a student in ``with_handout`` the handout's texts, and for a sheet with a
    secret what the variants file signs of the drawn variants (variant →
    :func:`~cgtutor.sheets.variants.signed_values`)."""
    from cgtutor.outputs.markdown import markdown_pieces
    from cgtutor.sheets.variants import forget_solutions, signed_values

    exercises = [*drawn, *fixed]
    entries = {ex.id: _key_entry(ex) for ex in exercises}
    worked: dict[str, dict[str, Any]] = {}
    if attached_secret(sheet) is not None:  # the file records them (signed): worked once
        for ex in drawn:
            if ex.variant is not None:
                worked[ex.variant] = signed_values(ex, langs)
    try:
        solved = [markdown_pieces(exercises, lg, name, solutions=True) for lg in langs]
    finally:
        forget_solutions()
    texts = None
    if who is not None and who in with_handout:
        texts = _handout_texts(student_sheet(sheet, who, derived=drawn))
    return entries, solved, texts, worked


def _handout_texts(sub: Sheet) -> tuple[str, dict[str, str], str]:
    """A student's handout, its pictures (file name → SVG) and the instructor's record."""
    pictures = Pictures()
    return sheet_markdown(sub, pictures=pictures), pictures.files, dump_sheet(sub)


def handout_index(sheet: Sheet, stems: Mapping[str, str]) -> str:
    """``index.csv`` beside the handouts: per student (roster order) the id, the display name
    and the handout's file name, so that a lecturer finds each student's file."""
    from cgtutor.outputs.cells import csv_cell
    from cgtutor.outputs.common import student_names

    names = student_names(sheet)
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["student", "name", "handout"])
    for sid, stem in stems.items():
        # ids and names come from the roster: inert whichever delimiter a spreadsheet
        # splits on (a German one splits ``x;=cmd…`` on ``;``), as in the grade reports
        w.writerow([csv_cell(sid), csv_cell(names.get(sid, "")), stem + ".md"])
    return out.getvalue()


def _inside(folder: Path, name: str) -> Path:
    try:
        return inside(folder, name)
    except ValueError as e:
        raise CgtutorError(f"Refusing to write a file outside {folder}: {name!r}.").with_german(
            f"Eine Datei außerhalb von {folder} wird nicht geschrieben: „{name}“."
        ) from e


def write_files(outputs: Outputs, *, force: bool = False) -> list[Path]:
    """Write every planned file, all of them or none: one :class:`~cgtutor.fsutil.FileSet`
    (each file to a temporary file, all synced, then put in place together, the first
    planned one, the sheet, last; the folders are created, and removed again on a failure).
    Without ``force`` nothing is written when any target exists, checked first and again,
    atomically, when the files are put in place; with ``force`` a symlink is written
    through to its target. Returns the paths written.

    Raises :class:`~cgtutor.errors.CgtutorError` (a target exists, is a folder or cannot be
    written: :class:`~cgtutor.fsutil.OutputError`, naming the file).
    """
    if not force:
        clash = outputs.existing()
        if clash:
            more = f" (and {len(clash) - 1} more)" if len(clash) > 1 else ""
            more_de = f" (und {len(clash) - 1} weitere)" if len(clash) > 1 else ""
            raise CgtutorError(f"{clash[0]} exists{more}; use --force to overwrite.").with_german(
                f"{clash[0]} gibt es schon{more_de}; mit --force wird überschrieben."
            )
    for p in outputs.files:
        if p.is_dir():
            raise (
                CgtutorError(f"{p} is a folder; cannot write the file there.")
                .with_german(f"{p} ist ein Ordner; dorthin lässt sich die Datei nicht schreiben.")
                .with_german(f"{p} ist ein Ordner; die Datei kann dort nicht geschrieben werden.")
            )
    with FileSet(overwrite=force, follow_symlinks=True,
                 exists_message="{path} exists; use --force to overwrite.",
                 exists_message_de="{path} gibt es schon; mit --force wird überschrieben.",
                 ) as fs:  # fmt: skip
        for p, text in reversed(outputs.files.items()):
            fs.write(p, text, make_parents=True)
        fs.commit()
    return list(outputs.files)


def regenerate_key(
    sheet: Sheet, *, verify: bool = True, secret: CourseSecret | None = None
) -> dict[str, Any]:
    """The answer key of a sheet, rebuilt from the sheet alone (and its course secret).

    A generated sheet is first regenerated from its seed, kinds and roster ids and compared
    with the stored exercises (``verify``); a hand-written sheet's key comes from its tables.
    """
    if is_generated(sheet):
        if verify:
            verify_generated(sheet, secret)
        return answer_key(regenerate(sheet, secret), name=sheet_name(sheet))
    return answer_key(sheet, name=sheet_name(sheet), secret=secret)
