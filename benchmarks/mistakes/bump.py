"""Mistakes in Blinn's bump mapping: the height differences, the perturbed normal and its
diffuse term (kind ``bump``, the value question; the multiple-choice variant is left out).

Sources: teaching experience with bump-mapping exercises (the difference scheme confused, the
½ of central differences, h_u and h_v exchanged, the gradient's sign, N' not normalised, the
diffuse term computed with the old normal or an unnormalised L, the grid read transposed or
with v running the other way) after J. F. Blinn, "Simulation of wrinkled surfaces" (1978)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model
from benchmarks.mistakes._tex import fr

KIND = "bump"


class _B:
    def __init__(self, p: Mapping[str, Any]) -> None:
        self.h = [[fr(v) for v in row] for row in p["heights"]]
        self.i, self.j = (int(c) for c in p["at"])
        self.scheme = p["differences"]
        self.T = [fr(c) for c in p.get("tangent", [1, 0, 0])]
        self.B = [fr(c) for c in p.get("bitangent", [0, 1, 0])]
        t, b = self.T, self.B
        self.N = [t[1] * b[2] - t[2] * b[1], t[2] * b[0] - t[0] * b[2], t[0] * b[1] - t[1] * b[0]]
        self.l = [fr(c) for c in p["light"]]

    def at(self, i: int, j: int, grid: Sequence[Sequence[Fraction]] | None = None) -> Fraction:
        g = grid or self.h
        if not (0 <= j < len(g) and 0 <= i < len(g[0])):
            raise IndexError
        return g[j][i]

    def dh(self, scheme: str | None = None, grid: Sequence[Sequence[Fraction]] | None = None,
           i: int | None = None, j: int | None = None) -> tuple[Fraction, Fraction]:  # fmt: skip
        s = scheme or self.scheme
        i = self.i if i is None else i
        j = self.j if j is None else j
        if s == "central":
            return ((self.at(i + 1, j, grid) - self.at(i - 1, j, grid)) / 2,
                    (self.at(i, j + 1, grid) - self.at(i, j - 1, grid)) / 2)  # fmt: skip
        if s == "backward":
            return (self.at(i, j, grid) - self.at(i - 1, j, grid),
                    self.at(i, j, grid) - self.at(i, j - 1, grid))  # fmt: skip
        return (self.at(i + 1, j, grid) - self.at(i, j, grid),
                self.at(i, j + 1, grid) - self.at(i, j, grid))  # fmt: skip

    def raw_normal(self, hu: Fraction, hv: Fraction, sign: int = -1) -> list[Fraction]:
        return [
            n + sign * (hu * t + hv * b) for n, t, b in zip(self.N, self.T, self.B, strict=True)
        ]


def _unit(v: Sequence[Any]) -> list[float]:
    n = math.sqrt(sum(float(c) ** 2 for c in v))
    return [float(c) / n for c in v]


def _cos(n: Sequence[Any], l: Sequence[Fraction], unit_l: bool = True) -> float:
    ll = math.sqrt(sum(float(c) ** 2 for c in l)) if unit_l else 1.0
    return max(sum(float(a) * float(b) for a, b in zip(n, l, strict=True)) / ll, 0.0)


def _answer(q: _B, hu: Fraction, hv: Fraction, *, sign: int = -1, renorm: bool = True,
            old_normal: bool = False, unit_l: bool = True) -> list[Any]:  # fmt: skip
    raw = q.raw_normal(hu, hv, sign)
    n = _unit(raw) if renorm else raw
    d = _cos(q.N, q.l, unit_l)
    return [hu, hv, *n, d if old_normal else _cos(n, q.l, unit_l), d]


def _value(p: Mapping[str, Any]) -> bool:
    return p.get("question", "value") == "value"


def key(p: Mapping[str, Any]) -> list[Any] | None:
    if not _value(p):
        return None
    q = _B(p)
    return _answer(q, *q.dh())


def _with(scheme: str | None = None, **kw: Any) -> Any:
    def fn(p: Mapping[str, Any]) -> list[Any] | None:
        if not _value(p):
            return None
        q = _B(p)
        if scheme is not None and q.scheme == scheme:
            return None
        try:
            hu, hv = q.dh(scheme)
        except IndexError:
            return None
        return _answer(q, hu, hv, **kw)

    return fn


_central = model("central-for-forward", "central differences where forward ones are asked",
                 "central-not-forward")(_with("central"))  # fmt: skip
_forward = model("forward-for-central", "forward differences where central ones are asked",
                 "forward-not-central")(_with("forward"))  # fmt: skip


@model("central-without-half", "central differences without the ½ (h(i+1) − h(i−1))",
       "central-no-half")  # fmt: skip
def _no_half(p: Mapping[str, Any]) -> list[Any] | None:
    if not _value(p) or p["differences"] != "central":
        return None
    q = _B(p)
    hu, hv = q.dh()
    return _answer(q, 2 * hu, 2 * hv)


@model("hu-hv-exchanged", "h_u and h_v exchanged (the gradient's components swapped)",
       "axes-swapped")  # fmt: skip
def _swap(p: Mapping[str, Any]) -> list[Any] | None:
    if not _value(p):
        return None
    q = _B(p)
    hu, hv = q.dh()
    return _answer(q, hv, hu)


_no_renorm = model("n-prime-not-normalised", "N' = N − h_u·T − h_v·B left unnormalised",
                   "no-renormalize")(_with(renorm=False))  # fmt: skip
_sign = model("gradient-sign-flipped", "N' = N + h_u·T + h_v·B (the gradient's sign flipped)",
              "height-sign")(_with(sign=+1))  # fmt: skip
_old = model("diffuse-with-old-normal", "max(N'·L, 0) computed with the unperturbed N",
             "unperturbed-diffuse")(_with(old_normal=True))  # fmt: skip


@model("l-not-normalised", "L = l used without dividing by |l|", "light-not-normalized")
def _l(p: Mapping[str, Any]) -> list[Any] | None:
    if not _value(p):
        return None
    q = _B(p)
    if sum(c * c for c in q.l) == 1:
        return None
    return _answer(q, *q.dh(), unit_l=False)


@model("backward-for-forward", "backward differences h(i) − h(i−1) where forward ones are "
       "asked", "backward-differences")  # fmt: skip
def _backward(p: Mapping[str, Any]) -> list[Any] | None:
    if not _value(p) or p["differences"] != "forward":
        return None
    return _with("backward")(p)


@model("grid-read-transposed", "the height grid read as h[i][j] (column and row exchanged)",
       "grid-transposed")  # fmt: skip
def _transposed(p: Mapping[str, Any]) -> list[Any] | None:
    if not _value(p):
        return None
    q = _B(p)
    g = [list(col) for col in zip(*q.h, strict=True)]
    try:
        hu, hv = q.dh(grid=g)
    except IndexError:
        return None
    return _answer(q, hu, hv)


@model("v-rows-reversed", "the grid's rows taken as running against v (row 0 at the far end): "
       "h_v from the row before instead of the row after", "v-direction-reversed")  # fmt: skip
def _v_rev(p: Mapping[str, Any]) -> list[Any] | None:
    if not _value(p):
        return None
    q = _B(p)
    g = list(reversed(q.h))
    try:
        hu, hv = q.dh(grid=g, j=len(q.h) - 1 - q.j)
    except IndexError:
        return None
    return _answer(q, hu, hv)


MODELS: list[Model] = [_central, _forward, _no_half, _swap, _no_renorm, _sign, _old, _l,
                       _backward, _transposed, _v_rev]  # fmt: skip
