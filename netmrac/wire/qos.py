"""QoS of netmrac topics: reliable delivery sized for the rounds in flight, except the
real-time coupling, which is best effort (a node holds the latest value)."""
from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


def data_qos(window: int) -> QoSProfile:
    """Reliable, volatile, KEEP_LAST deep enough for every round that can be in flight."""
    return QoSProfile(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                      history=HistoryPolicy.KEEP_LAST, depth=4 * window + 16)


def coupling_qos(window: int, mode: str) -> QoSProfile:
    """QoS of the coupling topics ``/agent_<i>/y`` and ``/agent_<i>/e``.

    ``sync``: :func:`data_qos` -- every round is needed, in order. ``realtime``: best effort,
    same depth. A real-time node takes the latest value at each tick, so a lost sample is held
    over (and shows in ``age_<j>``) and a resent one would arrive stale; best effort also
    removes the heartbeats and acknowledgements from the per-round path
    (benchmarks/results/2026-12-14-to-18-sittings.md).
    A live tool must subscribe to these topics best effort in real-time runs.
    """
    qos = data_qos(window)
    if mode == "realtime":
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
    return qos


def latched_qos(depth: int = 1000) -> QoSProfile:
    """Reliable, transient local: a late subscriber still gets every ready announcement."""
    return QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL,
                      history=HistoryPolicy.KEEP_LAST, depth=depth)
