"""``cgtutor gl REF``: the exercise rendered by the local OpenGL driver, beside the key."""

from __future__ import annotations

from typing import Any

import click

from cgtutor.cli.options import lang_option


@click.command("gl")
@click.argument("ref")
@lang_option()
def gl_cmd(ref: str, lang: str | None) -> None:
    """Render REF with the local OpenGL (Mesa llvmpipe) and show it beside the answer key.

    Needs the optional extra: pip install 'cgtutor[gl]' (and Mesa's EGL driver).

    \b
    Example:
        cgtutor gl slides#schattierung
    """
    import re

    from rich.table import Table
    from rich.text import Text

    from cgtutor.cli import render
    from cgtutor.i18n import german_numbers
    from cgtutor.kinds.base import tr
    from cgtutor.sheets.refs import resolve

    ex, _ = resolve(ref, lang=lang)
    res = _compare(ex.kind, ex.params, ex.lang)
    con = render.make_console()
    con.print(render.text("OpenGL: ") + render.text(res.renderer, "bold"))  # no markup read
    table = Table(show_header=True, header_style="bold")
    model = tr(ex.lang, de="Modell", en="model")
    heads = ("", tr(ex.lang, de="Lösungsschlüssel", en="key"), *((model,) if res.models else ()),
             "OpenGL", "")  # fmt: skip
    for h in heads:
        table.add_column(h)
    # the kinds write the driver's numbers with English digits; a German table shows decimal
    # commas and "; " between a tuple's numbers throughout, never "0,75 ≈ 0.750000"
    de = ex.lang == "de"

    def cell(s: str) -> Text:
        if de:
            s = re.sub(r"\bborder\b", "Rand", german_numbers(s))  # glcheck.texel_text
        return render.text(s)

    for k, (what, key, gl, ok) in enumerate(res.rows):
        mark = render.text("=", "green") if ok else render.text("≠", "red")
        cells = [cell(what), cell(key)]
        if res.models:
            cells.append(cell(res.models.get(k, "")))
        table.add_row(*cells, cell(gl), mark)
    con.print(table)
    for fig in res.figures:
        render.figure(con, fig)
    for note in res.notes:
        con.print(render.text(note, "italic"))


def _compare(kind: str, params: Any, lang: str) -> Any:
    """:func:`cgtutor.kinds.glcheck.compare` (a kind without a GPU picture is refused there, in
    both languages), an unavailable OpenGL with its German twin."""
    from cgtutor.gl.core import INSTALL_HINT, GLUnavailableError
    from cgtutor.kinds.glcheck import compare

    try:
        return compare(kind, params, lang)
    except GLUnavailableError as e:
        if str(e) == INSTALL_HINT:
            e.with_german("moderngl ist nicht installiert: pip install 'cgtutor[gl]' (und "
                          ".ci/install-gl ausführen).")  # fmt: skip
        elif not e.message_de:
            e.with_german(f"OpenGL ist hier nicht verfügbar; der Treiber meldet: {e}")
        raise
