"""``-q`` and ``-v`` mean the same for every subcommand, before or after its name.

Each subcommand runs in a real process three times (default, ``-q``, ``-v``) in identical
working directories. With numbers and run-folder stamps masked, the lines of ``-q`` are a
subset of the default's, which are a subset of ``-v``'s; ``-q`` keeps the results (the table,
the YAML, the published count) and drops status lines where the command has any; ``-v`` adds
details. ``netmrac -q CMD`` and ``netmrac CMD -q`` print the same (one code path: checked
for simulate).
"""
from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from contextlib import ExitStack
from pathlib import Path

import pytest

from netmrac.cli.main import COMMANDS

CONSOLE = [sys.executable, "-m", "netmrac"]
HAS_ROS = importlib.util.find_spec("rclpy") is not None

CASES = {
    # command: (arguments, a line every mode prints (the result), default prints more than -q)
    "simulate": (["paper_m1", "--duration", "0.1", "--plot", "figs"], "network", True),
    "graph": (["star", "3"], "weights", False),
    "compose": (["paper_m1", "-o", "c/compose.yaml"], None, True),
    "paper": (["--table", "t3", "--duration", "0.1", "--error-form", "local", "--out", "p"],
              "Star", True),
    "analyze": (["{bag}"], "network", False),
    "launch": (["paper_m1", "--duration", "0.05", "--out", "runs"], "network", True),
    "replay": (["{bag}"], "published", True),
}
ROS_COMMANDS = {"launch", "replay", "analyze"}     # analyze reads a launched run's bag


def masked(done: subprocess.CompletedProcess[str], cwd: Path) -> set[str]:
    text = (done.stdout + done.stderr).replace(str(cwd), "<cwd>")
    lines = (re.sub(r"\d+(\.\d+)?", "#", line).rstrip() for line in text.splitlines())
    return {line for line in lines if line.strip()}


def run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    """``python -m netmrac ARGS`` in ``cwd``; a replay goes to a domain of its own."""
    cwd.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "MPLBACKEND": "Agg", "ROS_LOG_DIR": str(cwd / "ros-log")}
    with ExitStack() as stack:
        if "replay" in args:
            from netmrac.launch import child_environment, reserve_domain

            domain = stack.enter_context(reserve_domain())
            env = child_environment(domain.domain_id, log_dir=cwd / "ros-log", base=env)
        done = subprocess.run(CONSOLE + args, cwd=cwd, capture_output=True, text=True,
                              timeout=300, env=env)
    assert done.returncode == 0, (args, done.stdout[-2000:], done.stderr[-2000:])
    return done


@pytest.fixture(scope="module")
def bag(tmp_path_factory) -> Path:
    if not HAS_ROS:
        pytest.skip("needs rclpy (the [ros] extra)")
    root = tmp_path_factory.mktemp("launched")
    run(["-q", "launch", "paper_m1", "--duration", "0.05", "--out", "runs"], root)
    (found,) = root.glob("runs/*/bag")
    return found


def test_every_subcommand_is_covered() -> None:
    assert set(CASES) == set(COMMANDS)


@pytest.mark.system
@pytest.mark.slow
@pytest.mark.parametrize("command", [pytest.param(c, marks=pytest.mark.ros)
                                     if c in ROS_COMMANDS else c for c in CASES])
def test_quiet_and_verbose_mean_the_same_everywhere(command, tmp_path, request) -> None:
    args, result, has_status = CASES[command]
    if "{bag}" in args:
        args = [str(request.getfixturevalue("bag")) if a == "{bag}" else a for a in args]
    if command == "launch" and not HAS_ROS:
        pytest.skip("needs rclpy (the [ros] extra)")
    out = {mode: run([*flags, command, *args], tmp_path / mode)
           for mode, flags in (("default", []), ("quiet", ["-q"]), ("verbose", ["-v"]))}
    if command == "simulate":        # the position is one code path (netmrac.cli.main)
        out["quiet-after"] = run([command, *args, "-q"], tmp_path / "quiet-after")
    lines = {mode: masked(done, tmp_path / mode) for mode, done in out.items()}
    assert lines["quiet"] <= lines["default"] <= lines["verbose"], lines
    assert lines["quiet"] == lines.get("quiet-after", lines["quiet"])
    assert len(lines["verbose"]) > len(lines["default"]), "-v adds no detail"
    if has_status:
        assert len(lines["default"]) > len(lines["quiet"]), "-q drops nothing"
    if result:
        assert any(result in line for line in lines["quiet"]), lines["quiet"]
    assert not any(line.startswith("[") for line in lines["quiet"]), "node output under -q"
