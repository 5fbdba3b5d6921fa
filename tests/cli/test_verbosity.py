"""``-q`` and ``-v`` mean the same for every subcommand, before or after its name.

Each subcommand runs three times (default, ``-q``, ``-v``) in identical working directories:
``netmrac.cli.main.main`` in this process (``launch`` still starts its nodes as processes),
``replay`` in a process of its own (it starts rclpy). With numbers, run-folder stamps and the
working directory masked, the lines of ``-q`` are a subset of the default's, which are a
subset of ``-v``'s; ``-q`` keeps the results (the table, the YAML, the published count) and
drops status lines where the command has any (``wrote ...``, the nodes' output); ``-v`` adds
details. ``netmrac -q CMD`` and ``netmrac CMD -q`` print the same (one code path: checked for
simulate, which also writes its files under ``-q``).
"""
from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

from netmrac.cli.main import COMMANDS, main

HAS_ROS = importlib.util.find_spec("rclpy") is not None

CASES = {
    # command: (arguments, a line every mode prints (the result), default prints more than -q)
    "simulate": (["paper_m1", "--duration", "0.1"], "network", False),   # + --plot below
    "graph": (["star", "3"], "weights", False),
    "compose": (["paper_m1", "-o", "c/compose.yaml"], None, True),
    "paper": (["--table", "t3", "--duration", "0.1", "--error-form", "local", "--out", "p"],
              "Star", True),
    "analyze": (["{bag}"], "network", False),
    "launch": (["paper_m1", "--duration", "0.05", "--out", "runs"], "network", True),
    "replay": (["{bag}"], "published", True),
    "info": (["{bag}"], "Topic:", False),
}
ROS_COMMANDS = {"launch", "replay", "analyze", "info"}   # analyze, info read a launched run's bag


def masked(out: str, err: str, cwd: Path) -> set[str]:
    text = (out + err).replace(str(cwd), "<cwd>")
    lines = (re.sub(r"\d+(\.\d+)?", "#", line).rstrip() for line in text.splitlines())
    return {line for line in lines if line.strip()}


def in_process(args: list[str], cwd: Path, capsys, monkeypatch) -> set[str]:
    """``netmrac ARGS`` through its entry point, in ``cwd``; the masked output lines."""
    cwd.mkdir(parents=True, exist_ok=True)
    monkeypatch.chdir(cwd)
    capsys.readouterr()
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    assert done.value.code in (0, None), (args, out.out[-2000:], out.err[-2000:])
    return masked(out.out, out.err, cwd)


def replay_process(args: list[str], cwd: Path) -> set[str]:
    """``python -m netmrac ARGS`` (a replay) on a domain of its own."""
    from netmrac.launch import child_environment, reserve_domain

    cwd.mkdir(parents=True, exist_ok=True)
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=cwd / "ros-log")
        done = subprocess.run([sys.executable, "-m", "netmrac", *args], cwd=cwd, env=env,
                              capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, (args, done.stdout[-2000:], done.stderr[-2000:])
    return masked(done.stdout, done.stderr, cwd)


@pytest.fixture(scope="module")
def bag(tmp_path_factory) -> Path:
    """A launched run's bag (paper_m1, 0.05 s)."""
    if not HAS_ROS:
        pytest.skip("needs rclpy (the [ros] extra)")
    from netmrac.launch.run import LaunchOptions, launch
    from netmrac.model.scenario import load_scenario

    root = tmp_path_factory.mktemp("launched")
    result = launch(load_scenario("paper_m1", duration=0.05),
                    LaunchOptions(out=root / "runs", echo=False))
    assert result.code == 0, result.failures
    return result.bag


def test_every_subcommand_is_covered() -> None:
    assert set(CASES) == set(COMMANDS)


@pytest.mark.system
@pytest.mark.slow
@pytest.mark.parametrize("command", [pytest.param(c, marks=pytest.mark.ros)
                                     if c in ROS_COMMANDS else c for c in CASES])
def test_quiet_and_verbose_mean_the_same_everywhere(command, tmp_path, request, capsys,
                                                   monkeypatch) -> None:
    args, result, has_status = CASES[command]
    if command in ROS_COMMANDS and not HAS_ROS:
        pytest.skip("needs rclpy (the [ros] extra)")
    if "{bag}" in args:
        args = [str(request.getfixturevalue("bag")) if a == "{bag}" else a for a in args]
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("ROS_LOG_DIR", str(tmp_path / "ros-log"))
    modes = {"default": [], "quiet": ["-q"], "verbose": ["-v"]}

    def run(mode: str, argv: list[str]) -> set[str]:
        if command == "replay":
            return replay_process(argv, tmp_path / mode)
        return in_process(argv, tmp_path / mode, capsys, monkeypatch)

    lines = {mode: run(mode, [*flags, command, *args]) for mode, flags in modes.items()}
    if command == "simulate":
        lines["quiet-after"] = run("quiet-after", [command, *args, "-q"])
        assert lines["quiet"] == lines["quiet-after"]
        plots = {mode: run(f"{mode}-plot", [*flags, command, *args, "--plot", "figs"])
                 for mode, flags in (("default", []), ("quiet", ["-q"]))}
        pngs = sorted(p.name for p in (tmp_path / "default-plot" / "figs").glob("*.png"))
        assert sorted(p.name for p in (tmp_path / "quiet-plot" / "figs").iterdir()) == pngs
        wrote = [ln for ln in plots["default"] if ln.startswith("wrote ")]
        assert len(wrote) == len(pngs) >= 3 and plots["quiet"] == plots["default"] - set(wrote)
    assert lines["quiet"] <= lines["default"] <= lines["verbose"], lines
    assert len(lines["verbose"]) > len(lines["default"]), "-v adds no detail"
    if has_status:
        assert len(lines["default"]) > len(lines["quiet"]), "-q drops nothing"
    assert not any(line.startswith("wrote") for line in lines["quiet"]), lines["quiet"]
    if result:
        assert any(result in line for line in lines["quiet"]), lines["quiet"]
    assert not any(line.startswith("[") for line in lines["quiet"]), "node output under -q"
