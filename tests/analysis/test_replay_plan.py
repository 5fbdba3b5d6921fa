"""The replay plan (no ROS graph): recorded QoS profiles, topic selection, /clock handling."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from netmrac.launch.replay import (UNKNOWN_DEPTH, ReplayOptions, message_class, plan_replay,
                                   qos_from_offered)
from netmrac.analysis.synthetic import write_bag_from_trajectory
from netmrac.bag import offered_qos_yaml
from netmrac.base.errors import ConfigError
from netmrac.model.scenario import load_scenario
from netmrac.sim.network import simulate

pytestmark = pytest.mark.skipif(importlib.util.find_spec("rclpy") is None,
                                reason="needs rclpy (the [ros] extra)")

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def bag(synthetic_bag) -> Path:
    return synthetic_bag("default", 0.05, graph="star_3")


def test_qos_is_the_recorded_profile() -> None:
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy

    qos = qos_from_offered(offered_qos_yaml("best_effort", "transient_local", "keep_last", 5))
    assert (qos.reliability, qos.durability, qos.history, qos.depth) == (
        ReliabilityPolicy.BEST_EFFORT, DurabilityPolicy.TRANSIENT_LOCAL, HistoryPolicy.KEEP_LAST,
        5)
    default = qos_from_offered("")
    assert default.reliability == ReliabilityPolicy.RELIABLE and default.depth == UNKNOWN_DEPTH


def test_qos_of_other_recorders_and_merged_bags() -> None:
    from rclpy.duration import Duration
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy

    # ros2 bag record (Jazzy): what discovery tells -- history unknown, depth 0
    recorded = offered_qos_yaml().replace("keep_last", "unknown").replace("depth: 10", "depth: 0")
    qos = qos_from_offered(recorded)
    assert (qos.history, qos.depth) == (HistoryPolicy.KEEP_LAST, UNKNOWN_DEPTH)
    # older rosbag2 (v8): integer policies; a finite deadline is kept
    qos = qos_from_offered("- {history: 1, depth: 7, reliability: 2, durability: 1, "
                           "deadline: {sec: 2, nsec: 0}, liveliness: 1}")
    assert (qos.history, qos.depth, qos.reliability, qos.durability) == (
        HistoryPolicy.KEEP_LAST, 7, ReliabilityPolicy.BEST_EFFORT,
        DurabilityPolicy.TRANSIENT_LOCAL)
    assert qos.deadline == Duration(seconds=2)
    # several publishers that differ: reliable/transient-local only if all are, largest depth
    merged = qos_from_offered(offered_qos_yaml("reliable", "transient_local", depth=4)
                              + "\n" + offered_qos_yaml("best_effort", depth=40))
    assert (merged.reliability, merged.durability, merged.depth) == (
        ReliabilityPolicy.BEST_EFFORT, DurabilityPolicy.VOLATILE, 40)
    same = qos_from_offered(offered_qos_yaml(depth=80) + "\n" + offered_qos_yaml(depth=80))
    assert same.depth == 80 and same.reliability == ReliabilityPolicy.RELIABLE


@pytest.mark.parametrize("text, phrase", [
    ("- {reliability: sometimes}", "reliability: is 'sometimes'"),
    ("[: nope", "is not valid YAML"),
    ("&a [*a]", "a recursive document"),
    ("just text", "is not a list of QoS profiles"),
])
def test_bad_qos_is_a_config_error(text: str, phrase: str) -> None:
    with pytest.raises(ConfigError, match=phrase):
        qos_from_offered(text)


def test_plan_selects_topics_and_serves_the_clock(bag: Path) -> None:
    full = plan_replay(bag, ReplayOptions())
    assert full.topics[-1] == "/clock" and len(full.topics) == 9
    assert full.message_count == 9 * 11 and full.clock_qos is None
    clocked = plan_replay(bag, ReplayOptions(clock=True, topics=["/leader/y", "/clock"]))
    assert clocked.topics == ["/leader/y"] and clocked.clock_qos is not None
    assert clocked.types["/leader/y"].__name__ == "JointState"
    with pytest.raises(ConfigError, match="/nope"):
        plan_replay(bag, ReplayOptions(topics=["/nope"]))
    with pytest.raises(ConfigError, match="not an installed ROS message type"):
        message_class("no_such_pkg/msg/Thing")


def test_timeline_and_waited_topics(bag: Path, tmp_path: Path) -> None:
    assert plan_replay(bag, ReplayOptions()).timeline == "sim"          # a sync run
    assert plan_replay(bag, ReplayOptions(timeline="wall")).timeline == "wall"
    scenario = load_scenario(ROOT / "netmrac/data/scenarios/default.yaml",
                             graph=ROOT / "netmrac/data/graphs/star_3.yaml", duration=0.05)
    realtime = write_bag_from_trajectory(simulate(scenario), scenario, tmp_path / "rt",
                                         mode="realtime")
    assert plan_replay(realtime, ReplayOptions()).timeline == "wall"
    assert plan_replay(realtime, ReplayOptions(timeline="sim")).timeline == "sim"
    plan = plan_replay(bag, ReplayOptions(wait_subscribers=["/leader/y"]))
    assert plan.wait_topics == ["/leader/y"]
    assert len(plan_replay(bag, ReplayOptions(wait_subscribers=[])).wait_topics) == 9
    with pytest.raises(ConfigError, match="--wait-subscribers: /leader/r: is not a replayed"):
        plan_replay(bag, ReplayOptions(topics=["/leader/y"], wait_subscribers=["/leader/r"]))


# -- the sim timeline's order: stamps, not storage ---------------------------------------------

def _lagged_messages(rounds: int, lag_rounds: int):
    """Storage order as the recorder writes it: leader round k, then agent round k - lag."""
    from netmrac.bag import RawMessage
    from netmrac.wire import JOINT_STATE
    from netmrac.wire.codec import SampleCodec

    leader, agent = SampleCodec("leader", ["r", "y"]), SampleCodec("agent_1", ["y"])
    out = [RawMessage("/info", "std_msgs/msg/String", 0, b"untimed")]
    for k in range(rounds + lag_rounds):
        if k < rounds:
            out.append(RawMessage("/leader/y", JOINT_STATE, k, leader.encode(k * 5_000_000,
                                                                             [k, k])))
        if k >= lag_rounds:
            j = k - lag_rounds
            out.append(RawMessage("/agent_1/y", JOINT_STATE, k, agent.encode(j * 5_000_000,
                                                                             [j])))
    return out


def test_sim_timeline_publishes_in_stamp_order_whatever_the_storage_order() -> None:
    from netmrac.launch.replay import in_stamp_order, stamp_lag

    stored = _lagged_messages(rounds=100, lag_rounds=64)
    lag = stamp_lag(stored)
    assert lag == 64 * 5_000_000
    timed = list(in_stamp_order(stored, lag))
    assert sorted(m for _, m, _ in timed) == sorted(stored)          # each message once
    assert timed[0] == (None, stored[0], None)                       # untimed: keeps its place
    stamps = [stamp for _, _, stamp in timed[1:]]
    assert stamps == sorted(stamps)
    assert [at for at, _, _ in timed[1:]] == stamps                  # each at its own stamp
    # equal stamps keep their storage order: the leader's round before the agent's
    assert [m.topic for _, m, _ in timed[1:3]] == ["/leader/y", "/agent_1/y"]


def test_sim_timeline_of_an_ordered_bag_keeps_the_storage_order() -> None:
    from netmrac.launch.replay import in_stamp_order, stamp_lag

    stored = _lagged_messages(rounds=50, lag_rounds=0)
    assert stamp_lag(stored) == 0
    assert [m for _, m, _ in in_stamp_order(stored, 0)] == stored
