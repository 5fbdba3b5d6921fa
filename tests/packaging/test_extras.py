"""Every third-party module netmrac imports has a known install, and a missing one is one line.

The table :data:`netmrac.base.extras.PROVIDERS` is checked against the code (every import of
a module the standard library lacks) and against pyproject.toml (every module's distribution
is a requirement of the plain install or of the extra the table names). Then every kind of
entry point (the ``netmrac`` command and its subcommands, ``python -m`` of the nodes, the
scripts) runs in a real process with one of those modules made unimportable: the output is one
``error:`` line naming the module and the install command, never a traceback.
"""
from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from netmrac.base.extras import PROVIDERS, install_command

ROOT = Path(__file__).resolve().parents[2]

BLOCKER = """\
import runpy, sys
blocked = set(sys.argv[1].split(","))
class Blocked:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in blocked:
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
sys.meta_path.insert(0, Blocked())
kind, target = sys.argv[2], sys.argv[3]
sys.argv = [target] + sys.argv[4:]
if kind == "-m":
    runpy.run_module(target, run_name="__main__", alter_sys=True)
else:
    runpy.run_path(target, run_name="__main__")
"""
"""Runs a module (-m) or a script (-p) with some top-level modules unimportable."""


def imported_modules() -> dict[str, set[str]]:
    """Top-level module -> files of the netmrac package (through its symlinks) importing it."""
    found: dict[str, set[str]] = {}
    for folder, dirs, files in os.walk(ROOT / "netmrac", followlinks=True):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        for name in files:
            if not name.endswith(".py"):
                continue
            path = Path(folder, name)
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names = [node.module]
                else:
                    continue
                for module in names:
                    found.setdefault(module.split(".")[0], set()).add(
                        str(path.relative_to(ROOT)))
    return found


def requirement_names(requirements: list[str]) -> set[str]:
    return {re.split(r"[<>=!~;\[ ]", r, maxsplit=1)[0].strip().lower() for r in requirements}


def test_every_third_party_import_has_a_provider() -> None:
    third_party = {m: files for m, files in imported_modules().items()
                   if m not in sys.stdlib_module_names and m != "netmrac" and m != "__future__"}
    unknown = {m: sorted(files) for m, files in third_party.items() if m not in PROVIDERS}
    assert not unknown, f"add to netmrac.base.extras.PROVIDERS: {unknown}"


def test_every_provider_is_a_requirement_of_its_extra() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    groups = {"": requirement_names(project["dependencies"])}
    groups |= {extra: requirement_names(reqs)
               for extra, reqs in project["optional-dependencies"].items()}
    for module, (distribution, extra) in PROVIDERS.items():
        if extra is None:            # optional, in no extra a user installs ([test] may test it)
            assert not any(distribution.lower() in g for name, g in groups.items()
                           if name != "test"), module
            continue
        assert extra in groups, f"{module}: no extra [{extra}] in pyproject.toml"
        assert distribution.lower() in groups[extra], \
            f"{module}: {distribution} is not a requirement of [{extra or 'the plain install'}]"


def test_the_bag_readers_come_with_the_plain_install() -> None:
    """analyze/replay/load_run of a sqlite3 or converted bag need rosbags: not an extra."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert {"rosbags", "mcap"} <= requirement_names(project["dependencies"])
    assert PROVIDERS["rosbags"] == ("rosbags", "")


def run_blocked(blocked: str, kind: str, target: str, *args: str,
                cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env["MPLBACKEND"] = "Agg"
    return subprocess.run([sys.executable, "-c", BLOCKER, blocked, kind, target, *args],
                          cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


CASES = [
    # (blocked modules, how to run, target, arguments)
    ("rclpy", "-m", "netmrac", ["launch", "paper_m1", "--duration", "0.05"]),
    ("rclpy", "-m", "netmrac", ["replay", "{bag}"]),
    ("rclpy", "-m", "netmrac.agent.node", ["--agents", "1"]),
    ("rclpy", "-m", "netmrac.leader.node", []),
    ("rclpy", "-m", "netmrac.bag.recorder", []),
    ("rclpy", "-m", "netmrac.launch.replay", ["{bag}"]),
    ("rclpy", "-p", "scripts/launch.py", ["paper_m1"]),
    ("sensor_msgs,std_msgs", "-m", "netmrac.agent.node", ["--agents", "1"]),
    ("rosbags", "-m", "netmrac", ["analyze", "{bag}", "--scenario", "paper_m1"]),
    ("rosbags", "-p", "scripts/analyze.py", ["{bag}", "--scenario", "paper_m1"]),
    ("matplotlib", "-m", "netmrac", ["simulate", "paper_m1", "--duration", "0.1",
                                     "--plot", "figs"]),
    ("numpy", "-m", "netmrac", ["simulate", "paper_m1"]),
    ("yaml", "-m", "netmrac", ["graph", "star", "3"]),
]


@pytest.mark.system
@pytest.mark.slow
@pytest.mark.parametrize("blocked, kind, target, args", CASES,
                         ids=[f"{c[0]}-{c[2]}-{(c[3] or ['-'])[0]}" for c in CASES])
def test_a_missing_module_is_one_line_naming_the_install(blocked, kind, target, args,
                                                         sqlite_bag, tmp_path) -> None:
    argv = [a.format(bag=sqlite_bag) for a in args]
    script = str(ROOT / target) if kind == "-p" else target
    done = run_blocked(blocked, kind, script, *argv, cwd=tmp_path)
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 1, (done.returncode, done.stdout[-2000:], done.stderr[-2000:])
    assert "Traceback" not in done.stderr and len(lines) == 1, done.stderr[-3000:]
    (line,) = lines
    module, (_, extra) = next((m, PROVIDERS[m]) for m in blocked.split(",")
                              if f"({m} is not installed)" in line)
    assert line.startswith("error: ") and install_command(extra, PROVIDERS[module][0]) in line, line
    if "launch" in args:
        assert not (tmp_path / "runs").exists(), "the launcher made a run folder first"


def test_a_missing_module_outside_netmrac_keeps_its_traceback(tmp_path) -> None:
    """The hook changes only what netmrac's own code raised: a user's import error stays."""
    code = "import netmrac; import rclpy"
    env = dict(os.environ)
    done = subprocess.run([sys.executable, "-c", BLOCKER.replace(
        'kind, target = sys.argv[2], sys.argv[3]', f'exec({code!r}); raise SystemExit(0)'),
        "rclpy"], env=env, capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert done.returncode == 1 and "Traceback" in done.stderr, done.stderr
