"""Ask a real OpenGL driver: rasterize, interpolate, sample and build mip-maps on the GPU path.

This module is the harness of the conformance suite (``tests/test_gl.py``): it hands the same
inputs that cgtutor's math modules take to an OpenGL 4.5 implementation and reads the answers
back, so that the answer keys can be held against what a real driver computes. The intended
driver is Mesa's software renderer llvmpipe, headless through EGL (no screen, no GPU); it is
installed by ``.ci/install-gl`` (Debian's ``libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri`` and
``pip install 'cgtutor[gl]'``, i.e. moderngl).

moderngl is imported lazily inside the functions: importing this module never needs it.
:func:`gl_available` tells whether a context can be had and, if not, why.

Conventions (docs/conventions.md §3 to §6):

- Window coordinates, y up; pixel ``(i, j)`` is the square ``[i, i+1) x [j, j+1)``; images are
  returned as arrays indexed ``[j, i]`` with row 0 at the bottom (glReadPixels order).
- Textures are arrays indexed ``[row, column]`` = ``[t texel, s texel]`` with row 0 at t = 0
  (glTexImage2D order).
- Everything the driver sees is float32: coordinates are rounded to float32 before upload.
- No multisampling, no face culling, no depth test, no blending except where stated.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Literal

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
    GLUnavailableError,
    as_triangles,
    check_size,
    full_screen_quad,
    gl_available,
    gl_context,
    gl_enum,
    gl_renderer,
    render_target,
    scratch,
    set_uniform,
    set_wrap_and_border,
)
from cgtutor.records import Record

__all__ = [
    "GLUnavailableError",
    "TexcoordImage",
    "gl_available",
    "gl_context",
    "gl_renderer",
    "generate_mipmaps",
    "LodImage",
    "render_count_overlaps",
    "render_coverage",
    "render_lod",
    "render_texcoords",
    "sample_texture",
]


class TexcoordImage(Record):
    """What :func:`render_texcoords` reads back.

    Attributes
    ----------
    uv : numpy.ndarray
        ``(height, width, 2)`` float32: the interpolated texture coordinate at each covered
        pixel centre; 0 where the pixel is not covered.
    mask : numpy.ndarray
        ``(height, width)`` bool: which pixels the triangle covers, indexed ``[j, i]``.
    """

    uv: npt.NDArray[np.float32]
    mask: npt.NDArray[np.bool_]


# ----------------------------------------------------------------------------------------------
# Rasterization

_TRIANGLE_VS = """
#version 330
in vec2 in_pos;              // normalized device coordinates, computed in float64 on the CPU
in vec2 in_uv;
noperspective out vec2 v_uv;
void main() {
    gl_Position = vec4(in_pos, 0.0, 1.0);
    v_uv = in_uv;
}
"""

_ONE_FS = """
#version 330
noperspective in vec2 v_uv;
out vec4 colour;
void main() { colour = vec4(1.0); }
"""

_UV_FS = """
#version 330
noperspective in vec2 v_uv;
out vec4 colour;
void main() { colour = vec4(v_uv, 1.0, 1.0); }
"""


def _points(points: Sequence[npt.ArrayLike], what: str) -> npt.NDArray[np.float64]:
    arrays = [np.asarray(p, dtype=np.float64) for p in points]
    if any(p.shape != (2,) for p in arrays):
        raise DomainError(f"Each of the {what} must be a pair of numbers (x, y).")
    return np.stack(arrays)


def _rasterize(
    triangles: npt.NDArray[np.float64],
    uvs: npt.NDArray[np.float64] | None,
    width: int,
    height: int,
    *,
    fragment_shader: str,
    components: int,
    dtype: Literal["f1", "f4"],
    additive: bool,
) -> npt.NDArray[Any]:
    """Draw ``triangles`` (n, 3, 2) into a ``width x height`` image and read it back [j, i].

    The viewport is exactly ``(0, 0, width, height)``, so the driver clips where an
    application with that viewport would. Window coordinates become normalized device
    coordinates ``x * 2 / width - 1`` in float64 and are rounded once to float32; the driver's
    viewport transform back then errs by a few float32 ulps of ``width`` (below 1e-3 pixel
    for sides up to :data:`MAX_VIEWPORT`), far less than half a 1/256 step, so a vertex on the
    sub-pixel grid snaps back to itself.
    """
    n = triangles.shape[0]
    if uvs is None:
        uvs = np.zeros((n, 3, 2))
    ndc = triangles * (2.0 / np.array([width, height], dtype=np.float64)) - 1.0
    data = np.concatenate([ndc.astype(np.float32), uvs.astype(np.float32)], axis=2).reshape(-1, 4)
    with scratch() as (ctx, objects):
        program = ctx.program(vertex_shader=_TRIANGLE_VS, fragment_shader=fragment_shader)
        objects.append(program)
        vbo = ctx.buffer(np.ascontiguousarray(data).tobytes())
        objects.append(vbo)
        attributes = ["in_pos"] + (["in_uv"] if "in_uv" in program else [])
        layout = "2f 2f" if len(attributes) == 2 else "2f 8x"
        vao = ctx.vertex_array(program, [(vbo, layout, *attributes)])
        objects.append(vao)
        fbo = render_target(ctx, objects, width, height, components, dtype)
        if additive:
            ctx.enable(ctx.BLEND)
            ctx.blend_func = ctx.ONE, ctx.ONE  # the blend equation stays FUNC_ADD
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        vao.render(ctx.TRIANGLES)
        raw = fbo.read(
            viewport=(0, 0, width, height), components=components, dtype=dtype, alignment=1
        )
        ctx.disable(ctx.BLEND)
    np_dtype = np.uint8 if dtype == "f1" else np.float32
    image = np.frombuffer(raw, dtype=np_dtype).reshape(height, width, components)
    return image.copy()


def render_coverage(vertices: npt.ArrayLike, width: int, height: int) -> npt.NDArray[np.bool_]:
    """Rasterize one triangle with the OpenGL driver and return which pixels it covers.

    Implements the measurement behind docs/conventions.md §3 (OpenGL 4.6 §14.6.1, "Basic Polygon
    Rasterization"): a pixel is covered when the driver produces a fragment for it.

    Parameters
    ----------
    vertices : array_like, shape (3, 2)
        The corners in window coordinates (pixels, y up, origin at the lower-left corner of the
        viewport), either winding. The driver snaps them to its sub-pixel grid (1/256 pixel
        in llvmpipe, :data:`cgtutor.gl.core.SUBPIXEL_BITS`); choose multiples of 1/256 for an
        exact comparison.
    width, height : int
        The viewport size in pixels, 1 to :data:`MAX_VIEWPORT`.

    Returns
    -------
    numpy.ndarray
        ``(height, width)`` bool, indexed ``[j, i]``, row 0 at the bottom. A zero-area
        triangle covers nothing; nothing is culled; no multisampling. A triangle that
        leaves the viewport is clipped by the driver first; the new vertices snap to the
        sub-pixel grid, so centres within about 1/512 pixel of an edge can differ from the
        unclipped rule (measured on llvmpipe; see the conformance suite).

    Raises
    ------
    DomainError
        For a wrong shape, non-finite coordinates or a bad viewport size.
    GLUnavailableError
        When no OpenGL context can be created.

    Example
    -------
    >>> int(render_coverage([(0, 0), (5, 0), (5, 5)], 8, 8).sum())  # doctest: +SKIP
    15
    """
    width, height = check_size(width, height)
    tri = as_triangles(vertices, "vertices")
    if tri.shape[0] != 1:
        raise DomainError("render_coverage draws one triangle: give vertices of shape (3, 2).")
    image = _rasterize(
        tri,
        None,
        width,
        height,
        fragment_shader=_ONE_FS,
        components=1,
        dtype="f1",
        additive=False,
    )
    return image[..., 0] > 0


def render_count_overlaps(
    triangles: npt.ArrayLike, width: int, height: int
) -> npt.NDArray[np.int64]:
    """Draw many triangles with additive blending and count the fragments at each pixel.

    Every fragment adds 1.0 to an R32F target (blend ONE, ONE; exact for counts below 2**24),
    so a pixel on an edge shared by two triangles reads 1 when the driver's tie-breaking rule
    (docs/conventions.md §3; OpenGL 4.6 §14.6.1) gives it to exactly one of them.

    Parameters
    ----------
    triangles : array_like, shape (n, 3, 2) or (3, 2)
        Triangles in window coordinates (pixels, y up), either winding, drawn in one call.
    width, height : int
        The viewport size in pixels, 1 to :data:`MAX_VIEWPORT`.

    Returns
    -------
    numpy.ndarray
        ``(height, width)`` int64 fragment counts, indexed ``[j, i]``, row 0 at the bottom.

    Raises
    ------
    DomainError
        For a wrong shape, non-finite coordinates or a bad viewport size.
    GLUnavailableError
        When no OpenGL context can be created.

    Example
    -------
    >>> fan = [[(0, 0), (5, 0), (5, 5)], [(0, 5), (0, 0), (5, 5)]]
    >>> int(render_count_overlaps(fan, 5, 5).max())  # doctest: +SKIP
    1
    """
    width, height = check_size(width, height)
    tris = as_triangles(triangles)
    image = _rasterize(
        tris,
        None,
        width,
        height,
        fragment_shader=_ONE_FS,
        components=1,
        dtype="f4",
        additive=True,
    )
    return np.rint(image[..., 0]).astype(np.int64)


def render_texcoords(
    a: npt.ArrayLike,
    b: npt.ArrayLike,
    c: npt.ArrayLike,
    uv_a: npt.ArrayLike,
    uv_b: npt.ArrayLike,
    uv_c: npt.ArrayLike,
    width: int,
    height: int,
) -> TexcoordImage:
    """Interpolate texture coordinates over a triangle with the driver (screen-space, affine).

    The varying is declared ``noperspective`` (OpenGL 4.6 §14.6.1, equation 14.9 without the
    w division), so the driver computes uv = λ_a·uv_a + λ_b·uv_b + λ_c·uv_c at each pixel
    centre with the 2D barycentric coordinates of docs/conventions.md §4, in float32. It is written
    to an RGBA32F framebuffer and read back.

    Parameters
    ----------
    a, b, c : array_like, shape (2,)
        Corners in window coordinates (pixels, y up); multiples of 1/256 are reached exactly.
    uv_a, uv_b, uv_c : array_like, shape (2,)
        The texture coordinates at the corners (rounded to float32).
    width, height : int
        The viewport size in pixels, 1 to :data:`MAX_VIEWPORT`.

    Returns
    -------
    TexcoordImage
        ``uv`` (height, width, 2) float32 and ``mask`` (height, width) bool, both ``[j, i]``.

    Raises
    ------
    DomainError
        For wrong shapes, non-finite values or a bad viewport size.
    GLUnavailableError
        When no OpenGL context can be created.

    Example
    -------
    >>> img = render_texcoords(
    ...     (0, 0), (4, 0), (0, 4), (0, 0), (1, 0), (0, 1), 4, 4
    ... )  # doctest: +SKIP
    >>> img.uv[0, 0].tolist()  # centre (0.5, 0.5): λ_b = λ_c = 1/8  # doctest: +SKIP
    [0.125, 0.125]
    """
    width, height = check_size(width, height)
    tri = as_triangles(_points([a, b, c], "corners a, b, c"), "corners a, b, c")
    names = "texture coordinates uv_a, uv_b, uv_c"
    uv = as_triangles(_points([uv_a, uv_b, uv_c], names), names)
    image = _rasterize(
        tri,
        uv,
        width,
        height,
        fragment_shader=_UV_FS,
        components=4,
        dtype="f4",
        additive=False,
    )
    mask = image[..., 3] > 0
    coords = np.where(mask[..., np.newaxis], image[..., :2], np.float32(0.0))
    return TexcoordImage(uv=coords.astype(np.float32), mask=mask)


# ----------------------------------------------------------------------------------------------
# Sampling


_SAMPLE_FS = """
#version 330
uniform sampler2D tex;       // unit 0: the texture under test
uniform sampler2D coords;    // unit 1: RG32F, one (s, t) per pixel, NEAREST
out vec4 colour;
void main() {
    vec2 st = texelFetch(coords, ivec2(gl_FragCoord.xy), 0).xy;
    // Level 0 explicitly: no derivatives, so neighbouring coordinates cannot change the LOD.
    colour = textureLod(tex, st, 0.0);
}
"""


def sample_texture(
    texture: npt.ArrayLike,
    s: npt.ArrayLike,
    t: npt.ArrayLike,
    wrap_s: str = "GL_REPEAT",
    wrap_t: str = "GL_REPEAT",
    filter: str = "GL_NEAREST",
    border_color: float | Sequence[float] = (0.0, 0.0, 0.0, 0.0),
) -> npt.NDArray[np.float32]:
    """Sample a float texture at many (s, t) with the driver's own wrap and filter hardware.

    Implements the measurement behind docs/conventions.md §5 (OpenGL 4.6 §8.14.2 "Coordinate
    Wrapping and Texel Selection", Vulkan "Texel Coordinate Systems"). The texture is uploaded
    as R32F / RG32F / RGB32F / RGBA32F; each coordinate pair goes into one texel of an RG32F
    image; a full-screen pass runs ``textureLod(tex, st, 0.0)`` per pixel into an RGBA32F
    framebuffer, which is read back. Wrap modes and the border colour are set with raw
    ``glTexParameteri`` / ``glTexParameterfv`` (moderngl has no mirrored modes); MIN and MAG
    filter are both ``filter``, level 0 only, so the level of detail does not matter.

    Parameters
    ----------
    texture : array_like, shape (H, W) or (H, W, C) with C in 1..4
        Texel values (rounded to float32), indexed ``[t texel, s texel]``, row 0 at t = 0.
    s, t : array_like
        Texture coordinates (broadcast together), rounded to float32 before upload; the
        driver flushes denormals to 0 (docs/conventions.md §5).
    wrap_s, wrap_t : str
        ``"GL_REPEAT"``, ``"GL_MIRRORED_REPEAT"``, ``"GL_CLAMP_TO_EDGE"``,
        ``"GL_CLAMP_TO_BORDER"`` or ``"GL_MIRROR_CLAMP_TO_EDGE"`` (a ``Wrap`` StrEnum works).
    filter : str
        ``"GL_NEAREST"`` or ``"GL_LINEAR"`` (a ``Filter`` StrEnum works).
    border_color : float or sequence of up to 4 floats
        The border colour (RGBA; missing components are 0) for GL_CLAMP_TO_BORDER.

    Returns
    -------
    numpy.ndarray
        float32 samples of shape ``broadcast(s, t).shape`` for a 2-D texture, or that shape
        plus ``(C,)`` for a 3-D one.

    Raises
    ------
    DomainError
        For a bad texture shape, non-finite values or an unknown wrap mode or filter.
    GLUnavailableError
        When no OpenGL context can be created.

    Example
    -------
    >>> tex = [[0.0, 1.0, 2.0, 3.0]]
    >>> sample_texture(tex, [1.3, -0.2, 2.9, -1.1], 0.5).tolist()  # doctest: +SKIP
    [1.0, 3.0, 3.0, 3.0]
    """
    texels = np.asarray(texture, dtype=np.float64)
    squeeze = texels.ndim == 2
    if squeeze:
        texels = texels[..., np.newaxis]
    if texels.ndim != 3 or not 1 <= texels.shape[2] <= 4 or 0 in texels.shape:
        raise DomainError(
            f"The texture must have shape (H, W) or (H, W, C) with C from 1 to 4, "
            f"not {np.shape(texture)}."
        )
    th, tw, channels = texels.shape
    if max(th, tw) > MAX_VIEWPORT:
        raise DomainError(f"The texture may be at most {MAX_VIEWPORT} texels on a side.")
    if not np.all(np.isfinite(texels)):
        raise DomainError("The texture must have finite texel values.")
    s_arr, t_arr = np.broadcast_arrays(np.asarray(s, dtype=np.float64), np.asarray(t, np.float64))
    if not (np.all(np.isfinite(s_arr)) and np.all(np.isfinite(t_arr))):
        raise DomainError("The texture coordinates s and t must be finite.")
    mode_s = gl_enum(wrap_s, GL_WRAP_MODES, "wrap mode")
    mode_t = gl_enum(wrap_t, GL_WRAP_MODES, "wrap mode")
    gl_filter = gl_enum(filter, GL_FILTERS, "filter")
    border = np.zeros(4)
    border_values = np.atleast_1d(np.asarray(border_color, dtype=np.float64))
    if border_values.ndim != 1 or not 1 <= border_values.size <= 4:
        raise DomainError("The border colour must be a number or up to 4 numbers (RGBA).")
    if not np.all(np.isfinite(border_values)):
        raise DomainError("The border colour must be finite.")
    border[: border_values.size] = border_values

    shape = s_arr.shape
    n = int(s_arr.size)
    if n == 0:
        empty = np.zeros((*shape, channels), dtype=np.float32)
        return empty[..., 0] if squeeze else empty
    row = min(n, SAMPLE_ROW_WIDTH)
    rows = math.ceil(n / row)
    coords = np.zeros((rows * row, 2), dtype=np.float32)
    coords[:n, 0] = s_arr.ravel()
    coords[:n, 1] = t_arr.ravel()

    with scratch() as (ctx, objects):
        tex = ctx.texture(
            (tw, th), channels, np.ascontiguousarray(texels, np.float32).tobytes(), dtype="f4"
        )
        objects.append(tex)
        tex.filter = (gl_filter, gl_filter)
        set_wrap_and_border(tex, mode_s, mode_t, border.tolist())
        coord_tex = ctx.texture((row, rows), 2, coords.tobytes(), dtype="f4")
        objects.append(coord_tex)
        coord_tex.filter = (GL_NEAREST, GL_NEAREST)
        program = ctx.program(vertex_shader=FULLSCREEN_VS, fragment_shader=_SAMPLE_FS)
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
    result = np.frombuffer(raw, dtype=np.float32).reshape(-1, 4)[:n, :channels]
    out = result.reshape(*shape, channels).copy()
    return out[..., 0] if squeeze else out


# ----------------------------------------------------------------------------------------------
# Mip-maps


def generate_mipmaps(
    channel: npt.ArrayLike, dtype: Literal["f4", "u1"] = "f4"
) -> list[npt.NDArray[Any]]:
    """Let the driver build a mip-map chain (glGenerateMipmap) and read back every level.

    Implements the measurement behind docs/conventions.md §6 (OpenGL 4.6 §8.14.4 "Manual Mipmap
    Generation", which leaves the filter to the implementation). Sizes halve with floor,
    ``max(1, ⌊w/2⌋)``, down to 1 x 1.

    Parameters
    ----------
    channel : array_like, shape (H, W)
        One channel, indexed ``[row, column]``, row 0 at t = 0.
    dtype : {"f4", "u1"}
        ``"f4"`` uploads an R32F texture; ``"u1"`` an R8 (unsigned normalized) texture, whose
        values must be integers 0 to 255.

    Returns
    -------
    list of numpy.ndarray
        Level 0 first; float32 arrays for ``"f4"``, uint8 for ``"u1"``, each ``(h_d, w_d)``.

    Raises
    ------
    DomainError
        For a bad shape, non-finite values, 8-bit values that are not integers 0..255, or an
        unknown dtype.
    GLUnavailableError
        When no OpenGL context can be created.

    Example
    -------
    >>> red = [[159, 160, 133, 133], [157, 156, 133, 133],
    ...        [110, 113, 8, 107], [116, 113, 208, 109]]
    >>> [lvl.tolist() for lvl in generate_mipmaps(red, "u1")][1:]  # doctest: +SKIP
    [[[159, 133], [114, 109]], [[129]]]
    """
    values = np.asarray(channel, dtype=np.float64)
    if values.ndim != 2 or 0 in values.shape:
        raise DomainError(f"The channel must be a 2-D array (H, W), not shape {values.shape}.")
    if max(values.shape) > MAX_VIEWPORT:
        raise DomainError(f"The channel may be at most {MAX_VIEWPORT} texels on a side.")
    if not np.all(np.isfinite(values)):
        raise DomainError("The channel must have finite values.")
    if dtype == "u1":
        if np.any(values != np.round(values)) or values.min() < 0 or values.max() > 255:
            raise DomainError("An 8-bit channel must hold integers from 0 to 255.")
        data = values.astype(np.uint8)
        np_dtype: type[np.generic] = np.uint8
    elif dtype == "f4":
        data = values.astype(np.float32)
        np_dtype = np.float32
    else:
        raise DomainError(f"The dtype must be 'f4' or 'u1', not {dtype!r}.")
    h, w = values.shape
    levels = 1 + max(h, w).bit_length() - 1
    out: list[npt.NDArray[Any]] = []
    with scratch() as (ctx, objects):
        # moderngl's "f1" is R8 (unsigned normalized); its "u1" would be R8UI (no mip-maps).
        gl_dtype = "f1" if dtype == "u1" else "f4"
        tex = ctx.texture((w, h), 1, np.ascontiguousarray(data).tobytes(), dtype=gl_dtype)
        objects.append(tex)
        tex.build_mipmaps(base=0, max_level=levels - 1)
        for level in range(levels):
            lw, lh = max(1, w >> level), max(1, h >> level)
            raw = tex.read(level=level, alignment=1)
            out.append(np.frombuffer(raw, dtype=np_dtype).reshape(lh, lw).copy())
    return out


# ----------------------------------------------------------------------------------------------
# Level of detail

_LOD_VS = """
#version 330
in vec2 in_pos;
in vec2 in_uv;
out vec2 uv;
void main() {
    uv = in_uv;
    gl_Position = vec4(in_pos, 0.0, 1.0);
}
"""

# textureQueryLod needs GLSL 4.00 (llvmpipe has 4.50).
_LOD_FS = """
#version 400
uniform sampler2D tex;
in vec2 uv;
out vec4 color;
void main() {
    vec2 q = textureQueryLod(tex, uv);
    color = vec4(texture(tex, uv).r, q.x, q.y, 1.0);
}
"""


class LodImage(Record):
    """What the driver does on a screen-aligned textured rectangle (:func:`render_lod`).

    Every pixel sees the same derivatives, so each field is one number: the median over the
    pixels (they agree to float32 rounding).
    """

    #: The value read with GL_LINEAR_MIPMAP_NEAREST: the level d (level d holds the value d).
    nearest_level: float
    #: The value read with GL_LINEAR_MIPMAP_LINEAR: (1 − w)·d1 + w·d2 = d1 + w.
    linear_value: float
    #: textureQueryLod(...).y: the driver's λ.
    lod: float


def render_lod(
    texture: tuple[int, int], quad: tuple[int, int], repeat: tuple[float, float] = (1.0, 1.0)
) -> LodImage:
    """Draw a W×H mip-mapped texture on a Px×Py screen-aligned rectangle with texture
    coordinates (0, 0) … (S, T) and report the level of detail the driver uses.

    Level d of the texture holds the value d everywhere, so the sampled value is the level
    (GL_LINEAR_MIPMAP_NEAREST) or d1 + w (GL_LINEAR_MIPMAP_LINEAR, levels d1 and d1 + 1 blended
    by w); ``textureQueryLod`` gives λ itself (OpenGL 4.6 §8.14.1, §8.14.3).

    Raises
    ------
    DomainError
        Sides that are not powers of two, or too large.
    GLUnavailableError
        When no OpenGL context can be created.
    """
    w, h = (int(v) for v in texture)
    px, py = check_size(*(int(v) for v in quad))
    if min(w, h) < 1 or max(w, h) > MAX_VIEWPORT or w & (w - 1) or h & (h - 1):
        raise DomainError(
            f"The texture sides must be powers of two up to {MAX_VIEWPORT}, not {w} × {h}."
        )
    s, t = (float(v) for v in repeat)
    levels = max(w, h).bit_length()
    quad_data = np.array(
        [[-1, -1, 0, 0], [1, -1, s, 0], [-1, 1, 0, t], [-1, 1, 0, t], [1, -1, s, 0], [1, 1, s, t]],
        dtype=np.float32,
    )
    values = []
    with scratch() as (ctx, objects):
        tex = ctx.texture((w, h), 1, np.zeros((h, w), np.float32).tobytes(), dtype="f4")
        objects.append(tex)
        tex.build_mipmaps(base=0, max_level=levels - 1)
        for d in range(levels):
            lw, lh = max(1, w >> d), max(1, h >> d)
            tex.write(np.full((lh, lw), float(d), np.float32).tobytes(), level=d)
        program = ctx.program(vertex_shader=_LOD_VS, fragment_shader=_LOD_FS)
        objects.append(program)
        set_uniform(program, "tex", 0)
        vbo = ctx.buffer(quad_data.tobytes())
        objects.append(vbo)
        vao = ctx.vertex_array(program, [(vbo, "2f 2f", "in_pos", "in_uv")])
        objects.append(vao)
        fbo = render_target(ctx, objects, px, py, 4, "f4")
        tex.use(location=0)
        for min_filter in (GL_LINEAR_MIPMAP_NEAREST, GL_LINEAR_MIPMAP_LINEAR):
            tex.filter = (min_filter, GL_LINEAR)
            fbo.clear(0.0, 0.0, 0.0, 0.0)
            vao.render(ctx.TRIANGLES)
            raw = fbo.read(components=4, dtype="f4", alignment=1)
            values.append(np.frombuffer(raw, dtype=np.float32).reshape(py, px, 4))
    near, lin = values
    return LodImage(
        nearest_level=float(np.median(near[..., 0])),
        linear_value=float(np.median(lin[..., 0])),
        lod=float(np.median(near[..., 2])),
    )
