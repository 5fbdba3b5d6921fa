"""The package's layers import one way, and no module imports itself through a cycle.

Every ``import`` and ``from … import`` in every module of ``netmrac`` counts, including those
inside functions (an import moved into a function to dodge a cycle is still a dependency).
The declared order is the one of ``docs/architecture.md``::

    base ← graph ← model ← wire ← {agent, leader} ← sim ← bag ← analysis ← launch ← paper ← cli

A module may import its own layer and the layers to its left; ``agent`` and ``leader`` are
siblings and do not import each other. The package root (``netmrac/__init__.py``, the public
API, and ``netmrac/__main__.py``) stands above everything and nothing imports it.
"""
from __future__ import annotations

import ast
import os
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "netmrac"

LAYERS = ["base", "graph", "model", "wire", ("agent", "leader"), "sim", "bag", "analysis",
          "launch", "paper", "cli"]
RANK = {name: rank for rank, entry in enumerate(LAYERS)
        for name in (entry if isinstance(entry, tuple) else (entry,))}
ROOT_MODULES = {"netmrac", "netmrac.__main__"}


def _modules() -> dict[str, Path]:
    """Module name -> file, following the symlinked design-card folders (agent, leader, graph)."""
    found = {}
    for directory, _, files in os.walk(PACKAGE, followlinks=True):
        for name in files:
            if not name.endswith(".py"):
                continue
            path = Path(directory) / name
            parts = ("netmrac",) + path.relative_to(PACKAGE).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join(parts)] = path
    return found


MODULES = _modules()


def _imports(module: str, path: Path) -> set[str]:
    """The netmrac modules ``module`` imports (a ``from P import name`` of a submodule counts
    as an import of that submodule, not of the package P)."""
    tree = ast.parse(path.read_text(), str(path))
    is_package = path.name == "__init__.py"
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.split(".")[0] == "netmrac")
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".")
                base = base if is_package else base[:-1]
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "netmrac":
                continue
            subs = {f"{target}.{a.name}" for a in node.names} & MODULES.keys()
            if subs:
                out.update(subs)
            if len(subs) < len(node.names):
                out.add(target)
    return {name for name in out if name != module}


GRAPH = {module: _imports(module, path) for module, path in MODULES.items()}


def _layer(module: str) -> str | None:
    return None if module in ROOT_MODULES else module.split(".")[1]


def test_every_module_belongs_to_a_declared_layer():
    unknown = sorted(m for m in MODULES if m not in ROOT_MODULES and _layer(m) not in RANK)
    assert not unknown, f"modules outside the declared layers {LAYERS}: {unknown}"


@pytest.mark.parametrize("module", sorted(GRAPH))
def test_imports_follow_the_declared_order(module):
    if module in ROOT_MODULES:
        return
    here = _layer(module)
    wrong = []
    for target in sorted(GRAPH[module]):
        there = _layer(target)
        if target in ROOT_MODULES:
            wrong.append(f"{target} (the public API; import the layer module instead)")
        elif there not in RANK:
            wrong.append(f"{target} (no such layer)")
        elif RANK[there] > RANK[here] or (RANK[there] == RANK[here] and there != here):
            wrong.append(f"{target} ({there} is not below {here})")
    assert not wrong, f"{module} imports against the layer order: {wrong}"


def test_there_is_no_import_cycle():
    """Tarjan's strongly connected components over the module graph: all of size one."""
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in GRAPH.get(v, ()):
            if w not in GRAPH:
                continue
            if w not in index:
                visit(w)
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
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(GRAPH):
        if v not in index:
            visit(v)
    assert not cycles, f"import cycles: {cycles}"


def test_the_checker_sees_imports_inside_functions(tmp_path):
    """The graph is built from every import statement, not only the module-level ones."""
    source = tmp_path / "probe.py"
    source.write_text("def f():\n    from netmrac.sim.network import simulate\n"
                      "    from netmrac.bag import reader, NOT_A_MODULE\n")
    assert _imports("netmrac.base.probe", source) == {"netmrac.sim.network",
                                                      "netmrac.bag.reader", "netmrac.bag"}


def test_the_pure_core_imports_no_ros():
    """Nothing below the node modules imports rclpy or a ROS message package."""
    ros_roots = {"rclpy", "std_msgs", "sensor_msgs", "rosgraph_msgs", "builtin_interfaces",
                 "rcl_interfaces", "rosidl_runtime_py"}
    core = ("base", "graph", "model", "sim")
    offenders = []
    for module, path in MODULES.items():
        if module in ROOT_MODULES or _layer(module) not in core:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            offenders += [f"{module}: {n}" for n in names if n.split(".")[0] in ros_roots]
    assert not offenders, offenders


def test_the_agents_core_and_the_params_files_load_no_ros():
    """The agent's mathematics (one core, a group's core, its driver's counting helpers) and
    the launcher's params files import without loading rclpy (a node loads it when it runs)."""
    import subprocess
    import sys
    code = ("import sys; import netmrac.agent.core, netmrac.agent.group, "
            "netmrac.agent.rounds, netmrac.agent.params, netmrac.launch.params_files; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('rclpy', 'std_msgs', 'sensor_msgs')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]", out
