"""Ask the OpenGL driver for Gouraud and Phong shading of one triangle (docs/conventions.md §7).

The patterns of :mod:`cgtutor.gl.render` (headless Mesa llvmpipe through moderngl, window
coordinates with y up, images indexed ``[j, i]`` with row 0 at the bottom, float32 everywhere,
no culling, depth test or blending), extended by two drawings:

- :func:`render_gouraud`: the vertex colours as a ``smooth`` varying, i.e. the driver's own
  Gouraud interpolation (OpenGL 4.6 §14.6.1, equation 14.9; with w = 1 it is linear in the
  window, the barycentric weights of the pixel centre);
- :func:`render_phong`: the vertex normals as a ``noperspective`` varying and a fragment
  shader that normalises them (or, to show the mistake, does not) and evaluates N·L, or the
  Phong highlight max(R·E, 0)^m with R = reflect(−L, N) and no highlight for N·L ≤ 0
  (OpenGL 2.1 §2.14.1), with a directional light l and observer direction e.

Both write to an RGBA32F target (values are not clamped) or, with ``dtype="f1"``, to RGBA8
(clamped to [0, 1] and rounded to 1/255). moderngl is imported lazily through
:func:`cgtutor.gl.render.gl_context`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from cgtutor.errors import DomainError
from cgtutor.gl import core as _gl
from cgtutor.records import Record

__all__ = [
    "GL_FLOAT_TOLERANCE",
    "PlacedTriangle",
    "place_triangle",
    "render_gouraud",
    "render_phong",
]

#: Relative agreement expected between an exact key and the driver's float32 interpolation of
#: a colour (a few float32 ulps of the plane's magnitudes; measured: at most 1.3e-7 on 120
#: generated ``gouraud`` exercises, tests/test_gl_shading.py).
GL_FLOAT_TOLERANCE = 1e-5
#: Empty pixels kept around a placed triangle.
MARGIN = 1

_VS = """
#version 330
in vec2 in_pos;              // normalized device coordinates, computed in float64 on the CPU
in vec3 in_attr;
smooth out vec3 v_col;
noperspective out vec3 v_n;
void main() {
    gl_Position = vec4(in_pos, 0.0, 1.0);
    v_col = in_attr;
    v_n = in_attr;
}
"""

_GOURAUD_FS = """
#version 330
smooth in vec3 v_col;
noperspective in vec3 v_n;
out vec4 colour;
void main() { colour = vec4(v_col, 1.0); }
"""

_PHONG_FS = """
#version 330
smooth in vec3 v_col;
noperspective in vec3 v_n;
uniform vec3 light;          // direction to the light (the same at every fragment)
uniform vec3 eye;            // direction to the observer
uniform int term;            // 0: max(N.L, 0); 1: the Phong highlight factor
uniform float shininess;
uniform int renormalize;     // 1: N = normalize(n) (Phong shading); 0: n as interpolated
out vec4 colour;
void main() {
    vec3 N = renormalize == 1 ? normalize(v_n) : v_n;
    vec3 L = normalize(light);
    vec3 E = normalize(eye);
    float f = 0.0;
    if (term == 0) {
        f = max(dot(N, L), 0.0);
    } else if (dot(N, L) > 0.0) {
        float c = dot(reflect(-L, N), E);   // R = 2(N.L)N - L
        f = c > 0.0 ? pow(c, shininess) : 0.0;
    }
    colour = vec4(f, 0.0, 0.0, 1.0);
}
"""


class PlacedTriangle(Record):
    """A triangle moved by whole pixels into a viewport with a margin (interpolation in the
    window is affine, so the moved pixel gets the same value)."""

    triangle: tuple[tuple[float, float], ...]
    pixel: tuple[int, int]
    width: int
    height: int


def place_triangle(tri: Sequence[Sequence[Fraction]], pixel: Sequence[int]) -> PlacedTriangle:
    """Move ``tri`` (exact corners) and ``pixel`` by the same whole number of pixels so that the
    triangle lies inside a small viewport, :data:`MARGIN` pixels from its border.

    >>> p = place_triangle([(Fraction(-2), Fraction(0)), (Fraction(3), Fraction(0)),
    ...                     (Fraction(0), Fraction(4))], (0, 1))
    >>> p.pixel, p.width, p.height
    ((3, 2), 7, 6)
    """
    dx = MARGIN - math.floor(min(p[0] for p in tri))
    dy = MARGIN - math.floor(min(p[1] for p in tri))
    moved = tuple((float(p[0] + dx), float(p[1] + dy)) for p in tri)
    width = math.ceil(max(p[0] for p in tri) + dx) + MARGIN
    height = math.ceil(max(p[1] for p in tri) + dy) + MARGIN
    return PlacedTriangle(
        triangle=moved,
        pixel=(int(pixel[0]) + dx, int(pixel[1]) + dy),
        width=width,
        height=height,
    )


def _attributes(values: npt.ArrayLike, what: str) -> npt.NDArray[np.float64]:
    arr = np.asarray(values, dtype=np.float64)
    if arr.shape != (3, 3) or not np.all(np.isfinite(arr)):
        raise DomainError(f"The {what} must be three finite triples, one per corner.")
    return arr


def _draw(
    triangle: npt.ArrayLike,
    attrs: npt.NDArray[np.float64],
    width: int,
    height: int,
    fragment_shader: str,
    dtype: Literal["f1", "f4"],
    uniforms: dict[str, Any] | None = None,
) -> npt.NDArray[Any]:
    width, height = _gl.check_size(width, height)
    tri = _gl.as_triangles(triangle, "corners")
    if tri.shape[0] != 1:
        raise DomainError("Give one triangle of shape (3, 2).")
    ndc = tri[0] * (2.0 / np.array([width, height], dtype=np.float64)) - 1.0
    data = np.concatenate([ndc, attrs], axis=1).astype(np.float32)
    with _gl.scratch() as (ctx, objects):
        program = ctx.program(vertex_shader=_VS, fragment_shader=fragment_shader)
        objects.append(program)
        for name, value in (uniforms or {}).items():
            prog: Any = program
            prog[name].value = value
        vbo = ctx.buffer(np.ascontiguousarray(data).tobytes())
        objects.append(vbo)
        vao = ctx.vertex_array(program, [(vbo, "2f 3f", "in_pos", "in_attr")])
        objects.append(vao)
        fbo = _gl.render_target(ctx, objects, width, height, 4, dtype)
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        vao.render(ctx.TRIANGLES)
        raw = fbo.read(viewport=(0, 0, width, height), components=4, dtype=dtype, alignment=1)
    np_dtype = np.uint8 if dtype == "f1" else np.float32
    return np.frombuffer(raw, dtype=np_dtype).reshape(height, width, 4).copy()


def render_gouraud(
    triangle: npt.ArrayLike,
    colors: npt.ArrayLike,
    width: int,
    height: int,
    dtype: Literal["f1", "f4"] = "f4",
) -> npt.NDArray[Any]:
    """Draw one triangle with smooth vertex colours and read the image back.

    Parameters
    ----------
    triangle : array_like, shape (3, 2)
        Corners in window coordinates (pixels, y up); multiples of 1/256 reach the
        rasterizer exactly.
    colors : array_like, shape (3, 3)
        RGB at the corners (rounded to float32).
    width, height : int
        The viewport, 1 to :data:`cgtutor.gl.render.MAX_VIEWPORT` pixels.
    dtype : {"f4", "f1"}
        RGBA32F (float32 values, not clamped) or RGBA8 (uint8, clamped, rounded).

    Returns
    -------
    numpy.ndarray
        ``(height, width, 4)``, indexed ``[j, i]``; channel 3 is 1 (or 255) where covered.

    Example
    -------
    >>> img = render_gouraud([(0, 0), (4, 0), (0, 4)], [(1, 0, 0), (0, 1, 0), (0, 0, 1)],
    ...                      4, 4)  # doctest: +SKIP
    >>> img[0, 0, :3].tolist()  # centre (0.5, 0.5): λ = (3/4, 1/8, 1/8)  # doctest: +SKIP
    [0.75, 0.125, 0.125]
    """
    return _draw(triangle, _attributes(colors, "colours"), width, height, _GOURAUD_FS, dtype)


def render_phong(
    triangle: npt.ArrayLike,
    normals: npt.ArrayLike,
    width: int,
    height: int,
    *,
    light: Sequence[float],
    eye: Sequence[float] = (0.0, 0.0, 1.0),
    term: Literal["diffuse", "specular"] = "diffuse",
    shininess: float = 0.0,
    normalize: bool = True,
    dtype: Literal["f1", "f4"] = "f4",
) -> npt.NDArray[Any]:
    """Phong shading in a fragment shader: the factor max(N·L, 0) (``term="diffuse"``) or
    max(R·E, 0)^m, 0 for N·L ≤ 0 (``"specular"``), at every covered pixel.

    The vertex normals are interpolated (``noperspective``) and, with ``normalize``, normalised
    in the fragment shader; ``normalize=False`` shows what the forgotten normalisation gives.

    Returns
    -------
    numpy.ndarray
        ``(height, width)`` float32 factors (uint8 for ``dtype="f1"``), 0 where not covered.

    Example
    -------
    >>> f = render_phong([(0, 0), (4, 0), (0, 4)], [(0, 0, 1)] * 3, 4, 4,
    ...                  light=(0, 3, 4))  # doctest: +SKIP
    >>> float(f[1, 1])  # doctest: +SKIP
    0.800000011920929
    """
    if term not in ("diffuse", "specular"):
        raise DomainError(f"The term must be 'diffuse' or 'specular', not {term!r}.")
    for name, v in (("light", light), ("eye", eye)):
        arr = np.asarray(v, dtype=np.float64)
        if arr.shape != (3,) or not np.all(np.isfinite(arr)) or not np.any(arr):
            raise DomainError(f"The {name} direction must be three finite numbers, not all 0.")
    if not math.isfinite(float(shininess)) or float(shininess) < 0:
        raise DomainError("The shininess must be a finite number ≥ 0.")
    uniforms = {
        "light": tuple(float(c) for c in light),
        "eye": tuple(float(c) for c in eye),
        "term": 0 if term == "diffuse" else 1,
        "shininess": float(shininess),
        "renormalize": 1 if normalize else 0,
    }
    img = _draw(
        triangle, _attributes(normals, "normals"), width, height, _PHONG_FS, dtype, uniforms
    )
    return img[..., 0]
