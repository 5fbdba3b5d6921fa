"""Helper of test_waitloop.py: one process, a publisher node and a listener node, spun by the
wait-set loop (default), the SingleThreadedExecutor (NETMRAC_EXECUTOR=single) or the
EventsExecutor (NETMRAC_EXECUTOR=events), as
netmrac.node.process.run_nodes chooses. Prints one JSON line: what each input received.

``spin_probe.py COUNT passive``: the listener's subscription is marked PASSIVE (it must not
wake the loop); COUNT samples are published before the loop starts, a listener timer fires
every 0.3 s; prints when each sample was delivered (s after publishing) and what each timer
call had seen."""
from __future__ import annotations

import json
import os
import sys

import rclpy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from netmrac.wire.codec import SampleCodec, stamp_ns
from netmrac.node.process import spin_until as spin_executor
from netmrac.wire.qos import data_qos

COUNT = int(sys.argv[1])
PASSIVE_MODE = sys.argv[2] == "passive"
BURST = 0 if PASSIVE_MODE else int(sys.argv[2])


def passive() -> None:
    import time

    from netmrac.node.waitloop import PASSIVE, spin_until

    rclpy.init()
    talker, listener = rclpy.create_node("talker"), rclpy.create_node("listener")
    qos = data_qos(COUNT)
    pub = talker.create_publisher(JointState, "/probe/raw", qos)
    got = {"delivered": [], "values": [], "ticks": []}
    sub = listener.create_subscription(
        JointState, "/probe/raw", lambda data: (
            got["delivered"].append(time.monotonic() - t0),
            got["values"].append(deserialize_message(data, JointState).position[0])),
        qos, raw=True)
    setattr(sub, PASSIVE, True)
    while not (pub.get_subscription_count() and sub.get_publisher_count()):
        time.sleep(0.01)
    time.sleep(0.3)                   # the reader has matched the writer too
    codec = SampleCodec("talker", ["y"])
    t0 = time.monotonic()
    for k in range(COUNT):
        pub.publish(codec.encode(k, [float(k)]))
    listener.create_timer(0.3, lambda: got["ticks"].append(len(got["values"])))
    spin_until([talker, listener], lambda: len(got["ticks"]) >= 2, rclpy.get_default_context())
    print(json.dumps(got), flush=True)
    rclpy.try_shutdown()


def main() -> None:
    if PASSIVE_MODE:
        return passive()
    rclpy.init()
    talker, listener = rclpy.create_node("talker"), rclpy.create_node("listener")
    qos = data_qos(COUNT)
    raw_pub = talker.create_publisher(JointState, "/probe/raw", qos)
    typed_pub = talker.create_publisher(JointState, "/probe/typed", qos)
    codec = SampleCodec("talker", ["y"])
    got = {"raw": [], "typed": [], "ticks": 0}
    listener.create_subscription(JointState, "/probe/raw",
                                 lambda data: got["raw"].append(
                                     [stamp_ns(data), deserialize_message(data, JointState)
                                      .position[0]]), qos, raw=True)
    listener.create_subscription(JointState, "/probe/typed",
                                 lambda msg: got["typed"].append(
                                     [msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec,
                                      msg.position[0]]), qos)
    sent = {"n": 0}

    def tick() -> None:                 # a burst of messages per timer call
        got["ticks"] += 1
        if not (raw_pub.get_subscription_count() and typed_pub.get_subscription_count()):
            return
        for _ in range(min(BURST, COUNT - sent["n"])):
            k = sent["n"]
            raw_pub.publish(codec.encode(k * 1000, [float(k)]))
            msg = JointState()
            msg.header.stamp.sec, msg.header.stamp.nanosec = 0, k * 1000
            msg.name, msg.position = ["y"], [float(-k)]
            typed_pub.publish(msg)
            sent["n"] += 1

    talker.create_timer(0.01, tick)
    done = lambda: len(got["raw"]) >= COUNT and len(got["typed"]) >= COUNT  # noqa: E731
    nodes = [talker, listener]
    kind = os.environ.get("NETMRAC_EXECUTOR", "waitset")
    if kind in ("single", "events"):
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.experimental import EventsExecutor

        executor = SingleThreadedExecutor() if kind == "single" else EventsExecutor()
        for node in nodes:
            executor.add_node(node)
        spin_executor(executor, done)
    else:
        from netmrac.node.waitloop import spin_until

        spin_until(nodes, done, rclpy.get_default_context())
    print(json.dumps(got), flush=True)
    for node in nodes:
        node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
