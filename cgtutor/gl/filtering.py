"""Ask the driver for filtered values: GL_LINEAR within a level and GL_LINEAR_MIPMAP_LINEAR
across the levels of a mip-map whose levels are given (docs/conventions.md §7; OpenGL 4.6
§8.14.2, §8.14.3).

It extends :func:`cgtutor.gl.render.sample_texture` with what that one does not do: a texture
with several explicit levels, a level of detail per sample (``textureLod(tex, st, λ)``, so no
derivatives are involved), any min filter, and 8-bit (R8, unsigned normalized) textures. The
same conventions hold: textures are indexed ``[t texel, s texel]`` with row 0 at t = 0, and
every coordinate is rounded to float32 before upload. moderngl is imported lazily (through
:mod:`cgtutor.gl.render`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
import numpy.typing as npt

from cgtutor.errors import DomainError
from cgtutor.gl.core import (
    FULLSCREEN_VS,
    GL_FILTERS,
    GL_LINEAR,
    GL_LINEAR_MIPMAP_LINEAR,
    GL_LINEAR_MIPMAP_NEAREST,
    GL_NEAREST,
    GL_WRAP_MODES,
    MAX_VIEWPORT,
    SAMPLE_ROW_WIDTH,
    full_screen_quad,
    gl_enum,
    render_target,
    scratch,
    set_uniform,
    set_wrap_and_border,
)

__all__ = ["MIN_FILTERS", "sample_mipmapped"]

#: Min filters by their GL names (the magnification filter is always GL_LINEAR here).
MIN_FILTERS = {
    **GL_FILTERS,
    "GL_NEAREST_MIPMAP_NEAREST": 0x2700,
    "GL_LINEAR_MIPMAP_NEAREST": GL_LINEAR_MIPMAP_NEAREST,
    "GL_NEAREST_MIPMAP_LINEAR": 0x2702,
    "GL_LINEAR_MIPMAP_LINEAR": GL_LINEAR_MIPMAP_LINEAR,
}

_LOD_SAMPLE_FS = """
#version 330
uniform sampler2D tex;       // unit 0: the texture under test
uniform sampler2D coords;    // unit 1: RGBA32F, (s, t, lambda, 0) per pixel, NEAREST
out vec4 colour;
void main() {
    vec3 stl = texelFetch(coords, ivec2(gl_FragCoord.xy), 0).xyz;
    colour = textureLod(tex, stl.xy, stl.z);
}
"""


def _levels(levels: Sequence[npt.ArrayLike], dtype: str) -> list[npt.NDArray[np.float64]]:
    out = [np.asarray(lv, dtype=np.float64) for lv in levels]
    if not out or any(lv.ndim != 2 or 0 in lv.shape for lv in out):
        raise DomainError("Each level must be a 2-D array (H, W) of texel values.")
    h, w = out[0].shape
    if max(h, w) > MAX_VIEWPORT:
        raise DomainError(f"The texture may be at most {MAX_VIEWPORT} texels on a side.")
    for d, lv in enumerate(out):
        if lv.shape != (max(1, h >> d), max(1, w >> d)):
            raise DomainError(f"Level {d} has shape {lv.shape}; halving gives "
                              f"{(max(1, h >> d), max(1, w >> d))}.")  # fmt: skip
        if not np.all(np.isfinite(lv)):
            raise DomainError("The texel values must be finite.")
        if dtype == "u1" and (np.any(lv != np.round(lv)) or lv.min() < 0 or lv.max() > 255):
            raise DomainError("An 8-bit texture holds integers from 0 to 255.")
    return out


def sample_mipmapped(
    levels: Sequence[npt.ArrayLike],
    s: npt.ArrayLike,
    t: npt.ArrayLike,
    lod: npt.ArrayLike,
    wrap: str = "GL_REPEAT",
    min_filter: str = "GL_LINEAR_MIPMAP_LINEAR",
    border: float = 0.0,
    dtype: Literal["f4", "u1"] = "f4",
    wrap_t: str | None = None,
) -> npt.NDArray[np.float32]:
    """Sample a one-channel texture whose levels are given at many (s, t, λ) with
    ``textureLod`` (the magnification filter is GL_LINEAR; λ ≤ 0 magnifies).

    Parameters
    ----------
    levels : sequence of array_like (H_d, W_d)
        Level 0 first, each the previous halved (max(1, ⌊·/2⌋)); a single level with
        ``min_filter="GL_LINEAR"`` is plain bilinear filtering.
    s, t, lod : array_like
        Broadcast together; rounded to float32.
    wrap : str
        The wrap mode of s, and of t unless ``wrap_t`` is given (a GL name, as for
        ``sample_texture``).
    min_filter : str
        ``GL_NEAREST``, ``GL_LINEAR`` or any of the four ``GL_*_MIPMAP_*``.
    border : float
        The border colour (in texel units: 0..255 for ``"u1"``).
    dtype : {"f4", "u1"}
        ``"f4"``: R32F levels (values exact in float32 as given); ``"u1"``: R8 unsigned
        normalized, integers 0..255, the result read back times 255.

    Returns
    -------
    numpy.ndarray, float32, shape broadcast(s, t, lod)

    Raises
    ------
    DomainError, GLUnavailableError
    """
    if dtype not in ("f4", "u1"):
        raise DomainError(f"The dtype must be 'f4' or 'u1', not {dtype!r}.")
    lv = _levels(levels, dtype)
    mode = gl_enum(wrap, GL_WRAP_MODES, "wrap mode")
    mode_t = mode if wrap_t is None else gl_enum(wrap_t, GL_WRAP_MODES, "wrap mode")
    fmin = gl_enum(min_filter, MIN_FILTERS, "min filter")
    if not math.isfinite(float(border)):
        raise DomainError("The border colour must be finite.")
    s_arr, t_arr, l_arr = np.broadcast_arrays(
        np.asarray(s, np.float64), np.asarray(t, np.float64), np.asarray(lod, np.float64)
    )
    if not all(np.all(np.isfinite(a)) for a in (s_arr, t_arr, l_arr)):
        raise DomainError("s, t and λ must be finite.")
    shape = s_arr.shape
    n = int(s_arr.size)
    if n == 0:
        return np.zeros(shape, np.float32)
    row = min(n, SAMPLE_ROW_WIDTH)
    rows = math.ceil(n / row)
    coords = np.zeros((rows * row, 4), dtype=np.float32)
    coords[:n, 0], coords[:n, 1], coords[:n, 2] = s_arr.ravel(), t_arr.ravel(), l_arr.ravel()
    scale = 255.0 if dtype == "u1" else 1.0
    h, w = lv[0].shape
    with scratch() as (ctx, objects):

        def data(a: npt.NDArray[np.float64]) -> bytes:
            if dtype == "u1":
                return np.ascontiguousarray(a.astype(np.uint8)).tobytes()
            return np.ascontiguousarray(a.astype(np.float32)).tobytes()

        gl_dtype = "f1" if dtype == "u1" else "f4"
        tex = ctx.texture((w, h), 1, data(lv[0]), dtype=gl_dtype, alignment=1)
        objects.append(tex)
        if len(lv) > 1:
            tex.build_mipmaps(base=0, max_level=len(lv) - 1)
            for d in range(1, len(lv)):
                tex.write(data(lv[d]), level=d, alignment=1)
        tex.filter = (fmin, GL_LINEAR)
        b = float(border) / scale
        set_wrap_and_border(tex, mode, mode_t, [b, b, b, b])
        coord_tex = ctx.texture((row, rows), 4, coords.tobytes(), dtype="f4")
        objects.append(coord_tex)
        coord_tex.filter = (GL_NEAREST, GL_NEAREST)
        program = ctx.program(vertex_shader=FULLSCREEN_VS, fragment_shader=_LOD_SAMPLE_FS)
        objects.append(program)
        set_uniform(program, "tex", 0)
        set_uniform(program, "coords", 1)
        vao = full_screen_quad(ctx, objects, program)
        fbo = render_target(ctx, objects, row, rows, 4, "f4")
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        tex.use(location=0)
        coord_tex.use(location=1)
        vao.render(ctx.TRIANGLES)
        raw = fbo.read(components=4, dtype="f4", alignment=1)
    result = np.frombuffer(raw, dtype=np.float32).reshape(-1, 4)[:n, 0] * np.float32(scale)
    return result.reshape(shape).astype(np.float32)
