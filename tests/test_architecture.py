"""The project's import graph: no cycles, no project imports inside functions, layers point one way.

Every module of the packages is read with ``ast`` (not imported); an import anywhere in a module,
at top level or inside a function, is an edge to the project module it names (``from X import Y``
names ``X.Y`` if that is a module, else ``X``).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("naohip", "gait", "agent", "mjsim", "config")
#: agent's layers, lowest first: a module may import its own layer and the ones before it
AGENT_LAYERS = ("errors", "model", "settings", "comm", "world", "skills", "runtime", "scenarios", "soccer",
                "optimise", "cli")


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> list[tuple[str, int, bool]]:
    """(imported project module, line, inside a function) for every import in the module."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: list[tuple[str, int, bool]] = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            inner = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.Import):
                for alias in child.names:
                    if alias.name in MODULES:
                        found.append((alias.name, child.lineno, in_function))
            elif isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:
                    base = ".".join(package.split(".")[: len(package.split(".")) - child.level + 1]
                                    + ([base] if base else []))
                for alias in child.names:
                    target = f"{base}.{alias.name}"
                    if target in MODULES:
                        found.append((target, child.lineno, in_function))
                    elif base in MODULES:
                        found.append((base, child.lineno, in_function))
            visit(child, inner)

    visit(tree, False)
    return found


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _cycles() -> list[list[str]]:
    """Strongly connected components with more than one module (or a self-import), Tarjan."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w, _, _ in GRAPH[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or any(t == v for t, _, _ in GRAPH[v]):
                out.append(sorted(comp))

    for v in GRAPH:
        if v not in index:
            strong(v)
    return out


def test_the_graph_sees_the_packages() -> None:
    """The walk finds the modules and their edges (a broken walk would pass everything below)."""
    assert {"agent.comm.parse", "agent.runtime.player", "gait.pose", "naohip.axes", "mjsim.server"} <= set(MODULES)
    assert any(t == "agent.comm.connection" for t, _, _ in GRAPH["agent.runtime.player"])
    assert any(t == "gait.pose" for t, _, _ in GRAPH["gait.swing"])


def test_no_import_cycles() -> None:
    assert _cycles() == []


def test_a_cycle_would_be_found(monkeypatch: pytest.MonkeyPatch) -> None:
    """The detector itself: an added back edge naohip.axes → naohip.model is reported."""
    monkeypatch.setitem(GRAPH, "naohip.axes", [*GRAPH["naohip.axes"], ("naohip.model", 1, True)])
    assert ["naohip.axes", "naohip.model"] in _cycles()


def test_no_project_imports_inside_functions() -> None:
    inside = [f"{m}:{ln} imports {t}" for m, edges in GRAPH.items() for t, ln, f in edges if f]
    assert inside == []


def test_layers_point_one_way() -> None:
    """math (naohip, gait) imports neither agent nor mjsim; agent never imports mjsim (TCP only)
    and its layers import only themselves and lower layers."""
    bad = []
    for m, edges in GRAPH.items():
        top = m.split(".")[0]
        for t, ln, _ in edges:
            ttop = t.split(".")[0]
            if top in ("naohip", "gait", "config") and ttop in ("agent", "mjsim"):
                bad.append(f"{m}:{ln} imports {t}")
            if top == "agent" and ttop == "mjsim":
                bad.append(f"{m}:{ln} imports {t}")
            if top == "agent" and ttop == "agent" and m != "agent" and t != "agent":
                here, there = m.split(".")[1], t.split(".")[1]
                if AGENT_LAYERS.index(there) > AGENT_LAYERS.index(here):
                    bad.append(f"{m}:{ln} imports {t} (layer {there} is above {here})")
    assert bad == []
