"""The layout of the source: no import cycle, no private name borrowed, small files, core/ without the app.

Read from the source with :mod:`ast`, nothing imported: every import
statement of a module counts (at the top, inside a function, under ``if``),
resolved to the project's module it names. ``from pkg import name`` depends
on the module ``pkg.name`` when that is a module, else on ``pkg`` (its
``__init__``). A module does not depend on its own package's ``__init__``
by being inside it; only what it imports counts.
"""

from __future__ import annotations

import ast
import functools

import pytest

from tests.support.paths import ROOT

#: The repository's folders and the names they are installed under.
PACKAGES = {"shapeinterp": "shapeinterp", "core": "shapeinterp.core", "app": "shapeinterp.app",
            "assets": "shapeinterp.assets"}
#: The folders whose every Python file must stay under :data:`MAX_LINES` lines.
SOURCE_FOLDERS = ("core", "app", "shapeinterp", "scripts", "benchmarks", "tests")
MAX_LINES = 500
GUI_PACKAGE = "shapeinterp.app.gui"
GUI_TOOLKIT = "dearpygui"


def module_name(path):
    """The installed name of a source file (``app/cli/info.py`` -> ``shapeinterp.app.cli.info``)."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    parts[0] = PACKAGES[parts[0]]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


@functools.cache
def project_modules():
    """``{module name: path}`` of every module of core/, app/, shapeinterp/ (and assets/, a package too)."""
    found = {}
    for folder in PACKAGES:
        for path in sorted((ROOT / folder).rglob("*.py")):
            if "__pycache__" not in path.parts:
                found[module_name(path)] = path
    return found


def is_package(name):
    return project_modules()[name].name == "__init__.py"


def imports_of(name, tree=None):
    """What module ``name`` imports: ``(line, imported module, names taken from it)`` per statement.

    Relative imports are resolved against the module's package; the imported
    module is any name (the project's or not) as written once resolved.
    """
    tree = tree or ast.parse(project_modules()[name].read_text(encoding="utf-8"))
    package = name if is_package(name) else name.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name, ()) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module
            found.append((node.lineno, source, tuple(alias.name for alias in node.names)))
    return found


def project_targets(source, names):
    """The project's modules that ``from source import names`` (``import source`` if no names) loads."""
    modules = project_modules()
    targets = set()
    if names:
        for name in names:
            if f"{source}.{name}" in modules:
                targets.add(f"{source}.{name}")  # from pkg import submodule
            elif source in modules:
                targets.add(source)
    elif source in modules:
        targets.add(source)
    return targets


@functools.cache
def import_graph():
    """``{module: {imported project module: first line importing it}}`` among the project's modules."""
    graph = {}
    for name in project_modules():
        edges = graph.setdefault(name, {})
        for line, source, names in imports_of(name):
            for target in project_targets(source, names):
                if target != name:
                    edges.setdefault(target, line)
    return graph


def find_cycles(graph):
    """The strongly connected components of more than one module (Tarjan), each as one cycle through it."""
    index, low, stack, on_stack, components = {}, {}, [], set(), []

    def visit(node):
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in graph.get(node, ()):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            component = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                component.append(top)
                if top == node:
                    break
            if len(component) > 1:
                components.append(set(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return [cycle_through(graph, component) for component in components]


def cycle_through(graph, component):
    """One cycle inside a strongly connected component: ``[a, b, ..., a]``, shortest from its first module."""
    start = min(component)
    paths, queue = {start: [start]}, [start]
    while queue:
        node = queue.pop(0)
        for nxt in sorted(graph[node]):
            if nxt == start:
                return paths[node] + [start]
            if nxt in component and nxt not in paths:
                paths[nxt] = paths[node] + [nxt]
                queue.append(nxt)
    raise AssertionError(f"no cycle in {component}")  # pragma: no cover  (a component has one)


def described(graph, cycle):
    return " -> ".join(f"{a} (line {graph[a][b]})" for a, b in zip(cycle, cycle[1:])) + f" -> {cycle[-1]}"


def is_private(name):
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_imports(name, tree=None):
    """``(line, text)`` of each underscored name (or module) that module ``name`` imports from the project."""
    modules = project_modules()
    found = []
    for line, source, names in imports_of(name, tree):
        if not (source == "shapeinterp" or source.startswith("shapeinterp.")):
            continue
        private_parts = [part for part in source.split(".") if is_private(part)]
        private_names = [n for n in names if is_private(n)]
        if private_parts or private_names:
            found.append((line, f"from {source} import {', '.join(private_names or names)}"))
        assert source in modules or source.rpartition(".")[0] in modules or not names, (
            f"{name} imports {source}, which is not a module of the project")
    return found


def source_files():
    for folder in SOURCE_FOLDERS:
        for path in sorted((ROOT / folder).rglob("*.py")):
            if "__pycache__" not in path.parts:
                yield path


def line_count(path):
    return len(path.read_bytes().splitlines())


# ----------------------------------------------------------------------------- the checks


def test_the_project_has_its_modules():
    """The walk finds the modules (a walk that found nothing would pass every check below)."""
    modules = project_modules()
    assert {"shapeinterp", "shapeinterp.core", "shapeinterp.core.obj", "shapeinterp.app.state",
            "shapeinterp.app.gui.view"} <= set(modules)
    graph = import_graph()
    assert "shapeinterp.core" in graph["shapeinterp"]
    assert "shapeinterp.assets" in graph["shapeinterp.app.loading"]  # from .. import assets: the module
    assert len(modules) > 60 and sum(map(len, graph.values())) > 200


def test_no_import_cycle():
    graph = import_graph()
    cycles = find_cycles(graph)
    assert not cycles, "import cycles:\n" + "\n".join(described(graph, cycle) for cycle in cycles)


def test_no_private_name_is_imported_from_another_module():
    found = [f"{project_modules()[name].relative_to(ROOT)}:{line}: {text}"
             for name in project_modules() for line, text in private_imports(name)]
    assert not found, "underscored names imported from another module:\n" + "\n".join(found)


def test_no_source_file_passes_500_lines():
    long = [f"{path.relative_to(ROOT)}: {n} lines" for path in source_files() if (n := line_count(path)) > MAX_LINES]
    assert not long, f"source files over {MAX_LINES} lines (split them by responsibility):\n" + "\n".join(long)


def test_core_imports_neither_the_app_nor_the_gui_and_only_app_gui_imports_dearpygui():
    found = []
    for name, path in project_modules().items():
        in_core = name == "shapeinterp.core" or name.startswith("shapeinterp.core.")
        in_gui = name == GUI_PACKAGE or name.startswith(GUI_PACKAGE + ".")
        for line, source, _ in imports_of(name):
            where = f"{path.relative_to(ROOT)}:{line}: imports {source}"
            toolkit = source == GUI_TOOLKIT or source.startswith(GUI_TOOLKIT + ".")
            if in_core and (source == "shapeinterp.app" or source.startswith("shapeinterp.app.")):
                found.append(f"{where} (core/ must not import the app)")
            if toolkit and not in_gui:
                found.append(f"{where} (only app/gui/ may import {GUI_TOOLKIT})")
    assert not found, "\n".join(found)


# ----------------------------------------------------------------------------- the checks can fail


def test_a_cycle_is_found_and_named():
    graph = {"a": {"b": 3}, "b": {"c": 5}, "c": {"a": 7, "d": 1}, "d": {}}
    assert find_cycles(graph) == [["a", "b", "c", "a"]]
    assert described(graph, ["a", "b", "c", "a"]) == "a (line 3) -> b (line 5) -> c (line 7) -> a"
    assert find_cycles({"a": {"b": 1}, "b": {}}) == []


def targets(name, code):
    return {t for _, source, names in imports_of(name, ast.parse(code)) for t in project_targets(source, names)}


def test_relative_imports_resolve_to_the_modules_they_name():
    code = ("from . import signals, state\nfrom ..core import read_mesh, obj\nimport shapeinterp.app.info\n"
            "def f():\n    from .gui.view import run\n")
    assert targets("shapeinterp.app.scenes", code) == {
        "shapeinterp.app.signals", "shapeinterp.app.state", "shapeinterp.core", "shapeinterp.core.obj",
        "shapeinterp.app.info", "shapeinterp.app.gui.view"}
    # in a package's __init__, "." is the package itself; a name that is no module is the package's
    assert targets("shapeinterp.app.cli", "from . import dispatch, main") == {
        "shapeinterp.app.cli.dispatch", "shapeinterp.app.cli"}
    assert targets("shapeinterp.app.cli.dispatch", "from ...core import obj\nimport numpy") == {
        "shapeinterp.core.obj"}


@pytest.mark.parametrize("code, bad", [
    ("from .info import _summary", True),
    ("from ..core.obj import parse_obj as _parse", False),
    ("def f():\n    from shapeinterp.core.obj import _parse_fast\n", True),
    ("from . import __version__", False),
    ("from .cli import main", False),
    ("import numpy._core", False),  # not the project's
])
def test_private_imports_are_found(code, bad):
    assert bool(private_imports("shapeinterp.app.scenes", ast.parse(code))) == bad


def test_every_package_folder_is_installed():
    """A folder with an ``__init__.py`` under core/ or app/ is in pyproject's package list (else the wheel lacks it)."""
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    folders = {"shapeinterp." + ".".join(init.parent.relative_to(ROOT).parts)
               for top in ("core", "app") for init in (ROOT / top).rglob("__init__.py")}
    assert folders - listed == set(), f"packages missing from pyproject.toml: {sorted(folders - listed)}"
