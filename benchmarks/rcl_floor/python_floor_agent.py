"""The rclpy twin of floor_agent.c: the same coupling exchange through netmrac's own shell.

One agent per process: raw JointState publisher /agent_<i>/y, raw subscriptions to the
in-neighbours' y, netmrac's wait-set loop (netmrac.node.waitloop.spin_until) and codec (the
round travels in header.stamp.sec). No mathematics unless --work-us asks for a busy spin.
Same stdin/stdout protocol as floor_agent.c (READY, GO, DONE cpu wall -1, STOP).

Usage: python python_floor_agent.py ID ROUNDS WORK_US LISTENERS TEMPLATE_HEX [J ...]
"""
from __future__ import annotations

import sys
import time

import rclpy
from rclpy.node import Node
from sensor_msgs.msg import JointState

from netmrac.wire.codec import SampleCodec, stamp_ns
from netmrac.wire.qos import data_qos
from netmrac.node.waitloop import spin_until


def main() -> int:
    agent_id, rounds, work_us, listeners = (int(sys.argv[1]), int(sys.argv[2]),
                                            float(sys.argv[3]), int(sys.argv[4]))
    in_ids = [int(j) for j in sys.argv[6:]]
    rclpy.init(args=[])
    node = Node(f"agent_{agent_id}")
    qos = data_qos(64)
    pub = node.create_publisher(JointState, f"/agent_{agent_id}/y", qos)
    heard = {j: 0 for j in in_ids}
    state = {"k": 0, "done": False}
    codec = SampleCodec(node.get_name(), ["y"])

    def advance() -> None:
        while not state["done"] and all(h > state["k"] for h in heard.values()):
            if work_us > 0:
                end = time.thread_time() + 1e-6 * work_us
                while time.thread_time() < end:
                    pass
            state["k"] += 1
            pub.publish(codec.encode(state["k"] * 1_000_000_000, [0.0]))
            state["done"] = state["k"] >= rounds

    def on_y(j: int, data: bytes) -> None:
        k = stamp_ns(data) // 1_000_000_000
        if k != heard[j]:
            raise SystemExit(f"{node.get_name()}: from agent_{j} round {k}, expected {heard[j]}")
        heard[j] = k + 1
        advance()

    subs = [node.create_subscription(JointState, f"/agent_{j}/y",
                                     lambda data, j=j: on_y(j, data), qos, raw=True)
            for j in in_ids]
    while pub.get_subscription_count() < listeners or any(s.get_publisher_count() < 1
                                                          for s in subs):
        time.sleep(0.01)
    print("READY", flush=True)
    if not sys.stdin.readline().startswith("GO"):
        return 1
    cpu0, wall0 = time.process_time(), time.monotonic()
    pub.publish(codec.encode(0, [0.0]))                 # y(0)
    spin_until([node], lambda: state["done"], rclpy.get_default_context())
    pub.wait_for_all_acked(rclpy.duration.Duration(seconds=5))
    print(f"DONE {time.process_time() - cpu0:.6f} {time.monotonic() - wall0:.6f} -1",
          flush=True)                                   # wake-ups: not counted here
    sys.stdin.readline()                                  # STOP
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
