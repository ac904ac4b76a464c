"""The JSON export: the sheet, and per exercise its statement and answer key."""

from __future__ import annotations

import functools
import io
import json
from typing import Any, TextIO

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Figure
from cgtutor.outputs.common import _lang_of, rendered, variant_code, variants
from cgtutor.outputs.record import answer_record
from cgtutor.sheets.sheet import Exercise, Sheet

#: Version tag of the JSON export (bump on incompatible changes).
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


def _exercise_json(ex: Exercise, lg: str) -> dict[str, Any]:
    k = get_kind(ex.kind)
    st = k.statement(ex.params, lg)
    return {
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
        "answer": answer_record(k.key(ex.params)),
    }


def _exercise_item(lg: str, ex: Exercise, _n: int) -> str:
    """An exercise of :func:`write_sheet_json`, indented as an item of its list (in the worker
    that drew the variant where there are workers)."""
    item = json.dumps(_exercise_json(ex, lg), ensure_ascii=False, indent=2)
    return item.replace("\n", "\n    ")


def sheet_json_data(sheet: Sheet, *, lang: str | None = None) -> dict[str, Any]:
    """The JSON export as data: the sheet, and per exercise its statement and answer key."""
    lg = _lang_of(sheet, lang)
    return {
        "format": JSON_FORMAT,
        "lang": lg,
        "sheet": sheet_data(sheet),
        "exercises": [_exercise_json(ex, lg) for ex in variants(sheet)],
    }


def sheet_json(sheet: Sheet, *, lang: str | None = None) -> str:
    """The JSON export as text (UTF-8, indented)."""
    buf = io.StringIO()
    write_sheet_json(sheet, buf, lang=lang)
    return buf.getvalue()


def write_sheet_json(sheet: Sheet, out: TextIO, *, lang: str | None = None) -> None:
    """:func:`sheet_json` written to ``out`` one exercise at a time (bounded memory): the
    same text as ``json.dumps(sheet_json_data(sheet), ensure_ascii=False, indent=2)``."""
    lg = _lang_of(sheet, lang)
    head = {"format": JSON_FORMAT, "lang": lg, "sheet": sheet_data(sheet), "exercises": []}
    text = json.dumps(head, ensure_ascii=False, indent=2)
    tail = "[]\n}"
    assert text.endswith(tail)
    out.write(text[: -len(tail)])
    first = True
    for _ex, item in rendered(sheet, functools.partial(_exercise_item, lg)):
        out.write(("[\n    " if first else ",\n    ") + item)
        first = False
    out.write(tail if first else "\n  ]\n}")
    out.write("\n")
