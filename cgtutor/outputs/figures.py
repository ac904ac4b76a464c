"""The figure model every export draws: a figure's text form (rows of cells, its notes) and
its picture (a small display list of rectangles, lines, dots and labels), written as SVG
(:func:`svg`: Moodle's embedded files, the files beside Markdown) or TikZ
(:func:`cgtutor.outputs.latex.tikz`). The terminal keeps its text figures
(:mod:`cgtutor.cli.render`).

A kind describes what it shows in :class:`~cgtutor.kinds.base.Figure` data; the picture
follows from the data alone:

- ``colors``: a texture or an image, cells coloured and labelled, with a legend of the
  colours' codes;
- ``mask`` with ``data["triangle"]``: the triangle on its pixel grid, each pixel's centre a
  dot, pixel (0, 0) at the bottom left (marked pixels shaded);
- ``grid`` with ``data["picture"] == "pyramid"``: a mip-map's level 0 (its grey values, its
  rows labelled with their index j) and the smaller levels beside it, each half the size;
- ``table`` with ``data["scene"]``: the point x, its normal n, the lights and the observer in
  an oblique view;
- ``table`` with ``data["picture"] == "cube"``: the cube map's six faces unfolded as a cross;
- ``table`` with ``data["picture"] == "texture"``: a grey-value texture (rows ``[j, τ…]``, top
  row first, under a header ``[…, i…]``), each texel a grey cell labelled with its value as
  the table writes it, column indices i above, row indices j to the left.

A picture is drawn from the statement's own data and shows nothing the statement does not
give (no answer, no marked result). Hand-written SVG: no picture library.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any
from xml.sax.saxutils import escape as _xml_escape

from cgtutor.answers import format_number
from cgtutor.errors import CgtutorError
from cgtutor.kinds.base import Figure, tr
from cgtutor.outputs.common import one_line
from cgtutor.records import Record

if TYPE_CHECKING:
    from pathlib import Path

# ---------------------------------------------------------------------------------------------
# the text form (Markdown, HTML, LaTeX tables)
# ---------------------------------------------------------------------------------------------


def num(x: Any, lang: str) -> str:
    """A figure's cell value as text (numbers in the language's notation)."""
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, int | float | Fraction):
        try:
            return format_number(x, None, lang)
        except ValueError:
            return str(x)
    return str(x)


def _rgb_text(c: Sequence[Any], lang: str) -> str:
    sep = "; " if lang == "de" else ", "
    return "(" + sep.join(num(x, lang) for x in c[:3]) + ")"


def bottom_up(fig: Figure) -> bool:
    """True for a figure whose rows are counted from the bottom (``data["origin"] ==
    "bottom-left"``: pixel rows by y, texel rows by t); its rows are still stored top row
    first."""
    return fig.data.get("origin") == "bottom-left"


def row_labels(fig: Figure, n_rows: int) -> list[str]:
    """The label of each stored row (top row first): its index from the top, or for a
    :func:`bottom_up` figure its y (or t) index, 0 at the bottom. A figure that shows the top
    rows of a larger grid (``data["truncated"]``: its ``size`` and the rows ``shown``) labels
    them by the grid's own indices and the row after them "…"."""
    cut = fig.data.get("truncated")
    if isinstance(cut, Mapping) and bottom_up(fig):
        total, shown = int(cut["size"][1]), int(cut["shown"])
        return [str(total - 1 - i) if i < shown else "…" for i in range(n_rows)]
    if bottom_up(fig):
        return [str(n_rows - 1 - i) for i in range(n_rows)]
    return [str(i) for i in range(n_rows)]


#: Mask cells: (set, marked) → symbol.
MASK_SYMBOLS = {(True, False): "■", (False, False): "·", (True, True): "(■)", (False, True): "(·)"}


def mask_marked_symbols(fig: Figure, symbols: dict[tuple[bool, bool], str]) -> list[str]:
    """The symbols the marked cells of a mask figure show, in a fixed order (for a legend
    that says what the cells show)."""
    mask = fig.data["mask"]
    used = {bool(mask[i][j]) for i, j in (tuple(m) for m in fig.data.get("marks", ()))
            if 0 <= i < len(mask) and 0 <= j < len(mask[i])}  # fmt: skip
    return [symbols[(v, True)] for v in (True, False) if v in used]


def figure_notes(fig: Figure, lang: str, symbols: Sequence[str] = ()) -> list[str]:
    """The lines under a figure: where row 0 is, and what the marked cells' symbols mean
    (``symbols``: as the format draws them, :func:`mask_marked_symbols`)."""
    notes = []
    if bottom_up(fig):
        notes.append(
            tr(
                lang,
                de="Zeile 0 unten, Spalte 0 links",
                en="row 0 at the bottom, column 0 at the left",
            )
        )
    if symbols:
        what = tr(lang, de="markierte Pixel", en="marked pixels")
        notes.append(f"{', '.join(symbols)} = {what}")
    return notes


def figure_rows(fig: Figure, lang: str) -> tuple[list[str], list[list[str]]]:
    """A figure as a header and rows of plain cell texts (Markdown, HTML and LaTeX tables);
    the first column of a grid, colour or mask figure holds the row labels
    (:func:`row_labels`)."""
    if fig.type == "table":
        return [str(h) for h in fig.data["header"]], [
            [str(x) for x in row] for row in fig.data["rows"]
        ]
    if fig.type == "grid":
        cells = fig.data["cells"]
        width = max((len(r) for r in cells), default=0)
        labels = row_labels(fig, len(cells))
        return [""] + [str(j) for j in range(width)], [
            [labels[i]] + ["" if v is None else num(v, lang) for v in row]
            for i, row in enumerate(cells)
        ]
    if fig.type == "colors":
        cells = fig.data["cells"]
        names = fig.data.get("labels")
        width = max((len(r) for r in cells), default=0)
        labels = row_labels(fig, len(cells))
        rows = []
        for i, row in enumerate(cells):
            out = [labels[i]]
            for j, col in enumerate(row):
                lab = names[i][j] if names else ""
                out.append(f"{lab} {_rgb_text(col, lang)}".strip())
            rows.append(out)
        return [""] + [str(j) for j in range(width)], rows
    if fig.type == "mask":
        mask = fig.data["mask"]
        marks = {tuple(m) for m in fig.data.get("marks", ())}
        width = max((len(r) for r in mask), default=0)
        labels = row_labels(fig, len(mask))
        rows = []
        for i, row in enumerate(mask):
            out = [labels[i]]
            for j, v in enumerate(row):
                out.append(MASK_SYMBOLS[(bool(v), (i, j) in marks)])
            rows.append(out)
        return [""] + [str(j) for j in range(width)], rows
    return ["data"], [[json.dumps(dict(fig.data), ensure_ascii=False, default=str)]]


class FigureTooLargeError(CgtutorError):
    """A figure that shows only part of its data (a mip-map's level 0 beyond 16 × 16
    texels): a handout with it could not be solved."""


def require_whole(figures: Sequence[Figure], exercise: str) -> None:
    """Refuse a handout of an exercise whose figure shows only part of what the exercise
    needs (``data["truncated"]``), naming the exercise and what fits.

    Raises
    ------
    FigureTooLargeError
        For the first such figure.
    """
    for fig in figures:
        cut = fig.data.get("truncated")
        if isinstance(cut, Mapping):
            w, h = (int(x) for x in cut.get("size", (0, 0)))
            k = int(cut.get("shown", 0))
            raise FigureTooLargeError(
                f"Exercise {one_line(exercise)!r}: its texture is {w}×{h} texels, more than a "
                f"handout or a learning platform shows ({k}×{k}), so a student could not solve "
                f"it from what they receive. Use a texture of at most {k}×{k} texels for "
                "handouts; the terminal ('cgtutor practice', 'cgtutor solve') takes any size."
            ).with_german(
                f"Aufgabe „{one_line(exercise)}“: Die Textur hat {w}×{h} Texel, mehr als ein "
                f"Aufgabenblatt oder eine Lernplattform zeigt ({k}×{k}); aus dem, was sie "
                f"erhalten, könnten Studierende sie nicht lösen. Verwenden Sie für Aufgabenblätter "
                f"eine Textur von höchstens {k}×{k} Texeln; im Terminal („cgtutor practice“, "
                "„cgtutor solve“) ist jede Größe möglich."
            )


# ---------------------------------------------------------------------------------------------
# the picture: a display list
# ---------------------------------------------------------------------------------------------

RGB = tuple[float, float, float]
BLACK: RGB = (0.0, 0.0, 0.0)
GREY: RGB = (0.55, 0.55, 0.55)
LIGHT: RGB = (0.85, 0.85, 0.85)
BLUE: RGB = (0.1, 0.3, 0.8)
ORANGE: RGB = (0.85, 0.45, 0.0)
GREEN: RGB = (0.0, 0.55, 0.25)


class Rect(Record):
    x: float
    y: float
    w: float
    h: float
    fill: RGB | None = None
    stroke: RGB | None = BLACK


class Line(Record):
    """A line (``arrow``: with a head at its end)."""

    x1: float
    y1: float
    x2: float
    y2: float
    color: RGB = BLACK
    arrow: bool = False
    width: float = 1.0


class Poly(Record):
    """A closed polygon (outline only)."""

    points: tuple[tuple[float, float], ...]
    color: RGB = BLACK
    width: float = 1.5


class Dot(Record):
    x: float
    y: float
    r: float
    color: RGB = BLACK


class Label(Record):
    """A text at (x, y): ``anchor`` ``start``, ``middle`` or ``end``; y is its baseline."""

    x: float
    y: float
    text: str
    size: float = 9.0
    anchor: str = "middle"
    color: RGB = BLACK


Shape = Rect | Line | Poly | Dot | Label


class Drawing(Record):
    """A picture: its size (units: 1 = 1/96 inch in SVG, 0.25 mm in TikZ; y grows
    downwards), its shapes in drawing order, and its description (the ``alt`` text)."""

    width: float
    height: float
    shapes: tuple[Shape, ...]
    title: str = ""


def picture(fig: Figure, lang: str) -> Drawing | None:
    """The picture of a figure (see the module docstring), or None for a figure that is
    text only (a table of values)."""
    data = fig.data
    try:
        if fig.type == "colors":
            return _colors(fig, lang)
        if fig.type == "mask" and "triangle" in data:
            return _pixel_grid(fig, lang)
        if fig.type == "grid" and data.get("picture") == "pyramid":
            return _pyramid(fig, lang)
        if fig.type == "table" and "scene" in data:
            return _scene(fig, lang)
        if fig.type == "table" and data.get("picture") == "cube":
            return _cube_cross(fig, lang)
        if fig.type == "table" and data.get("picture") == "texture":
            return _grey_texture(fig, lang)
    except (KeyError, TypeError, ValueError, IndexError):  # data a picture cannot be drawn from
        return None
    return None


def _text_colour(c: Sequence[float]) -> RGB:
    r, g, b = (float(x) for x in c[:3])
    return BLACK if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else (1.0, 1.0, 1.0)


def _clamp(c: Sequence[Any]) -> RGB:
    r, g, b = (max(0.0, min(1.0, float(x))) for x in c[:3])
    return (r, g, b)


CELL = 28.0
MARGIN = 24.0


def _colors(fig: Figure, lang: str) -> Drawing:
    cells = fig.data["cells"]
    labels = fig.data.get("labels")
    rows, cols = len(cells), max(len(r) for r in cells)
    names = row_labels(fig, rows)
    shapes: list[Shape] = []
    for i, row in enumerate(cells):
        y = MARGIN + i * CELL
        shapes.append(Label(MARGIN - 6, y + CELL / 2 + 3, names[i], 8, "end"))
        for j, c in enumerate(row):
            x = MARGIN + j * CELL
            shapes.append(Rect(x, y, CELL, CELL, _clamp(c), GREY))
            lab = str(labels[i][j]).strip() if labels else ""
            if lab:
                shapes.append(
                    Label(x + CELL / 2, y + CELL / 2 + 3, lab, 8, "middle", _text_colour(_clamp(c)))
                )
    for j in range(cols):
        shapes.append(Label(MARGIN + j * CELL + CELL / 2, MARGIN - 6, str(j), 8))
    height = MARGIN + rows * CELL + 8
    legend: dict[str, RGB] = {}
    if labels:
        for i, row in enumerate(cells):
            for j, c in enumerate(row):
                lab = str(labels[i][j]).strip()
                if lab:
                    legend.setdefault(lab, _clamp(c))
    x = MARGIN
    for lab, c in legend.items():  # the legend: each code beside its colour
        if x + 60 > MARGIN + max(cols * CELL, 240):
            x, height = MARGIN, height + 18
        shapes.append(Rect(x, height, 12, 12, c, GREY))
        shapes.append(Label(x + 16, height + 10, lab, 8, "start"))
        x += 60
    height += 18 if legend else 0
    width = MARGIN + max(cols * CELL, 240 if legend else 0) + 8
    return Drawing(width, height + 4, tuple(shapes), fig.caption)


def _grey_value(text: str) -> float:
    """The number a table cell writes (``12,5``, ``-3``, ``1/3``; a decimal comma or point)."""
    t = text.strip().replace("−", "-").replace(",", ".")
    return float(Fraction(t))


def _grey_texture(fig: Figure, lang: str) -> Drawing:
    """A grey-value texture: the cells shaded by value (0 black … 255 white; a float texture
    outside 0..255 by its own range), each labelled with the table's text of its value."""
    header = [str(h) for h in fig.data["header"]]
    rows = [[str(c) for c in r] for r in fig.data["rows"]]
    values = [[_grey_value(c) for c in r[1:]] for r in rows]
    flat = [v for r in values for v in r]
    lo, hi = min(0.0, *flat), max(255.0, *flat)
    cols = max(len(r) for r in values)
    size = max(18.0, min(40.0, 448.0 / max(cols, 1)))
    shapes: list[Shape] = []
    for i, r in enumerate(rows):
        y = MARGIN + i * size
        shapes.append(Label(MARGIN - 6, y + size / 2 + 3, r[0], 8, "end"))
        for j, text in enumerate(r[1:]):
            g = (values[i][j] - lo) / (hi - lo)
            fill = (g, g, g)
            x = MARGIN + j * size
            shapes.append(Rect(x, y, size, size, fill, GREY))
            font = min(8.0, size / max(2.6, 0.62 * len(text)))
            shapes.append(
                Label(x + size / 2, y + size / 2 + 3, text, font, "middle", _text_colour(fill))
            )
    for j, h in enumerate(header[1 : cols + 1]):
        shapes.append(Label(MARGIN + j * size + size / 2, MARGIN - 6, h, 8))
    shapes.append(Label(MARGIN - 6, MARGIN - 6, header[0].replace(" ", ""), 7, "end"))
    return Drawing(MARGIN + cols * size + 8, MARGIN + len(rows) * size + 8, tuple(shapes),
                   fig.caption)  # fmt: skip


def _pixel_grid(fig: Figure, lang: str) -> Drawing:
    """The viewport's pixels (y up), their centres, the triangle; marked pixels shaded."""
    mask = fig.data["mask"]
    h, w = len(mask), max(len(r) for r in mask)
    size = max(10.0, min(CELL, 420.0 / max(w, h)))
    ox, oy = MARGIN, MARGIN

    def at(x: float, y: float) -> tuple[float, float]:  # pixel coordinates → drawing
        return ox + x * size, oy + (h - y) * size

    marks = {tuple(m) for m in fig.data.get("marks", ())}
    shapes: list[Shape] = []
    for i in range(h):
        for j in range(w):
            fill = LIGHT if (i, j) in marks else None
            x, y = at(j, h - 1 - i + 1)
            shapes.append(Rect(x, y, size, size, fill, GREY))
    for i in range(h):
        for j in range(w):
            shapes.append(Dot(*at(j + 0.5, i + 0.5), max(1.2, size / 14), GREY))
    for j in range(w):
        shapes.append(Label(*_shift(at(j + 0.5, 0), 0, 12), str(j), 7))
    for i in range(h):
        shapes.append(Label(*_shift(at(0, i + 0.5), -5, 3), str(i), 7, "end"))
    tri = [(float(p[0]), float(p[1])) for p in fig.data["triangle"]]
    shapes.append(Poly(tuple(at(x, y) for x, y in tri), BLUE, 1.6))
    for k, (x, y) in enumerate(tri):
        shapes.append(Dot(*at(x, y), 2.5, BLUE))
        shapes.append(
            Label(*_shift(at(x, y), 6, -5), "abc"[k] if len(tri) == 3 else str(k), 9, "start", BLUE)
        )
    width, height = at(w, 0)
    return Drawing(width + MARGIN, height + MARGIN, tuple(shapes), fig.caption)


def _shift(p: tuple[float, float], dx: float, dy: float) -> tuple[float, float]:
    return p[0] + dx, p[1] + dy


def _pyramid(fig: Figure, lang: str) -> Drawing:
    """Level 0 with its grey values, then each smaller level (empty, to be filled) beside,
    half the size, down to 1 × 1."""
    cells = fig.data["cells"]
    n = len(cells)
    size = max(9.0, min(CELL, 448.0 / n))
    shapes: list[Shape] = []
    x = MARGIN
    level, m = 0, n
    names = row_labels(fig, n)
    for i in range(n):  # level 0's rows labelled with their index j (0 at the bottom)
        shapes.append(Label(MARGIN - 6, MARGIN + i * size + size / 2 + 3, names[i], 8, "end"))
    while m >= 1:
        s = size  # every level's texels drawn the same size: the pyramid shrinks by halves
        for i in range(m):
            for j in range(m):
                fill: RGB | None = None
                if level == 0:
                    v = cells[i][j]
                    if isinstance(v, int | float) and not isinstance(v, bool):
                        g = max(0.0, min(1.0, float(v) / 255))
                        fill = (g, g, g)
                shapes.append(Rect(x + j * s, MARGIN + i * s, s, s, fill, GREY))
                if level == 0 and fill is not None and s >= 16:
                    shapes.append(
                        Label(
                            x + j * s + s / 2,
                            MARGIN + i * s + s / 2 + 3,
                            str(cells[i][j]),
                            min(8, s / 2.6),
                            "middle",
                            _text_colour(fill),
                        )
                    )
        word = tr(lang, de="Stufe", en="level")
        shapes.append(Label(x + m * s / 2, MARGIN - 6, f"{word} {level}", 8))
        x += m * s + 16
        if m == 1:
            break
        m, level = m // 2, level + 1
    return Drawing(x + MARGIN - 16, MARGIN + n * size + 12, tuple(shapes), fig.caption)


def _vec(v: Sequence[Any]) -> tuple[float, float, float]:
    a, b, c = (float(x) for x in v[:3])
    return a, b, c


def _scene(fig: Figure, lang: str) -> Drawing:
    """An oblique view (x right, y up, z towards the viewer at 45°, halved): the point x, its
    normal n (an arrow of fixed length), each light and the observer with a line to x."""
    sc = fig.data["scene"]
    pts: list[tuple[str, tuple[float, float, float], RGB]] = [("x", _vec(sc["point"]), BLACK)]
    for k, light in enumerate(sc.get("lights", ()), 1):
        name = (
            tr(lang, de=f"Licht {k}", en=f"light {k}")
            if len(sc["lights"]) > 1
            else tr(lang, de="Licht", en="light")
        )
        pts.append((name, _vec(light), ORANGE))
    if sc.get("observer") is not None:
        pts.append((tr(lang, de="Auge", en="eye"), _vec(sc["observer"]), GREEN))
    p0 = pts[0][1]
    nx, ny, nz = _vec(sc["normal"])
    nlen = math.sqrt(nx * nx + ny * ny + nz * nz) or 1.0
    span = max(max(abs(q[1][k] - p0[k]) for q in pts for k in range(3)), 1e-9)
    tip = tuple(p0[k] + (nx, ny, nz)[k] / nlen * span * 0.8 for k in range(3))

    def proj(v: Sequence[float]) -> tuple[float, float]:
        d = 0.5 * math.sqrt(0.5)
        return v[0] - d * v[2], -(v[1] - d * v[2])

    flat = [proj(q[1]) for q in pts] + [proj(tip)]
    xs, ys = [p[0] for p in flat], [p[1] for p in flat]
    scale = 300.0 / max(max(xs) - min(xs), max(ys) - min(ys), 1e-9)

    def at(v: Sequence[float]) -> tuple[float, float]:
        u, w = proj(v)
        return MARGIN + 40 + (u - min(xs)) * scale, MARGIN + 10 + (w - min(ys)) * scale

    shapes: list[Shape] = []
    x0 = at(p0)
    for _, v, col in pts[1:]:
        shapes.append(Line(*at(v), *x0, col, True, 1.2))  # towards x: the light's direction
    shapes.append(Line(*x0, *at(tip), BLUE, True, 2.0))
    shapes.append(Label(*_shift(at(tip), 6, -4), "n", 10, "start", BLUE))
    for name, v, col in pts:
        shapes.append(Dot(*at(v), 3.5, col))
        shapes.append(Label(*_shift(at(v), 6, 12), name, 9, "start", col))
    ax = (MARGIN, MARGIN + 10 + 300 + 20)  # the axes, bottom left
    for name, d in (("x", (24.0, 0.0)), ("y", (0.0, -24.0)), ("z", (-12.0, 12.0))):
        shapes.append(Line(ax[0] + 14, ax[1], ax[0] + 14 + d[0], ax[1] + d[1], GREY, True))
        shapes.append(
            Label(ax[0] + 14 + d[0] * 1.35, ax[1] + d[1] * 1.35 + 3, name, 8, "middle", GREY)
        )
    return Drawing(MARGIN + 40 + 300 + 90, ax[1] + 28, tuple(shapes), fig.caption)


#: The unfolded cube: face → (column, row) in a 4 × 3 cross (+Y above, −Y below +Z).
CROSS = {"+Y": (1, 0), "-X": (0, 1), "+Z": (1, 1), "+X": (2, 1), "-Z": (3, 1), "-Y": (1, 2)}


def _cube_cross(fig: Figure, lang: str) -> Drawing:
    """The six faces as an unfolded cross, each with its name and its row of OpenGL's table
    (sc, tc, ma) when the figure holds it."""
    rows = {str(r[0]).replace("−", "-"): r for r in fig.data.get("rows", ())}
    s = 96.0
    shapes: list[Shape] = []
    for face, (c, r) in CROSS.items():
        x, y = MARGIN + c * s, MARGIN + r * s
        shapes.append(Rect(x, y, s, s, (0.93, 0.95, 1.0), BLACK))
        shapes.append(Label(x + s / 2, y + s / 2 - 8, face.replace("-", "−"), 14))
        row = rows.get(face)
        if row is not None and len(row) >= 4:
            shapes.append(Label(x + s / 2, y + s / 2 + 12, f"sc = {row[1]}", 8))
            shapes.append(Label(x + s / 2, y + s / 2 + 24, f"tc = {row[2]}", 8))
            shapes.append(Label(x + s / 2, y + s / 2 + 36, f"ma = {row[3]}", 8))
    return Drawing(MARGIN * 2 + 4 * s, MARGIN * 2 + 3 * s, tuple(shapes), fig.caption)


# ---------------------------------------------------------------------------------------------
# SVG
# ---------------------------------------------------------------------------------------------


def _svg_rgb(c: RGB) -> str:
    try:
        return _RGB_TEXT[tuple(c)]  # a texture's picture repeats its few colours
    except KeyError:
        pass
    r, g, b = (max(0, min(255, round(x * 255))) for x in c)
    if len(_RGB_TEXT) >= 4096:
        _RGB_TEXT.clear()
    text = _RGB_TEXT[tuple(c)] = f"#{r:02x}{g:02x}{b:02x}"
    return text


_RGB_TEXT: dict[tuple[float, ...], str] = {}


def _f(x: float) -> str:
    return f"{x:.2f}".rstrip("0").rstrip(".")


def svg(d: Drawing) -> str:
    """The drawing as a standalone SVG 1.1 file (text as ``<text>``, arrows with a marker)."""
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{_f(d.width)}" '
        f'height="{_f(d.height)}" viewBox="0 0 {_f(d.width)} {_f(d.height)}" '
        'font-family="DejaVu Sans, Helvetica, Arial, sans-serif">',
    ]
    if d.title:
        out.append(f"<title>{_xml_escape(d.title)}</title>")
    colours = sorted({s.color for s in d.shapes if isinstance(s, Line) and s.arrow})
    if colours:
        out.append("<defs>")
        for c in colours:
            out.append(
                f'<marker id="a{_svg_rgb(c)[1:]}" viewBox="0 0 10 10" refX="9" refY="5" '
                'markerWidth="7" markerHeight="7" orient="auto-start-reverse">'
                f'<path d="M0,0 L10,5 L0,10 z" fill="{_svg_rgb(c)}"/></marker>'
            )
        out.append("</defs>")
    out.append('<rect x="0" y="0" width="100%" height="100%" fill="#ffffff"/>')
    for s in d.shapes:
        if isinstance(s, Rect):
            fill = _svg_rgb(s.fill) if s.fill is not None else "none"
            stroke = _svg_rgb(s.stroke) if s.stroke is not None else "none"
            out.append(
                f'<rect x="{_f(s.x)}" y="{_f(s.y)}" width="{_f(s.w)}" height="{_f(s.h)}" '
                f'fill="{fill}" stroke="{stroke}" stroke-width="0.8"/>'
            )
        elif isinstance(s, Line):
            head = f' marker-end="url(#a{_svg_rgb(s.color)[1:]})"' if s.arrow else ""
            out.append(
                f'<line x1="{_f(s.x1)}" y1="{_f(s.y1)}" x2="{_f(s.x2)}" y2="{_f(s.y2)}" '
                f'stroke="{_svg_rgb(s.color)}" stroke-width="{_f(s.width)}"{head}/>'
            )
        elif isinstance(s, Poly):
            pts = " ".join(f"{_f(x)},{_f(y)}" for x, y in s.points)
            out.append(
                f'<polygon points="{pts}" fill="none" stroke="{_svg_rgb(s.color)}" '
                f'stroke-width="{_f(s.width)}"/>'
            )
        elif isinstance(s, Dot):
            out.append(
                f'<circle cx="{_f(s.x)}" cy="{_f(s.y)}" r="{_f(s.r)}" fill="{_svg_rgb(s.color)}"/>'
            )
        else:
            out.append(
                f'<text x="{_f(s.x)}" y="{_f(s.y)}" font-size="{_f(s.size)}" '
                f'text-anchor="{s.anchor}" fill="{_svg_rgb(s.color)}">'
                f"{_xml_escape(s.text)}</text>"
            )
    out.append("</svg>")
    return "\n".join(out) + "\n"


def svg_name(d: Drawing) -> str:
    """A file name for the drawing's SVG, the same for the same picture:
    ``figure-<12 hex digits of its SHA-256>.svg``."""
    return _svg_file_name(svg(d))


def _svg_file_name(text: str) -> str:
    return "figure-" + hashlib.sha256(text.encode("utf-8")).hexdigest()[:12] + ".svg"


def _same_file(path: Path, data: bytes) -> bool:
    """True when ``path`` is a regular file (a symlink's target: one) holding ``data``."""
    import stat

    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode) or st.st_size != len(data):
            return False
        with open(path, "rb") as f:
            return f.read(len(data) + 1) == data
    except OSError:
        return False


class Pictures:
    """The picture files an export writes (name → SVG text), collected while it renders
    (:meth:`add` returns the name to link to)."""

    def __init__(self) -> None:
        self.files: dict[str, str] = {}

    def add(self, d: Drawing) -> str:
        text = svg(d)
        name = _svg_file_name(text)
        self.files.setdefault(name, text)
        return name

    def write(self, folder: Path) -> None:
        """Write the pictures into ``folder`` as one set of files (synced, then put in place
        together: :class:`~cgtutor.fsutil.FileSet`). A picture whose file is there already,
        a regular file with the same bytes (its name is its content's hash: an export
        written before), is left as it is."""
        from cgtutor.fsutil import FileSet

        with FileSet(overwrite=True) as fs:
            for name, text in self.files.items():
                path = folder / name
                if not _same_file(path, text.encode("utf-8")):
                    fs.write(path, text, make_parents=True)
            fs.commit()
