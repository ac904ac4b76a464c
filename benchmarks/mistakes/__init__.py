"""A catalogue of the mistakes students make, one module per kind (issue 21).

Each module ``benchmarks/mistakes/<kind_module>.py`` exposes ``KIND`` (the kind's name, e.g.
``"diffuse"``) and ``MODELS`` (a list of :class:`Model`). A model computes the answer a student
who makes that mistake writes, from the exercise's parameters, with code of its own: never by
calling the kind's ``misconceptions()`` or its mistake functions, so that the benchmark
(``benchmarks/diagnose_bench.py``) measures whether the kind names real mistakes truly, not
whether it agrees with itself.

:func:`catalogue` imports every module of this folder that has ``KIND`` and ``MODELS``.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

#: What a model returns: the mistaken components in the kind's answer order, or None where
#: the mistake does not apply to this variant (a scene with one light has no "wrong light").
Values = Sequence[Fraction | int | float] | None


@dataclass(frozen=True)
class Model:
    """One modelled student mistake.

    ``about`` says in one line what the student did and, where known, where the mistake is
    documented (teaching experience, the graphics-education literature). ``true_codes`` are
    the kind's misconception codes that name this mistake truly.
    """

    name: str
    about: str
    answer: Callable[[Mapping[str, Any]], Values]
    true_codes: frozenset[str]


def model(name: str, about: str, *codes: str) -> Callable[[Callable[..., Values]], Model]:
    """Decorator: ``@model("l-not-normalised", "…", "light-not-normalized")`` over a function
    of the parameters makes it a :class:`Model`."""

    def wrap(fn: Callable[..., Values]) -> Model:
        return Model(name=name, about=about, answer=fn, true_codes=frozenset(codes))

    return wrap


def catalogue() -> dict[str, list[Model]]:
    """Kind name -> its models, from every module of this folder with KIND and MODELS (in
    the order of the module names)."""
    out: dict[str, list[Model]] = {}
    folder = str(Path(__file__).resolve().parent)
    for info in sorted(pkgutil.iter_modules([folder]), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        kind = getattr(mod, "KIND", None)
        models = getattr(mod, "MODELS", None)
        if kind is None or models is None:
            continue
        if kind in out:
            raise ValueError(f"two catalogues for the kind {kind!r} ({info.name})")
        names = [m.name for m in models]
        if len(set(names)) != len(names):
            raise ValueError(f"{info.name}: two models with the same name")
        out[kind] = list(models)
    return out
