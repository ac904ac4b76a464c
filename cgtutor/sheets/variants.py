"""The per-student variant rule, in one place: which exercise a student got.

A sheet made with ``cgtutor sheet --roster`` has a top-level ``seed``, ``per_student = true``
and a ``students`` list; its seed-less entries are samples, and each student's variant of
such an entry is ``generate(kind, variant_seed(sheet seed, student, exercise id))``.
:func:`resolve_variant` (grading), :func:`expand_variants` (exports, answer keys, student
files) and :func:`derive_variant` all follow this rule; nothing else derives a variant. In
``export`` and ``grade`` the parameters of ``generate(kind, seed)`` may come from the sheet's
variants file (:mod:`cgtutor.sheets.store`), which ``sheet --roster`` wrote with the same code:
the same parameters, not drawn again.

**Secret sheets.** A sheet that records ``secret_id`` derives its variants from a course
secret (:mod:`cgtutor.sheets.secret`): ``variant_seed = HMAC-SHA256(secret, [sheet seed,
student, exercise id])``, so nobody without the secret can rebuild a student's exercise from
what the student was given. A sheet without ``secret_id`` uses the public
``stable_seed(sheet seed, student, exercise id)`` (SHA-256) as before. The secret is the one the
sheet carries (:func:`cgtutor.sheets.secret.with_secret`), else the ``cgtutor-secret`` found
next to the sheet or above it.

**Codes.** Every variant has an opaque code (:func:`variant_code`), printed on what students
receive instead of a seed; :func:`find_code` finds the variant of a code (for a secret sheet
only with the secret).
"""

from __future__ import annotations

import functools
import json
import re
import unicodedata
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from typing import TYPE_CHECKING, Any, TypeVar

from cgtutor import records
from cgtutor.errors import CgtutorError, SheetError
from cgtutor.kinds.base import forget_variants
from cgtutor.sheets import store
from cgtutor.sheets.sheet import Exercise, Sheet, generate, stable_seed

if TYPE_CHECKING:
    from cgtutor.kinds.base import Expected, Misconception, Solution
    from cgtutor.sheets.secret import CourseSecret

#: Hex digits of a variant's code (48 bits: codes of 100 000 variants collide with odds
#: below 1 in 50 000, and a collision is reported, never guessed).
VARIANT_CODE_LENGTH = 12
#: What a code looks like (lower-case hex digits, as printed).
CODE_PATTERN = re.compile(rf"[0-9a-f]{{{VARIANT_CODE_LENGTH}}}")


class UnknownStudentError(CgtutorError):
    """The sheet has no variant for this student."""


class UnknownExerciseError(CgtutorError):
    """The sheet has no exercise with this id."""


class SecretRequiredError(CgtutorError):
    """The sheet's variants derive from a course secret that was not found."""


def exercise_seed(sheet_seed: int, ex_id: str, secret: CourseSecret | None = None) -> int:
    """The seed of shared exercise ``ex_id``: ``stable_seed(sheet_seed, ex_id)``, or with a
    course secret ``HMAC(secret, ["exercise", sheet_seed, ex_id])``."""
    if secret is not None:
        return secret.derive("cgtutor-exercise", sheet_seed, ex_id)
    return stable_seed(sheet_seed, ex_id)


def variant_seed(
    sheet_seed: int,
    student: str,
    ex_id: str,
    secret: CourseSecret | None = None,
    redraw: int = 0,
) -> int:
    """The seed of student ``student``'s variant of ``ex_id``:
    ``stable_seed(sheet_seed, student, ex_id)``, or with a course secret
    ``HMAC-SHA256(secret, ["variant", sheet_seed, student, ex_id])`` (63 bits); the
    ``redraw``-th redraw (:func:`redraw_of`) adds ``redraw`` to the parts.

    Example
    -------
    >>> variant_seed(1, "anna", "mipmap-1") == stable_seed(1, "anna", "mipmap-1")
    True
    """
    parts: tuple[object, ...] = (sheet_seed, student, ex_id) + ((redraw,) if redraw else ())
    if secret is not None:
        return secret.derive("cgtutor-variant", *parts)
    return stable_seed(*parts)


#: The writers' iterators (:func:`iter_variants`, :func:`iter_by_student`, :func:`iter_by_id`)
#: forget what the kinds remember of the variants derived
#: (:func:`~cgtutor.kinds.base.forget_variants`) every this many students.
FORGET_EVERY = 16
#: The most redraws of one student's variant (:func:`distinct_redraws`).
MAX_REDRAWS = 50


def redraw_of(sheet: Sheet, student: str, ex_id: str) -> int:
    """How often student ``student``'s variant of ``ex_id`` was redrawn because an earlier
    student of the roster had the same one: the sheet's ``redraws = { EXERCISE = { STUDENT =
    N } }`` (written by :func:`distinct_redraws`), else 0."""
    raw = sheet.meta.get("redraws")
    per = raw.get(ex_id) if isinstance(raw, Mapping) else None
    n = per.get(student) if isinstance(per, Mapping) else None
    if isinstance(n, int) and not isinstance(n, bool) and 0 < n <= MAX_REDRAWS:
        return n
    return 0


def distinct_redraws(sheet: Sheet, secret: CourseSecret | None = None) -> dict[str, dict[str, int]]:
    """The redraws that give every student of a per-student sheet a variant of each
    seed-less exercise no earlier student of the roster has (the same parameters), as far as
    the kind's space of variants allows (at most :data:`MAX_REDRAWS` tries each; then the
    repeat stays). Students are taken in roster order, so the result depends only on the
    sheet: regenerating it gives the same redraws."""
    if sheet.seed is None or not is_per_student(sheet):
        return {}
    out: dict[str, dict[str, int]] = {}
    key = sheet_secret(sheet, secret)
    samples = [e for e in sheet.exercises if e.student is None and e.seed is None]
    for ex in samples:
        seen: set[str] = set()
        for sid in roster_of(sheet):
            distinct_variant(sheet, ex, sid, key, seen, out)
    return out


def distinct_variant(
    sheet: Sheet,
    ex: Exercise,
    student: str,
    key: CourseSecret | None,
    seen: set[str],
    redraws: dict[str, dict[str, int]],
    *,
    first: Exercise | None = None,
) -> Exercise:
    """Student ``student``'s variant of the sample ``ex`` by the rule of
    :func:`distinct_redraws`: redrawn while an earlier student has its parameters (``seen``,
    the JSON texts of the earlier students' variants of ``ex``; the new one is added), the
    redraw recorded in ``redraws``. The variant is what :func:`derive_variant` gives once the
    redraws are in the sheet. ``first``: the first draw (redraw 0), when it is made already."""
    assert sheet.seed is not None
    for n in range(MAX_REDRAWS + 1):
        g = first if n == 0 and first is not None else _variant(sheet, ex, student, key, n)
        text = json.dumps(g.params, sort_keys=True, default=str)
        if text not in seen or n == MAX_REDRAWS:
            break
    seen.add(text)
    if n:
        redraws.setdefault(ex.id, {})[student] = n
    return g


def _variant(
    sheet: Sheet, ex: Exercise, student: str, key: CourseSecret | None, redraw: int
) -> Exercise:
    """The ``redraw``-th draw of student ``student``'s variant of the sample ``ex`` (``key``:
    the sheet's secret, :func:`sheet_secret`)."""
    assert sheet.seed is not None
    seed = variant_seed(sheet.seed, student, ex.id, key, redraw)
    g = _recorded(sheet, ex, seed) or generate(ex.kind, seed, lang=sheet.lang, ex_id=ex.id)
    code = f"{ex.kind}@{seed}"
    if key is not None and store.active() and sheet.path is not None:
        _remember(_FROM_FILE, code, (sheet.path, key))  # where its signed lines may be
    return records.replace(g, student=student, variant=code)


def _recorded(sheet: Sheet, ex: Exercise, seed: int) -> Exercise | None:
    """``generate(ex.kind, seed)`` from the sheet's variants file, where a batch command reads
    it (:mod:`cgtutor.sheets.store`) and it holds that variant: its parameters validated by
    the kind, and used only when validating gives them back unchanged (as it does for every
    drawn variant). Else None: the variant is drawn."""
    params = store.lookup(sheet.path, ex.kind, seed)
    if params is None:
        return None
    from cgtutor.kinds import get_kind

    try:
        valid = get_kind(ex.kind).validate(params, exercise=ex.id)
    except Exception:  # noqa: BLE001 - whatever a damaged line raises, the variant is drawn
        return None
    if valid != params:
        return None
    return Exercise(id=ex.id, kind=ex.kind, params=valid, lang=sheet.lang, seed=seed)


#: Where the signed lines (worked solutions, mistakes) of the variants derived within
#: :func:`store.reading` may be (variant code → the sheet's path and secret), and the worked
#: solutions a writer has just computed (variant code and language → parameters and
#: solution); both bounded.
_FROM_FILE: dict[str, tuple[str, CourseSecret]] = {}
_WORKED: dict[tuple[str, str], tuple[Mapping[str, Any], Solution]] = {}
_STASH_MAX = 4096


def _remember(stash: dict[Any, Any], key: Any, value: Any) -> None:
    if len(stash) >= _STASH_MAX:
        stash.clear()
    stash[key] = value


def remember_solution(ex: Exercise, lang: str, sol: Solution) -> None:
    """Keep ``sol``, ``explain`` of the drawn variant ``ex`` in ``lang``, for
    :func:`worked_solution` (a writer that records it computes it first)."""
    if ex.variant is not None:
        _remember(_WORKED, (ex.variant, lang), (ex.params, sol))


def forget_solutions() -> None:
    """Drop what :func:`remember_solution` kept."""
    _WORKED.clear()


def worked_solution(ex: Exercise, lang: str) -> Solution:
    """``explain`` of ``ex`` in ``lang``: the one a writer just computed
    (:func:`remember_solution`), or the one the sheet's variants file records for the variant,
    signed with the sheet's secret (:func:`store.lookup_signed`), else worked now. The
    same solution every way (tests/test_variant_store.py)."""
    from cgtutor.kinds import get_kind
    from cgtutor.kinds.base import Solution

    code = ex.variant
    if code is not None:
        got = _WORKED.get((code, lang))
        if got is not None and got[0] == ex.params:
            return got[1]
        where = _FROM_FILE.get(code)
        if where is not None:
            fields = store.lookup_signed(where[0], where[1], code, lang, ex.params)
            sol = Solution.from_fields(fields) if fields is not None else None
            if sol is not None:
                return sol
    return get_kind(ex.kind).explain(ex.params, lang)


def signed_values(ex: Exercise, langs: Sequence[str]) -> dict[str, Any]:
    """What the variants file records of the drawn variant ``ex`` under the course secret:
    its worked solutions in ``langs`` (:func:`worked_solution`, kept for it), and its key and
    named mistakes (:func:`key_and_mistakes`), as JSON data."""
    from cgtutor.kinds import get_kind

    k = get_kind(ex.kind)
    out: dict[str, Any] = {}
    for lg in langs:
        sol = k.explain(ex.params, lg)
        remember_solution(ex, lg, sol)
        out[lg] = sol.fields()
    wrong = [m.fields() for m in k.misconceptions(ex.params)]
    key = k.key(ex.params).fields()
    if all(m is not None for m in wrong) and key is not None:
        out["mistakes"] = {"key": key, "mistakes": wrong}
    return out


def key_and_mistakes(ex: Exercise) -> tuple[Expected, list[Misconception]]:
    """The key and the named mistakes of ``ex`` (``expected`` and ``misconceptions``): those
    the sheet's variants file records for the variant, signed with the sheet's secret, where
    it does and they are not known yet (the key then remembered as :meth:`Kind.key`'s); else
    both computed. The same either way (tests/test_variant_store.py)."""
    from cgtutor.kinds import get_kind
    from cgtutor.kinds.base import Expected, Misconception

    k = get_kind(ex.kind)
    code = ex.variant
    where = _FROM_FILE.get(code) if code is not None else None
    if where is not None and code is not None and k.solved_memo(ex.params) is None:
        data = store.lookup_signed(where[0], where[1], code, "mistakes", ex.params)
        if isinstance(data, dict) and isinstance(data.get("mistakes"), list):
            exp = Expected.from_fields(data.get("key"))
            wrong = [Misconception.from_fields(m) for m in data["mistakes"]]
            if exp is not None and all(m is not None for m in wrong):
                k.remember_key(ex.params, exp)  # the statement asks for it too
                return exp, [m for m in wrong if m is not None]
    return k.expected(ex.params), k.misconceptions(ex.params)


def seed_code(kind: str, seed: int) -> str:
    """The code of the generated variant ``kind@seed``: SHA-256 of both, one way (the seed
    cannot be read back from it)."""
    import hashlib
    import json

    blob = json.dumps(["cgtutor-code", kind, int(seed)]).encode("ascii")
    return hashlib.sha256(blob).hexdigest()[:VARIANT_CODE_LENGTH]


def variant_code(ex: Exercise) -> str:
    """A short opaque code naming a variant, printed on what students receive.

    A generated exercise (it has a seed) gets :func:`seed_code` of its kind and seed; a
    hand-written one a hash of its kind and parameters (SHA-256), so a hand-edited copy is
    noticed. Neither gives the seed or the parameters back.

    Example
    -------
    >>> variant_code(Exercise("a", "mipmap", {"channel": [[1]]}))
    'eaa61a7a5055'
    """
    if ex.seed is not None:
        return seed_code(ex.kind, ex.seed)
    import hashlib
    import json

    blob = json.dumps({"kind": ex.kind, "params": ex.params}, sort_keys=True, ensure_ascii=True)
    return hashlib.sha256(blob.encode("ascii")).hexdigest()[:VARIANT_CODE_LENGTH]


def looks_like_code(text: str) -> bool:
    """True for a text written like a variant code (twelve hex digits)."""
    return CODE_PATTERN.fullmatch(text.strip().lower()) is not None


def needs_secret(sheet: Sheet) -> bool:
    """True for a sheet whose variants derive from a course secret (it records ``secret_id``)."""
    return isinstance(sheet.meta.get("secret_id"), str)


def sheet_secret(sheet: Sheet, secret: CourseSecret | None = None) -> CourseSecret | None:
    """The course secret of ``sheet``: None for a sheet without ``secret_id``; else ``secret``,
    the one the sheet carries, or the ``cgtutor-secret`` found next to it or above.

    Raises
    ------
    SecretRequiredError
        No secret was found.
    cgtutor.sheets.secret.SecretError
        The secret found is not the one the sheet was made with (its id differs), or the file
        is not private.
    """
    if not needs_secret(sheet):
        return None
    from cgtutor.sheets import secret as sec

    want = sheet.meta["secret_id"]
    found = secret or sec.attached_secret(sheet) or sec.find_secret(sheet.path)
    if found is None:
        where = f" next to {sheet.path} or above it" if sheet.path else ""
        where_de = f" neben {sheet.path} oder darüber" if sheet.path else ""
        raise SecretRequiredError(
            f"{sheet.path or 'the sheet'}: its variants derive from a course secret (id "
            f"{want}), and no {sec.SECRET_FILE} was found{where}; give it with --secret FILE"
        ).with_german(
            f"{sheet.path or 'Das Blatt'}: Seine Varianten werden aus einem Kursgeheimnis "
            f"abgeleitet (ID {want}), und{where_de} wurde keine Datei {sec.SECRET_FILE} "
            "gefunden; geben Sie sie mit --secret DATEI an"
        )
    if found.id != want:
        raise sec.SecretError(
            f"{found.path or 'the secret given'} is not the course secret of "
            f"{sheet.path or 'the sheet'} (its id is {found.id}, the sheet needs {want})"
        ).with_german(
            f"{found.path or 'Das angegebene Geheimnis'} ist nicht das Kursgeheimnis von "
            f"{sheet.path or 'diesem Blatt'} (seine ID ist {found.id}, das Blatt braucht {want})"
        )
    return found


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
            "must be a list of strings (the roster's ids)",
            file=sheet.path,
            field="students",
            message_de="muss eine Liste von Zeichenketten sein (die IDs der Teilnehmerliste)",
        )
    return students


def students_of(sheet: Sheet) -> list[str]:
    """The students with variants in the sheet, in order (the ``students`` list of a
    per-student sheet, then any student of an explicit entry)."""
    listed = roster_of(sheet) if is_per_student(sheet) else []
    explicit = [ex.student for ex in sheet.exercises if ex.student is not None]
    return list(dict.fromkeys([*listed, *explicit]))


def derive_variant(
    sheet: Sheet, ex: Exercise, student: str, secret: CourseSecret | None = None
) -> Exercise:
    """Student ``student``'s variant of the seed-less entry ``ex`` of a per-student sheet:
    ``generate(kind, variant_seed(sheet.seed, student, ex.id, secret))`` (the secret of a
    secret sheet: :func:`sheet_secret`), with ``student`` and ``variant = "KIND@SEED"`` set."""
    if sheet.seed is None:
        raise SheetError(
            "has no seed to derive variants from",
            file=sheet.path,
            field="seed",
            message_de="fehlt: Ohne Startwert lassen sich keine Varianten ableiten",
        )
    return _variant(
        sheet, ex, student, sheet_secret(sheet, secret), redraw_of(sheet, student, ex.id)
    )


def resolve_variant(
    sheet: Sheet, student: str, exercise_id: str, secret: CourseSecret | None = None
) -> Exercise:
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
    SecretRequiredError
        A derived variant of a secret sheet, and no secret (:func:`sheet_secret`).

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
                raise UnknownStudentError(
                    f"student {student!r} is not on the sheet's roster"
                ).with_german(f"„{student}“ steht nicht in der Teilnehmerliste des Blatts")
            return derive_variant(sheet, shared, student, secret)
        return shared
    if others:
        raise UnknownStudentError(
            f"the sheet has no variant of {exercise_id!r} for {student!r}"
        ).with_german(f"Das Blatt hat keine Variante von „{exercise_id}“ für „{student}“")
    raise UnknownExerciseError(f"the sheet has no exercise {exercise_id!r}").with_german(
        f"Das Blatt enthält keine Aufgabe „{exercise_id}“"
    )


def resolve_code(sheet: Sheet, code: str, secret: CourseSecret | None = None) -> Exercise:
    """The variant whose code (:func:`variant_code`, as printed on a student's sheet) is
    ``code``, by the rule of :func:`resolve_variant`.

    Raises
    ------
    UnknownExerciseError
        No variant of the sheet has this code.
    SecretRequiredError
        A secret sheet, and no secret (:func:`sheet_secret`).
    """
    found = find_code(sheet, code, secret) if looks_like_code(code) else None
    if found is None:
        raise UnknownExerciseError(
            f"no variant of the sheet has the code {code.strip()!r}"
        ).with_german(f"Keine Variante des Blatts hat den Code „{code.strip()}“")
    student, ex_id = found
    if student is None:
        return next(e for e in sheet.exercises if e.id == ex_id and e.student is None)
    return resolve_variant(sheet, student, ex_id, secret)


def variant_codes(sheet: Sheet, secret: CourseSecret | None = None) -> dict[str, list[Any]]:
    """Every code of the sheet → the ``(student or None, exercise id)`` pairs it names.

    Derived variants are named by their seeds alone (:func:`seed_code`), so no exercise is
    generated: a roster of thousands is indexed in a fraction of a second. For a secret
    sheet with derived variants the secret is needed (:func:`sheet_secret`).
    """
    out: dict[str, list[Any]] = {}

    def add(code: str, who: str | None, ex_id: str) -> None:
        pairs = out.setdefault(code, [])
        if (who, ex_id) not in pairs:
            pairs.append((who, ex_id))

    derive = is_per_student(sheet)
    samples = [e for e in sheet.exercises if e.student is None and e.seed is None and derive]
    sample_ids = {id(e) for e in samples}
    for ex in sheet.exercises:
        if id(ex) not in sample_ids:
            add(variant_code(ex), ex.student, ex.id)
    if samples and sheet.seed is not None:
        key = sheet_secret(sheet, secret)
        for sid in roster_of(sheet):
            for ex in samples:
                seed = variant_seed(sheet.seed, sid, ex.id, key, redraw_of(sheet, sid, ex.id))
                add(seed_code(ex.kind, seed), sid, ex.id)
    return out


def find_code(
    sheet: Sheet, code: str, secret: CourseSecret | None = None
) -> tuple[str | None, str] | None:
    """The ``(student or None, exercise id)`` whose variant has ``code``, or None.

    Raises
    ------
    CgtutorError
        Two variants share the code (a collision; name the exercise and student instead).
    """
    want = code.strip().lower()
    pairs = variant_codes(sheet, secret).get(want, [])
    if len(pairs) > 1:
        names = ", ".join(f"{e} ({s})" if s else e for s, e in pairs)
        raise CgtutorError(
            f"the code {want} names several variants ({names}); give the exercise id and "
            "--student instead"
        ).with_german(
            f"Der Code {want} bezeichnet mehrere Varianten ({names}); geben Sie stattdessen die "
            "ID der Aufgabe und --student an"
        )
    return pairs[0] if pairs else None


def expand_variants(sheet: Sheet, secret: CourseSecret | None = None) -> Sheet:
    """The sheet with every per-student variant explicit (other sheets are returned as is).

    For each student of ``students`` (in order) and each seed-less, student-less entry, the
    derived variant; entries with their own seed stay shared (the same for everyone) and
    come first; explicit per-student entries are kept. The secret of a secret sheet is read
    once (:func:`sheet_secret`).
    """
    if not is_per_student(sheet):
        return sheet
    students = roster_of(sheet)
    shared = [e for e in sheet.exercises if e.student is None and e.seed is not None]
    samples = [e for e in sheet.exercises if e.student is None and e.seed is None]
    explicit = [e for e in sheet.exercises if e.student is not None]
    key = sheet_secret(sheet, secret) if samples and students else None
    out = list(shared)
    for sid in students:
        out.extend(derive_variant(sheet, ex, sid, key) for ex in samples)
    out.extend(explicit)
    return records.replace(sheet, exercises=out, meta=dict(sheet.meta))


def _parts(
    sheet: Sheet, secret: CourseSecret | None
) -> tuple[list[Exercise], list[Exercise], list[Exercise], list[str], CourseSecret | None]:
    """The shared, sample and explicit entries of a per-student sheet, its roster and its
    secret (read once), as :func:`expand_variants` splits them."""
    students = roster_of(sheet)
    shared = [e for e in sheet.exercises if e.student is None and e.seed is not None]
    samples = [e for e in sheet.exercises if e.student is None and e.seed is None]
    explicit = [e for e in sheet.exercises if e.student is not None]
    key = sheet_secret(sheet, secret) if samples and students else None
    return shared, samples, explicit, students, key


#: With :func:`derived_in_workers`: draws per work unit of a worker (about three students of
#: ten exercises), work units in flight per worker (bounds memory), and the fewest students
#: for which workers are started (for fewer, starting them costs more than they save).
CHUNK_DRAWS = 32
IN_FLIGHT_PER_JOB = 3
MIN_PARALLEL_STUDENTS = 32

#: A writer's work on one exercise and its position (see :func:`rendered_variants`).
Render = Callable[[Exercise, Any], Any]
#: One draw of a variant: a sample of the sheet, the student, the redraw.
Draw = tuple[Exercise, str, int]
#: A writer's work on a group of variants drawn together: ``(sheet, variants, tag)``.
GroupRender = Callable[[Sheet, list[Exercise], Any], Any]
#: A writer's work on one student's exercises (see :func:`rendered_by_student`).
StudentRender = Callable[[Sheet, Any, list[Exercise], list[Exercise]], Any]
_T = TypeVar("_T")

_JOBS: ContextVar[int] = ContextVar("cgtutor_variant_jobs", default=1)


@contextmanager
def derived_in_workers(jobs: int) -> Iterator[None]:
    """Within the block, the writers' iterators (:func:`iter_variants`,
    :func:`iter_by_student`, :func:`iter_by_id`) draw the variants of a roster of at least
    :data:`MIN_PARALLEL_STUDENTS` students in ``jobs`` worker processes
    (:mod:`cgtutor.workers`; ``sheet`` and ``export`` with ``--jobs``), ahead of the writer
    and in its order, so that each variant is drawn on another core while the writer writes.
    The variants are the same, and so are the files written from them."""
    token = _JOBS.set(jobs)
    try:
        yield
    finally:
        _JOBS.reset(token)


# Worker-process state with jobs > 1: the sheet and its secret.
_WORKER: tuple[Sheet, CourseSecret | None] | None = None
_WORKER_DRAWN = 0
#: Draws after which a worker forgets (as often as the writer: every FORGET_EVERY students).
_WORKER_FORGET = FORGET_EVERY


def _worker_init(sheet: Sheet, key: CourseSecret | None, stored: bool = False) -> None:
    from cgtutor.workers import ignore_sigint

    ignore_sigint()
    if stored:  # the command reads the variants file (a spawned worker is told so)
        store.enable()
    global _WORKER, _WORKER_FORGET
    _WORKER = (sheet, key)
    _WORKER_FORGET = FORGET_EVERY * max(1, sum(e.seed is None for e in sheet.exercises))


def _worker_draw(
    tasks: list[tuple[list[tuple[int, str, int]], Any]], render: GroupRender | None
) -> list[tuple[list[Exercise], list[Any], Any]]:
    """The variants of each group of ``tasks`` (its draws: index of the sample in the sheet,
    student, redraw; and its tag), with what their kinds remember of them
    (:meth:`~cgtutor.kinds.base.Kind.solved_memo`: the key and mistakes their generators
    computed, which the writer would compute again) and ``render(sheet, variants, tag)``."""
    from cgtutor.kinds import get_kind

    global _WORKER_DRAWN
    assert _WORKER is not None
    sheet, key = _WORKER
    out = []
    for draws, tag in tasks:
        gs = [_variant(sheet, sheet.exercises[i], s, key, n) for i, s, n in draws]
        made = render(sheet, gs, tag) if render is not None else None
        out.append((gs, [get_kind(g.kind).solved_memo(g.params) for g in gs], made))
        _WORKER_DRAWN += len(gs)
    if _WORKER_DRAWN >= _WORKER_FORGET:
        forget_variants()  # as often as the writer forgets: memory stays bounded
        _WORKER_DRAWN = 0
    return out


class _Drawer:
    """Draws the variants the writers' iterators ask for: one group at a time when asked,
    or, in :func:`derived_in_workers` and for a roster of ``students`` large enough, in
    worker processes ahead of the asking, in order (:meth:`draws`). :meth:`close` ends the
    workers."""

    def __init__(self, sheet: Sheet, key: CourseSecret | None, students: int) -> None:
        self.sheet, self.key = sheet, key
        jobs = _JOBS.get()
        self.jobs = jobs if jobs > 1 and students >= MIN_PARALLEL_STUDENTS else 1
        self._pool: Any = None
        self._ended: Any = None

    def draws(
        self, groups: Iterable[tuple[list[Draw], Any]], render: GroupRender | None = None
    ) -> Iterator[tuple[list[Exercise], Any]]:
        """:func:`_variant` of each draw of each group (its draws and a tag), group by group
        in order, with ``render(sheet, variants, tag)`` (None without ``render``): the
        writer's own work on them, done in the worker that drew them."""
        sheet = self.sheet
        if self.jobs == 1:
            for draws, tag in groups:
                yield self._here(draws, tag, render)
            return
        from collections import deque

        from cgtutor.kinds import get_kind

        it = iter(groups)
        if self._pool is None:  # the first group here: the workers, forked after it, start
            for draws, tag in it:  # with what it imported and set up (sympy, say)
                yield self._here(draws, tag, render)
                break
        pool = self._start()
        where = {id(e): i for i, e in enumerate(sheet.exercises)}
        pending: deque[Any] = deque()
        while True:
            while len(pending) < self.jobs * IN_FLIGHT_PER_JOB:
                chunk: list[tuple[list[tuple[int, str, int]], Any]] = []
                size = 0
                for draws, tag in it:
                    chunk.append(([(where[id(e)], s, n) for e, s, n in draws], tag))
                    size += len(draws)
                    if size >= CHUNK_DRAWS:
                        break
                if not chunk:
                    break
                pending.append(pool.apply_async(_worker_draw, (chunk, render)))
            if not pending:
                return
            for gs, solved, made in pending.popleft().get():
                for g, memo in zip(gs, solved, strict=True):
                    if memo is not None:  # here, not on arrival: after the reader's forgetting
                        get_kind(g.kind).remember_solved(g.params, memo)
                yield gs, made

    def _here(
        self, draws: list[Draw], tag: Any, render: GroupRender | None
    ) -> tuple[list[Exercise], Any]:
        """One group drawn (and rendered) in this process."""
        sheet, key = self.sheet, self.key
        gs = [_variant(sheet, ex, student, key, redraw) for ex, student, redraw in draws]
        return gs, (render(sheet, gs, tag) if render is not None else None)

    def _start(self) -> Any:
        if self._pool is None:
            from cgtutor.workers import start_pool

            init = (self.sheet, self.key, store.active())
            self._ended = start_pool(self.jobs, _worker_init, init)
            self._pool = self._ended.__enter__()
        return self._pool

    def close(self) -> None:
        if self._ended is not None:
            ended, self._ended, self._pool = self._ended, None, None
            ended.__exit__(None, None, None)


def iter_variants(sheet: Sheet, secret: CourseSecret | None = None) -> Iterator[Exercise]:
    """The exercises of :func:`expand_variants`, in its order, each variant derived only when
    it is reached (a roster of thousands never sits in memory at once)."""
    return (ex for ex, _ in _variants(sheet, secret, None))


def rendered_variants(
    sheet: Sheet, render: Callable[[Exercise, int], _T], secret: CourseSecret | None = None
) -> Iterator[tuple[Exercise, _T]]:
    """:func:`iter_variants`, each exercise with ``render(exercise, position)`` (position: 1
    for the first exercise): a writer's own work on each exercise, done in the worker that
    drew the variant in :func:`derived_in_workers` (``render`` is then pickled: a function of
    a module, or a ``functools.partial`` of one), else here."""
    return _variants(sheet, secret, render)


def _made(render: Render | None, ex: Exercise, tag: int) -> Any:
    return render(ex, tag) if render is not None else None


def _each(render: Render | None) -> GroupRender | None:
    """``render`` of single exercises as the render of a group of one draw."""
    return functools.partial(_one, render) if render is not None else None


def _one(render: Render, sheet: Sheet, gs: list[Exercise], tag: Any) -> Any:
    return render(gs[0], tag)


def _student(render: StudentRender, sheet: Sheet, gs: list[Exercise], tag: Any) -> Any:
    who, fixed = tag
    return render(sheet, who, gs, fixed)


def _variants(
    sheet: Sheet, secret: CourseSecret | None, render: Render | None
) -> Iterator[tuple[Exercise, Any]]:
    if not is_per_student(sheet):
        for n, ex in enumerate(sheet.exercises, 1):
            yield ex, _made(render, ex, n)
        return
    shared, samples, explicit, students, key = _parts(sheet, secret)
    for n, ex in enumerate(shared, 1):
        yield ex, _made(render, ex, n)
    at = len(shared) + 1
    drawer = _Drawer(sheet, key, len(students) if samples else 0)
    try:
        yield from _each_drawn(drawer, students, samples, at, render)
    finally:
        drawer.close()
    at += len(students) * len(samples)
    for n, ex in enumerate(explicit, at):
        yield ex, _made(render, ex, n)


def iter_by_student(
    sheet: Sheet,
    secret: CourseSecret | None = None,
    *,
    redraws: dict[str, dict[str, int]] | None = None,
) -> Iterator[tuple[str | None, list[Exercise]]]:
    """The exercises of :func:`expand_variants` grouped by student (the shared ones first,
    under ``None``), in order of first appearance: one student's variants at a time, derived
    when the student is reached.

    With ``redraws`` (an empty dict, filled as the students are reached) the sheet's own
    ``redraws`` are not read: each variant is drawn distinct from the earlier students' as
    :func:`distinct_redraws` draws it (:func:`distinct_variant`), so a new sheet's variants
    are made once, not once for the redraws and again for the files. Once the last group is
    read, ``redraws`` holds what :func:`distinct_redraws` gives (in its order, exercise by
    exercise) for a roster that names no student twice."""
    for who, exercises, _ in _by_student(sheet, secret, None, redraws):
        yield who, exercises


def rendered_by_student(
    sheet: Sheet,
    render: Callable[[Sheet, str | None, list[Exercise], list[Exercise]], _T],
    secret: CourseSecret | None = None,
    *,
    redraws: dict[str, dict[str, int]] | None = None,
) -> Iterator[tuple[str | None, list[Exercise], _T]]:
    """:func:`iter_by_student`, each group with ``render(sheet, student, drawn, fixed)``: the
    student's variants drawn for the sheet's samples and the sheet's own entries in the group
    (``drawn + fixed`` is the group; the shared group's student is None), done in the worker
    that drew the group in :func:`derived_in_workers`, else here, as
    :func:`rendered_variants` renders. A group whose variant was redrawn here (``redraws``)
    is rendered here again."""
    return _by_student(sheet, secret, render, redraws)


def _by_student(
    sheet: Sheet,
    secret: CourseSecret | None,
    render: StudentRender | None,
    redraws: dict[str, dict[str, int]] | None,
) -> Iterator[tuple[str | None, list[Exercise], Any]]:
    if not is_per_student(sheet):
        groups: dict[str | None, list[Exercise]] = {}
        for ex in sheet.exercises:
            groups.setdefault(ex.student, []).append(ex)
        for who, exs in groups.items():
            yield who, exs, (render(sheet, who, [], exs) if render is not None else None)
        return
    shared, samples, explicit, students, key = _parts(sheet, secret)
    own: dict[str, list[Exercise]] = {}
    for ex in explicit:
        assert ex.student is not None
        own.setdefault(ex.student, []).append(ex)
    times: dict[str, int] = {}
    for sid in students:
        times[sid] = times.get(sid, 0) + 1
    order: list[str | None] = [None] if shared else []
    order += list(dict.fromkeys([*(students if samples else []), *own]))
    seen: dict[str, set[str]] = {ex.id: set() for ex in samples}
    found: dict[str, dict[str, int]] = {}
    drawer = _Drawer(sheet, key, len(students) if samples else 0)
    ahead = render if drawer.jobs > 1 else None  # here: rendered once the group is final
    try:
        drawn = drawer.draws(
            (
                (
                    [
                        (ex, who, 0 if redraws is not None else redraw_of(sheet, who, ex.id))
                        for _ in range(times.get(who, 0) if samples else 0)
                        for ex in samples
                    ],
                    (who, own.get(who, [])),
                )
                for who in order
                if who is not None
            ),
            functools.partial(_student, ahead) if ahead is not None else None,
        )
        for n, who in enumerate(order):
            if who is None:
                yield None, list(shared), _made_group(render, sheet, None, [], list(shared))
                continue
            if n % FORGET_EVERY == 0:
                forget_variants()  # those before are written: memory does not grow
            gs, made = next(drawn)
            derived = gs
            if redraws is not None:
                derived = [
                    distinct_variant(sheet, ex, who, key, seen[ex.id], found, first=g)
                    for g, ex in zip(
                        gs, [ex for _ in range(times.get(who, 0)) for ex in samples], strict=True
                    )
                ]
            fixed = own.get(who, [])
            if ahead is None or any(d is not g for d, g in zip(derived, gs, strict=True)):
                made = _made_group(render, sheet, who, derived, fixed)
            yield who, derived + fixed, made
    finally:
        drawer.close()
    if redraws is not None:  # in distinct_redraws' order: exercise by exercise
        redraws.update((ex.id, found[ex.id]) for ex in samples if ex.id in found)


def _made_group(
    render: StudentRender | None,
    sheet: Sheet,
    who: str | None,
    drawn: list[Exercise],
    fixed: list[Exercise],
) -> Any:
    return render(sheet, who, drawn, fixed) if render is not None else None


def iter_by_id(
    sheet: Sheet, secret: CourseSecret | None = None
) -> Iterator[tuple[str, Iterator[Exercise]]]:
    """The exercises of :func:`expand_variants` grouped by exercise id (all variants of one
    exercise together), in order of first appearance; each group's variants are derived one
    at a time as the group is read (read each group before the next)."""
    for ref, group in _by_id(sheet, secret, None):
        yield ref, (ex for ex, _ in group)


def rendered_by_id(
    sheet: Sheet, render: Callable[[Exercise, int], _T], secret: CourseSecret | None = None
) -> Iterator[tuple[str, Iterator[tuple[Exercise, _T]]]]:
    """:func:`iter_by_id`, each exercise with ``render(exercise, position)`` (position: 1 for
    the first exercise of its group), as :func:`rendered_variants` renders."""
    return _by_id(sheet, secret, render)


def _each_drawn(
    drawer: _Drawer,
    students: Sequence[str],
    samples: Sequence[Exercise],
    at: int,
    render: Render | None,
) -> Iterator[tuple[Exercise, Any]]:
    """Every student's variant of each of ``samples``, student by student, each with
    ``render(variant, position)`` (positions from ``at``); what the kinds remember is
    forgotten every :data:`FORGET_EVERY` students (those before are written: memory stays
    bounded)."""
    sheet = drawer.sheet
    drawn = drawer.draws(
        (
            ([(ex, sid, redraw_of(sheet, sid, ex.id))], at + i * len(samples) + j)
            for i, sid in enumerate(students)
            for j, ex in enumerate(samples)
        ),
        _each(render),
    )
    for n, _sid in enumerate(students):
        if n % FORGET_EVERY == 0:
            forget_variants()
        for _ in samples:
            gs, made = next(drawn)
            yield gs[0], made


def _by_id(
    sheet: Sheet, secret: CourseSecret | None, render: Render | None
) -> Iterator[tuple[str, Iterator[tuple[Exercise, Any]]]]:
    if not is_per_student(sheet):
        groups: dict[str, list[Exercise]] = {}
        for ex in sheet.exercises:
            groups.setdefault(ex.id, []).append(ex)
        for ref, exs in groups.items():
            yield ref, ((ex, _made(render, ex, n)) for n, ex in enumerate(exs, 1))
        return
    shared, samples, explicit, students, key = _parts(sheet, secret)
    ids = [e.id for e in shared]
    if students:
        ids += [e.id for e in samples]
    ids += [e.id for e in explicit]
    drawer = _Drawer(sheet, key, len(students) if samples else 0)

    def group(ref: str) -> Iterator[tuple[Exercise, Any]]:
        first = [e for e in shared if e.id == ref]
        for n, ex in enumerate(first, 1):
            yield ex, _made(render, ex, n)
        at = len(first) + 1
        mine = [ex for ex in samples if ex.id == ref]
        if mine:
            yield from _each_drawn(drawer, students, mine, at, render)
            at += len(students) * len(mine)
        for n, ex in enumerate((e for e in explicit if e.id == ref), at):
            yield ex, _made(render, ex, n)

    try:
        for ref in dict.fromkeys(ids):
            yield ref, group(ref)
    finally:
        drawer.close()


class CodeIndex:
    """Reads the exercise column of an answers file where students wrote the code of their
    handout (``149311a9f884``, or ``w#149311a9f884``) instead of the exercise id.

    :meth:`lookup` gives the ``(student or None, exercise id)`` of a written code, or None
    for an exercise id of the sheet and for text that is no code of it. The codes are indexed
    once, on the first text that is not an exercise id but looks like a code; a secret sheet
    needs its course secret for that (without it no code is found, and :attr:`error` says
    why).
    """

    def __init__(self, sheet: Sheet, secret: CourseSecret | None = None) -> None:
        self.sheet = sheet
        self.secret = secret
        self.ids = frozenset(e.id for e in sheet.exercises)
        self._codes: dict[str, list[Any]] | None = None
        self.error: str | None = None

    def lookup(self, written: str) -> tuple[str | None, str] | None:
        if written in self.ids:
            return None
        code = written.rsplit("#", 1)[-1].strip().lower()
        if not looks_like_code(code):
            return None
        if self._codes is None:
            try:
                self._codes = variant_codes(self.sheet, self.secret)
            except CgtutorError as err:
                self._codes, self.error = {}, str(err)
        pairs = self._codes.get(code, [])
        return pairs[0] if len(pairs) == 1 else None

    def exercise_id(self, student: str, written: str) -> str:
        """The exercise id a row names: ``written`` itself, or the exercise of its code when
        the code is ``student``'s own variant (or a shared exercise)."""
        hit = self.lookup(written)
        if hit is None or (hit[0] is not None and hit[0] != student):
            return written
        return hit[1]


class StudentIds:
    """Student ids as an answers file writes them → the id the sheet knows: ids are compared
    after Unicode NFC normalisation (a name typed on a Mac or copied from a PDF may come
    decomposed, NFD: ``"Zoe\\u0308"`` for ``"Zoë"``), and a student of the sheet keeps the
    sheet's own spelling (its variants derive from it). Spellings that were changed are
    recorded in :attr:`respelled` (the id → the other spellings seen), for a note.

    Example
    -------
    >>> from cgtutor.sheets.sheet import Sheet
    >>> sheet = Sheet("w", "de", [], seed=1, meta={"per_student": True, "students": ["Zo\\xeb"]})
    >>> ids = StudentIds(sheet)
    >>> ascii(ids.canonical("Zoe\\u0308")), ascii(ids.respelled)
    ("'Zo\\\\xeb'", "{'Zo\\\\xeb': ['Zoe\\\\u0308']}")
    """

    #: Spellings remembered (then the memo starts again; the result is the same).
    MEMO_MAX = 100_000

    def __init__(self, sheet: Sheet) -> None:
        self.known: dict[str, str] = {}
        for sid in students_of(sheet):
            self.known.setdefault(unicodedata.normalize("NFC", sid), sid)
        self._memo: dict[str, str] = {}
        self.respelled: dict[str, list[str]] = {}
        #: an ASCII id is its own canonical form (ASCII is NFC, and no id of the sheet is
        #: spelled otherwise and normalises to ASCII): callers may skip :meth:`canonical`
        self.ascii_same = all(k == v for k, v in self.known.items() if k.isascii())

    def canonical(self, sid: str) -> str:
        """The id ``sid`` counts as (``sid`` itself when it is ASCII and written as the sheet
        writes it, the common case)."""
        got = self._memo.get(sid)
        if got is not None:
            return got
        if sid.isascii() and self.ascii_same:
            got = sid
        else:
            nfc = unicodedata.normalize("NFC", sid)
            got = self.known.get(nfc, nfc)
            if got != sid:
                seen = self.respelled.setdefault(got, [])
                if sid not in seen and len(seen) < 10:
                    seen.append(sid)
        if len(self._memo) >= self.MEMO_MAX:
            self._memo.clear()
        self._memo[sid] = got
        return got

    def notices(self) -> list[str]:
        """One note per id that was written in another Unicode form than the sheet's (or
        than its NFC form), showing the forms as escapes (they look the same)."""
        out = []
        for sid, others in self.respelled.items():
            forms = ", ".join(ascii(o) for o in others)
            out.append(
                f"the student id {sid!r} ({ascii(sid)}) was also written as {forms}: the same "
                "letters in another Unicode form (composed or decomposed); counted as one "
                "student (ids are compared after NFC normalisation)"
            )
        return out
