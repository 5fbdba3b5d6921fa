"""write_bag_from_trajectory: a simulated run written as the nodes publish it reads back exactly."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import netmrac.bag
from netmrac.analysis.bag_trajectory import read_run
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.base.errors import ConfigError
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate
from netmrac.sim.norms import trajectory_norms
from netmrac.wire import run_topics
from netmrac.wire.timeline import delta_ns, stamp_of_round

ROOT = Path(__file__).resolve().parents[2]
FIELDS = ("t", "r", "y_leader", "y", "e", "u", "theta")


def scenario_on(graph: str, duration: float = 0.1, **changes):
    scenario = load_scenario(ROOT / "netmrac/data/scenarios/default.yaml",
                             graph=ROOT / "netmrac/data/graphs" / graph, duration=duration)
    return scenario.replace(**changes) if changes else scenario


@pytest.mark.slow
@pytest.mark.parametrize("graph, mode, error_form", [
    ("star_3.yaml", "sync", "local"),
    ("cyclic_5.yaml", "realtime", "local"),
    ("path_5.yaml", "sync", "laplacian"),
])
def test_round_trip_is_exact(tmp_path: Path, graph: str, mode: str, error_form: str) -> None:
    scenario = scenario_on(graph, error_form=error_form)
    traj = simulate(scenario)
    bag = write_bag_from_trajectory(traj, scenario, tmp_path / "bag", mode=mode)
    topics = netmrac.bag.read_topics(bag)
    assert list(topics) == run_topics(scenario.m, error_form == "laplacian", mode == "sync")
    assert {t.message_count for t in topics.values()} == {len(traj.t)}
    run = read_run(bag)
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(run.trajectory, name), getattr(traj, name), name)
    assert trajectory_norms(run.trajectory) == trajectory_norms(traj)
    assert run.run_info["mode"] == mode and run.run_info["synthetic"] is True
    assert run.scenario.graph.name == scenario.graph.name
    if mode == "realtime":
        ages = run.trajectory.extra["age"]
        in_5 = [str(j) for j in scenario.graph.in_neighbours(5)]
        assert list(ages[5]) == ["r"] + (["leader"] if scenario.graph.leader_weight(5) else []
                                         ) + in_5
        np.testing.assert_array_equal(run.trajectory.extra["missed"], 0)


def test_payloads_are_what_the_nodes_send(tmp_path: Path) -> None:
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    from netmrac.agent.core import sample_names
    from netmrac.wire.codec import SampleCodec

    scenario = scenario_on("star_3.yaml")
    traj = simulate(scenario)
    bag = write_bag_from_trajectory(traj, scenario, tmp_path / "bag")
    messages = {}
    for m in netmrac.bag.read_raw(bag):
        messages.setdefault(m.topic, []).append(m)
    k = 7
    stamp = stamp_of_round(k, delta_ns(scenario.timing.delta))
    assert messages["/agent_2/y"][k].data == SampleCodec("agent_2", ["y"]).encode(
        stamp, [traj.y[k, 1]])
    state = [traj.y[k, 1], traj.e[k, 1], traj.u[k, 1], np.nan, *traj.theta[k, 1]]
    assert messages["/agent_2/state"][k].data == SampleCodec(
        "agent_2", sample_names(traj.theta.shape[2], False)).encode(stamp, state)
    clock = Clock()
    clock.clock.sec, clock.clock.nanosec = divmod(stamp, 10**9)
    assert messages["/clock"][k].data == bytes(serialize_message(clock))
    log_times = [m.log_time_ns for m in netmrac.bag.read_raw(bag)]
    assert log_times == sorted(set(log_times))


def test_agents_must_match_the_scenario(tmp_path: Path) -> None:
    traj = simulate(scenario_on("star_3.yaml"))
    with pytest.raises(ConfigError, match="agent_ids"):
        write_bag_from_trajectory(traj, scenario_on("star_5.yaml"), tmp_path / "bag")
