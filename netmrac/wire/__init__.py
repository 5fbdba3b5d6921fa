"""The wire format of a netmrac run: topic names, QoS and the JointState sample layout.

Every data topic carries ``sensor_msgs/msg/JointState``: ``header.stamp`` = simulation time
t_k = k * Delta, ``header.frame_id`` = the publishing node, ``name`` = field names,
``position`` = values (``velocity``/``effort`` empty). A bag is therefore self-describing in
Foxglove or PlotJuggler (``/agent_3/state/theta_r`` ...).

    /leader/r        [r]                   reference r(t_k)
    /leader/y        [y]                   leader output y_l(t_k)
    /agent_<i>/y     [y]                   follower output y_i(t_k) (what neighbours hear)
    /agent_<i>/e     [e]                   e_i(t_k), only with the Laplacian error form
    /agent_<i>/state [y, e, u, g, theta_r.., (xi_r..), (age_<j>.., missed)]
    /clock           rosgraph_msgs/Clock   simulation time (sync mode)
    /netmrac/ready   std_msgs/String       node name, once matched (transient local)
    /netmrac/progress std_msgs/Int64       last round the recorder holds completely
    /netmrac/start   std_msgs/Float64      wall-clock start (s since the epoch), realtime mode
    /netmrac/leader_block JointState       [r, y] of a block of rounds (netmrac.wire.batch)
    /agent_<i>/batch JointState            the state samples of a batch of rounds, to the
                                           recorder (netmrac.wire.batch)

Per round only the coupling crosses the network: /agent_<i>/y (and /agent_<i>/e) to the agents
that listen. In sync mode r and y_l reach the agents in leader blocks ahead of time; the
recorder gets every agent's rounds in batches and writes the per-round topics above into the
bag (docs/bag-format.md, "Transport"). /leader/r, /leader/y, /clock and /agent_<i>/state are
still published per round whenever a live tool (PlotJuggler, Foxglove) subscribes.
"""
from __future__ import annotations

LEADER_R = "/leader/r"
LEADER_Y = "/leader/y"
CLOCK = "/clock"
READY = "/netmrac/ready"
PROGRESS = "/netmrac/progress"
START = "/netmrac/start"
LEADER_BLOCK = "/netmrac/leader_block"
JOINT_STATE = "sensor_msgs/msg/JointState"


def agent_node(i: int) -> str:
    return f"agent_{i}"


def agent_y(i: int) -> str:
    return f"/agent_{i}/y"


def agent_e(i: int) -> str:
    return f"/agent_{i}/e"


def is_coupling_topic(topic: str) -> bool:
    """``/agent_<i>/y`` or ``/agent_<i>/e``: the values that cross the network every round."""
    head, _, channel = topic.rpartition("/")
    return channel in ("y", "e") and head.startswith("/agent_") and head[7:].isdigit()


def agent_state(i: int) -> str:
    return f"/agent_{i}/state"


def agent_batch(i: int) -> str:
    return f"/agent_{i}/batch"


def run_topics(m: int, laplacian: bool, clock: bool = True) -> list[str]:
    """Every data topic of a run with m agents (what the recorder writes into the bag)."""
    topics = [LEADER_R, LEADER_Y]
    for i in range(1, m + 1):
        topics += [agent_y(i), agent_state(i)] + ([agent_e(i)] if laplacian else [])
    return topics + ([CLOCK] if clock else [])
