"""A stop signal (SIGINT, SIGTERM, SIGHUP: the launcher's parent-death signal) stops a
serving node at a safe point.

Python's default, which rclpy keeps, raises KeyboardInterrupt between any two statements --
in the middle of a recorder's batch write, say, and the bag then closes with a broken
record. While the nodes are served the handler shuts the rclpy context down instead, and the
spin loop ends at its next look; during start-up it still raises at once.
"""
from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from netmrac.launch.domains import reserve_domain
from netmrac.launch.environment import child_environment

pytestmark = [pytest.mark.ros]

CHILD = textwrap.dedent("""\
    import os, signal, sys
    import rclpy
    from netmrac.node import process as node_tools
    rclpy.init()
    node_tools.install_stop_handlers()
    signal.signal(signal.SIGHUP, node_tools._on_sighup)
    node_tools._SPINNING["now"] = sys.argv[1] == "serving"
    steps = 0
    try:
        os.kill(os.getpid(), getattr(signal, sys.argv[2]))   # handled at the next statement
        for _ in range(200_000):                # a critical section, e.g. a batch write
            steps += 1
    except KeyboardInterrupt:
        print("interrupted", steps, flush=True)
        sys.exit(0)
    print("whole", steps, "context ok" if rclpy.ok() else "context shut down", flush=True)
    """)


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM", "SIGHUP"])
@pytest.mark.parametrize("phase, expected", [
    ("serving", "whole 200000 context shut down"),
    ("starting", "interrupted 0")])
def test_a_stop_signal_ends_a_serving_node_at_a_safe_point(phase, expected, sig, tmp_path):
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
        env.pop("NETMRAC_LAUNCHER_PID", None)
        done = subprocess.run([sys.executable, "-c", CHILD, phase, sig], capture_output=True,
                              text=True, timeout=60, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == expected, done.stdout + done.stderr


WRITER = textwrap.dedent("""\
    import pathlib, sys
    import rclpy
    from netmrac.bag.end_record import write_end_record
    from netmrac.bag.writer import BagWriter
    from netmrac.node import process as node_tools
    from netmrac.wire.codec import SampleCodec
    rclpy.init()
    node_tools.install_stop_handlers()
    node_tools._SPINNING["now"] = True
    writer = BagWriter(pathlib.Path(sys.argv[1]))
    channels = [writer.add_topic(f"/agent_{i}/state", "sensor_msgs/msg/JointState")
                for i in range(1, 14)]
    sample = SampleCodec("agent_1", ["y", "e", "u", "g"]).encode(1, [0.1, 0.2, 0.3, 0.4])
    print("writing", flush=True)
    k = 0
    try:                                     # as run_nodes: an interrupt ends the loop too
        while rclpy.ok():                    # the recorder's loop looks between batches
            writer.write_many(channels * 16, [sample] * 13 * 16, k)
            k += 1
    except KeyboardInterrupt:
        pass
    write_end_record(writer, "stopped by SIGINT or SIGTERM", k, 10**6)
    writer.close()
    """)


def test_a_bag_written_when_the_stop_signal_comes_closes_whole(tmp_path):
    # with Python's default handler, SIGINT at a random moment of this loop damaged 9 of 40
    # bags ("a Channel record is cut off", no end record): the exception left a record of
    # the writer half written. With the stop handler every bag reads whole.
    import random
    import signal
    import time
    import warnings

    from netmrac.bag.end_record import read_end_record

    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
        for trial in range(12):
            bag = tmp_path / f"bag{trial}"
            proc = subprocess.Popen([sys.executable, "-c", WRITER, str(bag)], env=env,
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            assert proc.stdout.readline().strip() == "writing", proc.stderr.read()
            time.sleep(random.uniform(0.05, 0.5))
            proc.send_signal(random.choice([signal.SIGINT, signal.SIGTERM]))
            assert proc.wait(60) == 0, proc.stderr.read()
            with warnings.catch_warnings():
                warnings.simplefilter("error")      # any damage warning fails the test
                record = read_end_record(bag)
            assert record is not None and record.reason.startswith("stopped by"), trial
