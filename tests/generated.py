"""One generation per (kind, seed) in a test process: the generators are pure (a variant is a
function of its kind and seed), so the tests that sweep the same 1,000 seeds of a kind (the
round trip, the GIFT export, the null strategies) share them. With ``-n 2`` the full depth
sends every test of a kind to one worker (``xdist_group``, ``--dist loadgroup``), so each
variant is drawn once per run.

``generate`` has the signature of :func:`cgtutor.sheets.sheet.generate`; the parameters are
deep-copied out of the cache, so a test that changes them changes only its own copy.
"""

from __future__ import annotations

import copy
import functools
from typing import Any

from cgtutor.kinds.base import DEFAULT_LANG
from cgtutor.sheets.sheet import Exercise
from cgtutor.sheets.sheet import generate as _generate


@functools.cache
def _params(kind: str, seed: int) -> dict[str, Any]:
    return _generate(kind, seed).params


def generate(
    kind: str, seed: int, *, lang: str = DEFAULT_LANG, ex_id: str | None = None
) -> Exercise:
    """:func:`cgtutor.sheets.sheet.generate`, remembered per (kind, seed)."""
    params = copy.deepcopy(_params(kind, seed))
    return Exercise(id=ex_id or f"{kind}@{seed}", kind=kind, params=params, lang=lang, seed=seed)
