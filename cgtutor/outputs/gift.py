"""GIFT: Moodle's plain-text question format."""

from __future__ import annotations

import html
import re

#: Version tag of the JSON export (bump on incompatible changes).
from collections.abc import Iterable

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import tr
from cgtutor.outputs.common import (
    _by_id,
    _lang_of,
    _sheet_name,
    expanded,
    identity_line,
    number_text,
)
from cgtutor.outputs.moodle import _question_name, moodle_category, statement_html
from cgtutor.outputs.record import bands, component_text, is_numeric_text
from cgtutor.sheets.sheet import Exercise, Sheet

#: Characters GIFT treats as syntax; escaped with a backslash in names and texts.
GIFT_SPECIAL = "\\~=#{}:"


# ---------------------------------------------------------------------------------------------
# GIFT
# ---------------------------------------------------------------------------------------------


def gift_escape(text: str) -> str:
    """Escape GIFT's special characters ``~ = # { } :`` (and ``\\``) with a backslash;
    line breaks become spaces (a blank line would end the question)."""
    out = re.sub(r"([\\~=#{}:])", r"\\\1", text)
    return re.sub(r"\s*\n\s*", " ", out)


def gift(sheet: Sheet, *, lang: str | None = None) -> str:
    """The sheet as Moodle GIFT text.

    ``$CATEGORY:`` per exercise; a single value is ``{#value:tolerance}``, several values
    become one question per component (GIFT has no cloze; use Moodle XML to keep a student's
    components together); a component written as a word is a short answer ``{=word}``;
    choices are ``{=right ~wrong …}``. Texts are ``[html]``.
    """
    sheet = expanded(sheet)
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    blocks = [f"// {' '.join(sheet.title.split())} (cgtutor)"]
    for ref, variants in _by_id(sheet):
        blocks.append(f"$CATEGORY: {moodle_category(sheet, ref)}")
        for ex in variants:
            blocks.extend(_gift_questions(ex, lg, name))
    return "\n\n".join(blocks) + "\n"


def _gift_questions(ex: Exercise, lang: str, sheet_name: str | None) -> Iterable[str]:
    k = get_kind(ex.kind)
    exp = k.expected(ex.params)
    st = k.statement(ex.params, lang)
    text = statement_html(st, lang, identity_line(ex, sheet_name, lang))
    qname = _question_name(ex, lang)
    if exp.choices is not None:
        right = int(exp.values[0])
        opts = " ".join(
            ("=" if i == right else "~") + gift_escape(c) for i, c in enumerate(exp.choices)
        )
        yield f"::{gift_escape(qname)}::[html]{gift_escape(text)} {{{opts}}}"
        return
    band = bands(exp)
    n = len(exp.values)
    for i, label in enumerate(exp.labels):
        word = component_text(exp, i, lang)
        if is_numeric_text(word):
            ans = f"{{#{number_text(exp.values[i])}:{number_text(band[i])}}}"
        else:
            words = dict.fromkeys(
                [word, component_text(exp, i, "en"), component_text(exp, i, "de")]
            )
            ans = "{" + " ".join("=" + gift_escape(w) for w in words) + "}"
        if n == 1:
            yield f"::{gift_escape(qname)}::[html]{gift_escape(text)} {ans}"
        else:
            ask = tr(lang, de=f"Wert {i + 1} von {n}: {label}", en=f"Value {i + 1} of {n}: {label}")
            part = text + f"<p><strong>{html.escape(ask)}</strong></p>"
            yield f"::{gift_escape(qname + ' [' + label + ']')}::[html]{gift_escape(part)} {ans}"
