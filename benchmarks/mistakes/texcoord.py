"""Mistakes in interpolating texture coordinates with barycentric weights (kind ``texcoord``).

Sources: teaching experience with the slides' exercise (pairing weights and corners, the
normalisation by the whole area), and the usual slips of the graphics-education literature on
barycentric interpolation (sub-triangle areas paired with the wrong corner; weights that do
not sum to one; screen position used as uv)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, model
from benchmarks.mistakes._tex import fr

KIND = "texcoord"

P = tuple[Fraction, Fraction]


def _read(p: Mapping[str, Any]) -> tuple[list[P], list[P], P]:
    tri = [(fr(a), fr(b)) for a, b in p["triangle"]]
    uv = [(fr(a), fr(b)) for a, b in p["uv"]]
    x = (fr(p["point"][0]), fr(p["point"][1]))
    return tri, uv, x


def _area2(p: P, q: P, r: P) -> Fraction:
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


def _sub(p: Mapping[str, Any]) -> tuple[list[Fraction], Fraction, list[P]]:
    """The doubled sub-areas (opposite a, b, c), the doubled whole area, the uv."""
    (a, b, c), uv, x = _read(p)
    return [_area2(x, b, c), _area2(a, x, c), _area2(a, b, x)], _area2(a, b, c), uv


def _mix(w: Sequence[Fraction], uv: Sequence[P]) -> list[Fraction]:
    return [sum((wk * t[0] for wk, t in zip(w, uv, strict=True)), Fraction(0)),
            sum((wk * t[1] for wk, t in zip(w, uv, strict=True)), Fraction(0))]  # fmt: skip


def _lam(p: Mapping[str, Any]) -> tuple[list[Fraction], list[P]]:
    sub, whole, uv = _sub(p)
    return [s / whole for s in sub], uv


@model("weights-rotated-forward", "λ_a paired with uv_b, λ_b with uv_c, λ_c with uv_a "
       "(the sub-triangle next to a corner taken for the one opposite it)",
       "weights-wrong-vertices")  # fmt: skip
def _rot1(p: Mapping[str, Any]) -> list[Fraction]:
    lam, uv = _lam(p)
    return _mix(lam, [uv[1], uv[2], uv[0]])


@model("weights-rotated-back", "λ_a paired with uv_c, λ_b with uv_a, λ_c with uv_b",
       "weights-wrong-vertices")  # fmt: skip
def _rot2(p: Mapping[str, Any]) -> list[Fraction]:
    lam, uv = _lam(p)
    return _mix(lam, [uv[2], uv[0], uv[1]])


@model("weights-b-c-exchanged", "λ_b and λ_c exchanged (the two areas at x read in the "
       "wrong order), λ_a right", "weights-wrong-vertices")  # fmt: skip
def _swap_bc(p: Mapping[str, Any]) -> list[Fraction]:
    lam, uv = _lam(p)
    return _mix([lam[0], lam[2], lam[1]], uv)


@model("u-v-swapped", "u and v written in the wrong order", "uv-swapped")
def _uv_swapped(p: Mapping[str, Any]) -> list[Fraction]:
    lam, uv = _lam(p)
    u, v = _mix(lam, uv)
    return [v, u]


@model("areas-not-normalised", "the sub-triangle areas used as weights, not divided by the "
       "whole triangle's area", "unnormalised-weights")  # fmt: skip
def _unnorm(p: Mapping[str, Any]) -> list[Fraction]:
    sub, _, uv = _sub(p)
    return _mix([s / 2 for s in sub], uv)


@model("doubled-areas-as-weights", "the cross products (doubled areas) used as weights, "
       "neither halved nor divided by the whole", "unnormalised-weights")  # fmt: skip
def _doubled(p: Mapping[str, Any]) -> list[Fraction]:
    sub, _, uv = _sub(p)
    return _mix(sub, uv)


@model("screen-position-as-uv", "x's position within the triangle's bounding box taken "
       "as its uv", "cartesian-as-uv")  # fmt: skip
def _bbox(p: Mapping[str, Any]) -> list[Fraction]:
    tri, _, x = _read(p)
    xs, ys = [q[0] for q in tri], [q[1] for q in tri]
    return [(x[0] - min(xs)) / (max(xs) - min(xs)), (x[1] - min(ys)) / (max(ys) - min(ys))]


@model("corners-averaged", "the three corners' uv averaged (the centroid's uv), the point "
       "ignored", "uv-averaged")  # fmt: skip
def _avg(p: Mapping[str, Any]) -> list[Fraction]:
    _, uv, _ = _read(p)
    return [sum((t[0] for t in uv), Fraction(0)) / 3, sum((t[1] for t in uv), Fraction(0)) / 3]


@model("one-weight-left-out", "λ_c·uv_c left out of the sum (two of the three terms)",
       "weight-left-out")  # fmt: skip
def _drop_c(p: Mapping[str, Any]) -> list[Fraction]:
    lam, uv = _lam(p)
    return _mix(lam[:2], uv[:2])


@model("weights-divided-by-doubled-area", "the sub-areas with the ½, the whole triangle "
       "without it (each weight half as large)", "weights-halved")  # fmt: skip
def _halved(p: Mapping[str, Any]) -> list[Fraction]:
    sub, whole, uv = _sub(p)
    return _mix([s / 2 / whole for s in sub], uv)


MODELS: list[Model] = [_rot1, _rot2, _swap_bc, _uv_swapped, _unnorm, _doubled, _bbox, _avg,
                       _drop_c, _halved]  # fmt: skip


def key(p: Mapping[str, Any]) -> list[Fraction]:
    """The right answer, by this module's own arithmetic (held against the kind's key)."""
    lam, uv = _lam(p)
    return _mix(lam, uv)
