"""The package's layers import one way, as ``docs/architecture.md`` draws them.

Every ``import`` and ``from … import`` in every module of ``netmrac`` counts, including those
inside functions (an import moved into a function to dodge a cycle is still a dependency).
The declared order is the one drawn in ``docs/architecture.md`` ("The order"): a layer may
import itself and what it builds on, directly or through another layer; the drawing is the
transitive reduction of the real imports (every arrow used, none implied by others). The
module table of the same page ("Modules, and where ROS is imported") names every module and
where it imports ROS. The package root (``netmrac/__init__.py``, the public API, and
``netmrac/__main__.py``) stands above everything and nothing imports it.
"""
from __future__ import annotations

import ast
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "netmrac"
DOC = (ROOT / "docs" / "architecture.md").read_text()
ROOT_MODULES = {"netmrac", "netmrac.__main__"}
ROS_ROOTS = {"rclpy", "std_msgs", "sensor_msgs", "rosgraph_msgs", "builtin_interfaces",
             "rcl_interfaces", "rosidl_runtime_py", "rosbag2_py"}


def _declared_order() -> dict[str, set[str]]:
    """layer -> the layers it builds on directly, from the drawing of docs/architecture.md."""
    block = DOC.split("## The order", 1)[1].split("```", 2)[1]
    order = {}
    for line in block.strip().splitlines():
        layer, _, deps = line.partition("->")
        order[layer.strip()] = {d.strip() for d in deps.split(",") if d.strip()}
    return order


DECLARED = _declared_order()


def _below(layer: str) -> set[str]:
    """Every layer ``layer`` builds on, directly or not."""
    seen, todo = set(), list(DECLARED[layer])
    while todo:
        nxt = todo.pop()
        if nxt not in seen:
            seen.add(nxt)
            todo += DECLARED[nxt]
    return seen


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
    unknown = sorted(m for m in MODULES if m not in ROOT_MODULES and _layer(m) not in DECLARED)
    assert not unknown, f"modules outside the declared layers {sorted(DECLARED)}: {unknown}"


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
        elif there not in DECLARED:
            wrong.append(f"{target} (no such layer)")
        elif there != here and there not in _below(here):
            wrong.append(f"{target} ({there} is not below {here} in docs/architecture.md)")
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
    """The pure core (base, graph, model, sim) never imports rclpy or a ROS message package."""
    ros_roots = ROS_ROOTS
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


def _layer_edges() -> set[tuple[str, str]]:
    return {(_layer(m), _layer(t)) for m, targets in GRAPH.items() for t in targets
            if m not in ROOT_MODULES and t not in ROOT_MODULES and _layer(m) != _layer(t)}


def test_the_drawn_order_is_the_transitive_reduction_of_the_imports():
    """Every arrow drawn in docs/architecture.md is an import, and no arrow is missing or
    implied by two others (the drawing is the real partial order, not a wish)."""
    edges = _layer_edges()
    layers = {layer for edge in edges for layer in edge} | set(DECLARED)

    def reach(start, skip):
        seen, todo = set(), [b for a, b in edges if a == start and (a, b) != skip]
        while todo:
            nxt = todo.pop()
            if nxt not in seen:
                seen.add(nxt)
                todo += [b for a, b in edges if a == nxt]
        return seen

    reduction = {layer: {b for a, b in edges if a == layer and b not in reach(layer, (a, b))}
                 for layer in layers}
    assert reduction == DECLARED, {layer: (sorted(reduction.get(layer, ())),
                                           sorted(DECLARED.get(layer, ())))
                                   for layer in layers
                                   if reduction.get(layer) != DECLARED.get(layer)}


def _ros_import(path: Path) -> str:
    """"import" (a module-level import of ROS), "functions" (only inside functions), or ""."""
    tree = ast.parse(path.read_text())
    module_level: set[int] = set()

    def collect(body):
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                continue
            module_level.add(id(node))
            for field in ("body", "orelse", "finalbody"):
                collect(getattr(node, field, []) or [])
            for handler in getattr(node, "handlers", []) or []:
                collect(handler.body)

    collect(tree.body)
    found = set()
    for node in ast.walk(tree):
        names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                 else [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level
                 else [])
        if any(n.split(".")[0] in ROS_ROOTS for n in names):
            found.add("import" if id(node) in module_level else "functions")
    return "import" if "import" in found else "functions" if found else ""


def _module_table() -> dict[str, tuple[set, set, set]]:
    """layer -> (modules, ROS at import, ROS in functions) from docs/architecture.md."""
    section = DOC.split("## Modules, and where ROS is imported", 1)[1].split("\n## ", 1)[0]
    table = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0].startswith("`"):
            names = [{n.strip() for n in c.split(",") if n.strip()} for c in cells[1:]]
            table[cells[0].strip("`")] = tuple(names)
    return table


def test_the_module_table_names_every_module_and_where_it_imports_ros():
    """docs/architecture.md's module table is the package as it is, per module."""
    table = _module_table()
    actual: dict[str, tuple[set, set, set]] = {}
    for module, path in MODULES.items():
        if module in ROOT_MODULES or path.name == "__init__.py":
            continue
        name = module.split(".")[-1]
        modules, at_import, in_functions = actual.setdefault(_layer(module), (set(), set(), set()))
        modules.add(name)
        kind = _ros_import(path)
        if kind == "import":
            at_import.add(name)
        elif kind == "functions":
            in_functions.add(name)
    assert table == actual, {layer: (table.get(layer), actual.get(layer))
                             for layer in set(table) | set(actual)
                             if table.get(layer) != actual.get(layer)}


def test_the_tests_mirror_the_layers():
    """tests/<layer>/ holds the tests of netmrac.<layer>: one folder per layer that has tests,
    no folder named after the old design-card prefix, and every test folder is a layer or one
    of the named cross-cutting suites (tests/README.md)."""
    cross_cutting = {"bad_inputs", "benchmarks", "cli", "compat", "docker", "multihost",
                     "packaging", "reliability", "ros_ws", "scripts"}
    folders = {p.name for p in (ROOT / "tests").iterdir()
               if p.is_dir() and p.name != "__pycache__" and any(p.glob("test_*.py"))}
    layers = set(DECLARED)
    assert not {f for f in folders if f.startswith("netmrac_")}
    assert folders - layers <= cross_cutting, folders - layers - cross_cutting
    # every layer with code of its own has its folder (cli: tests/cli; paper: tests/paper)
    assert layers - folders == set(), layers - folders
    for name in cross_cutting & folders:
        assert f"tests/{name}/" in (ROOT / "tests" / "README.md").read_text(), name
