"""The per-student variant rule, in one place: which exercise a student got.

A sheet made with ``cgtutor sheet --roster`` has a top-level ``seed``, ``per_student = true``
and a ``students`` list; its seed-less entries are samples, and each student's variant of
such an entry is ``generate(kind, stable_seed(sheet seed, student, exercise id))``.
:func:`resolve_variant` (grading), :func:`expand_variants` (exports, answer keys, student
files) and :func:`derive_variant` all follow this rule; nothing else derives a variant.
"""

from __future__ import annotations

from cgtutor import records
from cgtutor.errors import CgtutorError, SheetError
from cgtutor.sheets.sheet import Exercise, Sheet, generate, stable_seed


class UnknownStudentError(CgtutorError):
    """The sheet has no variant for this student."""


class UnknownExerciseError(CgtutorError):
    """The sheet has no exercise with this id."""


def exercise_seed(sheet_seed: int, ex_id: str) -> int:
    """The seed of shared exercise ``ex_id``: ``stable_seed(sheet_seed, ex_id)``."""
    return stable_seed(sheet_seed, ex_id)


def variant_seed(sheet_seed: int, student: str, ex_id: str) -> int:
    """The seed of student ``student``'s variant of ``ex_id``:
    ``stable_seed(sheet_seed, student, ex_id)``.

    Example
    -------
    >>> variant_seed(1, "anna", "mipmap-1") == stable_seed(1, "anna", "mipmap-1")
    True
    """
    return stable_seed(sheet_seed, student, ex_id)


def is_per_student(sheet: Sheet) -> bool:
    """True for a sheet whose seed-less exercises are derived per student (rule 2 below)."""
    return sheet.meta.get("per_student") is True and sheet.seed is not None


def _listed(sheet: Sheet) -> list[str] | None:
    """The ``students`` list, or None when the sheet has none (or not a list of strings)."""
    raw = sheet.meta.get("students")
    if isinstance(raw, list) and all(isinstance(s, str) for s in raw):
        return raw
    return None


def roster_of(sheet: Sheet) -> list[str]:
    """The ``students`` list of a per-student sheet (empty without one; SheetError when it is
    not a list of strings)."""
    if "students" not in sheet.meta:
        return []
    students = _listed(sheet)
    if students is None:
        raise SheetError(
            "must be a list of strings (the roster's ids)", file=sheet.path, field="students"
        )
    return students


def students_of(sheet: Sheet) -> list[str]:
    """The students with variants in the sheet, in order (the ``students`` list of a
    per-student sheet, then any student of an explicit entry)."""
    listed = roster_of(sheet) if is_per_student(sheet) else []
    explicit = [ex.student for ex in sheet.exercises if ex.student is not None]
    return list(dict.fromkeys([*listed, *explicit]))


def derive_variant(sheet: Sheet, ex: Exercise, student: str) -> Exercise:
    """Student ``student``'s variant of the seed-less entry ``ex`` of a per-student sheet:
    ``generate(kind, stable_seed(sheet.seed, student, ex.id))``, with ``student`` and
    ``variant = "KIND@SEED"`` set."""
    if sheet.seed is None:
        raise SheetError("has no seed to derive variants from", file=sheet.path, field="seed")
    seed = variant_seed(sheet.seed, student, ex.id)
    g = generate(ex.kind, seed, lang=sheet.lang, ex_id=ex.id)
    return records.replace(g, student=student, variant=f"{ex.kind}@{seed}")


def resolve_variant(sheet: Sheet, student: str, exercise_id: str) -> Exercise:
    """The exercise ``exercise_id`` as student ``student`` got it.

    The rule (docs/sheets.md, "Per-student variants"; ``cgtutor sheet --roster`` writes it):

    1. an ``[[exercise]]`` with ``id == exercise_id`` and ``student == student`` → it;
    2. else, if the sheet has a top-level ``seed`` and ``per_student = true``, and the shared
       entry (no ``student``) with that id has no ``seed`` of its own → the derived variant
       (:func:`derive_variant`; a student missing from a top-level ``students = [...]`` list
       has none → :class:`UnknownStudentError`);
    3. else the shared entry with that id;
    4. else :class:`UnknownStudentError` if an entry with that id exists for another student, else
       :class:`UnknownExerciseError`.

    Raises
    ------
    UnknownStudentError, UnknownExerciseError
        As above (both are :class:`~cgtutor.errors.CgtutorError`).

    Example
    -------
    >>> from cgtutor.sheets.refs import shipped_sheet
    >>> resolve_variant(shipped_sheet("slides"), "s1", "mipmap").kind
    'mipmap'
    """
    shared: Exercise | None = None
    others = False
    for ex in sheet.exercises:
        if ex.id != exercise_id:
            continue
        if ex.student is None:
            shared = shared or ex
        elif ex.student == student:
            return ex
        else:
            others = True
    if shared is not None:
        if is_per_student(sheet) and shared.seed is None:
            roster = _listed(sheet)
            if roster is not None and student not in roster:
                raise UnknownStudentError(f"student {student!r} is not on the sheet's roster")
            return derive_variant(sheet, shared, student)
        return shared
    if others:
        raise UnknownStudentError(f"the sheet has no variant of {exercise_id!r} for {student!r}")
    raise UnknownExerciseError(f"the sheet has no exercise {exercise_id!r}")


def expand_variants(sheet: Sheet) -> Sheet:
    """The sheet with every per-student variant explicit (other sheets are returned as is).

    For each student of ``students`` (in order) and each seed-less, student-less entry, the
    derived variant; entries with their own seed stay shared (the same for everyone) and
    come first; explicit per-student entries are kept.
    """
    if not is_per_student(sheet):
        return sheet
    students = roster_of(sheet)
    shared = [e for e in sheet.exercises if e.student is None and e.seed is not None]
    samples = [e for e in sheet.exercises if e.student is None and e.seed is None]
    explicit = [e for e in sheet.exercises if e.student is not None]
    out = list(shared)
    for sid in students:
        out.extend(derive_variant(sheet, ex, sid) for ex in samples)
    out.extend(explicit)
    return Sheet(
        title=sheet.title,
        lang=sheet.lang,
        exercises=out,
        path=sheet.path,
        seed=sheet.seed,
        meta=dict(sheet.meta),
    )
