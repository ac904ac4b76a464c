"""Mistakes in the level of detail and the mip levels it selects (kind ``lod``).

Sources: teaching experience with the slides' footprint exercise (the logarithm's base, the
footprint's orientation, the repeat factor), the OpenGL specification's rules that students
misread (§8.14: ρ as the maximum of the two derivative lengths, λ = log₂ ρ, the NEAREST level
⌈λ + ½⌉ − 1, the LINEAR weight λ − ⌊λ⌋), and the usual slips with vector lengths (the root
forgotten, derivatives of different screen axes combined)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model
from benchmarks.mistakes._tex import fr

KIND = "lod"


def _read(p: Mapping[str, Any]) -> tuple[Fraction, Fraction, int]:
    (w, h), (px, py) = p["texture"], p["quad"]
    s, t = (fr(v) for v in p.get("repeat", [1, 1]))
    q = int(math.log2(max(w, h)))
    return Fraction(w) * s / px, Fraction(h) * t / py, q


def _levels(lam: float, q: int, clamp: bool = True) -> list[Any]:
    """(d, d1, d2, w) for a level of detail λ by the GL rules (``clamp``: at most q)."""
    top = q if clamp else 10**6
    d = 0 if lam <= 0.5 else min(top, math.ceil(lam + 0.5) - 1)
    if lam <= 0:
        return [d, 0, 0, 0]
    if lam >= top:
        return [d, top, top, 0]
    d1 = math.floor(lam)
    return [d, d1, d1 + 1, lam - d1]


def _answer(rho: Any, lam: float, q: int, clamp: bool = True) -> list[Any]:
    return [rho, lam, *_levels(lam, q, clamp)]


def key(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = max(rx, ry)
    return _answer(rho, math.log2(rho), q)


@model("lambda-natural-log", "λ = ln ρ instead of log₂ ρ, the levels then read from that λ "
       "(the calculator's ln key)", "lambda-ln")  # fmt: skip
def _ln(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = max(rx, ry)
    return _answer(rho, math.log(rho), q)


@model("lambda-log10", "λ = log₁₀ ρ instead of log₂ ρ (the calculator's log key)",
       "lambda-log10")  # fmt: skip
def _log10(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = max(rx, ry)
    return _answer(rho, math.log10(rho), q)


@model("rho-pixels-per-texel", "ρ as pixels per texel (Px/(W·S)), the ratio upside down",
       "rho-inverted")  # fmt: skip
def _inverted(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = 1 / max(rx, ry)
    return _answer(rho, math.log2(rho), q)


@model("lambda-is-rho", "λ = ρ, the logarithm left out", "lambda-not-log")
def _no_log(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = max(rx, ry)
    return _answer(rho, float(rho), q)


@model("repeat-ignored", "the texture's repetition (S, T) left out of the derivatives",
       "repeat-ignored")  # fmt: skip
def _repeat(p: Mapping[str, Any]) -> list[Any] | None:
    if [fr(v) for v in p.get("repeat", [1, 1])] == [1, 1]:
        return None
    (w, h), (px, py) = p["texture"], p["quad"]
    rho = max(Fraction(w, px), Fraction(h, py))
    return _answer(rho, math.log2(rho), _read(p)[2])


@model("rho-minimum", "ρ from the minimum instead of the maximum of the derivative lengths",
       "min-footprint")  # fmt: skip
def _minimum(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = min(rx, ry)
    return _answer(rho, math.log2(rho), q)


@model("nearest-floor", "the MIPMAP_NEAREST level as ⌊λ⌋ (truncated, not rounded)",
       "nearest-truncated")  # fmt: skip
def _floor(p: Mapping[str, Any]) -> list[Any]:
    k = key(p)
    return [k[0], k[1], k[3], k[3], k[4], k[5]]


@model("weight-of-first-level", "the LINEAR weight given as 1 − (λ − ⌊λ⌋), the weight of "
       "d1 instead of d2", "weight-reversed")  # fmt: skip
def _weight(p: Mapping[str, Any]) -> list[Any] | None:
    k = key(p)
    if k[3] == k[4]:
        return None
    return [*k[:5], 1 - k[5]]


@model("rho-axes-mixed", "ρ = √((∂u/∂x)² + (∂v/∂y)²): derivatives of the two screen axes "
       "combined into one length", "rho-axes-mixed")  # fmt: skip
def _mixed(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = math.sqrt(float(rx * rx + ry * ry))
    return _answer(rho, math.log2(rho), q)


@model("rho-squared", "the length's square root forgotten: λ = log₂ ρ², twice the level "
       "of detail", "lambda-of-rho-squared")  # fmt: skip
def _squared(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = max(rx, ry)
    return _answer(rho * rho, 2 * math.log2(rho), q)


@model("rho-from-area", "ρ as the square root of the footprint's area (√(ρ_x·ρ_y), an "
       "isotropic average) instead of the larger length", "rho-from-area")  # fmt: skip
def _area(p: Mapping[str, Any]) -> list[Any]:
    rx, ry, q = _read(p)
    rho = math.sqrt(float(rx * ry))
    return _answer(rho, math.log2(rho), q)


MODELS: list[Model] = [_ln, _log10, _inverted, _no_log, _repeat, _minimum, _floor, _weight,
                       _mixed, _squared, _area]  # fmt: skip
