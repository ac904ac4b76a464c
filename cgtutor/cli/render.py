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
from cgtutor.kinds.base import (
    CheckResult,
    Figure,
    Solution,
    Statement,
    Verdict,
    step_parts,
    tr,
)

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

    from cgtutor.outputs.figures import row_labels

    if fig.caption:
        console.print(text(fig.caption, "bold"))
    # grids: the top row first, each row labelled with its index (0 at the bottom for a
    # statement's grid, cgtutor.kinds.base.rows_convention), the column indices above
    if fig.type == "grid":
        rows = fig.data["cells"]
        width = max((len(_cell(v)) for row in rows for v in row), default=1)
        names = row_labels(fig, len(rows))
        pad = max((len(n) for n in names), default=1)
        cols = max((len(r) for r in rows), default=0)
        width = max(width, len(str(cols - 1)))
        heads = [str(i) for i in range(cols)]
        if fig.data.get("truncated") and heads:
            heads[-1] = "…"  # the ellipsis column of a texture shown in part
        console.print(text(" " * pad + " │ " + " ".join(h.rjust(width) for h in heads), "dim"))
        for name, row in zip(names, rows, strict=True):
            console.print(
                text(name.rjust(pad) + " │ " + " ".join(_cell(v).rjust(width) for v in row))
            )
    elif fig.type == "colors":
        labels = fig.data.get("labels")
        cells = fig.data["cells"]
        names = row_labels(fig, len(cells))
        pad = max((len(n) for n in names), default=1)
        cols = max((len(r) for r in cells), default=0)
        console.print(text(" " * pad + " │" + "".join(f"{i % 10:<2}" for i in range(cols)), "dim"))
        for r, row in enumerate(cells):
            line = Text(visible(names[r].rjust(pad)) + " │", style="dim")
            for c, col in enumerate(row):
                lab = labels[r][c] if labels else "  "
                line.append(visible(f"{lab:^2}"[:2]) if labels else "  ", style=f"on {_rgb(col)}")
            console.print(line)
    elif fig.type == "mask":
        marks = {tuple(m) for m in fig.data.get("marks", ())}
        mask = fig.data["mask"]
        names = row_labels(fig, len(mask))
        pad = max((len(n) for n in names), default=1)
        for r, row in enumerate(mask):
            line = Text(visible(names[r].rjust(pad)) + " │ ", style="dim")
            for c, v in enumerate(row):
                marked = (r, c) in marks
                ch = "◆" if marked else ("■" if v else "·")
                style = "bold yellow" if marked else ("green" if v else "dim")
                line.append(ch + " ", style=style)
            console.print(line)
        cols = max((len(r) for r in mask), default=0)
        console.print(text(" " * pad + " └ " + " ".join(str(i % 10) for i in range(cols)), "dim"))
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


#: Cells a panel's title line takes besides the title: two corners, two border pieces and
#: the title's padding (rich's Panel draws ``╭─ title ─╮``).
PANEL_TITLE_FRAME = 6


def shorten(s: str, width: int) -> str:
    """``s`` in at most ``width`` terminal cells: as is when it fits, else cut at a word
    boundary (when that keeps at least half of the room, else mid-word) and ended with
    ``…``. Wide characters count as two cells."""
    from rich.cells import cell_len

    if cell_len(s) <= width:
        return s
    if width < 1:
        return ""
    k, used = 0, 0
    while k < len(s) and used + cell_len(s[k]) <= width - 1:  # room for the "…"
        used += cell_len(s[k])
        k += 1
    cut = s[:k]
    if k < len(s) and not s[k].isspace():  # mid-word: back to the last space, if not too far
        space = cut.rfind(" ")
        if space >= (width - 1) // 2:
            cut = cut[:space]
    return cut.rstrip(" -–:,;(") + "…"


def panel_head(title: str, ref: str, width: int) -> tuple[Text, str | None]:
    """The title line of an exercise's panel on a console ``width`` cells wide, and the
    reference to print on its own line above the panel when even the reference does not fit
    in the title line (else None). The reference is never cut (a cut reference such as
    ``phong@2049209672270804912`` → ``phong@20492096722708049`` is another valid exercise):
    the title is shortened with ``…`` instead."""
    from rich.cells import cell_len
    from rich.text import Text

    room = width - PANEL_TITLE_FRAME
    shown_title, shown_ref = visible(title), visible(ref)
    if cell_len(shown_title) + 2 + cell_len(shown_ref) <= room:
        return Text.assemble(text(title), "  ", text(ref, "dim")), None
    if cell_len(shown_ref) + 3 <= room:  # at least "…" of the title, two spaces, the reference
        short = shorten(shown_title, room - 2 - cell_len(shown_ref))
        return Text.assemble(Text(short), "  ", Text(shown_ref, style="dim")), None
    return Text(shorten(shown_title, room)), ref


def statement(console: Console, title: str, ref: str, st: Statement) -> None:
    from rich.panel import Panel

    head, own_line = panel_head(title, ref, console.width)
    if own_line is not None:
        console.print(text(own_line, "dim"), soft_wrap=True)  # whole: the terminal wraps it
    console.print(Panel(text(st.text), title=head, expand=False))
    for fig in st.figures:
        figure(console, fig)
    if st.answer_format:
        console.print(text(st.answer_format, "italic"))


def wrap_words(s: str, width: int) -> list[str]:
    """``s`` in lines of at most ``width`` cells, broken only between words (a hyphenated
    word such as ``texture-mapping`` stays whole); a word longer than a line is shortened
    with ``…``."""
    import textwrap

    from rich.cells import cell_len

    width = max(width, 1)
    lines = textwrap.wrap(s, width, break_long_words=False, break_on_hyphens=False) or [""]
    return [ln if cell_len(ln) <= width else shorten(ln, width) for ln in lines]


def entry_lines(rows: Sequence[tuple[str, str]], width: int, *, indent: int = 2) -> list[str]:
    """Two columns for a terminal ``width`` cells wide: a name (never broken or cut), two
    spaces, and a text wrapped at whole words beside it, continuation lines under the text. When the
    room beside the longest name is too narrow (under 20 cells), the texts go on lines of
    their own, indented by four more cells."""
    from rich.cells import cell_len

    names = [visible(n) for n, _ in rows]
    col = max((cell_len(n) for n in names), default=0) + 2
    room = width - indent - col
    out: list[str] = []
    for name, (_, body) in zip(names, rows, strict=True):
        body = visible(body)
        if room >= 20:
            first, *rest = wrap_words(body, room)
            pad = " " * (col - cell_len(name))
            out.append(f"{' ' * indent}{name}{pad}{first}".rstrip())
            out.extend(f"{' ' * (indent + col)}{ln}" for ln in rest)
        else:
            out.append(f"{' ' * indent}{name}")
            out.extend(f"{' ' * (indent + 4)}{ln}" for ln in wrap_words(body, width - indent - 4))
    return out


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
    word = verdict_word(res.verdict, lang)
    lines: list[tuple[str, str | None, bool]] = [
        (
            tr(
                lang,
                de=f"{word[0].upper()}{word[1:]} – {res.score:.2f} Punkte".replace(".", ","),
                en=f"{word}  score {res.score:.2f}",
            ),
            VERDICT_COLOR[res.verdict],
            True,
        ),
        (visible(res.feedback, keep="\n"), None, False),
    ]
    # The code is a stable identifier (in --json and the reports); the feedback above says
    # the diagnosis in the reader's language, so a German line does not repeat it in English.
    if res.code and res.code != "format" and lang != "de":
        lines.append((f"code: {res.code}", "bright_black", False))
    return lines


def check_result(console: Console, res: CheckResult, lang: str) -> None:
    for line, color, bold in check_lines(res, lang):
        style = " ".join(x for x in ("bold" if bold else "", color or "") if x)
        console.print(text(line, style))


def solution(console: Console, sol: Solution, lang: str) -> None:
    for i, s in enumerate(sol.steps, 1):
        console.print(text(f"{i}. {s.title}", "bold"))
        parts = step_parts(s)
        value = bool(s.exact or s.decimal)
        for k, line in enumerate(parts):
            last = value and k == len(parts) - 1
            console.print(text("   " + line, "cyan" if last else ""))
        if s.note:
            console.print(text("   " + s.note, "italic dim"))
    ans = sol.answer_exact
    if sol.answer_decimal and sol.answer_decimal != sol.answer_exact:
        ans += f"  ≈ {sol.answer_decimal}"
    console.print(text(f"{tr(lang, de='Ergebnis', en='Answer')}: {ans}", "bold green"))
    for c in sol.conventions:
        console.print(text(c, "italic"))
