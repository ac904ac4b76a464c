"""Mistakes in counting the lighting evaluations of a whole mesh (kind ``mesh-count``): flat
once per triangle, Gouraud once per (shared) vertex or three times per triangle, Phong once per
fragment.

Sources: teaching experience with the slides' sphere counts (256, 1024, 16384 triangles) and the
errors the graphics-education literature reports on indexed meshes: shared vertices counted per
triangle or the other way, a UV sphere's vertices and triangles miscounted (poles, quads), the
rates of the shading methods confused.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from benchmarks.mistakes import Model, Values, model

KIND = "mesh-count"


def _tv(p: Mapping[str, Any]) -> tuple[int, int, int, int, bool, int]:
    """T, V, slices, rings, shared, fragments per triangle of a generated UV sphere."""
    s, r = int(p["sphere"]["slices"]), int(p["sphere"]["rings"])
    return (
        2 * s * (r - 1),
        s * (r - 1) + 2,
        s,
        r,
        bool(p.get("shared", True)),
        int(p["fragments_per_triangle"]),
    )


def _key(T: int, V: int, shared: bool, f: int) -> tuple[int, int, int]:
    return (T, V if shared else 3 * T, f * T)


def _sphere(p: Mapping[str, Any]) -> bool:
    return "sphere" in p and "fragments_per_triangle" in p


@model("gouraud-once-per-triangle", "Gouraud counted once per triangle", "gouraud-once")
def g_once(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    return (T, T, f * T)


@model("phong-per-vertex", "Phong counted once per vertex, like Gouraud", "phong-per-vertex")
def p_vertex(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    k = _key(T, V, sh, f)
    return (k[0], k[1], k[1])


@model("phong-per-triangle", "Phong counted once per triangle", "phong-once")
def p_tri(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    k = _key(T, V, sh, f)
    return (k[0], k[1], T)


@model("gouraud-3-per-triangle-shared", "shared vertices counted three times per triangle",
       "gouraud-three-per-triangle")  # fmt: skip
def g_three(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    return (T, 3 * T, f * T) if sh else None


@model("gouraud-shared-assumed", "an unshared mesh counted as if its vertices were shared",
       "gouraud-shared-assumed")  # fmt: skip
def g_shared(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    return None if sh else (T, V, f * T)


@model("vertices-s-times-r", "the sphere's vertices counted as s·r", "vertices-formula")
def v_sr(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    return (T, s * r, f * T) if sh else None


@model("vertices-poles-forgotten", "the sphere's vertices counted as s·(r − 1), the poles left "
       "out", "vertices-poles-forgotten")  # fmt: skip
def v_poles(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    return (T, s * (r - 1), f * T) if sh else None


@model("vertices-poles-per-slice", "each pole counted once per slice: s·(r + 1) vertices",
       "vertices-poles-per-slice")  # fmt: skip
def v_rings(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    return (T, s * (r + 1), f * T) if sh else None


@model("triangles-caps-as-quads", "every band counted as quads: 2·s·r triangles",
       "triangles-caps-as-quads")  # fmt: skip
def t_quads(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    T2 = 2 * s * r
    return _key(T2, V, sh, f)


@model("triangles-as-quads", "every quad counted as one triangle: 2s + s(r − 2) = s·r",
       "triangles-as-quads")  # fmt: skip
def t_half(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    T2 = s * r
    return _key(T2, V, sh, f)


@model("fragments-per-triangle-as-total", "the fragments per triangle taken for the mesh's",
       "fragments-per-triangle")  # fmt: skip
def frags(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    k = _key(T, V, sh, f)
    return (k[0], k[1], f)


@model("phong-fragments-per-vertex", "fragments counted per vertex: f · V",
       "phong-fragments-per-vertex")  # fmt: skip
def frag_vertex(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    k = _key(T, V, sh, f)
    return (k[0], k[1], f * V)


@model("flat-per-vertex", "flat counted three times per triangle", "flat-per-vertex")
def flat3(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    k = _key(T, V, sh, f)
    return (3 * T, k[1], k[2])


@model("flat-gouraud-swapped", "the flat and Gouraud counts swapped", "swapped-gouraud-flat")
def swapped(p: Mapping[str, Any]) -> Values:
    if not _sphere(p):
        return None
    T, V, s, r, sh, f = _tv(p)
    k = _key(T, V, sh, f)
    return (k[1], k[0], k[2])


MODELS: list[Model] = [
    g_once, p_vertex, p_tri, g_three, g_shared, v_sr, v_poles, v_rings, t_quads, t_half, frags,
    frag_vertex, flat3, swapped,
]  # fmt: skip
