"""Worked solutions as Markdown and LaTeX text (no rich, no sympy: kinds build the steps)."""

from __future__ import annotations

from collections.abc import Sequence

from cgtutor.kinds.base import Solution, Step, tr


def _md_step(i: int, s: Step, lang: str) -> list[str]:
    out = [f"{i}. **{s.title}**"]
    if s.formula_tex or s.formula:
        out.append(
            f"   - {tr(lang, de='Formel', en='Formula')}: "
            + (f"${s.formula_tex}$" if s.formula_tex else s.formula)
        )
    if s.substitution_tex or s.substitution:
        out.append(
            f"   - {tr(lang, de='Eingesetzt', en='Substituted')}: "
            + (f"${s.substitution_tex}$" if s.substitution_tex else s.substitution)
        )
    if s.exact_tex or s.exact:
        val = f"${s.exact_tex}$" if s.exact_tex else s.exact
        if s.decimal and s.decimal != s.exact:
            val += f" ≈ {s.decimal}"
        out.append(f"   - {tr(lang, de='Wert', en='Value')}: {val}")
    elif s.decimal:
        out.append(f"   - {tr(lang, de='Wert', en='Value')}: {s.decimal}")
    if s.note:
        out.append(f"   - *{s.note}*")
    return out


def solution_markdown(
    title: str, statement: str, sol: Solution, lang: str, figures: Sequence[str] = ()
) -> str:
    """A worked solution as Markdown; ``figures`` are the statement's figures, already
    rendered (:func:`cgtutor.outputs.export.figure_markdown`), shown after the statement."""
    lines = [f"### {title}", "", statement, ""]
    for fig in figures:
        lines += [fig.rstrip("\n"), ""]
    lines.append(f"**{tr(lang, de='Lösungsweg', en='Worked solution')}**")
    lines.append("")
    for i, s in enumerate(sol.steps, 1):
        lines.extend(_md_step(i, s, lang))
    lines.append("")
    ans = f"${sol.answer_tex}$" if sol.answer_tex else sol.answer_exact
    lines.append(f"**{tr(lang, de='Ergebnis', en='Answer')}:** {ans}")
    if sol.answer_decimal and sol.answer_decimal != sol.answer_exact:
        lines.append(f"({tr(lang, de='dezimal', en='decimal')}: {sol.answer_decimal})")
    for c in sol.conventions:
        lines.append(f"> {c}")
    return "\n".join(lines) + "\n"


_TEX_ESCAPES = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
}
_TEX_UNICODE = {
    "√": r"$\sqrt{}$",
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


def tex_escape(text: str) -> str:
    """Escape text for LaTeX (not math): special characters and a few Unicode symbols."""
    out = []
    for ch in text:
        if ch in _TEX_ESCAPES:
            out.append(_TEX_ESCAPES[ch])
        elif ch in _TEX_UNICODE:
            out.append(_TEX_UNICODE[ch])
        else:
            out.append(ch)
    return "".join(out)


def solution_latex(
    title: str, statement: str, sol: Solution, lang: str, figures: Sequence[str] = ()
) -> str:
    """A LaTeX fragment (a subsection); :func:`cgtutor.outputs.export.latex_document` wraps them.
    ``figures`` are the statement's figures, already rendered
    (:func:`cgtutor.outputs.export.figure_latex`)."""
    lines = [rf"\subsection*{{{tex_escape(title)}}}", tex_escape(statement), ""]
    for fig in figures:
        lines += [fig.rstrip("\n"), ""]
    lines.append(r"\begin{enumerate}")
    for s in sol.steps:
        lines.append(rf"\item \textbf{{{tex_escape(s.title)}}}")
        parts = []
        if s.formula_tex:
            parts.append(rf"\[ {s.formula_tex} \]")
        elif s.formula:
            parts.append(tex_escape(s.formula))
        if s.substitution_tex:
            parts.append(rf"\[ {s.substitution_tex} \]")
        elif s.substitution:
            parts.append(tex_escape(s.substitution))
        if s.exact_tex:
            val = rf"\[ {s.exact_tex}"
            if s.decimal and s.decimal != s.exact:
                val += rf" \approx {s.decimal}"
            parts.append(val + r" \]")
        elif s.exact or s.decimal:
            parts.append(tex_escape(s.exact or s.decimal))
        if s.note:
            parts.append(r"\emph{" + tex_escape(s.note) + "}")
        lines.extend(parts)
    lines.append(r"\end{enumerate}")
    ans = rf"${sol.answer_tex}$" if sol.answer_tex else tex_escape(sol.answer_exact)
    lines.append(rf"\textbf{{{tr(lang, de='Ergebnis', en='Answer')}:}} {ans}")
    for c in sol.conventions:
        lines.append("")
        lines.append(r"\emph{" + tex_escape(c) + "}")
    return "\n".join(lines) + "\n"
