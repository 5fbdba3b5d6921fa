"""Bags without a ROS graph: a trajectory written as the nodes of a run would have published it.

Used by tests and benchmarks to get a bag of any size in seconds. The bag has the recorder's
topic set (:func:`netmrac.wire.run_topics`), its run files (scenario, graph, run info) and one
message per topic and round, with ``header.stamp`` = t_k and the log time = a start time + t_k
(+ 1 us per topic, so log times are distinct and in file order). Payloads are the bytes
:class:`netmrac.wire.codec.SampleCodec` produces, i.e. what a raw subscription receives.
The adaptation error ``g`` is not part of a :class:`Trajectory`; it is written as NaN unless
``traj.extra["g"]`` (K, m) holds it.
"""
from __future__ import annotations

import os
import struct
from pathlib import Path

import numpy as np

from netmrac.bag import BagWriter, offered_qos_yaml, write_run_files
from netmrac.base.errors import ConfigError
from netmrac.model.scenario import Scenario
from netmrac.model.metadata import run_info
from netmrac.sim.trajectory import Trajectory
from netmrac.wire import (CLOCK, JOINT_STATE, LEADER_R, LEADER_Y, agent_e, agent_node,
                          agent_state, agent_y, run_topics)
from netmrac.wire.codec import TAIL, SampleCodec
from netmrac.wire.timeline import delta_ns, rounds_of_times, stamp_of_round

CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
DEFAULT_START_NS = 1_700_000_000_000_000_000
_TOPIC_SPACING_NS = 1_000
_CDR_LE = b"\x00\x01\x00\x00"


def write_bag_from_trajectory(traj: Trajectory, scenario: Scenario,
                              bag_dir: str | os.PathLike[str], *, mode: str = "sync",
                              start_ns: int = DEFAULT_START_NS, compression: str = "zstd",
                              chunk_size: int = 1 << 20) -> Path:
    """Write ``traj`` of ``scenario`` as a netmrac bag in the new directory ``bag_dir``.

    Parameters
    ----------
    traj : Trajectory
        Samples at t_k = k Delta, k = 0..K (e.g. from :func:`netmrac.sim.network.simulate`).
    scenario : Scenario
        The scenario it ran; its texts become the bag's attachments.
    bag_dir : path
        Bag directory to create (must not exist or be empty).
    mode : {"sync", "realtime"}
        ``sync`` adds ``/clock``; ``realtime`` adds ``age_<source>`` and ``missed`` to the
        state samples, from ``traj.extra["age"]`` / ``["missed"]`` or zeros.
    start_ns : int
        Log time of round 0.
    compression, chunk_size
        Passed to :class:`netmrac.bag.BagWriter` (small chunks make a crash-cut bag realistic).

    Returns
    -------
    Path
        ``bag_dir``.
    """
    if mode not in ("sync", "realtime"):
        raise ConfigError("mode", "", f"is {mode!r}", "sync or realtime")
    if traj.agent_ids != tuple(range(1, scenario.m + 1)):
        raise ConfigError("trajectory", "agent_ids", f"are {traj.agent_ids}",
                          f"1..{scenario.m}, the agents of {scenario.name}")
    period_ns = delta_ns(scenario.timing.delta)
    rounds = rounds_of_times(traj.t, period_ns)
    stamps = stamp_of_round(rounds, period_ns)
    payloads = _payloads(traj, scenario, stamps, mode)
    topics = run_topics(scenario.m, scenario.error_form == "laplacian", clock=mode == "sync")
    info = run_info(scenario, mode, group=0, processes=scenario.m + 2, rounds=int(rounds[-1]),
                    synthetic=True)
    log_times = start_ns + stamps
    with BagWriter(bag_dir, compression=compression, chunk_size=chunk_size) as writer:
        write_run_files(writer, scenario.text_beside("graph.yaml"), scenario.graph_text, info)
        columns = [(writer.add_topic(t, CLOCK_TYPE if t == CLOCK else JOINT_STATE,
                                     offered_qos_yaml()), payloads[t], j * _TOPIC_SPACING_NS)
                   for j, t in enumerate(topics)]
        write = writer.write
        for k, log_time in enumerate(log_times.tolist()):
            for channel, rows, offset in columns:
                write(channel, rows[k], log_time + offset)
    return Path(bag_dir)


def _payloads(traj: Trajectory, scenario: Scenario, stamps: np.ndarray,
              mode: str) -> dict[str, list[bytes]]:
    """CDR payloads of every topic, one per round."""
    from netmrac.agent.core import sample_names

    count = len(stamps)
    out = {LEADER_R: _joint_states("leader", ["r"], stamps, traj.r[:, None]),
           LEADER_Y: _joint_states("leader", ["y"], stamps, traj.y_leader[:, None])}
    if mode == "sync":
        out[CLOCK] = [_CDR_LE + struct.pack("<iI", *divmod(s, 1_000_000_000))
                      for s in stamps.tolist()]
    p = traj.theta.shape[2]
    xi = traj.extra.get("xi")
    g = traj.extra.get("g", np.full((count, traj.m), np.nan))
    for col, i in enumerate(traj.agent_ids):
        node = agent_node(i)
        out[agent_y(i)] = _joint_states(node, ["y"], stamps, traj.y[:, col:col + 1])
        if scenario.error_form == "laplacian":
            out[agent_e(i)] = _joint_states(node, ["e"], stamps, traj.e[:, col:col + 1])
        names = sample_names(p, xi is not None)
        parts = [traj.y[:, col:col + 1], traj.e[:, col:col + 1], traj.u[:, col:col + 1],
                 g[:, col:col + 1], traj.theta[:, col]] + ([xi[:, col]] if xi is not None else [])
        if mode == "realtime":
            ages = _ages(traj, scenario, i, count)
            names += [f"age_{s}" for s in ages] + ["missed"]
            missed = traj.extra.get("missed", np.zeros((count, traj.m)))[:, col:col + 1]
            parts += [np.stack(list(ages.values()), axis=1), missed]
        out[agent_state(i)] = _joint_states(node, names, stamps, np.hstack(parts))
    return out


def _ages(traj: Trajectory, scenario: Scenario, agent_id: int,
          count: int) -> dict[str, np.ndarray]:
    """Input ages of one agent: from the trajectory, else zeros for the sources a node hears."""
    recorded = traj.extra.get("age", {}).get(agent_id)
    if recorded:
        return dict(recorded)
    g = scenario.graph
    sources = ["r"] + (["leader"] if g.leader_weight(agent_id) > 0 else []) + [
        str(j) for j in g.in_neighbours(agent_id)]
    return {s: np.zeros(count) for s in sources}


def _joint_states(frame_id: str, names: list[str], stamps: np.ndarray,
                  values: np.ndarray) -> list[bytes]:
    """JointState payloads with the given stamps (ns) and value rows, built in bulk."""
    codec = SampleCodec(frame_id, names)
    template = np.frombuffer(codec.encode(0, [0.0] * len(names)), np.uint8)
    offset = template.size - TAIL - 8 * len(names)
    rows = np.tile(template, (len(stamps), 1))
    rows[:, 4:8] = (stamps // 1_000_000_000).astype("<i4")[:, None].view(np.uint8)
    rows[:, 8:12] = (stamps % 1_000_000_000).astype("<u4")[:, None].view(np.uint8)
    rows[:, offset:offset + 8 * len(names)] = np.ascontiguousarray(values, "<f8").view(np.uint8)
    payloads = [row.tobytes() for row in rows]
    if payloads and payloads[-1] != codec.encode(int(stamps[-1]), values[-1].tolist()):
        raise RuntimeError("bulk JointState payload differs from SampleCodec")  # pragma: no cover
    return payloads
