"""Benchmark netmrac.bag: write and column-decode ~1.4 million JointState messages.

Usage: ``python benchmarks/bench_bag.py [--messages 1400000] [--agents 13] [--compression zstd]``

The messages mimic a netmrac run: ``/leader/{r,y}`` and ``/agent_<i>/{y,e,state}`` with one field
each, except ``state`` with 12. Payloads are the nodes' wire form: one sample per topic encoded by
:class:`netmrac.wire.codec.SampleCodec`, copied for every row with the stamps and values patched in
(vectorised, so building them does not dominate the run).
Prints messages per second for writing and for decoding to columns, and checks a sample of
decoded rows against ``rclpy.serialization.deserialize_message``.
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

import netmrac.bag  # first: sets AMENT_PREFIX_PATH before rclpy is imported
from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import RunError, run_cli
from netmrac.wire.codec import TAIL, SampleCodec

STATE_FIELDS = ["y", "e", "u", "g", "r"] + [f"theta_{k}" for k in range(7)]


def topics(n_agents: int) -> dict[str, list[str]]:
    """Topic -> field names of a netmrac run with ``n_agents`` agents."""
    table = {"/leader/r": ["r"], "/leader/y": ["y"]}
    for i in range(1, n_agents + 1):
        table.update({f"/agent_{i}/y": ["y"], f"/agent_{i}/e": ["e"],
                      f"/agent_{i}/state": STATE_FIELDS})
    return table


def payloads(frame_id: str, names: list[str], stamps_ns: np.ndarray,
             values: np.ndarray) -> list[bytes]:
    """Wire-form JointState payloads with the given stamps and position rows."""
    template = SampleCodec(frame_id, names).encode(0, [0.0] * len(names))
    offset = len(template) - TAIL - 8 * len(names)     # the codec's layout: values, then TAIL
    rows = np.tile(np.frombuffer(template, np.uint8), (len(stamps_ns), 1))
    rows[:, 4:8] = (stamps_ns // 1_000_000_000).astype("<i4")[:, None].view(np.uint8)
    rows[:, 8:12] = (stamps_ns % 1_000_000_000).astype("<u4")[:, None].view(np.uint8)
    rows[:, offset:offset + 8 * len(names)] = values.astype("<f8").view(np.uint8)
    return [row.tobytes() for row in rows]


def main() -> int:
    parser = ArgumentParser(prog="bench_bag.py", description=__doc__.splitlines()[0])
    parser.add_argument("--messages", type=int, default=1_400_000)
    parser.add_argument("--agents", type=int, default=13)
    parser.add_argument("--compression", choices=["zstd", "lz4", "none"], default="zstd")
    parser.add_argument("--out", type=Path, help="bag directory to write (default: a temp dir)")
    args = parser.parse_args()

    table = topics(args.agents)
    steps = -(-args.messages // len(table))
    stamps = np.arange(steps, dtype=np.int64) * 1_000_000  # 1 kHz simulation
    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    data = {topic: payloads(topic.split("/")[1], names, stamps,
                            rng.standard_normal((steps, len(names))))
            for topic, names in table.items()}
    total = steps * len(table)
    print(f"built {total} payloads for {len(table)} topics in {time.perf_counter() - t0:.1f} s")

    with tempfile.TemporaryDirectory() as tmp:
        bag_dir = args.out or Path(tmp) / "bench"
        t0, c0 = time.perf_counter(), time.process_time()
        with netmrac.bag.BagWriter(bag_dir, compression=args.compression) as writer:
            channels = [(writer.add_topic(t, "sensor_msgs/msg/JointState"), data[t]) for t in table]
            for k in range(steps):
                log_time = int(stamps[k]) + 1_000
                for channel, rows in channels:
                    writer.write(channel, rows[k], log_time)
        size = sum(f.stat().st_size for f in bag_dir.iterdir())
        _report("write", total, t0, c0, f"{size / 1e6:.1f} MB on disk, {args.compression}")

        t0, c0 = time.perf_counter(), time.process_time()
        columns = netmrac.bag.read_joint_state_columns(bag_dir)
        _report("decode", total, t0, c0, "open + read + columns")

        t0, c0 = time.perf_counter(), time.process_time()
        raw_count = sum(1 for _ in netmrac.bag.read_raw(bag_dir))
        _report("raw", raw_count, t0, c0, "read_raw iteration")

        # the standard reader of the same file (docs/decisions.md): mcap's own, record by record
        from mcap.reader import make_reader

        from netmrac.wire.codec import SampleDecoder
        (mcap_file,) = bag_dir.glob("*.mcap")
        t0, c0 = time.perf_counter(), time.process_time()
        with open(mcap_file, "rb") as fh:
            count = sum(1 for _ in make_reader(fh).iter_messages())
        _report("mcap.reader", count, t0, c0, "mcap.reader iter_messages, no decoding")
        t0, c0 = time.perf_counter(), time.process_time()
        decoders: dict = {}
        values: dict = {}
        with open(mcap_file, "rb") as fh:
            for _, channel, message in make_reader(fh).iter_messages():
                decoder = decoders.get(channel.topic) or decoders.setdefault(channel.topic,
                                                                             SampleDecoder())
                values.setdefault(channel.topic, []).append(decoder.values(message.data))
        stacked = {topic: np.vstack(rows) for topic, rows in values.items()}
        _report("mcap+dec", sum(len(v) for v in stacked.values()), t0, c0,
                "mcap.reader + netmrac's value decoder, columns stacked")

        _check_sample(columns, data, rng)
    return 0


def _report(what: str, count: int, wall0: float, cpu0: float, note: str) -> None:
    """Print throughput by wall-clock time and by this process's CPU time (robust to load)."""
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    print(f"{what + ':':13}{count / wall:11,.0f} msgs/s wall ({wall:6.2f} s), "
          f"{count / cpu:11,.0f} msgs/s CPU ({cpu:6.2f} s)  [{note}]")


def _check_sample(columns: dict[str, netmrac.bag.JointStateColumns],
                  data: dict[str, list[bytes]], rng: np.random.Generator) -> None:
    """Compare random decoded rows with rclpy's deserialize_message."""
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import JointState

    checked = 0
    for topic, cols in columns.items():
        for i in rng.integers(0, len(cols), size=20):
            msg = deserialize_message(data[topic][i], JointState)
            stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
            if (cols.stamp_ns[i] != stamp or tuple(msg.name) != cols.names
                    or not np.array_equal(cols.values[i], np.asarray(msg.position))):
                raise RunError(f"bench_bag: {topic} row {i} decodes differently from rclpy")
            checked += 1
    print(f"checked {checked} sampled rows against deserialize_message: equal")


if __name__ == "__main__":
    run_cli(main)
