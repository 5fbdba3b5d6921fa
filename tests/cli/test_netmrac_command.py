"""The ``netmrac`` command as a user runs it: the console script and ``python -m netmrac``."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

import netmrac
from netmrac.cli.main import COMMANDS
from netmrac.graph.graph import read_graph

pytestmark = pytest.mark.system

ROOT = Path(__file__).resolve().parents[2]
CONSOLE_SCRIPT = Path(sys.executable).with_name("netmrac")


def netmrac_command(*args, module: bool = False, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """Run ``netmrac ARGS`` (the installed console script) or ``python -m netmrac ARGS``."""
    if module:
        argv = [sys.executable, "-m", "netmrac"]
    else:
        assert CONSOLE_SCRIPT.exists(), (
            f"{CONSOLE_SCRIPT} is missing: reinstall the package (pip install -e '.[ros,test]')")
        argv = [str(CONSOLE_SCRIPT)]
    return subprocess.run(argv + [str(a) for a in args], capture_output=True, text=True,
                          cwd=cwd, timeout=120)


@pytest.mark.parametrize("module", [False, True], ids=["console-script", "python-m"])
def test_version(module: bool) -> None:
    res = netmrac_command("--version", module=module)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == f"netmrac {netmrac.__version__}"


@pytest.mark.parametrize("module", [False, True], ids=["console-script", "python-m"])
def test_help_lists_the_eight_subcommands(module: bool) -> None:
    res = netmrac_command("--help", module=module)
    assert res.returncode == 0, res.stderr
    listed = {line.split()[0] for line in res.stdout.splitlines()
              if line.startswith("    ") and line.split()}
    assert set(COMMANDS) == {"simulate", "launch", "analyze", "replay", "info", "paper", "graph",
                             "compose"}
    assert set(COMMANDS) <= listed, res.stdout
    for flag in ("--version", "--quiet", "--verbose"):
        assert flag in res.stdout


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_subcommand_has_help(command: str) -> None:
    res = netmrac_command(command, "--help")
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith(f"usage: netmrac {command} ")


def test_simulate_a_shipped_scenario_by_name_prints_the_norms_json() -> None:
    res = netmrac_command("simulate", "paper_m1", "--duration", "1", "--json")
    assert res.returncode == 0, res.stderr
    report = json.loads(res.stdout)
    for part in (report, report["tracking"]):
        assert set(part["network"]) == {"l2", "linf", "l2_sampled"}
        assert set(part["agents"]) == {"1"}
    assert report["meta"]["duration"] == 1.0


def test_simulate_with_a_shipped_graph_by_name() -> None:
    res = netmrac_command("simulate", "paper_m1", "--graph", "star_5", "--duration", "0.5",
                          "--json")
    assert res.returncode == 0, res.stderr
    assert set(json.loads(res.stdout)["agents"]) == {"1", "2", "3", "4", "5"}


def test_verbose_details_go_to_stderr_and_json_stays_clean() -> None:
    res = netmrac_command("-v", "simulate", "paper_m1", "--duration", "0.5", "--json")
    assert res.returncode == 0, res.stderr
    json.loads(res.stdout)
    assert "simulated" in res.stderr and "paper_m1.yaml" in res.stderr


def test_graph_prints_a_valid_graph(tmp_path: Path) -> None:
    res = netmrac_command("graph", "star", "5")
    assert res.returncode == 0, res.stderr
    path = tmp_path / "star.yaml"
    path.write_text(res.stdout)
    graph = read_graph(path)
    assert graph.m == 5 and graph.name == "star-5"


def test_compose_writes_a_compose_file(tmp_path: Path) -> None:
    out = tmp_path / "deploy" / "compose.yaml"
    res = netmrac_command("compose", "paper_m1", "--duration", "1", "-o", out, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    doc = yaml.safe_load(out.read_text())
    assert list(doc["services"]) == ["recorder", "agent_1", "leader"]
    assert (out.parent / "params" / "agents.yaml").exists()
    assert res.stdout.startswith(f"wrote {out} (3 services)")


@pytest.mark.parametrize("args, phrase", [
    (["simulate", "paper_m1", "--bogus"], "unrecognized arguments: --bogus"),
    (["simulate", "no_such_scenario"], "no_such_scenario"),
    (["graph", "star", "0"], "M: is 0"),
    (["bogus"], "invalid choice: 'bogus'"),
    ([], "the following arguments are required: COMMAND"),
    (["-q", "-v", "graph", "star", "3"], "not allowed with argument"),
], ids=["unknown-option", "unknown-scenario", "zero-agents", "unknown-command", "no-command",
        "quiet-and-verbose"])
def test_bad_argument_is_one_line_and_exit_2(args: list[str], phrase: str) -> None:
    res = netmrac_command(*args)
    assert res.returncode == 2, res.stdout + res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    assert phrase in lines[0] and "Traceback" not in res.stderr


def test_a_script_shim_keeps_its_old_name_in_messages() -> None:
    res = subprocess.run([sys.executable, str(ROOT / "scripts" / "make_graph.py"), "star", "0"],
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert res.returncode == 2
    assert res.stderr.strip() == "error: make_graph.py: M: is 0 (allowed: a number of agents >= 1)"
    usage = subprocess.run([sys.executable, str(ROOT / "scripts" / "launch.py"), "--help"],
                           capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert usage.returncode == 0 and usage.stdout.startswith("usage: launch.py ")
