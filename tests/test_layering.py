"""The package's layers, read from the source with :mod:`ast` (nothing is imported).

Layers, lowest first; a module may import its own layer and the layers below it:

    base (cgtutor itself, errors, records, fsutil, workers) < math, gl < answers < kinds < sheets
    < outputs < grading, tutor < bench < cli (and __main__, the ``python -m cgtutor`` entry)

Every import counts for the layers, also one inside a function or under ``TYPE_CHECKING``.
The import cycle check looks at the imports that run when a module is imported: those at
module level (in class bodies, ``try`` and ``if`` blocks too), without the ``TYPE_CHECKING``
blocks. Click and rich belong to the command line only, and the math modules use numpy and
the standard library only (sympy in :mod:`cgtutor.math.exact` alone).
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "cgtutor"

#: Module or package prefix → layer (a higher number is a higher layer).
LAYERS: dict[str, int] = {
    "cgtutor": 0,
    "cgtutor.errors": 0,
    "cgtutor.i18n": 0,
    "cgtutor.records": 0,
    "cgtutor.fsutil": 0,
    "cgtutor.workers": 0,
    "cgtutor.math": 1,
    "cgtutor.gl": 1,
    "cgtutor.answers": 2,
    "cgtutor.kinds": 3,
    "cgtutor.sheets": 4,
    "cgtutor.outputs": 5,
    "cgtutor.grading": 6,
    "cgtutor.tutor": 6,
    "cgtutor.bench": 7,
    "cgtutor.cli": 8,
    "cgtutor.__main__": 8,
}
CLI_LAYER = LAYERS["cgtutor.cli"]
#: Third-party packages only the command line may import.
CLI_ONLY = ("click", "rich")
#: What cgtutor.math may import besides the standard library and cgtutor's base and math.
MATH_THIRD_PARTY = ("numpy",)
#: cgtutor.math modules that may import sympy (the exact twins, loaded for worked solutions).
SYMPY_MODULES = ("cgtutor.math.exact",)


@dataclass(frozen=True)
class Import:
    module: str  # the importing module
    target: str  # the module imported (a submodule where ``from pkg import name`` names one)
    where: str  # path:line
    runtime: bool  # runs when ``module`` is imported (module level, not under TYPE_CHECKING)

    def __str__(self) -> str:
        return f"{self.where} → {self.target}"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def is_package(path: Path) -> bool:
    return path.name == "__init__.py"


def is_cgtutor_module(name: str) -> bool:
    """Whether ``name`` is a module or package in the source tree."""
    if name != "cgtutor" and not name.startswith("cgtutor."):
        return False
    base = ROOT.joinpath(*name.split("."))
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def imports_of(path: Path) -> list[Import]:
    """Every import in ``path``, with the module it names."""
    name = module_name(path)
    package = name if is_package(path) else name.rpartition(".")[0]
    rel = path.relative_to(ROOT)
    found: list[Import] = []

    def visit(node: ast.AST, runtime: bool) -> None:
        if isinstance(node, ast.Import):
            for alias in node.names:
                found.append(Import(name, alias.name, f"{rel}:{node.lineno}", runtime))
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: from the package, up level - 1 packages
                parts = package.split(".")
                up = node.level - 1
                base = ".".join(parts[: len(parts) - up] if up else parts)
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                target = sub if alias.name != "*" and is_cgtutor_module(sub) else base
                found.append(Import(name, target, f"{rel}:{node.lineno}", runtime))
        elif isinstance(node, ast.If) and is_type_checking(node.test):
            for child in node.body:
                visit(child, False)
            for child in node.orelse:
                visit(child, runtime)
        elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
            for child in ast.iter_child_nodes(node):
                visit(child, False)  # runs when called, not on import
        else:
            for child in ast.iter_child_nodes(node):
                visit(child, runtime)

    visit(ast.parse(path.read_text("utf-8"), filename=str(path)), True)
    return found


MODULES = sorted(PACKAGE.rglob("*.py"))
IMPORTS = [imp for path in MODULES for imp in imports_of(path)]


def layer_of(name: str) -> int | None:
    """The layer of a cgtutor module: that of its longest prefix in :data:`LAYERS` (the
    package ``cgtutor`` itself only for that name: a new top-level module has no layer)."""
    if name == "cgtutor":
        return LAYERS[name]
    parts = name.split(".")
    for n in range(len(parts), 1, -1):
        prefix = ".".join(parts[:n])
        if prefix in LAYERS:
            return LAYERS[prefix]
    return None


def top_level(name: str) -> str:
    return name.partition(".")[0]


def is_internal(target: str) -> bool:
    return top_level(target) == "cgtutor"


def test_the_sources_are_found_and_parsed():
    names = {module_name(p) for p in MODULES}
    assert {"cgtutor", "cgtutor.math", "cgtutor.cli", "cgtutor.kinds.base"} <= names
    assert any(imp.target == "numpy" for imp in IMPORTS)


def test_every_module_has_a_layer():
    missing = sorted(n for n in (module_name(p) for p in MODULES) if layer_of(n) is None)
    assert not missing, f"modules in no layer (add them to LAYERS): {missing}"


def test_imports_point_down_the_layers():
    upward = []
    for imp in IMPORTS:
        if not is_internal(imp.target):
            continue
        src, dst = layer_of(imp.module), layer_of(imp.target)
        if src is not None and (dst is None or dst > src):
            upward.append(f"{imp} (layer {src} imports layer {dst})")
    assert not upward, "imports that point up the layers:\n" + "\n".join(upward)


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module, or a self-import
    (Tarjan's algorithm), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def connect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in graph.get(v, ()):
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return found


def test_no_import_cycles():
    graph: dict[str, set[str]] = {module_name(p): set() for p in MODULES}
    where: dict[tuple[str, str], str] = {}
    for imp in IMPORTS:
        if imp.runtime and is_internal(imp.target) and imp.target in graph:
            graph[imp.module].add(imp.target)
            where.setdefault((imp.module, imp.target), imp.where)
    report = []
    for component in _cycles(graph):
        members = set(component)
        edges = [f"  {where[(a, b)]} → {b}" for a in component for b in sorted(graph[a] & members)]
        report.append(" ↔ ".join(component) + "\n" + "\n".join(edges))
    assert not report, "import cycles (module-level imports):\n" + "\n".join(report)


def test_click_and_rich_only_in_the_command_line():
    found = [
        str(imp)
        for imp in IMPORTS
        if top_level(imp.target) in CLI_ONLY and (layer_of(imp.module) or 0) < CLI_LAYER
    ]
    assert not found, "click/rich below cgtutor.cli:\n" + "\n".join(found)


def in_math(name: str) -> bool:
    return name == "cgtutor.math" or name.startswith("cgtutor.math.")


def _allowed_in_math(imp: Import) -> bool:
    top = top_level(imp.target)
    if top in sys.stdlib_module_names or top in MATH_THIRD_PARTY:
        return True
    if top == "sympy":
        return imp.module in SYMPY_MODULES
    if is_internal(imp.target):
        return in_math(imp.target) or layer_of(imp.target) == LAYERS["cgtutor"]
    return False


def test_math_uses_numpy_and_the_standard_library_only():
    found = [str(imp) for imp in IMPORTS if in_math(imp.module) and not _allowed_in_math(imp)]
    assert not found, "imports not allowed in cgtutor.math:\n" + "\n".join(found)


def test_the_checker_itself():
    assert [layer_of(n) for n in ("cgtutor", "cgtutor.errors", "cgtutor.kinds.base")] == [0, 0, 3]
    assert layer_of("cgtutor.newmodule") is None
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"a"}, "b": set()}) == [["a"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []
    assert not _allowed_in_math(Import("cgtutor.math.lighting", "sympy", "x:1", False))
    assert _allowed_in_math(Import("cgtutor.math.exact", "sympy", "x:1", True))
    assert not _allowed_in_math(Import("cgtutor.math.texture", "cgtutor.gl.render", "x:1", True))
    assert not _allowed_in_math(Import("cgtutor.math.texture", "scipy", "x:1", True))


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("import numpy", [("numpy", True)]),
        ("from . import texture", [("cgtutor.math.texture", True)]),
        ("from .. import errors", [("cgtutor.errors", True)]),
        ("from ..errors import DomainError", [("cgtutor.errors", True)]),
        ("from cgtutor.math import mipmap, BORDER", [
            ("cgtutor.math.mipmap", True), ("cgtutor.math", True)]),
        ("def f():\n    import sympy", [("sympy", False)]),
        ("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import click\nelse:\n"
         "    import rich", [("typing", True), ("click", False), ("rich", True)]),
        ("class A:\n    import json", [("json", True)]),
    ],
)  # fmt: skip
def test_import_reader(tmp_path, monkeypatch, source, expected):
    # The reader itself, on a module placed as cgtutor/math/lighting.py would be.
    root = tmp_path
    pkg = root / "cgtutor" / "math"
    pkg.mkdir(parents=True)
    for p in (root / "cgtutor" / "__init__.py", pkg / "__init__.py", root / "cgtutor/errors.py"):
        p.write_text("", "utf-8")
    (pkg / "texture.py").write_text("", "utf-8")
    (pkg / "mipmap.py").write_text("", "utf-8")
    mod = pkg / "lighting.py"
    mod.write_text(source, "utf-8")
    monkeypatch.setitem(globals(), "ROOT", root)
    got = [(imp.target, imp.runtime) for imp in imports_of(mod)]
    assert got == expected
    assert {imp.module for imp in imports_of(mod)} <= {"cgtutor.math.lighting"}
