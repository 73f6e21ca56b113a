"""The package's imports run one way: no cycles, and no module imports from a layer above its own.

Every import counts (module level, inside functions, under TYPE_CHECKING): a
cycle of any of them is a layer that leans on the one above it. Issue 34
measured 2 cycles (estimate, study, study_checks, sweep; bench, scoring)
before they were broken.
"""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "gslrun"


def _modules() -> dict[str, Path]:
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        found[name] = path
    return found


def _imports(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1] + ([node.module] if node.module else []))
            for alias in node.names:
                target = f"{base}.{alias.name}"
                out.add(target if target in modules else base)
        elif isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
    return {m for m in out if m in modules and m != name}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_cycle_finder_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_package_has_no_import_cycle():
    modules = _modules()
    graph = {name: _imports(name, path, modules) for name, path in modules.items()}
    assert sum(map(len, graph.values())) > len(graph)  # the graph was read (imports found)
    found = cycles(graph)
    assert found == [], "import cycles (break them by moving what both need one layer down): " + "; ".join(
        " <-> ".join(c) for c in found
    )


#: gslrun's layers, bottom to top (docs/reference/layout.md). gslrun/errors.py and
#: gslrun/__init__.py sit below them all.
LAYERS = ("io", "law", "model", "scene", "store", "run", "plan", "batch", "calibration", "analysis", "cli")
BASE = {"gslrun", "gslrun.errors"}


def _layer(module: str) -> int:
    parts = module.split(".")
    if module in BASE:
        return -1
    assert len(parts) > 1 and parts[1] in LAYERS, f"{module}: in no layer (docs/reference/layout.md lists them)"
    return LAYERS.index(parts[1])


def upward(graph: dict[str, set[str]]) -> list[str]:
    """Every import that reaches a layer above the importer's, or that the base makes of a layer."""
    return sorted(f"{m} -> {d}" for m, deps in graph.items() for d in deps if _layer(d) > _layer(m))


def test_the_layer_check_finds_an_upward_import():
    assert upward({"gslrun.io.numbers": {"gslrun.law.gsl"}, "gslrun.law.gsl": {"gslrun.io.numbers"}}) == [
        "gslrun.io.numbers -> gslrun.law.gsl"
    ]
    assert upward({"gslrun.errors": {"gslrun.io.numbers"}}) == ["gslrun.errors -> gslrun.io.numbers"]
    assert upward({"gslrun.cli.tools": {"gslrun.io.numbers", "gslrun.errors"}}) == []


def test_every_module_is_in_a_layer_and_imports_run_down_the_layers():
    modules = _modules()
    graph = {name: _imports(name, path, modules) for name, path in modules.items()}
    found = upward(graph)
    assert found == [], (
        "imports that run up the layers (move what both need down, or the importer up; "
        "docs/reference/layout.md): " + "; ".join(found)
    )
