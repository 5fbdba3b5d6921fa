"""One real ROS run (3 agents, 0.5 s) read back independently and compared with the simulation.

The run is launched once per test session (shared by pytest-xdist workers through a lock file)
and used by every test here: rosbags' AnyReader must see the same samples as netmrac's reader,
and the norms of the analysed bag must equal those of the in-process simulation.
"""
from __future__ import annotations

import fcntl
import importlib.util
import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml

import netmrac.bag
from netmrac.analysis.bag_trajectory import read_run
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate
from netmrac.sim.norms import trajectory_norms

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow,
              pytest.mark.skipif(importlib.util.find_spec("rclpy") is None
                                or importlib.util.find_spec("rosbags") is None,
                                reason="needs rclpy and rosbags ([ros,test] extras)")]

ROOT = Path(__file__).resolve().parents[2]
DURATION = 0.5
REL_TOL = 1e-9


@dataclass(frozen=True)
class Recorded:
    scenario_file: Path
    bag: Path


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    """The bag of one real run of default.yaml on star_3.yaml for DURATION s (launched once)."""
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent                  # shared by the workers of this session
    work = root / "netmrac-analysis-run"
    with open(root / "netmrac-analysis-run.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = work / "result.json"
        if not done.exists():
            done.parent.mkdir(exist_ok=True)
            done.write_text(json.dumps(_launch(work)))
        result = json.loads(done.read_text())
    if "error" in result:
        pytest.fail(result["error"])
    return Recorded(Path(result["scenario_file"]), Path(result["bag"]))


def _launch(work: Path) -> dict:
    from netmrac.launch.run import LaunchOptions, launch

    data = yaml.safe_load((ROOT / "netmrac/data/scenarios/default.yaml").read_text())
    data.update(name="analysis-star3", graph=str(ROOT / "netmrac/data/graphs/star_3.yaml"))
    scenario_file = work / "scenario.yaml"
    scenario_file.write_text(yaml.safe_dump(data, sort_keys=False))
    try:
        result = launch(load_scenario(scenario_file, duration=DURATION),
                        LaunchOptions(out=work / "runs", mode="sync", timeout=30.0))
    except Exception as exc:  # noqa: BLE001 - recorded once, reported by every test here
        return {"error": f"the launch raised {exc!r}"}
    if result.code != 0:
        return {"error": f"the launch failed with exit code {result.code}: {result.failures}"}
    return {"scenario_file": str(scenario_file), "bag": str(result.bag)}


def _leaves(report: dict) -> dict[str, float]:
    """Every norm of a norms report by a path like ``tracking/agents/2/l2``."""
    out = {}
    for key, value in report.items():
        if isinstance(value, dict):
            out.update({f"{key}/{k}": v for k, v in _leaves(value).items()})
        elif isinstance(value, float):
            out[key] = value
    return out


def _assert_close(ours: dict, reference: dict) -> None:
    a, b = _leaves(ours), _leaves(reference)
    assert a.keys() == b.keys()
    bad = {k: (a[k], b[k]) for k in a if abs(a[k] - b[k]) > REL_TOL * abs(b[k])}
    assert not bad


def test_rosbags_reads_the_samples_netmrac_reads(recorded: Recorded) -> None:
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    with AnyReader([recorded.bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        theirs: dict[str, list] = {}
        for connection, log_time, raw in reader.messages():
            msg = reader.deserialize(raw, connection.msgtype)
            theirs.setdefault(connection.topic, []).append((log_time, bytes(raw), msg))
    raw_ours: dict[str, list] = {}
    for message in netmrac.bag.read_raw(recorded.bag):
        raw_ours.setdefault(message.topic, []).append((message.log_time_ns, bytes(message.data)))
    assert set(theirs) == set(raw_ours) and "/clock" in theirs and len(theirs) == 9
    for topic, rows in theirs.items():
        assert [(t, d) for t, d, _ in rows] == raw_ours[topic], topic

    columns = netmrac.bag.read_joint_state_columns(recorded.bag)
    assert set(columns) == set(theirs) - {"/clock"}
    for topic, col in columns.items():
        msgs = [m for _, _, m in theirs[topic]]
        assert len(col) == len(msgs) == round(DURATION / 0.005) + 1
        np.testing.assert_array_equal(
            col.stamp_ns, [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in msgs])
        np.testing.assert_array_equal(col.log_time_ns, [t for t, _, _ in theirs[topic]])
        assert {m.header.frame_id for m in msgs} == {col.frame_id}
        assert {tuple(m.name) for m in msgs} == {col.names}
        np.testing.assert_array_equal(col.values, np.stack([m.position for m in msgs]))


def test_bag_norms_equal_the_in_process_simulation(recorded: Recorded) -> None:
    scenario = load_scenario(recorded.scenario_file, duration=DURATION)
    run = read_run(recorded.bag)
    sim = simulate(scenario)
    _assert_close(trajectory_norms(run.trajectory), trajectory_norms(sim))
    np.testing.assert_allclose(run.trajectory.theta, sim.theta, rtol=REL_TOL, atol=1e-12)
    assert run.scenario.name == "analysis-star3" and run.scenario.graph.name == "star-3"
    assert run.scenario.timing == scenario.timing
    assert run.trajectory.meta["mode"] == "sync" and run.trajectory.meta["rounds"] == 100


def test_analyze_json_matches_simulate_json_and_plots(recorded: Recorded, tmp_path: Path) -> None:
    def run(script: str, *args: str) -> dict:
        res = subprocess.run([sys.executable, str(ROOT / "scripts" / script), *args],
                             capture_output=True, text=True, cwd=ROOT, timeout=120)
        assert res.returncode == 0, res.stderr
        return json.loads(res.stdout)

    ours = run("analyze.py", str(recorded.bag), "--json", "--plot", str(tmp_path))
    sim = run("simulate.py", str(recorded.scenario_file), "--duration", str(DURATION), "--json")
    _assert_close({k: ours[k] for k in ("network", "agents", "tracking")},
                  {k: sim[k] for k in ("network", "agents", "tracking")})
    assert {k: ours["meta"][k] for k in sim["meta"] if k != "mode"} == {
        k: v for k, v in sim["meta"].items() if k != "mode"}
    scenario = load_scenario(recorded.scenario_file)
    for i, gains in ours["theta"]["agents"].items():
        assert gains["star"] == pytest.approx(scenario.agent(int(i)).theta_star)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "errors.png", "gains.png", "inputs.png", "norms.png", "outputs.png"]


def test_the_bag_holds_the_qos_the_publishers_offered(recorded: Recorded) -> None:
    """offered_qos_profiles are the publishers' real profiles (reliable, keep-last 4·window + 16
    of netmrac.wire.qos.data_qos), not a fixed default, in metadata.yaml and in the MCAP."""
    from netmrac.model.defaults import DEFAULT_WINDOW

    metadata = yaml.safe_load((recorded.bag / "metadata.yaml").read_text())
    topics = {t["topic_metadata"]["name"]: t["topic_metadata"]
              for t in metadata["rosbag2_bagfile_information"]["topics_with_message_count"]}
    for name in ("/leader/r", "/agent_1/y", "/agent_2/state", "/clock"):
        profiles = topics[name]["offered_qos_profiles"]
        profiles = yaml.safe_load(profiles) if isinstance(profiles, str) else profiles
        assert profiles, name
        for profile in profiles:
            assert profile["reliability"] == "reliable" and profile["history"] == "keep_last"
            assert profile["depth"] == 4 * DEFAULT_WINDOW + 16, (name, profile)
    for info in netmrac.bag.read_topics(recorded.bag).values():
        assert f"depth: {4 * DEFAULT_WINDOW + 16}" in info.offered_qos_profiles, info
