"""``cgtutor gl REF``: the exercise rendered by the local OpenGL driver, beside the key."""

from __future__ import annotations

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
    from rich.table import Table

    from cgtutor.cli import render
    from cgtutor.kinds.base import tr
    from cgtutor.kinds.glcheck import compare
    from cgtutor.sheets.refs import resolve

    ex, _ = resolve(ref, lang=lang)
    res = compare(ex.kind, ex.params, ex.lang)
    con = render.make_console()
    con.print(render.text("OpenGL: ") + render.text(res.renderer, "bold"))  # no markup read
    table = Table(show_header=True, header_style="bold")
    model = tr(ex.lang, de="Modell", en="model")
    heads = ("", tr(ex.lang, de="Schlüssel", en="key"), *((model,) if res.models else ()),
             "OpenGL", "")  # fmt: skip
    for h in heads:
        table.add_column(h)
    for k, (what, key, gl, ok) in enumerate(res.rows):
        mark = render.text("=", "green") if ok else render.text("≠", "red")
        cells = [render.text(what), render.text(key)]
        if res.models:
            cells.append(render.text(res.models.get(k, "")))
        table.add_row(*cells, render.text(gl), mark)
    con.print(table)
    for fig in res.figures:
        render.figure(con, fig)
    for note in res.notes:
        con.print(render.text(note, "italic"))
