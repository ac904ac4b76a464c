"""Texture atlases: where a sub-texture's (u, v) lands, and what bleeds in at its border.

Implements docs/conventions.md §7 ("Texture atlas"). A sub-texture at the texel offset
(u₀, v₀) with the size w × h texels inside a W × H atlas maps (u, v) ∈ [0, 1]² to the atlas
coordinates

    u' = (u₀ + u·w)/W,   v' = (v₀ + v·h)/H.

The sampler then works on the whole atlas (OpenGL 4.6 §8.14.2 "Coordinate Wrapping and Texel
Selection", as :mod:`cgtutor.math.texture` implements it): GL_NEAREST takes ⌊u'·W⌋ after the
wrap mode, GL_LINEAR the texels ⌊u'·W − ½⌋ and ⌊u'·W − ½⌋ + 1. So

* a wrap mode acts on the atlas, not on the sub-texture: GL_REPEAT and GL_MIRRORED_REPEAT do
  not repeat a sub-texture, GL_CLAMP_TO_EDGE clamps at the atlas's edge; a coordinate outside
  [0, 1] reaches a neighbouring sub-texture;
* GL_LINEAR within ½ texel of the sub-texture's border (u·w < ½ or u·w > w − ½) reads a texel
  outside it (bleeding);
* mip level d averages blocks of 2^d × 2^d texels aligned to multiples of 2^d (OpenGL 4.6
  §8.14.4, the slides' box filter), so a block at the border mixes in whatever lies beside the
  sub-texture unless the sub-texture's padding (a ring of ``p`` texels that belong to it, e.g.
  its edge texels repeated) covers the block.

All functions are exact (:class:`fractions.Fraction`, ints).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

from cgtutor.errors import DomainError
from cgtutor.math.texture import Wrap, linear_texels_exact, nearest_texel_exact

__all__ = [
    "atlas_coord",
    "clean_mip_levels",
    "level_block",
    "level_clean",
    "linear_texels",
    "mip_levels",
    "nearest_texel",
    "padding_only_levels",
]


def atlas_coord(u: Fraction, u0: int, w: int, big_w: int) -> Fraction:
    """u' = (u₀ + u·w)/W.

    >>> atlas_coord(Fraction(1, 4), 64, 32, 256)
    Fraction(9, 32)
    """
    if big_w <= 0 or w <= 0:
        raise DomainError("Sizes must be positive.")
    return (Fraction(u0) + Fraction(u) * w) / big_w


def nearest_texel(s: Fraction, big_w: int, wrap: Wrap | str) -> int:
    """The atlas texel GL_NEAREST reads at atlas coordinate s (the wrap mode acts on the atlas).

    >>> nearest_texel(Fraction(9, 32), 256, "GL_CLAMP_TO_EDGE")
    72
    >>> nearest_texel(Fraction(104, 256), 256, "GL_REPEAT")  # u = 1.25 of a 32-wide tile at 64
    104
    """
    return nearest_texel_exact(Fraction(s), big_w, wrap)


def linear_texels(s: Fraction, big_w: int, wrap: Wrap | str) -> tuple[int, int]:
    """The two atlas texels (i₀, i₁) GL_LINEAR blends at atlas coordinate s:
    i₀ = ⌊s·W − ½⌋, i₁ = i₀ + 1, both wrapped on the atlas.

    >>> linear_texels(Fraction(257, 1024), 256, "GL_CLAMP_TO_EDGE")  # u·w = 0.25 at u₀ = 64
    (63, 64)
    """
    i0, i1, _ = linear_texels_exact(Fraction(s), big_w, wrap)
    return i0, i1


def mip_levels(big_w: int, big_h: int) -> int:
    """How many mip levels a W × H texture has (sides powers of two): log₂ max(W, H) + 1.

    >>> mip_levels(256, 64)
    9
    """
    for side in (big_w, big_h):
        if side < 1 or side & (side - 1):
            raise DomainError(f"Mip-mapped atlas sides must be powers of two, not {side}.")
    return max(big_w, big_h).bit_length()


def level_block(k: int, d: int, big_w: int) -> tuple[int, int]:
    """The level-0 texels [start, end) that texel k of level d averages along one axis."""
    size = 1 << d
    return k * size, min((k + 1) * size, big_w)


def level_clean(d: int, u0: int, w: int, padding: int, big_w: int) -> bool:
    """Along one axis: every level-d texel that covers the sub-texture [u₀, u₀ + w) averages
    only texels of [u₀ − p, u₀ + w + p) (the sub-texture and its padding).

    >>> level_clean(2, 64, 32, 0, 256), level_clean(3, 66, 32, 2, 256)
    (True, False)
    """
    size = 1 << d
    first, last = u0 // size, (u0 + w - 1) // size
    start, _ = level_block(first, d, big_w)
    _, end = level_block(last, d, big_w)
    return start >= u0 - padding and end <= u0 + w + padding


def clean_mip_levels(
    offset: Sequence[int], size: Sequence[int], atlas: Sequence[int], padding: int
) -> int:
    """How many mip levels, from level 0 on, stay clean in both axes (level 0 always is).

    >>> clean_mip_levels((64, 128), (32, 32), (256, 256), 0)  # aligned to 32: levels 0 … 5
    6
    >>> clean_mip_levels((66, 130), (32, 32), (256, 256), 2)
    3
    """
    total = mip_levels(int(atlas[0]), int(atlas[1]))
    count = 0
    for d in range(total):
        if not all(
            level_clean(d, int(offset[a]), int(size[a]), int(padding), int(atlas[a]))
            for a in (0, 1)
        ):
            break
        count += 1
    return count


def padding_only_levels(padding: int, total: int) -> int:
    """The clean levels when the alignment is ignored (the worst case): a level-d block can
    reach 2^d − 1 texels past the border, so the levels d with 2^d − 1 ≤ p, i.e.
    ⌊log₂(p + 1)⌋ + 1 of them (at most ``total``).

    >>> padding_only_levels(0, 9), padding_only_levels(3, 9), padding_only_levels(4, 9)
    (1, 3, 3)
    """
    if padding < 0:
        raise DomainError("The padding cannot be negative.")
    return min(total, (padding + 1).bit_length())
