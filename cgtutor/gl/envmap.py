"""Ask the OpenGL driver about environment maps: GLSL's reflect and cube-map sampling.

The harness behind ``tests/test_gl_envmap.py`` and ``cgtutor gl envmap``, in the patterns of
:mod:`cgtutor.gl.render` (its context, scratch objects and render targets; moderngl imported
lazily): the inputs go into float textures, one per pixel, a full-screen pass computes per
pixel, an RGBA32F framebuffer is read back.

- :func:`reflect_on_gpu`: R = reflect(−E, N) = 2(N·E)N − E (GLSL 3.30 §8.5), per pair (N, E).
- :func:`sample_cube_map`: ``textureLod(samplerCube, r, 0)`` for many directions r on a cube map
  given as six faces in GL order (+X, −X, +Y, −Y, +Z, −Z; OpenGL 4.6 §8.13, Table 8.19), each
  face indexed ``[t texel, s texel]`` with row 0 at t = 0 (glTexImage2D order).
- :func:`sample_cube_faces`: the face code (±1, ±2, ±3, as :mod:`cgtutor.math.envmap`) and the
  texel (i, j) GL_NEAREST reads: a cube map whose texels hold their own face and index.
- :func:`sample_cube_st`: (s, t) itself, read with GL_LINEAR from a face whose texels hold their
  centres ((i + ½)/n, (j + ½)/n): a linear function is reproduced exactly by linear
  interpolation, so inside [½/n, 1 − ½/n] the sample is s (and t) to float32 rounding.

Directions are rounded to float32 before upload, as everything the driver sees.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from cgtutor.errors import DomainError
from cgtutor.gl.core import (
    FULLSCREEN_VS,
    GL_LINEAR,
    GL_NEAREST,
    GL_TEXTURE_WRAP_S,
    GL_TEXTURE_WRAP_T,
    GL_WRAP_MODES,
    MAX_VIEWPORT,
    SAMPLE_ROW_WIDTH,
    TexParameteri,
    full_screen_quad,
    gl_enum,
    gl_function,
    render_target,
    scratch,
    set_uniform,
)

__all__ = ["reflect_on_gpu", "sample_cube_faces", "sample_cube_map", "sample_cube_st"]

#: Face codes in GL's face order (GL_TEXTURE_CUBE_MAP_POSITIVE_X + k).
GL_FACE_CODES = (1, -1, 2, -2, 3, -3)
#: Face size of the cube map that :func:`sample_cube_st` reads (s is exact on [½/n, 1 − ½/n]).
ST_FACE_SIZE = 64
#: Largest cube-map face this harness uploads (6·n²·16 bytes).
MAX_FACE = 512
GL_TEXTURE_CUBE_MAP = 0x8513
GL_TEXTURE_WRAP_R = 0x8072

_REFLECT_FS = """
#version 330
uniform sampler2D normals;   // RGB32F, one N per pixel (unit)
uniform sampler2D eyes;      // RGB32F, one E per pixel (unit, from the surface to the eye)
out vec4 colour;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec3 n = texelFetch(normals, p, 0).xyz;
    vec3 e = texelFetch(eyes, p, 0).xyz;
    colour = vec4(reflect(-e, n), 1.0);
}
"""

_CUBE_FS = """
#version 330
uniform samplerCube cube;    // unit 0: the cube map under test
uniform sampler2D dirs;      // unit 1: RGB32F, one direction per pixel
out vec4 colour;
void main() {
    vec3 r = texelFetch(dirs, ivec2(gl_FragCoord.xy), 0).xyz;
    colour = textureLod(cube, r, 0.0);
}
"""


def _rows(values: npt.NDArray[np.float64]) -> tuple[npt.NDArray[np.float32], int, int]:
    """``values`` (k, 3) laid out in rows of at most SAMPLE_ROW_WIDTH pixels, as RGB32F."""
    k = values.shape[0]
    row = min(k, SAMPLE_ROW_WIDTH)
    rows = math.ceil(k / row)
    data = np.zeros((rows * row, 3), dtype=np.float32)
    data[:k] = values
    return data, row, rows


def _vectors(v: npt.ArrayLike, what: str) -> npt.NDArray[np.float64]:
    arr = np.asarray(v, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] == 0:
        raise DomainError(f"The {what} must have shape (k, 3) with k ≥ 1, not {arr.shape}.")
    if not np.all(np.isfinite(arr)):
        raise DomainError(f"The {what} must be finite.")
    if arr.shape[0] > SAMPLE_ROW_WIDTH * MAX_VIEWPORT:
        raise DomainError(f"At most {SAMPLE_ROW_WIDTH * MAX_VIEWPORT} {what} at a time.")
    return arr


def reflect_on_gpu(normals: npt.ArrayLike, eyes: npt.ArrayLike) -> npt.NDArray[np.float32]:
    """GLSL's ``reflect(-E, N)`` for each pair: R = 2(N·E)N − E for unit N and E.

    Parameters
    ----------
    normals, eyes : array_like, shape (k, 3)
        Unit normals and unit vectors from the surface point to the eye (rounded to float32).

    Returns
    -------
    numpy.ndarray
        (k, 3) float32.

    Example
    -------
    >>> reflect_on_gpu([[0, 0, 1]], [[0.6, 0, 0.8]]).round(6).tolist()  # doctest: +SKIP
    [[-0.6, 0.0, 0.8]]
    """
    n = _vectors(normals, "normals")
    e = _vectors(eyes, "eye vectors")
    if n.shape != e.shape:
        raise DomainError("There must be as many eye vectors as normals.")
    k = n.shape[0]
    n_data, row, rows = _rows(n)
    e_data, _, _ = _rows(e)
    with scratch() as (ctx, objects):
        textures = []
        for data in (n_data, e_data):
            tex = ctx.texture((row, rows), 3, data.tobytes(), dtype="f4")
            objects.append(tex)
            tex.filter = (GL_NEAREST, GL_NEAREST)
            textures.append(tex)
        program = ctx.program(vertex_shader=FULLSCREEN_VS, fragment_shader=_REFLECT_FS)
        objects.append(program)
        set_uniform(program, "normals", 0)
        set_uniform(program, "eyes", 1)
        vao = full_screen_quad(ctx, objects, program)
        fbo = render_target(ctx, objects, row, rows, 4, "f4")
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        textures[0].use(location=0)
        textures[1].use(location=1)
        vao.render(ctx.TRIANGLES)
        raw = fbo.read(components=4, dtype="f4", alignment=1)
    return np.frombuffer(raw, dtype=np.float32).reshape(-1, 4)[:k, :3].copy()


def sample_cube_map(
    faces: npt.ArrayLike,
    directions: npt.ArrayLike,
    filter: str = "GL_NEAREST",
    wrap: str = "GL_CLAMP_TO_EDGE",
) -> npt.NDArray[np.float32]:
    """Sample a float cube map at many directions with the driver's own cube-map selection.

    Parameters
    ----------
    faces : array_like, shape (6, n, n, 4)
        The faces in GL order (+X, −X, +Y, −Y, +Z, −Z), each ``[t texel, s texel]``, row 0 at
        t = 0; RGBA texel values (rounded to float32).
    directions : array_like, shape (k, 3)
        The lookup directions (need not be unit; rounded to float32).
    filter : {"GL_NEAREST", "GL_LINEAR"}
        MIN and MAG filter, level 0 only.
    wrap : str
        GL_TEXTURE_WRAP_S, _T and _R of the cube map (a GL name, as for ``sample_texture``);
        Mesa clamps on cube maps whatever it is (docs/conventions.md §7).

    Returns
    -------
    numpy.ndarray
        (k, 4) float32 samples.
    """
    tex_data = np.asarray(faces, dtype=np.float64)
    if tex_data.ndim != 4 or tex_data.shape[0] != 6 or tex_data.shape[3] != 4:
        raise DomainError(f"The faces must have shape (6, n, n, 4), not {tex_data.shape}.")
    n = tex_data.shape[1]
    if tex_data.shape[2] != n or not 1 <= n <= MAX_FACE:
        raise DomainError(f"The faces must be square, 1 to {MAX_FACE} texels on a side.")
    if not np.all(np.isfinite(tex_data)):
        raise DomainError("The cube map must have finite texel values.")
    mode = gl_enum(wrap, GL_WRAP_MODES, "wrap mode")
    gl_filter = {"GL_NEAREST": GL_NEAREST, "GL_LINEAR": GL_LINEAR}.get(str(filter))
    if gl_filter is None:
        raise DomainError(f"Unknown filter {filter!r}: use GL_NEAREST or GL_LINEAR.")
    d = _vectors(directions, "directions")
    if np.any(np.all(d == 0, axis=1)):
        raise DomainError("A lookup direction must not be the zero vector.")
    k = d.shape[0]
    d_data, row, rows = _rows(d)
    with scratch() as (ctx, objects):
        cube = ctx.texture_cube(
            (n, n), 4, np.ascontiguousarray(tex_data, np.float32).tobytes(), dtype="f4"
        )
        objects.append(cube)
        cube.filter = (gl_filter, gl_filter)
        cube.use(location=0)  # glBindTexture(GL_TEXTURE_CUBE_MAP, …) on unit 0
        tex_parameteri = gl_function("glTexParameteri", TexParameteri)
        for pname in (GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R):
            tex_parameteri(GL_TEXTURE_CUBE_MAP, pname, mode)
        dirs = ctx.texture((row, rows), 3, d_data.tobytes(), dtype="f4")
        objects.append(dirs)
        dirs.filter = (GL_NEAREST, GL_NEAREST)
        program = ctx.program(vertex_shader=FULLSCREEN_VS, fragment_shader=_CUBE_FS)
        objects.append(program)
        set_uniform(program, "cube", 0)
        set_uniform(program, "dirs", 1)
        vao = full_screen_quad(ctx, objects, program)
        fbo = render_target(ctx, objects, row, rows, 4, "f4")
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        cube.use(location=0)
        dirs.use(location=1)
        vao.render(ctx.TRIANGLES)
        raw = fbo.read(components=4, dtype="f4", alignment=1)
    return np.frombuffer(raw, dtype=np.float32).reshape(-1, 4)[:k].copy()


def _index_faces(n: int) -> npt.NDArray[np.float32]:
    """Six n×n faces whose texel (i, j) of face k holds (face code, i, j, 1)."""
    faces = np.zeros((6, n, n, 4), dtype=np.float32)
    j, i = np.mgrid[0:n, 0:n]
    for k, code in enumerate(GL_FACE_CODES):
        faces[k, ..., 0] = code
        faces[k, ..., 1] = i
        faces[k, ..., 2] = j
        faces[k, ..., 3] = 1
    return faces


def sample_cube_faces(
    directions: npt.ArrayLike, n: int, wrap: str = "GL_CLAMP_TO_EDGE"
) -> npt.NDArray[np.int64]:
    """(face code, i, j) that GL_NEAREST reads for each direction on an n×n cube map.

    Example
    -------
    >>> sample_cube_faces([[-2, -3, 6]], 8).tolist()  # s = 1/3, t = 3/4  # doctest: +SKIP
    [[3, 2, 6]]
    """
    if not 1 <= int(n) <= MAX_FACE:
        raise DomainError(f"The face size must be 1 to {MAX_FACE}.")
    got = sample_cube_map(_index_faces(int(n)), directions, "GL_NEAREST", wrap)
    return np.rint(got[:, :3]).astype(np.int64)


def sample_cube_st(directions: npt.ArrayLike, n: int = ST_FACE_SIZE) -> npt.NDArray[np.float32]:
    """(s, t) on the selected face as the driver computes them (GL_LINEAR on texel centres;
    exact to float32 rounding for s, t in [½/n, 1 − ½/n]).

    Example
    -------
    >>> sample_cube_st([[-2, -3, 6]]).round(5).tolist()  # doctest: +SKIP
    [[0.33333, 0.75]]
    """
    faces = _index_faces(int(n))
    faces[..., 1] = (faces[..., 1] + 0.5) / n
    faces[..., 2] = (faces[..., 2] + 0.5) / n
    return sample_cube_map(faces, directions, "GL_LINEAR")[:, 1:3].copy()
