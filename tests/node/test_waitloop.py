"""The wait-set spin loop delivers what rclpy's SingleThreadedExecutor delivers, in order.

Both loops serve the same two nodes in one process (spin_probe.py): a timer that publishes
bursts of samples, raw (SampleCodec bytes) and typed, and a listener with a raw and a typed
subscription. Each loop must deliver every message once, in publication order, and call the
timer.
"""
from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.system,
              pytest.mark.skipif(importlib.util.find_spec("rclpy") is None,
                                 reason="needs rclpy (the [ros] extra)")]

PROBE = Path(__file__).with_name("spin_probe.py")
COUNT, BURST = 300, 7


def received(tmp_path: Path, executor: str | None, mode: str = str(BURST)) -> dict:
    from netmrac.launch import cleanup_shm, child_environment, reserve_domain, snapshot_shm

    before = snapshot_shm()
    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / f"ros-log-{executor}")
        if executor:
            env["NETMRAC_EXECUTOR"] = executor
        done = subprocess.run([sys.executable, str(PROBE), str(COUNT), mode], env=env,
                              capture_output=True, text=True, timeout=120,
                              pass_fds=[domain.fileno()])
    cleanup_shm(before)
    assert done.returncode == 0, done.stdout + done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_same_messages_in_the_same_order_as_the_executors(tmp_path: Path) -> None:
    waitset, single, events = (received(tmp_path, kind) for kind in (None, "single", "events"))
    expected_raw = [[k * 1000, float(k)] for k in range(COUNT)]
    expected_typed = [[k * 1000, float(-k)] for k in range(COUNT)]
    for got in (waitset, single, events):
        assert got["raw"] == expected_raw
        assert got["typed"] == expected_typed
        assert got["ticks"] >= COUNT // BURST


def test_an_unknown_executor_is_one_line(tmp_path: Path) -> None:
    """NETMRAC_EXECUTOR is an edge like an option: a value that names no loop is refused."""
    import os

    from netmrac.launch import child_environment, reserve_domain

    with reserve_domain() as domain:
        env = child_environment(domain.domain_id, log_dir=tmp_path / "ros-log")
        env["NETMRAC_EXECUTOR"] = "multi"
        done = subprocess.run([sys.executable, "-m", "netmrac.leader.node"], env=env,
                              capture_output=True, text=True, timeout=120, cwd=os.getcwd())
    assert done.returncode == 2, done.stdout + done.stderr
    assert done.stderr.strip() == ("error: NETMRAC_EXECUTOR: is 'multi' (allowed: waitset | "
                                   "single | events)"), done.stderr


def test_a_passive_subscription_is_drained_at_wake_ups_it_does_not_cause(tmp_path: Path) -> None:
    """Real-time nodes take their held inputs at the tick (netmrac.node.waitloop.PASSIVE)."""
    got = received(tmp_path, None, "passive")
    assert got["values"] == [float(k) for k in range(COUNT)]      # each once, in order
    # queued before the loop started, yet not delivered at its first wait (an active
    # subscription is, at once), nor when the loop wakes after 100 ms (the most a wait
    # lasts): only when the node's 0.3 s timer fires (a lower bound: a loaded machine can
    # only make it later)
    assert min(got["delivered"]) >= 0.25, got["delivered"][:3]
    assert got["ticks"][0] == COUNT       # drained just before the timer's callback
