"""Everything a terminal shows, drawn with rich. Nothing below this module imports rich.

Every function takes the :class:`rich.console.Console` to draw on, so tests can pass a console
that records what a person would see. Colour appears only on a terminal, and NO_COLOR is
respected (rich's own rules: https://no-color.org).

Every text reaches rich as a :class:`rich.text.Text` (:func:`text`), never as a string with
markup: titles, ids, statements and table cells come from sheets, rosters and answers, and
``[link=…]`` or ``[/x]`` in them is shown as written. Control and text-direction characters
in them are shown as escapes (:func:`cgtutor.answers.visible`), so they cannot drive the
terminal.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from cgtutor.answers import visible
from cgtutor.kinds.base import CheckResult, Figure, Solution, Statement, Verdict, tr

if TYPE_CHECKING:
    from rich.console import Console
    from rich.text import Text


def text(s: object, style: str = "") -> Text:
    """``s`` as rich text: no markup is read, control characters are shown as escapes (new
    lines and tabs are kept)."""
    from rich.text import Text

    return Text(visible(str(s), keep="\n\t"), style=style)


def heading(console: Console, title: str) -> None:
    """A bold line (a sheet's title)."""
    console.print(text(title, "bold"))


def make_console(*, stderr: bool = False, force_terminal: bool | None = None) -> Console:
    from rich.console import Console

    return Console(stderr=stderr, force_terminal=force_terminal, highlight=False, soft_wrap=False)


def _rgb(c: Sequence[float]) -> str:
    r, g, b = (max(0, min(255, round(float(x) * 255))) for x in c[:3])
    return f"rgb({r},{g},{b})"


def figure(console: Console, fig: Figure) -> None:
    from rich.table import Table
    from rich.text import Text

    if fig.caption:
        console.print(text(fig.caption, "bold"))
    if fig.type == "grid":
        rows = fig.data["cells"]
        width = max((len(_cell(v)) for row in rows for v in row), default=1)
        for row in rows:
            console.print(text(" ".join(_cell(v).rjust(width) for v in row)))
    elif fig.type == "colors":
        labels = fig.data.get("labels")
        for r, row in enumerate(fig.data["cells"]):
            line = Text()
            for c, col in enumerate(row):
                lab = labels[r][c] if labels else "  "
                line.append(visible(f"{lab:^2}"[:2]) if labels else "  ", style=f"on {_rgb(col)}")
            console.print(line)
    elif fig.type == "mask":
        marks = {tuple(m) for m in fig.data.get("marks", ())}
        for r, row in enumerate(fig.data["mask"]):
            line = Text()
            for c, v in enumerate(row):
                marked = (r, c) in marks
                ch = "◆" if marked else ("■" if v else "·")
                style = "bold yellow" if marked else ("green" if v else "dim")
                line.append(ch + " ", style=style)
            console.print(line)
    elif fig.type == "table":
        t = Table(show_header=True, header_style="bold")
        for h in fig.data["header"]:
            t.add_column(text(h))
        for row in fig.data["rows"]:
            t.add_row(*[text(x) for x in row])
        console.print(t)
    else:  # pragma: no cover - a kind produced an unknown figure type
        console.print(text(repr(fig.data)))


def _cell(v: Any) -> str:
    return "" if v is None else str(v)


def statement(console: Console, title: str, ref: str, st: Statement) -> None:
    from rich.panel import Panel
    from rich.text import Text

    head = Text.assemble(text(title), "  ", text(ref, "dim"))
    console.print(Panel(text(st.text), title=head, expand=False))
    for fig in st.figures:
        figure(console, fig)
    if st.answer_format:
        console.print(text(st.answer_format, "italic"))


#: Verdict -> colour name (understood by rich and by click alike).
VERDICT_COLOR = {
    Verdict.CORRECT: "green",
    Verdict.PARTIAL: "yellow",
    Verdict.IMPRECISE: "yellow",
    Verdict.INCORRECT: "red",
    Verdict.UNPARSEABLE: "magenta",
}


def verdict_word(verdict: Verdict, lang: str) -> str:
    return {
        Verdict.CORRECT: tr(lang, de="richtig", en="correct"),
        Verdict.PARTIAL: tr(lang, de="teilweise richtig", en="partly correct"),
        Verdict.IMPRECISE: tr(lang, de="zu ungenau", en="imprecise"),
        Verdict.INCORRECT: tr(lang, de="falsch", en="incorrect"),
        Verdict.UNPARSEABLE: tr(lang, de="nicht lesbar", en="unparseable"),
    }[verdict]


def check_lines(res: CheckResult, lang: str) -> list[tuple[str, str | None, bool]]:
    """The lines a verdict is shown as: (text, colour or None, bold)."""
    lines: list[tuple[str, str | None, bool]] = [
        (
            f"{verdict_word(res.verdict, lang)}  "
            + tr(lang, de=f"Punkte {res.score:.2f}".replace(".", ","), en=f"score {res.score:.2f}"),
            VERDICT_COLOR[res.verdict],
            True,
        ),
        (visible(res.feedback, keep="\n"), None, False),
    ]
    if res.code and res.code != "format":
        lines.append((f"code: {res.code}", "bright_black", False))
    return lines


def check_result(console: Console, res: CheckResult, lang: str) -> None:
    for line, color, bold in check_lines(res, lang):
        style = " ".join(x for x in ("bold" if bold else "", color or "") if x)
        console.print(text(line, style))


def solution(console: Console, sol: Solution, lang: str) -> None:
    for i, s in enumerate(sol.steps, 1):
        console.print(text(f"{i}. {s.title}", "bold"))
        if s.formula:
            console.print(text("   " + s.formula))
        if s.substitution:
            console.print(text("   = " + s.substitution))
        if s.exact:
            val = s.exact + (f"  ≈ {s.decimal}" if s.decimal and s.decimal != s.exact else "")
            console.print(text("   = " + val, "cyan"))
        elif s.decimal:
            console.print(text("   ≈ " + s.decimal, "cyan"))
        if s.note:
            console.print(text("   " + s.note, "italic dim"))
    ans = sol.answer_exact
    if sol.answer_decimal and sol.answer_decimal != sol.answer_exact:
        ans += f"  ≈ {sol.answer_decimal}"
    console.print(text(f"{tr(lang, de='Ergebnis', en='Answer')}: {ans}", "bold green"))
    for c in sol.conventions:
        console.print(text(c, "italic"))
