"""The import graph of the itsph package has no cycle, deferred (function-level) imports included.

Every python/itsph/*.py is parsed with `ast`; every import of a package module anywhere in the
file (module level, inside functions, under `if`/`try`) is an edge: ``from . import x``,
``from .x import y``, ``from .x.y import z``, ``import itsph.x``, ``from itsph.x import y``,
``from itsph import x``. A name imported from the package itself that is not a module
(``from . import __version__``, ``import itsph``) is an edge to ``__init__``, which imports
everything: so a module reaching back into ``itsph/__init__.py`` is a cycle too.

Catches: a cycle hidden behind a function-level import (as itsph had before this test:
Simulation's methods in scene.py imported checkpoint, which imported scene and, inside its
functions, scenefile and the package's __version__), any new mutual import. The self-check
below shows that the cycle finder does find cycles, one made through a deferred import too.
"""
import ast
from pathlib import Path

import pytest

PACKAGE = "itsph"
SOURCE = Path(__file__).resolve().parents[1] / "python" / PACKAGE


def package_modules(folder: Path) -> set[str]:
    """Module names of the package: its .py files and its compiled extensions (e.g. _core)."""
    names = {p.stem for p in folder.glob("*.py")}
    names |= {p.name.split(".")[0] for p in folder.glob("*.so")} | {p.name.split(".")[0] for p in folder.glob("*.pyd")}
    names.add("_core")  # the extension, also when the tree has no build linked in
    return names


def imported_modules(tree: ast.AST, modules: set[str], package: str = PACKAGE) -> set[str]:
    """The package modules a parsed file imports, anywhere in it (ast.walk visits function bodies too)."""
    def target(dotted: str) -> str:  # "x.y" below the package -> its top module "x", or __init__
        head = dotted.split(".")[0]
        return head if head in modules else "__init__"

    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == package:
                    out.add("__init__")
                elif alias.name.startswith(package + "."):
                    out.add(target(alias.name[len(package) + 1:]))
        elif isinstance(node, ast.ImportFrom):
            if node.level > 1:
                raise AssertionError(f"line {node.lineno}: import from above the package (level {node.level})")
            base = node.module or ""
            if node.level == 0:
                if base != package and not base.startswith(package + "."):
                    continue  # another library
                base = base[len(package) + 1:] if base != package else ""
            if base:  # from .x import y, from itsph.x import y
                out.add(target(base))
            else:  # from . import x, from itsph import x: a module, or a name of __init__
                out.update(alias.name if alias.name in modules else "__init__" for alias in node.names)
    return out


def import_graph(folder: Path) -> dict[str, set[str]]:
    modules = package_modules(folder)
    graph = {}
    for path in sorted(folder.glob("*.py")):
        tree = ast.parse(path.read_text(), filename=str(path))
        graph[path.stem] = imported_modules(tree, modules) - {path.stem}
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """A cycle [a, b, ..., a] of the directed graph, or None (depth-first search, three colours)."""
    state: dict[str, int] = {}  # 1 on the current path, 2 finished
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def test_the_cycle_finder_finds_cycles():
    """Self-check: the test below can fail. A synthetic package whose modules a -> b only at
    module level and b -> a only inside a function is a cycle; a -> b -> c is not; a module
    importing a name from the package's __init__ (which imports it) is a cycle."""
    modules = {"a", "b", "c", "_core", "__init__"}
    a = ast.parse("from . import _core\nfrom .b import thing\n")
    b = ast.parse("import numpy\n\ndef f():\n    from .a import other\n    return other\n")
    graph = {"a": imported_modules(a, modules), "b": imported_modules(b, modules), "_core": set()}
    assert graph == {"a": {"_core", "b"}, "b": {"a"}, "_core": set()}
    assert find_cycle(graph) in (["a", "b", "a"], ["b", "a", "b"])
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None
    init = ast.parse("from .c import C\n")
    c = ast.parse("def version():\n    from . import __version__\n    import itsph.c.sub\n    return __version__\n")
    graph = {"__init__": imported_modules(init, modules), "c": imported_modules(c, modules)}
    assert graph == {"__init__": {"c"}, "c": {"__init__", "c"}}
    graph["c"].discard("c")
    assert find_cycle(graph) == ["__init__", "c", "__init__"]


def test_package_imports_have_no_cycle():
    graph = import_graph(SOURCE)
    assert {"__init__", "scene", "simulation", "checkpoint", "cli"} <= set(graph)  # it read the package
    assert {"simulation", "scene"} <= graph["cli"]  # and found its imports
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle in itsph: " + " -> ".join(cycle)


@pytest.mark.parametrize("module", ["checkpoint", "atomic", "version"])
def test_low_level_modules_import_no_simulation(module):
    """checkpoint only packs and unpacks the file; atomic and version depend on nothing of itsph."""
    allowed = {"checkpoint": {"atomic", "version"}, "atomic": set(), "version": set()}[module]
    assert import_graph(SOURCE)[module] <= allowed


def test_version_is_the_one_in_pyproject():
    """itsph.__version__ is pyproject.toml's [project] version, installed (package metadata) or run
    from the source tree; catches a version written a second time somewhere in the package."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib

    import itsph
    pyproject = tomllib.loads((SOURCE.parents[1] / "pyproject.toml").read_text())
    assert itsph.__version__ == pyproject["project"]["version"]
    written = [p.name for p in SOURCE.glob("*.py") if pyproject["project"]["version"] in p.read_text()]
    assert written == [], f"the version number is written in {written}; read it from the metadata"
