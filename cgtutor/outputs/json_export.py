"""The JSON export: the sheet, and per exercise its statement and answer key."""

from __future__ import annotations

import json

#: Version tag of the JSON export (bump on incompatible changes).
from typing import Any

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Figure
from cgtutor.outputs.common import _lang_of, expanded, variant_code
from cgtutor.outputs.record import answer_record
from cgtutor.sheets.sheet import Sheet

JSON_FORMAT = "cgtutor-sheet/1"


# ---------------------------------------------------------------------------------------------
# JSON
# ---------------------------------------------------------------------------------------------


def sheet_data(sheet: Sheet) -> dict[str, Any]:
    """The sheet as the data :func:`cgtutor.sheets.sheet.sheet_from_data` reads (TOML's shape)."""
    data: dict[str, Any] = {"title": sheet.title, "lang": sheet.lang}
    if sheet.seed is not None:
        data["seed"] = sheet.seed
    data.update(sheet.meta)
    data["exercise"] = [ex.to_table() for ex in sheet.exercises]
    return data


def _figure_json(fig: Figure) -> dict[str, Any]:
    return {
        "type": fig.type,
        "caption": fig.caption,
        "data": json.loads(json.dumps(dict(fig.data), default=str)),
    }


def sheet_json_data(sheet: Sheet, *, lang: str | None = None) -> dict[str, Any]:
    """The JSON export as data: the sheet, and per exercise its statement and answer key."""
    original, sheet = sheet, expanded(sheet)
    lg = _lang_of(sheet, lang)
    exercises = []
    for ex in sheet.exercises:
        k = get_kind(ex.kind)
        st = k.statement(ex.params, lg)
        exercises.append(
            {
                "id": ex.id,
                "ref": ex.ref,
                "kind": ex.kind,
                "seed": ex.seed,
                "student": ex.student,
                "variant": ex.variant,
                "code": variant_code(ex),
                "title": k.title(lg),
                "statement": {
                    "text": st.text,
                    "answer_format": st.answer_format,
                    "figures": [_figure_json(f) for f in st.figures],
                },
                "answer": answer_record(k.expected(ex.params)),
            }
        )
    return {
        "format": JSON_FORMAT,
        "lang": lg,
        "sheet": sheet_data(original),
        "exercises": exercises,
    }


def sheet_json(sheet: Sheet, *, lang: str | None = None) -> str:
    """The JSON export as text (UTF-8, indented)."""
    return json.dumps(sheet_json_data(sheet, lang=lang), ensure_ascii=False, indent=2) + "\n"
