"""Synthetic netmrac bags for the netmrac.bag tests (no ROS graph needed)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from netmrac.bag import BagWriter, write_run_files  # first: sets AMENT_PREFIX_PATH if unset
from netmrac.bag.joint_state import canonical_cdr
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

JOINT_STATE = "sensor_msgs/msg/JointState"
CLOCK = "rosgraph_msgs/msg/Clock"
STATE_NAMES = ["y", "e", "u", "g", "theta_0", "theta_1", "theta_2"]
STEP_NS = 1_000_000  # 1 kHz simulation
SCENARIO_TEXT = "name: synthetic\nagents: 2\n"
GRAPH_TEXT = "nodes: [leader, agent_1, agent_2]\nedges: [[leader, agent_1], [agent_1, agent_2]]\n"
RUN_INFO = {"seed": 7, "git": "abc123", "started": "2026-01-01T00:00:00Z"}


@dataclass(frozen=True)
class Written:
    """One message as written: what every reader must give back."""

    topic: str
    msg_type: str
    log_time_ns: int
    data: bytes
    msg: object


@dataclass(frozen=True)
class SyntheticBag:
    bag_dir: Path
    mcap_path: Path
    messages: list[Written]

    def of(self, topic: str) -> list[Written]:
        return [m for m in self.messages if m.topic == topic]


def joint_state(stamp_ns: int, frame_id: str, names: list[str], values: list[float]) -> JointState:
    msg = JointState()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    msg.header.frame_id = frame_id
    msg.name = list(names)
    msg.position = [float(v) for v in values]
    return msg


def wire_bytes(msg: JointState) -> bytes:
    """The bytes a raw subscription (the recorder) receives: serialize_message in wire form."""
    return canonical_cdr(serialize_message(msg))


def topic_fields(n_agents: int) -> dict[str, tuple[str, list[str]]]:
    """Topic -> (publishing node, field names)."""
    table = {"/leader/r": ("leader", ["r"]), "/leader/y": ("leader", ["y"])}
    for i in range(1, n_agents + 1):
        node = f"agent_{i}"
        table[f"/{node}/y"] = (node, ["y"])
        table[f"/{node}/e"] = (node, ["e"])
        table[f"/{node}/state"] = (node, STATE_NAMES)
    return table


def write_synthetic_bag(bag_dir: Path, steps: int, *, compression: str = "zstd",
                        chunk_size: int = 1 << 20, clock: bool = True) -> SyntheticBag:
    """Write a closed bag: every netmrac topic of 2 agents each step, plus /clock."""
    table = topic_fields(2)
    written: list[Written] = []
    with BagWriter(bag_dir, compression=compression, chunk_size=chunk_size) as writer:
        for topic in table:
            writer.add_topic(topic, JOINT_STATE)
        if clock:
            writer.add_topic("/clock", CLOCK)
        for k in range(steps):
            stamp = k * STEP_NS
            log_time = 1_700_000_000_000_000_000 + stamp  # wall clock: distinct per message
            if clock:
                tick = Clock()
                tick.clock.sec, tick.clock.nanosec = divmod(stamp, 1_000_000_000)
                written.append(Written("/clock", CLOCK, log_time, serialize_message(tick), tick))
            for j, (topic, (node, names)) in enumerate(table.items(), start=1):
                values = [k * 0.001 + j + 0.1 * n for n in range(len(names))]
                msg = joint_state(stamp, node, names, values)
                written.append(Written(topic, JOINT_STATE, log_time + j, wire_bytes(msg), msg))
        for w in written:
            writer.write(w.topic, w.data, w.log_time_ns)
        write_run_files(writer, SCENARIO_TEXT, GRAPH_TEXT, RUN_INFO)
    return SyntheticBag(bag_dir, bag_dir / f"{bag_dir.name}_0.mcap", written)
