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
    "diffuse": "cgtutor.kinds.diffuse",
    "specular": "cgtutor.kinds.specular",
    "phong": "cgtutor.kinds.phong",
    "shading-count": "cgtutor.kinds.shading_count",
    "mesh-count": "cgtutor.kinds.mesh_count",
    "texture-mapping": "cgtutor.kinds.texture_mapping",
    "texcoord": "cgtutor.kinds.texcoord",
    "wrap": "cgtutor.kinds.wrap",
    "mipmap": "cgtutor.kinds.mipmap",
    "lod": "cgtutor.kinds.lod",
    "gouraud": "cgtutor.kinds.gouraud",
    "phong-shading": "cgtutor.kinds.phong_shading",
    "bilinear": "cgtutor.kinds.bilinear",
    "trilinear": "cgtutor.kinds.trilinear",
    "lightmap": "cgtutor.kinds.lightmap",
    "bump": "cgtutor.kinds.bump",
    "envmap": "cgtutor.kinds.envmap",
    "atlas": "cgtutor.kinds.atlas",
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
        ) from None
    kind: Kind = importlib.import_module(path).KIND
    return kind


def all_kinds() -> list[Kind]:
    return [get_kind(n) for n in KIND_MODULES]
