"""The OpenGL core every harness module shares: the headless context, scratch objects and
render targets, raw GL entry points, the shared constants and argument checks.

:mod:`cgtutor.gl.render` (rasterization, sampling, mip-maps, LOD) and its siblings
:mod:`cgtutor.gl.filtering`, :mod:`cgtutor.gl.envmap`, :mod:`cgtutor.gl.shading` build on
these names. moderngl is imported lazily: importing this module never needs it.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import numpy.typing as npt

from cgtutor.errors import CgtutorError, DomainError

if TYPE_CHECKING:  # pragma: no cover - typing only
    import moderngl

#: Environment variables set (with ``os.environ.setdefault``) before the first context is made,
#: so that Mesa picks its software rasterizer llvmpipe even where a GPU driver exists.
SOFTWARE_RENDERER_ENV = {"LIBGL_ALWAYS_SOFTWARE": "1", "GALLIUM_DRIVER": "llvmpipe"}
#: The OpenGL version asked for (moderngl's ``require``): 3.3 core is enough for every shader here.
GL_REQUIRE = 330
#: Sub-pixel precision of Mesa llvmpipe's rasterizer: vertices snap to a 1/256 pixel grid.
SUBPIXEL_BITS = 8
#: The largest viewport side this harness accepts (llvmpipe allows 16384; keep memory modest).
MAX_VIEWPORT = 4096
#: Width of the coordinate image used by :func:`sample_texture` (points are laid out in rows).
SAMPLE_ROW_WIDTH = 1024
#: What to tell a person who lacks the optional dependency.
INSTALL_HINT = "moderngl is not installed: pip install 'cgtutor[gl]' (and run .ci/install-gl)."

# Raw OpenGL enums (OpenGL 4.6 core, Table 8.x) for what moderngl does not expose.
GL_TEXTURE_2D = 0x0DE1
GL_TEXTURE_WRAP_S = 0x2802
GL_TEXTURE_WRAP_T = 0x2803
GL_TEXTURE_BORDER_COLOR = 0x1004
GL_NEAREST = 0x2600
GL_LINEAR = 0x2601
#: Wrap modes by their GL names (the values of cgtutor.math.texture.Wrap compare equal to these).
GL_WRAP_MODES = {
    "GL_REPEAT": 0x2901,
    "GL_MIRRORED_REPEAT": 0x8370,
    "GL_CLAMP_TO_EDGE": 0x812F,
    "GL_CLAMP_TO_BORDER": 0x812D,
    "GL_MIRROR_CLAMP_TO_EDGE": 0x8743,
}
#: Filters by their GL names (the values of cgtutor.math.texture.Filter compare equal to these).
GL_FILTERS = {"GL_NEAREST": GL_NEAREST, "GL_LINEAR": GL_LINEAR}
GL_LINEAR_MIPMAP_NEAREST = 0x2701
GL_LINEAR_MIPMAP_LINEAR = 0x2703


class GLUnavailableError(CgtutorError, RuntimeError):
    """No OpenGL context can be created here; ``str(err)`` says why and how to fix it."""


_context: moderngl.Context | None = None
_context_error: str | None = None


def _create_context() -> moderngl.Context:
    try:
        import moderngl
    except ImportError as exc:
        raise GLUnavailableError(INSTALL_HINT) from exc
    for name, value in SOFTWARE_RENDERER_ENV.items():
        os.environ.setdefault(name, value)
    try:
        # moderngl's stubs type **settings wrongly; backend="egl" is glcontext's headless EGL.
        settings: dict[str, Any] = {"backend": "egl"}
        return moderngl.create_context(standalone=True, require=GL_REQUIRE, **settings)
    except Exception as exc:  # moderngl raises bare Exception for EGL failures
        raise GLUnavailableError(
            f"No headless OpenGL {GL_REQUIRE // 100}.{GL_REQUIRE // 10 % 10} context through EGL "
            f"could be created ({type(exc).__name__}: {exc}); install Mesa with .ci/install-gl."
        ) from exc


def gl_context() -> moderngl.Context:
    """Return the cached standalone (headless EGL) moderngl context, creating it once.

    Returns
    -------
    moderngl.Context
        An OpenGL >= 3.3 core context (Mesa llvmpipe gives 4.5), current on this thread.

    Raises
    ------
    GLUnavailableError
        When moderngl is missing or EGL cannot give a context; the message says why. A failure
        is remembered: later calls raise the same error without trying again.

    Example
    -------
    >>> ctx = gl_context()  # doctest: +SKIP
    >>> ctx.version_code >= 330  # doctest: +SKIP
    True
    """
    global _context, _context_error
    if _context is not None:
        return _context
    if _context_error is not None:
        raise GLUnavailableError(_context_error)
    try:
        _context = _create_context()
    except GLUnavailableError as exc:
        _context_error = str(exc)
        raise
    return _context


def gl_available() -> tuple[bool, str]:
    """Tell whether OpenGL rendering works here, and why not if it does not.

    Returns
    -------
    tuple of (bool, str)
        ``(True, renderer)`` with the driver's GL_RENDERER and GL_VERSION strings, or
        ``(False, reason)`` with a sentence such as :data:`INSTALL_HINT` or the EGL error.

    Example
    -------
    >>> ok, why = gl_available()
    >>> isinstance(ok, bool) and isinstance(why, str)
    True
    """
    try:
        ctx = gl_context()
    except GLUnavailableError as exc:
        return False, str(exc)
    return True, f"{ctx.info['GL_RENDERER']} | OpenGL {ctx.info['GL_VERSION']}"


def gl_renderer() -> str:
    """Return the driver's GL_RENDERER string, e.g. ``"llvmpipe (LLVM 15.0.6, 256 bits)"``.

    Raises
    ------
    GLUnavailableError
        When no context can be created.

    Example
    -------
    >>> "llvmpipe" in gl_renderer()  # doctest: +SKIP
    True
    """
    return str(gl_context().info["GL_RENDERER"])


_parking: dict[int, Any] = {}


def _parking_framebuffer(ctx: moderngl.Context) -> Any:
    key = id(ctx)
    if key not in _parking:
        _parking[key] = ctx.framebuffer(color_attachments=[ctx.renderbuffer((1, 1))])
    return _parking[key]


@contextmanager
def scratch() -> Iterator[tuple[moderngl.Context, list[Any]]]:
    """Yield the context and a list; every GL object appended to it is released afterwards."""
    ctx = gl_context()
    _ = ctx.error  # glGetError clears a flag left by earlier queries (ctx.info sets some)
    objects: list[Any] = []
    try:
        yield ctx, objects
    finally:
        # moderngl rebinds the framebuffer it last saw bound whenever it builds a new one: park
        # on a framebuffer that lives as long as the context before releasing ours.
        _parking_framebuffer(ctx).use()
        for obj in reversed(objects):
            obj.release()
    error = ctx.error  # only reached without an exception, which it must not mask
    if error != "GL_NO_ERROR":
        raise GLUnavailableError(f"The OpenGL driver reported {error} during rendering.")


def render_target(
    ctx: moderngl.Context,
    objects: list[Any],
    width: int,
    height: int,
    components: int,
    dtype: Literal["f1", "f4"],
) -> Any:
    """A framebuffer on one ``width × height`` renderbuffer, bound, its viewport set, with
    culling, depth test and blending off (both objects go to ``objects`` for release)."""
    target = ctx.renderbuffer((width, height), components=components, dtype=dtype)
    objects.append(target)
    fbo = ctx.framebuffer(color_attachments=[target])
    objects.append(fbo)
    fbo.use()
    ctx.viewport = (0, 0, width, height)
    ctx.disable(ctx.CULL_FACE | ctx.DEPTH_TEST | ctx.BLEND)
    return fbo


# ----------------------------------------------------------------------------------------------
# Raw GL entry points (moderngl has no MIRRORED_REPEAT / MIRROR_CLAMP_TO_EDGE wrap setters).

TexParameteri = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_uint, ctypes.c_int)
_TexParameterfv = ctypes.CFUNCTYPE(
    None, ctypes.c_uint, ctypes.c_uint, ctypes.POINTER(ctypes.c_float)
)
_GetTexParameteriv = ctypes.CFUNCTYPE(
    None, ctypes.c_uint, ctypes.c_uint, ctypes.POINTER(ctypes.c_int)
)
_gl_functions: dict[str, Any] = {}


def gl_function(name: str, prototype: Any) -> Any:
    """Load a core GL function through eglGetProcAddress (EGL 1.5 returns core entry points)."""
    if name not in _gl_functions:
        library = ctypes.util.find_library("EGL") or "libEGL.so.1"
        egl = ctypes.CDLL(library)
        egl.eglGetProcAddress.restype = ctypes.c_void_p
        egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
        address = egl.eglGetProcAddress(name.encode("ascii"))
        if not address:
            raise GLUnavailableError(f"eglGetProcAddress found no OpenGL function {name}.")
        _gl_functions[name] = prototype(address)
    return _gl_functions[name]


def full_screen_quad(ctx: Any, objects: list[Any], program: Any) -> Any:
    """The vertex array of two triangles covering the viewport (``in_pos`` in clip space) for
    ``program``; its buffers join ``objects`` (released with the scratch context)."""
    quad = np.array([-1, -1, 1, -1, -1, 1, -1, 1, 1, -1, 1, 1], dtype=np.float32)
    vbo = ctx.buffer(quad.tobytes())
    objects.append(vbo)
    vao = ctx.vertex_array(program, [(vbo, "2f", "in_pos")])
    objects.append(vao)
    return vao


def set_uniform(program: Any, name: str, value: int) -> None:
    """Set a sampler uniform (moderngl types ``program[name]`` as a union of members; typed
    ``Any`` here so the check reads the same with and without moderngl installed)."""
    program[name].value = value


def set_wrap_and_border(
    texture: moderngl.Texture, wrap_s: int, wrap_t: int, border: Sequence[float]
) -> None:
    """Set GL_TEXTURE_WRAP_S/T and the border colour on ``texture`` with raw glTexParameter."""
    texture.use(location=0)  # glActiveTexture(GL_TEXTURE0); glBindTexture(GL_TEXTURE_2D, ...)
    tex_parameteri = gl_function("glTexParameteri", TexParameteri)
    tex_parameterfv = gl_function("glTexParameterfv", _TexParameterfv)
    get_tex_parameteriv = gl_function("glGetTexParameteriv", _GetTexParameteriv)
    tex_parameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap_s)
    tex_parameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap_t)
    colour = (ctypes.c_float * 4)(*border)
    tex_parameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, colour)
    for pname, wanted in ((GL_TEXTURE_WRAP_S, wrap_s), (GL_TEXTURE_WRAP_T, wrap_t)):
        got = ctypes.c_int(0)
        get_tex_parameteriv(GL_TEXTURE_2D, pname, ctypes.byref(got))
        if got.value != wanted:
            raise GLUnavailableError(
                f"The driver did not accept wrap mode {wanted:#x} (it reports {got.value:#x})."
            )


def check_size(width: int, height: int) -> tuple[int, int]:
    for name, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer):
            raise DomainError(f"The viewport {name} must be an integer, not {value!r}.")
        if not 1 <= int(value) <= MAX_VIEWPORT:
            raise DomainError(
                f"The viewport {name} must be between 1 and {MAX_VIEWPORT} pixels, not {value}."
            )
    return int(width), int(height)


def as_triangles(triangles: npt.ArrayLike, what: str = "triangles") -> npt.NDArray[np.float64]:
    array = np.asarray(triangles, dtype=np.float64)
    if array.ndim == 2:
        array = array[np.newaxis]
    if array.ndim != 3 or array.shape[1:] != (3, 2):
        raise DomainError(
            f"The {what} must have shape (3, 2) or (n, 3, 2) (x, y window coordinates), "
            f"not {array.shape}."
        )
    if not np.all(np.isfinite(array)):
        raise DomainError(f"The {what} must have finite coordinates.")
    return array


FULLSCREEN_VS = """
#version 330
in vec2 in_pos;
void main() { gl_Position = vec4(in_pos, 0.0, 1.0); }
"""


def gl_enum(value: object, table: dict[str, int], what: str) -> int:
    key = str(value)
    if key not in table:
        names = ", ".join(table)
        raise DomainError(f"Unknown {what} {value!r}: use one of {names}.")
    return table[key]
