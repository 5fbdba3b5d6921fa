#!/usr/bin/env python3
"""The recorder's per-round work without ROS: read a batch, encode its samples, write them.

Builds the batches m agents send in a sync run (``/agent_<i>/batch``, 16 rounds each, the
state fields of an HT agent) and turns them into the bag's per-round ``/agent_<i>/y`` and
``/agent_<i>/state`` samples twice, in one sitting:

* one by one: each batch's layout walked anew, ``SampleCodec.encode`` per sample and
  ``BagWriter.write`` per message (the recorder before 2026-12-18);
* at once: the layout remembered (``read_batch``), ``SampleCodec.encode_rows`` per batch and
  ``BagWriter.write_many`` (the recorder now).

Prints the CPU time per round of each part and checks that both bags hold the same messages.

Usage: ``.venv/bin/python benchmarks/bench_recorder_path.py [--m 13] [--rounds 4000]``
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from netmrac.bag.reader import read_raw
from netmrac.bag.writer import BagWriter
from netmrac.base.cli import ArgumentParser
from netmrac.base.errors import run_cli
from netmrac.wire.batch import _LAYOUTS, BatchCodec, read_batch
from netmrac.wire.codec import SampleCodec

NAMES = ["y", "e", "u", "g"] + [f"theta_{k}" for k in range(4)] + [f"xi_{k}" for k in range(4)]
BATCH = 16
DELTA_NS = 1_000_000


def record(bag: Path, batches: list[bytes], m: int, at_once: bool) -> dict[str, float]:
    """Write the batches' samples into ``bag``; CPU seconds of read, encode and write."""
    times = {"read": 0.0, "encode": 0.0, "write": 0.0}
    with BagWriter(bag) as writer:
        channels = {i: (writer.add_topic(f"/agent_{i}/y", "sensor_msgs/msg/JointState"),
                        writer.add_topic(f"/agent_{i}/state", "sensor_msgs/msg/JointState"))
                    for i in range(1, m + 1)}
        codecs = {i: (SampleCodec(f"agent_{i}", ["y"]), SampleCodec(f"agent_{i}", NAMES))
                  for i in range(1, m + 1)}
        now = time.time_ns()
        for data in batches:
            if not at_once:
                _LAYOUTS.clear()      # the recorder before: every batch walked anew
            t0 = time.process_time()
            frame, _, stamp, rows = read_batch(data)
            t1 = time.process_time()
            i = int(frame.split("_")[1])
            (cy, cs), (ch_y, ch_s) = codecs[i], channels[i]
            if at_once:
                stamps = stamp + DELTA_NS * np.arange(len(rows), dtype=np.int64)
                ys, ss = cy.encode_rows(stamps, rows[:, :1]), cs.encode_rows(stamps, rows)
                payloads = [p for pair in zip(ys, ss) for p in pair]
                t2 = time.process_time()
                writer.write_many([ch_y, ch_s] * len(rows), payloads, now)
            else:
                writes = []
                for k, row in enumerate(rows.tolist()):
                    t = stamp + k * DELTA_NS
                    writes += [(ch_y, cy.encode(t, [row[0]])), (ch_s, cs.encode(t, row))]
                t2 = time.process_time()
                for channel, payload in writes:
                    writer.write(channel, payload, now, now)
            t3 = time.process_time()
            times["read"] += t1 - t0
            times["encode"] += t2 - t1
            times["write"] += t3 - t2
    return times


def main() -> int:
    parser = ArgumentParser(prog="bench_recorder_path.py", description=__doc__.splitlines()[0])
    parser.add_argument("--m", type=int, default=13)
    parser.add_argument("--rounds", type=int, default=4000)
    args = parser.parse_args()
    m, rounds = args.m, args.rounds - args.rounds % BATCH
    rng = np.random.default_rng(0)
    batches = [BatchCodec(f"agent_{i}", NAMES).encode(k0 * DELTA_NS,
                                                      rng.normal(size=(BATCH, len(NAMES))))
               for k0 in range(0, rounds, BATCH) for i in range(1, m + 1)]
    with tempfile.TemporaryDirectory(prefix="netmrac-bench-") as tmp:
        results = {}
        for label, at_once in (("one by one", False), ("at once", True)):
            bag = Path(tmp) / label.replace(" ", "_")
            results[label] = record(bag, batches, m, at_once)
        same = [(r.topic, bytes(r.data)) for r in read_raw(Path(tmp) / "one_by_one")] == \
            [(r.topic, bytes(r.data)) for r in read_raw(Path(tmp) / "at_once")]
    print(f"m = {m}, {rounds} rounds, {2 * m} messages per round; us of CPU per round")
    print(f"{'':12s} {'read':>8s} {'encode':>8s} {'write':>8s} {'total':>8s}")
    for label, t in results.items():
        parts = [1e6 * t[k] / rounds for k in ("read", "encode", "write")]
        print(f"{label:12s} " + " ".join(f"{p:8.1f}" for p in parts) + f" {sum(parts):8.1f}")
    total = {label: sum(t.values()) for label, t in results.items()}
    print(f"ratio one by one / at once: {total['one by one'] / total['at once']:.2f}; "
          f"the same messages in both bags: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    run_cli(main)
