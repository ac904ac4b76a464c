"""LaTeX: statements, figures, sheets as a compilable document, and worked solutions."""

from __future__ import annotations

import functools
import io
import re
import shutil
import tempfile
import unicodedata
from collections.abc import Sequence
from typing import Any, TextIO

from cgtutor.kinds import get_kind
from cgtutor.kinds.base import Figure, Solution, tr
from cgtutor.outputs.common import (
    _lang_of,
    _sheet_name,
    _title,
    clean_text,
    identity_line,
    one_line,
    rendered_students,
    student_heading,
)
from cgtutor.outputs.figures import (
    Dot,
    Drawing,
    Line,
    Poly,
    Rect,
    figure_notes,
    figure_rows,
    mask_marked_symbols,
    num,
    picture,
    require_whole,
    row_labels,
)
from cgtutor.outputs.markdown import _answer_word
from cgtutor.sheets.sheet import Exercise, Sheet

# ---------------------------------------------------------------------------------------------
# LaTeX
# ---------------------------------------------------------------------------------------------

#: Characters beyond Latin-1 that pdflatex's utf8 input does not know everywhere, as TeX.
_TEX_CHARS: dict[str, str] = {
    "\u202f": r"\,",
    "\u2009": r"\,",
    "\u2007": r"\enspace{}",
    "\u2011": "-",
    "\u2010": "-",
    "\u2212": r"\ensuremath{-}",
    "\u2013": r"\textendash{}",
    "\u2014": r"\textemdash{}",
    "\u2018": "`",
    "\u2019": "'",
    "\u201a": r"\quotesinglbase{}",
    "\u201c": "``",
    "\u201d": "''",
    "\u201e": r"\quotedblbase{}",
    "\u2026": r"\ldots{}",
    "\u2022": r"\textbullet{}",
    "\u221a": r"\ensuremath{\surd}",
    "\u2264": r"\ensuremath{\le}",
    "\u2265": r"\ensuremath{\ge}",
    "\u2248": r"\ensuremath{\approx}",
    "\u2260": r"\ensuremath{\ne}",
    "\u21d4": r"\ensuremath{\Leftrightarrow}",
    "\u21d2": r"\ensuremath{\Rightarrow}",
    "\u2192": r"\ensuremath{\to}",
    "\u2190": r"\ensuremath{\leftarrow}",
    "\u2194": r"\ensuremath{\leftrightarrow}",
    "\u21a6": r"\ensuremath{\mapsto}",
    "\u230a": r"\ensuremath{\lfloor}",
    "\u230b": r"\ensuremath{\rfloor}",
    "\u2308": r"\ensuremath{\lceil}",
    "\u2309": r"\ensuremath{\rceil}",
    "\u22c5": r"\ensuremath{\cdot}",
    "\u2299": r"\ensuremath{\odot}",
    "\u2016": r"\ensuremath{\|}",
    "\u221e": r"\ensuremath{\infty}",
    "\u2208": r"\ensuremath{\in}",
    "\u2211": r"\ensuremath{\sum}",
    "\u220f": r"\ensuremath{\prod}",
    "\u2227": r"\ensuremath{\wedge}",
    "\u2228": r"\ensuremath{\vee}",
    "\u2261": r"\ensuremath{\equiv}",
    "\u2200": r"\ensuremath{\forall}",
    "\u2202": r"\ensuremath{\partial}",
    "\u2207": r"\ensuremath{\nabla}",
    "\u2032": r"\ensuremath{'}",
    "\u2033": r"\ensuremath{''}",
    "\u2116": "No.",
    "\u25a0": r"\ensuremath{\blacksquare}",
    "\u25a1": r"\ensuremath{\square}",
    "\u2713": r"\ensuremath{\checkmark}",
    "\u2717": r"\ensuremath{\times}",
    "\u00b7": r"\ensuremath{\cdot}",
    "\u00d7": r"\ensuremath{\times}",
    "\u00bd": r"\ensuremath{\tfrac12}",
    "\u00bc": r"\ensuremath{\tfrac14}",
    "\u00be": r"\ensuremath{\tfrac34}",
    "\u2153": r"\ensuremath{\tfrac13}",
    "\u2154": r"\ensuremath{\tfrac23}",
    "\u215b": r"\ensuremath{\tfrac18}",
    "\u00b2": r"\ensuremath{^2}",
    "\u00b3": r"\ensuremath{^3}",
    "\u00b9": r"\ensuremath{^1}",
    "\u2070": r"\ensuremath{^0}",
    "\u2074": r"\ensuremath{^4}",
    "\u207f": r"\ensuremath{^n}",
    "\u2080": r"\ensuremath{_0}",
    "\u2081": r"\ensuremath{_1}",
    "\u2082": r"\ensuremath{_2}",
    "\u2083": r"\ensuremath{_3}",
    "\u00b1": r"\ensuremath{\pm}",
    "\u00b0": r"\ensuremath{^\circ}",
}
#: Latin-1 characters that T1 + utf8 typeset in text mode (letters and common signs).
_LATIN1_TEXT = {chr(c) for c in range(0xC0, 0x100)} - {"\u00d7", "\u00f7"} | set("§«»¡¿£©®")
#: The letters beyond Latin-1 that pdflatex's utf8 input sets with T1 fonts (the code points
#: LaTeX's t1enc.dfu declares: Latin Extended-A and -B, Latin Extended Additional): Ayşe
#: Şahin, Łukasz, Dvořák, Gündoğan need no declaration and never print as a placeholder.
T1_LETTERS: tuple[tuple[int, int], ...] = (
    (0x0100, 0x0125), (0x0128, 0x0137), (0x0139, 0x013E), (0x0141, 0x0148), (0x014A, 0x0165),
    (0x0168, 0x017E), (0x01C4, 0x01D4), (0x01E2, 0x01E3), (0x01E6, 0x01EB), (0x01F0, 0x01F0),
    (0x01F4, 0x01F5), (0x0218, 0x021B), (0x0232, 0x0233), (0x0237, 0x0237), (0x1E02, 0x1E03),
    (0x1E0D, 0x1E0D), (0x1E1E, 0x1E21), (0x1E25, 0x1E25), (0x1E30, 0x1E31), (0x1E37, 0x1E37),
    (0x1E43, 0x1E43), (0x1E45, 0x1E45), (0x1E47, 0x1E47), (0x1E5B, 0x1E5B), (0x1E63, 0x1E63),
    (0x1E6D, 0x1E6D), (0x1E8E, 0x1E91), (0x1E9E, 0x1E9E), (0x1EF2, 0x1EF3),
)  # fmt: skip


def t1_letter(ch: str) -> bool:
    """True for a letter pdflatex sets from T1 fonts with utf8 input (:data:`T1_LETTERS`)."""
    c = ord(ch)
    return ch in _LATIN1_TEXT or any(a <= c <= b for a, b in T1_LETTERS)


#: Greek capitals that differ from Latin letters (LaTeX has a command for each).
_GREEK_CAPITALS = frozenset("gamma delta theta lambda xi pi sigma upsilon phi psi omega".split())


def _greek_tex(ch: str) -> str | None:
    name = unicodedata.name(ch, "")
    m = re.fullmatch(r"GREEK (SMALL|CAPITAL) LETTER ([A-Z]+)", name)
    if not m:
        return None
    word = {"lamda": "lambda"}.get(m.group(2).lower(), m.group(2).lower())
    if m.group(1) == "CAPITAL":
        if word in _GREEK_CAPITALS:
            return rf"\ensuremath{{\{word.capitalize()}}}"
        return None
    if word == "omicron":
        return "o"
    return rf"\ensuremath{{\{word}}}" if word != "o" else "o"


def unicode_declarations(text: str) -> list[str]:
    """``\\DeclareUnicodeCharacter`` lines for every character of ``text`` beyond ASCII that
    pdflatex's utf8 input would not typeset (explain's fragments keep Unicode in notes)."""
    out = []
    for ch in sorted(set(text)):
        if ord(ch) < 0x80 or (t1_letter(ch) and ch not in _TEX_CHARS):
            continue
        tex = _TEX_CHARS.get(ch) or _greek_tex(ch)
        if tex is None:
            if unicodedata.category(ch).startswith("Z"):
                tex = " "
            else:
                tex = rf"\ensuremath{{\langle}}U+{ord(ch):04X}\ensuremath{{\rangle}}"
        out.append(rf"\DeclareUnicodeCharacter{{{ord(ch):04X}}}{{{tex}}}")
    return out


def tex(text: str) -> str:
    """Escape a kind's text for LaTeX text mode (:func:`tex_escape`; each line a paragraph)."""
    return "\n\n".join(tex_escape(p) for p in text.split("\n"))


def tex_inline(text: str) -> str:
    """External text (a title, an id, a student id) for a heading or a line: on one line
    (:func:`~cgtutor.outputs.common.one_line`; a line break would end the argument), escaped."""
    return tex_escape(one_line(text))


def tex_math(fragment: str, lang: str) -> str:
    """A math fragment (a step's ``*_tex`` field, a decimal) ready for math mode: German
    decimal commas as ``{,}`` (``0{,}5547``, not the list spacing ``0, 5547``)."""
    if lang == "de":
        return re.sub(r"(?<=\d),(?=\d)", "{,}", fragment)
    return fragment


#: Longer display math is set inline in its own paragraph, where TeX may break it at its
#: relations and operators (a ``\[ … \]`` display never breaks and would run into the margin).
MAX_DISPLAY_MATH = 110


def _breakable(body: str) -> str:
    r"""Inline math that may break: ``\left( … \right)`` (one unbreakable box) as plain
    parentheses, and a break allowed after each comma of a list."""
    body = re.sub(r"\\(?:left|right)(?=[()\[\]])", "", body)
    return re.sub(r",(?=\s)", r",\\allowbreak", body)


def _math_par(fragment: str, lang: str) -> str:
    body = tex_math(fragment, lang)
    if len(body) > MAX_DISPLAY_MATH:
        return r"\par\noindent$" + _breakable(body) + r"$\par"
    return rf"\[ {body} \]"


def _tex_rgb(c: Sequence[Any]) -> str:
    r, g, b = (max(0.0, min(1.0, float(x))) for x in c[:3])
    return f"{r:.3f},{g:.3f},{b:.3f}"


#: Mask cells: (set, marked) → LaTeX symbol.
_TEX_MASK = {
    (True, False): r"$\blacksquare$",
    (False, False): r"$\cdot$",
    (True, True): r"$\boxtimes$",
    (False, True): r"$\square$",
}


def figure_latex(fig: Figure, lang: str) -> str:
    """A figure as a LaTeX ``tabular`` (colours as coloured boxes), with its caption; rows
    labelled as in Markdown (:func:`~cgtutor.outputs.figures.row_labels`), with the same
    notes (:func:`~cgtutor.outputs.figures.figure_notes`)."""
    lines = [r"\begin{center}"]
    if fig.caption:
        lines.append(r"\textbf{" + tex_inline(fig.caption) + r"}\\[2pt]")
    symbols: list[str] = []
    drawing = picture(fig, lang)
    if drawing is not None:  # the picture (TikZ), above the table of the same data
        lines.append(r"\resizebox{\ifdim\width>\linewidth\linewidth\else\width\fi}{!}{"
                     + tikz(drawing) + r"}\\[4pt]")  # fmt: skip
    if fig.type in ("grid", "colors", "mask"):
        key = "mask" if fig.type == "mask" else "cells"
        cells = fig.data[key]
        width = max((len(r) for r in cells), default=0)
        marks = {tuple(m) for m in fig.data.get("marks", ())}
        labels = fig.data.get("labels")
        rows = row_labels(fig, len(cells))
        small = r"\scriptsize" if width > 8 else r"\small"
        lines.append(r"{" + small + r"\setlength{\tabcolsep}{2pt}")
        lines.append(r"\begin{tabular}{r|" + "c" * width + "}")
        lines.append(" & ".join([""] + [str(j) for j in range(width)]) + r" \\ \hline")
        for i, row in enumerate(cells):
            out = [rows[i]]
            for j, v in enumerate(row):
                if fig.type == "grid":
                    out.append("" if v is None else tex_escape(num(v, lang)))
                elif fig.type == "colors":
                    box = r"\textcolor[rgb]{" + _tex_rgb(v) + r"}{\rule{1.4em}{1.4em}}"
                    lab = labels[i][j] if labels else ""
                    out.append(
                        box
                        + (
                            r"\llap{\makebox[1.4em]{\tiny\colorbox{white}{"
                            + tex_inline(str(lab))
                            + "}}}"
                            if lab.strip()
                            else ""
                        )
                    )
                else:
                    out.append(_TEX_MASK[(bool(v), (i, j) in marks)])
            lines.append(" & ".join(out) + r" \\")
        lines.append(r"\end{tabular}}")
        if fig.type == "mask":
            symbols = mask_marked_symbols(fig, _TEX_MASK)
    else:
        header, body = figure_rows(fig, lang)
        lines.append(r"{\small\setlength{\tabcolsep}{4pt}")
        lines.append(r"\begin{tabular}{" + "l" * len(header) + "}")
        lines.append(" & ".join(r"\textbf{" + tex_inline(h) + "}" for h in header) + r" \\ \hline")
        for row in body:
            lines.append(" & ".join(tex_inline(c) for c in row) + r" \\")
        lines.append(r"\end{tabular}}")
    notes = figure_notes(fig, lang)
    if symbols:
        what = tr(lang, de="markierte Pixel", en="marked pixels")
        notes.append(", ".join(symbols) + " = " + tex_escape(what))
        notes = [tex_escape(n) for n in notes[:-1]] + notes[-1:]
    else:
        notes = [tex_escape(n) for n in notes]
    if notes:
        lines.append(r"\\[2pt]{\small " + r"\\ ".join(notes) + "}")
    lines.append(r"\end{center}")
    return "\n".join(lines)


def _tikz_rgb(c: Sequence[float]) -> str:
    r, g, b = (max(0.0, min(1.0, float(x))) for x in c[:3])
    return f"{{rgb,1:red,{r:.3f};green,{g:.3f};blue,{b:.3f}}}"


def _tk(x: float) -> str:
    return f"{x:.2f}".rstrip("0").rstrip(".")


#: TikZ font sizes for a label's size (SVG units).
def _tikz_size(size: float) -> str:
    return r"\tiny" if size < 8 else r"\scriptsize" if size < 10 else r"\small"


def tikz(d: Drawing) -> str:
    """A drawing (:mod:`cgtutor.outputs.figures`) as a ``tikzpicture``: the same shapes as its
    SVG, 1 unit = 0.25 mm, y downwards as in SVG; texts escaped (:func:`tex_escape`)."""
    out = [r"\begin{tikzpicture}[x=0.25mm,y=-0.25mm]"]
    for s in d.shapes:
        if isinstance(s, Rect):
            opts = []
            if s.fill is not None:
                opts.append(f"fill={_tikz_rgb(s.fill)}")
            opts.append(f"draw={_tikz_rgb(s.stroke)}" if s.stroke is not None else "draw=none")
            out.append(
                rf"\path[{','.join(opts)},line width=0.2mm] ({_tk(s.x)},{_tk(s.y)}) "
                rf"rectangle ({_tk(s.x + s.w)},{_tk(s.y + s.h)});"
            )
        elif isinstance(s, Line):
            head = ",-stealth" if s.arrow else ""
            out.append(
                rf"\draw[color={_tikz_rgb(s.color)},line width={_tk(s.width * 0.25)}mm{head}] "
                rf"({_tk(s.x1)},{_tk(s.y1)}) -- ({_tk(s.x2)},{_tk(s.y2)});"
            )
        elif isinstance(s, Poly):
            pts = " -- ".join(f"({_tk(x)},{_tk(y)})" for x, y in s.points)
            out.append(
                rf"\draw[color={_tikz_rgb(s.color)},line width={_tk(s.width * 0.25)}mm] "
                rf"{pts} -- cycle;"
            )
        elif isinstance(s, Dot):
            out.append(
                rf"\fill[color={_tikz_rgb(s.color)}] ({_tk(s.x)},{_tk(s.y)}) "
                rf"circle[radius={_tk(s.r * 0.25)}mm];"
            )
        else:
            anchor = {"start": "base west", "end": "base east"}.get(s.anchor, "base")
            out.append(
                rf"\node[anchor={anchor},inner sep=0pt,text={_tikz_rgb(s.color)},"
                rf"font={_tikz_size(s.size)}] at ({_tk(s.x)},{_tk(s.y)}) "
                "{" + tex_escape(s.text) + "};"
            )
    out.append(r"\end{tikzpicture}")
    return "\n".join(out)


def exercise_latex(
    ex: Exercise, lang: str, number: int = 1, *, sheet_name: str | None = None
) -> str:
    """One exercise as a LaTeX fragment: its heading ``number. title`` (numbered by the
    caller: each student's exercises from 1), identity, statement, figures, answer line."""
    k = get_kind(ex.kind)
    st = k.statement(ex.params, lang)
    require_whole(st.figures, ex.id)
    lines = [
        r"\subsection*{" + f"{number}. " + tex_inline(_title(ex, lang)) + "}",
        r"{\footnotesize " + tex_inline(identity_line(ex, sheet_name, lang)) + r"}\par\smallskip",
        tex(st.text),
    ]
    lines += [figure_latex(fig, lang) for fig in st.figures]
    if st.answer_format:
        lines.append(r"\par\emph{" + tex_escape(st.answer_format) + "}")
    lines.append(r"\par\bigskip\noindent " + _answer_word(lang) + r": \hrulefill\par\bigskip")
    return "\n".join(lines) + "\n"


def latex_document(title: str, body: Sequence[str], lang: str) -> str:
    """A complete LaTeX document (pdflatex, standard packages only: vector fonts from
    ``lmodern``) around ``body``."""
    text = "\n".join(body)
    return latex_head(title, text, lang) + "\n" + text + "\n\\end{document}\n"


def latex_head(title: str, chars: str, lang: str, *, tikz: bool | None = None) -> str:
    """The preamble of :func:`latex_document` up to ``\\maketitle``: ``chars`` is the body's
    text, or only the characters it uses (they decide the ``\\DeclareUnicodeCharacter``
    lines); ``tikz``: whether the body draws a picture (None: whether ``chars`` does)."""
    if tikz is None:
        tikz = r"\begin{tikzpicture}" in chars
    babel = "ngerman" if lang == "de" else "english"
    head = [
        r"\documentclass[11pt,a4paper]{article}",
        r"\usepackage[utf8]{inputenc}",
        r"\usepackage[T1]{fontenc}",
        r"\usepackage{lmodern}",
        rf"\usepackage[{babel}]{{babel}}",
        r"\usepackage{amsmath,amssymb}",
        r"\usepackage{color}",
        *([r"\usepackage{tikz}"] if tikz else []),
        r"\usepackage{graphicx}",
        r"\usepackage[margin=2cm]{geometry}",
        r"\setlength{\parindent}{0pt}",
        r"\setlength{\parskip}{4pt}",
        r"\setlength{\emergencystretch}{3em}",
        r"\pagestyle{myheadings}",
        *unicode_declarations(chars + title),
        rf"\title{{{tex_inline(title)}}}",
        r"\author{}",
        r"\date{}",
        r"\begin{document}",
        r"\maketitle",
    ]
    return "\n".join(head)


def sheet_latex(sheet: Sheet, *, lang: str | None = None, solutions: bool = False) -> str:
    """The sheet as a LaTeX document (``solutions=True``: the worked solutions).

    A per-student sheet gets one section per student, each starting on a new page.
    """
    buf = io.StringIO()
    write_sheet_latex(sheet, buf, lang=lang, solutions=solutions)
    return buf.getvalue()


def write_sheet_latex(
    sheet: Sheet, out: TextIO, *, lang: str | None = None, solutions: bool = False
) -> None:
    """:func:`sheet_latex` written to ``out`` in bounded memory: the body goes to a temporary
    file one student at a time (the preamble declares the characters it uses, so it is
    written last), then the document to ``out``."""
    lg = _lang_of(sheet, lang)
    name = _sheet_name(sheet)
    chars: set[str] = set()
    with tempfile.TemporaryFile("w+", encoding="utf-8", errors="surrogatepass",
                                newline="") as spool:  # fmt: skip
        first = True
        tikz = False

        def add(piece: str) -> None:
            nonlocal first, tikz
            if not first:
                spool.write("\n")
            first = False
            spool.write(piece)
            chars.update(piece)
            tikz = tikz or r"\begin{tikzpicture}" in piece

        render = functools.partial(_latex_pieces, lg, name, solutions)
        for n_group, (student, _exs, pieces) in enumerate(rendered_students(sheet, render)):
            if student is not None:
                if n_group:
                    add(r"\clearpage")
                who = tex_inline(student_heading(sheet, student, lg))
                add(r"\section*{" + who + "}")  # the name on each student's handout
                add(r"\markright{" + who + "}")  # and in the head of each page
                if n_group and sheet.title:  # the title again on each later student's first page
                    add(r"\emph{" + tex_inline(sheet.title) + r"}\par")
            for piece in pieces:
                add(piece)
        title = sheet.title + (tr(lg, de=" — Lösungen", en=" — solutions") if solutions else "")
        out.write(latex_head(title or "cgtutor", "".join(sorted(chars)), lg, tikz=tikz) + "\n")
        spool.seek(0)
        shutil.copyfileobj(spool, out)
    out.write("\n\\end{document}\n")


def _latex_pieces(
    lg: str,
    name: str | None,
    solutions: bool,
    sheet: Sheet,
    who: str | None,
    drawn: list[Exercise],
    fixed: list[Exercise],
) -> list[str]:
    """A student's exercises (or their worked solutions) as pieces of
    :func:`write_sheet_latex`, each student's exercises from 1 (in the worker that drew them
    where there are workers)."""
    from cgtutor.sheets.variants import worked_solution

    out = []
    for n, ex in enumerate([*drawn, *fixed], 1):
        if solutions:
            k = get_kind(ex.kind)
            st = k.statement(ex.params, lg)
            figs = [figure_latex(f, lg) for f in st.figures]
            sol = worked_solution(ex, lg)
            out.append(solution_latex(f"{n}. {_title(ex, lg)}", st.text, sol, lg, figs))
            out.append(r"{\footnotesize " + tex_inline(identity_line(ex, name, lg)) + "}")
        else:
            out.append(exercise_latex(ex, lg, n, sheet_name=name))
    return out


_TEX_ESCAPES = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_\allowbreak{}",  # GL_MIRRORED_REPEAT may break after an underscore
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
    "|": r"\textbar{}",
    "\t": " ",
}
_TEX_UNICODE = {
    "√": r"$\surd$",
    "·": r"$\cdot$",
    "⊙": r"$\odot$",
    "≈": r"$\approx$",
    "≤": r"$\le$",
    "≥": r"$\ge$",
    "λ": r"$\lambda$",
    "−": "-",
    "×": r"$\times$",
    "→": r"$\to$",
    "ρ": r"$\rho$",
    "Σ": r"$\Sigma$",
    "⌊": r"$\lfloor$",
    "⌋": r"$\rfloor$",
    "½": r"$\frac12$",
    "²": r"$^2$",
}

#: A radical with its argument (``√13``, ``√0,5``, ``√x``) and an exponent (``^10``, ``^m``):
#: typeset as math, never as an empty radical or a caret.
_TEX_MATHLIKE = re.compile(
    r"√(?P<root>\d+(?:[.,]\d+)?|[A-Za-z][A-Za-z0-9]*)"
    r"|\^(?P<exp>-?\d+(?:[.,]\d+)?|-?[A-Za-z][A-Za-z0-9]*|\{[-A-Za-z0-9.,]+\})"
    # a one-letter symbol (or uv, st) with a subscript (r_d, L_a, h_u, L_spec, uv_ul,
    # C_{d−1}[2i,2j], C_(d−1)[2i,2j]); never GL_REPEAT
    r"|(?<![A-Za-z0-9_\\])(?P<base>(?:[A-Za-z]|uv|st)'?)_"
    r"(?P<sub>\{[-−+A-Za-z0-9 ]{1,20}\}|\([-−+A-Za-z0-9 ]{1,20}\)|[A-Za-z0-9]{1,5})"
    r"(?P<index>\[[-−+A-Za-z0-9, ]{1,20}\])?(?![A-Za-z0-9_])"
)


#: Every character :func:`_tex_chars` replaces (an escape before a Unicode symbol).
_TEX_TABLE = str.maketrans({**_TEX_UNICODE, **_TEX_ESCAPES})


def _tex_chars(text: str) -> str:
    """``text`` with each of :data:`_TEX_ESCAPES` and :data:`_TEX_UNICODE` replaced."""
    return text.translate(_TEX_TABLE)


# The same texts come back in every variant (labels, captions, the steps' titles): the
# escaped forms of recent ones are kept (bounded).
@functools.lru_cache(maxsize=8192)
def tex_escape(text: str) -> str:
    r"""Escape text for LaTeX (not math): special characters, a few Unicode symbols, control
    characters (:func:`~cgtutor.outputs.common.clean_text`); radicals and exponents written
    in plain text become math (``2·√13/13`` → ``2$\cdot$\ensuremath{\sqrt{13}}/13``).

    Example
    -------
    >>> tex_escape("(R·E)^m, √2, 50% & x_1")
    '(R$\\cdot$E)\\ensuremath{^{m}}, \\ensuremath{\\sqrt{2}}, 50\\% \\& \\ensuremath{x_{1}}'
    """
    text = clean_text(text)
    out = []
    pos = 0
    for m in _TEX_MATHLIKE.finditer(text):
        out.append(_tex_chars(text[pos : m.start()]))
        if m.group("root") is not None:
            arg = m.group("root").replace(",", "{,}")
            out.append(r"\ensuremath{\sqrt{" + arg + "}}")
        elif m.group("base") is not None:
            sub = m.group("sub")
            sub = sub[1:-1] if sub[0] in "{(" else sub  # the subscript's own brackets
            sub = sub.replace("−", "-")
            if len(sub) > 1 and sub.isalpha():  # a word (s_max): upright
                sub = rf"\mathrm{{{sub}}}"
            body = m.group("base") + "_{" + sub + "}"
            body += (m.group("index") or "").replace("−", "-")
            out.append(r"\ensuremath{" + body + "}")
        else:
            arg = m.group("exp").strip("{}").replace(",", "{,}")
            out.append(r"\ensuremath{^{" + arg + "}}")
        pos = m.end()
    out.append(_tex_chars(text[pos:]))
    return "".join(out)


def solution_latex(
    title: str, statement: str, sol: Solution, lang: str, figures: Sequence[str] = ()
) -> str:
    """A LaTeX fragment (a subsection); :func:`cgtutor.outputs.latex.latex_document` wraps them.
    ``figures`` are the statement's figures, already rendered
    (:func:`cgtutor.outputs.latex.figure_latex`). Math comes from the steps' ``*_tex`` fields
    (:func:`tex_math`), each part of a step in its own paragraph."""
    lines = [rf"\subsection*{{{tex_inline(title)}}}", tex(statement), ""]
    for fig in figures:
        lines += [fig.rstrip("\n"), ""]
    lines.append(r"\begin{enumerate}")
    for s in sol.steps:
        lines.append(rf"\item \textbf{{{tex_escape(s.title)}}}")
        parts = []
        if s.formula_tex:
            parts.append(_math_par(s.formula_tex, lang))
        elif s.formula:
            parts.append(tex_escape(s.formula))
        if s.substitution_tex:
            parts.append(_math_par(s.substitution_tex, lang))
        elif s.substitution:
            parts.append(tex_escape(s.substitution))
        if s.exact_tex:
            val = s.exact_tex
            if s.decimal and s.decimal != s.exact:
                val += rf" \approx \text{{{tex_escape(s.decimal)}}}"
            parts.append(_math_par(val, lang))
        elif s.exact or s.decimal:
            parts.append(tex_escape(s.exact or s.decimal))
        if s.note:
            parts.append(r"\emph{" + tex_escape(s.note) + "}")
        lines.append("\n\n".join(parts))
    lines.append(r"\end{enumerate}")
    ans = (
        "$" + _breakable(tex_math(sol.answer_tex, lang)) + "$"
        if sol.answer_tex
        else tex_escape(sol.answer_exact)
    )
    lines.append(rf"\textbf{{{tr(lang, de='Ergebnis', en='Answer')}:}} {ans}")
    for c in sol.conventions:
        lines.append("")
        lines.append(r"\emph{" + tex_escape(c) + "}")
    return "\n".join(lines) + "\n"
