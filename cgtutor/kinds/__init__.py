"""The registry of exercise kinds: name -> module exposing ``KIND``.

Modules are imported on first use, so listing kinds or checking one answer does not import
every kind (and none of them imports sympy until a worked solution is asked for).
"""

from __future__ import annotations

import importlib

from cgtutor.errors import CgtutorError
from cgtutor.kinds.base import Kind

#: Kind name -> module path. The order is the order of the lecture.
KIND_MODULES: dict[str, str] = {
    "diffuse": "cgtutor.kinds.lighting.diffuse",
    "specular": "cgtutor.kinds.lighting.specular",
    "phong": "cgtutor.kinds.lighting.phong",
    "shading-count": "cgtutor.kinds.shading.shading_count",
    "mesh-count": "cgtutor.kinds.shading.mesh_count",
    "texture-mapping": "cgtutor.kinds.texturing.texture_mapping",
    "texcoord": "cgtutor.kinds.texturing.texcoord",
    "wrap": "cgtutor.kinds.texturing.wrap",
    "mipmap": "cgtutor.kinds.texturing.mipmap",
    "lod": "cgtutor.kinds.texturing.lod",
    "gouraud": "cgtutor.kinds.shading.gouraud",
    "phong-shading": "cgtutor.kinds.shading.phong_shading",
    "bilinear": "cgtutor.kinds.texturing.bilinear",
    "trilinear": "cgtutor.kinds.texturing.trilinear",
    "lightmap": "cgtutor.kinds.maps.lightmap",
    "bump": "cgtutor.kinds.maps.bump",
    "envmap": "cgtutor.kinds.maps.envmap",
    "atlas": "cgtutor.kinds.maps.atlas",
}


class UnknownKindError(CgtutorError):
    pass


def kind_names() -> list[str]:
    return list(KIND_MODULES)


def get_kind(name: str) -> Kind:
    """The kind called ``name`` (raises UnknownKindError listing the known ones)."""
    try:
        path = KIND_MODULES[name]
    except KeyError:
        raise UnknownKindError(
            f"unknown exercise kind {name!r}; known kinds: {', '.join(KIND_MODULES)}"
        ).with_german(
            f"Eine Aufgabenart „{name}“ gibt es nicht; bekannt sind: {', '.join(KIND_MODULES)}"
        ) from None
    kind: Kind = importlib.import_module(path).KIND
    return kind


def all_kinds() -> list[Kind]:
    return [get_kind(n) for n in KIND_MODULES]
