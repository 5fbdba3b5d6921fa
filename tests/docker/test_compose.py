"""scripts/make_compose.py: the compose file against the scenario, and its services run for real.

No Docker engine runs here. The generated YAML is checked against the scenario (one service
per node, commands, params, environment, volumes), and ``docker compose up`` is emulated:
every service's command goes through docker/entrypoint.sh with the Dockerfile's ENV plus the
service's environment, in a working directory laid out like the container's, with the project
venv standing in for the image's /opt/venv. Only host networking can run here (bridge mode's
multicast would leave the machine).
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from dockerfile_replay import ROOT, Rebase, exec_form, image_environment, parse_dockerfile

from netmrac.agent.params import agent_parameters, without_empty_lists
from netmrac.model.scenario import load_scenario
from netmrac.launch import ChildSpec, Supervisor, cleanup_shm, reserve_domain, snapshot_shm
from netmrac.wire import run_topics

SCRIPT = ROOT / "scripts" / "make_compose.py"


def make_compose(*args: str | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=60)


def written(tmp_path: Path, *args: str | Path) -> tuple[dict, Path]:
    out = tmp_path / "deploy" / "compose.yaml"
    done = make_compose(*args, "-o", out, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    return yaml.safe_load(out.read_text()), out.parent


def params(directory: Path, name: str) -> dict:
    return yaml.safe_load((directory / "params" / f"{name}.yaml").read_text())


@pytest.mark.system
def test_bridge_compose_has_one_service_per_node(tmp_path: Path) -> None:
    scenario_path = ROOT / "netmrac/data/scenarios/default.yaml"
    doc, directory = written(tmp_path, scenario_path, "--duration", "1")
    scenario = load_scenario(scenario_path, duration=1.0)
    agents = [f"agent_{i}" for i in range(1, scenario.m + 1)]
    assert list(doc["services"]) == ["recorder", *agents, "leader"]
    for i, name in enumerate(agents, 1):
        assert doc["services"][name]["command"] == [
            "agent", "--agents", str(i), "--ros-args", "--params-file", "params/agents.yaml"]
    for node in ("leader", "recorder"):
        assert doc["services"][node]["command"] == [
            node, "--ros-args", "--params-file", f"params/{node}.yaml"]
    assert doc["services"]["leader"]["depends_on"] == ["recorder", *agents]
    assert doc["networks"] == {"netmrac": {"driver": "bridge"}}
    for spec in doc["services"].values():
        assert spec["image"] == "netmrac:latest" and spec["working_dir"] == "/netmrac"
        assert spec["networks"] == ["netmrac"] and "network_mode" not in spec
        assert spec["volumes"] == ["./params:/netmrac/params:ro", "./out:/netmrac/out"]
        assert spec["environment"]["ROS_DOMAIN_ID"] == "42"
        assert spec["environment"]["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
        assert spec["environment"]["FASTRTPS_DEFAULT_PROFILES_FILE"] == \
            "params/fastdds-profile.xml"
    # the params files are the scenario's; the recorder's paths are absolute in the containers
    section = params(directory, "agents")
    assert list(section) == agents
    assert section["agent_2"]["ros__parameters"] == without_empty_lists(
        agent_parameters(scenario, 2, mode="sync", window=64, timeout=10.0))
    leader = params(directory, "leader")["leader"]["ros__parameters"]
    assert leader["ready_nodes"] == [*agents, "recorder"] and leader["timing.rounds"] == 200
    recorder = params(directory, "recorder")["recorder"]["ros__parameters"]
    assert recorder["topics"] == run_topics(scenario.m, False, clock=True)
    assert recorder["bag.path"] == "/netmrac/out/bag"      # absolute inside the containers
    mounted = {"/netmrac/params": directory / "params", "/netmrac/out": directory / "out"}

    def host(path: str) -> Path:
        inside = Path(path)
        return next(there / inside.relative_to(mount) for mount, there in mounted.items()
                    if inside.is_relative_to(mount))

    assert host(recorder["run.scenario_file"]).read_text() == scenario.text_beside("graph.yaml")
    assert host(recorder["run.graph_file"]).read_text() == scenario.graph_text
    profile = (directory / "params/fastdds-profile.xml").read_text()
    assert "<interfaceWhiteList>" not in profile and "<type>UDPv4</type>" in profile
    assert (directory / "out").is_dir()


@pytest.mark.system
def test_host_network_realtime_groups_and_domain(tmp_path: Path) -> None:
    doc, directory = written(tmp_path, ROOT / "netmrac/data/scenarios/default.yaml", "--network",
                             "host", "--mode", "realtime", "--group", "2", "--domain-id", "7",
                             "--image", "registry.example/netmrac:1", "--user", "1000:1000")
    assert list(doc["services"]) == ["recorder", "agents_1-2", "agents_3-4", "agent_5", "leader"]
    assert doc["services"]["agents_3-4"]["command"][:3] == ["agent", "--agents", "3-4"]
    assert "networks" not in doc
    for spec in doc["services"].values():
        assert spec["network_mode"] == "host" and spec["user"] == "1000:1000"
        assert spec["image"] == "registry.example/netmrac:1"
        assert spec["environment"]["ROS_DOMAIN_ID"] == "7"
        assert spec["environment"]["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"
    assert params(directory, "agents")["agent_1"]["ros__parameters"]["mode"] == "realtime"
    assert "/clock" not in params(directory, "recorder")["recorder"]["ros__parameters"]["topics"]
    assert "<address>127.0.0.1</address>" in (directory / "params/fastdds-profile.xml").read_text()


@pytest.mark.parametrize("args, text", [
    (["--network", "overlay"], "--network"),
    (["--domain-id", "300"], "--domain-id"),
    (["--group", "-1"], "--group"),
    (["--user", "root"], "--user"),
])
@pytest.mark.system
def test_bad_options_are_one_line_errors(tmp_path: Path, args: list[str], text: str) -> None:
    done = make_compose(ROOT / "netmrac/data/scenarios/paper_m1.yaml", *args, cwd=tmp_path)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.startswith("error: ") and text in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


@pytest.mark.system
def test_scenario_that_cannot_be_distributed_is_refused(tmp_path: Path, scenario_file) -> None:
    path = scenario_file("paper_m1", adaptation={"normalisation": "network"})
    done = make_compose(path, cwd=tmp_path)
    assert done.returncode == 2 and "adaptation.normalisation" in done.stderr
    missing = make_compose(tmp_path / "nope.yaml", cwd=tmp_path)
    assert missing.returncode == 2 and "does not exist" in missing.stderr


@pytest.mark.system
@pytest.mark.ros
@pytest.mark.system
def test_services_run_like_compose_up_with_host_network(tmp_path: Path) -> None:
    """Each service: entrypoint + command, image ENV + service env, cwd = its /netmrac."""
    doc, directory = written(tmp_path, ROOT / "netmrac/data/scenarios/paper_m1.yaml", "--network",
                             "host", "--duration", "0.05")
    instructions = parse_dockerfile()
    image = Rebase({"/opt/venv": sys.prefix, "/opt/netmrac": ROOT})
    base = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/root")}
    entry = exec_form(next(i.args for i in instructions if i.keyword == "ENTRYPOINT"))
    entrypoint = ROOT / "docker" / "entrypoint.sh"
    assert entry == ["netmrac-entrypoint"]  # docker/entrypoint.sh, copied to /usr/local/bin
    # the bind mounts ./params:/netmrac/params and ./out:/netmrac/out, emulated on the host:
    # the recorder's container paths point into this directory instead
    recorder_file = directory / "params" / "recorder.yaml"
    recorder_file.write_text(recorder_file.read_text().replace("/netmrac/", f"{directory}/"))
    shm_before = snapshot_shm()
    with reserve_domain() as domain:
        specs = []
        for name, spec in doc["services"].items():
            env = image_environment(instructions, image, base)
            env.update(spec["environment"], ROS_DOMAIN_ID=str(domain.domain_id))
            specs.append(ChildSpec(name, [str(entrypoint), *spec["command"]], env,
                                   cwd=directory))
        with Supervisor(tmp_path / "logs", pass_fds=[domain.fileno()]) as sup:
            sup.start_many(specs)
            finished = sup.wait_all(timeout=90)
            codes = {name: sup.returncode(name) for name in sup.names()}
            output = {name: sup.output(name)[-5:] for name in sup.names()}
            sup.stop()
    assert cleanup_shm(shm_before) == []
    assert finished and codes == {name: 0 for name in doc["services"]}, output
    bag = directory / "out" / "bag"
    assert (bag / "metadata.yaml").is_file() and list(bag.glob("*.mcap"))
    assert list((directory / "out" / "logs").iterdir()), "ROS_LOG_DIR out/logs was not used"

    from netmrac.analysis.bag_trajectory import read_run
    run = read_run(bag)
    assert len(run.trajectory.t) == 51
