"""Mistakes in Phong shading at a pixel (kind ``phong-shading``): the vertex normals blended
with the pixel centre's barycentric weights, renormalised, then lit.

Sources: teaching experience with the slides' Phong-shading exercise and the errors the
graphics-education literature reports: the blended normal not renormalised, colours
interpolated instead of normals (Gouraud), the face normal (flat), the nearest corner's normal,
weights given to the wrong corners or not divided by the whole, the pixel corner taken for its
centre, the light direction not normalised, the exponent or the reflection's sign wrong.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, Values, model
from benchmarks.mistakes._tri import Light, areas, bary, blend, centre, corner, nearest, tri

KIND = "phong-shading"


def _lit(p: Mapping[str, Any], n: Any, **kw: Any) -> tuple[float, ...]:
    lt = Light(p)
    if p["term"] == "diffuse":
        return lt.diffuse(n, renorm=kw.get("renorm", True), l_raw=kw.get("l_raw", False))
    return lt.specular(n, renorm=kw.get("renorm", True), m=kw.get("m"), plus=kw.get("plus", False),
                       blinn=kw.get("blinn", False))  # fmt: skip


def _gouraud(p: Mapping[str, Any], w: Any = None) -> tuple[Any, ...]:
    lt = Light(p)
    w = bary(tri(p), centre(p)) if w is None else w
    return blend(w, [_lit(p, n) for n in lt.normals])


def _answer(p: Mapping[str, Any], ph: Any, g: Any = None) -> Values:
    if p.get("ask", "term") == "term":
        return tuple(ph)
    return (*ph, *(_gouraud(p) if g is None else g))


def _n(p: Mapping[str, Any], w: Any = None) -> tuple[Any, ...]:
    w = bary(tri(p), centre(p)) if w is None else w
    return blend(w, Light(p).normals)


@model("not-renormalised", "the blended normal used without N = n/|n|", "normal-not-renormalized")
def raw(p: Mapping[str, Any]) -> Values:
    return _answer(p, _lit(p, _n(p), renorm=False))


@model("colours-interpolated", "the corners lit and their colours interpolated (Gouraud)",
       "colors-interpolated")  # fmt: skip
def gouraud(p: Mapping[str, Any]) -> Values:
    g = _gouraud(p)
    return _answer(p, g, g)


@model("face-normal", "lit with the triangle's face normal (flat)", "face-normal")
def face(p: Mapping[str, Any]) -> Values:
    return _answer(p, _lit(p, p.get("face_normal", [0, 0, 1])))


@model("nearest-corner-normal", "the nearest corner's normal", "nearest-vertex-normal")
def near(p: Mapping[str, Any]) -> Values:
    k = nearest(tri(p), centre(p))
    return None if k is None else _answer(p, _lit(p, Light(p).normals[k]))


def _perm(p: Mapping[str, Any], order: tuple[int, int, int]) -> Values:
    lam = bary(tri(p), centre(p))
    w = [lam[order[k]] for k in range(3)]
    return _answer(p, _lit(p, _n(p, w)), _gouraud(p, w))


@model("weights-rotated", "each corner given the weight of the next one", "weights-wrong-vertices")
def rot1(p: Mapping[str, Any]) -> Values:
    return _perm(p, (1, 2, 0))


@model("weights-rotated-back", "each corner given the weight of the previous one",
       "weights-wrong-vertices")  # fmt: skip
def rot2(p: Mapping[str, Any]) -> Values:
    return _perm(p, (2, 0, 1))


@model("weights-a-b-swapped", "the weights of corners a and b swapped", "weights-wrong-vertices")
def swap_ab(p: Mapping[str, Any]) -> Values:
    return _perm(p, (1, 0, 2))


@model("areas-not-divided", "the partial areas as weights, not divided by the whole (the "
       "normal renormalised after)", "weights-not-normalized")  # fmt: skip
def raw_areas(p: Mapping[str, Any]) -> Values:
    w = areas(tri(p), centre(p))
    return _answer(p, _lit(p, _n(p, w)), _gouraud(p, w))


@model("corner-for-centre", "the pixel corner (i, j) taken for its centre", "pixel-corner")
def corner_(p: Mapping[str, Any]) -> Values:
    w = bary(tri(p), corner(p))
    return _answer(p, _lit(p, _n(p, w)), _gouraud(p, w))


@model("average-normal", "the three normals averaged (the centroid's normal)",
       "average-of-normals")  # fmt: skip
def avg(p: Mapping[str, Any]) -> Values:
    w = [Fraction(1, 3)] * 3
    return _answer(p, _lit(p, _n(p, w)), _gouraud(p, w))


@model("light-not-normalised", "the light direction l used without normalising it",
       "light-not-normalized")  # fmt: skip
def l_raw(p: Mapping[str, Any]) -> Values:
    if p["term"] != "diffuse":
        return None
    lt = Light(p)
    g = blend(bary(tri(p), centre(p)), [_lit(p, n, l_raw=True) for n in lt.normals])
    return _answer(p, _lit(p, _n(p), l_raw=True), g)


@model("no-exponent", "the cosine not raised to m", "no-exponent")
def no_exp(p: Mapping[str, Any]) -> Values:
    if p["term"] != "specular":
        return None
    return _answer(p, _lit(p, _n(p), m=1))


@model("R-plus", "R = 2(N·L)N + L", "reflect-plus")
def r_plus(p: Mapping[str, Any]) -> Values:
    if p["term"] != "specular":
        return None
    g = blend(bary(tri(p), centre(p)), [_lit(p, n, plus=True) for n in Light(p).normals])
    return _answer(p, _lit(p, _n(p), plus=True), g)


@model("blinn-for-phong", "Blinn-Phong's (N·H)^m for the highlight", "blinn-for-phong")
def blinn(p: Mapping[str, Any]) -> Values:
    if p["term"] != "specular":
        return None
    g = blend(bary(tri(p), centre(p)), [_lit(p, n, blinn=True) for n in Light(p).normals])
    return _answer(p, _lit(p, _n(p), blinn=True), g)


@model("phong-gouraud-swapped", "the two colours written in the other order",
       "phong-gouraud-swapped")  # fmt: skip
def swapped(p: Mapping[str, Any]) -> Values:
    if p.get("ask", "term") != "compare":
        return None
    return (*_gouraud(p), *_lit(p, _n(p)))


@model("gouraud-as-phong", "Gouraud taken to interpolate normals too: both colours Phong's",
       "gouraud-interpolates-normals")  # fmt: skip
def same(p: Mapping[str, Any]) -> Values:
    if p.get("ask", "term") != "compare":
        return None
    ph = _lit(p, _n(p))
    return (*ph, *ph)


MODELS: list[Model] = [
    raw, gouraud, face, near, rot1, rot2, swap_ab, raw_areas, corner_, avg, l_raw, no_exp, r_plus,
    blinn, swapped, same,
]  # fmt: skip
