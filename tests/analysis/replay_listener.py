"""Subscriber process of the replay tests: raw subscriptions, what arrived written as JSON.

    python replay_listener.py OUT.json '{"/topic": count, ...}' [--sim-time] [--timeout S]

Prints ``READY`` once subscribed; exits when every topic has its count (or after the
timeout). OUT.json holds ``{"messages": {topic: [hex payload, ...]}, "arrivals": {topic:
[monotonic s, ...]}, "now_ns": clock}`` where ``now_ns`` is the node clock (sim time with
``--sim-time``) after the last message.
"""
import argparse
import json
import time

import rclpy
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

TYPES = {"/clock": ("rosgraph_msgs.msg", "Clock")}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("expected")
    parser.add_argument("--sim-time", action="store_true")
    parser.add_argument("--timeout", type=float, default=60.0)
    args = parser.parse_args()
    expected = json.loads(args.expected)
    rclpy.init()
    overrides = [Parameter("use_sim_time", Parameter.Type.BOOL, True)] if args.sim_time else []
    node = rclpy.create_node("replay_listener", parameter_overrides=overrides)
    qos = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                     history=HistoryPolicy.KEEP_LAST, depth=10000)
    got = {t: [] for t in expected}
    arrivals = {t: [] for t in expected}

    def on_message(topic, data):
        got[topic].append(data.hex())
        arrivals[topic].append(time.monotonic())

    subs = []
    for topic in expected:
        module, name = TYPES.get(topic, ("sensor_msgs.msg", "JointState"))
        cls = getattr(__import__(module, fromlist=[name]), name)
        subs.append(node.create_subscription(
            cls, topic, lambda data, t=topic: on_message(t, data), qos, raw=True))
    print("READY", flush=True)
    deadline = time.monotonic() + args.timeout
    try:
        while time.monotonic() < deadline and any(len(got[t]) < n for t, n in expected.items()):
            rclpy.spin_once(node, timeout_sec=0.05)
        settle = time.monotonic() + 0.5        # let the time source take the last /clock
        while time.monotonic() < settle:
            rclpy.spin_once(node, timeout_sec=0.05)
        now_ns = node.get_clock().now().nanoseconds
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    with open(args.out, "w") as fh:
        json.dump({"messages": got, "arrivals": arrivals, "now_ns": now_ns}, fh)


if __name__ == "__main__":
    main()
