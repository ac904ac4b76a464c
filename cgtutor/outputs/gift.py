"""GIFT: Moodle's plain-text question format.

GIFT has one answer block per question and no cloze, so what it can carry decides the
question (docs/exports.md):

- one number → a numerical question ``{#=value:tolerance#… =%0%wrong:tolerance#…}``;
- one word (``border``, a colour) → a short answer ``{=word#… =%0%wrong#…}``;
- a choice → a multiple-choice question ``{=right#… ~wrong#…}``;
- several values → the whole exercise as one multiple-choice question of whole answers: the
  right one and the answer of each named misconception, each with ``check``'s feedback. An
  exercise with no misconception answer to offer cannot be carried: :class:`GiftError` (use
  Moodle XML, whose cloze question keeps the values together).

Every wrong answer carries its misconception's feedback (:mod:`cgtutor.outputs.feedback`);
numbers are plain decimals (GIFT's grammar has no exponent); every text from a sheet or roster
is put on one line and escaped (:func:`gift_escape`). No question names a student: a random
draw from the exercise's category may give anyone any variant.
"""

from __future__ import annotations

import functools
import html
import io
import re
from collections.abc import Iterable
from typing import TextIO

from cgtutor.errors import CgtutorError
from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Expected, Kind, Misconception, tr
from cgtutor.outputs.common import (
    _lang_of,
    _sheet_name,
    identity_line,
    one_line,
    rendered_groups,
)
from cgtutor.outputs.feedback import (
    choice_feedback,
    right_feedback,
    whole_wrongs,
)
from cgtutor.outputs.figures import require_whole
from cgtutor.outputs.lms import lms_answer_format, lms_field
from cgtutor.outputs.moodle import _question_name, moodle_category, solution_html, statement_html
from cgtutor.records import replace
from cgtutor.sheets.sheet import Exercise, Sheet
from cgtutor.sheets.variants import key_and_mistakes

#: Characters GIFT treats as syntax; escaped with a backslash in names and texts.
GIFT_SPECIAL = "\\~=#{}:"


class GiftError(CgtutorError):
    """An exercise GIFT's grammar cannot carry."""


def gift_escape(text: str) -> str:
    """Escape GIFT's special characters ``~ = # { } :`` (and ``\\``) with a backslash;
    line breaks become spaces (a blank line would end the question)."""
    for c in GIFT_SPECIAL:  # the backslash first; one str.replace each (a scan in C: far
        if c in text:  # quicker on long texts than a pattern, or str.translate off ASCII)
            text = text.replace(c, "\\" + c)
    return _GIFT_BREAK.sub(" ", text) if "\n" in text else text


_GIFT_BREAK = re.compile(r"\s*\n\s*")


def _g(text: str) -> str:
    """Any text for a GIFT line: on one line, control characters replaced, escaped."""
    return gift_escape(one_line(text))


def _fb(text: str) -> str:
    """A feedback text (HTML, like the question text)."""
    return _g(html.escape(text, quote=False))


def gift(sheet: Sheet, *, lang: str | None = None) -> str:
    """The sheet as Moodle GIFT text: ``$CATEGORY:`` per exercise, one question per variant
    (see the module docstring). Texts are ``[html]``; the worked solution is the general
    feedback (``####``).

    Raises
    ------
    GiftError
        An exercise GIFT cannot carry (several values and no misconception answer).
    """
    buf = io.StringIO()
    write_gift(sheet, buf, lang=lang)
    return buf.getvalue()


def write_gift(sheet: Sheet, out: TextIO, *, lang: str | None = None) -> None:
    """:func:`gift` written to ``out`` one question at a time (bounded memory; on a
    :class:`GiftError` what was written is incomplete: write to a file that is discarded)."""
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    out.write(f"// {' '.join(one_line(sheet.title).split())} (cgtutor)")
    questions = functools.partial(_gift_text, lg, name)
    for ref, variants in rendered_groups(sheet, questions):
        out.write(f"\n\n$CATEGORY: {moodle_category(sheet, ref)}")
        for _ex, text in variants:
            out.write(text)
    out.write("\n")


def _gift_text(lang: str, sheet_name: str | None, ex: Exercise, _n: int) -> str:
    """The questions of ``ex`` as :func:`write_gift` writes them (in the worker that drew the
    variant where there are workers)."""
    return "".join("\n\n" + block for block in _gift_questions(ex, lang, sheet_name))


def _gift_questions(ex: Exercise, lang: str, sheet_name: str | None) -> Iterable[str]:
    k = get_kind(ex.kind)
    exp, wrong = key_and_mistakes(ex)
    st = k.statement(ex.params, lang)
    require_whole(st.figures, ex.id)
    if exp.choices is None and len(exp.values) == 1:  # one field: said as Moodle reads it
        st = replace(st, answer_format=lms_answer_format(exp, lang, st.answer_format))
    elif exp.choices is None:  # several values: one choice of whole answers (see above)
        pick = tr(lang, de="Antwort: Wählen Sie die richtige.", en="Answer: choose the right one.")
        st = replace(st, answer_format=pick)
    text = statement_html(st, lang, identity_line(ex, sheet_name, lang, with_student=False))
    general = solution_html(ex, lang)
    head = f"::{_g(_question_name(ex, lang))}::[html]{_g(text)} "
    yield head + "{" + _answer_block(k, exp, wrong, ex, lang) + f" ####{_g(general)}" + "}"


def _answer_block(
    k: Kind, exp: Expected, wrong: list[Misconception], ex: Exercise, lang: str
) -> str:
    ok = _fb(right_feedback(lang))
    if exp.choices is not None:
        right = int(exp.values[0])
        why = choice_feedback(k, exp, wrong, lang)
        opts = []
        for i, c in enumerate(exp.choices):
            mark, fb = ("=", ok) if i == right else ("~", _fb(why[i]) if i in why else "")
            opts.append(f"{mark}{_g(html.escape(c, quote=False))}" + (f"#{fb}" if fb else ""))
        return " ".join(opts)
    if len(exp.values) == 1:
        field = lms_field(k, exp, wrong, 0, lang)
        parts = []
        for a in field.answers:
            mark = "=" if a.fraction == 100 else f"=%{a.fraction}%"
            body = f"{a.text}:{a.tolerance}" if a.tolerance is not None else _g(a.text)
            parts.append(f"{mark}{body}#{_fb(a.feedback)}")
        return ("#" if field.type == "numerical" else "") + " ".join(parts)
    options = whole_wrongs(k, exp, wrong, lang)
    if not options:
        raise GiftError(
            f"GIFT cannot carry exercise {one_line(ex.id)!r}: it asks for {len(exp.values)} "
            "values, and GIFT has no question with several fields (and no named mistake gives "
            "a whole answer to choose from); export the sheet with --format moodle-xml"
        ).with_german(
            f"GIFT kann die Aufgabe „{one_line(ex.id)}“ nicht aufnehmen: Sie verlangt "
            f"{len(exp.values)} Werte, und GIFT hat keine Frage mit mehreren Feldern (und kein "
            "benannter Fehler ergibt eine ganze Antwort zur Auswahl); exportieren Sie das Blatt "
            "mit --format moodle-xml"
        )
    entries = [(exp.canonical(lang), f"={_g(exp.canonical(lang))}#{ok}")]
    entries += [(w.text, f"~{_g(w.text)}#{_fb(w.feedback)}") for w in options]
    entries.sort(key=lambda e: e[0])  # the right answer is not always the first
    return " ".join(e for _, e in entries)
