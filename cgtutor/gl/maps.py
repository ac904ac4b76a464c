"""Light maps on the driver: the bilinear light-map sample as OpenGL computes it.

docs/conventions.md §7 ("Light maps"): the light map is sampled with GL_LINEAR (u = s·w − ½,
blend along s, then along t; OpenGL 4.6 §8.14.2) and GL_CLAMP_TO_EDGE. This runs that sample
through :func:`cgtutor.gl.render.sample_texture` on an RGB32F texture (Mesa llvmpipe,
headless), so the ``lightmap`` kind's key can be held against the driver.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import numpy as np
import numpy.typing as npt

from cgtutor.gl.render import sample_texture

__all__ = ["sample_lightmap"]


def sample_lightmap(
    grid: Sequence[Sequence[Sequence[Fraction | float | int]]],
    s: npt.ArrayLike,
    t: npt.ArrayLike,
) -> npt.NDArray[np.float32]:
    """GL_LINEAR, GL_CLAMP_TO_EDGE samples of the light map ``grid[j][i]`` (row j along t,
    row 0 at t = 0; each texel RGB) at (s, t), as the driver computes them in float32.

    Returns an array of shape ``broadcast(s, t).shape + (3,)``.

    Example
    -------
    >>> sample_lightmap([[[0, 0, 0], [1, 1, 1]]], 0.5, 0.5).tolist()  # doctest: +SKIP
    [0.5, 0.5, 0.5]
    """
    tex = np.array([[[float(c) for c in cell] for cell in row] for row in grid], dtype=np.float64)
    return sample_texture(
        tex, s, t, wrap_s="GL_CLAMP_TO_EDGE", wrap_t="GL_CLAMP_TO_EDGE", filter="GL_LINEAR"
    )
