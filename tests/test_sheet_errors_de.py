"""Sheet errors in the reader's language (issue 24): every :class:`~cgtutor.errors.SheetError`
the package raises has a German twin, the twins follow the glossary, and a malformed sheet is
reported in German by default (the place as „Aufgabe „x“, Feld „y“") and in English with
``--lang en``."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest
from test_german_glossary import violations

ROOT = Path(__file__).resolve().parent.parent
#: The calls that build a sheet error: the class, and the validators' helpers in
#: kinds/fields.py (``_err(msg, exercise, field, de)``, ``sized(value, n, msg, de, …)``).
BUILDERS = {"SheetError", "_err", "sized"}
#: Where a builder takes its German twin by position.
GERMAN_POSITION = {"_err": 3, "sized": 3}
#: Words of an English sentence (not of a field name or a GL constant): a German message has
#: none of them outside its quotations.
ENGLISH = re.compile(
    r"\b(the|and|of|is|are|must|expected|got|missing|unknown|allowed|cannot|only|lies?|"
    r"needs?|use|give|least|most|exercise|field)\b"
)


def _name(f: ast.expr) -> str | None:
    return f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)


def _german_arg(call: ast.Call) -> ast.expr | None:
    """The German twin given to a sheet error's builder, or None."""
    for k in call.keywords:
        if k.arg in ("message_de", "de"):
            return k.value
    at = GERMAN_POSITION.get(_name(call.func) or "")
    if at is not None and len(call.args) > at:
        return call.args[at]
    return None


def untwinned(source: str, where: str = "<source>") -> list[str]:
    """Every ``SheetError(…)`` / ``_err(…)`` call in ``source`` without a German twin: no
    ``message_de=`` (``de`` for ``_err``), a ``None`` one, and not the receiver of
    ``.with_german(…)``."""
    tree = ast.parse(source)
    receivers = {
        id(n.func.value)
        for n in ast.walk(tree)
        if isinstance(n, ast.Call)
        and isinstance(n.func, ast.Attribute)
        and n.func.attr == "with_german"
    }
    bad = []
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and _name(node.func) in BUILDERS):
            continue
        de = _german_arg(node)
        if id(node) in receivers or (
            de is not None and not (isinstance(de, ast.Constant) and de.value is None)
        ):
            continue
        bad.append(f"{where}:{node.lineno}: {_name(node.func)}(…) without a German twin")
    return bad


def _package_sources() -> list[tuple[str, str]]:
    return [
        (p.relative_to(ROOT).as_posix(), p.read_text("utf-8"))
        for p in sorted((ROOT / "cgtutor").rglob("*.py"))
    ]


def test_the_scan_finds_a_sheet_error_without_german():
    source = (
        "raise SheetError('is missing', exercise=e, field='x')\n"
        "raise SheetError('is missing', field='x', message_de=None)\n"
        "raise _err('is missing', e, 'x')\n"
        "raise SheetError('is missing', field='x', message_de='fehlt')\n"
        "raise SheetError('is missing', field='x').with_german('fehlt')\n"
        "raise _err('is missing', e, 'x', 'fehlt')\n"
        "schema.sized(v, 2, 'expected two', exercise=e, field='x')\n"
        "schema.sized(v, 2, 'expected two', 'erwartet werden zwei', exercise=e, field='x')\n"
    )
    assert [b.split(":")[1] for b in untwinned(source)] == ["1", "2", "3", "7"]


def test_every_sheet_error_has_a_german_twin():
    bad = [b for where, src in _package_sources() for b in untwinned(src, where)]
    assert not bad, "\n".join(bad)


def _literal_text(node: ast.expr) -> str | None:
    """The words of a German twin as written in the code (a placeholder as „…“), or None
    where it is not written there (``e.message_de``: the wrapped error's own twin)."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        return "".join(
            v.value if isinstance(v, ast.Constant) else "„…“" for v in node.values
        )  # fmt: skip
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = _literal_text(node.left), _literal_text(node.right)
        if left is None and right is None:
            return None
        return (left or "„…“") + (right or "„…“")
    return None


def _german_twins() -> list[tuple[str, str]]:
    out = []
    for where, src in _package_sources():
        for node in ast.walk(ast.parse(src)):
            if isinstance(node, ast.Call) and _name(node.func) in BUILDERS:
                de = _german_arg(node)
                text = None if de is None else _literal_text(de)
                if text is not None:
                    out.append((f"{where}:{node.lineno}", text))
    return out


def test_the_german_twins_follow_the_glossary_and_are_german():
    twins = _german_twins()
    assert len(twins) > 150  # every builder of the package, not a few
    bad = []
    for where, text in twins:
        plain = re.sub(r"„[^“]*“|\[\[exercise\]\]", "„…“", text)  # a TOML table's name
        found = violations(text) + [f"English word {m!r}" for m in ENGLISH.findall(plain)]
        if found:
            bad.append(f"{where}: {found}: {text}")
    assert not bad, "\n".join(bad)


def test_the_english_word_check_can_fail():
    assert ENGLISH.search("must be at most 3, got 4")
    assert not ENGLISH.search(re.sub(r"„[^“]*“", "„…“", "darf höchstens 3 sein, nicht „4“"))


# --- malformed sheets, as a person sees them ---------------------------------------------
_MESH = 'kind = "mesh-count"\nmesh = { triangles = 4, vertices = 99 }\nfragments_per_triangle = 10'
#: (name, the exercise table after its id, the field named, a German part, an English part):
#: each from a different builder (a kind's own check, a wrapped parse or math error, the
#: validators of kinds/fields.py, the sheet's own fields), the expected texts written by hand.
CASES = [
    ("wrap-legacy", 'kind = "wrap"\nwidth = 4\ncoords = [0.5]\nmodes = ["GL_CLAMP"]',
     "modes[0]", "GL_CLAMP ist ein veralteter Modus", "GL_CLAMP is a legacy mode"),
    ("mipmap-size", 'kind = "mipmap"\nchannel = [[1, 2, 3], [4, 5, 6], [7, 8, 9]]',
     "channel", "die Größe 3×3 ist keine Zweierpotenz", "the size 3×3 is not a power of two"),
    ("colour", 'kind = "texture-mapping"\ntexture = [["red", "mauve"]]\n'
     'uv = [[0, 0], [2, 0], [2, 1], [0, 1]]\nwrap = "GL_REPEAT"',
     "texture[0][1]", "unbekannte Farbe „mauve“", "unknown colour 'mauve'"),
    ("mesh", _MESH, "mesh.vertices",
     "Ein Netz aus 4 Dreiecken hat zwischen 3 und 12 verschiedene Eckpunkte, nicht 99.",
     "A mesh of 4 triangles uses between 3 and 12 distinct vertices, not 99."),
    ("collinear", 'kind = "shading-count"\ntriangle = [[1, 1], [2, 2], [3, 3]]\nviewport = [8, 8]',
     "triangle", "die drei Eckpunkte liegen auf einer Geraden",
     "the three vertices lie on one line"),
    ("negative", 'kind = "diffuse"\npoint = [2, 1, 0]\nnormal = [0, 0, 1]\nobserver = [0, 5, 1]\n'
     "reflectance = { diffuse = [0.8, -0.6, 0.2] }\n"
     "lights = [{ position = [6, 1, 6], color = [1, 1, 1] }]",
     "reflectance.diffuse[1]", "Farben und Reflexionsgrade dürfen nicht negativ sein",
     "colours and reflectances must not be negative"),
    ("missing", 'kind = "diffuse"\npoint = [2, 1, 0]\nnormal = [0, 0, 1]\nobserver = [0, 5, 1]\n'
     "reflectance = { diffuse = [1, 1, 1] }\nlights = [{ color = [1, 1, 1] }]",
     "lights[0].position", "fehlt", "is missing"),
    ("choice", 'kind = "bump"\nquestion = "height"\nheights = [[0, 1], [1, 2]]\nat = [0, 0]',
     "question", "erwartet wird einer der Werte value, gouraud; angegeben ist „height“",
     "expected one of value, gouraud; got 'height'"),
    ("unknown-field", 'kind = "shading-count"\ntriangle = [[1, 1], [6, 3], [4, 7]]\n'
     "viewport = [8, 8]\ncolour = 1",
     "colour", "unbekanntes Feld; erlaubt sind: tolerance, triangle, viewport",
     "unknown field; allowed: tolerance, triangle, viewport"),
    ("number", 'kind = "shading-count"\ntriangle = [[1, 1], [6, 3], [4, 7]]\nviewport = [8, true]',
     "viewport[1]", "erwartet wird eine ganze Zahl, nicht „true“",
     "expected a whole number, got True"),
]  # fmt: skip


@pytest.mark.parametrize(("name", "table", "field", "de", "en"), CASES, ids=[c[0] for c in CASES])
def test_a_malformed_sheet_is_reported_in_the_language(
    run, monkeypatch, tmp_path, name, table, field, de, en
):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    sheet = tmp_path / f"{name}.toml"
    sheet.write_text(f'[[exercise]]\nid = "a"\n{table}\n', "utf-8")
    german = run("solve", str(sheet), "--lang", "de")
    assert german.exit_code == 2
    place = f"Fehler: {sheet}, Aufgabe „a“, Feld „{field}“: "
    assert german.stderr.startswith(place), german.stderr
    detail = german.stderr.removeprefix(place).rstrip("\n")
    assert de in detail
    assert not violations(detail), (violations(detail), detail)
    plain = re.sub(r"„[^“]*“", "„…“", detail)
    assert not ENGLISH.search(plain), detail
    assert run("solve", str(sheet)).stderr == german.stderr  # German is the default
    english = run("solve", str(sheet), "--lang", "en")
    assert english.exit_code == 2
    assert english.stderr.startswith(f"Error: {sheet}, exercise 'a', field '{field}': ")
    assert en in english.stderr
    assert not re.search(r"Aufgabe|Feld|erwartet|fehlt|nicht|muss|ist\b", english.stderr)
    monkeypatch.setenv("CGTUTOR_LANG", "en")
    assert run("solve", str(sheet)).stderr == english.stderr


def test_the_sheets_own_fields_and_the_kind_are_named_in_german(run, monkeypatch, tmp_path):
    monkeypatch.delenv("CGTUTOR_LANG", raising=False)
    sheet = tmp_path / "s.toml"
    sheet.write_text('[[exercise]]\nid = "a"\nkind = "nix"\n', "utf-8")
    de = run("solve", str(sheet)).stderr
    assert de.startswith(f"Fehler: {sheet}, Aufgabe „a“, Feld „kind“: unbekannte Aufgabenart „nix“")
    en = run("solve", str(sheet), "--lang", "en").stderr
    assert en.startswith(f"Error: {sheet}, exercise 'a', field 'kind': unknown kind 'nix'")
