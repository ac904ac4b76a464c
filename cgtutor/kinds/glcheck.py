"""Show what a real OpenGL driver does with an exercise, beside the answer key (``cgtutor gl``).

For an instructor in class: the triangle of a ``shading-count`` exercise rasterized by the
driver, the texture coordinates a ``texcoord`` exercise asks for as the driver interpolates
them, the texels a ``wrap`` exercise reaches under every wrap mode, the mip-map levels that
``glGenerateMipmap`` builds for a ``mipmap`` exercise (float and 8-bit), the level of detail and
the levels the driver reads for a ``lod`` exercise. Each kind with a GPU picture
declares it as :meth:`Kind.gl_compare <cgtutor.kinds.base.Kind.gl_compare>`; this module holds
what they share. Everything runs through :mod:`cgtutor.gl.render` (Mesa llvmpipe,
headless); where OpenGL leaves a choice to the implementation (the mip-map filter,
clipping at the viewport border), the notes say so.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.errors import CgtutorError
from cgtutor.kinds import KIND_MODULES, get_kind
from cgtutor.kinds.base import Figure, Kind

if TYPE_CHECKING:
    import numpy as np

#: Mesa llvmpipe snaps vertices to this sub-pixel grid (docs/conventions.md §3).
SUBPIXEL = 256

#: Mesa llvmpipe computes λ with an approximate log2: measured within 0.043 of log2 ρ on the
#: generated ``lod`` exercises and the edge cases of tests/test_gl.py.
MESA_LOD_TOLERANCE = 0.05


@dataclass
class GLComparison:
    """Rows of (what, answer key, OpenGL, agree), figures and notes; ``models`` maps a row's
    index to what a stated model of the driver gives there (:mod:`cgtutor.math.gpu`: "what
    your GPU shows"), shown between the key and the driver."""

    renderer: str
    rows: list[tuple[str, str, str, bool]] = field(default_factory=list)
    models: dict[int, str] = field(default_factory=dict)
    figures: list[Figure] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def agree(self) -> bool:
        return all(r[3] for r in self.rows)


def frac(v: Any) -> Fraction:
    from cgtutor.kinds.fields import exact

    return exact(v)


def mask_rows(mask: np.ndarray) -> list[list[bool]]:
    return [[bool(v) for v in row] for row in mask[::-1]]  # top row first


def texel_text(i: int) -> str:
    return "border" if i < 0 else str(i)


def has_gl_picture(kind: Kind) -> bool:
    """True when the kind declares a GPU picture (overrides :meth:`Kind.gl_compare`)."""
    return type(kind).gl_compare is not Kind.gl_compare


def supported_kinds() -> list[str]:
    """The kinds ``cgtutor gl`` can show (imports every kind)."""
    return [name for name in KIND_MODULES if has_gl_picture(get_kind(name))]


def compare(kind: str, params: Mapping[str, Any], lang: str = "de") -> GLComparison:
    """Render the exercise with the local OpenGL driver and compare with the answer key."""
    k = get_kind(kind)
    if not has_gl_picture(k):
        raise CgtutorError(
            f"'cgtutor gl' shows kinds {', '.join(supported_kinds())}; {kind!r} has no GPU picture"
        ).with_german(
            f"„cgtutor gl“ zeigt die Aufgabenarten {', '.join(supported_kinds())}; „{kind}“ hat "
            "kein GPU-Bild"
        )
    from cgtutor.gl.render import GLUnavailableError, gl_available, gl_renderer

    ok, why = gl_available()
    if not ok:
        raise GLUnavailableError(why)
    out = GLComparison(renderer=gl_renderer())
    k.gl_compare(params, lang, out)
    return out
