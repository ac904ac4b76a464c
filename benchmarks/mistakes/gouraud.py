"""Mistakes in the Gouraud colour at a pixel (kind ``gouraud``): the vertex colours blended
with the pixel centre's barycentric weights (the slides: along the edges, then along the
scan line), and, in the highlight variants, what Gouraud misses against Phong shading.

Sources: teaching experience with the slides' interpolation exercise and the errors the
graphics-education literature reports on barycentric interpolation: the pixel corner taken for
its centre, weights given to the wrong corners, partial areas not divided by the whole, the
interpolation parameter reversed along the scan line or an edge, the nearest corner's or the
average colour; for the highlight: normals interpolated instead of colours (Phong shading),
the vertices lit without their highlight, the difference taken the wrong way round.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from benchmarks.mistakes import Model, Values, model
from benchmarks.mistakes._tri import (
    Light,
    areas,
    bary,
    blend,
    centre,
    corner,
    nearest,
    scanline,
    tri,
)

KIND = "gouraud"


def _colours(p: Mapping[str, Any], **kw: Any) -> list[tuple[Any, ...]]:
    if "normals" in p:
        lt = Light(p)
        return [lt.colour(n, **kw) for n in lt.normals]
    return [tuple(Fraction_(c) for c in v) for v in p["colors"]]


def Fraction_(x: Any) -> Any:
    from fractions import Fraction

    return Fraction(str(x))


def _phong(p: Mapping[str, Any], *, renorm: bool = True, at: Any = None) -> tuple[Any, ...]:
    lt = Light(p)
    n = blend(bary(tri(p), centre(p) if at is None else at), lt.normals)
    return lt.colour(n, renorm=renorm)


def _answer(p: Mapping[str, Any], g: tuple[Any, ...], ph: tuple[Any, ...] | None = None) -> Values:
    """The asked answer from a Gouraud colour g and a Phong colour ph (the right one if None)."""
    ask = p.get("ask", "color")
    if ask == "color":
        return g
    ph = _phong(p) if ph is None else ph
    d = tuple(float(a) - float(b) for a, b in zip(ph, g, strict=True))
    return d if ask == "difference" else (*g, *d)


def _g(p: Mapping[str, Any], w: Any = None, cols: Any = None) -> tuple[Any, ...]:
    w = bary(tri(p), centre(p)) if w is None else w
    return blend(w, _colours(p) if cols is None else cols)


def _perm(p: Mapping[str, Any], order: tuple[int, int, int]) -> Values:
    lam = bary(tri(p), centre(p))
    return _answer(p, blend([lam[order[k]] for k in range(3)], _colours(p)))


@model("corner-for-centre", "the pixel corner (i, j) taken for its centre (i + ½, j + ½)",
       "pixel-corner")  # fmt: skip
def corner_(p: Mapping[str, Any]) -> Values:
    g = _g(p, bary(tri(p), corner(p)))
    return _answer(p, g, _phong(p, at=corner(p)) if "normals" in p else None)


@model("weights-rotated", "each corner given the weight of the next one (the partial area "
       "beside it, not opposite)", "weights-wrong-vertices")  # fmt: skip
def rot1(p: Mapping[str, Any]) -> Values:
    return _perm(p, (1, 2, 0))


@model("weights-rotated-back", "each corner given the weight of the previous one",
       "weights-wrong-vertices")  # fmt: skip
def rot2(p: Mapping[str, Any]) -> Values:
    return _perm(p, (2, 0, 1))


@model("weights-a-b-swapped", "the weights of corners a and b swapped", "weights-wrong-vertices")
def swap_ab(p: Mapping[str, Any]) -> Values:
    return _perm(p, (1, 0, 2))


@model("weights-b-c-swapped", "the weights of corners b and c swapped", "weights-wrong-vertices")
def swap_bc(p: Mapping[str, Any]) -> Values:
    return _perm(p, (0, 2, 1))


@model("areas-not-divided", "the partial areas used as weights, not divided by the whole",
       "weights-not-normalized")  # fmt: skip
def raw_areas(p: Mapping[str, Any]) -> Values:
    return _answer(p, _g(p, areas(tri(p), centre(p))))


@model("nearest-corner", "the colour of the nearest corner", "nearest-vertex")
def near(p: Mapping[str, Any]) -> Values:
    k = nearest(tri(p), centre(p))
    return None if k is None else _answer(p, _colours(p)[k])


@model("average", "the average of the three corner colours", "average-of-vertices")
def avg(p: Mapping[str, Any]) -> Values:
    from fractions import Fraction

    return _answer(p, _g(p, [Fraction(1, 3)] * 3))


@model("span-reversed", "along the scan line the weights t and 1 − t swapped",
       "scanline-weights-swapped")  # fmt: skip
def span_rev(p: Mapping[str, Any]) -> Values:
    if "normals" in p:
        return None
    v = scanline(tri(p), centre(p), _colours(p), swap_span=True)
    return None if v is None else _answer(p, v)


@model("edges-reversed", "along the edges the weights s and 1 − s swapped",
       "edge-weights-swapped")  # fmt: skip
def edge_rev(p: Mapping[str, Any]) -> Values:
    if "normals" in p:
        return None
    v = scanline(tri(p), centre(p), _colours(p), swap_edges=True)
    return None if v is None else _answer(p, v)


@model("normals-interpolated", "the normals interpolated and lit at the pixel (Phong shading) "
       "where Gouraud is asked", "gouraud-sees-highlight")  # fmt: skip
def sees(p: Mapping[str, Any]) -> Values:
    if "normals" not in p:
        return None
    ph = _phong(p)
    return _answer(p, ph, ph)


@model("vertices-without-highlight", "the corners lit with the diffuse term only",
       "vertex-specular-missing")  # fmt: skip
def no_spec(p: Mapping[str, Any]) -> Values:
    if "normals" not in p:
        return None
    lt = Light(p)
    return _answer(p, _g(p, cols=[lt.diffuse(n) for n in lt.normals]))


@model("difference-reversed", "Gouraud − Phong instead of Phong − Gouraud", "difference-reversed")
def diff_rev(p: Mapping[str, Any]) -> Values:
    if "normals" not in p or p.get("ask", "color") == "color":
        return None
    g = _g(p)
    ph = _phong(p)
    return _answer(p, g, tuple(2 * float(a) - float(b) for a, b in zip(g, ph, strict=True)))


@model("phong-not-renormalised", "for the difference, the interpolated normal not renormalised",
       "normal-not-renormalized")  # fmt: skip
def raw_n(p: Mapping[str, Any]) -> Values:
    if "normals" not in p or p.get("ask", "color") == "color":
        return None
    return _answer(p, _g(p), _phong(p, renorm=False))


MODELS: list[Model] = [
    corner_, rot1, rot2, swap_ab, swap_bc, raw_areas, near, avg, span_rev, edge_rev, sees, no_spec,
    diff_rev, raw_n,
]  # fmt: skip
