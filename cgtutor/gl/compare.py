"""Show what a real OpenGL driver does with an exercise, beside the answer key (``cgtutor gl``).

For an instructor in class: the triangle of a ``shading-count`` exercise rasterized by the
driver, the texture coordinates a ``texcoord`` exercise asks for as the driver interpolates
them, the texels a ``wrap`` exercise reaches under every wrap mode, the mip-map levels that
``glGenerateMipmap`` builds for a ``mipmap`` exercise (float and 8-bit), the level of detail and
the levels the driver reads for a ``lod`` exercise. Everything runs through
:mod:`cgtutor.gl.render` (Mesa llvmpipe, headless); where OpenGL leaves a choice to the
implementation (the mip-map filter, clipping at the viewport border), the notes say so.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from cgtutor.errors import CgtutorError
from cgtutor.kinds.base import Figure, tr

#: Mesa llvmpipe snaps vertices to this sub-pixel grid (REFERENCE.md §3).
SUBPIXEL = 256


@dataclass
class GLComparison:
    """Rows of (what, answer key, OpenGL, agree), figures and notes."""

    renderer: str
    rows: list[tuple[str, str, str, bool]] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def agree(self) -> bool:
        return all(r[3] for r in self.rows)


def _frac(v: Any) -> Fraction:
    from cgtutor.kinds.fields import exact

    return exact(v)


def _mask_rows(mask: np.ndarray) -> list[list[bool]]:
    return [[bool(v) for v in row] for row in mask[::-1]]  # top row first


def _shading(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.render import render_coverage
    from cgtutor.math.shading import coverage

    tri = [tuple(_frac(c) for c in v) for v in params["triangle"]]
    w, h = (int(x) for x in params["viewport"])
    key = coverage(tri, w, h)
    gl = render_coverage([[float(c) for c in v] for v in tri], w, h)
    diff = int(np.count_nonzero(key.mask != gl))
    out.rows.append(
        (
            tr(lang, de="bedeckte Pixel", en="covered pixels"),
            str(key.count),
            str(int(gl.sum())),
            diff == 0,
        )
    )
    out.figures.append(
        Figure(
            "mask", {"mask": _mask_rows(key.mask)}, tr(lang, de="Antwortschlüssel", en="answer key")
        )
    )
    out.figures.append(Figure("mask", {"mask": _mask_rows(gl)}, "OpenGL"))
    if any((c * SUBPIXEL).denominator != 1 for v in tri for c in v):
        out.notes.append(
            tr(
                lang,
                de="Die Ecken liegen nicht auf dem 1/256-Raster: der Treiber rundet sie zuerst.",
                en="The corners are not on the 1/256 grid: the driver snaps them first.",
            )
        )
    if any(c < 0 or c > lim for v in tri for c, lim in zip(v, (w, h), strict=True)):
        out.notes.append(
            tr(
                lang,
                de="Das Dreieck ragt aus dem Viewport: der Treiber clippt es, die neuen Ecken "
                "werden gerundet (bis 1/512 Pixel).",
                en="The triangle leaves the viewport: the driver clips it and snaps the new "
                "corners (up to 1/512 pixel).",
            )
        )


def _texcoord(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.render import render_texcoords
    from cgtutor.math.texture import texcoord_at

    a, b, c = ([_frac(x) for x in v] for v in params["triangle"])
    uva, uvb, uvc = ([_frac(x) for x in v] for v in params["uv"])
    x = [_frac(v) for v in params["point"]]
    res = texcoord_at(a, b, c, uva, uvb, uvc, x, exact=True)
    if not res.inside or res.on_edge:
        out.notes.append(
            tr(
                lang,
                de="Der Punkt liegt nicht im Innern: der Treiber erzeugt dort kein Fragment.",
                en="The point is not inside: the driver makes no fragment there.",
            )
        )
        return
    # Move the triangle so that x lands on a pixel centre (noperspective interpolation is
    # affine, so a translation does not change the interpolated value).
    lo = [min(v[k] for v in (a, b, c)) for k in (0, 1)]
    shift = [Fraction(1, 2) - (x[k] - math.floor(x[k])) + 2 - math.floor(lo[k]) for k in (0, 1)]
    moved = [[float(v[k] + shift[k]) for k in (0, 1)] for v in (a, b, c)]
    px = [int(math.floor(x[k] + shift[k])) for k in (0, 1)]
    size = [int(math.ceil(max(v[k] for v in (a, b, c)) + shift[k])) + 2 for k in (0, 1)]
    img = render_texcoords(
        moved[0],
        moved[1],
        moved[2],
        [float(v) for v in uva],
        [float(v) for v in uvb],
        [float(v) for v in uvc],
        size[0],
        size[1],
    )
    if not img.mask[px[1], px[0]]:
        out.notes.append("OpenGL made no fragment at x.")
        return
    got = img.uv[px[1], px[0]]
    for name, key, val in (("u", res.uv[0], got[0]), ("v", res.uv[1], got[1])):
        ok = abs(float(key) - float(val)) <= 1e-5 * (1 + abs(float(key)))
        out.rows.append((name, f"{key} ≈ {float(key):.6f}", f"{float(val):.6f}", ok))
    out.notes.append(
        tr(
            lang,
            de="Der Treiber interpoliert in float32: Abweichungen in der 7. Stelle sind Rundung.",
            en="The driver interpolates in float32: differences in the 7th digit are rounding.",
        )
    )


def _wrap(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.render import sample_texture
    from cgtutor.math.texture import BORDER, Wrap, nearest_texel_exact

    w = int(params["width"])
    coords = [_frac(s) for s in params["coords"]]
    tex = np.arange(w, dtype=np.float32).reshape(1, w)
    s = np.array([float(v) for v in coords], dtype=np.float64)
    t = np.full_like(s, 0.5)
    for mode in params["modes"]:
        got = sample_texture(
            tex,
            s,
            t,
            wrap_s=mode,
            wrap_t="GL_CLAMP_TO_EDGE",
            filter="GL_NEAREST",
            border_color=(-1.0, -1.0, -1.0, -1.0),
        )
        for sv, g in zip(coords, np.ravel(got), strict=True):
            key = nearest_texel_exact(sv, w, Wrap(mode))
            gl_idx = int(round(float(g)))
            out.rows.append(
                (
                    f"{mode} s={float(sv):g}",
                    _texel_text(key),
                    _texel_text(gl_idx),
                    (key == BORDER and gl_idx == -1) or key == gl_idx,
                )
            )
    out.notes.append(
        tr(
            lang,
            de="Der Treiber rechnet in float32: s wird vorher auf float32 gerundet (REFERENCE §5).",
            en="The driver computes in float32: s is rounded to float32 first (REFERENCE §5).",
        )
    )


def _texel_text(i: int) -> str:
    return "border" if i < 0 else str(i)


def _mipmap(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.render import generate_mipmaps
    from cgtutor.math.mipmap import mesa_u8_pyramid, pyramid

    channel = params["channel"]
    key = pyramid(channel)
    model = mesa_u8_pyramid(np.array(channel, dtype=np.uint8))
    f32 = generate_mipmaps(np.array(channel, dtype=np.float32), dtype="f4")
    u8 = generate_mipmaps(np.array(channel, dtype=np.uint8), dtype="u1")
    for d in range(1, len(key)):
        exact = [v for row in key[d] for v in row]
        got_f = [float(v) for v in np.ravel(f32[d])]
        got_b = [int(v) for v in np.ravel(u8[d])]
        want_b = [int(v) for v in np.ravel(model[d])]
        out.rows.append(
            (
                tr(lang, de=f"Stufe {d} (float)", en=f"level {d} (float)"),
                " ".join(str(v) for v in exact),
                " ".join(f"{v:g}" for v in got_f),
                [float(v) for v in exact] == got_f,
            )
        )
        out.rows.append(
            (
                tr(lang, de=f"Stufe {d} (8 Bit, Rundungsmodell)", en=f"level {d} (8-bit, model)"),
                " ".join(str(v) for v in want_b),
                " ".join(str(v) for v in got_b),
                want_b == got_b,
            )
        )
    out.notes.append(
        tr(
            lang,
            de='OpenGL überlässt den Filter von glGenerateMipmap der Implementierung ("a box '
            'filter is recommended"): die 8-Bit-Stufen weichen vom Schlüssel ab; ihre Zeile '
            "vergleicht das Rundungsmodell aus REFERENCE.md §6 mit dem Treiber.",
            en="OpenGL leaves glGenerateMipmap's filter to the implementation (\"a box filter is "
            'recommended"): the 8-bit levels differ from the key; their row holds the rounding '
            "model of REFERENCE.md §6 against the driver.",
        )
    )


#: Mesa llvmpipe computes λ with an approximate log2: measured within 0.043 of log2 ρ on the
#: generated ``lod`` exercises and the edge cases of tests/test_gl.py.
MESA_LOD_TOLERANCE = 0.05


def _lod(params: Mapping[str, Any], lang: str, out: GLComparison) -> None:
    from cgtutor.gl.render import render_lod
    from cgtutor.kinds.lod import KIND

    rho, lam, d, d1, d2, w = KIND.expected(params).values
    (tw, th), quad = params["texture"], params["quad"]
    rep = tuple(float(_frac(v)) for v in params.get("repeat", (1, 1)))
    gl = render_lod((int(tw), int(th)), (int(quad[0]), int(quad[1])), (rep[0], rep[1]))
    blend = float(d1) + float(w)
    out.rows += [
        ("λ", f"{float(lam):.4f}", f"{gl.lod:.4f}", abs(gl.lod - float(lam)) <= MESA_LOD_TOLERANCE),
        (tr(lang, de="Stufe (GL_LINEAR_MIPMAP_NEAREST)", en="level (GL_LINEAR_MIPMAP_NEAREST)"),
         str(int(d)), f"{gl.nearest_level:g}", gl.nearest_level == float(d)),
        (tr(lang, de="d₁ + w (GL_LINEAR_MIPMAP_LINEAR)", en="d₁ + w (GL_LINEAR_MIPMAP_LINEAR)"),
         f"{blend:.4f}", f"{gl.linear_value:.4f}",
         abs(gl.linear_value - blend) <= MESA_LOD_TOLERANCE),
    ]  # fmt: skip
    out.notes.append(
        tr(
            lang,
            de="Jede Stufe der Textur hält ihre Nummer als Wert: gelesen wird also die Stufe "
            "(MIPMAP_NEAREST) bzw. d₁ + w (MIPMAP_LINEAR); λ liefert textureQueryLod. llvmpipe "
            f"rechnet log₂ genähert (bis {MESA_LOD_TOLERANCE} neben log₂ ρ); der Schlüssel "
            "folgt der Formel der Spezifikation.",
            en="Each level of the texture holds its number as its value, so the lookup reads "
            "the level (MIPMAP_NEAREST) or d₁ + w (MIPMAP_LINEAR); textureQueryLod gives λ. "
            f"llvmpipe approximates log₂ (within {MESA_LOD_TOLERANCE} of log₂ ρ); the key "
            "follows the specification's formula.",
        )
    )


_COMPARERS: dict[str, Callable[[Mapping[str, Any], str, GLComparison], None]] = {
    "shading-count": _shading,
    "texcoord": _texcoord,
    "wrap": _wrap,
    "mipmap": _mipmap,
    "lod": _lod,
}


def supported_kinds() -> list[str]:
    return list(_COMPARERS)


def compare(kind: str, params: Mapping[str, Any], lang: str = "de") -> GLComparison:
    """Render the exercise with the local OpenGL driver and compare with the answer key."""
    if kind not in _COMPARERS:
        raise CgtutorError(
            f"'cgtutor gl' shows kinds {', '.join(_COMPARERS)}; {kind!r} has no GPU picture"
        )
    from cgtutor.gl.render import GLUnavailableError, gl_available, gl_renderer

    ok, why = gl_available()
    if not ok:
        raise GLUnavailableError(why)
    out = GLComparison(renderer=gl_renderer())
    _COMPARERS[kind](params, lang, out)
    return out
