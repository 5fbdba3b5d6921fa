"""Sync mode over real DDS equals the in-process simulation; the bag is complete and standard."""
from pathlib import Path

import numpy as np
import pytest
import yaml
from runtime_helpers import write_case

from netmrac.analysis.bag_trajectory import read_run
from netmrac.bag.reader import read_topics
from netmrac.model.scenario import load_scenario
from netmrac.launch.run import LaunchOptions, launch
from netmrac.sim.network import simulate
from netmrac.wire import run_topics

pytestmark = [pytest.mark.ros, pytest.mark.system, pytest.mark.slow]

CASES = [("star", 3, "gradient", "local"), ("cyclic", 4, "ht1", "laplacian"),
         ("path", 3, "ht2", "laplacian"), ("star", 3, "ht1", "local"),
         ("cyclic", 3, "gradient", "laplacian"), ("path", 3, "ht2", "local")]


@pytest.mark.parametrize("topology, m, tuner, error", CASES,
                         ids=[f"{c[0]}{c[1]}-{c[2]}-{c[3]}" for c in CASES])
def test_sync_run_equals_in_process(tmp_path, topology, m, tuner, error):
    scenario = load_scenario(write_case(tmp_path, topology, m, tuner=tuner, error=error))
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs"))
    assert_run_equals_in_process(result, scenario)


def assert_run_equals_in_process(result, scenario):
    """Exit 0, the recorded run equals the in-process simulation to 1e-9, and every topic
    holds one message per round, none skipped or duplicated."""
    assert result.code == 0
    run = read_run(result.bag)
    ref = simulate(scenario)
    for name in ("y", "e", "u", "theta", "y_leader", "r"):
        np.testing.assert_allclose(getattr(run.trajectory, name), getattr(ref, name),
                                   rtol=1e-9, atol=1e-12, err_msg=name)
    # the run folder is self-contained: its scenario.yaml loads with the graph.yaml beside it
    again = simulate(load_scenario(result.run_dir / "scenario.yaml"))
    np.testing.assert_array_equal(again.y, ref.y)
    topics = read_topics(result.bag)
    expected = run_topics(scenario.m, scenario.error_form == "laplacian")
    assert {t: info.message_count for t, info in topics.items()} == \
        {t: scenario.timing.rounds + 1 for t in expected}


# topology, m, tuner, error form, agents per process (the last process may hold fewer)
GROUPED = [("cyclic", 4, "ht1", "laplacian", 2), ("star", 5, "ht2", "local", 5),
           ("path", 5, "gradient", "laplacian", 2)]


@pytest.mark.parametrize("topology, m, tuner, error, group", GROUPED,
                         ids=[f"{c[0]}{c[1]}-{c[3]}-group{c[4]}" for c in GROUPED])
def test_grouped_sync_run_equals_in_process(tmp_path, topology, m, tuner, error, group):
    """Agents of one process stepped as one set (netmrac.agent.rounds), coupled across
    processes over DDS (y and, in the Laplacian form, e), a lone agent beside them."""
    scenario = load_scenario(write_case(tmp_path, topology, m, tuner=tuner, error=error))
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs", group=group))
    assert_run_equals_in_process(result, scenario)
    # the params tell each node how many subscriptions its topics get from grouped processes
    params = yaml.safe_load((result.run_dir / "params" / "agents.yaml").read_text())
    if m > group:
        assert all("sync.y_readers" in p["ros__parameters"] for p in params.values())


def test_bag_reads_the_same_with_rosbags_and_mcap_ros2(tmp_path):
    from mcap_ros2.reader import read_ros2_messages
    from rosbags.highlevel import AnyReader

    scenario = load_scenario(write_case(tmp_path, "star", 3, duration=0.1))
    result = launch(scenario, LaunchOptions(out=tmp_path / "runs"))
    assert result.code == 0
    ours = read_run(result.bag).trajectory
    with AnyReader([Path(result.bag)]) as reader:
        conns = [c for c in reader.connections if c.topic == "/agent_2/state"]
        rb = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(conns)]
    mc = [m.ros_msg for m in read_ros2_messages(str(next(Path(result.bag).glob("*.mcap"))),
                                                topics=["/agent_2/state"])]
    assert len(rb) == len(mc) == len(ours.t)
    rb_vals = np.array([m.position for m in sorted(rb, key=lambda m: m.header.stamp.sec * 10**9
                                                   + m.header.stamp.nanosec)])
    mc_vals = np.array([m.position for m in sorted(mc, key=lambda m: m.header.stamp.sec * 10**9
                                                   + m.header.stamp.nanosec)])
    np.testing.assert_array_equal(rb_vals, mc_vals)
    np.testing.assert_array_equal(rb_vals[:, 0], ours.y[:, 1])
    assert list(rb[0].name[:4]) == ["y", "e", "u", "g"]
