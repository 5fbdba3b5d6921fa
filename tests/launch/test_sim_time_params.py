"""Sim time and parameters in ROS conventions (issue 12 item 3), with real node processes.

- ``use_sim_time: true`` (params file or ``-p use_sim_time:=true``) is refused by every
  netmrac node with one line and exit 2: nothing hangs waiting for a /clock that never comes.
- Parameters carry descriptors (description, read-only, the validators' ranges): read back
  through the node's ``describe_parameters`` service, as ``ros2 param describe`` does.
- The recorder's path parameters are absolute; a relative or missing path is one line, exit
  2, and nothing is created (no stray bag in the directory it was started from).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml
from runtime_helpers import write_case

from netmrac.launch import child_environment, reserve_domain
from netmrac.launch.params_files import recorder_parameters, write_params_files
from netmrac.model.scenario import load_scenario
from netmrac.model.defaults import MAX_GAIN, MAX_WINDOW

pytestmark = [pytest.mark.ros, pytest.mark.system]

MODULES = {"agent_1": ["netmrac.agent.node", "--agents", "1"], "leader": ["netmrac.leader.node"],
           "recorder": ["netmrac.bag.recorder"]}
FILES = {"agent_1": "agents", "leader": "leader", "recorder": "recorder"}


def _params(tmp_path: Path, *, bag: str | None = None, scenario_file: str | None = None):
    """A run's params files (agents.yaml, leader.yaml, recorder.yaml) for a 3-agent star."""
    case = write_case(tmp_path, "star", 3)
    scenario = load_scenario(case)
    recorder = recorder_parameters(
        scenario, bag_path=bag or str(tmp_path / "run" / "bag"),
        scenario_file=scenario_file or str(case), graph_file=str(tmp_path / "star_3.yaml"),
        mode="sync", window=64, timeout=10.0, group=1, processes=5)
    return write_params_files(scenario, tmp_path / "params", mode="sync", window=64,
                              timeout=10.0, recorder=recorder)


def _run(node: str, params: Path, extra: list[str], domain, tmp_path: Path, *,
         cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
    argv = [sys.executable, "-m", *MODULES[node], "--ros-args", "--params-file", str(params),
            *extra]
    return subprocess.run(argv, env=env, cwd=cwd, capture_output=True, text=True, timeout=60,
                          pass_fds=[domain.fileno()])


def _one_error_line(proc: subprocess.CompletedProcess) -> str:
    assert "Traceback" not in proc.stdout + proc.stderr, proc.stderr
    errors = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(errors) == 1 and errors[0].startswith("error: "), proc.stderr
    return errors[0]


@pytest.mark.parametrize("how", ["params-file", "command-line"])
@pytest.mark.parametrize("node", sorted(MODULES))
def test_use_sim_time_is_refused_in_one_line(tmp_path, node, how):
    files = _params(tmp_path)
    path = files[FILES[node]]
    extra = []
    if how == "params-file":
        data = yaml.safe_load(path.read_text())
        data[node]["ros__parameters"]["use_sim_time"] = True
        path.write_text(yaml.safe_dump(data))
    else:
        extra = ["-p", "use_sim_time:=true"]
    with reserve_domain() as domain:
        proc = _run(node, path, extra, domain, tmp_path)
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    line = _one_error_line(proc)
    assert f"ros-params of {node}: use_sim_time: is true, but " in line
    assert "(allowed: false" in line
    assert not (tmp_path / "run").exists()       # the recorder created nothing


CLIENT = textwrap.dedent("""\
    import json, sys, time
    import rclpy
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import DescribeParameters, GetParameters, SetParameters
    rclpy.init()
    node = rclpy.create_node("describe_probe")
    target, names = sys.argv[1], sys.argv[2:]

    def call(srv_type, service, request):
        client = node.create_client(srv_type, f"/{target}/{service}")
        if not client.wait_for_service(timeout_sec=30.0):
            sys.exit(f"no /{target}/{service}")
        future = client.call_async(request)
        rclpy.spin_until_future_complete(node, future, timeout_sec=30.0)
        return future.result()

    described = call(DescribeParameters, "describe_parameters",
                     DescribeParameters.Request(names=names))
    out = {d.name: {"description": d.description, "read_only": d.read_only,
                    "float_range": [[r.from_value, r.to_value] for r in d.floating_point_range],
                    "int_range": [[r.from_value, r.to_value] for r in d.integer_range]}
           for d in described.descriptors}
    value = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=True)
    gamma = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=5.0)
    results = call(SetParameters, "set_parameters", SetParameters.Request(parameters=[
        Parameter(name="use_sim_time", value=value), Parameter(name=names[0], value=gamma)]))
    out["set"] = [[r.successful, r.reason] for r in results.results]
    print(json.dumps(out), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    """)


def test_descriptors_read_back_through_the_describe_parameters_service(tmp_path):
    files = _params(tmp_path)
    (tmp_path / "client.py").write_text(CLIENT)
    names = ["tuner.gamma", "sync.window", "leader_weight", "plant.den", "mode"]
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
        agent = subprocess.Popen([sys.executable, "-m", *MODULES["agent_1"], "--ros-args",
                                  "--params-file", str(files["agents"])], env=env,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                 pass_fds=[domain.fileno()])
        try:   # the agent waits for its neighbours (up to its start-up limit): serve it now
            client = subprocess.run([sys.executable, str(tmp_path / "client.py"), "agent_1",
                                     *names], env=env, capture_output=True, text=True,
                                    timeout=90, pass_fds=[domain.fileno()])
        finally:
            agent.send_signal(2)
            out, _ = agent.communicate(timeout=30)
    assert client.returncode == 0, client.stderr
    got = json.loads(client.stdout.strip().splitlines()[-1])
    for name in names:
        assert got[name]["read_only"] is True and got[name]["description"], got[name]
    assert got["tuner.gamma"]["float_range"] == [[0.0, MAX_GAIN]]      # the table's bounds
    assert got["leader_weight"]["float_range"] == [[0.0, 1.0]]
    assert got["sync.window"]["int_range"] == [[1, MAX_WINDOW]]       # the validator's bounds
    assert got["plant.den"]["float_range"] == got["mode"]["int_range"] == []
    assert "Eq. 1" in got["plant.den"]["description"] or "W_i" in got["plant.den"]["description"]
    (sim_ok, sim_reason), (gamma_ok, gamma_reason) = got["set"]
    assert not sim_ok and "use_sim_time" in sim_reason     # not at runtime either
    assert not gamma_ok and "read-only" in gamma_reason
    assert agent.returncode in (0, 130) and "Traceback" not in out, out
    # the node's messages are in the ROS log directory too (its logger), not only on stdout
    logged = "".join(p.read_text(errors="replace") for p in (tmp_path / "ros-log").glob("*"))
    assert "netmrac: created agent_1" in logged


def test_params_files_hold_absolute_paths(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    files = _params(tmp_path, bag="runs/x/bag", scenario_file="scenario.yaml")
    params = yaml.safe_load(files["recorder"].read_text())["recorder"]["ros__parameters"]
    assert params["bag.path"] == str(tmp_path / "runs/x/bag")
    assert params["run.scenario_file"] == str(tmp_path / "scenario.yaml")
    assert all(os.path.isabs(params[k]) for k in ("run.graph_file", "bag.path"))


def test_recorder_relative_or_missing_path_is_one_line_and_creates_nothing(tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    files = _params(tmp_path)
    path = files["recorder"]
    data = yaml.safe_load(path.read_text())
    section = data["recorder"]["ros__parameters"]
    with reserve_domain() as domain:
        section["bag.path"] = "runs/x/bag"               # a params file of the old kind
        path.write_text(yaml.safe_dump(data))
        proc = _run("recorder", path, [], domain, tmp_path, cwd=elsewhere)
        assert proc.returncode == 2, proc.stderr
        assert "bag.path: is the relative path 'runs/x/bag'" in _one_error_line(proc)
        section["bag.path"] = str(tmp_path / "run" / "bag")
        section["run.scenario_file"] = str(tmp_path / "gone.yaml")
        path.write_text(yaml.safe_dump(data))
        proc = _run("recorder", path, [], domain, tmp_path, cwd=elsewhere)
        assert proc.returncode == 2, proc.stderr
        line = _one_error_line(proc)
        assert "run.scenario_file: " in line and "gone.yaml" in line
    assert list(elsewhere.iterdir()) == [] and not (tmp_path / "run").exists()
