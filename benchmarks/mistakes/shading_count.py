"""Mistakes in counting the lighting evaluations of one triangle: flat 1, Gouraud 3, Phong once
per covered pixel (kind ``shading-count``).

Sources: teaching experience with the slides' question "how often per triangle?" and the
rasterisation errors the graphics-education literature reports: the shading methods' rates
confused, the bounding box or the viewport counted, the area taken for the count, the pixel
corner (i, j) sampled instead of its centre, the top-left rule ignored or taken literally in
y-up coordinates.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from benchmarks.mistakes import Model, Values, model
from benchmarks.mistakes._tri import covered, cross, tri

KIND = "shading-count"


def _n(p: Mapping[str, Any], **kw: Any) -> int:
    w, h = p["viewport"]
    return covered(tri(p), w, h, **kw)


@model("gouraud-once", "Gouraud evaluated once per triangle, like flat", "gouraud-once")
def g_once(p: Mapping[str, Any]) -> Values:
    return (1, 1, _n(p))


@model("phong-at-vertices", "Phong shading evaluated at the three vertices", "phong-three")
def p_three(p: Mapping[str, Any]) -> Values:
    return (1, 3, 3)


@model("phong-once", "Phong shading taken for the Phong model evaluated once", "phong-once")
def p_once(p: Mapping[str, Any]) -> Values:
    return (1, 3, 1)


@model("flat-gouraud-swapped", "flat 3 and Gouraud 1", "swapped-gouraud-flat")
def swapped(p: Mapping[str, Any]) -> Values:
    return (3, 1, _n(p))


@model("flat-per-vertex", "flat shading evaluated at every vertex (3)", "flat-per-vertex")
def flat3(p: Mapping[str, Any]) -> Values:
    return (3, 3, _n(p))


@model("gouraud-per-pixel", "Gouraud counted per covered pixel (its interpolation taken for "
       "evaluations)", "gouraud-per-pixel")  # fmt: skip
def g_pixel(p: Mapping[str, Any]) -> Values:
    n = _n(p)
    return (1, n, n)


@model("bounding-box", "every pixel centre of the bounding box counted", "bbox-pixels")
def bbox(p: Mapping[str, Any]) -> Values:
    w, h = p["viewport"]
    t = tri(p)
    xs, ys = [q[0] for q in t], [q[1] for q in t]
    nx = sum(1 for i in range(w) if min(xs) <= i + Fraction(1, 2) <= max(xs))
    ny = sum(1 for j in range(h) if min(ys) <= j + Fraction(1, 2) <= max(ys))
    return (1, 3, nx * ny)


@model("viewport", "every pixel of the viewport counted", "viewport-pixels")
def viewport(p: Mapping[str, Any]) -> Values:
    w, h = p["viewport"]
    return (1, 3, w * h)


@model("area", "the triangle's area taken for the pixel count (rounded)", "area-as-pixels")
def area(p: Mapping[str, Any]) -> Values:
    a = abs(cross(*tri(p))) / 2
    return (1, 3, int(a + Fraction(1, 2)))


@model("corner-sampled", "the pixel corner (i, j) tested instead of the centre (i + ½, j + ½)",
       "corner-sampled")  # fmt: skip
def corner(p: Mapping[str, Any]) -> Values:
    return (1, 3, _n(p, offset=Fraction(0)))


@model("edges-all-counted", "every centre on an edge counted (top-left rule ignored)",
       "ties-counted-twice")  # fmt: skip
def ties_all(p: Mapping[str, Any]) -> Values:
    return (1, 3, _n(p, ties="all"))


@model("edges-none-counted", "no centre on an edge counted", "ties-excluded")
def ties_none(p: Mapping[str, Any]) -> Values:
    return (1, 3, _n(p, ties="none"))


@model("top-left-literal", "the top-left rule taken literally in y-up window coordinates: "
       "centres on top and left edges kept (the rule, stated for y down, keeps bottom and left)",
       "top-edge-kept")  # fmt: skip
def ties_down(p: Mapping[str, Any]) -> Values:
    return (1, 3, _n(p, ties="y-down"))


MODELS: list[Model] = [
    g_once, p_three, p_once, swapped, flat3, g_pixel, bbox, viewport, area, corner, ties_all,
    ties_none, ties_down,
]  # fmt: skip
