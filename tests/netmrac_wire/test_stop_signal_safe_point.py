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
    from netmrac.wire import node_tools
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
